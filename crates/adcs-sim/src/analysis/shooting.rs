//! Periodic solutions of (2′) with the boundary conditions (11), `ω(t₀) = ω(t₀+T)`, `Q(t₀) = Q(t₀+T)`,
//! by shooting (DIGEST B.7).
//!
//! Each iteration integrates (2′) and its variational system over `[t₀, t₀+T]`
//! ([`super::monodromy::propagate_variational`]), so `θ(t₀+T)` and `Δω(t₀+T)` are linear in the unknowns
//! `(θ(t₀), Δω(t₀))`, and solves the 7×6 system (B-u16)
//!
//! ```text
//! Q(t₀+T)∘θ(t₀+T) − Q(t₀)∘θ(t₀) = 2[Q(t₀) − Q(t₀+T)]
//! Δω(t₀+T) − Δω(t₀)             = ω(t₀) − ω(t₀+T)
//! ```
//!
//! by singular value decomposition (least squares; singular values below 1e-12 of the largest dropped:
//! at most 6 of the 7 rows are independent). Update `Q ← (Q + ½Q∘θ)/|·|`, `ω ← ω + Δω`. `Q(t₀+T)` is
//! taken with the sign nearest `Q(t₀)` (`Q ≡ −Q`).
//!
//! Convergence: `|θ(t₀)| < tol_theta_rad` and `|Δω(t₀)| < tol_omega_rad_s` (defaults 1e-8 rad and 1e-11
//! rad/s, about ten times the floor below which the Newton steps stagnate: the adaptive integration of
//! one revolution at the tolerances of [`super::monodromy::integrator`] is reproducible to ~1e-9 rad and
//! ~1e-12 rad/s as the initial state changes), within `max_iterations` (default 12); otherwise
//! [`ShootingError::NotConverged`] with the last step sizes. The monodromy matrix is then recomputed at
//! the converged initial state.

use super::frozen_system::FrozenRevolution;
use super::monodromy::{multipliers, propagate_variational, stability_degree};
use crate::orbit::integrator::IntegrationError;
use nalgebra::{Complex, Matrix4x3, Matrix6, SMatrix, SVector, UnitQuaternion, Vector3};

/// Tolerances and iteration limit of the shooting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingConfig {
    /// Stop when `|θ(t₀)|` is below this, rad.
    pub tol_theta_rad: f64,
    /// ... and `|Δω(t₀)|` below this, rad/s.
    pub tol_omega_rad_s: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl Default for ShootingConfig {
    fn default() -> Self {
        Self {
            tol_theta_rad: 1e-8,
            tol_omega_rad_s: 1e-11,
            max_iterations: 12,
        }
    }
}

/// Why the shooting failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ShootingError {
    /// The integrator failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// The iteration limit was reached.
    #[error(
        "shooting not converged after {iterations} iterations: last |theta| = {theta_rad:e} rad, |d omega| = {omega_rad_s:e} rad/s"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last `|θ(t₀)|`, rad.
        theta_rad: f64,
        /// Last `|Δω(t₀)|`, rad/s.
        omega_rad_s: f64,
    },
}

/// A periodic solution of (2′), (11) with its multipliers.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit {
    /// `Q(t₀)`, body → frozen frame.
    pub q0_gb: UnitQuaternion<f64>,
    /// `ω(t₀)`, body axes, rad/s.
    pub omega0_b: Vector3<f64>,
    /// `T`, s.
    pub period_s: f64,
    /// Monodromy matrix in `(θ, Δω)`.
    pub monodromy: Matrix6<f64>,
    /// Multipliers by decreasing modulus.
    pub multipliers: [Complex<f64>; 6],
    /// `ρ`, the largest modulus.
    pub rho: f64,
    /// `σ = −ln ρ / T`, s⁻¹.
    pub sigma_per_s: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Boundary mismatch at the solution: attitude angle between `Q(t₀)` and `Q(t₀+T)`, rad.
    pub residual_theta_rad: f64,
    /// ... and `|ω(t₀+T) − ω(t₀)|`, rad/s.
    pub residual_omega_rad_s: f64,
}

/// `Q∘(0, θ)` as a 4×3 matrix in `θ`.
fn q_times_pure(q: &UnitQuaternion<f64>) -> Matrix4x3<f64> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    // Rows (w, i, j, k) of q ⊗ (0, θ).
    Matrix4x3::new(-x, -y, -z, w, -z, y, z, w, -x, -y, x, w)
}

fn qvec(q: &UnitQuaternion<f64>) -> nalgebra::Vector4<f64> {
    nalgebra::Vector4::new(q.w, q.i, q.j, q.k)
}

