//! The campaign table: one row per run with every input draw and every outcome, and its CSV form
//! (README "Monte Carlo"; docs/monte-carlo.md lists the columns).
//!
//! A row holds only what the run's (campaign seed, run index) determines: no wall or CPU time, so the
//! same campaign gives the same rows on any machine, worker or thread count. Numbers are written in the
//! shortest form that reads back to the same `f64` (Rust's `Display`), so a row read from the CSV equals
//! the row that was written; an empty cell is a value that does not exist (a run that never reached
//! 1°/s, a sensor that never failed).

use super::draws::Drawn;
use crate::summary::Summary;

/// What a column holds, for readers that type the table (Python's `pandas`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A whole number, never empty.
    Int,
    /// A real number; empty when it does not exist.
    Float,
    /// Text (no comma, no newline); empty when none.
    Str,
}

impl Kind {
    /// Its name: `"int"`, `"float"`, `"str"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Int => "int",
            Self::Float => "float",
            Self::Str => "str",
        }
    }
}

/// The modes in the order of the `time_<mode>_s` columns.
pub const MODES: [&str; 5] = [
    "safe",
    "detumble",
    "sun_acquisition",
    "sun_pointing",
    "target_tracking",
];

/// The columns, in order, with what each holds.
pub const COLUMNS: &[(&str, Kind)] = &[
    ("run", Kind::Int),
    ("seed", Kind::Int),
    // Draws.
    ("omega0_x_deg_s", Kind::Float),
    ("omega0_y_deg_s", Kind::Float),
    ("omega0_z_deg_s", Kind::Float),
    ("q0_ib_w", Kind::Float),
    ("q0_ib_x", Kind::Float),
    ("q0_ib_y", Kind::Float),
    ("q0_ib_z", Kind::Float),
    ("inertia_scale_x", Kind::Float),
    ("inertia_scale_y", Kind::Float),
    ("inertia_scale_z", Kind::Float),
    ("failed_rods", Kind::Str),
    ("rod_failure_time_s", Kind::Float),
    ("mag_failure", Kind::Str),
    ("mag_failure_time_s", Kind::Float),
    ("gyro_failure", Kind::Str),
    ("gyro_failure_time_s", Kind::Float),
    // Outcomes.
    ("duration_s", Kind::Float),
    ("simulated_s", Kind::Float),
    ("initial_rate_deg_s", Kind::Float),
    ("final_rate_deg_s", Kind::Float),
    ("time_to_1deg_s", Kind::Float),
    ("orbits_to_1deg", Kind::Float),
    ("final_mode", Kind::Str),
    ("time_safe_s", Kind::Float),
    ("time_detumble_s", Kind::Float),
    ("time_sun_acquisition_s", Kind::Float),
    ("time_sun_pointing_s", Kind::Float),
    ("time_target_tracking_s", Kind::Float),
    ("mode_timeline", Kind::Str),
    ("sun_angle_mean_deg", Kind::Float),
    ("sun_angle_max_deg", Kind::Float),
    ("sun_pointing_max_axis_rate_deg_s", Kind::Float),
    ("knowledge_error_rms_deg", Kind::Float),
    ("rod_energy_j", Kind::Float),
    ("rod_x_declared_s", Kind::Float),
    ("rod_y_declared_s", Kind::Float),
    ("rod_z_declared_s", Kind::Float),
    ("mag_declared_s", Kind::Float),
    ("mag_declared_why", Kind::Str),
    ("gyro_declared_s", Kind::Float),
    ("gyro_declared_why", Kind::Str),
    // The campaign's identity ([`super::draws::fingerprint`]).
    ("scenario_fp", Kind::Str),
];

