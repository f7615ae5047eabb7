//! A Python flight software in the closed loop: `sim_run_fsw`, the adapter of a Python callable to
//! `adcs_sim::fsw::FlightSoftware` (the whole flight side) or, in mixed use, to
//! `adcs_sim::fsw::ControlLaw` (only the law of the built-in `adcs-core` cycle, its estimator, modes and
//! FDIR kept).
//!
//! Each flight cycle the callable gets one [`FlightInput`] (the cycle's samples; the built-in cycle's
//! estimate and command in mixed use; its arrays are made on access, so a law pays only for what it
//! reads) and returns its command: a `(3,)` dipole, or a dict `{"dipole_b_am2": (3,), "torque_b_nm":
//! (3,) optional, "mode": name optional}` (mixed use: no `mode`, and `None` keeps the built-in
//! law's command). The run holds the GIL (the callback runs in it every cycle). An exception raised by
//! the callable, or a return of the wrong type, shape or a non-finite value, ends the run: the loop
//! finishes the MCAP log, and the original exception is raised again with a note giving the simulated
//! time (a bad return raises `InputError` naming what was expected).

use crate::errors::{input_error, scenario_field_error, simulation_error};
use crate::sim::{load_as, series_dict};
use adcs_core::modes::Mode;
use adcs_sim::fsw::{
    ControlLaw, FlightIn, FlightOut, FlightSoftware, FswError, LawCommand, WithLaw,
};
use adcs_sim::run::{RunError, RunOptions, run_with};
use adcs_sim::scenario::{FswKind, FswTarget, Scenario};
use adcs_sim::summary::mode_name;
use nalgebra::Vector3;
use numpy::{PyArray1, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;

const MODES: [Mode; 5] = [
    Mode::Safe,
    Mode::Detumble,
    Mode::SunAcquisition,
    Mode::SunPointing,
    Mode::TargetTracking,
];

/// What the built-in cycle reported this cycle (mixed use only).
#[derive(Clone)]
struct Builtin {
    mode: Mode,
    q_est_ib: [f64; 4],
    omega_est_b_rad_s: [f64; 3],
    bias_est_b_rad_s: [f64; 3],
    attitude_valid: bool,
    dipole_b_am2: [f64; 3],
    torque_b_nm: [f64; 3],
}

fn a3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// One flight cycle's inputs, as the Python flight software gets them (body frame `_b`, inertial GCRF
/// `_i`, SI units). The arrays are new `float64` copies made when read.
#[pyclass(module = "adcs.sim", frozen, name = "FlightInput")]
pub struct FlightInput {
    /// Cycle start, s since the run's start (simulated time).
    #[pyo3(get)]
    t_s: f64,
    mag_b_t: [f64; 3],
    gyro_b_rad_s: [f64; 3],
    css_currents: Vec<f64>,
    r_i_m: [f64; 3],
    v_i_m_s: [f64; 3],
    rods_failed: [bool; 3],
    truth: Option<([f64; 4], [f64; 3])>,
    builtin: Option<Builtin>,
}

impl FlightInput {
    fn new(i: &FlightIn<'_>, builtin: Option<Builtin>) -> Self {
        Self {
            t_s: i.t_s,
            mag_b_t: a3(&i.mag_b_t),
            gyro_b_rad_s: a3(&i.gyro_b),
            css_currents: i.css_currents.to_vec(),
            r_i_m: a3(&i.r_i),
            v_i_m_s: a3(&i.v_i),
            rods_failed: i.rods_failed,
            truth: i.truth.map(|(q, w)| ([q.w, q.i, q.j, q.k], a3(&w))),
            builtin,
        }
    }
}

#[pymethods]
impl FlightInput {
    /// Magnetometer sample, body frame, T, shape (3,).
    #[getter]
    fn mag_b_t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.mag_b_t)
    }

    /// Gyro sample (mean rate over the previous cycle), body frame, rad/s, shape (3,).
    #[getter]
    fn gyro_b_rad_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.gyro_b_rad_s)
    }

    /// Coarse-sun-sensor photocurrents, one per sensor, normalised (1 = full Sun on the normal).
    #[getter]
    fn css_currents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.css_currents)
    }

    /// GNSS position, inertial, m, shape (3,).
    #[getter]
    fn r_i_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.r_i_m)
    }

    /// GNSS velocity, inertial, m/s, shape (3,).
    #[getter]
    fn v_i_m_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.v_i_m_s)
    }

    /// Rods the failure injection reports failed (x, y, z), bool, shape (3,).
    #[getter]
    fn rods_failed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_slice(py, &self.rods_failed)
    }

    /// With `fsw.knowledge = "perfect"`: the true attitude body → inertial, wxyz, shape (4,); else None.
    #[getter]
    fn q_ib_true<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.truth.map(|(q, _)| PyArray1::from_slice(py, &q))
    }

    /// With `fsw.knowledge = "perfect"`: the true body rate, body frame, rad/s, (3,); else None.
    #[getter]
    fn omega_ib_b_true_rad_s<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.truth.map(|(_, w)| PyArray1::from_slice(py, &w))
    }

    /// Mixed use (`law=`): the built-in mode manager's mode name (`"detumble"`, ...); else None.
    #[getter]
    fn mode(&self) -> Option<&'static str> {
        self.builtin.as_ref().map(|b| mode_name(b.mode))
    }

    /// Mixed use: the built-in estimate of the attitude body → inertial, wxyz, (4,); else None.
    #[getter]
    fn q_est_ib<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.builtin
            .as_ref()
            .map(|b| PyArray1::from_slice(py, &b.q_est_ib))
    }

    /// Mixed use: the built-in estimate of the body rate, body frame, rad/s, (3,); else None.
    #[getter]
    fn omega_est_b_rad_s<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.builtin
            .as_ref()
            .map(|b| PyArray1::from_slice(py, &b.omega_est_b_rad_s))
    }

    /// Mixed use: the built-in estimate of the gyro bias, body frame, rad/s, (3,); else None.
    #[getter]
    fn bias_est_b_rad_s<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.builtin
            .as_ref()
            .map(|b| PyArray1::from_slice(py, &b.bias_est_b_rad_s))
    }

    /// Mixed use: whether `q_est_ib` is an attitude estimate (False before the first fix); else None.
    #[getter]
    fn attitude_valid(&self) -> Option<bool> {
        self.builtin.as_ref().map(|b| b.attitude_valid)
    }

    /// Mixed use: the built-in law's dipole command, body frame, A·m², (3,); else None.
    #[getter]
    fn builtin_dipole_b_am2<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.builtin
            .as_ref()
            .map(|b| PyArray1::from_slice(py, &b.dipole_b_am2))
    }

    /// Mixed use: the built-in law's torque demand, body frame, N·m, (3,); else None.
    #[getter]
    fn builtin_torque_b_nm<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.builtin
            .as_ref()
            .map(|b| PyArray1::from_slice(py, &b.torque_b_nm))
    }

    fn __repr__(&self) -> String {
        format!(
            "FlightInput(t_s={}, mag_b_t={:?}, mode={:?})",
            self.t_s,
            self.mag_b_t,
            self.builtin.as_ref().map(|b| mode_name(b.mode))
        )
    }
}