/// Find the periodic solution from the guess `(q_guess, ω_guess)`.
///
/// # Errors
/// [`ShootingError::NotConverged`] or the integrator's failure.
pub fn shoot(
    fr: &FrozenRevolution,
    q_guess: &UnitQuaternion<f64>,
    omega_guess_b: &Vector3<f64>,
    cfg: &ShootingConfig,
) -> Result<PeriodicOrbit, ShootingError> {
    let t = fr.period_s;
    let (mut q0, mut w0) = (*q_guess, *omega_guess_b);
    let (mut th_n, mut dw_n) = (f64::INFINITY, f64::INFINITY);
    for it in 0..cfg.max_iterations {
        let (q_t, w_t, phi) = propagate_variational(fr, &q0, &w0, t)?;
        let mut qt4 = qvec(&q_t);
        if qt4.dot(&qvec(&q0)) < 0.0 {
            qt4 = -qt4;
        }
        let q_t = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
            qt4[0], qt4[1], qt4[2], qt4[3],
        ));
        let mut a = SMatrix::<f64, 7, 6>::zeros();
        let lt = q_times_pure(&q_t);
        let l0 = q_times_pure(&q0);
        // Rows 0..4: Q_T∘θ_T − Q_0∘θ_0, with θ_T = Φ[0..3, :] z and θ_0 = [I 0] z.
        let top = lt * phi.fixed_view::<3, 6>(0, 0);
        a.fixed_view_mut::<4, 6>(0, 0).copy_from(&top);
        let mut l0_block = a.fixed_view_mut::<4, 3>(0, 0);
        l0_block -= l0;
        // Rows 4..7: Δω_T − Δω_0.
        let mut bottom = phi.fixed_view::<3, 6>(3, 0).into_owned();
        for k in 0..3 {
            bottom[(k, 3 + k)] -= 1.0;
        }
        a.fixed_view_mut::<3, 6>(4, 0).copy_from(&bottom);
        let mut b = SVector::<f64, 7>::zeros();
        b.fixed_rows_mut::<4>(0)
            .copy_from(&((qvec(&q0) - qt4) * 2.0));
        b.fixed_rows_mut::<3>(4).copy_from(&(w0 - w_t));
        // Scale the rate rows so that both blocks weigh alike (Δω ~ 1e-4 θ).
        let wscale = 1e4;
        for r in 4..7 {
            for c in 0..6 {
                a[(r, c)] *= wscale;
            }
            b[r] *= wscale;
        }
        let svd = a.svd(true, true);
        let smax = svd.singular_values.max();
        let z = svd
            .solve(&b, 1e-12 * smax)
            .map_err(|_| ShootingError::NotConverged {
                iterations: it,
                theta_rad: th_n,
                omega_rad_s: dw_n,
            })?;
        let th = Vector3::new(z[0], z[1], z[2]);
        let dw = Vector3::new(z[3], z[4], z[5]);
        th_n = th.norm();
        dw_n = dw.norm();
        let q_new = q0.into_inner() + q0.into_inner() * nalgebra::Quaternion::from_imag(th) * 0.5;
        q0 = UnitQuaternion::new_normalize(q_new);
        w0 += dw;
        if !(th_n.is_finite() && dw_n.is_finite()) {
            break;
        }
        if th_n < cfg.tol_theta_rad && dw_n < cfg.tol_omega_rad_s {
            let (q_t, w_t, phi) = propagate_variational(fr, &q0, &w0, t)?;
            let mults = multipliers(&phi);
            let rho = mults.iter().map(|c| c.norm()).fold(0.0, f64::max);
            return Ok(PeriodicOrbit {
                q0_gb: q0,
                omega0_b: w0,
                period_s: t,
                monodromy: phi,
                multipliers: mults,
                rho,
                sigma_per_s: stability_degree(&mults, t),
                iterations: it + 1,
                residual_theta_rad: q0.angle_to(&q_t),
                residual_omega_rad_s: (w_t - w0).norm(),
            });
        }
    }
    Err(ShootingError::NotConverged {
        iterations: cfg.max_iterations,
        theta_rad: th_n,
        omega_rad_s: dw_n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Quaternion;

    #[test]
    fn q_times_pure_is_the_hamilton_product() {
        let q = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.9);
        let th = Vector3::new(0.2, -0.1, 0.4);
        let p = q.into_inner() * Quaternion::from_imag(th);
        let m = q_times_pure(&q) * th;
        // Tolerance: rounding.
        assert!((m - nalgebra::Vector4::new(p.w, p.i, p.j, p.k)).norm() < 1e-15);
    }
}
