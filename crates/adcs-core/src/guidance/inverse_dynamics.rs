//! Implements the control torque of seed A eq. (9), the inverse problem of dynamics, in the form (A-d3) of
//! DIGEST A.11, and the onboard model of seed A's gravity-gradient (A-u2) and box aerodynamic (A-u3)
//! torques with the projected area of seed A eq. (1).
//!
//! (A-d3): `M = J (ω̇_rel + ω_orb × ω_rel) + ω × Jω − M_dist(q_p)`, with
//! * `ω_rel`, `ω̇_rel` the program rate and acceleration relative to the orbital frame (body axes,
//!   [`ProgramPoint`]);
//! * `ω_orb = A(q_p) ω°_orb`, the orbital frame's angular velocity in body axes, `ω°_orb = (0, ω₀, 0)` in
//!   orbital axes (DIGEST A.3 recommended axes: X along the velocity, Z radial up, Y = Z × X along the orbit
//!   normal, so the frame turns by +ω₀ about Y);
//! * `ω̇_orb = ω_orb × ω_rel` (the body-axis derivative of those components, not zero on a circular orbit);
//! * `ω = ω_rel + ω_orb` the absolute body rate of seed A eq. (2).
//!
//! NOTE: the sign of `ω°_orb` matters: DIGEST A.11 reports a 55° miss of the 120° example when it is
//! flipped inside (9) alone. The frame convention above is the one of `adcs-core` (crate docs, `_o`).
//!
//! The external torques to compensate come through [`DisturbanceModel`], which the caller implements: the
//! simulator can pass its truth models, a flight build its onboard estimate ([`GgAeroModel`]) or
//! [`NoDisturbance`]. They are evaluated on the program attitude `q_p`, as in seed A.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::guidance::quintic::ProgramPoint;
use crate::math::dcm;
use crate::math::lin3::{add, cmul, cross, scale, sub};
use crate::math::vector::all_finite;
use nalgebra::{UnitQuaternion, Vector3};

/// A model of the external torques the inverse dynamics compensates (seed A's `M_a + M_gr`).
pub trait DisturbanceModel<T: Real> {
    /// Modelled external torque in body axes (N·m) at attitude `q_ob` (body → orbital), body rate relative
    /// to the orbital frame `omega_rel_b` (rad/s) and time `t_s` since the manoeuvre start.
    ///
    /// ```
    /// use adcs_core::guidance::inverse_dynamics::{DisturbanceModel, NoDisturbance};
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let m = NoDisturbance.torque_b(&UnitQuaternion::<f64>::identity(), &Vector3::zeros(), 0.0);
    /// assert_eq!(m, Vector3::zeros());
    /// ```
    fn torque_b(&self, q_ob: &UnitQuaternion<T>, omega_rel_b: &Vector3<T>, t_s: T) -> Vector3<T>;
}

/// No external torque modelled (compensation off).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoDisturbance;

impl<T: Real> DisturbanceModel<T> for NoDisturbance {
    fn torque_b(
        &self,
        _q_ob: &UnitQuaternion<T>,
        _omega_rel_b: &Vector3<T>,
        _t_s: T,
    ) -> Vector3<T> {
        Vector3::zeros()
    }
}

/// Onboard model of seed A's gravity-gradient (A-u2) and aerodynamic (A-u3) torques on a circular orbit.
///
/// * Gravity gradient, vector form of (A-u2): `M_gr = 3ω₀² ê_r × (J ê_r)`, `3μ/r³ = 3ω₀²` on a circular
///   orbit, `ê_r = (b13, b23, b33)` the radial direction in body axes.
/// * Aerodynamics, vector form of (A-u3): `M_a = −c₀ q S_x S̃ (r_d × v̂)`, `v̂ = (b11, b21, b31)`, and
///   `S̃ = |b11| + (l_x/l_y)|b21| + (l_x/l_z)|b31|`, which is seed A eq. (1) in direction cosines
///   (DIGEST A.4 digest note).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GgAeroModel<T: Real> {
    inertia_kgm2: Vector3<T>,
    gg_coeff: T,
    drag_force_n: T,
    lx_over_ly: T,
    lx_over_lz: T,
    cop_offset_b_m: Vector3<T>,
}

