//! Parameter sweeps: on this machine, and the pieces a cluster runs
//! (`sweep_plan`, `sweep_case`, `sweep_assemble`).

use crate::convert::{config_of, loaded, plain};
use crate::errors::{input_err, to_py};
use crate::run::compute;
use heliswim::app;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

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
#[pyo3(signature = (cfg, vary, model = "rft", tol = None, estimate_error = false))]
pub(crate) fn sweep(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
    vary: &Bound<'_, PyDict>,
    model: &str,
    tol: Option<f64>,
    estimate_error: bool,
) -> PyResult<Py<PyAny>> {
    let l = loaded(cfg)?;
    let req = app::sweep::SweepRequest {
        axes: axes_of(vary)?,
        model: sweep_model(model)?,
        error: app::error_bars::ErrorControl {
            tol,
            estimate_error,
        },
        ..Default::default()
    };
    let r = compute(py, |p| app::sweep::sweep(&l.config, &req, p))?;
    columns_dict(py, (r.columns, r.status, r.errors))
}

/// The grid's cases as config dicts, in case order (each validated; `model` checked).
#[pyfunction]
pub(crate) fn sweep_plan(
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
#[pyo3(signature = (case, model, tol = None, estimate_error = false))]
pub(crate) fn sweep_case(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    model: &str,
    tol: Option<f64>,
    estimate_error: bool,
) -> PyResult<(bool, Py<PyAny>)> {
    let c = config_of(case)?;
    let m = sweep_model(model)?;
    let ctl = app::error_bars::ErrorControl {
        tol,
        estimate_error,
    };
    match compute(py, |_| app::sweep::run_case(m, &c, &ctl))? {
        Ok(v) => Ok((true, plain(py, &v)?.unbind())),
        Err(msg) => Ok((false, msg.into_pyobject(py)?.into_any().unbind())),
    }
}

/// Columns of outcomes gathered elsewhere, in case order (as `sweep` returns them).
#[pyfunction]
pub(crate) fn sweep_assemble(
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
