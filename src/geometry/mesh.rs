//! Curved-panel discretisations of smooth surfaces for the boundary-integral
//! solver.
//!
//! Every surface is a union of smooth parametric patches `X(u, v)`, periodic
//! in `v ∈ [0, 2π)`, cut into rings of constant-`u` intervals and each ring
//! into `n_v ≈ circumference/h` equal `v` intervals (odd rings offset by half
//! a cell). A [`Panel`] is one such parameter cell, kept curved: its
//! collocation point is the image of the cell centre, and its integrals use
//! Gauss rules mapped through the exact parametrisation (surface Jacobian
//! `|X_u × X_v|` by central differences).

use crate::quadrature::GaussLegendre;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// A smooth parametric patch, periodic in `v` with period `2π`, whose
/// `u`-lines are rings: `X(u, v) = c(u) + a(u) cos v + b(u) sin v` (every
/// surface here: surfaces of revolution, the cylinder and its disks, and the
/// tube about the helical centreline with its caps).
pub trait Patch: Sync {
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

/// A curved panel: one parameter cell `[u_a, u_b] × [v_a, v_b]` of a patch,
/// with its collocation point (the image of the cell centre) and quadrature
/// rules of increasing order for near and singular integration.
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
    /// Tensor Gauss rules (points, weights including the surface Jacobian)
    /// with 2, 3, 4 and 8 points per direction.
    pub rules: [Vec<(Vector3<f64>, f64)>; 4],
    /// Singular rule for the panel's own collocation point: four Duffy
    /// triangles from the centre to the cell corners, 8 × 8 Gauss points each
    /// (the Duffy Jacobian cancels the `1/r` singularity of the Stokeslet).
    pub singular: Vec<(Vector3<f64>, f64)>,
    /// The images of the cell's corners `(u_a,v_a), (u_b,v_a), (u_b,v_b),
    /// (u_a,v_b)`: the panel as a quadrilateral for output (VTK), not used
    /// in any integral.
    pub corners: [Vector3<f64>; 4],
}

impl Panel {
    /// The panel moved rigidly: `y ↦ rot·y + shift`.
    pub fn transformed(&self, rot: &nalgebra::Matrix3<f64>, shift: &Vector3<f64>) -> Panel {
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
            corners: self.corners.map(|c| rot * c + shift),
            rules: self.rules.each_ref().map(|r| map(r)),
            singular: if singular {
                map(&self.singular)
            } else {
                Vec::new()
            },
        }
    }
}

/// `c + a cos v + b sin v` for the ring `[c, a, b]`.
fn on_ring(r: &[Vector3<f64>; 3], cos: f64, sin: f64) -> Vector3<f64> {
    r[0] + r[1] * cos + r[2] * sin
}

/// The rings at `u` and `u ± ε` (`ε = 1e-6 du`), from which
/// [`point_and_jacobian`] takes a point and its surface Jacobian.
struct Rings([[Vector3<f64>; 3]; 3], f64);

impl Rings {
    fn new(p: &dyn Patch, u: f64, du: f64) -> Self {
        let eu = 1e-6 * du.abs().max(1e-300);
        Rings([p.ring(u), p.ring(u + eu), p.ring(u - eu)], eu)
    }

    /// The point at `v` and the surface Jacobian `|X_u × X_v|` there: `X_u`
    /// by central differences in `u` (step `ε`), `X_v = −a sin v + b cos v`
    /// exactly. Three ring evaluations serve every `v` of a ring (an 8 × 8
    /// rule took 320 point evaluations, now 24 ring evaluations; the mesh of
    /// the E. coli minicell in its channel, 4,212 panels: 0.37–0.43 →
    /// 0.14–0.18 s on 2 cores). The Jacobians differ from the former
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

fn tensor_rule(p: &dyn Patch, cell: (f64, f64, f64, f64), n: usize) -> Vec<(Vector3<f64>, f64)> {
    let (ua, ub, va, vb) = cell;
    let g = GaussLegendre::new(n);
    let mut out = Vec::with_capacity(n * n);
    for (u, wu) in g.on_interval(ua, ub) {
        let rings = Rings::new(p, u, ub - ua);
        for (v, wv) in g.on_interval(va, vb) {
            let (x, jac) = rings.point_and_jacobian(v);
            out.push((x, wu * wv * jac));
        }
    }
    out
}

fn duffy_rule(p: &dyn Patch, cell: (f64, f64, f64, f64), n: usize) -> Vec<(Vector3<f64>, f64)> {
    let (ua, ub, va, vb) = cell;
    let g = GaussLegendre::new(n);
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
                    last = Some((u, Rings::new(p, u, ub - ua)));
                }
                let (x, jac) = last.as_ref().expect("just set").1.point_and_jacobian(v);
                out.push((x, ws * wt * s * det * jac));
            }
        }
    }
    out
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

