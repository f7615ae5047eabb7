//! The end-of-run summary of a closed-loop run and the accumulator that builds it tick by tick.
//!
//! [`SummaryAccumulator`] takes each tick's truth and flight output ([`Tick`]), the rod currents of each
//! drive segment and the timed flight cycles, and [`SummaryAccumulator::finish`] turns them into the
//! [`Summary`] figures: detumbling time (held below 1°/s for [`DETUMBLED_HOLD_S`]), mode timeline,
//! Sun-pointing accuracy, knowledge error, rod energy, the flight code's failure verdicts, and the late
//! angle of attack.

use crate::dynamics;
use adcs_core::estimation::gyro_monitor::GyroFault;
use adcs_core::estimation::mag_monitor::MagFault;
use adcs_core::modes::Mode;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

/// How long |ω| must stay below 1°/s to count as detumbled, s.
pub const DETUMBLED_HOLD_S: f64 = 60.0;

/// End-of-run figures.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Flight scalar.
    pub scalar: String,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// The run was interrupted ([`crate::run::RunOptions::stop`]) before its duration; `simulated_s` is
    /// the time it ran.
    pub stopped_early: bool,
    /// Initial |ω|, deg/s.
    pub initial_rate_deg_s: f64,
    /// Final |ω|, deg/s.
    pub final_rate_deg_s: f64,
    /// First time |ω| fell below 1°/s and stayed below it for [`DETUMBLED_HOLD_S`], s (None if never).
    pub time_to_1deg_s: Option<f64>,
    /// The same in orbits.
    pub orbits_to_1deg: Option<f64>,
    /// Orbital period, s.
    pub orbit_period_s: f64,
    /// Final mode.
    pub final_mode: String,
    /// Mode transitions `(t_s, mode)`.
    pub mode_timeline: Vec<(f64, String)>,
    /// Angle between the Sun-pointing axis and the Sun in sunlight after the first entry into Sun
    /// pointing, deg: mean, max.
    pub sun_angle_mean_deg: Option<f64>,
    /// Maximum of the same.
    pub sun_angle_max_deg: Option<f64>,
    /// Maximum |ω_i| of any axis in Sun pointing (after 1 orbit in it), deg/s.
    pub sun_pointing_max_axis_rate_deg_s: Option<f64>,
    /// Attitude knowledge error (estimate vs truth) after initialisation, deg: RMS.
    pub knowledge_error_rms_deg: Option<f64>,
    /// Ohmic energy in the rods, J.
    pub rod_energy_j: f64,
    /// First time the flight cycle treated each rod (x, y, z) as failed (its rod monitor's verdict or a
    /// report), s; `None` for a rod it never did.
    pub rods_declared_failed_s: [Option<f64>; 3],
    /// First time the flight cycle's magnetometer monitor declared the magnetometer failed, s, and why
    /// (`"magnitude"` or `"frozen"`); `None` if it never did.
    pub mag_declared_failed: Option<(f64, String)>,
    /// The same for the gyro monitor (`"inconsistent"`, `"frozen"` or `"silent"`).
    pub gyro_declared_failed: Option<(f64, String)>,
    /// Seed A eq. (12) Φ between the achieved and the target attitude in the trajectory frame at the end, deg.
    pub reorientation_error_deg: Option<f64>,
    /// Largest spatial angle of attack (body x against the flow) over the second half of the run, deg.
    pub attack_angle_max_late_deg: f64,
    /// Messages in the MCAP (0 without a log).
    pub log_messages: u64,
    /// Wall-clock time of the run, s.
    pub wall_s: f64,
    /// Simulated seconds per wall second.
    pub speed: f64,
    /// CPU time of the run's thread, s (Linux `/proc/thread-self/schedstat`; `None` elsewhere). On a
    /// shared machine the wall time includes other processes' turns; this does not.
    pub cpu_s: Option<f64>,
    /// Simulated seconds per CPU second.
    pub speed_cpu: Option<f64>,
    /// Host time of one flight cycle (`adcs_core::app::step` with the coarse-sun-sensor processing), µs:
    /// mean wall time of every [`FLIGHT_TIMING_EVERY`]-th cycle, the slowest 1 % of the samples (the
    /// cycles in which the OS preempted the run) left out.
    pub flight_cycle_us: f64,
    /// What flew when it was not the built-in flight cycle: `"none"` (`fsw.kind = "none"`: no flight
    /// software, so no modes and no flight-cycle time) or `"truth_bdot"` (the truth-field B-dot: no
    /// modes); absent for the built-in cycle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flight_software: Option<String>,
    /// The flight cycles' cost on the target processor (processor/hardware in the loop); absent when
    /// the flight software ran on the host.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<TargetSummary>,
}

