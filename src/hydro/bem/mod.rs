//! Boundary-integral Stokes solver: first-kind single-layer formulation,
//! collocation with piecewise-constant densities on curved panels.
//!
//! For rigid surfaces moving with prescribed velocities, the velocity of the
//! fluid is the single-layer potential of the surface force density `f`
//! (force per area the surface exerts on the fluid; Pozrikidis, *Boundary
//! Integral and Singularity Methods for Linearized Viscous Flow*, 1992, eq. 4.2.1
//! for rigid particles):
//!
//! ```text
//! u(x) = 1/(8πμ) ∫ G(x, y) f(y) dS_y,   G = I/r + (x−y)(x−y)ᵀ/r³   (Oseen tensor).
//! ```
//! `f` is constant on each curved panel and `u(x_i)` is matched at every
//! panel's collocation point. Panel integrals ([`quadrature`]) use Gauss
//! rules through the exact parametrisation, of order chosen by an error
//! model at the distance-to-size ratio `d/h`, the panel cut adaptively
//! where the target is closer than the 8 × 8 rule's reach, and the panel's
//! own integral uses Duffy-transformed Gauss rules, which integrate the
//! `1/r` singularity to spectral accuracy. The discretisation error is then
//! set by the piecewise-constant density: second order in the panel size
//! (measured in the refinement study of the tests and README).
//!
//! The fluid exerts `−∫ f dS` on each surface, so the resistance matrix
//! (fluid wrench = `−R · motion`) is `R = [∫ f; ∫ y × f]` per unit motion.

pub mod clearance;
pub mod cluster;
pub mod fast;
pub mod gmres;
pub mod hmatrix;
pub mod kernel;
pub mod lowrank;
pub mod mixed;
pub mod plan;
pub mod quadrature;
pub mod stepping;
pub mod swimmer;

use crate::error::{Error, Result};
use crate::geometry::mesh::Panel;
use faer::Mat;
pub use kernel::{Kernel, Oseen, PlaneWall};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use std::f64::consts::PI;

/// What a surface is. Assembly ignores it; models read their results back
/// by role (forces on the body, on the tail) and name surfaces in messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The swimmer's body (moves with the body).
    Body,
    /// The swimmer's tail (moves with the tail).
    Tail,
    /// A channel's wall (fixed in the lab).
    ChannelWall,
    /// Any other fixed surface.
    Obstacle,
}

impl Role {
    /// Lower-case name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Role::Body => "body",
            Role::Tail => "tail",
            Role::ChannelWall => "channel",
            Role::Obstacle => "obstacle",
        }
    }
}

/// One rigid surface.
#[derive(Debug, Clone)]
pub struct Surface {
    /// What it is.
    pub role: Role,
    /// Panels.
    pub panels: Vec<Panel>,
    /// Whether the surface is a sealed container (a capped channel): it
    /// has no open rim, whose edge singularity is what makes an open
    /// channel's wall precondition badly ([`fast::AUTO_WALL_SHARE`]).
    pub sealed: bool,
}

impl Surface {
    /// A surface of `role` made of `panels`.
    pub fn new(role: Role, panels: Vec<Panel>) -> Self {
        Surface {
            role,
            panels,
            sealed: false,
        }
    }

    /// All panels of `surfaces` in the assembly's order, and the index of
    /// the surface of each.
    pub fn flatten<'a>(surfaces: &[&'a Surface]) -> (Vec<&'a Panel>, Vec<usize>) {
        surfaces
            .iter()
            .enumerate()
            .flat_map(|(k, s)| s.panels.iter().map(move |p| (p, k)))
            .unzip()
    }

    /// Panels on open channel walls among `surfaces` (see [`Surface::sealed`]).
    pub fn open_wall(surfaces: &[&Surface]) -> usize {
        surfaces
            .iter()
            .filter(|s| s.role == Role::ChannelWall && !s.sealed)
            .map(|s| s.panels.len())
            .sum()
    }
}

/// Rigid motion of a surface: translational velocity `U` and angular
/// velocity `Ω` about the origin (the swimmer frame's body centre).
pub type RigidMotion = (Vector3<f64>, Vector3<f64>);

