//! # adcs-core: flight attitude determination and control
//!
//! The flight half of `adcs`: every law, estimator and onboard model that runs on the satellite. The same
//! code is compiled for a Cortex-M4F on-board computer (`thumbv7em-none-eabihf`), linked into the
//! simulator `adcs-sim`, and wrapped for Python. It is `no_std`, never allocates, never panics (proved at
//! link time by `crates/adcs-fw-probe`), has no unbounded loops or recursion, and is generic over the
//! scalar type through [`Real`] (`f32` is the flight type; `f64` for analysis).
//!
//! ## Conventions (one place, used everywhere)
//!
//! * **Quaternions** are Hamilton, scalar first when written out: `(w, x, y, z)`. In code they are
//!   nalgebra's [`UnitQuaternion`](nalgebra::UnitQuaternion). `q_ab` rotates frame-b components into
//!   frame a: `v_a = q_ab ⊗ v_b ⊗ q_ab*`, which is `q_ab * v_b` in nalgebra. An attitude is `q_ib`, body to
//!   inertial (or `q_ob` body to orbital, `q_gb` body to Greenwich as in the seeds). Kinematics:
//!   `q̇_ib = ½ q_ib ⊗ (0, ω_ib_b)`, the body rate multiplied on the right (seed A eq. (5), seed B eq. (2),
//!   DIGEST C.2–C.4). This is also Basilisk's scalar-first body-to-inertial quaternion.
//! * **Frames** are name suffixes: `_i` inertial (J2000/GCRF), `_e` Earth-fixed, `_o` orbital/trajectory
//!   (seed A: x along velocity, z radial up, y along the orbit normal), `_b` body, `_s` sensor.
//! * **Units** are SI (s, m, kg, N·m, A·m², T); angles in radians, degrees only in names ending `_deg`.
//! * **Laws** are a validated `Config` (constructor returns [`ConfigError`] naming the field and range), a
//!   `Default` `State`, and a `step` that cannot fail: invalid inputs give a safe output and a status.
//! * **Citations**: each module doc names the seed equation it implements ("seed B eq. (5)"); deviations
//!   from a paper are marked `NOTE:`.
//!
//! ## Worked example of the quaternion convention
//!
//! A body rotated by +90° about the inertial z axis: its x axis points along inertial y.
//!
//! ```
//! use adcs_core::math::quat;
//! use nalgebra::Vector3;
//! let q_ib = quat::elementary_z(core::f64::consts::FRAC_PI_2);          // (w,x,y,z) = (0.707, 0, 0, 0.707)
//! let x_b = Vector3::new(1.0, 0.0, 0.0);
//! let x_i = q_ib * x_b;                                              // v_i = q_ib ⊗ v_b ⊗ q_ib*
//! assert!((x_i - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
//! let [w, x, y, z] = quat::to_wxyz(&q_ib);                             // scalar first when written out
//! assert!((w - z).abs() < 1e-12 && x == 0.0 && y == 0.0);
//! ```
//!
//! ## Modules
//!
//! * [`math`]: the attitude math every law shares (quaternions, propagation, angle sets, DCMs, Φ).
//! * [`app`]: the whole flight cycle (determination, modes, law, allocation) an OBC task calls.
//! * [`sample`]: the status word and the sensor samples every step shares.
//! * [`control`], [`actuation`], [`guidance`], [`estimation`], [`models`], [`modes`]: the laws.
#![cfg_attr(not(any(test, feature = "std")), no_std)]

pub mod actuation;
pub mod app;
pub mod control;
pub mod error;
pub mod estimation;
pub mod fsw_spec;
pub mod guidance;
pub mod math;
pub mod models;
pub mod modes;
pub mod params;
pub mod sample;

/// nalgebra, whose types (`Vector3`, `UnitQuaternion`, `Matrix3`) are in the public API.
pub use nalgebra;

pub use error::ConfigError;
pub use math::scalar::Real;
