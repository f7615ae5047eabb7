//! Seed A's Fourier reorientation program (eq. (18), DIGEST A.12) flown in the closed loop: a
//! [`ControlLaw`] around the built-in cycle ([`WithLaw`]: its MEKF, mode manager and FDIR keep running),
//! selected by `fsw.program = "fourier"`.
//!
//! How the program flies, and why:
//! * **Feed-forward.** The on-board evaluator [`adcs_core::guidance::fourier::step`] gives the program
//!   torque `M_p(t)`, evaluated every `fsw.fourier_dt_s` and held over it, saturated per axis at
//!   `fsw.fourier_max_torque_nm`: the zero-order hold and limit the optimiser
//!   ([`crate::analysis::fourier_optimal`]) evaluated the program with, so that with the on-board model
//!   equal to the optimiser's the reference below is the optimiser's own trajectory.
//! * **Reference.** (18) is an open-loop torque history with no end condition built in: flown alone it
//!   ends wherever knowledge error, the model's error and the disturbances leave it. The reference is the
//!   on-board model's trajectory under `M_p`: seed A eqs. (2)+(5) with the absolute rate,
//!   `J ω̇ + ω × Jω = M_p + M_gg + M_a`, `2 q̇_ob = q_ob ∘ (ω − A(q_ob)(0, ω₀, 0))`, from
//!   `fsw.fourier_q0_ob_wxyz` at rest relative to the trajectory frame, integrated on board by RK4 over
//!   each cycle ([`GgAeroModel`] for (A-u2)+(A-u3) with ρ = [`MODEL_DENSITY_KG_M3`] and c₀ =
//!   [`MODEL_DRAG_COEFFICIENT`], the optimiser's).
//! * **Feedback.** Quaternion PD ([`adcs_core::control::quaternion_feedback`], no gyroscopic or
//!   feed-forward term: `M_p` is the feed-forward) on the error between the estimate (body → trajectory
//!   frame, from the MEKF and the GNSS position and velocity) and the reference, with the gains of the
//!   built-in terminal hold (ω_n = [`FEEDBACK_OMEGA_N_RAD_S`], ζ = [`FEEDBACK_ZETA`], from the on-board
//!   inertia). The command is `M_p + M_fb`, saturated as a whole to `actuators.torque_limit_nm`.
//! * **After `t_k`** (`fsw.manoeuvre_s`) the reference is the target `fsw.target_q_ob_wxyz` at rest
//!   relative to the trajectory frame, and the feed-forward holds it there in the model
//!   (`ω × Jω − M_gg − M_a`).
//! * **Other modes** (detumble, safe, Sun pointing): the built-in law's command
//!   ([`LawCommand::Builtin`]); the program clock starts at the first cycle in target tracking and
//!   pauses while the mode manager is in another mode (the reference waits with it).
//!
//! The on-board model's inertia is the flight configuration's `spacecraft.inertia_kgm2` (the built-in
//! cycle's; the truth flies `spacecraft.truth_inertia_kgm2` when set) and its centre of pressure
//! `fsw.model_cop_offset_b_m` (default: the truth's); [`onboard_problem`] gives the same model as a
//! [`FourierProblem`], so a program optimised for it is the one the reference follows.

