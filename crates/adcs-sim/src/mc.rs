//! Monte Carlo runs over a scenario's declared dispersions, in parallel (rayon), deterministic per seed:
//! run `k` uses seed `base + k` (wrapping) for both its dispersion draws and its sensor noise, so a run
//! can be reproduced alone with `adcs-sim run --seed base+k` on the dispersed scenario.
//!
//! Partial output: the CSV is created (header line) before the first run, so an unwritable path fails
//! at once; runs are dispatched in index order, and each completed run's line is written and flushed
//! as it finishes (the `run` column orders them). When the campaign ends, completed or stopped, the
//! file is rewritten sorted by run index (a temporary file renamed over it, so it is never half
//! written). A stop request (Ctrl-C, `SIGTERM`) dispatches no further run and cuts the running ones
//! short; those are dropped, so the CSV holds exactly the runs that completed.

use crate::run::{RunError, RunOptions, Summary, run};
use crate::scenario::{BodyAxis, InitialAttitude, Scenario, SensorFailure};
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// Largest campaign, runs: the per-run summaries are held for the statistics, and at the fastest
/// (a short scenario, about a second of CPU per run) this is a day of a multi-core machine.
pub const MAX_RUNS: usize = 100_000;

/// The CSV header line.
pub const CSV_HEADER: &str = "run,seed,initial_rate_deg_s,final_rate_deg_s,time_to_1deg_s,final_mode,rod_energy_j,knowledge_error_rms_deg,failed_rods,rod_failure_time_s,mag_failure,mag_declared_s,gyro_failure,gyro_declared_s";

/// Errors of a Monte Carlo campaign.
#[derive(Debug, thiserror::Error)]
pub enum McError {
    /// A run failed.
    #[error("run {run}: {source}")]
    Run {
        /// Run index.
        run: usize,
        /// Its error.
        source: RunError,
    },
    /// The number of runs is out of range.
    #[error("runs = {runs} is out of range; allowed 1 to {MAX_RUNS}")]
    Runs {
        /// The number asked for.
        runs: usize,
    },
    /// The CSV could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// Path.
        path: String,
        /// Error.
        source: std::io::Error,
        /// Runs whose lines were written whole before the failure, in completion order; `None` when
        /// the header itself was not written.
        runs_written: Option<usize>,
    },
}

/// Campaign statistics, over the completed runs.
#[derive(Debug, Clone)]
pub struct McStats {
    /// Runs completed (those in the CSV and the statistics).
    pub runs: usize,
    /// Runs asked for.
    pub requested: usize,
    /// A stop request ended the campaign before every run completed.
    pub interrupted: bool,
    /// Runs that reached |ω| < 1°/s.
    pub detumbled: usize,
    /// Median time to 1°/s over the detumbled runs, s.
    pub median_time_to_1deg_s: Option<f64>,
    /// 95th percentile of the same.
    pub p95_time_to_1deg_s: Option<f64>,
    /// Median final rate, deg/s (NaN when no run completed).
    pub median_final_rate_deg_s: f64,
    /// Wall time, s.
    pub wall_s: f64,
    /// Why the CSV was left in completion order, when the sorted rewrite could not be done (every
    /// line still carries its run index).
    pub csv_unsorted: Option<String>,
}

impl std::fmt::Display for McStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let o = |x: Option<f64>| x.map_or("—".into(), |v| format!("{v:.0} s"));
        let rate = if self.median_final_rate_deg_s.is_finite() {
            format!("{:.4} deg/s", self.median_final_rate_deg_s)
        } else {
            "—".into()
        };
        let runs = if self.runs == self.requested {
            self.runs.to_string()
        } else {
            format!("{} of {}", self.runs, self.requested)
        };
        write!(
            f,
            "runs {runs}  below 1 deg/s {}  median time {}  p95 {}  median final rate {rate}  wall {:.1} s",
            self.detumbled,
            o(self.median_time_to_1deg_s),
            o(self.p95_time_to_1deg_s),
            self.wall_s
        )
    }
}

