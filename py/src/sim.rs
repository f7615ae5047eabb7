//! `adcs_sim` from Python: `sim_run` (one closed-loop run, or the replay of one campaign run), the
//! shipped scenarios.
//!
//! The scenario is a path, a TOML string, a shipped scenario's name or (from the facade) a JSON string of
//! a dict; it goes through the simulator's own parser and validation, so errors name the field and the
//! allowed range. A dict's errors name its dotted field path (`actuators.max_dipole_am2: ...`), never a
//! position in the internal JSON text. The run holds no GIL and flies on a worker thread while
//! the calling thread checks for signals: Ctrl-C stops it with its log finished and raises
//! `KeyboardInterrupt`. The per-sample series become numpy arrays
//! that own the simulator's `Vec`s (`Vec<[f64; 4]>` is flattened in place, no per-element conversion, no
//! copy); only the small summary crosses as JSON.

use crate::errors::{scenario_error, scenario_field_error, simulation_error};
use adcs_core::modes::Mode;
use adcs_sim::run::{RunOptions, RunResult, Series, run};
use adcs_sim::scenario::{Scenario, ScenarioError, Source};
use adcs_sim::summary::mode_name;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::Duration;

/// How often a run without a Python callback looks for a pending signal (Ctrl-C), wall time.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Stack of the thread a run flies on: the main thread's usual size (a run is deep in generics).
const RUN_STACK_BYTES: usize = 8 << 20;

/// Imports numpy's C API now, with no signal pending: its first import runs Python code, which a
/// pending `KeyboardInterrupt` would fail (rust-numpy then panics).
pub(crate) fn numpy_ready(py: Python<'_>) -> PyResult<()> {
    py.check_signals()?;
    let _ = PyArray1::<f64>::zeros(py, 0, false);
    Ok(())
}

/// `run(sc, opts)` on a worker thread, the GIL released; the calling thread checks Python's signals
/// every [`SIGNAL_POLL`]. A signal handler's exception (Ctrl-C: `KeyboardInterrupt`) sets the run's
/// stop flag: the run ends at its next step with the log finished, and the exception is raised with a
/// note giving the simulated time reached.
pub(crate) fn run_interruptible(
    py: Python<'_>,
    sc: &Scenario,
    opts: RunOptions,
) -> PyResult<RunResult> {
    numpy_ready(py)?;
    let stop = Arc::new(AtomicBool::new(false));
    let opts = RunOptions {
        stop: Some(stop.clone()),
        ..opts
    };
    let (tx, rx) = mpsc::channel();
    // In a mutex so that a reference to it may cross into `detach` (a receiver is not `Sync`).
    let rx = Mutex::new(rx);
    let mut interrupt: Option<PyErr> = None;
    let r = std::thread::scope(|s| {
        let (sc, opts) = (&sc, &opts);
        std::thread::Builder::new()
            .name("adcs-run".into())
            .stack_size(RUN_STACK_BYTES)
            .spawn_scoped(s, move || {
                // The receiver outlives the thread (it is dropped after the scope).
                let _ = tx.send(run(sc, opts));
            })
            .map_err(|e| simulation_error(py, format!("cannot start the run's thread: {e}")))?;
        loop {
            let next = py.detach(|| {
                let r = rx.lock().unwrap_or_else(|p| p.into_inner());
                r.recv_timeout(SIGNAL_POLL)
            });
            match next {
                Ok(r) => return Ok(r),
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if interrupt.is_none() {
                        if let Err(e) = py.check_signals() {
                            stop.store(true, Ordering::Relaxed);
                            interrupt = Some(e);
                        }
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(simulation_error(
                        py,
                        "the run's thread ended without a result",
                    ));
                }
            }
        }
    })?;
    let r = r.map_err(|e| simulation_error(py, e.to_string()))?;
    if let Some(err) = interrupt {
        let log = r.mcap.as_ref().map_or_else(String::new, |p| {
            format!("; the MCAP log {} is finished up to there", p.display())
        });
        let note = format!(
            "adcs.simulate stopped at simulated t = {} s by this exception{log}",
            r.summary.simulated_s
        );
        // `add_note` is Python 3.11+; on older interpreters the exception goes up unannotated.
        let _ = err.value(py).call_method1("add_note", (note,));
        return Err(err);
    }
    Ok(r)
}

