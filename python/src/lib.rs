//! Python bindings of heliswim. This crate only converts: Python dicts and
//! numbers into heliswim's configs and options, heliswim's reports into
//! dicts (through their JSON form, so the keys and values are those of the
//! CLI's `--json`) and numpy arrays. Every number comes from `heliswim::app`.
//!
//! Long calls release the GIL (`Python::detach`) and check for Ctrl-C
//! between solves; a Rust panic becomes a `RuntimeError`, never an abort.

use heliswim::app::{self, BemOverrides, Loaded, Overrides, Progress, Source};
use heliswim::io::config::Config;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// As the CLI: large matrices on huge pages (`heliswim::alloc`); the
/// extension's own allocations only (Python's are its own).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

create_exception!(
    _heliswim,
    ConfigError,
    PyValueError,
    "Invalid input: the message names the offending field (e.g. `tail.radius`), as the CLI does."
);

/// heliswim errors → Python exceptions: bad input is a `ConfigError`.
fn to_py(e: heliswim::Error) -> PyErr {
    use heliswim::Error as E;
    match e {
        E::Input { .. } | E::ConfigFile { .. } | E::UnknownPreset { .. } | E::TooLarge(_) => {
            ConfigError::new_err(e.to_string())
        }
        E::Cancelled => PyKeyboardInterrupt::new_err("interrupted"),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

fn input_err(field: &str, message: impl Into<String>) -> PyErr {
    to_py(heliswim::Error::input(field, message))
}

/// Set when Ctrl-C arrives during a call; read by the library between solves.
static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Run `f` without the GIL on a worker thread while this (the interpreter's)
/// thread waits and checks for Ctrl-C every 50 ms; on Ctrl-C the library is
/// asked to stop at its next check (between solves, between sweep cases) and
/// `KeyboardInterrupt` is raised. A panic becomes a `RuntimeError`.
fn compute<T: Send>(py: Python<'_>, f: impl FnOnce() -> heliswim::Result<T> + Send) -> PyResult<T> {
    use std::sync::atomic::Ordering;
    use std::sync::mpsc;
    STOP.store(false, Ordering::SeqCst);
    let mut interrupted: Option<PyErr> = None;
    let joined = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel::<()>();
            let worker = scope.spawn(move || {
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
                let _ = tx.send(());
                r
            });
            loop {
                match rx.recv_timeout(std::time::Duration::from_millis(50)) {
                    Ok(()) | Err(mpsc::RecvTimeoutError::Disconnected) => break,
                    Err(mpsc::RecvTimeoutError::Timeout) => {
                        if interrupted.is_none()
                            && let Err(e) = Python::attach(|py| py.check_signals())
                        {
                            STOP.store(true, Ordering::SeqCst);
                            interrupted = Some(e);
                        }
                    }
                }
            }
            worker.join()
        })
    });
    STOP.store(false, Ordering::SeqCst);
    if let Some(e) = interrupted {
        return Err(e);
    }
    match joined {
        Ok(Ok(v)) => v.map_err(to_py),
        Ok(Err(p)) | Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!(
                "heliswim internal error (please report): {msg}"
            )))
        }
    }
}

/// The library's view of Ctrl-C: stop when [`compute`] saw one.
struct Interrupt;
impl Progress for Interrupt {
    fn cancelled(&self) -> bool {
        STOP.load(std::sync::atomic::Ordering::SeqCst)
    }
}

/// A Python value (from a config dict) as a TOML value; `None` means "absent".
fn to_toml(v: &Bound<'_, PyAny>, path: &str) -> PyResult<Option<toml::Value>> {
    if v.is_none() {
        return Ok(None);
    }
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(b.is_true())));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v
            .extract()
            .map_err(|_| input_err(path, "integer out of range"))?;
        return Ok(Some(toml::Value::Integer(i)));
    }
    if let Ok(f) = v.cast::<PyFloat>() {
        return Ok(Some(toml::Value::Float(f.value())));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Some(toml::Value::String(s.to_cow()?.into_owned())));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| input_err(path, "keys must be strings"))?;
            let sub = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            if let Some(x) = to_toml(&x, &sub)? {
                t.insert(key, x);
            }
        }
        return Ok(Some(toml::Value::Table(t)));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            let x = x?;
            match to_toml(&x, &format!("{path}[{i}]"))? {
                Some(x) => a.push(x),
                None => return Err(input_err(&format!("{path}[{i}]"), "None in a list")),
            }
        }
        return Ok(Some(toml::Value::Array(a)));
    }
    // numpy scalars and other numbers: anything float() accepts.
    if let Ok(f) = v.extract::<f64>() {
        return Ok(Some(toml::Value::Float(f)));
    }
    Err(input_err(
        if path.is_empty() { "config" } else { path },
        format!(
            "unsupported value of type {}",
            v.get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ),
    ))
}

