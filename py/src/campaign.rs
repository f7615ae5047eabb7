//! `adcs_sim::mc` from Python (`adcs.monte_carlo`, `py/python/adcs/campaign.py`): the per-run function a
//! worker of any executor calls (`campaign_rows`), the local parallel runner (`campaign_local`), the
//! table's columns, the check of a table being resumed and the censored statistics (README "Monte
//! Carlo", docs/monte-carlo.md).
//!
//! A run's row crosses as its CSV line (`adcs_sim::mc::McRow::csv_line`): numbers in their shortest
//! round-trip form, so the Python table holds the simulator's values bit for bit and a line is the same
//! whichever process produced it.

use crate::errors::{input_error, simulation_error};
use crate::sim::load;
use adcs_sim::mc::{self, COLUMNS, CSV_HEADER, McRow, McStats};
use adcs_sim::run::RunOptions;
use adcs_sim::scenario::{MAX_DURATION_S, Scenario};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The table's columns: `(name, kind)` with kind `"int"`, `"float"` or `"str"`.
#[pyfunction]
fn campaign_columns() -> Vec<(&'static str, &'static str)> {
    COLUMNS.iter().map(|(n, k)| (*n, k.as_str())).collect()
}

/// The CSV header line.
#[pyfunction]
fn campaign_header() -> &'static str {
    CSV_HEADER
}

/// The campaign's nominal scenario (duration override applied) and base seed, after checking the
/// arguments; errors name the argument.
fn nominal(
    py: Python<'_>,
    kind: &str,
    text: &str,
    seed: Option<u64>,
    duration_s: Option<f64>,
) -> PyResult<(Scenario, u64)> {
    if let Some(d) = duration_s.filter(|d| !(d.is_finite() && *d > 0.0 && *d <= MAX_DURATION_S)) {
        return Err(input_error(
            py,
            format!("duration_s = {d}: allowed (0, {MAX_DURATION_S:e}] s"),
        ));
    }
    let sc = load(py, kind, text)?;
    if let Some(d) = duration_s.filter(|d| d * sc.fsw.rate_hz < 1.0) {
        return Err(input_error(
            py,
            format!(
                "duration_s = {d}: shorter than one flight-software cycle ({} s at fsw.rate_hz = {})",
                1.0 / sc.fsw.rate_hz,
                sc.fsw.rate_hz
            ),
        ));
    }
    let base = seed.unwrap_or(sc.seed);
    Ok((mc::nominal(&sc, duration_s), base))
}

/// Checks a campaign's arguments and scenario without running anything; returns the base seed used.
#[pyfunction]
#[pyo3(signature = (kind, text, seed=None, duration_s=None))]
fn campaign_check(
    py: Python<'_>,
    kind: &str,
    text: &str,
    seed: Option<u64>,
    duration_s: Option<f64>,
) -> PyResult<u64> {
    Ok(nominal(py, kind, text, seed, duration_s)?.1)
}

/// Runs the campaign's runs `indices` one after the other (the executor provides the parallelism);
/// returns `[(run, csv_line)]` in the order given. The GIL is released while they run.
#[pyfunction]
#[pyo3(signature = (kind, text, indices, seed=None, duration_s=None))]
fn campaign_rows(
    py: Python<'_>,
    kind: &str,
    text: &str,
    indices: Vec<usize>,
    seed: Option<u64>,
    duration_s: Option<f64>,
) -> PyResult<Vec<(usize, String)>> {
    let (sc, base) = nominal(py, kind, text, seed, duration_s)?;
    let res = py.detach(|| {
        let opts = RunOptions::default();
        indices
            .iter()
            .map(|&k| match mc::run_one(&sc, base, k, &opts) {
                Ok(Some(row)) => Ok((k, row.csv_line())),
                Ok(None) => Err(format!("run {k}: stopped")),
                Err(e) => Err(format!("run {k}: {e}")),
            })
            .collect::<Result<Vec<_>, String>>()
    });
    res.map_err(|e| simulation_error(py, e))
}

