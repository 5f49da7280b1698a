//! Axisymmetric rigid bodies.
//!
//! A body is centred at the swimmer-frame origin with its symmetry axis along
//! `x`. Each shape is described by a meridian profile `(x(θ), ρ(θ))`,
//! `θ ∈ [0, π]`, from the `+x` pole (`θ = 0`, where the tail attaches) to the
//! `−x` pole, so that new axisymmetric shapes (capsule, cylinder, Bourot's
//! minimum-drag profile) need only a profile and resistance coefficients.

pub use super::profile::Profile;
use crate::error::{Error, Result, positive};
use nalgebra::Vector3;

/// Shape of the swimmer's body.
#[derive(Debug, Clone, PartialEq)]
pub enum Body {
    /// Sphere of diameter `D` (the paper's `D_x = D_{y,z}`).
    Sphere {
        /// Diameter `D` (length).
        diameter: f64,
    },
    /// Prolate spheroid (ellipsoid of revolution) with `D_x ≥ D_{y,z}`.
    Spheroid {
        /// Length `D_x` along the swimmer axis (length).
        length: f64,
        /// Equatorial diameter `D_{y,z}` (length).
        diameter: f64,
    },
    /// Capsule: a cylinder of diameter `D_{y,z}` with hemispherical caps,
    /// total length `D_x ≥ D_{y,z}` (the cm-scale robot's body, Table I).
    Capsule {
        /// Total length `D_x` (length).
        length: f64,
        /// Diameter `D_{y,z}` (length).
        diameter: f64,
    },
    /// Any axisymmetric body given by its meridian points `(x, r)`
    /// ([`Profile`], smoothly interpolated; `D_x`, `D_{y,z}` derived).
    Profile(std::sync::Arc<Profile>),
}

/// Positive, finite `length ≥ diameter` (shared by the elongated shapes).
fn check_elongated(length: f64, diameter: f64, what: &str, note: &str) -> Result<()> {
    positive("body.length", length)?;
    positive("body.diameter", diameter)?;
    if length < diameter {
        return Err(Error::input(
            "body.length",
            format!(
                "{what}: length D_x = {length} is smaller than diameter D_yz = {diameter}{note}"
            ),
        ));
    }
    Ok(())
}

impl Body {
    /// Validated sphere.
    pub fn sphere(diameter: f64) -> Result<Self> {
        positive("body.diameter", diameter)?;
        Ok(Body::Sphere { diameter })
    }

    /// Validated prolate spheroid (`length ≥ diameter`; equal gives a sphere
    /// through the exact spheroid formulas).
    pub fn spheroid(length: f64, diameter: f64) -> Result<Self> {
        check_elongated(
            length,
            diameter,
            "a spheroid body must be prolate",
            " (oblate bodies are not supported)",
        )?;
        Ok(Body::Spheroid { length, diameter })
    }

    /// Validated capsule (`length ≥ diameter`; equal gives a sphere).
    pub fn capsule(length: f64, diameter: f64) -> Result<Self> {
        check_elongated(
            length,
            diameter,
            "a capsule's length must be at least its diameter",
            "",
        )?;
        Ok(Body::Capsule { length, diameter })
    }

    /// Length `D_x` along the swimmer axis.
    pub fn axial_length(&self) -> f64 {
        match *self {
            Body::Sphere { diameter } => diameter,
            Body::Spheroid { length, .. } | Body::Capsule { length, .. } => length,
            Body::Profile(ref p) => p.length(),
        }
    }

    /// The same shape with every length multiplied by `s`.
    pub fn scaled(&self, s: f64) -> Result<Self> {
        match *self {
            Body::Sphere { diameter } => Body::sphere(diameter * s),
            Body::Spheroid { length, diameter } => Body::spheroid(length * s, diameter * s),
            Body::Capsule { length, diameter } => Body::capsule(length * s, diameter * s),
            Body::Profile(ref p) => {
                positive("scale", s)?;
                Ok(Body::Profile(std::sync::Arc::new(p.scaled(s)?)))
            }
        }
    }

    /// Equatorial diameter `D_{y,z}`.
    pub fn equatorial_diameter(&self) -> f64 {
        match *self {
            Body::Sphere { diameter } => diameter,
            Body::Spheroid { diameter, .. } | Body::Capsule { diameter, .. } => diameter,
            Body::Profile(ref p) => p.diameter(),
        }
    }