/// Cut a patch into curved panels of size about `h` (times the patch's grading).
pub fn panels(p: &dyn Patch, h: f64) -> Vec<Panel> {
    use rayon::prelude::*;
    let edges = ring_edges(p, h);
    let mut cells = Vec::new();
    for k in 0..edges.len() - 1 {
        let (a, b) = (edges[k], edges[k + 1]);
        let nv = ring_panels(p, h, a, b);
        let dv = 2.0 * PI / nv as f64;
        let offset = if k % 2 == 1 { 0.5 * dv } else { 0.0 };
        for j in 0..nv {
            let va = offset + dv * j as f64;
            cells.push((a, b, va, va + dv));
        }
    }
    cells
        .par_iter()
        .map(|&cell| {
            crate::zeroupper();
            let (ua, ub, va, vb) = cell;
            let point = p.point(0.5 * (ua + ub), 0.5 * (va + vb));
            let rules = [2, 3, 4, 8].map(|n| tensor_rule(p, cell, n));
            let area = rules[3].iter().map(|(_, w)| w).sum();
            let moment = rules[3].iter().map(|(y, w)| y * *w).sum();
            let corners = [(ua, va), (ub, va), (ub, vb), (ua, vb)].map(|(u, v)| p.point(u, v));
            let size = corners
                .iter()
                .map(|c| (c - point).norm())
                .fold(0.0, f64::max);
            Panel {
                point,
                area,
                moment,
                size,
                corners,
                rules,
                singular: duffy_rule(p, cell, 8),
            }
        })
        .collect()
}

/// A surface of revolution about `x`: meridian `(x(θ), ρ(θ))`, `θ ∈ [θ0, θ1]`.
pub struct Revolved<F: Fn(f64) -> (f64, f64) + Sync> {
    /// Meridian.
    pub meridian: F,
    /// Parameter range.
    pub range: (f64, f64),
    /// Meridian length.
    pub length: f64,
}

impl<F: Fn(f64) -> (f64, f64) + Sync> Patch for Revolved<F> {
    fn u_range(&self) -> (f64, f64) {
        self.range
    }
    fn ring(&self, u: f64) -> [Vector3<f64>; 3] {
        let (x, r) = (self.meridian)(u);
        [
            Vector3::new(x, 0.0, 0.0),
            Vector3::new(0.0, r, 0.0),
            Vector3::new(0.0, 0.0, r),
        ]
    }
    fn u_length(&self) -> f64 {
        self.length
    }
    fn circumference(&self, u: f64) -> f64 {
        2.0 * PI * (self.meridian)(u).1.abs()
    }
}

/// Meridian length of a revolved profile by dense sampling.
pub fn meridian_length(f: &dyn Fn(f64) -> (f64, f64), a: f64, b: f64) -> f64 {
    let n = 4000;
    let mut l = 0.0;
    let mut prev = f(a);
    for i in 1..=n {
        let p = f(a + (b - a) * i as f64 / n as f64);
        l += ((p.0 - prev.0).powi(2) + (p.1 - prev.1).powi(2)).sqrt();
        prev = p;
    }
    l
}

/// One straight-parameter piece of the tube around a helical centerline:
/// `X(s, v) = P(s) + r_t (cos v e₁(s) + sin v e₂(s))`, `s ∈ [s_a, s_b]`, where
/// `e₁` is the helix's radial direction `(0, cos θ, sin θ)` made normal to the
/// tangent `T`, and `e₂ = T × e₁` (smooth wherever the centerline is).
/// Panels are square over the first wavelength, `aspect` beyond, and
/// `0.25` long/wide at the ramp's end (within `4 r_t`).
pub struct TubePatch<'a> {
    /// Centerline.
    pub helix: &'a crate::geometry::Helix,
    /// Tail phase.
    pub psi: f64,
    /// Axial parameter range (no kink inside).
    pub range: (f64, f64),
    /// Panel aspect ratio (length along the tube / length around it).
    pub aspect: f64,
}

