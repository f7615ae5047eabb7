//! Implements the conversion of a body dipole command into per-rod currents and PWM duty cycles for three
//! magnetorquer rods along the body axes (seed B §B.5 "Hardware": three identical electromagnets with
//! dipoles parallel to `Ox1, Ox2, Ox3`), from a linear rod model `m_k = g_k·i_k` (A·m² per A) with a
//! maximum current `i_max,k`.
//!
//! * `i = m ∘ (1/g)`; if any `|i_k| > i_max,k` the whole current vector is scaled down (direction of the
//!   dipole kept, as in [`super::dipole`]);
//! * duty `d_k = i_k / i_max,k ∈ [−1, 1]` (signed: the sign selects the H-bridge direction);
//! * a failed rod (mask) is driven at zero current and `ROD_FAILED` is reported. NOTE: the remaining rods
//!   keep their components; the dipole then lacks the failed axis, so the realized torque changes direction.
//!   Re-allocating over the healthy rods needs the field and belongs to the allocation, not to the drive:
//!   [`super::dipole::allocate_with_failed`] (whose dipole has the failed components exactly zero, so the
//!   mask here then changes nothing).
//!
//! Cost: 3 multiplications, the saturation test, 3 multiplications for the duty (reciprocals precomputed).

use crate::Real;
use crate::actuation::dipole::{Boxed, clamp_sym, fit_box};
use crate::error::{ConfigError, check};
use crate::math::lin3;
use crate::math::vector::all_finite;
use crate::sample::Status;
use nalgebra::Vector3;

/// Validated rod model.
///
/// ```
/// use adcs_core::actuation::rod_drive::RodConfig;
/// use nalgebra::Vector3;
/// let cfg = RodConfig::new(Vector3::repeat(2.0_f32), Vector3::repeat(0.1)).unwrap();
/// assert!((cfg.max_dipole_b_am2().x - 0.2).abs() < 1e-7);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodConfig<T: nalgebra::Scalar> {
    inv_gain_a_per_am2: Vector3<T>,
    max_current_a: Vector3<T>,
    inv_max_current_per_a: Vector3<T>,
    max_dipole_b_am2: Vector3<T>,
}

impl<T: Real> RodConfig<T> {
    /// Rod gains `g_k` (`> 0`, A·m² per A) and maximum currents (`> 0`, A).
    ///
    /// ```
    /// use adcs_core::actuation::rod_drive::RodConfig;
    /// use nalgebra::Vector3;
    /// assert!(RodConfig::new(Vector3::new(2.0_f64, 0.0, 2.0), Vector3::repeat(0.1)).is_err());
    /// ```
    pub fn new(gain_am2_per_a: Vector3<T>, max_current_a: Vector3<T>) -> Result<Self, ConfigError> {
        check::positive3(&gain_am2_per_a, "gain_am2_per_a")?;
        check::positive3(&max_current_a, "max_current_a")?;
        let inv_gain = gain_am2_per_a.map(|g| T::one() / g);
        let inv_max = max_current_a.map(|i| T::one() / i);
        let max_dipole = gain_am2_per_a.component_mul(&max_current_a);
        for x in inv_gain
            .iter()
            .chain(inv_max.iter())
            .chain(max_dipole.iter())
        {
            check::positive(*x, "gain_am2_per_a")?;
        }
        Ok(Self {
            inv_gain_a_per_am2: inv_gain,
            max_current_a,
            inv_max_current_per_a: inv_max,
            max_dipole_b_am2: max_dipole,
        })
    }

    /// Largest dipole per axis, `g_k·i_max,k` (A·m²): the limit to give [`super::dipole::DipoleConfig`].
    ///
    /// ```
    /// # use adcs_core::actuation::rod_drive::RodConfig;
    /// # use nalgebra::Vector3;
    /// let cfg = RodConfig::new(Vector3::new(1.0_f64, 2.0, 3.0), Vector3::repeat(0.5)).unwrap();
    /// assert_eq!(cfg.max_dipole_b_am2(), Vector3::new(0.5, 1.0, 1.5));
    /// ```
    pub fn max_dipole_b_am2(&self) -> Vector3<T> {
        self.max_dipole_b_am2
    }

    /// Maximum currents, A.
    ///
    /// ```
    /// # use adcs_core::actuation::rod_drive::{drive, RodConfig};
    /// # use nalgebra::Vector3;
    /// let cfg = RodConfig::new(Vector3::repeat(1.0_f64), Vector3::repeat(0.5)).unwrap();
    /// // i = m / g: 0.25 A·m² on a 1 A·m²/A rod is 0.25 A, half of the 0.5 A maximum (duty 0.5).
    /// let c = drive(&cfg, &Vector3::new(0.0, 0.25, 0.0), [false; 3]);
    /// assert_eq!((c.current_a.y, c.duty.y), (0.25, 0.5));
    /// ```
    pub fn max_current_a(&self) -> Vector3<T> {
        self.max_current_a
    }
}

/// Per-rod drive command.
///
/// ```
/// use adcs_core::actuation::rod_drive::RodCommand;
/// let c = RodCommand::<f32>::zero(adcs_core::control::Status::OK);
/// assert_eq!(c.duty, nalgebra::Vector3::zeros());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodCommand<T: nalgebra::Scalar> {
    /// Signed current per rod, A (`|i_k| ≤ i_max,k`).
    pub current_a: Vector3<T>,
    /// Signed PWM duty per rod in `[−1, 1]`.
    pub duty: Vector3<T>,
    /// Status flags.
    pub status: Status,
}