/// The scenarios shipped in `scenarios/`, embedded at build time: `(name, TOML text)`.
const SHIPPED: [(&str, &str); 6] = [
    (
        "detumble-3u",
        include_str!("../../scenarios/detumble-3u.toml"),
    ),
    (
        "passive-aero-3u",
        include_str!("../../scenarios/passive-aero-3u.toml"),
    ),
    (
        "passive-aero-3u-stabiliser",
        include_str!("../../scenarios/passive-aero-3u-stabiliser.toml"),
    ),
    (
        "reorientation-3u",
        include_str!("../../scenarios/reorientation-3u.toml"),
    ),
    (
        "sun-pointing-gyrostat",
        include_str!("../../scenarios/sun-pointing-gyrostat.toml"),
    ),
    (
        "reorientation-3u-fourier",
        include_str!("../../scenarios/reorientation-3u-fourier.toml"),
    ),
];

fn shipped_names() -> String {
    SHIPPED
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

fn shipped_text(py: Python<'_>, name: &str) -> PyResult<&'static str> {
    SHIPPED
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| {
            scenario_field_error(
                py,
                format!(
                    "no shipped scenario named {name:?}; known: {}; or give a path to a .toml \
                     file, a TOML string or a dict",
                    shipped_names()
                ),
                "name",
            )
        })
}

/// A serde message `invalid type: X, expected Y` as `expected Y, got X`.
fn expected_got(msg: &str) -> String {
    let msg = msg.trim();
    let Some(rest) = msg
        .strip_prefix("invalid type: ")
        .or_else(|| msg.strip_prefix("invalid value: "))
        .or_else(|| msg.strip_prefix("invalid length "))
    else {
        return msg.to_owned();
    };
    let Some((got, expected)) = rest.split_once(", expected ") else {
        return msg.to_owned();
    };
    let expected = match expected {
        "f64" => "a number",
        "u32" | "u64" | "usize" => "a non-negative integer",
        "a sequence" => "an array",
        e => e,
    };
    let got = got
        .strip_prefix("floating point ")
        .or_else(|| got.strip_prefix("integer "))
        .or_else(|| got.strip_prefix("string "))
        .unwrap_or(got)
        .replace('`', "");
    if msg.starts_with("invalid length ") {
        // serde's length is a count of elements, not a value of the field.
        return format!("expected {expected}, got {got} elements");
    }
    format!("expected {expected}, got {got}")
}

/// The dotted paths of the tables (TOML tables, dicts) the shipped scenarios hold, e.g. `orbit`,
/// `fsw.rod_monitor`: where a dict scenario must give a dict (serde would read an array positionally).
fn table_paths() -> &'static std::collections::BTreeSet<String> {
    static PATHS: std::sync::OnceLock<std::collections::BTreeSet<String>> =
        std::sync::OnceLock::new();
    PATHS.get_or_init(|| {
        // The walk records a table's path after its children: every table of every shipped file.
        fn walk(v: &toml::Value, path: &str, out: &mut std::collections::BTreeSet<String>) {
            if let toml::Value::Table(t) = v {
                for (k, v) in t {
                    if v.is_table() {
                        let p = if path.is_empty() {
                            k.clone()
                        } else {
                            format!("{path}.{k}")
                        };
                        walk(v, &p, out);
                        out.insert(p);
                    }
                }
            }
        }
        let mut out = std::collections::BTreeSet::new();
        for (_, text) in SHIPPED {
            if let Ok(t) = toml::from_str::<toml::Table>(text) {
                walk(&toml::Value::Table(t), "", &mut out);
            }
        }
        out
    })
}

/// A short description of a JSON value of the wrong kind: `an array [500000.0, 0, 0]`.
fn json_kind(v: &serde_json::Value) -> String {
    let text = v.to_string();
    let text = if text.chars().count() > 60 {
        format!("{}...", text.chars().take(60).collect::<String>())
    } else {
        text
    };
    let kind = match v {
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::Bool(_) => "a bool",
        serde_json::Value::Null => "None",
        serde_json::Value::Object(_) => "a dict",
    };
    format!("{kind} {text}")
}

/// The first field of a dict scenario that is a table in the schema but not a dict in `v`.
fn misplaced_table(v: &serde_json::Value, path: &str) -> Option<(String, String)> {
    let obj = v.as_object()?;
    for (k, x) in obj {
        let p = if path.is_empty() {
            k.clone()
        } else {
            format!("{path}.{k}")
        };
        if table_paths().contains(&p) {
            if x.is_object() {
                if let Some(found) = misplaced_table(x, &p) {
                    return Some(found);
                }
            } else {
                return Some((p, json_kind(x)));
            }
        }
    }
    None
}

