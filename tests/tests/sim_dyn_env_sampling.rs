//! What the environment-evaluation policy costs in accuracy (issue 6, performance note). One orbit of a
//! tumbling 3U (0.1 s RK4, point-mass orbit), compared with the reference that evaluates every model at
//! every RK4 stage:
//!
//! * gravity gradient held over each step (evaluated at the step start only);
//! * geomagnetic field (tilted dipole, Earth-rotating, constant 1.2e-3 A·m² residual dipole, so that the magnetic torque (~3e-8 N·m) is comparable to the
//!   gravity gradient and the tumble stays close to torque-free, where errors grow linearly; with a
//!   0.05 A·m² dipole the body becomes a chaotic compass needle and any difference, even 1e-12 rad/s in
//!   the initial rate, grows to tens of degrees in an orbit) from a
//!   [`LinearSampler`] every 0.1 s, 1 s and 10 s, in inertial axes, with the position extrapolated
//!   linearly from the asking stage.
//!
//! The measured attitude and rate differences are printed (`--nocapture`); the asserted bounds are loose
//! ceilings on them so a regression shows.

use adcs_sim::dynamics::{
    EARTH_MU_M3_S2, EARTH_RATE_RAD_S, FnEnvironment, Inputs, Loads, Spacecraft, State,
    environment::point_mass_accel_i, rk4_step,
};
use adcs_sim::torques::gravity_gradient;
use adcs_sim::torques::sampling::LinearSampler;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

fn dipole_field_i(t: f64, r_i: &Vector3<f64>) -> Vector3<f64> {
    // Tilted dipole: 7.7e22 A·m², axis 10° from −z, rotating with the Earth. B = μ0/4π (3(m·r̂)r̂ − m)/r³.
    let tilt = 10f64.to_radians();
    let lon = EARTH_RATE_RAD_S * t + 1.0;
    let m = Vector3::new(tilt.sin() * lon.cos(), tilt.sin() * lon.sin(), -tilt.cos()) * 7.7e22;
    let r = r_i.norm();
    let rh = r_i / r;
    (rh * (3.0 * m.dot(&rh)) - m) * (1e-7 / r.powi(3))
}

enum Policy {
    Reference,
    Perturbed,
    GgPerStep,
    Field(f64),
}

fn run(policy: Policy) -> State<0> {
    let j = Matrix3::from_diagonal(&Vector3::new(0.0067, 0.0333, 0.0335));
    let sc = Spacecraft::<0>::rigid(j, true).unwrap();
    let r0: f64 = 6_378_137.0 + 500e3;
    let v0 = (EARTH_MU_M3_S2 / r0).sqrt();
    let mut x = State::<0>::at_rest(
        Vector3::new(r0, 0.0, 0.0),
        Vector3::new(0.0, v0 * 0.9f64.cos(), v0 * 0.9f64.sin()),
    )
    .with_attitude(UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1))
    .with_rate(Vector3::new(0.02, -0.01, 0.01));
    if matches!(policy, Policy::Perturbed) {
        x.omega_ib_b.x += 1e-12;
    }
    let u = Inputs {
        dipole_b_am2: Vector3::new(1e-3, -4e-4, 6e-4),
        ..Inputs::default()
    };
    let mut sampler = match policy {
        Policy::Field(d) => Some(LinearSampler::new(d)),
        _ => None,
    };
    let hold_gg = matches!(policy, Policy::GgPerStep);
    let mut calls = 0usize;
    let mut gg_held = Vector3::zeros();
    let mut env = FnEnvironment(|t: f64, x: &State<0>, u: &Inputs<0>| {
        if !hold_gg || calls.is_multiple_of(4) {
            gg_held = gravity_gradient::torque_b(EARTH_MU_M3_S2, &x.to_body(&x.r_i_m), &j);
        }
        calls += 1;
        let b_i = match sampler.as_mut() {
            None => dipole_field_i(t, &x.r_i_m),
            Some(s) => s.get(t, |ts| {
                dipole_field_i(ts, &(x.r_i_m + x.v_i_m_s * (ts - t)))
            }),
        };
        Loads {
            torque_b_nm: gg_held + u.dipole_b_am2.cross(&x.to_body(&b_i)),
            accel_i_m_s2: point_mass_accel_i(EARTH_MU_M3_S2, &x.r_i_m),
        }
    });
    let period = 2.0 * core::f64::consts::PI * (r0.powi(3) / EARTH_MU_M3_S2).sqrt();
    let dt = 0.1;
    let n = (period / dt).round() as usize;
    for k in 0..n {
        assert!(rk4_step(&sc, &mut env, &mut x, &u, k as f64 * dt, dt));
    }
    x
}

fn diff(a: &State<0>, b: &State<0>) -> (f64, f64) {
    let angle = (a.attitude().inverse() * b.attitude()).angle();
    (angle.to_degrees(), (a.omega_ib_b - b.omega_ib_b).norm())
}

#[test]
fn cost_of_coarser_environment_evaluation() {
    let reference = run(Policy::Reference);
    let (p_deg, _) = diff(&reference, &run(Policy::Perturbed));
    println!("sensitivity: 1e-12 rad/s initial-rate change → {p_deg:.3e}° after one orbit");
    // Not chaotic: a 1e-12 rad/s change moves the attitude by ~rate·T ≈ 6e-9 rad (3e-7°), well below 1e-5°.
    assert!(p_deg < 1e-5);
    let (gg_deg, gg_rate) = diff(&reference, &run(Policy::GgPerStep));
    println!("GG held per step, one orbit: attitude {gg_deg:.3e}°, rate {gg_rate:.3e} rad/s");
    // Holding a smooth torque over a 0.1 s step makes the scheme first order in the torque: the error is
    // ~h·(dM/dt)/J accumulated; measured 0.2° after one orbit. Ceiling 1°; and it must be visible
    // (> 0.01°), which is why the stock environment evaluates GG at every stage.
    assert!(gg_deg < 1.0 && gg_deg > 0.01);
    for d in [0.1, 1.0, 10.0] {
        let (deg, rate) = diff(&reference, &run(Policy::Field(d)));
        println!(
            "field sampled every {d} s, one orbit: attitude {deg:.3e}°, rate {rate:.3e} rad/s"
        );
        assert!(deg < 0.01, "{d}: {deg}");
    }
}
