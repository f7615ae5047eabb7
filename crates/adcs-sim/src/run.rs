//! The closed loop: one run of a scenario, tick by tick, to its summary, series and MCAP log.
//!
//! [`run`] sets up the initial conditions ([`crate::initial`]), the truth environment
//! ([`crate::truth`]), the sensors and rods, the flight software ([`crate::fsw`]), the failures to inject
//! ([`crate::failures`]), the log (`log::channels`) and the statistics ([`crate::summary`]),
//! then once per flight-software tick (`1 / fsw.rate_hz`):
//!
//! 1. samples the truth environment at the tick start;
//! 2. measures: magnetometer (sampled in the rods-off window), gyro (mean rate of the previous tick), six
//!    coarse sun sensors on the body faces, GNSS position and velocity;
//! 3. steps the flight cycle in `f32` or `f64`, exactly as the on-board task runs it;
//! 4. records the tick in the statistics, the log and the series;
//! 5. drives the magnetorquers (a rods-off window plus the driven segment, zero-order hold) and
//!    integrates the truth state with RK4 over each segment (steps of at most [`TRUTH_STEP_S`], shorter
//!    for a fast tumble: [`truth_step_s`]);
//! 6. checks the run's health ([`crate::guard`]): a re-entry (checked at each field refresh) or a
//!    runaway integration ends the run with [`RunError::Health`].
//!
//! The truth stays f64 whatever the flight scalar is. A stop flag ([`RunOptions::stop`]) ends the run
//! after the current tick; the log is finished on every path and the summary covers the ticks that ran.

use crate::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers, Schedule};
use crate::dynamics::{self, Inputs};
use crate::failures::Failures;
use crate::fsw::{self, BuiltinFsw, FlightIn, FlightOut, FlightSoftware, FswError};
use crate::guard::{HealthError, RunGuard};
use crate::initial::Initial;
use crate::log::LogError;
use crate::log::channels::{LogRecord, RunLog};
use crate::scenario::{FswKind, GravityModel, Knowledge, Scenario, ScenarioError};
use crate::sensors::suite::{SensorSamples, SensorSuite, SensorTruth};
use crate::time::Epoch as SimEpoch;
use crate::truth::TruthEnvironment;
use adcs_core::ConfigError;
use adcs_core::Real;
use adcs_core::models::time::Epoch as CoreEpoch;
use adcs_core::modes::Mode;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

pub use crate::fsw::fsw_params;

pub use crate::initial::initial_orbit;
pub use crate::summary::{DETUMBLED_HOLD_S, FLIGHT_TIMING_EVERY, Summary};
use crate::summary::{RunEnd, SummaryAccumulator, Tick, thread_cpu_s};
pub use crate::truth::FIELD_PERIOD_S;

/// Options of a run (command-line overrides).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// MCAP output path; `None` for no log.
    pub out: Option<PathBuf>,
    /// Override of `duration_s`.
    pub duration_s: Option<f64>,
    /// Override of `seed`.
    pub seed: Option<u64>,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
    /// Set to stop the run early (Ctrl-C); the log is finished and the summary covers what ran.
    pub stop: Option<Arc<AtomicBool>>,
    /// Keep the time series in memory (for Python and tests).
    pub keep_series: bool,
}

