//! Coarse sun sensors: cosine photodiodes.
//!
//! Diode `k` with unit normal `n_k` (body axes) and full-scale output `I_k` reads
//! `I_k · (f · c(n_k·ŝ) + a · c(n_k·ê)) + noise`, clamped at zero, where `ŝ` is the Sun direction, `f ∈ [0, 1]`
//! the illuminated fraction of the solar disc (0 in umbra, so eclipse gives zero, fractional in penumbra),
//! `ê` the direction to the Earth's centre (nadir) and `a ≥ 0` an optional Earth-albedo irradiance ratio
//! (the reflected irradiance at the spacecraft over the solar constant; ~0.1–0.3 in LEO over a bright sunlit
//! Earth, supplied by the caller). `c(x) = x` inside the field of view (`x ≥ cos FOV`) and 0 outside.
//!
//! NOTE: the albedo is a point source at nadir with a cosine response — a first-order model; the Earth's
//! disc spans ~130° in LEO, and a diode near the horizon sees part of it. Good enough to bias a coarse
//! estimate the way a real one is biased.

use super::{gaussian, rng};
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

/// One photodiode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Photodiode {
    /// Unit normal, body axes.
    pub normal_b: Vector3<f64>,
    /// Output at normal incidence of the full Sun (e.g. A, or normalised to 1).
    pub full_scale: f64,
    /// Half-angle of the field of view (rad), in (0, π/2].
    pub fov_half_angle_rad: f64,
}

/// A set of photodiodes with a common noise level.
#[derive(Debug, Clone)]
pub struct CoarseSunSensors {
    diodes: Vec<Photodiode>,
    cos_fov: Vec<f64>,
    noise_std: f64,
    rng: ChaCha8Rng,
}

impl CoarseSunSensors {
    /// Validates the diodes (unit normals within 1e-9, positive full scale, FOV in (0, π/2]) and the noise
    /// standard deviation (output units); noise from `rng(seed, stream)`.
    ///
    /// ```
    /// use adcs_sim::sensors::coarse_sun::CoarseSunSensors;
    /// let css = CoarseSunSensors::cube(1.0, 80f64.to_radians(), 0.01, 1, 2).unwrap();
    /// assert_eq!(css.len(), 6);
    /// ```
    pub fn new(
        diodes: Vec<Photodiode>,
        noise_std: f64,
        seed: u64,
        stream: u64,
    ) -> Result<Self, ConfigError> {
        check::non_negative(noise_std, "noise_std")?;
        let mut cos_fov = Vec::with_capacity(diodes.len());
        for d in &diodes {
            if !adcs_core::math::vector::all_finite(&d.normal_b)
                || (d.normal_b.norm() - 1.0).abs() > 1e-9
            {
                return Err(ConfigError::OutOfRange {
                    field: "normal_b",
                    allowed: "unit length within 1e-9",
                });
            }
            check::positive(d.full_scale, "full_scale")?;
            check::in_range(
                d.fov_half_angle_rad,
                f64::MIN_POSITIVE,
                core::f64::consts::FRAC_PI_2,
                "fov_half_angle_rad",
                "(0, pi/2]",
            )?;
            cos_fov.push(d.fov_half_angle_rad.cos());
        }
        Ok(Self {
            diodes,
            cos_fov,
            noise_std,
            rng: rng(seed, stream),
        })
    }

