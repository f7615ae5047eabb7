//! Magnetometer calibration applied from parameters (bias, scale factors, misalignment/cross-coupling).
//!
//! **Model.** The sensor reads `b_raw = D b_true + bias + noise` (body axes), with `D` the 3×3 matrix that
//! combines the per-axis scale factors (diagonal) and the misalignment / non-orthogonality / soft-iron
//! cross-coupling (off-diagonal). The correction applied is the exact inverse:
//!
//! `b_cal = M (b_raw − bias)`, `M = D⁻¹`.
//!
//! [`MagCalConfig::new`] takes `M` and `bias` directly (e.g. from a ground ellipsoid fit, which yields
//! `M` and `bias`); [`MagCalConfig::from_sensor_model`] takes `D` from scale factors `s` and symmetric
//! cross-coupling terms `c = (c_xy, c_xz, c_yz)`, `D = [[s_x, c_xy, c_xz], [c_xy, s_y, c_yz], [c_xz, c_yz,
//! s_z]]`, and inverts it once at configuration time. The flight step is one subtraction and one 3×3
//! product.
//!
//! The step also checks plausibility: a non-finite raw sample gives a zero field with
//! [`MagCalStatus::Invalid`]; a calibrated magnitude outside `[min_field, max_field]` (e.g. 15–65 µT in LEO)
//! is returned but flagged [`MagCalStatus::OutOfRange`].

use crate::Real;
use crate::error::{ConfigError, check};
use crate::math::lin3::{mat_vec, norm_sq, sub};
use crate::math::vector::all_finite;
use nalgebra::{Matrix3, Vector3};

/// Validated calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagCalConfig<T> {
    bias: Vector3<T>,
    m: Matrix3<T>,
    min_field: T,
    max_field: T,
}

impl<T: Real> MagCalConfig<T> {
    /// `bias` (raw unit, e.g. tesla), correction matrix `m = D⁻¹` (finite, `|det m| ≥ 1e-3 · (‖m‖_F²/3)^{3/2}`
    /// so it is well conditioned), plausible calibrated magnitude range `0 ≤ min_field < max_field`.
    ///
    /// ```
    /// use adcs_core::estimation::mag_calibration::MagCalConfig;
    /// use nalgebra::{Matrix3, Vector3};
    /// assert!(MagCalConfig::new(Vector3::zeros(), Matrix3::identity(), 1.5e-5_f32, 6.5e-5).is_ok());
    /// assert!(MagCalConfig::new(Vector3::zeros(), Matrix3::zeros(), 1.5e-5_f32, 6.5e-5).is_err());
    /// ```
    pub fn new(
        bias: Vector3<T>,
        m: Matrix3<T>,
        min_field: T,
        max_field: T,
    ) -> Result<Self, ConfigError> {
        if !all_finite(&bias) {
            return Err(ConfigError::NonFinite("bias"));
        }
        if !m.iter().all(|x| x.is_finite()) {
            return Err(ConfigError::NonFinite("m"));
        }
        let f2 = m.norm_squared() / T::lit(3.0);
        let det = m.determinant();
        if !det.is_finite() || det.abs() < T::lit(1e-3) * f2 * f2.sqrt_hw() || f2 <= T::zero() {
            return Err(ConfigError::OutOfRange {
                field: "m",
                allowed: "well-conditioned (|det| >= 1e-3 of an orthogonal matrix of the same size)",
            });
        }
        let min_field = check::non_negative(min_field, "min_field")?;
        let max_field = check::positive(max_field, "max_field")?;
        if max_field <= min_field {
            return Err(ConfigError::Inconsistent("max_field must exceed min_field"));
        }
        Ok(Self {
            bias,
            m,
            min_field,
            max_field,
        })
    }

    /// From the sensor model `D` (module doc): `scale` per axis `> 0`, `cross = (c_xy, c_xz, c_yz)`.
    ///
    /// ```
    /// use adcs_core::estimation::mag_calibration::{apply, MagCalConfig};
    /// use nalgebra::Vector3;
    /// let cfg = MagCalConfig::from_sensor_model(Vector3::new(1e-6, 0.0, 0.0), Vector3::new(1.1_f64, 1.0, 0.9),
    ///     Vector3::new(0.01, 0.0, 0.0), 0.0, 1.0).unwrap();
    /// let b_true = Vector3::new(2e-5, -1e-5, 3e-5);
    /// let d = nalgebra::Matrix3::new(1.1, 0.01, 0.0, 0.01, 1.0, 0.0, 0.0, 0.0, 0.9);
    /// let out = apply(&cfg, &(d * b_true + Vector3::new(1e-6, 0.0, 0.0)));
    /// assert!((out.b_b - b_true).norm() < 1e-18);
    /// ```
    pub fn from_sensor_model(
        bias: Vector3<T>,
        scale: Vector3<T>,
        cross: Vector3<T>,
        min_field: T,
        max_field: T,
    ) -> Result<Self, ConfigError> {
        let scale = check::positive3(&scale, "scale")?;
        if !all_finite(&cross) {
            return Err(ConfigError::NonFinite("cross"));
        }
        let d = Matrix3::new(
            scale.x, cross.x, cross.y, cross.x, scale.y, cross.z, cross.y, cross.z, scale.z,
        );
        let Some(m) = d.try_inverse() else {
            return Err(ConfigError::Inconsistent(
                "sensor matrix D from scale and cross is singular",
            ));
        };
        Self::new(bias, m, min_field, max_field)
    }
}