/// The scenario of run `k`: the nominal with its dispersions drawn from seed `seed`.
pub fn dispersed(sc: &Scenario, seed: u64) -> Scenario {
    let mut s = sc.clone();
    s.seed = seed;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_d15b_u64);
    let d = &sc.dispersions;
    for w in s.initial.omega_ib_b_deg_s.iter_mut() {
        let n: f64 = StandardNormal.sample(&mut rng);
        *w += d.initial_rate_sigma_deg_s * n;
    }
    if d.random_attitude {
        let q: [f64; 4] = core::array::from_fn(|_| StandardNormal.sample(&mut rng));
        s.initial.attitude = InitialAttitude::Quaternion;
        s.initial.q_ib_wxyz = q;
    }
    // The truth inertia is dispersed; the flight software keeps the nominal (its knowledge).
    let mut jt = sc.spacecraft.inertia_kgm2;
    for j in jt.iter_mut() {
        let n: f64 = StandardNormal.sample(&mut rng);
        *j *= (1.0 + d.inertia_sigma_rel * n).max(0.5);
    }
    s.spacecraft.truth_inertia_kgm2 = Some(jt);
    let _ = rng.random::<u64>();
    // Drawn last and only when asked for, so that the draws above stay those of a scenario without it.
    if d.rod_failure_probability > 0.0 {
        let mut failed = Vec::new();
        for axis in [BodyAxis::X, BodyAxis::Y, BodyAxis::Z] {
            if rng.random::<f64>() < d.rod_failure_probability {
                failed.push(axis);
            }
        }
        s.actuators.rod_failure_time_s = rng.random::<f64>() * sc.duration_s;
        s.actuators.rod_failure_reported = false;
        s.actuators.failed_rods = failed;
    }
    // After the rods, for the same reason.
    if d.sensor_failure_probability > 0.0 {
        let se = &mut s.sensors;
        for (mode, time) in [
            (&mut se.mag_failure, &mut se.mag_failure_time_s),
            (&mut se.gyro_failure, &mut se.gyro_failure_time_s),
        ] {
            if rng.random::<f64>() < d.sensor_failure_probability {
                *mode = if rng.random::<bool>() {
                    SensorFailure::Dead
                } else {
                    SensorFailure::Frozen
                };
                *time = rng.random::<f64>() * sc.duration_s;
            }
        }
    }
    s
}

/// What a run had drawn: the failed rods (e.g. `"xz"`) and their failure time, the magnetometer's and
/// the gyro's failure (`"dead@1234.5"`, or empty).
struct Drawn {
    rods: String,
    rod_time_s: f64,
    mag: String,
    gyro: String,
}

impl Drawn {
    fn of(s: &Scenario) -> Self {
        let sensor = |mode: SensorFailure, t: f64| {
            if mode == SensorFailure::None {
                String::new()
            } else {
                format!("{mode}@{t:.1}")
            }
        };
        let se = &s.sensors;
        Self {
            rods: s.actuators.failed_rods.iter().map(|a| a.as_str()).collect(),
            rod_time_s: s.actuators.rod_failure_time_s,
            mag: sensor(se.mag_failure, se.mag_failure_time_s),
            gyro: sensor(se.gyro_failure, se.gyro_failure_time_s),
        }
    }
}

fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted.get(i).copied()
}

