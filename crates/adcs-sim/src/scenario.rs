//! Scenario files (TOML).
//!
//! A scenario says everything a run needs: epoch, orbit, spacecraft, environment, sensors, actuators,
//! flight-software configuration, duration, log rate, seed, and (for Monte Carlo) dispersions. Units are in
//! key names. Unknown keys are errors (`deny_unknown_fields`), and every error names the file, the line,
//! the field and, for a value out of range, the allowed range.

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A scenario error: where and what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {field}: {message}")]
pub struct ScenarioError {
    /// File name (or `<string>` for text passed directly).
    pub file: String,
    /// 1-based line, 0 when unknown.
    pub line: usize,
    /// Dotted field path, e.g. `actuators.magnetorquers.max_dipole_am2`.
    pub field: String,
    /// What is wrong, with the allowed range for out-of-range values.
    pub message: String,
}

/// Source text of a scenario with its name, for error messages.
#[derive(Debug, Clone)]
pub struct Source {
    /// File name shown in errors.
    pub file: String,
    /// The TOML text.
    pub text: String,
    /// Directory relative paths in the scenario are resolved against.
    pub dir: PathBuf,
}

impl Source {
    /// Reads a scenario file.
    pub fn from_path(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: path.display().to_string(),
            line: 0,
            field: String::new(),
            message: format!("cannot read: {e}"),
        })?;
        Ok(Self {
            file: path.display().to_string(),
            text,
            dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
        })
    }

    /// A scenario given as a string.
    pub fn from_text(text: &str) -> Self {
        Self {
            file: "<string>".into(),
            text: text.into(),
            dir: PathBuf::from("."),
        }
    }

    /// 1-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        self.text
            .get(..offset.min(self.text.len()))
            .map_or(0, |s| s.matches('\n').count() + 1)
    }

    /// Best-effort line of a dotted key path (`a.b.c`): the line of `c =` inside table `[a.b]`, or of
    /// the table header, or 0.
    pub fn line_of_field(&self, field: &str) -> usize {
        let parts: Vec<&str> = field.split('.').collect();
        let (key, table) = match parts.split_last() {
            Some((k, t)) => (*k, t.join(".")),
            None => return 0,
        };
        let mut current = String::new();
        let mut header_line = 0;
        for (i, raw) in self.text.lines().enumerate() {
            let line = raw.trim();
            if let Some(h) = line.strip_prefix('[') {
                current = h
                    .trim_start_matches('[')
                    .split(']')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_owned();
                if current == table {
                    header_line = i + 1;
                }
                continue;
            }
            if current == table
                && let Some((k, _)) = line.split_once('=')
                && k.trim().trim_matches('"') == key
            {
                return i + 1;
            }
        }
        header_line
    }

    /// An error at `field`, located by [`Source::line_of_field`].
    pub fn error(&self, field: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            file: self.file.clone(),
            line: self.line_of_field(field),
            field: field.to_owned(),
            message: message.into(),
        }
    }

    /// Parses the TOML into `T`, mapping syntax and type errors to [`ScenarioError`] with their line.
    pub fn parse<T: for<'de> Deserialize<'de>>(&self) -> Result<T, ScenarioError> {
        toml::from_str(&self.text).map_err(|e| {
            let line = e.span().map_or(0, |s| self.line_of(s.start));
            let msg = e.message().trim().to_owned();
            // serde names the offending key in backticks for unknown/missing fields.
            let field = msg
                .split('`')
                .nth(1)
                .filter(|_| msg.contains("field"))
                .unwrap_or("")
                .to_owned();
            ScenarioError {
                file: self.file.clone(),
                line,
                field,
                message: msg,
            }
        })
    }
}

/// Range checks that produce a [`ScenarioError`] naming the field and the allowed range.
#[derive(Debug)]
pub struct Checker<'a> {
    src: &'a Source,
    errors: Vec<ScenarioError>,
}

impl<'a> Checker<'a> {
    /// A checker for `src`.
    pub fn new(src: &'a Source) -> Self {
        Self {
            src,
            errors: Vec::new(),
        }
    }

    /// Requires `lo <= x <= hi` (finite).
    pub fn range(&mut self, field: &str, x: f64, lo: f64, hi: f64) {
        if !x.is_finite() || x < lo || x > hi {
            self.errors.push(
                self.src
                    .error(field, format!("{x} is out of range; allowed [{lo}, {hi}]")),
            );
        }
    }

