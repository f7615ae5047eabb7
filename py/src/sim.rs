//! `adcs_sim` from Python: `sim_run` (one closed-loop run, or the replay of one campaign run).
//!
//! The scenario is a path, a TOML string or (from the facade) a JSON string of a dict; it goes through the
//! simulator's own parser and validation, so errors name the field and the allowed range. The run holds no
//! GIL. The per-sample series become numpy arrays that own the simulator's `Vec`s (`Vec<[f64; 4]>` is
//! flattened in place, no per-element conversion, no copy); only the small summary crosses as JSON.

use crate::errors::{scenario_error, simulation_error};
use adcs_sim::run::{RunOptions, Series, run};
use adcs_sim::scenario::{Scenario, Source};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

pub(crate) fn load(py: Python<'_>, kind: &str, text: &str) -> PyResult<Scenario> {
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

/// `(n, K)` array owning the rows' buffer (flattened in place: no copy).
fn rows<'py, const K: usize>(
    py: Python<'py>,
    name: &str,
    v: Vec<[f64; K]>,
) -> PyResult<Bound<'py, PyAny>> {
    let n = v.len();
    let a = Array2::from_shape_vec((n, K), v.into_flattened())
        .map_err(|e| simulation_error(py, format!("series `{name}`: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}

/// The series as `{channel: ndarray}`; every array takes over the simulator's buffer.
fn series_dict<'py>(py: Python<'py>, s: Series) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t_s", PyArray1::from_vec(py, s.t_s))?;
    d.set_item("q_ib", rows(py, "q_ib", s.q_ib)?)?;
    d.set_item("omega_ib_b", rows(py, "omega_ib_b", s.omega_ib_b)?)?;
    d.set_item("q_est_ib", rows(py, "q_est_ib", s.q_est_ib)?)?;
    d.set_item("dipole_b_am2", rows(py, "dipole_b_am2", s.dipole_b_am2)?)?;
    d.set_item("mode", PyArray1::from_vec(py, s.mode))?;
    d.set_item("sun_angle_deg", PyArray1::from_vec(py, s.sun_angle_deg))?;
    d.set_item("sunlit", PyArray1::from_vec(py, s.sunlit))?;
    d.set_item("q_zb", rows(py, "q_zb", s.q_zb)?)?;
    d.set_item("q_gb", rows(py, "q_gb", s.q_gb)?)?;
    d.set_item("sun_g", rows(py, "sun_g", s.sun_g)?)?;
    Ok(d)
}

/// Runs a scenario; returns `(summary_json, series, mcap_path_or_None)` with `series` a dict of numpy
/// arrays (`t_s (n,)`, `q_ib (n, 4)`, `mode (n,) uint8`, ...), empty (n = 0) when `keep_series` is false
/// (the simulator then skips recording them, as the CLI does). `mc_run = (seed, i)` runs run `i` of the
/// campaign with base seed `seed` (and this `duration_s`) instead of the scenario itself.
#[pyfunction]
#[pyo3(signature = (kind, text, out=None, duration_s=None, seed=None, keep_series=true, mc_run=None))]
#[allow(clippy::too_many_arguments)]
fn sim_run<'py>(
    py: Python<'py>,
    kind: &str,
    text: &str,
    out: Option<PathBuf>,
    duration_s: Option<f64>,
    seed: Option<u64>,
    keep_series: bool,
    mc_run: Option<(u64, usize)>,
) -> PyResult<(String, Bound<'py, PyDict>, Option<String>)> {
    let mut sc = load(py, kind, text)?;
    let mut duration_s = duration_s;
    if let Some(r) = mc_run {
        // Run i of the campaign (seed, duration_s): the duration applies before its draws.
        crate::campaign::check_mc_run(py, r, seed)?;
        sc = crate::campaign::replay(&sc, duration_s, r);
        duration_s = None;
    }
    let opts = RunOptions {
        out,
        duration_s,
        seed,
        keep_series,
        ..RunOptions::default()
    };
    let r = py
        .detach(|| run(&sc, &opts))
        .map_err(|e| simulation_error(py, e.to_string()))?;
    let summary =
        serde_json::to_string(&r.summary).map_err(|e| simulation_error(py, e.to_string()))?;
    let mcap = r.mcap.map(|p| p.display().to_string());
    Ok((summary, series_dict(py, r.series)?, mcap))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sim_run, m)?)?;
    Ok(())
}
