//! Direction cosine matrices ↔ quaternions.
//!
//! [`from_quat`] is the matrix `‖b_ij‖` of seed B (B-u2): the transition matrix from the body frame to the
//! reference frame, `y = b·x`, whose column `j` is body axis `j` in reference components. Seed A's `b`
//! (the trajectory → body matrix of (A-u0a), also `A(q)` of seed A eqs. (3) and (11)) is its transpose,
//! [`seed_a_b`]. [`to_quat`] inverts either with Shepperd's method (pick the largest of the trace and the
//! diagonal, so no division by a small number), exact for any rotation including 180°.

use crate::Real;
use crate::math::quat::{normalize, shortest};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};

/// Seed B (B-u2): `b_ij = cos(y_i, x_j)` from `q_ab` (body b → reference a), so `v_a = b·v_b`.
///
/// ```
/// use adcs_core::math::{dcm, quat};
/// let b = dcm::from_quat(&quat::elementary_z(core::f64::consts::FRAC_PI_2));
/// assert!((b.m21 - 1.0).abs() < 1e-15 && (b.m12 + 1.0).abs() < 1e-15);
/// ```
#[inline]
pub fn from_quat<T: Real>(q: &UnitQuaternion<T>) -> Matrix3<T> {
    let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
    let two = T::lit(2.0);
    Matrix3::new(
        q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3,
        two * (q1 * q2 - q0 * q3),
        two * (q1 * q3 + q0 * q2),
        two * (q2 * q1 + q0 * q3),
        q0 * q0 + q2 * q2 - q1 * q1 - q3 * q3,
        two * (q2 * q3 - q0 * q1),
        two * (q3 * q1 - q0 * q2),
        two * (q3 * q2 + q0 * q1),
        q0 * q0 + q3 * q3 - q1 * q1 - q2 * q2,
    )
}

/// Seed A's `b = Rᵀ` (A-u0a): reference (trajectory/orbital) → body. Its columns are the reference axes in
/// body components: velocity `(b11, b21, b31)`, normal, radial `(b13, b23, b33)`.
///
/// ```
/// use adcs_core::math::{dcm, quat};
/// let q = quat::elementary_x(0.3_f64);
/// assert_eq!(dcm::seed_a_b(&q), dcm::from_quat(&q).transpose());
/// ```
#[inline]
pub fn seed_a_b<T: Real>(q_ob: &UnitQuaternion<T>) -> Matrix3<T> {
    from_quat(q_ob).transpose()
}

/// Quaternion `q_ab` of a body → reference rotation matrix (Shepperd's method), with `w ≥ 0`. A matrix that
/// is only approximately orthonormal gives the nearest normalized quaternion of the chosen branch; `None`
/// for non-finite input.
///
/// ```
/// use adcs_core::math::{dcm, quat};
/// let q = quat::from_wxyz(0.557_f64, 0.663, 0.470, -0.171).unwrap();
/// let back = dcm::to_quat(&dcm::from_quat(&q)).unwrap();
/// assert!((back.into_inner() - q.into_inner()).norm() < 1e-15);
/// ```
pub fn to_quat<T: Real>(m: &Matrix3<T>) -> Option<UnitQuaternion<T>> {
    let tr = m.trace();
    let (one, quarter) = (T::one(), T::lit(0.25));
    let q = if tr >= m.m11 && tr >= m.m22 && tr >= m.m33 {
        let w = (one + tr).sqrt_hw() * T::lit(0.5);
        let k = quarter / w;
        Quaternion::new(
            w,
            (m.m32 - m.m23) * k,
            (m.m13 - m.m31) * k,
            (m.m21 - m.m12) * k,
        )
    } else if m.m11 >= m.m22 && m.m11 >= m.m33 {
        let x = (one + m.m11 - m.m22 - m.m33).sqrt_hw() * T::lit(0.5);
        let k = quarter / x;
        Quaternion::new(
            (m.m32 - m.m23) * k,
            x,
            (m.m12 + m.m21) * k,
            (m.m13 + m.m31) * k,
        )
    } else if m.m22 >= m.m33 {
        let y = (one - m.m11 + m.m22 - m.m33).sqrt_hw() * T::lit(0.5);
        let k = quarter / y;
        Quaternion::new(
            (m.m13 - m.m31) * k,
            (m.m12 + m.m21) * k,
            y,
            (m.m23 + m.m32) * k,
        )
    } else {
        let z = (one - m.m11 - m.m22 + m.m33).sqrt_hw() * T::lit(0.5);
        let k = quarter / z;
        Quaternion::new(
            (m.m21 - m.m12) * k,
            (m.m13 + m.m31) * k,
            (m.m23 + m.m32) * k,
            z,
        )
    };
    normalize(q).map(|u| shortest(&u))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::from_wxyz;
    use nalgebra::Vector3;
    use proptest::prelude::*;

    #[test]
    fn literal_matrix_of_10a() {
        // Seed A (10a) quaternion; b = Rᵀ first column is the velocity direction in body axes,
        // (cos α, sin α sin φ, sin α cos φ) with α = 60°, φ = 70° (DIGEST C.1).
        let q = from_wxyz(0.5567_f64, 0.6634, 0.4698, -0.1710).unwrap();
        let b = seed_a_b(&q);
        let (a, f) = (60f64.to_radians(), 70f64.to_radians());
        assert!((b.m11 - a.cos()).abs() < 1e-3);
        assert!((b.m21 - a.sin() * f.sin()).abs() < 1e-3);
        assert!((b.m31 - a.sin() * f.cos()).abs() < 1e-3);
    }

    #[test]
    fn matches_nalgebra_rotation() {
        let q = from_wxyz(0.3_f64, -0.4, 0.5, 0.6).unwrap();
        assert!((from_quat(&q) - q.to_rotation_matrix().into_inner()).norm() < 1e-15);
        let v = Vector3::new(1.0, 2.0, 3.0);
        assert!((from_quat(&q) * v - q * v).norm() < 1e-14);
    }

    #[test]
    fn every_shepperd_branch_including_180() {
        for (w, x, y, z) in [
            (1.0_f64, 0.0, 0.0, 0.0),
            (0.0, 1.0, 0.0, 0.0),
            (0.0, 0.0, 1.0, 0.0),
            (0.0, 0.0, 0.0, 1.0_f64),
            (0.1, 0.9, -0.3, 0.2),
            (0.05, 0.2, 0.95, -0.1),
            (0.02, -0.1, 0.3, 0.95),
        ] {
            let q = from_wxyz(w, x, y, z).unwrap();
            let back = to_quat(&from_quat(&q)).unwrap();
            let d = (back.into_inner() - q.into_inner())
                .norm()
                .min((back.into_inner() + q.into_inner()).norm());
            assert!(d < 1e-14, "{w} {x} {y} {z}");
        }
        assert!(to_quat(&Matrix3::from_element(f64::NAN)).is_none());
    }

    proptest! {
        #[test]
        fn roundtrip_f32_f64(a in prop::array::uniform4(-1.0..1.0f64)) {
            if let Some(q) = from_wxyz(a[0], a[1], a[2], a[3]) {
                let back = to_quat(&from_quat(&q)).unwrap();
                prop_assert!(crate::math::quat::phi(&q, &back) < 1e-7);
                let q32 = q.cast::<f32>();
                let back32 = to_quat(&from_quat(&q32)).unwrap();
                // f32: matrix entries carry ~1e-7 error, the extracted rotation ~1e-3 rad at worst
                // near-180° branches; typical 1e-6.
                prop_assert!(crate::math::quat::phi(&q32, &back32) < 1e-3);
            }
        }
    }
}
