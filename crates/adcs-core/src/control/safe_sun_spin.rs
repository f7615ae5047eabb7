//! Implements a magnetorquer-only, power-positive CubeSat safe mode: spin about the major principal axis
//! `a` at `ω_s` and point that axis at the Sun. Sources: classical magnetic spin-axis precession control
//! of spinning spacecraft (Wertz (ed.), *Spacecraft Attitude Determination and Control*, 1978; Sidi,
//! *Spacecraft Dynamics and Control*, 1997, ch. 7), in the momentum-vector form used for magnetically
//! actuated spinners by Avanzini, de Angelis & Giulietti, "Spin-axis pointing of a magnetically actuated
//! spacecraft", Acta Astronautica 94, 2014, with the cross-product dipole of seed B eq. (5).
//!
//! # Law as implemented
//!
//! With `h = J ω` (body axes, principal axes = body axes), `H = J_a ω_s`, `ŝ` the unit Sun vector (body):
//!
//! ```text
//! τ_spin = −k_n J_a (ω − ω_s a)                spin-rate control and nutation damping (rate error × the major moment)
//! τ_prec = +k_p H (ŝ − (ŝ·a) a)                precession of h = H a toward the Sun: ȧ = τ_prec/H
//! τ      = τ_spin + τ_prec   (τ_prec only when the Sun is valid)
//! v      = τ − J²B (τ·B)/(BᵀJ²B)               the realizable torque (⟂ B) closest to τ in |J⁻¹(·)|
//! L      = B×v/|B|²,  per-axis limits, direction kept
//! ```
//!
//! NOTE: the plain cross-product law (`v = τ − B̂(τ·B̂)`, seed B eq. (6)) leaves an error along `B̂` that is
//! as large on the minor axis as on the others; divided by a small minor moment it is a large angular
//! acceleration of the minor axis. The `J⁻¹`-weighted projection ([`inertia_weighted_realizable`]) puts the
//! unavoidable error on the large moments; it equals the plain law for an isotropic body.
//!
//! Measured in the simulator's `detumble-3u` closed loop (seed A's 3U, `J = (0.005, 0.025, 0.025)`, 5.07
//! orbits; angles of the spin axis to the Sun in sunlight over the last orbit):
//!
//! | spin term              | projection | result                                                        |
//! |------------------------|------------|---------------------------------------------------------------|
//! | `−k_n (Jω − Ha)`       | plain      | minor-axis rate 2–3°/s, never in Sun pointing                 |
//! | `−k_n (Jω − Ha)`       | `J⁻¹`      | minor axis ≤ 0.16°/s, spin axis wanders 30–50° off the Sun     |
//! | `−k_n J_a (ω − ω_s a)` | plain      | Sun pointing from 10 696 s; mean 6.9°, max 16.6°               |
//! | `−k_n J_a (ω − ω_s a)` | `J⁻¹`      | Sun pointing from 9 853 s; mean 6.3°, max 16.0° (this law)     |
//!
//! NOTE: `τ_spin` was first the body-frame momentum error `−k_n (J ω − H a)`, which damps every axis at the
//! same rate `k_n` and so leaves the minor axis, 5× lighter on seed A's 3U, with a steady rate 5× larger
//! under the same disturbance (residual dipole, allocation error): `ω_min ≈ d/(k_n J_min)`. When the two
//! large moments are equal (`J_y = J_z`, the 3U) that rate feeds the transverse rate gyroscopically,
//! `J_t ω̇_t = (J_a − J_min) ω_s ω_min`, with the gain `0.8 ω_s/k_n ≈ 6`, and the spin axis wandered 30–50°
//! from the momentum (and the Sun). Scaling the rate error by `J_a` on every axis damps the minor axis
//! `J_a/J_min` times faster and leaves the two large axes as before.
//!
//! At the target (`ω = ω_s a`, `a = ŝ`) both terms vanish. `τ_spin` removes transverse rates, so the body
//! ends in pure spin about `a`, the major axis (stable with energy dissipation); `τ_prec` is perpendicular to
//! `a` and turns the momentum vector toward the Sun at the rate `k_p sin(angle)`.
//!
//! NOTE: the combination of the two terms and the gains are ours; the cited works give the ingredients
//! (momentum-error feedback and precession toward a target direction through the cross-product law), not
//! this exact expression. Assumptions: principal axes along body axes; `k_p ≪ ω_s` (gyroscopic regime,
//! precession slower than spin) and `k_n ≲ ω_s`; an inclined orbit, so that the field direction sweeps and
//! the component of `τ` along `B` (not realizable at an instant) averages out. The anti-Sun attitude
//! `a = −ŝ` is an unstable equilibrium of `τ_prec` (`ŝ⊥ = 0`); any perturbation leaves it.
//!
//! In eclipse (`sun_valid = false`) only `τ_spin` acts: the spin is kept, the pointing resumes at sunrise;
//! the status reports `SUN_INVALID`. Invalid rate or field: zero.

