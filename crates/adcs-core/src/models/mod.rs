//! Onboard reference models: IGRF-14 geomagnetic field, Sun direction and eclipse, orbit source.
//!
//! * [`time`]: integer UTC epoch that keeps precision in `f32` builds; TT, UT1 ≈ UTC, leap seconds.
//! * [`frames`]: GMST/GAST, precession, nutation; ECEF, TEME, true/mean of date and J2000 rotations.
//! * [`igrf`] (+ generated [`igrf_coeffs`]): IGRF-14 with secular variation, degree ≤ 13 at run time.
//! * [`sun`]: low-precision apparent Sun direction (of date and J2000); [`eclipse`]: shadow tests.
//! * [`orbit_source`]: TLE parsing and the TEME rotations; [`sgp4_near_earth`]: the SGP4 propagator
//!   (near-Earth, panic-free).

pub mod eclipse;
pub mod frames;
pub mod igrf;
#[rustfmt::skip]
pub mod igrf_coeffs;
pub mod orbit_source;
pub mod sgp4_near_earth;
pub mod sun;
pub mod time;
