//! QUEST: the optimal quaternion of Wahba's problem for up to `N` vector observations (Shuster & Oh 1981,
//! "Three-axis attitude determination from vector observations", J. Guidance Control 4(1), eqs. (66)–(72)),
//! with Shuster's measurement-model covariance.
//!
//! Weights `a_i = σ_tot²/σ_i²` with `1/σ_tot² = Σ 1/σ_i²` (so `Σ a_i = 1`). The attitude profile matrix is
//! `B = Σ a_i b_i r_iᵀ`; with `S = B + Bᵀ`, `σ = tr B`, `z = Σ a_i b_i × r_i`, `κ = tr adj S`, `Δ = det S`,
//! the largest eigenvalue `λ` of Davenport's `K = [[S − σI, z], [zᵀ, σ]]` is the largest root of
//!
//! `f(λ) = λ⁴ − (a + b)λ² − cλ + (ab + cσ − d)`, `a = σ² − κ`, `b = σ² + zᵀz`, `c = Δ + zᵀSz`, `d = zᵀS²z`,
//!
//! found by Newton's method from `λ₀ = Σ a_i = 1` with a fixed maximum iteration count (configured, ≤ 20;
//! it converges in one or two for consistent data).
//!
//! NOTE: instead of Shuster's Gibbs-vector solution with sequential rotations for the 180° case, the
//! eigenvector is taken as the column of `adj(K − λI)` with the largest diagonal element. For a simple
//! largest eigenvalue `adj(K − λI) = Π_{j≠1}(λ_j − λ) q qᵀ`, so every column is parallel to `q` and the one
//! with the largest `|q_k|` is well conditioned whatever the rotation angle (180° included). It is a fixed
//! cost (the 4×4 adjugate), equivalent to choosing the best of Shuster's four rotated frames.
//!
//! Covariance of the body-frame error `δθ_b` (Shuster's QUEST measurement model):
//! `P = [Σ σ_i⁻² (I − b_i b_iᵀ)]⁻¹`.
//!
//! Degenerate geometry: fewer than two valid vectors, or no pair separated by at least
//! `min_separation_rad` (from parallel and anti-parallel) in both frames, gives no solution and a status.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::estimation::observation::{
    AttitudeSolution, UnitObservation, VectorObservation, inverse_sym3,
};
use crate::math::lin3::{cross, dot, mat_add, mat_scale, mat_vec, norm_sq, outer, transpose};
use crate::math::quat::{normalize, shortest};
use nalgebra::{Matrix3, Matrix4, Quaternion, Vector3, Vector4};

/// Validated QUEST configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuestConfig<T> {
    max_iterations: u8,
    sin_min_separation: T,
    min_norm: T,
}

impl<T: Real> QuestConfig<T> {
    /// `max_iterations ∈ [1, 20]` Newton steps; `min_separation_rad ∈ (0, π/2]`; `min_norm > 0` the shortest
    /// accepted raw vector.
    ///
    /// ```
    /// use adcs_core::estimation::quest::QuestConfig;
    /// assert!(QuestConfig::new(5, 0.05_f32, 1e-9).is_ok());
    /// assert!(QuestConfig::new(0, 0.05_f32, 1e-9).is_err());
    /// ```
    pub fn new(
        max_iterations: u8,
        min_separation_rad: T,
        min_norm: T,
    ) -> Result<Self, ConfigError> {
        if !(1..=20).contains(&max_iterations) {
            return Err(ConfigError::OutOfRange {
                field: "max_iterations",
                allowed: "[1, 20]",
            });
        }
        let a = check::finite(min_separation_rad, "min_separation_rad")?;
        if a <= T::zero() || a > T::frac_pi_2() {
            return Err(ConfigError::OutOfRange {
                field: "min_separation_rad",
                allowed: "(0, pi/2]",
            });
        }
        Ok(Self {
            max_iterations,
            sin_min_separation: a.sin(),
            min_norm: check::positive(min_norm, "min_norm")?,
        })
    }
}

