//! Shared helpers of the integration tests.
#![allow(dead_code)]

use heliswim::config::presets;
use heliswim::problem::Problem;

/// Validated problem of a preset.
pub fn preset_problem(name: &str) -> Problem {
    Problem::from_config(&presets::get(name).unwrap().config, None).unwrap()
}

/// `heliswim hi --preset base-case` (not quick: refined, free space, ramps
/// and the joint table; ~17 s on 2 cores), computed once per test process
/// for the slow tests that check parts of it (`bem::hi_coefficients_…`,
/// `joint::the_joint_table_…`).
pub fn base_case_hi() -> &'static heliswim::app::hi::HiReport {
    static R: std::sync::OnceLock<heliswim::app::hi::HiReport> = std::sync::OnceLock::new();
    R.get_or_init(|| {
        use heliswim::app::{self, Overrides, Silent, Source};
        let l = app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap();
        let req = app::hi::HiRequest {
            quick: false,
            ..Default::default()
        };
        app::hi::hi(&l, &req, &Silent).unwrap()
    })
}

/// The error zoo's quick rows (`validate --error-bars --quick`, ~9 s),
/// computed once per test process for the tests that check them
/// (`error_bars::the_zoo_estimates_…`, and the close gaps' wall-normal rows
/// in `wall::a_sphere_close_to_a_wall_…`).
pub fn quick_zoo() -> &'static heliswim::app::error_zoo::ZooReport {
    static Z: std::sync::OnceLock<heliswim::app::error_zoo::ZooReport> = std::sync::OnceLock::new();
    Z.get_or_init(|| {
        heliswim::app::error_zoo::error_zoo(
            heliswim::app::error_zoo::ZooRows::Quick,
            &heliswim::app::Silent,
        )
        .unwrap()
    })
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
