//! Mode manager: detumble → sun acquisition → sun pointing, or target tracking, and safe mode.
//!
//! A fixed-step state machine (pure logic: it selects which law runs, it never calls one). Every automatic
//! transition needs its condition to hold for a persistence time, and the rate and Sun thresholds have
//! separate enter/exit levels (hysteresis), so noise at a threshold cannot make the mode chatter.
//!
//! ```text
//!            |ω| < exit for T_calm          Sun within acq. angle for T_acq
//!  DETUMBLE ───────────────────▶ SUN_ACQ ─────────────────────────────▶ SUN_POINTING ◀──cmd──▶ TARGET_TRACKING
//!     ▲   ◀─── |ω| > enter for T_tumble ───┴── Sun beyond lost angle for T_lost ◀─┘                  │
//!     │                     (from SUN_ACQ, SUN_POINTING, TARGET_TRACKING)                            │
//!  SAFE ◀── fault for T_fault (any mode) / commanded ───────────────────────────────────────────────────┘
//!     └──▶ DETUMBLE on ClearSafe (no fault) or after T_recover without fault (if configured)
//! ```
//!
//! Faults of a mode are the external FDIR flags (`sensor_fault`, `actuator_fault`) plus the inputs its law
//! needs: DETUMBLE the magnetometer; SUN_ACQ and SUN_POINTING the gyro and magnetometer (the Sun may be
//! missing: eclipse, the seed B laws run on an ephemeris Sun, §B.6); TARGET_TRACKING attitude and gyro.
//!
//! **Rate knowledge.** Only a trustworthy rate (`rate_valid`, finite) below the exit threshold counts
//! towards leaving DETUMBLE; a cycle without one restarts the count. A rate sensor beyond its range
//! ([`ModeInput::rate_over_range`], a saturated gyro) means "unknown, large": it is a tumble in every
//! mode (back to DETUMBLE after `T_tumble`, whose B-dot needs no gyro) and not a rate fault, which
//! would take the spacecraft to SAFE instead.
//!
//! Every step returns a [`ModeStatus`] whose [`ModeStatus::word`] packs the mode, the previous mode, the
//! reason of the last transition, whether one happened this step, a rejected command, and the fault flags:
//! one `u32` a log can record.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::math::vector::all_finite;
use nalgebra::Vector3;

/// Operating mode (the `u8` value is stable for logs).
///
/// ```
/// use adcs_core::modes::Mode;
/// assert_eq!(Mode::SunPointing as u8, 3);
/// assert_eq!(Mode::from_u8(3), Some(Mode::SunPointing));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum Mode {
    /// Safe mode after a fault or command.
    Safe = 0,
    /// Rate damping (B-dot family).
    Detumble = 1,
    /// Spin-stabilised Sun acquisition.
    SunAcquisition = 2,
    /// Sun pointing (seed B laws (9)/(10) or quaternion feedback to a Sun attitude).
    SunPointing = 3,
    /// Reorientation / target tracking by quaternion feedback.
    TargetTracking = 4,
}

impl Mode {
    /// Decodes a logged value.
    ///
    /// ```
    /// assert_eq!(adcs_core::modes::Mode::from_u8(9), None);
    /// ```
    pub fn from_u8(v: u8) -> Option<Self> {
        match v {
            0 => Some(Self::Safe),
            1 => Some(Self::Detumble),
            2 => Some(Self::SunAcquisition),
            3 => Some(Self::SunPointing),
            4 => Some(Self::TargetTracking),
            _ => None,
        }
    }
}

/// The law the mode asks the caller to run.
///
/// ```
/// use adcs_core::modes::{ActiveLaw, Mode};
/// assert_eq!(ActiveLaw::for_mode(Mode::Detumble, false), ActiveLaw::Detumble);
/// assert_eq!(ActiveLaw::for_mode(Mode::Safe, true), ActiveLaw::Off);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ActiveLaw {
    /// All actuators off.
    Off,
    /// B-dot / B-cross.
    Detumble,
    /// Magnetorquer sun-pointed major-axis spin ([`crate::control::safe_sun_spin`]).
    SafeSunSpin,
    /// Seed B sun pointing ([`crate::control::sun_pointing_seed_b`]).
    SunPointing,
    /// Quaternion feedback ([`crate::control::quaternion_feedback`]).
    QuaternionFeedback,
}

impl ActiveLaw {
    /// Law of a mode: SAFE runs the power-positive spin unless an actuator fault is present (then off).
    ///
    /// ```
    /// use adcs_core::modes::{ActiveLaw, Mode};
    /// assert_eq!(ActiveLaw::for_mode(Mode::Safe, false), ActiveLaw::SafeSunSpin);
    /// ```
    pub fn for_mode(mode: Mode, actuator_fault: bool) -> Self {
        match mode {
            Mode::Safe if actuator_fault => Self::Off,
            Mode::Safe | Mode::SunAcquisition => Self::SafeSunSpin,
            Mode::Detumble => Self::Detumble,
            Mode::SunPointing => Self::SunPointing,
            Mode::TargetTracking => Self::QuaternionFeedback,
        }
    }
}

/// Ground or on-board command.
///
/// ```
/// assert_ne!(adcs_core::modes::ModeCommand::None, adcs_core::modes::ModeCommand::GoSafe);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeCommand {
    /// No command this step.
    None,
    /// Enter SAFE now (always accepted).
    GoSafe,
    /// Leave SAFE for DETUMBLE (accepted only in SAFE with no fault present).
    ClearSafe,
    /// Enter DETUMBLE (accepted from any mode but SAFE).
    GoDetumble,
    /// Enter TARGET_TRACKING (accepted from SUN_POINTING with a valid attitude).
    GoTargetTracking,
    /// Return to SUN_POINTING (accepted from TARGET_TRACKING).
    GoSunPointing,
}

