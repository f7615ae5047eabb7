//! Linear stability of a relative equilibrium of [`RelativeModel`] (DIGEST A.5: "stable relative
//! equilibria coincide with the nominal orientation"): the 6×6 linearisation of the relative motion in
//! the orbital frame, its eigenvalues, and a classification.
//!
//! State `x = (δθ, ω_r)`: the attitude `q_ob ⊗ exp(δθ/2)` (a small rotation in body axes) and the relative
//! rate. At an equilibrium `δθ̇ = ω_r` to first order, so
//! `A = [[0, I], [∂ω̇_r/∂δθ, ∂ω̇_r/∂ω_r]]`, the lower blocks by central differences of
//! [`RelativeModel::relative_accel_b`] (steps `1e-5` rad and `1e-5 ω_orb`; the model is smooth once the
//! area signs are fixed, so the truncation error is `O(1e-10)` relative).
//!
//! Classification rule, with `s = max(max |λ|, ω_orb)` and `ε = 1e-6 s`:
//! * **unstable**: some eigenvalue has `Re λ > ε`;
//! * **stable** (asymptotically): every `Re λ < −ε`;
//! * **marginal**: otherwise, i.e. all eigenvalues on the imaginary axis within `ε` (linearly stable,
//!   Lyapunov stability not decided by the linearisation).
//!
//! Pure gravity gradient is a Hamiltonian system: its eigenvalues come in quadruples `±λ, ±λ̄`, so an
//! equilibrium is either unstable or marginal, and the marginal ones are the classical Lagrange
//! (`J_normal > J_velocity > J_radial`) and DeBra–Delp regions (tested on a grid of inertia ratios in
//! `tests/tests/seed_a_stability.rs`). The box aerodynamic torque is positional but not, in general, the
//! gradient of a potential (the area ratio depends on the attitude), and nothing here dissipates, so the
//! same three classes apply; "stable" cannot occur without damping.
//!
//! At a kink of the area ratio (a body component of `v̂` within `1e-7` of zero: Table 4's equilibria) the
//! model is only piecewise smooth. Every sign pattern of the vanishing components gives a one-sided
//! linearisation; the equilibrium is reported marginal (or stable) only if every one-sided linearisation
//! is, unstable if any is, and the eigenvalues reported are those of the worst pattern.

use super::equilibria_model::{AreaSigns, RelativeModel};
use nalgebra::{Complex, Matrix6, UnitQuaternion, Vector3};

/// Verdict of the linearisation (see the module doc for the rule).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stability {
    /// Every eigenvalue in the open left half-plane.
    Stable,
    /// No eigenvalue in the right half-plane, some on the imaginary axis (within the tolerance).
    Marginal,
    /// Some eigenvalue in the right half-plane.
    Unstable,
}

impl Stability {
    /// Lower-case name (`"stable"`, `"marginal"`, `"unstable"`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Stable => "stable",
            Self::Marginal => "marginal",
            Self::Unstable => "unstable",
        }
    }

    /// Not unstable: stable or marginal (linearly stable).
    pub fn linearly_stable(&self) -> bool {
        !matches!(self, Self::Unstable)
    }
}

/// Stability of one equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityReport {
    /// The verdict.
    pub stability: Stability,
    /// Eigenvalues (rad/s) of the worst linearisation, by decreasing real part, then imaginary part.
    pub eigenvalues_rad_s: [Complex<f64>; 6],
    /// The worst linearisation `A` (units 1/s and 1/s² blocks; state `(δθ rad, ω_r rad/s)`).
    pub matrix: Matrix6<f64>,
    /// Number of one-sided linearisations formed (1 away from a kink of the area ratio, 2 or 4 on one).
    pub sides: usize,
}

/// Relative step of the finite differences.
const STEP: f64 = 1e-5;
/// A body component of `v̂` below this is on a kink of the area ratio.
const KINK: f64 = 1e-7;
/// Relative tolerance of "on the imaginary axis".
const IMAG_TOL: f64 = 1e-6;

fn perturbed(q: &UnitQuaternion<f64>, d: &Vector3<f64>) -> UnitQuaternion<f64> {
    q * UnitQuaternion::from_scaled_axis(*d)
}

