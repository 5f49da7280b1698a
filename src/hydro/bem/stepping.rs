//! True time stepping of the swimmer relative to fixed surroundings — free
//! space, a channel, or a plane wall — the paper's moving-mesh run
//! (section II.B) without a volume mesh.
//!
//! The swimmer (body and tail) moves relative to the fixed lab frame, so its
//! resistance depends on its lab position and orientation as well as on its
//! tail phase, and is re-solved at every integrator stage.
//!
//! * Free space: the swimmer's own single-layer system (Oseen kernel).
//! * Plane wall: the same with Blake's kernel ([`PlaneWall`]): the wall
//!   needs no mesh, and the system stays the swimmer's size.
//! * Channel: only the swimmer's rows and columns change; with the unknowns
//!   split into swimmer `s` and wall `w`,
//!
//! ```text
//! [A_ss A_sw] [f_s]   [u_s]
//! [A_ws A_ww] [f_w] = [ 0 ],   (A_ss − A_sw A_ww⁻¹ A_ws) f_s = u_s,
//! ```
//! so `A_ww` is assembled and LU-factored once, and each configuration costs
//! the swimmer blocks, `n_w`-sized triangular solves and an `n_s` LU.
//!
//! How each configuration's system is solved ([`StepSolve`]): by default the
//! Schur complement is formed and LU-factored in single precision and used
//! as the preconditioner of GMRES on the double-precision operator
//! ([`super::mixed`]): half the floating-point cost, the double-precision
//! answer to [`MIXED_TOL`]. If that factorisation is refused or GMRES does
//! not converge in [`MIXED_MAX_ITERATIONS`], the configuration is solved by
//! the double-precision LU (`StepSolve::Double`, the reference).

use super::gmres::{GmresOptions, Operator, gmres};
use super::mixed::{Lu32, Turned, low_rank_rows, to_f32};
use super::{Oseen, PlaneWall, Role, assemble_block, unit_motion};
use crate::error::{Error, Result};
use crate::geometry::Swimmer;
use crate::geometry::mesh::Panel;
use crate::hydro::bem::swimmer::{
    ChannelSpec, MeshOptions, WallSpec, check_channel, check_wall, scene,
};
use crate::hydro::{Configuration, GrandResistance, Hydrodynamics, Matrix12, rot_x};
use faer::Mat;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A channel's swimmer–wall blocks `(A_sw, A_ws)`.
type Coupling = (Mat<f64>, Mat<f64>);

/// How each configuration's linear system is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StepSolve {
    /// Single-precision LU of the (Schur-complemented) system as the
    /// preconditioner of double-precision GMRES, falling back to
    /// [`StepSolve::Double`] when it fails (default).
    #[default]
    Mixed,
    /// Double-precision LU (the reference).
    Double,
}

/// Relative residual `‖b − A x‖/‖b‖` the mixed-precision solve reaches in
/// every column. The double-precision LU's own residual is ~1e-15; at 1e-11
/// the resistance differs from it by ≲ κ·1e-11 ≈ 1e-8 relative (κ ≈ 10³ for
/// these single-layer systems), far below the integrator's tolerance.
pub const MIXED_TOL: f64 = 1e-11;

/// GMRES steps allowed before the mixed solve gives up and the
/// double-precision LU is used (3–5 are typical: each step gains κ·u₃₂ ≈ 1e-4).
pub const MIXED_MAX_ITERATIONS: usize = 15;

/// Counters of the stepper's solves (shared across threads).
#[derive(Debug, Default)]
pub struct SolveCounters {
    /// Configurations solved.
    pub solves: AtomicUsize,
    /// GMRES steps of the mixed-precision solves, summed.
    pub iterations: AtomicUsize,
    /// Configurations that fell back to the double-precision LU.
    pub fallbacks: AtomicUsize,
    /// Single-precision preconditioners built.
    pub built: AtomicUsize,
    /// Configurations solved with a kept preconditioner.
    pub reused: AtomicUsize,
}

/// What the stepper's solves took, for reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct SolveSummary {
    /// `"mixed"` or `"double"` ([`StepSolve`]).
    pub method: &'static str,
    /// Configurations solved (repeated configurations are solved once).
    pub solves: usize,
    /// Single-precision preconditioners built (mixed).
    pub preconditioners_built: usize,
    /// GMRES steps in all (mixed).
    pub gmres_steps: usize,
    /// Configurations that fell back to the double-precision LU.
    pub fallbacks: usize,
}

