//! Reference frames: GCRF (≈ J2000) ↔ true-of-date ↔ Earth-fixed, geodetic coordinates, and the orbit
//! frames of the seeds: seed A's trajectory frame (DIGEST A.3), seed B's quasi-inertial `CZ` frame
//! (DIGEST B.1) and LVLH.
//!
//! # Inertial ↔ Earth-fixed
//!
//! The simulator's inertial frame `_i` is the GCRF, taken equal to the J2000 mean equator and equinox
//! (NOTE: the 17 mas frame bias is neglected). The chain to Earth-fixed `_e` is
//!
//! `r_e = W · R₃(GAST) · N · P · r_i`,
//!
//! - `P`: IAU 1976 precession (Lieske et al. 1977), ζ, θ, z to T³;
//! - `N`: IAU 1980 nutation truncated to its 13 largest terms ([`NUTATION_TERMS`], all with
//!   |Δψ| ≥ 12 mas); the omitted terms sum to under 1″ in Δψ and 0.5″ in Δε;
//! - `GAST = GMST(IAU 1982) + Δψ cos ε` (equation of equinoxes without its 0.003″ lunar-node terms);
//! - `W = I`: NOTE polar motion (≤ 0.5″, ≈ 15 m at the surface) is neglected, so `_e` is the
//!   pseudo-Earth-fixed frame, within 15 m of ITRF.
//!
//! With [`EarthRotationModel::GmstOnly`] the chain is `r_e = R₃(GMST) r_i`: the inertial frame is then
//! effectively the mean equator and equinox of date, and its error against GCRF grows as the precession,
//! 50.3″/year from 2000 (0.18° in 2013).
//!
//! Velocities: `v_e = R v_i − ω⊕ × r_e` with ω⊕ = [`OMEGA_EARTH_RAD_S`] along the Earth-fixed z axis
//! (the slow rates of P and N are neglected: ≤ 2.4e-12 rad/s).
//!
//! # Orbit frames (conventions)
//!
//! All are given as quaternions `q_i_x` mapping frame-x components to inertial (`v_i = q_i_x * v_x`), built
//! from an inertial position `r_i` and velocity `v_i`; `None` when `r × v` is (numerically) zero.
//!
//! - Seed A trajectory frame `_o` ([`q_i_traj`]): `X = v̂` (along the velocity), `Y = ĥ = r×v/|r×v|` (orbit
//!   normal, along the angular momentum), `Z = X × Y` (≈ radial up; exactly `r̂` on a circular orbit).
//!   DIGEST A.3 recommended signs. It rotates at `(0, ω_orb, 0)` in its own axes on a circular orbit.
//! - Radial orbital frame ([`q_i_orbital_radial`]): `Z = r̂` exactly, `Y = ĥ`, `X = Y × Z` (local
//!   horizontal, along-track). Equal to the trajectory frame on a circular orbit.
//! - LVLH ([`q_i_lvlh`]), the usual orbital axes of the attitude literature: `x` along-track
//!   (`ĥ × r̂`, ≈ velocity), `y = −ĥ` (negative orbit normal), `z = −r̂` (nadir). Gravity-gradient pitch is
//!   about `y`.
//! - Seed B `CZ` frame ([`q_i_cz`]): `Z₂ = ĥ`, `Z₃ = (k × ĥ)/|k × ĥ|` toward the ascending node in the
//!   equatorial plane of whatever equatorial inertial frame `r_i, v_i` are given in (`k` its pole),
//!   `Z₁ = Z₂ × Z₃`. `None` also for an equatorial orbit (node undefined).

