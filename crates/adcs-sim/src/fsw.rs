//! Flight-software harness: the seam between the closed loop and whatever flies in it.
//!
//! The loop hands a [`FlightSoftware`] one [`FlightIn`] per flight cycle (the cycle's sensor samples in
//! `f64` SI units) and takes back one [`FlightOut`] (the command and what the flight software reports).
//! [`BuiltinFsw`] is the `adcs-core` flight cycle in `f32` or `f64`: the scenario becomes the flight
//! parameter table ([`param_table`], through the core's [`adcs_core::fsw_spec`] mapping) and from it the
//! flight configuration ([`fsw_params`]); each cycle runs exactly what the on-board task runs
//! (coarse-sun-sensor processing by [`adcs_core::estimation::css`], then [`adcs_core::app::step`]).
//! Any other implementation (a user's law, a processor-in-the-loop firmware) plugs into
//! [`crate::run::run_with`] through the same trait; [`WithLaw`] (in `fsw_law.rs`) keeps the built-in
//! cycle's estimator, modes and FDIR and replaces only its law by a user [`ControlLaw`].
//!
//! Everything an implementation outside this crate needs is re-exported here: the mode ([`Mode`]), the
//! monitor verdicts ([`MagFault`], [`GyroFault`]), the flight epoch ([`Epoch`]) and, at the crate root,
//! `nalgebra` (`adcs_sim::nalgebra`), so its vector types are the ones the loop uses.
//!
//! ```
//! use adcs_sim::fsw::{FlightIn, FlightOut, FlightSoftware, FswError};
//! use adcs_sim::nalgebra::Vector3;
//!
//! /// Holds the rods at zero: the spacecraft tumbles freely.
//! struct Passive;
//!
//! impl FlightSoftware for Passive {
//!     fn name(&self) -> &str {
//!         "passive"
//!     }
//!     fn step(&mut self, input: &FlightIn<'_>) -> Result<FlightOut, FswError> {
//!         if !input.mag_b_t.iter().all(|x| x.is_finite()) {
//!             return Err(FswError::new("no magnetometer sample"));
//!         }
//!         Ok(FlightOut::command(Vector3::zeros(), Vector3::zeros()))
//!     }
//! }
//!
//! let sc = adcs_sim::scenario::Scenario::load(&adcs_sim::scenario::Source::from_path(
//!     concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/detumble-3u.toml").as_ref(),
//! ).unwrap()).unwrap();
//! let opts = adcs_sim::run::RunOptions { duration_s: Some(2.0), ..Default::default() };
//! let r = adcs_sim::run::run_with(&sc, &opts, &mut Passive).unwrap();
//! // 2 s at the scenario's 10 Hz flight rate: 20 cycles flown.
//! assert_eq!(r.summary.simulated_s, 2.0);
//! ```

use crate::run::{RunError, cfg_err};
use crate::scenario::{BodyAxis, FlightScalar, InitialMode, Scenario, SunPointingLawSpec};
use adcs_core::Real;
use adcs_core::app::{self, FswConfig, FswInput, FswParams, FswState};
use adcs_core::control::{safe_sun_spin::Axis, sun_pointing_seed_b::SeedBLaw};
use adcs_core::estimation::css::{self, CSS_MAX_SENSORS, CssConfig};
use adcs_core::fsw_spec::{
    self, FswPart, FswSpec, FswSpecError, ReorientationSpec, SunPointingSpec,
};
use adcs_core::guidance::replan::ReplanVariant;
use adcs_core::models::time::Epoch as CoreEpoch;
use adcs_core::modes::ModeCommand;
use adcs_core::params::ParamTable;
use nalgebra::{UnitQuaternion, Vector3};

pub use crate::fsw_law::{ControlLaw, LawCommand, WithLaw};
pub use adcs_core::estimation::gyro_monitor::GyroFault;
pub use adcs_core::estimation::mag_monitor::MagFault;
pub use adcs_core::models::time::Epoch;
pub use adcs_core::modes::Mode;

