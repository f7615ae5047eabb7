//! Multiplicative extended Kalman filter (MEKF) for attitude and gyro bias, after Lefferts, Markley &
//! Shuster (1982, "Kalman filtering for spacecraft attitude estimation", J. Guidance 5(5)) in the form of
//! Crassidis & Junkins, *Optimal Estimation of Dynamic Systems* (2nd ed., §7.2.2, Table 7.1), adapted to
//! the project's Hamilton `q_ib` convention. It is the estimation block of seed A Fig. 4, with the vector
//! measurement model seed A eq. (3) and the rate-sensor model seed A eq. (4).
//!
//! **State.** Global: `q_ib` (body → inertial) and gyro bias `b̂` (rad/s, body). Error (6): `δθ_b` with
//! `q_true = q̂ ⊗ exp(δθ_b)` (body frame, as in [`observation`](super::observation)) and `δb = b − b̂`.
//!
//! **Gyro model** (Farrenkopf): `ω_meas = ω + b + η_v`, `ḃ = η_u`, with angle random walk `σ_v`
//! (rad/√s) and rate random walk `σ_u` (rad/s/√s).
//!
//! **Propagation** over the fixed step `dt` with `ω̂ = ω_meas − b̂` held constant: the attitude by the exact
//! exponential ([`propagate`](crate::math::propagate::propagate)), the covariance `P ← Φ P Φᵀ + Q` with
//! (`x = |ω̂| dt`)
//!
//! * `Φ₁₁ = I − [ω̂×] sin x/|ω̂| + [ω̂×]² (1 − cos x)/|ω̂|²`,
//! * `Φ₁₂ = [ω̂×] (1 − cos x)/|ω̂|² − I dt − [ω̂×]² (x − sin x)/|ω̂|³`, `Φ₂₁ = 0`, `Φ₂₂ = I`,
//! * `Q₁₁ = (σ_v² dt + σ_u² dt³/3) I`, `Q₁₂ = −(σ_u² dt²/2) I`, `Q₂₂ = σ_u² dt I`
//!
//! (the series of the three coefficients is used below `x = 0.1`). The product is formed from 3×3 blocks
//! (`Φ₂₁ = 0`, `Φ₂₂ = I`): with `P = [[A, B], [Bᵀ, C]]`, `X = Φ₁₁A + Φ₁₂Bᵀ`, `Y = Φ₁₁B + Φ₁₂C`,
//! `P' = [[XΦ₁₁ᵀ + YΦ₁₂ᵀ + Q₁₁, Y + Q₁₂], [·, C + Q₂₂]]`, about 160 multiply–adds instead of two 6×6
//! products, in straight-line per-element code.
//!
//! **Vector update** (one per observation, sequentially). With the predicted `b̂ = q̂⁻¹ r_i` and an
//! orthonormal pair `e₁, e₂ ⊥ b̂` (`e₂ = b̂ × e₁`), the measured unit vector `b_m` gives the 2-D innovation
//! `z = (e₁·u, e₂·u)`, `u` the tangent-plane rotation vector carrying `b̂` to `b_m` (equal to `b_m − b̂` to
//! first order, but defined for any angle, so an anti-parallel outlier gives a large innovation). Since
//! `b_m ≈ b̂ + b̂ × δθ`, the two rows of `H` are `[−e₂ᵀ, 0]` and `[e₁ᵀ, 0]`; the QUEST noise model gives
//! `R = σ² I₂`, so the two components are independent scalar updates (no matrix inverse). Each uses the
//! Joseph form `P ← (I − K h) P (I − K h)ᵀ + σ² K Kᵀ`, evaluated for the rank-one structure as
//! `P ← P − K eᵀ − c Kᵀ` with `c = P hᵀ`, `s = h c + σ²`, `e = c − s K` (the Joseph product expanded
//! term by term, valid for any gain; symmetric, so only the 21 upper-triangle entries are formed). The error state is then folded in, `q̂ ← q̂ ⊗ exp(δθ)`, `b̂ ← b̂ + δb`.
//!
//! **Gating.** Before the update the normalized innovation squared `NIS = zᵀ S⁻¹ z`, `S = H P Hᵀ + σ² I₂`, is
//! compared with `gate_nis`; under the model it is χ² with 2 degrees of freedom, whose quantile for
//! probability `p` is exactly `−2 ln(1 − p)` (e.g. 13.8 for p = 0.999). Larger values are rejected and
//! counted.
//!
//! **Re-inflation.** A gate cannot tell an outlier from a filter that is wrong. Converging from a large
//! error (30°) the first accurate update leaves a second-order error of several degrees in axes the
//! covariance then calls known to 0.2°, so every later vector would be rejected and the filter would
//! stay wrong. [`step`] therefore counts consecutive rejections per vector slot; after
//! `max_consecutive_rejections` the filter is re-initialized at its current attitude: bias estimate back
//! to the prior mean (zero) and `P ← P₀`, flagged `reinflated` and counted. (The bias estimate is reset
//! too, not kept with `P₀`: it is what the early nonlinear updates corrupt, and a bias error several times
//! the `P₀` bias sigma keeps every later vector outside the gate, so re-inflation would repeat without
//! end.) Each re-inflation shrinks the
//! attitude error quadratically (30° → ~5° → ~0.2°). A sensor that keeps failing therefore costs periodic
//! re-inflations, visible in `reinflations_total`; isolating it is the caller's FDIR decision.
//!
//! **Keeping P symmetric and positive in f32.** Every step forms only the upper triangle of its result and
//! stores it mirrored, so `P` is exactly symmetric (an explicit `P ← ½(P + Pᵀ)` would be the identity)
//! and each step reads the upper triangle; after every update and propagation the
//! diagonal is clamped below at `VAR_FLOOR_ATT_RAD2` / `VAR_FLOOR_BIAS` (a negative or zero variance
//! from f32 cancellation would make the next `S` or gain meaningless); each off-diagonal is clamped to
//! `|P_ij| ≤ ρ_max √(P_ii P_jj)`, `ρ_max = 0.99999`, so every 2×2 principal minor stays positive. With the
//! Joseph form (a sum of positive semi-definite terms) these keep the f32 filter consistent; the
//! Monte Carlo in `tests/tests/estimation_mekf.rs` runs it in f32 and f64.
//!
//! NOTE: a caller that writes an asymmetric `MekfState::p` itself gets its upper triangle used, not
//! `½(P + Pᵀ)`; the filter's own states are symmetric, for which the two are the same. Reading one
//! triangle saves a pass of 15 additions per step.
//!
//! **Divergence and reset.** [`check_divergence`] (run by [`step`]) declares divergence when the attitude,
//! bias or covariance is non-finite or `trace P > max_cov_trace`, and re-initializes from a supplied
//! attitude (e.g. TRIAD or QUEST of the current vectors) with the initial covariance and zero bias,
//! flagging and counting it.
//!
//! NOTE: the attitude reset after an update ignores the second-order covariance correction of the reset
//! (Markley 2003), as Crassidis & Junkins do; it is negligible for the small corrections of a converged
//! filter.
//!
//! NOTE: an invalid gyro sample (absent, non-finite, or at or beyond `gyro_range_rad_s`: see
//! [`gyro_in_range`]) is replaced by the last valid estimated rate (zero-order hold) with the normal
//! process noise, and flagged. That hold suits a missing sample or two, not a saturated gyro: the held
//! rate is then known to be wrong by more than the range, so the attitude it propagates is meaningless.
//! A saturated gyro and a long gap are mode matters, not filter matters: the flight cycle
//! ([`crate::app`]) restarts the filter from TRIAD while the gyro is beyond its range and the mode
//! manager keeps DETUMBLE, whose B-dot needs no gyro.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::estimation::observation::VectorObservation;
use crate::math::lin3::{
    add, axpy, cross, dot, mat_add, mat_mul, mat_tr_vec, mat_vec, norm_sq, rotate_inv, scale, sub,
    transpose,
};
use crate::math::propagate::{exp_rotation, propagate as propagate_q};
use crate::math::quat::is_valid;
use crate::math::vector::{all_finite, saturate_box};
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// Vector observations processed per [`step`].
pub const MEKF_MAX_VECTORS: usize = 4;

