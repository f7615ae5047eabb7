//! Wrappers of `adcs_core::actuation` (Python `adcs.actuation`): the `DipoleCommand` every magnetorquer
//! law returns, dipole allocation of seed B eqs. (5)–(7) (`dipole::allocate`), the rod drive (dipole →
//! per-rod current and PWM duty, vectorised over dipoles) and the rod health monitor.
//!
//! Configs are validated once (→ `adcs.ConfigError` naming the field); a step never fails on values (NaN
//! goes to the flight code, which zeroes the command and sets a status bit).

use crate::arrays::{Col, arg_nonfinite, fixed, map, split, vec3_any};
use crate::convert::{mag, opt_vec3, put, to_f64, v3};
use crate::errors::ConfigResultExt;
use crate::precision::{Prec, prec, prec_new};
use adcs_core::Real;
use adcs_core::actuation::DipoleCommand as CoreDipoleCommand;
use adcs_core::actuation::dipole::{self, DipoleConfig};
use adcs_core::actuation::rod_drive::{self, RodConfig};
use adcs_core::actuation::rod_monitor::{self, RodMonitorConfig, RodMonitorInput, RodMonitorState};
use adcs_core::control::Status;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A dipole command: `dipole_b_am2` (A·m², body frame, shape (3,)) and `status` (bits of
/// `adcs.control.Status`; 0 is OK).
#[pyclass(module = "adcs.actuation", name = "DipoleCommand", frozen)]
pub struct DipoleCommand {
    dipole: [f64; 3],
    status: u32,
}

impl DipoleCommand {
    pub(crate) fn of<T: Real>(c: &CoreDipoleCommand<T>) -> Self {
        Self {
            dipole: to_f64(&c.dipole_b_am2),
            status: c.status.bits(),
        }
    }

    /// The command in the flight type (f64).
    pub(crate) fn core(&self) -> CoreDipoleCommand<f64> {
        CoreDipoleCommand {
            dipole_b_am2: v3(self.dipole),
            status: Status(self.status),
        }
    }
}

#[pymethods]
impl DipoleCommand {
    /// A command built by hand (e.g. to feed `adcs.control.time_sharing_gate`): `dipole_b_am2` (3,) and
    /// the status bits.
    #[new]
    #[pyo3(signature = (dipole_b_am2, status = 0))]
    fn new(dipole_b_am2: &Bound<'_, PyAny>, status: u32) -> PyResult<Self> {
        Ok(Self {
            dipole: vec3_any(dipole_b_am2, "dipole_b_am2")?,
            status,
        })
    }

    /// Dipole (A·m²), body frame.
    #[getter]
    fn dipole_b_am2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.dipole)
    }

    /// Status bits (0 = OK).
    #[getter]
    fn status(&self) -> u32 {
        self.status
    }

    fn __repr__(&self) -> String {
        let [x, y, z] = self.dipole;
        format!(
            "DipoleCommand(dipole_b_am2=[{x:e}, {y:e}, {z:e}], status={:#x})",
            self.status
        )
    }
}

/// Dipole allocation of seed B eqs. (5)–(7) (`actuation::dipole::allocate`): torque demand `torque_b_nm`
/// and field `b_field_b_t` (`None`: no trusted field) → `DipoleCommand` with `L = B × u / |B|²`, per-axis
/// limits, minimum-|B| guard.
#[pyfunction]
#[pyo3(signature = (torque_b_nm, b_field_b_t, max_dipole_b_am2, min_field_t))]
pub fn actuation_allocate(
    py: Python<'_>,
    torque_b_nm: &Bound<'_, PyAny>,
    b_field_b_t: Option<&Bound<'_, PyAny>>,
    max_dipole_b_am2: &Bound<'_, PyAny>,
    min_field_t: f64,
) -> PyResult<DipoleCommand> {
    let u = vec3_any(torque_b_nm, "torque_b_nm")?;
    let b = opt_vec3(b_field_b_t, "b_field_b_t")?;
    let lim = vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?;
    let cfg = DipoleConfig::new(v3::<f64>(lim), min_field_t).cfg(py, "DipoleConfig")?;
    Ok(DipoleCommand::of(&dipole::allocate(
        &cfg,
        &v3::<f64>(u),
        &mag(b),
    )))
}

// --- rod drive ----------------------------------------------------------------------------------------

fn rod_row<T: Real>(cfg: &RodConfig<T>, m: [f64; 3], failed: [bool; 3], out: &mut [f64]) {
    let c = rod_drive::drive(cfg, &v3(m), failed);
    put(
        out,
        to_f64(&c.current_a)
            .into_iter()
            .chain(to_f64(&c.duty))
            .chain(std::iter::once(f64::from(c.status.bits()))),
    );
}

/// Rod drive (`adcs_core::actuation::rod_drive`): three rods along the body axes with the linear model
/// `m_k = gain_am2_per_a[k] · i_k` and `|i_k| ≤ max_current_a[k]`. `step(dipole_b_am2, failed=...)` (one
/// dipole (3,) or a batch (..., 3); stateless) returns `{"current_a", "duty", "status"}`.
#[pyclass(module = "adcs.actuation", name = "RodDrive")]
pub struct RodDrive {
    inner: Prec<RodConfig<f32>, RodConfig<f64>>,
}

