//! The scalar trait of all flight code, and a hardware square root on the Cortex-M4F.
//!
//! Every law is generic over `T: Real`: nalgebra's `RealField + Copy`, plus [`Real::sqrt_hw`], which on
//! `thumbv7em-none-eabihf` is the single FPU instruction `vsqrt.f32` (14 cycles) instead of libm 0.2's
//! software `sqrtf`, measured at about 20% of a small control step. Elsewhere (host, `f64`) it is
//! the ordinary square root, so results agree to the last bit on IEEE-754 hardware: both are correctly
//! rounded.

use nalgebra::RealField;

/// Scalar type of the flight code: `f32` (flight) or `f64` (analysis).
pub trait Real: RealField + Copy {
    /// Correctly rounded square root; the FPU instruction on Cortex-M4F for `f32`. NaN for `x < 0`.
    fn sqrt_hw(self) -> Self;

    /// `(sin x, cos x)`. For `f32` a polynomial kernel in single precision (below); for `f64` libm.
    ///
    /// NOTE: libm 0.2's `sinf`/`cosf`/`sincosf` evaluate their kernels in `f64`, which the Cortex-M4F
    /// emulates in software (about 2 500 instructions per call measured by the firmware probe). Flight
    /// code calls this instead of `RealField::sin_cos`.
    ///
    /// ```
    /// use adcs_core::Real;
    /// let (s, c) = 1.0_f32.sin_cos_fast();
    /// assert!((s - 1.0_f32.sin()).abs() < 2e-7 && (c - 1.0_f32.cos()).abs() < 2e-7);
    /// ```
    fn sin_cos_fast(self) -> (Self, Self);

    /// `atan2(self, x)` (`self` = y). For `f32` the straight-line kernel of [`crate::math::fast_trig`]
    /// (< 3e-7 rad; libm's `atan2f` costs 100–300 instructions on the M4F); for `f64` libm.
    ///
    /// ```
    /// use adcs_core::Real;
    /// assert!((1.0_f32.atan2_fast(-1.0) - 0.75 * core::f32::consts::PI).abs() < 3e-7);
    /// assert_eq!(1.0_f64.atan2_fast(-1.0), 1.0_f64.atan2(-1.0));
    /// ```
    fn atan2_fast(self, x: Self) -> Self;

    /// Converts an `f64` literal (a constant of a formula) to this type.
    ///
    /// ```
    /// use adcs_core::Real;
    /// assert_eq!(<f32 as Real>::lit(0.5), 0.5_f32);
    /// ```
    #[inline(always)]
    fn lit(x: f64) -> Self {
        nalgebra::convert(x)
    }

    /// Converts to `f64` (for logging and tests).
    #[inline(always)]
    fn to_f64(self) -> f64 {
        nalgebra::try_convert(self).unwrap_or(f64::NAN)
    }
}

impl Real for f64 {
    #[inline(always)]
    fn sqrt_hw(self) -> Self {
        nalgebra::ComplexField::sqrt(self)
    }
    #[inline(always)]
    fn sin_cos_fast(self) -> (Self, Self) {
        nalgebra::ComplexField::sin_cos(self)
    }
    #[inline(always)]
    fn atan2_fast(self, x: Self) -> Self {
        nalgebra::RealField::atan2(self, x)
    }
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
}

impl Real for f32 {
    #[inline(always)]
    fn sqrt_hw(self) -> Self {
        sqrt_f32(self)
    }
    #[inline]
    fn sin_cos_fast(self) -> (Self, Self) {
        sin_cos_f32(self)
    }
    #[inline]
    fn atan2_fast(self, x: Self) -> Self {
        crate::math::fast_trig::atan2_f32(self, x)
    }
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
}

/// Largest |x| handled by the single-precision range reduction; beyond it, libm (rare in flight code:
/// angles are bounded by the laws' geometry).
const SINCOS_F32_MAX_ARG: f32 = 8192.0;