/// The flight cycles' cost on the target processor, from every cycle's
/// [`crate::fsw::TargetCost`] (the `/fsw/target` channel of the log).
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct TargetSummary {
    /// Cycles that reported a cost.
    pub cycles: u64,
    /// Instructions per cycle: median (the upper middle of an even count).
    pub instructions_median: u32,
    /// Instructions per cycle: maximum.
    pub instructions_max: u32,
    /// Stack high-water mark of the flight loop, bytes: median over the cycles.
    pub stack_hwm_median_bytes: u32,
    /// The same: maximum.
    pub stack_hwm_max_bytes: u32,
}

/// CPU time of the calling thread, s (Linux only).
pub fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// One flight cycle in this many is timed for [`Summary::flight_cycle_us`] (reading the clock costs
/// ~25 ns, ~1 % of a tick; sampling makes it negligible). Prime, so that the samples do not lock onto the
/// flight code's own periods (IGRF and Sun every 10th cycle at 10 Hz).
pub const FLIGHT_TIMING_EVERY: u64 = 17;

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let opt =
            |x: Option<f64>, unit: &str| x.map_or("—".to_owned(), |v| format!("{v:.3} {unit}"));
        let shown = match self.flight_software.as_deref() {
            None => format!("{} flight code", self.scalar),
            Some("none") => "no flight software".to_owned(),
            Some("truth_bdot") => "truth-field B-dot, no flight code".to_owned(),
            Some(other) => other.to_owned(),
        };
        let has_modes = self.flight_software.is_none();
        writeln!(f, "scenario            {} ({shown})", self.scenario)?;
        writeln!(
            f,
            "simulated           {:.0} s ({:.2} orbits){}",
            self.simulated_s,
            self.simulated_s / self.orbit_period_s,
            if self.stopped_early {
                " — interrupted before the end of the scenario"
            } else {
                ""
            }
        )?;
        writeln!(
            f,
            "body rate           {:.3} deg/s -> {:.4} deg/s",
            self.initial_rate_deg_s, self.final_rate_deg_s
        )?;
        writeln!(
            f,
            "below 1 deg/s from  {} ({})",
            opt(self.time_to_1deg_s, "s"),
            opt(self.orbits_to_1deg, "orbits")
        )?;
        let modes: Vec<String> = self
            .mode_timeline
            .iter()
            .map(|(t, m)| format!("{m}@{t:.0}s"))
            .collect();
        if has_modes {
            writeln!(f, "modes               {}", modes.join(" -> "))?;
        }
        writeln!(
            f,
            "sun angle (lit)     mean {} max {}",
            opt(self.sun_angle_mean_deg, "deg"),
            opt(self.sun_angle_max_deg, "deg")
        )?;
        writeln!(
            f,
            "max axis rate (SP)  {}",
            opt(self.sun_pointing_max_axis_rate_deg_s, "deg/s")
        )?;
        writeln!(
            f,
            "knowledge error     {}",
            opt(self.knowledge_error_rms_deg, "deg RMS")
        )?;
        writeln!(f, "rod energy          {:.3} J", self.rod_energy_j)?;
        let declared: Vec<String> = ["x", "y", "z"]
            .iter()
            .zip(self.rods_declared_failed_s)
            .filter_map(|(a, t)| t.map(|t| format!("{a}@{t:.1}s")))
            .collect();
        if !declared.is_empty() {
            writeln!(f, "rods failed (FSW)   {}", declared.join(", "))?;
        }
        if let Some((t, why)) = &self.mag_declared_failed {
            writeln!(f, "magnetometer failed {why}@{t:.1}s (FSW)")?;
        }
        if let Some((t, why)) = &self.gyro_declared_failed {
            writeln!(f, "gyro failed         {why}@{t:.1}s (FSW)")?;
        }
        writeln!(
            f,
            "angle of attack     max {:.2} deg over the second half",
            self.attack_angle_max_late_deg
        )?;
        writeln!(
            f,
            "reorientation Φ     {}",
            opt(self.reorientation_error_deg, "deg")
        )?;
        if let Some(c) = &self.target {
            writeln!(
                f,
                "on the target       {} cycles: instructions median {} max {}; stack mark median {} max {} B; {:.2} simulated s per wall s",
                c.cycles,
                c.instructions_median,
                c.instructions_max,
                c.stack_hwm_median_bytes,
                c.stack_hwm_max_bytes,
                self.speed
            )?;
        }
        write!(
            f,
            "speed               {:.0} simulated s per wall s ({:.2} s wall), {} per CPU s, {} log messages",
            self.speed,
            self.wall_s,
            self.speed_cpu.map_or("—".to_owned(), |v| format!("{v:.0}")),
            self.log_messages,
        )?;
        if self.flight_software.as_deref() != Some("none") {
            write!(f, "; flight cycle {:.2} µs", self.flight_cycle_us)?;
        }
        Ok(())
    }
}

