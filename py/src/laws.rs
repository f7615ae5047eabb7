//! Wrappers of more `adcs_core::control` laws (branch `python2`), each a `#[pyclass]` holding its validated
//! config (and state) with a `step(...)` that calls the flight code once, as `Bdot` in `control.rs`:
//! * `QuaternionFeedback`: quaternion-feedback tracking, PD with optional integral (`quaternion_feedback`);
//! * `Bcross`: B-cross rate damping (`bcross`);
//! * `SunPointingSeedB`: the sun-pointing laws (9)/(10) of seed B §B.5 (`sun_pointing_seed_b`);
//! * `SafeSunSpin`: the safe-mode major-axis Sun spin (`safe_sun_spin`).
//!
//! Configs are validated once (→ `adcs.ConfigError` naming the field); `step` never fails on values (NaN
//! goes to the flight code, which zeroes the command and sets a status bit); `precision="f32"` runs the
//! flight scalar type.

use crate::arrays::{to_f64_array, vec3_any};
use crate::control::DipoleCommand;
use crate::errors::{ConfigResultExt, input_error};
use adcs_core::Real;
use adcs_core::actuation::MagSample;
use adcs_core::actuation::dipole::DipoleConfig;
use adcs_core::control::bcross::{self, BcrossConfig, BcrossInput};
use adcs_core::control::quaternion_feedback::{
    self as qf, PdGains, TrackingConfig, TrackingInput, TrackingState,
};
use adcs_core::control::safe_sun_spin::{self, Axis, SafeSunSpinConfig, SafeSunSpinInput};
use adcs_core::control::sun_pointing_seed_b::{
    self as spb, SeedBLaw, SunPointingConfig, SunPointingInput,
};
use adcs_core::math::quat;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn v3<T: Real>(v: [f64; 3]) -> Vector3<T> {
    let [x, y, z] = v;
    Vector3::new(T::lit(x), T::lit(y), T::lit(z))
}

fn to_f64<T: Real>(v: &Vector3<T>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

fn precision_error(py: Python<'_>, other: &str) -> PyErr {
    input_error(
        py,
        format!("`precision` must be \"f64\" or \"f32\"; got {other:?}"),
    )
}

/// A (3, 3) matrix (rows), or `InputError`.
pub(crate) fn mat3_any(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 9]> {
    let arr = to_f64_array(obj, name)?;
    let ro = arr.try_readonly()?;
    let v = ro.as_array();
    if v.shape() != [3, 3] {
        return Err(input_error(
            py,
            format!("`{name}` must have shape (3, 3); got {:?}", v.shape()),
        ));
    }
    let mut out = [0.0; 9];
    for (o, x) in out.iter_mut().zip(v.iter()) {
        *o = *x;
    }
    Ok(out)
}

/// A (4,) quaternion; NaN passes through (the law flags it).
pub(crate) fn q4_any(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 4]> {
    let arr = to_f64_array(obj, name)?;
    let ro = arr.try_readonly()?;
    let v = ro.as_array();
    let mut it = v.iter().copied();
    match (v.shape(), it.next(), it.next(), it.next(), it.next()) {
        ([4], Some(w), Some(x), Some(y), Some(z)) => Ok([w, x, y, z]),
        _ => Err(input_error(
            py,
            format!("`{name}` must have shape (4,); got {:?}", v.shape()),
        )),
    }
}

/// Normalised when possible; otherwise the raw (NaN or zero) components, which the law's validity check
/// rejects, so bad values reach the flight code instead of raising.
pub(crate) fn q_of<T: Real>(q: [f64; 4]) -> UnitQuaternion<T> {
    let [w, x, y, z] = q;
    let (w, x, y, z) = (T::lit(w), T::lit(x), T::lit(y), T::lit(z));
    quat::from_wxyz(w, x, y, z)
        .unwrap_or_else(|| UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)))
}

fn mag<T: Real>(b: [f64; 3], valid: bool) -> MagSample<T> {
    MagSample {
        b_field_b_t: v3(b),
        valid,
    }
}

fn alloc<T: Real>(
    py: Python<'_>,
    max_dipole_b_am2: [f64; 3],
    min_field_t: f64,
) -> PyResult<DipoleConfig<T>> {
    DipoleConfig::new(v3::<T>(max_dipole_b_am2), T::lit(min_field_t)).cfg(py, "DipoleConfig")
}

// --- quaternion feedback ------------------------------------------------------------------------------

