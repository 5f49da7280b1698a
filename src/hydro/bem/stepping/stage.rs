//! One stage's linear system: the blocks that change with the placement,
//! and the mixed-precision solve (single-precision LU of the Schur
//! complement, kept and turned while the tail phase changes little, as the
//! preconditioner of double-precision GMRES) or the double-precision LU.

use super::matrix::SwimmerMatrix;
use super::{ChannelWall, SolveCounters, StepSolve, Stepper, Surroundings};
use crate::error::{Error, Result};
use crate::geometry::mesh::Panel;
use crate::hydro::bem::gmres::{GmresOptions, Operator, gmres};
use crate::hydro::bem::mixed::{Lu32, Turned, low_rank_rows_from, subtract_product, to_f32};
use crate::hydro::bem::{Kernel, Oseen, assemble_block_into};
use faer::Mat;
use nalgebra::Matrix3;
use std::sync::OnceLock;
use std::sync::atomic::Ordering;
use std::time::Instant;

/// A channel's swimmer–wall blocks `(A_sw, A_ws)`.
pub(super) type Coupling = (Mat<f64>, Mat<f64>);

impl Stepper {
    /// The swimmer's single-layer blocks: `A_ss` with the surroundings'
    /// kernel and, with a channel, `A_sw` and `A_ws` (Oseen). `nb` body
    /// panels come first in `sw`; `q` and `qt` turn the body and the tail
    /// from their reference placement. Written into the storage the last
    /// configuration gave back ([`Self::recycle`]).
    pub(super) fn blocks(
        &self,
        sw: &[&Panel],
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
    ) -> (SwimmerMatrix<'_>, Option<Coupling>) {
        let mut store = self
            .store
            .lock()
            .map(|mut s| std::mem::take(&mut *s))
            .unwrap_or_default();
        let ss = match (&self.surroundings, &self.own) {
            (Surroundings::Wall(w), _) => {
                SwimmerMatrix::Full(assembled(w, sw, sw, true, store.full.take()))
            }
            (_, None) => SwimmerMatrix::Full(assembled(&Oseen, sw, sw, true, store.full.take())),
            (_, Some(own)) => {
                let (b, t) = sw.split_at(nb);
                SwimmerMatrix::Parts {
                    own,
                    q: *q,
                    qt: *qt,
                    bt: assembled(&Oseen, b, t, false, store.bt.take()),
                    tb: assembled(&Oseen, t, b, false, store.tb.take()),
                }
            }
        };
        match &self.surroundings {
            Surroundings::Channel(c) => {
                let wall: Vec<&Panel> = c.panels.iter().collect();
                (
                    ss,
                    Some((
                        assembled(&Oseen, sw, &wall, false, store.sw.take()),
                        assembled(&Oseen, &wall, sw, false, store.ws.take()),
                    )),
                )
            }
            _ => (ss, None),
        }
    }

    /// Give a configuration's blocks back for the next one to be written
    /// into ([`Self::blocks`]).
    pub(super) fn recycle(&self, s: SwimmerMatrix<'_>, coupling: Option<Coupling>) {
        let Ok(mut store) = self.store.lock() else {
            return;
        };
        match s {
            SwimmerMatrix::Full(m) => store.full = Some(m),
            SwimmerMatrix::Parts { bt, tb, .. } => {
                store.bt = Some(bt);
                store.tb = Some(tb);
            }
        }
        if let Some((a_sw, a_ws)) = coupling {
            store.sw = Some(a_sw);
            store.ws = Some(a_ws);
        }
    }

    /// Solve the swimmer's (Schur-complemented, with a channel) system for
    /// the columns of `rhs` in place, by [`Self::solve`].
    pub(super) fn solve_system(
        &self,
        sw: &[&Panel],
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
        rhs: &mut Mat<f64>,
    ) -> Result<()> {
        let t0 = Instant::now();
        let (s, coupling) = self.blocks(sw, nb, q, qt);
        SolveCounters::time(&self.counters.assembly_ns, t0);
        self.counters.solves.fetch_add(1, Ordering::Relaxed);
        if self.solve == StepSolve::Mixed {
            match self.solve_mixed(&s, coupling.as_ref(), rhs, nb, q, qt) {
                Ok(x) => {
                    *rhs = x;
                    self.recycle(s, coupling);
                    return Ok(());
                }
                Err(Error::Singular(_) | Error::NoConvergence(_)) => {
                    self.counters.fallbacks.fetch_add(1, Ordering::Relaxed);
                }
                Err(e) => return Err(e),
            }
        }
        let t0 = Instant::now();
        let mut s = s.full();
        if let (Surroundings::Channel(c), Some((a_sw, a_ws))) = (&self.surroundings, coupling) {
            // Schur complement S = A_ss − A_sw A_ww⁻¹ A_ws.
            let mut y = a_ws;
            c.wall_solve(&mut y);
            subtract_product(s.as_mut(), a_sw.as_ref(), y.as_ref());
        }
        let r = crate::hydro::bem::solve_in_place(&mut s, rhs);
        SolveCounters::time(&self.counters.factor_ns, t0);
        r
    }

