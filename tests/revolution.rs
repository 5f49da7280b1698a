//! The axisymmetric boundary-integral solver against exact resistances.

use crate::common;

use heliswim::geometry::Body;
use heliswim::hydro::revolution::meridian::{Capsule, Ellipse, Meridian, of_body};
use heliswim::hydro::revolution::{AxisymmetricResistance, Resolution, resistance};
use std::f64::consts::PI;

/// Oberbeck (1876) and Jeffery (1922): the resistance of an ellipsoid with
/// semi-axes `(a1, a2, a3)` in unit viscosity. With
/// `Δ(λ) = √((a1²+λ)(a2²+λ)(a3²+λ))`, `χ = ∫₀^∞ dλ/Δ`,
/// `α_i = ∫₀^∞ dλ/((a_i²+λ)Δ)`: translation along axis `i`,
/// `16π/(χ + a_i² α_i)`; rotation about axis `i`,
/// `16π(a_j² + a_k²)/(3(a_j² α_j + a_k² α_k))` (Kim & Karrila 1991,
/// *Microhydrodynamics*, §3.3). The integrals by composite Gauss–Legendre
/// after `λ = s²/(1 − s)²`, converged to ~1e-14.
fn ellipsoid(a: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let g = heliswim::quadrature::GaussLegendre::new(30);
    let (mut chi, mut al) = (0.0, [0.0; 3]);
    let pieces = 200;
    let scale = a.iter().fold(0.0f64, |m, v| m.max(*v));
    for p in 0..pieces {
        let (s0, s1) = (p as f64 / pieces as f64, (p + 1) as f64 / pieces as f64);
        for (s, w) in g.on_interval(s0, s1) {
            let lam = scale * scale * (s / (1.0 - s)).powi(2);
            let dl = scale * scale * 2.0 * s / (1.0 - s).powi(3);
            let d = ((a[0] * a[0] + lam) * (a[1] * a[1] + lam) * (a[2] * a[2] + lam)).sqrt();
            chi += w * dl / d;
            for i in 0..3 {
                al[i] += w * dl / ((a[i] * a[i] + lam) * d);
            }
        }
    }
    let t = std::array::from_fn(|i| 16.0 * PI / (chi + a[i] * a[i] * al[i]));
    let r = std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        16.0 * PI * (a[j] * a[j] + a[k] * a[k])
            / (3.0 * (a[j] * a[j] * al[j] + a[k] * a[k] * al[k]))
    });
    (t, r)
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Largest relative difference of the four diagonal resistances.
fn worst(r: &AxisymmetricResistance, t: [f64; 3], o: [f64; 3]) -> f64 {
    [
        rel(r.axial_translation, t[0]),
        rel(r.lateral_translation, t[1]),
        rel(r.axial_rotation, o[0]),
        rel(r.lateral_rotation, o[1]),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

fn diag(r: &AxisymmetricResistance) -> ([f64; 3], [f64; 3]) {
    (
        [
            r.axial_translation,
            r.lateral_translation,
            r.lateral_translation,
        ],
        [r.axial_rotation, r.lateral_rotation, r.lateral_rotation],
    )
}

#[test]
fn sphere_is_stokes() {
    let r = resistance(&Ellipse { a: 0.5, b: 0.5 }, 1.0, &Resolution::default()).unwrap();
    // 6πμa and 8πμa³ at a = 1/2. Measured 1.6e-10 at the default (32
    // nodes); the bound leaves a factor 6.
    let e = worst(&r, [3.0 * PI; 3], [PI; 3]);
    assert!(e < 1e-9, "{e:e}");
    // Fore-aft symmetric about the origin: no coupling (measured 3e-16).
    assert!(r.coupling.abs() < 1e-12 && r.coupling_reciprocal.abs() < 1e-12);
}

#[test]
fn spheroids_prolate_and_oblate_match_oberbeck_and_jeffery() {
    // Aspect D_x/D_yz from 0.2 (oblate) to 10: the issue asks for 1e-5; the
    // default resolution gives ≤ 6e-10 (measured), asserted at 1e-8.
    for aspect in [0.2, 0.3, 0.5, 0.8, 1.25, 2.0, 3.0, 5.0, 7.0, 10.0] {
        let (a, b) = (0.5 * aspect, 0.5);
        let r = resistance(&Ellipse { a, b }, 1.0, &Resolution::default()).unwrap();
        let (t, o) = ellipsoid([a, b, b]);
        let e = worst(&r, t, o);
        assert!(e < 1e-8, "aspect {aspect}: {e:e} ({} nodes)", r.nodes);
    }
}

#[test]
fn prolate_spheroids_match_the_closed_forms_rft_uses() {
    // An independent check of the Oberbeck integrals above: the closed forms
    // of `hydro::body` (the spheroid in RFT).
    for aspect in [1.5, 4.0, 10.0] {
        let body = Body::spheroid(aspect, 1.0).unwrap();
        let exact = heliswim::hydro::body::body_resistance(&body, 1.0).unwrap();
        let r = resistance(of_body(&body).as_ref(), 1.0, &Resolution::default()).unwrap();
        let e = worst(&r, exact.translation.into(), exact.rotation.into());
        assert!(e < 1e-8, "aspect {aspect}: {e:e}");
    }
}

/// A meridian moved along the axis by `shift`.
struct Shifted<M>(M, f64);
impl<M: Meridian> Meridian for Shifted<M> {
    fn pieces(&self) -> usize {
        self.0.pieces()
    }
    fn eval(&self, p: usize, t: f64) -> [f64; 4] {
        let mut v = self.0.eval(p, t);
        v[0] += self.1;
        v
    }
}

#[test]
fn a_sphere_off_the_origin_couples_as_rigid_body_mechanics_says() {
    // About a point a distance s behind the centre: R_{T_z U_y} = s·6πμa,
    // R_{T_z Ω_z} = 8πμa³ + s²·6πμa (the force 6πμa U acts at the centre).
    let (a, s) = (0.5, 0.7);
    let r = resistance(
        &Shifted(Ellipse { a, b: a }, s),
        1.0,
        &Resolution::default(),
    )
    .unwrap();
    let t = 6.0 * PI * a;
    assert!(rel(r.coupling, s * t) < 1e-9, "{} vs {}", r.coupling, s * t);
    assert!(rel(r.coupling_reciprocal, s * t) < 1e-9);
    assert!(rel(r.lateral_rotation, 8.0 * PI * a.powi(3) + s * s * t) < 1e-9);
    assert!(rel(r.axial_rotation, 8.0 * PI * a.powi(3)) < 1e-9);
    // The 6×6 matrix carries it with the signs of an axisymmetric body.
    let m = r.matrix();
    assert!(rel(m[(1, 5)], s * t) < 1e-9 && rel(m[(2, 4)], -s * t) < 1e-9);
}

#[test]
fn convergence_is_spectral_in_the_nodes_per_panel() {
    // Prolate spheroid of aspect 5 against the exact values: the error falls
    // geometrically with the nodes per panel (measured 7.3e-6, 3.7e-7,
    // 5.4e-9, 8.6e-10 at 3–6 nodes) until the product-integration floor
    // (~3e-10).
    let (a, b) = (2.5, 0.5);
    let (t, o) = ellipsoid([a, b, b]);
    let err = |q: usize| {
        let res = Resolution {
            nodes: q,
            ..Resolution::default()
        };
        worst(&resistance(&Ellipse { a, b }, 1.0, &res).unwrap(), t, o)
    };
    let e: Vec<f64> = (3..=6).map(err).collect();
    for w in e.windows(2) {
        assert!(w[1] < 0.25 * w[0], "{e:?}");
    }
    assert!(e[3] < 3e-9, "{e:?}");
}

#[test]
fn capsule_converges_algebraically_under_panel_refinement() {
    // A capsule's curvature jumps at the cap–cylinder junctions, where the
    // density is not smooth: with 4 nodes per panel, halving every panel
    // reduces the error against a resolution 3 levels finer (8 nodes) by a
    // factor ≥ 2 (measured 2.9e-7, 8.0e-8, 3.3e-8: order ~1.6); the default
    // resolution is within 3e-9 (measured 2.2e-9).
    let c = Capsule { c: 3.5, b: 0.5 };
    let fine = resistance(&c, 1.0, &Resolution::default().refined(3)).unwrap();
    let (t, o) = diag(&fine);
    let coarse = |l: u32| {
        let res = Resolution {
            nodes: 4,
            ..Resolution::default().refined(l)
        };
        worst(&resistance(&c, 1.0, &res).unwrap(), t, o)
    };
    let e: Vec<f64> = (0..3).map(coarse).collect();
    for w in e.windows(2) {
        assert!(w[1] < 0.5 * w[0], "{e:?}");
    }
    let d = worst(&resistance(&c, 1.0, &Resolution::default()).unwrap(), t, o);
    assert!(d < 1e-8, "{d:e}");
}

/// The 3-D boundary-integral resistance of `body` (panels of `h`):
/// `(translation, rotation)` diagonals, lateral entries averaged.
fn three_d(body: &Body, h: f64) -> ([f64; 3], [f64; 3]) {
    let s = heliswim::hydro::bem::Surface::new(
        heliswim::hydro::bem::Role::Body,
        heliswim::geometry::mesh::body_surface(body, h),
    );
    let (m, _) = heliswim::hydro::bem::resistance(&[&s], &[0], 1.0).unwrap();
    let lt = 0.5 * (m[(1, 1)] + m[(2, 2)]);
    let lr = 0.5 * (m[(4, 4)] + m[(5, 5)]);
    ([m[(0, 0)], lt, lt], [m[(3, 3)], lr, lr])
}

#[test]
fn capsule_and_profile_agree_with_the_3d_solver_to_its_own_error() {
    // The 3-D solver's own error at panel size h, measured on the sphere
    // (exact): 4.6e-4 at h = 0.12, 1.5e-4 at 0.08 (its lateral rotation;
    // translation ~1e-7). The streamlined profile body (unit diameter) agrees
    // with the axisymmetric solver to within that error at both sizes
    // (measured 3.5e-4, 1.4e-4), the capsule of aspect 2.5 at h = 0.08
    // (measured 1.1e-4). Asserted: within 2× the sphere's error.
    //
    // The 3-D capsule is not monotone in h: 7.7e-3 at h = 0.12, 3e-5 at
    // 0.08, 4.8e-3 at 0.06, 5e-5 at 0.045 (its meshes at some sizes
    // misplace the rows at the cap–cylinder junction); the axisymmetric
    // value is the limit of the good meshes. The RFT capsule body used the
    // 3-D solve at 0.06 until the axisymmetric solver replaced it.
    let p = common::preset_problem("base-case-streamlined");
    let profile = p
        .swimmer
        .body
        .scaled(1.0 / p.swimmer.body.equatorial_diameter())
        .unwrap();
    let sphere = Body::sphere(1.0).unwrap();
    for (body, sizes) in [
        (profile, &[0.12, 0.08][..]),
        (Body::capsule(2.5, 1.0).unwrap(), &[0.08][..]),
    ] {
        let axi = resistance(of_body(&body).as_ref(), 1.0, &Resolution::default()).unwrap();
        for &h in sizes {
            let (st, so) = three_d(&sphere, h);
            let own = worst_pair(st, so, [3.0 * PI; 3], [PI; 3]);
            let (t, o) = three_d(&body, h);
            let d = worst(&axi, t, o);
            assert!(
                d < 2.0 * own,
                "{} h {h}: {d:e} vs the 3-D solver's own {own:e}",
                body.shape_name()
            );
        }
    }
}

fn worst_pair(t: [f64; 3], o: [f64; 3], te: [f64; 3], oe: [f64; 3]) -> f64 {
    (0..2)
        .map(|i| rel(t[i], te[i]).max(rel(o[i], oe[i])))
        .fold(0.0, f64::max)
}