use crate::analysis::fourier_optimal::{
    FourierCoefficients, FourierProblem, MAX_TERMS, OnboardModel,
};
use crate::fsw::{ControlLaw, FlightIn, FlightOut, FswError, LawCommand, Mode, WithLaw};
use crate::initial::Initial;
use crate::run::{RunError, RunOptions, RunResult, cfg_err, run_with};
use crate::scenario::{AeroModel, FswProgram, Scenario};
use adcs_core::actuation::dipole::saturate_box_exact;
use adcs_core::control::quaternion_feedback::{
    self as qf, PdGains, TrackingConfig, TrackingInput, TrackingState,
};
use adcs_core::guidance::fourier::{self, FourierConfig, FourierState};
use adcs_core::guidance::inverse_dynamics::{
    DisturbanceModel, GgAeroModel, GgAeroParams, orbit_rate_b,
};
use adcs_core::math::quat;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Atmospheric density of the on-board aerodynamic model, kg/m³ (the optimiser's, DIGEST A.6).
pub const MODEL_DENSITY_KG_M3: f64 = 3e-12;
/// Drag coefficient c₀ of the on-board aerodynamic model (DIGEST A.6).
pub const MODEL_DRAG_COEFFICIENT: f64 = 2.2;
/// Natural frequency of the feedback, rad/s (the built-in terminal hold's, `adcs_core::fsw_spec`).
pub const FEEDBACK_OMEGA_N_RAD_S: f64 = 0.1;
/// Damping ratio of the feedback (the built-in terminal hold's).
pub const FEEDBACK_ZETA: f64 = 0.9;

const MU_M3_S2: f64 = 3.986004418e14;

fn config_error(context: &'static str, message: &'static str) -> RunError {
    RunError::Config {
        context,
        source: adcs_core::ConfigError::Inconsistent(message),
    }
}

/// The on-board model of a scenario's Fourier program as an optimiser problem: inertia
/// `spacecraft.inertia_kgm2` (the flight configuration's), the orbit's mean motion, the box's
/// aerodynamics (`spacecraft.box_dims_m`; none for another `spacecraft.aero`) with ρ and c₀ of this
/// module and the centre of pressure `fsw.model_cop_offset_b_m` (else `spacecraft.cop_offset_b_m`),
/// `fsw.fourier_q0_ob_wxyz` → `fsw.target_q_ob_wxyz` in `fsw.manoeuvre_s`, limit
/// `fsw.fourier_max_torque_nm`, step `fsw.fourier_dt_s`.
pub fn onboard_problem(sc: &Scenario) -> Result<FourierProblem, RunError> {
    let f = &sc.fsw;
    let n_orb = Initial::from_scenario(sc)?.n_orb;
    let q = |v: Option<[f64; 4]>, field: &'static str| {
        v.and_then(|q| quat::from_wxyz(q[0], q[1], q[2], q[3]))
            .ok_or_else(|| config_error(field, "a unit quaternion is required"))
    };
    let (drag_force_n, area_ratios) = match (sc.spacecraft.aero, sc.spacecraft.box_dims_m) {
        (AeroModel::Box, Some(d)) => {
            let v2 = (MU_M3_S2 * n_orb).powf(2.0 / 3.0);
            (
                MODEL_DRAG_COEFFICIENT * 0.5 * MODEL_DENSITY_KG_M3 * v2 * d[1] * d[2],
                (d[0] / d[1], d[0] / d[2]),
            )
        }
        _ => (0.0, (1.0, 1.0)),
    };
    Ok(FourierProblem {
        inertia_kgm2: sc.spacecraft.inertia_kgm2.into(),
        orbit_rate_rad_s: n_orb,
        drag_force_n,
        area_ratios,
        cop_offset_b_m: f
            .model_cop_offset_b_m
            .unwrap_or(sc.spacecraft.cop_offset_b_m)
            .into(),
        q0_ob: q(f.fourier_q0_ob_wxyz, "fsw.fourier_q0_ob_wxyz")?,
        qk_ob: q(f.target_q_ob_wxyz, "fsw.target_q_ob_wxyz")?,
        duration_s: f.manoeuvre_s,
        max_torque_nm: f.fourier_max_torque_nm,
        dt_s: f.fourier_dt_s,
    })
}

/// The on-board model (2)+(5) the reference is integrated with: the optimiser's own
/// ([`OnboardModel`]), so that with a correct model the reference is the optimised trajectory.
impl OnboardModel {
    /// Torque that keeps the model at rest relative to the orbital frame at `q_ob`.
    fn hold_torque(&self, q_ob: &UnitQuaternion<f64>) -> Vector3<f64> {
        let w = orbit_rate_b(q_ob, self.w0);
        w.cross(&self.j.component_mul(&w)) - self.dist.torque_b(q_ob, &Vector3::zeros(), 0.0)
    }
}

/// The Fourier program with feedback (module doc), as a [`ControlLaw`] for [`WithLaw`].
#[derive(Debug, Clone)]
pub struct FourierLaw {
    program: FourierConfig<f64, MAX_TERMS>,
    program_state: FourierState<f64>,
    cycles_per_step: u32,
    cycle_s: f64,
    duration_s: f64,
    model: OnboardModel,
    tracking: TrackingConfig<f64>,
    tracking_state: TrackingState<f64>,
    max_torque_b_nm: Vector3<f64>,
    qk_ob: UnitQuaternion<f64>,
    /// Reference attitude (body → trajectory frame) and absolute body rate (rad/s) at the next cycle.
    q_ref: UnitQuaternion<f64>,
    w_ref: Vector3<f64>,
    /// Program torque held over the current program step, N·m.
    m_prog: Vector3<f64>,
    /// Cycles flown since the program start (`None`: not started).
    cycle: Option<u64>,
    energy_program_nms: f64,
    energy_total_nms: f64,
    tracking_error_max_rad: f64,
}