    /// The mixed-precision solve ([`super::mixed`]): GMRES on the `f64`
    /// operator, preconditioned by the single-precision LU of the Schur
    /// complement ([`Self::with_preconditioner`]).
    #[allow(clippy::too_many_arguments)]
    fn solve_mixed(
        &self,
        s: &SwimmerMatrix<'_>,
        coupling: Option<&Coupling>,
        rhs: &Mat<f64>,
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
    ) -> Result<Mat<f64>> {
        let op = self.schur_operator(s, coupling);
        self.with_preconditioner(s, coupling, nb, q, qt, |m, _, steps, _| {
            self.refine(&op, m, rhs, steps)
        })
    }

    /// The operator `A_ss − A_sw A_ww⁻¹ A_ws` of one placement.
    pub(super) fn schur_operator<'a>(
        &'a self,
        s: &'a SwimmerMatrix<'a>,
        coupling: Option<&'a Coupling>,
    ) -> SchurOperator<'a> {
        let wall = match (&self.surroundings, coupling) {
            (Surroundings::Channel(c), Some((a_sw, a_ws))) => Some((&**c, a_sw, a_ws)),
            _ => None,
        };
        SchurOperator { s, wall }
    }

    /// Run `attempt` (a GMRES solve with the given preconditioner, step
    /// limit and whether the preconditioner was built for this placement)
    /// with the single-precision LU of the Schur complement — the kept one
    /// nearest in tail phase, turned to the current placement,
    /// while the tail has turned less than `mixed.reuse_phase` relative to
    /// the body since and `attempt` converges within
    /// `mixed.reuse_max_iterations`; a new one otherwise (then kept).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn with_preconditioner<T>(
        &self,
        s: &SwimmerMatrix<'_>,
        coupling: Option<&Coupling>,
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
        attempt: impl Fn(&Turned<'_>, &OnceLock<Mat<f64>>, usize, bool) -> Result<T>,
    ) -> Result<T> {
        let mut kept = self.preconditioner.lock().map_err(|_| {
            Error::NonFinite("time-stepping preconditioner (a solve panicked)".into())
        })?;
        // The relative phase of the tail: the one thing a turn of the whole
        // swimmer does not carry over exactly.
        let psi = relative_phase(q, qt);
        let gap = |k: &Kept| {
            let d = (psi - k.psi).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d)
        };
        let nearest = kept
            .iter()
            .min_by(|a, b| gap(a).total_cmp(&gap(b)))
            .filter(|k| gap(k) <= self.mixed.reuse_phase);
        if let Some(k) = nearest {
            let m = Turned {
                lu: &k.lu,
                nb,
                body: q * k.q.transpose(),
                tail: qt * k.qt.transpose(),
            };
            match attempt(&m, &k.unit, self.mixed.reuse_max_iterations, false) {
                Ok(x) => {
                    self.counters.reused.fetch_add(1, Ordering::Relaxed);
                    return Ok(x);
                }
                Err(Error::NoConvergence(_)) => {}
                Err(e) => return Err(e),
            }
        }
        // The oldest kept factorisation makes room (and lends its storage:
        // a fresh 21 MB matrix costs ~20 ms of page faults here).
        let spare = if kept.len() >= KEPT {
            Some(kept.remove(0).lu.into_matrix())
        } else {
            None
        };
        let t0 = Instant::now();
        let lu = self.build_preconditioner(s, coupling, spare);
        SolveCounters::time(&self.counters.factor_ns, t0);
        let lu = lu?;
        let m = Turned {
            lu: &lu,
            nb,
            body: Matrix3::identity(),
            tail: Matrix3::identity(),
        };
        let unit = OnceLock::new();
        let x = attempt(&m, &unit, self.mixed.max_iterations, true)?;
        kept.push(Kept {
            lu,
            psi,
            q: *q,
            qt: *qt,
            unit,
        });
        Ok(x)
    }

    /// GMRES from the preconditioned right-hand side to `mixed.tol`.
    fn refine(
        &self,
        op: &SchurOperator<'_>,
        m: &Turned<'_>,
        rhs: &Mat<f64>,
        max_iterations: usize,
    ) -> Result<Mat<f64>> {
        let t0 = Instant::now();
        let mut x = rhs.clone();
        crate::hydro::bem::gmres::Preconditioner::solve(m, x.as_mut());
        let opts = GmresOptions {
            tol: self.mixed.tol,
            restart: max_iterations,
            max_iterations,
            trust_estimate: false,
        };
        self.counted_gmres(op, m, rhs.as_ref(), x.as_mut(), &opts, t0)?;
        Ok(x)
    }

    /// [`gmres`] with its steps counted and its time since `t0` added to
    /// the stepper's GMRES time.
    pub(super) fn counted_gmres(
        &self,
        op: &dyn Operator,
        pre: &dyn crate::hydro::bem::gmres::Preconditioner,
        b: faer::MatRef<'_, f64>,
        x: faer::MatMut<'_, f64>,
        opts: &GmresOptions,
        t0: Instant,
    ) -> Result<crate::hydro::bem::gmres::GmresStats> {
        let st = gmres(op, pre, b, x, opts);
        SolveCounters::time(&self.counters.gmres_ns, t0);
        let st = st?;
        self.counters
            .iterations
            .fetch_add(st.iterations, Ordering::Relaxed);
        Ok(st)
    }

    /// The Schur complement formed (the wall term through a low-rank `A_ws`
    /// of a rank in [`WALL_RANKS`] when it is accurate to [`WALL_RANK_TOL`])
    /// and LU-factored in `f32`.
    fn build_preconditioner(
        &self,
        s: &SwimmerMatrix<'_>,
        coupling: Option<&Coupling>,
        spare: Option<Mat<f32>>,
    ) -> Result<Lu32> {
        self.counters.built.fetch_add(1, Ordering::Relaxed);
        let mut s32 = s.to_f32_in(spare);
        if let (Surroundings::Channel(c), Some((a_sw, a_ws))) = (&self.surroundings, coupling) {
            let a_sw32 = to_f32(a_sw.as_ref());
            // The wall-side basis of the last build is tried first: the
            // swimmer moves little between builds, so its range barely turns.
            let mut basis = self.wall_basis.lock().map_err(|_| {
                Error::NonFinite("time-stepping wall basis (a solve panicked)".into())
            })?;
            // The smallest rank of WALL_RANKS that meets the tolerance.
            let found = WALL_RANKS
                .iter()
                .find_map(|&k| low_rank_rows_from(a_ws, basis.as_ref(), k, WALL_RANK_TOL));
            let found = found.map(|(q, p, b)| {
                *basis = Some(b);
                (q, p)
            });
            match found {
                // S −= (A_sw A_ww⁻¹ Q) P with A_ws ≈ Q P.
                Some((mut q, p)) => {
                    c.lu32.solve_in_place(q.as_mut());
                    let u = &a_sw32 * &q;
                    subtract_product(s32.as_mut(), u.as_ref(), p.as_ref());
                }
                None => {
                    let mut y = to_f32(a_ws.as_ref());
                    c.lu32.solve_in_place(y.as_mut());
                    subtract_product(s32.as_mut(), a_sw32.as_ref(), y.as_ref());
                }
            }
            crate::zeroupper();
        }
        Lu32::factor(s32)
    }
}

