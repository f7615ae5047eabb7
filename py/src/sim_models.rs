//! Truth models of the simulator (`adcs_sim::environment::atmosphere`, `adcs_sim::torques`), re-exported
//! in Python by `adcs.models` next to the flight models; f64, vectorised with the `arrays::map` row loop:
//! * atmosphere densities: piecewise exponential (Vallado Table 8-4), US Standard Atmosphere 1976,
//!   NRLMSISE-00; by altitude / geodetic coordinates and at ECEF positions;
//! * environment torques: gravity gradient, seed A's box aerodynamics (`BoxAero`), magnetic `L × B`.
//!
//! Epochs are UTC seconds since 2000-01-01 12:00:00 UTC, as in `models.rs`. The functions reject NaN/Inf
//! input (`InputError` naming the argument and row).

use crate::arrays::{arg, fixed, map, scalar, vec3_any};
use crate::convert::put;
use crate::errors::{ConfigResultExt, config_error, input_error};
use adcs_core::error::check;
use adcs_sim::environment::atmosphere::Atmosphere;
use adcs_sim::environment::atmosphere::exponential::Exponential;
use adcs_sim::environment::atmosphere::msis::{Nrlmsise00, SpaceWeather};
use adcs_sim::environment::atmosphere::us1976::Us1976;
use adcs_sim::orbit::MU_EARTH_M3_S2;
use adcs_sim::time::{Epoch as SimEpoch, JD_J2000, SECONDS_PER_DAY};
use adcs_sim::torques::{aero_box, gravity_gradient, magnetic};
use nalgebra::{Matrix3, Vector3};
use numpy::{PyArray1, PyArrayDyn};
use pyo3::prelude::*;

fn put1(out: &mut [f64], x: f64) {
    if let Some(o) = out.first_mut() {
        *o = x;
    }
}

fn vec_of(row: &[f64]) -> Result<Vector3<f64>, String> {
    let [x, y, z] = fixed::<3>(row)?;
    Ok(Vector3::new(x, y, z))
}

fn weather(py: Python<'_>, f107_sfu: f64, f107a_sfu: f64, ap: f64) -> PyResult<SpaceWeather> {
    let c = |e| config_error(py, "SpaceWeather", e);
    Ok(SpaceWeather {
        f107_sfu: check::positive(f107_sfu, "f107_sfu").map_err(c)?,
        f107a_sfu: check::positive(f107a_sfu, "f107a_sfu").map_err(c)?,
        ap: check::non_negative(ap, "ap").map_err(c)?,
    })
}

// --- atmosphere ---------------------------------------------------------------------------------------

fn by_altitude<'py>(
    py: Python<'py>,
    alt_m: &Bound<'py, PyAny>,
    f: impl Fn(f64) -> f64,
) -> PyResult<Bound<'py, PyAny>> {
    map(
        py,
        [arg(alt_m, "alt_m", &[])],
        &[],
        |[h], out: &mut [f64]| {
            put1(out, f(scalar(h)?));
            Ok(())
        },
    )?
    .into_scalar_or_array(py)
}

/// Piecewise-exponential density (kg/m³) of Vallado 4th ed. Table 8-4 at geodetic altitude `alt_m` (m,
/// float or array), 0–1000 km (bands extrapolated outside).
#[pyfunction]
#[pyo3(signature = (alt_m))]
pub fn models_exponential_density<'py>(
    py: Python<'py>,
    alt_m: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    by_altitude(py, alt_m, |h| Exponential.density_at_altitude(h))
}

/// US Standard Atmosphere 1976 density (kg/m³) at geometric altitude `alt_m` (m, float or array), 0–1000 km.
#[pyfunction]
#[pyo3(signature = (alt_m))]
pub fn models_us1976_density<'py>(
    py: Python<'py>,
    alt_m: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    by_altitude(py, alt_m, |h| Us1976.density_at_altitude(h))
}

