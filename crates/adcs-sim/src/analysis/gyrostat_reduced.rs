//! Seed B's simplified gyrostat (DIGEST B.4): the symmetric gyrostat (`μ = 0`) on a circular orbit fixed in
//! inertial space under the gravity-gradient torque only, eqs. (3); its `γ`-free subsystem (4) in
//! `Ω₂ = ω₂cosγ − ω₃sinγ`, `Ω₃ = ω₂sinγ + ω₃cosγ` (B-u7), `δ`, `β`; the fast-gyrostat approximations
//! (B-u9)–(B-u11); the non-resonance factor `sin(πH/2ω₀)`; and the periodic solution of (4) of period
//! `π/ω₀` near `β = 0` found by Newton's method on the period map.
//!
//! `H` is the DIGEST's corrected `H = λ(h + ω₁)` ([`big_h`]); the printed `H = λh + ω₁` ([`big_h_printed`])
//! is kept so that the tests can show that (3) and (4) disagree with it when `ω₁ ≠ 0`.
//!
//! Angles as in DIGEST B.1: `CZ₁Z₂Z₃` is taken into the body frame by `δ + π/2` about `Z₂`, `β` about the
//! new `Z₃`, `γ` about the new `Z₁ = Ox₁` (matrix `a` of (B-u3)); `u = ω₀ t` is the argument of latitude,
//! and `η = a₁ᵢ sin u + a₃ᵢ cos u` the unit radius vector in body axes. Time in s, angles in rad.
//!
//! The integrator is the simulator's DOP853 ([`crate::orbit::integrator::Dop853`]): its 8th order at tight
//! tolerance makes the (3)-versus-(4) comparison sensitive to 1e-12.

use crate::orbit::integrator::{Dop853, IntegrationError};
use core::f64::consts::PI;
use nalgebra::{Matrix4, SVector, Vector4};

/// Parameters of eqs. (3): `λ = I₁/I₃`, `h` (gyrostatic moment / I₁, s⁻¹), orbital rate `ω₀` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedParams {
    /// `λ = I₁/I₃`.
    pub lambda: f64,
    /// `h = I₁h / I₁`, s⁻¹.
    pub h_per_s: f64,
    /// Orbital rate `ω₀`, rad/s.
    pub omega0_rad_s: f64,
}

impl ReducedParams {
    /// Seed B (DIGEST B.3): `λ = 0.25`, `h = 100/2600 s⁻¹`, `ω₀` of the 5752.7 s Keplerian orbit.
    pub fn seed_b() -> Self {
        Self {
            lambda: 0.25,
            h_per_s: 100.0 / 2600.0,
            omega0_rad_s: core::f64::consts::TAU / 5752.7,
        }
    }
}

/// The corrected `H = λ(h + ω₁)` (DIGEST B.4 fix), s⁻¹.
pub fn big_h(p: &ReducedParams, omega1_rad_s: f64) -> f64 {
    p.lambda * (p.h_per_s + omega1_rad_s)
}

/// The printed `H = λh + ω₁` (B-u8), s⁻¹: wrong unless `ω₁ = 0`.
pub fn big_h_printed(p: &ReducedParams, omega1_rad_s: f64) -> f64 {
    p.lambda * p.h_per_s + omega1_rad_s
}

/// The non-resonance factor `sin(πH/2ω₀)` of DIGEST B.4 (the periodic solution needs it away from 0).
pub fn non_resonance(big_h_per_s: f64, omega0_rad_s: f64) -> f64 {
    (PI * big_h_per_s / (2.0 * omega0_rad_s)).sin()
}

/// Right-hand side of (3); state `[ω₁, ω₂, ω₃, γ, δ, β]`, time `t` (s) with `u = ω₀ t`.
pub fn eq3_rhs(p: &ReducedParams, t_s: f64, x: &SVector<f64, 6>) -> SVector<f64, 6> {
    let (w1, w2, w3, g, d, b) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    let (lam, h, w0) = (p.lambda, p.h_per_s, p.omega0_rad_s);
    let u = w0 * t_s;
    let (sg, cg) = g.sin_cos();
    let (sd, cd) = d.sin_cos();
    let (sb, cb) = b.sin_cos();
    // Rows 1 and 3 of (B-u3).
    let a1 = [-sd * cb, cd * sg + sd * sb * cg, cd * cg - sd * sb * sg];
    let a3 = [-cd * cb, -sd * sg + cd * sb * cg, -sd * cg - cd * sb * sg];
    let (su, cu) = u.sin_cos();
    let eta = [
        a1[0] * su + a3[0] * cu,
        a1[1] * su + a3[1] * cu,
        a1[2] * su + a3[2] * cu,
    ];
    let k = 3.0 * w0 * w0;
    let big_o2 = w2 * cg - w3 * sg;
    SVector::<f64, 6>::from([
        0.0,
        (1.0 - lam) * (w1 * w3 - k * eta[0] * eta[2]) - lam * h * w3,
        -(1.0 - lam) * (w1 * w2 - k * eta[0] * eta[1]) + lam * h * w2,
        w1 - b.tan() * big_o2,
        big_o2 / cb,
        w2 * sg + w3 * cg,
    ])
}