/// Plausibility of the calibrated sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MagCalStatus {
    /// Calibrated, magnitude within `[min_field, max_field]`.
    Ok,
    /// Calibrated, but the magnitude is outside the plausible range (returned anyway).
    OutOfRange,
    /// Raw sample non-finite: zero returned.
    Invalid,
}

/// Calibrated sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagCalOutput<T: Real> {
    /// `b_cal = M (b_raw − bias)` (body axes, raw unit); zero when invalid.
    pub b_b: Vector3<T>,
    /// Plausibility.
    pub status: MagCalStatus,
}

/// Applies the calibration to one raw sample.
///
/// ```
/// use adcs_core::estimation::mag_calibration::{apply, MagCalConfig, MagCalStatus};
/// use nalgebra::{Matrix3, Vector3};
/// let cfg = MagCalConfig::new(Vector3::new(1e-6_f32, 0.0, 0.0), Matrix3::identity(), 1.5e-5, 6.5e-5).unwrap();
/// let out = apply(&cfg, &Vector3::new(3.1e-5, 0.0, 0.0));
/// assert_eq!(out.status, MagCalStatus::Ok);
/// assert!((out.b_b.x - 3e-5).abs() < 1e-11);
/// ```
pub fn apply<T: Real>(cfg: &MagCalConfig<T>, b_raw: &Vector3<T>) -> MagCalOutput<T> {
    if !all_finite(b_raw) {
        return MagCalOutput {
            b_b: Vector3::zeros(),
            status: MagCalStatus::Invalid,
        };
    }
    let b = mat_vec(&cfg.m, &sub(b_raw, &cfg.bias));
    let n = norm_sq(&b).sqrt_hw();
    if !n.is_finite() {
        return MagCalOutput {
            b_b: Vector3::zeros(),
            status: MagCalStatus::Invalid,
        };
    }
    let status = if n >= cfg.min_field && n <= cfg.max_field {
        MagCalStatus::Ok
    } else {
        MagCalStatus::OutOfRange
    };
    MagCalOutput { b_b: b, status }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn inverts_sensor_model_f64_f32() {
        let bias = Vector3::new(1.2e-6, -0.8e-6, 2.0e-6);
        let (s, c) = (
            Vector3::new(1.05, 0.97, 1.02),
            Vector3::new(0.02, -0.01, 0.015),
        );
        let d = Matrix3::new(s.x, c.x, c.y, c.x, s.y, c.z, c.y, c.z, s.z);
        let cfg = MagCalConfig::from_sensor_model(bias, s, c, 1.5e-5, 6.5e-5).unwrap();
        let b_true = Vector3::new(2.1e-5, -3.3e-5, 1.7e-5);
        let out = apply(&cfg, &(d * b_true + bias));
        // Exact inverse: rounding (1e-16 relative of 4e-5).
        assert!((out.b_b - b_true).norm() < 1e-19);
        assert_eq!(out.status, MagCalStatus::Ok);
        let cfg32 =
            MagCalConfig::from_sensor_model(bias.cast::<f32>(), s.cast(), c.cast(), 1.5e-5, 6.5e-5)
                .unwrap();
        let out32 = apply(&cfg32, &(d * b_true + bias).cast());
        // f32: 1e-7 relative of 4e-5 T, times the conditioning (~1.1).
        assert!((out32.b_b.cast::<f64>() - b_true).norm() < 2e-11);
    }

    #[test]
    fn degenerate_invalid_and_out_of_range() {
        let cfg =
            MagCalConfig::new(Vector3::zeros(), Matrix3::identity(), 1.5e-5_f64, 6.5e-5).unwrap();
        let out = apply(&cfg, &Vector3::new(f64::NAN, 0.0, 0.0));
        assert_eq!(out.status, MagCalStatus::Invalid);
        assert_eq!(out.b_b, Vector3::zeros());
        let out = apply(&cfg, &Vector3::new(1e-3, 0.0, 0.0)); // 1 mT: saturated or magnet nearby
        assert_eq!(out.status, MagCalStatus::OutOfRange);
        let out = apply(&cfg, &Vector3::new(f64::MAX, f64::MAX, 0.0)); // overflows the norm
        assert_eq!(out.status, MagCalStatus::Invalid);
    }

    #[test]
    fn config_rejects_bad_fields() {
        let z = Vector3::<f64>::zeros();
        assert_eq!(
            MagCalConfig::new(
                Vector3::new(f64::NAN, 0.0, 0.0),
                Matrix3::identity(),
                0.0,
                1.0
            ),
            Err(ConfigError::NonFinite("bias"))
        );
        let singular = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1e-6);
        assert!(MagCalConfig::new(z, singular, 0.0, 1.0).is_err());
        assert!(MagCalConfig::new(z, Matrix3::identity(), 1.0, 1.0).is_err());
        assert!(
            MagCalConfig::from_sensor_model(z, Vector3::new(1.0, 0.0, 1.0), z, 0.0, 1.0).is_err()
        );
        assert!(
            MagCalConfig::from_sensor_model(
                z,
                Vector3::repeat(1.0),
                Vector3::new(1.0, 1.0, 1.0),
                0.0,
                1.0
            )
            .is_err()
        );
    }

    proptest! {
        #[test]
        fn garbage_bits_finite(bits in prop::array::uniform3(any::<u32>())) {
            let cfg = MagCalConfig::new(Vector3::new(1e-6_f32, 0.0, 0.0), Matrix3::identity() * 1.1, 1.5e-5, 6.5e-5).unwrap();
            let out = apply(&cfg, &Vector3::from(bits.map(f32::from_bits)));
            prop_assert!(all_finite(&out.b_b));
        }
    }
}
