//! Implements finite-difference B-dot detumbling after Avanzini & Giulietti, "Magnetic detumbling of a
//! rigid spacecraft", J. Guidance, Control, and Dynamics 35(4), 2012: `m = −(k/|B|) ḃ` with `b = B/|B|`,
//! and their gain `k = 2 ω_orb (1 + sin ξ_m) J_min` ([`avanzini_giulietti_gain`]).
//!
//! # Law as implemented
//!
//! * `Ḃ` is the backward difference of two **clean** magnetometer samples, `(B_k − B_{k−1})/Δt`, passed
//!   through a first-order low-pass `Ḃ_f ← Ḃ_f + α (Ḃ − Ḃ_f)` with `α = 1 − exp(−Δt/τ)` (exact
//!   discretisation of `τ Ḃ_f' + Ḃ_f = Ḃ`; `τ = 0` disables it).
//! * **First sample**: nothing to difference, so no command (`NOT_READY`); the filter is *initialised* with
//!   the first difference instead of being started from zero (which would bias the first commands low).
//! * A missing or invalid sample (`valid = false`, non-finite) gives zero and `FIELD_INVALID`; the next
//!   clean sample is differenced over the true gap `(n+1)Δt` as long as `n ≤ max_gap_samples`; beyond that
//!   the differentiator restarts (two clean samples needed again).
//! * `m = −k (Ḃ_f − B (B·Ḃ_f)/|B|²)/|B|²`. NOTE: for a slowly varying field `ḃ = Ḃ_⊥/|B|`, so this is
//!   exactly the Avanzini–Giulietti dipole without its square root: the component of `Ḃ` along `B`
//!   (which makes no torque) is projected out rather than divided by `|B|`.
//! * per-axis limits with direction kept ([`crate::actuation::dipole::limit`]), `|B|` guard.
//!
//! With a time-shared magnetometer ([`super::time_sharing`]) the law is stepped once per clean sample, and
//! `dt_s` is the sampling interval of the clean samples.

use crate::Real;
use crate::actuation::DipoleCommand;
use crate::actuation::dipole::{DipoleConfig, field_norm2, limit};
use crate::error::{ConfigError, check};
use crate::math::lin3;
use crate::math::vector::all_finite;
use crate::sample::MagSample;
use crate::sample::Status;
use nalgebra::Vector3;

/// Avanzini & Giulietti (2012) detumbling gain `k = 2 ω_orb (1 + sin ξ_m) J_min` (N·m·s = kg·m²/s).
///
/// `orbit_rate_rad_s > 0`, `geomag_inclination_rad ∈ [0, π]` (inclination of the orbit plane to the
/// geomagnetic equator), `j_min_kgm2 > 0` (smallest principal moment).
///
/// ```
/// use adcs_core::control::bdot::avanzini_giulietti_gain;
/// let k = avanzini_giulietti_gain(1.1e-3_f64, core::f64::consts::FRAC_PI_2, 0.02).unwrap();
/// assert!((k - 2.0 * 1.1e-3 * 2.0 * 0.02).abs() < 1e-18);
/// assert!(avanzini_giulietti_gain(1.1e-3_f64, 4.0, 0.02).is_err());
/// ```
pub fn avanzini_giulietti_gain<T: Real>(
    orbit_rate_rad_s: T,
    geomag_inclination_rad: T,
    j_min_kgm2: T,
) -> Result<T, ConfigError> {
    check::positive(orbit_rate_rad_s, "orbit_rate_rad_s")?;
    check::in_range(
        geomag_inclination_rad,
        T::zero(),
        T::pi(),
        "geomag_inclination_rad",
        "[0, pi]",
    )?;
    check::positive(j_min_kgm2, "j_min_kgm2")?;
    Ok(T::lit(2.0)
        * orbit_rate_rad_s
        * (T::one() + geomag_inclination_rad.sin_cos_fast().0)
        * j_min_kgm2)
}

/// Validated finite-difference differentiator with first-order filter (shared by the B-dot laws).
///
/// ```
/// use adcs_core::control::bdot::DifferentiatorConfig;
/// let d = DifferentiatorConfig::new(0.5_f32, 0.0, 2).unwrap();
/// assert_eq!(d.alpha(), 1.0);
/// assert!(DifferentiatorConfig::new(0.0_f32, 0.0, 2).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DifferentiatorConfig<T: nalgebra::Scalar> {
    dt_s: T,
    inv_dt_per_s: T,
    alpha: T,
    max_gap_samples: u32,
}

