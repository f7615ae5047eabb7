//! Magnetorquer rod health monitor (FDIR): declares a rod failed when the coil current sensed while it was
//! driven disagrees with the current it was driven at, cycle after cycle, for a persistence time.
//!
//! Not from the seeds (seed B §B.5 only states three identical rods along the body axes); it is the
//! detection half of the failed-rod handling whose isolation half is
//! [`super::dipole::allocate_with_failed`]. With the linear rod model `m_k = g_k i_k` of
//! [`super::rod_drive`], rod `k` driven at the dipole `m_k` should carry `i_k = m_k / g_k`:
//!
//! * residual `r_k = |i_sensed,k − m_k/g_k|`, threshold `τ_k = τ_abs + τ_rel |m_k/g_k|` (a sensor noise
//!   floor plus a gain tolerance);
//! * `r_k > τ_k` adds one to the rod's count, `r_k ≤ τ_k` resets it to zero; a count reaching
//!   `persistence_cycles` declares the rod failed;
//! * a failure is **latched** until [`RodMonitorState::clear`] (a ground command), so an intermittent rod
//!   cannot make the allocation switch back and forth.
//!
//! This catches an open coil or a dead driver (no current although commanded: `r = |i_cmd|`, seen once the
//! command exceeds `τ_abs/(1 − τ_rel)`), a stuck or shorted driver (current although none commanded, or
//! the wrong sign) and a gain far off its calibration. A rod commanded near zero for a long time is not
//! tested: an open coil then shows only when the law next uses it, which is also when it starts to matter.
//!
//! A missing or non-finite current sample, or a non-finite driven dipole, changes no count (`STALE`): the
//! monitor never declares a failure from data it could not read. The caller gives the currents sensed
//! during the previous cycle's drive (outside the magnetometer window, when the rods are off) together
//! with the dipole that cycle drove.
//!
//! Cost: per rod a product, the residual, a multiply-add threshold, a compare and a counter: 167
//! instructions per step on the Cortex-M4F in f32, 227 for the step that declares (firmware probe).

use crate::Real;
use crate::error::{ConfigError, check};
use crate::math::vector::all_finite;
use crate::sample::Status;
use nalgebra::Vector3;

/// Validated monitor configuration.
///
/// ```
/// use adcs_core::actuation::rod_monitor::RodMonitorConfig;
/// use nalgebra::Vector3;
/// // 2 A·m² per A rods, 5 mA noise floor, 10 % gain tolerance, 10 cycles (1 s at 10 Hz).
/// assert!(RodMonitorConfig::new(Vector3::repeat(2.0_f32), 5e-3, 0.1, 10).is_ok());
/// assert!(RodMonitorConfig::new(Vector3::repeat(2.0_f32), 5e-3, 1.5, 10).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodMonitorConfig<T: nalgebra::Scalar> {
    inv_gain_a_per_am2: Vector3<T>,
    abs_tol_a: T,
    rel_tol: T,
    persistence_cycles: u16,
}

impl<T: Real> RodMonitorConfig<T> {
    /// Rod gains `g_k` (`> 0`, A·m² per A), the absolute threshold `τ_abs` (A, in `(0, 100]`), the
    /// relative one `τ_rel` (in `[0, 1)`: a rod carrying no current must always fail the test) and the
    /// persistence in cycles (`[1, 10000]`).
    ///
    /// ```
    /// use adcs_core::actuation::rod_monitor::RodMonitorConfig;
    /// use nalgebra::Vector3;
    /// assert!(RodMonitorConfig::new(Vector3::new(2.0_f64, 0.0, 2.0), 5e-3, 0.1, 10).is_err());
    /// assert!(RodMonitorConfig::new(Vector3::repeat(2.0_f64), 5e-3, 0.1, 0).is_err());
    /// ```
    pub fn new(
        gain_am2_per_a: Vector3<T>,
        abs_tol_a: T,
        rel_tol: T,
        persistence_cycles: u16,
    ) -> Result<Self, ConfigError> {
        check::positive3(&gain_am2_per_a, "gain_am2_per_a")?;
        check::in_range(
            abs_tol_a,
            T::lit(1e-9),
            T::lit(100.0),
            "abs_tol_a",
            "[1e-9, 100]",
        )?;
        check::in_range(rel_tol, T::zero(), T::lit(0.99), "rel_tol", "[0, 0.99]")?;
        if !(1..=10_000).contains(&persistence_cycles) {
            return Err(ConfigError::OutOfRange {
                field: "persistence_cycles",
                allowed: "[1, 10000]",
            });
        }
        let inv_gain = gain_am2_per_a.map(|g| T::one() / g);
        check::positive3(&inv_gain, "gain_am2_per_a")?;
        Ok(Self {
            inv_gain_a_per_am2: inv_gain,
            abs_tol_a,
            rel_tol,
            persistence_cycles,
        })
    }