/// What QUEST met.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QuestStatus {
    /// Solution computed, Newton converged.
    Ok,
    /// Solution computed but Newton hit the iteration limit (the eigenvector is still the best available).
    NotConverged,
    /// Fewer than two valid observations.
    TooFewVectors,
    /// No pair of valid observations is separated enough (all near-parallel), or the covariance is singular.
    NearParallel,
    /// The eigen-solution was non-finite (cannot happen for finite, validated inputs; kept for safety).
    Numerical,
}

/// QUEST result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuestOutput<T: Real> {
    /// Attitude and covariance; `None` for `TooFewVectors`, `NearParallel`, `Numerical`.
    pub solution: Option<AttitudeSolution<T>>,
    /// Outcome.
    pub status: QuestStatus,
    /// Observations used.
    pub used: u8,
    /// Observations present but invalid (non-finite, zero, bad sigma).
    pub invalid: u8,
    /// Newton iterations performed.
    pub iterations: u8,
    /// Normalized Wahba loss `1 − λ` (≈ ½ Σ a_i |b_i − A r_i|²): large values flag inconsistent vectors.
    pub loss: T,
}

/// QUEST over up to `N` observations (`None` entries are skipped).
///
/// ```
/// use adcs_core::estimation::{observation::VectorObservation, quest};
/// use adcs_core::math::quat;
/// use nalgebra::Vector3;
/// let q_ib = quat::from_wxyz(0.2_f64, 0.9, -0.3, 0.2).unwrap();
/// let o = |r: Vector3<f64>| Some(VectorObservation { body_b: q_ib.inverse() * r, reference_i: r, sigma_rad: 0.01 });
/// let cfg = quest::QuestConfig::new(5, 0.05, 1e-9).unwrap();
/// let out = quest::step(&cfg, &[o(Vector3::x()), o(Vector3::y()), None]);
/// assert_eq!(out.status, quest::QuestStatus::Ok);
/// assert!(quat::phi(&out.solution.unwrap().q_ib, &q_ib) < 1e-10);
/// ```
pub fn step<T: Real, const N: usize>(
    cfg: &QuestConfig<T>,
    observations: &[Option<VectorObservation<T>>; N],
) -> QuestOutput<T> {
    let mut units: [Option<UnitObservation<T>>; N] = [None; N];
    let (mut used, mut invalid) = (0u8, 0u8);
    let mut sigma_min = T::pi();
    for (slot, obs) in units.iter_mut().zip(observations.iter()) {
        if let Some(o) = obs {
            match o.to_unit(cfg.min_norm) {
                Ok(u) => {
                    sigma_min = sigma_min.min(u.sigma_rad);
                    *slot = Some(u);
                    used = used.saturating_add(1);
                }
                Err(_) => invalid = invalid.saturating_add(1),
            }
        }
    }
    let fail = |status| QuestOutput {
        solution: None,
        status,
        used,
        invalid,
        iterations: 0,
        loss: T::zero(),
    };
    if used < 2 {
        return fail(QuestStatus::TooFewVectors);
    }
    if !has_separated_pair(&units, cfg.sin_min_separation) {
        return fail(QuestStatus::NearParallel);
    }

    // Relative inverse variances (σ_min/σ_i)² ∈ (0, 1]: no overflow for any accepted sigma.
    let mut sum_w = T::zero();
    let mut b_mat = Matrix3::zeros();
    let mut fisher = Matrix3::zeros();
    for u in units.iter().flatten() {
        let rel = sigma_min / u.sigma_rad;
        let w = rel * rel;
        sum_w += w;
        b_mat = mat_add(&b_mat, &mat_scale(&outer(&u.b, &u.r), w));
        fisher = mat_add(&fisher, &mat_scale(&one_minus_outer(&u.b), w));
    }
    let b_mat = mat_div(&b_mat, sum_w);
    let Some(fisher_inv) = inverse_sym3(&fisher, T::lit(1e-9)) else {
        return fail(QuestStatus::NearParallel);
    };
    let cov = mat_scale(&fisher_inv, sigma_min * sigma_min);

    let s = mat_add(&b_mat, &transpose(&b_mat));
    let sigma = b_mat.m11 + b_mat.m22 + b_mat.m33;
    let z = Vector3::new(
        b_mat.m23 - b_mat.m32,
        b_mat.m31 - b_mat.m13,
        b_mat.m12 - b_mat.m21,
    );
    let kappa = s.m22 * s.m33 - s.m23 * s.m32 + s.m11 * s.m33 - s.m13 * s.m31 + s.m11 * s.m22
        - s.m12 * s.m21;
    let delta = s.determinant();
    let sz = mat_vec(&s, &z);
    let a = sigma * sigma - kappa;
    let b = sigma * sigma + norm_sq(&z);
    let c = delta + dot(&z, &sz);
    let d = norm_sq(&sz);
    let (lambda, iterations, converged) = newton(a, b, c, d, sigma, cfg.max_iterations);

    let k = Matrix4::new(
        s.m11 - sigma - lambda,
        s.m12,
        s.m13,
        z.x,
        s.m21,
        s.m22 - sigma - lambda,
        s.m23,
        z.y,
        s.m31,
        s.m32,
        s.m33 - sigma - lambda,
        z.z,
        z.x,
        z.y,
        z.z,
        sigma - lambda,
    );
    let v = best_adjugate_column(&k);
    // Shuster's (vector, scalar) quaternion of A = R(q_ib)ᵀ is the Hamilton q_ib = (scalar, vector).
    let Some(q_ib) = normalize(Quaternion::new(v.w, v.x, v.y, v.z)) else {
        return fail(QuestStatus::Numerical);
    };
    QuestOutput {
        solution: Some(AttitudeSolution {
            q_ib: shortest(&q_ib),
            cov_att_b: cov,
        }),
        status: if converged {
            QuestStatus::Ok
        } else {
            QuestStatus::NotConverged
        },
        used,
        invalid,
        iterations,
        loss: (T::one() - lambda).max(T::zero()),
    }
}

