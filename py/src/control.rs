//! Wrappers of `adcs_core::control` (Python `adcs.control`): the `Status` bits and every control law as
//! a class holding its validated config (and state) with a `step(...)` that calls the flight code once:
//! * `Bdot` (`bdot`) with the Avanzini–Giulietti gain, `BdotBangBang` (`bdot_bang_bang`);
//! * `QuaternionFeedback` (`quaternion_feedback`) with the PD gain design;
//! * `Bcross` (`bcross`), `SunPointingSeedB` (`sun_pointing_seed_b`, seed B §B.5 laws (9)/(10)) with
//!   `s⊥`, `SafeSunSpin` (`safe_sun_spin`);
//! * `TimeSharing` with `Phase` and the gate (`time_sharing`), `MomentumManagement`
//!   (`momentum_management`).
//!
//! Configs are validated once (→ `adcs.ConfigError` naming the field); `step` never fails on values (NaN
//! goes to the flight code, which zeroes the command and sets a status bit); a measurement passed as
//! `None` reaches the flight code as invalid. `precision="f32"` runs the flight scalar type.

use crate::actuation::DipoleCommand;
use crate::arrays::vec3_any;
use crate::convert::{
    alloc, flagged, mag, mat3_any, opt_q4, opt_vec3, q_of, to_f64, v3, vec3_or_zero,
};
use crate::errors::{ConfigResultExt, input_error};
use crate::precision::{Prec, prec, prec_new};
use adcs_core::Real;
use adcs_core::control::Status;
use adcs_core::control::bcross::{self, BcrossConfig, BcrossInput};
use adcs_core::control::bdot::{self, BdotConfig, BdotState, DifferentiatorConfig};
use adcs_core::control::bdot_bang_bang::{self as bb, BangBangConfig, BangBangState};
use adcs_core::control::momentum_management::{self as mm, MomentumConfig, MomentumInput};
use adcs_core::control::quaternion_feedback::{
    self as qf, PdGains, TrackingConfig, TrackingInput, TrackingState,
};
use adcs_core::control::safe_sun_spin::{
    self, Axis, SafeSunSpinConfig, SafeSunSpinInput, SafeSunSpinParams,
};
use adcs_core::control::sun_pointing_seed_b::{
    self as spb, SeedBLaw, SunPointingConfig, SunPointingInput, SunPointingParams,
};
use adcs_core::control::time_sharing::{self as ts, TimeSharingConfig, TimeSharingState};
use nalgebra::{Matrix3, UnitQuaternion};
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

// --- B-dot --------------------------------------------------------------------------------------------

#[derive(Clone, Copy)]
struct BdotCore<T: Real> {
    cfg: BdotConfig<T>,
    state: BdotState<T>,
}

/// Config arguments of the two B-dot laws in f64.
struct DiffArgs {
    lim: [f64; 3],
    min_field_t: f64,
    dt_s: f64,
    tau: f64,
    gap: u32,
}

impl DiffArgs {
    fn diff<T: Real>(&self, py: Python<'_>) -> PyResult<DifferentiatorConfig<T>> {
        DifferentiatorConfig::new(T::lit(self.dt_s), T::lit(self.tau), self.gap).cfg(py, "Bdot")
    }
}

fn bdot_core<T: Real>(py: Python<'_>, gain_nms: f64, a: &DiffArgs) -> PyResult<BdotCore<T>> {
    let cfg = BdotConfig::new(
        T::lit(gain_nms),
        alloc(py, a.lim, a.min_field_t)?,
        a.diff(py)?,
    )
    .cfg(py, "Bdot")?;
    Ok(BdotCore {
        cfg,
        state: BdotState::default(),
    })
}

