//! Wrappers of `adcs_core::math` (Python `adcs.math.*`): quaternions and Φ, propagation (functions and
//! the sample-by-sample `AttitudePropagator`), DCMs, the seeds' angle sets, vector saturation. Every
//! function is vectorised over leading axes (see `arrays`), takes and returns SI units and radians, and
//! keeps the Rust name (with the Rust module as prefix; `adcs.math.quat` etc. re-export them without it).

use crate::arrays::{Mapped, arg, arg_nonfinite, fixed, map, scalar, scalar_or_array, vec3_any};
use crate::convert::{opt_q4, q_wxyz, v3 as cv3};
use crate::errors::{ConfigResultExt, input_error};
use crate::precision::{Prec, prec, prec_new};
use adcs_core::Real;
use adcs_core::error::check;
use adcs_core::math::angles_seed_a::{SeedAAngles, SeedASingularity, wrap_pi};
use adcs_core::math::angles_seed_b::SeedBAngles;
use adcs_core::math::{dcm, propagate, quat, vector};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use numpy::{IntoPyArray, PyArrayDyn};
use pyo3::prelude::*;

const Q: &[usize] = &[4];
const V: &[usize] = &[3];
const M: &[usize] = &[3, 3];
const S: &[usize] = &[];

// ----- row conversions -------------------------------------------------------------------------------

fn uq(row: &[f64]) -> Result<UnitQuaternion<f64>, String> {
    let [w, x, y, z] = fixed::<4>(row)?;
    quat::from_wxyz(w, x, y, z)
        .ok_or_else(|| "not a rotation: quaternion norm below 1e-6".to_owned())
}

fn raw_q(row: &[f64]) -> Result<Quaternion<f64>, String> {
    let [w, x, y, z] = fixed::<4>(row)?;
    Ok(Quaternion::new(w, x, y, z))
}

fn v3(row: &[f64]) -> Result<Vector3<f64>, String> {
    let [x, y, z] = fixed::<3>(row)?;
    Ok(Vector3::new(x, y, z))
}

/// Row-major (numpy C order) 3×3.
fn m3(row: &[f64]) -> Result<Matrix3<f64>, String> {
    let [a, b, c, d, e, f, g, h, i] = fixed::<9>(row)?;
    Ok(Matrix3::new(a, b, c, d, e, f, g, h, i))
}

fn put(out: &mut [f64], vals: &[f64]) {
    for (o, v) in out.iter_mut().zip(vals) {
        *o = *v;
    }
}

fn put_q(out: &mut [f64], q: &Quaternion<f64>) {
    put(out, &[q.w, q.i, q.j, q.k]);
}

fn put_v(out: &mut [f64], v: &Vector3<f64>) {
    put(out, &[v.x, v.y, v.z]);
}

fn put_m(out: &mut [f64], m: &Matrix3<f64>) {
    put(
        out,
        &[
            m.m11, m.m12, m.m13, m.m21, m.m22, m.m23, m.m31, m.m32, m.m33,
        ],
    );
}

type Arr<'py> = Bound<'py, PyArrayDyn<f64>>;

// ----- quat ------------------------------------------------------------------------------------------

/// Unit quaternion(s) from scalar-first components `(w, x, y, z)`, normalized (Rust `quat::from_wxyz`).
/// Raises `InputError` for NaN/Inf or a norm below 1e-6.
#[pyfunction]
#[pyo3(signature = (q))]
pub fn quat_from_wxyz<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    map(py, [arg(q, "q", Q)], Q, |[a], out| {
        put_q(out, &uq(a)?.into_inner());
        Ok(())
    })?
    .into_array(py)
}

/// Hamilton product `q_ac = q_ab ⊗ q_bc` (nalgebra `*`), broadcast over leading axes.
#[pyfunction]
#[pyo3(signature = (q_ab, q_bc))]
pub fn quat_multiply<'py>(
    py: Python<'py>,
    q_ab: &Bound<'py, PyAny>,
    q_bc: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [arg(q_ab, "q_ab", Q), arg(q_bc, "q_bc", Q)],
        Q,
        |[a, b], out| {
            put_q(out, &(uq(a)? * uq(b)?).into_inner());
            Ok(())
        },
    )?
    .into_array(py)
}

