//! The variational equations of (2′) along a solution and the 6×6 monodromy matrix in the coordinates of
//! DIGEST B.7: `θ`, the infinitesimal rotation in body axes with `ΔQ = ½ Q∘θ` (B-u13), and `Δω`.
//!
//! `θ̇ = Δω − ω × θ` (B-u14), and `Δω̇ = (∂ω̇/∂θ) θ + (∂ω̇/∂ω) Δω`, where a rotation `θ` changes every body
//! vector `x` (radius, velocity, field, Sun, orbit normal) by `x × θ` (B-u15), i.e. the attitude by
//! `Q → Q∘exp(θ/2)`. The two 3×3 Jacobians of `ω̇` are taken by central differences of the full right-hand
//! side of [`FrozenRevolution::omega_dot`] (law, allocation (5)/(6) and torques included) with steps
//! `1e-5` rad and `1e-8` rad/s: the truncation error is `O(ε²)` of a map whose curvature scale is ≥ 0.1 rad
//! (relative error ≲ 1e-8), the rounding error ~1e-16 |ω̇|/ε (≲ 1e-10 relative). The unit test compares
//! the resulting monodromy with central differences of the flow map itself.
//!
//! The 6 copies of the variational system are integrated together with (2′) by the simulator's DOP853
//! ([`crate::orbit::integrator::Dop853`]), the adaptive 8th-order method it uses for orbits; its error
//! control then covers the 6×6 matrix as well. The rate and the `Δω` rows are scaled by
//! [`RATE_SCALE`] so that all 43 components are of order one for the error norm.
//!
//! Multipliers: the eigenvalues of the monodromy matrix; `ρ` the largest modulus, and the degree of
//! stability `σ = −ln ρ / T` (B-u17), > 0 for an asymptotically stable periodic solution.

use super::frozen_system::FrozenRevolution;
use crate::orbit::integrator::{Dop853, IntegrationError};
use nalgebra::{Complex, Matrix3, Matrix6, Quaternion, SVector, UnitQuaternion, Vector3};

/// Rates are integrated in units of this, rad/s.
pub const RATE_SCALE: f64 = 1e-4;
/// Attitude step of the Jacobian, rad.
pub const FD_THETA_RAD: f64 = 1e-5;
/// Rate step of the Jacobian, rad/s.
pub const FD_OMEGA_RAD_S: f64 = 1e-8;

/// The integrator settings for (2′) and its variational system.
pub fn integrator() -> Dop853 {
    Dop853 {
        rtol: 1e-11,
        atol: 1e-11,
        ..Dop853::default()
    }
}

type Y43 = SVector<f64, 43>;

/// End of a variational integration: attitude, rate and the 6×6 matrix in `(θ, Δω)`.
pub type VariationalEnd = (UnitQuaternion<f64>, Vector3<f64>, Matrix6<f64>);
type Y7 = SVector<f64, 7>;

fn pack7(q: &UnitQuaternion<f64>, w: &Vector3<f64>) -> Y7 {
    Y7::from([
        q.w,
        q.i,
        q.j,
        q.k,
        w.x / RATE_SCALE,
        w.y / RATE_SCALE,
        w.z / RATE_SCALE,
    ])
}

fn unpack7(y: &[f64]) -> (Quaternion<f64>, Vector3<f64>) {
    (
        Quaternion::new(y[0], y[1], y[2], y[3]),
        Vector3::new(y[4], y[5], y[6]) * RATE_SCALE,
    )
}

fn qdot(q: &Quaternion<f64>, w: &Vector3<f64>) -> Quaternion<f64> {
    q * Quaternion::from_imag(*w) * 0.5
}