impl FourierLaw {
    /// The law of a scenario with `fsw.program = "fourier"` (validated keys: module doc).
    pub fn from_scenario(sc: &Scenario) -> Result<Self, RunError> {
        let f = &sc.fsw;
        if f.program != FswProgram::Fourier {
            return Err(config_error(
                "fsw.program",
                "the Fourier law needs fsw.program = \"fourier\"",
            ));
        }
        let p = onboard_problem(sc)?;
        let x = &f.fourier_coefficients_nm;
        if x.len() < 9 || x.len() % 6 != 3 {
            return Err(config_error(
                "fsw.fourier_coefficients_nm",
                "3(1 + 2m) numbers are required",
            ));
        }
        let program = FourierCoefficients::from_cartesian(x)
            .flight_config(p.duration_s, p.dt_s, p.max_torque_nm)
            .ok_or_else(|| {
                config_error(
                    "fsw.fourier_coefficients_nm",
                    "the flight evaluator refused the program (m > 12 or a non-finite value)",
                )
            })?;
        let dist = GgAeroModel::new(GgAeroParams {
            inertia_kgm2: p.inertia_kgm2,
            orbit_rate_rad_s: p.orbit_rate_rad_s,
            drag_force_n: p.drag_force_n,
            lx_over_ly: p.area_ratios.0,
            lx_over_lz: p.area_ratios.1,
            cop_offset_b_m: p.cop_offset_b_m,
        })
        .map_err(cfg_err("spacecraft.inertia_kgm2"))?;
        let cycle_s = 1.0 / f.rate_hz;
        let max_torque_b_nm: Vector3<f64> = sc
            .actuators
            .torque_limit_nm
            .ok_or_else(|| config_error("actuators.torque_limit_nm", "required"))?
            .into();
        let gains = PdGains::design(
            &p.inertia_kgm2,
            &Vector3::repeat(FEEDBACK_OMEGA_N_RAD_S),
            &Vector3::repeat(FEEDBACK_ZETA),
        )
        .map_err(cfg_err("spacecraft.inertia_kgm2"))?;
        let tracking = TrackingConfig::new(
            Matrix3::from_diagonal(&p.inertia_kgm2),
            gains,
            max_torque_b_nm,
            cycle_s,
        )
        .map_err(cfg_err("spacecraft.inertia_kgm2"))?
        .with_gyroscopic(false)
        .with_feedforward(false);
        let model = OnboardModel {
            j: p.inertia_kgm2,
            w0: p.orbit_rate_rad_s,
            dist,
        };
        Ok(Self {
            program,
            program_state: FourierState::default(),
            cycles_per_step: (p.dt_s / cycle_s).round().max(1.0) as u32,
            cycle_s,
            duration_s: p.duration_s,
            w_ref: orbit_rate_b(&p.q0_ob, p.orbit_rate_rad_s),
            q_ref: p.q0_ob,
            qk_ob: p.qk_ob,
            model,
            tracking,
            tracking_state: TrackingState::default(),
            max_torque_b_nm,
            m_prog: Vector3::zeros(),
            cycle: None,
            energy_program_nms: 0.0,
            energy_total_nms: 0.0,
            tracking_error_max_rad: 0.0,
        })
    }

    /// Energy (16) `∫|M| dt` of the command flown over `[0, t_k)`, N·m·s.
    pub fn energy_program_nms(&self) -> f64 {
        self.energy_program_nms
    }

    /// Energy (16) of the command flown over the whole run, N·m·s.
    pub fn energy_total_nms(&self) -> f64 {
        self.energy_total_nms
    }

    /// Largest Φ between the estimate and the reference over `[0, t_k)`, rad.
    pub fn tracking_error_max_rad(&self) -> f64 {
        self.tracking_error_max_rad
    }

