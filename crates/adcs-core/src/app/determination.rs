//! Attitude determination of the flight cycle: the knowledge (attitude, rate, bias, their flags) the
//! laws use.
//!
//! The MEKF ([`crate::estimation::mekf`]) propagated with the screened gyro rate (or its substitute) and
//! updated with the magnetometer and the Sun sensor against the reference models; initialised (and
//! re-initialised on divergence) from TRIAD ([`crate::estimation::triad`]). While the gyro is beyond its
//! range the filter restarts from TRIAD every cycle (module doc of [`crate::app`]). In
//! *perfect-knowledge* mode the caller's truth replaces the estimate (analysis only, e.g. seed B's
//! study).
//!
//! NOTE: a per-sample Sun sigma ([`super::FswInput::sun_sigma_rad`], e.g. a coarse-sun-sensor fit with
//! only one or two faces lit) replaces the configured one only upwards: the dead zone of such a fit
//! near a face normal gives errors several times the configured sigma, strongly correlated while Sun
//! pointing, and a filter that took them at the configured sigma would become overconfident, then gate
//! out good vectors and converge on a wrong attitude.

use super::fdir::Samples;
use super::{FswInput, FswParams, FswState, Knowledge, RateSource};
use crate::Real;
use crate::estimation::mekf::{self, MEKF_MAX_VECTORS, MekfInput, MekfStatus};
use crate::estimation::observation::VectorObservation;
use crate::estimation::triad;
use crate::math::vector::{all_finite, saturate_box};
use nalgebra::Vector3;

/// The knowledge of this cycle and the estimator's status (default when the truth is given).
pub(super) fn knowledge<T: Real>(
    p: &FswParams<T>,
    st: &mut FswState<T>,
    input: &FswInput<T>,
    s: &Samples<T>,
    gyro_failed: bool,
    b_ref_i: Option<Vector3<T>>,
    sun_i: Vector3<T>,
) -> (Knowledge<T>, MekfStatus) {
    let mag_obs = match (s.mag_b, b_ref_i) {
        (Some(b), Some(r)) => Some(VectorObservation {
            body_b: b,
            reference_i: r,
            sigma_rad: p.mag_sigma_rad,
        }),
        _ => None,
    };
    let sun_sigma = match input.sun_sigma_rad {
        Some(x) if x.is_finite() && x > p.sun_sigma_rad => x,
        _ => p.sun_sigma_rad,
    };
    let sun_obs = s.sun_b.map(|x| VectorObservation {
        body_b: x,
        reference_i: sun_i,
        sigma_rad: sun_sigma,
    });
    if let Some((q, w)) = input.truth {
        let rate_valid = all_finite(&w);
        let k = Knowledge {
            q_ib: q,
            omega_ib_b: w,
            bias_b: Vector3::zeros(),
            sigma_att_rad: Vector3::zeros(),
            attitude_valid: crate::math::quat::is_valid(&q),
            rate_valid,
            rate_source: if rate_valid {
                RateSource::Truth
            } else {
                RateSource::Unavailable
            },
        };
        return (k, MekfStatus::default());
    }
    // The raw gyro is what the cycle would use (not replaced by a substitute) and it is saturated.
    let rate_over_range = s.gyro_beyond_range && !gyro_failed;
    // Beyond the gyro's range the filter has no rate to propagate with (holding the last one would
    // propagate an attitude known to be wrong): it restarts from TRIAD every such cycle, so the attitude
    // is TRIAD's snapshot, flagged not valid, and the filter starts afresh (P0, zero bias) from the last
    // one when the gyro is back in range.
    if rate_over_range {
        st.mekf.initialized = false;
    }
    let fallback = if st.mekf.initialized && st.mekf.p.iter().all(|x| x.is_finite()) {
        None
    } else {
        triad::step(&p.triad, &mag_obs, &sun_obs)
            .solution
            .map(|x| x.q_ib)
    };
    let mut vectors = [None; MEKF_MAX_VECTORS];
    if let Some(slot) = vectors.get_mut(0) {
        *slot = mag_obs;
    }
    if let Some(slot) = vectors.get_mut(1) {
        *slot = sun_obs;
    }
    let gyro_b = s.gyro_b;
    let out = mekf::step(
        &p.mekf,
        &mut st.mekf,
        &MekfInput {
            gyro_b,
            vectors,
            fallback_q_ib: fallback,
        },
    );
    let initialized = out.status.initialized;
    let rate_source = match (gyro_b.is_some(), gyro_failed) {
        (true, false) => RateSource::Gyro,
        (true, true) => RateSource::Substitute,
        _ if rate_over_range => RateSource::OverRange,
        _ => RateSource::Unavailable,
    };
    let k = Knowledge {
        q_ib: out.q_ib,
        omega_ib_b: match (s.gyro_raw, rate_over_range) {
            // Saturated: the sample scaled into the range (direction kept), a lower bound of |ω|.
            (Some(g), true) => saturate_box(&g, &Vector3::repeat(p.mekf.params().gyro_range_rad_s)),
            // Before initialisation the raw gyro (for a failed gyro: its substitute) is the best rate.
            _ if initialized => out.omega_ib_b,
            _ => gyro_b.unwrap_or_else(Vector3::zeros),
        },
        bias_b: out.bias_b,
        sigma_att_rad: out.sigma_att_rad,
        attitude_valid: initialized && !out.status.initialized_now,
        rate_valid: gyro_b.is_some(),
        rate_source,
    };
    (k, out.status)
}