/// Errors of a run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario is inconsistent with a model's constraints.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A model rejected a derived parameter.
    #[error("{context}: {source}")]
    Config {
        /// Which model.
        context: &'static str,
        /// The model's message.
        source: ConfigError,
    },
    /// The log failed.
    #[error(transparent)]
    Log(#[from] LogError),
    /// A run-health check ended the run (re-entry, runaway): see [`crate::guard`].
    #[error(transparent)]
    Health(#[from] HealthError),
    /// The flight software could not answer a cycle.
    #[error("flight software `{name}` failed at t = {t_s} s: {source}")]
    Fsw {
        /// The flight software's [`FlightSoftware::name`].
        name: String,
        /// Cycle start, s.
        t_s: f64,
        /// Its error.
        source: FswError,
    },
    /// The truth integration produced a non-finite state.
    #[error("truth integration diverged at t = {t_s} s")]
    Diverged {
        /// Time, s.
        t_s: f64,
    },
}

pub(crate) fn cfg_err(context: &'static str) -> impl Fn(ConfigError) -> RunError {
    move |source| RunError::Config { context, source }
}

/// Time series at the log rate (kept when [`RunOptions::keep_series`]).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Series {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// True attitude, wxyz.
    pub q_ib: Vec<[f64; 4]>,
    /// True body rate, rad/s.
    pub omega_ib_b: Vec<[f64; 3]>,
    /// Estimated attitude, wxyz.
    pub q_est_ib: Vec<[f64; 4]>,
    /// Dipole command, A·m².
    pub dipole_b_am2: Vec<[f64; 3]>,
    /// Mode (`Mode as u8`).
    pub mode: Vec<u8>,
    /// Angle between the pointing axis and the Sun, deg.
    pub sun_angle_deg: Vec<f64>,
    /// Sunlit fraction.
    pub sunlit: Vec<f64>,
    /// True attitude relative to seed B's CZ frame (body → CZ), wxyz.
    pub q_zb: Vec<[f64; 4]>,
    /// True attitude relative to the Greenwich (Earth-fixed) frame (body → Greenwich), wxyz.
    pub q_gb: Vec<[f64; 4]>,
    /// Sun direction in the Greenwich frame.
    pub sun_g: Vec<[f64; 3]>,
    /// The body axis the Sun angle is measured from (`sun_angle_deg`), body frame, unit.
    pub pointing_axis_b: [f64; 3],
    /// True position, inertial, m.
    pub r_i_m: Vec<[f64; 3]>,
    /// True velocity, inertial, m/s.
    pub v_i_m_s: Vec<[f64; 3]>,
    /// True geomagnetic field, inertial frame, T.
    pub b_i_t: Vec<[f64; 3]>,
    /// True geomagnetic field, body frame, T.
    pub b_b_t: Vec<[f64; 3]>,
    /// True Sun direction, inertial frame, unit.
    pub sun_i: Vec<[f64; 3]>,
    /// Magnetometer sample the flight software read, body frame, T.
    pub mag_b_t: Vec<[f64; 3]>,
    /// Gyro sample the flight software read, body frame, rad/s.
    pub gyro_b_rad_s: Vec<[f64; 3]>,
    /// Measured Sun direction (coarse sun sensors), body frame; NaN when the flight software has none.
    pub sun_meas_b: Vec<[f64; 3]>,
    /// Coil currents sensed over the previous tick's drive, A; NaN without rods.
    pub rod_current_a: Vec<[f64; 3]>,
    /// Torque commanded by the flight software, body frame, N·m.
    pub torque_cmd_b_nm: Vec<[f64; 3]>,
    /// Torque the torque actuator applied (the command saturated to `actuators.torque_limit_nm`; zero
    /// without one), body frame, N·m.
    pub torque_applied_b_nm: Vec<[f64; 3]>,
    /// Dipole the coils carried over the tick after the magnetometer window (after enable, failures
    /// and saturation), body frame, A·m².
    pub dipole_applied_b_am2: Vec<[f64; 3]>,
    /// Magnetic torque of the applied dipole in the true field at the tick start (m × B), body, N·m.
    pub torque_mag_b_nm: Vec<[f64; 3]>,
    /// Estimated body rate, rad/s.
    pub omega_est_b_rad_s: Vec<[f64; 3]>,
    /// Estimated gyro bias, body frame, rad/s.
    pub bias_est_b_rad_s: Vec<[f64; 3]>,
    /// One-sigma attitude uncertainty of the estimator (square root of its covariance diagonal), deg.
    pub sigma_att_deg: Vec<[f64; 3]>,
    /// Whether the flight software held a valid attitude estimate.
    pub attitude_valid: Vec<bool>,
    /// Knowledge error Φ(q_est, q_true), deg; NaN without a valid estimate or with perfect knowledge.
    pub knowledge_error_deg: Vec<f64>,
    /// Rods the flight cycle treated as failed.
    pub rods_failed: Vec<[bool; 3]>,
}

/// What a run returns.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Summary.
    pub summary: Summary,
    /// Series (empty unless asked for).
    pub series: Series,
    /// The MCAP written, if any.
    pub mcap: Option<PathBuf>,
}

// ---------------------------------------------------------------------------------------------------

