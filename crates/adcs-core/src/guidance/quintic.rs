//! Implements seed A's program trajectory (DIGEST A.11): a quintic polynomial per quaternion component,
//! seed A eq. (7), normalised to the unit sphere, eq. (8), with coefficients in closed form from the
//! boundary values of `q`, `q̇`, `q̈` at both ends.
//!
//! * **Boundary conditions** (DIGEST A.11 \[ambiguity\], Part D item 10): six per component, `μ, μ̇, μ̈` at
//!   both ends, from the attitude `q_ob` (body → orbital), the rate of the body relative to the orbital
//!   frame `ω_rel` and its body-axis derivative `ω̇_rel`: `q̇ = ½ q ⊗ ω`, `q̈ = ½ (q̇ ⊗ ω + q ⊗ ω̇)`
//!   (seed A eq. (5), DIGEST C.2). Any rates are allowed, not only rest-to-rest.
//! * **Closed form** (DIGEST A.11, eq. (15) digest note): in local time `x = t − t₀` on `[0, τ]`,
//!   `c₀ = q⁰, c₁ = q̇⁰, c₂ = q̈⁰/2` and, with `D₀ = q_k − (q⁰ + q̇⁰τ + ½q̈⁰τ²)`, `D₁ = q̇_k − (q̇⁰ + q̈⁰τ)`,
//!   `D₂ = q̈_k − q̈⁰`: `c₃ = (10D₀ − 4D₁τ + ½D₂τ²)/τ³`, `c₄ = (−15D₀ + 7D₁τ − D₂τ²)/τ⁴`,
//!   `c₅ = (6D₀ − 3D₁τ + ½D₂τ²)/τ⁵`. (The paper numbers them `c_{i,1..6}`.) Rest to rest this is
//!   `q⁰ + (q_k − q⁰)(10s³ − 15s⁴ + 6s⁵)`, `s = x/τ`: a minimum-jerk "nlerp".
//! * **Shortest path**: `q_k` (and with it `q̇_k`, `q̈_k`) is negated when `q⁰·q_k < 0`, so the rotation is
//!   the short one and `μ` stays away from 0 (for rest to rest `|μ|² ≥ ½`).
//! * **Normalisation** (eq. (8)) with the digest's derivatives, `n = |μ|`:
//!   `q̇ = μ̇/n − μ(μ·μ̇)/n³`,
//!   `q̈ = μ̈/n − 2μ̇(μ·μ̇)/n³ − μ[(μ̇·μ̇ + μ·μ̈)/n³ − 3(μ·μ̇)²/n⁵]`; then
//!   `ω_rel = 2 vec(q̃ ⊗ q̇)` and `ω̇_rel = 2 vec(q̃ ⊗ q̈)` (DIGEST C.2).
//! * **Norm guard**: where `|μ| <` [`MIN_PROGRAM_NORM`] the derivatives amplify rounding by `1/n⁵`;
//!   [`Quintic::evaluate`] returns `None` there (the caller reports it in its status).
//! * **Time origin**: a program is `μ(t) = Σ cⱼ (t − t_origin)ʲ` on `[t_start, t_end]`. Planned programs
//!   have `t_origin = t_start` (local time, seed A variant 2, eq. (15)); [`Quintic::to_absolute_time`]
//!   re-expands the same polynomial in powers of absolute time `t` (`t_origin = 0`), which is seed A's
//!   variant 1, eqs. (13)–(14).
//!
//! Cost: [`Quintic::plan`] is one division and about 120 multiply-adds; [`Quintic::evaluate`] one square
//! root, one division and about 200 multiply-adds. No trigonometry.

use crate::Real;
use crate::math::quat4::{self, add, axpy, conj_mul_vec, dot, mul_imag, scale, sub};
use crate::math::{lin3, vector::all_finite};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Smallest `|μ(t)|` for which the program is evaluated (derivatives of the normalisation scale as
/// `1/|μ|⁵`: at 0.25 that is a factor 1e3 on rounding, still far below f32 noise for `|μ̈|` of order 1).
pub const MIN_PROGRAM_NORM: f64 = 0.25;

/// One end of a program: attitude, rate and acceleration relative to the orbital frame.
///
/// ```
/// use adcs_core::guidance::quintic::BoundaryState;
/// use nalgebra::UnitQuaternion;
/// let b = BoundaryState::at_rest(UnitQuaternion::<f64>::identity());
/// assert_eq!(b.omega_rel_b.norm(), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryState<T: Real> {
    /// Attitude, body → orbital (seed A's `q`, DIGEST C.2).
    pub q_ob: UnitQuaternion<T>,
    /// Body rate relative to the orbital frame, body axes (rad/s).
    pub omega_rel_b: Vector3<T>,
    /// Body-axis derivative of `omega_rel_b` (rad/s²).
    pub omega_dot_rel_b: Vector3<T>,
}

