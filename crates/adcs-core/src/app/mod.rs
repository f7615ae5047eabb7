//! The flight application: one fixed-rate ADCS cycle, as an on-board computer's ADCS task runs it.
//!
//! [`step`] is a sequence of named steps, each a function in the (private) module of its job:
//!
//! 1. **Screening** (`fdir::screen`) — which samples of the cycle are usable.
//! 2. **Reference models** (`references`) — IGRF-14 in the inertial frame at the spacecraft position,
//!    evaluated every `igrf_period_steps` cycles and extrapolated linearly in between, and the Sun
//!    direction (J2000) at the same rate.
//! 3. **Sensor FDIR** (`fdir`) — the magnetometer and gyro health monitors: a failed magnetometer is
//!    no longer used (a sensor fault for the mode manager, hence SAFE with the rods off); a failed gyro
//!    is replaced by the magnetometer-derived rate perpendicular to the field.
//! 4. **Determination** (`determination`) — the MEKF with the gyro, the magnetometer and the Sun
//!    sensor against the models, initialised from TRIAD; or the caller's truth (analysis only).
//! 5. **Rod FDIR** (`fdir::rods`) — the rod monitor's verdicts and the rods reported failed.
//! 6. **Mode, law and allocation** (`laws`) — the mode manager's choice, the active law, and its dipole
//!    re-allocated to the healthy rods when one is failed (all three failed: an actuator fault, SAFE,
//!    rods off). The torque demand is also returned for a wheel-equipped spacecraft.
//!
//! **Invalid and out-of-range samples.** No invalid sample may read as "calm":
//!
//! * A gyro sample at or beyond the range (`MekfParams::gyro_range_rad_s`, a saturated gyro) means "rate
//!   unknown, large" ([`RateSource::OverRange`]): not a rate (`rate_valid` false), a tumble for the
//!   mode manager ([`crate::modes::ModeInput::rate_over_range`]: DETUMBLE is kept or re-entered, never
//!   left on it, and its B-dot runs on the magnetometer alone), `RATE_OVER_RANGE` in the law status,
//!   not judged by the gyro monitor (saturated is not failed), and the estimator restarted from TRIAD
//!   each such cycle (its held rate would propagate a wrong attitude; the attitude is then flagged not
//!   valid).
//! * A missing or non-finite sample (any sensor) is "no sample": the flag of what needs it is off
//!   (rate, field, Sun, position), which the mode manager reads as a fault of the mode that needs it,
//!   never as a condition met; the gyro monitor declares a gyro silent after its persistence time.
//! * The substitute for a failed gyro is the rate perpendicular to the field, a lower bound of `|ω|`:
//!   a spin hidden along the field cannot stay hidden for a calm time of a minute at a tumble rate, since
//!   the field direction turns along the orbit (about 0.13°/s) while the spin axis stays inertially
//!   fixed, so the perpendicular part grows with the tumble rate.
//! * The estimator's bias estimate is limited to `max_bias_rad_s` and the witness chord to `3/dt_s`:
//!   both limits cut large values to large values, never to zero.
//!
//! Everything is bounded: no loop depends on data, no allocation, and every output is finite and within
//! the configured limits for any input.

use crate::Real;
use crate::actuation::MagSample;
use crate::actuation::dipole::DipoleConfig;
use crate::actuation::rod_monitor::{RodMonitorConfig, RodMonitorState};
use crate::control::Status;
use crate::control::bdot;
use crate::control::quaternion_feedback::{TrackingConfig, TrackingState};
use crate::control::safe_sun_spin::SafeSunSpinConfig;
use crate::control::sun_pointing_seed_b::SunPointingConfig;
use crate::error::ConfigError;
use crate::estimation::gyro_monitor::{GyroFault, GyroMonitorConfig, GyroMonitorState};
use crate::estimation::mag_monitor::{MagFault, MagMonitorConfig, MagMonitorState};
use crate::estimation::mekf::{MekfConfig, MekfState, MekfStatus};
use crate::estimation::triad::TriadConfig;
use crate::guidance::replan::{ReplanConfig, ReplanState};
use crate::math::vector::all_finite;
use crate::models::igrf::IgrfCoeffs;
use crate::models::time::Epoch;
use crate::modes::{ActiveLaw, Mode, ModeCommand, ModeConfig, ModeState, ModeStatus};
use nalgebra::{UnitQuaternion, Vector3};
use telecommand::Sensor;

pub mod checkpoint;
pub mod crc;
mod determination;
mod example;
mod fdir;
mod laws;
#[cfg(test)]
mod ops_tests;
pub mod overrun;
mod references;
pub mod telecommand;
pub mod telemetry;

pub use example::example_params;
pub use laws::trajectory_frame;
pub use references::IGRF_COEFFS_PERIOD;

/// What the Sun-pointing mode runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SunPointingLaw {
    /// Keep the major-axis Sun spin of Sun acquisition (a CubeSat's power-positive mode).
    Spin,
    /// Seed B law (9) or (10) with the dipole law (6) (a gyrostat with momentum along x1).
    SeedB,
}

/// Sub-configurations of the cycle (each validated by its own constructor). A flight build configures
/// the cycle from its parameter table ([`crate::params::ParamTable::fsw_config`]), which builds these
/// with one cycle period; building them by hand is for analysis.
#[derive(Debug, Clone, Copy)]
pub struct FswParams<T: Real> {
    /// Cycle period, s (the laws' own `dt_s` must equal it).
    pub dt_s: T,
    /// Estimator.
    pub mekf: MekfConfig<T>,
    /// Initialisation of the estimator.
    pub triad: TriadConfig<T>,
    /// Magnetometer direction noise, 1σ rad (MEKF and TRIAD weight).
    pub mag_sigma_rad: T,
    /// Sun sensor direction noise, 1σ rad.
    pub sun_sigma_rad: T,
    /// Mode manager.
    pub modes: ModeConfig<T>,
    /// Detumbling law.
    pub bdot: bdot::BdotConfig<T>,
    /// Sun acquisition / safe mode law.
    pub spin: SafeSunSpinConfig<T>,
    /// Sun-pointing mode law.
    pub sun_pointing_law: SunPointingLaw,
    /// Seed B law (used when `sun_pointing_law` is `SeedB`).
    pub seed_b: Option<SunPointingConfig<T>>,
    /// Quaternion feedback for target tracking.
    pub tracking: TrackingConfig<T>,
    /// Torque → dipole allocation for quaternion feedback.
    pub dipole: DipoleConfig<T>,
    /// Seed A reorientation (quintic programs, inverse dynamics, re-planning, terminal hold) for the
    /// target-tracking mode; its torque goes to a torque actuator (reaction wheels), not to the rods.
    /// `None`: target tracking is quaternion feedback to `FswInput::target_q_ir` through the rods.
    pub replan: Option<ReplanConfig<T>>,
    /// IGRF degree (1..=13).
    pub igrf_degree: usize,
    /// IGRF evaluated every this many cycles, `>= 1`.
    pub igrf_period_steps: u32,
    /// Rod health monitor on the sensed coil currents ([`FswInput::rod_current_a`]); `None`: no
    /// on-board detection (failures only through [`FswInput::rods_failed`]).
    pub rod_monitor: Option<RodMonitorConfig<T>>,
    /// Magnetometer health monitor (magnitude against the on-board field model, frozen output); `None`:
    /// no on-board detection.
    pub mag_monitor: Option<MagMonitorConfig<T>>,
    /// Gyro health monitor (consistency with the magnetometer-derived rate, frozen output); `None`: no
    /// on-board detection.
    pub gyro_monitor: Option<GyroMonitorConfig<T>>,
    /// Magnetometer to body rotation `q_bs` ([`FswInput::mag_b_t`] is in the sensor axes and is turned
    /// into the body ones by it); `None`: the sensor axes are the body axes.
    pub mag_align_q_bs: Option<UnitQuaternion<T>>,
    /// Gyro to body rotation `q_bs` (the range check applies on the sensor axes, before it); `None`:
    /// the body axes.
    pub gyro_align_q_bs: Option<UnitQuaternion<T>>,
    /// Sun sensor to body rotation `q_bs`; `None`: the body axes.
    pub sun_align_q_bs: Option<UnitQuaternion<T>>,
    /// Dipole each rod makes per dipole commanded (its calibrated gain), each in `[0.5, 2]`: the laws
    /// allocate made dipoles (`dipole` limits already scaled), and the cycle commands each component
    /// divided by its factor, so the command stays within the unscaled rod limits.
    pub rod_scale: Vector3<T>,
}

