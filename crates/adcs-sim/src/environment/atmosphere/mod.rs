//! Atmosphere density models behind one trait, all evaluated at an Earth-fixed position (the atmosphere
//! co-rotates with the Earth; the drag model uses the air-relative velocity).
//!
//! - [`exponential::Exponential`]: piecewise exponential (Vallado 4th ed. Table 8-4), 0–1000 km.
//! - [`us1976::Us1976`]: US Standard Atmosphere 1976 (= GOST 4401-81 below 85 km), 0–1000 km.
//! - [`msis::Nrlmsise00`]: NRLMSISE-00 driven by F10.7, its 81-day mean and Ap (via the `nrlmsise00` crate).
//!
//! Altitude is the geodetic height above the WGS-84 ellipsoid for all three.

pub mod exponential;
pub mod msis;
pub mod us1976;

use crate::time::Epoch;
use nalgebra::Vector3;

/// A neutral-density model.
pub trait Atmosphere: Send + Sync {
    /// Mass density (kg/m³) at Earth-fixed position `r_e_m` (m) and `epoch`. Finite and ≥ 0 for any
    /// finite input; 0 above the model's top.
    fn density_kg_m3(&self, epoch: &Epoch, r_e_m: &Vector3<f64>) -> f64;
}
