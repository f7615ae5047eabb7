//! The parameter list of the flight cycle: every parameter's stable id, name, unit, kind, allowed range,
//! default and meaning, in one `const` table ([`INFO`]) from which the default table, the range checks
//! and the documentation (`crates/adcs-core/README.md`, section "Parameters") are all derived.
//!
//! Ids are the position in the list and never change: a new parameter is appended with the next id
//! (and the image version of [`super::image`] raised); a retired one keeps its slot.
//!
//! The defaults are the 3U CubeSat of seed A (DIGEST Part A: 3 kg, J = diag(0.005, 0.025, 0.025) kg·m²,
//! 0.2 A·m² rods) at 10 Hz, the configuration [`crate::app::example_params`] returns.

/// What a parameter's value is (all are stored as `f64`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A real number.
    Real,
    /// A whole number.
    Count,
    /// 0 (off) or 1 (on).
    Flag,
    /// One of the whole numbers of the range, each a named choice (listed in the parameter's doc).
    Choice,
}

/// One parameter's metadata.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamInfo {
    /// Stable id (its index in [`INFO`]).
    pub id: u16,
    /// Name, `snake_case`, unit in the name where it has one.
    pub name: &'static str,
    /// Unit (`-` for dimensionless).
    pub unit: &'static str,
    /// Kind of value.
    pub kind: Kind,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// Default (the seed A 3U CubeSat at 10 Hz).
    pub default: f64,
    /// Meaning.
    pub doc: &'static str,
}

macro_rules! parameters {
    ($( $var:ident: $name:literal, $unit:literal, $kind:ident, [$min:expr, $max:expr], $def:expr, $doc:literal; )*) => {
        /// Parameter ids by name (`P::CycleDtS as u16` is the id of `cycle_dt_s`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[repr(u16)]
        pub enum P {
            $(
                #[doc = $doc]
                $var,
            )*
        }

        /// Number of parameters.
        pub const COUNT: usize = [$(P::$var),*].len();

        // The range checks of the flight code: [`INFO`]'s bounds and kinds without the text, so that a
        // flight image that validates parameters does not link the names and docs. Three flat arrays
        // rather than one array of structs: no padding after each flag in flash.

        /// Smallest allowed value of each parameter, in id order.
        pub(crate) static MINS: [f64; COUNT] = [$($min),*];

        /// Largest allowed value of each parameter, in id order.
        pub(crate) static MAXS: [f64; COUNT] = [$($max),*];

        /// Whether each parameter must be a whole number (a count, flag or choice), in id order.
        pub(crate) static WHOLE: [bool; COUNT] = [$(!matches!(Kind::$kind, Kind::Real)),*];

        /// The default values, in id order.
        pub(crate) const DEFAULTS: [f64; COUNT] = [$($def),*];

        /// Every parameter's metadata, in id order.
        pub const INFO: [ParamInfo; COUNT] = [$(
            ParamInfo {
                id: P::$var as u16,
                name: $name,
                unit: $unit,
                kind: Kind::$kind,
                min: $min,
                max: $max,
                default: $def,
                doc: $doc,
            },
        )*];
    };
}

const PI: f64 = core::f64::consts::PI;

