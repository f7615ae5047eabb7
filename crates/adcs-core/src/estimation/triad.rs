//! TRIAD: the attitude from two vector observations (Black 1964), with the covariance of Shuster & Oh
//! (1981, "Three-axis attitude determination from vector observations", J. Guidance Control 4(1), eq. (35)).
//!
//! The more accurate observation (smaller `sigma_rad`) is the primary, `t₁ = b₁`; the secondary only fixes
//! the rotation about it: `t₂ = (b₁ × b₂)/|b₁ × b₂|`, `t₃ = t₁ × t₂`, the same triad from the references,
//! and `R(q_ib) = Σ_k t_k,i t_k,bᵀ` (body → inertial), converted with Shepperd's method.
//!
//! Covariance of the body-frame error `δθ_b` (see [`observation`](super::observation)), first order in the
//! noise, with `c = b₁·b₂` and `s² = |b₁ × b₂|²`:
//!
//! `P = σ₁² I + s⁻² [ (σ₂² − σ₁²) b₁b₁ᵀ + σ₁² c (b₁b₂ᵀ + b₂b₁ᵀ) ]`.
//!
//! In the triad frame this is variance `σ₁²` about `t₂` and `t₃` (the primary's own noise), `(σ₂² + c²σ₁²)/s²`
//! about `t₁`, and the `t₁`–`t₃` correlation `cσ₁²/s` that the primary's error induces in the plane of the
//! secondary. The Monte Carlo in `tests/tests/estimation_mc.rs` checks it.
//!
//! TRIAD has no state: it is a pure function of the two observations.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::estimation::observation::{AttitudeSolution, UnitObservation, VectorObservation};
use crate::math::dcm;
use crate::math::lin3::{cross, dot, mat_add, norm_sq, outer};
use nalgebra::{Matrix3, Vector3};

/// Validated TRIAD configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriadConfig<T> {
    /// `sin` of the smallest accepted angle between the two vectors (body and reference each).
    sin_min_separation: T,
    /// Shortest accepted raw vector.
    min_norm: T,
}

impl<T: Real> TriadConfig<T> {
    /// `min_separation_rad ∈ (0, π/2]`: below this angle (or within it of anti-parallel) the geometry is
    /// rejected as near-parallel; `min_norm > 0`: shortest accepted raw vector (same unit as the inputs).
    ///
    /// ```
    /// use adcs_core::estimation::triad::TriadConfig;
    /// assert!(TriadConfig::new(0.1_f32, 1e-9).is_ok());
    /// assert!(TriadConfig::new(0.0_f32, 1e-9).is_err());
    /// ```
    pub fn new(min_separation_rad: T, min_norm: T) -> Result<Self, ConfigError> {
        let a = check::finite(min_separation_rad, "min_separation_rad")?;
        if a <= T::zero() || a > T::frac_pi_2() {
            return Err(ConfigError::OutOfRange {
                field: "min_separation_rad",
                allowed: "(0, pi/2]",
            });
        }
        let min_norm = check::positive(min_norm, "min_norm")?;
        Ok(Self {
            // The flight kernel (within 2e-7 of libm for f32, libm itself for f64): libm's `sinf`
            // evaluates in f64 and would link its argument reduction into an f32 image.
            sin_min_separation: a.sin_cos_fast().0,
            min_norm,
        })
    }
}

/// What TRIAD met.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TriadStatus {
    /// Solution computed.
    Ok,
    /// One or both observations absent (`None`).
    MissingVector,
    /// An observation was non-finite, zero or had a non-positive sigma.
    InvalidVector,
    /// The two vectors are (anti-)parallel within `min_separation_rad` in the body or the reference frame.
    NearParallel,
}

/// TRIAD result: the solution when the status is [`TriadStatus::Ok`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriadOutput<T: Real> {
    /// Attitude and Shuster–Oh covariance; `None` unless `status == Ok`.
    pub solution: Option<AttitudeSolution<T>>,
    /// Outcome.
    pub status: TriadStatus,
    /// `true` when the first observation was used as the primary (it had the smaller or equal sigma).
    pub first_is_primary: bool,
}