/// Validated configuration of the flight cycle.
#[derive(Debug, Clone, Copy)]
pub struct FswConfig<T: Real> {
    p: FswParams<T>,
}

impl<T: Real> FswConfig<T> {
    /// Checks the parameters that are not already checked by the sub-configurations, and that every
    /// sub-configuration with a step period of its own (estimator, B-dot differentiator, tracking law,
    /// re-planning guidance, gyro monitor) runs at the cycle period `dt_s` (to 1e-6 relative): a law
    /// stepped at another rate than it was designed for differentiates, integrates and propagates
    /// with the wrong interval.
    ///
    /// ```
    /// # use adcs_core::app::*;
    /// let p = adcs_core::app::example_params::<f32>().unwrap();
    /// assert!(FswConfig::new(p).is_ok());
    /// assert!(FswConfig::new(FswParams { igrf_period_steps: 0, ..p }).is_err());
    /// assert!(FswConfig::new(FswParams { sun_pointing_law: SunPointingLaw::SeedB, seed_b: None, ..p }).is_err());
    /// // The laws of example_params run at 10 Hz: a 5 Hz cycle is refused.
    /// assert!(FswConfig::new(FswParams { dt_s: 0.2, ..p }).is_err());
    /// ```
    pub fn new(p: FswParams<T>) -> Result<Self, ConfigError> {
        crate::error::check::positive(p.dt_s, "dt_s")?;
        let same = |dt: T| (dt - p.dt_s).abs() <= p.dt_s * T::lit(1e-6);
        let periods = [
            (p.mekf.params().dt_s, "mekf.dt_s must equal dt_s"),
            (p.bdot.dt_s(), "bdot.dt_s must equal dt_s"),
            (p.tracking.dt_s(), "tracking.dt_s must equal dt_s"),
        ];
        for (dt, msg) in periods {
            if !same(dt) {
                return Err(ConfigError::Inconsistent(msg));
            }
        }
        if p.replan.is_some_and(|r| !same(r.params().dt_s)) {
            return Err(ConfigError::Inconsistent("replan.dt_s must equal dt_s"));
        }
        if p.gyro_monitor.is_some_and(|m| !same(m.dt_s())) {
            return Err(ConfigError::Inconsistent(
                "gyro_monitor.dt_s must equal dt_s",
            ));
        }
        crate::error::check::in_range(
            p.mag_sigma_rad,
            T::lit(1e-7),
            T::pi(),
            "mag_sigma_rad",
            "[1e-7, pi]",
        )?;
        crate::error::check::in_range(
            p.sun_sigma_rad,
            T::lit(1e-7),
            T::pi(),
            "sun_sigma_rad",
            "[1e-7, pi]",
        )?;
        if !(1..=13).contains(&p.igrf_degree) {
            return Err(ConfigError::OutOfRange {
                field: "igrf_degree",
                allowed: "[1, 13]",
            });
        }
        if p.igrf_period_steps == 0 || p.igrf_period_steps > 100_000 {
            return Err(ConfigError::OutOfRange {
                field: "igrf_period_steps",
                allowed: "[1, 100000]",
            });
        }
        for k in p.rod_scale.iter() {
            crate::error::check::in_range(*k, T::lit(0.5), T::lit(2.0), "rod_scale", "[0.5, 2]")?;
        }
        if p.sun_pointing_law == SunPointingLaw::SeedB && p.seed_b.is_none() {
            return Err(ConfigError::Inconsistent(
                "sun_pointing_law = SeedB needs a seed_b configuration",
            ));
        }
        Ok(Self { p })
    }

    /// The parameters.
    pub fn params(&self) -> &FswParams<T> {
        &self.p
    }
}

/// State of the flight cycle.
#[derive(Debug, Clone, Copy)]
pub struct FswState<T: Real> {
    /// Estimator state.
    pub mekf: MekfState<T>,
    /// Mode manager state.
    pub modes: ModeState,
    /// B-dot state.
    pub bdot: bdot::BdotState<T>,
    /// Quaternion feedback state.
    pub tracking: TrackingState<T>,
    /// Re-planning guidance state.
    pub replan: ReplanState<T>,
    /// Rod health monitor state (its latched verdicts; `clear()` on a ground command).
    pub rod_monitor: RodMonitorState,
    /// Magnetometer monitor state (its latched verdict; `clear()` on a ground command).
    pub mag_monitor: MagMonitorState<T>,
    /// Gyro monitor state (its latched verdict; `clear()` on a ground command).
    pub gyro_monitor: GyroMonitorState<T>,
    /// Dipole commanded by the previous cycle (what the rods were driven at when the currents of this
    /// cycle's [`FswInput::rod_current_a`] were sensed).
    last_dipole_b_am2: Vector3<T>,
    /// Cycles until the next IGRF evaluation.
    igrf_countdown: u32,
    /// IGRF-14 coefficients at the on-board epoch, refreshed every [`IGRF_COEFFS_PERIOD`] field
    /// evaluations (the secular variation is ≤ 0.4 nT/day: a minute-old set is 3e-4 nT off).
    igrf_coeffs: IgrfCoeffs<T>,
    /// Field evaluations until the coefficients are refreshed (0: now).
    igrf_coeffs_countdown: u32,
    /// Last two IGRF evaluations (inertial, T), for the linear extrapolation.
    b_ref_prev_i: Vector3<T>,
    b_ref_last_i: Vector3<T>,
    b_ref_valid: bool,
    b_ref_have_two: bool,
    /// Cycles since the last IGRF evaluation.
    igrf_age: u32,
    /// Sun model (inertial, unit), held between evaluations.
    sun_i: Vector3<T>,
    sun_valid: bool,
    sun_countdown: u32,
    /// Cycles run.
    pub cycles: u64,
    /// Ground overrides (inhibited modes, declared failures, disabled sensors) and the last
    /// telecommand's acknowledgement.
    pub ground: telecommand::GroundState,
    /// Outcome of the last checkpoint restore (telemetry).
    pub restore: checkpoint::RestoreStatus,
    /// Epoch of the IGRF coefficient set `igrf_coeffs` (recomputed from it on a restore).
    igrf_coeffs_epoch: Epoch,
    /// Reading of the measured elapsed time ([`FswInput::elapsed_s`]) and the overrun counters.
    pub timing: overrun::TimingState,
}