/// A symmetry of a scene that a model may exploit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symmetry {
    /// None declared.
    None,
    /// Turning the moving surfaces about the swimmer's `x` axis leaves the
    /// fixed surfaces and the kernel unchanged (free space, or a coaxial
    /// channel meshed as a surface of revolution), so the resistance at tail
    /// phase `ψ` is that at 0 rotated: one solve serves a whole period.
    AxialRotation,
}

/// A boundary-integral scene: surfaces tagged by role, the Green's function,
/// and the symmetry the scene's builder declares.
#[derive(Debug, Clone)]
pub struct Scene<K: Kernel = Oseen> {
    /// The surfaces.
    pub surfaces: Vec<Surface>,
    /// The Green's function.
    pub kernel: K,
    /// Declared symmetry.
    pub symmetry: Symmetry,
    /// Linear solver.
    pub solver: fast::Solver,
    /// Settings of the fast solver, when it is used.
    pub fast: fast::FastOptions,
}

impl<K: Kernel> Scene<K> {
    /// The surface of `role`, if present.
    pub fn surface(&self, role: Role) -> Option<&Surface> {
        self.surfaces.iter().find(|s| s.role == role)
    }

    /// Panels on each surface, in order.
    pub fn panel_counts(&self) -> Vec<usize> {
        self.surfaces.iter().map(|s| s.panels.len()).collect()
    }

    fn index(&self, role: Role) -> Result<usize> {
        self.surfaces
            .iter()
            .position(|s| s.role == role)
            .ok_or_else(|| Error::Singular(format!("the scene has no {} surface", role.name())))
    }

    /// Resistance of the surfaces of roles `moving` (the others held fixed),
    /// about the origin: `6m × 6m`, fluid wrench = `−R · motions`, and the unknown count.
    pub fn resistance(&self, moving: &[Role], mu: f64) -> Result<(nalgebra::DMatrix<f64>, usize)> {
        self.resistance_stats(moving, mu)
            .map(|r| (r.matrix, r.unknowns))
    }

    /// [`Scene::resistance`] with what the fast solver did, if it was used,
    /// and the name of the solve that answered ([`Solved`]).
    pub fn resistance_stats(&self, moving: &[Role], mu: f64) -> Result<SolvedResistance> {
        let refs: Vec<&Surface> = self.surfaces.iter().collect();
        let idx: Vec<usize> = moving
            .iter()
            .map(|r| self.index(*r))
            .collect::<Result<_>>()?;
        resistance_solved(&self.kernel, &refs, &idx, mu, self.solver, &self.fast)
    }

    /// Force densities for rigid motions `(U, Ω)` of the listed roles (the
    /// others held fixed).
    /// Solved by the scene's linear solver (the same choice as its
    /// resistance: the fast H-matrix solve above its threshold).
    pub fn densities(&self, motions: &[(Role, RigidMotion)], mu: f64) -> Result<Vec<Vector3<f64>>> {
        let refs: Vec<&Surface> = self.surfaces.iter().collect();
        let m: Vec<Option<RigidMotion>> = self
            .surfaces
            .iter()
            .map(|s| motions.iter().find(|(r, _)| *r == s.role).map(|(_, m)| *m))
            .collect();
        densities_solved(&self.kernel, &refs, &m, mu, self.solver, &self.fast)
    }

    /// Fluid velocity at `points` from densities `f` (see [`velocity_at`]).
    pub fn velocity_at(
        &self,
        f: &[Vector3<f64>],
        mu: f64,
        points: &[Vector3<f64>],
    ) -> Vec<Vector3<f64>> {
        let refs: Vec<&Surface> = self.surfaces.iter().collect();
        velocity_at_with(&self.kernel, &refs, f, mu, points)
    }
}

pub use quadrature::panel_integral;

