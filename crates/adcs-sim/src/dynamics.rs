//! Rigid-body, gyrostat and reaction-wheel dynamics.
