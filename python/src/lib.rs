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

use heliswim::app::{self, BemOverrides, Loaded, Overrides, Progress, Source};
use heliswim::config::Config;
use numpy::ndarray::{Array2, Array3, ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple, PyType};
use std::sync::atomic::{AtomicBool, Ordering};

/// As the CLI: large matrices on huge pages (`heliswim::alloc`); the
/// extension's own allocations only (Python's are its own).
#[global_allocator]
static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;

/// The Python class of an error kind, from `heliswim._errors` (defined in
/// Python because each has two bases, e.g. `ConfigError(HeliswimError, ValueError)`).
fn error_type<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyType>> {
    Ok(py
        .import("heliswim._errors")?
        .getattr(name)?
        .cast_into::<PyType>()?)
}

/// heliswim errors → Python exceptions: bad input is a `ConfigError`, a
/// problem refused as too large a `ResourceError`, a failed computation a
/// `SolverError`, a failed write an `OutputError`, an interruption
/// `KeyboardInterrupt`.
fn to_py(e: heliswim::Error) -> PyErr {
    use heliswim::Error as E;
    let kind = match &e {
        E::Input { .. } | E::ConfigFile { .. } | E::UnknownPreset { .. } => "ConfigError",
        E::TooLarge(_) => "ResourceError",
        E::Singular(_) | E::NonFinite(_) | E::NoConvergence(_) | E::Contact(_) => "SolverError",
        E::Output(_) => "OutputError",
        E::Cancelled => return PyKeyboardInterrupt::new_err("interrupted"),
    };
    let message = e.to_string();
    Python::attach(|py| match error_type(py, kind) {
        Ok(t) => PyErr::from_type(t, message),
        Err(err) => err,
    })
}

fn input_err(field: &str, message: impl Into<String>) -> PyErr {
    to_py(heliswim::Error::input(field, message))
}

/// One call's view of Ctrl-C: its own flag, so that concurrent calls (from
/// several Python threads) never stop each other.
struct Interrupt<'a>(&'a AtomicBool);
impl Progress for Interrupt<'_> {
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

/// Run `f` without the GIL on a worker thread while this (the caller's)
/// thread waits and checks for Ctrl-C every 50 ms; on Ctrl-C this call's
/// library work is asked to stop at its next check (between solves, between
/// sweep cases) and `KeyboardInterrupt` is raised. A panic becomes a
/// `RuntimeError`. Each call has its own stop flag.
fn compute<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(&dyn Progress) -> heliswim::Result<T> + Send,
) -> PyResult<T> {
    use std::sync::mpsc;
    let stop = AtomicBool::new(false);
    let mut interrupted: Option<PyErr> = None;
    let joined = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel::<()>();
            let stop = &stop;
            let worker = scope.spawn(move || {
                let r =
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(&Interrupt(stop))));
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
                            stop.store(true, Ordering::SeqCst);
                            interrupted = Some(e);
                        }
                    }
                }
            }
            worker.join()
        })
    });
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

/// Deepest nesting of a config dict (the schema has two levels; a profile
/// three): deeper is a mistake, and a dict that contains itself is infinitely deep.
const MAX_CONFIG_DEPTH: usize = 8;