/// Dense single-layer matrix (3N × 3N, unit viscosity): velocity at the
/// collocation points of all `surfaces` due to unit densities on each panel.
/// Column-major, filled in parallel three columns (one panel) at a time.
pub fn assemble<K: Kernel>(kernel: &K, surfaces: &[&Surface]) -> Mat<f64> {
    let panels: Vec<&Panel> = surfaces.iter().flat_map(|s| s.panels.iter()).collect();
    assemble_block(kernel, &panels, &panels, true)
}

/// [`assemble`], and the same matrix rounded to single precision, written
/// as each column is computed (for the mixed-precision solve,
/// [`mixed::solve_dense_with`]): no second pass over the double-precision
/// matrix (base case in its channel, 2,916 unknowns: the separate rounding
/// took 36–48 ms of a 0.45 s solve).
pub fn assemble_with_single<K: Kernel>(kernel: &K, surfaces: &[&Surface]) -> (Mat<f64>, Mat<f32>) {
    let panels: Vec<&Panel> = surfaces.iter().flat_map(|s| s.panels.iter()).collect();
    let n = 3 * panels.len();
    let mut a = Mat::<f64>::zeros(n, n);
    let mut a32 = Mat::<f32>::zeros(n, n);
    fill(
        kernel,
        &panels,
        &panels,
        true,
        a.as_mut(),
        Some(a32.as_mut()),
    );
    (a, a32)
}

/// Block of the single-layer matrix: velocity at the collocation points of
/// `targets` due to unit densities on `sources` (unit viscosity). With
/// `same = true` the two lists are the same panels and the diagonal uses the
/// singular rule.
pub fn assemble_block<K: Kernel>(
    kernel: &K,
    targets: &[&Panel],
    sources: &[&Panel],
    same: bool,
) -> Mat<f64> {
    let mut a = Mat::<f64>::zeros(3 * targets.len(), 3 * sources.len());
    assemble_block_into(kernel, targets, sources, same, a.as_mut());
    a
}

/// [`assemble_block`] written into `dst` (`3 × targets` by `3 ×
/// sources`, e.g. a block of a larger matrix), every entry overwritten.
pub fn assemble_block_into<K: Kernel>(
    kernel: &K,
    targets: &[&Panel],
    sources: &[&Panel],
    same: bool,
    dst: faer::MatMut<'_, f64>,
) {
    fill(kernel, targets, sources, same, dst, None);
}

/// One 3×3 entry of the single-layer matrix (unit viscosity): the velocity
/// at the collocation point of `target` due to a unit force density on
/// `source`, `(1/8π) ∫_source G(x_target − y) dS_y` with the kernel's
/// Green's function `G` ([`Kernel`]: Oseen tensor `I/r + r rᵀ/r³` in free
/// space, Blake's image system above a wall), by the singular rule when
/// `singular` (the target is the source's own collocation point). Every
/// dense matrix, block and H-matrix entry is this.
pub fn entry<K: Kernel>(
    kernel: &K,
    target: &Panel,
    source: &Panel,
    singular: bool,
) -> Matrix3<f64> {
    panel_integral(kernel, &target.point, source, singular) * (1.0 / (8.0 * PI))
}

/// The one assembly loop: `dst` (and `single`, its single-precision copy,
/// when given) filled with the [`entry`]s of `targets × sources`, in
/// parallel three columns (one source panel) at a time; every entry is
/// overwritten.
fn fill<K: Kernel>(
    kernel: &K,
    targets: &[&Panel],
    sources: &[&Panel],
    same: bool,
    dst: faer::MatMut<'_, f64>,
    single: Option<faer::MatMut<'_, f32>>,
) {
    let shape = (3 * targets.len(), 3 * sources.len());
    assert_eq!((dst.nrows(), dst.ncols()), shape);
    let column =
        |j: usize, mut cols: faer::MatMut<'_, f64>, mut c32: Option<faer::MatMut<'_, f32>>| {
            crate::zeroupper();
            let p = sources[j];
            for (i, t) in targets.iter().enumerate() {
                let k = entry(kernel, t, p, same && i == j);
                for r in 0..3 {
                    for c in 0..3 {
                        cols[(3 * i + r, c)] = k[(r, c)];
                        if let Some(s) = c32.as_mut() {
                            s[(3 * i + r, c)] = k[(r, c)] as f32;
                        }
                    }
                }
            }
        };
    match single {
        Some(s) => {
            assert_eq!((s.nrows(), s.ncols()), shape);
            dst.par_col_chunks_mut(3)
                .zip(s.par_col_chunks_mut(3))
                .enumerate()
                .for_each(|(j, (cols, c32))| column(j, cols, Some(c32)));
        }
        None => dst
            .par_col_chunks_mut(3)
            .enumerate()
            .for_each(|(j, cols)| column(j, cols, None)),
    }
}

