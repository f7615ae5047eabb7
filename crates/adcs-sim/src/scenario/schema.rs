//! The scenario schema: every table and key of a scenario file, with its type, unit and default.
//!
//! Every string-valued key is an enum, so a wrong value is a parse error that lists the allowed values;
//! every fixed-size array refuses a wrong length. Range checks are in [`super::check`]; reading and
//! locating errors in [`super::load`].

use serde::{Deserialize, Deserializer};

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for output file names: 1 to 100 ASCII letters, digits, `-`, `_` or `.`, not
    /// starting with `.` (so the log stays inside the output folder).
    pub name: String,
    /// One line: what the scenario shows.
    pub purpose: String,
    /// Start epoch, UTC, `YYYY-MM-DDTHH:MM:SS` (optionally with fractional seconds and `Z`), a calendar
    /// date in 1800–2200. A run starting or ending outside the IGRF table (2000–2030; 1900–2030 with
    /// adcs-core's `igrf-historic`) is warned about (`adcs-sim check --strict` refuses it): both field
    /// models hold the end row's coefficients there.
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
    /// Perigee altitude above `earth_radius_m`, m.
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
    /// TLE line 1 (instead of elements: not with `perigee_altitude_m` or `apogee_altitude_m`).
    #[serde(default)]
    pub tle_line1: Option<String>,
    /// TLE line 2.
    #[serde(default)]
    pub tle_line2: Option<String>,
    /// Gravity model of the truth orbit: `point_mass` or `j2`.
    #[serde(default)]
    pub gravity: GravityModel,
    /// Atmospheric drag on the truth orbit, on by default (the aerodynamic force of `spacecraft.aero` over
    /// `spacecraft.mass_kg`, in the `environment.atmosphere` density); `false` keeps only its torque.
    #[serde(default = "default_true")]
    pub drag: bool,
    /// Earth's gravitational parameter of the truth (point-mass and J2 gravity, gravity-gradient torque,
    /// the initial elements, the energy check), m³/s², in [3.98e14, 3.99e14]; default 3.986004415e14
    /// (GGM03S, the model of the J2 term). Not with a TLE orbit (SGP4 has its own WGS-72 constants).
    #[serde(default = "default_mu")]
    pub mu_m3_s2: f64,
    /// Earth radius the perigee and apogee altitudes are measured from, m, in [6.3e6, 6.4e6]; default
    /// 6 378 137 (WGS-84 equatorial radius). The J2 term keeps its model's own reference radius. Not
    /// with a TLE orbit; `earth_radius_m + perigee_altitude_m` must be at least 6 478 137 m (100 km
    /// above the WGS-84 equator, where the run's re-entry guard measures altitude).
    #[serde(default = "default_earth_radius")]
    pub earth_radius_m: f64,
}

fn default_mu() -> f64 {
    crate::orbit::MU_EARTH_M3_S2
}

fn default_earth_radius() -> f64 {
    crate::frames::WGS84_A_M
}

