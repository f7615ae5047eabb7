//! Seed A probabilistic design (DIGEST A.7, Part E claim 17): Monte Carlo distribution of the maximum
//! deviation of the longitudinal axis from the required direction (the flow velocity for aerodynamic
//! stabilisation, the local vertical for gravitational), over a window after separation, for initial rates
//! whose body components are uniform or Rayleigh distributed; empirical distribution functions with
//! Dvoretzky–Kiefer–Wolfowitz bands; and the inverse use, the design parameter (static margin or inertia
//! ratio) that keeps the deviation below an admissible value with a required probability.
//!
//! Motion model: the truth rigid body of [`crate::dynamics`] on a circular point-mass orbit, under seed A's
//! box aerodynamics ([A-u3], flow = orbital velocity, constant density) and the gravity gradient ([A-u2]).
//! At release the body x axis lies on the required direction, body z on the orbit normal, and the body
//! rate relative to the orbital frame is the drawn vector (the orbital rate is added, so a zero draw is
//! the equilibrium). Rayleigh components have a Rayleigh magnitude of scale `σ` and a random sign.
//!
//! Runs are parallel (rayon) and reproducible: run `k` draws from `ChaCha8Rng` seeded with
//! [`run_seed`]`(seed, k)`, independent of the thread count.
//!
//! DKW: `P(sup |F_n − F| > ε) ≤ 2 e^{−2nε²}`, so `ε = √(ln(2/(1 − c)) / (2n))` is a band of confidence `c`.

use crate::dynamics::{EARTH_MU_M3_S2, FnEnvironment, Inputs, Loads, Spacecraft, State, rk4_step};
use crate::torques::aero_box::BoxAero;
use crate::torques::gravity_gradient;
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

/// Which direction the axis must hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stabilisation {
    /// Body x along the flow velocity.
    Aerodynamic,
    /// Body x along the local vertical (up).
    Gravitational,
}

/// Distribution of one body component of the initial rate (rad/s, relative to the orbital frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateComponent {
    /// Always zero.
    Zero,
    /// Uniform on `[−max, max]`.
    Uniform {
        /// Half-width (rad/s).
        max_rad_s: f64,
    },
    /// Rayleigh magnitude of scale `σ`, random sign.
    Rayleigh {
        /// Scale σ (rad/s).
        sigma_rad_s: f64,
    },
}

impl RateComponent {
    fn draw(&self, rng: &mut impl Rng) -> f64 {
        match *self {
            RateComponent::Zero => 0.0,
            RateComponent::Uniform { max_rad_s } => max_rad_s * (2.0 * rng.random::<f64>() - 1.0),
            RateComponent::Rayleigh { sigma_rad_s } => {
                let u: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
                let m = sigma_rad_s * (-2.0 * u.ln()).sqrt();
                if rng.random::<bool>() { m } else { -m }
            }
        }
    }

    fn check(&self, field: &'static str) -> Result<(), ConfigError> {
        match *self {
            RateComponent::Zero => Ok(()),
            RateComponent::Uniform { max_rad_s: v }
            | RateComponent::Rayleigh { sigma_rad_s: v } => {
                check::non_negative(v, field).map(|_| ())
            }
        }
    }
}

/// One Monte Carlo study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeviationConfig {
    /// Required direction.
    pub stabilisation: Stabilisation,
    /// Principal inertia `(J_x, J_y, J_z)` (kg·m²).
    pub inertia_kgm2: [f64; 3],
    /// Box aerodynamics (its centre of pressure relative to the centre of mass sets the static margin).
    pub aero: BoxAero,
    /// Constant density (kg/m³); 0 for no aerodynamics.
    pub density_kg_m3: f64,
    /// Circular-orbit altitude above a 6 378 136.3 m sphere (m).
    pub altitude_m: f64,
    /// Initial-rate distributions of the body x, y, z components.
    pub rates: [RateComponent; 3],
    /// Window after release over which the maximum is taken (s).
    pub window_s: f64,
    /// RK4 step (s).
    pub dt_s: f64,
}