/// Conjugate (inverse rotation) `q_ba = q_ab*` of unit quaternion(s).
#[pyfunction]
#[pyo3(signature = (q))]
pub fn quat_conjugate<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    map(py, [arg(q, "q", Q)], Q, |[a], out| {
        put_q(out, &uq(a)?.inverse().into_inner());
        Ok(())
    })?
    .into_array(py)
}

/// Rotates vector(s): `v_a = q_ab ⊗ v_b ⊗ q_ab*` (nalgebra `q_ab * v_b`).
#[pyfunction]
#[pyo3(signature = (q_ab, v_b))]
pub fn quat_rotate<'py>(
    py: Python<'py>,
    q_ab: &Bound<'py, PyAny>,
    v_b: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [arg(q_ab, "q_ab", Q), arg(v_b, "v_b", V)],
        V,
        |[a, b], out| {
            put_v(out, &(uq(a)? * v3(b)?));
            Ok(())
        },
    )?
    .into_array(py)
}

fn elementary<'py>(
    py: Python<'py>,
    angle: &Bound<'py, PyAny>,
    f: fn(f64) -> UnitQuaternion<f64>,
) -> PyResult<Arr<'py>> {
    map(py, [arg(angle, "angle", S)], Q, |[a], out| {
        put_q(out, &f(scalar(a)?).into_inner());
        Ok(())
    })?
    .into_array(py)
}

/// Rotation by `angle` (rad) about x: `(cos ½θ, sin ½θ, 0, 0)`; `angle` scalar or array.
#[pyfunction]
#[pyo3(signature = (angle))]
pub fn quat_elementary_x<'py>(py: Python<'py>, angle: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    elementary(py, angle, quat::elementary_x)
}

/// Rotation by `angle` (rad) about y.
#[pyfunction]
#[pyo3(signature = (angle))]
pub fn quat_elementary_y<'py>(py: Python<'py>, angle: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    elementary(py, angle, quat::elementary_y)
}

/// Rotation by `angle` (rad) about z.
#[pyfunction]
#[pyo3(signature = (angle))]
pub fn quat_elementary_z<'py>(py: Python<'py>, angle: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    elementary(py, angle, quat::elementary_z)
}

/// The same rotation with a non-negative scalar part.
#[pyfunction]
#[pyo3(signature = (q))]
pub fn quat_shortest<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    map(py, [arg(q, "q", Q)], Q, |[a], out| {
        put_q(out, &quat::shortest(&uq(a)?).into_inner());
        Ok(())
    })?
    .into_array(py)
}

/// Error quaternion `q_rb = q_ir* ⊗ q_ib` of the body relative to the reference, `w ≥ 0`.
#[pyfunction]
#[pyo3(signature = (q_ref, q))]
pub fn quat_error_quat<'py>(
    py: Python<'py>,
    q_ref: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [arg(q_ref, "q_ref", Q), arg(q, "q", Q)],
        Q,
        |[a, b], out| {
            put_q(out, &quat::error_quat(&uq(a)?, &uq(b)?).into_inner());
            Ok(())
        },
    )?
    .into_array(py)
}

/// Rotation angle in `[0, π]` (rad): a float for one quaternion, an array for a batch.
#[pyfunction]
#[pyo3(signature = (q))]
pub fn quat_angle<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    map(py, [arg(q, "q", Q)], S, |[a], out: &mut [f64]| {
        put(out, &[quat::angle(&uq(a)?)]);
        Ok(())
    })?
    .into_scalar_or_array(py)
}

/// Reorientation error Φ of seed A eqs. (11)–(12) (rad, in `[0, π]`) between required and actual
/// attitudes; a float for one pair, an array for a batch.
#[pyfunction]
#[pyo3(signature = (q_required, q_actual))]
pub fn quat_phi<'py>(
    py: Python<'py>,
    q_required: &Bound<'py, PyAny>,
    q_actual: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    map(
        py,
        [
            arg(q_required, "q_required", Q),
            arg(q_actual, "q_actual", Q),
        ],
        S,
        |[a, b], out: &mut [f64]| {
            put(out, &[quat::phi(&uq(a)?, &uq(b)?)]);
            Ok(())
        },
    )?
    .into_scalar_or_array(py)
}