impl<T: Real> RodCommand<T> {
    /// All rods off, `status | ZEROED`.
    ///
    /// ```
    /// let c = adcs_core::actuation::rod_drive::RodCommand::<f64>::zero(adcs_core::control::Status::OK);
    /// assert!(c.status.contains(adcs_core::control::Status::ZEROED));
    /// ```
    pub fn zero(status: Status) -> Self {
        Self {
            current_a: Vector3::zeros(),
            duty: Vector3::zeros(),
            status: status | Status::ZEROED,
        }
    }
}

/// Converts a body dipole (A·m²) to rod currents and duties; `failed[k]` forces rod `k` off.
///
/// ```
/// use adcs_core::actuation::rod_drive::{drive, RodConfig};
/// use adcs_core::control::Status;
/// use nalgebra::Vector3;
/// let cfg = RodConfig::new(Vector3::repeat(2.0_f64), Vector3::repeat(0.1)).unwrap();
/// let c = drive(&cfg, &Vector3::new(0.1, -0.2, 0.0), [false, false, false]);
/// assert_eq!(c.current_a, Vector3::new(0.05, -0.1, 0.0));
/// assert_eq!(c.duty, Vector3::new(0.5, -1.0, 0.0));
/// let f = drive(&cfg, &Vector3::new(0.1, -0.2, 0.0), [true, false, false]);
/// assert_eq!(f.current_a.x, 0.0);
/// assert!(f.status.contains(Status::ROD_FAILED));
/// ```
#[inline]
pub fn drive<T: Real>(
    cfg: &RodConfig<T>,
    dipole_b_am2: &Vector3<T>,
    failed: [bool; 3],
) -> RodCommand<T> {
    if !all_finite(dipole_b_am2) {
        return RodCommand::zero(Status::DEMAND_INVALID);
    }
    let mut status = Status::OK;
    let mut i = lin3::cmul(dipole_b_am2, &cfg.inv_gain_a_per_am2);
    let [fx, fy, fz] = failed;
    if fx || fy || fz {
        status |= Status::ROD_FAILED;
        if fx {
            i.x = T::zero();
        }
        if fy {
            i.y = T::zero();
        }
        if fz {
            i.z = T::zero();
        }
    }
    // One pass: inside test, finiteness, scaling (bit-for-bit `saturate_box_exact`).
    match fit_box(&i, &cfg.max_current_a) {
        Boxed::Inside(v) => i = v,
        Boxed::Scaled(v) => {
            status |= Status::SATURATED;
            i = v;
        }
        Boxed::NonFinite => return RodCommand::zero(status | Status::OVERFLOW),
    }
    // The duty of a saturated channel is exactly ±1 up to rounding; clamp so rounding cannot exceed it.
    let one = T::one();
    let d = lin3::cmul(&i, &cfg.inv_max_current_per_a);
    let duty = Vector3::new(
        clamp_sym(d.x, one),
        clamp_sym(d.y, one),
        clamp_sym(d.z, one),
    );
    RodCommand {
        current_a: i,
        duty,
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::dipole::tests::{v3, within};
    use proptest::prelude::*;

    #[test]
    fn saturation_scales_all_rods() {
        // Demand twice the x capability: every current halves (exact in binary), duty x = −1 exactly.
        let cfg = RodConfig::new(Vector3::new(2.0_f64, 4.0, 1.0), Vector3::repeat(0.1)).unwrap();
        let c = drive(&cfg, &Vector3::new(-0.4, 0.2, 0.05), [false; 3]);
        assert!(c.status.contains(Status::SATURATED));
        assert_eq!(c.current_a, Vector3::new(-0.1, 0.025, 0.025));
        assert_eq!(c.duty.x, -1.0);
        assert!((c.duty.y - 0.25).abs() < 1e-15);
    }

    #[test]
    fn failed_rod_is_off_and_others_kept() {
        let cfg = RodConfig::new(Vector3::repeat(1.0_f32), Vector3::repeat(0.2)).unwrap();
        let c = drive(&cfg, &Vector3::new(0.1, 0.1, -0.1), [false, false, true]);
        assert_eq!(c.current_a, Vector3::new(0.1, 0.1, 0.0));
        assert!(c.status.contains(Status::ROD_FAILED) && !c.status.contains(Status::ZEROED));
        let n = drive(&cfg, &Vector3::new(f32::NAN, 0.0, 0.0), [false; 3]);
        assert!(n.status.contains(Status::DEMAND_INVALID) && n.current_a == Vector3::zeros());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_within_current_and_duty(m in v3(), failed in any::<[bool; 3]>()) {
            let imax = Vector3::new(0.1_f32, 0.2, 0.05);
            let cfg = RodConfig::new(Vector3::new(2.0, 1.5, 3.0), imax).unwrap();
            let c = drive(&cfg, &m, failed);
            prop_assert!(within(&c.current_a, &imax));
            prop_assert!(within(&c.duty, &Vector3::repeat(1.0)));
            for (k, f) in failed.iter().enumerate() {
                if *f { prop_assert!(c.current_a[k] == 0.0 && c.duty[k] == 0.0); }
            }
        }
    }
}
