//! `adcs._adcs`: the Rust half of the `adcs` Python package (pyo3 + rust-numpy, abi3).
//!
//! Thin wrappers of the flight code. The Python package (`py/python/adcs/`) re-exports these under the Rust
//! module names (`adcs.math.quat.multiply` is `quat_multiply` here) and adds the plotting helpers; every
//! class reports as its `__module__` the public module it is imported from.
//!
//! Layout: one file per wrapped module of the flight crate, each with a `register(m)` called below, and
//! the shared helpers in their own files.
//! * `math`: `adcs_core::math` (quaternions, Φ, propagation and `AttitudePropagator`, DCMs, seed A/B
//!   angles, saturation) → `adcs.math.*`.
//! * `control`: `adcs_core::control` (the `Status` bits, every control law) → `adcs.control`.
//! * `actuation`: `adcs_core::actuation` (`DipoleCommand`, allocation, rod drive and monitor) →
//!   `adcs.actuation`.
//! * `guidance`: `adcs_core::guidance` (quintic programs, inverse dynamics, re-planning, Fourier) →
//!   `adcs.guidance`.
//! * `estimation`: `adcs_core::estimation` (TRIAD, QUEST, MEKF, sensor monitors) → `adcs.estimation`.
//! * `models`: `adcs_core::models` (IGRF-14, Sun, the flight SGP4) → `adcs.models`.
//! * `sim_models`: the simulator's truth models (atmospheres, environment torques) → `adcs.models`.
//! * `sim`: `adcs_sim` closed-loop runs → `adcs.sim`.
//! * `fsw_py`: a Python flight software or law in the closed loop (`adcs.simulate(fsw=, law=)`) →
//!   `adcs.sim`.
//! * `campaign`: `adcs_sim::mc` Monte Carlo campaigns (per-run rows, local runner, statistics) →
//!   `adcs.campaign`.
//! * `params`: `adcs_core::params` (the flight parameter table, its image and validation) →
//!   `adcs.params`.
//! * `analysis_seed_a_design`: seed A resonances, probabilistic design, TLE-history regime →
//!   `adcs.analysis`.
//! * `analysis_seed_a`: seed A's equilibria, their stability and the dominance map → `adcs.analysis`.
//! * `frames`: `adcs_sim::frames` (geodetic, inertial ↔ ECEF, orbit frames) → `adcs.frames`.
//! * helpers: `errors` (exception hierarchy), `arrays` (numpy conversion, broadcasting, the row loop of
//!   vectorised functions), `convert` (single-sample conversions, `None` as an invalid measurement),
//!   `precision` (the f32/f64 choice every stateful wrapper makes, `Prec` and its macros).
//!
//! To add a law: a generic `Core<T: Real>` and a class holding `Prec<Core<f32>, Core<f64>>` (see
//! `precision`) in the file of its flight module, declared in `python/adcs/_adcs.pyi`, re-exported in the
//! Python module of the same name with `#[pyclass(module = ...)]` naming it, and tested in `py/tests/`
//! (the stub test fails until the `.pyi` matches, the module test until `__module__` does). No panic may
//! cross the boundary: the crate denies `unwrap`, `expect`, `panic!` and indexing, as the flight crate
//! does.

mod analysis;
mod analysis_flight_model;
mod analysis_fourier;
mod analysis_identify;
mod analysis_seed_a;
mod analysis_seed_a_design;
mod arrays;
mod convert;
mod errors;
mod precision;

mod actuation;
mod control;
mod estimation;
mod frames;
mod guidance;
mod math;
mod models;
mod params;
mod sim;
mod sim_models;

mod campaign;
mod fsw_py;

use pyo3::prelude::*;

/// Rust extension of the `adcs` package; import `adcs` instead.
#[pymodule]
fn _adcs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    math::register(m)?;
    control::register(m)?;
    actuation::register(m)?;
    guidance::register(m)?;
    estimation::register(m)?;
    models::register(m)?;
    sim_models::register(m)?;
    sim::register(m)?;
    analysis::register(m)?;
    params::register(m)?;
    analysis_seed_a_design::register(m)?;
    analysis_seed_a::register(m)?;
    campaign::register(m)?;
    frames::register(m)?;
    analysis_fourier::register(m)?;
    analysis_identify::register(m)?;
    analysis_flight_model::register(m)?;
    fsw_py::register(m)?;
    Ok(())
}
