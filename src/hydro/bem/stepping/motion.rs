//! The force-free motion of one placement from one linear system.
//!
//! The resistance needs twelve solves (the unit motions of body and tail);
//! the trajectory needs only the motion. With the parts' motions
//! `m = M q + e ω` ([`crate::hydro::ForceFree`]) the surface velocity is
//! `G q + ω g` (`G = B M`, `g = B e`, `B` the unit-motion fields of the
//! panels), and the free components of the swimmer's total wrench
//! `H f = Pᵀ W f` (`W` the parts' wrench rows of the densities) vanish:
//!
//! ```text
//! [ S  −G ] [f]   [ω g]
//! [ H   0 ] [q] = [ L ]      (S the Schur-complemented single layer),
//! ```
//!
//! `L` the free components of the external load on the swimmer
//! ([`crate::hydro::ForceFree::external`]; zero when force-free: the wrench
//! the swimmer exerts on the fluid equals the load). A rigid swimmer turned
//! by its load alone has no drive (`ω g = 0`).
//!
//! a system of `n + m` unknowns (`m ≤ 6` free components) solved by the
//! same flexible GMRES and single-precision preconditioner as the
//! resistance, with the block preconditioner
//! `[[M, −G], [H, 0]]⁻¹` (`M ≈ S` the turned single-precision LU; its
//! `m × m` Schur complement `H M⁻¹ G` solved exactly). Eliminating `f`
//! gives `H S⁻¹ G q = L − ω H S⁻¹ g`, which is `Pᵀ R M q = L − ω Pᵀ R e` of
//! [`crate::swim::solve_loaded`]: the same answer from one right-hand side instead
//! of twelve, each GMRES step a matrix–vector product (one pass over the
//! matrix) instead of a product with twelve columns (about three times the
//! cost), and one triangular solve pair instead of twelve (the timings:
//! `docs/numerics/performance-notes.md`).
//!
//! The block preconditioner needs `M⁻¹ G` and `M⁻¹ g`: with a kept
//! factorisation turned to the placement, `M⁻¹ = R S_k⁻¹ Rᵀ`, and the parts
//! moved rigidly, these are `R (S_k⁻¹ B_k) T C` — the twelve unit motions of
//! the factorisation's own placement solved once when it is first used for a
//! motion, then a 12-column product per solve instead of seven triangular
//! solves.
//!
//! Scaling: the columns of `G` are normalised (`q̂_j = ‖G_j‖ q_j`) and the
//! rows of `H` scaled to `s = ‖g‖ / ‖M⁻¹ g‖`, the size of `S` on the
//! solution, so a relative residual of the whole system weighs an error in
//! the force balance like an error in the surface velocity.

use super::matrix::SwimmerMatrix;
use super::stage::{Coupling, SchurOperator};
use super::{SolveCounters, Stepper};
use crate::error::{Error, Result};
use crate::hydro::bem::gmres::{GmresOptions, Operator, Preconditioner};
use crate::hydro::bem::mixed::Turned;
use faer::{Accum, Mat, MatMut, MatRef};
use nalgebra::{DMatrix, DVector, Matrix3};
use std::sync::atomic::Ordering;
use std::time::Instant;

/// The motion problem of one placement: `G` (n × m, the free components'
/// surface velocities), `ω g` (n) and `H` (m × n), with the twelve unit
/// motions `B` (n × 12, lab frame) and the coefficients `C` (12 × (m + 1))
/// they make them from: `[G | ω g] = B C`; where to start, if not from the
/// preconditioned right-hand side.
pub(super) struct MotionSystem {
    pub g: Mat<f64>,
    pub drive: Mat<f64>,
    pub h: Mat<f64>,
    pub b: Mat<f64>,
    pub c: Mat<f64>,
    /// The external load's free components (swimmer frame, `H`'s rows).
    pub load: Vec<f64>,
    pub guess: Option<Guess>,
}

/// A starting point for the motion solve: the densities `f` (lab frame,
/// this placement) and the free components `q`, of a nearly equal
/// configuration solved just before (`nearly_same`) or interpolated in tail
/// phase from the last ones solved.
pub(super) struct Guess {
    pub f: Mat<f64>,
    pub q: Vec<f64>,
    pub nearly_same: bool,
}

/// `[f; q̂] ↦ [S f − Ĝ q̂; Ĥ f]`.
struct Augmented<'a> {
    s: &'a SchurOperator<'a>,
    g: &'a Mat<f64>,
    h: &'a Mat<f64>,
}

