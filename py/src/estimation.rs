//! Wrappers of `adcs_core::estimation` (Python `adcs.estimation`): TRIAD and QUEST as functions over
//! vector observations; the MEKF and the magnetometer and gyro monitors as stateful classes. Parameters
//! are validated once (→ `adcs.ConfigError` naming the field), the state is owned by the object, `step`
//! never fails on values (NaN goes to the flight code, which counts the observation as invalid),
//! `precision="f32"` runs the flight scalar type.
//!
//! A vector observation is a tuple `(body_b, reference_i, sigma_rad)`: the measured direction in the body
//! frame, the modelled direction in the inertial frame (any common unit; they are normalised), and its 1σ
//! angular error (rad).

use crate::arrays::vec3_any;
use crate::convert::{opt_q4, opt_vec3, q_wxyz, to_f64, v3};
use crate::errors::{ConfigResultExt, input_error};
use crate::precision::{Prec, Precision, prec, prec_new};
use adcs_core::Real;
use adcs_core::estimation::gyro_monitor::{
    self, GyroFault, GyroMonitorConfig, GyroMonitorInput, GyroMonitorParams, GyroMonitorState,
};
use adcs_core::estimation::mag_monitor::{
    self, MagFault, MagMonitorConfig, MagMonitorInput, MagMonitorState,
};
use adcs_core::estimation::mekf::{self, MEKF_MAX_VECTORS, MekfConfig, MekfParams, MekfState};
use adcs_core::estimation::observation::{AttitudeSolution, VectorObservation};
use adcs_core::estimation::quest::{self, QuestConfig, QuestStatus};
use adcs_core::estimation::triad::{self, TriadConfig, TriadStatus};
use adcs_core::math::quat;
use nalgebra::UnitQuaternion;
use numpy::IntoPyArray;
use numpy::PyArray1;
use numpy::ndarray::Array2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// One observation in f64 as read from Python.
type Obs = ([f64; 3], [f64; 3], f64);

fn obs_of<T: Real>(o: &Obs) -> VectorObservation<T> {
    VectorObservation {
        body_b: v3(o.0),
        reference_i: v3(o.1),
        sigma_rad: T::lit(o.2),
    }
}

/// Reads `(body_b, reference_i, sigma_rad)`; NaN passes through (the flight code flags it).
fn parse_obs(py: Python<'_>, item: &Bound<'_, PyAny>, name: &str) -> PyResult<Obs> {
    let bad = || {
        input_error(
            py,
            format!("`{name}` must be a tuple (body_b (3,), reference_i (3,), sigma_rad)"),
        )
    };
    if item.len().map_err(|_| bad())? != 3 {
        return Err(bad());
    }
    let b = vec3_any(&item.get_item(0)?, &format!("{name}[0] (body_b)"))?;
    let r = vec3_any(&item.get_item(1)?, &format!("{name}[1] (reference_i)"))?;
    let s: f64 = item.get_item(2)?.extract().map_err(|_| bad())?;
    Ok((b, r, s))
}

/// Reads a sequence of at most `N` observations.
fn parse_obs_list<const N: usize>(
    py: Python<'_>,
    vectors: &Bound<'_, PyAny>,
) -> PyResult<[Option<Obs>; N]> {
    let mut out: [Option<Obs>; N] = [None; N];
    for (k, item) in vectors.try_iter()?.enumerate() {
        let item = item?;
        let slot = out.get_mut(k).ok_or_else(|| {
            input_error(
                py,
                format!("`vectors` holds at most {N} observations; got more"),
            )
        })?;
        if !item.is_none() {
            *slot = Some(parse_obs(py, &item, &format!("vectors[{k}]"))?);
        }
    }
    Ok(out)
}

fn q_of<T: Real>(q: [f64; 4]) -> Option<UnitQuaternion<T>> {
    let [w, x, y, z] = q;
    quat::from_wxyz(T::lit(w), T::lit(x), T::lit(y), T::lit(z))
}

fn mat3<'py, T: Real>(py: Python<'py>, m: &nalgebra::Matrix3<T>) -> Bound<'py, PyAny> {
    let a = Array2::from_shape_fn((3, 3), |(i, j)| {
        m.get((i, j)).map_or(f64::NAN, |x| x.to_f64())
    });
    a.into_pyarray(py).into_any()
}

