//! Every relative equilibrium of [`RelativeModel`] (gravity gradient + box aerodynamics, optional gyrostat
//! momentum) on the rotation group: the numeric counterpart of seed A's Tables 3 and 4 (DIGEST A.5),
//! valid for any inertia tensor, centre-of-pressure offset and internal momentum.
//!
//! Method: damped Newton on the torque balance `f(q) = M_gr + M_a − ω × (Jω + h) = 0`
//! ([`RelativeModel::residual_b`]) from every point of a deterministic, nearly uniform grid of unit
//! quaternions (a super-Fibonacci spiral: `q_k = (r sin a, r cos a, R sin b, R cos b)` with
//! `s = k + ½`, `r = √(s/n)`, `R = √(1 − s/n)`, `a = 2πs/√2`, `b = 2πs/ψ`, `ψ⁴ = ψ + 4`). The unknown is
//! a rotation increment `δθ` in body axes (`q ← q ⊗ exp(δθ/2)`), the 3×3 Jacobian is formed by central
//! differences, the step is limited to 0.5 rad and halved (at most 8 times) until `|f|` decreases.
//! Iterations are bounded ([`SolverConfig::max_iterations`]); a start that stalls or runs out is dropped.
//! A root is accepted when `|f| ≤ tol · s` with `s` = [`RelativeModel::torque_scale_nm`], and roots closer
//! than [`SolverConfig::dedup_rad`] (attitude angle, `q ≡ −q`) are merged.
//!
//! Completeness cannot be proved by a finite search. It is argued by (a) the density of the grid: the
//! default 4096 starts lie within about 0.2 rad of every attitude, finer than the spacing of distinct
//! equilibria in Tables 3 and 4 for parameters away from the cell boundaries (where two roots merge);
//! (b) the tests: the solver finds exactly the closed-form sets of both tables in every cell, and pure
//! gravity gradient's 24 principal-axis attitudes, and doubling the grid finds nothing new
//! (`tests/tests/seed_a_equilibria.rs`). Near a cell boundary (a double root) or for a continuum of
//! equilibria (e.g. `J_y = J_z` with the centre of pressure on `x`: any rotation about `x` at `α = 0`) the
//! count is not meaningful; [`Equilibrium::isolated`] reports a near-singular Jacobian.
//!
//! The residual is only piecewise smooth (kinks of the area ratio where a body component of `v̂` vanishes);
//! Table 4's equilibria lie on such kinks. Newton still converges there because each smooth piece's
//! linear model vanishes at the same point; the tests cover it.

use super::equilibria_model::RelativeModel;
use super::equilibria_stability::{StabilityReport, stability};
use adcs_core::ConfigError;
use adcs_core::math::angles_seed_a::SeedAAngles;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverConfig {
    /// Number of starting attitudes (≥ 1).
    pub starts: usize,
    /// Newton iterations per start (≥ 1).
    pub max_iterations: usize,
    /// Relative residual at which a root is accepted, in `(0, 1)`.
    pub tol: f64,
    /// Attitude angle (rad) below which two roots are the same, in `(0, 0.1]`.
    pub dedup_rad: f64,
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self {
            starts: 4096,
            max_iterations: 60,
            tol: 1e-11,
            dedup_rad: 1e-5,
        }
    }
}

impl SolverConfig {
    /// Checks the ranges.
    ///
    /// ```
    /// use adcs_sim::analysis::equilibria_solver::SolverConfig;
    /// assert!(SolverConfig::default().validate().is_ok());
    /// assert!(SolverConfig { starts: 0, ..Default::default() }.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.starts == 0 {
            return Err(ConfigError::OutOfRange {
                field: "starts",
                allowed: "[1, inf)",
            });
        }
        if self.max_iterations == 0 {
            return Err(ConfigError::OutOfRange {
                field: "max_iterations",
                allowed: "[1, inf)",
            });
        }
        adcs_core::error::check::in_range(self.tol, 1e-16, 1.0, "tol", "[1e-16, 1]")?;
        adcs_core::error::check::in_range(self.dedup_rad, 1e-12, 0.1, "dedup_rad", "[1e-12, 0.1]")?;
        Ok(())
    }
}

/// One relative equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Attitude `q_ob` (body → orbital), scalar part ≥ 0.
    pub q_ob: UnitQuaternion<f64>,
    /// Seed A's angles of `q_ob` (DIGEST A.3.1).
    pub angles: SeedAAngles<f64>,
    /// `|f| / s` at the root.
    pub residual_rel: f64,
    /// The Jacobian's smallest singular value is above `1e-6` of its largest (an isolated root).
    pub isolated: bool,
    /// Linear stability.
    pub stability: StabilityReport,
}

/// `n` nearly uniform unit quaternions (super-Fibonacci spiral, module doc).
///
/// ```
/// use adcs_sim::analysis::equilibria_solver::quaternion_grid;
/// let g = quaternion_grid(100);
/// assert_eq!(g.len(), 100);
/// assert!(g.iter().all(|q| (q.norm() - 1.0).abs() < 1e-12));
/// ```
pub fn quaternion_grid(n: usize) -> Vec<UnitQuaternion<f64>> {
    // ψ: the real root > 1 of x⁴ = x + 4.
    const PSI: f64 = 1.533_751_168_755_204_3;
    let phi = core::f64::consts::SQRT_2;
    let two_pi = core::f64::consts::TAU;
    (0..n)
        .map(|k| {
            let s = k as f64 + 0.5;
            let t = s / n as f64;
            let (r, rr) = (t.sqrt(), (1.0 - t).sqrt());
            let (a, b) = (two_pi * s / phi, two_pi * s / PSI);
            UnitQuaternion::from_quaternion(Quaternion::new(
                r * a.sin(),
                r * a.cos(),
                rr * b.sin(),
                rr * b.cos(),
            ))
        })
        .collect()
}

