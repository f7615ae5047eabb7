//! Implements reaction-wheel momentum management with magnetorquers: the desired external torque
//! `τ = −k (h_w − h_ref)` (Markley & Crassidis 2014 ch. 7, momentum dumping; Sidi, *Spacecraft Dynamics and
//! Control*, 1997, §7.5), made by the dipole `L = B×τ/|B|²` of seed B eq. (5)
//! ([`crate::actuation::dipole`]).
//!
//! While the attitude loop holds the body still, an external torque goes into the wheels, `ḣ_w ≈ τ_ext`,
//! so the realized part of `τ` (its projection ⟂ B, seed B eq. (6)) drives `h_w → h_ref`; the component
//! along B waits for the field to turn (averaged over an orbit it is recovered in an inclined orbit). The
//! realized torque `L×B` is returned so the wheel loop can feed it forward.
//!
//! Cost: 3 multiply-adds, then the allocation.

use crate::Real;
use crate::actuation::DipoleCommand;
use crate::actuation::dipole::{DipoleConfig, allocate, realized_torque};
use crate::error::{ConfigError, check};
use crate::math::lin3;
use crate::math::vector::all_finite;
use crate::sample::MagSample;
use crate::sample::Status;
use nalgebra::Vector3;

/// Validated configuration.
///
/// ```
/// use adcs_core::control::momentum_management::MomentumConfig;
/// use adcs_core::actuation::dipole::DipoleConfig;
/// use nalgebra::Vector3;
/// let cfg = MomentumConfig::new(1e-3_f32, Vector3::zeros(), DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap());
/// assert!(cfg.is_ok());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumConfig<T: nalgebra::Scalar> {
    gain_per_s: T,
    h_ref_b_nms: Vector3<T>,
    alloc: DipoleConfig<T>,
}

impl<T: Real> MomentumConfig<T> {
    /// Gain `k > 0` (s⁻¹: the unloading time constant is about `1/k` times the orbit-averaged fraction of
    /// the torque ⟂ B), wheel-momentum target (finite, N·m·s, body axes), dipole limits and field guard.
    ///
    /// ```
    /// # use adcs_core::control::momentum_management::MomentumConfig;
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// let a = DipoleConfig::new(Vector3::repeat(0.2_f64), 1e-7).unwrap();
    /// assert!(MomentumConfig::new(1e-3, Vector3::new(f64::NAN, 0.0, 0.0), a).is_err());
    /// ```
    pub fn new(
        gain_per_s: T,
        h_ref_b_nms: Vector3<T>,
        alloc: DipoleConfig<T>,
    ) -> Result<Self, ConfigError> {
        check::positive(gain_per_s, "gain_per_s")?;
        for h in h_ref_b_nms.iter() {
            check::finite(*h, "h_ref_b_nms")?;
        }
        Ok(Self {
            gain_per_s,
            h_ref_b_nms,
            alloc,
        })
    }
}

/// Inputs: total wheel momentum in body axes and the field.
///
/// ```
/// use adcs_core::control::momentum_management::MomentumInput;
/// use adcs_core::actuation::MagSample;
/// use nalgebra::Vector3;
/// let i = MomentumInput { h_wheels_b_nms: Vector3::new(1e-3_f32, 0.0, 0.0), momentum_valid: true,
///     mag: MagSample { b_field_b_t: Vector3::new(0.0, 3e-5, 0.0), valid: true } };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumInput<T: nalgebra::Scalar> {
    /// Sum of the wheels' momenta, body axes, N·m·s.
    pub h_wheels_b_nms: Vector3<T>,
    /// Wheel-tachometer flag.
    pub momentum_valid: bool,
    /// Magnetometer sample.
    pub mag: MagSample<T>,
}

/// Output: dipole command and its realized torque `L×B` (N·m, for wheel feedforward).
///
/// ```
/// use adcs_core::control::momentum_management::MomentumOutput;
/// use adcs_core::actuation::DipoleCommand;
/// let o = MomentumOutput { command: DipoleCommand::<f64>::zero(adcs_core::control::Status::OK),
///     realized_torque_b_nm: nalgebra::Vector3::zeros() };
/// assert_eq!(o.realized_torque_b_nm.x, 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumOutput<T: nalgebra::Scalar> {
    /// Magnetorquer dipole with status.
    pub command: DipoleCommand<T>,
    /// `L×B`, body axes, N·m (zero when the command is zero).
    pub realized_torque_b_nm: Vector3<T>,
}