/// The summary's (and the log's) name of a mode.
pub fn mode_name(m: Mode) -> &'static str {
    match m {
        Mode::Safe => "safe",
        Mode::Detumble => "detumble",
        Mode::SunAcquisition => "sun_acquisition",
        Mode::SunPointing => "sun_pointing",
        Mode::TargetTracking => "target_tracking",
    }
}

/// One tick's figures at the tick start, for the accumulator.
#[derive(Debug, Clone, Copy)]
pub struct Tick {
    /// Time since the start, s.
    pub t_s: f64,
    /// True attitude.
    pub q_ib: UnitQuaternion<f64>,
    /// True body rate, rad/s.
    pub omega_ib_b: Vector3<f64>,
    /// True position, m, and velocity, m/s, inertial.
    pub r_i_m: Vector3<f64>,
    /// True velocity, m/s, inertial.
    pub v_i_m_s: Vector3<f64>,
    /// Sunlit fraction.
    pub sunlit: f64,
    /// Angle between the pointing axis and the Sun, deg (needed in Sun pointing only).
    pub sun_angle_deg: f64,
    /// The flight cycle's mode.
    pub mode: Mode,
    /// Rods the flight cycle treated as failed.
    pub rods_failed: [bool; 3],
    /// The flight cycle's magnetometer verdict.
    pub mag_fault: MagFault,
    /// The flight cycle's gyro verdict.
    pub gyro_fault: GyroFault,
    /// Attitude knowledge error (estimate against truth) when the estimate is valid, rad.
    pub knowledge_error_rad: Option<f64>,
}

/// What the run knows only at its end.
#[derive(Debug, Clone)]
pub struct RunEnd {
    /// Scenario name.
    pub scenario: String,
    /// Flight scalar.
    pub scalar: String,
    /// Simulated time actually run, s.
    pub simulated_s: f64,
    /// The run stopped before its duration.
    pub stopped_early: bool,
    /// Initial true body rate, rad/s.
    pub initial_omega_ib_b: Vector3<f64>,
    /// Final true body rate, rad/s.
    pub final_omega_ib_b: Vector3<f64>,
    /// Seed A eq. (12) Φ to the target at the end, rad (reorientation scenarios).
    pub reorientation_error_rad: Option<f64>,
    /// Messages in the MCAP.
    pub log_messages: u64,
    /// Wall-clock time of the run, s.
    pub wall_s: f64,
    /// CPU time of the run's thread, s.
    pub cpu_s: Option<f64>,
    /// [`Summary::flight_software`].
    pub flight_software: Option<String>,
}

