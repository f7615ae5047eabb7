//! Quaternion helpers in the project convention (crate docs): Hamilton product, scalar first when written
//! out, `q_ab` maps frame-b components to frame a, kinematics `q̇ = ½ q ⊗ (0, ω_b)` (seed A eq. (5)).
//!
//! Also the reorientation error of seed A eqs. (11)–(12): `A_out = A(q)ᵀ A(q_p)` and
//! `Φ = arccos((tr A_out − 1)/2)`. NOTE: `arccos` of a trace loses all precision near 0 and can leave
//! [−1, 1] through rounding; here Φ is computed as `2·atan2(|vec e|, |e₀|)` of the error quaternion
//! (or `atan2(|vee(A−Aᵀ)|/2, (tr A − 1)/2)` for a matrix), exact to rounding over all of [0, π].

use crate::Real;
use crate::math::vector::all_finite;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Builds a unit quaternion from scalar-first components, normalizing; `None` if non-finite or of norm
/// below `1e-6` (not a rotation).
///
/// ```
/// use adcs_core::math::quat::from_wxyz;
/// let q = from_wxyz(2.0_f64, 0.0, 0.0, 0.0).unwrap();
/// assert_eq!(q.w, 1.0);
/// assert!(from_wxyz(0.0_f32, 0.0, 0.0, 0.0).is_none());
/// ```
#[inline]
pub fn from_wxyz<T: Real>(w: T, x: T, y: T, z: T) -> Option<UnitQuaternion<T>> {
    normalize(Quaternion::new(w, x, y, z))
}

/// Scalar-first components `[w, x, y, z]`.
///
/// ```
/// let q = nalgebra::UnitQuaternion::<f64>::identity();
/// assert_eq!(adcs_core::math::quat::to_wxyz(&q), [1.0, 0.0, 0.0, 0.0]);
/// ```
#[inline]
pub fn to_wxyz<T: Real>(q: &UnitQuaternion<T>) -> [T; 4] {
    [q.w, q.i, q.j, q.k]
}

/// Normalizes a quaternion with the hardware square root; `None` if non-finite or `‖q‖ < 1e-6`.
///
/// ```
/// use nalgebra::Quaternion;
/// let q = adcs_core::math::quat::normalize(Quaternion::new(0.0_f32, 0.0, 3.0, 4.0)).unwrap();
/// assert!((q.j - 0.6).abs() < 1e-7 && (q.k - 0.8).abs() < 1e-7);
/// ```
#[inline]
pub fn normalize<T: Real>(q: Quaternion<T>) -> Option<UnitQuaternion<T>> {
    let n2 = q.norm_squared();
    if !n2.is_finite() || n2 < T::lit(1e-12) {
        return None;
    }
    Some(UnitQuaternion::new_unchecked(q / n2.sqrt_hw()))
}

/// Rotation by `angle` (rad) about the x axis: `(cos ½θ, sin ½θ, 0, 0)` (DIGEST part 0, `q_X`).
///
/// ```
/// let q = adcs_core::math::quat::elementary_x(core::f64::consts::PI);
/// assert!(q.w.abs() < 1e-15 && (q.i - 1.0).abs() < 1e-15);
/// ```
#[inline]
pub fn elementary_x<T: Real>(angle: T) -> UnitQuaternion<T> {
    let (s, c) = (angle * T::lit(0.5)).sin_cos_fast();
    UnitQuaternion::new_unchecked(Quaternion::new(c, s, T::zero(), T::zero()))
}

/// Rotation by `angle` (rad) about the y axis.
///
/// ```
/// let q = adcs_core::math::quat::elementary_y(0.0_f32);
/// assert_eq!(q, nalgebra::UnitQuaternion::identity());
/// ```
#[inline]
pub fn elementary_y<T: Real>(angle: T) -> UnitQuaternion<T> {
    let (s, c) = (angle * T::lit(0.5)).sin_cos_fast();
    UnitQuaternion::new_unchecked(Quaternion::new(c, T::zero(), s, T::zero()))
}

