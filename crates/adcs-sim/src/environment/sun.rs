//! Truth Sun ephemeris: the apparent geocentric Sun in GCRF from the full VSOP87A series of the Earth
//! (Bretagnon & Francou 1988, *A&A* 202, 309), evaluated by the `vsop87` crate.
//!
//! Why the crate: it carries the complete published VSOP87 tables (every term, not a truncation), is pure
//! Rust with no runtime data, and VSOP87's stated precision for the Earth over 1900–2100 is about 0.005″ in
//! direction, far below the sensors this truth feeds (fine sun sensors and star trackers at 0.01° = 36″ and
//! below). The on-board model (`adcs_core::models::sun`, Meeus low-precision) is a different formula, so an
//! error in either does not cancel in the closed loop.
//!
//! The terms, in the order applied, matching astropy's `get_sun` (ERFA `epv00` + `ab`, GCRS axes):
//! 1. Heliocentric Earth position `r⊕` from VSOP87A (rectangular, dynamical ecliptic and equinox J2000),
//!    argument TT taken as TDB (|TDB − TT| < 1.7 ms, the Sun moves 0.04″/s: < 1e-4″).
//! 2. Ecliptic J2000 → equatorial FK5 J2000 with the rotation published with VSOP87 (its README), which
//!    includes the 0.0928″ dynamical-to-FK5 equinox offset. FK5 J2000 is taken as GCRF/ICRS (the frame bias,
//!    ≤ 0.03″, is not applied).
//! 3. Geometric Sun `−r⊕`, distance `|r⊕|` (astropy reports the same geometric distance).
//! 4. Annual aberration with the Earth's velocity `V = v⊕/c` in the relativistic form
//!    `u' = (√(1−V²) u + (1 + u·V / (1 + √(1−V²))) V) / (1 + u·V)` (Explanatory Supplement to the
//!    Astronomical Almanac, 3rd ed., eq. 7.40); `v⊕` is the heliocentric velocity, the difference of two
//!    VSOP87A positions [`VELOCITY_STEP_S`] apart (ERFA uses the barycentric one: they differ by the Sun's
//!    barycentric speed, ≤ 15 m/s, i.e. ≤ 0.01″ of aberration; the difference error is ≤ ½ |a⊕| h ≈ 2 m/s).
//! 5. No light-time (the Sun's barycentric motion over 8.3 min shifts it by < 0.01″; astropy omits it too),
//!    no gravitational deflection (zero for the Sun itself), and no precession or nutation: GCRS axes are
//!    the ICRS ones, so the apparent GCRS direction needs none.
//!
//! One evaluation costs two full VSOP87A series (thousands of terms), more than the rest of a simulated
//! second of the closed loop, so the loop uses [`SunEphemeris`]: the apparent position at nodes every
//! [`SUN_NODE_S`] of TT, linearly interpolated (error ≤ ⅛ |r̈| h² ≈ 270 m, 0.0004″).
//!
//! Checked against astropy over 1950–2050 by `tests/tests/sim_env_environment.rs` with the data of
//! `scripts/gen_sim_sun.py`.

use crate::time::Epoch;
use nalgebra::{Matrix3, Vector3};

/// Astronomical unit (m), IAU 2012.
pub const AU_M: f64 = 149_597_870_700.0;
/// Solar radius (m), IAU 2015 nominal.
pub const R_SUN_M: f64 = 695_700_000.0;
/// Speed of light (m/s), exact.
pub const C_M_S: f64 = 299_792_458.0;
/// Spacing of the interpolation nodes of [`SunEphemeris`] (s of TT, aligned on J2000).
pub const SUN_NODE_S: f64 = 600.0;
/// Time between the two VSOP87 positions whose difference gives the Earth's velocity (s).
pub const VELOCITY_STEP_S: f64 = 600.0;

const SECONDS_PER_DAY: f64 = 86_400.0;

/// VSOP87 dynamical ecliptic and equinox J2000 → FK5 equatorial J2000 (the VSOP87 distribution's README).
#[rustfmt::skip]
const ECLIPTIC_J2000_TO_FK5: [f64; 9] = [
    1.0,             0.000_000_440_360, -0.000_000_190_919,
    -0.000_000_479_966, 0.917_482_137_087, -0.397_776_982_902,
    0.0,             0.397_776_982_902,  0.917_482_137_087,
];

/// Heliocentric Earth position (m), GCRF axes, from VSOP87A at TT Julian date `jd_tt`.
fn earth_heliocentric_gcrf_m(jd_tt: f64) -> Vector3<f64> {
    let e = vsop87::vsop87a::earth(jd_tt);
    let m = Matrix3::from_row_slice(&ECLIPTIC_J2000_TO_FK5);
    m * Vector3::new(e.x, e.y, e.z) * AU_M
}

