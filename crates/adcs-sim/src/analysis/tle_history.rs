//! Seed A: the attitude regime inferred from a TLE history (DIGEST A.9, Part E claim 16): a history of
//! ballistic coefficients `B = m / (C_D A)` from the decay of the mean motion, its max/min ratio, and the
//! regime each value suggests against a box's effective-area range.
//!
//! Energy method (between element sets `k` and `k+1`): the drag work per unit mass equals the change of
//! the two-body energy `E = −μ/(2a)`, `a = (μ/n²)^{1/3}`, so
//! `B = −∫ ½ ρ |v_rel| (v_rel · v) dt / (E_{k+1} − E_k)`, the integral along a model orbit: the mean
//! elements of set `k` as a Kepler orbit with `a` linear in time from `a_k` to `a_{k+1}`, the node and
//! perigee drifting at the J2 secular rates; `v_rel = v − ω⊕ × r` (co-rotating atmosphere); density from an
//! [`Atmosphere`] at the Earth-fixed position (TEME taken as inertial, rotated by GMST). Where the element
//! sets carry B*, `B = 1 / (12.741621 B*)` (B* in 1/Earth radii, `ρ₀ = 0.15696615 kg/m²/ER`) is reported
//! alongside.
//!
//! Regime: a box of edges `l_x ≥ l_y, l_z` and mass `m` presents `S_x = l_y l_z` when stabilised along the
//! flow, the mean projected area `S/4` (Cauchy: a quarter of the surface) when tumbling uniformly, and at
//! most `√(S_x² + S_y² + S_z²)` broadside. A value is called stabilised when it is nearer (in log) to
//! `m/(C_D S_x)` than to `m/(C_D S/4)`, tumbling otherwise.
//!
//! Input: two-line or three-line (name line first) element files; every line is checked for its
//! length, line number, checksum (digits, `−` counts 1, modulo 10) and matching catalogue numbers before
//! the `sgp4` crate parses the fields; an error names the file line.

use crate::environment::atmosphere::Atmosphere;
use crate::orbit::kepler::{KeplerElements, eccentric_from_mean, true_from_eccentric};
use crate::orbit::{J2, R_EARTH_M};
use crate::time::{Epoch, gmst_rad};
use nalgebra::Vector3;

/// μ used to turn mean motion into semi-major axis (WGS-72, as element sets are fitted with) (m³/s²).
pub const MU_WGS72_M3_S2: f64 = 3.986_008e14;
/// Earth rotation rate for the co-rotating atmosphere (rad/s).
pub const EARTH_RATE_RAD_S: f64 = 7.292_115e-5;
/// `1 / B = 12.741621 B*` with `B` in kg/m² and `B*` in 1/ER.
pub const BSTAR_TO_INV_B: f64 = 12.741_621;

/// Errors reading an element history.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TleHistoryError {
    /// A malformed line (1-based line number of the input).
    #[error("line {line}: {reason}")]
    Malformed {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// Not enough element sets.
    #[error("need at least 2 element sets, got {0}")]
    TooFew(usize),
    /// A bad argument, named with its allowed range.
    #[error("`{field}` is out of range; allowed {allowed}")]
    OutOfRange {
        /// Argument name.
        field: &'static str,
        /// Allowed range.
        allowed: &'static str,
    },
}

/// Mean elements at an epoch (TEME-like inertial frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementSample {
    /// Epoch.
    pub epoch: Epoch,
    /// Mean motion (rad/s).
    pub mean_motion_rad_s: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// Inclination (rad).
    pub inclination_rad: f64,
    /// Right ascension of the ascending node (rad).
    pub raan_rad: f64,
    /// Argument of perigee (rad).
    pub argp_rad: f64,
    /// Mean anomaly (rad).
    pub mean_anomaly_rad: f64,
    /// B* (1/Earth radii), if the set carries one.
    pub bstar_per_er: Option<f64>,
}

impl ElementSample {
    /// Semi-major axis from the mean motion (m).
    pub fn a_m(&self) -> f64 {
        (MU_WGS72_M3_S2 / (self.mean_motion_rad_s * self.mean_motion_rad_s)).cbrt()
    }
}

/// TLE checksum of the first 68 characters.
///
/// ```
/// use adcs_sim::analysis::tle_history::tle_checksum;
/// let l1 = "1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992";
/// assert_eq!(tle_checksum(l1), 2);
/// ```
pub fn tle_checksum(line: &str) -> u32 {
    line.bytes()
        .take(68)
        .map(|c| match c {
            b'0'..=b'9' => u32::from(c - b'0'),
            b'-' => 1,
            _ => 0,
        })
        .sum::<u32>()
        % 10
}