/// `q_ib` (4,) and `cov_att_b` (3, 3) of a solution, or `None` twice.
fn put_solution<T: Real>(
    py: Python<'_>,
    d: &Bound<'_, PyDict>,
    s: &Option<AttitudeSolution<T>>,
) -> PyResult<()> {
    match s {
        Some(s) => {
            d.set_item("q_ib", PyArray1::from_slice(py, &q_wxyz(&s.q_ib)))?;
            d.set_item("cov_att_b", mat3(py, &s.cov_att_b))?;
        }
        None => {
            d.set_item("q_ib", py.None())?;
            d.set_item("cov_att_b", py.None())?;
        }
    }
    Ok(())
}

fn triad_status_name(s: TriadStatus) -> &'static str {
    match s {
        TriadStatus::Ok => "ok",
        TriadStatus::MissingVector => "missing_vector",
        TriadStatus::InvalidVector => "invalid_vector",
        TriadStatus::NearParallel => "near_parallel",
    }
}

fn triad_run<'py, T: Real>(
    py: Python<'py>,
    first: &Obs,
    second: &Obs,
    min_separation_rad: f64,
    min_norm: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg =
        TriadConfig::new(T::lit(min_separation_rad), T::lit(min_norm)).cfg(py, "TriadConfig")?;
    let out = triad::step(&cfg, &Some(obs_of::<T>(first)), &Some(obs_of::<T>(second)));
    let d = PyDict::new(py);
    put_solution(py, &d, &out.solution)?;
    d.set_item("status", triad_status_name(out.status))?;
    d.set_item("first_is_primary", out.first_is_primary)?;
    Ok(d)
}

/// TRIAD (`adcs_core::estimation::triad`) from two observations `(body_b, reference_i, sigma_rad)`; the
/// one with the smaller sigma is the primary. Returns a dict: `q_ib` (4,) body → inertial or `None`,
/// `cov_att_b` (3, 3) rad² or `None`, `status` (`"ok"`, `"invalid_vector"`, `"near_parallel"`),
/// `first_is_primary`.
#[pyfunction]
#[pyo3(signature = (first, second, min_separation_rad = 0.01, min_norm = 1e-12, *, precision = "f64"))]
pub fn estimation_triad<'py>(
    py: Python<'py>,
    first: &Bound<'py, PyAny>,
    second: &Bound<'py, PyAny>,
    min_separation_rad: f64,
    min_norm: f64,
    precision: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let a = parse_obs(py, first, "first")?;
    let b = parse_obs(py, second, "second")?;
    match Precision::parse(py, precision)? {
        Precision::F64 => triad_run::<f64>(py, &a, &b, min_separation_rad, min_norm),
        Precision::F32 => triad_run::<f32>(py, &a, &b, min_separation_rad, min_norm),
    }
}

fn quest_status_name(s: QuestStatus) -> &'static str {
    match s {
        QuestStatus::Ok => "ok",
        QuestStatus::NotConverged => "not_converged",
        QuestStatus::TooFewVectors => "too_few_vectors",
        QuestStatus::NearParallel => "near_parallel",
        QuestStatus::Numerical => "numerical",
    }
}

/// Largest number of observations `estimation_quest` takes.
const QUEST_MAX: usize = 4;

fn quest_run<'py, T: Real>(
    py: Python<'py>,
    obs: &[Option<Obs>; QUEST_MAX],
    max_iterations: u8,
    min_separation_rad: f64,
    min_norm: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = QuestConfig::new(max_iterations, T::lit(min_separation_rad), T::lit(min_norm))
        .cfg(py, "QuestConfig")?;
    let o: [Option<VectorObservation<T>>; QUEST_MAX] = obs.map(|x| x.as_ref().map(obs_of::<T>));
    let out = quest::step(&cfg, &o);
    let d = PyDict::new(py);
    put_solution(py, &d, &out.solution)?;
    d.set_item("status", quest_status_name(out.status))?;
    d.set_item("used", out.used)?;
    d.set_item("invalid", out.invalid)?;
    d.set_item("iterations", out.iterations)?;
    d.set_item("loss", out.loss.to_f64())?;
    Ok(d)
}

