//! Shared helpers of the estimator Monte Carlo tests: a built-in truth (reference directions, attitude,
//! gyro), measurement noise, and χ² quantiles. f64 throughout; the filters under test cast as needed.

#![allow(dead_code)]

use adcs_core::estimation::observation::VectorObservation;
use nalgebra::{UnitQuaternion, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Standard normal 3-vector.
pub fn gauss3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::new(
        StandardNormal.sample(rng),
        StandardNormal.sample(rng),
        StandardNormal.sample(rng),
    )
}

/// Uniformly distributed attitude (normalized 4-D Gaussian).
pub fn random_quat(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    loop {
        let q = nalgebra::Quaternion::new(
            StandardNormal.sample(rng),
            StandardNormal.sample(rng),
            StandardNormal.sample(rng),
            StandardNormal.sample(rng),
        );
        if q.norm() > 1e-3 {
            return UnitQuaternion::from_quaternion(q);
        }
    }
}

/// Uniform unit vector.
pub fn random_unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = gauss3(rng);
        if v.norm() > 1e-3 {
            return v.normalize();
        }
    }
}

/// Measured unit vector under the QUEST model: the true direction plus isotropic noise `sigma` per axis,
/// normalized (the component along the vector drops out; to first order each perpendicular axis has σ).
pub fn noisy(b_true: &Vector3<f64>, sigma: f64, rng: &mut ChaCha8Rng) -> Vector3<f64> {
    (b_true + gauss3(rng) * sigma).normalize()
}

/// An observation of inertial direction `r_i` at attitude `q_ib` with noise `sigma`.
pub fn observe(
    q_ib: &UnitQuaternion<f64>,
    r_i: &Vector3<f64>,
    sigma: f64,
    rng: &mut ChaCha8Rng,
) -> VectorObservation<f64> {
    VectorObservation {
        body_b: noisy(&(q_ib.inverse() * r_i), sigma, rng),
        reference_i: *r_i,
        sigma_rad: sigma,
    }
}

/// Casts an observation to f32.
pub fn obs32(o: &VectorObservation<f64>) -> VectorObservation<f32> {
    VectorObservation {
        body_b: o.body_b.cast(),
        reference_i: o.reference_i.cast(),
        sigma_rad: o.sigma_rad as f32,
    }
}

/// Fixed Sun direction (inertial), 0.9 out of the orbit plane so it never nears the field direction.
pub fn sun_i() -> Vector3<f64> {
    Vector3::new(0.3, 0.9, 0.3).normalize()
}

/// Direction of a dipole field `3(m·r̂)r̂ − m`, `m = −z`, along a circular polar orbit in the x–z plane
/// with period `period_s`: it turns by 720° per orbit in the x–z plane.
pub fn field_dir_i(t_s: f64, period_s: f64) -> Vector3<f64> {
    let u = std::f64::consts::TAU * t_s / period_s;
    let r = Vector3::new(u.cos(), 0.0, u.sin());
    let m = Vector3::new(0.0, 0.0, -1.0);
    (r * (3.0 * m.dot(&r)) - m).normalize()
}

/// Upper χ² quantile by Wilson–Hilferty: `k (1 − 2/(9k) + z √(2/(9k)))³`, relative error below 1e-3 for
/// k ≥ 30 (Johnson, Kotz & Balakrishnan, *Continuous Univariate Distributions* vol. 1, §18.8).
pub fn chi2_quantile(k: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

/// Two-sided 95 % interval of a χ² with `k` degrees of freedom (z = ±1.959964).
pub fn chi2_interval_95(k: f64) -> (f64, f64) {
    (chi2_quantile(k, -1.959964), chi2_quantile(k, 1.959964))
}

/// A deterministic seeded RNG.
pub fn rng(seed: u64) -> ChaCha8Rng {
    use rand::SeedableRng;
    ChaCha8Rng::seed_from_u64(seed)
}

/// Uniform in [a, b).
pub fn uniform(rng: &mut ChaCha8Rng, a: f64, b: f64) -> f64 {
    rng.random_range(a..b)
}