/// Frame `(T, e₁, e₂)` of the tube at `s` (see [`TubePatch`]).
pub fn tube_frame(
    h: &crate::geometry::Helix,
    s: f64,
    psi: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let t = h.tangent(s, psi);
    let th = psi + h.handedness.sign() * h.wavenumber() * s;
    let er = Vector3::new(0.0, th.cos(), th.sin());
    let e1 = (er - t * er.dot(&t)).normalize();
    let e2 = t.cross(&e1);
    (t, e1, e2)
}

impl Patch for TubePatch<'_> {
    fn u_range(&self) -> (f64, f64) {
        self.range
    }
    fn ring(&self, s: f64) -> [Vector3<f64>; 3] {
        // Clamp so that finite differences never cross the kink.
        let s = s.clamp(self.range.0, self.range.1);
        let (_, e1, e2) = tube_frame(self.helix, s, self.psi);
        let r = self.helix.radius;
        [self.helix.position(s, self.psi), e1 * r, e2 * r]
    }
    fn u_length(&self) -> f64 {
        let n = 200;
        let (a, b) = self.range;
        (0..n)
            .map(|i| self.helix.speed(a + (b - a) * (i as f64 + 0.5) / n as f64))
            .sum::<f64>()
            * (b - a)
            / n as f64
    }
    fn circumference(&self, _u: f64) -> f64 {
        2.0 * PI * self.helix.radius
    }
    fn aspect(&self, s: f64) -> f64 {
        // Square panels over the first wavelength (the ramp and the joint,
        // where the body–tail interaction is strongest), elongated beyond.
        let near = self.helix.wavelength;
        let base = if s < near {
            let t = s / near;
            1.0 + (self.aspect - 1.0).max(0.0) * t * t
        } else {
            self.aspect
        };
        // Rings four times denser along the tube within 4 r_t of the end of the amplitude
        // ramp, where the centerline's tangent jumps: the lateral body force
        // (a small residual of the tail's flow) converges slowly otherwise.
        let d = (s - self.helix.ramp_length()).abs();
        let zone = 4.0 * self.helix.radius;
        if self.helix.ramp > 0.0 && d < zone {
            base.min(KINK_ASPECT + (1.0 - KINK_ASPECT) * d / zone)
        } else {
            base
        }
    }
}

/// Panel aspect ratio at the ramp's kink (see [`TubePatch`]).
const KINK_ASPECT: f64 = 0.25;

/// Hemispherical end cap of the tube: `α ∈ [0, π/2]` from the rim to the pole.
pub struct CapPatch<'a> {
    /// Centerline.
    pub helix: &'a crate::geometry::Helix,
    /// Tail phase.
    pub psi: f64,
    /// `true` at `s = L` (pointing along `+T`), `false` at `s = 0` (along `−T`).
    pub at_end: bool,
}

impl Patch for CapPatch<'_> {
    fn u_range(&self) -> (f64, f64) {
        (0.0, 0.5 * PI)
    }
    fn ring(&self, a: f64) -> [Vector3<f64>; 3] {
        let s = if self.at_end { self.helix.length } else { 0.0 };
        let (t, e1, e2) = tube_frame(self.helix, s, self.psi);
        let dir = if self.at_end { t } else { -t };
        let r = self.helix.radius;
        let rho = r * a.cos();
        [
            self.helix.position(s, self.psi) + dir * (r * a.sin()),
            e1 * rho,
            e2 * rho,
        ]
    }
    fn u_length(&self) -> f64 {
        0.5 * PI * self.helix.radius
    }
    fn circumference(&self, a: f64) -> f64 {
        2.0 * PI * self.helix.radius * a.cos()
    }
}