    /// The reference at the next cycle: attitude body → trajectory frame, absolute body rate (rad/s).
    pub fn reference(&self) -> (UnitQuaternion<f64>, Vector3<f64>) {
        (self.q_ref, self.w_ref)
    }
}

impl ControlLaw for FourierLaw {
    fn name(&self) -> &str {
        "fourier program"
    }

    fn command(&mut self, input: &FlightIn<'_>, cycle: &FlightOut) -> Result<LawCommand, FswError> {
        if cycle.mode != Mode::TargetTracking {
            return Ok(LawCommand::Builtin);
        }
        let k = self.cycle.map_or(0, |k| k + 1);
        self.cycle = Some(k);
        let t = k as f64 * self.cycle_s;
        let in_program = t + 0.5 * self.cycle_s < self.duration_s;
        let m_ff = if in_program {
            if k.is_multiple_of(u64::from(self.cycles_per_step)) {
                self.m_prog = fourier::step(&self.program, &mut self.program_state).torque_b_nm;
            }
            self.m_prog
        } else {
            self.q_ref = self.qk_ob;
            self.w_ref = orbit_rate_b(&self.qk_ob, self.model.w0);
            self.model.hold_torque(&self.qk_ob)
        };
        let q_io = adcs_core::app::trajectory_frame(&input.r_i, &input.v_i);
        let fb = match q_io {
            Some(q_io) if cycle.attitude_valid => {
                let q_ob = q_io.inverse() * cycle.q_est;
                if in_program {
                    self.tracking_error_max_rad = self
                        .tracking_error_max_rad
                        .max(quat::phi(&self.q_ref, &q_ob));
                }
                let inp = TrackingInput {
                    q_ib: q_ob,
                    omega_ib_b: cycle.omega_est,
                    q_ir: self.q_ref,
                    omega_ir_r: self.w_ref,
                    omega_dot_ir_r: Vector3::zeros(),
                    attitude_valid: true,
                    rate_valid: true,
                    reference_valid: true,
                };
                qf::step(&self.tracking, &mut self.tracking_state, &inp).torque_b_nm
            }
            _ => Vector3::zeros(),
        };
        let u = m_ff + fb;
        let torque = if u.iter().all(|v| v.is_finite()) {
            saturate_box_exact(&u, &self.max_torque_b_nm)
        } else {
            Vector3::zeros()
        };
        let de = torque.norm() * self.cycle_s;
        self.energy_total_nms += de;
        if in_program {
            self.energy_program_nms += de;
            self.model
                .rk4(&mut self.q_ref, &mut self.w_ref, &m_ff, self.cycle_s);
        }
        Ok(LawCommand::Command {
            dipole_b_am2: Vector3::zeros(),
            torque_b_nm: torque,
        })
    }
}

/// Meters the built-in law's torque without changing it: energy (16) over `[0, t_k)` of target tracking
/// and over the run, for comparing the quintic program with [`FourierLaw`] in the same loop.
#[derive(Debug, Clone)]
pub struct BuiltinMeter {
    cycle_s: f64,
    duration_s: f64,
    cycle: Option<u64>,
    energy_program_nms: f64,
    energy_total_nms: f64,
}

impl BuiltinMeter {
    /// A meter for the scenario's cycle rate and manoeuvre time.
    pub fn new(sc: &Scenario) -> Self {
        Self {
            cycle_s: 1.0 / sc.fsw.rate_hz,
            duration_s: sc.fsw.manoeuvre_s,
            cycle: None,
            energy_program_nms: 0.0,
            energy_total_nms: 0.0,
        }
    }
}

impl ControlLaw for BuiltinMeter {
    fn name(&self) -> &str {
        "energy meter"
    }

    fn command(&mut self, _: &FlightIn<'_>, cycle: &FlightOut) -> Result<LawCommand, FswError> {
        if cycle.mode == Mode::TargetTracking || self.cycle.is_some() {
            let k = self.cycle.map_or(0, |k| k + 1);
            self.cycle = Some(k);
            let de = cycle.torque_b_nm.norm() * self.cycle_s;
            self.energy_total_nms += de;
            if (k as f64 + 0.5) * self.cycle_s < self.duration_s {
                self.energy_program_nms += de;
            }
        }
        Ok(LawCommand::Builtin)
    }
}

