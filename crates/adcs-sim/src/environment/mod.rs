//! Environment models: geomagnetic field, Sun and eclipse, atmosphere.
//!
//! - [`dipole`]: centred tilted and centred axial dipole fields from the IGRF-14 degree-1 Gauss coefficients
//!   (the full IGRF-14 evaluator lives in `adcs-core::models`, shared with the flight code).
//! - [`sun`]: truth Sun ephemeris (Astronomical Almanac low-precision formulae, ~0.01°) in GCRF.
//! - [`eclipse`]: conical Earth shadow with penumbra fraction.
//! - [`atmosphere`]: exponential (Vallado), US Standard Atmosphere 1976 to 1000 km, NRLMSISE-00.

pub mod atmosphere;
pub mod dipole;
pub mod eclipse;
pub mod sun;
