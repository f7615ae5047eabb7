//! Seed A design analyses from Python (`adcs.analysis`): Table 5 resonance relations and the critical spin
//! (A-u10) (DIGEST A.8), the resonance-passage detector, the Monte Carlo distribution of the maximum axis
//! deviation with DKW bands and the design-parameter nomogram (A.7), and the ballistic-coefficient history
//! of a TLE file (A.9). The GIL is released during the Monte Carlo and the history integration.

use crate::errors::{config_error, input_error};
use adcs_sim::analysis::probabilistic::{
    DesignParameter, DeviationConfig, Nomogram, RateComponent, Stabilisation, deviation_samples,
    ecdf_band,
};
use adcs_sim::analysis::resonance::{
    Cause, M_NK, Precession, SatClass, active_relations, critical_spin_rad_s, omega_a_rad_s,
};
use adcs_sim::analysis::resonance_detect::{
    DetectorConfig, SpinDecayRun, find_passages, window_stats,
};
use adcs_sim::analysis::tle_history::{
    BoxShape, EstimatorConfig, ballistic_history, max_min_ratio, parse_tle_text, regime,
};
use adcs_sim::environment::atmosphere::Atmosphere;
use adcs_sim::environment::atmosphere::exponential::Exponential;
use adcs_sim::environment::atmosphere::us1976::Us1976;
use adcs_sim::torques::aero_box::BoxAero;
use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn precession_of(py: Python<'_>, s: &str) -> PyResult<Precession> {
    match s {
        "direct" => Ok(Precession::Direct),
        "reverse" => Ok(Precession::Reverse),
        o => Err(input_error(
            py,
            format!("`precession` must be \"direct\" or \"reverse\", not {o:?}"),
        )),
    }
}

fn precession_name(p: Precession) -> &'static str {
    match p {
        Precession::Direct => "direct",
        Precession::Reverse => "reverse",
    }
}

fn atmosphere_of(py: Python<'_>, s: &str) -> PyResult<Box<dyn Atmosphere>> {
    match s {
        "us1976" => Ok(Box::new(Us1976)),
        "exponential" => Ok(Box::new(Exponential)),
        o => Err(input_error(
            py,
            format!("`atmosphere` must be \"us1976\" or \"exponential\", not {o:?}"),
        )),
    }
}

/// (A-u10); see `adcs.analysis.critical_spin`.
#[pyfunction]
#[pyo3(signature = (k_res, precession, jx_kgm2, jn_kgm2, s_x_m2, dx_m, altitude_m=None, q_pa=None, c0=2.2, m_nk=M_NK))]
#[allow(clippy::too_many_arguments)]
fn analysis_critical_spin(
    py: Python<'_>,
    k_res: f64,
    precession: &str,
    jx_kgm2: f64,
    jn_kgm2: f64,
    s_x_m2: f64,
    dx_m: f64,
    altitude_m: Option<f64>,
    q_pa: Option<f64>,
    c0: f64,
    m_nk: f64,
) -> PyResult<Option<f64>> {
    let prec = precession_of(py, precession)?;
    let q = match (altitude_m, q_pa) {
        (None, Some(q)) => q,
        (Some(h), None) => {
            if !(h.is_finite() && h > 0.0 && h <= 1e6) {
                return Err(input_error(py, "`altitude_m` must be in (0, 1e6] m"));
            }
            let v2 = adcs_sim::orbit::MU_EARTH_M3_S2 / (adcs_sim::orbit::R_EARTH_M + h);
            0.5 * Us1976.density_at_altitude(h) * v2
        }
        _ => {
            return Err(input_error(
                py,
                "give exactly one of `altitude_m` (US-1976 dynamic pressure) and `q_pa`",
            ));
        }
    };
    if !(jn_kgm2 > 0.0 && jn_kgm2.is_finite()) {
        return Err(input_error(py, "`jn_kgm2` must be finite and > 0 (kg m^2)"));
    }
    let wa = omega_a_rad_s(c0, s_x_m2, q, dx_m, jn_kgm2, m_nk)
        .map_err(|e| config_error(py, "critical_spin", e))?;
    critical_spin_rad_s(k_res, prec, jx_kgm2 / jn_kgm2, wa)
        .map_err(|e| config_error(py, "critical_spin", e))
}

