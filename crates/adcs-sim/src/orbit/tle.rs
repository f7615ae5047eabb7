//! SGP4 from a two-line element set, via the `sgp4` crate (Vallado et al. 2006 "Revisiting Spacetrack
//! Report #3" algorithm, WGS-72 constants as for element-set fitting), and TEME → GCRF.
//!
//! TEME → true of date: `r_tod = R₃(−Eq_E) r_teme`, Eq_E = GAST − GMST the equation of equinoxes (TEME's
//! x axis is the mean equinox projected on the true equator); then GCRF = Pᵀ Nᵀ r_tod with the models of
//! [`crate::frames`] (Vallado 4th ed. §3.7.4).

use crate::frames::{EarthRotationModel, dcm_tod_from_gcrf, gast_rad, rot3};
use crate::time::{Epoch, gmst_rad};
use nalgebra::Vector3;

/// Errors from TLE parsing or SGP4 propagation.
#[derive(Debug, thiserror::Error)]
pub enum TleError {
    /// The two lines do not parse.
    #[error("TLE parse error: {0}")]
    Parse(String),
    /// The elements are rejected by SGP4 initialisation.
    #[error("SGP4 initialisation: {0}")]
    Init(String),
    /// SGP4 propagation failed (decayed orbit, e ≥ 1, ...).
    #[error("SGP4 propagation: {0}")]
    Propagate(String),
}

/// A parsed TLE with its SGP4 constants.
#[derive(Debug, Clone)]
pub struct Tle {
    constants: sgp4::Constants,
    epoch: Epoch,
}

impl Tle {
    /// Parse two TLE lines and initialise SGP4.
    ///
    /// ```
    /// use adcs_sim::orbit::tle::Tle;
    /// let t = Tle::from_lines(
    ///     "1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992",
    ///     "2 25544  51.6461 221.2784 0001413  89.1723 280.4612 15.49507896236008").unwrap();
    /// let (r, _v) = t.propagate_teme(0.0).unwrap();
    /// assert!((r.norm() - 6.79e6).abs() < 3e4);
    /// ```
    pub fn from_lines(line1: &str, line2: &str) -> Result<Self, TleError> {
        let el = sgp4::Elements::from_tle(None, line1.as_bytes(), line2.as_bytes())
            .map_err(|e| TleError::Parse(e.to_string()))?;
        // WGS-72 constants, the ones element sets are fitted with (Vallado et al. 2006 recommend them for
        // TLEs); the crate's AFSPC mode also selects the AFSPC sidereal time, which only deep-space orbits use.
        let constants = sgp4::Constants::from_elements_afspc_compatibility_mode(&el)
            .map_err(|e| TleError::Init(e.to_string()))?;
        // Epoch: Julian years of 365.25 days of UTC since 2000-01-01 12:00 UTC.
        let jd_utc = 2_451_545.0 + el.epoch() * 365.25;
        Ok(Self {
            constants,
            epoch: Epoch::from_jd_utc(jd_utc),
        })
    }

    /// The element set's epoch.
    ///
    /// ```
    /// use adcs_sim::orbit::tle::Tle;
    /// let t = Tle::from_lines(
    ///     "1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992",
    ///     "2 25544  51.6461 221.2784 0001413  89.1723 280.4612 15.49507896236008").unwrap();
    /// assert_eq!(t.epoch().to_utc().month, 7);
    /// ```
    pub fn epoch(&self) -> Epoch {
        self.epoch
    }

    /// Position (m) and velocity (m/s) in TEME, `minutes` after the TLE epoch.
    ///
    /// ```
    /// use adcs_sim::orbit::tle::Tle;
    /// let t = Tle::from_lines(
    ///     "1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992",
    ///     "2 25544  51.6461 221.2784 0001413  89.1723 280.4612 15.49507896236008").unwrap();
    /// let (_r, v) = t.propagate_teme(10.0).unwrap();
    /// assert!((v.norm() - 7.66e3).abs() < 50.0);
    /// ```
    pub fn propagate_teme(&self, minutes: f64) -> Result<(Vector3<f64>, Vector3<f64>), TleError> {
        let p = self
            .constants
            .propagate(sgp4::MinutesSinceEpoch(minutes))
            .map_err(|e| TleError::Propagate(e.to_string()))?;
        Ok((
            Vector3::from(p.position) * 1e3,
            Vector3::from(p.velocity) * 1e3,
        ))
    }

    /// Position and velocity in GCRF at `epoch` (TEME → TOD → GCRF; the frame rates of P, N neglected).
    ///
    /// ```
    /// use adcs_sim::orbit::tle::Tle;
    /// let t = Tle::from_lines(
    ///     "1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992",
    ///     "2 25544  51.6461 221.2784 0001413  89.1723 280.4612 15.49507896236008").unwrap();
    /// let (r, _) = t.state_gcrf(&t.epoch()).unwrap();
    /// let (rt, _) = t.propagate_teme(0.0).unwrap();
    /// assert!((r.norm() - rt.norm()).abs() < 1e-6);
    /// ```
    pub fn state_gcrf(&self, epoch: &Epoch) -> Result<(Vector3<f64>, Vector3<f64>), TleError> {
        let minutes = epoch.seconds_since(&self.epoch) / 60.0;
        let (r, v) = self.propagate_teme(minutes)?;
        let eqe = gast_rad(epoch) - gmst_rad(epoch);
        let m = dcm_tod_from_gcrf(epoch, EarthRotationModel::PrecessionNutation).transpose()
            * rot3(-eqe);
        Ok((m * r, m * v))
    }
}
