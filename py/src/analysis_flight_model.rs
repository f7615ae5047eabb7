//! `adcs_sim::analysis::flight_model` from Python: seed A's adaptive loop (DIGEST A.13 with A.12): the
//! flight configuration's on-board model from an identified `b` (`analysis_flight_model`) and the
//! scenario's Fourier program re-planned for its on-board model (`analysis_replan_fourier`). The GIL is
//! released while re-planning.

use crate::errors::input_error;
use adcs_sim::analysis::flight_model::{
    ReplanSettings, identified_flight_model, replan_fourier, update_flight_model,
};
use adcs_sim::analysis::identification::{N_PARAMS, Observables};
use adcs_sim::analysis::identification_study::config_for;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The scenario keys an identified `b` changes; see `adcs.analysis.update_flight_model`.
#[pyfunction]
fn analysis_flight_model<'py>(
    py: Python<'py>,
    scenario_kind: &str,
    scenario_text: &str,
    estimate: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let b: [f64; N_PARAMS] = estimate.as_slice().try_into().map_err(|_| {
        input_error(
            py,
            format!(
                "estimate has {} values; allowed {N_PARAMS} (b = [W, U, P, K] of adcs.analysis.identify)",
                estimate.len()
            ),
        )
    })?;
    if !b.iter().all(|v| v.is_finite()) || b[6] <= 0.0 || b[7] <= 0.0 {
        return Err(input_error(
            py,
            "estimate: allowed finite values with P = estimate[6:8] > 0 (inertia ratios)",
        ));
    }
    let sc = crate::sim::load(py, scenario_kind, scenario_text)?;
    let cfg = config_for(&sc, Observables::Magnetometer)
        .map_err(|e| input_error(py, format!("scenario: {e}")))?;
    let model = identified_flight_model(&b, &cfg);
    let u = update_flight_model(&sc, &model);
    let s = PyDict::new(py);
    s.set_item("inertia_kgm2", u.spacecraft.inertia_kgm2.to_vec())?;
    s.set_item(
        "truth_inertia_kgm2",
        u.spacecraft
            .truth_inertia_kgm2
            .unwrap_or(u.spacecraft.inertia_kgm2)
            .to_vec(),
    )?;
    let f = PyDict::new(py);
    f.set_item("model_cop_offset_b_m", model.cop_offset_b_m.to_vec())?;
    f.set_item("spin_axis", u.fsw.spin_axis.as_str())?;
    let d = PyDict::new(py);
    d.set_item("spacecraft", s)?;
    d.set_item("fsw", f)?;
    Ok(d)
}

/// The scenario's Fourier program re-planned for its on-board model; see `adcs.analysis.replan_fourier`.
#[pyfunction]
#[pyo3(signature = (scenario_kind, scenario_text, max_iterations=12))]
fn analysis_replan_fourier<'py>(
    py: Python<'py>,
    scenario_kind: &str,
    scenario_text: &str,
    max_iterations: usize,
) -> PyResult<Bound<'py, PyDict>> {
    if !(1..=100).contains(&max_iterations) {
        return Err(input_error(
            py,
            format!("max_iterations = {max_iterations}: allowed 1..=100"),
        ));
    }
    let sc = crate::sim::load(py, scenario_kind, scenario_text)?;
    let settings = ReplanSettings {
        max_iterations,
        ..ReplanSettings::default()
    };
    let (out, e) = py
        .detach(|| replan_fourier(&sc, &settings).map_err(|e| e.to_string()))
        .map_err(|e| input_error(py, e))?;
    let d = PyDict::new(py);
    d.set_item(
        "coefficients_nm",
        PyArray1::from_slice(py, &out.fsw.fourier_coefficients_nm),
    )?;
    d.set_item("phi_deg", e.phi_rad.to_degrees())?;
    d.set_item("omega_end_deg_s", e.omega_end_rad_s.to_degrees())?;
    d.set_item("energy_nms", e.energy_nms)?;
    d.set_item("peak_torque_nm", e.peak_torque_nm)?;
    d.set_item("cost", e.cost)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(analysis_flight_model, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_replan_fourier, m)?)?;
    Ok(())
}
