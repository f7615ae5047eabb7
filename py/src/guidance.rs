//! Wrappers of `adcs_core::guidance` (Python `adcs.guidance`): seed A's quintic quaternion program (`Quintic`, plan and
//! evaluate, vectorised over times), the inverse-dynamics torque of seed A eq. (9) (`InverseDynamics`, with
//! the onboard `GgAeroModel` or no disturbance), duty-cycle re-planning (`Replan`, variants 1/2 with the
//! terminal hold), and the Fourier torque programme with its energy (`FourierProgram`).
//!
//! Quaternions are `q_ob` (body → orbital, scalar first); rates relative to the orbital frame are
//! `omega_rel_b`. Planning returns `None` where Rust returns `None` (non-finite input, non-positive
//! duration); vectorised evaluation reports an unusable point with `valid = False` (NaN values) in that
//! row rather than raising, as the flight code reports it in its status.

use crate::arrays::{
    Col, arg, arg_nonfinite, fixed, map, scalar, split_or_none, to_f64_array, vec3_any,
};
use crate::convert::{flagged, opt_q4, opt_vec3, put, q_of, q4_any, to_f64, v3, vec3_or_zero};
use crate::errors::{ConfigResultExt, config_error, input_error};
use crate::precision::{Prec, prec, prec_map, prec_new};
use adcs_core::ConfigError;
use adcs_core::Real;
use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
use adcs_core::guidance::fourier::{self, FourierConfig, FourierParams, FourierState};
use adcs_core::guidance::inverse_dynamics::{
    self as id, GgAeroModel as CoreGgAero, GgAeroParams, InverseDynamicsConfig, NoDisturbance,
};
use adcs_core::guidance::quintic::{BoundaryState, ProgramPoint, Quintic as CoreQuintic};
use adcs_core::guidance::replan::{
    self as rp, ReplanConfig, ReplanInput, ReplanParams, ReplanState, ReplanVariant,
    StartAcceleration,
};
use adcs_core::math::quat;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn q4<T: Real>(q: &Quaternion<T>) -> [f64; 4] {
    [q.w.to_f64(), q.i.to_f64(), q.j.to_f64(), q.k.to_f64()]
}

/// A finite row quaternion, normalised, or `Err` (for the model functions, which reject bad input).
fn unit_row<T: Real>(row: &[f64]) -> Result<UnitQuaternion<T>, String> {
    let [w, x, y, z] = fixed::<4>(row)?;
    quat::from_wxyz(T::lit(w), T::lit(x), T::lit(y), T::lit(z))
        .ok_or_else(|| "not a rotation: quaternion norm below 1e-6".to_owned())
}

/// `q` if it is a rotation or holds NaN/Inf (the flight code then reports no value); a finite quaternion
/// of (near) zero norm raises `InputError` naming `name` (the flight types hold unit quaternions only,
/// so the binding is where such an input must stop).
fn rotation_or_nan(py: Python<'_>, q: [f64; 4], name: &str) -> PyResult<[f64; 4]> {
    if q.iter().all(|x| x.is_finite()) && unit_row::<f64>(&q).is_err() {
        return Err(input_error(
            py,
            format!(
                "`{name}` = {q:?}: not a rotation (norm below 1e-6, or too large to normalise); \
                 allowed: a quaternion (w, x, y, z) of non-zero finite norm"
            ),
        ));
    }
    Ok(q)
}

fn boundary<T: Real>(q: [f64; 4], w: [f64; 3], wd: [f64; 3]) -> BoundaryState<T> {
    BoundaryState {
        q_ob: q_of(q),
        omega_rel_b: v3(w),
        omega_dot_rel_b: v3(wd),
    }
}

// --- quintic ------------------------------------------------------------------------------------------

/// A quintic program in either precision.
type QInner = Prec<CoreQuintic<f32>, CoreQuintic<f64>>;

/// Columns of a program point: `q_ob, qdot, qddot (4)`, `omega_rel_b, omega_dot_rel_b (3)`; a row with no
/// point is NaN throughout (`arrays::split_or_none`).
const POINT_COLS: &[(&str, Col)] = &[
    ("q_ob", Col::F(4)),
    ("qdot", Col::F(4)),
    ("qddot", Col::F(4)),
    ("omega_rel_b", Col::F(3)),
    ("omega_dot_rel_b", Col::F(3)),
];

fn point_row<T: Real>(p: Option<ProgramPoint<T>>, out: &mut [f64]) {
    match p {
        Some(p) => put(
            out,
            q4(p.q_ob.as_ref())
                .into_iter()
                .chain(q4(&p.qdot))
                .chain(q4(&p.qddot))
                .chain(to_f64(&p.omega_rel_b))
                .chain(to_f64(&p.omega_dot_rel_b)),
        ),
        None => put(out, std::iter::repeat_n(f64::NAN, 18)),
    }
}

/// Seed A's quintic quaternion program (`adcs_core::guidance::quintic::Quintic`), eqs. (7)–(8): a quintic
/// per component with closed-form coefficients from `q, q̇, q̈` at both ends, normalised on evaluation. Build
/// one with `Quintic.plan(...)` or `Quintic.plan_from_derivatives(...)`.
#[pyclass(module = "adcs.guidance", name = "Quintic", frozen)]
pub struct Quintic {
    inner: QInner,
}

impl Quintic {
    fn precision_str(&self) -> &'static str {
        self.inner.precision()
    }
}