impl<T: Real> BoundaryState<T> {
    /// At rest relative to the orbital frame (`ω_rel = ω̇_rel = 0`).
    ///
    /// ```
    /// use adcs_core::guidance::quintic::BoundaryState;
    /// use nalgebra::UnitQuaternion;
    /// let b = BoundaryState::at_rest(UnitQuaternion::<f32>::identity());
    /// assert_eq!(b.omega_dot_rel_b.norm(), 0.0);
    /// ```
    pub fn at_rest(q_ob: UnitQuaternion<T>) -> Self {
        Self {
            q_ob,
            omega_rel_b: Vector3::zeros(),
            omega_dot_rel_b: Vector3::zeros(),
        }
    }

    /// `(q, q̇, q̈)` as 4-vectors: `q̇ = ½ q ⊗ ω`, `q̈ = ½ (q̇ ⊗ ω + q ⊗ ω̇)` (seed A eq. (5) and its
    /// derivative), negated together when `negate`.
    ///
    /// ```
    /// use adcs_core::guidance::quintic::BoundaryState;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let b = BoundaryState { q_ob: UnitQuaternion::<f64>::identity(),
    ///     omega_rel_b: Vector3::new(0.2, 0.0, 0.0), omega_dot_rel_b: Vector3::zeros() };
    /// let [_, qd, qdd] = b.derivatives(false);
    /// assert!((qd.i - 0.1).abs() < 1e-15 && (qdd.w + 0.01).abs() < 1e-15);
    /// ```
    pub fn derivatives(&self, negate: bool) -> [Quaternion<T>; 3] {
        // Component-wise (math::quat4), the same expressions as `quat::qdot` and nalgebra's operators.
        let q = self.q_ob.into_inner();
        let half = T::lit(0.5);
        let qd = scale(&mul_imag(&q, &self.omega_rel_b), half);
        let qdd = scale(
            &add(
                &mul_imag(&qd, &self.omega_rel_b),
                &mul_imag(&q, &self.omega_dot_rel_b),
            ),
            half,
        );
        if negate {
            [quat4::neg(&q), quat4::neg(&qd), quat4::neg(&qdd)]
        } else {
            [q, qd, qdd]
        }
    }

    /// True when every component is finite.
    ///
    /// ```
    /// use adcs_core::guidance::quintic::BoundaryState;
    /// use nalgebra::UnitQuaternion;
    /// assert!(BoundaryState::at_rest(UnitQuaternion::<f64>::identity()).is_finite());
    /// ```
    pub fn is_finite(&self) -> bool {
        quat_finite(self.q_ob.as_ref())
            && all_finite(&self.omega_rel_b)
            && all_finite(&self.omega_dot_rel_b)
    }
}

/// Program values at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgramPoint<T: Real> {
    /// Program attitude `q_p`, body → orbital, eq. (8).
    pub q_ob: UnitQuaternion<T>,
    /// `q̇_p` (1/s).
    pub qdot: Quaternion<T>,
    /// `q̈_p` (1/s²).
    pub qddot: Quaternion<T>,
    /// `ω_p = 2 vec(q̃_p ⊗ q̇_p)`, body rate relative to the orbital frame (rad/s).
    pub omega_rel_b: Vector3<T>,
    /// `ω̇_p = 2 vec(q̃_p ⊗ q̈_p)` (rad/s²).
    pub omega_dot_rel_b: Vector3<T>,
}

/// Quintic quaternion program `μ(t) = Σ cⱼ (t − t_origin)ʲ`, valid on `[t_start, t_end]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quintic<T: Real> {
    /// Coefficients `c₀..c₅` (4-vectors, scalar part first when written out).
    pub coeff: [Quaternion<T>; 6],
    /// Origin of the power basis (s): `t_start` for local time, 0 for absolute time.
    pub t_origin_s: T,
    /// Start of validity (s).
    pub t_start_s: T,
    /// End of validity (s).
    pub t_end_s: T,
}

#[inline]
fn quat_finite<T: Real>(q: &Quaternion<T>) -> bool {
    quat4::all_finite(q)
}

#[inline(always)]
fn coeff_finite<T: Real>(c: &[Quaternion<T>; 6]) -> bool {
    let [c0, c1, c2, c3, c4, c5] = c;
    quat_finite(c0)
        && quat_finite(c1)
        && quat_finite(c2)
        && quat_finite(c3)
        && quat_finite(c4)
        && quat_finite(c5)
}

/// `((d0·k0 + d1·k1) + d2·k2)·s` per component: one closed-form coefficient (`x − y·k` is written
/// `x + y·(−k)`, which is the same floating-point number).
#[inline(always)]
fn comb3<T: Real>(d: [&Quaternion<T>; 3], k: [T; 3], s: T) -> Quaternion<T> {
    let [d0, d1, d2] = d;
    let [k0, k1, k2] = k;
    let f = |a: T, b: T, c: T| ((a * k0 + b * k1) + c * k2) * s;
    Quaternion::new(
        f(d0.w, d1.w, d2.w),
        f(d0.i, d1.i, d2.i),
        f(d0.j, d1.j, d2.j),
        f(d0.k, d1.k, d2.k),
    )
}

