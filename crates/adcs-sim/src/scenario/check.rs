//! Validation of a scenario: the range of every key, the consistency between keys, and the build of the
//! flight and truth configurations the run makes, so that what `adcs-sim check` accepts also runs.
//!
//! Every refusal is a [`ScenarioError`] naming the file, the line, the dotted field and the allowed
//! range. [`Scenario::warnings`] lists what is accepted but outside a model's validity (the epoch
//! against the IGRF table); [`Strictness::Strict`] refuses those too.

use super::load::{ScenarioError, Source};
use super::schema::{
    AeroModel, AtmosphereModel, BodyAxis, FieldModel, FlightScalar, FswKind, FswProgram, FswTarget,
    Scenario, SensorFailure, SunModel, parse_epoch,
};
use crate::run::{RunError, fsw_params, initial_orbit};
use crate::time::Epoch as SimEpoch;
use adcs_core::Real;
use adcs_core::models::igrf::{EpochValidity, IgrfCoeffs};
use adcs_core::models::time::Epoch as CoreEpoch;

/// Longest run, s (about three years): `duration_s` and every override of it (CLI `--duration`, Python
/// `duration_s=`) are checked against it, so a mistyped exponent fails at once instead of running for days.
pub const MAX_DURATION_S: f64 = 1e8;

/// Longest scenario `name`, characters (it becomes a file name).
pub const MAX_NAME_CHARS: usize = 100;

/// Allowed field-model degrees (`environment.igrf_degree`, `fsw.igrf_degree`).
const IGRF_DEGREES: (u64, u64) = (1, 13);
/// Allowed `fsw.replan_variant`.
const REPLAN_VARIANTS: (u64, u64) = (1, 2);
/// Most re-planning segments `fsw.n_skv` (fewer when the manoeuvre has fewer flight steps).
const MAX_N_SKV: u64 = 100_000;

/// The allowed range of an integer key whose range is narrower than its type's, for the message of a
/// value the type cannot hold (-1, 1e20), which is refused while parsing, before the range checks.
fn integer_key_range(field: &str) -> Option<(u64, u64)> {
    match field {
        "environment.igrf_degree" | "fsw.igrf_degree" => Some(IGRF_DEGREES),
        "fsw.replan_variant" => Some(REPLAN_VARIANTS),
        "fsw.n_skv" => Some((1, MAX_N_SKV)),
        _ => None,
    }
}

/// A parse error of an integer key with the key's own range in place of its type's.
fn with_key_range(mut e: ScenarioError) -> ScenarioError {
    if let (Some((lo, hi)), Some(at)) = (
        integer_key_range(&e.field),
        e.message.find("allowed: an integer in ["),
    ) {
        e.message
            .replace_range(at.., &format!("allowed: an integer in [{lo}, {hi}]"));
    }
    e
}

/// Smallest norm of a scenario quaternion (it is normalised; below this the direction is noise).
pub const MIN_QUATERNION_NORM: f64 = 1e-6;
/// Largest norm of a scenario quaternion (its square stays far from overflow).
pub const MAX_QUATERNION_NORM: f64 = 1e6;

/// Smallest `spacecraft.mass_kg` when drag acts on the orbit, kg (1 g): the drag acceleration divides
/// by the mass, and a lighter body is no physical spacecraft.
pub const MIN_DRAG_MASS_KG: f64 = 1e-3;

/// Whether findings outside a model's validity are warnings or errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Strictness {
    /// Warn ([`Scenario::warnings`]) and run.
    #[default]
    Lenient,
    /// Refuse them as errors.
    Strict,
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

impl Checker<'_> {
    /// Requires four finite components whose norm, computed as the run computes it (no rescaling),
    /// is finite and in [[`MIN_QUATERNION_NORM`], [`MAX_QUATERNION_NORM`]]: the run divides by that
    /// norm, so an overflowing or underflowing one would make the attitude NaN at t = 0.
    fn quaternion(&mut self, field: &str, q: &[f64; 4]) {
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !q.iter().all(|x| x.is_finite())
            || !n.is_finite()
            || !(MIN_QUATERNION_NORM..=MAX_QUATERNION_NORM).contains(&n)
        {
            self.fail(
                field,
                format!(
                    "{q:?} has norm {n}; allowed: four finite numbers with a norm in \
                     [{MIN_QUATERNION_NORM:e}, {MAX_QUATERNION_NORM:e}] (it is normalised)"
                ),
            );
        }
    }

    /// Requires principal moments that a rigid body can have (each at most the sum of the others).
    fn inertia(&mut self, field: &str, j: &[f64; 3]) {
        self.range_all(field, j, 1e-6, 1e7);
        if j[0] + j[1] < j[2] || j[1] + j[2] < j[0] || j[0] + j[2] < j[1] {
            self.fail(
                field,
                format!(
                    "{j:?} violates the triangle inequality (not a rigid body); allowed: each moment \
                     at most the sum of the other two"
                ),
            );
        }
    }
}

