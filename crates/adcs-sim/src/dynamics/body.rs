//! Spacecraft mass properties: inertia, a constant internal (gyrostatic) momentum, reaction wheels.
//!
//! `inertia_b_kgm2` is the total inertia about the centre of mass with every wheel counted as rigid. The
//! wheels' spin inertia `J_k` about their axes `a_k` enters through the reduced inertia
//! `I* = I − Σ J_k a_k a_kᵀ` (the inertia "seen" by the body when the wheel speeds relative to the body are
//! states), inverted once here.

use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::{Matrix3, Vector3};

/// One reaction wheel: physical parameters (the command limits live in
/// [`crate::actuators::reaction_wheel`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelParams {
    /// Spin axis, unit vector in body axes.
    pub axis_b: Vector3<f64>,
    /// Spin-axis inertia `J` of the rotor (kg·m²).
    pub inertia_kgm2: f64,
    /// Viscous friction coefficient `c_v` (N·m·s/rad): torque `−c_v Ω`.
    pub viscous_nms: f64,
    /// Coulomb friction magnitude `c_c` (N·m): torque `−c_c tanh(Ω/Ω_c)`.
    pub coulomb_nm: f64,
    /// Smoothing speed `Ω_c` of the Coulomb term (rad/s). NOTE: `sign(Ω)` is replaced by `tanh(Ω/Ω_c)` so
    /// that the right-hand side stays continuous and RK4 keeps its order through zero speed.
    pub coulomb_smoothing_rad_s: f64,
}

impl WheelParams {
    /// Frictionless wheel.
    ///
    /// ```
    /// use adcs_sim::dynamics::WheelParams;
    /// use nalgebra::Vector3;
    /// let w = WheelParams::ideal(Vector3::z(), 1e-5);
    /// assert_eq!(w.friction_nm(10.0), 0.0);
    /// ```
    pub fn ideal(axis_b: Vector3<f64>, inertia_kgm2: f64) -> Self {
        Self {
            axis_b,
            inertia_kgm2,
            viscous_nms: 0.0,
            coulomb_nm: 0.0,
            coulomb_smoothing_rad_s: 1.0,
        }
    }

    /// Friction torque on the rotor (N·m) at speed `omega_rad_s` relative to the body:
    /// `−c_v Ω − c_c tanh(Ω/Ω_c)`.
    ///
    /// ```
    /// use adcs_sim::dynamics::WheelParams;
    /// use nalgebra::Vector3;
    /// let w = WheelParams { viscous_nms: 1e-7, coulomb_nm: 1e-5, ..WheelParams::ideal(Vector3::z(), 1e-5) };
    /// assert!((w.friction_nm(1000.0) + 1e-4 + 1e-5).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn friction_nm(&self, omega_rad_s: f64) -> f64 {
        -self.viscous_nms * omega_rad_s
            - self.coulomb_nm * (omega_rad_s / self.coulomb_smoothing_rad_s).tanh()
    }
}

/// Validated mass properties of a spacecraft with `N` reaction wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spacecraft<const N: usize> {
    inertia_b: Matrix3<f64>,
    reduced_inertia_inv_b: Matrix3<f64>,
    h_internal_b: Vector3<f64>,
    wheels: [WheelParams; N],
    integrate_orbit: bool,
    /// Diagonals of `inertia_b` and `reduced_inertia_inv_b` when both matrices are diagonal (every
    /// off-diagonal entry exactly zero): the products then skip the zero terms (see [`Self::mul_inertia`]).
    diagonal: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// `m v` for a matrix whose off-diagonal entries are exactly zero, given its diagonal: bit-identical to
/// nalgebra's `m * v` (whose row sum `(m₁₁v₁ + 0·v₂) + 0·v₃` adds exact zeros) whenever the diagonal
/// products are non-zero; a product that is exactly zero may differ in the sign of that zero only.
#[inline(always)]
fn diag_mul(d: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(d.x * v.x, d.y * v.y, d.z * v.z)
}

/// The diagonal of `m` if every off-diagonal entry is exactly zero.
fn diagonal_of(m: &Matrix3<f64>) -> Option<Vector3<f64>> {
    let off = [m.m12, m.m13, m.m21, m.m23, m.m31, m.m32];
    off.iter().all(|x| *x == 0.0).then(|| m.diagonal())
}

