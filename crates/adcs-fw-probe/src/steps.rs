//! The timed steps: each is a generic function `fn<T: Scalar>() -> Stats` that hands its input set and a
//! closure calling `adcs-core` to [`time`]. Register new ones in `STEPS` (`main.rs`).
//!
//! A step that needs a validated configuration or a state builds it before calling [`time`] (that part is
//! not timed) and lets the closure borrow it:
//!
//! ```ignore
//! pub fn bdot<T: Scalar>() -> Stats {
//!     let Ok(cfg) = BdotConfig::new(T::lit(0.1), /* ... */) else { return Stats::default() };
//!     let state = core::cell::Cell::new(BdotState::default());
//!     time(T::pick(&inputs::BDOT), |&[bx, by, bz]: &[T; 3]| {
//!         let mut s = state.take(); // `XState: Default`; a `RefCell` would add a panic path
//!         let out = bdot::step(&cfg, &mut s, &BdotInput { b_field_b_t: Vector3::new(bx, by, bz) });
//!         state.set(s);
//!         out
//!     })
//! }
//! ```
//!
//! (`Stats::default()` has zero inputs, which the report script flags as a missing measurement.)

pub use crate::laws::*;

use crate::inputs::{self, Inputs};
use crate::timing::{Stats, time};
use adcs_core::Real;
use adcs_core::math::angles_seed_a::SeedAAngles;
use adcs_core::math::angles_seed_b::SeedBAngles;
use adcs_core::math::{dcm, propagate, quat, vector};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// A flight scalar with its half of every input set.
pub trait Scalar: Real {
    /// Name printed in the report (`f32`, `f64`).
    const NAME: &'static str;
    /// The rows of `set` in this precision.
    fn pick<const K: usize, const M: usize>(set: &Inputs<K, M>) -> &[[Self; K]; M];
}

impl Scalar for f32 {
    const NAME: &'static str = "f32";
    fn pick<const K: usize, const M: usize>(set: &Inputs<K, M>) -> &[[f32; K]; M] {
        &set.f32s
    }
}

impl Scalar for f64 {
    const NAME: &'static str = "f64";
    fn pick<const K: usize, const M: usize>(set: &Inputs<K, M>) -> &[[f64; K]; M] {
        &set.f64s
    }
}

/// Unit quaternion from scalar-first components that are already unit (the input sets are).
fn unit<T: Real>(w: T, x: T, y: T, z: T) -> UnitQuaternion<T> {
    UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
}

/// `math::propagate::propagate`: one exponential-map step with renormalization.
pub fn propagate<T: Scalar>() -> Stats {
    time(
        T::pick(&inputs::PROPAGATE),
        |&[w, x, y, z, wx, wy, wz, dt]: &[T; 8]| {
            let mut q = unit(w, x, y, z);
            let ok = propagate::propagate(&mut q, &Vector3::new(wx, wy, wz), dt);
            (q, ok)
        },
    )
}

/// A bare Hamilton product `q_a ⊗ q_b` (nalgebra), for calibrating expectations: 16 multiplies and 12
/// adds.
pub fn quat_mul<T: Scalar>() -> Stats {
    time(
        T::pick(&inputs::ERROR_PHI),
        |&[aw, ax, ay, az, bw, bx, by, bz]: &[T; 8]| unit(aw, ax, ay, az) * unit(bw, bx, by, bz),
    )
}

/// `math::quat::error_quat` then `math::quat::phi` on the same pair (what a tracking law computes).
pub fn error_quat_phi<T: Scalar>() -> Stats {
    time(
        T::pick(&inputs::ERROR_PHI),
        |&[rw, rx, ry, rz, w, x, y, z]: &[T; 8]| {
            let (q_ref, q) = (unit(rw, rx, ry, rz), unit(w, x, y, z));
            (quat::error_quat(&q_ref, &q), quat::phi(&q_ref, &q))
        },
    )
}

/// `math::dcm::to_quat(math::dcm::from_quat(q))`: matrix and Shepperd's inverse.
pub fn dcm_round_trip<T: Scalar>() -> Stats {
    time(
        T::pick(&inputs::DCM_ROUND_TRIP),
        |&[w, x, y, z]: &[T; 4]| dcm::to_quat(&dcm::from_quat(&unit(w, x, y, z))),
    )
}

/// `math::angles_seed_a::SeedAAngles::from_quat`.
pub fn seed_a_from_quat<T: Scalar>() -> Stats {
    time(T::pick(&inputs::SEED_A), |&[w, x, y, z]: &[T; 4]| {
        SeedAAngles::from_quat(&unit(w, x, y, z))
    })
}

/// `math::angles_seed_b::SeedBAngles::from_quat`.
pub fn seed_b_from_quat<T: Scalar>() -> Stats {
    time(T::pick(&inputs::SEED_B), |&[w, x, y, z]: &[T; 4]| {
        SeedBAngles::from_quat(&unit(w, x, y, z))
    })
}

/// `math::vector::saturate_box`.
pub fn saturate_box<T: Scalar>() -> Stats {
    time(
        T::pick(&inputs::SATURATE_BOX),
        |&[vx, vy, vz, lx, ly, lz]: &[T; 6]| {
            vector::saturate_box(&Vector3::new(vx, vy, vz), &Vector3::new(lx, ly, lz))
        },
    )
}

/// `Real::sqrt_hw`: `vsqrt.f32` for `f32` on this target, the software square root for `f64`.
pub fn sqrt_hw<T: Scalar>() -> Stats {
    time(T::pick(&inputs::SQRT), |&[x]: &[T; 1]| x.sqrt_hw())
}

/// libm 0.2's `sqrtf` (software on the Cortex-M4F), the baseline `sqrt_hw` replaces.
pub fn libm_sqrtf() -> Stats {
    time(f32::pick(&inputs::SQRT), |&[x]: &[f32; 1]| libm::sqrtf(x))
}

/// Stand-in for the f64 entries of the `f32-only` (flight image) build: measures nothing.
pub fn skipped() -> Stats {
    Stats::default()
}