/// `(∂ω̇/∂θ, ∂ω̇/∂ω)` at `(q, ω)`, `τ` s after the node.
pub fn jacobians(
    fr: &FrozenRevolution,
    tau_s: f64,
    q: &UnitQuaternion<f64>,
    w: &Vector3<f64>,
) -> (Matrix3<f64>, Matrix3<f64>) {
    let env = fr.env(tau_s);
    let mut dth = Matrix3::zeros();
    let mut dw = Matrix3::zeros();
    for j in 0..3 {
        let mut e = Vector3::zeros();
        e[j] = FD_THETA_RAD;
        let qp = q * UnitQuaternion::from_scaled_axis(e);
        let qm = q * UnitQuaternion::from_scaled_axis(-e);
        dth.set_column(
            j,
            &((fr.omega_dot(&env, &qp, w) - fr.omega_dot(&env, &qm, w)) / (2.0 * FD_THETA_RAD)),
        );
        let mut e = Vector3::zeros();
        e[j] = FD_OMEGA_RAD_S;
        dw.set_column(
            j,
            &((fr.omega_dot(&env, q, &(w + e)) - fr.omega_dot(&env, q, &(w - e)))
                / (2.0 * FD_OMEGA_RAD_S)),
        );
    }
    (dth, dw)
}

/// Integrate (2′) alone from `τ₀` to `τ₁`.
///
/// # Errors
/// The integrator's failure.
pub fn propagate(
    fr: &FrozenRevolution,
    q: &UnitQuaternion<f64>,
    w: &Vector3<f64>,
    tau0_s: f64,
    tau1_s: f64,
) -> Result<(UnitQuaternion<f64>, Vector3<f64>), IntegrationError> {
    let mut f = |t: f64, y: &Y7| {
        let (qr, w) = unpack7(y.as_slice());
        let qn = UnitQuaternion::new_normalize(qr);
        let wd = fr.omega_dot(&fr.env(t), &qn, &w) / RATE_SCALE;
        let qd = qdot(&qr, &w);
        Y7::from([qd.w, qd.i, qd.j, qd.k, wd.x, wd.y, wd.z])
    };
    let (y, _) = integrator().integrate(&mut f, tau0_s, &pack7(q, w), tau1_s, None)?;
    let (qr, w) = unpack7(y.as_slice());
    Ok((UnitQuaternion::new_normalize(qr), w))
}

/// Integrate (2′) with the 6 copies of its variational system from `τ = 0` to `τ₁`: the end state and the
/// 6×6 matrix `∂(θ, Δω)(τ₁)/∂(θ, Δω)(0)`.
///
/// # Errors
/// The integrator's failure.
pub fn propagate_variational(
    fr: &FrozenRevolution,
    q: &UnitQuaternion<f64>,
    w: &Vector3<f64>,
    tau1_s: f64,
) -> Result<VariationalEnd, IntegrationError> {
    // Scaled coordinates: z = S (θ, Δω) with S = diag(1, 1, 1, 1/W, 1/W, 1/W).
    let mut y0 = Y43::zeros();
    y0.fixed_rows_mut::<7>(0).copy_from(&pack7(q, w));
    for j in 0..6 {
        y0[7 + 6 * j + j] = 1.0;
    }
    let mut f = |t: f64, y: &Y43| {
        let (qr, w) = unpack7(&y.as_slice()[..7]);
        let qn = UnitQuaternion::new_normalize(qr);
        let wd = fr.omega_dot(&fr.env(t), &qn, &w);
        let (dth, dw) = jacobians(fr, t, &qn, &w);
        // A in scaled coordinates.
        let mut a = Matrix6::zeros();
        a.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(-w.cross_matrix()));
        a.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(Matrix3::identity() * RATE_SCALE));
        a.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(dth / RATE_SCALE));
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&dw);
        let phi = Matrix6::from_column_slice(&y.as_slice()[7..]);
        let dphi = a * phi;
        let qd = qdot(&qr, &w);
        let mut out = Y43::zeros();
        out[0] = qd.w;
        out[1] = qd.i;
        out[2] = qd.j;
        out[3] = qd.k;
        for k in 0..3 {
            out[4 + k] = wd[k] / RATE_SCALE;
        }
        out.as_mut_slice()[7..].copy_from_slice(dphi.as_slice());
        out
    };
    let (y, _) = integrator().integrate(&mut f, 0.0, &y0, tau1_s, None)?;
    let (qr, w) = unpack7(&y.as_slice()[..7]);
    let phi_s = Matrix6::from_column_slice(&y.as_slice()[7..]);
    // Back to (θ, Δω): Φ = S⁻¹ Φ_s S.
    let mut s = Matrix6::identity();
    let mut s_inv = Matrix6::identity();
    for k in 3..6 {
        s[(k, k)] = 1.0 / RATE_SCALE;
        s_inv[(k, k)] = RATE_SCALE;
    }
    Ok((UnitQuaternion::new_normalize(qr), w, s_inv * phi_s * s))
}