impl<const N: usize> Spacecraft<N> {
    /// Validates: inertia finite, symmetric (1e-12 relative) and positive definite; internal momentum
    /// finite; each wheel with a unit axis (within 1e-9), positive inertia, non-negative friction and
    /// positive smoothing speed; `I − Σ J a aᵀ` positive definite. With `integrate_orbit` the state's
    /// `r_i, v_i` are integrated with the environment's acceleration; without it they are held (the
    /// caller sets them each tick from its own orbit propagator).
    ///
    /// ```
    /// use adcs_sim::dynamics::Spacecraft;
    /// use nalgebra::{Matrix3, Vector3};
    /// let j = Matrix3::from_diagonal(&Vector3::new(0.01, 0.03, 0.03));
    /// assert!(Spacecraft::<0>::rigid(j, true).is_ok());
    /// assert!(Spacecraft::<0>::rigid(-j, true).is_err());
    /// ```
    pub fn new(
        inertia_b_kgm2: Matrix3<f64>,
        h_internal_b_nms: Vector3<f64>,
        wheels: [WheelParams; N],
        integrate_orbit: bool,
    ) -> Result<Self, ConfigError> {
        if !inertia_b_kgm2.iter().all(|x| x.is_finite()) {
            return Err(ConfigError::NonFinite("inertia_b_kgm2"));
        }
        let asym = (inertia_b_kgm2 - inertia_b_kgm2.transpose()).norm();
        if asym > 1e-12 * inertia_b_kgm2.norm() {
            return Err(ConfigError::OutOfRange {
                field: "inertia_b_kgm2",
                allowed: "symmetric",
            });
        }
        if inertia_b_kgm2.cholesky().is_none() {
            return Err(ConfigError::OutOfRange {
                field: "inertia_b_kgm2",
                allowed: "positive definite",
            });
        }
        if !adcs_core::math::vector::all_finite(&h_internal_b_nms) {
            return Err(ConfigError::NonFinite("h_internal_b_nms"));
        }
        let mut reduced = inertia_b_kgm2;
        for w in &wheels {
            if !adcs_core::math::vector::all_finite(&w.axis_b) {
                return Err(ConfigError::NonFinite("wheel.axis_b"));
            }
            if (w.axis_b.norm() - 1.0).abs() > 1e-9 {
                return Err(ConfigError::OutOfRange {
                    field: "wheel.axis_b",
                    allowed: "unit length within 1e-9",
                });
            }
            check::positive(w.inertia_kgm2, "wheel.inertia_kgm2")?;
            check::non_negative(w.viscous_nms, "wheel.viscous_nms")?;
            check::non_negative(w.coulomb_nm, "wheel.coulomb_nm")?;
            check::positive(w.coulomb_smoothing_rad_s, "wheel.coulomb_smoothing_rad_s")?;
            reduced -= w.axis_b * w.axis_b.transpose() * w.inertia_kgm2;
        }
        let chol = reduced.cholesky().ok_or(ConfigError::Inconsistent(
            "inertia_b_kgm2 minus the wheels' spin inertia is not positive definite",
        ))?;
        let reduced_inv = chol.inverse();
        let diagonal = diagonal_of(&inertia_b_kgm2).zip(diagonal_of(&reduced_inv));
        Ok(Self {
            inertia_b: inertia_b_kgm2,
            reduced_inertia_inv_b: reduced_inv,
            h_internal_b: h_internal_b_nms,
            wheels,
            integrate_orbit,
            diagonal,
        })
    }

    /// Total inertia (wheels rigid), body axes (kg·m²).
    ///
    /// ```
    /// use adcs_sim::dynamics::Spacecraft;
    /// let s = Spacecraft::<0>::rigid(nalgebra::Matrix3::identity() * 2.0, false).unwrap();
    /// assert_eq!(s.inertia_b().m22, 2.0);
    /// ```
    pub fn inertia_b(&self) -> &Matrix3<f64> {
        &self.inertia_b
    }

    /// `(I − Σ J a aᵀ)⁻¹`.
    ///
    /// ```
    /// use adcs_sim::dynamics::Spacecraft;
    /// let s = Spacecraft::<0>::rigid(nalgebra::Matrix3::identity() * 2.0, false).unwrap();
    /// assert!((s.reduced_inertia_inv_b().m33 - 0.5).abs() < 1e-15);
    /// ```
    pub fn reduced_inertia_inv_b(&self) -> &Matrix3<f64> {
        &self.reduced_inertia_inv_b
    }

