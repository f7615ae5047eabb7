//! Actuator allocation: the magnetorquer dipole law of seed B eqs. (5)–(7), saturation, rod drive.
