//! Earth rotation and the inertial frames of the onboard models: GMST (IAU 1982), a truncated IAU 1980
//! nutation, IAU 1976 precession, and the rotations ECEF ↔ true-of-date ↔ mean-of-date ↔ J2000 and
//! TEME → ECEF / J2000 (the classical FK5 chain of Vallado, *Fundamentals of Astrodynamics*, 4th ed.,
//! §3.7; coefficients from the IAU resolutions as tabulated in Meeus, *Astronomical Algorithms*, 2nd ed.,
//! chs. 12, 21, 22).
//!
//! Frames: `_e` ECEF (ITRF with polar motion neglected), `_tod` true equator and equinox of date,
//! `_mod` mean equator and equinox of date, `_i` J2000 mean equator and equinox (≈ GCRF; the 23 mas
//! frame bias is neglected), `_teme` the SGP4 output frame (true equator, mean equinox).
//! A matrix `rot_ab` maps b-components to a: `v_a = rot_ab * v_b`.
//!
//! ## Approximations and their size
//!
//! * UT1 − UTC ignored (≤ 0.9 s): ≤ 6.6·10⁻⁵ rad (13.5″) of Earth rotation; the largest term here.
//! * Polar motion ignored: ≤ 0.5″ (2.4·10⁻⁶ rad).
//! * Nutation: the four largest terms of the IAU 1980 series (Meeus ch. 22); error ≤ 0.5″ in Δψ and
//!   ≤ 0.1″ in Δε. The equation of the equinoxes is Δψ cos ε (the 1994 0.0026″ sin Ω terms dropped).
//! * Precession IAU 1976: within 0.1″ of IAU 2006 over 2000–2050.
//!
//! All in all the ECEF → J2000 rotation is good to about 15″ (0.004°), dominated by UT1 − UTC.
//! Angles are formed in `f64` (see [`time`](super::time)) and reduced before the trigonometry in `T`.

use super::time::{Epoch, deg_to_rad_reduced};
use crate::Real;
use crate::math::lin3;
use nalgebra::Matrix3;

/// Arcseconds to degrees.
const ARCSEC_DEG: f64 = 1.0 / 3600.0;

/// Passive rotation about x by `a` (frame rotation): `R1(a) = [[1,0,0],[0,c,s],[0,−s,c]]`.
pub fn r1<T: Real>(a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos_fast();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(o, z, z, z, c, s, z, -s, c)
}

/// Passive rotation about y by `a`: `R2(a) = [[c,0,−s],[0,1,0],[s,0,c]]`.
pub fn r2<T: Real>(a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos_fast();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(c, z, -s, z, o, z, s, z, c)
}

/// Passive rotation about z by `a`: `R3(a) = [[c,s,0],[−s,c,0],[0,0,1]]`.
///
/// ```
/// use adcs_core::models::frames::r3;
/// use nalgebra::Vector3;
/// // The x axis of a frame turned by +90° about z is seen along −y of the new frame.
/// let v = r3(core::f64::consts::FRAC_PI_2) * Vector3::new(0.0, 1.0, 0.0);
/// assert!((v - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
/// ```
pub fn r3<T: Real>(a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos_fast();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(c, s, z, -s, c, z, z, z, o)
}

/// Greenwich mean sidereal time (IAU 1982, Aoki et al.; the expression SGP4's TEME is defined with),
/// degrees in `f64`, not reduced: `280.46061837 + 360.98564736629 d + 0.000387933 T² − T³/38 710 000`
/// with d = JD_UT1 − 2 451 545.0, T = d / 36 525 (Meeus eq. 12.4).
fn gmst_deg(epoch: Epoch) -> f64 {
    let d = epoch.days_since_j2000_ut1();
    let t = d / 36_525.0;
    280.460_618_37 + 360.985_647_366_29 * d + 0.000_387_933 * t * t - t * t * t / 38_710_000.0
}

/// Greenwich mean sidereal time (IAU 1982), radians in [0, 2π), UT1 ≈ UTC.
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// // Meeus example 12.a: 1987-04-10 0h UT, GMST = 13h10m46.3668s = 197.693195°.
/// let e = Epoch::from_utc(1987, 4, 10, 0, 0, 0, 0).unwrap();
/// let g: f64 = frames::gmst(e);
/// assert!((g.to_degrees() - 197.693195).abs() < 1e-5);
/// ```
pub fn gmst<T: Real>(epoch: Epoch) -> T {
    deg_to_rad_reduced(gmst_deg(epoch))
}

/// Nutation angles of date (truncated IAU 1980, four terms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nutation<T> {
    /// Nutation in longitude Δψ, rad.
    pub dpsi: T,
    /// Nutation in obliquity Δε, rad.
    pub deps: T,
    /// Mean obliquity of the ecliptic ε₀ (IAU 1980), rad.
    pub eps_mean: T,
}