    /// Consecutive inconsistent cycles that declare a rod failed.
    pub fn persistence_cycles(&self) -> u16 {
        self.persistence_cycles
    }
}

/// Monitor state: per-rod count of consecutive inconsistent cycles and the latched verdicts.
///
/// ```
/// let s = adcs_core::actuation::rod_monitor::RodMonitorState::default();
/// assert_eq!(s.failed(), [false; 3]);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RodMonitorState {
    pub(crate) count: [u16; 3],
    pub(crate) failed: [bool; 3],
}

impl RodMonitorState {
    /// The latched verdicts (x, y, z; `true` = failed).
    ///
    /// ```
    /// # use adcs_core::actuation::rod_monitor::RodMonitorState;
    /// assert_eq!(RodMonitorState::default().failed(), [false; 3]);
    /// ```
    pub fn failed(&self) -> [bool; 3] {
        self.failed
    }

    /// Clears every verdict and count (ground command after a repair or a false alarm).
    ///
    /// ```
    /// # use adcs_core::actuation::rod_monitor::RodMonitorState;
    /// let mut s = RodMonitorState::default();
    /// s.clear();
    /// assert_eq!(s.failed(), [false; 3]);
    /// ```
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

/// One cycle's evidence.
///
/// ```
/// use adcs_core::actuation::rod_monitor::RodMonitorInput;
/// let i = RodMonitorInput { driven_dipole_b_am2: nalgebra::Vector3::new(0.1_f32, 0.0, -0.1),
///     sensed_current_a: None };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodMonitorInput<T: nalgebra::Scalar> {
    /// Dipole the rods were driven at over the cycle the currents were sensed in, body axes, A·m².
    pub driven_dipole_b_am2: Vector3<T>,
    /// Coil currents sensed during that drive, A; `None` if not read.
    pub sensed_current_a: Option<Vector3<T>>,
}

/// Verdicts of one step.
///
/// ```
/// use adcs_core::actuation::rod_monitor::RodMonitorOutput;
/// let o = RodMonitorOutput { failed: [false; 3], newly_failed: [false; 3],
///     status: adcs_core::control::Status::OK };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodMonitorOutput {
    /// Latched verdicts after this step (x, y, z).
    pub failed: [bool; 3],
    /// Rods declared failed by this step.
    pub newly_failed: [bool; 3],
    /// `ROD_FAILED` if any rod is failed; `STALE` if this step's evidence could not be used.
    pub status: Status,
}