/// Table 5 relations active for the asymmetries; see `adcs.analysis.resonance_relations`.
#[pyfunction]
#[pyo3(signature = (asymmetries, sat_class="square"))]
fn analysis_resonance_relations<'py>(
    py: Python<'py>,
    asymmetries: Vec<String>,
    sat_class: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let class = match sat_class {
        "square" => SatClass::Square,
        "three_different" => SatClass::ThreeDifferent,
        o => {
            return Err(input_error(
                py,
                format!(
                    "`sat_class` must be \"square\" (1U-3U, 12U) or \"three_different\" (6U), not {o:?}"
                ),
            ));
        }
    };
    let present = asymmetries
        .iter()
        .map(|s| Cause::parse(s).map_err(|e| input_error(py, format!("`asymmetries`: {e}"))))
        .collect::<PyResult<Vec<_>>>()?;
    let rel = active_relations(&present, class);
    let d = PyDict::new(py);
    d.set_item(
        "k_res",
        PyArray1::from_vec(py, rel.iter().map(|r| r.k_res).collect()),
    )?;
    d.set_item(
        "precession",
        rel.iter()
            .map(|r| precession_name(r.precession))
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "causes",
        rel.iter()
            .map(|r| {
                r.causes
                    .iter()
                    .map(|c| c.name())
                    .collect::<Vec<_>>()
                    .join(",")
            })
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// Passage detector; see `adcs.analysis.find_resonance_passages`.
#[pyfunction]
#[pyo3(signature = (t_s, alpha_rad, phi_rad, spin_rad_s, window_s, jump_ratio=2.0, lookback=3, amplitude_floor_rad=0.0017453292519943296))]
#[allow(clippy::too_many_arguments)]
fn analysis_find_resonance_passages<'py>(
    py: Python<'py>,
    t_s: Vec<f64>,
    alpha_rad: Vec<f64>,
    phi_rad: Vec<f64>,
    spin_rad_s: Vec<f64>,
    window_s: f64,
    jump_ratio: f64,
    lookback: usize,
    amplitude_floor_rad: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = DetectorConfig::new(window_s, jump_ratio, lookback, amplitude_floor_rad)
        .map_err(|e| config_error(py, "find_resonance_passages", e))?;
    let w = window_stats(&t_s, &alpha_rad, &phi_rad, &spin_rad_s, window_s)
        .map_err(|e| config_error(py, "find_resonance_passages", e))?;
    let p = find_passages(&w, &cfg);
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&adcs_sim::analysis::resonance_detect::WindowStats) -> f64| {
        w.iter().map(f).collect::<Vec<f64>>()
    };
    d.set_item("window_t_s", PyArray1::from_vec(py, col(&|x| x.t_mid_s)))?;
    d.set_item(
        "window_amplitude_rad",
        PyArray1::from_vec(py, col(&|x| x.amplitude_rad)),
    )?;
    d.set_item(
        "window_swing_rad",
        PyArray1::from_vec(py, col(&|x| x.swing_rad)),
    )?;
    d.set_item(
        "window_omega_tilde_rad_s",
        PyArray1::from_vec(py, col(&|x| x.omega_tilde_rad_s)),
    )?;
    d.set_item(
        "window_lambda_rad_s",
        PyArray1::from_vec(py, col(&|x| x.lambda_rad_s)),
    )?;
    d.set_item(
        "window_spin_rad_s",
        PyArray1::from_vec(py, col(&|x| x.spin_rad_s)),
    )?;
    d.set_item(
        "passage_t_s",
        PyArray1::from_vec(py, p.iter().map(|x| x.t_s).collect()),
    )?;
    d.set_item(
        "passage_spin_rad_s",
        PyArray1::from_vec(py, p.iter().map(|x| x.spin_rad_s).collect()),
    )?;
    d.set_item(
        "passage_lambda_over_omega",
        PyArray1::from_vec(py, p.iter().map(|x| x.lambda_over_omega).collect()),
    )?;
    d.set_item(
        "passage_amplitude_before_rad",
        PyArray1::from_vec(py, p.iter().map(|x| x.amplitude_before_rad).collect()),
    )?;
    d.set_item(
        "passage_amplitude_after_rad",
        PyArray1::from_vec(py, p.iter().map(|x| x.amplitude_after_rad).collect()),
    )?;
    d.set_item(
        "passage_nearest_k_res",
        PyArray1::from_vec(py, p.iter().map(|x| x.nearest_k_res).collect()),
    )?;
    Ok(d)
}