/// A config dict → [`Config`] through TOML text, so that errors read as the CLI's.
fn config_of(d: &Bound<'_, PyAny>) -> PyResult<Config> {
    let Some(toml::Value::Table(t)) = to_toml(d, "")? else {
        return Err(input_err("config", "must be a dict of tables"));
    };
    let text = toml::to_string(&t).map_err(|e| input_err("config", e.to_string()))?;
    Config::from_toml(&text, "config dict").map_err(to_py)
}

/// `cfg`: a preset name (str) or a config dict.
fn loaded(cfg: &Bound<'_, PyAny>) -> PyResult<Loaded> {
    let source = if let Ok(name) = cfg.extract::<String>() {
        Source::Preset(name)
    } else if cfg.is_instance_of::<PyDict>() {
        Source::Config(Box::new(config_of(cfg)?), "config dict".into())
    } else {
        return Err(input_err("cfg", "give a preset name or a config dict"));
    };
    app::load(&source, &Overrides::default()).map_err(to_py)
}

/// A serialisable report → a Python dict (via its JSON, as `--json` prints it).
fn to_dict<T: serde::Serialize>(py: Python<'_>, r: &T) -> PyResult<Py<PyAny>> {
    let s = serde_json::to_string(r).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(py.import("json")?.call_method1("loads", (s,))?.unbind())
}

fn matrix<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = rows.len();
    let data: Vec<f64> = rows.iter().flatten().copied().collect();
    let a = Array2::from_shape_vec((n, data.len() / n.max(1)), data)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py))
}

/// Names of the presets, as `heliswim presets list`.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    app::presets::list().iter().map(|p| p.name).collect()
}

/// A preset as a config dict (the TOML schema).
#[pyfunction]
fn preset(py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
    let p = heliswim::io::presets::get(name).map_err(to_py)?;
    to_dict(py, &p.config)
}

/// Parse TOML text into a config dict (validated against the schema).
#[pyfunction]
fn loads(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    let c = Config::from_toml(text, "TOML text").map_err(to_py)?;
    to_dict(py, &c)
}

/// Read a TOML config file into a dict.
#[pyfunction]
fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Py<PyAny>> {
    let c = Config::from_file(&path).map_err(to_py)?;
    to_dict(py, &c)
}

/// A config dict as TOML text.
#[pyfunction]
fn dumps(cfg: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(config_of(cfg)?.to_toml())
}

/// Period-averaged RFT swimming (the dict of `heliswim rft --json`).
#[pyfunction]
#[pyo3(signature = (cfg, phases=64))]
fn rft(py: Python<'_>, cfg: &Bound<'_, PyAny>, phases: usize) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let r = compute(py, || app::rft::rft(&l, phases, &Interrupt))?;
    to_dict(py, &r)
}

/// Boundary-integral period averages, or with `time_stepping` the swimmer
/// moved in time relative to free space, its channel or a plane wall (the
/// dict of `heliswim bem --json`).
#[pyfunction]
#[pyo3(signature = (cfg, mesh=None, free_space=false, channel_diameter=None, time_stepping=false, periods=1, compare_free_space=false, solver=None))]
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
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let solver = solver
        .map(|s| heliswim::hydro::bem::fast::Solver::parse("solver", s))
        .transpose()
        .map_err(to_py)?;
    let req = app::bem::BemRequest {
        overrides: BemOverrides {
            mesh,
            channel_diameter,
            channel_length: None,
            free_space,
            solver,
        },
        periods,
        free_space_reference: compare_free_space,
        ..Default::default()
    };
    if time_stepping {
        let r = compute(py, || app::bem::bem_time_stepping(&l, &req, &Interrupt))?;
        to_dict(py, &r)
    } else {
        let r = compute(py, || app::bem::bem(&l, &req, &Interrupt))?;
        to_dict(py, &r)
    }
}

