//! Torque-free rigid body (issue 6 verification): kinetic energy and inertial angular momentum conserved
//! over one day at 0.1 s RK4, quaternion kept at unit norm.
//!
//! Body: a 3U-like asymmetric inertia with products of inertia (so no principal axis is a body axis),
//! `I = [[0.020, 0.001, −0.0005], [0.001, 0.035, 0.0008], [−0.0005, 0.0008, 0.045]]` kg·m², tumbling at
//! `ω₀ = (0.01, −0.02, 0.015)` rad/s (|ω| = 0.027 rad/s = 1.5°/s, a post-deployment tumble). RK4's global
//! error grows like `t |ω|⁵ h⁴`; at `|ω| h = 2.7e-3` rad per step that stays below 1e-10 relative over a
//! day (measured values are printed with `--nocapture`).

use adcs_sim::dynamics::{Inputs, Spacecraft, State, TorqueFree, rk4_step};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

fn run(omega0: Vector3<f64>, days: f64) -> (f64, f64, f64) {
    let j = Matrix3::new(
        0.020, 0.001, -0.0005, 0.001, 0.035, 0.0008, -0.0005, 0.0008, 0.045,
    );
    let sc = Spacecraft::<0>::rigid(j, false).unwrap();
    let q0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
    let mut x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros())
        .with_attitude(q0)
        .with_rate(omega0);
    let e0 = sc.kinetic_energy_j(&x);
    let h0 = x.to_inertial(&sc.momentum_b(&x));
    let mut env = TorqueFree { mu_m3_s2: 0.0 };
    let u = Inputs::default();
    let dt = 0.1;
    let n = (days * 86_400.0 / dt).round() as usize;
    let mut worst_norm: f64 = 0.0;
    let (mut worst_e, mut worst_h): (f64, f64) = (0.0, 0.0);
    for k in 0..n {
        assert!(rk4_step(&sc, &mut env, &mut x, &u, k as f64 * dt, dt));
        worst_norm = worst_norm.max((x.q_ib.norm() - 1.0).abs());
        if k % 1000 == 0 || k + 1 == n {
            let e = sc.kinetic_energy_j(&x);
            let h = x.to_inertial(&sc.momentum_b(&x));
            worst_e = worst_e.max(((e - e0) / e0).abs());
            worst_h = worst_h.max((h - h0).norm() / h0.norm());
        }
    }
    (worst_e, worst_h, worst_norm)
}

#[test]
fn energy_and_momentum_conserved_over_one_day() {
    let (de, dh, dq) = run(Vector3::new(0.01, -0.02, 0.015), 1.0);
    println!("one day, 0.1 s RK4: |ΔE/E| ≤ {de:.3e}, |ΔH|/|H| ≤ {dh:.3e}, ||q|−1| ≤ {dq:.3e}");
    // Tolerances from the issue: 1e-10 relative. Quaternion: renormalised each step, so the norm is one
    // to a few ulps (4e-16).
    assert!(de < 1e-10, "energy drift {de:e}");
    assert!(dh < 1e-10, "momentum drift {dh:e}");
    assert!(dq < 4e-16, "norm drift {dq:e}");
}

#[test]
fn the_check_can_fail_a_fast_tumble_is_not_conserved_to_1e_10() {
    // At 20× the rate (|ω|h = 0.054 rad) RK4's truncation error is ~20⁴ × larger and must show: this
    // proves the conservation check above measures the integrator, not a tautology.
    let (de, dh, _) = run(Vector3::new(0.2, -0.4, 0.3), 0.1);
    println!("fast tumble, 0.1 day: |ΔE/E| ≤ {de:.3e}, |ΔH|/|H| ≤ {dh:.3e}");
    assert!(de > 1e-10 || dh > 1e-10);
}
