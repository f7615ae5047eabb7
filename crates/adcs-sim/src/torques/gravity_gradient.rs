//! Gravity-gradient torque of a rigid body in a central field: seed A [A-u2] (DIGEST A.4) in its vector
//! form `M_gr = 3μ/r³ · r̂ × (J r̂)`, which is also the gravity term of seed B eq. (2),
//! `ν x × I x` with `ν = 3μ_E/r⁵` and `x` the body components of the radius vector.
//!
//! [`seed_a_components`] is the printed component form in terms of seed A's `b_ij` (trajectory → body);
//! it is kept for the equality test (DIGEST Part E item 2). The simulator uses [`torque_b`].
//!
//! NOTE: only the `1/r³` point-mass gradient; the J2 contribution to the gradient torque is of relative
//! order `J2 (R_E/r)² ≈ 1e-3` and is neglected, as in both seeds.

use nalgebra::{Matrix3, Vector3};

/// Gravity-gradient torque (N·m, body axes) from the body-frame position `r_b_m` of the centre of mass
/// relative to the Earth's centre, the inertia tensor `inertia_b_kgm2` and `mu_m3_s2`.
/// Returns zero for `r = 0` or non-finite input.
///
/// ```
/// use adcs_sim::torques::gravity_gradient::torque_b;
/// use nalgebra::{Matrix3, Vector3};
/// let j = Matrix3::from_diagonal(&Vector3::new(0.01, 0.03, 0.02));
/// // Radius along a principal axis: no torque.
/// assert_eq!(torque_b(3.986e14, &Vector3::new(7.0e6, 0.0, 0.0), &j), Vector3::zeros());
/// ```
#[inline]
pub fn torque_b(
    mu_m3_s2: f64,
    r_b_m: &Vector3<f64>,
    inertia_b_kgm2: &Matrix3<f64>,
) -> Vector3<f64> {
    // 3μ/r⁵ · r × J r = 3μ/r³ · r̂ × J r̂.
    three_mu_over_r5(mu_m3_s2, r_b_m).map_or_else(Vector3::zeros, |k| {
        r_b_m.cross(&(inertia_b_kgm2 * r_b_m)) * k
    })
}

/// `3μ/r⁵`, or `None` for `r = 0` or a non-finite `r`.
#[inline(always)]
fn three_mu_over_r5(mu_m3_s2: f64, r_b_m: &Vector3<f64>) -> Option<f64> {
    let r2 = r_b_m.norm_squared();
    if r2 <= 0.0 || !r2.is_finite() {
        return None;
    }
    let r = r2.sqrt();
    Some(3.0 * mu_m3_s2 / (r2 * r2 * r))
}

/// [`torque_b`] for a diagonal inertia given by its diagonal `inertia_diag_kgm2` (principal axes): the
/// same operations without the products with the zero off-diagonal entries, so bit-identical to
/// [`torque_b`] on `Matrix3::from_diagonal(inertia_diag_kgm2)` whenever the diagonal products are non-zero.
///
/// ```
/// use adcs_sim::torques::gravity_gradient::{torque_b, torque_b_diag};
/// use nalgebra::{Matrix3, Vector3};
/// let (d, r) = (Vector3::new(0.01, 0.03, 0.02), Vector3::new(4.0e6, -3.0e6, 4.5e6));
/// assert_eq!(torque_b_diag(3.986e14, &r, &d), torque_b(3.986e14, &r, &Matrix3::from_diagonal(&d)));
/// ```
#[inline]
pub fn torque_b_diag(
    mu_m3_s2: f64,
    r_b_m: &Vector3<f64>,
    inertia_diag_kgm2: &Vector3<f64>,
) -> Vector3<f64> {
    three_mu_over_r5(mu_m3_s2, r_b_m).map_or_else(Vector3::zeros, |k| {
        r_b_m.cross(&inertia_diag_kgm2.component_mul(r_b_m)) * k
    })
}