/// Smallest attitude-error variance kept on the diagonal (rad²): (0.1 µrad)².
pub const VAR_FLOOR_ATT_RAD2: f64 = 1e-14;
/// Smallest bias variance kept on the diagonal ((rad/s)²): (1 nrad/s)².
pub const VAR_FLOOR_BIAS: f64 = 1e-18;
/// Largest correlation coefficient kept between two error states.
pub const RHO_MAX: f64 = 0.99999;
/// Shortest accepted raw measurement or reference vector (any unit: tesla, amperes, unit vectors).
pub const MIN_VECTOR_NORM: f64 = 1e-15;

/// Filter parameters (validated by [`MekfConfig::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MekfParams<T> {
    /// Fixed propagation step (s), `> 0`.
    pub dt_s: T,
    /// Gyro angle random walk `σ_v` (rad/√s), `≥ 0`. (0.15 °/√h = 4.36e-5 rad/√s.)
    pub arw_rad_sqrt_s: T,
    /// Gyro rate random walk `σ_u` (rad/s/√s), `≥ 0`.
    pub rrw_rad_s_sqrt_s: T,
    /// Initial 1σ attitude error per axis (rad), `> 0`.
    pub p0_att_rad: T,
    /// Initial 1σ bias per axis (rad/s), `> 0`.
    pub p0_bias_rad_s: T,
    /// Gate on the 2-dof normalized innovation squared, `> 0` (`−2 ln(1 − p)` for acceptance probability p).
    pub gate_nis: T,
    /// Divergence bound on `trace P` (mixed rad² and (rad/s)²), `> trace P₀`.
    pub max_cov_trace: T,
    /// Largest plausible bias per axis (rad/s), `> 0`: the estimate is clamped to it.
    pub max_bias_rad_s: T,
    /// Gyro measurement range per axis (rad/s), `> 0`: samples beyond are invalid.
    pub gyro_range_rad_s: T,
    /// Consecutive gate rejections of one vector slot of [`step`] after which the attitude covariance is
    /// re-inflated to `P₀` (module doc), `≥ 1`.
    pub max_consecutive_rejections: u8,
}

/// Validated MEKF configuration with the precomputed process noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MekfConfig<T> {
    p: MekfParams<T>,
    q11: T,
    q12: T,
    q22: T,
}

impl<T: Real> MekfConfig<T> {
    /// Validates the parameters (every field named in the error).
    ///
    /// ```
    /// use adcs_core::estimation::mekf::{MekfConfig, MekfParams};
    /// let p = MekfParams { dt_s: 0.1_f32, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
    ///     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
    ///     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
    /// assert!(MekfConfig::new(p).is_ok());
    /// assert!(MekfConfig::new(MekfParams { dt_s: 0.0, ..p }).is_err());
    /// ```
    pub fn new(p: MekfParams<T>) -> Result<Self, ConfigError> {
        check::positive(p.dt_s, "dt_s")?;
        check::non_negative(p.arw_rad_sqrt_s, "arw_rad_sqrt_s")?;
        check::non_negative(p.rrw_rad_s_sqrt_s, "rrw_rad_s_sqrt_s")?;
        check::in_range(
            p.p0_att_rad,
            T::lit(1e-6),
            T::pi(),
            "p0_att_rad",
            "[1e-6, pi]",
        )?;
        check::in_range(
            p.p0_bias_rad_s,
            T::lit(1e-9),
            T::one(),
            "p0_bias_rad_s",
            "[1e-9, 1]",
        )?;
        check::positive(p.gate_nis, "gate_nis")?;
        check::positive(p.max_cov_trace, "max_cov_trace")?;
        check::positive(p.max_bias_rad_s, "max_bias_rad_s")?;
        check::positive(p.gyro_range_rad_s, "gyro_range_rad_s")?;
        if p.max_consecutive_rejections == 0 {
            return Err(ConfigError::OutOfRange {
                field: "max_consecutive_rejections",
                allowed: "[1, 255]",
            });
        }
        let three = T::lit(3.0);
        let trace0 = three * (p.p0_att_rad * p.p0_att_rad + p.p0_bias_rad_s * p.p0_bias_rad_s);
        if p.max_cov_trace <= trace0 {
            return Err(ConfigError::Inconsistent(
                "max_cov_trace must exceed trace P0 = 3 (p0_att_rad² + p0_bias_rad_s²)",
            ));
        }
        let (dt, sv2, su2) = (
            p.dt_s,
            p.arw_rad_sqrt_s * p.arw_rad_sqrt_s,
            p.rrw_rad_s_sqrt_s * p.rrw_rad_s_sqrt_s,
        );
        let q11 = sv2 * dt + su2 * dt * dt * dt / three;
        let q12 = -su2 * dt * dt * T::lit(0.5);
        let q22 = su2 * dt;
        if !q11.is_finite() || !q22.is_finite() {
            return Err(ConfigError::Inconsistent(
                "process noise overflows: arw_rad_sqrt_s, rrw_rad_s_sqrt_s or dt_s too large",
            ));
        }
        Ok(Self { p, q11, q12, q22 })
    }

    /// The validated parameters.
    ///
    /// ```
    /// # use adcs_core::estimation::mekf::{MekfConfig, MekfParams};
    /// # let p = MekfParams { dt_s: 0.1_f64, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
    /// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
    /// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
    /// # use adcs_core::ConfigError;
    /// // A variant derived from a validated configuration is validated again.
    /// let cfg = MekfConfig::new(p).unwrap();
    /// assert_eq!(MekfConfig::new(MekfParams { gate_nis: 0.0, ..*cfg.params() }),
    ///     Err(ConfigError::OutOfRange { field: "gate_nis", allowed: "(0, inf)" }));
    /// ```
    pub fn params(&self) -> &MekfParams<T> {
        &self.p
    }

    /// Initial covariance `P₀ = diag(σ_att² I, σ_b² I)`.
    ///
    /// ```
    /// # use adcs_core::estimation::mekf::{MekfConfig, MekfParams};
    /// # let p = MekfParams { dt_s: 0.1_f64, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
    /// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
    /// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
    /// assert_eq!(MekfConfig::new(p).unwrap().p0().m11, 0.25);
    /// ```
    pub fn p0(&self) -> Matrix6<T> {
        let a = self.p.p0_att_rad * self.p.p0_att_rad;
        let b = self.p.p0_bias_rad_s * self.p.p0_bias_rad_s;
        Matrix6::from_diagonal(&Vector6::new(a, a, a, b, b, b))
    }
}

/// Filter state. `Default` is uninitialized: [`step`] initializes it from the first supplied attitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MekfState<T: Real> {
    /// Attitude estimate, body → inertial.
    pub q_ib: UnitQuaternion<T>,
    /// Gyro bias estimate (rad/s, body).
    pub bias_b: Vector3<T>,
    /// Error covariance of `(δθ_b, δb)`.
    pub p: Matrix6<T>,
    /// `true` once initialized.
    pub initialized: bool,
    /// Last valid bias-corrected rate (rad/s), held over invalid gyro samples.
    pub omega_ib_b: Vector3<T>,
    /// Vector updates rejected by the gate since start (saturating).
    pub rejected_total: u32,
    /// Divergence resets since start (saturating).
    pub resets_total: u32,
    /// Covariance re-inflations after repeated rejections since start (saturating).
    pub reinflations_total: u32,
    /// Consecutive gate rejections per vector slot of [`step`].
    pub consecutive_rejections: [u8; MEKF_MAX_VECTORS],
}

