//! Centred dipole geomagnetic field models from the IGRF-14 degree-1 Gauss coefficients g₁⁰, g₁¹, h₁¹.
//!
//! The degree-1 term of the IGRF potential `V = a Σ (a/r)^(n+1) Σ (g cos mφ + h sin mφ) Pₙᵐ(cos θ)`
//! (Schmidt semi-normalized) is the potential of a dipole at the Earth's centre,
//! `V₁ = a³ (m·r)/r³` with `m = (g₁¹, h₁¹, g₁⁰)` in Earth-fixed axes, so
//!
//! `B(r) = (a/r)³ [3 (m·r̂) r̂ − m]` (nT when g, h are in nT), a = 6371.2 km (IGRF reference radius).
//!
//! - [`DipoleModel::tilted`]: the centred tilted dipole, all three coefficients.
//! - [`DipoleModel::axial`]: the centred axial (“straight”) dipole, g₁⁰ only — DIGEST B.7's comparison case.
//!
//! Coefficients: IGRF-14 (IAGA Working Group V-MOD, 2024, doi:10.5281/zenodo.14012302) at its 5-year epochs
//! 2000–2025 (DGRF to 2020, IGRF 2025) and the 2030 extrapolation by its secular variation; linear in time
//! between epochs, as the IGRF prescribes; clamped outside 2000–2030.

use crate::time::Epoch;
use nalgebra::Vector3;

/// IGRF reference radius a (m).
pub const IGRF_RADIUS_M: f64 = 6_371_200.0;

/// (decimal year, g10, g11, h11) in nT, IGRF-14 `.shc` file, degree-1 rows.
const IGRF14_DEGREE1: [(f64, f64, f64, f64); 7] = [
    (2000.0, -29_619.4, -1_728.2, 5_186.1),
    (2005.0, -29_554.63, -1_669.05, 5_077.99),
    (2010.0, -29_496.57, -1_586.42, 4_944.26),
    (2015.0, -29_441.46, -1_501.77, 4_795.99),
    (2020.0, -29_403.41, -1_451.37, 4_653.35),
    (2025.0, -29_350.0, -1_410.3, 4_545.5),
    (2030.0, -29_287.0, -1_360.3, 4_438.0),
];

/// Decimal year of an epoch (Julian years of TT from J2000.0 + 2000.0), the IGRF time argument to ~1e-5 yr.
///
/// ```
/// use adcs_sim::{environment::dipole::decimal_year, time::Epoch};
/// assert!((decimal_year(&Epoch::from_tt_seconds_j2000(0.0)) - 2000.0).abs() < 1e-9);
/// ```
pub fn decimal_year(epoch: &Epoch) -> f64 {
    2000.0 + epoch.tt_seconds_j2000() / (365.25 * 86_400.0)
}

/// IGRF-14 (g₁⁰, g₁¹, h₁¹) in nT at a decimal year (linear between the 5-year epochs).
///
/// ```
/// use adcs_sim::environment::dipole::igrf14_degree1;
/// let (g10, _, _) = igrf14_degree1(2015.0);
/// assert_eq!(g10, -29_441.46);
/// ```
pub fn igrf14_degree1(year: f64) -> (f64, f64, f64) {
    let y = year.clamp(2000.0, 2030.0);
    let i = (((y - 2000.0) / 5.0).floor() as usize).min(IGRF14_DEGREE1.len() - 2);
    let (t0, a0, b0, c0) = IGRF14_DEGREE1[i];
    let (t1, a1, b1, c1) = IGRF14_DEGREE1[i + 1];
    let f = (y - t0) / (t1 - t0);
    (a0 + f * (a1 - a0), b0 + f * (b1 - b0), c0 + f * (c1 - c0))
}

/// A centred dipole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DipoleModel {
    /// Dipole vector m = (g₁¹, h₁¹, g₁⁰) in Earth-fixed axes (nT at the reference radius).
    pub m_e_nt: Vector3<f64>,
}