/// Φ of seed A eq. (12) from the matrix `A_out` of eq. (11), shape `(3, 3)` or `(..., 3, 3)`.
#[pyfunction]
#[pyo3(signature = (a_out))]
pub fn quat_phi_from_dcm<'py>(
    py: Python<'py>,
    a_out: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    map(py, [arg(a_out, "a_out", M)], S, |[a], out: &mut [f64]| {
        put(out, &[quat::phi_from_dcm(&m3(a)?)]);
        Ok(())
    })?
    .into_scalar_or_array(py)
}

/// Quaternion derivative `q̇ = ½ q ⊗ (0, ω_b)` (seed A eq. (5)); `omega_b` in rad/s.
#[pyfunction]
#[pyo3(signature = (q, omega_b))]
pub fn quat_qdot<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    omega_b: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [arg(q, "q", Q), arg(omega_b, "omega_b", V)],
        Q,
        |[a, b], out| {
            put_q(out, &quat::qdot(&uq(a)?, &v3(b)?));
            Ok(())
        },
    )?
    .into_array(py)
}

/// Body rate (rad/s) from a unit quaternion and its derivative: `ω_b = 2 vec(q̃ ⊗ q̇)`.
#[pyfunction]
#[pyo3(signature = (q, qdot))]
pub fn quat_rate_from_qdot<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    qdot: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [arg(q, "q", Q), arg(qdot, "qdot", Q)],
        V,
        |[a, b], out| {
            put_v(out, &quat::rate_from_qdot(&uq(a)?, &raw_q(b)?));
            Ok(())
        },
    )?
    .into_array(py)
}

/// True where the four components (not normalized) are finite with norm within 1e-3 of one. Unlike the
/// other functions, NaN/Inf give False rather than an error.
#[pyfunction]
#[pyo3(signature = (q))]
pub fn quat_is_valid<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    map(
        py,
        [arg_nonfinite(q, "q", Q)],
        S,
        |[a], out: &mut [bool]| {
            let valid = quat::is_valid(&UnitQuaternion::new_unchecked(raw_q(a)?));
            out.iter_mut().for_each(|o| *o = valid);
            Ok(())
        },
    )?
    .into_scalar_or_array(py)
}

// ----- propagate -------------------------------------------------------------------------------------

/// Exponential map of rotation vector(s) `theta` (rad) to unit quaternion(s).
#[pyfunction]
#[pyo3(signature = (theta))]
pub fn propagate_exp_rotation<'py>(
    py: Python<'py>,
    theta: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(py, [arg(theta, "theta", V)], Q, |[a], out| {
        put_q(out, &propagate::exp_rotation(&v3(a)?).into_inner());
        Ok(())
    })?
    .into_array(py)
}

/// `q_ib` propagated over `dt_s` with constant body rate `omega_b` (rad/s); returns the new quaternion
/// (Rust `propagate::propagate`, which updates in place).
#[pyfunction]
#[pyo3(signature = (q, omega_b, dt_s))]
pub fn propagate_propagate<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    omega_b: &Bound<'py, PyAny>,
    dt_s: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [
            arg(q, "q", Q),
            arg(omega_b, "omega_b", V),
            arg(dt_s, "dt_s", S),
        ],
        Q,
        |[a, b, c], out| {
            let mut q = uq(a)?;
            if !propagate::propagate(&mut q, &v3(b)?, scalar(c)?) {
                return Err("propagation failed (non-finite rate or step)".to_owned());
            }
            put_q(out, &q.into_inner());
            Ok(())
        },
    )?
    .into_array(py)
}

/// `q_fb` propagated over `dt_s` in a frame rotating at `omega_f_f` (seed B eq. (2)); returns the new
/// quaternion.
#[pyfunction]
#[pyo3(signature = (q, omega_b, omega_f_f, dt_s))]
pub fn propagate_propagate_rotating_frame<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    omega_b: &Bound<'py, PyAny>,
    omega_f_f: &Bound<'py, PyAny>,
    dt_s: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [
            arg(q, "q", Q),
            arg(omega_b, "omega_b", V),
            arg(omega_f_f, "omega_f_f", V),
            arg(dt_s, "dt_s", S),
        ],
        Q,
        |[a, b, c, d], out| {
            let mut q = uq(a)?;
            if !propagate::propagate_rotating_frame(&mut q, &v3(b)?, &v3(c)?, scalar(d)?) {
                return Err("propagation failed (non-finite rate or step)".to_owned());
            }
            put_q(out, &q.into_inner());
            Ok(())
        },
    )?
    .into_array(py)
}