impl<T: Real> Default for MekfState<T> {
    fn default() -> Self {
        Self {
            q_ib: UnitQuaternion::identity(),
            bias_b: Vector3::zeros(),
            p: Matrix6::zeros(),
            initialized: false,
            omega_ib_b: Vector3::zeros(),
            rejected_total: 0,
            resets_total: 0,
            reinflations_total: 0,
            consecutive_rejections: [0; MEKF_MAX_VECTORS],
        }
    }
}

/// (Re-)initializes the state at `q_ib` with zero bias and `P₀`; the counters are kept.
///
/// ```
/// use adcs_core::estimation::mekf::{initialize, MekfConfig, MekfParams, MekfState};
/// # let p = MekfParams { dt_s: 0.1_f64, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
/// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
/// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
/// let cfg = MekfConfig::new(p).unwrap();
/// let mut s = MekfState::default();
/// initialize(&cfg, &mut s, &nalgebra::UnitQuaternion::identity());
/// assert!(s.initialized && s.p.m44 == 1e-4);
/// ```
pub fn initialize<T: Real>(
    cfg: &MekfConfig<T>,
    state: &mut MekfState<T>,
    q_ib: &UnitQuaternion<T>,
) {
    state.q_ib = if is_valid(q_ib) {
        *q_ib
    } else {
        UnitQuaternion::identity()
    };
    state.bias_b = Vector3::zeros();
    state.p = cfg.p0();
    state.omega_ib_b = Vector3::zeros();
    state.consecutive_rejections = [0; MEKF_MAX_VECTORS];
    state.initialized = true;
}

/// Re-inflation (module doc): keeps the attitude, sets the bias estimate to zero and `P ← P₀`; counted in
/// `reinflations_total`.
///
/// ```
/// use adcs_core::estimation::mekf::*;
/// # let p = MekfParams { dt_s: 0.1_f64, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
/// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
/// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
/// let cfg = MekfConfig::new(p).unwrap();
/// let mut s = MekfState::default();
/// initialize(&cfg, &mut s, &nalgebra::UnitQuaternion::identity());
/// s.p *= 1e-6;
/// s.bias_b.x = 0.01;
/// reinflate(&cfg, &mut s);
/// assert_eq!(s.p, cfg.p0());
/// assert_eq!(s.bias_b.x, 0.0);
/// assert_eq!(s.reinflations_total, 1);
/// ```
pub fn reinflate<T: Real>(cfg: &MekfConfig<T>, state: &mut MekfState<T>) {
    state.p = cfg.p0();
    state.bias_b = Vector3::zeros();
    state.reinflations_total = state.reinflations_total.saturating_add(1);
}

/// Outcome of [`propagate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PropagateStatus {
    /// Propagated with the gyro sample.
    Ok,
    /// The gyro sample was absent, non-finite or out of range: the last rate was held.
    GyroInvalid,
    /// The filter is not initialized; nothing done.
    NotInitialized,
}

/// `g` is finite and every axis strictly inside `±gyro_range_rad_s`. A reading at full scale is what a
/// saturated gyro outputs whatever the true rate beyond it, so it is outside the range too.
///
/// ```
/// use adcs_core::estimation::mekf::{gyro_in_range, MekfConfig, MekfParams};
/// use nalgebra::Vector3;
/// # let p = MekfParams { dt_s: 0.1_f32, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
/// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
/// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
/// let cfg = MekfConfig::new(p).unwrap();
/// assert!(gyro_in_range(&cfg, &Vector3::new(4.99, -4.99, 0.0)));
/// assert!(!gyro_in_range(&cfg, &Vector3::new(5.0, 0.0, 0.0)));
/// assert!(!gyro_in_range(&cfg, &Vector3::new(0.0, f32::NAN, 0.0)));
/// ```
pub fn gyro_in_range<T: Real>(cfg: &MekfConfig<T>, g: &Vector3<T>) -> bool {
    let r = cfg.p.gyro_range_rad_s;
    all_finite(g) && g.x.abs() < r && g.y.abs() < r && g.z.abs() < r
}

/// Propagates attitude and covariance over `dt_s` with the gyro sample `omega_meas_b` (rad/s, body).
///
/// ```
/// use adcs_core::estimation::mekf::*;
/// use nalgebra::{UnitQuaternion, Vector3};
/// # let p = MekfParams { dt_s: 0.1_f64, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
/// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
/// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
/// let cfg = MekfConfig::new(p).unwrap();
/// let mut s = MekfState::default();
/// initialize(&cfg, &mut s, &UnitQuaternion::identity());
/// for _ in 0..10 { propagate(&cfg, &mut s, Some(&Vector3::new(0.0, 0.0, 0.1))); }
/// assert!((s.q_ib.angle() - 0.1).abs() < 1e-12);
/// assert!(s.p.m11 > 0.25); // covariance grew
/// ```
pub fn propagate<T: Real>(
    cfg: &MekfConfig<T>,
    state: &mut MekfState<T>,
    omega_meas_b: Option<&Vector3<T>>,
) -> PropagateStatus {
    if !state.initialized {
        return PropagateStatus::NotInitialized;
    }
    let status = match omega_meas_b {
        Some(g) if gyro_in_range(cfg, g) => {
            state.omega_ib_b = sub(g, &state.bias_b);
            PropagateStatus::Ok
        }
        _ => PropagateStatus::GyroInvalid,
    };
    let w = state.omega_ib_b;
    let dt = cfg.p.dt_s;
    propagate_q(&mut state.q_ib, &w, dt);
    let (phi11, phi12) = transition(&w, dt);
    let p = Cov::load(&state.p);
    // All three products as `M₁N₁ᵀ + M₂N₂ᵀ` (A and C are symmetric, so A = Aᵀ and C = Cᵀ).
    let x = mat_mul2_tr(&phi11, &p.a, &phi12, &p.b);
    let y = mat_mul2_tr(&phi11, &transpose(&p.b), &phi12, &p.c);
    // A' = X Φ₁₁ᵀ + Y Φ₁₂ᵀ + Q₁₁ is symmetric: its upper triangle is kept (Cov::condition mirrors it).
    let mut next = Cov {
        a: add_diag(&mat_mul2_tr(&x, &phi11, &y, &phi12), cfg.q11),
        b: add_diag(&y, cfg.q12),
        c: add_diag(&p.c, cfg.q22),
    };
    next.condition();
    next.store(&mut state.p);
    status
}

/// `M₁ N₁ᵀ + M₂ N₂ᵀ` (one out-of-line copy per scalar type: the products dominate the soft-float `f64`
/// image's size; the transposes are free inside it, not copies at each call).
#[inline(never)]
fn mat_mul2_tr<T: Real>(
    m1: &Matrix3<T>,
    n1: &Matrix3<T>,
    m2: &Matrix3<T>,
    n2: &Matrix3<T>,
) -> Matrix3<T> {
    mat_add(&mat_mul(m1, &transpose(n1)), &mat_mul(m2, &transpose(n2)))
}

/// `m + s I`.
#[inline(always)]
fn add_diag<T: Real>(m: &Matrix3<T>, s: T) -> Matrix3<T> {
    let mut r = *m;
    r.m11 += s;
    r.m22 += s;
    r.m33 += s;
    r
}

