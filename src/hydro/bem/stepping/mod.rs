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
//!
//! A trajectory needs only the force-free motion at each stage, not the
//! resistance: [`Hydrodynamics::force_free`] solves one system for the
//! densities and the free velocities together (`stepping/motion.rs`), one right-hand
//! side instead of the resistance's twelve; the resistance stays for
//! everything else and as the motion's fallback.

mod matrix;
mod motion;
mod stage;
mod start;

use super::mixed::{Lu, Lu32};
use super::{Oseen, PlaneWall, Role, assemble_block, unit_motion};
use crate::error::{Error, Result};
use crate::geometry::Swimmer;
use crate::geometry::mesh::Panel;
use crate::hydro::bem::swimmer::{ChannelSpec, MeshOptions, WallSpec, check_channel, check_wall};
use crate::hydro::{
    Configuration, ForceFree, GrandResistance, Hydrodynamics, Matrix12, Motion, rot_x, skew,
};
use faer::Mat;
use nalgebra::{Matrix3, Vector3};
pub use stage::KEPT;
use stage::Kept;
pub use start::GUESS_POINTS;
use start::Solved;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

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

/// Relative residual of the whole motion system (densities and free
/// velocities, `stepping/motion.rs`) that a force-free motion is solved to.
/// The motion only feeds the trajectory's integrator (and the samples it
/// reports), whose relative tolerance is 1e-5: 1e-9 keeps the velocities
/// four decades below it. Base case in its channel, one period, against
/// the motion solved to [`MIXED_TOL`] (every CSV column, relative to its
/// largest value): velocities within 5e-9, positions 2e-9 (5e-12 body
/// lengths), the parts' forces and torques within 5e-8 (2e-9 of the
/// force's largest component), in 246 GMRES steps instead of 332.
pub const MOTION_TOL: f64 = 1e-9;

/// Settings of the mixed-precision solve (defaults: [`MIXED_TOL`],
/// [`MOTION_TOL`], [`MIXED_MAX_ITERATIONS`], [`REUSE_PHASE`],
/// [`REUSE_MAX_ITERATIONS`], [`GUESS_POINTS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixedOptions {
    /// Relative residual GMRES reaches in every column (resistances).
    pub tol: f64,
    /// Relative residual of a force-free motion's system.
    pub motion_tol: f64,
    /// GMRES steps with a new preconditioner before the configuration falls
    /// back to the double-precision LU.
    pub max_iterations: usize,
    /// Largest turn (rad) of the tail relative to the body since the kept
    /// preconditioner was built for it to be reused (negative: never).
    pub reuse_phase: f64,
    /// GMRES steps with a kept preconditioner before a new one is built.
    pub reuse_max_iterations: usize,
    /// Solved motions interpolated in tail phase for the start of a motion
    /// solve with a kept preconditioner (`stepping/start.rs`; 0: start from
    /// the preconditioned right-hand side, or from a nearly equal
    /// configuration solved just before).
    pub guess_points: usize,
}

impl Default for MixedOptions {
    fn default() -> Self {
        MixedOptions {
            tol: MIXED_TOL,
            motion_tol: MOTION_TOL,
            max_iterations: MIXED_MAX_ITERATIONS,
            reuse_phase: REUSE_PHASE,
            reuse_max_iterations: REUSE_MAX_ITERATIONS,
            guess_points: GUESS_POINTS,
        }
    }
}

/// How far (rad) the tail may have turned relative to the body since the
/// kept preconditioner was built. A turn of the whole swimmer is carried
/// over exactly (the free-space blocks turn with it); what changes is the
/// body–tail coupling: its change `Δ` preconditioned, `S₀⁻¹ Δ`, has 28
/// singular values above 1e-2 at 0.08 rad, 46 at 0.2 rad, 58 at 0.4 rad
/// (base case, free space), so GMRES takes more steps the farther it is.
/// With the one-right-hand-side motion solve (`stepping/motion.rs`) a step is a
/// matrix–vector product, cheap next to a single-precision factorisation
/// (a few per cent of one), and a wide window pays: fewer preconditioners
/// built (33 at 0.08 rad, 9 at 0.4 rad, 7 at 0.8 rad for the base case's
/// period in its channel) for more GMRES steps, the least time near
/// 0.4 rad (the runs: `docs/numerics/performance-notes.md`).
pub const REUSE_PHASE: f64 = 0.4;

