//! Curved-panel discretisations of smooth surfaces for the boundary-integral
//! solver.
//!
//! Every surface is a union of smooth parametric patches `X(u, v)`, periodic
//! in `v ∈ [0, 2π)`, cut into rings of constant-`u` intervals and each ring
//! into `n_v ≈ circumference/h` equal `v` intervals (odd rings offset by half
//! a cell). A [`Cell`] is one such parameter rectangle on its patch, rigidly
//! placed; a [`Panel`] is a cell with its collocation point (the image of the
//! rectangle's centre) and its quadrature rules, Gauss rules mapped through
//! the exact parametrisation (surface Jacobian `|X_u × X_v|`, `X_u` by
//! central differences). A panel keeps its cell, so that the near-singular
//! quadrature ([`crate::hydro::bem::quadrature`]) can integrate any part of
//! it through the exact surface. Cells may be split ([`grading`]): the
//! piecewise-constant collocation needs no conforming mesh, so a cell cut
//! into four beside an uncut neighbour is a valid mesh.

pub mod grading;
mod patches;

pub use patches::{
    CapPatch, CylinderPatch, DiskCapPatch, DiskPatch, Revolved, TubePatch, body_cells,
    body_panel_count, body_surface, meridian_length, tail_cells, tail_panel_count, tail_surface,
    total_area, tube_frame,
};

use crate::quadrature::GaussLegendre;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;
use std::sync::Arc;

/// A smooth parametric patch, periodic in `v` with period `2π`, whose
/// `u`-lines are rings: `X(u, v) = c(u) + a(u) cos v + b(u) sin v` (every
/// surface here: surfaces of revolution, the cylinder and its disks, and the
/// tube about the helical centreline with its caps).
pub trait Patch: Send + Sync {
    /// Parameter range `[u0, u1]`.
    fn u_range(&self) -> (f64, f64);
    /// The ring at `u`: `[c, a, b]` with `X(u, v) = c + a cos v + b sin v`.
    fn ring(&self, u: f64) -> [Vector3<f64>; 3];
    /// Point on the surface.
    fn point(&self, u: f64, v: f64) -> Vector3<f64> {
        on_ring(&self.ring(u), v.cos(), v.sin())
    }
    /// Approximate arc length of the `u` lines (for choosing the ring count).
    fn u_length(&self) -> f64;
    /// Approximate circumference of the ring at `u` (for choosing `n_v`).
    fn circumference(&self, u: f64) -> f64;
    /// Panel-size multiplier at `u` (grading; 1 = uniform).
    fn grading(&self, _u: f64) -> f64 {
        1.0
    }
    /// Ratio of ring spacing to azimuthal spacing (elongated panels on slender tubes).
    fn aspect(&self, _u: f64) -> f64 {
        1.0
    }
}

/// A parameter rectangle `[u_a, u_b, v_a, v_b]`.
pub type Rect = [f64; 4];

/// One parameter rectangle of a patch, placed rigidly (`y ↦ rot·y + shift`).
#[derive(Clone)]
pub struct Cell {
    patch: Arc<dyn Patch>,
    rect: Rect,
    /// The `u` width that sets the Jacobian's finite-difference step: the
    /// rectangle's own when it was cut, kept by its sub-rectangles (a step
    /// of `1e-6` of a tiny sub-rectangle's width would lose the derivative
    /// to rounding).
    du: f64,
    rot: Matrix3<f64>,
    shift: Vector3<f64>,
}

impl std::fmt::Debug for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cell").field("rect", &self.rect).finish()
    }
}