/// The CSV header line: the column names of [`COLUMNS`] joined by commas.
pub const CSV_HEADER: &str = "run,seed,omega0_x_deg_s,omega0_y_deg_s,omega0_z_deg_s,q0_ib_w,q0_ib_x,q0_ib_y,q0_ib_z,inertia_scale_x,inertia_scale_y,inertia_scale_z,failed_rods,rod_failure_time_s,mag_failure,mag_failure_time_s,gyro_failure,gyro_failure_time_s,duration_s,simulated_s,initial_rate_deg_s,final_rate_deg_s,time_to_1deg_s,orbits_to_1deg,final_mode,time_safe_s,time_detumble_s,time_sun_acquisition_s,time_sun_pointing_s,time_target_tracking_s,mode_timeline,sun_angle_mean_deg,sun_angle_max_deg,sun_pointing_max_axis_rate_deg_s,knowledge_error_rms_deg,rod_energy_j,rod_x_declared_s,rod_y_declared_s,rod_z_declared_s,mag_declared_s,mag_declared_why,gyro_declared_s,gyro_declared_why,scenario_fp";

/// One run of a campaign: what it drew and what came of it.
#[derive(Debug, Clone, PartialEq)]
pub struct McRow {
    /// Run index in the campaign.
    pub run: usize,
    /// Its seed (the campaign's base seed + `run`, wrapping).
    pub seed: u64,
    /// What it drew.
    pub drawn: Drawn,
    /// Planned duration, s.
    pub duration_s: f64,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Initial |ω|, deg/s.
    pub initial_rate_deg_s: f64,
    /// Final |ω|, deg/s.
    pub final_rate_deg_s: f64,
    /// Time |ω| fell below 1°/s to stay there (see [`crate::summary::DETUMBLED_HOLD_S`]), s.
    pub time_to_1deg_s: Option<f64>,
    /// The same in orbits.
    pub orbits_to_1deg: Option<f64>,
    /// Final mode.
    pub final_mode: String,
    /// Time spent in each mode of [`MODES`], s.
    pub time_in_mode_s: [f64; 5],
    /// Mode transitions, `mode@t_s` joined by `;`.
    pub mode_timeline: String,
    /// Sun angle in sunlight in Sun pointing: mean, deg.
    pub sun_angle_mean_deg: Option<f64>,
    /// The same: max, deg.
    pub sun_angle_max_deg: Option<f64>,
    /// Largest axis rate in Sun pointing, deg/s.
    pub sun_pointing_max_axis_rate_deg_s: Option<f64>,
    /// Attitude knowledge error RMS, deg.
    pub knowledge_error_rms_deg: Option<f64>,
    /// Ohmic energy in the rods, J.
    pub rod_energy_j: f64,
    /// When FDIR declared each rod (x, y, z) failed, s.
    pub rods_declared_s: [Option<f64>; 3],
    /// When FDIR declared the magnetometer failed, s, and why.
    pub mag_declared: (Option<f64>, String),
    /// The same for the gyro.
    pub gyro_declared: (Option<f64>, String),
    /// The fingerprint of the campaign's nominal scenario ([`super::draws::fingerprint`]).
    pub scenario_fp: String,
}

impl McRow {
    /// The row of run `run` (seed `seed`) of the campaign whose nominal scenario has the fingerprint
    /// `scenario_fp`, that drew `drawn` and ended with `s`.
    pub fn new(
        run: usize,
        seed: u64,
        drawn: Drawn,
        duration_s: f64,
        s: &Summary,
        scenario_fp: String,
    ) -> Self {
        let mut time_in_mode_s = [0.0; 5];
        for (i, (t, mode)) in s.mode_timeline.iter().enumerate() {
            let end = s.mode_timeline.get(i + 1).map_or(s.simulated_s, |x| x.0);
            if let Some(m) = MODES.iter().position(|m| m == mode) {
                time_in_mode_s[m] += (end - t).max(0.0);
            }
        }
        let mode_timeline = s
            .mode_timeline
            .iter()
            .map(|(t, m)| format!("{m}@{t}"))
            .collect::<Vec<_>>()
            .join(";");
        let declared = |d: &Option<(f64, String)>| {
            d.as_ref()
                .map_or((None, String::new()), |(t, w)| (Some(*t), w.clone()))
        };
        Self {
            run,
            seed,
            drawn,
            duration_s,
            simulated_s: s.simulated_s,
            initial_rate_deg_s: s.initial_rate_deg_s,
            final_rate_deg_s: s.final_rate_deg_s,
            time_to_1deg_s: s.time_to_1deg_s,
            orbits_to_1deg: s.orbits_to_1deg,
            final_mode: s.final_mode.clone(),
            time_in_mode_s,
            mode_timeline,
            sun_angle_mean_deg: s.sun_angle_mean_deg,
            sun_angle_max_deg: s.sun_angle_max_deg,
            sun_pointing_max_axis_rate_deg_s: s.sun_pointing_max_axis_rate_deg_s,
            knowledge_error_rms_deg: s.knowledge_error_rms_deg,
            rod_energy_j: s.rod_energy_j,
            rods_declared_s: s.rods_declared_failed_s,
            mag_declared: declared(&s.mag_declared_failed),
            gyro_declared: declared(&s.gyro_declared_failed),
            scenario_fp,
        }
    }