impl DeviationConfig {
    /// Check every field.
    ///
    /// # Errors
    /// The first field outside its range, named.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check::positive3(&Vector3::from(self.inertia_kgm2), "inertia_kgm2")?;
        check::non_negative(self.density_kg_m3, "density_kg_m3")?;
        check::positive(self.altitude_m, "altitude_m")?;
        check::positive(self.window_s, "window_s")?;
        check::positive(self.dt_s, "dt_s")?;
        if self.dt_s > self.window_s {
            return Err(ConfigError::Inconsistent("dt_s must not exceed window_s"));
        }
        self.rates[0].check("rates[0]")?;
        self.rates[1].check("rates[1]")?;
        self.rates[2].check("rates[2]")
    }

    /// Maximum deviation (rad) of body x from the required direction over the window, starting from the
    /// relative body rate `rate_rel_b` (rad/s). `NaN` if the integration diverged.
    pub fn max_deviation_rad(&self, rate_rel_b: &Vector3<f64>) -> f64 {
        let j = Matrix3::from_diagonal(&Vector3::from(self.inertia_kgm2));
        let Ok(sc) = Spacecraft::<0>::rigid(j, true) else {
            return f64::NAN;
        };
        let r0 = crate::orbit::R_EARTH_M + self.altitude_m;
        let v0 = (EARTH_MU_M3_S2 / r0).sqrt();
        let n_orb = v0 / r0;
        // Orbit in the inertial x–y plane; body z on the normal (inertial z); body x on the direction.
        let q = match self.stabilisation {
            Stabilisation::Aerodynamic => {
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::FRAC_PI_2)
            }
            Stabilisation::Gravitational => UnitQuaternion::identity(),
        };
        let mut x = State::<0>::at_rest(Vector3::new(r0, 0.0, 0.0), Vector3::new(0.0, v0, 0.0))
            .with_attitude(q);
        x.omega_ib_b = rate_rel_b + Vector3::z() * n_orb;
        let (aero, rho) = (self.aero, self.density_kg_m3);
        let mut env = FnEnvironment(|_t: f64, s: &State<0>, _u: &Inputs<0>| {
            let r_b = s.to_body(&s.r_i_m);
            let mut m = gravity_gradient::torque_b(EARTH_MU_M3_S2, &r_b, &j);
            if rho > 0.0 {
                m += aero.torque_b(rho, &s.to_body(&s.v_i_m_s));
            }
            Loads {
                torque_b_nm: m,
                accel_i_m_s2: crate::dynamics::environment::point_mass_accel_i(
                    EARTH_MU_M3_S2,
                    &s.r_i_m,
                ),
            }
        });
        let steps = (self.window_s / self.dt_s).ceil() as u64;
        let u = Inputs::default();
        let mut max_dev: f64 = 0.0;
        for k in 0..steps {
            if !rk4_step(&sc, &mut env, &mut x, &u, k as f64 * self.dt_s, self.dt_s) {
                return f64::NAN;
            }
            let dir_i = match self.stabilisation {
                Stabilisation::Aerodynamic => x.v_i_m_s,
                Stabilisation::Gravitational => x.r_i_m,
            };
            let d_b = x.to_body(&dir_i).normalize();
            max_dev = max_dev.max(d_b.x.clamp(-1.0, 1.0).acos());
        }
        max_dev
    }
}

/// Seed of run `k` of a study seeded with `seed` (SplitMix64 of both).
///
/// ```
/// use adcs_sim::analysis::probabilistic::run_seed;
/// assert_ne!(run_seed(1, 0), run_seed(1, 1));
/// assert_eq!(run_seed(7, 3), run_seed(7, 3));
/// ```
pub fn run_seed(seed: u64, k: u64) -> u64 {
    fn mix(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    mix(seed ^ mix(k))
}

/// The initial relative rate of run `k`.
pub fn drawn_rate(cfg: &DeviationConfig, seed: u64, k: u64) -> Vector3<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(run_seed(seed, k));
    Vector3::new(
        cfg.rates[0].draw(&mut rng),
        cfg.rates[1].draw(&mut rng),
        cfg.rates[2].draw(&mut rng),
    )
}

