//! Implements the magnetorquer sun-pointing laws (9) and (10) of seed B (§B.5) for a gyrostat with constant
//! rotor momentum `I1·h` along `Ox1`, with the dipole of seed B eq. (5) ([`crate::actuation::dipole`]).
//!
//! Target mode, seed B eq. (8): `Ox2` at the Sun (`e2 = s`), `Ox1` in the orbit plane (`n·e1 = 0`), zero
//! rate. With `s` the unit Earth→Sun vector and `s⊥` the unit vector in the orbit plane perpendicular to
//! `s`, both in **body** axes, `ω` the absolute body rate (rad/s), `λ = I1/I3`, `μ = (I2 − I3)/I1`:
//!
//! ```text
//! law (9):   m1 = −2ξω1 + ξ²s3,  m2 = −(2ξ(1+λμ)/λ) ω2,            m3 = −(2ξω3 + ξ²s1)/λ
//! law (10):  m1 = −2ξω1 + ξ²s3,  m2 = −((1+λμ)/λ)(2ξω2 − ξ²s⊥3),   m3 = −(2ξω3 + ξ²(s1 + s⊥2))/λ
//! ```
//!
//! then `u = I1·m` (N·m) and `L = B×u/|B|²` (seed B eq. (5)), limited per axis with direction kept.
//!
//! Under the ideal torque (7), `M_c = u`, the rate equations of seed B eq. (2) receive `m1`,
//! `λ/(1+λμ)·m2`, `λ·m3`, which the factors above cancel; for a small rotation θ off the target
//! `s ≈ (θ3, 1, −θ1)` and law (9) gives `θ̈ + 2ξθ̇ + ξ²θ = 0` about `x1` and `x3`: critically damped
//! alignment of `e2` with `s` (DIGEST B.5; unit test `law9_linearised_is_critically_damped`).
//!
//! **Sign of `s⊥`** (DIGEST B.5, \[ambiguity\] in the paper): the extra terms of (10) are
//! `e1 × (−s⊥)`, which align `e1` with `−s⊥`, so `s⊥` must be `≈ −e1` at the target; with the other sign
//! law (10) is unstable. [`sun_perp_b`] makes the robust choice `s⊥ = −sign(e1·c) c`,
//! `c = n×s/|n×s|`. The unit tests reproduce the digest's linearisation: max Re λ = −3.1e-5 s⁻¹ with this
//! sign, +2.1e-5 s⁻¹ with the other.
//!
//! Degenerate geometry: with the Sun near the orbit normal (`|n×s|` small) `s⊥` is undefined; law (10) is
//! then run as law (9) with `GEOMETRY_DEGENERATE` reported. An invalid Sun or rate gives zero.
//!
//! Cost: ~12 multiply-adds for `m`, three for `u`, then the allocation (one division); no square root.

use crate::Real;
use crate::actuation::DipoleCommand;
use crate::actuation::dipole::{DipoleConfig, allocate};
use crate::error::{ConfigError, check};
use crate::math::vector::all_finite;
use crate::sample::MagSample;
use crate::sample::Status;
use nalgebra::Vector3;

/// Which of the two laws of seed B §B.5.
///
/// ```
/// use adcs_core::control::sun_pointing_seed_b::SeedBLaw;
/// assert_ne!(SeedBLaw::Law9, SeedBLaw::Law10);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeedBLaw {
    /// Seed B eq. (9): `e2 → s`, rate damping.
    Law9,
    /// Seed B eq. (10): (9) plus `e1 → −s⊥`.
    Law10,
}

/// The named parameters of a [`SunPointingConfig`] (seed B §B.3 notation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunPointingParams<T: nalgebra::Scalar> {
    /// `λ = I1/I3`, `> 0`.
    pub lambda: T,
    /// `μ = (I2 − I3)/I1`, finite, with `1 + λμ > 0` (i.e. `I2 > 0`).
    pub mu: T,
    /// Closed-loop bandwidth `ξ`, s⁻¹, `> 0`.
    pub xi_per_s: T,
    /// Moment of inertia about `Ox1`, kg·m², `> 0`.
    pub i1_kgm2: T,
    /// Law (9) or law (10).
    pub law: SeedBLaw,
    /// Dipole limits and field guard of the allocation (seed B eq. (5)).
    pub alloc: DipoleConfig<T>,
}

