// The crate docs are the README (its example is a doctest).
#![doc = include_str!("../README.md")]

pub mod actuators;
pub mod analysis;
pub mod dynamics;
pub mod environment;
pub mod failures;
pub mod frames;
pub mod fsw;
pub mod fsw_bench;
mod fsw_law;
pub mod fsw_program;
pub mod guard;
pub mod initial;
pub mod log;
pub mod mc;
pub mod orbit;
pub mod pil;
pub mod run;
pub mod scenario;
pub mod sensors;
pub mod summary;
pub mod time;
pub mod torques;
pub mod truth;

/// The `nalgebra` the loop's vectors and quaternions are (for flight software written outside the crate).
pub use nalgebra;
