//! Shared helpers of the integration tests.
#![allow(dead_code)]

use heliswim::io::presets;
use heliswim::problem::Problem;

/// Validated problem of a preset.
pub fn preset_problem(name: &str) -> Problem {
    presets::get(name).unwrap().config.problem().unwrap()
}

/// Relative difference `|a − b| / max(|b|, floor)`.
pub fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}
