//! Straight-line kernels on quaternions as 4-vectors (`nalgebra::Quaternion`), for the guidance hot paths.
//!
//! nalgebra's `Quaternion` `+`, `-`, `* scalar` and negation go through its generic element loops, which
//! the flight image's `opt-level = "s"` keeps, each element passing through the stack (the same cause as in
//! [`lin3`](crate::math::lin3), measured by the firmware probe). These functions spell out the four
//! components so that the Cortex-M4F sees straight-line FPU code; they are `#[inline(always)]`.
//!
//! Every kernel evaluates the same expression, in the same order, as the nalgebra operation it replaces, so
//! finite results are bit-for-bit nalgebra's (the tests below check equality, not a tolerance). The two
//! products with a pure quaternion ([`mul_imag`], [`conj_mul_vec`]) leave out the terms that multiply the
//! zero scalar part; that can change only the sign of a zero result, and `∞·0` terms (non-finite inputs,
//! which every caller rejects) are not formed.
//!
//! Components are named as in nalgebra: `w` scalar, `i, j, k` vector part (storage order `i, j, k, w`).
//!
//! ```
//! use adcs_core::math::quat4;
//! use nalgebra::Quaternion;
//! let (a, b) = (Quaternion::new(1.0, 2.0, 3.0, 4.0), Quaternion::new(5.0, 6.0, 7.0, 8.0));
//! assert_eq!(quat4::mul(&a, &b), a * b);
//! assert_eq!(quat4::axpy(&a, &b, 2.0), a + b * 2.0);
//! ```

use crate::Real;
use nalgebra::{Quaternion, Vector3};

/// `a + b`.
///
/// ```
/// use nalgebra::Quaternion;
/// let a = Quaternion::new(1.0, 2.0, 3.0, 4.0);
/// assert_eq!(adcs_core::math::quat4::add(&a, &a), Quaternion::new(2.0, 4.0, 6.0, 8.0));
/// ```
#[inline(always)]
pub fn add<T: Real>(a: &Quaternion<T>, b: &Quaternion<T>) -> Quaternion<T> {
    Quaternion::new(a.w + b.w, a.i + b.i, a.j + b.j, a.k + b.k)
}

/// `a − b`.
///
/// ```
/// use nalgebra::Quaternion;
/// let a = Quaternion::new(1.0, 2.0, 3.0, 4.0);
/// assert_eq!(adcs_core::math::quat4::sub(&a, &a), Quaternion::new(0.0, 0.0, 0.0, 0.0));
/// ```
#[inline(always)]
pub fn sub<T: Real>(a: &Quaternion<T>, b: &Quaternion<T>) -> Quaternion<T> {
    Quaternion::new(a.w - b.w, a.i - b.i, a.j - b.j, a.k - b.k)
}

/// `a·s` (nalgebra's `a * s`).
///
/// ```
/// use nalgebra::Quaternion;
/// let a = Quaternion::new(1.0, 2.0, 3.0, 4.0);
/// assert_eq!(adcs_core::math::quat4::scale(&a, 0.5), Quaternion::new(0.5, 1.0, 1.5, 2.0));
/// ```
#[inline(always)]
pub fn scale<T: Real>(a: &Quaternion<T>, s: T) -> Quaternion<T> {
    Quaternion::new(a.w * s, a.i * s, a.j * s, a.k * s)
}

/// `a + b·s` (nalgebra's `a + b * s`): one Horner step when `a` is a coefficient.
///
/// ```
/// use nalgebra::Quaternion;
/// let a = Quaternion::new(1.0, 2.0, 3.0, 4.0);
/// assert_eq!(adcs_core::math::quat4::axpy(&a, &a, -1.0), Quaternion::new(0.0, 0.0, 0.0, 0.0));
/// ```
#[inline(always)]
pub fn axpy<T: Real>(a: &Quaternion<T>, b: &Quaternion<T>, s: T) -> Quaternion<T> {
    Quaternion::new(a.w + b.w * s, a.i + b.i * s, a.j + b.j * s, a.k + b.k * s)
}