#[pymethods]
impl Quintic {
    /// Plans from `q_start_ob` at `t_start_s` to `q_end_ob` at `t_start_s + duration_s` with the rates
    /// `omega_rel_*_b` (rad/s) and accelerations `omega_dot_rel_*_b` (rad/s²) relative to the orbital frame
    /// (zero when omitted: rest to rest), in local time, along the shorter rotation. `None` when an input
    /// is non-finite or the duration is not positive (as `Quintic::plan`); a finite quaternion of zero
    /// norm (below 1e-6) raises `InputError` naming it.
    #[staticmethod]
    #[pyo3(signature = (q_start_ob, q_end_ob, t_start_s, duration_s, omega_rel_start_b = None, omega_dot_rel_start_b = None, omega_rel_end_b = None, omega_dot_rel_end_b = None, *, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        py: Python<'_>,
        q_start_ob: &Bound<'_, PyAny>,
        q_end_ob: &Bound<'_, PyAny>,
        t_start_s: f64,
        duration_s: f64,
        omega_rel_start_b: Option<&Bound<'_, PyAny>>,
        omega_dot_rel_start_b: Option<&Bound<'_, PyAny>>,
        omega_rel_end_b: Option<&Bound<'_, PyAny>>,
        omega_dot_rel_end_b: Option<&Bound<'_, PyAny>>,
        precision: &str,
    ) -> PyResult<Option<Self>> {
        let q0 = rotation_or_nan(py, q4_any(py, q_start_ob, "q_start_ob")?, "q_start_ob")?;
        let qk = rotation_or_nan(py, q4_any(py, q_end_ob, "q_end_ob")?, "q_end_ob")?;
        let w0 = vec3_or_zero(omega_rel_start_b, "omega_rel_start_b")?;
        let wd0 = vec3_or_zero(omega_dot_rel_start_b, "omega_dot_rel_start_b")?;
        let wk = vec3_or_zero(omega_rel_end_b, "omega_rel_end_b")?;
        let wdk = vec3_or_zero(omega_dot_rel_end_b, "omega_dot_rel_end_b")?;
        let inner: Prec<_, _> = prec_new!(py, precision, |T| CoreQuintic::plan(
            &boundary::<T>(q0, w0, wd0),
            &boundary(qk, wk, wdk),
            T::lit(t_start_s),
            T::lit(duration_s),
        ));
        let inner = match inner {
            Prec::F32(p) => p.map(Prec::F32),
            Prec::F64(p) => p.map(Prec::F64),
        };
        Ok(inner.map(|inner| Self { inner }))
    }

    /// Closed form from explicit boundary values `start`, `end`, each (3, 4): rows `q, q̇, q̈` (no sign
    /// choice, no normalisation). `None` in the cases of `plan`.
    #[staticmethod]
    #[pyo3(signature = (start, end, t_start_s, duration_s, *, precision = "f64"))]
    fn plan_from_derivatives(
        py: Python<'_>,
        start: &Bound<'_, PyAny>,
        end: &Bound<'_, PyAny>,
        t_start_s: f64,
        duration_s: f64,
        precision: &str,
    ) -> PyResult<Option<Self>> {
        let rows = |obj: &Bound<'_, PyAny>, name: &str| -> PyResult<[[f64; 4]; 3]> {
            let a = to_f64_array(obj, name)?;
            let ro = a.try_readonly()?;
            let v = ro.as_array();
            if v.shape() != [3, 4] {
                return Err(input_error(
                    py,
                    format!("`{name}` must have shape (3, 4); got {:?}", v.shape()),
                ));
            }
            let mut out = [[0.0; 4]; 3];
            for (o, x) in out.iter_mut().flatten().zip(v.iter()) {
                *o = *x;
            }
            Ok(out)
        };
        let s = rows(start, "start")?;
        let e = rows(end, "end")?;
        fn qs<T: Real>(r: [[f64; 4]; 3]) -> [Quaternion<T>; 3] {
            r.map(|[w, x, y, z]| Quaternion::new(T::lit(w), T::lit(x), T::lit(y), T::lit(z)))
        }
        let inner: Prec<_, _> = prec_new!(py, precision, |T| {
            CoreQuintic::plan_from_derivatives(
                qs::<T>(s),
                qs(e),
                T::lit(t_start_s),
                T::lit(duration_s),
            )
        });
        let inner = match inner {
            Prec::F32(p) => p.map(Prec::F32),
            Prec::F64(p) => p.map(Prec::F64),
        };
        Ok(inner.map(|inner| Self { inner }))
    }

    /// Normalised program at `t_s` (a float or an array; clamped to `[t_start_s, t_end_s]`): a dict of
    /// `q_ob`, `qdot`, `qddot` (..., 4), `omega_rel_b`, `omega_dot_rel_b` (..., 3). Where the flight code
    /// returns no point (NaN time, `|μ|` below the norm guard): `None` for one time, NaN rows in a batch.
    /// Times are numbers of seconds: a string, a `datetime64` (`NaT` too) or a complex number raises
    /// `InputError` naming `t_s`.
    #[pyo3(signature = (t_s))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t_s: &Bound<'py, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        let inner = self.inner;
        let m = map(
            py,
            [arg_nonfinite(t_s, "t_s", &[])],
            &[18],
            |[t], out: &mut [f64]| {
                let t = scalar(t)?;
                prec!(&inner, |p, T| point_row(p.evaluate(T::lit(t)), out));
                Ok(())
            },
        )?;
        split_or_none(py, m, POINT_COLS)
    }

    /// Raw polynomial `[μ, μ̇, μ̈]` at `t_s` (no clamping, no normalisation): shape (..., 3, 4).
    #[pyo3(signature = (t_s))]
    fn evaluate_raw<'py>(
        &self,
        py: Python<'py>,
        t_s: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let inner = self.inner;
        map(
            py,
            [arg(t_s, "t_s", &[])],
            &[3, 4],
            |[t], out: &mut [f64]| {
                let t = scalar(t)?;
                let v: Vec<f64> = prec!(&inner, |p, T| p
                    .evaluate_raw(T::lit(t))
                    .iter()
                    .flat_map(q4)
                    .collect());
                put(out, v);
                Ok(())
            },
        )?
        .into_array(py)
    }

    /// The same polynomial in powers of absolute time (seed A variant 1, eqs. (13)–(14)).
    fn to_absolute_time(&self) -> Self {
        Self {
            inner: prec_map!(self.inner, |p| p.to_absolute_time()),
        }
    }

    /// Coefficients `c₀..c₅` (6, 4), scalar part first.
    #[getter]
    fn coeff<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let v: Vec<f64> = prec!(&self.inner, |p| p.coeff.iter().flat_map(q4).collect());
        let a = numpy::ndarray::ArrayD::from_shape_vec(numpy::ndarray::IxDyn(&[6, 4]), v)
            .map_err(|e| input_error(py, format!("internal shape error: {e}")))?;
        Ok(numpy::IntoPyArray::into_pyarray(a, py))
    }

    /// Origin of the power basis (s).
    #[getter]
    fn t_origin_s(&self) -> f64 {
        prec!(&self.inner, |p| p.t_origin_s.to_f64())
    }

    /// Start of validity (s).
    #[getter]
    fn t_start_s(&self) -> f64 {
        prec!(&self.inner, |p| p.t_start_s.to_f64())
    }

    /// End of validity (s).
    #[getter]
    fn t_end_s(&self) -> f64 {
        prec!(&self.inner, |p| p.t_end_s.to_f64())
    }

    /// `t_end_s − t_start_s` (s).
    #[getter]
    fn duration_s(&self) -> f64 {
        prec!(&self.inner, |p| p.duration_s().to_f64())
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.precision_str()
    }

    fn __repr__(&self) -> String {
        format!(
            "Quintic(t_start_s={}, t_end_s={}, t_origin_s={}, precision={:?})",
            self.t_start_s(),
            self.t_end_s(),
            self.t_origin_s(),
            self.precision_str()
        )
    }
}

