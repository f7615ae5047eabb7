//! Classical (Keplerian) orbital elements ↔ Cartesian state, Kepler's equation, two-body propagation.
//!
//! Standard two-body relations (Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed.,
//! algorithms 9 (RV2COE) and 10 (COE2RV)). Elliptic orbits only (0 ≤ e < 1); angles in rad. Circular or
//! equatorial orbits keep their undefined angles at 0 and fold them into the next defined one (argument of
//! latitude or true longitude), so [`KeplerElements::to_state`] ∘ [`KeplerElements::from_state`] is the
//! identity on the state in every case.

use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// Classical elements of an elliptic orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerElements {
    /// Semi-major axis (m).
    pub a_m: f64,
    /// Eccentricity, 0 ≤ e < 1.
    pub e: f64,
    /// Inclination (rad).
    pub i_rad: f64,
    /// Right ascension of the ascending node Ω (rad).
    pub raan_rad: f64,
    /// Argument of perigee ω (rad).
    pub argp_rad: f64,
    /// True anomaly ν (rad).
    pub nu_rad: f64,
}

/// Eccentric anomaly E from mean anomaly M by Newton's method on E − e sin E = M (at most 30 iterations,
/// converged to 1e-15 rad for e < 0.99).
///
/// ```
/// use adcs_sim::orbit::kepler::eccentric_from_mean;
/// let e = eccentric_from_mean(1.0, 0.1);
/// assert!((e - 0.1 * e.sin() - 1.0).abs() < 1e-14);
/// ```
pub fn eccentric_from_mean(mean_rad: f64, e: f64) -> f64 {
    let m = mean_rad.rem_euclid(TAU);
    let mut ea = if e < 0.8 { m } else { PI };
    for _ in 0..30 {
        let d = (ea - e * ea.sin() - m) / (1.0 - e * ea.cos());
        ea -= d;
        if d.abs() < 1e-15 {
            break;
        }
    }
    ea
}

/// True anomaly from eccentric anomaly.
///
/// ```
/// use adcs_sim::orbit::kepler::true_from_eccentric;
/// assert!((true_from_eccentric(std::f64::consts::FRAC_PI_2, 0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// ```
pub fn true_from_eccentric(ea: f64, e: f64) -> f64 {
    2.0 * ((1.0 + e).sqrt() * (ea / 2.0).sin()).atan2((1.0 - e).sqrt() * (ea / 2.0).cos())
}

/// Eccentric anomaly from true anomaly.
///
/// ```
/// use adcs_sim::orbit::kepler::{eccentric_from_true, true_from_eccentric};
/// assert!((eccentric_from_true(true_from_eccentric(2.0, 0.3), 0.3) - 2.0).abs() < 1e-14);
/// ```
pub fn eccentric_from_true(nu: f64, e: f64) -> f64 {
    2.0 * ((1.0 - e).sqrt() * (nu / 2.0).sin()).atan2((1.0 + e).sqrt() * (nu / 2.0).cos())
}

impl KeplerElements {
    /// Elements from apogee and perigee altitudes above `r_ref_m`, with the argument of latitude of
    /// perigee (= ω) and the argument of latitude at epoch `u_rad` (ν = u − ω), as seed B gives them.
    ///
    /// ```
    /// use adcs_sim::orbit::kepler::KeplerElements;
    /// let k = KeplerElements::from_apsides(575.2e3, 546.8e3, 6_378_137.0, 1.13, -0.29, -2.17, 0.0);
    /// assert!((k.a_m - 6_939_137.0).abs() < 1e-6 && (k.e - 0.002_046).abs() < 1e-6);
    /// ```
    pub fn from_apsides(
        apogee_alt_m: f64,
        perigee_alt_m: f64,
        r_ref_m: f64,
        i_rad: f64,
        raan_rad: f64,
        argp_rad: f64,
        u_rad: f64,
    ) -> Self {
        let ra = r_ref_m + apogee_alt_m;
        let rp = r_ref_m + perigee_alt_m;
        Self {
            a_m: 0.5 * (ra + rp),
            e: (ra - rp) / (ra + rp),
            i_rad,
            raan_rad,
            argp_rad,
            nu_rad: u_rad - argp_rad,
        }
    }

    /// Orbital period (s), 2π √(a³/μ).
    ///
    /// ```
    /// use adcs_sim::orbit::{kepler::KeplerElements, MU_EARTH_M3_S2};
    /// let k = KeplerElements { a_m: 6_939_140.0, e: 0.002, i_rad: 1.0, raan_rad: 0.0, argp_rad: 0.0, nu_rad: 0.0 };
    /// assert!((k.period_s(MU_EARTH_M3_S2) - 5752.7).abs() < 0.5);
    /// ```
    pub fn period_s(&self, mu_m3_s2: f64) -> f64 {
        TAU * (self.a_m.powi(3) / mu_m3_s2).sqrt()
    }

