//! Reproduce Table III of the paper: RFT forward speed and body rotation of
//! the three species under both actuation conventions, and the calibrated
//! corrections `Υ_T,x`, `Υ_R,x`.
//!
//! Run: `cargo run --release --example table3`

use heliswim::analysis::{Observation, calibrate, period_average};
use heliswim::config::presets;
use heliswim::problem::Problem;
use heliswim::swim::{Actuation, ActuationFrame};
use std::f64::consts::PI;

fn main() -> heliswim::Result<()> {
    println!(
        "| species | frame | U_x [µm/s] | Ω_x [Hz] | paper RFT U, Ω | observed U, Ω | Υ_T,x (paper) | Υ_R,x (paper) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for name in ["v-alginolyticus", "c-crescentus", "e-coli-minicell"] {
        let preset = presets::get(name)?;
        let t3 = preset.table3.expect("species presets carry Table III");
        let problem = Problem::from_config(&preset.config, None)?;
        let model = problem.rft_model()?;
        for frame in [ActuationFrame::Lab, ActuationFrame::Body] {
            let act = Actuation {
                frame,
                ..problem.actuation
            };
            let avg = period_average(&model, &act, &problem.dofs, 64)?;
            let obs = Observation {
                speed: t3.observed_speed,
                rotation_hz: t3.observed_rotation_hz,
            };
            let cal = calibrate(
                &problem.swimmer,
                problem.viscosity,
                &problem.rft,
                &act,
                &problem.dofs,
                obs,
                1e-10,
            );
            let (ut, ur) = match cal {
                Ok(c) => (
                    format!("{:.3}", c.upsilon_t_x),
                    format!("{:.3}", c.upsilon_r_x),
                ),
                Err(_) => ("no positive solution".to_string(), "—".to_string()),
            };
            println!(
                "| {name} | {} | {:.2} | {:.2} | {:.0}, {} | {:.0}, {} | {ut} ({}) | {ur} ({}) |",
                format!("{frame:?}").to_lowercase(),
                avg.velocity.x.abs() * 1e6,
                avg.angular_velocity.x.abs() / (2.0 * PI),
                t3.rft_speed * 1e6,
                t3.rft_rotation_hz,
                t3.observed_speed * 1e6,
                t3.observed_rotation_hz,
                t3.upsilon_t_x,
                t3.upsilon_r_x
            );
        }
    }
    Ok(())
}