/// The fluid velocity at `points` (an `(n, 3)` float array, swimmer frame)
/// around the swimmer at tail phase `phase` (the dict of `heliswim flow
/// --json`; `heliswim.flow` turns it into arrays).
#[pyfunction]
#[pyo3(signature = (cfg, points=None, plane=None, extent=None, resolution=120, offset=0.0, tail_rotating=true, phase=0.0, frame="lab", plot=None, vtk=None, mesh=None, free_space=false, solver=None))]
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
    frame: &str,
    plot: Option<std::path::PathBuf>,
    vtk: Option<std::path::PathBuf>,
    mesh: Option<f64>,
    free_space: bool,
    solver: Option<&str>,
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
            a.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect()
        }
    };
    let grid = match plane {
        None => None,
        Some(name) => {
            if points.is_some() {
                return Err(input_err("plane", "give either points or plane, not both"));
            }
            let plane = match name {
                "xy" => app::flow::Plane::Xy,
                "xz" => app::flow::Plane::Xz,
                "yz" => app::flow::Plane::Yz,
                other => {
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
            Some(app::flow::PlaneGrid {
                plane,
                extent,
                resolution,
                offset,
            })
        }
    };
    let frame = match frame {
        "lab" => app::flow::FlowFrame::Lab,
        "swimmer" => app::flow::FlowFrame::Swimmer,
        other => {
            return Err(input_err(
                "frame",
                format!("`{other}`: expected lab or swimmer"),
            ));
        }
    };
    let solver = solver
        .map(|s| heliswim::hydro::bem::fast::Solver::parse("solver", s))
        .transpose()
        .map_err(to_py)?;
    let req = app::flow::FlowRequest {
        points: pts,
        grid,
        tail_not_rotating: !tail_rotating,
        phase,
        frame,
        overrides: BemOverrides {
            mesh,
            channel_diameter: None,
            channel_length: None,
            free_space,
            solver,
        },
        plot,
        vtk,
    };
    let r = compute(py, || app::flow::flow(&l, &req, &Interrupt))?;
    to_dict(py, &r)
}

/// The least-drag body of fixed volume (the dict of `heliswim
/// optimize-body --json`; `heliswim.optimize_body` makes `profile` an array).
#[pyfunction]
#[pyo3(signature = (modes=3, spacing=0.06, max_iterations=120, plot=None))]
fn optimize_body(
    py: Python<'_>,
    modes: usize,
    spacing: f64,
    max_iterations: u64,
    plot: Option<std::path::PathBuf>,
) -> PyResult<Py<PyAny>> {
    let req = app::optimize::OptimizeRequest {
        options: heliswim::analysis::optimal_body::OptimalBodyOptions {
            modes,
            spacing,
            max_iterations,
            ..Default::default()
        },
        plot,
    };
    let r = compute(py, || app::optimize::optimize_body(&req, &Interrupt))?;
    to_dict(py, &r)
}

/// Reproduce the paper into `out_dir` (the dict of `heliswim report --json`).
#[pyfunction]
#[pyo3(signature = (out_dir, quick=false))]
fn report(py: Python<'_>, out_dir: std::path::PathBuf, quick: bool) -> PyResult<Py<PyAny>> {
    let req = app::paper::PaperRequest { out_dir, quick };
    let r = compute(py, || app::paper::report(&req, &Interrupt))?;
    to_dict(py, &r)
}

/// HI coefficients (the dict of `heliswim hi --json`).
#[pyfunction]
#[pyo3(signature = (cfg, quick=false, samples=64))]
fn hi(py: Python<'_>, cfg: &Bound<'_, PyAny>, quick: bool, samples: usize) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let r = compute(py, || {
        app::hi::hi(&l, &BemOverrides::default(), samples, quick, &Interrupt)
    })?;
    to_dict(py, &r)
}