/// QUEST (`adcs_core::estimation::quest`) over up to 4 observations `(body_b, reference_i, sigma_rad)`
/// (`None` entries are skipped). Returns a dict: `q_ib` (4,) or `None`, `cov_att_b` (3, 3) or `None`,
/// `status` (`"ok"`, `"not_converged"`, `"too_few_vectors"`, `"near_parallel"`, `"numerical"`), `used`,
/// `invalid`, `iterations`, `loss` (normalised Wahba loss `1 − λ`).
#[pyfunction]
#[pyo3(signature = (vectors, max_iterations = 5, min_separation_rad = 0.01, min_norm = 1e-12, *, precision = "f64"))]
pub fn estimation_quest<'py>(
    py: Python<'py>,
    vectors: &Bound<'py, PyAny>,
    max_iterations: u8,
    min_separation_rad: f64,
    min_norm: f64,
    precision: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let obs = parse_obs_list::<QUEST_MAX>(py, vectors)?;
    match Precision::parse(py, precision)? {
        Precision::F64 => quest_run::<f64>(py, &obs, max_iterations, min_separation_rad, min_norm),
        Precision::F32 => quest_run::<f32>(py, &obs, max_iterations, min_separation_rad, min_norm),
    }
}

#[derive(Clone, Copy)]
struct MekfCore<T: Real> {
    cfg: MekfConfig<T>,
    state: MekfState<T>,
}

/// The MEKF parameters in f64, in the order of `MekfParams`.
#[derive(Clone, Copy)]
struct ParamsF64 {
    dt_s: f64,
    arw: f64,
    rrw: f64,
    p0_att: f64,
    p0_bias: f64,
    gate_nis: f64,
    max_cov_trace: f64,
    max_bias: f64,
    gyro_range: f64,
    max_rej: u8,
}

fn mekf_core<T: Real>(py: Python<'_>, p: &ParamsF64) -> PyResult<MekfCore<T>> {
    let t = T::lit;
    let cfg = MekfConfig::new(MekfParams {
        dt_s: t(p.dt_s),
        arw_rad_sqrt_s: t(p.arw),
        rrw_rad_s_sqrt_s: t(p.rrw),
        p0_att_rad: t(p.p0_att),
        p0_bias_rad_s: t(p.p0_bias),
        gate_nis: t(p.gate_nis),
        max_cov_trace: t(p.max_cov_trace),
        max_bias_rad_s: t(p.max_bias),
        gyro_range_rad_s: t(p.gyro_range),
        max_consecutive_rejections: p.max_rej,
    })
    .cfg(py, "MekfConfig")?;
    Ok(MekfCore {
        cfg,
        state: MekfState::default(),
    })
}

/// One MEKF output in f64.
struct MekfOut {
    q_ib: [f64; 4],
    omega: [f64; 3],
    bias: [f64; 3],
    sigma: [f64; 3],
    status: mekf::MekfStatus,
}

fn mekf_step<T: Real>(
    c: &mut MekfCore<T>,
    gyro: Option<[f64; 3]>,
    vectors: &[Option<Obs>; MEKF_MAX_VECTORS],
    fallback: Option<[f64; 4]>,
) -> MekfOut {
    let input = mekf::MekfInput {
        gyro_b: gyro.map(v3::<T>),
        vectors: vectors.map(|x| x.as_ref().map(obs_of::<T>)),
        fallback_q_ib: fallback.and_then(q_of::<T>),
    };
    let out = mekf::step(&c.cfg, &mut c.state, &input);
    MekfOut {
        q_ib: q_wxyz(&out.q_ib),
        omega: to_f64(&out.omega_ib_b),
        bias: to_f64(&out.bias_b),
        sigma: to_f64(&out.sigma_att_rad),
        status: out.status,
    }
}

/// Multiplicative extended Kalman filter (`adcs_core::estimation::mekf`): gyro propagation with bias
/// estimation and sequential vector updates with an innovation gate. The keyword parameters are the fields
/// of `MekfParams` (validated once → `ConfigError` naming the field). `step(gyro_b, vectors=(),
/// fallback_q_ib=None)` runs one cycle every `dt_s`: the filter initialises from the first valid
/// `fallback_q_ib` (e.g. TRIAD/QUEST of the same vectors) and re-initialises from it after a divergence.
#[pyclass(module = "adcs.estimation", name = "Mekf")]
pub struct Mekf {
    inner: Prec<MekfCore<f32>, MekfCore<f64>>,
}

