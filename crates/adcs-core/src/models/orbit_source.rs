//! Implements the onboard orbit source's input and frames: a two-line element set (TLE) parser (fixed
//! columns of the NORAD format as documented by CelesTrak / Vallado et al. 2006, "Revisiting Spacetrack
//! Report #3", AIAA 2006-6753), the state type, and the rotations of an SGP4 (TEME) state to J2000 and
//! ECEF by [`frames`]. The propagator is [`super::sgp4_near_earth`] (near-Earth SGP4, panic-free), for
//! flight and host alike; the simulator's truth orbit has its own SGP4 (`adcs_sim::orbit::tle`).
//!
//! ## Frames and approximations
//!
//! * SGP4 outputs TEME (true equator, mean equinox of date).
//! * TEME → ECEF: `R3(GMST)`, GMST IAU 1982 with UT1 ≈ UTC (≤ 0.9 s: ≤ 6.6e-5 rad, ≤ 450 m at
//!   7000 km); polar motion neglected (≤ 0.5″, ≤ 17 m).
//! * TEME → J2000: `R3(−Eq_eq)` to true of date, then the truncated nutation (≤ 0.5″ in Δψ,
//!   ≤ 0.1″ in Δε: ≤ 17 m at 7000 km) and IAU 1976 precession. No UT1 needed.
//! * All in `f64`: SGP4 is a double-precision theory; f32 would lose metres in the Kepler solve.
//!   On the M4F this is software `f64` (a propagation is a few thousand double operations).

use super::frames;
use super::time::Epoch;
use crate::error::ConfigError;
use nalgebra::Vector3;

/// Mean elements of a TLE (angles in radians), as SGP4 consumes them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tle {
    /// NORAD catalogue number (line 1 columns 3–7; digits only, Alpha-5 not supported).
    pub norad_id: u32,
    /// Epoch of the elements (UTC).
    pub epoch: Epoch,
    /// B* drag term, 1/Earth radii.
    pub bstar: f64,
    /// Inclination, rad.
    pub inclination_rad: f64,
    /// Right ascension of the ascending node (TEME), rad.
    pub raan_rad: f64,
    /// Eccentricity, in [0, 1).
    pub eccentricity: f64,
    /// Argument of perigee, rad.
    pub arg_perigee_rad: f64,
    /// Mean anomaly, rad.
    pub mean_anomaly_rad: f64,
    /// Kozai mean motion, revolutions per day.
    pub mean_motion_rev_per_day: f64,
}

/// Length of a TLE line (columns 1–69).
const LINE_LEN: usize = 69;

fn err(field: &'static str, allowed: &'static str) -> ConfigError {
    ConfigError::OutOfRange { field, allowed }
}

/// Bytes of columns `a..=b` (1-based, inclusive) of a line known to be 69 bytes long.
fn cols(line: &[u8], a: usize, b: usize) -> &[u8] {
    line.get(a - 1..b).unwrap_or(&[])
}

/// Trims ASCII spaces on both ends.
fn trim(s: &[u8]) -> &[u8] {
    let start = s.iter().position(|c| *c != b' ').unwrap_or(s.len());
    let end = s.iter().rposition(|c| *c != b' ').map_or(start, |e| e + 1);
    s.get(start..end).unwrap_or(&[])
}

/// Parses `[+-]digits[.digits]` (at most 15 significant digits) exactly as a correctly rounded
/// f64: the integer mantissa and the power of ten are exact in f64, so one division rounds once.
fn parse_decimal(s: &[u8]) -> Option<f64> {
    let s = trim(s);
    let (neg, body) = match s.first() {
        Some(b'-') => (true, s.get(1..)?),
        Some(b'+') => (false, s.get(1..)?),
        _ => (false, s),
    };
    let mut mant: u64 = 0;
    let mut frac_digits = 0_u32;
    let mut seen_point = false;
    for &c in body {
        match c {
            b'0'..=b'9' => {
                // Keep the mantissa exact in f64 (< 2^53); TLE fields have at most 13 digits.
                if mant >= (1 << 49) {
                    return None;
                }
                mant = mant
                    .wrapping_mul(10)
                    .wrapping_add(u64::from(c.wrapping_sub(b'0')));
                if seen_point {
                    frac_digits = frac_digits.saturating_add(1);
                }
            }
            b'.' if !seen_point => seen_point = true,
            _ => return None,
        }
    }
    if body.is_empty() || body == b"." {
        return None;
    }
    let mut p = 1.0_f64;
    for _ in 0..frac_digits.min(18) {
        p *= 10.0;
    }
    let v = mant as f64 / p;
    Some(if neg { -v } else { v })
}

