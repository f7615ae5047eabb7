//! Two-axis fine sun sensor.
//!
//! Sensor frame `s` with boresight `+z_s`, mounted by `q_bs` (sensor → body). The Sun unit vector in
//! sensor axes `ŝ_s` gives the two angles `α = atan2(s_x, s_z)`, `β = atan2(s_y, s_z)`; each gets white
//! Gaussian noise `σ` (rad). The sample is valid when the Sun is in front (`s_z > 0`), within the
//! half-angle field of view of the boresight, and the illuminated fraction of the disc is at least
//! `min_illumination` (eclipse gives no sample). The measured unit vector is
//! `normalise(tan α, tan β, 1)` in sensor axes.

use super::{gaussian, rng};
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::{UnitQuaternion, Vector3};
use rand_chacha::ChaCha8Rng;

/// Fine sun sensor parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FineSunConfig {
    /// Mounting, sensor → body.
    pub q_bs: UnitQuaternion<f64>,
    /// Half-angle of the (conical) field of view (rad), in (0, π/2).
    pub fov_half_angle_rad: f64,
    /// Angle noise per axis (rad).
    pub noise_std_rad: f64,
    /// Minimum illuminated fraction of the solar disc for a valid sample, in [0, 1].
    pub min_illumination: f64,
}

/// One valid sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FineSunSample {
    /// Angle about the sensor y axis, `atan2(s_x, s_z)` (rad).
    pub alpha_rad: f64,
    /// Angle about the sensor x axis, `atan2(s_y, s_z)` (rad).
    pub beta_rad: f64,
    /// Measured Sun unit vector, sensor axes.
    pub sun_s: Vector3<f64>,
}

/// Fine sun sensor with its noise generator.
#[derive(Debug, Clone)]
pub struct FineSunSensor {
    cfg: FineSunConfig,
    cos_fov: f64,
    rng: ChaCha8Rng,
}

impl FineSunSensor {
    /// Validates; noise from `rng(seed, stream)`.
    ///
    /// ```
    /// use adcs_sim::sensors::fine_sun::{FineSunConfig, FineSunSensor};
    /// use nalgebra::UnitQuaternion;
    /// let c = FineSunConfig { q_bs: UnitQuaternion::identity(), fov_half_angle_rad: 1.0, noise_std_rad: 1e-3, min_illumination: 0.5 };
    /// assert!(FineSunSensor::new(c, 1, 3).is_ok());
    /// assert!(FineSunSensor::new(FineSunConfig { fov_half_angle_rad: 2.0, ..c }, 1, 3).is_err());
    /// ```
    pub fn new(cfg: FineSunConfig, seed: u64, stream: u64) -> Result<Self, ConfigError> {
        if !cfg.q_bs.coords.iter().all(|x| x.is_finite()) {
            return Err(ConfigError::NonFinite("q_bs"));
        }
        let fov = check::in_range(
            cfg.fov_half_angle_rad,
            f64::MIN_POSITIVE,
            core::f64::consts::FRAC_PI_2 - 1e-6,
            "fov_half_angle_rad",
            "(0, pi/2)",
        )?;
        check::non_negative(cfg.noise_std_rad, "noise_std_rad")?;
        check::in_range(cfg.min_illumination, 0.0, 1.0, "min_illumination", "[0, 1]")?;
        Ok(Self {
            cfg,
            cos_fov: fov.cos(),
            rng: rng(seed, stream),
        })
    }

    /// Sample for the unit Sun direction `sun_b` (body axes) and illuminated fraction `illumination`;
    /// `None` outside the field of view, in eclipse, or for non-finite input.
    ///
    /// ```
    /// use adcs_sim::sensors::fine_sun::{FineSunConfig, FineSunSensor};
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let c = FineSunConfig { q_bs: UnitQuaternion::identity(), fov_half_angle_rad: 1.0, noise_std_rad: 0.0, min_illumination: 0.5 };
    /// let mut f = FineSunSensor::new(c, 1, 3).unwrap();
    /// let s = f.measure(&Vector3::new(0.1, 0.0, 1.0).normalize(), 1.0).unwrap();
    /// assert!((s.alpha_rad - 0.1f64.atan()).abs() < 1e-15 && s.beta_rad == 0.0);
    /// assert!(f.measure(&Vector3::new(0.0, 0.0, -1.0), 1.0).is_none());
    /// assert!(f.measure(&Vector3::z(), 0.0).is_none());
    /// ```
    pub fn measure(&mut self, sun_b: &Vector3<f64>, illumination: f64) -> Option<FineSunSample> {
        // Draw the noise first so that the stream advances identically whether or not the sample is valid.
        let na = gaussian(&mut self.rng, self.cfg.noise_std_rad);
        let nb = gaussian(&mut self.rng, self.cfg.noise_std_rad);
        if !adcs_core::math::vector::all_finite(sun_b)
            || illumination.is_nan()
            || illumination < self.cfg.min_illumination
        {
            return None;
        }
        let s = self.cfg.q_bs.inverse_transform_vector(sun_b);
        let n = s.norm();
        if n == 0.0 || s.z / n < self.cos_fov {
            return None;
        }
        let alpha = s.x.atan2(s.z) + na;
        let beta = s.y.atan2(s.z) + nb;
        let v = Vector3::new(alpha.tan(), beta.tan(), 1.0);
        Some(FineSunSample {
            alpha_rad: alpha,
            beta_rad: beta,
            sun_s: v / v.norm(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mounting_and_fov_edge() {
        // Sensor boresight along body +x (rotate sensor z onto body x: +90° about y).
        let q_bs =
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), core::f64::consts::FRAC_PI_2);
        let c = FineSunConfig {
            q_bs,
            fov_half_angle_rad: 30f64.to_radians(),
            noise_std_rad: 0.0,
            min_illumination: 0.5,
        };
        let mut f = FineSunSensor::new(c, 1, 3).unwrap();
        let at = |deg: f64| Vector3::new(deg.to_radians().cos(), deg.to_radians().sin(), 0.0);
        let s = f.measure(&at(10.0), 1.0).unwrap();
        // Body y is sensor y: β = 10°, α = 0. Tolerance: rounding.
        assert!((s.beta_rad - 10f64.to_radians()).abs() < 1e-14 && s.alpha_rad.abs() < 1e-14);
        assert!(f.measure(&at(29.9), 1.0).is_some());
        assert!(f.measure(&at(30.1), 1.0).is_none());
        assert!(f.measure(&at(0.0), 0.49).is_none());
    }
}