/// The command a callback returned.
struct Command {
    dipole_b_am2: Vector3<f64>,
    torque_b_nm: Vector3<f64>,
    mode: Option<Mode>,
}

const EXPECTED_FULL: &str = "expected a (3,) dipole_b_am2 (A·m², body frame) or a dict with \
     `dipole_b_am2` (3,) A·m² and optionally `torque_b_nm` (3,) N·m and `mode` (a mode name)";
const EXPECTED_LAW: &str = "expected a (3,) dipole_b_am2 (A·m², body frame), a dict with \
     `dipole_b_am2` (3,) A·m² and optionally `torque_b_nm` (3,) N·m, or None to fly the built-in law's \
     command";

fn describe(obj: &Bound<'_, PyAny>) -> String {
    let ty = obj
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string());
    let r = obj
        .repr()
        .map_or_else(|_| "?".to_owned(), |r| r.to_string());
    let r = if r.chars().count() > 80 {
        format!("{}...", r.chars().take(80).collect::<String>())
    } else {
        r
    };
    format!("{ty} {r}")
}

/// One element of a returned list or tuple as a float: a Python or numpy real number, not a bool.
fn real_element(x: &Bound<'_, PyAny>) -> Option<f64> {
    if x.is_instance_of::<PyBool>() {
        return None;
    }
    if x.is_instance_of::<PyFloat>() || x.is_instance_of::<PyInt>() {
        return x.extract::<f64>().ok();
    }
    None
}