    /// Requires `x > 0` and `x <= hi` (finite).
    pub fn positive(&mut self, field: &str, x: f64, hi: f64) {
        if !x.is_finite() || x <= 0.0 || x > hi {
            self.errors.push(
                self.src
                    .error(field, format!("{x} is out of range; allowed (0, {hi}]")),
            );
        }
    }

    /// Requires every component in `[lo, hi]`.
    pub fn range_all(&mut self, field: &str, xs: &[f64], lo: f64, hi: f64) {
        for &x in xs {
            if !x.is_finite() || x < lo || x > hi {
                self.errors.push(self.src.error(
                    field,
                    format!("component {x} is out of range; allowed [{lo}, {hi}]"),
                ));
                return;
            }
        }
    }

    /// Records a custom error.
    pub fn fail(&mut self, field: &str, message: impl Into<String>) {
        self.errors.push(self.src.error(field, message));
    }

    /// The first error, if any (all are kept; the first is what a user fixes first).
    pub fn finish(mut self) -> Result<(), ScenarioError> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(self.errors.remove(0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct T {
        a: f64,
        sub: Sub,
    }
    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Sub {
        gain: f64,
    }

    #[test]
    fn unknown_field_names_line_and_field() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = 2.0\ngian = 3.0\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!(e.line, 4, "{e}");
        assert_eq!(e.field, "gian", "{e}");
    }

    #[test]
    fn type_error_has_line() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = \"x\"\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!(e.line, 3, "{e}");
    }

    #[test]
    fn range_error_names_field_line_and_range() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = -2.0\n");
        let t: T = src.parse().unwrap();
        let mut c = Checker::new(&src);
        c.positive("sub.gain", t.sub.gain, 10.0);
        let e = c.finish().unwrap_err();
        assert_eq!(
            e.to_string(),
            "<string>:3: sub.gain: -2 is out of range; allowed (0, 10]"
        );
    }
}

// ---------------------------------------------------------------------------------------------------
// The scenario schema.

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name (used for output file names).
    pub name: String,
    /// One line: what the scenario shows.
    pub purpose: String,
    /// Start epoch, UTC, `YYYY-MM-DDTHH:MM:SS` (optionally with fractional seconds and `Z`).
    pub epoch_utc: String,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Seed of every random stream (sensors, dispersions).
    #[serde(default)]
    pub seed: u64,
    /// Orbit.
    pub orbit: OrbitSpec,
    /// Spacecraft.
    pub spacecraft: SpacecraftSpec,
    /// Initial attitude and rate.
    pub initial: InitialSpec,
    /// Environment models.
    #[serde(default)]
    pub environment: EnvironmentSpec,
    /// Sensors.
    #[serde(default)]
    pub sensors: SensorsSpec,
    /// Actuators.
    pub actuators: ActuatorsSpec,
    /// Flight software.
    #[serde(default)]
    pub fsw: FswSpec,
    /// Logging.
    #[serde(default)]
    pub log: LogSpec,
    /// Monte Carlo dispersions (`adcs-sim mc`).
    #[serde(default)]
    pub dispersions: DispersionSpec,
}

/// Orbit initial conditions: Keplerian elements at the epoch, or a TLE.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitSpec {
    /// Perigee altitude above 6378.137 km, m.
    #[serde(default)]
    pub perigee_altitude_m: Option<f64>,
    /// Apogee altitude, m (defaults to the perigee: circular).
    #[serde(default)]
    pub apogee_altitude_m: Option<f64>,
    /// Inclination, deg.
    #[serde(default)]
    pub inclination_deg: f64,
    /// Right ascension of the ascending node (mean equator and equinox), deg.
    #[serde(default)]
    pub raan_deg: f64,
    /// Argument of perigee, deg.
    #[serde(default)]
    pub arg_perigee_deg: f64,
    /// True anomaly at the epoch, deg.
    #[serde(default)]
    pub true_anomaly_deg: f64,
    /// TLE line 1 (instead of elements).
    #[serde(default)]
    pub tle_line1: Option<String>,
    /// TLE line 2.
    #[serde(default)]
    pub tle_line2: Option<String>,
    /// Gravity model of the truth orbit: `point_mass` or `j2`.
    #[serde(default = "default_gravity")]
    pub gravity: String,
    /// Atmospheric drag on the truth orbit, on by default (the aerodynamic force of `spacecraft.aero` over
    /// `spacecraft.mass_kg`, in the `environment.atmosphere` density); `false` keeps only its torque.
    #[serde(default = "default_true")]
    pub drag: bool,
}