/// Mass properties, geometry and internal momentum.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpacecraftSpec {
    /// Principal moments of inertia (body axes are principal), kg·m²: what the flight software knows.
    #[serde(deserialize_with = "exact")]
    pub inertia_kgm2: [f64; 3],
    /// True inertia when it differs from `inertia_kgm2` (Monte Carlo dispersions set it), kg·m².
    #[serde(default)]
    #[serde(deserialize_with = "exact_opt")]
    pub truth_inertia_kgm2: Option<[f64; 3]>,
    /// Mass, kg, in [0, 1e6]; at least 1e-3 (1 g) when drag acts on the orbit (`orbit.drag` with an
    /// `aero` model and an atmosphere).
    #[serde(default)]
    pub mass_kg: f64,
    /// Aerodynamic model: `none`, `box` (seed A eq. (1)/[A-u3]) or `seed_b_cylinder` ((B-u4)/(B-u5)).
    #[serde(default)]
    pub aero: AeroModel,
    /// Box dimensions along body x, y, z, m (for `box`).
    #[serde(default)]
    #[serde(deserialize_with = "exact_opt")]
    pub box_dims_m: Option<[f64; 3]>,
    /// Centre of pressure relative to the centre of mass, body axes, m (for `box`).
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    pub cop_offset_b_m: [f64; 3],
    /// Drag coefficient c0 (seed A: 2.2), in (0, 5].
    #[serde(default = "default_c0")]
    pub drag_coefficient: f64,
    /// Residual magnetic dipole, body axes, A·m².
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    pub residual_dipole_b_am2: [f64; 3],
    /// Constant internal (gyrostatic) momentum, body axes, N·m·s (seed B: 100 along x1).
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    pub internal_momentum_b_nms: [f64; 3],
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
    #[serde(default)]
    pub attitude: InitialAttitude,
    /// Body → inertial quaternion, scalar first; normalised, its norm in [1e-6, 1e6].
    #[serde(default = "identity_wxyz")]
    #[serde(deserialize_with = "exact")]
    pub q_ib_wxyz: [f64; 4],
    /// Body rate, deg/s.
    #[serde(default)]
    #[serde(deserialize_with = "exact")]
    pub omega_ib_b_deg_s: [f64; 3],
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
    pub atmosphere: AtmosphereModel,
    /// F10.7 (NRLMSISE-00).
    pub f107: f64,
    /// 81-day mean F10.7.
    pub f107a: f64,
    /// Daily Ap.
    pub ap: f64,
    /// Gravity-gradient torque on.
    pub gravity_gradient: bool,
    /// Geomagnetic field of the truth: `igrf` (degree `igrf_degree`) or `none` (zero field: no magnetic
    /// torque, no IGRF evaluation; needs `fsw.kind = "none"`).
    pub magnetic_field: FieldModel,
    /// Sun of the truth: `ephemeris` (position and conical eclipse) or `none` (no Sun: zero direction,
    /// always in shadow, no ephemeris or eclipse evaluation; needs `fsw.kind` other than `builtin`).
    pub sun: SunModel,
}

impl Default for EnvironmentSpec {
    fn default() -> Self {
        Self {
            igrf_degree: 13,
            atmosphere: AtmosphereModel::None,
            f107: 150.0,
            f107a: 150.0,
            ap: 4.0,
            gravity_gradient: true,
            magnetic_field: FieldModel::Igrf,
            sun: SunModel::Ephemeris,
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
    #[serde(deserialize_with = "exact")]
    pub mag_bias_t: [f64; 3],
    /// Gyro angle random walk, rad/√s.
    pub gyro_arw_rad_sqrt_s: f64,
    /// Gyro rate random walk, rad/s/√s.
    pub gyro_rrw_rad_s_sqrt_s: f64,
    /// Initial gyro bias, rad/s.
    #[serde(deserialize_with = "exact")]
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
    pub mag_failure: SensorFailure,
    /// When the magnetometer fails, s after the start.
    pub mag_failure_time_s: f64,
    /// Gyro failure injected at `gyro_failure_time_s`: `"none"`, `"dead"` (the sensing element reads no
    /// rate: only bias and noise remain) or `"frozen"` (the output holds the sample taken at the failure
    /// time, bit for bit).
    pub gyro_failure: SensorFailure,
    /// When the gyro fails, s after the start.
    pub gyro_failure_time_s: f64,
    /// Sensors modelled (default `true`); `false`: ideal sensors, the flight software gets the true
    /// field, the true mean rate of the previous cycle, the true position and velocity and the true rod
    /// currents, no coarse sun sensors and no noise draws (needs `fsw.kind` other than `builtin`).
    pub enabled: bool,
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
            enabled: true,
            mag_failure: SensorFailure::None,
            mag_failure_time_s: 0.0,
            gyro_failure: SensorFailure::None,
            gyro_failure_time_s: 0.0,
        }
    }
}

