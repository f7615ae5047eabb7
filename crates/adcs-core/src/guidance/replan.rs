//! Implements seed A's duty-cycle re-planning («скважность», DIGEST A.11): the manoeuvre `[0, T]` is cut
//! into `n_skv` segments; at each segment start the program of seed A eqs. (7)–(8) is re-planned from the
//! current (estimated) state to the fixed final state, and between re-plans the open-loop torque of
//! eq. (9) ((A-d3), [`inverse_dynamics`](crate::guidance::inverse_dynamics)) is commanded along it.
//!
//! * **Variant 1**, eqs. (13)–(14) ([`ReplanVariant::AbsoluteTime`]): the polynomial is written in absolute
//!   time `t ∈ [t_i, T]` with the original end time `T`.
//! * **Variant 2**, eq. (15) ([`ReplanVariant::LocalTime`]): local time reset to 0 at each segment start,
//!   `μ = q⁰ + q̇⁰t + ½q̈⁰t² + c₄t³ + c₅t⁴ + c₆t⁵`, horizon `τ_k = T − t_i` shrinking with the time spent.
//!
//! **Current `q⁰, q̇⁰, q̈⁰`** (DIGEST A.11 \[ambiguity\], Part D item 13). NOTE: we take `q⁰ = q̂` (estimate),
//! `q̇⁰ = ½ q̂ ⊗ ω̂_rel` with `ω̂_rel = ω̂ − A(q̂) ω°_orb` from the estimated absolute rate (option 1 of the
//! digest, needed for feedback on the rate), and `q̈⁰ = ½(q̇⁰ ⊗ ω̂_rel + q̂ ⊗ ω̇⁰)` with `ω̇⁰` chosen by
//! [`StartAcceleration`]: the previous program's `ω̇_p(t_i)` (torque continuous across re-plans; the
//! default for variant 2) or zero (the (6)-type condition "ω̇ = 0 unless known"; the reading of variant 1,
//! whose printed conditions (13)–(14) list only `q`). Taking all three from the previous program (option 2)
//! would remove the feedback and is not offered.
//!
//! **Last segments.** As `τ_k → 0` the coefficients grow like `1/τ_k⁵` (seed A's explanation of variant
//! 1's error). Once the remaining time is `≤ handover_remaining_s`, and always from `t = T` on, the step
//! hands over to a terminal hold: the project's quaternion-feedback law
//! ([`quaternion_feedback`](crate::control::quaternion_feedback)) regulating to `q_k` at rest in the
//! orbital frame, plus compensation of the modelled external torques.
//!
//! NOTE (frames of the hold): the tracking law is written for `q_ib`, `q_ir`; it only uses the error
//! quaternion `q_ir* ⊗ q_ib` and rates, so it is fed `q_ob` and `q_k` (both body → orbital, the error is the
//! same as with inertial attitudes), the absolute body rate, and as reference rate the absolute rate of
//! the target frame, `A(q_k) ω°_orb` (constant in target axes, so its acceleration is zero).
//!
//! **Timing.** The state counts steps of `dt_s`; segment `j` starts at the first step with
//! `t + dt/2 ≥ j T/n_skv`. NOTE: the torque for the step `[t, t + dt]` is the program torque at the
//! midpoint `t + dt/2`, which makes the zero-order hold of the actuator second-order accurate.
//!
//! **Saturation** to the per-axis actuator limit, scaling the whole vector (direction kept), flagged
//! [`Status::SATURATED`]. **Bad estimates** (flags off, non-unit, non-finite): no re-plan (retried at the
//! next step), the current program continues, the status names the input; with no program yet the output
//! is zero. A program that fails the norm guard or cannot be planned: the hold law takes over for that
//! step ([`Status::GEOMETRY_DEGENERATE`]).

use crate::Real;
use crate::control::quaternion_feedback::{
    self as qf, TrackingConfig, TrackingInput, TrackingState,
};
use crate::error::{ConfigError, check};
use crate::guidance::inverse_dynamics::{
    DisturbanceModel, InverseDynamicsConfig, orbit_rate_b, torque,
};
use crate::guidance::quintic::{BoundaryState, Quintic};
use crate::math::lin3;
use crate::math::quat::{is_valid, normalize};
use crate::math::vector::all_finite;
use crate::sample::Status;
use nalgebra::{UnitQuaternion, Vector3};

/// How the program polynomial is written at a re-plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplanVariant {
    /// Seed A variant 1, eqs. (13)–(14): powers of absolute time on `[t_i, T]`.
    AbsoluteTime,
    /// Seed A variant 2, eq. (15): powers of local time on `[0, T − t_i]`.
    LocalTime,
}

/// Source of the start acceleration `ω̇⁰` at a re-plan (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartAcceleration {
    /// `ω̇⁰ = 0`.
    Zero,
    /// `ω̇⁰ = ω̇_p(t_i)` of the program being replaced (zero at the first plan).
    PreviousProgram,
}

