//! Helical tail centerline, eq. (4) of Tabak & Yesilyurt.
//!
//! In the swimmer frame (origin at the body center, `x` along the axis, the
//! tail on the `+x` side) the centerline at tail phase `ψ` is
//!
//! ```text
//! P(s) = [x₀ + s,  B(s) cos(ψ + h k s),  B(s) sin(ψ + h k s)]ᵀ,   0 ≤ s ≤ L,
//! ```
//!
//! with `k = 2π/λ`, `h = -1` for a left-handed helix (the paper's
//! `ωt − kx`, eq. 4) and `h = +1` for a right-handed one, and the amplitude
//! ramp `B(s) = B₀ min(1, s/(ramp·L))` (the paper's `min(1, χ/0.1)`, i.e.
//! `ramp = 0.1`). `s` is the axial distance from the tail's start `x₀`.
//! The phase `ψ` is the angle the tail has turned about `+x` relative to the
//! swimmer (body) frame; `ψ = ωt` in the paper.
//!
//! All lengths are in the user's length unit.

pub use crate::config::{Handedness, TubeEnd};
use crate::error::{Error, Result, non_negative, positive};
use nalgebra::{Matrix3, Vector3};

impl Handedness {
    /// `h` in the phase `ψ + h k s`: `-1` left, `+1` right.
    pub fn sign(self) -> f64 {
        match self {
            Handedness::Left => -1.0,
            Handedness::Right => 1.0,
        }
    }

    /// The opposite handedness.
    pub fn mirrored(self) -> Self {
        match self {
            Handedness::Left => Handedness::Right,
            Handedness::Right => Handedness::Left,
        }
    }
}

/// Most helical turns (`L/λ`) a tail may have: quadrature and meshes grow
/// with the turns, and no swimmer tail comes near.
pub const MAX_WAVES: f64 = 10_000.0;

/// Geometry of a helical tail with a linear amplitude ramp at its start.
#[derive(Debug, Clone, PartialEq)]
pub struct Helix {
    /// Maximum amplitude `B₀` (length).
    pub amplitude: f64,
    /// Axial wavelength `λ` (length).
    pub wavelength: f64,
    /// Axial length `L` (length).
    pub length: f64,
    /// Filament radius `r_t` (length).
    pub radius: f64,
    /// Handedness.
    pub handedness: Handedness,
    /// Fraction of `L` over which the amplitude grows from 0 to `B₀`, in `[0, 1]`.
    pub ramp: f64,
    /// Axial position `x₀` of the centerline's start in the swimmer frame.
    pub x_start: f64,
    /// End caps of the tube.
    pub end: TubeEnd,
}

/// Local Frenet–Serret frame of the centerline.
#[derive(Debug, Clone, Copy)]
pub struct FrenetFrame {
    /// Unit tangent.
    pub tangent: Vector3<f64>,
    /// Unit principal normal.
    pub normal: Vector3<f64>,
    /// Unit binormal.
    pub binormal: Vector3<f64>,
    /// Curvature `κ` (1/length).
    pub curvature: f64,
}

impl FrenetFrame {
    /// Rotation matrix `R` of eq. (3): columns are tangent, normal, binormal
    /// (maps local Frenet components to swimmer-frame components).
    pub fn rotation(&self) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.tangent, self.normal, self.binormal])
    }
}

impl Helix {
    /// Validate and build a helix. `x_start` must be finite; every length positive
    /// (the amplitude may be zero: a straight rod).
    pub fn new(
        amplitude: f64,
        wavelength: f64,
        length: f64,
        radius: f64,
        handedness: Handedness,
        ramp: f64,
        x_start: f64,
    ) -> Result<Self> {
        non_negative("tail.amplitude", amplitude)?;
        positive("tail.wavelength", wavelength)?;
        positive("tail.length", length)?;
        positive("tail.radius", radius)?;
        if !ramp.is_finite() || !(0.0..=1.0).contains(&ramp) {
            return Err(Error::input(
                "tail.ramp",
                format!(
                    "must lie in [0, 1] (fraction of the tail length), got {}",
                    crate::error::num(ramp)
                ),
            ));
        }
        if !x_start.is_finite() {
            return Err(Error::input(
                "tail.gap",
                "tail start position is not finite",
            ));
        }
        if length / wavelength > MAX_WAVES {
            return Err(Error::input(
                "tail.wavelength",
                format!(
                    "the tail would have {:.3e} turns (length/wavelength); at most {MAX_WAVES} are supported (bacterial flagella and microrobot tails have a few to tens)",
                    length / wavelength
                ),
            ));
        }
        Ok(Helix {
            amplitude,
            wavelength,
            length,
            radius,
            handedness,
            ramp,
            x_start,
            end: TubeEnd::Round,
        })
    }