/// Parses an unsigned integer field (spaces around allowed).
fn parse_uint(s: &[u8]) -> Option<u32> {
    let s = trim(s);
    if s.is_empty() || s.len() > 9 {
        return None;
    }
    let mut v: u32 = 0;
    for &c in s {
        if !c.is_ascii_digit() {
            return None;
        }
        v = v
            .wrapping_mul(10)
            .wrapping_add(u32::from(c.wrapping_sub(b'0')));
    }
    Some(v)
}

/// Parses the "assumed decimal point" form `[±]ddddd[±]e` = ±0.ddddd × 10^(±e) (B*, n̈).
fn parse_assumed_decimal_exp(s: &[u8]) -> Option<f64> {
    let s = trim(s);
    if s.len() < 2 {
        return None;
    }
    let (mant_part, exp_part) = s.split_at_checked(s.len().saturating_sub(2))?;
    let exp_sign = match exp_part.first() {
        Some(b'-') => -1,
        Some(b'+') | Some(b' ') => 1,
        // The exponent always carries a sign ("00000-0"); anything else is malformed.
        _ => return None,
    };
    // A non-negative i32 times ±1: the product cannot wrap.
    let e = i32::try_from(parse_uint(exp_part.get(1..)?)?)
        .ok()?
        .wrapping_mul(exp_sign);
    let (neg, digits) = match mant_part.first() {
        Some(b'-') => (true, mant_part.get(1..)?),
        Some(b'+') | Some(b' ') => (false, mant_part.get(1..)?),
        _ => (false, mant_part),
    };
    let digits = trim(digits);
    if digits.is_empty() || !digits.iter().all(u8::is_ascii_digit) {
        return None;
    }
    let m = parse_uint(digits)? as f64;
    let mut scale = 1.0_f64;
    for _ in 0..digits.len() {
        scale *= 10.0;
    }
    // ±0.ddddd × 10^e as SGP4's reference parser forms it: the mantissa rounded once (m / 10^len),
    // times 10^e (exact for e ≥ 0, the correctly rounded 1 / 10^|e| for e < 0; |e| ≤ 9).
    let mut p10 = 1.0_f64;
    for _ in 0..e.unsigned_abs().min(9) {
        p10 *= 10.0;
    }
    let v = (m / scale) * if e >= 0 { p10 } else { 1.0 / p10 };
    Some(if neg { -v } else { v })
}

/// Verifies the modulo-10 checksum (digits count their value, '-' counts 1) in column 69.
fn checksum_ok(line: &[u8]) -> bool {
    let sum: u32 = cols(line, 1, 68)
        .iter()
        .map(|c| match c {
            b'0'..=b'9' => u32::from(c.wrapping_sub(b'0')),
            b'-' => 1,
            _ => 0,
        })
        .fold(0_u32, u32::wrapping_add);
    match line.get(68) {
        Some(c) if c.is_ascii_digit() => u32::from(c.wrapping_sub(b'0')) == sum % 10,
        _ => false,
    }
}

/// Strips a trailing `\r`/`\n` and checks the length.
fn line_body<'a>(line: &'a [u8], field: &'static str) -> Result<&'a [u8], ConfigError> {
    let end = line
        .iter()
        .rposition(|c| *c != b'\n' && *c != b'\r' && *c != b' ')
        .map_or(0, |e| e + 1);
    let l = line.get(..end).unwrap_or(&[]);
    if l.len() == LINE_LEN {
        Ok(l)
    } else {
        Err(err(field, "69 characters"))
    }
}

