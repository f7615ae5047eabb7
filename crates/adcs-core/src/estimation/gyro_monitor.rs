//! Gyro health monitor (FDIR): declares the gyro failed when its rate disagrees with the rate the
//! magnetometer sees, or when its output is frozen; while failed, the magnetometer-derived rate stands in.
//!
//! Not from the seeds. The independent witness is the gyro-less rate of [`super::gyroless_rate`]:
//! successive field samples give the body rate perpendicular to the field, `ω⊥ = (Ḃ × B)/|B|²`, without
//! any attitude. The monitor runs that chord estimate (unfiltered) on every magnetometer sample, so that
//! its witness is warm when the gyro dies.
//!
//! * **Consistency test**: per cycle the residual `e = P(ω_gyro − ω⊥,mag)`, with `P = I − b̂b̂ᵀ` the
//!   projection perpendicular to the field (the only part the magnetometer sees), is low-passed,
//!   `ē ← ē + k(e − ē)`, and `|ē|` compared with `τ = τ_abs + τ_rel |P ω_gyro| + |ω_gyro|² dt/2` (the
//!   last term the chord's own error, first order in the turn per cycle). `|ē| > τ` adds one to a
//!   count, `|ē| ≤ τ` resets it; a count reaching `persistence_cycles` declares the failure. Filtering
//!   the residual, not the two rates apart, keeps a healthy gyro's residual at the witness's noise
//!   whatever the rate (a filtered rate lags a tumble). `τ_abs` covers that noise (magnetometer noise
//!   differenced over one cycle, then low-passed), the field's own turn along the orbit (≈ 2e-3 rad/s)
//!   and the gyro's uncorrected bias; `τ_rel` its scale error. Above `|ω_gyro| dt = 1 rad` per cycle the
//!   chord is not judged at all (it aliases at π). The count is also held while the magnetometer's own
//!   monitor has evidence pending against it ([`GyroMonitorInput::mag_pending`]): a failing magnetometer
//!   must not get a healthy gyro declared failed. It catches a dead gyro (reads zero or noise) or a sign or axis
//!   error while the spacecraft turns faster than about `τ_abs`, a scale factor far off, and a frozen
//!   output once the true rate has moved away from it. Below `τ_abs` a dead gyro cannot be told from a
//!   slow spin: that is the test's floor.
//! * **Frozen test**: a healthy gyro's samples always differ by noise; `frozen_cycles` consecutive
//!   bit-identical samples declare the failure.
//! * **Silence**: `persistence_cycles` consecutive cycles without a usable gyro sample (missing,
//!   non-finite: a hung bus) declare it failed, so that the substitute takes over.
//!
//! * **Beyond the range** ([`GyroMonitorInput::over_range`], a saturated gyro): the sample is not judged
//!   at all. A saturated axis reads full scale whatever the true rate (inconsistent with the witness,
//!   and bit-identical from cycle to cycle), yet the gyro is healthy and must be trusted again once the
//!   rate is back in range; the sensor answers, so it is not silent either. The counts are held
//!   (`STALE`) and the witness keeps running.
//!
//! A declared failure is **latched** until [`GyroMonitorState::clear`] (a ground command). A missing or
//! non-finite gyro sample, or a cycle whose witness is not ready, changes no consistency count
//! (`STALE`). The witness is ready after `⌈3/k⌉ + 1` consecutive usable field samples (the first gives no
//! chord; the residual filter has then come within 5 % of a constant input). A gap in the field samples
//! restarts the chord and the warm-up; the substitute rate stays available (held, then updated again)
//! through gaps shorter than the warm-up.
//!
//! While failed, [`GyroMonitorOutput::substitute_rate_b_rad_s`] is the witness `ω⊥` low-passed with the
//! same `k` (the component along the field is unobserved: zero; a tumble's turning `ω⊥` is attenuated
//! by the filter, a slow rate is not). That is enough for the B-dot family, whose torque `m × B` cannot
//! act along the field either, and a lower bound of `|ω|` for the mode manager's rate tests.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::estimation::fdir::{RepeatCount, check_cycles, persist};
use crate::estimation::gyroless_rate::{self, GyrolessConfig, GyrolessState, GyrolessStatus};
use crate::math::{lin3, vector::all_finite, vector::norm};
use crate::sample::Status;
use nalgebra::Vector3;

/// The named parameters of a [`GyroMonitorConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroMonitorParams<T> {
    /// Cycle period, s, `> 0`.
    pub dt_s: T,
    /// Smallest usable field magnitude for the witness, T, `> 0`.
    pub min_field_t: T,
    /// Low-pass gain `k` of the residual and of the substitute rate, in `(0, 1]`.
    pub smoothing: T,
    /// Absolute threshold `τ_abs`, rad/s, in `[1e-4, 1]`.
    pub abs_tol_rad_s: T,
    /// Relative threshold `τ_rel`, in `[0, 0.99]` (a gyro reading zero while turning must fail).
    pub rel_tol: T,
    /// Persistence of the consistency and silence tests, cycles, in `[1, 10000]`.
    pub persistence_cycles: u16,
    /// Consecutive bit-identical samples that make a frozen output, in `[2, 10000]`.
    pub frozen_cycles: u16,
}