    /// The tail of a `[tail]` table: [`Helix::new`] with its amplitude,
    /// wavelength, axial length, radius, handedness and ramp (phase 0), and
    /// its tube ends (default round).
    pub fn of_tail(t: &crate::config::TailConfig) -> Result<Self> {
        Ok(Helix::new(
            t.amplitude,
            t.wavelength,
            t.length,
            t.radius,
            t.handedness,
            t.ramp,
            0.0,
        )?
        .with_end(t.end.unwrap_or_default()))
    }

    /// The same helix with tube ends `end`.
    pub fn with_end(mut self, end: TubeEnd) -> Self {
        self.end = end;
        self
    }

    /// How far the tube reaches beyond the centreline's ends: `r_t` for
    /// round ends, 0 for flat ones.
    pub fn end_reach(&self) -> f64 {
        match self.end {
            TubeEnd::Round => self.radius,
            TubeEnd::Flat => 0.0,
        }
    }

    /// Wavenumber `k = 2π/λ`.
    pub fn wavenumber(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.wavelength
    }

    /// Axial length of the amplitude ramp, `ramp·L`.
    pub fn ramp_length(&self) -> f64 {
        self.ramp * self.length
    }

    /// Number of waves on the tail, `N_λ = L/λ`.
    pub fn waves(&self) -> f64 {
        self.length / self.wavelength
    }

    /// Local amplitude `B(s)` and its derivative `dB/ds`.
    ///
    /// At the kink `s = ramp·L` the one-sided derivative from the ramp side is returned.
    pub fn amplitude_at(&self, s: f64) -> (f64, f64) {
        let sr = self.ramp_length();
        if sr > 0.0 && s < sr {
            let slope = self.amplitude / sr;
            (slope * s, slope)
        } else {
            (self.amplitude, 0.0)
        }
    }

    /// Centerline position `P(s)` at tail phase `psi` (swimmer frame).
    pub fn position(&self, s: f64, psi: f64) -> Vector3<f64> {
        let (b, _) = self.amplitude_at(s);
        let th = psi + self.handedness.sign() * self.wavenumber() * s;
        Vector3::new(self.x_start + s, b * th.cos(), b * th.sin())
    }

    /// `dP/ds` and `d²P/ds²` at `s` (swimmer frame).
    pub fn derivatives(&self, s: f64, psi: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (b, db) = self.amplitude_at(s);
        let hk = self.handedness.sign() * self.wavenumber();
        let th = psi + hk * s;
        let (sn, c) = th.sin_cos();
        let d1 = Vector3::new(1.0, db * c - b * hk * sn, db * sn + b * hk * c);
        // B'' = 0 on each piece.
        let d2 = Vector3::new(
            0.0,
            -2.0 * db * hk * sn - b * hk * hk * c,
            2.0 * db * hk * c - b * hk * hk * sn,
        );
        (d1, d2)
    }

    /// Arc-length element `|dP/ds|` (independent of the phase).
    pub fn speed(&self, s: f64) -> f64 {
        self.derivatives(s, 0.0).0.norm()
    }

    /// Unit tangent at `s`.
    pub fn tangent(&self, s: f64, psi: f64) -> Vector3<f64> {
        self.derivatives(s, psi).0.normalize()
    }

    /// Distance from `x` to the centerline at tail phase `psi`:
    /// `min_s |x − P(s)|` over `s ∈ [0, L]` (as [`Helix::nearest`]).
    pub fn centerline_distance(&self, x: &Vector3<f64>, psi: f64) -> f64 {
        self.nearest(x, psi).1
    }

