//! Seed B's gyrostat (DIGEST B.2, eq. (2)): the simulator's vector-form dynamics, with the gravity-gradient,
//! cylinder-with-panels aerodynamic (B-u4)/(B-u5) and `L × B` models, equals the paper's printed component
//! form in `λ, μ, ν, p, h, l_i` for seed B's parameters (DIGEST B.3); and the kinematic rows with `ω_E`.

use adcs_sim::dynamics::kinematics::qdot_rotating_frame;
use adcs_sim::dynamics::{
    EARTH_MU_M3_S2, EARTH_RATE_RAD_S, FnEnvironment, Inputs, Loads, Spacecraft, State, derivative,
};
use adcs_sim::torques::aero_cylinder::CylinderPanels;
use adcs_sim::torques::{gravity_gradient, magnetic};
use core::f64::consts::PI;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

#[test]
fn vector_form_equals_printed_component_form() {
    // DIGEST B.3: λ = 0.25, μ = 0.1, I₁ = 2600, I₁h = 100, R = 1.3, L_c = 5, S_b = 33, z_b = −1, z_c = 0.3.
    let (lam, mu, i1, i1h) = (0.25, 0.1, 2600.0, 100.0);
    let i3 = i1 / lam;
    let i2 = i3 + mu * i1;
    let h = i1h / i1;
    let geom = CylinderPanels::seed_b();
    let j = Matrix3::from_diagonal(&Vector3::new(i1, i2, i3));
    let sc = Spacecraft::<0>::new(j, Vector3::new(i1h, 0.0, 0.0), [], false).unwrap();

    for (seed, q_ib) in [
        (0, UnitQuaternion::from_euler_angles(0.3, -0.8, 2.0)),
        (1, UnitQuaternion::from_euler_angles(-1.2, 0.4, -0.3)),
    ] {
        let r_i = Vector3::new(4.1e6, -3.3e6, 4.6e6);
        let v_rel_i = Vector3::new(-2.0e3, 5.5e3, 4.5e3); // relative to the co-rotating atmosphere
        let b_i = Vector3::new(1.8e-5, -2.2e-5, 3.1e-5);
        let rho = 3e-13;
        let dipole_b = Vector3::new(40.0, -25.0, 60.0) * (1.0 + seed as f64);
        let omega = Vector3::new(1.7e-4, -3.0e-4, 2.2e-4);
        let x = State::<0>::at_rest(r_i, v_rel_i)
            .with_attitude(q_ib)
            .with_rate(omega);
        let u = Inputs {
            dipole_b_am2: dipole_b,
            ..Inputs::default()
        };
        let mut env = FnEnvironment(|_t: f64, x: &State<0>, u: &Inputs<0>| Loads {
            torque_b_nm: gravity_gradient::torque_b(EARTH_MU_M3_S2, &x.to_body(&x.r_i_m), &j)
                + geom.torque_b(rho, &x.to_body(&x.v_i_m_s))
                + magnetic::torque_b(&u.dipole_b_am2, &x.to_body(&b_i)),
            accel_i_m_s2: Vector3::zeros(),
        });
        let d = derivative(&sc, &mut env, &x, &u, 0.0).omega_ib_b;

        // Printed form: body components x (radius), v (velocity), B, l = L/I₁.
        let xb = x.to_body(&r_i);
        let v = x.to_body(&v_rel_i);
        let bb = x.to_body(&b_i);
        let l = dipole_b / i1;
        let r = xb.norm();
        let nu = 3.0 * EARTH_MU_M3_S2 / r.powi(5);
        let (s_b, z_b) = (33.0, -1.0); // DIGEST B.3
        let p = rho
            * (PI * 1.3 * 1.3 * 0.3 / i1 * v.x.abs()
                + s_b * z_b / i1 * v.y.abs()
                + 2.0 * 1.3 * 5.0 * 0.3 / i1 * (v.y * v.y + v.z * v.z).sqrt());
        let (w1, w2, w3) = (omega.x, omega.y, omega.z);
        let (x1, x2, x3) = (xb.x, xb.y, xb.z);
        let printed = Vector3::new(
            mu * (w2 * w3 - nu * x2 * x3) + l.y * bb.z - l.z * bb.y,
            (1.0 - lam) / (1.0 + lam * mu) * (w1 * w3 - nu * x1 * x3)
                + lam / (1.0 + lam * mu) * (l.z * bb.x - l.x * bb.z + p * v.z - h * w3),
            -(1.0 - lam + lam * mu) * (w1 * w2 - nu * x1 * x2)
                + lam * (l.x * bb.y - l.y * bb.x - p * v.y + h * w2),
        );
        // Tolerance: the two forms differ only by rounding of the same terms (largest term ~|printed|):
        // 1e-12 relative.
        assert!(
            (d - printed).norm() < 1e-12 * printed.norm(),
            "{d} vs {printed}"
        );
        // Each torque family contributes visibly (the comparison would catch a dropped term).
        assert!(printed.norm() > 1e-9);
    }
}

#[test]
fn kinematic_rows_with_earth_rotation() {
    let q = Quaternion::new(0.2, -0.4, 0.5, 0.74).normalize();
    let w = Vector3::new(1.0e-3, -2.0e-3, 5.0e-4);
    let we = EARTH_RATE_RAD_S;
    let d = qdot_rotating_frame(&q, &w, &Vector3::new(0.0, 0.0, we));
    let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
    let printed = Quaternion::new(
        0.5 * (-q1 * w.x - q2 * w.y - q3 * (w.z - we)),
        0.5 * (q0 * w.x + q2 * (w.z + we) - q3 * w.y),
        0.5 * (q0 * w.y + q3 * w.x - q1 * (w.z + we)),
        0.5 * (q0 * (w.z - we) + q1 * w.y - q2 * w.x),
    );
    // Tolerance: rounding of products of O(1e-3) numbers.
    assert!((d - printed).norm() < 1e-18);
}