// --- disturbance model and inverse dynamics -----------------------------------------------------------

/// The disturbance model in either precision.
type GgInner = Prec<CoreGgAero<f32>, CoreGgAero<f64>>;

/// Onboard gravity-gradient (A-u2) + box aerodynamic (A-u3) torque model of seed A on a circular orbit
/// (`adcs_core::guidance::inverse_dynamics::GgAeroModel`): `M_gr = 3ω₀² ê_r × (J ê_r)`,
/// `M_a = −drag_force_n · S̃ · (r_d × v̂)`. The torque methods are vectorised over attitudes `q_ob` (..., 4).
#[pyclass(module = "adcs.guidance", name = "GgAeroModel", frozen)]
pub struct GgAeroModel {
    inner: GgInner,
}

#[pymethods]
impl GgAeroModel {
    #[new]
    #[pyo3(signature = (inertia_kgm2, orbit_rate_rad_s, drag_force_n, lx_over_ly, lx_over_lz, cop_offset_b_m, *, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        inertia_kgm2: &Bound<'_, PyAny>,
        orbit_rate_rad_s: f64,
        drag_force_n: f64,
        lx_over_ly: f64,
        lx_over_lz: f64,
        cop_offset_b_m: &Bound<'_, PyAny>,
        precision: &str,
    ) -> PyResult<Self> {
        let j = vec3_any(inertia_kgm2, "inertia_kgm2")?;
        let r = vec3_any(cop_offset_b_m, "cop_offset_b_m")?;
        fn mk<T: Real>(
            py: Python<'_>,
            j: [f64; 3],
            w0: f64,
            f: f64,
            a: f64,
            b: f64,
            r: [f64; 3],
        ) -> PyResult<CoreGgAero<T>> {
            CoreGgAero::new(GgAeroParams {
                inertia_kgm2: v3(j),
                orbit_rate_rad_s: T::lit(w0),
                drag_force_n: T::lit(f),
                lx_over_ly: T::lit(a),
                lx_over_lz: T::lit(b),
                cop_offset_b_m: v3(r),
            })
            .cfg(py, "GgAeroModel")
        }
        let (w0, f, a, b) = (orbit_rate_rad_s, drag_force_n, lx_over_ly, lx_over_lz);
        let inner = prec_new!(py, precision, |T| mk::<T>(py, j, w0, f, a, b, r)?);
        Ok(Self { inner })
    }

    /// Gravity-gradient torque (N·m, body) at `q_ob` (..., 4): (..., 3).
    fn gravity_gradient_b<'py>(
        &self,
        py: Python<'py>,
        q_ob: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.eval(py, q_ob, 0)
    }

    /// Aerodynamic torque (N·m, body) at `q_ob` (..., 4): (..., 3).
    fn aero_b<'py>(
        &self,
        py: Python<'py>,
        q_ob: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.eval(py, q_ob, 1)
    }

    /// Both together (the `DisturbanceModel::torque_b` the inverse dynamics compensates): (..., 3).
    fn torque_b<'py>(
        &self,
        py: Python<'py>,
        q_ob: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.eval(py, q_ob, 2)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

impl GgAeroModel {
    fn eval<'py>(
        &self,
        py: Python<'py>,
        q_ob: &Bound<'py, PyAny>,
        which: u8,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        use adcs_core::guidance::inverse_dynamics::DisturbanceModel;
        fn one<T: Real>(m: &CoreGgAero<T>, q: &UnitQuaternion<T>, which: u8) -> [f64; 3] {
            to_f64(&match which {
                0 => m.gravity_gradient_b(q),
                1 => m.aero_b(q),
                _ => m.torque_b(q, &nalgebra::Vector3::zeros(), T::zero()),
            })
        }
        let inner = self.inner;
        map(
            py,
            [arg(q_ob, "q_ob", &[4])],
            &[3],
            |[q], out: &mut [f64]| {
                let v = prec!(&inner, |m, T| one(m, &unit_row::<T>(q)?, which));
                put(out, v);
                Ok(())
            },
        )?
        .into_array(py)
    }
}

