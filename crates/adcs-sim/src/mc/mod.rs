//! Monte Carlo campaigns over a scenario's declared dispersions (README "Monte Carlo",
//! docs/monte-carlo.md): the runs in parallel (rayon), one table row per run, statistics that treat a run
//! that never detumbled as censored.
//!
//! * [`draws`]: the scenario of run `k`, a function of (nominal, base seed, `k`) only.
//! * [`table`]: the row of a run (every draw and every outcome) and its CSV line.
//! * [`stats`]: Kaplan–Meier quantiles of the time to 1°/s and the Wilson interval of the fraction
//!   detumbled.
//!
//! Partial output: the CSV is created (header line) before the first run, so an unwritable path fails
//! at once; runs are dispatched in index order, and each completed run's line is written and flushed
//! as it finishes (the `run` column orders them). When the campaign ends, completed or stopped, the
//! file is rewritten sorted by run index (a temporary file renamed over it, so it is never half
//! written). A stop request (Ctrl-C, `SIGTERM`) dispatches no further run and cuts the running ones
//! short; those are dropped, so the CSV holds exactly the runs that completed. With
//! [`McOptions::resume`] the runs already in the CSV are kept (after checking that they are this
//! campaign's: same columns, seeds and draws) and only the missing indices run, so the table ends equal
//! to that of an uninterrupted campaign.

pub mod draws;
pub mod stats;
pub mod table;

pub use draws::{Drawn, dispersed, fingerprint, nominal, replay, run_seed};
pub use table::{COLUMNS, CSV_HEADER, Kind, McRow};

use crate::run::{RunError, RunOptions, run};
use crate::scenario::{MAX_DURATION_S, Scenario};
use stats::{Observation, Quantile, Z95, km_quantile, median, wilson};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// Largest campaign, runs: the per-run rows are held for the statistics, and at the fastest (a short
/// scenario, about a second of CPU per run) this is a day of a multi-core machine.
pub const MAX_RUNS: usize = 100_000;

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
    /// The duration override is not a positive finite number.
    #[error("duration_s = {duration_s} is out of range; allowed (0, {MAX_DURATION_S:e}] s")]
    Duration {
        /// The override.
        duration_s: f64,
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
    /// The CSV to resume is not a table of this campaign.
    #[error("cannot resume {path}: {why}")]
    Resume {
        /// Path.
        path: String,
        /// What does not match.
        why: String,
    },
}

/// Campaign statistics, over the completed runs.
#[derive(Debug, Clone)]
pub struct McStats {
    /// Runs completed (those in the CSV and the statistics), resumed ones included.
    pub runs: usize,
    /// Runs asked for.
    pub requested: usize,
    /// Runs found in the CSV and kept by a resume.
    pub resumed: usize,
    /// A stop request ended the campaign before every run completed.
    pub interrupted: bool,
    /// Runs that reached |ω| < 1°/s.
    pub detumbled: usize,
    /// 95 % Wilson interval of the fraction detumbled (`None` when no run completed).
    pub detumbled_ci95: Option<(f64, f64)>,
    /// Median time to 1°/s, s, with the runs that never got there censored at their simulated time
    /// (Kaplan–Meier, see [`stats`]): [`Quantile::AtLeast`] when fewer than half detumbled. `None` when
    /// no run completed.
    pub median_time_to_1deg_s: Option<Quantile>,
    /// 95th percentile of the same.
    pub p95_time_to_1deg_s: Option<Quantile>,
    /// Median final rate, deg/s (`None` when no run completed).
    pub median_final_rate_deg_s: Option<f64>,
    /// Wall time, s.
    pub wall_s: f64,
    /// Why the CSV was left in completion order, when the sorted rewrite could not be done (every
    /// line still carries its run index).
    pub csv_unsorted: Option<String>,
}

