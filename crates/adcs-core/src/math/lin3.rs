//! Straight-line 3-vector, 3×3-matrix and quaternion-rotation kernels for the flight hot paths.
//!
//! nalgebra's operators (`a + b`, `m * v`, `dot`, `component_mul`, `UnitQuaternion * v`) are written as
//! generic element loops. At the flight image's `opt-level = "s"` the compiler keeps those loops, and each
//! element goes through the stack: the firmware probe measured about 8 instructions per element instead of
//! one FPU instruction (see `docs/embedded-budget.md`). These functions spell every component out, so the
//! Cortex-M4F sees straight-line `vmul`/`vfma` code; they are `#[inline(always)]` so that the f32 and f64
//! instantiations cost nothing beyond their arithmetic.
//!
//! Results are bit-for-bit the same formulas a reader would write by hand; they are **not** guaranteed to
//! equal nalgebra's to the last bit (summation order may differ), which the tests below bound.
//!
//! Matrix fields follow nalgebra's `mRC` naming (row R, column C); storage is nalgebra's, column-major.
//!
//! ```
//! use adcs_core::math::lin3;
//! use nalgebra::{Matrix3, Vector3};
//! let j = Matrix3::new(1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0);
//! let w = Vector3::new(1.0, 1.0, 1.0);
//! assert_eq!(lin3::mat_vec(&j, &w), Vector3::new(1.0, 2.0, 3.0));
//! assert_eq!(lin3::cross(&w, &lin3::mat_vec(&j, &w)), Vector3::new(1.0, -2.0, 1.0));
//! ```

use crate::Real;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// `a + b`.
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(adcs_core::math::lin3::add(&Vector3::new(1.0, 2.0, 3.0), &Vector3::new(1.0, 1.0, 1.0)),
///            Vector3::new(2.0, 3.0, 4.0));
/// ```
#[inline(always)]
pub fn add<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(a.x + b.x, a.y + b.y, a.z + b.z)
}

/// `a - b`.
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(adcs_core::math::lin3::sub(&Vector3::new(1.0, 2.0, 3.0), &Vector3::new(1.0, 1.0, 1.0)),
///            Vector3::new(0.0, 1.0, 2.0));
/// ```
#[inline(always)]
pub fn sub<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(a.x - b.x, a.y - b.y, a.z - b.z)
}

/// `s·a`.
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(adcs_core::math::lin3::scale(&Vector3::new(1.0, 2.0, 3.0), 2.0), Vector3::new(2.0, 4.0, 6.0));
/// ```
#[inline(always)]
pub fn scale<T: Real>(a: &Vector3<T>, s: T) -> Vector3<T> {
    Vector3::new(a.x * s, a.y * s, a.z * s)
}

/// `a + s·b` (the BLAS axpy).
///
/// ```
/// use nalgebra::Vector3;
/// let r = adcs_core::math::lin3::axpy(&Vector3::new(1.0, 1.0, 1.0), 2.0, &Vector3::new(1.0, 2.0, 3.0));
/// assert_eq!(r, Vector3::new(3.0, 5.0, 7.0));
/// ```
#[inline(always)]
pub fn axpy<T: Real>(a: &Vector3<T>, s: T, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(a.x + s * b.x, a.y + s * b.y, a.z + s * b.z)
}

/// Component-wise product `a ∘ b` (diagonal gains).
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(adcs_core::math::lin3::cmul(&Vector3::new(1.0, 2.0, 3.0), &Vector3::new(2.0, 2.0, 2.0)),
///            Vector3::new(2.0, 4.0, 6.0));
/// ```
#[inline(always)]
pub fn cmul<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(a.x * b.x, a.y * b.y, a.z * b.z)
}

/// Dot product `a·b`.
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(adcs_core::math::lin3::dot(&Vector3::new(1.0, 2.0, 3.0), &Vector3::new(4.0, 5.0, 6.0)), 32.0);
/// ```
#[inline(always)]
pub fn dot<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> T {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// Squared norm `|a|²`.
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(adcs_core::math::lin3::norm_sq(&Vector3::new(1.0, 2.0, 2.0)), 9.0);
/// ```
#[inline(always)]
pub fn norm_sq<T: Real>(a: &Vector3<T>) -> T {
    dot(a, a)
}

/// Cross product `a × b`.
///
/// ```
/// use nalgebra::Vector3;
/// assert_eq!(adcs_core::math::lin3::cross(&Vector3::<f64>::x(), &Vector3::y()), Vector3::z());
/// ```
#[inline(always)]
pub fn cross<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// Matrix–vector product `M·v`.
///
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
/// assert_eq!(adcs_core::math::lin3::mat_vec(&m, &Vector3::x()), Vector3::new(1.0, 4.0, 7.0));
/// ```
#[inline(always)]
pub fn mat_vec<T: Real>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        m.m11 * v.x + m.m12 * v.y + m.m13 * v.z,
        m.m21 * v.x + m.m22 * v.y + m.m23 * v.z,
        m.m31 * v.x + m.m32 * v.y + m.m33 * v.z,
    )
}