/// Stellar aberration of the unit direction `u` for an observer moving at `v_over_c` (both in the same
/// axes), relativistic form; returns a unit vector.
///
/// ```
/// use adcs_sim::environment::sun::aberrate;
/// use nalgebra::Vector3;
/// // Observer moving at 1e-4 c perpendicular to the line of sight: shift 1e-4 rad towards the motion.
/// let u = aberrate(&Vector3::x(), &Vector3::new(0.0, 1e-4, 0.0));
/// assert!((u.y - 1e-4).abs() < 1e-12 && (u.norm() - 1.0).abs() < 1e-15);
/// ```
pub fn aberrate(u: &Vector3<f64>, v_over_c: &Vector3<f64>) -> Vector3<f64> {
    let inv_gamma = (1.0 - v_over_c.norm_squared()).sqrt();
    let uv = u.dot(v_over_c);
    ((u * inv_gamma + v_over_c * (1.0 + uv / (1.0 + inv_gamma))) / (1.0 + uv)).normalize()
}

/// Geometric Sun position (m) in GCRF: minus the VSOP87A heliocentric Earth, no aberration.
///
/// ```
/// use adcs_sim::{environment::sun::{sun_geometric_gcrf_m, AU_M}, time::Epoch};
/// // Perihelion 2013-01-02 ≈ 0.98329 au, aphelion 2013-07-05 ≈ 1.01671 au.
/// let p = sun_geometric_gcrf_m(&Epoch::from_utc(2013, 1, 2, 5, 0, 0.0)).norm() / AU_M;
/// let a = sun_geometric_gcrf_m(&Epoch::from_utc(2013, 7, 5, 15, 0, 0.0)).norm() / AU_M;
/// assert!((p - 0.98329).abs() < 2e-5 && (a - 1.01671).abs() < 2e-5);
/// ```
pub fn sun_geometric_gcrf_m(epoch: &Epoch) -> Vector3<f64> {
    -earth_heliocentric_gcrf_m(epoch.jd_tt())
}

/// Apparent Sun position (m) in GCRF: the apparent direction (annual aberration applied) at the geometric
/// distance, as astropy's `get_sun` reports it.
///
/// ```
/// use adcs_sim::{environment::sun::{sun_geometric_gcrf_m, sun_position_gcrf_m}, time::Epoch};
/// // Annual aberration: 20.5″ ± 0.35″ (κ = 20.496″, eccentricity 0.0167).
/// let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
/// let (a, g) = (sun_position_gcrf_m(&e), sun_geometric_gcrf_m(&e));
/// let d = a.normalize().dot(&g.normalize()).acos().to_degrees() * 3600.0;
/// assert!((d - 20.5).abs() < 0.4 && (a.norm() - g.norm()).abs() < 1e-3);
/// ```
pub fn sun_position_gcrf_m(epoch: &Epoch) -> Vector3<f64> {
    let jd = epoch.jd_tt();
    let r_now = earth_heliocentric_gcrf_m(jd);
    let r_before = earth_heliocentric_gcrf_m(jd - VELOCITY_STEP_S / SECONDS_PER_DAY);
    // The backward difference is the velocity at t − h/2: off by ≤ |a⊕| h / 2 ≈ 1.8 m/s (0.001″).
    let v_earth = (r_now - r_before) / VELOCITY_STEP_S;
    let d = r_now.norm();
    let u_geo = -r_now / d;
    aberrate(&u_geo, &(v_earth / C_M_S)) * d
}

/// Unit vector Earth → Sun in GCRF (apparent).
///
/// ```
/// use adcs_sim::{environment::sun::sun_unit_gcrf, time::Epoch};
/// let s = sun_unit_gcrf(&Epoch::from_utc(2013, 6, 21, 5, 4, 0.0)); // June solstice 2013
/// assert!((s.z.asin().to_degrees() - 23.43).abs() < 0.05);
/// ```
pub fn sun_unit_gcrf(epoch: &Epoch) -> Vector3<f64> {
    sun_position_gcrf_m(epoch).normalize()
}

/// The apparent Sun of [`sun_position_gcrf_m`] at nodes `k ·` [`SUN_NODE_S`] (TT seconds since J2000),
/// linearly interpolated; the nodes of the current interval are kept, so a run advancing in time
/// evaluates the series once per node. The value depends on the epoch only, not on the call history.
#[derive(Debug, Clone)]
pub struct SunEphemeris {
    /// Index k of the node starting the cached interval (NaN: none).
    node: f64,
    p0: Vector3<f64>,
    p1: Vector3<f64>,
}