/// Actuators.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsSpec {
    /// Magnetorquer limit per axis, A·m².
    #[serde(deserialize_with = "exact")]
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
    #[serde(deserialize_with = "exact_opt")]
    pub torque_limit_nm: Option<[f64; 3]>,
    /// Rods that fail open (no dipole, no current) at `rod_failure_time_s`: any of `"x"`, `"y"`, `"z"`.
    #[serde(default)]
    pub failed_rods: Vec<BodyAxis>,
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
        let has = |a: BodyAxis| self.failed_rods.contains(&a);
        [has(BodyAxis::X), has(BodyAxis::Y), has(BodyAxis::Z)]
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
    /// Which flight software flies: `builtin` (the `adcs-core` cycle), `none` (no flight software: no
    /// command, the dynamics alone) or `truth_bdot` (B-dot on the magnetometer sample, the true field
    /// with `sensors.enabled = false`: `m = clip(−k ΔB_b/Δt, ±actuators.max_dipole_am2)` by backward
    /// difference of consecutive cycles, `k = fsw.truth_bdot_gain_am2_s_t`; no estimator). Only
    /// `builtin` reads the other `[fsw]` keys but `rate_hz`.
    pub kind: FswKind,
    /// Gain k of `fsw.kind = "truth_bdot"`, A·m²·s/T, in (0, 1e9]; default 1e5 (the peers' B-dot).
    pub truth_bdot_gain_am2_s_t: f64,
    /// Cycle rate, Hz.
    pub rate_hz: f64,
    /// Flight scalar type: `f32` or `f64`.
    pub scalar: FlightScalar,
    /// `estimated` (MEKF) or `perfect` (truth to the laws; analysis only).
    pub knowledge: Knowledge,
    /// Initial mode: `detumble`, `sun_pointing` or `target_tracking`.
    pub initial_mode: InitialMode,
    /// Sun-pointing law: `spin`, `seed_b_9` or `seed_b_10`.
    pub sun_pointing_law: SunPointingLawSpec,
    /// Seed B ξ, 1/s.
    pub xi_per_s: f64,
    /// Detumble exit rate, deg/s (re-entry at 3×).
    pub detumble_exit_deg_s: f64,
    /// Persistence below the exit rate before leaving detumble, s.
    pub detumble_calm_s: f64,
    /// Spin axis of the Sun spin: `x`, `y` or `z`; must be the major axis of `spacecraft.inertia_kgm2`.
    pub spin_axis: BodyAxis,
    /// Sun spin rate, deg/s, in (0, 30].
    pub spin_rate_deg_s: f64,
    /// B-dot gain, N·m·s; 0 = Avanzini & Giulietti's from the orbit.
    pub bdot_gain_nms: f64,
    /// IGRF degree on board.
    pub igrf_degree: usize,
    /// Seed A reorientation target, body → trajectory frame, wxyz (enables the re-planning guidance in
    /// target tracking; needs `actuators.torque_limit_nm`); normalised, its norm in [1e-6, 1e6].
    #[serde(deserialize_with = "exact_opt")]
    pub target_q_ob_wxyz: Option<[f64; 4]>,
    /// Manoeuvre time T, s.
    pub manoeuvre_s: f64,
    /// Re-planning segments n_skv (1 = open loop), at most `manoeuvre_s · rate_hz` (a flight step per
    /// segment).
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
    /// Where the flight software runs: `host` (the `adcs-core` cycle in this process) or `qemu` (the
    /// `crates/adcs-fw` firmware on QEMU's Cortex-M4F, processor in the loop; `fsw.scalar = "f32"` and
    /// `fsw.kind = "builtin"`).
    pub target: FswTarget,
    /// The reorientation program flown in target tracking (with `fsw.target_q_ob_wxyz`): `quintic`
    /// (the built-in re-planned quintic program, seed A eqs. (7)–(15)) or `fourier` (seed A eq. (18)
    /// with the coefficients `fsw.fourier_coefficients_nm`, flown by `adcs_sim::fsw_program` around the
    /// built-in estimator and modes: program torque as feed-forward, the on-board model's trajectory
    /// under it as reference, quaternion PD feedback on the error; `fsw.target = "host"`).
    pub program: FswProgram,
    /// Fourier program (18) as `[a0, A1, B1, ..., Am, Bm]`, each a body (x, y, z) triple, N·m, with
    /// `an cos(n pi t / t_k + phase_n) = An cos(n pi t / t_k) - Bn sin(n pi t / t_k)`: 3(1 + 2m) finite
    /// numbers, 1 <= m <= 12 (the optimiser's vector, `adcs_sim::analysis::fourier_optimal`); its
    /// manoeuvre time t_k is `fsw.manoeuvre_s`.
    pub fourier_coefficients_nm: Vec<f64>,
    /// Attitude the Fourier program was planned from, body -> trajectory frame, wxyz, at rest relative
    /// to that frame: the start of the on-board reference trajectory (required with `program = "fourier"`).
    #[serde(deserialize_with = "exact_opt")]
    pub fourier_q0_ob_wxyz: Option<[f64; 4]>,
    /// Hold step of the Fourier program, s (the optimiser's `dt_s`): the series is evaluated at multiples
    /// of it and held; a whole multiple of the cycle period `1/fsw.rate_hz`, at most `manoeuvre_s / 10`.
    pub fourier_dt_s: f64,
    /// Per-axis saturation of the Fourier program's torque, N·m (the optimiser's `M_lim`), in
    /// (0, the actuator's `actuators.torque_limit_nm`].
    pub fourier_max_torque_nm: f64,
    /// On-board model centre of pressure relative to the centre of mass, body, m, of the Fourier
    /// program's aerodynamic torque model (optional; default `spacecraft.cop_offset_b_m`, the truth's): a
    /// model differing from the truth, e.g. before identification (`adcs_sim::analysis::flight_model`).
    /// The on-board inertia is `spacecraft.inertia_kgm2` (the truth's `spacecraft.truth_inertia_kgm2` when
    /// set).
    #[serde(deserialize_with = "exact_opt")]
    pub model_cop_offset_b_m: Option<[f64; 3]>,
}