impl<T: Real> TriadOutput<T> {
    fn fail(status: TriadStatus) -> Self {
        Self {
            solution: None,
            status,
            first_is_primary: true,
        }
    }
}

/// TRIAD from two observations; the more accurate one is the primary.
///
/// ```
/// use adcs_core::estimation::{observation::VectorObservation, triad};
/// use adcs_core::math::quat;
/// use nalgebra::Vector3;
/// let q_ib = quat::from_wxyz(0.9_f64, 0.1, -0.3, 0.2).unwrap();
/// let (r1, r2) = (Vector3::new(1.0, 0.2, 0.0), Vector3::new(0.0, 1.0, 0.5));
/// let obs = |r: Vector3<f64>, s| Some(VectorObservation { body_b: q_ib.inverse() * r, reference_i: r, sigma_rad: s });
/// let cfg = triad::TriadConfig::new(0.05, 1e-9).unwrap();
/// let out = triad::step(&cfg, &obs(r1, 0.01), &obs(r2, 0.001));
/// assert!(!out.first_is_primary);
/// assert!(adcs_core::math::quat::phi(&out.solution.unwrap().q_ib, &q_ib) < 1e-12);
/// ```
pub fn step<T: Real>(
    cfg: &TriadConfig<T>,
    first: &Option<VectorObservation<T>>,
    second: &Option<VectorObservation<T>>,
) -> TriadOutput<T> {
    let (o1, o2) = match (first, second) {
        (Some(a), Some(b)) => (a, b),
        _ => return TriadOutput::fail(TriadStatus::MissingVector),
    };
    let (u1, u2) = match (o1.to_unit(cfg.min_norm), o2.to_unit(cfg.min_norm)) {
        (Ok(a), Ok(b)) => (a, b),
        _ => return TriadOutput::fail(TriadStatus::InvalidVector),
    };
    let first_is_primary = u1.sigma_rad <= u2.sigma_rad;
    let (p, s) = if first_is_primary { (u1, u2) } else { (u2, u1) };
    match solve(cfg, &p, &s) {
        Some(solution) => TriadOutput {
            solution: Some(solution),
            status: TriadStatus::Ok,
            first_is_primary,
        },
        None => TriadOutput {
            solution: None,
            status: TriadStatus::NearParallel,
            first_is_primary,
        },
    }
}

/// Three orthonormal vectors `(t₁, t₂, t₃)`.
type Triad<T> = (Vector3<T>, Vector3<T>, Vector3<T>);

/// Orthonormal triad `(t₁, t₂, t₃)` of a primary and secondary unit vector and `|v₁ × v₂|²`; `None` if
/// near-parallel.
fn triad_frame<T: Real>(v1: &Vector3<T>, v2: &Vector3<T>, sin_min: T) -> Option<(Triad<T>, T)> {
    let c = cross(v1, v2);
    let s2 = norm_sq(&c);
    let s = s2.sqrt_hw();
    if !s.is_finite() || s < sin_min || s <= T::zero() {
        return None;
    }
    let t2 = Vector3::new(c.x / s, c.y / s, c.z / s);
    Some(((*v1, t2, cross(v1, &t2)), s2))
}

