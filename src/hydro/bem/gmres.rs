//! Restarted, right-preconditioned GMRES (Saad & Schultz 1986; Saad,
//! *Iterative Methods for Sparse Linear Systems*, 2003, Alg. 9.5) for several
//! right-hand sides at once: every column has its own Krylov space,
//! Hessenberg matrix and Givens rotations, but the operator and the
//! preconditioner are applied to all columns together (one pass over the
//! matrix serves the 12 unit motions of body and tail).
//!
//! Right preconditioning keeps the monitored residual the true one,
//! `‖b − A x‖ / ‖b‖`, which is what the stopping test uses. The
//! preconditioned vectors `z_j = M⁻¹ v_j` are kept and the update is
//! `x += Σ y_j z_j` (flexible GMRES, Saad, *SIAM J. Sci. Comput.* 14, 461,
//! 1993), so a preconditioner applied in single precision, or not exactly
//! linear, does not limit the accuracy reached.
//!
//! Hand-written: no maintained Rust crate offers GMRES on faer matrices with
//! batched right-hand sides and a user operator (argmin minimises, it does
//! not solve linear systems).

use crate::error::{Error, Result};
use faer::{Mat, MatMut, MatRef};
use rayon::prelude::*;

/// A linear operator applied to blocks of vectors.
pub trait Operator: Sync {
    /// Dimension `n` (square).
    fn dim(&self) -> usize;
    /// `y = A x` for every column.
    fn apply(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>);
}

/// A preconditioner `M ≈ A`.
pub trait Preconditioner: Sync {
    /// `x ← M⁻¹ x` for every column.
    fn solve(&self, x: MatMut<'_, f64>);
}

/// No preconditioning.
pub struct Identity;

impl Preconditioner for Identity {
    fn solve(&self, _x: MatMut<'_, f64>) {}
}

impl Operator for Mat<f64> {
    fn dim(&self) -> usize {
        self.nrows()
    }
    fn apply(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        faer::linalg::matmul::matmul(
            y.as_mut(),
            faer::Accum::Replace,
            self.as_ref(),
            x,
            1.0,
            crate::parallel::dense(),
        );
    }
}

/// Stopping rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmresOptions {
    /// Relative residual `‖b − A x‖/‖b‖` to reach in every column.
    pub tol: f64,
    /// Krylov vectors kept before a restart.
    pub restart: usize,
    /// Largest number of Arnoldi steps in all.
    pub max_iterations: usize,
    /// Stop on the Arnoldi estimate of the residual, without the operator
    /// application that recomputes it. Flexible GMRES's estimate
    /// `|g_{j+1}|` is the true `‖b − A x‖` up to the rounding of the Arnoldi
    /// relation `A Z = V H̄` (~ε ‖A‖ ‖x‖, Saad 2003, §6.5.3 and §9.4.1): far
    /// below any tolerance above ~1e-13. The estimate is then reported as
    /// [`GmresStats::residual`].
    pub trust_estimate: bool,
}

impl Default for GmresOptions {
    fn default() -> Self {
        GmresOptions {
            tol: 1e-10,
            restart: 80,
            max_iterations: 2000,
            trust_estimate: false,
        }
    }
}

/// What a solve took.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GmresStats {
    /// Arnoldi steps (each one operator and one preconditioner application).
    pub iterations: usize,
    /// Largest relative residual over the columns at the end (recomputed,
    /// not estimated, unless [`GmresOptions::trust_estimate`]).
    pub residual: f64,
}

/// `aᵀ b` with eight independent partial sums (the compiler turns them
/// into vector lanes; a single running sum is bound by the adder's
/// latency: the Arnoldi step of the minicell's 12 columns took 10 ms).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..8 {
            acc[l] += x[l] * y[l];
        }
    }
    acc.iter().sum::<f64>() + tail
}

fn col(m: &Mat<f64>, c: usize) -> &[f64] {
    m.col_as_slice(c)
}

