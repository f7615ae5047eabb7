//! Gyro-less rate for detumbling: the body rate perpendicular to the geomagnetic field, from successive
//! magnetometer samples (B-dot differences). This is the rate source of the detumbling mode when no gyro
//! is available or trusted; it is not an attitude estimator and does not feed the MEKF.
//!
//! **What it observes.** For a field fixed in inertial space, the body-frame field obeys
//! `Ḃ_b = −ω_ib_b × B_b`, so `B × Ḃ = −|B|² ω⊥` and
//!
//! `ω⊥ = (Ḃ × B)/|B|²`,
//!
//! the component of `ω_ib_b` perpendicular to `B`. **The component along `B` is not observable** from the
//! field direction at all: a spin about the field line leaves `B_b` unchanged. Detumbling laws of the
//! B-dot family need only `ω⊥` (the torque `m × B` cannot act along `B` either), which is why this is
//! enough for them and nothing more.
//!
//! **Discrete form.** Between samples `B₀ = B_{k−1}` and `B₁ = B_k`, the rotation carrying `B₀`'s direction
//! to `B₁`'s is the angle `α = atan2(|B₀ × B₁|, B₀·B₁)` about `B₀ × B₁`; the body turned the opposite way:
//! `ω⊥ = −α (B₀ × B₁)/(|B₀ × B₁| dt)`. It equals the continuous formula to first order and stays exact
//! (for a rate perpendicular to `B` and constant over the step) up to `α < π`, i.e. `|ω⊥| dt < π`; faster
//! tumbles alias. With a rate component along `B` the field sweeps a cone and the chord's direction is off
//! by half the turn, an error first order in `|ω| dt`. An optional first-order low-pass `ω̄ ← ω̄ + k(ω⊥ − ω̄)` smooths magnetometer noise.
//!
//! NOTE: the field direction also turns in inertial space along the orbit (about twice the orbital rate,
//! ≈ 2e-3 rad/s in LEO); that motion appears as a rate error of that size. It is negligible against
//! detumbling rates (degrees per second), and is the reason this is not a fine rate source.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::math::vector::{all_finite, norm, saturate_norm};
use nalgebra::Vector3;

/// Validated configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyrolessConfig<T> {
    dt_s: T,
    min_field: T,
    smoothing: T,
    max_rate_rad_s: T,
}

impl<T: Real> GyrolessConfig<T> {
    /// `dt_s > 0` magnetometer sample interval; `min_field > 0` smallest usable field magnitude (the
    /// magnetometer's unit, e.g. tesla); `smoothing ∈ (0, 1]` the low-pass gain `k` (1 = no filtering);
    /// `max_rate_rad_s > 0` output saturation (≤ π/dt is the aliasing limit).
    ///
    /// ```
    /// use adcs_core::estimation::gyroless_rate::GyrolessConfig;
    /// assert!(GyrolessConfig::new(0.1_f32, 1e-6, 0.5, 1.0).is_ok());
    /// assert!(GyrolessConfig::new(0.1_f32, 1e-6, 0.0, 1.0).is_err());
    /// ```
    pub fn new(
        dt_s: T,
        min_field: T,
        smoothing: T,
        max_rate_rad_s: T,
    ) -> Result<Self, ConfigError> {
        let dt_s = check::positive(dt_s, "dt_s")?;
        let min_field = check::positive(min_field, "min_field")?;
        let smoothing = check::in_range(smoothing, T::zero(), T::one(), "smoothing", "(0, 1]")?;
        if smoothing <= T::zero() {
            return Err(ConfigError::OutOfRange {
                field: "smoothing",
                allowed: "(0, 1]",
            });
        }
        let max_rate_rad_s = check::positive(max_rate_rad_s, "max_rate_rad_s")?;
        Ok(Self {
            dt_s,
            min_field,
            smoothing,
            max_rate_rad_s,
        })
    }
}

/// State: the previous field sample and the filtered rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GyrolessState<T: Real> {
    /// Previous valid field sample.
    pub prev_b: Option<Vector3<T>>,
    /// Filtered `ω⊥` (rad/s, body).
    pub omega_perp_b: Vector3<T>,
}