/// GMRES steps allowed with a kept preconditioner before a new one is
/// built (at 0.4 rad from it, 7–12 are typical).
pub const REUSE_MAX_ITERATIONS: usize = 16;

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
    /// Nanoseconds assembling the blocks that change with the placement.
    pub assembly_ns: AtomicU64,
    /// Nanoseconds building preconditioners (and double-precision LUs).
    pub factor_ns: AtomicU64,
    /// Nanoseconds in GMRES (operator applications and preconditioning).
    pub gmres_ns: AtomicU64,
}

impl SolveCounters {
    /// Add the time since `t0` to `counter`.
    pub(crate) fn time(counter: &AtomicU64, t0: std::time::Instant) {
        let ns = u64::try_from(t0.elapsed().as_nanos()).unwrap_or(u64::MAX);
        counter.fetch_add(ns, Ordering::Relaxed);
    }
}

/// What the stepper's solves took, for reports.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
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
    /// Wall-clock seconds assembling the blocks that change with the
    /// placement (body–tail, swimmer–wall, the parts' own blocks turned).
    pub assembly_seconds: f64,
    /// Seconds forming and factoring the preconditioners (mixed) or the
    /// double-precision LUs.
    pub factorisation_seconds: f64,
    /// Seconds in GMRES: operator applications and preconditioner solves.
    pub gmres_seconds: f64,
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
            )?,
            _ => write!(
                f,
                "{} configurations by the double-precision LU",
                self.solves
            )?,
        }
        write!(
            f,
            "; assembly {:.2} s, factorisations {:.2} s, GMRES {:.2} s",
            self.assembly_seconds, self.factorisation_seconds, self.gmres_seconds
        )
    }
}

impl Stepper {
    /// The counters so far as a [`SolveSummary`].
    pub fn summary(&self) -> SolveSummary {
        let c = &self.counters;
        let get = |a: &AtomicUsize| a.load(Ordering::Relaxed);
        let seconds = |a: &AtomicU64| a.load(Ordering::Relaxed) as f64 * 1e-9;
        SolveSummary {
            method: match self.solve {
                StepSolve::Mixed => "mixed",
                StepSolve::Double => "double",
            },
            solves: get(&c.solves),
            preconditioners_built: get(&c.built),
            gmres_steps: get(&c.iterations),
            fallbacks: get(&c.fallbacks),
            assembly_seconds: seconds(&c.assembly_ns),
            factorisation_seconds: seconds(&c.factor_ns),
            gmres_seconds: seconds(&c.gmres_ns),
        }
    }
}

/// A channel's wall, assembled and factored once.
struct ChannelWall {
    panels: Vec<Panel>,
    /// The LU factors of `A_ww`.
    lu: Lu<f64>,
    /// The same factors rounded to single precision.
    lu32: Lu32,
    /// Radius.
    radius: f64,
    /// Axis offset `(y₀, z₀)`.
    axis: (f64, f64),
    /// Whether its ends are closed.
    capped: bool,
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
    /// The swimmer's shape (body and tail centreline), for the clearance
    /// rule's exact distances.
    shape: Swimmer,
    mu: f64,
    /// The smallest gap the mesh resolves where its panels are largest (the
    /// swimmer's largest panel above a plane wall, the wall's largest in a
    /// channel) by the one clearance rule ([`super::clearance`]: panels at
    /// most [`Self::gap_ratio`] of their gap); 0 in free space.
    pub min_clearance: f64,
    /// The largest panel size per unit gap the mesh resolves
    /// (`mesh.gap_ratio / mesh.refine`): a configuration whose swimmer comes
    /// closer to its surroundings than that is a contact.
    pub gap_ratio: f64,
    /// Unknowns of the full system.
    pub unknowns: usize,
    /// Seconds spent meshing (and factoring a channel's wall).
    pub setup_seconds: f64,
    /// How each configuration is solved (default [`StepSolve::Mixed`]).
    pub solve: StepSolve,
    /// Settings of the mixed-precision solve.
    pub mixed: MixedOptions,
    /// What the solves took.
    pub counters: SolveCounters,
    /// The last [`REMEMBERED`] configurations solved and their resistances:
    /// the integrator's last stage of a step and the sample taken there are
    /// the same configuration (up to the quaternion's renormalisation), with
    /// an interpolated sample solved between them; each is solved once.
    last: Mutex<std::collections::VecDeque<(Configuration, GrandResistance)>>,
    /// The same for force-free motions ([`Hydrodynamics::force_free`]).
    last_motion: Mutex<std::collections::VecDeque<(Configuration, ForceFree, Motion)>>,
    /// The last [`stage::KEPT`] single-precision preconditioners built.
    preconditioner: Mutex<Vec<Kept>>,
    /// The wall-side basis of the last low-rank `A_ws` (channel).
    wall_basis: Mutex<Option<Mat<f64>>>,
    /// The last configuration's blocks, to be overwritten by the next.
    store: Mutex<stage::BlockStore>,
    /// The last `start::HISTORY` motions solved, the newest last: configuration,
    /// problem, densities in the parts' own frames (body: `qᵀ f`, tail:
    /// `(q R_x(ψ))ᵀ f`) and free components — the starts of later solves
    /// (`stepping/start.rs`).
    last_density: Mutex<std::collections::VecDeque<Solved>>,
}

