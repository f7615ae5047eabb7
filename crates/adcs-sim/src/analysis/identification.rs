//! Identification of the on-board attitude model from telemetry: seed A's parameter vector
//! `b = [W, U, P, K, Q]` (DIGEST A.13, eq. (19)) fitted to logged magnetometer (and optionally gyro)
//! samples by a global differential-evolution start followed by Levenberg–Marquardt (Gauss–Newton)
//! refinement, with the covariance of the estimate.
//!
//! The model is the truth side's rigid-body attitude motion on the logged orbit, seed A eq. (2) with the
//! gravity-gradient torque [A-u2] and the box aerodynamic torque [A-u3] with the projected area (1)/[A-u1]
//! (DIGEST A.4), and the kinematics (5):
//!
//! * `ω̇ = D⁻¹ (3μ/r⁵ r_b × D r_b − q S̃(v̂) (K × v̂) − ω × D ω)`, `D = diag(1, P₁, P₂)`, `q = ½ρ|v_rel|²`,
//!   `v̂` the body direction of the velocity relative to the atmosphere (`v − ω_E × r`);
//! * `q̇_ib = ½ q_ib ⊗ (0, ω)`; predicted magnetometer `B_b = q_ib* ⊗ B_i ⊗ q_ib`.
//!
//! The parameters (11, in this order; [`PARAM_NAMES`]):
//!
//! * `W = ω_ib_b(t₀)`, rad/s;
//! * `U = (ψ, α_n, φ)(t₀)`, rad: seed A's X–Y′–X″ angles of the body relative to the trajectory frame
//!   at `t₀` (A.3.1);
//! * `P = (J_y/J_x, J_z/J_x)`: the dimensionless inertia coefficients. NOTE: seed A does not define `P`
//!   (DIGEST A.13 lists it as an ambiguity); these ratios are what the motion depends on when every torque
//!   is divided by `J_x`, and both are far from zero, so their relative errors are meaningful;
//! * `K = c₀ S_x r_d / J_x`, m/kg: the aerodynamic coefficients, [A-u3] divided by `J_x` (the torque is
//!   `−q S̃ (K × v̂) J_x`);
//! * `Q`, the problem parameter, is the static margin `l_stab = −x_d` (centre of pressure behind the centre
//!   of mass, m). It is not fitted separately (only the product `c₀ S_x x_d / J_x` acts on the motion):
//!   it is recovered from `K` by the design relation `l_stab = −K_x J_x / (c₀ S_x)` with the design
//!   `J_x`, `c₀`, `S_x` ([`IdentConfig`]), seed A's `γ = F(b)` step.
//!
//! The known inputs along the orbit are read from the log: position (velocity from its central
//! differences), the IGRF field in the inertial frame, and the density (the truth environment's
//! models evaluated along the logged orbit; the on-board equivalents are GNSS, the onboard IGRF and an
//! atmosphere model, whose errors are not part of this study). Between two log samples they are
//! interpolated linearly (position, velocity) or held (density, as the truth holds it).
//!
//! Fit: differential evolution ([`super::differential_evolution`]) over the admissible box on the first
//! [`IdentConfig::de_window_s`] of the log (a short arc keeps the cost landscape smooth enough to search),
//! then Levenberg–Marquardt ([`super::least_squares`]) over arcs doubling in length up to the whole log.
//! A fit whose weighted residual RMS stays above [`IdentConfig::accept_rms`] (a wrong basin leaves
//! hundreds of σ) is started again on half the DE arc with the next seed, [`IdentConfig::retries`] times.
//! Residuals are weighted by the sensor standard deviations, so the covariance `s² (JᵀJ)⁻¹` is the
//! linearised covariance of the estimate.

use super::differential_evolution::{self, DeConfig, DeStrategy};
use super::least_squares::{self, LmConfig};
use crate::log::Telemetry;
use adcs_core::math::angles_seed_a::SeedAAngles;
use nalgebra::{DMatrix, Quaternion, UnitQuaternion, Vector3};

/// Number of identified parameters.
pub const N_PARAMS: usize = 11;

/// Names of the parameters, in the order of the vector `b`.
pub const PARAM_NAMES: [&str; N_PARAMS] = [
    "W.omega_x_rad_s",
    "W.omega_y_rad_s",
    "W.omega_z_rad_s",
    "U.psi_rad",
    "U.alpha_n_rad",
    "U.phi_rad",
    "P.jy_over_jx",
    "P.jz_over_jx",
    "K.x_m_kg",
    "K.y_m_kg",
    "K.z_m_kg",
];

