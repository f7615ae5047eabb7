//! Resonance passages in a passive run (DIGEST A.8): the angle-of-attack oscillation amplitude jumping while
//! the proper-rotation rate `λ` is near `k_res ω̃`, and a passive run whose longitudinal spin decays slowly
//! through a critical value of (A-u10).
//!
//! Window statistics (windows of `window_s`, consecutive, not overlapping): the amplitude is the largest
//! spatial angle of attack `α_n` (the angle between body x and the flow, i.e. how far the axis swings off
//! the flow, trim included), the swing half its peak-to-peak range, `ω̃ = π · (number of
//! crossings of the window mean) / window`, `λ` the mean rate of the unwrapped proper rotation `φ`
//! (`v̂_b = (cos α, sin α sin φ, sin α cos φ)`, DIGEST A.3), and the mean longitudinal rate `ω_x`.
//! A passage is a run of windows whose amplitude exceeds `jump_ratio` times the smallest amplitude of the
//! `lookback` windows before it (floored at `amplitude_floor_rad`); it is reported at the window of steepest
//! growth inside the run.
//!
//! The run ([`SpinDecayRun`]) is the truth rigid body of [`crate::dynamics`] on a circular point-mass
//! orbit under seed A's box aerodynamics ([`crate::torques::aero_box`], flow = orbital velocity, constant
//! density) and gravity gradient, plus a small axial torque `−J_x ω_x / τ` that makes the spin decay
//! exponentially with time constant `τ`.

use super::resonance::{Precession, TABLE_5};
use crate::dynamics::{EARTH_MU_M3_S2, FnEnvironment, Inputs, Loads, Spacecraft, State, rk4_step};
use crate::torques::aero_box::BoxAero;
use crate::torques::gravity_gradient;
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Detector settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectorConfig {
    /// Window length (s); several angle-of-attack periods.
    pub window_s: f64,
    /// Amplitude growth that counts as a jump (> 1).
    pub jump_ratio: f64,
    /// Windows before a window that set its baseline (≥ 1).
    pub lookback: usize,
    /// Smallest baseline amplitude (rad), so a motion starting at rest is not divided by zero.
    pub amplitude_floor_rad: f64,
}

impl DetectorConfig {
    /// Validated settings.
    ///
    /// # Errors
    /// A field outside its range, named.
    pub fn new(
        window_s: f64,
        jump_ratio: f64,
        lookback: usize,
        amplitude_floor_rad: f64,
    ) -> Result<Self, ConfigError> {
        check::positive(window_s, "window_s")?;
        if !(jump_ratio > 1.0 && jump_ratio.is_finite()) {
            return Err(ConfigError::OutOfRange {
                field: "jump_ratio",
                allowed: "(1, inf)",
            });
        }
        if lookback == 0 {
            return Err(ConfigError::OutOfRange {
                field: "lookback",
                allowed: "[1, inf)",
            });
        }
        check::positive(amplitude_floor_rad, "amplitude_floor_rad")?;
        Ok(Self {
            window_s,
            jump_ratio,
            lookback,
            amplitude_floor_rad,
        })
    }
}

/// Statistics of one window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowStats {
    /// Window centre (s).
    pub t_mid_s: f64,
    /// Largest angle of attack in the window (rad).
    pub amplitude_rad: f64,
    /// Half the peak-to-peak angle of attack (rad).
    pub swing_rad: f64,
    /// Mean angle of attack (rad).
    pub mean_alpha_rad: f64,
    /// Angle-of-attack oscillation frequency `ω̃` (rad/s); 0 without a crossing.
    pub omega_tilde_rad_s: f64,
    /// Mean proper-rotation rate `λ` (rad/s).
    pub lambda_rad_s: f64,
    /// Mean longitudinal rate `ω_x` (rad/s).
    pub spin_rad_s: f64,
}

/// A detected resonance passage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passage {
    /// Time of the steepest amplitude growth (window centre, s).
    pub t_s: f64,
    /// Longitudinal rate there (rad/s).
    pub spin_rad_s: f64,
    /// `λ / ω̃` there (NaN without an oscillation).
    pub lambda_over_omega: f64,
    /// Baseline amplitude before the jump (rad).
    pub amplitude_before_rad: f64,
    /// Largest amplitude in the jump (rad).
    pub amplitude_after_rad: f64,
    /// Table 5's `k_res` nearest to `λ/ω̃` (signed; NaN without an oscillation).
    pub nearest_k_res: f64,
}

