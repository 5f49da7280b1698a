//! The boundary-integral model of the two-link swimmer, free space or inside
//! a cylindrical channel, behind the [`Hydrodynamics`] seam.

use super::plan::{MAX_PANELS, ResourcePlan};
use super::{Oseen, PlaneWall, Role, Scene, Surface, Symmetry, clearance};
pub use crate::config::{ChannelSpec, MeshOptions, WallSpec};
use crate::error::{Error, Result, positive};
use crate::geometry::Swimmer;
use crate::geometry::mesh::grading::{Distance, Graded, toward_gaps};
use crate::geometry::mesh::{
    Cell, CylinderPatch, DiskPatch, Patch, body_cells, body_panel_count, build, cells, panel_count,
    tail_cells, tail_panel_count,
};
use crate::hydro::{Configuration, GrandResistance, Hydrodynamics, Matrix12, rot_x};
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;

impl WallSpec {
    /// The wall's Green's function: the plane through `−distance · n̂` with normal `n̂`.
    pub fn kernel(&self) -> PlaneWall {
        let n = nalgebra::Vector3::from(self.normal).normalize();
        PlaneWall::new(-n * self.distance, n)
    }
}

/// Validate a wall against the swimmer at `t = 0`: a finite non-zero normal,
/// a positive distance, and the swimmer's swept envelope (the cylinder of
/// its axial extent and radial reach, which contains the body and the tail
/// at every phase) on the fluid side, clear of the wall.
pub fn check_wall(swimmer: &Swimmer, w: &WallSpec) -> Result<PlaneWall> {
    for (i, v) in w.normal.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::input(format!("wall.normal[{i}]"), "must be finite"));
        }
    }
    let n = nalgebra::Vector3::from(w.normal);
    if n.norm() <= 1e-12 {
        return Err(Error::input("wall.normal", "must be a non-zero vector"));
    }
    positive("wall.distance", w.distance)?;
    let k = w.kernel();
    let n = k.normal;
    let (x0, x1) = swimmer.axial_extent();
    let reach = swimmer.radial_reach();
    let lowest = w.distance + (n.x * x0).min(n.x * x1) - reach * n.y.hypot(n.z);
    if lowest <= 0.0 {
        return Err(Error::input(
            "wall.distance",
            format!(
                "the swimmer touches or crosses the wall: its envelope (axial {x0:.4e} to {x1:.4e}, radial reach {reach:.4e}) comes to {lowest:.4e} from the plane"
            ),
        ));
    }
    Ok(k)
}

/// Boundary-integral model of the swimmer.
///
/// The 12×12 grand resistance is computed once at tail phase 0. For an
/// axisymmetric body in free space or in a coaxial channel, the assembly at
/// phase `ψ` is the assembly at 0 turned by `ψ` about `x`, so
/// `R(ψ) = Q R(0) Qᵀ` with `Q = diag(R_x(ψ) ×4)`: one solve serves the whole period.
#[derive(Debug, Clone)]
pub struct BemModel {
    /// Grand resistance at phase 0.
    pub r0: Matrix12,
    /// Number of unknowns (3 × panels).
    pub unknowns: usize,
    /// Panels on body, tail, wall.
    pub panels: [usize; 3],
    /// Wall-clock seconds spent building.
    pub seconds: f64,
    /// Channel, if any.
    pub channel: Option<ChannelSpec>,
    /// Memory of the solve: the dense plan's estimate ([`plan`]), or what
    /// the fast solve stored (H-matrix and preconditioner).
    pub memory_bytes: u64,
    /// What the fast solve did, when it was used ([`super::fast`]).
    pub fast: Option<super::fast::FastStats>,
    /// The solve that answered.
    pub solver: super::Solved,
}

/// The swimmer's scene: body, tail (at phase `psi`) and, with a channel, its
/// wall, in free space (Oseen kernel). It declares the axial rotation
/// symmetry when the fluid domain is invariant under turns about the
/// swimmer's axis: free space, or a coaxial channel (a surface of
/// revolution about `x`).
pub fn scene(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    psi: f64,
) -> Result<Scene> {
    scene_for(swimmer, mesh, channel, psi, Scope::Fixed)
}