/// Validated configuration with the law's coefficients precomputed.
///
/// ```
/// use adcs_core::control::sun_pointing_seed_b::{SeedBLaw, SunPointingConfig, SunPointingParams};
/// use adcs_core::actuation::dipole::DipoleConfig;
/// use adcs_core::ConfigError;
/// use nalgebra::Vector3;
/// // Seed B §B.3: λ = 0.25, μ = 0.1, I1 = 2600 kg·m², ξ = 1e-3 s⁻¹ (§B.6).
/// let p = SunPointingParams { lambda: 0.25_f32, mu: 0.1, xi_per_s: 1e-3, i1_kgm2: 2600.0,
///     law: SeedBLaw::Law10, alloc: DipoleConfig::new(Vector3::repeat(500.0), 1e-7).unwrap() };
/// assert!(SunPointingConfig::new(p).is_ok());
/// assert_eq!(SunPointingConfig::new(SunPointingParams { xi_per_s: 0.0, ..p }),
///     Err(ConfigError::OutOfRange { field: "xi_per_s", allowed: "(0, inf)" }));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunPointingConfig<T: nalgebra::Scalar> {
    law: SeedBLaw,
    i1_kgm2: T,
    two_xi: T,
    xi2: T,
    /// `(1 + λμ)/λ = I2/I1`.
    c2: T,
    /// `1/λ = I3/I1`.
    inv_lambda: T,
    alloc: DipoleConfig<T>,
}

impl<T: Real> SunPointingConfig<T> {
    /// `lambda = I1/I3 > 0`, `mu = (I2 − I3)/I1` with `1 + λμ > 0` (i.e. `I2 > 0`), `xi_per_s > 0`,
    /// `i1_kgm2 > 0`, the law, and the dipole limits / field guard.
    ///
    /// ```
    /// # use adcs_core::control::sun_pointing_seed_b::{SeedBLaw, SunPointingConfig, SunPointingParams};
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// let a = DipoleConfig::new(Vector3::repeat(500.0_f64), 1e-7).unwrap();
    /// assert!(SunPointingConfig::new(SunPointingParams { lambda: 0.25, mu: -5.0, xi_per_s: 1e-3, i1_kgm2: 2600.0, law: SeedBLaw::Law9, alloc: a }).is_err()); // I2 < 0
    /// ```
    pub fn new(p: SunPointingParams<T>) -> Result<Self, ConfigError> {
        let SunPointingParams {
            lambda,
            mu,
            xi_per_s,
            i1_kgm2,
            law,
            alloc,
        } = p;
        check::positive(lambda, "lambda")?;
        check::finite(mu, "mu")?;
        check::positive(xi_per_s, "xi_per_s")?;
        check::positive(i1_kgm2, "i1_kgm2")?;
        let one_lm = T::one() + lambda * mu;
        if one_lm <= T::zero() {
            return Err(ConfigError::Inconsistent(
                "1 + lambda*mu must be > 0 (I2 = I1 (1 + lambda*mu)/lambda > 0)",
            ));
        }
        let inv_lambda = check::positive(T::one() / lambda, "lambda")?;
        Ok(Self {
            law,
            i1_kgm2,
            two_xi: T::lit(2.0) * xi_per_s,
            xi2: check::positive(xi_per_s * xi_per_s, "xi_per_s")?,
            c2: check::positive(one_lm * inv_lambda, "mu")?,
            inv_lambda,
            alloc,
        })
    }

