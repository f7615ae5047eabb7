//! Pieces shared by the sensor health monitors ([`super::mag_monitor`], [`super::gyro_monitor`]): the
//! frozen-output test, the persistence counter and the range of their cycle counts.
//!
//! Not from the seeds. A healthy sensor's samples always differ by noise, so a run of bit-identical
//! samples means a hung interface or a latched converter; an inconsistency must persist for a number of
//! cycles before it declares a failure, and one consistent cycle restarts that count.

use crate::Real;
use crate::error::ConfigError;
use nalgebra::Vector3;

/// Counts consecutive bit-identical vector samples.
///
/// ```
/// use adcs_core::estimation::fdir::RepeatCount;
/// use nalgebra::Vector3;
/// let mut r = RepeatCount::<f32>::new();
/// assert_eq!(r.update(&Vector3::new(1.0, 2.0, 3.0)), 1);
/// assert_eq!(r.update(&Vector3::new(1.0, 2.0, 3.0)), 2);
/// assert_eq!(r.update(&Vector3::new(1.0, 2.0, 3.5)), 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RepeatCount<T: nalgebra::Scalar> {
    pub(crate) last: Vector3<T>,
    pub(crate) identical: u16,
}

impl<T: Real> RepeatCount<T> {
    /// No sample yet (the first sample counts 1).
    ///
    /// ```
    /// assert_eq!(adcs_core::estimation::fdir::RepeatCount::<f64>::new().identical(), 0);
    /// ```
    pub fn new() -> Self {
        Self {
            last: Vector3::zeros(),
            identical: 0,
        }
    }

    /// Records `v` and returns how many consecutive samples, this one included, were identical (`==`
    /// per component: ±0 compare equal). The count saturates at `u16::MAX`.
    ///
    /// ```
    /// # use adcs_core::estimation::fdir::RepeatCount;
    /// let mut r = RepeatCount::<f64>::new();
    /// r.update(&nalgebra::Vector3::new(0.1, 0.0, 0.0));
    /// assert_eq!(r.identical(), 1);
    /// ```
    pub fn update(&mut self, v: &Vector3<T>) -> u16 {
        let l = &self.last;
        self.identical = if v.x == l.x && v.y == l.y && v.z == l.z {
            self.identical.saturating_add(1)
        } else {
            1
        };
        self.last = *v;
        self.identical
    }

    /// The current run length.
    ///
    /// ```
    /// assert_eq!(adcs_core::estimation::fdir::RepeatCount::<f32>::new().identical(), 0);
    /// ```
    pub fn identical(&self) -> u16 {
        self.identical
    }
}

impl<T: Real> Default for RepeatCount<T> {
    fn default() -> Self {
        Self::new()
    }
}

/// One cycle of a persistence counter: `+1` (saturating) when `inconsistent`, else back to 0; returns
/// the new count.
///
/// ```
/// let mut c = 0;
/// assert_eq!(adcs_core::estimation::fdir::persist(&mut c, true), 1);
/// assert_eq!(adcs_core::estimation::fdir::persist(&mut c, false), 0);
/// ```
#[inline]
pub fn persist(count: &mut u16, inconsistent: bool) -> u16 {
    *count = if inconsistent {
        count.saturating_add(1)
    } else {
        0
    };
    *count
}

/// Checks a monitor's persistence (`[1, 10000]` cycles) and frozen-output length (`[2, 10000]`).
///
/// ```
/// use adcs_core::estimation::fdir::check_cycles;
/// assert!(check_cycles(30, 50).is_ok());
/// assert!(check_cycles(0, 50).is_err());
/// assert!(check_cycles(30, 1).is_err());
/// ```
pub fn check_cycles(persistence_cycles: u16, frozen_cycles: u16) -> Result<(), ConfigError> {
    if !(1..=10_000).contains(&persistence_cycles) {
        return Err(ConfigError::OutOfRange {
            field: "persistence_cycles",
            allowed: "[1, 10000]",
        });
    }
    if !(2..=10_000).contains(&frozen_cycles) {
        return Err(ConfigError::OutOfRange {
            field: "frozen_cycles",
            allowed: "[2, 10000]",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeat_count_saturates_and_restarts() {
        let mut r = RepeatCount::<f32>::new();
        let v = Vector3::new(1.0, -2.0, 3.0);
        for _ in 0..70_000 {
            r.update(&v);
        }
        assert_eq!(r.identical(), u16::MAX);
        // A NaN never equals itself: a NaN sample restarts the run (the monitors skip them anyway).
        assert_eq!(r.update(&Vector3::new(f32::NAN, 0.0, 0.0)), 1);
        assert_eq!(r.update(&Vector3::new(f32::NAN, 0.0, 0.0)), 1);
        // −0 equals +0.
        r.update(&Vector3::new(0.0, 0.0, 0.0));
        assert_eq!(r.update(&Vector3::new(-0.0, 0.0, 0.0)), 2);
    }

    #[test]
    fn persist_saturates() {
        let mut c = u16::MAX - 1;
        assert_eq!(persist(&mut c, true), u16::MAX);
        assert_eq!(persist(&mut c, true), u16::MAX);
        assert_eq!(persist(&mut c, false), 0);
    }
}