impl<T: Real> DifferentiatorConfig<T> {
    /// Sample interval `dt_s > 0` (s), filter time constant `filter_tau_s ≥ 0` (s; 0 = no filter), and the
    /// longest gap of missing samples bridged without a restart, `max_gap_samples ≤ 16`.
    ///
    /// ```
    /// use adcs_core::control::bdot::DifferentiatorConfig;
    /// let d = DifferentiatorConfig::new(1.0_f64, 1.0, 0).unwrap();
    /// assert!((d.alpha() - (1.0 - (-1.0_f64).exp())).abs() < 1e-15);
    /// assert!(DifferentiatorConfig::new(1.0_f64, 1.0, 17).is_err());
    /// ```
    pub fn new(dt_s: T, filter_tau_s: T, max_gap_samples: u32) -> Result<Self, ConfigError> {
        check::positive(dt_s, "dt_s")?;
        check::non_negative(filter_tau_s, "filter_tau_s")?;
        if max_gap_samples > 16 {
            return Err(ConfigError::OutOfRange {
                field: "max_gap_samples",
                allowed: "[0, 16]",
            });
        }
        let alpha = if filter_tau_s > T::zero() {
            T::one() - (-dt_s / filter_tau_s).exp()
        } else {
            T::one()
        };
        let inv_dt_per_s = check::positive(T::one() / dt_s, "dt_s")?;
        if !alpha.is_finite() || alpha <= T::zero() {
            return Err(ConfigError::Inconsistent(
                "filter_tau_s too long for dt_s: filter gain rounds to zero",
            ));
        }
        Ok(Self {
            dt_s,
            inv_dt_per_s,
            alpha,
            max_gap_samples,
        })
    }

    /// Filter gain `α = 1 − exp(−Δt/τ)`.
    ///
    /// ```
    /// # use adcs_core::control::bdot::DifferentiatorConfig;
    /// // The exact discretisation of a first-order filter: 1 − e^(−dt/τ) = 1 − e^(−1/2) = 0.393469… for
    /// // dt = 1 s, τ = 2 s; no filter (τ = 0) passes the difference through.
    /// let a = DifferentiatorConfig::new(1.0_f64, 2.0, 0).unwrap().alpha();
    /// assert!((a - 0.393_469_340_287_366_6).abs() < 1e-12);
    /// assert_eq!(DifferentiatorConfig::new(0.1_f64, 0.0, 0).unwrap().alpha(), 1.0);
    /// ```
    pub fn alpha(&self) -> T {
        self.alpha
    }

    /// Sample interval, s.
    ///
    /// ```
    /// # use adcs_core::control::bdot::DifferentiatorConfig;
    /// use adcs_core::ConfigError;
    /// // A non-positive interval has no rate to divide by.
    /// assert_eq!(DifferentiatorConfig::new(0.0_f64, 0.0, 0),
    ///     Err(ConfigError::OutOfRange { field: "dt_s", allowed: "(0, inf)" }));
    /// ```
    pub fn dt_s(&self) -> T {
        self.dt_s
    }
}

/// Differentiator memory.
///
/// ```
/// let s = adcs_core::control::bdot::DifferentiatorState::<f32>::default();
/// assert!(!s.have_rate);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DifferentiatorState<T: nalgebra::Scalar> {
    /// Last clean sample, T.
    pub b_prev_b_t: Vector3<T>,
    /// Filtered `Ḃ`, body axes, T/s (meaningful when `have_rate`).
    pub bdot_b_t_s: Vector3<T>,
    /// A clean previous sample exists.
    pub have_prev: bool,
    /// `bdot_b_t_s` holds at least one difference.
    pub have_rate: bool,
    /// Samples missed since `b_prev_b_t`.
    pub missed: u32,
}

impl<T: Real> Default for DifferentiatorState<T> {
    fn default() -> Self {
        Self {
            b_prev_b_t: Vector3::zeros(),
            bdot_b_t_s: Vector3::zeros(),
            have_prev: false,
            have_rate: false,
            missed: 0,
        }
    }
}