impl Operator for Augmented<'_> {
    fn dim(&self) -> usize {
        self.s.dim() + self.g.ncols()
    }
    fn apply(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let n = self.s.dim();
        let par = faer::Par::Seq;
        let (xf, xq) = x.split_at_row(n);
        let (mut yf, yq) = y.as_mut().split_at_row_mut(n);
        self.s.apply(xf, yf.as_mut());
        faer::linalg::matmul::matmul(yf, Accum::Add, self.g.as_ref(), xq, -1.0, par);
        faer::linalg::matmul::matmul(yq, Accum::Replace, self.h.as_ref(), xf, 1.0, par);
    }
}

/// `[[M, −Ĝ], [Ĥ, 0]]⁻¹` with `Y = M⁻¹ Ĝ` and the LU of `Z = Ĥ Y`.
struct BlockPreconditioner<'a> {
    m: &'a Turned<'a>,
    y: Mat<f64>,
    h: &'a Mat<f64>,
    z: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl BlockPreconditioner<'_> {
    /// With `x = [y; r₂]`, `y = M⁻¹ r₁` already applied: `q̂ = Z⁻¹ (r₂ − Ĥ y)`,
    /// `x ← [y + Y q̂; q̂]`.
    fn complete(&self, x: MatMut<'_, f64>) {
        let n = self.y.nrows();
        let (mut xf, mut xq) = x.split_at_row_mut(n);
        let mut r2 = DVector::from_fn(xq.nrows(), |i, _| xq[(i, 0)]);
        for (i, v) in r2.iter_mut().enumerate() {
            *v -= (0..n).map(|k| self.h[(i, k)] * xf[(k, 0)]).sum::<f64>();
        }
        let qh = self
            .z
            .solve(&r2)
            .unwrap_or_else(|| DVector::zeros(r2.len()));
        for (i, v) in qh.iter().enumerate() {
            xq[(i, 0)] = *v;
            for k in 0..n {
                xf[(k, 0)] += self.y[(k, i)] * v;
            }
        }
    }
}

impl Preconditioner for BlockPreconditioner<'_> {
    fn solve(&self, mut x: MatMut<'_, f64>) {
        // y = M⁻¹ r₁, then the velocity unknowns.
        let n = self.y.nrows();
        self.m.solve(x.as_mut().subrows_mut(0, n));
        self.complete(x);
    }
}

impl Stepper {
    /// Solve the motion system of one placement: the densities `f` and the
    /// free components `q` (in the order of `sys.g`'s columns).
    pub(super) fn solve_motion(
        &self,
        sw: &[&crate::geometry::mesh::Panel],
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
        sys: &MotionSystem,
    ) -> Result<(Mat<f64>, Vec<f64>)> {
        let t0 = Instant::now();
        let (s, coupling) = self.blocks(sw, nb, q, qt);
        SolveCounters::time(&self.counters.assembly_ns, t0);
        self.counters.solves.fetch_add(1, Ordering::Relaxed);
        let x = self.motion_mixed(&s, coupling.as_ref(), nb, q, qt, sys);
        self.recycle(s, coupling);
        x
    }

