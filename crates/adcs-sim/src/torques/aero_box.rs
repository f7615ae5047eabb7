//! Aerodynamic torque of a box CubeSat in free-molecular, absolutely inelastic flow: seed A eq. (1), [A-u1]
//! and [A-u3] (DIGEST A.4).
//!
//! The force is pure drag, `F = −c₀ q S_x S̃ v̂`, with `q = ½ρV²`, `v̂` the direction of the velocity of the
//! centre of mass relative to the atmosphere (body axes), `S_x = l_y l_z` the smallest face and the
//! projected-area ratio `S̃ = |v̂_x| + (l_x/l_y)|v̂_y| + (l_x/l_z)|v̂_z|`, which in seed A's angles
//! (`v̂ = (b₁₁, b₂₁, b₃₁) = (cos α, sin α sin φ, sin α cos φ)`) is eq. (1). The force acts at the centre of
//! pressure `r_d = (x_d, y_d, z_d)` (the geometric centre, relative to the centre of mass), so
//! `M_a = r_d × F = −c₀ q S_x S̃ (r_d × v̂)`, the vector form of [A-u3].
//!
//! The centre of pressure of a convex box in this flow is its geometric centre for every attitude
//! (the first moments of the exposed faces sum to a vector parallel to `v̂`); the facet model
//! ([`super::aero_facets`]) confirms this in its tests.

use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::{Matrix3, Vector3};

/// Seed A's design drag coefficient `c₀ = 2.2` ([A-u4]; 2 to 3 depending on gas and surface).
pub const C0_SEED_A: f64 = 2.2;

/// Box-shaped satellite: dimensions, drag coefficient and centre-of-pressure offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxAero {
    /// Drag coefficient `c₀` referred to the projected area and `q = ½ρV²`.
    pub c0: f64,
    /// Characteristic area `S_x = l_y l_z` (m²).
    pub s_x_m2: f64,
    /// `l_x / l_y`.
    pub lx_over_ly: f64,
    /// `l_x / l_z`.
    pub lx_over_lz: f64,
    /// Centre of pressure relative to the centre of mass, body axes (m).
    pub r_cp_b_m: Vector3<f64>,
}

impl BoxAero {
    /// Box of edge lengths `l_x, l_y, l_z` (m) along body x, y, z.
    ///
    /// ```
    /// use adcs_sim::torques::aero_box::{BoxAero, C0_SEED_A};
    /// use nalgebra::Vector3;
    /// let b = BoxAero::new(0.3, 0.1, 0.1, C0_SEED_A, Vector3::new(-0.02, 0.0, 0.0)).unwrap();
    /// assert!((b.lx_over_ly - 3.0).abs() < 1e-15 && (b.s_x_m2 - 0.01).abs() < 1e-17);
    /// assert!(BoxAero::new(0.3, 0.0, 0.1, 2.2, Vector3::zeros()).is_err());
    /// ```
    pub fn new(
        lx_m: f64,
        ly_m: f64,
        lz_m: f64,
        c0: f64,
        r_cp_b_m: Vector3<f64>,
    ) -> Result<Self, ConfigError> {
        check::positive(lx_m, "lx_m")?;
        check::positive(ly_m, "ly_m")?;
        check::positive(lz_m, "lz_m")?;
        check::positive(c0, "c0")?;
        if !adcs_core::math::vector::all_finite(&r_cp_b_m) {
            return Err(ConfigError::NonFinite("r_cp_b_m"));
        }
        Ok(Self {
            c0,
            s_x_m2: ly_m * lz_m,
            lx_over_ly: lx_m / ly_m,
            lx_over_lz: lx_m / lz_m,
            r_cp_b_m,
        })
    }

    /// Square cross-section ([A-u1]): characteristic area `S_x` and `k_s = l_x/l_y = l_x/l_z`.
    ///
    /// ```
    /// use adcs_sim::torques::aero_box::BoxAero;
    /// use nalgebra::Vector3;
    /// let b = BoxAero::square(0.01, 3.0, 2.2, Vector3::zeros()).unwrap();
    /// assert_eq!(b.area_ratio(&Vector3::new(0.0, 1.0, 0.0)), 3.0);
    /// ```
    pub fn square(
        s_x_m2: f64,
        k_s: f64,
        c0: f64,
        r_cp_b_m: Vector3<f64>,
    ) -> Result<Self, ConfigError> {
        check::positive(s_x_m2, "s_x_m2")?;
        check::positive(k_s, "k_s")?;
        check::positive(c0, "c0")?;
        if !adcs_core::math::vector::all_finite(&r_cp_b_m) {
            return Err(ConfigError::NonFinite("r_cp_b_m"));
        }
        Ok(Self {
            c0,
            s_x_m2,
            lx_over_ly: k_s,
            lx_over_lz: k_s,
            r_cp_b_m,
        })
    }