#[derive(Clone, Copy)]
struct QfCore<T: Real> {
    cfg: TrackingConfig<T>,
    state: TrackingState<T>,
}

#[derive(Clone, Copy)]
enum QfInner {
    F32(QfCore<f32>),
    F64(QfCore<f64>),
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

/// Inputs of one step in f64.
struct QfStepArgs {
    q_ib: [f64; 4],
    omega: [f64; 3],
    q_ir: [f64; 4],
    omega_r: [f64; 3],
    omega_dot_r: [f64; 3],
    flags: [bool; 3],
}

struct QfOut {
    torque: [f64; 3],
    error_vec: [f64; 3],
    rate_error: [f64; 3],
    status: u32,
}

fn qf_step<T: Real>(c: &mut QfCore<T>, a: &QfStepArgs) -> QfOut {
    let [attitude_valid, rate_valid, reference_valid] = a.flags;
    let input = TrackingInput {
        q_ib: q_of(a.q_ib),
        omega_ib_b: v3(a.omega),
        q_ir: q_of(a.q_ir),
        omega_ir_r: v3(a.omega_r),
        omega_dot_ir_r: v3(a.omega_dot_r),
        attitude_valid,
        rate_valid,
        reference_valid,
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
/// q_ir=identity, ...)` returns a dict: `torque_b_nm`, `error_vec_b`, `rate_error_b` (each (3,)), `status`.
#[pyclass(module = "adcs", name = "QuaternionFeedback")]
pub struct QuaternionFeedback {
    inner: QfInner,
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
        let inner = match precision {
            "f64" => QfInner::F64(qf_core(py, &a)?),
            "f32" => QfInner::F32(qf_core(py, &a)?),
            other => return Err(precision_error(py, other)),
        };
        Ok(Self { inner })
    }

    /// One step; never fails on values (NaN or a False flag → zero torque and a status bit).
    #[pyo3(signature = (q_ib, omega_ib_b, q_ir = None, omega_ir_r = None, omega_dot_ir_r = None, attitude_valid = true, rate_valid = true, reference_valid = true))]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        q_ib: &Bound<'py, PyAny>,
        omega_ib_b: &Bound<'py, PyAny>,
        q_ir: Option<&Bound<'py, PyAny>>,
        omega_ir_r: Option<&Bound<'py, PyAny>>,
        omega_dot_ir_r: Option<&Bound<'py, PyAny>>,
        attitude_valid: bool,
        rate_valid: bool,
        reference_valid: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let opt3 = |o: Option<&Bound<'py, PyAny>>, name: &str| -> PyResult<[f64; 3]> {
            o.map_or(Ok([0.0; 3]), |v| vec3_any(v, name))
        };
        let a = QfStepArgs {
            q_ib: q4_any(py, q_ib, "q_ib")?,
            omega: vec3_any(omega_ib_b, "omega_ib_b")?,
            q_ir: q_ir.map_or(Ok([1.0, 0.0, 0.0, 0.0]), |q| q4_any(py, q, "q_ir"))?,
            omega_r: opt3(omega_ir_r, "omega_ir_r")?,
            omega_dot_r: opt3(omega_dot_ir_r, "omega_dot_ir_r")?,
            flags: [attitude_valid, rate_valid, reference_valid],
        };
        let out = match &mut self.inner {
            QfInner::F32(c) => qf_step(c, &a),
            QfInner::F64(c) => qf_step(c, &a),
        };
        let d = PyDict::new(py);
        d.set_item("torque_b_nm", PyArray1::from_slice(py, &out.torque))?;
        d.set_item("error_vec_b", PyArray1::from_slice(py, &out.error_vec))?;
        d.set_item("rate_error_b", PyArray1::from_slice(py, &out.rate_error))?;
        d.set_item("status", out.status)?;
        Ok(d)
    }

    /// Zeroes the integrator.
    fn reset(&mut self) {
        match &mut self.inner {
            QfInner::F32(c) => c.state = TrackingState::default(),
            QfInner::F64(c) => c.state = TrackingState::default(),
        }
    }

    /// The integrator `z = ∫ e dt` (s), shape (3,).
    #[getter]
    fn integral_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = match &self.inner {
            QfInner::F32(c) => to_f64(&c.state.integral_s),
            QfInner::F64(c) => to_f64(&c.state.integral_s),
        };
        PyArray1::from_slice(py, &v)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            QfInner::F32(_) => "f32",
            QfInner::F64(_) => "f64",
        }
    }
}

