//! Bounded Levenberg–Marquardt least squares with a central-difference Jacobian, and the covariance of
//! the estimate: the Gauss–Newton refinement of seed A's identification (DIGEST A.13, Fig. 13: "a DE
//! algorithm and a Gauss–Newton algorithm").
//!
//! Minimises `½ Σ r_k(x)²` for residuals `r(x) ∈ ℝ^m` already weighted by their standard deviations.
//! Each iteration solves `(JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr` (Marquardt's scaling, so the step does not
//! depend on the parameters' units), clamps `x + δ` into the box, and accepts it when the cost falls
//! (then `λ /= 3`), else `λ *= 4` and retries. It stops when the relative cost decrease of an accepted
//! step is below `ftol`, when every component of the step is below `xtol` of its FD step scale, or
//! after `max_iterations`.
//!
//! Covariance: `s² (JᵀJ)⁻¹` at the solution with `s² = Σ r² / (m − n)`, the classical linearised
//! estimate (equal to `(JᵀJ)⁻¹` when the weights are the true standard deviations and the model fits).

use nalgebra::{DMatrix, DVector};

/// Settings of [`levenberg_marquardt`].
#[derive(Debug, Clone, PartialEq)]
pub struct LmConfig {
    /// Iteration limit.
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by less than this fraction.
    pub ftol: f64,
    /// Stop when every `|δ_i| < xtol · fd_step_i`.
    pub xtol: f64,
    /// Initial damping λ.
    pub lambda0: f64,
}

impl Default for LmConfig {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            ftol: 1e-10,
            xtol: 1e-3,
            lambda0: 1e-3,
        }
    }
}

/// Result of [`levenberg_marquardt`].
#[derive(Debug, Clone, PartialEq)]
pub struct LmResult {
    /// Estimate.
    pub x: Vec<f64>,
    /// `½ Σ r²` at the estimate.
    pub cost: f64,
    /// Number of residuals `m`.
    pub m: usize,
    /// Residual variance factor `s² = Σ r² / (m − n)`.
    pub sigma2: f64,
    /// Covariance `s² (JᵀJ)⁻¹` (row-major `n × n`; NaN where `JᵀJ` is singular).
    pub covariance: DMatrix<f64>,
    /// Iterations run.
    pub iterations: usize,
    /// Residual evaluations, Jacobians included.
    pub evaluations: usize,
}

/// Invalid arguments or a failed evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LmError {
    /// Lengths of `x0`, bounds and steps differ, or no parameter.
    #[error(
        "least squares: x0 has {x0} entries, bounds {bounds}, fd steps {steps}: all must agree and be > 0"
    )]
    Shape {
        /// Length of `x0`.
        x0: usize,
        /// Number of bounds.
        bounds: usize,
        /// Number of FD steps.
        steps: usize,
    },
    /// A bound or step is not finite, lower > upper, or a step is not positive.
    #[error(
        "least squares: parameter {index}: bounds ({lower}, {upper}) must be finite with lower <= upper, fd step {step} finite and > 0"
    )]
    Bound {
        /// Parameter index.
        index: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
        /// FD step.
        step: f64,
    },
    /// The residuals at the start are not finite.
    #[error("least squares: the residuals at the starting point are not finite")]
    NonFiniteStart,
    /// Fewer residuals than parameters.
    #[error("least squares: {m} residuals for {n} parameters (need m > n)")]
    TooFewResiduals {
        /// Residuals.
        m: usize,
        /// Parameters.
        n: usize,
    },
}

