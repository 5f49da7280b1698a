//! The surfaces heliswim meshes, as parametric ring patches ([`Patch`]):
//! bodies of revolution, the tube around a helical centreline with its end
//! caps, and a channel's cylinder and end disks.

use super::{Cell, Panel, Patch, build, cells, panel_count};
use crate::geometry::Helix;
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::sync::Arc;

/// A surface of revolution about `x`: meridian `(x(θ), ρ(θ))`, `θ ∈ [θ0, θ1]`.
pub struct Revolved<F: Fn(f64) -> (f64, f64) + Send + Sync> {
    /// Meridian.
    pub meridian: F,
    /// Parameter range.
    pub range: (f64, f64),
    /// Meridian length.
    pub length: f64,
}

impl<F: Fn(f64) -> (f64, f64) + Send + Sync> Patch for Revolved<F> {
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
pub struct TubePatch {
    /// Centerline.
    pub helix: Helix,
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
    frame_with(h, s, psi, h.tangent(s, psi))
}

/// [`tube_frame`] on the piece `[0, s_r]` (`ramp`) or `[s_r, L]`, one-sided
/// at the kink ([`Helix::tangent_on`]): a patch's rings are continuous up to
/// its ends (at the kink itself the helical side's tangent would jump the
/// ring by `r_t` times the tangent's turn, and a cell ending there would not
/// shrink when cut).
pub fn tube_frame_on(
    h: &crate::geometry::Helix,
    s: f64,
    psi: f64,
    ramp: bool,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    frame_with(h, s, psi, h.tangent_on(s, psi, ramp))
}

fn frame_with(
    h: &crate::geometry::Helix,
    s: f64,
    psi: f64,
    t: Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let th = psi + h.handedness.sign() * h.wavenumber() * s;
    let er = Vector3::new(0.0, th.cos(), th.sin());
    let e1 = (er - t * er.dot(&t)).normalize();
    let e2 = t.cross(&e1);
    (t, e1, e2)
}

impl Patch for TubePatch {
    fn u_range(&self) -> (f64, f64) {
        self.range
    }
    fn ring(&self, s: f64) -> [Vector3<f64>; 3] {
        // Clamp so that finite differences never cross the kink.
        let s = s.clamp(self.range.0, self.range.1);
        let ramp = self.range.1 <= self.helix.ramp_length();
        let (_, e1, e2) = tube_frame_on(&self.helix, s, self.psi, ramp);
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
pub struct CapPatch {
    /// Centerline.
    pub helix: Helix,
    /// Tail phase.
    pub psi: f64,
    /// `true` at `s = L` (pointing along `+T`), `false` at `s = 0` (along `−T`).
    pub at_end: bool,
}

impl Patch for CapPatch {
    fn u_range(&self) -> (f64, f64) {
        (0.0, 0.5 * PI)
    }
    fn ring(&self, a: f64) -> [Vector3<f64>; 3] {
        let s = if self.at_end { self.helix.length } else { 0.0 };
        let (t, e1, e2) = tube_frame_on(
            &self.helix,
            s,
            self.psi,
            self.helix.cap_on_ramp(self.at_end),
        );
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
pub struct DiskCapPatch {
    /// Centerline.
    pub helix: Helix,
    /// Tail phase.
    pub psi: f64,
    /// `true` at `s = L`, `false` at `s = 0`.
    pub at_end: bool,
}

impl Patch for DiskCapPatch {
    fn u_range(&self) -> (f64, f64) {
        (0.0, self.helix.radius)
    }
    fn ring(&self, u: f64) -> [Vector3<f64>; 3] {
        let s = if self.at_end { self.helix.length } else { 0.0 };
        let (_, e1, e2) = tube_frame_on(
            &self.helix,
            s,
            self.psi,
            self.helix.cap_on_ramp(self.at_end),
        );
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

fn end_patch(h: &Helix, psi: f64, at_end: bool) -> Arc<dyn Patch> {
    let helix = h.clone();
    match h.end {
        crate::geometry::TubeEnd::Round => Arc::new(CapPatch { helix, psi, at_end }),
        crate::geometry::TubeEnd::Flat => Arc::new(DiskCapPatch { helix, psi, at_end }),
    }
}

/// Panels on the closed tube (two caps and the tube, split at the ramp's end);
/// `spacing` around the tube, `aspect × spacing` along it.
pub fn tail_surface(h: &Helix, psi: f64, spacing: f64, aspect: f64) -> Vec<Panel> {
    build(tail_cells(h, psi, spacing, aspect))
}

/// The cells of [`tail_surface`] (nothing integrated).
pub fn tail_cells(h: &Helix, psi: f64, spacing: f64, aspect: f64) -> Vec<Cell> {
    tail_patches(h, psi, aspect)
        .into_iter()
        .flat_map(|p| cells(&p, spacing))
        .collect()
}

/// The patches of the closed tube, in [`tail_surface`]'s order.
fn tail_patches(h: &Helix, psi: f64, aspect: f64) -> Vec<Arc<dyn Patch>> {
    let mut out: Vec<Arc<dyn Patch>> = vec![end_patch(h, psi, false)];
    let sr = h.ramp_length();
    for range in [(0.0, sr), (sr, h.length)] {
        if range.1 > range.0 {
            out.push(Arc::new(TubePatch {
                helix: h.clone(),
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
pub fn tail_panel_count(h: &Helix, spacing: f64, aspect: f64, max: usize) -> Option<usize> {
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
    build(body_cells(body, spacing))
}

/// The cells of [`body_surface`] (nothing integrated).
pub fn body_cells(body: &crate::geometry::Body, spacing: f64) -> Vec<Cell> {
    let b = body.clone();
    let f = move |t: f64| b.profile(t);
    let length = meridian_length(&f, 0.0, PI);
    let patch: Arc<dyn Patch> = Arc::new(Revolved {
        meridian: f,
        range: (0.0, PI),
        length,
    });
    cells(&patch, spacing)
}

/// Total area of a panel set.
pub fn total_area(p: &[Panel]) -> f64 {
    p.iter().map(|q| q.area).sum()
}

/// Open circular cylinder (channel wall) about an axis parallel to `x`:
/// `X(x, v) = (x, y₀ + R cos v, z₀ + R sin v)`, `x ∈ [x₀, x₁]`; panels grow
/// linearly away from the axial interval `[a, b]` occupied by the swimmer,
/// `size = spacing × min(1 + growth · distance/R, max_grading)`.
#[derive(Debug, Clone)]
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
#[derive(Debug, Clone)]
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

    /// [`Helix::surface_distance`] against the nearest of a dense sampling
    /// of the meshed tube (20×20 Gauss points on cells of r_t/4: spacing
    /// ~r_t/80, the nearest to a disk's centre ~1e-3 r_t from it, so the
    /// sampled minimum is high by well under 1e-3 r_t at the targets' d ≥
    /// 0.05 r_t; the bar), for targets beside the tube, past each end
    /// along its tangent, and off each end's rim, with round and flat ends
    /// and a ramp (whose tangent tilts the start's disk).
    #[test]
    fn tube_surface_distance_matches_the_meshed_tube() {
        use crate::geometry::{Handedness, Helix, TubeEnd};
        for end in [TubeEnd::Round, TubeEnd::Flat] {
            let h = Helix::new(0.3, 1.0, 2.0, 0.08, Handedness::Left, 0.25, 0.4)
                .unwrap()
                .with_end(end);
            let r = h.radius;
            let mut pts = Vec::new();
            for c in tail_cells(&h, 0.3, r / 4.0, 1.0) {
                c.gauss(&c.rect(), 20, &mut pts);
            }
            let sampled = |x: &Vector3<f64>| {
                pts.iter()
                    .map(|(p, _)| (x - p).norm())
                    .fold(f64::INFINITY, f64::min)
            };
            let mut targets = Vec::new();
            for (s, at_end) in [(0.0, false), (h.length, true)] {
                let t = h.tangent_on(s, 0.3, h.cap_on_ramp(at_end));
                let out = if at_end { t } else { -t };
                let (_, e1, _) = tube_frame_on(&h, s, 0.3, h.cap_on_ramp(at_end));
                let p = h.position(s, 0.3);
                let past = |a: f64| out * (h.end_reach() + a * r);
                targets.push(p + past(0.5));
                targets.push(p + past(0.3) + e1 * (1.4 * r));
                targets.push(p + past(0.05) + e1 * (1.2 * r));
            }
            let (_, e1, _) = tube_frame_on(&h, 1.0, 0.3, false);
            targets.push(h.position(1.0, 0.3) + e1 * (1.5 * r));
            for x in &targets {
                let (d, s) = (h.surface_distance(x, 0.3), sampled(x));
                assert!(
                    d > 0.0 && (d - s).abs() < 1e-3 * r,
                    "{end:?} at {x:?}: {d} vs sampled {s}"
                );
            }
        }
    }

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
