//! Seed A torques (DIGEST Part E items 1–2): the projected area (1)/(A-u1) equals the box model's
//! `|b₁₁| + l_x/l_y |b₂₁| + l_x/l_z |b₃₁|` with the X–Y′–X″ matrix (A-u0b), and the printed component forms
//! [A-u2], [A-u3] equal the simulator's vector forms, over a grid of attitudes.

use adcs_core::math::angles_seed_a::SeedAAngles;
use adcs_sim::torques::aero_box::{BoxAero, projected_area_ratio, seed_a_components};
use adcs_sim::torques::gravity_gradient;
use nalgebra::{Matrix3, Vector3};

fn grid() -> Vec<SeedAAngles<f64>> {
    let mut v = Vec::new();
    for i in 0..7 {
        for k in 0..9 {
            for m in 0..9 {
                v.push(SeedAAngles {
                    psi: -3.0 + 0.71 * m as f64,
                    alpha_n: 0.05 + 0.5 * i as f64,
                    phi: -3.1 + 0.73 * k as f64,
                });
            }
        }
    }
    v
}

#[test]
fn projected_area_equals_matrix_form_and_box_model() {
    // 6U-like: l_x = 0.3, l_y = 0.1, l_z = 0.2 (l_x > l_z > l_y as in eq. (1)).
    let boxm = BoxAero::new(0.3, 0.1, 0.2, 2.2, Vector3::zeros()).unwrap();
    for a in grid() {
        let b = a.b_matrix();
        let s1 = projected_area_ratio(a.alpha_n, a.phi, 3.0, 1.5);
        let s2 = b.m11.abs() + 3.0 * b.m21.abs() + 1.5 * b.m31.abs();
        let s3 = boxm.area_ratio(&Vector3::new(b.m11, b.m21, b.m31));
        // Tolerance: rounding of sin/cos products (1e-14 absolute on O(5) values).
        assert!((s1 - s2).abs() < 1e-14 && (s1 - s3).abs() < 1e-14, "{a:?}");
    }
}

#[test]
fn component_forms_equal_vector_forms() {
    let jd = Vector3::new(0.01, 0.035, 0.03);
    let j = Matrix3::from_diagonal(&jd);
    let r: f64 = 6.778e6;
    let mu = 3.986_004_418e14;
    let rd = Vector3::new(-0.02, 0.002, 0.003);
    let boxm = BoxAero::square(0.01, 3.0, 2.2, rd).unwrap();
    let (rho, v) = (2e-12, 7.67e3);
    let q = 0.5 * rho * v * v;
    for a in grid() {
        let b = a.b_matrix();
        // Gravity: radial direction = column 3 of b.
        let gg_c = gravity_gradient::seed_a_components(3.0 * mu / r.powi(3), &jd, &b);
        let gg_v = gravity_gradient::torque_b(mu, &(b * Vector3::new(0.0, 0.0, r)), &j);
        let s_gg = 3.0 * mu / r.powi(3) * 0.025; // torque scale 3ω²ΔJ
        assert!((gg_c - gg_v).norm() < 1e-13 * s_gg, "GG {a:?}");
        // Aerodynamics: velocity direction = column 1 of b.
        let stilde = projected_area_ratio(a.alpha_n, a.phi, 3.0, 3.0);
        let ma_c = seed_a_components(2.2 * q * 0.01 * stilde, &rd, &b);
        let ma_v = boxm.torque_b(rho, &(b * Vector3::new(v, 0.0, 0.0)));
        let s_a = 2.2 * q * 0.01 * 5.0 * 0.021;
        assert!((ma_c - ma_v).norm() < 1e-13 * s_a, "aero {a:?}");
    }
}