/// NRLMSISE-00 total mass density (kg/m³; `gtd7d`, anomalous oxygen included) at `day_of_year` (1–366),
/// `ut_s` (UT seconds of the day), geodetic `lat_rad`, east `lon_rad` and `alt_m` (m), all broadcast
/// together, with constant space weather: `f107_sfu` (previous day), `f107a_sfu` (81-day mean), daily `ap`.
#[pyfunction]
#[pyo3(signature = (day_of_year, ut_s, lat_rad, lon_rad, alt_m, f107_sfu = 150.0, f107a_sfu = 150.0, ap = 4.0))]
#[allow(clippy::too_many_arguments)]
pub fn models_nrlmsise00_density<'py>(
    py: Python<'py>,
    day_of_year: &Bound<'py, PyAny>,
    ut_s: &Bound<'py, PyAny>,
    lat_rad: &Bound<'py, PyAny>,
    lon_rad: &Bound<'py, PyAny>,
    alt_m: &Bound<'py, PyAny>,
    f107_sfu: f64,
    f107a_sfu: f64,
    ap: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let model = Nrlmsise00::new(weather(py, f107_sfu, f107a_sfu, ap)?);
    map(
        py,
        [
            arg(day_of_year, "day_of_year", &[]),
            arg(ut_s, "ut_s", &[]),
            arg(lat_rad, "lat_rad", &[]),
            arg(lon_rad, "lon_rad", &[]),
            arg(alt_m, "alt_m", &[]),
        ],
        &[],
        |[d, u, la, lo, h], out: &mut [f64]| {
            let d = scalar(d)?;
            if !(1.0..=366.0).contains(&d) || d.fract() != 0.0 {
                return Err(format!(
                    "day of year must be an integer in [1, 366]; got {d}"
                ));
            }
            let rho =
                model.density_geodetic(d as u32, scalar(u)?, scalar(la)?, scalar(lo)?, scalar(h)?);
            put1(out, rho);
            Ok(())
        },
    )?
    .into_scalar_or_array(py)
}

/// Density (kg/m³) of `model` (`"exponential"`, `"us1976"` or `"nrlmsise00"`) at ECEF `r_ecef_m` (..., 3)
/// and `epoch_utc_s` (broadcast), through the simulator's `Atmosphere::density_kg_m3` (WGS-84 geodetic
/// altitude; the space weather is used by NRLMSISE-00 only).
#[pyfunction]
#[pyo3(signature = (model, epoch_utc_s, r_ecef_m, f107_sfu = 150.0, f107a_sfu = 150.0, ap = 4.0))]
#[allow(clippy::too_many_arguments)]
pub fn models_atmosphere_density_ecef<'py>(
    py: Python<'py>,
    model: &str,
    epoch_utc_s: &Bound<'py, PyAny>,
    r_ecef_m: &Bound<'py, PyAny>,
    f107_sfu: f64,
    f107a_sfu: f64,
    ap: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let atm: Box<dyn Atmosphere> = match model {
        "exponential" => Box::new(Exponential),
        "us1976" => Box::new(Us1976),
        "nrlmsise00" => Box::new(Nrlmsise00::new(weather(py, f107_sfu, f107a_sfu, ap)?)),
        other => {
            return Err(input_error(
                py,
                format!(
                    "`model` must be \"exponential\", \"us1976\" or \"nrlmsise00\"; got {other:?}"
                ),
            ));
        }
    };
    map(
        py,
        [
            arg(epoch_utc_s, "epoch_utc_s", &[]),
            arg(r_ecef_m, "r_ecef_m", &[3]),
        ],
        &[],
        |[t, r], out: &mut [f64]| {
            let epoch = SimEpoch::from_jd_utc(JD_J2000 + scalar(t)? / SECONDS_PER_DAY);
            put1(out, atm.density_kg_m3(&epoch, &vec_of(r)?));
            Ok(())
        },
    )?
    .into_scalar_or_array(py)
}

// --- torques ------------------------------------------------------------------------------------------