/// Integrates a rate history: from `q0` (4,), applies `propagate` with each row of `omega_b` (N, 3) over
/// `dt_s`, returning the N + 1 attitudes (N + 1, 4) starting with `q0`. One Rust loop instead of N calls.
#[pyfunction]
#[pyo3(signature = (q0, omega_b, dt_s))]
pub fn propagate_integrate<'py>(
    py: Python<'py>,
    q0: &Bound<'py, PyAny>,
    omega_b: &Bound<'py, PyAny>,
    dt_s: f64,
) -> PyResult<Arr<'py>> {
    if !dt_s.is_finite() {
        return Err(input_error(py, "`dt_s` must be finite"));
    }
    let start = map(py, [arg(q0, "q0", Q)], Q, |[a], out| {
        put_q(out, &uq(a)?.into_inner());
        Ok(())
    })?;
    if !start.lead.is_empty() {
        return Err(input_error(py, "`q0` must be one quaternion of shape (4,)"));
    }
    let rates = map(py, [arg(omega_b, "omega_b", V)], V, |[a], out| {
        put(out, a);
        Ok(())
    })?;
    if rates.lead.len() != 1 {
        return Err(input_error(py, "`omega_b` must have shape (N, 3)"));
    }
    let [w, x, y, z] = fixed::<4>(&start.data).map_err(|e| input_error(py, e))?;
    let mut q =
        quat::from_wxyz(w, x, y, z).ok_or_else(|| input_error(py, "`q0`: not a rotation"))?;
    let mut data = Vec::with_capacity(4 * (rates.data.len() / 3 + 1));
    data.extend_from_slice(&[q.w, q.i, q.j, q.k]);
    for row in rates.data.chunks_exact(3) {
        let omega = v3(row).map_err(|e| input_error(py, e))?;
        propagate::propagate(&mut q, &omega, dt_s);
        data.extend_from_slice(&[q.w, q.i, q.j, q.k]);
    }
    let n = data.len() / 4;
    Mapped {
        lead: vec![n],
        out_inner: vec![4],
        data,
    }
    .into_array(py)
}

// ----- dcm -------------------------------------------------------------------------------------------

/// Seed B (B-u2) matrix `b` (body → reference, `v_a = b @ v_b`) of `q_ab`; shape `(..., 3, 3)`.
#[pyfunction]
#[pyo3(signature = (q))]
pub fn dcm_from_quat<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    map(py, [arg(q, "q", Q)], M, |[a], out| {
        put_m(out, &dcm::from_quat(&uq(a)?));
        Ok(())
    })?
    .into_array(py)
}

/// Seed A's matrix `b = Rᵀ` (trajectory → body) of `q_ob` (A-u0a).
#[pyfunction]
#[pyo3(signature = (q_ob))]
pub fn dcm_seed_a_b<'py>(py: Python<'py>, q_ob: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    map(py, [arg(q_ob, "q_ob", Q)], M, |[a], out| {
        put_m(out, &dcm::seed_a_b(&uq(a)?));
        Ok(())
    })?
    .into_array(py)
}

/// Quaternion `q_ab` (`w ≥ 0`) of body → reference matrix(ces) `m` by Shepperd's method. As in Rust, a
/// matrix that is only approximately orthonormal gives the nearest normalized quaternion of the chosen
/// branch (no orthonormality check).
#[pyfunction]
#[pyo3(signature = (m))]
pub fn dcm_to_quat<'py>(py: Python<'py>, m: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    map(py, [arg(m, "m", M)], Q, |[a], out| {
        let q = dcm::to_quat(&m3(a)?).ok_or_else(|| "not a rotation matrix".to_owned())?;
        put_q(out, &q.into_inner());
        Ok(())
    })?
    .into_array(py)
}

// ----- seed A angles ---------------------------------------------------------------------------------

/// Seed A attitude `q_ob = q_X(ψ) ⊗ q_Y(α_n) ⊗ q_X(φ)` (A-u0c) from angles (rad), broadcast.
#[pyfunction]
#[pyo3(signature = (psi, alpha_n, phi))]
pub fn seed_a_to_quat<'py>(
    py: Python<'py>,
    psi: &Bound<'py, PyAny>,
    alpha_n: &Bound<'py, PyAny>,
    phi: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [
            arg(psi, "psi", S),
            arg(alpha_n, "alpha_n", S),
            arg(phi, "phi", S),
        ],
        Q,
        |[a, b, c], out| {
            let ang = SeedAAngles {
                psi: scalar(a)?,
                alpha_n: scalar(b)?,
                phi: scalar(c)?,
            };
            put_q(out, &ang.to_quat().into_inner());
            Ok(())
        },
    )?
    .into_array(py)
}