use crate::Real;
use crate::actuation::DipoleCommand;
use crate::actuation::dipole::{DipoleConfig, allocate};
use crate::error::{ConfigError, check};
use crate::math::lin3;
use crate::math::vector::all_finite;
use crate::sample::MagSample;
use crate::sample::Status;
use nalgebra::Vector3;

/// A body axis.
///
/// ```
/// use adcs_core::control::safe_sun_spin::Axis;
/// assert_eq!(Axis::Z.unit::<f32>(), nalgebra::Vector3::z());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Body x.
    X,
    /// Body y.
    Y,
    /// Body z.
    Z,
}

impl Axis {
    /// Unit vector of the axis.
    ///
    /// ```
    /// assert_eq!(adcs_core::control::safe_sun_spin::Axis::X.unit::<f64>().x, 1.0);
    /// ```
    pub fn unit<T: Real>(self) -> Vector3<T> {
        match self {
            Axis::X => Vector3::x(),
            Axis::Y => Vector3::y(),
            Axis::Z => Vector3::z(),
        }
    }
}

/// The named parameters of a [`SafeSunSpinConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafeSunSpinParams<T: nalgebra::Scalar> {
    /// Principal moments of inertia along the body axes, kg·m², each `> 0`.
    pub inertia_diag_kgm2: Vector3<T>,
    /// The body spin axis; must be the major principal axis.
    pub spin_axis: Axis,
    /// Spin rate about the spin axis, rad/s, `> 0`.
    pub spin_rate_rad_s: T,
    /// Nutation (transverse momentum) damping gain, s⁻¹, `> 0`.
    pub k_n_per_s: T,
    /// Precession (spin axis to the Sun) gain, s⁻¹, `≥ 0`.
    pub k_p_per_s: T,
    /// Dipole limits and field guard of the allocation.
    pub alloc: DipoleConfig<T>,
}

/// Validated configuration.
///
/// ```
/// use adcs_core::control::safe_sun_spin::{Axis, SafeSunSpinConfig, SafeSunSpinParams};
/// use adcs_core::actuation::dipole::DipoleConfig;
/// use nalgebra::Vector3;
/// let a = DipoleConfig::new(Vector3::repeat(0.2_f32), 1e-7).unwrap();
/// let j = Vector3::new(0.02, 0.03, 0.045);
/// assert!(SafeSunSpinConfig::new(SafeSunSpinParams { inertia_diag_kgm2: j, spin_axis: Axis::Z, spin_rate_rad_s: 0.05, k_n_per_s: 5e-3, k_p_per_s: 5e-4, alloc: a }).is_ok());
/// assert!(SafeSunSpinConfig::new(SafeSunSpinParams { inertia_diag_kgm2: j, spin_axis: Axis::X, spin_rate_rad_s: 0.05, k_n_per_s: 5e-3, k_p_per_s: 5e-4, alloc: a }).is_err()); // x is the minor axis
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafeSunSpinConfig<T: nalgebra::Scalar> {
    inertia_diag_kgm2: Vector3<T>,
    axis_b: Vector3<T>,
    h_ref_b_nms: Vector3<T>,
    omega_ref_b_rad_s: Vector3<T>,
    k_n_per_s: T,
    k_n_j_nms: T,
    kp_h_nm: T,
    alloc: DipoleConfig<T>,
    inertia_norm: Vector3<T>,
}