/// [`scene`] for a swimmer that stays put ([`Scope::Fixed`]) or moves
/// through its channel ([`Scope::Moving`]: the time stepper).
pub fn scene_for(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    psi: f64,
    scope: Scope,
) -> Result<Scene> {
    let d = drafts(
        swimmer,
        mesh,
        channel,
        None,
        psi,
        &[Role::Body, Role::Tail],
        12,
        scope,
        Purpose::Solve,
    )?;
    d.plan(mesh.solver, 12).check()?;
    Ok(scene_of(d.build(), mesh, channel))
}

/// Whether drafts are cut to be solved, or only counted for a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// Cut within what the solve can hold (a mesh beyond it is refused
    /// while cutting).
    Solve,
    /// Cut up to [`PLAN_SLACK`] times past what fits in memory, so that a
    /// plan (`--dry-run`, a stepper's check) says by how much a request is
    /// over instead of refusing to count it.
    Count,
}

/// How far past the memory bound a plan still counts a graded mesh.
pub const PLAN_SLACK: usize = 8;

/// What a mesh is made for: one placement of the swimmer in its
/// surroundings, or a run that moves it through them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// One placement: a sealed channel is meshed within
    /// [`SEALED_REACH`] radii of the swimmer ([`sealed_section`]).
    Fixed,
    /// The time stepper: the whole channel, since the swimmer moves.
    Moving,
}

/// Radii of a sealed channel meshed beyond each end of the swimmer for one
/// placement ([`Scope::Fixed`]). Between the swimmer and a sealed end the
/// fluid comes to rest and its pressure to a constant within a few radii
/// (the Stokes eigenmodes of a pipe decay exponentially), so an end farther
/// than this changes nothing but the cost: measured with the axisymmetric
/// solver ([`crate::hydro::revolution::tube`]), moving the ends of a sealed
/// tube from 4 to 6 radii beyond a sphere changes its axial drag by at
/// most 3e-9 and its lateral drag (the slower, `m = 1` mode; the end's
/// effect falls ×300–660 per radius) by at most 2e-8, at `a/R` = 0.1–0.7.
/// A long sealed tube meshed whole converges far more slowly (its far
/// wall, holding the pressure on either side, carries near-null modes of
/// the first-kind system): a sphere at `a/R = 0.5` in a tube of 20
/// diameters solved whole was 3.2 % low at the default mesh against 1.7 %
/// in its 9-diameter section, and 0.45 % low after 189 s of `--tol 3e-3`.
pub const SEALED_REACH: f64 = 4.0;

/// The axial range `[a, b]` meshed of a sealed channel `[start, end]` of
/// radius `r` around a swimmer spanning `[x0, x1]` (see [`SEALED_REACH`]).
pub fn sealed_section(start: f64, end: f64, r: f64, x0: f64, x1: f64) -> (f64, f64) {
    (
        start.max(x0 - SEALED_REACH * r),
        end.min(x1 + SEALED_REACH * r),
    )
}

/// The scene of meshed `surfaces`.
fn scene_of(surfaces: Vec<Surface>, mesh: &MeshOptions, channel: Option<&ChannelSpec>) -> Scene {
    let coaxial = channel.is_none_or(|c| c.offset == [0.0, 0.0]);
    Scene {
        surfaces,
        kernel: Oseen,
        symmetry: if coaxial {
            Symmetry::AxialRotation
        } else {
            Symmetry::None
        },
        solver: mesh.solver,
        fast: Default::default(),
    }
}

/// Panel spacings and wall patches of a swimmer's scene: one layout for
/// meshing ([`surfaces`]) and for the resource plan ([`plan`]).
struct Layout {
    /// Body panel size.
    hb: f64,
    /// Tail panel width (around the tube).
    ht: f64,
    /// The channel's cylinder and disks with their spacings.
    wall: Option<WallLayout>,
}

/// The channel wall: its cylinder, the cylinder's spacing, end disks with theirs.
type WallLayout = (CylinderPatch, f64, Vec<(DiskPatch, f64)>);