#[pymethods]
impl RodDrive {
    #[new]
    #[pyo3(signature = (gain_am2_per_a, max_current_a, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        gain_am2_per_a: &Bound<'_, PyAny>,
        max_current_a: &Bound<'_, PyAny>,
        precision: &str,
    ) -> PyResult<Self> {
        let g = vec3_any(gain_am2_per_a, "gain_am2_per_a")?;
        let i = vec3_any(max_current_a, "max_current_a")?;
        let inner = prec_new!(py, precision, |T| RodConfig::<T>::new(v3(g), v3(i))
            .cfg(py, "RodConfig")?);
        Ok(Self { inner })
    }

    /// `rod_drive::drive` on each dipole (A·m², body; NaN passes to the flight code, which reports
    /// `DEMAND_INVALID`); `failed[k]` forces rod `k` off (`ROD_FAILED`). Returns `current_a` (A) and `duty`
    /// (in [−1, 1]) of the input's shape and `status` (an int, or an int array of the batch shape).
    #[pyo3(signature = (dipole_b_am2, failed = (false, false, false)))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        dipole_b_am2: &Bound<'py, PyAny>,
        failed: (bool, bool, bool),
    ) -> PyResult<Bound<'py, PyDict>> {
        let failed = [failed.0, failed.1, failed.2];
        let inner = self.inner;
        let mapped = map(
            py,
            [arg_nonfinite(dipole_b_am2, "dipole_b_am2", &[3])],
            &[7],
            |[m], out: &mut [f64]| {
                let m = fixed::<3>(m)?;
                prec!(&inner, |c| rod_row(c, m, failed, out));
                Ok(())
            },
        )?;
        split(
            py,
            mapped,
            &[
                ("current_a", Col::F(3)),
                ("duty", Col::F(3)),
                ("status", Col::U),
            ],
        )
    }

    /// Largest dipole per axis `g_k · i_max,k` (A·m²): the limit to give the dipole allocation.
    #[getter]
    fn max_dipole_b_am2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = prec!(&self.inner, |c| to_f64(&c.max_dipole_b_am2()));
        PyArray1::from_slice(py, &v)
    }

    /// Maximum currents (A).
    #[getter]
    fn max_current_a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = prec!(&self.inner, |c| to_f64(&c.max_current_a()));
        PyArray1::from_slice(py, &v)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

// --- rod monitor --------------------------------------------------------------------------------------

/// Rod health monitor (`adcs_core::actuation::rod_monitor`): rod `k` is declared failed (latched) when
/// `|i_sensed,k − m_k/g_k| > abs_tol_a + rel_tol·|m_k/g_k|` for `persistence_cycles` consecutive steps.
/// `step(driven_dipole_b_am2, sensed_current_a)` returns `{"failed", "newly_failed", "status"}`; `clear()`
/// is the ground command that resets it.
#[pyclass(module = "adcs.actuation", name = "RodMonitor")]
pub struct RodMonitor {
    inner: Prec<RodMonitorConfig<f32>, RodMonitorConfig<f64>>,
    state: RodMonitorState,
}

#[pymethods]
impl RodMonitor {
    #[new]
    #[pyo3(signature = (gain_am2_per_a, abs_tol_a, rel_tol, persistence_cycles, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        gain_am2_per_a: &Bound<'_, PyAny>,
        abs_tol_a: f64,
        rel_tol: f64,
        persistence_cycles: u16,
        precision: &str,
    ) -> PyResult<Self> {
        let g = vec3_any(gain_am2_per_a, "gain_am2_per_a")?;
        let inner = prec_new!(py, precision, |T| RodMonitorConfig::<T>::new(
            v3(g),
            T::lit(abs_tol_a),
            T::lit(rel_tol),
            persistence_cycles
        )
        .cfg(py, "RodMonitorConfig")?);
        Ok(Self {
            inner,
            state: RodMonitorState::default(),
        })
    }

    /// One monitor step: the dipole the rods were driven at (A·m², body) and the coil currents sensed
    /// during that drive (A), or `None` if not read (`STALE`, no count changes).
    #[pyo3(signature = (driven_dipole_b_am2, sensed_current_a = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        driven_dipole_b_am2: &Bound<'py, PyAny>,
        sensed_current_a: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let m = vec3_any(driven_dipole_b_am2, "driven_dipole_b_am2")?;
        let i = opt_vec3(sensed_current_a, "sensed_current_a")?;
        let state = &mut self.state;
        let out = prec!(&self.inner, |c| rod_monitor::step(
            c,
            state,
            &RodMonitorInput {
                driven_dipole_b_am2: v3(m),
                sensed_current_a: i.map(v3),
            },
        ));
        let d = PyDict::new(py);
        let [a, b, c] = out.failed;
        d.set_item("failed", (a, b, c))?;
        let [a, b, c] = out.newly_failed;
        d.set_item("newly_failed", (a, b, c))?;
        d.set_item("status", out.status.bits())?;
        Ok(d)
    }

    /// The latched verdicts `(x, y, z)`.
    #[getter]
    fn failed(&self) -> (bool, bool, bool) {
        let [a, b, c] = self.state.failed();
        (a, b, c)
    }

    /// Clears every verdict and count (ground command).
    fn clear(&mut self) {
        self.state.clear();
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

/// Adds the classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<DipoleCommand>()?;
    m.add_class::<RodDrive>()?;
    m.add_class::<RodMonitor>()?;
    m.add_function(wrap_pyfunction!(actuation_allocate, m)?)?;
    Ok(())
}