/// The named parameters of a [`GgAeroModel`] (seed A (A-u2), (A-u3), (A-u4) notation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GgAeroParams<T: nalgebra::Scalar> {
    /// Principal moments of inertia `(J_x, J_y, J_z)`, kg·m², each `> 0`.
    pub inertia_kgm2: Vector3<T>,
    /// Orbit rate `ω₀`, rad/s, `≥ 0` (circular orbit, `ω₀² = μ/r³`), with `3ω₀²` finite.
    pub orbit_rate_rad_s: T,
    /// Drag force `c₀ q S_x`, N, `≥ 0` (seed A (A-u4): `c₀ = 2.2`, `q = ρV²/2`, `S_x = l_y l_z`).
    pub drag_force_n: T,
    /// Side-face to end-face area ratio `l_x/l_y`, `> 0` (3 for a 3U).
    pub lx_over_ly: T,
    /// Side-face to end-face area ratio `l_x/l_z`, `> 0` (3 for a 3U).
    pub lx_over_lz: T,
    /// Centre of pressure relative to the centre of mass `(x_d, y_d, z_d)`, body axes, m, finite.
    pub cop_offset_b_m: Vector3<T>,
}

impl<T: Real> GgAeroModel<T> {
    /// Validates the model: the fields of [`GgAeroParams`], each in its documented range.
    ///
    /// ```
    /// use adcs_core::guidance::inverse_dynamics::{GgAeroModel, GgAeroParams};
    /// use adcs_core::ConfigError;
    /// use nalgebra::Vector3;
    /// // Seed A's 3U: J = (0.005, 0.025, 0.025) kg·m², ω₀ = 1.13e-3 rad/s, c₀qS_x = 1.9e-6 N (DIGEST A.4).
    /// let p = GgAeroParams { inertia_kgm2: Vector3::new(0.005_f64, 0.025, 0.025),
    ///     orbit_rate_rad_s: 1.13e-3, drag_force_n: 1.9e-6, lx_over_ly: 3.0, lx_over_lz: 3.0,
    ///     cop_offset_b_m: Vector3::new(-0.01, 0.0, 0.0) };
    /// assert!(GgAeroModel::new(p).is_ok());
    /// assert_eq!(GgAeroModel::new(GgAeroParams { inertia_kgm2: Vector3::new(0.0, 1.0, 1.0), ..p }),
    ///     Err(ConfigError::OutOfRange { field: "inertia_kgm2", allowed: "(0, inf)" }));
    /// ```
    pub fn new(p: GgAeroParams<T>) -> Result<Self, ConfigError> {
        let GgAeroParams {
            inertia_kgm2,
            orbit_rate_rad_s,
            drag_force_n,
            lx_over_ly,
            lx_over_lz,
            cop_offset_b_m,
        } = p;
        check::positive3(&inertia_kgm2, "inertia_kgm2")?;
        let w0 = check::non_negative(orbit_rate_rad_s, "orbit_rate_rad_s")?;
        check::non_negative(drag_force_n, "drag_force_n")?;
        check::positive(lx_over_ly, "lx_over_ly")?;
        check::positive(lx_over_lz, "lx_over_lz")?;
        if !all_finite(&cop_offset_b_m) {
            return Err(ConfigError::NonFinite("cop_offset_b_m"));
        }
        let gg_coeff = check::finite(T::lit(3.0) * w0 * w0, "orbit_rate_rad_s")?;
        Ok(Self {
            inertia_kgm2,
            gg_coeff,
            drag_force_n,
            lx_over_ly,
            lx_over_lz,
            cop_offset_b_m,
        })
    }

