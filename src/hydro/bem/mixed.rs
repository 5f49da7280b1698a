//! Mixed-precision dense solves: the LU in single precision, the answer in
//! double.
//!
//! A dense LU in `f32` costs about half the `f64` one (twice the SIMD lanes;
//! measured on this project's 2-core machine with faer 0.24 at n = 2,316:
//! 66 ms against 130–170 ms, and a 2,316 × 600 × 2,316 product 36 ms
//! against 71 ms). Used as the preconditioner of flexible GMRES on the `f64`
//! operator ([`super::gmres`]), the residual that is driven down is the
//! `f64` one, so the solution is the double-precision solution to the GMRES
//! tolerance, not a single-precision one: GMRES-based iterative refinement
//! (Carson & Higham, *SIAM J. Sci. Comput.* 40, A817, 2018). Each step gains
//! roughly a factor κ(A)·u₃₂ (u₃₂ = 6e-8), so a single-layer system with
//! κ ≈ 10³ reaches 1e-11 in three or four steps.
//!
//! A single-precision factorisation with a tiny pivot (relative to the
//! largest, [`PIVOT_RATIO`]) is refused ([`Error::Singular`]) so that the
//! caller can fall back to the double-precision LU.

use super::gmres::Preconditioner;
use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, MatMut, MatRef};
use rayon::prelude::*;

/// Smallest `|u_ii| / max |u_jj|` accepted in a single-precision LU: below
/// it the factors carry too few correct digits to precondition reliably
/// (1e-5 leaves κ(U)·u₃₂ ≲ 1e-2).
pub const PIVOT_RATIO: f32 = 1e-5;

/// Round a double-precision matrix to single precision (in parallel by columns).
pub fn to_f32(a: MatRef<'_, f64>) -> Mat<f32> {
    let mut out = Mat::<f32>::zeros(a.nrows(), a.ncols());
    out.as_mut()
        .par_col_chunks_mut(1)
        .enumerate()
        .for_each(|(j, mut c)| {
            for i in 0..a.nrows() {
                c[(i, 0)] = a[(i, j)] as f32;
            }
        });
    out
}

/// A single-precision LU with partial pivoting, factored in place.
pub struct Lu32 {
    lu: Mat<f32>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
}

impl Lu32 {
    /// Factor `a` in place; refuses a factorisation whose smallest pivot is
    /// below [`PIVOT_RATIO`] of the largest.
    pub fn factor(mut a: Mat<f32>) -> Result<Self> {
        let n = a.nrows();
        let par = faer::get_global_parallelism();
        let mut perm = vec![0usize; n];
        let mut perm_inv = vec![0usize; n];
        let mut mem = MemBuffer::new(factor::lu_in_place_scratch::<usize, f32>(
            n,
            n,
            par,
            Default::default(),
        ));
        factor::lu_in_place(
            a.as_mut(),
            &mut perm,
            &mut perm_inv,
            par,
            MemStack::new(&mut mem),
            Default::default(),
        );
        crate::zeroupper();
        let d = (0..n).map(|i| a[(i, i)].abs());
        let (dmin, dmax) = d.fold((f32::INFINITY, 0.0f32), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if n > 0 && dmin.partial_cmp(&(PIVOT_RATIO * dmax)) != Some(std::cmp::Ordering::Greater) {
            return Err(Error::Singular(format!(
                "single-precision LU has a pivot ratio {:.2e}",
                dmin / dmax
            )));
        }
        Ok(Lu32 {
            lu: a,
            perm,
            perm_inv,
        })
    }

    /// Take factors computed elsewhere (e.g. the rounded copy of a
    /// double-precision LU) with their row permutation.
    pub fn from_factors(lu: Mat<f32>, perm: Vec<usize>, perm_inv: Vec<usize>) -> Self {
        Lu32 { lu, perm, perm_inv }
    }

    /// Order of the matrix.
    pub fn dim(&self) -> usize {
        self.lu.nrows()
    }

    /// `x ← A⁻¹ x` in single precision.
    pub fn solve_f32(&self, x: MatMut<'_, f32>) {
        let n = self.lu.nrows();
        let par = faer::get_global_parallelism();
        let mut mem = MemBuffer::new(solve::solve_in_place_scratch::<usize, f32>(
            n,
            x.ncols(),
            par,
        ));
        let p = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, n);
        let lu = self.lu.as_ref();
        solve::solve_in_place_with_conj(lu, lu, p, faer::Conj::No, x, par, MemStack::new(&mut mem));
        crate::zeroupper();
    }
}

impl Preconditioner for Lu32 {
    fn solve(&self, mut x: MatMut<'_, f64>) {
        let mut y = to_f32(x.as_ref());
        self.solve_f32(y.as_mut());
        for j in 0..x.ncols() {
            for i in 0..x.nrows() {
                x[(i, j)] = y[(i, j)] as f64;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::gmres::{GmresOptions, gmres};
    use super::*;

    /// A non-symmetric, moderately conditioned matrix (a smooth kernel plus
    /// a varying diagonal), like a collocation matrix.
    fn matrix(n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            let d = (i as f64 - j as f64) / n as f64;
            let diag = if i == j {
                1.0 + 0.5 * (i as f64 * 0.37).sin()
            } else {
                0.0
            };
            diag + 0.8 / (1.0 + 40.0 * d * d) * (1.0 + 0.3 * d)
        })
    }

    #[test]
    fn refinement_reaches_double_precision_accuracy() {
        let n = 300;
        let a = matrix(n);
        let xs = Mat::from_fn(n, 4, |i, c| ((i * (c + 2)) as f64 * 0.05).cos());
        let b = &a * &xs;
        let pre = Lu32::factor(to_f32(a.as_ref())).unwrap();
        // The single-precision solve alone is good to ~κ·6e-8 only.
        let mut x32 = b.clone();
        pre.solve(x32.as_mut());
        let err32 = (&x32 - &xs).norm_l2() / xs.norm_l2();
        assert!(err32 > 1e-10 && err32 < 1e-4, "single {err32:e}");
        let mut x = Mat::<f64>::zeros(n, 4);
        let opts = GmresOptions {
            tol: 1e-13,
            restart: 20,
            max_iterations: 20,
        };
        let st = gmres(&a, &pre, b.as_ref(), x.as_mut(), &opts).unwrap();
        // Error ≤ κ(A) × residual; κ of this matrix is O(10), so 1e-11 is
        // two orders above the bar's source and far below the f32 error.
        let err = (&x - &xs).norm_l2() / xs.norm_l2();
        assert!(err < 1e-11, "refined {err:e}");
        assert!(st.iterations <= 6, "{} iterations", st.iterations);
    }

    #[test]
    fn a_singular_matrix_is_refused() {
        let mut a = matrix(50);
        for j in 0..50 {
            let v = a[(0, j)];
            a[(1, j)] = v;
        }
        assert!(matches!(
            Lu32::factor(to_f32(a.as_ref())),
            Err(Error::Singular(_))
        ));
    }
}