/// Solve `A X = B` in place: `A` is overwritten by its LU factors (no copy:
/// the matrix is the largest object in memory), `B` by the solution; by the
/// one LU wrapper ([`mixed::Lu`], double precision), refusing a pivot ratio
/// of 1e-13 or below (a singular system: coincident panels).
pub fn solve_in_place(a: &mut Mat<f64>, b: &mut Mat<f64>) -> Result<()> {
    let lu =
        mixed::Lu::<f64>::factor_with(std::mem::replace(a, Mat::new()), 1e-13).map_err(|e| {
            Error::Singular(format!(
                "boundary-integral matrix is singular ({e}): overlapping or duplicated surfaces?"
            ))
        })?;
    lu.solve_in_place(b.as_mut());
    *a = lu.into_matrix();
    Ok(())
}

/// Reject surfaces that overlap: collocation points of panels of two
/// different surfaces closer than a tenth of the smaller panel (or of one
/// surface closer than 1e-6 of it: duplicates; the tube's inner side at the
/// ramp's kink legitimately folds slightly) make the system singular.
pub fn check_overlap(surfaces: &[&Surface]) -> Result<()> {
    let all: Vec<(usize, &Panel)> = surfaces
        .iter()
        .enumerate()
        .flat_map(|(k, s)| s.panels.iter().map(move |p| (k, p)))
        .collect();
    // Candidates from a cluster tree: the pairs closer than a tenth of the
    // smaller panel lie within a tenth of each one's own size (a scan of
    // all pairs was `N²/2`: seconds at 100k panels).
    let points: Vec<Vector3<f64>> = all.iter().map(|(_, p)| p.point).collect();
    let tree = cluster::ClusterTree::new(&points, 32);
    let bad = all.par_iter().enumerate().find_map_any(|(i, (ki, pi))| {
        let r = Vector3::repeat(0.1 * pi.size);
        let mut hit = None;
        tree.visit_box(&(pi.point - r), &(pi.point + r), |j| {
            let (kj, pj) = &all[j];
            let d = (pi.point - pj.point).norm();
            if j > i
                && hit.is_none()
                && d < if ki == kj { 1e-6 } else { 0.1 } * pi.size.min(pj.size)
            {
                hit = Some((surfaces[*ki].role.name(), surfaces[*kj].role.name(), d));
            }
        });
        hit
    });
    match bad {
        Some((a, b, d)) => Err(Error::Singular(format!(
            "boundary-integral system would be singular: panels of `{a}` and `{b}` coincide (distance {d:.3e}); surfaces overlap"
        ))),
        None => Ok(()),
    }
}

/// Rigid-body velocity `U + Ω × x` of a unit motion `k ∈ 0..6` (translations then rotations).
pub fn unit_motion(k: usize, x: &Vector3<f64>) -> Vector3<f64> {
    let mut e = Vector3::zeros();
    e[k % 3] = 1.0;
    if k < 3 { e } else { e.cross(x) }
}

/// Resistance matrix of rigid `moving` surfaces among `surfaces` (the others
/// held fixed) in free space ([`Oseen`]), about the origin, in viscosity
/// `mu`: `6m × 6m`, with "fluid wrench on the parts = −R · motions". Also
/// returns the unknown count.
pub fn resistance(
    surfaces: &[&Surface],
    moving: &[usize],
    mu: f64,
) -> Result<(nalgebra::DMatrix<f64>, usize)> {
    resistance_with(&Oseen, surfaces, moving, mu)
}