/// The linearisation `A` at `q_ob` (an equilibrium) with the area signs `signs`.
///
/// ```
/// use adcs_sim::analysis::equilibria_model::RelativeModel;
/// use adcs_sim::analysis::equilibria_stability::linearise;
/// use adcs_sim::torques::aero_box::BoxAero;
/// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
/// let aero = BoxAero::new(0.3, 0.1, 0.1, 2.2, Vector3::zeros()).unwrap();
/// let j = Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.01)); // Lagrange: J_y > J_x > J_z
/// let m = RelativeModel::earth(j, Vector3::zeros(), aero, 0.0, 500e3).unwrap();
/// let a = linearise(&m, &UnitQuaternion::identity(), None);
/// // Pitch libration: ω̇_y = −3 ω² (J_x − J_z)/J_y · θ_y.
/// let w2 = m.w_orb_rad_s().powi(2);
/// assert!((a[(4, 1)] + 3.0 * w2 * (0.02 - 0.01) / 0.03).abs() < 1e-9 * w2);
/// ```
pub fn linearise(
    model: &RelativeModel,
    q_ob: &UnitQuaternion<f64>,
    signs: AreaSigns,
) -> Matrix6<f64> {
    let mut a = Matrix6::zeros();
    for k in 0..3 {
        a[(k, k + 3)] = 1.0;
    }
    let zero = Vector3::zeros();
    let hw = STEP * model.w_orb_rad_s();
    for k in 0..3 {
        let mut d = Vector3::zeros();
        d[k] = STEP;
        let fp = model.relative_accel_b(&perturbed(q_ob, &d), &zero, signs);
        let fm = model.relative_accel_b(&perturbed(q_ob, &(-d)), &zero, signs);
        let col = (fp - fm) / (2.0 * STEP);
        let mut w = Vector3::zeros();
        w[k] = hw;
        let gp = model.relative_accel_b(q_ob, &w, signs);
        let gm = model.relative_accel_b(q_ob, &(-w), signs);
        let colw = (gp - gm) / (2.0 * hw);
        for r in 0..3 {
            a[(3 + r, k)] = col[r];
            a[(3 + r, 3 + k)] = colw[r];
        }
    }
    a
}

/// Eigenvalues of `a`, by decreasing real part, then decreasing imaginary part; NaN if the real Schur
/// decomposition does not converge within its iteration bound (nalgebra's unbounded default is not used:
/// matrices with exact structure can cycle).
pub fn eigenvalues(a: &Matrix6<f64>) -> [Complex<f64>; 6] {
    let mut out = [Complex::new(f64::NAN, f64::NAN); 6];
    let scale = a.amax().max(f64::MIN_POSITIVE);
    // Retry on slightly perturbed copies (relative 1e-13: far below the classification tolerance).
    for attempt in 0..4 {
        let mut m = *a;
        if attempt > 0 {
            for (k, x) in m.iter_mut().enumerate() {
                *x +=
                    scale * 1e-13 * (attempt as f64) * (((k * 7 + attempt * 3) % 11) as f64 - 5.0)
                        / 5.0;
            }
        }
        if let Some(schur) = m.try_schur(1e-15, 5_000) {
            for (o, e) in out.iter_mut().zip(schur.complex_eigenvalues().iter()) {
                *o = *e;
            }
            break;
        }
    }
    out.sort_by(|x, y| {
        y.re.partial_cmp(&x.re)
            .unwrap_or(core::cmp::Ordering::Equal)
            .then(
                y.im.partial_cmp(&x.im)
                    .unwrap_or(core::cmp::Ordering::Equal),
            )
    });
    out
}

/// Classification of a set of eigenvalues (module doc), with the orbital rate `w_orb_rad_s` as the
/// smallest scale.
///
/// ```
/// use adcs_sim::analysis::equilibria_stability::{classify_eigenvalues, Stability};
/// use nalgebra::Complex;
/// let ev = [Complex::new(0.0, 1e-3), Complex::new(0.0, -1e-3), Complex::new(1e-12, 2e-3),
///           Complex::new(1e-12, -2e-3), Complex::new(-1e-12, 5e-4), Complex::new(-1e-12, -5e-4)];
/// assert_eq!(classify_eigenvalues(&ev, 1e-3), Stability::Marginal);
/// ```
pub fn classify_eigenvalues(ev: &[Complex<f64>; 6], w_orb_rad_s: f64) -> Stability {
    let scale = ev
        .iter()
        .map(|e| e.norm())
        .fold(w_orb_rad_s.abs(), f64::max);
    let eps = IMAG_TOL * scale;
    // A NaN real part (no decomposition) counts as unstable.
    if ev.iter().any(|e| e.re > eps || e.re.is_nan()) {
        Stability::Unstable
    } else if ev.iter().all(|e| e.re < -eps) {
        Stability::Stable
    } else {
        Stability::Marginal
    }
}

fn rank(s: Stability) -> u8 {
    match s {
        Stability::Stable => 0,
        Stability::Marginal => 1,
        Stability::Unstable => 2,
    }
}