#[pymethods]
impl Mekf {
    #[new]
    #[pyo3(signature = (*, dt_s, arw_rad_sqrt_s, rrw_rad_s_sqrt_s, p0_att_rad, p0_bias_rad_s, gate_nis, max_cov_trace, max_bias_rad_s, gyro_range_rad_s, max_consecutive_rejections, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        dt_s: f64,
        arw_rad_sqrt_s: f64,
        rrw_rad_s_sqrt_s: f64,
        p0_att_rad: f64,
        p0_bias_rad_s: f64,
        gate_nis: f64,
        max_cov_trace: f64,
        max_bias_rad_s: f64,
        gyro_range_rad_s: f64,
        max_consecutive_rejections: u8,
        precision: &str,
    ) -> PyResult<Self> {
        let p = ParamsF64 {
            dt_s,
            arw: arw_rad_sqrt_s,
            rrw: rrw_rad_s_sqrt_s,
            p0_att: p0_att_rad,
            p0_bias: p0_bias_rad_s,
            gate_nis,
            max_cov_trace,
            max_bias: max_bias_rad_s,
            gyro_range: gyro_range_rad_s,
            max_rej: max_consecutive_rejections,
        };
        let inner = prec_new!(py, precision, |T| mekf_core::<T>(py, &p)?);
        Ok(Self { inner })
    }

    /// One filter cycle. `gyro_b` (3,) rad/s or `None` (unavailable); `vectors` up to 4 observations
    /// `(body_b, reference_i, sigma_rad)` (`None` entries skipped); `fallback_q_ib` (4,) for
    /// (re-)initialisation. Returns a dict: `q_ib` (4,), `omega_ib_b` (3,), `bias_b` (3,), `sigma_att_rad`
    /// (3,), `status` (dict of the `MekfStatus` fields). Never fails on values.
    #[pyo3(signature = (gyro_b, vectors = None, fallback_q_ib = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        gyro_b: Option<&Bound<'py, PyAny>>,
        vectors: Option<&Bound<'py, PyAny>>,
        fallback_q_ib: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let gyro = opt_vec3(gyro_b, "gyro_b")?;
        let obs = match vectors {
            Some(v) if !v.is_none() => parse_obs_list::<MEKF_MAX_VECTORS>(py, v)?,
            _ => [None; MEKF_MAX_VECTORS],
        };
        let fb = opt_q4(py, fallback_q_ib, "fallback_q_ib")?;
        let out = prec!(&mut self.inner, |c| mekf_step(c, gyro, &obs, fb));
        let d = PyDict::new(py);
        d.set_item("q_ib", PyArray1::from_slice(py, &out.q_ib))?;
        d.set_item("omega_ib_b", PyArray1::from_slice(py, &out.omega))?;
        d.set_item("bias_b", PyArray1::from_slice(py, &out.bias))?;
        d.set_item("sigma_att_rad", PyArray1::from_slice(py, &out.sigma))?;
        let s = PyDict::new(py);
        let st = out.status;
        s.set_item("initialized", st.initialized)?;
        s.set_item("initialized_now", st.initialized_now)?;
        s.set_item("gyro_invalid", st.gyro_invalid)?;
        s.set_item("used", st.used)?;
        s.set_item("rejected", st.rejected)?;
        s.set_item("invalid", st.invalid)?;
        s.set_item("reset", st.reset)?;
        s.set_item("reinflated", st.reinflated)?;
        d.set_item("status", s)?;
        Ok(d)
    }

    /// Forgets the estimate (the next step needs a `fallback_q_ib` again).
    fn reset(&mut self) {
        prec!(&mut self.inner, |c| c.state = MekfState::default());
    }

    /// `True` once the filter holds an estimate.
    #[getter]
    fn initialized(&self) -> bool {
        prec!(&self.inner, |c| c.state.initialized)
    }

    /// Error covariance of `(δθ_b, δb)`, shape (6, 6).
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let a = prec!(&self.inner, |c| Array2::from_shape_fn((6, 6), |ij| {
            c.state.p.get(ij).map_or(f64::NAN, |x| x.to_f64())
        }));
        a.into_pyarray(py).into_any()
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

