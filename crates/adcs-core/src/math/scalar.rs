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
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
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
    fn literal_conversion() {
        assert_eq!(<f32 as Real>::lit(1.5), 1.5);
        assert_eq!(<f64 as Real>::lit(1.5), 1.5);
        assert_eq!(2.5_f32.to_f64(), 2.5);
    }
}
