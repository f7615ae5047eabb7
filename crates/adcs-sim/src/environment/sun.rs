//! Truth Sun ephemeris: the Astronomical Almanac's low-precision solar coordinates (AA 2013, p. C5;
//! stated accuracy 0.01° in direction for 1950–2050), with the distance series, referred to the mean
//! equator and equinox of date and rotated to GCRF with the IAU 1976 precession.
//!
//! With n = JD(TT) − 2451545.0: L = 280.460° + 0.9856474° n (mean longitude, aberration included),
//! g = 357.528° + 0.9856003° n (mean anomaly), λ = L + 1.915° sin g + 0.020° sin 2g, β = 0,
//! ε = 23.439° − 0.0000004° n, R = 1.00014 − 0.01671 cos g − 0.00014 cos 2g (au).
//! The result is the apparent geocentric direction (annual aberration included through L), checked against
//! astropy (tests/data/sim_sun_astropy.csv).
//!
//! NOTE: the truth deliberately does not reuse the onboard model (`adcs_core::models::sun`, Meeus with
//! nutation, 0.0094° against astropy): an independent formula keeps an error in either from cancelling in
//! the closed loop. Both are at the 0.01° level, 100× below the coarse sun sensors' noise (≈ 1°), so the
//! truth's own error does not show in any closed-loop figure; a scenario that needs arcseconds (a star
//! tracker) would need a higher-precision ephemeris here.

use crate::frames::precession_iau76;
use crate::time::Epoch;
use nalgebra::Vector3;

/// Astronomical unit (m), IAU 2012.
pub const AU_M: f64 = 149_597_870_700.0;
/// Solar radius (m), IAU 2015 nominal.
pub const R_SUN_M: f64 = 695_700_000.0;

/// Sun position (m) in mean-of-date equatorial axes.
///
/// ```
/// use adcs_sim::{environment::sun::{sun_position_mod_m, AU_M}, time::Epoch};
/// let s = sun_position_mod_m(&Epoch::from_utc(2013, 3, 20, 11, 2, 0.0)); // March equinox 2013
/// assert!(s.y.atan2(s.x).to_degrees().abs() < 0.02 && (s.norm() / AU_M - 0.996).abs() < 0.001);
/// ```
pub fn sun_position_mod_m(epoch: &Epoch) -> Vector3<f64> {
    let n = epoch.jd_tt() - 2_451_545.0;
    let l = (280.460 + 0.985_647_4 * n).rem_euclid(360.0).to_radians();
    let g = (357.528 + 0.985_600_3 * n).rem_euclid(360.0).to_radians();
    let lambda = l + (1.915 * g.sin() + 0.020 * (2.0 * g).sin()).to_radians();
    let eps = (23.439 - 0.000_000_4 * n).to_radians();
    let r_au = 1.000_14 - 0.016_71 * g.cos() - 0.000_14 * (2.0 * g).cos();
    let (sl, cl) = lambda.sin_cos();
    Vector3::new(cl, eps.cos() * sl, eps.sin() * sl) * (r_au * AU_M)
}

/// Sun position (m) in GCRF: `Pᵀ · r_mod`.
///
/// ```
/// use adcs_sim::{environment::sun::{sun_position_gcrf_m, sun_position_mod_m}, time::Epoch};
/// let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
/// let d = sun_position_gcrf_m(&e).normalize().dot(&sun_position_mod_m(&e).normalize()).acos();
/// assert!(d.to_degrees() < 0.2); // precession 2000 → 2013 ≈ 0.19°
/// ```
pub fn sun_position_gcrf_m(epoch: &Epoch) -> Vector3<f64> {
    precession_iau76(epoch).transpose() * sun_position_mod_m(epoch)
}

/// Unit vector Earth → Sun in GCRF.
///
/// ```
/// use adcs_sim::{environment::sun::sun_unit_gcrf, time::Epoch};
/// let s = sun_unit_gcrf(&Epoch::from_utc(2013, 6, 21, 5, 4, 0.0)); // June solstice 2013
/// assert!((s.z.asin().to_degrees() - 23.43).abs() < 0.05);
/// ```
pub fn sun_unit_gcrf(epoch: &Epoch) -> Vector3<f64> {
    sun_position_gcrf_m(epoch).normalize()
}