/// True when some pair is separated by at least the threshold in both frames.
fn has_separated_pair<T: Real, const N: usize>(
    units: &[Option<UnitObservation<T>>; N],
    sin_min: T,
) -> bool {
    let s2 = sin_min * sin_min;
    for (i, ui) in units.iter().enumerate() {
        let Some(ui) = ui else { continue };
        for uj in units.iter().skip(i + 1).flatten() {
            if norm_sq(&cross(&ui.b, &uj.b)) >= s2 && norm_sq(&cross(&ui.r, &uj.r)) >= s2 {
                return true;
            }
        }
    }
    false
}

/// `I − b bᵀ` (symmetric: the upper triangle, mirrored).
#[inline(always)]
fn one_minus_outer<T: Real>(b: &Vector3<T>) -> Matrix3<T> {
    let one = T::one();
    let (xy, xz, yz) = (-(b.x * b.y), -(b.x * b.z), -(b.y * b.z));
    Matrix3::new(
        one - b.x * b.x,
        xy,
        xz,
        xy,
        one - b.y * b.y,
        yz,
        xz,
        yz,
        one - b.z * b.z,
    )
}

/// Element-wise `M / d`.
#[inline(always)]
fn mat_div<T: Real>(m: &Matrix3<T>, d: T) -> Matrix3<T> {
    Matrix3::new(
        m.m11 / d,
        m.m12 / d,
        m.m13 / d,
        m.m21 / d,
        m.m22 / d,
        m.m23 / d,
        m.m31 / d,
        m.m32 / d,
        m.m33 / d,
    )
}

/// Newton's method on the characteristic polynomial from λ = 1; returns (λ, iterations, converged).
fn newton<T: Real>(a: T, b: T, c: T, d: T, sigma: T, max_iter: u8) -> (T, u8, bool) {
    // f(λ) = (λ² − a)(λ² − b) − cλ + (cσ − d).
    let constant = c * sigma - d;
    let tol = T::default_epsilon() * T::lit(8.0);
    let mut lambda = T::one();
    let mut iterations = 0u8;
    for _ in 0..max_iter {
        let l2 = lambda * lambda;
        let f = (l2 - a) * (l2 - b) - c * lambda + constant;
        let fp = T::lit(2.0) * lambda * (T::lit(2.0) * l2 - a - b) - c;
        iterations += 1;
        if !fp.is_finite() || fp.abs() <= T::default_epsilon() {
            return (lambda, iterations, false);
        }
        let next = lambda - f / fp;
        if !next.is_finite() {
            return (lambda, iterations, false);
        }
        let step = (next - lambda).abs();
        lambda = next;
        if step <= tol {
            return (lambda, iterations, true);
        }
    }
    (lambda, iterations, false)
}