/// Configurations remembered with their resistances.
const REMEMBERED: usize = 4;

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
        // What the stepper holds (not the one-solve model's plan): refused
        // before anything is meshed if the machine cannot hold it.
        let counts = super::swimmer::moving_counts(swimmer, mesh, channel)?;
        super::plan::ResourcePlan::stepping(counts, KEPT).check()?;
        let s =
            super::swimmer::scene_for(swimmer, mesh, channel, 0.0, super::swimmer::Scope::Moving)?;
        let part = |r: Role| s.surface(r).map(|w| w.panels.clone()).unwrap_or_default();
        let (body, tail0) = (part(Role::Body), part(Role::Tail));
        let mut unknowns = 3 * (body.len() + tail0.len());
        let gap_ratio = super::clearance::resolved_ratio(mesh);
        let (surroundings, min_clearance) = match (channel, wall) {
            (Some(channel), _) => {
                let g = check_channel(swimmer, channel)?;
                let wall = part(Role::ChannelWall);
                unknowns += 3 * wall.len();
                let wrefs: Vec<&Panel> = wall.iter().collect();
                // A zero pivot means coincident wall panels (as in `solve_in_place`).
                let lu = Lu::factor_with(assemble_block(&Oseen, &wrefs, &wrefs, true), 1e-13)?;
                let min_clearance = wall.iter().map(|p| p.size).fold(0.0, f64::max) / gap_ratio;
                let lu32 = lu.rounded();
                (
                    Surroundings::Channel(Box::new(ChannelWall {
                        panels: wall,
                        lu32,
                        lu,
                        radius: 0.5 * channel.diameter,
                        axis: (channel.offset[0], channel.offset[1]),
                        capped: channel.capped,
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
                (Surroundings::Wall(k), big / gap_ratio)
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
            shape: swimmer.clone(),
            mu,
            min_clearance,
            gap_ratio,
            unknowns,
            setup_seconds: t.elapsed().as_secs_f64(),
            solve: StepSolve::default(),
            mixed: MixedOptions::default(),
            counters: SolveCounters::default(),
            last: Mutex::new(std::collections::VecDeque::new()),
            last_motion: Mutex::new(std::collections::VecDeque::new()),
            preconditioner: Mutex::new(Vec::new()),
            wall_basis: Mutex::new(None),
            store: Mutex::new(stage::BlockStore::default()),
            last_density: Mutex::new(std::collections::VecDeque::new()),
        })
    }

    /// The plane wall, if the swimmer moves above one.
    pub fn wall(&self) -> Option<&PlaneWall> {
        match &self.surroundings {
            Surroundings::Wall(w) => Some(w),
            _ => None,
        }
    }

    /// Whether `config` keeps the clearance (`check_clearance`)
    /// asks (a contact is `false`; no solve).
    /// Above a plane wall this moves only the panels' centres (no
    /// quadrature rules): cheap enough to scan a table's grid.
    pub fn admissible(&self, config: &Configuration) -> bool {
        let Surroundings::Wall(w) = &self.surroundings else {
            return self.place(config).is_ok();
        };
        let q: Matrix3<f64> = config.orientation.to_rotation_matrix().into_inner();
        let tail_rot = q * rot_x(config.tail_phase);
        let r = config.position;
        let swimmer: Vec<(Vector3<f64>, f64)> = self
            .body
            .iter()
            .map(|p| (q * p.point + r, p.size))
            .chain(self.tail0.iter().map(|p| (tail_rot * p.point + r, p.size)))
            .collect();
        super::clearance::check(&[("swimmer", swimmer, None)], Some(w), self.gap_ratio).is_ok()
    }

    /// The moved swimmer (body and tail panels, any tilt) must keep the one
    /// clearance rule ([`super::clearance`]) against a plane wall or a
    /// channel's wall (its panels against the channel's cylinder and ends,
    /// the channel's panels against the swimmer's body and tail) and stay
    /// inside the channel's length; otherwise the configuration is a
    /// contact ([`Error::Contact`]). The body–tail joint turns with the
    /// tail about the axis and was graded when meshed: not checked again.
    fn check_clearance(&self, placed: &Placed) -> Result<()> {
        let sw = placed.panels();
        let swimmer = super::clearance::balls(&sw);
        match &self.surroundings {
            Surroundings::Free => Ok(()),
            Surroundings::Wall(w) => {
                super::clearance::check(&[("swimmer", swimmer, None)], Some(w), self.gap_ratio)
            }
            Surroundings::Channel(c) => {
                let (lo, hi) = sw
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        (lo.min(p.point.x - p.size), hi.max(p.point.x + p.size))
                    });
                // Off the ends of an open channel first: its wall ends there.
                let (a, b) = c.ends;
                if lo.is_nan() || lo < a || hi > b {
                    let (side, x, end) = if lo.is_nan() || lo < a {
                        ("−x", lo, a)
                    } else {
                        ("+x", hi, b)
                    };
                    return Err(Error::Contact(format!(
                        "the swimmer reached the channel's {side} end (x = {x:.4e}, end at {end:.4e}): lengthen the channel or run fewer periods"
                    )));
                }
                // The swimmer's shape in its placement, and the channel's.
                let shape = &self.shape;
                let to_body = |x: &Vector3<f64>| placed.q.transpose() * (x - placed.r);
                let to_tail = |x: &Vector3<f64>| placed.tail_rot.transpose() * (x - placed.r);
                let body_distance = shape.body.distance_field();
                let tail_distance = shape.tail.as_ref().map(|t| t.distance_field(0.0));
                let swimmer_distance = |x: &Vector3<f64>| {
                    let body = body_distance.distance(&to_body(x));
                    tail_distance
                        .as_ref()
                        .map_or(body, |t| body.min(t.surface_distance(&to_tail(x))))
                };
                let sealed = c.capped.then_some((a, b));
                let channel_distance = |x: &Vector3<f64>| {
                    super::clearance::channel_distance(x, c.radius, c.axis, sealed)
                };
                let wall: Vec<&Panel> = c.panels.iter().collect();
                super::clearance::check(
                    &[
                        ("swimmer", swimmer, Some(&swimmer_distance)),
                        (
                            "channel",
                            super::clearance::balls(&wall),
                            Some(&channel_distance),
                        ),
                    ],
                    None,
                    self.gap_ratio,
                )
            }
        }
    }
}