/// What the step met.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GyrolessStatus {
    /// Rate updated.
    Ok,
    /// First valid sample: no difference yet; the output is the held (initially zero) rate.
    FirstSample,
    /// Sample non-finite or below `min_field`: held rate returned, the previous sample is forgotten.
    InvalidField,
    /// Rate updated and saturated at `max_rate_rad_s`.
    Saturated,
}

/// Output of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyrolessOutput<T: Real> {
    /// Filtered rate perpendicular to `B` (rad/s, body); the component along `B` is unobserved (zero).
    pub omega_perp_b: Vector3<T>,
    /// Outcome.
    pub status: GyrolessStatus,
}

/// One magnetometer sample `b_field_b` (body axes, any unit above `min_field`).
///
/// ```
/// use adcs_core::estimation::gyroless_rate::*;
/// use adcs_core::math::quat::elementary_z;
/// use nalgebra::Vector3;
/// let cfg = GyrolessConfig::new(0.1_f64, 1e-9, 1.0, 2.0).unwrap();
/// let mut s = GyrolessState::default();
/// let b_i = Vector3::new(2e-5, 0.0, 1e-5);
/// // Body spinning at 0.3 rad/s about z: the body-frame field turns the other way.
/// step(&cfg, &mut s, &b_i);
/// let out = step(&cfg, &mut s, &(elementary_z(0.03).inverse() * b_i));
/// // Only the part of ω perpendicular to B is seen. With a component along B the field moves on a cone
/// // and the chord tilts by half the turn (0.015 rad), so agreement is first order in |ω| dt: 0.3 × 0.015.
/// let b = b_i.normalize();
/// let want = Vector3::new(0.0, 0.0, 0.3) - b * b.z * 0.3;
/// assert!((out.omega_perp_b - want).norm() < 6e-3);
/// ```
pub fn step<T: Real>(
    cfg: &GyrolessConfig<T>,
    state: &mut GyrolessState<T>,
    b_field_b: &Vector3<T>,
) -> GyrolessOutput<T> {
    let held = |state: &GyrolessState<T>, status| GyrolessOutput {
        omega_perp_b: state.omega_perp_b,
        status,
    };
    let n1 = norm(b_field_b);
    if !all_finite(b_field_b) || !n1.is_finite() || n1 < cfg.min_field {
        state.prev_b = None;
        return held(state, GyrolessStatus::InvalidField);
    }
    let b1 = b_field_b / n1;
    let Some(b0) = state.prev_b.replace(b1) else {
        return held(state, GyrolessStatus::FirstSample);
    };
    let cross = b0.cross(&b1);
    let s = norm(&cross);
    let alpha = s.atan2(b0.dot(&b1));
    let raw = if s > T::lit(1e-12) {
        cross * (-alpha / (s * cfg.dt_s))
    } else {
        // No measurable turn (or exactly 180°, which aliases): zero perpendicular rate.
        Vector3::zeros()
    };
    let filtered = state.omega_perp_b + (raw - state.omega_perp_b) * cfg.smoothing;
    let limited = saturate_norm(&filtered, cfg.max_rate_rad_s);
    let status = if limited == filtered {
        GyrolessStatus::Ok
    } else {
        GyrolessStatus::Saturated
    };
    state.omega_perp_b = limited;
    held(state, status)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::propagate::exp_rotation;
    use proptest::prelude::*;

    #[test]
    fn perpendicular_rate_recovered_f64_f32() {
        let cfg = GyrolessConfig::new(0.5_f64, 1e-9, 1.0, 5.0).unwrap();
        let mut s = GyrolessState::default();
        let b_i = Vector3::new(0.0, 3e-5, 0.0);
        let w = Vector3::new(0.4, 0.0, -0.2); // ⊥ B: fully observable, 0.22 rad per sample
        let mut q = nalgebra::UnitQuaternion::identity();
        let cfg32 = GyrolessConfig::new(0.5_f32, 1e-9, 1.0, 5.0).unwrap();
        let mut s32 = GyrolessState::default();
        let mut out = step(&cfg, &mut s, &b_i);
        assert_eq!(out.status, GyrolessStatus::FirstSample);
        step(&cfg32, &mut s32, &b_i.cast());
        for _ in 0..3 {
            q *= exp_rotation(&(w * 0.5));
            out = step(&cfg, &mut s, &(q.inverse() * b_i));
        }
        // Exact for a constant rate ⊥ B at any angle per sample below π: rounding only.
        assert!(
            (out.omega_perp_b - w).norm() < 1e-12,
            "{:?}",
            out.omega_perp_b
        );
        let mut q32 = nalgebra::UnitQuaternion::<f32>::identity();
        let mut o32 = out;
        for _ in 0..3 {
            q32 *= exp_rotation(&(w.cast::<f32>() * 0.5));
            let r = step(&cfg32, &mut s32, &(q32.inverse() * b_i.cast::<f32>()));
            o32.omega_perp_b = r.omega_perp_b.cast();
        }
        // f32: atan2 of a 0.2 rad angle to ~1e-7, /dt: 1e-6 rad/s.
        assert!((o32.omega_perp_b - w).norm() < 1e-5);
    }

    #[test]
    fn spin_about_field_is_unobservable() {
        let cfg = GyrolessConfig::new(0.1_f64, 1e-9, 1.0, 5.0).unwrap();
        let mut s = GyrolessState::default();
        let b = Vector3::new(1e-5, 2e-5, -1e-5);
        step(&cfg, &mut s, &b);
        let q = exp_rotation(&(b.normalize() * 0.05)); // 0.5 rad/s about B
        let out = step(&cfg, &mut s, &(q.inverse() * b));
        assert_eq!(out.status, GyrolessStatus::Ok);
        assert!(out.omega_perp_b.norm() < 1e-12);
    }

    #[test]
    fn degenerate_first_and_invalid_samples() {
        let cfg = GyrolessConfig::new(0.1_f32, 1e-7, 0.5, 1.0).unwrap();
        let mut s = GyrolessState::default();
        assert_eq!(
            step(&cfg, &mut s, &Vector3::new(0.0, 0.0, 1e-8)).status,
            GyrolessStatus::InvalidField
        );
        assert_eq!(
            step(&cfg, &mut s, &Vector3::new(f32::NAN, 0.0, 1e-5)).status,
            GyrolessStatus::InvalidField
        );
        assert_eq!(
            step(&cfg, &mut s, &Vector3::new(0.0, 0.0, 1e-5)).status,
            GyrolessStatus::FirstSample
        );
        // An invalid sample forgets the previous one: the next valid one is a first sample again.
        step(&cfg, &mut s, &Vector3::zeros());
        assert_eq!(
            step(&cfg, &mut s, &Vector3::new(0.0, 0.0, 1e-5)).status,
            GyrolessStatus::FirstSample
        );
    }

    #[test]
    fn degenerate_fast_tumble_saturates() {
        let cfg = GyrolessConfig::new(1.0_f64, 1e-9, 1.0, 0.5).unwrap();
        let mut s = GyrolessState::default();
        step(&cfg, &mut s, &Vector3::x());
        let out = step(&cfg, &mut s, &Vector3::y()); // 90° in 1 s: 1.57 rad/s > 0.5
        assert_eq!(out.status, GyrolessStatus::Saturated);
        assert!((out.omega_perp_b.norm() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn smoothing_is_first_order() {
        let cfg = GyrolessConfig::new(1.0_f64, 1e-9, 0.25, 5.0).unwrap();
        let mut s = GyrolessState::default();
        step(&cfg, &mut s, &Vector3::x());
        let out = step(
            &cfg,
            &mut s,
            &(exp_rotation(&Vector3::new(0.0, 0.0, -0.1)) * Vector3::x()),
        );
        // One step of k = 0.25 towards 0.1 rad/s about z.
        assert!((out.omega_perp_b - Vector3::new(0.0, 0.0, 0.025)).norm() < 1e-12);
    }

    proptest! {
        #[test]
        fn garbage_bits_finite(bits in prop::array::uniform9(any::<u32>())) {
            let f = |i: usize| f32::from_bits(bits[i]);
            let cfg = GyrolessConfig::new(0.1_f32, 1e-7, 0.5, 2.0).unwrap();
            let mut s = GyrolessState::default();
            for k in 0..3 {
                let out = step(&cfg, &mut s, &Vector3::new(f(3 * k), f(3 * k + 1), f(3 * k + 2)));
                prop_assert!(all_finite(&out.omega_perp_b));
                prop_assert!(out.omega_perp_b.norm() <= 2.0 * (1.0 + 1e-6));
            }
        }
    }
}