impl McStats {
    /// The statistics of `rows` out of `requested` runs (see the field docs).
    pub fn of(rows: &[McRow], requested: usize) -> Self {
        let times: Vec<Option<f64>> = rows.iter().map(|r| r.time_to_1deg_s).collect();
        let simulated: Vec<f64> = rows.iter().map(|r| r.simulated_s).collect();
        let finals: Vec<f64> = rows.iter().map(|r| r.final_rate_deg_s).collect();
        Self::of_columns(&times, &simulated, &finals, requested)
    }

    /// The same from the table's columns `time_to_1deg_s` (`None`: never reached), `simulated_s` and
    /// `final_rate_deg_s`, one entry per completed run (the shortest of the three sets the count).
    pub fn of_columns(
        time_to_1deg_s: &[Option<f64>],
        simulated_s: &[f64],
        final_rate_deg_s: &[f64],
        requested: usize,
    ) -> Self {
        let n = time_to_1deg_s
            .len()
            .min(simulated_s.len())
            .min(final_rate_deg_s.len());
        let obs: Vec<Observation> = time_to_1deg_s
            .iter()
            .zip(simulated_s)
            .take(n)
            .map(|(t, sim)| match t {
                Some(t) => Observation {
                    t_s: *t,
                    event: true,
                },
                None => Observation {
                    t_s: *sim,
                    event: false,
                },
            })
            .collect();
        let detumbled = obs.iter().filter(|o| o.event).count();
        Self {
            runs: n,
            requested,
            resumed: 0,
            interrupted: n < requested,
            detumbled,
            detumbled_ci95: wilson(detumbled, n, Z95),
            median_time_to_1deg_s: km_quantile(&obs, 0.5),
            p95_time_to_1deg_s: km_quantile(&obs, 0.95),
            median_final_rate_deg_s: median(&final_rate_deg_s[..n]),
            wall_s: 0.0,
            csv_unsorted: None,
        }
    }
}

impl std::fmt::Display for McStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let o = |x: Option<Quantile>| x.map_or("-".into(), |v| v.to_string());
        let rate = self
            .median_final_rate_deg_s
            .map_or("-".into(), |r| format!("{r:.4} deg/s"));
        let runs = if self.runs == self.requested {
            self.runs.to_string()
        } else {
            format!("{} of {}", self.runs, self.requested)
        };
        let ci = self.detumbled_ci95.map_or(String::new(), |(lo, hi)| {
            format!(" (95% CI {:.1}-{:.1} %)", 100.0 * lo, 100.0 * hi)
        });
        write!(
            f,
            "runs {runs}  below 1 deg/s {}{ci}  median time {}  p95 {}  median final rate {rate}  \
             wall {:.1} s",
            self.detumbled,
            o(self.median_time_to_1deg_s),
            o(self.p95_time_to_1deg_s),
            self.wall_s
        )
    }
}

/// Runs run `k` of the campaign whose nominal scenario (duration override applied) is `nominal`.
/// `Ok(None)` when a stop request cut it short (not a completed run).
pub fn run_one(
    nominal: &Scenario,
    base_seed: u64,
    k: usize,
    opts: &RunOptions,
) -> Result<Option<McRow>, RunError> {
    let seed = run_seed(base_seed, k);
    let s = dispersed(nominal, seed);
    let drawn = Drawn::of(nominal, &s);
    let r = run(&s, opts)?;
    if r.summary.stopped_early {
        return Ok(None);
    }
    Ok(Some(McRow::new(
        k,
        seed,
        drawn,
        s.duration_s,
        &r.summary,
        fingerprint(nominal),
    )))
}