    /// Mean motion n = √(μ/a³) (rad/s).
    ///
    /// ```
    /// use adcs_sim::orbit::kepler::KeplerElements;
    /// let k = KeplerElements { a_m: 1.0, e: 0.0, i_rad: 0.0, raan_rad: 0.0, argp_rad: 0.0, nu_rad: 0.0 };
    /// assert_eq!(k.mean_motion_rad_s(4.0), 2.0);
    /// ```
    pub fn mean_motion_rad_s(&self, mu_m3_s2: f64) -> f64 {
        (mu_m3_s2 / self.a_m.powi(3)).sqrt()
    }

    /// Position and velocity in the frame the angles refer to.
    ///
    /// ```
    /// use adcs_sim::orbit::kepler::KeplerElements;
    /// let k = KeplerElements { a_m: 7e6, e: 0.0, i_rad: 0.0, raan_rad: 0.0, argp_rad: 0.0, nu_rad: 0.0 };
    /// let (r, v) = k.to_state(3.986004415e14);
    /// assert!((r.x - 7e6).abs() < 1e-6 && (v.y - (3.986004415e14_f64 / 7e6).sqrt()).abs() < 1e-9);
    /// ```
    pub fn to_state(&self, mu_m3_s2: f64) -> (Vector3<f64>, Vector3<f64>) {
        let p = self.a_m * (1.0 - self.e * self.e);
        let (sn, cn) = self.nu_rad.sin_cos();
        let r = p / (1.0 + self.e * cn);
        let r_pf = Vector3::new(r * cn, r * sn, 0.0);
        let k = (mu_m3_s2 / p).sqrt();
        let v_pf = Vector3::new(-k * sn, k * (self.e + cn), 0.0);
        let rot = perifocal_to_inertial(self.raan_rad, self.i_rad, self.argp_rad);
        (rot * r_pf, rot * v_pf)
    }

    /// Elements of an elliptic state; `None` if the state is not a bound orbit with h ≠ 0.
    ///
    /// ```
    /// use adcs_sim::orbit::kepler::KeplerElements;
    /// let k = KeplerElements { a_m: 7e6, e: 0.1, i_rad: 1.0, raan_rad: 0.5, argp_rad: 2.0, nu_rad: 1.5 };
    /// let (r, v) = k.to_state(3.986004415e14);
    /// let b = KeplerElements::from_state(&r, &v, 3.986004415e14).unwrap();
    /// assert!((b.a_m - 7e6).abs() < 1e-5 && (b.argp_rad - 2.0).abs() < 1e-10);
    /// ```
    pub fn from_state(r: &Vector3<f64>, v: &Vector3<f64>, mu_m3_s2: f64) -> Option<Self> {
        let rn = r.norm();
        let h = r.cross(v);
        let hn = h.norm();
        let energy = 0.5 * v.norm_squared() - mu_m3_s2 / rn;
        if !(energy < 0.0 && hn > 0.0 && rn > 0.0) {
            return None;
        }
        let a_m = -mu_m3_s2 / (2.0 * energy);
        let e_vec = v.cross(&h) / mu_m3_s2 - r / rn;
        let e = e_vec.norm();
        let i_rad = (h.z / hn).clamp(-1.0, 1.0).acos();
        let n = Vector3::z().cross(&h);
        let nn = n.norm();
        const SMALL: f64 = 1e-11;
        let equatorial = nn < SMALL * hn;
        let circular = e < SMALL;
        let raan_rad = if equatorial {
            0.0
        } else {
            n.y.atan2(n.x).rem_euclid(TAU)
        };
        // Reference direction in the orbit plane: node line (or x axis if equatorial).
        let node_dir = if equatorial { Vector3::x() } else { n / nn };
        let hhat = h / hn;
        let in_plane_angle = |w: &Vector3<f64>| -> f64 {
            let y = hhat.cross(&node_dir);
            w.dot(&y).atan2(w.dot(&node_dir)).rem_euclid(TAU)
        };
        let u = in_plane_angle(r);
        let (argp_rad, nu_rad) = if circular {
            (0.0, u)
        } else {
            let w = in_plane_angle(&e_vec);
            (w, (u - w).rem_euclid(TAU))
        };
        Some(Self {
            a_m,
            e,
            i_rad,
            raan_rad,
            argp_rad,
            nu_rad,
        })
    }