/// Index ranges of the groups `W, U, P, K` in `b`.
pub const GROUPS: [(&str, std::ops::Range<usize>); 4] =
    [("W", 0..3), ("U", 3..6), ("P", 6..8), ("K", 8..11)];

/// Earth rotation rate, rad/s (the atmosphere co-rotates).
const EARTH_RATE_RAD_S: f64 = crate::dynamics::EARTH_RATE_RAD_S;

/// Which logged samples are fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observables {
    /// Magnetometer only.
    Magnetometer,
    /// Angular-rate sensor (gyro) only.
    Gyro,
    /// Both.
    Both,
}

/// Settings of [`identify`]: the known geometry, the sensor accuracies, the admissible box and the search.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentConfig {
    /// `l_x / l_y` of the box (projected area, [A-u1]).
    pub lx_over_ly: f64,
    /// `l_x / l_z`.
    pub lx_over_lz: f64,
    /// Design drag coefficient `c₀` (for the static margin from `K`).
    pub c0: f64,
    /// Design characteristic area `S_x`, m² (for the static margin).
    pub s_x_m2: f64,
    /// Design `J_x`, kg·m² (for the static margin).
    pub jx_kgm2: f64,
    /// Magnetometer standard deviation per axis, T.
    pub sigma_mag_t: f64,
    /// Gyro standard deviation per axis, rad/s.
    pub sigma_gyro_rad_s: f64,
    /// Samples fitted.
    pub observables: Observables,
    /// Admissible box of `b`: `(lower, upper)` per parameter ([`PARAM_NAMES`] order).
    pub bounds: [(f64, f64); N_PARAMS],
    /// Arc of the differential-evolution start, s from the first sample.
    pub de_window_s: f64,
    /// Differential-evolution population.
    pub de_population: usize,
    /// Further starts when the fit does not reach `accept_rms`, each on half the previous DE arc with
    /// the next seed (a wrong basin leaves a residual RMS of hundreds of σ).
    pub retries: usize,
    /// Weighted residual RMS below which a fit is accepted without a further start.
    pub accept_rms: f64,
    /// Differential-evolution generations.
    pub de_generations: usize,
    /// Seed of the search.
    pub seed: u64,
    /// Longest integration step of the model, s (log intervals are split to it).
    pub max_step_s: f64,
    /// Use only the samples up to this time, s from the first (`inf`: the whole log).
    pub t_max_s: f64,
}

impl IdentConfig {
    /// The design geometry and sensors of a box satellite, with a generic admissible box: rates within
    /// ±`omega_max_rad_s`, every angle, `P` in [1, 20], `K` within ±`k_max_m_kg`; DE on the first 1500 s.
    pub fn new(
        box_dims_m: [f64; 3],
        c0: f64,
        jx_kgm2: f64,
        sigma_mag_t: f64,
        omega_max_rad_s: f64,
        k_max_m_kg: f64,
    ) -> Self {
        let pi = std::f64::consts::PI;
        let w = (-omega_max_rad_s, omega_max_rad_s);
        let k = (-k_max_m_kg, k_max_m_kg);
        Self {
            lx_over_ly: box_dims_m[0] / box_dims_m[1],
            lx_over_lz: box_dims_m[0] / box_dims_m[2],
            c0,
            s_x_m2: box_dims_m[1] * box_dims_m[2],
            jx_kgm2,
            sigma_mag_t,
            sigma_gyro_rad_s: 0.025f64.to_radians(),
            observables: Observables::Magnetometer,
            bounds: [
                w,
                w,
                w,
                (-pi, pi),
                (0.0, pi),
                (-pi, pi),
                (1.0, 20.0),
                (1.0, 20.0),
                k,
                k,
                k,
            ],
            de_window_s: 300.0,
            de_population: 40,
            de_generations: 300,
            retries: 2,
            accept_rms: 1.5,
            seed: 0,
            max_step_s: 1.0,
            t_max_s: f64::INFINITY,
        }
    }

