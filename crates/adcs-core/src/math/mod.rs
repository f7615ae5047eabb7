//! Attitude math shared by every law: scalar trait with a hardware square root, vector helpers,
//! quaternions and the error angle Φ, fixed-step propagation, direction-cosine matrices and the two
//! seeds' angle sets.

pub mod angles_seed_a;
pub mod angles_seed_b;
pub mod dcm;
pub mod fast_trig;
pub mod lin3;
pub mod propagate;
pub mod quat;
pub mod quat4;
pub mod scalar;
pub mod vector;