/// Where a (sub-)rectangle of a cell lies: the image of its centre, its
/// size (largest distance from the centre to a corner) and its chord
/// lengths across `u` and across `v` through the centre.
#[derive(Debug, Clone, Copy)]
pub struct Outline {
    /// Image of the rectangle's centre.
    pub centre: Vector3<f64>,
    /// Largest distance from the centre to a corner.
    pub size: f64,
    /// Chord from `(u_a, v_c)` to `(u_b, v_c)`.
    pub len_u: f64,
    /// Chord from `(u_c, v_a)` to `(u_c, v_b)`.
    pub len_v: f64,
    /// Half the longest length across the rectangle along a parameter line
    /// (through its centre or along its edges; each as two chords, so that
    /// the arc of a strongly curved cell counts, not its chord): the
    /// half-width that sets the Gauss rules' accuracy. A polar cell, a third
    /// of a ring round the pole, is widest along its outer edge, a 120° arc.
    pub half_width: f64,
}

impl Outline {
    /// The two or four rectangles `r` (whose outline this is) is cut into:
    /// across its longer chord, or both ways when neither chord is 1.5
    /// times the other (cutting keeps the pieces nearest to square). The
    /// count is the second element.
    pub fn cut(&self, r: &Rect) -> ([Rect; 4], usize) {
        let [ua, ub, va, vb] = *r;
        let (um, vm) = (0.5 * (ua + ub), 0.5 * (va + vb));
        if self.len_u > 1.5 * self.len_v {
            ([[ua, um, va, vb], [um, ub, va, vb], *r, *r], 2)
        } else if self.len_v > 1.5 * self.len_u {
            ([[ua, ub, va, vm], [ua, ub, vm, vb], *r, *r], 2)
        } else {
            (
                [
                    [ua, um, va, vm],
                    [um, ub, va, vm],
                    [ua, um, vm, vb],
                    [um, ub, vm, vb],
                ],
                4,
            )
        }
    }
}

impl Cell {
    /// The rectangle `rect` of `patch`, unplaced.
    pub fn new(patch: Arc<dyn Patch>, rect: Rect) -> Self {
        Cell {
            patch,
            rect,
            du: rect[1] - rect[0],
            rot: Matrix3::identity(),
            shift: Vector3::zeros(),
        }
    }

    /// The parameter rectangle.
    pub fn rect(&self) -> Rect {
        self.rect
    }

    /// The same patch and placement on the sub-rectangle `rect` (a cell
    /// split by [`grading`]).
    pub fn with_rect(&self, rect: Rect) -> Self {
        Cell {
            rect,
            ..self.clone()
        }
    }

    fn place(&self, y: Vector3<f64>) -> Vector3<f64> {
        self.rot * y + self.shift
    }

    fn rings(&self, u: f64) -> Rings {
        Rings::new(self.patch.as_ref(), u, self.du)
    }

    /// The point at `(u, v)`, placed.
    pub fn point(&self, u: f64, v: f64) -> Vector3<f64> {
        self.place(self.patch.point(u, v))
    }

    /// The point at `(u, v)`, placed, and the surface Jacobian `|X_u × X_v|`
    /// there (area per unit `du dv`).
    pub fn point_and_jacobian(&self, u: f64, v: f64) -> (Vector3<f64>, f64) {
        let (x, jac) = self.rings(u).point_and_jacobian(v);
        (self.place(x), jac)
    }

    /// The unit normal `X_u × X_v / |X_u × X_v|` at `(u, v)`, placed (its
    /// sign is the parametrisation's).
    pub fn normal(&self, u: f64, v: f64) -> Vector3<f64> {
        let r = self.rings(u);
        let (sin, cos) = v.sin_cos();
        let [c, rp, rm] = &r.0;
        let xu = (on_ring(rp, cos, sin) - on_ring(rm, cos, sin)) / (2.0 * r.1);
        let xv = c[2] * cos - c[1] * sin;
        (self.rot * xu.cross(&xv)).normalize()
    }