fn check_line(s: &str, line: usize, number: u8) -> Result<(), TleHistoryError> {
    let bad = |reason: String| TleHistoryError::Malformed { line, reason };
    if !s.is_ascii() {
        return Err(bad("non-ASCII characters".into()));
    }
    if s.len() < 69 {
        return Err(bad(format!(
            "element line {number} has {} characters; 69 required",
            s.len()
        )));
    }
    if s.as_bytes()[0] != b'0' + number || s.as_bytes()[1] != b' ' {
        return Err(bad(format!(
            "expected element line {number} (\"{number} ...\")"
        )));
    }
    let want = tle_checksum(s);
    let got = s.as_bytes()[68];
    if !got.is_ascii_digit() || u32::from(got - b'0') != want {
        return Err(bad(format!(
            "checksum: column 69 is {:?}, the digits give {want}",
            got as char
        )));
    }
    Ok(())
}

/// Element sets of a two- or three-line file, in file order.
///
/// # Errors
/// The first malformed line, by number.
///
/// ```
/// use adcs_sim::analysis::tle_history::parse_tle_text;
/// let t = "ISS\n1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992\n\
///          2 25544  51.6461 221.2784 0001413  89.1723 280.4612 15.49507896236008\n";
/// let s = parse_tle_text(t).unwrap();
/// assert!((s[0].inclination_rad.to_degrees() - 51.6461).abs() < 1e-9);
/// assert!(parse_tle_text(&t.replace("9992", "9993")).unwrap_err().to_string().starts_with("line 2: checksum"));
/// ```
pub fn parse_tle_text(text: &str) -> Result<Vec<ElementSample>, TleHistoryError> {
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end()))
        .filter(|(_, l)| !l.trim().is_empty())
        .collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let (n0, l0) = lines[i];
        if !l0.starts_with("1 ") {
            // A name line (three-line format) must be followed by line 1.
            if l0.starts_with("2 ") {
                return Err(TleHistoryError::Malformed {
                    line: n0,
                    reason: "element line 2 without a line 1 before it".into(),
                });
            }
            i += 1;
            if i >= lines.len() || !lines[i].1.starts_with("1 ") {
                return Err(TleHistoryError::Malformed {
                    line: n0,
                    reason: "a name line must be followed by element line 1".into(),
                });
            }
            continue;
        }
        let Some(&(n1, l1)) = lines.get(i + 1) else {
            return Err(TleHistoryError::Malformed {
                line: n0,
                reason: "element line 1 without a line 2 after it".into(),
            });
        };
        check_line(l0, n0, 1)?;
        check_line(l1, n1, 2)?;
        if l0[2..7] != l1[2..7] {
            return Err(TleHistoryError::Malformed {
                line: n1,
                reason: format!(
                    "catalogue number {:?} differs from line 1's {:?}",
                    &l1[2..7],
                    &l0[2..7]
                ),
            });
        }
        let el = sgp4::Elements::from_tle(None, l0.as_bytes(), l1.as_bytes()).map_err(|e| {
            TleHistoryError::Malformed {
                line: n0,
                reason: e.to_string(),
            }
        })?;
        out.push(ElementSample {
            epoch: Epoch::from_jd_utc(2_451_545.0 + el.epoch() * 365.25),
            mean_motion_rad_s: el.mean_motion * core::f64::consts::TAU / 86_400.0,
            eccentricity: el.eccentricity,
            inclination_rad: el.inclination.to_radians(),
            raan_rad: el.right_ascension.to_radians(),
            argp_rad: el.argument_of_perigee.to_radians(),
            mean_anomaly_rad: el.mean_anomaly.to_radians(),
            bstar_per_er: Some(el.drag_term),
        });
        i += 2;
    }
    Ok(out)
}

/// The box and drag coefficient that set the regime thresholds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxShape {
    /// Edges (m), x the longitudinal one.
    pub edges_m: [f64; 3],
    /// Mass (kg).
    pub mass_kg: f64,
    /// Drag coefficient.
    pub c_d: f64,
}

impl BoxShape {
    /// Smallest face `S_x = l_y l_z` (m²), the area stabilised along the flow.
    pub fn area_stabilised_m2(&self) -> f64 {
        self.edges_m[1] * self.edges_m[2]
    }
    /// Mean projected area of uniform tumbling, a quarter of the surface (m²).
    pub fn area_tumbling_m2(&self) -> f64 {
        let [a, b, c] = self.edges_m;
        0.5 * (a * b + b * c + c * a)
    }
    /// Largest projected area `√(S_x² + S_y² + S_z²)` (m²).
    pub fn area_max_m2(&self) -> f64 {
        let [a, b, c] = self.edges_m;
        ((b * c).powi(2) + (a * c).powi(2) + (a * b).powi(2)).sqrt()
    }
    /// `m / (C_D A)` for an area (kg/m²).
    pub fn ballistic_kg_m2(&self, area_m2: f64) -> f64 {
        self.mass_kg / (self.c_d * area_m2)
    }
}