/// The running statistics of a run.
#[derive(Debug, Clone)]
pub struct SummaryAccumulator {
    orbit_period_s: f64,
    late_from_s: f64,
    below_since: Option<f64>,
    detumbled_at: Option<f64>,
    timeline: Vec<(f64, String)>,
    last_mode: Option<Mode>,
    first_sun_pointing: Option<f64>,
    sun_angle_sum: f64,
    sun_angle_n: u64,
    sun_angle_max: f64,
    sun_pointing_axis_max: Option<f64>,
    knowledge_sq_sum: f64,
    knowledge_n: u64,
    rod_energy_j: f64,
    rods_declared_failed_s: [Option<f64>; 3],
    mag_declared_failed: Option<(f64, String)>,
    gyro_declared_failed: Option<(f64, String)>,
    attack_cos_min_late: f64,
    flight_cycle_s: Vec<f64>,
    target_instructions: Vec<u32>,
    target_stack_bytes: Vec<u32>,
}

/// The median of `v` (the upper middle of an even count, as [`crate::pil::compare::median_max`];
/// sorts `v`), `None` when empty.
fn median_u32(v: &mut [u32]) -> Option<u32> {
    v.sort_unstable();
    v.get(v.len() / 2).copied()
}

impl SummaryAccumulator {
    /// Statistics of a run over an orbit of `orbit_period_s` planned for `duration_s` (the angle of
    /// attack is taken over its second half), with room for `flight_samples` timed cycles.
    pub fn new(orbit_period_s: f64, duration_s: f64, flight_samples: usize) -> Self {
        Self {
            orbit_period_s,
            late_from_s: 0.5 * duration_s,
            below_since: None,
            detumbled_at: None,
            timeline: Vec::new(),
            last_mode: None,
            first_sun_pointing: None,
            sun_angle_sum: 0.0,
            sun_angle_n: 0,
            sun_angle_max: 0.0,
            sun_pointing_axis_max: None,
            knowledge_sq_sum: 0.0,
            knowledge_n: 0,
            rod_energy_j: 0.0,
            rods_declared_failed_s: [None; 3],
            mag_declared_failed: None,
            gyro_declared_failed: None,
            attack_cos_min_late: 1.0,
            flight_cycle_s: Vec::with_capacity(flight_samples),
            target_instructions: Vec::new(),
            target_stack_bytes: Vec::new(),
        }
    }

    /// Adds one cycle's cost on the target processor.
    pub fn target_cost(&mut self, c: &crate::fsw::TargetCost) {
        self.target_instructions.push(c.instructions);
        self.target_stack_bytes.push(c.stack_hwm_bytes);
    }