/// B-dot detumbling law (`adcs_core::control::bdot`): filtered finite difference of the field, dipole
/// `m = −k·Ḃ⊥/|B|²` limited per axis. `step(b_field_b_t)` takes one magnetometer sample (T, body frame;
/// `None` when not read or not trusted) every `dt_s` and returns a `DipoleCommand`.
#[pyclass(module = "adcs.control", name = "Bdot")]
pub struct Bdot {
    inner: Prec<BdotCore<f32>, BdotCore<f64>>,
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
        let a = DiffArgs {
            lim: vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?,
            min_field_t,
            dt_s,
            tau: filter_tau_s,
            gap: max_gap_samples,
        };
        let inner = prec_new!(py, precision, |T| bdot_core::<T>(py, gain_nms, &a)?);
        Ok(Self { inner })
    }

    /// One step on one magnetometer sample; never fails on values (NaN or `None` → zero dipole and a
    /// status bit).
    #[pyo3(signature = (b_field_b_t))]
    fn step(&mut self, b_field_b_t: Option<&Bound<'_, PyAny>>) -> PyResult<DipoleCommand> {
        let b = opt_vec3(b_field_b_t, "b_field_b_t")?;
        Ok(prec!(&mut self.inner, |c| DipoleCommand::of(&bdot::step(
            &c.cfg,
            &mut c.state,
            &mag(b)
        ))))
    }

    /// Forgets the previous sample (the next step is NOT_READY again).
    fn reset(&mut self) {
        prec!(&mut self.inner, |c| c.state = BdotState::default());
    }

    /// The filtered field derivative Ḃ (T/s, body frame) held in the state.
    #[getter]
    fn bdot_b_t_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = prec!(&self.inner, |c| to_f64(&c.state.diff.bdot_b_t_s));
        PyArray1::from_slice(py, &v)
    }

    /// Gain k (N·m·s).
    #[getter]
    fn gain_nms(&self) -> f64 {
        prec!(&self.inner, |c| c.cfg.gain_nms().to_f64())
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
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

// --- bang-bang B-dot ----------------------------------------------------------------------------------

#[derive(Clone, Copy)]
struct BbCore<T: Real> {
    cfg: BangBangConfig<T>,
    state: BangBangState<T>,
}

fn bb_core<T: Real>(py: Python<'_>, on: f64, off: f64, a: &DiffArgs) -> PyResult<BbCore<T>> {
    let cfg = BangBangConfig::new(
        alloc(py, a.lim, a.min_field_t)?,
        T::lit(on),
        T::lit(off),
        a.diff(py)?,
    )
    .cfg(py, "BangBangConfig")?;
    Ok(BbCore {
        cfg,
        state: BangBangState::default(),
    })
}

/// Bang-bang B-dot (`adcs_core::control::bdot_bang_bang`): each rod at `±max_dipole_b_am2[k]` against the
/// sign of `Ḃ_k`, switched on above `on_threshold_t_s` and off below `off_threshold_t_s` (T/s). `step`
/// takes one magnetometer sample (T, body; `None` when not read or not trusted) every `dt_s` and returns
/// a `DipoleCommand`.
#[pyclass(module = "adcs.control", name = "BdotBangBang")]
pub struct BdotBangBang {
    inner: Prec<BbCore<f32>, BbCore<f64>>,
}

#[pymethods]
impl BdotBangBang {
    #[new]
    #[pyo3(signature = (max_dipole_b_am2, min_field_t, on_threshold_t_s, off_threshold_t_s, dt_s, filter_tau_s = 0.0, max_gap_samples = 0, *, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        max_dipole_b_am2: &Bound<'_, PyAny>,
        min_field_t: f64,
        on_threshold_t_s: f64,
        off_threshold_t_s: f64,
        dt_s: f64,
        filter_tau_s: f64,
        max_gap_samples: u32,
        precision: &str,
    ) -> PyResult<Self> {
        let a = DiffArgs {
            lim: vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?,
            min_field_t,
            dt_s,
            tau: filter_tau_s,
            gap: max_gap_samples,
        };
        let (on, off) = (on_threshold_t_s, off_threshold_t_s);
        let inner = prec_new!(py, precision, |T| bb_core::<T>(py, on, off, &a)?);
        Ok(Self { inner })
    }

    /// One step on one magnetometer sample; never fails on values (NaN or `None` → all rods off, a
    /// status bit, every switch reset).
    #[pyo3(signature = (b_field_b_t))]
    fn step(&mut self, b_field_b_t: Option<&Bound<'_, PyAny>>) -> PyResult<DipoleCommand> {
        let b = opt_vec3(b_field_b_t, "b_field_b_t")?;
        Ok(prec!(&mut self.inner, |c| DipoleCommand::of(&bb::step(
            &c.cfg,
            &mut c.state,
            &mag(b)
        ))))
    }

    /// Forgets the previous sample and opens every switch.
    fn reset(&mut self) {
        prec!(&mut self.inner, |c| c.state = BangBangState::default());
    }

    /// Per-axis switch state `(s_x, s_y, s_z)`, each −1, 0 or +1 (the sign of the commanded dipole).
    #[getter]
    fn switch(&self) -> (i8, i8, i8) {
        let [x, y, z] = prec!(&self.inner, |c| c.state.switch);
        (x, y, z)
    }

    /// The filtered field derivative Ḃ (T/s, body frame) held in the state.
    #[getter]
    fn bdot_b_t_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = prec!(&self.inner, |c| to_f64(&c.state.diff.bdot_b_t_s));
        PyArray1::from_slice(py, &v)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

// --- quaternion feedback ------------------------------------------------------------------------------

#[derive(Clone, Copy)]
struct QfCore<T: Real> {
    cfg: TrackingConfig<T>,
    state: TrackingState<T>,
}

/// The config arguments in f64.
struct QfArgs {
    inertia: [f64; 9],
    kp: [f64; 3],
    kd: [f64; 3],
    max_torque: [f64; 3],
    dt_s: f64,
    integral: Option<([f64; 3], [f64; 3])>,
    gyroscopic: bool,
    feedforward: bool,
}

fn qf_core<T: Real>(py: Python<'_>, a: &QfArgs) -> PyResult<QfCore<T>> {
    let j = Matrix3::from_row_slice(&a.inertia.map(T::lit));
    let gains = PdGains {
        kp: v3(a.kp),
        kd: v3(a.kd),
    };
    let mut cfg = TrackingConfig::new(j, gains, v3(a.max_torque), T::lit(a.dt_s))
        .cfg(py, "TrackingConfig")?;
    if let Some((ki, lim)) = a.integral {
        cfg = cfg
            .with_integral(v3(ki), v3(lim))
            .cfg(py, "TrackingConfig")?;
    }
    Ok(QfCore {
        cfg: cfg
            .with_gyroscopic(a.gyroscopic)
            .with_feedforward(a.feedforward),
        state: TrackingState::default(),
    })
}

/// Inputs of one step in f64 (`None`: absent or untrusted).
struct QfStepArgs {
    q_ib: Option<[f64; 4]>,
    omega: Option<[f64; 3]>,
    q_ir: [f64; 4],
    omega_r: [f64; 3],
    omega_dot_r: [f64; 3],
}

struct QfOut {
    torque: [f64; 3],
    error_vec: [f64; 3],
    rate_error: [f64; 3],
    status: u32,
}

fn qf_step<T: Real>(c: &mut QfCore<T>, a: &QfStepArgs) -> QfOut {
    let (omega_ib_b, rate_valid) = flagged(a.omega);
    let input = TrackingInput {
        q_ib: a.q_ib.map_or_else(UnitQuaternion::identity, q_of),
        omega_ib_b,
        q_ir: q_of(a.q_ir),
        omega_ir_r: v3(a.omega_r),
        omega_dot_ir_r: v3(a.omega_dot_r),
        attitude_valid: a.q_ib.is_some(),
        rate_valid,
        reference_valid: true,
    };
    let out = qf::step(&c.cfg, &mut c.state, &input);
    QfOut {
        torque: to_f64(&out.torque_b_nm),
        error_vec: to_f64(&out.error_vec_b),
        rate_error: to_f64(&out.rate_error_b),
        status: out.status.bits(),
    }
}

/// Quaternion-feedback attitude tracking (`adcs_core::control::quaternion_feedback`):
/// `u = −K_p e − K_d ω_e − K_i ∫e + ω×Jω + J(ω̇_rb − ω×ω_rb)`, box-saturated with direction kept. `ki` and
/// `integral_limit_s` (both (3,)) enable the integral (PID with anti-windup). `step(q_ib, omega_ib_b,
/// q_ir=None, ...)` (an estimate `None` when unavailable; `q_ir=None` is the inertial frame) returns a
/// dict: `torque_b_nm`, `error_vec_b`, `rate_error_b` (each (3,)), `status`.
#[pyclass(module = "adcs.control", name = "QuaternionFeedback")]
pub struct QuaternionFeedback {
    inner: Prec<QfCore<f32>, QfCore<f64>>,
}

#[pymethods]
impl QuaternionFeedback {
    #[new]
    #[pyo3(signature = (inertia_b_kgm2, kp, kd, max_torque_b_nm, dt_s, ki = None, integral_limit_s = None, *, gyroscopic = true, feedforward = true, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        inertia_b_kgm2: &Bound<'_, PyAny>,
        kp: &Bound<'_, PyAny>,
        kd: &Bound<'_, PyAny>,
        max_torque_b_nm: &Bound<'_, PyAny>,
        dt_s: f64,
        ki: Option<&Bound<'_, PyAny>>,
        integral_limit_s: Option<&Bound<'_, PyAny>>,
        gyroscopic: bool,
        feedforward: bool,
        precision: &str,
    ) -> PyResult<Self> {
        let integral = match (ki, integral_limit_s) {
            (None, None) => None,
            (Some(k), Some(l)) => Some((vec3_any(k, "ki")?, vec3_any(l, "integral_limit_s")?)),
            _ => {
                return Err(input_error(
                    py,
                    "`ki` and `integral_limit_s` must be given together",
                ));
            }
        };
        let a = QfArgs {
            inertia: mat3_any(py, inertia_b_kgm2, "inertia_b_kgm2")?,
            kp: vec3_any(kp, "kp")?,
            kd: vec3_any(kd, "kd")?,
            max_torque: vec3_any(max_torque_b_nm, "max_torque_b_nm")?,
            dt_s,
            integral,
            gyroscopic,
            feedforward,
        };
        let inner = prec_new!(py, precision, |T| qf_core::<T>(py, &a)?);
        Ok(Self { inner })
    }

    /// One step; never fails on values (NaN or a `None` estimate → zero torque and a status bit).
    #[pyo3(signature = (q_ib, omega_ib_b, q_ir = None, omega_ir_r = None, omega_dot_ir_r = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        q_ib: Option<&Bound<'py, PyAny>>,
        omega_ib_b: Option<&Bound<'py, PyAny>>,
        q_ir: Option<&Bound<'py, PyAny>>,
        omega_ir_r: Option<&Bound<'py, PyAny>>,
        omega_dot_ir_r: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let a = QfStepArgs {
            q_ib: opt_q4(py, q_ib, "q_ib")?,
            omega: opt_vec3(omega_ib_b, "omega_ib_b")?,
            q_ir: opt_q4(py, q_ir, "q_ir")?.unwrap_or([1.0, 0.0, 0.0, 0.0]),
            omega_r: vec3_or_zero(omega_ir_r, "omega_ir_r")?,
            omega_dot_r: vec3_or_zero(omega_dot_ir_r, "omega_dot_ir_r")?,
        };
        let out = prec!(&mut self.inner, |c| qf_step(c, &a));
        let d = PyDict::new(py);
        d.set_item("torque_b_nm", PyArray1::from_slice(py, &out.torque))?;
        d.set_item("error_vec_b", PyArray1::from_slice(py, &out.error_vec))?;
        d.set_item("rate_error_b", PyArray1::from_slice(py, &out.rate_error))?;
        d.set_item("status", out.status)?;
        Ok(d)
    }

    /// Zeroes the integrator.
    fn reset(&mut self) {
        prec!(&mut self.inner, |c| c.state = TrackingState::default());
    }

    /// The integrator `z = ∫ e dt` (s), shape (3,).
    #[getter]
    fn integral_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = prec!(&self.inner, |c| to_f64(&c.state.integral_s));
        PyArray1::from_slice(py, &v)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

