//! `adcs_core::params` → `adcs.params`: the flight cycle's parameter table (ids, ranges, patches, the
//! CRC-protected byte image) and its validation into the flight configuration.

use crate::errors::{config_error, input_error};
use adcs_core::params::{INFO, Kind, ParamTable as CoreTable, TableError};
use numpy::{PyArray1, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

/// The flight cycle's parameter table: one float per stable id (`adcs.params.info()` lists id, name,
/// unit, kind, range, default and meaning). `ParamTable()` is the default (seed A's 3U CubeSat at 10 Hz);
/// `set(key, value)` patches one parameter by id or name and raises `ConfigError` naming it and its
/// range; `to_bytes()` / `ParamTable.from_bytes(data)` are the versioned, CRC-32 image for non-volatile
/// storage; `validate(precision)` builds the flight configuration and raises `ConfigError` if the cycle
/// refuses the table.
#[pyclass(module = "adcs.params", name = "ParamTable")]
#[derive(Clone)]
pub struct ParamTable {
    inner: CoreTable,
}

fn id_of(py: Python<'_>, key: &Bound<'_, PyAny>) -> PyResult<u16> {
    if let Ok(name) = key.extract::<String>() {
        return INFO
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.id)
            .ok_or_else(|| input_error(py, format!("no parameter is named {name:?}")));
    }
    let id: i64 = key
        .extract()
        .map_err(|_| input_error(py, "`key` must be a parameter id (int) or name (str)"))?;
    u16::try_from(id)
        .ok()
        .filter(|i| usize::from(*i) < INFO.len())
        .ok_or_else(|| {
            input_error(
                py,
                format!("no parameter has id {id}; ids are 0..={}", INFO.len() - 1),
            )
        })
}

fn table_error(py: Python<'_>, e: TableError) -> PyErr {
    match e {
        TableError::Param(r) => input_error(py, r.to_string()),
        TableError::Config { part, source } => {
            let name = INFO.get(part as usize).map_or("?", |i| i.name);
            config_error(py, &format!("ParamTable (from `{name}`)"), source)
        }
    }
}

#[pymethods]
impl ParamTable {
    #[new]
    fn new() -> Self {
        Self {
            inner: CoreTable::DEFAULT,
        }
    }

    /// The value of a parameter, by id (int) or name (str).
    fn __getitem__(&self, py: Python<'_>, key: &Bound<'_, PyAny>) -> PyResult<f64> {
        let id = id_of(py, key)?;
        Ok(self.inner.get(id).unwrap_or(f64::NAN))
    }

    /// Sets one parameter (by id or name) if within its kind and range; else raises `InputError` naming
    /// the id, the value and the range, and leaves the table unchanged.
    fn set(&mut self, py: Python<'_>, key: &Bound<'_, PyAny>, value: f64) -> PyResult<()> {
        let id = id_of(py, key)?;
        self.inner
            .set(id, value)
            .map_err(|r| input_error(py, r.to_string()))
    }

    /// Every value in id order, shape (n,).
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.values().to_pyarray(py)
    }

    /// The versioned, CRC-32 protected byte image (little-endian; layout in `crates/adcs-core/README.md`).
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.inner.to_bytes())
    }

    /// The table of a byte image; raises `InputError` with the reason (length, magic, version, count, CRC
    /// or a value out of range).
    #[staticmethod]
    fn from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        CoreTable::from_bytes(data)
            .map(|inner| Self { inner })
            .map_err(|e| input_error(py, e.to_string()))
    }

    /// Builds the flight configuration in `precision` (`"f32"`, the flight scalar, or `"f64"`); raises
    /// `ConfigError` if the cycle refuses the table (an inconsistency between parameters).
    #[pyo3(signature = (precision = "f32"))]
    fn validate(&self, py: Python<'_>, precision: &str) -> PyResult<()> {
        match crate::precision::Precision::parse(py, precision)? {
            crate::precision::Precision::F32 => self.inner.fsw_config::<f32>().map(|_| ()),
            crate::precision::Precision::F64 => self.inner.fsw_config::<f64>().map(|_| ()),
        }
        .map_err(|e| table_error(py, e))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __len__(&self) -> usize {
        INFO.len()
    }
}

/// Every parameter's metadata in id order, as dicts with keys `id`, `name`, `unit`, `kind` (`"real"`,
/// `"count"`, `"flag"`, `"choice"`), `min`, `max`, `default`, `doc` (`adcs.params.info()` makes it a
/// DataFrame).
#[pyfunction]
fn params_info(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for p in INFO.iter() {
        let d = PyDict::new(py);
        d.set_item("id", p.id)?;
        d.set_item("name", p.name)?;
        d.set_item("unit", p.unit)?;
        d.set_item(
            "kind",
            match p.kind {
                Kind::Real => "real",
                Kind::Count => "count",
                Kind::Flag => "flag",
                Kind::Choice => "choice",
            },
        )?;
        d.set_item("min", p.min)?;
        d.set_item("max", p.max)?;
        d.set_item("default", p.default)?;
        d.set_item("doc", p.doc)?;
        list.append(d)?;
    }
    Ok(list)
}

/// Registers the parameter-table class and function.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ParamTable>()?;
    m.add_function(wrap_pyfunction!(params_info, m)?)?;
    Ok(())
}
