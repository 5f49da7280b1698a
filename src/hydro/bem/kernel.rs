//! Green's functions of Stokes flow behind one trait, apart from assembly
//! (after bempp's green-kernels): the assembly asks a [`Kernel`] for 3×3
//! blocks and for the distance that sets the quadrature order; it knows
//! nothing of walls or roles.
//!
//! * [`Oseen`]: the free-space Stokeslet (Oseen tensor), Pozrikidis 1992 eq. 2.2.8,
//!   `G(x, y) = I/r + (x−y)(x−y)ᵀ/r³`, `r = |x − y|`; the velocity at `x` due to
//!   a point force `F` at `y` is `G F / (8πμ)`.
//! * [`PlaneWall`]: a no-slip plane's image system (Blake 1971), so that
//!   the wall needs no mesh. Its image part is smooth on the fluid side.

use nalgebra::{Matrix3, Vector3};

/// A Green's function of Stokes flow (unit viscosity, without `1/(8π)`).
pub trait Kernel: Sync {
    /// `G(x, y)`: velocity at `x` (times `8πμ`) due to a unit point force at `y`.
    fn green(&self, x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64>;

    /// `Σ_q w_q G(x, y_q)` over a quadrature rule `(y_q, w_q)`: the inner
    /// loop of every panel integral (by default [`Kernel::green`] summed).
    fn rule_sum(&self, x: &Vector3<f64>, rule: &[(Vector3<f64>, f64)]) -> Matrix3<f64> {
        let mut m = Matrix3::zeros();
        for (y, w) in rule {
            m += self.green(x, y) * *w;
        }
        m
    }

    /// Distance from `x` to the nearest singularity of `G(x, ·)` around a
    /// source point `y`, used to choose the panel quadrature (the source itself
    /// for free space; the source or its wall image for a wall).
    fn near_distance(&self, x: &Vector3<f64>, y: &Vector3<f64>) -> f64 {
        (x - y).norm()
    }

    /// The point where the kernel's image part (the kernel minus the
    /// free-space Stokeslet, [`Kernel::image_rule_sum`]) is singular for
    /// the target `x`, if it has one: the mirror image of `x` in a wall.
    /// `None` for the free-space kernel.
    fn image_point(&self, _x: &Vector3<f64>) -> Option<Vector3<f64>> {
        None
    }

    /// `Σ_q w_q (G − S)(x, y_q)`: the rule sum of the kernel's image part,
    /// without the free-space Stokeslet `S` (zero for the free-space kernel).
    fn image_rule_sum(&self, _x: &Vector3<f64>, _rule: &[(Vector3<f64>, f64)]) -> Matrix3<f64> {
        Matrix3::zeros()
    }

    /// Short name for messages and reports.
    fn name(&self) -> &'static str;
}

/// The free-space Oseen tensor.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Oseen;

impl Kernel for Oseen {
    #[inline]
    fn green(&self, x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64> {
        stokeslet(&(x - y))
    }

    fn rule_sum(&self, x: &Vector3<f64>, rule: &[(Vector3<f64>, f64)]) -> Matrix3<f64> {
        oseen_rule_sum(x, rule)
    }

    fn name(&self) -> &'static str {
        "free-space Oseen tensor"
    }
}

/// Green's function of a point force above a no-slip plane wall (Blake,
/// *Proc. Camb. Phil. Soc.* 70, 303, 1971, eq. 3.3 with the wall at
/// `x₃ = 0`): the Stokeslet at the source `y`, and at its mirror image
/// `y* = y − 2h n` (height `h = (y − p₀)·n`) an opposite Stokeslet, a Stokes
/// doublet and a source doublet,
///
/// ```text
/// G_ij = S_ij(r) − S_ij(R) + 2h M_jk ∂/∂R_k [ h R_i/R³ − n_i/R − R_i (R·n)/R³ ],
/// S(d) = I/|d| + d dᵀ/|d|³,  r = x − y,  R = x − y*,  M = I − 2 n nᵀ,
/// ```
/// written with the wall's unit normal `n` (from the wall into the fluid)
/// in place of Blake's `e₃`, so that any orientation is the same formula
/// (Blake's `δ_i3`, `R₃` and `diag(1, 1, −1)` become `n_i`, `R·n` and `M`).
/// The velocity vanishes on the plane; `G(x, y) = G(y, x)ᵀ` (reciprocity);
/// far from the wall it tends to the Oseen tensor. Both tested below.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneWall {
    /// A point of the plane `p₀`.
    pub origin: Vector3<f64>,
    /// Unit normal `n`, pointing into the fluid.
    pub normal: Vector3<f64>,
}