impl<T: Real> Quintic<T> {
    /// Plans the program from `start` at `t_start_s` to `end` at `t_start_s + duration_s`, in local time
    /// (closed form above, shortest path). `None` when an input is non-finite, the duration is not
    /// positive (or so short that `1/τ⁵` overflows), or a coefficient is non-finite.
    ///
    /// ```
    /// use adcs_core::guidance::quintic::{BoundaryState, Quintic};
    /// use adcs_core::math::quat;
    /// let a = BoundaryState::at_rest(quat::elementary_x(0.0_f64));
    /// let b = BoundaryState::at_rest(quat::elementary_x(1.0));
    /// let p = Quintic::plan(&a, &b, 0.0, 100.0).unwrap();
    /// let mid = p.evaluate(50.0).unwrap();
    /// assert!((quat::angle(&mid.q_ob) - 0.5).abs() < 1e-12);   // symmetric about the midpoint
    /// ```
    pub fn plan(
        start: &BoundaryState<T>,
        end: &BoundaryState<T>,
        t_start_s: T,
        duration_s: T,
    ) -> Option<Self> {
        if !start.is_finite() || !end.is_finite() || !t_start_s.is_finite() {
            return None;
        }
        let [p0, v0, a0] = start.derivatives(false);
        let negate = dot(&p0, end.q_ob.as_ref()) < T::zero();
        let [pk, vk, ak] = end.derivatives(negate);
        Self::plan_from_derivatives([p0, v0, a0], [pk, vk, ak], t_start_s, duration_s)
    }

    /// Closed form from explicit 4-vector boundary values `[q, q̇, q̈]` at both ends (no sign choice, no
    /// normalisation of the inputs). Same `None` cases as [`Quintic::plan`].
    ///
    /// ```
    /// use adcs_core::guidance::quintic::Quintic;
    /// use nalgebra::Quaternion;
    /// let z = Quaternion::new(0.0_f64, 0.0, 0.0, 0.0);
    /// let p = Quintic::plan_from_derivatives([Quaternion::identity(), z, z],
    ///                                        [Quaternion::new(0.0, 1.0, 0.0, 0.0), z, z], 0.0, 2.0).unwrap();
    /// let [mu, _, _] = p.evaluate_raw(1.0);
    /// assert!((mu.w - 0.5).abs() < 1e-15 && (mu.i - 0.5).abs() < 1e-15);
    /// ```
    pub fn plan_from_derivatives(
        start: [Quaternion<T>; 3],
        end: [Quaternion<T>; 3],
        t_start_s: T,
        duration_s: T,
    ) -> Option<Self> {
        if !duration_s.is_finite() || duration_s <= T::zero() || !t_start_s.is_finite() {
            return None;
        }
        let [p0, v0, a0] = start;
        let [pk, vk, ak] = end;
        let half = T::lit(0.5);
        let tau = duration_s;
        let tau2 = tau * tau;
        let inv = T::one() / tau;
        let inv2 = inv * inv;
        let inv3 = inv2 * inv;
        // D₀ = q_k − (q⁰ + q̇⁰τ + ½q̈⁰τ²), D₁τ, D₂τ² (module doc), component-wise.
        let d0 = sub(&pk, &axpy(&axpy(&p0, &v0, tau), &a0, half * tau2));
        let d1 = scale(&sub(&vk, &axpy(&v0, &a0, tau)), tau);
        let d2 = scale(&sub(&ak, &a0), tau2);
        let l = T::lit;
        let d = [&d0, &d1, &d2];
        let c3 = comb3(d, [l(10.0), l(-4.0), half], inv3);
        let c4 = comb3(d, [l(-15.0), l(7.0), l(-1.0)], inv3 * inv);
        let c5 = comb3(d, [l(6.0), l(-3.0), half], inv3 * inv2);
        let coeff = [p0, v0, scale(&a0, half), c3, c4, c5];
        let t_end_s = t_start_s + duration_s;
        if !coeff_finite(&coeff) || !t_end_s.is_finite() {
            return None;
        }
        Some(Self {
            coeff,
            t_origin_s: t_start_s,
            t_start_s,
            t_end_s,
        })
    }

    /// The same polynomial written in powers of absolute time `t` (origin 0), seed A variant 1
    /// (eqs. (13)–(14)): `cⱼ' = Σ_{k≥j} C(k, j) (−a)^{k−j} c_k` with `a = t_origin`. Mathematically
    /// identical; numerically the terms grow like `(t/τ)⁵`, the ill-conditioning seed A blames for variant
    /// 1's larger error (DIGEST A.11). Non-finite results leave the program unchanged.
    ///
    /// ```
    /// use adcs_core::guidance::quintic::{BoundaryState, Quintic};
    /// use adcs_core::math::quat;
    /// let a = BoundaryState::at_rest(quat::elementary_y(0.2_f64));
    /// let b = BoundaryState::at_rest(quat::elementary_y(0.9));
    /// let local = Quintic::plan(&a, &b, 40.0, 60.0).unwrap();
    /// let abs = local.to_absolute_time();
    /// assert_eq!(abs.t_origin_s, 0.0);
    /// let (x, y) = (local.evaluate_raw(70.0)[0], abs.evaluate_raw(70.0)[0]);
    /// assert!((x - y).norm() < 1e-12);
    /// ```
    pub fn to_absolute_time(&self) -> Self {
        let a = -self.t_origin_s;
        let [d0, d1, d2, d3, d4, d5] = &self.coeff;
        let a2 = a * a;
        let a3 = a2 * a;
        let a4 = a3 * a;
        let a5 = a4 * a;
        let l = T::lit;
        // Left-to-right sums of `d_k · (C(k, j) aᵏ⁻ʲ)`, component-wise (math::quat4).
        let coeff = [
            axpy(
                &axpy(&axpy(&axpy(&axpy(d0, d1, a), d2, a2), d3, a3), d4, a4),
                d5,
                a5,
            ),
            axpy(
                &axpy(
                    &axpy(&axpy(d1, d2, l(2.0) * a), d3, l(3.0) * a2),
                    d4,
                    l(4.0) * a3,
                ),
                d5,
                l(5.0) * a4,
            ),
            axpy(
                &axpy(&axpy(d2, d3, l(3.0) * a), d4, l(6.0) * a2),
                d5,
                l(10.0) * a3,
            ),
            axpy(&axpy(d3, d4, l(4.0) * a), d5, l(10.0) * a2),
            axpy(d4, d5, l(5.0) * a),
            *d5,
        ];
        if !coeff_finite(&coeff) {
            return *self;
        }
        Self {
            coeff,
            t_origin_s: T::zero(),
            ..*self
        }
    }

