//! Run-health checks of the closed loop: re-entry below a floor altitude, and runaway of the truth
//! integration (non-finite state, a body rate above a physical bound, orbital energy growing without a
//! source). A failed check ends the run with [`HealthError`], which names the time and the reason.
//!
//! - Re-entry: geodetic (WGS-84) altitude below [`REENTRY_FLOOR_M`]. Below about 80 km the free-molecular
//!   aerodynamics and the density models of the simulator no longer hold and the orbit decays within
//!   minutes, so the run has no meaning past it.
//! - Body rate: |ω| above [`MAX_BODY_RATE_DEG_S`] (5 revolutions per second). Physically, a small
//!   satellite's tip-off and tumbling rates are tens of °/s, and the strongest torque in the simulator,
//!   the aerodynamic one of a box weathervaning through 100 km towards re-entry, drives a 3U to a few
//!   hundred °/s; nothing it models brings a spacecraft to 1800 °/s. Numerically, the truth attitude is
//!   integrated in RK4 substeps of at most 0.1 s: at 1800 °/s a substep turns the body by π rad, beyond
//!   RK4's stability limit for rotation (|λ h| ≤ 2.8), so the state there is an artefact of the
//!   integration, not a motion of the spacecraft.
//! - Orbital energy: the specific energy `E = v²/2 − μ/r + (μ/r) J₂ (R/r)² P₂(z/r)` (the potential of the
//!   truth's point-mass + J2 gravity, z along the pole of the axes the J2 term is evaluated in) is
//!   conserved by gravity and only lowered by drag (the drag force opposes the air-relative velocity, and
//!   its power `F·v` is negative while |ω⊕ × r| < |v|, i.e. on any orbit). A rise of more than
//!   [`ENERGY_RISE_TOL`] · |E| above the lowest value seen is energy without a source: the integration
//!   is unstable. The RK4 energy error of the truth orbit at 0.1 s steps is many orders below it.

use crate::frames::{WGS84_A_M, geodetic_from_ecef};
use crate::orbit::{J2, MU_EARTH_M3_S2, R_EARTH_M};
use nalgebra::Vector3;

/// Geodetic altitude below which the run ends as a re-entry (m).
pub const REENTRY_FLOOR_M: f64 = 80e3;
/// Body rate above which the integration is declared a runaway (deg/s).
pub const MAX_BODY_RATE_DEG_S: f64 = 1800.0;
/// Relative rise of the orbital energy above its running minimum declared a runaway.
pub const ENERGY_RISE_TOL: f64 = 1e-6;

/// Why the run was ended.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HealthError {
    /// The spacecraft fell below the re-entry floor.
    #[error(
        "re-entry at t = {t_s:.1} s: geodetic altitude {altitude_km:.1} km is below the floor of {floor_km:.0} km"
    )]
    Reentry {
        /// Time, s.
        t_s: f64,
        /// Geodetic altitude, km.
        altitude_km: f64,
        /// The floor, km.
        floor_km: f64,
    },
    /// The truth integration ran away.
    #[error("runaway of the truth integration at t = {t_s:.1} s: {reason}")]
    Runaway {
        /// Time, s.
        t_s: f64,
        /// What was seen.
        reason: String,
    },
}

/// Specific orbital energy (J/kg) with the point-mass, or point-mass + J2, potential; `r_m` with z along
/// the pole the J2 term uses.
///
/// ```
/// use adcs_sim::guard::orbital_energy_j_kg;
/// use adcs_sim::orbit::MU_EARTH_M3_S2;
/// use nalgebra::Vector3;
/// // Circular orbit: E = −μ / 2r.
/// let r = 7e6;
/// let e = orbital_energy_j_kg(&Vector3::new(r, 0.0, 0.0), &Vector3::new(0.0, (MU_EARTH_M3_S2 / r).sqrt(), 0.0), false);
/// assert!((e + MU_EARTH_M3_S2 / (2.0 * r)).abs() < 1e-6);
/// ```
pub fn orbital_energy_j_kg(r_m: &Vector3<f64>, v_m_s: &Vector3<f64>, j2: bool) -> f64 {
    energy_with_mu(MU_EARTH_M3_S2, r_m, v_m_s, j2)
}