#[derive(Clone, Copy)]
struct MagMonCore<T: Real> {
    cfg: MagMonitorConfig<T>,
    state: MagMonitorState<T>,
}

fn fault_name(f: MagFault) -> &'static str {
    match f {
        MagFault::None => "none",
        MagFault::Magnitude => "magnitude",
        MagFault::Frozen => "frozen",
    }
}

/// Magnetometer health monitor (`adcs_core::estimation::mag_monitor`): the magnetometer is declared
/// failed (latched) when `| |B_meas| − |B_ref| | > abs_tol_t + rel_tol·|B_ref|` for `persistence_cycles`
/// consecutive steps, or after `frozen_cycles` bit-identical samples. `step(mag_b_t, b_ref_norm_t)`
/// returns `{"failed", "newly_failed", "fault", "status"}` (`fault`: `"none"`, `"magnitude"` or
/// `"frozen"`); `clear()` is the ground command that resets it.
#[pyclass(module = "adcs.estimation", name = "MagMonitor")]
pub struct MagMonitor {
    inner: Prec<MagMonCore<f32>, MagMonCore<f64>>,
}

#[pymethods]
impl MagMonitor {
    #[new]
    #[pyo3(signature = (abs_tol_t, rel_tol, persistence_cycles, frozen_cycles, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        abs_tol_t: f64,
        rel_tol: f64,
        persistence_cycles: u16,
        frozen_cycles: u16,
        precision: &str,
    ) -> PyResult<Self> {
        let inner = prec_new!(py, precision, |T| MagMonCore::<T> {
            cfg: MagMonitorConfig::new(
                T::lit(abs_tol_t),
                T::lit(rel_tol),
                persistence_cycles,
                frozen_cycles
            )
            .cfg(py, "MagMonitorConfig")?,
            state: MagMonitorState::default(),
        });
        Ok(Self { inner })
    }

    /// One monitor step: the calibrated sample (T, body; `None` if not read: `STALE`, no count changes)
    /// and `|B|` of the on-board field model at the spacecraft (T; `None` without a position: only the
    /// frozen test runs).
    #[pyo3(signature = (mag_b_t = None, b_ref_norm_t = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        mag_b_t: Option<&Bound<'py, PyAny>>,
        b_ref_norm_t: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = mag_b_t.map(|v| vec3_any(v, "mag_b_t")).transpose()?;
        let out = prec!(&mut self.inner, |c, T| mag_monitor::step(
            &c.cfg,
            &mut c.state,
            &MagMonitorInput {
                mag_b_t: b.map(v3),
                b_ref_norm_t: b_ref_norm_t.map(T::lit),
            },
        ));
        let d = PyDict::new(py);
        d.set_item("failed", out.failed)?;
        d.set_item("newly_failed", out.newly_failed)?;
        d.set_item("fault", fault_name(out.fault))?;
        d.set_item("status", out.status.bits())?;
        Ok(d)
    }

    /// The latched verdict.
    #[getter]
    fn failed(&self) -> bool {
        prec!(&self.inner, |c| c.state.failed())
    }

    /// Its cause: `"none"`, `"magnitude"` or `"frozen"`.
    #[getter]
    fn fault(&self) -> &'static str {
        fault_name(prec!(&self.inner, |c| c.state.fault()))
    }

    /// Clears the verdict and the counts (ground command).
    fn clear(&mut self) {
        prec!(&mut self.inner, |c| c.state.clear());
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

#[derive(Clone, Copy)]
struct GyroMonCore<T: Real> {
    cfg: GyroMonitorConfig<T>,
    state: GyroMonitorState<T>,
}

fn gyro_fault_name(f: GyroFault) -> &'static str {
    match f {
        GyroFault::None => "none",
        GyroFault::Inconsistent => "inconsistent",
        GyroFault::Frozen => "frozen",
        GyroFault::Silent => "silent",
    }
}

/// Gyro health monitor (`adcs_core::estimation::gyro_monitor`): the gyro's rate perpendicular to the
/// field against the magnetometer-derived one (residual low-passed with `smoothing`), above
/// `abs_tol_rad_s + rel_tol·|P ω_gyro|` for `persistence_cycles` steps, or `frozen_cycles` bit-identical
/// samples, or `persistence_cycles` without a usable sample, declare it failed (latched).
/// `step(gyro_b_rad_s, mag_b_t, mag_pending=False)` returns `{"failed",
/// "newly_failed", "fault", "substitute_rate_b_rad_s", "status"}` (`fault`: `"none"`, `"inconsistent"`,
/// `"frozen"` or `"silent"`; the substitute is `None` while the witness warms up); `clear()` is the ground command.
#[pyclass(module = "adcs.estimation", name = "GyroMonitor")]
pub struct GyroMonitor {
    inner: Prec<GyroMonCore<f32>, GyroMonCore<f64>>,
}