/// Why the last transition happened (the `u8` value is stable for logs).
///
/// ```
/// assert_eq!(adcs_core::modes::Reason::RateLow as u8, 2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum Reason {
    /// Initial mode, no transition yet.
    Init = 0,
    /// Commanded.
    Commanded = 1,
    /// Rate below the detumble exit threshold for the persistence time.
    RateLow = 2,
    /// Rate above the detumble entry threshold for the persistence time.
    RateHigh = 3,
    /// Sun within the acquisition angle for the persistence time.
    SunAcquired = 4,
    /// Sun beyond the lost angle for the persistence time.
    SunLost = 5,
    /// A fault (flags in the status word) for the persistence time.
    Fault = 6,
    /// No fault for the recovery time (automatic exit from SAFE).
    Recovered = 7,
}

/// The named parameters of a [`ModeConfig`]; all times in s, `≥ 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeParams<T> {
    /// Step of the mode manager, `> 0`.
    pub dt_s: T,
    /// Rate below which DETUMBLE may end, rad/s, `0 < exit < enter`.
    pub exit_rate_rad_s: T,
    /// Rate above which the pointing modes re-enter DETUMBLE, rad/s (hysteresis above the exit rate).
    pub enter_rate_rad_s: T,
    /// Persistence of a low rate to leave DETUMBLE.
    pub calm_s: T,
    /// Persistence of a high rate to re-enter DETUMBLE.
    pub tumble_s: T,
    /// Sun acquired within this angle of the pointing axis, rad, `0 < acquire < lost ≤ π`.
    pub acquire_angle_rad: T,
    /// Sun lost beyond this angle of the pointing axis, rad.
    pub lost_angle_rad: T,
    /// Persistence of both the acquisition and the loss of the Sun.
    pub acquire_s: T,
    /// Persistence of a fault before SAFE.
    pub fault_s: T,
    /// Automatic recovery from SAFE after this long without a fault (`0`: only by command).
    pub recover_s: T,
}

/// Validated thresholds and persistence times (converted to steps of `dt_s`).
///
/// ```
/// use adcs_core::modes::{ModeConfig, ModeParams};
/// let cfg = ModeConfig::new(ModeParams { dt_s: 0.1_f32, exit_rate_rad_s: 0.01, enter_rate_rad_s: 0.03, calm_s: 30.0, tumble_s: 5.0, acquire_angle_rad: 10f32.to_radians(), lost_angle_rad: 30f32.to_radians(), acquire_s: 60.0, fault_s: 2.0, recover_s: 0.0 }).unwrap();
/// assert_eq!(cfg.calm_steps(), 300);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeConfig<T: nalgebra::Scalar> {
    exit_rate2: T,
    enter_rate2: T,
    cos_acquire: T,
    cos_lost: T,
    calm_steps: u32,
    tumble_steps: u32,
    acquire_steps: u32,
    fault_steps: u32,
    recover_steps: u32,
    pointing_axis_b: Vector3<T>,
}

fn steps<T: Real>(seconds: T, dt_s: T, field: &'static str) -> Result<u32, ConfigError> {
    let s = check::non_negative(seconds, field)?;
    let n = (s / dt_s).ceil().to_f64();
    if !(0.0..=1e9).contains(&n) {
        return Err(ConfigError::OutOfRange {
            field,
            allowed: "[0, 1e9 dt_s]",
        });
    }
    // A value up to 1e9 fits u32 exactly; `as` on a checked finite value cannot wrap.
    Ok(n as u32)
}

impl<T: Real> ModeConfig<T> {
    /// Validates the thresholds and persistence times of [`ModeParams`] (each field documents its
    /// range; a violated one is named in the error). The pointing axis is body `+y` (seed B `Ox2`);
    /// change it with [`ModeConfig::with_pointing_axis`].
    ///
    /// ```
    /// use adcs_core::modes::{ModeConfig, ModeParams};
    /// // exit above enter: no hysteresis.
    /// assert!(ModeConfig::new(ModeParams { dt_s: 0.1_f64, exit_rate_rad_s: 0.03, enter_rate_rad_s: 0.01, calm_s: 30.0, tumble_s: 5.0, acquire_angle_rad: 0.2, lost_angle_rad: 0.5, acquire_s: 60.0, fault_s: 2.0, recover_s: 0.0 }).is_err());
    /// ```
    pub fn new(p: ModeParams<T>) -> Result<Self, ConfigError> {
        let ModeParams {
            dt_s,
            exit_rate_rad_s,
            enter_rate_rad_s,
            calm_s,
            tumble_s,
            acquire_angle_rad,
            lost_angle_rad,
            acquire_s,
            fault_s,
            recover_s,
        } = p;
        check::positive(dt_s, "dt_s")?;
        check::positive(exit_rate_rad_s, "exit_rate_rad_s")?;
        check::positive(enter_rate_rad_s, "enter_rate_rad_s")?;
        if exit_rate_rad_s >= enter_rate_rad_s {
            return Err(ConfigError::Inconsistent(
                "exit_rate_rad_s must be below enter_rate_rad_s (hysteresis)",
            ));
        }
        check::in_range(
            acquire_angle_rad,
            T::zero(),
            T::pi(),
            "acquire_angle_rad",
            "(0, pi]",
        )?;
        check::in_range(
            lost_angle_rad,
            T::zero(),
            T::pi(),
            "lost_angle_rad",
            "(0, pi]",
        )?;
        if acquire_angle_rad <= T::zero() || acquire_angle_rad >= lost_angle_rad {
            return Err(ConfigError::Inconsistent(
                "need 0 < acquire_angle_rad < lost_angle_rad (hysteresis)",
            ));
        }
        Ok(Self {
            exit_rate2: exit_rate_rad_s * exit_rate_rad_s,
            enter_rate2: enter_rate_rad_s * enter_rate_rad_s,
            cos_acquire: acquire_angle_rad.sin_cos_fast().1,
            cos_lost: lost_angle_rad.sin_cos_fast().1,
            calm_steps: steps(calm_s, dt_s, "calm_s")?,
            tumble_steps: steps(tumble_s, dt_s, "tumble_s")?,
            acquire_steps: steps(acquire_s, dt_s, "acquire_s")?,
            fault_steps: steps(fault_s, dt_s, "fault_s")?,
            recover_steps: steps(recover_s, dt_s, "recover_s")?,
            pointing_axis_b: Vector3::y(),
        })
    }