/// Maximum deviations (rad) of `runs` runs, in run order (parallel).
///
/// # Errors
/// An invalid configuration, or `runs == 0`.
pub fn deviation_samples(
    cfg: &DeviationConfig,
    runs: usize,
    seed: u64,
) -> Result<Vec<f64>, ConfigError> {
    cfg.validate()?;
    if runs == 0 {
        return Err(ConfigError::OutOfRange {
            field: "runs",
            allowed: "[1, inf)",
        });
    }
    Ok((0..runs as u64)
        .into_par_iter()
        .map(|k| cfg.max_deviation_rad(&drawn_rate(cfg, seed, k)))
        .collect())
}

/// DKW half-width `ε = √(ln(2/(1 − c)) / (2n))` for `n` samples at confidence `c ∈ (0, 1)`.
///
/// ```
/// use adcs_sim::analysis::probabilistic::dkw_epsilon;
/// assert!((dkw_epsilon(400, 0.95) - 0.0679).abs() < 1e-4);
/// ```
pub fn dkw_epsilon(n: usize, confidence: f64) -> f64 {
    ((2.0 / (1.0 - confidence)).ln() / (2.0 * n as f64)).sqrt()
}

/// Empirical distribution function with its DKW band at the points `x`: `(F_n(x), lower, upper)`. NaN
/// samples (diverged runs) count as larger than every `x`.
///
/// # Errors
/// No samples, or a confidence outside `(0, 1)`.
pub fn ecdf_band(
    samples: &[f64],
    x: &[f64],
    confidence: f64,
) -> Result<Vec<(f64, f64, f64)>, ConfigError> {
    if samples.is_empty() {
        return Err(ConfigError::OutOfRange {
            field: "samples",
            allowed: "at least one sample",
        });
    }
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(ConfigError::OutOfRange {
            field: "confidence",
            allowed: "(0, 1)",
        });
    }
    let mut s: Vec<f64> = samples.iter().copied().filter(|v| !v.is_nan()).collect();
    s.sort_by(f64::total_cmp);
    let n = samples.len() as f64;
    let eps = dkw_epsilon(samples.len(), confidence);
    Ok(x.iter()
        .map(|&xi| {
            let f = s.partition_point(|&v| v <= xi) as f64 / n;
            (f, (f - eps).max(0.0), (f + eps).min(1.0))
        })
        .collect())
}