/// `d I + s ω ωᵀ + k [ω×]`, the form of both blocks of `Φ`.
#[inline(never)]
fn sym_skew<T: Real>(w: &Vector3<T>, d: T, s: T, k: T) -> Matrix3<T> {
    let sw = scale(w, s);
    let kw = scale(w, k);
    let (xy, xz, yz) = (sw.x * w.y, sw.x * w.z, sw.y * w.z);
    Matrix3::new(
        d + sw.x * w.x,
        xy - kw.z,
        xz + kw.y,
        xy + kw.z,
        d + sw.y * w.y,
        yz - kw.x,
        xz - kw.y,
        yz + kw.x,
        d + sw.z * w.z,
    )
}

/// `Φ₁₁`, `Φ₁₂` of the module doc for the rate `w` held over `dt`.
fn transition<T: Real>(w: &Vector3<T>, dt: T) -> (Matrix3<T>, Matrix3<T>) {
    let w2 = norm_sq(w);
    let x2 = w2 * dt * dt;
    let one = T::one();
    let (ca, cb, cc) = if x2 < T::lit(0.01) {
        // Series in x = |w| dt, next terms x⁶/5040, x⁶/40320, x⁶/362880: < 3e-10 relative at x = 0.1.
        (
            dt * (one - x2 / T::lit(6.0) + x2 * x2 / T::lit(120.0)),
            dt * dt * (T::lit(0.5) - x2 / T::lit(24.0) + x2 * x2 / T::lit(720.0)),
            dt * dt * dt * (one / T::lit(6.0) - x2 / T::lit(120.0) + x2 * x2 / T::lit(5040.0)),
        )
    } else {
        let wn = w2.sqrt_hw();
        let x = wn * dt;
        // NOTE: `sin_cos_fast`, not libm's `sincosf` (f64 kernels, ~2 500 instructions on the M4F).
        let (s, c) = x.sin_cos_fast();
        (s / wn, (one - c) / w2, (x - s) / (w2 * wn))
    };
    // [ω×]² = ω ωᵀ − |ω|² I, so Φ₁₁ = (1 − b|ω|²) I + b ω ωᵀ − a [ω×] and
    // Φ₁₂ = (c|ω|² − dt) I − c ω ωᵀ + b [ω×] (a, b, c the three coefficients above).
    let phi11 = sym_skew(w, one - cb * w2, cb, -ca);
    let phi12 = sym_skew(w, cc * w2 - dt, -cc, cb);
    (phi11, phi12)
}

/// The covariance as its 3×3 blocks `[[a, b], [bᵀ, c]]`, `a` and `c` stored whole and kept symmetric.
///
/// NOTE: the filter's arithmetic runs on these blocks with straight-line per-element code (the firmware
/// probe measured nalgebra's 6×6 operators at about 8 instructions per element on the Cortex-M4F); the
/// state keeps the `Matrix6` of the public API, read once and written once per step.
#[derive(Clone, Copy)]
struct Cov<T> {
    a: Matrix3<T>,
    b: Matrix3<T>,
    c: Matrix3<T>,
}

impl<T: Real> Cov<T> {
    /// The blocks of the upper triangle of `P` (the filter stores `P` exactly symmetric: see the module
    /// doc).
    #[inline(never)]
    fn load(p: &Matrix6<T>) -> Self {
        Self {
            a: Matrix3::new(
                p.m11, p.m12, p.m13, p.m12, p.m22, p.m23, p.m13, p.m23, p.m33,
            ),
            b: Matrix3::new(
                p.m14, p.m15, p.m16, p.m24, p.m25, p.m26, p.m34, p.m35, p.m36,
            ),
            c: Matrix3::new(
                p.m44, p.m45, p.m46, p.m45, p.m55, p.m56, p.m46, p.m56, p.m66,
            ),
        }
    }

    /// Writes the blocks back into the 6×6 matrix (symmetric).
    #[inline(never)]
    fn store(&self, p: &mut Matrix6<T>) {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        *p = Matrix6::new(
            a.m11, a.m12, a.m13, b.m11, b.m12, b.m13, //
            a.m12, a.m22, a.m23, b.m21, b.m22, b.m23, //
            a.m13, a.m23, a.m33, b.m31, b.m32, b.m33, //
            b.m11, b.m21, b.m31, c.m11, c.m12, c.m13, //
            b.m12, b.m22, b.m32, c.m12, c.m22, c.m23, //
            b.m13, b.m23, b.m33, c.m13, c.m23, c.m33,
        );
    }

    /// Floors the diagonal and clamps correlations (module doc); the blocks are already symmetric.
    #[inline(never)]
    fn condition(&mut self) {
        let (fa, fb) = (T::lit(VAR_FLOOR_ATT_RAD2), T::lit(VAR_FLOOR_BIAS));
        // A NaN stays NaN so that `check_divergence` sees it.
        let floor = |d: &mut T, f: T| {
            if *d < f {
                *d = f;
            }
        };
        floor(&mut self.a.m11, fa);
        floor(&mut self.a.m22, fa);
        floor(&mut self.a.m33, fa);
        floor(&mut self.c.m11, fb);
        floor(&mut self.c.m22, fb);
        floor(&mut self.c.m33, fb);
        let rho2 = T::lit(RHO_MAX * RHO_MAX);
        // The limit of P_ij is ρ² P_ii P_jj, evaluated as (ρ² P_ii) P_jj.
        let (d1, d2, d3) = (self.a.m11, self.a.m22, self.a.m33);
        let (d4, d5, d6) = (self.c.m11, self.c.m22, self.c.m33);
        let (r1, r2, r3, r4, r5) = (rho2 * d1, rho2 * d2, rho2 * d3, rho2 * d4, rho2 * d5);
        let a = &mut self.a;
        a.m12 = clamp_corr(a.m12, r1, d2);
        a.m13 = clamp_corr(a.m13, r1, d3);
        a.m23 = clamp_corr(a.m23, r2, d3);
        (a.m21, a.m31, a.m32) = (a.m12, a.m13, a.m23);
        let c = &mut self.c;
        c.m12 = clamp_corr(c.m12, r4, d5);
        c.m13 = clamp_corr(c.m13, r4, d6);
        c.m23 = clamp_corr(c.m23, r5, d6);
        (c.m21, c.m31, c.m32) = (c.m12, c.m13, c.m23);
        let b = &mut self.b;
        b.m11 = clamp_corr(b.m11, r1, d4);
        b.m12 = clamp_corr(b.m12, r1, d5);
        b.m13 = clamp_corr(b.m13, r1, d6);
        b.m21 = clamp_corr(b.m21, r2, d4);
        b.m22 = clamp_corr(b.m22, r2, d5);
        b.m23 = clamp_corr(b.m23, r2, d6);
        b.m31 = clamp_corr(b.m31, r3, d4);
        b.m32 = clamp_corr(b.m32, r3, d5);
        b.m33 = clamp_corr(b.m33, r3, d6);
    }

    /// One scalar Joseph update with the measurement row `[hᵀ, 0]`, variance `r` and innovation `z`
    /// (module doc), accumulating the error state in `(dth, dbi)`.
    #[inline(never)]
    fn scalar_update(
        &mut self,
        h: &Vector3<T>,
        r: T,
        z: T,
        dth: &mut Vector3<T>,
        dbi: &mut Vector3<T>,
    ) {
        // c = P [h; 0] = (a h, bᵀ h).
        let ca = mat_vec(&self.a, h);
        let cb = mat_tr_vec(&self.b, h);
        let g = dot(h, &ca);
        let s = g + r;
        let inv_s = T::one() / s;
        let (ka, kb) = (scale(&ca, inv_s), scale(&cb, inv_s));
        let innov = z - dot(h, dth);
        *dth = axpy(dth, innov, &ka);
        *dbi = axpy(dbi, innov, &kb);
        // Joseph form for the rank-one gain, expanded: (I − K h) P (I − K h)ᵀ + r K Kᵀ
        // = P − K cᵀ − c Kᵀ + (h c + r) K Kᵀ = P − K eᵀ − c Kᵀ with e = c − (h c + r) K (zero for the
        // optimal gain up to rounding, kept so that the update stays the Joseph product).
        let (ea, eb) = (axpy(&ca, -s, &ka), axpy(&cb, -s, &kb));
        // A and C are symmetric: their upper triangles are kept.
        self.a = upper_mirrored(&rank2_block(&self.a, &ka, &ca, &ka, &ea));
        self.b = rank2_block(&self.b, &ka, &ca, &kb, &eb);
        self.c = upper_mirrored(&rank2_block(&self.c, &kb, &cb, &kb, &eb));
    }
}