/// Flat end face of the tube: a disk of radius `r_t` perpendicular to the
/// centreline at its end, `u ∈ [0, r_t]` from the rim to the centre.
pub struct DiskCapPatch<'a> {
    /// Centerline.
    pub helix: &'a crate::geometry::Helix,
    /// Tail phase.
    pub psi: f64,
    /// `true` at `s = L`, `false` at `s = 0`.
    pub at_end: bool,
}

impl Patch for DiskCapPatch<'_> {
    fn u_range(&self) -> (f64, f64) {
        (0.0, self.helix.radius)
    }
    fn ring(&self, u: f64) -> [Vector3<f64>; 3] {
        let s = if self.at_end { self.helix.length } else { 0.0 };
        let (_, e1, e2) = tube_frame(self.helix, s, self.psi);
        let rho = self.helix.radius - u;
        [self.helix.position(s, self.psi), e1 * rho, e2 * rho]
    }
    fn u_length(&self) -> f64 {
        self.helix.radius
    }
    fn circumference(&self, u: f64) -> f64 {
        2.0 * PI * (self.helix.radius - u)
    }
}

fn end_patch<'a>(h: &'a crate::geometry::Helix, psi: f64, at_end: bool) -> Box<dyn Patch + 'a> {
    match h.end {
        crate::geometry::TubeEnd::Round => Box::new(CapPatch {
            helix: h,
            psi,
            at_end,
        }),
        crate::geometry::TubeEnd::Flat => Box::new(DiskCapPatch {
            helix: h,
            psi,
            at_end,
        }),
    }
}

/// Panels on the closed tube (two caps and the tube, split at the ramp's end);
/// `spacing` around the tube, `aspect × spacing` along it.
pub fn tail_surface(h: &crate::geometry::Helix, psi: f64, spacing: f64, aspect: f64) -> Vec<Panel> {
    tail_patches(h, psi, aspect)
        .iter()
        .flat_map(|p| panels(p.as_ref(), spacing))
        .collect()
}

/// The patches of the closed tube, in [`tail_surface`]'s order.
fn tail_patches<'a>(
    h: &'a crate::geometry::Helix,
    psi: f64,
    aspect: f64,
) -> Vec<Box<dyn Patch + 'a>> {
    let mut out: Vec<Box<dyn Patch + 'a>> = vec![end_patch(h, psi, false)];
    let sr = h.ramp_length();
    for range in [(0.0, sr), (sr, h.length)] {
        if range.1 > range.0 {
            out.push(Box::new(TubePatch {
                helix: h,
                psi,
                range,
                aspect,
            }));
        }
    }
    out.push(end_patch(h, psi, true));
    out
}

/// Panels [`tail_surface`] would make (nothing meshed); `None` above `max`.
pub fn tail_panel_count(
    h: &crate::geometry::Helix,
    spacing: f64,
    aspect: f64,
    max: usize,
) -> Option<usize> {
    tail_patches(h, 0.0, aspect)
        .iter()
        .try_fold(0usize, |n, p| {
            n.checked_add(panel_count(p.as_ref(), spacing, max)?)
        })
        .filter(|n| *n <= max)
}

/// Panels [`body_surface`] would make (nothing meshed); `None` above `max`.
pub fn body_panel_count(body: &crate::geometry::Body, spacing: f64, max: usize) -> Option<usize> {
    let b = body.clone();
    let f = move |t: f64| b.profile(t);
    let length = meridian_length(&f, 0.0, PI);
    panel_count(
        &Revolved {
            meridian: f,
            range: (0.0, PI),
            length,
        },
        spacing,
        max,
    )
}

/// Panels on an axisymmetric body centred at the origin.
pub fn body_surface(body: &crate::geometry::Body, spacing: f64) -> Vec<Panel> {
    let b = body.clone();
    let f = move |t: f64| b.profile(t);
    let length = meridian_length(&f, 0.0, PI);
    panels(
        &Revolved {
            meridian: f,
            range: (0.0, PI),
            length,
        },
        spacing,
    )
}

/// Total area of a panel set.
pub fn total_area(p: &[Panel]) -> f64 {
    p.iter().map(|q| q.area).sum()
}