/// Rotation by `angle` (rad) about the z axis.
///
/// ```
/// use nalgebra::Vector3;
/// let q = adcs_core::math::quat::elementary_z(core::f64::consts::FRAC_PI_2);
/// assert!((q * Vector3::x() - Vector3::y()).norm() < 1e-15);
/// ```
#[inline]
pub fn elementary_z<T: Real>(angle: T) -> UnitQuaternion<T> {
    let (s, c) = (angle * T::lit(0.5)).sin_cos_fast();
    UnitQuaternion::new_unchecked(Quaternion::new(c, T::zero(), T::zero(), s))
}

/// The same rotation with a non-negative scalar part (the shorter of the two equivalent quaternions).
///
/// ```
/// use nalgebra::{Quaternion, UnitQuaternion};
/// let q = UnitQuaternion::new_unchecked(Quaternion::new(-1.0_f64, 0.0, 0.0, 0.0));
/// assert_eq!(adcs_core::math::quat::shortest(&q).w, 1.0);
/// ```
#[inline]
pub fn shortest<T: Real>(q: &UnitQuaternion<T>) -> UnitQuaternion<T> {
    if q.w < T::zero() {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        *q
    }
}

/// Error quaternion `q_rb = q_ir* ⊗ q_ib` of the body relative to the reference, with the shortest-path
/// sign (`w ≥ 0`). Its vector part is `sin(Φ/2)·axis` in body components: for small errors, half the
/// rotation vector from the reference attitude to the body attitude.
///
/// ```
/// use adcs_core::math::quat::{elementary_x, error_quat};
/// let e = error_quat(&elementary_x(0.1_f64), &elementary_x(0.3));
/// assert!((e.i - (0.1_f64).sin()).abs() < 1e-15);
/// ```
#[inline]
pub fn error_quat<T: Real>(q_ref: &UnitQuaternion<T>, q: &UnitQuaternion<T>) -> UnitQuaternion<T> {
    shortest(&(q_ref.conjugate() * q))
}

/// Rotation angle of `q` in `[0, π]`, as `2·atan2(|vec q|, |q₀|)`: exact near 0 and near π.
///
/// ```
/// let q = adcs_core::math::quat::elementary_y(3.0_f64);
/// assert!((adcs_core::math::quat::angle(&q) - 3.0).abs() < 1e-15);
/// ```
#[inline]
pub fn angle<T: Real>(q: &UnitQuaternion<T>) -> T {
    let v = q.imag();
    T::lit(2.0) * v.norm_squared().sqrt_hw().atan2(q.w.abs())
}

/// Reorientation error Φ of seed A eqs. (11)–(12): the spatial angle between the required attitude
/// `q_required` and the achieved attitude `q_actual`, in `[0, π]`; symmetric in its arguments.
///
/// ```
/// use adcs_core::math::quat::{elementary_z, phi};
/// let p = phi(&elementary_z(0.2_f64), &elementary_z(-0.3));
/// assert!((p - 0.5).abs() < 1e-15);
/// ```
#[inline]
pub fn phi<T: Real>(q_required: &UnitQuaternion<T>, q_actual: &UnitQuaternion<T>) -> T {
    angle(&(q_required.conjugate() * q_actual))
}

/// Φ of seed A eq. (12) from the matrix `A_out` of eq. (11), robustly:
/// `atan2(|vee(A − Aᵀ)|/2, (tr A − 1)/2)`. NaN if `a_out` has a NaN.
///
/// ```
/// use adcs_core::math::{dcm, quat};
/// let a = dcm::from_quat(&quat::elementary_x(1.0_f64));
/// assert!((quat::phi_from_dcm(&a) - 1.0).abs() < 1e-15);
/// ```
#[inline]
pub fn phi_from_dcm<T: Real>(a_out: &Matrix3<T>) -> T {
    let s = Vector3::new(
        a_out.m32 - a_out.m23,
        a_out.m13 - a_out.m31,
        a_out.m21 - a_out.m12,
    );
    let sin_phi = s.norm_squared().sqrt_hw() * T::lit(0.5);
    let cos_phi = (a_out.trace() - T::one()) * T::lit(0.5);
    sin_phi.atan2(cos_phi)
}

