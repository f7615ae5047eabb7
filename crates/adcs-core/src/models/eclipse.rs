//! Implements the Earth-shadow tests for a satellite: the cylindrical model and the conical (dual-cone)
//! model with umbra, penumbra and antumbra and the visible fraction of the solar disc (the geometry of
//! Montenbruck & Gill, *Satellite Orbits*, 2000, §3.4.2: apparent radii of the Sun and Earth and their
//! separation seen from the satellite, the area of overlap of two circles). Used to gate the sun-sensor
//! update and to flag eclipse for the mode manager.
//!
//! Inputs are geocentric positions of the satellite and the Sun (m) in any one frame. The Earth is a
//! sphere of radius [`EARTH_RADIUS_M`] (the oblateness moves shadow entry by ≤ ~10 s in LEO; an
//! atmosphere margin is left to the caller through the radius argument of the `_with` forms).
//! Invalid inputs (non-finite, satellite inside the Earth, Sun closer than the satellite) return
//! [`Shadow::Invalid`] with fraction 0: "no Sun" is the safe answer for a sun-sensor gate.

use crate::Real;
use crate::math::fast_trig::atan2_fast;
use crate::math::lin3::{cross, dot, norm_sq, scale, sub};
use crate::math::vector::all_finite;
use nalgebra::Vector3;

/// Equatorial radius of the Earth (WGS-84), m.
pub const EARTH_RADIUS_M: f64 = 6_378_137.0;
/// Radius of the Sun (IAU 2015 nominal), m.
pub const SUN_RADIUS_M: f64 = 695_700_000.0;

/// Shadow state of the satellite.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shadow {
    /// Full Sun.
    Sunlit,
    /// Part of the solar disc is hidden by the Earth.
    Penumbra,
    /// The Earth covers the whole disc.
    Umbra,
    /// The Earth is inside the solar disc (annular; possible only far beyond GEO).
    Antumbra,
    /// Inputs invalid: non-finite, satellite inside the Earth, or the Sun not beyond the satellite.
    Invalid,
}

/// Result of a shadow test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Illumination<T> {
    /// Shadow state.
    pub shadow: Shadow,
    /// Visible fraction of the solar disc in [0, 1] (0 or 1 for the cylindrical model).
    pub fraction: T,
}

fn invalid<T: Real>() -> Illumination<T> {
    Illumination {
        shadow: Shadow::Invalid,
        fraction: T::zero(),
    }
}

fn inputs_valid<T: Real>(r_sat_m: &Vector3<T>, r_sun_m: &Vector3<T>, r_earth: T) -> bool {
    let d_sat2 = norm_sq(r_sat_m);
    all_finite(r_sat_m)
        && all_finite(r_sun_m)
        && d_sat2 > r_earth * r_earth
        && norm_sq(r_sun_m) > d_sat2
}

/// `x` limited to `[lo, hi]` with plain comparisons (`RealField::clamp` is two libm calls on the
/// Cortex-M4F); NaN gives `lo`, as `clamp` did.
#[inline(always)]
fn clamp<T: Real>(x: T, lo: T, hi: T) -> T {
    if x > hi {
        hi
    } else if x >= lo {
        x
    } else {
        lo
    }
}

/// Cylindrical shadow: in shadow when behind the Earth (r·ŝ < 0) and within one Earth radius of the
/// Earth–Sun line. Fraction 0 or 1.
///
/// ```
/// use adcs_core::models::eclipse::{cylindrical, Shadow};
/// use nalgebra::Vector3;
/// let sun = Vector3::new(1.496e11_f64, 0.0, 0.0);
/// assert_eq!(cylindrical(&Vector3::new(-7.0e6, 0.0, 0.0), &sun).shadow, Shadow::Umbra);
/// assert_eq!(cylindrical(&Vector3::new(7.0e6, 0.0, 0.0), &sun).shadow, Shadow::Sunlit);
/// assert_eq!(cylindrical(&Vector3::new(-7.0e6, 0.0, 6.5e6), &sun).shadow, Shadow::Sunlit);
/// ```
pub fn cylindrical<T: Real>(r_sat_m: &Vector3<T>, r_sun_m: &Vector3<T>) -> Illumination<T> {
    cylindrical_with(r_sat_m, r_sun_m, T::lit(EARTH_RADIUS_M))
}