/// Angle of attack and proper rotation `(α_n, φ)` of the flow direction `v_hat_b` (body axes).
///
/// ```
/// use adcs_sim::analysis::resonance_detect::alpha_phi;
/// use nalgebra::Vector3;
/// let (a, f) = alpha_phi(&Vector3::new(0.0, 1.0, 0.0));
/// assert!((a - core::f64::consts::FRAC_PI_2).abs() < 1e-15 && (f - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// ```
pub fn alpha_phi(v_hat_b: &Vector3<f64>) -> (f64, f64) {
    let n = v_hat_b.norm();
    if !(n > 0.0 && n.is_finite()) {
        return (f64::NAN, f64::NAN);
    }
    let v = v_hat_b / n;
    let alpha = v.x.clamp(-1.0, 1.0).acos();
    (alpha, v.y.atan2(v.z))
}

/// Window statistics of a sampled motion: times (s, increasing), angle of attack (rad), proper rotation
/// (rad, wrapped or not), longitudinal rate (rad/s).
///
/// # Errors
/// Slices of different lengths or fewer than two samples (`"t_s"`).
pub fn window_stats(
    t_s: &[f64],
    alpha_rad: &[f64],
    phi_rad: &[f64],
    spin_rad_s: &[f64],
    window_s: f64,
) -> Result<Vec<WindowStats>, ConfigError> {
    check::positive(window_s, "window_s")?;
    let n = t_s.len();
    if n < 2 || alpha_rad.len() != n || phi_rad.len() != n || spin_rad_s.len() != n {
        return Err(ConfigError::Inconsistent(
            "t_s, alpha_rad, phi_rad and spin_rad_s must have the same length, at least 2",
        ));
    }
    // Unwrapped φ.
    let mut phi_u = Vec::with_capacity(n);
    let mut acc = phi_rad[0];
    phi_u.push(acc);
    for k in 1..n {
        let mut d = phi_rad[k] - phi_rad[k - 1];
        d = (d + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU) - core::f64::consts::PI;
        acc += d;
        phi_u.push(acc);
    }
    let mut out = Vec::new();
    let mut start = 0;
    while start < n {
        let t0 = t_s[start];
        let mut end = start;
        while end < n && t_s[end] < t0 + window_s {
            end += 1;
        }
        if end == n && t_s[end - 1] - t0 < 0.9 * window_s {
            break; // an incomplete last window
        }
        let a = &alpha_rad[start..end];
        let (mut lo, mut hi, mut sum) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
        for &x in a {
            lo = lo.min(x);
            hi = hi.max(x);
            sum += x;
        }
        let mean = sum / a.len() as f64;
        let crossings = a
            .windows(2)
            .filter(|w| (w[0] - mean) * (w[1] - mean) < 0.0)
            .count();
        let dt = t_s[end - 1] - t0;
        let lambda = if dt > 0.0 {
            (phi_u[end - 1] - phi_u[start]) / dt
        } else {
            0.0
        };
        let spin = spin_rad_s[start..end].iter().sum::<f64>() / (end - start) as f64;
        out.push(WindowStats {
            t_mid_s: 0.5 * (t0 + t_s[end - 1]),
            amplitude_rad: hi,
            swing_rad: 0.5 * (hi - lo),
            mean_alpha_rad: mean,
            omega_tilde_rad_s: if dt > 0.0 {
                core::f64::consts::PI * crossings as f64 / dt
            } else {
                0.0
            },
            lambda_rad_s: lambda,
            spin_rad_s: spin,
        });
        start = end;
    }
    Ok(out)
}

/// Table 5's signed `k_res` (either precession type) nearest to `ratio`.
pub fn nearest_k_res(ratio: f64) -> f64 {
    if !ratio.is_finite() {
        return f64::NAN;
    }
    let mut best = (f64::INFINITY, f64::NAN);
    for r in TABLE_5.iter() {
        for k in [r.k_abs, -r.k_abs] {
            if (k < 0.0 && !r.plus_minus) || (k == 0.0 && best.1 == 0.0) {
                continue;
            }
            let e = (ratio - k).abs();
            if e < best.0 {
                best = (e, k);
            }
        }
    }
    best.1
}