/// Gravity-gradient torque (N·m, body) `3μ/r³ · r̂ × (J r̂)` (`adcs_sim::torques::gravity_gradient`) from
/// the body-frame position of the centre of mass `r_b_m` (..., 3) and the inertia tensor
/// `inertia_b_kgm2` (..., 3, 3), broadcast together; zero for `r = 0`.
#[pyfunction]
#[pyo3(signature = (r_b_m, inertia_b_kgm2, mu_m3_s2 = MU_EARTH_M3_S2))]
pub fn models_gravity_gradient_torque_b<'py>(
    py: Python<'py>,
    r_b_m: &Bound<'py, PyAny>,
    inertia_b_kgm2: &Bound<'py, PyAny>,
    mu_m3_s2: f64,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let mu = check::positive(mu_m3_s2, "mu_m3_s2").map_err(|e| config_error(py, "", e))?;
    map(
        py,
        [
            arg(r_b_m, "r_b_m", &[3]),
            arg(inertia_b_kgm2, "inertia_b_kgm2", &[3, 3]),
        ],
        &[3],
        |[r, j], out: &mut [f64]| {
            let j = Matrix3::from_row_slice(&fixed::<9>(j)?);
            put(
                out,
                gravity_gradient::torque_b(mu, &vec_of(r)?, &j)
                    .iter()
                    .copied(),
            );
            Ok(())
        },
    )?
    .into_array(py)
}

/// Magnetic torque `L × B` (N·m, body; `adcs_sim::torques::magnetic::torque_b`) of a dipole
/// `dipole_b_am2` (A·m²) in the field `b_field_b_t` (T), (..., 3) each, broadcast.
#[pyfunction]
#[pyo3(signature = (dipole_b_am2, b_field_b_t))]
pub fn models_magnetic_torque_b<'py>(
    py: Python<'py>,
    dipole_b_am2: &Bound<'py, PyAny>,
    b_field_b_t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    map(
        py,
        [
            arg(dipole_b_am2, "dipole_b_am2", &[3]),
            arg(b_field_b_t, "b_field_b_t", &[3]),
        ],
        &[3],
        |[m, b], out: &mut [f64]| {
            put(
                out,
                magnetic::torque_b(&vec_of(m)?, &vec_of(b)?).iter().copied(),
            );
            Ok(())
        },
    )?
    .into_array(py)
}

/// Aerodynamics of a box CubeSat in free-molecular, inelastic flow, seed A eq. (1), (A-u1), (A-u3)
/// (`adcs_sim::torques::aero_box::BoxAero`): drag `F = −c₀ ½ρV² S_x S̃ v̂` at the centre of pressure
/// `r_cp_b_m`, `S_x = l_y l_z`, `S̃ = |v̂_x| + (l_x/l_y)|v̂_y| + (l_x/l_z)|v̂_z|`. Vectorised over flows.
#[pyclass(module = "adcs.models", name = "BoxAero", frozen)]
pub struct BoxAero {
    inner: aero_box::BoxAero,
}

#[pymethods]
impl BoxAero {
    #[new]
    #[pyo3(signature = (lx_m, ly_m, lz_m, c0 = aero_box::C0_SEED_A, r_cp_b_m = None))]
    fn new(
        py: Python<'_>,
        lx_m: f64,
        ly_m: f64,
        lz_m: f64,
        c0: f64,
        r_cp_b_m: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let r = r_cp_b_m
            .map(|v| vec3_any(v, "r_cp_b_m"))
            .transpose()?
            .unwrap_or([0.0; 3]);
        let [x, y, z] = r;
        Ok(Self {
            inner: aero_box::BoxAero::new(lx_m, ly_m, lz_m, c0, Vector3::new(x, y, z))
                .cfg(py, "BoxAero")?,
        })
    }

    /// Square cross-section (A-u1): characteristic area `s_x_m2` and `k_s = l_x/l_y = l_x/l_z`.
    #[staticmethod]
    #[pyo3(signature = (s_x_m2, k_s, c0 = aero_box::C0_SEED_A, r_cp_b_m = None))]
    fn square(
        py: Python<'_>,
        s_x_m2: f64,
        k_s: f64,
        c0: f64,
        r_cp_b_m: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let r = r_cp_b_m
            .map(|v| vec3_any(v, "r_cp_b_m"))
            .transpose()?
            .unwrap_or([0.0; 3]);
        let [x, y, z] = r;
        Ok(Self {
            inner: aero_box::BoxAero::square(s_x_m2, k_s, c0, Vector3::new(x, y, z))
                .cfg(py, "BoxAero")?,
        })
    }

