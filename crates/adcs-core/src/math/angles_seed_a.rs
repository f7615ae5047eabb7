//! Seed A's angles: precession ψ, spatial angle of attack α_n (nutation) and proper rotation φ of the body
//! relative to the trajectory frame (DIGEST A.3, A.3.1, C.1).
//!
//! The sequence is intrinsic X–Y′–X″ from the trajectory frame: ψ about `X_k` (velocity), α_n about the new
//! `Y`, φ about the new `X` = body `x`. As a quaternion (A-u0c),
//! `q_ob = q_X(ψ) ⊗ q_Y(α_n) ⊗ q_X(φ)` maps body to trajectory components, and seed A's `b = Rᵀ` (A-u0b).
//! It is the only sequence that reproduces example (10a), `(0.557, 0.663, 0.470, −0.171)` from ψ = 30°,
//! φ = 70°, α = 60° (tested below).
//!
//! NOTE: the printed (10b), `(0.008, 0.003, 0.927, −0.375)` for ψ = 0°, φ = 45°, α = 180°, is a typo in
//! the paper (DIGEST C.1, Part D item 15): those angles give `(0, 0, 0.924, −0.383)`; the printed value
//! is ψ = 0°, α = 179°, φ = 44°. Both facts are tested.
//!
//! Singularities of the inverse: at α_n = 0 only ψ + φ is defined, at α_n = π only ψ − φ. There
//! [`SeedAAngles::from_quat`] sets φ = 0, puts the defined combination in ψ, and reports which case it met.

use crate::Real;
use crate::math::quat::{elementary_x, elementary_y};
use nalgebra::{Matrix3, UnitQuaternion};

/// Seed A's Euler angles (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedAAngles<T> {
    /// Precession ψ about the velocity axis `X_k`.
    pub psi: T,
    /// Spatial angle of attack α_n ∈ [0, π]: angle between body `x` and the velocity.
    pub alpha_n: T,
    /// Proper rotation φ about body `x`.
    pub phi: T,
}

/// Which degenerate case the inverse met.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeedASingularity {
    /// Regular: all three angles determined.
    None,
    /// α_n ≈ 0: only ψ + φ defined; φ set to 0.
    AlphaZero,
    /// α_n ≈ π: only ψ − φ defined; φ set to 0.
    AlphaPi,
}

/// Half-angle component below which a combination is treated as undefined (≈ 2e-6 rad in α_n).
const SINGULAR_HALF: f64 = 1e-6;

impl<T: Real> SeedAAngles<T> {
    /// Attitude `q_ob` (body → trajectory) of these angles, (A-u0c).
    ///
    /// ```
    /// use adcs_core::math::angles_seed_a::SeedAAngles;
    /// let d = |x: f64| x.to_radians();
    /// let q = SeedAAngles { psi: d(30.0), alpha_n: d(60.0), phi: d(70.0) }.to_quat();
    /// assert!((q.w - 0.557).abs() < 5e-4 && (q.i - 0.663).abs() < 5e-4);
    /// assert!((q.j - 0.470).abs() < 5e-4 && (q.k + 0.171).abs() < 5e-4);
    /// ```
    pub fn to_quat(&self) -> UnitQuaternion<T> {
        elementary_x(self.psi) * elementary_y(self.alpha_n) * elementary_x(self.phi)
    }