    /// Volume.
    pub fn volume(&self) -> f64 {
        let pi = std::f64::consts::PI;
        let (a, b) = (0.5 * self.axial_length(), 0.5 * self.equatorial_diameter());
        match self {
            Body::Sphere { .. } | Body::Spheroid { .. } => 4.0 / 3.0 * pi * a * b * b,
            // Cylinder of length D_x − D plus a sphere of diameter D.
            Body::Capsule { .. } => pi * b * b * 2.0 * (a - b) + 4.0 / 3.0 * pi * b.powi(3),
            Body::Profile(p) => p.volume(),
        }
    }

    /// Axial position of the centroid (centre of volume) relative to the
    /// body centre: 0 for the symmetric shapes, [`crate::geometry::profile::Profile::centroid_x`]
    /// for a profile.
    pub fn centroid_x(&self) -> f64 {
        match self {
            Body::Profile(p) => p.centroid_x(),
            _ => 0.0,
        }
    }

    /// Distance from the centre to the `+x` pole, `D_x/2`.
    pub fn half_length(&self) -> f64 {
        0.5 * self.axial_length()
    }

    /// Meridian profile point `(x, ρ)` at parameter `θ ∈ [0, π]`.
    ///
    /// Sphere and spheroid: `(a cos θ, b sin θ)`. Capsule: the front cap for
    /// `θ ∈ [0, π/3]`, the cylinder for `[π/3, 2π/3]`, the back cap for `[2π/3, π]`
    /// (each piece linear in its own angle or axial position). Profile: the
    /// interpolant at arc-length parameter `S (1 − θ/π)` from the `−x` pole.
    pub fn profile(&self, theta: f64) -> (f64, f64) {
        let a = 0.5 * self.axial_length();
        let b = 0.5 * self.equatorial_diameter();
        match self {
            Body::Profile(p) => {
                let t = p.parameter_length() * (1.0 - theta / std::f64::consts::PI);
                p.at(t)
            }
            Body::Capsule { .. } => {
                let c = a - b;
                let pi = std::f64::consts::PI;
                if theta <= pi / 3.0 {
                    let t = 1.5 * theta; // 0 → π/2
                    (c + b * t.cos(), b * t.sin())
                } else if theta <= 2.0 * pi / 3.0 {
                    let f = (theta - pi / 3.0) / (pi / 3.0);
                    (c - 2.0 * c * f, b)
                } else {
                    let t = 0.5 * pi + 1.5 * (theta - 2.0 * pi / 3.0); // π/2 → π
                    (-c + b * t.cos(), b * t.sin())
                }
            }
            _ => (a * theta.cos(), b * theta.sin()),
        }
    }

    /// Shape name as used in configs.
    pub fn shape_name(&self) -> &'static str {
        match self {
            Body::Sphere { .. } => "sphere",
            Body::Spheroid { .. } => "spheroid",
            Body::Capsule { .. } => "capsule",
            Body::Profile(_) => "profile",
        }
    }

    /// Is the point strictly inside the body?
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        let a = 0.5 * self.axial_length();
        let b = 0.5 * self.equatorial_diameter();
        let rho2 = p.y * p.y + p.z * p.z;
        match self {
            Body::Profile(pr) => rho2 < pr.radius_at(p.x).powi(2),
            Body::Capsule { .. } => {
                let c = a - b;
                let dx = (p.x.abs() - c).max(0.0);
                dx * dx + rho2 < b * b
            }
            _ => (p.x / a).powi(2) + rho2 / (b * b) < 1.0,
        }
    }

    /// Distance from a point outside the body to the body surface (see
    /// [`SurfaceDistance`]; for many points, build that once with
    /// [`Body::distance_field`]).
    pub fn surface_distance(&self, p: &Vector3<f64>) -> f64 {
        self.distance_field().distance(p)
    }

    /// The distance to this body's surface for many points: the meridian
    /// sampled once (the samples are the same for every point).
    pub fn distance_field(&self) -> SurfaceDistance<'_> {
        let pi = std::f64::consts::PI;
        let samples = match self {
            // Exact: |p| − D/2 (no samples).
            Body::Sphere { .. } => Vec::new(),
            _ => (0..=DISTANCE_SAMPLES)
                .map(|i| self.profile(pi * i as f64 / DISTANCE_SAMPLES as f64))
                .collect(),
        };
        SurfaceDistance {
            body: self,
            samples,
        }
    }
}

/// Meridian samples of [`SurfaceDistance`]'s search: the nearest one
/// brackets the nearest profile point within `π/720` of `θ`.
const DISTANCE_SAMPLES: usize = 720;

