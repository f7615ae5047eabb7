//! Coarse sun sensors: the Sun direction in body axes from cosine photodiodes on the faces.
//!
//! **Sensor model.** Photodiode `k` with unit normal `n_k` (body) and current `I_max,k` at normal incidence
//! reads `I_k = I_max,k · max(0, n_k·s) + noise` for the unit Sun vector `s` (Lambert's cosine law), plus
//! Earth albedo and glint, which this module rejects rather than models.
//!
//! **Estimate.** With normalized readings `y_k = I_k / I_max,k`, the lit set `L = {k : y_k ≥ lit_threshold}`
//! (the cosine law is poor near grazing incidence, so small readings are left out) gives the least-squares
//! solution of `y_k = n_kᵀ x`, `k ∈ L`:
//!
//! `x = (G + εI)⁻¹ Σ_L y_k n_k`, `G = Σ_L n_k n_kᵀ`, `ε = 1e-6 · tr G`,
//!
//! and `s = x/|x|`. The tiny ridge `ε` changes a well-posed solution by about 1e-6 relative and turns the
//! rank-deficient case (one or two lit faces, e.g. the Sun near a face normal of a cube) into the
//! minimum-norm solution in the span of the lit normals, which is flagged `underdetermined` (on a cube
//! with the lit threshold above the noise the unlit axes really are near zero, so it is still a good
//! direction).
//!
//! **Rejection.** Eclipse: every valid reading below `eclipse_threshold`. Glint: a reading above
//! `glint_max` (more than the direct Sun can give) is dropped. Albedo/inconsistency: with at least four lit
//! readings, the fit residual RMS above `max_residual` drops the worst reading once and refits; if still
//! above, no Sun vector is returned. With three or fewer the fit is exact and cannot reveal albedo; then
//! `| |x| − 1 | > max_norm_error` (albedo adds light, a dirty or failed diode removes it) is flagged.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::estimation::observation::{inverse_sym3, sym3_invertible};
use crate::math::lin3::{axpy, dot, mat_vec, norm_sq};
use crate::math::vector::{all_finite, normalize};
use nalgebra::{Matrix3, Vector3};

/// Largest number of photodiodes.
pub const CSS_MAX_SENSORS: usize = 12;

/// Validated sun-sensor configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CssConfig<T: Real> {
    normals_b: [Vector3<T>; CSS_MAX_SENSORS],
    i_max_a: [T; CSS_MAX_SENSORS],
    count: usize,
    thresholds: CssThresholds<T>,
}

/// Detection thresholds, as fractions of `I_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CssThresholds<T> {
    /// Eclipse if every reading is below this, in `(0, 1)` (e.g. 0.05).
    pub eclipse_threshold: T,
    /// Readings at or above this enter the fit, in `[eclipse_threshold, 1)` (e.g. 0.1).
    pub lit_threshold: T,
    /// Readings above this are glint and dropped, `> 1` (e.g. 1.2).
    pub glint_max: T,
    /// Largest accepted residual RMS of the fit, `> 0` (e.g. 0.05).
    pub max_residual: T,
    /// Largest accepted `| |x| − 1 |` before the norm is flagged, `> 0` (e.g. 0.15).
    pub max_norm_error: T,
}

