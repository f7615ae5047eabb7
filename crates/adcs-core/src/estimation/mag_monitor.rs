//! Magnetometer health monitor (FDIR): declares the magnetometer failed when the magnitude it reads
//! disagrees with the on-board field model for a persistence time, or when its output is frozen.
//!
//! Not from the seeds (seed B §B.5 assumes a working magnetometer for the dipole law (5)); it is the
//! detection half of the magnetometer fault handling in [`crate::app::step`], whose isolation half takes the
//! samples away from the estimator and the laws and raises the mode manager's sensor fault (SAFE, rods
//! off: every law of this library needs the body-frame field to make a torque).
//!
//! * **Magnitude test** (attitude-independent): residual `r = | |B_meas| − |B_ref| |` against
//!   `τ = τ_abs + τ_rel |B_ref|`, with `|B_ref|` the on-board IGRF magnitude at the spacecraft position
//!   (a rotation does not change a vector's norm, so no attitude is needed). `r > τ` adds one to a count,
//!   `r ≤ τ` resets it; a count reaching `persistence_cycles` declares the failure. `τ_abs` covers the
//!   sensor noise and the on-board model's truncation and age (IGRF degree 10 leaves ~0.1 µT in LEO), and
//!   `τ_rel` the calibration's scale error. This catches a dead sensor (reads zero), a lost scale factor,
//!   saturation, a large offset, and a torquer left on during the measurement window. A single dead axis
//!   is caught only while that axis carries a large share of the field: `|B_k| > 0.53 |B|` with
//!   `τ_rel = 0.1` and `τ_abs = 5 %` of `|B|` (from `1 − √(1 − f) > τ_rel + τ_abs/|B|`, `f = B_k²/|B|²`);
//!   the field turns in the body along the orbit, so it does sooner or later. A pure misalignment is
//!   invisible to a magnitude test.
//! * **Frozen test**: a healthy magnetometer's samples always differ by noise, so `frozen_cycles`
//!   consecutive bit-identical samples (a hung interface, a latched ADC) declare the failure.
//!
//! A declared failure is **latched** until [`MagMonitorState::clear`] (a ground command). A missing or
//! non-finite sample changes no count (`STALE`); without a field model (no position) the magnitude count
//! is held (`REFERENCE_INVALID`) and only the frozen test runs.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::estimation::fdir::{RepeatCount, check_cycles, persist};
use crate::math::vector::{all_finite, norm};
use crate::sample::Status;
use nalgebra::Vector3;

/// Validated monitor configuration.
///
/// ```
/// use adcs_core::estimation::mag_monitor::MagMonitorConfig;
/// // 2 µT floor, 10 % of |B|, 3 s at 10 Hz, frozen for 5 s.
/// assert!(MagMonitorConfig::new(2e-6_f32, 0.1, 30, 50).is_ok());
/// assert!(MagMonitorConfig::new(2e-6_f32, 0.1, 30, 1).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MagMonitorConfig<T: nalgebra::Scalar> {
    abs_tol_t: T,
    rel_tol: T,
    persistence_cycles: u16,
    frozen_cycles: u16,
}

impl<T: Real> MagMonitorConfig<T> {
    /// The absolute threshold `τ_abs` (T, in `[1e-9, 1e-3]`), the relative one `τ_rel` (in `[0, 0.99]`:
    /// a sensor reading zero must always fail), the persistence of the magnitude test in cycles
    /// (`[1, 10000]`) and the number of identical samples that make a frozen output (`[2, 10000]`).
    ///
    /// ```
    /// use adcs_core::estimation::mag_monitor::MagMonitorConfig;
    /// assert!(MagMonitorConfig::new(0.0_f64, 0.1, 30, 50).is_err());
    /// assert!(MagMonitorConfig::new(2e-6_f64, 0.1, 0, 50).is_err());
    /// ```
    pub fn new(
        abs_tol_t: T,
        rel_tol: T,
        persistence_cycles: u16,
        frozen_cycles: u16,
    ) -> Result<Self, ConfigError> {
        check::in_range(
            abs_tol_t,
            T::lit(1e-9),
            T::lit(1e-3),
            "abs_tol_t",
            "[1e-9, 1e-3]",
        )?;
        check::in_range(rel_tol, T::zero(), T::lit(0.99), "rel_tol", "[0, 0.99]")?;
        check_cycles(persistence_cycles, frozen_cycles)?;
        Ok(Self {
            abs_tol_t,
            rel_tol,
            persistence_cycles,
            frozen_cycles,
        })
    }
}