    /// Sets the body axis that must point at the Sun (unit within 1e-3).
    ///
    /// ```
    /// # use adcs_core::modes::{ModeConfig, ModeParams};
    /// let cfg = ModeConfig::new(ModeParams { dt_s: 0.1_f64, exit_rate_rad_s: 0.01, enter_rate_rad_s: 0.03, calm_s: 30.0, tumble_s: 5.0, acquire_angle_rad: 0.2, lost_angle_rad: 0.5, acquire_s: 60.0, fault_s: 2.0, recover_s: 0.0 }).unwrap();
    /// assert!(cfg.with_pointing_axis(nalgebra::Vector3::z()).is_ok());
    /// assert!(cfg.with_pointing_axis(nalgebra::Vector3::new(0.0, 0.0, 2.0)).is_err());
    /// ```
    pub fn with_pointing_axis(mut self, axis_b: Vector3<T>) -> Result<Self, ConfigError> {
        for x in axis_b.iter() {
            check::finite(*x, "pointing_axis_b")?;
        }
        if (axis_b.norm_squared() - T::one()).abs() > T::lit(2e-3) {
            return Err(ConfigError::OutOfRange {
                field: "pointing_axis_b",
                allowed: "unit vector",
            });
        }
        self.pointing_axis_b = axis_b;
        Ok(self)
    }

    /// Persistence to leave DETUMBLE, steps.
    ///
    /// ```
    /// # use adcs_core::modes::{ModeConfig, ModeParams};
    /// let cfg = ModeConfig::new(ModeParams { dt_s: 0.5_f64, exit_rate_rad_s: 0.01, enter_rate_rad_s: 0.03, calm_s: 30.0, tumble_s: 5.0, acquire_angle_rad: 0.2, lost_angle_rad: 0.5, acquire_s: 60.0, fault_s: 2.0, recover_s: 0.0 }).unwrap();
    /// assert_eq!(cfg.calm_steps(), 60);
    /// ```
    pub fn calm_steps(&self) -> u32 {
        self.calm_steps
    }
}

/// Inputs of one step.
///
/// ```
/// use adcs_core::modes::{ModeCommand, ModeInput};
/// let i = ModeInput::<f32>::nominal(nalgebra::Vector3::zeros(), nalgebra::Vector3::y());
/// assert_eq!(i.command, ModeCommand::None);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeInput<T: nalgebra::Scalar> {
    /// Body rate (gyro, or a B-dot-derived estimate), rad/s.
    pub omega_ib_b: Vector3<T>,
    /// Rate flag: `omega_ib_b` is trustworthy.
    pub rate_valid: bool,
    /// The rate sensor is at or beyond its range: the rate is unknown but at least the range (with
    /// `rate_valid = false`). A tumble, never calm, and not a rate fault (module doc).
    pub rate_over_range: bool,
    /// Unit Sun vector, body axes.
    pub sun_b: Vector3<T>,
    /// Sun flag (false in eclipse or without a sensor solution).
    pub sun_valid: bool,
    /// Attitude estimate flag.
    pub attitude_valid: bool,
    /// Magnetometer flag.
    pub mag_valid: bool,
    /// External FDIR: a sensor has failed.
    pub sensor_fault: bool,
    /// External FDIR: an actuator has failed.
    pub actuator_fault: bool,
    /// Command for this step.
    pub command: ModeCommand,
}

impl<T: Real> ModeInput<T> {
    /// All flags valid, no fault, no command.
    ///
    /// ```
    /// let i = adcs_core::modes::ModeInput::<f64>::nominal(nalgebra::Vector3::x(), nalgebra::Vector3::y());
    /// assert!(i.rate_valid && i.sun_valid && !i.sensor_fault);
    /// ```
    pub fn nominal(omega_ib_b: Vector3<T>, sun_b: Vector3<T>) -> Self {
        Self {
            omega_ib_b,
            rate_valid: true,
            rate_over_range: false,
            sun_b,
            sun_valid: true,
            attitude_valid: true,
            mag_valid: true,
            sensor_fault: false,
            actuator_fault: false,
            command: ModeCommand::None,
        }
    }
}