use crate::time::{Epoch, OMEGA_EARTH_RAD_S, gmst_rad};
use adcs_core::math::dcm;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Arcseconds to radians.
pub const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// Frame rotation (passive) about x by `a`: components in a frame rotated by `a` about x.
///
/// ```
/// use adcs_sim::frames::rot1;
/// let v = rot1(std::f64::consts::FRAC_PI_2) * nalgebra::Vector3::y();
/// assert!((v - nalgebra::Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
/// ```
pub fn rot1(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Frame rotation (passive) about y by `a`.
///
/// ```
/// use adcs_sim::frames::rot2;
/// let v = rot2(std::f64::consts::FRAC_PI_2) * nalgebra::Vector3::z();
/// assert!((v - nalgebra::Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-15);
/// ```
pub fn rot2(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Frame rotation (passive) about z by `a`.
///
/// ```
/// use adcs_sim::frames::rot3;
/// let v = rot3(std::f64::consts::FRAC_PI_2) * nalgebra::Vector3::x();
/// assert!((v - nalgebra::Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
/// ```
pub fn rot3(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// IAU 1976 precession matrix, J2000 mean equator/equinox → mean equator/equinox of date:
/// `P = R₃(−z) R₂(θ) R₃(−ζ)` (Lieske et al. 1977; Vallado eq. 3-88 coefficients).
///
/// ```
/// use adcs_sim::{frames::precession_iau76, time::Epoch};
/// let p = precession_iau76(&Epoch::from_tt_seconds_j2000(0.0));
/// assert!((p - nalgebra::Matrix3::identity()).norm() < 1e-15);
/// ```
pub fn precession_iau76(epoch: &Epoch) -> Matrix3<f64> {
    let t = epoch.centuries_tt();
    let zeta = (2306.2181 * t + 0.30188 * t * t + 0.017998 * t * t * t) * ARCSEC_RAD;
    let theta = (2004.3109 * t - 0.42665 * t * t - 0.041833 * t * t * t) * ARCSEC_RAD;
    let z = (2306.2181 * t + 1.09468 * t * t + 0.018203 * t * t * t) * ARCSEC_RAD;
    rot3(-z) * rot2(theta) * rot3(-zeta)
}

/// Mean obliquity of the ecliptic (rad), IAU 1976: ε = 84381.448″ − 46.8150″ T − 0.00059″ T² + 0.001813″ T³.
///
/// ```
/// use adcs_sim::{frames::mean_obliquity_rad, time::Epoch};
/// let e = mean_obliquity_rad(&Epoch::from_tt_seconds_j2000(0.0));
/// assert!((e.to_degrees() - 23.439_291_1).abs() < 1e-6);
/// ```
pub fn mean_obliquity_rad(epoch: &Epoch) -> f64 {
    let t = epoch.centuries_tt();
    (84_381.448 - 46.8150 * t - 0.000_59 * t * t + 0.001_813 * t * t * t) * ARCSEC_RAD
}

/// One nutation series term: multipliers of (l, l′, F, D, Ω) and Δψ = (a + b T) sin(arg),
/// Δε = (c + d T) cos(arg), in units of 0.1 mas (0.0001″).
type NutationTerm = ([i8; 5], f64, f64, f64, f64);

/// The 13 largest terms of the IAU 1980 nutation series (Seidelmann 1982; Explanatory Supplement to the
/// Astronomical Almanac 1992, Table 3.222.1).
pub const NUTATION_TERMS: [NutationTerm; 13] = [
    ([0, 0, 0, 0, 1], -171_996.0, -174.2, 92_025.0, 8.9),
    ([0, 0, 2, -2, 2], -13_187.0, -1.6, 5_736.0, -3.1),
    ([0, 0, 2, 0, 2], -2_274.0, -0.2, 977.0, -0.5),
    ([0, 0, 0, 0, 2], 2_062.0, 0.2, -895.0, 0.5),
    ([0, 1, 0, 0, 0], 1_426.0, -3.4, 54.0, -0.1),
    ([1, 0, 0, 0, 0], 712.0, 0.1, -7.0, 0.0),
    ([0, 1, 2, -2, 2], -517.0, 1.2, 224.0, -0.6),
    ([0, 0, 2, 0, 1], -386.0, -0.4, 200.0, 0.0),
    ([1, 0, 2, 0, 2], -301.0, 0.0, 129.0, -0.1),
    ([0, -1, 2, -2, 2], 217.0, -0.5, -95.0, 0.3),
    ([1, 0, 0, -2, 0], -158.0, 0.0, -1.0, 0.0),
    ([0, 0, 2, -2, 1], 129.0, 0.1, -70.0, 0.0),
    ([-1, 0, 2, 0, 2], 123.0, 0.0, -53.0, 0.0),
];

/// Nutation in longitude and obliquity (Δψ, Δε) in rad, truncated IAU 1980 series ([`NUTATION_TERMS`]).
/// Fundamental arguments from the IAU 1980 theory (Explanatory Supplement 1992, eq. 3.222-1), to T².
///
/// ```
/// use adcs_sim::{frames::nutation_iau80, time::Epoch};
/// let (dpsi, deps) = nutation_iau80(&Epoch::from_tt_seconds_j2000(0.0));
/// // Amplitudes are ≤ 17.3″ and 9.3″.
/// assert!(dpsi.abs() < 18.0 * adcs_sim::frames::ARCSEC_RAD && deps.abs() < 10.0 * adcs_sim::frames::ARCSEC_RAD);
/// ```
pub fn nutation_iau80(epoch: &Epoch) -> (f64, f64) {
    let t = epoch.centuries_tt();
    let r = 1_296_000.0; // arcseconds per revolution
    // Fundamental arguments in arcseconds (Explanatory Supplement 1992, Table 3.222.2).
    let l = 485_866.733 + (1325.0 * r + 715_922.633) * t + 31.310 * t * t + 0.064 * t * t * t;
    let lp = 1_287_099.804 + (99.0 * r + 1_292_581.224) * t - 0.577 * t * t - 0.012 * t * t * t;
    let f = 335_778.877 + (1342.0 * r + 295_263.137) * t - 13.257 * t * t + 0.011 * t * t * t;
    let d = 1_072_261.307 + (1236.0 * r + 1_105_601.328) * t - 6.891 * t * t + 0.019 * t * t * t;
    let om = 450_160.280 - (5.0 * r + 482_890.539) * t + 7.455 * t * t + 0.008 * t * t * t;
    let args = [l, lp, f, d, om].map(|a| (a % r) * ARCSEC_RAD);
    let (mut dpsi, mut deps) = (0.0, 0.0);
    for (k, a, b, c, dd) in NUTATION_TERMS {
        let arg: f64 = k
            .iter()
            .zip(args.iter())
            .map(|(ki, ai)| f64::from(*ki) * ai)
            .sum();
        dpsi += (a + b * t) * arg.sin();
        deps += (c + dd * t) * arg.cos();
    }
    (dpsi * 1e-4 * ARCSEC_RAD, deps * 1e-4 * ARCSEC_RAD)
}

/// Nutation matrix, mean of date → true of date: `N = R₁(−ε − Δε) R₃(−Δψ) R₁(ε)`.
///
/// ```
/// use adcs_sim::{frames::nutation_matrix, time::Epoch};
/// let n = nutation_matrix(&Epoch::from_utc(2013, 5, 5, 7, 13, 7.0));
/// assert!((n * n.transpose() - nalgebra::Matrix3::identity()).norm() < 1e-14);
/// ```
pub fn nutation_matrix(epoch: &Epoch) -> Matrix3<f64> {
    let eps = mean_obliquity_rad(epoch);
    let (dpsi, deps) = nutation_iau80(epoch);
    rot1(-eps - deps) * rot3(-dpsi) * rot1(eps)
}

/// Greenwich apparent sidereal time (rad): GMST + Δψ cos ε.
///
/// ```
/// use adcs_sim::{frames::gast_rad, time::{gmst_rad, Epoch}};
/// let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
/// assert!((gast_rad(&e) - gmst_rad(&e)).abs() < 1.2e-4); // |equation of equinoxes| ≤ 1.1 s of time
/// ```
pub fn gast_rad(epoch: &Epoch) -> f64 {
    let (dpsi, _) = nutation_iau80(epoch);
    gmst_rad(epoch) + dpsi * mean_obliquity_rad(epoch).cos()
}

/// How the inertial → Earth-fixed rotation is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EarthRotationModel {
    /// `R₃(GAST) N P`: IAU 1976/1980 (truncated) precession–nutation; polar motion neglected.
    #[default]
    PrecessionNutation,
    /// `R₃(GMST)` only: inertial frame = mean of date.
    GmstOnly,
}

/// Rotation matrix GCRF → true of date, `N P` (identity for [`EarthRotationModel::GmstOnly`]).
///
/// ```
/// use adcs_sim::{frames::{dcm_tod_from_gcrf, EarthRotationModel}, time::Epoch};
/// let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
/// assert_eq!(dcm_tod_from_gcrf(&e, EarthRotationModel::GmstOnly), nalgebra::Matrix3::identity());
/// ```
pub fn dcm_tod_from_gcrf(epoch: &Epoch, model: EarthRotationModel) -> Matrix3<f64> {
    match model {
        EarthRotationModel::PrecessionNutation => nutation_matrix(epoch) * precession_iau76(epoch),
        EarthRotationModel::GmstOnly => Matrix3::identity(),
    }
}

/// Rotation matrix inertial → Earth-fixed (`r_e = M r_i`).
///
/// ```
/// use adcs_sim::{frames::{dcm_ecef_from_gcrf, EarthRotationModel}, time::Epoch};
/// let m = dcm_ecef_from_gcrf(&Epoch::from_utc(2013, 5, 5, 7, 13, 7.0), EarthRotationModel::default());
/// assert!((m.determinant() - 1.0).abs() < 1e-14);
/// ```
pub fn dcm_ecef_from_gcrf(epoch: &Epoch, model: EarthRotationModel) -> Matrix3<f64> {
    match model {
        EarthRotationModel::PrecessionNutation => {
            rot3(gast_rad(epoch)) * dcm_tod_from_gcrf(epoch, model)
        }
        EarthRotationModel::GmstOnly => rot3(gmst_rad(epoch)),
    }
}

/// Quaternion `q_ei` (inertial components → Earth-fixed components).
///
/// ```
/// use adcs_sim::{frames::{q_ei, dcm_ecef_from_gcrf, EarthRotationModel}, time::Epoch};
/// let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
/// let v = nalgebra::Vector3::new(1.0, 2.0, 3.0);
/// let m = dcm_ecef_from_gcrf(&e, EarthRotationModel::default());
/// assert!((q_ei(&e, EarthRotationModel::default()) * v - m * v).norm() < 1e-14);
/// ```
pub fn q_ei(epoch: &Epoch, model: EarthRotationModel) -> UnitQuaternion<f64> {
    matrix_to_quat(&dcm_ecef_from_gcrf(epoch, model))
}

/// An inertial → Earth-fixed transform frozen at one epoch for the precession–nutation part, advanced by
/// sidereal rotation: cheap to evaluate many times within an integration step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthFrame {
    /// `N P` (GCRF → true of date) at the reference epoch.
    pub tod_from_gcrf: Matrix3<f64>,
    /// Sidereal angle (GAST or GMST) at the reference epoch (rad).
    pub theta0_rad: f64,
    /// Reference epoch.
    pub epoch0: Epoch,
}

impl EarthFrame {
    /// Freeze precession–nutation at `epoch0`. Within ±1 day of it the error of
    /// [`EarthFrame::ecef_from_gcrf`] against the full model is below 0.15″ (precession 0.14″/day).
    ///
    /// ```
    /// use adcs_sim::{frames::{EarthFrame, EarthRotationModel, dcm_ecef_from_gcrf}, time::Epoch};
    /// let e0 = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    /// let f = EarthFrame::new(&e0, EarthRotationModel::default());
    /// let e1 = e0.add_seconds(600.0);
    /// let d = f.ecef_from_gcrf(600.0) - dcm_ecef_from_gcrf(&e1, EarthRotationModel::default());
    /// assert!(d.norm() < 1e-8);
    /// ```
    pub fn new(epoch0: &Epoch, model: EarthRotationModel) -> Self {
        let theta0_rad = match model {
            EarthRotationModel::PrecessionNutation => gast_rad(epoch0),
            EarthRotationModel::GmstOnly => gmst_rad(epoch0),
        };
        Self {
            tod_from_gcrf: dcm_tod_from_gcrf(epoch0, model),
            theta0_rad,
            epoch0: *epoch0,
        }
    }

    /// Sidereal angle `dt_s` after the reference epoch: θ₀ + ω⊕' dt with the sidereal rate in rad per SI
    /// second, 1.002737909350795 × 2π / 86400 (IAU 1982 rate of GMST w.r.t. UT1).
    pub fn theta_rad(&self, dt_s: f64) -> f64 {
        self.theta0_rad + GMST_RATE_RAD_S * dt_s
    }

    /// Inertial → Earth-fixed matrix `dt_s` after the reference epoch.
    pub fn ecef_from_gcrf(&self, dt_s: f64) -> Matrix3<f64> {
        rot3(self.theta_rad(dt_s)) * self.tod_from_gcrf
    }

    /// Earth's angular velocity in inertial components (the true-of-date pole).
    pub fn omega_earth_i(&self) -> Vector3<f64> {
        self.tod_from_gcrf.transpose() * Vector3::new(0.0, 0.0, OMEGA_EARTH_RAD_S)
    }
}

/// Rate of GMST (rad per SI second): 2π × 1.002737909350795 / 86400 (IAU 1982).
pub const GMST_RATE_RAD_S: f64 = std::f64::consts::TAU * 1.002_737_909_350_795 / 86_400.0;

/// Inertial position and velocity → Earth-fixed (`v_e = M v_i − ω⊕ × r_e`).
///
/// ```
/// use adcs_sim::{frames::{state_ecef_from_gcrf, EarthRotationModel}, time::Epoch};
/// use nalgebra::Vector3;
/// let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
/// // A point co-rotating with the Earth on the equator has zero Earth-fixed velocity.
/// let (r_e, v_e) = state_ecef_from_gcrf(&e, EarthRotationModel::GmstOnly,
///     &Vector3::new(7e6, 0.0, 0.0), &Vector3::new(0.0, 7e6 * 7.292115e-5, 0.0));
/// assert!(v_e.norm() < 1e-9 && (r_e.norm() - 7e6).abs() < 1e-6);
/// ```
pub fn state_ecef_from_gcrf(
    epoch: &Epoch,
    model: EarthRotationModel,
    r_i: &Vector3<f64>,
    v_i: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let m = dcm_ecef_from_gcrf(epoch, model);
    let r_e = m * r_i;
    let w = Vector3::new(0.0, 0.0, OMEGA_EARTH_RAD_S);
    (r_e, m * v_i - w.cross(&r_e))
}

/// Earth-fixed position and velocity → inertial (inverse of [`state_ecef_from_gcrf`]).
///
/// ```
/// use adcs_sim::{frames::*, time::Epoch};
/// use nalgebra::Vector3;
/// let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
/// let (r, v) = (Vector3::new(7e6, 1e5, 2e6), Vector3::new(10.0, 7e3, 100.0));
/// let (re, ve) = state_ecef_from_gcrf(&e, EarthRotationModel::default(), &r, &v);
/// let (r2, v2) = state_gcrf_from_ecef(&e, EarthRotationModel::default(), &re, &ve);
/// assert!((r2 - r).norm() < 1e-6 && (v2 - v).norm() < 1e-9);
/// ```
pub fn state_gcrf_from_ecef(
    epoch: &Epoch,
    model: EarthRotationModel,
    r_e: &Vector3<f64>,
    v_e: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let m = dcm_ecef_from_gcrf(epoch, model);
    let w = Vector3::new(0.0, 0.0, OMEGA_EARTH_RAD_S);
    let mt = m.transpose();
    (mt * r_e, mt * (v_e + w.cross(r_e)))
}

/// WGS-84 equatorial radius (m).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// Geodetic coordinates on the WGS-84 ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude (rad).
    pub lat_rad: f64,
    /// East longitude (rad), in (−π, π].
    pub lon_rad: f64,
    /// Height above the ellipsoid (m).
    pub alt_m: f64,
}