/// Resonance passages in window statistics (see the module doc).
pub fn find_passages(stats: &[WindowStats], cfg: &DetectorConfig) -> Vec<Passage> {
    let mut out = Vec::new();
    let mut k = cfg.lookback;
    while k < stats.len() {
        let base = stats[k - cfg.lookback..k]
            .iter()
            .map(|w| w.amplitude_rad)
            .fold(f64::INFINITY, f64::min)
            .max(cfg.amplitude_floor_rad);
        if stats[k].amplitude_rad < cfg.jump_ratio * base {
            k += 1;
            continue;
        }
        // The run of jumped windows from the first growing one before k.
        let mut first = k;
        while first > 0 && stats[first - 1].amplitude_rad > base * 1.0001 {
            first -= 1;
        }
        let mut last = k;
        let mut peak = stats[k].amplitude_rad;
        while last + 1 < stats.len() && stats[last + 1].amplitude_rad >= cfg.jump_ratio * base {
            last += 1;
            peak = peak.max(stats[last].amplitude_rad);
        }
        let mut steepest = first.max(1);
        for j in first.max(1)..=last {
            if stats[j].amplitude_rad - stats[j - 1].amplitude_rad
                > stats[steepest].amplitude_rad - stats[steepest - 1].amplitude_rad
            {
                steepest = j;
            }
        }
        let w = &stats[steepest];
        let ratio = if w.omega_tilde_rad_s > 0.0 {
            w.lambda_rad_s / w.omega_tilde_rad_s
        } else {
            f64::NAN
        };
        out.push(Passage {
            t_s: w.t_mid_s,
            spin_rad_s: w.spin_rad_s,
            lambda_over_omega: ratio,
            amplitude_before_rad: base,
            amplitude_after_rad: peak,
            nearest_k_res: nearest_k_res(ratio),
        });
        k = last + 1 + cfg.lookback;
    }
    out
}

/// A passive run with a slowly decaying longitudinal spin (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinDecayRun {
    /// Principal inertia `(J_x, J_y, J_z)` (kg·m²).
    pub inertia_kgm2: [f64; 3],
    /// Box aerodynamics (centre of pressure relative to the centre of mass in it).
    pub aero: BoxAero,
    /// Constant density (kg/m³).
    pub density_kg_m3: f64,
    /// Circular-orbit altitude above a 6 378 136.3 m sphere (m).
    pub altitude_m: f64,
    /// Initial longitudinal spin (rad/s).
    pub spin0_rad_s: f64,
    /// Spin-decay time constant `τ` (s).
    pub spin_decay_s: f64,
    /// Initial angle of attack, tilted about body y (rad).
    pub alpha0_rad: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// RK4 step (s).
    pub dt_s: f64,
    /// Output sample interval (s), a multiple of `dt_s`.
    pub sample_s: f64,
}

/// Samples of a run: time, angle of attack, proper rotation, longitudinal rate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunSamples {
    /// Time (s).
    pub t_s: Vec<f64>,
    /// Angle of attack `α_n` (rad).
    pub alpha_rad: Vec<f64>,
    /// Proper rotation `φ` (rad, wrapped).
    pub phi_rad: Vec<f64>,
    /// Body rate `ω_x` (rad/s).
    pub spin_rad_s: Vec<f64>,
}

impl SpinDecayRun {
    /// Run it.
    ///
    /// # Errors
    /// A field outside its range, named; a non-finite step (`"dt_s"`).
    pub fn run(&self) -> Result<RunSamples, ConfigError> {
        for (v, f) in [
            (self.density_kg_m3, "density_kg_m3"),
            (self.altitude_m, "altitude_m"),
            (self.spin_decay_s, "spin_decay_s"),
            (self.duration_s, "duration_s"),
            (self.dt_s, "dt_s"),
            (self.sample_s, "sample_s"),
        ] {
            check::positive(v, f)?;
        }
        check::finite(self.spin0_rad_s, "spin0_rad_s")?;
        check::finite(self.alpha0_rad, "alpha0_rad")?;
        check::positive3(&Vector3::from(self.inertia_kgm2), "inertia_kgm2")?;
        let j = Matrix3::from_diagonal(&Vector3::from(self.inertia_kgm2));
        let sc = Spacecraft::<0>::rigid(j, true)?;
        let r0 = crate::orbit::R_EARTH_M + self.altitude_m;
        let v0 = (EARTH_MU_M3_S2 / r0).sqrt();
        let n_orb = v0 / r0;
        // Body x along the velocity (inertial y), body z along the orbit normal, then tilted by α₀ about y.
        let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::FRAC_PI_2)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), self.alpha0_rad);
        let mut x = State::<0>::at_rest(Vector3::new(r0, 0.0, 0.0), Vector3::new(0.0, v0, 0.0))
            .with_attitude(q);
        x.omega_ib_b =
            Vector3::new(self.spin0_rad_s, 0.0, 0.0) + q.inverse() * (Vector3::z() * n_orb);
        let (aero, rho, jx, tau) = (
            self.aero,
            self.density_kg_m3,
            self.inertia_kgm2[0],
            self.spin_decay_s,
        );
        let mut env = FnEnvironment(|_t: f64, s: &State<0>, _u: &Inputs<0>| {
            let v_b = s.to_body(&s.v_i_m_s);
            let r_b = s.to_body(&s.r_i_m);
            let m = aero.torque_b(rho, &v_b)
                + gravity_gradient::torque_b(EARTH_MU_M3_S2, &r_b, &j)
                + Vector3::new(-jx * s.omega_ib_b.x / tau, 0.0, 0.0);
            Loads {
                torque_b_nm: m,
                accel_i_m_s2: crate::dynamics::environment::point_mass_accel_i(
                    EARTH_MU_M3_S2,
                    &s.r_i_m,
                ),
            }
        });
        let every = (self.sample_s / self.dt_s).round().max(1.0) as u64;
        let steps = (self.duration_s / self.dt_s).ceil() as u64;
        let mut out = RunSamples::default();
        let u = Inputs::default();
        for k in 0..=steps {
            if k % every == 0 {
                let (a, f) = alpha_phi(&x.to_body(&x.v_i_m_s));
                out.t_s.push(k as f64 * self.dt_s);
                out.alpha_rad.push(a);
                out.phi_rad.push(f);
                out.spin_rad_s.push(x.omega_ib_b.x);
            }
            if k < steps && !rk4_step(&sc, &mut env, &mut x, &u, k as f64 * self.dt_s, self.dt_s) {
                return Err(ConfigError::NonFinite("dt_s"));
            }
        }
        Ok(out)
    }
}