/// `(kp, kd)` of [`control_pd_gains`].
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// PD gains for a natural frequency and damping per axis (`PdGains::design`: `k_p = 2 J ω_n²`,
/// `k_d = 2 ζ J ω_n`); returns `(kp, kd)`, each (3,).
#[pyfunction]
#[pyo3(signature = (inertia_diag_kgm2, omega_n_rad_s, zeta))]
pub fn control_pd_gains<'py>(
    py: Python<'py>,
    inertia_diag_kgm2: &Bound<'py, PyAny>,
    omega_n_rad_s: &Bound<'py, PyAny>,
    zeta: &Bound<'py, PyAny>,
) -> PyResult<ArrayPair<'py>> {
    let j = vec3_any(inertia_diag_kgm2, "inertia_diag_kgm2")?;
    let w = vec3_any(omega_n_rad_s, "omega_n_rad_s")?;
    let z = vec3_any(zeta, "zeta")?;
    let g = PdGains::design(&v3::<f64>(j), &v3(w), &v3(z)).cfg(py, "PdGains")?;
    Ok((
        PyArray1::from_slice(py, &to_f64(&g.kp)),
        PyArray1::from_slice(py, &to_f64(&g.kd)),
    ))
}

// --- B-cross ------------------------------------------------------------------------------------------

#[derive(Clone, Copy)]
enum BcrossInner {
    F32(BcrossConfig<f32>),
    F64(BcrossConfig<f64>),
}

fn bcross_cfg<T: Real>(
    py: Python<'_>,
    gain_nms: f64,
    lim: [f64; 3],
    min_field_t: f64,
) -> PyResult<BcrossConfig<T>> {
    BcrossConfig::new(T::lit(gain_nms), alloc(py, lim, min_field_t)?).cfg(py, "BcrossConfig")
}

fn bcross_step<T: Real>(
    cfg: &BcrossConfig<T>,
    w: [f64; 3],
    rate_valid: bool,
    b: [f64; 3],
    mag_valid: bool,
) -> DipoleCommand {
    DipoleCommand::of(&bcross::step(
        cfg,
        &BcrossInput {
            omega_ib_b: v3(w),
            rate_valid,
            mag: mag(b, mag_valid),
        },
    ))
}

/// B-cross rate damping (`adcs_core::control::bcross`): `m = k (ω × B)/|B|²`, limited per axis with the
/// direction kept; stateless. `step(omega_ib_b, b_field_b_t, rate_valid=True, mag_valid=True)` →
/// `DipoleCommand`.
#[pyclass(module = "adcs", name = "Bcross")]
pub struct Bcross {
    inner: BcrossInner,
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
        let inner = match precision {
            "f64" => BcrossInner::F64(bcross_cfg(py, gain_nms, lim, min_field_t)?),
            "f32" => BcrossInner::F32(bcross_cfg(py, gain_nms, lim, min_field_t)?),
            other => return Err(precision_error(py, other)),
        };
        Ok(Self { inner })
    }

    /// One step; never fails on values.
    #[pyo3(signature = (omega_ib_b, b_field_b_t, rate_valid = true, mag_valid = true))]
    fn step(
        &self,
        omega_ib_b: &Bound<'_, PyAny>,
        b_field_b_t: &Bound<'_, PyAny>,
        rate_valid: bool,
        mag_valid: bool,
    ) -> PyResult<DipoleCommand> {
        let w = vec3_any(omega_ib_b, "omega_ib_b")?;
        let b = vec3_any(b_field_b_t, "b_field_b_t")?;
        Ok(match &self.inner {
            BcrossInner::F32(c) => bcross_step(c, w, rate_valid, b, mag_valid),
            BcrossInner::F64(c) => bcross_step(c, w, rate_valid, b, mag_valid),
        })
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            BcrossInner::F32(_) => "f32",
            BcrossInner::F64(_) => "f64",
        }
    }
}

// --- seed B sun pointing ------------------------------------------------------------------------------

#[derive(Clone, Copy)]
enum SpbInner {
    F32(SunPointingConfig<f32>),
    F64(SunPointingConfig<f64>),
}

#[allow(clippy::too_many_arguments)]
fn spb_cfg<T: Real>(
    py: Python<'_>,
    lambda: f64,
    mu: f64,
    xi_per_s: f64,
    i1_kgm2: f64,
    law: SeedBLaw,
    lim: [f64; 3],
    min_field_t: f64,
) -> PyResult<SunPointingConfig<T>> {
    SunPointingConfig::new(
        T::lit(lambda),
        T::lit(mu),
        T::lit(xi_per_s),
        T::lit(i1_kgm2),
        law,
        alloc(py, lim, min_field_t)?,
    )
    .cfg(py, "SunPointingConfig")
}