impl<T: Real> SafeSunSpinConfig<T> {
    /// Principal moments (body axes, each `> 0`, kg·m²), the spin axis (must be the major one), spin rate
    /// `spin_rate_rad_s > 0`, gains `k_n_per_s > 0` and `k_p_per_s ≥ 0` (s⁻¹), dipole limits / guard.
    ///
    /// ```
    /// # use adcs_core::control::safe_sun_spin::{Axis, SafeSunSpinConfig, SafeSunSpinParams};
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// # let a = DipoleConfig::new(Vector3::repeat(0.2_f64), 1e-7).unwrap();
    /// assert!(SafeSunSpinConfig::new(SafeSunSpinParams { inertia_diag_kgm2: Vector3::new(0.02, 0.03, 0.045), spin_axis: Axis::Z, spin_rate_rad_s: 0.0, k_n_per_s: 5e-3, k_p_per_s: 5e-4, alloc: a }).is_err());
    /// ```
    pub fn new(p: SafeSunSpinParams<T>) -> Result<Self, ConfigError> {
        let SafeSunSpinParams {
            inertia_diag_kgm2,
            spin_axis,
            spin_rate_rad_s,
            k_n_per_s,
            k_p_per_s,
            alloc,
        } = p;
        check::positive3(&inertia_diag_kgm2, "inertia_diag_kgm2")?;
        check::positive(spin_rate_rad_s, "spin_rate_rad_s")?;
        check::positive(k_n_per_s, "k_n_per_s")?;
        check::non_negative(k_p_per_s, "k_p_per_s")?;
        let axis_b = spin_axis.unit::<T>();
        let j_a = inertia_diag_kgm2.dot(&axis_b);
        if j_a < inertia_diag_kgm2.max() {
            return Err(ConfigError::Inconsistent(
                "spin_axis must be the major principal axis",
            ));
        }
        let h = check::positive(j_a * spin_rate_rad_s, "spin_rate_rad_s")?;
        Ok(Self {
            inertia_diag_kgm2,
            axis_b,
            h_ref_b_nms: axis_b * h,
            omega_ref_b_rad_s: axis_b * spin_rate_rad_s,
            k_n_per_s,
            k_n_j_nms: check::positive(k_n_per_s * j_a, "k_n_per_s")?,
            kp_h_nm: check::non_negative(k_p_per_s * h, "k_p_per_s")?,
            alloc,
            inertia_norm: inertia_diag_kgm2 / inertia_diag_kgm2.max(),
        })
    }

    /// Target momentum `H a`, body axes, N·m·s.
    ///
    /// ```
    /// # use adcs_core::control::safe_sun_spin::{Axis, SafeSunSpinConfig, SafeSunSpinParams};
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use nalgebra::Vector3;
    /// # let a = DipoleConfig::new(Vector3::repeat(0.2_f64), 1e-7).unwrap();
    /// let c = SafeSunSpinConfig::new(SafeSunSpinParams { inertia_diag_kgm2: Vector3::new(0.02, 0.03, 0.04), spin_axis: Axis::Z, spin_rate_rad_s: 0.05, k_n_per_s: 5e-3, k_p_per_s: 5e-4, alloc: a }).unwrap();
    /// assert!((c.h_ref_b_nms().z - 0.002).abs() < 1e-15);
    /// ```
    pub fn h_ref_b_nms(&self) -> Vector3<T> {
        self.h_ref_b_nms
    }
}

/// Inputs with flags.
///
/// ```
/// use adcs_core::control::safe_sun_spin::SafeSunSpinInput;
/// use adcs_core::actuation::MagSample;
/// use nalgebra::Vector3;
/// let i = SafeSunSpinInput { omega_ib_b: Vector3::new(0.0_f32, 0.0, 0.05), rate_valid: true,
///     sun_b: Vector3::z(), sun_valid: true, mag: MagSample { b_field_b_t: Vector3::new(3e-5, 0.0, 0.0), valid: true } };
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafeSunSpinInput<T: nalgebra::Scalar> {
    /// Body rate, body axes, rad/s.
    pub omega_ib_b: Vector3<T>,
    /// Gyro flag.
    pub rate_valid: bool,
    /// Unit Sun vector, body axes (`|·|²` within `[0.9, 1.1]`).
    pub sun_b: Vector3<T>,
    /// Sun-sensor flag (false in eclipse).
    pub sun_valid: bool,
    /// Magnetometer sample.
    pub mag: MagSample<T>,
}