impl<T: Real> Default for FswState<T> {
    fn default() -> Self {
        Self {
            mekf: MekfState::default(),
            modes: ModeState::default(),
            bdot: bdot::BdotState::default(),
            tracking: TrackingState::default(),
            replan: ReplanState::default(),
            rod_monitor: RodMonitorState::default(),
            mag_monitor: MagMonitorState::default(),
            gyro_monitor: GyroMonitorState::default(),
            last_dipole_b_am2: Vector3::zeros(),
            igrf_countdown: 0,
            igrf_coeffs: IgrfCoeffs::zero(),
            igrf_coeffs_countdown: 0,
            b_ref_prev_i: Vector3::zeros(),
            b_ref_last_i: Vector3::zeros(),
            b_ref_valid: false,
            b_ref_have_two: false,
            igrf_age: 0,
            sun_i: Vector3::x(),
            sun_valid: false,
            sun_countdown: 0,
            cycles: 0,
            ground: telecommand::GroundState::default(),
            restore: checkpoint::RestoreStatus::Cold,
            igrf_coeffs_epoch: Epoch::J2000_UTC,
            timing: overrun::TimingState::default(),
        }
    }
}

impl<T: Real> FswState<T> {
    /// The state of a flight cycle that starts in `mode` ([`ModeState::starting_in`]); everything else
    /// as [`FswState::default`] (which starts in DETUMBLE).
    pub fn starting_in(mode: crate::modes::Mode) -> Self {
        Self {
            modes: ModeState::starting_in(mode),
            ..Self::default()
        }
    }

    /// Records `dipole_b_am2` (per-rod command, A·m²) as what this cycle drove the rods at, in place of
    /// what its law commanded: for a cycle whose command another law replaced after [`step`] (the
    /// simulator's mixed use), so that the rod monitor compares the next cycle's coil currents with the
    /// drive they were sensed under. A non-finite component is recorded as zero.
    ///
    /// ```
    /// use adcs_core::app::FswState;
    /// use nalgebra::Vector3;
    /// let mut st = FswState::<f32>::default();
    /// st.record_flown_dipole(&Vector3::new(0.1, f32::NAN, -0.2));
    /// assert_eq!(st.flown_dipole_b_am2(), Vector3::new(0.1, 0.0, -0.2));
    /// ```
    pub fn record_flown_dipole(&mut self, dipole_b_am2: &Vector3<T>) {
        self.last_dipole_b_am2 = dipole_b_am2.map(|x| if x.is_finite() { x } else { T::zero() });
    }

    /// The dipole the last cycle drove the rods at (its law's command, or what
    /// [`FswState::record_flown_dipole`] recorded), A·m².
    pub fn flown_dipole_b_am2(&self) -> Vector3<T> {
        self.last_dipole_b_am2
    }
}

/// Sensor samples and commands of one cycle. `None` = no valid sample.
#[derive(Debug, Clone, Copy)]
pub struct FswInput<T: Real> {
    /// On-board time (UTC).
    pub epoch: Epoch,
    /// Magnetometer, calibrated, T, in its sensor axes: body axes unless
    /// [`FswParams::mag_align_q_bs`] says otherwise.
    pub mag_b_t: Option<Vector3<T>>,
    /// Gyro, rad/s (mean over the cycle), in its sensor axes: body axes unless
    /// [`FswParams::gyro_align_q_bs`] says otherwise.
    pub gyro_b_rad_s: Option<Vector3<T>>,
    /// Sun sensor unit vector, in its sensor axes: body axes unless [`FswParams::sun_align_q_bs`] says
    /// otherwise (`None` in eclipse or outside the field of view).
    pub sun_b: Option<Vector3<T>>,
    /// 1σ direction error of this Sun sample (rad) when the sensor processing knows it is worse than the
    /// configured [`FswParams::sun_sigma_rad`] — e.g. a coarse-sun-sensor fit with fewer than three
    /// independent faces lit, whose unobserved components are only known to be below the lit threshold.
    /// `None`, non-finite or smaller than the configured value: the configured value.
    pub sun_sigma_rad: Option<T>,
    /// Position, inertial (J2000), m (GNSS or the orbit source).
    pub r_i_m: Option<Vector3<T>>,
    /// Velocity, inertial, m/s.
    pub v_i_m_s: Option<Vector3<T>>,
    /// Ground or on-board mode command.
    pub command: ModeCommand,
    /// Target attitude for target tracking (`q_ir`, reference → inertial), held.
    pub target_q_ir: Option<UnitQuaternion<T>>,
    /// Perfect knowledge (analysis only): true `(q_ib, ω_ib_b)` replacing the estimate.
    pub truth: Option<(UnitQuaternion<T>, Vector3<T>)>,
    /// Rods known failed from outside the cycle (ground command, another FDIR), per body axis x, y, z:
    /// `true` = the rod makes no dipole. Combined with the rod monitor's verdicts; the cycle then
    /// re-allocates the law's torque to the healthy rods and never commands a failed one (its dipole
    /// component is exactly zero).
    pub rods_failed: [bool; 3],
    /// Coil currents sensed while the rods were driven at the previous cycle's dipole, A (for the rod
    /// monitor); `None` if not read.
    pub rod_current_a: Option<Vector3<T>>,
    /// Ground telecommand of this cycle ([`telecommand`]), applied before screening.
    pub telecommand: telecommand::TcInput,
    /// Measured time since the previous cycle's start, s (`None`: not measured). An overrun (beyond
    /// the period) is caught up within a bound and reported; a non-finite, non-positive or absurd value
    /// is never integrated ([`overrun`]).
    pub elapsed_s: Option<T>,
}

impl<T: Real> FswInput<T> {
    /// The input of a cycle at `epoch` with no sensor sample, no command, no target, every rod healthy:
    /// set the fields a caller has with struct update syntax.
    ///
    /// ```
    /// use adcs_core::app::FswInput;
    /// use adcs_core::models::time::Epoch;
    /// use nalgebra::Vector3;
    /// let epoch = Epoch::from_seconds_since_j2000_utc(7.0e8).unwrap();
    /// let input = FswInput { mag_b_t: Some(Vector3::new(2e-5_f32, -1e-5, 3e-5)), ..FswInput::empty(epoch) };
    /// assert!(input.gyro_b_rad_s.is_none() && input.rods_failed == [false; 3]);
    /// ```
    pub fn empty(epoch: Epoch) -> Self {
        Self {
            epoch,
            mag_b_t: None,
            gyro_b_rad_s: None,
            sun_b: None,
            sun_sigma_rad: None,
            r_i_m: None,
            v_i_m_s: None,
            command: ModeCommand::None,
            target_q_ir: None,
            truth: None,
            rods_failed: [false; 3],
            rod_current_a: None,
            telecommand: telecommand::TcInput::None,
            elapsed_s: None,
        }
    }
}

/// The attitude knowledge the laws used this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knowledge<T: Real> {
    /// Attitude, body → inertial.
    pub q_ib: UnitQuaternion<T>,
    /// Body rate, rad/s.
    pub omega_ib_b: Vector3<T>,
    /// Gyro bias estimate, rad/s.
    pub bias_b: Vector3<T>,
    /// 1σ attitude error per axis, rad.
    pub sigma_att_rad: Vector3<T>,
    /// The attitude is usable (estimator initialised, or truth given).
    pub attitude_valid: bool,
    /// The rate is usable (`rate_source` is `Gyro`, `Substitute` or `Truth`).
    pub rate_valid: bool,
    /// Where the rate comes from, or why there is none.
    pub rate_source: RateSource,
}

/// Where the cycle's body rate comes from (the `u8` value is stable for logs).
///
/// ```
/// assert_eq!(adcs_core::app::RateSource::OverRange as u8, 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum RateSource {
    /// The gyro, in range (bias-corrected by the estimator once it runs).
    Gyro = 0,
    /// The magnetometer-derived rate perpendicular to the field, standing in for a failed gyro.
    Substitute = 1,
    /// The gyro is at or beyond its range: the rate is unknown but large. `omega_ib_b` is the sample
    /// scaled into the range (direction kept, a lower bound of `|ω|`), `rate_valid` is false, the mode manager treats it
    /// as a tumble and the law status carries `RATE_OVER_RANGE`.
    OverRange = 2,
    /// Perfect knowledge (analysis only).
    Truth = 3,
    /// No usable rate (no sample or a non-finite one, and no substitute).
    Unavailable = 4,
}