/// Manager state: the mode and the persistence counters.
///
/// ```
/// let s = adcs_core::modes::ModeState::default();
/// assert_eq!(s.mode, adcs_core::modes::Mode::Detumble);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModeState {
    /// Current mode (starts in DETUMBLE: the state after separation).
    pub mode: Mode,
    /// Mode before the last transition.
    pub previous: Mode,
    /// Reason of the last transition.
    pub reason: Reason,
    /// Consecutive steps the current mode's exit condition (rate, Sun) has held.
    pub condition_steps: u32,
    /// Consecutive steps the re-detumble condition (rate high) has held.
    pub tumble_steps: u32,
    /// Consecutive steps with a fault present (in SAFE: without a fault).
    pub fault_steps: u32,
}

impl Default for ModeState {
    fn default() -> Self {
        Self::starting_in(Mode::Detumble)
    }
}

impl ModeState {
    /// A manager that starts in `mode` (no transition yet, every persistence counter at zero): the state
    /// after separation is DETUMBLE ([`ModeState::default`]); a spacecraft handed over already pointing
    /// starts in SUN_POINTING or TARGET_TRACKING.
    ///
    /// ```
    /// use adcs_core::modes::{Mode, ModeState, Reason};
    /// let s = ModeState::starting_in(Mode::SunPointing);
    /// assert_eq!((s.mode, s.previous, s.reason), (Mode::SunPointing, Mode::SunPointing, Reason::Init));
    /// ```
    pub fn starting_in(mode: Mode) -> Self {
        Self {
            mode,
            previous: mode,
            reason: Reason::Init,
            condition_steps: 0,
            tumble_steps: 0,
            fault_steps: 0,
        }
    }
}

/// Result of one step, with the packed status word for logs.
///
/// ```
/// use adcs_core::modes::{ActiveLaw, Mode, ModeStatus, Reason};
/// let s = ModeStatus { mode: Mode::SunPointing, previous: Mode::SunAcquisition, reason: Reason::SunAcquired,
///     transitioned: true, command_rejected: false, faults: 0, law: ActiveLaw::SunPointing };
/// assert_eq!(ModeStatus::decode(s.word()), Some((Mode::SunPointing, Mode::SunAcquisition, Reason::SunAcquired)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ModeStatus {
    /// Mode after this step.
    pub mode: Mode,
    /// Mode before the last transition.
    pub previous: Mode,
    /// Reason of the last transition.
    pub reason: Reason,
    /// A transition happened in this step.
    pub transitioned: bool,
    /// This step's command was not allowed in the mode (or with a fault present) and was ignored.
    pub command_rejected: bool,
    /// Fault flags seen this step ([`ModeStatus::FAULT_SENSOR`] …).
    pub faults: u8,
    /// The law to run in this mode.
    pub law: ActiveLaw,
}

impl ModeStatus {
    /// Fault flag: external sensor fault.
    pub const FAULT_SENSOR: u8 = 1 << 0;
    /// Fault flag: external actuator fault.
    pub const FAULT_ACTUATOR: u8 = 1 << 1;
    /// Fault flag: rate invalid while the mode needs it.
    pub const FAULT_RATE: u8 = 1 << 2;
    /// Fault flag: magnetometer invalid while the mode needs it.
    pub const FAULT_MAG: u8 = 1 << 3;
    /// Fault flag: attitude invalid while the mode needs it.
    pub const FAULT_ATTITUDE: u8 = 1 << 4;

    /// Packed word: bits 0–3 mode, 4–7 previous mode, 8–15 reason, 16 transitioned, 17 command rejected,
    /// 24–31 fault flags.
    ///
    /// ```
    /// use adcs_core::modes::{ActiveLaw, Mode, ModeStatus, Reason};
    /// let s = ModeStatus { mode: Mode::Safe, previous: Mode::Detumble, reason: Reason::Fault,
    ///     transitioned: true, command_rejected: false, faults: ModeStatus::FAULT_MAG, law: ActiveLaw::SafeSunSpin };
    /// assert_eq!(s.word(), 0 | (1 << 4) | (6 << 8) | (1 << 16) | (8 << 24));
    /// ```
    pub fn word(&self) -> u32 {
        u32::from(self.mode as u8)
            | (u32::from(self.previous as u8) << 4)
            | (u32::from(self.reason as u8) << 8)
            | (u32::from(self.transitioned) << 16)
            | (u32::from(self.command_rejected) << 17)
            | (u32::from(self.faults) << 24)
    }

    /// Decodes mode, previous mode and reason from a word.
    ///
    /// ```
    /// assert_eq!(adcs_core::modes::ModeStatus::decode(0x0F), None);
    /// ```
    pub fn decode(word: u32) -> Option<(Mode, Mode, Reason)> {
        let mode = Mode::from_u8((word & 0xF) as u8)?;
        let prev = Mode::from_u8(((word >> 4) & 0xF) as u8)?;
        let reason = match (word >> 8) & 0xFF {
            0 => Reason::Init,
            1 => Reason::Commanded,
            2 => Reason::RateLow,
            3 => Reason::RateHigh,
            4 => Reason::SunAcquired,
            5 => Reason::SunLost,
            6 => Reason::Fault,
            7 => Reason::Recovered,
            _ => return None,
        };
        Some((mode, prev, reason))
    }
}

