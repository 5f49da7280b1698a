//! Python bindings of heliswim. This crate only converts: Python dicts and
//! numbers into heliswim's configs and request structs (whose `Default`s
//! are the keyword arguments' defaults), heliswim's reports into dicts by
//! their serde form (pythonize: the keys and values of the CLI's `--json`)
//! with every vector and matrix a float64 numpy array. Every number comes
//! from `heliswim::app`.
//!
//! Long calls release the GIL (`Python::detach`) and check for Ctrl-C
//! between solves, each call with its own stop flag; a Rust panic becomes a
//! `RuntimeError`, never an abort.

mod control;
mod convert;
mod errors;
mod magnetic;
mod model;
mod run;
mod sweep;
mod wall_table;

use convert::{config_of, loaded, overrides, plain, report};
use errors::{input_err, to_py};
use heliswim::app;
use heliswim::config::Config;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use run::compute;

/// As the CLI: large matrices on huge pages (`heliswim::alloc`); the
/// extension's own allocations only (Python's are its own).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

/// Names of the presets, as `heliswim presets list`.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    app::presets::list().iter().map(|p| p.name).collect()
}

/// Threads heliswim's parallel work uses when called from this thread: the
/// width of its thread pool (dense linear algebra follows it; a sweep's
/// cases run theirs on one thread each, without changing this).
#[pyfunction]
fn threads() -> usize {
    heliswim::parallel::dense_threads()
}

/// A preset as a config dict (the TOML schema).
#[pyfunction]
fn preset(py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
    let p = heliswim::config::presets::get(name).map_err(to_py)?;
    Ok(plain(py, &p.config)?.unbind())
}

/// Parse TOML text into a config dict (validated against the schema).
#[pyfunction]
fn loads(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    let c = Config::from_toml(text, "TOML text").map_err(to_py)?;
    Ok(plain(py, &c)?.unbind())
}

/// Read a TOML config file into a dict.
#[pyfunction]
fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Py<PyAny>> {
    let c = Config::from_file(&path).map_err(to_py)?;
    Ok(plain(py, &c)?.unbind())
}

/// A config dict as TOML text.
#[pyfunction]
fn dumps(cfg: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(config_of(cfg)?.to_toml())
}

/// Every command's option defaults `{command: {option: value}}`, from the
/// library's request structs (the CLI's `--help` shows the same).
#[pyfunction]
fn defaults(py: Python<'_>) -> PyResult<Py<PyAny>> {
    Ok(plain(py, &app::defaults())?.unbind())
}

/// Period-averaged RFT swimming (the dict of `heliswim rft --json`);
/// `frame`, `dofs`, `coefficients` override the config's as the CLI's
/// `--frame`, `--dofs`, `--coefficients` do.
#[pyfunction]
#[pyo3(signature = (cfg, phases = app::rft::RftRequest::default().phases, frame = None, dofs = None, coefficients = None))]
fn rft(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    phases: usize,
    frame: Option<&str>,
    dofs: Option<String>,
    coefficients: Option<&str>,
) -> PyResult<Py<PyAny>> {
    let l = convert::loaded_with(cfg, frame, dofs, coefficients)?;
    let req = app::rft::RftRequest { phases };
    let r = compute(py, |p| app::rft::rft(&l, &req, p))?;
    report(py, &r)
}