fn solve<T: Real>(
    cfg: &TriadConfig<T>,
    p: &UnitObservation<T>,
    s: &UnitObservation<T>,
) -> Option<AttitudeSolution<T>> {
    let ((b1, b2, b3), sin2) = triad_frame(&p.b, &s.b, cfg.sin_min_separation)?;
    let ((r1, r2, r3), _) = triad_frame(&p.r, &s.r, cfg.sin_min_separation)?;
    let rot = mat_add(
        &mat_add(&outer(&r1, &b1), &outer(&r2, &b2)),
        &outer(&r3, &b3),
    );
    let q_ib = dcm::to_quat(&rot)?;
    let c = dot(&p.b, &s.b);
    let (v1, v2) = (p.sigma_rad * p.sigma_rad, s.sigma_rad * s.sigma_rad);
    let k = T::one() / sin2;
    // P = σ₁² I + k [(σ₂² − σ₁²) b₁b₁ᵀ + σ₁² c (b₁b₂ᵀ + b₂b₁ᵀ)], symmetric: the upper triangle, mirrored.
    let (d, e) = (v2 - v1, v1 * c);
    let (x, y) = (&p.b, &s.b);
    let f = |i1: T, j1: T, i2: T, j2: T| (i1 * j1 * d + (i1 * j2 + i2 * j1) * e) * k;
    let (m12, m13, m23) = (
        f(x.x, x.y, y.x, y.y),
        f(x.x, x.z, y.x, y.z),
        f(x.y, x.z, y.y, y.z),
    );
    let cov = Matrix3::new(
        v1 + f(x.x, x.x, y.x, y.x),
        m12,
        m13,
        m12,
        v1 + f(x.y, x.y, y.y, y.y),
        m23,
        m13,
        m23,
        v1 + f(x.z, x.z, y.z, y.z),
    );
    Some(AttitudeSolution {
        q_ib,
        cov_att_b: cov,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::{from_wxyz, phi};
    use nalgebra::UnitQuaternion;
    use proptest::prelude::*;

    fn obs<T: Real>(
        q: &UnitQuaternion<T>,
        r: Vector3<T>,
        sigma: T,
    ) -> Option<VectorObservation<T>> {
        Some(VectorObservation {
            body_b: q.inverse() * r,
            reference_i: r,
            sigma_rad: sigma,
        })
    }

    #[test]
    fn exact_rotation_recovered_f64_f32() {
        let q = from_wxyz(0.557_f64, 0.663, 0.470, -0.171).unwrap();
        let (r1, r2) = (Vector3::new(0.3, -0.5, 0.8), Vector3::new(-0.9, 0.1, 0.2));
        let cfg = TriadConfig::new(0.01, 1e-9).unwrap();
        let out = step(&cfg, &obs(&q, r1, 0.01), &obs(&q, r2, 0.02));
        assert_eq!(out.status, TriadStatus::Ok);
        assert!(out.first_is_primary);
        // Noise-free vectors: exact to rounding.
        assert!(phi(&out.solution.unwrap().q_ib, &q) < 1e-12);
        let q32 = q.cast::<f32>();
        let cfg32 = TriadConfig::new(0.01_f32, 1e-9).unwrap();
        let out32 = step(
            &cfg32,
            &obs(&q32, r1.cast(), 0.01),
            &obs(&q32, r2.cast(), 0.02),
        );
        // f32 rounding of the cross products and Shepperd: a few ulps of 1.
        assert!(phi(&out32.solution.unwrap().q_ib, &q32) < 1e-5);
    }

    #[test]
    fn covariance_literal_orthogonal_case() {
        // b1 = x, b2 = y (c = 0, s = 1): P = diag(σ2², σ1², σ1²).
        let q = UnitQuaternion::<f64>::identity();
        let cfg = TriadConfig::new(0.01, 1e-9).unwrap();
        let out = step(
            &cfg,
            &obs(&q, Vector3::x(), 0.01),
            &obs(&q, Vector3::y(), 0.03),
        );
        let p = out.solution.unwrap().cov_att_b;
        let want = Matrix3::from_diagonal(&Vector3::new(9e-4, 1e-4, 1e-4));
        assert!((p - want).norm() < 1e-18);
    }

    #[test]
    fn primary_swaps_with_sigma() {
        let q = from_wxyz(0.9_f64, 0.1, 0.2, 0.3).unwrap();
        let cfg = TriadConfig::new(0.01, 1e-9).unwrap();
        let out = step(
            &cfg,
            &obs(&q, Vector3::x(), 0.05),
            &obs(&q, Vector3::new(1.0, 1.0, 0.0), 0.01),
        );
        assert!(!out.first_is_primary);
        // The variance about the primary's perpendicular axis is the primary's σ² (0.01²).
        let p = out.solution.unwrap().cov_att_b;
        let t2 = Vector3::<f64>::z(); // b1 × b2 direction in body is R(q)ᵀ z
        let t2_b = q.inverse() * t2;
        assert!(((t2_b.transpose() * p * t2_b).x - 1e-4).abs() < 1e-12);
    }

    #[test]
    fn degenerate_missing_vector() {
        let cfg = TriadConfig::new(0.01_f64, 1e-9).unwrap();
        let q = UnitQuaternion::identity();
        let out = step(&cfg, &obs(&q, Vector3::x(), 0.01), &None);
        assert_eq!(out.status, TriadStatus::MissingVector);
        assert!(out.solution.is_none());
        assert_eq!(step(&cfg, &None, &None).status, TriadStatus::MissingVector);
    }

    #[test]
    fn degenerate_zero_and_nan_vectors() {
        let cfg = TriadConfig::new(0.01_f32, 1e-9).unwrap();
        let q = UnitQuaternion::identity();
        let zero = Some(VectorObservation {
            body_b: Vector3::zeros(),
            reference_i: Vector3::x(),
            sigma_rad: 0.01,
        });
        assert_eq!(
            step(&cfg, &zero, &obs(&q, Vector3::y(), 0.01)).status,
            TriadStatus::InvalidVector
        );
        let nan = Some(VectorObservation {
            body_b: Vector3::new(f32::NAN, 0.0, 1.0),
            reference_i: Vector3::x(),
            sigma_rad: 0.01,
        });
        assert_eq!(
            step(&cfg, &obs(&q, Vector3::y(), 0.01), &nan).status,
            TriadStatus::InvalidVector
        );
    }

    #[test]
    fn degenerate_near_parallel_and_antiparallel() {
        let cfg = TriadConfig::new(1f64.to_radians(), 1e-9).unwrap();
        let q = from_wxyz(0.9_f64, 0.1, 0.2, 0.3).unwrap();
        let a = Vector3::new(1.0, 0.0, 0.0);
        let near = Vector3::new(1.0, 0.5f64.to_radians().tan(), 0.0);
        assert_eq!(
            step(&cfg, &obs(&q, a, 0.01), &obs(&q, near, 0.01)).status,
            TriadStatus::NearParallel
        );
        assert_eq!(
            step(&cfg, &obs(&q, a, 0.01), &obs(&q, -a, 0.01)).status,
            TriadStatus::NearParallel
        );
        // Body vectors separated but references parallel (inconsistent inputs): still rejected.
        let bad = Some(VectorObservation {
            body_b: Vector3::y(),
            reference_i: a,
            sigma_rad: 0.01,
        });
        assert_eq!(
            step(&cfg, &obs(&q, a, 0.01), &bad).status,
            TriadStatus::NearParallel
        );
        // Just outside the threshold: accepted.
        let ok = Vector3::new(1.0, 1.5f64.to_radians().tan(), 0.0);
        assert_eq!(
            step(&cfg, &obs(&q, a, 0.01), &obs(&q, ok, 0.01)).status,
            TriadStatus::Ok
        );
    }

    #[test]
    fn config_rejects_bad_fields() {
        assert_eq!(
            TriadConfig::new(f64::NAN, 1.0),
            Err(ConfigError::NonFinite("min_separation_rad"))
        );
        assert!(TriadConfig::new(2.0_f64, 1.0).is_err());
        assert!(TriadConfig::new(0.1_f64, 0.0).is_err());
    }

    proptest! {
        #[test]
        fn garbage_bits_give_finite_output_and_status(bits in prop::array::uniform8(any::<u32>())) {
            let f = |i: usize| f32::from_bits(bits[i]);
            let cfg = TriadConfig::new(0.01_f32, 1e-9).unwrap();
            let a = Some(VectorObservation { body_b: Vector3::new(f(0), f(1), f(2)), reference_i: Vector3::new(f(3), f(4), f(5)), sigma_rad: f(6) });
            let b = Some(VectorObservation { body_b: Vector3::new(f(7), f(0), f(3)), reference_i: Vector3::new(f(1), f(6), f(2)), sigma_rad: f(5) });
            let out = step(&cfg, &a, &b);
            match out.solution {
                Some(s) => {
                    prop_assert_eq!(out.status, TriadStatus::Ok);
                    prop_assert!(crate::math::quat::is_valid(&s.q_ib));
                    prop_assert!(s.cov_att_b.iter().all(|x| x.is_finite()));
                }
                None => prop_assert!(out.status != TriadStatus::Ok),
            }
        }
    }
}
