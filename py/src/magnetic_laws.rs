//! Wrappers of the remaining magnetorquer laws of `adcs_core` (branch `py3`), each a `#[pyclass]` holding its
//! validated config (and state) with a `step(...)` that calls the flight code once:
//! * `BdotBangBang`: bang-bang B-dot with a per-axis Schmitt trigger (`control::bdot_bang_bang`);
//! * `TimeSharing`: magnetometer/torquer duty cycle (`control::time_sharing`), `Phase`, and `gate`;
//! * `MomentumManagement`: reaction-wheel unloading with magnetorquers (`control::momentum_management`);
//! * `RodDrive`: dipole → per-rod current and PWM duty (`actuation::rod_drive`), vectorised over dipoles.
//! * `RodMonitor`: rod health from sensed coil currents against the drive (`actuation::rod_monitor`).
//!
//! Configs are validated once (→ `adcs.ConfigError` naming the field); `step` never fails on values (NaN
//! goes to the flight code, which zeroes the command and sets a status bit); `precision="f32"` runs the
//! flight scalar type.

use crate::arrays::{Col, arg_nonfinite, fixed, map, split, vec3_any};
use crate::control::DipoleCommand;
use crate::errors::{ConfigResultExt, input_error};
use adcs_core::Real;
use adcs_core::actuation::dipole::DipoleConfig;
use adcs_core::actuation::rod_drive::{self, RodConfig};
use adcs_core::actuation::rod_monitor::{self, RodMonitorConfig, RodMonitorInput, RodMonitorState};
use adcs_core::actuation::{DipoleCommand as CoreDipoleCommand, MagSample};
use adcs_core::control::Status;
use adcs_core::control::bdot::DifferentiatorConfig;
use adcs_core::control::bdot_bang_bang::{self as bb, BangBangConfig, BangBangState};
use adcs_core::control::momentum_management::{self as mm, MomentumConfig, MomentumInput};
use adcs_core::control::time_sharing::{self as ts, TimeSharingConfig, TimeSharingState};
use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

pub(crate) fn v3<T: Real>(v: [f64; 3]) -> Vector3<T> {
    let [x, y, z] = v;
    Vector3::new(T::lit(x), T::lit(y), T::lit(z))
}