/// `(kp, kd)` of [`control_pd_gains`].
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// PD gains for a natural frequency and damping per axis (`PdGains::design`: `k_p = 2 J ω_n²`,
/// `k_d = 2 ζ J ω_n`); returns `(kp, kd)`, each (3,). `omega_n_rad_s` and `zeta` may be one number
/// (the same on every axis) or three.
#[pyfunction]
#[pyo3(signature = (inertia_diag_kgm2, omega_n_rad_s, zeta))]
pub fn control_pd_gains<'py>(
    py: Python<'py>,
    inertia_diag_kgm2: &Bound<'py, PyAny>,
    omega_n_rad_s: &Bound<'py, PyAny>,
    zeta: &Bound<'py, PyAny>,
) -> PyResult<ArrayPair<'py>> {
    let j = vec3_any(inertia_diag_kgm2, "inertia_diag_kgm2")?;
    let w = crate::convert::vec3_or_scalar(omega_n_rad_s, "omega_n_rad_s")?;
    let z = crate::convert::vec3_or_scalar(zeta, "zeta")?;
    let g = PdGains::design(&v3::<f64>(j), &v3(w), &v3(z)).cfg(py, "PdGains")?;
    Ok((
        PyArray1::from_slice(py, &to_f64(&g.kp)),
        PyArray1::from_slice(py, &to_f64(&g.kd)),
    ))
}