    /// [`Outline`] of the rectangle `r` (inside this cell's patch).
    pub fn outline(&self, r: &Rect) -> Outline {
        let (uc, vc) = (0.5 * (r[0] + r[1]), 0.5 * (r[2] + r[3]));
        let rings = [r[0], uc, r[1]].map(|u| self.patch.ring(u));
        let at = |k: usize, v: f64| self.place(on_ring(&rings[k], v.cos(), v.sin()));
        let centre = at(1, vc);
        let size = [(0, r[2]), (2, r[2]), (2, r[3]), (0, r[3])]
            .iter()
            .map(|&(k, v)| (at(k, v) - centre).norm())
            .fold(0.0, f64::max);
        // Lengths across the rectangle along its parameter lines, each as
        // two chords through the line's midpoint (a 120° arc: 0.95 of it).
        let across_u =
            [r[2], vc, r[3]].map(|v| (at(1, v) - at(0, v)).norm() + (at(2, v) - at(1, v)).norm());
        let across_v =
            [0, 1, 2].map(|k| (at(k, vc) - at(k, r[2])).norm() + (at(k, r[3]) - at(k, vc)).norm());
        Outline {
            centre,
            size,
            len_u: across_u[1],
            len_v: across_v[1],
            half_width: 0.5 * across_u.into_iter().chain(across_v).fold(0.0, f64::max),
        }
    }

    /// The `n × n` tensor Gauss rule on the rectangle `r` (points placed,
    /// weights including the surface Jacobian), appended to `out`.
    pub fn gauss(&self, r: &Rect, n: usize, out: &mut Vec<(Vector3<f64>, f64)>) {
        let g = gauss_legendre(n);
        for (u, wu) in g.on_interval(r[0], r[1]) {
            let rings = self.rings(u);
            for (v, wv) in g.on_interval(r[2], r[3]) {
                let (x, jac) = rings.point_and_jacobian(v);
                out.push((self.place(x), wu * wv * jac));
            }
        }
    }

    /// Four Duffy triangles from the rectangle's centre to its corners,
    /// `n × n` Gauss points each (the Duffy Jacobian cancels a `1/r`
    /// singularity at the centre's image).
    fn duffy(&self, n: usize) -> Vec<(Vector3<f64>, f64)> {
        let [ua, ub, va, vb] = self.rect;
        let g = gauss_legendre(n);
        let c = (0.5 * (ua + ub), 0.5 * (va + vb));
        let corners = [(ua, va), (ub, va), (ub, vb), (ua, vb)];
        let mut out = Vec::with_capacity(4 * n * n);
        for k in 0..4 {
            let a = corners[k];
            let b = corners[(k + 1) % 4];
            let e1 = (a.0 - c.0, a.1 - c.1);
            let e2 = (b.0 - a.0, b.1 - a.1);
            let det = (e1.0 * e2.1 - e1.1 * e2.0).abs();
            // The two triangles on the v-edges keep u fixed along t: their
            // rings are reused (the last one is remembered).
            let mut last: Option<(f64, Rings)> = None;
            for (s, ws) in g.on_interval(0.0, 1.0) {
                for (t, wt) in g.on_interval(0.0, 1.0) {
                    let u = c.0 + s * (e1.0 + t * e2.0);
                    let v = c.1 + s * (e1.1 + t * e2.1);
                    if last.as_ref().is_none_or(|l| l.0 != u) {
                        last = Some((u, self.rings(u)));
                    }
                    let (x, jac) = last.as_ref().expect("just set").1.point_and_jacobian(v);
                    out.push((self.place(x), ws * wt * s * det * jac));
                }
            }
        }
        out
    }

    /// This cell shifted by `shift` (tests of the grading).
    #[cfg(test)]
    pub(crate) fn moved_for_tests(&self, shift: &Vector3<f64>) -> Cell {
        self.moved(&Matrix3::identity(), shift)
    }

    /// This cell moved rigidly: `y ↦ rot·y + shift` after its placement.
    fn moved(&self, rot: &Matrix3<f64>, shift: &Vector3<f64>) -> Cell {
        Cell {
            rot: rot * self.rot,
            shift: rot * self.shift + shift,
            ..self.clone()
        }
    }
}

