//! Atmospheric drag acceleration with a ballistic coefficient, in an atmosphere co-rotating with the Earth.
//!
//! `a = −½ ρ |v_rel| v_rel / B`, `B = m / (C_D A)` (kg/m²), `v_rel = v − ω⊕ × r` (the velocity relative to
//! the air, which rotates rigidly with the Earth; winds neglected). Seed B (DIGEST B.2) keeps B and the
//! atmosphere parameters constant over a run.

use nalgebra::Vector3;

/// Velocity relative to the co-rotating atmosphere, `v − ω⊕ × r` (any frame, consistent components).
///
/// ```
/// use adcs_sim::orbit::drag::velocity_rel_atmosphere;
/// use nalgebra::Vector3;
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
/// use nalgebra::Vector3;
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