    /// The law.
    ///
    /// ```
    /// # use adcs_core::control::sun_pointing_seed_b::{SeedBLaw, SunPointingConfig, SunPointingParams};
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// # use adcs_core::control::sun_pointing_seed_b::{law_m, SunPointingInput};
    /// # use adcs_core::actuation::MagSample;
    /// # let a = DipoleConfig::new(Vector3::repeat(500.0_f64), 1e-7).unwrap();
    /// let p = SunPointingParams { lambda: 0.25, mu: 0.1, xi_per_s: 1e-3, i1_kgm2: 2600.0, law: SeedBLaw::Law9, alloc: a };
    /// let (c9, c10) = (SunPointingConfig::new(p).unwrap(),
    ///     SunPointingConfig::new(SunPointingParams { law: SeedBLaw::Law10, ..p }).unwrap());
    /// // On the Sun with s⊥ tilted 0.6 out of the orbit plane: only law (10) answers it, with
    /// // m2 = ((1 + λμ)/λ) ξ² s⊥3 = 4.1 · 1e-6 · 0.6 = 2.46e-6 s⁻² (seed B eq. (10)).
    /// let inp = SunPointingInput { sun_b: Vector3::y(), sun_valid: true, sun_perp_b: Vector3::new(-0.8, 0.0, 0.6),
    ///     sun_perp_valid: true, omega_ib_b: Vector3::zeros(), rate_valid: true,
    ///     mag: MagSample { b_field_b_t: Vector3::new(0.0, 0.0, 3e-5), valid: true } };
    /// assert_eq!(law_m(&c9, &inp).unwrap().0.y, 0.0);
    /// assert!((law_m(&c10, &inp).unwrap().0.y - 2.46e-6).abs() < 1e-18);
    /// ```
    pub fn law(&self) -> SeedBLaw {
        self.law
    }
}

/// Inputs with their flags; `sun_b` and `sun_perp_b` must be unit (`|·|²` within `[0.9, 1.1]`).
///
/// ```
/// use adcs_core::control::sun_pointing_seed_b::SunPointingInput;
/// use adcs_core::actuation::MagSample;
/// use nalgebra::Vector3;
/// let i = SunPointingInput { sun_b: Vector3::y(), sun_valid: true, sun_perp_b: -Vector3::x(),
///     sun_perp_valid: true, omega_ib_b: Vector3::<f32>::zeros(), rate_valid: true,
///     mag: MagSample { b_field_b_t: Vector3::new(0.0, 0.0, 3e-5), valid: true } };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunPointingInput<T: nalgebra::Scalar> {
    /// Unit Earth→Sun vector, body axes (sensor or ephemeris; the laws run in eclipse too, §B.6).
    pub sun_b: Vector3<T>,
    /// Flag for `sun_b`.
    pub sun_valid: bool,
    /// Unit `s⊥` in body axes ([`sun_perp_b`]); only law (10) uses it.
    pub sun_perp_b: Vector3<T>,
    /// Flag for `sun_perp_b`.
    pub sun_perp_valid: bool,
    /// Absolute body rate, body axes, rad/s.
    pub omega_ib_b: Vector3<T>,
    /// Gyro flag.
    pub rate_valid: bool,
    /// Magnetometer sample.
    pub mag: MagSample<T>,
}

/// Output: the dipole command and the torque demand `u = I1·m` it was allocated from.
///
/// ```
/// use adcs_core::control::sun_pointing_seed_b::SunPointingOutput;
/// use adcs_core::actuation::DipoleCommand;
/// let o = SunPointingOutput { command: DipoleCommand::<f32>::zero(adcs_core::control::Status::OK),
///     torque_demand_b_nm: nalgebra::Vector3::zeros() };
/// assert!(o.command.status.contains(adcs_core::control::Status::ZEROED));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunPointingOutput<T: nalgebra::Scalar> {
    /// Magnetorquer dipole, body axes, A·m², with status.
    pub command: DipoleCommand<T>,
    /// `u = I1·m`, N·m (the ideal torque of seed B eq. (7)); zero when the command is zeroed for bad input.
    pub torque_demand_b_nm: Vector3<T>,
}

