//! One clearance rule for every route: a boundary-integral answer is given
//! only where its mesh resolves the gaps between its surfaces.
//!
//! **The rule.** A panel of size `s` (its centre-to-corner distance) whose
//! centre lies at distance `g` from another surface — the other part, a
//! channel's wall, a plane wall — is resolved when `s ≤ r g`, with
//! `r = mesh.gap_ratio / mesh.refine` ([`resolved_ratio`]). Meshes built for
//! a configuration are cut toward their gaps until every panel meets it
//! ([`crate::geometry::mesh::grading`]); that fails only when the cutting
//! would need more panels than the solve can hold, and then the request is
//! refused with the gap, the limit and what to change ([`too_many`],
//! [`Error::TooLarge`]). A mesh carried from one configuration to the
//! next (the time stepper, the wall table's swimmer) is checked at each
//! one ([`check`]), and a gap closed below what it resolves ends the run
//! ([`Error::Contact`]) — never a silent number.
//!
//! Why `gap_ratio` = 0.5 by default: a sphere's drag normal to a plane wall
//! at gaps 0.1, 0.03 and 0.01 of its radius is then within 0.29 %, 0.62 %
//! and 0.70 % of Brenner's series (see the grading module; at 1.0 it is
//! 0.43 %, 3.3 % and 4.7 %), and the error changes little with the gap, so
//! the mesh-refinement error bars see it and `--tol` removes it.

use super::PlaneWall;
use super::plan::{MAX_PANELS, ResourcePlan, human_bytes, limit};
use super::{Role, Surface};
use crate::config::{MeshOptions, Solver};
use crate::error::{Error, Result, num};
use crate::geometry::Swimmer;
use crate::geometry::mesh::Panel;
use crate::geometry::mesh::grading::{Distance, Gap, Grading, TooManyCells, closest};
use nalgebra::Vector3;

/// Cells smaller than this fraction of the body's diameter are not cut
/// again (a floor for surfaces in contact; the plan refuses long before).
pub const MIN_CELL: f64 = 1e-6;

/// The largest panel size per unit gap that a mesh resolves: its grading
/// ratio over its refinement (see the module docs).
pub fn resolved_ratio(mesh: &MeshOptions) -> f64 {
    mesh.gap_ratio / mesh.refine
}

/// What bounds a graded mesh's panel count ([`most_panels`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// The memory limit: the plan of one more panel does not fit; it
    /// needs these bytes.
    Memory(u64),
    /// The fast solve's known range ([`GRADED_UNKNOWNS`]).
    FastSolve,
}

/// How the swimmer's cells are cut toward its gaps: at
/// [`resolved_ratio`], down to [`MIN_CELL`] of the body, to at most
/// [`most_panels`] (`uniform` panels before cutting), with what bounds it.
pub fn grading(
    mesh: &MeshOptions,
    swimmer: &Swimmer,
    rhs: usize,
    wall_share: f64,
    uniform: usize,
) -> (Grading, Bound) {
    let (max_cells, bound) = most_panels(mesh.solver, rhs, wall_share, uniform);
    let g = Grading {
        ratio: resolved_ratio(mesh),
        min_size: MIN_CELL * swimmer.body.equatorial_diameter(),
        max_cells,
    };
    (g, bound)
}

/// The most panels a mesh may be cut into toward its gaps, and what bounds
/// it: as many as a solve by `solver` (`wall_share` of them on a channel
/// wall, which decides the automatic solver) with `rhs` right-hand sides
/// fits in the memory limit, and where that solve is the fast one, no more
/// than it is known to converge on ([`GRADED_UNKNOWNS`]) — unless the mesh
/// asked for had a third of that before any cut (`uniform`): a mesh
/// refined that far on purpose is solved as before, and GMRES says if it
/// does not converge.
pub fn most_panels(solver: Solver, rhs: usize, wall_share: f64, uniform: usize) -> (usize, Bound) {
    let memory = fitting_panels(solver, rhs, wall_share);
    let fast = solver.is_fast(memory, (memory as f64 * wall_share) as usize);
    if fast && uniform < GRADED_UNKNOWNS / 3 && memory > GRADED_UNKNOWNS / 3 {
        return (GRADED_UNKNOWNS / 3, Bound::FastSolve);
    }
    let need = memory_need(solver, memory.saturating_add(1), rhs, wall_share);
    (memory, Bound::Memory(need))
}

/// The memory of a solve by `solver` of `panels` panels (`wall_share` of
/// them on a channel wall) with `rhs` right-hand sides.
pub fn memory_need(solver: Solver, panels: usize, rhs: usize, wall_share: f64) -> u64 {
    let w = (panels as f64 * wall_share.clamp(0.0, 1.0)) as usize;
    ResourcePlan::for_solver(solver, [panels - w, 0, w], rhs).memory_bytes
}

/// The most unknowns at which the fast solve (first-kind single layer,
/// overlapping Schwarz, [`super::fast`]) is known to converge on meshes cut
/// toward a close gap: a unit-diameter sphere 0.01 radii from a plane wall
/// converged at 50,979 unknowns (`--tol 1e-3`, the finest of its
/// sequence) and stalled at 81,807 at 0.001 radii (GMRES at 1.5e-5 of its
/// 1e-5 target after 300 iterations; `docs/numerics/performance-notes.md`). A mesh whose
/// cutting would go beyond is refused before anything is solved, not
/// solved for minutes into a non-convergence.
pub const GRADED_UNKNOWNS: usize = 60_000;