    /// The row's cells in [`COLUMNS`] order.
    pub fn cells(&self) -> Vec<String> {
        let f = |x: f64| x.to_string();
        let o = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
        let d = &self.drawn;
        let q = d.q_ib.map_or([None; 4], |q| q.map(Some));
        let mut c = vec![self.run.to_string(), self.seed.to_string()];
        c.extend(d.omega_ib_b_deg_s.map(f));
        c.extend(q.map(o));
        c.extend(d.inertia_scale.map(f));
        c.push(d.failed_rods.clone());
        c.push(o(d.rod_failure_time_s));
        c.push(d.mag_failure.0.clone());
        c.push(o(d.mag_failure.1));
        c.push(d.gyro_failure.0.clone());
        c.push(o(d.gyro_failure.1));
        c.extend([
            f(self.duration_s),
            f(self.simulated_s),
            f(self.initial_rate_deg_s),
            f(self.final_rate_deg_s),
            o(self.time_to_1deg_s),
            o(self.orbits_to_1deg),
            self.final_mode.clone(),
        ]);
        c.extend(self.time_in_mode_s.map(f));
        c.push(self.mode_timeline.clone());
        c.extend(
            [
                self.sun_angle_mean_deg,
                self.sun_angle_max_deg,
                self.sun_pointing_max_axis_rate_deg_s,
                self.knowledge_error_rms_deg,
            ]
            .map(o),
        );
        c.push(f(self.rod_energy_j));
        c.extend(self.rods_declared_s.map(o));
        c.push(o(self.mag_declared.0));
        c.push(self.mag_declared.1.clone());
        c.push(o(self.gyro_declared.0));
        c.push(self.gyro_declared.1.clone());
        c.push(self.scenario_fp.clone());
        c
    }

    /// The CSV line (no newline).
    pub fn csv_line(&self) -> String {
        self.cells().join(",")
    }