/// The fault flags of `mode` for `input`; `rate_known` is the rate part, computed once per step: a
/// trustworthy finite rate, or one known to be beyond the sensor's range.
fn faults_for<T: Real>(mode: Mode, input: &ModeInput<T>, rate_known: bool) -> u8 {
    let mut f = 0;
    if input.sensor_fault {
        f |= ModeStatus::FAULT_SENSOR;
    }
    if input.actuator_fault {
        f |= ModeStatus::FAULT_ACTUATOR;
    }
    let (need_rate, need_mag, need_att) = match mode {
        Mode::Safe => (false, false, false),
        Mode::Detumble => (false, true, false),
        Mode::SunAcquisition | Mode::SunPointing => (true, true, false),
        Mode::TargetTracking => (true, false, true),
    };
    if need_rate && !rate_known {
        f |= ModeStatus::FAULT_RATE;
    }
    if need_mag && !input.mag_valid {
        f |= ModeStatus::FAULT_MAG;
    }
    if need_att && !input.attitude_valid {
        f |= ModeStatus::FAULT_ATTITUDE;
    }
    f
}

fn enter(st: &mut ModeState, mode: Mode, reason: Reason) {
    st.previous = st.mode;
    st.mode = mode;
    st.reason = reason;
    st.condition_steps = 0;
    st.tumble_steps = 0;
    st.fault_steps = 0;
}

#[inline]
fn count(c: &mut u32, cond: bool) -> u32 {
    *c = if cond { c.saturating_add(1) } else { 0 };
    *c
}

/// One step of the mode manager. Never fails; a NaN rate or Sun counts as "condition not met" (and as a
/// rate fault where the mode needs the rate).
///
/// ```
/// use adcs_core::modes::{step, Mode, ModeConfig, ModeInput, ModeParams, ModeState};
/// use nalgebra::Vector3;
/// let cfg = ModeConfig::new(ModeParams { dt_s: 1.0_f64, exit_rate_rad_s: 0.01, enter_rate_rad_s: 0.03, calm_s: 3.0, tumble_s: 3.0, acquire_angle_rad: 0.2, lost_angle_rad: 0.5, acquire_s: 3.0, fault_s: 2.0, recover_s: 0.0 }).unwrap();
/// let mut st = ModeState::default();
/// let calm = ModeInput::nominal(Vector3::new(0.0, 0.0, 0.001), Vector3::x());
/// let modes: Vec<Mode> = (0..4).map(|_| step(&cfg, &mut st, &calm).mode).collect();
/// assert_eq!(modes, [Mode::Detumble, Mode::Detumble, Mode::SunAcquisition, Mode::SunAcquisition]);
/// ```
pub fn step<T: Real>(cfg: &ModeConfig<T>, st: &mut ModeState, input: &ModeInput<T>) -> ModeStatus {
    let start = st.mode;
    let mut rejected = false;

    // 1. Commands. GoSafe always wins; others only where allowed and with no fault present.
    let rate_ok = input.rate_valid && all_finite(&input.omega_ib_b);
    let rate_known = rate_ok || input.rate_over_range;
    let faults_now = faults_for(st.mode, input, rate_known);
    match input.command {
        ModeCommand::None => {}
        ModeCommand::GoSafe => {
            if st.mode == Mode::Safe {
                // Re-commanding SAFE restarts the recovery interval.
                st.fault_steps = 0;
            } else {
                enter(st, Mode::Safe, Reason::Commanded);
            }
        }
        ModeCommand::ClearSafe => {
            if st.mode == Mode::Safe && faults_for(Mode::Detumble, input, rate_known) == 0 {
                enter(st, Mode::Detumble, Reason::Commanded);
            } else {
                rejected = true;
            }
        }
        ModeCommand::GoDetumble => {
            if st.mode != Mode::Safe && st.mode != Mode::Detumble && faults_now == 0 {
                enter(st, Mode::Detumble, Reason::Commanded);
            } else {
                rejected = st.mode != Mode::Detumble;
            }
        }
        ModeCommand::GoTargetTracking => {
            if st.mode == Mode::SunPointing
                && faults_for(Mode::TargetTracking, input, rate_known) == 0
                && faults_now == 0
            {
                enter(st, Mode::TargetTracking, Reason::Commanded);
            } else {
                rejected = st.mode != Mode::TargetTracking;
            }
        }
        ModeCommand::GoSunPointing => {
            if st.mode == Mode::TargetTracking
                && faults_for(Mode::SunPointing, input, rate_known) == 0
            {
                enter(st, Mode::SunPointing, Reason::Commanded);
            } else {
                rejected = st.mode != Mode::SunPointing;
            }
        }
    }

    let faults = faults_for(st.mode, input, rate_known);
    if st.mode == start && input.command != ModeCommand::GoSafe {
        // 2. Faults (persistent) → SAFE; in SAFE, a fault-free interval may recover.
        if st.mode == Mode::Safe {
            let clean = faults_for(Mode::Detumble, input, rate_known) == 0;
            if count(&mut st.fault_steps, clean) >= cfg.recover_steps.max(1)
                && cfg.recover_steps > 0
            {
                enter(st, Mode::Detumble, Reason::Recovered);
            }
        } else if count(&mut st.fault_steps, faults != 0) > cfg.fault_steps {
            enter(st, Mode::Safe, Reason::Fault);
        } else if faults == 0 {
            // 3. Automatic transitions, only without a fault present.
            automatic(cfg, st, input, rate_ok);
        }
    }

    ModeStatus {
        mode: st.mode,
        previous: st.previous,
        reason: st.reason,
        transitioned: st.mode != start,
        command_rejected: rejected,
        faults,
        law: ActiveLaw::for_mode(st.mode, input.actuator_fault),
    }
}