/// Why a scenario `name` cannot be a file name inside the output folder, if it cannot.
fn bad_name(name: &str) -> Option<String> {
    let n = name.chars().count();
    if n == 0 || n > MAX_NAME_CHARS {
        return Some(format!(
            "{n} characters; allowed 1 to {MAX_NAME_CHARS} (it names the output files)"
        ));
    }
    if name.starts_with('.')
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
    {
        return Some(format!(
            "{name:?} is not a plain file name; allowed: ASCII letters, digits, '-', '_' and '.', not \
             starting with '.' (it names the output files, inside the output folder)"
        ));
    }
    None
}

/// Calendar fields of an epoch: year, month, day, hour, minute, second, nanosecond.
type EpochFields = (i32, u32, u32, u32, u32, u32, u32);

/// The epoch's calendar fields, checked as the run's two time scales check them.
fn epoch_fields(s: &str) -> Result<EpochFields, String> {
    let (y, mo, d, h, mi, sec, ns) =
        parse_epoch(s).ok_or_else(|| format!("{s:?} is not YYYY-MM-DDTHH:MM:SS[.fff][Z]"))?;
    CoreEpoch::from_utc(y, mo, d, h, mi, sec, ns).map_err(|e| format!("{s:?}: {e}"))?;
    Ok((y, mo, d, h, mi, sec, ns))
}

/// The dotted scenario field a run-time configuration error names in its context (e.g. `fsw.spin_axis`
/// in "Sun spin (fsw.spin_*)"), or `fallback`.
fn field_of_context(context: &str, fallback: &str) -> String {
    context
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
        .find(|w| w.contains('.') && !w.starts_with('.') && !w.ends_with('.'))
        .map(|w| w.trim_end_matches('_').to_owned())
        .unwrap_or_else(|| fallback.to_owned())
}

impl Scenario {
    /// Parses and validates a scenario (warnings are not errors; see [`Scenario::load_with`]).
    pub fn load(src: &Source) -> Result<Self, ScenarioError> {
        Self::load_with(src, Strictness::Lenient).map(|(sc, _)| sc)
    }

    /// Parses and validates a scenario; returns it with its warnings ([`Scenario::warnings`]), which
    /// [`Strictness::Strict`] turns into an error (the first).
    pub fn load_with(
        src: &Source,
        strictness: Strictness,
    ) -> Result<(Self, Vec<ScenarioError>), ScenarioError> {
        Self::load_for_duration(src, strictness, None)
    }

    /// As [`Scenario::load_with`], the warnings judged for a run of `duration_s` when given (a
    /// command-line override of `duration_s`), else of the file's `duration_s`.
    pub fn load_for_duration(
        src: &Source,
        strictness: Strictness,
        duration_s: Option<f64>,
    ) -> Result<(Self, Vec<ScenarioError>), ScenarioError> {
        let sc: Scenario = src.parse().map_err(with_key_range)?;
        sc.validate(src)?;
        let warnings = sc.warnings_for_duration(src, duration_s.unwrap_or(sc.duration_s));
        match (strictness, warnings.first()) {
            (Strictness::Strict, Some(w)) => Err(ScenarioError {
                message: format!("{} (refused in strict mode)", w.message),
                ..w.clone()
            }),
            _ => Ok((sc, warnings)),
        }
    }

    /// What is accepted but outside a model's validity: an epoch (at the start or the end of the run)
    /// outside the IGRF table, where the truth's and the flight software's field models both hold the
    /// nearest end row's coefficients (no secular variation).
    pub fn warnings(&self, src: &Source) -> Vec<ScenarioError> {
        self.warnings_for_duration(src, self.duration_s)
    }