impl ChannelWall {
    /// `rhs ← A_ww⁻¹ rhs`.
    fn wall_solve(&self, rhs: &mut Mat<f64>) {
        self.lu.solve_in_place(rhs.as_mut());
    }
}

impl Hydrodynamics for Stepper {
    fn resistance(&self, config: &Configuration) -> Result<GrandResistance> {
        let cached = self.last.lock().ok().and_then(|l| {
            l.iter()
                .find(|(c, _)| self.same(c, config))
                .map(|(_, r)| *r)
        });
        if let Some(r) = cached {
            return Ok(r);
        }
        let r = self.solve_configuration(config)?;
        if let Ok(mut l) = self.last.lock() {
            if l.len() >= REMEMBERED {
                l.pop_front();
            }
            l.push_back((*config, r));
        }
        Ok(r)
    }

    fn name(&self) -> String {
        "bem-time-stepping".into()
    }

    /// One system of `n + m` unknowns for the motion (`stepping/motion.rs`) with the
    /// mixed-precision solve; `None` with [`StepSolve::Double`], or when
    /// that solve fails (then the resistance's own fallback answers).
    fn force_free(&self, config: &Configuration, p: &ForceFree) -> Result<Option<Motion>> {
        if self.solve != StepSolve::Mixed {
            return Ok(None);
        }
        let cached = self.last_motion.lock().ok().and_then(|l| {
            l.iter()
                .find(|(c, q, _)| q == p && self.same(c, config))
                .map(|(_, _, m)| *m)
        });
        if let Some(m) = cached {
            return Ok(Some(m));
        }
        match self.motion_at(config, p) {
            Ok(m) => {
                if let Ok(mut l) = self.last_motion.lock() {
                    if l.len() >= REMEMBERED {
                        l.pop_front();
                    }
                    l.push_back((*config, *p, m));
                }
                Ok(Some(m))
            }
            Err(Error::Singular(_) | Error::NoConvergence(_)) => {
                self.counters.fallbacks.fetch_add(1, Ordering::Relaxed);
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }
}

impl Stepper {
    /// Whether two configurations are the same to [`SAME_CONFIGURATION`].
    fn same(&self, a: &Configuration, b: &Configuration) -> bool {
        self.within(a, b, SAME_CONFIGURATION)
    }

    /// Whether two configurations are within `tol` (position relative to
    /// the swimmer's reference size, quaternion components, phase in rad).
    fn within(&self, a: &Configuration, b: &Configuration, tol: f64) -> bool {
        let scale = self
            .body
            .iter()
            .map(|p| p.point.norm())
            .fold(1e-300, f64::max);
        (a.position - b.position).norm() <= tol * scale
            && (a.orientation.coords - b.orientation.coords).norm() <= tol
            && (a.tail_phase - b.tail_phase).abs() <= tol
    }

    /// The body and tail panels moved to a configuration, with the body's
    /// and the tail's rotations and the body centre (lab frame); the
    /// clearance checked.
    fn place(&self, config: &Configuration) -> Result<Placed> {
        let q: Matrix3<f64> = config.orientation.to_rotation_matrix().into_inner();
        let r = config.position;
        let tail_rot = q * rot_x(config.tail_phase);
        // The singular rules only where the swimmer's whole matrix is
        // assembled at each placement (above a plane wall).
        let own = self.own.is_none();
        let body: Vec<Panel> = self.body.iter().map(|p| p.moved(&q, &r, own)).collect();
        let tail: Vec<Panel> = self
            .tail0
            .iter()
            .map(|p| p.moved(&tail_rot, &r, own))
            .collect();
        let placed = Placed {
            body,
            tail,
            q,
            tail_rot,
            r,
        };
        self.check_clearance(&placed)?;
        Ok(placed)
    }

    /// Place the panels, check the clearance, solve the 12 unit motions and
    /// sum the forces and torques: the swimmer-frame grand resistance.
    fn solve_configuration(&self, config: &Configuration) -> Result<GrandResistance> {
        crate::zeroupper();
        let placed = self.place(config)?;
        let (q, tail_rot, r) = (placed.q, placed.tail_rot, placed.r);
        let sw = placed.panels();
        let nb = placed.body.len();
        let mut rhs = unit_motions(&sw, nb, &r);
        self.solve_system(&sw, nb, &q, &tail_rot, &mut rhs)?;
        let w = self.wrench_rows(&sw, nb, &r) * &rhs;
        let lab = Matrix12::from_fn(|i, j| w[(i, j)]);
        if lab.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite("time-stepping resistance".into()));
        }
        super::check_positive(&|i| lab[(i, i)], &[nb > 0, sw.len() > nb])?;
        // Swimmer-frame resistance: R_sw = Qᵀ R_lab Q with Q = diag(q ×4).
        let mut big = Matrix12::zeros();
        for k in 0..4 {
            big.fixed_view_mut::<3, 3>(3 * k, 3 * k).copy_from(&q);
        }
        Ok(GrandResistance(big.transpose() * lab * big))
    }
}