/// The `n`-point Gauss–Legendre rule, built once per `n` (`n ≤ 16`).
fn gauss_legendre(n: usize) -> &'static GaussLegendre {
    static RULES: std::sync::OnceLock<Vec<GaussLegendre>> = std::sync::OnceLock::new();
    let rules = RULES.get_or_init(|| (0..=16).map(GaussLegendre::new).collect());
    &rules[n.min(16)]
}

/// A curved panel: one [`Cell`] with its collocation point (the image of
/// the rectangle's centre) and quadrature rules of increasing order for
/// near and singular integration.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Collocation point `X(u_c, v_c)`.
    pub point: Vector3<f64>,
    /// Area.
    pub area: f64,
    /// First moment `∫ y dA` (for torques).
    pub moment: Vector3<f64>,
    /// Largest distance from the collocation point to a corner.
    pub size: f64,
    /// Half the longest length across the cell ([`Outline::half_width`]):
    /// the near-singular quadrature's measure of the panel.
    pub half_width: f64,
    /// Tensor Gauss rules (points, weights including the surface Jacobian)
    /// with [`RULE_ORDERS`] points per direction.
    pub rules: [Vec<(Vector3<f64>, f64)>; 4],
    /// Singular rule for the panel's own collocation point: four Duffy
    /// triangles from the centre to the cell corners, 8 × 8 Gauss points each
    /// (the Duffy Jacobian cancels the `1/r` singularity of the Stokeslet).
    pub singular: Vec<(Vector3<f64>, f64)>,
    /// The images of the cell's corners `(u_a,v_a), (u_b,v_a), (u_b,v_b),
    /// (u_a,v_b)`: the panel as a quadrilateral for output (VTK), not used
    /// in any integral.
    pub corners: [Vector3<f64>; 4],
    /// The panel's cell: its patch, rectangle and placement.
    pub cell: Cell,
    /// The lowest of [`Panel::rules`] (an index) that integrates the
    /// panel's own geometry — its area and first moment — to within
    /// [`GEOMETRY_TOL`] of the 8 × 8 rule. A far target's integrand is as
    /// smooth as the panel, so no lower rule may be used on it: a polar
    /// panel, one third of a ring round the pole, spans 120° of its ring,
    /// where the 2 × 2 rule misses the area by 4e-3.
    pub min_rule: usize,
}

/// Relative error of a panel's area and first moment (over area × size)
/// that its lowest usable rule must meet ([`Panel::min_rule`]): the
/// near-singular quadrature's tolerance
/// ([`crate::hydro::bem::quadrature::QUAD_TOL`]).
pub const GEOMETRY_TOL: f64 = 1e-7;

/// Points per direction of a panel's tensor rules ([`Panel::rules`]).
pub const RULE_ORDERS: [usize; 4] = [2, 3, 4, 8];

impl Panel {
    /// The panel of `cell`: collocation point, rules, area, moment, size.
    pub fn new(cell: Cell) -> Panel {
        let r = cell.rect;
        let point = cell.point(0.5 * (r[0] + r[1]), 0.5 * (r[2] + r[3]));
        let rules = RULE_ORDERS.map(|n| {
            let mut v = Vec::with_capacity(n * n);
            cell.gauss(&r, n, &mut v);
            v
        });
        let area: f64 = rules[3].iter().map(|(_, w)| w).sum();
        let moment: Vector3<f64> = rules[3].iter().map(|(y, w)| y * *w).sum();
        let corners =
            [(r[0], r[2]), (r[1], r[2]), (r[1], r[3]), (r[0], r[3])].map(|(u, v)| cell.point(u, v));
        let size = corners
            .iter()
            .map(|c| (c - point).norm())
            .fold(0.0, f64::max);
        let moment_of =
            |r: &[(Vector3<f64>, f64)]| r.iter().map(|(y, w)| y * *w).sum::<Vector3<f64>>();
        let min_rule = (0..3)
            .find(|&k| {
                let a: f64 = rules[k].iter().map(|(_, w)| w).sum();
                (a - area).abs() <= GEOMETRY_TOL * area
                    && (moment_of(&rules[k]) - moment).norm() <= GEOMETRY_TOL * area * size
            })
            .unwrap_or(3);
        let half_width = cell.outline(&r).half_width;
        Panel {
            point,
            area,
            moment,
            size,
            half_width,
            corners,
            rules,
            singular: cell.duffy(8),
            cell,
            min_rule,
        }
    }