    /// [`Scenario::warnings`] for a run of `duration_s` (the duration actually run, which the command
    /// line may override).
    pub fn warnings_for_duration(&self, src: &Source, duration_s: f64) -> Vec<ScenarioError> {
        let mut out = Vec::new();
        let Ok((y, mo, d, h, mi, s, ns)) = epoch_fields(&self.epoch_utc) else {
            return out;
        };
        let Ok(start) = CoreEpoch::from_utc(y, mo, d, h, mi, s, ns) else {
            return out;
        };
        let (first, last) = (
            adcs_core::models::igrf_coeffs::FIRST_YEAR,
            adcs_core::models::igrf_coeffs::LAST_YEAR,
        );
        for (what, epoch) in [
            ("starts", start),
            ("ends", start.add_seconds(duration_s.max(0.0))),
        ] {
            let (_, validity) = IgrfCoeffs::<f64>::at(epoch);
            let held = match validity {
                EpochValidity::Valid => continue,
                EpochValidity::ClampedBefore => format!("{first}-01-01"),
                EpochValidity::ClampedAfter => format!("{last}-01-01"),
            };
            out.push(src.error(
                "epoch_utc",
                format!(
                    "the run {what} outside the IGRF-14 table of this build ({first}-01-01 to \
                     {last}-01-01): the truth and on-board field models hold the {held} coefficients \
                     there (no secular variation); allowed without a warning: inside the table"
                ),
            ));
            break;
        }
        out
    }

    /// Every check of the scenario: the range of each key, the consistency between keys, then the build
    /// of the flight and truth configurations the run makes ([`Scenario::validate_for_run`]).
    pub fn validate(&self, src: &Source) -> Result<(), ScenarioError> {
        self.validate_fields(src)?;
        self.validate_for_run(src)
    }

    /// Parses and validates a scenario for a user flight software flying the whole cycle
    /// ([`crate::run::run_with`]): every check of [`Scenario::load`] except what only the built-in
    /// flight cycle needs (`sensors.enabled = true`, `environment.sun`, the flight configuration), so a
    /// user flight software may fly on ideal sensors. Warnings are not errors.
    pub fn load_for_user_fsw(src: &Source) -> Result<Self, ScenarioError> {
        let sc: Scenario = src.parse().map_err(with_key_range)?;
        sc.validate_for_user_fsw(src)?;
        Ok(sc)
    }

    /// The checks of [`Scenario::load_for_user_fsw`] on a parsed scenario (a Python dict's).
    pub fn validate_for_user_fsw(&self, src: &Source) -> Result<(), ScenarioError> {
        self.validate_fields_as(src, true)?;
        self.validate_run_parts(src, true)
    }

    /// The range of each key and the consistency between keys, naming the field and its allowed range.
    pub fn validate_fields(&self, src: &Source) -> Result<(), ScenarioError> {
        self.validate_fields_as(src, false)
    }