/// The flight specification of a scenario (its spacecraft, sensors, actuators and `[fsw]` choices) for
/// an orbit of mean motion `orbit_rate_rad_s`. The scenario validated every string it maps.
pub fn fsw_spec(sc: &Scenario, orbit_rate_rad_s: f64) -> FswSpec {
    let f = &sc.fsw;
    let s = &sc.sensors;
    let a = &sc.actuators;
    let sun_pointing = match f.sun_pointing_law {
        SunPointingLawSpec::SeedB9 => SunPointingSpec::SeedB {
            law: SeedBLaw::Law9,
            xi_per_s: f.xi_per_s,
        },
        SunPointingLawSpec::SeedB10 => SunPointingSpec::SeedB {
            law: SeedBLaw::Law10,
            xi_per_s: f.xi_per_s,
        },
        SunPointingLawSpec::Spin => SunPointingSpec::Spin,
    };
    FswSpec {
        rate_hz: f.rate_hz,
        inertia_kgm2: sc.spacecraft.inertia_kgm2,
        orbit_rate_rad_s,
        orbit_inclination_rad: sc.orbit.inclination_deg.to_radians(),
        max_dipole_am2: a.max_dipole_am2,
        rod_am2_per_a: a.rod_am2_per_a,
        torque_limit_nm: a.torque_limit_nm,
        gyro_arw_rad_sqrt_s: s.gyro_arw_rad_sqrt_s,
        gyro_rrw_rad_s_sqrt_s: s.gyro_rrw_rad_s_sqrt_s,
        gyro_bias_rad_s: s.gyro_bias_rad_s,
        mag_noise_t: s.mag_noise_t,
        mag_bias_t: s.mag_bias_t,
        css_noise: s.css_noise,
        bdot_gain_nms: (f.bdot_gain_nms > 0.0).then_some(f.bdot_gain_nms),
        spin_axis: match f.spin_axis {
            BodyAxis::X => Axis::X,
            BodyAxis::Y => Axis::Y,
            BodyAxis::Z => Axis::Z,
        },
        spin_rate_rad_s: f.spin_rate_deg_s.to_radians(),
        sun_pointing,
        detumble_exit_rad_s: f.detumble_exit_deg_s.to_radians(),
        detumble_calm_s: f.detumble_calm_s,
        igrf_degree: f.igrf_degree,
        reorientation: f.target_q_ob_wxyz.map(|q| ReorientationSpec {
            target_q_ob_wxyz: q,
            variant: if f.replan_variant == 1 {
                ReplanVariant::AbsoluteTime
            } else {
                ReplanVariant::LocalTime
            },
            n_skv: f.n_skv,
            manoeuvre_s: f.manoeuvre_s,
            handover_s: f.handover_s,
        }),
        rod_monitor: f.rod_monitor,
        gyro_monitor: f.gyro_monitor,
        mag_monitor: f.mag_monitor,
    }
}

/// The scenario fields behind a part of the flight configuration (the context of its error).
fn scenario_context(part: FswPart) -> &'static str {
    match part {
        FswPart::Dipole => "actuators.max_dipole_am2",
        FswPart::Mekf => "MEKF from sensors.gyro_*",
        FswPart::BdotGain => "B-dot gain",
        FswPart::BdotFilter => "B-dot filter",
        FswPart::Bdot => "B-dot",
        FswPart::Spin => "Sun spin (fsw.spin_*)",
        FswPart::SeedB => "seed B law (fsw.xi_per_s, spacecraft.inertia_kgm2)",
        FswPart::Modes => "mode manager (fsw.detumble_*)",
        FswPart::TrackingGains => "tracking gains",
        FswPart::Tracking => "tracking",
        FswPart::Target => "fsw.target_q_ob_wxyz",
        FswPart::HoldGains => "terminal hold gains",
        FswPart::Hold => "terminal hold",
        FswPart::InverseDynamics => "inverse dynamics",
        FswPart::Replan => "re-planning (fsw.manoeuvre_s, n_skv, handover_s)",
        FswPart::Triad => "TRIAD",
        FswPart::RodMonitor => "fsw.rod_monitor",
        FswPart::GyroMonitor => "fsw.gyro_monitor",
        FswPart::MagMonitor => "fsw.mag_monitor",
        FswPart::Css => "coarse sun sensors",
        FswPart::Table => "flight parameter table (fsw.rate_hz, fsw.igrf_degree)",
    }
}