/// Boundary-integral period averages, or with `time_stepping` the swimmer
/// moved in time relative to free space, its channel or a plane wall (the
/// dict of `heliswim bem --json`).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    mesh = None,
    free_space = false,
    channel_diameter = None,
    time_stepping = false,
    periods = app::bem::BemRequest::default().periods,
    compare_free_space = app::bem::BemRequest::default().free_space_reference,
    solver = None,
    phases = app::bem::BemRequest::default().phases,
    rtol = app::bem::BemRequest::default().rtol,
    frame = None,
    dofs = None,
    tol = None,
    estimate_error = false,
))]
#[allow(clippy::too_many_arguments)]
fn bem(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    mesh: Option<f64>,
    free_space: bool,
    channel_diameter: Option<f64>,
    time_stepping: bool,
    periods: usize,
    compare_free_space: bool,
    solver: Option<&str>,
    phases: usize,
    rtol: f64,
    frame: Option<&str>,
    dofs: Option<String>,
    tol: Option<f64>,
    estimate_error: bool,
) -> PyResult<Py<PyAny>> {
    let l = convert::loaded_with(cfg, frame, dofs, None)?;
    let ctl = app::error_bars::ErrorControl {
        tol,
        estimate_error,
    };
    let req = app::bem::BemRequest {
        overrides: overrides(mesh, free_space, channel_diameter, solver)?,
        periods,
        phases,
        rtol,
        free_space_reference: compare_free_space,
        ..Default::default()
    };
    if time_stepping && ctl.goal().is_some() {
        return Err(to_py(heliswim::error::Error::input(
            if tol.is_some() {
                "tol"
            } else {
                "estimate_error"
            },
            "error bars are available on the period averages, not with time_stepping",
        )));
    }
    if time_stepping {
        let r = compute(py, |p| app::bem::bem_time_stepping(&l, &req, p))?;
        report(py, &r)
    } else if ctl.goal().is_some() {
        let r = compute(py, |p| app::error_bars::bem(&l, &req, &ctl, p))?;
        report(py, &r)
    } else {
        let r = compute(py, |p| app::bem::bem(&l, &req, p))?;
        report(py, &r)
    }
}

/// The fluid velocity at `points` (an `(n, 3)` float array, swimmer frame)
/// or on a plane around the swimmer at tail phase `phase` (the dict of
/// `heliswim flow --json`; `heliswim.flow` adds the grid's arrays).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    points = None,
    plane = None,
    extent = None,
    resolution = app::flow::FlowRequest::default().resolution,
    offset = app::flow::FlowRequest::default().offset,
    tail_rotating = app::flow::FlowRequest::default().tail_rotating,
    phase = app::flow::FlowRequest::default().phase,
    flow_frame = "lab",
    plot = None,
    vtk = None,
    mesh = None,
    free_space = false,
    solver = None,
    channel_diameter = None,
    tol = None,
    estimate_error = false,
))]
#[allow(clippy::too_many_arguments)]
fn flow_dict(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    points: Option<numpy::PyReadonlyArray2<'_, f64>>,
    plane: Option<&str>,
    extent: Option<Vec<f64>>,
    resolution: usize,
    offset: f64,
    tail_rotating: bool,
    phase: f64,
    flow_frame: &str,
    plot: Option<std::path::PathBuf>,
    vtk: Option<std::path::PathBuf>,
    mesh: Option<f64>,
    free_space: bool,
    solver: Option<&str>,
    channel_diameter: Option<f64>,
    tol: Option<f64>,
    estimate_error: bool,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let pts: Vec<[f64; 3]> = match &points {
        None => Vec::new(),
        Some(points) => {
            let a = points.as_array();
            if a.ncols() != 3 {
                return Err(input_err(
                    "points",
                    format!("expected an (n, 3) array, got {} columns", a.ncols()),
                ));
            }
            if a.nrows() > app::flow::MAX_GRID_POINTS {
                return Err(input_err(
                    "points",
                    format!(
                        "{} points exceed {} (the plane cap); split the array",
                        a.nrows(),
                        app::flow::MAX_GRID_POINTS
                    ),
                ));
            }
            a.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect()
        }
    };
    let plane = match plane {
        None => None,
        Some("xy") => Some(app::flow::Plane::Xy),
        Some("xz") => Some(app::flow::Plane::Xz),
        Some("yz") => Some(app::flow::Plane::Yz),
        Some(other) => {
            return Err(input_err(
                "plane",
                format!("`{other}`: expected xy, xz or yz"),
            ));
        }
    };
    let extent = match extent {
        None => None,
        Some(e) if e.len() == 4 => Some([e[0], e[1], e[2], e[3]]),
        Some(e) => {
            return Err(input_err(
                "extent",
                format!("expected [a0, a1, b0, b1], got {} values", e.len()),
            ));
        }
    };
    let flow_frame = match flow_frame {
        "lab" => app::flow::FlowFrame::Lab,
        "swimmer" => app::flow::FlowFrame::Swimmer,
        other => {
            return Err(input_err(
                "flow_frame",
                format!("`{other}`: expected lab or swimmer"),
            ));
        }
    };
    let req = app::flow::FlowRequest {
        points: pts,
        plane,
        extent,
        resolution,
        offset,
        tail_rotating,
        phase,
        flow_frame,
        overrides: overrides(mesh, free_space, channel_diameter, solver)?,
        plot,
        vtk,
    };
    let ctl = app::error_bars::ErrorControl {
        tol,
        estimate_error,
    };
    if ctl.goal().is_some() {
        let r = compute(py, |p| app::error_bars::flow(&l, &req, &ctl, p))?;
        return report(py, &r);
    }
    let r = compute(py, |p| app::flow::flow(&l, &req, p))?;
    report(py, &r)
}