/// A Python value (from a config dict) as a TOML value; `None` means "absent".
fn to_toml(v: &Bound<'_, PyAny>, path: &str, depth: usize) -> PyResult<Option<toml::Value>> {
    let here = || if path.is_empty() { "config" } else { path };
    if depth > MAX_CONFIG_DEPTH {
        // Name where it starts (`tail.self`), not the whole repeated path.
        let start: Vec<&str> = path.split('.').take(2).collect();
        return Err(input_err(
            &start.join("."),
            format!(
                "nested deeper than {MAX_CONFIG_DEPTH} levels (a dict or list that contains itself?)"
            ),
        ));
    }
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
                .map_err(|_| input_err(here(), "keys must be strings"))?;
            let sub = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            if let Some(x) = to_toml(&x, &sub, depth + 1)? {
                t.insert(key, x);
            }
        }
        return Ok(Some(toml::Value::Table(t)));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            let x = x?;
            match to_toml(&x, &format!("{path}[{i}]"), depth + 1)? {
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
    // numpy arrays (e.g. a profile's points) as nested lists.
    if let Ok(list) = v.call_method0("tolist")
        && (list.is_instance_of::<PyList>())
    {
        return to_toml(&list, path, depth + 1);
    }
    Err(input_err(
        here(),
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
    if !d.is_instance_of::<PyDict>() {
        return Err(input_err("config", "must be a dict of tables"));
    }
    let Some(toml::Value::Table(t)) = to_toml(d, "", 0)? else {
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

/// A serialisable value → plain Python objects (dicts, lists, floats, str,
/// None) by its serde form, the same keys and values as its JSON.
fn plain<'py, T: serde::Serialize>(py: Python<'py>, r: &T) -> PyResult<Bound<'py, PyAny>> {
    let v = pythonize::pythonize(py, r).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    lists(py, v)
}

/// Tuples (serde's fixed-size arrays) as lists, as in the JSON.
fn lists<'py>(py: Python<'py>, v: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if let Ok(d) = v.cast::<PyDict>() {
        for (k, x) in d.iter() {
            d.set_item(k, lists(py, x)?)?;
        }
        return Ok(v);
    }
    if let Some(items) = sequence(&v) {
        let items: Vec<Bound<'py, PyAny>> = items
            .into_iter()
            .map(|x| lists(py, x))
            .collect::<PyResult<_>>()?;
        return Ok(PyList::new(py, items)?.into_any());
    }
    Ok(v)
}

/// A list or tuple (serde writes fixed-size arrays as tuples) as its items.
fn sequence<'py>(v: &Bound<'py, PyAny>) -> Option<Vec<Bound<'py, PyAny>>> {
    if let Ok(l) = v.cast::<PyList>() {
        Some(l.iter().collect())
    } else if let Ok(t) = v.cast::<PyTuple>() {
        Some(t.iter().collect())
    } else {
        None
    }
}

/// The shape of a sequence that is a vector, matrix or higher array of
/// numbers (every row the same length, no bool, no None); `None` otherwise.
fn numeric_shape(v: &Bound<'_, PyAny>) -> Option<Vec<usize>> {
    let items = sequence(v)?;
    let first = items.first()?;
    if sequence(first).is_some() {
        let inner = numeric_shape(first)?;
        for x in &items[1..] {
            if numeric_shape(x)? != inner {
                return None;
            }
        }
        let mut shape = vec![items.len()];
        shape.extend(inner);
        Some(shape)
    } else {
        items
            .iter()
            .all(|x| {
                !x.is_instance_of::<PyBool>()
                    && (x.is_instance_of::<PyFloat>() || x.is_instance_of::<PyInt>())
            })
            .then(|| vec![items.len()])
    }
}

fn flatten_into(v: &Bound<'_, PyAny>, out: &mut Vec<f64>) -> PyResult<()> {
    for x in sequence(v).unwrap_or_default() {
        if sequence(&x).is_some() {
            flatten_into(&x, out)?;
        } else {
            out.push(x.extract::<f64>()?);
        }
    }
    Ok(())
}

/// Every vector and matrix (a rectangular sequence of numbers) in a report
/// becomes a float64 `numpy.ndarray`; other sequences become lists (as in
/// the JSON) and dicts are walked.
fn with_arrays<'py>(py: Python<'py>, v: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if let Ok(d) = v.cast::<PyDict>() {
        let out = PyDict::new(py);
        for (k, x) in d.iter() {
            out.set_item(k, with_arrays(py, x)?)?;
        }
        return Ok(out.into_any());
    }
    if let Some(items) = sequence(&v) {
        if let Some(shape) = numeric_shape(&v) {
            let mut data = Vec::with_capacity(shape.iter().product());
            flatten_into(&v, &mut data)?;
            let a = ArrayD::from_shape_vec(IxDyn(&shape), data)
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            return Ok(a.into_pyarray(py).into_any());
        }
        let items: Vec<Bound<'py, PyAny>> = items
            .into_iter()
            .map(|x| with_arrays(py, x))
            .collect::<PyResult<_>>()?;
        return Ok(PyList::new(py, items)?.into_any());
    }
    Ok(v)
}

/// A report → a Python dict: the keys and values of its JSON (`--json`),
/// every vector and matrix a float64 `numpy.ndarray`, without a JSON round trip.
fn report<T: serde::Serialize>(py: Python<'_>, r: &T) -> PyResult<Py<PyAny>> {
    let v = pythonize::pythonize(py, r).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(with_arrays(py, v)?.unbind())
}

