//! Aerodynamic torque of seed B's satellite: a right circular cylinder (axis `Ox₁`, radius `R`, height
//! `L_c`, centre at `(z_c, 0, 0)`) with two solar-panel plates in the plane `Ox₁x₃` (total area `S_b`,
//! centre at `(z_b, 0, 0)`), in absolutely inelastic flow. Implements (B-u4) and (B-u5) (DIGEST B.2):
//!
//! `M_a = ρ_a |v| (v × P)`, `|v| P(v) = (π z_c R² |v₁| + 2 z_c R L_c √(v₂² + v₃²) + z_b S_b |v₂|, 0, 0)`,
//!
//! with `v` the velocity of the centre of mass relative to the (co-rotating) atmosphere in body axes.
//! The force on an element is `−ρ_a|v| v dA` of projected area, so the total drag is
//! `F = −ρ_a |v| v A_⊥` with `A_⊥ = πR²|v̂₁| + 2RL_c √(v̂₂² + v̂₃²) + S_b |v̂₂|`.
//!
//! NOTE: as in seed B, shadowing of the panels by the cylinder (and vice versa) is ignored and the
//! panels count with one side exposed (`|v₂|`).

use adcs_core::ConfigError;
use adcs_core::error::check;
use core::f64::consts::PI;
use nalgebra::Vector3;

/// Seed B's geometry (DIGEST B.3: `R = 1.3 m`, `L_c = 5 m`, `S_b = 33 m²`, `z_c = 0.3 m`, `z_b = −1 m`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderPanels {
    /// Cylinder radius `R` (m).
    pub radius_m: f64,
    /// Cylinder height `L_c` (m).
    pub length_m: f64,
    /// Total panel area `S_b` (m²).
    pub panel_area_m2: f64,
    /// Cylinder centre `x₁` coordinate `z_c` (m).
    pub z_c_m: f64,
    /// Panel centre `x₁` coordinate `z_b` (m).
    pub z_b_m: f64,
}

impl CylinderPanels {
    /// Validated geometry.
    ///
    /// ```
    /// use adcs_sim::torques::aero_cylinder::CylinderPanels;
    /// assert!(CylinderPanels::new(1.3, 5.0, 33.0, 0.3, -1.0).is_ok());
    /// assert!(CylinderPanels::new(-1.3, 5.0, 33.0, 0.3, -1.0).is_err());
    /// ```
    pub fn new(
        radius_m: f64,
        length_m: f64,
        panel_area_m2: f64,
        z_c_m: f64,
        z_b_m: f64,
    ) -> Result<Self, ConfigError> {
        Ok(Self {
            radius_m: check::positive(radius_m, "radius_m")?,
            length_m: check::positive(length_m, "length_m")?,
            panel_area_m2: check::non_negative(panel_area_m2, "panel_area_m2")?,
            z_c_m: check::finite(z_c_m, "z_c_m")?,
            z_b_m: check::finite(z_b_m, "z_b_m")?,
        })
    }

    /// Seed B's satellite (DIGEST B.3).
    ///
    /// ```
    /// let s = adcs_sim::torques::aero_cylinder::CylinderPanels::seed_b();
    /// assert_eq!(s.panel_area_m2, 33.0);
    /// ```
    pub fn seed_b() -> Self {
        Self {
            radius_m: 1.3,
            length_m: 5.0,
            panel_area_m2: 33.0,
            z_c_m: 0.3,
            z_b_m: -1.0,
        }
    }

    /// `|v| P(v)` of (B-u5), body axes (m³/s).
    ///
    /// ```
    /// use adcs_sim::torques::aero_cylinder::CylinderPanels;
    /// use nalgebra::Vector3;
    /// let s = CylinderPanels::seed_b();
    /// let p = s.speed_times_first_moment_b(&Vector3::new(1.0, 0.0, 0.0));
    /// assert!((p.x - core::f64::consts::PI * 0.3 * 1.69).abs() < 1e-14);
    /// ```
    #[inline]
    pub fn speed_times_first_moment_b(&self, v_b: &Vector3<f64>) -> Vector3<f64> {
        let (r, l) = (self.radius_m, self.length_m);
        let lateral = (v_b.y * v_b.y + v_b.z * v_b.z).sqrt();
        Vector3::new(
            PI * self.z_c_m * r * r * v_b.x.abs()
                + 2.0 * self.z_c_m * r * l * lateral
                + self.z_b_m * self.panel_area_m2 * v_b.y.abs(),
            0.0,
            0.0,
        )
    }

