//! Magnetic torque `M = L × B` (seed B eq. (1), DIGEST B.2): the dipole `L` of the magnetorquer rods or a
//! residual (uncontrolled) dipole of the spacecraft in the geomagnetic induction `B` (body axes).

use nalgebra::Vector3;

/// Torque (N·m) of dipole `dipole_b_am2` (A·m²) in field `b_field_b_t` (T), both body axes.
///
/// ```
/// use adcs_sim::torques::magnetic::torque_b;
/// use nalgebra::Vector3;
/// let m = torque_b(&Vector3::new(0.2, 0.0, 0.0), &Vector3::new(0.0, 3e-5, 0.0));
/// assert!((m.z - 6e-6).abs() < 1e-20);
/// ```
#[inline]
pub fn torque_b(dipole_b_am2: &Vector3<f64>, b_field_b_t: &Vector3<f64>) -> Vector3<f64> {
    dipole_b_am2.cross(b_field_b_t)
}

/// A constant residual dipole of the spacecraft (A·m², body axes), e.g. from harness current loops.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ResidualDipole {
    /// Dipole (A·m², body axes).
    pub dipole_b_am2: Vector3<f64>,
}

impl ResidualDipole {
    /// Torque in field `b_field_b_t`.
    ///
    /// ```
    /// use adcs_sim::torques::magnetic::ResidualDipole;
    /// use nalgebra::Vector3;
    /// let r = ResidualDipole { dipole_b_am2: Vector3::new(0.0, 0.0, 1e-3) };
    /// assert!((r.torque_b(&Vector3::new(2e-5, 0.0, 0.0)).y - 2e-8).abs() < 1e-22);
    /// ```
    #[inline]
    pub fn torque_b(&self, b_field_b_t: &Vector3<f64>) -> Vector3<f64> {
        torque_b(&self.dipole_b_am2, b_field_b_t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_is_perpendicular_and_of_right_magnitude() {
        let l = Vector3::new(0.1, -0.2, 0.05);
        let b = Vector3::new(2e-5, 1e-5, -3e-5);
        let m = torque_b(&l, &b);
        // |L × B| = |L||B| sin θ; orthogonal to both. Tolerance: rounding.
        let sin = (1.0 - (l.dot(&b) / (l.norm() * b.norm())).powi(2)).sqrt();
        assert!((m.norm() - l.norm() * b.norm() * sin).abs() < 1e-15 * m.norm());
        assert!(m.dot(&l).abs() < 1e-15 * m.norm() * l.norm());
        assert!(m.dot(&b).abs() < 1e-15 * m.norm() * b.norm());
        // Parallel dipole: no torque.
        assert_eq!(torque_b(&(b * 1e4), &b), Vector3::zeros());
    }
}