    /// The panel moved rigidly: `y ↦ rot·y + shift`.
    pub fn transformed(&self, rot: &Matrix3<f64>, shift: &Vector3<f64>) -> Panel {
        self.moved(rot, shift, true)
    }

    /// [`Panel::transformed`], the singular rule moved too only when
    /// `singular` (otherwise left empty: the moved panel's integral over
    /// itself is not available). Of a panel's 349 quadrature points the
    /// singular rule holds 256; the time stepper's moved panels never meet
    /// themselves in free space or a channel (their own blocks are turned
    /// from the reference ones), so it skips them.
    pub fn moved(
        &self,
        rot: &nalgebra::Matrix3<f64>,
        shift: &Vector3<f64>,
        singular: bool,
    ) -> Panel {
        let map = |v: &[(Vector3<f64>, f64)]| {
            v.iter()
                .map(|(y, w)| (rot * y + shift, *w))
                .collect::<Vec<_>>()
        };
        Panel {
            point: rot * self.point + shift,
            area: self.area,
            moment: rot * self.moment + shift * self.area,
            size: self.size,
            half_width: self.half_width,
            corners: self.corners.map(|c| rot * c + shift),
            rules: self.rules.each_ref().map(|r| map(r)),
            singular: if singular {
                map(&self.singular)
            } else {
                Vec::new()
            },
            cell: self.cell.moved(rot, shift),
            min_rule: self.min_rule,
        }
    }
}

/// `c + a cos v + b sin v` for the ring `[c, a, b]`.
fn on_ring(r: &[Vector3<f64>; 3], cos: f64, sin: f64) -> Vector3<f64> {
    r[0] + r[1] * cos + r[2] * sin
}

/// The rings at `u` and `u ± ε` (`ε = 1e-6 du`), from which
/// [`Rings::point_and_jacobian`] takes a point and its surface Jacobian.
struct Rings([[Vector3<f64>; 3]; 3], f64);

impl Rings {
    fn new(p: &dyn Patch, u: f64, du: f64) -> Self {
        let eu = 1e-6 * du.abs().max(1e-300);
        Rings([p.ring(u), p.ring(u + eu), p.ring(u - eu)], eu)
    }

    /// The point at `v` and the surface Jacobian `|X_u × X_v|` there: `X_u`
    /// by central differences in `u` (step `ε`), `X_v = −a sin v + b cos v`
    /// exactly. Three ring evaluations serve every `v` of a ring (an 8 × 8
    /// rule took 320 point evaluations, now 24 ring evaluations; meshing
    /// ~2.5× faster, `docs/numerics/performance-notes.md`). The Jacobians differ from the former
    /// all-difference ones by the differences' error, ~1e-10 relative
    /// (base case: velocities and forces moved by ≤ 2e-11).
    fn point_and_jacobian(&self, v: f64) -> (Vector3<f64>, f64) {
        let (sin, cos) = v.sin_cos();
        let [r, rp, rm] = &self.0;
        let xu = (on_ring(rp, cos, sin) - on_ring(rm, cos, sin)) / (2.0 * self.1);
        let xv = r[2] * cos - r[1] * sin;
        (on_ring(r, cos, sin), xu.cross(&xv).norm())
    }
}

/// Cumulative ring count along `u` (2000 samples) for spacing `h × grading`.
fn ring_density(p: &dyn Patch, h: f64) -> Vec<f64> {
    let (u0, u1) = p.u_range();
    let len = p.u_length();
    let fine = 2000;
    let du = (u1 - u0) / fine as f64;
    let mut cum = vec![0.0];
    for i in 0..fine {
        let u = u0 + (i as f64 + 0.5) * du;
        let g = p.grading(u).max(1e-6);
        cum.push(cum[i] + len / fine as f64 / (h * g * p.aspect(u)));
    }
    cum
}