/// The flight software of a scenario with `fsw.program = "fourier"`: the built-in cycle around
/// [`FourierLaw`].
pub fn fourier_fsw(sc: &Scenario) -> Result<WithLaw<FourierLaw>, RunError> {
    WithLaw::new(sc, FourierLaw::from_scenario(sc)?)
}

/// A reorientation flown in the closed loop, measured against the truth.
#[derive(Debug, Clone)]
pub struct ReorientationFlight {
    /// Which program flew.
    pub program: FswProgram,
    /// Energy (16) of the command over `[0, t_k)`, N·m·s.
    pub energy_nms: f64,
    /// Energy (16) of the command over the whole run, N·m·s.
    pub energy_total_nms: f64,
    /// Φ (eq. (12)) of the true attitude to the target at `t_k`, deg.
    pub phi_tk_deg: f64,
    /// `|ω_rel|` of the truth relative to the trajectory frame at `t_k`, deg/s.
    pub omega_rel_tk_deg_s: f64,
    /// Φ at the end of the run, deg.
    pub phi_end_deg: f64,
    /// Largest Φ between the estimate and the on-board reference over `[0, t_k)` (Fourier only), deg.
    pub tracking_error_max_deg: Option<f64>,
    /// The run (with its series).
    pub run: RunResult,
}