    /// Six diodes on the faces ±x, ±y, ±z.
    ///
    /// ```
    /// use adcs_sim::sensors::coarse_sun::CoarseSunSensors;
    /// assert!(CoarseSunSensors::cube(1.0, 2.0, 0.0, 1, 2).is_err()); // FOV > 90°
    /// ```
    pub fn cube(
        full_scale: f64,
        fov_half_angle_rad: f64,
        noise_std: f64,
        seed: u64,
        stream: u64,
    ) -> Result<Self, ConfigError> {
        let mut diodes = Vec::with_capacity(6);
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            for s in [1.0, -1.0] {
                diodes.push(Photodiode {
                    normal_b: axis * s,
                    full_scale,
                    fov_half_angle_rad,
                });
            }
        }
        Self::new(diodes, noise_std, seed, stream)
    }

    /// Number of diodes.
    ///
    /// ```
    /// use adcs_sim::sensors::coarse_sun::CoarseSunSensors;
    /// assert!(CoarseSunSensors::new(vec![], 0.0, 1, 2).unwrap().is_empty());
    /// ```
    pub fn len(&self) -> usize {
        self.diodes.len()
    }

    /// True without diodes.
    ///
    /// ```
    /// use adcs_sim::sensors::coarse_sun::CoarseSunSensors;
    /// assert!(!CoarseSunSensors::cube(1.0, 1.0, 0.0, 1, 2).unwrap().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.diodes.is_empty()
    }

    /// Outputs, one per diode, written into `out` (resized to the number of diodes). `sun_b` is the unit
    /// Sun direction, `illumination` the visible fraction of the solar disc (clamped to [0, 1]),
    /// `albedo` an optional `(nadir_b, ratio)`. A non-finite direction counts as no light.
    ///
    /// ```
    /// use adcs_sim::sensors::coarse_sun::CoarseSunSensors;
    /// use nalgebra::Vector3;
    /// let mut css = CoarseSunSensors::cube(1.0, 80f64.to_radians(), 0.0, 1, 2).unwrap();
    /// let mut out = Vec::new();
    /// css.measure(&Vector3::new(0.6, 0.0, 0.8), 1.0, None, &mut out);
    /// assert!((out[0] - 0.6).abs() < 1e-15 && (out[4] - 0.8).abs() < 1e-15 && out[1] == 0.0);
    /// css.measure(&Vector3::new(0.6, 0.0, 0.8), 0.0, None, &mut out); // eclipse
    /// assert!(out.iter().all(|&i| i == 0.0));
    /// ```
    pub fn measure(
        &mut self,
        sun_b: &Vector3<f64>,
        illumination: f64,
        albedo: Option<(Vector3<f64>, f64)>,
        out: &mut Vec<f64>,
    ) {
        let f = if illumination.is_finite() {
            illumination.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let sun_ok = adcs_core::math::vector::all_finite(sun_b);
        out.clear();
        for (d, cf) in self.diodes.iter().zip(self.cos_fov.iter()) {
            let cosine = |dir: &Vector3<f64>| {
                let c = d.normal_b.dot(dir);
                if c >= *cf && c > 0.0 { c } else { 0.0 }
            };
            let mut signal = if sun_ok { f * cosine(sun_b) } else { 0.0 };
            if let Some((nadir_b, ratio)) = albedo
                && adcs_core::math::vector::all_finite(&nadir_b)
                && ratio.is_finite()
                && ratio > 0.0
            {
                signal += ratio * cosine(&nadir_b);
            }
            let noisy = d.full_scale * signal + gaussian(&mut self.rng, self.noise_std);
            out.push(noisy.max(0.0));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_of_view_and_albedo() {
        let mut css = CoarseSunSensors::cube(2.0, 60f64.to_radians(), 0.0, 1, 2).unwrap();
        let mut out = Vec::new();
        // Sun 70° off +x (cos = 0.342 < cos 60° = 0.5): +x diode dark; +z at 20°: 2·cos 20°.
        let s = Vector3::new(70f64.to_radians().cos(), 0.0, 70f64.to_radians().sin());
        css.measure(&s, 1.0, None, &mut out);
        assert_eq!(out[0], 0.0);
        assert!((out[4] - 2.0 * 20f64.to_radians().cos()).abs() < 1e-15);
        // Albedo 0.3 from nadir = −z adds 2·0.3 to the −z diode only.
        css.measure(&s, 0.5, Some((-Vector3::z(), 0.3)), &mut out);
        assert!((out[5] - 0.6).abs() < 1e-15);
        assert!((out[4] - 20f64.to_radians().cos()).abs() < 1e-15);
        css.measure(&Vector3::new(f64::NAN, 0.0, 0.0), 1.0, None, &mut out);
        assert!(out.iter().all(|&i| i == 0.0));
    }
}