/// Validated monitor configuration.
///
/// ```
/// use adcs_core::estimation::gyro_monitor::{GyroMonitorConfig, GyroMonitorParams};
/// use adcs_core::error::ConfigError;
/// // 10 Hz, 1 µT field floor, low-pass 0.05; 0.06 rad/s + 25 %, 5 s; frozen for 5 s.
/// let p = GyroMonitorParams { dt_s: 0.1_f32, min_field_t: 1e-6, smoothing: 0.05, abs_tol_rad_s: 0.06,
///     rel_tol: 0.25, persistence_cycles: 50, frozen_cycles: 50 };
/// // The witness is ready after ⌈3/k⌉ = 60 chords, i.e. 61 consecutive field samples.
/// assert_eq!(GyroMonitorConfig::new(p).unwrap().warmup_cycles(), 60);
/// assert_eq!(GyroMonitorConfig::new(GyroMonitorParams { rel_tol: 1.0, ..p }),
///     Err(ConfigError::OutOfRange { field: "rel_tol", allowed: "[0, 0.99]" }));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroMonitorConfig<T: Real> {
    witness: GyrolessConfig<T>,
    smoothing: T,
    abs_tol_rad_s: T,
    rel_tol: T,
    persistence_cycles: u16,
    frozen_cycles: u16,
    warmup_cycles: u16,
    half_dt_s: T,
    /// `dt²`: a turn `|ω| dt` above 1 rad per cycle is not judged.
    turn_limit_s2: T,
}

impl<T: Real> GyroMonitorConfig<T> {
    /// Checks every field of [`GyroMonitorParams`] against its documented range; the error names the
    /// field.
    ///
    /// ```
    /// use adcs_core::estimation::gyro_monitor::{GyroMonitorConfig, GyroMonitorParams};
    /// use adcs_core::error::ConfigError;
    /// let p = GyroMonitorParams { dt_s: 0.1_f64, min_field_t: 1e-6, smoothing: 0.05, abs_tol_rad_s: 0.06,
    ///     rel_tol: 0.25, persistence_cycles: 50, frozen_cycles: 50 };
    /// assert_eq!(GyroMonitorConfig::new(GyroMonitorParams { abs_tol_rad_s: 0.0, ..p }),
    ///     Err(ConfigError::OutOfRange { field: "abs_tol_rad_s", allowed: "[1e-4, 1]" }));
    /// assert_eq!(GyroMonitorConfig::new(GyroMonitorParams { smoothing: 0.0, ..p }),
    ///     Err(ConfigError::OutOfRange { field: "smoothing", allowed: "(0, 1]" }));
    /// assert_eq!(GyroMonitorConfig::new(GyroMonitorParams { frozen_cycles: 1, ..p }),
    ///     Err(ConfigError::OutOfRange { field: "frozen_cycles", allowed: "[2, 10000]" }));
    /// ```
    pub fn new(p: GyroMonitorParams<T>) -> Result<Self, ConfigError> {
        let GyroMonitorParams {
            dt_s,
            min_field_t,
            smoothing,
            abs_tol_rad_s,
            rel_tol,
            persistence_cycles,
            frozen_cycles,
        } = p;
        // The chord estimate unfiltered, saturated below its aliasing limit π/dt.
        let dt_s = check::positive(dt_s, "dt_s")?;
        // Checked here so that every error names a field of GyroMonitorParams (GyrolessConfig calls the
        // floor min_field, and its rate limit 3/dt overflows only for a subnormal dt_s).
        check::positive(min_field_t, "min_field_t")?;
        let max_rate_rad_s = check::positive(T::lit(3.0) / dt_s, "dt_s")?;
        let witness = GyrolessConfig::new(dt_s, min_field_t, T::one(), max_rate_rad_s)?;
        // Same range and field name as GyrolessConfig's smoothing.
        GyrolessConfig::new(dt_s, min_field_t, smoothing, T::one())?;
        check::in_range(
            abs_tol_rad_s,
            T::lit(1e-4),
            T::one(),
            "abs_tol_rad_s",
            "[1e-4, 1]",
        )?;
        check::in_range(rel_tol, T::zero(), T::lit(0.99), "rel_tol", "[0, 0.99]")?;
        check_cycles(persistence_cycles, frozen_cycles)?;
        // ⌈3/k⌉ for k in (0, 1] (GyrolessConfig's range), in [3, 10000].
        let warm = (T::lit(3.0) / smoothing).ceil();
        let warmup_cycles = if warm < T::lit(10_000.0) {
            warm.to_f64() as u16
        } else {
            10_000
        };
        Ok(Self {
            witness,
            smoothing,
            abs_tol_rad_s,
            rel_tol,
            persistence_cycles,
            frozen_cycles,
            warmup_cycles,
            half_dt_s: dt_s * T::lit(0.5),
            turn_limit_s2: dt_s * dt_s,
        })
    }