    /// Duration `t_end − t_start` (s).
    ///
    /// ```
    /// use adcs_core::guidance::quintic::{BoundaryState, Quintic};
    /// use adcs_core::math::quat;
    /// let a = BoundaryState::at_rest(quat::elementary_z(0.0_f64));
    /// let b = BoundaryState::at_rest(quat::elementary_z(2.0));
    /// let p = Quintic::plan(&a, &b, 1.0, 4.0).unwrap();
    /// // The 2 rad slew is complete at t_start + duration, and not half a second earlier.
    /// let t_end = 1.0 + p.duration_s();
    /// assert!((quat::angle(&p.evaluate(t_end).unwrap().q_ob) - 2.0).abs() < 1e-12);
    /// assert!(quat::angle(&p.evaluate(t_end - 0.5).unwrap().q_ob) < 1.99);
    /// ```
    pub fn duration_s(&self) -> T {
        self.t_end_s - self.t_start_s
    }

    /// Raw polynomial `[μ, μ̇, μ̈]` at `t_s` (Horner; no clamping, no normalisation).
    ///
    /// ```
    /// use adcs_core::guidance::quintic::{BoundaryState, Quintic};
    /// use nalgebra::UnitQuaternion;
    /// let a = BoundaryState::at_rest(UnitQuaternion::<f64>::identity());
    /// let [mu, mud, mudd] = Quintic::plan(&a, &a, 0.0, 1.0).unwrap().evaluate_raw(0.3);
    /// assert_eq!((mu.w, mud.w, mudd.w), (1.0, 0.0, 0.0));
    /// ```
    pub fn evaluate_raw(&self, t_s: T) -> [Quaternion<T>; 3] {
        let x = t_s - self.t_origin_s;
        let [c0, c1, c2, c3, c4, c5] = &self.coeff;
        let l = T::lit;
        // Horner, component-wise (math::quat4): μ = c₀ + (c₁ + (c₂ + (c₃ + (c₄ + c₅x)x)x)x)x and its
        // two derivatives, the same expressions as nalgebra's operators would evaluate.
        let mu = axpy(
            c0,
            &axpy(c1, &axpy(c2, &axpy(c3, &axpy(c4, c5, x), x), x), x),
            x,
        );
        let mud = axpy(
            c1,
            &axpy(
                &scale(c2, l(2.0)),
                &axpy(
                    &scale(c3, l(3.0)),
                    &axpy(&scale(c4, l(4.0)), c5, l(5.0) * x),
                    x,
                ),
                x,
            ),
            x,
        );
        let mudd = axpy(
            &scale(c2, l(2.0)),
            &axpy(
                &scale(c3, l(6.0)),
                &axpy(&scale(c4, l(12.0)), c5, l(20.0) * x),
                x,
            ),
            x,
        );
        [mu, mud, mudd]
    }

