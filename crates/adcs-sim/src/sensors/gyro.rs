//! Three-axis rate gyro with angle random walk (ARW), rate random walk (RRW) and a first-order
//! Gauss–Markov bias instability, discretised exactly for the sample interval `dt`.
//!
//! Continuous model per axis: `ω_m(t) = ω(t) + b(t) + β(t) + η_v(t)`, with `η_v` white of density `N`
//! (rad/√s, ARW), `ḃ = η_u` white of density `K` (rad/s/√s, RRW), and `β̇ = −β/τ_c + η_β` an
//! Ornstein–Uhlenbeck process of stationary standard deviation `σ_β` (rad/s, bias instability).
//!
//! The sample is the average of `ω_m` over `[t_k, t_k + dt]` (an integrating gyro), which gives the
//! standard discretisation (Farrenkopf; Crassidis & Junkins, *Optimal Estimation of Dynamic Systems*,
//! §7.2):
//!
//! * `ω̄_k = ω_k + ½(b_k + b_{k+1}) + β_k + √(N²/dt + K² dt/12) · w_k`,
//! * `b_{k+1} = b_k + K √dt · u_k`,
//! * `β_{k+1} = e^{−dt/τ_c} β_k + σ_β √(1 − e^{−2dt/τ_c}) · v_k` (exact for the OU process; the
//!   average of `β` over the interval is approximated by its start value, an error of order `dt/τ_c`),
//!
//! with `w, u, v` independent standard normal. The Allan deviation is then `N/√τ` (ARW) plus
//! `K √(τ/3)` (RRW). `ω_k` is the true rate passed by the caller (its value at the sample instant or its
//! mean over the interval). Then scale factor, misalignment, quantisation and range apply.

use super::{finite_matrix, finite_vector, gaussian3, quantise, range, rng};
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::{Matrix3, Vector3};
use rand_chacha::ChaCha8Rng;

/// Gyro parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroConfig {
    /// Sample interval `dt` (s).
    pub dt_s: f64,
    /// Angle random walk `N` (rad/√s).
    pub arw_rad_sqrt_s: f64,
    /// Rate random walk `K` (rad/s/√s).
    pub rrw_rad_s_sqrt_s: f64,
    /// Gauss–Markov bias instability `σ_β` (rad/s).
    pub bias_instability_rad_s: f64,
    /// Its correlation time `τ_c` (s).
    pub bias_correlation_s: f64,
    /// Initial random-walk bias `b₀` (rad/s).
    pub initial_bias_rad_s: Vector3<f64>,
    /// Scale factors (1 = ideal).
    pub scale: Vector3<f64>,
    /// Misalignment, body → sensor axes.
    pub misalignment: Matrix3<f64>,
    /// Quantisation step (rad/s); 0 for none.
    pub lsb_rad_s: f64,
    /// Range (rad/s); infinity for none.
    pub range_rad_s: f64,
}

impl GyroConfig {
    /// ARW and RRW only, ideal otherwise.
    ///
    /// ```
    /// let c = adcs_sim::sensors::gyro::GyroConfig::random_walks(0.1, 1e-4, 1e-6);
    /// assert_eq!(c.bias_instability_rad_s, 0.0);
    /// ```
    pub fn random_walks(dt_s: f64, arw_rad_sqrt_s: f64, rrw_rad_s_sqrt_s: f64) -> Self {
        Self {
            dt_s,
            arw_rad_sqrt_s,
            rrw_rad_s_sqrt_s,
            bias_instability_rad_s: 0.0,
            bias_correlation_s: 1.0,
            initial_bias_rad_s: Vector3::zeros(),
            scale: Vector3::repeat(1.0),
            misalignment: Matrix3::identity(),
            lsb_rad_s: 0.0,
            range_rad_s: f64::INFINITY,
        }
    }
}

/// Gyro with its bias states and noise generator.
#[derive(Debug, Clone)]
pub struct Gyro {
    cfg: GyroConfig,
    gain: Matrix3<f64>,
    sigma_white: f64,
    sigma_rrw_step: f64,
    gm_phi: f64,
    gm_sigma_step: f64,
    bias_rw_rad_s: Vector3<f64>,
    bias_gm_rad_s: Vector3<f64>,
    rng: ChaCha8Rng,
}