/// Inputs of one sun-pointing step in f64.
struct SpbArgs {
    sun: [f64; 3],
    sun_valid: bool,
    sun_perp: Option<[f64; 3]>,
    omega: [f64; 3],
    rate_valid: bool,
    b: [f64; 3],
    mag_valid: bool,
}

fn spb_step<T: Real>(cfg: &SunPointingConfig<T>, a: &SpbArgs) -> (DipoleCommand, [f64; 3]) {
    let input = SunPointingInput {
        sun_b: v3(a.sun),
        sun_valid: a.sun_valid,
        sun_perp_b: v3(a.sun_perp.unwrap_or([0.0; 3])),
        sun_perp_valid: a.sun_perp.is_some(),
        omega_ib_b: v3(a.omega),
        rate_valid: a.rate_valid,
        mag: mag(a.b, a.mag_valid),
    };
    let out = spb::step(cfg, &input);
    (
        DipoleCommand::of(&out.command),
        to_f64(&out.torque_demand_b_nm),
    )
}

/// Magnetorquer sun pointing of seed B §B.5 (`adcs_core::control::sun_pointing_seed_b`), law 9 or 10, for
/// a gyrostat with rotor momentum along `Ox1`: `lambda_ = I1/I3`, `mu = (I2 − I3)/I1`, `xi_per_s` the
/// closed-loop rate ξ. `step(sun_b, omega_ib_b, b_field_b_t, sun_perp_b=None, ...)` returns
/// `(DipoleCommand, torque_demand_b_nm)`; law 10 without `sun_perp_b` runs as law 9 and reports
/// `GEOMETRY_DEGENERATE`.
#[pyclass(module = "adcs", name = "SunPointingSeedB")]
pub struct SunPointingSeedB {
    inner: SpbInner,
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
        let lim = vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?;
        let a = (lambda_, mu, xi_per_s, i1_kgm2, law, lim, min_field_t);
        let inner = match precision {
            "f64" => SpbInner::F64(spb_cfg(py, a.0, a.1, a.2, a.3, a.4, a.5, a.6)?),
            "f32" => SpbInner::F32(spb_cfg(py, a.0, a.1, a.2, a.3, a.4, a.5, a.6)?),
            other => return Err(precision_error(py, other)),
        };
        Ok(Self { inner })
    }

    /// One step; never fails on values.
    #[pyo3(signature = (sun_b, omega_ib_b, b_field_b_t, sun_perp_b = None, sun_valid = true, rate_valid = true, mag_valid = true))]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        sun_b: &Bound<'py, PyAny>,
        omega_ib_b: &Bound<'py, PyAny>,
        b_field_b_t: &Bound<'py, PyAny>,
        sun_perp_b: Option<&Bound<'py, PyAny>>,
        sun_valid: bool,
        rate_valid: bool,
        mag_valid: bool,
    ) -> PyResult<(DipoleCommand, Bound<'py, PyArray1<f64>>)> {
        let a = SpbArgs {
            sun: vec3_any(sun_b, "sun_b")?,
            sun_valid,
            sun_perp: sun_perp_b.map(|v| vec3_any(v, "sun_perp_b")).transpose()?,
            omega: vec3_any(omega_ib_b, "omega_ib_b")?,
            rate_valid,
            b: vec3_any(b_field_b_t, "b_field_b_t")?,
            mag_valid,
        };
        let (cmd, u) = match &self.inner {
            SpbInner::F32(c) => spb_step(c, &a),
            SpbInner::F64(c) => spb_step(c, &a),
        };
        Ok((cmd, PyArray1::from_slice(py, &u)))
    }

    /// 9 or 10.
    #[getter]
    fn law(&self) -> u32 {
        let l = match &self.inner {
            SpbInner::F32(c) => c.law(),
            SpbInner::F64(c) => c.law(),
        };
        match l {
            SeedBLaw::Law9 => 9,
            SeedBLaw::Law10 => 10,
        }
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            SpbInner::F32(_) => "f32",
            SpbInner::F64(_) => "f64",
        }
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

#[derive(Clone, Copy)]
enum SssInner {
    F32(SafeSunSpinConfig<f32>),
    F64(SafeSunSpinConfig<f64>),
}