    fn check(&self) -> Result<(), IdentError> {
        let pos = [
            ("lx_over_ly", self.lx_over_ly),
            ("lx_over_lz", self.lx_over_lz),
            ("c0", self.c0),
            ("s_x_m2", self.s_x_m2),
            ("jx_kgm2", self.jx_kgm2),
            ("de_window_s", self.de_window_s),
            ("max_step_s", self.max_step_s),
        ];
        for (field, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(IdentError::Config {
                    field,
                    value: v,
                    allowed: "finite and > 0",
                });
            }
        }
        let sig = [
            (
                "sigma_mag_t",
                self.sigma_mag_t,
                self.observables != Observables::Gyro,
            ),
            (
                "sigma_gyro_rad_s",
                self.sigma_gyro_rad_s,
                self.observables != Observables::Magnetometer,
            ),
        ];
        for (field, v, used) in sig {
            if used && !(v.is_finite() && v > 0.0) {
                return Err(IdentError::Config {
                    field,
                    value: v,
                    allowed: "finite and > 0 for the fitted sensor",
                });
            }
        }
        if self.t_max_s.is_nan() || self.t_max_s <= 0.0 {
            return Err(IdentError::Config {
                field: "t_max_s",
                value: self.t_max_s,
                allowed: "> 0 (inf: the whole log)",
            });
        }
        if !(self.accept_rms.is_finite() && self.accept_rms > 0.0) {
            return Err(IdentError::Config {
                field: "accept_rms",
                value: self.accept_rms,
                allowed: "finite and > 0",
            });
        }
        if self.de_population < 5 {
            return Err(IdentError::Config {
                field: "de_population",
                value: self.de_population as f64,
                allowed: ">= 5",
            });
        }
        for (i, &(lo, hi)) in self.bounds.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(IdentError::Bound {
                    name: PARAM_NAMES[i],
                    lower: lo,
                    upper: hi,
                });
            }
        }
        if self.bounds[6].0 <= 0.0 || self.bounds[7].0 <= 0.0 {
            return Err(IdentError::Config {
                field: "bounds of P",
                value: self.bounds[6].0.min(self.bounds[7].0),
                allowed: "lower bounds > 0 (inertia ratios)",
            });
        }
        Ok(())
    }

    /// Static margin `l_stab = −K_x J_x / (c₀ S_x)`, m, of a parameter vector.
    pub fn static_margin_m(&self, b: &[f64; N_PARAMS]) -> f64 {
        -b[8] * self.jx_kgm2 / (self.c0 * self.s_x_m2)
    }
}

/// Errors of [`identify`], naming the input at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentError {
    /// A configuration value is out of range.
    #[error("identification config: {field} = {value}, allowed: {allowed}")]
    Config {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// A bound of the admissible box is not finite or empty.
    #[error(
        "identification bounds of {name}: ({lower}, {upper}) must be finite with lower < upper"
    )]
    Bound {
        /// The parameter.
        name: &'static str,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// Too few samples in the log (or before `t_max_s`).
    #[error("telemetry: {n} samples, at least {min} are needed (t_max_s and the log length)")]
    TooShort {
        /// Samples available.
        n: usize,
        /// Samples needed.
        min: usize,
    },
    /// A sample is non-finite or the times do not increase.
    #[error("telemetry: {field} at sample {index} (t = {t_s} s) is not finite or not increasing")]
    BadSample {
        /// The channel field.
        field: &'static str,
        /// Sample index.
        index: usize,
        /// Its time, s.
        t_s: f64,
    },
    /// The search failed.
    #[error("identification search failed: {0}")]
    Search(String),
}

/// The known inputs along the orbit and the measurements, as vectors.
struct Track {
    t: Vec<f64>,
    r: Vec<Vector3<f64>>,
    v: Vec<Vector3<f64>>,
    v_rel: Vec<Vector3<f64>>,
    rho: Vec<f64>,
    b_i: Vec<Vector3<f64>>,
    mag: Vec<Vector3<f64>>,
    gyro: Vec<Vector3<f64>>,
}

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

