//! Scenario files (TOML).
//!
//! A scenario says everything a run needs: epoch, orbit, spacecraft, environment, sensors, actuators,
//! flight-software configuration, duration, log rate, seed, and (for Monte Carlo) dispersions. Units are in
//! key names. Unknown keys are errors (`deny_unknown_fields`), and every error names the file, the line,
//! the field and, for a value out of range, the allowed range.
//!
//! [`schema`] is the file's structure (the source of `docs/scenario-format.md`); [`load`] reads a file and
//! locates errors; [`check`] validates, up to building the run's configurations.

pub mod check;
pub mod load;
pub mod schema;

pub use check::{Checker, MAX_DURATION_S, MAX_NAME_CHARS, Strictness};
pub use load::{FILE_FIELD, MAX_SCENARIO_BYTES, ScenarioError, Source};
pub use schema::*;