    /// Two-body propagation by `dt_s` (mean anomaly advanced at n; other elements fixed).
    ///
    /// ```
    /// use adcs_sim::orbit::kepler::KeplerElements;
    /// let k = KeplerElements { a_m: 7e6, e: 0.1, i_rad: 1.0, raan_rad: 0.5, argp_rad: 2.0, nu_rad: 1.5 };
    /// let mu = 3.986004415e14;
    /// let back = k.propagate(k.period_s(mu), mu);
    /// assert!((back.nu_rad - 1.5).abs() < 1e-9);
    /// ```
    #[must_use]
    pub fn propagate(&self, dt_s: f64, mu_m3_s2: f64) -> Self {
        let ea0 = eccentric_from_true(self.nu_rad, self.e);
        let m0 = ea0 - self.e * ea0.sin();
        let m = m0 + self.mean_motion_rad_s(mu_m3_s2) * dt_s;
        let ea = eccentric_from_mean(m, self.e);
        Self {
            nu_rad: true_from_eccentric(ea, self.e).rem_euclid(TAU),
            ..*self
        }
    }
}

/// Perifocal → inertial rotation `R₃(−Ω) R₁(−i) R₃(−ω)` (as an active matrix).
fn perifocal_to_inertial(raan: f64, inc: f64, argp: f64) -> nalgebra::Matrix3<f64> {
    let (so, co) = raan.sin_cos();
    let (si, ci) = inc.sin_cos();
    let (sw, cw) = argp.sin_cos();
    nalgebra::Matrix3::new(
        co * cw - so * sw * ci,
        -co * sw - so * cw * ci,
        so * si,
        so * cw + co * sw * ci,
        -so * sw + co * cw * ci,
        -co * si,
        sw * si,
        cw * si,
        ci,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    const MU: f64 = 3.986_004_415e14;

    #[test]
    fn vallado_example_2_6_coe2rv() {
        // Vallado 4th ed. Example 2-6: p = 11067.790 km, e = 0.83285, i = 87.87°, Ω = 227.89°, ω = 53.38°,
        // ν = 92.335° → r = (6525.368, 6861.532, 6449.119) km, v = (4.902279, 5.533140, −1.975710) km/s
        // (μ = 398600.4418 km³/s²). Tolerance 10 m / 1 mm/s: the book prints 7 digits.
        let e = 0.83285;
        let p = 11_067_790.0;
        let k = KeplerElements {
            a_m: p / (1.0 - e * e),
            e,
            i_rad: 87.87_f64.to_radians(),
            raan_rad: 227.89_f64.to_radians(),
            argp_rad: 53.38_f64.to_radians(),
            nu_rad: 92.335_f64.to_radians(),
        };
        let (r, v) = k.to_state(3.986_004_418e14);
        assert!(
            (r - Vector3::new(6_525_368.0, 6_861_532.0, 6_449_119.0)).norm() < 10.0,
            "{r}"
        );
        assert!(
            (v - Vector3::new(4_902.279, 5_533.140, -1_975.710)).norm() < 1e-2,
            "{v}"
        );
    }

    #[test]
    fn round_trip_including_circular_and_equatorial() {
        // Tolerance 1e-5 m, 1e-8 m/s: conversions are exact up to rounding, except that an inclination below
        // 1e-11 rad is folded into an equatorial orbit (error ≤ i r ≈ 1e-6 m for the 1e-13 case).
        for &(e, i) in &[
            (0.0, 0.0),
            (0.0, 1.0),
            (0.3, 0.0),
            (0.2, 2.0),
            (1e-13, 1e-13),
        ] {
            let k = KeplerElements {
                a_m: 7.1e6,
                e,
                i_rad: i,
                raan_rad: 1.0,
                argp_rad: 0.7,
                nu_rad: 4.0,
            };
            let (r, v) = k.to_state(MU);
            let b = KeplerElements::from_state(&r, &v, MU).unwrap();
            let (r2, v2) = b.to_state(MU);
            assert!((r2 - r).norm() < 1e-5, "e={e} i={i}: {}", (r2 - r).norm());
            assert!((v2 - v).norm() < 1e-8, "e={e} i={i}");
        }
    }

    #[test]
    fn unbound_state_is_none() {
        let r = Vector3::new(7e6, 0.0, 0.0);
        assert!(KeplerElements::from_state(&r, &Vector3::new(0.0, 20e3, 0.0), MU).is_none());
        assert!(KeplerElements::from_state(&r, &Vector3::new(1e3, 0.0, 0.0), MU).is_none());
    }

    #[test]
    fn kepler_equation_high_eccentricity() {
        for &e in &[0.0, 0.5, 0.9, 0.98] {
            for k in 0..20 {
                let m = f64::from(k) * 0.33;
                let ea = eccentric_from_mean(m, e);
                assert!((ea - e * ea.sin() - m.rem_euclid(TAU)).abs() < 1e-13);
            }
        }
    }
}