impl Track {
    fn new(tel: &Telemetry, t_max_s: f64) -> Result<Self, IdentError> {
        // Every channel must hold the sample (a hand-built `Telemetry` may have ragged vectors).
        let len = [
            tel.t_s.len(),
            tel.r_i_m.len(),
            tel.b_field_i_t.len(),
            tel.mag_b_t.len(),
            tel.gyro_b_rad_s.len(),
            tel.density_kg_m3.len(),
        ]
        .into_iter()
        .min()
        .unwrap_or(0);
        let t_first = tel.t_s.first().copied().unwrap_or(0.0);
        let n = tel.t_s[..len]
            .iter()
            .take_while(|&&t| t - t_first <= t_max_s)
            .count();
        const MIN: usize = 20;
        if n < MIN {
            return Err(IdentError::TooShort { n, min: MIN });
        }
        for k in 0..n {
            let bad = |field| IdentError::BadSample {
                field,
                index: k,
                t_s: tel.t_s[k],
            };
            if !tel.t_s[k].is_finite() || (k > 0 && tel.t_s[k] <= tel.t_s[k - 1]) {
                return Err(bad("t_s"));
            }
            let fin = |a: &[f64; 3]| a.iter().all(|x| x.is_finite());
            if !fin(&tel.r_i_m[k]) {
                return Err(bad("r_i_m"));
            }
            if !fin(&tel.b_field_i_t[k]) {
                return Err(bad("b_field_i_t"));
            }
            if !fin(&tel.mag_b_t[k]) {
                return Err(bad("mag_b_t"));
            }
            if !fin(&tel.gyro_b_rad_s[k]) {
                return Err(bad("gyro_b_rad_s"));
            }
            if !(tel.density_kg_m3[k].is_finite() && tel.density_kg_m3[k] >= 0.0) {
                return Err(bad("density_kg_m3"));
            }
        }
        let t: Vec<f64> = tel.t_s[..n].to_vec();
        let r: Vec<Vector3<f64>> = tel.r_i_m[..n].iter().map(v3).collect();
        // Velocity: second-order differences (central inside, one-sided at the ends).
        let v: Vec<Vector3<f64>> = (0..n)
            .map(|k| {
                let (a, b, c) = if k == 0 {
                    (0, 1, 2)
                } else if k == n - 1 {
                    (n - 3, n - 2, n - 1)
                } else {
                    (k - 1, k, k + 1)
                };
                // Derivative at t[k] of the parabola through three samples (non-uniform spacing).
                let (ta, tb, tc, tk) = (t[a], t[b], t[c], t[k]);
                let la = (2.0 * tk - tb - tc) / ((ta - tb) * (ta - tc));
                let lb = (2.0 * tk - ta - tc) / ((tb - ta) * (tb - tc));
                let lc = (2.0 * tk - ta - tb) / ((tc - ta) * (tc - tb));
                r[a] * la + r[b] * lb + r[c] * lc
            })
            .collect();
        let w_e = Vector3::new(0.0, 0.0, EARTH_RATE_RAD_S);
        let v_rel = r.iter().zip(&v).map(|(r, v)| v - w_e.cross(r)).collect();
        Ok(Self {
            t,
            v_rel,
            rho: tel.density_kg_m3[..n].to_vec(),
            b_i: tel.b_field_i_t[..n].iter().map(v3).collect(),
            mag: tel.mag_b_t[..n].iter().map(v3).collect(),
            gyro: tel.gyro_b_rad_s[..n].iter().map(v3).collect(),
            r,
            v,
        })
    }

    fn len(&self) -> usize {
        self.t.len()
    }

    /// The trajectory frame `q_io` at sample `k` (X along the velocity, Z radial).
    fn q_io(&self, k: usize) -> UnitQuaternion<f64> {
        adcs_core::app::trajectory_frame(&self.r[k], &self.v[k])
            .unwrap_or_else(UnitQuaternion::identity)
    }
}

/// The attitude model of a parameter vector.
struct Model<'a> {
    cfg: &'a IdentConfig,
    track: &'a Track,
}

/// Body rate derivative and quaternion derivative.
#[inline]
fn derivative(
    cfg: &IdentConfig,
    b: &[f64; N_PARAMS],
    q: &Quaternion<f64>,
    w: &Vector3<f64>,
    r_i: &Vector3<f64>,
    v_rel_i: &Vector3<f64>,
    rho: f64,
) -> (Quaternion<f64>, Vector3<f64>) {
    let d = Vector3::new(1.0, b[6], b[7]);
    let k = Vector3::new(b[8], b[9], b[10]);
    let uq = UnitQuaternion::new_unchecked(*q);
    let r_b = uq.inverse_transform_vector(r_i);
    let r2 = r_b.norm_squared();
    let mut m = if r2 > 0.0 {
        r_b.cross(&d.component_mul(&r_b))
            * (3.0 * crate::orbit::MU_EARTH_M3_S2 / (r2 * r2 * r2.sqrt()))
    } else {
        Vector3::zeros()
    };
    let v2 = v_rel_i.norm_squared();
    if rho > 0.0 && v2 > 0.0 {
        let v_hat = uq.inverse_transform_vector(v_rel_i) / v2.sqrt();
        let s_tilde =
            v_hat.x.abs() + cfg.lx_over_ly * v_hat.y.abs() + cfg.lx_over_lz * v_hat.z.abs();
        m -= k.cross(&v_hat) * (0.5 * rho * v2 * s_tilde);
    }
    let w_dot = (m - w.cross(&d.component_mul(w))).component_div(&d);
    let q_dot = q * Quaternion::from_parts(0.0, *w) * 0.5;
    (q_dot, w_dot)
}