/// The truth integrator's longest RK4 step, s.
pub const TRUTH_STEP_S: f64 = 0.1;
/// The most the body may turn in one truth RK4 step, rad: faster tumbles get shorter steps. RK4's
/// local error in the attitude grows as (|ω| h)⁵; at 0.1 rad per step it is about 1e-7 of the step's
/// turn, so a tumble at the fastest rate a scenario accepts keeps its kinetic energy over the run,
/// while every rate below 0.1 rad / [`TRUTH_STEP_S`] = 57°/s keeps the 0.1 s step.
pub const MAX_TURN_PER_STEP_RAD: f64 = 0.1;

/// The truth RK4 step for a body turning at `omega_b_rad_s`: [`TRUTH_STEP_S`], or shorter so that one
/// step turns the body by at most [`MAX_TURN_PER_STEP_RAD`] (a non-finite rate keeps the long step; the
/// integrator reports the divergence).
pub fn truth_step_s(omega_b_rad_s: &Vector3<f64>) -> f64 {
    let w = omega_b_rad_s.norm();
    if w * TRUTH_STEP_S > MAX_TURN_PER_STEP_RAD {
        MAX_TURN_PER_STEP_RAD / w
    } else {
        TRUTH_STEP_S
    }
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn arr3<T: Real>(v: &Vector3<T>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

fn wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// Runs a scenario end to end: sets the loop up, flies it tick by tick, finishes the log and the
/// summary (on every path: an error mid-run still leaves a finished log of the ticks that ran).
pub fn run(sc: &Scenario, opts: &RunOptions) -> Result<RunResult, RunError> {
    let wall0 = std::time::Instant::now();
    let cpu0 = thread_cpu_s();
    let mut flight: Box<dyn FlightSoftware> = match sc.fsw.kind {
        FswKind::Builtin if sc.fsw.target == crate::scenario::FswTarget::Qemu => {
            let n_orb = Initial::from_scenario(sc)?.n_orb;
            crate::pil::flight_software(sc, &crate::pil::FswChoice::Qemu, n_orb)?
        }
        FswKind::Builtin if sc.fsw.program == crate::scenario::FswProgram::Fourier => {
            Box::new(crate::fsw_program::fourier_fsw(sc)?)
        }
        FswKind::Builtin => Box::new(BuiltinFsw::new(sc, Initial::from_scenario(sc)?.n_orb)?),
        FswKind::None => Box::new(crate::fsw_bench::NoFsw),
        FswKind::TruthBdot => Box::new(crate::fsw_bench::TruthBdot::new(sc)),
    };
    let flying = Flying {
        shown: (sc.fsw.kind != FswKind::Builtin).then(|| sc.fsw.kind.as_str().to_owned()),
    };
    fly_closed_loop(sc, opts, flight.as_mut(), flying, wall0, cpu0)
}

/// [`run`] with another flight software in the loop: `fsw` is stepped once per flight cycle in place
/// of the scenario's built-in `adcs-core` cycle; everything else (truth, sensors, failures, rods, log,
/// summary) is the scenario's. An [`FswError`] ends the run with [`RunError::Fsw`], the log finished;
/// so does a torque command other than zero in a scenario without a torque actuator
/// (`actuators.torque_limit_nm`), which could not be applied (unless the flight software reports its
/// torque as a demand only: [`FlightSoftware::torque_is_demand`]). A scenario for a user flight
/// software on ideal sensors is loaded with [`Scenario::load_for_user_fsw`].
pub fn run_with(
    sc: &Scenario,
    opts: &RunOptions,
    fsw: &mut dyn FlightSoftware,
) -> Result<RunResult, RunError> {
    let wall0 = std::time::Instant::now();
    let cpu0 = thread_cpu_s();
    fly_closed_loop(sc, opts, fsw, Flying { shown: None }, wall0, cpu0)
}

/// What flies, for the summary.
struct Flying {
    /// [`crate::summary::Summary::flight_software`].
    shown: Option<String>,
}

fn fly_closed_loop(
    sc: &Scenario,
    opts: &RunOptions,
    flight: &mut dyn FlightSoftware,
    flying: Flying,
    wall0: std::time::Instant,
    cpu0: Option<f64>,
) -> Result<RunResult, RunError> {
    let mut cl = ClosedLoop::new(sc, opts, flight, flying)?;
    let flown = cl.fly(opts);
    cl.finish(flown, wall0, cpu0)
}

/// Everything one run carries from tick to tick.
struct ClosedLoop<'a> {
    sc: &'a Scenario,
    keep_series: bool,
    /// Flight-software tick, s.
    dt: f64,
    n_ticks: u64,
    log_every: u64,
    epoch0: SimEpoch,
    core_epoch0: CoreEpoch,
    body: dynamics::Spacecraft<0>,
    x: dynamics::State<0>,
    omega0: Vector3<f64>,
    /// Mean true body rate over the previous tick (what the gyro integrates).
    omega_prev_mean: Vector3<f64>,
    truth: TruthEnvironment,
    guard: RunGuard,
    sensors: SensorSuite,
    rods: Magnetorquers,
    /// The rods' schedule of a zero command (a pure function of their configuration): the tick's
    /// schedule whenever the rods are off and no failure drives them.
    idle_schedule: Schedule,
    failures: Failures,
    flight: &'a mut dyn FlightSoftware,
    flying: Flying,
    /// Perfect knowledge (`fsw.knowledge = "perfect"`): the laws get the truth.
    perfect: bool,
    pointing_axis_b: Vector3<f64>,
    /// The rod currents the current sense reported at the end of the previous tick.
    sensed_current_a: Option<Vector3<f64>>,
    log: Option<RunLog>,
    stats: SummaryAccumulator,
    series: Series,
    progress: Option<indicatif::ProgressBar>,
    /// Ticks integrated to their end: what the summary reports as simulated.
    ticks_run: u64,
    stopped: bool,
}

/// The truth at a tick start, as the sensors, the flight software and the log see it.
struct TickTruth {
    t_s: f64,
    /// The tick start as the flight software's epoch.
    core_epoch: CoreEpoch,
    q_ib: UnitQuaternion<f64>,
    env: crate::truth::TruthSample,
    b_b_t: Vector3<f64>,
    sun_b: Vector3<f64>,
}

impl<'a> ClosedLoop<'a> {
    /// Initial conditions, truth environment, sensors, rods, flight software, failures, log and
    /// statistics of the scenario.
    fn new(
        sc: &'a Scenario,
        opts: &RunOptions,
        flight: &'a mut dyn FlightSoftware,
        flying: Flying,
    ) -> Result<Self, RunError> {
        let duration = opts.duration_s.unwrap_or(sc.duration_s);
        let seed = opts.seed.unwrap_or(sc.seed);
        let Initial {
            epoch0,
            core_epoch0,
            unix_ns,
            inertia,
            body,
            state: x,
            omega0,
            n_orb: _,
            period,
        } = Initial::from_scenario(sc)?;
        let truth = TruthEnvironment::new(sc, &epoch0, core_epoch0, &inertia)?;
        let guard = RunGuard::new(&x.r_i_m, &x.v_i_m_s, sc.orbit.gravity == GravityModel::J2)
            .with_mu(sc.orbit.mu_m3_s2, &x.r_i_m, &x.v_i_m_s);
        let dt = 1.0 / sc.fsw.rate_hz;
        let sensors = SensorSuite::new(sc, seed, dt)?;
        let rods = Magnetorquers::new(MagnetorquerConfig {
            max_dipole_am2: v3(sc.actuators.max_dipole_am2),
            steps: 0,
            drive: Drive::Linear,
            tick_s: dt,
            measurement_window_s: sc.actuators.measurement_window_s,
        })
        .map_err(cfg_err("actuators.*"))?;
        let pointing_axis_b = fsw::pointing_axis_b(sc);
        let log = match &opts.out {
            Some(p) => Some(RunLog::create(p, unix_ns, v3(sc.actuators.max_dipole_am2))?),
            None => None,
        };
        let n_ticks = (duration / dt).round() as u64;
        let progress = (opts.progress && n_ticks > 0).then(|| {
            let pb = indicatif::ProgressBar::new(n_ticks);
            pb.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {percent:>3}% sim {msg} eta {eta}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            pb
        });
        Ok(Self {
            sc,
            keep_series: opts.keep_series,
            dt,
            n_ticks,
            log_every: ((sc.fsw.rate_hz / sc.log.rate_hz).round() as u64).max(1),
            epoch0,
            core_epoch0,
            body,
            x,
            omega0,
            omega_prev_mean: omega0,
            truth,
            guard,
            sensors,
            idle_schedule: rods.schedule(&Vector3::zeros()),
            rods,
            failures: Failures::from_scenario(sc),
            flight,
            flying,
            perfect: sc.fsw.knowledge == Knowledge::Perfect,
            pointing_axis_b,
            sensed_current_a: None,
            log,
            stats: SummaryAccumulator::new(
                period,
                duration,
                (n_ticks / FLIGHT_TIMING_EVERY + 1) as usize,
            ),
            series: Series {
                pointing_axis_b: arr3(&pointing_axis_b),
                ..Series::default()
            },
            progress,
            ticks_run: 0,
            stopped: false,
        })
    }

    /// Flies every tick, or until a stop request or an error.
    fn fly(&mut self, opts: &RunOptions) -> Result<(), RunError> {
        for k in 0..self.n_ticks {
            if opts
                .stop
                .as_ref()
                .is_some_and(|s| s.load(Ordering::Relaxed))
            {
                self.stopped = true;
                break;
            }
            self.tick(k)?;
            self.ticks_run = k + 1;
            if let Some(pb) = &self.progress
                && k.is_multiple_of(1000)
            {
                pb.set_position(k);
                pb.set_message(format!("{:.0} s", k as f64 * self.dt));
            }
        }
        Ok(())
    }

    /// One flight-software tick: the truth at its start, the sensors, the flight cycle, the record
    /// (statistics, log, series), then the actuators over the tick with the truth integrated.
    fn tick(&mut self, k: u64) -> Result<(), RunError> {
        let truth = self.sample_truth(k)?;
        let samples = self.sensors.sample(
            &SensorTruth {
                t_s: truth.t_s,
                b_b_t: &truth.b_b_t,
                omega_mean_b_rad_s: &self.omega_prev_mean,
                sun_b: &truth.sun_b,
                sunlit: truth.env.sunlit,
                r_i_m: &self.x.r_i_m,
                v_i_m_s: &self.x.v_i_m_s,
            },
            &mut self.failures,
        );
        let fo = self.step_flight(k, &truth, &samples)?;
        let logged = k.is_multiple_of(self.log_every);
        self.record(logged, &truth, &samples, &fo)?;
        self.actuate_and_integrate(&truth, &fo, logged && self.keep_series)
    }

    /// The truth environment at the start of tick `k`; a field refresh also checks for re-entry.
    fn sample_truth(&mut self, k: u64) -> Result<TickTruth, RunError> {
        let t = k as f64 * self.dt;
        let epoch = self.epoch0.add_seconds(t);
        let core_epoch = self.core_epoch0.add_seconds(t);
        let q_ib = self.x.attitude();
        let env = self
            .truth
            .sample(t, &epoch, core_epoch, &self.x.r_i_m, self.keep_series);
        if env.refreshed && !self.guard.clear_of_floor(self.x.r_i_m.norm()) {
            let r_e = env
                .refreshed_r_e_m
                .unwrap_or_else(|| self.truth.ecef_m(t, &self.x.r_i_m));
            self.guard.check_altitude(t, &r_e)?;
        }
        let b_b_t = q_ib.inverse() * env.b_i_t;
        let sun_b = q_ib.inverse() * env.sun_i;
        Ok(TickTruth {
            t_s: t,
            core_epoch,
            q_ib,
            env,
            b_b_t,
            sun_b,
        })
    }

    /// One flight cycle on the tick's samples (every [`FLIGHT_TIMING_EVERY`]-th cycle timed).
    fn step_flight(
        &mut self,
        k: u64,
        truth: &TickTruth,
        samples: &SensorSamples,
    ) -> Result<FlightOut, RunError> {
        let timed = k.is_multiple_of(FLIGHT_TIMING_EVERY);
        let t_fsw = timed.then(std::time::Instant::now);
        let fo = self.flight.step(&FlightIn {
            t_s: truth.t_s,
            epoch: truth.core_epoch,
            mag_b_t: samples.mag_b_t,
            gyro_b: samples.gyro_b_rad_s,
            css_currents: self.sensors.css_currents(),
            r_i: samples.r_i_m,
            v_i: samples.v_i_m_s,
            truth: self.perfect.then_some((truth.q_ib, self.x.omega_ib_b)),
            rods_failed: self.failures.rods_reported_at(truth.t_s),
            rod_current_a: self.sensed_current_a,
            sun_true_b: (self.perfect && truth.env.sunlit > 0.0).then_some(truth.sun_b),
        });
        if let Some(t0) = t_fsw {
            self.stats.flight_cycle(t0.elapsed().as_secs_f64());
        }
        let user = (!self.flight.torque_is_demand()).then_some(&self.sc.actuators);
        let fo = fo
            .and_then(|fo| fsw::check_command(&fo, user).map(|()| fo))
            .map_err(|source| RunError::Fsw {
                name: self.flight.name().to_owned(),
                t_s: truth.t_s,
                source,
            })?;
        if let Some(cost) = self.flight.target_cost() {
            self.stats.target_cost(&cost);
            if let Some(log) = self.log.as_mut() {
                log.write_target(truth.t_s, &cost)?;
            }
        }
        Ok(fo)
    }

    /// The tick in the statistics, and at the log rate in the log and the series.
    fn record(
        &mut self,
        logging: bool,
        truth: &TickTruth,
        samples: &SensorSamples,
        fo: &FlightOut,
    ) -> Result<(), RunError> {
        let t = truth.t_s;
        let sun_angle = if logging || fo.mode == Mode::SunPointing {
            (truth.q_ib * self.pointing_axis_b)
                .dot(&truth.env.sun_i)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees()
        } else {
            f64::NAN
        };
        let knowledge_error_rad = (fo.attitude_valid && !self.perfect)
            .then(|| adcs_core::math::quat::phi(&fo.q_est, &truth.q_ib));
        self.stats.tick(&Tick {
            t_s: t,
            q_ib: truth.q_ib,
            omega_ib_b: self.x.omega_ib_b,
            r_i_m: self.x.r_i_m,
            v_i_m_s: self.x.v_i_m_s,
            sunlit: truth.env.sunlit,
            sun_angle_deg: sun_angle,
            mode: fo.mode,
            rods_failed: fo.rods_failed,
            mag_fault: fo.mag_fault,
            gyro_fault: fo.gyro_fault,
            knowledge_error_rad,
        });
        if !logging {
            return Ok(());
        }
        if let Some(log) = self.log.as_mut() {
            log.write(&LogRecord {
                t_s: t,
                q_ib: &truth.q_ib,
                omega_ib_b: &self.x.omega_ib_b,
                r_i_m: &self.x.r_i_m,
                sun_angle_deg: sun_angle,
                flight: fo,
                knowledge_error_deg: knowledge_error_rad.map_or(f64::NAN, f64::to_degrees),
                mag_b_t: &samples.mag_b_t,
                gyro_b_rad_s: &samples.gyro_b_rad_s,
                rod_current_a: self.sensed_current_a,
                b_i_t: &truth.env.b_i_t,
                b_b_t: &truth.b_b_t,
                sun_i: &truth.env.sun_i,
                sunlit: truth.env.sunlit,
                rho_kg_m3: truth.env.rho_kg_m3,
            })?;
        }
        if self.keep_series {
            self.series.record(&SeriesTick {
                t_s: t,
                truth,
                x: &self.x,
                samples,
                flight: fo,
                sun_angle_deg: sun_angle,
                knowledge_error_rad,
                rod_current_a: self.sensed_current_a,
            });
        }
        Ok(())
    }

    /// Drives the rods (a rods-off window, then the commanded dipole, zero-order hold) and any torque
    /// demand over the tick, integrating the truth segment by segment, then checks the run's health.
    /// `series`: the tick is logged in the series, which also record what was applied.
    fn actuate_and_integrate(
        &mut self,
        truth: &TickTruth,
        fo: &FlightOut,
        series: bool,
    ) -> Result<(), RunError> {
        let t = truth.t_s;
        let act = &self.sc.actuators;
        let mut command = if act.magnetorquers_enabled {
            fo.dipole_b_am2
        } else {
            Vector3::zeros()
        };
        self.failures.apply_to_rods(t, &mut command);
        let commanded;
        let schedule = if !act.magnetorquers_enabled && command == Vector3::zeros() {
            &self.idle_schedule
        } else {
            commanded = self.rods.schedule(&command);
            &commanded
        };
        // What the coils carry while driven (the last segment: after the magnetometer window).
        let driven = schedule
            .segments()
            .last()
            .map_or_else(Vector3::zeros, |s| s.dipole_b_am2);
        // No rods (a passive spacecraft), no current sense.
        self.sensed_current_a = act.magnetorquers_enabled.then(|| {
            self.sensors
                .sense_rod_currents(&(driven / act.rod_am2_per_a))
        });
        let torque_cmd = match act.torque_limit_nm {
            Some(l) => adcs_core::math::vector::saturate_box(&fo.torque_b_nm, &v3(l)),
            None => Vector3::zeros(),
        };
        if series {
            self.series.torque_applied_b_nm.push(arr3(&torque_cmd));
            self.series.dipole_applied_b_am2.push(arr3(&driven));
            self.series
                .torque_mag_b_nm
                .push(arr3(&driven.cross(&truth.b_b_t)));
        }
        let w_before = self.x.omega_ib_b;
        let mut ts = t;
        for seg in schedule.segments() {
            let i_a = seg.dipole_b_am2 / act.rod_am2_per_a;
            self.stats
                .rod_segment(&i_a, act.rod_resistance_ohm, seg.duration_s);
            let mut env = self.truth.loads();
            let u = Inputs {
                dipole_b_am2: seg.dipole_b_am2,
                torque_b_nm: torque_cmd,
                ..Inputs::default()
            };
            let h = truth_step_s(&self.x.omega_ib_b);
            ts = dynamics::integrate(&self.body, &mut env, &mut self.x, &u, ts, seg.duration_s, h)
                .ok_or(RunError::Diverged { t_s: ts })?;
        }
        self.guard.check_state(
            ts,
            &self.x.q_ib,
            &self.x.omega_ib_b,
            &self.x.r_i_m,
            &self.x.v_i_m_s,
        )?;
        self.omega_prev_mean = 0.5 * (w_before + self.x.omega_ib_b);
        Ok(())
    }

    /// Finishes the progress bar and the log (whatever `flown` says), then the summary.
    fn finish(
        self,
        flown: Result<(), RunError>,
        wall0: std::time::Instant,
        cpu0: Option<f64>,
    ) -> Result<RunResult, RunError> {
        if let Some(pb) = &self.progress {
            pb.finish_and_clear();
        }
        let mut log_messages = 0;
        let mcap = match self.log {
            Some(l) => {
                let (path, messages) = l.finish()?;
                log_messages = messages;
                Some(path)
            }
            None => None,
        };
        let diverged = flown.is_err();
        flown?;
        let sc = self.sc;
        let x = &self.x;
        let summary = self.stats.finish(RunEnd {
            scenario: sc.name.clone(),
            scalar: sc.fsw.scalar.as_str().to_owned(),
            simulated_s: self.ticks_run as f64 * self.dt,
            stopped_early: self.stopped || diverged,
            initial_omega_ib_b: self.omega0,
            final_omega_ib_b: x.omega_ib_b,
            reorientation_error_rad: sc.fsw.target_q_ob_wxyz.and_then(|q| {
                let target = adcs_core::math::quat::from_wxyz(q[0], q[1], q[2], q[3])?;
                let q_io = adcs_core::app::trajectory_frame(&x.r_i_m, &x.v_i_m_s)?;
                Some(adcs_core::math::quat::phi(
                    &target,
                    &(q_io.inverse() * x.attitude()),
                ))
            }),
            log_messages,
            wall_s: wall0.elapsed().as_secs_f64(),
            cpu_s: cpu0.and_then(|c0| Some(thread_cpu_s()? - c0)),
            flight_software: self.flying.shown,
        });
        Ok(RunResult {
            summary,
            series: self.series,
            mcap,
        })
    }
}

/// What one logged tick gives the series.
struct SeriesTick<'t> {
    t_s: f64,
    truth: &'t TickTruth,
    x: &'t dynamics::State<0>,
    samples: &'t SensorSamples,
    flight: &'t FlightOut,
    sun_angle_deg: f64,
    knowledge_error_rad: Option<f64>,
    /// The rod currents the flight cycle was given (sensed at the end of the previous tick).
    rod_current_a: Option<Vector3<f64>>,
}