#[pymethods]
impl GyroMonitor {
    #[new]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (dt_s, min_field_t, smoothing, abs_tol_rad_s, rel_tol, persistence_cycles,
                        frozen_cycles, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        dt_s: f64,
        min_field_t: f64,
        smoothing: f64,
        abs_tol_rad_s: f64,
        rel_tol: f64,
        persistence_cycles: u16,
        frozen_cycles: u16,
        precision: &str,
    ) -> PyResult<Self> {
        let inner = prec_new!(py, precision, |T| GyroMonCore::<T> {
            cfg: GyroMonitorConfig::new(GyroMonitorParams {
                dt_s: T::lit(dt_s),
                min_field_t: T::lit(min_field_t),
                smoothing: T::lit(smoothing),
                abs_tol_rad_s: T::lit(abs_tol_rad_s),
                rel_tol: T::lit(rel_tol),
                persistence_cycles,
                frozen_cycles
            })
            .cfg(py, "GyroMonitorConfig")?,
            state: GyroMonitorState::default(),
        });
        Ok(Self { inner })
    }

    /// One monitor step: the gyro sample (rad/s, body; `None` if not read), the magnetometer sample of
    /// the cycle (T, body; `None` if not read or not trusted) and whether the magnetometer's own monitor
    /// has evidence pending against it (the consistency count is then held); `over_range`: the gyro
    /// sample is at or beyond the sensor's range (saturated), so it is not judged and every count is
    /// held.
    #[pyo3(signature = (gyro_b_rad_s = None, mag_b_t = None, mag_pending = false, over_range = false))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        gyro_b_rad_s: Option<&Bound<'py, PyAny>>,
        mag_b_t: Option<&Bound<'py, PyAny>>,
        mag_pending: bool,
        over_range: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let g = gyro_b_rad_s
            .map(|v| vec3_any(v, "gyro_b_rad_s"))
            .transpose()?;
        let b = mag_b_t.map(|v| vec3_any(v, "mag_b_t")).transpose()?;
        let (failed, newly, fault, sub, status) = prec!(&mut self.inner, |c| {
            let o = gyro_monitor::step(
                &c.cfg,
                &mut c.state,
                &GyroMonitorInput {
                    gyro_b_rad_s: g.map(v3),
                    mag_b_t: b.map(v3),
                    mag_pending,
                    over_range,
                },
            );
            let sub = o.substitute_rate_b_rad_s.map(|v| to_f64(&v));
            (o.failed, o.newly_failed, o.fault, sub, o.status)
        });
        let d = PyDict::new(py);
        d.set_item("failed", failed)?;
        d.set_item("newly_failed", newly)?;
        d.set_item("fault", gyro_fault_name(fault))?;
        d.set_item(
            "substitute_rate_b_rad_s",
            sub.map(|v| PyArray1::from_slice(py, &v)),
        )?;
        d.set_item("status", status.bits())?;
        Ok(d)
    }

    /// The latched verdict.
    #[getter]
    fn failed(&self) -> bool {
        prec!(&self.inner, |c| c.state.failed())
    }

    /// Its cause: `"none"`, `"inconsistent"`, `"frozen"` or `"silent"`.
    #[getter]
    fn fault(&self) -> &'static str {
        gyro_fault_name(prec!(&self.inner, |c| c.state.fault()))
    }

    /// Clears the verdict and the counts, keeping the witness warm (ground command).
    fn clear(&mut self) {
        prec!(&mut self.inner, |c| c.state.clear());
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

/// Adds the classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Mekf>()?;
    m.add_class::<MagMonitor>()?;
    m.add_class::<GyroMonitor>()?;
    m.add_function(wrap_pyfunction!(estimation_triad, m)?)?;
    m.add_function(wrap_pyfunction!(estimation_quest, m)?)?;
    Ok(())
}
