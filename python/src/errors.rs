//! heliswim's errors as Python exceptions (classes of `heliswim._errors`).

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyType;

/// The Python class of an error kind, from `heliswim._errors` (defined in
/// Python because each has two bases, e.g. `ConfigError(HeliswimError, ValueError)`).
pub(crate) fn error_type<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyType>> {
    Ok(py
        .import("heliswim._errors")?
        .getattr(name)?
        .cast_into::<PyType>()?)
}

/// heliswim errors → Python exceptions: bad input is a `ConfigError`, a
/// problem refused as too large a `ResourceError`, a failed computation a
/// `SolverError`, a failed write an `OutputError`, an interruption
/// `KeyboardInterrupt`.
pub(crate) fn to_py(e: heliswim::Error) -> PyErr {
    use heliswim::Error as E;
    // The library names a command's option by its CLI flag (`--phases`);
    // from Python it is the keyword argument (`phases`).
    let e = match e {
        E::Input { field, message } => E::Input {
            field: python_name(&field),
            message,
        },
        other => other,
    };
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

pub(crate) fn input_err(field: &str, message: impl Into<String>) -> PyErr {
    to_py(heliswim::Error::input(field, message))
}

/// A CLI flag named in a library message as the Python keyword argument:
/// `--samples-per-period` → `samples_per_period`; a config field
/// (`tail.radius`) or anything else is kept.
pub(crate) fn python_name(field: &str) -> String {
    match field.strip_prefix("--") {
        Some(flag) if !flag.is_empty() => flag.replace('-', "_"),
        _ => field.to_string(),
    }
}