/// Right-hand side of (4); state `[Ω₂, Ω₃, δ, β]`, `H` in s⁻¹.
pub fn eq4_rhs(
    lambda: f64,
    omega0_rad_s: f64,
    big_h_per_s: f64,
    t_s: f64,
    x: &Vector4<f64>,
) -> Vector4<f64> {
    let (o2, o3, d, b) = (x[0], x[1], x[2], x[3]);
    let k = 3.0 * omega0_rad_s * omega0_rad_s * (1.0 - lambda);
    let (s, c) = (d - omega0_rad_s * t_s).sin_cos();
    let (sb, cb) = b.sin_cos();
    let g = big_h_per_s - o2 * sb / cb;
    Vector4::new(
        -g * o3 - k * s * c * cb,
        g * o2 - k * c * c * sb * cb,
        o2 / cb,
        o3,
    )
}

/// (B-u7): the state of (4) from the state of (3).
pub fn reduced_from_full(x: &SVector<f64, 6>) -> Vector4<f64> {
    let (sg, cg) = x[3].sin_cos();
    Vector4::new(x[1] * cg - x[2] * sg, x[1] * sg + x[2] * cg, x[4], x[5])
}

/// (B-u9): the fast-gyrostat rates `(Ω₂, Ω₃)` at `(δ, β)` and `u`, for `|H| ≫ ω₀`.
pub fn fast_gyrostat_rates(
    lambda: f64,
    omega0_rad_s: f64,
    big_h_per_s: f64,
    u_rad: f64,
    delta_rad: f64,
    beta_rad: f64,
) -> (f64, f64) {
    let k = 3.0 * omega0_rad_s * omega0_rad_s * (1.0 - lambda) / big_h_per_s;
    let (s, c) = (delta_rad - u_rad).sin_cos();
    let (sb, cb) = beta_rad.sin_cos();
    (k * c * c * sb * cb, -k * s * c * cb)
}

/// (B-u11): the `u`-averaged drift `δ̇ = 3ω₀²(1−λ) sinβ / (2H)` (and `β̇ = 0`), rad/s.
pub fn averaged_delta_rate(lambda: f64, omega0_rad_s: f64, big_h_per_s: f64, beta_rad: f64) -> f64 {
    3.0 * omega0_rad_s * omega0_rad_s * (1.0 - lambda) * beta_rad.sin() / (2.0 * big_h_per_s)
}

/// Tight DOP853 settings for the small systems of this file.
fn tight() -> Dop853 {
    Dop853 {
        rtol: 1e-13,
        atol: 1e-16,
        ..Dop853::default()
    }
}

/// Integrate (3) from `t0` to `t1`.
///
/// # Errors
/// The integrator's failure.
pub fn integrate_eq3(
    p: &ReducedParams,
    x0: &SVector<f64, 6>,
    t0_s: f64,
    t1_s: f64,
) -> Result<SVector<f64, 6>, IntegrationError> {
    let mut f = |t: f64, x: &SVector<f64, 6>| eq3_rhs(p, t, x);
    tight().integrate(&mut f, t0_s, x0, t1_s, None).map(|r| r.0)
}

/// Integrate (4) from `t0` to `t1`.
///
/// # Errors
/// The integrator's failure.
pub fn integrate_eq4(
    lambda: f64,
    omega0_rad_s: f64,
    big_h_per_s: f64,
    x0: &Vector4<f64>,
    t0_s: f64,
    t1_s: f64,
) -> Result<Vector4<f64>, IntegrationError> {
    let mut f = |t: f64, x: &Vector4<f64>| eq4_rhs(lambda, omega0_rad_s, big_h_per_s, t, x);
    tight().integrate(&mut f, t0_s, x0, t1_s, None).map(|r| r.0)
}

/// A periodic solution of (4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedPeriodic {
    /// Initial state `[Ω₂, Ω₃, δ, β]` at `t = 0`.
    pub x0: Vector4<f64>,
    /// Period, s (`π/ω₀`).
    pub period_s: f64,
    /// `|x(T) − x(0)|` at the solution.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

/// Why the periodic solution of (4) was not found.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ReducedError {
    /// The integrator failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// Newton's method did not reach the tolerance.
    #[error(
        "periodic solution of (4) not converged after {iterations} iterations (residual {residual:e})"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last `|x(T) − x(0)|`.
        residual: f64,
    },
}