    /// [`Scenario::validate_fields`]; `user_fsw`: for a user flight software in place of `fsw.kind`'s.
    fn validate_fields_as(&self, src: &Source, user_fsw: bool) -> Result<(), ScenarioError> {
        let mut c = Checker::new(src);
        if let Some(why) = bad_name(&self.name) {
            c.fail("name", why);
        }
        if let Err(why) = epoch_fields(&self.epoch_utc) {
            c.fail("epoch_utc", why);
        }
        c.positive("duration_s", self.duration_s, MAX_DURATION_S);
        let o = &self.orbit;
        match (&o.tle_line1, &o.tle_line2, o.perigee_altitude_m) {
            (Some(_), Some(_), _)
                if o.perigee_altitude_m.is_some() || o.apogee_altitude_m.is_some() =>
            {
                c.fail(
                    "orbit.tle_line1",
                    "given with orbit.perigee_altitude_m / apogee_altitude_m (Keplerian elements); \
                     allowed: either the elements or tle_line1 and tle_line2, not both",
                );
            }
            (Some(l1), Some(l2), _) => {
                if let Err(e) = crate::orbit::tle::Tle::from_lines(l1, l2) {
                    c.fail(
                        "orbit.tle_line1",
                        format!("{e}; allowed: the two lines of a valid TLE"),
                    );
                }
                // SGP4 turns a TLE into a state with its own WGS-72 constants: a second Earth model
                // given here would be mixed with them without a word.
                if o.mu_m3_s2 != crate::orbit::MU_EARTH_M3_S2 {
                    c.fail(
                        "orbit.mu_m3_s2",
                        format!(
                            "{} with a TLE orbit (tle_line1/tle_line2), whose SGP4 state carries its own \
                             WGS-72 constants; allowed with a TLE: the default {:e} (omit the key)",
                            o.mu_m3_s2,
                            crate::orbit::MU_EARTH_M3_S2
                        ),
                    );
                }
                if o.earth_radius_m != crate::frames::WGS84_A_M {
                    c.fail(
                        "orbit.earth_radius_m",
                        format!(
                            "{} with a TLE orbit (tle_line1/tle_line2): the radius only turns \
                             perigee/apogee altitudes into a radius, and SGP4 uses its own WGS-72 \
                             radius; allowed with a TLE: the default {} (omit the key)",
                            o.earth_radius_m,
                            crate::frames::WGS84_A_M
                        ),
                    );
                }
            }
            (None, None, Some(hp)) => {
                c.range("orbit.perigee_altitude_m", hp, 100e3, 1e8);
                // The run's re-entry guard measures geodetic altitude above WGS-84, lowest at the
                // equator for a given radius: the perigee must lie as high above the WGS-84
                // equatorial radius as the perigee range asks above earth_radius_m (100 km), which
                // leaves 20 km to the guard's floor for J2, drag and the first perigee pass.
                let rp_min_m = crate::frames::WGS84_A_M + 100e3;
                if hp.is_finite()
                    && (100e3..=1e8).contains(&hp)
                    && o.earth_radius_m.is_finite()
                    && o.earth_radius_m + hp < rp_min_m
                {
                    c.fail(
                        "orbit.perigee_altitude_m",
                        format!(
                            "{hp} above orbit.earth_radius_m = {} puts the perigee at radius {} m, \
                             {} m above the WGS-84 equatorial radius {} m, near or below the run's \
                             re-entry floor ({} m); allowed: earth_radius_m + perigee_altitude_m >= \
                             {rp_min_m} m",
                            o.earth_radius_m,
                            o.earth_radius_m + hp,
                            o.earth_radius_m + hp - crate::frames::WGS84_A_M,
                            crate::frames::WGS84_A_M,
                            crate::guard::REENTRY_FLOOR_M
                        ),
                    );
                }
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
        c.range("orbit.mu_m3_s2", o.mu_m3_s2, 3.98e14, 3.99e14);
        c.range("orbit.earth_radius_m", o.earth_radius_m, 6.3e6, 6.4e6);
        c.range("orbit.raan_deg", o.raan_deg, -360.0, 360.0);
        c.range("orbit.arg_perigee_deg", o.arg_perigee_deg, -360.0, 360.0);
        c.range("orbit.true_anomaly_deg", o.true_anomaly_deg, -360.0, 360.0);
        let s = &self.spacecraft;
        c.inertia("spacecraft.inertia_kgm2", &s.inertia_kgm2);
        if let Some(t) = s.truth_inertia_kgm2 {
            c.inertia("spacecraft.truth_inertia_kgm2", &t);
        }
        if self.orbit.drag
            && s.aero != AeroModel::None
            && self.environment.atmosphere != AtmosphereModel::None
        {
            c.range("spacecraft.mass_kg", s.mass_kg, MIN_DRAG_MASS_KG, 1e6);
        } else {
            c.range("spacecraft.mass_kg", s.mass_kg, 0.0, 1e6);
        }
        if s.aero == AeroModel::Box {
            match s.box_dims_m {
                Some(d) => c.range_all("spacecraft.box_dims_m", &d, 1e-3, 100.0),
                None => c.fail("spacecraft.box_dims_m", "required when aero = \"box\""),
            }
        }
        c.range_all("spacecraft.cop_offset_b_m", &s.cop_offset_b_m, -10.0, 10.0);
        c.positive("spacecraft.drag_coefficient", s.drag_coefficient, 5.0);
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
        c.quaternion("initial.q_ib_wxyz", &i.q_ib_wxyz);
        c.range_all(
            "initial.omega_ib_b_deg_s",
            &i.omega_ib_b_deg_s,
            -720.0,
            720.0,
        );
        let e = &self.environment;
        c.range(
            "environment.igrf_degree",
            e.igrf_degree as f64,
            IGRF_DEGREES.0 as f64,
            IGRF_DEGREES.1 as f64,
        );
        let kinds = "allowed with fsw.kind = \"none\" or \"truth_bdot\" (the built-in flight software \
                     needs it)";
        if self.fsw.kind == FswKind::Builtin && !user_fsw {
            if !self.sensors.enabled {
                c.fail("sensors.enabled", format!("false; {kinds}"));
            }
            if e.sun == SunModel::None {
                c.fail("environment.sun", format!("\"none\"; {kinds}"));
            }
        }
        if e.magnetic_field == FieldModel::None && self.fsw.kind != FswKind::None {
            c.fail(
                "environment.magnetic_field",
                "\"none\" with a flight software that reads the field; allowed with fsw.kind = \"none\"",
            );
        }
        if !self.sensors.enabled
            && (self.sensors.mag_failure != SensorFailure::None
                || self.sensors.gyro_failure != SensorFailure::None)
        {
            c.fail(
                "sensors.enabled",
                "false with sensors.mag_failure or sensors.gyro_failure set; allowed: one of the two",
            );
        }
        if self.fsw.kind == FswKind::TruthBdot {
            c.positive(
                "fsw.truth_bdot_gain_am2_s_t",
                self.fsw.truth_bdot_gain_am2_s_t,
                1e9,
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
        let end = self.duration_s.max(0.0);
        c.range(
            "sensors.mag_failure_time_s",
            se.mag_failure_time_s,
            0.0,
            end,
        );
        c.range(
            "sensors.gyro_failure_time_s",
            se.gyro_failure_time_s,
            0.0,
            end,
        );
        let a = &self.actuators;
        c.range_all("actuators.max_dipole_am2", &a.max_dipole_am2, 1e-6, 1e5);
        let f = &self.fsw;
        c.range("fsw.rate_hz", f.rate_hz, 0.01, 1000.0);
        if f.target == crate::scenario::FswTarget::Qemu && f.kind != FswKind::Builtin {
            c.fail(
                "fsw.target",
                format!(
                    "\"qemu\" with fsw.kind = \"{}\"; allowed: \"qemu\" only with fsw.kind = \"builtin\" \
                     (the firmware flies the built-in flight cycle)",
                    f.kind.as_str()
                ),
            );
        }
        if f.target == crate::scenario::FswTarget::Qemu && f.scalar != FlightScalar::F32 {
            c.fail(
                "fsw.target",
                "\"qemu\" with fsw.scalar = \"f64\"; allowed: \"qemu\" only with \"f32\" (the firmware's scalar)",
            );
        }
        c.range(
            "actuators.measurement_window_s",
            a.measurement_window_s,
            0.0,
            0.9 / f.rate_hz.max(0.01),
        );
        c.positive("actuators.rod_am2_per_a", a.rod_am2_per_a, 1e6);
        c.positive("actuators.rod_resistance_ohm", a.rod_resistance_ohm, 1e6);
        if f.rod_monitor {
            // The monitor's absolute threshold, 5 % of the smallest rod's full current, must lie in
            // [1e-9, 100] A (`RodMonitorConfig`).
            let i_full_a = a
                .max_dipole_am2
                .iter()
                .fold(f64::INFINITY, |m, x| m.min(x / a.rod_am2_per_a));
            if !(2e-8..=2000.0).contains(&i_full_a) {
                c.fail(
                    "actuators.max_dipole_am2",
                    format!(
                        "with fsw.rod_monitor, the smallest full rod current max_dipole_am2 / \
                         rod_am2_per_a is {i_full_a} A; allowed [2e-8, 2000] A"
                    ),
                );
            }
        }
        for (k, r) in a.failed_rods.iter().enumerate() {
            if a.failed_rods[..k].contains(r) {
                c.fail(
                    "actuators.failed_rods",
                    format!(
                        "{:?} twice; allowed: each of \"x\", \"y\", \"z\" at most once",
                        r.as_str()
                    ),
                );
            }
        }
        c.range(
            "actuators.rod_failure_time_s",
            a.rod_failure_time_s,
            0.0,
            end,
        );
        c.positive("fsw.xi_per_s", f.xi_per_s, 1.0);
        c.positive("fsw.detumble_exit_deg_s", f.detumble_exit_deg_s, 30.0);
        c.range("fsw.detumble_calm_s", f.detumble_calm_s, 0.0, 1e5);
        c.positive("fsw.spin_rate_deg_s", f.spin_rate_deg_s, 30.0);
        let j = s.inertia_kgm2;
        let major = if j[0] >= j[1] && j[0] >= j[2] {
            BodyAxis::X
        } else if j[1] >= j[2] {
            BodyAxis::Y
        } else {
            BodyAxis::Z
        };
        // Only the built-in flight software spins (the other kinds read no fsw key but rate_hz).
        if f.kind == FswKind::Builtin && !user_fsw && j[f.spin_axis.index()] < j[major.index()] {
            c.fail(
                "fsw.spin_axis",
                format!(
                    "\"{}\" is not the major axis of spacecraft.inertia_kgm2 {j:?}; allowed: \"{}\" (the \
                     safe-mode spin is about the major axis)",
                    f.spin_axis, major
                ),
            );
        }
        c.range("fsw.bdot_gain_nms", f.bdot_gain_nms, 0.0, 1e3);
        c.range(
            "fsw.igrf_degree",
            f.igrf_degree as f64,
            IGRF_DEGREES.0 as f64,
            IGRF_DEGREES.1 as f64,
        );
        c.positive("fsw.manoeuvre_s", f.manoeuvre_s, 1e6);
        c.range(
            "fsw.replan_variant",
            f64::from(f.replan_variant),
            REPLAN_VARIANTS.0 as f64,
            REPLAN_VARIANTS.1 as f64,
        );
        c.range("fsw.handover_s", f.handover_s, 0.0, f.manoeuvre_s);
        if let Some(q) = f.target_q_ob_wxyz {
            c.quaternion("fsw.target_q_ob_wxyz", &q);
            if self.actuators.torque_limit_nm.is_none() {
                c.fail(
                    "actuators.torque_limit_nm",
                    "required with fsw.target_q_ob_wxyz (the guidance commands torque)",
                );
            }
            // The re-planning needs a flight step per segment at least: n_skv ≤ T / dt.
            let max_n = (f.manoeuvre_s * f.rate_hz)
                .floor()
                .clamp(1.0, MAX_N_SKV as f64);
            c.range("fsw.n_skv", f64::from(f.n_skv), 1.0, max_n);
        } else {
            c.range("fsw.n_skv", f64::from(f.n_skv), 1.0, MAX_N_SKV as f64);
        }
        if let Some(l) = self.actuators.torque_limit_nm {
            c.range_all("actuators.torque_limit_nm", &l, 1e-9, 10.0);
        }
        if f.program == FswProgram::Fourier {
            self.check_fourier_program(&mut c);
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
            && (se.mag_failure != SensorFailure::None || se.gyro_failure != SensorFailure::None)
        {
            c.fail(
                "dispersions.sensor_failure_probability",
                "> 0 with sensors.mag_failure or sensors.gyro_failure set; allowed: one of the two",
            );
        }
        if d.sensor_failure_probability > 0.0 && !se.enabled {
            c.fail(
                "dispersions.sensor_failure_probability",
                "> 0 with sensors.enabled = false (ideal sensors cannot fail); allowed: one of the two",
            );
        }
        c.finish()
    }

    /// Builds what the run builds from the scenario before its first step — the epoch in both time
    /// scales, the initial orbit, the truth spacecraft, aerodynamics, sensors and actuators, and the
    /// flight software's configuration in its scalar — and turns a refusal into a located error. Call
    /// after [`Scenario::validate_fields`] (it assumes the ranges hold).
    pub fn validate_for_run(&self, src: &Source) -> Result<(), ScenarioError> {
        self.validate_run_parts(src, false)
    }

    /// [`Scenario::validate_for_run`]; `user_fsw`: without the built-in flight configuration.
    fn validate_run_parts(&self, src: &Source, user_fsw: bool) -> Result<(), ScenarioError> {
        let (y, mo, d, h, mi, s, ns) =
            epoch_fields(&self.epoch_utc).map_err(|why| src.error("epoch_utc", why))?;
        let epoch = SimEpoch::from_utc(y, mo, d, h, mi, f64::from(s) + f64::from(ns) * 1e-9);
        let (r, v) = initial_orbit(self, &epoch).map_err(|e| locate(src, "orbit", e))?;
        let mu = self.orbit.mu_m3_s2;
        let energy = v.norm_squared() / 2.0 - mu / r.norm();
        let n_orb = (mu / (-mu / (2.0 * energy)).powi(3)).sqrt();
        if !(r.iter().chain(v.iter()).all(|x| x.is_finite()) && energy < 0.0 && n_orb.is_finite()) {
            return Err(src.error(
                "orbit",
                "the initial orbit is not a closed (elliptic) orbit; allowed: an Earth orbit",
            ));
        }
        self.truth_configs(src)?;
        if self.fsw.kind != FswKind::Builtin || user_fsw {
            return Ok(());
        }
        match self.fsw.scalar {
            FlightScalar::F32 => flight_config::<f32>(self, n_orb),
            FlightScalar::F64 => flight_config::<f64>(self, n_orb),
        }
        .map_err(|e| locate(src, "fsw", e))
    }

    /// The truth models the run builds, each refusal named by its field.
    fn truth_configs(&self, src: &Source) -> Result<(), ScenarioError> {
        use crate::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
        use crate::dynamics::Spacecraft;
        use crate::sensors::{
            coarse_sun::CoarseSunSensors, gnss::Gnss, gyro::Gyro, gyro::GyroConfig,
            magnetometer::Magnetometer, magnetometer::MagnetometerConfig,
            rod_current::RodCurrentSense,
        };
        use crate::torques::aero_box::BoxAero;
        use nalgebra::{Matrix3, Vector3};
        let v3 = |a: [f64; 3]| Vector3::new(a[0], a[1], a[2]);
        let at =
            |field: &'static str| move |e: adcs_core::ConfigError| src.error(field, e.to_string());
        let sc = &self.spacecraft;
        let (j_field, j) = match sc.truth_inertia_kgm2 {
            Some(j) => ("spacecraft.truth_inertia_kgm2", j),
            None => ("spacecraft.inertia_kgm2", sc.inertia_kgm2),
        };
        Spacecraft::<0>::new(
            Matrix3::from_diagonal(&v3(j)),
            v3(sc.internal_momentum_b_nms),
            [],
            true,
        )
        .map_err(at(j_field))?;
        if let (AeroModel::Box, Some(dm)) = (sc.aero, sc.box_dims_m) {
            BoxAero::new(
                dm[0],
                dm[1],
                dm[2],
                sc.drag_coefficient,
                v3(sc.cop_offset_b_m),
            )
            .map_err(at("spacecraft.box_dims_m"))?;
        }
        let se = &self.sensors;
        let dt = 1.0 / self.fsw.rate_hz;
        Magnetometer::new(
            MagnetometerConfig {
                bias_t: v3(se.mag_bias_t),
                ..MagnetometerConfig::white(se.mag_noise_t)
            },
            0,
            1,
        )
        .map_err(at("sensors.mag_noise_t"))?;
        Gyro::new(
            GyroConfig {
                initial_bias_rad_s: v3(se.gyro_bias_rad_s),
                ..GyroConfig::random_walks(dt, se.gyro_arw_rad_sqrt_s, se.gyro_rrw_rad_s_sqrt_s)
            },
            0,
            2,
        )
        .map_err(at("sensors.gyro_arw_rad_sqrt_s"))?;
        CoarseSunSensors::cube(1.0, 85f64.to_radians(), se.css_noise, 0, 3)
            .map_err(at("sensors.css_noise"))?;
        Gnss::new(se.gnss_noise_m, 0.1, 0, 4).map_err(at("sensors.gnss_noise_m"))?;
        RodCurrentSense::new(se.rod_current_noise_a, 0, 5)
            .map_err(at("sensors.rod_current_noise_a"))?;
        Magnetorquers::new(MagnetorquerConfig {
            max_dipole_am2: v3(self.actuators.max_dipole_am2),
            steps: 0,
            drive: Drive::Linear,
            tick_s: dt,
            measurement_window_s: self.actuators.measurement_window_s,
        })
        .map_err(at("actuators.max_dipole_am2"))?;
        Ok(())
    }
}

/// A run-time refusal as a located scenario error: the field it names (or `fallback`) and its line.
fn locate(src: &Source, fallback: &str, e: RunError) -> ScenarioError {
    match e {
        RunError::Scenario(e) => ScenarioError {
            file: src.file.clone(),
            line: src.line_of_field(&e.field),
            ..e
        },
        RunError::Config { context, source } => {
            let field = field_of_context(context, fallback);
            if field == context {
                src.error(&field, source.to_string())
            } else {
                src.error(&field, format!("{context}: {source}"))
            }
        }
        other => src.error(fallback, other.to_string()),
    }
}

/// The flight software's configuration in scalar `T`, as the run builds it.
fn flight_config<T: Real>(sc: &Scenario, n_orb: f64) -> Result<(), RunError> {
    let params = fsw_params::<T>(sc, n_orb)?;
    adcs_core::app::FswConfig::new(params).map_err(|source| RunError::Config {
        context: "flight cycle",
        source,
    })?;
    Ok(())
}

/// Most harmonics of `fsw.fourier_coefficients_nm` (the flight evaluator's
/// [`crate::analysis::fourier_optimal::MAX_TERMS`]).
const MAX_FOURIER_TERMS: usize = crate::analysis::fourier_optimal::MAX_TERMS;

impl Scenario {
    /// `fsw.program = "fourier"`: the program's keys, its on-board model and what it needs to fly.
    fn check_fourier_program(&self, c: &mut Checker<'_>) {
        let f = &self.fsw;
        let n = f.fourier_coefficients_nm.len();
        if n < 9 || n % 6 != 3 || n > 3 * (1 + 2 * MAX_FOURIER_TERMS) {
            c.fail(
                "fsw.fourier_coefficients_nm",
                format!(
                    "{n} numbers; allowed 3(1 + 2m) numbers with 1 <= m <= {MAX_FOURIER_TERMS} \
                     ([a0, A1, B1, ..., Am, Bm], each an x y z triple, N·m)"
                ),
            );
        }
        c.range_all(
            "fsw.fourier_coefficients_nm",
            &f.fourier_coefficients_nm,
            -10.0,
            10.0,
        );
        match f.fourier_q0_ob_wxyz {
            Some(q) => c.quaternion("fsw.fourier_q0_ob_wxyz", &q),
            None => c.fail(
                "fsw.fourier_q0_ob_wxyz",
                "required with fsw.program = \"fourier\" (the program's planned start attitude)",
            ),
        }
        if f.target_q_ob_wxyz.is_none() {
            c.fail(
                "fsw.target_q_ob_wxyz",
                "required with fsw.program = \"fourier\" (the program's target)",
            );
        }
        if f.target != FswTarget::Host || f.kind != FswKind::Builtin {
            c.fail(
                "fsw.program",
                "\"fourier\" flies on the host around the built-in cycle: fsw.kind = \"builtin\", \
                 fsw.target = \"host\"",
            );
        }
        let cycle_s = 1.0 / f.rate_hz;
        c.range(
            "fsw.fourier_dt_s",
            f.fourier_dt_s,
            cycle_s,
            f.manoeuvre_s / 10.0,
        );
        let k = f.fourier_dt_s / cycle_s;
        if k.is_finite() && (k - k.round()).abs() > 1e-9 * k.max(1.0) {
            c.fail(
                "fsw.fourier_dt_s",
                format!(
                    "{} s is not a whole multiple of the cycle period {cycle_s} s (1/fsw.rate_hz)",
                    f.fourier_dt_s
                ),
            );
        }
        let lim = self
            .actuators
            .torque_limit_nm
            .map_or(0.0, |l| l.iter().copied().fold(f64::INFINITY, f64::min));
        c.positive("fsw.fourier_max_torque_nm", f.fourier_max_torque_nm, lim);
        if let Some(r) = f.model_cop_offset_b_m {
            c.range_all("fsw.model_cop_offset_b_m", &r, -10.0, 10.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_error_names_field_line_and_range() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = -2.0\n");
        let mut c = Checker::new(&src);
        c.positive("sub.gain", -2.0, 10.0);
        c.range("a", 1.0, 0.0, 2.0);
        let e = c.finish().unwrap_err();
        assert_eq!(
            e.to_string(),
            "<string>:3: sub.gain: -2 is out of range; allowed (0, 10]"
        );
    }

    #[test]
    fn names_must_be_plain_file_names() {
        for ok in ["detumble-3u", "a", "run_2.v3", &"x".repeat(MAX_NAME_CHARS)] {
            assert_eq!(bad_name(ok), None, "{ok}");
        }
        for bad in [
            "",
            "..",
            ".",
            "../x",
            "a/b",
            "a\\b",
            ".hidden",
            "a b",
            "é",
            &"x".repeat(101),
        ] {
            assert!(
                bad_name(bad).is_some_and(|m| m.contains("allowed")),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn run_contexts_name_their_scenario_field() {
        assert_eq!(field_of_context("Sun spin (fsw.spin_*)", "fsw"), "fsw.spin");
        assert_eq!(
            field_of_context("actuators.max_dipole_am2", "fsw"),
            "actuators.max_dipole_am2"
        );
        assert_eq!(field_of_context("B-dot filter", "fsw"), "fsw");
        // A context naming a table prefix still locates: `fsw.spin` falls back to the [fsw] header.
        let src = Source::from_text("name = \"a\"\n[fsw]\nrate_hz = 1.0\n");
        assert_eq!(src.line_of_field("fsw.spin"), 2);
        assert_eq!(src.line_of_field("spacecraft.aero"), 1);
    }

    #[test]
    fn epoch_fields_follow_the_calendar() {
        assert!(epoch_fields("2024-02-29T23:59:59.5Z").is_ok());
        for bad in [
            "2023-02-29T00:00:00Z",
            "2024-13-01T00:00:00Z",
            "2024-04-31T00:00:00Z",
            "2024-01-01T24:00:00Z",
            "2024-01-01T00:60:00Z",
            "2024-01-01T00:00:60Z",
            "1799-12-31T00:00:00Z",
            "2024-01-01",
        ] {
            assert!(epoch_fields(bad).is_err(), "{bad}");
        }
    }
}
