//! The wall table and the long-time fate above a wall: `heliswim
//! wall-table build | merge | validate` and `heliswim wall-orbit`.

use crate::convert::{loaded, report};
use crate::errors::to_py;
use crate::run::compute;
use heliswim::app;
use pyo3::prelude::*;

fn table_settings(
    heights: usize,
    top: Option<f64>,
    pitch_max: f64,
    pitches: usize,
    rolls: usize,
    held_out: usize,
    seed: u64,
) -> heliswim::analysis::wall_table::TableSettings {
    heliswim::analysis::wall_table::TableSettings {
        heights,
        top,
        pitch_max,
        pitches,
        rolls,
        held_out,
        seed,
    }
}

/// Build a wall table (the dict of `heliswim wall-table build --json`).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    out = None,
    shard = None,
    heights = app::wall_table::BuildRequest::default().settings.heights,
    top = app::wall_table::BuildRequest::default().settings.top,
    pitch_max = app::wall_table::BuildRequest::default().settings.pitch_max,
    pitches = app::wall_table::BuildRequest::default().settings.pitches,
    rolls = app::wall_table::BuildRequest::default().settings.rolls,
    held_out = app::wall_table::BuildRequest::default().settings.held_out,
    seed = app::wall_table::BuildRequest::default().settings.seed,
    dry_run = app::wall_table::BuildRequest::default().dry_run,
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn wall_table(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    out: Option<std::path::PathBuf>,
    shard: Option<String>,
    heights: usize,
    top: Option<f64>,
    pitch_max: f64,
    pitches: usize,
    rolls: usize,
    held_out: usize,
    seed: u64,
    dry_run: bool,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::wall_table::BuildRequest {
        settings: table_settings(heights, top, pitch_max, pitches, rolls, held_out, seed),
        out: out.unwrap_or_default(),
        shard: shard
            .as_deref()
            .map(heliswim::analysis::sweep::Shard::parse)
            .transpose()
            .map_err(to_py)?,
        dry_run,
    };
    let r = compute(py, |p| app::wall_table::build(&l, &req, p))?;
    report(py, &r)
}

/// The long-time fate above a wall (the dict of `heliswim wall-orbit --json`).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    table = None,
    max_periods = app::wall_orbit::OrbitRequest::default().max_periods,
    samples_per_period = app::wall_orbit::OrbitRequest::default().samples_per_period,
    rtol = app::wall_orbit::OrbitRequest::default().rtol,
    settle = app::wall_orbit::OrbitRequest::default().settle,
    plot = None,
    out = None,
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn wall_orbit(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    table: Option<std::path::PathBuf>,
    max_periods: usize,
    samples_per_period: usize,
    rtol: f64,
    settle: f64,
    plot: Option<std::path::PathBuf>,
    out: Option<std::path::PathBuf>,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::wall_orbit::OrbitRequest {
        table,
        max_periods,
        samples_per_period,
        rtol,
        settle,
        plot,
        out,
    };
    let r = compute(py, |p| app::wall_orbit::wall_orbit(&l, &req, p))?;
    report(py, &r)
}

/// Merge the parts of a sharded wall-table build (`heliswim wall-table merge`).
#[pyfunction]
pub(crate) fn wall_table_merge(
    py: Python<'_>,
    parts: Vec<std::path::PathBuf>,
    out: std::path::PathBuf,
) -> PyResult<Py<PyAny>> {
    let r = compute(py, |p| app::wall_table::merge(&parts, &out, p))?;
    report(py, &r)
}

/// The table model against direct time stepping (`heliswim wall-table validate --json`).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    table,
    periods = app::wall_table::ValidateRequest::default().periods,
    rtol = app::wall_table::ValidateRequest::default().rtol,
))]
pub(crate) fn wall_table_validate(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    table: std::path::PathBuf,
    periods: usize,
    rtol: f64,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::wall_table::ValidateRequest {
        table,
        periods,
        rtol,
        ..Default::default()
    };
    let r = compute(py, |p| app::wall_table::validate(&l, &req, p))?;
    report(py, &r)
}