/// `(sin x, cos x)` in single precision: Cody–Waite reduction by π/2 with a three-part constant (the
/// split of π/2 whose leading parts multiply a small integer exactly), then Taylor polynomials on
/// |r| ≤ π/4: sin to r⁹ (truncation < 2e-9) and cos to r¹⁰ (< 2e-10). Error about 1 ulp of the
/// result for |x| ≤ 8192, then the `f64` reduction of `reduce_f64`; NaN for non-finite input.
#[inline]
fn sin_cos_f32(x: f32) -> (f32, f32) {
    if !x.is_finite() {
        return (f32::NAN, f32::NAN);
    }
    let (k, r) = if x.abs() > SINCOS_F32_MAX_ARG {
        reduce_f64(x)
    } else {
        // π/2 = PIO2_1 + PIO2_2 + PIO2_3 (PIO2_1, PIO2_2 with few significant bits).
        const PIO2_1: f32 = 1.570_312_5;
        const PIO2_2: f32 = 4.837_512_969_970_703e-4_f64 as f32;
        const PIO2_3: f32 = 7.549_789_954_891_882e-8_f64 as f32;
        const FRAC_2_PI: f32 = core::f32::consts::FRAC_2_PI;
        let half = if x >= 0.0 { 0.5 } else { -0.5 };
        // |x·2/π| ≤ 5216: the conversion is exact and saturation cannot occur.
        let k = (x * FRAC_2_PI + half) as i32;
        let kf = k as f32;
        (k, ((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3)
    };
    let r2 = r * r;
    let s = r
        * (1.0
            + r2 * (-1.0 / 6.0
                + r2 * (1.0 / 120.0 + r2 * (-1.0 / 5040.0 + r2 * (1.0 / 362_880.0)))));
    let c = 1.0
        + r2 * (-0.5
            + r2 * (1.0 / 24.0
                + r2 * (-1.0 / 720.0 + r2 * (1.0 / 40_320.0 + r2 * (-1.0 / 3_628_800.0)))));
    match k & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// Range reduction of a large `f32` argument (|x| > 8192) in `f64`: returns the quadrant `k mod 4` and
/// `r = x − k·π/2` with |r| ≤ π/4 (plus rounding), the same contract as the single-precision path.
///
/// NOTE: replaces libm's `sinf`/`cosf` fallback, whose Payne–Hanek reduction costs 5 KiB of flash and
/// 800 bytes of stack on the flight image for arguments flight code never produces from valid data.
/// `π/2` is split in three `f64` parts (33 + 33 + 53 bits), so `k·PIO2_1` is exact for |k| < 2²⁰ and the
/// reduction error grows as |x|·2⁻⁵³ beyond (1.1e-7 rad at |x| = 1e9 rad). From 2⁴⁸ rad (2.8e14) on, the
/// argument is meaningless as an angle (an f32 there is a multiple of 2²⁴ rad) and the reduction error
/// would exceed π/4: the result is then (sin, cos) of 0, i.e. (0, 1) — finite and in [−1, 1], which is
/// all a law can use of it.
#[inline(never)]
fn reduce_f64(x: f32) -> (i32, f32) {
    const PIO2_1: f64 = 1.570_796_326_734_125_6; // first 33 bits of π/2
    const PIO2_2: f64 = 6.077_100_506_303_966e-11; // next 33 bits
    const PIO2_3: f64 = 2.022_266_248_795_950_6e-21; // the remainder
    const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
    const MEANINGLESS: f64 = 281_474_976_710_656.0; // 2^48
    let xd = f64::from(x);
    if xd.abs() >= MEANINGLESS {
        return (0, 0.0);
    }
    let v = xd * FRAC_2_PI;
    // |v| < 2^48: `as i64` is exact and cannot saturate.
    let k = (v + if v >= 0.0 { 0.5 } else { -0.5 }) as i64;
    let kd = k as f64;
    let r = ((xd - kd * PIO2_1) - kd * PIO2_2) - kd * PIO2_3;
    // k & 3 is the quadrant for negative k too (two's complement).
    ((k & 3) as i32, r as f32)
}

/// `vsqrt.f32` on ARM targets with a hardware FPU (the `eabihf` ABI guarantees one).
///
/// NOTE: stable Rust does not expose the `vfp2` target feature, so the `sreg` operand class is not
/// available. The value travels in a core register and the shim borrows `s0`, saving and restoring it
/// with `vpush`/`vpop`: seven instructions in all, against roughly a hundred for libm's software `sqrtf`.
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
#[inline(always)]
#[allow(unsafe_code)]
fn sqrt_f32(x: f32) -> f32 {
    let bits: u32;
    // SAFETY: every `eabihf` target has the single-precision FPU that executes `vsqrt.f32`. The only FPU
    // register touched, `s0`, is pushed before and popped after, so no compiler-visible state changes
    // (the push moves `sp` down by 4 bytes and back, so `nostack` is deliberately absent). For a negative or
    // NaN input the instruction returns the default NaN, like libm.
    unsafe {
        core::arch::asm!(
            "vpush {{s0}}",
            "vmov s0, {x}",
            "vsqrt.f32 s0, s0",
            "vmov {r}, s0",
            "vpop {{s0}}",
            x = in(reg) x.to_bits(),
            r = lateout(reg) bits,
            options(pure, readonly, preserves_flags),
        );
    }
    f32::from_bits(bits)
}

/// libm's correctly rounded `sqrtf` everywhere else.
#[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
#[inline(always)]
fn sqrt_f32(x: f32) -> f32 {
    nalgebra::ComplexField::sqrt(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt_hw_matches_ieee() {
        for x in [0.0_f32, 1.0, 2.0, 1e-30, 3.4e38, 0.25] {
            assert_eq!(x.sqrt_hw(), x.sqrt());
        }
        assert!((-1.0_f32).sqrt_hw().is_nan());
        assert!(f32::NAN.sqrt_hw().is_nan());
        assert_eq!(f32::INFINITY.sqrt_hw(), f32::INFINITY);
        assert_eq!(2.0_f64.sqrt_hw(), core::f64::consts::SQRT_2);
    }

    #[test]
    fn sin_cos_f32_against_f64() {
        // Dense sweep over the reduced range and beyond; reference: f64 libm. f32 results are exact to
        // about 1 ulp (6e-8 near 1), so 2.5e-7 absolute bounds the error with margin; near large |x|
        // the f32 argument itself is the limit, which the f64 reference shares (it evaluates the same
        // f32 value).
        let mut worst = 0.0_f64;
        let mut x = -200.0_f32;
        while x < 200.0 {
            let (s, c) = x.sin_cos_fast();
            let (s64, c64) = (x as f64).sin_cos();
            worst = worst
                .max((s as f64 - s64).abs())
                .max((c as f64 - c64).abs());
            x += 0.0123;
        }
        assert!(worst < 2.5e-7, "worst {worst}");
        for x in [
            0.0_f32, 1e-20, -1e-20, 1e-3, 8000.0, -8191.0, 8193.0, -8193.5, 1e6, -3.0e7, 1.0e9,
            -2.0e9,
        ] {
            let (s, c) = x.sin_cos_fast();
            let (s64, c64) = (x as f64).sin_cos();
            assert!(
                (s as f64 - s64).abs() < 1e-6 && (c as f64 - c64).abs() < 1e-6,
                "{x}"
            );
        }
        // The f64 reduction beyond 8192 rad: a sweep across the switch and up to 1e7 rad, where its
        // error (|x|·2⁻⁵³ ≈ 1e-9) is far below f32 rounding: the same 2.5e-7 bound as the sweep above.
        let mut worst = 0.0_f64;
        let mut x = 8000.0_f32;
        while x < 1.0e7 {
            for y in [x, -x] {
                let (s, c) = y.sin_cos_fast();
                let (s64, c64) = (y as f64).sin_cos();
                worst = worst
                    .max((s as f64 - s64).abs())
                    .max((c as f64 - c64).abs());
            }
            x *= 1.000_37;
        }
        assert!(worst < 2.5e-7, "worst beyond 8192 rad {worst}");
        // Meaningless angles still give finite values in [-1, 1].
        for x in [1e13_f32, -1e14, 1e18_f32, -3e20, f32::MAX, f32::MIN] {
            let (s, c) = x.sin_cos_fast();
            assert!(s.abs() <= 1.0 && c.abs() <= 1.0, "{x}");
        }
        let (s, c) = f32::NAN.sin_cos_fast();
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = f32::INFINITY.sin_cos_fast();
        assert!(s.is_nan() && c.is_nan());
        assert_eq!(0.5_f64.sin_cos_fast(), 0.5_f64.sin_cos());
    }

    #[test]
    fn literal_conversion() {
        assert_eq!(<f32 as Real>::lit(1.5), 1.5);
        assert_eq!(<f64 as Real>::lit(1.5), 1.5);
        assert_eq!(2.5_f32.to_f64(), 2.5);
    }
}