/// One column's Arnoldi process within a restart cycle: its Hessenberg
/// columns (rotated to triangular), Givens rotations and rotated
/// right-hand side `g` (whose last entry is the residual's norm).
struct Arnoldi {
    active: bool,
    steps: usize,
    h: Vec<Vec<f64>>,
    rot: Vec<(f64, f64)>,
    g: Vec<f64>,
}

impl Arnoldi {
    /// Step `j`: orthogonalise `w` (this column of `A M⁻¹ v_j`) against
    /// the basis columns, normalise it, and rotate the new Hessenberg
    /// column; the column is done once its residual is within half of
    /// `stop` (the absolute target).
    fn step<'a>(
        &mut self,
        j: usize,
        w: &mut [f64],
        basis: impl Iterator<Item = &'a [f64]> + Clone,
        stop: f64,
    ) {
        if !self.active {
            w.fill(0.0);
            return;
        }
        // Modified Gram–Schmidt, then a second pass (keeps the basis
        // orthogonal to round-off on ill-conditioned first-kind systems).
        let mut hc = vec![0.0; j + 2];
        for _pass in 0..2 {
            for (i, vi) in basis.clone().enumerate() {
                let d = dot(w, vi);
                hc[i] += d;
                for (a, b) in w.iter_mut().zip(vi) {
                    *a -= d * b;
                }
            }
        }
        let hn = dot(w, w).sqrt();
        hc[j + 1] = hn;
        let s = if hn > 0.0 { 1.0 / hn } else { 0.0 };
        for a in w.iter_mut() {
            *a *= s;
        }
        // Previous rotations, then a new one annihilating hc[j+1].
        for (i, (cs, sn)) in self.rot.iter().enumerate() {
            let (a, b) = (hc[i], hc[i + 1]);
            hc[i] = cs * a + sn * b;
            hc[i + 1] = -sn * a + cs * b;
        }
        let (a, b) = (hc[j], hc[j + 1]);
        let d = a.hypot(b);
        let (cs, sn) = if d > 0.0 { (a / d, b / d) } else { (1.0, 0.0) };
        hc[j] = d;
        hc[j + 1] = 0.0;
        self.rot.push((cs, sn));
        let gj = self.g[j];
        self.g[j] = cs * gj;
        self.g.push(-sn * gj);
        self.h.push(hc);
        self.steps = j + 1;
        if self.g[j + 1].abs() <= 0.5 * stop || hn == 0.0 {
            self.active = false;
        }
    }
}

