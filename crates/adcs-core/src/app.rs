//! The flight application: one fixed-rate ADCS cycle, as an on-board computer's ADCS task runs it.
//!
//! Each [`step`] chains, in this order:
//!
//! 1. **Reference models** — IGRF-14 in the inertial frame at the spacecraft position, evaluated once per
//!    `igrf_period_steps` cycles and extrapolated linearly in between (the field turns about 0.13°/s along
//!    a LEO orbit, so holding it for 1 s would cost up to 0.13° of reference error; the linear
//!    extrapolation leaves about 1e-3°), and the Sun direction (J2000) at the same rate (it moves about
//!    1°/day, so holding it for 1 s costs 1e-5°).
//! 2. **Determination** — the magnetometer health monitor ([`crate::estimation::mag_monitor`]: its
//!    magnitude against the model's, a frozen output; a failed magnetometer is no longer used and is a
//!    sensor fault for the mode manager, hence SAFE with the rods off), the gyro health monitor
//!    ([`crate::estimation::gyro_monitor`]: its rate against the magnetometer-derived one, a frozen
//!    output; a failed gyro is replaced, for the estimator and the laws, by the magnetometer-derived rate
//!    perpendicular to the field, whose missing part along the field the MEKF's bias state absorbs),
//!    then the MEKF ([`crate::estimation::mekf`]) propagated with the gyro and updated with
//!    the magnetometer and the Sun sensor against those models; initialised (and re-initialised on
//!    divergence) from TRIAD ([`crate::estimation::triad`]). In *perfect-knowledge* mode the caller's truth
//!    replaces the estimate (analysis only, e.g. seed B's study).
//! 3. **Mode management** ([`crate::modes`]) — which law runs.
//! 4. **The active law** — B-dot for detumbling, the major-axis Sun spin for Sun acquisition and safe mode,
//!    seed B's law (9) or (10) (or the spin again) for Sun pointing, quaternion feedback for target tracking.
//! 5. **Allocation** — the dipole law of seed B eq. (5) with per-axis limits (inside each law) or, for
//!    quaternion feedback, torque to dipole by [`crate::actuation::dipole::allocate`]; the torque demand is
//!    also returned for a wheel-equipped spacecraft. With a rod failed — declared by the on-board rod
//!    monitor ([`crate::actuation::rod_monitor`], coil currents against the previous cycle's drive) or
//!    reported from outside ([`FswInput::rods_failed`], e.g. a ground command) — the torque of the law's
//!    dipole is re-allocated to the healthy rods ([`crate::actuation::dipole::allocate_with_failed`]) and
//!    the law status carries `DEGRADED`; with all three failed the mode manager sees an actuator fault
//!    (SAFE, rods off).
//!
//! Everything is bounded: no loop depends on data, no allocation, and every output is finite and within
//! the configured limits for any input.

use crate::Real;
use crate::actuation::dipole::{self, DipoleConfig};
use crate::actuation::rod_monitor::{self, RodMonitorConfig, RodMonitorInput, RodMonitorState};
use crate::actuation::{DipoleCommand, MagSample};
use crate::control::quaternion_feedback::{self, TrackingConfig, TrackingInput, TrackingState};
use crate::control::safe_sun_spin::{self, SafeSunSpinConfig, SafeSunSpinInput};
use crate::control::sun_pointing_seed_b::{self, SunPointingConfig, SunPointingInput};
use crate::control::{Status, bdot};
use crate::error::ConfigError;
use crate::estimation::gyro_monitor::{
    self, GyroFault, GyroMonitorConfig, GyroMonitorInput, GyroMonitorState,
};
use crate::estimation::mag_monitor::{
    self, MagFault, MagMonitorConfig, MagMonitorInput, MagMonitorState,
};
use crate::estimation::mekf::{
    self, MEKF_MAX_VECTORS, MekfConfig, MekfInput, MekfState, MekfStatus,
};
use crate::estimation::observation::VectorObservation;
use crate::estimation::triad::{self, TriadConfig};
use crate::guidance::inverse_dynamics::NoDisturbance;
use crate::guidance::replan::{self, ReplanConfig, ReplanInput, ReplanState};
use crate::math::vector::{all_finite, normalize};
use crate::models::igrf::{self, IgrfCoeffs};
use crate::models::{frames, sun, time::Epoch};
use crate::modes::{
    self, ActiveLaw, ModeCommand, ModeConfig, ModeInput, ModeParams, ModeState, ModeStatus,
};
use nalgebra::{UnitQuaternion, Vector3};