/// One step. Never fails.
///
/// ```
/// use adcs_core::control::momentum_management::{step, MomentumConfig, MomentumInput};
/// use adcs_core::actuation::{dipole::DipoleConfig, MagSample};
/// use nalgebra::Vector3;
/// let cfg = MomentumConfig::new(1e-2_f64, Vector3::zeros(), DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap()).unwrap();
/// let o = step(&cfg, &MomentumInput { h_wheels_b_nms: Vector3::new(1e-3, 0.0, 0.0), momentum_valid: true,
///     mag: MagSample { b_field_b_t: Vector3::new(0.0, 3e-5, 0.0), valid: true } });
/// assert!((o.realized_torque_b_nm - Vector3::new(-1e-5, 0.0, 0.0)).norm() < 1e-18); // −k h_w, ⟂ B
/// ```
#[inline]
pub fn step<T: Real>(cfg: &MomentumConfig<T>, input: &MomentumInput<T>) -> MomentumOutput<T> {
    if !input.momentum_valid || !all_finite(&input.h_wheels_b_nms) {
        return MomentumOutput {
            command: DipoleCommand::zero(Status::MOMENTUM_INVALID),
            realized_torque_b_nm: Vector3::zeros(),
        };
    }
    let tau = lin3::scale(
        &lin3::sub(&input.h_wheels_b_nms, &cfg.h_ref_b_nms),
        -cfg.gain_per_s,
    );
    let command = allocate(&cfg.alloc, &tau, &input.mag);
    let t = realized_torque(&command.dipole_b_am2, &input.mag.b_field_b_t);
    MomentumOutput {
        command,
        realized_torque_b_nm: if all_finite(&t) { t } else { Vector3::zeros() },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::dipole::tests::{v3, within};
    use crate::control::testkit::{ORBIT_RATE, dipole_field_i};
    use proptest::prelude::*;

    fn run(sign: f64) -> f64 {
        // Body held inertially fixed; ḣ_w = realized torque (wheels absorb it). 4 orbits, 10 s steps.
        let h_ref = Vector3::new(0.0, 2e-3, 0.0);
        let cfg = MomentumConfig::new(
            2e-3 * sign.abs(),
            h_ref,
            DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap(),
        )
        .unwrap();
        let mut h = Vector3::new(8e-3, -5e-3, 6e-3);
        let e0 = (h - h_ref).norm();
        let dt = 10.0;
        let n = (4.0 * 2.0 * core::f64::consts::PI / ORBIT_RATE / dt) as usize;
        for i in 0..n {
            let b = dipole_field_i(i as f64 * dt, 60f64.to_radians());
            let o = step(
                &cfg,
                &MomentumInput {
                    h_wheels_b_nms: h,
                    momentum_valid: true,
                    mag: MagSample {
                        b_field_b_t: b,
                        valid: true,
                    },
                },
            );
            h += o.realized_torque_b_nm * (dt * sign);
        }
        (h - h_ref).norm() / e0
    }

    #[test]
    fn unloads_wheels_over_orbits() {
        // 60° orbit, k = 2e-3 s⁻¹, 0.2 A·m²: the wheel-momentum error must fall below 5 % in 4 orbits
        // (only the component ⟂ B is removed at each instant; the field's rotation recovers the rest). With
        // the torque sign reversed (wheels gain what the law removes) the error grows instead.
        let good = run(1.0);
        let bad = run(-1.0);
        assert!(good < 5e-2, "ratio {good}");
        assert!(bad > 1.0, "reversed ratio {bad}");
    }

    #[test]
    fn invalid_inputs_and_f32() {
        let cfg = MomentumConfig::new(
            1e-2,
            Vector3::zeros(),
            DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap(),
        )
        .unwrap();
        let mut i = MomentumInput {
            h_wheels_b_nms: Vector3::new(1e-3, 2e-3, -1e-3),
            momentum_valid: false,
            mag: MagSample {
                b_field_b_t: Vector3::new(1e-5, 3e-5, 0.0),
                valid: true,
            },
        };
        assert!(
            step(&cfg, &i)
                .command
                .status
                .contains(Status::MOMENTUM_INVALID | Status::ZEROED)
        );
        i.momentum_valid = true;
        let a = step(&cfg, &i).command.dipole_b_am2;
        // f32 within 1e-6 relative of f64 (a few operations at ε = 1.2e-7).
        let c32 = MomentumConfig::new(
            1e-2_f32,
            Vector3::zeros(),
            DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap(),
        )
        .unwrap();
        let b = step(
            &c32,
            &MomentumInput {
                h_wheels_b_nms: i.h_wheels_b_nms.cast(),
                momentum_valid: true,
                mag: MagSample {
                    b_field_b_t: i.mag.b_field_b_t.cast(),
                    valid: true,
                },
            },
        )
        .command
        .dipole_b_am2;
        assert!((a - b.cast::<f64>()).norm() < 1e-6 * a.norm());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_finite_and_limited(h in v3(), b in v3(), flags in any::<(bool, bool)>()) {
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = MomentumConfig::new(1e-2_f32, Vector3::new(0.0, 1e-3, 0.0),
                DipoleConfig::new(lim, 1e-7).unwrap()).unwrap();
            let o = step(&cfg, &MomentumInput { h_wheels_b_nms: h, momentum_valid: flags.0,
                mag: MagSample { b_field_b_t: b, valid: flags.1 } });
            prop_assert!(within(&o.command.dipole_b_am2, &lim));
            prop_assert!(all_finite(&o.realized_torque_b_nm));
            if !(flags.0 && flags.1) { prop_assert!(o.command.dipole_b_am2 == Vector3::zeros()); }
        }
    }
}
