//! Wrappers of `adcs_core::models` (branch `python2`), vectorised over times and points in f64 with the
//! `arrays::map` row loop: the IGRF-14 field in ECEF and the Sun direction in J2000. Epochs are UTC
//! seconds since 2000-01-01 12:00:00 UTC (`Epoch::from_seconds_since_j2000_utc`).

use crate::arrays::{arg, map};
use crate::errors::input_error;
use adcs_core::models::igrf::{self, EpochValidity};
use adcs_core::models::sun;
use adcs_core::models::time::Epoch;
use nalgebra::Vector3;
use numpy::PyArrayDyn;
use pyo3::prelude::*;

/// Highest IGRF degree of the coefficient table.
const IGRF_MAX_DEGREE: usize = 13;

fn epoch_of(s: f64) -> Result<Epoch, String> {
    Epoch::from_seconds_since_j2000_utc(s).map_err(|e| format!("epoch out of range: {e:?}"))
}

fn put3(out: &mut [f64], v: &Vector3<f64>) {
    for (o, x) in out.iter_mut().zip(v.iter()) {
        *o = *x;
    }
}

/// IGRF-14 main field (tesla, ECEF) at `r_ecef_m` (m, shape (..., 3)) and `epoch_utc_s` (UTC seconds since
/// J2000, scalar or (...,)), broadcast together, to spherical-harmonic `degree` (1–13). An epoch outside the
/// model's validity (the flight code would clamp it) or a position below its minimum radius raises `InputError` naming the row.
#[pyfunction]
#[pyo3(signature = (epoch_utc_s, r_ecef_m, degree = 13))]
pub fn models_igrf_field_ecef<'py>(
    py: Python<'py>,
    epoch_utc_s: &Bound<'py, PyAny>,
    r_ecef_m: &Bound<'py, PyAny>,
    degree: usize,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if !(1..=IGRF_MAX_DEGREE).contains(&degree) {
        return Err(input_error(
            py,
            format!("`degree` must be in [1, {IGRF_MAX_DEGREE}]; got {degree}"),
        ));
    }
    map(
        py,
        [
            arg(epoch_utc_s, "epoch_utc_s", &[]),
            arg(r_ecef_m, "r_ecef_m", &[3]),
        ],
        &[3],
        |[t, r], out: &mut [f64]| {
            let s = crate::arrays::scalar(t)?;
            let [x, y, z] = crate::arrays::fixed::<3>(r)?;
            let (b, st) = igrf::field_ecef(epoch_of(s)?, &Vector3::new(x, y, z), degree);
            match st.epoch {
                EpochValidity::Valid => {}
                EpochValidity::ClampedBefore | EpochValidity::ClampedAfter => {
                    let (a, b) = igrf::table_years();
                    return Err(format!(
                        "epoch outside the IGRF table ({a}-01-01 to {b}-01-01)"
                    ));
                }
            }
            if !st.position_valid {
                return Err("position below the minimum radius of the field model".into());
            }
            put3(out, &b);
            Ok(())
        },
    )?
    .into_array(py)
}

/// Apparent Sun direction (unit vector) in the J2000 mean equator and equinox frame at `epoch_utc_s` (UTC
/// seconds since J2000, scalar or (N,)): shape (3,) or (N, 3).
#[pyfunction]
#[pyo3(signature = (epoch_utc_s))]
pub fn models_sun_j2000<'py>(
    py: Python<'py>,
    epoch_utc_s: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    map(
        py,
        [arg(epoch_utc_s, "epoch_utc_s", &[])],
        &[3],
        |[t], out: &mut [f64]| {
            let s = crate::arrays::scalar(t)?;
            put3(out, &sun::sun_j2000::<f64>(epoch_of(s)?).u);
            Ok(())
        },
    )?
    .into_array(py)
}

/// Earth–Sun distance (m) at `epoch_utc_s`: a float for one epoch, an array for a batch.
#[pyfunction]
#[pyo3(signature = (epoch_utc_s))]
pub fn models_sun_distance_m<'py>(
    py: Python<'py>,
    epoch_utc_s: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    map(
        py,
        [arg(epoch_utc_s, "epoch_utc_s", &[])],
        &[],
        |[t], out: &mut [f64]| {
            let s = crate::arrays::scalar(t)?;
            if let Some(o) = out.first_mut() {
                *o = sun::sun_j2000::<f64>(epoch_of(s)?).distance_m;
            }
            Ok(())
        },
    )?
    .into_scalar_or_array(py)
}

/// Adds the functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(models_igrf_field_ecef, m)?)?;
    m.add_function(wrap_pyfunction!(models_sun_j2000, m)?)?;
    m.add_function(wrap_pyfunction!(models_sun_distance_m, m)?)?;
    Ok(())
}