/// One monitor step (module doc).
///
/// ```
/// use adcs_core::actuation::rod_monitor::*;
/// use nalgebra::Vector3;
/// let cfg = RodMonitorConfig::new(Vector3::repeat(2.0_f64), 5e-3, 0.1, 3).unwrap();
/// let mut st = RodMonitorState::default();
/// // Driven at 0.1 A·m² on x (0.05 A), the x coil carries nothing: failed on the third cycle.
/// let input = RodMonitorInput { driven_dipole_b_am2: Vector3::new(0.1, 0.0, 0.0),
///     sensed_current_a: Some(Vector3::zeros()) };
/// assert_eq!(step(&cfg, &mut st, &input).failed, [false; 3]);
/// assert_eq!(step(&cfg, &mut st, &input).failed, [false; 3]);
/// let out = step(&cfg, &mut st, &input);
/// assert_eq!(out.failed, [true, false, false]);
/// assert_eq!(out.newly_failed, [true, false, false]);
/// ```
pub fn step<T: Real>(
    cfg: &RodMonitorConfig<T>,
    st: &mut RodMonitorState,
    input: &RodMonitorInput<T>,
) -> RodMonitorOutput {
    let mut newly_failed = [false; 3];
    let mut status = Status::OK;
    match input.sensed_current_a {
        Some(i) if all_finite(&i) && all_finite(&input.driven_dipole_b_am2) => {
            let m = &input.driven_dipole_b_am2;
            let g = &cfg.inv_gain_a_per_am2;
            let [cx, cy, cz] = &mut st.count;
            let [fx, fy, fz] = &mut st.failed;
            let [nx, ny, nz] = &mut newly_failed;
            // Written out per rod: the zipped loop over the three arrays measured 258 instructions on
            // the M4F (probe, declaring step) against 227 for this form.
            *nx = check_rod(cfg, m.x * g.x, i.x, cx, fx);
            *ny = check_rod(cfg, m.y * g.y, i.y, cy, fy);
            *nz = check_rod(cfg, m.z * g.z, i.z, cz, fz);
        }
        _ => status |= Status::STALE,
    }
    if st.failed.contains(&true) {
        status |= Status::ROD_FAILED;
    }
    RodMonitorOutput {
        failed: st.failed,
        newly_failed,
        status,
    }
}