/// Calibrated Υ_T,x and Υ_R,x (the dict of `heliswim calibrate --json`).
#[pyfunction]
#[pyo3(signature = (cfg, observed_speed=None, observed_rotation_hz=None, tol=1e-10))]
fn calibrate(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    observed_speed: Option<f64>,
    observed_rotation_hz: Option<f64>,
    tol: f64,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let r = compute(py, || {
        app::rft::calibrate(&l, observed_speed, observed_rotation_hz, tol, &Interrupt)
    })?;
    to_dict(py, &r)
}

/// Resistance matrix of a part at tail phase 0: (12, 12) for "swimmer", (6, 6) otherwise.
#[pyfunction]
#[pyo3(signature = (cfg, part="swimmer", model="rft"))]
fn resistance<'py>(
    py: Python<'py>,
    cfg: &Bound<'py, PyAny>,
    part: &str,
    model: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let l = loaded(cfg)?;
    let part = app::bem::Part::parse("part", part).map_err(to_py)?;
    let r = compute(py, || {
        app::model::resistance(&l, part, model, &BemOverrides::default(), &Interrupt)
    })?;
    matrix(py, &r.matrix)
}

/// RFT trajectory: a dict of 1-D arrays named like the CSV columns.
#[pyfunction]
#[pyo3(signature = (cfg, periods=5, samples_per_period=64, rtol=1e-9, atol=1e-12))]
fn trajectory(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    periods: usize,
    samples_per_period: usize,
    rtol: f64,
    atol: f64,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::rft::TrajectoryRequest {
        periods,
        samples_per_period,
        rtol,
        atol,
        out: None,
        plot: None,
    };
    let cols = compute(py, || {
        let r = app::rft::trajectory(&l, &req, &Interrupt)?;
        heliswim::io::output::columns(&r.trajectory)
    })?;
    let d = PyDict::new(py);
    for (name, v) in cols {
        d.set_item(name, PyArray1::from_vec(py, v))?;
    }
    Ok(d.into_any().unbind())
}

/// Classic RFT, improved RFT and boundary integral (the dict of `heliswim compare --json`).
#[pyfunction]
#[pyo3(signature = (cfg, periods=10))]
fn compare(py: Python<'_>, cfg: &Bound<'_, PyAny>, periods: usize) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let r = compute(py, || app::compare::compare(&l, periods, None, &Interrupt))?;
    to_dict(py, &r)
}

fn axes_of(vary: &Bound<'_, PyDict>) -> PyResult<Vec<heliswim::analysis::sweep::Axis>> {
    let mut axes = Vec::new();
    for (k, v) in vary.iter() {
        let key: String = k
            .extract()
            .map_err(|_| input_err("vary", "keys must be dotted config keys (str)"))?;
        let values: Vec<f64> = v
            .extract()
            .map_err(|_| input_err(&format!("vary[{key}]"), "give a list of numbers"))?;
        axes.push(heliswim::analysis::sweep::Axis::new(&key, values).map_err(to_py)?);
    }
    Ok(axes)
}

/// Sweep columns as a dict of 1-D arrays: the varied keys, the results (NaN
/// where a case failed), `status` ("ok"/"failed") and `error` (messages).
fn columns_dict(py: Python<'_>, cols: heliswim::analysis::sweep::Columns) -> PyResult<Py<PyAny>> {
    let (cols, status, errors) = cols;
    let np = py.import("numpy")?;
    let d = PyDict::new(py);
    for (name, v) in cols {
        d.set_item(name, PyArray1::from_vec(py, v))?;
    }
    d.set_item("status", np.call_method1("array", (status,))?)?;
    d.set_item("error", np.call_method1("array", (errors,))?)?;
    Ok(d.into_any().unbind())
}

/// A sweep over config keys on this machine (cases in parallel).
#[pyfunction]
#[pyo3(signature = (cfg, vary, model="rft"))]
fn sweep(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    vary: &Bound<'_, PyDict>,
    model: &str,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::sweep::SweepRequest {
        axes: axes_of(vary)?,
        model: app::sweep::SweepModel::parse("model", model).map_err(to_py)?,
        out: None,
        journal: None,
        max_cases: None,
        shard: None,
    };
    let r = compute(py, || app::sweep::sweep(&l.config, &req, &Interrupt))?;
    columns_dict(py, (r.columns, r.status, r.errors))
}