/// The tail that swims farthest per motor turn or most efficiently for
/// the config's body (the dict of `heliswim optimize-tail --json`).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    objective = convert::name_of(&app::optimize_tail::OptimizeTailRequest::default().objective),
    model = app::optimize_tail::OptimizeTailRequest::default().model,
    vary = app::optimize_tail::OptimizeTailRequest::default().vary.iter().map(convert::name_of).collect::<Vec<String>>(),
    fix = convert::name_of(&app::optimize_tail::OptimizeTailRequest::default().fix),
    start = None,
    max_evaluations = app::optimize_tail::OptimizeTailRequest::default().max_evaluations,
    tolerance = app::optimize_tail::OptimizeTailRequest::default().tolerance,
    map_points = app::optimize_tail::OptimizeTailRequest::default().map_points,
    plot = None,
))]
#[allow(clippy::too_many_arguments)]
fn optimize_tail(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    objective: String,
    model: String,
    vary: Vec<String>,
    fix: String,
    start: Option<Vec<f64>>,
    max_evaluations: u64,
    tolerance: f64,
    map_points: usize,
    plot: Option<std::path::PathBuf>,
) -> PyResult<Py<PyAny>> {
    use app::optimize_tail as ot;
    let l = convert::loaded(cfg)?;
    let req = ot::OptimizeTailRequest {
        objective: convert::option_value("objective", &objective)?,
        model,
        vary: vary
            .iter()
            .map(|v| convert::option_value("vary", v))
            .collect::<PyResult<_>>()?,
        fix: convert::option_value("fix", &fix)?,
        start,
        max_evaluations,
        tolerance,
        map_points,
        plot,
    };
    let r = compute(py, |p| ot::optimize_tail(&l, &req, p))?;
    report(py, &r)
}

/// The least-drag body of fixed volume (the dict of `heliswim
/// optimize-body --json`, `profile` an `(n, 2)` array).
#[pyfunction]
#[pyo3(signature = (
    modes = app::optimize::OptimizeRequest::default().options.modes,
    nodes = app::optimize::OptimizeRequest::default().options.nodes,
    max_iterations = app::optimize::OptimizeRequest::default().options.max_iterations,
    plot = None,
    tolerance = app::optimize::OptimizeRequest::default().options.tolerance,
))]
fn optimize_body(
    py: Python<'_>,
    modes: usize,
    nodes: usize,
    max_iterations: u64,
    plot: Option<std::path::PathBuf>,
    tolerance: f64,
) -> PyResult<Py<PyAny>> {
    let req = app::optimize::OptimizeRequest {
        options: heliswim::analysis::optimal_body::OptimalBodyOptions {
            modes,
            nodes,
            max_iterations,
            tolerance,
        },
        plot,
    };
    let r = compute(py, |p| app::optimize::optimize_body(&req, p))?;
    report(py, &r)
}

