//! Magnetorquer coil current sense: the current each rod carried during the tick's drive, with white
//! noise (a shunt and ADC per rod driver). A failed (open) rod carries nothing, so it reads noise only:
//! this is what the flight software's rod monitor (`adcs_core::actuation::rod_monitor`) compares with the
//! dipole it commanded.

use super::{gaussian3, rng};
use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

/// Current sense of the three rods.
#[derive(Debug, Clone)]
pub struct RodCurrentSense {
    noise_a: f64,
    rng: ChaCha8Rng,
}

impl RodCurrentSense {
    /// White noise `noise_a` (1σ per rod, A, finite and in `[0, 1]`), random stream `stream` of `seed`.
    ///
    /// ```
    /// use adcs_sim::sensors::rod_current::RodCurrentSense;
    /// assert!(RodCurrentSense::new(1e-3, 1, 5).is_ok());
    /// assert!(RodCurrentSense::new(-1.0, 1, 5).is_err());
    /// ```
    pub fn new(noise_a: f64, seed: u64, stream: u64) -> Result<Self, adcs_core::ConfigError> {
        if !(noise_a.is_finite() && (0.0..=1.0).contains(&noise_a)) {
            return Err(adcs_core::ConfigError::OutOfRange {
                field: "rod_current_noise_a",
                allowed: "[0, 1]",
            });
        }
        Ok(Self {
            noise_a,
            rng: rng(seed, stream),
        })
    }

    /// The sensed currents for rods that carried `current_a` (A, body axes).
    ///
    /// ```
    /// use adcs_sim::sensors::rod_current::RodCurrentSense;
    /// use nalgebra::Vector3;
    /// let mut s = RodCurrentSense::new(0.0, 1, 5).unwrap();
    /// assert_eq!(s.measure(&Vector3::new(0.1, 0.0, -0.05)), Vector3::new(0.1, 0.0, -0.05));
    /// ```
    pub fn measure(&mut self, current_a: &Vector3<f64>) -> Vector3<f64> {
        if self.noise_a > 0.0 {
            current_a + gaussian3(&mut self.rng, self.noise_a)
        } else {
            *current_a
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_the_configured_sigma_and_zero_mean() {
        let mut s = RodCurrentSense::new(2e-3, 3, 5).unwrap();
        let n = 20_000;
        let (mut sum, mut sq) = (Vector3::zeros(), Vector3::zeros());
        for _ in 0..n {
            let e = s.measure(&Vector3::new(0.05, -0.05, 0.0)) - Vector3::new(0.05, -0.05, 0.0);
            sum += e;
            sq += e.component_mul(&e);
        }
        let (mean, rms) = (sum / n as f64, (sq / n as f64).map(f64::sqrt));
        // Standard error of the mean 2e-3/√20000 = 1.4e-5 (5σ: 7e-5); of the σ estimate 0.5 %, 3 % bound.
        assert!(mean.abs().max() < 7e-5, "{mean:?}");
        assert!(
            (rms / 2e-3 - Vector3::repeat(1.0)).abs().max() < 0.03,
            "{rms:?}"
        );
    }
}
