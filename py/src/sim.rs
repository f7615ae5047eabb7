//! `adcs_sim` from Python: `sim_run` (one closed-loop run) and `sim_monte_carlo`.
//!
//! The scenario is a path, a TOML string or (from the facade) a JSON string of a dict; it goes through the
//! simulator's own parser and validation, so errors name the field and the allowed range. Results cross
//! the boundary as JSON (summary, series) that the Python facade turns into numpy arrays; the run itself
//! holds no GIL.

use crate::errors::{scenario_error, simulation_error};
use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use pyo3::prelude::*;
use std::path::PathBuf;

fn load(py: Python<'_>, kind: &str, text: &str) -> PyResult<Scenario> {
    let src = match kind {
        "path" => Source::from_path(std::path::Path::new(text))
            .map_err(|e| scenario_error(py, e.to_string()))?,
        "toml" => Source::from_text(text),
        "json" => {
            let sc: Scenario = serde_json::from_str(text)
                .map_err(|e| scenario_error(py, format!("scenario dict: {e}")))?;
            let src = Source::from_text("");
            sc.validate(&src)
                .map_err(|e| scenario_error(py, e.to_string()))?;
            return Ok(sc);
        }
        other => {
            return Err(scenario_error(
                py,
                format!("unknown scenario kind {other:?}"),
            ));
        }
    };
    Scenario::load(&src).map_err(|e| scenario_error(py, e.to_string()))
}

/// Runs a scenario; returns `(summary_json, series_json, mcap_path_or_None)`.
#[pyfunction]
#[pyo3(signature = (kind, text, out=None, duration_s=None, seed=None))]
fn sim_run(
    py: Python<'_>,
    kind: &str,
    text: &str,
    out: Option<PathBuf>,
    duration_s: Option<f64>,
    seed: Option<u64>,
) -> PyResult<(String, String, Option<String>)> {
    let sc = load(py, kind, text)?;
    let opts = RunOptions {
        out,
        duration_s,
        seed,
        keep_series: true,
        ..RunOptions::default()
    };
    let r = py
        .detach(|| run(&sc, &opts))
        .map_err(|e| simulation_error(py, e.to_string()))?;
    let summary =
        serde_json::to_string(&r.summary).map_err(|e| simulation_error(py, e.to_string()))?;
    let series =
        serde_json::to_string(&r.series).map_err(|e| simulation_error(py, e.to_string()))?;
    Ok((summary, series, r.mcap.map(|p| p.display().to_string())))
}

/// `(runs, detumbled, median time to 1°/s, p95 of it, median final rate, wall s)`.
type McTuple = (usize, usize, Option<f64>, Option<f64>, f64, f64);

/// Monte Carlo over the scenario's dispersions; returns the campaign statistics (see [`McTuple`]).
#[pyfunction]
#[pyo3(signature = (kind, text, runs, csv, seed=None, duration_s=None))]
fn sim_monte_carlo(
    py: Python<'_>,
    kind: &str,
    text: &str,
    runs: usize,
    csv: PathBuf,
    seed: Option<u64>,
    duration_s: Option<f64>,
) -> PyResult<McTuple> {
    let sc = load(py, kind, text)?;
    let base = seed.unwrap_or(sc.seed);
    let s = py
        .detach(|| adcs_sim::mc::monte_carlo(&sc, runs, base, duration_s, &csv))
        .map_err(|e| simulation_error(py, e.to_string()))?;
    Ok((
        s.runs,
        s.detumbled,
        s.median_time_to_1deg_s,
        s.p95_time_to_1deg_s,
        s.median_final_rate_deg_s,
        s.wall_s,
    ))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sim_run, m)?)?;
    m.add_function(wrap_pyfunction!(sim_monte_carlo, m)?)?;
    Ok(())
}