#[derive(Clone, Copy)]
struct IdCore<T: Real> {
    cfg: InverseDynamicsConfig<T>,
    model: Option<CoreGgAero<T>>,
}

const ID_COLS: &[(&str, Col)] = &[
    ("torque_b_nm", Col::F(3)),
    ("disturbance_b_nm", Col::F(3)),
    ("omega_ib_b", Col::F(3)),
    ("omega_dot_ib_b", Col::F(3)),
];

fn id_row<T: Real>(c: &IdCore<T>, p: &ProgramPoint<T>, t: T, out: &mut [f64]) {
    let o = match &c.model {
        Some(m) => id::torque(&c.cfg, m, p, t),
        None => id::torque(&c.cfg, &NoDisturbance, p, t),
    };
    if !o.valid {
        // The flight code's safe output is zeros; the query reports "no value" (NaN row).
        return invalid_id_row(out);
    }
    put(
        out,
        to_f64(&o.torque_b_nm)
            .into_iter()
            .chain(to_f64(&o.disturbance_b_nm))
            .chain(to_f64(&o.omega_ib_b))
            .chain(to_f64(&o.omega_dot_ib_b)),
    );
}

/// A wrapper core that compensates an onboard disturbance model.
trait Compensates<T: Real> {
    fn set_model(&mut self, m: CoreGgAero<T>);
}

impl<T: Real> Compensates<T> for IdCore<T> {
    fn set_model(&mut self, m: CoreGgAero<T>) {
        self.model = Some(m);
    }
}

impl<T: Real> Compensates<T> for Box<RpCore<T>> {
    fn set_model(&mut self, m: CoreGgAero<T>) {
        self.model = Some(m);
    }
}

/// `inner` compensating `model` (if given), which must have the same precision.
fn with_model<A: Compensates<f32>, B: Compensates<f64>>(
    py: Python<'_>,
    inner: Prec<A, B>,
    model: Option<&GgAeroModel>,
) -> PyResult<Prec<A, B>> {
    let Some(m) = model else {
        return Ok(inner);
    };
    match inner.zip(m.inner) {
        Some(Prec::F32((mut c, m))) => {
            c.set_model(m);
            Ok(Prec::F32(c))
        }
        Some(Prec::F64((mut c, m))) => {
            c.set_model(m);
            Ok(Prec::F64(c))
        }
        None => Err(input_error(
            py,
            "`model` must have the same precision as the law",
        )),
    }
}

fn point_of<T: Real>(q: [f64; 4], w: [f64; 3], wd: [f64; 3]) -> ProgramPoint<T> {
    let b = boundary::<T>(q, w, wd);
    let [_, qdot, qddot] = b.derivatives(false);
    ProgramPoint {
        q_ob: b.q_ob,
        qdot,
        qddot,
        omega_rel_b: b.omega_rel_b,
        omega_dot_rel_b: b.omega_dot_rel_b,
    }
}

fn invalid_id_row(out: &mut [f64]) {
    put(out, std::iter::repeat_n(f64::NAN, 12));
}

/// Inverse-dynamics control torque of seed A eq. (9) in the (A-d3) form
/// (`adcs_core::guidance::inverse_dynamics::torque`): `M = J (ω̇_rel + ω_orb × ω_rel) + ω × Jω − M_dist`,
/// with `ω_orb = A(q_ob)(0, ω₀, 0)`, compensating `model` (a `GgAeroModel`) or nothing.
#[pyclass(module = "adcs.guidance", name = "InverseDynamics", frozen)]
pub struct InverseDynamics {
    inner: Prec<IdCore<f32>, IdCore<f64>>,
}

#[pymethods]
impl InverseDynamics {
    #[new]
    #[pyo3(signature = (inertia_kgm2, orbit_rate_rad_s, model = None, *, precision = "f64"))]
    fn new(
        py: Python<'_>,
        inertia_kgm2: &Bound<'_, PyAny>,
        orbit_rate_rad_s: f64,
        model: Option<&GgAeroModel>,
        precision: &str,
    ) -> PyResult<Self> {
        let j = vec3_any(inertia_kgm2, "inertia_kgm2")?;
        let inner = prec_new!(py, precision, |T| IdCore::<T> {
            cfg: InverseDynamicsConfig::new(v3(j), T::lit(orbit_rate_rad_s))
                .cfg(py, "InverseDynamicsConfig")?,
            model: None,
        });
        let inner = with_model(py, inner, model)?;
        Ok(Self { inner })
    }