fn parse_solver(s: Option<&str>) -> PyResult<Option<heliswim::hydro::bem::fast::Solver>> {
    s.map(|s| heliswim::hydro::bem::fast::Solver::parse("solver", s))
        .transpose()
        .map_err(to_py)
}

fn overrides(
    mesh: Option<f64>,
    free_space: bool,
    channel_diameter: Option<f64>,
    solver: Option<&str>,
) -> PyResult<BemOverrides> {
    Ok(BemOverrides {
        mesh,
        channel_diameter,
        channel_length: None,
        free_space,
        solver: parse_solver(solver)?,
    })
}

/// Names of the presets, as `heliswim presets list`.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    app::presets::list().iter().map(|p| p.name).collect()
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

/// Period-averaged RFT swimming (the dict of `heliswim rft --json`).
#[pyfunction]
#[pyo3(signature = (cfg, phases = app::rft::RftRequest::default().phases))]
fn rft(py: Python<'_>, cfg: &Bound<'_, PyAny>, phases: usize) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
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
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::bem::BemRequest {
        overrides: overrides(mesh, free_space, channel_diameter, solver)?,
        periods,
        phases,
        rtol,
        free_space_reference: compare_free_space,
        ..Default::default()
    };
    if time_stepping {
        let r = compute(py, |p| app::bem::bem_time_stepping(&l, &req, p))?;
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
    let r = compute(py, |p| app::flow::flow(&l, &req, p))?;
    report(py, &r)
}

/// The least-drag body of fixed volume (the dict of `heliswim
/// optimize-body --json`, `profile` an `(n, 2)` array).
#[pyfunction]
#[pyo3(signature = (
    modes = app::optimize::OptimizeRequest::default().options.modes,
    spacing = app::optimize::OptimizeRequest::default().options.spacing,
    max_iterations = app::optimize::OptimizeRequest::default().options.max_iterations,
    plot = None,
    tolerance = app::optimize::OptimizeRequest::default().options.tolerance,
))]
fn optimize_body(
    py: Python<'_>,
    modes: usize,
    spacing: f64,
    max_iterations: u64,
    plot: Option<std::path::PathBuf>,
    tolerance: f64,
) -> PyResult<Py<PyAny>> {
    let req = app::optimize::OptimizeRequest {
        options: heliswim::analysis::optimal_body::OptimalBodyOptions {
            modes,
            spacing,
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
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::hi::HiRequest {
        overrides: overrides(mesh, free_space, channel_diameter, solver)?,
        samples,
        quick,
    };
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
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let l = loaded(cfg)?;
    let req = app::model::ResistanceRequest {
        overrides: overrides(mesh, free_space, channel_diameter, solver)?,
        part: app::bem::Part::parse("part", part).map_err(to_py)?,
        model,
        phase,
    };
    let r = compute(py, |p| app::model::resistance(&l, &req, p))?;
    let n = r.matrix.len();
    let data: Vec<f64> = r.matrix.iter().flatten().copied().collect();
    let a =
        Array2::from_shape_vec((n, n), data).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py))
}