/// [`orbital_energy_j_kg`] about a centre of gravitational parameter `mu_m3_s2`.
fn energy_with_mu(mu_m3_s2: f64, r_m: &Vector3<f64>, v_m_s: &Vector3<f64>, j2: bool) -> f64 {
    let r = r_m.norm();
    let mut u = -mu_m3_s2 / r;
    if j2 {
        let s2 = r_m.z * r_m.z / (r * r);
        u += mu_m3_s2 / r * J2 * (R_EARTH_M / r).powi(2) * 0.5 * (3.0 * s2 - 1.0);
    }
    0.5 * v_m_s.norm_squared() + u
}

/// The checks of one run.
#[derive(Debug, Clone)]
pub struct RunGuard {
    j2: bool,
    mu_m3_s2: f64,
    floor_m: f64,
    max_rate_rad_s: f64,
    energy_min_j_kg: f64,
}

impl RunGuard {
    /// Guard for a run starting at `r_i_m`, `v_i_m_s`, with the point-mass (+ J2 if `j2`) gravity.
    pub fn new(r_i_m: &Vector3<f64>, v_i_m_s: &Vector3<f64>, j2: bool) -> Self {
        Self {
            j2,
            mu_m3_s2: MU_EARTH_M3_S2,
            floor_m: REENTRY_FLOOR_M,
            max_rate_rad_s: MAX_BODY_RATE_DEG_S.to_radians(),
            energy_min_j_kg: orbital_energy_j_kg(r_i_m, v_i_m_s, j2),
        }
    }

    /// The same guard for a gravity of parameter `mu_m3_s2` (the scenario's `orbit.mu_m3_s2`) instead of
    /// [`MU_EARTH_M3_S2`], starting at `r_i_m`, `v_i_m_s`.
    pub fn with_mu(mut self, mu_m3_s2: f64, r_i_m: &Vector3<f64>, v_i_m_s: &Vector3<f64>) -> Self {
        self.mu_m3_s2 = mu_m3_s2;
        self.energy_min_j_kg = energy_with_mu(mu_m3_s2, r_i_m, v_i_m_s, self.j2);
        self
    }

    /// Re-entry check from the Earth-fixed position `r_e_m` at time `t_s`.
    ///
    /// ```
    /// use adcs_sim::guard::{RunGuard, HealthError};
    /// use nalgebra::Vector3;
    /// let r = Vector3::new(6.7e6, 0.0, 0.0);
    /// let g = RunGuard::new(&r, &Vector3::new(0.0, 7.7e3, 0.0), true);
    /// assert!(g.check_altitude(0.0, &r).is_ok());
    /// assert!(matches!(g.check_altitude(5.0, &Vector3::new(6.45e6, 0.0, 0.0)), Err(HealthError::Reentry { .. })));
    /// ```
    pub fn check_altitude(&self, t_s: f64, r_e_m: &Vector3<f64>) -> Result<(), HealthError> {
        if self.clear_of_floor(r_e_m.norm()) {
            return Ok(());
        }
        let alt = geodetic_from_ecef(r_e_m).alt_m;
        // A non-finite position is a runaway, reported by `check_state`.
        if alt < self.floor_m {
            return Err(HealthError::Reentry {
                t_s,
                altitude_km: alt / 1e3,
                floor_km: self.floor_m / 1e3,
            });
        }
        Ok(())
    }

    /// Whether a spacecraft at distance `r_m` from the Earth's centre is certainly above the re-entry
    /// floor, without the geodetic conversion: every point of the WGS-84 ellipsoid lies within its
    /// equatorial radius `a` of the centre, so the geodetic altitude (the distance to the ellipsoid) is at
    /// least `r − a`. The 1 km margin covers the rounding of both sides many times over; below it
    /// [`Self::check_altitude`] converts. A non-finite `r_m` is not clear.
    ///
    /// ```
    /// use adcs_sim::guard::RunGuard;
    /// use nalgebra::Vector3;
    /// let g = RunGuard::new(&Vector3::new(6.7e6, 0.0, 0.0), &Vector3::new(0.0, 7.7e3, 0.0), true);
    /// assert!(g.clear_of_floor(6_378_137.0 + 400e3));
    /// assert!(!g.clear_of_floor(6_378_137.0 + 80.5e3)); // the polar radius is 21 km shorter
    /// assert!(!g.clear_of_floor(f64::NAN));
    /// ```
    #[inline]
    pub fn clear_of_floor(&self, r_m: f64) -> bool {
        r_m - WGS84_A_M >= self.floor_m + 1e3
    }

