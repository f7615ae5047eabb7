//! The exception hierarchy of `adcs`, and the conversion of Rust errors into it.
//!
//! ```text
//! AdcsError(Exception)                 base of every error raised by adcs
//! ├── ConfigError(AdcsError, ValueError)   a configuration rejected by a Rust `XConfig::new`
//! │                                        (attributes `field`, `allowed`, `kind`)
//! ├── InputError(AdcsError, ValueError)    a bad argument: wrong shape, NaN/Inf, degenerate quaternion
//! ├── ScenarioError(AdcsError, ValueError) a bad scenario (unknown key, bad value); for adcs.simulate
//! └── SimulationError(AdcsError, RuntimeError) a run that failed after starting
//! ```
//!
//! The classes are created once per interpreter with `type(name, bases, ns)` because an exception with two
//! bases (`AdcsError` and `ValueError`) cannot be declared with `create_exception!`.

use adcs_core::ConfigError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// One exception class, created on first use.
struct ExcType {
    name: &'static str,
    doc: &'static str,
    cell: PyOnceLock<Py<PyType>>,
}

static ADCS_ERROR: ExcType = ExcType {
    name: "AdcsError",
    doc: "Base class of every error raised by adcs.",
    cell: PyOnceLock::new(),
};
static CONFIG_ERROR: ExcType = ExcType {
    name: "ConfigError",
    doc: "A configuration rejected by the Rust constructor. Attributes: `field` (the offending field, as \
          named in Rust), `allowed` (the allowed range, or None), `kind` ('non_finite', 'out_of_range', \
          'inconsistent').",
    cell: PyOnceLock::new(),
};
static INPUT_ERROR: ExcType = ExcType {
    name: "InputError",
    doc: "A bad argument: wrong shape, NaN or Inf, a quaternion of zero norm. The message names the \
          argument (and the row of a batch).",
    cell: PyOnceLock::new(),
};
static SCENARIO_ERROR: ExcType = ExcType {
    name: "ScenarioError",
    doc: "A scenario that cannot be used: unknown key, missing or out-of-range value. Attribute `field`: \
          the dotted scenario field (`actuators.max_dipole_am2`) when one is at fault, else None.",
    cell: PyOnceLock::new(),
};
static SIMULATION_ERROR: ExcType = ExcType {
    name: "SimulationError",
    doc: "A simulation that failed after it started (I/O, numerical blow-up).",
    cell: PyOnceLock::new(),
};

fn make(py: Python<'_>, e: &ExcType, bases: Vec<Bound<'_, PyAny>>) -> PyResult<Py<PyType>> {
    let ns = PyDict::new(py);
    ns.set_item("__module__", "adcs")?;
    ns.set_item("__doc__", e.doc)?;
    let ty = py
        .get_type::<PyType>()
        .call1((e.name, PyTuple::new(py, bases)?, ns))?;
    Ok(ty.cast_into::<PyType>()?.unbind())
}

fn get<'py>(py: Python<'py>, e: &'static ExcType) -> PyResult<Bound<'py, PyType>> {
    let ty = e.cell.get_or_try_init(py, || {
        let bases: Vec<Bound<'_, PyAny>> = match e.name {
            "AdcsError" => vec![py.get_type::<pyo3::exceptions::PyException>().into_any()],
            "SimulationError" => vec![
                get(py, &ADCS_ERROR)?.into_any(),
                py.get_type::<pyo3::exceptions::PyRuntimeError>().into_any(),
            ],
            _ => vec![
                get(py, &ADCS_ERROR)?.into_any(),
                py.get_type::<pyo3::exceptions::PyValueError>().into_any(),
            ],
        };
        make(py, e, bases)
    })?;
    Ok(ty.bind(py).clone())
}

/// Adds every exception class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    for e in [
        &ADCS_ERROR,
        &CONFIG_ERROR,
        &INPUT_ERROR,
        &SCENARIO_ERROR,
        &SIMULATION_ERROR,
    ] {
        m.add(e.name, get(py, e)?)?;
    }
    Ok(())
}

/// Builds an exception instance of `e` with message `msg` and extra attributes.
fn raise(
    py: Python<'_>,
    e: &'static ExcType,
    msg: String,
    attrs: &[(&str, Option<&str>)],
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let inst = get(py, e)?.call1((msg.clone(),))?;
        if e.name == "ScenarioError" {
            inst.setattr("field", None::<&str>)?;
        }
        for (k, v) in attrs {
            inst.setattr(*k, *v)?;
        }
        Ok(PyErr::from_value(inst))
    };
    // If building the exception itself fails (out of memory), fall back to a plain ValueError.
    build().unwrap_or_else(|_| pyo3::exceptions::PyValueError::new_err(msg))
}

/// `InputError(msg)`.
pub fn input_error(py: Python<'_>, msg: impl Into<String>) -> PyErr {
    raise(py, &INPUT_ERROR, msg.into(), &[])
}

/// `ScenarioError(msg)` (for the simulation wrappers).
pub fn scenario_error(py: Python<'_>, msg: impl Into<String>) -> PyErr {
    raise(py, &SCENARIO_ERROR, msg.into(), &[])
}

/// `ScenarioError(msg)` whose attribute `field` holds the dotted scenario field (`actuators.max_dipole_am2`).
pub fn scenario_field_error(py: Python<'_>, msg: impl Into<String>, field: &str) -> PyErr {
    raise(py, &SCENARIO_ERROR, msg.into(), &[("field", Some(field))])
}

/// `SimulationError(msg)` (for the simulation wrappers).
pub fn simulation_error(py: Python<'_>, msg: impl Into<String>) -> PyErr {
    raise(py, &SIMULATION_ERROR, msg.into(), &[])
}

/// The Rust [`ConfigError`] as `adcs.ConfigError`, message `"<Class>: <Rust message>"`, with the field
/// and allowed range as attributes.
pub fn config_error(py: Python<'_>, context: &str, e: ConfigError) -> PyErr {
    let msg = if context.is_empty() {
        e.to_string()
    } else {
        format!("{context}: {e}")
    };
    let (kind, field, allowed) = match e {
        ConfigError::NonFinite(f) => ("non_finite", f, None),
        ConfigError::OutOfRange { field, allowed } => ("out_of_range", field, Some(allowed)),
        ConfigError::Inconsistent(w) => ("inconsistent", w, None),
    };
    raise(
        py,
        &CONFIG_ERROR,
        msg,
        &[
            ("field", Some(field)),
            ("allowed", allowed),
            ("kind", Some(kind)),
        ],
    )
}

/// Extension trait: `result.cfg(py, "BdotConfig")?` turns a core `ConfigError` into `adcs.ConfigError`.
pub trait ConfigResultExt<T> {
    /// Converts the error, prefixing `context` (usually the Rust config type name).
    fn cfg(self, py: Python<'_>, context: &str) -> PyResult<T>;
}

impl<T> ConfigResultExt<T> for Result<T, ConfigError> {
    fn cfg(self, py: Python<'_>, context: &str) -> PyResult<T> {
        self.map_err(|e| config_error(py, context, e))
    }
}