fn layout(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    scope: Scope,
) -> Result<Layout> {
    mesh.validate()?;
    let body = &swimmer.body;
    let hb = mesh.body_spacing * body.equatorial_diameter() / mesh.refine;
    // A passive body has no tail panels; its spacing is then unused.
    let ht = swimmer.tail.as_ref().map_or(hb, |tail| {
        2.0 * std::f64::consts::PI * tail.radius / (mesh.tail_around as f64 * mesh.refine)
    });
    let wall = match channel {
        None => None,
        Some(c) => {
            let g = check_channel(swimmer, c)?;
            let (x0, x1) = swimmer.axial_extent();
            let (mut a, mut b, r) = (g.start, g.end, g.radius);
            if c.capped && scope == Scope::Fixed {
                (a, b) = sealed_section(a, b, r, x0, x1);
            }
            // Where the wall comes close to the swimmer its cells are cut
            // toward it ([`drafts`]).
            let hw = mesh.wall_spacing * r / mesh.refine;
            let cyl = CylinderPatch {
                radius: r,
                offset: (c.offset[0], c.offset[1]),
                range: (a, b),
                focus: (x0.max(a), x1.min(b)),
                growth: mesh.wall_growth,
                max_grading: 2.0,
            };
            let mut disks = Vec::new();
            if c.capped {
                let far =
                    hw * (1.0 + mesh.wall_growth * (a - x0).abs().max((b - x1).abs()) / r).min(2.0);
                for x in [a, b] {
                    disks.push((
                        DiskPatch {
                            x,
                            radius: r,
                            offset: (c.offset[0], c.offset[1]),
                        },
                        far.min(r / 3.0),
                    ));
                }
            }
            Some((cyl, hw, disks))
        }
    };
    Ok(Layout { hb, ht, wall })
}

/// The resource plan of the swimmer's solve (12 right-hand sides) by the
/// solver `mesh.solver` picks, from the cell counts of its mesh graded
/// toward its gaps ([`drafts`]; nothing integrated), in free space or a
/// channel.
pub fn plan(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
) -> Result<ResourcePlan> {
    plan_near(swimmer, mesh, channel, None, &[Role::Body, Role::Tail], 12)
}

/// The plan of the time stepper's mesh ([`Scope::Moving`]): panel counts
/// for [`ResourcePlan::stepping`].
pub fn moving_counts(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
) -> Result<[usize; 3]> {
    let d = drafts(
        swimmer,
        mesh,
        channel,
        None,
        0.0,
        &[Role::Body, Role::Tail],
        12,
        Scope::Moving,
        Purpose::Count,
    )?;
    Ok(d.counts())
}

/// [`plan`] for the parts `parts` (the others left out), their mesh graded
/// toward the plane wall `plane` too, with `rhs` right-hand sides.
pub fn plan_near(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    plane: Option<&PlaneWall>,
    parts: &[Role],
    rhs: usize,
) -> Result<ResourcePlan> {
    let d = drafts(
        swimmer,
        mesh,
        channel,
        plane,
        0.0,
        parts,
        rhs,
        Scope::Fixed,
        Purpose::Count,
    )?;
    Ok(d.plan(mesh.solver, rhs))
}

/// The cells of a swimmer's scene before their quadrature is built: body,
/// tail and (with a channel) its wall, each cut toward the others and
/// toward a plane wall ([`crate::geometry::mesh::grading`]).
pub struct Drafts {
    /// `(role, cells)` in scene order: body, tail, channel wall.
    pub surfaces: Vec<(Role, Vec<Cell>)>,
    /// What the grading did.
    pub graded: Graded,
    /// Whether the channel (if any) is sealed ([`Surface::sealed`]).
    pub sealed: bool,
}

impl Drafts {
    /// Cells on body, tail and wall.
    pub fn counts(&self) -> [usize; 3] {
        [Role::Body, Role::Tail, Role::ChannelWall].map(|r| {
            self.surfaces
                .iter()
                .filter(|(q, _)| *q == r)
                .map(|(_, c)| c.len())
                .sum()
        })
    }

    /// The plan of their solve by `solver` with `rhs` right-hand sides.
    pub fn plan(&self, solver: crate::config::Solver, rhs: usize) -> ResourcePlan {
        let c = self.counts();
        let open = if self.sealed { 0 } else { c[2] };
        ResourcePlan::for_solver_with(solver, c, rhs, open)
    }