/// A dict scenario (its JSON text) parsed with the dotted path of a failing field.
fn from_dict(py: Python<'_>, text: &str, user_fsw: bool) -> PyResult<Scenario> {
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(text) {
        if let Some((field, got)) = misplaced_table(&v, "") {
            return Err(scenario_field_error(
                py,
                format!("scenario dict: {field}: expected a table (dict), got {got}"),
                &field,
            ));
        }
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let sc: Scenario = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let path = if path == "." { String::new() } else { path };
        let msg = e.into_inner().to_string();
        // serde_json appends ` at line L column C` of its input: meaningless for a dict.
        let msg = msg
            .rsplit_once(" at line ")
            .map_or(msg.as_str(), |(m, _)| m)
            .to_owned();
        // A missing or unknown key is named in backticks at the path of the table holding it.
        let named = msg
            .split('`')
            .nth(1)
            .filter(|_| msg.starts_with("missing field") || msg.starts_with("unknown field"));
        let field = match named {
            Some(k) if path.is_empty() => k.to_owned(),
            Some(k) if !path.ends_with(k) => format!("{path}.{k}"),
            _ if path.is_empty() => "(scenario)".to_owned(),
            _ => path,
        };
        let (key, message) = match field.split_once('[') {
            Some((key, rest)) => {
                let i = rest.split(']').next().unwrap_or("");
                (
                    key.to_owned(),
                    format!("element {i}: {}", expected_got(&msg)),
                )
            }
            None => (field, expected_got(&msg)),
        };
        scenario_field_error(py, format!("scenario dict: {key}: {message}"), &key)
    })?;
    let src = Source::from_text("");
    if user_fsw {
        sc.validate_for_user_fsw(&src)
    } else {
        sc.validate(&src)
    }
    .map_err(|e| dict_error(py, &e))?;
    Ok(sc)
}

/// A validation error of a dict scenario: `scenario dict: field: message` (no line of any text).
fn dict_error(py: Python<'_>, e: &ScenarioError) -> PyErr {
    scenario_field_error(
        py,
        format!("scenario dict: {}: {}", e.field, e.message),
        &e.field,
    )
}

/// A TOML error with its field as the exception's `field`.
fn toml_error(py: Python<'_>, e: &ScenarioError) -> PyErr {
    scenario_field_error(py, e.to_string(), &e.field)
}

pub(crate) fn load(py: Python<'_>, kind: &str, text: &str) -> PyResult<Scenario> {
    load_as(py, kind, text, false)
}

