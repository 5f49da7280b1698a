//! Body and tail resistance: exact formulas, symmetry, positivity, convergence.

use crate::common;

use heliswim::geometry::{Body, Helix};
use heliswim::hydro::body::body_resistance;
use heliswim::hydro::rft::{
    CoefficientSet, LocalCoefficients, RftModel, RftOptions, TailQuadrature, tail_resistance,
};
use heliswim::hydro::{Configuration, Hydrodynamics};
use std::f64::consts::PI;

#[test]
fn sphere_resistance_is_stokes() {
    let mu = 1.3e-3;
    let d = 0.82e-6;
    let r = body_resistance(&Body::sphere(d).unwrap(), mu).unwrap();
    for j in 0..3 {
        // Exact formula; only the rounding of a few products differs.
        assert!(common::rel(r.translation[j], 3.0 * PI * mu * d, 0.0) < 1e-14);
        assert!(common::rel(r.rotation[j], PI * mu * d.powi(3), 0.0) < 1e-14);
    }
}

/// Kim & Karrila (1991) Table 3.4 prolate spheroid, written out directly.
fn spheroid_exact(len: f64, dia: f64, mu: f64) -> ([f64; 3], [f64; 3]) {
    let a = len / 2.0;
    let b = dia / 2.0;
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let l = ((1.0 + e) / (1.0 - e)).ln();
    let e3 = e.powi(3);
    let xa = 8.0 / 3.0 * e3 / (-2.0 * e + (1.0 + e * e) * l);
    let ya = 16.0 / 3.0 * e3 / (2.0 * e + (3.0 * e * e - 1.0) * l);
    let xc = 4.0 / 3.0 * e3 * (1.0 - e * e) / (2.0 * e - (1.0 - e * e) * l);
    let yc = 4.0 / 3.0 * e3 * (2.0 - e * e) / (-2.0 * e + (1.0 + e * e) * l);
    let t = 6.0 * PI * mu * a;
    let r = 8.0 * PI * mu * a.powi(3);
    ([t * xa, t * ya, t * ya], [r * xc, r * yc, r * yc])
}

#[test]
fn spheroid_resistance_equals_exact_formulas() {
    let mu = 1e-3;
    for (len, dia) in [
        (4.6e-6, 0.7e-6),
        (1.92e-6, 0.84e-6),
        (2.0, 1.0),
        (5.0, 1.0),
        (50e-3, 18e-3),
    ] {
        let r = body_resistance(&Body::spheroid(len, dia).unwrap(), mu).unwrap();
        let (t, w) = spheroid_exact(len, dia, mu);
        for j in 0..3 {
            // The direct form loses ~log10(1/e²) digits to cancellation; these
            // aspect ratios keep that below 1e-14.
            assert!(
                common::rel(r.translation[j], t[j], 0.0) < 1e-12,
                "{len}x{dia} T{j}"
            );
            assert!(
                common::rel(r.rotation[j], w[j], 0.0) < 1e-12,
                "{len}x{dia} R{j}"
            );
        }
    }
}

#[test]
fn spheroid_tends_to_sphere() {
    let mu = 2.0;
    let d = 1.0;
    let s = body_resistance(&Body::sphere(d).unwrap(), mu).unwrap();
    let mut prev = f64::INFINITY;
    for eps in [1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8] {
        let r = body_resistance(&Body::spheroid(d * (1.0 + eps), d).unwrap(), mu).unwrap();
        let err = (0..3)
            .map(|j| {
                common::rel(r.translation[j], s.translation[j], 0.0).max(common::rel(
                    r.rotation[j],
                    s.rotation[j],
                    0.0,
                ))
            })
            .fold(0.0, f64::max);
        // The coefficients are smooth in the aspect ratio: error O(eps).
        assert!(err < 3.0 * eps, "eps {eps}: {err}");
        assert!(err < prev);
        prev = err;
    }
    // Exactly equal length and diameter is the sphere to round-off.
    let r = body_resistance(&Body::spheroid(d, d).unwrap(), mu).unwrap();
    for j in 0..3 {
        assert!(common::rel(r.translation[j], s.translation[j], 0.0) < 1e-14);
        assert!(common::rel(r.rotation[j], s.rotation[j], 0.0) < 1e-14);
    }
}

#[test]
fn slender_spheroid_axial_rotation_limit() {
    // Slender limit of the axial torque: ∫ 4πμ b(x)² dx = (16/3)πμ a b².
    let (len, dia, mu) = (2000.0, 1.0, 1.0);
    let r = body_resistance(&Body::spheroid(len, dia).unwrap(), mu).unwrap();
    let slender = 16.0 / 3.0 * PI * mu * (len / 2.0) * (dia / 2.0).powi(2);
    // Correction is O(b²/a²) = 2.5e-7.
    assert!(common::rel(r.rotation[0], slender, 0.0) < 1e-5);
}

fn ecoli_tail() -> Helix {
    common::preset_problem("e-coli-minicell")
        .swimmer
        .tail
        .unwrap()
}

