//! Three-axis magnetometer.
//!
//! `B_meas = Q( S M B_true_b + K L_rods + b + n )`, with `M` the misalignment (body → sensor axes, near
//! identity), `S = diag(scale)`, `K` the interference of the active magnetorquer rods (T per A·m² of rod
//! dipole, so time-sharing — sampling with the rods off — removes it), `b` a constant bias, `n` white
//! Gaussian noise of standard deviation `noise_std_t` per axis, and `Q` rounding to the least significant
//! bit and clamping to the range.

use super::{finite_matrix, finite_vector, gaussian3, quantise, range, rng};
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::{Matrix3, Vector3};
use rand_chacha::ChaCha8Rng;

/// Magnetometer parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagnetometerConfig {
    /// White-noise standard deviation per axis (T).
    pub noise_std_t: f64,
    /// Constant bias, sensor axes (T).
    pub bias_t: Vector3<f64>,
    /// Scale factors per axis (1 = ideal).
    pub scale: Vector3<f64>,
    /// Misalignment, body → sensor axes (identity = ideal).
    pub misalignment: Matrix3<f64>,
    /// Interference of the rods: field (T, sensor axes) per unit rod dipole (A·m², body axes).
    pub rod_interference_t_per_am2: Matrix3<f64>,
    /// Quantisation step (T); 0 for none.
    pub lsb_t: f64,
    /// Full-scale range per axis (T); `f64::INFINITY` for none.
    pub range_t: f64,
}

impl MagnetometerConfig {
    /// An ideal sensor with white noise only.
    ///
    /// ```
    /// let c = adcs_sim::sensors::magnetometer::MagnetometerConfig::white(1e-7);
    /// assert_eq!(c.lsb_t, 0.0);
    /// ```
    pub fn white(noise_std_t: f64) -> Self {
        Self {
            noise_std_t,
            bias_t: Vector3::zeros(),
            scale: Vector3::repeat(1.0),
            misalignment: Matrix3::identity(),
            rod_interference_t_per_am2: Matrix3::zeros(),
            lsb_t: 0.0,
            range_t: f64::INFINITY,
        }
    }
}

/// Magnetometer with its noise generator.
#[derive(Debug, Clone)]
pub struct Magnetometer {
    cfg: MagnetometerConfig,
    gain: Matrix3<f64>,
    rng: ChaCha8Rng,
}

impl Magnetometer {
    /// Validates the configuration; noise from `rng(seed, stream)`.
    ///
    /// ```
    /// use adcs_sim::sensors::magnetometer::{Magnetometer, MagnetometerConfig};
    /// assert!(Magnetometer::new(MagnetometerConfig::white(1e-7), 1, 0).is_ok());
    /// assert!(Magnetometer::new(MagnetometerConfig::white(-1e-7), 1, 0).is_err());
    /// ```
    pub fn new(cfg: MagnetometerConfig, seed: u64, stream: u64) -> Result<Self, ConfigError> {
        check::non_negative(cfg.noise_std_t, "noise_std_t")?;
        finite_vector(&cfg.bias_t, "bias_t")?;
        finite_vector(&cfg.scale, "scale")?;
        finite_matrix(&cfg.misalignment, "misalignment")?;
        finite_matrix(
            &cfg.rod_interference_t_per_am2,
            "rod_interference_t_per_am2",
        )?;
        check::non_negative(cfg.lsb_t, "lsb_t")?;
        range(cfg.range_t, "range_t")?;
        Ok(Self {
            gain: Matrix3::from_diagonal(&cfg.scale) * cfg.misalignment,
            cfg,
            rng: rng(seed, stream),
        })
    }

    /// One sample (T, sensor axes) of the true field `b_true_b_t` (body axes) with the rods at
    /// `rod_dipole_b_am2` at the sampling instant.
    ///
    /// ```
    /// use adcs_sim::sensors::magnetometer::{Magnetometer, MagnetometerConfig};
    /// use nalgebra::Vector3;
    /// let mut m = Magnetometer::new(MagnetometerConfig::white(0.0), 1, 0).unwrap();
    /// let b = Vector3::new(2e-5, -1e-5, 3e-5);
    /// assert_eq!(m.measure(&b, &Vector3::zeros()), b);
    /// ```
    pub fn measure(
        &mut self,
        b_true_b_t: &Vector3<f64>,
        rod_dipole_b_am2: &Vector3<f64>,
    ) -> Vector3<f64> {
        let noise = gaussian3(&mut self.rng, self.cfg.noise_std_t);
        let raw = self.gain * b_true_b_t
            + self.cfg.rod_interference_t_per_am2 * rod_dipole_b_am2
            + self.cfg.bias_t
            + noise;
        raw.map(|x| quantise(x, self.cfg.lsb_t, self.cfg.range_t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_part_with_literal_numbers() {
        let mut cfg = MagnetometerConfig::white(0.0);
        cfg.bias_t = Vector3::new(1e-7, 0.0, -1e-7);
        cfg.scale = Vector3::new(1.01, 1.0, 0.99);
        cfg.rod_interference_t_per_am2 = Matrix3::identity() * 1e-6;
        cfg.lsb_t = 1e-8;
        cfg.range_t = 6e-5;
        let mut m = Magnetometer::new(cfg, 3, 0).unwrap();
        let y = m.measure(
            &Vector3::new(2e-5, 1e-4, -3e-5),
            &Vector3::new(0.1, 0.0, 0.0),
        );
        // x: 1.01·2e-5 + 1e-7 (rod) + 1e-7 = 2.04e-5; y clamps at 6e-5; z: −0.99·3e-5 − 1e-7 = −2.98e-5.
        assert!((y.x - 2.04e-5).abs() < 1e-15);
        assert_eq!(y.y, 6e-5);
        assert!((y.z + 2.98e-5).abs() < 1e-15);
        // Quantised to 1e-8: every component is an integer number of LSBs (within rounding).
        for c in y.iter() {
            assert!(((c / 1e-8) - (c / 1e-8).round()).abs() < 1e-6);
        }
    }
}