/// Seed A angles of `q_ob`: `(angles, singularity)` with `angles[..., :] = (ψ, α_n, φ)` (rad) and
/// `singularity` 0 (regular), 1 (α_n ≈ 0, only ψ + φ defined, φ = 0), 2 (α_n ≈ π, only ψ − φ defined).
#[pyfunction]
#[pyo3(signature = (q_ob))]
pub fn seed_a_from_quat<'py>(
    py: Python<'py>,
    q_ob: &Bound<'py, PyAny>,
) -> PyResult<(Arr<'py>, Bound<'py, PyAny>)> {
    let m = map(py, [arg(q_ob, "q_ob", Q)], &[4], |[a], out| {
        let (ang, s) = SeedAAngles::from_quat(&uq(a)?);
        let code = match s {
            SeedASingularity::None => 0.0,
            SeedASingularity::AlphaZero => 1.0,
            SeedASingularity::AlphaPi => 2.0,
        };
        put(out, &[ang.psi, ang.alpha_n, ang.phi, code]);
        Ok(())
    })?;
    let (angles, code) = m.head_and_column(py, 3)?;
    let code = code.mapv(|c| c as i64);
    Ok((angles.into_pyarray(py), scalar_or_array(py, code)?))
}

/// Seed A's matrix `b` (trajectory → body) from the angles in closed form (A-u0b); shape `(..., 3, 3)`.
#[pyfunction]
#[pyo3(signature = (psi, alpha_n, phi))]
pub fn seed_a_b_matrix<'py>(
    py: Python<'py>,
    psi: &Bound<'py, PyAny>,
    alpha_n: &Bound<'py, PyAny>,
    phi: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [
            arg(psi, "psi", S),
            arg(alpha_n, "alpha_n", S),
            arg(phi, "phi", S),
        ],
        M,
        |[a, b, c], out| {
            let ang = SeedAAngles {
                psi: scalar(a)?,
                alpha_n: scalar(b)?,
                phi: scalar(c)?,
            };
            put_m(out, &ang.b_matrix());
            Ok(())
        },
    )?
    .into_array(py)
}

/// Angle(s) wrapped to (−π, π].
#[pyfunction]
#[pyo3(signature = (x))]
#[pyo3(name = "wrap_pi")]
pub fn py_wrap_pi<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    map(py, [arg(x, "x", S)], S, |[a], out: &mut [f64]| {
        put(out, &[wrap_pi(scalar(a)?)]);
        Ok(())
    })?
    .into_scalar_or_array(py)
}

// ----- seed B angles ---------------------------------------------------------------------------------

/// Seed B attitude `q_zb = q_Y(δ + π/2) ⊗ q_Z(β) ⊗ q_X(γ)` (body → CZ, B-u3) from angles (rad).
#[pyfunction]
#[pyo3(signature = (gamma, delta, beta))]
pub fn seed_b_to_quat<'py>(
    py: Python<'py>,
    gamma: &Bound<'py, PyAny>,
    delta: &Bound<'py, PyAny>,
    beta: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [
            arg(gamma, "gamma", S),
            arg(delta, "delta", S),
            arg(beta, "beta", S),
        ],
        Q,
        |[a, b, c], out| {
            let ang = SeedBAngles {
                gamma: scalar(a)?,
                delta: scalar(b)?,
                beta: scalar(c)?,
            };
            put_q(out, &ang.to_quat().into_inner());
            Ok(())
        },
    )?
    .into_array(py)
}