/// `P − kᵢ eⱼᵀ − cᵢ kⱼᵀ` for one 3×3 block of the Joseph update (out of line: one copy serves the three
/// blocks).
#[inline(never)]
fn rank2_block<T: Real>(
    p: &Matrix3<T>,
    ki: &Vector3<T>,
    ci: &Vector3<T>,
    kj: &Vector3<T>,
    ej: &Vector3<T>,
) -> Matrix3<T> {
    let f = |pij: T, kii: T, cii: T, kjj: T, ejj: T| pij - kii * ejj - cii * kjj;
    Matrix3::new(
        f(p.m11, ki.x, ci.x, kj.x, ej.x),
        f(p.m12, ki.x, ci.x, kj.y, ej.y),
        f(p.m13, ki.x, ci.x, kj.z, ej.z),
        f(p.m21, ki.y, ci.y, kj.x, ej.x),
        f(p.m22, ki.y, ci.y, kj.y, ej.y),
        f(p.m23, ki.y, ci.y, kj.z, ej.z),
        f(p.m31, ki.z, ci.z, kj.x, ej.x),
        f(p.m32, ki.z, ci.z, kj.y, ej.y),
        f(p.m33, ki.z, ci.z, kj.z, ej.z),
    )
}

/// The symmetric matrix with the upper triangle of `m`.
#[inline(always)]
fn upper_mirrored<T: Real>(m: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::new(
        m.m11, m.m12, m.m13, m.m12, m.m22, m.m23, m.m13, m.m23, m.m33,
    )
}

/// `v` clamped to `±√lim2`, `lim2 = ρ²P_ii · P_jj` (kept when `v² ≤ lim2` or NaN). Out of line: 15 copies
/// per conditioning would cost the soft-float `f64` image about 1 KiB.
#[inline(never)]
fn clamp_corr<T: Real>(v: T, rho2_pii: T, pjj: T) -> T {
    let lim2 = rho2_pii * pjj;
    if v * v > lim2 {
        let lim = lim2.sqrt_hw();
        if v >= T::zero() { lim } else { -lim }
    } else {
        v
    }
}

/// Floors the diagonal and clamps correlations of the upper triangle, then mirrors it (module doc).
#[cfg(test)]
fn condition<T: Real>(p: &mut Matrix6<T>) {
    let mut c = Cov::load(p);
    c.condition();
    c.store(p);
}

/// Outcome of [`update_vector`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UpdateOutcome<T> {
    /// Applied; the 2-dof normalized innovation squared.
    Applied(T),
    /// Rejected by the gate (or a non-finite NIS); the NIS (may be infinite).
    Rejected(T),
    /// The observation was invalid (non-finite, zero vector, sigma out of range).
    Invalid,
    /// The filter is not initialized; nothing done.
    NotInitialized,
}

/// One sequential vector update (module doc).
///
/// ```
/// use adcs_core::estimation::{mekf::*, observation::VectorObservation};
/// use adcs_core::math::quat::elementary_z;
/// use nalgebra::{UnitQuaternion, Vector3};
/// # let p = MekfParams { dt_s: 0.1_f64, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
/// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
/// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
/// let cfg = MekfConfig::new(p).unwrap();
/// let mut s = MekfState::default();
/// initialize(&cfg, &mut s, &UnitQuaternion::identity());
/// let truth = elementary_z(0.2_f64);
/// let obs = VectorObservation { body_b: truth.inverse() * Vector3::x(), reference_i: Vector3::x(), sigma_rad: 0.01 };
/// assert!(matches!(update_vector(&cfg, &mut s, &obs), UpdateOutcome::Applied(_)));
/// assert!((s.q_ib.inverse() * Vector3::x() - obs.body_b).norm() < 0.01);
/// ```
pub fn update_vector<T: Real>(
    cfg: &MekfConfig<T>,
    state: &mut MekfState<T>,
    obs: &VectorObservation<T>,
) -> UpdateOutcome<T> {
    if !state.initialized {
        return UpdateOutcome::NotInitialized;
    }
    let Ok(u) = obs.to_unit(T::lit(MIN_VECTOR_NORM)) else {
        return UpdateOutcome::Invalid;
    };
    let b_pred = rotate_inv(&state.q_ib, &u.r);
    let (e1, e2) = tangent_basis(&b_pred);
    // Tangent-plane rotation vector from b_pred to the measurement.
    let cos_a = dot(&b_pred, &u.b);
    let perp = axpy(&u.b, -cos_a, &b_pred);
    let sin_a = norm_sq(&perp).sqrt_hw();
    let ang = sin_a.atan2(cos_a);
    let (z1, z2) = if sin_a > T::lit(1e-12) {
        let k = ang / sin_a;
        (dot(&e1, &perp) * k, dot(&e2, &perp) * k)
    } else {
        // Parallel (z = 0) or exactly anti-parallel (angle π, direction undefined: take e₁).
        (ang, T::zero())
    };
    let (h1, h2) = (-e2, e1);
    let r = u.sigma_rad * u.sigma_rad;

    let mut p = Cov::load(&state.p);
    let (u1, u2) = (mat_vec(&p.a, &h1), mat_vec(&p.a, &h2));
    let (s11, s12, s22) = (dot(&h1, &u1) + r, dot(&h1, &u2), dot(&h2, &u2) + r);
    let det = s11 * s22 - s12 * s12;
    let nis = (s22 * z1 * z1 - T::lit(2.0) * s12 * z1 * z2 + s11 * z2 * z2) / det;
    if !det.is_finite() || det <= T::zero() || !nis.is_finite() || nis > cfg.p.gate_nis {
        state.rejected_total = state.rejected_total.saturating_add(1);
        let shown = if nis.is_finite() {
            nis
        } else {
            T::max_value().unwrap_or_else(T::one)
        };
        return UpdateOutcome::Rejected(shown);
    }

    let (mut dtheta, mut dbias) = (Vector3::zeros(), Vector3::zeros());
    p.scalar_update(&h1, r, z1, &mut dtheta, &mut dbias);
    p.condition();
    p.scalar_update(&h2, r, z2, &mut dtheta, &mut dbias);
    p.condition();
    p.store(&mut state.p);
    state.q_ib *= exp_rotation(&dtheta);
    state.q_ib.renormalize_fast();
    let lim = Vector3::repeat(cfg.p.max_bias_rad_s);
    state.bias_b = clamp_box(&add(&state.bias_b, &dbias), &lim);
    UpdateOutcome::Applied(nis)
}

/// Clamps each component to `±lim` (not direction-preserving: each bias axis is bounded on its own).
fn clamp_box<T: Real>(v: &Vector3<T>, lim: &Vector3<T>) -> Vector3<T> {
    if !all_finite(v) {
        return saturate_box(v, lim);
    }
    Vector3::new(
        v.x.max(-lim.x).min(lim.x),
        v.y.max(-lim.y).min(lim.y),
        v.z.max(-lim.z).min(lim.z),
    )
}