impl PlaneWall {
    /// The plane through `origin` with normal `normal` (normalised here;
    /// `normal` must be finite and non-zero, checked by the config).
    pub fn new(origin: Vector3<f64>, normal: Vector3<f64>) -> Self {
        PlaneWall {
            origin,
            normal: normal.normalize(),
        }
    }

    /// Height of `x` above the plane (negative behind it).
    #[inline]
    pub fn height(&self, x: &Vector3<f64>) -> f64 {
        (x - self.origin).dot(&self.normal)
    }

    /// Mirror image of `y` in the plane.
    #[inline]
    pub fn image(&self, y: &Vector3<f64>) -> Vector3<f64> {
        y - self.normal * (2.0 * self.height(y))
    }
}

impl Kernel for PlaneWall {
    fn green(&self, x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64> {
        let n = &self.normal;
        let h = self.height(y);
        let big_r = x - self.image(y);
        let r2 = big_r.norm_squared();
        let ri = 1.0 / r2.sqrt();
        let ri3 = ri * ri * ri;
        let ri5 = ri3 * ri * ri;
        let rn = big_r.dot(n);
        // J_ik = ∂Φ_i/∂R_k with Φ = h R/R³ − n/R − R (R·n)/R³.
        let mut j = big_r * big_r.transpose() * (3.0 * ri5 * (rn - h))
            + n * big_r.transpose() * ri3
            - big_r * n.transpose() * ri3;
        let diag = (h - rn) * ri3;
        j[(0, 0)] += diag;
        j[(1, 1)] += diag;
        j[(2, 2)] += diag;
        let m = Matrix3::identity() - n * n.transpose() * 2.0;
        stokeslet(&(x - y)) - stokeslet(&big_r) + j * m * (2.0 * h)
    }

    /// The same sum as the default, arranged for speed: with `d = x − y`,
    /// `R = d + 2h n` and the constant `M`, `Σ w G = Σ w S(d) − Σ w S(R) +
    /// (Σ 2hw J) M`, and `J` accumulated in its parts (`R Rᵀ`, `n Rᵀ − R nᵀ`,
    /// `I`): 22 running sums per rule, one 3×3 product per panel instead of
    /// one per point. Equal to the summed [`Kernel::green`] to rounding.
    fn rule_sum(&self, x: &Vector3<f64>, rule: &[(Vector3<f64>, f64)]) -> Matrix3<f64> {
        oseen_rule_sum(x, rule) + self.image_rule_sum(x, rule)
    }

    /// The image system's share of [`Kernel::rule_sum`], arranged for
    /// speed: with `d = x − y`, `R = d + 2h n` and the constant `M`, its
    /// sum is `−Σ w S(R) + (Σ 2hw J) M`, and `J` accumulated in its parts
    /// (`R Rᵀ`, `n Rᵀ − R nᵀ`, `I`): 22 running sums per rule, one 3×3
    /// product per panel instead of one per point (`ImageSums`), four
    /// points at a time with AVX2 and FMA where the processor has them
    /// (chosen at run time, as [`oseen_rule_sum`]). With the free
    /// Stokeslet's sum it equals the summed [`Kernel::green`] to rounding.
    fn image_rule_sum(&self, x: &Vector3<f64>, rule: &[(Vector3<f64>, f64)]) -> Matrix3<f64> {
        let n = &self.normal;
        let hx = (x - self.origin).dot(n);
        #[cfg(target_arch = "x86_64")]
        {
            if rule.len() >= 4
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: the features the function is compiled for were detected.
                return unsafe { avx2::image_sums(x, n, hx, rule) }.matrix(n);
            }
        }
        image_sums_scalar(x, n, hx, rule).matrix(n)
    }