/// Minimises `½ Σ r(x)²` over the box `bounds` from `x0`. `residuals(x, out)` fills `out` (cleared by
/// the caller's closure) and returns `false` when it cannot evaluate `x` (the step is then refused);
/// `fd_step[i]` is the central-difference step of parameter `i` (also its scale for `xtol`).
///
/// ```
/// use adcs_sim::analysis::least_squares::{levenberg_marquardt, LmConfig};
/// // y = a exp(b t) through exact data a = 2, b = -0.5.
/// let t: Vec<f64> = (0..20).map(|k| k as f64 * 0.25).collect();
/// let y: Vec<f64> = t.iter().map(|t| 2.0 * (-0.5 * t).exp()).collect();
/// let f = |x: &[f64], out: &mut Vec<f64>| {
///     out.clear();
///     out.extend(t.iter().zip(&y).map(|(t, y)| x[0] * (x[1] * t).exp() - y));
///     true
/// };
/// let r = levenberg_marquardt(f, &[1.0, 0.0], &[(0.0, 10.0), (-5.0, 5.0)], &[1e-6, 1e-6], &LmConfig::default()).unwrap();
/// assert!((r.x[0] - 2.0).abs() < 1e-8 && (r.x[1] + 0.5).abs() < 1e-8);
/// ```
pub fn levenberg_marquardt<F>(
    mut residuals: F,
    x0: &[f64],
    bounds: &[(f64, f64)],
    fd_step: &[f64],
    cfg: &LmConfig,
) -> Result<LmResult, LmError>
where
    F: FnMut(&[f64], &mut Vec<f64>) -> bool,
{
    let n = x0.len();
    if n == 0 || bounds.len() != n || fd_step.len() != n {
        return Err(LmError::Shape {
            x0: n,
            bounds: bounds.len(),
            steps: fd_step.len(),
        });
    }
    for (index, (&(lower, upper), &step)) in bounds.iter().zip(fd_step).enumerate() {
        if !(lower.is_finite()
            && upper.is_finite()
            && lower <= upper
            && step.is_finite()
            && step > 0.0)
        {
            return Err(LmError::Bound {
                index,
                lower,
                upper,
                step,
            });
        }
    }
    let clamp = |x: &mut [f64]| {
        for (v, &(lo, hi)) in x.iter_mut().zip(bounds) {
            *v = v.clamp(lo, hi);
        }
    };
    let evaluations = std::cell::Cell::new(0usize);
    let mut eval = |x: &[f64], out: &mut Vec<f64>| -> Option<f64> {
        evaluations.set(evaluations.get() + 1);
        out.clear();
        if !residuals(x, out) || out.iter().any(|r| !r.is_finite()) {
            return None;
        }
        Some(0.5 * out.iter().map(|r| r * r).sum::<f64>())
    };
    let mut x = x0.to_vec();
    clamp(&mut x);
    let mut r = Vec::new();
    let mut cost = eval(&x, &mut r).ok_or(LmError::NonFiniteStart)?;
    let m = r.len();
    if m <= n {
        return Err(LmError::TooFewResiduals { m, n });
    }
    let mut trial = Vec::with_capacity(m);
    let mut lambda = cfg.lambda0;
    let mut iterations = 0;
    let (mut jac, mut g) = jacobian(&mut eval, &x, &r, bounds, fd_step);
    while iterations < cfg.max_iterations {
        iterations += 1;
        let jtj = jac.tr_mul(&jac);
        let mut accepted = None;
        for _ in 0..12 {
            let mut a = jtj.clone();
            for i in 0..n {
                a[(i, i)] += lambda * jtj[(i, i)].max(1e-30);
            }
            let Some(delta) = a.cholesky().map(|c| c.solve(&(-&g))) else {
                lambda *= 4.0;
                continue;
            };
            let mut xn: Vec<f64> = x.iter().zip(delta.iter()).map(|(a, d)| a + d).collect();
            clamp(&mut xn);
            match eval(&xn, &mut trial) {
                Some(c) if c < cost && trial.len() == m => {
                    accepted = Some((xn, c));
                    lambda = (lambda / 3.0).max(1e-12);
                    break;
                }
                _ => lambda *= 4.0,
            }
        }
        let Some((xn, cn)) = accepted else { break };
        let small_step = xn
            .iter()
            .zip(&x)
            .zip(fd_step)
            .all(|((a, b), h)| (a - b).abs() < cfg.xtol * h);
        let small_gain = (cost - cn) < cfg.ftol * cost;
        x = xn;
        cost = cn;
        std::mem::swap(&mut r, &mut trial);
        (jac, g) = jacobian(&mut eval, &x, &r, bounds, fd_step);
        if small_step || small_gain {
            break;
        }
    }
    let sigma2 = 2.0 * cost / (m - n) as f64;
    let jtj = jac.tr_mul(&jac);
    let covariance = jtj
        .try_inverse()
        .map_or_else(|| DMatrix::from_element(n, n, f64::NAN), |inv| inv * sigma2);
    Ok(LmResult {
        x,
        cost,
        m,
        sigma2,
        covariance,
        iterations,
        evaluations: evaluations.get(),
    })
}

