//! Implements the low-precision apparent Sun direction of Meeus, *Astronomical Algorithms* (2nd ed.,
//! 1998), ch. 25 "Solar coordinates, low accuracy" (the Newcomb-based expressions for L₀, M, e and the
//! equation of the centre C), with the apparent-place corrections made with this crate's nutation
//! ([`frames::Nutation`]: Δψ in longitude, Δε in obliquity) and the annual aberration −20.4898″/R.
//! It is the onboard reference for the sun-sensor update.
//!
//! ## Frames
//!
//! * [`sun_tod`]: **apparent direction, true equator and equinox of date** (what a sun sensor sees,
//!   expressed in the of-date frame). Checked against astropy's `get_sun` transformed to `TETE`.
//! * [`sun_j2000`]: the same apparent direction rotated to the **J2000 mean equator and equinox**
//!   (`rot_i_tod`, IAU 1976 precession + truncated nutation): the frame `_i` of the attitude `q_ib`.
//!   Checked against astropy's `get_sun` in `GCRS` (J2000 and GCRS differ by the 23 mas frame bias).
//!   The two frames differ by precession: 0.35° in 2025, 0.49° in 2035.
//!
//! ## Accuracy
//!
//! Meeus quotes 0.01° for this method. Measured against astropy over 2000–2050
//! (tests/tests/models_val_sun.rs, 120 instants): max 0.0094° in both frames, f64 and f32; the error
//! is along the ecliptic, a mean offset of ≈ +9″ (inherent to the method: Meeus' own examples 25.a
//! and 25.b differ by +10.4″ in apparent longitude) plus ≈ 9″ rms of the neglected lunar (≈ 3″ sin D)
//! and planetary perturbations. NOTE: this meets the 0.01° target with little margin; a truncated
//! VSOP87 would be the next step if a sensor ever needs better.
//! Time arguments are formed in `f64` and reduced before the `T` trigonometry (see [`time`](super::time)).

use super::frames::{self, Nutation};
use super::time::{Epoch, deg_to_rad_reduced};
use crate::Real;
use nalgebra::Vector3;

/// Astronomical unit, m (IAU 2012 Resolution B2, exact).
pub const AU_M: f64 = 149_597_870_700.0;
/// Annual aberration constant κ = 20.49552″ reduced to Meeus' 20.4898″ at R = 1 AU (his eq. 25.10).
const ABERRATION_ARCSEC: f64 = 20.4898;

/// The Sun seen from the Earth's centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunVector<T> {
    /// Unit vector towards the apparent Sun, in the frame named by the function that produced it.
    pub u: Vector3<T>,
    /// Earth–Sun distance, m.
    pub distance_m: T,
}

impl<T: Real> SunVector<T> {
    /// Position of the Sun (m), `u · distance_m`, for eclipse tests.
    ///
    /// ```
    /// use adcs_core::models::{sun, time::Epoch};
    /// let s = sun::sun_j2000::<f64>(Epoch::J2000_UTC);
    /// assert!((s.position_m().norm() / sun::AU_M - 0.983).abs() < 0.001); // near perihelion
    /// ```
    pub fn position_m(&self) -> Vector3<T> {
        self.u * self.distance_m
    }
}

/// Ecliptic longitude (apparent, of date), true obliquity and distance; the common core.
fn ecliptic<T: Real>(epoch: Epoch) -> (T, T, T) {
    let t = epoch.centuries_tt();
    let l0_deg = 280.466_46 + 36_000.769_83 * t + 0.000_303_2 * t * t;
    let m: T = deg_to_rad_reduced(357.529_11 + 35_999.050_29 * t - 0.000_153_7 * t * t);
    let e = T::lit(0.016_708_634 - 0.000_042_037 * t - 0.000_000_126_7 * t * t);
    let tt = T::lit(t);
    let deg = |x: f64| T::lit(x.to_radians());
    // Equation of the centre (Meeus eq. in ch. 25), radians.
    let c = (deg(1.914_602) - deg(0.004_817) * tt - deg(0.000_014) * tt * tt) * m.sin_cos_fast().0
        + (deg(0.019_993) - deg(0.000_101) * tt) * (m + m).sin_cos_fast().0
        + deg(0.000_289) * (m + m + m).sin_cos_fast().0;
    let nu = m + c;
    let r_au = T::lit(1.000_001_018) * (T::one() - e * e) / (T::one() + e * nu.sin_cos_fast().1);
    let n: Nutation<T> = Nutation::at(epoch);
    let l0: T = deg_to_rad_reduced(l0_deg);
    let aberration = deg(ABERRATION_ARCSEC / 3600.0) / r_au;
    let lambda = l0 + c + n.dpsi - aberration;
    (lambda, n.eps_true(), r_au * T::lit(AU_M))
}