parameters! {
    CycleDtS: "cycle_dt_s", "s", Real, [1e-3, 100.0], 0.1,
        "Period of the flight cycle; every law's step period (estimator, B-dot differentiator, mode manager, tracking, re-planning, gyro monitor) is this one.";
    IgrfDegree: "igrf_degree", "-", Count, [1.0, 13.0], 10.0,
        "Degree of the on-board IGRF-14 model.";
    IgrfPeriodS: "igrf_period_s", "s", Real, [1e-3, 1e4], 1.0,
        "Interval between IGRF evaluations (extrapolated linearly in between), rounded to whole cycles (at least 1).";
    MagAlignQbsW: "mag_align_q_bs_w", "-", Real, [-1.0, 1.0], 1.0,
        "Magnetometer to body rotation q_bs, scalar part (the four components are a unit quaternion to 1e-3, renormalised; identity: the sensor axes are the body axes).";
    MagAlignQbsX: "mag_align_q_bs_x", "-", Real, [-1.0, 1.0], 0.0, "Magnetometer to body rotation q_bs, x.";
    MagAlignQbsY: "mag_align_q_bs_y", "-", Real, [-1.0, 1.0], 0.0, "Magnetometer to body rotation q_bs, y.";
    MagAlignQbsZ: "mag_align_q_bs_z", "-", Real, [-1.0, 1.0], 0.0, "Magnetometer to body rotation q_bs, z.";
    GyroAlignQbsW: "gyro_align_q_bs_w", "-", Real, [-1.0, 1.0], 1.0,
        "Gyro to body rotation q_bs, scalar part (unit quaternion to 1e-3; the range check of the gyro applies on the sensor axes).";
    GyroAlignQbsX: "gyro_align_q_bs_x", "-", Real, [-1.0, 1.0], 0.0, "Gyro to body rotation q_bs, x.";
    GyroAlignQbsY: "gyro_align_q_bs_y", "-", Real, [-1.0, 1.0], 0.0, "Gyro to body rotation q_bs, y.";
    GyroAlignQbsZ: "gyro_align_q_bs_z", "-", Real, [-1.0, 1.0], 0.0, "Gyro to body rotation q_bs, z.";
    SunAlignQbsW: "sun_align_q_bs_w", "-", Real, [-1.0, 1.0], 1.0,
        "Sun sensor to body rotation q_bs, scalar part (unit quaternion to 1e-3).";
    SunAlignQbsX: "sun_align_q_bs_x", "-", Real, [-1.0, 1.0], 0.0, "Sun sensor to body rotation q_bs, x.";
    SunAlignQbsY: "sun_align_q_bs_y", "-", Real, [-1.0, 1.0], 0.0, "Sun sensor to body rotation q_bs, y.";
    SunAlignQbsZ: "sun_align_q_bs_z", "-", Real, [-1.0, 1.0], 0.0, "Sun sensor to body rotation q_bs, z.";
    RodMaxDipoleXAm2: "rod_max_dipole_x_am2", "A·m²", Real, [1e-6, 1e5], 0.2,
        "Largest commanded dipole of the x rod.";
    RodMaxDipoleYAm2: "rod_max_dipole_y_am2", "A·m²", Real, [1e-6, 1e5], 0.2, "Largest commanded dipole of the y rod.";
    RodMaxDipoleZAm2: "rod_max_dipole_z_am2", "A·m²", Real, [1e-6, 1e5], 0.2, "Largest commanded dipole of the z rod.";
    RodScaleX: "rod_scale_x", "-", Real, [0.5, 2.0], 1.0,
        "Dipole the x rod makes per dipole commanded (its calibrated gain against nominal): the laws allocate the dipole the rod makes, within scale times its limit, and the cycle commands it divided by the scale.";
    RodScaleY: "rod_scale_y", "-", Real, [0.5, 2.0], 1.0, "Dipole the y rod makes per dipole commanded.";
    RodScaleZ: "rod_scale_z", "-", Real, [0.5, 2.0], 1.0, "Dipole the z rod makes per dipole commanded.";
    DipoleMinFieldT: "dipole_min_field_t", "T", Real, [1e-12, 1e-4], 1e-6,
        "Field below which a magnetic law commands no dipole (|B| guard of the allocation).";
    InertiaXKgm2: "inertia_x_kgm2", "kg·m²", Real, [1e-6, 1e6], 0.005,
        "Principal moment of inertia about body x (the flight code's knowledge).";
    InertiaYKgm2: "inertia_y_kgm2", "kg·m²", Real, [1e-6, 1e6], 0.025, "Principal moment of inertia about body y.";
    InertiaZKgm2: "inertia_z_kgm2", "kg·m²", Real, [1e-6, 1e6], 0.025, "Principal moment of inertia about body z.";
    OrbitRateRadS: "orbit_rate_rad_s", "rad/s", Real, [0.0, 0.01], 1.1e-3,
        "Orbital mean motion (seed A inverse dynamics).";
    MekfArwRadSqrtS: "mekf_arw_rad_sqrt_s", "rad/√s", Real, [0.0, 0.1], 4.4e-5,
        "Gyro angle random walk of the estimator's process noise.";
    MekfRrwRadSSqrtS: "mekf_rrw_rad_s_sqrt_s", "rad/s/√s", Real, [0.0, 0.1], 1e-6,
        "Gyro rate random walk of the estimator's process noise.";
    MekfP0AttRad: "mekf_p0_att_rad", "rad", Real, [1e-6, PI], 0.5,
        "Initial 1σ attitude error per axis.";
    MekfP0BiasRadS: "mekf_p0_bias_rad_s", "rad/s", Real, [1e-9, 1.0], 0.01,
        "Initial 1σ gyro bias error per axis.";
    MekfGateNis: "mekf_gate_nis", "-", Real, [1e-3, 1e6], 13.8,
        "Innovation gate on the normalised innovation squared (13.8: 99.9 % for 2 degrees of freedom).";
    MekfMaxCovTrace: "mekf_max_cov_trace", "-", Real, [1e-6, 1e6], 10.0,
        "Covariance trace above which the estimator restarts (must exceed the initial trace).";
    MekfMaxBiasRadS: "mekf_max_bias_rad_s", "rad/s", Real, [1e-6, 1.0], 0.05,
        "Limit of the bias estimate per axis.";
    GyroRangeRadS: "gyro_range_rad_s", "rad/s", Real, [1e-3, 100.0], 5.0,
        "Gyro measurement range per axis: a sample at or beyond it is over-range.";
    MekfMaxConsecutiveRejections: "mekf_max_consecutive_rejections", "-", Count, [1.0, 255.0], 5.0,
        "Consecutive gated measurements after which the estimator restarts from TRIAD.";
    TriadMinSeparationRad: "triad_min_separation_rad", "rad", Real, [1e-6, core::f64::consts::FRAC_PI_2], 0.1,
        "Smallest angle between TRIAD's two vectors (or to anti-parallel).";
    TriadMinNorm: "triad_min_norm", "-", Real, [1e-30, 1.0], 1e-12,
        "Shortest raw vector TRIAD accepts (in the sensor's unit).";
    MagSigmaRad: "mag_sigma_rad", "rad", Real, [1e-7, PI], 0.01,
        "Magnetometer direction noise, 1σ (estimator and TRIAD weight).";
    SunSigmaRad: "sun_sigma_rad", "rad", Real, [1e-7, PI], 0.02,
        "Sun sensor direction noise, 1σ.";
    DetumbleExitRadS: "detumble_exit_rad_s", "rad/s", Real, [1e-6, 10.0], 0.0175,
        "Rate below which DETUMBLE may end.";
    DetumbleEnterRadS: "detumble_enter_rad_s", "rad/s", Real, [1e-6, 10.0], 0.05,
        "Rate above which the pointing modes re-enter DETUMBLE (above the exit rate).";
    DetumbleCalmS: "detumble_calm_s", "s", Real, [0.0, 1e6], 60.0,
        "Time the rate must stay below the exit rate to leave DETUMBLE.";
    TumbleS: "tumble_s", "s", Real, [0.0, 1e6], 30.0,
        "Time the rate must stay above the enter rate to re-enter DETUMBLE.";
    SunAcquireAngleRad: "sun_acquire_angle_rad", "rad", Real, [1e-6, PI], 0.35,
        "Angle from the pointing axis to the Sun within which the Sun is acquired.";
    SunLostAngleRad: "sun_lost_angle_rad", "rad", Real, [1e-6, PI], 0.6,
        "Angle beyond which the Sun is lost (above the acquire angle).";
    SunAcquireS: "sun_acquire_s", "s", Real, [0.0, 1e6], 60.0,
        "Persistence of the Sun within (or beyond) its angle.";
    FaultS: "fault_s", "s", Real, [0.0, 1e6], 5.0,
        "Persistence of a sensor or actuator fault before SAFE.";
    SafeRecoverS: "safe_recover_s", "s", Real, [0.0, 1e6], 600.0,
        "Time without a fault after which SAFE recovers on its own (0: only by command).";
    PointingAxisBX: "pointing_axis_b_x", "-", Real, [-1.0, 1.0], 0.0,
        "Body axis pointed at the Sun, x (unit vector to 2e-3 with y and z).";
    PointingAxisBY: "pointing_axis_b_y", "-", Real, [-1.0, 1.0], 0.0, "Body axis pointed at the Sun, y.";
    PointingAxisBZ: "pointing_axis_b_z", "-", Real, [-1.0, 1.0], 1.0, "Body axis pointed at the Sun, z.";
    BdotGainNms: "bdot_gain_nms", "N·m·s", Real, [1e-15, 1e3], 2.0256180832886863e-5,
        "B-dot gain k (default: Avanzini and Giulietti's 2 ω0 (1 + sin ξ) J_min for ω0 = 1.1e-3 rad/s, ξ = 1 rad, J_min = 0.005 kg·m²).";
    BdotFilterTauS: "bdot_filter_tau_s", "s", Real, [0.0, 1e4], 1.0,
        "Time constant of the B-dot rate filter (0: no filter).";
    BdotMaxGapSamples: "bdot_max_gap_samples", "-", Count, [0.0, 16.0], 3.0,
        "Missing magnetometer samples the B-dot differentiator bridges.";
    SpinAxis: "spin_axis", "-", Choice, [0.0, 2.0], 2.0,
        "Axis of the Sun spin: 0 = x, 1 = y, 2 = z.";
    SpinRateRadS: "spin_rate_rad_s", "rad/s", Real, [1e-6, 10.0], 0.035,
        "Rate of the Sun spin.";
    SpinKnPerS: "spin_k_n_per_s", "1/s", Real, [1e-9, 10.0], 5e-3,
        "Nutation damping gain of the Sun spin.";
    SpinKpPerS: "spin_k_p_per_s", "1/s", Real, [0.0, 10.0], 2e-3,
        "Precession gain of the Sun spin (spin axis to the Sun).";
    SunPointingLaw: "sun_pointing_law", "-", Choice, [0.0, 2.0], 0.0,
        "Sun-pointing mode law: 0 = keep the Sun spin, 1 = seed B law (9), 2 = seed B law (10) (with the dipole law (6); body y at the Sun).";
    SeedBXiPerS: "seed_b_xi_per_s", "1/s", Real, [1e-9, 10.0], 0.01,
        "Seed B's closed-loop rate ξ (laws (9) and (10)).";
    TrackingOmegaNRadS: "tracking_omega_n_rad_s", "rad/s", Real, [1e-6, 10.0], 0.05,
        "Natural frequency of the quaternion-feedback tracking law, every axis.";
    TrackingZeta: "tracking_zeta", "-", Real, [0.0, 10.0], 0.9,
        "Damping ratio of the tracking law.";
    TrackingMaxTorqueXNm: "tracking_max_torque_x_nm", "N·m", Real, [1e-12, 10.0], 1e-5,
        "Torque limit of the tracking law about x (allocated to the rods).";
    TrackingMaxTorqueYNm: "tracking_max_torque_y_nm", "N·m", Real, [1e-12, 10.0], 1e-5, "Torque limit of the tracking law about y.";
    TrackingMaxTorqueZNm: "tracking_max_torque_z_nm", "N·m", Real, [1e-12, 10.0], 1e-5, "Torque limit of the tracking law about z.";
    ReplanEnabled: "replan_enabled", "-", Flag, [0.0, 1.0], 0.0,
        "Target tracking runs seed A's re-planned reorientation on a torque actuator (1) or quaternion feedback through the rods (0).";
    ReplanTargetQobW: "replan_target_q_ob_w", "-", Real, [-1.0, 1.0], 1.0,
        "Reorientation target, body to trajectory frame q_ob, scalar part (unit to 1e-3).";
    ReplanTargetQobX: "replan_target_q_ob_x", "-", Real, [-1.0, 1.0], 0.0, "Reorientation target q_ob, x.";
    ReplanTargetQobY: "replan_target_q_ob_y", "-", Real, [-1.0, 1.0], 0.0, "Reorientation target q_ob, y.";
    ReplanTargetQobZ: "replan_target_q_ob_z", "-", Real, [-1.0, 1.0], 0.0, "Reorientation target q_ob, z.";
    ReplanVariant: "replan_variant", "-", Choice, [0.0, 1.0], 0.0,
        "How a re-plan writes the program: 0 = local time, 1 = absolute time (seed A (10a), (10b)).";
    ReplanNSkv: "replan_n_skv", "-", Count, [1.0, 1e5], 4.0,
        "Re-plans over the manoeuvre (1: open loop).";
    ReplanDurationS: "replan_duration_s", "s", Real, [1e-3, 1e6], 200.0,
        "Manoeuvre duration.";
    ReplanHandoverS: "replan_handover_s", "s", Real, [0.0, 1e6], 10.0,
        "Remaining time at which the terminal hold takes over (below the duration).";
    HoldOmegaNRadS: "hold_omega_n_rad_s", "rad/s", Real, [1e-6, 10.0], 0.1,
        "Natural frequency of the terminal hold.";
    HoldZeta: "hold_zeta", "-", Real, [0.0, 10.0], 0.9,
        "Damping ratio of the terminal hold.";
    TorqueLimitXNm: "torque_limit_x_nm", "N·m", Real, [1e-12, 10.0], 1e-4,
        "Torque actuator limit about x (re-planning and terminal hold).";
    TorqueLimitYNm: "torque_limit_y_nm", "N·m", Real, [1e-12, 10.0], 1e-4, "Torque actuator limit about y.";
    TorqueLimitZNm: "torque_limit_z_nm", "N·m", Real, [1e-12, 10.0], 1e-4, "Torque actuator limit about z.";
    RodMonitorEnabled: "rod_monitor_enabled", "-", Flag, [0.0, 1.0], 1.0,
        "Run the rod health monitor on the sensed coil currents.";
    RodXAm2PerA: "rod_x_am2_per_a", "A·m²/A", Real, [1e-6, 1e6], 2.0,
        "Dipole per coil current of the x rod (the monitor's expected current is the command over it).";
    RodYAm2PerA: "rod_y_am2_per_a", "A·m²/A", Real, [1e-6, 1e6], 2.0, "Dipole per coil current of the y rod.";
    RodZAm2PerA: "rod_z_am2_per_a", "A·m²/A", Real, [1e-6, 1e6], 2.0, "Dipole per coil current of the z rod.";
    RodMonitorAbsTolA: "rod_monitor_abs_tol_a", "A", Real, [1e-9, 100.0], 5e-3,
        "Absolute current tolerance of the rod monitor.";
    RodMonitorRelTol: "rod_monitor_rel_tol", "-", Real, [0.0, 0.99], 0.1,
        "Relative current tolerance of the rod monitor.";
    RodMonitorPersistenceS: "rod_monitor_persistence_s", "s", Real, [1e-3, 1e4], 1.0,
        "Persistence before a rod is declared failed, rounded up to whole cycles (1 to 10000).";
    MagMonitorEnabled: "mag_monitor_enabled", "-", Flag, [0.0, 1.0], 1.0,
        "Run the magnetometer monitor (magnitude against the model, frozen output).";
    MagMonitorAbsTolT: "mag_monitor_abs_tol_t", "T", Real, [1e-9, 1e-3], 2e-6,
        "Absolute field-magnitude tolerance of the magnetometer monitor.";
    MagMonitorRelTol: "mag_monitor_rel_tol", "-", Real, [0.0, 0.99], 0.1,
        "Relative field-magnitude tolerance.";
    MagMonitorPersistenceS: "mag_monitor_persistence_s", "s", Real, [1e-3, 1e4], 3.0,
        "Persistence of an inconsistent magnitude, rounded up to whole cycles.";
    MagMonitorFrozenS: "mag_monitor_frozen_s", "s", Real, [1e-3, 1e4], 5.0,
        "Time of bit-identical samples that declares the magnetometer frozen, rounded up to whole cycles (at least 2).";
    GyroMonitorEnabled: "gyro_monitor_enabled", "-", Flag, [0.0, 1.0], 1.0,
        "Run the gyro monitor (against the magnetometer-derived rate, frozen output).";
    GyroMonitorMinFieldT: "gyro_monitor_min_field_t", "T", Real, [1e-12, 1e-4], 1e-6,
        "Field below which the magnetometer-derived rate is not formed.";
    GyroMonitorSmoothing: "gyro_monitor_smoothing", "-", Real, [1e-3, 1.0], 0.05,
        "Low-pass coefficient k of the witness rate (per cycle).";
    GyroMonitorAbsTolRadS: "gyro_monitor_abs_tol_rad_s", "rad/s", Real, [1e-4, 1.0], 0.06,
        "Absolute rate tolerance of the gyro monitor.";
    GyroMonitorRelTol: "gyro_monitor_rel_tol", "-", Real, [0.0, 0.99], 0.25,
        "Relative rate tolerance.";
    GyroMonitorPersistenceS: "gyro_monitor_persistence_s", "s", Real, [1e-3, 1e4], 5.0,
        "Persistence of an inconsistent rate, rounded up to whole cycles.";
    GyroMonitorFrozenS: "gyro_monitor_frozen_s", "s", Real, [1e-3, 1e4], 5.0,
        "Time of bit-identical samples that declares the gyro frozen, rounded up to whole cycles (at least 2).";
}
