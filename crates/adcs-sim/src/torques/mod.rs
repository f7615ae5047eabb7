//! External torques: gravity gradient, aerodynamic, magnetic.
//!
//! Every model here is a pure function of quantities in body axes (position, velocity relative to the
//! atmosphere, density, field), so it does not depend on which orbit, atmosphere or field model produced
//! them. The closed loop evaluates them inside an [`crate::dynamics::Environment`].
//!
//! * [`gravity_gradient`]: seed A [A-u2] in vector form, `3μ/r³ · r̂ × J r̂` (= seed B's `ν x × I x`).
//! * [`aero_box`]: seed A eq. (1), [A-u1], [A-u3]: box CubeSat, inelastic free-molecular drag.
//! * [`aero_cylinder`]: seed B (B-u4)/(B-u5): cylinder with two panels, first-moment form.
//! * [`aero_facets`]: general list of flat facets, inelastic free-molecular flow, shadowing ignored.
//! * [`magnetic`]: `L × B` of rods (seed B eq. (1)) and of a residual dipole.
//! * [`sampling`]: hold/interpolate a slowly varying environment vector between coarser evaluations.

pub mod aero_box;
pub mod aero_cylinder;
pub mod aero_facets;
pub mod gravity_gradient;
pub mod magnetic;
pub mod sampling;