    /// The surfaces, their panels built.
    pub fn build(self) -> Vec<Surface> {
        let sealed = self.sealed;
        self.surfaces
            .into_iter()
            .map(|(role, cells)| Surface {
                sealed: sealed && role == Role::ChannelWall,
                ..Surface::new(role, build(cells))
            })
            .collect()
    }
}

/// The uniform panel counts of body, tail and wall from the ring layout
/// (nothing allocated): a mesh too fine to count is refused here, before
/// any cell exists.
fn uniform_counts(swimmer: &Swimmer, mesh: &MeshOptions, l: &Layout) -> Result<[usize; 3]> {
    let max = MAX_PANELS;
    let body =
        body_panel_count(&swimmer.body, l.hb, max).ok_or_else(|| ResourcePlan::too_many("body"))?;
    let tail = match &swimmer.tail {
        Some(t) => tail_panel_count(t, l.ht, mesh.tail_aspect, max)
            .ok_or_else(|| ResourcePlan::too_many("tail"))?,
        None => 0,
    };
    let wall = match &l.wall {
        None => 0,
        Some((cyl, hw, disks)) => {
            let mut n =
                panel_count(cyl, *hw, max).ok_or_else(|| ResourcePlan::too_many("channel"))?;
            for (d, h) in disks {
                n = n.saturating_add(
                    panel_count(d, *h, max).ok_or_else(|| ResourcePlan::too_many("channel"))?,
                );
            }
            n
        }
    };
    Ok([body, tail, wall])
}

/// The cells of the parts `parts` of the swimmer at tail phase `psi` and of
/// the channel's wall (if any), graded toward each other and toward the
/// plane wall `plane` (if any) at `mesh.gap_ratio / mesh.refine`
/// ([`crate::hydro::bem::clearance`]); refused when the grading needs more
/// panels than a solve with `rhs` right-hand sides can hold (to be only
/// counted, [`PLAN_SLACK`] times what fits in memory). A mesh whose
/// uniform cells already do not fit is not cut: its plan, counted as it
/// is, is refused by the caller's check with the memory estimate (a dry
/// run prints it).
#[allow(clippy::too_many_arguments)]
pub fn drafts(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    plane: Option<&PlaneWall>,
    psi: f64,
    parts: &[Role],
    rhs: usize,
    scope: Scope,
    purpose: Purpose,
) -> Result<Drafts> {
    let l = layout(swimmer, mesh, channel, scope)?;
    let [nb, nt, nw] = uniform_counts(swimmer, mesh, &l)?;
    let sealed = channel.is_some_and(|c| c.capped);
    let open = if sealed { 0 } else { nw };
    let kept = |r: Role, n: usize| if parts.contains(&r) { n } else { 0 };
    let uniform = [kept(Role::Body, nb), kept(Role::Tail, nt), nw];
    let uniform_fits = ResourcePlan::for_solver_with(mesh.solver, uniform, rhs, open).memory_bytes
        <= super::plan::limit().0;
    let mut surfaces = uniform_cells(swimmer, mesh, &l, psi, parts);
    let graded = if uniform_fits {
        // The share of the panels on an open channel's wall (it decides
        // the automatic solver; a sealed channel's does not).
        let wall_share = open as f64 / (nb + nt + nw).max(1) as f64;
        let (mut grading, mut bound) =
            clearance::grading(mesh, swimmer, rhs, wall_share, nb + nt + nw);
        if purpose == Purpose::Count && matches!(bound, clearance::Bound::Memory(_)) {
            grading.max_cells = grading.max_cells.saturating_mul(PLAN_SLACK).min(MAX_PANELS);
            let over = grading.max_cells.saturating_add(1);
            bound = clearance::Bound::Memory(clearance::memory_need(
                mesh.solver,
                over,
                rhs,
                wall_share,
            ));
        }
        let roles: Vec<Role> = surfaces.iter().map(|(r, _)| *r).collect();
        let mut cells: Vec<Vec<Cell>> = surfaces
            .iter_mut()
            .map(|(_, c)| std::mem::take(c))
            .collect();
        let shapes = Shapes::new(swimmer, &l, psi);
        let exact: Vec<Option<Distance<'_>>> = roles.iter().map(|r| shapes.of(*r)).collect();
        let height = |x: &Vector3<f64>| plane.map_or(f64::INFINITY, |w| w.height(x));
        let graded = toward_gaps(&mut cells, &exact, &height, &grading)
            .map_err(|e| clearance::too_many(e, &roles, mesh, &grading, bound))?;
        for ((_, c), g) in surfaces.iter_mut().zip(cells) {
            *c = g;
        }
        graded
    } else {
        Graded::default()
    };
    Ok(Drafts {
        surfaces,
        graded,
        sealed,
    })
}