fn rate_of(py: Python<'_>, kind: &str, value: f64) -> PyResult<RateComponent> {
    match kind {
        "zero" => Ok(RateComponent::Zero),
        "uniform" => Ok(RateComponent::Uniform { max_rad_s: value }),
        "rayleigh" => Ok(RateComponent::Rayleigh { sigma_rad_s: value }),
        o => Err(input_error(
            py,
            format!("`rates` kinds must be \"zero\", \"uniform\" or \"rayleigh\", not {o:?}"),
        )),
    }
}

#[allow(clippy::too_many_arguments)]
fn deviation_config(
    py: Python<'_>,
    stabilisation: &str,
    inertia_kgm2: [f64; 3],
    edges_m: [f64; 3],
    cp_offset_b_m: [f64; 3],
    density_kg_m3: f64,
    altitude_m: f64,
    rates: Vec<(String, f64)>,
    window_s: f64,
    dt_s: f64,
    c0: f64,
) -> PyResult<DeviationConfig> {
    let stab = match stabilisation {
        "aerodynamic" => Stabilisation::Aerodynamic,
        "gravitational" => Stabilisation::Gravitational,
        o => {
            return Err(input_error(
                py,
                format!("`stabilisation` must be \"aerodynamic\" or \"gravitational\", not {o:?}"),
            ));
        }
    };
    if rates.len() != 3 {
        return Err(input_error(
            py,
            "`rates` must be three (kind, value) pairs, body x, y, z",
        ));
    }
    let mut r = [RateComponent::Zero; 3];
    for (slot, (k, v)) in r.iter_mut().zip(rates.iter()) {
        *slot = rate_of(py, k, *v)?;
    }
    let [lx, ly, lz] = edges_m;
    let aero = BoxAero::new(lx, ly, lz, c0, Vector3::from(cp_offset_b_m))
        .map_err(|e| config_error(py, "deviation_distribution", e))?;
    let cfg = DeviationConfig {
        stabilisation: stab,
        inertia_kgm2,
        aero,
        density_kg_m3,
        altitude_m,
        rates: r,
        window_s,
        dt_s,
    };
    cfg.validate()
        .map_err(|e| config_error(py, "deviation_distribution", e))?;
    Ok(cfg)
}

/// Monte Carlo of the maximum deviation; see `adcs.analysis.deviation_distribution`.
#[pyfunction]
#[pyo3(signature = (stabilisation, inertia_kgm2, edges_m, cp_offset_b_m, density_kg_m3, altitude_m, rates, window_s, dt_s, runs, seed, x_rad, confidence=0.95, c0=2.2))]
#[allow(clippy::too_many_arguments)]
fn analysis_deviation_distribution<'py>(
    py: Python<'py>,
    stabilisation: &str,
    inertia_kgm2: [f64; 3],
    edges_m: [f64; 3],
    cp_offset_b_m: [f64; 3],
    density_kg_m3: f64,
    altitude_m: f64,
    rates: Vec<(String, f64)>,
    window_s: f64,
    dt_s: f64,
    runs: usize,
    seed: u64,
    x_rad: Vec<f64>,
    confidence: f64,
    c0: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = deviation_config(
        py,
        stabilisation,
        inertia_kgm2,
        edges_m,
        cp_offset_b_m,
        density_kg_m3,
        altitude_m,
        rates,
        window_s,
        dt_s,
        c0,
    )?;
    let s = py
        .detach(|| deviation_samples(&cfg, runs, seed))
        .map_err(|e| config_error(py, "deviation_distribution", e))?;
    // No points given: 50 from 0 to the largest finite sample.
    let x_rad = if x_rad.is_empty() {
        let top = s
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0_f64, f64::max);
        (0..50).map(|k| top * f64::from(k) / 49.0).collect()
    } else {
        x_rad
    };
    let band = ecdf_band(&s, &x_rad, confidence)
        .map_err(|e| config_error(py, "deviation_distribution", e))?;
    let d = PyDict::new(py);
    d.set_item("samples_rad", PyArray1::from_vec(py, s))?;
    d.set_item("x_rad", PyArray1::from_vec(py, x_rad))?;
    d.set_item(
        "ecdf",
        PyArray1::from_vec(py, band.iter().map(|b| b.0).collect()),
    )?;
    d.set_item(
        "lower",
        PyArray1::from_vec(py, band.iter().map(|b| b.1).collect()),
    )?;
    d.set_item(
        "upper",
        PyArray1::from_vec(py, band.iter().map(|b| b.2).collect()),
    )?;
    Ok(d)
}