    /// Chords the witness needs before it judges, `⌈3/k⌉` (the residual filter within 5 % of a constant
    /// input), at most 10000.
    ///
    /// ```
    /// use adcs_core::estimation::gyro_monitor::{GyroMonitorConfig, GyroMonitorParams};
    /// let p = GyroMonitorParams { dt_s: 0.1_f64, min_field_t: 1e-6, smoothing: 1e-4, abs_tol_rad_s: 0.06,
    ///     rel_tol: 0.25, persistence_cycles: 50, frozen_cycles: 50 };
    /// assert_eq!(GyroMonitorConfig::new(p).unwrap().warmup_cycles(), 10_000); // ⌈3/1e-4⌉ = 30000, capped
    /// ```
    pub fn warmup_cycles(&self) -> u16 {
        self.warmup_cycles
    }

    /// The cycle period, s, returned bit for bit from the stored half period.
    ///
    /// ```
    /// use adcs_core::estimation::gyro_monitor::{GyroMonitorConfig, GyroMonitorParams};
    /// // 0.1 is not a binary fraction: the round trip through dt/2 must still be exact.
    /// let p = GyroMonitorParams { dt_s: 0.1_f32, min_field_t: 1e-6, smoothing: 0.05, abs_tol_rad_s: 0.06,
    ///     rel_tol: 0.25, persistence_cycles: 50, frozen_cycles: 50 };
    /// assert_eq!(GyroMonitorConfig::new(p).unwrap().dt_s().to_bits(), 0.1_f32.to_bits());
    /// ```
    pub fn dt_s(&self) -> T {
        // Halving and doubling are exact in binary floating point.
        self.half_dt_s + self.half_dt_s
    }
}

/// Why the gyro was declared failed (the `u8` value is stable for logs).
///
/// ```
/// use adcs_core::estimation::gyro_monitor::GyroFault;
/// assert_eq!(GyroFault::Inconsistent as u8, 1);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(u8)]
pub enum GyroFault {
    /// Healthy.
    #[default]
    None = 0,
    /// The rate disagreed with the magnetometer-derived rate for the persistence time.
    Inconsistent = 1,
    /// The output repeated bit for bit for `frozen_cycles` samples.
    Frozen = 2,
    /// No usable sample for `persistence_cycles` cycles.
    Silent = 3,
}

/// Monitor state: the witness, the counts, the previous sample and the latched verdict.
///
/// ```
/// let s = adcs_core::estimation::gyro_monitor::GyroMonitorState::<f32>::default();
/// assert!(!s.failed());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroMonitorState<T: Real> {
    pub(crate) witness: GyrolessState<T>,
    /// Consecutive usable witness samples (saturating).
    pub(crate) warm: u16,
    /// The substitute has been ready since the last gap at least as long as the warm-up.
    pub(crate) substitute_ok: bool,
    /// Consecutive cycles without a usable field sample (saturating).
    pub(crate) gap: u16,
    /// Consecutive cycles without a usable gyro sample (saturating).
    pub(crate) silent: u16,
    /// Low-passed residual `ē` and witness (the substitute rate), rad/s, body.
    pub(crate) residual_lp: Vector3<T>,
    pub(crate) witness_lp: Vector3<T>,
    pub(crate) count: u16,
    pub(crate) frozen: RepeatCount<T>,
    pub(crate) fault: GyroFault,
}

impl<T: Real> Default for GyroMonitorState<T> {
    fn default() -> Self {
        Self {
            witness: GyrolessState {
                prev_b: None,
                omega_perp_b: Vector3::zeros(),
            },
            warm: 0,
            substitute_ok: false,
            gap: 0,
            silent: 0,
            residual_lp: Vector3::zeros(),
            witness_lp: Vector3::zeros(),
            count: 0,
            frozen: RepeatCount::new(),
            fault: GyroFault::None,
        }
    }
}

impl<T: Real> GyroMonitorState<T> {
    /// The latched verdict.
    ///
    /// ```
    /// # use adcs_core::estimation::gyro_monitor::GyroMonitorState;
    /// assert!(!GyroMonitorState::<f64>::default().failed());
    /// ```
    pub fn failed(&self) -> bool {
        self.fault != GyroFault::None
    }

    /// The cause of the latched verdict ([`GyroFault::None`] while healthy).
    ///
    /// ```
    /// # use adcs_core::estimation::gyro_monitor::{GyroFault, GyroMonitorState};
    /// assert_eq!(GyroMonitorState::<f64>::default().fault(), GyroFault::None);
    /// ```
    pub fn fault(&self) -> GyroFault {
        self.fault
    }

