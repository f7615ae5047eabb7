//! Implements quaternion-feedback attitude tracking: PD and PID (with anti-windup) on the error quaternion,
//! body-rate error, gyroscopic compensation and reference feedforward (Wie, *Space Vehicle Dynamics and
//! Control*, 2nd ed., §7.3, quaternion feedback; Markley & Crassidis 2014, §7.2, with the transport term of
//! a rotating reference). It executes the program attitudes `q_p(t)`, `ω_p(t)`, `ω̇_p(t)` of seed A §A.11
//! (eq. (9) gives their inverse-dynamics torque; this law adds feedback around it).
//!
//! # Law
//!
//! With the measured attitude `q_ib` and rate `ω` (body), the reference `q_ir` with rate `ω_r` and
//! acceleration `ω̇_r` in reference axes:
//!
//! * error quaternion `q_e = q_ir* ⊗ q_ib` with `q_e0 ≥ 0` (shortest path, [`error_quat`](crate::math::quat::error_quat)); its vector part
//!   `e = sin(Φ/2)·axis` (body axes);
//! * reference rate and acceleration in body axes `ω_rb = C(q_e)ᵀ ω_r`, `ω̇_rb = C(q_e)ᵀ ω̇_r`;
//!   rate error `ω_e = ω − ω_rb`;
//! * `u = −K_p e − K_d ω_e − K_i z + ω×Jω + J(ω̇_rb − ω×ω_rb)`, `z = ∫ e dt` (PID only);
//! * `τ = saturate_box(u, τ_max)` ([`crate::actuation::dipole::saturate_box_exact`]): scaled down as a whole, so the torque direction is kept.
//!
//! The last two terms make the rate-error dynamics exactly `J ω̇_e = −K_p e − K_d ω_e − K_i z` (using
//! `Ċ ω_r = ω × ω_rb` for the body-from-reference matrix), so the loop is the same for regulation and for
//! tracking a rotating, accelerating reference.
//!
//! # Gain design and the factor of two
//!
//! For small errors `e ≈ θ/2` (θ the rotation vector), so one axis obeys `J θ̈ = −(k_p/2) θ − k_d θ̇`. A
//! natural frequency `ω_n` and damping ratio `ζ` therefore need **`k_p = 2 J ω_n²`** and `k_d = 2 ζ J ω_n`
//! ([`PdGains::design`]). A design with `k_p = J ω_n²` (valid for a law on `2e` or on θ) would give
//! `ω_n/√2` and `ζ√2` here; the unit test `pd_loop_has_designed_damping_and_frequency` fails on it.
//!
//! # Anti-windup
//!
//! Conditional integration with a clamp: the integral `z` advances only while the output is not saturated,
//! and each component stays within `±integral_limit` (s). While held, `INTEGRATOR_HELD` is reported.
//!
//! # Bad input
//!
//! Any flag off, a non-finite or non-unit quaternion, a non-finite rate or reference: zero torque, the
//! integrator untouched, and the status names the input. An overflow of an intermediate result (absurd but
//! finite rates) gives zero torque and `OVERFLOW`.

use crate::Real;
use crate::actuation::dipole::{Boxed, clamp_sym, fit_box};
use crate::control::TorqueCommand;
use crate::error::{ConfigError, check};
use crate::math::lin3;
use crate::math::vector::all_finite;
use crate::sample::Status;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Proportional and derivative gains per body axis: `k_p` in N·m (per unit of error-quaternion vector
/// part), `k_d` in N·m·s/rad.
///
/// ```
/// use adcs_core::control::quaternion_feedback::PdGains;
/// use nalgebra::Vector3;
/// let g = PdGains::design(&Vector3::new(0.1_f64, 0.1, 0.1), &Vector3::repeat(0.2), &Vector3::repeat(0.7)).unwrap();
/// assert!((g.kp.x - 2.0 * 0.1 * 0.04).abs() < 1e-15);   // k_p = 2 J ω_n²
/// assert!((g.kd.x - 2.0 * 0.7 * 0.1 * 0.2).abs() < 1e-15); // k_d = 2 ζ J ω_n
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdGains<T: nalgebra::Scalar> {
    /// Proportional gain on the error-quaternion vector part, N·m.
    pub kp: Vector3<T>,
    /// Derivative gain on the rate error, N·m·s/rad.
    pub kd: Vector3<T>,
}

impl<T: Real> PdGains<T> {
    /// Gains for natural frequency `omega_n_rad_s` and damping ratio `zeta` per axis, for the principal
    /// moments `inertia_diag_kgm2`: `k_p = 2 J ω_n²`, `k_d = 2 ζ J ω_n` (module doc: the factor of two comes
    /// from `e ≈ θ/2`). Rejects non-positive inertia or frequency and negative damping.
    ///
    /// ```
    /// use adcs_core::control::quaternion_feedback::PdGains;
    /// use nalgebra::Vector3;
    /// let bad = PdGains::design(&Vector3::new(1.0_f32, -1.0, 1.0), &Vector3::repeat(0.1), &Vector3::repeat(1.0));
    /// assert!(bad.is_err());
    /// ```
    pub fn design(
        inertia_diag_kgm2: &Vector3<T>,
        omega_n_rad_s: &Vector3<T>,
        zeta: &Vector3<T>,
    ) -> Result<Self, ConfigError> {
        check::positive3(inertia_diag_kgm2, "inertia_diag_kgm2")?;
        check::positive3(omega_n_rad_s, "omega_n_rad_s")?;
        for z in zeta.iter() {
            check::non_negative(*z, "zeta")?;
        }
        let two = T::lit(2.0);
        let kp = inertia_diag_kgm2
            .component_mul(omega_n_rad_s)
            .component_mul(omega_n_rad_s)
            * two;
        let kd = inertia_diag_kgm2
            .component_mul(omega_n_rad_s)
            .component_mul(zeta)
            * two;
        Ok(Self { kp, kd })
    }
}

/// Validated configuration of the tracking law.
///
/// ```
/// use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
/// use nalgebra::{Matrix3, Vector3};
/// let j = Vector3::new(0.02_f32, 0.025, 0.01);
/// let gains = PdGains::design(&j, &Vector3::repeat(0.1), &Vector3::repeat(0.8)).unwrap();
/// let cfg = TrackingConfig::new(Matrix3::from_diagonal(&j), gains, Vector3::repeat(1e-3), 0.1).unwrap();
/// let pid = cfg.with_integral(Vector3::repeat(1e-6), Vector3::repeat(10.0)).unwrap();
/// assert!(TrackingConfig::new(Matrix3::from_diagonal(&j), gains, Vector3::repeat(1e-3), 0.0).is_err());
/// # let _ = pid;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingConfig<T: nalgebra::Scalar> {
    inertia_b_kgm2: Matrix3<T>,
    gains: PdGains<T>,
    ki: Vector3<T>,
    integral_limit_s: Vector3<T>,
    max_torque_b_nm: Vector3<T>,
    dt_s: T,
    gyroscopic: bool,
    feedforward: bool,
}