/// [`resistance`] with any kernel, by the dense LU (the reference: the
/// validation studies use it; swimmer scenes choose with `mesh.solver`).
pub fn resistance_with<K: Kernel>(
    kernel: &K,
    surfaces: &[&Surface],
    moving: &[usize],
    mu: f64,
) -> Result<(nalgebra::DMatrix<f64>, usize)> {
    resistance_solved(
        kernel,
        surfaces,
        moving,
        mu,
        fast::Solver::Dense,
        &fast::FastOptions::default(),
    )
    .map(|r| (r.matrix, r.unknowns))
}

/// A resistance as solved: the matrix, its unknown count, what the fast
/// solve did (if it was used) and the solve that answered.
#[derive(Debug, Clone)]
pub struct SolvedResistance {
    /// `6m × 6m` about the origin, fluid wrench = `−R · motions`.
    pub matrix: nalgebra::DMatrix<f64>,
    /// Unknowns of the solve (three per panel).
    pub unknowns: usize,
    /// What the fast solve did, when it was used.
    pub fast: Option<fast::FastStats>,
    /// The solve that answered.
    pub solver: Solved,
}

/// The solve that answered, as reported (`solver` in `heliswim bem --json`,
/// spelled as [`Solved::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Solved {
    /// The fast solve ([`fast::Solver::Hmatrix`]).
    #[serde(rename = "H-matrix + GMRES")]
    Hmatrix,
    /// The double-precision dense LU ([`fast::Solver::Dense`], or the
    /// mixed solve's fallback).
    #[serde(rename = "dense LU")]
    Dense,
    /// The mixed-precision dense solve ([`mixed::solve_dense`]).
    #[serde(rename = "single-precision LU + GMRES (mixed)")]
    Mixed,
}

impl Solved {
    /// The name as reported.
    pub fn name(self) -> &'static str {
        match self {
            Solved::Hmatrix => "H-matrix + GMRES",
            Solved::Dense => "dense LU",
            Solved::Mixed => "single-precision LU + GMRES (mixed)",
        }
    }
}

