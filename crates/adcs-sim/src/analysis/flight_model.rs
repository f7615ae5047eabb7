//! Seed A's adaptive loop closed (DIGEST A.13, claims 10–11, with A.12): the parameters identified from
//! telemetry ([`super::identification`], `b = [W, U, P, K]`, eq. (19)) update the flight configuration's
//! on-board model, and the reorientation program is re-planned with it.
//!
//! * **What the identification gives the flight model.** `P = (J_y/J_x, J_z/J_x)` and
//!   `K = c₀ S_x r_d / J_x`. The motion under gravity gradient and aerodynamics depends on the inertia only
//!   through these ratios, so the scale `J_x` is not observable from attitude telemetry: it is kept at the
//!   flight configuration's design value (in [`identified_flight_model`], `cfg.jx_kgm2`), and the
//!   on-board inertia becomes `J_x (1, P₁, P₂)`, the centre of pressure `r_d = K J_x / (c₀ S_x)` with the
//!   design `c₀`, `S_x` (seed A's `γ = F(b)` step, as the static margin of
//!   [`super::identification::IdentConfig::static_margin_m`]).
//! * **Where it goes** ([`update_flight_model`]): `spacecraft.inertia_kgm2`, the flight software's
//!   inertia (the built-in guidance and the Fourier program's model), and `fsw.model_cop_offset_b_m`, the
//!   Fourier program's aerodynamic model; the truth is kept by moving the old truth into
//!   `spacecraft.truth_inertia_kgm2` when that is not set yet (and the truth's centre of pressure is
//!   `spacecraft.cop_offset_b_m`, untouched); `fsw.spin_axis` moves to a major axis of the new inertia
//!   when it is not one any more.
//! * **Re-planning** ([`replan_fourier`]): the program (18) of `fsw.fourier_coefficients_nm` corrected
//!   for the on-board model by Newton iterations on its terminal conditions, each the minimum-norm change
//!   of the coefficients, in the optimiser's model ([`super::fourier_optimal::FourierEvaluator`], the
//!   flight evaluator held over `fsw.fourier_dt_s`): the current program is near-optimal for a nearby
//!   model (the model changes the dynamics, not the manoeuvre), so the smallest correction keeps its
//!   energy, in a few hundred evaluations where the ladder's DE takes minutes.
//! * **Passive phase** ([`passive_phase`]): the telemetry to identify from, the same satellite with no
//!   flight software (rods and wheels idle) from a stated initial rate, as seed A's identification arc
//!   (DIGEST A.13: the model is fitted to passive motion).

use super::fourier_optimal::{
    FourierCoefficients, FourierEvaluation, FourierEvaluator, FourierOptError,
};
#[cfg(doc)]
use super::identification::IdentResult;
use super::identification::{IdentConfig, N_PARAMS};
use crate::fsw_program::onboard_problem;
use crate::run::RunError;
use crate::scenario::{BodyAxis, FswKind, Scenario};
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

/// The on-board model the identification determines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightModel {
    /// Principal inertia, kg·m².
    pub inertia_kgm2: [f64; 3],
    /// Centre of pressure relative to the centre of mass, body, m.
    pub cop_offset_b_m: [f64; 3],
}

/// The flight model of an identified `b` ([`IdentResult::estimate`]): `J = J_x (1, P₁, P₂)`, `r_d = K J_x / (c₀ S_x)` with the design
/// `J_x`, `c₀`, `S_x` of `cfg` (module doc).
///
/// ```
/// use adcs_sim::analysis::flight_model::identified_flight_model;
/// use adcs_sim::analysis::identification::IdentConfig;
/// // The seed A 3U: J_x = 0.005 kg·m², c0 = 2.2, S_x = 0.01 m²; P = (5, 5), K_x = c0 S_x (-0.01) / J_x.
/// let cfg = IdentConfig::new([0.3, 0.1, 0.1], 2.2, 0.005, 1e-7, 0.01, 1.0);
/// let mut b = [0.0; 11];
/// b[6] = 5.0;
/// b[7] = 5.0;
/// b[8] = 2.2 * 0.01 * -0.01 / 0.005;
/// let m = identified_flight_model(&b, &cfg);
/// assert!((m.inertia_kgm2[1] - 0.025).abs() < 1e-15);
/// assert!((m.cop_offset_b_m[0] + 0.01).abs() < 1e-15);
/// ```
pub fn identified_flight_model(b: &[f64; N_PARAMS], cfg: &IdentConfig) -> FlightModel {
    let jx = cfg.jx_kgm2;
    let k = jx / (cfg.c0 * cfg.s_x_m2);
    FlightModel {
        inertia_kgm2: [jx, jx * b[6], jx * b[7]],
        cop_offset_b_m: [b[8] * k, b[9] * k, b[10] * k],
    }
}