    /// Angles of `q_ob`, with ψ, φ in (−π, π] and α_n ∈ [0, π], and the singular case met.
    ///
    /// ```
    /// use adcs_core::math::angles_seed_a::{SeedAAngles, SeedASingularity};
    /// let a = SeedAAngles { psi: 0.5_f64, alpha_n: 1.0, phi: -0.25 };
    /// let (b, s) = SeedAAngles::from_quat(&a.to_quat());
    /// assert_eq!(s, SeedASingularity::None);
    /// assert!((b.psi - 0.5).abs() < 1e-12 && (b.alpha_n - 1.0).abs() < 1e-12 && (b.phi + 0.25).abs() < 1e-12);
    /// ```
    pub fn from_quat(q_ob: &UnitQuaternion<T>) -> (Self, SeedASingularity) {
        let (q0, q1, q2, q3) = (q_ob.w, q_ob.i, q_ob.j, q_ob.k);
        let two = T::lit(2.0);
        let c = (q0 * q0 + q1 * q1).sqrt_hw();
        let s = (q2 * q2 + q3 * q3).sqrt_hw();
        let alpha_n = two * s.atan2(c);
        let eps = T::lit(SINGULAR_HALF);
        if s < eps {
            let sum = two * q1.atan2(q0);
            let a = Self {
                psi: wrap_pi(sum),
                alpha_n,
                phi: T::zero(),
            };
            return (a, SeedASingularity::AlphaZero);
        }
        if c < eps {
            let diff = two * q3.atan2(q2);
            let a = Self {
                psi: wrap_pi(diff),
                alpha_n,
                phi: T::zero(),
            };
            return (a, SeedASingularity::AlphaPi);
        }
        let sum = two * q1.atan2(q0);
        let diff = two * q3.atan2(q2);
        let half = T::lit(0.5);
        let a = Self {
            psi: wrap_pi((sum + diff) * half),
            alpha_n,
            phi: wrap_pi((sum - diff) * half),
        };
        (a, SeedASingularity::None)
    }

    /// Seed A's matrix `b` (trajectory → body) in closed form, (A-u0b).
    ///
    /// ```
    /// use adcs_core::math::{angles_seed_a::SeedAAngles, dcm};
    /// let a = SeedAAngles { psi: 0.3_f64, alpha_n: 1.2, phi: -0.7 };
    /// assert!((a.b_matrix() - dcm::seed_a_b(&a.to_quat())).norm() < 1e-15);
    /// ```
    pub fn b_matrix(&self) -> Matrix3<T> {
        let (sp, cp) = self.psi.sin_cos_fast();
        let (sa, ca) = self.alpha_n.sin_cos_fast();
        let (sf, cf) = self.phi.sin_cos_fast();
        Matrix3::new(
            ca,
            sa * sp,
            -sa * cp,
            sa * sf,
            cp * cf - ca * sp * sf,
            sp * cf + ca * cp * sf,
            sa * cf,
            -cp * sf - ca * sp * cf,
            ca * cp * cf - sp * sf,
        )
    }
}