/// Flies the scenario's reorientation program (`fsw.program`) with series kept and measures it: the
/// truth's Φ and rate at the logged sample nearest `t_k` (`log.rate_hz` must put one there), the energy
/// from the flown command.
pub fn fly_reorientation(
    sc: &Scenario,
    opts: &RunOptions,
) -> Result<ReorientationFlight, RunError> {
    let opts = RunOptions {
        keep_series: true,
        ..opts.clone()
    };
    let (run, energy, energy_total, tracking) = match sc.fsw.program {
        FswProgram::Fourier => {
            let mut fsw = fourier_fsw(sc)?;
            let r = run_with(sc, &opts, &mut fsw)?;
            let l = fsw.law();
            (
                r,
                l.energy_program_nms(),
                l.energy_total_nms(),
                Some(l.tracking_error_max_rad().to_degrees()),
            )
        }
        FswProgram::Quintic => {
            let mut fsw = WithLaw::new(sc, BuiltinMeter::new(sc))?;
            let r = run_with(sc, &opts, &mut fsw)?;
            let l = fsw.law();
            (r, l.energy_program_nms, l.energy_total_nms, None)
        }
    };
    let target = sc
        .fsw
        .target_q_ob_wxyz
        .and_then(|q| quat::from_wxyz(q[0], q[1], q[2], q[3]))
        .ok_or_else(|| config_error("fsw.target_q_ob_wxyz", "required"))?;
    let s = &run.series;
    let k = s
        .t_s
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1 - sc.fsw.manoeuvre_s)
                .abs()
                .total_cmp(&(b.1 - sc.fsw.manoeuvre_s).abs())
        })
        .map(|(k, _)| k)
        .ok_or_else(|| config_error("log.rate_hz", "no logged sample"))?;
    let r = Vector3::from(s.r_i_m[k]);
    let v = Vector3::from(s.v_i_m_s[k]);
    let q_io = adcs_core::app::trajectory_frame(&r, &v)
        .ok_or_else(|| config_error("orbit", "degenerate trajectory frame"))?;
    let q_ib = quat::from_wxyz(s.q_ib[k][0], s.q_ib[k][1], s.q_ib[k][2], s.q_ib[k][3])
        .ok_or_else(|| config_error("initial", "non-unit truth attitude"))?;
    let q_ob = q_io.inverse() * q_ib;
    let w_orb_i = r.cross(&v) / r.norm_squared();
    let w_rel = Vector3::from(s.omega_ib_b[k]) - q_ib.inverse() * w_orb_i;
    Ok(ReorientationFlight {
        program: sc.fsw.program,
        energy_nms: energy,
        energy_total_nms: energy_total,
        phi_tk_deg: quat::phi(&target, &q_ob).to_degrees(),
        omega_rel_tk_deg_s: w_rel.norm().to_degrees(),
        phi_end_deg: run.summary.reorientation_error_deg.unwrap_or(f64::NAN),
        tracking_error_max_deg: tracking,
        run,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Source;

    fn scenario() -> Scenario {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/reorientation-3u-fourier.toml"
        );
        Scenario::load(&Source::from_path(path.as_ref()).unwrap()).unwrap()
    }

    #[test]
    fn bad_program_keys_are_refused_with_their_field_and_range() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/reorientation-3u-fourier.toml"
        ))
        .unwrap();
        let err = |from: &str, to: &str| {
            assert!(text.contains(from), "{from}");
            Scenario::load(&Source::from_text(&text.replacen(from, to, 1)))
                .unwrap_err()
                .to_string()
        };
        let e = err("fourier_dt_s = 0.5", "fourier_dt_s = 0.25");
        assert!(
            e.contains("fsw.fourier_dt_s") && e.contains("whole multiple"),
            "{e}"
        );
        let e = err(
            "fourier_max_torque_nm = 3.5e-6",
            "fourier_max_torque_nm = 1.0",
        );
        assert!(
            e.contains("fsw.fourier_max_torque_nm") && e.contains("allowed (0, 0.0002]"),
            "{e}"
        );
        let e = err(
            "fourier_coefficients_nm = [",
            "fourier_coefficients_nm = [1e-7, ",
        );
        assert!(
            e.contains("fsw.fourier_coefficients_nm") && e.contains("3(1 + 2m)"),
            "{e}"
        );
        let e = err("fourier_q0_ob_wxyz = [0.557, 0.663, 0.470, -0.171]", "");
        assert!(
            e.contains("fsw.fourier_q0_ob_wxyz") && e.contains("required"),
            "{e}"
        );
    }

    #[test]
    fn onboard_problem_is_the_optimisers_3u() {
        // The scenario's on-board model against FourierProblem::seed_a_3u (the committed ladder's
        // problem): same inertia and CoP (exact), area ratios (to rounding), orbit rate and drag force within 1e-3 (the scenario's
        // orbit rate is the J2 mean motion from its elements, the optimiser's the two-body one at 400 km).
        let p = onboard_problem(&scenario()).unwrap();
        let o = FourierProblem::seed_a_3u(300.0, 3.5e-6, 0.5);
        assert_eq!(p.inertia_kgm2, o.inertia_kgm2);
        assert_eq!(p.cop_offset_b_m, o.cop_offset_b_m);
        // 0.3 / 0.1 in binary: to rounding.
        assert!((p.area_ratios.0 - o.area_ratios.0).abs() < 1e-12);
        assert!((p.area_ratios.1 - o.area_ratios.1).abs() < 1e-12);
        assert!((p.orbit_rate_rad_s / o.orbit_rate_rad_s - 1.0).abs() < 1e-3);
        assert!((p.drag_force_n / o.drag_force_n - 1.0).abs() < 1e-3);
        assert!(quat::phi(&p.q0_ob, &o.q0_ob) < 1e-9);
        assert!(quat::phi(&p.qk_ob, &o.qk_ob) < 1e-9);
    }

    #[test]
    fn the_reference_is_the_optimisers_trajectory() {
        // With perfect model agreement the reference integrated on board (RK4 over each 0.1 s cycle,
        // program torque held 0.5 s) ends where the optimiser's evaluation (RK4 over 0.5 s) ends: Φ
        // between them below 0.01° (RK4 step-size difference only).
        let sc = scenario();
        let mut law = FourierLaw::from_scenario(&sc).unwrap();
        let p = onboard_problem(&sc).unwrap();
        let ev = crate::analysis::fourier_optimal::FourierEvaluator::new(&p).unwrap();
        let (_, tr) = ev.trajectory(&sc.fsw.fourier_coefficients_nm).unwrap();
        let n = (p.duration_s / law.cycle_s).round() as usize;
        for k in 0..n {
            if k.is_multiple_of(law.cycles_per_step as usize) {
                law.m_prog = fourier::step(&law.program, &mut law.program_state).torque_b_nm;
            }
            let m = law.m_prog;
            law.model
                .rk4(&mut law.q_ref, &mut law.w_ref, &m, law.cycle_s);
        }
        let q_end = tr.q_ob_wxyz.last().unwrap();
        let q_end = quat::from_wxyz(q_end[0], q_end[1], q_end[2], q_end[3]).unwrap();
        let d = quat::phi(&q_end, &law.q_ref).to_degrees();
        assert!(d < 0.01, "{d}°");
    }
}