/// Earth-fixed Cartesian → geodetic (WGS-84), by fixed-point iteration on the latitude (10 iterations,
/// converged to < 1e-12 rad from the surface to GEO; the poles are handled by atan2).
///
/// ```
/// use adcs_sim::frames::{geodetic_from_ecef, ecef_from_geodetic, Geodetic};
/// let g = Geodetic { lat_rad: 0.7, lon_rad: -1.2, alt_m: 550e3 };
/// let back = geodetic_from_ecef(&ecef_from_geodetic(&g));
/// assert!((back.lat_rad - 0.7).abs() < 1e-12 && (back.alt_m - 550e3).abs() < 1e-6);
/// ```
pub fn geodetic_from_ecef(r_e: &Vector3<f64>) -> Geodetic {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let p = (r_e.x * r_e.x + r_e.y * r_e.y).sqrt();
    let lon_rad = r_e.y.atan2(r_e.x);
    let mut lat = r_e.z.atan2(p * (1.0 - e2));
    let mut alt = 0.0;
    // Fixed-point iteration; it converges to 1e-14 rad (0.1 µm) in 3–4 passes in LEO, so it stops there
    // instead of always running 10 (the atan2 per pass was 12 % of a closed-loop run).
    for _ in 0..10 {
        let (s, c) = lat.sin_cos();
        let n = WGS84_A_M / (1.0 - e2 * s * s).sqrt();
        alt = if c.abs() > 1e-10 {
            p / c - n
        } else {
            r_e.z.abs() - n * (1.0 - e2)
        };
        let next = r_e.z.atan2(p * (1.0 - e2 * n / (n + alt)));
        let done = (next - lat).abs() < 1e-14;
        lat = next;
        if done {
            break;
        }
    }
    Geodetic {
        lat_rad: lat,
        lon_rad,
        alt_m: alt,
    }
}

