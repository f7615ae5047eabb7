//! Simulation state, zero-order-hold inputs and state derivative.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Truth state of a spacecraft with `N` reaction wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const N: usize> {
    /// Attitude `q_ib` (body → inertial components). Unit after every step; inside an RK4 step the stage
    /// values deviate from unit norm by O((|ω|h)²).
    pub q_ib: Quaternion<f64>,
    /// Absolute angular velocity, body axes (rad/s).
    pub omega_ib_b: Vector3<f64>,
    /// Wheel speeds relative to the body (rad/s), as a tachometer measures them.
    pub wheel_speed_rad_s: [f64; N],
    /// Position of the centre of mass, inertial (m).
    pub r_i_m: Vector3<f64>,
    /// Velocity of the centre of mass, inertial (m/s).
    pub v_i_m_s: Vector3<f64>,
}

impl<const N: usize> State<N> {
    /// Identity attitude, zero rates and wheel speeds, at `r_i_m`, `v_i_m_s`.
    ///
    /// ```
    /// use adcs_sim::dynamics::State;
    /// use nalgebra::Vector3;
    /// let x = State::<2>::at_rest(Vector3::new(7e6, 0.0, 0.0), Vector3::new(0.0, 7.5e3, 0.0));
    /// assert_eq!(x.wheel_speed_rad_s, [0.0; 2]);
    /// ```
    pub fn at_rest(r_i_m: Vector3<f64>, v_i_m_s: Vector3<f64>) -> Self {
        Self {
            q_ib: Quaternion::identity(),
            omega_ib_b: Vector3::zeros(),
            wheel_speed_rad_s: [0.0; N],
            r_i_m,
            v_i_m_s,
        }
    }

    /// Same state with attitude `q_ib`.
    ///
    /// ```
    /// use adcs_sim::dynamics::State;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    /// let x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_attitude(q);
    /// assert_eq!(x.attitude(), q);
    /// ```
    pub fn with_attitude(mut self, q_ib: UnitQuaternion<f64>) -> Self {
        self.q_ib = q_ib.into_inner();
        self
    }

    /// Same state with body rate `omega_ib_b`.
    ///
    /// ```
    /// use adcs_sim::dynamics::State;
    /// use nalgebra::Vector3;
    /// let x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_rate(Vector3::x());
    /// assert_eq!(x.omega_ib_b, Vector3::x());
    /// ```
    pub fn with_rate(mut self, omega_ib_b: Vector3<f64>) -> Self {
        self.omega_ib_b = omega_ib_b;
        self
    }

    /// The attitude normalised (identity if the stored quaternion is degenerate or non-finite).
    ///
    /// ```
    /// use adcs_sim::dynamics::State;
    /// use nalgebra::{Quaternion, Vector3};
    /// let mut x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros());
    /// x.q_ib = Quaternion::new(2.0, 0.0, 0.0, 0.0);
    /// assert_eq!(x.attitude().w, 1.0);
    /// ```
    pub fn attitude(&self) -> UnitQuaternion<f64> {
        adcs_core::math::quat::normalize(self.q_ib).unwrap_or_else(UnitQuaternion::identity)
    }

    /// Rotates inertial components into body axes with `q/|q|`: `v_b = q* ⊗ v_i ⊗ q / |q|²` (valid for the
    /// non-unit stage quaternions of an RK4 step, no square root).
    ///
    /// ```
    /// use adcs_sim::dynamics::State;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::FRAC_PI_2);
    /// let x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_attitude(q);
    /// // Body x points along inertial y, so inertial y is body x.
    /// assert!((x.to_body(&Vector3::y()) - Vector3::x()).norm() < 1e-15);
    /// ```
    #[inline]
    pub fn to_body(&self, v_i: &Vector3<f64>) -> Vector3<f64> {
        let q = &self.q_ib;
        let n2 = q.norm_squared();
        // Rotation by the conjugate: v' = v + 2w (v × u) + 2 u × (u × v)·… written for q* = (w, −u).
        let u = -q.imag();
        let w = q.w;
        let t = u.cross(v_i) * 2.0;
        (v_i * n2 + t * w + u.cross(&t)) / n2
    }

    /// The inertial → body rotation matrix of `q/|q|` (valid for non-unit stage quaternions, no square
    /// root): one matrix for several vectors is cheaper than [`State::to_body`] on each.
    ///
    /// ```
    /// use adcs_sim::dynamics::State;
    /// use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    /// let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.7);
    /// let mut x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_attitude(q);
    /// x.q_ib *= 1.3; // not unit
    /// let v = Vector3::new(0.3, -1.0, 2.0);
    /// assert!((x.body_from_inertial() * v - x.to_body(&v)).norm() < 1e-15);
    /// ```
    #[inline]
    pub fn body_from_inertial(&self) -> Matrix3<f64> {
        let q = &self.q_ib;
        let (w, x, y, z) = (q.w, q.i, q.j, q.k);
        let n2 = q.norm_squared();
        let k = 1.0 / n2;
        let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
        let (xy, xz, yz, wx, wy, wz) = (x * y, x * z, y * z, w * x, w * y, w * z);
        // Transpose of the body → inertial matrix of q.
        Matrix3::new(
            (ww + xx - yy - zz) * k,
            2.0 * (xy + wz) * k,
            2.0 * (xz - wy) * k,
            2.0 * (xy - wz) * k,
            (ww - xx + yy - zz) * k,
            2.0 * (yz + wx) * k,
            2.0 * (xz + wy) * k,
            2.0 * (yz - wx) * k,
            (ww - xx - yy + zz) * k,
        )
    }

