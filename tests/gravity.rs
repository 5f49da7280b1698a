//! Gravity and buoyancy against exact results: a sphere sinking at
//! Stokes's velocity in every model, a bottom-heavy sphere righting itself
//! as the restoring-torque law predicts.

use crate::common;

use common::loads::*;
use heliswim::hydro::Configuration;
use heliswim::kinematics::Tolerances;
use heliswim::problem::ModelSpec;
use heliswim::swim::solve_loaded;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Stokes (1851): a sphere sinks at `U = (ρ_s − ρ_f) g V / (6π μ a)`.
#[test]
fn a_sphere_sinks_at_stokes_velocity_in_every_model() {
    let (a, rho_s) = (1e-6, 2650.0);
    let p = problem(&sinking_sphere(a, rho_s));
    let v = 4.0 / 3.0 * PI * a.powi(3);
    let exact = -(rho_s - 1000.0) * 9.81 * v / (6.0 * PI * MU * a);
    let c0 = Configuration::at_phase(0.0);
    let loads = p.loads.at(0.0, &c0);
    // RFT's sphere block is Stokes's drag itself: agreement to round-off.
    let rft = p.model(ModelSpec::Rft).unwrap();
    let s = solve_loaded(&rft.resistance(&c0).unwrap(), &p.actuation, &p.dofs, &loads).unwrap();
    assert!(
        ((s.velocity.z - exact) / exact).abs() < 1e-12,
        "{} vs {exact}",
        s.velocity.z
    );
    assert!(s.velocity.xy().norm() < 1e-12 * exact.abs());
    assert!(s.angular_velocity.norm() < 1e-9, "{}", s.angular_velocity);
    // The boundary integral at the default mesh (320 panels): the sphere's
    // translation resistance is 1.6e-8 from Stokes's there (measured), its
    // rotation's 2.3e-4 (the error-bar zoo's sphere row); 1e-6 for the
    // sinking speed leaves room for quadrature changes.
    let bem = p.model(ModelSpec::Bem).unwrap();
    let s = solve_loaded(&bem.resistance(&c0).unwrap(), &p.actuation, &p.dofs, &loads).unwrap();
    let e = ((s.velocity.z - exact) / exact).abs();
    assert!(
        e < 1e-6,
        "boundary integral {} vs {exact}: {e:.2e}",
        s.velocity.z
    );
    // Integrated in time: z(t) = U t, the orientation unchanged.
    let tolerances = Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
    };
    let tr = run_from_rest(rft.as_ref(), &p, 10.0, 10, tolerances, a);
    let end = tr.samples.last().unwrap();
    assert!(((end.position.z - exact * 10.0) / (exact * 10.0)).abs() < 1e-10);
}

/// A bottom-heavy sphere (centre of mass `h` behind its centre along its
/// axis) tilted by θ₀ from upright rights itself: the weight's torque
/// `ρ_s V g h sin θ` against the rotational resistance `8π μ a³` (no
/// translation–rotation coupling for a sphere, and buoyancy acts at the
/// centre) gives `tan(θ/2) = tan(θ₀/2) e^{−t/τ}`, `τ = 8π μ a³/(ρ_s V g h)`.
/// Gravity is tilted instead of the sphere (the start is upright in the lab).
#[test]
fn a_bottom_heavy_sphere_rights_itself_as_the_restoring_torque_predicts() {
    let (a, rho, h, g, theta0): (f64, f64, f64, f64, f64) = (1e-6, 1100.0, 1e-7, 9.81, 1.0);
    let toml = format!(
        r#"units = "si"
[fluid]
viscosity = {MU}
density = 1000.0
[body]
shape = "sphere"
diameter = {d}
density = {rho}
centre_of_mass_offset = [{off}, 0.0, 0.0]
[gravity]
acceleration = [{gx}, {gy}, 0.0]
"#,
        d = 2.0 * a,
        off = -h,
        gx = -g * theta0.cos(),
        gy = -g * theta0.sin()
    );
    let p = problem(&toml);
    let v = 4.0 / 3.0 * PI * a.powi(3);
    let tau = 8.0 * PI * MU * a.powi(3) / (rho * v * g * h);
    let tr = run(&p, 4.0 * tau, 40);
    // "Up" is against gravity: the body axis turns toward −g.
    let up = Vector3::new(theta0.cos(), theta0.sin(), 0.0);
    for s in &tr.samples {
        let theta = (s.orientation * Vector3::x())
            .dot(&up)
            .clamp(-1.0, 1.0)
            .acos();
        let exact = 2.0 * ((0.5 * theta0).tan() * (-s.time / tau).exp()).atan();
        // DP5(4) at rtol 1e-12 on a closed-form resistance: 1e-8 rad.
        assert!(
            (theta - exact).abs() < 1e-8,
            "t = {:.3e}: {theta} vs {exact}",
            s.time
        );
    }
}