/// Three real numbers from the callback's return (`name` names the field): a float or integer numpy
/// array of shape (3,), or a list/tuple of three real numbers. Strings, bools, complex numbers, dates
/// and objects are refused (numpy's cast would read `"0"` as 0, `True` as 1 and drop an imaginary
/// part).
fn real3(obj: &Bound<'_, PyAny>, name: &str, unit: &str) -> Result<[f64; 3], String> {
    let wrong = |what: String| {
        format!(
            "`{name}` = {}: {what}; allowed: 3 real numbers (float or int, not bool, complex or str), \
             {unit}",
            describe(obj)
        )
    };
    // A masked array is an ndarray whose data under the mask is not a value: refused rather than flown.
    if obj
        .get_type()
        .name()
        .is_ok_and(|n| n.to_cow().is_ok_and(|s| s == "MaskedArray"))
    {
        return Err(wrong(
            "a masked array (its masked entries are not values)".to_owned(),
        ));
    }
    if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        let ro = a.try_readonly().map_err(|e| wrong(e.to_string()))?;
        let v = ro.as_array();
        let mut it = v.iter().copied();
        return match (it.next(), it.next(), it.next(), it.next()) {
            (Some(x), Some(y), Some(z), None) => Ok([x, y, z]),
            _ => Err(wrong(format!("shape ({},)", v.len()))),
        };
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let n = obj.len().unwrap_or(0);
        if n == 3 {
            let v: Vec<Option<f64>> = (0..3)
                .map(|i| obj.get_item(i).ok().and_then(|x| real_element(&x)))
                .collect();
            if let [Some(x), Some(y), Some(z)] = v[..] {
                return Ok([x, y, z]);
            }
            // An element that is not a Python number (a numpy scalar): its own dtype must be a real
            // number's, since numpy would turn `[np.True_, 0, 0]` into an integer array.
            let np = obj.py().import("numpy").map_err(|e| wrong(e.to_string()))?;
            for (i, x) in v.iter().enumerate() {
                if x.is_some() {
                    continue;
                }
                let kind = obj
                    .get_item(i)
                    .and_then(|e| np.getattr("asarray")?.call1((e,)))
                    .and_then(|a| a.getattr("dtype")?.getattr("kind")?.extract::<String>())
                    .map_err(|e| wrong(e.to_string()))?;
                let k = kind.chars().next().unwrap_or('O');
                if !"iuf".contains(k) {
                    return Err(wrong(format!(
                        "element {i} holds {}",
                        crate::arrays::kind_name(k)
                    )));
                }
            }
        }
    }
    // numpy arrays of another dtype, numpy scalars in a list, other sequences: through numpy with the
    // dtype checked (no bool).
    if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBytes>() {
        return Err(wrong("a string".to_owned()));
    }
    let py = obj.py();
    let np = py.import("numpy").map_err(|e| wrong(e.to_string()))?;
    let raw = np
        .getattr("asarray")
        .and_then(|f| f.call1((obj,)))
        .map_err(|e| wrong(format!("not an array ({e})")))?;
    let raw = raw
        .cast_into::<PyUntypedArray>()
        .map_err(|e| wrong(e.to_string()))?;
    let kind = char::from(raw.dtype().kind());
    if !"iuf".contains(kind) {
        return Err(wrong(format!("holds {}", crate::arrays::kind_name(kind))));
    }
    if raw.shape() != [3] {
        return Err(wrong(format!(
            "shape {}",
            crate::arrays::shape_str(raw.shape())
        )));
    }
    let a = crate::arrays::to_f64_array(raw.as_any(), name).map_err(|e| wrong(e.to_string()))?;
    let ro = a.try_readonly().map_err(|e| wrong(e.to_string()))?;
    let v = ro.as_array();
    let mut it = v.iter().copied();
    match (it.next(), it.next(), it.next()) {
        (Some(x), Some(y), Some(z)) => Ok([x, y, z]),
        _ => Err(wrong("not 3 numbers".to_owned())),
    }
}