    /// Torque along program points given as `q_ob` (..., 4), `omega_rel_b`, `omega_dot_rel_b` (..., 3) at
    /// `t_s`, broadcast together. Returns `torque_b_nm`, `disturbance_b_nm`, `omega_ib_b`, `omega_dot_ib_b`
    /// (..., 3). NaN passes to the flight code, which rejects the point: `None` for one point, a NaN row
    /// in a batch; a finite `q_ob` of zero norm (below 1e-6) raises `InputError` naming its row.
    #[pyo3(signature = (q_ob, omega_rel_b, omega_dot_rel_b, t_s = None))]
    fn torque<'py>(
        &self,
        py: Python<'py>,
        q_ob: &Bound<'py, PyAny>,
        omega_rel_b: &Bound<'py, PyAny>,
        omega_dot_rel_b: &Bound<'py, PyAny>,
        t_s: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        let zero = pyo3::types::PyFloat::new(py, 0.0).into_any();
        let t_s = t_s.unwrap_or(&zero);
        let inner = self.inner;
        let m = map(
            py,
            [
                arg_nonfinite(q_ob, "q_ob", &[4]),
                arg_nonfinite(omega_rel_b, "omega_rel_b", &[3]),
                arg_nonfinite(omega_dot_rel_b, "omega_dot_rel_b", &[3]),
                arg_nonfinite(t_s, "t_s", &[]),
            ],
            &[12],
            |[q, w, wd, t], out: &mut [f64]| {
                let (q, w, wd, t) = (fixed::<4>(q)?, fixed::<3>(w)?, fixed::<3>(wd)?, scalar(t)?);
                if q.iter().all(|x| x.is_finite()) {
                    unit_row::<f64>(&q)?;
                }
                prec!(&inner, |c, T| id_row(
                    c,
                    &point_of(q, w, wd),
                    T::lit(t),
                    out
                ));
                Ok(())
            },
        )?;
        split_or_none(py, m, ID_COLS)
    }

    /// Torque along `program` (a `Quintic` of the same precision) at times `t_s` (a float or an array):
    /// the program point at each time, then `torque`. A time where the program has no point, or whose
    /// point the flight code rejects: `None` for one time, a NaN row in a batch.
    #[pyo3(signature = (program, t_s))]
    fn torque_along<'py>(
        &self,
        py: Python<'py>,
        program: &Quintic,
        t_s: &Bound<'py, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        let pair = self
            .inner
            .zip(program.inner)
            .ok_or_else(|| input_error(py, "`program` must have the same precision as the law"))?;
        let m = map(
            py,
            [arg_nonfinite(t_s, "t_s", &[])],
            &[12],
            |[t], out: &mut [f64]| {
                let t = scalar(t)?;
                prec!(&pair, |(c, p), T| match p.evaluate(T::lit(t)) {
                    Some(pt) => id_row(c, &pt, T::lit(t), out),
                    None => invalid_id_row(out),
                });
                Ok(())
            },
        )?;
        split_or_none(py, m, ID_COLS)
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

/// Orbital-frame angular velocity in body axes, `A(q_ob)(0, ω₀, 0)` (`inverse_dynamics::orbit_rate_b`),
/// vectorised over `q_ob` (..., 4): (..., 3) rad/s.
#[pyfunction]
#[pyo3(signature = (q_ob, orbit_rate_rad_s))]
pub fn guidance_orbit_rate_b<'py>(
    py: Python<'py>,
    q_ob: &Bound<'py, PyAny>,
    orbit_rate_rad_s: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    map(
        py,
        [
            arg(q_ob, "q_ob", &[4]),
            arg(orbit_rate_rad_s, "orbit_rate_rad_s", &[]),
        ],
        &[3],
        |[q, w], out: &mut [f64]| {
            let q = unit_row::<f64>(q)?;
            put(out, to_f64(&id::orbit_rate_b(&q, scalar(w)?)));
            Ok(())
        },
    )?
    .into_array(py)
}

// --- re-planning --------------------------------------------------------------------------------------

#[derive(Clone, Copy)]
struct RpCore<T: Real> {
    cfg: ReplanConfig<T>,
    state: ReplanState<T>,
    model: Option<CoreGgAero<T>>,
}

/// Config arguments of `Replan` in f64.
struct RpArgs {
    variant: ReplanVariant,
    start_acceleration: StartAcceleration,
    n_skv: u32,
    duration_s: f64,
    dt_s: f64,
    q_target: [f64; 4],
    w_target: [f64; 3],
    wd_target: [f64; 3],
    handover_remaining_s: f64,
    inertia: [f64; 3],
    orbit_rate: f64,
    kp: [f64; 3],
    kd: [f64; 3],
    integral: Option<([f64; 3], [f64; 3])>,
    max_torque: [f64; 3],
}

fn rp_core<T: Real>(py: Python<'_>, a: &RpArgs) -> PyResult<RpCore<T>> {
    let j = v3::<T>(a.inertia);
    let mut hold = TrackingConfig::new(
        Matrix3::from_diagonal(&j),
        PdGains {
            kp: v3(a.kp),
            kd: v3(a.kd),
        },
        v3(a.max_torque),
        T::lit(a.dt_s),
    )
    .cfg(py, "TrackingConfig (hold)")?;
    if let Some((ki, lim)) = a.integral {
        hold = hold
            .with_integral(v3(ki), v3(lim))
            .cfg(py, "TrackingConfig (hold)")?;
    }
    let params = ReplanParams {
        variant: a.variant,
        start_acceleration: a.start_acceleration,
        n_skv: a.n_skv,
        duration_s: T::lit(a.duration_s),
        dt_s: T::lit(a.dt_s),
        target: boundary(a.q_target, a.w_target, a.wd_target),
        handover_remaining_s: T::lit(a.handover_remaining_s),
        dynamics: InverseDynamicsConfig::new(j, T::lit(a.orbit_rate))
            .cfg(py, "InverseDynamicsConfig")?,
        hold,
        max_torque_b_nm: v3(a.max_torque),
    };
    Ok(RpCore {
        cfg: ReplanConfig::new(params).cfg(py, "ReplanConfig")?,
        state: ReplanState::default(),
        model: None,
    })
}

struct RpOut {
    torque: [f64; 3],
    hold: bool,
    replanned: bool,
    q: [f64; 4],
    w: [f64; 3],
    status: u32,
}