/// The panels of one configuration (lab frame).
struct Placed {
    body: Vec<Panel>,
    tail: Vec<Panel>,
    /// The body's rotation.
    q: Matrix3<f64>,
    /// The tail's rotation, `q R_x(ψ)`.
    tail_rot: Matrix3<f64>,
    /// The body centre.
    r: Vector3<f64>,
}

impl Placed {
    fn panels(&self) -> Vec<&Panel> {
        self.body.iter().chain(self.tail.iter()).collect()
    }
}

/// The surface velocities of the 12 unit motions (body `0..6`, tail
/// `6..12`: translations, then rotations about the body centre `r`), lab
/// frame, `3 n × 12`.
fn unit_motions(sw: &[&Panel], nb: usize, r: &Vector3<f64>) -> Mat<f64> {
    let mut rhs = Mat::<f64>::zeros(3 * sw.len(), 12);
    for (j, p) in sw.iter().enumerate() {
        let part = if j < nb { 0 } else { 1 };
        for k in 0..6 {
            let u = unit_motion(k, &(p.point - r));
            for c in 0..3 {
                rhs[(3 * j + c, 6 * part + k)] = u[c];
            }
        }
    }
    rhs
}

impl Stepper {
    /// The parts' wrenches on the fluid as rows acting on the densities
    /// (`12 × 3 n`, lab frame, about the body centre, times `μ`): force
    /// `μ Σ f_j a_j`, torque `μ Σ (m_j − r a_j) × f_j` (`m_j` the panel's
    /// first moment), for the resistance ([`Self::solve_configuration`])
    /// and the motion ([`Self::motion_at`]).
    fn wrench_rows(&self, sw: &[&Panel], nb: usize, r: &Vector3<f64>) -> Mat<f64> {
        let mut w = Mat::<f64>::zeros(12, 3 * sw.len());
        for (j, p) in sw.iter().enumerate() {
            let part = if j < nb { 0 } else { 1 };
            let arm = skew(&(p.moment - r * p.area));
            for c in 0..3 {
                w[(6 * part + c, 3 * j + c)] = self.mu * p.area;
                for k in 0..3 {
                    w[(6 * part + 3 + c, 3 * j + k)] = self.mu * arm[(c, k)];
                }
            }
        }
        w
    }