/// Robust `s⊥` (DIGEST B.5): `c = n×s/|n×s|`, `s⊥ = −sign(e1·c)·c`, so that `s⊥·e1 ≤ 0`. Inputs in body
/// axes (`n` the orbit normal). `None` when `|n×s|² < min_sin2` (Sun within `asin(√min_sin2)` of the orbit
/// normal) or for non-finite input. Uses one square root and one division; meant for the step's caller.
///
/// ```
/// use adcs_core::control::sun_pointing_seed_b::sun_perp_b;
/// use nalgebra::Vector3;
/// // Target attitude: s = e2, n ⟂ e1 (here n = e3): s⊥ must be −e1.
/// let sp = sun_perp_b(&Vector3::z(), &Vector3::y(), 1e-4_f64).unwrap();
/// assert!((sp + Vector3::x()).norm() < 1e-15);
/// assert!(sun_perp_b(&Vector3::y(), &Vector3::y(), 1e-4_f64).is_none());
/// ```
pub fn sun_perp_b<T: Real>(
    orbit_normal_b: &Vector3<T>,
    sun_b: &Vector3<T>,
    min_sin2: T,
) -> Option<Vector3<T>> {
    let c = orbit_normal_b.cross(sun_b);
    let c2 = crate::math::lin3::norm_sq(&c);
    if !c2.is_finite() || c2 < min_sin2 || c2 <= T::zero() {
        return None;
    }
    let c = c / c2.sqrt_hw();
    if !all_finite(&c) {
        return None;
    }
    Some(if c.x > T::zero() { -c } else { c })
}

#[inline]
fn unit_ok<T: Real>(v: &Vector3<T>) -> bool {
    let n2 = crate::math::lin3::norm_sq(v);
    all_finite(v) && n2 >= T::lit(0.9) && n2 <= T::lit(1.1)
}

/// The control `m` of law (9) or (10) (s⁻², before the factor `I1`), or `None` with the reason.
///
/// ```
/// use adcs_core::control::sun_pointing_seed_b::{law_m, SeedBLaw, SunPointingConfig, SunPointingInput, SunPointingParams};
/// # use adcs_core::actuation::{dipole::DipoleConfig, MagSample};
/// use nalgebra::Vector3;
/// # let a = DipoleConfig::new(Vector3::repeat(500.0_f64), 1e-7).unwrap();
/// let cfg = SunPointingConfig::new(SunPointingParams { lambda: 0.25, mu: 0.1, xi_per_s: 1e-3, i1_kgm2: 2600.0, law: SeedBLaw::Law9, alloc: a }).unwrap();
/// let s = Vector3::new(0.01, 1.0, 0.0).normalize();
/// let inp = SunPointingInput { sun_b: s, sun_valid: true, sun_perp_b: -Vector3::x(), sun_perp_valid: true,
///     omega_ib_b: Vector3::zeros(), rate_valid: true,
///     mag: MagSample { b_field_b_t: Vector3::new(0.0, 0.0, 3e-5), valid: true } };
/// let (m, _) = law_m(&cfg, &inp).unwrap();
/// assert!((m.z + 1e-6 * s.x / 0.25).abs() < 1e-18);   // m3 = −ξ² s1/λ
/// ```
#[inline]
pub fn law_m<T: Real>(
    cfg: &SunPointingConfig<T>,
    input: &SunPointingInput<T>,
) -> Result<(Vector3<T>, Status), Status> {
    let mut bad = Status::OK;
    if !input.sun_valid || !unit_ok(&input.sun_b) {
        bad |= Status::SUN_INVALID;
    }
    if !input.rate_valid || !all_finite(&input.omega_ib_b) {
        bad |= Status::RATE_INVALID;
    }
    if !bad.is_ok() {
        return Err(bad);
    }
    let (s, w) = (&input.sun_b, &input.omega_ib_b);
    let (two_xi, xi2) = (cfg.two_xi, cfg.xi2);
    let mut status = Status::OK;
    // Law (10)'s extra terms, or zero for law (9) and for a degenerate s⊥ (then law (9), flagged).
    let (sp2, sp3) = match cfg.law {
        SeedBLaw::Law9 => (T::zero(), T::zero()),
        SeedBLaw::Law10 => {
            if input.sun_perp_valid && unit_ok(&input.sun_perp_b) {
                (input.sun_perp_b.y, input.sun_perp_b.z)
            } else {
                status |= Status::GEOMETRY_DEGENERATE;
                (T::zero(), T::zero())
            }
        }
    };
    let m = Vector3::new(
        -two_xi * w.x + xi2 * s.z,
        -cfg.c2 * (two_xi * w.y - xi2 * sp3),
        -cfg.inv_lambda * (two_xi * w.z + xi2 * (s.x + sp2)),
    );
    Ok((m, status))
}