impl<T: Real> Nutation<T> {
    /// True obliquity ε = ε₀ + Δε, rad.
    ///
    /// ```
    /// use adcs_core::models::{frames::Nutation, time::Epoch};
    /// let n: Nutation<f64> = Nutation::at(Epoch::J2000_UTC);
    /// assert!((n.eps_true() - n.eps_mean - n.deps).abs() < 1e-15);
    /// ```
    pub fn eps_true(&self) -> T {
        self.eps_mean + self.deps
    }

    /// Equation of the equinoxes Δψ cos ε, rad (GAST − GMST).
    ///
    /// ```
    /// use adcs_core::models::{frames::Nutation, time::Epoch};
    /// let n: Nutation<f64> = Nutation::at(Epoch::J2000_UTC);
    /// assert!(n.equation_of_equinoxes().abs() < 9e-5); // |Δψ| ≤ 17.3″ ≈ 8.4e-5 rad
    /// ```
    pub fn equation_of_equinoxes(&self) -> T {
        self.dpsi * self.eps_true().sin_cos_fast().1
    }

    /// Nutation at `epoch` (TT): Meeus eq. 22.2 and the four largest terms of table 22.A,
    /// Δψ = −17.20″ sin Ω − 1.32″ sin 2L − 0.23″ sin 2L′ + 0.21″ sin 2Ω,
    /// Δε = 9.20″ cos Ω + 0.57″ cos 2L + 0.10″ cos 2L′ − 0.09″ cos 2Ω.
    ///
    /// ```
    /// use adcs_core::models::{frames::Nutation, time::Epoch};
    /// // Meeus example 22.a, 1987-04-10 0h TD: Δψ = −3.788″, Δε = +9.443″, ε₀ = 23°26′27.407″.
    /// let e = Epoch::from_utc(1987, 4, 9, 23, 59, 4, 816_000_000).unwrap(); // 0h TT (TT − UTC = 55.184 s)
    /// let n: Nutation<f64> = Nutation::at(e);
    /// let asec = |x: f64| x.to_degrees() * 3600.0;
    /// assert!((asec(n.dpsi) + 3.788).abs() < 0.5 && (asec(n.deps) - 9.443).abs() < 0.1);
    /// assert!((asec(n.eps_mean) - (23.0 * 3600.0 + 26.0 * 60.0 + 27.407)).abs() < 0.01);
    /// ```
    pub fn at(epoch: Epoch) -> Self {
        let t = epoch.centuries_tt();
        // Arguments reduced in f64, series in T (terms ≤ 17.2″: T's rounding is far below 0.01″),
        // so the f32 build needs no double-precision trigonometry.
        let om: T = deg_to_rad_reduced(125.044_52 - 1_934.136_261 * t);
        let l: T = deg_to_rad_reduced(280.466_5 + 36_000.769_8 * t);
        let lp: T = deg_to_rad_reduced(218.316_5 + 481_267.881_3 * t);
        let (so, co) = om.sin_cos_fast();
        let (s2o, c2o) = (om + om).sin_cos_fast();
        let (s2l, c2l) = (l + l).sin_cos_fast();
        let (s2lp, c2lp) = (lp + lp).sin_cos_fast();
        let k = |x: f64| T::lit((x * ARCSEC_DEG).to_radians());
        let dpsi = k(-17.20) * so - k(1.32) * s2l - k(0.23) * s2lp + k(0.21) * s2o;
        let deps = k(9.20) * co + k(0.57) * c2l + k(0.10) * c2lp - k(0.09) * c2o;
        let eps0 = 84_381.448 - 46.815_0 * t - 0.000_59 * t * t + 0.001_813 * t * t * t;
        Self {
            dpsi,
            deps,
            eps_mean: T::lit((eps0 * ARCSEC_DEG).to_radians()),
        }
    }
}

/// Greenwich apparent sidereal time GAST = GMST + Δψ cos ε, radians in [0, 2π).
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// let e = Epoch::from_utc(2025, 1, 1, 0, 0, 0, 0).unwrap();
/// let d: f64 = frames::gast::<f64>(e) - frames::gmst::<f64>(e);
/// assert!(d.abs() < 9e-5); // |equation of equinoxes| ≤ 1.2 s of time
/// ```
pub fn gast<T: Real>(epoch: Epoch) -> T {
    let n: Nutation<T> = Nutation::at(epoch);
    let g = gmst::<T>(epoch) + n.equation_of_equinoxes();
    if g < T::zero() {
        g + T::two_pi()
    } else if g >= T::two_pi() {
        g - T::two_pi()
    } else {
        g
    }
}