/// Seed B angles of `q_zb`: `(angles, singular)` with `angles[..., :] = (γ, δ, β)` (rad) and
/// `singular` true at β = ±π/2 (γ set to 0).
#[pyfunction]
#[pyo3(signature = (q_zb))]
pub fn seed_b_from_quat<'py>(
    py: Python<'py>,
    q_zb: &Bound<'py, PyAny>,
) -> PyResult<(Arr<'py>, Bound<'py, PyAny>)> {
    let m = map(py, [arg(q_zb, "q_zb", Q)], &[4], |[a], out| {
        let (ang, singular) = SeedBAngles::from_quat(&uq(a)?);
        put(
            out,
            &[
                ang.gamma,
                ang.delta,
                ang.beta,
                if singular { 1.0 } else { 0.0 },
            ],
        );
        Ok(())
    })?;
    let (angles, flag) = m.head_and_column(py, 3)?;
    let flag = flag.mapv(|c| c != 0.0);
    Ok((angles.into_pyarray(py), scalar_or_array(py, flag)?))
}

/// Seed B's matrix `a` (body → CZ) from the angles in closed form (B-u3).
#[pyfunction]
#[pyo3(signature = (gamma, delta, beta))]
pub fn seed_b_a_matrix<'py>(
    py: Python<'py>,
    gamma: &Bound<'py, PyAny>,
    delta: &Bound<'py, PyAny>,
    beta: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [
            arg(gamma, "gamma", S),
            arg(delta, "delta", S),
            arg(beta, "beta", S),
        ],
        M,
        |[a, b, c], out| {
            let ang = SeedBAngles {
                gamma: scalar(a)?,
                delta: scalar(b)?,
                beta: scalar(c)?,
            };
            put_m(out, &ang.a_matrix());
            Ok(())
        },
    )?
    .into_array(py)
}

// ----- vector ----------------------------------------------------------------------------------------

/// `v` scaled down (never up) so that `|v_k| <= limit_k` for every component, keeping its direction.
#[pyfunction]
#[pyo3(signature = (v, limit))]
pub fn vector_saturate_box<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    limit: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [arg(v, "v", V), arg(limit, "limit", V)],
        V,
        |[a, b], out| {
            let lim = v3(b)?;
            if lim.iter().any(|x| *x < 0.0) {
                return Err("`limit` components must be >= 0".to_owned());
            }
            put_v(out, &vector::saturate_box(&v3(a)?, &lim));
            Ok(())
        },
    )?
    .into_array(py)
}

/// `v` scaled down so that `|v| <= limit`, keeping its direction.
#[pyfunction]
#[pyo3(signature = (v, limit))]
pub fn vector_saturate_norm<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    limit: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    map(
        py,
        [arg(v, "v", V), arg(limit, "limit", S)],
        V,
        |[a, b], out| {
            let lim = scalar(b)?;
            if lim < 0.0 {
                return Err("`limit` must be >= 0".to_owned());
            }
            put_v(out, &vector::saturate_norm(&v3(a)?, lim));
            Ok(())
        },
    )?
    .into_array(py)
}

// ----- AttitudePropagator ----------------------------------------------------------------------------

/// Config + state of the sample-by-sample propagator in one scalar type.
#[derive(Clone, Copy)]
struct PropagatorCore<T: Real> {
    dt_s: T,
    q: UnitQuaternion<T>,
    q0: UnitQuaternion<T>,
}

fn propagator_core<T: Real>(dt_s: f64, q0: [f64; 4]) -> Option<PropagatorCore<T>> {
    let [w, x, y, z] = q0;
    let q = quat::from_wxyz(T::lit(w), T::lit(x), T::lit(y), T::lit(z))?;
    Some(PropagatorCore {
        dt_s: T::lit(dt_s),
        q,
        q0: q,
    })
}

/// Fixed-step attitude propagator: `q_ib ← q_ib ⊗ exp(½ ω_b dt)` per `step(omega_b)` (the Rust
/// `math::propagate::propagate`), holding `dt_s` and the attitude. `precision` is `"f64"` or `"f32"`
/// (the flight scalar type). The constructor validates with the core's checks (→ `adcs.ConfigError`
/// naming the field); `step` cannot fail on values (the flight function reports a non-finite rate by
/// returning `False`), only on a wrong shape.
#[pyclass(module = "adcs.math.propagate", name = "AttitudePropagator")]
pub struct AttitudePropagator {
    inner: Prec<PropagatorCore<f32>, PropagatorCore<f64>>,
    steps: u64,
}

