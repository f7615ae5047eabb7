//! `adcs_sim::analysis` from Python: seed B's periodic solutions of the frozen system (2′) by shooting,
//! with the monodromy matrix, multipliers and `σ` (`analysis_periodic_orbit`), and the families over the
//! node longitude (`analysis_families`). The GIL is released while shooting.

use crate::arrays::vec3_any;
use crate::errors::{input_error, simulation_error};
use adcs_core::control::sun_pointing_seed_b::SeedBLaw;
use adcs_sim::analysis::families::{family, seed_b_elements, seed_b_elements_after};
use adcs_sim::analysis::frozen_system::{FrozenRevolution, SeedBConfig};
use adcs_sim::analysis::shooting::{ShootingConfig, shoot};
use adcs_sim::orbit::MU_EARTH_M3_S2;
use adcs_sim::time::Epoch;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn law_of(py: Python<'_>, law: &str) -> PyResult<SeedBLaw> {
    match law {
        "seed_b_9" => Ok(SeedBLaw::Law9),
        "seed_b_10" => Ok(SeedBLaw::Law10),
        other => Err(input_error(
            py,
            format!("`law` must be \"seed_b_9\" or \"seed_b_10\", not {other:?}"),
        )),
    }
}

fn epoch_of(py: Python<'_>, e: (i32, u32, u32, u32, u32, f64)) -> PyResult<Epoch> {
    let (y, mo, d, h, mi, s) = e;
    if !(1..=12).contains(&mo)
        || !(1..=31).contains(&d)
        || h > 23
        || mi > 59
        || !(0.0..61.0).contains(&s)
    {
        return Err(input_error(
            py,
            "`epoch_utc` must be (year, month 1-12, day 1-31, hour 0-23, minute 0-59, second 0-61)",
        ));
    }
    Ok(Epoch::from_utc(y, mo, d, h, mi, s))
}

fn config(py: Python<'_>, law: &str, xi_per_s: f64) -> PyResult<SeedBConfig> {
    if !(xi_per_s > 0.0 && xi_per_s.is_finite()) {
        return Err(input_error(py, "`xi_per_s` must be finite and > 0 (1/s)"));
    }
    let mut c = SeedBConfig::seed_b(law_of(py, law)?);
    c.xi_per_s = xi_per_s;
    Ok(c)
}

/// Seed B's orbit at argument of latitude 0 on `epoch` (elements of DIGEST B.3 carried by J2 from the
/// 2013-05-05 epoch), GCRF.
fn seed_b_node(epoch: &Epoch) -> (Vector3<f64>, Vector3<f64>) {
    let e1 = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    let mut k = seed_b_elements_after(epoch.seconds_since(&e1));
    k.nu_rad = -k.argp_rad;
    k.to_state(MU_EARTH_M3_S2)
}