impl Default for FswSpec {
    fn default() -> Self {
        Self {
            kind: FswKind::Builtin,
            truth_bdot_gain_am2_s_t: 1e5,
            rate_hz: 10.0,
            scalar: FlightScalar::F32,
            knowledge: Knowledge::Estimated,
            initial_mode: InitialMode::Detumble,
            sun_pointing_law: SunPointingLawSpec::Spin,
            xi_per_s: 1e-3,
            detumble_exit_deg_s: 1.0,
            detumble_calm_s: 60.0,
            spin_axis: BodyAxis::Z,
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
            target: FswTarget::Host,
            program: FswProgram::Quintic,
            fourier_coefficients_nm: Vec::new(),
            fourier_q0_ob_wxyz: None,
            fourier_dt_s: 0.5,
            fourier_max_torque_nm: 3.5e-6,
            model_cop_offset_b_m: None,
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
    /// rod failures. Not combinable with `sensors.mag_failure` or `sensors.gyro_failure`, nor with
    /// `sensors.enabled = false` (ideal sensors do not fail).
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

/// A fixed-size array that refuses any other length (serde's own `[T; N]` reads the first `N` elements
/// and drops the rest).
fn exact<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    d.deserialize_seq(ExactVisitor::<N>)
}

/// Reads `[f64; N]` from a sequence; every error (a scalar where the array belongs, a wrong length)
/// says "an array of exactly N numbers", so a message names the expected shape, not "a sequence".
struct ExactVisitor<const N: usize>;

impl<'de, const N: usize> serde::de::Visitor<'de> for ExactVisitor<N> {
    type Value = [f64; N];

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "an array of exactly {N} numbers")
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = [0.0; N];
        let mut n = 0;
        for slot in out.iter_mut() {
            match seq.next_element::<f64>()? {
                Some(x) => *slot = x,
                None => return Err(serde::de::Error::invalid_length(n, &self)),
            }
            n += 1;
        }
        // Extra elements are counted (not read as numbers) so that the message gives the true length.
        while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            n += 1;
        }
        if n == N {
            Ok(out)
        } else {
            Err(serde::de::Error::invalid_length(n, &self))
        }
    }
}

/// [`exact`] for an optional key.
fn exact_opt<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    exact(d).map(Some)
}