#[test]
fn tail_resistance_is_symmetric_positive_definite() {
    for name in [
        "e-coli-minicell",
        "base-case",
        "v-alginolyticus",
        "robot-tail-3",
    ] {
        let p = common::preset_problem(name);
        let c = LocalCoefficients::new(
            CoefficientSet::Lighthill,
            p.swimmer.tail().unwrap(),
            p.viscosity,
        )
        .unwrap();
        for psi in [0.0, 0.7, 2.5] {
            let b = tail_resistance(
                p.swimmer.tail().unwrap(),
                &c,
                psi,
                &TailQuadrature::default(),
            );
            let asym = (b - b.transpose()).norm() / b.norm();
            // Each quadrature term is symmetric up to rounding.
            assert!(asym < 1e-14, "{name}: asymmetry {asym}");
            let sym = (b + b.transpose()) * 0.5;
            let eig = sym.symmetric_eigenvalues();
            let min = eig.min();
            assert!(min > 0.0, "{name}: smallest eigenvalue {min}");
            assert!(sym.cholesky().is_some());
        }
    }
}

#[test]
fn tail_quadrature_is_converged() {
    for name in [
        "e-coli-minicell",
        "base-case",
        "c-crescentus",
        "robot-tail-2",
    ] {
        let tail = common::preset_problem(name).swimmer.tail.unwrap();
        let c = LocalCoefficients::new(CoefficientSet::Lighthill, &tail, 1.0).unwrap();
        let reference = tail_resistance(
            &tail,
            &c,
            0.3,
            &TailQuadrature {
                nodes_per_panel: 20,
                panels_per_wavelength: 16,
            },
        );
        let mut errs = vec![];
        for n in [2, 4, 6, 8] {
            let q = TailQuadrature {
                nodes_per_panel: n,
                panels_per_wavelength: 4,
            };
            let b = tail_resistance(&tail, &c, 0.3, &q);
            errs.push((b - reference).norm() / reference.norm());
        }
        // Spectral convergence: each step in n gains orders of magnitude,
        // and the default (8 × 4) is at round-off level.
        assert!(errs[0] > errs[1] && errs[1] > errs[2], "{name}: {errs:?}");
        assert!(errs[3] < 1e-12, "{name}: {errs:?}");
    }
}

#[test]
fn quadrature_splits_at_ramp_kink() {
    // A panel straddling s = ramp·L (where dB/ds jumps) would converge only
    // algebraically; the split keeps every panel analytic.
    let mut tail = ecoli_tail();
    tail.ramp = 0.13; // end of ramp inside a panel of the uniform grid
    let c = LocalCoefficients::new(CoefficientSet::Lighthill, &tail, 1.0).unwrap();
    let nodes = TailQuadrature::default().nodes(&tail);
    let sr = tail.ramp_length();
    // No panel straddles the kink: nodes below and above it are separated by it.
    assert!(nodes.iter().any(|(s, _)| *s < sr) && nodes.iter().any(|(s, _)| *s > sr));
    let total: f64 = nodes.iter().map(|(_, w)| w).sum();
    assert!(
        common::rel(total, tail.arc_length(), 0.0) < 1e-13,
        "weights integrate the arc length"
    );
    let b = tail_resistance(&tail, &c, 0.0, &TailQuadrature::default());
    let r = tail_resistance(
        &tail,
        &c,
        0.0,
        &TailQuadrature {
            nodes_per_panel: 24,
            panels_per_wavelength: 24,
        },
    );
    assert!((b - r).norm() / r.norm() < 1e-12);
}

#[test]
fn rotated_tail_block_equals_direct_quadrature() {
    let p = common::preset_problem("base-case");
    let m = RftModel::new(&p.swimmer, p.viscosity, RftOptions::default()).unwrap();
    for psi in [0.4, 1.9, 4.0] {
        let direct = tail_resistance(
            p.swimmer.tail().unwrap(),
            m.coefficients.as_ref().unwrap(),
            psi,
            &TailQuadrature::default(),
        );
        let rot = m.tail_block(psi);
        assert!((direct - rot).norm() / direct.norm() < 1e-13);
        let g = m.resistance(&Configuration::at_phase(psi)).unwrap();
        assert_eq!(g.block(1, 1), rot);
        assert_eq!(g.block(0, 1), heliswim::hydro::Matrix6::zeros());
    }
}

#[test]
fn straight_rod_local_coefficients() {
    // Zero amplitude: the tail block of a rod of length L along x, about a
    // point at distance x0: force block diag(c_t, c_n, c_n) L.
    let mut tail = ecoli_tail();
    tail.amplitude = 0.0;
    let c = LocalCoefficients::new(CoefficientSet::GrayHancock, &tail, 1.0).unwrap();
    let b = tail_resistance(&tail, &c, 0.0, &TailQuadrature::default());
    let l = tail.length;
    assert!(common::rel(b[(0, 0)], c.tangential * l, 0.0) < 1e-13);
    assert!(common::rel(b[(1, 1)], c.normal * l, 0.0) < 1e-13);
    // Rotation about z of a rod from x0 to x0+L: ∫ c_n x² dx.
    let x0 = tail.x_start;
    let izz = c.normal * ((x0 + l).powi(3) - x0.powi(3)) / 3.0;
    assert!(common::rel(b[(5, 5)], izz, 0.0) < 1e-13);
}

#[test]
fn lighthill_coefficients_match_eq_5_6() {
    let tail = ecoli_tail();
    let mu = 1e-3;
    let c = LocalCoefficients::new(CoefficientSet::Lighthill, &tail, mu).unwrap();
    let l = (0.18 * tail.wavelength / (tail.alpha() * tail.radius)).ln();
    assert!(common::rel(c.tangential, 2.0 * PI * mu / l, 0.0) < 1e-15);
    assert!(common::rel(c.normal, 4.0 * PI * mu / (l + 0.5), 0.0) < 1e-15);
}
