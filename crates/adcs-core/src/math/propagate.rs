//! Fixed-step attitude propagation.
//!
//! * [`propagate`]: exact integration of `q̇ = ½ q ⊗ (0, ω_b)` (seed A eq. (5)) for a body rate constant over
//!   the step: `q(t+dt) = q(t) ⊗ exp(½ ω_b dt)`.
//! * [`propagate_rotating_frame`]: the seed B form with the reference frame rotating, `2Q̇ = Q∘ω − ω_E k∘Q`
//!   (seed B eq. (2), DIGEST C.3, eq. (C-1)). Left and right multiplications commute, so for constant `ω`
//!   and frame rate the exact solution is `Q(t+dt) = exp(−½ ω_f dt) ⊗ Q(t) ⊗ exp(½ ω_b dt)`.
//!
//! Renormalization policy: each step renormalizes its result (one square root). The exponential map itself
//! is unit to rounding, so the renormalization only removes the O(ε) drift of repeated products; it never
//! hides an integration error. A non-finite rate or step leaves the attitude unchanged and returns `false`.

use crate::Real;
use crate::math::quat::normalize;
use crate::math::vector::all_finite;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Exponential map of a rotation vector `θ` (rad): `(cos ½|θ|, sin(½|θ|)·θ/|θ|)`. Exact; uses the Taylor
/// series of `sin(x)/x` below `|θ| = 1e-2` rad so that no division by a small norm occurs.
///
/// ```
/// use adcs_core::math::propagate::exp_rotation;
/// use nalgebra::Vector3;
/// let q = exp_rotation(&Vector3::new(0.0, 0.0, core::f64::consts::PI));
/// assert!(q.w.abs() < 1e-15 && (q.k - 1.0).abs() < 1e-15);
/// ```
#[inline]
pub fn exp_rotation<T: Real>(theta: &Vector3<T>) -> UnitQuaternion<T> {
    let angle2 = crate::math::lin3::norm_sq(theta);
    let half = T::lit(0.5);
    let (c, s_over_angle) = if angle2 < T::lit(1e-4) {
        // x = |θ|/2; cos x = 1 − x²/2 + x⁴/24; sin(x)/|θ| = ½(1 − x²/6 + x⁴/120); error < 1e-13 (f64).
        let x2 = angle2 * T::lit(0.25);
        (
            T::one() - x2 * half + x2 * x2 / T::lit(24.0),
            half * (T::one() - x2 / T::lit(6.0) + x2 * x2 / T::lit(120.0)),
        )
    } else {
        let a = angle2.sqrt_hw();
        let (s, c) = (a * half).sin_cos_fast();
        (c, s / a)
    };
    let q = Quaternion::from_parts(c, crate::math::lin3::scale(theta, s_over_angle));
    normalize(q).unwrap_or_else(UnitQuaternion::identity)
}

/// Propagates `q_ib` over `dt_s` with constant body rate `omega_ib_b` (rad/s). Returns `false` (and leaves
/// `q` unchanged) when the rate or step is non-finite.
///
/// ```
/// use adcs_core::math::propagate::propagate;
/// use nalgebra::{UnitQuaternion, Vector3};
/// let mut q = UnitQuaternion::<f64>::identity();
/// for _ in 0..10 { propagate(&mut q, &Vector3::new(0.0, 0.0, 0.1), 1.0); }
/// assert!((q.angle() - 1.0).abs() < 1e-12);
/// ```
#[inline]
pub fn propagate<T: Real>(q: &mut UnitQuaternion<T>, omega_b: &Vector3<T>, dt_s: T) -> bool {
    if !all_finite(omega_b) || !dt_s.is_finite() {
        return false;
    }
    let next = q.into_inner() * exp_rotation(&(omega_b * dt_s)).into_inner();
    match normalize(next) {
        Some(n) => {
            *q = n;
            true
        }
        None => false,
    }
}