impl Gyro {
    /// Validates the configuration; noise from `rng(seed, stream)`. The Gauss–Markov state starts at a
    /// draw from its stationary distribution.
    ///
    /// ```
    /// use adcs_sim::sensors::gyro::{Gyro, GyroConfig};
    /// assert!(Gyro::new(GyroConfig::random_walks(0.1, 1e-4, 0.0), 1, 1).is_ok());
    /// assert!(Gyro::new(GyroConfig::random_walks(0.0, 1e-4, 0.0), 1, 1).is_err());
    /// ```
    pub fn new(cfg: GyroConfig, seed: u64, stream: u64) -> Result<Self, ConfigError> {
        let dt = check::positive(cfg.dt_s, "dt_s")?;
        let n = check::non_negative(cfg.arw_rad_sqrt_s, "arw_rad_sqrt_s")?;
        let k = check::non_negative(cfg.rrw_rad_s_sqrt_s, "rrw_rad_s_sqrt_s")?;
        let sb = check::non_negative(cfg.bias_instability_rad_s, "bias_instability_rad_s")?;
        let tc = check::positive(cfg.bias_correlation_s, "bias_correlation_s")?;
        finite_vector(&cfg.initial_bias_rad_s, "initial_bias_rad_s")?;
        finite_vector(&cfg.scale, "scale")?;
        finite_matrix(&cfg.misalignment, "misalignment")?;
        check::non_negative(cfg.lsb_rad_s, "lsb_rad_s")?;
        range(cfg.range_rad_s, "range_rad_s")?;
        let phi = (-dt / tc).exp();
        let mut rng = rng(seed, stream);
        let bias_gm_rad_s = gaussian3(&mut rng, sb);
        Ok(Self {
            gain: Matrix3::from_diagonal(&cfg.scale) * cfg.misalignment,
            sigma_white: (n * n / dt + k * k * dt / 12.0).sqrt(),
            sigma_rrw_step: k * dt.sqrt(),
            gm_phi: phi,
            gm_sigma_step: sb * (1.0 - phi * phi).sqrt(),
            bias_rw_rad_s: cfg.initial_bias_rad_s,
            bias_gm_rad_s,
            cfg,
            rng,
        })
    }

    /// The current total bias `b + β` (rad/s), for checking an estimator.
    ///
    /// ```
    /// use adcs_sim::sensors::gyro::{Gyro, GyroConfig};
    /// use nalgebra::Vector3;
    /// let mut c = GyroConfig::random_walks(0.1, 0.0, 0.0);
    /// c.initial_bias_rad_s = Vector3::x() * 1e-3;
    /// assert_eq!(Gyro::new(c, 1, 1).unwrap().bias_rad_s().x, 1e-3);
    /// ```
    pub fn bias_rad_s(&self) -> Vector3<f64> {
        self.bias_rw_rad_s + self.bias_gm_rad_s
    }

    /// One sample (rad/s, sensor axes) for the true body rate `omega_true_b_rad_s`; advances the bias
    /// states by `dt`.
    ///
    /// ```
    /// use adcs_sim::sensors::gyro::{Gyro, GyroConfig};
    /// use nalgebra::Vector3;
    /// let mut g = Gyro::new(GyroConfig::random_walks(0.1, 0.0, 0.0), 1, 1).unwrap();
    /// assert_eq!(g.measure(&Vector3::new(0.1, 0.2, 0.3)), Vector3::new(0.1, 0.2, 0.3));
    /// ```
    pub fn measure(&mut self, omega_true_b_rad_s: &Vector3<f64>) -> Vector3<f64> {
        let b0 = self.bias_rw_rad_s;
        let b1 = b0 + gaussian3(&mut self.rng, self.sigma_rrw_step);
        let white = gaussian3(&mut self.rng, self.sigma_white);
        let raw = self.gain * omega_true_b_rad_s + (b0 + b1) * 0.5 + self.bias_gm_rad_s + white;
        self.bias_rw_rad_s = b1;
        self.bias_gm_rad_s =
            self.bias_gm_rad_s * self.gm_phi + gaussian3(&mut self.rng, self.gm_sigma_step);
        raw.map(|x| quantise(x, self.cfg.lsb_rad_s, self.cfg.range_rad_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discretisation_constants() {
        // N = 1e-4, K = 1e-5, dt = 0.25: σ_white = √(1e-8/0.25 + 1e-10·0.25/12), σ_rrw = 1e-5·0.5.
        let g = Gyro::new(GyroConfig::random_walks(0.25, 1e-4, 1e-5), 1, 1).unwrap();
        assert!((g.sigma_white - (4e-8_f64 + 1e-10 * 0.25 / 12.0).sqrt()).abs() < 1e-18);
        assert!((g.sigma_rrw_step - 5e-6).abs() < 1e-20);
    }

    #[test]
    fn gauss_markov_stationary_variance_is_kept() {
        // σ_β √(1 − φ²) per step keeps Var = σ_β² (to rounding), whatever dt/τ.
        let mut c = GyroConfig::random_walks(0.1, 0.0, 0.0);
        c.bias_instability_rad_s = 2e-5;
        c.bias_correlation_s = 300.0;
        let g = Gyro::new(c, 1, 1).unwrap();
        let v = g.gm_phi * g.gm_phi * 4e-10 + g.gm_sigma_step * g.gm_sigma_step;
        assert!((v - 4e-10).abs() < 1e-24);
    }
}