    /// The mirror image of the target: the image part `G − S` is singular
    /// where `R = x − y* = 0`, i.e. at `y = x*`. For a target on the fluid
    /// side `|x − y*| ≥ |x − y|`, so the source's own distance
    /// (`near_distance`, the default) sets the rule of every other panel;
    /// only a panel's own integral needs the image point (the Duffy rule
    /// cancels the Stokeslet's singularity, not the image's).
    fn image_point(&self, x: &Vector3<f64>) -> Option<Vector3<f64>> {
        Some(self.image(x))
    }

    fn name(&self) -> &'static str {
        "plane wall (Blake 1971)"
    }
}

/// The Oseen tensor `I/r + d dᵀ/r³` of `d = x − y` (without `1/(8πμ)`).
#[inline]
pub fn stokeslet(d: &Vector3<f64>) -> Matrix3<f64> {
    let r2 = d.norm_squared();
    let inv = 1.0 / (r2 * r2.sqrt());
    let a = r2 * inv;
    let mut m = d * d.transpose() * inv;
    m[(0, 0)] += a;
    m[(1, 1)] += a;
    m[(2, 2)] += a;
    m
}

/// `Σ_q w_q S(x − y_q)` for the Oseen tensor `S(d) = I/|d| + d dᵀ/|d|³`,
/// accumulating its six distinct entries (it is symmetric). Four points at
/// a time in AVX2 + FMA where the processor has them (detected at run time;
/// the crate is built for baseline x86-64), otherwise the same sums in
/// scalar code. Hand-written: no crate vectorises a small fixed kernel sum
/// over an array of points, and the compiler cannot (it may not reorder the
/// floating-point sums). The two paths differ only by rounding (~1e-16).
pub fn oseen_rule_sum(x: &Vector3<f64>, rule: &[(Vector3<f64>, f64)]) -> Matrix3<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        if rule.len() >= 4
            && std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the features the function is compiled for were detected.
            return unsafe { avx2::oseen_rule_sum(x, rule) };
        }
    }
    oseen_rule_sum_scalar(x, rule)
}

/// The six sums `[xx, xy, xz, yy, yz, zz]` as the symmetric matrix.
fn symmetric(s: [f64; 6]) -> Matrix3<f64> {
    Matrix3::new(s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5])
}

/// [`oseen_rule_sum`] in scalar code (any processor; also the reference).
pub fn oseen_rule_sum_scalar(x: &Vector3<f64>, rule: &[(Vector3<f64>, f64)]) -> Matrix3<f64> {
    let mut s = [0.0; 6];
    for (y, w) in rule {
        add_point(&mut s, x, y, *w);
    }
    symmetric(s)
}

/// One point's weighted Oseen tensor added to the six sums.
#[inline(always)]
fn add_point(s: &mut [f64; 6], x: &Vector3<f64>, y: &Vector3<f64>, w: f64) {
    let (dx, dy, dz) = (x.x - y.x, x.y - y.y, x.z - y.z);
    let r2 = dx * dx + dy * dy + dz * dz;
    // w/r³ and w/r.
    let c = w / (r2 * r2.sqrt());
    let a = r2 * c;
    s[0] += dx * dx * c + a;
    s[1] += dx * dy * c;
    s[2] += dx * dz * c;
    s[3] += dy * dy * c + a;
    s[4] += dy * dz * c;
    s[5] += dz * dz * c + a;
}

/// The running sums of [`PlaneWall::image_rule_sum`] over a rule: the
/// weighted image Stokeslets `Σ w S(R)` (`image`, six entries), and the
/// parts of `Σ 2hw J`: `Σ 3 (R·n − h) 2hw R Rᵀ/R⁵` (`rr`), `Σ 2hw R/R³`
/// (`b`, the `n Rᵀ − R nᵀ` part) and `Σ 2hw (h − R·n)/R³` (`g`, the
/// identity's).
#[derive(Debug, Clone, Copy, Default)]
struct ImageSums {
    image: [f64; 6],
    rr: [f64; 6],
    b: Vector3<f64>,
    g: f64,
}

