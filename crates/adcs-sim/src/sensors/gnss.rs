//! GNSS receiver: inertial position and velocity with white Gaussian noise per axis.
//!
//! NOTE: a simple model — no latency, clock error or outages; a receiver reports in an Earth-fixed frame,
//! converted here already to the simulator's inertial frame.

use super::{gaussian3, rng};
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

/// GNSS receiver.
#[derive(Debug, Clone)]
pub struct Gnss {
    pos_std_m: f64,
    vel_std_m_s: f64,
    rng: ChaCha8Rng,
}

impl Gnss {
    /// Noise standard deviations per axis; noise from `rng(seed, stream)`.
    ///
    /// ```
    /// use adcs_sim::sensors::gnss::Gnss;
    /// assert!(Gnss::new(10.0, 0.1, 1, 4).is_ok() && Gnss::new(f64::NAN, 0.1, 1, 4).is_err());
    /// ```
    pub fn new(
        pos_std_m: f64,
        vel_std_m_s: f64,
        seed: u64,
        stream: u64,
    ) -> Result<Self, ConfigError> {
        Ok(Self {
            pos_std_m: check::non_negative(pos_std_m, "pos_std_m")?,
            vel_std_m_s: check::non_negative(vel_std_m_s, "vel_std_m_s")?,
            rng: rng(seed, stream),
        })
    }

    /// Measured `(r_i, v_i)`.
    ///
    /// ```
    /// use adcs_sim::sensors::gnss::Gnss;
    /// use nalgebra::Vector3;
    /// let mut g = Gnss::new(0.0, 0.0, 1, 4).unwrap();
    /// let r = Vector3::new(7e6, 0.0, 0.0);
    /// assert_eq!(g.measure(&r, &Vector3::zeros()).0, r);
    /// ```
    pub fn measure(
        &mut self,
        r_i_m: &Vector3<f64>,
        v_i_m_s: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let dr = gaussian3(&mut self.rng, self.pos_std_m);
        let dv = gaussian3(&mut self.rng, self.vel_std_m_s);
        (r_i_m + dr, v_i_m_s + dv)
    }
}