pub(crate) fn to_f64<T: Real>(v: &Vector3<T>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

pub(crate) fn precision_error(py: Python<'_>, other: &str) -> PyErr {
    input_error(
        py,
        format!("`precision` must be \"f64\" or \"f32\"; got {other:?}"),
    )
}

fn mag<T: Real>(b: [f64; 3], valid: bool) -> MagSample<T> {
    MagSample {
        b_field_b_t: v3(b),
        valid,
    }
}

fn alloc<T: Real>(py: Python<'_>, lim: [f64; 3], min_field_t: f64) -> PyResult<DipoleConfig<T>> {
    DipoleConfig::new(v3::<T>(lim), T::lit(min_field_t)).cfg(py, "DipoleConfig")
}

// --- bang-bang B-dot ----------------------------------------------------------------------------------

#[derive(Clone, Copy)]
struct BbCore<T: Real> {
    cfg: BangBangConfig<T>,
    state: BangBangState<T>,
}

#[derive(Clone, Copy)]
enum BbInner {
    F32(BbCore<f32>),
    F64(BbCore<f64>),
}

/// Config arguments of `BdotBangBang` in f64.
struct BbArgs {
    lim: [f64; 3],
    min_field_t: f64,
    on: f64,
    off: f64,
    dt_s: f64,
    tau: f64,
    gap: u32,
}

fn bb_core<T: Real>(py: Python<'_>, a: &BbArgs) -> PyResult<BbCore<T>> {
    let diff = DifferentiatorConfig::new(T::lit(a.dt_s), T::lit(a.tau), a.gap)
        .cfg(py, "DifferentiatorConfig")?;
    let cfg = BangBangConfig::new(
        alloc(py, a.lim, a.min_field_t)?,
        T::lit(a.on),
        T::lit(a.off),
        diff,
    )
    .cfg(py, "BangBangConfig")?;
    Ok(BbCore {
        cfg,
        state: BangBangState::default(),
    })
}

/// Bang-bang B-dot (`adcs_core::control::bdot_bang_bang`): each rod at `±max_dipole_b_am2[k]` against the
/// sign of `Ḃ_k`, switched on above `on_threshold_t_s` and off below `off_threshold_t_s` (T/s). `step`
/// takes one magnetometer sample (T, body) every `dt_s` and returns a `DipoleCommand`.
#[pyclass(module = "adcs", name = "BdotBangBang")]
pub struct BdotBangBang {
    inner: BbInner,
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
        let a = BbArgs {
            lim: vec3_any(max_dipole_b_am2, "max_dipole_b_am2")?,
            min_field_t,
            on: on_threshold_t_s,
            off: off_threshold_t_s,
            dt_s,
            tau: filter_tau_s,
            gap: max_gap_samples,
        };
        let inner = match precision {
            "f64" => BbInner::F64(bb_core(py, &a)?),
            "f32" => BbInner::F32(bb_core(py, &a)?),
            other => return Err(precision_error(py, other)),
        };
        Ok(Self { inner })
    }

    /// One step on one magnetometer sample; never fails on values (NaN or `valid=False` → all rods off, a
    /// status bit, every switch reset).
    #[pyo3(signature = (b_field_b_t, valid = true))]
    fn step(&mut self, b_field_b_t: &Bound<'_, PyAny>, valid: bool) -> PyResult<DipoleCommand> {
        let b = vec3_any(b_field_b_t, "b_field_b_t")?;
        Ok(match &mut self.inner {
            BbInner::F32(c) => DipoleCommand::of(&bb::step(&c.cfg, &mut c.state, &mag(b, valid))),
            BbInner::F64(c) => DipoleCommand::of(&bb::step(&c.cfg, &mut c.state, &mag(b, valid))),
        })
    }

    /// Forgets the previous sample and opens every switch.
    fn reset(&mut self) {
        match &mut self.inner {
            BbInner::F32(c) => c.state = BangBangState::default(),
            BbInner::F64(c) => c.state = BangBangState::default(),
        }
    }

    /// Per-axis switch state `(s_x, s_y, s_z)`, each −1, 0 or +1 (the sign of the commanded dipole).
    #[getter]
    fn switch(&self) -> (i8, i8, i8) {
        let [x, y, z] = match &self.inner {
            BbInner::F32(c) => c.state.switch,
            BbInner::F64(c) => c.state.switch,
        };
        (x, y, z)
    }

    /// The filtered field derivative Ḃ (T/s, body frame) held in the state.
    #[getter]
    fn bdot_b_t_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = match &self.inner {
            BbInner::F32(c) => to_f64(&c.state.diff.bdot_b_t_s),
            BbInner::F64(c) => to_f64(&c.state.diff.bdot_b_t_s),
        };
        PyArray1::from_slice(py, &v)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            BbInner::F32(_) => "f32",
            BbInner::F64(_) => "f64",
        }
    }
}

// --- time sharing -------------------------------------------------------------------------------------

/// What one flight-software step of the time-sharing cycle may do (`control::time_sharing::Phase`).
#[pyclass(module = "adcs", name = "Phase", frozen)]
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

#[derive(Clone, Copy)]
enum TsInner {
    F32(TimeSharingConfig<f32>),
    F64(TimeSharingConfig<f64>),
}

/// Magnetometer/torquer time sharing (`adcs_core::control::time_sharing`): a cycle of `period_steps`
/// flight-software steps (`fsw_dt_s` each) opening with `off_steps` steps with every rod off, the last of
/// which gives the cycle's clean sample. `step()` returns this step's `Phase` and advances the cycle.
#[pyclass(module = "adcs", name = "TimeSharing")]
pub struct TimeSharing {
    inner: TsInner,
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
        let inner = match precision {
            "f64" => TsInner::F64(
                TimeSharingConfig::new(period_steps, off_steps, fsw_dt_s)
                    .cfg(py, "TimeSharingConfig")?,
            ),
            "f32" => TsInner::F32(
                TimeSharingConfig::new(period_steps, off_steps, fsw_dt_s as f32)
                    .cfg(py, "TimeSharingConfig")?,
            ),
            other => return Err(precision_error(py, other)),
        };
        Ok(Self {
            inner,
            state: TimeSharingState::default(),
        })
    }

    /// This step's phase; advances the cycle. Never fails.
    fn step(&mut self) -> Phase {
        let p = match &self.inner {
            TsInner::F32(c) => ts::step(c, &mut self.state),
            TsInner::F64(c) => ts::step(c, &mut self.state),
        };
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
        match &self.inner {
            TsInner::F32(c) => c.sample_interval_s().to_f64(),
            TsInner::F64(c) => c.sample_interval_s(),
        }
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            TsInner::F32(_) => "f32",
            TsInner::F64(_) => "f64",
        }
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
    let c = CoreDipoleCommand {
        dipole_b_am2: v3::<f64>(command.dipole()),
        status: Status(command.status_bits()),
    };
    DipoleCommand::of(&ts::gate(&p, &c))
}

