//! Seed B's angles γ, δ, β of the body relative to the quasi-inertial frame `CZ₁Z₂Z₃` (DIGEST B.1).
//!
//! `CZ` is taken into the body frame by δ + π/2 about `Z₂` (orbit normal), then β about the new `Z₃`, then γ
//! about the new `Z₁` = body `x₁`: an intrinsic 2-3-1 sequence with matrix (B-u3)
//! `a = R_Y(δ + π/2) R_Z(β) R_X(γ)` (body → CZ). β = 0 puts the longitudinal axis `x₁` in the orbit plane;
//! with β = 0, `x₁ = (−sin δ, 0, −cos δ)`; γ is the roll about `x₁`.
//!
//! Singularity of the inverse: at β = ±π/2 (`x₁` along the orbit normal) only δ ± γ is defined; there
//! [`SeedBAngles::from_quat`] sets γ = 0 and reports it. NOTE: the paper does not fix the sign of `x₁`
//! (DIGEST Part D item 29); this module takes the angles exactly as (B-u3) defines them.

use crate::Real;
use crate::math::angles_seed_a::wrap_pi;
use crate::math::dcm;
use crate::math::quat::{elementary_x, elementary_y, elementary_z};
use nalgebra::{Matrix3, UnitQuaternion};

/// Seed B's angles (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedBAngles<T> {
    /// Roll γ about the longitudinal axis `x₁`.
    pub gamma: T,
    /// In-plane angle δ of the longitudinal axis (δ + π/2 about `Z₂`).
    pub delta: T,
    /// Out-of-plane angle β of the longitudinal axis, in [−π/2, π/2].
    pub beta: T,
}

/// cos β below which the inverse is treated as singular (≈ 1e-6 rad from ±π/2).
const SINGULAR_COS: f64 = 1e-6;

impl<T: Real> SeedBAngles<T> {
    /// Attitude `q_zb` (body → CZ) of these angles: `q_Y(δ + π/2) ⊗ q_Z(β) ⊗ q_X(γ)`.
    ///
    /// ```
    /// use adcs_core::math::angles_seed_b::SeedBAngles;
    /// use nalgebra::Vector3;
    /// let q = SeedBAngles { gamma: 0.0_f64, delta: 0.0, beta: 0.0 }.to_quat();
    /// // β = 0, δ = 0: x₁ = (0, 0, −1) in CZ axes.
    /// assert!((q * Vector3::x() - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
    /// ```
    pub fn to_quat(&self) -> UnitQuaternion<T> {
        elementary_y(self.delta + T::frac_pi_2())
            * elementary_z(self.beta)
            * elementary_x(self.gamma)
    }

    /// Angles of `q_zb`; the flag is `true` at the β = ±π/2 singularity (γ set to 0).
    ///
    /// ```
    /// use adcs_core::math::angles_seed_b::SeedBAngles;
    /// let a = SeedBAngles { gamma: 0.2_f64, delta: -1.0, beta: 0.3 };
    /// let (b, singular) = SeedBAngles::from_quat(&a.to_quat());
    /// assert!(!singular && (b.gamma - 0.2).abs() < 1e-12 && (b.delta + 1.0).abs() < 1e-12);
    /// ```
    pub fn from_quat(q_zb: &UnitQuaternion<T>) -> (Self, bool) {
        let a = dcm::from_quat(q_zb);
        let cos_beta = (a.m11 * a.m11 + a.m31 * a.m31).sqrt_hw();
        let beta = a.m21.atan2(cos_beta);
        if cos_beta < T::lit(SINGULAR_COS) {
            let sb = if a.m21 >= T::zero() {
                T::one()
            } else {
                -T::one()
            };
            let delta = wrap_pi((a.m12 * sb).atan2(a.m32 * sb));
            return (
                Self {
                    gamma: T::zero(),
                    delta,
                    beta,
                },
                true,
            );
        }
        let gamma = (-a.m23).atan2(a.m22);
        let delta = (-a.m11).atan2(-a.m31);
        (Self { gamma, delta, beta }, false)
    }