/// One step. Never fails.
///
/// ```
/// use adcs_core::control::safe_sun_spin::{step, Axis, SafeSunSpinConfig, SafeSunSpinInput, SafeSunSpinParams};
/// use adcs_core::actuation::{dipole::DipoleConfig, MagSample};
/// use nalgebra::Vector3;
/// let cfg = SafeSunSpinConfig::new(SafeSunSpinParams { inertia_diag_kgm2: Vector3::new(0.02_f64, 0.03, 0.04), spin_axis: Axis::Z, spin_rate_rad_s: 0.05, k_n_per_s: 5e-3, k_p_per_s: 5e-4, alloc: DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap() }).unwrap();
/// // At the target (spinning at 0.05 rad/s about z, z at the Sun) nothing is commanded.
/// let c = step(&cfg, &SafeSunSpinInput { omega_ib_b: Vector3::new(0.0, 0.0, 0.05), rate_valid: true,
///     sun_b: Vector3::z(), sun_valid: true, mag: MagSample { b_field_b_t: Vector3::new(3e-5, 0.0, 1e-5), valid: true } });
/// assert!(c.dipole_b_am2.norm() < 1e-12 && c.status.is_ok());
/// ```
#[inline]
pub fn step<T: Real>(cfg: &SafeSunSpinConfig<T>, input: &SafeSunSpinInput<T>) -> DipoleCommand<T> {
    if !input.rate_valid || !all_finite(&input.omega_ib_b) {
        return DipoleCommand::zero(Status::RATE_INVALID);
    }
    // Straight-line kernels (math::lin3) for the M4F: nalgebra's element loops cost ~8 instructions each.
    let mut tau = lin3::scale(
        &lin3::sub(&input.omega_ib_b, &cfg.omega_ref_b_rad_s),
        -cfg.k_n_j_nms,
    );
    let mut status = Status::OK;
    let s = &input.sun_b;
    let s2 = lin3::norm_sq(s);
    if input.sun_valid && all_finite(s) && s2 >= T::lit(0.9) && s2 <= T::lit(1.1) {
        let a = &cfg.axis_b;
        let s_perp = lin3::axpy(s, -lin3::dot(s, a), a);
        tau = lin3::axpy(&tau, cfg.kp_h_nm, &s_perp);
    } else {
        status |= Status::SUN_INVALID;
    }
    let tau = inertia_weighted_realizable(&cfg.inertia_norm, &tau, &input.mag.b_field_b_t);
    let mut cmd = allocate(&cfg.alloc, &tau, &input.mag);
    cmd.status |= status;
    cmd
}

