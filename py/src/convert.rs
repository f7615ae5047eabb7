//! Single-sample conversions shared by the stateful wrappers: Python objects to fixed-size f64 arrays
//! (errors name the argument), f64 arrays to the flight types in either scalar type, and back.
//!
//! A measurement the caller passes as `None` is absent or untrusted: it reaches the flight code as its
//! invalid form (`MagSample { valid: false }`, a `None` input), never as a made-up value.

use crate::arrays::{to_f64_array, vec3_any};
use crate::errors::{ConfigResultExt, input_error};
use adcs_core::Real;
use adcs_core::actuation::MagSample;
use adcs_core::actuation::dipole::DipoleConfig;
use adcs_core::math::quat;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use numpy::PyArrayMethods;
use pyo3::prelude::*;

/// `[x, y, z]` as a vector of the flight scalar type.
pub fn v3<T: Real>(v: [f64; 3]) -> Vector3<T> {
    let [x, y, z] = v;
    Vector3::new(T::lit(x), T::lit(y), T::lit(z))
}

/// A vector of either scalar type as three f64.
pub fn to_f64<T: Real>(v: &Vector3<T>) -> [f64; 3] {
    [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()]
}

/// Writes `vals` into the front of `out` (a row of a vectorised call).
pub fn put(out: &mut [f64], vals: impl IntoIterator<Item = f64>) {
    for (o, x) in out.iter_mut().zip(vals) {
        *o = x;
    }
}

/// A 3-vector argument, or one number broadcast to the three axes.
pub fn vec3_or_scalar(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 3]> {
    if let Ok(x) = obj.extract::<f64>() {
        return Ok([x; 3]);
    }
    vec3_any(obj, name)
}

/// An optional 3-vector argument (`None` stays `None`).
pub fn opt_vec3(o: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<[f64; 3]>> {
    o.map(|v| vec3_any(v, name)).transpose()
}

/// An optional 3-vector argument that defaults to zero (a rate or acceleration left out).
pub fn vec3_or_zero(o: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<[f64; 3]> {
    opt_vec3(o, name).map(|v| v.unwrap_or([0.0; 3]))
}

/// A (3, 3) matrix (row-major), or `InputError`.
pub fn mat3_any(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 9]> {
    let arr = to_f64_array(obj, name)?;
    let ro = arr.try_readonly()?;
    let v = ro.as_array();
    if v.shape() != [3, 3] {
        return Err(input_error(
            py,
            format!("`{name}` must have shape (3, 3); got {:?}", v.shape()),
        ));
    }
    let mut out = [0.0; 9];
    for (o, x) in out.iter_mut().zip(v.iter()) {
        *o = *x;
    }
    Ok(out)
}

/// A (4,) quaternion `(w, x, y, z)`; NaN passes through (the law flags it).
pub fn q4_any(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 4]> {
    let arr = to_f64_array(obj, name)?;
    let ro = arr.try_readonly()?;
    let v = ro.as_array();
    let mut it = v.iter().copied();
    match (v.shape(), it.next(), it.next(), it.next(), it.next()) {
        ([4], Some(w), Some(x), Some(y), Some(z)) => Ok([w, x, y, z]),
        _ => Err(input_error(
            py,
            format!("`{name}` must have shape (4,); got {:?}", v.shape()),
        )),
    }
}

/// An optional (4,) quaternion argument (`None` stays `None`).
pub fn opt_q4(
    py: Python<'_>,
    o: Option<&Bound<'_, PyAny>>,
    name: &str,
) -> PyResult<Option<[f64; 4]>> {
    o.map(|q| q4_any(py, q, name)).transpose()
}

/// Normalised when possible; otherwise the raw (NaN or zero) components, which the law's validity check
/// rejects, so bad values reach the flight code instead of raising.
pub fn q_of<T: Real>(q: [f64; 4]) -> UnitQuaternion<T> {
    let [w, x, y, z] = q;
    let (w, x, y, z) = (T::lit(w), T::lit(x), T::lit(y), T::lit(z));
    quat::from_wxyz(w, x, y, z)
        .unwrap_or_else(|| UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)))
}

/// A unit quaternion as `[w, x, y, z]` in f64.
pub fn q_wxyz<T: Real>(q: &UnitQuaternion<T>) -> [f64; 4] {
    quat::to_wxyz(q).map(|c| c.to_f64())
}

/// A magnetometer sample; `None` (not read or not trusted) is the flight code's invalid sample.
pub fn mag<T: Real>(b: Option<[f64; 3]>) -> MagSample<T> {
    MagSample {
        b_field_b_t: v3(b.unwrap_or([0.0; 3])),
        valid: b.is_some(),
    }
}

/// A vector input and its validity flag: `None` is the zero vector, flagged invalid.
pub fn flagged<T: Real>(v: Option<[f64; 3]>) -> (Vector3<T>, bool) {
    (v3(v.unwrap_or([0.0; 3])), v.is_some())
}

/// The dipole allocation config shared by the magnetorquer laws (→ `ConfigError` naming the field).
pub fn alloc<T: Real>(
    py: Python<'_>,
    max_dipole_b_am2: [f64; 3],
    min_field_t: f64,
) -> PyResult<DipoleConfig<T>> {
    DipoleConfig::new(v3::<T>(max_dipole_b_am2), T::lit(min_field_t)).cfg(py, "DipoleConfig")
}