impl<T: Real> TrackingConfig<T> {
    /// PD configuration: body inertia (symmetric positive definite, kg·m²), gains (each `≥ 0`), per-axis
    /// torque limit (`> 0`, N·m) and step (`> 0`, s). Gyroscopic and feedforward terms are on.
    ///
    /// ```
    /// use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// use adcs_core::ConfigError;
    /// use nalgebra::{Matrix3, Vector3};
    /// let g = PdGains { kp: Vector3::repeat(1.0_f64), kd: Vector3::repeat(1.0) };
    /// let mut j = Matrix3::identity();
    /// j.m12 = 0.5; // not symmetric
    /// assert_eq!(TrackingConfig::new(j, g, Vector3::repeat(1.0), 0.1),
    ///            Err(ConfigError::Inconsistent("inertia_b_kgm2 must be symmetric positive definite")));
    /// ```
    pub fn new(
        inertia_b_kgm2: Matrix3<T>,
        gains: PdGains<T>,
        max_torque_b_nm: Vector3<T>,
        dt_s: T,
    ) -> Result<Self, ConfigError> {
        check_inertia(&inertia_b_kgm2)?;
        for k in gains.kp.iter() {
            check::non_negative(*k, "kp")?;
        }
        for k in gains.kd.iter() {
            check::non_negative(*k, "kd")?;
        }
        check::positive3(&max_torque_b_nm, "max_torque_b_nm")?;
        check::positive(dt_s, "dt_s")?;
        Ok(Self {
            inertia_b_kgm2,
            gains,
            ki: Vector3::zeros(),
            integral_limit_s: Vector3::zeros(),
            max_torque_b_nm,
            dt_s,
            gyroscopic: true,
            feedforward: true,
        })
    }

