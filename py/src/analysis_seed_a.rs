//! Seed A's analyses from Python (`adcs_sim::analysis::{equilibria*, dominance}`, DIGEST A.5–A.6): every
//! relative equilibrium of a box satellite with its stability (`analysis_equilibria`), and the
//! aerodynamic/gravity dominance map of Fig. 2 (`analysis_dominance_map`). The GIL is released while the
//! solver runs.

use crate::arrays::vec3_any;
use crate::errors::{config_error, input_error};
use adcs_sim::analysis::dominance::{AtmosphereChoice, BoxSatellite, dominance_map};
use adcs_sim::analysis::equilibria_model::RelativeModel;
use adcs_sim::analysis::equilibria_solver::{SolverConfig, find_equilibria};
use adcs_sim::environment::atmosphere::us1976::Us1976;
use adcs_sim::torques::aero_box::BoxAero;
use nalgebra::{Matrix3, Vector3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = Array2::from_shape_vec((rows, cols), v).map_err(|e| input_error(py, e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// Inertia from 3 principal moments or a 3×3 matrix.
fn inertia_of(obj: &Bound<'_, PyAny>) -> PyResult<Matrix3<f64>> {
    if let Ok(m) = obj.extract::<[[f64; 3]; 3]>() {
        return Ok(Matrix3::from_fn(|r, c| {
            m.get(r)
                .and_then(|row| row.get(c))
                .copied()
                .unwrap_or(f64::NAN)
        }));
    }
    if let Ok(a) = obj.call_method0("tolist") {
        if let Ok(m) = a.extract::<[[f64; 3]; 3]>() {
            return Ok(Matrix3::from_fn(|r, c| {
                m.get(r)
                    .and_then(|row| row.get(c))
                    .copied()
                    .unwrap_or(f64::NAN)
            }));
        }
    }
    let d = vec3_any(obj, "inertia_kgm2").map_err(|_| {
        input_error(
            obj.py(),
            "`inertia_kgm2` must be 3 principal moments (shape (3,)) or a 3x3 matrix (kg m^2)",
        )
    })?;
    Ok(Matrix3::from_diagonal(&Vector3::from(d)))
}

/// Every relative equilibrium; see `adcs.analysis.equilibria`.
#[pyfunction]
#[pyo3(signature = (inertia_kgm2, dims_m, cp_offset_b_m, altitude_m, density_kg_m3=None, c0=2.2, h_internal_b_nms=None, starts=4096))]
#[allow(clippy::too_many_arguments)]
fn analysis_equilibria<'py>(
    py: Python<'py>,
    inertia_kgm2: Bound<'py, PyAny>,
    dims_m: Bound<'py, PyAny>,
    cp_offset_b_m: Bound<'py, PyAny>,
    altitude_m: f64,
    density_kg_m3: Option<f64>,
    c0: f64,
    h_internal_b_nms: Option<Bound<'py, PyAny>>,
    starts: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let j = inertia_of(&inertia_kgm2)?;
    let dims = vec3_any(&dims_m, "dims_m")?;
    let r_cp = Vector3::from(vec3_any(&cp_offset_b_m, "cp_offset_b_m")?);
    let h = match h_internal_b_nms {
        Some(h) => Vector3::from(vec3_any(&h, "h_internal_b_nms")?),
        None => Vector3::zeros(),
    };
    if !(altitude_m.is_finite() && (100e3..=2000e3).contains(&altitude_m)) {
        return Err(input_error(py, "`altitude_m` must be in [100e3, 2000e3] m"));
    }
    let rho = match density_kg_m3 {
        Some(r) => r,
        None => Us1976.density_at_altitude(altitude_m),
    };
    let [lx, ly, lz] = dims;
    let aero = BoxAero::new(lx, ly, lz, c0, r_cp).map_err(|e| config_error(py, "box", e))?;
    let m = RelativeModel::earth(j, h, aero, rho, altitude_m)
        .map_err(|e| config_error(py, "equilibria", e))?;
    let cfg = SolverConfig {
        starts,
        ..Default::default()
    };
    cfg.validate().map_err(|e| config_error(py, "solver", e))?;
    let found = py
        .detach(|| find_equilibria(&m, &cfg))
        .map_err(|e| config_error(py, "solver", e))?;
    let n = found.len();
    let mut q = Vec::with_capacity(4 * n);
    let (mut psi, mut alpha, mut phi) = (Vec::new(), Vec::new(), Vec::new());
    let (mut re, mut im) = (Vec::with_capacity(6 * n), Vec::with_capacity(6 * n));
    let (mut res, mut iso, mut sides) = (Vec::new(), Vec::new(), Vec::new());
    let mut stab: Vec<&'static str> = Vec::new();
    for e in &found {
        q.extend([e.q_ob.w, e.q_ob.i, e.q_ob.j, e.q_ob.k]);
        psi.push(e.angles.psi.to_degrees());
        alpha.push(e.angles.alpha_n.to_degrees());
        phi.push(e.angles.phi.to_degrees());
        for c in &e.stability.eigenvalues_rad_s {
            re.push(c.re);
            im.push(c.im);
        }
        res.push(e.residual_rel);
        iso.push(e.isolated);
        sides.push(e.stability.sides as u64);
        stab.push(e.stability.stability.name());
    }
    let d = PyDict::new(py);
    d.set_item("q_ob_wxyz", array2(py, n, 4, q)?)?;
    d.set_item("psi_deg", PyArray1::from_vec(py, psi))?;
    d.set_item("alpha_deg", PyArray1::from_vec(py, alpha))?;
    d.set_item("phi_deg", PyArray1::from_vec(py, phi))?;
    d.set_item("eigenvalues_re", array2(py, n, 6, re)?)?;
    d.set_item("eigenvalues_im", array2(py, n, 6, im)?)?;
    d.set_item("stability", stab)?;
    d.set_item("residual_rel", PyArray1::from_vec(py, res))?;
    d.set_item("isolated", iso)?;
    d.set_item("sides", PyArray1::from_vec(py, sides))?;
    d.set_item("w_orb_rad_s", m.w_orb_rad_s())?;
    d.set_item("density_kg_m3", rho)?;
    Ok(d)
}

/// The dominance map; see `adcs.analysis.dominance_map`.
#[pyfunction]
#[pyo3(signature = (mass_kg, dims_m, altitudes_m, margins, atmosphere="us1976", factor=10.0, c0=2.2))]
#[allow(clippy::too_many_arguments)]
fn analysis_dominance_map<'py>(
    py: Python<'py>,
    mass_kg: f64,
    dims_m: Bound<'py, PyAny>,
    altitudes_m: Vec<f64>,
    margins: Vec<f64>,
    atmosphere: &str,
    factor: f64,
    c0: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let sat = BoxSatellite {
        mass_kg,
        dims_m: Vector3::from(vec3_any(&dims_m, "dims_m")?),
        c0,
    };
    let atm = AtmosphereChoice::parse(atmosphere).ok_or_else(|| {
        input_error(
            py,
            format!(
                "`atmosphere` must be \"us1976\", \"gost4401\" (US-1976 stand-in), \"msis-low\", \"msis-mean\" or \"msis-high\", not {atmosphere:?}"
            ),
        )
    })?;
    let map = py
        .detach(|| dominance_map(&sat, atm, &altitudes_m, &margins, factor))
        .map_err(|e| config_error(py, "dominance_map", e))?;
    let (nh, nm) = (altitudes_m.len(), margins.len());
    let ratio: Vec<f64> = map.ratio.iter().flatten().copied().collect();
    let region: Vec<f64> = map
        .region
        .iter()
        .flatten()
        .map(|r| *r as u8 as f64)
        .collect();
    let bounds: Vec<f64> = map.boundary_margins.iter().flatten().copied().collect();
    let d = PyDict::new(py);
    d.set_item(
        "altitudes_m",
        PyArray1::from_vec(py, map.altitudes_m.clone()),
    )?;
    d.set_item("margins", PyArray1::from_vec(py, map.margins.clone()))?;
    d.set_item(
        "density_kg_m3",
        PyArray1::from_vec(py, map.density_kg_m3.clone()),
    )?;
    d.set_item("ratio", array2(py, nh, nm, ratio)?)?;
    d.set_item("region", array2(py, nh, nm, region)?)?;
    d.set_item("boundary_margins", array2(py, nh, 3, bounds)?)?;
    d.set_item("factor", map.factor)?;
    d.set_item("area_moment_factor", sat.area_moment_factor())?;
    let j = sat.inertia_kgm2();
    d.set_item("inertia_kgm2", PyArray1::from_vec(py, vec![j.x, j.y, j.z]))?;
    Ok(d)
}

/// Registers the seed A analysis functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(analysis_equilibria, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_dominance_map, m)?)?;
    Ok(())
}