/// Why the magnetometer was declared failed (the `u8` value is stable for logs).
///
/// ```
/// use adcs_core::estimation::mag_monitor::MagFault;
/// assert_eq!(MagFault::Frozen as u8, 2);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum MagFault {
    /// Healthy.
    #[default]
    None = 0,
    /// The magnitude disagreed with the field model for the persistence time.
    Magnitude = 1,
    /// The output repeated bit for bit for `frozen_cycles` samples.
    Frozen = 2,
}

/// Monitor state: the counts, the previous sample and the latched verdict.
///
/// ```
/// let s = adcs_core::estimation::mag_monitor::MagMonitorState::<f32>::default();
/// assert!(!s.failed());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MagMonitorState<T: nalgebra::Scalar> {
    pub(crate) magnitude_count: u16,
    pub(crate) frozen: RepeatCount<T>,
    pub(crate) fault: MagFault,
}

impl<T: Real> Default for MagMonitorState<T> {
    fn default() -> Self {
        Self {
            magnitude_count: 0,
            frozen: RepeatCount::new(),
            fault: MagFault::None,
        }
    }
}

impl<T: Real> MagMonitorState<T> {
    /// The latched verdict.
    ///
    /// ```
    /// # use adcs_core::estimation::mag_monitor::MagMonitorState;
    /// assert!(!MagMonitorState::<f64>::default().failed());
    /// ```
    pub fn failed(&self) -> bool {
        self.fault != MagFault::None
    }

    /// The cause of the latched verdict ([`MagFault::None`] while healthy).
    ///
    /// ```
    /// # use adcs_core::estimation::mag_monitor::{MagFault, MagMonitorState};
    /// assert_eq!(MagMonitorState::<f64>::default().fault(), MagFault::None);
    /// ```
    pub fn fault(&self) -> MagFault {
        self.fault
    }

    /// Evidence is pending against the sensor: a magnitude count running, or the last two samples
    /// bit-identical (a gyro monitor judging against this magnetometer holds its own count meanwhile).
    ///
    /// ```
    /// # use adcs_core::estimation::mag_monitor::MagMonitorState;
    /// assert!(!MagMonitorState::<f64>::default().pending());
    /// ```
    pub fn pending(&self) -> bool {
        self.magnitude_count > 0 || self.frozen.identical() >= 2
    }

    /// Clears the verdict and the counts (ground command after a repair or a false alarm).
    ///
    /// ```
    /// # use adcs_core::estimation::mag_monitor::MagMonitorState;
    /// let mut s = MagMonitorState::<f32>::default();
    /// s.clear();
    /// assert!(!s.failed());
    /// ```
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

/// One cycle's evidence.
///
/// ```
/// use adcs_core::estimation::mag_monitor::MagMonitorInput;
/// let i = MagMonitorInput { mag_b_t: Some(nalgebra::Vector3::new(2e-5_f32, 0.0, -3e-5)),
///     b_ref_norm_t: Some(3.6e-5) };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MagMonitorInput<T: nalgebra::Scalar> {
    /// The calibrated sample, body axes, T; `None` if not read.
    pub mag_b_t: Option<Vector3<T>>,
    /// `|B|` of the on-board field model at the spacecraft position, T; `None` without a position.
    pub b_ref_norm_t: Option<T>,
}

/// Verdict of one step.
///
/// ```
/// use adcs_core::estimation::mag_monitor::{MagFault, MagMonitorOutput};
/// let o = MagMonitorOutput { failed: false, newly_failed: false, fault: MagFault::None,
///     status: adcs_core::control::Status::OK };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MagMonitorOutput {
    /// Latched verdict after this step.
    pub failed: bool,
    /// Declared by this step.
    pub newly_failed: bool,
    /// Its cause.
    pub fault: MagFault,
    /// `SENSOR_FAILED` once failed; `STALE` if the sample could not be used; `REFERENCE_INVALID` if the
    /// magnitude test could not run.
    pub status: Status,
}