fn rp_step<T: Real>(c: &mut RpCore<T>, q: Option<[f64; 4]>, w: Option<[f64; 3]>) -> RpOut {
    let (omega_ib_b, rate_valid) = flagged(w);
    let input = ReplanInput {
        q_ob: q.map_or_else(UnitQuaternion::identity, q_of),
        omega_ib_b,
        attitude_valid: q.is_some(),
        rate_valid,
    };
    let o = match &c.model {
        Some(m) => rp::step(&c.cfg, &mut c.state, &input, m),
        None => rp::step(&c.cfg, &mut c.state, &input, &NoDisturbance),
    };
    RpOut {
        torque: to_f64(&o.torque_b_nm),
        hold: o.phase == rp::Phase::Hold,
        replanned: o.replanned,
        q: q4(o.q_ob_program.as_ref()),
        w: to_f64(&o.omega_rel_b_program),
        status: o.status.bits(),
    }
}

/// Duty-cycle re-planning of seed A (`adcs_core::guidance::replan`): the manoeuvre of `duration_s` is cut
/// into `n_skv` segments; at each segment start a quintic program is re-planned from the estimate to the
/// target `q_target_ob` (at rest in the orbital frame unless target rates are given), written in absolute
/// time (`variant=1`, eqs. (13)–(14)) or local time (`variant=2`, eq. (15)), and its inverse-dynamics
/// torque is commanded; once the remaining time is ≤ `handover_remaining_s` (and from `duration_s` on) a
/// quaternion-feedback hold (`hold_kp`, `hold_kd`, optional `hold_ki`) regulates to the target.
/// `step(q_ob, omega_ib_b, ...)` is called every `dt_s`.
#[pyclass(module = "adcs.guidance", name = "Replan")]
pub struct Replan {
    inner: Prec<Box<RpCore<f32>>, Box<RpCore<f64>>>,
}

