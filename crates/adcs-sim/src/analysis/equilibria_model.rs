//! The model whose relative equilibria seed A studies (DIGEST A.4–A.5): a rigid body, optionally with a
//! constant internal momentum `h` (gyrostat), on a circular orbit of radius `r`, under the gravity-gradient
//! torque [A-u2] and the box aerodynamic torque (1), [A-u3], [A-u4], with the body's motion written
//! relative to the orbital (trajectory) frame.
//!
//! Frames (DIGEST A.3): trajectory axes `X_k = v̂` (velocity), `Y_k = r̂ × v̂` (orbit normal, along the
//! orbital angular momentum), `Z_k = r̂` (up); the frame turns at `ω_orb = √(μ/r³)` about `Y_k`. The
//! attitude is `q_ob` (body → orbital components, seed A's quaternion (A-u0c)), the relative rate
//! `ω_r` (body axes), the absolute rate `ω = ω_r + ω_orb n̂_b` with `n̂_b` the body components of `Y_k`.
//! The flow speed is the circular speed `V = √(μ/r)` (atmosphere rotation neglected, as in [A-u4]).
//!
//! Equations (seed A eq. (2) in the rotating frame):
//! * `J ω̇ = M_gr + M_a − ω × (J ω + h)`;
//! * `ω̇_r = ω̇ + ω_r × (ω_orb n̂_b)` (since `d n̂_b/dt = −ω_r × n̂_b`);
//! * `q̇_ob = ½ q_ob ⊗ (0, ω_r)`.
//!
//! A relative equilibrium is an attitude with `ω_r = 0` and `ω̇_r = 0`, i.e. the torque balance
//! `M_gr + M_a − ω × (J ω + h) = 0` ([`RelativeModel::residual_b`]).
//!
//! The area ratio `S̃ = Σ k_i |v̂_i|` has kinks where a body component of `v̂` vanishes; equilibria such as
//! Table 4's lie on them. [`AreaSigns`] fixes the sign of each `|v̂_i|`, which makes the torque smooth, so
//! that the one-sided linearisations at a kink can be formed ([`super::equilibria_stability`]). With the
//! signs of `v̂` itself the torque equals [`BoxAero::torque_b`]; a test checks the residual against the
//! simulator's own [`crate::dynamics::derivative`].

use crate::dynamics::EARTH_MU_M3_S2;
use crate::torques::aero_box::BoxAero;
use crate::torques::gravity_gradient;
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Sign taken for each `|v̂_i|` in the projected-area ratio; `None` uses the signs of `v̂`.
pub type AreaSigns = Option<[f64; 3]>;

/// Validated model of the relative motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeModel {
    inertia_b: Matrix3<f64>,
    inertia_inv_b: Matrix3<f64>,
    h_internal_b: Vector3<f64>,
    aero: BoxAero,
    rho_kg_m3: f64,
    radius_m: f64,
    mu_m3_s2: f64,
    w_orb: f64,
    v_m_s: f64,
}