/// Reproduce the paper into `out_dir` (the dict of `heliswim report --json`).
#[pyfunction(name = "report")]
#[pyo3(signature = (
    out_dir = app::paper::PaperRequest::default().out_dir,
    quick = app::paper::PaperRequest::default().quick,
))]
fn paper_report(py: Python<'_>, out_dir: std::path::PathBuf, quick: bool) -> PyResult<Py<PyAny>> {
    let req = app::paper::PaperRequest { out_dir, quick };
    let r = compute(py, |p| app::paper::report(&req, p))?;
    report(py, &r)
}

/// HI coefficients (the dict of `heliswim hi --json`).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    quick = app::hi::HiRequest::default().quick,
    samples = app::hi::HiRequest::default().samples,
    mesh = None,
    free_space = false,
    channel_diameter = None,
    solver = None,
    tol = None,
    estimate_error = false,
))]
#[allow(clippy::too_many_arguments)]
fn hi(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    quick: bool,
    samples: usize,
    mesh: Option<f64>,
    free_space: bool,
    channel_diameter: Option<f64>,
    solver: Option<&str>,
    tol: Option<f64>,
    estimate_error: bool,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::hi::HiRequest {
        overrides: overrides(mesh, free_space, channel_diameter, solver)?,
        samples,
        quick,
    };
    let ctl = app::error_bars::ErrorControl {
        tol,
        estimate_error,
    };
    if ctl.goal().is_some() {
        let r = compute(py, |p| app::error_bars::hi(&l, &req, &ctl, p))?;
        return report(py, &r);
    }
    let r = compute(py, |p| app::hi::hi(&l, &req, p))?;
    report(py, &r)
}

/// Calibrated Υ_T,x and Υ_R,x (the dict of `heliswim calibrate --json`).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    observed_speed = app::rft::CalibrateRequest::default().observed_speed,
    observed_rotation_hz = app::rft::CalibrateRequest::default().observed_rotation_hz,
    tol = app::rft::CalibrateRequest::default().tol,
))]
fn calibrate(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    observed_speed: Option<f64>,
    observed_rotation_hz: Option<f64>,
    tol: f64,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::rft::CalibrateRequest {
        observed_speed,
        observed_rotation_hz,
        tol,
    };
    let r = compute(py, |p| app::rft::calibrate(&l, &req, p))?;
    report(py, &r)
}

/// Resistance matrix of a part at tail phase `phase`: (12, 12) for
/// "swimmer", (6, 6) otherwise (the `matrix` of `heliswim resistance --json`).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    part = "swimmer",
    model = app::model::ResistanceRequest::default().model,
    phase = app::model::ResistanceRequest::default().phase,
    mesh = None,
    free_space = false,
    channel_diameter = None,
    solver = None,
    tol = None,
    estimate_error = false,
))]
#[allow(clippy::too_many_arguments)]
fn resistance<'py>(
    py: Python<'py>,
    cfg: &Bound<'py, PyAny>,
    part: &str,
    model: String,
    phase: f64,
    mesh: Option<f64>,
    free_space: bool,
    channel_diameter: Option<f64>,
    solver: Option<&str>,
    tol: Option<f64>,
    estimate_error: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let l = loaded(cfg)?;
    let req = app::model::ResistanceRequest {
        overrides: overrides(mesh, free_space, channel_diameter, solver)?,
        part: app::bem::Part::parse("part", part).map_err(to_py)?,
        model,
        phase,
    };
    let ctl = app::error_bars::ErrorControl {
        tol,
        estimate_error,
    };
    if ctl.goal().is_some() {
        if req.model != "bem" {
            return Err(to_py(heliswim::error::Error::input(
                if tol.is_some() {
                    "tol"
                } else {
                    "estimate_error"
                },
                "error bars are for the boundary integral (model=\"bem\")",
            )));
        }
        let r = compute(py, |p| {
            app::error_bars::resistance(&l, &req.overrides, req.part, req.phase, &ctl, p)
        })?;
        return Ok(report(py, &r)?.into_bound(py));
    }
    let r = compute(py, |p| app::model::resistance(&l, &req, p))?;
    let n = r.matrix.len();
    let data: Vec<f64> = r.matrix.iter().flatten().copied().collect();
    let a =
        Array2::from_shape_vec((n, n), data).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// A Brownian ensemble: the dict of `heliswim brownian --json` (arrays for