/// Declares a string-valued key's enum: its variants, their TOML spellings (the only accepted values)
/// and the default.
macro_rules! string_enum {
    ($(#[$doc:meta])* $name:ident, default $default:ident, { $($(#[$vdoc:meta])* $variant:ident = $text:literal),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
        pub enum $name {
            $($(#[$vdoc])* #[serde(rename = $text)] $variant),+
        }

        impl $name {
            /// Every value, in the order the schema lists them.
            pub const ALL: &'static [Self] = &[$(Self::$variant),+];

            /// The value as spelled in a scenario file.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(Self::$variant => $text),+
                }
            }
        }

        impl Default for $name {
            fn default() -> Self {
                Self::$default
            }
        }

        impl std::str::FromStr for $name {
            type Err = String;

            /// The value spelled `s` in a scenario file; the error lists the allowed values.
            fn from_str(s: &str) -> Result<Self, String> {
                Self::ALL.iter().copied().find(|v| v.as_str() == s).ok_or_else(|| {
                    let allowed: Vec<String> =
                        Self::ALL.iter().map(|v| format!("{:?}", v.as_str())).collect();
                    format!("{s:?}; allowed {}", allowed.join(", "))
                })
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

string_enum!(
    /// Gravity model of the truth orbit (`orbit.gravity`).
    GravityModel, default J2, {
        /// Point-mass Earth.
        PointMass = "point_mass",
        /// Point mass plus the J2 zonal term.
        J2 = "j2",
    }
);

string_enum!(
    /// Geomagnetic field model of the truth (`environment.magnetic_field`).
    FieldModel, default Igrf, {
        /// IGRF-14 to `environment.igrf_degree`.
        Igrf = "igrf",
        /// No field.
        None = "none",
    }
);

string_enum!(
    /// Sun model of the truth (`environment.sun`).
    SunModel, default Ephemeris, {
        /// Sun ephemeris and conical eclipse.
        Ephemeris = "ephemeris",
        /// No Sun (always in shadow).
        None = "none",
    }
);

string_enum!(
    /// Which flight software flies (`fsw.kind`).
    FswKind, default Builtin, {
        /// The `adcs-core` flight cycle.
        Builtin = "builtin",
        /// No flight software (no command).
        None = "none",
        /// B-dot on the (ideal: true) field at the cycle rate, no estimator.
        TruthBdot = "truth_bdot",
    }
);

string_enum!(
    /// Aerodynamic torque model of the truth (`spacecraft.aero`).
    AeroModel, default None, {
        /// No aerodynamic torque.
        None = "none",
        /// Seed A's box, eq. (1)/[A-u3] (needs `box_dims_m`).
        Box = "box",
        /// Seed B's cylinder with panels, (B-u4)/(B-u5).
        SeedBCylinder = "seed_b_cylinder",
    }
);

string_enum!(
    /// How `initial.q_ib_wxyz` is read (`initial.attitude`).
    InitialAttitude, default Quaternion, {
        /// Body to inertial.
        Quaternion = "quaternion",
        /// Body to seed A's trajectory frame, the rate relative to that frame.
        Trajectory = "trajectory",
        /// Seed B's start: body y at the Sun, body x in the orbit plane (the quaternion is ignored).
        SeedBSun = "seed_b_sun",
    }
);

string_enum!(
    /// Atmosphere density model of the truth (`environment.atmosphere`).
    AtmosphereModel, default None, {
        /// No atmosphere (no drag torque).
        None = "none",
        /// Piecewise exponential.
        Exponential = "exponential",
        /// US Standard Atmosphere 1976.
        Us1976 = "us1976",
        /// NRLMSISE-00 with the space weather of `[environment]`.
        Nrlmsise00 = "nrlmsise00",
    }
);

string_enum!(
    /// A sensor failure injected into the truth (`sensors.mag_failure`, `sensors.gyro_failure`).
    SensorFailure, default None, {
        /// Healthy sensor.
        None = "none",
        /// The sensing element reads zero: only bias and noise remain.
        Dead = "dead",
        /// The output holds the sample taken at the failure time, bit for bit.
        Frozen = "frozen",
    }
);

string_enum!(
    /// A body axis (`fsw.spin_axis`, `actuators.failed_rods`).
    BodyAxis, default Z, {
        /// Body x.
        X = "x",
        /// Body y.
        Y = "y",
        /// Body z.
        Z = "z",
    }
);

impl BodyAxis {
    /// Index of the axis in a body vector (x 0, y 1, z 2).
    pub fn index(self) -> usize {
        match self {
            Self::X => 0,
            Self::Y => 1,
            Self::Z => 2,
        }
    }
}

string_enum!(
    /// The flight software's scalar type (`fsw.scalar`).
    FlightScalar, default F32, {
        /// Single precision (the flight build).
        F32 = "f32",
        /// Double precision.
        F64 = "f64",
    }
);

string_enum!(
    /// Where the flight software runs (`fsw.target`).
    FswTarget, default Host, {
        /// The `adcs-core` cycle on the host (software in the loop).
        Host = "host",
        /// The flight firmware under QEMU (processor in the loop, `crate::pil`).
        Qemu = "qemu",
    }
);

string_enum!(
    /// Where the laws' attitude comes from (`fsw.knowledge`).
    Knowledge, default Estimated, {
        /// The MEKF's estimate.
        Estimated = "estimated",
        /// The truth (analysis only).
        Perfect = "perfect",
    }
);

string_enum!(
    /// The flight software's mode at the start (`fsw.initial_mode`).
    InitialMode, default Detumble, {
        /// B-dot detumbling.
        Detumble = "detumble",
        /// Sun pointing with `fsw.sun_pointing_law`.
        SunPointing = "sun_pointing",
        /// Target tracking (seed A's re-planned reorientation with `fsw.target_q_ob_wxyz`).
        TargetTracking = "target_tracking",
    }
);

string_enum!(
    /// The Sun-pointing law (`fsw.sun_pointing_law`).
    SunPointingLawSpec, default Spin, {
        /// Major-axis spin with its momentum at the Sun.
        Spin = "spin",
        /// Seed B's law (6)+(9).
        SeedB9 = "seed_b_9",
        /// Seed B's law (6)+(10).
        SeedB10 = "seed_b_10",
    }
);

impl SunPointingLawSpec {
    /// One of seed B's laws (which point body y at the Sun).
    pub fn is_seed_b(self) -> bool {
        matches!(self, Self::SeedB9 | Self::SeedB10)
    }
}

string_enum!(
    /// The reorientation program of target tracking (`fsw.program`).
    FswProgram, default Quintic, {
        /// The built-in re-planned quintic program.
        Quintic = "quintic",
        /// Seed A's Fourier program (18) with feedback (`adcs_sim::fsw_program`).
        Fourier = "fourier",
    }
);

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct A {
        #[serde(deserialize_with = "exact")]
        v: [f64; 3],
        #[serde(default, deserialize_with = "exact_opt")]
        o: Option<[f64; 4]>,
    }

    #[test]
    fn fixed_arrays_refuse_other_lengths() {
        let a: A = toml::from_str("v = [1, 2.5, 3]\no = [1, 0, 0, 0]").unwrap();
        assert_eq!((a.v, a.o), ([1.0, 2.5, 3.0], Some([1.0, 0.0, 0.0, 0.0])));
        assert_eq!(toml::from_str::<A>("v = [1, 2, 3]").unwrap().o, None);
        for bad in [
            "v = [1, 2]",
            "v = [1, 2, 3, 4]",
            "v = [1, 2, 3]\no = [1, 2, 3]",
        ] {
            let e = toml::from_str::<A>(bad).unwrap_err();
            assert!(e.message().contains("invalid length"), "{bad}: {e}");
        }
        // The message names the expected shape and the true length, for a scalar too.
        for (bad, what) in [
            (
                "v = 0.1",
                "invalid type: floating point `0.1`, expected an array of exactly 3 numbers",
            ),
            (
                "v = [1, 2, 3, 4, 5]",
                "invalid length 5, expected an array of exactly 3 numbers",
            ),
            (
                "v = [1, 2]",
                "invalid length 2, expected an array of exactly 3 numbers",
            ),
        ] {
            let e = toml::from_str::<A>(bad).unwrap_err();
            assert!(e.message().contains(what), "{bad}: {e}");
        }
    }

    #[test]
    fn enum_values_round_trip_and_others_are_refused() {
        for v in SunPointingLawSpec::ALL {
            assert_eq!(v.as_str().parse::<SunPointingLawSpec>(), Ok(*v));
        }
        assert_eq!("nrlmsise00".parse(), Ok(AtmosphereModel::Nrlmsise00));
        let e = "msis".parse::<AtmosphereModel>().unwrap_err();
        assert!(e.contains("allowed") && e.contains("\"us1976\""), "{e}");
        #[derive(Debug, Deserialize)]
        struct K {
            #[allow(dead_code)]
            k: Knowledge,
        }
        let e = toml::from_str::<K>("k = \"Perfect\"").unwrap_err();
        assert!(e.message().contains("`perfect`"), "{e}");
    }
}
