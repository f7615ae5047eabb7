//! Sensor models: magnetometer, gyro, sun sensors, GNSS.
//!
//! Every model draws its noise from its own `rand_chacha::ChaCha8Rng`, built by [`rng`] from a run seed and
//! a per-sensor stream number: a seed reproduces a run bit for bit, and adding or removing one sensor does
//! not change the noise sequence of the others. Configurations are validated once
//! (`adcs_core::ConfigError` names the field and the allowed range); `measure` never fails.
//!
//! * [`magnetometer`]: white noise, bias, scale, misalignment, rod interference, quantisation, range.
//! * [`gyro`]: angle random walk, rate random walk, Gauss–Markov bias instability, exact discretisation.
//! * [`coarse_sun`]: cosine photodiodes with field of view, eclipse and optional Earth albedo.
//! * [`fine_sun`]: two-axis sun sensor with field of view and angle noise.
//! * [`gnss`]: position and velocity with white noise.
//! * [`rod_current`]: magnetorquer coil current sense (for the flight software's rod monitor).
//! * [`suite`]: the closed loop's set of them, sampled once per flight-software tick.

pub mod coarse_sun;
pub mod fine_sun;
pub mod gnss;
pub mod gyro;
pub mod magnetometer;
pub mod rod_current;
pub mod suite;

use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::StandardNormal;

/// The generator of one sensor: ChaCha8 keyed by `seed`, on stream `stream`.
///
/// ```
/// use rand::RngCore;
/// let mut a = adcs_sim::sensors::rng(7, 1);
/// let mut b = adcs_sim::sensors::rng(7, 1);
/// let mut c = adcs_sim::sensors::rng(7, 2);
/// let (x, y, z) = (a.next_u64(), b.next_u64(), c.next_u64());
/// assert!(x == y && x != z);
/// ```
pub fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

/// Three independent standard normal draws times `sigma`.
#[inline]
pub(crate) fn gaussian3(rng: &mut ChaCha8Rng, sigma: f64) -> Vector3<f64> {
    let x: f64 = rng.sample(StandardNormal);
    let y: f64 = rng.sample(StandardNormal);
    let z: f64 = rng.sample(StandardNormal);
    Vector3::new(x, y, z) * sigma
}

/// One standard normal draw times `sigma`.
#[inline]
pub(crate) fn gaussian(rng: &mut ChaCha8Rng, sigma: f64) -> f64 {
    let x: f64 = rng.sample(StandardNormal);
    x * sigma
}

/// Rounds to the nearest multiple of `lsb` (no quantisation for `lsb = 0`) and clamps to `±range`
/// (no clamp for an infinite range).
///
/// ```
/// use adcs_sim::sensors::quantise;
/// assert_eq!(quantise(0.26, 0.1, 1.0), 0.30000000000000004);
/// assert_eq!(quantise(7.0, 0.0, 2.0), 2.0);
/// ```
#[inline]
pub fn quantise(x: f64, lsb: f64, range: f64) -> f64 {
    let q = if lsb > 0.0 {
        (x / lsb).round() * lsb
    } else {
        x
    };
    q.clamp(-range, range)
}

/// Validates a 3×3 matrix as finite.
pub(crate) fn finite_matrix(
    m: &nalgebra::Matrix3<f64>,
    field: &'static str,
) -> Result<(), adcs_core::ConfigError> {
    if m.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(adcs_core::ConfigError::NonFinite(field))
    }
}

/// Validates a vector as finite.
pub(crate) fn finite_vector(
    v: &Vector3<f64>,
    field: &'static str,
) -> Result<(), adcs_core::ConfigError> {
    if adcs_core::math::vector::all_finite(v) {
        Ok(())
    } else {
        Err(adcs_core::ConfigError::NonFinite(field))
    }
}

/// Validates a range: positive, infinity allowed.
pub(crate) fn range(x: f64, field: &'static str) -> Result<f64, adcs_core::ConfigError> {
    if x.is_nan() || x <= 0.0 {
        Err(adcs_core::ConfigError::OutOfRange {
            field,
            allowed: "(0, inf]",
        })
    } else {
        Ok(x)
    }
}