    /// Runaway checks on the truth state after a step ending at `t_s`: attitude, rate, position and
    /// velocity finite, |ω| within the bound, orbital energy not rising.
    ///
    /// ```
    /// use adcs_sim::guard::{RunGuard, HealthError};
    /// use nalgebra::{Quaternion, Vector3};
    /// let (r, v) = (Vector3::new(6.7e6, 0.0, 0.0), Vector3::new(0.0, 7.7e3, 0.0));
    /// let mut g = RunGuard::new(&r, &v, true);
    /// let q = Quaternion::identity();
    /// assert!(g.check_state(1.0, &q, &Vector3::new(0.0, 0.0, 0.1), &r, &v).is_ok());
    /// assert!(g.check_state(2.0, &q, &Vector3::new(0.0, 0.0, 32.0), &r, &v).is_err()); // 1833 deg/s
    /// assert!(g.check_state(3.0, &q, &Vector3::zeros(), &r, &(v * 1.001)).is_err()); // energy from nowhere
    /// ```
    pub fn check_state(
        &mut self,
        t_s: f64,
        q_ib: &nalgebra::Quaternion<f64>,
        omega_ib_b: &Vector3<f64>,
        r_i_m: &Vector3<f64>,
        v_i_m_s: &Vector3<f64>,
    ) -> Result<(), HealthError> {
        // The sum is finite only if every term is (an infinity or a NaN propagates); a finite state
        // whose sum overflows takes the component-wise test.
        let sum = q_ib.coords.sum() + omega_ib_b.sum() + r_i_m.sum() + v_i_m_s.sum();
        let finite = sum.is_finite()
            || q_ib.coords.iter().all(|c| c.is_finite())
                && adcs_core::math::vector::all_finite(omega_ib_b)
                && adcs_core::math::vector::all_finite(r_i_m)
                && adcs_core::math::vector::all_finite(v_i_m_s);
        if !finite {
            return Err(HealthError::Runaway {
                t_s,
                reason: "non-finite truth state".into(),
            });
        }
        let w = omega_ib_b.norm();
        if w > self.max_rate_rad_s {
            return Err(HealthError::Runaway {
                t_s,
                reason: format!(
                    "body rate {:.4e} deg/s above the physical bound of {MAX_BODY_RATE_DEG_S} deg/s",
                    w.to_degrees()
                ),
            });
        }
        let e = energy_with_mu(self.mu_m3_s2, r_i_m, v_i_m_s, self.j2);
        let rise = e - self.energy_min_j_kg;
        // A NaN energy (not possible after the finiteness check) would also fail here.
        if rise.is_nan() || rise > ENERGY_RISE_TOL * self.energy_min_j_kg.abs() {
            return Err(HealthError::Runaway {
                t_s,
                reason: format!(
                    "orbital energy rose by {rise:.4e} J/kg with no source (drag only removes energy)"
                ),
            });
        }
        self.energy_min_j_kg = self.energy_min_j_kg.min(e);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit::gravity::accel_point_mass_j2;
    use crate::orbit::integrator::rk4_step;
    use nalgebra::SVector;

    #[test]
    fn the_distance_shortcut_agrees_with_the_geodetic_check() {
        // Points from 60 km to 420 km at every 5° of latitude: wherever `clear_of_floor` skips the
        // conversion the geodetic altitude is above the floor (the bound `h ≥ r − a`), and the check's
        // outcome is the comparison of the geodetic altitude with the floor either way. At the equator
        // the shortcut must start within the 1 km margin above the floor (it is not vacuous).
        let g = RunGuard::new(
            &Vector3::new(6.7e6, 0.0, 0.0),
            &Vector3::new(0.0, 7.7e3, 0.0),
            false,
        );
        let mut skipped_at_equator_from = f64::INFINITY;
        for lat_deg in (-18..=18).map(|k| f64::from(k) * 5.0) {
            for alt_km in (60..=420).map(f64::from) {
                let geo = crate::frames::Geodetic {
                    lat_rad: lat_deg.to_radians(),
                    lon_rad: 0.3,
                    alt_m: alt_km * 1e3,
                };
                let r_e = crate::frames::ecef_from_geodetic(&geo);
                let alt = geodetic_from_ecef(&r_e).alt_m;
                if g.clear_of_floor(r_e.norm()) {
                    assert!(alt >= REENTRY_FLOOR_M, "{lat_deg}° {alt_km} km");
                    if lat_deg == 0.0 {
                        skipped_at_equator_from = skipped_at_equator_from.min(alt_km);
                    }
                }
                assert_eq!(
                    g.check_altitude(0.0, &r_e).is_ok(),
                    alt >= REENTRY_FLOOR_M,
                    "{lat_deg}° {alt_km} km"
                );
            }
        }
        // 81 km is the margin's edge, where the rounding of |r| decides; 82 km is past it.
        assert!(skipped_at_equator_from <= 82.0, "{skipped_at_equator_from}");
    }

    #[test]
    fn j2_energy_is_conserved_by_the_j2_orbit() {
        // The energy with the J2 potential is an integral of the point-mass + J2 motion: over 5000 s of
        // RK4 at 1 s steps on a 400 km, 51.6° orbit it stays within the integrator's error, while the
        // point-mass energy alone swings by ~J2 (R/r)² ≈ 1e-3 relative. Tolerance: 1e-9, far inside
        // ENERGY_RISE_TOL (which would fire on a healthy orbit if J2 were left out of the potential).
        let r0 = 6.778e6;
        let inc = 51.6f64.to_radians();
        let v0 = (MU_EARTH_M3_S2 / r0).sqrt();
        let mut y = SVector::<f64, 6>::new(r0, 0.0, 0.0, 0.0, v0 * inc.cos(), v0 * inc.sin());
        let energy = |y: &SVector<f64, 6>, j2| {
            orbital_energy_j_kg(
                &Vector3::new(y[0], y[1], y[2]),
                &Vector3::new(y[3], y[4], y[5]),
                j2,
            )
        };
        let e0 = energy(&y, true);
        let (mut worst, mut worst_pm) = (0.0f64, 0.0f64);
        let e0_pm = energy(&y, false);
        let mut f = |_t: f64, y: &SVector<f64, 6>| {
            let a = accel_point_mass_j2(
                &Vector3::new(y[0], y[1], y[2]),
                MU_EARTH_M3_S2,
                R_EARTH_M,
                J2,
            );
            SVector::<f64, 6>::new(y[3], y[4], y[5], a.x, a.y, a.z)
        };
        for k in 0..5_000 {
            y = rk4_step(&mut f, f64::from(k), &y, 1.0);
            worst = worst.max(((energy(&y, true) - e0) / e0).abs());
            worst_pm = worst_pm.max(((energy(&y, false) - e0_pm) / e0_pm).abs());
        }
        assert!(worst < 1e-9, "{worst}");
        assert!(worst_pm > 1e-4, "{worst_pm}");
    }

    #[test]
    fn guard_flags_each_reason() {
        let (r, v) = (
            Vector3::new(6.778e6, 0.0, 0.0),
            Vector3::new(0.0, 7.67e3, 0.0),
        );
        let q = nalgebra::Quaternion::identity();
        let mut g = RunGuard::new(&r, &v, true);
        // Slower (drag) is fine; a NaN anywhere is not.
        assert!(
            g.check_state(1.0, &q, &Vector3::zeros(), &r, &(v * 0.999))
                .is_ok()
        );
        let e = g
            .check_state(2.0, &q, &Vector3::new(f64::NAN, 0.0, 0.0), &r, &v)
            .unwrap_err();
        assert!(e.to_string().contains("non-finite"), "{e}");
        // Just under / just over the rate bound.
        let w = MAX_BODY_RATE_DEG_S.to_radians();
        let mut g = RunGuard::new(&r, &v, true);
        assert!(
            g.check_state(1.0, &q, &Vector3::new(0.0, w * 0.999, 0.0), &r, &v)
                .is_ok()
        );
        assert!(
            g.check_state(1.0, &q, &Vector3::new(0.0, w * 1.001, 0.0), &r, &v)
                .is_err()
        );
        // Energy: after a drag loss, returning to the initial energy is a rise without a source.
        let mut g = RunGuard::new(&r, &v, true);
        assert!(
            g.check_state(1.0, &q, &Vector3::zeros(), &r, &(v * 0.99))
                .is_ok()
        );
        let e = g
            .check_state(2.0, &q, &Vector3::zeros(), &r, &v)
            .unwrap_err();
        assert!(e.to_string().contains("energy"), "{e}");
        // Re-entry just below the floor on the equator (geodetic = geocentric − 6378.137 km there).
        let g = RunGuard::new(&r, &v, true);
        let a = crate::frames::WGS84_A_M;
        assert!(
            g.check_altitude(0.0, &Vector3::new(a + 80.1e3, 0.0, 0.0))
                .is_ok()
        );
        assert!(
            g.check_altitude(0.0, &Vector3::new(a + 79.9e3, 0.0, 0.0))
                .is_err()
        );
    }
}