/// `−a`.
///
/// ```
/// use nalgebra::Quaternion;
/// let a = Quaternion::new(1.0, -2.0, 3.0, -4.0);
/// assert_eq!(adcs_core::math::quat4::neg(&a), -a);
/// ```
#[inline(always)]
pub fn neg<T: Real>(a: &Quaternion<T>) -> Quaternion<T> {
    Quaternion::new(-a.w, -a.i, -a.j, -a.k)
}

/// 4-vector dot product `a·b`, summed in nalgebra's order for 4-vectors: `(i·i' + k·k') + (j·j' + w·w')`.
///
/// ```
/// use nalgebra::Quaternion;
/// let (a, b) = (Quaternion::new(1.0, 2.0, 3.0, 4.0), Quaternion::new(5.0, 6.0, 7.0, 8.0));
/// assert_eq!(adcs_core::math::quat4::dot(&a, &b), 70.0);
/// ```
#[inline(always)]
pub fn dot<T: Real>(a: &Quaternion<T>, b: &Quaternion<T>) -> T {
    (a.i * b.i + a.k * b.k) + (a.j * b.j + a.w * b.w)
}

/// Hamilton product `a ⊗ b`, nalgebra's formula term by term.
///
/// ```
/// use nalgebra::Quaternion;
/// let p = adcs_core::math::quat4::mul(&Quaternion::new(1.0, 2.0, 3.0, 4.0), &Quaternion::new(5.0, 6.0, 7.0, 8.0));
/// assert_eq!([p.w, p.i, p.j, p.k], [-60.0, 12.0, 30.0, 24.0]);
/// ```
#[inline(always)]
pub fn mul<T: Real>(a: &Quaternion<T>, b: &Quaternion<T>) -> Quaternion<T> {
    Quaternion::new(
        a.w * b.w - a.i * b.i - a.j * b.j - a.k * b.k,
        a.w * b.i + a.i * b.w + a.j * b.k - a.k * b.j,
        a.w * b.j - a.i * b.k + a.j * b.w + a.k * b.i,
        a.w * b.k + a.i * b.j - a.j * b.i + a.k * b.w,
    )
}

/// `a ⊗ (0, v)`: the Hamilton product with a pure quaternion (nalgebra's `a * Quaternion::from_imag(v)`
/// without the terms in the zero scalar part).
///
/// ```
/// use nalgebra::{Quaternion, Vector3};
/// let a = Quaternion::new(0.5, -1.0, 2.0, 0.25);
/// let v = Vector3::new(0.1, 0.2, -0.3);
/// assert_eq!(adcs_core::math::quat4::mul_imag(&a, &v), a * Quaternion::from_imag(v));
/// ```
#[inline(always)]
pub fn mul_imag<T: Real>(a: &Quaternion<T>, v: &Vector3<T>) -> Quaternion<T> {
    Quaternion::new(
        -(a.i * v.x) - a.j * v.y - a.k * v.z,
        a.w * v.x + a.j * v.z - a.k * v.y,
        a.w * v.y - a.i * v.z + a.k * v.x,
        a.w * v.z + a.i * v.y - a.j * v.x,
    )
}

/// Vector part of `q* ⊗ p` (nalgebra's `(q.conjugate() * p).imag()`): with `p = q̇` and a unit `q` it is
/// half the body rate, DIGEST C.2.
///
/// ```
/// use nalgebra::Quaternion;
/// let (q, p) = (Quaternion::new(0.5, -0.5, 0.5, 0.5), Quaternion::new(0.1, 0.2, -0.3, 0.4));
/// assert_eq!(adcs_core::math::quat4::conj_mul_vec(&q, &p), (q.conjugate() * p).imag());
/// ```
#[inline(always)]
pub fn conj_mul_vec<T: Real>(q: &Quaternion<T>, p: &Quaternion<T>) -> Vector3<T> {
    Vector3::new(
        q.w * p.i - q.i * p.w - q.j * p.k + q.k * p.j,
        q.w * p.j + q.i * p.k - q.j * p.w - q.k * p.i,
        q.w * p.k - q.i * p.j + q.j * p.i - q.k * p.w,
    )
}

