//! Atmospheric drag acceleration with a ballistic coefficient, in an atmosphere co-rotating with the Earth.
//!
//! `a = −½ ρ |v_rel| v_rel / B`, `B = m / (C_D A)` (kg/m²), `v_rel = v − ω⊕ × r` (the velocity relative to
//! the air, which rotates rigidly with the Earth; winds neglected). Seed B (DIGEST B.2) keeps B and the
//! atmosphere parameters constant over a run.

use nalgebra::{Matrix3, Vector3};

/// Velocity relative to the co-rotating atmosphere, `v − ω⊕ × r` (any frame, consistent components).
///
/// ```
/// use adcs_sim::orbit::drag::velocity_rel_atmosphere;
/// use nalgebra::{Matrix3, Vector3};
/// let w = Vector3::new(0.0, 0.0, 7.292115e-5);
/// let v = velocity_rel_atmosphere(&Vector3::new(7e6, 0.0, 0.0), &Vector3::new(0.0, 7.5e3, 0.0), &w);
/// assert!((v.y - (7.5e3 - 7e6 * 7.292115e-5)).abs() < 1e-9);
/// ```
#[inline]
pub fn velocity_rel_atmosphere(
    r_m: &Vector3<f64>,
    v_m_s: &Vector3<f64>,
    omega_earth: &Vector3<f64>,
) -> Vector3<f64> {
    v_m_s - omega_earth.cross(r_m)
}

/// Drag acceleration (m/s²) from the air-relative velocity, density and ballistic coefficient `m/(C_D A)`.
///
/// ```
/// use adcs_sim::orbit::drag::accel_drag;
/// use nalgebra::{Matrix3, Vector3};
/// let a = accel_drag(&Vector3::new(7e3, 0.0, 0.0), 1e-12, 50.0);
/// assert!((a.x + 0.5 * 1e-12 * 49e6 / 50.0).abs() < 1e-20);
/// ```
#[inline]
pub fn accel_drag(
    v_rel_m_s: &Vector3<f64>,
    density_kg_m3: f64,
    ballistic_kg_m2: f64,
) -> Vector3<f64> {
    -0.5 * density_kg_m3 * v_rel_m_s.norm() / ballistic_kg_m2 * v_rel_m_s
}

/// Acceleration (m/s², inertial) of the aerodynamic force `force_b_n` (N, body axes) on a spacecraft of
/// inverse mass `per_kg` (1/kg), with `rot_bi` the body ← inertial rotation: `R_biᵀ F_b / m`. With the
/// force of a shape model (`torques::aero_box::BoxAero::force_b`, `−½ ρ |v_rel| v_rel C_D A(q)`), this is
/// the attitude-dependent form of [`accel_drag`] with `B = m / (C_D A(q))`.
///
/// ```
/// use adcs_sim::orbit::drag::accel_from_body_force_i;
/// use nalgebra::{Matrix3, Vector3};
/// // Body x along inertial y: a −x body force is a −y inertial acceleration.
/// let rot_bi = Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
/// let a = accel_from_body_force_i(&rot_bi, &Vector3::new(-2e-6, 0.0, 0.0), 0.5);
/// assert!((a - Vector3::new(0.0, -1e-6, 0.0)).norm() < 1e-20); // 2e-6 N on 2 kg
/// ```
#[inline]
pub fn accel_from_body_force_i(
    rot_bi: &Matrix3<f64>,
    force_b_n: &Vector3<f64>,
    per_kg: f64,
) -> Vector3<f64> {
    rot_bi.tr_mul(force_b_n) * per_kg
}