/// The column of `adj(m)` (m symmetric 4×4) with the largest diagonal magnitude.
fn best_adjugate_column<T: Real>(m: &Matrix4<T>) -> Vector4<T> {
    let (a00, a01, a02, a03) = (m.m11, m.m12, m.m13, m.m14);
    let (a10, a11, a12, a13) = (m.m21, m.m22, m.m23, m.m24);
    let (a20, a21, a22, a23) = (m.m31, m.m32, m.m33, m.m34);
    let (a30, a31, a32, a33) = (m.m41, m.m42, m.m43, m.m44);
    // 2×2 minors of the top two and bottom two rows (Laplace expansion).
    let s0 = a00 * a11 - a10 * a01;
    let s1 = a00 * a12 - a10 * a02;
    let s2 = a00 * a13 - a10 * a03;
    let s3 = a01 * a12 - a11 * a02;
    let s4 = a01 * a13 - a11 * a03;
    let s5 = a02 * a13 - a12 * a03;
    let c5 = a22 * a33 - a32 * a23;
    let c4 = a21 * a33 - a31 * a23;
    let c3 = a21 * a32 - a31 * a22;
    let c2 = a20 * a33 - a30 * a23;
    let c1 = a20 * a32 - a30 * a22;
    let c0 = a20 * a31 - a30 * a21;
    let col0 = Vector4::new(
        a11 * c5 - a12 * c4 + a13 * c3,
        -a10 * c5 + a12 * c2 - a13 * c1,
        a10 * c4 - a11 * c2 + a13 * c0,
        -a10 * c3 + a11 * c1 - a12 * c0,
    );
    let col1 = Vector4::new(
        -a01 * c5 + a02 * c4 - a03 * c3,
        a00 * c5 - a02 * c2 + a03 * c1,
        -a00 * c4 + a01 * c2 - a03 * c0,
        a00 * c3 - a01 * c1 + a02 * c0,
    );
    let col2 = Vector4::new(
        a31 * s5 - a32 * s4 + a33 * s3,
        -a30 * s5 + a32 * s2 - a33 * s1,
        a30 * s4 - a31 * s2 + a33 * s0,
        -a30 * s3 + a31 * s1 - a32 * s0,
    );
    let col3 = Vector4::new(
        -a21 * s5 + a22 * s4 - a23 * s3,
        a20 * s5 - a22 * s2 + a23 * s1,
        -a20 * s4 + a21 * s2 - a23 * s0,
        a20 * s3 - a21 * s1 + a22 * s0,
    );
    let mut best = col0;
    let mut best_d = col0.x.abs();
    for (col, d) in [(col1, col1.y), (col2, col2.z), (col3, col3.w)] {
        if d.abs() > best_d {
            best = col;
            best_d = d.abs();
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::{elementary_x, from_wxyz, phi};
    use nalgebra::UnitQuaternion;
    use proptest::prelude::*;

    fn obs<T: Real>(q: &UnitQuaternion<T>, r: Vector3<T>, s: T) -> Option<VectorObservation<T>> {
        Some(VectorObservation {
            body_b: q.inverse() * r,
            reference_i: r,
            sigma_rad: s,
        })
    }

    #[test]
    fn adjugate_matches_inverse_times_det() {
        let m = Matrix4::new(
            2.0_f64, 0.3, -0.1, 0.4, 0.3, 1.5, 0.2, -0.3, -0.1, 0.2, 3.0, 0.5, 0.4, -0.3, 0.5, 1.0,
        );
        let adj = m.try_inverse().unwrap() * m.determinant();
        let col = best_adjugate_column(&m);
        // Symmetric m: adj symmetric; the largest diagonal here is entry (2,2).
        let k = (0..4)
            .max_by(|&i, &j| adj[(i, i)].abs().total_cmp(&adj[(j, j)].abs()))
            .unwrap();
        assert!((col - adj.column(k)).norm() < 1e-12);
    }

    #[test]
    fn exact_rotation_recovered_f64_f32() {
        let q = from_wxyz(0.557_f64, 0.663, 0.470, -0.171).unwrap();
        let rs = [
            Vector3::new(0.3, -0.5, 0.8),
            Vector3::new(-0.9, 0.1, 0.2),
            Vector3::new(0.1, 0.9, 0.1),
        ];
        let cfg = QuestConfig::new(5, 0.01, 1e-9).unwrap();
        let out = step(
            &cfg,
            &[
                obs(&q, rs[0], 0.01),
                obs(&q, rs[1], 0.02),
                obs(&q, rs[2], 0.05),
            ],
        );
        assert_eq!(out.status, QuestStatus::Ok);
        assert_eq!(out.used, 3);
        // Noise-free: exact to rounding, zero loss.
        assert!(phi(&out.solution.unwrap().q_ib, &q) < 1e-12);
        assert!(out.loss < 1e-14);
        let q32 = q.cast::<f32>();
        let cfg32 = QuestConfig::new(5, 0.01_f32, 1e-9).unwrap();
        let out32 = step(
            &cfg32,
            &[
                obs(&q32, rs[0].cast(), 0.01),
                obs(&q32, rs[1].cast(), 0.02),
                obs(&q32, rs[2].cast(), 0.05),
            ],
        );
        // f32: K − λI loses ~1e-7 relative; the eigenvector is good to a few 1e-6 rad.
        assert!(phi(&out32.solution.unwrap().q_ib, &q32) < 2e-5);
    }

    #[test]
    fn rotation_of_180_degrees() {
        // The Gibbs-vector form is singular here; the adjugate column is not.
        for q in [
            elementary_x(core::f64::consts::PI),
            from_wxyz(0.0, 0.6, 0.0, 0.8).unwrap(),
            from_wxyz(1e-9, 0.0, 1.0, 0.0).unwrap(),
        ] {
            let cfg = QuestConfig::new(5, 0.01, 1e-9).unwrap();
            let out = step(
                &cfg,
                &[
                    obs(&q, Vector3::new(1.0, 0.2, 0.0), 0.01),
                    obs(&q, Vector3::new(0.0, 1.0, 0.3), 0.01),
                ],
            );
            assert!(phi(&out.solution.unwrap().q_ib, &q) < 1e-10);
        }
    }

    #[test]
    fn covariance_literal_two_orthogonal_vectors() {
        // b = x (σ=0.01), y (σ=0.02): F = diag(1/σ2², 1/σ1², 1/σ1² + 1/σ2²).
        let q = UnitQuaternion::<f64>::identity();
        let cfg = QuestConfig::new(5, 0.01, 1e-9).unwrap();
        let out = step(
            &cfg,
            &[obs(&q, Vector3::x(), 0.01), obs(&q, Vector3::y(), 0.02)],
        );
        let p = out.solution.unwrap().cov_att_b;
        let want = Vector3::new(4e-4, 1e-4, 1.0 / (1e4 + 2500.0));
        assert!((p.diagonal() - want).norm() < 1e-15);
        assert!(p.m12.abs() < 1e-18);
    }

    #[test]
    fn weights_follow_sigmas() {
        // Inconsistent pair: the estimate follows the accurate vector.
        let bad_b = elementary_x(0.02) * Vector3::y();
        let cfg = QuestConfig::new(10, 0.01, 1e-9).unwrap();
        let mk = |b: Vector3<f64>, r: Vector3<f64>, s| {
            Some(VectorObservation {
                body_b: b,
                reference_i: r,
                sigma_rad: s,
            })
        };
        let out = step(
            &cfg,
            &[
                mk(Vector3::z(), Vector3::z(), 0.001),
                mk(bad_b, Vector3::y(), 0.1),
            ],
        );
        let sol = out.solution.unwrap();
        // z observation exact: its direction is reproduced to (σ_z/σ_y)² × 0.02 rad.
        assert!((sol.q_ib.inverse() * Vector3::z() - Vector3::z()).norm() < 1e-5);
        assert!(out.loss > 0.0);
    }

    #[test]
    fn degenerate_too_few_vectors() {
        let cfg = QuestConfig::new(5, 0.01_f32, 1e-9).unwrap();
        let q = UnitQuaternion::identity();
        let out = step(&cfg, &[obs(&q, Vector3::x(), 0.01), None, None, None]);
        assert_eq!(out.status, QuestStatus::TooFewVectors);
        assert!(out.solution.is_none());
        let bad = Some(VectorObservation {
            body_b: Vector3::new(f32::INFINITY, 0.0, 0.0),
            reference_i: Vector3::y(),
            sigma_rad: 0.1,
        });
        let out = step(&cfg, &[obs(&q, Vector3::x(), 0.01), bad]);
        assert_eq!(out.status, QuestStatus::TooFewVectors);
        assert_eq!(out.invalid, 1);
    }

    #[test]
    fn degenerate_all_parallel() {
        let cfg = QuestConfig::new(5, 1f64.to_radians(), 1e-9).unwrap();
        let q = from_wxyz(0.9_f64, 0.1, 0.2, 0.3).unwrap();
        let a = Vector3::new(1.0, 0.0, 0.0);
        let out = step(
            &cfg,
            &[
                obs(&q, a, 0.01),
                obs(&q, -a, 0.01),
                obs(&q, Vector3::new(1.0, 0.001, 0.0), 0.01),
            ],
        );
        assert_eq!(out.status, QuestStatus::NearParallel);
        // One separated vector among parallel ones is enough.
        let out = step(
            &cfg,
            &[
                obs(&q, a, 0.01),
                obs(&q, -a, 0.01),
                obs(&q, Vector3::y(), 0.01),
            ],
        );
        assert_eq!(out.status, QuestStatus::Ok);
    }

    #[test]
    fn config_rejects_bad_fields() {
        assert!(QuestConfig::new(21, 0.1_f64, 1e-9).is_err());
        assert_eq!(
            QuestConfig::new(5, f64::NAN, 1e-9),
            Err(ConfigError::NonFinite("min_separation_rad"))
        );
        assert!(QuestConfig::new(5, 0.1_f64, -1.0).is_err());
    }

    proptest! {
        #[test]
        fn garbage_bits_give_finite_output_and_status(bits in prop::array::uniform16(any::<u32>())) {
            let f = |i: usize| f32::from_bits(bits[i]);
            let cfg = QuestConfig::new(5, 0.01_f32, 1e-9).unwrap();
            let mk = |o: usize| Some(VectorObservation {
                body_b: Vector3::new(f(o), f(o + 1), f(o + 2)),
                reference_i: Vector3::new(f(o + 3), f(o + 4), f(o + 5)),
                sigma_rad: f(o + 6),
            });
            let out = step(&cfg, &[mk(0), mk(5), mk(9)]);
            prop_assert!(out.loss.is_finite());
            match out.solution {
                Some(s) => {
                    prop_assert!(matches!(out.status, QuestStatus::Ok | QuestStatus::NotConverged));
                    prop_assert!(crate::math::quat::is_valid(&s.q_ib));
                    prop_assert!(s.cov_att_b.iter().all(|x| x.is_finite()));
                }
                None => prop_assert!(!matches!(out.status, QuestStatus::Ok | QuestStatus::NotConverged)),
            }
        }

        #[test]
        fn random_attitude_recovered(w in prop::array::uniform4(-1.0..1.0f64)) {
            if let Some(q) = from_wxyz(w[0], w[1], w[2], w[3]) {
                let cfg = QuestConfig::new(5, 0.01, 1e-9).unwrap();
                let out = step(&cfg, &[obs(&q, Vector3::new(0.2, 0.3, 0.9), 0.01), obs(&q, Vector3::new(0.7, -0.7, 0.1), 0.03)]);
                // Noise-free at any angle (including near 180°): rounding only.
                prop_assert!(phi(&out.solution.unwrap().q_ib, &q) < 1e-9);
            }
        }
    }
}
