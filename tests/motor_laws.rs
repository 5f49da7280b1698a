//! The motor laws against the fixed-rate solve: a fixed torque, and the
//! operating point on a torque–speed curve.

use crate::common;

use heliswim::hydro::{Configuration, Hydrodynamics};
use heliswim::swim::{Actuation, ActuationFrame, MotorLaw, TorqueSpeed, solve};

/// The motor laws against the fixed-rate solve of the paper's base case.
#[test]
fn a_fixed_torque_reproduces_the_fixed_rate_state() {
    let p = common::preset_problem("base-case");
    let m = p.rft_model().unwrap();
    let r = m.resistance(&Configuration::at_phase(0.7)).unwrap();
    for frame in [ActuationFrame::Body, ActuationFrame::Lab] {
        let rate = solve(&r, &Actuation::rate(p.actuation.omega, frame), &p.dofs).unwrap();
        let act = Actuation {
            law: MotorLaw::Torque(rate.motor_torque),
            ..Actuation::rate(0.0, ActuationFrame::Body)
        };
        let torque = solve(&r, &act, &p.dofs).unwrap();
        let scale = rate.velocity.norm();
        // The same linear system solved in another arrangement: round-off.
        assert!((torque.velocity - rate.velocity).norm() < 1e-10 * scale);
        assert!(
            (torque.angular_velocity - rate.angular_velocity).norm()
                < 1e-10 * rate.angular_velocity.norm()
        );
        assert!(((torque.motor_rate - rate.motor_rate) / rate.motor_rate).abs() < 1e-10);
    }
}

/// On a torque–speed curve the operating point is where the curve meets
/// the swimmer's load line: checked against bisection on fixed-rate solves
/// (the motor torque a fixed rate needs, against the curve at that rate).
#[test]
fn a_torque_speed_curve_operates_where_it_meets_the_load_line() {
    let p = common::preset_problem("base-case");
    let m = p.rft_model().unwrap();
    let r = m.resistance(&Configuration::at_phase(0.3)).unwrap();
    let load = |w: f64| {
        solve(&r, &Actuation::rate(w, ActuationFrame::Body), &p.dofs)
            .unwrap()
            .motor_torque
    };
    // A bacterial-motor-like curve: flat to a knee, then falling to zero.
    let t0 = load(p.actuation.omega);
    let curve = TorqueSpeed::new(
        "test",
        &[
            (0.0, 1.2 * t0),
            (0.5 * p.actuation.omega, 1.15 * t0),
            (1.5 * p.actuation.omega, 0.0),
        ],
    )
    .unwrap();
    let act = Actuation {
        law: MotorLaw::Curve(curve),
        ..Actuation::rate(0.0, ActuationFrame::Body)
    };
    let s = solve(&r, &act, &p.dofs).unwrap();
    // Bisection of load(w) − curve(w), which changes sign on [0, 1.5 ω].
    let (mut lo, mut hi) = (1e-9 * p.actuation.omega, 1.5 * p.actuation.omega);
    let g = |w: f64| load(w) - curve.torque(w);
    assert!(g(lo) * g(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) * g(lo) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let w = 0.5 * (lo + hi);
    assert!(
        ((s.motor_rate - w) / w).abs() < 1e-10,
        "{} vs {w}",
        s.motor_rate
    );
    assert!(((s.motor_torque - curve.torque(w)) / s.motor_torque).abs() < 1e-9);
}