    /// Gravity-gradient torque (A-u2) in body axes (N·m).
    ///
    /// ```
    /// use adcs_core::guidance::inverse_dynamics::{GgAeroModel, GgAeroParams};
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let m = GgAeroModel::new(GgAeroParams { inertia_kgm2: Vector3::new(1.0_f64, 2.0, 3.0),
    ///     orbit_rate_rad_s: 1e-3, drag_force_n: 0.0, lx_over_ly: 1.0, lx_over_lz: 1.0,
    ///     cop_offset_b_m: Vector3::zeros() }).unwrap();
    /// // Principal axes aligned with the orbital frame: no gravity-gradient torque.
    /// assert!(m.gravity_gradient_b(&UnitQuaternion::identity()).norm() < 1e-20);
    /// ```
    pub fn gravity_gradient_b(&self, q_ob: &UnitQuaternion<T>) -> Vector3<T> {
        let r = dcm::from_quat(q_ob);
        let e_r = Vector3::new(r.m31, r.m32, r.m33);
        scale(&cross(&e_r, &cmul(&self.inertia_kgm2, &e_r)), self.gg_coeff)
    }

    /// Aerodynamic torque (A-u3) with the projected area of eq. (1), body axes (N·m).
    ///
    /// ```
    /// use adcs_core::guidance::inverse_dynamics::{GgAeroModel, GgAeroParams};
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let m = GgAeroModel::new(GgAeroParams { inertia_kgm2: Vector3::new(1.0_f64, 1.0, 1.0),
    ///     orbit_rate_rad_s: 0.0, drag_force_n: 2.0, lx_over_ly: 3.0, lx_over_lz: 3.0,
    ///     cop_offset_b_m: Vector3::new(0.0, 0.0, 0.1) }).unwrap();
    /// // Flow along body x (S̃ = 1), CoP 0.1 m along z: M = −2·1·(r_d × x̂) = (0, −0.2, 0).
    /// assert!((m.aero_b(&UnitQuaternion::identity()) - Vector3::new(0.0, -0.2, 0.0)).norm() < 1e-15);
    /// ```
    pub fn aero_b(&self, q_ob: &UnitQuaternion<T>) -> Vector3<T> {
        let r = dcm::from_quat(q_ob);
        let v = Vector3::new(r.m11, r.m12, r.m13);
        let s_tilde = v.x.abs() + self.lx_over_ly * v.y.abs() + self.lx_over_lz * v.z.abs();
        scale(
            &cross(&self.cop_offset_b_m, &v),
            -self.drag_force_n * s_tilde,
        )
    }
}

impl<T: Real> DisturbanceModel<T> for GgAeroModel<T> {
    fn torque_b(&self, q_ob: &UnitQuaternion<T>, _omega_rel_b: &Vector3<T>, _t_s: T) -> Vector3<T> {
        // One DCM for both torques (straight-line lin3 kernels, the same expressions as nalgebra's).
        let r = dcm::from_quat(q_ob);
        let e_r = Vector3::new(r.m31, r.m32, r.m33);
        let v = Vector3::new(r.m11, r.m12, r.m13);
        let gg = scale(&cross(&e_r, &cmul(&self.inertia_kgm2, &e_r)), self.gg_coeff);
        let s_tilde = v.x.abs() + self.lx_over_ly * v.y.abs() + self.lx_over_lz * v.z.abs();
        add(
            &gg,
            &scale(
                &cross(&self.cop_offset_b_m, &v),
                -self.drag_force_n * s_tilde,
            ),
        )
    }
}

/// Configuration of the inverse dynamics: the onboard inertia and the orbit rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseDynamicsConfig<T: Real> {
    inertia_kgm2: Vector3<T>,
    orbit_rate_rad_s: T,
}

impl<T: Real> InverseDynamicsConfig<T> {
    /// `inertia_kgm2`: principal moments (each > 0, satisfying the triangle inequality
    /// `J_i ≤ J_j + J_k`); `orbit_rate_rad_s`: ω₀ ≥ 0.
    ///
    /// ```
    /// use adcs_core::guidance::inverse_dynamics::InverseDynamicsConfig;
    /// use nalgebra::Vector3;
    /// assert!(InverseDynamicsConfig::new(Vector3::new(0.005_f32, 0.025, 0.025), 1.13e-3).is_ok());
    /// assert!(InverseDynamicsConfig::new(Vector3::new(1.0_f32, 1.0, 3.0), 1e-3).is_err());
    /// ```
    pub fn new(inertia_kgm2: Vector3<T>, orbit_rate_rad_s: T) -> Result<Self, ConfigError> {
        check::positive3(&inertia_kgm2, "inertia_kgm2")?;
        let j = inertia_kgm2;
        if j.x > j.y + j.z || j.y > j.x + j.z || j.z > j.x + j.y {
            return Err(ConfigError::Inconsistent(
                "inertia_kgm2 violates the triangle inequality J_i <= J_j + J_k",
            ));
        }
        let orbit_rate_rad_s = check::non_negative(orbit_rate_rad_s, "orbit_rate_rad_s")?;
        Ok(Self {
            inertia_kgm2,
            orbit_rate_rad_s,
        })
    }

    /// Principal moments of inertia (kg·m²).
    ///
    /// ```
    /// use adcs_core::guidance::inverse_dynamics::InverseDynamicsConfig;
    /// use nalgebra::Vector3;
    /// use adcs_core::ConfigError;
    /// // A non-positive moment is refused under this field's name.
    /// assert_eq!(InverseDynamicsConfig::new(Vector3::new(1.0_f64, -2.0, 2.0), 0.0),
    ///     Err(ConfigError::OutOfRange { field: "inertia_kgm2", allowed: "(0, inf)" }));
    /// ```
    pub fn inertia_kgm2(&self) -> Vector3<T> {
        self.inertia_kgm2
    }

    /// Orbit rate ω₀ (rad/s).
    ///
    /// ```
    /// use adcs_core::guidance::inverse_dynamics::InverseDynamicsConfig;
    /// use nalgebra::Vector3;
    /// use adcs_core::ConfigError;
    /// // A negative orbit rate is refused under this field's name.
    /// assert_eq!(InverseDynamicsConfig::new(Vector3::new(1.0_f64, 2.0, 2.0), -1e-3),
    ///     Err(ConfigError::OutOfRange { field: "orbit_rate_rad_s", allowed: "[0, inf)" }));
    /// ```
    pub fn orbit_rate_rad_s(&self) -> T {
        self.orbit_rate_rad_s
    }
}

/// Orbital-frame angular velocity in body axes, `A(q_ob) (0, ω₀, 0)`: ω₀ times the orbit normal `Y_o` in
/// body components (the second column of seed A's `b`, i.e. the second row of `R(q_ob)`).
///
/// ```
/// use adcs_core::guidance::inverse_dynamics::orbit_rate_b;
/// use adcs_core::math::quat;
/// // Body rotated +90° about orbital Z: body x points along orbital Y, so ω_orb is along body +x.
/// let w = orbit_rate_b(&quat::elementary_z(core::f64::consts::FRAC_PI_2), 2.0);
/// assert!((w.x - 2.0).abs() < 1e-15 && w.y.abs() < 1e-15);
/// ```
#[inline]
pub fn orbit_rate_b<T: Real>(q_ob: &UnitQuaternion<T>, orbit_rate_rad_s: T) -> Vector3<T> {
    let (q0, q1, q2, q3) = (q_ob.w, q_ob.i, q_ob.j, q_ob.k);
    let two = T::lit(2.0);
    scale(
        &Vector3::new(
            two * (q1 * q2 + q0 * q3),
            q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3,
            two * (q2 * q3 - q0 * q1),
        ),
        orbit_rate_rad_s,
    )
}

/// Result of the inverse dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseDynamicsOutput<T: Real> {
    /// Control torque of eq. (9) / (A-d3), body axes (N·m), not saturated. Zero when `!valid`.
    pub torque_b_nm: Vector3<T>,
    /// The compensated external torque `M_a + M_gr` from the model (N·m).
    pub disturbance_b_nm: Vector3<T>,
    /// Absolute program rate `ω = ω_rel + ω_orb` (rad/s), the feedforward a tracking law needs.
    pub omega_ib_b: Vector3<T>,
    /// Absolute program acceleration `ω̇_rel + ω_orb × ω_rel` (rad/s²).
    pub omega_dot_ib_b: Vector3<T>,
    /// False when the program point or the model produced a non-finite value.
    pub valid: bool,
}

/// Torque (A-d3) along the program point `p` at time `t_s`, compensating `model`.
///
/// ```
/// use adcs_core::guidance::inverse_dynamics::{torque, InverseDynamicsConfig, NoDisturbance};
/// use adcs_core::guidance::quintic::ProgramPoint;
/// use nalgebra::{Quaternion, UnitQuaternion, Vector3};
/// let cfg = InverseDynamicsConfig::new(Vector3::new(1.0_f64, 2.0, 3.0), 0.0).unwrap();
/// let w = Vector3::new(0.1, 0.2, 0.3);
/// let p = ProgramPoint { q_ob: UnitQuaternion::identity(), qdot: Quaternion::from_imag(w * 0.5),
///     qddot: Quaternion::new(-0.25 * w.norm_squared(), 0.0, 0.0, 0.0),
///     omega_rel_b: w, omega_dot_rel_b: Vector3::zeros() };
/// let out = torque(&cfg, &NoDisturbance, &p, 0.0);
/// let jw = Vector3::new(0.1, 0.4, 0.9);
/// assert!((out.torque_b_nm - w.cross(&jw)).norm() < 1e-15);   // pure spin: ω × Jω
/// ```
pub fn torque<T: Real, D: DisturbanceModel<T>>(
    cfg: &InverseDynamicsConfig<T>,
    model: &D,
    p: &ProgramPoint<T>,
    t_s: T,
) -> InverseDynamicsOutput<T> {
    let j = cfg.inertia_kgm2;
    let w_rel = p.omega_rel_b;
    let w_orb = orbit_rate_b(&p.q_ob, cfg.orbit_rate_rad_s);
    let w = add(&w_rel, &w_orb);
    let w_dot = add(&p.omega_dot_rel_b, &cross(&w_orb, &w_rel));
    let dist = model.torque_b(&p.q_ob, &w_rel, t_s);
    // Straight-line lin3 kernels: the same expressions as nalgebra's operators, element loops avoided.
    let m = sub(&add(&cmul(&j, &w_dot), &cross(&w, &cmul(&j, &w))), &dist);
    let valid = all_finite(&m) && all_finite(&dist) && all_finite(&w) && all_finite(&w_dot);
    if valid {
        InverseDynamicsOutput {
            torque_b_nm: m,
            disturbance_b_nm: dist,
            omega_ib_b: w,
            omega_dot_ib_b: w_dot,
            valid,
        }
    } else {
        InverseDynamicsOutput {
            torque_b_nm: Vector3::zeros(),
            disturbance_b_nm: Vector3::zeros(),
            omega_ib_b: Vector3::zeros(),
            omega_dot_ib_b: Vector3::zeros(),
            valid,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::quintic::{BoundaryState, Quintic};
    use crate::math::angles_seed_a::SeedAAngles;
    use crate::math::quat;
    use nalgebra::Quaternion;
    use proptest::prelude::*;

    fn spin_point(w: Vector3<f64>, q: UnitQuaternion<f64>) -> ProgramPoint<f64> {
        let qd = quat::qdot(&q, &w);
        ProgramPoint {
            q_ob: q,
            qdot: qd,
            qddot: qd * Quaternion::from_imag(w) * 0.5,
            omega_rel_b: w,
            omega_dot_rel_b: Vector3::zeros(),
        }
    }

    #[test]
    fn pure_spin_is_gyroscopic_term() {
        // ω₀ = 0, no disturbance, constant ω: M = ω × Jω exactly. Literal: J = diag(0.005, 0.025, 0.025),
        // ω = (0.01, −0.02, 0.03), Jω = (5e-5, −5e-4, 7.5e-4). Tolerance 1e-20 N·m: rounding of 1e-6 values.
        let cfg = InverseDynamicsConfig::new(Vector3::new(0.005, 0.025, 0.025), 0.0).unwrap();
        let w = Vector3::new(0.01, -0.02, 0.03);
        // ω × Jω = (ωy Jz ωz − ωz Jy ωy, ωz Jx ωx − ωx Jz ωz, ωx Jy ωy − ωy Jx ωx)
        //        = (−1.5e-5 + 1.5e-5, 1.5e-6 − 7.5e-6, −5e-6 + 1e-6) = (0, −6e-6, −4e-6).
        let want = Vector3::new(0.0, -6e-6, -4e-6);
        let out = torque(
            &cfg,
            &NoDisturbance,
            &spin_point(w, quat::elementary_x(0.7)),
            3.0,
        );
        assert!(out.valid);
        assert!(
            (out.torque_b_nm - want).norm() < 1e-20,
            "{:?}",
            out.torque_b_nm
        );
    }

    #[test]
    fn orbit_rate_terms() {
        // Body at rest in the orbital frame (ω_rel = 0), orbital frame aligned: ω = (0, ω₀, 0), the
        // gyroscopic term ω × Jω = 0 for principal axes, no ω̇_orb: torque zero without disturbance.
        let cfg = InverseDynamicsConfig::new(Vector3::new(1.0, 2.0, 2.5), 1e-3).unwrap();
        let out = torque(
            &cfg,
            &NoDisturbance,
            &spin_point(Vector3::zeros(), UnitQuaternion::identity()),
            0.0,
        );
        assert!(out.torque_b_nm.norm() < 1e-20);
        assert!((out.omega_ib_b - Vector3::new(0.0, 1e-3, 0.0)).norm() < 1e-18);
        // Body attitude tilted 30° about x: ω_orb in body = A(q)(0, ω₀, 0) = ω₀(0, cos30°, −sin30°) and the
        // torque holding it at rest is ω × Jω = ω₀² (J_z − J_y) cos·(−sin) on x... check by formula.
        let q = quat::elementary_x(30f64.to_radians());
        let out = torque(&cfg, &NoDisturbance, &spin_point(Vector3::zeros(), q), 0.0);
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let w = Vector3::new(0.0, c, -s) * 1e-3;
        assert!((out.omega_ib_b - w).norm() < 1e-18);
        let want_x = w.y * 2.5 * w.z - w.z * 2.0 * w.y;
        assert!((out.torque_b_nm - Vector3::new(want_x, 0.0, 0.0)).norm() < 1e-20);
        // ω̇_orb = ω_orb × ω_rel enters with a relative rate: compare with a numerical derivative of the
        // body components of ω_orb along a constant-rate rotation (h = 1e-4 s, tolerance 1e-12).
        let w_rel = Vector3::new(0.02, -0.01, 0.03);
        let h = 1e-4;
        let mut qp = q;
        crate::math::propagate::propagate(&mut qp, &w_rel, h);
        let mut qm = q;
        crate::math::propagate::propagate(&mut qm, &w_rel, -h);
        let fd = (orbit_rate_b(&qp, 1e-3) - orbit_rate_b(&qm, 1e-3)) / (2.0 * h);
        let an = orbit_rate_b(&q, 1e-3).cross(&w_rel);
        assert!((fd - an).norm() < 1e-12, "{fd:?} {an:?}");
    }

    #[test]
    fn torque_reproduces_euler_equation() {
        // Forward check on a planned programme: J ω̇_abs + ω × Jω − M_dist = M with ω_abs = ω_rel + ω_orb
        // and ω̇_abs by central differences of ω_abs along the program (h = 1e-3 s; tolerance 1e-12 N·m
        // against torques ~1e-6).
        let j = Vector3::new(0.005, 0.025, 0.025);
        let cfg = InverseDynamicsConfig::new(j, 1.13e-3).unwrap();
        let model = GgAeroModel::new(GgAeroParams {
            inertia_kgm2: j,
            orbit_rate_rad_s: 1.13e-3,
            drag_force_n: 1.9e-6,
            lx_over_ly: 3.0,
            lx_over_lz: 3.0,
            cop_offset_b_m: Vector3::new(-0.01, 0.002, 0.003),
        })
        .unwrap();
        let qa = quat::from_wxyz(0.557, 0.663, 0.470, -0.171).unwrap();
        let qb = quat::from_wxyz(0.008, 0.003, 0.927, -0.375).unwrap();
        let p = Quintic::plan(
            &BoundaryState::at_rest(qa),
            &BoundaryState::at_rest(qb),
            0.0,
            300.0,
        )
        .unwrap();
        let h = 1e-3;
        for t in [10.0, 120.0, 250.0] {
            let abs = |t: f64| {
                let pt = p.evaluate(t).unwrap();
                pt.omega_rel_b + orbit_rate_b(&pt.q_ob, 1.13e-3)
            };
            let wd = (abs(t + h) - abs(t - h)) / (2.0 * h);
            let pt = p.evaluate(t).unwrap();
            let w = abs(t);
            let out = torque(&cfg, &model, &pt, t);
            let m = j.component_mul(&wd) + w.cross(&j.component_mul(&w))
                - model.torque_b(&pt.q_ob, &pt.omega_rel_b, t);
            assert!((out.torque_b_nm - m).norm() < 1e-12, "t {t}");
            assert!((out.omega_dot_ib_b - wd).norm() < 1e-9);
        }
    }

    #[test]
    fn gg_and_aero_match_component_forms() {
        // DIGEST Part E item 2: (A-u2), (A-u3) component forms with b from the seed A angles, and eq. (1)
        // for S̃. Literal attitude ψ = 30°, α = 60°, φ = 70° (example (10a)). Tolerance 1e-18 N·m (values
        // ~1e-7).
        let ang = SeedAAngles {
            psi: 30f64.to_radians(),
            alpha_n: 60f64.to_radians(),
            phi: 70f64.to_radians(),
        };
        let q = ang.to_quat();
        let b = ang.b_matrix();
        let (jx, jy, jz) = (0.005, 0.025, 0.025);
        let w0: f64 = 1.13e-3;
        let (f, kly, klz) = (1.9e-6, 3.0, 2.0);
        let rd = Vector3::new(-0.01, 0.002, 0.003);
        let m = GgAeroModel::new(GgAeroParams {
            inertia_kgm2: Vector3::new(jx, jy, jz),
            orbit_rate_rad_s: w0,
            drag_force_n: f,
            lx_over_ly: kly,
            lx_over_lz: klz,
            cop_offset_b_m: rd,
        })
        .unwrap();
        let k = 3.0 * w0 * w0;
        let gg = Vector3::new(
            k * (jz - jy) * b.m23 * b.m33,
            k * (jx - jz) * b.m33 * b.m13,
            k * (jy - jx) * b.m13 * b.m23,
        );
        assert!((m.gravity_gradient_b(&q) - gg).norm() < 1e-18);
        let (a, ph) = (ang.alpha_n, ang.phi);
        let s_tilde = a.cos().abs() + a.sin() * (kly * ph.sin().abs() + klz * ph.cos().abs());
        let c = -f * s_tilde;
        let aero = Vector3::new(
            c * (rd.y * b.m31 - rd.z * b.m21),
            c * (rd.z * b.m11 - rd.x * b.m31),
            c * (rd.x * b.m21 - rd.y * b.m11),
        );
        assert!((m.aero_b(&q) - aero).norm() < 1e-18);
        assert!((m.torque_b(&q, &Vector3::zeros(), 0.0) - gg - aero).norm() < 1e-18);
    }

    #[test]
    fn f32_within_tolerance_of_f64() {
        // f32 torque within 1e-5 relative of f64 (a few roundings on values O(1e-6) N·m).
        let j = Vector3::new(0.005, 0.025, 0.025);
        let qa = quat::from_wxyz(0.557, 0.663, 0.470, -0.171).unwrap();
        let qb = quat::from_wxyz(0.008, 0.003, 0.927, -0.375).unwrap();
        let p64 = Quintic::plan(
            &BoundaryState::at_rest(qa),
            &BoundaryState::at_rest(qb),
            0.0,
            300.0,
        )
        .unwrap();
        let p32 = Quintic::plan(
            &BoundaryState::at_rest(qa.cast::<f32>()),
            &BoundaryState::at_rest(qb.cast::<f32>()),
            0.0,
            300.0,
        )
        .unwrap();
        let c64 = InverseDynamicsConfig::new(j, 1.13e-3).unwrap();
        let c32 = InverseDynamicsConfig::new(j.cast::<f32>(), 1.13e-3).unwrap();
        let m64 = GgAeroModel::new(GgAeroParams {
            inertia_kgm2: j,
            orbit_rate_rad_s: 1.13e-3,
            drag_force_n: 1.9e-6,
            lx_over_ly: 3.0,
            lx_over_lz: 3.0,
            cop_offset_b_m: Vector3::new(-0.01, 0.0, 0.0),
        })
        .unwrap();
        let m32 = GgAeroModel::new(GgAeroParams {
            inertia_kgm2: j.cast::<f32>(),
            orbit_rate_rad_s: 1.13e-3,
            drag_force_n: 1.9e-6,
            lx_over_ly: 3.0,
            lx_over_lz: 3.0,
            cop_offset_b_m: Vector3::new(-0.01, 0.0, 0.0),
        })
        .unwrap();
        for t in [1.0, 75.0, 150.0, 225.0] {
            let a = torque(&c64, &m64, &p64.evaluate(t).unwrap(), t).torque_b_nm;
            let b = torque(&c32, &m32, &p32.evaluate(t as f32).unwrap(), t as f32).torque_b_nm;
            assert!((a - b.cast::<f64>()).norm() < 1e-5 * a.norm(), "t {t}");
        }
    }

    #[test]
    fn non_finite_point_gives_zero_and_invalid() {
        let cfg = InverseDynamicsConfig::new(Vector3::new(1.0_f32, 1.0, 1.0), 1e-3).unwrap();
        let mut p = ProgramPoint {
            q_ob: UnitQuaternion::identity(),
            qdot: Quaternion::identity(),
            qddot: Quaternion::identity(),
            omega_rel_b: Vector3::zeros(),
            omega_dot_rel_b: Vector3::zeros(),
        };
        p.omega_rel_b.y = f32::INFINITY;
        let out = torque(&cfg, &NoDisturbance, &p, 0.0);
        assert!(!out.valid && out.torque_b_nm == Vector3::zeros());
    }

    #[test]
    fn config_rejects_bad_fields() {
        assert_eq!(
            InverseDynamicsConfig::new(Vector3::new(1.0, 1.0, 1.0), -1.0_f64),
            Err(ConfigError::OutOfRange {
                field: "orbit_rate_rad_s",
                allowed: "[0, inf)"
            })
        );
        assert!(matches!(
            GgAeroModel::new(GgAeroParams {
                inertia_kgm2: Vector3::new(1.0, 1.0, 1.0),
                orbit_rate_rad_s: 0.0,
                drag_force_n: 0.0,
                lx_over_ly: 1.0,
                lx_over_lz: 1.0,
                cop_offset_b_m: Vector3::new(f64::NAN, 0.0, 0.0)
            }),
            Err(ConfigError::NonFinite("cop_offset_b_m"))
        ));
        assert!(
            GgAeroModel::new(GgAeroParams {
                inertia_kgm2: Vector3::new(1.0, 1.0, 1.0),
                orbit_rate_rad_s: 0.0,
                drag_force_n: -1.0,
                lx_over_ly: 1.0,
                lx_over_lz: 1.0,
                cop_offset_b_m: Vector3::zeros()
            })
            .is_err()
        );
    }

    proptest! {
        #[test]
        fn arbitrary_bits_finite_or_invalid(bits in prop::array::uniform16(any::<u32>())) {
            let f = |k: usize| f32::from_bits(bits.get(k).copied().unwrap_or(0));
            let cfg = InverseDynamicsConfig::new(Vector3::new(0.005_f32, 0.025, 0.025), 1.13e-3).unwrap();
            let model = GgAeroModel::new(GgAeroParams {
                inertia_kgm2: Vector3::new(0.005_f32, 0.025, 0.025),
                orbit_rate_rad_s: 1.13e-3,
                drag_force_n: 1.9e-6,
                lx_over_ly: 3.0,
                lx_over_lz: 3.0,
                cop_offset_b_m: Vector3::new(-0.01, 0.0, 0.0),
            }).unwrap();
            let p = ProgramPoint {
                q_ob: UnitQuaternion::new_unchecked(Quaternion::new(f(0), f(1), f(2), f(3))),
                qdot: Quaternion::new(f(4), f(5), f(6), f(7)),
                qddot: Quaternion::new(f(8), f(9), f(10), f(11)),
                omega_rel_b: Vector3::new(f(12), f(13), f(14)),
                omega_dot_rel_b: Vector3::new(f(15), f(0), f(1)),
            };
            let out = torque(&cfg, &model, &p, f(2));
            prop_assert!(all_finite(&out.torque_b_nm));
            prop_assert!(out.valid || out.torque_b_nm == Vector3::zeros());
        }
    }
}