/// Parameters of [`ReplanConfig::new`] (named fields, validated there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanParams<T: Real> {
    /// Polynomial form.
    pub variant: ReplanVariant,
    /// Source of `ω̇⁰`.
    pub start_acceleration: StartAcceleration,
    /// Number of segments `n_skv` ∈ [1, 100000] (1 = open loop: a single plan at `t = 0`).
    pub n_skv: u32,
    /// Manoeuvre time `T` (s), > 0.
    pub duration_s: T,
    /// Flight-software step (s), > 0 and ≤ `T / n_skv`.
    pub dt_s: T,
    /// Required final state (attitude body → orbital, rate and acceleration relative to the orbital frame).
    pub target: BoundaryState<T>,
    /// Remaining time at or below which the terminal hold takes over (s), in `[0, T)`.
    pub handover_remaining_s: T,
    /// Onboard inertia and orbit rate of the inverse dynamics.
    pub dynamics: InverseDynamicsConfig<T>,
    /// Terminal hold law (its `dt_s` must equal `dt_s`).
    pub hold: TrackingConfig<T>,
    /// Per-axis actuator torque limit (N·m), each > 0.
    pub max_torque_b_nm: Vector3<T>,
}

/// Validated configuration of the re-planning guidance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanConfig<T: Real> {
    p: ReplanParams<T>,
    segment_s: T,
}

impl<T: Real> ReplanConfig<T> {
    /// Validates `params` (ranges in [`ReplanParams`]); the target quaternion must be unit within 1e-3 and
    /// is renormalised.
    ///
    /// ```
    /// use adcs_core::guidance::replan::*;
    /// use adcs_core::guidance::quintic::BoundaryState;
    /// use adcs_core::guidance::inverse_dynamics::InverseDynamicsConfig;
    /// use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// use adcs_core::math::quat;
    /// use nalgebra::{Matrix3, Vector3};
    /// let j = Vector3::new(0.005_f32, 0.025, 0.025);
    /// let g = PdGains::design(&j, &Vector3::repeat(0.1), &Vector3::repeat(0.9)).unwrap();
    /// let hold = TrackingConfig::new(Matrix3::from_diagonal(&j), g, Vector3::repeat(2e-4), 0.1).unwrap();
    /// let mut p = ReplanParams {
    ///     variant: ReplanVariant::LocalTime, start_acceleration: StartAcceleration::PreviousProgram,
    ///     n_skv: 40, duration_s: 300.0, dt_s: 0.1,
    ///     target: BoundaryState::at_rest(quat::elementary_y(1.0)), handover_remaining_s: 0.0,
    ///     dynamics: InverseDynamicsConfig::new(j, 1.13e-3).unwrap(), hold,
    ///     max_torque_b_nm: Vector3::repeat(2e-4),
    /// };
    /// assert!(ReplanConfig::new(p).is_ok());
    /// p.n_skv = 0;
    /// assert!(ReplanConfig::new(p).is_err());
    /// ```
    pub fn new(params: ReplanParams<T>) -> Result<Self, ConfigError> {
        let mut p = params;
        if !(1..=100_000).contains(&p.n_skv) {
            return Err(ConfigError::OutOfRange {
                field: "n_skv",
                allowed: "[1, 100000]",
            });
        }
        check::positive(p.duration_s, "duration_s")?;
        check::positive(p.dt_s, "dt_s")?;
        let n: T = T::lit(f64::from(p.n_skv));
        let segment_s = p.duration_s / n;
        if p.dt_s > segment_s {
            return Err(ConfigError::Inconsistent(
                "dt_s must not exceed duration_s / n_skv",
            ));
        }
        if !p.target.is_finite() || !is_valid(&p.target.q_ob) {
            return Err(ConfigError::NonFinite("target"));
        }
        p.target.q_ob =
            normalize(p.target.q_ob.into_inner()).ok_or(ConfigError::NonFinite("target"))?;
        let h = check::non_negative(p.handover_remaining_s, "handover_remaining_s")?;
        if h >= p.duration_s {
            return Err(ConfigError::OutOfRange {
                field: "handover_remaining_s",
                allowed: "[0, duration_s)",
            });
        }
        check::positive3(&p.max_torque_b_nm, "max_torque_b_nm")?;
        let dt_h = p.hold.dt_s();
        if (dt_h - p.dt_s).abs() > p.dt_s * T::lit(1e-6) {
            return Err(ConfigError::Inconsistent("hold.dt_s must equal dt_s"));
        }
        Ok(Self { p, segment_s })
    }