impl std::fmt::Display for SolveSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.method {
            "mixed" => write!(
                f,
                "{} configurations in mixed precision ({} single-precision LUs, {:.1} GMRES steps each, {} fell back to the double-precision LU)",
                self.solves,
                self.preconditioners_built,
                self.gmres_steps as f64 / self.solves.max(1) as f64,
                self.fallbacks
            ),
            _ => write!(
                f,
                "{} configurations by the double-precision LU",
                self.solves
            ),
        }
    }
}

impl Stepper {
    /// The counters so far as a [`SolveSummary`].
    pub fn summary(&self) -> SolveSummary {
        let c = &self.counters;
        let get = |a: &AtomicUsize| a.load(Ordering::Relaxed);
        SolveSummary {
            method: match self.solve {
                StepSolve::Mixed => "mixed",
                StepSolve::Double => "double",
            },
            solves: get(&c.solves),
            preconditioners_built: get(&c.built),
            gmres_steps: get(&c.iterations),
            fallbacks: get(&c.fallbacks),
        }
    }
}

/// A channel's wall, assembled and factored once.
struct ChannelWall {
    panels: Vec<Panel>,
    /// The LU factors rounded to single precision (same permutation).
    lu32: Lu32,
    lu: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    radius: f64,
    axis: (f64, f64),
    /// Axial range of the channel (lab frame).
    ends: (f64, f64),
}

/// What the swimmer moves through.
enum Surroundings {
    Free,
    Channel(Box<ChannelWall>),
    Wall(PlaneWall),
}

/// Boundary-integral model whose resistance depends on where the swimmer
/// is relative to its fixed surroundings (lab frame = swimmer frame at
/// `t = 0`, where a channel or a wall was placed by its spec).
pub struct Stepper {
    body: Vec<Panel>,
    tail0: Vec<Panel>,
    /// The body's and the tail's own single-layer blocks at the reference
    /// placement (free space and channels: the Oseen kernel is invariant
    /// under rigid motions, `G(Qd) = Q G(d) Qᵀ`, so a part's own block in
    /// any placement is this one turned block by block). `None` above a
    /// plane wall, whose image makes them depend on the placement.
    own: Option<[Mat<f64>; 2]>,
    surroundings: Surroundings,
    mu: f64,
    /// Smallest gap allowed between the swimmer and a wall (or a channel's
    /// open end): for a channel, half the wall's panel size; for a plane
    /// wall, each swimmer panel must stay one of its own sizes from the
    /// plane (where the sphere–wall test is within 0.3 %). 0 in free space.
    pub min_clearance: f64,
    /// Unknowns of the full system.
    pub unknowns: usize,
    /// Seconds spent meshing (and factoring a channel's wall).
    pub setup_seconds: f64,
    /// How each configuration is solved (default [`StepSolve::Mixed`]).
    pub solve: StepSolve,
    /// What the solves took.
    pub counters: SolveCounters,
    /// The last configuration solved and its resistance: the integrator's
    /// last stage of a step and the sample taken there are the same
    /// configuration (up to the quaternion's renormalisation), solved once.
    last: Mutex<Option<(Configuration, GrandResistance)>>,
    /// The last single-precision preconditioner built ([`Kept`]).
    preconditioner: Mutex<Option<Kept>>,
}

/// Two configurations closer than this (position relative to the swimmer's
/// reference size, quaternion components, phase in rad) are the same: the
/// resistance is smooth in them, so the cached one differs by ~1e-14.
const SAME_CONFIGURATION: f64 = 1e-13;

/// The former name of [`Stepper`], when only channels were stepped.
pub type ChannelStepper = Stepper;

impl Stepper {
    /// Mesh the swimmer and the channel, factor the wall block (the
    /// signature of the channel-only stepper; see [`Stepper::with`]).
    pub fn new(
        swimmer: &Swimmer,
        mu: f64,
        mesh: &MeshOptions,
        channel: &ChannelSpec,
    ) -> Result<Self> {
        Self::with(swimmer, mu, mesh, Some(channel), None)
    }