fn spec_err(e: FswSpecError) -> RunError {
    RunError::Config {
        context: scenario_context(e.part),
        source: e.source,
    }
}

/// The flight parameter table of a scenario (the core's [`adcs_core::fsw_spec::param_table`] of
/// [`fsw_spec()`]): what the flight cycle is configured from.
pub fn param_table(sc: &Scenario, orbit_rate_rad_s: f64) -> Result<ParamTable, RunError> {
    fsw_spec::param_table(&fsw_spec(sc, orbit_rate_rad_s)).map_err(spec_err)
}

/// Flight-software parameters from a scenario, in the flight scalar `T` (the sub-configurations of
/// [`param_table`]'s table, [`adcs_core::fsw_spec::fsw_params`]).
pub fn fsw_params<T: Real>(sc: &Scenario, orbit_rate_rad_s: f64) -> Result<FswParams<T>, RunError> {
    fsw_spec::fsw_params(&fsw_spec(sc, orbit_rate_rad_s)).map_err(spec_err)
}

/// The `adcs-core` flight cycle in its scalar.
enum Flight<T: Real> {
    Cycle {
        cfg: FswConfig<T>,
        st: FswState<T>,
        css: CssConfig<T>,
        css_dead_zone_sigma_rad: T,
    },
}

/// One cycle's flight output in `f64`: the command the actuators get and what the flight software
/// reports (logged, summarised and kept in the series).
#[derive(Debug, Clone, Copy)]
pub struct FlightOut {
    /// Magnetorquer dipole command, body frame, A·m² (the rods clamp it to their limits).
    pub dipole_b_am2: Vector3<f64>,
    /// Torque demand of the law, body frame, N·m (logged; the rods realise only `dipole_b_am2`).
    pub torque_b_nm: Vector3<f64>,
    /// Flight mode.
    pub mode: Mode,
    /// The mode manager's packed status word ([`adcs_core::modes::ModeStatus::word`]).
    pub mode_word: u32,
    /// The law's status bits.
    pub law_status: u32,
    /// Rods the flight software declared failed (x, y, z).
    pub rods_failed: [bool; 3],
    /// Magnetometer monitor verdict.
    pub mag_fault: MagFault,
    /// Gyro monitor verdict.
    pub gyro_fault: GyroFault,
    /// Estimated attitude, body → inertial.
    pub q_est: UnitQuaternion<f64>,
    /// Estimated body rate, body frame, rad/s.
    pub omega_est: Vector3<f64>,
    /// Estimated gyro bias, body frame, rad/s.
    pub bias_est: Vector3<f64>,
    /// One-sigma attitude uncertainty per body axis, rad.
    pub sigma_att: Vector3<f64>,
    /// Whether `q_est` is an attitude estimate (false before the first fix: no knowledge error logged).
    pub attitude_valid: bool,
    /// The Sun direction the flight software measured, body frame, unit (None: not seen).
    pub sun_b_meas: Option<Vector3<f64>>,
}

impl FlightOut {
    /// A command only: the dipole and torque demand, with no estimate (`attitude_valid` false,
    /// identity attitude, zero rate and bias), mode [`Mode::Detumble`], no status bits and no declared
    /// failure. What a flight software that has nothing else to report returns.
    pub fn command(dipole_b_am2: Vector3<f64>, torque_b_nm: Vector3<f64>) -> Self {
        Self {
            dipole_b_am2,
            torque_b_nm,
            mode: Mode::Detumble,
            mode_word: 0,
            law_status: 0,
            rods_failed: [false; 3],
            mag_fault: MagFault::default(),
            gyro_fault: GyroFault::default(),
            q_est: UnitQuaternion::identity(),
            omega_est: Vector3::zeros(),
            bias_est: Vector3::zeros(),
            sigma_att: Vector3::zeros(),
            attitude_valid: false,
            sun_b_meas: None,
        }
    }
}