impl Default for SunEphemeris {
    fn default() -> Self {
        Self {
            node: f64::NAN,
            p0: Vector3::zeros(),
            p1: Vector3::zeros(),
        }
    }
}

impl SunEphemeris {
    /// Apparent Sun position (m) in GCRF at `epoch`, interpolated between nodes.
    ///
    /// ```
    /// use adcs_sim::{environment::sun::{sun_position_gcrf_m, SunEphemeris}, time::Epoch};
    /// let mut eph = SunEphemeris::default();
    /// let e = Epoch::from_utc(2024, 3, 20, 12, 3, 17.0);
    /// let d = eph.position_gcrf_m(&e).normalize().cross(&sun_position_gcrf_m(&e).normalize()).norm();
    /// assert!(d < 5e-9); // 0.001″
    /// ```
    pub fn position_gcrf_m(&mut self, epoch: &Epoch) -> Vector3<f64> {
        let t = epoch.tt_seconds_j2000();
        let k = (t / SUN_NODE_S).floor();
        let at = |k: f64| sun_position_gcrf_m(&Epoch::from_tt_seconds_j2000(k * SUN_NODE_S));
        if k != self.node {
            if k == self.node + 1.0 {
                self.p0 = self.p1;
            } else {
                self.p0 = at(k);
            }
            self.p1 = at(k + 1.0);
            self.node = k;
        }
        let s = t / SUN_NODE_S - k;
        self.p0 + (self.p1 - self.p0) * s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolated_sun_matches_the_series() {
        // Linear interpolation over 600 s: ≤ ⅛ |r̈| h² = ⅛ · 6e-3 m/s² · 600² s² ≈ 270 m of 1.5e11 m, i.e.
        // 1.8e-9 rad; tolerance 5e-9 rad (0.001″) in direction and 300 m in distance, over a day sampled
        // every 7 s (crossing 144 nodes), and the same values when the calls jump back and forth.
        let e0 = Epoch::from_utc(2024, 3, 20, 12, 0, 0.0);
        let mut eph = SunEphemeris::default();
        let mut worst: f64 = 0.0;
        for k in 0..(86_400 / 7) {
            let e = e0.add_seconds(7.0 * f64::from(k));
            let (a, b) = (eph.position_gcrf_m(&e), sun_position_gcrf_m(&e));
            worst = worst.max(a.normalize().cross(&b.normalize()).norm());
            assert!((a.norm() - b.norm()).abs() < 300.0);
        }
        assert!(worst < 5e-9, "{worst}");
        let e = e0.add_seconds(1234.5);
        let fresh = SunEphemeris::default().position_gcrf_m(&e);
        eph.position_gcrf_m(&e0);
        assert_eq!(eph.position_gcrf_m(&e), fresh);
    }

    #[test]
    fn aberration_is_first_order_v_sin_theta() {
        // First-order aberration: the shift is V sin θ towards the velocity, θ the angle between u and V;
        // the second-order remainder is ≤ V² = 1e-8 rad for V = 1e-4.
        let v = Vector3::new(1e-4, 0.0, 0.0);
        for deg in [10.0f64, 45.0, 90.0, 135.0, 170.0] {
            let th = deg.to_radians();
            let u = Vector3::new(th.cos(), th.sin(), 0.0);
            let shift = aberrate(&u, &v).dot(&u).clamp(-1.0, 1.0).acos();
            assert!((shift - 1e-4 * th.sin()).abs() < 1e-8, "{deg}: {shift}");
        }
    }

    #[test]
    fn earth_velocity_is_kepler_speed() {
        // Vis-viva with the Sun's GM (1.32712440018e20 m³/s²) and a = 1.00000261 au: the VSOP87 difference
        // speed agrees to the Earth–Moon barycentre wobble (12.5 m/s) and the Moon and planets'
        // perturbations (≤ 10 m/s): tolerance 30 m/s.
        let gm = 1.327_124_400_18e20;
        let a = 1.000_002_61 * AU_M;
        for k in 0..12 {
            let jd = 2_451_545.0 + 30.4 * f64::from(k);
            let r = earth_heliocentric_gcrf_m(jd);
            let v = (r - earth_heliocentric_gcrf_m(jd - VELOCITY_STEP_S / SECONDS_PER_DAY)).norm()
                / VELOCITY_STEP_S;
            let v_kepler = (gm * (2.0 / r.norm() - 1.0 / a)).sqrt();
            assert!((v - v_kepler).abs() < 30.0, "{k}: {v} vs {v_kepler}");
        }
    }
}