/// Orthonormal `e₁, e₂ ⊥ v` (unit `v`), `e₂ = v × e₁`, from the axis least aligned with `v`.
fn tangent_basis<T: Real>(v: &Vector3<T>) -> (Vector3<T>, Vector3<T>) {
    let (ax, ay, az) = (v.x.abs(), v.y.abs(), v.z.abs());
    let axis = if ax <= ay && ax <= az {
        Vector3::x()
    } else if ay <= az {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let c = cross(v, &axis);
    // |c| ≥ sqrt(2/3) for a unit v: no small division.
    let e1 = scale(&c, T::one() / norm_sq(&c).sqrt_hw());
    (e1, cross(v, &e1))
}

/// Checks for divergence (non-finite state or covariance, `trace P > max_cov_trace`) and, if found,
/// re-initializes at `fallback_q_ib` (when valid; else the current attitude if valid; else identity).
/// Returns `true` on a reset.
///
/// ```
/// use adcs_core::estimation::mekf::*;
/// use nalgebra::UnitQuaternion;
/// # let p = MekfParams { dt_s: 0.1_f64, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
/// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
/// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
/// let cfg = MekfConfig::new(p).unwrap();
/// let mut s = MekfState::default();
/// initialize(&cfg, &mut s, &UnitQuaternion::identity());
/// s.p.m22 = f64::NAN;
/// assert!(check_divergence(&cfg, &mut s, None));
/// assert_eq!(s.resets_total, 1);
/// assert_eq!(s.p, cfg.p0());
/// ```
pub fn check_divergence<T: Real>(
    cfg: &MekfConfig<T>,
    state: &mut MekfState<T>,
    fallback_q_ib: Option<&UnitQuaternion<T>>,
) -> bool {
    if !state.initialized {
        return false;
    }
    let tr = state.p.trace();
    let finite = state.p.iter().all(|x| x.is_finite())
        && all_finite(&state.bias_b)
        && all_finite(&state.omega_ib_b)
        && is_valid(&state.q_ib);
    if finite && tr <= cfg.p.max_cov_trace {
        return false;
    }
    let q = match fallback_q_ib {
        Some(q) if is_valid(q) => *q,
        _ if is_valid(&state.q_ib) => state.q_ib,
        _ => UnitQuaternion::identity(),
    };
    initialize(cfg, state, &q);
    state.resets_total = state.resets_total.saturating_add(1);
    true
}

/// Inputs of one filter cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MekfInput<T: Real> {
    /// Gyro sample (rad/s, body), the mean rate over the step; `None` when unavailable.
    pub gyro_b: Option<Vector3<T>>,
    /// Vector observations at the end of the step (magnetometer against the field model, sun sensor
    /// against the Sun model, ...); `None` entries are skipped.
    pub vectors: [Option<VectorObservation<T>>; MEKF_MAX_VECTORS],
    /// Attitude for (re-)initialization, e.g. TRIAD/QUEST of the same vectors; used only when the filter is
    /// uninitialized or has diverged.
    pub fallback_q_ib: Option<UnitQuaternion<T>>,
}

/// What happened in one [`step`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MekfStatus {
    /// The filter holds an estimate (false until a valid `fallback_q_ib` has been supplied).
    pub initialized: bool,
    /// Initialized (from `fallback_q_ib`) in this step; no propagation or update was done.
    pub initialized_now: bool,
    /// The gyro sample was invalid; the last rate was held.
    pub gyro_invalid: bool,
    /// Vector updates applied.
    pub used: u8,
    /// Vector updates rejected by the innovation gate.
    pub rejected: u8,
    /// Vector observations present but invalid.
    pub invalid: u8,
    /// Divergence detected and the filter re-initialized.
    pub reset: bool,
    /// The attitude covariance was re-inflated after repeated rejections.
    pub reinflated: bool,
}

impl MekfStatus {
    /// Packed form for telemetry: bit 0 `initialized`, 1 `initialized_now`, 2 `gyro_invalid`, 3
    /// `reset`, 4 `reinflated`; bits 8-11 `used`, 12-15 `rejected`, 16-19 `invalid` (each at most
    /// [`MEKF_MAX_VECTORS`], saturated at 15).
    ///
    /// ```
    /// use adcs_core::estimation::mekf::MekfStatus;
    /// let s = MekfStatus { initialized: true, used: 2, rejected: 1, ..MekfStatus::default() };
    /// assert_eq!(s.word(), 0x0000_1201);
    /// assert_eq!(MekfStatus::from_word(s.word()), s);
    /// ```
    pub fn word(&self) -> u32 {
        let n = |x: u8| u32::from(x.min(15));
        u32::from(self.initialized)
            | (u32::from(self.initialized_now) << 1)
            | (u32::from(self.gyro_invalid) << 2)
            | (u32::from(self.reset) << 3)
            | (u32::from(self.reinflated) << 4)
            | (n(self.used) << 8)
            | (n(self.rejected) << 12)
            | (n(self.invalid) << 16)
    }

    /// Unpacks [`MekfStatus::word`] (bits outside the layout are ignored).
    pub fn from_word(w: u32) -> Self {
        let bit = |k: u32| (w >> k) & 1 == 1;
        let nib = |k: u32| ((w >> k) & 0xF) as u8;
        Self {
            initialized: bit(0),
            initialized_now: bit(1),
            gyro_invalid: bit(2),
            reset: bit(3),
            reinflated: bit(4),
            used: nib(8),
            rejected: nib(12),
            invalid: nib(16),
        }
    }
}

/// Estimate after one [`step`]; always finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MekfOutput<T: Real> {
    /// Attitude estimate (body → inertial).
    pub q_ib: UnitQuaternion<T>,
    /// Bias-corrected body rate (rad/s).
    pub omega_ib_b: Vector3<T>,
    /// Gyro bias estimate (rad/s).
    pub bias_b: Vector3<T>,
    /// 1σ attitude error per body axis (rad), `√diag P₁₁`.
    pub sigma_att_rad: Vector3<T>,
    /// Status.
    pub status: MekfStatus,
}