#[pymethods]
impl Replan {
    #[new]
    #[pyo3(signature = (variant, n_skv, duration_s, dt_s, q_target_ob, inertia_kgm2, orbit_rate_rad_s, hold_kp, hold_kd, max_torque_b_nm, *, start_acceleration = "previous", omega_rel_target_b = None, omega_dot_rel_target_b = None, handover_remaining_s = 0.0, hold_ki = None, hold_integral_limit_s = None, model = None, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        variant: u32,
        n_skv: u32,
        duration_s: f64,
        dt_s: f64,
        q_target_ob: &Bound<'_, PyAny>,
        inertia_kgm2: &Bound<'_, PyAny>,
        orbit_rate_rad_s: f64,
        hold_kp: &Bound<'_, PyAny>,
        hold_kd: &Bound<'_, PyAny>,
        max_torque_b_nm: &Bound<'_, PyAny>,
        start_acceleration: &str,
        omega_rel_target_b: Option<&Bound<'_, PyAny>>,
        omega_dot_rel_target_b: Option<&Bound<'_, PyAny>>,
        handover_remaining_s: f64,
        hold_ki: Option<&Bound<'_, PyAny>>,
        hold_integral_limit_s: Option<&Bound<'_, PyAny>>,
        model: Option<&GgAeroModel>,
        precision: &str,
    ) -> PyResult<Self> {
        let variant = match variant {
            1 => ReplanVariant::AbsoluteTime,
            2 => ReplanVariant::LocalTime,
            other => {
                return Err(input_error(
                    py,
                    format!("`variant` must be 1 (absolute time) or 2 (local time); got {other}"),
                ));
            }
        };
        let start_acceleration = match start_acceleration {
            "previous" => StartAcceleration::PreviousProgram,
            "zero" => StartAcceleration::Zero,
            other => {
                return Err(input_error(
                    py,
                    format!("`start_acceleration` must be \"previous\" or \"zero\"; got {other:?}"),
                ));
            }
        };
        let integral = match (hold_ki, hold_integral_limit_s) {
            (None, None) => None,
            (Some(k), Some(l)) => Some((
                vec3_any(k, "hold_ki")?,
                vec3_any(l, "hold_integral_limit_s")?,
            )),
            _ => {
                return Err(input_error(
                    py,
                    "`hold_ki` and `hold_integral_limit_s` must be given together",
                ));
            }
        };
        let a = RpArgs {
            variant,
            start_acceleration,
            n_skv,
            duration_s,
            dt_s,
            q_target: q4_any(py, q_target_ob, "q_target_ob")?,
            w_target: vec3_or_zero(omega_rel_target_b, "omega_rel_target_b")?,
            wd_target: vec3_or_zero(omega_dot_rel_target_b, "omega_dot_rel_target_b")?,
            handover_remaining_s,
            inertia: vec3_any(inertia_kgm2, "inertia_kgm2")?,
            orbit_rate: orbit_rate_rad_s,
            kp: vec3_any(hold_kp, "hold_kp")?,
            kd: vec3_any(hold_kd, "hold_kd")?,
            integral,
            max_torque: vec3_any(max_torque_b_nm, "max_torque_b_nm")?,
        };
        let inner = prec_new!(py, precision, |T| Box::new(rp_core::<T>(py, &a)?));
        let inner = with_model(py, inner, model)?;
        Ok(Self { inner })
    }

    /// One guidance step on the estimates `q_ob` (body → orbital) and `omega_ib_b` (absolute rate, rad/s);
    /// either `None` when unavailable. Never fails on values (NaN or `None` → the status names the input;
    /// no re-plan; the current program goes on).
    /// Returns `torque_b_nm`, `phase` (`"program"` or `"hold"`), `replanned`, `q_ob_program`,
    /// `omega_rel_b_program`, `status`.
    #[pyo3(signature = (q_ob, omega_ib_b))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        q_ob: Option<&Bound<'py, PyAny>>,
        omega_ib_b: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = opt_q4(py, q_ob, "q_ob")?;
        let w = opt_vec3(omega_ib_b, "omega_ib_b")?;
        let o = prec!(&mut self.inner, |c| rp_step(c, q, w));
        let d = PyDict::new(py);
        d.set_item("torque_b_nm", PyArray1::from_slice(py, &o.torque))?;
        d.set_item("phase", if o.hold { "hold" } else { "program" })?;
        d.set_item("replanned", o.replanned)?;
        d.set_item("q_ob_program", PyArray1::from_slice(py, &o.q))?;
        d.set_item("omega_rel_b_program", PyArray1::from_slice(py, &o.w))?;
        d.set_item("status", o.status)?;
        Ok(d)
    }

    /// Back to the manoeuvre start (no program, hold integrator zeroed).
    fn reset(&mut self) {
        prec!(&mut self.inner, |c| c.state = ReplanState::default())
    }

    /// The program being executed (`None` before the first plan).
    #[getter]
    fn program(&self) -> Option<Quintic> {
        match &self.inner {
            Prec::F32(c) => c.state.program.map(|p| Quintic {
                inner: Prec::F32(p),
            }),
            Prec::F64(c) => c.state.program.map(|p| Quintic {
                inner: Prec::F64(p),
            }),
        }
    }

    /// Steps taken since the manoeuvre start.
    #[getter]
    fn steps(&self) -> u32 {
        prec!(&self.inner, |c| c.state.step)
    }

    /// Number of segment starts handled.
    #[getter]
    fn segment(&self) -> u32 {
        prec!(&self.inner, |c| c.state.segment)
    }

    /// Segment length `duration_s / n_skv` (s).
    #[getter]
    fn segment_s(&self) -> f64 {
        prec!(&self.inner, |c| c.cfg.segment_s().to_f64())
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

// --- Fourier programme --------------------------------------------------------------------------------

/// Most harmonics a `FourierProgram` takes: the Rust type has a const number `M`; the binding uses
/// `M = 16` and pads with zero amplitudes, which add exactly zero to the series.
pub const MAX_HARMONICS: usize = 16;

/// Most steps `FourierProgram.run` records (44 bytes each).
const MAX_RUN_STEPS: f64 = 1e7;

#[derive(Clone, Copy)]
struct FpCore<T: Real> {
    cfg: FourierConfig<T, MAX_HARMONICS>,
    state: FourierState<T>,
}

fn fp_core<T: Real>(
    py: Python<'_>,
    a0: [f64; 3],
    amp: &[[f64; 3]],
    ph: &[[f64; 3]],
    duration_s: f64,
    dt_s: f64,
    lim: Option<[f64; 3]>,
) -> PyResult<FpCore<T>> {
    let mut a = [nalgebra::Vector3::<T>::zeros(); MAX_HARMONICS];
    let mut p = [nalgebra::Vector3::<T>::zeros(); MAX_HARMONICS];
    for (o, r) in a.iter_mut().zip(amp) {
        *o = v3(*r);
    }
    for (o, r) in p.iter_mut().zip(ph) {
        *o = v3(*r);
    }
    let cfg = FourierConfig::new(FourierParams {
        a0_b_nm: v3(a0),
        amplitude_b_nm: a,
        phase_b_rad: p,
        duration_s: T::lit(duration_s),
        dt_s: T::lit(dt_s),
        max_torque_b_nm: lim.map(v3),
    })
    .cfg(py, "FourierConfig")?;
    Ok(FpCore {
        cfg,
        state: FourierState::default(),
    })
}

fn harmonics(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &'static str,
) -> PyResult<Vec<[f64; 3]>> {
    let a = to_f64_array(obj, name)?;
    let ro = a.try_readonly()?;
    let v = ro.as_array();
    let shape = v.shape().to_vec();
    match shape.as_slice() {
        [m, 3] if *m <= MAX_HARMONICS => {}
        [_, 3] => {
            return Err(config_error(
                py,
                "FourierProgram",
                ConfigError::OutOfRange {
                    field: name,
                    allowed: "at most 16 harmonics (rows)",
                },
            ));
        }
        _ => {
            return Err(input_error(
                py,
                format!("`{name}` must have shape (m, 3); got {shape:?}"),
            ));
        }
    }
    let flat: Vec<f64> = v.iter().copied().collect();
    Ok(flat
        .chunks_exact(3)
        .map(|c| [c.first(), c.get(1), c.get(2)].map(|x| x.copied().unwrap_or(f64::NAN)))
        .collect())
}

struct FpOut {
    torque: [f64; 3],
    energy: f64,
    finished: bool,
    status: u32,
}

fn fp_step<T: Real>(c: &mut FpCore<T>) -> FpOut {
    let o = fourier::step(&c.cfg, &mut c.state);
    FpOut {
        torque: to_f64(&o.torque_b_nm),
        energy: o.energy_nms.to_f64(),
        finished: o.finished,
        status: o.status.bits(),
    }
}

/// Fourier-series torque programme of seed A eq. (18) (`adcs_core::guidance::fourier`):
/// `M_j(t) = a₀ⱼ/2 + Σₙ aₙⱼ cos(π n t / t_k + ãₙⱼ)` on `[0, duration_s]`, with the energy of eq. (16),
/// `E = ∫|M| dt`, accumulated per step of `dt_s` (rectangle rule on the held command). `amplitude_b_nm`
/// and `phase_b_rad` are (m, 3), m ≤ 16; `max_torque_b_nm` an optional per-axis limit.
#[pyclass(module = "adcs.guidance", name = "FourierProgram")]
pub struct FourierProgram {
    inner: Prec<Box<FpCore<f32>>, Box<FpCore<f64>>>,
    harmonics: usize,
    dt: f64,
}

#[pymethods]
impl FourierProgram {
    #[new]
    #[pyo3(signature = (a0_b_nm, amplitude_b_nm, phase_b_rad, duration_s, dt_s, max_torque_b_nm = None, *, precision = "f64"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        a0_b_nm: &Bound<'_, PyAny>,
        amplitude_b_nm: &Bound<'_, PyAny>,
        phase_b_rad: &Bound<'_, PyAny>,
        duration_s: f64,
        dt_s: f64,
        max_torque_b_nm: Option<&Bound<'_, PyAny>>,
        precision: &str,
    ) -> PyResult<Self> {
        let a0 = vec3_any(a0_b_nm, "a0_b_nm")?;
        let amp = harmonics(py, amplitude_b_nm, "amplitude_b_nm")?;
        let ph = harmonics(py, phase_b_rad, "phase_b_rad")?;
        if amp.len() != ph.len() {
            return Err(input_error(
                py,
                format!(
                    "`phase_b_rad` must have as many rows as `amplitude_b_nm` ({}); got {}",
                    amp.len(),
                    ph.len()
                ),
            ));
        }
        let lim = max_torque_b_nm
            .map(|v| vec3_any(v, "max_torque_b_nm"))
            .transpose()?;
        let inner = prec_new!(py, precision, |T| Box::new(fp_core::<T>(
            py, a0, &amp, &ph, duration_s, dt_s, lim
        )?));
        Ok(Self {
            inner,
            harmonics: amp.len(),
            dt: dt_s,
        })
    }

    /// One step: the series at `t = steps·dt_s`, saturated, energy accumulated. Returns `torque_b_nm`,
    /// `energy_nms`, `finished` (from `t ≥ duration_s` on: zero torque, energy frozen), `status`.
    fn step<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = prec!(&mut self.inner, |c| fp_step(c));
        let d = PyDict::new(py);
        d.set_item("torque_b_nm", PyArray1::from_slice(py, &o.torque))?;
        d.set_item("energy_nms", o.energy)?;
        d.set_item("finished", o.finished)?;
        d.set_item("status", o.status)?;
        Ok(d)
    }

    /// Steps until the programme is finished; returns `t_s` (n,), `torque_b_nm` (n, 3), `energy_nms` (n,)
    /// and `status` (n,) of the steps taken (at most `duration_s / dt_s + 1`, which must be ≤ 1e7; longer
    /// programmes: call `step()` in a loop).
    fn run<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (mut t, mut m, mut e, mut s) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let dt = self.dt_s();
        let total = (self.duration_s() / dt).ceil();
        if total.is_nan() || total > MAX_RUN_STEPS {
            return Err(input_error(
                py,
                format!(
                    "run() takes at most {MAX_RUN_STEPS:e} steps; this programme has {total:e}: call step() in a loop"
                ),
            ));
        }
        let limit = total as usize + 2;
        for _ in 0..limit {
            let k = self.steps();
            let o = prec!(&mut self.inner, |c| fp_step(c));
            if o.finished {
                break;
            }
            t.push(f64::from(k) * dt);
            m.extend_from_slice(&o.torque);
            e.push(o.energy);
            s.push(o.status);
        }
        let n = t.len();
        let d = PyDict::new(py);
        d.set_item("t_s", PyArray1::from_vec(py, t))?;
        let m = numpy::ndarray::Array2::from_shape_vec((n, 3), m)
            .map_err(|err| input_error(py, format!("internal shape error: {err}")))?;
        d.set_item("torque_b_nm", numpy::IntoPyArray::into_pyarray(m, py))?;
        d.set_item("energy_nms", PyArray1::from_vec(py, e))?;
        d.set_item("status", PyArray1::from_vec(py, s))?;
        Ok(d)
    }

    /// The unsaturated series (18) at `t_s` (a float or an array; no range check; zero at a NaN time):
    /// (..., 3) N·m.
    #[pyo3(signature = (t_s))]
    fn series<'py>(
        &self,
        py: Python<'py>,
        t_s: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let inner = &self.inner;
        map(
            py,
            [arg_nonfinite(t_s, "t_s", &[])],
            &[3],
            |[t], out: &mut [f64]| {
                let t = scalar(t)?;
                put(out, prec!(&inner, |c, T| to_f64(&c.cfg.series(T::lit(t)))));
                Ok(())
            },
        )?
        .into_array(py)
    }

    /// Back to `t = 0`, energy zero.
    fn reset(&mut self) {
        prec!(&mut self.inner, |c| c.state = FourierState::default())
    }

    /// Energy so far (N·m·s).
    #[getter]
    fn energy_nms(&self) -> f64 {
        prec!(&self.inner, |c| c.state.energy_nms.to_f64())
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u32 {
        prec!(&self.inner, |c| c.state.step)
    }

    /// `t_k` (s).
    #[getter]
    fn duration_s(&self) -> f64 {
        prec!(&self.inner, |c| c.cfg.duration_s().to_f64())
    }

    /// Step (s).
    #[getter]
    fn dt_s(&self) -> f64 {
        self.dt
    }

    /// Number of harmonics given.
    #[getter]
    fn harmonics(&self) -> usize {
        self.harmonics
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision()
    }
}

/// Adds the classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Quintic>()?;
    m.add_class::<GgAeroModel>()?;
    m.add_class::<InverseDynamics>()?;
    m.add_class::<Replan>()?;
    m.add_class::<FourierProgram>()?;
    m.add_function(wrap_pyfunction!(guidance_orbit_rate_b, m)?)?;
    Ok(())
}