/// The uniform cells of the parts `parts` (body, tail at phase `psi`) and
/// of the channel's wall in layout `l`, in that order.
fn uniform_cells(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    l: &Layout,
    psi: f64,
    parts: &[Role],
) -> Vec<(Role, Vec<Cell>)> {
    let mut surfaces: Vec<(Role, Vec<Cell>)> = Vec::new();
    if parts.contains(&Role::Body) {
        surfaces.push((Role::Body, body_cells(&swimmer.body, l.hb)));
    }
    if parts.contains(&Role::Tail) {
        // A passive body's tail surface is empty: its rows of the grand
        // resistance are zero.
        let tail = swimmer
            .tail
            .as_ref()
            .map_or_else(Vec::new, |t| tail_cells(t, psi, l.ht, mesh.tail_aspect));
        surfaces.push((Role::Tail, tail));
    }
    if let Some((cyl, hw, disks)) = &l.wall {
        let cyl: Arc<dyn Patch> = Arc::new(cyl.clone());
        let mut wall = cells(&cyl, *hw);
        for (d, h) in disks {
            let d: Arc<dyn Patch> = Arc::new(d.clone());
            wall.extend(cells(&d, *h));
        }
        surfaces.push((Role::ChannelWall, wall));
    }
    surfaces
}

/// The exact distance functions of a scene's surfaces, so that each is cut
/// against the others' true shape: the body's profile, the tail's tube
/// (round or flat ends), the channel's cylinder (and its ends, when
/// sealed).
struct Shapes<'a> {
    body: DistanceFn<'a>,
    tail: DistanceFn<'a>,
    channel: DistanceFn<'a>,
}

/// An owned distance function (see [`Distance`]).
type DistanceFn<'a> = Box<dyn Fn(&Vector3<f64>) -> f64 + Sync + 'a>;

impl<'a> Shapes<'a> {
    fn new(swimmer: &'a Swimmer, l: &'a Layout, psi: f64) -> Self {
        let tail = swimmer.tail.as_ref().map(|t| t.distance_field(psi));
        let wall = l.wall.as_ref().map(|(cyl, _, disks)| {
            let (a, b) = disks
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (d, _)| {
                    (a.min(d.x), b.max(d.x))
                });
            (cyl.radius, cyl.offset, (a <= b).then_some((a, b)))
        });
        let body = swimmer.body.distance_field();
        Shapes {
            body: Box::new(move |x| body.distance(x)),
            tail: Box::new(move |x| {
                tail.as_ref()
                    .map_or(f64::INFINITY, |t| t.surface_distance(x))
            }),
            channel: Box::new(move |x| {
                wall.map_or(f64::INFINITY, |(r, axis, ends)| {
                    clearance::channel_distance(x, r, axis, ends)
                })
            }),
        }
    }

    /// The distance function of role `r` (none for an obstacle: measured by
    /// its cells' balls).
    fn of(&self, r: Role) -> Option<Distance<'_>> {
        match r {
            Role::Body => Some(&*self.body),
            Role::Tail => Some(&*self.tail),
            Role::ChannelWall => Some(&*self.channel),
            Role::Obstacle => None,
        }
    }
}

/// Build the body, tail (at phase `psi`) and wall surfaces, in that order,
/// after checking the resource plan.
pub fn surfaces(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    psi: f64,
) -> Result<Vec<Surface>> {
    surfaces_near(
        swimmer,
        mesh,
        channel,
        None,
        psi,
        &[Role::Body, Role::Tail],
        12,
    )
}