fn default_gravity() -> String {
    "j2".into()
}

/// Mass properties, geometry and internal momentum.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpacecraftSpec {
    /// Principal moments of inertia (body axes are principal), kg·m²: what the flight software knows.
    pub inertia_kgm2: [f64; 3],
    /// True inertia when it differs from `inertia_kgm2` (Monte Carlo dispersions set it), kg·m².
    #[serde(default)]
    pub truth_inertia_kgm2: Option<[f64; 3]>,
    /// Mass, kg: > 0 when drag acts on the orbit (`orbit.drag` with an `aero` model and an atmosphere).
    #[serde(default)]
    pub mass_kg: f64,
    /// Aerodynamic model: `none`, `box` (seed A eq. (1)/[A-u3]) or `seed_b_cylinder` ((B-u4)/(B-u5)).
    #[serde(default = "default_aero")]
    pub aero: String,
    /// Box dimensions along body x, y, z, m (for `box`).
    #[serde(default)]
    pub box_dims_m: Option<[f64; 3]>,
    /// Centre of pressure relative to the centre of mass, body axes, m (for `box`).
    #[serde(default)]
    pub cop_offset_b_m: [f64; 3],
    /// Drag coefficient c0 (seed A: 2.2).
    #[serde(default = "default_c0")]
    pub drag_coefficient: f64,
    /// Residual magnetic dipole, body axes, A·m².
    #[serde(default)]
    pub residual_dipole_b_am2: [f64; 3],
    /// Constant internal (gyrostatic) momentum, body axes, N·m·s (seed B: 100 along x1).
    #[serde(default)]
    pub internal_momentum_b_nms: [f64; 3],
}

fn default_aero() -> String {
    "none".into()
}
fn default_c0() -> f64 {
    2.2
}

/// Initial attitude and rate.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// `quaternion` (`q_ib_wxyz` is body → inertial), `trajectory` (`q_ib_wxyz` is body → seed A trajectory
    /// frame and `omega_ib_b_deg_s` the rate relative to it) or `seed_b_sun` (body y at the Sun, body x in
    /// the orbit plane).
    #[serde(default = "default_attitude")]
    pub attitude: String,
    /// Body → inertial quaternion, scalar first.
    #[serde(default = "identity_wxyz")]
    pub q_ib_wxyz: [f64; 4],
    /// Body rate, deg/s.
    #[serde(default)]
    pub omega_ib_b_deg_s: [f64; 3],
}

fn default_attitude() -> String {
    "quaternion".into()
}
fn identity_wxyz() -> [f64; 4] {
    [1.0, 0.0, 0.0, 0.0]
}

/// Environment models.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentSpec {
    /// IGRF degree of the truth field (1..=13).
    pub igrf_degree: usize,
    /// Atmosphere: `none`, `exponential`, `us1976` or `nrlmsise00`.
    pub atmosphere: String,
    /// F10.7 (NRLMSISE-00).
    pub f107: f64,
    /// 81-day mean F10.7.
    pub f107a: f64,
    /// Daily Ap.
    pub ap: f64,
    /// Gravity-gradient torque on.
    pub gravity_gradient: bool,
}

impl Default for EnvironmentSpec {
    fn default() -> Self {
        Self {
            igrf_degree: 13,
            atmosphere: "none".into(),
            f107: 150.0,
            f107a: 150.0,
            ap: 4.0,
            gravity_gradient: true,
        }
    }
}