/// Geodetic (WGS-84) → Earth-fixed Cartesian.
///
/// ```
/// use adcs_sim::frames::{ecef_from_geodetic, Geodetic, WGS84_A_M};
/// let r = ecef_from_geodetic(&Geodetic { lat_rad: 0.0, lon_rad: 0.0, alt_m: 0.0 });
/// assert!((r.x - WGS84_A_M).abs() < 1e-9);
/// ```
pub fn ecef_from_geodetic(g: &Geodetic) -> Vector3<f64> {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let (s, c) = g.lat_rad.sin_cos();
    let n = WGS84_A_M / (1.0 - e2 * s * s).sqrt();
    Vector3::new(
        (n + g.alt_m) * c * g.lon_rad.cos(),
        (n + g.alt_m) * c * g.lon_rad.sin(),
        (n * (1.0 - e2) + g.alt_m) * s,
    )
}

/// Minimum |r × v| / (|r||v|) below which orbit frames are undefined.
const MIN_SIN_FLIGHT: f64 = 1e-12;

fn unit_h(r_i: &Vector3<f64>, v_i: &Vector3<f64>) -> Option<Vector3<f64>> {
    let h = r_i.cross(v_i);
    let scale = r_i.norm() * v_i.norm();
    if !(scale.is_finite() && scale > 0.0) || h.norm() <= MIN_SIN_FLIGHT * scale {
        return None;
    }
    Some(h / h.norm())
}