impl Model<'_> {
    /// Attitude and rate at the first `n` samples; `None` if the motion leaves the finite numbers.
    fn propagate(
        &self,
        b: &[f64; N_PARAMS],
        n: usize,
    ) -> Option<Vec<(UnitQuaternion<f64>, Vector3<f64>)>> {
        let tr = self.track;
        let q_ob = SeedAAngles {
            psi: b[3],
            alpha_n: b[4],
            phi: b[5],
        }
        .to_quat();
        let mut q = (tr.q_io(0) * q_ob).into_inner();
        let mut w = Vector3::new(b[0], b[1], b[2]);
        let mut out = Vec::with_capacity(n);
        out.push((UnitQuaternion::new_normalize(q), w));
        for k in 0..n.saturating_sub(1) {
            let dt = tr.t[k + 1] - tr.t[k];
            let steps = (dt / self.cfg.max_step_s).ceil().max(1.0) as usize;
            let h = dt / steps as f64;
            let rho = tr.rho[k];
            let lerp = |a: &Vector3<f64>, c: &Vector3<f64>, s: f64| a + (c - a) * s;
            for j in 0..steps {
                let s0 = j as f64 / steps as f64;
                let env = |f: f64| {
                    let s = s0 + f / steps as f64;
                    (
                        lerp(&tr.r[k], &tr.r[k + 1], s),
                        lerp(&tr.v_rel[k], &tr.v_rel[k + 1], s),
                    )
                };
                let (r0, v0) = env(0.0);
                let (r1, v1) = env(0.5);
                let (r2, v2) = env(1.0);
                let (dq1, dw1) = derivative(self.cfg, b, &q, &w, &r0, &v0, rho);
                let (dq2, dw2) = derivative(
                    self.cfg,
                    b,
                    &(q + dq1 * (0.5 * h)),
                    &(w + dw1 * (0.5 * h)),
                    &r1,
                    &v1,
                    rho,
                );
                let (dq3, dw3) = derivative(
                    self.cfg,
                    b,
                    &(q + dq2 * (0.5 * h)),
                    &(w + dw2 * (0.5 * h)),
                    &r1,
                    &v1,
                    rho,
                );
                let (dq4, dw4) =
                    derivative(self.cfg, b, &(q + dq3 * h), &(w + dw3 * h), &r2, &v2, rho);
                q += (dq1 + dq2 * 2.0 + dq3 * 2.0 + dq4) * (h / 6.0);
                w += (dw1 + dw2 * 2.0 + dw3 * 2.0 + dw4) * (h / 6.0);
                let nq = q.norm();
                if !(nq.is_finite() && nq > 0.0 && w.iter().all(|x| x.is_finite())) {
                    return None;
                }
                q /= nq;
            }
            out.push((UnitQuaternion::new_unchecked(q), w));
        }
        Some(out)
    }

    /// Weighted residuals over the first `n` samples into `out`; `false` if the motion diverged.
    fn residuals(&self, b: &[f64; N_PARAMS], n: usize, out: &mut Vec<f64>) -> bool {
        let Some(states) = self.propagate(b, n) else {
            return false;
        };
        let tr = self.track;
        let obs = self.cfg.observables;
        for (k, (q, w)) in states.iter().enumerate() {
            if obs != Observables::Gyro {
                let pred = q.inverse_transform_vector(&tr.b_i[k]);
                out.extend(((tr.mag[k] - pred) / self.cfg.sigma_mag_t).iter());
            }
            if obs != Observables::Magnetometer {
                out.extend(((tr.gyro[k] - w) / self.cfg.sigma_gyro_rad_s).iter());
            }
        }
        true
    }
}

fn to_arr(x: &[f64]) -> [f64; N_PARAMS] {
    let mut b = [0.0; N_PARAMS];
    b.copy_from_slice(&x[..N_PARAMS]);
    b
}

/// Outcome of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct IdentResult {
    /// Estimate of `b` ([`PARAM_NAMES`] order).
    pub estimate: [f64; N_PARAMS],
    /// Covariance of the estimate, `s² (JᵀJ)⁻¹`.
    pub covariance: DMatrix<f64>,
    /// Standard deviations (square roots of the covariance diagonal).
    pub sigma: [f64; N_PARAMS],
    /// Static margin `l_stab` of the estimate, m.
    pub static_margin_m: f64,
    /// Its standard deviation, m.
    pub static_margin_sigma_m: f64,
    /// RMS of the weighted residuals (≈ 1 when the model fits to the sensor noise).
    pub rms_weighted_residual: f64,
    /// Samples fitted.
    pub samples: usize,
    /// Arc fitted, s.
    pub arc_s: f64,
    /// Cost of the differential-evolution start on its arc.
    pub de_cost: f64,
    /// Objective evaluations of the DE start.
    pub de_evaluations: usize,
    /// Levenberg–Marquardt iterations over all arcs.
    pub lm_iterations: usize,
}