/// Result of one cycle.
#[derive(Debug, Clone, Copy)]
pub struct FswOutput<T: Real> {
    /// Magnetorquer dipole command, body axes, A·m² (finite, within limits).
    pub dipole_b_am2: Vector3<T>,
    /// Torque the active law asked for, body axes, N·m (for logs or a wheel-equipped spacecraft).
    pub torque_demand_b_nm: Vector3<T>,
    /// Mode manager result (its `word()` packs mode, reason and faults for the log).
    pub mode: ModeStatus,
    /// Status of the active law.
    pub law_status: Status,
    /// Knowledge used.
    pub knowledge: Knowledge<T>,
    /// Estimator status.
    pub mekf: MekfStatus,
    /// Field model at the spacecraft, inertial, T (zero if no position).
    pub b_ref_i_t: Vector3<T>,
    /// Sun model, inertial, unit.
    pub sun_i: Vector3<T>,
    /// Rods this cycle treated as failed (monitor verdicts or [`FswInput::rods_failed`]).
    pub rods_failed: [bool; 3],
    /// The magnetometer monitor's latched verdict ([`MagFault::None`]: healthy or not monitored). While
    /// failed, the magnetometer is not used and the mode manager sees a sensor fault.
    pub mag_fault: MagFault,
    /// The gyro monitor's latched verdict ([`GyroFault::None`]: healthy or not monitored). While failed,
    /// the gyro is not used: the magnetometer-derived rate perpendicular to the field stands in for it
    /// (the law status then carries `SENSOR_FAILED`).
    pub gyro_fault: GyroFault,
}

/// One flight-software cycle.
///
/// ```
/// use adcs_core::app::*;
/// use adcs_core::models::time::Epoch;
/// use nalgebra::Vector3;
/// let cfg = FswConfig::new(example_params::<f32>().unwrap()).unwrap();
/// let mut st = FswState::default();
/// let epoch = Epoch::from_seconds_since_j2000_utc(7.0e8).unwrap();
/// let input = FswInput { mag_b_t: Some(Vector3::new(2e-5, -1e-5, 3e-5)),
///     gyro_b_rad_s: Some(Vector3::new(0.5, -0.3, 0.4)),
///     r_i_m: Some(Vector3::new(6.8e6, 0.0, 0.0)), v_i_m_s: Some(Vector3::new(0.0, 7.6e3, 0.0)),
///     ..FswInput::empty(epoch) };
/// let out = step(&cfg, &mut st, &input);
/// assert_eq!(out.mode.mode, adcs_core::modes::Mode::Detumble);
/// assert!(out.dipole_b_am2.iter().all(|x| x.is_finite()));
/// ```
pub fn step<T: Real>(
    cfg: &FswConfig<T>,
    st: &mut FswState<T>,
    input: &FswInput<T>,
) -> FswOutput<T> {
    let p = &cfg.p;
    st.cycles = st.cycles.saturating_add(1);
    telecommand::apply(p, st, &input.telecommand);
    let g = st.ground;
    let mut samples = fdir::screen(p, input);
    ground_screen(&g, &mut samples);
    overrun::catch_up(p, st, input.elapsed_s, samples.mag_b);
    let b_ref_i = references::field(p, st, input.epoch, samples.r_i);
    let mag_fault = if g.is_disabled(Sensor::Magnetometer) {
        st.mag_monitor.fault()
    } else {
        fdir::magnetometer(p, st, &mut samples, b_ref_i)
    };
    let gyro_fault = if g.is_disabled(Sensor::Gyro) {
        st.gyro_monitor.fault()
    } else {
        fdir::gyro(p, st, &mut samples, g.failed(Sensor::Gyro))
    };
    let gyro_failed = gyro_fault != GyroFault::None || g.failed(Sensor::Gyro);
    let sun_i = references::sun_direction(p, st, input.epoch);
    let (knowledge, mekf_status) =
        determination::knowledge(p, st, input, &samples, gyro_failed, b_ref_i, sun_i);
    // Sun in body axes: the sensor, else the model through the estimate.
    let sun_model_b = knowledge.q_ib.inverse() * sun_i;
    let (sun_b, sun_valid) = match samples.sun_b {
        Some(s) => (s, true),
        None => (sun_model_b, knowledge.attitude_valid),
    };
    let mag = MagSample::from_option(samples.mag_b);
    let mut rods_failed = fdir::rods(p, st, input);
    for (f, d) in rods_failed.iter_mut().zip(g.rods_failed()) {
        *f |= d;
    }
    let modes_before = st.modes;
    let mut mode = laws::select_mode(
        p,
        st,
        &knowledge,
        samples.sun_b,
        sun_model_b,
        mag.valid,
        mag_fault != MagFault::None || g.failed(Sensor::Magnetometer),
        rods_failed,
        input.command,
    );
    // An inhibited mode is never entered (SAFE cannot be inhibited): the transition is undone.
    if mode.transitioned && mode.mode != Mode::Safe && g.inhibits(mode.mode) {
        st.modes = modes_before;
        mode = ModeStatus {
            mode: modes_before.mode,
            previous: modes_before.previous,
            reason: modes_before.reason,
            transitioned: false,
            command_rejected: mode.command_rejected || input.command != ModeCommand::None,
            faults: mode.faults,
            law: ActiveLaw::for_mode(modes_before.mode, rods_failed == [true; 3]),
        };
    }
    let law_input = laws::LawInput {
        knowledge,
        mag,
        sun_b,
        sun_valid,
        r_i: samples.r_i,
        v_i: samples.v_i,
        target_q_ir: input.target_q_ir,
        rods_failed,
    };
    let (cmd, torque) = laws::command(p, st, mode.law, &law_input);
    let mut cmd = laws::healthy_rods(p, mode.law, cmd, &mag, rods_failed);
    // The laws allocate the dipole the rods make; each rod is commanded that over its scale factor.
    cmd.dipole_b_am2 = cmd.dipole_b_am2.component_div(&p.rod_scale);
    st.last_dipole_b_am2 = cmd.dipole_b_am2;
    FswOutput {
        dipole_b_am2: cmd.dipole_b_am2,
        torque_demand_b_nm: if all_finite(&torque) {
            torque
        } else {
            Vector3::zeros()
        },
        mode,
        law_status: match (!gyro_failed, knowledge.rate_source) {
            (false, _) => cmd.status | Status::SENSOR_FAILED,
            (true, RateSource::OverRange) => cmd.status | Status::RATE_OVER_RANGE,
            (true, _) => cmd.status,
        },
        knowledge,
        mekf: mekf_status,
        b_ref_i_t: b_ref_i.unwrap_or_else(Vector3::zeros),
        sun_i,
        rods_failed,
        mag_fault,
        gyro_fault,
    }
}

/// Drops the samples of sensors the ground disabled or declared failed (a declared-failed gyro's sample
/// stays: its monitor keeps judging it, and the substitute replaces its rate in `fdir::gyro`).
fn ground_screen<T: Real>(g: &telecommand::GroundState, s: &mut fdir::Samples<T>) {
    if g.is_disabled(Sensor::Magnetometer) || g.failed(Sensor::Magnetometer) {
        s.mag_b = None;
    }
    if g.is_disabled(Sensor::SunSensor) || g.failed(Sensor::SunSensor) {
        s.sun_b = None;
    }
    if g.is_disabled(Sensor::Gyro) {
        s.gyro_raw = None;
        s.gyro_b = None;
        s.gyro_beyond_range = false;
    }
}