/// True when all four components are finite.
///
/// ```
/// use nalgebra::Quaternion;
/// assert!(adcs_core::math::quat4::all_finite(&Quaternion::new(1.0, 0.0, 0.0, 0.0)));
/// assert!(!adcs_core::math::quat4::all_finite(&Quaternion::new(1.0, f32::NAN, 0.0, 0.0)));
/// ```
#[inline(always)]
pub fn all_finite<T: Real>(q: &Quaternion<T>) -> bool {
    q.w.is_finite() && q.i.is_finite() && q.j.is_finite() && q.k.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn q4() -> impl Strategy<Value = Quaternion<f64>> {
        prop::array::uniform4(-10.0..10.0_f64).prop_map(|a| Quaternion::new(a[0], a[1], a[2], a[3]))
    }

    /// Floating-point equality of every component (`==`: a zero equals a zero of either sign, which is
    /// the only difference the pure-quaternion products may make by dropping `x·0` terms).
    fn same_q(a: &Quaternion<f64>, b: &Quaternion<f64>) -> bool {
        a.w == b.w && a.i == b.i && a.j == b.j && a.k == b.k
    }

    // Tolerance: none. Each kernel evaluates nalgebra's expression in nalgebra's order, so the results are
    // equal as floating-point numbers (zeros compare equal whatever their sign).
    proptest! {
        #[test]
        fn kernels_equal_nalgebra_exactly(a in q4(), b in q4(), s in -5.0..5.0_f64,
                                          v in prop::array::uniform3(-10.0..10.0_f64)) {
            let v = Vector3::from(v);
            prop_assert!(same_q(&add(&a, &b), &(a + b)));
            prop_assert!(same_q(&sub(&a, &b), &(a - b)));
            prop_assert!(same_q(&scale(&a, s), &(a * s)));
            prop_assert!(same_q(&axpy(&a, &b, s), &(a + b * s)));
            prop_assert!(same_q(&neg(&a), &(-a)));
            prop_assert!(dot(&a, &b) == a.dot(&b));
            prop_assert!(same_q(&mul(&a, &b), &(a * b)));
            prop_assert!(same_q(&mul_imag(&a, &v), &(a * Quaternion::from_imag(v))));
            let c = conj_mul_vec(&a, &b);
            let n = (a.conjugate() * b).imag();
            prop_assert!(c.x == n.x && c.y == n.y && c.z == n.z);
        }
    }

    #[test]
    fn literal_products_f32() {
        // Hand-computed: (1,2,3,4) ⊗ (5,6,7,8) = (−60, 12, 30, 24); (0,1,0,0) ⊗ (0, ĵ) = (0, 0, 0, 1) (i·j = k);
        // vec((0,1,0,0)* ⊗ (0,0,0,1)) = vec((0,−1,0,0) ⊗ k) = (0, 1, 0) (−i·k = j).
        let p = mul(
            &Quaternion::new(1.0_f32, 2.0, 3.0, 4.0),
            &Quaternion::new(5.0, 6.0, 7.0, 8.0),
        );
        assert_eq!([p.w, p.i, p.j, p.k], [-60.0, 12.0, 30.0, 24.0]);
        let i = Quaternion::new(0.0_f32, 1.0, 0.0, 0.0);
        let k = mul_imag(&i, &Vector3::y());
        assert_eq!([k.w, k.i, k.j, k.k], [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(conj_mul_vec(&i, &k), Vector3::new(0.0, 1.0, 0.0));
        assert_eq!(dot(&i, &k), 0.0);
        assert!(!all_finite(&Quaternion::new(f32::INFINITY, 0.0, 0.0, 0.0)));
    }
}