/// Quaternion of a matrix whose columns are the frame's axes in inertial components (frame → inertial).
fn matrix_to_quat(m: &Matrix3<f64>) -> UnitQuaternion<f64> {
    // Columns are orthonormal by construction; Shepperd never fails on a finite rotation matrix.
    dcm::to_quat(m).unwrap_or_else(UnitQuaternion::identity)
}

fn from_axes(x: Vector3<f64>, y: Vector3<f64>, z: Vector3<f64>) -> UnitQuaternion<f64> {
    matrix_to_quat(&Matrix3::from_columns(&[x, y, z]))
}

/// Seed A trajectory frame: `q_io` with `X = v̂`, `Y = ĥ`, `Z = X × Y` (DIGEST A.3).
///
/// ```
/// use adcs_sim::frames::q_i_traj;
/// use nalgebra::Vector3;
/// let q = q_i_traj(&Vector3::new(7e6, 0.0, 0.0), &Vector3::new(0.0, 7.5e3, 0.0)).unwrap();
/// assert!((q * Vector3::x() - Vector3::y()).norm() < 1e-15); // X along the velocity
/// assert!((q * Vector3::z() - Vector3::x()).norm() < 1e-15); // Z radial up
/// ```
pub fn q_i_traj(r_i: &Vector3<f64>, v_i: &Vector3<f64>) -> Option<UnitQuaternion<f64>> {
    let y = unit_h(r_i, v_i)?;
    let x = v_i / v_i.norm();
    Some(from_axes(x, y, x.cross(&y)))
}

