//! Small vector helpers used by every law: finiteness checks, norms through the hardware square root,
//! guarded normalization and direction-preserving saturation.

use crate::Real;
use crate::math::lin3;
use nalgebra::Vector3;

/// True when all three components are finite.
///
/// ```
/// use adcs_core::math::vector::all_finite;
/// assert!(all_finite(&nalgebra::Vector3::new(1.0, 2.0, 3.0)));
/// assert!(!all_finite(&nalgebra::Vector3::new(1.0, f64::NAN, 3.0)));
/// ```
#[inline]
pub fn all_finite<T: Real>(v: &Vector3<T>) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// Euclidean norm via [`Real::sqrt_hw`].
///
/// ```
/// assert_eq!(adcs_core::math::vector::norm(&nalgebra::Vector3::new(3.0_f32, 4.0, 0.0)), 5.0);
/// ```
#[inline]
pub fn norm<T: Real>(v: &Vector3<T>) -> T {
    lin3::norm_sq(v).sqrt_hw()
}

/// Unit vector along `v`, or `None` when `v` is non-finite or shorter than `min_norm`.
///
/// ```
/// use adcs_core::math::vector::normalize;
/// use nalgebra::Vector3;
/// assert_eq!(normalize(&Vector3::new(0.0, 2.0, 0.0), 1e-9), Some(Vector3::new(0.0, 1.0, 0.0)));
/// assert_eq!(normalize(&Vector3::new(0.0, 0.0, 0.0), 1e-9), None);
/// ```
#[inline]
pub fn normalize<T: Real>(v: &Vector3<T>, min_norm: T) -> Option<Vector3<T>> {
    let n = norm(v);
    if n.is_finite() && n > min_norm && n > T::zero() {
        Some(Vector3::new(v.x / n, v.y / n, v.z / n))
    } else {
        None
    }
}

/// Scales `v` down (never up) so that every component satisfies `|v_k| <= limit_k`, keeping its
/// direction. Non-finite input gives zero. `limit` components must be `>= 0`.
///
/// ```
/// use adcs_core::math::vector::saturate_box;
/// use nalgebra::Vector3;
/// let v = saturate_box(&Vector3::new(2.0, 1.0, 0.0), &Vector3::new(1.0, 1.0, 1.0));
/// assert_eq!(v, Vector3::new(1.0, 0.5, 0.0));
/// ```
#[inline]
pub fn saturate_box<T: Real>(v: &Vector3<T>, limit: &Vector3<T>) -> Vector3<T> {
    if !all_finite(v) {
        return Vector3::zeros();
    }
    // Straight-line per axis (no loop, no NaN-aware min/max calls): the firmware probe measured the
    // looped form at ~180 instructions, this one at a few dozen.
    let mut scale = T::one();
    shrink(&mut scale, v.x, limit.x);
    shrink(&mut scale, v.y, limit.y);
    shrink(&mut scale, v.z, limit.z);
    // Per component: nalgebra's `v * scale` is an element loop at opt-level "s".
    lin3::scale(v, scale)
}

/// Lowers `scale` so that `|x|·scale <= limit`; a NaN or negative limit counts as 0.
#[inline(always)]
fn shrink<T: Real>(scale: &mut T, x: T, limit: T) {
    let l = if limit > T::zero() { limit } else { T::zero() };
    let ax = x.abs();
    if ax * *scale > l {
        // ax·scale > l ≥ 0 implies ax > 0: the division is safe; the ratio lies in [0, scale).
        *scale = l / ax;
    }
}

/// Scales `v` down so that `|v| <= limit`, keeping its direction; non-finite input gives zero.
///
/// ```
/// use adcs_core::math::vector::saturate_norm;
/// use nalgebra::Vector3;
/// let v = saturate_norm(&Vector3::new(3.0, 4.0, 0.0), 1.0);
/// assert!((v - Vector3::new(0.6, 0.8, 0.0)).norm() < 1e-15);
/// ```
#[inline]
pub fn saturate_norm<T: Real>(v: &Vector3<T>, limit: T) -> Vector3<T> {
    if !all_finite(v) {
        return Vector3::zeros();
    }
    let n = norm(v);
    // Plain compare instead of `max` (libm fmaxf on the M4F); a NaN limit counts as 0, as with `max`.
    let limit = if limit > T::zero() { limit } else { T::zero() };
    if n > limit {
        lin3::scale(v, limit / n)
    } else {
        *v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_keeps_direction_and_limits() {
        let lim = Vector3::new(0.2_f32, 0.2, 0.1);
        let v = saturate_box(&Vector3::new(1.0, -0.5, 0.4), &lim);
        assert!((v.x - 0.2).abs() < 1e-7 && (v.y + 0.1).abs() < 1e-7 && (v.z - 0.08).abs() < 1e-7);
        assert_eq!(
            saturate_box(&Vector3::new(f32::INFINITY, 0.0, 0.0), &lim),
            Vector3::zeros()
        );
        let inside = Vector3::new(0.1_f64, 0.0, -0.05);
        assert_eq!(saturate_box(&inside, &Vector3::new(0.2, 0.2, 0.1)), inside);
        assert_eq!(
            saturate_norm(&Vector3::new(f64::NAN, 0.0, 0.0), 1.0),
            Vector3::zeros()
        );
    }

    #[test]
    fn normalize_rejects_tiny_and_nan() {
        assert!(normalize(&Vector3::new(1e-12_f64, 0.0, 0.0), 1e-9).is_none());
        assert!(normalize(&Vector3::new(f32::NAN, 1.0, 0.0), 1e-9).is_none());
        assert!(normalize(&Vector3::new(f32::INFINITY, 1.0, 0.0), 1e-9).is_none());
    }
}