    /// Mesh the swimmer in free space, in a channel (factoring its wall), or
    /// above a plane wall. A channel and a wall together are refused.
    pub fn with(
        swimmer: &Swimmer,
        mu: f64,
        mesh: &MeshOptions,
        channel: Option<&ChannelSpec>,
        wall: Option<&WallSpec>,
    ) -> Result<Self> {
        let t = std::time::Instant::now();
        if channel.is_some() && wall.is_some() {
            return Err(Error::input(
                "wall",
                "a plane wall and a channel together are not supported: give [wall] or [channel]",
            ));
        }
        let s = scene(swimmer, mesh, channel, 0.0)?;
        let part = |r: Role| s.surface(r).map(|w| w.panels.clone()).unwrap_or_default();
        let (body, tail0) = (part(Role::Body), part(Role::Tail));
        let mut unknowns = 3 * (body.len() + tail0.len());
        let (surroundings, min_clearance) = match (channel, wall) {
            (Some(channel), _) => {
                let g = check_channel(swimmer, channel)?;
                let wall = part(Role::ChannelWall);
                unknowns += 3 * wall.len();
                let wrefs: Vec<&Panel> = wall.iter().collect();
                let mut lu = assemble_block(&Oseen, &wrefs, &wrefs, true);
                let n = lu.nrows();
                let par = faer::get_global_parallelism();
                let mut perm = vec![0usize; n];
                let mut perm_inv = vec![0usize; n];
                let mut mem = MemBuffer::new(factor::lu_in_place_scratch::<usize, f64>(
                    n,
                    n,
                    par,
                    Default::default(),
                ));
                factor::lu_in_place(
                    lu.as_mut(),
                    &mut perm,
                    &mut perm_inv,
                    par,
                    MemStack::new(&mut mem),
                    Default::default(),
                );
                let min_clearance = 0.5 * wall.iter().map(|p| p.size).fold(f64::INFINITY, f64::min);
                let lu32 = Lu32::from_factors(to_f32(lu.as_ref()), perm.clone(), perm_inv.clone());
                (
                    Surroundings::Channel(Box::new(ChannelWall {
                        panels: wall,
                        lu32,
                        lu,
                        perm,
                        perm_inv,
                        radius: 0.5 * channel.diameter,
                        axis: (channel.offset[0], channel.offset[1]),
                        ends: (g.start, g.end),
                    })),
                    min_clearance,
                )
            }
            (None, Some(w)) => {
                let k = check_wall(swimmer, w)?;
                let big = body
                    .iter()
                    .chain(&tail0)
                    .map(|p| p.size)
                    .fold(0.0, f64::max);
                (Surroundings::Wall(k), big)
            }
            (None, None) => (Surroundings::Free, 0.0),
        };
        let own = match surroundings {
            Surroundings::Wall(_) => None,
            _ => {
                let b: Vec<&Panel> = body.iter().collect();
                let t: Vec<&Panel> = tail0.iter().collect();
                Some([
                    assemble_block(&Oseen, &b, &b, true),
                    assemble_block(&Oseen, &t, &t, true),
                ])
            }
        };
        Ok(Stepper {
            body,
            tail0,
            own,
            surroundings,
            mu,
            min_clearance,
            unknowns,
            setup_seconds: t.elapsed().as_secs_f64(),
            solve: StepSolve::default(),
            counters: SolveCounters::default(),
            last: Mutex::new(None),
            preconditioner: Mutex::new(None),
        })
    }

    /// The plane wall, if the swimmer moves above one.
    pub fn wall(&self) -> Option<&PlaneWall> {
        match &self.surroundings {
            Surroundings::Wall(w) => Some(w),
            _ => None,
        }
    }