impl ImageSums {
    /// One source point `y` of weight `w` (target `x` at height `hx`
    /// above the wall of normal `n`).
    #[inline(always)]
    fn add(&mut self, x: &Vector3<f64>, n: &Vector3<f64>, hx: f64, y: &Vector3<f64>, w: f64) {
        let d = x - y;
        // h = (y − p₀)·n; R = x − y* = d + 2h n.
        let h = hx - d.dot(n);
        let big_r = d + n * (2.0 * h);
        let r2 = big_r.norm_squared();
        let ri = 1.0 / r2.sqrt();
        let ri3 = ri * ri * ri;
        let ri5 = ri3 * ri * ri;
        let rn = big_r.dot(n);
        // The image Stokeslet S(R) = I/R + R Rᵀ/R³, weighted.
        let (c, a) = (w * ri3, w * ri);
        let (hw2, (px, py, pz)) = (2.0 * h * w, (big_r.x, big_r.y, big_r.z));
        let alpha = 3.0 * ri5 * (rn - h) * hw2;
        for (k, v) in [px * px, px * py, px * pz, py * py, py * pz, pz * pz]
            .into_iter()
            .enumerate()
        {
            self.image[k] += v * c;
            self.rr[k] += v * alpha;
        }
        self.image[0] += a;
        self.image[3] += a;
        self.image[5] += a;
        self.b += big_r * (hw2 * ri3);
        self.g += hw2 * (h - rn) * ri3;
    }

    /// The image part `J M − Σ w S(R)` (`M = I − 2 n nᵀ`).
    fn matrix(self, n: &Vector3<f64>) -> Matrix3<f64> {
        let j = symmetric(self.rr) + n * self.b.transpose() - self.b * n.transpose()
            + Matrix3::identity() * self.g;
        let m = Matrix3::identity() - n * n.transpose() * 2.0;
        j * m - symmetric(self.image)
    }
}

