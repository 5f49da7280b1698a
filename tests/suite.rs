//! The integration tests, one binary: one link and one clippy pass for all
//! of them (40 binaries took ~50 s of CI's build, each linking the whole
//! library). Each file is still its own module and runs alone with
//! `cargo test --test suite <file>::` (e.g. `cargo test --release --test
//! suite bem::`). `tests/plan.rs` stays a binary of its own: it sets the
//! process-wide memory limit and measures the peak memory of its children.

mod common;

#[path = "app.rs"]
mod app;
#[path = "bem.rs"]
mod bem;
#[path = "brownian.rs"]
mod brownian;
#[path = "brownian_wall.rs"]
mod brownian_wall;
#[path = "calibration.rs"]
mod calibration;
#[path = "cli.rs"]
mod cli;
#[path = "conical_field.rs"]
mod conical_field;
#[path = "control.rs"]
mod control;
#[path = "crashes.rs"]
mod crashes;
#[path = "error_bars.rs"]
mod error_bars;
#[path = "external_inputs.rs"]
mod external_inputs;
#[path = "flow.rs"]
mod flow;
#[path = "fuzz.rs"]
mod fuzz;
#[path = "gravity.rs"]
mod gravity;
#[path = "hi_prediction.rs"]
mod hi_prediction;
#[path = "hi_study.rs"]
mod hi_study;
#[path = "joint.rs"]
mod joint;
#[path = "magnetic_fields.rs"]
mod magnetic_fields;
#[path = "motor_laws.rs"]
mod motor_laws;
#[path = "new_user.rs"]
mod new_user;
#[path = "optimal_body.rs"]
mod optimal_body;
#[path = "optimize_tail.rs"]
mod optimize_tail;
#[path = "paper_fast.rs"]
mod paper_fast;
#[path = "presets.rs"]
mod presets;
#[path = "profile.rs"]
mod profile;
#[path = "resistance.rs"]
mod resistance;
#[path = "revolution.rs"]
mod revolution;
#[path = "schema.rs"]
mod schema;
#[path = "steering.rs"]
mod steering;
#[path = "stepping.rs"]
mod stepping;
#[path = "surrogate.rs"]
mod surrogate;
#[path = "sweep.rs"]
mod sweep;
#[path = "swimming.rs"]
mod swimming;
#[path = "table3.rs"]
mod table3;
#[path = "trajectory.rs"]
mod trajectory;
#[path = "wall.rs"]
mod wall;
#[path = "wall_orbit.rs"]
mod wall_orbit;
#[path = "wall_table.rs"]
mod wall_table;
