//! General flat-facet drag model: free-molecular flow with absolutely inelastic impacts (the flow model of
//! seed A, DIGEST A.4, and of seed B (B-u4)).
//!
//! Each facet has an area `A`, an outward unit normal `n` and a centroid `c` relative to the centre of
//! mass (body axes). With `v` the velocity of the centre of mass relative to the atmosphere and
//! `cos θ = n · v̂`, a facet facing the flow (`cos θ > 0`) receives
//! `F = −½ c_d ρ |v|² A cos θ · v̂` applied at `c`; facets with `cos θ ≤ 0` receive nothing.
//! The total torque is `Σ c × F`. For purely inelastic impacts with no re-emission `c_d = 2`; seed A's
//! `c₀ = 2.2` models some re-emission.
//!
//! NOTE: shadowing (one facet hiding another from the flow) is ignored, so the model is exact for convex
//! shapes only (a box, a prism) and overestimates the drag of concave ones (panels behind a bus).
//! The torque about the centre of mass due to the body's rotation (the velocity of each facet `ω × c`) is
//! ignored; it is of relative order `|ω||c|/|v| ≈ 1e-5`.

use adcs_core::ConfigError;
use nalgebra::Vector3;

/// One flat facet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Facet {
    /// Area (m²).
    pub area_m2: f64,
    /// Outward unit normal, body axes.
    pub normal_b: Vector3<f64>,
    /// Centroid relative to the centre of mass, body axes (m).
    pub centroid_b_m: Vector3<f64>,
}

/// Aerodynamic force and torque of a facet model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force (N, body axes).
    pub force_b_n: Vector3<f64>,
    /// Torque about the centre of mass (N·m, body axes).
    pub torque_b_nm: Vector3<f64>,
}

/// List of facets and a drag coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct FacetDrag {
    facets: Vec<Facet>,
    c_d: f64,
}

impl FacetDrag {
    /// Validates each facet (positive finite area, finite centroid, normal of unit length within 1e-6;
    /// the normal is re-normalised) and the coefficient.
    ///
    /// ```
    /// use adcs_sim::torques::aero_facets::{Facet, FacetDrag};
    /// use nalgebra::Vector3;
    /// let f = Facet { area_m2: 0.01, normal_b: Vector3::x(), centroid_b_m: Vector3::zeros() };
    /// assert!(FacetDrag::new(vec![f], 2.0).is_ok());
    /// let bad = Facet { normal_b: Vector3::new(2.0, 0.0, 0.0), ..f };
    /// assert!(FacetDrag::new(vec![bad], 2.0).is_err());
    /// ```
    pub fn new(facets: Vec<Facet>, c_d: f64) -> Result<Self, ConfigError> {
        adcs_core::error::check::positive(c_d, "c_d")?;
        let mut out = Vec::with_capacity(facets.len());
        for f in facets {
            adcs_core::error::check::positive(f.area_m2, "facet.area_m2")?;
            if !adcs_core::math::vector::all_finite(&f.centroid_b_m) {
                return Err(ConfigError::NonFinite("facet.centroid_b_m"));
            }
            if !adcs_core::math::vector::all_finite(&f.normal_b) {
                return Err(ConfigError::NonFinite("facet.normal_b"));
            }
            let n = f.normal_b.norm();
            if (n - 1.0).abs() > 1e-6 {
                return Err(ConfigError::OutOfRange {
                    field: "facet.normal_b",
                    allowed: "unit length within 1e-6",
                });
            }
            out.push(Facet {
                normal_b: f.normal_b / n,
                ..f
            });
        }
        Ok(Self { facets: out, c_d })
    }