    /// The moved swimmer (body and tail panels, any tilt) must keep
    /// [`Self::min_clearance`] from a channel's wall and stay inside its
    /// length, or keep every panel one panel size above a plane wall;
    /// otherwise the configuration is a contact ([`Error::Contact`]).
    fn check_clearance(&self, sw: &[&Panel]) -> Result<()> {
        match &self.surroundings {
            Surroundings::Free => Ok(()),
            Surroundings::Wall(w) => {
                let (mut gap, mut worst) = (f64::INFINITY, f64::INFINITY);
                for p in sw {
                    let h = w.height(&p.point);
                    gap = gap.min(h);
                    worst = worst.min(h - p.size);
                }
                if worst.is_nan() || worst < 0.0 {
                    return Err(Error::Contact(format!(
                        "the swimmer came within {gap:.4e} of the plane wall (minimum clearance: every panel one panel size from the wall, here up to {:.4e}; refine the mesh to go closer)",
                        self.min_clearance
                    )));
                }
                Ok(())
            }
            Surroundings::Channel(c) => {
                let (mut gap, mut lo, mut hi) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY);
                for p in sw {
                    let off = (p.point.y - c.axis.0).hypot(p.point.z - c.axis.1);
                    gap = gap.min(c.radius - off - p.size);
                    lo = lo.min(p.point.x - p.size);
                    hi = hi.max(p.point.x + p.size);
                }
                if gap.is_nan() || gap < self.min_clearance {
                    return Err(Error::Contact(format!(
                        "the swimmer came within {gap:.4e} of the channel wall (minimum clearance {:.4e}, half the wall's panel size)",
                        self.min_clearance
                    )));
                }
                let (a, b) = c.ends;
                if lo < a + self.min_clearance || hi > b - self.min_clearance {
                    let (side, x, end) = if lo < a + self.min_clearance {
                        ("−x", lo, a)
                    } else {
                        ("+x", hi, b)
                    };
                    return Err(Error::Contact(format!(
                        "the swimmer reached the channel's {side} end (x = {x:.4e}, end at {end:.4e}): lengthen the channel or run fewer periods"
                    )));
                }
                Ok(())
            }
        }
    }

    /// The swimmer's single-layer blocks: `A_ss` with the surroundings'
    /// kernel and, with a channel, `A_sw` and `A_ws` (Oseen). `nb` body
    /// panels come first in `sw`; `q` and `qt` turn the body and the tail
    /// from their reference placement.
    fn blocks(
        &self,
        sw: &[&Panel],
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
    ) -> (Mat<f64>, Option<Coupling>) {
        let ss = match (&self.surroundings, &self.own) {
            (Surroundings::Wall(w), _) => assemble_block(w, sw, sw, true),
            (_, None) => assemble_block(&Oseen, sw, sw, true),
            (_, Some([b0, t0])) => {
                let (b, t) = sw.split_at(nb);
                let (nb3, n) = (3 * nb, 3 * sw.len());
                let mut ss = Mat::<f64>::zeros(n, n);
                turned_into(ss.as_mut().submatrix_mut(0, 0, nb3, nb3), b0, q);
                turned_into(
                    ss.as_mut().submatrix_mut(nb3, nb3, n - nb3, n - nb3),
                    t0,
                    qt,
                );
                ss.as_mut()
                    .submatrix_mut(0, nb3, nb3, n - nb3)
                    .copy_from(assemble_block(&Oseen, b, t, false));
                ss.as_mut()
                    .submatrix_mut(nb3, 0, n - nb3, nb3)
                    .copy_from(assemble_block(&Oseen, t, b, false));
                ss
            }
        };
        match &self.surroundings {
            Surroundings::Channel(c) => {
                let wall: Vec<&Panel> = c.panels.iter().collect();
                (
                    ss,
                    Some((
                        assemble_block(&Oseen, sw, &wall, false),
                        assemble_block(&Oseen, &wall, sw, false),
                    )),
                )
            }
            _ => (ss, None),
        }
    }

    /// Solve the swimmer's (Schur-complemented, with a channel) system for
    /// the columns of `rhs` in place, by [`Self::solve`].
    fn solve_system(
        &self,
        sw: &[&Panel],
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
        rhs: &mut Mat<f64>,
    ) -> Result<()> {
        let (mut s, coupling) = self.blocks(sw, nb, q, qt);
        self.counters.solves.fetch_add(1, Ordering::Relaxed);
        if self.solve == StepSolve::Mixed {
            match self.solve_mixed(&s, coupling.as_ref(), rhs, nb, q, qt) {
                Ok(x) => {
                    *rhs = x;
                    return Ok(());
                }
                Err(Error::Singular(_) | Error::NoConvergence(_)) => {
                    self.counters.fallbacks.fetch_add(1, Ordering::Relaxed);
                }
                Err(e) => return Err(e),
            }
        }
        if let (Surroundings::Channel(c), Some((a_sw, a_ws))) = (&self.surroundings, coupling) {
            // Schur complement S = A_ss − A_sw A_ww⁻¹ A_ws.
            let mut y = a_ws;
            c.wall_solve(&mut y);
            faer::linalg::matmul::matmul(
                s.as_mut(),
                faer::Accum::Add,
                a_sw.as_ref(),
                y.as_ref(),
                -1.0,
                faer::get_global_parallelism(),
            );
        }
        super::solve_in_place(&mut s, rhs)
    }

    /// The mixed-precision solve ([`super::mixed`]): GMRES on the `f64`
    /// operator, preconditioned by the single-precision LU of the Schur
    /// complement — the last one built, turned to the current placement,
    /// while the tail has turned less than [`REUSE_PHASE`] relative to the
    /// body since, and converging within [`REUSE_MAX_ITERATIONS`]; a new one
    /// otherwise.
    #[allow(clippy::too_many_arguments)]
    fn solve_mixed(
        &self,
        s: &Mat<f64>,
        coupling: Option<&Coupling>,
        rhs: &Mat<f64>,
        nb: usize,
        q: &Matrix3<f64>,
        qt: &Matrix3<f64>,
    ) -> Result<Mat<f64>> {
        let wall = match (&self.surroundings, coupling) {
            (Surroundings::Channel(c), Some((a_sw, a_ws))) => Some((&**c, a_sw, a_ws)),
            _ => None,
        };
        let op = SchurOperator { s, wall };
        let mut kept = self.preconditioner.lock().map_err(|_| {
            Error::NonFinite("time-stepping preconditioner (a solve panicked)".into())
        })?;
        // The relative phase of the tail: the one thing a turn of the whole
        // swimmer does not carry over exactly.
        let psi = relative_phase(q, qt);
        if let Some(k) = kept.as_ref() {
            let d = (psi - k.psi).rem_euclid(std::f64::consts::TAU);
            if d.min(std::f64::consts::TAU - d) <= REUSE_PHASE {
                let m = Turned {
                    lu: &k.lu,
                    nb,
                    body: q * k.q.transpose(),
                    tail: qt * k.qt.transpose(),
                };
                match self.refine(&op, &m, rhs, REUSE_MAX_ITERATIONS) {
                    Ok(x) => {
                        self.counters.reused.fetch_add(1, Ordering::Relaxed);
                        return Ok(x);
                    }
                    Err(Error::NoConvergence(_)) => {}
                    Err(e) => return Err(e),
                }
            }
        }
        let lu = self.build_preconditioner(s, coupling)?;
        let m = Turned {
            lu: &lu,
            nb,
            body: Matrix3::identity(),
            tail: Matrix3::identity(),
        };
        let x = self.refine(&op, &m, rhs, MIXED_MAX_ITERATIONS)?;
        *kept = Some(Kept {
            lu,
            psi,
            q: *q,
            qt: *qt,
        });
        Ok(x)
    }

    /// GMRES from the preconditioned right-hand side to [`MIXED_TOL`].
    fn refine(
        &self,
        op: &SchurOperator<'_>,
        m: &Turned<'_>,
        rhs: &Mat<f64>,
        max_iterations: usize,
    ) -> Result<Mat<f64>> {
        let mut x = rhs.clone();
        super::gmres::Preconditioner::solve(m, x.as_mut());
        let st = gmres(
            op,
            m,
            rhs.as_ref(),
            x.as_mut(),
            &GmresOptions {
                tol: MIXED_TOL,
                restart: max_iterations,
                max_iterations,
            },
        );
        let st = st?;
        self.counters
            .iterations
            .fetch_add(st.iterations, Ordering::Relaxed);
        Ok(x)
    }

    /// The Schur complement formed (the wall term through a low-rank `A_ws`
    /// when it is accurate to [`WALL_RANK_TOL`]) and LU-factored in `f32`.
    fn build_preconditioner(&self, s: &Mat<f64>, coupling: Option<&Coupling>) -> Result<Lu32> {
        self.counters.built.fetch_add(1, Ordering::Relaxed);
        let par = faer::get_global_parallelism();
        let mut s32 = to_f32(s.as_ref());
        if let (Surroundings::Channel(c), Some((a_sw, a_ws))) = (&self.surroundings, coupling) {
            let a_sw32 = to_f32(a_sw.as_ref());
            match low_rank_rows(a_ws, WALL_RANK, WALL_RANK_TOL) {
                // S −= (A_sw A_ww⁻¹ Q) P with A_ws ≈ Q P.
                Some((mut q, p)) => {
                    c.lu32.solve_f32(q.as_mut());
                    let u = &a_sw32 * &q;
                    faer::linalg::matmul::matmul(
                        s32.as_mut(),
                        faer::Accum::Add,
                        u.as_ref(),
                        p.as_ref(),
                        -1.0f32,
                        par,
                    );
                }
                None => {
                    let mut y = to_f32(a_ws.as_ref());
                    c.lu32.solve_f32(y.as_mut());
                    faer::linalg::matmul::matmul(
                        s32.as_mut(),
                        faer::Accum::Add,
                        a_sw32.as_ref(),
                        y.as_ref(),
                        -1.0f32,
                        par,
                    );
                }
            }
            crate::zeroupper();
        }
        Lu32::factor(s32)
    }
}