/// Storage of the blocks assembled at every configuration, kept from one
/// to the next: each is tens of megabytes (base case in its channel: the
/// body–tail blocks 8 MB each, `A_sw` and `A_ws` 11 MB each), and freshly
/// allocated they came back from the operating system as untouched pages,
/// faulted in one at a time as the assembly wrote them (one period:
/// 279,000 page faults, assembly 1.35–1.40 s; without the allocator giving
/// the memory back between configurations 63,000 and 0.75–0.78 s).
#[derive(Default)]
pub(super) struct BlockStore {
    full: Option<Mat<f64>>,
    bt: Option<Mat<f64>>,
    tb: Option<Mat<f64>>,
    sw: Option<Mat<f64>>,
    ws: Option<Mat<f64>>,
}

/// The block `targets × sources` assembled ([`assemble_block_into`]) into
/// `spare` when it has the shape (every entry is overwritten), else into a
/// new matrix.
fn assembled<K: Kernel>(
    kernel: &K,
    targets: &[&Panel],
    sources: &[&Panel],
    same: bool,
    spare: Option<Mat<f64>>,
) -> Mat<f64> {
    let (r, c) = (3 * targets.len(), 3 * sources.len());
    let mut m = match spare {
        Some(m) if (m.nrows(), m.ncols()) == (r, c) => m,
        _ => Mat::zeros(r, c),
    };
    assemble_block_into(kernel, targets, sources, same, m.as_mut());
    m
}