impl Tle {
    /// Parses the two lines of a TLE. Errors name the field: `line1.length`, `line1.checksum`,
    /// `line1.epoch_year`, `line2.eccentricity`, … with the format allowed.
    ///
    /// ```
    /// use adcs_core::models::orbit_source::Tle;
    /// use adcs_core::ConfigError;
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let tle = Tle::parse(l1, l2).unwrap();
    /// assert_eq!(tle.norad_id, 25544);
    /// assert!((tle.inclination_rad.to_degrees() - 51.6416).abs() < 1e-12);
    /// assert!((tle.bstar - 3.0306e-4).abs() < 1e-16);
    /// let mut bad = *l2;
    /// bad[68] = b'0';
    /// assert!(matches!(Tle::parse(l1, &bad), Err(ConfigError::OutOfRange { field: "line2.checksum", .. })));
    /// ```
    pub fn parse(line1: &[u8], line2: &[u8]) -> Result<Tle, ConfigError> {
        let l1 = line_body(line1, "line1.length")?;
        let l2 = line_body(line2, "line2.length")?;
        if l1.first() != Some(&b'1') {
            return Err(err("line1.line_number", "'1' in column 1"));
        }
        if l2.first() != Some(&b'2') {
            return Err(err("line2.line_number", "'2' in column 1"));
        }
        if !checksum_ok(l1) {
            return Err(err("line1.checksum", "digit sum mod 10 in column 69"));
        }
        if !checksum_ok(l2) {
            return Err(err("line2.checksum", "digit sum mod 10 in column 69"));
        }
        let id1 = parse_uint(cols(l1, 3, 7)).ok_or(err("line1.norad_id", "digits, columns 3-7"))?;
        let id2 = parse_uint(cols(l2, 3, 7)).ok_or(err("line2.norad_id", "digits, columns 3-7"))?;
        if id1 != id2 {
            return Err(ConfigError::Inconsistent(
                "line1.norad_id and line2.norad_id differ",
            ));
        }
        let yy = parse_uint(cols(l1, 19, 20)).ok_or(err("line1.epoch_year", "00-99"))?;
        let year = if yy < 57 {
            2000 + yy
        } else {
            1900_u32.saturating_add(yy)
        } as i32;
        let doy = parse_decimal(cols(l1, 21, 32))
            .ok_or(err("line1.epoch_day", "ddd.dddddddd, columns 21-32"))?;
        let epoch = Epoch::from_year_day_of_year(year, doy)
            .map_err(|_| err("line1.epoch_day", "[1, 367)"))?;
        let bstar = parse_assumed_decimal_exp(cols(l1, 54, 61))
            .ok_or(err("line1.bstar", "±ddddd±e, columns 54-61"))?;
        let angle = |a, b, field, allowed| -> Result<f64, ConfigError> {
            let v = parse_decimal(cols(l2, a, b)).ok_or(err(field, allowed))?;
            if (0.0..=360.0).contains(&v) {
                Ok(v.to_radians())
            } else {
                Err(err(field, allowed))
            }
        };
        let inclination_rad = angle(9, 16, "line2.inclination", "[0, 180] deg, columns 9-16")?;
        if inclination_rad > core::f64::consts::PI {
            return Err(err("line2.inclination", "[0, 180] deg, columns 9-16"));
        }
        let raan_rad = angle(18, 25, "line2.raan", "[0, 360] deg, columns 18-25")?;
        let ecc_digits = cols(l2, 27, 33);
        if !ecc_digits.iter().all(u8::is_ascii_digit) {
            return Err(err(
                "line2.eccentricity",
                "7 digits, implied leading decimal point",
            ));
        }
        let eccentricity = f64::from(parse_uint(ecc_digits).ok_or(err(
            "line2.eccentricity",
            "7 digits, implied leading decimal point",
        ))?) / 1e7;
        let arg_perigee_rad = angle(35, 42, "line2.arg_perigee", "[0, 360] deg, columns 35-42")?;
        let mean_anomaly_rad = angle(44, 51, "line2.mean_anomaly", "[0, 360] deg, columns 44-51")?;
        let n = parse_decimal(cols(l2, 53, 63))
            .ok_or(err("line2.mean_motion", "(0, 20] rev/day, columns 53-63"))?;
        if !(n > 0.0 && n <= 20.0) {
            return Err(err("line2.mean_motion", "(0, 20] rev/day, columns 53-63"));
        }
        Ok(Tle {
            norad_id: id1,
            epoch,
            bstar,
            inclination_rad,
            raan_rad,
            eccentricity,
            arg_perigee_rad,
            mean_anomaly_rad,
            mean_motion_rev_per_day: n,
        })
    }
}