/// Propagates `q_fb` (body relative to a frame `f` that rotates at `omega_f_f`, in `f` components) over
/// `dt_s` with constant absolute body rate `omega_b` (seed B eq. (2) with `omega_f_f = (0, 0, ω_E)` for the
/// Greenwich frame). Returns `false` and leaves `q` unchanged for non-finite input.
///
/// ```
/// use adcs_core::math::propagate::propagate_rotating_frame;
/// use nalgebra::{UnitQuaternion, Vector3};
/// // A body inertially fixed, seen from a frame spinning at 0.1 rad/s about z, turns at −0.1 rad/s.
/// let mut q = UnitQuaternion::<f64>::identity();
/// propagate_rotating_frame(&mut q, &Vector3::zeros(), &Vector3::new(0.0, 0.0, 0.1), 2.0);
/// assert!((q.scaled_axis() - Vector3::new(0.0, 0.0, -0.2)).norm() < 1e-14);
/// ```
#[inline]
pub fn propagate_rotating_frame<T: Real>(
    q: &mut UnitQuaternion<T>,
    omega_b: &Vector3<T>,
    omega_f_f: &Vector3<T>,
    dt_s: T,
) -> bool {
    if !all_finite(omega_b) || !all_finite(omega_f_f) || !dt_s.is_finite() {
        return false;
    }
    let left = exp_rotation(&(omega_f_f * (-dt_s)));
    let right = exp_rotation(&(omega_b * dt_s));
    match normalize(left.into_inner() * q.into_inner() * right.into_inner()) {
        Some(n) => {
            *q = n;
            true
        }
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::{from_wxyz, qdot};
    use proptest::prelude::*;

    /// Seed B eq. (2) kinematic rows as printed, for comparison with the closed form.
    fn seed_b_rhs(q: &Quaternion<f64>, w: &Vector3<f64>, we: f64) -> Quaternion<f64> {
        let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
        Quaternion::new(
            0.5 * (-q1 * w.x - q2 * w.y - q3 * (w.z - we)),
            0.5 * (q0 * w.x + q2 * (w.z + we) - q3 * w.y),
            0.5 * (q0 * w.y + q3 * w.x - q1 * (w.z + we)),
            0.5 * (q0 * (w.z - we) + q1 * w.y - q2 * w.x),
        )
    }

    fn rk4(
        q: Quaternion<f64>,
        f: impl Fn(&Quaternion<f64>) -> Quaternion<f64>,
        dt: f64,
    ) -> Quaternion<f64> {
        let k1 = f(&q);
        let k2 = f(&(q + k1 * (dt / 2.0)));
        let k3 = f(&(q + k2 * (dt / 2.0)));
        let k4 = f(&(q + k3 * dt));
        q + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
    }

    #[test]
    fn matches_fine_rk4_of_seed_a_kinematics() {
        let w = Vector3::new(0.3, -0.7, 1.1);
        let q0 = from_wxyz(0.557, 0.663, 0.470, -0.171).unwrap();
        let mut q = q0;
        assert!(propagate(&mut q, &w, 0.5));
        let mut r = q0.into_inner();
        for _ in 0..5000 {
            r = rk4(r, |x| qdot(&UnitQuaternion::new_unchecked(*x), &w), 1e-4);
        }
        // RK4 at 1e-4 s has local error ~1e-20; the closed form is exact: agreement to rounding.
        assert!((q.into_inner() - r).norm() < 1e-12);
    }

    #[test]
    fn seed_b_form_matches_printed_equations() {
        let we = 7.292115e-5 * 1000.0; // exaggerated so the Earth term is visible over the step
        let w = Vector3::new(0.01, 0.02, -0.03);
        let q0 = from_wxyz(0.3, -0.4, 0.5, 0.6).unwrap();
        let mut q = q0;
        assert!(propagate_rotating_frame(
            &mut q,
            &w,
            &Vector3::new(0.0, 0.0, we),
            10.0
        ));
        let mut r = q0.into_inner();
        for _ in 0..10000 {
            r = rk4(r, |x| seed_b_rhs(x, &w, we), 1e-3);
        }
        assert!((q.into_inner() - r).norm() < 1e-11);
    }

    #[test]
    fn small_angle_branch_is_continuous() {
        let t1 = Vector3::new(0.0099999, 0.0, 0.0);
        let t2 = Vector3::new(0.0100001, 0.0, 0.0);
        let (a, b) = (exp_rotation(&t1), exp_rotation(&t2));
        assert!((a.i - (0.0099999_f64 / 2.0).sin()).abs() < 1e-15);
        assert!((b.i - (0.0100001_f64 / 2.0).sin()).abs() < 1e-15);
        assert_eq!(
            exp_rotation(&Vector3::<f32>::zeros()),
            UnitQuaternion::identity()
        );
    }

    #[test]
    fn non_finite_input_leaves_attitude() {
        let mut q = from_wxyz(0.5_f32, 0.5, 0.5, 0.5).unwrap();
        let before = q;
        assert!(!propagate(&mut q, &Vector3::new(f32::NAN, 0.0, 0.0), 0.1));
        assert!(!propagate(&mut q, &Vector3::zeros(), f32::INFINITY));
        assert!(!propagate_rotating_frame(
            &mut q,
            &Vector3::zeros(),
            &Vector3::new(0.0, f32::NAN, 0.0),
            0.1
        ));
        assert_eq!(q, before);
    }

    proptest! {
        #[test]
        fn unit_norm_kept_f32(w in prop::array::uniform3(-10.0..10.0f32), dt in 0.0..1.0f32) {
            let mut q = UnitQuaternion::<f32>::identity();
            for _ in 0..1000 {
                propagate(&mut q, &Vector3::from(w), dt);
            }
            prop_assert!((q.norm() - 1.0).abs() < 1e-6);
        }

        #[test]
        fn f32_close_to_f64(w in prop::array::uniform3(-1.0..1.0f64), dt in 0.0..0.2f64) {
            let (mut q64, mut q32) = (UnitQuaternion::<f64>::identity(), UnitQuaternion::<f32>::identity());
            let w32 = Vector3::from(w).cast::<f32>();
            for _ in 0..100 {
                propagate(&mut q64, &Vector3::from(w), dt);
                propagate(&mut q32, &w32, dt as f32);
            }
            // 100 steps of f32 rounding (~1e-7 each) stay below 1e-4 rad; about 2e-5 is typical.
            prop_assert!(crate::math::quat::phi(&q64, &q32.cast::<f64>()) < 1e-4);
        }
    }
}