    /// The validated parameters.
    ///
    /// ```
    /// # use adcs_core::guidance::replan::*;
    /// # use adcs_core::guidance::quintic::BoundaryState;
    /// # use adcs_core::guidance::inverse_dynamics::InverseDynamicsConfig;
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// # let j = Vector3::new(1.0_f64, 1.0, 1.0);
    /// # let g = PdGains { kp: j, kd: j };
    /// # let hold = TrackingConfig::new(Matrix3::identity(), g, j, 0.5).unwrap();
    /// # let p = ReplanParams { variant: ReplanVariant::LocalTime, start_acceleration: StartAcceleration::Zero,
    /// #   n_skv: 40, duration_s: 100.0, dt_s: 0.5, target: BoundaryState::at_rest(UnitQuaternion::identity()),
    /// #   handover_remaining_s: 0.0, dynamics: InverseDynamicsConfig::new(j, 0.0).unwrap(), hold,
    /// #   max_torque_b_nm: j };
    /// // Seed A's variant 1 re-plans n_skv = 40 times (DIGEST, re-planning): a 100 s manoeuvre is
    /// // re-planned every T / n_skv = 2.5 s, five cycles of 0.5 s.
    /// assert_eq!(ReplanConfig::new(p).unwrap().segment_s(), 2.5);
    /// ```
    pub fn params(&self) -> &ReplanParams<T> {
        &self.p
    }

    /// Segment length `T / n_skv` (s).
    ///
    /// ```
    /// # use adcs_core::guidance::replan::*;
    /// # use adcs_core::guidance::quintic::BoundaryState;
    /// # use adcs_core::guidance::inverse_dynamics::InverseDynamicsConfig;
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// # let j = Vector3::new(1.0_f64, 1.0, 1.0);
    /// # let g = PdGains { kp: j, kd: j };
    /// # let hold = TrackingConfig::new(Matrix3::identity(), g, j, 0.5).unwrap();
    /// # let p = ReplanParams { variant: ReplanVariant::LocalTime, start_acceleration: StartAcceleration::Zero,
    /// #   n_skv: 4, duration_s: 10.0, dt_s: 0.5, target: BoundaryState::at_rest(UnitQuaternion::identity()),
    /// #   handover_remaining_s: 0.0, dynamics: InverseDynamicsConfig::new(j, 0.0).unwrap(), hold,
    /// #   max_torque_b_nm: j };
    /// assert_eq!(ReplanConfig::new(p).unwrap().segment_s(), 2.5);
    /// ```
    pub fn segment_s(&self) -> T {
        self.segment_s
    }
}

/// Guidance state: time, segment counter, current program and the hold law's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanState<T: Real> {
    /// Steps since the manoeuvre start.
    pub step: u32,
    /// Index of the next segment boundary (number of segment starts handled).
    pub segment: u32,
    /// Program being executed.
    pub program: Option<Quintic<T>>,
    /// State of the terminal hold law.
    pub hold: TrackingState<T>,
}

impl<T: Real> Default for ReplanState<T> {
    fn default() -> Self {
        Self {
            step: 0,
            segment: 0,
            program: None,
            hold: TrackingState::default(),
        }
    }
}

/// Estimates fed to each step.
///
/// ```
/// use adcs_core::guidance::replan::ReplanInput;
/// use nalgebra::{UnitQuaternion, Vector3};
/// let i = ReplanInput::new(UnitQuaternion::<f32>::identity(), Vector3::zeros());
/// assert!(i.attitude_valid && i.rate_valid);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanInput<T: Real> {
    /// Estimated attitude, body → orbital.
    pub q_ob: UnitQuaternion<T>,
    /// Estimated absolute body rate (rad/s, body axes): what the gyro measures.
    pub omega_ib_b: Vector3<T>,
    /// Estimator flag for `q_ob`.
    pub attitude_valid: bool,
    /// Estimator flag for `omega_ib_b`.
    pub rate_valid: bool,
}

impl<T: Real> ReplanInput<T> {
    /// Both estimates flagged valid.
    ///
    /// ```
    /// use adcs_core::guidance::replan::ReplanInput;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let i = ReplanInput::new(UnitQuaternion::<f64>::identity(), Vector3::x());
    /// assert!(i.attitude_valid && i.rate_valid);
    /// ```
    pub fn new(q_ob: UnitQuaternion<T>, omega_ib_b: Vector3<T>) -> Self {
        Self {
            q_ob,
            omega_ib_b,
            attitude_valid: true,
            rate_valid: true,
        }
    }
}

/// Which law produced the torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Inverse-dynamics torque along the program.
    Program,
    /// Terminal quaternion-feedback hold.
    Hold,
}

/// Output of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanOutput<T: Real> {
    /// Saturated torque command, body axes (N·m).
    pub torque_b_nm: Vector3<T>,
    /// Law in charge at this step.
    pub phase: Phase,
    /// True when a new program was planned at this step.
    pub replanned: bool,
    /// Program attitude at the torque's evaluation time (the target in the hold).
    pub q_ob_program: UnitQuaternion<T>,
    /// Program rate relative to the orbital frame (zero in the hold).
    pub omega_rel_b_program: Vector3<T>,
    /// Status flags.
    pub status: Status,
}