/// Position and velocity at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitState {
    /// Position, m, in the frame of the function that produced it.
    pub r_m: Vector3<f64>,
    /// Velocity, m/s, in the same frame.
    pub v_mps: Vector3<f64>,
    /// False when SGP4 reported an error (decayed, eccentricity out of range, non-finite time):
    /// the state is then zero and must not be used.
    pub valid: bool,
}

/// Earth rotation rate used with GMST (IAU 1982 sidereal rate), rad/s.
pub const EARTH_ROTATION_RAD_S: f64 = 7.292_115_146_706_979e-5;

/// Rotates a TEME state to J2000 (the rotation's own rate, precession-nutation, is ~1e-11 rad/s and
/// neglected in the velocity).
///
/// ```
/// use adcs_core::models::{orbit_source::{teme_to_j2000, OrbitState}, time::Epoch};
/// use nalgebra::Vector3;
/// let s = OrbitState { r_m: Vector3::new(7.0e6, 0.0, 0.0), v_mps: Vector3::new(0.0, 7.5e3, 0.0), valid: true };
/// let j = teme_to_j2000(&s, Epoch::from_utc(2024, 1, 1, 0, 0, 0, 0).unwrap());
/// assert!((j.r_m.norm() - 7.0e6).abs() < 1e-6 && j.valid);
/// ```
pub fn teme_to_j2000(s: &OrbitState, epoch: Epoch) -> OrbitState {
    let m = frames::rot_i_teme::<f64>(epoch);
    OrbitState {
        r_m: m * s.r_m,
        v_mps: m * s.v_mps,
        valid: s.valid,
    }
}