/// Transposed matrix–vector product `Mᵀ·v`.
///
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
/// assert_eq!(adcs_core::math::lin3::mat_tr_vec(&m, &Vector3::x()), Vector3::new(1.0, 2.0, 3.0));
/// ```
#[inline(always)]
pub fn mat_tr_vec<T: Real>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        m.m11 * v.x + m.m21 * v.y + m.m31 * v.z,
        m.m12 * v.x + m.m22 * v.y + m.m32 * v.z,
        m.m13 * v.x + m.m23 * v.y + m.m33 * v.z,
    )
}

/// Matrix product `A·B`.
///
/// ```
/// use nalgebra::Matrix3;
/// let a = Matrix3::new(1.0, 2.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
/// assert_eq!(adcs_core::math::lin3::mat_mul(&a, &Matrix3::identity()), a);
/// ```
#[inline(always)]
pub fn mat_mul<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    let c1 = mat_vec(a, &Vector3::new(b.m11, b.m21, b.m31));
    let c2 = mat_vec(a, &Vector3::new(b.m12, b.m22, b.m32));
    let c3 = mat_vec(a, &Vector3::new(b.m13, b.m23, b.m33));
    Matrix3::new(c1.x, c2.x, c3.x, c1.y, c2.y, c3.y, c1.z, c2.z, c3.z)
}

/// Transpose `Mᵀ`.
///
/// ```
/// use nalgebra::Matrix3;
/// let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
/// assert_eq!(adcs_core::math::lin3::transpose(&m), m.transpose());
/// ```
#[inline(always)]
pub fn transpose<T: Real>(m: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::new(
        m.m11, m.m21, m.m31, m.m12, m.m22, m.m32, m.m13, m.m23, m.m33,
    )
}

/// Outer product `a·bᵀ`.
///
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// let o = adcs_core::math::lin3::outer(&Vector3::x(), &Vector3::y());
/// assert_eq!(o, Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0));
/// ```
#[inline(always)]
pub fn outer<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Matrix3<T> {
    Matrix3::new(
        a.x * b.x,
        a.x * b.y,
        a.x * b.z,
        a.y * b.x,
        a.y * b.y,
        a.y * b.z,
        a.z * b.x,
        a.z * b.y,
        a.z * b.z,
    )
}

/// Skew-symmetric cross-product matrix `[v×]`, so that `[v×]·w = v × w`.
///
/// ```
/// use nalgebra::Vector3;
/// use adcs_core::math::lin3::{skew, mat_vec, cross};
/// let (v, w) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 2.0));
/// assert_eq!(mat_vec(&skew(&v), &w), cross(&v, &w));
/// ```
#[inline(always)]
pub fn skew<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -v.z, v.y, v.z, z, -v.x, -v.y, v.x, z)
}

/// Element-wise `A + B`.
///
/// ```
/// use nalgebra::Matrix3;
/// let i = Matrix3::<f64>::identity();
/// assert_eq!(adcs_core::math::lin3::mat_add(&i, &i), i * 2.0);
/// ```
#[inline(always)]
pub fn mat_add<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::new(
        a.m11 + b.m11,
        a.m12 + b.m12,
        a.m13 + b.m13,
        a.m21 + b.m21,
        a.m22 + b.m22,
        a.m23 + b.m23,
        a.m31 + b.m31,
        a.m32 + b.m32,
        a.m33 + b.m33,
    )
}

/// Element-wise `s·M`.
///
/// ```
/// use nalgebra::Matrix3;
/// let i = Matrix3::<f64>::identity();
/// assert_eq!(adcs_core::math::lin3::mat_scale(&i, 3.0), i * 3.0);
/// ```
#[inline(always)]
pub fn mat_scale<T: Real>(m: &Matrix3<T>, s: T) -> Matrix3<T> {
    Matrix3::new(
        m.m11 * s,
        m.m12 * s,
        m.m13 * s,
        m.m21 * s,
        m.m22 * s,
        m.m23 * s,
        m.m31 * s,
        m.m32 * s,
        m.m33 * s,
    )
}