/// The CSV line of run `k` (seed `seed`).
fn csv_line(k: usize, seed: u64, s: &Summary, drawn: &Drawn) -> String {
    let declared =
        |d: &Option<(f64, String)>| d.as_ref().map_or(String::new(), |(t, _)| format!("{t:.1}"));
    let failed = &drawn.rods;
    format!(
        "{k},{seed},{:.6},{:.6},{},{},{:.6},{},{failed},{},{},{},{},{}",
        s.initial_rate_deg_s,
        s.final_rate_deg_s,
        s.time_to_1deg_s
            .map_or(String::new(), |t| format!("{t:.1}")),
        s.final_mode,
        s.rod_energy_j,
        s.knowledge_error_rms_deg
            .map_or(String::new(), |e| format!("{e:.4}")),
        if failed.is_empty() {
            String::new()
        } else {
            format!("{:.1}", drawn.rod_time_s)
        },
        drawn.mag,
        declared(&s.mag_declared_failed),
        drawn.gyro,
        declared(&s.gyro_declared_failed),
    )
}

/// The CSV being written: completed runs' lines in completion order, each flushed.
struct CsvOut {
    file: std::fs::File,
    lines: Vec<(usize, String)>,
    summaries: Vec<Summary>,
}

/// Creates the CSV (its directory too) with its header line, flushed.
fn create_csv(
    csv: &Path,
    io: &impl Fn(std::io::Error, Option<usize>) -> McError,
) -> Result<CsvOut, McError> {
    let io = |e| io(e, None);
    if let Some(dir) = csv.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let mut file = std::fs::File::create(csv).map_err(io)?;
    file.write_all(format!("{CSV_HEADER}\n").as_bytes())
        .map_err(io)?;
    Ok(CsvOut {
        file,
        lines: Vec::new(),
        summaries: Vec::new(),
    })
}

/// Rewrites the regular file behind `csv` with its lines sorted by run index: written to a temporary
/// file beside it, then renamed over it, so the file is always either the old or the new whole.
/// Anything else (`/dev/stdout`, a pipe) keeps its completion order.
fn rewrite_sorted(csv: &Path, lines: &mut [(usize, String)]) -> std::io::Result<()> {
    let Ok(target) = std::fs::canonicalize(csv) else {
        return Ok(());
    };
    if !std::fs::metadata(&target).is_ok_and(|m| m.is_file()) {
        return Ok(());
    }
    lines.sort_by_key(|(k, _)| *k);
    let mut name = target.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".{}.tmp", std::process::id()));
    let tmp: PathBuf = target.with_file_name(name);
    let res = (|| {
        let mut f = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        writeln!(f, "{CSV_HEADER}")?;
        for (_, line) in lines.iter() {
            writeln!(f, "{line}")?;
        }
        f.into_inner().map_err(|e| e.into_error())?.sync_data()?;
        std::fs::rename(&tmp, &target)
    })();
    if res.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    res
}

/// Runs `runs` dispersed copies of `sc` in parallel and writes one CSV line per run (see the module
/// documentation for the partial-output guarantees).
pub fn monte_carlo(
    sc: &Scenario,
    runs: usize,
    base_seed: u64,
    duration_s: Option<f64>,
    csv: &Path,
) -> Result<McStats, McError> {
    monte_carlo_until(sc, runs, base_seed, duration_s, csv, None)
}