/// `sc` with its flight configuration's on-board model replaced by `model`, the truth unchanged
/// (module doc).
pub fn update_flight_model(sc: &Scenario, model: &FlightModel) -> Scenario {
    let mut out = sc.clone();
    let s = &mut out.spacecraft;
    if s.truth_inertia_kgm2.is_none() {
        s.truth_inertia_kgm2 = Some(s.inertia_kgm2);
    }
    s.inertia_kgm2 = model.inertia_kgm2;
    // The safe-mode spin is about a major axis of the flight inertia (a validated pairing): kept when
    // it still is one (ties included), else the first major axis.
    let j = model.inertia_kgm2;
    let j_max = j[0].max(j[1]).max(j[2]);
    let axes = [BodyAxis::X, BodyAxis::Y, BodyAxis::Z];
    let current = axes.iter().position(|a| *a == out.fsw.spin_axis);
    if current.is_none_or(|i| j[i] < j_max) {
        let i = j.iter().position(|v| *v == j_max).unwrap_or(2);
        out.fsw.spin_axis = axes[i];
    }
    out.fsw.model_cop_offset_b_m = Some(model.cop_offset_b_m);
    out
}

/// Errors of [`replan_fourier`].
#[derive(Debug, thiserror::Error)]
pub enum ReplanError {
    /// The scenario's program or model.
    #[error(transparent)]
    Scenario(#[from] RunError),
    /// The optimiser refused the problem.
    #[error(transparent)]
    Problem(#[from] FourierOptError),
    /// The coefficient vector is not a program.
    #[error("fsw.fourier_coefficients_nm: {0} numbers; allowed 3(1 + 2m), 1 <= m <= 12")]
    Coefficients(usize),
}

/// Settings of [`replan_fourier`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanSettings {
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// Stop when Φ(t_k) is below this, deg ...
    pub phi_tol_deg: f64,
    /// ... and `|ω_rel(t_k)|` below this, deg/s.
    pub omega_tol_deg_s: f64,
}

impl Default for ReplanSettings {
    fn default() -> Self {
        Self {
            max_iterations: 12,
            phi_tol_deg: 1e-3,
            omega_tol_deg_s: 1e-5,
        }
    }
}

/// Terminal conditions of the re-plan: attitude, rate and final torque (3 each).
const N_TERMINAL: usize = 9;

/// Terminal residual of a program in the model: `2 vec(q_k* ⊗ q(t_k))` (≈ the rotation vector, rad),
/// `t_k ω_rel(t_k)` (rad) and `t_k² M(t_k)/J` (rad), with its evaluation.
fn terminal(ev: &FourierEvaluator, x: &[f64]) -> Option<(DVector<f64>, FourierEvaluation)> {
    let (e, tr) = ev.trajectory(x)?;
    let p = ev.problem();
    let q = tr.q_ob_wxyz.last()?;
    let q = adcs_core::math::quat::from_wxyz(q[0], q[1], q[2], q[3])?;
    let mut qe = p.qk_ob.inverse() * q;
    if qe.w < 0.0 {
        qe = UnitQuaternion::new_unchecked(-qe.into_inner());
    }
    let w = tr.omega_rel_b_rad_s.last()? * p.duration_s;
    let v = qe.imag() * 2.0;
    // The torque the program ends with, as the acceleration it gives (t_k² M(t_k)/J, rad): (17)'s ω̇ term.
    let m_end = FourierCoefficients::from_cartesian(x)
        .flight_config(p.duration_s, p.dt_s, p.max_torque_nm)?
        .series(p.duration_s);
    let lim = Vector3::repeat(p.max_torque_nm);
    let a = adcs_core::actuation::dipole::saturate_box_exact(&m_end, &lim)
        .component_div(&p.inertia_kgm2)
        * (p.duration_s * p.duration_s);
    let r = DVector::from_column_slice(&[v.x, v.y, v.z, w.x, w.y, w.z, a.x, a.y, a.z]);
    r.iter().all(|c| c.is_finite()).then_some((r, e))
}

/// The scenario's Fourier program re-planned for its on-board model ([`onboard_problem`]): Newton
/// iterations on the nine terminal conditions (attitude, rate and torque at `t_k`, the terms of (17)) from the current program, each
/// the minimum-norm coefficient change `Δx = −Jᵀ(JJᵀ)⁻¹ r` (forward-difference Jacobian, step
/// 1e-4 `M_lim`; halved up to 8 times until the residual falls). The current program is near-optimal
/// for a nearby model, and the smallest change that meets the terminal conditions keeps its shape and
/// energy (a polish of (17) from it, [`super::fourier_optimal_polish`], does not meet them within
/// thousands of evaluations in 39 dimensions). Returns the scenario with the new coefficients and the
/// program's evaluation in the on-board model.
pub fn replan_fourier(
    sc: &Scenario,
    settings: &ReplanSettings,
) -> Result<(Scenario, FourierEvaluation), ReplanError> {
    let ev = FourierEvaluator::new(&onboard_problem(sc)?)?;
    let mut x = sc.fsw.fourier_coefficients_nm.clone();
    let n = x.len();
    let (mut r, mut e) = terminal(&ev, &x).ok_or(ReplanError::Coefficients(n))?;
    let h = 1e-4 * sc.fsw.fourier_max_torque_nm;
    let done = |e: &FourierEvaluation| {
        e.phi_rad.to_degrees() <= settings.phi_tol_deg
            && e.omega_end_rad_s.to_degrees() <= settings.omega_tol_deg_s
    };
    for _ in 0..settings.max_iterations {
        if done(&e) {
            break;
        }
        let mut jac = DMatrix::zeros(N_TERMINAL, n);
        for i in 0..n {
            let mut xi = x.clone();
            xi[i] += h;
            let (ri, _) = terminal(&ev, &xi).ok_or(ReplanError::Coefficients(n))?;
            jac.set_column(i, &((ri - &r) / h));
        }
        let jjt = &jac * jac.transpose();
        let ridge = 1e-12 * jjt.trace().max(f64::MIN_POSITIVE);
        let Some(y) = (jjt + DMatrix::identity(N_TERMINAL, N_TERMINAL) * ridge)
            .lu()
            .solve(&r)
        else {
            break;
        };
        let dx = -(jac.transpose() * y);
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..8 {
            let xt: Vec<f64> = x
                .iter()
                .zip(dx.iter())
                .map(|(a, d)| a + alpha * d)
                .collect();
            if let Some((rt, et)) = terminal(&ev, &xt)
                && rt.norm() < r.norm()
            {
                (x, r, e) = (xt, rt, et);
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    let mut out = sc.clone();
    out.fsw.fourier_coefficients_nm = x;
    Ok((out, e))
}

/// The passive phase of a scenario's satellite to identify from: no flight software, `duration_s` long,
/// starting at the body rate `omega_ib_b_deg_s` (deg/s, body), the rest of the scenario (orbit, sensors,
/// environment, initial attitude, seed) unchanged.
pub fn passive_phase(sc: &Scenario, duration_s: f64, omega_ib_b_deg_s: [f64; 3]) -> Scenario {
    let mut out = sc.clone();
    out.fsw.kind = FswKind::None;
    out.duration_s = duration_s;
    out.initial.omega_ib_b_deg_s = omega_ib_b_deg_s;
    out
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
    fn update_moves_the_truth_aside_and_sets_the_flight_model() {
        let sc = scenario();
        let m = FlightModel {
            inertia_kgm2: [0.005, 0.03, 0.02],
            cop_offset_b_m: [-0.02, 0.0, 0.0],
        };
        let u = update_flight_model(&sc, &m);
        assert_eq!(u.fsw.spin_axis, BodyAxis::Y);
        assert_eq!(u.spacecraft.truth_inertia_kgm2, Some([0.005, 0.025, 0.025]));
        assert_eq!(u.spacecraft.inertia_kgm2, m.inertia_kgm2);
        assert_eq!(u.spacecraft.cop_offset_b_m, sc.spacecraft.cop_offset_b_m);
        assert_eq!(u.fsw.model_cop_offset_b_m, Some(m.cop_offset_b_m));
        // A second update keeps the first truth.
        let v = update_flight_model(
            &u,
            &FlightModel {
                inertia_kgm2: [1.0; 3],
                ..m
            },
        );
        assert_eq!(v.spacecraft.truth_inertia_kgm2, Some([0.005, 0.025, 0.025]));
    }

    #[test]
    fn replanning_meets_the_terminal_conditions_of_a_changed_model() {
        // The committed m = 6 program on a model with J_y, J_z 10 % high misses (10b) by degrees; the
        // re-plan meets Φ ≤ 1e-3° and |ω_rel| ≤ 1e-5 °/s (its tolerances), ends with a small
        // acceleration (|ω̇| ≤ 1e-6 rad/s², measured 2.1e-7: the iterations stop on Φ and ω, and the
        // disturbances at (10b) are not part of the torque residual), and its energy is within 15 % of the
        // original's (the torque scales with the inertia: +10 %; a small model change, a small
        // correction).
        let sc = scenario();
        let e0 = FourierEvaluator::new(&onboard_problem(&sc).unwrap())
            .unwrap()
            .evaluate(&sc.fsw.fourier_coefficients_nm)
            .unwrap();
        let changed = update_flight_model(
            &sc,
            &FlightModel {
                inertia_kgm2: [0.005, 0.0275, 0.0275],
                cop_offset_b_m: sc.spacecraft.cop_offset_b_m,
            },
        );
        let before = FourierEvaluator::new(&onboard_problem(&changed).unwrap())
            .unwrap()
            .evaluate(&changed.fsw.fourier_coefficients_nm)
            .unwrap();
        assert!(before.phi_rad.to_degrees() > 1.0, "{before:?}");
        let (_, e) = replan_fourier(&changed, &ReplanSettings::default()).unwrap();
        assert!(e.phi_rad.to_degrees() <= 1e-3, "{e:?}");
        assert!(e.omega_end_rad_s.to_degrees() <= 1e-5, "{e:?}");
        assert!(e.omega_dot_end_rad_s2 <= 1e-6, "{e:?}");
        assert!(
            (e.energy_nms / e0.energy_nms - 1.0).abs() < 0.15,
            "{e:?} vs {e0:?}"
        );
        let mut bad = sc.clone();
        bad.fsw.fourier_coefficients_nm.truncate(10);
        assert!(matches!(
            replan_fourier(&bad, &ReplanSettings::default()),
            Err(ReplanError::Coefficients(10))
        ));
    }
}