/// What the Sun-pointing mode runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SunPointingLaw {
    /// Keep the major-axis Sun spin of Sun acquisition (a CubeSat's power-positive mode).
    Spin,
    /// Seed B law (9) or (10) with the dipole law (6) (a gyrostat with momentum along x1).
    SeedB,
}

/// Sub-configurations of the cycle (each validated by its own constructor).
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
}

/// Validated configuration of the flight cycle.
#[derive(Debug, Clone, Copy)]
pub struct FswConfig<T: Real> {
    p: FswParams<T>,
}

impl<T: Real> FswConfig<T> {
    /// Checks the parameters that are not already checked by the sub-configurations.
    ///
    /// ```
    /// # use adcs_core::app::*;
    /// let p = adcs_core::app::example_params::<f32>().unwrap();
    /// assert!(FswConfig::new(p).is_ok());
    /// assert!(FswConfig::new(FswParams { igrf_period_steps: 0, ..p }).is_err());
    /// assert!(FswConfig::new(FswParams { sun_pointing_law: SunPointingLaw::SeedB, seed_b: None, ..p }).is_err());
    /// ```
    pub fn new(p: FswParams<T>) -> Result<Self, ConfigError> {
        crate::error::check::positive(p.dt_s, "dt_s")?;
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
        }
    }
}

impl<T: Real> FswState<T> {
    /// The state of a flight cycle that starts in `mode` ([`ModeState::starting_in`]); everything else
    /// as [`FswState::default`] (which starts in DETUMBLE).
    pub fn starting_in(mode: modes::Mode) -> Self {
        Self {
            modes: ModeState::starting_in(mode),
            ..Self::default()
        }
    }
}