    /// `(I − Σ J a aᵀ)⁻¹ v`, the angular acceleration of a net torque `v` (the zero terms skipped for a
    /// diagonal inertia, as in [`Self::momentum_b`]).
    ///
    /// ```
    /// use adcs_sim::dynamics::Spacecraft;
    /// use nalgebra::{Matrix3, Vector3};
    /// let s = Spacecraft::<0>::rigid(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 4.0)), false).unwrap();
    /// let v = Vector3::new(0.3, -1.0, 2.0);
    /// // Bit-identical to the full product (non-zero components).
    /// assert_eq!(s.reduced_inertia_inv_mul(&v), s.reduced_inertia_inv_b() * v);
    /// assert!((s.reduced_inertia_inv_mul(&v) - Vector3::new(0.3, -0.5, 0.5)).norm() < 1e-15);
    /// ```
    #[inline]
    pub fn reduced_inertia_inv_mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match &self.diagonal {
            Some((_, d)) => diag_mul(d, v),
            None => self.reduced_inertia_inv_b * v,
        }
    }

    /// Constant internal momentum (N·m·s, body axes): seed B's `I₁h e₁`.
    ///
    /// ```
    /// use adcs_sim::dynamics::Spacecraft;
    /// use nalgebra::{Matrix3, Vector3};
    /// let s = Spacecraft::<0>::new(Matrix3::identity(), Vector3::x() * 100.0, [], false).unwrap();
    /// assert_eq!(s.h_internal_b().x, 100.0);
    /// ```
    pub fn h_internal_b(&self) -> &Vector3<f64> {
        &self.h_internal_b
    }

    /// The wheels.
    ///
    /// ```
    /// use adcs_sim::dynamics::{Spacecraft, WheelParams};
    /// use nalgebra::{Matrix3, Vector3};
    /// let s = Spacecraft::new(Matrix3::identity(), Vector3::zeros(), [WheelParams::ideal(Vector3::x(), 1e-3)], false).unwrap();
    /// assert_eq!(s.wheels().len(), 1);
    /// ```
    pub fn wheels(&self) -> &[WheelParams; N] {
        &self.wheels
    }

    /// Whether the orbit is integrated with the attitude.
    ///
    /// ```
    /// use adcs_sim::dynamics::Spacecraft;
    /// assert!(Spacecraft::<0>::rigid(nalgebra::Matrix3::identity(), true).unwrap().integrates_orbit());
    /// ```
    pub fn integrates_orbit(&self) -> bool {
        self.integrate_orbit
    }

    /// Total angular momentum about the centre of mass, body axes:
    /// `I ω + h_int + Σ J_k Ω_k a_k`.
    ///
    /// ```
    /// use adcs_sim::dynamics::{Spacecraft, State};
    /// use nalgebra::{Matrix3, Vector3};
    /// let s = Spacecraft::<0>::rigid(Matrix3::identity() * 2.0, false).unwrap();
    /// let x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros());
    /// assert_eq!(s.momentum_b(&x.with_rate(Vector3::x())).x, 2.0);
    /// ```
    #[inline]
    pub fn momentum_b(&self, x: &super::State<N>) -> Vector3<f64> {
        let i_w = match &self.diagonal {
            Some((d, _)) => diag_mul(d, &x.omega_ib_b),
            None => self.inertia_b * x.omega_ib_b,
        };
        let mut h = i_w + self.h_internal_b;
        for (w, s) in self.wheels.iter().zip(x.wheel_speed_rad_s.iter()) {
            h += w.axis_b * (w.inertia_kgm2 * s);
        }
        h
    }

    /// Rotational kinetic energy (J): `½ ωᵀ I* ω + ½ Σ J_k (a_k·ω + Ω_k)²` (body plus rotors).
    ///
    /// ```
    /// use adcs_sim::dynamics::{Spacecraft, State};
    /// use nalgebra::{Matrix3, Vector3};
    /// let s = Spacecraft::<0>::rigid(Matrix3::identity() * 2.0, false).unwrap();
    /// let x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_rate(Vector3::y());
    /// assert_eq!(s.kinetic_energy_j(&x), 1.0);
    /// ```
    pub fn kinetic_energy_j(&self, x: &super::State<N>) -> f64 {
        let w = x.omega_ib_b;
        let mut reduced = self.inertia_b;
        let mut e = 0.0;
        for (wh, s) in self.wheels.iter().zip(x.wheel_speed_rad_s.iter()) {
            reduced -= wh.axis_b * wh.axis_b.transpose() * wh.inertia_kgm2;
            let abs = wh.axis_b.dot(&w) + s;
            e += 0.5 * wh.inertia_kgm2 * abs * abs;
        }
        e + 0.5 * w.dot(&(reduced * w))
    }
}