/// The periodic solution of (4) with period `π/ω₀` near `δ = δ₀, β = 0`, started from the fast-gyrostat
/// guess (B-u9) at `β = 0`. Newton's method on `x(T) − x(0) = 0` with the Jacobian of the period map by
/// central differences; the map has a multiplier 1 along the family (a shift of `δ` is a shift of time), so
/// the step is the SVD least-squares solution with singular values below 1e-9 of the largest dropped.
/// Stops when `|x(T) − x(0)| < 1e-13` (rad, rad/s mixed; the rates are ~1e-6 rad/s), at most 20 iterations.
///
/// # Errors
/// [`ReducedError::NotConverged`] or the integrator's failure.
pub fn periodic_eq4(
    lambda: f64,
    omega0_rad_s: f64,
    big_h_per_s: f64,
    delta0_rad: f64,
) -> Result<ReducedPeriodic, ReducedError> {
    let period = PI / omega0_rad_s;
    let (o2, o3) = fast_gyrostat_rates(lambda, omega0_rad_s, big_h_per_s, 0.0, delta0_rad, 0.0);
    let mut x = Vector4::new(o2, o3, delta0_rad, 0.0);
    let map = |x: &Vector4<f64>| integrate_eq4(lambda, omega0_rad_s, big_h_per_s, x, 0.0, period);
    let scale = Vector4::new(1e-9, 1e-9, 1e-6, 1e-6);
    let mut residual = f64::INFINITY;
    for it in 0..20 {
        let fx = map(&x)? - x;
        residual = fx.norm();
        if residual < 1e-13 {
            return Ok(ReducedPeriodic {
                x0: x,
                period_s: period,
                residual,
                iterations: it,
            });
        }
        let mut jac = Matrix4::zeros();
        for j in 0..4 {
            let mut dx = Vector4::zeros();
            dx[j] = scale[j];
            let fp = map(&(x + dx))? - (x + dx);
            let fm = map(&(x - dx))? - (x - dx);
            jac.set_column(j, &((fp - fm) / (2.0 * scale[j])));
        }
        let svd = jac.svd(true, true);
        let smax = svd.singular_values.max();
        let step = svd
            .solve(&(-fx), 1e-9 * smax)
            .map_err(|_| ReducedError::NotConverged {
                iterations: it,
                residual,
            })?;
        x += step;
    }
    Err(ReducedError::NotConverged {
        iterations: 20,
        residual,
    })
}

/// Extremes of a periodic solution of (4) sampled at `n` points over its period:
/// `(max|Ω₂|, max|Ω₃|, (max β − min β)/2, (max δ − min δ)/2)`.
///
/// # Errors
/// The integrator's failure.
pub fn amplitudes_eq4(
    lambda: f64,
    omega0_rad_s: f64,
    big_h_per_s: f64,
    sol: &ReducedPeriodic,
    n: usize,
) -> Result<[f64; 4], IntegrationError> {
    let mut x = sol.x0;
    let (mut o2, mut o3) = (0.0f64, 0.0f64);
    let (mut bmin, mut bmax, mut dmin, mut dmax) = (x[3], x[3], x[2], x[2]);
    let dt = sol.period_s / n as f64;
    for k in 0..n {
        x = integrate_eq4(
            lambda,
            omega0_rad_s,
            big_h_per_s,
            &x,
            k as f64 * dt,
            (k + 1) as f64 * dt,
        )?;
        o2 = o2.max(x[0].abs());
        o3 = o3.max(x[1].abs());
        bmin = bmin.min(x[3]);
        bmax = bmax.max(x[3]);
        dmin = dmin.min(x[2]);
        dmax = dmax.max(x[2]);
    }
    Ok([o2, o3, 0.5 * (bmax - bmin), 0.5 * (dmax - dmin)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_b_ratio_and_non_resonance() {
        // DIGEST B.4: H/ω₀ ≈ 8.80 and sin(πH/2ω₀) ≈ 0.95 for the seed B parameters (ω₁ = 0).
        let p = ReducedParams::seed_b();
        let hh = big_h(&p, 0.0);
        // Tolerance: the digest rounds to two decimals.
        assert!(
            (hh / p.omega0_rad_s - 8.80).abs() < 0.005,
            "{}",
            hh / p.omega0_rad_s
        );
        assert!((non_resonance(hh, p.omega0_rad_s) - 0.95).abs() < 0.005);
    }

    #[test]
    fn printed_and_corrected_h_agree_only_at_zero_omega1() {
        let p = ReducedParams::seed_b();
        assert_eq!(big_h(&p, 0.0), big_h_printed(&p, 0.0));
        // ω₁ = 0.004 s⁻¹: λ(h+ω₁) − (λh + ω₁) = (λ − 1) ω₁ = −0.003.
        assert!((big_h(&p, 0.004) - big_h_printed(&p, 0.004) + 0.003).abs() < 1e-15);
    }
}