impl Series {
    /// Appends one logged tick (what was applied over it is appended by the actuation step).
    fn record(&mut self, k: &SeriesTick<'_>) {
        let (truth, x, fo) = (k.truth, k.x, k.flight);
        let q_true = truth.q_ib;
        let nan3 = [f64::NAN; 3];
        self.t_s.push(k.t_s);
        self.q_ib.push(wxyz(&q_true));
        self.omega_ib_b.push(arr3(&x.omega_ib_b));
        self.q_est_ib.push(wxyz(&fo.q_est));
        self.dipole_b_am2.push(arr3(&fo.dipole_b_am2));
        self.mode.push(fo.mode as u8);
        self.sun_angle_deg.push(k.sun_angle_deg);
        self.sunlit.push(truth.env.sunlit);
        let q_zb = crate::frames::q_i_cz(&x.r_i_m, &x.v_i_m_s)
            .map_or([f64::NAN; 4], |q_iz| wxyz(&(q_iz.inverse() * q_true)));
        self.q_zb.push(q_zb);
        // Shepperd (core dcm::to_quat) is exact for a rotation and much cheaper than nalgebra's
        // iterative from_matrix.
        let rot_ei = &truth.env.rot_ei;
        let q_ei = adcs_core::math::dcm::to_quat(rot_ei)
            .unwrap_or_else(|| UnitQuaternion::from_matrix(rot_ei));
        self.q_gb.push(wxyz(&(q_ei * q_true)));
        self.sun_g.push(arr3(&(rot_ei * truth.env.sun_i)));
        self.r_i_m.push(arr3(&x.r_i_m));
        self.v_i_m_s.push(arr3(&x.v_i_m_s));
        self.b_i_t.push(arr3(&truth.env.b_i_t));
        self.b_b_t.push(arr3(&truth.b_b_t));
        self.sun_i.push(arr3(&truth.env.sun_i));
        self.mag_b_t.push(arr3(&k.samples.mag_b_t));
        self.gyro_b_rad_s.push(arr3(&k.samples.gyro_b_rad_s));
        self.sun_meas_b
            .push(fo.sun_b_meas.map_or(nan3, |s| arr3(&s)));
        self.rod_current_a
            .push(k.rod_current_a.map_or(nan3, |i| arr3(&i)));
        self.torque_cmd_b_nm.push(arr3(&fo.torque_b_nm));
        self.omega_est_b_rad_s.push(arr3(&fo.omega_est));
        self.bias_est_b_rad_s.push(arr3(&fo.bias_est));
        self.sigma_att_deg
            .push(arr3(&fo.sigma_att.map(f64::to_degrees)));
        self.attitude_valid.push(fo.attitude_valid);
        self.knowledge_error_deg
            .push(k.knowledge_error_rad.map_or(f64::NAN, f64::to_degrees));
        self.rods_failed.push(fo.rods_failed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Source;

    fn detumble_3u(duration_s: f64) -> Scenario {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/detumble-3u.toml"
        );
        let mut sc = Scenario::load(&Source::from_path(path.as_ref()).unwrap()).unwrap();
        sc.duration_s = duration_s;
        sc
    }

    #[test]
    fn a_run_stopped_before_it_starts_simulated_nothing() {
        let sc = detumble_3u(600.0);
        let opts = RunOptions {
            stop: Some(Arc::new(AtomicBool::new(true))),
            ..RunOptions::default()
        };
        let s = run(&sc, &opts).unwrap().summary;
        assert_eq!(s.simulated_s, 0.0);
        assert!(s.stopped_early);
        assert!(s.to_string().contains("interrupted"), "{s}");
    }

    #[test]
    fn an_interrupted_run_reports_the_time_it_ran() {
        // Stop from another thread while the run is under way (a run of 1e6 s does not finish first:
        // this many ticks take minutes even in release).
        let sc = detumble_3u(1e6);
        let stop = Arc::new(AtomicBool::new(false));
        let opts = RunOptions {
            stop: Some(stop.clone()),
            keep_series: true,
            ..RunOptions::default()
        };
        let setter = std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_millis(300));
            stop.store(true, Ordering::Relaxed);
        });
        let r = run(&sc, &opts).unwrap();
        setter.join().unwrap();
        let s = &r.summary;
        let dt = 1.0 / sc.fsw.rate_hz;
        let log_dt = 1.0 / sc.log.rate_hz;
        let last_logged = *r.series.t_s.last().unwrap();
        assert!(s.stopped_early);
        assert!(s.simulated_s < sc.duration_s, "{}", s.simulated_s);
        // Whole ticks, ending after the last logged tick start and before the next log instant.
        let ticks = s.simulated_s / dt;
        assert!((ticks - ticks.round()).abs() < 1e-6, "{ticks}");
        assert!(
            s.simulated_s > last_logged && s.simulated_s <= last_logged + log_dt + 1e-9,
            "simulated {} s, last logged {last_logged} s",
            s.simulated_s
        );
        assert!(s.to_string().contains("interrupted"), "{s}");
    }
}