/// Apparent Sun direction in the **true equator and equinox of date** frame, and its distance.
///
/// ```
/// use adcs_core::models::{sun, time::Epoch};
/// // Meeus example 25.a, 1992-10-13 0h TD: apparent α = 198.38083°, δ = −7.78507°, R = 0.99766 AU.
/// let e = Epoch::from_utc(1992, 10, 12, 23, 59, 0, 816_000_000).unwrap(); // 0h TT − 59.184 s
/// let s = sun::sun_tod::<f64>(e);
/// let ra = s.u.y.atan2(s.u.x).to_degrees() + 360.0;
/// let dec = s.u.z.asin().to_degrees();
/// assert!((ra - 198.38083).abs() < 0.003 && (dec + 7.78507).abs() < 0.003);
/// assert!((s.distance_m / sun::AU_M - 0.99766).abs() < 2e-5);
/// ```
pub fn sun_tod<T: Real>(epoch: Epoch) -> SunVector<T> {
    let (lambda, eps, dist) = ecliptic::<T>(epoch);
    let (sl, cl) = lambda.sin_cos_fast();
    let (se, ce) = eps.sin_cos_fast();
    SunVector {
        u: Vector3::new(cl, ce * sl, se * sl),
        distance_m: dist,
    }
}

/// Apparent Sun direction in the **J2000 mean equator and equinox** frame (`_i`), and its distance:
/// [`sun_tod`] rotated by [`frames::rot_i_tod`].
///
/// ```
/// use adcs_core::models::{sun, time::Epoch};
/// let e = Epoch::from_utc(2035, 3, 20, 0, 0, 0, 0).unwrap();
/// let a = sun::sun_tod::<f64>(e).u;
/// let b = sun::sun_j2000::<f64>(e).u;
/// // Of date and J2000 differ by ≈ 0.49° in 2035 (precession, mostly in longitude).
/// let ang = a.dot(&b).acos().to_degrees();
/// assert!(ang > 0.40 && ang < 0.55, "{ang}");
/// ```
pub fn sun_j2000<T: Real>(epoch: Epoch) -> SunVector<T> {
    let s = sun_tod::<T>(epoch);
    let u = crate::math::lin3::mat_vec(&frames::rot_i_tod::<T>(epoch), &s.u);
    // Renormalise: the rotation is orthonormal to rounding; keep |u| = 1 exactly in f32 use.
    let n = crate::math::vector::norm(&u);
    SunVector {
        u: if n > T::zero() { u / n } else { s.u },
        distance_m: s.distance_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equinox_and_solstice_directions() {
        // 2024 March equinox 03:06 UTC: apparent λ = 0 → u_tod ≈ +x. Solstice 2024-06-20 20:51 UTC:
        // λ = 90° → declination = true obliquity ≈ 23.436°. Tolerance 0.01° (method accuracy).
        let eq = Epoch::from_utc(2024, 3, 20, 3, 6, 0, 0).unwrap();
        let u = sun_tod::<f64>(eq).u;
        assert!(u.y.atan2(u.x).to_degrees().abs() < 0.01);
        let so = Epoch::from_utc(2024, 6, 20, 20, 51, 0, 0).unwrap();
        let u = sun_tod::<f64>(so).u;
        assert!((u.z.asin().to_degrees() - 23.436).abs() < 0.01);
    }

    #[test]
    fn f32_matches_f64() {
        // f32 within 2e-6 rad (0.0001°) of f64: angles < 2π in f32 resolve 4.8e-7 rad; a few ops.
        for y in [2000, 2013, 2026, 2049] {
            let e = Epoch::from_utc(y, 7, 4, 5, 6, 7, 0).unwrap();
            let a = sun_j2000::<f64>(e);
            let b = sun_j2000::<f32>(e);
            let d = (b.u.cast::<f64>() - a.u).norm();
            assert!(d < 2e-6, "{y}: {d}");
            assert!((f64::from(b.distance_m) / a.distance_m - 1.0).abs() < 1e-6);
            assert!((b.u.norm() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn distance_within_orbit_bounds() {
        // Perihelion 0.98329 AU, aphelion 1.01671 AU: every sample inside, both ends approached.
        let mut lo = f64::MAX;
        let mut hi = f64::MIN;
        for d in 0..366 {
            let e = Epoch::from_utc(2030, 1, 1, 0, 0, 0, 0)
                .unwrap()
                .add_seconds(d as f64 * 86_400.0);
            let r = sun_tod::<f64>(e).distance_m / AU_M;
            lo = lo.min(r);
            hi = hi.max(r);
        }
        assert!(
            lo > 0.9832 && lo < 0.9835 && hi < 1.0168 && hi > 1.0165,
            "{lo} {hi}"
        );
    }
}