impl Spacecraft<0> {
    /// Rigid body without wheels or internal momentum.
    ///
    /// ```
    /// use adcs_sim::dynamics::Spacecraft;
    /// let s = Spacecraft::<0>::rigid(nalgebra::Matrix3::identity(), false).unwrap();
    /// assert!(!s.integrates_orbit());
    /// ```
    pub fn rigid(inertia_b_kgm2: Matrix3<f64>, integrate_orbit: bool) -> Result<Self, ConfigError> {
        Self::new(inertia_b_kgm2, Vector3::zeros(), [], integrate_orbit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduced_inertia_with_a_wheel() {
        // I = diag(2,3,4), wheel J = 0.5 on x: I* = diag(1.5,3,4), inverse diag(2/3, 1/3, 1/4).
        let j = Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0));
        let s = Spacecraft::new(
            j,
            Vector3::zeros(),
            [WheelParams::ideal(Vector3::x(), 0.5)],
            false,
        )
        .unwrap();
        let expect = Matrix3::from_diagonal(&Vector3::new(1.0 / 1.5, 1.0 / 3.0, 0.25));
        assert!((s.reduced_inertia_inv_b() - expect).norm() < 1e-15);
    }

    #[test]
    fn diagonal_products_are_bit_identical_to_the_full_ones() {
        // Exact equality (no tolerance): the diagonal path only drops the exact-zero terms.
        let j = Matrix3::from_diagonal(&Vector3::new(0.005, 0.025, 0.0251));
        let s = Spacecraft::new(j, Vector3::new(1e-3, 0.0, -2e-3), [], true).unwrap();
        assert!(s.diagonal.is_some());
        let x = super::super::State::<0>::at_rest(Vector3::zeros(), Vector3::zeros());
        for w in [
            Vector3::new(0.52, -0.49, 0.4887),
            Vector3::new(-1.3e-5, 7.1e-3, -0.2),
        ] {
            let x = x.with_rate(w);
            assert_eq!(s.momentum_b(&x), j * w + s.h_internal_b());
            assert_eq!(s.reduced_inertia_inv_mul(&w), s.reduced_inertia_inv_b() * w);
        }
        // A product of inertia: the full matrices are used.
        let mut jc = j;
        jc.m12 = 1e-4;
        jc.m21 = 1e-4;
        let sc = Spacecraft::<0>::rigid(jc, true).unwrap();
        assert!(sc.diagonal.is_none());
        let w = Vector3::new(0.1, 0.2, 0.3);
        assert_eq!(
            sc.reduced_inertia_inv_mul(&w),
            sc.reduced_inertia_inv_b() * w
        );
    }

    #[test]
    fn rejects_bad_mass_properties() {
        let j = Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0));
        let mut asym = j;
        asym.m12 = 0.1;
        assert_eq!(
            Spacecraft::<0>::rigid(asym, false),
            Err(ConfigError::OutOfRange {
                field: "inertia_b_kgm2",
                allowed: "symmetric"
            })
        );
        let big = WheelParams::ideal(Vector3::x(), 2.0);
        assert!(matches!(
            Spacecraft::new(j, Vector3::zeros(), [big], false),
            Err(ConfigError::Inconsistent(_))
        ));
        let skew = WheelParams::ideal(Vector3::new(1.0, 1.0, 0.0), 0.1);
        assert!(Spacecraft::new(j, Vector3::zeros(), [skew], false).is_err());
        let mut nan = j;
        nan.m11 = f64::NAN;
        assert_eq!(
            Spacecraft::<0>::rigid(nan, false),
            Err(ConfigError::NonFinite("inertia_b_kgm2"))
        );
    }
}