/// Rotates `v` by the unit quaternion `q`: `q ⊗ v ⊗ q*` (the same as nalgebra's `q * v`), through
/// `v + 2w(u×v) + 2u×(u×v)` with `u` the vector part.
///
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::FRAC_PI_2);
/// let r = adcs_core::math::lin3::rotate(&q, &Vector3::x());
/// assert!((r - Vector3::y()).norm() < 1e-15);
/// ```
#[inline(always)]
pub fn rotate<T: Real>(q: &UnitQuaternion<T>, v: &Vector3<T>) -> Vector3<T> {
    let c = &q.as_ref().coords; // [x, y, z, w]
    let u = Vector3::new(c.x, c.y, c.z);
    let two = T::one() + T::one();
    let t = scale(&cross(&u, v), two);
    add(&axpy(v, c.w, &t), &cross(&u, &t))
}

/// Rotates `v` by the inverse of `q`: `q* ⊗ v ⊗ q` (nalgebra's `q.inverse_transform_vector(v)`).
///
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::FRAC_PI_2);
/// let r = adcs_core::math::lin3::rotate_inv(&q, &Vector3::y());
/// assert!((r - Vector3::x()).norm() < 1e-15);
/// ```
#[inline(always)]
pub fn rotate_inv<T: Real>(q: &UnitQuaternion<T>, v: &Vector3<T>) -> Vector3<T> {
    let c = &q.as_ref().coords;
    let u = Vector3::new(-c.x, -c.y, -c.z);
    let two = T::one() + T::one();
    let t = scale(&cross(&u, v), two);
    add(&axpy(v, c.w, &t), &cross(&u, &t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v3() -> impl Strategy<Value = Vector3<f64>> {
        (-10.0..10.0_f64, -10.0..10.0_f64, -10.0..10.0_f64)
            .prop_map(|(a, b, c)| Vector3::new(a, b, c))
    }
    fn m3() -> impl Strategy<Value = Matrix3<f64>> {
        (v3(), v3(), v3()).prop_map(|(a, b, c)| Matrix3::from_columns(&[a, b, c]))
    }

    // Tolerance: every kernel is a sum of at most three products of numbers below 100, so the two
    // summation orders differ by a few ulps of 300: 1e-12 is far above that and far below any real error.
    proptest! {
        #[test]
        fn kernels_equal_nalgebra(a in v3(), b in v3(), m in m3(), n in m3(), s in -5.0..5.0_f64,
                                  ax in v3(), ang in -4.0..4.0_f64) {
            let tol = 1e-12;
            prop_assert!((add(&a, &b) - (a + b)).norm() < tol);
            prop_assert!((sub(&a, &b) - (a - b)).norm() < tol);
            prop_assert!((scale(&a, s) - a * s).norm() < tol);
            prop_assert!((axpy(&a, s, &b) - (a + b * s)).norm() < tol);
            prop_assert!((cmul(&a, &b) - a.component_mul(&b)).norm() < tol);
            prop_assert!((dot(&a, &b) - a.dot(&b)).abs() < tol);
            prop_assert!((norm_sq(&a) - a.norm_squared()).abs() < tol);
            prop_assert!((cross(&a, &b) - a.cross(&b)).norm() < tol);
            prop_assert!((mat_vec(&m, &a) - m * a).norm() < tol);
            prop_assert!((mat_tr_vec(&m, &a) - m.transpose() * a).norm() < tol);
            prop_assert!((mat_mul(&m, &n) - m * n).norm() < 1e-11);
            prop_assert!((transpose(&m) - m.transpose()).norm() == 0.0);
            prop_assert!((outer(&a, &b) - a * b.transpose()).norm() < tol);
            prop_assert!((skew(&a) * b - a.cross(&b)).norm() < tol);
            prop_assert!((mat_add(&m, &n) - (m + n)).norm() < tol);
            prop_assert!((mat_scale(&m, s) - m * s).norm() < tol);
            if let Some(axis) = nalgebra::Unit::try_new(ax, 1e-3) {
                let q = UnitQuaternion::from_axis_angle(&axis, ang);
                prop_assert!((rotate(&q, &a) - q * a).norm() < 1e-12);
                prop_assert!((rotate_inv(&q, &a) - q.inverse_transform_vector(&a)).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn mat_field_names_are_row_column() {
        // nalgebra's mRC fields: row R, column C (storage is column-major). A transposed reading would
        // swap m12 and m21 and break every kernel above.
        let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0_f32);
        assert_eq!((m.m12, m.m21, m.m13, m.m31), (2.0, 4.0, 3.0, 7.0));
    }
}