    /// Rotates body components into inertial axes with `q/|q|`.
    ///
    /// ```
    /// use adcs_sim::dynamics::State;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::FRAC_PI_2);
    /// let x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_attitude(q);
    /// assert!((x.to_inertial(&Vector3::x()) - Vector3::y()).norm() < 1e-15);
    /// ```
    #[inline]
    pub fn to_inertial(&self, v_b: &Vector3<f64>) -> Vector3<f64> {
        let q = &self.q_ib;
        let n2 = q.norm_squared();
        let u = q.imag();
        let w = q.w;
        let t = u.cross(v_b) * 2.0;
        (v_b * n2 + t * w + u.cross(&t)) / n2
    }
}

/// Inputs held constant over an integration step (zero-order hold between flight-software ticks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs<const N: usize> {
    /// Ideal control torque on the body (N·m, body axes), e.g. seed A's `M_upr`.
    pub torque_b_nm: Vector3<f64>,
    /// Magnetorquer dipole (A·m², body axes); the environment applies `L × B`.
    pub dipole_b_am2: Vector3<f64>,
    /// Motor torque on each rotor about its axis (N·m); the body receives the reaction `−τ a`.
    pub wheel_motor_torque_nm: [f64; N],
}

impl<const N: usize> Default for Inputs<N> {
    fn default() -> Self {
        Self {
            torque_b_nm: Vector3::zeros(),
            dipole_b_am2: Vector3::zeros(),
            wheel_motor_torque_nm: [0.0; N],
        }
    }
}

/// Time derivative of a [`State`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivative<const N: usize> {
    /// `q̇_ib`.
    pub q_ib: Quaternion<f64>,
    /// `ω̇_ib_b` (rad/s², body axes, derivative in body axes).
    pub omega_ib_b: Vector3<f64>,
    /// `Ω̇_k` (rad/s²).
    pub wheel_speed_rad_s: [f64; N],
    /// `ṙ_i` (m/s).
    pub r_i_m: Vector3<f64>,
    /// `v̇_i` (m/s²).
    pub v_i_m_s: Vector3<f64>,
}

impl<const N: usize> State<N> {
    /// `self + h·d`, component-wise.
    #[inline(always)]
    pub(crate) fn add_scaled(&self, d: &Derivative<N>, h: f64) -> Self {
        let mut ws = self.wheel_speed_rad_s;
        for (w, dw) in ws.iter_mut().zip(d.wheel_speed_rad_s.iter()) {
            *w += dw * h;
        }
        Self {
            q_ib: self.q_ib + d.q_ib * h,
            omega_ib_b: self.omega_ib_b + d.omega_ib_b * h,
            wheel_speed_rad_s: ws,
            r_i_m: self.r_i_m + d.r_i_m * h,
            v_i_m_s: self.v_i_m_s + d.v_i_m_s * h,
        }
    }
}

impl<const N: usize> Derivative<N> {
    /// `self + h·d`.
    #[inline(always)]
    pub(crate) fn add_scaled(&self, d: &Self, h: f64) -> Self {
        let mut ws = self.wheel_speed_rad_s;
        for (w, dw) in ws.iter_mut().zip(d.wheel_speed_rad_s.iter()) {
            *w += dw * h;
        }
        Self {
            q_ib: self.q_ib + d.q_ib * h,
            omega_ib_b: self.omega_ib_b + d.omega_ib_b * h,
            wheel_speed_rad_s: ws,
            r_i_m: self.r_i_m + d.r_i_m * h,
            v_i_m_s: self.v_i_m_s + d.v_i_m_s * h,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_match_nalgebra_and_tolerate_scale() {
        let q = UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0);
        let mut x = State::<0>::at_rest(Vector3::zeros(), Vector3::zeros()).with_attitude(q);
        let v = Vector3::new(1.0, -2.0, 0.5);
        // Tolerance: rounding of two quaternion products (1e-15 relative).
        assert!((x.to_body(&v) - q.inverse_transform_vector(&v)).norm() < 1e-15 * v.norm() * 4.0);
        assert!((x.to_inertial(&v) - q.transform_vector(&v)).norm() < 1e-15 * v.norm() * 4.0);
        x.q_ib *= 1.001;
        assert!((x.to_body(&v) - q.inverse_transform_vector(&v)).norm() < 1e-14);
    }
}
