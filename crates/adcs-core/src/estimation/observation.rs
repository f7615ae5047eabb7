//! Vector observations and the attitude-error convention shared by TRIAD, QUEST and the MEKF.
//!
//! A vector sensor measures a direction in the body frame, `b_b = A r_i + w` (seed A eq. (3), with
//! `A = R(q_ib)ᵀ` the inertial → body matrix and `r_i` the same direction from an onboard model). The noise
//! model is Shuster's QUEST measurement model: the measured unit vector is the true one rotated by a small
//! random angle with 1σ `sigma_rad` about each of the two axes perpendicular to it (the component along the
//! vector is unobservable).
//!
//! The attitude error is the body-frame rotation vector `δθ_b` with `q_true = q_est ⊗ exp(δθ_b)`, so
//! `A_est = R(δθ_b) A_true`; every covariance the estimators return is `E[δθ_b δθ_bᵀ]` (rad²).

use crate::Real;
use crate::math::lin3::{mat_scale, norm_sq, scale};
use crate::math::quat::error_quat;
use crate::math::vector::all_finite;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// One vector observation: a body-frame measurement, the matching reference direction and its accuracy.
///
/// ```
/// use adcs_core::estimation::observation::VectorObservation;
/// use nalgebra::Vector3;
/// let sun = VectorObservation { body_b: Vector3::new(0.0, 0.0, 2.0), reference_i: Vector3::x(), sigma_rad: 0.01_f32 };
/// assert!(sun.to_unit(1e-6).is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VectorObservation<T> {
    /// Measured direction in body axes; any length above the estimator's minimum (normalized inside).
    pub body_b: Vector3<T>,
    /// The same direction in inertial axes from the onboard model (normalized inside).
    pub reference_i: Vector3<T>,
    /// 1σ direction error per perpendicular axis (rad), in `[1e-7, π]` (outside: [`ObservationFault::BadSigma`]).
    pub sigma_rad: T,
}

/// Smallest accepted sigma (rad): keeps `1/σ²` and `σ²` representable in `f32`.
pub const MIN_SIGMA_RAD: f64 = 1e-7;

/// Why an observation was not usable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObservationFault {
    /// A component of either vector, or the sigma, is NaN or infinite.
    NonFinite,
    /// A vector is shorter than the minimum norm (zero vector).
    ZeroVector,
    /// The sigma is outside `[MIN_SIGMA_RAD, π]`.
    BadSigma,
}

/// A validated observation: unit vectors and a positive finite sigma.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitObservation<T> {
    /// Unit measurement, body axes.
    pub b: Vector3<T>,
    /// Unit reference, inertial axes.
    pub r: Vector3<T>,
    /// 1σ (rad).
    pub sigma_rad: T,
}

impl<T: Real> VectorObservation<T> {
    /// Validates and normalizes; `min_norm` is the shortest acceptable raw vector (either one).
    ///
    /// ```
    /// use adcs_core::estimation::observation::{ObservationFault, VectorObservation};
    /// use nalgebra::Vector3;
    /// let o = VectorObservation { body_b: Vector3::zeros(), reference_i: Vector3::x(), sigma_rad: 0.01_f64 };
    /// assert_eq!(o.to_unit(1e-9), Err(ObservationFault::ZeroVector));
    /// ```
    pub fn to_unit(&self, min_norm: T) -> Result<UnitObservation<T>, ObservationFault> {
        if !all_finite(&self.body_b)
            || !all_finite(&self.reference_i)
            || !self.sigma_rad.is_finite()
        {
            return Err(ObservationFault::NonFinite);
        }
        if self.sigma_rad < T::lit(MIN_SIGMA_RAD) || self.sigma_rad > T::pi() {
            return Err(ObservationFault::BadSigma);
        }
        match (
            normalize3(&self.body_b, min_norm),
            normalize3(&self.reference_i, min_norm),
        ) {
            (Some(b), Some(r)) => Ok(UnitObservation {
                b,
                r,
                sigma_rad: self.sigma_rad,
            }),
            _ => Err(ObservationFault::ZeroVector),
        }
    }
}

/// [`normalize`](crate::math::vector::normalize) with the same tests and the same per-component
/// division, written out.
///
/// NOTE: `math::vector::normalize` divides through nalgebra's `v / n`, which the firmware probe measured as
/// a loop through the stack (about 20 instructions more per call at opt-level "s"); every estimator
/// normalizes two vectors per observation.
#[inline(always)]
fn normalize3<T: Real>(v: &Vector3<T>, min_norm: T) -> Option<Vector3<T>> {
    let n = norm_sq(v).sqrt_hw();
    if n.is_finite() && n > min_norm && n > T::zero() {
        Some(Vector3::new(v.x / n, v.y / n, v.z / n))
    } else {
        None
    }
}

/// An attitude with the covariance of its body-frame error `δθ_b` (rad²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeSolution<T: Real> {
    /// Body → inertial attitude, `w ≥ 0`.
    pub q_ib: UnitQuaternion<T>,
    /// Predicted covariance of `δθ_b`, `q_true = q_ib ⊗ exp(δθ_b)`.
    pub cov_att_b: Matrix3<T>,
}