    fn motion_mixed(
        &self,
        s: &SwimmerMatrix<'_>,
        coupling: Option<&Coupling>,
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
        sys: &MotionSystem,
    ) -> Result<(Mat<f64>, Vec<f64>)> {
        let (n, m) = (sys.g.nrows(), sys.g.ncols());
        let op = self.schur_operator(s, coupling);
        // Unit columns of G.
        let gnorm: Vec<f64> = (0..m)
            .map(|j| sys.g.col(j).norm_l2())
            .map(|v| if v > 0.0 { v } else { 1.0 })
            .collect();
        let ghat = Mat::from_fn(n, m, |i, j| sys.g[(i, j)] / gnorm[j]);
        let hnorm: Vec<f64> = (0..m)
            .map(|i| sys.h.row(i).norm_l2())
            .map(|v| if v > 0.0 { v } else { 1.0 })
            .collect();
        self.with_preconditioner(s, coupling, nb, q, qt, |pm, unit, steps, fresh| {
            let t0 = Instant::now();
            // M⁻¹ [G | ω g] without a solve: the preconditioner built at
            // placement k is M⁻¹ = R S_k⁻¹ Rᵀ (R turning the body's and the
            // tail's vectors by R_b, R_t), and the parts move rigidly, so the
            // unit motions turn as Rᵀ B = B_k T with T = diag(R_bᵀ, R_bᵀ,
            // R_tᵀ, R_tᵀ) (translations and rotations about the body centre
            // of each part): M⁻¹ B C = R (S_k⁻¹ B_k) T C, where S_k⁻¹ B_k is
            // solved once per kept factorisation.
            let mut t = Mat::<f64>::zeros(12, 12);
            for (k, r) in [pm.body, pm.body, pm.tail, pm.tail].iter().enumerate() {
                for i in 0..3 {
                    for j in 0..3 {
                        t[(3 * k + i, 3 * k + j)] = r[(j, i)];
                    }
                }
            }
            let yk = unit.get_or_init(|| {
                let mut rb = sys.b.clone();
                pm.turn(rb.as_mut(), true);
                let mut bk = &rb * t.transpose();
                Preconditioner::solve(pm.lu, bk.as_mut());
                bk
            });
            let tc = &t * &sys.c;
            let mut y = yk * &tc;
            pm.turn(y.as_mut(), false);
            for (j, g) in gnorm.iter().enumerate() {
                y.col_mut(j).iter_mut().for_each(|v| *v /= g);
            }
            // The size of S on the solution: from the drive, or (a rigid
            // swimmer turned by its loads alone: no drive) from the unit
            // columns of Ĝ, ‖Ĝ_j‖ / ‖M⁻¹ Ĝ_j‖ averaged.
            let drive_norm = sys.drive.col(0).norm_l2();
            let scale = if drive_norm > 0.0 {
                drive_norm / y.col(m).norm_l2()
            } else {
                m as f64 / (0..m).map(|j| y.col(j).norm_l2()).sum::<f64>()
            };
            if !scale.is_finite() || scale <= 0.0 {
                return Err(Error::Singular(
                    "time-stepping motion: the preconditioned drive vanished".into(),
                ));
            }
            let hhat = Mat::from_fn(m, n, |i, k| sys.h[(i, k)] * scale / hnorm[i]);
            let yg = y.as_ref().subcols(0, m).to_owned();
            let zf = &hhat * &yg;
            let z = DMatrix::from_fn(m, m, |i, j| zf[(i, j)]).lu();
            if !z.is_invertible() {
                return Err(Error::Singular(
                    "time-stepping motion: no force balance in the free components".into(),
                ));
            }
            let pre = BlockPreconditioner {
                m: pm,
                y: yg,
                h: &hhat,
                z,
            };
            let aug = Augmented {
                s: &op,
                g: &ghat,
                h: &hhat,
            };
            // Right-hand side [ω g; Ĥ-scaled external load]: the free
            // components of the wrench the swimmer exerts on the fluid
            // equal the load's (zero when force-free).
            let mut b = Mat::<f64>::zeros(n + m, 1);
            b.as_mut().subrows_mut(0, n).copy_from(&sys.drive);
            for i in 0..m {
                b[(n + i, 0)] = sys.load[i] * scale / hnorm[i];
            }
            if drive_norm == 0.0 && sys.load.iter().all(|v| *v == 0.0) {
                // Nothing drives the swimmer: it rests.
                return Ok((Mat::zeros(n, 1), vec![0.0; m]));
            }
            // x₀: the solution of a configuration just solved and nearly
            // the same, or with a kept preconditioner the solutions nearest
            // in phase interpolated; else P⁻¹ b from M⁻¹ ω g (the last column
            // of y). A preconditioner built for this placement makes P⁻¹ b
            // the better start (relative residual ~1e-7 against 1e-5..1e-4
            // interpolated; base case in its channel).
            let mut x = Mat::<f64>::zeros(n + m, 1);
            match &sys.guess {
                Some(gs) if gs.q.len() == m && (gs.nearly_same || !fresh) => {
                    x.as_mut().subrows_mut(0, n).copy_from(&gs.f);
                    for j in 0..m {
                        x[(n + j, 0)] = gs.q[j] * gnorm[j];
                    }
                }
                _ => {
                    x.as_mut().subrows_mut(0, n).copy_from(y.col(m).as_mat());
                    for i in 0..m {
                        x[(n + i, 0)] = b[(n + i, 0)];
                    }
                    pre.complete(x.as_mut());
                }
            }
            let opts = GmresOptions {
                tol: self.mixed.motion_tol,
                restart: steps,
                max_iterations: steps,
                trust_estimate: true,
            };
            self.counted_gmres(&aug, &pre, b.as_ref(), x.as_mut(), &opts, t0)?;
            let f = x.as_ref().subrows(0, n).to_owned();
            let qv = (0..m).map(|j| x[(n + j, 0)] / gnorm[j]).collect();
            Ok((f, qv))
        })
    }
}