fn mat<'py>(py: Python<'py>, m: &nalgebra::Matrix6<f64>) -> PyResult<Bound<'py, PyAny>> {
    let mut v = Vec::with_capacity(36);
    for r in 0..6 {
        for c in 0..6 {
            v.push(m.get((r, c)).copied().unwrap_or(f64::NAN));
        }
    }
    let a = Array2::from_shape_vec((6, 6), v).map_err(|e| simulation_error(py, e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// The periodic solution of (2′), (11) for one revolution; see `adcs.analysis.periodic_orbit`.
#[pyfunction]
#[pyo3(signature = (law, epoch_utc, r_i_m=None, v_i_m_s=None, q_guess_wxyz=None, omega_guess_b=None, xi_per_s=1e-3, node_longitude_deg=None))]
#[allow(clippy::too_many_arguments)]
fn analysis_periodic_orbit<'py>(
    py: Python<'py>,
    law: &str,
    epoch_utc: (i32, u32, u32, u32, u32, f64),
    r_i_m: Option<Bound<'py, PyAny>>,
    v_i_m_s: Option<Bound<'py, PyAny>>,
    q_guess_wxyz: Option<[f64; 4]>,
    omega_guess_b: Option<Bound<'py, PyAny>>,
    xi_per_s: f64,
    node_longitude_deg: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = config(py, law, xi_per_s)?;
    let epoch = epoch_of(py, epoch_utc)?;
    let (r, v) = match (r_i_m, v_i_m_s) {
        (Some(r), Some(v)) => (
            Vector3::from(vec3_any(&r, "r_i_m")?),
            Vector3::from(vec3_any(&v, "v_i_m_s")?),
        ),
        (None, None) => seed_b_node(&epoch),
        _ => {
            return Err(input_error(
                py,
                "`r_i_m` and `v_i_m_s` must be given together",
            ));
        }
    };
    let w0 = match omega_guess_b {
        Some(w) => Vector3::from(vec3_any(&w, "omega_guess_b")?),
        None => Vector3::zeros(),
    };
    let base =
        FrozenRevolution::new(&cfg, &epoch, &r, &v).map_err(|e| input_error(py, e.to_string()))?;
    let fr = match node_longitude_deg {
        Some(l) if l.is_finite() => FrozenRevolution::with_frame_shift(
            &cfg,
            &epoch,
            &r,
            &v,
            base.node_longitude_rad() - l.to_radians(),
        )
        .map_err(|e| input_error(py, e.to_string()))?,
        Some(_) => return Err(input_error(py, "`node_longitude_deg` must be finite")),
        None => base,
    };
    let q0 = match q_guess_wxyz {
        Some(q) => {
            let qq = Quaternion::new(q[0], q[1], q[2], q[3]);
            if !(qq.norm() > 0.5 && qq.norm().is_finite()) {
                return Err(input_error(
                    py,
                    "`q_guess_wxyz` must be a finite quaternion of norm ~1",
                ));
            }
            UnitQuaternion::new_normalize(qq)
        }
        None => fr.sun_attitude().ok_or_else(|| {
            input_error(py, "the Sun is along the orbit normal: give `q_guess_wxyz`")
        })?,
    };
    let res = py.detach(|| shoot(&fr, &q0, &w0, &ShootingConfig::default()));
    let o = res.map_err(|e| simulation_error(py, e.to_string()))?;
    let d = PyDict::new(py);
    let q = o.q0_gb;
    d.set_item(
        "q0_gb_wxyz",
        PyArray1::from_vec(py, vec![q.w, q.i, q.j, q.k]),
    )?;
    d.set_item(
        "omega0_b",
        PyArray1::from_vec(py, vec![o.omega0_b.x, o.omega0_b.y, o.omega0_b.z]),
    )?;
    d.set_item("period_s", o.period_s)?;
    d.set_item("monodromy", mat(py, &o.monodromy)?)?;
    d.set_item(
        "multipliers_re",
        PyArray1::from_vec(py, o.multipliers.iter().map(|c| c.re).collect()),
    )?;
    d.set_item(
        "multipliers_im",
        PyArray1::from_vec(py, o.multipliers.iter().map(|c| c.im).collect()),
    )?;
    d.set_item("rho", o.rho)?;
    d.set_item("sigma_per_s", o.sigma_per_s)?;
    d.set_item("iterations", o.iterations)?;
    d.set_item("psi_deg", fr.psi_rad().to_degrees())?;
    d.set_item("node_longitude_deg", fr.node_longitude_rad().to_degrees())?;
    Ok(d)
}

/// The family over `longitudes_deg`; see `adcs.analysis.families`.
#[pyfunction]
#[pyo3(signature = (law, epoch_utc, longitudes_deg, xi_per_s=1e-3))]
fn analysis_families<'py>(
    py: Python<'py>,
    law: &str,
    epoch_utc: (i32, u32, u32, u32, u32, f64),
    longitudes_deg: Vec<f64>,
    xi_per_s: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = config(py, law, xi_per_s)?;
    let epoch = epoch_of(py, epoch_utc)?;
    if longitudes_deg.is_empty() || longitudes_deg.iter().any(|l| !l.is_finite()) {
        return Err(input_error(
            py,
            "`longitudes_deg` must be a non-empty list of finite degrees",
        ));
    }
    let e1 = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    let el = if epoch.seconds_since(&e1) == 0.0 {
        seed_b_elements()
    } else {
        seed_b_elements_after(epoch.seconds_since(&e1))
    };
    let fam = py
        .detach(|| {
            family(
                &cfg,
                &epoch,
                &el,
                &longitudes_deg,
                &ShootingConfig::default(),
            )
        })
        .map_err(|e| input_error(py, e.to_string()))?;
    let n = fam.len();
    let (mut gdb, mut w, mut rho, mut sigma, mut ok, mut mre, mut mim) = (
        Vec::with_capacity(3 * n),
        Vec::with_capacity(3 * n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(6 * n),
        Vec::with_capacity(6 * n),
    );
    for p in &fam {
        match &p.result {
            Ok(m) => {
                gdb.extend_from_slice(&m.gamma_delta_beta_deg);
                w.extend_from_slice(&m.omega_deg_s);
                rho.push(m.orbit.rho);
                sigma.push(m.orbit.sigma_per_s);
                ok.push(true);
                mre.extend(m.orbit.multipliers.iter().map(|c| c.re));
                mim.extend(m.orbit.multipliers.iter().map(|c| c.im));
            }
            Err(_) => {
                gdb.extend_from_slice(&[f64::NAN; 3]);
                w.extend_from_slice(&[f64::NAN; 3]);
                rho.push(f64::NAN);
                sigma.push(f64::NAN);
                ok.push(false);
                mre.extend_from_slice(&[f64::NAN; 6]);
                mim.extend_from_slice(&[f64::NAN; 6]);
            }
        }
    }
    let a2 = |v: Vec<f64>, k: usize| -> PyResult<Bound<'py, PyAny>> {
        Array2::from_shape_vec((n, k), v)
            .map(|a| a.into_pyarray(py).into_any())
            .map_err(|e| simulation_error(py, e.to_string()))
    };
    let d = PyDict::new(py);
    d.set_item("node_longitude_deg", PyArray1::from_vec(py, longitudes_deg))?;
    d.set_item("gamma_delta_beta_deg", a2(gdb, 3)?)?;
    d.set_item("omega_deg_s", a2(w, 3)?)?;
    d.set_item("rho", PyArray1::from_vec(py, rho))?;
    d.set_item("sigma_per_s", PyArray1::from_vec(py, sigma))?;
    d.set_item("converged", PyArray1::from_vec(py, ok))?;
    d.set_item("multipliers_re", a2(mre, 6)?)?;
    d.set_item("multipliers_im", a2(mim, 6)?)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(analysis_periodic_orbit, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_families, m)?)?;
    Ok(())
}