/// Empirical `p`-quantile of the samples (the smallest sample with `F_n ≥ p`; NaN counts as +∞).
pub fn quantile(samples: &[f64], p: f64) -> f64 {
    let mut s: Vec<f64> = samples
        .iter()
        .map(|v| if v.is_nan() { f64::INFINITY } else { *v })
        .collect();
    s.sort_by(f64::total_cmp);
    if s.is_empty() {
        return f64::NAN;
    }
    let k = ((p * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1;
    s[k]
}

/// The design parameter varied by the inverse use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DesignParameter {
    /// Static margin `Δx` (m): centre of pressure `Δx` behind the centre of mass, lateral offsets kept.
    StaticMarginM,
    /// Transverse-to-longitudinal inertia ratio `J_y/J_x = J_z/J_x`, `J_x` kept.
    InertiaRatio,
}

impl DeviationConfig {
    /// The same study with the design parameter set to `value`.
    pub fn with_parameter(&self, p: DesignParameter, value: f64) -> Self {
        let mut c = *self;
        match p {
            DesignParameter::StaticMarginM => c.aero.r_cp_b_m.x = -value,
            DesignParameter::InertiaRatio => {
                c.inertia_kgm2[1] = value * c.inertia_kgm2[0];
                c.inertia_kgm2[2] = value * c.inertia_kgm2[0];
            }
        }
        c
    }
}

/// Nomogram data: for each design value, the maximum-deviation samples (common random numbers: the same
/// initial rates for every value).
#[derive(Debug, Clone, PartialEq)]
pub struct Nomogram {
    /// The parameter varied.
    pub parameter: DesignParameter,
    /// Its values, increasing.
    pub values: Vec<f64>,
    /// Samples (rad) per value.
    pub samples: Vec<Vec<f64>>,
}

impl Nomogram {
    /// Run the study at every value (increasing, positive).
    ///
    /// # Errors
    /// An invalid configuration at some value, values not increasing and positive, or `runs == 0`.
    pub fn compute(
        base: &DeviationConfig,
        parameter: DesignParameter,
        values: &[f64],
        runs: usize,
        seed: u64,
    ) -> Result<Self, ConfigError> {
        if values.is_empty()
            || values.iter().any(|v| !(v.is_finite() && *v > 0.0))
            || values.windows(2).any(|w| w[1] <= w[0])
        {
            return Err(ConfigError::OutOfRange {
                field: "values",
                allowed: "non-empty, finite, positive and increasing",
            });
        }
        let samples = values
            .iter()
            .map(|&v| deviation_samples(&base.with_parameter(parameter, v), runs, seed))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            parameter,
            values: values.to_vec(),
            samples,
        })
    }

    /// The deviation (rad) not exceeded with probability `p` at each value (the `p`-quantile curve).
    pub fn curve(&self, p: f64) -> Vec<f64> {
        self.samples.iter().map(|s| quantile(s, p)).collect()
    }

    /// Empirical probability that the deviation stays within `admissible_rad` at each value.
    pub fn probability(&self, admissible_rad: f64) -> Vec<f64> {
        self.samples
            .iter()
            .map(|s| s.iter().filter(|v| **v <= admissible_rad).count() as f64 / s.len() as f64)
            .collect()
    }

    /// The smallest design value at which the probability of staying within `admissible_rad` reaches
    /// `probability`, interpolated linearly between the grid values where it first crosses; `None` if no
    /// grid value reaches it. Assumes the deviation decreases with the parameter (a larger static margin
    /// or inertia ratio stiffens the restoring torque).
    pub fn required(&self, probability: f64, admissible_rad: f64) -> Option<f64> {
        let pr = self.probability(admissible_rad);
        let i = pr.iter().position(|&p| p >= probability)?;
        if i == 0 {
            return Some(self.values[0]);
        }
        let (p0, p1) = (pr[i - 1], pr[i]);
        let (v0, v1) = (self.values[i - 1], self.values[i]);
        Some(v0 + (probability - p0) / (p1 - p0) * (v1 - v0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rayleigh_components_have_the_rayleigh_law() {
        // P(|ω| ≤ σ) = 1 − e^{−1/2} = 0.3935 for a Rayleigh magnitude; 20 000 draws: σ_p = 0.0035.
        let c = RateComponent::Rayleigh { sigma_rad_s: 1.0 };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let n = 20_000;
        let (mut inside, mut pos) = (0, 0);
        for _ in 0..n {
            let v = c.draw(&mut rng);
            inside += usize::from(v.abs() <= 1.0);
            pos += usize::from(v > 0.0);
        }
        assert!((inside as f64 / n as f64 - 0.3935).abs() < 0.015);
        assert!((pos as f64 / n as f64 - 0.5).abs() < 0.015);
    }

    #[test]
    fn quantile_and_ecdf() {
        let s = [3.0, 1.0, 2.0, 4.0];
        assert_eq!(quantile(&s, 0.5), 2.0);
        assert_eq!(quantile(&s, 1.0), 4.0);
        let b = ecdf_band(&s, &[2.5], 0.95).unwrap();
        assert_eq!(b[0].0, 0.5);
        assert!(ecdf_band(&s, &[1.0], 1.0).is_err());
    }

    #[test]
    fn runs_are_reproducible_and_distinct() {
        let cfg = DeviationConfig {
            stabilisation: Stabilisation::Gravitational,
            inertia_kgm2: [0.005, 0.025, 0.025],
            aero: BoxAero::square(0.01, 3.0, 2.2, Vector3::new(-0.01, 0.0, 0.0)).unwrap(),
            density_kg_m3: 0.0,
            altitude_m: 500e3,
            rates: [RateComponent::Uniform { max_rad_s: 1e-3 }; 3],
            window_s: 20.0,
            dt_s: 1.0,
        };
        assert_eq!(drawn_rate(&cfg, 5, 2), drawn_rate(&cfg, 5, 2));
        assert_ne!(drawn_rate(&cfg, 5, 2), drawn_rate(&cfg, 5, 3));
        let a = deviation_samples(&cfg, 8, 1).unwrap();
        assert_eq!(a, deviation_samples(&cfg, 8, 1).unwrap());
        let bad = DeviationConfig { dt_s: -1.0, ..cfg };
        assert!(matches!(
            deviation_samples(&bad, 8, 1),
            Err(ConfigError::OutOfRange { field: "dt_s", .. })
        ));
    }
}