/// Nomogram and the required design value; see `adcs.analysis.required_margin`.
#[pyfunction]
#[pyo3(signature = (stabilisation, inertia_kgm2, edges_m, cp_offset_b_m, density_kg_m3, altitude_m, rates, window_s, dt_s, runs, seed, parameter, values, probability, admissible_rad, levels, c0=2.2))]
#[allow(clippy::too_many_arguments)]
fn analysis_required_margin<'py>(
    py: Python<'py>,
    stabilisation: &str,
    inertia_kgm2: [f64; 3],
    edges_m: [f64; 3],
    cp_offset_b_m: [f64; 3],
    density_kg_m3: f64,
    altitude_m: f64,
    rates: Vec<(String, f64)>,
    window_s: f64,
    dt_s: f64,
    runs: usize,
    seed: u64,
    parameter: &str,
    values: Vec<f64>,
    probability: f64,
    admissible_rad: f64,
    levels: Vec<f64>,
    c0: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = deviation_config(
        py,
        stabilisation,
        inertia_kgm2,
        edges_m,
        cp_offset_b_m,
        density_kg_m3,
        altitude_m,
        rates,
        window_s,
        dt_s,
        c0,
    )?;
    let p = match parameter {
        "static_margin" => DesignParameter::StaticMarginM,
        "inertia_ratio" => DesignParameter::InertiaRatio,
        o => {
            return Err(input_error(
                py,
                format!("`parameter` must be \"static_margin\" or \"inertia_ratio\", not {o:?}"),
            ));
        }
    };
    if !(probability > 0.0 && probability <= 1.0) {
        return Err(input_error(py, "`probability` must be in (0, 1]"));
    }
    if !(admissible_rad > 0.0 && admissible_rad.is_finite()) {
        return Err(input_error(
            py,
            "`admissible_rad` must be finite and > 0 (rad)",
        ));
    }
    if levels.iter().any(|l| !(*l > 0.0 && *l <= 1.0)) {
        return Err(input_error(py, "`levels` must all be in (0, 1]"));
    }
    let nomo = py
        .detach(|| Nomogram::compute(&cfg, p, &values, runs, seed))
        .map_err(|e| config_error(py, "required_margin", e))?;
    let d = PyDict::new(py);
    d.set_item("required", nomo.required(probability, admissible_rad))?;
    d.set_item("values", PyArray1::from_vec(py, nomo.values.clone()))?;
    d.set_item(
        "probability",
        PyArray1::from_vec(py, nomo.probability(admissible_rad)),
    )?;
    d.set_item("levels", PyArray1::from_vec(py, levels.clone()))?;
    let curves: Vec<Vec<f64>> = levels.iter().map(|l| nomo.curve(*l)).collect();
    d.set_item("curves_rad", curves)?;
    Ok(d)
}