/// Central-difference Jacobian of the residuals at `x` (`r0` the residuals there) and the gradient
/// `Jᵀ r0`; a side outside the box or failing to evaluate falls back to the one-sided difference.
fn jacobian<E>(
    eval: &mut E,
    x: &[f64],
    r0: &[f64],
    bounds: &[(f64, f64)],
    fd_step: &[f64],
) -> (DMatrix<f64>, DVector<f64>)
where
    E: FnMut(&[f64], &mut Vec<f64>) -> Option<f64>,
{
    let (m, n) = (r0.len(), x.len());
    let mut jac = DMatrix::<f64>::zeros(m, n);
    let (mut rp, mut rm) = (Vec::with_capacity(m), Vec::with_capacity(m));
    for i in 0..n {
        let mut xp = x.to_vec();
        let mut xm = x.to_vec();
        xp[i] = (x[i] + fd_step[i]).min(bounds[i].1);
        xm[i] = (x[i] - fd_step[i]).max(bounds[i].0);
        let okp = xp[i] > x[i] && eval(&xp, &mut rp).is_some_and(|_| rp.len() == m);
        let okm = xm[i] < x[i] && eval(&xm, &mut rm).is_some_and(|_| rm.len() == m);
        let (hi, lo, dx): (&[f64], &[f64], f64) = match (okp, okm) {
            (true, true) => (&rp, &rm, xp[i] - xm[i]),
            (true, false) => (&rp, r0, xp[i] - x[i]),
            (false, true) => (r0, &rm, x[i] - xm[i]),
            (false, false) => continue,
        };
        for (k, (a, b)) in hi.iter().zip(lo).enumerate() {
            jac[(k, i)] = (a - b) / dx;
        }
    }
    let g = jac.tr_mul(&DVector::from_column_slice(r0));
    (jac, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Straight line through noisy data: the estimate and its covariance against the closed-form
    /// ordinary least squares (exact for a linear model, so 1e-9 relative).
    #[test]
    fn linear_fit_matches_ordinary_least_squares() {
        let t: Vec<f64> = (0..50).map(f64::from).collect();
        // Deterministic "noise" of zero mean.
        let y: Vec<f64> = t
            .iter()
            .map(|t| 1.5 + 0.25 * t + 0.1 * (1.7 * t).sin())
            .collect();
        let f = |x: &[f64], out: &mut Vec<f64>| {
            out.extend(t.iter().zip(&y).map(|(t, y)| x[0] + x[1] * t - y));
            true
        };
        let r = levenberg_marquardt(
            f,
            &[0.0, 0.0],
            &[(-10.0, 10.0), (-10.0, 10.0)],
            &[1e-4, 1e-4],
            &LmConfig::default(),
        )
        .unwrap();
        let n = t.len() as f64;
        let (st, sy) = (t.iter().sum::<f64>(), y.iter().sum::<f64>());
        let stt = t.iter().map(|t| t * t).sum::<f64>();
        let sty = t.iter().zip(&y).map(|(t, y)| t * y).sum::<f64>();
        let det = n * stt - st * st;
        let b = (n * sty - st * sy) / det;
        let a = (sy - b * st) / n;
        assert!(
            (r.x[0] - a).abs() < 1e-9 && (r.x[1] - b).abs() < 1e-9,
            "{:?}",
            r.x
        );
        let s2 = t
            .iter()
            .zip(&y)
            .map(|(t, y)| (a + b * t - y).powi(2))
            .sum::<f64>()
            / (n - 2.0);
        // Var(b) = s² n / det, Var(a) = s² Σt² / det.
        assert!((r.covariance[(1, 1)] / (s2 * n / det) - 1.0).abs() < 1e-6);
        assert!((r.covariance[(0, 0)] / (s2 * stt / det) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_box_holds_the_estimate() {
        // Minimum at x = 3, box [0, 1]: the estimate sits on the bound.
        let f = |x: &[f64], out: &mut Vec<f64>| {
            out.extend([x[0] - 3.0, 0.0, 0.0]);
            true
        };
        let r =
            levenberg_marquardt(f, &[0.5], &[(0.0, 1.0)], &[1e-6], &LmConfig::default()).unwrap();
        assert_eq!(r.x, vec![1.0]);
    }

    #[test]
    fn bad_arguments_are_named() {
        let f = |_: &[f64], out: &mut Vec<f64>| {
            out.extend([0.0; 4]);
            true
        };
        let e = levenberg_marquardt(f, &[0.0], &[(f64::NAN, 1.0)], &[1e-6], &LmConfig::default())
            .unwrap_err();
        assert!(e.to_string().contains("parameter 0"), "{e}");
        let e = levenberg_marquardt(f, &[0.0, 1.0], &[(0.0, 1.0)], &[1e-6], &LmConfig::default())
            .unwrap_err();
        assert!(matches!(e, LmError::Shape { .. }), "{e}");
        let g = |_: &[f64], out: &mut Vec<f64>| {
            out.push(f64::NAN);
            out.push(0.0);
            true
        };
        let e = levenberg_marquardt(g, &[0.0], &[(0.0, 1.0)], &[1e-6], &LmConfig::default())
            .unwrap_err();
        assert_eq!(e, LmError::NonFiniteStart);
    }
}