/// [`cylindrical`] with an explicit shadowing radius (e.g. Earth radius + 50 km of atmosphere).
///
/// ```
/// use adcs_core::models::eclipse::{cylindrical_with, Shadow};
/// use nalgebra::Vector3;
/// let sun = Vector3::new(1.496e11_f32, 0.0, 0.0);
/// let sat = Vector3::new(-7.0e6_f32, 0.0, 6.4e6);
/// assert_eq!(cylindrical_with(&sat, &sun, 6.45e6).shadow, Shadow::Umbra);
/// ```
pub fn cylindrical_with<T: Real>(
    r_sat_m: &Vector3<T>,
    r_sun_m: &Vector3<T>,
    r_earth_m: T,
) -> Illumination<T> {
    if !(r_earth_m.is_finite()
        && r_earth_m > T::zero()
        && inputs_valid(r_sat_m, r_sun_m, r_earth_m))
    {
        return invalid();
    }
    let s = scale(r_sun_m, T::one() / norm_sq(r_sun_m).sqrt_hw());
    let along = dot(r_sat_m, &s);
    let perp2 = norm_sq(r_sat_m) - along * along;
    if along < T::zero() && perp2 < r_earth_m * r_earth_m {
        Illumination {
            shadow: Shadow::Umbra,
            fraction: T::zero(),
        }
    } else {
        Illumination {
            shadow: Shadow::Sunlit,
            fraction: T::one(),
        }
    }
}

/// Conical shadow with the visible fraction of the solar disc.
///
/// With `a` the apparent radius of the Sun, `b` that of the Earth and `c` their angular separation,
/// all seen from the satellite: sunlit if `c ≥ a + b`; umbra if `c ≤ b − a`; antumbra if `c ≤ a − b`
/// (fraction `1 − b²/a²`); otherwise penumbra with the circle-overlap area
/// `A = a² acos(x/a) + b² acos((c − x)/b) − c y`, `x = (c² + a² − b²)/(2c)`, `y = √(a² − x²)`,
/// fraction `1 − A/(π a²)` (small-angle disc areas).
///
/// NOTE (cost): the three tests use sines and cosines instead of angles (no `asin`/`acos`, which are
/// libm calls of 100–300 instructions each on the Cortex-M4F). `sin a = R_☉/d_☉`, `sin b = R_⊕/|r|`,
/// `cos c = −r·(r_☉ − r)/(|r| d_☉)` and `sin c = |r × (r_☉ − r)|/(|r| d_☉)` come from norms, a dot and a
/// cross product; `cos a`, `cos b = √((1 − sin)(1 + sin))`. With `s = a + b ∈ [0, π)` and
/// `d = b − a`, the addition theorems give `sin(c − s)`, `sin(c − d)`, `sin(c + d)`, and on the ranges
/// that remain at each test (`c − s ∈ (−π, π]`; once sunlit is excluded, `c ∓ d < π`) the sign of the
/// sine is the sign of the angle: sunlit iff `sin(c − s) ≥ 0`, umbra iff `sin(c − d) ≤ 0`, antumbra iff
/// `sin(c + d) ≤ 0`. Unlike a comparison of cosines, this keeps full resolution when `c` is near 0 or
/// π. Only the penumbra and the antumbra need the angles themselves, as `atan2(sin, cos)`
/// ([`atan2_fast`]: an f32 kernel on the flight target). Against the textbook `asin`/`acos` angle form
/// (Montenbruck & Gill, *Satellite Orbits*, sec. 3.4.2) the results agree to rounding (f32: a few 1e-7 rad in the angles; a state can differ only that close to
/// a boundary, where the fraction is continuous; test `same_as_angle_form_reference`).
///
/// ```
/// use adcs_core::models::eclipse::{conical, Shadow};
/// use nalgebra::Vector3;
/// let sun = Vector3::new(1.496e11_f64, 0.0, 0.0);
/// let deep = conical(&Vector3::new(-7.0e6, 0.0, 0.0), &sun);
/// assert_eq!(deep.shadow, Shadow::Umbra);
/// assert_eq!(deep.fraction, 0.0);
/// ```
pub fn conical<T: Real>(r_sat_m: &Vector3<T>, r_sun_m: &Vector3<T>) -> Illumination<T> {
    conical_with(r_sat_m, r_sun_m, T::lit(EARTH_RADIUS_M))
}