/// [`surfaces`] for the parts `parts`, graded toward the plane wall
/// `plane` too, the plan checked for `rhs` right-hand sides.
pub fn surfaces_near(
    swimmer: &Swimmer,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    plane: Option<&PlaneWall>,
    psi: f64,
    parts: &[Role],
    rhs: usize,
) -> Result<Vec<Surface>> {
    let d = drafts(
        swimmer,
        mesh,
        channel,
        plane,
        psi,
        parts,
        rhs,
        Scope::Fixed,
        Purpose::Solve,
    )?;
    d.plan(mesh.solver, rhs).check()?;
    Ok(d.build())
}

/// Channel geometry after validation.
#[derive(Debug, Clone, Copy)]
pub struct ChannelGeometry {
    /// Axial start.
    pub start: f64,
    /// Axial end.
    pub end: f64,
    /// Radius.
    pub radius: f64,
    /// Radial clearance between the swimmer's reach and the wall.
    pub clearance: f64,
}

/// Validate a channel against the swimmer: finite values, no contact with
/// the wall, the swimmer inside the channel's length.
pub fn check_channel(swimmer: &Swimmer, c: &ChannelSpec) -> Result<ChannelGeometry> {
    positive("channel.diameter", c.diameter)?;
    positive("channel.length", c.length)?;
    for (i, o) in c.offset.iter().enumerate() {
        if !o.is_finite() {
            return Err(Error::input(
                format!("channel.offset[{i}]"),
                "must be finite",
            ));
        }
    }
    if c.offset != [0.0, 0.0] {
        return Err(Error::input(
            "channel.offset",
            "off-axis channels are not supported yet (the one-solve-per-period rotation needs a coaxial channel)",
        ));
    }
    let (x0, x1) = swimmer.axial_extent();
    let centre = match c.center {
        Some(v) if v.is_finite() => v,
        Some(_) => return Err(Error::input("channel.center", "must be finite")),
        None => 0.5 * (x0 + x1),
    };
    let r = 0.5 * c.diameter;
    let reach = swimmer.radial_reach();
    let clearance = r - reach - c.offset[0].hypot(c.offset[1]);
    if clearance <= 0.0 {
        return Err(Error::input(
            "channel.diameter",
            format!(
                "the swimmer touches the channel wall (radial reach {reach:.4e}: body.diameter, tail.amplitude and tail.radius, ≥ channel radius {r:.4e})"
            ),
        ));
    }
    let (a, b) = (centre - 0.5 * c.length, centre + 0.5 * c.length);
    if x0 <= a || x1 >= b {
        return Err(Error::input(
            "channel.length",
            format!(
                "the swimmer ({x0:.4e} to {x1:.4e} along x: body.length, tail.gap and tail.length) does not fit inside the channel ({a:.4e} to {b:.4e}): shorten the swimmer or lengthen the channel"
            ),
        ));
    }
    Ok(ChannelGeometry {
        start: a,
        end: b,
        radius: r,
        clearance,
    })
}

impl BemModel {
    /// Assemble and solve the grand resistance problem at phase 0.
    pub fn new(
        swimmer: &Swimmer,
        mu: f64,
        mesh: &MeshOptions,
        channel: Option<&ChannelSpec>,
    ) -> Result<Self> {
        positive("fluid.viscosity", mu)?;
        let t = std::time::Instant::now();
        let s = scene(swimmer, mesh, channel, 0.0)?;
        // R(ψ) = Q R(0) Qᵀ below is exact only for a rotation-symmetric scene.
        if s.symmetry != Symmetry::AxialRotation {
            return Err(Error::input(
                "channel.offset",
                "the one-solve-per-period model needs a scene symmetric about the swimmer's axis (free space or a coaxial channel)",
            ));
        }
        let super::SolvedResistance {
            matrix: r,
            unknowns,
            fast,
            solver,
        } = s.resistance_stats(&[Role::Body, Role::Tail], mu)?;
        let mut r0 = Matrix12::zeros();
        for i in 0..12 {
            for j in 0..12 {
                r0[(i, j)] = r[(i, j)];
            }
        }
        // The reciprocal theorem makes the exact R symmetric; a large
        // asymmetry means an unresolved or singular discretisation.
        let asym = (r0 - r0.transpose()).norm() / r0.norm();
        if !asym.is_finite() || asym > 0.05 {
            return Err(Error::Singular(format!(
                "boundary-integral resistance is not symmetric (relative asymmetry {asym:.2e}): refine the mesh or check the geometry"
            )));
        }
        Ok(BemModel {
            r0,
            unknowns,
            panels: [Role::Body, Role::Tail, Role::ChannelWall]
                .map(|r| s.surface(r).map_or(0, |w| w.panels.len())),
            seconds: t.elapsed().as_secs_f64(),
            channel: channel.copied(),
            memory_bytes: match &fast {
                Some(f) => f.hmatrix.bytes + f.schwarz_bytes + f.coarse_bytes,
                None => plan(swimmer, mesh, channel)?.memory_bytes,
            },
            fast,
            solver,
        })
    }