/// [`ImageSums`] of a rule in scalar code (any processor; the reference).
fn image_sums_scalar(
    x: &Vector3<f64>,
    n: &Vector3<f64>,
    hx: f64,
    rule: &[(Vector3<f64>, f64)],
) -> ImageSums {
    let mut s = ImageSums::default();
    for (y, w) in rule {
        s.add(x, n, hx, y, *w);
    }
    s
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{ImageSums, Matrix3, Vector3, add_point, symmetric};
    use std::arch::x86_64::*;

    /// Horizontal sum of the four lanes.
    #[target_feature(enable = "avx2,fma")]
    fn hsum(v: __m256d) -> f64 {
        let lo = _mm256_castpd256_pd128(v);
        let hi = _mm256_extractf128_pd::<1>(v);
        let s = _mm_add_pd(lo, hi);
        _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)))
    }

    /// `x − y_q` (by component) and `w_q` of four rule points `q`, one per
    /// lane (`x` broadcast in `p`).
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn differences(p: [__m256d; 3], q: &[(Vector3<f64>, f64)]) -> ([__m256d; 3], __m256d) {
        let lane = |f: fn(&(Vector3<f64>, f64)) -> f64| {
            _mm256_set_pd(f(&q[3]), f(&q[2]), f(&q[1]), f(&q[0]))
        };
        (
            [
                _mm256_sub_pd(p[0], lane(|y| y.0.x)),
                _mm256_sub_pd(p[1], lane(|y| y.0.y)),
                _mm256_sub_pd(p[2], lane(|y| y.0.z)),
            ],
            lane(|y| y.1),
        )
    }

    /// [`super::oseen_rule_sum`], four points per iteration.
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn oseen_rule_sum(x: &Vector3<f64>, rule: &[(Vector3<f64>, f64)]) -> Matrix3<f64> {
        let (px, py, pz) = (
            _mm256_set1_pd(x.x),
            _mm256_set1_pd(x.y),
            _mm256_set1_pd(x.z),
        );
        let mut acc = [_mm256_setzero_pd(); 6];
        let chunks = rule.chunks_exact(4);
        let rest = chunks.remainder();
        for q in chunks {
            let ([dx, dy, dz], w) = differences([px, py, pz], q);
            let r2 = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
            let c = _mm256_div_pd(w, _mm256_mul_pd(r2, _mm256_sqrt_pd(r2)));
            let a = _mm256_mul_pd(r2, c);
            let (cx, cy, cz) = (
                _mm256_mul_pd(dx, c),
                _mm256_mul_pd(dy, c),
                _mm256_mul_pd(dz, c),
            );
            acc[0] = _mm256_add_pd(acc[0], _mm256_fmadd_pd(dx, cx, a));
            acc[1] = _mm256_fmadd_pd(dy, cx, acc[1]);
            acc[2] = _mm256_fmadd_pd(dz, cx, acc[2]);
            acc[3] = _mm256_add_pd(acc[3], _mm256_fmadd_pd(dy, cy, a));
            acc[4] = _mm256_fmadd_pd(dz, cy, acc[4]);
            acc[5] = _mm256_add_pd(acc[5], _mm256_fmadd_pd(dz, cz, a));
        }
        let mut s = [0.0; 6];
        for (sk, a) in s.iter_mut().zip(acc) {
            *sk = hsum(a);
        }
        for (y, w) in rest {
            add_point(&mut s, x, y, *w);
        }
        symmetric(s)
    }

    /// [`super::image_sums_scalar`], four points per iteration.
    #[target_feature(enable = "avx2,fma")]
    pub(super) fn image_sums(
        x: &Vector3<f64>,
        n: &Vector3<f64>,
        hx: f64,
        rule: &[(Vector3<f64>, f64)],
    ) -> ImageSums {
        let set = _mm256_set1_pd;
        let (px, py, pz) = (set(x.x), set(x.y), set(x.z));
        let (nx, ny, nz) = (set(n.x), set(n.y), set(n.z));
        let (hxv, one, two, three) = (set(hx), set(1.0), set(2.0), set(3.0));
        let dot =
            |ax, ay, az| _mm256_fmadd_pd(az, nz, _mm256_fmadd_pd(ay, ny, _mm256_mul_pd(ax, nx)));
        let (mut image, mut rr) = ([_mm256_setzero_pd(); 6], [_mm256_setzero_pd(); 6]);
        let (mut b, mut g) = ([_mm256_setzero_pd(); 3], _mm256_setzero_pd());
        let chunks = rule.chunks_exact(4);
        let rest = chunks.remainder();
        for q in chunks {
            let ([dx, dy, dz], w) = differences([px, py, pz], q);
            // h = hx − d·n; R = d + 2h n.
            let h = _mm256_sub_pd(hxv, dot(dx, dy, dz));
            let h2 = _mm256_mul_pd(two, h);
            let r = [
                _mm256_fmadd_pd(h2, nx, dx),
                _mm256_fmadd_pd(h2, ny, dy),
                _mm256_fmadd_pd(h2, nz, dz),
            ];
            let r2 = _mm256_fmadd_pd(
                r[2],
                r[2],
                _mm256_fmadd_pd(r[1], r[1], _mm256_mul_pd(r[0], r[0])),
            );
            let ri = _mm256_div_pd(one, _mm256_sqrt_pd(r2));
            let ri2 = _mm256_mul_pd(ri, ri);
            let ri3 = _mm256_mul_pd(ri2, ri);
            let ri5 = _mm256_mul_pd(ri3, ri2);
            let rn = dot(r[0], r[1], r[2]);
            let (c, a) = (_mm256_mul_pd(w, ri3), _mm256_mul_pd(w, ri));
            let hw2 = _mm256_mul_pd(h2, w);
            let alpha = _mm256_mul_pd(
                _mm256_mul_pd(three, ri5),
                _mm256_mul_pd(_mm256_sub_pd(rn, h), hw2),
            );
            let v = [
                _mm256_mul_pd(r[0], r[0]),
                _mm256_mul_pd(r[0], r[1]),
                _mm256_mul_pd(r[0], r[2]),
                _mm256_mul_pd(r[1], r[1]),
                _mm256_mul_pd(r[1], r[2]),
                _mm256_mul_pd(r[2], r[2]),
            ];
            for k in 0..6 {
                image[k] = _mm256_fmadd_pd(v[k], c, image[k]);
                rr[k] = _mm256_fmadd_pd(v[k], alpha, rr[k]);
            }
            for k in [0, 3, 5] {
                image[k] = _mm256_add_pd(image[k], a);
            }
            let t = _mm256_mul_pd(hw2, ri3);
            for k in 0..3 {
                b[k] = _mm256_fmadd_pd(r[k], t, b[k]);
            }
            g = _mm256_fmadd_pd(_mm256_mul_pd(hw2, _mm256_sub_pd(h, rn)), ri3, g);
        }
        let mut s = ImageSums {
            image: image.map(|v| hsum(v)),
            rr: rr.map(|v| hsum(v)),
            b: Vector3::new(hsum(b[0]), hsum(b[1]), hsum(b[2])),
            g: hsum(g),
        };
        for (y, w) in rest {
            s.add(x, n, hx, y, *w);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform numbers in [0, 1) from a fixed seed (a 64-bit LCG).
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn the_rule_sums_equal_the_summed_oseen_tensor() {
        // Points around a target at distances 0.05–3 (near and far panels),
        // rules of 1–67 points (the vector path and its scalar remainder).
        let x = Vector3::new(0.3, -0.2, 0.1);
        let mut next = uniform(7);
        for n in [1, 3, 4, 16, 64, 67, 256] {
            let rule: Vec<(Vector3<f64>, f64)> = (0..n)
                .map(|_| {
                    let d = Vector3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize()
                        * (0.05 + 3.0 * next());
                    (x + d, 0.01 + next())
                })
                .collect();
            let mut direct = Matrix3::zeros();
            for (y, w) in &rule {
                direct += stokeslet(&(x - y)) * *w;
            }
            for fast in [oseen_rule_sum(&x, &rule), oseen_rule_sum_scalar(&x, &rule)] {
                // Only the order of the roundings differs: a few ulps of
                // the largest term over at most 256 terms.
                let err = (fast - direct).norm() / direct.norm();
                assert!(err < 1e-13, "n = {n}: {err:e}");
            }
            assert_eq!(Oseen.rule_sum(&x, &rule), oseen_rule_sum(&x, &rule));
        }
    }

    #[test]
    fn is_the_oseen_tensor() {
        let d: Vector3<f64> = Vector3::new(0.3, -0.4, 1.2);
        let r: f64 = d.norm();
        let oseen = Matrix3::identity() / r + d * d.transpose() / r.powi(3);
        let s = stokeslet(&d);
        assert!((s - oseen).norm() < 1e-14 * oseen.norm());
        assert!((s - s.transpose()).norm() == 0.0);
        let y = Vector3::new(0.1, 0.2, -0.3);
        let g = Oseen.green(&(y + d), &y);
        assert!((g - oseen).norm() < 1e-14 * oseen.norm());
        assert_eq!(Oseen.near_distance(&(y + d), &y), r);
    }

    fn walls() -> Vec<PlaneWall> {
        vec![
            PlaneWall::new(Vector3::zeros(), Vector3::z()),
            PlaneWall::new(Vector3::new(0.3, -1.0, 0.2), Vector3::new(0.0, 1.0, 0.0)),
            PlaneWall::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(-1.0, 2.0, 0.5)),
        ]
    }

    /// A source above the wall at `(a, b, h)` in the wall's own frame.
    fn above(w: &PlaneWall, a: f64, b: f64, h: f64) -> Vector3<f64> {
        let n = w.normal;
        let t1 = n.cross(&Vector3::new(0.3, 0.7, 0.1)).normalize();
        let t2 = n.cross(&t1);
        w.origin + t1 * a + t2 * b + n * h
    }

    #[test]
    fn blake_rule_sums_equal_the_summed_green_function() {
        // Sources 0.05–1 above each wall, targets 0.1–2 above it: near and far
        // panels, close to the wall where the image nearly cancels.
        let mut next = uniform(11);
        for w in walls() {
            // 67: the four-lane loop and its scalar remainder.
            for n in [1, 4, 16, 64, 67] {
                let x = above(&w, next() - 0.5, next() - 0.5, 0.1 + 1.9 * next());
                let rule: Vec<(Vector3<f64>, f64)> = (0..n)
                    .map(|_| {
                        let y = above(&w, 2.0 * next() - 1.0, 2.0 * next() - 1.0, 0.05 + next());
                        (y, 0.01 + next())
                    })
                    .collect();
                let (mut direct, mut scale) = (Matrix3::zeros(), 0.0);
                for (y, wq) in &rule {
                    direct += w.green(&x, y) * *wq;
                    scale += stokeslet(&(x - y)).norm() * *wq;
                }
                // Rounding of sums of terms up to the free Stokeslet's size,
                // by the dispatched sums (four lanes on this processor) and
                // the scalar ones.
                let scalar = oseen_rule_sum_scalar(&x, &rule)
                    + image_sums_scalar(&x, &w.normal, w.height(&x), &rule).matrix(&w.normal);
                for sum in [w.rule_sum(&x, &rule), scalar] {
                    let err = (sum - direct).norm() / scale;
                    assert!(err < 1e-13, "n = {n}: {err:e}");
                }
            }
        }
    }

    #[test]
    fn blake_velocity_vanishes_on_the_wall() {
        for w in walls() {
            let y = above(&w, 0.2, -0.1, 0.7);
            for (a, b) in [(0.0, 0.0), (1.3, -0.4), (-2.0, 3.0)] {
                let x = above(&w, a, b, 0.0);
                let g = w.green(&x, &y);
                // Round-off of terms of size 1/|x−y| ~ 1 cancelling.
                assert!(g.norm() < 1e-13, "{g}");
            }
        }
    }

    #[test]
    fn blake_is_reciprocal_divergence_free_and_oseen_far_away() {
        for w in walls() {
            let x = above(&w, 0.4, 0.3, 1.1);
            let y = above(&w, -0.2, 0.5, 0.6);
            let (gxy, gyx) = (w.green(&x, &y), w.green(&y, &x));
            assert!((gxy - gyx.transpose()).norm() < 1e-13 * gxy.norm());
            // ∇ₓ·G = 0 by central differences (error O(δ²) ≈ 1e-8 at δ = 1e-4).
            let dlt = 1e-4;
            let mut div = Vector3::zeros();
            for k in 0..3 {
                let mut e = Vector3::zeros();
                e[k] = dlt;
                let dg = (w.green(&(x + e), &y) - w.green(&(x - e), &y)) / (2.0 * dlt);
                div += dg.row(k).transpose();
            }
            assert!(div.norm() < 1e-7, "{div}");
            // Source and target 1e4 above the wall, 1 apart: the image terms
            // are O(1/(2h)) = 5e-5 of the Oseen tensor's O(1).
            let far_y = above(&w, 0.0, 0.0, 1e4);
            let far_x = far_y + Vector3::new(0.6, -0.8, 0.0);
            let s = stokeslet(&(far_x - far_y));
            assert!((w.green(&far_x, &far_y) - s).norm() < 1e-4 * s.norm());
            // The image is never nearer than the source on the fluid side.
            assert!((x - w.image(&y)).norm() >= (x - y).norm());
        }
    }

    #[test]
    fn blake_turns_with_the_wall() {
        // The same source/target pair in the frames of two walls: G rotates.
        let ws = walls();
        let (w0, w2) = (ws[0], ws[2]);
        let q = nalgebra::Rotation3::rotation_between(&w0.normal, &w2.normal).unwrap();
        let (x0, y0) = (Vector3::new(0.3, 0.1, 0.9), Vector3::new(-0.4, 0.2, 0.5));
        let (x2, y2) = (w2.origin + q * x0, w2.origin + q * y0);
        let g0 = w0.green(&x0, &y0);
        let g2 = w2.green(&x2, &y2);
        let m = q.matrix();
        assert!((m * g0 * m.transpose() - g2).norm() < 1e-13 * g0.norm());
    }
}