    /// The six faces of a box of edges `l_x, l_y, l_z` (m) whose geometric centre is at `centre_b_m`
    /// relative to the centre of mass.
    ///
    /// ```
    /// use adcs_sim::torques::aero_facets::FacetDrag;
    /// use nalgebra::Vector3;
    /// let b = FacetDrag::cuboid(0.3, 0.1, 0.1, Vector3::zeros(), 2.2).unwrap();
    /// assert_eq!(b.facets().len(), 6);
    /// ```
    pub fn cuboid(
        lx_m: f64,
        ly_m: f64,
        lz_m: f64,
        centre_b_m: Vector3<f64>,
        c_d: f64,
    ) -> Result<Self, ConfigError> {
        let half = Vector3::new(lx_m, ly_m, lz_m) * 0.5;
        let areas = [ly_m * lz_m, lx_m * lz_m, lx_m * ly_m];
        let mut facets = Vec::with_capacity(6);
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut n = Vector3::zeros();
                n[axis] = sign;
                facets.push(Facet {
                    area_m2: areas[axis],
                    normal_b: n,
                    centroid_b_m: centre_b_m + n.component_mul(&half),
                });
            }
        }
        Self::new(facets, c_d)
    }

    /// The facets.
    ///
    /// ```
    /// use adcs_sim::torques::aero_facets::FacetDrag;
    /// let b = FacetDrag::new(vec![], 2.0).unwrap();
    /// assert!(b.facets().is_empty());
    /// ```
    pub fn facets(&self) -> &[Facet] {
        &self.facets
    }

    /// Force and torque for density `rho_kg_m3` and velocity relative to the atmosphere `v_rel_b_m_s`.
    /// Zero for zero speed or non-finite input.
    ///
    /// ```
    /// use adcs_sim::torques::aero_facets::FacetDrag;
    /// use nalgebra::Vector3;
    /// let b = FacetDrag::cuboid(0.3, 0.1, 0.1, Vector3::new(-0.02, 0.0, 0.0), 2.0).unwrap();
    /// let w = b.wrench(1e-12, &Vector3::new(7000.0, 0.0, 0.0));
    /// assert!((w.force_b_n.x + 1e-12 * 4.9e7 * 0.01).abs() < 1e-20);
    /// assert!(w.torque_b_nm.norm() < 1e-25);
    /// ```
    pub fn wrench(&self, rho_kg_m3: f64, v_rel_b_m_s: &Vector3<f64>) -> Wrench {
        let v2 = v_rel_b_m_s.norm_squared();
        if v2 <= 0.0 || !v2.is_finite() || !rho_kg_m3.is_finite() {
            return Wrench::default();
        }
        let v_hat = v_rel_b_m_s / v2.sqrt();
        let k = 0.5 * self.c_d * rho_kg_m3 * v2;
        let mut w = Wrench::default();
        for f in &self.facets {
            let c = f.normal_b.dot(&v_hat);
            if c > 0.0 {
                let force = v_hat * (-k * f.area_m2 * c);
                w.force_b_n += force;
                w.torque_b_nm += f.centroid_b_m.cross(&force);
            }
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::torques::aero_box::BoxAero;
    use crate::torques::aero_cylinder::CylinderPanels;

    #[test]
    fn cuboid_equals_seed_a_box() {
        // The facet box with its centre at r_d reproduces [A-u3] for any flow direction (convex box: the
        // exposed faces' first moments are parallel to v̂). Tolerance: rounding (1e-13 relative).
        let rd = Vector3::new(-0.02, 0.002, 0.003);
        let facets = FacetDrag::cuboid(0.3, 0.1, 0.2, rd, 2.2).unwrap();
        let boxm = BoxAero::new(0.3, 0.1, 0.2, 2.2, rd).unwrap();
        for v in [
            Vector3::new(7000.0, 300.0, -200.0),
            Vector3::new(-1000.0, 5000.0, 4000.0),
            Vector3::new(0.0, -7000.0, 1.0),
        ] {
            let w = facets.wrench(3e-12, &v);
            let m = boxm.torque_b(3e-12, &v);
            let f = boxm.force_b(3e-12, &v);
            assert!(
                (w.torque_b_nm - m).norm() < 1e-13 * m.norm().max(1e-30),
                "{v}"
            );
            assert!((w.force_b_n - f).norm() < 1e-13 * f.norm());
        }
    }

    #[test]
    fn faceted_cylinder_approaches_seed_b_first_moment_form() {
        // A 64-sided prism inscribed in the cylinder, plus the two end caps and two panel sides, with
        // c_d = 2 (seed B's inelastic flux ρ|v|² per projected area). The projected width of an N-gon
        // lies between 2R cos(π/N) and 2R, so the side term agrees with (B-u5) within 1 − cos(π/64) =
        // 1.2e-3 of itself; the end caps are the prism's regular 64-gons, of area (N/2)R² sin(2π/N), which
        // is 1.6e-3 below πR². The prism is a closed convex body, so its exposed facets' first moment
        // equals the shadow's, centred on the axis at z_c, which is what (B-u5) uses.
        let (r, l, sb, zc, zb) = (1.3, 5.0, 33.0, 0.3, -1.0);
        let n = 64;
        let side = 2.0 * r * (core::f64::consts::PI / n as f64).sin();
        let cap = 0.5 * n as f64 * r * r * (2.0 * core::f64::consts::PI / n as f64).sin();
        let mut facets = Vec::new();
        for k in 0..n {
            let a = (k as f64 + 0.5) * 2.0 * core::f64::consts::PI / n as f64;
            let nrm = Vector3::new(0.0, a.cos(), a.sin());
            let apothem = r * (core::f64::consts::PI / n as f64).cos();
            facets.push(Facet {
                area_m2: side * l,
                normal_b: nrm,
                centroid_b_m: Vector3::new(zc, 0.0, 0.0) + nrm * apothem,
            });
        }
        for s in [1.0, -1.0] {
            facets.push(Facet {
                area_m2: cap,
                normal_b: Vector3::new(s, 0.0, 0.0),
                centroid_b_m: Vector3::new(zc + s * l / 2.0, 0.0, 0.0),
            });
            // Each panel side: half the total area S_b faces ±x₂ (the plates are thin; (B-u5) counts S_b|v₂|).
            facets.push(Facet {
                area_m2: sb,
                normal_b: Vector3::new(0.0, s, 0.0),
                centroid_b_m: Vector3::new(zb, 0.0, 0.0),
            });
        }
        let model = FacetDrag::new(facets, 2.0).unwrap();
        let seed_b = CylinderPanels::new(r, l, sb, zc, zb).unwrap();
        for v in [
            Vector3::new(2000.0, 6000.0, 3000.0),
            Vector3::new(-5000.0, 1000.0, -5000.0),
            Vector3::new(100.0, -7500.0, 10.0),
        ] {
            let w = model.wrench(1e-12, &v);
            let m = seed_b.torque_b(1e-12, &v);
            // Tolerance: the torque is ρ v × (ΔP₁ x̂) with |ΔP₁| ≤ 1.2e-3 of the side term plus 1.6e-3 of
            // the cap term of (B-u5); bounded by 2e-3 of their sum, times ρ|v|.
            let cyl = core::f64::consts::PI * zc.abs() * r * r * v.x.abs()
                + 2.0 * zc.abs() * r * l * (v.y * v.y + v.z * v.z).sqrt();
            let tol = 2e-3 * 1e-12 * v.norm() * cyl;
            let err = (w.torque_b_nm - m).norm();
            assert!(err < tol, "{v}: {} vs {m}", w.torque_b_nm);
            // ...and the comparison can fail: the error is well above rounding, the torque well above tol.
            assert!(err > 1e-6 * tol && m.norm() > 10.0 * tol);
        }
    }

    #[test]
    fn hidden_facets_get_nothing_and_degenerate_input_is_zero() {
        let f = Facet {
            area_m2: 1.0,
            normal_b: Vector3::x(),
            centroid_b_m: Vector3::new(0.0, 1.0, 0.0),
        };
        let m = FacetDrag::new(vec![f], 2.0).unwrap();
        assert_eq!(
            m.wrench(1.0, &Vector3::new(-1.0, 0.0, 0.0)),
            Wrench::default()
        );
        assert_eq!(m.wrench(1.0, &Vector3::zeros()), Wrench::default());
        assert_eq!(m.wrench(f64::NAN, &Vector3::x()), Wrench::default());
        // Facing: F = −½·2·1·1·1·x̂ at (0,1,0): torque (0,1,0) × (−1,0,0) = (0,0,1).
        let w = m.wrench(1.0, &Vector3::x());
        assert_eq!(w.torque_b_nm, Vector3::new(0.0, 0.0, 1.0));
    }
}