/// Rank of the wall coupling kept in the single-precision preconditioner
/// (the channel wall is far from the swimmer, so `A_ws` is numerically low
/// rank: for the base case in its 10 × 10 channel, 101 singular values above
/// 1e-6 of the largest among 600).
const WALL_RANK: usize = 160;

/// Relative Frobenius error of the low-rank `A_ws` accepted in the
/// preconditioner: comparable with the single-precision LU's own error
/// (κ·u₃₂ ≈ 1e-5), so GMRES still refines in one or two steps.
const WALL_RANK_TOL: f64 = 1e-6;

/// The tail's phase relative to the body from the two parts' rotations
/// (`qt = q R_x(ψ)`).
fn relative_phase(q: &Matrix3<f64>, qt: &Matrix3<f64>) -> f64 {
    let r = q.transpose() * qt;
    r[(2, 1)].atan2(r[(1, 1)])
}

/// A preconditioner built at an earlier placement, with the parts'
/// rotations then.
struct Kept {
    lu: Lu32,
    psi: f64,
    q: Matrix3<f64>,
    qt: Matrix3<f64>,
}

/// How far (rad) the tail may have turned relative to the body since the
/// kept preconditioner was built. A turn of the whole swimmer is carried
/// over exactly (the free-space blocks turn with it); what changes is the
/// body–tail coupling. Integrator stages 0.03–0.07 rad apart then reuse it
/// (base case in its channel, one period: 34 built, 81 reused at 5 GMRES
/// steps each, 21 s; with 0.04 rad 51 built, 20–21 s; with 0.2 rad 18
/// built, 22 s; without reuse 24 s: the machine's spread is ±1.5 s).
const REUSE_PHASE: f64 = 0.08;