impl RelativeModel {
    /// Model with inertia `inertia_b_kgm2` (symmetric, positive definite), internal momentum
    /// `h_internal_b_nms`, box aerodynamics `aero`, density `rho_kg_m3` (≥ 0; 0 gives pure gravity
    /// gradient) on a circular orbit of radius `radius_m` about a body of parameter `mu_m3_s2`.
    ///
    /// ```
    /// use adcs_sim::analysis::equilibria_model::RelativeModel;
    /// use adcs_sim::torques::aero_box::BoxAero;
    /// use nalgebra::{Matrix3, Vector3};
    /// let aero = BoxAero::new(0.3, 0.1, 0.1, 2.2, Vector3::new(-0.01, 0.0, 0.0)).unwrap();
    /// let j = Matrix3::from_diagonal(&Vector3::new(0.005, 0.025, 0.025));
    /// let m = RelativeModel::new(j, Vector3::zeros(), aero, 1e-12, 6_778_137.0, 3.986_004_418e14).unwrap();
    /// assert!((m.w_orb_rad_s() - 1.1314e-3).abs() < 1e-7);
    /// assert!(RelativeModel::new(j, Vector3::zeros(), aero, -1.0, 6.8e6, 3.986e14).is_err());
    /// ```
    pub fn new(
        inertia_b_kgm2: Matrix3<f64>,
        h_internal_b_nms: Vector3<f64>,
        aero: BoxAero,
        rho_kg_m3: f64,
        radius_m: f64,
        mu_m3_s2: f64,
    ) -> Result<Self, ConfigError> {
        if !inertia_b_kgm2.iter().all(|x| x.is_finite()) {
            return Err(ConfigError::NonFinite("inertia_b_kgm2"));
        }
        if (inertia_b_kgm2 - inertia_b_kgm2.transpose()).norm() > 1e-12 * inertia_b_kgm2.norm() {
            return Err(ConfigError::OutOfRange {
                field: "inertia_b_kgm2",
                allowed: "symmetric",
            });
        }
        let inv =
            inertia_b_kgm2
                .cholesky()
                .map(|c| c.inverse())
                .ok_or(ConfigError::OutOfRange {
                    field: "inertia_b_kgm2",
                    allowed: "positive definite",
                })?;
        if !adcs_core::math::vector::all_finite(&h_internal_b_nms) {
            return Err(ConfigError::NonFinite("h_internal_b_nms"));
        }
        check::non_negative(rho_kg_m3, "rho_kg_m3")?;
        check::positive(radius_m, "radius_m")?;
        check::positive(mu_m3_s2, "mu_m3_s2")?;
        Ok(Self {
            inertia_b: inertia_b_kgm2,
            inertia_inv_b: inv,
            h_internal_b: h_internal_b_nms,
            aero,
            rho_kg_m3,
            radius_m,
            mu_m3_s2,
            w_orb: (mu_m3_s2 / radius_m.powi(3)).sqrt(),
            v_m_s: (mu_m3_s2 / radius_m).sqrt(),
        })
    }

    /// [`Self::new`] around the Earth (`μ` = [`EARTH_MU_M3_S2`]) at altitude `altitude_m` above a
    /// spherical Earth of radius [`crate::orbit::R_EARTH_M`].
    pub fn earth(
        inertia_b_kgm2: Matrix3<f64>,
        h_internal_b_nms: Vector3<f64>,
        aero: BoxAero,
        rho_kg_m3: f64,
        altitude_m: f64,
    ) -> Result<Self, ConfigError> {
        check::finite(altitude_m, "altitude_m")?;
        Self::new(
            inertia_b_kgm2,
            h_internal_b_nms,
            aero,
            rho_kg_m3,
            crate::orbit::R_EARTH_M + altitude_m,
            EARTH_MU_M3_S2,
        )
    }

    /// Orbital rate `ω_orb` (rad/s).
    pub fn w_orb_rad_s(&self) -> f64 {
        self.w_orb
    }

    /// Circular speed `V` (m/s).
    pub fn speed_m_s(&self) -> f64 {
        self.v_m_s
    }

    /// Orbit radius (m).
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// Gravitational parameter (m³/s²).
    pub fn mu_m3_s2(&self) -> f64 {
        self.mu_m3_s2
    }

    /// Density (kg/m³).
    pub fn rho_kg_m3(&self) -> f64 {
        self.rho_kg_m3
    }

    /// Inertia (kg·m²).
    pub fn inertia_b(&self) -> &Matrix3<f64> {
        &self.inertia_b
    }

    /// Internal momentum (N·m·s).
    pub fn h_internal_b(&self) -> &Vector3<f64> {
        &self.h_internal_b
    }

    /// The box.
    pub fn aero(&self) -> &BoxAero {
        &self.aero
    }

    /// Dynamic pressure `q = ½ρV²` (Pa).
    pub fn q_pa(&self) -> f64 {
        0.5 * self.rho_kg_m3 * self.v_m_s * self.v_m_s
    }