    /// The force-free motion of one configuration from one system
    /// ([`motion`]).
    fn motion_at(&self, config: &Configuration, p: &ForceFree) -> Result<Motion> {
        crate::zeroupper();
        let placed = self.place(config)?;
        let sw = placed.panels();
        let nb = placed.body.len();
        let b = unit_motions(&sw, nb, &placed.r);
        let w = self.wrench_rows(&sw, nb, &placed.r);
        // Swimmer frame: m_lab = Q m with Q = diag(q ×4); the swimmer-frame
        // wrench is Qᵀ W f.
        let mut big = Matrix12::zeros();
        for k in 0..4 {
            big.fixed_view_mut::<3, 3>(3 * k, 3 * k)
                .copy_from(&placed.q);
        }
        let qm = big * p.basis;
        let qe = big * p.drive * p.omega;
        let free: Vec<usize> = (0..6).filter(|&i| p.free[i]).collect();
        let m = free.len();
        let n = b.nrows();
        // [G | ω g] = B C.
        let c = Mat::from_fn(
            12,
            m + 1,
            |k, j| if j < m { qm[(k, free[j])] } else { qe[k] },
        );
        let bc = &b * &c;
        let g = bc.as_ref().subcols(0, m).to_owned();
        let drive = bc.as_ref().subcols(m, 1).to_owned();
        // Rows of Pᵀ Qᵀ W for the free components.
        let wsw = Mat::from_fn(12, n, |i, j| {
            (0..12).map(|k| big[(k, i)] * w[(k, j)]).sum::<f64>()
        });
        let h = Mat::from_fn(m, n, |i, j| wsw[(free[i], j)] + wsw[(6 + free[i], j)]);
        let guess = self.start(config, p, nb, &placed.q, &placed.tail_rot);
        let (f, qf) = self.solve_motion(
            &sw,
            nb,
            &placed.q,
            &placed.tail_rot,
            &motion::MotionSystem {
                g,
                drive,
                h,
                b,
                c,
                load: free.iter().map(|&i| p.external[i]).collect(),
                guess,
            },
        )?;
        self.remember(config, p, &f, &qf, nb, &placed.q, &placed.tail_rot);
        let mut qv = nalgebra::Vector6::zeros();
        for (j, &i) in free.iter().enumerate() {
            qv[i] = qf[j];
        }
        let wr = &wsw * &f;
        let wrench = nalgebra::SVector::<f64, 12>::from_fn(|i, _| wr[(i, 0)]);
        if wrench.iter().chain(qv.iter()).any(|v| !v.is_finite()) {
            return Err(Error::NonFinite("time-stepping motion".into()));
        }
        Ok(Motion { q: qv, wrench })
    }
}