// --- momentum management ------------------------------------------------------------------------------

#[derive(Clone, Copy)]
enum MmInner {
    F32(MomentumConfig<f32>),
    F64(MomentumConfig<f64>),
}

fn mm_cfg<T: Real>(
    py: Python<'_>,
    gain_per_s: f64,
    h_ref: [f64; 3],
    lim: [f64; 3],
    min_field_t: f64,
) -> PyResult<MomentumConfig<T>> {
    MomentumConfig::new(T::lit(gain_per_s), v3(h_ref), alloc(py, lim, min_field_t)?)
        .cfg(py, "MomentumConfig")
}

fn mm_step<T: Real>(
    cfg: &MomentumConfig<T>,
    h: [f64; 3],
    momentum_valid: bool,
    b: [f64; 3],
    mag_valid: bool,
) -> (DipoleCommand, [f64; 3]) {
    let out = mm::step(
        cfg,
        &MomentumInput {
            h_wheels_b_nms: v3(h),
            momentum_valid,
            mag: mag(b, mag_valid),
        },
    );
    (
        DipoleCommand::of(&out.command),
        to_f64(&out.realized_torque_b_nm),
    )
}

/// Reaction-wheel momentum management with magnetorquers (`adcs_core::control::momentum_management`):
/// desired torque `τ = −gain_per_s (h_w − h_ref_b_nms)`, dipole `L = B×τ/|B|²` (seed B eq. (5)) limited
/// per axis. `step(h_wheels_b_nms, b_field_b_t, ...)` returns `(DipoleCommand, realized_torque_b_nm)`
/// with the realized torque `L×B` (N·m, zero when the command is zero) for wheel feedforward.
#[pyclass(module = "adcs", name = "MomentumManagement")]
pub struct MomentumManagement {
    inner: MmInner,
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
        let inner = match precision {
            "f64" => MmInner::F64(mm_cfg(py, gain_per_s, h, lim, min_field_t)?),
            "f32" => MmInner::F32(mm_cfg(py, gain_per_s, h, lim, min_field_t)?),
            other => return Err(precision_error(py, other)),
        };
        Ok(Self { inner })
    }

    /// One step; never fails on values (NaN momentum → `MOMENTUM_INVALID`, NaN field → `FIELD_INVALID`,
    /// zero dipole).
    #[pyo3(signature = (h_wheels_b_nms, b_field_b_t, momentum_valid = true, mag_valid = true))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        h_wheels_b_nms: &Bound<'py, PyAny>,
        b_field_b_t: &Bound<'py, PyAny>,
        momentum_valid: bool,
        mag_valid: bool,
    ) -> PyResult<(DipoleCommand, Bound<'py, PyArray1<f64>>)> {
        let h = vec3_any(h_wheels_b_nms, "h_wheels_b_nms")?;
        let b = vec3_any(b_field_b_t, "b_field_b_t")?;
        let (cmd, t) = match &self.inner {
            MmInner::F32(c) => mm_step(c, h, momentum_valid, b, mag_valid),
            MmInner::F64(c) => mm_step(c, h, momentum_valid, b, mag_valid),
        };
        Ok((cmd, PyArray1::from_slice(py, &t)))
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            MmInner::F32(_) => "f32",
            MmInner::F64(_) => "f64",
        }
    }
}

// --- rod drive ----------------------------------------------------------------------------------------

#[derive(Clone, Copy)]
enum RodInner {
    F32(RodConfig<f32>),
    F64(RodConfig<f64>),
}

fn rod_row<T: Real>(cfg: &RodConfig<T>, m: [f64; 3], failed: [bool; 3], out: &mut [f64]) {
    let c = rod_drive::drive(cfg, &v3(m), failed);
    let vals = to_f64(&c.current_a)
        .into_iter()
        .chain(to_f64(&c.duty))
        .chain(std::iter::once(f64::from(c.status.bits())));
    for (o, x) in out.iter_mut().zip(vals) {
        *o = x;
    }
}

