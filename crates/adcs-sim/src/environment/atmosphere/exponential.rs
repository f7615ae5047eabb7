//! Piecewise-exponential atmosphere: `ρ = ρ₀ exp(−(h − h₀)/H)` on the bands of Vallado, *Fundamentals of
//! Astrodynamics and Applications*, 4th ed. (2013), Table 8-4 (derived from CIRA-72 / US-1976), 0–1000 km.
//! Below 0 km the first band, above 1000 km the last band is extrapolated.

use super::Atmosphere;
use crate::frames::geodetic_from_ecef;
use crate::time::Epoch;
use nalgebra::Vector3;

/// (base altitude km, base density kg/m³, scale height km), Vallado Table 8-4.
const BANDS: [(f64, f64, f64); 28] = [
    (0.0, 1.225, 7.249),
    (25.0, 3.899e-2, 6.349),
    (30.0, 1.774e-2, 6.682),
    (40.0, 3.972e-3, 7.554),
    (50.0, 1.057e-3, 8.382),
    (60.0, 3.206e-4, 7.714),
    (70.0, 8.770e-5, 6.549),
    (80.0, 1.905e-5, 5.799),
    (90.0, 3.396e-6, 5.382),
    (100.0, 5.297e-7, 5.877),
    (110.0, 9.661e-8, 7.263),
    (120.0, 2.438e-8, 9.473),
    (130.0, 8.484e-9, 12.636),
    (140.0, 3.845e-9, 16.149),
    (150.0, 2.070e-9, 22.523),
    (180.0, 5.464e-10, 29.740),
    (200.0, 2.789e-10, 37.105),
    (250.0, 7.248e-11, 45.546),
    (300.0, 2.418e-11, 53.628),
    (350.0, 9.518e-12, 53.298),
    (400.0, 3.725e-12, 58.515),
    (450.0, 1.585e-12, 60.828),
    (500.0, 6.967e-13, 63.822),
    (600.0, 1.454e-13, 71.835),
    (700.0, 3.614e-14, 88.667),
    (800.0, 1.170e-14, 124.64),
    (900.0, 5.245e-15, 181.05),
    (1000.0, 3.019e-15, 268.00),
];

/// The piecewise-exponential model (no parameters).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Exponential;

impl Exponential {
    /// Density (kg/m³) at geodetic altitude `alt_m`.
    ///
    /// ```
    /// use adcs_sim::environment::atmosphere::exponential::Exponential;
    /// assert_eq!(Exponential.density_at_altitude(400e3), 3.725e-12);
    /// assert!((Exponential.density_at_altitude(450e3 - 1.0) - 1.585e-12).abs() < 1e-14);
    /// ```
    pub fn density_at_altitude(&self, alt_m: f64) -> f64 {
        let h = alt_m / 1e3;
        if !h.is_finite() {
            return 0.0;
        }
        let band = BANDS
            .iter()
            .rev()
            .find(|(h0, _, _)| h >= *h0)
            .unwrap_or(&BANDS[0]);
        let (h0, rho0, scale) = *band;
        rho0 * (-(h - h0) / scale).exp()
    }
}

impl Atmosphere for Exponential {
    fn density_kg_m3(&self, _epoch: &Epoch, r_e_m: &Vector3<f64>) -> f64 {
        self.density_at_altitude(geodetic_from_ecef(r_e_m).alt_m)
    }
}
