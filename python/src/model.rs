//! `heliswim.Model`: a validated swimmer and its model, evaluated at one
//! tail phase or an array of them.

use crate::convert::loaded;
use crate::errors::{input_err, to_py};
use crate::run::compute;
use heliswim::app;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt};

/// Phases from a float or a 1-D array-like: `(values, was_scalar)`.
pub(crate) fn phases_of(phase: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, bool)> {
    let got = phase
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    let bad = || {
        input_err(
            "phase",
            format!("expected a float or a 1-D array of floats (got {got})"),
        )
    };
    if phase.is_instance_of::<PyBool>() {
        return Err(bad());
    }
    if phase.is_instance_of::<PyFloat>() || phase.is_instance_of::<PyInt>() {
        return Ok((vec![phase.extract::<f64>()?], true));
    }
    let np = phase.py().import("numpy")?;
    // Numbers only: numpy would read "0.3" (a str, or an array of them) as
    // 0.3, and True as 1.
    let kind: String = np
        .call_method1("asarray", (phase,))
        .map_err(|_| bad())?
        .getattr("dtype")?
        .getattr("kind")?
        .extract()?;
    if !matches!(kind.as_str(), "i" | "u" | "f") {
        return Err(bad());
    }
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
pub(crate) struct Model {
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