    /// Resistance of one part alone (`Role::Body` or `Role::Tail`, the other
    /// part removed; the channel wall, if any, kept fixed), 6×6 about the origin.
    pub fn single_part(
        swimmer: &Swimmer,
        mu: f64,
        mesh: &MeshOptions,
        channel: Option<&ChannelSpec>,
        part: Role,
        psi: f64,
    ) -> Result<(nalgebra::DMatrix<f64>, usize)> {
        positive("fluid.viscosity", mu)?;
        // The part alone with the channel's wall: graded toward each other.
        let surfaces = surfaces_near(swimmer, mesh, channel, None, psi, &[part], 6)?;
        scene_of(surfaces, mesh, channel).resistance(&[part], mu)
    }
}

/// Resistance of the parts `moving` (body, tail or both, at tail phase
/// `psi`, about the body centre) above a plane wall held fixed (Blake's
/// kernel; no wall mesh): `6m × 6m` with "fluid wrench = −R · motions", and
/// the unknowns.
pub fn wall_resistance(
    swimmer: &Swimmer,
    mu: f64,
    mesh: &MeshOptions,
    wall: &WallSpec,
    moving: &[Role],
    psi: f64,
) -> Result<(nalgebra::DMatrix<f64>, usize)> {
    positive("fluid.viscosity", mu)?;
    let kernel = check_wall(swimmer, wall)?;
    let surfaces = surfaces_near(
        swimmer,
        mesh,
        None,
        Some(&kernel),
        psi,
        moving,
        6 * moving.len(),
    )?;
    let scene = Scene {
        surfaces,
        kernel,
        symmetry: Symmetry::None,
        solver: mesh.solver,
        fast: Default::default(),
    };
    scene.resistance(moving, mu)
}

/// `Q M Qᵀ` for a 12×12 matrix with `Q = diag(q, q, q, q)`, block by
/// block (`q M_ab qᵀ` for each 3×3 block: a quarter of the products of
/// the full 12×12 ones, on every step of the table and boundary-integral
/// models).
pub fn rotate12(m: &Matrix12, q: &Matrix3<f64>) -> Matrix12 {
    let qt = q.transpose();
    let mut out = Matrix12::zeros();
    for a in 0..4 {
        for b in 0..4 {
            let block = q * m.fixed_view::<3, 3>(3 * a, 3 * b) * qt;
            out.fixed_view_mut::<3, 3>(3 * a, 3 * b).copy_from(&block);
        }
    }
    out
}

impl Hydrodynamics for BemModel {
    fn resistance(&self, config: &Configuration) -> Result<GrandResistance> {
        Ok(GrandResistance(rotate12(
            &self.r0,
            &rot_x(config.tail_phase),
        )))
    }

    fn name(&self) -> String {
        "bem".into()
    }

    /// Built only for scenes declaring [`Symmetry::AxialRotation`] (checked in [`BemModel::new`]).
    fn axial_symmetry(&self) -> bool {
        true
    }
}

pub use super::RigidMotion;

/// The swimmer's surfaces at tail phase `psi` with the single-layer
/// densities of rigid motions `body` and `tail` (both about the body
/// centre), in free space, in a channel (at rest; its wall among the
/// surfaces) or above a plane wall (Blake's kernel: the wall needs no
/// surface): one density per panel, surfaces in scene order. The density is
/// the force per area the surface exerts on the fluid (the fluid's traction
/// on the surface is its negative).
pub struct FlowSolution {
    /// Body, tail and (with a channel) the channel's wall.
    pub surfaces: Vec<Surface>,
    /// One density per panel of `surfaces`, in order.
    pub densities: Vec<nalgebra::Vector3<f64>>,
    /// The plane wall, when the kernel is Blake's.
    pub wall: Option<super::PlaneWall>,
}