/// Three finite numbers, or the message saying what was wrong with `name`.
fn finite3(obj: &Bound<'_, PyAny>, name: &str, unit: &str) -> Result<Vector3<f64>, String> {
    let v = real3(obj, name, unit)?;
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::new(v[0], v[1], v[2]))
    } else {
        Err(format!(
            "`{name}` = {v:?} is not finite: expected 3 finite numbers, {unit}"
        ))
    }
}

fn parse_mode(obj: &Bound<'_, PyAny>) -> Result<Mode, String> {
    let names = || {
        MODES
            .iter()
            .map(|m| format!("{:?}", mode_name(*m)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Ok(s) = obj.cast::<PyString>() {
        let s = s.to_string();
        return MODES
            .iter()
            .find(|m| mode_name(**m) == s)
            .copied()
            .ok_or_else(|| format!("`mode` = {s:?}: expected one of {}", names()));
    }
    Err(format!(
        "`mode` = {}: expected a mode name (str), one of {}",
        describe(obj),
        names()
    ))
}

/// The callback's return as a command (`Ok(None)`: keep the built-in law's, mixed use only), or the
/// message naming what was expected.
fn parse_return(
    ret: &Bound<'_, PyAny>,
    mixed: bool,
    torque_actuator: bool,
) -> Result<Option<Command>, String> {
    let expected = if mixed { EXPECTED_LAW } else { EXPECTED_FULL };
    if ret.is_none() {
        return if mixed {
            Ok(None)
        } else {
            Err(format!("returned None; {expected}"))
        };
    }
    let Ok(d) = ret.cast::<PyDict>() else {
        return finite3(ret, "dipole_b_am2", "A·m²")
            .map(|m| {
                Some(Command {
                    dipole_b_am2: m,
                    torque_b_nm: Vector3::zeros(),
                    mode: None,
                })
            })
            .map_err(|e| format!("returned {e}; {expected}"));
    };
    let allowed: &[&str] = if mixed {
        &["dipole_b_am2", "torque_b_nm"]
    } else {
        &["dipole_b_am2", "torque_b_nm", "mode"]
    };
    for (k, _) in d.iter() {
        let key = k.to_string();
        if !allowed.contains(&key.as_str()) {
            return Err(format!(
                "returned a dict with key {key:?}; allowed keys: {}{}",
                allowed.join(", "),
                if mixed && key == "mode" {
                    " (with law= the built-in mode manager sets the mode)"
                } else {
                    ""
                }
            ));
        }
    }
    let get = |k: &str| d.get_item(k).ok().flatten().filter(|v| !v.is_none());
    let dipole = get("dipole_b_am2")
        .ok_or_else(|| format!("returned a dict without `dipole_b_am2`; {expected}"))?;
    let dipole_b_am2 =
        finite3(&dipole, "dipole_b_am2", "A·m²").map_err(|e| format!("returned {e}"))?;
    let torque_b_nm = match get("torque_b_nm") {
        Some(t) => finite3(&t, "torque_b_nm", "N·m").map_err(|e| format!("returned {e}"))?,
        None => Vector3::zeros(),
    };
    if !torque_actuator && torque_b_nm != Vector3::zeros() {
        return Err(format!(
            "returned `torque_b_nm` = {:?} N·m, but the scenario has no torque actuator \
             (actuators.torque_limit_nm is not set), so it would not be applied; allowed: zeros or no \
             `torque_b_nm`, or set actuators.torque_limit_nm",
            [torque_b_nm.x, torque_b_nm.y, torque_b_nm.z]
        ));
    }
    let mode = get("mode")
        .map(|m| parse_mode(&m))
        .transpose()
        .map_err(|e| format!("returned {e}"))?;
    Ok(Some(Command {
        dipole_b_am2,
        torque_b_nm,
        mode,
    }))
}

/// The Python callable and the first error it raised (re-raised after the run).
struct PyCallback<'py> {
    f: Bound<'py, PyAny>,
    name: String,
    error: Option<PyErr>,
    /// The scenario has a torque actuator (`actuators.torque_limit_nm`): a torque command is flown.
    torque_actuator: bool,
}

impl<'py> PyCallback<'py> {
    fn new(f: Bound<'py, PyAny>, torque_actuator: bool) -> Self {
        let qual = f
            .getattr("__qualname__")
            .ok()
            .map(|q| q.to_string())
            .unwrap_or_else(|| describe(&f));
        Self {
            f,
            name: format!("python {qual}"),
            error: None,
            torque_actuator,
        }
    }

    /// Calls the callable on the cycle's input and parses its return.
    fn call(
        &mut self,
        i: &FlightIn<'_>,
        builtin: Option<Builtin>,
    ) -> Result<Option<Command>, FswError> {
        let py = self.f.py();
        let mixed = builtin.is_some();
        let result = Bound::new(py, FlightInput::new(i, builtin))
            .and_then(|inp| self.f.call1((inp,)))
            .and_then(|ret| {
                parse_return(&ret, mixed, self.torque_actuator)
                    .map_err(|e| input_error(py, format!("the flight software callback {e}")))
            });
        result.map_err(|e| {
            let msg = e.to_string();
            self.error = Some(e);
            FswError::new(msg)
        })
    }
}

/// The whole flight side in Python.
struct PyFsw<'py>(PyCallback<'py>);

impl FlightSoftware for PyFsw<'_> {
    fn name(&self) -> &str {
        &self.0.name
    }

    fn step(&mut self, i: &FlightIn<'_>) -> Result<FlightOut, FswError> {
        let c = self
            .0
            .call(i, None)?
            .ok_or_else(|| FswError::new("returned None"))?;
        let mut out = FlightOut::command(c.dipole_b_am2, c.torque_b_nm);
        if let Some(m) = c.mode {
            out.mode = m;
        }
        Ok(out)
    }
}