/// Identifies `b` from `tel` (see the module doc).
pub fn identify(tel: &Telemetry, cfg: &IdentConfig) -> Result<IdentResult, IdentError> {
    cfg.check()?;
    let track = Track::new(tel, cfg.t_max_s)?;
    let mut attempt_cfg = cfg.clone();
    let mut best: Option<IdentResult> = None;
    for _ in 0..=cfg.retries {
        let r = attempt(&track, &attempt_cfg)?;
        let done = r.rms_weighted_residual < cfg.accept_rms;
        if best
            .as_ref()
            .is_none_or(|b| r.rms_weighted_residual < b.rms_weighted_residual)
        {
            best = Some(r);
        }
        if done {
            break;
        }
        attempt_cfg.de_window_s *= 0.5;
        attempt_cfg.seed = attempt_cfg.seed.wrapping_add(1);
    }
    best.ok_or_else(|| IdentError::Search("no attempt ran".into()))
}

/// One DE start and its LM refinement.
fn attempt(track: &Track, cfg: &IdentConfig) -> Result<IdentResult, IdentError> {
    let model = Model { cfg, track };
    let n_all = track.len();
    let t0 = track.t[0];
    let n_at = |arc: f64| {
        track
            .t
            .iter()
            .take_while(|&&t| t - t0 <= arc)
            .count()
            .max(20)
    };

    // Global start on the first arc.
    let n_de = n_at(cfg.de_window_s).min(n_all);
    let cost = |x: &[f64]| {
        let mut r = Vec::new();
        if model.residuals(&to_arr(x), n_de, &mut r) {
            0.5 * r.iter().map(|v| v * v).sum::<f64>()
        } else {
            f64::INFINITY
        }
    };
    let de_cfg = DeConfig {
        population: cfg.de_population,
        max_generations: cfg.de_generations,
        mutation: (0.5, 1.0),
        crossover: 0.9,
        strategy: DeStrategy::CurrentToBest1Bin,
        seed: cfg.seed,
        tol: 1e-8,
        atol: 0.0,
        parallel: false,
    };
    let de = differential_evolution::minimize(cost, &cfg.bounds, &de_cfg)
        .map_err(|e| IdentError::Search(e.to_string()))?;

    // Refinement over doubling arcs.
    let fd: Vec<f64> = cfg.bounds.iter().map(|(lo, hi)| 1e-7 * (hi - lo)).collect();
    let lm_cfg = LmConfig {
        max_iterations: 30,
        ftol: 1e-9,
        ..LmConfig::default()
    };
    let mut x = de.x.clone();
    let mut arc = cfg.de_window_s;
    let mut lm_iterations = 0;
    let last = loop {
        let n = n_at(arc).min(n_all);
        let res = least_squares::levenberg_marquardt(
            |x: &[f64], out: &mut Vec<f64>| model.residuals(&to_arr(x), n, out),
            &x,
            &cfg.bounds,
            &fd,
            &lm_cfg,
        )
        .map_err(|e| IdentError::Search(e.to_string()))?;
        lm_iterations += res.iterations;
        x = res.x.clone();
        if n == n_all {
            break res;
        }
        arc *= 2.0;
    };
    let estimate = to_arr(&last.x);
    let mut sigma = [0.0; N_PARAMS];
    for (i, s) in sigma.iter_mut().enumerate() {
        *s = last.covariance[(i, i)].sqrt();
    }
    let dl_dk = -cfg.jx_kgm2 / (cfg.c0 * cfg.s_x_m2);
    Ok(IdentResult {
        static_margin_m: cfg.static_margin_m(&estimate),
        static_margin_sigma_m: dl_dk.abs() * sigma[8],
        estimate,
        covariance: last.covariance,
        sigma,
        rms_weighted_residual: (2.0 * last.cost / last.m as f64).sqrt(),
        samples: n_all,
        arc_s: track.t[n_all - 1] - t0,
        de_cost: de.cost,
        de_evaluations: de.evaluations,
        lm_iterations,
    })
}