/// [`monte_carlo`] that stops when `stop` is set: no further run is dispatched, the running ones are
/// cut short and dropped, and the statistics and the CSV cover the completed runs
/// ([`McStats::interrupted`] set). A failed run also stops the dispatch; the runs already running
/// complete and are written, and the first failure is returned.
pub fn monte_carlo_until(
    sc: &Scenario,
    runs: usize,
    base_seed: u64,
    duration_s: Option<f64>,
    csv: &Path,
    stop: Option<&Arc<AtomicBool>>,
) -> Result<McStats, McError> {
    let t0 = std::time::Instant::now();
    if !(1..=MAX_RUNS).contains(&runs) {
        return Err(McError::Runs { runs });
    }
    let io = |source, runs_written| McError::Io {
        path: csv.display().to_string(),
        source,
        runs_written,
    };
    let out = Mutex::new(create_csv(csv, &io)?);
    // The duration override applies before the draws (a dispersed failure time falls inside the run).
    let mut nominal = sc.clone();
    if let Some(d) = duration_s {
        nominal.duration_s = d;
    }
    let sc = &nominal;
    let stopped = || stop.is_some_and(|s| s.load(Ordering::Relaxed));
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let first_error: Mutex<Option<McError>> = Mutex::new(None);
    let fail = |e: McError| {
        failed.store(true, Ordering::Relaxed);
        let mut slot = first_error.lock().unwrap_or_else(|p| p.into_inner());
        slot.get_or_insert(e);
    };
    let opts = RunOptions {
        stop: stop.cloned(),
        ..RunOptions::default()
    };
    // Each worker takes the next run index, so runs start (and mostly finish) in index order.
    let worker = || {
        loop {
            if stopped() || failed.load(Ordering::Relaxed) {
                return;
            }
            let k = next.fetch_add(1, Ordering::Relaxed);
            if k >= runs {
                return;
            }
            let seed = base_seed.wrapping_add(k as u64);
            let s = dispersed(sc, seed);
            let drawn = Drawn::of(&s);
            match run(&s, &opts) {
                // Cut short by the stop request: not a completed run.
                Ok(r) if r.summary.stopped_early => return,
                Ok(r) => {
                    let line = csv_line(k, seed, &r.summary, &drawn);
                    let mut o = out.lock().unwrap_or_else(|p| p.into_inner());
                    // One write per line, so a killed campaign leaves whole lines only.
                    let res = o.file.write_all(format!("{line}\n").as_bytes());
                    if let Err(e) = res {
                        let written = o.lines.len();
                        drop(o);
                        fail(io(e, Some(written)));
                        return;
                    }
                    o.lines.push((k, line));
                    o.summaries.push(r.summary);
                }
                Err(source) => {
                    fail(McError::Run { run: k, source });
                    return;
                }
            }
        }
    };
    let n_workers = rayon::current_num_threads().clamp(1, runs);
    rayon::scope(|s| {
        for _ in 0..n_workers {
            s.spawn(|_| worker());
        }
    });
    let mut out = out.into_inner().unwrap_or_else(|p| p.into_inner());
    // A failed rewrite leaves the file as it was: every completed run's line, in completion order.
    let sorted = rewrite_sorted(csv, &mut out.lines);
    if let Some(e) = first_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    let csv_unsorted = sorted.err().map(|e| {
        format!(
            "{} holds all {} completed runs in completion order (the `run` column gives each \
             line's index): its sorted copy could not be written: {e}",
            csv.display(),
            out.lines.len()
        )
    });
    let completed = out.summaries.len();
    let mut times: Vec<f64> = out
        .summaries
        .iter()
        .filter_map(|s| s.time_to_1deg_s)
        .collect();
    times.sort_by(f64::total_cmp);
    let mut finals: Vec<f64> = out.summaries.iter().map(|s| s.final_rate_deg_s).collect();
    finals.sort_by(f64::total_cmp);
    Ok(McStats {
        runs: completed,
        requested: runs,
        interrupted: completed < runs,
        detumbled: times.len(),
        median_time_to_1deg_s: percentile(&times, 0.5),
        p95_time_to_1deg_s: percentile(&times, 0.95),
        median_final_rate_deg_s: percentile(&finals, 0.5).unwrap_or(f64::NAN),
        wall_s: t0.elapsed().as_secs_f64(),
        csv_unsorted,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Source;

    fn detumble_3u() -> Scenario {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios/detumble-3u.toml");
        Scenario::load(&Source::from_path(&path).unwrap()).unwrap()
    }

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("adcs-mc-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_csv_whose_sorted_copy_cannot_be_written_keeps_completion_order_and_the_statistics() {
        let d = scratch("unsorted");
        let csv = d.join("mc.csv");
        // A directory where the temporary file goes: creating it fails, even for root.
        let tmp = d.join(format!("mc.csv.{}.tmp", std::process::id()));
        std::fs::create_dir_all(&tmp).unwrap();
        let stats = monte_carlo(&detumble_3u(), 3, 1, Some(5.0), &csv).unwrap();
        assert_eq!(stats.runs, 3);
        let why = stats.csv_unsorted.expect("the rewrite failed");
        assert!(why.contains("completion order"), "{why}");
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut runs: Vec<usize> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(text.lines().next(), Some(CSV_HEADER));
        runs.sort_unstable();
        assert_eq!(runs, [0, 1, 2]);
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn a_sorted_campaign_reports_no_warning() {
        let d = scratch("sorted");
        let csv = d.join("mc.csv");
        let stats = monte_carlo(&detumble_3u(), 2, 1, Some(5.0), &csv).unwrap();
        assert!(stats.csv_unsorted.is_none());
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn rod_failures_are_drawn_last_at_the_declared_rate_inside_the_run() {
        let nominal = detumble_3u();
        let mut with = nominal.clone();
        with.dispersions.rod_failure_probability = 0.25;
        let (mut failed, n) = (0usize, 2000u64);
        for seed in 0..n {
            let a = dispersed(&nominal, seed);
            let b = dispersed(&with, seed);
            // The other dispersions are the same draws with or without rod failures.
            assert_eq!(a.initial.omega_ib_b_deg_s, b.initial.omega_ib_b_deg_s);
            assert_eq!(a.initial.q_ib_wxyz, b.initial.q_ib_wxyz);
            assert_eq!(
                a.spacecraft.truth_inertia_kgm2,
                b.spacecraft.truth_inertia_kgm2
            );
            assert!(a.actuators.failed_rods.is_empty());
            assert!(!b.actuators.rod_failure_reported);
            let t = b.actuators.rod_failure_time_s;
            assert!((0.0..nominal.duration_s).contains(&t), "{t}");
            failed += b.actuators.failed_rods.len();
        }
        // 6000 Bernoulli(0.25) draws: mean 1500, σ = √(6000·0.25·0.75) = 33.5; bound 4σ.
        assert!((failed as f64 - 1500.0).abs() < 134.0, "{failed}");
    }

    #[test]
    fn sensor_failures_are_drawn_after_the_rods_at_the_declared_rate() {
        let mut rods = detumble_3u();
        rods.dispersions.rod_failure_probability = 0.25;
        let mut both = rods.clone();
        both.dispersions.sensor_failure_probability = 0.3;
        let (mut n_fail, mut n_dead, n) = (0usize, 0usize, 2000u64);
        for seed in 0..n {
            let a = dispersed(&rods, seed);
            let b = dispersed(&both, seed);
            // Everything drawn before is unchanged, the rod failures included.
            assert_eq!(a.initial.omega_ib_b_deg_s, b.initial.omega_ib_b_deg_s);
            assert_eq!(a.actuators.failed_rods, b.actuators.failed_rods);
            assert_eq!(
                a.actuators.rod_failure_time_s,
                b.actuators.rod_failure_time_s
            );
            assert_eq!(a.sensors.mag_failure, SensorFailure::None);
            for (mode, t) in [
                (b.sensors.mag_failure, b.sensors.mag_failure_time_s),
                (b.sensors.gyro_failure, b.sensors.gyro_failure_time_s),
            ] {
                if mode != SensorFailure::None {
                    n_fail += 1;
                    n_dead += usize::from(mode == SensorFailure::Dead);
                    assert!((0.0..rods.duration_s).contains(&t), "{t}");
                }
            }
        }
        // 4000 Bernoulli(0.3) draws: mean 1200, σ = √(4000·0.3·0.7) = 29; bound 4σ. Dead among them
        // Bernoulli(0.5): σ ≈ √(1200·0.25) = 17.3; bound 4σ around half.
        assert!((n_fail as f64 - 1200.0).abs() < 116.0, "{n_fail}");
        assert!(
            (n_dead as f64 - n_fail as f64 / 2.0).abs() < 70.0,
            "{n_dead} of {n_fail}"
        );
    }
}