// --- B-cross ------------------------------------------------------------------------------------------

/// B-cross rate damping (`adcs_core::control::bcross`): `m = k (ω × B)/|B|²`, limited per axis with the
/// direction kept; stateless. `step(omega_ib_b, b_field_b_t)` (either `None` when unavailable) →
/// `DipoleCommand`.
#[pyclass(module = "adcs.control", name = "Bcross")]
pub struct Bcross {
    inner: Prec<BcrossConfig<f32>, BcrossConfig<f64>>,
}

#[pymethods]
impl Bcross {
    #[new]
    #[pyo3(signature = (gain_nms, max_dipole_b_am2, min_field_t, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        gain_nms: f64,
        max_dipole_b_am2: &Bound<'_, PyAny>,
        min_field_t: f64,
        precision: &str,
    ) -> PyResult<Self> {
        let lim = vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?;
        let inner = prec_new!(py, precision, |T| BcrossConfig::<T>::new(
            T::lit(gain_nms),
            alloc(py, lim, min_field_t)?
        )
        .cfg(py, "BcrossConfig")?);
        Ok(Self { inner })
    }

    /// One step; never fails on values.
    #[pyo3(signature = (omega_ib_b, b_field_b_t))]
    fn step(
        &self,
        omega_ib_b: Option<&Bound<'_, PyAny>>,
        b_field_b_t: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<DipoleCommand> {
        let w = opt_vec3(omega_ib_b, "omega_ib_b")?;
        let b = opt_vec3(b_field_b_t, "b_field_b_t")?;
        Ok(prec!(&self.inner, |c| {
            let (omega_ib_b, rate_valid) = flagged(w);
            DipoleCommand::of(&bcross::step(
                c,
                &BcrossInput {
                    omega_ib_b,
                    rate_valid,
                    mag: mag(b),
                },
            ))
        }))
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

// --- seed B sun pointing ------------------------------------------------------------------------------

/// Config arguments of `SunPointingSeedB` in f64.
struct SpbArgs {
    lambda: f64,
    mu: f64,
    xi_per_s: f64,
    i1_kgm2: f64,
    law: SeedBLaw,
    lim: [f64; 3],
    min_field_t: f64,
}

fn spb_cfg<T: Real>(py: Python<'_>, a: &SpbArgs) -> PyResult<SunPointingConfig<T>> {
    SunPointingConfig::new(SunPointingParams {
        lambda: T::lit(a.lambda),
        mu: T::lit(a.mu),
        xi_per_s: T::lit(a.xi_per_s),
        i1_kgm2: T::lit(a.i1_kgm2),
        law: a.law,
        alloc: alloc(py, a.lim, a.min_field_t)?,
    })
    .cfg(py, "SunPointingConfig")
}

/// Inputs of one sun-pointing step in f64 (`None`: absent or untrusted).
struct SpbStepArgs {
    sun: Option<[f64; 3]>,
    sun_perp: Option<[f64; 3]>,
    omega: Option<[f64; 3]>,
    b: Option<[f64; 3]>,
}

fn spb_step<T: Real>(cfg: &SunPointingConfig<T>, a: &SpbStepArgs) -> (DipoleCommand, [f64; 3]) {
    let (sun_b, sun_valid) = flagged(a.sun);
    let (sun_perp_b, sun_perp_valid) = flagged(a.sun_perp);
    let (omega_ib_b, rate_valid) = flagged(a.omega);
    let input = SunPointingInput {
        sun_b,
        sun_valid,
        sun_perp_b,
        sun_perp_valid,
        omega_ib_b,
        rate_valid,
        mag: mag(a.b),
    };
    let out = spb::step(cfg, &input);
    (
        DipoleCommand::of(&out.command),
        to_f64(&out.torque_demand_b_nm),
    )
}

/// Magnetorquer sun pointing of seed B §B.5 (`adcs_core::control::sun_pointing_seed_b`), law 9 or 10, for
/// a gyrostat with rotor momentum along `Ox1`: `lambda_ = I1/I3`, `mu = (I2 − I3)/I1`, `xi_per_s` the
/// closed-loop rate ξ. `step(sun_b, omega_ib_b, b_field_b_t, sun_perp_b=None)` (a measurement `None`
/// when unavailable) returns `(DipoleCommand, torque_demand_b_nm)`; law 10 without `sun_perp_b` runs as
/// law 9 and reports `GEOMETRY_DEGENERATE`.
#[pyclass(module = "adcs.control", name = "SunPointingSeedB")]
pub struct SunPointingSeedB {
    inner: Prec<SunPointingConfig<f32>, SunPointingConfig<f64>>,
}

#[pymethods]
impl SunPointingSeedB {
    #[new]
    #[pyo3(signature = (lambda_, mu, xi_per_s, i1_kgm2, law, max_dipole_b_am2, min_field_t, *, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        lambda_: f64,
        mu: f64,
        xi_per_s: f64,
        i1_kgm2: f64,
        law: u32,
        max_dipole_b_am2: &Bound<'_, PyAny>,
        min_field_t: f64,
        precision: &str,
    ) -> PyResult<Self> {
        let law = match law {
            9 => SeedBLaw::Law9,
            10 => SeedBLaw::Law10,
            other => {
                return Err(input_error(
                    py,
                    format!("`law` must be 9 or 10; got {other}"),
                ));
            }
        };
        let a = SpbArgs {
            lambda: lambda_,
            mu,
            xi_per_s,
            i1_kgm2,
            law,
            lim: vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?,
            min_field_t,
        };
        let inner = prec_new!(py, precision, |T| spb_cfg::<T>(py, &a)?);
        Ok(Self { inner })
    }

    /// One step; never fails on values.
    #[pyo3(signature = (sun_b, omega_ib_b, b_field_b_t, sun_perp_b = None))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        sun_b: Option<&Bound<'py, PyAny>>,
        omega_ib_b: Option<&Bound<'py, PyAny>>,
        b_field_b_t: Option<&Bound<'py, PyAny>>,
        sun_perp_b: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(DipoleCommand, Bound<'py, PyArray1<f64>>)> {
        let a = SpbStepArgs {
            sun: opt_vec3(sun_b, "sun_b")?,
            sun_perp: opt_vec3(sun_perp_b, "sun_perp_b")?,
            omega: opt_vec3(omega_ib_b, "omega_ib_b")?,
            b: opt_vec3(b_field_b_t, "b_field_b_t")?,
        };
        let (cmd, u) = prec!(&self.inner, |c| spb_step(c, &a));
        Ok((cmd, PyArray1::from_slice(py, &u)))
    }

    /// 9 or 10.
    #[getter]
    fn law(&self) -> u32 {
        match prec!(&self.inner, |c| c.law()) {
            SeedBLaw::Law9 => 9,
            SeedBLaw::Law10 => 10,
        }
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

/// Robust `s⊥` of seed B law (10) (`sun_pointing_seed_b::sun_perp_b`): `c = n×s/|n×s|`,
/// `s⊥ = −sign(e1·c) c`; `None` when the Sun is within `asin(√min_sin2)` of the orbit normal.
#[pyfunction]
#[pyo3(signature = (orbit_normal_b, sun_b, min_sin2 = 1e-4))]
pub fn control_sun_perp_b<'py>(
    py: Python<'py>,
    orbit_normal_b: &Bound<'py, PyAny>,
    sun_b: &Bound<'py, PyAny>,
    min_sin2: f64,
) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
    let n = vec3_any(orbit_normal_b, "orbit_normal_b")?;
    let s = vec3_any(sun_b, "sun_b")?;
    Ok(spb::sun_perp_b(&v3::<f64>(n), &v3(s), min_sin2)
        .map(|v| PyArray1::from_slice(py, &to_f64(&v))))
}

// --- safe Sun spin ------------------------------------------------------------------------------------

/// Config arguments of `SafeSunSpin` in f64.
struct SssArgs {
    j: [f64; 3],
    axis: Axis,
    spin_rate_rad_s: f64,
    k_n_per_s: f64,
    k_p_per_s: f64,
    lim: [f64; 3],
    min_field_t: f64,
}

fn sss_cfg<T: Real>(py: Python<'_>, a: &SssArgs) -> PyResult<SafeSunSpinConfig<T>> {
    SafeSunSpinConfig::new(SafeSunSpinParams {
        inertia_diag_kgm2: v3(a.j),
        spin_axis: a.axis,
        spin_rate_rad_s: T::lit(a.spin_rate_rad_s),
        k_n_per_s: T::lit(a.k_n_per_s),
        k_p_per_s: T::lit(a.k_p_per_s),
        alloc: alloc(py, a.lim, a.min_field_t)?,
    })
    .cfg(py, "SafeSunSpinConfig")
}

/// Safe-mode Sun spin (`adcs_core::control::safe_sun_spin`): spin about the major principal axis
/// `spin_axis` (`"x"`, `"y"` or `"z"`) at `spin_rate_rad_s`, momentum pointed at the Sun; stateless.
/// `step(omega_ib_b, sun_b, b_field_b_t)` (a measurement `None` when unavailable) → `DipoleCommand` (no
/// Sun keeps the spin control and sets `SUN_INVALID`).
#[pyclass(module = "adcs.control", name = "SafeSunSpin")]
pub struct SafeSunSpin {
    inner: Prec<SafeSunSpinConfig<f32>, SafeSunSpinConfig<f64>>,
}

#[pymethods]
impl SafeSunSpin {
    #[new]
    #[pyo3(signature = (inertia_diag_kgm2, spin_axis, spin_rate_rad_s, k_n_per_s, k_p_per_s, max_dipole_b_am2, min_field_t, *, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        inertia_diag_kgm2: &Bound<'_, PyAny>,
        spin_axis: &str,
        spin_rate_rad_s: f64,
        k_n_per_s: f64,
        k_p_per_s: f64,
        max_dipole_b_am2: &Bound<'_, PyAny>,
        min_field_t: f64,
        precision: &str,
    ) -> PyResult<Self> {
        let axis = match spin_axis {
            "x" | "X" => Axis::X,
            "y" | "Y" => Axis::Y,
            "z" | "Z" => Axis::Z,
            other => {
                return Err(input_error(
                    py,
                    format!("`spin_axis` must be \"x\", \"y\" or \"z\"; got {other:?}"),
                ));
            }
        };
        let a = SssArgs {
            j: vec3_any(inertia_diag_kgm2, "inertia_diag_kgm2")?,
            axis,
            spin_rate_rad_s,
            k_n_per_s,
            k_p_per_s,
            lim: vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?,
            min_field_t,
        };
        let inner = prec_new!(py, precision, |T| sss_cfg::<T>(py, &a)?);
        Ok(Self { inner })
    }

    /// One step; never fails on values.
    #[pyo3(signature = (omega_ib_b, sun_b, b_field_b_t))]
    fn step(
        &self,
        omega_ib_b: Option<&Bound<'_, PyAny>>,
        sun_b: Option<&Bound<'_, PyAny>>,
        b_field_b_t: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<DipoleCommand> {
        let w = opt_vec3(omega_ib_b, "omega_ib_b")?;
        let s = opt_vec3(sun_b, "sun_b")?;
        let b = opt_vec3(b_field_b_t, "b_field_b_t")?;
        Ok(prec!(&self.inner, |c| {
            let (omega_ib_b, rate_valid) = flagged(w);
            let (sun_b, sun_valid) = flagged(s);
            DipoleCommand::of(&safe_sun_spin::step(
                c,
                &SafeSunSpinInput {
                    omega_ib_b,
                    rate_valid,
                    sun_b,
                    sun_valid,
                    mag: mag(b),
                },
            ))
        }))
    }

    /// Reference momentum `J_a Ω a` (N·m·s, body), shape (3,).
    #[getter]
    fn h_ref_b_nms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = prec!(&self.inner, |c| to_f64(&c.h_ref_b_nms()));
        PyArray1::from_slice(py, &v)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

// --- time sharing -------------------------------------------------------------------------------------

/// What one flight-software step of the time-sharing cycle may do (`control::time_sharing::Phase`).
#[pyclass(module = "adcs.control", name = "Phase", frozen)]
pub struct Phase {
    torquers_enabled: bool,
    sample_clean: bool,
}

#[pymethods]
impl Phase {
    #[new]
    #[pyo3(signature = (torquers_enabled, sample_clean))]
    fn new(torquers_enabled: bool, sample_clean: bool) -> Self {
        Self {
            torquers_enabled,
            sample_clean,
        }
    }

    /// Rods may be driven this step.
    #[getter]
    fn torquers_enabled(&self) -> bool {
        self.torquers_enabled
    }

    /// This step's magnetometer sample is clean (step the B-dot law on it).
    #[getter]
    fn sample_clean(&self) -> bool {
        self.sample_clean
    }

    fn __repr__(&self) -> String {
        let b = |x: bool| if x { "True" } else { "False" };
        format!(
            "Phase(torquers_enabled={}, sample_clean={})",
            b(self.torquers_enabled),
            b(self.sample_clean)
        )
    }
}

/// `(torquers_enabled, sample_clean)` of `TimeSharing.steps`.
type BoolPair<'py> = (Bound<'py, PyArray1<bool>>, Bound<'py, PyArray1<bool>>);

/// Most steps `TimeSharing.steps` takes in one call (two bytes each).
const MAX_BATCH_STEPS: usize = 100_000_000;

/// Magnetometer/torquer time sharing (`adcs_core::control::time_sharing`): a cycle of `period_steps`
/// flight-software steps (`fsw_dt_s` each) opening with `off_steps` steps with every rod off, the last of
/// which gives the cycle's clean sample. `step()` returns this step's `Phase` and advances the cycle.
#[pyclass(module = "adcs.control", name = "TimeSharing")]
pub struct TimeSharing {
    inner: Prec<TimeSharingConfig<f32>, TimeSharingConfig<f64>>,
    state: TimeSharingState,
}

#[pymethods]
impl TimeSharing {
    #[new]
    #[pyo3(signature = (period_steps, off_steps, fsw_dt_s, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        period_steps: u32,
        off_steps: u32,
        fsw_dt_s: f64,
        precision: &str,
    ) -> PyResult<Self> {
        let inner = prec_new!(py, precision, |T| TimeSharingConfig::<T>::new(
            period_steps,
            off_steps,
            T::lit(fsw_dt_s)
        )
        .cfg(py, "TimeSharingConfig")?);
        Ok(Self {
            inner,
            state: TimeSharingState::default(),
        })
    }

    /// This step's phase; advances the cycle. Never fails.
    fn step(&mut self) -> Phase {
        let state = &mut self.state;
        let p = prec!(&self.inner, |c| ts::step(c, state));
        Phase {
            torquers_enabled: p.torquers_enabled,
            sample_clean: p.sample_clean,
        }
    }

    /// `n` steps at once (n ≤ 1e8): `(torquers_enabled, sample_clean)`, two bool arrays of shape (n,).
    fn steps<'py>(&mut self, py: Python<'py>, n: usize) -> PyResult<BoolPair<'py>> {
        if n > MAX_BATCH_STEPS {
            return Err(input_error(
                py,
                format!("`n` must be at most {MAX_BATCH_STEPS}; got {n}"),
            ));
        }
        let mut on = Vec::with_capacity(n);
        let mut clean = Vec::with_capacity(n);
        for _ in 0..n {
            let p = self.step();
            on.push(p.torquers_enabled);
            clean.push(p.sample_clean);
        }
        Ok((PyArray1::from_vec(py, on), PyArray1::from_vec(py, clean)))
    }

    /// Restarts the cycle.
    fn reset(&mut self) {
        self.state = TimeSharingState::default();
    }

    /// Step index within the current cycle.
    #[getter]
    fn step_in_cycle(&self) -> u32 {
        self.state.step_in_cycle
    }

    /// Interval between clean samples (s): the `dt_s` to give the B-dot law.
    #[getter]
    fn sample_interval_s(&self) -> f64 {
        prec!(&self.inner, |c| c.sample_interval_s().to_f64())
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

/// `time_sharing::gate`: outside the actuation part of the cycle the command becomes zero with
/// `MEASURING` added to its status; otherwise it passes unchanged (f64).
#[pyfunction]
#[pyo3(signature = (phase, command))]
pub fn control_time_sharing_gate(phase: &Phase, command: &DipoleCommand) -> DipoleCommand {
    let p = ts::Phase {
        torquers_enabled: phase.torquers_enabled,
        sample_clean: phase.sample_clean,
    };
    DipoleCommand::of(&ts::gate(&p, &command.core()))
}

// --- momentum management ------------------------------------------------------------------------------

fn mm_step<T: Real>(
    cfg: &MomentumConfig<T>,
    h: Option<[f64; 3]>,
    b: Option<[f64; 3]>,
) -> (DipoleCommand, [f64; 3]) {
    let (h_wheels_b_nms, momentum_valid) = flagged(h);
    let out = mm::step(
        cfg,
        &MomentumInput {
            h_wheels_b_nms,
            momentum_valid,
            mag: mag(b),
        },
    );
    (
        DipoleCommand::of(&out.command),
        to_f64(&out.realized_torque_b_nm),
    )
}

/// Reaction-wheel momentum management with magnetorquers (`adcs_core::control::momentum_management`):
/// desired torque `τ = −gain_per_s (h_w − h_ref_b_nms)`, dipole `L = B×τ/|B|²` (seed B eq. (5)) limited
/// per axis. `step(h_wheels_b_nms, b_field_b_t)` (either `None` when unavailable) returns
/// `(DipoleCommand, realized_torque_b_nm)` with the realized torque `L×B` (N·m, zero when the command is
/// zero) for wheel feedforward.
#[pyclass(module = "adcs.control", name = "MomentumManagement")]
pub struct MomentumManagement {
    inner: Prec<MomentumConfig<f32>, MomentumConfig<f64>>,
}

#[pymethods]
impl MomentumManagement {
    #[new]
    #[pyo3(signature = (gain_per_s, h_ref_b_nms, max_dipole_b_am2, min_field_t, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        gain_per_s: f64,
        h_ref_b_nms: &Bound<'_, PyAny>,
        max_dipole_b_am2: &Bound<'_, PyAny>,
        min_field_t: f64,
        precision: &str,
    ) -> PyResult<Self> {
        let h = vec3_any(h_ref_b_nms, "h_ref_b_nms")?;
        let lim = vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?;
        let inner = prec_new!(py, precision, |T| MomentumConfig::<T>::new(
            T::lit(gain_per_s),
            v3(h),
            alloc(py, lim, min_field_t)?
        )
        .cfg(py, "MomentumConfig")?);
        Ok(Self { inner })
    }

    /// One step; never fails on values (NaN or `None` momentum → `MOMENTUM_INVALID`, NaN or `None` field
    /// → `FIELD_INVALID`, zero dipole).
    #[pyo3(signature = (h_wheels_b_nms, b_field_b_t))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        h_wheels_b_nms: Option<&Bound<'py, PyAny>>,
        b_field_b_t: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(DipoleCommand, Bound<'py, PyArray1<f64>>)> {
        let h = opt_vec3(h_wheels_b_nms, "h_wheels_b_nms")?;
        let b = opt_vec3(b_field_b_t, "b_field_b_t")?;
        let (cmd, t) = prec!(&self.inner, |c| mm_step(c, h, b));
        Ok((cmd, PyArray1::from_slice(py, &t)))
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

/// Adds the classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Bdot>()?;
    m.add_class::<BdotBangBang>()?;
    m.add_class::<QuaternionFeedback>()?;
    m.add_class::<Bcross>()?;
    m.add_class::<SunPointingSeedB>()?;
    m.add_class::<SafeSunSpin>()?;
    m.add_class::<Phase>()?;
    m.add_class::<TimeSharing>()?;
    m.add_class::<MomentumManagement>()?;
    m.add_function(wrap_pyfunction!(control_status_bits, m)?)?;
    m.add_function(wrap_pyfunction!(control_avanzini_giulietti_gain, m)?)?;
    m.add_function(wrap_pyfunction!(control_pd_gains, m)?)?;
    m.add_function(wrap_pyfunction!(control_sun_perp_b, m)?)?;
    m.add_function(wrap_pyfunction!(control_time_sharing_gate, m)?)?;
    Ok(())
}