/// The grid's cases as config dicts, in case order (each validated; `model` checked).
#[pyfunction]
fn sweep_plan(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    vary: &Bound<'_, PyDict>,
    model: &str,
) -> PyResult<Py<PyAny>> {
    app::sweep::SweepModel::parse("model", model).map_err(to_py)?;
    let l = loaded(cfg)?;
    let axes = axes_of(vary)?;
    let plan = compute(py, || app::sweep::plan(&l.config, &axes))?;
    to_dict(py, &plan)
}

/// One case on its own (a cluster task): `(True, result dict)` or `(False, message)`.
#[pyfunction]
fn sweep_case(py: Python<'_>, case: &Bound<'_, PyAny>, model: &str) -> PyResult<(bool, Py<PyAny>)> {
    let c = config_of(case)?;
    let m = app::sweep::SweepModel::parse("model", model).map_err(to_py)?;
    match compute(py, || app::sweep::run_case(m, &c))? {
        Ok(v) => Ok((true, to_dict(py, &v)?)),
        Err(msg) => Ok((false, msg.into_pyobject(py)?.into_any().unbind())),
    }
}

/// Columns of outcomes gathered elsewhere, in case order (as `sweep` returns them).
#[pyfunction]
fn sweep_assemble(
    py: Python<'_>,
    vary: &Bound<'_, PyDict>,
    outcomes: Vec<(bool, Py<PyAny>)>,
) -> PyResult<Py<PyAny>> {
    let axes = axes_of(vary)?;
    let json = py.import("json")?;
    let mut out = Vec::with_capacity(outcomes.len());
    for (ok, v) in outcomes {
        let v = v.bind(py);
        out.push(if ok {
            let text: String = json.call_method1("dumps", (v,))?.extract()?;
            Ok(serde_json::from_str(&text).map_err(|e| PyRuntimeError::new_err(e.to_string()))?)
        } else {
            Err(v.extract::<String>()?)
        });
    }
    columns_dict(py, app::sweep::assemble(&axes, out).map_err(to_py)?)
}

/// A validated swimmer and its hydrodynamic model, built once.
#[pyclass(module = "heliswim", name = "Model", frozen)]
struct Model {
    inner: app::model::ModelHandle,
}

#[pymethods]
impl Model {
    #[new]
    #[pyo3(signature = (cfg, kind=None))]
    fn new(py: Python<'_>, cfg: &Bound<'_, PyAny>, kind: Option<String>) -> PyResult<Self> {
        let l = loaded(cfg)?;
        let inner = compute(py, || app::model::ModelHandle::new(&l, kind.as_deref()))?;
        Ok(Model { inner })
    }

    /// `[U_x, U_y, U_z, Ω_x, Ω_y, Ω_z]` of the body at tail phase `phase` (rad).
    fn velocity<'py>(&self, py: Python<'py>, phase: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = self.inner.velocity(phase).map_err(to_py)?;
        Ok(PyArray1::from_slice(py, &v))
    }

    /// The 12×12 grand resistance at tail phase `phase` (rad).
    fn resistance<'py>(&self, py: Python<'py>, phase: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r = self.inner.resistance(phase).map_err(to_py)?;
        let rows: Vec<Vec<f64>> = (0..12)
            .map(|i| (0..12).map(|j| r[(i, j)]).collect())
            .collect();
        matrix(py, &rows)
    }

    /// Model name: "rft", "improved-rft" or "bem".
    #[getter]
    fn kind(&self) -> String {
        self.inner.model.name()
    }

    fn __repr__(&self) -> String {
        format!("heliswim.Model(kind={:?})", self.inner.model.name())
    }
}

#[pymodule]
fn _heliswim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add_class::<Model>()?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(flow_dict, m)?)?;
    m.add_function(wrap_pyfunction!(preset, m)?)?;
    m.add_function(wrap_pyfunction!(loads, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(dumps, m)?)?;
    m.add_function(wrap_pyfunction!(rft, m)?)?;
    m.add_function(wrap_pyfunction!(bem, m)?)?;
    m.add_function(wrap_pyfunction!(hi, m)?)?;
    m.add_function(wrap_pyfunction!(optimize_body, m)?)?;
    m.add_function(wrap_pyfunction!(report, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(resistance, m)?)?;
    m.add_function(wrap_pyfunction!(trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_case, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_assemble, m)?)?;
    Ok(())
}
