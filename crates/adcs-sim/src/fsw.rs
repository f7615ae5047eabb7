//! Flight-software harness: runs the `adcs-core` flight cycle in the loop, in `f32` or `f64`.
//!
//! The scenario becomes the flight configuration ([`fsw_params`]); [`FlightSoftware`] holds the
//! configuration and state of the flight cycle in the scenario's scalar and steps it once per tick with
//! the sensor samples of [`FlightIn`], exactly as the on-board task does (coarse-sun-sensor processing by
//! [`adcs_core::estimation::css`], then [`adcs_core::app::step`]), returning [`FlightOut`] in `f64`.

use crate::run::{RunError, cfg_err};
use crate::scenario::Scenario;
use adcs_core::ConfigError;
use adcs_core::Real;
use adcs_core::actuation::dipole::DipoleConfig;
use adcs_core::actuation::rod_monitor::RodMonitorConfig;
use adcs_core::app::{self, FswConfig, FswInput, FswParams, FswState, SunPointingLaw};
use adcs_core::control::{bdot, quaternion_feedback, safe_sun_spin, sun_pointing_seed_b};
use adcs_core::estimation::css::{self, CSS_MAX_SENSORS, CssConfig, CssThresholds};
use adcs_core::estimation::gyro_monitor::{GyroFault, GyroMonitorConfig};
use adcs_core::estimation::mag_monitor::{MagFault, MagMonitorConfig};
use adcs_core::estimation::{mekf, triad::TriadConfig};
use adcs_core::models::time::Epoch as CoreEpoch;
use adcs_core::modes::{Mode, ModeCommand, ModeConfig};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// The spin law's axis (`fsw.spin_axis`: `"x"`, `"y"`, else z) and the same as a body vector.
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
pub(crate) enum Flight<T: Real> {
    Cycle {
        cfg: FswConfig<T>,
        st: FswState<T>,
        css: CssConfig<T>,
    },
}

/// One cycle's flight output in f64 for the harness.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FlightOut {
    pub(crate) dipole_b_am2: Vector3<f64>,
    pub(crate) torque_b_nm: Vector3<f64>,
    pub(crate) mode: Mode,
    pub(crate) mode_word: u32,
    pub(crate) law_status: u32,
    pub(crate) rods_failed: [bool; 3],
    pub(crate) mag_fault: MagFault,
    pub(crate) gyro_fault: GyroFault,
    pub(crate) q_est: UnitQuaternion<f64>,
    pub(crate) omega_est: Vector3<f64>,
    pub(crate) bias_est: Vector3<f64>,
    pub(crate) sigma_att: Vector3<f64>,
    pub(crate) attitude_valid: bool,
    pub(crate) sun_b_meas: Option<Vector3<f64>>,
}

/// One cycle's sensor samples (and what perfect knowledge gives) in f64 from the harness.
pub(crate) struct FlightIn<'a> {
    pub(crate) epoch: CoreEpoch,
    pub(crate) mag_b_t: Vector3<f64>,
    pub(crate) gyro_b: Vector3<f64>,
    pub(crate) css_currents: &'a [f64],
    pub(crate) r_i: Vector3<f64>,
    pub(crate) v_i: Vector3<f64>,
    pub(crate) truth: Option<(UnitQuaternion<f64>, Vector3<f64>)>,
    pub(crate) rods_failed: [bool; 3],
    pub(crate) rod_current_a: Option<Vector3<f64>>,
    /// Perfect knowledge: the true Sun direction in body axes while lit, given to the laws instead of
    /// the coarse sun sensors' fit (whose 85° fields of view leave a ±5° dead zone around each face
    /// normal: seed B's laws (9)/(10) act on exactly those small components).
    pub(crate) sun_true_b: Option<Vector3<f64>>,
}

impl<T: Real> Flight<T> {
    fn new(sc: &Scenario, orbit_rate: f64) -> Result<Self, RunError> {
        let cfg =
            FswConfig::new(fsw_params::<T>(sc, orbit_rate)?).map_err(cfg_err("flight cycle"))?;
        // The scenario validated `fsw.initial_mode`; DETUMBLE is the state after separation.
        let st = match sc.fsw.initial_mode.as_str() {
            "sun_pointing" => FswState::starting_in(Mode::SunPointing),
            "target_tracking" => FswState::starting_in(Mode::TargetTracking),
            _ => FswState::default(),
        };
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

/// The flight cycle in the scenario's scalar (`fsw.scalar`: `"f64"`, else `f32`).
pub(crate) enum FlightSoftware {
    F32(Box<Flight<f32>>),
    F64(Box<Flight<f64>>),
}

impl FlightSoftware {
    /// The flight cycle configured from the scenario, for an orbit of mean motion `orbit_rate_rad_s`.
    pub(crate) fn new(sc: &Scenario, orbit_rate_rad_s: f64) -> Result<Self, RunError> {
        Ok(match sc.fsw.scalar.as_str() {
            "f64" => Self::F64(Box::new(Flight::<f64>::new(sc, orbit_rate_rad_s)?)),
            _ => Self::F32(Box::new(Flight::<f32>::new(sc, orbit_rate_rad_s)?)),
        })
    }

    /// One flight cycle.
    pub(crate) fn step(&mut self, i: &FlightIn<'_>) -> FlightOut {
        match self {
            Self::F32(f) => f.step(i),
            Self::F64(f) => f.step(i),
        }
    }
}
/// The body axis whose angle to the Sun the summary reports: body y for the seed B laws, else the spin
/// axis (the axis the mode manager points at the Sun, see [`fsw_params`]).
pub(crate) fn pointing_axis_b(sc: &Scenario) -> Vector3<f64> {
    let (_, axis_b) = axis_of(&sc.fsw.spin_axis);
    if sc.fsw.sun_pointing_law.starts_with("seed_b") {
        Vector3::y()
    } else {
        axis_b
    }
}