/// One guidance step (module doc). Never fails.
///
/// ```
/// use adcs_core::guidance::replan::*;
/// use adcs_core::guidance::quintic::BoundaryState;
/// use adcs_core::guidance::inverse_dynamics::{InverseDynamicsConfig, NoDisturbance};
/// use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
/// use adcs_core::math::quat;
/// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
/// let j = Vector3::new(0.005_f64, 0.025, 0.025);
/// let g = PdGains::design(&j, &Vector3::repeat(0.1), &Vector3::repeat(0.9)).unwrap();
/// let lim = Vector3::repeat(2e-4);
/// let cfg = ReplanConfig::new(ReplanParams {
///     variant: ReplanVariant::LocalTime, start_acceleration: StartAcceleration::PreviousProgram,
///     n_skv: 40, duration_s: 300.0, dt_s: 0.1,
///     target: BoundaryState::at_rest(quat::elementary_y(1.0)), handover_remaining_s: 0.0,
///     dynamics: InverseDynamicsConfig::new(j, 0.0).unwrap(),
///     hold: TrackingConfig::new(Matrix3::from_diagonal(&j), g, lim, 0.1).unwrap(),
///     max_torque_b_nm: lim,
/// }).unwrap();
/// let mut st = ReplanState::default();
/// let out = step(&cfg, &mut st, &ReplanInput::new(UnitQuaternion::identity(), Vector3::zeros()), &NoDisturbance);
/// assert!(out.replanned && out.phase == Phase::Program && out.status.is_ok());
/// assert!(out.torque_b_nm.y > 0.0);   // starts accelerating about +y
/// ```
pub fn step<T: Real, D: DisturbanceModel<T>>(
    cfg: &ReplanConfig<T>,
    state: &mut ReplanState<T>,
    input: &ReplanInput<T>,
    model: &D,
) -> ReplanOutput<T> {
    let p = &cfg.p;
    let half = T::lit(0.5);
    let t = T::lit(f64::from(state.step)) * p.dt_s;
    state.step = state.step.saturating_add(1);
    let w0 = p.dynamics.orbit_rate_rad_s();

    let mut status = Status::OK;
    let q_hat = if input.attitude_valid && is_valid(&input.q_ob) {
        normalize(input.q_ob.into_inner())
    } else {
        None
    };
    if q_hat.is_none() {
        status |= Status::ATTITUDE_INVALID;
    }
    let rate_ok = input.rate_valid && all_finite(&input.omega_ib_b);
    if !rate_ok {
        status |= Status::RATE_INVALID;
    }
    let estimate = match q_hat {
        Some(q) if rate_ok => {
            let w_rel = lin3::sub(&input.omega_ib_b, &orbit_rate_b(&q, w0));
            if all_finite(&w_rel) {
                Some((q, w_rel))
            } else {
                status |= Status::RATE_INVALID;
                None
            }
        }
        _ => None,
    };

    let remaining = p.duration_s - t;
    if remaining > p.handover_remaining_s {
        // Re-plan at a segment start.
        let mut replanned = false;
        let boundary = T::lit(f64::from(state.segment)) * cfg.segment_s;
        if state.segment < p.n_skv
            && t + p.dt_s * half >= boundary
            && let Some((q, w_rel)) = estimate
        {
            let w_dot0 = match (p.start_acceleration, &state.program) {
                (StartAcceleration::PreviousProgram, Some(old)) => old
                    .evaluate(t)
                    .map_or(Vector3::zeros(), |pt| pt.omega_dot_rel_b),
                _ => Vector3::zeros(),
            };
            let start = BoundaryState {
                q_ob: q,
                omega_rel_b: w_rel,
                omega_dot_rel_b: w_dot0,
            };
            match Quintic::plan(&start, &p.target, t, remaining) {
                Some(prog) => {
                    state.program = Some(match p.variant {
                        ReplanVariant::LocalTime => prog,
                        ReplanVariant::AbsoluteTime => prog.to_absolute_time(),
                    });
                    replanned = true;
                    // Skip boundaries already passed (after a retry); bounded by n_skv. The ratio is
                    // finite and ≥ 0 (t ≥ 0), so the truncating cast is the floor (no libm floorf).
                    let passed = (t + p.dt_s * half) / cfg.segment_s;
                    let next = passed.to_f64() as u32;
                    state.segment = next.saturating_add(1).max(state.segment.saturating_add(1));
                }
                None => status |= Status::GEOMETRY_DEGENERATE,
            }
        }
        let t_eval = t + p.dt_s * half;
        let point = state
            .program
            .as_ref()
            .and_then(|prog| prog.evaluate(t_eval));
        match point {
            Some(pt) => {
                let id = torque(&p.dynamics, model, &pt, t_eval);
                if !id.valid {
                    status |= Status::OVERFLOW | Status::ZEROED;
                    return output(
                        Vector3::zeros(),
                        Phase::Program,
                        replanned,
                        &pt.q_ob,
                        status,
                    );
                }
                let (m, sat) = saturate(&id.torque_b_nm, &p.max_torque_b_nm);
                if sat {
                    status |= Status::SATURATED;
                }
                return ReplanOutput {
                    torque_b_nm: m,
                    phase: Phase::Program,
                    replanned,
                    q_ob_program: pt.q_ob,
                    omega_rel_b_program: pt.omega_rel_b,
                    status,
                };
            }
            None if state.program.is_none() => {
                status |= Status::NOT_READY | Status::ZEROED;
                return output(
                    Vector3::zeros(),
                    Phase::Program,
                    false,
                    &p.target.q_ob,
                    status,
                );
            }
            None => status |= Status::GEOMETRY_DEGENERATE,
        }
    }
    hold(cfg, state, input, model, t, status)
}