/// Attitude regime suggested by a ballistic coefficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// Near the stabilised value `m/(C_D S_x)`.
    Stabilised,
    /// Near the tumbling value `m/(C_D S/4)`.
    Tumbling,
}

impl Regime {
    /// `"stabilised"` or `"tumbling"`.
    pub fn name(self) -> &'static str {
        match self {
            Regime::Stabilised => "stabilised",
            Regime::Tumbling => "tumbling",
        }
    }
}

/// The regime nearer (in log) to `ballistic_kg_m2`.
pub fn regime(shape: &BoxShape, ballistic_kg_m2: f64) -> Regime {
    let bs = shape.ballistic_kg_m2(shape.area_stabilised_m2());
    let bt = shape.ballistic_kg_m2(shape.area_tumbling_m2());
    if ballistic_kg_m2 >= (bs * bt).sqrt() {
        Regime::Stabilised
    } else {
        Regime::Tumbling
    }
}

/// One interval of the history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallisticPoint {
    /// Interval start.
    pub epoch_start: Epoch,
    /// Interval end.
    pub epoch_end: Epoch,
    /// Mean altitude over the interval, `(a_k + a_{k+1})/2 − R⊕` (m).
    pub mean_altitude_m: f64,
    /// Semi-major-axis change (m).
    pub delta_a_m: f64,
    /// Ballistic coefficient from the decay (kg/m²); NaN when the semi-major axis did not decrease.
    pub ballistic_kg_m2: f64,
    /// From B* of the first set (kg/m²), if it carries a positive B*.
    pub ballistic_bstar_kg_m2: Option<f64>,
}

/// Estimator settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorConfig {
    /// Shortest interval (s): sets closer than this to the interval start are skipped.
    pub min_interval_s: f64,
    /// Integration points per revolution along the model orbit.
    pub points_per_rev: usize,
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        Self {
            min_interval_s: 43_200.0,
            points_per_rev: 72,
        }
    }
}

/// Position and velocity (inertial, m and m/s) of the model orbit at `dt_s` after set `s0` with the
/// semi-major axis `a_m`.
fn model_state(
    s0: &ElementSample,
    a_m: f64,
    dt_s: f64,
    mean_anomaly: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let e = s0.eccentricity;
    let p = a_m * (1.0 - e * e);
    let n = (MU_WGS72_M3_S2 / a_m.powi(3)).sqrt();
    let k = 1.5 * J2 * (R_EARTH_M / p).powi(2) * n;
    let ci = s0.inclination_rad.cos();
    let raan = s0.raan_rad - k * ci * dt_s;
    let argp = s0.argp_rad + 0.5 * k * (5.0 * ci * ci - 1.0) * dt_s;
    let ea = eccentric_from_mean(mean_anomaly, e);
    let el = KeplerElements {
        a_m,
        e,
        i_rad: s0.inclination_rad,
        raan_rad: raan,
        argp_rad: argp,
        nu_rad: true_from_eccentric(ea, e),
    };
    el.to_state(MU_WGS72_M3_S2)
}

