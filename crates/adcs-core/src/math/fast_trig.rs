//! Inverse trigonometry for the flight hot paths: [`atan2_fast`], a single-precision kernel for `f32` and
//! libm for every other scalar type (the pattern of [`Real::sin_cos_fast`]).
//!
//! NOTE: libm 0.2's `asinf`, `acosf` and `atan2f` cost about 100–300 instructions each on the Cortex-M4F
//! (firmware probe, `models.eclipse_conical`), `asinf` partly because it takes an `f64` square root in
//! software. The kernel below is straight-line single-precision FPU code; [`Real::atan2_fast`] selects it
//! for `f32` (and libm for `f64`), as [`Real::sin_cos_fast`] does for the forward functions.
//!
//! Kernel (our derivation): octant reduction to `t = min(|x|,|y|)/max(|x|,|y|) ∈ [0, 1]`; for
//! `t > tan(π/12)` the identity `atan t = π/6 + atan((√3 t − 1)/(t + √3))` brings the argument into
//! `|u| ≤ tan(π/12) ≈ 0.268`; there the Taylor series `u − u³/3 + … − u¹¹/11` truncates below
//! `u¹³/13 < 3e-9`. The result is rebuilt with `π/2 − r` (octant), `π − r` (`x < 0`) and the sign of `y`.
//! Measured error against `f64` libm: below 3e-7 rad over the whole circle (test below; 2.1 ulp of the
//! result at worst, libm's `atan2f` is within one). Non-finite input and `max(|x|,|y|) = 0` (signed zeros) go to libm, which owns those conventions.
//!
//! ```
//! use adcs_core::math::fast_trig::atan2_fast;
//! assert!((atan2_fast(1.0_f32, -1.0) - 0.75 * core::f32::consts::PI).abs() < 3e-7);
//! assert_eq!(atan2_fast(1.0_f64, -1.0), 1.0_f64.atan2(-1.0));   // f64: libm itself
//! ```

use crate::Real;

/// `atan2(y, x)` in `(−π, π]`: the f32 kernel of the module doc for `T = f32`, libm otherwise.
///
/// ```
/// use adcs_core::math::fast_trig::atan2_fast;
/// let r = atan2_fast(0.3_f32, 0.4);
/// assert!((r - 0.643_501_1).abs() < 2e-7);
/// ```
#[inline]
pub fn atan2_fast<T: Real>(y: T, x: T) -> T {
    y.atan2_fast(x)
}

/// tan(π/12) = 2 − √3: the switch point of the π/6 reduction.
const TAN_PI_12: f32 = 0.267_949_2;
/// √3.
const SQRT_3: f32 = 1.732_050_8;

/// The single-precision kernel (module doc).
/// The single-precision kernel behind `<f32 as Real>::atan2_fast` (see the module doc).
#[inline]
pub(crate) fn atan2_f32(y: f32, x: f32) -> f32 {
    use core::f32::consts::{FRAC_PI_2, FRAC_PI_6, PI};
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den, swap) = if ay > ax {
        (ax, ay, true)
    } else {
        (ay, ax, false)
    };
    // NaN or ∞ in either argument, and both zeros: libm's conventions.
    if !(den.is_finite() && num.is_finite()) || den == 0.0 {
        return nalgebra::RealField::atan2(y, x);
    }
    let t = num / den;
    let (u, base) = if t > TAN_PI_12 {
        ((t * SQRT_3 - 1.0) / (t + SQRT_3), FRAC_PI_6)
    } else {
        (t, 0.0)
    };
    let u2 = u * u;
    let series = u + u
        * u2
        * (-1.0 / 3.0
            + u2 * (1.0 / 5.0 + u2 * (-1.0 / 7.0 + u2 * (1.0 / 9.0 + u2 * (-1.0 / 11.0)))));
    let mut r = base + series;
    if swap {
        r = FRAC_PI_2 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    if y.is_sign_negative() { -r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32_kernel_against_f64_libm() {
        // Dense sweep of the circle and of radii over 12 decades; reference: f64 libm on the same f32
        // inputs. Bound 3e-7 rad, 1.3 ulp of π: the rounding of t = num/den, of the reduction
        // (√3 t − 1)/(t + √3) and of the final π/2 − r, π − r each contribute up to half an ulp (measured
        // worst 2.8e-7 rad near 2.4 rad, 2.1 ulp there); the series truncation (< 3e-9) is negligible.
        let mut worst = 0.0_f64;
        for k in 0..200_000 {
            let ang = -3.2 + 6.4 * f64::from(k) / 200_000.0;
            for r in [1e-6, 0.37, 1.0, 2.5e5] {
                let (y, x) = ((r * ang.sin()) as f32, (r * ang.cos()) as f32);
                let got = f64::from(atan2_fast(y, x));
                let want = f64::from(y).atan2(f64::from(x));
                worst = worst.max((got - want).abs());
            }
        }
        assert!(worst < 3e-7, "worst {worst}");
        // Relative accuracy near zero (t small): no absolute floor hides an error there.
        for t in [
            1e-30_f32, 1e-10, 1e-4, 0.1, 0.26, 0.27, 0.5, 0.577, 0.99, 1.0,
        ] {
            let got = f64::from(atan2_fast(t, 1.0));
            let want = f64::from(t).atan();
            assert!(
                (got - want).abs() <= 2.0 * f64::from(f32::EPSILON) * want,
                "{t}"
            );
        }
    }

    #[test]
    fn special_values_follow_libm() {
        // Exact quadrant values (tolerance: half an ulp of the constant) and libm's conventions for zeros,
        // infinities and NaN.
        use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        assert_eq!(atan2_fast(0.0_f32, 1.0), 0.0);
        assert_eq!(atan2_fast(1.0_f32, 0.0), FRAC_PI_2);
        assert_eq!(atan2_fast(-1.0_f32, 0.0), -FRAC_PI_2);
        assert_eq!(atan2_fast(0.0_f32, -1.0), PI);
        assert_eq!(atan2_fast(-0.0_f32, -1.0), -PI);
        assert!((atan2_fast(2.0_f32, 2.0) - FRAC_PI_4).abs() <= 6e-8);
        assert_eq!(atan2_fast(0.0_f32, -0.0), 0.0_f32.atan2(-0.0));
        assert_eq!(atan2_fast(-0.0_f32, 0.0).to_bits(), (-0.0_f32).to_bits());
        assert_eq!(atan2_fast(f32::INFINITY, 1.0), FRAC_PI_2);
        assert!(atan2_fast(f32::NAN, 1.0).is_nan() && atan2_fast(1.0, f32::NAN).is_nan());
        assert_eq!(atan2_fast(0.3_f64, -0.7), 0.3_f64.atan2(-0.7));
    }
}