impl<T: Real> CssConfig<T> {
    /// `normals_b`: 1 to 12 face normals (normalized here; they must span 3-D); `i_max_a`: current at normal
    /// incidence for each (same length, `> 0`); thresholds as documented on [`CssThresholds`].
    ///
    /// ```
    /// use adcs_core::estimation::css::{CssConfig, CssThresholds};
    /// use nalgebra::Vector3;
    /// let th = CssThresholds { eclipse_threshold: 0.05_f32, lit_threshold: 0.1, glint_max: 1.2, max_residual: 0.05, max_norm_error: 0.15 };
    /// let n = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()];
    /// assert!(CssConfig::new(&n, &[1e-3; 6], th).is_ok());
    /// assert!(CssConfig::new(&n[..2], &[1e-3; 2], th).is_err()); // do not span 3-D
    /// ```
    pub fn new(
        normals_b: &[Vector3<T>],
        i_max_a: &[T],
        thresholds: CssThresholds<T>,
    ) -> Result<Self, ConfigError> {
        let count = normals_b.len();
        if count == 0 || count > CSS_MAX_SENSORS {
            return Err(ConfigError::OutOfRange {
                field: "normals_b",
                allowed: "1 to 12 normals",
            });
        }
        if i_max_a.len() != count {
            return Err(ConfigError::Inconsistent(
                "i_max_a must have one entry per normal",
            ));
        }
        let mut normals = [Vector3::zeros(); CSS_MAX_SENSORS];
        let mut imax = [T::one(); CSS_MAX_SENSORS];
        let mut gram = Matrix3::zeros();
        for (k, (n, i)) in normals_b.iter().zip(i_max_a.iter()).enumerate() {
            if !all_finite(n) {
                return Err(ConfigError::NonFinite("normals_b"));
            }
            let Some(u) = normalize(n, T::lit(1e-6)) else {
                return Err(ConfigError::OutOfRange {
                    field: "normals_b",
                    allowed: "non-zero vectors",
                });
            };
            check::positive(*i, "i_max_a")?;
            if let (Some(ns), Some(is)) = (normals.get_mut(k), imax.get_mut(k)) {
                *ns = u;
                *is = *i;
            }
            gram += u * u.transpose();
        }
        if inverse_sym3(&gram, T::lit(1e-3)).is_none() {
            return Err(ConfigError::Inconsistent(
                "normals_b must span 3-D (no Sun direction is observable otherwise)",
            ));
        }
        let t = thresholds;
        check::in_range(
            t.eclipse_threshold,
            T::zero(),
            T::one(),
            "eclipse_threshold",
            "(0, 1)",
        )?;
        if t.eclipse_threshold <= T::zero() || t.eclipse_threshold >= T::one() {
            return Err(ConfigError::OutOfRange {
                field: "eclipse_threshold",
                allowed: "(0, 1)",
            });
        }
        check::in_range(
            t.lit_threshold,
            t.eclipse_threshold,
            T::one(),
            "lit_threshold",
            "[eclipse_threshold, 1)",
        )?;
        if t.lit_threshold >= T::one() {
            return Err(ConfigError::OutOfRange {
                field: "lit_threshold",
                allowed: "[eclipse_threshold, 1)",
            });
        }
        check::finite(t.glint_max, "glint_max")?;
        if t.glint_max <= T::one() {
            return Err(ConfigError::OutOfRange {
                field: "glint_max",
                allowed: "(1, inf)",
            });
        }
        check::positive(t.max_residual, "max_residual")?;
        check::positive(t.max_norm_error, "max_norm_error")?;
        Ok(Self {
            normals_b: normals,
            i_max_a: imax,
            count,
            thresholds: t,
        })
    }
}

/// Photodiode currents (A); entries beyond the configured count are ignored, NaN marks a failed diode.
pub type CssCurrents<T> = [T; CSS_MAX_SENSORS];

/// Flags and counts of one [`step`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CssStatus {
    /// Every valid reading below `eclipse_threshold` (or none valid): no Sun vector.
    pub eclipse: bool,
    /// Fewer than three independent lit normals: minimum-norm solution (see module doc).
    pub underdetermined: bool,
    /// Residual still above `max_residual` after dropping the worst reading: no Sun vector.
    pub residual_too_large: bool,
    /// `| |x| − 1 | > max_norm_error`: albedo or calibration suspected (Sun vector still returned).
    pub norm_mismatch: bool,
    /// One reading was dropped as an outlier by the residual test.
    pub outlier_removed: bool,
    /// Readings that were non-finite.
    pub invalid: u8,
    /// Readings dropped as glint (above `glint_max`).
    pub glint_rejected: u8,
    /// Readings used in the final fit.
    pub lit: u8,
}

/// Result of one [`step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CssOutput<T: Real> {
    /// Unit Sun vector in body axes; `None` in eclipse, with no lit reading, or on a failed residual test.
    pub sun_b: Option<Vector3<T>>,
    /// Residual RMS of the final fit (fraction of `I_max`).
    pub residual_rms: T,
    /// `|x|`, ideally 1 (fraction of the expected solar intensity).
    pub intensity: T,
    /// Flags and counts.
    pub status: CssStatus,
}