#[pymethods]
impl AttitudePropagator {
    #[new]
    #[pyo3(signature = (dt_s, q0 = None, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        dt_s: f64,
        q0: Option<&Bound<'_, PyAny>>,
        precision: &str,
    ) -> PyResult<Self> {
        check::positive(dt_s, "dt_s").cfg(py, "AttitudePropagator")?;
        let q = opt_q4(py, q0, "q0")?.unwrap_or([1.0, 0.0, 0.0, 0.0]);
        let bad_q = || input_error(py, "`q0` is not a finite quaternion of nonzero norm");
        let inner = prec_new!(py, precision, |T| propagator_core::<T>(dt_s, q)
            .ok_or_else(bad_q)?);
        Ok(Self { inner, steps: 0 })
    }

    /// Advances one step with body rate `omega_b` (rad/s, 3 floats). Returns False (state unchanged) for
    /// a non-finite rate, as the Rust function does.
    #[pyo3(signature = (omega_b))]
    fn step(&mut self, omega_b: &Bound<'_, PyAny>) -> PyResult<bool> {
        let w = vec3_any(omega_b, "omega_b")?;
        let ok = prec!(&mut self.inner, |c| propagate::propagate(
            &mut c.q,
            &cv3(w),
            c.dt_s
        ));
        self.steps += u64::from(ok);
        Ok(ok)
    }

    /// Restores the initial attitude and the step count.
    fn reset(&mut self) {
        prec!(&mut self.inner, |c| c.q = c.q0);
        self.steps = 0;
    }

    /// Current attitude `q_ib`, scalar first, shape (4,).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let q = prec!(&self.inner, |c| q_wxyz(&c.q));
        numpy::PyArray1::from_slice(py, &q)
    }

    /// Fixed step (s).
    #[getter]
    fn dt_s(&self) -> f64 {
        prec!(&self.inner, |c| c.dt_s.to_f64())
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }

    /// Number of successful steps since construction or `reset()`.
    #[getter]
    fn steps(&self) -> u64 {
        self.steps
    }

    fn __repr__(&self) -> String {
        format!(
            "AttitudePropagator(dt_s={}, precision='{}', steps={})",
            self.dt_s(),
            self.precision(),
            self.steps
        )
    }
}

/// Adds every function of this file to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(quat_from_wxyz, m)?)?;
    m.add_function(wrap_pyfunction!(quat_multiply, m)?)?;
    m.add_function(wrap_pyfunction!(quat_conjugate, m)?)?;
    m.add_function(wrap_pyfunction!(quat_rotate, m)?)?;
    m.add_function(wrap_pyfunction!(quat_elementary_x, m)?)?;
    m.add_function(wrap_pyfunction!(quat_elementary_y, m)?)?;
    m.add_function(wrap_pyfunction!(quat_elementary_z, m)?)?;
    m.add_function(wrap_pyfunction!(quat_shortest, m)?)?;
    m.add_function(wrap_pyfunction!(quat_error_quat, m)?)?;
    m.add_function(wrap_pyfunction!(quat_angle, m)?)?;
    m.add_function(wrap_pyfunction!(quat_phi, m)?)?;
    m.add_function(wrap_pyfunction!(quat_phi_from_dcm, m)?)?;
    m.add_function(wrap_pyfunction!(quat_qdot, m)?)?;
    m.add_function(wrap_pyfunction!(quat_rate_from_qdot, m)?)?;
    m.add_function(wrap_pyfunction!(quat_is_valid, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_exp_rotation, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_propagate, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_propagate_rotating_frame, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_integrate, m)?)?;
    m.add_function(wrap_pyfunction!(dcm_from_quat, m)?)?;
    m.add_function(wrap_pyfunction!(dcm_seed_a_b, m)?)?;
    m.add_function(wrap_pyfunction!(dcm_to_quat, m)?)?;
    m.add_function(wrap_pyfunction!(seed_a_to_quat, m)?)?;
    m.add_function(wrap_pyfunction!(seed_a_from_quat, m)?)?;
    m.add_function(wrap_pyfunction!(seed_a_b_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(py_wrap_pi, m)?)?;
    m.add_function(wrap_pyfunction!(seed_b_to_quat, m)?)?;
    m.add_function(wrap_pyfunction!(seed_b_from_quat, m)?)?;
    m.add_function(wrap_pyfunction!(seed_b_a_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(vector_saturate_box, m)?)?;
    m.add_function(wrap_pyfunction!(vector_saturate_norm, m)?)?;
    m.add_class::<AttitudePropagator>()?;
    Ok(())
}