/// The linearised covariance `s² (JᵀJ)⁻¹` of `b` at `b0` for the samples and sensors of `cfg`, without
/// a search: seed A's sensitivity analysis of a sensor set (steps 5–7 of A.13's methodology). Returns
/// the covariance and the standard deviation of the static margin, m.
pub fn covariance_at(
    tel: &Telemetry,
    cfg: &IdentConfig,
    b0: &[f64; N_PARAMS],
) -> Result<(DMatrix<f64>, f64), IdentError> {
    cfg.check()?;
    let track = Track::new(tel, cfg.t_max_s)?;
    let model = Model { cfg, track: &track };
    let n = track.len();
    let fd: Vec<f64> = cfg.bounds.iter().map(|(lo, hi)| 1e-7 * (hi - lo)).collect();
    let res = least_squares::levenberg_marquardt(
        |x: &[f64], out: &mut Vec<f64>| model.residuals(&to_arr(x), n, out),
        b0,
        &cfg.bounds,
        &fd,
        &LmConfig {
            max_iterations: 0,
            ..LmConfig::default()
        },
    )
    .map_err(|e| IdentError::Search(e.to_string()))?;
    let dl_dk = cfg.jx_kgm2 / (cfg.c0 * cfg.s_x_m2);
    let sigma_l = dl_dk * res.covariance[(8, 8)].sqrt();
    Ok((res.covariance, sigma_l))
}

/// The true `b` of a logged run: `W`, `U` from the logged truth at the first sample, `P` and `K` from the
/// truth spacecraft (principal inertia, drag coefficient, characteristic area, centre of pressure).
pub fn truth_params(
    tel: &Telemetry,
    inertia_kgm2: [f64; 3],
    c0: f64,
    s_x_m2: f64,
    cop_offset_b_m: [f64; 3],
) -> Result<[f64; N_PARAMS], IdentError> {
    let track = Track::new(tel, f64::INFINITY)?;
    let missing = |field| IdentError::BadSample {
        field,
        index: 0,
        t_s: track.t[0],
    };
    let q = *tel
        .truth_q_ib_wxyz
        .first()
        .ok_or_else(|| missing("truth_q_ib_wxyz"))?;
    let w = *tel
        .truth_omega_ib_b_rad_s
        .first()
        .ok_or_else(|| missing("truth_omega_ib_b_rad_s"))?;
    let q_ib = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
    let (u, _) = SeedAAngles::from_quat(&(track.q_io(0).inverse() * q_ib));
    let jx = inertia_kgm2[0];
    let kk = c0 * s_x_m2 / jx;
    Ok([
        w[0],
        w[1],
        w[2],
        u.psi,
        u.alpha_n,
        u.phi,
        inertia_kgm2[1] / jx,
        inertia_kgm2[2] / jx,
        kk * cop_offset_b_m[0],
        kk * cop_offset_b_m[1],
        kk * cop_offset_b_m[2],
    ])
}

