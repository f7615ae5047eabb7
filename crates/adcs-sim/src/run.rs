//! The closed loop: truth models, sensors, the flight software of `adcs-core`, actuators, MCAP log and
//! summary.
//!
//! Once per flight-software tick (`1 / fsw.rate_hz`):
//!
//! 1. truth environment at the tick start: IGRF-14 (degree `environment.igrf_degree`) in the inertial
//!    frame through the IAU-76/80 Earth rotation, Sun and conical eclipse, atmospheric density;
//! 2. sensors: magnetometer (sampled in the rods-off window), gyro (mean rate of the previous tick), six
//!    coarse sun sensors on the body faces, GNSS position and velocity;
//! 3. the flight cycle [`adcs_core::app::step`] in `f32` or `f64` (coarse-sun-sensor processing by
//!    [`adcs_core::estimation::css`] in the same scalar), exactly as the on-board task runs it;
//! 4. magnetorquers: the dipole command becomes a rods-off window plus the driven segment (zero-order
//!    hold); the truth state is integrated with RK4 over each segment with gravity gradient, aerodynamic
//!    torque, `L × B` of rods and residual dipole, internal momentum, and point-mass + J2 orbit with the
//!    aerodynamic force as drag (`orbit.drag`); after each tick [`crate::guard`] ends a re-entry or a
//!    runaway with [`RunError::Health`].
//!
//! Rates of the truth environment (the slowly varying parts are not evaluated per RK4 stage):
//!
//! * IGRF in the inertial frame: evaluated every [`FIELD_PERIOD_S`] (1 s) at the tick start, linearly
//!   extrapolated in time in between and at every RK4 stage (second-order term over 1 s ≈ 1e-5 |B|; the
//!   env-sampling test of `sim_dyn` measures 3e-5° of attitude over an orbit);
//! * Sun position and atmospheric density: every [`FIELD_PERIOD_S`], held (the Sun moves 1°/day; the
//!   density scale height ≥ 50 km against ≤ 10 m/s of radial speed);
//! * Earth rotation matrix: only where an Earth-fixed quantity is needed (field and density refresh,
//!   series);
//! * per RK4 stage, exactly: the attitude (one rotation matrix from the stage quaternion), and with it the
//!   body-frame field for `L × B`, the gravity-gradient radius and the aerodynamic flow; the J2 orbit.
//!
//! The truth stays f64 whatever the flight scalar is.

use crate::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
use crate::dynamics::{self, Inputs, Loads, Spacecraft, State};
use crate::environment::atmosphere::{self, Atmosphere};
use crate::environment::{eclipse, sun as truth_sun};
use crate::frames::{EarthFrame, EarthRotationModel};
use crate::guard::{HealthError, RunGuard};
use crate::log::{
    Channel, FrameTransform, LogError, McapLog, frame_transform_schema, object_schema,
};
use crate::orbit::{self, kepler::KeplerElements};
use crate::scenario::{Scenario, ScenarioError, parse_epoch};
use crate::sensors::coarse_sun::CoarseSunSensors;
use crate::sensors::gnss::Gnss;
use crate::sensors::gyro::{Gyro, GyroConfig};
use crate::sensors::magnetometer::{Magnetometer, MagnetometerConfig};
use crate::sensors::rod_current::RodCurrentSense;
use crate::time::Epoch as SimEpoch;
use crate::torques::{aero_box::BoxAero, aero_cylinder::CylinderPanels, gravity_gradient};
use adcs_core::Real;
use adcs_core::actuation::rod_monitor::RodMonitorConfig;
use adcs_core::app::{self, FswConfig, FswInput, FswParams, FswState, SunPointingLaw};
use adcs_core::control::{bdot, quaternion_feedback, safe_sun_spin, sun_pointing_seed_b};
use adcs_core::estimation::css::{self, CSS_MAX_SENSORS, CssConfig, CssThresholds};
use adcs_core::estimation::gyro_monitor::{GyroFault, GyroMonitorConfig};
use adcs_core::estimation::mag_monitor::{MagFault, MagMonitorConfig};
use adcs_core::estimation::{mekf, triad::TriadConfig};
use adcs_core::models::time::Epoch as CoreEpoch;
use adcs_core::modes::{Mode, ModeCommand, ModeConfig};
use adcs_core::{ConfigError, actuation::dipole::DipoleConfig};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Period of the truth IGRF evaluation, s (extrapolated linearly in between).
pub const FIELD_PERIOD_S: f64 = 1.0;

/// How long |ω| must stay below 1°/s to count as detumbled, s.
pub const DETUMBLED_HOLD_S: f64 = 60.0;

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

fn cfg_err(context: &'static str) -> impl Fn(ConfigError) -> RunError {
    move |source| RunError::Config { context, source }
}

/// End-of-run figures.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Flight scalar.
    pub scalar: String,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// The run stopped before its duration (Ctrl-C or divergence).
    pub stopped_early: bool,
    /// Initial |ω|, deg/s.
    pub initial_rate_deg_s: f64,
    /// Final |ω|, deg/s.
    pub final_rate_deg_s: f64,
    /// First time |ω| fell below 1°/s and stayed below it for [`DETUMBLED_HOLD_S`], s (None if never).
    pub time_to_1deg_s: Option<f64>,
    /// The same in orbits.
    pub orbits_to_1deg: Option<f64>,
    /// Orbital period, s.
    pub orbit_period_s: f64,
    /// Final mode.
    pub final_mode: String,
    /// Mode transitions `(t_s, mode)`.
    pub mode_timeline: Vec<(f64, String)>,
    /// Angle between the Sun-pointing axis and the Sun in sunlight after the first entry into Sun
    /// pointing, deg: mean, max.
    pub sun_angle_mean_deg: Option<f64>,
    /// Maximum of the same.
    pub sun_angle_max_deg: Option<f64>,
    /// Maximum |ω_i| of any axis in Sun pointing (after 1 orbit in it), deg/s.
    pub sun_pointing_max_axis_rate_deg_s: Option<f64>,
    /// Attitude knowledge error (estimate vs truth) after initialisation, deg: RMS.
    pub knowledge_error_rms_deg: Option<f64>,
    /// Ohmic energy in the rods, J.
    pub rod_energy_j: f64,
    /// First time the flight cycle treated each rod (x, y, z) as failed (its rod monitor's verdict or a
    /// report), s; `None` for a rod it never did.
    pub rods_declared_failed_s: [Option<f64>; 3],
    /// First time the flight cycle's magnetometer monitor declared the magnetometer failed, s, and why
    /// (`"magnitude"` or `"frozen"`); `None` if it never did.
    pub mag_declared_failed: Option<(f64, String)>,
    /// The same for the gyro monitor (`"inconsistent"`, `"frozen"` or `"silent"`).
    pub gyro_declared_failed: Option<(f64, String)>,
    /// Seed A eq. (12) Φ between the achieved and the target attitude in the trajectory frame at the end, deg.
    pub reorientation_error_deg: Option<f64>,
    /// Largest spatial angle of attack (body x against the flow) over the second half of the run, deg.
    pub attack_angle_max_late_deg: f64,
    /// Messages in the MCAP (0 without a log).
    pub log_messages: u64,
    /// Wall-clock time of the run, s.
    pub wall_s: f64,
    /// Simulated seconds per wall second.
    pub speed: f64,
    /// CPU time of the run's thread, s (Linux `/proc/thread-self/schedstat`; `None` elsewhere). On a
    /// shared machine the wall time includes other processes' turns; this does not.
    pub cpu_s: Option<f64>,
    /// Simulated seconds per CPU second.
    pub speed_cpu: Option<f64>,
    /// Host time of one flight cycle (`adcs_core::app::step` with the coarse-sun-sensor processing), µs:
    /// mean wall time of every [`FLIGHT_TIMING_EVERY`]-th cycle, the slowest 1 % of the samples (the
    /// cycles in which the OS preempted the run) left out.
    pub flight_cycle_us: f64,
}