    /// Projected-area ratio `S̃` for a unit flow direction `v_hat_b` (body axes).
    ///
    /// ```
    /// use adcs_sim::torques::aero_box::BoxAero;
    /// use nalgebra::Vector3;
    /// let b = BoxAero::new(0.3, 0.1, 0.2, 2.2, Vector3::zeros()).unwrap();
    /// assert_eq!(b.area_ratio(&Vector3::new(-1.0, 0.0, 0.0)), 1.0);
    /// ```
    #[inline]
    pub fn area_ratio(&self, v_hat_b: &Vector3<f64>) -> f64 {
        v_hat_b.x.abs() + self.lx_over_ly * v_hat_b.y.abs() + self.lx_over_lz * v_hat_b.z.abs()
    }

    /// Drag force (N, body axes) for density `rho_kg_m3` and the velocity of the centre of mass relative to
    /// the atmosphere `v_rel_b_m_s`. Zero for zero speed or non-finite input.
    ///
    /// ```
    /// use adcs_sim::torques::aero_box::BoxAero;
    /// use nalgebra::Vector3;
    /// let b = BoxAero::new(0.3, 0.1, 0.1, 2.0, Vector3::zeros()).unwrap();
    /// let f = b.force_b(1e-12, &Vector3::new(7000.0, 0.0, 0.0));
    /// assert!((f.x + 2.0 * 0.5e-12 * 7000.0_f64.powi(2) * 0.01).abs() < 1e-20);
    /// ```
    #[inline]
    pub fn force_b(&self, rho_kg_m3: f64, v_rel_b_m_s: &Vector3<f64>) -> Vector3<f64> {
        let v2 = v_rel_b_m_s.norm_squared();
        if v2 <= 0.0 || !v2.is_finite() || !rho_kg_m3.is_finite() {
            return Vector3::zeros();
        }
        let v = v2.sqrt();
        let v_hat = v_rel_b_m_s / v;
        let q = 0.5 * rho_kg_m3 * v2;
        -v_hat * (self.c0 * q * self.s_x_m2 * self.area_ratio(&v_hat))
    }

    /// Aerodynamic torque about the centre of mass (N·m, body axes): `r_d × F` ([A-u3]).
    ///
    /// ```
    /// use adcs_sim::torques::aero_box::BoxAero;
    /// use nalgebra::Vector3;
    /// // CoP behind the CoM (x_d < 0): a yawed flow produces a torque turning x back into the flow.
    /// let b = BoxAero::square(0.01, 3.0, 2.2, Vector3::new(-0.02, 0.0, 0.0)).unwrap();
    /// let m = b.torque_b(1e-12, &Vector3::new(7000.0, 700.0, 0.0));
    /// assert!(m.z > 0.0);
    /// ```
    #[inline]
    pub fn torque_b(&self, rho_kg_m3: f64, v_rel_b_m_s: &Vector3<f64>) -> Vector3<f64> {
        self.r_cp_b_m.cross(&self.force_b(rho_kg_m3, v_rel_b_m_s))
    }
}

/// Seed A eq. (1): `S̃(α_n, φ) = |cos α_n| + sin α_n (l_x/l_y |sin φ| + l_x/l_z |cos φ|)`, for
/// `α_n ∈ [0, π]`.
///
/// ```
/// use adcs_sim::torques::aero_box::projected_area_ratio;
/// let k = projected_area_ratio(core::f64::consts::FRAC_PI_2, core::f64::consts::FRAC_PI_4, 3.0, 3.0);
/// assert!((k - 3.0 * 2f64.sqrt()).abs() < 1e-14);
/// ```
pub fn projected_area_ratio(alpha_n: f64, phi: f64, lx_over_ly: f64, lx_over_lz: f64) -> f64 {
    let (sa, ca) = alpha_n.sin_cos();
    let (sf, cf) = phi.sin_cos();
    ca.abs() + sa * (lx_over_ly * sf.abs() + lx_over_lz * cf.abs())
}

