//! Implements B-cross detumbling from gyro rates: `m = k (ω × B)/|B|²` (Avanzini & Giulietti, J. Guidance,
//! Control, and Dynamics 35(4), 2012, where it is the rate form of their B-dot law, `ḃ ≈ −ω × b`; also
//! Markley & Crassidis 2014 ch. 7). Its torque is `m × B = −k (ω − (ω·b)b) = −k ω_⊥`: pure damping of the
//! rate component perpendicular to the field, so kinetic energy never increases (`ω·τ = −k|ω_⊥|² ≤ 0`, also
//! after the direction-preserving saturation, which only scales `k`).
//!
//! Gain: the same `k` (N·m·s) as [`super::bdot`] ([`super::bdot::avanzini_giulietti_gain`]).
//! Cost: a cross product, `|B|²`, one division, the saturation. Stateless.

use crate::Real;
use crate::actuation::DipoleCommand;
use crate::actuation::dipole::{DipoleConfig, field_norm2, limit};
use crate::error::{ConfigError, check};
use crate::math::vector::all_finite;
use crate::sample::MagSample;
use crate::sample::Status;
use nalgebra::Vector3;

/// Validated B-cross configuration.
///
/// ```
/// use adcs_core::control::bcross::BcrossConfig;
/// use adcs_core::actuation::dipole::DipoleConfig;
/// use nalgebra::Vector3;
/// let cfg = BcrossConfig::new(1e-4_f32, DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap()).unwrap();
/// assert!(BcrossConfig::new(0.0_f32, DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap()).is_err());
/// # let _ = cfg;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BcrossConfig<T: nalgebra::Scalar> {
    gain_nms: T,
    alloc: DipoleConfig<T>,
}

impl<T: Real> BcrossConfig<T> {
    /// Gain `k > 0` (N·m·s) and the dipole limits / field guard.
    ///
    /// ```
    /// # use adcs_core::control::bcross::BcrossConfig;
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// assert!(BcrossConfig::new(f64::NAN, DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap()).is_err());
    /// ```
    pub fn new(gain_nms: T, alloc: DipoleConfig<T>) -> Result<Self, ConfigError> {
        check::positive(gain_nms, "gain_nms")?;
        Ok(Self { gain_nms, alloc })
    }
}

/// Inputs: gyro rate and magnetometer sample with flags.
///
/// ```
/// use adcs_core::control::bcross::BcrossInput;
/// use adcs_core::actuation::MagSample;
/// use nalgebra::Vector3;
/// let i = BcrossInput { omega_ib_b: Vector3::new(0.1_f32, 0.0, 0.0), rate_valid: true,
///     mag: MagSample { b_field_b_t: Vector3::new(0.0, 3e-5, 0.0), valid: true } };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BcrossInput<T: nalgebra::Scalar> {
    /// Body rate relative to inertial, body axes, rad/s.
    pub omega_ib_b: Vector3<T>,
    /// Gyro flag.
    pub rate_valid: bool,
    /// Magnetometer sample.
    pub mag: MagSample<T>,
}