/// CPU time of the calling thread, s (Linux only).
fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// One flight cycle in this many is timed for [`Summary::flight_cycle_us`] (reading the clock costs
/// ~25 ns, ~1 % of a tick; sampling makes it negligible). Prime, so that the samples do not lock onto the
/// flight code's own periods (IGRF and Sun every 10th cycle at 10 Hz).
pub const FLIGHT_TIMING_EVERY: u64 = 17;

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let opt =
            |x: Option<f64>, unit: &str| x.map_or("—".to_owned(), |v| format!("{v:.3} {unit}"));
        writeln!(
            f,
            "scenario            {} ({} flight code)",
            self.scenario, self.scalar
        )?;
        writeln!(
            f,
            "simulated           {:.0} s ({:.2} orbits){}",
            self.simulated_s,
            self.simulated_s / self.orbit_period_s,
            if self.stopped_early {
                " — stopped early"
            } else {
                ""
            }
        )?;
        writeln!(
            f,
            "body rate           {:.3} deg/s -> {:.4} deg/s",
            self.initial_rate_deg_s, self.final_rate_deg_s
        )?;
        writeln!(
            f,
            "below 1 deg/s from  {} ({})",
            opt(self.time_to_1deg_s, "s"),
            opt(self.orbits_to_1deg, "orbits")
        )?;
        let modes: Vec<String> = self
            .mode_timeline
            .iter()
            .map(|(t, m)| format!("{m}@{t:.0}s"))
            .collect();
        writeln!(f, "modes               {}", modes.join(" -> "))?;
        writeln!(
            f,
            "sun angle (lit)     mean {} max {}",
            opt(self.sun_angle_mean_deg, "deg"),
            opt(self.sun_angle_max_deg, "deg")
        )?;
        writeln!(
            f,
            "max axis rate (SP)  {}",
            opt(self.sun_pointing_max_axis_rate_deg_s, "deg/s")
        )?;
        writeln!(
            f,
            "knowledge error     {}",
            opt(self.knowledge_error_rms_deg, "deg RMS")
        )?;
        writeln!(f, "rod energy          {:.3} J", self.rod_energy_j)?;
        let declared: Vec<String> = ["x", "y", "z"]
            .iter()
            .zip(self.rods_declared_failed_s)
            .filter_map(|(a, t)| t.map(|t| format!("{a}@{t:.1}s")))
            .collect();
        if !declared.is_empty() {
            writeln!(f, "rods failed (FSW)   {}", declared.join(", "))?;
        }
        if let Some((t, why)) = &self.mag_declared_failed {
            writeln!(f, "magnetometer failed {why}@{t:.1}s (FSW)")?;
        }
        if let Some((t, why)) = &self.gyro_declared_failed {
            writeln!(f, "gyro failed         {why}@{t:.1}s (FSW)")?;
        }
        writeln!(
            f,
            "angle of attack     max {:.2} deg over the second half",
            self.attack_angle_max_late_deg
        )?;
        writeln!(
            f,
            "reorientation Φ     {}",
            opt(self.reorientation_error_deg, "deg")
        )?;
        write!(
            f,
            "speed               {:.0} simulated s per wall s ({:.2} s wall), {} per CPU s, {} log messages; flight cycle {:.2} µs",
            self.speed,
            self.wall_s,
            self.speed_cpu.map_or("—".to_owned(), |v| format!("{v:.0}")),
            self.log_messages,
            self.flight_cycle_us
        )
    }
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

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn arr3<T: Real>(v: &Vector3<T>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

fn f32x3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn axis_of(s: &str) -> (safe_sun_spin::Axis, Vector3<f64>) {
    match s {
        "x" => (safe_sun_spin::Axis::X, Vector3::x()),
        "y" => (safe_sun_spin::Axis::Y, Vector3::y()),
        _ => (safe_sun_spin::Axis::Z, Vector3::z()),
    }
}

/// Flight-software parameters from a scenario, in the flight scalar `T`.
pub fn fsw_params<T: Real>(sc: &Scenario, orbit_rate_rad_s: f64) -> Result<FswParams<T>, RunError> {
    let l = T::lit;
    let f = &sc.fsw;
    let dt = 1.0 / f.rate_hz;
    let j = sc.spacecraft.inertia_kgm2;
    let jv = Vector3::new(l(j[0]), l(j[1]), l(j[2]));
    let max_m = sc.actuators.max_dipole_am2;
    let alloc = DipoleConfig::new(Vector3::new(l(max_m[0]), l(max_m[1]), l(max_m[2])), l(1e-7))
        .map_err(cfg_err("actuators.max_dipole_am2"))?;
    let s = &sc.sensors;
    let mekf = mekf::MekfConfig::new(mekf::MekfParams {
        dt_s: l(dt),
        arw_rad_sqrt_s: l(s.gyro_arw_rad_sqrt_s.max(1e-7)),
        rrw_rad_s_sqrt_s: l(s.gyro_rrw_rad_s_sqrt_s.max(1e-8)),
        p0_att_rad: l(0.5),
        p0_bias_rad_s: l(0.01),
        gate_nis: l(13.8),
        max_cov_trace: l(10.0),
        max_bias_rad_s: l(0.05),
        gyro_range_rad_s: l(5.0),
        max_consecutive_rejections: 10,
    })
    .map_err(cfg_err("MEKF from sensors.gyro_*"))?;
    // Direction noise of the magnetometer on a ~25 µT field, plus the on-board model error (degree
    // `fsw.igrf_degree` against the truth's 13: a few tens of nT) and time-sharing residuals.
    let mag_sigma = ((s.mag_noise_t / 25e-6).powi(2) + 0.004f64.powi(2)).sqrt();
    let j_min = j[0].min(j[1]).min(j[2]);
    let gain = if f.bdot_gain_nms > 0.0 {
        f.bdot_gain_nms
    } else {
        // Avanzini & Giulietti: ξ_m, the inclination to the geomagnetic equator, ≈ orbit inclination.
        bdot::avanzini_giulietti_gain(
            orbit_rate_rad_s,
            sc.orbit.inclination_deg.to_radians(),
            j_min,
        )
        .map_err(cfg_err("B-dot gain"))?
    };
    let diff =
        bdot::DifferentiatorConfig::new(l(dt), l(3.0 * dt), 3).map_err(cfg_err("B-dot filter"))?;
    let bdot_cfg = bdot::BdotConfig::new(l(gain), alloc, diff).map_err(cfg_err("B-dot"))?;
    let (axis, axis_b) = axis_of(&f.spin_axis);
    let spin_rate = f.spin_rate_deg_s.to_radians();
    let spin =
        safe_sun_spin::SafeSunSpinConfig::new(jv, axis, l(spin_rate), l(5e-3), l(5e-4), alloc)
            .map_err(cfg_err("Sun spin (fsw.spin_*)"))?;
    let (law, seed_b) = match f.sun_pointing_law.as_str() {
        "seed_b_9" | "seed_b_10" => {
            let law = if f.sun_pointing_law == "seed_b_9" {
                sun_pointing_seed_b::SeedBLaw::Law9
            } else {
                sun_pointing_seed_b::SeedBLaw::Law10
            };
            // Seed B's λ = I1/I3, μ = (I2 − I3)/I1.
            let lambda = j[0] / j[2];
            let mu = (j[1] - j[2]) / j[0];
            let c = sun_pointing_seed_b::SunPointingConfig::new(
                l(lambda),
                l(mu),
                l(f.xi_per_s),
                l(j[0]),
                law,
                alloc,
            )
            .map_err(cfg_err(
                "seed B law (fsw.xi_per_s, spacecraft.inertia_kgm2)",
            ))?;
            (SunPointingLaw::SeedB, Some(c))
        }
        _ => (SunPointingLaw::Spin, None),
    };
    let pointing_axis = if law == SunPointingLaw::SeedB {
        Vector3::y()
    } else {
        axis_b
    };
    let exit = f.detumble_exit_deg_s.to_radians();
    // Re-enter detumbling only well above the Sun-spin rate: the spin law itself runs at `spin_rate`.
    let enter = (3.0 * exit).max(2.0 * f.spin_rate_deg_s.to_radians() + exit);
    let modes = ModeConfig::new(
        l(dt),
        l(exit),
        l(enter),
        l(f.detumble_calm_s),
        l(30.0),
        l(20f64.to_radians()),
        l(40f64.to_radians()),
        l(120.0),
        l(5.0),
        l(0.0),
    )
    .and_then(|m| m.with_pointing_axis(pointing_axis.cast::<T>()))
    .map_err(cfg_err("mode manager (fsw.detumble_*)"))?;
    let inertia = Matrix3::from_diagonal(&jv);
    let gains = quaternion_feedback::PdGains::design(
        &jv,
        &Vector3::repeat(l(0.02)),
        &Vector3::repeat(l(0.9)),
    )
    .map_err(cfg_err("tracking gains"))?;
    let tracking =
        quaternion_feedback::TrackingConfig::new(inertia, gains, Vector3::repeat(l(1e-3)), l(dt))
            .map_err(cfg_err("tracking"))?;
    let rate_hz_steps = f.rate_hz.round().max(1.0) as u32;
    let replan = match (f.target_q_ob_wxyz, sc.actuators.torque_limit_nm) {
        (Some(q), Some(lim)) => {
            use adcs_core::guidance::{
                inverse_dynamics::InverseDynamicsConfig, quintic::BoundaryState, replan,
            };
            let target = adcs_core::math::quat::from_wxyz(l(q[0]), l(q[1]), l(q[2]), l(q[3]))
                .ok_or(RunError::Config {
                    context: "fsw.target_q_ob_wxyz",
                    source: ConfigError::NonFinite("target"),
                })?;
            let lim = Vector3::new(l(lim[0]), l(lim[1]), l(lim[2]));
            let hold_gains = quaternion_feedback::PdGains::design(
                &jv,
                &Vector3::repeat(l(0.1)),
                &Vector3::repeat(l(0.9)),
            )
            .map_err(cfg_err("terminal hold gains"))?;
            let hold = quaternion_feedback::TrackingConfig::new(inertia, hold_gains, lim, l(dt))
                .map_err(cfg_err("terminal hold"))?;
            let cfg = replan::ReplanConfig::new(&replan::ReplanParams {
                variant: if f.replan_variant == 1 {
                    replan::ReplanVariant::AbsoluteTime
                } else {
                    replan::ReplanVariant::LocalTime
                },
                start_acceleration: replan::StartAcceleration::PreviousProgram,
                n_skv: f.n_skv,
                duration_s: l(f.manoeuvre_s),
                dt_s: l(dt),
                target: BoundaryState::at_rest(target),
                handover_remaining_s: l(f.handover_s),
                dynamics: InverseDynamicsConfig::new(jv, l(orbit_rate_rad_s))
                    .map_err(cfg_err("inverse dynamics"))?,
                hold,
                max_torque_b_nm: lim,
            })
            .map_err(cfg_err("re-planning (fsw.manoeuvre_s, n_skv, handover_s)"))?;
            Some(cfg)
        }
        _ => None,
    };
    let p = FswParams {
        dt_s: l(dt),
        mekf,
        triad: TriadConfig::new(l(0.1), l(1e-12)).map_err(cfg_err("TRIAD"))?,
        mag_sigma_rad: l(mag_sigma),
        sun_sigma_rad: l(0.02),
        modes,
        bdot: bdot_cfg,
        spin,
        sun_pointing_law: law,
        seed_b,
        tracking,
        dipole: alloc,
        replan,
        igrf_degree: f.igrf_degree,
        igrf_period_steps: rate_hz_steps,
        rod_monitor: if f.rod_monitor {
            // τ_abs: 5 % of the smallest rod's full current (0.005 A for detumble-3u's 0.1 A rods, 5σ of
            // the default 1 mA sense noise); τ_rel 10 %; persistence 1 s, at least 3 cycles.
            let k = sc.actuators.rod_am2_per_a;
            let i_full = max_m.iter().fold(f64::INFINITY, |a, m| a.min(m / k));
            let persistence = f.rate_hz.ceil().clamp(3.0, 10_000.0) as u16;
            Some(
                RodMonitorConfig::new(Vector3::repeat(l(k)), l(0.05 * i_full), l(0.1), persistence)
                    .map_err(cfg_err("fsw.rod_monitor"))?,
            )
        } else {
            None
        },
        gyro_monitor: if f.gyro_monitor {
            // The residual's noise: the chord of two samples with σ_B/|B| direction noise each (|B| =
            // 20 µT, a LEO minimum), per axis √2 σ_B/(|B| dt), low-passed with k = 0.05 (× √(k/(2 − k))).
            let k: f64 = 0.05;
            let dt_s = 1.0 / f.rate_hz;
            let sigma =
                2f64.sqrt() * sc.sensors.mag_noise_t / 20e-6 / dt_s * (k / (2.0 - k)).sqrt();
            let persistence = (5.0 * f.rate_hz).ceil().clamp(3.0, 10_000.0) as u16;
            Some(
                GyroMonitorConfig::new(
                    l(dt_s),
                    l(1e-6),
                    l(k),
                    // Plus the gyro's uncorrected bias (what the scenario states of it).
                    l((6.0 * sigma + v3(sc.sensors.gyro_bias_rad_s).norm()).clamp(0.02, 1.0)),
                    l(0.25),
                    persistence,
                    persistence.max(2),
                )
                .map_err(cfg_err("fsw.gyro_monitor"))?,
            )
        } else {
            None
        },
        mag_monitor: if f.mag_monitor {
            // τ_abs: 2 µT (on-board IGRF degree and age), plus the uncalibrated bias and 5σ of the
            // noise on the norm of three axes; τ_rel 10 %; 3 s (at least 3 cycles); frozen for 5 s.
            let s = &sc.sensors;
            let tol = 2e-6 + v3(s.mag_bias_t).norm() + 5.0 * 3f64.sqrt() * s.mag_noise_t;
            let cycles = |t_s: f64, min: f64| (t_s * f.rate_hz).ceil().clamp(min, 10_000.0) as u16;
            Some(
                MagMonitorConfig::new(l(tol.min(1e-3)), l(0.1), cycles(3.0, 3.0), cycles(5.0, 2.0))
                    .map_err(cfg_err("fsw.mag_monitor"))?,
            )
        } else {
            None
        },
    };
    Ok(p)
}

/// Typed MCAP messages (serialised straight to JSON, no intermediate `serde_json::Value`).
mod msg {
    use serde::Serialize;

    #[derive(Serialize)]
    pub(super) struct Truth {
        pub t_s: f64,
        pub q_ib_wxyz: [f64; 4],
        pub omega_ib_b_rad_s: [f64; 3],
        pub rate_deg_s: f64,
        pub r_i_m: [f64; 3],
        pub sun_angle_deg: f64,
    }

    #[derive(Serialize)]
    pub(super) struct Estimate {
        pub t_s: f64,
        pub q_ib_wxyz: [f32; 4],
        pub omega_ib_b_rad_s: [f32; 3],
        pub bias_b_rad_s: [f32; 3],
        pub sigma_att_deg: [f32; 3],
        pub attitude_valid: bool,
        pub error_deg: f32,
    }

    #[derive(Serialize)]
    pub(super) struct Sensors {
        pub t_s: f64,
        pub mag_b_t: [f32; 3],
        pub gyro_b_rad_s: [f32; 3],
        pub sun_b: [f32; 3],
        pub sun_valid: bool,
    }

    #[derive(Serialize)]
    pub(super) struct Command {
        pub t_s: f64,
        pub dipole_b_am2: [f32; 3],
        pub torque_b_nm: [f32; 3],
        pub law_status: u32,
        /// Coil currents sensed over the previous tick's drive (what the rod monitor read), A.
        pub rod_current_a: [f32; 3],
        /// Rods the flight cycle treated as failed (its rod monitor's verdicts or a report).
        pub rods_failed: [bool; 3],
    }

    #[derive(Serialize)]
    pub(super) struct Environment {
        pub t_s: f64,
        pub b_field_i_t: [f32; 3],
        pub b_field_b_t: [f32; 3],
        pub sun_i: [f32; 3],
        pub sunlit_fraction: f32,
        pub density_kg_m3: f32,
    }

    #[derive(Serialize)]
    pub(super) struct ModeMsg {
        pub t_s: f64,
        pub mode: u8,
        pub mode_name: &'static str,
        pub status_word: u32,
        /// The magnetometer monitor's verdict (`adcs_core::estimation::mag_monitor::MagFault`: 0 healthy,
        /// 1 magnitude, 2 frozen).
        pub mag_fault: u8,
        /// The gyro monitor's verdict (`adcs_core::estimation::gyro_monitor::GyroFault`: 0 healthy,
        /// 1 inconsistent with the magnetometer-derived rate, 2 frozen, 3 silent).
        pub gyro_fault: u8,
    }
}

/// Lit threshold of the coarse sun sensors (fraction of the full-Sun current): a face below it is unlit.
const CSS_LIT_THRESHOLD: f64 = 0.05;

/// 1σ direction error of an underdetermined CSS fit (one or two independent faces lit), rad: the
/// unobserved components are below the lit threshold plus 3σ of the shipped scenarios' 0.005 current
/// noise, |c| < 0.065, taken as uniform: 0.065/√3 ≈ 0.0375 rad (2.1°) per axis, against the 0.02 rad of a
/// full fit.
const CSS_DEAD_ZONE_SIGMA_RAD: f64 = (CSS_LIT_THRESHOLD + 3.0 * 0.005) / 1.732_050_807_568_877_2;

/// Coarse-sun-sensor processing configuration for the six body faces.
fn css_config<T: Real>() -> Result<CssConfig<T>, RunError> {
    let l = T::lit;
    let normals = [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
    ];
    let imax = [T::one(); 6];
    CssConfig::new(
        &normals,
        &imax,
        CssThresholds {
            eclipse_threshold: l(0.02),
            lit_threshold: l(CSS_LIT_THRESHOLD),
            glint_max: l(1.3),
            max_residual: l(0.2),
            max_norm_error: l(0.4),
        },
    )
    .map_err(cfg_err("coarse sun sensors"))
}

/// The flight software in its scalar.
enum Flight<T: Real> {
    Cycle {
        cfg: FswConfig<T>,
        st: FswState<T>,
        css: CssConfig<T>,
    },
}

/// One cycle's flight output in f64 for the harness.
#[derive(Debug, Clone, Copy)]
struct FlightOut {
    dipole_b_am2: Vector3<f64>,
    torque_b_nm: Vector3<f64>,
    mode: Mode,
    mode_word: u32,
    law_status: u32,
    rods_failed: [bool; 3],
    mag_fault: MagFault,
    gyro_fault: GyroFault,
    q_est: UnitQuaternion<f64>,
    omega_est: Vector3<f64>,
    bias_est: Vector3<f64>,
    sigma_att: Vector3<f64>,
    attitude_valid: bool,
    sun_b_meas: Option<Vector3<f64>>,
}

struct FlightIn<'a> {
    epoch: CoreEpoch,
    mag_b_t: Vector3<f64>,
    gyro_b: Vector3<f64>,
    css_currents: &'a [f64],
    r_i: Vector3<f64>,
    v_i: Vector3<f64>,
    truth: Option<(UnitQuaternion<f64>, Vector3<f64>)>,
    rods_failed: [bool; 3],
    rod_current_a: Option<Vector3<f64>>,
    /// Perfect knowledge: the true Sun direction in body axes while lit, given to the laws instead of
    /// the coarse sun sensors' fit (whose 85° fields of view leave a ±5° dead zone around each face
    /// normal: seed B's laws (9)/(10) act on exactly those small components).
    sun_true_b: Option<Vector3<f64>>,
}