fn jacobian(model: &RelativeModel, q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    const H: f64 = 1e-7;
    let mut j = Matrix3::zeros();
    for k in 0..3 {
        let mut d = Vector3::zeros();
        d[k] = H;
        let fp = model.residual_b(&(q * UnitQuaternion::from_scaled_axis(d)), None);
        let fm = model.residual_b(&(q * UnitQuaternion::from_scaled_axis(-d)), None);
        j.set_column(k, &((fp - fm) / (2.0 * H)));
    }
    j
}

/// Newton from `q0`: the root, or `None` if it stalls or runs out of iterations.
fn newton(
    model: &RelativeModel,
    q0: UnitQuaternion<f64>,
    cfg: &SolverConfig,
) -> Option<UnitQuaternion<f64>> {
    let tol = cfg.tol * model.torque_scale_nm();
    let mut q = q0;
    let mut f = model.residual_b(&q, None);
    for _ in 0..cfg.max_iterations {
        let fnorm = f.norm();
        if fnorm <= tol {
            return Some(q);
        }
        let j = jacobian(model, &q);
        let step = j
            .try_inverse()
            .map(|ji| -(ji * f))
            .filter(|s| s.iter().all(|x| x.is_finite()))
            .unwrap_or_else(|| -(j.transpose() * f) * (1.0 / (j.norm_squared().max(1e-300))));
        let n = step.norm();
        let mut step = if n > 0.5 { step * (0.5 / n) } else { step };
        let mut accepted = false;
        for _ in 0..9 {
            let qn = q * UnitQuaternion::from_scaled_axis(step);
            let fn_ = model.residual_b(&qn, None);
            if fn_.norm() < fnorm {
                q = qn;
                f = fn_;
                accepted = true;
                break;
            }
            step *= 0.5;
        }
        if !accepted {
            return (fnorm <= tol).then_some(q);
        }
    }
    (f.norm() <= tol).then_some(q)
}

fn angle_between(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let d = a.coords.dot(&b.coords).abs().min(1.0);
    2.0 * d.acos()
}

/// Every relative equilibrium found from `cfg.starts` starts, sorted by `(ψ, α_n, φ)`.
///
/// ```
/// use adcs_sim::analysis::equilibria_model::RelativeModel;
/// use adcs_sim::analysis::equilibria_solver::{find_equilibria, SolverConfig};
/// use adcs_sim::torques::aero_box::BoxAero;
/// use nalgebra::{Matrix3, Vector3};
/// // Pure gravity gradient, three different moments: the 24 principal-axis attitudes.
/// let aero = BoxAero::new(0.3, 0.1, 0.1, 2.2, Vector3::zeros()).unwrap();
/// let j = Matrix3::from_diagonal(&Vector3::new(0.01, 0.03, 0.02));
/// let m = RelativeModel::earth(j, Vector3::zeros(), aero, 0.0, 500e3).unwrap();
/// let cfg = SolverConfig { starts: 512, ..Default::default() };
/// let eq = find_equilibria(&m, &cfg).unwrap();
/// assert_eq!(eq.len(), 24);
/// assert_eq!(eq.iter().filter(|e| e.stability.stability.linearly_stable()).count(), 4); // Lagrange
/// ```
///
/// # Errors
/// An invalid `cfg` ([`SolverConfig::validate`]).
pub fn find_equilibria(
    model: &RelativeModel,
    cfg: &SolverConfig,
) -> Result<Vec<Equilibrium>, ConfigError> {
    cfg.validate()?;
    let mut roots: Vec<UnitQuaternion<f64>> = Vec::new();
    for q0 in quaternion_grid(cfg.starts) {
        if let Some(q) = newton(model, q0, cfg)
            && !roots.iter().any(|r| angle_between(r, &q) < cfg.dedup_rad)
        {
            roots.push(q);
        }
    }
    let scale = model.torque_scale_nm();
    let mut out: Vec<Equilibrium> = roots
        .into_iter()
        .map(|q| {
            let q = if q.w < 0.0 {
                UnitQuaternion::new_unchecked(-q.into_inner())
            } else {
                q
            };
            // Bounded SVD (nalgebra's default iteration count is unbounded).
            let (smax, smin) = jacobian(model, &q)
                .try_svd(false, false, 1e-15, 1_000)
                .map_or((1.0, 0.0), |s| {
                    (s.singular_values.max(), s.singular_values.min())
                });
            Equilibrium {
                q_ob: q,
                angles: SeedAAngles::from_quat(&q).0,
                residual_rel: model.residual_b(&q, None).norm() / scale,
                isolated: smin > 1e-6 * smax,
                stability: stability(model, &q),
            }
        })
        .collect();
    out.sort_by(|a, b| {
        let k = |e: &Equilibrium| (e.angles.psi, e.angles.alpha_n, e.angles.phi);
        k(a).partial_cmp(&k(b))
            .unwrap_or(core::cmp::Ordering::Equal)
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    // The grid covers the group: every attitude of a second, shifted grid is within 0.25 rad of it
    // (4096 points on SO(3), whose volume π² gives a mean spacing of about 0.13 rad).
    #[test]
    fn grid_covers_the_rotation_group() {
        let g = quaternion_grid(4096);
        let probe = quaternion_grid(997);
        for p in &probe {
            let p = p * UnitQuaternion::from_euler_angles(0.01, 0.02, 0.03);
            let d = g
                .iter()
                .map(|q| angle_between(q, &p))
                .fold(f64::INFINITY, f64::min);
            assert!(d < 0.25, "{d}");
        }
    }
}