/// GMRES steps allowed with a kept preconditioner before a new one is built.
const REUSE_MAX_ITERATIONS: usize = 6;

/// `dst[i, j] = Q src[i, j] Qᵀ` for every 3×3 block (a part's own block
/// moved rigidly by the rotation `Q`), in parallel by block columns.
fn turned_into(dst: faer::MatMut<'_, f64>, src: &Mat<f64>, q: &Matrix3<f64>) {
    let n = src.nrows() / 3;
    dst.par_col_chunks_mut(3)
        .enumerate()
        .for_each(|(j, mut cols)| {
            crate::zeroupper();
            for i in 0..n {
                let m = Matrix3::from_fn(|r, c| src[(3 * i + r, 3 * j + c)]);
                let t = q * m * q.transpose();
                for r in 0..3 {
                    for c in 0..3 {
                        cols[(3 * i + r, c)] = t[(r, c)];
                    }
                }
            }
        });
}

/// `x ↦ A_ss x − A_sw A_ww⁻¹ A_ws x` in double precision, never formed (the
/// wall part is two thin products and the wall's triangular solves).
struct SchurOperator<'a> {
    s: &'a Mat<f64>,
    wall: Option<(&'a ChannelWall, &'a Mat<f64>, &'a Mat<f64>)>,
}

impl Operator for SchurOperator<'_> {
    fn dim(&self) -> usize {
        self.s.nrows()
    }
    fn apply(&self, x: faer::MatRef<'_, f64>, mut y: faer::MatMut<'_, f64>) {
        let par = faer::get_global_parallelism();
        faer::linalg::matmul::matmul(
            y.as_mut(),
            faer::Accum::Replace,
            self.s.as_ref(),
            x,
            1.0,
            par,
        );
        if let Some((c, a_sw, a_ws)) = self.wall {
            let mut t = a_ws * x;
            c.wall_solve(&mut t);
            faer::linalg::matmul::matmul(
                y.as_mut(),
                faer::Accum::Add,
                a_sw.as_ref(),
                t.as_ref(),
                -1.0,
                par,
            );
        }
        crate::zeroupper();
    }
}