impl FlowSolution {
    /// Fluid velocity at `points` (see [`super::velocity_at`]).
    pub fn velocity_at(
        &self,
        mu: f64,
        points: &[nalgebra::Vector3<f64>],
    ) -> Vec<nalgebra::Vector3<f64>> {
        let refs: Vec<&Surface> = self.surfaces.iter().collect();
        match &self.wall {
            Some(k) => super::velocity_at_with(k, &refs, &self.densities, mu, points),
            None => super::velocity_at_with(&Oseen, &refs, &self.densities, mu, points),
        }
    }
}

/// Solve the densities of a [`FlowSolution`] (a channel and a wall together
/// are refused, as everywhere).
#[allow(clippy::too_many_arguments)]
pub fn flow_solution(
    swimmer: &Swimmer,
    mu: f64,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    wall: Option<&WallSpec>,
    psi: f64,
    body: RigidMotion,
    tail: RigidMotion,
) -> Result<FlowSolution> {
    match wall {
        None => {
            let s = scene(swimmer, mesh, channel, psi)?;
            let densities = s.densities(&[(Role::Body, body), (Role::Tail, tail)], mu)?;
            Ok(FlowSolution {
                surfaces: s.surfaces,
                densities,
                wall: None,
            })
        }
        Some(w) => {
            if channel.is_some() {
                return Err(Error::input(
                    "wall",
                    "a plane wall and a channel together are not supported: give [wall] or [channel]",
                ));
            }
            let k = check_wall(swimmer, w)?;
            let surfaces = surfaces_near(
                swimmer,
                mesh,
                None,
                Some(&k),
                psi,
                &[Role::Body, Role::Tail],
                1,
            )?;
            let refs: Vec<&Surface> = surfaces.iter().collect();
            let m: Vec<Option<RigidMotion>> = surfaces
                .iter()
                .map(|s| match s.role {
                    Role::Body => Some(body),
                    Role::Tail => Some(tail),
                    _ => None,
                })
                .collect();
            let densities = super::densities_solved(
                &k,
                &refs,
                &m,
                mu,
                mesh.solver,
                &super::fast::FastOptions::default(),
            )?;
            Ok(FlowSolution {
                surfaces,
                densities,
                wall: Some(k),
            })
        }
    }
}

/// Fluid velocity at `points` (swimmer frame) around the swimmer at tail
/// phase `psi`, the body moving with `body` and the tail with `tail` (both
/// about the body centre), the channel (if any) at rest. For flow fields,
/// streamlines and the pump effect.
#[allow(clippy::too_many_arguments)]
pub fn flow_field(
    swimmer: &Swimmer,
    mu: f64,
    mesh: &MeshOptions,
    channel: Option<&ChannelSpec>,
    psi: f64,
    body: RigidMotion,
    tail: RigidMotion,
    points: &[nalgebra::Vector3<f64>],
) -> Result<Vec<nalgebra::Vector3<f64>>> {
    Ok(flow_solution(swimmer, mu, mesh, channel, None, psi, body, tail)?.velocity_at(mu, points))
}

/// A preset's swimmer, viscosity, mesh and channel built from its config
/// without [`crate::problem::Problem`] (which sits above this module), for
/// the unit tests of the boundary-integral solver. Sphere bodies only.
#[cfg(test)]
pub(crate) fn preset_swimmer(name: &str) -> (Swimmer, f64, MeshOptions, Option<ChannelSpec>) {
    let c = crate::config::presets::get(name).unwrap().config;
    let t = c.tail().unwrap();
    let tail = crate::geometry::Helix::of_tail(t).unwrap();
    let body = crate::geometry::Body::sphere(c.body.diameter.unwrap()).unwrap();
    let swimmer = Swimmer::new(body, tail, t.gap.unwrap_or(t.radius)).unwrap();
    (
        swimmer,
        c.fluid.viscosity,
        c.mesh.unwrap_or_default(),
        c.channel,
    )
}