/// Feeds one sample; returns the filtered `Ḃ` (T/s, body axes) or why there is none yet.
///
/// ```
/// use adcs_core::actuation::MagSample;
/// use adcs_core::control::{bdot::{differentiate, DifferentiatorConfig, DifferentiatorState}, Status};
/// use nalgebra::Vector3;
/// let cfg = DifferentiatorConfig::new(1.0_f64, 10.0, 1).unwrap();
/// let mut st = DifferentiatorState::default();
/// let s = |x: f64| MagSample { b_field_b_t: Vector3::new(x, 0.0, 2e-5), valid: true };
/// assert_eq!(differentiate(&cfg, &mut st, &s(1e-5)), Err(Status::NOT_READY));
/// // First difference initialises the filter: exactly (2e-5 − 1e-5)/1 s, not α times it.
/// assert_eq!(differentiate(&cfg, &mut st, &s(2e-5)), Ok(Vector3::new(1e-5, 0.0, 0.0)));
/// ```
#[inline]
pub fn differentiate<T: Real>(
    cfg: &DifferentiatorConfig<T>,
    st: &mut DifferentiatorState<T>,
    mag: &MagSample<T>,
) -> Result<Vector3<T>, Status> {
    differentiate_body(cfg, st, mag)
}

/// [`differentiate`] as the B-dot steps call it: inlined in single precision (out of line, the call and
/// the `Result` passed through memory cost the f32 step about 40 instructions on the firmware probe),
/// one shared out-of-line copy otherwise (the `f64` body is soft-float calls on the M4F: inlining it
/// into both laws costs about a kilobyte of flash for nothing). `size_of` is a compile-time constant.
#[inline(always)]
pub(crate) fn differentiate_in_step<T: Real>(
    cfg: &DifferentiatorConfig<T>,
    st: &mut DifferentiatorState<T>,
    mag: &MagSample<T>,
) -> Result<Vector3<T>, Status> {
    if core::mem::size_of::<T>() <= 4 {
        differentiate_body(cfg, st, mag)
    } else {
        differentiate(cfg, st, mag)
    }
}

#[inline(always)]
fn differentiate_body<T: Real>(
    cfg: &DifferentiatorConfig<T>,
    st: &mut DifferentiatorState<T>,
    mag: &MagSample<T>,
) -> Result<Vector3<T>, Status> {
    let b = mag.b_field_b_t;
    if !mag.valid || !all_finite(&b) {
        if st.have_prev {
            st.missed = st.missed.saturating_add(1);
            if st.missed > cfg.max_gap_samples {
                *st = DifferentiatorState::default();
                return Err(Status::FIELD_INVALID | Status::STALE | Status::NOT_READY);
            }
        }
        return Err(Status::FIELD_INVALID | Status::STALE);
    }
    if !st.have_prev {
        st.b_prev_b_t = b;
        st.have_prev = true;
        st.missed = 0;
        return Err(Status::NOT_READY);
    }
    let mut raw = lin3::scale(&lin3::sub(&b, &st.b_prev_b_t), cfg.inv_dt_per_s);
    if st.missed > 0 {
        // Bridge the gap: the difference spans (missed + 1) intervals. One division, only on this branch.
        let n = if st.missed < 31 {
            small_count(st.missed + 1)
        } else {
            T::lit(f64::from(st.missed) + 1.0)
        };
        raw = Vector3::new(raw.x / n, raw.y / n, raw.z / n);
    }
    st.b_prev_b_t = b;
    st.missed = 0;
    if st.have_rate {
        let prev = &st.bdot_b_t_s;
        let filtered = lin3::add(prev, &lin3::scale(&lin3::sub(&raw, prev), cfg.alpha));
        // A finite update implies a finite difference: with α > 0 a non-finite `raw` (or history) makes
        // every later term non-finite. So the nominal path needs one finiteness test, not two.
        if all_finite(&filtered) {
            st.bdot_b_t_s = filtered;
            return Ok(filtered);
        }
    }
    if !all_finite(&raw) {
        // Finite samples whose difference overflows: restart from this sample.
        st.have_rate = false;
        return Err(Status::OVERFLOW | Status::NOT_READY);
    }
    // First difference, or an overflowing filter update (finite but absurd history): (re)start the filter
    // from this difference.
    st.bdot_b_t_s = raw;
    st.have_rate = true;
    Ok(raw)
}

