//! Control laws: quaternion feedback, the B-dot family, magnetorquer sun-pointing, momentum management.
//!
//! Every law has the shape of DESIGN.md: a validated `Config`, a `Default` `State`, and a `step` that cannot
//! fail. Outputs carry a [`Status`] word (a `u32` bitfield a log can record, defined in
//! [`crate::sample`] with the sensor samples) saying why an output was zeroed, saturated or held.
//!
//! * [`quaternion_feedback`]: PD/PID tracking on the error quaternion with gyroscopic and feedforward terms.
//! * [`bdot`], [`bcross`], [`bdot_bang_bang`]: detumbling (Avanzini & Giulietti 2012 gain); [`time_sharing`]:
//!   the magnetometer/torquer duty cycle.
//! * [`sun_pointing_seed_b`]: seed B laws (9) and (10); [`safe_sun_spin`]: major-axis spin, Sun-pointed.
//! * [`momentum_management`]: reaction-wheel momentum unloading with magnetorquers.

use nalgebra::Vector3;

pub mod bcross;
pub mod bdot;
pub mod bdot_bang_bang;
pub mod momentum_management;
pub mod quaternion_feedback;
pub mod safe_sun_spin;
pub mod sun_pointing_seed_b;
pub mod time_sharing;

#[cfg(test)]
pub(crate) mod testkit;

pub use crate::sample::Status;

/// A body-frame torque demand (N·m) with the status of the law that produced it.
///
/// ```
/// use adcs_core::control::{Status, TorqueCommand};
/// let c = TorqueCommand::<f32>::zero(Status::RATE_INVALID);
/// assert_eq!(c.torque_b_nm, nalgebra::Vector3::zeros());
/// assert!(c.status.contains(Status::ZEROED | Status::RATE_INVALID));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueCommand<T: nalgebra::Scalar> {
    /// Demanded torque in body axes, N·m.
    pub torque_b_nm: Vector3<T>,
    /// Why the torque is what it is.
    pub status: Status,
}

impl<T: crate::Real> TorqueCommand<T> {
    /// The safe command: zero torque, `status | ZEROED`.
    ///
    /// ```
    /// let c = adcs_core::control::TorqueCommand::<f64>::zero(adcs_core::control::Status::OK);
    /// assert_eq!(c.status, adcs_core::control::Status::ZEROED);
    /// ```
    #[inline]
    pub fn zero(status: Status) -> Self {
        Self {
            torque_b_nm: Vector3::zeros(),
            status: status | Status::ZEROED,
        }
    }
}