    /// Clears the verdict and the counts, keeping the witness and its warm-up (ground command).
    ///
    /// ```
    /// # use adcs_core::estimation::gyro_monitor::GyroMonitorState;
    /// let mut s = GyroMonitorState::<f32>::default();
    /// s.clear();
    /// assert!(!s.failed());
    /// ```
    pub fn clear(&mut self) {
        *self = Self {
            witness: self.witness,
            warm: self.warm,
            substitute_ok: self.substitute_ok,
            gap: self.gap,
            witness_lp: self.witness_lp,
            ..Self::default()
        };
    }
}

/// One cycle's evidence.
///
/// ```
/// use adcs_core::estimation::gyro_monitor::GyroMonitorInput;
/// use nalgebra::Vector3;
/// let i = GyroMonitorInput { gyro_b_rad_s: Some(Vector3::new(0.1_f32, 0.0, 0.0)),
///     mag_b_t: Some(Vector3::new(2e-5, 0.0, 3e-5)), mag_pending: false, over_range: false };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroMonitorInput<T: nalgebra::Scalar> {
    /// The gyro sample, body axes, rad/s; `None` if not read.
    pub gyro_b_rad_s: Option<Vector3<T>>,
    /// The magnetometer sample of the cycle (taken with the torquers off), body axes, T; `None` if not
    /// read or not trusted.
    pub mag_b_t: Option<Vector3<T>>,
    /// The magnetometer's monitor has evidence pending against it (a count running): the consistency
    /// count is held (neither raised nor reset).
    pub mag_pending: bool,
    /// The gyro sample is at or beyond the sensor's range (saturated): not judged, every count held
    /// (module doc).
    pub over_range: bool,
}

/// Verdict of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroMonitorOutput<T: nalgebra::Scalar> {
    /// Latched verdict after this step.
    pub failed: bool,
    /// Declared by this step.
    pub newly_failed: bool,
    /// Its cause.
    pub fault: GyroFault,
    /// The magnetometer-derived rate perpendicular to the field (rad/s, body), for use in place of a
    /// failed gyro; `None` while the witness is not ready (warming up, or a gap in the field samples as
    /// long as the warm-up).
    pub substitute_rate_b_rad_s: Option<Vector3<T>>,
    /// `SENSOR_FAILED` once failed; `STALE` if the consistency test could not run this step.
    pub status: Status,
}