/// Checks that `row` (read from a table being resumed) is run `row.run` of the campaign of `nominal`
/// (duration override applied) with base seed `base_seed` and `runs` runs: its index in range, its seed,
/// its draws (recomputed, no run needed), its duration and its scenario fingerprint. The error names
/// the first column that differs, with both values.
pub fn verify_row(
    nominal: &Scenario,
    fp: &str,
    base_seed: u64,
    runs: usize,
    row: &McRow,
) -> Result<(), String> {
    let k = row.run;
    if k >= runs {
        return Err(format!("run {k} is beyond this campaign's {runs} runs"));
    }
    let differs = |col: &str, got: String, want: String| {
        Err(format!(
            "run {k} is not this campaign's: {col} = {got} in the table, {want} in this campaign \
             (another scenario, seed or duration)"
        ))
    };
    let want = run_seed(base_seed, k);
    if row.seed != want {
        return differs("seed", row.seed.to_string(), want.to_string());
    }
    if row.duration_s != nominal.duration_s {
        return differs(
            "duration_s",
            format!("{} s", row.duration_s),
            format!("{} s", nominal.duration_s),
        );
    }
    if row.scenario_fp != fp {
        return differs(
            "scenario_fp",
            format!("{:?}", row.scenario_fp),
            format!("{fp:?} (a scenario setting or the adcs version differs)"),
        );
    }
    let drawn = Drawn::of(nominal, &dispersed(nominal, want));
    if row.drawn != drawn {
        let got = McRow {
            drawn: row.drawn.clone(),
            ..row.clone()
        };
        let like = McRow {
            drawn,
            ..row.clone()
        };
        let (a, b) = (got.cells(), like.cells());
        let i = a.iter().zip(&b).position(|(x, y)| x != y).unwrap_or(0);
        let col = COLUMNS.get(i).map_or("draws", |c| c.0);
        return differs(col, a[i].clone(), b.get(i).cloned().unwrap_or_default());
    }
    Ok(())
}

/// Runs the campaign's runs `indices` on the rayon pool, handing each completed row (or a run's error)
/// to `sink` as it finishes, from the worker that ran it. Runs are dispatched in the order given; when
/// `sink` returns `false` or `stop` is set no further run is dispatched, and a stop request also cuts
/// the running ones short (those are not handed over).
pub fn run_indices(
    nominal: &Scenario,
    base_seed: u64,
    indices: &[usize],
    stop: Option<&Arc<AtomicBool>>,
    sink: &(dyn Fn(usize, Result<McRow, RunError>) -> bool + Sync),
) {
    if indices.is_empty() {
        return;
    }
    let stopped = || stop.is_some_and(|s| s.load(Ordering::Relaxed));
    let next = AtomicUsize::new(0);
    let halted = AtomicBool::new(false);
    let opts = RunOptions {
        stop: stop.cloned(),
        ..RunOptions::default()
    };
    let worker = || {
        while !stopped() && !halted.load(Ordering::Relaxed) {
            let Some(&k) = indices.get(next.fetch_add(1, Ordering::Relaxed)) else {
                return;
            };
            let keep_going = match run_one(nominal, base_seed, k, &opts) {
                Ok(None) => return,
                Ok(Some(row)) => sink(k, Ok(row)),
                Err(e) => sink(k, Err(e)),
            };
            if !keep_going {
                halted.store(true, Ordering::Relaxed);
            }
        }
    };
    let n_workers = rayon::current_num_threads().clamp(1, indices.len());
    rayon::scope(|s| {
        for _ in 0..n_workers {
            s.spawn(|_| worker());
        }
    });
}

/// How a campaign runs.
#[derive(Debug, Clone)]
pub struct McOptions<'a> {
    /// Number of runs, 1 to [`MAX_RUNS`].
    pub runs: usize,
    /// Base seed: run `k` uses `base_seed + k` (wrapping).
    pub base_seed: u64,
    /// Duration override, s.
    pub duration_s: Option<f64>,
    /// The CSV.
    pub csv: &'a Path,
    /// Keep the runs already in `csv` and run only the missing indices.
    pub resume: bool,
    /// Stop request.
    pub stop: Option<&'a Arc<AtomicBool>>,
}

/// The CSV being written: completed runs in completion order, each line flushed.
struct CsvOut {
    file: std::fs::File,
    rows: Vec<McRow>,
    lines: Vec<(usize, String)>,
}

/// Creates the CSV (its directory too) with its header line, flushed.
fn create_csv(csv: &Path) -> std::io::Result<CsvOut> {
    if let Some(dir) = csv.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let mut file = std::fs::File::create(csv)?;
    file.write_all(format!("{CSV_HEADER}\n").as_bytes())?;
    Ok(CsvOut {
        file,
        rows: Vec::new(),
        lines: Vec::new(),
    })
}