/// Radial orbital frame: `q_i_or` with `Z = r̂`, `Y = ĥ`, `X = Y × Z`.
///
/// ```
/// use adcs_sim::frames::q_i_orbital_radial;
/// use nalgebra::Vector3;
/// let q = q_i_orbital_radial(&Vector3::new(7e6, 0.0, 0.0), &Vector3::new(100.0, 7.5e3, 0.0)).unwrap();
/// assert!((q * Vector3::z() - Vector3::x()).norm() < 1e-15);
/// ```
pub fn q_i_orbital_radial(r_i: &Vector3<f64>, v_i: &Vector3<f64>) -> Option<UnitQuaternion<f64>> {
    let y = unit_h(r_i, v_i)?;
    let z = r_i / r_i.norm();
    Some(from_axes(y.cross(&z), y, z))
}

/// LVLH: `q_i_lvlh` with `x = ĥ × r̂` (along-track), `y = −ĥ`, `z = −r̂` (nadir).
///
/// ```
/// use adcs_sim::frames::q_i_lvlh;
/// use nalgebra::Vector3;
/// let q = q_i_lvlh(&Vector3::new(7e6, 0.0, 0.0), &Vector3::new(0.0, 7.5e3, 0.0)).unwrap();
/// assert!((q * Vector3::z() + Vector3::x()).norm() < 1e-15); // nadir
/// assert!((q * Vector3::y() + Vector3::z()).norm() < 1e-15); // −orbit normal
/// ```
pub fn q_i_lvlh(r_i: &Vector3<f64>, v_i: &Vector3<f64>) -> Option<UnitQuaternion<f64>> {
    let h = unit_h(r_i, v_i)?;
    let rhat = r_i / r_i.norm();
    Some(from_axes(h.cross(&rhat), -h, -rhat))
}

