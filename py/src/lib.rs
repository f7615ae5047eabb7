//! `adcs._adcs`: the Rust half of the `adcs` Python package (pyo3 + rust-numpy, abi3).
//!
//! Thin wrappers of the flight code. The Python package (`py/python/adcs/`) re-exports these under the Rust
//! module names (`adcs.quat.multiply` is `quat_multiply` here) and adds the plotting helpers.
//!
//! Layout: one Rust file per wrapped area, each with a `register(m)` called below.
//! * `errors`: exception hierarchy (`AdcsError`, `ConfigError`, `InputError`, ...), Rust error conversion.
//! * `arrays`: numpy conversion, shape checks, broadcasting and the row loop of vectorised functions.
//! * `math`: `adcs_core::math` (quaternions, Φ, propagation, DCMs, seed A/B angles, saturation).
//! * `propagator`: `AttitudePropagator`, the template of every stateful (law/estimator) wrapper.
//! * `control`: `control::Status` bits, `DipoleCommand`, `Bdot`, the A&G gain, dipole allocation.
//! * `estimation`: TRIAD and QUEST (functions over observation tuples), `Mekf` (stateful class).
//! * `laws`: `QuaternionFeedback`, `Bcross`, `SunPointingSeedB`, `SafeSunSpin`, PD gain design, seed B `s⊥`.
//! * `models`: IGRF-14 field (ECEF) and Sun direction (J2000), vectorised over epochs and points.
//! * `sim`: `adcs_sim` closed-loop runs and Monte Carlo (GIL released while running; series as numpy).
//! * `magnetic_laws`: `BdotBangBang`, `TimeSharing` (+ `Phase`, gate), `MomentumManagement`, `RodDrive`.
//! * `guidance`: `Quintic`, `GgAeroModel`, `InverseDynamics`, `Replan`, `FourierProgram`, `orbit_rate_b`.
//! * `env_models`: atmosphere densities (exponential, US-1976, NRLMSISE-00), `Sgp4`, environment torques
//!   (gravity gradient, `BoxAero`, magnetic).
//!
//! To add a wrapper: write it in a new file here with a `register`, call it from `_adcs` below, declare it
//! in `python/adcs/_adcs.pyi`, re-export it in the Python facade, and test it in `py/tests/` (the stub
//! test fails until the `.pyi` matches). No panic may cross the boundary: the crate denies `unwrap`,
//! `expect`, `panic!` and indexing, as the flight crate does.

mod analysis;
mod arrays;
mod control;
mod env_models;
mod errors;
mod estimation;
mod guidance;
mod laws;
mod magnetic_laws;
mod math;
mod models;
mod propagator;
mod sim;

use pyo3::prelude::*;

/// Rust extension of the `adcs` package; import `adcs` instead.
#[pymodule]
fn _adcs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    math::register(m)?;
    propagator::register(m)?;
    control::register(m)?;
    estimation::register(m)?;
    laws::register(m)?;
    models::register(m)?;
    sim::register(m)?;
    magnetic_laws::register(m)?;
    guidance::register(m)?;
    env_models::register(m)?;
    analysis::register(m)?;
    Ok(())
}