/// Rotates a TEME state to ECEF: `r_e = R3(GMST) r`, `v_e = R3(GMST) v − ω⊕ × r_e`.
///
/// ```
/// use adcs_core::models::{orbit_source::{teme_to_ecef, OrbitState}, time::Epoch};
/// use nalgebra::Vector3;
/// // A geostationary-like state (r = 42 164 km, v = ω⊕ r eastward) is nearly at rest in ECEF.
/// let r = 42_164_000.0;
/// let s = OrbitState { r_m: Vector3::new(r, 0.0, 0.0), v_mps: Vector3::new(0.0, 7.292115e-5 * r, 0.0), valid: true };
/// let e = teme_to_ecef(&s, Epoch::J2000_UTC);
/// assert!(e.v_mps.norm() < 1e-3);
/// ```
pub fn teme_to_ecef(s: &OrbitState, epoch: Epoch) -> OrbitState {
    let m = frames::rot_e_teme::<f64>(epoch);
    let r = m * s.r_m;
    let w = Vector3::new(0.0, 0.0, EARTH_ROTATION_RAD_S);
    OrbitState {
        r_m: r,
        v_mps: m * s.v_mps - w.cross(&r),
        valid: s.valid,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const L1: &[u8; 69] = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    const L2: &[u8; 69] = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";

    #[test]
    fn parses_iss_like_tle() {
        let t = Tle::parse(L1, L2).unwrap();
        assert_eq!(t.epoch, Epoch::from_utc(2024, 1, 1, 12, 0, 0, 0).unwrap());
        assert_eq!(t.eccentricity, 0.000_670_3);
        assert_eq!(t.mean_motion_rev_per_day, 15.498_153_61);
        assert!((t.raan_rad.to_degrees() - 247.4627).abs() < 1e-12);
        // With CRLF line endings it parses the same.
        let mut a = [0u8; 71];
        a[..69].copy_from_slice(L1);
        a[69] = b'\r';
        a[70] = b'\n';
        assert_eq!(Tle::parse(&a, L2).unwrap(), t);
    }

    #[test]
    fn decimal_parser_is_exact() {
        assert_eq!(parse_decimal(b" 15.49815361"), Some(15.498_153_61));
        assert_eq!(parse_decimal(b"-0.00016717"), Some(-0.000_167_17));
        assert_eq!(parse_decimal(b"24001.50000000"), Some(24_001.5));
        assert_eq!(parse_decimal(b"1.2.3"), None);
        assert_eq!(parse_decimal(b"   "), None);
        // Within 1 ulp of the decimal value (the reference parser rounds twice, as this one does).
        let close =
            |s: &[u8], v: f64| (parse_assumed_decimal_exp(s).unwrap() - v).abs() <= 2e-16 * v.abs();
        assert!(close(b" 30306-3", 0.30306e-3));
        assert!(close(b"-11606-4", -0.11606e-4));
        assert!(close(b" 12345+1", 1.2345));
        assert_eq!(parse_assumed_decimal_exp(b" 00000-0"), Some(0.0));
        assert_eq!(parse_assumed_decimal_exp(b" 3030a-3"), None);
    }

    #[test]
    fn errors_name_the_field() {
        let field = |l1: &[u8], l2: &[u8]| match Tle::parse(l1, l2) {
            Err(ConfigError::OutOfRange { field, .. }) => field,
            Err(ConfigError::Inconsistent(w)) => w,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(&L1[..60], L2), "line1.length");
        let mut b = *L2;
        b[0] = b'3';
        assert_eq!(field(L1, &b), "line2.line_number");
        // Corrupt the eccentricity with a letter and fix the checksum so the field check is reached.
        let mut b = *L2;
        b[28] = b'x'; // column 29
        fix_checksum(&mut b);
        assert_eq!(field(L1, &b), "line2.eccentricity");
        let mut b = *L2;
        b[52..63].copy_from_slice(b"00.00000000");
        fix_checksum(&mut b);
        assert_eq!(field(L1, &b), "line2.mean_motion");
        let mut b = *L2;
        b[6] = b'5';
        fix_checksum(&mut b);
        assert_eq!(field(L1, &b), "line1.norad_id and line2.norad_id differ");
        let mut b = *L1;
        b[20] = b'x';
        fix_checksum(&mut b);
        assert_eq!(field(&b, L2), "line1.epoch_day");
    }

    fn fix_checksum(l: &mut [u8; 69]) {
        let s: u32 = l[..68]
            .iter()
            .map(|c| match c {
                b'0'..=b'9' => u32::from(c.wrapping_sub(b'0')),
                b'-' => 1,
                _ => 0,
            })
            .sum();
        l[68] = b'0' + (s % 10) as u8;
    }

    #[test]
    fn ecef_velocity_removes_earth_rotation() {
        // A TEME state at rest: in ECEF it moves westward at ω⊕ r (exact to rounding, 1e-9 m/s).
        let s = OrbitState {
            r_m: Vector3::new(7.0e6, 0.0, 0.0),
            v_mps: Vector3::zeros(),
            valid: true,
        };
        let e = teme_to_ecef(&s, Epoch::J2000_UTC);
        assert!((e.v_mps.norm() - EARTH_ROTATION_RAD_S * 7.0e6).abs() < 1e-9);
        assert!(e.v_mps.dot(&Vector3::new(-e.r_m.y, e.r_m.x, 0.0)) < 0.0);
    }
}