    /// Normalised program at `t_s`, clamped to `[t_start, t_end]` (eq. (8) with the digest's derivatives).
    /// `None` when `t_s` is NaN, a value is non-finite, or `|μ| <` [`MIN_PROGRAM_NORM`].
    ///
    /// ```
    /// use adcs_core::guidance::quintic::{BoundaryState, Quintic};
    /// use adcs_core::math::quat;
    /// let a = BoundaryState::at_rest(quat::elementary_z(0.0_f64));
    /// let b = BoundaryState::at_rest(quat::elementary_z(2.0));
    /// let p = Quintic::plan(&a, &b, 0.0, 10.0).unwrap();
    /// let end = p.evaluate(25.0).unwrap();                 // clamped to t_end
    /// assert!((quat::angle(&end.q_ob) - 2.0).abs() < 1e-12 && end.omega_rel_b.norm() < 1e-12);
    /// ```
    pub fn evaluate(&self, t_s: T) -> Option<ProgramPoint<T>> {
        // ±inf clamps to an end below; only NaN (unordered) is rejected.
        t_s.partial_cmp(&t_s)?;
        // Plain comparisons (t_s is not NaN here): `max`/`min` are libm calls on the Cortex-M4F.
        let t = if t_s < self.t_start_s {
            self.t_start_s
        } else if t_s > self.t_end_s {
            self.t_end_s
        } else {
            t_s
        };
        let [mu, mud, mudd] = self.evaluate_raw(t);
        let n2 = dot(&mu, &mu);
        if !n2.is_finite() || n2 < T::lit(MIN_PROGRAM_NORM * MIN_PROGRAM_NORM) {
            return None;
        }
        let n = n2.sqrt_hw();
        let inv_n = T::one() / n;
        let inv_n2 = inv_n * inv_n;
        let inv_n3 = inv_n2 * inv_n;
        let s = dot(&mu, &mud);
        let q = scale(&mu, inv_n);
        let qd = sub(&scale(&mud, inv_n), &scale(&mu, s * inv_n3));
        let bracket =
            (dot(&mud, &mud) + dot(&mu, &mudd)) * inv_n3 - T::lit(3.0) * s * s * (inv_n3 * inv_n2);
        let qdd = sub(
            &sub(&scale(&mudd, inv_n), &scale(&mud, T::lit(2.0) * s * inv_n3)),
            &scale(&mu, bracket),
        );
        // ω = 2 vec(q̃ ⊗ q̇), ω̇ = 2 vec(q̃ ⊗ q̈) (quat::rate_from_qdot, component-wise).
        let two = T::lit(2.0);
        let omega_rel_b = lin3::scale(&conj_mul_vec(&q, &qd), two);
        let omega_dot_rel_b = lin3::scale(&conj_mul_vec(&q, &qdd), two);
        let q_ob = UnitQuaternion::new_unchecked(q);
        if !quat_finite(&qd)
            || !quat_finite(&qdd)
            || !all_finite(&omega_rel_b)
            || !all_finite(&omega_dot_rel_b)
        {
            return None;
        }
        Some(ProgramPoint {
            q_ob,
            qdot: qd,
            qddot: qdd,
            omega_rel_b,
            omega_dot_rel_b,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::quat::{self, from_wxyz, qdot, rate_from_qdot};
    use proptest::prelude::*;

    /// The nalgebra-operator form of `plan` + `evaluate` (the code before the component-wise kernels),
    /// kept as the reference of `component_wise_equals_nalgebra_operators`.
    fn reference_plan(
        a: &BoundaryState<f64>,
        b: &BoundaryState<f64>,
        tau: f64,
    ) -> [Quaternion<f64>; 6] {
        let der = |s: &BoundaryState<f64>, neg: bool| {
            let q = s.q_ob.into_inner();
            let qd = qdot(&s.q_ob, &s.omega_rel_b);
            let qdd = (qd * Quaternion::from_imag(s.omega_rel_b)
                + q * Quaternion::from_imag(s.omega_dot_rel_b))
                * 0.5;
            if neg { [-q, -qd, -qdd] } else { [q, qd, qdd] }
        };
        let [p0, v0, a0] = der(a, false);
        let [pk, vk, ak] = der(b, p0.dot(b.q_ob.as_ref()) < 0.0);
        let (tau2, inv) = (tau * tau, 1.0 / tau);
        let (inv2, inv3) = (inv * inv, inv * inv * inv);
        let d0 = pk - (p0 + v0 * tau + a0 * (0.5 * tau2));
        let d1 = (vk - (v0 + a0 * tau)) * tau;
        let d2 = (ak - a0) * tau2;
        [
            p0,
            v0,
            a0 * 0.5,
            (d0 * 10.0 - d1 * 4.0 + d2 * 0.5) * inv3,
            (d0 * -15.0 + d1 * 7.0 - d2) * (inv3 * inv),
            (d0 * 6.0 - d1 * 3.0 + d2 * 0.5) * (inv3 * inv2),
        ]
    }

    fn reference_evaluate(
        c: &[Quaternion<f64>; 6],
        x: f64,
    ) -> (UnitQuaternion<f64>, Vector3<f64>, Vector3<f64>) {
        let [c0, c1, c2, c3, c4, c5] = *c;
        let mu = c0 + (c1 + (c2 + (c3 + (c4 + c5 * x) * x) * x) * x) * x;
        let mud = c1 + (c2 * 2.0 + (c3 * 3.0 + (c4 * 4.0 + c5 * (5.0 * x)) * x) * x) * x;
        let mudd = c2 * 2.0 + (c3 * 6.0 + (c4 * 12.0 + c5 * (20.0 * x)) * x) * x;
        let n = mu.dot(&mu).sqrt();
        let inv_n = 1.0 / n;
        let (inv_n2, inv_n3) = (inv_n * inv_n, inv_n * inv_n * inv_n);
        let s = mu.dot(&mud);
        let qd = mud * inv_n - mu * (s * inv_n3);
        let br = (mud.dot(&mud) + mu.dot(&mudd)) * inv_n3 - 3.0 * s * s * (inv_n3 * inv_n2);
        let qdd = mudd * inv_n - mud * (2.0 * s * inv_n3) - mu * br;
        let q = UnitQuaternion::new_unchecked(mu * inv_n);
        (q, rate_from_qdot(&q, &qd), rate_from_qdot(&q, &qdd))
    }

    #[test]
    fn component_wise_equals_nalgebra_operators() {
        // The quat4 kernels evaluate nalgebra's expressions in nalgebra's order: coefficients and program
        // values are equal as floating-point numbers (tolerance 0), at general boundary conditions.
        let a = BoundaryState {
            q_ob: q64(0.557, 0.663, 0.470, -0.171),
            omega_rel_b: Vector3::new(0.01, -0.02, 0.005),
            omega_dot_rel_b: Vector3::new(1e-4, 2e-4, -3e-4),
        };
        let b = BoundaryState {
            q_ob: q64(-0.008, -0.003, -0.927, 0.375), // opposite sign: exercises the negation
            omega_rel_b: Vector3::new(-0.004, 0.0, 0.012),
            omega_dot_rel_b: Vector3::new(0.0, -1e-4, 5e-5),
        };
        let p = Quintic::plan(&a, &b, 0.0, 37.0).unwrap();
        let want = reference_plan(&a, &b, 37.0);
        assert_eq!(p.coeff, want);
        for t in [0.0, 3.3, 18.5, 29.0, 37.0] {
            let pt = p.evaluate(t).unwrap();
            let (q, w, wd) = reference_evaluate(&want, t);
            assert_eq!(
                (pt.q_ob, pt.omega_rel_b, pt.omega_dot_rel_b),
                (q, w, wd),
                "t {t}"
            );
        }
    }

    fn q64(w: f64, x: f64, y: f64, z: f64) -> UnitQuaternion<f64> {
        from_wxyz(w, x, y, z).unwrap()
    }

    /// Seed A (10a) and (10b), printed values normalised.
    fn ex10() -> (UnitQuaternion<f64>, UnitQuaternion<f64>) {
        (
            q64(0.557, 0.663, 0.470, -0.171),
            q64(0.008, 0.003, 0.927, -0.375),
        )
    }

    #[test]
    fn rest_to_rest_is_minimum_jerk_nlerp() {
        // DIGEST A.11: μ = q0 + (qk − q0)(10s³ − 15s⁴ + 6s⁵). Tolerance 1e-14: a handful of f64 roundings
        // on O(1) values.
        let (qa, qb) = ex10();
        let p = Quintic::plan(
            &BoundaryState::at_rest(qa),
            &BoundaryState::at_rest(qb),
            5.0,
            200.0,
        )
        .unwrap();
        for s in [0.0_f64, 0.1, 0.37, 0.5, 0.81, 1.0] {
            let h = 10.0 * s * s * s - 15.0 * s.powi(4) + 6.0 * s.powi(5);
            let want = qa.into_inner() + (qb.into_inner() - qa.into_inner()) * h;
            let [mu, _, _] = p.evaluate_raw(5.0 + 200.0 * s);
            assert!((mu - want).norm() < 1e-14, "s = {s}");
        }
    }

    #[test]
    fn shortest_path_sign_flip() {
        // q_k given with the "long way" sign: the program must still rotate by the short angle (119.2°),
        // and |μ|² ≥ ½ throughout (tolerance 1e-12).
        let (qa, qb) = ex10();
        let qb_neg = UnitQuaternion::new_unchecked(-qb.into_inner());
        let p = Quintic::plan(
            &BoundaryState::at_rest(qa),
            &BoundaryState::at_rest(qb_neg),
            0.0,
            1.0,
        )
        .unwrap();
        let end = p.evaluate_raw(1.0)[0];
        assert!((end - qb.into_inner()).norm() < 1e-12);
        for k in 0..=20 {
            let mu = p.evaluate_raw(k as f64 / 20.0)[0];
            assert!(mu.norm_squared() >= 0.5 - 1e-12);
        }
        let mid = p.evaluate(0.5).unwrap();
        assert!((quat::phi(&qa, &mid.q_ob).to_degrees() - 119.2 / 2.0).abs() < 0.1);
    }

    #[test]
    fn general_boundary_conditions_are_met() {
        // Non-zero rates and accelerations at both ends: μ, μ̇, μ̈ match the boundary 4-vectors, and the
        // normalised program returns the boundary ω and ω̇ (q, q̇, q̈ consistent with a unit quaternion).
        // Tolerance 1e-10: the coefficients carry 1/τ⁵ with τ = 30, values O(1).
        let a = BoundaryState {
            q_ob: q64(0.557, 0.663, 0.470, -0.171),
            omega_rel_b: Vector3::new(0.01, -0.02, 0.005),
            omega_dot_rel_b: Vector3::new(1e-4, 2e-4, -3e-4),
        };
        let b = BoundaryState {
            q_ob: q64(0.008, 0.003, 0.927, -0.375),
            omega_rel_b: Vector3::new(-0.004, 0.0, 0.012),
            omega_dot_rel_b: Vector3::new(0.0, -1e-4, 5e-5),
        };
        let p = Quintic::plan(&a, &b, 100.0, 30.0).unwrap();
        let [sa, sb] = [a.derivatives(false), b.derivatives(false)];
        let [m0, md0, mdd0] = p.evaluate_raw(100.0);
        let [m1, md1, mdd1] = p.evaluate_raw(130.0);
        for (g, w) in [m0, md0, mdd0, m1, md1, mdd1]
            .iter()
            .zip(sa.iter().chain(sb.iter()))
        {
            assert!((g - w).norm() < 1e-10, "{g:?} vs {w:?}");
        }
        for (t, s) in [(100.0, &a), (130.0, &b)] {
            let pt = p.evaluate(t).unwrap();
            assert!((pt.omega_rel_b - s.omega_rel_b).norm() < 1e-10);
            assert!((pt.omega_dot_rel_b - s.omega_dot_rel_b).norm() < 1e-10);
            assert!(quat::phi(&pt.q_ob, &s.q_ob) < 1e-10);
        }
    }

    #[test]
    fn closed_form_c4_c6_literal() {
        // Scalar check of the (15) closed form against boundary values by hand: one component with
        // q⁰ = 1, q̇⁰ = 0.5, q̈⁰ = −0.2, end q = 2, q̇ = 0, q̈ = 0.1, τ = 2.
        // D0 = 2 − (1 + 1 − 0.4) = 0.4, D1τ = (0 − (0.5 − 0.4))·2 = −0.2, D2τ² = 0.3·4 = 1.2.
        // c4 = (4 + 0.8 + 0.6)/8 = 0.675, c5 = (−6 − 1.4 − 1.2)/16 = −0.5375, c6 = (2.4 + 0.6 + 0.6)/32 = 0.1125.
        let s = |x: f64| Quaternion::new(x, 0.0, 0.0, 0.0);
        let p = Quintic::plan_from_derivatives(
            [s(1.0), s(0.5), s(-0.2)],
            [s(2.0), s(0.0), s(0.1)],
            0.0,
            2.0,
        )
        .unwrap();
        let got: [f64; 6] = core::array::from_fn(|k| p.coeff.get(k).map_or(f64::NAN, |c| c.w));
        let want = [1.0, 0.5, -0.1, 0.675, -0.5375, 0.1125];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-15, "{got:?}");
        }
        // And the polynomial meets the end conditions.
        let [m, md, mdd] = p.evaluate_raw(2.0);
        assert!((m.w - 2.0).abs() < 1e-14 && md.w.abs() < 1e-14 && (mdd.w - 0.1).abs() < 1e-14);
    }

    #[test]
    fn omega_matches_finite_differences() {
        // ω_p from q̇_p equals 2 vec(q̃ ⊗ Δq/Δt) by central differences of q_p; and ω̇_p equals central
        // differences of ω_p. h = 1e-3 s on a 60 s programme: truncation ~h²·|q⃛| ≈ 1e-9, rounding
        // ~1e-16/h ≈ 1e-13; tolerance 1e-8 relative to rates of order 1e-2.
        let a = BoundaryState {
            q_ob: q64(0.557, 0.663, 0.470, -0.171),
            omega_rel_b: Vector3::new(0.01, 0.0, -0.01),
            omega_dot_rel_b: Vector3::zeros(),
        };
        let b = BoundaryState::at_rest(q64(0.008, 0.003, 0.927, -0.375));
        let p = Quintic::plan(&a, &b, 0.0, 60.0).unwrap();
        let h = 1e-3;
        for t in [5.0, 17.3, 30.0, 44.4] {
            let (m, c, pl) = (
                p.evaluate(t - h).unwrap(),
                p.evaluate(t).unwrap(),
                p.evaluate(t + h).unwrap(),
            );
            let qd_fd = (pl.q_ob.into_inner() - m.q_ob.into_inner()) / (2.0 * h);
            assert!((qd_fd - c.qdot).norm() < 1e-8);
            let w_fd = rate_from_qdot(&c.q_ob, &qd_fd);
            assert!((w_fd - c.omega_rel_b).norm() < 1e-8, "t {t}");
            let wd_fd = (pl.omega_rel_b - m.omega_rel_b) / (2.0 * h);
            assert!((wd_fd - c.omega_dot_rel_b).norm() < 1e-8, "t {t}");
            let qdd_fd = (pl.qdot - m.qdot) / (2.0 * h);
            assert!((qdd_fd - c.qddot).norm() < 1e-8);
            // Unit norm and the constraint q·q̇ = 0.
            assert!(
                (c.q_ob.norm() - 1.0).abs() < 1e-15 && c.q_ob.as_ref().dot(&c.qdot).abs() < 1e-16
            );
        }
    }

    #[test]
    fn absolute_time_equals_local_in_f64_and_degrades_in_f32() {
        // Variant 1 representation: same polynomial. In f64 late in a 300 s manoeuvre the re-expanded form
        // agrees to 1e-7 (terms ~ (2T/τ)⁵ ≈ 3e9 times ε); in f32 the same programme is badly off — the
        // ill-conditioning seed A describes. The f32 check asserts the error exceeds 1e-3 (it is not a
        // tolerance but the expected failure).
        let (qa, qb) = ex10();
        let a = BoundaryState::at_rest(qa);
        let b = BoundaryState::at_rest(qb);
        let local = Quintic::plan(&a, &b, 292.5, 7.5).unwrap();
        let abs = local.to_absolute_time();
        for t in [292.5, 295.0, 300.0] {
            let d = (local.evaluate_raw(t)[0] - abs.evaluate_raw(t)[0]).norm();
            assert!(d < 1e-6, "f64 {d}");
        }
        let a32 = BoundaryState::at_rest(qa.cast::<f32>());
        let b32 = BoundaryState::at_rest(qb.cast::<f32>());
        let local32 = Quintic::plan(&a32, &b32, 292.5, 7.5).unwrap();
        let abs32 = local32.to_absolute_time();
        let d32 = (local32.evaluate_raw(296.0)[0] - abs32.evaluate_raw(296.0)[0]).norm();
        assert!(d32 > 1e-3, "f32 absolute-time error {d32}");
    }

    #[test]
    fn f32_within_tolerance_of_f64() {
        // Local-time programme in f32 vs f64: attitude within 3e-6 rad (Horner near s = 1 sums terms
        // 10, −15, 6 times |q_k − q⁰| ≈ 2, so rounding reaches ~30 ε ≈ 2e-6), rate within 1e-7 rad/s and
        // acceleration within 1e-8 rad/s² (the same relative error on rates ~1e-2 and accelerations ~1e-4).
        let (qa, qb) = ex10();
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
        for t in [0.0, 50.0, 150.0, 299.0] {
            let (x, y) = (p64.evaluate(t).unwrap(), p32.evaluate(t as f32).unwrap());
            let e = quat::phi(&x.q_ob, &y.q_ob.cast::<f64>());
            assert!(e < 3e-6, "t {t} phi {e}");
            assert!((x.omega_rel_b - y.omega_rel_b.cast::<f64>()).norm() < 1e-7);
            assert!((x.omega_dot_rel_b - y.omega_dot_rel_b.cast::<f64>()).norm() < 1e-8);
        }
    }

    #[test]
    fn degenerate_inputs() {
        let a = BoundaryState::at_rest(UnitQuaternion::<f64>::identity());
        // Zero, negative, NaN duration.
        for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(Quintic::plan(&a, &a, 0.0, d).is_none(), "{d}");
        }
        // Duration so short that 1/τ⁵ overflows in f32.
        let a32 = BoundaryState::at_rest(UnitQuaternion::<f32>::identity());
        let b32 = BoundaryState::at_rest(quat::elementary_x(1.0_f32));
        assert!(Quintic::plan(&a32, &b32, 0.0, 1e-9).is_none());
        // NaN rate.
        let mut bad = a;
        bad.omega_rel_b.x = f64::NAN;
        assert!(Quintic::plan(&bad, &a, 0.0, 1.0).is_none());
        // NaN time at evaluation.
        let p = Quintic::plan(&a, &a, 0.0, 1.0).unwrap();
        assert!(p.evaluate(f64::NAN).is_none());
    }

