//! State derivative and the fixed-step classical Runge–Kutta (RK4) integrator.
//!
//! Equations (DIGEST A.4 seed A eq. (2); B.2 seed B eq. (2) in the derived vector form):
//!
//! * `q̇_ib = ½ q_ib ⊗ (0, ω)`;
//! * `H = I ω + h_int + Σ J_k Ω_k a_k`, `τ_k = τ_motor,k + friction_k(Ω_k)`;
//! * `(I − Σ J_k a_k a_kᵀ) ω̇ = M − ω × H − Σ τ_k a_k`;
//! * `Ω̇_k = τ_k / J_k − a_k · ω̇`;
//! * `ṙ = v`, `v̇ = a` (only if the spacecraft integrates its orbit, otherwise both zero).
//!
//! The inputs are held constant over a step (zero-order hold); the environment is called at each of the
//! four stages with the stage time and state.

use super::body::Spacecraft;
use super::environment::Environment;
use super::state::{Derivative, Inputs, State};
use nalgebra::{Quaternion, Vector3};

/// Time derivative of `x` at `t_s`.
///
/// ```
/// use adcs_sim::dynamics::{derivative, Inputs, Spacecraft, State, TorqueFree};
/// use nalgebra::{Matrix3, Vector3};
/// let sc = Spacecraft::<0>::rigid(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)), false).unwrap();
/// let x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_rate(Vector3::new(1.0, 1.0, 0.0));
/// let d = derivative(&sc, &mut TorqueFree { mu_m3_s2: 0.0 }, &x, &Inputs::default(), 0.0);
/// // Euler: ω̇_z = (I_x − I_y) ω_x ω_y / I_z = −1/3.
/// assert!((d.omega_ib_b.z + 1.0 / 3.0).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn derivative<const N: usize, E: Environment<N>>(
    sc: &Spacecraft<N>,
    env: &mut E,
    x: &State<N>,
    u: &Inputs<N>,
    t_s: f64,
) -> Derivative<N> {
    let loads = env.loads(t_s, x, u);
    let w = x.omega_ib_b;
    let h = sc.momentum_b(x);
    let mut rhs = loads.torque_b_nm - w.cross(&h);
    let mut tau = [0.0; N];
    for (((t, wh), s), m) in tau
        .iter_mut()
        .zip(sc.wheels().iter())
        .zip(x.wheel_speed_rad_s.iter())
        .zip(u.wheel_motor_torque_nm.iter())
    {
        *t = m + wh.friction_nm(*s);
        rhs -= wh.axis_b * *t;
    }
    let w_dot = sc.reduced_inertia_inv_mul(&rhs);
    let mut wheel_dot = [0.0; N];
    for ((d, wh), t) in wheel_dot.iter_mut().zip(sc.wheels().iter()).zip(tau.iter()) {
        *d = t / wh.inertia_kgm2 - wh.axis_b.dot(&w_dot);
    }
    let (r_dot, v_dot) = if sc.integrates_orbit() {
        (x.v_i_m_s, loads.accel_i_m_s2)
    } else {
        (Vector3::zeros(), Vector3::zeros())
    };
    Derivative {
        q_ib: qdot_pure(&x.q_ib, &w),
        omega_ib_b: w_dot,
        wheel_speed_rad_s: wheel_dot,
        r_i_m: r_dot,
        v_i_m_s: v_dot,
    }
}

/// `½ q ⊗ (0, ω)`: nalgebra's `q * Quaternion::from_imag(ω) * 0.5` without its four products with the
/// zero scalar part, the remaining terms in nalgebra's order (bit-identical whenever no remaining partial
/// sum is exactly zero; otherwise only the sign of that zero can differ).
#[inline(always)]
fn qdot_pure(q: &Quaternion<f64>, w: &Vector3<f64>) -> Quaternion<f64> {
    let (qw, qi, qj, qk) = (q.w, q.i, q.j, q.k);
    Quaternion::new(
        (-(qi * w.x) - qj * w.y - qk * w.z) * 0.5,
        (qw * w.x + qj * w.z - qk * w.y) * 0.5,
        (qw * w.y - qi * w.z + qk * w.x) * 0.5,
        (qw * w.z + qi * w.y - qj * w.x) * 0.5,
    )
}