/// Ring edges in `u`, spaced `h × grading` in arc length.
fn ring_edges(p: &dyn Patch, h: f64) -> Vec<f64> {
    let (u0, u1) = p.u_range();
    let fine = 2000;
    let du = (u1 - u0) / fine as f64;
    let cum = ring_density(p, h);
    let total = cum[fine];
    let n = total.ceil().max(1.0) as usize;
    let mut edges = Vec::with_capacity(n + 1);
    let mut j = 0;
    for k in 0..=n {
        let target = total * k as f64 / n as f64;
        while j < fine && cum[j + 1] < target {
            j += 1;
        }
        let j1 = (j + 1).min(fine);
        let t = if cum[j1] > cum[j] {
            (target - cum[j]) / (cum[j1] - cum[j])
        } else {
            0.0
        };
        edges.push(u0 + (j as f64 + t) * du);
    }
    edges[0] = u0;
    edges[n] = u1;
    edges
}

/// Panels around the ring `[a, b]` in `u`.
fn ring_panels(p: &dyn Patch, h: f64, a: f64, b: f64) -> usize {
    let u = 0.5 * (a + b);
    ((p.circumference(u) / (h * p.grading(u))).round() as usize).max(3)
}

/// Bytes one panel holds: its fields and its quadrature points (2², 3², 4²
/// and 8² tensor rules and the 4 × 8² Duffy rule).
pub const PANEL_BYTES: usize = std::mem::size_of::<Panel>()
    + (4 + 9 + 16 + 64 + 256) * std::mem::size_of::<(Vector3<f64>, f64)>();

/// The number of panels [`panels`] would cut `p` into at spacing `h`,
/// computed from the ring layout alone (nothing meshed); `None` when it would
/// exceed `max` (or `h` is not a usable spacing).
pub fn panel_count(p: &dyn Patch, h: f64, max: usize) -> Option<usize> {
    if !(h.is_finite() && h > 0.0) {
        return None;
    }
    let total = *ring_density(p, h).last()?;
    if !total.is_finite() || total.ceil() > max as f64 {
        return None;
    }
    let edges = ring_edges(p, h);
    let mut n = 0usize;
    for k in 0..edges.len() - 1 {
        n = n.checked_add(ring_panels(p, h, edges[k], edges[k + 1]))?;
        if n > max {
            return None;
        }
    }
    Some(n)
}

/// The cells of a patch at spacing `h` (times the patch's grading): rings
/// of constant-`u` intervals, each cut into equal `v` intervals.
pub fn cells(p: &Arc<dyn Patch>, h: f64) -> Vec<Cell> {
    let edges = ring_edges(p.as_ref(), h);
    let mut out = Vec::new();
    for k in 0..edges.len() - 1 {
        let (a, b) = (edges[k], edges[k + 1]);
        let nv = ring_panels(p.as_ref(), h, a, b);
        let dv = 2.0 * PI / nv as f64;
        let offset = if k % 2 == 1 { 0.5 * dv } else { 0.0 };
        for j in 0..nv {
            let va = offset + dv * j as f64;
            out.push(Cell::new(p.clone(), [a, b, va, va + dv]));
        }
    }
    out
}

/// The panels of `cells` (quadrature rules built in parallel).
pub fn build(cells: Vec<Cell>) -> Vec<Panel> {
    use rayon::prelude::*;
    cells
        .into_par_iter()
        .map(|c| {
            crate::zeroupper();
            Panel::new(c)
        })
        .collect()
}

/// Cut a patch into curved panels of size about `h` (times the patch's grading).
pub fn panels(p: impl Patch + 'static, h: f64) -> Vec<Panel> {
    let p: Arc<dyn Patch> = Arc::new(p);
    build(cells(&p, h))
}