    #[test]
    fn norm_guard_near_zero() {
        // Opposite unit quaternions with huge end rates pull μ through the origin region: evaluation must
        // refuse (None) rather than return amplified garbage. Raw 4-vectors let us force μ(½) = 0 exactly:
        // q0 = (1,0,0,0), qk = (−1,0,0,0) rest to rest without the sign choice: μ(½) = 0.
        let z = Quaternion::new(0.0, 0.0, 0.0, 0.0);
        let p = Quintic::plan_from_derivatives(
            [Quaternion::identity(), z, z],
            [-Quaternion::identity(), z, z],
            0.0,
            10.0,
        )
        .unwrap();
        assert!(p.evaluate_raw(5.0)[0].norm() < 1e-15);
        assert!(p.evaluate(5.0).is_none());
        assert!(p.evaluate(0.0).is_some());
    }

    proptest! {
        #[test]
        fn arbitrary_bits_never_panic(bits in prop::array::uniform16(any::<u32>()), t in any::<u32>()) {
            let f = |k: usize| f32::from_bits(bits.get(k).copied().unwrap_or(0));
            let q = |k: usize| UnitQuaternion::new_unchecked(Quaternion::new(f(k), f(k + 1), f(k + 2), f(k + 3)));
            let a = BoundaryState { q_ob: q(0), omega_rel_b: Vector3::new(f(4), f(5), f(6)),
                                    omega_dot_rel_b: Vector3::new(f(7), 0.0, 0.0) };
            let b = BoundaryState { q_ob: q(8), omega_rel_b: Vector3::new(f(12), f(13), f(14)),
                                    omega_dot_rel_b: Vector3::zeros() };
            if let Some(p) = Quintic::plan(&a, &b, 0.0, f(15)) {
                prop_assert!(p.coeff.iter().all(quat_finite));
                if let Some(pt) = p.evaluate(f32::from_bits(t)) {
                    prop_assert!(quat_finite(pt.q_ob.as_ref()));
                    prop_assert!(all_finite(&pt.omega_rel_b) && all_finite(&pt.omega_dot_rel_b));
                    prop_assert!((pt.q_ob.norm() - 1.0).abs() < 1e-3);
                }
            }
        }
    }
}
