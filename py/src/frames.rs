//! The simulator's reference frames (`adcs_sim::frames`) from Python, vectorised: geodetic ↔ ECEF
//! (WGS-84), inertial (GCRF ≈ J2000) ↔ ECEF at an epoch (IAU-76 precession, IAU-80 nutation, GAST: the
//! truth model of every run), the LVLH and seed B `CZ` orbit frames from a state. → `adcs.frames`.
//!
//! Epochs are UTC seconds since J2000 (POSIX days, see `adcs.time`).

use crate::arrays::{arg, fixed, map, scalar};
use adcs_sim::frames::{
    EarthRotationModel, Geodetic, dcm_ecef_from_gcrf, ecef_from_geodetic, geodetic_from_ecef,
    q_i_cz, q_i_lvlh,
};
use adcs_sim::time::Epoch;
use nalgebra::{UnitQuaternion, Vector3};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

fn epoch_of(s: f64) -> Result<Epoch, String> {
    // ±300 years around J2000: the precession and nutation series are meaningless far outside.
    if s.abs() > 300.0 * 365.25 * 86_400.0 {
        return Err(format!(
            "epoch {s} s is more than 300 years from J2000; allowed: |epoch_utc_s| <= 9.47e9"
        ));
    }
    Ok(Epoch::from_utc(2000, 1, 1, 12, 0, 0.0).add_seconds(s))
}

/// ECEF position (m, shape (..., 3)) of geodetic latitude, longitude (rad) and height above the WGS-84
/// ellipsoid (m), broadcast together.
#[pyfunction]
#[pyo3(signature = (lat_rad, lon_rad, alt_m))]
fn frames_ecef_from_geodetic<'py>(
    py: Python<'py>,
    lat_rad: &Bound<'py, PyAny>,
    lon_rad: &Bound<'py, PyAny>,
    alt_m: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    map(
        py,
        [
            arg(lat_rad, "lat_rad", &[]),
            arg(lon_rad, "lon_rad", &[]),
            arg(alt_m, "alt_m", &[]),
        ],
        &[3],
        |[la, lo, h], out: &mut [f64]| {
            let lat_rad = scalar(la)?;
            if lat_rad.abs() > std::f64::consts::FRAC_PI_2 {
                return Err(format!("latitude {lat_rad} rad outside [-pi/2, pi/2]"));
            }
            let r = ecef_from_geodetic(&Geodetic {
                lat_rad,
                lon_rad: scalar(lo)?,
                alt_m: scalar(h)?,
            });
            out.copy_from_slice(&[r.x, r.y, r.z]);
            Ok(())
        },
    )?
    .into_array(py)
}

/// Geodetic `[lat_rad, lon_rad, alt_m]` (WGS-84, shape (..., 3)) of ECEF positions (m, shape (..., 3)).
#[pyfunction]
#[pyo3(signature = (r_ecef_m))]
fn frames_geodetic_from_ecef<'py>(
    py: Python<'py>,
    r_ecef_m: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    map(
        py,
        [arg(r_ecef_m, "r_ecef_m", &[3])],
        &[3],
        |[r], out: &mut [f64]| {
            let [x, y, z] = fixed::<3>(r)?;
            let g = geodetic_from_ecef(&Vector3::new(x, y, z));
            out.copy_from_slice(&[g.lat_rad, g.lon_rad, g.alt_m]);
            Ok(())
        },
    )?
    .into_array(py)
}

/// DCM inertial (GCRF ≈ J2000) → ECEF at `epoch_utc_s` (shape (..., 3, 3), `r_e = M @ r_i`), the
/// simulator's truth chain; `gmst_only` uses `R3(GMST)` alone (inertial = mean of date).
#[pyfunction]
#[pyo3(signature = (epoch_utc_s, gmst_only = false))]
fn frames_dcm_ecef_from_eci<'py>(
    py: Python<'py>,
    epoch_utc_s: &Bound<'py, PyAny>,
    gmst_only: bool,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let model = if gmst_only {
        EarthRotationModel::GmstOnly
    } else {
        EarthRotationModel::PrecessionNutation
    };
    map(
        py,
        [arg(epoch_utc_s, "epoch_utc_s", &[])],
        &[3, 3],
        |[t], out: &mut [f64]| {
            let m = dcm_ecef_from_gcrf(&epoch_of(scalar(t)?)?, model);
            // Row-major out of nalgebra's column-major storage: the transpose's columns are m's rows.
            for (o, v) in out.iter_mut().zip(m.transpose().iter()) {
                *o = *v;
            }
            Ok(())
        },
    )?
    .into_array(py)
}

fn orbit_frame<'py>(
    py: Python<'py>,
    r_i_m: &Bound<'py, PyAny>,
    v_i_m_s: &Bound<'py, PyAny>,
    f: fn(&Vector3<f64>, &Vector3<f64>) -> Option<UnitQuaternion<f64>>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    map(
        py,
        [arg(r_i_m, "r_i_m", &[3]), arg(v_i_m_s, "v_i_m_s", &[3])],
        &[4],
        |[r, v], out: &mut [f64]| {
            let [rx, ry, rz] = fixed::<3>(r)?;
            let [vx, vy, vz] = fixed::<3>(v)?;
            let q = f(&Vector3::new(rx, ry, rz), &Vector3::new(vx, vy, vz)).ok_or_else(|| {
                "r x v is zero (no orbit plane) or the frame is undefined for this orbit".to_owned()
            })?;
            out.copy_from_slice(&[q.w, q.i, q.j, q.k]);
            Ok(())
        },
    )?
    .into_array(py)
}

/// `q_i_lvlh` (LVLH components → inertial; shape (..., 4), wxyz) of inertial states: `x` along-track
/// (`h × r̂`), `y = −ĥ`, `z = −r̂` (nadir).
#[pyfunction]
#[pyo3(signature = (r_i_m, v_i_m_s))]
fn frames_q_i_lvlh<'py>(
    py: Python<'py>,
    r_i_m: &Bound<'py, PyAny>,
    v_i_m_s: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    orbit_frame(py, r_i_m, v_i_m_s, q_i_lvlh)
}

/// `q_i_cz` (seed B's quasi-inertial `CZ` frame → inertial, DIGEST B.1; shape (..., 4)).
#[pyfunction]
#[pyo3(signature = (r_i_m, v_i_m_s))]
fn frames_q_i_cz<'py>(
    py: Python<'py>,
    r_i_m: &Bound<'py, PyAny>,
    v_i_m_s: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    orbit_frame(py, r_i_m, v_i_m_s, q_i_cz)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(frames_ecef_from_geodetic, m)?)?;
    m.add_function(wrap_pyfunction!(frames_geodetic_from_ecef, m)?)?;
    m.add_function(wrap_pyfunction!(frames_dcm_ecef_from_eci, m)?)?;
    m.add_function(wrap_pyfunction!(frames_q_i_lvlh, m)?)?;
    m.add_function(wrap_pyfunction!(frames_q_i_cz, m)?)?;
    Ok(())
}