impl std::fmt::Display for Solved {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The one driver from surfaces to densities: solve `A X = rhs` for the
/// single-layer matrix `A` of `surfaces` (unit viscosity) by the linear
/// solver `solver` picks for them ([`fast::Solver::is_fast`]): the fast
/// H-matrix + GMRES solve above its threshold (its plan checked as it is
/// built), the mixed-precision or the double-precision dense LU below (the
/// plan checked first); overlapping surfaces refused first. Returns the
/// solution, what the fast solve did, and which solve answered.
pub fn solve_system<K: Kernel>(
    kernel: &K,
    surfaces: &[&Surface],
    mut rhs: Mat<f64>,
    solver: fast::Solver,
    options: &fast::FastOptions,
) -> Result<(Mat<f64>, Option<fast::FastStats>, Solved)> {
    let n: usize = surfaces.iter().map(|s| s.panels.len()).sum();
    let wall = Surface::open_wall(surfaces);
    let is_fast = solver.is_fast(n, wall);
    if !is_fast {
        plan::ResourcePlan::for_solver(solver, [n - wall, 0, wall], rhs.ncols()).check()?;
    }
    check_overlap(surfaces)?;
    if is_fast {
        let (panels, group) = Surface::flatten(surfaces);
        let mut options = *options;
        if surfaces.iter().any(|s| s.role == Role::ChannelWall) {
            options.h.tol = options.h.tol.min(fast::CHANNEL_H_TOL);
        }
        let (x, st) = fast::solve(
            kernel,
            &panels,
            &group,
            rhs.as_ref(),
            &options,
            plan::limit().0,
        )?;
        Ok((x, Some(st), Solved::Hmatrix))
    } else if solver.is_mixed() {
        let (a, a32) = assemble_with_single(kernel, surfaces);
        let steps = mixed::solve_dense_with(a, a32, &mut rhs)?;
        let method = if steps.is_some() {
            Solved::Mixed
        } else {
            Solved::Dense
        };
        Ok((rhs, None, method))
    } else {
        let mut a = assemble(kernel, surfaces);
        solve_in_place(&mut a, &mut rhs)?;
        Ok((rhs, None, Solved::Dense))
    }
}

/// [`resistance_with`] by the given solver; also returns what the fast
/// solve did, when it was used, and the name of the solve that answered
/// ([`Solved`]).
pub fn resistance_solved<K: Kernel>(
    kernel: &K,
    surfaces: &[&Surface],
    moving: &[usize],
    mu: f64,
    solver: fast::Solver,
    options: &fast::FastOptions,
) -> Result<SolvedResistance> {
    let n: usize = surfaces.iter().map(|s| s.panels.len()).sum();
    let n3 = 3 * n;
    let m = moving.len();
    let mut offsets = vec![0];
    for s in surfaces {
        offsets.push(offsets.last().unwrap() + s.panels.len());
    }
    let mut rhs = Mat::<f64>::zeros(n3, 6 * m);
    for (pi, &p) in moving.iter().enumerate() {
        for k in 0..6 {
            for (j, panel) in surfaces[p].panels.iter().enumerate() {
                let u = unit_motion(k, &panel.point);
                for c in 0..3 {
                    rhs[(3 * (offsets[p] + j) + c, 6 * pi + k)] = u[c];
                }
            }
        }
    }
    let (sol, stats, method) = solve_system(kernel, surfaces, rhs, solver, options)?;
    let mut r = nalgebra::DMatrix::zeros(6 * m, 6 * m);
    for (pi, &p) in moving.iter().enumerate() {
        for col in 0..6 * m {
            let mut f = Vector3::zeros();
            let mut t = Vector3::zeros();
            for (j, panel) in surfaces[p].panels.iter().enumerate() {
                let row = 3 * (offsets[p] + j);
                let fj = Vector3::new(sol[(row, col)], sol[(row + 1, col)], sol[(row + 2, col)]);
                f += fj * panel.area;
                t += panel.moment.cross(&fj);
            }
            for c in 0..3 {
                r[(6 * pi + c, col)] = mu * f[c];
                r[(6 * pi + 3 + c, col)] = mu * t[c];
            }
        }
    }
    if r.iter().any(|v| !v.is_finite()) {
        return Err(Error::Singular(
            "boundary-integral system is singular (overlapping or degenerate surfaces?)".into(),
        ));
    }
    let meshed: Vec<bool> = moving
        .iter()
        .map(|&p| !surfaces[p].panels.is_empty())
        .collect();
    check_positive(&|i| r[(i, i)], &meshed)?;
    Ok(SolvedResistance {
        matrix: r,
        unknowns: n3,
        fast: stats,
        solver: method,
    })
}

/// Refuse a resistance with a diagonal entry that is not positive on a
/// part with panels (`meshed[k]` for the `k`-th part's six rows; `diag(i)`
/// the `i`-th diagonal entry): the exact resistance of rigid parts is
/// positive definite (the dissipation of any rigid motion is positive;
/// Happel & Brenner 1965, §5-3), so such an entry is a discretisation that
/// does not resolve the scene — never reported as a drag.
pub fn check_positive(diag: &dyn Fn(usize) -> f64, meshed: &[bool]) -> Result<()> {
    for (k, m) in meshed.iter().enumerate() {
        if !m {
            continue;
        }
        for i in 6 * k..6 * k + 6 {
            let d = diag(i);
            if d.is_nan() || d <= 0.0 {
                return Err(Error::Singular(format!(
                    "the boundary-integral resistance has a non-positive diagonal entry ({}, row {i}): the mesh does not resolve the scene (surfaces closer than its panels?); refine the mesh",
                    crate::error::num(d)
                )));
            }
        }
    }
    Ok(())
}

/// Force densities (per area, on the fluid) for prescribed rigid motions
/// `(U, Ω)` about the origin of each surface (`None` = held fixed), viscosity
/// `mu`, in free space ([`Oseen`]).
pub fn densities(
    surfaces: &[&Surface],
    motions: &[Option<(Vector3<f64>, Vector3<f64>)>],
    mu: f64,
) -> Result<Vec<Vector3<f64>>> {
    densities_with(&Oseen, surfaces, motions, mu)
}

/// [`densities`] with any kernel, by the double-precision dense LU (the
/// reference).
pub fn densities_with<K: Kernel>(
    kernel: &K,
    surfaces: &[&Surface],
    motions: &[Option<(Vector3<f64>, Vector3<f64>)>],
    mu: f64,
) -> Result<Vec<Vector3<f64>>> {
    let options = fast::FastOptions::default();
    densities_solved(kernel, surfaces, motions, mu, fast::Solver::Dense, &options)
}

/// The right-hand side of a rigid-motion solve: each panel's collocation
/// velocity `U + Ω × x` (zero on surfaces without a motion), `n3` rows.
fn motion_rhs(
    surfaces: &[&Surface],
    motions: &[Option<(Vector3<f64>, Vector3<f64>)>],
    n3: usize,
) -> Mat<f64> {
    let mut rhs = Mat::<f64>::zeros(n3, 1);
    let mut row = 0;
    for (s, m) in surfaces.iter().zip(motions) {
        for p in &s.panels {
            if let Some((u, w)) = m {
                let v = u + w.cross(&p.point);
                for c in 0..3 {
                    rhs[(row + c, 0)] = v[c];
                }
            }
            row += 3;
        }
    }
    rhs
}

/// [`densities_with`] by the linear solver `solver` chooses for these
/// panels ([`fast::Solver::is_fast`]): the fast H-matrix + GMRES solve
/// with one right-hand side above its threshold, the mixed-precision or
/// the double-precision dense LU below; the plan checked for that solver.
pub fn densities_solved<K: Kernel>(
    kernel: &K,
    surfaces: &[&Surface],
    motions: &[Option<(Vector3<f64>, Vector3<f64>)>],
    mu: f64,
    solver: fast::Solver,
    options: &fast::FastOptions,
) -> Result<Vec<Vector3<f64>>> {
    let n: usize = surfaces.iter().map(|s| s.panels.len()).sum();
    let rhs = motion_rhs(surfaces, motions, 3 * n);
    let (sol, _, _) = solve_system(kernel, surfaces, rhs, solver, options)?;
    let f: Vec<Vector3<f64>> = (0..n)
        .map(|j| Vector3::new(sol[(3 * j, 0)], sol[(3 * j + 1, 0)], sol[(3 * j + 2, 0)]) * mu)
        .collect();
    if f.iter().any(|v| !v.iter().all(|x| x.is_finite())) {
        return Err(Error::NonFinite("boundary-integral densities".into()));
    }
    Ok(f)
}

/// Fluid velocity at `points` from panel densities `f` (as returned by
/// [`densities`]): `u(x) = 1/(8πμ) Σ_p ∫_p G(x, y) dS_y f_p`, with the
/// distance-adapted panel rules (accurate up to about a tenth of a panel
/// from the surface). Inside a rigid closed surface this is its rigid motion.
pub fn velocity_at(
    surfaces: &[&Surface],
    f: &[Vector3<f64>],
    mu: f64,
    points: &[Vector3<f64>],
) -> Vec<Vector3<f64>> {
    velocity_at_with(&Oseen, surfaces, f, mu, points)
}

/// [`velocity_at`] with any kernel.
pub fn velocity_at_with<K: Kernel>(
    kernel: &K,
    surfaces: &[&Surface],
    f: &[Vector3<f64>],
    mu: f64,
    points: &[Vector3<f64>],
) -> Vec<Vector3<f64>> {
    let panels: Vec<&Panel> = surfaces.iter().flat_map(|s| s.panels.iter()).collect();
    let scale = 1.0 / (8.0 * PI * mu);
    points
        .par_iter()
        .map(|x| {
            crate::zeroupper();
            panels
                .iter()
                .zip(f)
                .map(|(p, fp)| panel_integral(kernel, x, p, false) * fp)
                .sum::<Vector3<f64>>()
                * scale
        })
        .collect()
}
