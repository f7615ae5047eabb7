//! Quaternion kinematics relative to a rotating reference frame: seed B eq. (2) kinematic rows
//! (DIGEST C.3, eq. (C-1)): `2Q̇ = Q ∘ ω − ω_f ∘ Q`, with `Q = q_fb` (body → frame f), `ω` the absolute body
//! rate in body axes and `ω_f` the absolute rate of frame f in f components (`(0, 0, ω_E)` for the
//! Greenwich frame). With `ω_f = 0` it is the inertial form `q̇ = ½ q ⊗ ω` of seed A eq. (5).
//!
//! For a step with constant rates, `adcs_core::math::propagate::propagate_rotating_frame` is the exact
//! solution; this derivative is for integrating such an attitude inside an RK4 state.

use nalgebra::{Quaternion, Vector3};

/// `Q̇ = ½ (Q ∘ ω_b − ω_f ∘ Q)`.
///
/// ```
/// use adcs_sim::dynamics::kinematics::qdot_rotating_frame;
/// use nalgebra::{Quaternion, Vector3};
/// // An inertially fixed body seen from a frame spinning about z turns backwards about z.
/// let d = qdot_rotating_frame(&Quaternion::identity(), &Vector3::zeros(), &Vector3::new(0.0, 0.0, 0.2));
/// assert_eq!(d, Quaternion::new(0.0, 0.0, 0.0, -0.1));
/// ```
#[inline]
pub fn qdot_rotating_frame(
    q_fb: &Quaternion<f64>,
    omega_b: &Vector3<f64>,
    omega_f_f: &Vector3<f64>,
) -> Quaternion<f64> {
    (q_fb * Quaternion::from_imag(*omega_b) - Quaternion::from_imag(*omega_f_f) * q_fb) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_seed_b_printed_rows() {
        // Seed B eq. (2), kinematic rows as printed (DIGEST B.2), with a literal state.
        let (q0, q1, q2, q3) = (0.5, 0.5, -0.5, 0.5);
        let (w1, w2, w3, we) = (0.01, -0.02, 0.03, 7.292115e-5);
        let d = qdot_rotating_frame(
            &Quaternion::new(q0, q1, q2, q3),
            &Vector3::new(w1, w2, w3),
            &Vector3::new(0.0, 0.0, we),
        );
        let printed = [
            0.5 * (-q1 * w1 - q2 * w2 - q3 * (w3 - we)),
            0.5 * (q0 * w1 + q2 * (w3 + we) - q3 * w2),
            0.5 * (q0 * w2 + q3 * w1 - q1 * (w3 + we)),
            0.5 * (q0 * (w3 - we) + q1 * w2 - q2 * w1),
        ];
        let got = [d.w, d.i, d.j, d.k];
        for (g, p) in got.iter().zip(printed) {
            // Tolerance: rounding of a handful of products of O(1e-2) terms.
            assert!((g - p).abs() < 1e-17, "{g} vs {p}");
        }
    }
}