/// One cycle's sensor samples (and, with perfect knowledge, the truth) in `f64`, as the flight
/// software is given them at the cycle start.
#[derive(Debug, Clone, Copy)]
pub struct FlightIn<'a> {
    /// Cycle start, s since the run's start (simulated time).
    pub t_s: f64,
    /// Cycle start (the on-board clock).
    pub epoch: CoreEpoch,
    /// Magnetometer sample, body frame, T.
    pub mag_b_t: Vector3<f64>,
    /// Gyro sample (mean rate over the previous cycle), body frame, rad/s.
    pub gyro_b: Vector3<f64>,
    /// Coarse-sun-sensor photocurrents, one per sensor of `sensors.css_*`, normalised (1 = full Sun
    /// on the face normal).
    pub css_currents: &'a [f64],
    /// GNSS position, inertial, m.
    pub r_i: Vector3<f64>,
    /// GNSS velocity, inertial, m/s.
    pub v_i: Vector3<f64>,
    /// Perfect knowledge (`fsw.knowledge = "perfect"`): true attitude (body → inertial) and body rate.
    pub truth: Option<(UnitQuaternion<f64>, Vector3<f64>)>,
    /// Rods the failure injection reports failed to the flight software (x, y, z).
    pub rods_failed: [bool; 3],
    /// Rod currents sensed over the previous cycle, A (None: no current sense).
    pub rod_current_a: Option<Vector3<f64>>,
    /// Perfect knowledge: the true Sun direction in body axes while lit, given to the laws instead of
    /// the coarse sun sensors' fit (whose 85° fields of view leave a ±5° dead zone around each face
    /// normal: seed B's laws (9)/(10) act on exactly those small components).
    pub sun_true_b: Option<Vector3<f64>>,
}

/// Why a flight software could not answer a cycle; ends the run (the log is finished first).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct FswError {
    /// What went wrong, for the user (a Python traceback, a firmware's last frames).
    pub message: String,
}

impl FswError {
    /// An error with this message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

/// A command the loop can apply: a finite dipole and torque demand (the built-in cycle's always are; a
/// user's may not be), else the error naming the field and what was expected. `user`: the actuators of
/// a user flight software's scenario, whose torque demand must be zero without a torque actuator
/// (the built-in laws report a torque demand they do not expect applied).
pub(crate) fn check_command(
    out: &FlightOut,
    user: Option<&crate::scenario::ActuatorsSpec>,
) -> Result<(), FswError> {
    let bad = |name: &str, v: &Vector3<f64>, unit: &str| {
        FswError::new(format!(
            "returned {name} = [{}, {}, {}]: expected three finite numbers, {unit}",
            v.x, v.y, v.z
        ))
    };
    if !out.dipole_b_am2.iter().all(|x| x.is_finite()) {
        return Err(bad("dipole_b_am2", &out.dipole_b_am2, "body frame, A·m²"));
    }
    if !out.torque_b_nm.iter().all(|x| x.is_finite()) {
        return Err(bad("torque_b_nm", &out.torque_b_nm, "body frame, N·m"));
    }
    if let Some(act) = user
        && act.torque_limit_nm.is_none()
        && out.torque_b_nm != Vector3::zeros()
    {
        let t = &out.torque_b_nm;
        return Err(FswError::new(format!(
            "returned torque_b_nm = [{}, {}, {}] N·m with no torque actuator in the scenario \
             (actuators.torque_limit_nm is not set), so it cannot be applied; allowed: zero, or set \
             actuators.torque_limit_nm",
            t.x, t.y, t.z
        )));
    }
    Ok(())
}

/// A flight software the closed loop can fly: called once per flight cycle, at `fsw.rate_hz`, in
/// simulated time (no wall-clock coupling).
///
/// The loop calls [`FlightSoftware::step`] with the cycle's samples and applies the returned dipole
/// over the cycle; an error ends the run with [`crate::run::RunError::Fsw`] after the log is finished.
pub trait FlightSoftware {
    /// A short name for the summary and errors (e.g. `"adcs-core f32"`).
    fn name(&self) -> &str;
    /// One flight cycle.
    fn step(&mut self, input: &FlightIn<'_>) -> Result<FlightOut, FswError>;
    /// What the last cycle cost on the target, for a flight software that runs on one (the
    /// processor-in-the-loop firmware, [`crate::pil`]); `None` (the default) on the host.
    fn target_cost(&self) -> Option<TargetCost> {
        None
    }
    /// Whether [`FlightOut::torque_b_nm`] is a law's torque demand reported for the log, applied only
    /// when the scenario has a torque actuator (`true`: the built-in cycle and its firmware build,
    /// whose laws report the torque they ask the rods for), or a command the loop must apply (`false`,
    /// the default: a torque other than zero without `actuators.torque_limit_nm` ends the run).
    fn torque_is_demand(&self) -> bool {
        false
    }
}

/// One cycle's cost on the target processor, as the firmware measured it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TargetCost {
    /// Instructions of the cycle (QEMU `-icount`: SysTick ticks × 40).
    pub instructions: u32,
    /// Stack high-water mark of the flight loop (since the boot configuration), bytes (painted stack).
    pub stack_hwm_bytes: u32,
}

impl<T: Real> Flight<T> {
    fn new(sc: &Scenario, orbit_rate: f64) -> Result<Self, RunError> {
        let spec = fsw_spec(sc, orbit_rate);
        let cfg = FswConfig::new(fsw_spec::fsw_params::<T>(&spec).map_err(spec_err)?)
            .map_err(cfg_err("flight cycle"))?;
        let css = fsw_spec::css_setup::<T>(&spec).map_err(spec_err)?;
        // The scenario validated `fsw.initial_mode`; DETUMBLE is the state after separation.
        let st = match sc.fsw.initial_mode {
            InitialMode::SunPointing => FswState::starting_in(Mode::SunPointing),
            InitialMode::TargetTracking => FswState::starting_in(Mode::TargetTracking),
            InitialMode::Detumble => FswState::default(),
        };
        Ok(Flight::Cycle {
            cfg,
            st,
            css: css.config,
            css_dead_zone_sigma_rad: css.dead_zone_sigma_rad,
        })
    }