    /// Projected-area ratio `S̃` for unit flow directions `v_hat_b` (..., 3): float or (...,).
    fn area_ratio<'py>(
        &self,
        py: Python<'py>,
        v_hat_b: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let a = self.inner;
        map(
            py,
            [arg(v_hat_b, "v_hat_b", &[3])],
            &[],
            |[v], out: &mut [f64]| {
                put1(out, a.area_ratio(&vec_of(v)?));
                Ok(())
            },
        )?
        .into_scalar_or_array(py)
    }

    /// Drag force (N, body) for density `rho_kg_m3` and the air-relative velocity `v_rel_b_m_s` (..., 3),
    /// broadcast; zero at zero speed.
    fn force_b<'py>(
        &self,
        py: Python<'py>,
        rho_kg_m3: &Bound<'py, PyAny>,
        v_rel_b_m_s: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let a = self.inner;
        self.eval(py, rho_kg_m3, v_rel_b_m_s, move |rho, v| a.force_b(rho, v))
    }

    /// Aerodynamic torque about the centre of mass (N·m, body), `r_cp × F`: (..., 3).
    fn torque_b<'py>(
        &self,
        py: Python<'py>,
        rho_kg_m3: &Bound<'py, PyAny>,
        v_rel_b_m_s: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let a = self.inner;
        self.eval(py, rho_kg_m3, v_rel_b_m_s, move |rho, v| a.torque_b(rho, v))
    }

    /// Drag coefficient `c₀`.
    #[getter]
    fn c0(&self) -> f64 {
        self.inner.c0
    }

    /// Characteristic area `S_x = l_y l_z` (m²).
    #[getter]
    fn s_x_m2(&self) -> f64 {
        self.inner.s_x_m2
    }

    /// `l_x / l_y`.
    #[getter]
    fn lx_over_ly(&self) -> f64 {
        self.inner.lx_over_ly
    }

    /// `l_x / l_z`.
    #[getter]
    fn lx_over_lz(&self) -> f64 {
        self.inner.lx_over_lz
    }

    /// Centre of pressure relative to the centre of mass, body (m).
    #[getter]
    fn r_cp_b_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let r = self.inner.r_cp_b_m;
        PyArray1::from_slice(py, &[r.x, r.y, r.z])
    }
}

impl BoxAero {
    fn eval<'py>(
        &self,
        py: Python<'py>,
        rho_kg_m3: &Bound<'py, PyAny>,
        v_rel_b_m_s: &Bound<'py, PyAny>,
        f: impl Fn(f64, &Vector3<f64>) -> Vector3<f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        map(
            py,
            [
                arg(rho_kg_m3, "rho_kg_m3", &[]),
                arg(v_rel_b_m_s, "v_rel_b_m_s", &[3]),
            ],
            &[3],
            |[rho, v], out: &mut [f64]| {
                let rho = scalar(rho)?;
                if rho < 0.0 {
                    return Err(format!("negative density {rho}"));
                }
                put(out, f(rho, &vec_of(v)?).iter().copied());
                Ok(())
            },
        )?
        .into_array(py)
    }
}

/// Adds the classes and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(models_exponential_density, m)?)?;
    m.add_function(wrap_pyfunction!(models_us1976_density, m)?)?;
    m.add_function(wrap_pyfunction!(models_nrlmsise00_density, m)?)?;
    m.add_function(wrap_pyfunction!(models_atmosphere_density_ecef, m)?)?;
    m.add_function(wrap_pyfunction!(models_gravity_gradient_torque_b, m)?)?;
    m.add_function(wrap_pyfunction!(models_magnetic_torque_b, m)?)?;
    m.add_class::<BoxAero>()?;
    Ok(())
}
