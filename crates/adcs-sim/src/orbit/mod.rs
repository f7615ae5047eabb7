//! Orbit propagation: Kepler, zonal harmonics, geopotential, drag, SGP4, integrators.
