//! Test-only truth models shared by the control tests: a rigid body (RK4), a gyrostat, and a dipole
//! geomagnetic field along a circular inclined orbit.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// RK4 on `J ω̇ = τ − ω×(Jω + h_rotor)`, `q̇ = ½ q ⊗ ω` with `τ` and the rotor momentum held over the step.
pub(crate) fn rk4_gyrostat(
    j: &Matrix3<f64>,
    h_rotor_b: &Vector3<f64>,
    q: &mut UnitQuaternion<f64>,
    w: &mut Vector3<f64>,
    tau: &Vector3<f64>,
    dt: f64,
) {
    let j_inv = j.try_inverse().unwrap_or_else(Matrix3::identity);
    let f = |q: &Quaternion<f64>, w: &Vector3<f64>| {
        let wd = j_inv * (tau - w.cross(&(j * w + h_rotor_b)));
        let qd = q * Quaternion::from_imag(*w) * 0.5;
        (qd, wd)
    };
    let q0 = q.into_inner();
    let (k1q, k1w) = f(&q0, w);
    let (k2q, k2w) = f(&(q0 + k1q * (dt / 2.0)), &(*w + k1w * (dt / 2.0)));
    let (k3q, k3w) = f(&(q0 + k2q * (dt / 2.0)), &(*w + k2w * (dt / 2.0)));
    let (k4q, k4w) = f(&(q0 + k3q * dt), &(*w + k3w * dt));
    let qn = q0 + (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
    *q = UnitQuaternion::new_normalize(qn);
    *w += (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (dt / 6.0);
}

/// Rigid body (no rotor).
pub(crate) fn rk4_rigid(
    j: &Matrix3<f64>,
    q: &mut UnitQuaternion<f64>,
    w: &mut Vector3<f64>,
    tau: &Vector3<f64>,
    dt: f64,
) {
    rk4_gyrostat(j, &Vector3::zeros(), q, w, tau, dt);
}

/// Orbit rate used by the field model, rad/s (a 500 km circular orbit: 1.107e-3 rad/s).
pub(crate) const ORBIT_RATE: f64 = 1.107e-3;

/// Inertial geomagnetic field (T) of a centred dipole, moment along −z (so B points north at the equator,
/// 3e-5 T there), at time `t_s` on a circular orbit of inclination `incl_rad`: `B = B0 (3(m̂·r̂)r̂ − m̂)`.
pub(crate) fn dipole_field_i(t_s: f64, incl_rad: f64) -> Vector3<f64> {
    let u = ORBIT_RATE * t_s;
    let r = Vector3::new(u.cos(), u.sin() * incl_rad.cos(), u.sin() * incl_rad.sin());
    let m = Vector3::new(0.0, 0.0, -1.0);
    (r * (3.0 * m.dot(&r)) - m) * 3e-5
}