    fn record_flown_dipole(&mut self, d: &Vector3<f64>) {
        let Flight::Cycle { st, .. } = self;
        st.record_flown_dipole(&d.cast::<T>());
    }

    fn step(&mut self, i: &FlightIn<'_>) -> FlightOut {
        let Flight::Cycle {
            cfg,
            st,
            css,
            css_dead_zone_sigma_rad,
        } = self;
        let c = |v: &Vector3<f64>| v.cast::<T>();
        let mut currents = [T::zero(); CSS_MAX_SENSORS];
        for (slot, x) in currents.iter_mut().zip(i.css_currents) {
            *slot = T::lit(*x);
        }
        let css_out = css::step(css, &currents);
        let (sun_b, sun_sigma_rad) = match i.sun_true_b {
            Some(s) => (Some(c(&s)), None),
            // A fit with fewer than three independent faces lit only bounds the unobserved components
            // by the lit threshold: tell the estimator (see `fsw_spec::css_dead_zone_sigma_rad`).
            None => (
                css_out.sun_b,
                css_out
                    .status
                    .underdetermined
                    .then_some(*css_dead_zone_sigma_rad),
            ),
        };
        let input = FswInput {
            epoch: i.epoch,
            mag_b_t: Some(c(&i.mag_b_t)),
            gyro_b_rad_s: Some(c(&i.gyro_b)),
            sun_b,
            sun_sigma_rad,
            r_i_m: Some(c(&i.r_i)),
            v_i_m_s: Some(c(&i.v_i)),
            command: ModeCommand::None,
            target_q_ir: None,
            truth: i.truth.map(|(q, w)| (q.cast::<T>(), c(&w))),
            rods_failed: i.rods_failed,
            rod_current_a: i.rod_current_a.map(|c| c.cast::<T>()),
            telecommand: app::telecommand::TcInput::None,
            // The simulated cycle always runs on time.
            elapsed_s: None,
        };
        let out = app::step(cfg, st, &input);
        let k = &out.knowledge;
        FlightOut {
            dipole_b_am2: out.dipole_b_am2.map(|x| x.to_f64()),
            torque_b_nm: out.torque_demand_b_nm.map(|x| x.to_f64()),
            mode: out.mode.mode,
            mode_word: out.mode.word(),
            law_status: out.law_status.bits(),
            rods_failed: out.rods_failed,
            mag_fault: out.mag_fault,
            gyro_fault: out.gyro_fault,
            q_est: UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
                k.q_ib.w.to_f64(),
                k.q_ib.i.to_f64(),
                k.q_ib.j.to_f64(),
                k.q_ib.k.to_f64(),
            )),
            omega_est: k.omega_ib_b.map(|x| x.to_f64()),
            bias_est: k.bias_b.map(|x| x.to_f64()),
            sigma_att: k.sigma_att_rad.map(|x| x.to_f64()),
            attitude_valid: k.attitude_valid,
            sun_b_meas: sun_b.map(|s| s.map(|x| x.to_f64())),
        }
    }
}

