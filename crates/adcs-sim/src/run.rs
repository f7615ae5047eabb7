//! The closed loop: one run of a scenario, tick by tick, to its summary, series and MCAP log.
//!
//! [`run`] sets up the initial conditions ([`crate::initial`]), the truth environment
//! ([`crate::truth`]), the sensors and rods, the flight software ([`crate::fsw`]), the failures to inject
//! ([`crate::failures`]), the log ([`crate::log::channels`]) and the statistics ([`crate::summary`]),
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

use crate::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
use crate::dynamics::{self, Inputs};
use crate::failures::Failures;
use crate::fsw::{self, FlightIn, FlightSoftware};
use crate::guard::{HealthError, RunGuard};
use crate::initial::Initial;
use crate::log::LogError;
use crate::log::channels::{LogRecord, RunLog};
use crate::scenario::{GravityModel, Knowledge, Scenario, ScenarioError};
use crate::sensors::coarse_sun::CoarseSunSensors;
use crate::sensors::gnss::Gnss;
use crate::sensors::gyro::{Gyro, GyroConfig};
use crate::sensors::magnetometer::{Magnetometer, MagnetometerConfig};
use crate::sensors::rod_current::RodCurrentSense;
use crate::truth::TruthEnvironment;
use adcs_core::ConfigError;
use adcs_core::Real;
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