/// Open circular cylinder (channel wall) about an axis parallel to `x`:
/// `X(x, v) = (x, y₀ + R cos v, z₀ + R sin v)`, `x ∈ [x₀, x₁]`; panels grow
/// linearly away from the axial interval `[a, b]` occupied by the swimmer,
/// `size = spacing × min(1 + growth · distance/R, max_grading)`.
pub struct CylinderPatch {
    /// Radius `R`.
    pub radius: f64,
    /// Axis offset `(y₀, z₀)`.
    pub offset: (f64, f64),
    /// Axial range.
    pub range: (f64, f64),
    /// Axial interval of the swimmer (finest panels).
    pub focus: (f64, f64),
    /// Growth rate of the panel size with distance (per radius).
    pub growth: f64,
    /// Largest panel-size multiplier (keeps far panels resolving the circumference).
    pub max_grading: f64,
}

impl Patch for CylinderPatch {
    fn u_range(&self) -> (f64, f64) {
        self.range
    }
    fn ring(&self, x: f64) -> [Vector3<f64>; 3] {
        [
            Vector3::new(x, self.offset.0, self.offset.1),
            Vector3::new(0.0, self.radius, 0.0),
            Vector3::new(0.0, 0.0, self.radius),
        ]
    }
    fn u_length(&self) -> f64 {
        self.range.1 - self.range.0
    }
    fn circumference(&self, _u: f64) -> f64 {
        2.0 * PI * self.radius
    }
    fn grading(&self, x: f64) -> f64 {
        let d = if x < self.focus.0 {
            self.focus.0 - x
        } else if x > self.focus.1 {
            x - self.focus.1
        } else {
            0.0
        };
        (1.0 + self.growth * d / self.radius).min(self.max_grading)
    }
}

/// Flat disk closing a cylinder end at `x = x_c` (for capped containers):
/// `X(ρ, v) = (x_c, y₀ + ρ cos v, z₀ + ρ sin v)`, `ρ ∈ [0, R]`.
pub struct DiskPatch {
    /// Axial position.
    pub x: f64,
    /// Radius.
    pub radius: f64,
    /// Centre offset `(y₀, z₀)`.
    pub offset: (f64, f64),
}

impl Patch for DiskPatch {
    fn u_range(&self) -> (f64, f64) {
        (0.0, self.radius)
    }
    fn ring(&self, r: f64) -> [Vector3<f64>; 3] {
        [
            Vector3::new(self.x, self.offset.0, self.offset.1),
            Vector3::new(0.0, r, 0.0),
            Vector3::new(0.0, 0.0, r),
        ]
    }
    fn u_length(&self) -> f64 {
        self.radius
    }
    fn circumference(&self, r: f64) -> f64 {
        2.0 * PI * r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spheroid_area_is_exact() {
        // Gauss rules through the exact parametrisation: area to ~1e-9.
        let body = crate::geometry::Body::spheroid(2.0, 1.0).unwrap();
        let (a, b): (f64, f64) = (1.0, 0.5);
        let e = (1.0 - b * b / (a * a)).sqrt();
        let exact = 2.0 * PI * b * b * (1.0 + a / (b * e) * e.asin());
        for h in [0.3, 0.1] {
            let p = body_surface(&body, h);
            assert!(
                (total_area(&p) - exact).abs() < 1e-8 * exact,
                "{}",
                total_area(&p)
            );
            for q in &p {
                let w: f64 = q.singular.iter().map(|(_, w)| w).sum();
                assert!(
                    (w - q.area).abs() < 1e-8 * q.area,
                    "Duffy rule integrates the area"
                );
            }
        }
    }

    #[test]
    fn tube_area_matches_pappus() {
        // A tube around a curve with r_t κ < 1 has area 2π r_t ℓ, plus the caps 4π r_t².
        let h = crate::geometry::Helix::new(
            0.1,
            2.0 / 3.0,
            2.0,
            0.05,
            crate::geometry::Handedness::Left,
            0.1,
            0.55,
        )
        .unwrap();
        let p = tail_surface(&h, 0.3, 0.03, 2.0);
        let exact = 2.0 * PI * h.radius * h.arc_length() + 4.0 * PI * h.radius.powi(2);
        // The kink at the ramp's end overlaps/gaps the tube locally: ~1e-4.
        assert!(
            (total_area(&p) - exact).abs() < 1e-3 * exact,
            "{} vs {exact}",
            total_area(&p)
        );
    }
}
