//! Actuator models: magnetorquer rods, reaction wheels.
//!
//! They turn a flight-software command into what the dynamics integrates over the next tick (zero-order
//! hold): [`magnetorquer`] into a short schedule of constant dipoles (a measurement window with the rods
//! off, then linear or PWM drive), [`reaction_wheel`] into motor torques with torque and speed limits.

pub mod magnetorquer;
pub mod reaction_wheel;