/// One B-cross step. Never fails; invalid rate or field give zero and the reason.
///
/// ```
/// use adcs_core::actuation::{dipole::{realized_torque, DipoleConfig}, MagSample};
/// use adcs_core::control::bcross::{step, BcrossConfig, BcrossInput};
/// use nalgebra::Vector3;
/// let cfg = BcrossConfig::new(1e-4_f64, DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap()).unwrap();
/// let b = Vector3::new(0.0, 3e-5, 0.0);
/// let w = Vector3::new(0.1, 0.05, 0.0);
/// let c = step(&cfg, &BcrossInput { omega_ib_b: w, rate_valid: true, mag: MagSample { b_field_b_t: b, valid: true } });
/// let tau = realized_torque(&c.dipole_b_am2, &b);
/// assert!((tau - Vector3::new(-1e-5, 0.0, 0.0)).norm() < 1e-18); // −k ω_⊥
/// ```
#[inline]
pub fn step<T: Real>(cfg: &BcrossConfig<T>, input: &BcrossInput<T>) -> DipoleCommand<T> {
    let b2 = match field_norm2(&cfg.alloc, &input.mag) {
        Ok(b2) => b2,
        Err(s) => return DipoleCommand::zero(s),
    };
    if !input.rate_valid || !all_finite(&input.omega_ib_b) {
        return DipoleCommand::zero(Status::RATE_INVALID);
    }
    let m = input.omega_ib_b.cross(&input.mag.b_field_b_t) * (cfg.gain_nms / b2);
    limit(&cfg.alloc, &m, Status::OK)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::dipole::realized_torque;
    use crate::actuation::dipole::tests::{v3, within};
    use crate::control::bdot::avanzini_giulietti_gain;
    use crate::control::testkit::{ORBIT_RATE, dipole_field_i, rk4_rigid};
    use nalgebra::{Matrix3, UnitQuaternion};
    use proptest::prelude::*;

    fn input(w: Vector3<f64>, b: Vector3<f64>) -> BcrossInput<f64> {
        BcrossInput {
            omega_ib_b: w,
            rate_valid: true,
            mag: MagSample {
                b_field_b_t: b,
                valid: true,
            },
        }
    }

    #[test]
    fn torque_is_minus_k_omega_perp() {
        // Literal vectors, unsaturated: m×B = −k(ω − (ω·b)b) to 1e-18 N·m (rounding at 1e-6 N·m).
        let k = 2e-4;
        let cfg =
            BcrossConfig::new(k, DipoleConfig::new(Vector3::repeat(100.0), 1e-7).unwrap()).unwrap();
        let b = Vector3::new(1.5e-5, -2.5e-5, 1e-5);
        let w = Vector3::new(0.05, 0.02, -0.07);
        let tau = realized_torque(&step(&cfg, &input(w, b)).dipole_b_am2, &b);
        let bh = b.normalize();
        let expected = -(w - bh * w.dot(&bh)) * k;
        assert!((tau - expected).norm() < 1e-18, "{tau} {expected}");
    }

    #[test]
    fn kinetic_energy_decreases_along_tumble() {
        // Tumble of a 3U-like body in a dipole field rotating along a 60° orbit, 0.2 A·m² limits, A&G gain,
        // control and RK4 at 0.5 s. Energy must never rise by more than 1e-9 relative per step (the
        // continuous law gives ω·τ ≤ 0; only the zero-order hold of a 0.075 rad step can add a little) and
        // must fall below 1 % within 2 orbits. The wrong sign m = k(B×ω)/|B|² spins the body up.
        let jv = Vector3::new(0.03, 0.035, 0.01);
        let j = Matrix3::from_diagonal(&jv);
        let incl = 60f64.to_radians();
        let k = avanzini_giulietti_gain(ORBIT_RATE, incl, 0.01).unwrap();
        let cfg =
            BcrossConfig::new(k, DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap()).unwrap();
        let dt = 0.5;
        let mut q = UnitQuaternion::identity();
        let mut w = Vector3::new(0.1, -0.08, 0.12);
        let energy = |w: &Vector3<f64>| 0.5 * w.dot(&(j * w));
        let e0 = energy(&w);
        let mut e_prev = e0;
        let n = (2.0 * 2.0 * core::f64::consts::PI / ORBIT_RATE / dt) as usize;
        for i in 0..n {
            let b_b = q.inverse_transform_vector(&dipole_field_i(i as f64 * dt, incl));
            let m = step(&cfg, &input(w, b_b)).dipole_b_am2;
            rk4_rigid(&j, &mut q, &mut w, &realized_torque(&m, &b_b), dt);
            let e = energy(&w);
            assert!(
                e <= e_prev * (1.0 + 1e-9),
                "energy rose at step {i}: {e_prev} -> {e}"
            );
            e_prev = e;
        }
        assert!(e_prev / e0 < 1e-2, "ratio {}", e_prev / e0);
    }

    #[test]
    fn degenerate_inputs() {
        let cfg = BcrossConfig::new(1e-4, DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap())
            .unwrap();
        let c = step(&cfg, &input(Vector3::x(), Vector3::zeros()));
        assert!(c.status.contains(Status::FIELD_WEAK | Status::ZEROED));
        let mut i = input(Vector3::x(), Vector3::new(0.0, 3e-5, 0.0));
        i.rate_valid = false;
        assert!(step(&cfg, &i).status.contains(Status::RATE_INVALID));
        // Rate parallel to B: nothing to damp, zero dipole, nominal status.
        let c = step(
            &cfg,
            &input(Vector3::new(0.0, 0.1, 0.0), Vector3::new(0.0, 3e-5, 0.0)),
        );
        assert!(c.status.is_ok() && c.dipole_b_am2 == Vector3::zeros());
    }

    #[test]
    fn f32_matches_f64() {
        // Relative 1e-6 (a cross product and a division in f32).
        let b = Vector3::new(1.5e-5, -2.5e-5, 1e-5);
        let w = Vector3::new(0.05, 0.02, -0.07);
        let c64 = BcrossConfig::new(
            2e-4,
            DipoleConfig::new(Vector3::repeat(100.0), 1e-7).unwrap(),
        )
        .unwrap();
        let c32 = BcrossConfig::new(
            2e-4_f32,
            DipoleConfig::new(Vector3::repeat(100.0), 1e-7).unwrap(),
        )
        .unwrap();
        let a = step(&c64, &input(w, b)).dipole_b_am2;
        let i32 = BcrossInput {
            omega_ib_b: w.cast::<f32>(),
            rate_valid: true,
            mag: MagSample {
                b_field_b_t: b.cast::<f32>(),
                valid: true,
            },
        };
        let f = step(&c32, &i32).dipole_b_am2;
        assert!((a - f.cast::<f64>()).norm() < 1e-6 * a.norm());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_finite_and_limited(w in v3(), b in v3(), flags in any::<(bool, bool)>()) {
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = BcrossConfig::new(1e-4_f32, DipoleConfig::new(lim, 1e-7).unwrap()).unwrap();
            let c = step(&cfg, &BcrossInput { omega_ib_b: w, rate_valid: flags.0,
                mag: MagSample { b_field_b_t: b, valid: flags.1 } });
            prop_assert!(within(&c.dipole_b_am2, &lim));
            if !(flags.0 && flags.1) {
                prop_assert!(c.dipole_b_am2 == Vector3::zeros() && c.status.contains(Status::ZEROED));
            }
        }
    }
}
