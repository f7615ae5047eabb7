//! Implements bang-bang B-dot with hysteresis: each rod is driven at full dipole against the sign of its
//! component of `Ḃ`, `m_k = −m_max,k·sign(Ḃ_k)` (the classical minimum-time B-dot, Stickler & Alfriend,
//! "Elementary magnetic attitude control system", J. Spacecraft and Rockets 13(5), 1976; Markley &
//! Crassidis 2014 ch. 7), with a per-axis Schmitt trigger against chattering near `Ḃ_k = 0`:
//!
//! * `|Ḃ_k| > on_threshold`: switch on with `s_k = −sign(Ḃ_k)` (a sign reversal above the threshold
//!   switches directly);
//! * `|Ḃ_k| < off_threshold`: switch off;
//! * in between: keep the previous `s_k`.
//!
//! `Ḃ` comes from the same differentiator as [`super::bdot`] (first-sample rule, gaps, filter). NOTE: the
//! thresholds are on `Ḃ` in T/s, not normalised by `|B|`, to keep the step free of square roots; choose
//! them for the orbit's field strength. Each axis is at `±m_max,k` or zero, so the limits hold by
//! construction. Invalid, weak or stale field: all rods off and every switch reset.

use crate::Real;
use crate::actuation::DipoleCommand;
use crate::actuation::dipole::{DipoleConfig, field_norm2};
use crate::control::bdot::{DifferentiatorConfig, DifferentiatorState, differentiate_in_step};
use crate::error::{ConfigError, check};
use crate::sample::MagSample;
use crate::sample::Status;
use nalgebra::Vector3;

/// Validated configuration.
///
/// ```
/// use adcs_core::control::bdot_bang_bang::BangBangConfig;
/// use adcs_core::control::bdot::DifferentiatorConfig;
/// use adcs_core::actuation::dipole::DipoleConfig;
/// use nalgebra::Vector3;
/// let d = DifferentiatorConfig::new(1.0_f32, 0.0, 1).unwrap();
/// let a = DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap();
/// assert!(BangBangConfig::new(a, 2e-8, 1e-8, d).is_ok());
/// assert!(BangBangConfig::new(a, 1e-8, 2e-8, d).is_err()); // off above on: no hysteresis
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BangBangConfig<T: nalgebra::Scalar> {
    alloc: DipoleConfig<T>,
    on_threshold_t_s: T,
    off_threshold_t_s: T,
    diff: DifferentiatorConfig<T>,
}

impl<T: Real> BangBangConfig<T> {
    /// Rod limits (the bang level) and field guard; thresholds `0 ≤ off ≤ on` (T/s); differentiator.
    ///
    /// ```
    /// # use adcs_core::control::bdot_bang_bang::BangBangConfig;
    /// # use adcs_core::control::bdot::DifferentiatorConfig;
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// # let d = DifferentiatorConfig::new(1.0_f64, 0.0, 1).unwrap();
    /// # let a = DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap();
    /// assert!(BangBangConfig::new(a, -1.0, -2.0, d).is_err());
    /// ```
    pub fn new(
        alloc: DipoleConfig<T>,
        on_threshold_t_s: T,
        off_threshold_t_s: T,
        diff: DifferentiatorConfig<T>,
    ) -> Result<Self, ConfigError> {
        check::non_negative(on_threshold_t_s, "on_threshold_t_s")?;
        check::non_negative(off_threshold_t_s, "off_threshold_t_s")?;
        if off_threshold_t_s > on_threshold_t_s {
            return Err(ConfigError::Inconsistent(
                "off_threshold_t_s must not exceed on_threshold_t_s",
            ));
        }
        Ok(Self {
            alloc,
            on_threshold_t_s,
            off_threshold_t_s,
            diff,
        })
    }
}

/// State: differentiator and the three switches (`−1`, `0`, `+1`).
///
/// ```
/// let s = adcs_core::control::bdot_bang_bang::BangBangState::<f32>::default();
/// assert_eq!(s.switch, [0, 0, 0]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BangBangState<T: nalgebra::Scalar> {
    /// Differentiator memory.
    pub diff: DifferentiatorState<T>,
    /// Per-axis switch state: the sign of the commanded dipole.
    pub switch: [i8; 3],
}