    /// Torque magnitude that makes residuals relative (N·m): the gyroscopic `ω² (Σ J_ii)`, the largest
    /// aerodynamic `c₀ q S_x (1 + l_x/l_y + l_x/l_z) |r_d|` and `ω |h|`.
    pub fn torque_scale_nm(&self) -> f64 {
        let a = &self.aero;
        self.w_orb * self.w_orb * self.inertia_b.trace()
            + a.c0
                * self.q_pa()
                * a.s_x_m2
                * (1.0 + a.lx_over_ly + a.lx_over_lz)
                * a.r_cp_b_m.norm()
            + self.w_orb * self.h_internal_b.norm()
    }

    /// Body components of the velocity direction `v̂`, of the orbit normal `n̂` and of the radial `r̂`.
    pub fn orbital_axes_b(
        q_ob: &UnitQuaternion<f64>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        (
            q_ob.inverse_transform_vector(&Vector3::x()),
            q_ob.inverse_transform_vector(&Vector3::y()),
            q_ob.inverse_transform_vector(&Vector3::z()),
        )
    }

    /// Environment torque `M_gr + M_a` (N·m, body axes) at attitude `q_ob`, with the area signs `signs`.
    pub fn torque_b(&self, q_ob: &UnitQuaternion<f64>, signs: AreaSigns) -> Vector3<f64> {
        let (v_hat, _, r_hat) = Self::orbital_axes_b(q_ob);
        let gg =
            gravity_gradient::torque_b(self.mu_m3_s2, &(r_hat * self.radius_m), &self.inertia_b);
        let ma = match signs {
            None => self.aero.torque_b(self.rho_kg_m3, &(v_hat * self.v_m_s)),
            Some(s) => {
                let a = &self.aero;
                let area =
                    s[0] * v_hat.x + a.lx_over_ly * s[1] * v_hat.y + a.lx_over_lz * s[2] * v_hat.z;
                let f = -v_hat * (a.c0 * self.q_pa() * a.s_x_m2 * area);
                a.r_cp_b_m.cross(&f)
            }
        };
        gg + ma
    }

    /// The relative-equilibrium residual `M_gr + M_a − ω × (J ω + h)` (N·m) at attitude `q_ob` with the
    /// body at rest in the orbital frame (`ω = ω_orb n̂_b`): `J ω̇` of the dynamics there.
    ///
    /// ```
    /// use adcs_sim::analysis::equilibria_model::RelativeModel;
    /// use adcs_sim::torques::aero_box::BoxAero;
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// let aero = BoxAero::new(0.3, 0.1, 0.1, 2.2, Vector3::new(-0.01, 0.0, 0.0)).unwrap();
    /// let j = Matrix3::from_diagonal(&Vector3::new(0.005, 0.025, 0.03));
    /// let m = RelativeModel::earth(j, Vector3::zeros(), aero, 1e-12, 400e3).unwrap();
    /// // Body axes along the orbital axes: every torque vanishes.
    /// assert!(m.residual_b(&UnitQuaternion::identity(), None).norm() < 1e-15 * m.torque_scale_nm());
    /// ```
    pub fn residual_b(&self, q_ob: &UnitQuaternion<f64>, signs: AreaSigns) -> Vector3<f64> {
        let (_, n_hat, _) = Self::orbital_axes_b(q_ob);
        let w = n_hat * self.w_orb;
        self.torque_b(q_ob, signs) - w.cross(&(self.inertia_b * w + self.h_internal_b))
    }

