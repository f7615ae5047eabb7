//! Wrappers of `adcs_core::control` and `adcs_core::actuation` (branch `control`): the `Status` bits,
//! `DipoleCommand`, the B-dot law as a stateful class, and dipole allocation (seed B eqs. (5)–(7)) as a
//! function. Laws follow the `propagator.rs` template: config validated once (→ `adcs.ConfigError`),
//! state owned by the object, `step` never fails on values (NaN goes to the flight code, which zeroes the
//! command and sets a status bit), `precision="f32"` runs the flight scalar type.

use crate::arrays::vec3_any;
use crate::errors::{ConfigResultExt, input_error};
use adcs_core::Real;
use adcs_core::actuation::dipole::{self, DipoleConfig};
use adcs_core::actuation::{DipoleCommand as CoreDipoleCommand, MagSample};
use adcs_core::control::Status;
use adcs_core::control::bdot::{self, BdotConfig, BdotState, DifferentiatorConfig};
use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Names and bits of `control::Status` (`adcs.control.Status` is built from this).
const STATUS_BITS: &[(&str, Status)] = &[
    ("ATTITUDE_INVALID", Status::ATTITUDE_INVALID),
    ("RATE_INVALID", Status::RATE_INVALID),
    ("REFERENCE_INVALID", Status::REFERENCE_INVALID),
    ("FIELD_INVALID", Status::FIELD_INVALID),
    ("FIELD_WEAK", Status::FIELD_WEAK),
    ("SUN_INVALID", Status::SUN_INVALID),
    ("MOMENTUM_INVALID", Status::MOMENTUM_INVALID),
    ("DEMAND_INVALID", Status::DEMAND_INVALID),
    ("STALE", Status::STALE),
    ("NOT_READY", Status::NOT_READY),
    ("MEASURING", Status::MEASURING),
    ("SATURATED", Status::SATURATED),
    ("INTEGRATOR_HELD", Status::INTEGRATOR_HELD),
    ("ROD_FAILED", Status::ROD_FAILED),
    ("GEOMETRY_DEGENERATE", Status::GEOMETRY_DEGENERATE),
    ("ZEROED", Status::ZEROED),
    ("DEGRADED", Status::DEGRADED),
    ("OVERFLOW", Status::OVERFLOW),
    ("SENSOR_FAILED", Status::SENSOR_FAILED),
];

/// The status bits of `adcs_core::control::Status` as `{name: bit}`.
#[pyfunction]
pub fn control_status_bits(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (name, s) in STATUS_BITS {
        d.set_item(*name, s.bits())?;
    }
    Ok(d)
}

fn v3<T: Real>(v: [f64; 3]) -> Vector3<T> {
    let [x, y, z] = v;
    Vector3::new(T::lit(x), T::lit(y), T::lit(z))
}