/// Ballistic-coefficient history of element sets sorted by epoch.
///
/// # Errors
/// Fewer than two sets, sets out of epoch order, or bad settings.
pub fn ballistic_history(
    sets: &[ElementSample],
    atmosphere: &dyn Atmosphere,
    cfg: &EstimatorConfig,
) -> Result<Vec<BallisticPoint>, TleHistoryError> {
    if sets.len() < 2 {
        return Err(TleHistoryError::TooFew(sets.len()));
    }
    if !(cfg.min_interval_s.is_finite() && cfg.min_interval_s >= 0.0) {
        return Err(TleHistoryError::OutOfRange {
            field: "min_interval_s",
            allowed: "[0, inf)",
        });
    }
    if cfg.points_per_rev < 8 {
        return Err(TleHistoryError::OutOfRange {
            field: "points_per_rev",
            allowed: "[8, inf)",
        });
    }
    if sets
        .windows(2)
        .any(|w| w[1].epoch.seconds_since(&w[0].epoch) <= 0.0)
    {
        return Err(TleHistoryError::OutOfRange {
            field: "sets",
            allowed: "strictly increasing epochs",
        });
    }
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < sets.len() {
        let Some(j) = (i + 1..sets.len())
            .find(|&j| sets[j].epoch.seconds_since(&sets[i].epoch) >= cfg.min_interval_s)
        else {
            break;
        };
        let (s0, s1) = (&sets[i], &sets[j]);
        let t_end = s1.epoch.seconds_since(&s0.epoch);
        let (a0, a1) = (s0.a_m(), s1.a_m());
        let d_energy = -MU_WGS72_M3_S2 / (2.0 * a1) + MU_WGS72_M3_S2 / (2.0 * a0);
        // Integrate ½ρ|v_rel|(v_rel·v) by the trapezoid rule at points_per_rev per revolution.
        let period = core::f64::consts::TAU / s0.mean_motion_rad_s;
        let n_pts = ((t_end / period) * cfg.points_per_rev as f64)
            .ceil()
            .max(2.0) as usize;
        let h = t_end / n_pts as f64;
        let w_e = Vector3::new(0.0, 0.0, EARTH_RATE_RAD_S);
        let mut integral = 0.0;
        let mut mean_anom = s0.mean_anomaly_rad;
        for k in 0..=n_pts {
            let t = k as f64 * h;
            let a = a0 + (a1 - a0) * t / t_end;
            if k > 0 {
                // Mean anomaly advanced by the mean motion at the midpoint of the step.
                let am = a0 + (a1 - a0) * (t - 0.5 * h) / t_end;
                mean_anom += (MU_WGS72_M3_S2 / am.powi(3)).sqrt() * h;
            }
            let (r, v) = model_state(s0, a, t, mean_anom);
            let epoch = s0.epoch.add_seconds(t);
            let r_e = crate::frames::rot3(gmst_rad(&epoch)) * r;
            let rho = atmosphere.density_kg_m3(&epoch, &r_e);
            let v_rel = v - w_e.cross(&r);
            let f = 0.5 * rho * v_rel.norm() * v_rel.dot(&v);
            let wgt = if k == 0 || k == n_pts { 0.5 } else { 1.0 };
            integral += wgt * f * h;
        }
        let b = if d_energy < 0.0 {
            -integral / d_energy
        } else {
            f64::NAN
        };
        out.push(BallisticPoint {
            epoch_start: s0.epoch,
            epoch_end: s1.epoch,
            mean_altitude_m: 0.5 * (a0 + a1) - R_EARTH_M,
            delta_a_m: a1 - a0,
            ballistic_kg_m2: b,
            ballistic_bstar_kg_m2: s0
                .bstar_per_er
                .filter(|b| *b > 0.0)
                .map(|b| 1.0 / (BSTAR_TO_INV_B * b)),
        });
        i = j;
    }
    Ok(out)
}

/// Max/min ratio of the finite ballistic coefficients (NaN with fewer than one finite value).
pub fn max_min_ratio(points: &[BallisticPoint]) -> f64 {
    let v: Vec<f64> = points
        .iter()
        .map(|p| p.ballistic_kg_m2)
        .filter(|b| b.is_finite() && *b > 0.0)
        .collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        / v.iter().copied().fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    const L1: &str = "1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992";
    const L2: &str = "2 25544  51.6461 221.2784 0001413  89.1723 280.4612 15.49507896236008";

    #[test]
    fn two_and_three_line_files() {
        let two = format!("{L1}\n{L2}\n{L1}\n{L2}\n");
        assert_eq!(parse_tle_text(&two).unwrap().len(), 2);
        let three = format!("0 ISS (ZARYA)\n{L1}\n{L2}\n");
        let s = parse_tle_text(&three).unwrap();
        assert_eq!(s.len(), 1);
        assert!((s[0].bstar_per_er.unwrap() + 3.1515e-5).abs() < 1e-12);
        assert!(
            (s[0].mean_motion_rad_s * 86_400.0 / core::f64::consts::TAU - 15.49507896).abs() < 1e-8
        );
    }

    #[test]
    fn malformed_lines_are_named() {
        let e = |t: &str| parse_tle_text(t).unwrap_err().to_string();
        assert!(e(&format!("{L1}\n")).contains("line 1: element line 1 without a line 2"));
        assert!(
            e(&format!("{L1}\n{}\n", &L2[..60]))
                .contains("line 2: element line 2 has 60 characters")
        );
        assert!(e(&format!("{L2}\n{L1}\n")).contains("line 1: element line 2 without"));
        let other = L2.replacen("25544", "25545", 1);
        assert!(e(&format!("{L1}\n{other}\n")).starts_with("line 2: checksum"));
        assert!(e("NAME\nNAME2\n").contains("line 1: a name line"));
    }

    #[test]
    fn box_areas_of_a_3u() {
        let s = BoxShape {
            edges_m: [0.3, 0.1, 0.1],
            mass_kg: 3.0,
            c_d: 2.2,
        };
        assert!((s.area_stabilised_m2() - 0.01).abs() < 1e-15);
        assert!((s.area_tumbling_m2() - 0.035).abs() < 1e-15);
        assert!((s.area_max_m2() - 0.0019_f64.sqrt()).abs() < 1e-15);
        assert_eq!(regime(&s, 120.0), Regime::Stabilised);
        assert_eq!(regime(&s, 45.0), Regime::Tumbling);
    }
}