/// Quaternion derivative `q̇ = ½ q ⊗ (0, ω_b)` (seed A eq. (5), DIGEST C.2).
///
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// let qd = adcs_core::math::quat::qdot(&UnitQuaternion::identity(), &Vector3::new(0.2_f64, 0.0, 0.0));
/// assert_eq!((qd.w, qd.i), (0.0, 0.1));
/// ```
#[inline]
pub fn qdot<T: Real>(q: &UnitQuaternion<T>, omega_b: &Vector3<T>) -> Quaternion<T> {
    q.into_inner() * Quaternion::from_imag(*omega_b) * T::lit(0.5)
}

/// Body rate from a quaternion and its derivative: `ω_b = 2 vec(q̃ ⊗ q̇)` (DIGEST C.2, unit `q`).
///
/// ```
/// use adcs_core::math::quat::{elementary_y, qdot, rate_from_qdot};
/// use nalgebra::Vector3;
/// let q = elementary_y(0.7_f64);
/// let w = Vector3::new(0.1, -0.2, 0.3);
/// assert!((rate_from_qdot(&q, &qdot(&q, &w)) - w).norm() < 1e-15);
/// ```
#[inline]
pub fn rate_from_qdot<T: Real>(q: &UnitQuaternion<T>, qdot: &Quaternion<T>) -> Vector3<T> {
    (q.conjugate().into_inner() * qdot).imag() * T::lit(2.0)
}