    /// PID: integral gain `ki` (each `≥ 0`, N·m/s) and clamp `integral_limit_s` (each `≥ 0`, s) on the
    /// integral of the error-quaternion vector part.
    ///
    /// ```
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, Vector3};
    /// # let g = PdGains { kp: Vector3::repeat(1.0_f64), kd: Vector3::repeat(1.0) };
    /// let cfg = TrackingConfig::new(Matrix3::identity(), g, Vector3::repeat(1.0), 0.1).unwrap();
    /// assert!(cfg.with_integral(Vector3::repeat(-1.0), Vector3::repeat(1.0)).is_err());
    /// ```
    pub fn with_integral(
        mut self,
        ki: Vector3<T>,
        integral_limit_s: Vector3<T>,
    ) -> Result<Self, ConfigError> {
        for k in ki.iter() {
            check::non_negative(*k, "ki")?;
        }
        for k in integral_limit_s.iter() {
            check::non_negative(*k, "integral_limit_s")?;
        }
        self.ki = ki;
        self.integral_limit_s = integral_limit_s;
        Ok(self)
    }

    /// Switches the gyroscopic term `ω×Jω` on or off (off for a law run on a linear plant model).
    ///
    /// ```
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, Vector3};
    /// use adcs_core::control::quaternion_feedback::{step, TrackingInput, TrackingState};
    /// use nalgebra::UnitQuaternion;
    /// # let g = PdGains { kp: Vector3::zeros(), kd: Vector3::zeros() };
    /// // J = diag(1, 2, 3) kg·m², ω = (0.1, 0.1, 0) rad/s, no error, no gains: u = ω×Jω, whose z component is
    /// // Euler's (J2 − J1) ω1 ω2 = 0.01 N·m.
    /// let j = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    /// let on = TrackingConfig::new(j, g, Vector3::repeat(1.0), 0.1).unwrap();
    /// let inp = TrackingInput::regulate(UnitQuaternion::identity(), Vector3::new(0.1, 0.1, 0.0), UnitQuaternion::identity());
    /// let t_on = step(&on, &mut TrackingState::default(), &inp).torque_b_nm;
    /// assert!((t_on - Vector3::new(0.0, 0.0, 0.01)).norm() < 1e-16);
    /// let off = on.with_gyroscopic(false);
    /// assert_eq!(step(&off, &mut TrackingState::default(), &inp).torque_b_nm, Vector3::zeros());
    /// ```
    pub fn with_gyroscopic(mut self, on: bool) -> Self {
        self.gyroscopic = on;
        self
    }

    /// Switches the reference feedforward `J(ω̇_rb − ω×ω_rb)` on or off.
    ///
    /// ```
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, Vector3};
    /// use adcs_core::control::quaternion_feedback::{step, TrackingInput, TrackingState};
    /// use nalgebra::UnitQuaternion;
    /// # let g = PdGains { kp: Vector3::zeros(), kd: Vector3::zeros() };
    /// // On the reference, at rest, the reference accelerating at 0.1 rad/s² about x: u = J ω̇_r.
    /// let j = Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0));
    /// let on = TrackingConfig::new(j, g, Vector3::repeat(1.0), 0.1).unwrap();
    /// let mut inp = TrackingInput::regulate(UnitQuaternion::identity(), Vector3::zeros(), UnitQuaternion::identity());
    /// inp.omega_dot_ir_r = Vector3::new(0.1, 0.0, 0.0);
    /// let t_on = step(&on, &mut TrackingState::default(), &inp).torque_b_nm;
    /// assert!((t_on - Vector3::new(0.2, 0.0, 0.0)).norm() < 1e-16);
    /// let off = on.with_feedforward(false);
    /// assert_eq!(step(&off, &mut TrackingState::default(), &inp).torque_b_nm, Vector3::zeros());
    /// ```
    pub fn with_feedforward(mut self, on: bool) -> Self {
        self.feedforward = on;
        self
    }

    /// Step, s.
    ///
    /// ```
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, Vector3};
    /// # let g = PdGains { kp: Vector3::repeat(1.0_f64), kd: Vector3::repeat(1.0) };
    /// use adcs_core::ConfigError;
    /// assert_eq!(TrackingConfig::new(Matrix3::identity(), g, Vector3::repeat(1.0), 0.0),
    ///            Err(ConfigError::OutOfRange { field: "dt_s", allowed: "(0, inf)" }));
    /// ```
    pub fn dt_s(&self) -> T {
        self.dt_s
    }

    /// Per-axis torque limit, N·m.
    ///
    /// ```
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, Vector3};
    /// # let g = PdGains { kp: Vector3::repeat(1.0_f64), kd: Vector3::repeat(1.0) };
    /// use adcs_core::control::quaternion_feedback::{step, TrackingInput, TrackingState};
    /// use adcs_core::control::Status;
    /// use adcs_core::math::quat::elementary_x;
    /// // k_p = 1: a 0.2 rad error about x asks for −sin(0.1) ≈ −0.0998 N·m, held at the 0.05 N·m limit.
    /// let cfg = TrackingConfig::new(Matrix3::identity(), g, Vector3::repeat(0.05), 0.1).unwrap();
    /// let inp = TrackingInput::regulate(elementary_x(0.2), Vector3::zeros(), elementary_x(0.0));
    /// let out = step(&cfg, &mut TrackingState::default(), &inp);
    /// assert!((out.torque_b_nm.x + 0.05).abs() < 1e-16 && out.status.contains(Status::SATURATED));
    /// ```
    pub fn max_torque_b_nm(&self) -> Vector3<T> {
        self.max_torque_b_nm
    }

    /// The gains.
    ///
    /// ```
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, Vector3};
    /// use adcs_core::ConfigError;
    /// let g = PdGains { kp: Vector3::repeat(1.0_f64), kd: Vector3::new(2.0, 2.0, -1.0) };
    /// assert_eq!(TrackingConfig::new(Matrix3::identity(), g, Vector3::repeat(0.5), 0.1),
    ///            Err(ConfigError::OutOfRange { field: "kd", allowed: "[0, inf)" }));
    /// ```
    pub fn gains(&self) -> PdGains<T> {
        self.gains
    }

    /// Whether the gyroscopic term is on.
    ///
    /// ```
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, Vector3};
    /// # let g = PdGains { kp: Vector3::repeat(1.0_f64), kd: Vector3::repeat(2.0) };
    /// assert!(TrackingConfig::new(Matrix3::identity(), g, Vector3::repeat(0.5), 0.1).unwrap().gyroscopic());
    /// ```
    pub fn gyroscopic(&self) -> bool {
        self.gyroscopic
    }

    /// Whether the reference feedforward is on.
    ///
    /// ```
    /// # use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
    /// # use nalgebra::{Matrix3, Vector3};
    /// # let g = PdGains { kp: Vector3::repeat(1.0_f64), kd: Vector3::repeat(2.0) };
    /// assert!(TrackingConfig::new(Matrix3::identity(), g, Vector3::repeat(0.5), 0.1).unwrap().feedforward());
    /// ```
    pub fn feedforward(&self) -> bool {
        self.feedforward
    }
}

/// [`crate::math::quat::is_valid`] spelled out per component (nalgebra's 4-vector `norm_squared` and
/// `imag()` are element loops at opt-level "s"). Same formula and summation order as nalgebra's
/// `norm_squared` of a 4-vector (`(x² + z²) + (y² + w²)`), so the decision is bit-for-bit the same.
#[inline(always)]
fn unit_valid<T: Real>(q: &UnitQuaternion<T>) -> bool {
    let c = &q.as_ref().coords; // [x, y, z, w]
    let finite = c.w.is_finite() && c.x.is_finite() && c.y.is_finite() && c.z.is_finite();
    let n2 = (c.x * c.x + c.z * c.z) + (c.y * c.y + c.w * c.w);
    finite && (n2 - T::one()).abs() < T::lit(2e-3)
}

/// [`crate::math::quat::error_quat`] (`shortest(q_ref* ⊗ q)`) spelled out per component: nalgebra's
/// Hamilton product with the conjugate's signs folded in (`x − (−a)·b = x + a·b` exactly in IEEE-754), the
/// same terms in the same order, so the result is bit-for-bit nalgebra's.
#[inline(always)]
fn error_quat_sl<T: Real>(q_ref: &UnitQuaternion<T>, q: &UnitQuaternion<T>) -> UnitQuaternion<T> {
    let a = &q_ref.as_ref().coords; // [x, y, z, w]
    let b = &q.as_ref().coords;
    let w = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    let x = a.w * b.x - a.x * b.w - a.y * b.z + a.z * b.y;
    let y = a.w * b.y + a.x * b.z - a.y * b.w - a.z * b.x;
    let z = a.w * b.z - a.x * b.y + a.y * b.x - a.z * b.w;
    let q_e = if w < T::zero() {
        Quaternion::new(-w, -x, -y, -z)
    } else {
        Quaternion::new(w, x, y, z)
    };
    UnitQuaternion::new_unchecked(q_e)
}

