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

/// A channel's wall, assembled and factored once.
struct ChannelWall {
    panels: Vec<Panel>,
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
}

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
                (
                    Surroundings::Channel(Box::new(ChannelWall {
                        panels: wall,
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
        Ok(Stepper {
            body,
            tail0,
            surroundings,
            mu,
            min_clearance,
            unknowns,
            setup_seconds: t.elapsed().as_secs_f64(),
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

    /// The swimmer's (Schur-complemented, with a channel) single-layer matrix.
    fn swimmer_matrix(&self, sw: &[&Panel]) -> Mat<f64> {
        match &self.surroundings {
            Surroundings::Free => assemble_block(&Oseen, sw, sw, true),
            Surroundings::Wall(w) => assemble_block(w, sw, sw, true),
            Surroundings::Channel(c) => {
                let wall: Vec<&Panel> = c.panels.iter().collect();
                let mut s = assemble_block(&Oseen, sw, sw, true);
                let a_sw = assemble_block(&Oseen, sw, &wall, false);
                let mut y = assemble_block(&Oseen, &wall, sw, false);
                c.wall_solve(&mut y);
                // Schur complement S = A_ss − A_sw A_ww⁻¹ A_ws.
                faer::linalg::matmul::matmul(
                    s.as_mut(),
                    faer::Accum::Add,
                    a_sw.as_ref(),
                    y.as_ref(),
                    -1.0,
                    faer::get_global_parallelism(),
                );
                s
            }
        }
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
        let mut s = self.swimmer_matrix(&sw);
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
        super::solve_in_place(&mut s, &mut rhs)?;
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

    fn name(&self) -> String {
        "bem-time-stepping".into()
    }
}