impl<T: Real> Flight<T> {
    fn new(sc: &Scenario, orbit_rate: f64) -> Result<Self, RunError> {
        let cfg =
            FswConfig::new(fsw_params::<T>(sc, orbit_rate)?).map_err(cfg_err("flight cycle"))?;
        let mut st = FswState::default();
        let initial = match sc.fsw.initial_mode.as_str() {
            "sun_pointing" => Some(Mode::SunPointing),
            "target_tracking" => Some(Mode::TargetTracking),
            _ => None,
        };
        if let Some(m) = initial {
            st.modes.mode = m;
            st.modes.previous = m;
        }
        Ok(Flight::Cycle {
            cfg,
            st,
            css: css_config::<T>()?,
        })
    }

    fn step(&mut self, i: &FlightIn<'_>) -> FlightOut {
        let Flight::Cycle { cfg, st, css } = self;
        let c = |v: &Vector3<f64>| v.cast::<T>();
        let mut currents = [T::zero(); CSS_MAX_SENSORS];
        for (slot, x) in currents.iter_mut().zip(i.css_currents) {
            *slot = T::lit(*x);
        }
        let css_out = css::step(css, &currents);
        let (sun_b, sun_sigma_rad) = match i.sun_true_b {
            Some(s) => (Some(c(&s)), None),
            // A fit with fewer than three independent faces lit only bounds the unobserved components
            // by the lit threshold: tell the estimator (see `CSS_DEAD_ZONE_SIGMA_RAD`).
            None => (
                css_out.sun_b,
                css_out
                    .status
                    .underdetermined
                    .then(|| T::lit(CSS_DEAD_ZONE_SIGMA_RAD)),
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

enum AnyFlight {
    F32(Box<Flight<f32>>),
    F64(Box<Flight<f64>>),
}

impl AnyFlight {
    fn step(&mut self, i: &FlightIn<'_>) -> FlightOut {
        match self {
            AnyFlight::F32(f) => f.step(i),
            AnyFlight::F64(f) => f.step(i),
        }
    }
}

/// Initial orbit state (GCRF) from the scenario.
pub fn initial_orbit(
    sc: &Scenario,
    epoch: &SimEpoch,
) -> Result<(Vector3<f64>, Vector3<f64>), RunError> {
    let o = &sc.orbit;
    if let (Some(l1), Some(l2)) = (&o.tle_line1, &o.tle_line2) {
        let tle = orbit::tle::Tle::from_lines(l1, l2).map_err(|e| {
            RunError::Scenario(ScenarioError {
                file: String::new(),
                line: 0,
                field: "orbit.tle_line1".into(),
                message: e.to_string(),
            })
        })?;
        return tle.state_gcrf(epoch).map_err(|e| {
            RunError::Scenario(ScenarioError {
                file: String::new(),
                line: 0,
                field: "orbit.tle_line1".into(),
                message: e.to_string(),
            })
        });
    }
    let hp = o.perigee_altitude_m.unwrap_or(500e3);
    let ha = o.apogee_altitude_m.unwrap_or(hp);
    let re = 6_378_137.0;
    let (rp, ra) = (re + hp, re + ha);
    let el = KeplerElements {
        a_m: 0.5 * (rp + ra),
        e: (ra - rp) / (ra + rp),
        i_rad: o.inclination_deg.to_radians(),
        raan_rad: o.raan_deg.to_radians(),
        argp_rad: o.arg_perigee_deg.to_radians(),
        nu_rad: o.true_anomaly_deg.to_radians(),
    };
    Ok(el.to_state(orbit::MU_EARTH_M3_S2))
}

/// Mean motion of the orbit through `r`, `v`, rad/s.
fn n_orb_of(r: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    let e = v.norm_squared() / 2.0 - orbit::MU_EARTH_M3_S2 / r.norm();
    let a = -orbit::MU_EARTH_M3_S2 / (2.0 * e);
    (orbit::MU_EARTH_M3_S2 / a.powi(3)).sqrt()
}

/// Seed B's initial attitude (DIGEST B.6): body y along the Sun, body x in the orbit plane.
fn seed_b_sun_attitude(
    sun_i: &Vector3<f64>,
    r_i: &Vector3<f64>,
    v_i: &Vector3<f64>,
) -> UnitQuaternion<f64> {
    let y = sun_i.normalize();
    let n = r_i.cross(v_i).normalize();
    // x ⟂ y and in the orbit plane (⟂ n): x ∥ n × y.
    let x = n.cross(&y);
    let x = if x.norm() > 1e-6 {
        x.normalize()
    } else {
        r_i.normalize()
    };
    let z = x.cross(&y);
    let m = Matrix3::from_columns(&[x, y, z]);
    adcs_core::math::dcm::to_quat(&m).unwrap_or_else(|| UnitQuaternion::from_matrix(&m))
}

/// The inertia of the gravity-gradient torque.
#[derive(Clone, Copy)]
enum GgInertia {
    /// No gravity-gradient torque.
    Off,
    /// Principal axes (every off-diagonal entry exactly zero): the diagonal.
    Diagonal(Vector3<f64>),
    /// A general inertia.
    Full(Matrix3<f64>),
}

/// The truth loads at an RK4 stage: `L × B` of rods and residual dipole on the extrapolated field, gravity
/// gradient, aerodynamic torque, and the point-mass (+ J2) orbit acceleration. The values constant over a
/// tick are fields, so that the integrator inlines the whole stage (see `docs/sim-speed.md`).
struct TruthLoads<'a> {
    /// Inertial field at `field_t`, T, and its rate, T/s (linear extrapolation).
    field_b: Vector3<f64>,
    field_rate: Vector3<f64>,
    field_t: f64,
    /// Residual dipole, A·m².
    residual: Vector3<f64>,
    /// Inertia for the gravity-gradient torque.
    gg: GgInertia,
    /// Atmospheric density, kg/m³ (no aerodynamic torque unless > 0).
    rho: f64,
    aero_box: Option<&'a BoxAero>,
    aero_cyl: Option<&'a CylinderPanels>,
    /// 1 / mass, 1/kg, for the aerodynamic force on the orbit (0: no drag on the orbit).
    drag_per_kg: f64,
    /// Point mass + J2 (else point mass).
    j2: bool,
}

impl dynamics::Environment<0> for TruthLoads<'_> {
    #[inline(always)]
    fn loads(&mut self, t_stage: f64, s: &State<0>, u: &Inputs<0>) -> Loads {
        // The stage attitude, once as a matrix for the three vectors below.
        let rot_bi = s.body_from_inertial();
        let b_stage_b = rot_bi * (self.field_b + self.field_rate * (t_stage - self.field_t));
        let mut torque = (u.dipole_b_am2 + self.residual).cross(&b_stage_b) + u.torque_b_nm;
        let mut drag_b = Vector3::zeros();
        match &self.gg {
            GgInertia::Off => {}
            GgInertia::Diagonal(d) => {
                let r_b = rot_bi * s.r_i_m;
                torque += gravity_gradient::torque_b_diag(orbit::MU_EARTH_M3_S2, &r_b, d);
            }
            GgInertia::Full(inertia) => {
                let r_b = rot_bi * s.r_i_m;
                torque += gravity_gradient::torque_b(orbit::MU_EARTH_M3_S2, &r_b, inertia);
            }
        }
        if self.rho > 0.0 {
            let v_rel_i =
                s.v_i_m_s - Vector3::new(0.0, 0.0, dynamics::EARTH_RATE_RAD_S).cross(&s.r_i_m);
            let v_rel_b = rot_bi * v_rel_i;
            if let Some(a) = self.aero_box {
                // `BoxAero::torque_b` is `r_cp × force_b`: the force is computed once for both.
                let f_b = a.force_b(self.rho, &v_rel_b);
                torque += a.r_cp_b_m.cross(&f_b);
                drag_b += f_b;
            }
            if let Some(c) = self.aero_cyl {
                torque += c.torque_b(self.rho, &v_rel_b);
                if self.drag_per_kg > 0.0 {
                    drag_b += c.force_b(self.rho, &v_rel_b);
                }
            }
        }
        let mut accel = if self.j2 {
            orbit::gravity::accel_point_mass_j2(
                &s.r_i_m,
                orbit::MU_EARTH_M3_S2,
                orbit::R_EARTH_M,
                orbit::J2,
            )
        } else {
            dynamics::environment::point_mass_accel_i(orbit::MU_EARTH_M3_S2, &s.r_i_m)
        };
        if self.drag_per_kg > 0.0 {
            accel += orbit::drag::accel_from_body_force_i(&rot_bi, &drag_b, self.drag_per_kg);
        }
        Loads {
            torque_b_nm: torque,
            accel_i_m_s2: accel,
        }
    }
}

struct Channels {
    truth: Channel,
    est: Channel,
    sens: Channel,
    cmd: Channel,
    env: Channel,
    mode: Channel,
    tf: Channel,
}

fn open_log(path: &std::path::Path, epoch_unix_ns: u64) -> Result<(McapLog, Channels), LogError> {
    let mut log = McapLog::create(path, epoch_unix_ns, 1.0)?;
    let ch = Channels {
        truth: log.add_channel(
            "/truth/attitude",
            "adcs.TruthAttitude",
            &object_schema(
                "adcs.TruthAttitude",
                &[
                    ("t_s", "number"),
                    ("q_ib_wxyz", "array<4>"),
                    ("omega_ib_b_rad_s", "array<3>"),
                    ("rate_deg_s", "number"),
                    ("r_i_m", "array<3>"),
                    ("sun_angle_deg", "number"),
                ],
            ),
        )?,
        est: log.add_channel(
            "/fsw/estimate",
            "adcs.Estimate",
            &object_schema(
                "adcs.Estimate",
                &[
                    ("t_s", "number"),
                    ("q_ib_wxyz", "array<4>"),
                    ("omega_ib_b_rad_s", "array<3>"),
                    ("bias_b_rad_s", "array<3>"),
                    ("sigma_att_deg", "array<3>"),
                    ("attitude_valid", "boolean"),
                    ("error_deg", "number"),
                ],
            ),
        )?,
        sens: log.add_channel(
            "/sensors",
            "adcs.Sensors",
            &object_schema(
                "adcs.Sensors",
                &[
                    ("t_s", "number"),
                    ("mag_b_t", "array<3>"),
                    ("gyro_b_rad_s", "array<3>"),
                    ("sun_b", "array<3>"),
                    ("sun_valid", "boolean"),
                ],
            ),
        )?,
        cmd: log.add_channel(
            "/fsw/command",
            "adcs.Command",
            &object_schema(
                "adcs.Command",
                &[
                    ("t_s", "number"),
                    ("dipole_b_am2", "array<3>"),
                    ("law_status", "integer"),
                    ("torque_b_nm", "array<3>"),
                    ("rod_current_a", "array<3>"),
                    ("rods_failed", "array<3, boolean>"),
                ],
            ),
        )?,
        env: log.add_channel(
            "/environment",
            "adcs.Environment",
            &object_schema(
                "adcs.Environment",
                &[
                    ("t_s", "number"),
                    ("b_field_i_t", "array<3>"),
                    ("b_field_b_t", "array<3>"),
                    ("sun_i", "array<3>"),
                    ("sunlit_fraction", "number"),
                    ("density_kg_m3", "number"),
                ],
            ),
        )?,
        mode: log.add_channel(
            "/fsw/mode",
            "adcs.Mode",
            &object_schema(
                "adcs.Mode",
                &[
                    ("t_s", "number"),
                    ("mode", "integer"),
                    ("mode_name", "string"),
                    ("status_word", "integer"),
                    ("mag_fault", "integer"),
                    ("gyro_fault", "integer"),
                ],
            ),
        )?,
        tf: log.add_channel("/tf", "foxglove.FrameTransform", &frame_transform_schema())?,
    };
    Ok((log, ch))
}

fn mode_name(m: Mode) -> &'static str {
    match m {
        Mode::Safe => "safe",
        Mode::Detumble => "detumble",
        Mode::SunAcquisition => "sun_acquisition",
        Mode::SunPointing => "sun_pointing",
        Mode::TargetTracking => "target_tracking",
    }
}

/// Runs a scenario end to end.
pub fn run(sc: &Scenario, opts: &RunOptions) -> Result<RunResult, RunError> {
    let wall0 = std::time::Instant::now();
    let cpu0 = thread_cpu_s();
    let duration = opts.duration_s.unwrap_or(sc.duration_s);
    let seed = opts.seed.unwrap_or(sc.seed);
    let (y, mo, d, h, mi, s, ns) = parse_epoch(&sc.epoch_utc).ok_or_else(|| ScenarioError {
        file: String::new(),
        line: 0,
        field: "epoch_utc".into(),
        message: "unparsable".into(),
    })?;
    let epoch0 = SimEpoch::from_utc(y, mo, d, h, mi, f64::from(s) + f64::from(ns) * 1e-9);
    let core_epoch0 = CoreEpoch::from_utc(y, mo, d, h, mi, s, ns).map_err(cfg_err("epoch_utc"))?;
    let unix_ns = {
        let days = adcs_core::models::time::days_from_civil(y, mo, d)
            - adcs_core::models::time::days_from_civil(1970, 1, 1);
        (days as i128 * 86_400_000_000_000
            + (i128::from(h) * 3600 + i128::from(mi) * 60 + i128::from(s)) * 1_000_000_000
            + i128::from(ns))
        .max(0) as u64
    };

    // Truth spacecraft.
    let j = sc
        .spacecraft
        .truth_inertia_kgm2
        .unwrap_or(sc.spacecraft.inertia_kgm2);
    let inertia = Matrix3::from_diagonal(&v3(j));
    let body = Spacecraft::<0>::new(inertia, v3(sc.spacecraft.internal_momentum_b_nms), [], true)
        .map_err(cfg_err("spacecraft.inertia_kgm2 / internal_momentum_b_nms"))?;
    let (r0, v0) = initial_orbit(sc, &epoch0)?;
    let n_orb = n_orb_of(&r0, &v0);
    let period = 2.0 * std::f64::consts::PI / n_orb;
    let sun0 = truth_sun::sun_unit_gcrf(&epoch0);
    let q_io0 = adcs_core::app::trajectory_frame(&r0, &v0).unwrap_or_else(UnitQuaternion::identity);
    let q0 = match sc.initial.attitude.as_str() {
        "seed_b_sun" => seed_b_sun_attitude(&sun0, &r0, &v0),
        "trajectory" => {
            let w = sc.initial.q_ib_wxyz;
            q_io0
                * UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w[0], w[1], w[2], w[3]))
        }
        _ => {
            let w = sc.initial.q_ib_wxyz;
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w[0], w[1], w[2], w[3]))
        }
    };
    let mut omega0 = v3(sc.initial.omega_ib_b_deg_s).map(f64::to_radians);
    if sc.initial.attitude == "trajectory" {
        // Relative rate given: add the trajectory frame's own rate (n about its Y axis) in body axes.
        omega0 += q0.inverse() * (q_io0 * Vector3::new(0.0, n_orb, 0.0));
    }
    let mut x = State::<0>::at_rest(r0, v0)
        .with_attitude(q0)
        .with_rate(omega0);

    let aero_box = match (sc.spacecraft.aero.as_str(), sc.spacecraft.box_dims_m) {
        ("box", Some(dm)) => Some(
            BoxAero::new(
                dm[0],
                dm[1],
                dm[2],
                sc.spacecraft.drag_coefficient,
                v3(sc.spacecraft.cop_offset_b_m),
            )
            .map_err(cfg_err("spacecraft.box_dims_m / cop_offset_b_m"))?,
        ),
        _ => None,
    };
    let aero_cyl = (sc.spacecraft.aero == "seed_b_cylinder").then(CylinderPanels::seed_b);
    let atmosphere: Option<Box<dyn Atmosphere>> = match sc.environment.atmosphere.as_str() {
        "exponential" => Some(Box::new(atmosphere::exponential::Exponential)),
        "us1976" => Some(Box::new(atmosphere::us1976::Us1976)),
        "nrlmsise00" => Some(Box::new(atmosphere::msis::Nrlmsise00::new(
            atmosphere::msis::SpaceWeather {
                f107_sfu: sc.environment.f107,
                f107a_sfu: sc.environment.f107a,
                ap: sc.environment.ap,
            },
        ))),
        _ => None,
    };
    let residual = v3(sc.spacecraft.residual_dipole_b_am2);
    let j2 = sc.orbit.gravity == "j2";
    let drag_per_kg = if sc.orbit.drag && sc.spacecraft.mass_kg > 0.0 {
        1.0 / sc.spacecraft.mass_kg
    } else {
        0.0
    };
    let mut guard = RunGuard::new(&r0, &v0, j2);
    let gg_inertia = if !sc.environment.gravity_gradient {
        GgInertia::Off
    } else if inertia == Matrix3::from_diagonal(&inertia.diagonal()) {
        GgInertia::Diagonal(inertia.diagonal())
    } else {
        GgInertia::Full(inertia)
    };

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

    let mut flight = match sc.fsw.scalar.as_str() {
        "f64" => AnyFlight::F64(Box::new(Flight::<f64>::new(sc, n_orb)?)),
        _ => AnyFlight::F32(Box::new(Flight::<f32>::new(sc, n_orb)?)),
    };
    let perfect = sc.fsw.knowledge == "perfect";
    let (_, pointing_axis_b) = axis_of(&sc.fsw.spin_axis);
    let pointing_axis_b = if sc.fsw.sun_pointing_law.starts_with("seed_b") {
        Vector3::y()
    } else {
        pointing_axis_b
    };

    let mut log = match &opts.out {
        Some(p) => Some(open_log(p, unix_ns)?),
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

    let mut earth = EarthFrame::new(&epoch0, EarthRotationModel::PrecessionNutation);
    let mut earth_t0 = 0.0;
    let mut field_coeffs_epoch = f64::NEG_INFINITY;
    let mut coeffs = adcs_core::models::igrf::IgrfCoeffs::<f64>::at(core_epoch0).0;
    let mut currents = Vec::with_capacity(6);
    let (mut sun_pos, mut rho) = (Vector3::x(), 0.0);
    let mut sun_eph = truth_sun::SunEphemeris::default();
    let (mut field_b, mut field_rate, mut field_t, mut field_next_t) =
        (Vector3::zeros(), Vector3::zeros(), f64::NAN, 0.0);
    let mut omega_prev_mean = omega0;
    let mut timeline: Vec<(f64, String)> = Vec::new();
    let mut last_mode: Option<Mode> = None;
    let mut first_sp: Option<f64> = None;
    let (mut sa_sum, mut sa_n, mut sa_max) = (0.0, 0u64, 0.0f64);
    let mut sp_axis_max: Option<f64> = None;
    let (mut ke_sum, mut ke_n) = (0.0, 0u64);
    let mut rod_energy = 0.0;
    let mut rods_declared_failed_s: [Option<f64>; 3] = [None; 3];
    let mut mag_declared_failed: Option<(f64, String)> = None;
    let mut mag_frozen_sample: Option<Vector3<f64>> = None;
    let mut gyro_declared_failed: Option<(f64, String)> = None;
    let mut gyro_frozen_sample: Option<Vector3<f64>> = None;
    let mut attack_cos_min_late = 1.0f64;
    let mut fsw_samples: Vec<f64> =
        Vec::with_capacity((n_ticks / FLIGHT_TIMING_EVERY + 1) as usize);
    let mut below_since: Option<f64> = None;
    let mut detumbled_at: Option<f64> = None;
    let mut series = Series::default();
    let mut stopped = false;
    let mut rod_sense = RodCurrentSense::new(se.rod_current_noise_a, seed, 5)
        .map_err(cfg_err("sensors.rod_current_noise_a"))?;
    let mut sensed_current_a: Option<Vector3<f64>> = None;
    let failed_mask = sc.actuators.failed_mask();
    let failed_any = failed_mask.contains(&true);
    let rod_k = sc.actuators.rod_am2_per_a;
    let rod_r = sc.actuators.rod_resistance_ohm;
    let mut t = 0.0;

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
            let rods_dead = failed_any && t >= sc.actuators.rod_failure_time_s;
            let epoch = epoch0.add_seconds(t);
            let core_epoch = core_epoch0.add_seconds(t);
            if t - earth_t0 > orbit::propagator::EARTH_FRAME_REFRESH_S {
                earth = EarthFrame::new(&epoch, EarthRotationModel::PrecessionNutation);
                earth_t0 = t;
            }
            if t - field_coeffs_epoch > 86_400.0 {
                coeffs = adcs_core::models::igrf::IgrfCoeffs::<f64>::at(core_epoch).0;
                field_coeffs_epoch = t;
            }
            let q_true = x.attitude();
            // The Earth-fixed frame is needed at the field refresh and for the series only.
            let refresh = t >= field_next_t;
            let rot_ei = if refresh || opts.keep_series {
                earth.ecef_from_gcrf(t - earth_t0)
            } else {
                Matrix3::identity()
            };
            // Truth field every FIELD_PERIOD_S, linearly extrapolated in between (the field along the
            // orbit is smooth: the second-order term over 1 s is ~1e-5 of |B|; measured by sim_dyn's
            // env-sampling test as 3e-5 deg of attitude over an orbit).
            if refresh {
                let r_e = rot_ei * x.r_i_m;
                let (b_e, _) = adcs_core::models::igrf::field_ecef_with(
                    &coeffs,
                    &r_e,
                    sc.environment.igrf_degree,
                );
                let b_new = rot_ei.transpose() * b_e;
                field_rate = if field_t.is_finite() {
                    (b_new - field_b) / (t - field_t)
                } else {
                    Vector3::zeros()
                };
                field_b = b_new;
                field_t = t;
                field_next_t = t + FIELD_PERIOD_S - 1e-9;
                // The Sun (≈1°/day) and the density (scale height ≥ 50 km against ≤ 10 m/s of radial
                // speed on these orbits) are refreshed at the same 1 s period and held.
                sun_pos = sun_eph.position_gcrf_m(&epoch);
                rho = atmosphere
                    .as_ref()
                    .map_or(0.0, |a| a.density_kg_m3(&epoch, &r_e));
                guard.check_altitude(t, &r_e)?;
            }
            let b_i = field_b + field_rate * (t - field_t);
            let sun_i = sun_pos.normalize();
            let lit = eclipse::sunlit_fraction(&x.r_i_m, &sun_pos);
            let b_b = q_true.inverse() * b_i;
            let sun_b_true = q_true.inverse() * sun_i;

            // Sensors.
            // An injected failure keeps the noise draws (the other sensors' streams are unchanged).
            let mag_meas = match se.mag_failure.as_str() {
                "dead" if t >= se.mag_failure_time_s => {
                    mag.measure(&Vector3::zeros(), &Vector3::zeros())
                }
                "frozen" if t >= se.mag_failure_time_s => {
                    let m = mag.measure(&b_b, &Vector3::zeros());
                    *mag_frozen_sample.get_or_insert(m)
                }
                _ => mag.measure(&b_b, &Vector3::zeros()),
            };
            let gyro_meas = match se.gyro_failure.as_str() {
                "dead" if t >= se.gyro_failure_time_s => gyro.measure(&Vector3::zeros()),
                "frozen" if t >= se.gyro_failure_time_s => {
                    let m = gyro.measure(&omega_prev_mean);
                    *gyro_frozen_sample.get_or_insert(m)
                }
                _ => gyro.measure(&omega_prev_mean),
            };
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
                rods_failed: if rods_dead && sc.actuators.rod_failure_reported {
                    failed_mask
                } else {
                    [false; 3]
                },
                rod_current_a: sensed_current_a,
                sun_true_b: (perfect && lit > 0.0).then_some(sun_b_true),
            });
            if let Some(t0) = t_fsw {
                fsw_samples.push(t0.elapsed().as_secs_f64());
            }

            // Statistics and log at the tick start.
            let rate = x.omega_ib_b.norm();
            if rate < 1f64.to_radians() {
                let since = *below_since.get_or_insert(t);
                if t - since >= DETUMBLED_HOLD_S && detumbled_at.is_none() {
                    detumbled_at = Some(since);
                }
            } else {
                below_since = None;
            }
            for (d, failed) in rods_declared_failed_s.iter_mut().zip(fo.rods_failed) {
                if failed && d.is_none() {
                    *d = Some(t);
                }
            }
            if fo.mag_fault != MagFault::None && mag_declared_failed.is_none() {
                let why = if fo.mag_fault == MagFault::Frozen {
                    "frozen"
                } else {
                    "magnitude"
                };
                mag_declared_failed = Some((t, why.to_owned()));
            }
            if fo.gyro_fault != GyroFault::None && gyro_declared_failed.is_none() {
                let why = match fo.gyro_fault {
                    GyroFault::Frozen => "frozen",
                    GyroFault::Silent => "silent",
                    _ => "inconsistent",
                };
                gyro_declared_failed = Some((t, why.to_owned()));
            }
            if last_mode != Some(fo.mode) {
                timeline.push((t, mode_name(fo.mode).to_owned()));
                last_mode = Some(fo.mode);
            }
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
            if t >= 0.5 * duration {
                // Spatial angle of attack α_n (seed A): body x against the flow (velocity relative to
                // the co-rotating atmosphere); the largest angle is the smallest cosine.
                let v_rel_i =
                    x.v_i_m_s - Vector3::new(0.0, 0.0, dynamics::EARTH_RATE_RAD_S).cross(&x.r_i_m);
                attack_cos_min_late =
                    attack_cos_min_late.min((q_true * Vector3::x()).dot(&v_rel_i.normalize()));
            }
            if fo.mode == Mode::SunPointing {
                let t_sp = *first_sp.get_or_insert(t);
                if lit > 0.99 {
                    sa_sum += sun_angle;
                    sa_n += 1;
                    sa_max = sa_max.max(sun_angle);
                }
                if t - t_sp > period {
                    let m = x.omega_ib_b.abs().max().to_degrees();
                    sp_axis_max = Some(sp_axis_max.map_or(m, |p: f64| p.max(m)));
                }
            }
            let err = if fo.attitude_valid && !perfect {
                let e = adcs_core::math::quat::phi(&fo.q_est, &q_true);
                ke_sum += e * e;
                ke_n += 1;
                e.to_degrees()
            } else {
                f64::NAN
            };
            let torque_log = fo.torque_b_nm;
            if logging {
                let wxyz = |q: &UnitQuaternion<f64>| [q.w, q.i, q.j, q.k];
                if let Some((log, ch)) = log.as_mut() {
                    log.write(
                        ch.truth,
                        t,
                        &msg::Truth {
                            t_s: t,
                            q_ib_wxyz: wxyz(&q_true),
                            omega_ib_b_rad_s: arr3(&x.omega_ib_b),
                            rate_deg_s: rate.to_degrees(),
                            r_i_m: arr3(&x.r_i_m),
                            sun_angle_deg: sun_angle,
                        },
                    )?;
                    log.write(
                        ch.est,
                        t,
                        &msg::Estimate {
                            t_s: t,
                            q_ib_wxyz: wxyz(&fo.q_est).map(|x| x as f32),
                            omega_ib_b_rad_s: f32x3(&fo.omega_est),
                            bias_b_rad_s: f32x3(&fo.bias_est),
                            sigma_att_deg: f32x3(&fo.sigma_att.map(f64::to_degrees)),
                            attitude_valid: fo.attitude_valid,
                            error_deg: if err.is_finite() { err as f32 } else { -1.0 },
                        },
                    )?;
                    let sun_meas = fo.sun_b_meas.unwrap_or_else(Vector3::zeros);
                    log.write(
                        ch.sens,
                        t,
                        &msg::Sensors {
                            t_s: t,
                            mag_b_t: f32x3(&mag_meas),
                            gyro_b_rad_s: f32x3(&gyro_meas),
                            sun_b: f32x3(&sun_meas),
                            sun_valid: fo.sun_b_meas.is_some(),
                        },
                    )?;
                    log.write(
                        ch.cmd,
                        t,
                        &msg::Command {
                            t_s: t,
                            dipole_b_am2: f32x3(&fo.dipole_b_am2),
                            torque_b_nm: f32x3(&torque_log),
                            law_status: fo.law_status,
                            rod_current_a: f32x3(&sensed_current_a.unwrap_or_else(Vector3::zeros)),
                            rods_failed: fo.rods_failed,
                        },
                    )?;
                    log.write(
                        ch.env,
                        t,
                        &msg::Environment {
                            t_s: t,
                            b_field_i_t: f32x3(&b_i),
                            b_field_b_t: f32x3(&b_b),
                            sun_i: f32x3(&sun_i),
                            sunlit_fraction: lit as f32,
                            density_kg_m3: rho as f32,
                        },
                    )?;
                    log.write(
                        ch.mode,
                        t,
                        &msg::ModeMsg {
                            t_s: t,
                            mode: fo.mode as u8,
                            mode_name: mode_name(fo.mode),
                            status_word: fo.mode_word,
                            mag_fault: fo.mag_fault as u8,
                            gyro_fault: fo.gyro_fault as u8,
                        },
                    )?;
                    log.write(
                        ch.tf,
                        t,
                        &FrameTransform::new(unix_ns, t, "eci", "body", [0.0; 3], wxyz(&q_true)),
                    )?;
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
                }
            }

            // Actuators and truth integration over the tick.
            let mut command = if sc.actuators.magnetorquers_enabled {
                fo.dipole_b_am2
            } else {
                Vector3::zeros()
            };
            // A failed rod is open: no current, no dipole, whatever the command.
            if rods_dead {
                for (m, dead) in command.iter_mut().zip(failed_mask) {
                    if dead {
                        *m = 0.0;
                    }
                }
            }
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
            let w_before = x.omega_ib_b;
            let mut ts = t;
            for seg in schedule.segments() {
                let i_a = seg.dipole_b_am2 / rod_k;
                rod_energy += i_a.norm_squared() * rod_r * seg.duration_s;
                let mut env = TruthLoads {
                    field_b,
                    field_rate,
                    field_t,
                    residual,
                    gg: gg_inertia,
                    rho,
                    aero_box: aero_box.as_ref(),
                    aero_cyl: aero_cyl.as_ref(),
                    drag_per_kg,
                    j2,
                };
                let u = Inputs {
                    dipole_b_am2: seg.dipole_b_am2,
                    torque_b_nm: torque_cmd,
                    ..Inputs::default()
                };
                ts = dynamics::integrate(&body, &mut env, &mut x, &u, ts, seg.duration_s, 0.1)
                    .ok_or(RunError::Diverged { t_s: ts })?;
            }
            guard.check_state(ts, &x.q_ib, &x.omega_ib_b, &x.r_i_m, &x.v_i_m_s)?;
            omega_prev_mean = 0.5 * (w_before + x.omega_ib_b);
            if let Some(pb) = &progress
                && k % 1000 == 0
            {
                pb.set_position(k);
                pb.set_message(format!("{t:.0} s"));
            }
        }
        t = n_ticks as f64 * dt;
        Ok(())
    })();

    if let Some(pb) = &progress {
        pb.finish_and_clear();
    }
    // Finish the log on every path, error included.
    let mut log_messages = 0;
    let mcap = if let Some((mut l, _)) = log {
        let path = l.path().to_path_buf();
        log_messages = l.finish()?.messages;
        Some(path)
    } else {
        None
    };
    let diverged = result.is_err();
    result?;

    let wall = wall0.elapsed().as_secs_f64();
    let cpu = cpu0.and_then(|c0| Some(thread_cpu_s()? - c0));
    let time_to_1deg = detumbled_at;
    let summary = Summary {
        scenario: sc.name.clone(),
        scalar: sc.fsw.scalar.clone(),
        simulated_s: t,
        stopped_early: stopped || diverged,
        initial_rate_deg_s: omega0.norm().to_degrees(),
        final_rate_deg_s: x.omega_ib_b.norm().to_degrees(),
        time_to_1deg_s: time_to_1deg,
        orbits_to_1deg: time_to_1deg.map(|t| t / period),
        orbit_period_s: period,
        final_mode: last_mode.map_or("none", mode_name).to_owned(),
        mode_timeline: timeline,
        sun_angle_mean_deg: (sa_n > 0).then(|| sa_sum / sa_n as f64),
        sun_angle_max_deg: (sa_n > 0).then_some(sa_max),
        sun_pointing_max_axis_rate_deg_s: sp_axis_max,
        knowledge_error_rms_deg: (ke_n > 0).then(|| (ke_sum / ke_n as f64).sqrt().to_degrees()),
        rod_energy_j: rod_energy,
        rods_declared_failed_s,
        mag_declared_failed,
        gyro_declared_failed,
        attack_angle_max_late_deg: attack_cos_min_late.clamp(-1.0, 1.0).acos().to_degrees(),
        reorientation_error_deg: sc.fsw.target_q_ob_wxyz.and_then(|q| {
            let target = adcs_core::math::quat::from_wxyz(q[0], q[1], q[2], q[3])?;
            let q_io = adcs_core::app::trajectory_frame(&x.r_i_m, &x.v_i_m_s)?;
            Some(adcs_core::math::quat::phi(&target, &(q_io.inverse() * x.attitude())).to_degrees())
        }),
        log_messages,
        wall_s: wall,
        speed: if wall > 0.0 { t / wall } else { 0.0 },
        cpu_s: cpu,
        speed_cpu: cpu.filter(|c| *c > 0.0).map(|c| t / c),
        flight_cycle_us: {
            fsw_samples.sort_by(f64::total_cmp);
            let keep = &fsw_samples[..(fsw_samples.len() * 99).div_ceil(100)];
            if keep.is_empty() {
                0.0
            } else {
                1e6 * keep.iter().sum::<f64>() / keep.len() as f64
            }
        },
    };
    Ok(RunResult {
        summary,
        series,
        mcap,
    })
}
