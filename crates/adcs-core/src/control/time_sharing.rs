//! Implements magnetometer/torquer time-sharing: the magnetometer sees the torquer rods' own field, so each
//! control cycle of `period_steps` flight-software steps starts with a measurement window of
//! `off_steps` steps with every rod off. The last step of the window (after `off_steps − 1` steps for
//! the rod field to decay) gives the one **clean** sample of the cycle; the B-dot laws are stepped on
//! clean samples only, with `dt_s` = [`TimeSharingConfig::sample_interval_s`]. During the rest of the cycle
//! the last command is applied. (Standard practice for magnetometer-based detumbling, e.g. Markley &
//! Crassidis 2014 ch. 7; the duty loss is `off_steps/period_steps`.)
//!
//! ```text
//! step in cycle:  0   1  ..  off−1 | off  ..  period−1
//! rods:           off off    off   | on        on
//! sample:         -   -      CLEAN | -         -
//! ```
//!
//! Integer logic only; [`gate`] applies the phase to any dipole command.

use crate::Real;
use crate::actuation::DipoleCommand;
use crate::error::{ConfigError, check};
use crate::sample::Status;

/// Validated cycle.
///
/// ```
/// use adcs_core::control::time_sharing::TimeSharingConfig;
/// let c = TimeSharingConfig::new(10, 2, 0.1_f32).unwrap();
/// assert!((c.sample_interval_s() - 1.0).abs() < 1e-6);
/// assert!(TimeSharingConfig::new(10, 10, 0.1_f32).is_err()); // no actuation left
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeSharingConfig<T: nalgebra::Scalar> {
    period_steps: u32,
    off_steps: u32,
    sample_interval_s: T,
}

impl<T: Real> TimeSharingConfig<T> {
    /// `period_steps ≥ 2`, `1 ≤ off_steps < period_steps`, flight-software step `fsw_dt_s > 0`.
    ///
    /// ```
    /// # use adcs_core::control::time_sharing::TimeSharingConfig;
    /// assert!(TimeSharingConfig::new(10, 0, 0.1_f64).is_err());
    /// ```
    pub fn new(period_steps: u32, off_steps: u32, fsw_dt_s: T) -> Result<Self, ConfigError> {
        check::positive(fsw_dt_s, "fsw_dt_s")?;
        if period_steps < 2 {
            return Err(ConfigError::OutOfRange {
                field: "period_steps",
                allowed: "[2, 2^32)",
            });
        }
        if off_steps < 1 || off_steps >= period_steps {
            return Err(ConfigError::OutOfRange {
                field: "off_steps",
                allowed: "[1, period_steps)",
            });
        }
        let sample_interval_s = fsw_dt_s * T::lit(f64::from(period_steps));
        Ok(Self {
            period_steps,
            off_steps,
            sample_interval_s: check::positive(sample_interval_s, "fsw_dt_s")?,
        })
    }

    /// Interval between clean samples, s: the `dt_s` of the B-dot differentiator.
    ///
    /// ```
    /// # use adcs_core::control::time_sharing::TimeSharingConfig;
    /// assert_eq!(TimeSharingConfig::new(4, 1, 0.25_f64).unwrap().sample_interval_s(), 1.0);
    /// ```
    pub fn sample_interval_s(&self) -> T {
        self.sample_interval_s
    }
}

/// Position in the cycle.
///
/// ```
/// let s = adcs_core::control::time_sharing::TimeSharingState::default();
/// assert_eq!(s.step_in_cycle, 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct TimeSharingState {
    /// Step index within the current cycle, `0..period_steps`.
    pub step_in_cycle: u32,
}

/// What this flight-software step may do.
///
/// ```
/// let p = adcs_core::control::time_sharing::Phase { torquers_enabled: false, sample_clean: true };
/// assert!(p.sample_clean);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Phase {
    /// Rods may be driven this step.
    pub torquers_enabled: bool,
    /// This step's magnetometer sample is clean (step the B-dot law on it).
    pub sample_clean: bool,
}

/// Returns this step's phase and advances the cycle. Never fails.
///
/// ```
/// use adcs_core::control::time_sharing::{step, TimeSharingConfig, TimeSharingState};
/// let cfg = TimeSharingConfig::new(4, 2, 0.1_f32).unwrap();
/// let mut st = TimeSharingState::default();
/// let p: Vec<(bool, bool)> = (0..5).map(|_| { let p = step(&cfg, &mut st); (p.torquers_enabled, p.sample_clean) }).collect();
/// assert_eq!(p, [(false, false), (false, true), (true, false), (true, false), (false, false)]);
/// ```
#[inline]
pub fn step<T: Real>(cfg: &TimeSharingConfig<T>, state: &mut TimeSharingState) -> Phase {
    // A corrupted counter (beyond the period) restarts the cycle rather than misbehaving.
    let k = if state.step_in_cycle < cfg.period_steps {
        state.step_in_cycle
    } else {
        0
    };
    let phase = Phase {
        torquers_enabled: k >= cfg.off_steps,
        sample_clean: k + 1 == cfg.off_steps,
    };
    let next = k + 1;
    state.step_in_cycle = if next >= cfg.period_steps { 0 } else { next };
    phase
}