/// `rate_ok`: the rate is flagged valid and finite.
fn automatic<T: Real>(
    cfg: &ModeConfig<T>,
    st: &mut ModeState,
    input: &ModeInput<T>,
    rate_ok: bool,
) {
    let w2 = crate::math::lin3::norm_sq(&input.omega_ib_b);
    // Comparisons with NaN are false: a NaN rate or Sun never meets a condition.
    let calm = rate_ok && !input.rate_over_range && w2 < cfg.exit_rate2;
    let tumbling = input.rate_over_range || (rate_ok && w2 > cfg.enter_rate2);
    let sun_ok = input.sun_valid && all_finite(&input.sun_b);
    let cos_sun = input.sun_b.dot(&cfg.pointing_axis_b);
    let acquired = sun_ok && cos_sun > cfg.cos_acquire;
    let lost = sun_ok && cos_sun < cfg.cos_lost;
    match st.mode {
        Mode::Safe => {}
        Mode::Detumble => {
            if count(&mut st.condition_steps, calm) >= cfg.calm_steps {
                enter(st, Mode::SunAcquisition, Reason::RateLow);
            }
        }
        Mode::SunAcquisition | Mode::SunPointing | Mode::TargetTracking => {
            if count(&mut st.tumble_steps, tumbling) >= cfg.tumble_steps.max(1) {
                enter(st, Mode::Detumble, Reason::RateHigh);
            } else if st.mode == Mode::SunAcquisition {
                if count(&mut st.condition_steps, acquired) >= cfg.acquire_steps {
                    enter(st, Mode::SunPointing, Reason::SunAcquired);
                }
            } else if st.mode == Mode::SunPointing
                && count(&mut st.condition_steps, lost) >= cfg.acquire_steps.max(1)
            {
                enter(st, Mode::SunAcquisition, Reason::SunLost);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn cfg() -> ModeConfig<f64> {
        // dt 1 s; rates 0.01/0.03 rad/s; calm 5 s, tumble 3 s; Sun 10°/30°, 4 s; fault 2 s; no auto-recovery.
        ModeConfig::new(ModeParams {
            dt_s: 1.0,
            exit_rate_rad_s: 0.01,
            enter_rate_rad_s: 0.03,
            calm_s: 5.0,
            tumble_s: 3.0,
            acquire_angle_rad: 10f64.to_radians(),
            lost_angle_rad: 30f64.to_radians(),
            acquire_s: 4.0,
            fault_s: 2.0,
            recover_s: 0.0,
        })
        .unwrap()
    }

    fn sun_at(deg: f64) -> Vector3<f64> {
        let a = deg.to_radians();
        Vector3::new(a.sin(), a.cos(), 0.0)
    }

    #[test]
    fn nominal_sequence_with_exact_persistence() {
        // Exact step counts: 5 calm steps leave DETUMBLE on the 5th; 4 aligned steps enter SUN_POINTING.
        let c = cfg();
        let mut st = ModeState::default();
        let tumble = ModeInput::nominal(Vector3::new(0.1, 0.0, 0.0), sun_at(90.0));
        for _ in 0..10 {
            assert_eq!(step(&c, &mut st, &tumble).mode, Mode::Detumble);
        }
        let calm = ModeInput::nominal(Vector3::new(0.005, 0.0, 0.0), sun_at(90.0));
        for k in 1..=5 {
            let s = step(&c, &mut st, &calm);
            assert_eq!(s.mode == Mode::SunAcquisition, k == 5, "step {k}");
            if k == 5 {
                assert!(s.transitioned && s.reason == Reason::RateLow);
                assert_eq!(s.law, ActiveLaw::SafeSunSpin);
            }
        }
        let aligned = ModeInput::nominal(Vector3::new(0.005, 0.0, 0.0), sun_at(5.0));
        for k in 1..=4 {
            let s = step(&c, &mut st, &aligned);
            assert_eq!(s.mode == Mode::SunPointing, k == 4, "step {k}");
        }
        let s = step(&c, &mut st, &aligned);
        assert_eq!(
            ModeStatus::decode(s.word()),
            Some((Mode::SunPointing, Mode::SunAcquisition, Reason::SunAcquired))
        );
        assert!(!s.transitioned);
    }

    #[test]
    fn hysteresis_and_persistence_prevent_chatter() {
        let c = cfg();
        let mut st = ModeState {
            mode: Mode::SunPointing,
            ..ModeState::default()
        };
        // Rate between exit (0.01) and enter (0.03) for a long time: stays.
        for _ in 0..100 {
            let s = step(
                &c,
                &mut st,
                &ModeInput::nominal(Vector3::new(0.02, 0.0, 0.0), sun_at(20.0)),
            );
            assert_eq!(s.mode, Mode::SunPointing);
        }
        // Rate spikes above 0.03 for 2 steps (< 3 s persistence), then back: stays.
        for k in 0..30 {
            let w = if k % 3 < 2 { 0.05 } else { 0.0 };
            let s = step(
                &c,
                &mut st,
                &ModeInput::nominal(Vector3::new(w, 0.0, 0.0), sun_at(20.0)),
            );
            assert_eq!(s.mode, Mode::SunPointing);
        }
        // Sun at 20° is between acquire (10°) and lost (30°): never lost; at 40° for 4 s: lost.
        for k in 1..=4 {
            let s = step(
                &c,
                &mut st,
                &ModeInput::nominal(Vector3::zeros(), sun_at(40.0)),
            );
            assert_eq!(s.mode == Mode::SunAcquisition, k == 4);
        }
        // Eclipse (Sun invalid) in SUN_POINTING is not a loss.
        let mut st = ModeState {
            mode: Mode::SunPointing,
            ..ModeState::default()
        };
        let mut ecl = ModeInput::nominal(Vector3::zeros(), Vector3::zeros());
        ecl.sun_valid = false;
        for _ in 0..50 {
            assert_eq!(step(&c, &mut st, &ecl).mode, Mode::SunPointing);
        }
    }

    #[test]
    fn faults_enter_safe_after_persistence_and_recover_by_command() {
        let c = cfg();
        let mut st = ModeState {
            mode: Mode::SunPointing,
            ..ModeState::default()
        };
        let mut bad = ModeInput::nominal(Vector3::zeros(), sun_at(0.0));
        bad.mag_valid = false;
        // 2-step glitch (fault_s = 2 s): no SAFE.
        for _ in 0..2 {
            assert_eq!(step(&c, &mut st, &bad).mode, Mode::SunPointing);
        }
        step(
            &c,
            &mut st,
            &ModeInput::nominal(Vector3::zeros(), sun_at(0.0)),
        );
        // Persistent: SAFE on the 3rd consecutive step, reason Fault, fault flag logged.
        let mut last = None;
        for _ in 0..3 {
            last = Some(step(&c, &mut st, &bad));
        }
        let s = last.unwrap();
        assert_eq!((s.mode, s.reason), (Mode::Safe, Reason::Fault));
        assert_eq!(s.word() >> 24, u32::from(ModeStatus::FAULT_MAG));
        // ClearSafe with the fault present: rejected. Without: DETUMBLE.
        let mut cmd = bad;
        cmd.command = ModeCommand::ClearSafe;
        let s = step(&c, &mut st, &cmd);
        assert!(s.command_rejected && s.mode == Mode::Safe);
        cmd.mag_valid = true;
        let s = step(&c, &mut st, &cmd);
        assert_eq!((s.mode, s.reason), (Mode::Detumble, Reason::Commanded));
        // Actuator fault: SAFE runs nothing.
        let mut act = ModeInput::nominal(Vector3::zeros(), sun_at(0.0));
        act.actuator_fault = true;
        act.command = ModeCommand::GoSafe;
        let s = step(&c, &mut st, &act);
        assert_eq!((s.mode, s.law), (Mode::Safe, ActiveLaw::Off));
    }

    #[test]
    fn auto_recovery_when_configured() {
        let c = ModeConfig::new(ModeParams {
            dt_s: 1.0,
            exit_rate_rad_s: 0.01,
            enter_rate_rad_s: 0.03,
            calm_s: 5.0,
            tumble_s: 3.0,
            acquire_angle_rad: 0.2,
            lost_angle_rad: 0.5,
            acquire_s: 4.0,
            fault_s: 2.0,
            recover_s: 10.0,
        })
        .unwrap();
        let mut st = ModeState {
            mode: Mode::Safe,
            ..ModeState::default()
        };
        let ok = ModeInput::nominal(Vector3::zeros(), sun_at(0.0));
        for k in 1..=10 {
            let s = step(&c, &mut st, &ok);
            assert_eq!(s.mode == Mode::Detumble, k == 10, "step {k}");
        }
        assert_eq!(st.reason, Reason::Recovered);
        // Found by the property test: GoSafe while in SAFE, with recovery due, must stay in SAFE.
        let mut st = ModeState {
            mode: Mode::Safe,
            fault_steps: 9,
            ..ModeState::default()
        };
        let mut cmd = ok;
        cmd.command = ModeCommand::GoSafe;
        assert_eq!(step(&c, &mut st, &cmd).mode, Mode::Safe);
        assert_eq!(st.fault_steps, 0);
    }

    /// A saturated gyro (`rate_over_range`) with a held rate of zero: DETUMBLE is kept however long it
    /// lasts, and the calm count restarts, so that only `calm_s` of trustworthy low rate afterwards ends
    /// it; from SUN_POINTING it is a tumble (back to DETUMBLE after `tumble_s`), not a rate fault (SAFE).
    #[test]
    fn rate_beyond_range_is_a_tumble_never_calm() {
        let c = cfg();
        let mut st = ModeState::default();
        let calm = ModeInput::nominal(Vector3::new(0.0, 0.0, 0.001), Vector3::x());
        let saturated = ModeInput {
            rate_valid: false,
            rate_over_range: true,
            omega_ib_b: Vector3::zeros(),
            ..calm
        };
        // Four calm steps (one short of calm_s = 5 s), then a saturated one: the count restarts.
        for _ in 0..4 {
            assert_eq!(step(&c, &mut st, &calm).mode, Mode::Detumble);
        }
        for _ in 0..100 {
            let out = step(&c, &mut st, &saturated);
            assert_eq!(out.mode, Mode::Detumble);
            assert_eq!(out.faults, 0);
        }
        for k in 0..5 {
            let out = step(&c, &mut st, &calm);
            assert_eq!(out.mode == Mode::SunAcquisition, k == 4, "calm step {k}");
        }
        // In SUN_POINTING: tumble_s = 3 steps, then DETUMBLE by RateHigh, never SAFE.
        let mut st = ModeState {
            mode: Mode::SunPointing,
            previous: Mode::SunAcquisition,
            ..ModeState::default()
        };
        let modes: Vec<(Mode, u8)> = (0..4)
            .map(|_| {
                let o = step(&c, &mut st, &saturated);
                (o.mode, o.faults)
            })
            .collect();
        assert_eq!(
            modes,
            [
                (Mode::SunPointing, 0),
                (Mode::SunPointing, 0),
                (Mode::Detumble, 0),
                (Mode::Detumble, 0)
            ]
        );
        assert_eq!(st.reason, Reason::RateHigh);
    }

    #[test]
    fn commanded_target_tracking() {
        let c = cfg();
        let mut st = ModeState::default();
        let mut i = ModeInput::nominal(Vector3::zeros(), sun_at(0.0));
        i.command = ModeCommand::GoTargetTracking;
        assert!(step(&c, &mut st, &i).command_rejected); // from DETUMBLE: rejected
        st.mode = Mode::SunPointing;
        i.attitude_valid = false;
        assert!(step(&c, &mut st, &i).command_rejected); // no attitude: rejected
        i.attitude_valid = true;
        let s = step(&c, &mut st, &i);
        assert_eq!(
            (s.mode, s.law),
            (Mode::TargetTracking, ActiveLaw::QuaternionFeedback)
        );
        i.command = ModeCommand::GoSunPointing;
        assert_eq!(step(&c, &mut st, &i).mode, Mode::SunPointing);
        i.command = ModeCommand::GoSafe;
        assert_eq!(step(&c, &mut st, &i).reason, Reason::Commanded);
    }

    #[test]
    fn f32_and_f64_agree_on_a_sequence() {
        // Thresholds in f32 and f64 give the same modes for inputs away from the thresholds.
        let c64 = cfg();
        let c32 = ModeConfig::new(ModeParams {
            dt_s: 1.0_f32,
            exit_rate_rad_s: 0.01,
            enter_rate_rad_s: 0.03,
            calm_s: 5.0,
            tumble_s: 3.0,
            acquire_angle_rad: 10f32.to_radians(),
            lost_angle_rad: 30f32.to_radians(),
            acquire_s: 4.0,
            fault_s: 2.0,
            recover_s: 0.0,
        })
        .unwrap();
        let (mut a, mut b) = (ModeState::default(), ModeState::default());
        for k in 0..200 {
            let w = if k < 50 { 0.1 } else { 0.002 };
            let ang = if k < 120 { 60.0 } else { 3.0 };
            let i64 = ModeInput::nominal(Vector3::new(w, 0.0, 0.0), sun_at(ang));
            let i32 =
                ModeInput::nominal(Vector3::new(w as f32, 0.0, 0.0), sun_at(ang).cast::<f32>());
            assert_eq!(
                step(&c64, &mut a, &i64).word(),
                step(&c32, &mut b, &i32).word()
            );
        }
        assert_eq!(a.mode, Mode::SunPointing);
    }

    fn any_f32() -> impl Strategy<Value = f32> {
        any::<u32>().prop_map(f32::from_bits)
    }

    fn command() -> impl Strategy<Value = ModeCommand> {
        prop_oneof![
            4 => Just(ModeCommand::None),
            1 => Just(ModeCommand::GoSafe),
            1 => Just(ModeCommand::ClearSafe),
            1 => Just(ModeCommand::GoDetumble),
            1 => Just(ModeCommand::GoTargetTracking),
            1 => Just(ModeCommand::GoSunPointing),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_inputs_keep_a_consistent_machine(
            w in (any_f32(), any_f32(), any_f32()), s in (any_f32(), any_f32(), any_f32()),
            flags in any::<[bool; 7]>(), cmd in command(), start in 0u8..5, counters in any::<(u32, u32, u32)>(),
        ) {
            let c = ModeConfig::new(ModeParams { dt_s: 0.1_f32, exit_rate_rad_s: 0.01, enter_rate_rad_s: 0.03, calm_s: 1.0, tumble_s: 0.5, acquire_angle_rad: 0.2, lost_angle_rad: 0.5, acquire_s: 1.0, fault_s: 0.3, recover_s: 2.0 }).unwrap();
            let mut st = ModeState { mode: Mode::from_u8(start).unwrap(), condition_steps: counters.0,
                tumble_steps: counters.1, fault_steps: counters.2, ..ModeState::default() };
            let inp = ModeInput { omega_ib_b: Vector3::new(w.0, w.1, w.2), rate_valid: flags[0],
                rate_over_range: flags[6], sun_b: Vector3::new(s.0, s.1, s.2), sun_valid: flags[1], attitude_valid: flags[2],
                mag_valid: flags[3], sensor_fault: flags[4], actuator_fault: flags[5], command: cmd };
            let before = st.mode;
            let out = step(&c, &mut st, &inp);
            prop_assert_eq!(ModeStatus::decode(out.word()), Some((out.mode, out.previous, out.reason)));
            prop_assert_eq!(out.transitioned, out.mode != before);
            prop_assert_eq!(out.mode, st.mode);
            if cmd == ModeCommand::GoSafe { prop_assert_eq!(out.mode, Mode::Safe); }
            // Never leave SAFE except to DETUMBLE, and never with a fault the DETUMBLE law cannot run with.
            if before == Mode::Safe && out.mode != Mode::Safe {
                prop_assert_eq!(out.mode, Mode::Detumble);
                prop_assert!(flags[3] && !flags[4] && !flags[5]);
            }
            if out.transitioned && out.reason != Reason::Fault && out.reason != Reason::Commanded
                && out.reason != Reason::Recovered {
                prop_assert!(!(flags[4] || flags[5]));
            }
            if flags[5] && out.mode == Mode::Safe { prop_assert_eq!(out.law, ActiveLaw::Off); }
            // A rate beyond the sensor's range never ends DETUMBLE by itself.
            if flags[6] && before == Mode::Detumble && out.reason == Reason::RateLow {
                prop_assert!(!out.transitioned);
            }
        }
    }
}
