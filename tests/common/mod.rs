//! Shared helpers of the integration tests.
#![allow(dead_code)]

use heliswim::config::presets;
use heliswim::problem::Problem;

/// Validated problem of a preset.
pub fn preset_problem(name: &str) -> Problem {
    Problem::from_config(&presets::get(name).unwrap().config, None).unwrap()
}

/// Relative difference `|a − b| / max(|b|, floor)`.
pub fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}

/// The force-free state of `p`'s boundary-integral model at tail phase 0.
pub fn bem_state_at_phase_0(p: &Problem) -> heliswim::swim::SwimState {
    use heliswim::hydro::Hydrodynamics;
    let m = p.bem_model().unwrap();
    let r = m
        .resistance(&heliswim::hydro::Configuration::at_phase(0.0))
        .unwrap();
    heliswim::swim::solve(&r, &p.actuation, &p.dofs).unwrap()
}
pub mod cli;
pub mod loads;