impl ChannelWall {
    fn wall_solve(&self, rhs: &mut Mat<f64>) {
        let par = faer::get_global_parallelism();
        let n = self.lu.nrows();
        let mut mem = MemBuffer::new(solve::solve_in_place_scratch::<usize, f64>(
            n,
            rhs.ncols(),
            par,
        ));
        let p = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, n);
        let lu = self.lu.as_ref();
        solve::solve_in_place_with_conj(
            lu,
            lu,
            p,
            faer::Conj::No,
            rhs.as_mut(),
            par,
            MemStack::new(&mut mem),
        );
    }
}

impl Hydrodynamics for Stepper {
    fn resistance(&self, config: &Configuration) -> Result<GrandResistance> {
        let cached = self.last.lock().ok().and_then(|l| {
            l.as_ref()
                .filter(|(c, _)| self.same(c, config))
                .map(|(_, r)| *r)
        });
        if let Some(r) = cached {
            return Ok(r);
        }
        let r = self.solve_configuration(config)?;
        if let Ok(mut l) = self.last.lock() {
            *l = Some((*config, r));
        }
        Ok(r)
    }

    fn name(&self) -> String {
        "bem-time-stepping".into()
    }
}

impl Stepper {
    /// Whether two configurations are the same to [`SAME_CONFIGURATION`].
    fn same(&self, a: &Configuration, b: &Configuration) -> bool {
        let scale = self
            .body
            .iter()
            .map(|p| p.point.norm())
            .fold(1e-300, f64::max);
        (a.position - b.position).norm() <= SAME_CONFIGURATION * scale
            && (a.orientation.coords - b.orientation.coords).norm() <= SAME_CONFIGURATION
            && (a.tail_phase - b.tail_phase).abs() <= SAME_CONFIGURATION
    }

    /// Place the panels, check the clearance, solve the 12 unit motions and
    /// sum the forces and torques: the swimmer-frame grand resistance.
    fn solve_configuration(&self, config: &Configuration) -> Result<GrandResistance> {
        crate::zeroupper();
        let q: Matrix3<f64> = config.orientation.to_rotation_matrix().into_inner();
        let r = config.position;
        let tail_rot = q * rot_x(config.tail_phase);
        let body: Vec<Panel> = self.body.iter().map(|p| p.transformed(&q, &r)).collect();
        let tail: Vec<Panel> = self
            .tail0
            .iter()
            .map(|p| p.transformed(&tail_rot, &r))
            .collect();
        let sw: Vec<&Panel> = body.iter().chain(tail.iter()).collect();
        self.check_clearance(&sw)?;
        let ns = sw.len();
        let nb = body.len();
        let mut rhs = Mat::<f64>::zeros(3 * ns, 12);
        for (j, p) in sw.iter().enumerate() {
            let part = if j < nb { 0 } else { 1 };
            for k in 0..6 {
                let u = unit_motion(k, &(p.point - r));
                for c in 0..3 {
                    rhs[(3 * j + c, 6 * part + k)] = u[c];
                }
            }
        }
        self.solve_system(&sw, nb, &q, &tail_rot, &mut rhs)?;
        let mut lab = Matrix12::zeros();
        for (j, p) in sw.iter().enumerate() {
            let part = if j < nb { 0 } else { 1 };
            let arm = p.moment - r * p.area;
            for col in 0..12 {
                let f = Vector3::new(
                    rhs[(3 * j, col)],
                    rhs[(3 * j + 1, col)],
                    rhs[(3 * j + 2, col)],
                );
                let fo = f * p.area;
                let to = arm.cross(&f);
                for c in 0..3 {
                    lab[(6 * part + c, col)] += self.mu * fo[c];
                    lab[(6 * part + 3 + c, col)] += self.mu * to[c];
                }
            }
        }
        if lab.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite("time-stepping resistance".into()));
        }
        // Swimmer-frame resistance: R_sw = Qᵀ R_lab Q with Q = diag(q ×4).
        let mut big = Matrix12::zeros();
        for k in 0..4 {
            big.fixed_view_mut::<3, 3>(3 * k, 3 * k).copy_from(&q);
        }
        Ok(GrandResistance(big.transpose() * lab * big))
    }
}
