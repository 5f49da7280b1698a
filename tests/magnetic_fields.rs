//! Magnets in uniform fields against exact results: a magnetic spheroid in
//! a rotating field (synchronous, step-out, slip; `heliswim step-out`),
//! alignment with a static field, a tail magnet, a magnetic sphere spun
//! beside a wall (Jeffery's resistance).

use crate::common;

use common::loads::*;
use heliswim::hydro::Configuration;
use heliswim::problem::ModelSpec;
use nalgebra::Vector3;
use std::f64::consts::PI;

#[test]
fn a_magnetic_spheroid_steps_out_at_mb_over_its_spin_resistance() {
    let w_so = 1e-15 * 1e-3 / spin_resistance();
    let f_so = w_so / (2.0 * PI);
    // Above step-out: one slip period from lag 0 (the field starts along
    // the moment, +y) returns the lag to 0; the body turned ω T − 2π.
    // DP5(4) at rtol 1e-12 over one slip cycle with RFT's closed-form body:
    // the mean spin to 1e-6 (measured 4e-14). The boundary integral's spin
    // resistance at the default mesh is ~2.3e-4 off (as the sphere's
    // rotation in the error-bar zoo); the mean spin ω − √(ω² − ω_so²)
    // amplifies it by ω_so² / (√(ω² − ω_so²) · mean) = 2.67 at 1.25 ω_so
    // (measured 6.2e-4) and 1.15 at 2 ω_so (3.5e-4): bar 1e-3.
    for (spec, tol) in [(ModelSpec::Rft, 1e-6), (ModelSpec::Bem, 1e-3)] {
        for ratio in [1.25, 2.0] {
            let f = ratio * f_so;
            let w = 2.0 * PI * f;
            let slip = (w * w - w_so * w_so).sqrt();
            let period = 2.0 * PI / slip;
            let p = problem(&spinning_spheroid(f));
            let tr = run_with(&p, spec, period, 400);
            let mean = turned_about_x(&tr) / period;
            let exact = w - slip;
            assert!(
                ((mean - exact) / exact).abs() < tol,
                "{spec:?}, f/f_so = {ratio}: mean spin {mean} vs {exact}"
            );
            // The axis stays along x (torques are along x only).
            let q = tr.samples.last().unwrap().orientation;
            assert!((q * Vector3::x() - Vector3::x()).norm() < 1e-9);
        }
    }
    // Below: Adler's lag settles at sin φ* = ω/ω_so, relaxing at the rate
    // ω_so cos φ* = ω_so √(1 − (ω/ω_so)²); after 40 relaxation times the
    // transient is ~e^-40 and the body turns with the field.
    let f = 0.6 * f_so;
    let w = 2.0 * PI * f;
    let p = problem(&spinning_spheroid(f));
    let relax = 1.0 / (w_so * (1.0 - 0.36f64).sqrt());
    let tr = run(&p, 40.0 * relax, 400);
    let end = tr.samples.last().unwrap();
    assert!(
        ((end.angular_velocity_lab.x - w) / w).abs() < 1e-8,
        "synchronous spin {} vs field {w}",
        end.angular_velocity_lab.x
    );
}

/// A spheroid with its moment along its axis aligns with a static field
/// in the plane of the two: `dθ/dt = −(m B / ζ_r) sin θ`, so
/// `tan(θ/2) = tan(θ₀/2) exp(−m B t / ζ_r)`, ζ_r the tumbling resistance.
#[test]
fn a_magnetic_spheroid_aligns_with_a_static_field() {
    let theta0: f64 = 2.0;
    let toml = format!(
        r#"units = "si"
[fluid]
viscosity = {MU}
[body]
shape = "spheroid"
length = 4e-6
diameter = 1e-6
[magnet]
moment = [1e-15, 0.0, 0.0]
[field]
kind = "static"
strength = 1e-3
direction = [{c}, {s}, 0.0]
"#,
        c = theta0.cos(),
        s = theta0.sin()
    );
    let p = problem(&toml);
    let b = heliswim::geometry::Body::spheroid(4e-6, 1e-6).unwrap();
    let zeta = heliswim::hydro::body::body_resistance(&b, MU)
        .unwrap()
        .rotation
        .z;
    let rate = 1e-15 * 1e-3 / zeta;
    let tr = run(&p, 5.0 / rate, 50);
    for s in &tr.samples {
        let axis = s.orientation * Vector3::x();
        let field = Vector3::new(theta0.cos(), theta0.sin(), 0.0);
        let theta = axis.dot(&field).clamp(-1.0, 1.0).acos();
        let exact = 2.0 * ((0.5 * theta0).tan() * (-rate * s.time).exp()).atan();
        assert!(
            (theta - exact).abs() < 1e-7,
            "t = {:.3e}: θ = {theta} vs {exact}",
            s.time
        );
        // The turn stays in the x-y plane.
        assert!(axis.z.abs() < 1e-10);
    }
}