/// Sensor parameters.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsSpec {
    /// Magnetometer white noise per axis, T.
    pub mag_noise_t: f64,
    /// Magnetometer bias, T.
    pub mag_bias_t: [f64; 3],
    /// Gyro angle random walk, rad/√s.
    pub gyro_arw_rad_sqrt_s: f64,
    /// Gyro rate random walk, rad/s/√s.
    pub gyro_rrw_rad_s_sqrt_s: f64,
    /// Initial gyro bias, rad/s.
    pub gyro_bias_rad_s: [f64; 3],
    /// Coarse sun sensor noise, fraction of full scale.
    pub css_noise: f64,
    /// GNSS position noise per axis, m.
    pub gnss_noise_m: f64,
    /// Magnetorquer coil current sense white noise per rod, A.
    pub rod_current_noise_a: f64,
    /// Magnetometer failure injected at `mag_failure_time_s`: `"none"`, `"dead"` (the sensing element
    /// reads no field: only bias and noise remain) or `"frozen"` (the output holds the sample
    /// taken at the failure time, bit for bit).
    pub mag_failure: String,
    /// When the magnetometer fails, s after the start.
    pub mag_failure_time_s: f64,
    /// Gyro failure injected at `gyro_failure_time_s`: `"none"`, `"dead"` (the sensing element reads no
    /// rate: only bias and noise remain) or `"frozen"` (the output holds the sample taken at the failure
    /// time, bit for bit).
    pub gyro_failure: String,
    /// When the gyro fails, s after the start.
    pub gyro_failure_time_s: f64,
}

impl Default for SensorsSpec {
    fn default() -> Self {
        Self {
            mag_noise_t: 1e-7,
            mag_bias_t: [0.0; 3],
            gyro_arw_rad_sqrt_s: 4.4e-5,
            gyro_rrw_rad_s_sqrt_s: 1e-6,
            gyro_bias_rad_s: [0.0; 3],
            css_noise: 0.005,
            gnss_noise_m: 10.0,
            rod_current_noise_a: 1e-3,
            mag_failure: "none".into(),
            mag_failure_time_s: 0.0,
            gyro_failure: "none".into(),
            gyro_failure_time_s: 0.0,
        }
    }
}

/// Actuators.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsSpec {
    /// Magnetorquer limit per axis, A·m².
    pub max_dipole_am2: [f64; 3],
    /// Rods off at the start of each FSW tick for the magnetometer, s.
    #[serde(default)]
    pub measurement_window_s: f64,
    /// Rod constant, A·m² per A (for the energy figure).
    #[serde(default = "default_rod_k")]
    pub rod_am2_per_a: f64,
    /// Rod coil resistance, Ω (for the energy figure).
    #[serde(default = "default_rod_r")]
    pub rod_resistance_ohm: f64,
    /// Rods driven by the flight software; `false` keeps them off (a passive spacecraft; the flight
    /// software still runs, estimates and logs).
    #[serde(default = "default_true")]
    pub magnetorquers_enabled: bool,
    /// Ideal torque actuator (a reaction-wheel set, momentum unlimited) per-axis limit, N·m; absent = none.
    #[serde(default)]
    pub torque_limit_nm: Option<[f64; 3]>,
    /// Rods that fail open (no dipole, no current) at `rod_failure_time_s`: any of `"x"`, `"y"`, `"z"`.
    #[serde(default)]
    pub failed_rods: Vec<String>,
    /// When the rods of `failed_rods` fail, s after the start.
    #[serde(default)]
    pub rod_failure_time_s: f64,
    /// The flight software is told of the failure from then on (from outside the cycle, e.g. a ground
    /// command: `FswInput::rods_failed`) and re-allocates to the healthy rods; `false`: only its rod
    /// monitor (`fsw.rod_monitor`) can find it, and without one it keeps commanding the dead rod.
    #[serde(default = "default_true")]
    pub rod_failure_reported: bool,
}

impl ActuatorsSpec {
    /// The failed rods as a per-axis mask (x, y, z); unknown names are rejected by validation.
    pub fn failed_mask(&self) -> [bool; 3] {
        let has = |a: &str| self.failed_rods.iter().any(|r| r == a);
        [has("x"), has("y"), has("z")]
    }
}

fn default_true() -> bool {
    true
}

fn default_rod_k() -> f64 {
    2.0
}
fn default_rod_r() -> f64 {
    30.0
}