#[cfg(test)]
mod tests {
    use super::references::orbital_radius;
    use super::*;
    use crate::actuation::dipole;
    use crate::estimation::mekf;
    use crate::math::quat::phi;
    use crate::models::{igrf, sun};

    fn epoch() -> Epoch {
        Epoch::from_seconds_since_j2000_utc(7.5e8).unwrap()
    }

    fn input<T: Real>(mag: Vector3<T>, gyro: Vector3<T>) -> FswInput<T> {
        FswInput {
            mag_b_t: Some(mag),
            gyro_b_rad_s: Some(gyro),
            r_i_m: Some(Vector3::new(T::lit(6.8e6), T::zero(), T::zero())),
            v_i_m_s: Some(Vector3::new(T::zero(), T::lit(7.6e3), T::zero())),
            ..FswInput::empty(epoch())
        }
    }

    /// Each sub-configuration with its own step period, built at 5 Hz into the 10 Hz example, is refused
    /// by name.
    #[test]
    fn config_refuses_a_law_at_another_period() {
        let p = example_params::<f64>().unwrap();
        assert!(FswConfig::new(p).is_ok());
        let m = p.mekf.params();
        let mekf = MekfConfig::new(mekf::MekfParams { dt_s: 0.2, ..*m }).unwrap();
        let bdot = bdot::BdotConfig::new(
            p.bdot.gain_nms(),
            p.dipole,
            bdot::DifferentiatorConfig::new(0.2, 1.0, 3).unwrap(),
        )
        .unwrap();
        let t = &p.tracking;
        let tracking = TrackingConfig::new(
            nalgebra::Matrix3::from_diagonal(&Vector3::new(0.005, 0.025, 0.025)),
            t.gains(),
            t.max_torque_b_nm(),
            0.2,
        )
        .unwrap();
        let gyro = GyroMonitorConfig::new(crate::estimation::gyro_monitor::GyroMonitorParams {
            dt_s: 0.2,
            min_field_t: 1e-6,
            smoothing: 0.05,
            abs_tol_rad_s: 0.06,
            rel_tol: 0.25,
            persistence_cycles: 50,
            frozen_cycles: 50,
        })
        .unwrap();
        let cases = [
            (FswParams { mekf, ..p }, "mekf.dt_s must equal dt_s"),
            (FswParams { bdot, ..p }, "bdot.dt_s must equal dt_s"),
            (FswParams { tracking, ..p }, "tracking.dt_s must equal dt_s"),
            (
                FswParams {
                    gyro_monitor: Some(gyro),
                    ..p
                },
                "gyro_monitor.dt_s must equal dt_s",
            ),
        ];
        for (bad, msg) in cases {
            assert_eq!(
                FswConfig::new(bad).err(),
                Some(ConfigError::Inconsistent(msg))
            );
        }
    }

    #[test]
    fn detumble_dipole_opposes_field_rate() {
        let cfg = FswConfig::new(example_params::<f64>().unwrap()).unwrap();
        let mut st = FswState::default();
        let b0 = Vector3::new(2e-5, 0.0, 1e-5);
        let bdot_b = Vector3::new(0.0, 1e-7, 0.0);
        let mut out = step(&cfg, &mut st, &input(b0, Vector3::new(0.5, 0.5, 0.5)));
        for k in 1..20 {
            out = step(
                &cfg,
                &mut st,
                &input(b0 + bdot_b * (k as f64 * 0.1), Vector3::new(0.5, 0.5, 0.5)),
            );
        }
        assert_eq!(out.mode.mode, crate::modes::Mode::Detumble);
        // B-dot: m = −k Ḃ⊥/|B|² with the A&G gain k = 2 ω_orb (1 + sin ξ) J_min of the example
        // (ω_orb = 1.1e-3, ξ = 1 rad, J_min = 0.005); Ḃ is constant, so the filter has converged. 5%
        // covers the growth of |B| along the sequence and the small Ḃ component along B.
        let k = 2.0 * 1.1e-3 * (1.0 + 1.0_f64.sin()) * 0.005;
        let b_end = b0 + bdot_b * 1.9;
        let expect = -k * 1e-7 / b_end.norm_squared();
        assert!(
            (out.dipole_b_am2.y - expect).abs() < 0.05 * expect.abs(),
            "{:?} vs {expect}",
            out.dipole_b_am2
        );
        assert!(out.dipole_b_am2.iter().all(|x| x.abs() <= 0.2 + 1e-12));
    }

    #[test]
    fn estimator_initialises_from_triad_and_reports_reference() {
        let cfg = FswConfig::new(example_params::<f64>().unwrap()).unwrap();
        let mut st = FswState::default();
        let q_true = crate::math::quat::from_wxyz(0.9, 0.1, -0.3, 0.2).unwrap();
        // Build consistent measurements from the models.
        let mut inp = input(Vector3::zeros(), Vector3::zeros());
        let b_i = igrf::field_eci(epoch(), &inp.r_i_m.unwrap(), 10).0;
        let s_i = sun::sun_j2000::<f64>(epoch()).u;
        inp.mag_b_t = Some(q_true.inverse() * b_i);
        inp.sun_b = Some(q_true.inverse() * s_i);
        let first = step(&cfg, &mut st, &inp);
        assert!(first.mekf.initialized_now);
        let second = step(&cfg, &mut st, &inp);
        assert!(second.knowledge.attitude_valid);
        // Noise-free vectors: the estimate is the truth to the field-model extrapolation (1e-6 rad).
        assert!(
            phi(&second.knowledge.q_ib, &q_true) < 1e-5,
            "{}",
            phi(&second.knowledge.q_ib, &q_true)
        );
        assert!((second.b_ref_i_t - b_i).norm() < 1e-9 * b_i.norm() + 1e-12);
    }

    #[test]
    fn garbage_input_gives_finite_limited_output() {
        let cfg = FswConfig::new(example_params::<f32>().unwrap()).unwrap();
        // Every rod healthy, then each one reported failed (its component must stay exactly zero); from
        // a fresh state and from one whose magnetometer and gyro monitors have declared their sensors
        // failed (60 identical samples: both frozen), so that the substitute paths see garbage too.
        for (failed, declared) in [None, Some(0), Some(1), Some(2)]
            .into_iter()
            .flat_map(|f| [(f, false), (f, true)])
        {
            let mut st = FswState::default();
            if declared {
                let still = input(
                    Vector3::new(2e-5, -1e-5, 1.5e-5),
                    Vector3::new(0.1, 0.0, 0.0),
                );
                for _ in 0..60 {
                    step(&cfg, &mut st, &still);
                }
                assert!(st.mag_monitor.failed() && st.gyro_monitor.failed());
            }
            for x in [f32::NAN, f32::INFINITY, -f32::INFINITY, 0.0, 1e38, -1e-38] {
                let mut inp = input(Vector3::new(x, 1e-5, x), Vector3::new(x, x, 0.1));
                inp.sun_b = Some(Vector3::new(x, 0.0, 1.0));
                inp.r_i_m = Some(Vector3::new(x, 0.0, 7e6));
                inp.rod_current_a = Some(Vector3::new(x, 0.0, x));
                if let Some(k) = failed {
                    inp.rods_failed[k] = true;
                }
                let out = step(&cfg, &mut st, &inp);
                assert!(
                    out.dipole_b_am2
                        .iter()
                        .all(|d| d.is_finite() && d.abs() <= 0.2 + 1e-6),
                    "{x} {failed:?}"
                );
                assert!(out.torque_demand_b_nm.iter().all(|d| d.is_finite()));
                if let Some(k) = failed {
                    assert_eq!(out.dipole_b_am2[k], 0.0, "{x}");
                }
            }
        }
    }