/// The monodromy matrix by central differences of the flow map over `[0, T]` (steps `eps_theta_rad` in
/// `θ`, `eps_omega_rad_s` in `Δω`): the independent check of [`propagate_variational`].
///
/// # Errors
/// The integrator's failure.
pub fn monodromy_by_differences(
    fr: &FrozenRevolution,
    q: &UnitQuaternion<f64>,
    w: &Vector3<f64>,
    eps_theta_rad: f64,
    eps_omega_rad_s: f64,
) -> Result<Matrix6<f64>, IntegrationError> {
    let t = fr.period_s;
    let (q_ref, w_ref) = propagate(fr, q, w, 0.0, t)?;
    let mut m = Matrix6::zeros();
    for j in 0..6 {
        let eps = if j < 3 {
            eps_theta_rad
        } else {
            eps_omega_rad_s
        };
        let mut cols = [SVector::<f64, 6>::zeros(); 2];
        for (c, sgn) in cols.iter_mut().zip([1.0, -1.0]) {
            let (mut qp, mut wp) = (*q, *w);
            if j < 3 {
                let mut e = Vector3::zeros();
                e[j] = sgn * eps;
                qp = q * UnitQuaternion::from_scaled_axis(e);
            } else {
                wp[j - 3] += sgn * eps;
            }
            let (qe, we) = propagate(fr, &qp, &wp, 0.0, t)?;
            let th = (q_ref.inverse() * qe).scaled_axis();
            let dw = we - w_ref;
            *c = SVector::<f64, 6>::from([th.x, th.y, th.z, dw.x, dw.y, dw.z]);
        }
        m.set_column(j, &((cols[0] - cols[1]) / (2.0 * eps)));
    }
    Ok(m)
}

/// Multipliers (eigenvalues of the monodromy matrix), sorted by decreasing modulus.
pub fn multipliers(m: &Matrix6<f64>) -> [Complex<f64>; 6] {
    let ev = m.complex_eigenvalues();
    let mut out = [Complex::new(0.0, 0.0); 6];
    for (o, e) in out.iter_mut().zip(ev.iter()) {
        *o = *e;
    }
    out.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    out
}

/// `σ = −ln ρ / T` (B-u17), s⁻¹, with `ρ` the largest multiplier modulus.
pub fn stability_degree(mults: &[Complex<f64>; 6], period_s: f64) -> f64 {
    let rho = mults.iter().map(|c| c.norm()).fold(0.0, f64::max);
    -rho.ln() / period_s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigma_of_a_known_monodromy() {
        // Multipliers 0.5 ± 0.5i (|m| = 0.7071), 0.2, 0.1, 0.05, −0.9: ρ = 0.9, σ = −ln 0.9 / T.
        let mut m = Matrix6::zeros();
        m[(0, 0)] = 0.5;
        m[(0, 1)] = -0.5;
        m[(1, 0)] = 0.5;
        m[(1, 1)] = 0.5;
        m[(2, 2)] = 0.2;
        m[(3, 3)] = 0.1;
        m[(4, 4)] = 0.05;
        m[(5, 5)] = -0.9;
        let mu = multipliers(&m);
        assert!((mu[0].norm() - 0.9).abs() < 1e-12 && (mu[1].norm() - 0.5f64.sqrt()).abs() < 1e-12);
        let t = 5752.0;
        assert!((stability_degree(&mu, t) + 0.9f64.ln() / t).abs() < 1e-18);
    }
}
