//! Conical Earth shadow with penumbra: the fraction of the solar disk visible from the satellite.
//!
//! Montenbruck & Gill, *Satellite Orbits* (2000), §3.4.2: with the apparent radii of the Sun
//! `a = asin(R_☉/|s − r|)` and the Earth `b = asin(R⊕/|r|)` and their apparent separation `c` (angle between
//! `−r` and `s − r`), the occulted part of the solar disk is the overlap of two circles of radii a, b at
//! distance c on the sky, `A = a² acos(x/a) + b² acos((c − x)/b) − c y`, `x = (c² + a² − b²)/(2c)`,
//! `y = √(a² − x²)`; visible fraction `ν = 1 − A/(π a²)`. Full light for c ≥ a + b, umbra for c ≤ b − a,
//! annular (only for b < a, not met in LEO) `ν = 1 − b²/a²`. The Earth is a sphere of radius
//! [`R_EARTH_SHADOW_M`]; NOTE atmospheric refraction and oblateness are neglected (≈ 1–2 s on the shadow
//! entry time in LEO).

use super::sun::R_SUN_M;
use nalgebra::Vector3;

/// Earth radius used for the shadow (m): WGS-84 equatorial.
pub const R_EARTH_SHADOW_M: f64 = 6_378_137.0;

/// Fraction (0 = umbra, 1 = full Sun) of the solar disk seen from `r_sat` (m) with the Sun at `r_sun` (m),
/// both geocentric, same frame.
///
/// ```
/// use adcs_sim::environment::eclipse::sunlit_fraction;
/// use nalgebra::Vector3;
/// let sun = Vector3::new(1.496e11, 0.0, 0.0);
/// assert_eq!(sunlit_fraction(&Vector3::new(7e6, 0.0, 0.0), &sun), 1.0);   // day side
/// assert_eq!(sunlit_fraction(&Vector3::new(-7e6, 0.0, 0.0), &sun), 0.0);  // behind the Earth
/// ```
pub fn sunlit_fraction(r_sat: &Vector3<f64>, r_sun: &Vector3<f64>) -> f64 {
    let to_sun = r_sun - r_sat;
    let d_sun = to_sun.norm();
    let d_earth = r_sat.norm();
    if !(d_sun > R_SUN_M && d_earth > R_EARTH_SHADOW_M) {
        // Inside a body or non-finite input: report darkness for the Earth, light otherwise.
        return if d_earth.is_finite() && d_earth <= R_EARTH_SHADOW_M {
            0.0
        } else {
            1.0
        };
    }
    let cos_c = (-r_sat).dot(&to_sun) / (d_earth * d_sun);
    // Full light and umbra decided without trigonometry (most of every orbit): c ≥ a + b ⇔
    // cos c ≤ cos(a + b), c ≤ b − a ⇔ cos c ≥ cos(b − a), with cos and sin of a, b from sin a = R☉/d☉,
    // sin b = R⊕/r. Only the penumbra needs the angles.
    let (sa, sb) = (R_SUN_M / d_sun, R_EARTH_SHADOW_M / d_earth);
    let (ca, cb) = ((1.0 - sa * sa).sqrt(), (1.0 - sb * sb).sqrt());
    if cos_c <= ca * cb - sa * sb {
        return 1.0;
    }
    if sb > sa && cos_c >= ca * cb + sa * sb {
        return 0.0;
    }
    let a = sa.asin();
    let b = sb.asin();
    let c = cos_c.clamp(-1.0, 1.0).acos();
    if c >= a + b {
        1.0
    } else if c <= b - a {
        0.0
    } else if c <= a - b {
        1.0 - (b * b) / (a * a)
    } else {
        let x = (c * c + a * a - b * b) / (2.0 * c);
        let y = (a * a - x * x).max(0.0).sqrt();
        let area = a * a * (x / a).clamp(-1.0, 1.0).acos()
            + b * b * ((c - x) / b).clamp(-1.0, 1.0).acos()
            - c * y;
        (1.0 - area / (std::f64::consts::PI * a * a)).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry(c_rad: f64, d_earth: f64) -> (Vector3<f64>, Vector3<f64>) {
        // Satellite placed so that the Earth's centre appears at angle c from the Sun, with the Sun exactly
        // along +x as seen from the satellite (no parallax).
        let sat = -d_earth * Vector3::new(c_rad.cos(), c_rad.sin(), 0.0);
        let sun = sat + Vector3::new(1.496e11, 0.0, 0.0);
        (sat, sun)
    }

    #[test]
    fn penumbra_is_monotonic_and_spans_zero_to_one() {
        let d = 6_928e3;
        let b = (R_EARTH_SHADOW_M / d).asin();
        let mut last = -1.0;
        for k in 0..=400 {
            let c = b - 0.01 + 0.02 * f64::from(k) / 400.0;
            let (sat, sun) = geometry(c, d);
            let f = sunlit_fraction(&sat, &sun);
            assert!(f >= last - 1e-12, "not monotonic at c = {c}");
            assert!((0.0..=1.0).contains(&f));
            last = f;
        }
        assert_eq!(last, 1.0);
    }

    #[test]
    fn half_disk_at_the_limb() {
        // Sun centre exactly on the Earth's limb (c = b): the limb is nearly straight across the small solar
        // disk, so ν ≈ 1/2 plus a curvature term of order a/b ≈ 0.004 (the limb bends toward the Earth's
        // centre, so slightly less than half the disk is covered). Tolerance a/b.
        let d = 6_928e3;
        let b = (R_EARTH_SHADOW_M / d).asin();
        let (sat, sun) = geometry(b, d);
        let a = (R_SUN_M / (sun - sat).norm()).asin();
        let f = sunlit_fraction(&sat, &sun);
        assert!((f - 0.5).abs() < a / b, "{f}");
        assert!(
            f > 0.5,
            "the convex Earth disk covers slightly less than half"
        );
    }

    #[test]
    fn degenerate_inputs() {
        let sun = Vector3::new(1.496e11, 0.0, 0.0);
        assert_eq!(sunlit_fraction(&Vector3::zeros(), &sun), 0.0);
        assert_eq!(
            sunlit_fraction(&Vector3::new(f64::NAN, 0.0, 0.0), &sun),
            1.0
        );
    }
}