/// `k < 32` as `T`, exactly: its binary digits summed in `T` (integers below 2⁵, exact in any binary
/// float; the constants are compile-time literals).
///
/// NOTE: `T::lit(f64::from(k))` is three software double-precision calls on the Cortex-M4F (`__aeabi_ui2d`,
/// `__aeabi_dadd`, `__aeabi_d2f`, about 150 instructions by the firmware probe); this is about 20.
#[inline(always)]
fn small_count<T: Real>(k: u32) -> T {
    let digit = |mask: u32, value: f64| {
        if k & mask != 0 {
            T::lit(value)
        } else {
            T::zero()
        }
    };
    ((digit(16, 16.0) + digit(8, 8.0)) + (digit(4, 4.0) + digit(2, 2.0))) + digit(1, 1.0)
}

/// Validated B-dot configuration.
///
/// ```
/// use adcs_core::control::bdot::{BdotConfig, DifferentiatorConfig};
/// use adcs_core::actuation::dipole::DipoleConfig;
/// use nalgebra::Vector3;
/// use adcs_core::actuation::MagSample;
/// use adcs_core::control::bdot::{self, BdotState};
/// let cfg = BdotConfig::new(
///     1e-4_f64,
///     DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap(),
///     DifferentiatorConfig::new(1.0, 0.0, 2).unwrap(),
/// ).unwrap();
/// // B turning from (2e-5, 0, 0) T to (2e-5, 1e-7, 0) T in 1 s: Ḃ = (0, 1e-7, 0) T/s and
/// // m = −k Ḃ⊥/|B|² (Ḃ⊥ = Ḃ − B (B·Ḃ)/|B|²) = (1.2499375e-4, −2.4998750e-2, 0) A·m², worked by hand.
/// let mut st = BdotState::default();
/// let s = |y: f64| MagSample { b_field_b_t: Vector3::new(2e-5, y, 0.0), valid: true };
/// bdot::step(&cfg, &mut st, &s(0.0));
/// let m = bdot::step(&cfg, &mut st, &s(1e-7)).dipole_b_am2;
/// assert!((m.x - 1.249_937_502_343_67e-4).abs() < 1e-12, "{m:?}");
/// assert!((m.y + 2.499_875_004_687_34e-2).abs() < 1e-12, "{m:?}");
/// assert_eq!(m.z, 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BdotConfig<T: nalgebra::Scalar> {
    gain_nms: T,
    alloc: DipoleConfig<T>,
    diff: DifferentiatorConfig<T>,
}

impl<T: Real> BdotConfig<T> {
    /// Gain `k > 0` (N·m·s, e.g. [`avanzini_giulietti_gain`]), dipole limits and field guard, differentiator.
    ///
    /// ```
    /// # use adcs_core::control::bdot::{BdotConfig, DifferentiatorConfig};
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// let e = BdotConfig::new(-1.0_f64, DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap(),
    ///     DifferentiatorConfig::new(1.0, 0.0, 0).unwrap());
    /// assert!(e.is_err());
    /// ```
    pub fn new(
        gain_nms: T,
        alloc: DipoleConfig<T>,
        diff: DifferentiatorConfig<T>,
    ) -> Result<Self, ConfigError> {
        check::positive(gain_nms, "gain_nms")?;
        Ok(Self {
            gain_nms,
            alloc,
            diff,
        })
    }

    /// Gain `k`, N·m·s.
    ///
    /// ```
    /// # use adcs_core::control::bdot::{BdotConfig, DifferentiatorConfig};
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// // Avanzini and Giulietti's gain for seed A's 3U (J_min = 0.005 kg·m²) in a polar orbit
    /// // (ω0 = 1.1e-3 rad/s, ξ = π/2): 2 ω0 (1 + sin ξ) J_min = 2.2e-5 N·m·s.
    /// let k = adcs_core::control::bdot::avanzini_giulietti_gain(1.1e-3_f64, core::f64::consts::FRAC_PI_2, 0.005).unwrap();
    /// let c = BdotConfig::new(k, DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap(),
    ///     DifferentiatorConfig::new(1.0, 0.0, 0).unwrap()).unwrap();
    /// assert!((c.gain_nms() - 2.2e-5).abs() < 1e-15);
    /// ```
    pub fn gain_nms(&self) -> T {
        self.gain_nms
    }

    /// The differentiator's sample interval, s (the step period).
    ///
    /// ```
    /// # use adcs_core::control::bdot::{BdotConfig, DifferentiatorConfig};
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// let c = BdotConfig::new(2.0_f64, DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap(),
    ///     DifferentiatorConfig::new(0.25, 0.0, 0).unwrap()).unwrap();
    /// assert_eq!(c.dt_s(), 0.25);
    /// ```
    pub fn dt_s(&self) -> T {
        self.diff.dt_s()
    }
}