/// Ballistic-coefficient history of TLE text; see `adcs.analysis.ballistic_history`.
#[pyfunction]
#[pyo3(signature = (text, mass_kg, edges_m, c_d=2.2, min_interval_s=43200.0, points_per_rev=72, atmosphere="us1976"))]
#[allow(clippy::too_many_arguments)]
fn analysis_ballistic_history<'py>(
    py: Python<'py>,
    text: &str,
    mass_kg: f64,
    edges_m: [f64; 3],
    c_d: f64,
    min_interval_s: f64,
    points_per_rev: usize,
    atmosphere: &str,
) -> PyResult<Bound<'py, PyDict>> {
    if !(mass_kg > 0.0 && mass_kg.is_finite()) {
        return Err(input_error(py, "`mass_kg` must be finite and > 0 (kg)"));
    }
    if !(c_d > 0.0 && c_d.is_finite()) {
        return Err(input_error(py, "`c_d` must be finite and > 0"));
    }
    if edges_m.iter().any(|e| !(*e > 0.0 && e.is_finite())) {
        return Err(input_error(
            py,
            "`edges_m` must be three finite lengths > 0 (m)",
        ));
    }
    let atm = atmosphere_of(py, atmosphere)?;
    let sets = parse_tle_text(text).map_err(|e| input_error(py, e.to_string()))?;
    let cfg = EstimatorConfig {
        min_interval_s,
        points_per_rev,
    };
    let pts = py
        .detach(|| ballistic_history(&sets, atm.as_ref(), &cfg))
        .map_err(|e| input_error(py, e.to_string()))?;
    let shape = BoxShape {
        edges_m,
        mass_kg,
        c_d,
    };
    let t0 = sets.first().map(|s| s.epoch);
    let rel = |e: &adcs_sim::time::Epoch| t0.map_or(f64::NAN, |t| e.seconds_since(&t));
    let d = PyDict::new(py);
    d.set_item(
        "jd_utc_start",
        PyArray1::from_vec(py, pts.iter().map(|p| p.epoch_start.jd_utc()).collect()),
    )?;
    d.set_item(
        "t_start_s",
        PyArray1::from_vec(py, pts.iter().map(|p| rel(&p.epoch_start)).collect()),
    )?;
    d.set_item(
        "t_end_s",
        PyArray1::from_vec(py, pts.iter().map(|p| rel(&p.epoch_end)).collect()),
    )?;
    d.set_item(
        "mean_altitude_m",
        PyArray1::from_vec(py, pts.iter().map(|p| p.mean_altitude_m).collect()),
    )?;
    d.set_item(
        "delta_a_m",
        PyArray1::from_vec(py, pts.iter().map(|p| p.delta_a_m).collect()),
    )?;
    d.set_item(
        "ballistic_kg_m2",
        PyArray1::from_vec(py, pts.iter().map(|p| p.ballistic_kg_m2).collect()),
    )?;
    d.set_item(
        "ballistic_bstar_kg_m2",
        PyArray1::from_vec(
            py,
            pts.iter()
                .map(|p| p.ballistic_bstar_kg_m2.unwrap_or(f64::NAN))
                .collect(),
        ),
    )?;
    d.set_item(
        "regime",
        pts.iter()
            .map(|p| regime(&shape, p.ballistic_kg_m2).name())
            .collect::<Vec<_>>(),
    )?;
    d.set_item("max_min_ratio", max_min_ratio(&pts))?;
    d.set_item(
        "ballistic_stabilised_kg_m2",
        shape.ballistic_kg_m2(shape.area_stabilised_m2()),
    )?;
    d.set_item(
        "ballistic_tumbling_kg_m2",
        shape.ballistic_kg_m2(shape.area_tumbling_m2()),
    )?;
    d.set_item(
        "ballistic_broadside_kg_m2",
        shape.ballistic_kg_m2(shape.area_max_m2()),
    )?;
    Ok(d)
}

/// A passive run with a decaying spin; see `adcs.analysis.spin_decay_run`.
#[pyfunction]
#[pyo3(signature = (inertia_kgm2, edges_m, cp_offset_b_m, density_kg_m3, altitude_m, spin0_rad_s, spin_decay_s, duration_s, alpha0_rad=0.0, dt_s=1.0, sample_s=2.0, c0=2.2))]
#[allow(clippy::too_many_arguments)]
fn analysis_spin_decay_run<'py>(
    py: Python<'py>,
    inertia_kgm2: [f64; 3],
    edges_m: [f64; 3],
    cp_offset_b_m: [f64; 3],
    density_kg_m3: f64,
    altitude_m: f64,
    spin0_rad_s: f64,
    spin_decay_s: f64,
    duration_s: f64,
    alpha0_rad: f64,
    dt_s: f64,
    sample_s: f64,
    c0: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let [lx, ly, lz] = edges_m;
    let aero = BoxAero::new(lx, ly, lz, c0, Vector3::from(cp_offset_b_m))
        .map_err(|e| config_error(py, "spin_decay_run", e))?;
    let run = SpinDecayRun {
        inertia_kgm2,
        aero,
        density_kg_m3,
        altitude_m,
        spin0_rad_s,
        spin_decay_s,
        alpha0_rad,
        duration_s,
        dt_s,
        sample_s,
    };
    let s = py
        .detach(|| run.run())
        .map_err(|e| config_error(py, "spin_decay_run", e))?;
    let d = PyDict::new(py);
    d.set_item("t_s", PyArray1::from_vec(py, s.t_s))?;
    d.set_item("alpha_rad", PyArray1::from_vec(py, s.alpha_rad))?;
    d.set_item("phi_rad", PyArray1::from_vec(py, s.phi_rad))?;
    d.set_item("spin_rad_s", PyArray1::from_vec(py, s.spin_rad_s))?;
    Ok(d)
}

/// Adds the seed A design functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(analysis_critical_spin, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_resonance_relations, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_find_resonance_passages, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_deviation_distribution, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_required_margin, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_ballistic_history, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_spin_decay_run, m)?)?;
    Ok(())
}
