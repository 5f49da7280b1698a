//! A magnetic sphere in a conical rotating field against its exact
//! synchronous state.
//!
//! A sphere (rotational resistance ζ = 8πμa³ about every axis) carries a
//! moment `m`; the field `B` turns at `ω` about `ẑ` on a cone of half-angle
//! θ_c. In the synchronous state the moment runs on a cone of half-angle θ_m
//! about `ẑ`, lagging the field's azimuth by φ. The torque `m × B` has no
//! component along `m`, so the sphere does not spin about its moment and
//! `Ω = ω (ẑ − cos θ_m m̂)` (the rotation that carries `m̂` round the cone,
//! `|Ω| = ω sin θ_m`). In the frame turning with the moment,
//! `m̂ = (sin θ_m, 0, cos θ_m)`, `B̂ = (sin θ_c cos φ, sin θ_c sin φ, cos θ_c)`,
//! and `ζ Ω = m B m̂ × B̂` reads, with `κ = ζ ω / (m B)`:
//!
//! * `sin θ_c sin φ = κ sin θ_m` (the components along `x̂` and `ẑ`);
//! * `tan θ_m = tan θ_c cos φ` (the component along `ŷ`).
//!
//! Solved here by bisection on φ ∈ (0, π/2) (the stable branch, which joins
//! φ = 0, θ_m = θ_c as κ → 0); the planar field (θ_c = 90°) gives Adler's
//! `sin φ = κ`. The simulated sphere, started with its moment along lab `x`,
//! settles onto this state.

use crate::common;

use common::loads::run_from_rest;
use heliswim::config::Config;
use heliswim::kinematics::Tolerances;
use heliswim::problem::{ModelSpec, Problem};
use nalgebra::Vector3;
use std::f64::consts::PI;

const MU: f64 = 1e-3;
const A: f64 = 0.5e-6;
const M: f64 = 1e-15;
const B: f64 = 1e-3;

/// (θ_m, φ) of the synchronous state for `κ` and the cone `θ_c` (rad).
fn synchronous(kappa: f64, cone: f64) -> (f64, f64) {
    let theta_m = |phi: f64| (cone.tan() * phi.cos()).atan();
    let f = |phi: f64| cone.sin() * phi.sin() - kappa * theta_m(phi).sin();
    let (mut lo, mut hi) = (0.0, 0.5 * PI);
    assert!(
        f(lo) <= 0.0 && f(hi) > 0.0,
        "κ = {kappa} is beyond step-out"
    );
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 { hi = mid } else { lo = mid }
    }
    let phi = 0.5 * (lo + hi);
    (theta_m(phi), phi)
}

fn problem(frequency: f64, cone_deg: f64) -> Problem {
    let toml = format!(
        r#"units = "si"
[fluid]
viscosity = {MU}
[body]
shape = "sphere"
diameter = {d}
[magnet]
moment = [{M}, 0.0, 0.0]
[field]
kind = "rotating"
strength = {B}
frequency = {frequency}
axis = [0.0, 0.0, 1.0]
cone_angle = {cone_deg}
"#,
        d = 2.0 * A
    );
    let c = Config::from_toml(&toml, "test").unwrap();
    Problem::from_config(&c, None).unwrap()
}

/// Azimuth of `v` about `ẑ`.
fn azimuth(v: &Vector3<f64>) -> f64 {
    v.y.atan2(v.x)
}

#[test]
fn a_magnetic_sphere_follows_a_conical_field_at_its_exact_lag_and_cone() {
    let zeta = 8.0 * PI * MU * A.powi(3);
    let rate = M * B / zeta; // 1/s: the alignment rate, and ω at κ = 1
    for (spec, tol) in [(ModelSpec::Rft, 1e-10), (ModelSpec::Bem, 3e-4)] {
        for (cone_deg, kappa) in [(60.0f64, 0.4), (30.0, 0.3), (90.0, 0.5)] {
            let cone = cone_deg.to_radians();
            let omega = kappa * rate;
            let p = problem(omega / (2.0 * PI), cone_deg);
            let model = p.model(spec).unwrap();
            // The transient decays at a rate of order m B / ζ (the planar
            // case: ω_so cos φ); 60 of those leave ~e^-20 of it at κ ≤ 0.5.
            let tolerances = Tolerances {
                rtol: 1e-11,
                atol: 1e-14,
            };
            let tr = run_from_rest(model.as_ref(), &p, 60.0 / rate, 50, tolerances, 1e-6);
            let (theta_exact, phi_exact) = synchronous(kappa, cone);
            let end = tr.samples.last().unwrap();
            let m = end.orientation * Vector3::x();
            let field = p.loads.field.as_ref().unwrap().at(end.time);
            let theta = m.z.clamp(-1.0, 1.0).acos();
            let mut lag = azimuth(&field) - azimuth(&m);
            lag -= 2.0 * PI * (lag / (2.0 * PI)).round();
            let spin = end.angular_velocity_lab;
            let spin_exact = (Vector3::z() - m * theta.cos()) * omega;
            // RFT's sphere is Stokes's ζ exactly: the state to the
            // integrator's tolerance (rtol 1e-11; measured ≤ 4.5e-12 rad; bar
            // 1e-10). The boundary integral's ζ at the default mesh is
            // 2.0e-4 low (the refinement study: ≤ 2.9e-4), a relative error
            // of κ that moves φ by (∂φ/∂ln κ) δ ≤ 0.6 δ at these three
            // states (the planar one: tan φ = 0.58) — measured 1.1e-4 rad
            // at most; bar 3e-4 rad.
            assert!(
                (theta - theta_exact).abs() < tol && (lag - phi_exact).abs() < tol,
                "{spec:?} cone {cone_deg}°, κ {kappa}: θ_m {theta} vs {theta_exact}, φ {lag} vs {phi_exact}"
            );
            assert!(
                (spin - spin_exact).norm() < 10.0 * tol * omega,
                "{spec:?} cone {cone_deg}°: Ω {spin:?} vs {spin_exact:?}"
            );
            if cone_deg == 90.0 {
                // Adler's planar limit, by the formula itself.
                assert!((phi_exact - kappa.asin()).abs() < 1e-12);
            }
        }
    }
}