/// Runs a scenario end to end.
pub fn run(sc: &Scenario, opts: &RunOptions) -> Result<RunResult, RunError> {
    let wall0 = std::time::Instant::now();
    let cpu0 = thread_cpu_s();
    let duration = opts.duration_s.unwrap_or(sc.duration_s);
    let seed = opts.seed.unwrap_or(sc.seed);
    let Initial {
        epoch0,
        core_epoch0,
        unix_ns,
        inertia,
        body,
        state: mut x,
        omega0,
        n_orb,
        period,
    } = Initial::from_scenario(sc)?;

    let mut truth = TruthEnvironment::new(sc, &epoch0, core_epoch0, &inertia)?;
    let mut guard = RunGuard::new(&x.r_i_m, &x.v_i_m_s, sc.orbit.gravity == GravityModel::J2);

    // Sensors and actuators (each with its own random stream of the seed).
    let se = &sc.sensors;
    let dt = 1.0 / sc.fsw.rate_hz;
    let mut mag = Magnetometer::new(
        MagnetometerConfig {
            bias_t: v3(se.mag_bias_t),
            ..MagnetometerConfig::white(se.mag_noise_t)
        },
        seed,
        1,
    )
    .map_err(cfg_err("sensors.mag_*"))?;
    let mut gyro = Gyro::new(
        GyroConfig {
            initial_bias_rad_s: v3(se.gyro_bias_rad_s),
            ..GyroConfig::random_walks(dt, se.gyro_arw_rad_sqrt_s, se.gyro_rrw_rad_s_sqrt_s)
        },
        seed,
        2,
    )
    .map_err(cfg_err("sensors.gyro_*"))?;
    let mut css_sensors = CoarseSunSensors::cube(1.0, 85f64.to_radians(), se.css_noise, seed, 3)
        .map_err(cfg_err("sensors.css_noise"))?;
    let mut gnss =
        Gnss::new(se.gnss_noise_m, 0.1, seed, 4).map_err(cfg_err("sensors.gnss_noise_m"))?;
    let rods = Magnetorquers::new(MagnetorquerConfig {
        max_dipole_am2: v3(sc.actuators.max_dipole_am2),
        steps: 0,
        drive: Drive::Linear,
        tick_s: dt,
        measurement_window_s: sc.actuators.measurement_window_s,
    })
    .map_err(cfg_err("actuators.*"))?;

    let mut flight = FlightSoftware::new(sc, n_orb)?;
    let perfect = sc.fsw.knowledge == Knowledge::Perfect;
    let pointing_axis_b = fsw::pointing_axis_b(sc);

    let mut log = match &opts.out {
        Some(p) => Some(RunLog::create(p, unix_ns)?),
        None => None,
    };
    let log_every = ((sc.fsw.rate_hz / sc.log.rate_hz).round() as u64).max(1);
    let n_ticks = (duration / dt).round() as u64;
    let progress = (opts.progress && n_ticks > 0).then(|| {
        let pb = indicatif::ProgressBar::new(n_ticks);
        pb.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% sim {msg} eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        pb
    });

    let mut currents = Vec::with_capacity(6);
    let mut omega_prev_mean = omega0;
    let mut stats = SummaryAccumulator::new(
        period,
        duration,
        (n_ticks / FLIGHT_TIMING_EVERY + 1) as usize,
    );
    let mut series = Series {
        pointing_axis_b: arr3(&pointing_axis_b),
        ..Series::default()
    };
    let mut stopped = false;
    let mut rod_sense = RodCurrentSense::new(se.rod_current_noise_a, seed, 5)
        .map_err(cfg_err("sensors.rod_current_noise_a"))?;
    let mut sensed_current_a: Option<Vector3<f64>> = None;
    let mut failures = Failures::from_scenario(sc);
    let rod_k = sc.actuators.rod_am2_per_a;
    let rod_r = sc.actuators.rod_resistance_ohm;
    let mut t = 0.0;
    // Ticks integrated to their end: what the summary reports as simulated.
    let mut ticks_run: u64 = 0;

    let result: Result<(), RunError> = (|| {
        for k in 0..n_ticks {
            if opts
                .stop
                .as_ref()
                .is_some_and(|s| s.load(Ordering::Relaxed))
            {
                stopped = true;
                break;
            }
            t = k as f64 * dt;
            let epoch = epoch0.add_seconds(t);
            let core_epoch = core_epoch0.add_seconds(t);
            let q_true = x.attitude();
            let env = truth.sample(t, &epoch, core_epoch, &x.r_i_m, opts.keep_series);
            if let Some(r_e) = &env.refreshed_r_e_m {
                guard.check_altitude(t, r_e)?;
            }
            let (b_i, sun_i, lit, rho, rot_ei) =
                (env.b_i_t, env.sun_i, env.sunlit, env.rho_kg_m3, env.rot_ei);
            let b_b = q_true.inverse() * b_i;
            let sun_b_true = q_true.inverse() * sun_i;

            // Sensors.
            let mag_meas = failures
                .mag
                .sample(t, &b_b, |b| mag.measure(b, &Vector3::zeros()));
            let gyro_meas = failures
                .gyro
                .sample(t, &omega_prev_mean, |w| gyro.measure(w));
            css_sensors.measure(&sun_b_true, lit, None, &mut currents);
            let (r_meas, v_meas) = gnss.measure(&x.r_i_m, &x.v_i_m_s);

            // Flight software.
            let timed = k % FLIGHT_TIMING_EVERY == 0;
            let t_fsw = timed.then(std::time::Instant::now);
            let fo = flight.step(&FlightIn {
                epoch: core_epoch,
                mag_b_t: mag_meas,
                gyro_b: gyro_meas,
                css_currents: &currents,
                r_i: r_meas,
                v_i: v_meas,
                truth: perfect.then_some((q_true, x.omega_ib_b)),
                rods_failed: failures.rods_reported_at(t),
                rod_current_a: sensed_current_a,
                sun_true_b: (perfect && lit > 0.0).then_some(sun_b_true),
            });
            if let Some(t0) = t_fsw {
                stats.flight_cycle(t0.elapsed().as_secs_f64());
            }

            // Statistics and log at the tick start.
            let logging = k % log_every == 0;
            let sun_angle = if logging || fo.mode == Mode::SunPointing {
                (q_true * pointing_axis_b)
                    .dot(&sun_i)
                    .clamp(-1.0, 1.0)
                    .acos()
                    .to_degrees()
            } else {
                f64::NAN
            };
            let knowledge_error_rad = (fo.attitude_valid && !perfect)
                .then(|| adcs_core::math::quat::phi(&fo.q_est, &q_true));
            let err = knowledge_error_rad.map_or(f64::NAN, f64::to_degrees);
            stats.tick(&Tick {
                t_s: t,
                q_ib: q_true,
                omega_ib_b: x.omega_ib_b,
                r_i_m: x.r_i_m,
                v_i_m_s: x.v_i_m_s,
                sunlit: lit,
                sun_angle_deg: sun_angle,
                mode: fo.mode,
                rods_failed: fo.rods_failed,
                mag_fault: fo.mag_fault,
                gyro_fault: fo.gyro_fault,
                knowledge_error_rad,
            });
            if logging {
                let wxyz = |q: &UnitQuaternion<f64>| [q.w, q.i, q.j, q.k];
                if let Some(log) = log.as_mut() {
                    log.write(&LogRecord {
                        t_s: t,
                        q_ib: &q_true,
                        omega_ib_b: &x.omega_ib_b,
                        r_i_m: &x.r_i_m,
                        sun_angle_deg: sun_angle,
                        flight: &fo,
                        knowledge_error_deg: err,
                        mag_b_t: &mag_meas,
                        gyro_b_rad_s: &gyro_meas,
                        rod_current_a: sensed_current_a,
                        b_i_t: &b_i,
                        b_b_t: &b_b,
                        sun_i: &sun_i,
                        sunlit: lit,
                        rho_kg_m3: rho,
                    })?;
                }
                if opts.keep_series {
                    series.t_s.push(t);
                    series.q_ib.push(wxyz(&q_true));
                    series.omega_ib_b.push(arr3(&x.omega_ib_b));
                    series.q_est_ib.push(wxyz(&fo.q_est));
                    series.dipole_b_am2.push(arr3(&fo.dipole_b_am2));
                    series.mode.push(fo.mode as u8);
                    series.sun_angle_deg.push(sun_angle);
                    series.sunlit.push(lit);
                    let q_zb = crate::frames::q_i_cz(&x.r_i_m, &x.v_i_m_s)
                        .map_or([f64::NAN; 4], |q_iz| wxyz(&(q_iz.inverse() * q_true)));
                    series.q_zb.push(q_zb);
                    // Shepperd (core dcm::to_quat) is exact for a rotation and ~100x cheaper than
                    // nalgebra's iterative from_matrix, which cost ~10 % of a run with series kept.
                    let q_ei = adcs_core::math::dcm::to_quat(&rot_ei)
                        .unwrap_or_else(|| UnitQuaternion::from_matrix(&rot_ei));
                    series.q_gb.push(wxyz(&(q_ei * q_true)));
                    series.sun_g.push(arr3(&(rot_ei * sun_i)));
                    series.r_i_m.push(arr3(&x.r_i_m));
                    series.v_i_m_s.push(arr3(&x.v_i_m_s));
                    series.b_i_t.push(arr3(&b_i));
                    series.b_b_t.push(arr3(&b_b));
                    series.sun_i.push(arr3(&sun_i));
                    series.mag_b_t.push(arr3(&mag_meas));
                    series.gyro_b_rad_s.push(arr3(&gyro_meas));
                    series
                        .sun_meas_b
                        .push(fo.sun_b_meas.map_or([f64::NAN; 3], |s| arr3(&s)));
                    series
                        .rod_current_a
                        .push(sensed_current_a.map_or([f64::NAN; 3], |i| arr3(&i)));
                    series.torque_cmd_b_nm.push(arr3(&fo.torque_b_nm));
                    series.omega_est_b_rad_s.push(arr3(&fo.omega_est));
                    series.bias_est_b_rad_s.push(arr3(&fo.bias_est));
                    series
                        .sigma_att_deg
                        .push(arr3(&fo.sigma_att.map(f64::to_degrees)));
                    series.attitude_valid.push(fo.attitude_valid);
                    series.knowledge_error_deg.push(err);
                    series.rods_failed.push(fo.rods_failed);
                }
            }

            // Actuators and truth integration over the tick.
            let mut command = if sc.actuators.magnetorquers_enabled {
                fo.dipole_b_am2
            } else {
                Vector3::zeros()
            };
            failures.apply_to_rods(t, &mut command);
            let schedule = rods.schedule(&command);
            // What the coils carry while driven (the last segment: after the magnetometer window).
            let driven = schedule
                .segments()
                .last()
                .map_or_else(Vector3::zeros, |s| s.dipole_b_am2);
            // No rods (a passive spacecraft), no current sense.
            sensed_current_a = sc
                .actuators
                .magnetorquers_enabled
                .then(|| rod_sense.measure(&(driven / rod_k)));
            let torque_cmd = match sc.actuators.torque_limit_nm {
                Some(l) => adcs_core::math::vector::saturate_box(&fo.torque_b_nm, &v3(l)),
                None => Vector3::zeros(),
            };
            if logging && opts.keep_series {
                series.torque_applied_b_nm.push(arr3(&torque_cmd));
                series.dipole_applied_b_am2.push(arr3(&driven));
                series.torque_mag_b_nm.push(arr3(&driven.cross(&b_b)));
            }
            let w_before = x.omega_ib_b;
            let mut ts = t;
            for seg in schedule.segments() {
                let i_a = seg.dipole_b_am2 / rod_k;
                stats.rod_segment(&i_a, rod_r, seg.duration_s);
                let mut env = truth.loads();
                let u = Inputs {
                    dipole_b_am2: seg.dipole_b_am2,
                    torque_b_nm: torque_cmd,
                    ..Inputs::default()
                };
                let h = truth_step_s(&x.omega_ib_b);
                ts = dynamics::integrate(&body, &mut env, &mut x, &u, ts, seg.duration_s, h)
                    .ok_or(RunError::Diverged { t_s: ts })?;
            }
            guard.check_state(ts, &x.q_ib, &x.omega_ib_b, &x.r_i_m, &x.v_i_m_s)?;
            omega_prev_mean = 0.5 * (w_before + x.omega_ib_b);
            ticks_run = k + 1;
            if let Some(pb) = &progress
                && k % 1000 == 0
            {
                pb.set_position(k);
                pb.set_message(format!("{t:.0} s"));
            }
        }
        t = ticks_run as f64 * dt;
        Ok(())
    })();

    if let Some(pb) = &progress {
        pb.finish_and_clear();
    }
    // Finish the log on every path, error included.
    let mut log_messages = 0;
    let mcap = match log {
        Some(l) => {
            let (path, messages) = l.finish()?;
            log_messages = messages;
            Some(path)
        }
        None => None,
    };
    let diverged = result.is_err();
    result?;

    let summary = stats.finish(RunEnd {
        scenario: sc.name.clone(),
        scalar: sc.fsw.scalar.as_str().to_owned(),
        simulated_s: t,
        stopped_early: stopped || diverged,
        initial_omega_ib_b: omega0,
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
    });
    Ok(RunResult {
        summary,
        series,
        mcap,
    })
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