/// Relative errors of the groups `W, U, P, K` (`‖Δ‖ / ‖truth‖` per group; angle differences wrapped
/// into (−π, π]).
///
/// ```
/// use adcs_sim::analysis::identification::group_errors;
/// let t = [1.0, 0.0, 0.0, 0.5, 0.5, 0.5, 4.0, 4.0, 1.0, 0.0, 0.0];
/// let mut e = t;
/// e[6] = 4.4;
/// let g = group_errors(&e, &t);
/// assert_eq!(g[0], 0.0);
/// assert!((g[2] - 0.4 / 32f64.sqrt()).abs() < 1e-12);
/// ```
pub fn group_errors(estimate: &[f64; N_PARAMS], truth: &[f64; N_PARAMS]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (g, (_, range)) in GROUPS.iter().enumerate() {
        let (mut num, mut den) = (0.0, 0.0);
        for i in range.clone() {
            let mut d = estimate[i] - truth[i];
            if i == 3 || i == 5 {
                d = adcs_core::math::angles_seed_a::wrap_pi(d);
            }
            num += d * d;
            den += truth[i] * truth[i];
        }
        out[g] = (num / den).sqrt();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic log of the model itself (circular 400 km equatorial orbit, dipole-like field), so the
    /// fit must recover `b` to the noise-free precision.
    fn synthetic(b: &[f64; N_PARAMS], cfg: &IdentConfig, n: usize) -> Telemetry {
        let r0: f64 = 6_778_137.0;
        let n_orb = (crate::orbit::MU_EARTH_M3_S2 / r0.powi(3)).sqrt();
        let mut tel = Telemetry::default();
        for k in 0..n {
            let t = k as f64;
            let (s, c) = (n_orb * t).sin_cos();
            tel.t_s.push(t);
            tel.r_i_m.push([r0 * c, r0 * s * 0.8, r0 * s * 0.6]);
            tel.b_field_i_t
                .push([2e-5 * s, -1e-5 * c, 3e-5 * (1.0 + 0.1 * s)]);
            tel.density_kg_m3.push(5e-12);
            tel.mag_b_t.push([0.0; 3]);
            tel.gyro_b_rad_s.push([0.0; 3]);
            tel.truth_q_ib_wxyz.push([1.0, 0.0, 0.0, 0.0]);
            tel.truth_omega_ib_b_rad_s.push([0.0; 3]);
        }
        let track = Track::new(&tel, f64::INFINITY).unwrap();
        let states = Model { cfg, track: &track }.propagate(b, n).unwrap();
        for (k, (q, w)) in states.iter().enumerate() {
            let m = q.inverse_transform_vector(&track.b_i[k]);
            tel.mag_b_t[k] = [m.x, m.y, m.z];
            tel.gyro_b_rad_s[k] = [w.x, w.y, w.z];
        }
        tel
    }

    fn cfg() -> IdentConfig {
        let mut c = IdentConfig::new([0.3, 0.1, 0.1], 2.2, 0.006, 8e-9, 0.01, 1.0);
        c.de_window_s = 300.0;
        c.de_population = 30;
        c.de_generations = 60;
        c
    }

    const B: [f64; N_PARAMS] = [
        2e-3, -1e-3, 1.5e-3, 0.4, 0.35, -0.7, 6.0, 5.5, -0.3, 0.01, -0.005,
    ];

    #[test]
    fn noise_free_model_log_gives_back_its_parameters_from_near_truth() {
        let c = cfg();
        let tel = synthetic(&B, &c, 600);
        let track = Track::new(&tel, f64::INFINITY).unwrap();
        let model = Model {
            cfg: &c,
            track: &track,
        };
        let mut start = B;
        start[0] *= 1.05;
        start[4] += 0.02;
        start[6] *= 0.95;
        start[8] *= 1.1;
        let fd: Vec<f64> = c.bounds.iter().map(|(lo, hi)| 1e-7 * (hi - lo)).collect();
        let r = least_squares::levenberg_marquardt(
            |x: &[f64], out: &mut Vec<f64>| model.residuals(&to_arr(x), 600, out),
            &start,
            &c.bounds,
            &fd,
            &LmConfig::default(),
        )
        .unwrap();
        let g = group_errors(&to_arr(&r.x), &B);
        // Exact data: every group within 1e-4 (limited by the FD Jacobian and the stopping rule).
        assert!(g.iter().all(|e| *e < 1e-4), "{g:?}");
    }

    #[test]
    fn truth_params_invert_the_initial_attitude() {
        let c = cfg();
        let tel = synthetic(&B, &c, 30);
        let track = Track::new(&tel, f64::INFINITY).unwrap();
        let q0 = track.q_io(0)
            * SeedAAngles {
                psi: B[3],
                alpha_n: B[4],
                phi: B[5],
            }
            .to_quat();
        let mut tel = tel;
        tel.truth_q_ib_wxyz[0] = [q0.w, q0.i, q0.j, q0.k];
        tel.truth_omega_ib_b_rad_s[0] = [B[0], B[1], B[2]];
        // J_x = 0.006 and c0 S_x = 0.022: r_cp = K J_x / (c0 S_x).
        let kk = 0.006 / 0.022;
        let b = truth_params(
            &tel,
            [0.006, 0.036, 0.033],
            2.2,
            0.01,
            [B[8] * kk, B[9] * kk, B[10] * kk],
        )
        .unwrap();
        for i in 0..N_PARAMS {
            assert!((b[i] - B[i]).abs() < 1e-12, "{i}: {} vs {}", b[i], B[i]);
        }
        assert!((c.static_margin_m(&b) - 0.3 * kk).abs() < 1e-15);
    }

    #[test]
    fn invalid_inputs_are_named() {
        let mut c = cfg();
        c.bounds[4] = (0.0, f64::NAN);
        let tel = synthetic(&B, &cfg(), 30);
        let e = identify(&tel, &c).unwrap_err();
        assert!(e.to_string().contains("U.alpha_n_rad"), "{e}");
        let mut c = cfg();
        c.sigma_mag_t = 0.0;
        let e = identify(&tel, &c).unwrap_err();
        assert!(e.to_string().contains("sigma_mag_t"), "{e}");
        let e = identify(&tel.truncated(5.0), &cfg()).unwrap_err();
        assert!(matches!(e, IdentError::TooShort { n: 6, .. }), "{e}");
        let e = identify(&Telemetry::default(), &cfg()).unwrap_err();
        assert!(matches!(e, IdentError::TooShort { n: 0, .. }), "{e}");
        let mut bad = tel.clone();
        bad.mag_b_t[7][1] = f64::NAN;
        let e = identify(&bad, &cfg()).unwrap_err();
        assert!(e.to_string().contains("mag_b_t at sample 7"), "{e}");
    }
}