/// B-dot state: the differentiator.
///
/// ```
/// let s = adcs_core::control::bdot::BdotState::<f64>::default();
/// assert!(!s.diff.have_prev);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BdotState<T: nalgebra::Scalar> {
    /// Differentiator memory; `diff.bdot_b_t_s` is the filtered `Ḃ` (for logs and the mode manager).
    pub diff: DifferentiatorState<T>,
}

impl<T: Real> Default for BdotState<T> {
    fn default() -> Self {
        Self {
            diff: DifferentiatorState::default(),
        }
    }
}

/// One B-dot step on one magnetometer sample (module doc). Never fails.
///
/// ```
/// use adcs_core::actuation::{dipole::DipoleConfig, MagSample};
/// use adcs_core::control::bdot::{step, BdotConfig, BdotState, DifferentiatorConfig};
/// use nalgebra::Vector3;
/// let cfg = BdotConfig::new(1e-4_f64, DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap(),
///     DifferentiatorConfig::new(1.0, 0.0, 0).unwrap()).unwrap();
/// let mut st = BdotState::default();
/// let s = |x: f64| MagSample { b_field_b_t: Vector3::new(x, 3e-5, 0.0), valid: true };
/// assert!(step(&cfg, &mut st, &s(0.0)).status.contains(adcs_core::control::Status::NOT_READY));
/// let m = step(&cfg, &mut st, &s(1e-6)).dipole_b_am2;  // Ḃ = +1e-6 T/s along x
/// assert!(m.x < 0.0);                                     // the dipole opposes Ḃ
/// ```
#[inline]
pub fn step<T: Real>(
    cfg: &BdotConfig<T>,
    state: &mut BdotState<T>,
    mag: &MagSample<T>,
) -> DipoleCommand<T> {
    let bdot = match differentiate_in_step(&cfg.diff, &mut state.diff, mag) {
        Ok(v) => v,
        Err(s) => return DipoleCommand::zero(s),
    };
    let b2 = match field_norm2(&cfg.alloc, mag) {
        Ok(b2) => b2,
        Err(s) => return DipoleCommand::zero(s),
    };
    let b = &mag.b_field_b_t;
    let inv_b2 = T::one() / b2;
    let bdot_perp = lin3::axpy(&bdot, -(lin3::dot(b, &bdot) * inv_b2), b);
    let m = lin3::scale(&bdot_perp, -cfg.gain_nms * inv_b2);
    limit(&cfg.alloc, &m, Status::OK)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::dipole::realized_torque;
    use crate::actuation::dipole::tests::{v3, within};
    use crate::control::testkit::{ORBIT_RATE, dipole_field_i, rk4_rigid};
    use nalgebra::{Matrix3, UnitQuaternion};
    use proptest::prelude::*;

    fn cfg64(k: f64, max: f64, dt: f64, tau: f64) -> BdotConfig<f64> {
        BdotConfig::new(
            k,
            DipoleConfig::new(Vector3::repeat(max), 1e-7).unwrap(),
            DifferentiatorConfig::new(dt, tau, 2).unwrap(),
        )
        .unwrap()
    }

    fn s64(b: Vector3<f64>) -> MagSample<f64> {
        MagSample {
            b_field_b_t: b,
            valid: true,
        }
    }

    #[test]
    fn dipole_opposes_bdot_and_is_perpendicular_to_b() {
        // Literal samples 1 s apart: Ḃ = (1, −2, 0.5)e-7 T/s. Expected m = −k Ḃ_⊥/|B|² to 1e-12 relative;
        // m·Ḃ < 0 (opposes), m·B = 0 to rounding. A sign error flips the first check, a missing projection
        // breaks the second.
        let cfg = cfg64(1e-4, 100.0, 1.0, 0.0);
        let mut st = BdotState::default();
        let b0 = Vector3::new(2e-5, 1e-5, -3e-5);
        let bd = Vector3::new(1e-7, -2e-7, 5e-8);
        step(&cfg, &mut st, &s64(b0));
        let b1 = b0 + bd;
        let m = step(&cfg, &mut st, &s64(b1)).dipole_b_am2;
        let b2 = b1.norm_squared();
        let expected = -(bd - b1 * (b1.dot(&bd) / b2)) * (1e-4 / b2);
        assert!((m - expected).norm() < 1e-12 * expected.norm());
        assert!(m.dot(&bd) < 0.0);
        assert!(m.dot(&b1).abs() < 1e-12 * m.norm() * b1.norm());
    }

    #[test]
    fn first_sample_filter_init_and_gap() {
        // τ = 4 s, dt = 1 s: α = 1 − e^{−1/4}. Ḃ constant 1e-7 T/s along z: the first difference must give
        // exactly Ḃ (no start-from-zero lag), and a one-sample gap is bridged over 2 s (still exactly Ḃ,
        // to 1e-20 T/s rounding). A gap longer than max_gap (2) restarts.
        let dcfg = DifferentiatorConfig::new(1.0, 4.0, 2).unwrap();
        let mut st = DifferentiatorState::default();
        let b = |k: f64| s64(Vector3::new(2e-5, 0.0, 1e-7 * k));
        assert_eq!(
            differentiate(&dcfg, &mut st, &b(0.0)),
            Err(Status::NOT_READY)
        );
        let d1 = differentiate(&dcfg, &mut st, &b(1.0)).unwrap();
        assert!((d1.z - 1e-7).abs() < 1e-20);
        let missing = MagSample {
            b_field_b_t: Vector3::zeros(),
            valid: false,
        };
        assert!(differentiate(&dcfg, &mut st, &missing).is_err());
        let d3 = differentiate(&dcfg, &mut st, &b(3.0)).unwrap();
        assert!((d3.z - 1e-7).abs() < 1e-20, "{}", d3.z);
        for _ in 0..3 {
            let _ = differentiate(&dcfg, &mut st, &missing);
        }
        assert!(!st.have_prev);
        assert_eq!(
            differentiate(&dcfg, &mut st, &b(7.0)),
            Err(Status::NOT_READY)
        );
        // Step in Ḃ: the filter follows with gain α per sample.
        let mut st = DifferentiatorState::default();
        differentiate(&dcfg, &mut st, &b(0.0)).ok();
        differentiate(&dcfg, &mut st, &b(0.0)).ok(); // Ḃ = 0 initialised
        let d = differentiate(&dcfg, &mut st, &b(1.0)).unwrap();
        assert!((d.z - dcfg.alpha() * 1e-7).abs() < 1e-20);
    }

    #[test]
    fn gain_formula() {
        // k = 2 ω (1 + sin ξ) J_min, literal: ω = 1.1e-3, ξ = 30° → 2·1.1e-3·1.5·0.01 = 3.3e-5.
        let k = avanzini_giulietti_gain(1.1e-3, 30f64.to_radians(), 0.01).unwrap();
        assert!((k - 3.3e-5).abs() < 1e-17);
        let k32 = avanzini_giulietti_gain(1.1e-3_f32, 30f32.to_radians(), 0.01).unwrap();
        assert!((k32 as f64 - 3.3e-5).abs() < 3.3e-5 * 1e-6);
    }

    /// Detumbles a 3U-like body in the dipole field; returns the kinetic energy ratio after `orbits`.
    pub(crate) fn detumble_ratio(orbits: f64) -> f64 {
        let jv = Vector3::new(0.03, 0.035, 0.01);
        let j = Matrix3::from_diagonal(&jv);
        let incl = 60f64.to_radians();
        let k = avanzini_giulietti_gain(ORBIT_RATE, incl, 0.01).unwrap();
        let dt = 0.5;
        let cfg = cfg64(k, 0.2, dt, 2.0);
        let mut st = BdotState::default();
        let mut q = UnitQuaternion::identity();
        let mut w = Vector3::new(0.1, -0.08, 0.12);
        let e0 = 0.5 * w.dot(&(j * w));
        let n = (orbits * 2.0 * core::f64::consts::PI / ORBIT_RATE / dt) as usize;
        for i in 0..n {
            let t = i as f64 * dt;
            let b_b = q.inverse_transform_vector(&dipole_field_i(t, incl));
            let m = step(&cfg, &mut st, &s64(b_b)).dipole_b_am2;
            assert!(m.amax() <= 0.2);
            rk4_rigid(&j, &mut q, &mut w, &realized_torque(&m, &b_b), dt);
        }
        0.5 * w.dot(&(j * w)) / e0
    }

    #[test]
    fn detumbles_in_dipole_field() {
        // 60° inclination, 0.2 A·m² rods, A&G gain, 0.5 s samples, τ = 2 s: after 2 orbits the kinetic
        // energy must be below 1 % of its initial value (a sign error spins the body up instead).
        let r = detumble_ratio(2.0);
        assert!(r < 1e-2, "energy ratio {r}");
    }

    #[test]
    fn f32_matches_f64() {
        // Same two samples in f32 and f64: dipoles agree to 1e-4 relative (the difference of two 3e-5 T
        // samples 1e-7 apart loses ~8 bits of f32 mantissa: 2.5e-7·2^8 ≈ 6e-5).
        let b0 = Vector3::new(2e-5, 1e-5, -3e-5);
        let b1 = b0 + Vector3::new(1e-7, -2e-7, 5e-8);
        let c64 = cfg64(1e-4, 100.0, 1.0, 0.0);
        let c32 = BdotConfig::new(
            1e-4_f32,
            DipoleConfig::new(Vector3::repeat(100.0), 1e-7).unwrap(),
            DifferentiatorConfig::new(1.0, 0.0, 2).unwrap(),
        )
        .unwrap();
        let mut s6 = BdotState::default();
        let mut s3 = BdotState::default();
        step(&c64, &mut s6, &s64(b0));
        let a = step(&c64, &mut s6, &s64(b1)).dipole_b_am2;
        let m32 = |b: Vector3<f64>| MagSample {
            b_field_b_t: b.cast::<f32>(),
            valid: true,
        };
        step(&c32, &mut s3, &m32(b0));
        let f = step(&c32, &mut s3, &m32(b1)).dipole_b_am2;
        assert!((a - f.cast::<f64>()).norm() < 1e-4 * a.norm(), "{a} {f}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(50_000))]
        #[test]
        fn any_bits_finite_and_limited(b0 in v3(), b1 in v3(), b2 in v3(), valid in any::<[bool; 3]>()) {
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = BdotConfig::new(1e-4_f32, DipoleConfig::new(lim, 1e-7).unwrap(),
                DifferentiatorConfig::new(0.5, 1.0, 1).unwrap()).unwrap();
            let mut st = BdotState::default();
            for (b, v) in [b0, b1, b2].iter().zip(valid.iter()) {
                let c = step(&cfg, &mut st, &MagSample { b_field_b_t: *b, valid: *v });
                prop_assert!(within(&c.dipole_b_am2, &lim));
                prop_assert!(all_finite(&st.diff.bdot_b_t_s));
                if !*v || !all_finite(b) {
                    prop_assert!(c.dipole_b_am2 == Vector3::zeros() && c.status.contains(Status::ZEROED));
                }
            }
        }

        #[test]
        fn realistic_field_finite_and_limited(b0 in prop::array::uniform3(-6e-5f32..6e-5),
                                              d in prop::array::uniform3(-1e-5f32..1e-5)) {
            // Realistic magnitudes (where the raw-bit strategy rarely lands): still within limits.
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = BdotConfig::new(1e-4_f32, DipoleConfig::new(lim, 1e-7).unwrap(),
                DifferentiatorConfig::new(0.5, 0.0, 1).unwrap()).unwrap();
            let mut st = BdotState::default();
            let b0 = Vector3::from(b0);
            step(&cfg, &mut st, &MagSample { b_field_b_t: b0, valid: true });
            let c = step(&cfg, &mut st, &MagSample { b_field_b_t: b0 + Vector3::from(d), valid: true });
            prop_assert!(within(&c.dipole_b_am2, &lim));
        }
    }

    /// The differentiator and B-dot step as they were written before the straight-line rewrite (nalgebra
    /// operators, two finiteness tests, `T::lit` for the gap count): the reference the rewrite must equal
    /// bit for bit.
    fn reference_step(
        cfg: &BdotConfig<f32>,
        st: &mut DifferentiatorState<f32>,
        mag: &MagSample<f32>,
    ) -> DipoleCommand<f32> {
        let dcfg = &cfg.diff;
        let b = mag.b_field_b_t;
        let bdot = 'd: {
            if !mag.valid || !all_finite(&b) {
                if st.have_prev {
                    st.missed = st.missed.saturating_add(1);
                    if st.missed > dcfg.max_gap_samples {
                        *st = DifferentiatorState::default();
                        return DipoleCommand::zero(
                            Status::FIELD_INVALID | Status::STALE | Status::NOT_READY,
                        );
                    }
                }
                return DipoleCommand::zero(Status::FIELD_INVALID | Status::STALE);
            }
            if !st.have_prev {
                st.b_prev_b_t = b;
                st.have_prev = true;
                st.missed = 0;
                return DipoleCommand::zero(Status::NOT_READY);
            }
            let mut raw = (b - st.b_prev_b_t) * dcfg.inv_dt_per_s;
            if st.missed > 0 {
                raw /= (f64::from(st.missed) + 1.0) as f32;
            }
            st.b_prev_b_t = b;
            st.missed = 0;
            if !all_finite(&raw) {
                st.have_rate = false;
                return DipoleCommand::zero(Status::OVERFLOW | Status::NOT_READY);
            }
            let filtered = st.bdot_b_t_s + (raw - st.bdot_b_t_s) * dcfg.alpha;
            st.bdot_b_t_s = if st.have_rate && all_finite(&filtered) {
                filtered
            } else {
                raw
            };
            st.have_rate = true;
            break 'd st.bdot_b_t_s;
        };
        let b2 = match field_norm2(&cfg.alloc, mag) {
            Ok(b2) => b2,
            Err(s) => return DipoleCommand::zero(s),
        };
        let inv_b2 = 1.0 / b2;
        let m = (bdot - b * (b.dot(&bdot) * inv_b2)) * (-cfg.gain_nms * inv_b2);
        let lim = cfg.alloc.max_dipole_b_am2();
        if !all_finite(&m) {
            return DipoleCommand::zero(Status::OVERFLOW);
        }
        if m.x.abs() > lim.x || m.y.abs() > lim.y || m.z.abs() > lim.z {
            DipoleCommand {
                dipole_b_am2: crate::actuation::dipole::saturate_box_exact(&m, &lim),
                status: Status::SATURATED,
            }
        } else {
            DipoleCommand {
                dipole_b_am2: m,
                status: Status::OK,
            }
        }
    }

    fn same_bits(a: &Vector3<f32>, b: &Vector3<f32>) -> bool {
        a.iter()
            .zip(b.iter())
            .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
    }

    #[test]
    fn small_count_is_exact() {
        // Every count the gap bridge can see (max_gap_samples ≤ 16 gives k ≤ 17; the routine covers < 32),
        // against the integer itself: exact equality, no tolerance (integers below 2^24 are exact floats).
        for k in 0..32_u32 {
            assert_eq!(small_count::<f32>(k), k as f32);
            assert_eq!(small_count::<f64>(k), f64::from(k));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn rewrite_equals_reference_bit_for_bit(
            seq in prop::collection::vec((v3(), any::<bool>(), 0u8..4), 1..6),
            start in (v3(), v3(), any::<bool>(), any::<bool>(), 0u32..40),
            near in prop::array::uniform3(-6e-5f32..6e-5),
        ) {
            // Arbitrary-bit fields and state (including corrupted states: non-finite history, any gap
            // count), and realistic fields near `near` (where the arithmetic, not the reject paths, runs).
            // Tolerance: none. The rewrite only reorders tests and replaces operators by the same
            // per-component arithmetic, so the output and the state must match the reference exactly.
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = BdotConfig::new(1e-4_f32, DipoleConfig::new(lim, 1e-7).unwrap(),
                DifferentiatorConfig::new(0.5, 1.0, 16).unwrap()).unwrap();
            let (bp, bd, hp, hr, missed) = start;
            let init = DifferentiatorState { b_prev_b_t: bp, bdot_b_t_s: bd, have_prev: hp, have_rate: hr, missed };
            let mut a = BdotState { diff: init };
            let mut r = init;
            for (b, valid, kind) in seq {
                let b = match kind {
                    0 => b,
                    _ => Vector3::from(near) + b.map(|x| if x.is_finite() { x * 1e-40 } else { 0.0 }),
                };
                let mag = MagSample { b_field_b_t: b, valid };
                let ca = step(&cfg, &mut a, &mag);
                let cr = reference_step(&cfg, &mut r, &mag);
                prop_assert_eq!(ca.status, cr.status);
                prop_assert!(same_bits(&ca.dipole_b_am2, &cr.dipole_b_am2), "{:?} {:?}", ca, cr);
                prop_assert!(same_bits(&a.diff.bdot_b_t_s, &r.bdot_b_t_s));
                prop_assert!(same_bits(&a.diff.b_prev_b_t, &r.b_prev_b_t));
                prop_assert_eq!((a.diff.have_prev, a.diff.have_rate, a.diff.missed), (r.have_prev, r.have_rate, r.missed));
            }
        }
    }
}
