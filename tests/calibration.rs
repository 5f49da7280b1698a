//! Calibration of Υ_T,x and Υ_R,x against Table III observations.

use crate::common;

use heliswim::analysis::{Observation, calibrate, period_average};
use heliswim::config::presets;
use heliswim::hydro::rft::RftModel;
use heliswim::problem::Problem;
use heliswim::swim::{Actuation, ActuationFrame};
use std::f64::consts::PI;

#[test]
fn calibration_reproduces_observations() {
    for name in ["v-alginolyticus", "c-crescentus", "e-coli-minicell"] {
        let pr = presets::get(name).unwrap();
        let t3 = pr.table3.unwrap();
        let p = Problem::from_config(&pr.config, None).unwrap();
        let c = calibrate(
            &p.swimmer,
            p.viscosity,
            &p.rft,
            &p.actuation,
            &p.dofs,
            Observation {
                speed: t3.observed_speed,
                rotation_hz: t3.observed_rotation_hz,
            },
            1e-10,
        )
        .unwrap();
        assert!(c.residual < 1e-10);
        assert!(c.iterations > 0 && c.iterations < 30);
        // Independent check: rebuild the model with the factors and average again.
        let mut o = p.rft;
        o.upsilon_t[0] = c.upsilon_t_x;
        o.upsilon_r[0] = c.upsilon_r_x;
        let m = RftModel::new(&p.swimmer, p.viscosity, o).unwrap();
        let a = period_average(&m, &p.actuation, &p.dofs, 64).unwrap();
        let speed = a.velocity.x.abs();
        let rot = a.angular_velocity.x.abs() / (2.0 * PI);
        // The paper's bar is 0.1 %; the solver converges far below it.
        assert!(
            common::rel(speed, t3.observed_speed, 0.0) < 1e-8,
            "{name}: {speed}"
        );
        assert!(
            common::rel(rot, t3.observed_rotation_hz, 0.0) < 1e-8,
            "{name}: {rot}"
        );
        // A slower observed swimmer than RFT predicts needs more body drag.
        assert!(c.upsilon_t_x > 1.0, "{name}");
    }
}

#[test]
fn identity_when_observation_is_the_model_itself() {
    let p = common::preset_problem("c-crescentus");
    let a = period_average(&p.rft_model().unwrap(), &p.actuation, &p.dofs, 64).unwrap();
    let c = calibrate(
        &p.swimmer,
        p.viscosity,
        &p.rft,
        &p.actuation,
        &p.dofs,
        Observation {
            speed: a.velocity.x.abs(),
            rotation_hz: a.angular_velocity.x.abs() / (2.0 * PI),
        },
        1e-12,
    )
    .unwrap();
    assert!((c.upsilon_t_x - 1.0).abs() < 1e-9 && (c.upsilon_r_x - 1.0).abs() < 1e-9);
    assert_eq!(c.iterations, 0);
}

#[test]
fn impossible_observation_is_a_clear_error() {
    // E. coli minicell with the motor rate prescribed relative to the body:
    // no positive factors reach 14 µm/s together with 31 Hz.
    let pr = presets::get("e-coli-minicell").unwrap();
    let t3 = pr.table3.unwrap();
    let p = Problem::from_config(&pr.config, None).unwrap();
    let act = Actuation {
        frame: ActuationFrame::Body,
        ..p.actuation
    };
    let e = calibrate(
        &p.swimmer,
        p.viscosity,
        &p.rft,
        &act,
        &p.dofs,
        Observation {
            speed: t3.observed_speed,
            rotation_hz: t3.observed_rotation_hz,
        },
        1e-10,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no positive correction factors"), "{e}");
    // A speed far beyond anything the tail can produce.
    let e = calibrate(
        &p.swimmer,
        p.viscosity,
        &p.rft,
        &p.actuation,
        &p.dofs,
        Observation {
            speed: 1.0,
            rotation_hz: 31.0,
        },
        1e-10,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no positive correction factors"), "{e}");
    let e = calibrate(
        &p.swimmer,
        p.viscosity,
        &p.rft,
        &p.actuation,
        &p.dofs,
        Observation {
            speed: -1.0,
            rotation_hz: 31.0,
        },
        1e-10,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("observed-speed"), "{e}");
}
