//! Reference models of the flight cycle: the geomagnetic field (IGRF-14) and the Sun direction, both
//! inertial, at the spacecraft position and the on-board epoch.
//!
//! * **Field.** IGRF-14 ([`crate::models::igrf`]) is evaluated every `igrf_period_steps` cycles and
//!   extrapolated linearly in between: the field turns by up to about 0.13°/s along a LEO orbit, so a
//!   value held for a period would be off by that turn times the period, while the linear extrapolation
//!   leaves only its second-order term. The coefficients (secular variation at most 0.4 nT/day) are
//!   refreshed every [`IGRF_COEFFS_PERIOD`] field evaluations.
//! * **Sun.** The Sun direction in J2000 ([`crate::models::sun`]) moves about 1°/day: evaluated at the
//!   field's rate and held between evaluations.

use super::{FswParams, FswState};
use crate::Real;
use crate::math::vector::all_finite;
use crate::models::igrf;
use crate::models::{frames, sun, time::Epoch};
use nalgebra::Vector3;

/// Field evaluations between two refreshes of the IGRF coefficients (60: once a minute at the 1 Hz of
/// `example_params`).
pub const IGRF_COEFFS_PERIOD: u32 = 60;

/// `|r|` between 100 km above the IGRF reference sphere (6 471.2 km) and 100 000 km: where a spacecraft can
/// be; the magnetometer monitor's magnitude test runs only there.
pub(super) fn orbital_radius<T: Real>(r_i_m: &Vector3<T>) -> bool {
    let r2 = crate::math::lin3::norm_sq(r_i_m);
    r2 >= T::lit(6.4712e6 * 6.4712e6) && r2 <= T::lit(1e8 * 1e8)
}

/// Updates the IGRF reference (every `igrf_period_steps`, extrapolated in between); `None` without a
/// position. Out of line: its ~1 KiB of locals (the coefficient set) then do not add to the stack frame
/// of the estimator and laws of the cycle (the firmware probe's stack analysis checks the total).
#[inline(never)]
pub(super) fn field<T: Real>(
    cfg: &FswParams<T>,
    st: &mut FswState<T>,
    epoch: Epoch,
    r_i_m: Option<Vector3<T>>,
) -> Option<Vector3<T>> {
    let r = r_i_m?;
    if st.igrf_countdown == 0 || !st.b_ref_valid {
        if st.igrf_coeffs_countdown == 0 {
            st.igrf_coeffs.update_at(epoch);
            st.igrf_coeffs_epoch = epoch;
            st.igrf_coeffs_countdown = IGRF_COEFFS_PERIOD;
        }
        st.igrf_coeffs_countdown -= 1;
        let rot_ie = frames::rot_i_e::<T>(epoch);
        let r_e = crate::math::lin3::mat_tr_vec(&rot_ie, &r);
        let (b_e, status) = igrf::field_ecef_with(&st.igrf_coeffs, &r_e, cfg.igrf_degree);
        if !status.position_valid {
            st.b_ref_valid = false;
            return None;
        }
        let b_i = crate::math::lin3::mat_vec(&rot_ie, &b_e);
        st.b_ref_have_two = st.b_ref_valid;
        st.b_ref_prev_i = st.b_ref_last_i;
        st.b_ref_last_i = b_i;
        st.b_ref_valid = true;
        st.igrf_countdown = cfg.igrf_period_steps;
        st.igrf_age = 0;
    }
    st.igrf_countdown = st.igrf_countdown.saturating_sub(1);
    let b = if st.b_ref_have_two {
        let f = T::lit(f64::from(st.igrf_age)) / T::lit(f64::from(cfg.igrf_period_steps));
        st.b_ref_last_i + (st.b_ref_last_i - st.b_ref_prev_i) * f
    } else {
        st.b_ref_last_i
    };
    st.igrf_age = st.igrf_age.saturating_add(1);
    Some(b)
}

/// The Sun direction (inertial, unit), evaluated with the field (every `igrf_period_steps`) and held in
/// between.
pub(super) fn sun_direction<T: Real>(
    cfg: &FswParams<T>,
    st: &mut FswState<T>,
    epoch: Epoch,
) -> Vector3<T> {
    if st.sun_countdown == 0 || !st.sun_valid {
        st.sun_i = sun::sun_j2000::<T>(epoch).u;
        st.sun_valid = all_finite(&st.sun_i);
        st.sun_countdown = cfg.igrf_period_steps;
    }
    st.sun_countdown = st.sun_countdown.saturating_sub(1);
    st.sun_i
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The window of plausible orbital radii, against the IGRF reference radius 6 371.2 km: 0.6 Earth
    /// radii (a GNSS glitch) and 2e8 m are outside, 6 800 km inside.
    #[test]
    fn orbital_radius_window() {
        assert!(orbital_radius(&Vector3::new(6.8e6_f64, 0.0, 0.0)));
        assert!(!orbital_radius(&Vector3::new(0.6 * 6.3712e6_f64, 0.0, 0.0)));
        assert!(!orbital_radius(&Vector3::new(2e8_f64, 0.0, 0.0)));
        assert!(!orbital_radius(&Vector3::new(f64::NAN, 0.0, 7e6)));
    }
}