/// Stability of the equilibrium at `q_ob`: every one-sided linearisation at a kink of the area ratio,
/// the worst verdict (module doc).
///
/// ```
/// use adcs_sim::analysis::equilibria_model::RelativeModel;
/// use adcs_sim::analysis::equilibria_stability::{stability, Stability};
/// use adcs_sim::torques::aero_box::BoxAero;
/// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
/// let aero = BoxAero::new(0.3, 0.1, 0.1, 2.2, Vector3::zeros()).unwrap();
/// let lagrange = Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.01));
/// let m = RelativeModel::earth(lagrange, Vector3::zeros(), aero, 0.0, 500e3).unwrap();
/// assert_eq!(stability(&m, &UnitQuaternion::identity()).stability, Stability::Marginal);
/// // Minimum axis along the orbit normal: unstable in pitch.
/// let m = RelativeModel::earth(Matrix3::from_diagonal(&Vector3::new(0.02, 0.01, 0.03)),
///     Vector3::zeros(), aero, 0.0, 500e3).unwrap();
/// assert_eq!(stability(&m, &UnitQuaternion::identity()).stability, Stability::Unstable);
/// ```
pub fn stability(model: &RelativeModel, q_ob: &UnitQuaternion<f64>) -> StabilityReport {
    let (v, _, _) = RelativeModel::orbital_axes_b(q_ob);
    let base = [v.x, v.y, v.z].map(|c| if c < 0.0 { -1.0 } else { 1.0 });
    let kinks: Vec<usize> = (0..3).filter(|&i| v[i].abs() < KINK).collect();
    let mut best: Option<StabilityReport> = None;
    let n = 1usize << kinks.len();
    for pattern in 0..n {
        let mut s = base;
        for (bit, &i) in kinks.iter().enumerate() {
            s[i] = if pattern & (1 << bit) == 0 { 1.0 } else { -1.0 };
        }
        let a = linearise(model, q_ob, Some(s));
        let ev = eigenvalues(&a);
        let st = classify_eigenvalues(&ev, model.w_orb_rad_s());
        let worse = best.as_ref().is_none_or(|b| {
            rank(st) > rank(b.stability)
                || (rank(st) == rank(b.stability) && ev[0].re > b.eigenvalues_rad_s[0].re)
        });
        if worse {
            best = Some(StabilityReport {
                stability: st,
                eigenvalues_rad_s: ev,
                matrix: a,
                sides: n,
            });
        }
    }
    let mut r = best.unwrap_or(StabilityReport {
        stability: Stability::Unstable,
        eigenvalues_rad_s: [Complex::new(f64::NAN, f64::NAN); 6],
        matrix: Matrix6::from_element(f64::NAN),
        sides: 0,
    });
    r.sides = n;
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::torques::aero_box::{BoxAero, C0_SEED_A};
    use nalgebra::Matrix3;

    fn gg(j: [f64; 3]) -> RelativeModel {
        let aero = BoxAero::new(0.3, 0.1, 0.1, C0_SEED_A, Vector3::zeros()).unwrap();
        RelativeModel::earth(
            Matrix3::from_diagonal(&Vector3::from(j)),
            Vector3::zeros(),
            aero,
            0.0,
            500e3,
        )
        .unwrap()
    }

    // Lagrange case, roll–yaw characteristic polynomial (Hughes, Spacecraft Attitude Dynamics, §9.3):
    // s⁴ + (1 + 3σ₁ + σ₁σ₃) ω² s² + 4 σ₁σ₃ ω⁴ with σ₁ = (J_n − J_r)/J_v, σ₃ = (J_n − J_v)/J_r; pitch
    // s² + 3 (J_v − J_r)/J_n ω². Eigenvalues agree to 1e-7 ω (finite-difference and eigen-solver error).
    #[test]
    fn lagrange_eigenvalues_are_the_classical_frequencies() {
        let (jv, jn, jr) = (0.02, 0.03, 0.01);
        let m = gg([jv, jn, jr]);
        let w = m.w_orb_rad_s();
        let rep = stability(&m, &UnitQuaternion::identity());
        assert_eq!(rep.stability, Stability::Marginal);
        let (s1, s3) = ((jn - jr) / jv, (jn - jv) / jr);
        let b = 1.0 + 3.0 * s1 + s1 * s3;
        let c = 4.0 * s1 * s3;
        let disc = (b * b - 4.0 * c).sqrt();
        let mut want = [
            ((b + disc) / 2.0).sqrt(),
            ((b - disc) / 2.0).sqrt(),
            (3.0 * (jv - jr) / jn).sqrt(),
        ];
        want.sort_by(|a, b| b.partial_cmp(a).unwrap());
        let mut got: Vec<f64> = rep
            .eigenvalues_rad_s
            .iter()
            .filter(|e| e.im > 0.0)
            .map(|e| e.im / w)
            .collect();
        got.sort_by(|a, b| b.partial_cmp(a).unwrap());
        assert_eq!(got.len(), 3);
        for (g, e) in got.iter().zip(want.iter()) {
            assert!((g - e).abs() < 1e-7, "{g} vs {e}");
        }
        for e in &rep.eigenvalues_rad_s {
            assert!(e.re.abs() < 1e-9 * w);
        }
    }

    #[test]
    fn classification_rule() {
        let im = |x: f64| Complex::new(0.0, x);
        let mut ev = [im(1.0), im(-1.0), im(2.0), im(-2.0), im(0.5), im(-0.5)];
        assert_eq!(classify_eigenvalues(&ev, 1.0), Stability::Marginal);
        ev[0].re = 1e-3;
        assert_eq!(classify_eigenvalues(&ev, 1.0), Stability::Unstable);
        let neg = [Complex::new(-0.1, 1.0); 6];
        assert_eq!(classify_eigenvalues(&neg, 1.0), Stability::Stable);
        let nan = [Complex::new(f64::NAN, 0.0); 6];
        assert_eq!(classify_eigenvalues(&nan, 1.0), Stability::Unstable);
    }
}