    #[test]
    fn f32_matches_f64_on_a_detumble_sequence() {
        let c64 = FswConfig::new(example_params::<f64>().unwrap()).unwrap();
        let c32 = FswConfig::new(example_params::<f32>().unwrap()).unwrap();
        let (mut s64, mut s32) = (FswState::default(), FswState::default());
        let mut last = (Vector3::zeros(), Vector3::zeros());
        for k in 0..50 {
            let t = k as f64 * 0.1;
            let b = Vector3::new(2e-5 * (0.3 * t).cos(), 2e-5 * (0.3 * t).sin(), 1e-5);
            let w = Vector3::new(0.3, -0.2, 0.1);
            let o64 = step(&c64, &mut s64, &input(b, w));
            let o32 = step(&c32, &mut s32, &input(b.cast::<f32>(), w.cast::<f32>()));
            last = (o64.dipole_b_am2, o32.dipole_b_am2.cast::<f64>());
        }
        // Single precision on a filtered finite difference of 1e-5 T fields: 1e-3 relative of the 0.2 A·m² limit.
        assert!((last.0 - last.1).norm() < 2e-4, "{:?} {:?}", last.0, last.1);
    }

    /// The B-dot sequence of `detumble_dipole_opposes_field_rate` with Ḃ in a general direction, run
    /// twice: healthy, and with one rod reported failed.
    fn bdot_with_failed(failed: [bool; 3]) -> (FswOutput<f64>, Vector3<f64>) {
        let cfg = FswConfig::new(example_params::<f64>().unwrap()).unwrap();
        let mut st = FswState::default();
        let b0 = Vector3::new(2e-5, -1e-5, 1.5e-5);
        let bdot_b = Vector3::new(3e-8, 1e-7, -6e-8);
        let mut out = None;
        let mut b = b0;
        for k in 0..20 {
            b = b0 + bdot_b * (k as f64 * 0.1);
            let mut inp = input(b, Vector3::new(0.5, 0.5, 0.5));
            inp.rods_failed = failed;
            out = Some(step(&cfg, &mut st, &inp));
        }
        (out.unwrap(), b)
    }

    #[test]
    fn failed_rod_is_never_commanded_and_its_torque_reallocated() {
        let (healthy, b) = bdot_with_failed([false; 3]);
        assert!(!healthy.law_status.contains(Status::DEGRADED));
        let wanted = dipole::realized_torque(&healthy.dipole_b_am2, &b);
        for k in 0..3 {
            let mut failed = [false; 3];
            failed[k] = true;
            let (out, _) = bdot_with_failed(failed);
            assert_eq!(out.mode.mode, crate::modes::Mode::Detumble, "rod {k}");
            assert!(out.law_status.contains(Status::DEGRADED), "rod {k}");
            // Exactly zero on the failed axis, within the 0.2 A·m² limits elsewhere.
            assert_eq!(out.dipole_b_am2[k], 0.0, "rod {k}");
            assert!(out.dipole_b_am2.iter().all(|d| d.abs() <= 0.2 + 1e-12));
            // Against the naive answer (the healthy command with the failed component dropped): the
            // re-allocated torque is at least as close to the wanted one (allocate_with_failed's
            // guarantee), here strictly (these fields leave the least-squares dipole unsaturated).
            let mut zeroed = healthy.dipole_b_am2;
            zeroed[k] = 0.0;
            let err_naive = (dipole::realized_torque(&zeroed, &b) - wanted).norm();
            let err = (dipole::realized_torque(&out.dipole_b_am2, &b) - wanted).norm();
            assert!(err < 0.5 * err_naive, "rod {k}: {err:e} vs {err_naive:e}");
            // The least-squares dipole makes the whole torque (it is ⟂ B): 1e-9 of it for rounding.
            assert!(
                err < 1e-9 * wanted.norm(),
                "rod {k}: {err:e} of {:e}",
                wanted.norm()
            );
        }
    }

    /// The rod monitor in the cycle: the currents fed back are what the rods carried under the previous
    /// command (2 A·m² per A), except for a dead x coil that carries nothing.
    #[test]
    fn rod_monitor_detects_a_dead_coil_and_the_cycle_reallocates() {
        let cfg = FswConfig::new(example_params::<f64>().unwrap()).unwrap();
        for dead_x in [false, true] {
            let mut st = FswState::default();
            // A tumble-like field rate (1e-5 T/s): the B-dot dipole is at its 0.2 A·m² limit (0.1 A).
            let b0 = Vector3::new(2e-5, -1e-5, 1.5e-5);
            let bdot_b = Vector3::new(3e-6, 1e-5, -6e-6);
            let mut last = Vector3::zeros();
            let mut failed_at = None;
            for k in 0..60 {
                let mut inp = input(b0 + bdot_b * (k as f64 * 0.1), Vector3::new(0.5, 0.5, 0.5));
                let mut i = last / 2.0;
                if dead_x {
                    i.x = 0.0;
                }
                inp.rod_current_a = Some(i);
                let out = step(&cfg, &mut st, &inp);
                if out.rods_failed[0] && failed_at.is_none() {
                    failed_at = Some(k);
                }
                if failed_at.is_some() {
                    assert_eq!(out.dipole_b_am2.x, 0.0, "cycle {k}");
                    assert!(out.law_status.contains(Status::DEGRADED));
                }
                assert!(!out.rods_failed[1] && !out.rods_failed[2], "cycle {k}");
                last = out.dipole_b_am2;
            }
            if dead_x {
                // B-dot commands x from its second cycle (the first has no derivative yet); ten
                // inconsistent cycles (the example's 1 s persistence) later the rod is declared failed.
                let k = failed_at.expect("dead x coil not detected");
                assert!((10..=13).contains(&k), "declared at cycle {k}");
                assert_eq!(st.rod_monitor.failed(), [true, false, false]);
            } else {
                assert_eq!(failed_at, None);
            }
        }
    }

    /// A magnetometer that freezes mid-detumble: its monitor declares it on the 50th identical sample, the
    /// cycle stops using it (rods off at once) and the mode manager goes SAFE on the sensor fault.
    #[test]
    fn frozen_magnetometer_is_declared_and_isolated() {
        let cfg = FswConfig::new(example_params::<f32>().unwrap()).unwrap();
        let mut st = FswState::default();
        // A field of the model's magnitude at the input position, turning at 0.5 rad/s in the body.
        let r = input::<f64>(Vector3::zeros(), Vector3::zeros())
            .r_i_m
            .unwrap();
        let b_ref = igrf::field_eci(epoch(), &r, 10).0.norm() as f32;
        let field = |k: u32| {
            let a = 0.05 * k as f32;
            Vector3::new(a.cos(), a.sin(), 0.5).normalize() * b_ref
        };
        let mut declared = None;
        for k in 0..200 {
            // A gyro with changing bits (a constant one would be frozen to its own monitor).
            let gyro = Vector3::new(0.5, 0.5, 0.5 + 1e-6 * (k % 7) as f32);
            // Frozen from cycle 20 on: the sample of cycle 20 repeated.
            let out = step(&cfg, &mut st, &input(field(k.min(20)), gyro));
            // The gyro is not blamed for the frozen field (its count is held meanwhile).
            assert_eq!(out.gyro_fault, GyroFault::None, "cycle {k}");
            if k < 20 {
                assert_eq!(out.mag_fault, MagFault::None, "cycle {k}");
                assert_eq!(out.mode.mode, crate::modes::Mode::Detumble);
            }
            if out.mag_fault != MagFault::None && declared.is_none() {
                declared = Some(k);
            }
            if declared.is_some() {
                assert_eq!(out.mag_fault, MagFault::Frozen);
                assert_eq!(out.dipole_b_am2, Vector3::zeros(), "cycle {k}");
                assert_ne!(out.mode.faults & crate::modes::ModeStatus::FAULT_SENSOR, 0);
            }
            if k == 199 {
                assert_eq!(out.mode.mode, crate::modes::Mode::Safe);
            }
        }
        // Samples 20..=69 are the 50 identical ones.
        assert_eq!(declared, Some(69));
        assert!(st.mag_monitor.failed());
    }

