//! # adcs-sim: ground-truth simulator for adcs
//!
//! Truth models (f64) for orbit, environment, torques and dynamics; sensor and actuator models; and the
//! closed loop that runs `adcs-core` exactly as the flight computer does.