/// Wraps an angle to (−π, π].
///
/// ```
/// let x = adcs_core::math::angles_seed_a::wrap_pi(3.0 * core::f64::consts::PI);
/// assert!((x - core::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn wrap_pi<T: Real>(x: T) -> T {
    let pi = T::pi();
    let two_pi = T::two_pi();
    if !x.is_finite() {
        return x;
    }
    let mut y = x - two_pi * ((x + pi) / two_pi).floor();
    if y <= -pi {
        y += two_pi;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::{from_wxyz, phi};
    use proptest::prelude::*;

    fn deg(x: f64) -> f64 {
        x.to_radians()
    }

    #[test]
    fn reproduces_10a() {
        let q = SeedAAngles {
            psi: deg(30.0),
            alpha_n: deg(60.0),
            phi: deg(70.0),
        }
        .to_quat();
        let printed = [0.557, 0.663, 0.470, -0.171];
        // The paper prints 3 decimals: agreement to half a unit of the last digit.
        for (got, want) in [q.w, q.i, q.j, q.k].iter().zip(printed) {
            assert!((got - want).abs() < 5e-4, "{got} vs {want}");
        }
        let q32 = SeedAAngles {
            psi: deg(30.0) as f32,
            alpha_n: deg(60.0) as f32,
            phi: deg(70.0) as f32,
        }
        .to_quat();
        assert!((q32.w - 0.5567).abs() < 1e-4);
    }

    #[test]
    fn printed_10b_is_the_alpha_179_typo() {
        let from_printed_angles = SeedAAngles {
            psi: 0.0,
            alpha_n: deg(180.0),
            phi: deg(45.0),
        }
        .to_quat();
        let expect = [0.0, 0.0, 0.92388, -0.38268];
        for (g, w) in [
            from_printed_angles.w,
            from_printed_angles.i,
            from_printed_angles.j,
            from_printed_angles.k,
        ]
        .iter()
        .zip(expect)
        {
            assert!((g - w).abs() < 1e-5);
        }
        let fixed = SeedAAngles {
            psi: 0.0,
            alpha_n: deg(179.0),
            phi: deg(44.0),
        }
        .to_quat();
        let printed = [0.008, 0.003, 0.927, -0.375];
        for (g, w) in [fixed.w, fixed.i, fixed.j, fixed.k].iter().zip(printed) {
            assert!((g - w).abs() < 5e-4, "{g} vs {w}");
        }
        // The printed quaternion is 1.1° from what its angles say (DIGEST C.1).
        let printed_q = from_wxyz(0.008, 0.003, 0.927, -0.375).unwrap();
        let off = phi(&printed_q, &from_printed_angles).to_degrees();
        assert!(off > 0.5 && off < 2.0, "{off}");
    }

    #[test]
    fn b_matrix_literal_and_area_identity() {
        // First column of b is the velocity in body axes: (cos α, sin α sin φ, sin α cos φ) (DIGEST C.1).
        let a = SeedAAngles {
            psi: deg(30.0),
            alpha_n: deg(60.0),
            phi: deg(70.0),
        };
        let b = a.b_matrix();
        assert!((b.m11 - 0.5).abs() < 1e-15);
        assert!((b.m21 - deg(60.0).sin() * deg(70.0).sin()).abs() < 1e-15);
        assert!((b.m31 - deg(60.0).sin() * deg(70.0).cos()).abs() < 1e-15);
    }

    #[test]
    fn singular_cases_reported_and_consistent() {
        let at0 = SeedAAngles {
            psi: 0.4_f64,
            alpha_n: 0.0,
            phi: 0.3,
        };
        let (b, s) = SeedAAngles::from_quat(&at0.to_quat());
        assert_eq!(s, SeedASingularity::AlphaZero);
        assert!((b.psi - 0.7).abs() < 1e-12 && b.phi == 0.0);
        assert!(phi(&b.to_quat(), &at0.to_quat()) < 1e-12);
        let atpi = SeedAAngles {
            psi: 0.0_f64,
            alpha_n: core::f64::consts::PI,
            phi: deg(45.0),
        };
        let (b, s) = SeedAAngles::from_quat(&atpi.to_quat());
        assert_eq!(s, SeedASingularity::AlphaPi);
        assert!((b.psi + deg(45.0)).abs() < 1e-12);
        assert!(phi(&b.to_quat(), &atpi.to_quat()) < 1e-12);
    }

    #[test]
    fn wrap() {
        assert!((wrap_pi(-core::f64::consts::PI) - core::f64::consts::PI).abs() < 1e-15);
        assert_eq!(wrap_pi(0.5_f32), 0.5);
        assert!(wrap_pi(f64::NAN).is_nan());
    }

    proptest! {
        #[test]
        fn roundtrip_f64_f32(psi in -3.1..3.1f64, alpha in 0.01..3.13f64, ph in -3.1..3.1f64) {
            let a = SeedAAngles { psi, alpha_n: alpha, phi: ph };
            let (b, s) = SeedAAngles::from_quat(&a.to_quat());
            prop_assert_eq!(s, SeedASingularity::None);
            prop_assert!((b.psi - psi).abs() < 1e-9 && (b.alpha_n - alpha).abs() < 1e-9 && (b.phi - ph).abs() < 1e-9);
            let a32 = SeedAAngles { psi: psi as f32, alpha_n: alpha as f32, phi: ph as f32 };
            let (b32, _) = SeedAAngles::from_quat(&a32.to_quat());
            // Same attitude in f32: the angles themselves are ill-conditioned near the singular α, so
            // compare attitudes (f32 rounding, ~1e-6 rad).
            prop_assert!(phi(&b32.to_quat().cast::<f64>(), &a.to_quat()) < 1e-5);
        }
    }
}