/// Runs `indices` in parallel on this process's cores (rayon; `threads` workers, default one per core)
/// and calls `on_row(run, csv_line)` on the calling thread as each run completes. Signals are checked
/// while waiting: an exception from a signal handler (Ctrl-C) or from `on_row` stops the dispatch, cuts
/// the running runs short (they are dropped) and is raised once they have stopped. Returns the number
/// of rows handed over.
#[pyfunction]
#[pyo3(signature = (kind, text, indices, on_row, seed=None, duration_s=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn campaign_local(
    py: Python<'_>,
    kind: &str,
    text: &str,
    indices: Vec<usize>,
    on_row: Bound<'_, PyAny>,
    seed: Option<u64>,
    duration_s: Option<f64>,
    threads: Option<usize>,
) -> PyResult<usize> {
    let (sc, base) = nominal(py, kind, text, seed, duration_s)?;
    if threads == Some(0) {
        return Err(input_error(
            py,
            "threads = 0: allowed 1 or more (None: one per core)",
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| simulation_error(py, format!("cannot start the worker threads: {e}")))?;
    let stop = Arc::new(AtomicBool::new(false));
    let (tx, rx) = mpsc::channel::<Result<(usize, String), String>>();
    // In a mutex so that a reference to it may cross into `detach` (a receiver is not `Sync`).
    let rx = Mutex::new(rx);
    let mut handed = 0usize;
    let mut first_err: Option<PyErr> = None;
    std::thread::scope(|s| {
        let (sc, stop, indices) = (&sc, &stop, &indices);
        s.spawn(move || {
            let sink = move |k: usize, r: Result<McRow, adcs_sim::run::RunError>| {
                let msg = r
                    .map(|row| (k, row.csv_line()))
                    .map_err(|e| format!("run {k}: {e}"));
                let failed = msg.is_err();
                // The receiver is gone only once the caller has stopped listening: stop then too.
                tx.send(msg).is_ok() && !failed
            };
            pool.install(|| mc::run_indices(sc, base, indices, Some(stop), &sink));
        });
        loop {
            let next = py.detach(|| {
                let r = rx.lock().unwrap_or_else(|p| p.into_inner());
                r.recv_timeout(Duration::from_millis(100))
            });
            match next {
                Ok(Ok((k, line))) => {
                    if first_err.is_none() {
                        match on_row.call1((k, line)) {
                            Ok(_) => handed += 1,
                            Err(e) => {
                                stop.store(true, Ordering::Relaxed);
                                first_err = Some(e);
                            }
                        }
                    }
                }
                Ok(Err(msg)) => {
                    stop.store(true, Ordering::Relaxed);
                    first_err.get_or_insert_with(|| simulation_error(py, msg));
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(e) = py.check_signals() {
                        stop.store(true, Ordering::Relaxed);
                        first_err.get_or_insert(e);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
        }
    });
    match first_err {
        Some(e) => Err(e),
        None => Ok(handed),
    }
}

/// Checks that `lines` (CSV lines of a table being resumed) are runs of this campaign (their seeds and
/// draws are recomputed, no run is needed) and below `runs`; returns their run indices. The error names
/// the line and what differs.
#[pyfunction]
#[pyo3(signature = (kind, text, lines, runs, seed=None, duration_s=None))]
fn campaign_verify(
    py: Python<'_>,
    kind: &str,
    text: &str,
    lines: Vec<String>,
    runs: usize,
    seed: Option<u64>,
    duration_s: Option<f64>,
) -> PyResult<Vec<usize>> {
    let (sc, base) = nominal(py, kind, text, seed, duration_s)?;
    let fp = mc::fingerprint(&sc);
    let mut out = Vec::with_capacity(lines.len());
    for (n, line) in lines.iter().enumerate() {
        let bad = |why: String| input_error(py, format!("resume: row {n}: {why}"));
        let row = McRow::parse(line).map_err(&bad)?;
        let k = row.run;
        mc::verify_row(&sc, &fp, base, runs, &row).map_err(&bad)?;
        out.push(k);
    }
    Ok(out)
}

/// The campaign statistics (`adcs_sim::mc::McStats`) of the table's columns, as JSON: times to 1°/s
/// with NaN for a run that never reached it (censored at its `simulated_s`).
#[pyfunction]
fn campaign_stats(
    py: Python<'_>,
    time_to_1deg_s: Vec<f64>,
    simulated_s: Vec<f64>,
    final_rate_deg_s: Vec<f64>,
    requested: usize,
) -> PyResult<String> {
    let times: Vec<Option<f64>> = time_to_1deg_s
        .iter()
        .map(|t| t.is_finite().then_some(*t))
        .collect();
    let s = McStats::of_columns(&times, &simulated_s, &final_rate_deg_s, requested);
    let q = |x: Option<mc::stats::Quantile>| match x {
        None => serde_json::Value::Null,
        Some(q) => serde_json::to_value(q).unwrap_or(serde_json::Value::Null),
    };
    let v = serde_json::json!({
        "runs": s.runs,
        "requested": s.requested,
        "detumbled": s.detumbled,
        "detumbled_ci95": s.detumbled_ci95,
        "median_time_to_1deg_s": q(s.median_time_to_1deg_s),
        "p95_time_to_1deg_s": q(s.p95_time_to_1deg_s),
        "median_final_rate_deg_s": s.median_final_rate_deg_s,
    });
    serde_json::to_string(&v).map_err(|e| simulation_error(py, e.to_string()))
}

/// The scenario of run `k` of the campaign `(seed, duration_s)` (for `simulate(mc_run=(seed, k))`).
pub fn replay(sc: &Scenario, duration_s: Option<f64>, mc_run: (u64, usize)) -> Scenario {
    mc::replay(sc, duration_s, mc_run.0, mc_run.1)
}

/// Checks `simulate`'s `mc_run` against its `seed`: one or the other sets the run's seed.
pub fn check_mc_run(py: Python<'_>, mc_run: (u64, usize), seed: Option<u64>) -> PyResult<()> {
    if seed.is_some() {
        return Err(input_error(
            py,
            "seed and mc_run: give one (mc_run = (campaign seed, run index) sets the run's seed)",
        ));
    }
    if mc_run.1 >= mc::MAX_RUNS {
        return Err(input_error(
            py,
            format!(
                "mc_run index {}: allowed 0 to {}",
                mc_run.1,
                mc::MAX_RUNS - 1
            ),
        ));
    }
    Ok(())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CAMPAIGN_MAX_RUNS", mc::MAX_RUNS)?;
    m.add("MAX_DURATION_S", MAX_DURATION_S)?;
    m.add_function(wrap_pyfunction!(campaign_columns, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_header, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_check, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_rows, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_local, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_verify, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_stats, m)?)?;
    Ok(())
}