/// Opens the CSV of an interrupted campaign for appending: its whole lines are checked to be runs of
/// this campaign and kept (a duplicated index keeps its first line); a partial last line (a killed
/// writer) is cut off. A missing or empty file starts afresh.
fn resume_csv(nominal: &Scenario, o: &McOptions<'_>) -> Result<CsvOut, McError> {
    let path = o.csv;
    let refuse = |why: String| McError::Resume {
        path: path.display().to_string(),
        why,
    };
    let io = |source| McError::Io {
        path: path.display().to_string(),
        source,
        runs_written: None,
    };
    let text = match std::fs::read(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return create_csv(path).map_err(io);
        }
        Err(e) => return Err(io(e)),
    };
    let whole = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    if whole == 0 {
        return create_csv(path).map_err(io);
    }
    let text = String::from_utf8(text[..whole].to_vec())
        .map_err(|_| refuse("not a UTF-8 text file".into()))?;
    let mut lines = text.lines();
    if lines.next() != Some(CSV_HEADER) {
        return Err(refuse(
            "its header is not that of adcs-sim's campaign table (another program's or another \
             version's file)"
                .into(),
        ));
    }
    let mut out = CsvOut {
        file: std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io)?,
        rows: Vec::new(),
        lines: Vec::new(),
    };
    let mut seen = vec![false; o.runs];
    let fp = fingerprint(nominal);
    for (n, line) in lines.enumerate() {
        let row = McRow::parse(line).map_err(|e| refuse(format!("line {}: {e}", n + 2)))?;
        let k = row.run;
        verify_row(nominal, &fp, o.base_seed, o.runs, &row)
            .map_err(|e| refuse(format!("line {}: {e}", n + 2)))?;
        if !std::mem::replace(&mut seen[k], true) {
            out.lines.push((k, line.to_owned()));
            out.rows.push(row);
        }
    }
    out.file.set_len(whole as u64).map_err(io)?;
    use std::io::Seek;
    out.file.seek(std::io::SeekFrom::End(0)).map_err(io)?;
    Ok(out)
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

/// [`monte_carlo`] that stops when `stop` is set (see [`campaign`]).
pub fn monte_carlo_until(
    sc: &Scenario,
    runs: usize,
    base_seed: u64,
    duration_s: Option<f64>,
    csv: &Path,
    stop: Option<&Arc<AtomicBool>>,
) -> Result<McStats, McError> {
    campaign(
        sc,
        &McOptions {
            runs,
            base_seed,
            duration_s,
            csv,
            resume: false,
            stop,
        },
    )
}