/// Seed A [A-u2] as printed: principal moments `(J_x, J_y, J_z)`, seed A's matrix `b` (trajectory →
/// body, radial direction in column 3) and `3μ/r³`.
///
/// ```
/// use adcs_sim::torques::gravity_gradient::{seed_a_components, torque_b};
/// use adcs_core::math::angles_seed_a::SeedAAngles;
/// use nalgebra::{Matrix3, Vector3};
/// let jd = Vector3::new(0.01, 0.03, 0.02);
/// let b = SeedAAngles { psi: 0.3, alpha_n: 1.1, phi: -0.4 }.b_matrix();
/// let r = 6.8e6;
/// let k = 3.0 * 3.986e14 / (r * r * r);
/// let m = seed_a_components(k, &jd, &b);
/// let v = torque_b(3.986e14, &(b * Vector3::new(0.0, 0.0, r)), &Matrix3::from_diagonal(&jd));
/// assert!((m - v).norm() < 1e-12 * v.norm());
/// ```
pub fn seed_a_components(
    three_mu_over_r3: f64,
    inertia_diag_kgm2: &Vector3<f64>,
    b: &Matrix3<f64>,
) -> Vector3<f64> {
    let (jx, jy, jz) = (
        inertia_diag_kgm2.x,
        inertia_diag_kgm2.y,
        inertia_diag_kgm2.z,
    );
    let (b13, b23, b33) = (b.m13, b.m23, b.m33);
    Vector3::new(
        three_mu_over_r3 * (jz - jy) * b23 * b33,
        three_mu_over_r3 * (jx - jz) * b33 * b13,
        three_mu_over_r3 * (jy - jx) * b13 * b23,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagonal_form_is_bit_identical_to_the_matrix_form() {
        // Exact equality (no tolerance): the diagonal form only drops the exact-zero products.
        let d = Vector3::new(0.005, 0.025, 0.0251);
        let j = Matrix3::from_diagonal(&d);
        for r in [
            Vector3::new(6.1e6, -2.3e6, 1.7e6),
            Vector3::new(-3.3e5, 4.4e6, -5.2e6),
        ] {
            assert_eq!(torque_b_diag(3.986e14, &r, &d), torque_b(3.986e14, &r, &j));
        }
        assert_eq!(
            torque_b_diag(3.986e14, &Vector3::zeros(), &d),
            Vector3::zeros()
        );
    }

    #[test]
    fn vector_form_matches_component_form_for_literal_attitude() {
        // b from a 0.4 rad rotation about body x of the trajectory frame: radial column (0, sin, cos).
        let (s, c) = 0.4_f64.sin_cos();
        let b = Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c);
        let jd = Vector3::new(2.0, 3.0, 5.0);
        let r: f64 = 7.0e6;
        let mu = 3.986_004_418e14;
        let m = seed_a_components(3.0 * mu / r.powi(3), &jd, &b);
        let v = torque_b(
            mu,
            &(b * Vector3::new(0.0, 0.0, r)),
            &Matrix3::from_diagonal(&jd),
        );
        // Pure roll: only M_x = 3μ/r³ (J_z − J_y) sin cos is non-zero. Tolerance: rounding (1e-14 rel).
        let expect = 3.0 * mu / r.powi(3) * (5.0 - 3.0) * s * c;
        assert!((m.x - expect).abs() < 1e-14 * expect.abs());
        assert!((v - m).norm() < 1e-14 * expect.abs());
        assert_eq!((m.y, m.z), (0.0, 0.0));
    }

    #[test]
    fn degenerate_radius_gives_zero() {
        let j = Matrix3::identity();
        assert_eq!(torque_b(1.0, &Vector3::zeros(), &j), Vector3::zeros());
        assert_eq!(
            torque_b(1.0, &Vector3::new(f64::NAN, 0.0, 0.0), &j),
            Vector3::zeros()
        );
    }

    #[test]
    fn scales_as_inverse_cube() {
        let j = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
        let d = Vector3::new(1.0, 2.0, -0.5).normalize();
        let a = torque_b(1.0, &(d * 2.0), &j);
        let b = torque_b(1.0, &(d * 4.0), &j);
        // Doubling r divides the torque by 8 (rounding tolerance).
        assert!((a - b * 8.0).norm() < 1e-15 * a.norm().max(1.0));
        assert!(a.norm() > 0.0);
    }
}