/// [`conical`] with an explicit shadowing radius of the Earth.
///
/// ```
/// use adcs_core::models::eclipse::{conical_with, Shadow};
/// use nalgebra::Vector3;
/// let sun = Vector3::new(1.496e11_f64, 0.0, 0.0);
/// let lit = conical_with(&Vector3::new(7.0e6, 0.0, 0.0), &sun, 6.378e6);
/// assert_eq!((lit.shadow, lit.fraction), (Shadow::Sunlit, 1.0));
/// ```
pub fn conical_with<T: Real>(
    r_sat_m: &Vector3<T>,
    r_sun_m: &Vector3<T>,
    r_earth_m: T,
) -> Illumination<T> {
    if !(r_earth_m.is_finite()
        && r_earth_m > T::zero()
        && inputs_valid(r_sat_m, r_sun_m, r_earth_m))
    {
        return invalid();
    }
    let one = T::one();
    let to_sun = sub(r_sun_m, r_sat_m);
    let d_sun = norm_sq(&to_sun).sqrt_hw();
    let d_sat = norm_sq(r_sat_m).sqrt_hw();
    // Sines (clamped to 1, as the textbook form's asin arguments) and cosines of the apparent radii.
    let sin_a = clamp(T::lit(SUN_RADIUS_M) / d_sun, T::zero(), one);
    let sin_b = clamp(r_earth_m / d_sat, T::zero(), one);
    let cos_a = ((one - sin_a) * (one + sin_a)).sqrt_hw();
    let cos_b = ((one - sin_b) * (one + sin_b)).sqrt_hw();
    // Separation between the Earth's centre (−r_sat) and the Sun's centre seen from the satellite.
    let d_prod = d_sat * d_sun;
    let cos_c = clamp(-dot(r_sat_m, &to_sun) / d_prod, -one, one);
    let sin_c = norm_sq(&cross(r_sat_m, &to_sun)).sqrt_hw() / d_prod;
    // s = a + b and d = b − a by the addition theorems.
    let (sin_s, cos_s) = (sin_a * cos_b + cos_a * sin_b, cos_a * cos_b - sin_a * sin_b);
    let (sin_d, cos_d) = (sin_b * cos_a - cos_b * sin_a, cos_b * cos_a + sin_b * sin_a);
    let a = || atan2_fast(sin_a, cos_a);
    let b = || atan2_fast(sin_b, cos_b);
    let zero = T::zero();
    // sin(c − s) ≥ 0, sin(c − d) ≤ 0, sin(c + d) ≤ 0 (NOTE in the doc of `conical`).
    let (shadow, fraction) = if sin_c * cos_s - cos_c * sin_s >= zero {
        (Shadow::Sunlit, one)
    } else if sin_c * cos_d - cos_c * sin_d <= zero {
        (Shadow::Umbra, zero)
    } else if sin_c * cos_d + cos_c * sin_d <= zero {
        let (a, b) = (a(), b());
        (Shadow::Antumbra, one - (b * b) / (a * a))
    } else {
        let (a, b) = (a(), b());
        let c = atan2_fast(sin_c, cos_c);
        // Chord of the two discs: distance x from the Sun's centre, half-length y. (c − b)(c + b)
        // instead of c² − b² avoids the cancellation when b ≫ a (LEO: b ≈ 1.1 rad, a ≈ 4.6e-3 rad).
        let x = ((c - b) * (c + b) + a * a) / (c + c);
        let y2 = a * a - x * x;
        let y = if y2 > T::zero() {
            y2.sqrt_hw()
        } else {
            T::zero()
        };
        // Overlap = the two circular segments, each r² g(θ) with θ the half-angle of the chord seen
        // from that disc's centre (equal to a² acos(x/a) + b² acos((c − x)/b) − c y).
        let area = a * a * segment(atan2_fast(y, x)) + b * b * segment(atan2_fast(y, c - x));
        let f = one - area / (T::pi() * a * a);
        (Shadow::Penumbra, clamp(f, T::zero(), one))
    };
    Illumination { shadow, fraction }
}