/// Only the law in Python, inside the built-in cycle.
struct PyLaw<'py>(PyCallback<'py>);

impl ControlLaw for PyLaw<'_> {
    fn name(&self) -> &str {
        &self.0.name
    }

    fn command(&mut self, i: &FlightIn<'_>, cycle: &FlightOut) -> Result<LawCommand, FswError> {
        let q = &cycle.q_est;
        let b = Builtin {
            mode: cycle.mode,
            q_est_ib: [q.w, q.i, q.j, q.k],
            omega_est_b_rad_s: a3(&cycle.omega_est),
            bias_est_b_rad_s: a3(&cycle.bias_est),
            attitude_valid: cycle.attitude_valid,
            dipole_b_am2: a3(&cycle.dipole_b_am2),
            torque_b_nm: a3(&cycle.torque_b_nm),
        };
        Ok(match self.0.call(i, Some(b))? {
            None => LawCommand::Builtin,
            Some(c) => LawCommand::Command {
                dipole_b_am2: c.dipole_b_am2,
                torque_b_nm: c.torque_b_nm,
            },
        })
    }
}

/// The exception the callback raised (or its bad return's `InputError`) with a note giving the
/// simulated time and the finished log; other run errors as `SimulationError`.
fn run_error(py: Python<'_>, e: RunError, pending: Option<PyErr>, out: Option<&PathBuf>) -> PyErr {
    match (e, pending) {
        (RunError::Fsw { t_s, .. }, Some(err)) => {
            let log = out.map_or_else(String::new, |p| {
                format!(
                    "; the MCAP log {} is finished up to that cycle",
                    p.display()
                )
            });
            let note = format!(
                "raised in the flight software callback of adcs.simulate at simulated t = {t_s} s: \
                 the run ended there{log}"
            );
            // `add_note` is Python 3.11+; on older interpreters the exception goes up unannotated.
            let _ = err.value(py).call_method1("add_note", (note,));
            err
        }
        (e, _) => simulation_error(py, e.to_string()),
    }
}

