//! NRLMSISE-00 (Picone et al. 2002, JGR 107(A12) 1468) through the `nrlmsise00` crate (a port of the
//! reference that reproduces its published test cases bit for bit), driven by constant space weather:
//! daily F10.7 of the previous day, its 81-day centred mean, and the daily Ap.
//!
//! Seed B (DIGEST B.3) used F = 137, F₈₁ = 117.09, Kp = 2.333 → Ap = 9 ([`SpaceWeather::SEED_B`]).
//! The density is `gtd7d`'s total mass density, which includes anomalous oxygen (the drag-relevant
//! “effective” density of the reference, matching pymsis's mass density). Local solar time is derived from
//! UT and longitude.

use super::Atmosphere;
use crate::frames::geodetic_from_ecef;
use crate::time::Epoch;
use nalgebra::Vector3;
use nrlmsise00::{Input, MagneticActivity, Model};

/// Space-weather drivers, constant over a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaceWeather {
    /// F10.7 of the previous day (sfu).
    pub f107_sfu: f64,
    /// 81-day centred mean of F10.7 (sfu).
    pub f107a_sfu: f64,
    /// Daily Ap.
    pub ap: f64,
}

impl SpaceWeather {
    /// Seed B's values: F = 137, F81 = 117.09, Kp = 2.333 (2+) → Ap = 9.
    pub const SEED_B: SpaceWeather = SpaceWeather {
        f107_sfu: 137.0,
        f107a_sfu: 117.09,
        ap: 9.0,
    };
}

/// Convert a Kp index to the equivalent ap (the standard 28-step table, linear between steps).
///
/// ```
/// use adcs_sim::environment::atmosphere::msis::ap_from_kp;
/// assert_eq!(ap_from_kp(2.0 + 1.0 / 3.0), 9.0);
/// assert_eq!(ap_from_kp(0.0), 0.0);
/// ```
pub fn ap_from_kp(kp: f64) -> f64 {
    const AP: [f64; 28] = [
        0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 9.0, 12.0, 15.0, 18.0, 22.0, 27.0, 32.0, 39.0, 48.0,
        56.0, 67.0, 80.0, 94.0, 111.0, 132.0, 154.0, 179.0, 207.0, 236.0, 300.0, 400.0,
    ];
    let x = (kp.clamp(0.0, 9.0) * 3.0).clamp(0.0, 27.0);
    let i = (x.floor() as usize).min(26);
    let f = x - i as f64;
    let v = AP[i] + f * (AP[i + 1] - AP[i]);
    (v * 1e9).round() / 1e9
}

/// NRLMSISE-00 with constant drivers.
#[derive(Debug, Clone)]
pub struct Nrlmsise00 {
    model: Model,
    /// Drivers.
    pub weather: SpaceWeather,
}

impl Nrlmsise00 {
    /// Model with the given drivers.
    ///
    /// ```
    /// use adcs_sim::environment::atmosphere::msis::{Nrlmsise00, SpaceWeather};
    /// let m = Nrlmsise00::new(SpaceWeather::SEED_B);
    /// let rho = m.density_geodetic(125, 25_987.0, 0.9, -0.3, 560e3);
    /// assert!(rho > 1e-14 && rho < 1e-11);
    /// ```
    pub fn new(weather: SpaceWeather) -> Self {
        Self {
            model: Model::new(),
            weather,
        }
    }

    /// Total mass density (kg/m³) at day of year, UT seconds of day, geodetic latitude / east longitude
    /// (rad) and altitude (m). 0 for non-finite input or negative altitude below −5 km.
    pub fn density_geodetic(
        &self,
        doy: u32,
        ut_s: f64,
        lat_rad: f64,
        lon_rad: f64,
        alt_m: f64,
    ) -> f64 {
        if !(ut_s.is_finite() && lat_rad.is_finite() && lon_rad.is_finite() && alt_m.is_finite())
            || alt_m < -5e3
        {
            return 0.0;
        }
        let input = Input::consistent(
            doy as i32,
            ut_s,
            alt_m / 1e3,
            lat_rad.to_degrees(),
            lon_rad.to_degrees(),
            self.weather.f107a_sfu,
            self.weather.f107_sfu,
            MagneticActivity::Daily {
                ap: self.weather.ap,
            },
        );
        let out = self.model.gtd7d::<f64>(&input);
        if out.total_mass.is_finite() {
            out.total_mass.max(0.0)
        } else {
            0.0
        }
    }
}

impl Atmosphere for Nrlmsise00 {
    fn density_kg_m3(&self, epoch: &Epoch, r_e_m: &Vector3<f64>) -> f64 {
        let g = geodetic_from_ecef(r_e_m);
        let (doy, sod) = epoch.day_of_year_utc();
        self.density_geodetic(doy, sod, g.lat_rad, g.lon_rad, g.alt_m)
    }
}