/// Sensor samples and commands of one cycle. `None` = no valid sample.
#[derive(Debug, Clone, Copy)]
pub struct FswInput<T: Real> {
    /// On-board time (UTC).
    pub epoch: Epoch,
    /// Magnetometer, calibrated, body axes, T.
    pub mag_b_t: Option<Vector3<T>>,
    /// Gyro, body axes, rad/s (mean over the cycle).
    pub gyro_b_rad_s: Option<Vector3<T>>,
    /// Sun sensor unit vector, body axes (`None` in eclipse or outside the field of view).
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
    /// The rate is usable.
    pub rate_valid: bool,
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

/// `|r|` between 100 km above the IGRF reference sphere (6 471.2 km) and 100 000 km: where a spacecraft can
/// be; the magnetometer monitor's magnitude test runs only there.
fn orbital_radius<T: Real>(r_i_m: &Vector3<T>) -> bool {
    let r2 = crate::math::lin3::norm_sq(r_i_m);
    r2 >= T::lit(6.4712e6 * 6.4712e6) && r2 <= T::lit(1e8 * 1e8)
}

fn finite_or_none<T: Real>(v: Option<Vector3<T>>) -> Option<Vector3<T>> {
    v.filter(all_finite)
}

/// Field evaluations between two refreshes of the IGRF coefficients (60: once a minute at the 1 Hz of
/// `example_params`).
pub const IGRF_COEFFS_PERIOD: u32 = 60;

/// Updates the IGRF reference (every `igrf_period_steps`, extrapolated in between); `None` without a
/// position. Out of line: its ~1 KiB of locals (the coefficient set) then do not add to the stack frame
/// of the estimator and laws in [`step`] (measured by the firmware probe's stack analysis).
#[inline(never)]
fn field_reference<T: Real>(
    cfg: &FswParams<T>,
    st: &mut FswState<T>,
    epoch: Epoch,
    r_i_m: Option<Vector3<T>>,
) -> Option<Vector3<T>> {
    let r = r_i_m?;
    if st.igrf_countdown == 0 || !st.b_ref_valid {
        if st.igrf_coeffs_countdown == 0 {
            st.igrf_coeffs.update_at(epoch);
            st.igrf_coeffs_countdown = IGRF_COEFFS_PERIOD;
        }
        st.igrf_coeffs_countdown -= 1;
        let rot_ie = frames::rot_i_e::<T>(epoch);
        let r_e = rot_ie.transpose() * r;
        let (b_e, status) = igrf::field_ecef_with(&st.igrf_coeffs, &r_e, cfg.igrf_degree);
        if !status.position_valid {
            st.b_ref_valid = false;
            return None;
        }
        let b_i = rot_ie * b_e;
        st.b_ref_have_two = st.b_ref_valid;
        st.b_ref_prev_i = st.b_ref_last_i;
        st.b_ref_last_i = b_i;
        st.b_ref_valid = true;
        st.igrf_countdown = cfg.igrf_period_steps;
        st.igrf_age = 0;
    }
    st.igrf_countdown = st.igrf_countdown.saturating_sub(1);
    let b = if st.b_ref_have_two {
        let f = T::lit(f64::from(st.igrf_age)) / T::lit(f64::from(cfg.igrf_period_steps));
        st.b_ref_last_i + (st.b_ref_last_i - st.b_ref_prev_i) * f
    } else {
        st.b_ref_last_i
    };
    st.igrf_age = st.igrf_age.saturating_add(1);
    Some(b)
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
    let mut mag_b = finite_or_none(input.mag_b_t);
    let mut gyro_b = finite_or_none(input.gyro_b_rad_s);
    let sun_meas_b = finite_or_none(input.sun_b).and_then(|s| normalize(&s, T::lit(1e-3)));
    let r_i = finite_or_none(input.r_i_m);
    let v_i = finite_or_none(input.v_i_m_s);

    // 1. Reference models.
    let b_ref_i = field_reference(p, st, input.epoch, r_i);
    // Magnetometer health (its magnitude against the model's, a frozen output): a failed magnetometer
    // feeds neither the estimator nor the laws.
    let mag_fault = match &p.mag_monitor {
        Some(m) => {
            let out = mag_monitor::step(
                m,
                &mut st.mag_monitor,
                &MagMonitorInput {
                    mag_b_t: mag_b,
                    // Only at an orbital radius ([`orbital_radius`]): a position fault inside the
                    // Earth would otherwise blame the magnetometer for the model's field there.
                    b_ref_norm_t: b_ref_i
                        .filter(|_| r_i.is_some_and(|r| orbital_radius(&r)))
                        .map(|b| crate::math::vector::norm(&b)),
                },
            );
            if out.failed {
                mag_b = None;
            }
            out.fault
        }
        None => MagFault::None,
    };
    // Gyro health against the rate the (trusted) magnetometer sees; a failed gyro is replaced by that
    // rate (the part perpendicular to the field), for the estimator too. The MEKF's bias state can then
    // absorb the part it lacks (the rate along the field) only where that part varies slowly and stays
    // under `max_bias_rad_s`, as in a slow Sun spin, not in a tumble; and the filter keeps the real
    // gyro's noise model, so its covariance is optimistic. NOTE: measured on detumble-3u
    // with the gyro dead at 1000 s, Sun pointing reached at 12 646 s (Sun angle mean 16.5°, max 32.7°);
    // with the estimator run without rates and the substitute given to the laws directly, 24 147 s
    // (mean 28.1°, max 78.3°) and lost again.
    let gyro_fault = match &p.gyro_monitor {
        Some(m) => {
            let out = gyro_monitor::step(
                m,
                &mut st.gyro_monitor,
                &GyroMonitorInput {
                    gyro_b_rad_s: gyro_b,
                    mag_b_t: mag_b,
                    // Without a magnetometer monitor nothing vouches for the field: held as well.
                    mag_pending: p.mag_monitor.is_none() || st.mag_monitor.pending(),
                },
            );
            if out.failed {
                gyro_b = out.substitute_rate_b_rad_s;
            }
            // The bias the filter estimated belongs to the failed gyro: restart it (and the
            // covariance) for the substitute.
            if out.newly_failed && st.mekf.initialized {
                mekf::reinflate(&p.mekf, &mut st.mekf);
            }
            out.fault
        }
        None => GyroFault::None,
    };
    // The Sun moves ~1°/day in J2000: evaluated with the IGRF (every `igrf_period_steps`), held between.
    if st.sun_countdown == 0 || !st.sun_valid {
        st.sun_i = sun::sun_j2000::<T>(input.epoch).u;
        st.sun_valid = all_finite(&st.sun_i);
        st.sun_countdown = p.igrf_period_steps;
    }
    st.sun_countdown = st.sun_countdown.saturating_sub(1);
    let sun_i = st.sun_i;

    // 2. Determination.
    let mag_obs = match (mag_b, b_ref_i) {
        (Some(b), Some(r)) => Some(VectorObservation {
            body_b: b,
            reference_i: r,
            sigma_rad: p.mag_sigma_rad,
        }),
        _ => None,
    };
    // NOTE: a per-sample sigma (e.g. a CSS fit with only one or two faces lit) replaces the configured
    // one only upwards: with a fixed 1° sigma the MEKF took the CSS dead zone near a face normal (errors up
    // to ~4°, strongly correlated while Sun pointing) as exact and became overconfident (0.03° claimed,
    // 2° true) until gating and re-inflation let it converge on a wrong attitude (detumble-3u).
    let sun_sigma = match input.sun_sigma_rad {
        Some(s) if s.is_finite() && s > p.sun_sigma_rad => s,
        _ => p.sun_sigma_rad,
    };
    let sun_obs = sun_meas_b.map(|s| VectorObservation {
        body_b: s,
        reference_i: sun_i,
        sigma_rad: sun_sigma,
    });
    let mut mekf_status = MekfStatus::default();
    let knowledge = if let Some((q, w)) = input.truth {
        Knowledge {
            q_ib: q,
            omega_ib_b: w,
            bias_b: Vector3::zeros(),
            sigma_att_rad: Vector3::zeros(),
            attitude_valid: crate::math::quat::is_valid(&q),
            rate_valid: all_finite(&w),
        }
    } else {
        let fallback = if st.mekf.initialized && st.mekf.p.iter().all(|x| x.is_finite()) {
            None
        } else {
            triad::step(&p.triad, &mag_obs, &sun_obs)
                .solution
                .map(|s| s.q_ib)
        };
        let mut vectors = [None; MEKF_MAX_VECTORS];
        if let Some(slot) = vectors.get_mut(0) {
            *slot = mag_obs;
        }
        if let Some(slot) = vectors.get_mut(1) {
            *slot = sun_obs;
        }
        let out = mekf::step(
            &p.mekf,
            &mut st.mekf,
            &MekfInput {
                gyro_b,
                vectors,
                fallback_q_ib: fallback,
            },
        );
        mekf_status = out.status;
        let initialized = out.status.initialized;
        Knowledge {
            q_ib: out.q_ib,
            // Before initialisation the raw gyro (for a failed gyro: its substitute) is the best rate.
            omega_ib_b: if initialized {
                out.omega_ib_b
            } else {
                gyro_b.unwrap_or_else(Vector3::zeros)
            },
            bias_b: out.bias_b,
            sigma_att_rad: out.sigma_att_rad,
            attitude_valid: initialized && !out.status.initialized_now,
            rate_valid: gyro_b.is_some(),
        }
    };

    // Sun in body axes: the sensor, else the model through the estimate (eclipse: seed B §B.6 keeps the
    // laws running on an ephemeris Sun).
    let sun_model_b = knowledge.q_ib.inverse() * sun_i;
    let (sun_b, sun_valid) = match sun_meas_b {
        Some(s) => (s, true),
        None => (sun_model_b, knowledge.attitude_valid),
    };
    let mag = MagSample {
        b_field_b_t: mag_b.unwrap_or_else(Vector3::zeros),
        valid: mag_b.is_some(),
    };

    // Rod health: the monitor's latched verdicts (on the currents of the previous cycle's drive) and what
    // the caller reports.
    let mut rods_failed = input.rods_failed;
    if let Some(m) = &p.rod_monitor {
        let out = rod_monitor::step(
            m,
            &mut st.rod_monitor,
            &RodMonitorInput {
                driven_dipole_b_am2: st.last_dipole_b_am2,
                sensed_current_a: input.rod_current_a,
            },
        );
        for (f, m) in rods_failed.iter_mut().zip(out.failed) {
            *f |= m;
        }
    }

    // 3. Mode.
    let mode = modes::step(
        &p.modes,
        &mut st.modes,
        &ModeInput {
            omega_ib_b: knowledge.omega_ib_b,
            rate_valid: knowledge.rate_valid,
            // The mode manager judges acquisition by what the sensor sees.
            sun_b: sun_meas_b.unwrap_or(sun_model_b),
            sun_valid: sun_meas_b.is_some(),
            attitude_valid: knowledge.attitude_valid,
            mag_valid: mag.valid,
            sensor_fault: mag_fault != MagFault::None,
            // One or two failed rods are handled by re-allocation; none left is an actuator fault.
            actuator_fault: rods_failed == [true; 3],
            command: input.command,
        },
    );

    // 4–5. Law and allocation.
    let spin = |m: &MagSample<T>| {
        safe_sun_spin::step(
            &p.spin,
            &SafeSunSpinInput {
                omega_ib_b: knowledge.omega_ib_b,
                rate_valid: knowledge.rate_valid,
                sun_b,
                sun_valid,
                mag: *m,
            },
        )
    };
    let (cmd, torque): (DipoleCommand<T>, Vector3<T>) = match mode.law {
        ActiveLaw::Off => (DipoleCommand::zero(Status::ZEROED), Vector3::zeros()),
        ActiveLaw::Detumble => (bdot::step(&p.bdot, &mut st.bdot, &mag), Vector3::zeros()),
        ActiveLaw::SafeSunSpin => {
            let c = spin(&mag);
            (
                c,
                dipole::realized_torque(&c.dipole_b_am2, &mag.b_field_b_t),
            )
        }
        ActiveLaw::SunPointing => match (p.sun_pointing_law, &p.seed_b) {
            (SunPointingLaw::SeedB, Some(sb)) => {
                // s⊥: in the orbit plane, ⟂ s, with the sign that makes law (10) stable (DIGEST B.5).
                let n_b = match (r_i, v_i) {
                    (Some(r), Some(v)) => {
                        normalize(&r.cross(&v), T::lit(1.0)).map(|n| knowledge.q_ib.inverse() * n)
                    }
                    _ => None,
                };
                let perp =
                    n_b.and_then(|n| sun_pointing_seed_b::sun_perp_b(&n, &sun_b, T::lit(1e-4)));
                let out = sun_pointing_seed_b::step(
                    sb,
                    &SunPointingInput {
                        sun_b,
                        sun_valid,
                        sun_perp_b: perp.unwrap_or_else(Vector3::zeros),
                        sun_perp_valid: perp.is_some() && knowledge.attitude_valid,
                        omega_ib_b: knowledge.omega_ib_b,
                        rate_valid: knowledge.rate_valid,
                        mag,
                    },
                );
                (out.command, out.torque_demand_b_nm)
            }
            _ => {
                let c = spin(&mag);
                (
                    c,
                    dipole::realized_torque(&c.dipole_b_am2, &mag.b_field_b_t),
                )
            }
        },
        ActiveLaw::QuaternionFeedback if p.replan.is_some() => {
            // Seed A guidance in the trajectory frame (X along v, Z along r, Y along the orbit normal).
            let q_io = match (r_i, v_i) {
                (Some(r), Some(v)) => trajectory_frame(&r, &v),
                _ => None,
            };
            match (&p.replan, q_io) {
                (Some(rc), Some(q_io)) => {
                    let out = replan::step(
                        rc,
                        &mut st.replan,
                        &ReplanInput {
                            q_ob: q_io.inverse() * knowledge.q_ib,
                            omega_ib_b: knowledge.omega_ib_b,
                            attitude_valid: knowledge.attitude_valid,
                            rate_valid: knowledge.rate_valid,
                        },
                        &NoDisturbance,
                    );
                    (DipoleCommand::zero(out.status), out.torque_b_nm)
                }
                _ => (
                    DipoleCommand::zero(Status::REFERENCE_INVALID | Status::ZEROED),
                    Vector3::zeros(),
                ),
            }
        }
        ActiveLaw::QuaternionFeedback => {
            let q_ir = input.target_q_ir.unwrap_or(knowledge.q_ib);
            let out = quaternion_feedback::step(
                &p.tracking,
                &mut st.tracking,
                &TrackingInput::regulate(knowledge.q_ib, knowledge.omega_ib_b, q_ir),
            );
            // The torque demand itself goes to the healthy rods; `allocate_with_failed` is `allocate`
            // when all are healthy.
            let c = dipole::allocate_with_failed(&p.dipole, &out.torque_b_nm, &mag, rods_failed);
            let status = c.status | out.status;
            (
                DipoleCommand {
                    dipole_b_am2: c.dipole_b_am2,
                    status,
                },
                out.torque_b_nm,
            )
        }
    };
    // Quaternion feedback through the rods allocated its demand to the healthy rods above; the
    // re-planning guidance commands a torque actuator, not the rods (its zero dipole gets `DEGRADED`).
    let allocated = mode.law == ActiveLaw::QuaternionFeedback && p.replan.is_none();
    let cmd = if rods_failed.contains(&true) && !allocated {
        reallocate(&p.dipole, &cmd, &mag, rods_failed)
    } else {
        cmd
    };
    let dipole_b_am2 = if all_finite(&cmd.dipole_b_am2) {
        cmd.dipole_b_am2
    } else {
        Vector3::zeros()
    };
    st.last_dipole_b_am2 = dipole_b_am2;
    FswOutput {
        dipole_b_am2,
        torque_demand_b_nm: if all_finite(&torque) {
            torque
        } else {
            Vector3::zeros()
        },
        mode,
        law_status: if gyro_fault == GyroFault::None {
            cmd.status
        } else {
            cmd.status | Status::SENSOR_FAILED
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

/// The law's command `cmd` made with the healthy rods only: the torque its dipole would realize with the
/// measured field, `m × B`, re-allocated by [`dipole::allocate_with_failed`] within the limits of
/// `FswParams::dipole`. The law's status bits are kept and the allocation's (`DEGRADED`, saturation,
/// degenerate geometry) added. Out of line: the nominal cycle does not carry its frame.
///
/// NOTE: B-dot, the Sun spin and seed B's law (5) make a dipole directly, so re-allocating its realized
/// torque serves them all (quaternion feedback, which makes a torque demand, allocates the demand itself
/// with [`dipole::allocate_with_failed`] and does not come here); a law's own per-axis dipole limits give way to
/// the allocation's, which are the rods' (the same in `example_params` and in the simulator).
#[inline(never)]
fn reallocate<T: Real>(
    cfg: &DipoleConfig<T>,
    cmd: &DipoleCommand<T>,
    mag: &MagSample<T>,
    failed: [bool; 3],
) -> DipoleCommand<T> {
    let u = dipole::realized_torque(&cmd.dipole_b_am2, &mag.b_field_b_t);
    let c = dipole::allocate_with_failed(cfg, &u, mag, failed);
    DipoleCommand {
        dipole_b_am2: c.dipole_b_am2,
        status: cmd.status | c.status,
    }
}

/// Seed A's trajectory frame `q_io` (DIGEST A.3): `X` along the velocity, `Y = r̂ × v̂` along the orbit
/// normal, `Z = X × Y` (radial, up, on a circular orbit); `None` for a degenerate `r`, `v`.
///
/// ```
/// use nalgebra::Vector3;
/// let q = adcs_core::app::trajectory_frame(&Vector3::new(7e6_f64, 0.0, 0.0), &Vector3::new(0.0, 7.5e3, 0.0)).unwrap();
/// assert!((q * Vector3::x() - Vector3::y()).norm() < 1e-12);   // X along v
/// assert!((q * Vector3::z() - Vector3::x()).norm() < 1e-12);   // Z along r
/// ```
pub fn trajectory_frame<T: Real>(r_i: &Vector3<T>, v_i: &Vector3<T>) -> Option<UnitQuaternion<T>> {
    let x = normalize(v_i, T::lit(1e-9))?;
    let y = normalize(&r_i.cross(v_i), T::lit(1e-9))?;
    let z = x.cross(&y);
    crate::math::dcm::to_quat(&nalgebra::Matrix3::from_columns(&[x, y, z]))
}

/// A complete, valid parameter set for a 3U CubeSat (3 kg, 0.1×0.1×0.3 m, J = diag(0.005, 0.025,
/// 0.025) kg·m², 0.2 A·m² rods, 10 Hz), used by doctests, the firmware probe and as a starting point.
///
/// ```
/// let p = adcs_core::app::example_params::<f64>().unwrap();
/// assert!(adcs_core::app::FswConfig::new(p).is_ok());
/// ```
pub fn example_params<T: Real>() -> Result<FswParams<T>, ConfigError> {
    let l = T::lit;
    let dt = l(0.1);
    let j = Vector3::new(l(0.005), l(0.025), l(0.025));
    let alloc = DipoleConfig::new(Vector3::new(l(0.2), l(0.2), l(0.2)), l(1e-6))?;
    let mekf = MekfConfig::new(mekf::MekfParams {
        dt_s: dt,
        arw_rad_sqrt_s: l(4.4e-5),
        rrw_rad_s_sqrt_s: l(1e-6),
        p0_att_rad: l(0.5),
        p0_bias_rad_s: l(0.01),
        gate_nis: l(13.8),
        max_cov_trace: l(10.0),
        max_bias_rad_s: l(0.05),
        gyro_range_rad_s: l(5.0),
        max_consecutive_rejections: 5,
    })?;
    let orbit_rate = l(1.1e-3);
    let gain = bdot::avanzini_giulietti_gain(orbit_rate, l(1.0), l(0.005))?;
    let bdot_cfg =
        bdot::BdotConfig::new(gain, alloc, bdot::DifferentiatorConfig::new(dt, l(1.0), 3)?)?;
    let spin =
        SafeSunSpinConfig::new(j, safe_sun_spin::Axis::Z, l(0.035), l(5e-3), l(2e-3), alloc)?;
    let modes = ModeConfig::new(&ModeParams {
        dt_s: dt,
        exit_rate_rad_s: l(0.0175),
        enter_rate_rad_s: l(0.05),
        calm_s: l(60.0),
        tumble_s: l(30.0),
        acquire_angle_rad: l(0.35),
        lost_angle_rad: l(0.6),
        acquire_s: l(60.0),
        fault_s: l(5.0),
        recover_s: l(600.0),
    })?
    .with_pointing_axis(Vector3::z())?;
    let inertia = nalgebra::Matrix3::from_diagonal(&j);
    let gains = quaternion_feedback::PdGains::design(
        &j,
        &Vector3::repeat(l(0.05)),
        &Vector3::repeat(l(0.9)),
    )?;
    let tracking =
        TrackingConfig::new(inertia, gains, Vector3::new(l(1e-5), l(1e-5), l(1e-5)), dt)?;
    Ok(FswParams {
        dt_s: dt,
        mekf,
        triad: TriadConfig::new(l(0.1), l(1e-12))?,
        mag_sigma_rad: l(0.01),
        sun_sigma_rad: l(0.02),
        modes,
        bdot: bdot_cfg,
        spin,
        sun_pointing_law: SunPointingLaw::Spin,
        seed_b: None,
        tracking,
        dipole: alloc,
        replan: None,
        igrf_degree: 10,
        igrf_period_steps: 10,
        // 2 A·m² per A rods (0.1 A at the 0.2 A·m² limit): a 5 mA floor, 10 % gain tolerance, 1 s.
        rod_monitor: Some(RodMonitorConfig::new(
            Vector3::new(l(2.0), l(2.0), l(2.0)),
            l(5e-3),
            l(0.1),
            10,
        )?),
        // 2 µT + 10 % of |B| (noise, IGRF degree 10, calibration scale), 3 s; frozen for 5 s.
        mag_monitor: Some(MagMonitorConfig::new(l(2e-6), l(0.1), 30, 50)?),
        // Witness low-passed at 0.05 (2 s), 0.06 rad/s + 25 %, 5 s; frozen for 5 s.
        gyro_monitor: Some(GyroMonitorConfig::new(
            dt,
            l(1e-6),
            l(0.05),
            l(0.06),
            l(0.25),
            50,
            50,
        )?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::phi;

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