    /// A gyro that dies (reads only noise) while tumbling at 50°/s: its monitor finds it against the
    /// magnetometer-derived rate, the cycle runs on that rate and stays in DETUMBLE; blind (no monitor),
    /// the mode manager believes the reading and leaves DETUMBLE after its 60 s calm time.
    #[test]
    fn dead_gyro_while_tumbling_is_replaced_by_the_magnetometer_rate() {
        let w = Vector3::new(0.5, 0.55, -0.4);
        let r = input::<f64>(Vector3::zeros(), Vector3::zeros())
            .r_i_m
            .unwrap();
        let b_i = igrf::field_eci(epoch(), &r, 10).0;
        let run = |monitor: bool| {
            let p = example_params::<f64>().unwrap();
            let p = if monitor {
                p
            } else {
                FswParams {
                    gyro_monitor: None,
                    ..p
                }
            };
            let cfg = FswConfig::new(p).unwrap();
            let mut st = FswState::default();
            let mut q = UnitQuaternion::identity();
            let mut declared = None;
            let mut left_detumble = None;
            let mut last = None;
            for k in 0..1000 {
                q *= crate::math::propagate::exp_rotation(&(w * 0.1));
                let s = if k % 2 == 0 { 1.0 } else { -1.0 };
                let gyro = if k < 100 { w } else { Vector3::zeros() } + Vector3::repeat(1e-5 * s);
                let mag = q.inverse() * b_i + Vector3::repeat(1e-9 * s);
                let out = step(&cfg, &mut st, &input(mag, gyro));
                if out.gyro_fault != GyroFault::None && declared.is_none() {
                    declared = Some(k);
                }
                if out.mode.mode != crate::modes::Mode::Detumble && left_detumble.is_none() {
                    left_detumble = Some(k);
                }
                last = Some(out);
            }
            (declared, left_detumble, last.unwrap())
        };
        let (declared, left, out) = run(true);
        // The gyro dies at cycle 100; the residual low-pass (k = 0.05) crosses 0.06 rad/s on the second
        // cycle (0.041, then 0.080 rad/s for the 0.82 rad/s it lost), then 50 inconsistent cycles.
        assert_eq!(declared, Some(150));
        assert_eq!(out.gyro_fault, GyroFault::Inconsistent);
        assert_eq!(left, None, "left DETUMBLE at cycle {left:?}");
        assert!(out.law_status.contains(Status::SENSOR_FAILED));
        // The knowledge rate is the low-passed ω⊥ = w − b̂(b̂·w). In the body the field turns about w,
        // so ω⊥ is a constant part along w, |w| sin²θ (θ the angle between w and the field, constant),
        // plus a part turning with the field, which the 2 s low-pass attenuates at this 0.84 rad/s.
        let w_hat = w.normalize();
        let cos_theta = (q_last_field(&b_i, &w, 1000)).normalize().dot(&w_hat);
        let along = w.norm() * (1.0 - cos_theta * cos_theta);
        let got = out.knowledge.omega_ib_b;
        assert!(
            (got.dot(&w_hat) - along).abs() < 0.05 * along && got.norm() <= w.norm(),
            "{got:?}: {} along w vs {along}",
            got.dot(&w_hat)
        );
        let (declared, left, _) = run(false);
        assert_eq!(declared, None);
        // Calm for the 60 s of example_params (600 cycles) from the gyro's death at cycle 100.
        assert!(left.is_some_and(|k| (690..=710).contains(&k)), "{left:?}");
    }

    /// A gyro beyond its 5 rad/s range while tumbling at 300, 500 and 720 deg/s on x (the rest of the
    /// shipped detumble-3u direction): for 100 s (beyond the 60 s calm time of `example_params`) the
    /// cycle stays in DETUMBLE with B-dot acting, flags the rate, never declares the gyro failed, and
    /// does not claim an attitude; once the gyro reads a low rate again, DETUMBLE ends 60 s later.
    /// The gyro reads the truth (as the simulator's, which has no range), and, in a second pass, full
    /// scale on the saturated axes (as a real one).
    #[test]
    fn saturated_gyro_keeps_detumble() {
        let r = input::<f64>(Vector3::zeros(), Vector3::zeros())
            .r_i_m
            .unwrap();
        let b_i = igrf::field_eci(epoch(), &r, 10).0;
        let s_i = sun::sun_j2000::<f64>(epoch()).u;
        let cfg = FswConfig::new(example_params::<f32>().unwrap()).unwrap();
        for (x_deg_s, clamped) in [300.0, 500.0, 720.0]
            .into_iter()
            .flat_map(|x| [(x, false), (x, true)])
        {
            let w = Vector3::new(30.0, 28.0, 28.0) * (x_deg_s / 30.0_f64).to_radians();
            let mut st = FswState::default();
            let mut q = UnitQuaternion::identity();
            let mut left_detumble = None;
            let mut flagged = true;
            for k in 0..2000 {
                let s = if k % 2 == 0 { 1.0 } else { -1.0 };
                // 100 s saturated, then at rest (noise only) for 100 s.
                let (w_k, gyro) = if k < 1000 {
                    let g = if clamped {
                        w.map(|x| x.clamp(-5.0, 5.0))
                    } else {
                        w
                    };
                    (w, g + Vector3::new(0.0, 1e-5 * s, 0.0))
                } else {
                    (Vector3::zeros(), Vector3::repeat(1e-5 * s))
                };
                q *= crate::math::propagate::exp_rotation(&(w_k * 0.1));
                let mag = q.inverse() * b_i + Vector3::repeat(1e-9 * s);
                let mut inp = input(mag.cast::<f32>(), gyro.cast::<f32>());
                // The Sun seen too: TRIAD can initialise the estimator, whose held rate (zero) is
                // what a "no information" reading of the saturated gyro would pass on as calm.
                inp.sun_b = Some((q.inverse() * s_i).cast::<f32>());
                let out = step(&cfg, &mut st, &inp);
                let what = format!("{x_deg_s} deg/s clamped {clamped} cycle {k}");
                assert_eq!(out.gyro_fault, GyroFault::None, "{what}");
                if k < 1000 {
                    if out.mode.mode != crate::modes::Mode::Detumble && left_detumble.is_none() {
                        left_detumble = Some(k);
                    }
                    assert_eq!(out.mode.faults, 0, "{what}");
                    flagged &= out.knowledge.rate_source == RateSource::OverRange
                        && !out.knowledge.rate_valid
                        && !out.knowledge.attitude_valid
                        && out.law_status.contains(Status::RATE_OVER_RANGE);
                    // B-dot acts from its second cycle (the first has no derivative).
                    if k > 0 {
                        assert!(out.dipole_b_am2.norm() > 0.0, "{what}");
                    }
                    if k == 999 {
                        assert_eq!(left_detumble, None, "{x_deg_s} deg/s clamped {clamped}");
                        assert!(flagged, "{x_deg_s} deg/s clamped {clamped}");
                    }
                } else {
                    assert_eq!(out.knowledge.rate_source, RateSource::Gyro, "{what}");
                    assert!(!out.law_status.contains(Status::RATE_OVER_RANGE));
                    // 60 s of trustworthy low rate (600 cycles), counted from cycle 1000.
                    let left = out.mode.mode != crate::modes::Mode::Detumble;
                    assert_eq!(left, k >= 1599, "{what}");
                }
            }
        }
    }