/// The torque ⟂ `B` closest to `tau` in the angular-acceleration metric `|J⁻¹(v − τ)|`:
/// `v = τ − J²B (τ·B)/(BᵀJ²B)` with `J` normalised to its largest moment (`inertia_norm`, each in
/// `(0, 1]`). Returns `tau` unchanged for a zero or non-finite field (the allocation then reports it).
///
/// The cross-product allocation alone realizes `τ − B̂(τ·B̂)`, whose error along `B̂` has a component on the
/// minor axis of the same size as on the others; on a prolate 3U (`J_x = J_t/5`) that error, divided by the
/// small `J_x`, is the largest angular acceleration the law produces and pumps the minor-axis rate that
/// `τ_spin` is trying to remove. Weighting by `J⁻¹` moves the unavoidable error onto the large moments.
///
/// ```
/// use adcs_core::control::safe_sun_spin::inertia_weighted_realizable;
/// use nalgebra::Vector3;
/// let j = Vector3::new(0.2_f64, 1.0, 1.0);
/// let b = Vector3::new(1.0, 1.0, 0.0);
/// let v = inertia_weighted_realizable(&j, &Vector3::new(0.0, 1.0, 0.0), &b);
/// assert!(v.dot(&b).abs() < 1e-15);                 // realizable
/// assert!(v.x.abs() < 0.05 * v.y.abs().max(1.0));   // little error on the minor axis
/// ```
#[inline]
pub fn inertia_weighted_realizable<T: Real>(
    inertia_norm: &Vector3<T>,
    tau: &Vector3<T>,
    b_field_b_t: &Vector3<T>,
) -> Vector3<T> {
    let Some(b) = crate::math::vector::normalize(b_field_b_t, T::zero()) else {
        return *tau;
    };
    let j2b = lin3::cmul(&lin3::cmul(inertia_norm, inertia_norm), &b);
    // BᵀJ²B ≥ j_min² > 0 for a unit B.
    let den = lin3::dot(&j2b, &b);
    if !den.is_finite() || den <= T::zero() || !all_finite(tau) {
        return *tau;
    }
    lin3::axpy(tau, -(lin3::dot(tau, &b) / den), &j2b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::dipole::realized_torque;
    use crate::actuation::dipole::tests::{v3, within};
    use crate::control::testkit::{ORBIT_RATE, dipole_field_i, rk4_rigid};
    use nalgebra::{Matrix3, UnitQuaternion};
    use proptest::prelude::*;

    /// Returns (angle axis–Sun in deg, spin rate, transverse rate) after `orbits` from a tumble.
    fn run(orbits: f64, eclipse: bool) -> (f64, f64, f64) {
        run_with(
            Vector3::new(0.02, 0.03, 0.045),
            orbits,
            eclipse,
            Vector3::zeros(),
        )
    }

    /// As `run`, with inertia `jv` and a body-fixed residual dipole `residual_b_am2` (torque `m × B`).
    fn run_with(
        jv: Vector3<f64>,
        orbits: f64,
        eclipse: bool,
        residual_b_am2: Vector3<f64>,
    ) -> (f64, f64, f64) {
        let j = Matrix3::from_diagonal(&jv);
        let cfg = SafeSunSpinConfig::new(SafeSunSpinParams {
            inertia_diag_kgm2: jv,
            spin_axis: Axis::Z,
            spin_rate_rad_s: 0.05,
            k_n_per_s: 5e-3,
            k_p_per_s: 5e-4,
            alloc: DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap(),
        })
        .unwrap();
        let s_i = Vector3::new(1.0, 2.0, 0.5).normalize();
        let incl = 60f64.to_radians();
        let mut q = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -2.0, 1.0));
        let mut w = Vector3::new(0.1, -0.08, 0.06);
        let dt = 1.0;
        let period = 2.0 * core::f64::consts::PI / ORBIT_RATE;
        let n = (orbits * period / dt) as usize;
        for i in 0..n {
            let t = i as f64 * dt;
            let b_b = q.inverse_transform_vector(&dipole_field_i(t, incl));
            // Eclipse: 35 % of each orbit without Sun.
            let lit = !eclipse || (t % period) < 0.65 * period;
            let c = step(
                &cfg,
                &SafeSunSpinInput {
                    omega_ib_b: w,
                    rate_valid: true,
                    sun_b: q.inverse_transform_vector(&s_i),
                    sun_valid: lit,
                    mag: MagSample {
                        b_field_b_t: b_b,
                        valid: true,
                    },
                },
            );
            rk4_rigid(
                &j,
                &mut q,
                &mut w,
                &realized_torque(&(c.dipole_b_am2 + residual_b_am2), &b_b),
                dt,
            );
        }
        let axis_i = q * Vector3::z();
        (
            axis_i.dot(&s_i).clamp(-1.0, 1.0).acos().to_degrees(),
            w.z,
            (w.x * w.x + w.y * w.y).sqrt(),
        )
    }

    #[test]
    fn tumble_to_sun_pointed_major_axis_spin() {
        // From a ~8°/s tumble with the major axis far off the Sun, 0.2 A·m² rods, 60° orbit: after 8 orbits
        // the major axis must be within 1° of the Sun, spin within 1 % of 0.05 rad/s, transverse rate below
        // 5e-4 rad/s (1 % of spin). Measured: 0.001°, 0.05000 rad/s, 2e-8 rad/s; the bounds leave room for
        // other step sizes, and a sign error in τ_prec (axis driven to the anti-Sun) or τ_spin (spin-up
        // without bound) fails them by orders of magnitude.
        let (ang, spin, trans) = run(8.0, false);
        eprintln!("safe spin: axis-Sun {ang:.3} deg, spin {spin:.5} rad/s, transverse {trans:.2e}");
        assert!(ang < 1.0, "axis–Sun angle {ang}°");
        assert!((spin - 0.05).abs() < 0.01 * 0.05, "spin {spin}");
        assert!(trans < 5e-4, "transverse {trans}");
        // With 35 % eclipse per orbit the mode still converges (slower, the law acts only while lit): within
        // 2° after 8 orbits, twice the sunlit bound.
        let (ang_e, spin_e, _) = run(8.0, true);
        eprintln!("safe spin with eclipses: axis-Sun {ang_e:.3} deg, spin {spin_e:.5}");
        assert!(ang_e < 2.0 && (spin_e - 0.05).abs() < 0.01 * 0.05);
    }

    #[test]
    fn prolate_3u_with_equal_transverse_moments_settles() {
        // Seed A's 3U, J = (0.005, 0.025, 0.025): the minor axis is 5× lighter and the spin axis z is only
        // neutrally distinguished from y. Without disturbance: same bounds as the asymmetric body above
        // (axis within 1° of the Sun, spin within 1 %, transverse below 1 % of spin) after 8 orbits with
        // eclipses.
        let j3u = Vector3::new(0.005, 0.025, 0.025);
        let (ang, spin, trans) = run_with(j3u, 8.0, true, Vector3::zeros());
        eprintln!(
            "3U safe spin: axis-Sun {ang:.3} deg, spin {spin:.5} rad/s, transverse {trans:.2e}"
        );
        assert!(ang < 1.0, "axis–Sun angle {ang}°");
        assert!((spin - 0.05).abs() < 0.01 * 0.05, "spin {spin}");
        assert!(trans < 5e-4, "transverse {trans}");
        // With the detumble-3u scenario's residual dipole (1e-3 A·m² per axis) the minor-axis rate it
        // sustains, ≈ d/(k_n J_a), feeds the transverse rate (module NOTE); the axis must stay within 6°
        // of the Sun. Measured 2.1°; the earlier momentum-error form `−k_n (Jω − Ha)` gives 21° here (and
        // 30–50° of wander in the simulator's closed loop).
        let (ang_d, spin_d, _) = run_with(j3u, 8.0, true, Vector3::repeat(1e-3));
        eprintln!("3U safe spin, residual dipole: axis-Sun {ang_d:.3} deg, spin {spin_d:.5} rad/s");
        assert!(ang_d < 6.0, "axis–Sun angle with residual dipole {ang_d}°");
    }

    #[test]
    fn weighted_projection_is_realizable_and_optimal() {
        // Literal case: J = (0.2, 1, 1) (normalised), B̂ = (1, 1, 0)/√2, τ = (0, 1, 0).
        // v = τ − J²B̂ (τ·B̂)/(B̂ᵀJ²B̂) = (0,1,0) − (0.04, 1, 0)/1.04 = (−0.03846, 0.03846, 0).
        let j = Vector3::new(0.2_f64, 1.0, 1.0);
        let b = Vector3::new(1.0, 1.0, 0.0) * 3e-5;
        let tau = Vector3::new(0.0, 1.0, 0.0);
        let v = inertia_weighted_realizable(&j, &tau, &b);
        // Tolerance 1e-12: a handful of f64 operations on O(1) numbers.
        assert!((v - Vector3::new(-0.04 / 1.04, 0.04 / 1.04, 0.0)).norm() < 1e-12);
        assert!(v.dot(&b).abs() < 1e-20);
        // Optimal in |J⁻¹(v − τ)|: every other realizable torque v + ε u (u ⟂ B) is farther.
        let cost = |x: &Vector3<f64>| (x - tau).component_div(&j).norm();
        for u in [
            Vector3::z(),
            Vector3::new(1.0, -1.0, 0.0),
            Vector3::new(1.0, -1.0, 3.0),
        ] {
            for e in [-1e-3, 1e-3] {
                assert!(cost(&(v + u * e)) > cost(&v));
            }
        }
        // The plain projection has the larger minor-axis error: |v_x| = 0.5 there, 0.038 here.
        let plain = tau - b * (tau.dot(&b) / b.norm_squared());
        assert!(plain.x.abs() > 10.0 * v.x.abs());
        // Isotropic body: identical to the plain projection.
        let iso = inertia_weighted_realizable(&Vector3::repeat(1.0), &tau, &b);
        assert!((iso - plain).norm() < 1e-15);
        // Degenerate field: τ unchanged (the allocation reports the field).
        assert_eq!(
            inertia_weighted_realizable(&j, &tau, &Vector3::zeros()),
            tau
        );
        assert_eq!(
            inertia_weighted_realizable(&j, &tau, &Vector3::new(f64::NAN, 0.0, 0.0)),
            tau
        );
        // f32 within 1e-6 of f64 (a few operations at ε = 1.2e-7).
        let v32 = inertia_weighted_realizable(&j.cast::<f32>(), &tau.cast(), &b.cast());
        assert!((v32.cast::<f64>() - v).norm() < 1e-6);
    }

    #[test]
    fn precession_torque_direction() {
        // Spinning exactly at ω_s about z, Sun along x: τ must be +k_p H x̂ (moves h toward x̂), and the
        // dipole realizes its part ⟂ B exactly (to 1e-18 N·m).
        let jv = Vector3::new(0.02_f64, 0.03, 0.04);
        let cfg = SafeSunSpinConfig::new(SafeSunSpinParams {
            inertia_diag_kgm2: jv,
            spin_axis: Axis::Z,
            spin_rate_rad_s: 0.05,
            k_n_per_s: 5e-3,
            k_p_per_s: 5e-4,
            alloc: DipoleConfig::new(Vector3::repeat(100.0), 1e-7).unwrap(),
        })
        .unwrap();
        let b = Vector3::new(0.0, 3e-5, 1e-5);
        let c = step(
            &cfg,
            &SafeSunSpinInput {
                omega_ib_b: Vector3::new(0.0, 0.0, 0.05),
                rate_valid: true,
                sun_b: Vector3::x(),
                sun_valid: true,
                mag: MagSample {
                    b_field_b_t: b,
                    valid: true,
                },
            },
        );
        let tau = Vector3::new(5e-4 * 0.04 * 0.05, 0.0, 0.0);
        // τ has no component along B here, so the weighted projection leaves it unchanged.
        let expect = tau - b * (tau.dot(&b) / b.norm_squared());
        assert!((realized_torque(&c.dipole_b_am2, &b) - expect).norm() < 1e-18);
    }

    #[test]
    fn invalid_inputs_and_f32() {
        let a64 = DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap();
        let cfg = SafeSunSpinConfig::new(SafeSunSpinParams {
            inertia_diag_kgm2: Vector3::new(0.02, 0.03, 0.04),
            spin_axis: Axis::Z,
            spin_rate_rad_s: 0.05,
            k_n_per_s: 5e-3,
            k_p_per_s: 5e-4,
            alloc: a64,
        })
        .unwrap();
        let mut i = SafeSunSpinInput {
            omega_ib_b: Vector3::new(0.01, -0.02, 0.03),
            rate_valid: true,
            sun_b: Vector3::new(0.6, 0.0, 0.8),
            sun_valid: true,
            mag: MagSample {
                b_field_b_t: Vector3::new(1e-5, 3e-5, -1e-5),
                valid: true,
            },
        };
        let c32 = SafeSunSpinConfig::new(SafeSunSpinParams {
            inertia_diag_kgm2: Vector3::new(0.02_f32, 0.03, 0.04),
            spin_axis: Axis::Z,
            spin_rate_rad_s: 0.05,
            k_n_per_s: 5e-3,
            k_p_per_s: 5e-4,
            alloc: DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap(),
        })
        .unwrap();
        let a = step(&cfg, &i).dipole_b_am2;
        let b = step(
            &c32,
            &SafeSunSpinInput {
                omega_ib_b: i.omega_ib_b.cast(),
                rate_valid: true,
                sun_b: i.sun_b.cast(),
                sun_valid: true,
                mag: MagSample {
                    b_field_b_t: i.mag.b_field_b_t.cast(),
                    valid: true,
                },
            },
        )
        .dipole_b_am2;
        // f32 within 1e-5 relative (≈20 operations at ε = 1.2e-7, mild cancellation).
        assert!((a - b.cast::<f64>()).norm() < 1e-5 * a.norm());
        i.sun_valid = false;
        let e = step(&cfg, &i);
        assert!(e.status.contains(Status::SUN_INVALID) && !e.status.contains(Status::ZEROED));
        i.rate_valid = false;
        assert!(
            step(&cfg, &i)
                .status
                .contains(Status::RATE_INVALID | Status::ZEROED)
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_finite_and_limited(w in v3(), s in v3(), b in v3(), flags in any::<[bool; 3]>()) {
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = SafeSunSpinConfig::new(SafeSunSpinParams { inertia_diag_kgm2: Vector3::new(0.02_f32, 0.03, 0.045), spin_axis: Axis::Z, spin_rate_rad_s: 0.05, k_n_per_s: 5e-3, k_p_per_s: 5e-4, alloc: DipoleConfig::new(lim, 1e-7).unwrap() }).unwrap();
            let c = step(&cfg, &SafeSunSpinInput { omega_ib_b: w, rate_valid: flags[0], sun_b: s,
                sun_valid: flags[1], mag: MagSample { b_field_b_t: b, valid: flags[2] } });
            prop_assert!(within(&c.dipole_b_am2, &lim));
            if !(flags[0] && flags[2]) { prop_assert!(c.dipole_b_am2 == Vector3::zeros()); }
        }
    }
}
