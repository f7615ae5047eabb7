//! External torques: gravity gradient, aerodynamic, magnetic.