    /// Adds a tick (ticks in time order).
    pub fn tick(&mut self, k: &Tick) {
        let t = k.t_s;
        if k.omega_ib_b.norm() < 1f64.to_radians() {
            let since = *self.below_since.get_or_insert(t);
            if t - since >= DETUMBLED_HOLD_S && self.detumbled_at.is_none() {
                self.detumbled_at = Some(since);
            }
        } else {
            self.below_since = None;
        }
        for (d, failed) in self.rods_declared_failed_s.iter_mut().zip(k.rods_failed) {
            if failed && d.is_none() {
                *d = Some(t);
            }
        }
        if k.mag_fault != MagFault::None && self.mag_declared_failed.is_none() {
            let why = if k.mag_fault == MagFault::Frozen {
                "frozen"
            } else {
                "magnitude"
            };
            self.mag_declared_failed = Some((t, why.to_owned()));
        }
        if k.gyro_fault != GyroFault::None && self.gyro_declared_failed.is_none() {
            let why = match k.gyro_fault {
                GyroFault::Frozen => "frozen",
                GyroFault::Silent => "silent",
                _ => "inconsistent",
            };
            self.gyro_declared_failed = Some((t, why.to_owned()));
        }
        if self.last_mode != Some(k.mode) {
            self.timeline.push((t, mode_name(k.mode).to_owned()));
            self.last_mode = Some(k.mode);
        }
        if t >= self.late_from_s {
            // Spatial angle of attack α_n (seed A): body x against the flow (velocity relative to the
            // co-rotating atmosphere); the largest angle is the smallest cosine.
            let v_rel_i =
                k.v_i_m_s - Vector3::new(0.0, 0.0, dynamics::EARTH_RATE_RAD_S).cross(&k.r_i_m);
            self.attack_cos_min_late = self
                .attack_cos_min_late
                .min((k.q_ib * Vector3::x()).dot(&v_rel_i.normalize()));
        }
        if k.mode == Mode::SunPointing {
            let t_sp = *self.first_sun_pointing.get_or_insert(t);
            if k.sunlit > 0.99 {
                self.sun_angle_sum += k.sun_angle_deg;
                self.sun_angle_n += 1;
                self.sun_angle_max = self.sun_angle_max.max(k.sun_angle_deg);
            }
            if t - t_sp > self.orbit_period_s {
                let m = k.omega_ib_b.abs().max().to_degrees();
                self.sun_pointing_axis_max =
                    Some(self.sun_pointing_axis_max.map_or(m, |p: f64| p.max(m)));
            }
        }
        if let Some(e) = k.knowledge_error_rad {
            self.knowledge_sq_sum += e * e;
            self.knowledge_n += 1;
        }
    }

    /// Adds the ohmic energy of rod currents `current_a` through `resistance_ohm` over `duration_s`.
    pub fn rod_segment(&mut self, current_a: &Vector3<f64>, resistance_ohm: f64, duration_s: f64) {
        self.rod_energy_j += current_a.norm_squared() * resistance_ohm * duration_s;
    }

    /// Adds the host time of one timed flight cycle, s.
    pub fn flight_cycle(&mut self, wall_s: f64) {
        self.flight_cycle_s.push(wall_s);
    }

    /// The last mode seen.
    pub fn last_mode(&self) -> Option<Mode> {
        self.last_mode
    }