/// Processes one set of currents.
///
/// ```
/// use adcs_core::estimation::css::*;
/// use nalgebra::Vector3;
/// let th = CssThresholds { eclipse_threshold: 0.05_f64, lit_threshold: 0.1, glint_max: 1.2, max_residual: 0.05, max_norm_error: 0.15 };
/// let n = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()];
/// let cfg = CssConfig::new(&n, &[1.0; 6], th).unwrap();
/// let s = Vector3::new(0.6, -0.48, 0.64);
/// let mut i = [0.0; CSS_MAX_SENSORS];
/// for (c, nk) in i.iter_mut().zip(n.iter()) { *c = nk.dot(&s).max(0.0); }
/// let out = step(&cfg, &i);
/// assert!((out.sun_b.unwrap() - s).norm() < 1e-5);
/// ```
pub fn step<T: Real>(cfg: &CssConfig<T>, currents_a: &CssCurrents<T>) -> CssOutput<T> {
    let th = &cfg.thresholds;
    let mut status = CssStatus::default();
    let mut y = [T::zero(); CSS_MAX_SENSORS];
    // Bit k set: reading k is lit and used in the fit.
    let mut lit_mask = 0u16;
    let mut any_valid = false;
    let mut any_above_eclipse = false;
    let sensors = cfg
        .i_max_a
        .iter()
        .zip(currents_a.iter())
        .zip(y.iter_mut())
        .enumerate();
    for (k, ((imax, cur), yk)) in sensors {
        if k >= cfg.count {
            break;
        }
        let v = *cur / *imax;
        if !v.is_finite() {
            status.invalid += 1;
            continue;
        }
        any_valid = true;
        if v >= th.eclipse_threshold {
            any_above_eclipse = true;
        }
        if v > th.glint_max {
            status.glint_rejected += 1;
            continue;
        }
        *yk = v;
        if v >= th.lit_threshold {
            lit_mask |= bit(k);
        }
    }
    let none = |status: CssStatus| CssOutput {
        sun_b: None,
        residual_rms: T::zero(),
        intensity: T::zero(),
        status,
    };
    if !any_valid || !any_above_eclipse {
        status.eclipse = true;
        return none(status);
    }
    let Some(mut fit) = fit(cfg, &y, lit_mask) else {
        return none(status);
    };
    if fit.residual_rms > th.max_residual && fit.lit >= 4 {
        lit_mask &= !bit(fit.worst);
        status.outlier_removed = true;
        match self::fit(cfg, &y, lit_mask) {
            Some(f) if f.residual_rms <= th.max_residual => fit = f,
            Some(f) => {
                status.residual_too_large = true;
                status.lit = f.lit;
                return CssOutput {
                    residual_rms: f.residual_rms,
                    ..none(status)
                };
            }
            None => return none(status),
        }
    } else if fit.residual_rms > th.max_residual {
        status.residual_too_large = true;
        status.lit = fit.lit;
        return CssOutput {
            residual_rms: fit.residual_rms,
            ..none(status)
        };
    }
    status.lit = fit.lit;
    status.underdetermined = fit.underdetermined;
    let intensity = norm_sq(&fit.x).sqrt_hw();
    status.norm_mismatch = (intensity - T::one()).abs() > th.max_norm_error;
    // `vector::normalize(&fit.x, 1e-6)` with the norm just computed (the same tests and divisions).
    let x = &fit.x;
    let sun_b = (intensity.is_finite() && intensity > T::lit(1e-6))
        .then(|| Vector3::new(x.x / intensity, x.y / intensity, x.z / intensity));
    CssOutput {
        sun_b,
        residual_rms: fit.residual_rms,
        intensity,
        status,
    }
}

struct Fit<T: Real> {
    x: Vector3<T>,
    residual_rms: T,
    worst: usize,
    lit: u8,
    underdetermined: bool,
}

fn fit<T: Real>(cfg: &CssConfig<T>, y: &[T; CSS_MAX_SENSORS], lit_mask: u16) -> Option<Fit<T>> {
    let mut gram = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    let mut lit = 0u8;
    for (_, n, yk) in lit_readings(cfg, y, lit_mask) {
        // G is symmetric: the upper triangle is accumulated and mirrored below.
        gram.m11 += n.x * n.x;
        gram.m12 += n.x * n.y;
        gram.m13 += n.x * n.z;
        gram.m22 += n.y * n.y;
        gram.m23 += n.y * n.z;
        gram.m33 += n.z * n.z;
        rhs = axpy(&rhs, yk, n);
        lit += 1;
    }
    if lit == 0 {
        return None;
    }
    (gram.m21, gram.m31, gram.m32) = (gram.m12, gram.m13, gram.m23);
    let eps = (gram.m11 + gram.m22 + gram.m33) * T::lit(1e-6);
    let underdetermined = !sym3_invertible(&gram, T::lit(1e-3));
    let mut ridged = gram;
    ridged.m11 += eps;
    ridged.m22 += eps;
    ridged.m33 += eps;
    let x = mat_vec(&inverse_sym3(&ridged, T::lit(1e-15))?, &rhs);
    let mut sum2 = T::zero();
    let (mut worst, mut worst_r) = (0usize, -T::one());
    for (k, n, yk) in lit_readings(cfg, y, lit_mask) {
        let r = (yk - dot(n, &x)).abs();
        sum2 += r * r;
        if r > worst_r {
            worst = k;
            worst_r = r;
        }
    }
    let n_lit: T = nalgebra::convert(f64::from(lit));
    Some(Fit {
        x,
        residual_rms: (sum2 / n_lit).sqrt_hw(),
        worst,
        lit,
        underdetermined,
    })
}