/// Flight-software configuration.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FswSpec {
    /// Cycle rate, Hz.
    pub rate_hz: f64,
    /// Flight scalar type: `f32` or `f64`.
    pub scalar: String,
    /// `estimated` (MEKF) or `perfect` (truth to the laws; analysis only).
    pub knowledge: String,
    /// Initial mode: `detumble` or `sun_pointing`.
    pub initial_mode: String,
    /// Sun-pointing law: `spin`, `seed_b_9` or `seed_b_10`.
    pub sun_pointing_law: String,
    /// Seed B ξ, 1/s.
    pub xi_per_s: f64,
    /// Detumble exit rate, deg/s (re-entry at 3×).
    pub detumble_exit_deg_s: f64,
    /// Persistence below the exit rate before leaving detumble, s.
    pub detumble_calm_s: f64,
    /// Spin axis of the Sun spin: `x`, `y` or `z` (the major axis).
    pub spin_axis: String,
    /// Sun spin rate, deg/s.
    pub spin_rate_deg_s: f64,
    /// B-dot gain, N·m·s; 0 = Avanzini & Giulietti's from the orbit.
    pub bdot_gain_nms: f64,
    /// IGRF degree on board.
    pub igrf_degree: usize,
    /// Seed A reorientation target, body → trajectory frame, wxyz (enables the re-planning guidance in
    /// target tracking; needs `actuators.torque_limit_nm`).
    pub target_q_ob_wxyz: Option<[f64; 4]>,
    /// Manoeuvre time T, s.
    pub manoeuvre_s: f64,
    /// Re-planning segments n_skv (1 = open loop).
    pub n_skv: u32,
    /// Re-planning variant: 1 (absolute time, eqs. (13)–(14)) or 2 (local time, eq. (15)).
    pub replan_variant: u32,
    /// Remaining time below which the terminal quaternion PD hold takes over, s.
    pub handover_s: f64,
    /// On-board rod monitor on the sensed coil currents (`adcs_core::actuation::rod_monitor`):
    /// thresholds 5 % of the smallest rod's full current plus 10 % of the commanded current, persistence
    /// 1 s (at least 3 cycles).
    pub rod_monitor: bool,
    /// On-board magnetometer monitor (`adcs_core::estimation::mag_monitor`): `| |B_meas| − |B_IGRF| |`
    /// above 2 µT + |`sensors.mag_bias_t`| + 5√3 `sensors.mag_noise_t` + 10 % of `|B_IGRF|` for 3 s, or
    /// 5 s of bit-identical samples, declares the magnetometer failed (not used any more; SAFE).
    pub mag_monitor: bool,
    /// On-board gyro monitor (`adcs_core::estimation::gyro_monitor`): the gyro's rate perpendicular to
    /// the field against the magnetometer-derived one, residual low-passed over 2 s, above 6σ of that
    /// residual's noise (from `sensors.mag_noise_t` on a 20 µT field) + |`sensors.gyro_bias_rad_s`| (at
    /// least 0.02 rad/s) + 25 % for
    /// 5 s, or 5 s of bit-identical samples, declares the gyro failed; the flight software then runs on
    /// the magnetometer-derived rate.
    pub gyro_monitor: bool,
}

impl Default for FswSpec {
    fn default() -> Self {
        Self {
            rate_hz: 10.0,
            scalar: "f32".into(),
            knowledge: "estimated".into(),
            initial_mode: "detumble".into(),
            sun_pointing_law: "spin".into(),
            xi_per_s: 1e-3,
            detumble_exit_deg_s: 1.0,
            detumble_calm_s: 60.0,
            spin_axis: "z".into(),
            spin_rate_deg_s: 2.0,
            bdot_gain_nms: 0.0,
            igrf_degree: 10,
            target_q_ob_wxyz: None,
            manoeuvre_s: 300.0,
            n_skv: 40,
            replan_variant: 2,
            handover_s: 15.0,
            rod_monitor: true,
            mag_monitor: true,
            gyro_monitor: true,
        }
    }
}

/// Logging.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LogSpec {
    /// Messages per second per channel (decimation of the FSW rate).
    pub rate_hz: f64,
}

impl Default for LogSpec {
    fn default() -> Self {
        Self { rate_hz: 1.0 }
    }
}

/// Dispersions for Monte Carlo: each run draws from these (seeded by run number).
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DispersionSpec {
    /// Initial rate, 1σ per axis, deg/s (added to the nominal).
    #[serde(default)]
    pub initial_rate_sigma_deg_s: f64,
    /// Initial attitude: uniformly random when true.
    #[serde(default)]
    pub random_attitude: bool,
    /// Inertia, 1σ relative per axis.
    #[serde(default)]
    pub inertia_sigma_rel: f64,
    /// Probability that a rod fails (open coil) during a run, per rod; the failure time is uniform over
    /// the run (one time per run), and the flight software is not told: its rod monitor must find it
    /// (`fsw.rod_monitor`). Not combinable with `actuators.failed_rods`.
    #[serde(default)]
    pub rod_failure_probability: f64,
    /// Probability that the magnetometer fails during a run, and (drawn apart) that the gyro does: each
    /// failure is `"dead"` or `"frozen"` with equal odds, at a time uniform over the run, unreported (the
    /// flight software's monitors `fsw.mag_monitor`, `fsw.gyro_monitor` must find it). Drawn after the
    /// rod failures. Not combinable with `sensors.mag_failure` or `sensors.gyro_failure`.
    #[serde(default)]
    pub sensor_failure_probability: f64,
}

