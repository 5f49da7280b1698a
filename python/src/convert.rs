//! Conversions: Python config dicts to heliswim configs (through the TOML
//! schema, so errors read as the CLI's), reports to Python dicts with numpy
//! arrays (by their serde form), keyword arguments to request overrides.

use crate::errors::{input_err, to_py};
use heliswim::app::{self, BemOverrides, Loaded, Overrides, Source};
use heliswim::config::Config;
use numpy::IntoPyArray;
use numpy::ndarray::{ArrayD, IxDyn};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Deepest nesting of a config dict (the schema has two levels; a profile
/// three): deeper is a mistake, and a dict that contains itself is infinitely deep.
pub(crate) const MAX_CONFIG_DEPTH: usize = 8;

/// A Python value (from a config dict) as a TOML value; `None` means "absent".
pub(crate) fn to_toml(
    v: &Bound<'_, PyAny>,
    path: &str,
    depth: usize,
) -> PyResult<Option<toml::Value>> {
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

/// A config dict → [`Config`] through a TOML table (the schema's checks,
/// every error naming its dotted key, e.g. `tail.wavelength`; no line
/// numbers of a text the user never wrote). A key set to `None` is left
/// out (its default applies, or it is reported missing).
pub(crate) fn config_of(d: &Bound<'_, PyAny>) -> PyResult<Config> {
    if !d.is_instance_of::<PyDict>() {
        return Err(input_err("config", "must be a dict of tables"));
    }
    let Some(toml::Value::Table(t)) = to_toml(d, "", 0)? else {
        return Err(input_err("config", "must be a dict of tables"));
    };
    Config::from_table(t).map_err(to_py)
}

/// [`loaded`] with the CLI's `--frame`, `--dofs`, `--coefficients`
/// overrides (the same names and meanings: `frame` is the actuation frame).
/// A value by the schema's own spelling (the enum's serde name, as in a
/// config file): no copy of the names here.
pub(crate) fn named<T: serde::de::DeserializeOwned>(v: &str) -> Option<T> {
    serde_json::from_value(serde_json::Value::String(v.to_string())).ok()
}

/// The serde name of an enum value (a default shown in a Python signature).
pub(crate) fn name_of<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        _ => String::new(),
    }
}

/// A command option's enum value by its name, the message listing the
/// names the CLI accepts (clap's value names, the same spelling).
pub(crate) fn option_value<T: serde::de::DeserializeOwned + clap::ValueEnum>(
    field: &str,
    v: &str,
) -> PyResult<T> {
    named(v).ok_or_else(|| {
        let names: Vec<String> = T::value_variants()
            .iter()
            .filter_map(|x| x.to_possible_value().map(|p| p.get_name().to_string()))
            .collect();
        input_err(
            field,
            format!("unknown value `{v}`; use one of {}", names.join(", ")),
        )
    })
}

pub(crate) fn loaded_with(
    cfg: &Bound<'_, PyAny>,
    frame: Option<&str>,
    dofs: Option<String>,
    coefficients: Option<&str>,
) -> PyResult<Loaded> {
    let mut l = loaded(cfg)?;
    if let Some(f) = frame {
        let frame = named(f).ok_or_else(|| {
            input_err(
                "frame",
                format!("unknown actuation frame `{f}`; use lab or body"),
            )
        })?;
        l.config
            .actuation
            .as_mut()
            .ok_or_else(|| {
                input_err(
                    "frame",
                    "the config has no [actuation] (a passive body) to set the frame of",
                )
            })?
            .frame = frame;
    }
    if let Some(d) = dofs {
        l.config.model.dofs = d;
    }
    if let Some(c) = coefficients {
        l.config.model.coefficients = named(c).ok_or_else(|| {
            input_err(
                "coefficients",
                format!("unknown coefficients `{c}`; use lighthill or gray-hancock"),
            )
        })?;
    }
    Ok(l)
}

/// `cfg`: a preset name (str) or a config dict.
pub(crate) fn loaded(cfg: &Bound<'_, PyAny>) -> PyResult<Loaded> {
    let source = if let Ok(name) = cfg.extract::<String>() {
        // A path is not a preset name: point to `load` instead of listing presets.
        let looks_like_path = name.ends_with(".toml")
            || name.contains('/')
            || name.contains(std::path::MAIN_SEPARATOR)
            || std::path::Path::new(&name).is_file();
        if looks_like_path && heliswim::config::presets::get(&name).is_err() {
            return Err(input_err(
                "cfg",
                format!(
                    "`{name}` is a file, not a preset name: read it with heliswim.load(\"{name}\") and pass the dict"
                ),
            ));
        }
        Source::Preset(name)
    } else if cfg.is_instance_of::<PyDict>() {
        Source::Config(Box::new(config_of(cfg)?), "config dict".into())
    } else {
        return Err(input_err("cfg", "give a preset name or a config dict"));
    };
    let l = app::load(&source, &Overrides::default()).map_err(to_py)?;
    if let Some(w) = l.config.unit_slip() {
        let py = cfg.py();
        let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
        let message = std::ffi::CString::new(w).unwrap_or_default();
        // Level 2: the user's call, through the package's Python wrapper.
        PyErr::warn(py, &category, &message, 2)?;
    }
    Ok(l)
}

/// A serialisable value → plain Python objects (dicts, lists, floats, str,
/// None) by its serde form, the same keys and values as its JSON.
pub(crate) fn plain<'py, T: serde::Serialize>(
    py: Python<'py>,
    r: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let v = pythonize::pythonize(py, r).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    lists(py, v)
}

/// Tuples (serde's fixed-size arrays) as lists, as in the JSON.
pub(crate) fn lists<'py>(py: Python<'py>, v: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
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
pub(crate) fn sequence<'py>(v: &Bound<'py, PyAny>) -> Option<Vec<Bound<'py, PyAny>>> {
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
pub(crate) fn numeric_shape(v: &Bound<'_, PyAny>) -> Option<Vec<usize>> {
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

pub(crate) fn flatten_into(v: &Bound<'_, PyAny>, out: &mut Vec<f64>) -> PyResult<()> {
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
pub(crate) fn with_arrays<'py>(
    py: Python<'py>,
    v: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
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
pub(crate) fn report<T: serde::Serialize>(py: Python<'_>, r: &T) -> PyResult<Py<PyAny>> {
    let v = pythonize::pythonize(py, r).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(with_arrays(py, v)?.unbind())
}

pub(crate) fn parse_solver(
    s: Option<&str>,
) -> PyResult<Option<heliswim::hydro::bem::fast::Solver>> {
    s.map(|s| heliswim::hydro::bem::fast::Solver::parse("solver", s))
        .transpose()
        .map_err(to_py)
}

pub(crate) fn overrides(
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