/// Inertia check shared by laws that take a full inertia matrix: finite, symmetric to `1e-6` of its largest
/// diagonal entry, positive definite (Cholesky).
pub(crate) fn check_inertia<T: Real>(j: &Matrix3<T>) -> Result<(), ConfigError> {
    for x in j.iter() {
        check::finite(*x, "inertia_b_kgm2")?;
    }
    let scale = j.m11.abs().max(j.m22.abs()).max(j.m33.abs());
    let tol = scale * T::lit(1e-6);
    let asym = (j.m12 - j.m21)
        .abs()
        .max((j.m13 - j.m31).abs())
        .max((j.m23 - j.m32).abs());
    if asym > tol || j.cholesky().is_none() {
        return Err(ConfigError::Inconsistent(
            "inertia_b_kgm2 must be symmetric positive definite",
        ));
    }
    Ok(())
}

/// Integrator state of the law (zero for PD).
///
/// ```
/// let s = adcs_core::control::quaternion_feedback::TrackingState::<f32>::default();
/// assert_eq!(s.integral_s, nalgebra::Vector3::zeros());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingState<T: nalgebra::Scalar> {
    /// `z = ∫ e dt` of the error-quaternion vector part, s; clamped to `±integral_limit_s`.
    pub integral_s: Vector3<T>,
}

impl<T: Real> Default for TrackingState<T> {
    fn default() -> Self {
        Self {
            integral_s: Vector3::zeros(),
        }
    }
}

/// Inputs of one step: measurements, reference and their validity flags.
///
/// ```
/// use adcs_core::control::quaternion_feedback::TrackingInput;
/// use nalgebra::{UnitQuaternion, Vector3};
/// let inp = TrackingInput::regulate(UnitQuaternion::<f32>::identity(), Vector3::zeros(), UnitQuaternion::identity());
/// assert!(inp.attitude_valid && inp.rate_valid && inp.reference_valid);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct TrackingInput<T: nalgebra::Scalar> {
    /// Estimated attitude, body → inertial.
    pub q_ib: UnitQuaternion<T>,
    /// Estimated body rate relative to inertial, body axes, rad/s.
    pub omega_ib_b: Vector3<T>,
    /// Reference attitude, reference → inertial.
    pub q_ir: UnitQuaternion<T>,
    /// Reference rate relative to inertial, reference axes, rad/s.
    pub omega_ir_r: Vector3<T>,
    /// Reference angular acceleration, reference axes, rad/s².
    pub omega_dot_ir_r: Vector3<T>,
    /// Estimator flag for `q_ib`.
    pub attitude_valid: bool,
    /// Estimator/gyro flag for `omega_ib_b`.
    pub rate_valid: bool,
    /// Guidance flag for the reference.
    pub reference_valid: bool,
}

impl<T: Real> TrackingInput<T> {
    /// Regulation to a fixed (inertially still) target: zero reference rate and acceleration, all valid.
    ///
    /// ```
    /// use adcs_core::control::quaternion_feedback::TrackingInput;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let i = TrackingInput::regulate(UnitQuaternion::<f64>::identity(), Vector3::x(), UnitQuaternion::identity());
    /// assert_eq!(i.omega_ir_r, Vector3::zeros());
    /// ```
    pub fn regulate(
        q_ib: UnitQuaternion<T>,
        omega_ib_b: Vector3<T>,
        q_ir: UnitQuaternion<T>,
    ) -> Self {
        Self {
            q_ib,
            omega_ib_b,
            q_ir,
            omega_ir_r: Vector3::zeros(),
            omega_dot_ir_r: Vector3::zeros(),
            attitude_valid: true,
            rate_valid: true,
            reference_valid: true,
        }
    }
}

/// Output of one step: the torque demand and the errors it was computed from (for logs and mode logic).
///
/// ```
/// use adcs_core::control::quaternion_feedback::TrackingOutput;
/// use adcs_core::control::Status;
/// let o = TrackingOutput::<f32>::zero(Status::ATTITUDE_INVALID);
/// assert!(o.command().status.contains(Status::ZEROED));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingOutput<T: nalgebra::Scalar> {
    /// Saturated torque demand, body axes, N·m.
    pub torque_b_nm: Vector3<T>,
    /// Vector part of the shortest-path error quaternion `q_ir* ⊗ q_ib` (`sin(Φ/2)·axis`, body axes).
    pub error_vec_b: Vector3<T>,
    /// Rate error `ω − ω_rb`, body axes, rad/s.
    pub rate_error_b: Vector3<T>,
    /// Status flags.
    pub status: Status,
}

impl<T: Real> TrackingOutput<T> {
    /// Zero torque and zero errors, `status | ZEROED`.
    ///
    /// ```
    /// let o = adcs_core::control::quaternion_feedback::TrackingOutput::<f64>::zero(adcs_core::control::Status::OK);
    /// assert_eq!(o.torque_b_nm, nalgebra::Vector3::zeros());
    /// ```
    pub fn zero(status: Status) -> Self {
        Self {
            torque_b_nm: Vector3::zeros(),
            error_vec_b: Vector3::zeros(),
            rate_error_b: Vector3::zeros(),
            status: status | Status::ZEROED,
        }
    }