fn to_f64<T: Real>(v: &Vector3<T>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

/// A dipole command: `dipole_b_am2` (A·m², body frame, shape (3,)) and `status` (bits of
/// `adcs.control.Status`; 0 is OK).
#[pyclass(module = "adcs", name = "DipoleCommand", frozen)]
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

    /// Dipole (A·m²), body frame.
    pub(crate) fn dipole(&self) -> [f64; 3] {
        self.dipole
    }

    /// Status bits.
    pub(crate) fn status_bits(&self) -> u32 {
        self.status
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

#[derive(Clone, Copy)]
struct BdotCore<T: Real> {
    cfg: BdotConfig<T>,
    state: BdotState<T>,
}

fn bdot_core<T: Real>(
    py: Python<'_>,
    gain_nms: f64,
    max_dipole_b_am2: [f64; 3],
    min_field_t: f64,
    dt_s: f64,
    filter_tau_s: f64,
    max_gap_samples: u32,
) -> PyResult<BdotCore<T>> {
    let alloc = DipoleConfig::new(v3::<T>(max_dipole_b_am2), T::lit(min_field_t))
        .cfg(py, "DipoleConfig")?;
    let diff = DifferentiatorConfig::new(T::lit(dt_s), T::lit(filter_tau_s), max_gap_samples)
        .cfg(py, "DifferentiatorConfig")?;
    let cfg = BdotConfig::new(T::lit(gain_nms), alloc, diff).cfg(py, "BdotConfig")?;
    Ok(BdotCore {
        cfg,
        state: BdotState::default(),
    })
}

#[derive(Clone, Copy)]
enum BdotInner {
    F32(BdotCore<f32>),
    F64(BdotCore<f64>),
}

/// B-dot detumbling law (`adcs_core::control::bdot`): filtered finite difference of the field, dipole
/// `m = −k·Ḃ⊥/|B|²` limited per axis. `step(b_field_b_t, valid=True)` takes one magnetometer sample (T,
/// body frame) every `dt_s` and returns a `DipoleCommand`.
#[pyclass(module = "adcs", name = "Bdot")]
pub struct Bdot {
    inner: BdotInner,
}

#[pymethods]
impl Bdot {
    #[new]
    #[pyo3(signature = (gain_nms, max_dipole_b_am2, min_field_t, dt_s, filter_tau_s = 0.0, max_gap_samples = 0, *, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        gain_nms: f64,
        max_dipole_b_am2: &Bound<'_, PyAny>,
        min_field_t: f64,
        dt_s: f64,
        filter_tau_s: f64,
        max_gap_samples: u32,
        precision: &str,
    ) -> PyResult<Self> {
        let lim = vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?;
        let a = (
            gain_nms,
            lim,
            min_field_t,
            dt_s,
            filter_tau_s,
            max_gap_samples,
        );
        let inner = match precision {
            "f64" => BdotInner::F64(bdot_core(py, a.0, a.1, a.2, a.3, a.4, a.5)?),
            "f32" => BdotInner::F32(bdot_core(py, a.0, a.1, a.2, a.3, a.4, a.5)?),
            other => {
                return Err(input_error(
                    py,
                    format!("`precision` must be \"f64\" or \"f32\"; got {other:?}"),
                ));
            }
        };
        Ok(Self { inner })
    }

    /// One step on one magnetometer sample; never fails on values (NaN or `valid=False` → zero dipole and
    /// a status bit).
    #[pyo3(signature = (b_field_b_t, valid = true))]
    fn step(&mut self, b_field_b_t: &Bound<'_, PyAny>, valid: bool) -> PyResult<DipoleCommand> {
        let b = vec3_any(b_field_b_t, "b_field_b_t")?;
        Ok(match &mut self.inner {
            BdotInner::F32(c) => {
                let mag = MagSample {
                    b_field_b_t: v3::<f32>(b),
                    valid,
                };
                DipoleCommand::of(&bdot::step(&c.cfg, &mut c.state, &mag))
            }
            BdotInner::F64(c) => {
                let mag = MagSample {
                    b_field_b_t: v3::<f64>(b),
                    valid,
                };
                DipoleCommand::of(&bdot::step(&c.cfg, &mut c.state, &mag))
            }
        })
    }

    /// Forgets the previous sample (the next step is NOT_READY again).
    fn reset(&mut self) {
        match &mut self.inner {
            BdotInner::F32(c) => c.state = BdotState::default(),
            BdotInner::F64(c) => c.state = BdotState::default(),
        }
    }

    /// The filtered field derivative Ḃ (T/s, body frame) held in the state.
    #[getter]
    fn bdot_b_t_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = match &self.inner {
            BdotInner::F32(c) => to_f64(&c.state.diff.bdot_b_t_s),
            BdotInner::F64(c) => to_f64(&c.state.diff.bdot_b_t_s),
        };
        PyArray1::from_slice(py, &v)
    }

    /// Gain k (N·m·s).
    #[getter]
    fn gain_nms(&self) -> f64 {
        match &self.inner {
            BdotInner::F32(c) => c.cfg.gain_nms().to_f64(),
            BdotInner::F64(c) => c.cfg.gain_nms(),
        }
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            BdotInner::F32(_) => "f32",
            BdotInner::F64(_) => "f64",
        }
    }
}

/// B-dot gain of Avanzini & Giulietti (2012), `k = 2 ω_orb (1 + sin ξ_m) J_min` (N·m·s).
#[pyfunction]
#[pyo3(signature = (orbit_rate_rad_s, geomag_inclination_rad, j_min_kgm2))]
pub fn control_avanzini_giulietti_gain(
    py: Python<'_>,
    orbit_rate_rad_s: f64,
    geomag_inclination_rad: f64,
    j_min_kgm2: f64,
) -> PyResult<f64> {
    bdot::avanzini_giulietti_gain(orbit_rate_rad_s, geomag_inclination_rad, j_min_kgm2)
        .cfg(py, "avanzini_giulietti_gain")
}

/// Dipole allocation of seed B eqs. (5)–(7) (`actuation::dipole::allocate`): torque demand `torque_b_nm`
/// and field `b_field_b_t` → `DipoleCommand` with `L = B × u / |B|²`, per-axis limits, minimum-|B| guard.
#[pyfunction]
#[pyo3(signature = (torque_b_nm, b_field_b_t, max_dipole_b_am2, min_field_t, valid = true))]
pub fn actuation_allocate(
    py: Python<'_>,
    torque_b_nm: &Bound<'_, PyAny>,
    b_field_b_t: &Bound<'_, PyAny>,
    max_dipole_b_am2: &Bound<'_, PyAny>,
    min_field_t: f64,
    valid: bool,
) -> PyResult<DipoleCommand> {
    let u = vec3_any(torque_b_nm, "torque_b_nm")?;
    let b = vec3_any(b_field_b_t, "b_field_b_t")?;
    let lim = vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?;
    let cfg = DipoleConfig::new(v3::<f64>(lim), min_field_t).cfg(py, "DipoleConfig")?;
    let mag = MagSample {
        b_field_b_t: v3::<f64>(b),
        valid,
    };
    Ok(DipoleCommand::of(&dipole::allocate(
        &cfg,
        &v3::<f64>(u),
        &mag,
    )))
}

/// Adds the classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<DipoleCommand>()?;
    m.add_class::<Bdot>()?;
    m.add_function(wrap_pyfunction!(control_status_bits, m)?)?;
    m.add_function(wrap_pyfunction!(control_avanzini_giulietti_gain, m)?)?;
    m.add_function(wrap_pyfunction!(actuation_allocate, m)?)?;
    Ok(())
}