/// Seed B quasi-inertial frame: `q_i_cz` with `Z₂ = ĥ`, `Z₃` toward the ascending node, `Z₁ = Z₂ × Z₃`
/// (DIGEST B.1). `None` for a degenerate or equatorial orbit (|k × ĥ| < 1e-9).
///
/// ```
/// use adcs_sim::frames::q_i_cz;
/// use nalgebra::Vector3;
/// // Polar orbit crossing the equator northbound on the x axis: node along x, normal along −y.
/// let q = q_i_cz(&Vector3::new(7e6, 0.0, 0.0), &Vector3::new(0.0, 0.0, 7.5e3)).unwrap();
/// assert!((q * Vector3::z() - Vector3::x()).norm() < 1e-15);
/// assert!((q * Vector3::y() + Vector3::y()).norm() < 1e-15);
/// ```
pub fn q_i_cz(r_i: &Vector3<f64>, v_i: &Vector3<f64>) -> Option<UnitQuaternion<f64>> {
    let z2 = unit_h(r_i, v_i)?;
    let n = Vector3::z().cross(&z2);
    if n.norm() < 1e-9 {
        return None;
    }
    let z3 = n / n.norm();
    Some(from_axes(z2.cross(&z3), z2, z3))
}

/// Angular velocity of the trajectory / radial orbital frame w.r.t. inertial, in inertial components,
/// `ω = r × v / r²` (exact for the radial frame; the orbit-normal rotation rate).
///
/// ```
/// use adcs_sim::frames::omega_orbit_i;
/// use nalgebra::Vector3;
/// let w = omega_orbit_i(&Vector3::new(7e6, 0.0, 0.0), &Vector3::new(0.0, 7e3, 0.0));
/// assert!((w.z - 1e-3).abs() < 1e-15);
/// ```
pub fn omega_orbit_i(r_i: &Vector3<f64>, v_i: &Vector3<f64>) -> Vector3<f64> {
    r_i.cross(v_i) / r_i.norm_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> (Vector3<f64>, Vector3<f64>) {
        (
            Vector3::new(4.1e6, -3.2e6, 4.4e6),
            Vector3::new(2.1e3, 6.5e3, 1.9e3),
        )
    }

    #[test]
    fn orbit_frames_are_right_handed_and_consistent() {
        // Tolerances 1e-12: orthonormal construction in f64.
        let (r, v) = state();
        let h = r.cross(&v).normalize();
        let rhat = r.normalize();
        let t = q_i_traj(&r, &v).unwrap();
        assert!((t * Vector3::x() - v.normalize()).norm() < 1e-12);
        assert!((t * Vector3::y() - h).norm() < 1e-12);
        let o = q_i_orbital_radial(&r, &v).unwrap();
        assert!((o * Vector3::z() - rhat).norm() < 1e-12);
        let l = q_i_lvlh(&r, &v).unwrap();
        // LVLH = radial orbital frame rotated by π about its x axis.
        let rel = o.inverse() * l;
        assert!((rel * Vector3::x() - Vector3::x()).norm() < 1e-12);
        assert!((rel * Vector3::z() + Vector3::z()).norm() < 1e-12);
        let cz = q_i_cz(&r, &v).unwrap();
        let z3 = cz * Vector3::z();
        assert!(z3.z.abs() < 1e-12, "node direction lies in the equator");
        assert!(z3.dot(&h).abs() < 1e-12);
        assert!((cz * Vector3::y() - h).norm() < 1e-12);
    }

    #[test]
    fn degenerate_orbit_frames_are_none() {
        let r = Vector3::new(7e6, 0.0, 0.0);
        assert!(q_i_traj(&r, &Vector3::new(1e3, 0.0, 0.0)).is_none()); // radial velocity
        assert!(q_i_lvlh(&r, &Vector3::zeros()).is_none());
        assert!(q_i_cz(&r, &Vector3::new(0.0, 7e3, 0.0)).is_none()); // equatorial: no node
    }

    #[test]
    fn precession_angle_matches_general_precession() {
        // The precession matrix moves the equinox by the general precession in longitude,
        // 5029.0966″/century (IAU 1976); in 13.35 years ≈ 671″. Tolerance 1″ (the matrix also contains the
        // ecliptic motion, < 0.5″ here).
        let e = Epoch::from_utc(2013, 5, 5, 0, 0, 0.0);
        let p = precession_iau76(&e);
        let t = e.centuries_tt();
        // Longitude of the J2000 equinox in the ecliptic of date: the J2000 equinox lags the equinox of date
        // by the accumulated precession in longitude, so its ecliptic longitude of date is −pA… with the
        // rotation convention here the J2000 x axis appears at +pA.
        let x_j2000_in_mod = p * Vector3::x();
        let eps = mean_obliquity_rad(&e);
        let ecl = rot1(eps) * x_j2000_in_mod;
        let lon = ecl.y.atan2(ecl.x) / ARCSEC_RAD;
        assert!(
            (lon - 5029.0966 * t).abs() < 1.0,
            "{lon} vs {}",
            5029.0966 * t
        );
    }

    #[test]
    fn earth_frame_rotation_rate() {
        // GMST advances by the sidereal rate: 360.9856° per UT1 day (IAU 1982). Tolerance 1e-6°: the T term.
        let e0 = Epoch::from_utc(2013, 5, 5, 0, 0, 0.0);
        let e1 = e0.add_seconds(86_400.0);
        let d = (gmst_rad(&e1) - gmst_rad(&e0))
            .to_degrees()
            .rem_euclid(360.0);
        assert!((d - 0.985_647_36).abs() < 1e-5, "{d}");
    }
}
