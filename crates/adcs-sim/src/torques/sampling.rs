//! Holding or interpolating a slowly varying environment vector (geomagnetic field, Sun direction, density)
//! between coarser evaluations, so that an expensive model (IGRF degree 13) need not run at every RK4
//! stage.
//!
//! [`LinearSampler`] evaluates the model at the grid times `t₀ + k·Δ` and interpolates linearly
//! between the two bracketing samples (so over `[t_k, t_{k+1}]` the value is continuous and the error of
//! a smooth signal is `≤ Δ² max|f̈| / 8`). Vectors are interpolated in the frame the model returns them
//! in; interpolate in the inertial frame and rotate into body axes at each stage, since body axes rotate
//! fast. The cost is one model call per `Δ` plus a lerp per query.

use nalgebra::Vector3;

/// Linear interpolation of a model sampled on a uniform grid of spacing `dt_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSampler {
    dt_s: f64,
    t0_s: f64,
    v0: Vector3<f64>,
    v1: Vector3<f64>,
    valid: bool,
}

impl LinearSampler {
    /// Sampler with grid spacing `dt_s` (> 0; non-finite or non-positive values fall back to 1 s).
    ///
    /// ```
    /// use adcs_sim::torques::sampling::LinearSampler;
    /// use nalgebra::Vector3;
    /// let mut s = LinearSampler::new(10.0);
    /// let v = s.get(5.0, |t| Vector3::new(t, 0.0, 0.0));
    /// assert!((v.x - 5.0).abs() < 1e-12);
    /// ```
    pub fn new(dt_s: f64) -> Self {
        let dt_s = if dt_s.is_finite() && dt_s > 0.0 {
            dt_s
        } else {
            1.0
        };
        Self {
            dt_s,
            t0_s: 0.0,
            v0: Vector3::zeros(),
            v1: Vector3::zeros(),
            valid: false,
        }
    }

    /// Value at `t_s`, calling `model(t)` at grid times as needed (twice on a jump, once when moving on to
    /// the next interval, otherwise never).
    ///
    /// ```
    /// use adcs_sim::torques::sampling::LinearSampler;
    /// use nalgebra::Vector3;
    /// let mut calls = 0;
    /// let mut s = LinearSampler::new(1.0);
    /// for k in 0..100 { s.get(k as f64 * 0.1, |t| { calls += 1; Vector3::new(t * t, 0.0, 0.0) }); }
    /// assert_eq!(calls, 11);
    /// ```
    pub fn get(&mut self, t_s: f64, mut model: impl FnMut(f64) -> Vector3<f64>) -> Vector3<f64> {
        let k = (t_s / self.dt_s).floor();
        let start = k * self.dt_s;
        if !self.valid || start != self.t0_s {
            if self.valid && (start - (self.t0_s + self.dt_s)).abs() < 1e-9 * self.dt_s.max(1.0) {
                self.v0 = self.v1;
            } else {
                self.v0 = model(start);
            }
            self.t0_s = start;
            self.v1 = model(start + self.dt_s);
            self.valid = true;
        }
        let f = (t_s - self.t0_s) / self.dt_s;
        self.v0 + (self.v1 - self.v0) * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_of_a_sinusoid_is_within_the_lerp_bound() {
        // f = sin(ωt), ω = 2e-3 rad/s, Δ = 10 s: bound Δ²ω²/8 = 5e-5.
        let w = 2e-3;
        let mut s = LinearSampler::new(10.0);
        let mut worst: f64 = 0.0;
        for k in 0..60_000 {
            let t = k as f64 * 0.1;
            let v = s.get(t, |t| Vector3::new((w * t).sin(), 0.0, 0.0));
            worst = worst.max((v.x - (w * t).sin()).abs());
        }
        assert!(worst <= 5e-5 * 1.0001 && worst > 1e-5, "{worst}");
    }

    #[test]
    fn backwards_jump_resamples() {
        let mut s = LinearSampler::new(1.0);
        let a = s.get(5.5, |t| Vector3::new(t, 0.0, 0.0));
        let b = s.get(0.25, |t| Vector3::new(t, 0.0, 0.0));
        assert!((a.x - 5.5).abs() < 1e-12 && (b.x - 0.25).abs() < 1e-12);
        assert_eq!(LinearSampler::new(f64::NAN), LinearSampler::new(1.0));
    }
}