/// Distances from points outside a body to its surface, `min_θ |(x, ρ) −
/// (x(θ), r(θ))|` in the meridian plane of the point (`ρ = √(y² + z²)`,
/// swimmer frame, the body's length unit): the nearest of 721 profile
/// samples, then golden-section refinement on the two intervals beside
/// it (60 steps, to rounding). A sphere's is exact, `|p| − D/2`.
#[derive(Debug, Clone)]
pub struct SurfaceDistance<'a> {
    body: &'a Body,
    /// `(x(θ_i), r(θ_i))`, `θ_i = π i / 720` (empty for a sphere).
    samples: Vec<(f64, f64)>,
}

impl SurfaceDistance<'_> {
    /// The distance from `p` (swimmer frame) to the surface.
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        let rho = (p.y * p.y + p.z * p.z).sqrt();
        if let Body::Sphere { diameter } = self.body {
            return p.x.hypot(rho) - 0.5 * diameter;
        }
        // The nearest sample by its squared distance (the same minimiser:
        // the square root is monotone and correctly rounded).
        let (mut best, mut ib) = (f64::INFINITY, 0usize);
        for (i, &(x, r)) in self.samples.iter().enumerate() {
            let v = (p.x - x).powi(2) + (rho - r).powi(2);
            if v < best {
                best = v;
                ib = i;
            }
        }
        let d = |th: f64| {
            let (x, r) = self.body.profile(th);
            ((p.x - x).powi(2) + (rho - r).powi(2)).sqrt()
        };
        let (n, pi) = (DISTANCE_SAMPLES, std::f64::consts::PI);
        let (mut lo, mut hi) = (
            pi * (ib.saturating_sub(1)) as f64 / n as f64,
            pi * ((ib + 1).min(n)) as f64 / n as f64,
        );
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let m1 = hi - g * (hi - lo);
            let m2 = lo + g * (hi - lo);
            if d(m1) < d(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        best.sqrt().min(d(0.5 * (lo + hi)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_distance_is_exact() {
        let b = Body::sphere(2.0).unwrap();
        let p = Vector3::new(1.5, 1.0, -0.3);
        let exact = p.norm() - 1.0;
        assert!((b.surface_distance(&p) - exact).abs() < 1e-12);
    }

    /// A 2:1 spheroid's distances against the nearest of 400,001 meridian
    /// points (no refinement: its error is below `(π/400000)² a` ≈ 6e-11
    /// of the length scale, the tolerance's 2e-9 well above it).
    #[test]
    fn spheroid_distance_matches_a_dense_meridian() {
        let b = Body::spheroid(2.0, 1.0).unwrap();
        let field = b.distance_field();
        let n = 400_000;
        let dense: Vec<(f64, f64)> = (0..=n)
            .map(|i| b.profile(std::f64::consts::PI * i as f64 / n as f64))
            .collect();
        for p in [
            Vector3::<f64>::new(1.3, 0.2, 0.1),
            Vector3::new(0.0, 0.0, 0.9),
            Vector3::new(-0.7, 0.6, -0.8),
            Vector3::new(2.5, 0.0, 0.0),
            Vector3::new(0.4, 0.55, 0.0),
        ] {
            let rho = p.y.hypot(p.z);
            let want = dense
                .iter()
                .map(|&(x, r)| (p.x - x).hypot(rho - r))
                .fold(f64::INFINITY, f64::min);
            let got = field.distance(&p);
            assert!((got - want).abs() < 2e-9, "{p:?}: {got} vs {want}");
            assert_eq!(got, b.surface_distance(&p));
        }
    }

    #[test]
    fn capsule_profile_and_distance() {
        let b = Body::capsule(5.0, 1.8).unwrap();
        let (x0, r0) = b.profile(0.0);
        assert!((x0 - 2.5).abs() < 1e-15 && r0.abs() < 1e-15);
        let (x1, r1) = b.profile(std::f64::consts::PI);
        assert!((x1 + 2.5).abs() < 1e-12 && r1.abs() < 1e-12);
        // Beside the cylinder and beyond the cap.
        assert!((b.surface_distance(&Vector3::new(0.3, 1.5, 0.0)) - 0.6).abs() < 1e-9);
        assert!((b.surface_distance(&Vector3::new(3.0, 0.0, 0.0)) - 0.5).abs() < 1e-9);
        assert!(
            b.contains(&Vector3::new(2.4, 0.0, 0.1)) && !b.contains(&Vector3::new(2.4, 0.5, 0.0))
        );
    }

    #[test]
    fn oblate_rejected_with_field_name() {
        let e = Body::spheroid(1.0, 2.0).unwrap_err().to_string();
        assert!(e.contains("body.length"), "{e}");
    }
}