/// its vectors) with the samples `t` (n_t,), `position` (N, n_t, 3) and
/// `quaternion` (N, n_t, 4) (lab frame, scalar first).
#[pyfunction]
#[pyo3(signature = (
    cfg,
    part = app::brownian::BrownianRequest::default().part.name().to_string(),
    model = app::brownian::BrownianRequest::default().model,
    trajectories = app::brownian::BrownianRequest::default().trajectories,
    duration = None,
    dt = None,
    samples = app::brownian::BrownianRequest::default().samples,
    seed = None,
    mesh = None,
    out = None,
    plot = None,
))]
#[allow(clippy::too_many_arguments)]
fn brownian(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    part: String,
    model: String,
    trajectories: usize,
    duration: Option<f64>,
    dt: Option<f64>,
    samples: usize,
    seed: Option<u64>,
    mesh: Option<f64>,
    out: Option<std::path::PathBuf>,
    plot: Option<std::path::PathBuf>,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::brownian::BrownianRequest {
        part: app::brownian::BrownianPart::parse("part", &part).map_err(to_py)?,
        model,
        trajectories,
        duration,
        dt,
        samples,
        seed,
        mesh,
        out,
        plot,
    };
    let mut r = compute(py, |p| app::brownian::brownian(&l, &req, p))?;
    let d = report(py, &r)?;
    let e = std::mem::take(&mut r.ensemble.position);
    let q = std::mem::take(&mut r.ensemble.quaternion);
    let (n, n_t) = (r.ensemble.trajectories, r.ensemble.time.len());
    let shape_err = |e: numpy::ndarray::ShapeError| PyRuntimeError::new_err(e.to_string());
    let dict = d.bind(py).cast::<PyDict>()?;
    dict.set_item("t", std::mem::take(&mut r.ensemble.time).into_pyarray(py))?;
    dict.set_item(
        "position",
        numpy::ndarray::Array3::from_shape_vec((n, n_t, 3), e)
            .map_err(shape_err)?
            .into_pyarray(py),
    )?;
    dict.set_item(
        "quaternion",
        numpy::ndarray::Array3::from_shape_vec((n, n_t, 4), q)
            .map_err(shape_err)?
            .into_pyarray(py),
    )?;
    Ok(d)
}

/// Statistics of Brownian samples (`t` (n_t,), `position` (N, n_t, 3),
/// `quaternion` (N, n_t, 4)): lag, msd, orientation_correlation and the fits.
#[pyfunction]
fn brownian_statistics(
    py: Python<'_>,
    t: numpy::PyReadonlyArrayDyn<'_, f64>,
    position: numpy::PyReadonlyArrayDyn<'_, f64>,
    quaternion: numpy::PyReadonlyArrayDyn<'_, f64>,
) -> PyResult<Py<PyAny>> {
    let (t, p, q) = (t.as_array(), position.as_array(), quaternion.as_array());
    if t.ndim() != 1 {
        return Err(input_err(
            "t",
            format!("must be 1-D (n_t,), got shape {:?}", t.shape()),
        ));
    }
    let n_t = t.len();
    for (name, a, last) in [("position", &p, 3usize), ("quaternion", &q, 4)] {
        if a.ndim() != 3 || a.shape()[1] != n_t || a.shape()[2] != last {
            return Err(input_err(
                name,
                format!(
                    "must have shape (N, {n_t}, {last}) for {n_t} times, got {:?}",
                    a.shape()
                ),
            ));
        }
    }
    if p.shape()[0] != q.shape()[0] {
        return Err(input_err(
            "quaternion",
            format!(
                "{} trajectories, but position has {}",
                q.shape()[0],
                p.shape()[0]
            ),
        ));
    }
    let n = p.shape()[0];
    let tv: Vec<f64> = t.iter().copied().collect();
    let pv: Vec<f64> = p.iter().copied().collect();
    let qv: Vec<f64> = q.iter().copied().collect();
    let s = compute(py, |_| {
        heliswim::analysis::diffusion::statistics(&tv, &pv, &qv, n)
    })?;
    report(py, &s)
}