/// The `adcs-core` flight cycle in the scenario's scalar (`fsw.scalar`: `"f64"`, else `f32`),
/// configured from the scenario: the flight software of every shipped scenario.
pub struct BuiltinFsw {
    flight: BuiltinScalar,
    /// The rods' limits (`actuators.max_dipole_am2`), A·m².
    max_dipole_b_am2: Vector3<f64>,
}

enum BuiltinScalar {
    F32(Box<Flight<f32>>),
    F64(Box<Flight<f64>>),
}

impl BuiltinFsw {
    /// The flight cycle configured from the scenario, for an orbit of mean motion `orbit_rate_rad_s`
    /// (rad/s; [`crate::initial::Initial::from_scenario`] gives the scenario's as `n_orb`).
    pub fn new(sc: &Scenario, orbit_rate_rad_s: f64) -> Result<Self, RunError> {
        let flight = match sc.fsw.scalar {
            FlightScalar::F64 => {
                BuiltinScalar::F64(Box::new(Flight::<f64>::new(sc, orbit_rate_rad_s)?))
            }
            FlightScalar::F32 => {
                BuiltinScalar::F32(Box::new(Flight::<f32>::new(sc, orbit_rate_rad_s)?))
            }
        };
        let m = sc.actuators.max_dipole_am2;
        Ok(Self {
            flight,
            max_dipole_b_am2: Vector3::new(m[0], m[1], m[2]),
        })
    }

    /// The rods' per-axis limits, A·m².
    pub fn max_dipole_b_am2(&self) -> Vector3<f64> {
        self.max_dipole_b_am2
    }

    /// Tells the cycle that this cycle's rods were driven at `dipole_b_am2` instead of its law's command
    /// (mixed use: [`WithLaw`]), for its rod monitor.
    pub(crate) fn record_flown_dipole(&mut self, dipole_b_am2: &Vector3<f64>) {
        match &mut self.flight {
            BuiltinScalar::F32(f) => f.record_flown_dipole(dipole_b_am2),
            BuiltinScalar::F64(f) => f.record_flown_dipole(dipole_b_am2),
        }
    }
}

impl FlightSoftware for BuiltinFsw {
    fn name(&self) -> &str {
        match self.flight {
            BuiltinScalar::F32(_) => "adcs-core f32",
            BuiltinScalar::F64(_) => "adcs-core f64",
        }
    }

    /// The built-in laws report the torque they ask the rods for (applied only by a torque actuator).
    fn torque_is_demand(&self) -> bool {
        true
    }

    fn step(&mut self, i: &FlightIn<'_>) -> Result<FlightOut, FswError> {
        Ok(match &mut self.flight {
            BuiltinScalar::F32(f) => f.step(i),
            BuiltinScalar::F64(f) => f.step(i),
        })
    }
}

/// The body axis whose angle to the Sun the summary reports (see [`fsw_spec::pointing_axis_b`]).
pub(crate) fn pointing_axis_b(sc: &Scenario) -> Vector3<f64> {
    fsw_spec::pointing_axis_b(&fsw_spec(sc, 0.0))
}