    /// The matrix `‖a_ij‖` (body → CZ) in closed form, (B-u3).
    ///
    /// ```
    /// use adcs_core::math::{angles_seed_b::SeedBAngles, dcm};
    /// let a = SeedBAngles { gamma: 0.4_f64, delta: 1.1, beta: -0.2 };
    /// assert!((a.a_matrix() - dcm::from_quat(&a.to_quat())).norm() < 1e-15);
    /// ```
    pub fn a_matrix(&self) -> Matrix3<T> {
        let (sg, cg) = self.gamma.sin_cos_fast();
        let (sd, cd) = self.delta.sin_cos_fast();
        let (sb, cb) = self.beta.sin_cos_fast();
        Matrix3::new(
            -sd * cb,
            cd * sg + sd * sb * cg,
            cd * cg - sd * sb * sg,
            sb,
            cb * cg,
            -cb * sg,
            -cd * cb,
            -sd * sg + cd * sb * cg,
            -sd * cg - cd * sb * sg,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::phi;
    use nalgebra::Vector3;
    use proptest::prelude::*;

    #[test]
    fn literal_axes() {
        // β = 0, γ = 0, δ = 30°: x₁ = (−sin δ, 0, −cos δ), x₂ = (0, 1, 0) (DIGEST B.1).
        let d = 30f64.to_radians();
        let q = SeedBAngles {
            gamma: 0.0,
            delta: d,
            beta: 0.0,
        }
        .to_quat();
        assert!((q * Vector3::x() - Vector3::new(-d.sin(), 0.0, -d.cos())).norm() < 1e-15);
        assert!((q * Vector3::y() - Vector3::y()).norm() < 1e-15);
        // Sun-pointing with β = 0 needs cos γ = s·Z₂: γ = 40° tilts x₂ by 40° from Z₂.
        let g = 40f64.to_radians();
        let q = SeedBAngles {
            gamma: g,
            delta: d,
            beta: 0.0,
        }
        .to_quat();
        let x2 = q * Vector3::y();
        assert!((x2 - Vector3::new(d.cos() * g.sin(), g.cos(), -d.sin() * g.sin())).norm() < 1e-15);
        // sin β is the Z₂ component of x₁.
        let q = SeedBAngles {
            gamma: 0.3,
            delta: d,
            beta: 0.25,
        }
        .to_quat();
        assert!(((q * Vector3::x()).y - 0.25f64.sin()).abs() < 1e-15);
    }

    #[test]
    fn singular_beta() {
        let a = SeedBAngles {
            gamma: 0.3_f64,
            delta: 0.5,
            beta: core::f64::consts::FRAC_PI_2,
        };
        let (b, singular) = SeedBAngles::from_quat(&a.to_quat());
        assert!(singular && b.gamma == 0.0);
        assert!(phi(&b.to_quat(), &a.to_quat()) < 1e-9);
        let a = SeedBAngles {
            gamma: 0.3_f64,
            delta: 0.5,
            beta: -core::f64::consts::FRAC_PI_2,
        };
        let (b, singular) = SeedBAngles::from_quat(&a.to_quat());
        assert!(singular);
        assert!(phi(&b.to_quat(), &a.to_quat()) < 1e-9);
    }

    proptest! {
        #[test]
        fn roundtrip(g in -3.1..3.1f64, d in -3.1..3.1f64, b in -1.5..1.5f64) {
            let a = SeedBAngles { gamma: g, delta: d, beta: b };
            let (r, singular) = SeedBAngles::from_quat(&a.to_quat());
            prop_assert!(!singular);
            prop_assert!((r.gamma - g).abs() < 1e-9 && (r.delta - d).abs() < 1e-9 && (r.beta - b).abs() < 1e-9);
            let a32 = SeedBAngles { gamma: g as f32, delta: d as f32, beta: b as f32 };
            let (r32, _) = SeedBAngles::from_quat(&a32.to_quat());
            prop_assert!(phi(&r32.to_quat().cast::<f64>(), &a.to_quat()) < 1e-5);
        }
    }
}