/// IAU 1976 precession, `rot_mod_i`: J2000 mean → mean of date, `R3(−z) R2(θ) R3(−ζ)` (Meeus eq. 21.3).
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// use nalgebra::Vector3;
/// // After 25 years the J2000 pole has moved by θ ≈ 2004.31″·0.25 ≈ 0.139° in the mean-of-date frame.
/// let p: nalgebra::Matrix3<f64> = frames::rot_mod_i(Epoch::from_utc(2025, 1, 1, 12, 0, 0, 0).unwrap());
/// let ang = (p * Vector3::z()).dot(&Vector3::z()).acos().to_degrees();
/// assert!((ang - 2004.3109 * 0.25 / 3600.0).abs() < 1e-4);
/// ```
pub fn rot_mod_i<T: Real>(epoch: Epoch) -> Matrix3<T> {
    let t = epoch.centuries_tt();
    let zeta = (2_306.218_1 * t + 0.301_88 * t * t + 0.017_998 * t * t * t) * ARCSEC_DEG;
    let z = (2_306.218_1 * t + 1.094_68 * t * t + 0.018_203 * t * t * t) * ARCSEC_DEG;
    let theta = (2_004.310_9 * t - 0.426_65 * t * t - 0.041_833 * t * t * t) * ARCSEC_DEG;
    let m = lin3::mat_mul(
        &r3(T::lit(-z.to_radians())),
        &r2(T::lit(theta.to_radians())),
    );
    lin3::mat_mul(&m, &r3(T::lit(-zeta.to_radians())))
}

/// Nutation, `rot_tod_mod`: mean of date → true of date, `R1(−ε) R3(−Δψ) R1(ε₀)`.
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// let n: nalgebra::Matrix3<f64> = frames::rot_tod_mod(Epoch::J2000_UTC);
/// assert!((n - nalgebra::Matrix3::identity()).abs().max() < 1e-4); // nutation ≤ 20″ ≈ 1e-4 rad
/// ```
pub fn rot_tod_mod<T: Real>(epoch: Epoch) -> Matrix3<T> {
    let n: Nutation<T> = Nutation::at(epoch);
    lin3::mat_mul(
        &lin3::mat_mul(&r1(-n.eps_true()), &r3(-n.dpsi)),
        &r1(n.eps_mean),
    )
}

/// True of date → J2000: `rot_i_tod = Pᵀ Nᵀ`.
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// let e = Epoch::from_utc(2035, 1, 1, 0, 0, 0, 0).unwrap();
/// let m: nalgebra::Matrix3<f64> = frames::rot_i_tod(e);
/// assert!((m * m.transpose() - nalgebra::Matrix3::identity()).norm() < 1e-12);
/// ```
pub fn rot_i_tod<T: Real>(epoch: Epoch) -> Matrix3<T> {
    lin3::mat_mul(
        &lin3::transpose(&rot_mod_i::<T>(epoch)),
        &lin3::transpose(&rot_tod_mod::<T>(epoch)),
    )
}

/// ECEF → true of date: `R3(−GAST)` (polar motion neglected).
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// let m: nalgebra::Matrix3<f64> = frames::rot_tod_e(Epoch::J2000_UTC);
/// assert!((m.m33 - 1.0).abs() < 1e-15);
/// ```
pub fn rot_tod_e<T: Real>(epoch: Epoch) -> Matrix3<T> {
    r3(-gast::<T>(epoch))
}

/// ECEF → J2000: `rot_i_e = Pᵀ Nᵀ R3(−GAST)`.
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// use nalgebra::Vector3;
/// let e = Epoch::from_utc(2025, 6, 1, 0, 0, 0, 0).unwrap();
/// let m: nalgebra::Matrix3<f64> = frames::rot_i_e(e);
/// // The Earth's rotation axis is the J2000 pole to within precession-nutation (≈ 0.14°).
/// assert!((m * Vector3::z()).dot(&Vector3::z()) > (0.2_f64).to_radians().cos());
/// ```
pub fn rot_i_e<T: Real>(epoch: Epoch) -> Matrix3<T> {
    lin3::mat_mul(&rot_i_tod::<T>(epoch), &rot_tod_e::<T>(epoch))
}

/// TEME → ECEF: `R3(GMST)` with the IAU 1982 GMST (Vallado §3.7.4; polar motion neglected).
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// let e = Epoch::J2000_UTC;
/// let m: nalgebra::Matrix3<f64> = frames::rot_e_teme(e);
/// let g: f64 = frames::gmst(e);
/// assert!((m.m11 - g.cos()).abs() < 1e-15 && (m.m12 - g.sin()).abs() < 1e-15);
/// ```
pub fn rot_e_teme<T: Real>(epoch: Epoch) -> Matrix3<T> {
    r3(gmst::<T>(epoch))
}