/// [`load`]; `user_fsw`: for a user flight software flying the whole cycle, which may fly on ideal
/// sensors (`Scenario::load_for_user_fsw`).
pub(crate) fn load_as(
    py: Python<'_>,
    kind: &str,
    text: &str,
    user_fsw: bool,
) -> PyResult<Scenario> {
    let src = match kind {
        "path" => Source::from_path(std::path::Path::new(text)).map_err(|e| toml_error(py, &e))?,
        "toml" => Source::from_text(text),
        "name" => Source {
            file: format!("{text}.toml (shipped)"),
            ..Source::from_text(shipped_text(py, text)?)
        },
        "json" => return from_dict(py, text, user_fsw),
        other => {
            return Err(scenario_error(
                py,
                format!("unknown scenario kind {other:?}"),
            ));
        }
    };
    if user_fsw {
        Scenario::load_for_user_fsw(&src)
    } else {
        Scenario::load(&src)
    }
    .map_err(|e| toml_error(py, &e))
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

/// `(n, 3)` boolean array.
fn bool_rows<'py>(py: Python<'py>, name: &str, v: Vec<[bool; 3]>) -> PyResult<Bound<'py, PyAny>> {
    let n = v.len();
    let a = Array2::from_shape_vec((n, 3), v.into_flattened())
        .map_err(|e| simulation_error(py, format!("series `{name}`: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}

/// The series as `{channel: ndarray}`; every array takes over the simulator's buffer.
pub(crate) fn series_dict<'py>(py: Python<'py>, s: Series) -> PyResult<Bound<'py, PyDict>> {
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
    d.set_item("pointing_axis_b", s.pointing_axis_b.to_vec())?;
    d.set_item("r_i_m", rows(py, "r_i_m", s.r_i_m)?)?;
    d.set_item("v_i_m_s", rows(py, "v_i_m_s", s.v_i_m_s)?)?;
    d.set_item("b_i_t", rows(py, "b_i_t", s.b_i_t)?)?;
    d.set_item("b_b_t", rows(py, "b_b_t", s.b_b_t)?)?;
    d.set_item("sun_i", rows(py, "sun_i", s.sun_i)?)?;
    d.set_item("mag_b_t", rows(py, "mag_b_t", s.mag_b_t)?)?;
    d.set_item("gyro_b_rad_s", rows(py, "gyro_b_rad_s", s.gyro_b_rad_s)?)?;
    d.set_item("sun_meas_b", rows(py, "sun_meas_b", s.sun_meas_b)?)?;
    d.set_item("rod_current_a", rows(py, "rod_current_a", s.rod_current_a)?)?;
    d.set_item(
        "torque_cmd_b_nm",
        rows(py, "torque_cmd_b_nm", s.torque_cmd_b_nm)?,
    )?;
    d.set_item(
        "torque_applied_b_nm",
        rows(py, "torque_applied_b_nm", s.torque_applied_b_nm)?,
    )?;
    d.set_item(
        "dipole_applied_b_am2",
        rows(py, "dipole_applied_b_am2", s.dipole_applied_b_am2)?,
    )?;
    d.set_item(
        "torque_mag_b_nm",
        rows(py, "torque_mag_b_nm", s.torque_mag_b_nm)?,
    )?;
    d.set_item(
        "omega_est_b_rad_s",
        rows(py, "omega_est_b_rad_s", s.omega_est_b_rad_s)?,
    )?;
    d.set_item(
        "bias_est_b_rad_s",
        rows(py, "bias_est_b_rad_s", s.bias_est_b_rad_s)?,
    )?;
    d.set_item("sigma_att_deg", rows(py, "sigma_att_deg", s.sigma_att_deg)?)?;
    d.set_item("attitude_valid", PyArray1::from_vec(py, s.attitude_valid))?;
    d.set_item(
        "knowledge_error_deg",
        PyArray1::from_vec(py, s.knowledge_error_deg),
    )?;
    d.set_item("rods_failed", bool_rows(py, "rods_failed", s.rods_failed)?)?;
    Ok(d)
}

/// Runs a scenario; returns `(summary_json, series, mcap_path_or_None)` with `series` a dict of numpy
/// arrays (`t_s (n,)`, `q_ib (n, 4)`, `mode (n,) uint8`, ...), empty (n = 0) when `keep_series` is false
/// (the simulator then skips recording them, as the CLI does). `mc_run = (seed, i)` runs run `i` of the
/// campaign with base seed `seed` (and this `duration_s`) instead of the scenario itself. An `out` naming
/// an existing directory writes `<out>/<scenario name>.mcap`.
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
    let out = out.map(|p| {
        if p.is_dir() {
            p.join(format!("{}.mcap", sc.name))
        } else {
            p
        }
    });
    let opts = RunOptions {
        out,
        duration_s,
        seed,
        keep_series,
        ..RunOptions::default()
    };
    let r = run_interruptible(py, &sc, opts)?;
    let summary =
        serde_json::to_string(&r.summary).map_err(|e| simulation_error(py, e.to_string()))?;
    let mcap = r.mcap.map(|p| p.display().to_string());
    Ok((summary, series_dict(py, r.series)?, mcap))
}

/// The names of the shipped scenarios.
#[pyfunction]
fn sim_scenario_names() -> Vec<&'static str> {
    SHIPPED.iter().map(|(n, _)| *n).collect()
}

/// A shipped scenario as `(toml_text, json_text)`: the JSON holds every key the file sets.
#[pyfunction]
fn sim_scenario_text(py: Python<'_>, name: &str) -> PyResult<(String, String)> {
    let text = shipped_text(py, name)?;
    let v: serde_json::Value = toml::from_str(text)
        .map_err(|e| scenario_error(py, format!("shipped scenario {name}: {e}")))?;
    let json = serde_json::to_string(&v).map_err(|e| scenario_error(py, e.to_string()))?;
    Ok((text.to_owned(), json))
}

/// `(code, name)` of every flight mode (`SimulationResult.mode` holds the codes).
#[pyfunction]
fn sim_mode_names() -> Vec<(u8, &'static str)> {
    [
        Mode::Safe,
        Mode::Detumble,
        Mode::SunAcquisition,
        Mode::SunPointing,
        Mode::TargetTracking,
    ]
    .into_iter()
    .map(|m| (m as u8, mode_name(m)))
    .collect()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sim_run, m)?)?;
    m.add_function(wrap_pyfunction!(sim_scenario_names, m)?)?;
    m.add_function(wrap_pyfunction!(sim_scenario_text, m)?)?;
    m.add_function(wrap_pyfunction!(sim_mode_names, m)?)?;
    Ok(())
}