    /// Relative angular acceleration `ω̇_r` (rad/s², body axes) at attitude `q_ob` and relative rate
    /// `omega_r_b`.
    pub fn relative_accel_b(
        &self,
        q_ob: &UnitQuaternion<f64>,
        omega_r_b: &Vector3<f64>,
        signs: AreaSigns,
    ) -> Vector3<f64> {
        let (_, n_hat, _) = Self::orbital_axes_b(q_ob);
        let carried = n_hat * self.w_orb;
        let w = omega_r_b + carried;
        let rhs = self.torque_b(q_ob, signs) - w.cross(&(self.inertia_b * w + self.h_internal_b));
        self.inertia_inv_b * rhs + omega_r_b.cross(&carried)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{FnEnvironment, Inputs, Loads, Spacecraft, State, derivative};
    use crate::torques::aero_box::C0_SEED_A;
    use adcs_core::math::angles_seed_a::SeedAAngles;

    // The residual and the relative acceleration are the simulator's own dynamics: at random attitudes and
    // relative rates, `derivative` (gravity gradient + box aero as environment, body at r = (r, 0, 0),
    // v = (0, V, 0)) gives the same ω̇. Tolerance 1e-12 relative: the two evaluate the same formulas in a
    // different order.
    #[test]
    fn relative_accel_is_the_simulators_derivative() {
        let aero =
            BoxAero::new(0.3, 0.1, 0.2, C0_SEED_A, Vector3::new(-0.02, 0.004, -0.003)).unwrap();
        let j = Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, -0.002, 0.0, -0.002, 0.01);
        let h = Vector3::new(1e-4, -2e-5, 3e-5);
        let m = RelativeModel::earth(j, h, aero, 3e-12, 350e3).unwrap();
        let sc = Spacecraft::<0>::new(j, h, [], false).unwrap();
        let (r, v) = (m.radius_m(), m.speed_m_s());
        // Orbital axes in inertial: X_k = y_i, Y_k = z_i, Z_k = x_i.
        let q_io = UnitQuaternion::from_matrix(&Matrix3::from_columns(&[
            Vector3::y(),
            Vector3::z(),
            Vector3::x(),
        ]));
        for k in 0..20 {
            let t = k as f64;
            let q_ob = SeedAAngles {
                psi: 0.7 * t,
                alpha_n: (0.37 * t).sin().abs() * 3.0,
                phi: -1.3 * t,
            }
            .to_quat();
            let w_r = Vector3::new((0.5 * t).sin(), (0.9 * t).cos(), 0.3) * 1e-3;
            let (_, n_hat, _) = RelativeModel::orbital_axes_b(&q_ob);
            let x = State::<0>::at_rest(Vector3::new(r, 0.0, 0.0), Vector3::new(0.0, v, 0.0))
                .with_attitude(q_io * q_ob)
                .with_rate(w_r + n_hat * m.w_orb_rad_s());
            let rho = m.rho_kg_m3();
            let mut env = FnEnvironment(|_t: f64, x: &State<0>, _u: &Inputs<0>| Loads {
                torque_b_nm: gravity_gradient::torque_b(EARTH_MU_M3_S2, &x.to_body(&x.r_i_m), &j)
                    + aero.torque_b(rho, &x.to_body(&x.v_i_m_s)),
                accel_i_m_s2: Vector3::zeros(),
            });
            let d = derivative(&sc, &mut env, &x, &Inputs::default(), 0.0);
            let want = d.omega_ib_b + w_r.cross(&(n_hat * m.w_orb_rad_s()));
            let got = m.relative_accel_b(&q_ob, &w_r, None);
            assert!(
                (got - want).norm() <= 1e-12 * want.norm().max(1e-12),
                "{got} {want}"
            );
        }
    }

    #[test]
    fn sign_override_matches_the_box_where_the_signs_agree() {
        let aero =
            BoxAero::square(0.01, 3.0, C0_SEED_A, Vector3::new(-0.02, 0.002, 0.003)).unwrap();
        let j = Matrix3::from_diagonal(&Vector3::new(0.005, 0.025, 0.025));
        let m = RelativeModel::earth(j, Vector3::zeros(), aero, 1e-12, 400e3).unwrap();
        let q = SeedAAngles {
            psi: 0.4,
            alpha_n: 2.0,
            phi: 0.9,
        }
        .to_quat();
        let (v, _, _) = RelativeModel::orbital_axes_b(&q);
        let s = [v.x.signum(), v.y.signum(), v.z.signum()];
        let a = m.torque_b(&q, None);
        assert!((m.torque_b(&q, Some(s)) - a).norm() <= 1e-14 * a.norm());
    }
}