/// TEME → true of date: `R3(−Eq_eq)`, the equation of the equinoxes (≤ 1.2 s of time ≈ 17.3″).
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// let m: nalgebra::Matrix3<f64> = frames::rot_tod_teme(Epoch::J2000_UTC);
/// assert!(m.m12.abs() < 9e-5);
/// ```
pub fn rot_tod_teme<T: Real>(epoch: Epoch) -> Matrix3<T> {
    let n: Nutation<T> = Nutation::at(epoch);
    r3(-n.equation_of_equinoxes())
}

/// TEME → J2000: `rot_i_teme = Pᵀ Nᵀ R3(−Eq_eq)` (same approximations as the module's).
///
/// ```
/// use adcs_core::models::{frames, time::Epoch};
/// let e = Epoch::from_utc(2024, 1, 1, 0, 0, 0, 0).unwrap();
/// let a: nalgebra::Matrix3<f64> = frames::rot_i_teme(e);
/// let b = frames::rot_i_e::<f64>(e) * frames::rot_e_teme::<f64>(e);
/// assert!((a - b).norm() < 1e-10); // the two paths agree (GMST ~3e6° in f64 resolves 1e-11 rad)
/// ```
pub fn rot_i_teme<T: Real>(epoch: Epoch) -> Matrix3<T> {
    lin3::mat_mul(&rot_i_tod::<T>(epoch), &rot_tod_teme::<T>(epoch))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gmst_meeus_example_12b() {
        // Meeus example 12.b: 1987-04-10 19:21:00 UT, GMST = 8h34m57.0896s = 128.7378734°.
        // Tolerance 1e-6 deg: the book's value is printed to 1e-4 s of time = 4e-7 deg.
        let e = Epoch::from_utc(1987, 4, 10, 19, 21, 0, 0).unwrap();
        let g: f64 = gmst(e);
        assert!(
            (g.to_degrees() - 128.737_873_4).abs() < 1e-6,
            "{}",
            g.to_degrees()
        );
        // f32 within 2e-6 rad of f64 (f32 resolution of an angle < 2π is 4.8e-7 rad; trig adds little).
        let g32: f32 = gmst(e);
        assert!((f64::from(g32) - g).abs() < 2e-6);
    }

    #[test]
    fn gast_meeus_example_12a() {
        // Meeus example 12.a: 1987-04-10 0h UT, apparent sidereal time 13h10m46.1351s = 197.6922296°.
        // Tolerance 1.5e-4 deg (0.54″): the truncated nutation is good to 0.5″ in Δψ, hence in Eq_eq.
        let e = Epoch::from_utc(1987, 4, 10, 0, 0, 0, 0).unwrap();
        let g: f64 = gast(e);
        assert!(
            (g.to_degrees() - 197.692_229_6).abs() < 1.5e-4,
            "{}",
            g.to_degrees()
        );
    }

    #[test]
    fn rotations_are_orthonormal_in_f32() {
        // f32 rotation products keep orthonormality to ~1e-6 (a few ulps per element).
        let e = Epoch::from_utc(2040, 7, 1, 3, 0, 0, 0).unwrap();
        for m in [
            rot_i_e::<f32>(e),
            rot_i_teme::<f32>(e),
            rot_e_teme::<f32>(e),
            rot_mod_i::<f32>(e),
        ] {
            assert!((m * m.transpose() - Matrix3::identity()).norm() < 2e-6);
            assert!((m.determinant() - 1.0).abs() < 2e-6);
        }
        let a = rot_i_e::<f64>(e);
        let b = rot_i_e::<f32>(e);
        // f32 within 2e-6 of f64 elementwise (angle resolution 4.8e-7 rad, three factors).
        assert!((a.cast::<f32>() - b).abs().max() < 2e-6);
    }

    #[test]
    fn precession_rate_is_50_arcsec_per_year() {
        // The equinox precesses ≈ 50.29″/yr in ecliptic longitude; ≈ 46.1″/yr in right ascension (m)
        // for the J2000 x axis seen in the mean-of-date frame (m = ζ + z ≈ 4612.4″/cy): 1e-3 relative.
        let e = Epoch::from_utc(2100, 1, 1, 12, 0, 0, 0).unwrap();
        let p = rot_mod_i::<f64>(e);
        let x = p * nalgebra::Vector3::x();
        let ra = x.y.atan2(x.x).to_degrees() * 3600.0;
        assert!((ra - 4612.4).abs() < 5.0, "{ra}");
    }
}