/// Solve `A X = B` to [`GmresOptions::tol`]; `x` holds the initial guess
/// on entry (zeros are fine) and the solution on return.
pub fn gmres(
    op: &dyn Operator,
    pre: &dyn Preconditioner,
    b: MatRef<'_, f64>,
    mut x: MatMut<'_, f64>,
    opts: &GmresOptions,
) -> Result<GmresStats> {
    let n = op.dim();
    let k = b.ncols();
    let m = opts.restart.max(1);
    let bnorm: Vec<f64> = (0..k)
        .map(|c| b.col(c).norm_l2())
        .map(|v| if v > 0.0 { v } else { 1.0 })
        .collect();
    let mut iterations = 0;
    let mut r = Mat::<f64>::zeros(n, k);
    // A zero initial guess needs no product for its residual (r = b).
    let mut at_zero = (0..k).all(|c| (0..n).all(|i| x[(i, c)] == 0.0));
    loop {
        // True residual r = b − A x.
        if at_zero {
            r.copy_from(b);
            at_zero = false;
        } else {
            op.apply(x.as_ref(), r.as_mut());
            crate::zeroupper();
            for c in 0..k {
                for i in 0..n {
                    r[(i, c)] = b[(i, c)] - r[(i, c)];
                }
            }
        }
        let beta: Vec<f64> = (0..k)
            .map(|c| col(&r, c).iter().map(|v| v * v).sum::<f64>().sqrt())
            .collect();
        let worst = (0..k).map(|c| beta[c] / bnorm[c]).fold(0.0, f64::max);
        if !worst.is_finite() {
            return Err(Error::NonFinite("GMRES residual".into()));
        }
        if worst <= opts.tol {
            return Ok(GmresStats {
                iterations,
                residual: worst,
            });
        }
        if iterations >= opts.max_iterations {
            return Err(Error::NoConvergence(format!(
                "GMRES reached relative residual {worst:.2e} (target {:.1e}) after {iterations} iterations",
                opts.tol
            )));
        }
        // Per-column Arnoldi state.
        let mut cols: Vec<Arnoldi> = (0..k)
            .map(|c| Arnoldi {
                active: beta[c] > opts.tol * bnorm[c],
                steps: 0,
                h: Vec::with_capacity(m),
                rot: Vec::with_capacity(m),
                g: vec![beta[c]],
            })
            .collect();
        let mut v0 = r.clone();
        for (c, st) in cols.iter().enumerate() {
            let s = if st.active { 1.0 / beta[c] } else { 0.0 };
            for i in 0..n {
                v0[(i, c)] *= s;
            }
        }
        let mut basis = vec![v0];
        let mut zs: Vec<Mat<f64>> = Vec::with_capacity(m);
        let mut w = Mat::<f64>::zeros(n, k);
        for j in 0..m {
            if !cols.iter().any(|c| c.active) || iterations >= opts.max_iterations {
                break;
            }
            iterations += 1;
            let mut z = basis[j].clone();
            pre.solve(z.as_mut());
            op.apply(z.as_ref(), w.as_mut());
            crate::zeroupper();
            zs.push(z);
            // The columns' Arnoldi steps are independent: in parallel when
            // there are several (one column stays on the calling thread).
            let work: Vec<(usize, &mut Arnoldi, &mut [f64])> = cols
                .iter_mut()
                .zip(w.as_mut().col_iter_mut())
                .enumerate()
                .map(|(c, (st, wc))| {
                    let wc = wc
                        .try_as_col_major_mut()
                        .expect("columns are contiguous")
                        .as_slice_mut();
                    (c, st, wc)
                })
                .collect();
            let basis_ref = &basis;
            let step = |(c, st, wc): (usize, &mut Arnoldi, &mut [f64])| {
                crate::zeroupper();
                st.step(
                    j,
                    wc,
                    basis_ref.iter().map(|v| col(v, c)),
                    opts.tol * bnorm[c],
                );
            };
            if k > 1 {
                work.into_par_iter().for_each(step);
            } else {
                work.into_iter().for_each(step);
            }
            basis.push(w.clone());
        }
        // x += Z y, y from the triangular systems.
        let estimated = (0..k)
            .map(|c| cols[c].g.last().map_or(0.0, |v| v.abs()) / bnorm[c])
            .fold(0.0, f64::max);
        for c in 0..k {
            let Arnoldi { steps: s, h, g, .. } = &cols[c];
            let s = *s;
            let mut y = vec![0.0; s];
            for i in (0..s).rev() {
                let mut acc = g[i];
                for (l, yl) in y.iter().enumerate().take(s).skip(i + 1) {
                    acc -= h[l][i] * yl;
                }
                y[i] = acc / h[i][i];
            }
            let mut dx = vec![0.0; n];
            for (i, yi) in y.iter().enumerate() {
                for (a, b) in dx.iter_mut().zip(col(&zs[i], c)) {
                    *a += yi * b;
                }
            }
            for (i, d) in dx.iter().enumerate() {
                x[(i, c)] += d;
            }
        }
        if opts.trust_estimate && estimated <= opts.tol {
            return Ok(GmresStats {
                iterations,
                residual: estimated,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A well-conditioned non-symmetric test matrix (diagonally dominant).
    fn matrix(n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            let d = i as f64 - j as f64;
            if i == j {
                4.0 + (i as f64 * 0.3).sin()
            } else {
                (0.7 * d).cos() / (1.0 + d * d)
            }
        })
    }

    #[test]
    fn solves_several_right_hand_sides_to_the_tolerance() {
        let n = 200;
        let a = matrix(n);
        let xs = Mat::from_fn(n, 3, |i, c| ((i * (c + 1)) as f64 * 0.1).cos());
        let b = &a * &xs;
        let mut x = Mat::<f64>::zeros(n, 3);
        // Restart 10 forces several cycles.
        let opts = GmresOptions {
            tol: 1e-12,
            restart: 10,
            max_iterations: 500,
            trust_estimate: false,
        };
        let st = gmres(&a, &Identity, b.as_ref(), x.as_mut(), &opts).unwrap();
        assert!(st.residual <= 1e-12);
        // Error ≤ cond(A) × residual; cond ≈ 3 for this matrix.
        let err = (&x - &xs).norm_l2() / xs.norm_l2();
        assert!(err < 1e-11, "error {err:e}");
    }

    #[test]
    fn an_exact_preconditioner_converges_in_one_step() {
        struct Exact(Mat<f64>);
        impl Preconditioner for Exact {
            fn solve(&self, mut x: MatMut<'_, f64>) {
                let y = &self.0 * x.as_ref();
                x.copy_from(&y);
            }
        }
        let n = 60;
        let a = matrix(n);
        let inv = {
            use faer::linalg::solvers::DenseSolveCore;
            a.partial_piv_lu().inverse()
        };
        let b = Mat::from_fn(n, 2, |i, c| (i + c) as f64);
        let mut x = Mat::<f64>::zeros(n, 2);
        let st = gmres(
            &a,
            &Exact(inv),
            b.as_ref(),
            x.as_mut(),
            &GmresOptions::default(),
        )
        .unwrap();
        assert_eq!(st.iterations, 1);
    }

    /// Stopping on the Arnoldi estimate saves the recomputed residual (one
    /// operator application) and stops at the same iterate; the estimate is
    /// the true residual to rounding (bar: within 1e-3 of the tolerance,
    /// i.e. the true residual still meets it).
    #[test]
    fn trusting_the_estimate_saves_one_application_and_meets_the_tolerance() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        struct Counted(Mat<f64>, AtomicUsize);
        impl Operator for Counted {
            fn dim(&self) -> usize {
                self.0.nrows()
            }
            fn apply(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
                self.1.fetch_add(1, Ordering::Relaxed);
                self.0.apply(x, y);
            }
        }
        let n = 150;
        let a = Counted(matrix(n), AtomicUsize::new(0));
        let b = Mat::from_fn(n, 2, |i, c| ((i + 3 * c) as f64 * 0.37).sin());
        let run = |trust: bool| {
            a.1.store(0, Ordering::Relaxed);
            let mut x = Mat::<f64>::zeros(n, 2);
            let opts = GmresOptions {
                tol: 1e-10,
                restart: 40,
                max_iterations: 200,
                trust_estimate: trust,
            };
            let st = gmres(&a, &Identity, b.as_ref(), x.as_mut(), &opts).unwrap();
            (x, st, a.1.load(Ordering::Relaxed))
        };
        let (x0, s0, n0) = run(false);
        let (x1, s1, n1) = run(true);
        assert_eq!(n1 + 1, n0, "one application fewer");
        assert_eq!(s0.iterations, s1.iterations);
        assert_eq!((&x0 - &x1).norm_l2(), 0.0, "the same iterate");
        let r = &b - &a.0 * &x1;
        for c in 0..2 {
            let rel = r.col(c).norm_l2() / b.col(c).norm_l2();
            assert!(rel <= 1e-10, "true residual {rel:e}");
        }
        // The largest estimate against the largest recomputed residual.
        assert!(
            (s0.residual - s1.residual).abs() <= 1e-3 * 1e-10,
            "{:e} {:e}",
            s0.residual,
            s1.residual
        );
    }

    #[test]
    fn reports_no_convergence_instead_of_a_wrong_answer() {
        let n = 100;
        let a = matrix(n);
        let b = Mat::from_fn(n, 1, |i, _| i as f64);
        let mut x = Mat::<f64>::zeros(n, 1);
        let opts = GmresOptions {
            tol: 1e-14,
            restart: 2,
            max_iterations: 3,
            trust_estimate: false,
        };
        let e = gmres(&a, &Identity, b.as_ref(), x.as_mut(), &opts).unwrap_err();
        assert!(e.to_string().contains("GMRES"), "{e}");
    }
}