/// Runs a campaign. A stop request dispatches no further run, cuts the running ones short and drops
/// them; the statistics and the CSV cover the completed runs ([`McStats::interrupted`] set). A failed
/// run also stops the dispatch; the runs already running complete and are written, and the first
/// failure is returned. The arguments are checked before the first run.
pub fn campaign(sc: &Scenario, o: &McOptions<'_>) -> Result<McStats, McError> {
    let t0 = std::time::Instant::now();
    if !(1..=MAX_RUNS).contains(&o.runs) {
        return Err(McError::Runs { runs: o.runs });
    }
    if let Some(d) = o
        .duration_s
        .filter(|d| !(d.is_finite() && *d > 0.0 && *d <= MAX_DURATION_S))
    {
        return Err(McError::Duration { duration_s: d });
    }
    let csv = o.csv;
    let io = |source, runs_written| McError::Io {
        path: csv.display().to_string(),
        source,
        runs_written,
    };
    let nominal = nominal(sc, o.duration_s);
    let out = if o.resume {
        resume_csv(&nominal, o)?
    } else {
        create_csv(csv).map_err(|e| io(e, None))?
    };
    let resumed = out.rows.len();
    let done: std::collections::HashSet<usize> = out.rows.iter().map(|r| r.run).collect();
    let todo: Vec<usize> = (0..o.runs).filter(|k| !done.contains(k)).collect();
    let out = Mutex::new(out);
    let first_error: Mutex<Option<McError>> = Mutex::new(None);
    let sink = |k: usize, res: Result<McRow, RunError>| -> bool {
        let fail = |e: McError| {
            let mut slot = first_error.lock().unwrap_or_else(|p| p.into_inner());
            slot.get_or_insert(e);
            false
        };
        match res {
            Ok(row) => {
                let line = row.csv_line();
                let mut w = out.lock().unwrap_or_else(|p| p.into_inner());
                // One write per line, so a killed campaign leaves whole lines only.
                if let Err(e) = w.file.write_all(format!("{line}\n").as_bytes()) {
                    let written = w.lines.len() - resumed;
                    drop(w);
                    return fail(io(e, Some(written)));
                }
                w.lines.push((k, line));
                w.rows.push(row);
                true
            }
            Err(source) => fail(McError::Run { run: k, source }),
        }
    };
    run_indices(&nominal, o.base_seed, &todo, o.stop, &sink);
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
    out.rows.sort_by_key(|r| r.run);
    Ok(McStats {
        resumed,
        wall_s: t0.elapsed().as_secs_f64(),
        csv_unsorted,
        ..McStats::of(&out.rows, o.runs)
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

    /// A campaign where some runs detumble and some do not: initial rates around 1°/s, 200 s each.
    fn mixed() -> Scenario {
        let mut sc = detumble_3u();
        sc.initial.omega_ib_b_deg_s = [0.6, 0.0, 0.0];
        sc.dispersions.initial_rate_sigma_deg_s = 0.5;
        sc.dispersions.random_attitude = true;
        sc
    }

    #[test]
    fn censored_runs_count_in_the_statistics_as_a_hand_computation_says() {
        let d = scratch("stats");
        let csv = d.join("mc.csv");
        let n = 12;
        let stats = monte_carlo(&mixed(), n, 3, Some(200.0), &csv).unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        let rows: Vec<McRow> = text
            .lines()
            .skip(1)
            .map(|l| McRow::parse(l).unwrap())
            .collect();
        assert_eq!(rows.len(), n);
        // By hand: every run lasts 200 s, so a run that never reached 1°/s is at least 200 s; the
        // median is the 6th smallest time of all 12 (⌈0.5·12⌉), p95 the 12th (⌈0.95·12⌉).
        let mut t: Vec<f64> = rows
            .iter()
            .map(|r| r.time_to_1deg_s.unwrap_or(f64::INFINITY))
            .collect();
        t.sort_by(f64::total_cmp);
        let k = t.iter().filter(|x| x.is_finite()).count();
        assert!(
            k > 0 && k < n,
            "the campaign mixes detumbled and censored runs: {k} of {n}"
        );
        let want = |i: usize| {
            if t[i - 1].is_finite() {
                Quantile::At(t[i - 1])
            } else {
                Quantile::AtLeast(200.0)
            }
        };
        assert_eq!(stats.detumbled, k);
        assert_eq!(stats.median_time_to_1deg_s, Some(want(6)));
        assert_eq!(stats.p95_time_to_1deg_s, Some(want(12)));
        let (lo, hi) = stats.detumbled_ci95.unwrap();
        let p = k as f64 / n as f64;
        assert!(lo < p && p < hi, "{lo} {p} {hi}");
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn no_completed_run_gives_no_statistic_rather_than_nan() {
        let s = McStats::of(&[], 5);
        assert_eq!(
            (
                s.median_time_to_1deg_s,
                s.p95_time_to_1deg_s,
                s.median_final_rate_deg_s
            ),
            (None, None, None)
        );
        assert!(s.detumbled_ci95.is_none() && s.interrupted);
        assert!(s.to_string().contains("runs 0 of 5"), "{s}");
    }

    #[test]
    fn bad_arguments_fail_before_any_file_is_written() {
        let d = scratch("args");
        let csv = d.join("mc.csv");
        let e = monte_carlo(&detumble_3u(), 0, 1, Some(5.0), &csv).unwrap_err();
        assert!(e.to_string().contains("allowed 1 to"), "{e}");
        for bad in [f64::NAN, f64::INFINITY, -5.0, 0.0] {
            let e = monte_carlo(&detumble_3u(), 2, 1, Some(bad), &csv).unwrap_err();
            assert!(e.to_string().contains("duration_s"), "{e}");
        }
        assert!(!csv.exists());
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn a_resumed_campaign_gives_the_table_of_an_uninterrupted_one() {
        let d = scratch("resume");
        let (full, cut) = (d.join("full.csv"), d.join("cut.csv"));
        let sc = mixed();
        monte_carlo(&sc, 5, 9, Some(30.0), &full).unwrap();
        let whole = std::fs::read_to_string(&full).unwrap();
        // An interrupted file: the header, runs 3 and 0 in completion order and half of a line.
        let lines: Vec<&str> = whole.lines().collect();
        let partial = format!(
            "{}\n{}\n{}\n{}",
            lines[0],
            lines[4],
            lines[1],
            &lines[2][..20]
        );
        std::fs::write(&cut, partial).unwrap();
        let o = McOptions {
            runs: 5,
            base_seed: 9,
            duration_s: Some(30.0),
            csv: &cut,
            resume: true,
            stop: None,
        };
        let stats = campaign(&sc, &o).unwrap();
        assert_eq!((stats.runs, stats.resumed), (5, 2));
        assert_eq!(std::fs::read_to_string(&cut).unwrap(), whole);
        // Another seed's table is refused, naming what differs, and left as it is.
        let other = McOptions { base_seed: 10, ..o };
        let e = campaign(&sc, &other).unwrap_err();
        assert!(
            e.to_string().contains("seed = 9 in the table, 10 in this"),
            "{e}"
        );
        assert_eq!(std::fs::read_to_string(&cut).unwrap(), whole);
        // So is the table of a scenario that differs in a setting nothing draws (the rods' limit): the
        // seeds and draws agree, the fingerprint does not.
        let mut weak = sc.clone();
        weak.actuators.max_dipole_am2 = [0.01; 3];
        let e = campaign(&weak, &o).unwrap_err();
        assert!(e.to_string().contains("scenario_fp = "), "{e}");
        assert_eq!(std::fs::read_to_string(&cut).unwrap(), whole);
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn the_fingerprint_follows_every_setting_but_the_seed() {
        let sc = mixed();
        let fp = fingerprint(&sc);
        assert_eq!(fp.len(), 16);
        assert_eq!(fingerprint(&sc.clone()), fp);
        let mut s = sc.clone();
        s.seed ^= 0xdead;
        assert_eq!(fingerprint(&s), fp, "the seed is checked per row");
        let mut s = sc.clone();
        s.duration_s += 1e-9;
        assert_ne!(fingerprint(&s), fp);
        let mut s = sc.clone();
        s.actuators.max_dipole_am2[2] = f64::from_bits(s.actuators.max_dipole_am2[2].to_bits() + 1);
        assert_ne!(fingerprint(&s), fp, "one ulp of one setting");
    }

    #[test]
    fn a_replayed_run_has_the_campaigns_row() {
        let d = scratch("replay");
        let csv = d.join("mc.csv");
        let sc = mixed();
        monte_carlo(&sc, 3, 8, Some(30.0), &csv).unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        let row1 = McRow::parse(text.lines().nth(2).unwrap()).unwrap();
        let s = replay(&sc, Some(30.0), 8, 1);
        let r = run(&s, &RunOptions::default()).unwrap();
        let again = McRow::new(
            1,
            s.seed,
            Drawn::of(&nominal(&sc, Some(30.0)), &s),
            30.0,
            &r.summary,
            fingerprint(&nominal(&sc, Some(30.0))),
        );
        assert_eq!(again, row1);
        std::fs::remove_dir_all(d).ok();
    }
}