    /// The summary.
    pub fn finish(mut self, end: RunEnd) -> Summary {
        let period = self.orbit_period_s;
        let t = end.simulated_s;
        let wall = end.wall_s;
        let cpu = end.cpu_s;
        let n = self.sun_angle_n;
        let none = end.flight_software.as_deref() == Some("none");
        let has_modes = end.flight_software.is_none();
        let target = match (
            median_u32(&mut self.target_instructions),
            median_u32(&mut self.target_stack_bytes),
        ) {
            (Some(i_med), Some(s_med)) => Some(TargetSummary {
                cycles: self.target_instructions.len() as u64,
                instructions_median: i_med,
                instructions_max: self.target_instructions.last().copied().unwrap_or(0),
                stack_hwm_median_bytes: s_med,
                stack_hwm_max_bytes: self.target_stack_bytes.last().copied().unwrap_or(0),
            }),
            _ => None,
        };
        Summary {
            scenario: end.scenario,
            scalar: end.scalar,
            simulated_s: t,
            stopped_early: end.stopped_early,
            initial_rate_deg_s: end.initial_omega_ib_b.norm().to_degrees(),
            final_rate_deg_s: end.final_omega_ib_b.norm().to_degrees(),
            time_to_1deg_s: self.detumbled_at,
            orbits_to_1deg: self.detumbled_at.map(|t| t / period),
            orbit_period_s: period,
            final_mode: match self.last_mode {
                Some(m) if has_modes => mode_name(m),
                _ => "none",
            }
            .to_owned(),
            mode_timeline: if has_modes { self.timeline } else { Vec::new() },
            sun_angle_mean_deg: (n > 0).then(|| self.sun_angle_sum / n as f64),
            sun_angle_max_deg: (n > 0).then_some(self.sun_angle_max),
            sun_pointing_max_axis_rate_deg_s: self.sun_pointing_axis_max,
            knowledge_error_rms_deg: (self.knowledge_n > 0).then(|| {
                (self.knowledge_sq_sum / self.knowledge_n as f64)
                    .sqrt()
                    .to_degrees()
            }),
            rod_energy_j: self.rod_energy_j,
            rods_declared_failed_s: self.rods_declared_failed_s,
            mag_declared_failed: self.mag_declared_failed,
            gyro_declared_failed: self.gyro_declared_failed,
            attack_angle_max_late_deg: self
                .attack_cos_min_late
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees(),
            reorientation_error_deg: end.reorientation_error_rad.map(f64::to_degrees),
            log_messages: end.log_messages,
            wall_s: wall,
            speed: if wall > 0.0 { t / wall } else { 0.0 },
            cpu_s: cpu,
            speed_cpu: cpu.filter(|c| *c > 0.0).map(|c| t / c),
            flight_cycle_us: if none {
                0.0
            } else {
                self.flight_cycle_s.sort_by(f64::total_cmp);
                let keep = &self.flight_cycle_s[..(self.flight_cycle_s.len() * 99).div_ceil(100)];
                if keep.is_empty() {
                    0.0
                } else {
                    1e6 * keep.iter().sum::<f64>() / keep.len() as f64
                }
            },
            flight_software: end.flight_software,
            target,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PERIOD_S: f64 = 5400.0;
    const DURATION_S: f64 = 1000.0;

    /// A tick at `t_s` with body rate `rate_deg_s` about z in `mode`, lit, body x along the flow.
    fn tick(t_s: f64, rate_deg_s: f64, mode: Mode) -> Tick {
        Tick {
            t_s,
            q_ib: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 90f64.to_radians()),
            omega_ib_b: Vector3::new(0.0, 0.0, rate_deg_s.to_radians()),
            r_i_m: Vector3::new(7.0e6, 0.0, 0.0),
            v_i_m_s: Vector3::new(0.0, 7.5e3, 0.0),
            sunlit: 1.0,
            sun_angle_deg: f64::NAN,
            mode,
            rods_failed: [false; 3],
            mag_fault: MagFault::None,
            gyro_fault: GyroFault::None,
            knowledge_error_rad: None,
        }
    }

    fn end(simulated_s: f64) -> RunEnd {
        RunEnd {
            scenario: "test".into(),
            scalar: "f32".into(),
            simulated_s,
            stopped_early: false,
            initial_omega_ib_b: Vector3::new(0.0, 0.0, 2f64.to_radians()),
            final_omega_ib_b: Vector3::new(0.0, 0.0, 0.5f64.to_radians()),
            reorientation_error_rad: None,
            log_messages: 0,
            wall_s: 2.0,
            flight_software: None,
            cpu_s: Some(4.0),
        }
    }

    #[test]
    fn detumbled_needs_the_hold_and_restarts_after_a_rise() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        // Below 1 deg/s for 30 s (shorter than the hold), then above, then below for good from 100 s.
        for t in 0..400 {
            let t = f64::from(t);
            let rate = match t {
                t if t < 10.0 => 2.0,
                t if t < 40.0 => 0.5,
                t if t < 100.0 => 1.5,
                _ => 0.5,
            };
            acc.tick(&tick(t, rate, Mode::Detumble));
        }
        let s = acc.finish(end(400.0));
        // The first instant of the stretch that lasted the hold, exactly (1 s ticks).
        assert_eq!(s.time_to_1deg_s, Some(100.0));
        assert_eq!(s.orbits_to_1deg, Some(100.0 / PERIOD_S));
        assert!((s.initial_rate_deg_s - 2.0).abs() < 1e-12);
        assert!((s.final_rate_deg_s - 0.5).abs() < 1e-12);
    }