/// `1 << k` (zero for `k ≥ 16`, which no sensor index reaches).
#[inline(always)]
fn bit(k: usize) -> u16 {
    u32::try_from(k)
        .ok()
        .and_then(|k| 1u16.checked_shl(k))
        .unwrap_or(0)
}

/// The lit readings `(k, n_k, y_k)` of `lit_mask` in increasing `k` (bit `k` set: reading `k` is used).
///
/// NOTE: iterating the set bits instead of all twelve slots with a flag array saves about 50 instructions
/// per pass on the Cortex-M4F (four passes with an outlier refit); the order, and so the sums, are the same.
#[inline(always)]
fn lit_readings<'a, T: Real>(
    cfg: &'a CssConfig<T>,
    y: &'a [T; CSS_MAX_SENSORS],
    lit_mask: u16,
) -> impl Iterator<Item = (usize, &'a Vector3<T>, T)> + 'a {
    let mut m = lit_mask;
    // Each item clears one set bit: at most 16 items, whatever the mask.
    core::iter::from_fn(move || {
        while m != 0 {
            let k = m.trailing_zeros() as usize;
            m &= m - 1;
            if let (Some(n), Some(yk)) = (cfg.normals_b.get(k), y.get(k)) {
                return Some((k, n, *yk));
            }
        }
        None
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn th<T: Real>() -> CssThresholds<T> {
        CssThresholds {
            eclipse_threshold: T::lit(0.05),
            lit_threshold: T::lit(0.1),
            glint_max: T::lit(1.2),
            max_residual: T::lit(0.05),
            max_norm_error: T::lit(0.15),
        }
    }

    /// Cube faces plus six diagonal diodes (12 sensors).
    fn normals<T: Real>() -> [Vector3<T>; 12] {
        let v = |x: f64, y: f64, z: f64| Vector3::new(T::lit(x), T::lit(y), T::lit(z));
        [
            v(1.0, 0.0, 0.0),
            v(-1.0, 0.0, 0.0),
            v(0.0, 1.0, 0.0),
            v(0.0, -1.0, 0.0),
            v(0.0, 0.0, 1.0),
            v(0.0, 0.0, -1.0),
            v(1.0, 1.0, 1.0),
            v(-1.0, -1.0, 1.0),
            v(1.0, -1.0, -1.0),
            v(-1.0, 1.0, -1.0),
            v(1.0, 1.0, -1.0),
            v(-1.0, 1.0, 1.0),
        ]
    }

    fn currents<T: Real>(cfg: &CssConfig<T>, s: &Vector3<T>, scale: T) -> CssCurrents<T> {
        let mut c = [T::zero(); CSS_MAX_SENSORS];
        for (ck, (n, im)) in c
            .iter_mut()
            .zip(cfg.normals_b.iter().zip(cfg.i_max_a.iter()))
            .take(cfg.count)
        {
            *ck = n.dot(s).max(T::zero()) * *im * scale;
        }
        c
    }

    #[test]
    fn exact_sun_vector_f64_f32_twelve_diodes() {
        let n = normals::<f64>();
        let cfg = CssConfig::new(&n, &[2e-3; 12], th()).unwrap();
        let s = Vector3::new(0.3, 0.5, -0.81).normalize();
        let out = step(&cfg, &currents(&cfg, &s, 1.0));
        // Noise-free cosine readings: exact up to the ridge ε = 1e-6 tr G, which shrinks x by about
        // ε/λ_min(G) ≈ 1e-5 relative (the direction is unaffected when G ∝ I, nearly so here).
        assert!((out.sun_b.unwrap() - s).norm() < 1e-5);
        assert!(out.status.lit >= 4 && !out.status.underdetermined);
        assert!(
            out.residual_rms < 2e-5 && (out.intensity - 1.0).abs() < 2e-5,
            "{} {}",
            out.residual_rms,
            out.intensity
        );
        let n32 = normals::<f32>();
        let cfg32 = CssConfig::new(&n32, &[2e-3; 12], th()).unwrap();
        let out32 = step(&cfg32, &currents(&cfg32, &s.cast(), 1.0));
        // f32 within 1e-5 of f64.
        assert!((out32.sun_b.unwrap().cast::<f64>() - out.sun_b.unwrap()).norm() < 1e-5);
    }

    #[test]
    fn degenerate_eclipse() {
        let n = normals::<f64>();
        let cfg = CssConfig::new(&n, &[1.0; 12], th()).unwrap();
        let out = step(&cfg, &[0.01; CSS_MAX_SENSORS]);
        assert!(out.status.eclipse && out.sun_b.is_none());
        let out = step(&cfg, &[f64::NAN; CSS_MAX_SENSORS]);
        assert!(out.status.eclipse && out.status.invalid == 12);
    }

    #[test]
    fn degenerate_glint_dropped() {
        let n = normals::<f64>();
        let cfg = CssConfig::new(&n, &[1.0; 12], th()).unwrap();
        let s = Vector3::new(0.5, 0.6, 0.62).normalize();
        let mut c = currents(&cfg, &s, 1.0);
        c[1] = 3.0; // −x face, in shadow, reads a reflection
        let out = step(&cfg, &c);
        assert_eq!(out.status.glint_rejected, 1);
        assert!((out.sun_b.unwrap() - s).norm() < 1e-5);
    }

    #[test]
    fn degenerate_albedo_outlier_removed_or_rejected() {
        let n = normals::<f64>();
        let cfg = CssConfig::new(&n, &[1.0; 12], th()).unwrap();
        let s = Vector3::new(0.5, 0.6, 0.62).normalize();
        let mut c = currents(&cfg, &s, 1.0);
        c[3] = 0.4; // −y face lit by the Earth
        let out = step(&cfg, &c);
        assert!(out.status.outlier_removed && !out.status.residual_too_large);
        assert!((out.sun_b.unwrap() - s).norm() < 1e-5);
        // Two inconsistent readings: one removal is not enough.
        c[5] = 0.4;
        let out = step(&cfg, &c);
        assert!(out.status.residual_too_large && out.sun_b.is_none());
    }

    #[test]
    fn degenerate_underdetermined_cube() {
        // Six cube faces; Sun 20° from +x in the x–y plane: two lit faces, rank-2 fit.
        let n = &normals::<f64>()[..6];
        let cfg = CssConfig::new(n, &[1.0; 6], th()).unwrap();
        let a = 20f64.to_radians();
        let s = Vector3::new(a.cos(), a.sin(), 0.0);
        let out = step(&cfg, &currents(&cfg, &s, 1.0));
        assert!(out.status.underdetermined && out.status.lit == 2);
        // The unlit axis is truly zero here: minimum-norm is the exact direction (ridge 1e-6).
        assert!((out.sun_b.unwrap() - s).norm() < 1e-5);
        // Sun on the +z normal: one lit face.
        let out = step(&cfg, &currents(&cfg, &Vector3::z(), 1.0));
        assert!(out.status.underdetermined && out.status.lit == 1);
        assert!((out.sun_b.unwrap() - Vector3::z()).norm() < 1e-5);
    }

    #[test]
    fn degenerate_norm_mismatch_flagged() {
        let n = &normals::<f64>()[..6];
        let cfg = CssConfig::new(n, &[1.0; 6], th()).unwrap();
        let s = Vector3::new(0.5, 0.6, 0.62).normalize();
        let out = step(&cfg, &currents(&cfg, &s, 1.3)); // 30 % extra light on every lit face
        assert!(out.status.norm_mismatch && out.sun_b.is_some());
    }

    #[test]
    fn config_rejects_bad_fields() {
        let n = normals::<f64>();
        assert!(CssConfig::new(&n[..0], &[], th()).is_err());
        assert!(CssConfig::new(&n, &[1.0; 11], th()).is_err());
        assert_eq!(
            CssConfig::new(&n, &[0.0; 12], th()),
            Err(ConfigError::OutOfRange {
                field: "i_max_a",
                allowed: "(0, inf)"
            })
        );
        let mut t = th::<f64>();
        t.glint_max = 0.9;
        assert!(CssConfig::new(&n, &[1.0; 12], t).is_err());
        let mut t = th::<f64>();
        t.lit_threshold = 0.01;
        assert!(CssConfig::new(&n, &[1.0; 12], t).is_err());
    }

    proptest! {
        #[test]
        fn garbage_bits_finite(bits in prop::array::uniform12(any::<u32>())) {
            let n = normals::<f32>();
            let cfg = CssConfig::new(&n, &[1e-3; 12], th()).unwrap();
            let c = bits.map(f32::from_bits);
            let out = step(&cfg, &c);
            prop_assert!(out.residual_rms.is_finite() && out.intensity.is_finite());
            if let Some(s) = out.sun_b {
                prop_assert!(all_finite(&s) && (s.norm() - 1.0).abs() < 1e-5);
            }
        }
    }
}