/// Seed A [A-u3] as printed: `c0_q_sx_stilde = c₀ q S_x S̃`, CoP offset `r_d` and seed A's `b` (trajectory
/// → body, velocity direction in column 1).
///
/// ```
/// use adcs_sim::torques::aero_box::seed_a_components;
/// use nalgebra::{Matrix3, Vector3};
/// let m = seed_a_components(1.0, &Vector3::new(0.0, 0.0, 0.1), &Matrix3::identity());
/// assert_eq!(m, Vector3::new(0.0, -0.1, 0.0));
/// ```
pub fn seed_a_components(
    c0_q_sx_stilde: f64,
    r_d_m: &Vector3<f64>,
    b: &Matrix3<f64>,
) -> Vector3<f64> {
    let (xd, yd, zd) = (r_d_m.x, r_d_m.y, r_d_m.z);
    let (b11, b21, b31) = (b.m11, b.m21, b.m31);
    let k = -c0_q_sx_stilde;
    Vector3::new(
        k * (yd * b31 - zd * b21),
        k * (zd * b11 - xd * b31),
        k * (xd * b21 - yd * b11),
    )
}

/// Seed A's box torque written with its own matrix: convenience used by the seed A analyses. Returns
/// `(S̃, M_a)` for attitude matrix `b` (trajectory → body), dynamic pressure `q_pa`.
///
/// ```
/// use adcs_sim::torques::aero_box::{seed_a_torque, BoxAero};
/// use nalgebra::{Matrix3, Vector3};
/// let b = BoxAero::square(0.01, 3.0, 2.2, Vector3::new(-0.02, 0.0, 0.0)).unwrap();
/// let (s, m) = seed_a_torque(&b, 1.0, &Matrix3::identity());
/// assert_eq!((s, m), (1.0, Vector3::zeros()));
/// ```
pub fn seed_a_torque(aero: &BoxAero, q_pa: f64, b: &Matrix3<f64>) -> (f64, Vector3<f64>) {
    let v_hat = Vector3::new(b.m11, b.m21, b.m31);
    let s = aero.area_ratio(&v_hat);
    (
        s,
        seed_a_components(aero.c0 * q_pa * aero.s_x_m2 * s, &aero.r_cp_b_m, b),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4};

    // DIGEST Part E item 1: projected-area identities. Tolerance: rounding of sin/cos (1e-15).
    #[test]
    fn area_identities() {
        let (ky, kz) = (3.0, 1.5); // 6U-like: l_x = 0.3, l_y = 0.1, l_z = 0.2
        for phi in [0.0, 0.3, 1.0, 2.5, -1.2] {
            assert!((projected_area_ratio(0.0, phi, ky, kz) - 1.0).abs() < 1e-15);
        }
        assert!((projected_area_ratio(FRAC_PI_2, 0.0, ky, kz) - kz).abs() < 1e-15);
        assert!((projected_area_ratio(FRAC_PI_2, FRAC_PI_2, ky, kz) - ky).abs() < 1e-15);
        let sq = projected_area_ratio(FRAC_PI_2, FRAC_PI_4, 3.0, 3.0);
        assert!((sq - 3.0 * 2f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn torque_is_drag_at_cop_with_literal_numbers() {
        // Flow along +x at 7 km/s, ρ = 1e-12: q = 0.5e-12 · 4.9e7 = 2.45e-5 Pa; F_x = −2.2 q 0.01.
        let b = BoxAero::square(0.01, 3.0, 2.2, Vector3::new(-0.02, 0.002, 0.003)).unwrap();
        let f = b.force_b(1e-12, &Vector3::new(7000.0, 0.0, 0.0));
        let fx = -2.2 * 2.45e-5 * 0.01;
        assert!((f.x - fx).abs() < 1e-15 * fx.abs() * 10.0);
        let m = b.torque_b(1e-12, &Vector3::new(7000.0, 0.0, 0.0));
        // r × F with F = (fx, 0, 0): (0, z fx, −y fx).
        assert!((m - Vector3::new(0.0, 0.003 * fx, -0.002 * fx)).norm() < 1e-14 * fx.abs());
    }

    #[test]
    fn zero_and_non_finite_flow_give_zero() {
        let b = BoxAero::square(0.01, 3.0, 2.2, Vector3::new(-0.02, 0.0, 0.0)).unwrap();
        assert_eq!(b.torque_b(1e-12, &Vector3::zeros()), Vector3::zeros());
        assert_eq!(b.torque_b(f64::NAN, &Vector3::x()), Vector3::zeros());
        assert_eq!(
            b.torque_b(1e-12, &Vector3::new(f64::INFINITY, 0.0, 0.0)),
            Vector3::zeros()
        );
    }

    #[test]
    fn rejects_bad_config() {
        assert_eq!(
            BoxAero::new(0.3, 0.1, 0.1, f64::NAN, Vector3::zeros()),
            Err(ConfigError::NonFinite("c0"))
        );
        assert!(BoxAero::square(0.01, -3.0, 2.2, Vector3::zeros()).is_err());
    }
}