    /// The torque and status as a [`TorqueCommand`].
    ///
    /// ```
    /// let o = adcs_core::control::quaternion_feedback::TrackingOutput::<f64>::zero(adcs_core::control::Status::OK);
    /// assert_eq!(o.command().torque_b_nm, o.torque_b_nm);
    /// ```
    pub fn command(&self) -> TorqueCommand<T> {
        TorqueCommand {
            torque_b_nm: self.torque_b_nm,
            status: self.status,
        }
    }
}

/// One control step (module doc for the law). Never fails; see the module doc for bad input.
///
/// ```
/// use adcs_core::control::quaternion_feedback::{step, PdGains, TrackingConfig, TrackingInput, TrackingState};
/// use adcs_core::math::quat::elementary_x;
/// use nalgebra::{Matrix3, Vector3};
/// let g = PdGains { kp: Vector3::repeat(1.0_f64), kd: Vector3::repeat(0.0) };
/// let cfg = TrackingConfig::new(Matrix3::identity(), g, Vector3::repeat(10.0), 0.1).unwrap();
/// let mut st = TrackingState::default();
/// // Body rotated +0.2 rad about x from the reference: restoring torque about −x, −sin(0.1).
/// let out = step(&cfg, &mut st, &TrackingInput::regulate(elementary_x(0.2), Vector3::zeros(), elementary_x(0.0)));
/// assert!((out.torque_b_nm.x + 0.1_f64.sin()).abs() < 1e-15);
/// assert!(out.status.is_ok());
/// ```
pub fn step<T: Real>(
    cfg: &TrackingConfig<T>,
    state: &mut TrackingState<T>,
    input: &TrackingInput<T>,
) -> TrackingOutput<T> {
    let mut status = Status::OK;
    if !input.attitude_valid || !unit_valid(&input.q_ib) {
        status |= Status::ATTITUDE_INVALID;
    }
    if !input.rate_valid || !all_finite(&input.omega_ib_b) {
        status |= Status::RATE_INVALID;
    }
    if !input.reference_valid
        || !unit_valid(&input.q_ir)
        || !all_finite(&input.omega_ir_r)
        || !all_finite(&input.omega_dot_ir_r)
    {
        status |= Status::REFERENCE_INVALID;
    }
    if !status.is_ok() {
        return TrackingOutput::zero(status);
    }

    let q_e = error_quat_sl(&input.q_ir, &input.q_ib);
    let e = {
        let c = &q_e.as_ref().coords;
        Vector3::new(c.x, c.y, c.z)
    };
    let omega = input.omega_ib_b;
    // Straight-line kernels (math::lin3): nalgebra's element loops cost ~8 instructions per element on
    // the M4F at opt-level "s".
    let omega_rb = lin3::rotate_inv(&q_e, &input.omega_ir_r);
    let omega_e = lin3::sub(&omega, &omega_rb);

    let integral_on = cfg.ki.x != T::zero() || cfg.ki.y != T::zero() || cfg.ki.z != T::zero();
    let g = &cfg.gains;
    let pd = lin3::add(&lin3::cmul(&g.kp, &e), &lin3::cmul(&g.kd, &omega_e));
    let mut u = Vector3::new(-pd.x, -pd.y, -pd.z);
    if integral_on {
        u = lin3::sub(&u, &lin3::cmul(&cfg.ki, &state.integral_s));
    }
    let j = &cfg.inertia_b_kgm2;
    if cfg.gyroscopic {
        u = lin3::add(&u, &lin3::cross(&omega, &lin3::mat_vec(j, &omega)));
    }
    if cfg.feedforward {
        let omega_dot_rb = lin3::rotate_inv(&q_e, &input.omega_dot_ir_r);
        let w = lin3::sub(&omega_dot_rb, &lin3::cross(&omega, &omega_rb));
        u = lin3::add(&u, &lin3::mat_vec(j, &w));
    }
    // One pass: inside test, finiteness, scaling (bit-for-bit `saturate_box_exact`).
    let (torque, saturated) = match fit_box(&u, &cfg.max_torque_b_nm) {
        Boxed::Inside(t) => (t, false),
        Boxed::Scaled(t) => {
            status |= Status::SATURATED;
            (t, true)
        }
        Boxed::NonFinite => {
            let mut out = TrackingOutput::zero(Status::OVERFLOW);
            out.error_vec_b = e;
            return out;
        }
    };

    // Conditional integration (anti-windup): advance only while unsaturated; clamp to the limit.
    if integral_on {
        if saturated {
            status |= Status::INTEGRATOR_HELD;
        } else {
            let z = lin3::axpy(&state.integral_s, cfg.dt_s, &e);
            let l = &cfg.integral_limit_s;
            let clamped = Vector3::new(
                clamp_sym(z.x, l.x),
                clamp_sym(z.y, l.y),
                clamp_sym(z.z, l.z),
            );
            if clamped.x != z.x || clamped.y != z.y || clamped.z != z.z {
                status |= Status::INTEGRATOR_HELD;
            }
            state.integral_s = clamped;
        }
    }

    TrackingOutput {
        torque_b_nm: torque,
        error_vec_b: e,
        rate_error_b: omega_e,
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::{angle, elementary_x, elementary_z, from_wxyz};
    use nalgebra::Quaternion;
    use proptest::prelude::*;

    use crate::control::testkit::rk4_rigid;

    fn cfg64(j: Vector3<f64>, wn: f64, zeta: f64, max: f64) -> TrackingConfig<f64> {
        cfg64_dt(j, wn, zeta, max, 0.05)
    }

    fn cfg64_dt(j: Vector3<f64>, wn: f64, zeta: f64, max: f64, dt: f64) -> TrackingConfig<f64> {
        let g = PdGains::design(&j, &Vector3::repeat(wn), &Vector3::repeat(zeta)).unwrap();
        TrackingConfig::new(Matrix3::from_diagonal(&j), g, Vector3::repeat(max), dt).unwrap()
    }

    #[test]
    fn restoring_torque_sign_and_frame() {
        // Body rotated about its z axis from a reference rotated about inertial x: the error lies along
        // body z, so the torque must be along −z in body axes (a wrong frame would mix axes). Exact to 1e-15.
        let cfg = cfg64(Vector3::new(1.0, 2.0, 3.0), 0.1, 0.0, 10.0);
        let q_ir = elementary_x(1.0);
        let q_ib = q_ir * elementary_z(0.3);
        let out = step(
            &cfg,
            &mut TrackingState::default(),
            &TrackingInput::regulate(q_ib, Vector3::zeros(), q_ir),
        );
        let kp = cfg.gains().kp.z;
        assert!((out.torque_b_nm - Vector3::new(0.0, 0.0, -kp * 0.15_f64.sin())).norm() < 1e-15);
        // The same attitude written as −q gives the same torque (shortest path).
        let q_neg = UnitQuaternion::new_unchecked(-q_ib.into_inner());
        let out2 = step(
            &cfg,
            &mut TrackingState::default(),
            &TrackingInput::regulate(q_neg, Vector3::zeros(), q_ir),
        );
        assert!((out2.torque_b_nm - out.torque_b_nm).norm() < 1e-15);
    }

    /// Runs a single-axis step response and returns (first overshoot ratio, time of first zero crossing).
    fn response(cfg: &TrackingConfig<f64>, theta0: f64) -> (f64, f64) {
        let j = cfg.inertia_b_kgm2;
        let mut q = elementary_x(theta0);
        let mut w = Vector3::zeros();
        let mut st = TrackingState::default();
        let dt = cfg.dt_s();
        let (mut min_theta, mut t_cross, mut prev) = (0.0_f64, f64::NAN, theta0);
        for k in 0..4000 {
            let out = step(
                cfg,
                &mut st,
                &TrackingInput::regulate(q, w, UnitQuaternion::identity()),
            );
            rk4_rigid(&j, &mut q, &mut w, &out.torque_b_nm, dt);
            let theta = q.scaled_axis().x;
            if prev > 0.0 && theta <= 0.0 && t_cross.is_nan() {
                t_cross = (k + 1) as f64 * dt;
            }
            min_theta = min_theta.min(theta);
            prev = theta;
        }
        (-min_theta / theta0, t_cross)
    }

    #[test]
    fn pd_loop_has_designed_damping_and_frequency() {
        // Designed ζ = 0.5, ω_n = 0.2 rad/s: analytic overshoot exp(−πζ/√(1−ζ²)) = 16.30 %, first zero
        // crossing at t = (π − atan(√(1−ζ²)/ζ))... written as t0 = (π/2 + asin ζ)/ω_d with ω_d = ω_n√(1−ζ²).
        // Tolerances: overshoot ±0.5 % points and crossing ±1 % cover the 0.05 s zero-order hold (phase lag
        // ω_n·dt/2 = 0.005 rad) and the sin(θ/2) nonlinearity at θ0 = 0.01 rad (relative 4e-6). The
        // design with k_p = Jω_n² would give 4.3 % overshoot and fail.
        let (zeta, wn) = (0.5, 0.2);
        let cfg = cfg64(Vector3::new(0.05, 0.07, 0.09), wn, zeta, 10.0);
        let (os, tc) = response(&cfg, 0.01);
        let os_truth = (-core::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let tc_truth = (core::f64::consts::FRAC_PI_2 + zeta.asin()) / wd;
        assert!((os - os_truth).abs() < 5e-3, "overshoot {os} vs {os_truth}");
        assert!(
            (tc - tc_truth).abs() < 0.01 * tc_truth,
            "crossing {tc} vs {tc_truth}"
        );
    }

    #[test]
    fn large_slew_converges_shortest_path() {
        // 170° about a tilted axis, asymmetric inertia, saturated torque: converges to < 1e-4 rad within
        // 600 s (ω_n = 0.1 rad/s, ζ = 0.9: settling ~ 4/(ζω_n) = 44 s after the saturated slew), and the
        // angle never exceeds the initial one by more than 1e-3 rad (no long way round).
        let j = Vector3::new(0.02, 0.03, 0.015);
        let cfg = cfg64(j, 0.1, 0.9, 2e-4);
        let jm = Matrix3::from_diagonal(&j);
        let target = from_wxyz(0.3, -0.2, 0.5, 0.1).unwrap();
        let axis = nalgebra::Unit::new_normalize(Vector3::new(1.0, 1.0, -0.5));
        let mut q = target * UnitQuaternion::from_axis_angle(&axis, 170f64.to_radians());
        let mut w = Vector3::new(0.01, -0.02, 0.005);
        let mut st = TrackingState::default();
        let phi0 = angle(&(target.conjugate() * q));
        let mut saw_sat = false;
        for _ in 0..12000 {
            let out = step(&cfg, &mut st, &TrackingInput::regulate(q, w, target));
            saw_sat |= out.status.contains(Status::SATURATED);
            assert!(out.torque_b_nm.x.abs() <= 2e-4 + 1e-18);
            rk4_rigid(&jm, &mut q, &mut w, &out.torque_b_nm, 0.05);
            assert!(angle(&(target.conjugate() * q)) < phi0 + 1e-3);
        }
        assert!(saw_sat);
        assert!(angle(&(target.conjugate() * q)) < 1e-4);
        assert!(w.norm() < 1e-5);
    }

    /// Tracks a reference with time-varying rate; returns the max error angle after the first 20 s.
    fn track(ff: bool, gyro: bool, dt: f64) -> f64 {
        let jv = Vector3::new(0.05, 0.08, 0.03);
        let j = Matrix3::from_diagonal(&jv);
        let cfg = cfg64_dt(jv, 0.5, 0.9, 1.0, dt)
            .with_feedforward(ff)
            .with_gyroscopic(gyro);
        let dt = cfg.dt_s();
        let wr = |t: f64| Vector3::new(0.1 + 0.05 * (0.2 * t).sin(), -0.05, 0.08 * (0.1 * t).cos());
        let wr_dot = |t: f64| Vector3::new(0.01 * (0.2 * t).cos(), 0.0, -0.008 * (0.1 * t).sin());
        let mut q_ir = UnitQuaternion::identity();
        let mut q = q_ir;
        let mut w = wr(0.0);
        let mut st = TrackingState::default();
        let mut worst = 0.0_f64;
        for k in 0..(200.0 / dt) as usize {
            let t = k as f64 * dt;
            let inp = TrackingInput {
                q_ib: q,
                omega_ib_b: w,
                q_ir,
                omega_ir_r: wr(t),
                omega_dot_ir_r: wr_dot(t),
                attitude_valid: true,
                rate_valid: true,
                reference_valid: true,
            };
            let out = step(&cfg, &mut st, &inp);
            rk4_rigid(&j, &mut q, &mut w, &out.torque_b_nm, dt);
            // Reference kinematics q̇_ir = ½ q_ir ⊗ ω_r: midpoint rate, error O(dt³) per step.
            crate::math::propagate::propagate(&mut q_ir, &wr(t + dt / 2.0), dt);
            if t > 20.0 {
                worst = worst.max(angle(&(q_ir.conjugate() * q)));
            }
        }
        worst
    }

    #[test]
    fn tracking_with_feedforward_and_transport_term() {
        // With gyroscopic and feedforward terms the continuous-time error dynamics are exactly the PD loop,
        // so the only tracking error left is the zero-order hold of the torque: it must shrink linearly
        // with the step: a quarter of the step must give at most a third of the error (linear: a quarter),
        // and the 0.05 s error stays below 3e-4 rad. Without the feedforward or gyroscopic term the same
        // gains leave errors of order 1e-2 rad (the unmodelled torque over the loop's stiffness), so a
        // wrong sign or frame in either term fails the first bound.
        let good = track(true, true, 0.05);
        let fine = track(true, true, 0.0125);
        let no_ff = track(false, true, 0.05);
        let no_gyro = track(true, false, 0.05);
        assert!(good < 3e-4, "tracking error {good}");
        assert!(fine < good / 3.0, "ZOH scaling {fine} vs {good}");
        assert!(no_ff > 1e-2, "without feedforward {no_ff}");
        assert!(no_gyro > 1e-2, "without gyro {no_gyro}");
    }

    #[test]
    fn pid_removes_constant_disturbance_and_antiwindup_holds() {
        // Constant disturbance 1e-5 N·m about y: PD leaves θ_ss = 2d/k_p; PID drives it below 1e-5 rad in
        // 600 s (integral time constant ≈ k_p/k_i = 50 s). While saturated the integrator must not move.
        let jv = Vector3::new(0.05, 0.05, 0.05);
        let g = PdGains::design(&jv, &Vector3::repeat(0.2), &Vector3::repeat(1.0)).unwrap();
        let ki = g.kp / 50.0;
        let cfg = TrackingConfig::new(Matrix3::from_diagonal(&jv), g, Vector3::repeat(1e-3), 0.05)
            .unwrap()
            .with_integral(ki, Vector3::repeat(100.0))
            .unwrap();
        let j = Matrix3::from_diagonal(&jv);
        let d = Vector3::new(0.0, 1e-5, 0.0);
        let mut q = UnitQuaternion::identity();
        let mut w = Vector3::zeros();
        let mut st = TrackingState::default();
        for _ in 0..12000 {
            let out = step(
                &cfg,
                &mut st,
                &TrackingInput::regulate(q, w, UnitQuaternion::identity()),
            );
            rk4_rigid(&j, &mut q, &mut w, &(out.torque_b_nm + d), 0.05);
        }
        assert!(q.scaled_axis().norm() < 1e-5, "{}", q.scaled_axis().norm());
        // θ_pd = 2d/k_p for reference: the PID result must beat it by 100x.
        assert!(q.scaled_axis().norm() < 2.0 * 1e-5 / g.kp.y / 100.0);
        // Saturated: a huge error keeps the integrator where it was.
        let before = st.integral_s;
        let out = step(
            &cfg,
            &mut st,
            &TrackingInput::regulate(
                elementary_x(3.0),
                Vector3::zeros(),
                UnitQuaternion::identity(),
            ),
        );
        assert!(
            out.status
                .contains(Status::SATURATED | Status::INTEGRATOR_HELD)
        );
        assert_eq!(st.integral_s, before);
    }

    #[test]
    fn f32_matches_f64() {
        // Same input in both types: torques agree to 1e-5 relative (f32 epsilon 1.2e-7 times the ~50 flops).
        let j = Vector3::new(0.05, 0.08, 0.03);
        let c64 = cfg64(j, 0.3, 0.7, 1.0);
        let g32 = PdGains::design(
            &j.cast::<f32>(),
            &Vector3::repeat(0.3),
            &Vector3::repeat(0.7),
        )
        .unwrap();
        let c32 = TrackingConfig::new(
            Matrix3::from_diagonal(&j.cast::<f32>()),
            g32,
            Vector3::repeat(1.0),
            0.05,
        )
        .unwrap();
        let q = from_wxyz(0.9, 0.1, -0.3, 0.2).unwrap();
        let qr = from_wxyz(0.5, 0.5, 0.5, -0.5).unwrap();
        let mut i64 = TrackingInput::regulate(q, Vector3::new(0.1, -0.2, 0.05), qr);
        i64.omega_ir_r = Vector3::new(0.01, 0.02, 0.03);
        i64.omega_dot_ir_r = Vector3::new(-0.001, 0.002, 0.0);
        let i32 = TrackingInput {
            q_ib: q.cast(),
            omega_ib_b: i64.omega_ib_b.cast(),
            q_ir: qr.cast(),
            omega_ir_r: i64.omega_ir_r.cast(),
            omega_dot_ir_r: i64.omega_dot_ir_r.cast(),
            ..TrackingInput::regulate(
                UnitQuaternion::identity(),
                Vector3::zeros(),
                UnitQuaternion::identity(),
            )
        };
        let a = step(&c64, &mut TrackingState::default(), &i64).torque_b_nm;
        let b = step(&c32, &mut TrackingState::default(), &i32).torque_b_nm;
        assert!((a - b.cast::<f64>()).norm() < 1e-5 * a.norm(), "{a} {b}");
    }

    #[test]
    fn invalid_flags_give_zero_and_status() {
        let cfg = cfg64(Vector3::repeat(1.0), 0.1, 0.7, 1.0);
        let base =
            TrackingInput::regulate(elementary_x(0.5), Vector3::x(), UnitQuaternion::identity());
        let mut a = base;
        a.attitude_valid = false;
        let mut r = base;
        r.omega_ib_b.y = f64::NAN;
        let mut f = base;
        f.omega_dot_ir_r.z = f64::INFINITY;
        let mut n = base;
        n.q_ib = UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0));
        for (inp, flag) in [
            (a, Status::ATTITUDE_INVALID),
            (r, Status::RATE_INVALID),
            (f, Status::REFERENCE_INVALID),
            (n, Status::ATTITUDE_INVALID),
        ] {
            let out = step(&cfg, &mut TrackingState::default(), &inp);
            assert_eq!(out.torque_b_nm, Vector3::zeros());
            assert!(out.status.contains(flag | Status::ZEROED));
        }
        let mut o = base;
        o.omega_ib_b = Vector3::new(1e200, 1e200, -1e200);
        let out = step(&cfg, &mut TrackingState::default(), &o);
        assert!(out.status.contains(Status::OVERFLOW) && out.torque_b_nm == Vector3::zeros());
    }

    fn any_f32() -> impl Strategy<Value = f32> {
        any::<u32>().prop_map(f32::from_bits)
    }

    fn v3() -> impl Strategy<Value = Vector3<f32>> {
        (any_f32(), any_f32(), any_f32()).prop_map(|(x, y, z)| Vector3::new(x, y, z))
    }

    fn q4() -> impl Strategy<Value = UnitQuaternion<f32>> {
        (any_f32(), any_f32(), any_f32(), any_f32())
            .prop_map(|(w, x, y, z)| UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_give_finite_limited_torque(
            q in q4(), w in v3(), qr in q4(), wr in v3(), wd in v3(), z in v3(),
            flags in any::<(bool, bool, bool)>(), pid in any::<bool>(),
        ) {
            let j = Vector3::new(0.05_f32, 0.08, 0.03);
            let g = PdGains::design(&j, &Vector3::repeat(0.3), &Vector3::repeat(0.7)).unwrap();
            let lim = Vector3::new(1e-3_f32, 2e-3, 5e-4);
            let mut cfg = TrackingConfig::new(Matrix3::from_diagonal(&j), g, lim, 0.1).unwrap();
            if pid {
                cfg = cfg.with_integral(Vector3::repeat(1e-3), Vector3::repeat(5.0)).unwrap();
            }
            // Start from an arbitrary but legal integrator state (within its clamp).
            let mut st = TrackingState { integral_s: z.map(|x| if x.is_finite() { x.clamp(-5.0, 5.0) } else { 0.0 }) };
            let inp = TrackingInput { q_ib: q, omega_ib_b: w, q_ir: qr, omega_ir_r: wr, omega_dot_ir_r: wd,
                attitude_valid: flags.0, rate_valid: flags.1, reference_valid: flags.2 };
            let out = step(&cfg, &mut st, &inp);
            let t = out.torque_b_nm;
            prop_assert!(all_finite(&t));
            prop_assert!(t.x.abs() <= lim.x && t.y.abs() <= lim.y && t.z.abs() <= lim.z);
            prop_assert!(all_finite(&st.integral_s) && st.integral_s.amax() <= 5.0);
            if !(flags.0 && flags.1 && flags.2) {
                prop_assert!(t == Vector3::zeros() && out.status.contains(Status::ZEROED));
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn straight_line_quaternion_helpers_equal_math_quat(a in prop::array::uniform4(any_f32()),
                                                            b in prop::array::uniform4(any_f32()),
                                                            u in prop::array::uniform4(-1.0f32..1.0),
                                                            v in prop::array::uniform4(-1.0f32..1.0)) {
            // Arbitrary bits (NaN, ∞, denormals) and ordinary components: unit_valid must take the same
            // decision as math::quat::is_valid, and error_quat_sl must return math::quat::error_quat's bits.
            // Tolerance: none (same terms in the same order; NaN compared as NaN).
            use crate::math::quat::{error_quat, is_valid};
            let same = |x: f32, y: f32| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
            for (p, q) in [(a, b), (u, v), (a, v), (u, b)] {
                let qp = UnitQuaternion::new_unchecked(Quaternion::new(p[0], p[1], p[2], p[3]));
                let qq = UnitQuaternion::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3]));
                prop_assert_eq!(unit_valid(&qp), is_valid(&qp));
                let x = error_quat_sl(&qp, &qq);
                let y = error_quat(&qp, &qq);
                prop_assert!(same(x.w, y.w) && same(x.i, y.i) && same(x.j, y.j) && same(x.k, y.k),
                    "{:?} {:?}", x, y);
            }
        }
    }
}
