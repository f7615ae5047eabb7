//! `AttitudePropagator`: the template of every stateful wrapper (a flight law, an estimator).
//!
//! Shape (mirrors the Rust law shape of DESIGN.md): the constructor validates the configuration with the
//! core's checks and raises `adcs.ConfigError` naming the field; the object owns the Rust config and
//! state; `step(...)` calls the Rust step once and cannot fail on values (NaN goes to the flight code,
//! which reports it in its status; here: `False`), only on a wrong shape; `precision="f32"` runs the flight
//! scalar type. State is read through properties returning numpy arrays.

use crate::arrays::vec3_any;
use crate::errors::{ConfigResultExt, input_error};
use adcs_core::Real;
use adcs_core::error::check;
use adcs_core::math::{propagate, quat};
use nalgebra::{UnitQuaternion, Vector3};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;

/// Config + state of one scalar type.
#[derive(Clone, Copy)]
struct Core<T: Real> {
    dt_s: T,
    q: UnitQuaternion<T>,
    q0: UnitQuaternion<T>,
}

impl<T: Real> Core<T> {
    fn step(&mut self, omega_b: [f64; 3]) -> bool {
        let [x, y, z] = omega_b;
        let w = Vector3::new(T::lit(x), T::lit(y), T::lit(z));
        propagate::propagate(&mut self.q, &w, self.dt_s)
    }

    fn q_wxyz(&self) -> [f64; 4] {
        quat::to_wxyz(&self.q).map(|c| c.to_f64())
    }
}

#[derive(Clone, Copy)]
enum Inner {
    F32(Core<f32>),
    F64(Core<f64>),
}

fn core_of<T: Real>(dt_s: f64, q0: [f64; 4]) -> Option<Core<T>> {
    let [w, x, y, z] = q0;
    let q = quat::from_wxyz(T::lit(w), T::lit(x), T::lit(y), T::lit(z))?;
    Some(Core {
        dt_s: T::lit(dt_s),
        q,
        q0: q,
    })
}

/// Fixed-step attitude propagator: `q_ib ← q_ib ⊗ exp(½ ω_b dt)` per `step(omega_b)` (the Rust
/// `math::propagate::propagate`), holding `dt_s` and the attitude. `precision` is `"f64"` or `"f32"`
/// (the flight scalar type).
#[pyclass(module = "adcs", name = "AttitudePropagator")]
pub struct AttitudePropagator {
    inner: Inner,
    steps: u64,
}

fn parse_q(py: Python<'_>, q0: Option<&Bound<'_, PyAny>>) -> PyResult<[f64; 4]> {
    let Some(obj) = q0 else {
        return Ok([1.0, 0.0, 0.0, 0.0]);
    };
    let arr = crate::arrays::to_f64_array(obj, "q0")?;
    let ro = arr.try_readonly()?;
    let v = ro.as_array();
    let mut it = v.iter().copied();
    match (v.shape(), it.next(), it.next(), it.next(), it.next()) {
        ([4], Some(w), Some(x), Some(y), Some(z)) => Ok([w, x, y, z]),
        _ => Err(input_error(
            py,
            format!("`q0` must have shape (4,); got {:?}", v.shape()),
        )),
    }
}

#[pymethods]
impl AttitudePropagator {
    #[new]
    #[pyo3(signature = (dt_s, q0 = None, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        dt_s: f64,
        q0: Option<&Bound<'_, PyAny>>,
        precision: &str,
    ) -> PyResult<Self> {
        check::positive(dt_s, "dt_s").cfg(py, "AttitudePropagator")?;
        let q = parse_q(py, q0)?;
        let bad_q = || input_error(py, "`q0` is not a finite quaternion of nonzero norm");
        let inner = match precision {
            "f64" => Inner::F64(core_of::<f64>(dt_s, q).ok_or_else(bad_q)?),
            "f32" => Inner::F32(core_of::<f32>(dt_s, q).ok_or_else(bad_q)?),
            other => {
                return Err(input_error(
                    py,
                    format!("`precision` must be \"f64\" or \"f32\"; got {other:?}"),
                ));
            }
        };
        Ok(Self { inner, steps: 0 })
    }

    /// Advances one step with body rate `omega_b` (rad/s, 3 floats). Returns False (state unchanged) for
    /// a non-finite rate, as the Rust function does.
    #[pyo3(signature = (omega_b))]
    fn step(&mut self, omega_b: &Bound<'_, PyAny>) -> PyResult<bool> {
        let w = vec3_any(omega_b, "omega_b")?;
        let ok = match &mut self.inner {
            Inner::F32(c) => c.step(w),
            Inner::F64(c) => c.step(w),
        };
        self.steps += u64::from(ok);
        Ok(ok)
    }

    /// Restores the initial attitude and the step count.
    fn reset(&mut self) {
        match &mut self.inner {
            Inner::F32(c) => c.q = c.q0,
            Inner::F64(c) => c.q = c.q0,
        }
        self.steps = 0;
    }

    /// Current attitude `q_ib`, scalar first, shape (4,).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let q = match &self.inner {
            Inner::F32(c) => c.q_wxyz(),
            Inner::F64(c) => c.q_wxyz(),
        };
        PyArray1::from_slice(py, &q)
    }

    /// Fixed step (s).
    #[getter]
    fn dt_s(&self) -> f64 {
        match &self.inner {
            Inner::F32(c) => c.dt_s.to_f64(),
            Inner::F64(c) => c.dt_s,
        }
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            Inner::F32(_) => "f32",
            Inner::F64(_) => "f64",
        }
    }

    /// Number of successful steps since construction or `reset()`.
    #[getter]
    fn steps(&self) -> u64 {
        self.steps
    }

    fn __repr__(&self) -> String {
        format!(
            "AttitudePropagator(dt_s={}, precision='{}', steps={})",
            self.dt_s(),
            self.precision(),
            self.steps
        )
    }
}

/// Adds the class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<AttitudePropagator>()
}