/// One RK4 step of length `dt_s` from `t_s` with inputs `u` held; renormalises the quaternion at the end
/// (see the module doc of [`crate::dynamics`]). A non-finite result leaves `x` unchanged and returns
/// `false`.
///
/// ```
/// use adcs_sim::dynamics::{rk4_step, Inputs, Spacecraft, State, TorqueFree};
/// use nalgebra::{Matrix3, Vector3};
/// let sc = Spacecraft::<0>::rigid(Matrix3::identity(), false).unwrap();
/// let mut x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_rate(Vector3::z() * 0.1);
/// for _ in 0..100 { assert!(rk4_step(&sc, &mut TorqueFree { mu_m3_s2: 0.0 }, &mut x, &Inputs::default(), 0.0, 0.1)); }
/// assert!((x.attitude().angle() - 1.0).abs() < 1e-9); // RK4 truncation, (ω h)⁴ ≈ 1e-8 per unit angle
/// ```
#[inline]
pub fn rk4_step<const N: usize, E: Environment<N>>(
    sc: &Spacecraft<N>,
    env: &mut E,
    x: &mut State<N>,
    u: &Inputs<N>,
    t_s: f64,
    dt_s: f64,
) -> bool {
    let h2 = 0.5 * dt_s;
    let k1 = derivative(sc, env, x, u, t_s);
    let k2 = derivative(sc, env, &x.add_scaled(&k1, h2), u, t_s + h2);
    let k3 = derivative(sc, env, &x.add_scaled(&k2, h2), u, t_s + h2);
    let k4 = derivative(sc, env, &x.add_scaled(&k3, dt_s), u, t_s + dt_s);
    let sum = k1
        .add_scaled(&k2, 2.0)
        .add_scaled(&k3, 2.0)
        .add_scaled(&k4, 1.0);
    let mut next = x.add_scaled(&sum, dt_s / 6.0);
    let n2 = next.q_ib.norm_squared();
    let finite = n2.is_finite()
        && n2 > 0.0
        && adcs_core::math::vector::all_finite(&next.omega_ib_b)
        && adcs_core::math::vector::all_finite(&next.r_i_m)
        && adcs_core::math::vector::all_finite(&next.v_i_m_s)
        && next.wheel_speed_rad_s.iter().all(|w| w.is_finite());
    if !finite {
        return false;
    }
    next.q_ib /= n2.sqrt();
    *x = next;
    true
}