/// Refuses a scenario whose `fsw.kind` or `fsw.target` names another flight software than the
/// callback `arg` (`fsw` or `law`) would replace: the built-in cycle on the host.
fn check_fsw_spec(py: Python<'_>, sc: &Scenario, arg: &str) -> PyResult<()> {
    let what = if arg == "law" {
        "replaces the law of the built-in flight software"
    } else {
        "replaces the built-in flight software"
    };
    if sc.fsw.kind != FswKind::Builtin {
        return Err(scenario_field_error(
            py,
            format!(
                "fsw.kind = {:?} with `{arg}=`: the callback {what}, which this scenario does not fly; \
                 allowed with `{arg}=`: fsw.kind = \"builtin\" (or leave it out)",
                sc.fsw.kind.as_str()
            ),
            "fsw.kind",
        ));
    }
    if sc.fsw.target != FswTarget::Host {
        return Err(scenario_field_error(
            py,
            format!(
                "fsw.target = {:?} with `{arg}=`: a Python callback runs on the host, not in the \
                 firmware; allowed with `{arg}=`: fsw.target = \"host\" (or leave it out)",
                sc.fsw.target.as_str()
            ),
            "fsw.target",
        ));
    }
    Ok(())
}

/// Runs a scenario with a Python flight software `fsw` (a callable taking one `FlightInput`): the whole
/// flight side, or with `mixed` only the law of the built-in cycle. Returns what `sim_run` returns.
#[pyfunction]
#[pyo3(signature = (kind, text, fsw, mixed, out=None, duration_s=None, seed=None, keep_series=true))]
#[allow(clippy::too_many_arguments)]
fn sim_run_fsw<'py>(
    py: Python<'py>,
    kind: &str,
    text: &str,
    fsw: Bound<'py, PyAny>,
    mixed: bool,
    out: Option<PathBuf>,
    duration_s: Option<f64>,
    seed: Option<u64>,
    keep_series: bool,
) -> PyResult<(String, Bound<'py, PyDict>, Option<String>)> {
    if !fsw.is_callable() {
        return Err(input_error(
            py,
            format!(
                "`fsw` must be callable (one FlightInput in, the command out); got {}",
                describe(&fsw)
            ),
        ));
    }
    // A whole user flight software may fly on ideal sensors; a law inside the built-in cycle may not.
    let sc = load_as(py, kind, text, !mixed)?;
    check_fsw_spec(py, &sc, if mixed { "law" } else { "fsw" })?;
    crate::sim::numpy_ready(py)?;
    let out = out.map(|p| {
        if p.is_dir() {
            p.join(format!("{}.mcap", sc.name))
        } else {
            p
        }
    });
    let opts = RunOptions {
        out: out.clone(),
        duration_s,
        seed,
        keep_series,
        ..RunOptions::default()
    };
    let cb = PyCallback::new(fsw, sc.actuators.torque_limit_nm.is_some());
    let (r, pending) = if mixed {
        let mut f =
            WithLaw::new(&sc, PyLaw(cb)).map_err(|e| simulation_error(py, e.to_string()))?;
        let r = run_with(&sc, &opts, &mut f);
        (r, f.into_law().0.error)
    } else {
        let mut f = PyFsw(cb);
        let r = run_with(&sc, &opts, &mut f);
        (r, f.0.error)
    };
    let r = r.map_err(|e| run_error(py, e, pending, out.as_ref()))?;
    let summary =
        serde_json::to_string(&r.summary).map_err(|e| simulation_error(py, e.to_string()))?;
    let mcap = r.mcap.map(|p| p.display().to_string());
    Ok((summary, series_dict(py, r.series)?, mcap))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<FlightInput>()?;
    m.add_function(wrap_pyfunction!(sim_run_fsw, m)?)?;
    Ok(())
}