/// `heliswim step-out` on the spheroid: the step-out frequency against
/// `m B / (2π ζ_x)` and the curve against Adler's mean spin.
#[test]
fn step_out_finds_the_spheroids_closed_form() {
    use heliswim::app::step_out::{StepOutRequest, step_out};
    let exact = 1e-15 * 1e-3 / spin_resistance() / (2.0 * PI);
    let input = loaded(&spinning_spheroid(1.0));
    // RFT's closed-form body: the bisection's bracket (default rtol 1e-6)
    // holds the exact value, so the midpoint is within 5e-7 of it.
    let r = step_out(&input, &StepOutRequest::default(), &heliswim::app::Silent).unwrap();
    let e = (r.step_out_frequency - exact).abs() / exact;
    assert!(
        e < 1e-6,
        "step-out {} vs {exact}: {e:.2e}",
        r.step_out_frequency
    );
    assert!((r.estimate - exact).abs() < 1e-12 * exact);
    for c in &r.curve {
        let f = c.frequency;
        let adler = if f < exact {
            f
        } else {
            f - (f * f - exact * exact).sqrt()
        };
        assert_eq!(c.synchronous, f < exact, "at f = {f}");
        // Synchronous: the moment turns with the field exactly. Slipping: a
        // mean over whole slip cycles whose ends are interpolated linearly
        // between samples 1/32 period apart (the crossing time's error is
        // second order in the sample spacing): 1e-4.
        let tol = if c.synchronous { 1e-9 } else { 1e-4 };
        assert!(
            ((c.rotation_hz - adler) / adler).abs() < tol,
            "f = {f}: spin {} vs {adler}",
            c.rotation_hz
        );
        // A spheroid neither translates nor tilts.
        assert!(c.speed.abs() < 1e-12 && c.wobble_angle.abs() < 1e-6);
    }
    // The boundary integral: its spin resistance is ~2.3e-4 off at the
    // default mesh (as the sphere's rotation in the error-bar zoo): 1e-3.
    let req = StepOutRequest {
        model: "bem".into(),
        points: 2,
        ..Default::default()
    };
    let b = step_out(&input, &req, &heliswim::app::Silent).unwrap();
    let e = (b.step_out_frequency - exact).abs() / exact;
    assert!(
        e < 1e-3,
        "boundary integral step-out {} vs {exact}: {e:.2e}",
        b.step_out_frequency
    );
}

/// A magnet on the tail of a rigid (magnetic) swimmer acts as the same
/// moment on the body: the tail's phase stays 0, so `m_tail` turned by it
/// is `m_body`, and the two runs agree to round-off; on a motor swimmer the
/// tail's magnet turns with the tail phase, so the two differ.
#[test]
fn a_tail_magnet_turns_with_the_tail() {
    let body = abf(false);
    let tail = body.replace(
        "moment = [0.0, 1.0, 0.0]",
        "moment = [0.0, 1.0, 0.0]\npart = \"tail\"",
    );
    let (pb, pt) = (problem(&body), problem(&tail));
    let (rb, rt) = (run(&pb, 30.0, 30), run(&pt, 30.0, 30));
    for (a, b) in rb.samples.iter().zip(&rt.samples) {
        assert!((a.position - b.position).norm() < 1e-12);
        assert!(a.orientation.angle_to(&b.orientation) < 1e-12);
    }
    // The same moment on a motor swimmer's body and tail: the loads differ
    // once the tail has turned.
    let motor = |s: &str| s.replace("kind = \"magnetic\"", "kind = \"motor\"\nfrequency = 1.0");
    let (mb, mt) = (problem(&motor(&body)), problem(&motor(&tail)));
    let c = Configuration::at_phase(0.5 * PI);
    let (lb, lt) = (mb.loads.at(0.0, &c), mt.loads.at(0.0, &c));
    // B(0) is along lab y (e₁ of the x axis); m = ŷ on the body gives no
    // torque, on the tail turned by π/2 it is ẑ, torque ẑ × 10 ŷ = −10 x̂.
    assert!(lb.total().norm() < 1e-12);
    assert!(
        (lt.tail[3] + 10.0).abs() < 1e-12 && lt.body.norm() == 0.0,
        "{lt:?}"
    );
}

/// `bem --time-stepping` balances loads above a wall: a magnetic sphere
/// (a = 1, μ = 1) at h = 2a spun about the wall normal by a field rotating
/// at `ω = 2 ω_so/√3`, `ω_so = m B / ζ`, ζ Jeffery's (1915) exact spin
/// resistance near the wall. Its slip period is then exactly two field
/// periods, so from lag 0 the mean spin over two periods is
/// `ω − √(ω² − ω_so²) = ω/2`. The boundary integral's spin resistance at
/// the default mesh is 2.0e-4 below Jeffery's (measured with `heliswim
/// resistance`), amplified 3× here (d ln spin / d ln ζ = 4 ω_so²/ω²); the
/// time stepping's default tolerance and its interpolated samples add the
/// rest: measured 1.3e-3, bar 2e-3.
#[test]
fn a_magnetic_sphere_slips_beside_a_wall_at_jefferys_resistance() {
    let zeta = heliswim::hydro::exact::sphere_wall(2.0).unwrap().spin;
    let w_so = 1.0 / zeta;
    let w = 2.0 * w_so / 3f64.sqrt();
    let f = w / (2.0 * PI);
    let dir = std::env::temp_dir().join(format!("heliswim-wallspin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = dir.join("c.toml");
    std::fs::write(
        &cfg,
        format!(
            r#"units = "dimensionless"
[fluid]
viscosity = 1.0
[body]
shape = "sphere"
diameter = 2.0
[magnet]
moment = [1.0, 0.0, 0.0]
[field]
kind = "rotating"
strength = 1.0
frequency = {f}
axis = [0.0, 0.0, 1.0]
[wall]
normal = [0.0, 0.0, 1.0]
distance = 2.0
"#
        ),
    )
    .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args([
            "bem",
            "--config",
            cfg.to_str().unwrap(),
            "--time-stepping",
            "--periods",
            "2",
            "--json",
        ])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let spin = v["mean_angular_velocity"][2].as_f64().unwrap();
    let e = (spin / (0.5 * w) - 1.0).abs();
    assert!(e < 2e-3, "mean spin {spin} vs ω/2 = {}: {e:.2e}", 0.5 * w);
    let _ = std::fs::remove_dir_all(&dir);
}