/// True when all four components are finite and the norm is within `1e-3` of one.
///
/// ```
/// use nalgebra::UnitQuaternion;
/// assert!(adcs_core::math::quat::is_valid(&UnitQuaternion::<f32>::identity()));
/// ```
#[inline]
pub fn is_valid<T: Real>(q: &UnitQuaternion<T>) -> bool {
    let n2 = q.norm_squared();
    q.w.is_finite() && all_finite(&q.imag()) && (n2 - T::one()).abs() < T::lit(2e-3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::dcm;
    use core::f64::consts::PI;
    use proptest::prelude::*;

    fn axis_angle(axis: Vector3<f64>, ang: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), ang)
    }

    #[test]
    fn hamilton_product_literal() {
        // (1,2,3,4) ⊗ (5,6,7,8) = (-60, 12, 30, 24), Hamilton, scalar first.
        let p = Quaternion::new(1.0, 2.0, 3.0, 4.0) * Quaternion::new(5.0, 6.0, 7.0, 8.0);
        assert_eq!([p.w, p.i, p.j, p.k], [-60.0, 12.0, 30.0, 24.0]);
    }

    #[test]
    fn rotation_maps_body_to_reference() {
        // Body x axis at +90° about z maps to reference y; seed B (B-u1): y = Q ∘ x ∘ Q⁻¹.
        let q = elementary_z(PI / 2.0);
        let x = q.into_inner() * Quaternion::from_imag(Vector3::x()) * q.conjugate().into_inner();
        assert!((x.imag() - Vector3::y()).norm() < 1e-15);
        assert!((q * Vector3::x() - Vector3::y()).norm() < 1e-15);
    }

    #[test]
    fn phi_near_0_90_180_within_1e_6() {
        let axis = Vector3::new(0.3, -0.5, 0.8);
        for truth in [
            0.0,
            1e-9,
            1e-7,
            1e-4,
            PI / 2.0,
            PI / 2.0 + 1e-8,
            PI - 1e-4,
            PI - 1e-7,
            PI,
        ] {
            let qa = axis_angle(Vector3::new(1.0, 2.0, 3.0), 0.4);
            let qb = qa * axis_angle(axis, truth);
            assert!((phi(&qa, &qb) - truth).abs() < 1e-12, "quat {truth}");
            let a_out = dcm::from_quat(&qb).transpose() * dcm::from_quat(&qa);
            assert!((phi_from_dcm(&a_out) - truth).abs() < 1e-9, "dcm {truth}");
        }
    }

    #[test]
    fn phi_f32_close_to_f64() {
        let qa = axis_angle(Vector3::new(1.0, 0.0, 1.0), 2.0);
        let qb = axis_angle(Vector3::new(0.0, 1.0, 1.0), -1.0);
        let p64 = phi(&qa, &qb);
        let p32 = phi(&qa.cast::<f32>(), &qb.cast::<f32>());
        assert!((p64 - p32 as f64).abs() < 1e-6);
    }

    #[test]
    fn error_quat_is_shortest_and_in_body_frame() {
        let q_ref = elementary_z(0.5_f64);
        let q = q_ref * elementary_x(-0.2);
        let e = error_quat(&q_ref, &q);
        assert!(e.w > 0.0);
        assert!((e.imag() - Vector3::new((-0.1_f64).sin(), 0.0, 0.0)).norm() < 1e-15);
        // The negated quaternion is the same rotation: the error is the same.
        let e2 = error_quat(&q_ref, &UnitQuaternion::new_unchecked(-q.into_inner()));
        assert!((e2.into_inner() - e.into_inner()).norm() < 1e-15);
    }

    #[test]
    fn normalize_rejects_degenerate() {
        assert!(normalize(Quaternion::new(f64::NAN, 0.0, 0.0, 1.0)).is_none());
        assert!(normalize(Quaternion::new(1e-7_f32, 0.0, 0.0, 0.0)).is_none());
        assert!(!is_valid(&UnitQuaternion::new_unchecked(Quaternion::new(
            2.0_f32, 0.0, 0.0, 0.0
        ))));
    }

    proptest! {
        #[test]
        fn phi_symmetric_and_bounded(a in prop::array::uniform4(-1.0..1.0f64),
                                     b in prop::array::uniform4(-1.0..1.0f64)) {
            if let (Some(qa), Some(qb)) = (from_wxyz(a[0], a[1], a[2], a[3]), from_wxyz(b[0], b[1], b[2], b[3])) {
                let p1 = phi(&qa, &qb);
                let p2 = phi(&qb, &qa);
                prop_assert!((p1 - p2).abs() < 1e-12);
                prop_assert!((0.0..=PI).contains(&p1));
                let a_out = dcm::from_quat(&qb).transpose() * dcm::from_quat(&qa);
                prop_assert!((phi_from_dcm(&a_out) - p1).abs() < 1e-7);
                let (qa32, qb32) = (qa.cast::<f32>(), qb.cast::<f32>());
                let p32 = phi(&qa32, &qb32);
                prop_assert!((0.0..=core::f32::consts::PI + 1e-6).contains(&p32));
                // f32 components carry ~6e-8 rounding each; the product and 2·atan2 keep Φ within a few
                // 1e-7 rad; 1e-5 leaves margin for the cast of the inputs themselves.
                prop_assert!((p32 as f64 - p1).abs() < 1e-5, "f32 {} f64 {}", p32, p1);
            }
        }

        #[test]
        fn rate_roundtrip(a in prop::array::uniform4(-1.0..1.0f32), w in prop::array::uniform3(-1.0..1.0f32)) {
            if let Some(q) = from_wxyz(a[0], a[1], a[2], a[3]) {
                let w = Vector3::from(w);
                prop_assert!((rate_from_qdot(&q, &qdot(&q, &w)) - w).norm() < 1e-5);
            }
        }
    }
}