/// The epoch as calendar fields `(y, mo, d, h, mi, s, ns)`.
pub fn parse_epoch(s: &str) -> Option<(i32, u32, u32, u32, u32, u32, u32)> {
    let s = s.trim().trim_end_matches('Z');
    let (date, time) = s.split_once('T')?;
    let mut d = date.split('-');
    let (y, mo, da) = (
        d.next()?.parse().ok()?,
        d.next()?.parse().ok()?,
        d.next()?.parse().ok()?,
    );
    let mut t = time.split(':');
    let (h, mi) = (t.next()?.parse().ok()?, t.next()?.parse().ok()?);
    let sec: f64 = t.next()?.parse().ok()?;
    if !(0.0..61.0).contains(&sec) {
        return None;
    }
    let whole = sec.floor();
    Some((
        y,
        mo,
        da,
        h,
        mi,
        whole as u32,
        ((sec - whole) * 1e9).round().min(999_999_999.0) as u32,
    ))
}

impl Scenario {
    /// Parses and validates a scenario.
    pub fn load(src: &Source) -> Result<Self, ScenarioError> {
        let sc: Scenario = src.parse()?;
        sc.validate(src)?;
        Ok(sc)
    }

    /// Range checks of every field, naming it and its allowed range.
    pub fn validate(&self, src: &Source) -> Result<(), ScenarioError> {
        let mut c = Checker::new(src);
        if parse_epoch(&self.epoch_utc).is_none() {
            c.fail(
                "epoch_utc",
                format!("{:?} is not YYYY-MM-DDTHH:MM:SS[.fff][Z]", self.epoch_utc),
            );
        }
        c.positive("duration_s", self.duration_s, 1e8);
        let o = &self.orbit;
        match (&o.tle_line1, &o.tle_line2, o.perigee_altitude_m) {
            (Some(_), Some(_), _) => {}
            (None, None, Some(hp)) => {
                c.range("orbit.perigee_altitude_m", hp, 100e3, 1e8);
                if let Some(ha) = o.apogee_altitude_m {
                    c.range("orbit.apogee_altitude_m", ha, hp, 1e8);
                }
            }
            _ => c.fail(
                "orbit",
                "give either perigee_altitude_m (elements) or tle_line1 and tle_line2",
            ),
        }
        c.range("orbit.inclination_deg", o.inclination_deg, 0.0, 180.0);
        c.range("orbit.raan_deg", o.raan_deg, -360.0, 360.0);
        c.range("orbit.arg_perigee_deg", o.arg_perigee_deg, -360.0, 360.0);
        c.range("orbit.true_anomaly_deg", o.true_anomaly_deg, -360.0, 360.0);
        if !matches!(o.gravity.as_str(), "point_mass" | "j2") {
            c.fail(
                "orbit.gravity",
                format!("{:?}; allowed \"point_mass\", \"j2\"", o.gravity),
            );
        }
        let s = &self.spacecraft;
        c.range_all("spacecraft.inertia_kgm2", &s.inertia_kgm2, 1e-6, 1e7);
        let j = s.inertia_kgm2;
        if j[0] + j[1] < j[2] || j[1] + j[2] < j[0] || j[0] + j[2] < j[1] {
            c.fail(
                "spacecraft.inertia_kgm2",
                "violates the triangle inequality (not a rigid body)",
            );
        }
        if let Some(t) = s.truth_inertia_kgm2 {
            c.range_all("spacecraft.truth_inertia_kgm2", &t, 1e-6, 1e7);
        }
        c.range("spacecraft.mass_kg", s.mass_kg, 0.0, 1e6);
        if o.drag && s.aero != "none" && self.environment.atmosphere != "none" {
            c.positive("spacecraft.mass_kg", s.mass_kg, 1e6);
        }
        match s.aero.as_str() {
            "none" | "seed_b_cylinder" => {}
            "box" => match s.box_dims_m {
                Some(d) => c.range_all("spacecraft.box_dims_m", &d, 1e-3, 100.0),
                None => c.fail("spacecraft.box_dims_m", "required when aero = \"box\""),
            },
            other => c.fail(
                "spacecraft.aero",
                format!("{other:?}; allowed \"none\", \"box\", \"seed_b_cylinder\""),
            ),
        }
        c.range_all("spacecraft.cop_offset_b_m", &s.cop_offset_b_m, -10.0, 10.0);
        c.range("spacecraft.drag_coefficient", s.drag_coefficient, 0.0, 5.0);
        c.range_all(
            "spacecraft.residual_dipole_b_am2",
            &s.residual_dipole_b_am2,
            -100.0,
            100.0,
        );
        c.range_all(
            "spacecraft.internal_momentum_b_nms",
            &s.internal_momentum_b_nms,
            -1e4,
            1e4,
        );
        let i = &self.initial;
        if !matches!(
            i.attitude.as_str(),
            "quaternion" | "trajectory" | "seed_b_sun"
        ) {
            c.fail(
                "initial.attitude",
                format!(
                    "{:?}; allowed \"quaternion\", \"trajectory\", \"seed_b_sun\"",
                    i.attitude
                ),
            );
        }
        let qn = i.q_ib_wxyz.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !qn.is_finite() || qn < 1e-6 {
            c.fail(
                "initial.q_ib_wxyz",
                "must be a non-zero quaternion (it is normalised)",
            );
        }
        c.range_all(
            "initial.omega_ib_b_deg_s",
            &i.omega_ib_b_deg_s,
            -720.0,
            720.0,
        );
        let e = &self.environment;
        c.range("environment.igrf_degree", e.igrf_degree as f64, 1.0, 13.0);
        if !matches!(
            e.atmosphere.as_str(),
            "none" | "exponential" | "us1976" | "nrlmsise00"
        ) {
            c.fail(
                "environment.atmosphere",
                format!(
                    "{:?}; allowed \"none\", \"exponential\", \"us1976\", \"nrlmsise00\"",
                    e.atmosphere
                ),
            );
        }
        c.range("environment.f107", e.f107, 50.0, 400.0);
        c.range("environment.f107a", e.f107a, 50.0, 400.0);
        c.range("environment.ap", e.ap, 0.0, 400.0);
        let se = &self.sensors;
        c.range("sensors.mag_noise_t", se.mag_noise_t, 0.0, 1e-5);
        c.range_all("sensors.mag_bias_t", &se.mag_bias_t, -1e-4, 1e-4);
        c.range(
            "sensors.gyro_arw_rad_sqrt_s",
            se.gyro_arw_rad_sqrt_s,
            0.0,
            1e-2,
        );
        c.range(
            "sensors.gyro_rrw_rad_s_sqrt_s",
            se.gyro_rrw_rad_s_sqrt_s,
            0.0,
            1e-3,
        );
        c.range_all("sensors.gyro_bias_rad_s", &se.gyro_bias_rad_s, -0.05, 0.05);
        c.range("sensors.css_noise", se.css_noise, 0.0, 0.5);
        c.range("sensors.gnss_noise_m", se.gnss_noise_m, 0.0, 1e5);
        c.range(
            "sensors.rod_current_noise_a",
            se.rod_current_noise_a,
            0.0,
            1.0,
        );
        for (field, mode, time_field, t) in [
            (
                "sensors.mag_failure",
                &se.mag_failure,
                "sensors.mag_failure_time_s",
                se.mag_failure_time_s,
            ),
            (
                "sensors.gyro_failure",
                &se.gyro_failure,
                "sensors.gyro_failure_time_s",
                se.gyro_failure_time_s,
            ),
        ] {
            if !["none", "dead", "frozen"].contains(&mode.as_str()) {
                c.fail(
                    field,
                    format!("{mode:?}; allowed \"none\", \"dead\", \"frozen\""),
                );
            }
            c.range(time_field, t, 0.0, self.duration_s.max(0.0));
        }
        let a = &self.actuators;
        c.range_all("actuators.max_dipole_am2", &a.max_dipole_am2, 1e-6, 1e5);
        let f = &self.fsw;
        c.range("fsw.rate_hz", f.rate_hz, 0.01, 1000.0);
        c.range(
            "actuators.measurement_window_s",
            a.measurement_window_s,
            0.0,
            0.9 / f.rate_hz.max(0.01),
        );
        c.positive("actuators.rod_am2_per_a", a.rod_am2_per_a, 1e6);
        c.positive("actuators.rod_resistance_ohm", a.rod_resistance_ohm, 1e6);
        for (i, r) in a.failed_rods.iter().enumerate() {
            if !["x", "y", "z"].contains(&r.as_str()) || a.failed_rods[..i].contains(r) {
                c.fail(
                    "actuators.failed_rods",
                    format!("{r:?}; allowed: each of \"x\", \"y\", \"z\" at most once"),
                );
            }
        }
        c.range(
            "actuators.rod_failure_time_s",
            a.rod_failure_time_s,
            0.0,
            self.duration_s.max(0.0),
        );
        for (field, v, allowed) in [
            ("fsw.scalar", f.scalar.as_str(), &["f32", "f64"][..]),
            (
                "fsw.knowledge",
                f.knowledge.as_str(),
                &["estimated", "perfect"][..],
            ),
            (
                "fsw.initial_mode",
                f.initial_mode.as_str(),
                &["detumble", "sun_pointing", "target_tracking"][..],
            ),
            (
                "fsw.sun_pointing_law",
                f.sun_pointing_law.as_str(),
                &["spin", "seed_b_9", "seed_b_10"][..],
            ),
            ("fsw.spin_axis", f.spin_axis.as_str(), &["x", "y", "z"][..]),
        ] {
            if !allowed.contains(&v) {
                c.fail(field, format!("{v:?}; allowed {allowed:?}"));
            }
        }
        c.positive("fsw.xi_per_s", f.xi_per_s, 1.0);
        c.positive("fsw.detumble_exit_deg_s", f.detumble_exit_deg_s, 30.0);
        c.range("fsw.detumble_calm_s", f.detumble_calm_s, 0.0, 1e5);
        c.range("fsw.spin_rate_deg_s", f.spin_rate_deg_s, 0.0, 30.0);
        c.range("fsw.bdot_gain_nms", f.bdot_gain_nms, 0.0, 1e3);
        c.range("fsw.igrf_degree", f.igrf_degree as f64, 1.0, 13.0);
        c.positive("fsw.manoeuvre_s", f.manoeuvre_s, 1e6);
        c.range("fsw.n_skv", f64::from(f.n_skv), 1.0, 100_000.0);
        c.range("fsw.replan_variant", f64::from(f.replan_variant), 1.0, 2.0);
        c.range("fsw.handover_s", f.handover_s, 0.0, f.manoeuvre_s);
        if let Some(q) = f.target_q_ob_wxyz {
            if q.iter().map(|x| x * x).sum::<f64>().sqrt() < 1e-6 {
                c.fail("fsw.target_q_ob_wxyz", "must be a non-zero quaternion");
            }
            if self.actuators.torque_limit_nm.is_none() {
                c.fail(
                    "actuators.torque_limit_nm",
                    "required with fsw.target_q_ob_wxyz (the guidance commands torque)",
                );
            }
        }
        if let Some(l) = self.actuators.torque_limit_nm {
            c.range_all("actuators.torque_limit_nm", &l, 1e-9, 10.0);
        }
        c.positive("log.rate_hz", self.log.rate_hz, f.rate_hz.max(0.01));
        let d = &self.dispersions;
        c.range(
            "dispersions.initial_rate_sigma_deg_s",
            d.initial_rate_sigma_deg_s,
            0.0,
            100.0,
        );
        c.range(
            "dispersions.inertia_sigma_rel",
            d.inertia_sigma_rel,
            0.0,
            0.3,
        );
        c.range(
            "dispersions.rod_failure_probability",
            d.rod_failure_probability,
            0.0,
            1.0,
        );
        if d.rod_failure_probability > 0.0 && !a.failed_rods.is_empty() {
            c.fail(
                "dispersions.rod_failure_probability",
                "> 0 with actuators.failed_rods set; allowed: one of the two",
            );
        }
        c.range(
            "dispersions.sensor_failure_probability",
            d.sensor_failure_probability,
            0.0,
            1.0,
        );
        if d.sensor_failure_probability > 0.0
            && (se.mag_failure != "none" || se.gyro_failure != "none")
        {
            c.fail(
                "dispersions.sensor_failure_probability",
                "> 0 with sensors.mag_failure or sensors.gyro_failure set; allowed: one of the two",
            );
        }
        c.finish()
    }
}