/// One monitor step (module doc).
///
/// ```
/// use adcs_core::estimation::gyro_monitor::*;
/// use adcs_core::math::quat::elementary_z;
/// use nalgebra::{UnitQuaternion, Vector3};
/// // Low-pass 0.5: ready after 6 samples; 5 inconsistent cycles declare.
/// let cfg = GyroMonitorConfig::new(GyroMonitorParams { dt_s: 0.1_f64, min_field_t: 1e-6, smoothing: 0.5, abs_tol_rad_s: 0.03, rel_tol: 0.25, persistence_cycles: 5, frozen_cycles: 50 }).unwrap();
/// let mut st = GyroMonitorState::default();
/// // Spinning at 0.5 rad/s about z, field ⊥ z, but the gyro reads nothing.
/// let b_i = Vector3::new(3e-5, 0.0, 0.0);
/// let mut q = UnitQuaternion::identity();
/// let mut out = None;
/// for k in 0..12 {
///     q *= elementary_z(0.05);
///     let gyro = Vector3::new(1e-4 * k as f64, 0.0, 0.0);
///     out = Some(step(&cfg, &mut st, &GyroMonitorInput { gyro_b_rad_s: Some(gyro),
///         mag_b_t: Some(q.inverse() * b_i), mag_pending: false, over_range: false }));
/// }
/// let out = out.unwrap();
/// assert!(out.failed);
/// assert_eq!(out.fault, GyroFault::Inconsistent);
/// assert!((out.substitute_rate_b_rad_s.unwrap() - Vector3::new(0.0, 0.0, 0.5)).norm() < 0.05);
/// ```
pub fn step<T: Real>(
    cfg: &GyroMonitorConfig<T>,
    st: &mut GyroMonitorState<T>,
    input: &GyroMonitorInput<T>,
) -> GyroMonitorOutput<T> {
    let was_failed = st.failed();
    let mut status = Status::OK;
    let k = cfg.smoothing;
    // The witness: the raw chord ω⊥ and the unit field of this cycle, or nothing. A gap restarts the
    // chord (its previous sample is forgotten: never a difference across the gap) and the warm-up.
    let witness = match input.mag_b_t {
        Some(b) => {
            let out = gyroless_rate::step(&cfg.witness, &mut st.witness, &b);
            match out.status {
                GyrolessStatus::Ok | GyrolessStatus::Saturated => {
                    // `gyroless_rate` accepted `b` and kept its unit vector as the chord's next start.
                    let raw = out.omega_perp_b;
                    st.witness_lp = lin3::axpy(&st.witness_lp, k, &lin3::sub(&raw, &st.witness_lp));
                    st.warm = st.warm.saturating_add(1);
                    st.witness.prev_b.map(|b_hat| (raw, b_hat))
                }
                GyrolessStatus::FirstSample | GyrolessStatus::InvalidField => None,
            }
        }
        None => {
            st.witness.prev_b = None;
            None
        }
    };
    if witness.is_some() {
        st.gap = 0;
    } else {
        st.warm = 0;
        st.gap = st.gap.saturating_add(1);
    }
    let ready = st.warm >= cfg.warmup_cycles;
    if ready {
        st.substitute_ok = true;
    } else if st.gap >= cfg.warmup_cycles {
        st.substitute_ok = false;
    }
    match input.gyro_b_rad_s {
        Some(_) if input.over_range && !was_failed => {
            st.silent = 0;
            status |= Status::STALE;
        }
        Some(g) if !was_failed && all_finite(&g) => {
            st.silent = 0;
            if st.frozen.update(&g) >= cfg.frozen_cycles {
                st.fault = GyroFault::Frozen;
            }
            let g2 = lin3::norm_sq(&g);
            match witness {
                Some((raw, b_hat)) if g2 * cfg.turn_limit_s2 <= T::one() => {
                    let g_perp = lin3::axpy(&g, -lin3::dot(&b_hat, &g), &b_hat);
                    let e = lin3::sub(&g_perp, &raw);
                    let e_perp = lin3::axpy(&e, -lin3::dot(&b_hat, &e), &b_hat);
                    st.residual_lp =
                        lin3::axpy(&st.residual_lp, k, &lin3::sub(&e_perp, &st.residual_lp));
                    if ready && !input.mag_pending {
                        // Squares compared (the threshold is positive). An overflowed residual is not
                        // `<=` any threshold: inconsistent, as it should be.
                        let tol =
                            cfg.abs_tol_rad_s + cfg.rel_tol * norm(&g_perp) + g2 * cfg.half_dt_s;
                        let consistent = lin3::norm_sq(&st.residual_lp) <= tol * tol;
                        persist(&mut st.count, !consistent);
                        if st.count >= cfg.persistence_cycles && st.fault == GyroFault::None {
                            st.fault = GyroFault::Inconsistent;
                        }
                    } else {
                        status |= Status::STALE;
                    }
                }
                _ => status |= Status::STALE,
            }
        }
        _ if was_failed => {}
        _ => {
            status |= Status::STALE;
            st.silent = st.silent.saturating_add(1);
            if st.silent >= cfg.persistence_cycles {
                st.fault = GyroFault::Silent;
            }
        }
    }
    // An overflow (finite but absurd samples) must not poison the filters for later steps.
    if !all_finite(&st.residual_lp) {
        st.residual_lp = Vector3::zeros();
    }
    if !all_finite(&st.witness_lp) {
        st.witness_lp = Vector3::zeros();
    }
    let failed = st.failed();
    if failed {
        status |= Status::SENSOR_FAILED;
    }
    GyroMonitorOutput {
        failed,
        newly_failed: failed && !was_failed,
        fault: st.fault,
        substitute_rate_b_rad_s: st.substitute_ok.then_some(st.witness_lp),
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::propagate::exp_rotation;
    use nalgebra::UnitQuaternion;
    use proptest::prelude::*;

    fn cfg<T: Real>() -> GyroMonitorConfig<T> {
        GyroMonitorConfig::new(GyroMonitorParams {
            dt_s: T::lit(0.1),
            min_field_t: T::lit(1e-6),
            smoothing: T::lit(0.1),
            abs_tol_rad_s: T::lit(0.03),
            rel_tol: T::lit(0.25),
            persistence_cycles: 50,
            frozen_cycles: 50,
        })
        .unwrap()
    }

    /// `n` cycles of a body turning at `w_true` (rad/s, body, constant) in a fixed 40 µT field, with
    /// deterministic ±0.1 µT magnetometer and ±1e-4 rad/s gyro "noise"; the gyro reads `gyro(k, w_true)`.
    /// Returns the first cycle the monitor declared and its last output.
    fn run<T: Real>(
        n: u32,
        w_true: Vector3<f64>,
        st: &mut GyroMonitorState<T>,
        gyro: impl Fn(u32, Vector3<f64>) -> Vector3<f64>,
    ) -> (Option<u32>, GyroMonitorOutput<T>) {
        let c = cfg::<T>();
        let b_i = Vector3::new(2.4e-5, -1.6e-5, 2.7e-5);
        let mut q = UnitQuaternion::identity();
        let mut first = None;
        let mut last = None;
        for k in 0..n {
            q *= exp_rotation(&(w_true * 0.1));
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            let b = q.inverse() * b_i + Vector3::new(1e-7 * s, -1e-7 * s, 0.5e-7);
            let g = gyro(k, w_true) + Vector3::new(1e-4 * s, 0.0, -1e-4 * s);
            let out = step(
                &c,
                st,
                &GyroMonitorInput {
                    gyro_b_rad_s: Some(g.map(T::lit)),
                    mag_b_t: Some(b.map(T::lit)),
                    mag_pending: false,
                    over_range: false,
                },
            );
            if out.newly_failed {
                first = Some(k);
            }
            last = Some(out);
        }
        (first, last.unwrap())
    }

    fn healthy_gyro_never_fails<T: Real>() {
        // Tumbling at 50°/s about a general axis, and spinning slowly at 2°/s: the gyro reads the truth
        // (5 % scale error).
        for w in [
            Vector3::new(0.5, 0.55, -0.4),
            Vector3::new(0.0, 0.005, 0.035),
        ] {
            let mut st = GyroMonitorState::<T>::default();
            let (first, out) = run(20_000, w, &mut st, |_, w| w * 1.05);
            assert_eq!(first, None, "{w:?}");
            assert!(out.status.is_ok());
        }
    }

    #[test]
    fn healthy_gyro_never_fails_f32_f64() {
        healthy_gyro_never_fails::<f32>();
        healthy_gyro_never_fails::<f64>();
    }

    #[test]
    fn dead_gyro_while_tumbling_is_inconsistent_and_latched() {
        let mut st = GyroMonitorState::<f64>::default();
        // 50°/s at 77° from the field (the witness sees 0.82 of 0.84 rad/s).
        let w = Vector3::new(0.5, 0.55, -0.4);
        // Healthy for 10 s, then it reads only its noise.
        let (first, out) = run(
            300,
            w,
            &mut st,
            |k, w| if k < 100 { w } else { Vector3::zeros() },
        );
        // 50 inconsistent cycles: declared at cycle 149.
        assert_eq!(first, Some(149));
        assert!(out.failed && out.fault == GyroFault::Inconsistent);
        assert!(out.status.contains(Status::SENSOR_FAILED));
        // The substitute is the part of ω perpendicular to the field (to the witness's 25 % cone error).
        let sub = out.substitute_rate_b_rad_s.unwrap();
        assert!(sub.norm() > 0.3 && sub.norm() <= w.norm() * 1.01, "{sub:?}");
        // Latched through a good gyro; the ground command clears it.
        let (first, out) = run(10, w, &mut st, |_, w| w);
        assert!(first.is_none() && out.failed);
        st.clear();
        assert!(!st.failed());
    }

    /// A gyro saturated on every axis (reading full scale, 5 rad/s, bit for bit) while the body turns at
    /// 9.8 rad/s: flagged beyond its range it is never declared failed, and it is judged again (and
    /// found healthy) once the rate is back in range. Unflagged, the same samples are a frozen output.
    #[test]
    fn saturated_gyro_is_not_judged() {
        let c = cfg::<f64>();
        let b_i = Vector3::new(2.4e-5, -1.6e-5, 2.7e-5);
        for flagged in [true, false] {
            let mut st = GyroMonitorState::<f64>::default();
            let mut q = UnitQuaternion::identity();
            let mut declared = None;
            for k in 0..400u32 {
                let s = if k % 2 == 0 { 1.0 } else { -1.0 };
                // 20 s saturated, then 20 s at a rate the gyro reads (with noise).
                let (w, g, over) = if k < 200 {
                    let w = Vector3::new(6.0, 5.5, -5.5);
                    (w, Vector3::new(5.0, 5.0, -5.0), flagged)
                } else {
                    let w = Vector3::new(0.5, 0.55, -0.4);
                    (w, w + Vector3::new(1e-4 * s, 0.0, -1e-4 * s), false)
                };
                q *= exp_rotation(&(w * 0.1));
                let b = q.inverse() * b_i + Vector3::new(1e-7 * s, -1e-7 * s, 0.5e-7);
                let out = step(
                    &c,
                    &mut st,
                    &GyroMonitorInput {
                        gyro_b_rad_s: Some(g),
                        mag_b_t: Some(b),
                        mag_pending: false,
                        over_range: over,
                    },
                );
                if over {
                    assert!(out.status.contains(Status::STALE), "cycle {k}");
                }
                if out.newly_failed {
                    declared = Some((k, out.fault));
                }
            }
            if flagged {
                assert_eq!(declared, None);
            } else {
                // The 50th identical sample (cycle 49) declares it frozen.
                assert_eq!(declared, Some((49, GyroFault::Frozen)));
            }
        }
    }

    #[test]
    fn frozen_gyro_fails_after_frozen_cycles() {
        let mut st = GyroMonitorState::<f32>::default();
        // Spinning at 2°/s (below what the consistency test can judge), the gyro freezes at cycle 10.
        let w = Vector3::new(0.0, 0.005, 0.035);
        let c = cfg::<f32>();
        let mut declared = None;
        for k in 0..100u32 {
            // Noisy (different every cycle) before, the same bits from cycle 10 on.
            let g = if k < 10 {
                w + Vector3::repeat(1e-5 * f64::from(k))
            } else {
                w
            };
            let out = step(
                &c,
                &mut st,
                &GyroMonitorInput {
                    gyro_b_rad_s: Some(g.map(|x| x as f32)),
                    mag_b_t: None,
                    mag_pending: false,
                    over_range: false,
                },
            );
            if out.newly_failed {
                declared = Some(k);
            }
        }
        // Samples 10..=59 are the 50 identical ones.
        assert_eq!(declared, Some(59));
        assert_eq!(st.fault(), GyroFault::Frozen);
    }

    #[test]
    fn wrong_sign_axis_is_inconsistent() {
        let mut st = GyroMonitorState::<f64>::default();
        let w = Vector3::new(0.3, 0.2, -0.1);
        let (first, _) = run(200, w, &mut st, |_, w| Vector3::new(-w.x, w.y, w.z));
        // Ready after 30 samples (⌈3/0.1⌉, from the second), then 50 inconsistent cycles.
        assert!(first.is_some_and(|k| k <= 80), "{first:?}");
    }

    /// A warm, healthy state (witness ready, substitute available) one inconsistent cycle short of the
    /// persistence.
    fn warm_state() -> GyroMonitorState<f64> {
        let mut st = GyroMonitorState::<f64>::default();
        let (first, out) = run(100, Vector3::new(0.5, 0.55, -0.4), &mut st, |_, w| w);
        assert!(first.is_none() && out.substitute_rate_b_rad_s.is_some() && out.status.is_ok());
        st.count = 49;
        st
    }

    #[test]
    fn degenerate_missing_or_garbage_evidence_changes_nothing() {
        let c = cfg::<f64>();
        let b = Vector3::new(2e-5, 0.0, 0.0);
        for (bad, cycles) in [
            // A missing or non-finite gyro: 49 cycles (one short of the silence persistence).
            (
                GyroMonitorInput {
                    gyro_b_rad_s: None,
                    mag_b_t: Some(b),
                    mag_pending: false,
                    over_range: false,
                },
                49,
            ),
            (
                GyroMonitorInput {
                    gyro_b_rad_s: Some(Vector3::new(f64::NAN, 0.0, 0.0)),
                    mag_b_t: Some(b),
                    mag_pending: false,
                    over_range: false,
                },
                49,
            ),
            // A garbage or missing field: the witness restarts, the count is held.
            (
                GyroMonitorInput {
                    gyro_b_rad_s: Some(Vector3::new(1.0, 0.0, 0.0)),
                    mag_b_t: Some(Vector3::new(f64::INFINITY, 0.0, 0.0)),
                    mag_pending: false,
                    over_range: false,
                },
                20,
            ),
            (
                GyroMonitorInput {
                    gyro_b_rad_s: Some(Vector3::new(1.0, 0.0, 0.0)),
                    mag_b_t: None,
                    mag_pending: false,
                    over_range: false,
                },
                20,
            ),
            // The magnetometer under suspicion: the count is held although the gyro disagrees.
            (
                GyroMonitorInput {
                    gyro_b_rad_s: Some(Vector3::new(1.0, 0.0, 0.0)),
                    mag_b_t: Some(b),
                    mag_pending: true,
                    over_range: false,
                },
                20,
            ),
        ] {
            let mut st = warm_state();
            for k in 0..cycles {
                // Varying gyro bits (not frozen); the field is the same every cycle for `b`.
                let mut inp = bad;
                inp.gyro_b_rad_s = bad.gyro_b_rad_s.map(|g| g * (1.0 + 1e-9 * f64::from(k)));
                let out = step(&c, &mut st, &inp);
                assert!(
                    !out.failed && out.status.contains(Status::STALE),
                    "{bad:?} {k}"
                );
                // Short gaps keep the substitute (20 < the 30-cycle warm-up).
                assert!(out.substitute_rate_b_rad_s.is_some(), "{bad:?} {k}");
                assert_eq!(st.count, 49, "{bad:?}");
            }
        }
    }

    #[test]
    fn silent_gyro_is_declared_and_a_long_gap_drops_the_substitute() {
        let c = cfg::<f64>();
        let mut st = warm_state();
        let mut declared = None;
        for k in 0..60 {
            let out = step(
                &c,
                &mut st,
                &GyroMonitorInput {
                    gyro_b_rad_s: None,
                    mag_b_t: None,
                    mag_pending: false,
                    over_range: false,
                },
            );
            if out.newly_failed {
                declared = Some(k);
                assert_eq!(out.fault, GyroFault::Silent);
            }
            // The substitute is held through the first 29 cycles of the field gap, then dropped.
            assert_eq!(out.substitute_rate_b_rad_s.is_some(), k < 29, "{k}");
        }
        assert_eq!(declared, Some(49));
    }

    #[test]
    fn a_gap_is_never_differenced() {
        // Turning at 0.5 rad/s about z in a field ⊥ z; five samples missing: the first chord after
        // the gap must not see five cycles of turn as one.
        let c = GyroMonitorConfig::new(GyroMonitorParams {
            dt_s: 0.1,
            min_field_t: 1e-6,
            smoothing: 1.0,
            abs_tol_rad_s: 0.03,
            rel_tol: 0.25,
            persistence_cycles: 50,
            frozen_cycles: 50,
        })
        .unwrap();
        let mut st = GyroMonitorState::<f64>::default();
        let b_i = Vector3::new(3e-5, 0.0, 0.0);
        let mut worst: f64 = 0.0;
        for k in 0..40u32 {
            let q = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.05 * f64::from(k));
            let mag = (!(10..15).contains(&k)).then(|| q.inverse() * b_i);
            let out = step(
                &c,
                &mut st,
                &GyroMonitorInput {
                    gyro_b_rad_s: Some(Vector3::new(0.0, 0.0, 0.5 + 1e-9 * f64::from(k))),
                    mag_b_t: mag,
                    mag_pending: false,
                    over_range: false,
                },
            );
            if let (Some(s), true) = (out.substitute_rate_b_rad_s, mag.is_some()) {
                worst = worst.max((s - Vector3::new(0.0, 0.0, 0.5)).norm());
            }
        }
        // k = 1 (no filtering): every chord is the exact 0.5 rad/s, to rounding.
        assert!(worst < 1e-9, "{worst}");
    }

    #[test]
    fn config_rejects_bad_fields() {
        let c = |dt, k, a, r, p, f| {
            GyroMonitorConfig::new(GyroMonitorParams {
                dt_s: dt,
                min_field_t: 1e-6,
                smoothing: k,
                abs_tol_rad_s: a,
                rel_tol: r,
                persistence_cycles: p,
                frozen_cycles: f,
            })
        };
        for (r, field) in [
            (c(0.0, 0.1, 0.03, 0.25, 50, 50), "dt_s"),
            (c(0.1, 0.0, 0.03, 0.25, 50, 50), "smoothing"),
            (c(0.1, 0.1, 0.0, 0.25, 50, 50), "abs_tol_rad_s"),
            (c(0.1, 0.1, f64::NAN, 0.25, 50, 50), "abs_tol_rad_s"),
            (c(0.1, 0.1, 0.03, -0.1, 50, 50), "rel_tol"),
            (c(0.1, 0.1, 0.03, 0.25, 0, 50), "persistence_cycles"),
            (c(0.1, 0.1, 0.03, 0.25, 50, 10_001), "frozen_cycles"),
            // 3/dt overflows: the error names dt_s, not the witness's internal rate limit.
            (c(1e-320, 0.1, 0.03, 0.25, 50, 50), "dt_s"),
        ] {
            let e = r.unwrap_err();
            assert!(
                format!("{e:?}").contains(field),
                "{e:?} should name {field}"
            );
        }
        let p = GyroMonitorParams {
            dt_s: 0.1,
            min_field_t: 0.0,
            smoothing: 0.1,
            abs_tol_rad_s: 0.03,
            rel_tol: 0.25,
            persistence_cycles: 50,
            frozen_cycles: 50,
        };
        assert_eq!(
            GyroMonitorConfig::new(p),
            Err(ConfigError::OutOfRange {
                field: "min_field_t",
                allowed: "(0, inf)"
            })
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        /// Any bits, from a warm state one cycle short of declaring: no panic, a finite substitute (the
        /// held one survives garbage), and the verdict only ever turns on.
        #[test]
        fn any_bits_finite_and_monotone(
            g in prop::array::uniform3(any::<f64>()),
            b0 in prop::array::uniform3(any::<f64>()),
            b1 in prop::array::uniform3(any::<f64>()),
            prior in any::<bool>(),
        ) {
            let c = cfg::<f64>();
            let mut st = warm_state();
            if prior {
                st.fault = GyroFault::Frozen;
            }
            for b in [b0, b1] {
                let out = step(&c, &mut st, &GyroMonitorInput {
                    gyro_b_rad_s: Some(Vector3::from(g)),
                    mag_b_t: Some(Vector3::from(b)),
                    mag_pending: false,
                    over_range: false,
                });
                prop_assert!(out.failed || !prior);
                if let Some(s) = out.substitute_rate_b_rad_s {
                    prop_assert!(all_finite(&s) && s.norm() <= 30.0 + 1e-9);
                }
            }
        }
    }
}