/// The most panels whose solve by `solver` (`wall_share` of them on a
/// channel wall) with `rhs` right-hand sides fits in the memory limit.
pub fn fitting_panels(solver: Solver, rhs: usize, wall_share: f64) -> usize {
    let fits = |n: usize| memory_need(solver, n, rhs, wall_share) <= limit().0;
    let (mut lo, mut hi) = (1usize, MAX_PANELS);
    if fits(hi) {
        return hi;
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if fits(mid) { lo = mid } else { hi = mid }
    }
    lo
}

/// The name of surface `k` of `names` (or of the plane wall).
fn name(names: &[&'static str], k: Option<usize>) -> &'static str {
    match k {
        Some(k) => names.get(k).copied().unwrap_or("surface"),
        None => "plane wall",
    }
}

/// A gap as messages quote it: `the body and the plane wall (gap 5e-3)`.
fn describe(g: &Gap, names: &[&'static str]) -> String {
    format!(
        "the {} and the {} (gap {})",
        name(names, Some(g.surface)),
        name(names, g.other),
        num(g.distance)
    )
}

/// The refusal of a mesh whose grading would need more panels than its
/// bound allows (`roles`: the graded surfaces, in order).
pub fn too_many(
    e: TooManyCells,
    roles: &[Role],
    mesh: &MeshOptions,
    g: &Grading,
    b: Bound,
) -> Error {
    let names: Vec<&'static str> = roles.iter().map(|r| r.name()).collect();
    let what = e
        .gap
        .map_or_else(|| "the surfaces".to_string(), |g| describe(&g, &names));
    let why = match b {
        Bound::FastSolve => {
            format!("the most the fast solve is known to converge on ({GRADED_UNKNOWNS} unknowns);")
        }
        Bound::Memory(need) => format!(
            "whose solve with mesh.solver = {} needs about {}, above the limit of {} ({}); raise --max-memory if the machine has it, or",
            mesh.solver.name(),
            human_bytes(need),
            human_bytes(limit().0),
            limit().1,
        ),
    };
    Error::TooLarge(format!(
        "resolving the gap between {what} needs panels of at most mesh.gap_ratio/mesh.refine = {} of the local gap: more than {} panels, {why} widen the gap, or coarsen mesh.gap_ratio or mesh.refine (less accurate: their error bars say how much)",
        num(g.ratio),
        g.max_cells,
    ))
}

/// Distance from `x`, inside a channel along `x` of radius `radius` about
/// the axis `(y, z) = axis`, to its wall: the cylinder, and the end disks
/// at `x = ends.0` and `x = ends.1` when it is sealed (`ends` given).
pub fn channel_distance(
    x: &Vector3<f64>,
    radius: f64,
    axis: (f64, f64),
    ends: Option<(f64, f64)>,
) -> f64 {
    let rho = (x.y - axis.0).hypot(x.z - axis.1);
    let to_ends = ends.map_or(f64::INFINITY, |(a, b)| (x.x - a).min(b - x.x));
    (radius - rho).min(to_ends)
}

/// Balls (centre, size) of panels.
pub fn balls(panels: &[&Panel]) -> Vec<(Vector3<f64>, f64)> {
    panels.iter().map(|p| (p.point, p.size)).collect()
}

/// A surface as the rule measures it: its name, its panels' balls
/// (centre, size), and its exact distance function, if it has one (the
/// other surfaces' panels are measured against it; without one, against
/// its balls, a lower bound).
pub type Measured<'a> = (&'static str, Vec<(Vector3<f64>, f64)>, Option<Distance<'a>>);

/// The closest approach among `surfaces` and to the plane wall `plane`:
/// the panel with the largest size over gap, if any surface has another
/// to approach.
pub fn closest_of(surfaces: &[Measured<'_>], plane: Option<&PlaneWall>) -> Option<Gap> {
    let b: Vec<_> = surfaces.iter().map(|(_, p, _)| p.clone()).collect();
    let e: Vec<Option<Distance<'_>>> = surfaces.iter().map(|(_, _, e)| *e).collect();
    closest(&b, &e, &|x: &Vector3<f64>| {
        plane.map_or(f64::INFINITY, |w| w.height(x))
    })
}

/// Check the rule on `surfaces` and the plane wall `plane` at `ratio`:
/// [`Error::Contact`] naming the gap, the panel and the limit when a panel
/// is larger than `ratio` times its gap.
pub fn check(surfaces: &[Measured<'_>], plane: Option<&PlaneWall>, ratio: f64) -> Result<()> {
    let Some(g) = closest_of(surfaces, plane) else {
        return Ok(());
    };
    // A graded mesh meets its ratio to rounding (its cells were cut to it).
    if g.ratio() <= ratio * (1.0 + 1e-9) {
        return Ok(());
    }
    let names: Vec<&'static str> = surfaces.iter().map(|(n, _, _)| *n).collect();
    if g.distance <= 0.0 {
        return Err(Error::Contact(format!(
            "{} touch or cross: rigid surfaces cannot overlap",
            describe(&g, &names)
        )));
    }
    Err(Error::Contact(format!(
        "{} closed below what the mesh resolves: a panel of size {} is {} of its gap, above mesh.gap_ratio/mesh.refine = {} (this panel resolves gaps down to {}); refine the mesh (mesh.refine) to go closer",
        describe(&g, &names),
        num(g.size),
        num(g.ratio()),
        num(ratio),
        num(g.size / ratio)
    )))
}

/// The closest approach of a meshed scene's surfaces (as [`closest_of`],
/// each measured by its panels).
pub fn of_scene(surfaces: &[Surface], plane: Option<&PlaneWall>) -> Option<Gap> {
    let named: Vec<Measured<'_>> = surfaces
        .iter()
        .map(|s| {
            let b = s.panels.iter().map(|p| (p.point, p.size)).collect();
            (s.role.name(), b, None)
        })
        .collect();
    closest_of(&named, plane)
}