/// Rod drive (`adcs_core::actuation::rod_drive`): three rods along the body axes with the linear model
/// `m_k = gain_am2_per_a[k] · i_k` and `|i_k| ≤ max_current_a[k]`. `step(dipole_b_am2, failed=...)` (one
/// dipole (3,) or a batch (..., 3); stateless) returns `{"current_a", "duty", "status"}`.
#[pyclass(module = "adcs", name = "RodDrive")]
pub struct RodDrive {
    inner: RodInner,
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
        let inner = match precision {
            "f64" => RodInner::F64(RodConfig::new(v3(g), v3(i)).cfg(py, "RodConfig")?),
            "f32" => RodInner::F32(RodConfig::new(v3(g), v3(i)).cfg(py, "RodConfig")?),
            other => return Err(precision_error(py, other)),
        };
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
                match &inner {
                    RodInner::F32(c) => rod_row(c, m, failed, out),
                    RodInner::F64(c) => rod_row(c, m, failed, out),
                }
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
        let v = match &self.inner {
            RodInner::F32(c) => to_f64(&c.max_dipole_b_am2()),
            RodInner::F64(c) => to_f64(&c.max_dipole_b_am2()),
        };
        PyArray1::from_slice(py, &v)
    }

    /// Maximum currents (A).
    #[getter]
    fn max_current_a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v = match &self.inner {
            RodInner::F32(c) => to_f64(&c.max_current_a()),
            RodInner::F64(c) => to_f64(&c.max_current_a()),
        };
        PyArray1::from_slice(py, &v)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        match self.inner {
            RodInner::F32(_) => "f32",
            RodInner::F64(_) => "f64",
        }
    }
}

/// Adds the classes and functions to the module.
// --- rod monitor --------------------------------------------------------------------------------------

#[derive(Clone, Copy)]
enum MonInner {
    F32(RodMonitorConfig<f32>),
    F64(RodMonitorConfig<f64>),
}

/// Rod health monitor (`adcs_core::actuation::rod_monitor`): rod `k` is declared failed (latched) when
/// `|i_sensed,k − m_k/g_k| > abs_tol_a + rel_tol·|m_k/g_k|` for `persistence_cycles` consecutive steps.
/// `step(driven_dipole_b_am2, sensed_current_a)` returns `{"failed", "newly_failed", "status"}`; `clear()`
/// is the ground command that resets it.
#[pyclass(module = "adcs", name = "RodMonitor")]
pub struct RodMonitor {
    inner: MonInner,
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
        let inner = match precision {
            "f64" => MonInner::F64(
                RodMonitorConfig::new(v3(g), abs_tol_a, rel_tol, persistence_cycles)
                    .cfg(py, "RodMonitorConfig")?,
            ),
            "f32" => MonInner::F32(
                RodMonitorConfig::new(v3(g), abs_tol_a as f32, rel_tol as f32, persistence_cycles)
                    .cfg(py, "RodMonitorConfig")?,
            ),
            other => return Err(precision_error(py, other)),
        };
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
        let i = sensed_current_a
            .map(|c| vec3_any(c, "sensed_current_a"))
            .transpose()?;
        let out = match &self.inner {
            MonInner::F32(c) => rod_monitor::step(
                c,
                &mut self.state,
                &RodMonitorInput {
                    driven_dipole_b_am2: v3(m),
                    sensed_current_a: i.map(v3),
                },
            ),
            MonInner::F64(c) => rod_monitor::step(
                c,
                &mut self.state,
                &RodMonitorInput {
                    driven_dipole_b_am2: v3(m),
                    sensed_current_a: i.map(v3),
                },
            ),
        };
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
        match self.inner {
            MonInner::F32(_) => "f32",
            MonInner::F64(_) => "f64",
        }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<BdotBangBang>()?;
    m.add_class::<Phase>()?;
    m.add_class::<TimeSharing>()?;
    m.add_class::<MomentumManagement>()?;
    m.add_class::<RodDrive>()?;
    m.add_class::<RodMonitor>()?;
    m.add_function(wrap_pyfunction!(control_time_sharing_gate, m)?)?;
    Ok(())
}