impl<T: Real> Default for BangBangState<T> {
    fn default() -> Self {
        Self {
            diff: DifferentiatorState::default(),
            switch: [0; 3],
        }
    }
}

#[inline]
fn trigger<T: Real>(bdot: T, prev: i8, on: T, off: T) -> i8 {
    let a = bdot.abs();
    if a > on {
        if bdot > T::zero() { -1 } else { 1 }
    } else if a < off {
        0
    } else {
        prev
    }
}

#[inline]
fn level<T: Real>(s: i8, m: T) -> T {
    match s {
        1 => m,
        -1 => -m,
        _ => T::zero(),
    }
}

/// One step on one magnetometer sample. Never fails.
///
/// ```
/// use adcs_core::actuation::{dipole::DipoleConfig, MagSample};
/// use adcs_core::control::bdot::DifferentiatorConfig;
/// use adcs_core::control::bdot_bang_bang::{step, BangBangConfig, BangBangState};
/// use nalgebra::Vector3;
/// let cfg = BangBangConfig::new(DipoleConfig::new(Vector3::repeat(0.2_f64), 1e-7).unwrap(), 2e-8, 1e-8,
///     DifferentiatorConfig::new(1.0, 0.0, 1).unwrap()).unwrap();
/// let mut st = BangBangState::default();
/// let s = |x: f64| MagSample { b_field_b_t: Vector3::new(x, 3e-5, 0.0), valid: true };
/// step(&cfg, &mut st, &s(0.0));
/// let c = step(&cfg, &mut st, &s(1e-7));       // Ḃx = +1e-7 T/s > on
/// assert_eq!(c.dipole_b_am2, Vector3::new(-0.2, 0.0, 0.0));
/// ```
#[inline]
pub fn step<T: Real>(
    cfg: &BangBangConfig<T>,
    state: &mut BangBangState<T>,
    mag: &MagSample<T>,
) -> DipoleCommand<T> {
    let bdot = match differentiate_in_step(&cfg.diff, &mut state.diff, mag) {
        Ok(v) => v,
        Err(s) => {
            state.switch = [0; 3];
            return DipoleCommand::zero(s);
        }
    };
    if let Err(s) = field_norm2(&cfg.alloc, mag) {
        state.switch = [0; 3];
        return DipoleCommand::zero(s);
    }
    let (on, off) = (cfg.on_threshold_t_s, cfg.off_threshold_t_s);
    let [sx, sy, sz] = state.switch;
    let s = [
        trigger(bdot.x, sx, on, off),
        trigger(bdot.y, sy, on, off),
        trigger(bdot.z, sz, on, off),
    ];
    state.switch = s;
    let [nx, ny, nz] = s;
    let lim = cfg.alloc.max_dipole_b_am2();
    DipoleCommand {
        dipole_b_am2: Vector3::new(level(nx, lim.x), level(ny, lim.y), level(nz, lim.z)),
        status: Status::OK,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::dipole::realized_torque;
    use crate::actuation::dipole::tests::{v3, within};
    use crate::control::testkit::{ORBIT_RATE, dipole_field_i, rk4_rigid};
    use crate::math::vector::all_finite;
    use nalgebra::{Matrix3, UnitQuaternion};
    use proptest::prelude::*;

    fn cfg64() -> BangBangConfig<f64> {
        BangBangConfig::new(
            DipoleConfig::new(Vector3::new(0.2, 0.1, 0.3), 1e-7).unwrap(),
            2e-8,
            1e-8,
            DifferentiatorConfig::new(1.0, 0.0, 1).unwrap(),
        )
        .unwrap()
    }

    fn s(b: Vector3<f64>) -> MagSample<f64> {
        MagSample {
            b_field_b_t: b,
            valid: true,
        }
    }

    #[test]
    fn hysteresis_and_sign() {
        // Ḃx sequence (T/s): 3e-8 (on, m = −0.2), 1.5e-8 (in band: held), 5e-9 (off), 1.5e-8 (in band: stays
        // off), −3e-8 (on, m = +0.2). Exact values: the output is a level, no arithmetic.
        let cfg = cfg64();
        let mut st = BangBangState::default();
        let mut bx = 0.0;
        step(&cfg, &mut st, &s(Vector3::new(bx, 3e-5, 0.0)));
        for (d, expect) in [
            (3e-8, -0.2),
            (1.5e-8, -0.2),
            (5e-9, 0.0),
            (1.5e-8, 0.0),
            (-3e-8, 0.2),
        ] {
            bx += d;
            let c = step(&cfg, &mut st, &s(Vector3::new(bx, 3e-5, 0.0)));
            assert_eq!(c.dipole_b_am2.x, expect, "Ḃx = {d}");
            assert_eq!(c.dipole_b_am2.y, 0.0);
        }
        // A stale sample resets every switch.
        let c = step(
            &cfg,
            &mut st,
            &MagSample {
                b_field_b_t: Vector3::zeros(),
                valid: false,
            },
        );
        assert!(c.status.contains(Status::STALE) && st.switch == [0; 3]);
    }

    #[test]
    fn detumbles_and_energy_falls() {
        // Same tumble as the B-dot test, 0.5 s samples: energy must fall below 5 % within 2 orbits.
        // (Bang-bang keeps a limit cycle of the order of the threshold: on = 2e-8 T/s with |B| ≈ 3e-5 T is
        // ~7e-4 rad/s, whose energy is < 1e-3 of the initial one.)
        let jv = Vector3::new(0.03, 0.035, 0.01);
        let j = Matrix3::from_diagonal(&jv);
        let incl = 60f64.to_radians();
        let dt = 0.5;
        let cfg = BangBangConfig::new(
            DipoleConfig::new(Vector3::repeat(0.05), 1e-7).unwrap(),
            2e-8,
            1e-8,
            DifferentiatorConfig::new(dt, 2.0, 1).unwrap(),
        )
        .unwrap();
        let mut st = BangBangState::default();
        let mut q = UnitQuaternion::identity();
        let mut w = Vector3::new(0.1, -0.08, 0.12);
        let e0 = 0.5 * w.dot(&(j * w));
        let n = (2.0 * 2.0 * core::f64::consts::PI / ORBIT_RATE / dt) as usize;
        for i in 0..n {
            let b_b = q.inverse_transform_vector(&dipole_field_i(i as f64 * dt, incl));
            let m = step(&cfg, &mut st, &s(b_b)).dipole_b_am2;
            rk4_rigid(&j, &mut q, &mut w, &realized_torque(&m, &b_b), dt);
        }
        let r = 0.5 * w.dot(&(j * w)) / e0;
        assert!(r < 5e-2, "ratio {r}");
    }

    #[test]
    fn f32_matches_f64_levels() {
        // The output is a level: f32 and f64 must agree exactly for Ḃ well away from the thresholds.
        let c32 = BangBangConfig::new(
            DipoleConfig::new(Vector3::new(0.2_f32, 0.1, 0.3), 1e-7).unwrap(),
            2e-8,
            1e-8,
            DifferentiatorConfig::new(1.0, 0.0, 1).unwrap(),
        )
        .unwrap();
        let c64 = cfg64();
        let (mut a, mut b) = (BangBangState::default(), BangBangState::default());
        let b0 = Vector3::new(1e-5, 2e-5, -1e-5);
        let b1 = b0 + Vector3::new(1e-7, -1e-7, 5e-9);
        step(&c64, &mut a, &s(b0));
        let r64 = step(&c64, &mut a, &s(b1)).dipole_b_am2;
        let m = |v: Vector3<f64>| MagSample {
            b_field_b_t: v.cast::<f32>(),
            valid: true,
        };
        step(&c32, &mut b, &m(b0));
        let r32 = step(&c32, &mut b, &m(b1)).dipole_b_am2;
        assert_eq!(r64.cast::<f32>(), r32);
        assert_eq!(r64, Vector3::new(-0.2, 0.1, 0.0));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_finite_and_limited(b0 in v3(), b1 in v3(), valid in any::<[bool; 2]>()) {
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = BangBangConfig::new(DipoleConfig::new(lim, 1e-7).unwrap(), 2e-8, 1e-8,
                DifferentiatorConfig::new(1.0, 1.0, 1).unwrap()).unwrap();
            let mut st = BangBangState::default();
            for (b, v) in [b0, b1].iter().zip(valid.iter()) {
                let c = step(&cfg, &mut st, &MagSample { b_field_b_t: *b, valid: *v });
                prop_assert!(within(&c.dipole_b_am2, &lim));
                if !*v || !all_finite(b) {
                    prop_assert!(c.dipole_b_am2 == Vector3::zeros());
                }
            }
        }
    }
}