/// One step: `m` by law (9)/(10), `u = I1·m`, dipole by seed B eq. (5). Never fails.
///
/// ```
/// use adcs_core::control::sun_pointing_seed_b::{step, SeedBLaw, SunPointingConfig, SunPointingInput, SunPointingParams};
/// use adcs_core::actuation::{dipole::DipoleConfig, MagSample};
/// use nalgebra::Vector3;
/// let cfg = SunPointingConfig::new(SunPointingParams { lambda: 0.25_f64, mu: 0.1, xi_per_s: 1e-3, i1_kgm2: 2600.0, law: SeedBLaw::Law10, alloc: DipoleConfig::new(Vector3::repeat(500.0), 1e-7).unwrap() }).unwrap();
/// let inp = SunPointingInput { sun_b: Vector3::y(), sun_valid: true, sun_perp_b: -Vector3::x(),
///     sun_perp_valid: true, omega_ib_b: Vector3::new(1e-4, 0.0, 0.0), rate_valid: true,
///     mag: MagSample { b_field_b_t: Vector3::new(0.0, 0.0, 3e-5), valid: true } };
/// let out = step(&cfg, &inp);
/// assert!((out.torque_demand_b_nm.x + 2600.0 * 2e-3 * 1e-4).abs() < 1e-15); // u1 = −I1·2ξω1
/// ```
#[inline]
pub fn step<T: Real>(
    cfg: &SunPointingConfig<T>,
    input: &SunPointingInput<T>,
) -> SunPointingOutput<T> {
    match law_m(cfg, input) {
        Err(s) => SunPointingOutput {
            command: DipoleCommand::zero(s),
            torque_demand_b_nm: Vector3::zeros(),
        },
        Ok((m, status)) => {
            let u = m * cfg.i1_kgm2;
            let mut command = allocate(&cfg.alloc, &u, &input.mag);
            command.status |= status;
            SunPointingOutput {
                command,
                torque_demand_b_nm: if all_finite(&u) { u } else { Vector3::zeros() },
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::dipole::tests::{v3, within};
    use crate::control::testkit::rk4_gyrostat;
    use nalgebra::{Matrix3, Matrix6, UnitQuaternion};
    use proptest::prelude::*;

    // Seed B §B.3: λ = 0.25, μ = 0.1, I1 = 2600 kg·m², I1·h = 100 N·m·s; ξ = 1e-3 s⁻¹ (§B.6).
    const LAMBDA: f64 = 0.25;
    const MU: f64 = 0.1;
    const I1: f64 = 2600.0;
    const XI: f64 = 1e-3;

    fn inertia() -> Matrix3<f64> {
        let i3 = I1 / LAMBDA;
        let i2 = i3 + MU * I1;
        Matrix3::from_diagonal(&Vector3::new(I1, i2, i3))
    }

    fn cfg(law: SeedBLaw) -> SunPointingConfig<f64> {
        SunPointingConfig::new(SunPointingParams {
            lambda: LAMBDA,
            mu: MU,
            xi_per_s: XI,
            i1_kgm2: I1,
            law,
            alloc: DipoleConfig::new(Vector3::repeat(1e9), 1e-7).unwrap(),
        })
        .unwrap()
    }

    /// Ideal-torque (7) closed loop: `ω̇` of the gyrostat for body attitude `q` (target = identity, `s_i = e2`,
    /// orbit normal `n_i` ⟂ e1), with `s⊥` from [`sun_perp_b`] times `sign` (+1 correct, −1 wrong).
    fn omega_dot(
        law: SeedBLaw,
        sign: f64,
        h_rotor: f64,
        q: &UnitQuaternion<f64>,
        w: &Vector3<f64>,
    ) -> Vector3<f64> {
        let psi = 128.95f64.to_radians(); // seed B: angle Sun–orbit normal at t = 0 (DIGEST D.22)
        let n_i = Vector3::new(0.0, psi.cos(), psi.sin());
        let s_i = Vector3::y();
        let s_b = q.inverse_transform_vector(&s_i);
        let n_b = q.inverse_transform_vector(&n_i);
        let sp = sun_perp_b(&n_b, &s_b, 1e-6).unwrap() * sign;
        let inp = SunPointingInput {
            sun_b: s_b,
            sun_valid: true,
            sun_perp_b: sp,
            sun_perp_valid: true,
            omega_ib_b: *w,
            rate_valid: true,
            mag: MagSample {
                b_field_b_t: Vector3::new(0.0, 0.0, 3e-5),
                valid: true,
            },
        };
        let (m, st) = law_m(&cfg(law), &inp).unwrap();
        assert!(st.is_ok());
        let u = m * I1;
        let j = inertia();
        let h = Vector3::new(I1 * h_rotor, 0.0, 0.0);
        j.try_inverse().unwrap() * (u - w.cross(&(j * w + h)))
    }

    /// Jacobian of (θ, ω) ↦ (ω, ω̇) at the target by central differences (step 1e-6, truncation ~1e-12).
    fn max_real_eig(law: SeedBLaw, sign: f64, h_rotor: f64) -> (f64, Vec<(f64, f64)>) {
        let mut a = Matrix6::<f64>::zeros();
        let eps = 1e-6;
        for k in 0..6 {
            let mut d = [0.0; 6];
            d[k] = eps;
            let f = |sgn: f64| {
                let th = Vector3::new(d[0], d[1], d[2]) * sgn;
                let w = Vector3::new(d[3], d[4], d[5]) * sgn;
                let q = UnitQuaternion::from_scaled_axis(th);
                omega_dot(law, sign, h_rotor, &q, &w)
            };
            let col = (f(1.0) - f(-1.0)) / (2.0 * eps);
            for r in 0..3 {
                a[(3 + r, k)] = col[r];
            }
            if k >= 3 {
                a[(k - 3, k)] = 1.0;
            }
        }
        let ev = a.complex_eigenvalues();
        let v: Vec<(f64, f64)> = ev.iter().map(|c| (c.re, c.im)).collect();
        (v.iter().map(|c| c.0).fold(f64::MIN, f64::max), v)
    }

    #[test]
    fn law10_stable_only_with_correct_s_perp_sign() {
        // DIGEST B.5/D.30 (independent linearisation with the gyrostat, ξ = 1e-3, seed-B inertia):
        // max Re = −3.1e-5 s⁻¹ with s⊥ ≈ −e1, +2.1e-5 s⁻¹ with the opposite sign. Tolerance 0.1e-5 (the
        // digest quotes two digits).
        let h = 100.0 / I1;
        let (good, ev) = max_real_eig(SeedBLaw::Law10, 1.0, h);
        let (bad, ev_bad) = max_real_eig(SeedBLaw::Law10, -1.0, h);
        eprintln!("law (10) max Re: correct {good:e}, wrong {bad:e}; spectrum {ev:?}");
        assert!(
            (good + 3.1e-5).abs() < 0.1e-5,
            "correct sign: {good:e} {ev:?}"
        );
        assert!(
            (bad - 2.1e-5).abs() < 0.1e-5,
            "wrong sign: {bad:e} {ev_bad:?}"
        );
        // The digest's full spectrum for the correct sign: −1e-3 (×2), −1.97e-3 ± 9.65e-3 i, −3.1e-5 ±
        // 1.4e-4 i: check the fast pair to 1 % as a frame check of the gyrostat coupling.
        assert!(
            ev.iter()
                .any(|(re, im)| (re + 1.97e-3).abs() < 2e-5 && (im.abs() - 9.65e-3).abs() < 1e-4),
            "{ev:?}"
        );
    }

    #[test]
    fn law10_short_simulation_separates_signs() {
        // Ideal torque (7), gyrostat, from 1° off the target with zero rate, 2e5 s (≈ 6 e-folds of the
        // slowest mode): the correct sign ends closer than it started (< 0.5°), the wrong one diverges (> 2°).
        let run = |sign: f64| {
            let j = inertia();
            let h = Vector3::new(100.0, 0.0, 0.0);
            let mut q = UnitQuaternion::from_scaled_axis(
                Vector3::new(1.0, 0.5, -0.7).normalize() * 1f64.to_radians(),
            );
            let mut w = Vector3::zeros();
            let dt = 10.0;
            for _ in 0..20_000 {
                let wd = omega_dot(SeedBLaw::Law10, sign, 100.0 / I1, &q, &w);
                let u = j * wd + w.cross(&(j * w + h)); // recover u from ω̇ (ideal torque)
                rk4_gyrostat(&j, &h, &mut q, &mut w, &u, dt);
            }
            q.angle().to_degrees()
        };
        let good = run(1.0);
        let bad = run(-1.0);
        eprintln!("law (10) after 2e5 s from 1 deg: correct {good} deg, wrong {bad} deg");
        assert!(good < 0.5, "correct sign ends at {good}°");
        assert!(bad > 2.0, "wrong sign ends at {bad}°");
    }

    #[test]
    fn law9_linearised_is_critically_damped() {
        // Rigid body (h = 0), ideal torque (7), θ0 = 1e-3 rad about x1 and −0.5e-3 about x3: each angle must
        // follow θ0 (1 + ξt) e^{−ξt} to 1 % of θ0 (nonlinearity ~θ0 = 1e-3 relative; ZOH at 5 s gives
        // ξ·dt/2 = 0.25 %). A wrong sign or a swapped s component diverges or oscillates.
        let j = inertia();
        let c = cfg(SeedBLaw::Law9);
        let (t1, t3) = (1e-3, -0.5e-3);
        let mut q = UnitQuaternion::from_scaled_axis(Vector3::new(t1, 0.0, t3));
        let mut w = Vector3::zeros();
        let dt = 5.0;
        for k in 0..1600 {
            let t = k as f64 * dt;
            let th = q.scaled_axis();
            let shape = (1.0 + XI * t) * (-XI * t).exp();
            assert!(
                (th.x - t1 * shape).abs() < 1e-2 * t1,
                "t={t} θ1={} vs {}",
                th.x,
                t1 * shape
            );
            assert!(
                (th.z - t3 * shape).abs() < 1e-2 * t1,
                "t={t} θ3={} vs {}",
                th.z,
                t3 * shape
            );
            let inp = SunPointingInput {
                sun_b: q.inverse_transform_vector(&Vector3::y()),
                sun_valid: true,
                sun_perp_b: -Vector3::x(),
                sun_perp_valid: false,
                omega_ib_b: w,
                rate_valid: true,
                mag: MagSample {
                    b_field_b_t: Vector3::new(0.0, 0.0, 3e-5),
                    valid: true,
                },
            };
            let (m, _) = law_m(&c, &inp).unwrap();
            rk4_gyrostat(&j, &Vector3::zeros(), &mut q, &mut w, &(m * I1), dt);
        }
    }

    #[test]
    fn digest_small_angle_sun_vector_and_stiffness_terms() {
        // DIGEST B.5: for a small rotation θ, s ≈ (θ3, 1, −θ1); stiffness terms are e2×s = (s3, 0, −s1).
        let th = Vector3::new(2e-4, -1e-4, 3e-4);
        let s = UnitQuaternion::from_scaled_axis(th).inverse_transform_vector(&Vector3::y());
        assert!((s - Vector3::new(th.z, 1.0, -th.x)).norm() < 1e-7); // second order: |θ|² = 1.4e-7
        let e2xs = Vector3::y().cross(&s);
        assert!((e2xs - Vector3::new(s.z, 0.0, -s.x)).norm() < 1e-15);
    }

    #[test]
    fn degenerate_and_invalid_inputs() {
        let c = cfg(SeedBLaw::Law10);
        let base = SunPointingInput {
            sun_b: Vector3::new(0.1, 1.0, 0.0).normalize(),
            sun_valid: true,
            sun_perp_b: Vector3::zeros(), // degenerate s⊥ (Sun on the orbit normal)
            sun_perp_valid: false,
            omega_ib_b: Vector3::new(1e-4, 0.0, 0.0),
            rate_valid: true,
            mag: MagSample {
                b_field_b_t: Vector3::new(0.0, 0.0, 3e-5),
                valid: true,
            },
        };
        let out = step(&c, &base);
        assert!(out.command.status.contains(Status::GEOMETRY_DEGENERATE));
        let law9 = step(&cfg(SeedBLaw::Law9), &base);
        assert_eq!(out.torque_demand_b_nm, law9.torque_demand_b_nm);
        let mut s = base;
        s.sun_b = Vector3::new(0.0, 2.0, 0.0); // not unit
        assert!(
            step(&c, &s)
                .command
                .status
                .contains(Status::SUN_INVALID | Status::ZEROED)
        );
        let mut r = base;
        r.omega_ib_b.x = f64::NAN;
        assert!(step(&c, &r).command.status.contains(Status::RATE_INVALID));
        let mut b = base;
        b.mag.b_field_b_t = Vector3::zeros();
        let o = step(&c, &b);
        assert!(
            o.command.status.contains(Status::FIELD_WEAK)
                && o.command.dipole_b_am2 == Vector3::zeros()
        );
        assert!(sun_perp_b(&Vector3::new(0.0, 1.0, 1e-4), &Vector3::y(), 1e-6).is_none());
    }

    #[test]
    fn f32_matches_f64() {
        // Torque demands agree to 1e-5 relative (a dozen f32 operations, ε = 1.2e-7, with cancellation
        // between the rate and stiffness terms bounded by 10x).
        let c32 = SunPointingConfig::new(SunPointingParams {
            lambda: 0.25_f32,
            mu: 0.1,
            xi_per_s: 1e-3,
            i1_kgm2: 2600.0,
            law: SeedBLaw::Law10,
            alloc: DipoleConfig::new(Vector3::repeat(1e9), 1e-7).unwrap(),
        })
        .unwrap();
        let s = Vector3::new(0.05, 0.99, -0.03).normalize();
        let sp = Vector3::new(-0.99, 0.04, 0.1).normalize();
        let inp = SunPointingInput {
            sun_b: s,
            sun_valid: true,
            sun_perp_b: sp,
            sun_perp_valid: true,
            omega_ib_b: Vector3::new(1e-4, -2e-4, 5e-5),
            rate_valid: true,
            mag: MagSample {
                b_field_b_t: Vector3::new(1e-5, 2e-5, -3e-5),
                valid: true,
            },
        };
        let i32 = SunPointingInput {
            sun_b: s.cast::<f32>(),
            sun_valid: true,
            sun_perp_b: sp.cast::<f32>(),
            sun_perp_valid: true,
            omega_ib_b: inp.omega_ib_b.cast::<f32>(),
            rate_valid: true,
            mag: MagSample {
                b_field_b_t: inp.mag.b_field_b_t.cast::<f32>(),
                valid: true,
            },
        };
        let a = step(&cfg(SeedBLaw::Law10), &inp);
        let b = step(&c32, &i32);
        let (ua, ub) = (a.torque_demand_b_nm, b.torque_demand_b_nm.cast::<f64>());
        assert!((ua - ub).norm() < 1e-5 * ua.norm(), "{ua} {ub}");
        let (la, lb) = (a.command.dipole_b_am2, b.command.dipole_b_am2.cast::<f64>());
        assert!((la - lb).norm() < 1e-5 * la.norm());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_finite_and_limited(s in v3(), sp in v3(), w in v3(), b in v3(),
                                       flags in any::<[bool; 4]>(), law10 in any::<bool>()) {
            let lim = Vector3::new(50.0_f32, 20.0, 80.0);
            let c = SunPointingConfig::new(SunPointingParams { lambda: 0.25_f32, mu: 0.1, xi_per_s: 1e-3, i1_kgm2: 2600.0, law: if law10 { SeedBLaw::Law10 } else { SeedBLaw::Law9 }, alloc: DipoleConfig::new(lim, 1e-7).unwrap() }).unwrap();
            let inp = SunPointingInput { sun_b: s, sun_valid: flags[0], sun_perp_b: sp, sun_perp_valid: flags[1],
                omega_ib_b: w, rate_valid: flags[2], mag: MagSample { b_field_b_t: b, valid: flags[3] } };
            let o = step(&c, &inp);
            prop_assert!(within(&o.command.dipole_b_am2, &lim));
            prop_assert!(all_finite(&o.torque_demand_b_nm));
            if !(flags[0] && flags[2] && flags[3]) {
                prop_assert!(o.command.dipole_b_am2 == Vector3::zeros());
            }
            if let Some(p) = sun_perp_b(&w, &s, 1e-6) {
                prop_assert!(all_finite(&p) && p.x <= 0.0);
            }
        }
    }
}