    #[test]
    fn never_detumbled_without_a_full_hold() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        for t in 0..(DETUMBLED_HOLD_S as u32) {
            acc.tick(&tick(f64::from(t), 0.5, Mode::Detumble));
        }
        // 0 .. 59 s below: 59 s held, one short of the hold.
        assert_eq!(acc.finish(end(60.0)).time_to_1deg_s, None);
    }

    #[test]
    fn sun_pointing_statistics_only_lit_and_rates_after_an_orbit() {
        let mut acc = SummaryAccumulator::new(100.0, DURATION_S, 0);
        acc.tick(&tick(0.0, 5.0, Mode::Detumble));
        for (t, angle, lit, rate) in [
            (10.0, 10.0, 1.0, 3.0),
            (20.0, 20.0, 1.0, 3.0),
            // In eclipse: not in the Sun-angle statistics.
            (30.0, 90.0, 0.0, 3.0),
            // More than one orbit (100 s) after the first entry at 10 s: axis rates count.
            (111.0, 15.0, 1.0, 0.2),
            (112.0, 15.0, 1.0, 0.1),
        ] {
            acc.tick(&Tick {
                sun_angle_deg: angle,
                sunlit: lit,
                ..tick(t, rate, Mode::SunPointing)
            });
        }
        let s = acc.finish(end(200.0));
        assert!((s.sun_angle_mean_deg.unwrap() - 15.0).abs() < 1e-12);
        assert_eq!(s.sun_angle_max_deg, Some(20.0));
        assert!((s.sun_pointing_max_axis_rate_deg_s.unwrap() - 0.2).abs() < 1e-12);
        assert_eq!(
            s.mode_timeline,
            vec![
                (0.0, "detumble".to_owned()),
                (10.0, "sun_pointing".to_owned())
            ]
        );
        assert_eq!(s.final_mode, "sun_pointing");
    }

    #[test]
    fn no_sun_pointing_no_sun_figures() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        acc.tick(&tick(0.0, 5.0, Mode::Detumble));
        let s = acc.finish(end(1.0));
        assert_eq!(s.sun_angle_mean_deg, None);
        assert_eq!(s.sun_angle_max_deg, None);
        assert_eq!(s.sun_pointing_max_axis_rate_deg_s, None);
        assert_eq!(s.knowledge_error_rms_deg, None);
    }

    #[test]
    fn verdicts_latch_at_their_first_tick() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        acc.tick(&tick(0.0, 5.0, Mode::Detumble));
        acc.tick(&Tick {
            rods_failed: [false, true, false],
            mag_fault: MagFault::Frozen,
            ..tick(1.0, 5.0, Mode::Safe)
        });
        acc.tick(&Tick {
            rods_failed: [true, true, false],
            mag_fault: MagFault::Magnitude,
            gyro_fault: GyroFault::Silent,
            ..tick(2.0, 5.0, Mode::Safe)
        });
        let s = acc.finish(end(3.0));
        assert_eq!(s.rods_declared_failed_s, [Some(2.0), Some(1.0), None]);
        assert_eq!(s.mag_declared_failed, Some((1.0, "frozen".to_owned())));
        assert_eq!(s.gyro_declared_failed, Some((2.0, "silent".to_owned())));
        assert_eq!(s.final_mode, "safe");
    }

    #[test]
    fn knowledge_error_is_an_rms() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        for (t, e_deg) in [(0.0, Some(3.0)), (1.0, None), (2.0, Some(4.0))] {
            acc.tick(&Tick {
                knowledge_error_rad: e_deg.map(f64::to_radians),
                ..tick(t, 0.1, Mode::SunPointing)
            });
        }
        // sqrt((9 + 16) / 2); invalid estimates left out.
        let rms = acc.finish(end(3.0)).knowledge_error_rms_deg.unwrap();
        assert!((rms - 12.5f64.sqrt()).abs() < 1e-12, "{rms}");
    }

    #[test]
    fn angle_of_attack_over_the_second_half_only() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        // Early: body x across the flow (90 deg), ignored.
        acc.tick(&Tick {
            q_ib: UnitQuaternion::identity(),
            ..tick(0.0, 0.1, Mode::Detumble)
        });
        acc.tick(&tick(0.5 * DURATION_S, 0.1, Mode::Detumble));
        // Late: body x 30 deg off the flow (the flow is along inertial y at this position, the
        // co-rotating atmosphere only shortens it).
        acc.tick(&Tick {
            q_ib: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 60f64.to_radians()),
            ..tick(0.75 * DURATION_S, 0.1, Mode::Detumble)
        });
        let a = acc.finish(end(DURATION_S)).attack_angle_max_late_deg;
        assert!((a - 30.0).abs() < 1e-9, "{a}");
    }

    #[test]
    fn rod_energy_is_i2_r_t() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        acc.rod_segment(&Vector3::new(0.1, 0.1, 0.1), 10.0, 2.0);
        acc.rod_segment(&Vector3::new(0.0, 0.0, 0.2), 10.0, 0.5);
        // 0.03 A² · 10 Ω · 2 s + 0.04 A² · 10 Ω · 0.5 s.
        let e = acc.finish(end(1.0)).rod_energy_j;
        assert!((e - 0.8).abs() < 1e-12, "{e}");
    }

    #[test]
    fn flight_cycle_time_drops_the_slowest_percent() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 100);
        for _ in 0..99 {
            acc.flight_cycle(2e-6);
        }
        // One preempted cycle in a hundred: left out.
        acc.flight_cycle(0.5);
        let s = acc.finish(end(10.0));
        assert!(
            (s.flight_cycle_us - 2.0).abs() < 1e-9,
            "{}",
            s.flight_cycle_us
        );
        assert_eq!(s.speed, 5.0);
        assert_eq!(s.speed_cpu, Some(2.5));
    }

    #[test]
    fn no_flight_cycle_timed_gives_zero() {
        let acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        assert_eq!(acc.finish(end(0.0)).flight_cycle_us, 0.0);
    }

    #[test]
    fn target_cost_median_and_max_over_the_cycles() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 0);
        for (i, st) in [(300, 40), (100, 48), (200, 44), (900, 40)] {
            acc.target_cost(&crate::fsw::TargetCost {
                instructions: i,
                stack_hwm_bytes: st,
            });
        }
        acc.tick(&tick(0.0, 2.0, Mode::Detumble));
        let s = acc.finish(end(1.0));
        // Sorted 100 200 300 900: the upper middle is 300; stack 40 40 44 48: 44.
        assert_eq!(
            s.target,
            Some(TargetSummary {
                cycles: 4,
                instructions_median: 300,
                instructions_max: 900,
                stack_hwm_median_bytes: 44,
                stack_hwm_max_bytes: 48,
            })
        );
        assert!(s.to_string().contains("instructions median 300 max 900"));
    }

    #[test]
    fn no_flight_software_shows_no_modes_and_no_cycle_time() {
        let mut acc = SummaryAccumulator::new(PERIOD_S, DURATION_S, 1);
        acc.tick(&tick(0.0, 2.0, Mode::Detumble));
        acc.flight_cycle(2e-6);
        let s = acc.finish(RunEnd {
            flight_software: Some("none".into()),
            ..end(1.0)
        });
        let text = s.to_string();
        assert!(text.contains("(no flight software)"), "{text}");
        assert!(!text.contains("modes "), "{text}");
        assert!(!text.contains("flight cycle"), "{text}");
        assert!(s.mode_timeline.is_empty());
        assert_eq!(s.final_mode, "none");
        assert_eq!(s.target, None);
        let json = serde_json::to_value(&s).unwrap();
        assert_eq!(json["flight_software"], "none");
        assert!(json.get("target").is_none());
    }
}