impl DipoleModel {
    /// Centred tilted dipole of IGRF-14 at `epoch`.
    ///
    /// ```
    /// use adcs_sim::{environment::dipole::DipoleModel, time::Epoch};
    /// let d = DipoleModel::tilted(&Epoch::from_utc(2015, 1, 1, 0, 0, 0.0));
    /// // Tilt of the 2015 dipole from the rotation axis: 9.69°.
    /// assert!((d.tilt_rad().to_degrees() - 9.69).abs() < 0.02);
    /// ```
    pub fn tilted(epoch: &Epoch) -> Self {
        let (g10, g11, h11) = igrf14_degree1(decimal_year(epoch));
        Self::from_gauss(g10, g11, h11)
    }

    /// Centred axial dipole (g₁⁰ of IGRF-14 at `epoch` only).
    ///
    /// ```
    /// use adcs_sim::{environment::dipole::DipoleModel, time::Epoch};
    /// assert_eq!(DipoleModel::axial(&Epoch::from_utc(2015, 1, 1, 0, 0, 0.0)).tilt_rad(), 0.0);
    /// ```
    pub fn axial(epoch: &Epoch) -> Self {
        let (g10, _, _) = igrf14_degree1(decimal_year(epoch));
        Self::from_gauss(g10, 0.0, 0.0)
    }

    /// Dipole from Gauss coefficients (nT).
    ///
    /// ```
    /// use adcs_sim::environment::dipole::DipoleModel;
    /// assert_eq!(DipoleModel::from_gauss(-3.0, 1.0, 2.0).m_e_nt, nalgebra::Vector3::new(1.0, 2.0, -3.0));
    /// ```
    pub fn from_gauss(g10: f64, g11: f64, h11: f64) -> Self {
        Self {
            m_e_nt: Vector3::new(g11, h11, g10),
        }
    }

    /// Angle between the dipole axis and the rotation axis (rad).
    pub fn tilt_rad(&self) -> f64 {
        let m = self.m_e_nt;
        (m.x.hypot(m.y)).atan2(m.z.abs())
    }

    /// Field (T) at Earth-fixed position `r_e_m` (m), Earth-fixed components.
    ///
    /// ```
    /// use adcs_sim::environment::dipole::{DipoleModel, IGRF_RADIUS_M};
    /// use nalgebra::Vector3;
    /// let d = DipoleModel::from_gauss(-30_000.0, 0.0, 0.0);
    /// // On the equator at r = a the field points north with |B| = |g10|.
    /// let b = d.field_ecef_t(&Vector3::new(IGRF_RADIUS_M, 0.0, 0.0));
    /// assert!((b - Vector3::new(0.0, 0.0, 30_000e-9)).norm() < 1e-15);
    /// ```
    pub fn field_ecef_t(&self, r_e_m: &Vector3<f64>) -> Vector3<f64> {
        let r = r_e_m.norm();
        let rhat = r_e_m / r;
        let k = (IGRF_RADIUS_M / r).powi(3) * 1e-9;
        (3.0 * self.m_e_nt.dot(&rhat) * rhat - self.m_e_nt) * k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_hits_epochs_and_midpoints() {
        assert_eq!(igrf14_degree1(2010.0), (-29_496.57, -1_586.42, 4_944.26));
        let (g, _, _) = igrf14_degree1(2012.5);
        assert!((g - 0.5 * (-29_496.57 - 29_441.46)).abs() < 1e-9);
        assert_eq!(igrf14_degree1(2030.0).0, -29_287.0);
        assert_eq!(igrf14_degree1(1990.0).0, -29_619.4); // clamped
    }

    #[test]
    fn field_at_pole_is_twice_equatorial() {
        // Axial dipole: |B_pole| = 2 |B_eq| at the same radius, pointing down (into the Earth) in the north.
        let d = DipoleModel::from_gauss(-29_000.0, 0.0, 0.0);
        let r = 7e6;
        let bp = d.field_ecef_t(&Vector3::new(0.0, 0.0, r));
        let be = d.field_ecef_t(&Vector3::new(r, 0.0, 0.0));
        assert!((bp.norm() - 2.0 * be.norm()).abs() < 1e-18);
        assert!(bp.z < 0.0);
    }
}
