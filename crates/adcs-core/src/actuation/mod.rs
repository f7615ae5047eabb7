//! Actuator allocation: the magnetorquer dipole law of seed B eqs. (5)–(7), saturation, rod drive.
//!
//! * [`dipole`]: torque demand → dipole `L = B×u/|B|²` with per-axis limits and a minimum-|B| guard;
//!   with failed rods, the least-squares re-allocation over the healthy ones (`allocate_with_failed`).
//! * [`rod_drive`]: dipole → per-rod current and PWM duty, with a failed-rod mask.
//! * [`rod_monitor`]: FDIR, a rod declared failed when its sensed coil current disagrees with its drive.

use crate::sample::Status;
use nalgebra::Vector3;

pub mod dipole;
pub mod rod_drive;
pub mod rod_monitor;

/// A magnetic dipole command in body axes (A·m²) with the status of the step that produced it.
///
/// ```
/// use adcs_core::actuation::DipoleCommand;
/// use adcs_core::control::Status;
/// let c = DipoleCommand::<f32>::zero(Status::FIELD_WEAK);
/// assert_eq!(c.dipole_b_am2, nalgebra::Vector3::zeros());
/// assert!(c.status.contains(Status::FIELD_WEAK | Status::ZEROED));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DipoleCommand<T: nalgebra::Scalar> {
    /// Commanded dipole in body axes, A·m².
    pub dipole_b_am2: Vector3<T>,
    /// Why the dipole is what it is.
    pub status: Status,
}

impl<T: crate::Real> DipoleCommand<T> {
    /// The safe command: zero dipole, `status | ZEROED`.
    ///
    /// ```
    /// let c = adcs_core::actuation::DipoleCommand::<f64>::zero(adcs_core::control::Status::OK);
    /// assert!(c.status.contains(adcs_core::control::Status::ZEROED));
    /// ```
    #[inline]
    pub fn zero(status: Status) -> Self {
        Self {
            dipole_b_am2: Vector3::zeros(),
            status: status | Status::ZEROED,
        }
    }
}

pub use crate::sample::MagSample;