    /// The centreline's point nearest `x` at tail phase `psi` (see
    /// [`CenterlineDistance::nearest`]; for many points, build that once
    /// with [`Helix::distance_field`]).
    pub fn nearest(&self, x: &Vector3<f64>, psi: f64) -> (f64, f64) {
        self.distance_field(psi).nearest(x)
    }

    /// Distances to this tail's centreline and surface at tail phase `psi`
    /// for many points: the centreline sampled once (32 samples per
    /// wavelength and at least 64; the same for every point).
    pub fn distance_field(&self, psi: f64) -> CenterlineDistance<'_> {
        let n = ((32.0 * self.waves()).ceil() as usize).clamp(64, 1 << 16);
        let ds = self.length / n as f64;
        CenterlineDistance {
            helix: self,
            psi,
            ds,
            samples: (0..=n).map(|i| self.position(ds * i as f64, psi)).collect(),
        }
    }

    /// Whether the tube's cap at the start (`at_end` false) or at `s = L`
    /// closes the ramp piece: the start whenever there is a ramp, the end
    /// only when the ramp is the whole tail (the caps then take that
    /// piece's tangent, as its rings do).
    pub fn cap_on_ramp(&self, at_end: bool) -> bool {
        let sr = self.ramp_length();
        if at_end { sr >= self.length } else { sr > 0.0 }
    }

    /// Distance from `x` (outside the tube) to the tube's surface at tail
    /// phase `psi` (see [`CenterlineDistance::surface_distance`]).
    pub fn surface_distance(&self, x: &Vector3<f64>, psi: f64) -> f64 {
        self.distance_field(psi).surface_distance(x)
    }

    /// Unit tangent at `s` of the piece `[0, s_r]` (`ramp`) or `[s_r, L]`,
    /// one-sided at the kink `s = s_r`: each piece's tangent is continuous
    /// up to both its ends ([`Helix::tangent`] takes the helical side at
    /// the kink itself).
    pub fn tangent_on(&self, s: f64, psi: f64, ramp: bool) -> Vector3<f64> {
        let sr = self.ramp_length();
        let db = if ramp && sr > 0.0 {
            self.amplitude / sr
        } else {
            0.0
        };
        let b = if ramp && sr > 0.0 {
            db * s
        } else {
            self.amplitude
        };
        let hk = self.handedness.sign() * self.wavenumber();
        let (sn, c) = (psi + hk * s).sin_cos();
        Vector3::new(1.0, db * c - b * hk * sn, db * sn + b * hk * c).normalize()
    }

    /// Frenet–Serret frame at `s`, or `None` where the curvature vanishes
    /// (a straight segment, e.g. zero amplitude), where the frame is undefined.
    pub fn frenet(&self, s: f64, psi: f64) -> Option<FrenetFrame> {
        let (d1, d2) = self.derivatives(s, psi);
        let cross = d1.cross(&d2);
        let cn = cross.norm();
        let sp = d1.norm();
        if cn <= 1e-14 * sp * d2.norm().max(f64::MIN_POSITIVE) || cn == 0.0 {
            return None;
        }
        let tangent = d1 / sp;
        let binormal = cross / cn;
        let normal = binormal.cross(&tangent);
        Some(FrenetFrame {
            tangent,
            normal,
            binormal,
            curvature: cn / (sp * sp * sp),
        })
    }

    /// Chord (arc) length `ℓ` of the centerline, in closed form.
    ///
    /// Ramp piece: `|P'|² = 1 + β² + k²β²s²` with `β = B₀/(ramp·L)`, so
    /// `∫₀^{s_r} √(a + c s²) ds = (s_r/2)√(a + c s_r²) + a/(2√c) asinh(s_r √(c/a))`
    /// (standard integral, e.g. Gradshteyn & Ryzhik 2.271.3).
    /// Helical piece: `(L − s_r) √(1 + k²B₀²)`.
    pub fn arc_length(&self) -> f64 {
        let k = self.wavenumber();
        let sr = self.ramp_length();
        let helical = (self.length - sr) * (1.0 + (k * self.amplitude).powi(2)).sqrt();
        if sr == 0.0 {
            return helical;
        }
        let beta = self.amplitude / sr;
        let a = 1.0 + beta * beta;
        let c = (k * beta).powi(2);
        let ramp = if c == 0.0 {
            sr * a.sqrt()
        } else {
            0.5 * sr * (a + c * sr * sr).sqrt()
                + a / (2.0 * c.sqrt()) * (sr * (c / a).sqrt()).asinh()
        };
        ramp + helical
    }

    /// Volume and centroid (swimmer frame, at tail phase `psi`) of the
    /// tube: the disk of radius `r_t` swept along the centreline, plus the
    /// two hemispherical caps of round ends.
    ///
    /// For a tube thinner than its radius of curvature (checked by
    /// [`Helix::check_tube`]) the volume element is
    /// `(1 − κ ρ cos θ) ρ dρ dθ dℓ` (ρ, θ polar in the normal plane, θ from
    /// the principal normal `N`), so the volume is exactly `π r_t² ℓ`
    /// (Pappus) and the first moment per unit length is `π r_t² (P − κ r_t² N / 4)`.
    /// A hemisphere's centroid lies `3 r_t / 8` from its flat face. The
    /// centreline integrals use 16-point Gauss–Legendre on quarter waves,
    /// the ramp and the helical piece apart (smooth on each).
    pub fn volume_and_centroid(&self, psi: f64) -> (f64, Vector3<f64>) {
        let r = self.radius;
        let area = std::f64::consts::PI * r * r;
        let gl = crate::quadrature::GaussLegendre::new(16);
        let sr = self.ramp_length();
        let mut vol = 0.0;
        let mut moment = Vector3::zeros();
        for (a, b) in [(0.0, sr), (sr, self.length)] {
            if b <= a {
                continue;
            }
            let panels = ((b - a) / (0.25 * self.wavelength)).ceil().max(1.0) as usize;
            let h = (b - a) / panels as f64;
            for k in 0..panels {
                let lo = a + h * k as f64;
                for (s, w) in gl.on_interval(lo, lo + h) {
                    let (d1, d2) = self.derivatives(s, psi);
                    let sp2 = d1.norm_squared();
                    let dl = w * sp2.sqrt();
                    // κ N = d²P/dℓ² = (P'' |P'|² − P' (P'·P'')) / |P'|⁴.
                    let kappa_n = (d2 * sp2 - d1 * d1.dot(&d2)) / (sp2 * sp2);
                    vol += area * dl;
                    moment += (self.position(s, psi) - kappa_n * (0.25 * r * r)) * (area * dl);
                }
            }
        }
        if self.end == TubeEnd::Round {
            let cap = 2.0 / 3.0 * std::f64::consts::PI * r * r * r;
            let t0 = self.tangent(0.0, psi);
            let t1 = self.tangent(self.length, psi);
            moment += (self.position(0.0, psi) - t0 * (0.375 * r)) * cap;
            moment += (self.position(self.length, psi) + t1 * (0.375 * r)) * cap;
            vol += 2.0 * cap;
        }
        (vol, moment / vol)
    }

    /// `α = L/ℓ`, the ratio of axial length to chord length (eqs. 5–6).
    pub fn alpha(&self) -> f64 {
        self.length / self.arc_length()
    }

    /// Largest curvature on the centerline (attained on the helical part, or at
    /// the end of the ramp): for a pure helix `κ = k²B₀/(1 + k²B₀²)`.
    pub fn max_curvature(&self) -> f64 {
        let n = 2000;
        let mut kmax: f64 = 0.0;
        for i in 0..=n {
            let s = self.length * i as f64 / n as f64;
            if let Some(f) = self.frenet(s, 0.0) {
                kmax = kmax.max(f.curvature);
            }
        }
        let k = self.wavenumber();
        let kb = k * self.amplitude;
        kmax.max(k * kb / (1.0 + kb * kb))
    }

    /// Check that the tube of radius `r_t` around the centerline does not
    /// intersect itself.
    ///
    /// Two conditions: (i) `r_t κ_max < 1` (no local fold of the tube), and
    /// (ii) no two centerline points farther apart than `π r_t` along the
    /// curve come closer than `2 r_t` in space. The centerline is sampled at
    /// spacing ≤ `r_t/4`; since `x` grows monotonically with `s`, only pairs
    /// with axial separation `< 2 r_t` need checking.
    pub fn check_tube(&self) -> Result<()> {
        let kmax = self.max_curvature();
        if self.radius * kmax >= 1.0 {
            return Err(Error::input(
                "tail.radius",
                format!(
                    "the tube folds onto itself: radius {} exceeds the smallest radius of curvature {:.6e} of the centerline",
                    self.radius,
                    1.0 / kmax
                ),
            ));
        }
        let ell = self.arc_length();
        let n = ((ell / (0.25 * self.radius)).ceil() as usize).clamp(64, 400_000);
        // Sample uniformly in s; record arc length by trapezoid on |P'|.
        let ds = self.length / n as f64;
        let mut pts = Vec::with_capacity(n + 1);
        let mut arc = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        let mut prev = self.speed(0.0);
        for i in 0..=n {
            let s = ds * i as f64;
            let sp = self.speed(s);
            if i > 0 {
                acc += 0.5 * (sp + prev) * ds;
            }
            prev = sp;
            pts.push(self.position(s, 0.0));
            arc.push(acc);
        }
        let two_r = 2.0 * self.radius;
        for i in 0..pts.len() {
            for j in (i + 1)..pts.len() {
                if pts[j].x - pts[i].x >= two_r {
                    break;
                }
                if arc[j] - arc[i] > std::f64::consts::PI * self.radius
                    && (pts[j] - pts[i]).norm() < two_r
                {
                    return Err(Error::input(
                        "tail.radius",
                        format!(
                            "the tube intersects itself: centerline points at s = {:.4e} and {:.4e} are {:.4e} apart, less than 2 r_t = {:.4e} (reduce the radius or increase the wavelength)",
                            ds * i as f64,
                            ds * j as f64,
                            (pts[j] - pts[i]).norm(),
                            two_r
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The mirror image under `z → −z` (opposite handedness, same everything else).
    pub fn mirrored(&self) -> Self {
        Helix {
            handedness: self.handedness.mirrored(),
            ..self.clone()
        }
    }
}

/// Distances from points to a tail's centreline and tube surface at one
/// tail phase (swimmer frame, the config's length unit): the nearest of
/// the centreline's samples `P(s_i)`, `s_i = i L / n`, then golden-section
/// search on the two intervals beside it (50 steps).
#[derive(Debug, Clone)]
pub struct CenterlineDistance<'a> {
    helix: &'a Helix,
    psi: f64,
    /// The sample spacing `L / n`.
    ds: f64,
    /// `P(s_i)`, `i = 0..=n`.
    samples: Vec<Vector3<f64>>,
}

impl CenterlineDistance<'_> {
    /// The centreline's point nearest `x`: `(s, |x − P(s)|)` minimising
    /// over `s ∈ [0, L]`.
    pub fn nearest(&self, x: &Vector3<f64>) -> (f64, f64) {
        let (h, psi, ds) = (self.helix, self.psi, self.ds);
        let n = self.samples.len() - 1;
        let d = |s: f64| (x - h.position(s, psi)).norm();
        // The nearest sample by its squared distance (the same minimiser
        // and value: `norm` is the square root of `norm_squared`).
        let (mut best, mut ib) = (f64::INFINITY, 0usize);
        for (i, p) in self.samples.iter().enumerate() {
            let v = (x - p).norm_squared();
            if v < best {
                (best, ib) = (v, i);
            }
        }
        let best = best.sqrt();
        let (mut lo, mut hi) = (
            ds * ib.saturating_sub(1) as f64,
            ds * (ib + 1).min(n) as f64,
        );
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..50 {
            let (m1, m2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if d(m1) < d(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        // The search's bracket shrinks to 7e-11 of a sample spacing: a
        // minimum at an end lands within that of it and is snapped there.
        let snap = 1e-9 * h.length;
        let s = match 0.5 * (lo + hi) {
            s if s < snap => 0.0,
            s if s > h.length - snap => h.length,
            s => s,
        };
        let v = d(s);
        if v <= best {
            (s, v)
        } else {
            (ds * ib as f64, best)
        }
    }

    /// Distance from `x` (outside the tube) to the tube's surface: the centreline distance less `r_t` where the nearest
    /// centreline point is inside `(0, L)` or the ends are round; beyond a
    /// flat end, the distance to its disk, `√(max(ρ − r_t, 0)² + a²)` with
    /// `a` the distance past the end's plane along its tangent and `ρ` the
    /// distance from its axis (exact for the straight tube the end closes).
    pub fn surface_distance(&self, x: &Vector3<f64>) -> f64 {
        let (s, d) = self.nearest(x);
        let (h, psi) = (self.helix, self.psi);
        let at_end = s >= h.length;
        if h.end == TubeEnd::Round || (s > 0.0 && !at_end) {
            return d - h.radius;
        }
        let t = h.tangent_on(s, psi, h.cap_on_ramp(at_end));
        let w = x - h.position(s, psi);
        let along = w.dot(&t);
        let past = if at_end { along } else { -along };
        if past <= 0.0 {
            return d - h.radius;
        }
        let rho = (w - t * along).norm();
        (rho - h.radius).max(0.0).hypot(past)
    }
}

/// A tail's centreline at one phase as 4,000 straight segments, built once
/// for the many points tested against its tube ([`Helix::polyline`];
/// swimmer frame, the config's length unit).
#[derive(Debug, Clone)]
pub struct TubePolyline {
    /// `P(i L / 4000)`, `i = 0..=4000`.
    points: Vec<Vector3<f64>>,
    radius: f64,
    flat: bool,
}

impl Helix {
    /// The centreline at tail phase `psi` as 4,000 segments
    /// ([`TubePolyline`]).
    pub fn polyline(&self, psi: f64) -> TubePolyline {
        let n = 4000;
        TubePolyline {
            points: (0..=n)
                .map(|i| self.position(self.length * i as f64 / n as f64, psi))
                .collect(),
            radius: self.radius,
            flat: self.end == TubeEnd::Flat,
        }
    }
}

impl TubePolyline {
    /// Whether `x` lies inside the tube: its distance to the segments is
    /// below the tube radius (round ends: the swept sphere; flat ends:
    /// beyond the centreline's ends is outside).
    pub fn contains(&self, x: &Vector3<f64>) -> bool {
        let n = self.points.len() - 1;
        self.points.windows(2).enumerate().any(|(k, seg)| {
            let (prev, i) = (seg[0], k + 1);
            let d = seg[1] - prev;
            let t = (x - prev).dot(&d) / d.norm_squared().max(1e-300);
            if self.flat && ((i == 1 && t < 0.0) || (i == n && t > 1.0)) {
                return false;
            }
            (x - (prev + d * t.clamp(0.0, 1.0))).norm() < self.radius
        })
    }
}

#[cfg(test)]
mod tests {

    /// A helix of whole waves without a ramp: the tube's volume is
    /// `π r² ℓ` (Pappus), its centroid on the axis at mid-length (the
    /// centreline and its curvature normal average out over whole turns);
    /// round ends add a sphere's volume whose halves sit at the two ends,
    /// `(x₀, B, 0)` and `(x₀ + L, B, 0)` (same tangent), lifting the
    /// centroid to `y = (4/3 r³ B) / (r² ℓ + 4/3 r³)`.
    #[test]
    fn a_tube_of_whole_waves_has_its_centroid_on_the_axis() {
        let (b, lam, l, r, x0) = (0.3, 1.0, 3.0, 0.05, 0.7);
        for end in [TubeEnd::Flat, TubeEnd::Round] {
            let h = Helix::new(b, lam, l, r, Handedness::Left, 0.0, x0)
                .unwrap()
                .with_end(end);
            let (v, c) = h.volume_and_centroid(0.0);
            let ell = l * (1.0 + (2.0 * std::f64::consts::PI * b / lam).powi(2)).sqrt();
            let caps = if end == TubeEnd::Round {
                4.0 / 3.0 * r * r * r
            } else {
                0.0
            };
            let exact_v = std::f64::consts::PI * (r * r * ell + caps);
            // 16-point Gauss on quarter waves of a trigonometric integrand: round-off.
            assert!(
                (v - exact_v).abs() < 1e-12 * exact_v,
                "{end:?}: {v} vs {exact_v}"
            );
            let y = caps * b / (r * r * ell + caps);
            assert!(
                (c - Vector3::new(x0 + 0.5 * l, y, 0.0)).norm() < 1e-12,
                "{end:?}: {c}"
            );
        }
    }

    use super::*;
    use crate::quadrature::GaussLegendre;

    fn ecoli() -> Helix {
        Helix::new(
            190e-9,
            2.3e-6,
            6.2e-6,
            12e-9,
            Handedness::Left,
            0.1,
            0.44e-6,
        )
        .unwrap()
    }

    #[test]
    fn arc_length_matches_converged_quadrature() {
        for ramp in [0.0, 0.1, 0.5, 1.0] {
            let h = Helix { ramp, ..ecoli() };
            let rule = GaussLegendre::new(20);
            let mut q = 0.0;
            let sr = h.ramp_length();
            let pieces = 200;
            for (a, b) in [(0.0, sr), (sr, h.length)] {
                if b <= a {
                    continue;
                }
                for p in 0..pieces {
                    let lo = a + (b - a) * p as f64 / pieces as f64;
                    let hi = a + (b - a) * (p + 1) as f64 / pieces as f64;
                    q += rule
                        .on_interval(lo, hi)
                        .map(|(s, w)| w * h.speed(s))
                        .sum::<f64>();
                }
            }
            let exact = h.arc_length();
            // Quadrature of an analytic integrand with 20-point rules on 200
            // panels is converged to round-off; 1e-12 leaves margin above it.
            assert!(
                ((q - exact) / exact).abs() < 1e-12,
                "ramp {ramp}: {q} vs {exact}"
            );
        }
    }

    #[test]
    fn alpha_of_pure_helix_is_cosine_of_pitch_angle() {
        let h = Helix {
            ramp: 0.0,
            ..ecoli()
        };
        let kb = h.wavenumber() * h.amplitude;
        let expected = 1.0 / (1.0 + kb * kb).sqrt();
        assert!((h.alpha() - expected).abs() < 1e-15);
    }

    #[test]
    fn left_handed_helix_has_negative_torsion_sign() {
        // Handedness check: (P' × P'') · P''' < 0 for a left-handed helix.
        let h = Helix {
            ramp: 0.0,
            ..ecoli()
        };
        let f = h.frenet(1e-6, 0.3).unwrap();
        let s = 1e-6;
        let eps = 1e-10;
        let n2 = h.frenet(s + eps, 0.3).unwrap().normal;
        let dn = (n2 - f.normal) / eps;
        // Frenet: dN/ds·|P'| = -κT + τB, so the sign of τ is sign(dN·B).
        assert!(dn.dot(&f.binormal) < 0.0);
        let r = h.mirrored();
        let fr = r.frenet(s, 0.3).unwrap();
        let dnr = (r.frenet(s + eps, 0.3).unwrap().normal - fr.normal) / eps;
        assert!(dnr.dot(&fr.binormal) > 0.0);
    }

    #[test]
    fn pure_helix_curvature() {
        let h = Helix {
            ramp: 0.0,
            ..ecoli()
        };
        let k = h.wavenumber();
        let b = h.amplitude;
        let exact = k * k * b / (1.0 + k * k * b * b);
        let f = h.frenet(2e-6, 0.0).unwrap();
        assert!(((f.curvature - exact) / exact).abs() < 1e-12);
        assert!(f.rotation().determinant() > 0.999_999);
    }

    #[test]
    fn straight_rod_has_no_frenet_frame() {
        let h = Helix {
            amplitude: 0.0,
            ..ecoli()
        };
        assert!(h.frenet(1e-6, 0.0).is_none());
        assert!((h.arc_length() - h.length).abs() < 1e-20);
    }

    #[test]
    fn self_intersection_detected() {
        assert!(ecoli().check_tube().is_ok());
        // Pitch 0.1 µm with a 0.06 µm-radius filament: turns overlap.
        let bad = Helix {
            wavelength: 0.1e-6,
            radius: 0.06e-6,
            ..ecoli()
        };
        let err = bad.check_tube().unwrap_err().to_string();
        assert!(err.contains("tail.radius"), "{err}");
    }
}