/// RFT trajectory: a dict of 1-D arrays named like the CSV columns.
#[pyfunction]
#[pyo3(signature = (
    cfg,
    periods = app::rft::TrajectoryRequest::default().periods,
    samples_per_period = app::rft::TrajectoryRequest::default().samples_per_period,
    rtol = app::rft::TrajectoryRequest::default().rtol,
    atol = app::rft::TrajectoryRequest::default().atol,
    duration = None,
    samples = None,
))]
#[allow(clippy::too_many_arguments)]
fn trajectory(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    periods: usize,
    samples_per_period: usize,
    rtol: f64,
    atol: f64,
    duration: Option<f64>,
    samples: Option<usize>,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::rft::TrajectoryRequest {
        periods,
        samples_per_period,
        duration,
        samples,
        rtol,
        atol,
        out: None,
        plot: None,
    };
    let (cols, wall, stopped) = compute(py, |p| {
        let r = app::rft::trajectory(&l, &req, p)?;
        Ok((
            heliswim::output::csv::columns(&r.trajectory)?,
            r.wall,
            r.stopped,
        ))
    })?;
    let d = PyDict::new(py);
    for (name, v) in cols {
        d.set_item(name, PyArray1::from_vec(py, v))?;
    }
    // The wall table model: the same `wall` block as `heliswim trajectory
    // --json`, and why the run stopped early (if it did).
    if let Some(w) = wall {
        d.set_item("wall", report(py, &w)?)?;
    }
    if let Some(m) = stopped {
        d.set_item("stopped", m)?;
    }
    Ok(d.into_any().unbind())
}

/// Classic RFT, improved RFT and boundary integral (the dict of `heliswim compare --json`).
#[pyfunction]
#[pyo3(signature = (cfg, periods = app::compare::CompareRequest::default().periods))]
fn compare(py: Python<'_>, cfg: &Bound<'_, PyAny>, periods: usize) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::compare::CompareRequest {
        periods,
        plot: None,
    };
    let r = compute(py, |p| app::compare::compare(&l, &req, p))?;
    report(py, &r)
}

#[pymodule]
fn _heliswim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::Model>()?;
    m.add_class::<control::Simulator>()?;
    m.add_class::<control::Simulators>()?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(threads, m)?)?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(flow_dict, m)?)?;
    m.add_function(wrap_pyfunction!(preset, m)?)?;
    m.add_function(wrap_pyfunction!(loads, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(dumps, m)?)?;
    m.add_function(wrap_pyfunction!(rft, m)?)?;
    m.add_function(wrap_pyfunction!(bem, m)?)?;
    m.add_function(wrap_pyfunction!(hi, m)?)?;
    m.add_function(wrap_pyfunction!(optimize_body, m)?)?;
    m.add_function(wrap_pyfunction!(optimize_tail, m)?)?;
    m.add_function(wrap_pyfunction!(wall_table::wall_table, m)?)?;
    m.add_function(wrap_pyfunction!(wall_table::wall_table_merge, m)?)?;
    m.add_function(wrap_pyfunction!(wall_table::wall_orbit, m)?)?;
    m.add_function(wrap_pyfunction!(wall_table::wall_table_validate, m)?)?;
    m.add_function(wrap_pyfunction!(paper_report, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(resistance, m)?)?;
    m.add_function(wrap_pyfunction!(brownian, m)?)?;
    m.add_function(wrap_pyfunction!(brownian_statistics, m)?)?;
    m.add_function(wrap_pyfunction!(trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_case, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_assemble, m)?)?;
    m.add_function(wrap_pyfunction!(magnetic::step_out, m)?)?;
    m.add_function(wrap_pyfunction!(magnetic::steer, m)?)?;
    m.add_function(wrap_pyfunction!(magnetic::u_turn, m)?)?;
    Ok(())
}