#[allow(clippy::too_many_arguments)]
fn sss_cfg<T: Real>(
    py: Python<'_>,
    j: [f64; 3],
    axis: Axis,
    spin_rate_rad_s: f64,
    k_n_per_s: f64,
    k_p_per_s: f64,
    lim: [f64; 3],
    min_field_t: f64,
) -> PyResult<SafeSunSpinConfig<T>> {
    SafeSunSpinConfig::new(
        v3(j),
        axis,
        T::lit(spin_rate_rad_s),
        T::lit(k_n_per_s),
        T::lit(k_p_per_s),
        alloc(py, lim, min_field_t)?,
    )
    .cfg(py, "SafeSunSpinConfig")
}

fn sss_step<T: Real>(
    cfg: &SafeSunSpinConfig<T>,
    w: [f64; 3],
    rate_valid: bool,
    s: [f64; 3],
    sun_valid: bool,
    b: [f64; 3],
    mag_valid: bool,
) -> DipoleCommand {
    DipoleCommand::of(&safe_sun_spin::step(
        cfg,
        &SafeSunSpinInput {
            omega_ib_b: v3(w),
            rate_valid,
            sun_b: v3(s),
            sun_valid,
            mag: mag(b, mag_valid),
        },
    ))
}

/// Safe-mode Sun spin (`adcs_core::control::safe_sun_spin`): spin about the major principal axis
/// `spin_axis` (`"x"`, `"y"` or `"z"`) at `spin_rate_rad_s`, momentum pointed at the Sun; stateless.
/// `step(omega_ib_b, sun_b, b_field_b_t, rate_valid=True, sun_valid=True, mag_valid=True)` →
/// `DipoleCommand` (an invalid Sun keeps the spin control and sets `SUN_INVALID`).
#[pyclass(module = "adcs", name = "SafeSunSpin")]
pub struct SafeSunSpin {
    inner: SssInner,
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
        let j = vec3_any(inertia_diag_kgm2, "inertia_diag_kgm2")?;
        let lim = vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?;
        let a = (
            j,
            axis,
            spin_rate_rad_s,
            k_n_per_s,
            k_p_per_s,
            lim,
            min_field_t,
        );
        let inner = match precision {
            "f64" => SssInner::F64(sss_cfg(py, a.0, a.1, a.2, a.3, a.4, a.5, a.6)?),
            "f32" => SssInner::F32(sss_cfg(py, a.0, a.1, a.2, a.3, a.4, a.5, a.6)?),
            other => return Err(precision_error(py, other)),
        };
        Ok(Self { inner })
    }

    /// One step; never fails on values.
    #[pyo3(signature = (omega_ib_b, sun_b, b_field_b_t, rate_valid = true, sun_valid = true, mag_valid = true))]
    #[allow(clippy::too_many_arguments)]
    fn step(
        &self,
        omega_ib_b: &Bound<'_, PyAny>,
        sun_b: &Bound<'_, PyAny>,
        b_field_b_t: &Bound<'_, PyAny>,
        rate_valid: bool,
        sun_valid: bool,
        mag_valid: bool,
    ) -> PyResult<DipoleCommand> {
        let w = vec3_any(omega_ib_b, "omega_ib_b")?;
        let s = vec3_any(sun_b, "sun_b")?;
        let b = vec3_any(b_field_b_t, "b_field_b_t")?;
        Ok(match &self.inner {
            SssInner::F32(c) => sss_step(c, w, rate_valid, s, sun_valid, b, mag_valid),
            SssInner::F64(c) => sss_step(c, w, rate_valid, s, sun_valid, b, mag_valid),
        })
    }

    /// Reference momentum `J_a Ω a` (N·m·s, body), shape (3,).
    #[getter]
    fn h_ref_b_nms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = match &self.inner {
            SssInner::F32(c) => to_f64(&c.h_ref_b_nms()),
            SssInner::F64(c) => to_f64(&c.h_ref_b_nms()),
        };
        PyArray1::from_slice(py, &v)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            SssInner::F32(_) => "f32",
            SssInner::F64(_) => "f64",
        }
    }
}

/// Adds the classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<QuaternionFeedback>()?;
    m.add_class::<Bcross>()?;
    m.add_class::<SunPointingSeedB>()?;
    m.add_class::<SafeSunSpin>()?;
    m.add_function(wrap_pyfunction!(control_pd_gains, m)?)?;
    m.add_function(wrap_pyfunction!(control_sun_perp_b, m)?)?;
    Ok(())
}