    /// Reads a line written by [`McRow::csv_line`]; the error names the column that does not parse.
    pub fn parse(line: &str) -> Result<Self, String> {
        let c: Vec<&str> = line.split(',').collect();
        if c.len() != COLUMNS.len() {
            return Err(format!("{} cells, expected {}", c.len(), COLUMNS.len()));
        }
        let name = |i: usize| COLUMNS.get(i).map_or("?", |x| x.0);
        let bad = |i: usize| format!("column {}: {:?} is not a number", name(i), c[i]);
        let num = |i: usize| -> Result<Option<f64>, String> {
            if c[i].is_empty() {
                Ok(None)
            } else {
                c[i].parse().map(Some).map_err(|_| bad(i))
            }
        };
        let req = |i: usize| -> Result<f64, String> {
            num(i)?.ok_or_else(|| format!("column {}: empty", name(i)))
        };
        let int = |i: usize| -> Result<u64, String> { c[i].parse().map_err(|_| bad(i)) };
        let text = |i: usize| c[i].to_owned();
        let q_ib = match (num(5)?, num(6)?, num(7)?, num(8)?) {
            (Some(w), Some(x), Some(y), Some(z)) => Some([w, x, y, z]),
            _ => None,
        };
        let drawn = Drawn {
            omega_ib_b_deg_s: [req(2)?, req(3)?, req(4)?],
            q_ib,
            inertia_scale: [req(9)?, req(10)?, req(11)?],
            failed_rods: text(12),
            rod_failure_time_s: num(13)?,
            mag_failure: (text(14), num(15)?),
            gyro_failure: (text(16), num(17)?),
        };
        Ok(Self {
            run: usize::try_from(int(0)?).map_err(|_| bad(0))?,
            seed: int(1)?,
            drawn,
            duration_s: req(18)?,
            simulated_s: req(19)?,
            initial_rate_deg_s: req(20)?,
            final_rate_deg_s: req(21)?,
            time_to_1deg_s: num(22)?,
            orbits_to_1deg: num(23)?,
            final_mode: text(24),
            time_in_mode_s: [req(25)?, req(26)?, req(27)?, req(28)?, req(29)?],
            mode_timeline: text(30),
            sun_angle_mean_deg: num(31)?,
            sun_angle_max_deg: num(32)?,
            sun_pointing_max_axis_rate_deg_s: num(33)?,
            knowledge_error_rms_deg: num(34)?,
            rod_energy_j: req(35)?,
            rods_declared_s: [num(36)?, num(37)?, num(38)?],
            mag_declared: (num(39)?, text(40)),
            gyro_declared: (num(41)?, text(42)),
            scenario_fp: text(43),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> McRow {
        McRow {
            run: 7,
            seed: 15,
            drawn: Drawn {
                omega_ib_b_deg_s: [0.1, -1e-7, 12.345678901234567],
                q_ib: Some([0.5, -0.5, 0.5, 0.5]),
                inertia_scale: [1.0, 0.93, 1.0000000000000002],
                failed_rods: "xz".into(),
                rod_failure_time_s: Some(1234.5),
                mag_failure: ("frozen".into(), Some(99.25)),
                gyro_failure: (String::new(), None),
            },
            duration_s: 5400.0,
            simulated_s: 5400.0,
            initial_rate_deg_s: 12.3,
            final_rate_deg_s: 0.3,
            time_to_1deg_s: None,
            orbits_to_1deg: None,
            final_mode: "safe".into(),
            time_in_mode_s: [100.0, 5300.0, 0.0, 0.0, 0.0],
            mode_timeline: "detumble@0;safe@5300".into(),
            sun_angle_mean_deg: None,
            sun_angle_max_deg: Some(170.0),
            sun_pointing_max_axis_rate_deg_s: None,
            knowledge_error_rms_deg: Some(2.5),
            rod_energy_j: 0.125,
            rods_declared_s: [Some(1300.0), None, Some(1301.5)],
            mag_declared: (Some(160.0), "frozen".into()),
            gyro_declared: (None, String::new()),
            scenario_fp: "0123456789abcdef".into(),
        }
    }

    #[test]
    fn a_row_reads_back_equal_to_itself_bit_for_bit() {
        let r = sample();
        let line = r.csv_line();
        assert_eq!(line.split(',').count(), COLUMNS.len());
        assert_eq!(McRow::parse(&line), Ok(r));
    }

    #[test]
    fn a_malformed_line_names_its_column() {
        let mut cells = sample().cells();
        cells[20] = "fast".into();
        let e = McRow::parse(&cells.join(",")).unwrap_err();
        assert!(e.contains("initial_rate_deg_s"), "{e}");
        assert!(McRow::parse("1,2").unwrap_err().contains("expected"));
    }

    #[test]
    fn the_header_names_every_cell() {
        let names: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
        assert_eq!(CSV_HEADER, names.join(","));
        assert_eq!(names.len(), sample().cells().len());
        let times: Vec<&str> = COLUMNS
            .iter()
            .filter_map(|(n, _)| n.strip_prefix("time_").and_then(|n| n.strip_suffix("_s")))
            .filter(|n| *n != "to_1deg")
            .collect();
        assert_eq!(times, MODES);
    }
}