    /// The body-frame field after `n` cycles of 0.1 s at body rate `w` from the identity.
    fn q_last_field(b_i: &Vector3<f64>, w: &Vector3<f64>, n: u32) -> Vector3<f64> {
        let mut q = UnitQuaternion::identity();
        for _ in 0..n {
            q *= crate::math::propagate::exp_rotation(&(w * 0.1));
        }
        q.inverse() * b_i
    }

    /// A position fault inside the Earth (a GNSS glitch at 0.6 Earth radii, where IGRF still answers
    /// with a 4x stronger field) must not get a healthy magnetometer declared failed.
    #[test]
    fn position_fault_does_not_blame_the_magnetometer() {
        let cfg = FswConfig::new(example_params::<f64>().unwrap()).unwrap();
        let mut st = FswState::default();
        let good = input::<f64>(Vector3::zeros(), Vector3::zeros());
        let b_i = igrf::field_eci(epoch(), &good.r_i_m.unwrap(), 10).0;
        for k in 0..100 {
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            let mut inp = input(b_i + Vector3::repeat(1e-9 * s), Vector3::repeat(1e-6 * s));
            inp.r_i_m = Some(Vector3::new(0.6 * 6.3712e6, 0.0, 0.0));
            let out = step(&cfg, &mut st, &inp);
            assert_eq!(out.mag_fault, MagFault::None, "cycle {k}");
        }
        // The same samples at the true position are consistent, and at a radius inside the window
        // a wrong field would be caught: the gate only drops impossible positions.
        assert!(orbital_radius(&good.r_i_m.unwrap()));
        assert!(!orbital_radius(&Vector3::new(0.6 * 6.3712e6, 0.0, 0.0)));
        assert!(!orbital_radius(&Vector3::new(2e8, 0.0, 0.0)));
    }

    /// Target tracking with the x rod failed: the quaternion-feedback torque demand itself is allocated
    /// to the y and z rods (the nominal allocation of it saturates here).
    #[test]
    fn target_tracking_allocates_its_demand_to_the_healthy_rods() {
        let cfg = FswConfig::new(example_params::<f64>().unwrap()).unwrap();
        let mut st = FswState::default();
        let mut inp = input(Vector3::zeros(), Vector3::zeros());
        let b_i = igrf::field_eci(epoch(), &inp.r_i_m.unwrap(), 10).0;
        let s_i = sun::sun_j2000::<f64>(epoch()).u;
        // At rest with the pointing axis (+z) on the Sun, so that the Sun is acquired.
        let q_true = UnitQuaternion::rotation_between(&Vector3::z(), &s_i).unwrap();
        inp.mag_b_t = Some(q_true.inverse() * b_i);
        inp.sun_b = Some(q_true.inverse() * s_i);
        // A target 90 deg away: the feedback demand saturates the 0.2 A·m² rods.
        inp.target_q_ir = Some(q_true * UnitQuaternion::from_euler_angles(1.5, 0.0, 0.0));
        let mut out = step(&cfg, &mut st, &inp);
        // Rates are zero and the Sun is seen: DETUMBLE → SUN_ACQUISITION → SUN_POINTING, then commanded.
        let b_b = q_true.inverse() * b_i;
        for k in 0..20_000 {
            if out.mode.mode == crate::modes::Mode::TargetTracking {
                break;
            }
            // ±1 nT and ±1e-6 rad/s of "noise": bit-identical samples would be a frozen sensor to its
            // monitor.
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            inp.mag_b_t = Some(b_b + Vector3::repeat(1e-9 * s));
            inp.gyro_b_rad_s = Some(Vector3::repeat(1e-6 * s));
            inp.command = if out.mode.mode == crate::modes::Mode::SunPointing {
                ModeCommand::GoTargetTracking
            } else {
                ModeCommand::None
            };
            out = step(&cfg, &mut st, &inp);
        }
        assert_eq!(out.mode.mode, crate::modes::Mode::TargetTracking);
        assert_eq!(
            (out.mag_fault, out.gyro_fault),
            (MagFault::None, GyroFault::None)
        );
        inp.command = ModeCommand::None;
        inp.rods_failed = [true, false, false];
        let mut st_healthy = st;
        let out = step(&cfg, &mut st, &inp);
        let mut inp_healthy = inp;
        inp_healthy.rods_failed = [false; 3];
        let healthy = step(&cfg, &mut st_healthy, &inp_healthy);
        let b = inp.mag_b_t.unwrap();
        let mag = MagSample {
            b_field_b_t: b,
            valid: true,
        };
        let demand = out.torque_demand_b_nm;
        assert_eq!(demand, healthy.torque_demand_b_nm);
        assert!(
            healthy.law_status.contains(Status::SATURATED),
            "{:?}",
            healthy.law_status
        );
        let direct =
            dipole::allocate_with_failed(&cfg.params().dipole, &demand, &mag, inp.rods_failed);
        assert_eq!(out.dipole_b_am2, direct.dipole_b_am2);
        assert_eq!(out.dipole_b_am2.x, 0.0);
        assert!(out.law_status.contains(Status::DEGRADED));
        // Re-allocating the torque the nominal (uniformly scaled) allocation realizes gives the same
        // dipole here: the healthy-plane least-squares dipole is linear in the torque and never has a
        // smaller largest component than the nominal one (with equal rod limits), so both end scaled
        // onto the same box face. Allocating the demand is the direct form of it, one allocation less.
        let via_nominal = dipole::allocate_with_failed(
            &cfg.params().dipole,
            &dipole::realized_torque(&healthy.dipole_b_am2, &b),
            &mag,
            inp.rods_failed,
        );
        assert!((out.dipole_b_am2 - via_nominal.dipole_b_am2).norm() < 1e-12 * 0.2);
    }

    #[test]
    fn all_rods_failed_is_an_actuator_fault_and_rods_stay_off() {
        let cfg = FswConfig::new(example_params::<f64>().unwrap()).unwrap();
        let mut st = FswState::default();
        let mut inp = input(Vector3::zeros(), Vector3::new(0.5, 0.5, 0.5));
        // A field of the model's magnitude (the magnetometer monitor must stay quiet).
        let b_ref = igrf::field_eci(epoch(), &inp.r_i_m.unwrap(), 10).0.norm();
        inp.mag_b_t = Some(Vector3::new(2e-5, -1e-5, 1.5e-5).normalize() * b_ref);
        inp.rods_failed = [true; 3];
        let mut out = step(&cfg, &mut st, &inp);
        let b0 = inp.mag_b_t.unwrap();
        for k in 0..600 {
            assert_eq!(out.dipole_b_am2, Vector3::zeros());
            // Changing bits: identical samples would make it a (frozen) sensor fault instead.
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            inp.mag_b_t = Some(b0 + Vector3::repeat(1e-9 * s));
            inp.gyro_b_rad_s = Some(Vector3::new(0.5, 0.5, 0.5 + 1e-6 * s));
            out = step(&cfg, &mut st, &inp);
        }
        assert_eq!(out.mag_fault, MagFault::None);
        assert_ne!(
            out.mode.faults & crate::modes::ModeStatus::FAULT_ACTUATOR,
            0
        );
        // The fault persists for the mode manager's T_fault (well under the 60 s run here): SAFE, law off.
        assert_eq!(out.mode.mode, crate::modes::Mode::Safe);
        assert_ne!(
            out.mode.faults & crate::modes::ModeStatus::FAULT_ACTUATOR,
            0
        );
        assert_eq!(out.dipole_b_am2, Vector3::zeros());
    }
}