/// Integrates over `duration_s` from `t_s` in `n = ⌈duration/max_dt⌉` equal RK4 steps with inputs `u`
/// held (zero-order hold over one flight-software tick). Returns the final time, or `None` (with `x`
/// left at the last good step) if a step failed or the arguments are not finite and positive.
///
/// ```
/// use adcs_sim::dynamics::{integrate, Inputs, Spacecraft, State, TorqueFree};
/// use nalgebra::{Matrix3, Vector3};
/// let sc = Spacecraft::<0>::rigid(Matrix3::identity(), false).unwrap();
/// let mut x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros());
/// let u = Inputs { torque_b_nm: Vector3::x() * 0.01, ..Inputs::default() };
/// let t = integrate(&sc, &mut TorqueFree { mu_m3_s2: 0.0 }, &mut x, &u, 0.0, 1.0, 0.1).unwrap();
/// assert!((t - 1.0).abs() < 1e-15 && (x.omega_ib_b.x - 0.01).abs() < 1e-15);
/// ```
pub fn integrate<const N: usize, E: Environment<N>>(
    sc: &Spacecraft<N>,
    env: &mut E,
    x: &mut State<N>,
    u: &Inputs<N>,
    t_s: f64,
    duration_s: f64,
    max_dt_s: f64,
) -> Option<f64> {
    if !(duration_s.is_finite() && max_dt_s.is_finite() && duration_s >= 0.0 && max_dt_s > 0.0) {
        return None;
    }
    // Steps of exactly max_dt when the duration is a multiple of it (within 1e-9 of a step).
    let n = ((duration_s / max_dt_s) - 1e-9).ceil().max(0.0) as u64;
    if n == 0 {
        return Some(t_s + duration_s);
    }
    let h = duration_s / n as f64;
    for k in 0..n {
        if !rk4_step(sc, env, x, u, t_s + k as f64 * h, h) {
            return None;
        }
    }
    Some(t_s + duration_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{FnEnvironment, Loads, WheelParams};
    use nalgebra::Matrix3;

    #[test]
    fn wheel_torque_exchanges_momentum_exactly() {
        // Motor torque τ on a wheel along z of a body at rest: total momentum stays zero; body rate
        // ω_z = −τ t / I*_z, wheel speed Ω = τ t / J − ω_z (linear, so RK4 is exact to rounding).
        let j = Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.2));
        let wheel = WheelParams::ideal(Vector3::z(), 1e-3);
        let sc = Spacecraft::new(j, Vector3::zeros(), [wheel], false).unwrap();
        let mut x = State::<1>::at_rest(Vector3::zeros(), Vector3::zeros());
        let u = Inputs {
            wheel_motor_torque_nm: [1e-3],
            ..Inputs::default()
        };
        let mut env = FnEnvironment(|_: f64, _: &State<1>, _: &Inputs<1>| Loads::default());
        integrate(&sc, &mut env, &mut x, &u, 0.0, 10.0, 0.1).unwrap();
        let wz = -1e-3 * 10.0 / (0.2 - 1e-3);
        assert!((x.omega_ib_b.z - wz).abs() < 1e-14);
        assert!((x.wheel_speed_rad_s[0] - (1e-3 * 10.0 / 1e-3 - wz)).abs() < 1e-11);
        assert!(sc.momentum_b(&x).norm() < 1e-15);
    }

    #[test]
    fn friction_spins_the_wheel_down_and_the_body_up() {
        let j = Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.2));
        let wheel = WheelParams {
            viscous_nms: 1e-6,
            coulomb_nm: 1e-5,
            coulomb_smoothing_rad_s: 0.1,
            ..WheelParams::ideal(Vector3::z(), 1e-3)
        };
        let sc = Spacecraft::new(j, Vector3::zeros(), [wheel], false).unwrap();
        let mut x = State::<1>::at_rest(Vector3::zeros(), Vector3::zeros());
        x.wheel_speed_rad_s = [500.0];
        let h0 = sc.momentum_b(&x);
        let mut env = FnEnvironment(|_: f64, _: &State<1>, _: &Inputs<1>| Loads::default());
        integrate(&sc, &mut env, &mut x, &Inputs::default(), 0.0, 100.0, 0.1).unwrap();
        // Momentum is internal: conserved (in body axes here since ω stays along z). Tolerance: rounding
        // over 1000 steps of a 0.5 N·m·s momentum.
        assert!((sc.momentum_b(&x) - h0).norm() < 1e-12);
        assert!(x.wheel_speed_rad_s[0] < 500.0 && x.omega_ib_b.z > 0.0);
    }

    #[test]
    fn pure_quaternion_rate_is_bit_identical_to_nalgebra() {
        // Exact equality (no tolerance): only the products with the zero scalar part are dropped.
        let q = Quaternion::new(0.557, 0.663, 0.470, -0.171);
        for w in [
            Vector3::new(0.52, -0.49, 0.4887),
            Vector3::new(-1.3e-5, 7.1e-3, -0.2),
        ] {
            assert_eq!(qdot_pure(&q, &w), q * Quaternion::from_imag(w) * 0.5);
        }
    }

    #[test]
    fn non_finite_step_is_rejected() {
        let sc = Spacecraft::<0>::rigid(Matrix3::identity(), false).unwrap();
        let mut x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros());
        let before = x;
        let u = Inputs {
            torque_b_nm: Vector3::new(f64::NAN, 0.0, 0.0),
            ..Inputs::default()
        };
        let mut env = crate::dynamics::TorqueFree { mu_m3_s2: 0.0 };
        assert!(!rk4_step(&sc, &mut env, &mut x, &u, 0.0, 0.1));
        assert_eq!(x, before);
        assert!(
            integrate(
                &sc,
                &mut env,
                &mut x,
                &Inputs::default(),
                0.0,
                f64::NAN,
                0.1
            )
            .is_none()
        );
    }
}