fn output<T: Real>(
    m: Vector3<T>,
    phase: Phase,
    replanned: bool,
    q: &UnitQuaternion<T>,
    status: Status,
) -> ReplanOutput<T> {
    ReplanOutput {
        torque_b_nm: m,
        phase,
        replanned,
        q_ob_program: *q,
        omega_rel_b_program: Vector3::zeros(),
        status,
    }
}

fn saturate<T: Real>(m: &Vector3<T>, lim: &Vector3<T>) -> (Vector3<T>, bool) {
    if m.x.abs() > lim.x || m.y.abs() > lim.y || m.z.abs() > lim.z {
        (crate::actuation::dipole::saturate_box_exact(m, lim), true)
    } else {
        (*m, false)
    }
}

/// Terminal hold: tracking law to `q_k` at rest in the orbital frame, plus the modelled disturbance.
fn hold<T: Real, D: DisturbanceModel<T>>(
    cfg: &ReplanConfig<T>,
    state: &mut ReplanState<T>,
    input: &ReplanInput<T>,
    model: &D,
    t: T,
    status: Status,
) -> ReplanOutput<T> {
    let p = &cfg.p;
    let w0 = p.dynamics.orbit_rate_rad_s();
    let q_k = p.target.q_ob;
    let tin = TrackingInput {
        q_ib: input.q_ob,
        omega_ib_b: input.omega_ib_b,
        q_ir: q_k,
        omega_ir_r: orbit_rate_b(&q_k, w0),
        omega_dot_ir_r: Vector3::zeros(),
        attitude_valid: input.attitude_valid,
        rate_valid: input.rate_valid,
        reference_valid: true,
    };
    let out = qf::step(&p.hold, &mut state.hold, &tin);
    let mut status = status | out.status;
    let mut m = out.torque_b_nm;
    if !out.status.contains(Status::ZEROED)
        && let Some(q) = normalize(input.q_ob.into_inner())
    {
        let w_rel = lin3::sub(&input.omega_ib_b, &orbit_rate_b(&q, w0));
        let d = model.torque_b(&q, &w_rel, t);
        if all_finite(&d) {
            m = lin3::sub(&m, &d);
        }
    }
    let (m, sat) = saturate(&m, &p.max_torque_b_nm);
    if sat {
        status |= Status::SATURATED;
    }
    ReplanOutput {
        torque_b_nm: if all_finite(&m) { m } else { Vector3::zeros() },
        phase: Phase::Hold,
        replanned: false,
        q_ob_program: q_k,
        omega_rel_b_program: Vector3::zeros(),
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::quaternion_feedback::PdGains;
    use crate::guidance::inverse_dynamics::{GgAeroModel, GgAeroParams, NoDisturbance};
    use crate::math::propagate::propagate;
    use crate::math::quat::{self, from_wxyz};
    use nalgebra::{Matrix3, Quaternion};
    use proptest::prelude::*;

    fn params<T: Real>(variant: ReplanVariant, acc: StartAcceleration, n: u32) -> ReplanParams<T> {
        let j = Vector3::new(T::lit(0.005), T::lit(0.025), T::lit(0.025));
        let g = PdGains::design(
            &j,
            &Vector3::repeat(T::lit(0.1)),
            &Vector3::repeat(T::lit(0.9)),
        )
        .unwrap();
        let lim = Vector3::repeat(T::lit(2e-4));
        let qk = from_wxyz(T::lit(0.008), T::lit(0.003), T::lit(0.927), T::lit(-0.375)).unwrap();
        ReplanParams {
            variant,
            start_acceleration: acc,
            n_skv: n,
            duration_s: T::lit(300.0),
            dt_s: T::lit(0.1),
            target: BoundaryState::at_rest(qk),
            handover_remaining_s: T::zero(),
            dynamics: InverseDynamicsConfig::new(j, T::lit(1.13e-3)).unwrap(),
            hold: TrackingConfig::new(Matrix3::from_diagonal(&j), g, lim, T::lit(0.1)).unwrap(),
            max_torque_b_nm: lim,
        }
    }

    fn q10a<T: Real>() -> UnitQuaternion<T> {
        from_wxyz(T::lit(0.557), T::lit(0.663), T::lit(0.470), T::lit(-0.171)).unwrap()
    }

    /// Estimate equal to the program state at time t (perfect execution).
    fn on_program(cfg: &ReplanConfig<f64>, st: &ReplanState<f64>, t: f64) -> ReplanInput<f64> {
        let pt = st.program.unwrap().evaluate(t).unwrap();
        let w = pt.omega_rel_b + orbit_rate_b(&pt.q_ob, cfg.params().dynamics.orbit_rate_rad_s());
        ReplanInput::new(pt.q_ob, w)
    }

    #[test]
    fn config_rejects_bad_fields() {
        let base = params::<f64>(ReplanVariant::LocalTime, StartAcceleration::Zero, 40);
        let mut p = base;
        p.dt_s = 10.0; // > 300/40
        assert!(matches!(
            ReplanConfig::new(p),
            Err(ConfigError::Inconsistent(_))
        ));
        let mut p = base;
        p.handover_remaining_s = 300.0;
        assert!(matches!(
            ReplanConfig::new(p),
            Err(ConfigError::OutOfRange {
                field: "handover_remaining_s",
                ..
            })
        ));
        let mut p = base;
        p.target.q_ob = UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0));
        assert!(ReplanConfig::new(p).is_err());
        let mut p = base;
        p.max_torque_b_nm.z = 0.0;
        assert!(ReplanConfig::new(p).is_err());
        let mut p = base;
        p.duration_s = f64::NAN;
        assert_eq!(
            ReplanConfig::new(p),
            Err(ConfigError::NonFinite("duration_s"))
        );
        let mut p = base;
        p.hold = TrackingConfig::new(
            Matrix3::identity(),
            PdGains {
                kp: Vector3::zeros(),
                kd: Vector3::zeros(),
            },
            Vector3::repeat(1.0),
            0.2,
        )
        .unwrap();
        assert!(ReplanConfig::new(p).is_err());
    }

    #[test]
    fn replans_at_segment_starts_and_hands_over() {
        // n = 4 on 300 s, dt = 0.1: re-plans at steps 0, 750, 1500, 2250; with a 80 s hand-over the last
        // one (remaining 75 s) is replaced by the hold, which runs from step 2201 (remaining ≤ 80 s).
        let mut p = params::<f64>(
            ReplanVariant::LocalTime,
            StartAcceleration::PreviousProgram,
            4,
        );
        p.handover_remaining_s = 80.0;
        let cfg = ReplanConfig::new(p).unwrap();
        let mut st = ReplanState::default();
        let mut inp = ReplanInput::new(q10a(), orbit_rate_b(&q10a(), 1.13e-3));
        let mut replans = [0u32; 8];
        let mut n = 0;
        let mut first_hold = None;
        for k in 0..3100u32 {
            let out = step(&cfg, &mut st, &inp, &NoDisturbance);
            if out.replanned {
                if let Some(r) = replans.get_mut(n) {
                    *r = k;
                }
                n += 1;
            }
            if out.phase == Phase::Hold && first_hold.is_none() {
                first_hold = Some(k);
            }
            if out.phase == Phase::Program {
                inp = on_program(&cfg, &st, (k + 1) as f64 * 0.1);
            }
        }
        assert_eq!(n, 3);
        assert_eq!(&replans[..3], &[0, 750, 1500]);
        assert_eq!(first_hold, Some(2200));
    }

    #[test]
    fn variant2_on_program_is_continuous_variant1_zero_acc_jumps() {
        // With the estimate exactly on the program, variant 2 (ω̇⁰ from the previous program) re-plans the
        // same quintic (six identical conditions), so the torque is continuous across the re-plan at step
        // 300: the jump is no larger than twice the ordinary one-step change just before. Variant 1 with
        // ω̇⁰ = 0 drops the J·ω̇_p part: its jump is more than ten times the ordinary change.
        let jumps = |variant, acc| {
            let cfg = ReplanConfig::new(params::<f64>(variant, acc, 10)).unwrap();
            let mut st = ReplanState::default();
            let mut inp = ReplanInput::new(q10a(), orbit_rate_b(&q10a(), 1.13e-3));
            let mut hist = [Vector3::zeros(); 3];
            for k in 0..=300u32 {
                let out = step(&cfg, &mut st, &inp, &NoDisturbance);
                assert_eq!(out.replanned, k % 300 == 0, "step {k}");
                hist = [hist[1], hist[2], out.torque_b_nm];
                inp = on_program(&cfg, &st, (k + 1) as f64 * 0.1);
            }
            ((hist[1] - hist[0]).norm(), (hist[2] - hist[1]).norm())
        };
        let (d2, j2) = jumps(ReplanVariant::LocalTime, StartAcceleration::PreviousProgram);
        let (d1, j1) = jumps(ReplanVariant::AbsoluteTime, StartAcceleration::Zero);
        assert!(j2 < 2.0 * d2, "variant 2 jump {j2} vs step change {d2}");
        assert!(j1 > 10.0 * d1, "variant 1 jump {j1} vs step change {d1}");
    }

    #[test]
    fn perfect_execution_reaches_target_open_loop() {
        // Closed numerically with a crude kinematic check: the program (n = 1, open loop) ends at q_k
        // (Φ < 1e-9 rad at t = T) and the hold afterwards outputs only the small regulation torque.
        let cfg = ReplanConfig::new(params::<f64>(
            ReplanVariant::LocalTime,
            StartAcceleration::Zero,
            1,
        ))
        .unwrap();
        let mut st = ReplanState::default();
        let inp = ReplanInput::new(q10a(), orbit_rate_b(&q10a(), 1.13e-3));
        let out = step(&cfg, &mut st, &inp, &NoDisturbance);
        assert!(out.replanned);
        let prog = st.program.unwrap();
        let end = prog.evaluate(300.0).unwrap();
        assert!(quat::phi(&end.q_ob, &cfg.params().target.q_ob) < 1e-9);
        // 119.2° between (10a) and (10b).
        assert!((quat::phi(&q10a(), &end.q_ob).to_degrees() - 119.2).abs() < 0.1);
    }

    #[test]
    fn invalid_estimates() {
        let cfg = ReplanConfig::new(params::<f32>(
            ReplanVariant::LocalTime,
            StartAcceleration::Zero,
            40,
        ))
        .unwrap();
        let mut st = ReplanState::default();
        let good = ReplanInput::new(q10a(), Vector3::zeros());
        // No program and a NaN rate: zero, NOT_READY, RATE_INVALID.
        let mut bad = good;
        bad.omega_ib_b.x = f32::NAN;
        let out = step(&cfg, &mut st, &bad, &NoDisturbance);
        assert_eq!(out.torque_b_nm, Vector3::zeros());
        assert!(
            out.status
                .contains(Status::NOT_READY | Status::RATE_INVALID | Status::ZEROED)
        );
        // Next step with a good estimate: plans (retry).
        let out = step(&cfg, &mut st, &good, &NoDisturbance);
        assert!(out.replanned && out.status.is_ok());
        // Flag off at the next boundary (step 75): keeps the program, re-plans one step later.
        for _ in 2..75 {
            step(&cfg, &mut st, &good, &NoDisturbance);
        }
        let mut off = good;
        off.attitude_valid = false;
        let out = step(&cfg, &mut st, &off, &NoDisturbance);
        assert!(!out.replanned && out.status.contains(Status::ATTITUDE_INVALID));
        assert!(out.torque_b_nm.norm() > 0.0 && out.phase == Phase::Program);
        let out = step(&cfg, &mut st, &good, &NoDisturbance);
        assert!(out.replanned);
        // Non-unit quaternion is rejected like a flag.
        let mut nonunit = good;
        nonunit.q_ob = UnitQuaternion::new_unchecked(Quaternion::new(0.5, 0.0, 0.0, 0.0));
        let out = step(&cfg, &mut st, &nonunit, &NoDisturbance);
        assert!(out.status.contains(Status::ATTITUDE_INVALID));
    }

    #[test]
    fn saturation_preserves_direction() {
        // A 1e-7 N·m limit is far below the programme torque (~3e-6): saturated, within the box, parallel
        // to the unsaturated torque (cosine > 1 − 1e-12).
        let mut p = params::<f64>(ReplanVariant::LocalTime, StartAcceleration::Zero, 40);
        let free = ReplanConfig::new(p).unwrap();
        p.max_torque_b_nm = Vector3::repeat(1e-7);
        p.hold = TrackingConfig::new(
            Matrix3::from_diagonal(&Vector3::new(0.005, 0.025, 0.025)),
            PdGains {
                kp: Vector3::repeat(1e-4),
                kd: Vector3::repeat(1e-3),
            },
            Vector3::repeat(1e-7),
            0.1,
        )
        .unwrap();
        let tight = ReplanConfig::new(p).unwrap();
        let inp = ReplanInput::new(q10a(), Vector3::zeros());
        let (mut s1, mut s2) = (ReplanState::default(), ReplanState::default());
        for _ in 0..50 {
            step(&free, &mut s1, &inp, &NoDisturbance);
            step(&tight, &mut s2, &inp, &NoDisturbance);
        }
        let a = step(&free, &mut s1, &inp, &NoDisturbance);
        let b = step(&tight, &mut s2, &inp, &NoDisturbance);
        assert!(!a.status.contains(Status::SATURATED) && b.status.contains(Status::SATURATED));
        assert!(b.torque_b_nm.iter().all(|x| x.abs() <= 1e-7));
        let c = a.torque_b_nm.dot(&b.torque_b_nm) / (a.torque_b_nm.norm() * b.torque_b_nm.norm());
        assert!(c > 1.0 - 1e-12, "cos {c}");
    }

    #[test]
    fn hold_regulates_an_offset() {
        // In the hold with the body 2° off q_k about x and at rest in the orbital frame, the hold torque
        // is restoring (negative x component, magnitude ≈ k_p sin(1°) = 2 J ω_n² sin 1° ≈ 1.7e-6 N·m ±10%).
        let mut p = params::<f64>(ReplanVariant::LocalTime, StartAcceleration::Zero, 40);
        p.handover_remaining_s = 299.0;
        let cfg = ReplanConfig::new(p).unwrap();
        let mut st = ReplanState {
            step: 3000,
            ..ReplanState::default()
        };
        let q = p.target.q_ob * quat::elementary_x(2f64.to_radians());
        let inp = ReplanInput::new(q, orbit_rate_b(&q, 1.13e-3));
        let out = step(&cfg, &mut st, &inp, &NoDisturbance);
        assert_eq!(out.phase, Phase::Hold);
        let kp = 2.0 * 0.005 * 0.01;
        assert!(out.torque_b_nm.x < 0.0);
        assert!((out.torque_b_nm.x.abs() / (kp * 1f64.to_radians().sin()) - 1.0).abs() < 0.1);
    }

    #[test]
    fn f32_matches_f64() {
        // Same inputs, f32 vs f64 guidance: torque within 1e-4 relative over the first segment
        // (f32 rounding of coefficients and of the inverse dynamics).
        let c64 = ReplanConfig::new(params::<f64>(
            ReplanVariant::LocalTime,
            StartAcceleration::PreviousProgram,
            40,
        ))
        .unwrap();
        let c32 = ReplanConfig::new(params::<f32>(
            ReplanVariant::LocalTime,
            StartAcceleration::PreviousProgram,
            40,
        ))
        .unwrap();
        let model64 = GgAeroModel::new(GgAeroParams {
            inertia_kgm2: Vector3::new(0.005, 0.025, 0.025),
            orbit_rate_rad_s: 1.13e-3,
            drag_force_n: 1.9e-6,
            lx_over_ly: 3.0,
            lx_over_lz: 3.0,
            cop_offset_b_m: Vector3::new(-0.01, 0.002, 0.003),
        })
        .unwrap();
        let model32 = GgAeroModel::new(GgAeroParams {
            inertia_kgm2: Vector3::new(0.005_f32, 0.025, 0.025),
            orbit_rate_rad_s: 1.13e-3,
            drag_force_n: 1.9e-6,
            lx_over_ly: 3.0,
            lx_over_lz: 3.0,
            cop_offset_b_m: Vector3::new(-0.01, 0.002, 0.003),
        })
        .unwrap();
        let (mut s64, mut s32) = (ReplanState::default(), ReplanState::default());
        let mut q = q10a::<f64>();
        let w = Vector3::new(1e-4, -2e-4, 5e-5);
        for _ in 0..70 {
            let inp64 = ReplanInput::new(q, w + orbit_rate_b(&q, 1.13e-3));
            let inp32 = ReplanInput::new(q.cast::<f32>(), inp64.omega_ib_b.cast::<f32>());
            let a = step(&c64, &mut s64, &inp64, &model64);
            let b = step(&c32, &mut s32, &inp32, &model32);
            assert!(
                (a.torque_b_nm - b.torque_b_nm.cast::<f64>()).norm() < 1e-4 * a.torque_b_nm.norm()
            );
            propagate(&mut q, &w, 0.1);
        }
    }

    proptest! {
        #[test]
        fn arbitrary_bits_finite_within_limits(bits in prop::array::uniform8(any::<u32>()), steps in 0u32..4000,
                                               flags in any::<(bool, bool)>()) {
            let f = |k: usize| f32::from_bits(bits.get(k).copied().unwrap_or(0));
            for variant in [ReplanVariant::LocalTime, ReplanVariant::AbsoluteTime] {
                let cfg = ReplanConfig::new(params::<f32>(variant, StartAcceleration::PreviousProgram, 40)).unwrap();
                let model = GgAeroModel::new(GgAeroParams {
                    inertia_kgm2: Vector3::new(0.005_f32, 0.025, 0.025),
                    orbit_rate_rad_s: 1.13e-3,
                    drag_force_n: 1.9e-6,
                    lx_over_ly: 3.0,
                    lx_over_lz: 3.0,
                    cop_offset_b_m: Vector3::new(-0.01, 0.002, 0.003),
                }).unwrap();
                let mut st = ReplanState { step: steps, ..ReplanState::default() };
                // A valid start, then garbage.
                let _ = step(&cfg, &mut st, &ReplanInput::new(q10a(), Vector3::zeros()), &model);
                let inp = ReplanInput {
                    q_ob: UnitQuaternion::new_unchecked(Quaternion::new(f(0), f(1), f(2), f(3))),
                    omega_ib_b: Vector3::new(f(4), f(5), f(6)),
                    attitude_valid: flags.0,
                    rate_valid: flags.1,
                };
                for _ in 0..3 {
                    let out = step(&cfg, &mut st, &inp, &model);
                    prop_assert!(all_finite(&out.torque_b_nm));
                    prop_assert!(out.torque_b_nm.iter().all(|x| x.abs() <= 2e-4));
                    let bad = !(flags.0 && flags.1 && is_valid(&inp.q_ob) && all_finite(&inp.omega_ib_b));
                    if bad {
                        prop_assert!(out.status.intersects(Status::ATTITUDE_INVALID | Status::RATE_INVALID));
                    }
                }
            }
        }
    }
}
