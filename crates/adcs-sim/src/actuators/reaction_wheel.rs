//! Reaction-wheel drive: turns a commanded motor torque into the torque the motor applies, with a torque
//! limit, torque quantisation and a speed limit; and a tachometer.
//!
//! The physical wheel (rotor inertia, friction) is [`crate::dynamics::WheelParams`], integrated by the
//! dynamics. Here, at each flight-software tick: `τ = clamp(Q(τ_cmd), ±τ_max)`, and `τ = 0` when the wheel is
//! at or beyond `±Ω_max` and `τ` would speed it up further (the drive's overspeed protection, evaluated at
//! the tick and held over it). The net torque on the rotor is this minus friction, so friction shows up as
//! a torque error the control loop must absorb (a real drive's speed loop would partly compensate it; not
//! modelled).

use adcs_core::ConfigError;
use adcs_core::error::check;

/// Drive limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelDriveConfig {
    /// Maximum motor torque magnitude (N·m).
    pub max_torque_nm: f64,
    /// Maximum wheel speed magnitude (rad/s).
    pub max_speed_rad_s: f64,
    /// Torque command quantisation (N·m); 0 for none.
    pub torque_lsb_nm: f64,
    /// Tachometer quantisation (rad/s); 0 for none.
    pub speed_lsb_rad_s: f64,
}

/// Validated drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelDrive {
    cfg: WheelDriveConfig,
}

impl WheelDrive {
    /// Validates the limits.
    ///
    /// ```
    /// use adcs_sim::actuators::reaction_wheel::{WheelDrive, WheelDriveConfig};
    /// let c = WheelDriveConfig { max_torque_nm: 1e-3, max_speed_rad_s: 600.0, torque_lsb_nm: 0.0, speed_lsb_rad_s: 0.0 };
    /// assert!(WheelDrive::new(c).is_ok());
    /// assert!(WheelDrive::new(WheelDriveConfig { max_torque_nm: 0.0, ..c }).is_err());
    /// ```
    pub fn new(cfg: WheelDriveConfig) -> Result<Self, ConfigError> {
        check::positive(cfg.max_torque_nm, "max_torque_nm")?;
        check::positive(cfg.max_speed_rad_s, "max_speed_rad_s")?;
        check::non_negative(cfg.torque_lsb_nm, "torque_lsb_nm")?;
        check::non_negative(cfg.speed_lsb_rad_s, "speed_lsb_rad_s")?;
        Ok(Self { cfg })
    }

    /// Motor torque (N·m) applied over the next tick for command `cmd_nm` at wheel speed `speed_rad_s`.
    /// Non-finite command → 0.
    ///
    /// ```
    /// use adcs_sim::actuators::reaction_wheel::{WheelDrive, WheelDriveConfig};
    /// let c = WheelDriveConfig { max_torque_nm: 1e-3, max_speed_rad_s: 600.0, torque_lsb_nm: 0.0, speed_lsb_rad_s: 0.0 };
    /// let d = WheelDrive::new(c).unwrap();
    /// assert_eq!(d.motor_torque_nm(5e-3, 0.0), 1e-3);
    /// assert_eq!(d.motor_torque_nm(5e-4, 600.0), 0.0);   // overspeed: no further acceleration
    /// assert_eq!(d.motor_torque_nm(-5e-4, 600.0), -5e-4); // braking allowed
    /// ```
    pub fn motor_torque_nm(&self, cmd_nm: f64, speed_rad_s: f64) -> f64 {
        if !cmd_nm.is_finite() {
            return 0.0;
        }
        let q = if self.cfg.torque_lsb_nm > 0.0 {
            (cmd_nm / self.cfg.torque_lsb_nm).round() * self.cfg.torque_lsb_nm
        } else {
            cmd_nm
        };
        let tau = q.clamp(-self.cfg.max_torque_nm, self.cfg.max_torque_nm);
        let over = speed_rad_s.abs() >= self.cfg.max_speed_rad_s;
        if over && tau * speed_rad_s > 0.0 {
            0.0
        } else {
            tau
        }
    }

    /// Tachometer reading (rad/s), quantised.
    ///
    /// ```
    /// use adcs_sim::actuators::reaction_wheel::{WheelDrive, WheelDriveConfig};
    /// let c = WheelDriveConfig { max_torque_nm: 1e-3, max_speed_rad_s: 600.0, torque_lsb_nm: 0.0, speed_lsb_rad_s: 0.5 };
    /// assert_eq!(WheelDrive::new(c).unwrap().tachometer_rad_s(10.3), 10.5);
    /// ```
    pub fn tachometer_rad_s(&self, speed_rad_s: f64) -> f64 {
        crate::sensors::quantise(speed_rad_s, self.cfg.speed_lsb_rad_s, f64::INFINITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantisation_then_limit() {
        let c = WheelDriveConfig {
            max_torque_nm: 1e-3,
            max_speed_rad_s: 600.0,
            torque_lsb_nm: 1e-5,
            speed_lsb_rad_s: 0.0,
        };
        let d = WheelDrive::new(c).unwrap();
        assert!((d.motor_torque_nm(1.26e-4, 0.0) - 1.3e-4).abs() < 1e-18);
        assert_eq!(d.motor_torque_nm(-2e-3, -700.0), 0.0);
        assert_eq!(d.motor_torque_nm(2e-3, -700.0), 1e-3);
        assert_eq!(d.motor_torque_nm(f64::NAN, 0.0), 0.0);
    }
}