/// One monitor step (module doc).
///
/// ```
/// use adcs_core::estimation::mag_monitor::*;
/// use nalgebra::Vector3;
/// let cfg = MagMonitorConfig::new(2e-6_f64, 0.1, 3, 50).unwrap();
/// let mut st = MagMonitorState::default();
/// // A dead sensor reads (almost) nothing where the model says 36 µT: failed on the third cycle.
/// let mut out = None;
/// for k in 0..3 {
///     let b = Vector3::new(1e-9 * k as f64, 0.0, 0.0);
///     out = Some(step(&cfg, &mut st, &MagMonitorInput { mag_b_t: Some(b), b_ref_norm_t: Some(3.6e-5) }));
/// }
/// let out = out.unwrap();
/// assert!(out.failed && out.newly_failed);
/// assert_eq!(out.fault, MagFault::Magnitude);
/// ```
pub fn step<T: Real>(
    cfg: &MagMonitorConfig<T>,
    st: &mut MagMonitorState<T>,
    input: &MagMonitorInput<T>,
) -> MagMonitorOutput {
    let was_failed = st.failed();
    let mut status = Status::OK;
    match input.mag_b_t {
        Some(b) if !was_failed && all_finite(&b) => {
            // Frozen: bit-identical to the previous sample (`==` on floats; ±0 compare equal, which
            // only matters for a sensor reading exact zeros, which the magnitude test catches anyway).
            if st.frozen.update(&b) >= cfg.frozen_cycles {
                st.fault = MagFault::Frozen;
            }
            match input.b_ref_norm_t {
                Some(r) if r.is_finite() && r > T::zero() => {
                    // An overflowed norm (finite but absurd readings) is not `<=` any threshold: it
                    // counts as inconsistent, as such a reading should.
                    let consistent = (norm(&b) - r).abs() <= cfg.abs_tol_t + cfg.rel_tol * r;
                    persist(&mut st.magnitude_count, !consistent);
                    if st.magnitude_count >= cfg.persistence_cycles && st.fault == MagFault::None {
                        st.fault = MagFault::Magnitude;
                    }
                }
                _ => status |= Status::REFERENCE_INVALID,
            }
        }
        _ if was_failed => {}
        _ => status |= Status::STALE,
    }
    let failed = st.failed();
    if failed {
        status |= Status::SENSOR_FAILED;
    }
    MagMonitorOutput {
        failed,
        newly_failed: failed && !was_failed,
        fault: st.fault,
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn cfg<T: Real>() -> MagMonitorConfig<T> {
        MagMonitorConfig::new(T::lit(2e-6), T::lit(0.1), 30, 50).unwrap()
    }

    fn input<T: Real>(b: [f64; 3], r: Option<f64>) -> MagMonitorInput<T> {
        MagMonitorInput {
            mag_b_t: Some(Vector3::new(T::lit(b[0]), T::lit(b[1]), T::lit(b[2]))),
            b_ref_norm_t: r.map(T::lit),
        }
    }

    /// A sample of a 40 µT field turning slowly, with a deterministic ±0.3 µT "noise".
    fn healthy(k: u32) -> [f64; 3] {
        let a = 1e-3 * f64::from(k);
        let n = 3e-7 * if k.is_multiple_of(3) { 1.0 } else { -0.5 };
        [4e-5 * a.cos() + n, 4e-5 * a.sin(), n]
    }

    fn healthy_sensor_never_fails<T: Real>() {
        let (c, mut st) = (cfg::<T>(), MagMonitorState::<T>::default());
        // The model is 9 % high: within the 10 % scale tolerance plus 2 µT.
        for k in 0..20_000 {
            let out = step(&c, &mut st, &input::<T>(healthy(k), Some(4.36e-5)));
            assert!(!out.failed, "cycle {k}");
            assert!(out.status.is_ok());
        }
    }

    #[test]
    fn healthy_sensor_within_tolerance_never_fails_f32_f64() {
        healthy_sensor_never_fails::<f32>();
        healthy_sensor_never_fails::<f64>();
    }

    #[test]
    fn dead_sensor_fails_after_the_persistence_and_stays_latched() {
        let (c, mut st) = (cfg::<f64>(), MagMonitorState::default());
        // Zero with changing noise (not frozen): residual 40 µT ≫ 2 µT + 4 µT.
        for k in 1..30 {
            let out = step(
                &c,
                &mut st,
                &input([1e-9 * f64::from(k), 0.0, 0.0], Some(4e-5)),
            );
            assert!(!out.failed, "cycle {k}");
        }
        let out = step(&c, &mut st, &input([0.0; 3], Some(4e-5)));
        assert!(out.failed && out.newly_failed);
        assert_eq!(out.fault, MagFault::Magnitude);
        assert!(out.status.contains(Status::SENSOR_FAILED));
        // Latched: a good sample afterwards changes nothing; the ground command clears it.
        let out = step(&c, &mut st, &input(healthy(0), Some(4e-5)));
        assert!(out.failed && !out.newly_failed);
        st.clear();
        assert!(!st.failed());
    }

    #[test]
    fn lost_scale_factor_is_caught_by_magnitude() {
        let (c, mut st) = (cfg::<f32>(), MagMonitorState::default());
        let mut out = None;
        for k in 0..30 {
            let b = healthy(k).map(|x| 0.7 * x);
            out = Some(step(&c, &mut st, &input(b, Some(4e-5))));
        }
        assert_eq!(out.unwrap().fault, MagFault::Magnitude);
    }

    #[test]
    fn frozen_output_fails_after_frozen_cycles_even_without_a_model() {
        let (c, mut st) = (cfg::<f64>(), MagMonitorState::default());
        // A plausible magnitude (the magnitude test passes) but the same bits every cycle.
        let b = healthy(7);
        for k in 1..50 {
            let out = step(&c, &mut st, &input(b, None));
            assert!(!out.failed, "sample {k}");
            assert!(out.status.contains(Status::REFERENCE_INVALID));
        }
        let out = step(&c, &mut st, &input(b, None));
        assert!(out.newly_failed);
        assert_eq!(out.fault, MagFault::Frozen);
    }

    #[test]
    fn an_intermittent_disagreement_restarts_the_count() {
        let (c, mut st) = (cfg::<f64>(), MagMonitorState::default());
        for k in 0..1000 {
            // 29 bad samples, then a good one: never 30 in a row.
            let b = if k % 30 == 29 {
                healthy(k)
            } else {
                healthy(k).map(|x| 0.5 * x)
            };
            assert!(!step(&c, &mut st, &input(b, Some(4e-5))).failed, "{k}");
        }
    }

    #[test]
    fn degenerate_missing_or_garbage_evidence_changes_nothing() {
        let (c, mut st) = (cfg::<f64>(), MagMonitorState::default());
        for k in 0..29 {
            step(
                &c,
                &mut st,
                &input([1e-9 * f64::from(k), 0.0, 0.0], Some(4e-5)),
            );
        }
        // 29 counts: a 30th bad sample fails it. Unusable samples neither count nor reset.
        for bad in [
            MagMonitorInput {
                mag_b_t: None,
                b_ref_norm_t: Some(4e-5),
            },
            input([f64::NAN, 0.0, 0.0], Some(4e-5)),
            input([0.0, f64::INFINITY, 0.0], Some(4e-5)),
        ] {
            let out = step(&c, &mut st, &bad);
            assert!(!out.failed);
            assert!(out.status.contains(Status::STALE));
        }
        // Without a model (or a garbage one) the magnitude count is held, not reset.
        for r in [None, Some(f64::NAN), Some(-1.0), Some(0.0)] {
            let out = step(&c, &mut st, &input(healthy(1), r));
            assert!(!out.failed && out.status.contains(Status::REFERENCE_INVALID));
        }
        assert!(step(&c, &mut st, &input([2e-9, 0.0, 0.0], Some(4e-5))).failed);
    }

    #[test]
    fn config_rejects_bad_fields() {
        for (r, field) in [
            (MagMonitorConfig::new(0.0, 0.1, 30, 50), "abs_tol_t"),
            (MagMonitorConfig::new(f64::NAN, 0.1, 30, 50), "abs_tol_t"),
            (MagMonitorConfig::new(2e-6, -0.1, 30, 50), "rel_tol"),
            (MagMonitorConfig::new(2e-6, 1.0, 30, 50), "rel_tol"),
            (
                MagMonitorConfig::new(2e-6, 0.1, 10_001, 50),
                "persistence_cycles",
            ),
            (MagMonitorConfig::new(2e-6, 0.1, 30, 1), "frozen_cycles"),
        ] {
            let e = r.unwrap_err();
            assert!(
                format!("{e:?}").contains(field),
                "{e:?} should name {field}"
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        /// Any bits: no panic, the verdict only ever turns on, and a finite sample whose magnitude
        /// matches a valid model is never declared failed by the magnitude test.
        #[test]
        fn any_bits_monotone_and_consistent_samples_kept(
            b in prop::array::uniform3(any::<f64>()),
            r in any::<f64>(),
            prior in any::<bool>(),
        ) {
            let c = cfg::<f64>();
            let mut st = MagMonitorState {
                magnitude_count: 29,
                frozen: RepeatCount::new(),
                fault: if prior { MagFault::Frozen } else { MagFault::None },
            };
            let out = step(&c, &mut st, &input(b, Some(r)));
            prop_assert!(out.failed || !prior);
            let v = Vector3::from(b);
            if !prior && all_finite(&v) && r.is_finite() && r > 0.0
                && (v.norm() - r).abs() <= 2e-6 + 0.1 * r {
                prop_assert!(!out.failed);
            }
        }
    }
}