/// One rod's test (module doc): expected current `e`, sensed `s`; `true` when this call declares it.
#[inline(always)]
fn check_rod<T: Real>(
    cfg: &RodMonitorConfig<T>,
    e: T,
    s: T,
    count: &mut u16,
    failed: &mut bool,
) -> bool {
    if *failed {
        return false;
    }
    // A residual that overflowed (finite but absurd readings) is not `<=` any threshold, nor is NaN
    // (inf − inf): both count as inconsistent, as a coil reading that far from its command should.
    let consistent = (s - e).abs() <= cfg.abs_tol_a + cfg.rel_tol * e.abs();
    *count = if consistent {
        0
    } else {
        count.saturating_add(1)
    };
    if *count >= cfg.persistence_cycles {
        *failed = true;
    }
    *failed
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn cfg<T: Real>() -> RodMonitorConfig<T> {
        RodMonitorConfig::new(Vector3::repeat(T::lit(2.0)), T::lit(5e-3), T::lit(0.1), 10).unwrap()
    }

    fn input<T: Real>(m: [f64; 3], i: [f64; 3]) -> RodMonitorInput<T> {
        RodMonitorInput {
            driven_dipole_b_am2: Vector3::new(T::lit(m[0]), T::lit(m[1]), T::lit(m[2])),
            sensed_current_a: Some(Vector3::new(T::lit(i[0]), T::lit(i[1]), T::lit(i[2]))),
        }
    }

    fn healthy_rods_never_fail<T: Real>() {
        let (c, mut st) = (cfg::<T>(), RodMonitorState::default());
        // Currents within the thresholds: 4 mA noise at zero command, 10 % + 4 mA at full command.
        for k in 0..1000 {
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            let m = [0.2 * s, -0.1, 0.0];
            let i = [0.1 * s * 1.1 + 0.004 * s, -0.05 - 0.004, 0.004 * s];
            let out = step(&c, &mut st, &input::<T>(m, i));
            assert_eq!(out.failed, [false; 3], "cycle {k}");
            assert!(out.status.is_ok());
        }
    }

    #[test]
    fn healthy_rods_within_tolerance_never_fail_f32_f64() {
        healthy_rods_never_fail::<f32>();
        healthy_rods_never_fail::<f64>();
    }

    #[test]
    fn open_coil_fails_after_the_persistence_and_stays_latched() {
        let (c, mut st) = (cfg::<f64>(), RodMonitorState::default());
        // y driven at 0.1 A·m² (0.05 A) but carries nothing: residual 0.05 > 5 mA + 10 % of 0.05 A.
        for k in 1..10 {
            let out = step(&c, &mut st, &input(m_y(), [0.0; 3]));
            assert_eq!(out.failed, [false; 3], "cycle {k}");
        }
        let out = step(&c, &mut st, &input(m_y(), [0.0; 3]));
        assert_eq!(out.failed, [false, true, false]);
        assert_eq!(out.newly_failed, [false, true, false]);
        assert!(out.status.contains(Status::ROD_FAILED));
        // Latched: a consistent reading afterwards does not clear it; the ground command does.
        let out = step(&c, &mut st, &input(m_y(), [0.0, 0.05, 0.0]));
        assert_eq!(out.failed, [false, true, false]);
        assert_eq!(out.newly_failed, [false; 3]);
        st.clear();
        assert_eq!(st.failed(), [false; 3]);
    }

    fn m_y() -> [f64; 3] {
        [0.0, 0.1, 0.0]
    }

    #[test]
    fn an_intermittent_reading_restarts_the_count() {
        let (c, mut st) = (cfg::<f64>(), RodMonitorState::default());
        for k in 0..100 {
            // Nine bad cycles, then one good one: never ten in a row.
            let i = if k % 10 == 9 {
                [0.0, 0.05, 0.0]
            } else {
                [0.0; 3]
            };
            assert_eq!(
                step(&c, &mut st, &input(m_y(), i)).failed,
                [false; 3],
                "{k}"
            );
        }
    }

    #[test]
    fn stuck_driver_current_without_command_fails() {
        let (c, mut st) = (cfg::<f32>(), RodMonitorState::default());
        let mut out = step(&c, &mut st, &input([0.0; 3], [0.0, 0.0, -0.03]));
        for _ in 0..9 {
            out = step(&c, &mut st, &input([0.0; 3], [0.0, 0.0, -0.03]));
        }
        assert_eq!(out.failed, [false, false, true]);
    }

    #[test]
    fn degenerate_missing_or_garbage_evidence_changes_nothing() {
        let (c, mut st) = (cfg::<f64>(), RodMonitorState::default());
        for _ in 0..9 {
            step(&c, &mut st, &input(m_y(), [0.0; 3]));
        }
        // Nine counts: a tenth bad cycle would fail y. Unusable samples neither count nor reset.
        for bad in [
            RodMonitorInput {
                driven_dipole_b_am2: Vector3::new(0.0, 0.1, 0.0),
                sensed_current_a: None,
            },
            input(m_y(), [f64::NAN, 0.0, 0.0]),
            input([0.0, f64::INFINITY, 0.0], [0.0; 3]),
        ] {
            let out = step(&c, &mut st, &bad);
            assert_eq!(out.failed, [false; 3]);
            assert!(out.status.contains(Status::STALE));
        }
        assert_eq!(
            step(&c, &mut st, &input(m_y(), [0.0; 3])).failed,
            [false, true, false]
        );
    }

    #[test]
    fn config_rejects_bad_fields() {
        let g = Vector3::repeat(2.0_f64);
        for (r, field) in [
            (RodMonitorConfig::new(g, 0.0, 0.1, 10), "abs_tol_a"),
            (RodMonitorConfig::new(g, f64::NAN, 0.1, 10), "abs_tol_a"),
            (RodMonitorConfig::new(g, 5e-3, -0.1, 10), "rel_tol"),
            (RodMonitorConfig::new(g, 5e-3, 1.0, 10), "rel_tol"),
            (
                RodMonitorConfig::new(g, 5e-3, 0.1, 10_001),
                "persistence_cycles",
            ),
            (
                RodMonitorConfig::new(Vector3::new(2.0, -1.0, 2.0), 5e-3, 0.1, 10),
                "gain_am2_per_a",
            ),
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
        /// Any bits: no panic, verdicts only ever turn on, and a rod whose reading matches its command to
        /// the threshold is never declared failed by that step.
        #[test]
        fn any_bits_monotone_and_consistent_rods_kept(
            m in prop::array::uniform3(any::<f64>()),
            i in prop::array::uniform3(any::<f64>()),
            prior in any::<[bool; 3]>(),
        ) {
            let c = cfg::<f64>();
            let mut st = RodMonitorState { count: [9; 3], failed: prior };
            let out = step(&c, &mut st, &input(m, i));
            for k in 0..3 {
                prop_assert!(out.failed[k] || !prior[k]);
                let e = m[k] / 2.0;
                if !prior[k] && m.iter().chain(i.iter()).all(|x| x.is_finite())
                    && (i[k] - e).abs() <= 5e-3 + 0.1 * e.abs() {
                    prop_assert!(!out.failed[k]);
                }
            }
        }
    }
}