/// One filter cycle: initialize if needed, propagate with the gyro, apply the vector updates in order,
/// check for divergence.
///
/// ```
/// use adcs_core::estimation::{mekf::*, observation::VectorObservation};
/// use nalgebra::{UnitQuaternion, Vector3};
/// # let p = MekfParams { dt_s: 0.1_f32, arw_rad_sqrt_s: 4.4e-5, rrw_rad_s_sqrt_s: 3e-6,
/// #     p0_att_rad: 0.5, p0_bias_rad_s: 0.01, gate_nis: 13.8, max_cov_trace: 10.0,
/// #     max_bias_rad_s: 0.05, gyro_range_rad_s: 5.0, max_consecutive_rejections: 5 };
/// let cfg = MekfConfig::new(p).unwrap();
/// let mut s = MekfState::default();
/// let mut input = MekfInput { gyro_b: Some(Vector3::zeros()), vectors: [None; MEKF_MAX_VECTORS],
///     fallback_q_ib: Some(UnitQuaternion::identity()) };
/// assert!(step(&cfg, &mut s, &input).status.initialized_now);
/// input.vectors[0] = Some(VectorObservation { body_b: Vector3::x(), reference_i: Vector3::x(), sigma_rad: 0.01 });
/// let out = step(&cfg, &mut s, &input);
/// assert_eq!(out.status.used, 1);
/// ```
pub fn step<T: Real>(
    cfg: &MekfConfig<T>,
    state: &mut MekfState<T>,
    input: &MekfInput<T>,
) -> MekfOutput<T> {
    let mut status = MekfStatus::default();
    if !state.initialized {
        if let Some(q) = input.fallback_q_ib.as_ref().filter(|q| is_valid(q)) {
            initialize(cfg, state, q);
            status.initialized_now = true;
        }
    } else {
        status.gyro_invalid =
            propagate(cfg, state, input.gyro_b.as_ref()) == PropagateStatus::GyroInvalid;
        let mut counts = state.consecutive_rejections;
        for (obs, count) in input.vectors.iter().zip(counts.iter_mut()) {
            let Some(obs) = obs else { continue };
            match update_vector(cfg, state, obs) {
                UpdateOutcome::Applied(_) => {
                    status.used = status.used.saturating_add(1);
                    *count = 0;
                }
                UpdateOutcome::Rejected(_) => {
                    status.rejected = status.rejected.saturating_add(1);
                    *count = count.saturating_add(1);
                    if *count >= cfg.p.max_consecutive_rejections {
                        reinflate(cfg, state);
                        status.reinflated = true;
                        *count = 0;
                    }
                }
                UpdateOutcome::Invalid => status.invalid = status.invalid.saturating_add(1),
                UpdateOutcome::NotInitialized => {}
            }
        }
        state.consecutive_rejections = counts;
        status.reset = check_divergence(cfg, state, input.fallback_q_ib.as_ref());
    }
    status.initialized = state.initialized;
    let d = state.p.diagonal();
    MekfOutput {
        q_ib: state.q_ib,
        omega_ib_b: state.omega_ib_b,
        bias_b: state.bias_b,
        sigma_att_rad: Vector3::new(
            d.x.max(T::zero()).sqrt_hw(),
            d.y.max(T::zero()).sqrt_hw(),
            d.z.max(T::zero()).sqrt_hw(),
        ),
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimation::observation::error_vector_b;
    use crate::math::quat::{elementary_x, elementary_z, from_wxyz, phi};
    use proptest::prelude::*;

    fn params<T: Real>() -> MekfParams<T> {
        MekfParams {
            dt_s: T::lit(0.1),
            arw_rad_sqrt_s: T::lit(4.36e-5),
            rrw_rad_s_sqrt_s: T::lit(3e-6),
            p0_att_rad: T::lit(0.5),
            p0_bias_rad_s: T::lit(0.005),
            gate_nis: T::lit(13.8),
            max_cov_trace: T::lit(10.0),
            max_bias_rad_s: T::lit(0.05),
            gyro_range_rad_s: T::lit(5.0),
            max_consecutive_rejections: 5,
        }
    }

    fn init<T: Real>(q: UnitQuaternion<T>) -> (MekfConfig<T>, MekfState<T>) {
        let cfg = MekfConfig::new(params()).unwrap();
        let mut s = MekfState::default();
        initialize(&cfg, &mut s, &q);
        (cfg, s)
    }

    #[test]
    fn transition_matches_numerical_exponential() {
        // Φ = exp(F dt) with F = [[−[ω×], −I], [0, 0]]; compare with a 40-term Taylor series of exp.
        let w = Vector3::new(0.3_f64, -0.2, 0.5);
        for dt in [0.1, 2.0] {
            let (p11, p12) = transition(&w, dt);
            let mut f = Matrix6::<f64>::zeros();
            f.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(-w.cross_matrix()));
            f.fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&(-Matrix3::identity()));
            let (mut term, mut sum) = (Matrix6::identity(), Matrix6::identity());
            for k in 1..40 {
                term = term * f * dt / k as f64;
                sum += term;
            }
            // Reference series converged to rounding (|F dt| ≤ 2.2). dt = 0.1 (x = 0.06) uses the
            // truncated series of the coefficients, whose first omitted term is x⁶/5040 ≈ 1e-11 relative.
            let tol = if dt < 1.0 { 1e-12 } else { 1e-13 };
            let (e11, e12) = (
                (sum.fixed_view::<3, 3>(0, 0) - p11).norm(),
                (sum.fixed_view::<3, 3>(0, 3) - p12).norm(),
            );
            assert!(e11 < tol && e12 < tol, "{dt} {e11} {e12}");
        }
        // Series branch (x < 0.1) against the closed form just above it: the step in dt (2e-7 / |ω|)
        // moves Φ by ~1e-6; a branch mismatch would show as more.
        let (s11, s12) = transition(&w, 0.0999999 / w.norm());
        let (c11, c12) = transition(&w, 0.1000001 / w.norm());
        assert!((s11 - c11).norm() < 1e-6 && (s12 - c12).norm() < 1e-6);
    }

    #[test]
    fn covariance_growth_without_measurements_matches_closed_form() {
        // ω = 0: P₁₁(t) = σ_θ0² + σ_b0² t² + σ_v² t + σ_u² t³/3 (Farrenkopf), exact for the discrete model.
        let (cfg, mut s) = init(UnitQuaternion::<f64>::identity());
        for _ in 0..100 {
            propagate(&cfg, &mut s, Some(&Vector3::zeros()));
        }
        let t = 10.0;
        let p = params::<f64>();
        let want = p.p0_att_rad.powi(2)
            + p.p0_bias_rad_s.powi(2) * t * t
            + p.arw_rad_sqrt_s.powi(2) * t
            + p.rrw_rad_s_sqrt_s.powi(2) * t.powi(3) / 3.0;
        assert!(
            (s.p.m11 - want).abs() < 1e-14 * want.max(1.0),
            "{} {}",
            s.p.m11,
            want
        );
        let want_ab = -p.p0_bias_rad_s.powi(2) * t - p.rrw_rad_s_sqrt_s.powi(2) * t * t / 2.0;
        assert!((s.p.m14 - want_ab).abs() < 1e-15);
    }

    #[test]
    fn update_reduces_covariance_and_corrects_attitude_f64_f32() {
        let truth = from_wxyz(0.9_f64, 0.1, -0.2, 0.3).unwrap();
        let est0 = truth * exp_rotation(&Vector3::new(0.05, -0.03, 0.02));
        let (cfg, mut s) = init(est0);
        let (cfg32, mut s32) = init(est0.cast::<f32>());
        for r in [Vector3::new(1.0, 0.2, 0.1), Vector3::new(-0.1, 0.3, 1.0)] {
            let o = VectorObservation {
                body_b: truth.inverse() * r,
                reference_i: r,
                sigma_rad: 1e-3,
            };
            assert!(matches!(
                update_vector(&cfg, &mut s, &o),
                UpdateOutcome::Applied(_)
            ));
            let o32 = VectorObservation {
                body_b: o.body_b.cast::<f32>(),
                reference_i: r.cast::<f32>(),
                sigma_rad: 1e-3,
            };
            assert!(matches!(
                update_vector(&cfg32, &mut s32, &o32),
                UpdateOutcome::Applied(_)
            ));
        }
        // Two exact vectors with σ = 1e-3 against a 0.5 rad prior: the EKF leaves a second-order error of
        // about |δθ|² ≈ 4e-3 rad from the linearization; a second pass would remove it.
        assert!(phi(&s.q_ib, &truth) < 5e-3, "{}", phi(&s.q_ib, &truth));
        assert!(s.p.fixed_view::<3, 3>(0, 0).trace() < 1e-5);
        // f32 within 1e-4 rad of f64 (rounding in the 0.25 → 1e-6 covariance contraction).
        assert!(phi(&s32.q_ib.cast::<f64>(), &s.q_ib) < 1e-4);
        assert!(s.p.symmetric_part() == s.p);
    }

    #[test]
    fn measurement_jacobian_sign() {
        // A small body-frame error δθ: b_true = (I − [δθ×]) b_pred, and the filter must recover δθ's
        // component perpendicular to b (the parallel one is unobservable).
        let q_est = UnitQuaternion::<f64>::identity();
        let d = Vector3::new(0.0, 1e-3, 2e-3);
        let truth = q_est * exp_rotation(&d);
        let (cfg, mut s) = init(q_est);
        let o = VectorObservation {
            body_b: truth.inverse() * Vector3::x(),
            reference_i: Vector3::x(),
            sigma_rad: 1e-6,
        };
        update_vector(&cfg, &mut s, &o);
        let e = error_vector_b(&q_est, &s.q_ib);
        // σ = 1e-6 ≪ prior: δθ⊥ recovered to 1e-6 relative + second order (1e-6).
        assert!(
            (e.y - d.y).abs() < 1e-8 && (e.z - d.z).abs() < 1e-8,
            "{e:?}"
        );
        assert!(e.x.abs() < 1e-9);
    }

    #[test]
    fn degenerate_outlier_rejected_and_counted() {
        let (cfg, mut s) = init(UnitQuaternion::<f64>::identity());
        // Tighten the prior so that a 30° jump is far outside the gate.
        s.p = Matrix6::from_diagonal(&Vector6::new(1e-6, 1e-6, 1e-6, 1e-10, 1e-10, 1e-10));
        let before = s;
        let o = VectorObservation {
            body_b: elementary_z(0.5_f64) * Vector3::x(),
            reference_i: Vector3::x(),
            sigma_rad: 0.01,
        };
        assert!(
            matches!(update_vector(&cfg, &mut s, &o), UpdateOutcome::Rejected(n) if n > 1000.0)
        );
        assert_eq!(s.q_ib, before.q_ib);
        assert_eq!(s.rejected_total, 1);
        // Anti-parallel measurement: innovation angle π, rejected too.
        let o = VectorObservation {
            body_b: -Vector3::x(),
            reference_i: Vector3::x(),
            sigma_rad: 0.01,
        };
        assert!(matches!(
            update_vector(&cfg, &mut s, &o),
            UpdateOutcome::Rejected(_)
        ));
        assert_eq!(s.rejected_total, 2);
    }

    #[test]
    fn degenerate_invalid_observation() {
        let (cfg, mut s) = init(UnitQuaternion::<f32>::identity());
        let before = s;
        for o in [
            VectorObservation {
                body_b: Vector3::new(f32::NAN, 0.0, 0.0),
                reference_i: Vector3::x(),
                sigma_rad: 0.01,
            },
            VectorObservation {
                body_b: Vector3::zeros(),
                reference_i: Vector3::x(),
                sigma_rad: 0.01,
            },
            VectorObservation {
                body_b: Vector3::x(),
                reference_i: Vector3::x(),
                sigma_rad: -1.0,
            },
        ] {
            assert_eq!(update_vector(&cfg, &mut s, &o), UpdateOutcome::Invalid);
        }
        assert_eq!(s, before);
    }

    #[test]
    fn degenerate_not_initialized() {
        let cfg = MekfConfig::new(params::<f64>()).unwrap();
        let mut s = MekfState::default();
        assert_eq!(
            propagate(&cfg, &mut s, Some(&Vector3::zeros())),
            PropagateStatus::NotInitialized
        );
        let input = MekfInput {
            gyro_b: Some(Vector3::zeros()),
            vectors: [None; MEKF_MAX_VECTORS],
            fallback_q_ib: None,
        };
        let out = step(&cfg, &mut s, &input);
        assert!(!out.status.initialized && !s.initialized);
    }

    #[test]
    fn degenerate_gyro_invalid_holds_rate() {
        let (cfg, mut s) = init(UnitQuaternion::<f64>::identity());
        propagate(&cfg, &mut s, Some(&Vector3::new(0.0, 0.0, 0.2)));
        for g in [
            None,
            Some(Vector3::new(f64::NAN, 0.0, 0.0)),
            Some(Vector3::new(0.0, 0.0, 9.0)),
        ] {
            assert_eq!(
                propagate(&cfg, &mut s, g.as_ref()),
                PropagateStatus::GyroInvalid
            );
        }
        // Four steps at the held 0.2 rad/s.
        assert!((phi(&s.q_ib, &elementary_z(0.08))) < 1e-12);
    }

    #[test]
    fn degenerate_divergence_resets_to_fallback() {
        let (cfg, mut s) = init(UnitQuaternion::<f64>::identity());
        s.p *= 100.0; // trace 3·25·100 > 10
        let fb = elementary_x(1.0);
        assert!(check_divergence(&cfg, &mut s, Some(&fb)));
        assert_eq!(s.q_ib, fb);
        assert_eq!(s.p, cfg.p0());
        assert_eq!(s.resets_total, 1);
        // A healthy state is left alone.
        assert!(!check_divergence(
            &cfg,
            &mut s,
            Some(&UnitQuaternion::identity())
        ));
        assert_eq!(s.q_ib, fb);
        // Non-finite bias, no fallback: the current attitude is kept.
        s.bias_b.x = f64::INFINITY;
        assert!(check_divergence(&cfg, &mut s, None));
        assert_eq!(s.q_ib, fb);
        assert_eq!(s.bias_b, Vector3::zeros());
    }

    #[test]
    fn conditioning_keeps_positive_diagonal_and_correlations() {
        let mut p = Matrix6::<f32>::identity();
        p.m11 = -1.0;
        p.m25 = 3.0;
        p.m52 = 2.0;
        condition(&mut p);
        assert_eq!(p.m11, VAR_FLOOR_ATT_RAD2 as f32);
        assert!(p.m25 == p.m52 && p.m25 <= 1.0 && p.m25 > 0.99);
    }

    #[test]
    fn config_rejects_bad_fields() {
        let p = params::<f64>();
        assert_eq!(
            MekfConfig::new(MekfParams {
                gate_nis: f64::NAN,
                ..p
            }),
            Err(ConfigError::NonFinite("gate_nis"))
        );
        assert!(
            MekfConfig::new(MekfParams {
                max_cov_trace: 0.5,
                ..p
            })
            .is_err()
        );
        assert!(
            MekfConfig::new(MekfParams {
                p0_att_rad: 4.0,
                ..p
            })
            .is_err()
        );
        assert!(
            MekfConfig::new(MekfParams {
                arw_rad_sqrt_s: -1.0,
                ..p
            })
            .is_err()
        );
        assert!(
            MekfConfig::new(MekfParams {
                arw_rad_sqrt_s: 1e200,
                ..p
            })
            .is_err()
        );
    }

    proptest! {
        #[test]
        fn garbage_bits_keep_state_finite(bits in prop::collection::vec(any::<u32>(), 40)) {
            let f = |i: usize| f32::from_bits(bits[i]);
            let (cfg, mut s) = init(UnitQuaternion::<f32>::identity());
            for k in 0..3 {
                let o = 13 * k;
                let v = |i: usize| Vector3::new(f(o + i), f(o + i + 1), f(o + i + 2));
                let input = MekfInput {
                    gyro_b: Some(v(0)),
                    vectors: [
                        Some(VectorObservation { body_b: v(3), reference_i: v(6), sigma_rad: f(o + 9) }),
                        Some(VectorObservation { body_b: v(10), reference_i: v(1), sigma_rad: f(o + 12) }),
                        None,
                        None,
                    ],
                    fallback_q_ib: crate::math::quat::from_wxyz(f(o), f(o + 4), f(o + 8), f(o + 12)),
                };
                let out = step(&cfg, &mut s, &input);
                prop_assert!(is_valid(&out.q_ib));
                prop_assert!(all_finite(&out.omega_ib_b) && all_finite(&out.bias_b) && all_finite(&out.sigma_att_rad));
                prop_assert!(s.p.iter().all(|x| x.is_finite()));
                prop_assert!(s.p.trace() <= cfg.params().max_cov_trace);
                prop_assert_eq!(out.status.used + out.status.rejected + out.status.invalid, 2);
            }
        }
    }
}