/// Applies the phase: outside the actuation part the command is zero with `MEASURING`.
///
/// ```
/// use adcs_core::actuation::DipoleCommand;
/// use adcs_core::control::{time_sharing::{gate, Phase}, Status};
/// use nalgebra::Vector3;
/// let cmd = DipoleCommand { dipole_b_am2: Vector3::new(0.1_f32, 0.0, 0.0), status: Status::OK };
/// let off = gate(&Phase { torquers_enabled: false, sample_clean: false }, &cmd);
/// assert!(off.dipole_b_am2 == Vector3::zeros() && off.status.contains(Status::MEASURING));
/// ```
#[inline]
pub fn gate<T: Real>(phase: &Phase, cmd: &DipoleCommand<T>) -> DipoleCommand<T> {
    if phase.torquers_enabled {
        *cmd
    } else {
        DipoleCommand::zero(cmd.status | Status::MEASURING)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::dipole::DipoleConfig;
    use crate::actuation::dipole::tests::v3;
    use crate::control::bdot::{self, BdotConfig, BdotState, DifferentiatorConfig};
    use crate::sample::MagSample;
    use nalgebra::Vector3;
    use proptest::prelude::*;

    #[test]
    fn bdot_sees_only_clean_samples() {
        // The magnetometer reads B + 1e-4·m (the rods' own field, 1e-4 T per A·m², far above B-dot's
        // signal). Time-shared at 10 steps with 2 off, B-dot receives only clean samples: its Ḃ must equal
        // the true field's rate (1e-8 T/s along x) to 1e-20 T/s even while the rods are driven. Fed every
        // sample instead, the rod field corrupts Ḃ by ~1e-4·0.1/0.1 s, which the last check shows.
        let fsw_dt = 0.1;
        let ts = TimeSharingConfig::new(10, 2, fsw_dt).unwrap();
        let cfg = BdotConfig::new(
            1e-3,
            DipoleConfig::new(Vector3::repeat(0.1), 1e-7).unwrap(),
            DifferentiatorConfig::new(ts.sample_interval_s(), 0.0, 0).unwrap(),
        )
        .unwrap();
        let truth = |t: f64| Vector3::new(1e-5 + 1e-8 * t, 2e-5, -1e-5);
        let mut st = TimeSharingState::default();
        let mut bst = BdotState::default();
        let mut held = DipoleCommand::zero(Status::NOT_READY);
        let mut applied = Vector3::zeros();
        let mut clean_seen = 0;
        for k in 0..200 {
            let t = k as f64 * fsw_dt;
            let meas = truth(t) + applied * 1e-4;
            let p = step(&ts, &mut st);
            if p.sample_clean {
                assert_eq!(applied, Vector3::zeros(), "sample taken with rods on");
                held = bdot::step(
                    &cfg,
                    &mut bst,
                    &MagSample {
                        b_field_b_t: meas,
                        valid: true,
                    },
                );
                clean_seen += 1;
                if clean_seen >= 2 {
                    assert!((bst.diff.bdot_b_t_s - Vector3::new(1e-8, 0.0, 0.0)).norm() < 1e-20);
                }
            }
            applied = gate(&p, &held).dipole_b_am2;
        }
        assert_eq!(clean_seen, 20);
        assert!(held.dipole_b_am2.norm() > 0.0);
        // Without time-sharing: Ḃ from a sample with rods on is off by the rod field.
        let mut bad = BdotState::default();
        let c = DifferentiatorConfig::new(fsw_dt, 0.0, 0).unwrap();
        let _ = bdot::differentiate(
            &c,
            &mut bad.diff,
            &MagSample {
                b_field_b_t: truth(0.0),
                valid: true,
            },
        );
        let d = bdot::differentiate(
            &c,
            &mut bad.diff,
            &MagSample {
                b_field_b_t: truth(0.1) + held.dipole_b_am2 * 1e-4,
                valid: true,
            },
        )
        .unwrap();
        assert!((d - Vector3::new(1e-8, 0.0, 0.0)).norm() > 1e-6);
    }

    #[test]
    fn duty_and_corrupted_counter() {
        let ts = TimeSharingConfig::new(5, 2, 0.2_f32).unwrap();
        let mut st = TimeSharingState {
            step_in_cycle: 1000,
        };
        let p = step(&ts, &mut st);
        assert!(!p.torquers_enabled && !p.sample_clean && st.step_in_cycle == 1);
        let on = (0..100)
            .filter(|_| step(&ts, &mut st).torquers_enabled)
            .count();
        assert_eq!(on, 60);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn gate_any_bits(m in v3(), on in any::<bool>(),
                         (period, off) in (2u32..50).prop_flat_map(|p| (Just(p), 1..p)), k in any::<u32>()) {
            let ts = TimeSharingConfig::new(period, off, 0.1_f32).unwrap();
            let mut st = TimeSharingState { step_in_cycle: k };
            let p = step(&ts, &mut st);
            prop_assert!(st.step_in_cycle < period);
            prop_assert!(!(p.sample_clean && p.torquers_enabled));
            // Gating never invents a command; with rods off it is exactly zero.
            let cmd = DipoleCommand { dipole_b_am2: m, status: Status::OK };
            let g = gate(&Phase { torquers_enabled: on, sample_clean: false }, &cmd);
            if !on { prop_assert!(g.dipole_b_am2 == Vector3::zeros()); }
        }
    }
}