/// `(precession, k_res)` of the relation a lateral centre-of-mass offset excites at the classical roll
/// resonance: `λ = 0` (the angle-of-attack plane fixed in the body), direct, `d = 1`.
pub const ROLL_RESONANCE: (Precession, f64) = (Precession::Direct, 0.0);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_stats_of_a_sine() {
        // α = 0.1 + 0.02 sin(0.5 t), φ = 0.03 t: amplitude 0.02, ω̃ = 0.5, λ = 0.03.
        let t: Vec<f64> = (0..4000).map(|k| k as f64 * 0.1).collect();
        let a: Vec<f64> = t.iter().map(|t| 0.1 + 0.02 * (0.5 * t).sin()).collect();
        let f: Vec<f64> = t
            .iter()
            .map(|t| (0.03 * t + 3.0).rem_euclid(core::f64::consts::TAU) - 3.0)
            .collect();
        let s = vec![0.2; t.len()];
        let w = window_stats(&t, &a, &f, &s, 100.0).unwrap();
        assert_eq!(w.len(), 4);
        for x in &w {
            assert!((x.amplitude_rad - 0.12).abs() < 1e-4);
            assert!((x.swing_rad - 0.02).abs() < 1e-4);
            // 100 s holds 15.9 half-periods: the crossing count is 15 or 16 (6 %).
            assert!((x.omega_tilde_rad_s / 0.5 - 1.0).abs() < 0.07);
            assert!((x.lambda_rad_s - 0.03).abs() < 1e-9);
        }
    }

    #[test]
    fn a_jump_is_found_once_and_a_steady_motion_never() {
        let mk = |amp: &dyn Fn(usize) -> f64| -> Vec<WindowStats> {
            (0..30)
                .map(|k| WindowStats {
                    t_mid_s: k as f64,
                    amplitude_rad: amp(k),
                    swing_rad: 0.0,
                    mean_alpha_rad: 0.0,
                    omega_tilde_rad_s: 1.0,
                    lambda_rad_s: 1.0,
                    spin_rad_s: 30.0 - k as f64,
                })
                .collect()
        };
        let cfg = DetectorConfig::new(1.0, 2.0, 3, 1e-3).unwrap();
        assert!(find_passages(&mk(&|_| 0.01), &cfg).is_empty());
        let step = mk(&|k| {
            if k < 10 {
                0.01
            } else if k < 13 {
                0.01 + 0.02 * (k - 9) as f64
            } else {
                0.07
            }
        });
        let p = find_passages(&step, &cfg);
        assert_eq!(p.len(), 1);
        assert!(p[0].t_s >= 10.0 && p[0].t_s <= 12.0);
        assert_eq!(p[0].nearest_k_res, 1.0);
    }

    #[test]
    fn nearest_k_is_signed() {
        assert_eq!(nearest_k_res(-0.26), -0.25);
        assert_eq!(nearest_k_res(0.74), 0.75);
        assert_eq!(nearest_k_res(0.01), 0.0);
        assert!(nearest_k_res(f64::NAN).is_nan());
    }
}