/// The body-frame error rotation vector `δθ_b` (rad) with `q_true = q_est ⊗ exp(δθ_b)`: the logarithm of
/// `q_est* ⊗ q_true` on the short way round, so `|δθ_b| ≤ π`.
///
/// ```
/// use adcs_core::estimation::observation::error_vector_b;
/// use adcs_core::math::quat::elementary_y;
/// let e = error_vector_b(&elementary_y(0.1_f64), &elementary_y(0.3));
/// assert!((e.y - 0.2).abs() < 1e-14 && e.x == 0.0);
/// ```
pub fn error_vector_b<T: Real>(
    q_est: &UnitQuaternion<T>,
    q_true: &UnitQuaternion<T>,
) -> Vector3<T> {
    let e = error_quat(q_est, q_true);
    let v = Vector3::new(e.i, e.j, e.k);
    let s = norm_sq(&v).sqrt_hw();
    if s < T::lit(1e-9) {
        return scale(&v, T::lit(2.0));
    }
    let angle = T::lit(2.0) * s.atan2(e.w);
    scale(&v, angle / s)
}

/// Inverse of a symmetric 3×3 matrix by its adjugate; `None` when `det ≤ tiny · (trace/3)³` (singular or
/// not positive definite enough to invert safely) or non-finite.
///
/// ```
/// use adcs_core::estimation::observation::inverse_sym3;
/// use nalgebra::Matrix3;
/// let m = Matrix3::new(2.0_f64, 0.5, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 4.0);
/// assert!((inverse_sym3(&m, 1e-12).unwrap() * m - Matrix3::identity()).norm() < 1e-14);
/// ```
pub fn inverse_sym3<T: Real>(m: &Matrix3<T>, tiny: T) -> Option<Matrix3<T>> {
    let (det, c11, c12, c13) = sym3_det(m, tiny)?;
    let c22 = m.m11 * m.m33 - m.m13 * m.m31;
    let c23 = m.m12 * m.m31 - m.m11 * m.m32;
    let c33 = m.m11 * m.m22 - m.m12 * m.m21;
    let inv = T::one() / det;
    // Symmetric input: the adjugate is symmetric, so c21 = c12 etc.
    Some(mat_scale(
        &Matrix3::new(c11, c12, c13, c12, c22, c23, c13, c23, c33),
        inv,
    ))
}

/// `true` when [`inverse_sym3`] with the same `tiny` would return `Some` (the determinant test alone).
pub(crate) fn sym3_invertible<T: Real>(m: &Matrix3<T>, tiny: T) -> bool {
    sym3_det(m, tiny).is_some()
}

/// The determinant test of [`inverse_sym3`]: `(det, c11, c12, c13)` (the first row of the adjugate) or `None`.
#[inline(always)]
fn sym3_det<T: Real>(m: &Matrix3<T>, tiny: T) -> Option<(T, T, T, T)> {
    let c11 = m.m22 * m.m33 - m.m23 * m.m32;
    let c12 = m.m23 * m.m31 - m.m21 * m.m33;
    let c13 = m.m21 * m.m32 - m.m22 * m.m31;
    let det = m.m11 * c11 + m.m12 * c12 + m.m13 * c13;
    let t = (m.m11 + m.m22 + m.m33) / T::lit(3.0);
    if !det.is_finite() || !t.is_finite() || t <= T::zero() || det <= tiny * t * t * t {
        return None;
    }
    Some((det, c11, c12, c13))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::propagate::exp_rotation;
    use crate::math::quat::from_wxyz;

    #[test]
    fn error_vector_round_trips_exp() {
        let q = from_wxyz(0.3_f64, -0.4, 0.5, 0.6).unwrap();
        let d = Vector3::new(0.01, -0.02, 0.03);
        let e = error_vector_b(&q, &(q * exp_rotation(&d)));
        // Exact log/exp pair: rounding only.
        assert!((e - d).norm() < 1e-14);
        let big = Vector3::new(0.0, 3.0, 0.0);
        assert!((error_vector_b(&q, &(q * exp_rotation(&big))) - big).norm() < 1e-12);
        let q32 = q.cast::<f32>();
        let e32 = error_vector_b(&q32, &(q32 * exp_rotation(&d.cast::<f32>())));
        // f32: the product rounds at 1e-7, the small error vector is recovered to ~1e-6 absolute.
        assert!((e32.cast::<f64>() - d).norm() < 2e-6);
    }

    #[test]
    fn faults() {
        let good = VectorObservation {
            body_b: Vector3::new(1.0_f64, 0.0, 0.0),
            reference_i: Vector3::y(),
            sigma_rad: 0.1,
        };
        assert!(good.to_unit(1e-9).is_ok());
        let mut o = good;
        o.body_b.y = f64::NAN;
        assert_eq!(o.to_unit(1e-9), Err(ObservationFault::NonFinite));
        let mut o = good;
        o.sigma_rad = 0.0;
        assert_eq!(o.to_unit(1e-9), Err(ObservationFault::BadSigma));
        let mut o = good;
        o.reference_i = Vector3::zeros();
        assert_eq!(o.to_unit(1e-9), Err(ObservationFault::ZeroVector));
    }

    #[test]
    fn singular_inverse_is_none() {
        let m = Matrix3::new(1.0_f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        assert!(inverse_sym3(&m, 1e-9).is_none());
        assert!(inverse_sym3(&Matrix3::from_element(f32::NAN), 1e-9).is_none());
    }
}