/// Ranks of the wall coupling tried in the single-precision preconditioner,
/// the smallest first (the channel wall is far from the swimmer, so `A_ws`
/// is numerically low rank: for the base case in its 10 × 10 channel, 101
/// singular values above 1e-6 of the largest among 600); when none meets
/// [`WALL_RANK_TOL`], the wall term is formed whole.
const WALL_RANKS: [usize; 2] = [64, 160];

/// Relative Frobenius error of the low-rank `A_ws` accepted in the
/// preconditioner. The wall's part of the Schur complement is small, so
/// its error here is a far smaller part of the preconditioner's than the
/// single-precision LU's own. Base case in its channel, one period (9
/// preconditioners built): the same 193 GMRES steps at 1e-6 (rank 160),
/// 1e-4 (rank 64) and 1e-3 (rank 48), the factorisations a fifth cheaper
/// from 1e-6 to 1e-4 (`docs/numerics/performance-notes.md`), every CSV
/// column moved by ≤ 1.6e-11 of its largest value (the solves' tolerance).
const WALL_RANK_TOL: f64 = 1e-4;

/// Preconditioners kept, the oldest dropped first: the integrator's stages
/// and the samples between them visit phases out of order (a step's stages
/// span its whole phase range, then the sample inside it is solved), and
/// each solve reuses the kept one nearest in phase.
pub const KEPT: usize = 4;

/// The tail's phase relative to the body from the two parts' rotations
/// (`qt = q R_x(ψ)`).
fn relative_phase(q: &Matrix3<f64>, qt: &Matrix3<f64>) -> f64 {
    let r = q.transpose() * qt;
    r[(2, 1)].atan2(r[(1, 1)])
}

/// A preconditioner built at an earlier placement, with the parts'
/// rotations then.
pub(super) struct Kept {
    lu: Lu32,
    psi: f64,
    q: Matrix3<f64>,
    qt: Matrix3<f64>,
    /// The twelve unit motions of that placement through its factorisation,
    /// `S_k⁻¹ B_k`, once a motion solve has asked for them ([`super::motion`]).
    unit: OnceLock<Mat<f64>>,
}

/// `x ↦ A_ss x − A_sw A_ww⁻¹ A_ws x` in double precision, never formed (the
/// wall part is two thin products and the wall's triangular solves).
pub(super) struct SchurOperator<'a> {
    s: &'a SwimmerMatrix<'a>,
    wall: Option<(&'a ChannelWall, &'a Mat<f64>, &'a Mat<f64>)>,
}

impl Operator for SchurOperator<'_> {
    fn dim(&self) -> usize {
        self.s.dim()
    }
    fn apply(&self, x: faer::MatRef<'_, f64>, mut y: faer::MatMut<'_, f64>) {
        self.s.apply(x, y.as_mut());
        if let Some((c, a_sw, a_ws)) = self.wall {
            let mut t = a_ws * x;
            c.wall_solve(&mut t);
            subtract_product(y.as_mut(), a_sw.as_ref(), t.as_ref());
        }
        crate::zeroupper();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Body;
    use crate::geometry::mesh::body_surface;

    #[test]
    fn a_block_written_into_kept_storage_equals_a_fresh_one() {
        // Every entry is overwritten: storage full of NaN gives the fresh
        // assembly bit for bit; storage of the wrong shape is replaced.
        let a = body_surface(&Body::sphere(1.0).unwrap(), 0.4);
        let b: Vec<Panel> = a
            .iter()
            .map(|p| p.transformed(&Matrix3::identity(), &nalgebra::Vector3::new(2.0, 0.1, 0.0)))
            .collect();
        let (a, b): (Vec<&Panel>, Vec<&Panel>) = (a.iter().collect(), b.iter().collect());
        let fresh = assembled(&Oseen, &a, &b, false, None);
        let (r, c) = (3 * a.len(), 3 * b.len());
        let nan = Mat::from_fn(r, c, |_, _| f64::NAN);
        assert_eq!(assembled(&Oseen, &a, &b, false, Some(nan)), fresh);
        let wrong = Mat::from_fn(r + 3, c, |_, _| f64::NAN);
        assert_eq!(assembled(&Oseen, &a, &b, false, Some(wrong)), fresh);
        assert!(fresh.norm_l2() > 0.0 && fresh.norm_l2().is_finite());
    }
}