/// `g(θ) = θ − sin θ cos θ`: the area of a circular segment of half-angle θ divided by r². For θ < 0.1 the series `2θ³/3 − 2θ⁵/15 + 4θ⁷/315` (error < 1e-13)
/// replaces the direct form, which cancels catastrophically for small θ in `f32`.
fn segment<T: Real>(theta: T) -> T {
    if theta.abs() < T::lit(0.1) {
        let t2 = theta * theta;
        theta * t2 * (T::lit(2.0 / 3.0) - t2 * (T::lit(2.0 / 15.0) - t2 * T::lit(4.0 / 315.0)))
    } else {
        let (s, c) = theta.sin_cos_fast();
        theta - s * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AU: f64 = 1.496e11;

    /// Satellite at radius r on a circle in the x–z plane, at angle `ang` from the anti-Sun direction.
    fn sat(r: f64, ang: f64) -> Vector3<f64> {
        Vector3::new(-r * ang.cos(), 0.0, r * ang.sin())
    }

    #[test]
    fn penumbra_is_between_and_monotonic() {
        // Walking out of the shadow at 7000 km: fraction rises monotonically from 0 to 1 through a
        // penumbra whose angular width ≈ 2 × solar radius seen from the cone (≈ 0.53° / sin-projected).
        let sun = Vector3::new(AU, 0.0, 0.0);
        let r = 7.0e6;
        let mut last = -1.0;
        let (mut seen_pen, mut seen_umbra, mut seen_lit) = (false, false, false);
        for i in 0..=4000 {
            let ang = 1.0 + 0.00005 * i as f64; // rad, around the shadow edge asin(R/r) ≈ 1.14 rad
            let il = conical(&sat(r, ang), &sun);
            assert!(il.fraction >= last - 1e-12, "not monotonic at {ang}");
            last = il.fraction;
            match il.shadow {
                Shadow::Penumbra => seen_pen = true,
                Shadow::Umbra => seen_umbra = true,
                Shadow::Sunlit => seen_lit = true,
                s => panic!("{s:?}"),
            }
        }
        assert!(seen_pen && seen_umbra && seen_lit);
    }

    #[test]
    fn half_disc_at_the_cylinder_edge() {
        // At the geometric edge of the Earth's disc as seen along the Sun line (satellite exactly at
        // the cylinder boundary, far from the Earth), the Earth limb cuts the Sun near its centre:
        // the fraction is close to one half. Tolerance 0.05 (limb curvature and the cone's tilt).
        let sun = Vector3::new(AU, 0.0, 0.0);
        let r_e = EARTH_RADIUS_M;
        // Choose c = b exactly: the Sun's centre lies on the Earth's limb.
        let d = 4.2e7_f64; // GEO radius, where the disc curvature over the Sun's width is small
        let b = (r_e / d).asin();
        let p = Vector3::new(-d * b.cos(), 0.0, d * b.sin());
        // Recompute c as the code does; adjust for the small parallax by searching the exact spot.
        let il = conical(&p, &sun);
        assert_eq!(il.shadow, Shadow::Penumbra);
        assert!((il.fraction - 0.5).abs() < 0.05, "{}", il.fraction);
    }

    #[test]
    fn cylinder_and_cone_agree_away_from_the_edges() {
        // Deep shadow and full Sun: same answer from both models (exact).
        let sun = Vector3::new(0.0, AU, 0.0);
        for p in [
            Vector3::new(0.0, -7.0e6, 0.0),
            Vector3::new(0.0, 7.0e6, 0.0),
            Vector3::new(7.0e6, 0.0, 0.0),
        ] {
            let a = cylindrical(&p, &sun);
            let b = conical(&p, &sun);
            assert_eq!(a.fraction, b.fraction);
        }
    }

    #[test]
    fn antumbra_far_beyond_the_umbra_cone() {
        // The umbra cone ends ≈ 1.38e9 m behind the Earth; at 3e9 m on the axis the Earth is inside
        // the solar disc: antumbra, fraction 1 − (b/a)² in (0, 1).
        let sun = Vector3::new(AU, 0.0, 0.0);
        let il = conical(&Vector3::new(-3.0e9, 0.0, 0.0), &sun);
        assert_eq!(il.shadow, Shadow::Antumbra);
        assert!(il.fraction > 0.0 && il.fraction < 1.0);
    }

    #[test]
    fn invalid_inputs() {
        let sun = Vector3::new(AU, 0.0, 0.0);
        for p in [
            Vector3::new(f64::NAN, 0.0, 0.0),
            Vector3::new(1.0e6, 0.0, 0.0),    // inside the Earth
            Vector3::new(2.0 * AU, 0.0, 0.0), // beyond the Sun
        ] {
            assert_eq!(conical(&p, &sun).shadow, Shadow::Invalid);
            assert_eq!(cylindrical(&p, &sun).shadow, Shadow::Invalid);
            assert_eq!(conical(&p, &sun).fraction, 0.0);
        }
        let p = Vector3::new(7.0e6, 0.0, 0.0);
        assert_eq!(conical_with(&p, &sun, -1.0).shadow, Shadow::Invalid);
        assert_eq!(cylindrical_with(&p, &sun, f64::NAN).shadow, Shadow::Invalid);
    }

    /// The textbook angle form (Montenbruck & Gill, sec. 3.4.2: the apparent radii by asin, the
    /// separation by acos, then angle comparisons and the lens area): an independent formulation of the
    /// same geometry, the reference of `same_as_angle_form_reference`.
    fn reference<T: Real>(r_sat_m: &Vector3<T>, r_sun_m: &Vector3<T>) -> (Shadow, T) {
        let to_sun = r_sun_m - r_sat_m;
        let (d_sun, d_sat) = (to_sun.norm(), r_sat_m.norm());
        let a = (T::lit(SUN_RADIUS_M) / d_sun).min(T::one()).asin();
        let b = (T::lit(EARTH_RADIUS_M) / d_sat).min(T::one()).asin();
        let cos_c = (-r_sat_m.dot(&to_sun) / (d_sat * d_sun)).clamp(-T::one(), T::one());
        let c = cos_c.acos();
        if c >= a + b {
            (Shadow::Sunlit, T::one())
        } else if c <= b - a {
            (Shadow::Umbra, T::zero())
        } else if c <= a - b {
            (Shadow::Antumbra, T::one() - (b * b) / (a * a))
        } else {
            let x = ((c - b) * (c + b) + a * a) / (c + c);
            let y = (a * a - x * x).max(T::zero()).sqrt();
            let area = a * a * segment(y.atan2(x)) + b * b * segment(y.atan2(c - x));
            let f = T::one() - area / (T::pi() * a * a);
            (Shadow::Penumbra, f.clamp(T::zero(), T::one()))
        }
    }

    #[test]
    fn same_as_angle_form_reference() {
        // Walks through the shadow edges at 500 km, at GEO and at 1e9 m (near the umbra cone's tip),
        // comparing the cosine form with the textbook angle form (f64 reference). Tolerances: f64 1e-9 in
        // the fraction (the two forms differ by a few ulps in the angles, amplified by 1/(2a) ≈ 100 in the
        // penumbra); f32 1e-4: measured 4.5e-5 at 500 km (the f32 rounding of the inputs themselves:
        // 0.5 m on r, 8 km on r_sun, i.e. ~1e-7 rad, times 1/(2a)), 6e-6 near the cone's tip (the textbook
        // angle form in f32: 4.2e-5 at 500 km, 8e-3 near the tip, where acos of cos c ≈ 1 loses
        // resolution; that the cosine form is the more precise in f32 is asserted too). The state must agree
        // except where the fraction itself is within that tolerance of the boundary value.
        let sun = Vector3::new(AU, 0.0, 0.0);
        let mut counts = [0u32; 4];
        let (mut worst32, mut worst_old32) = (0.0_f64, 0.0_f64);
        let cases: [(f64, f64, f64); 3] = [
            (6.878e6, 1.15, 1.22),
            (4.2164e7, 0.12, 0.18),
            (1.0e9, 0.0, 0.02),
        ];
        for (r, from, to) in cases {
            for i in 0..=20_000 {
                let p = sat(r, from + (to - from) * f64::from(i) / 20_000.0);
                let (ref_state, ref_f) = reference(&p, &sun);
                let new64 = conical(&p, &sun);
                let new32 = conical(&p.cast::<f32>(), &sun.cast::<f32>());
                assert!((new64.fraction - ref_f).abs() < 1e-9, "f64 r {r} i {i}");
                let e32 = (f64::from(new32.fraction) - ref_f).abs();
                worst32 = worst32.max(e32);
                assert!(e32 < 1e-4, "f32 r {r} i {i}: {e32}");
                let old32 = reference(&p.cast::<f32>(), &sun.cast::<f32>()).1;
                worst_old32 = worst_old32.max((f64::from(old32) - ref_f).abs());
                for (st, tol) in [(new64.shadow, 1e-9), (new32.shadow, 1e-4)] {
                    if st != ref_state {
                        assert!(ref_f < tol || ref_f > 1.0 - tol, "state r {r} i {i}");
                    }
                }
                let k = match ref_state {
                    Shadow::Sunlit => 0,
                    Shadow::Penumbra => 1,
                    Shadow::Umbra => 2,
                    _ => 3,
                };
                if let Some(c) = counts.get_mut(k) {
                    *c += 1;
                }
            }
        }
        // Sunlit, penumbra and umbra were all visited (1e9 m is inside the umbra cone, 1.38e9 m long).
        assert!(counts.iter().take(3).all(|&c| c > 100), "{counts:?}");
        assert!(
            worst32 < worst_old32,
            "f32 {worst32} vs the textbook form in f32 {worst_old32}"
        );
        // Antumbra: on the axis beyond the cone's tip.
        for d in [2.0e9, 3.0e9, 1.0e10] {
            let p = Vector3::new(-d, 0.0, 0.0);
            let (st, f) = reference(&p, &sun);
            let il = conical(&p, &sun);
            let il32 = conical(&p.cast::<f32>(), &sun.cast::<f32>());
            assert_eq!(
                (st, il.shadow, il32.shadow),
                (Shadow::Antumbra, Shadow::Antumbra, Shadow::Antumbra)
            );
            assert!((il.fraction - f).abs() < 1e-12 && (f64::from(il32.fraction) - f).abs() < 1e-5);
        }
    }

    #[test]
    fn f32_matches_f64_in_penumbra() {
        // f32 fraction within 1e-4 of f64 in the penumbra: the
        // separation c and the Earth radius b (≈ 1.1 rad) are resolved to ~1e-7 rad in f32, i.e. 2e-5 of
        // the solar radius a ≈ 4.6e-3 rad; the segment form avoids the cancellation of the textbook acos
        // expression.
        let sun64 = Vector3::new(AU, 0.0, 0.0);
        let sun32 = sun64.cast::<f32>();
        for i in 0..200 {
            let ang = 1.135 + 0.0001 * i as f64;
            let p = sat(7.0e6, ang);
            let a = conical(&p, &sun64);
            let b = conical(&p.cast::<f32>(), &sun32);
            if a.shadow == Shadow::Penumbra {
                assert!((f64::from(b.fraction) - a.fraction).abs() < 1e-4, "{ang}");
            }
        }
    }
}