    /// Projected area `A_⊥` normal to the flow direction of `v_b` (m²); zero for zero velocity.
    ///
    /// ```
    /// use adcs_sim::torques::aero_cylinder::CylinderPanels;
    /// use nalgebra::Vector3;
    /// let a = CylinderPanels::seed_b().projected_area_m2(&Vector3::new(0.0, 0.0, 7000.0));
    /// assert!((a - 2.0 * 1.3 * 5.0).abs() < 1e-12);
    /// ```
    pub fn projected_area_m2(&self, v_b: &Vector3<f64>) -> f64 {
        let v = v_b.norm();
        if v <= 0.0 || !v.is_finite() {
            return 0.0;
        }
        let (r, l) = (self.radius_m, self.length_m);
        (PI * r * r * v_b.x.abs()
            + 2.0 * r * l * (v_b.y * v_b.y + v_b.z * v_b.z).sqrt()
            + self.panel_area_m2 * v_b.y.abs())
            / v
    }

    /// Aerodynamic torque (N·m, body axes), (B-u4): `ρ_a v × (|v| P)`. Zero for non-finite input.
    ///
    /// ```
    /// use adcs_sim::torques::aero_cylinder::CylinderPanels;
    /// use nalgebra::Vector3;
    /// // Flow along the axis: no torque (P ∥ v).
    /// let m = CylinderPanels::seed_b().torque_b(1e-13, &Vector3::new(7600.0, 0.0, 0.0));
    /// assert_eq!(m, Vector3::zeros());
    /// ```
    #[inline]
    pub fn torque_b(&self, rho_kg_m3: f64, v_b_m_s: &Vector3<f64>) -> Vector3<f64> {
        if !rho_kg_m3.is_finite() || !adcs_core::math::vector::all_finite(v_b_m_s) {
            return Vector3::zeros();
        }
        v_b_m_s.cross(&self.speed_times_first_moment_b(v_b_m_s)) * rho_kg_m3
    }

    /// Drag force (N, body axes), `−ρ_a |v| v A_⊥`.
    ///
    /// ```
    /// use adcs_sim::torques::aero_cylinder::CylinderPanels;
    /// use nalgebra::Vector3;
    /// let f = CylinderPanels::seed_b().force_b(1e-13, &Vector3::new(0.0, 0.0, 7600.0));
    /// assert!(f.z < 0.0 && f.x == 0.0);
    /// ```
    pub fn force_b(&self, rho_kg_m3: f64, v_b_m_s: &Vector3<f64>) -> Vector3<f64> {
        if !rho_kg_m3.is_finite() || !adcs_core::math::vector::all_finite(v_b_m_s) {
            return Vector3::zeros();
        }
        -v_b_m_s * (rho_kg_m3 * v_b_m_s.norm() * self.projected_area_m2(v_b_m_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literal_torque_components() {
        // v = (3, 4, 0) m/s: |v|P₁ = π·0.3·1.69·3 + 2·0.3·1.3·5·4 + (−1)·33·4.
        let s = CylinderPanels::seed_b();
        let v = Vector3::new(3.0, 4.0, 0.0);
        let p1 = PI * 0.3 * 1.69 * 3.0 + 2.0 * 0.3 * 1.3 * 5.0 * 4.0 - 33.0 * 4.0;
        let m = s.torque_b(2.0, &v);
        // v × (p1, 0, 0) = (0, v₃ p1, −v₂ p1) = (0, 0, −4 p1), times ρ = 2. Tolerance: rounding.
        assert!((m - Vector3::new(0.0, 0.0, -8.0 * p1)).norm() < 1e-12 * p1.abs());
    }

    #[test]
    fn torque_is_force_at_first_moment_centroid() {
        // Without panels the whole projection has its centroid at x₁ = z_c, so M = (z_c, 0, 0) × F.
        let s = CylinderPanels::new(1.3, 5.0, 0.0, 0.3, -1.0).unwrap();
        let v = Vector3::new(1000.0, -2000.0, 7000.0);
        let m = s.torque_b(1e-12, &v);
        let f = s.force_b(1e-12, &v);
        let expect = Vector3::new(0.3, 0.0, 0.0).cross(&f);
        assert!((m - expect).norm() < 1e-12 * expect.norm());
    }

    #[test]
    fn non_finite_gives_zero() {
        let s = CylinderPanels::seed_b();
        assert_eq!(s.torque_b(f64::NAN, &Vector3::x()), Vector3::zeros());
        assert_eq!(
            s.force_b(1.0, &Vector3::new(f64::NAN, 0.0, 0.0)),
            Vector3::zeros()
        );
        assert_eq!(s.projected_area_m2(&Vector3::zeros()), 0.0);
    }
}
