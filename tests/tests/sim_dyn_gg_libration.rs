//! Gravity-gradient pitch libration (issue 6 verification): on a circular orbit the small-amplitude pitch
//! oscillation of a rigid body has the linear-theory frequency `ω = ω₀ √(3 (I_x − I_z)/I_y)`, in the usual
//! orbital axes (x along the velocity, y along the negative orbit normal, z to nadir).
//!
//! Setup: point-mass Earth, circular orbit at 500 km altitude integrated with the attitude (0.1 s RK4),
//! `I = diag(0.05, 0.06, 0.02)` kg·m² (so `3(I_x − I_z)/I_y = 1.5`, libration period ≈ 4 630 s), initial
//! pitch 1° with the body at rest in the orbital frame. Frequency from linearly interpolated zero
//! crossings of the pitch angle over ten libration periods.
//!
//! Planar pitch obeys `θ̈ = −(ω²/2) sin 2θ`, a pendulum in `2θ`, whose frequency at amplitude `2θ₀` is
//! `ω (1 − (2θ₀)²/16 + (2θ₀)⁴/3072 − …)`: at 1° the linear theory is `7.6e-5` high. Two checks:
//! * against the linear theory within 1e-4 relative (the README's figure): the finite amplitude alone
//!   uses three quarters of it;
//! * against the amplitude-corrected frequency within 1e-10 relative, six orders below the amplitude
//!   effect it resolves. What may remain is the series' next term (`−3.1e-5 (2θ₀)⁶ ≈ −6e-14`), RK4 at
//!   0.1 s on a 4 630 s period (`(ω dt)⁴ ~ 1e-16`) and the interpolated zero crossings, where `θ̈`
//!   vanishes; the measured residual is printed. The margin is for rounding over 460 000 steps.

use adcs_core::math::dcm;
use adcs_sim::dynamics::{EARTH_MU_M3_S2, GravityGradient, Inputs, Spacecraft, State, rk4_step};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Orbital frame (x along v for a circular orbit, y = −orbit normal, z = nadir): `q_io` (orbital → inertial).
fn q_io(r: &Vector3<f64>, v: &Vector3<f64>) -> UnitQuaternion<f64> {
    let z = -r.normalize();
    let y = -r.cross(v).normalize();
    let x = y.cross(&z);
    let m = Matrix3::from_columns(&[x, y, z]);
    dcm::to_quat(&m).unwrap()
}

fn libration_frequency(inertia: Vector3<f64>, theta0_deg: f64, periods: f64) -> (f64, f64) {
    let mu = EARTH_MU_M3_S2;
    let r0: f64 = 6_378_137.0 + 500e3;
    let w0 = (mu / r0.powi(3)).sqrt();
    let j = Matrix3::from_diagonal(&inertia);
    let sc = Spacecraft::<0>::rigid(j, true).unwrap();
    let r = Vector3::new(r0, 0.0, 0.0);
    let v = Vector3::new(0.0, (mu / r0).sqrt(), 0.0);
    let q_ob = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta0_deg.to_radians());
    let q_ib = q_io(&r, &v) * q_ob;
    // At rest in the orbital frame: ω_ib = ω₀ n̂ (n̂ = r × v / |r × v| = +z inertial).
    let omega_b = q_ib.inverse_transform_vector(&(Vector3::z() * w0));
    let mut x = State::<0>::at_rest(r, v)
        .with_attitude(q_ib)
        .with_rate(omega_b);
    let mut env = GravityGradient {
        mu_m3_s2: mu,
        inertia_b_kgm2: j,
    };
    let expect = w0 * (3.0 * (inertia.x - inertia.z) / inertia.y).sqrt();
    let dt = 0.1;
    let n = (periods * 2.0 * core::f64::consts::PI / expect / dt) as usize;
    let pitch = |x: &State<0>| {
        let xb_o = q_io(&x.r_i_m, &x.v_i_m_s).inverse() * x.attitude() * Vector3::x();
        (-xb_o.z).atan2(xb_o.x)
    };
    let (mut prev, mut t_prev) = (pitch(&x), 0.0);
    let mut crossings = Vec::new();
    for k in 0..n {
        let t = k as f64 * dt;
        assert!(rk4_step(&sc, &mut env, &mut x, &Inputs::default(), t, dt));
        let p = pitch(&x);
        if prev != 0.0 && p.signum() != prev.signum() {
            crossings.push(t_prev + dt * prev / (prev - p));
        }
        (prev, t_prev) = (p, t + dt);
    }
    // Roll and yaw stay unexcited (planar motion is invariant): check the x axis stays in the orbit plane.
    let xb_o = q_io(&x.r_i_m, &x.v_i_m_s).inverse() * x.attitude() * Vector3::x();
    assert!(xb_o.y.abs() < 1e-9, "out-of-plane {}", xb_o.y);
    let (first, last) = (crossings[0], crossings[crossings.len() - 1]);
    let half_periods = (crossings.len() - 1) as f64;
    (
        core::f64::consts::PI * half_periods / (last - first),
        expect,
    )
}

#[test]
fn pitch_libration_matches_linear_theory() {
    let theta0_deg = 1.0;
    let (w, expect) = libration_frequency(Vector3::new(0.05, 0.06, 0.02), theta0_deg, 10.0);
    let rel = (w - expect) / expect;
    let a = 2.0 * f64::to_radians(theta0_deg);
    let pendulum = expect * (1.0 - a * a / 16.0 + a.powi(4) / 3072.0);
    let rel_pendulum = (w - pendulum) / pendulum;
    println!(
        "pitch libration: measured {w:.9e} rad/s, linear theory {expect:.9e} rad/s (rel {rel:.3e}), \
         amplitude-corrected {pendulum:.9e} rad/s (rel {rel_pendulum:.2e})"
    );
    assert!(rel.abs() < 1e-4, "{rel}");
    assert!(rel_pendulum.abs() < 1e-10, "{rel_pendulum}");
}

#[test]
fn a_large_amplitude_departs_from_linear_theory() {
    // At 60° the pendulum-in-2θ frequency drops by ~20 %: the measurement sees amplitude effects, so the
    // small-amplitude agreement above is not automatic.
    let (w, expect) = libration_frequency(Vector3::new(0.05, 0.06, 0.02), 60.0, 4.0);
    println!("60° pitch: measured/theory = {:.4}", w / expect);
    assert!(((w - expect) / expect).abs() > 0.05);
}
