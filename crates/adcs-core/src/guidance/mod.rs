//! Guidance: seed A's quintic quaternion programs, inverse dynamics, re-planning and Fourier programs.
//!
//! * [`quintic`]: program trajectory of seed A eqs. (7)–(8) with closed-form coefficients.
//! * [`inverse_dynamics`]: control torque of seed A eq. (9) in the (A-d3) form, the disturbance-model trait
//!   and the onboard gravity-gradient + box-aerodynamics model ((A-u2), (A-u3), eq. (1)).
//! * [`replan`]: duty-cycle re-planning (seed A eqs. (13)–(15)) with a terminal quaternion hold.
//! * [`fourier`]: Fourier-series torque programme of seed A eq. (18) with the energy of eq. (16).

pub mod fourier;
pub mod inverse_dynamics;
pub mod quintic;
pub mod replan;