/// RFT trajectory: a dict of 1-D arrays named like the CSV columns.
#[pyfunction]
#[pyo3(signature = (
    cfg,
    periods = app::rft::TrajectoryRequest::default().periods,
    samples_per_period = app::rft::TrajectoryRequest::default().samples_per_period,
    rtol = app::rft::TrajectoryRequest::default().rtol,
    atol = app::rft::TrajectoryRequest::default().atol,
))]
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
    let cols = compute(py, |p| {
        let r = app::rft::trajectory(&l, &req, p)?;
        heliswim::output::csv::columns(&r.trajectory)
    })?;
    let d = PyDict::new(py);
    for (name, v) in cols {
        d.set_item(name, PyArray1::from_vec(py, v))?;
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

fn sweep_model(model: &str) -> PyResult<app::sweep::SweepModel> {
    app::sweep::SweepModel::parse("model", model).map_err(to_py)
}

/// A sweep over config keys on this machine (cases in parallel).
#[pyfunction]
#[pyo3(signature = (cfg, vary, model = "rft"))]
fn sweep(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    vary: &Bound<'_, PyDict>,
    model: &str,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::sweep::SweepRequest {
        axes: axes_of(vary)?,
        model: sweep_model(model)?,
        ..Default::default()
    };
    let r = compute(py, |p| app::sweep::sweep(&l.config, &req, p))?;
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
    sweep_model(model)?;
    let l = loaded(cfg)?;
    let axes = axes_of(vary)?;
    let plan = compute(py, |_| app::sweep::plan(&l.config, &axes))?;
    Ok(plain(py, &plan)?.unbind())
}

/// One case on its own (a cluster task): `(True, result dict)` or
/// `(False, message)`; the dict is plain (lists), for transport.
#[pyfunction]
fn sweep_case(py: Python<'_>, case: &Bound<'_, PyAny>, model: &str) -> PyResult<(bool, Py<PyAny>)> {
    let c = config_of(case)?;
    let m = sweep_model(model)?;
    match compute(py, |_| app::sweep::run_case(m, &c))? {
        Ok(v) => Ok((true, plain(py, &v)?.unbind())),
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
    let mut out = Vec::with_capacity(outcomes.len());
    for (ok, v) in outcomes {
        let v = v.bind(py);
        out.push(if ok {
            Ok(pythonize::depythonize::<serde_json::Value>(v)
                .map_err(|e| input_err("outcomes", e.to_string()))?)
        } else {
            Err(v.extract::<String>()?)
        });
    }
    columns_dict(py, app::sweep::assemble(&axes, out).map_err(to_py)?)
}

/// Phases from a float or a 1-D array-like: `(values, was_scalar)`.
fn phases_of(phase: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, bool)> {
    let bad = || input_err("phase", "expected a float or a 1-D array of floats");
    if phase.is_instance_of::<PyFloat>() || phase.is_instance_of::<PyInt>() {
        return Ok((vec![phase.extract::<f64>()?], true));
    }
    let np = phase.py().import("numpy")?;
    let a = np
        .call_method1("asarray", (phase, "float64"))
        .map_err(|_| bad())?;
    let a = np
        .call_method1("ascontiguousarray", (a.call_method0("ravel")?,))?
        .cast_into::<numpy::PyArray1<f64>>()
        .map_err(|_| bad())?;
    let ndim: usize = np.call_method1("ndim", (phase,))?.extract()?;
    let values = a.readonly().as_slice()?.to_vec();
    match ndim {
        0 => Ok((values, true)),
        1 => Ok((values, false)),
        n => Err(input_err(
            "phase",
            format!("expected a float or a 1-D array (got {n} dimensions)"),
        )),
    }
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
        let inner = compute(py, |_| app::model::ModelHandle::new(&l, kind.as_deref()))?;
        Ok(Model { inner })
    }

    /// `[U_x, U_y, U_z, Ω_x, Ω_y, Ω_z]` of the body at tail phase `phase`
    /// (rad; a float → `(6,)`, an array of `n` → `(n, 6)`).
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        phase: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (phases, scalar) = phases_of(phase)?;
        let inner = &self.inner;
        let v = py.detach(|| inner.velocities(&phases)).map_err(to_py)?;
        if scalar {
            return Ok(PyArray1::from_slice(py, &v[0]).into_any());
        }
        let data: Vec<f64> = v.iter().flatten().copied().collect();
        let a = Array2::from_shape_vec((v.len(), 6), data)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(a.into_pyarray(py).into_any())
    }

    /// The 12×12 grand resistance at tail phase `phase` (rad; a float →
    /// `(12, 12)`, an array of `n` → `(n, 12, 12)`).
    fn resistance<'py>(
        &self,
        py: Python<'py>,
        phase: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (phases, scalar) = phases_of(phase)?;
        let inner = &self.inner;
        let r = py.detach(|| inner.resistances(&phases)).map_err(to_py)?;
        let mut data = Vec::with_capacity(r.len() * 144);
        for m in &r {
            for i in 0..12 {
                for j in 0..12 {
                    data.push(m[(i, j)]);
                }
            }
        }
        if scalar {
            let a = Array2::from_shape_vec((12, 12), data)
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            return Ok(a.into_pyarray(py).into_any());
        }
        let a = Array3::from_shape_vec((r.len(), 12, 12), data)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(a.into_pyarray(py).into_any())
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
    m.add_class::<Model>()?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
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
    m.add_function(wrap_pyfunction!(paper_report, m)?)?;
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
