//! Sensor and actuator screening of the flight cycle (FDIR): which of this cycle's samples are usable,
//! and the health monitors' verdicts.
//!
//! * **Screening** ([`screen`]): a missing or non-finite sample is no sample; a gyro sample at or
//!   beyond `MekfParams::gyro_range_rad_s` (a saturated gyro) is kept apart as "rate unknown, large"
//!   (module doc of [`crate::app`]).
//! * **Magnetometer** ([`crate::estimation::mag_monitor`]): its magnitude against the model's (only at
//!   an orbital radius, so that a position fault inside the Earth does not blame it) and a frozen
//!   output; a failed magnetometer feeds neither the estimator nor the laws, and is a sensor fault for
//!   the mode manager (SAFE, rods off).
//! * **Gyro** ([`crate::estimation::gyro_monitor`]): its rate against the magnetometer-derived one and
//!   a frozen output; a failed gyro is replaced, for the estimator and the laws, by the
//!   magnetometer-derived rate perpendicular to the field. The MEKF's bias state can then absorb the part
//!   it lacks (the rate along the field) only where that part varies slowly and stays under
//!   `max_bias_rad_s`, as in a slow Sun spin, not in a tumble; and the filter keeps the real gyro's noise
//!   model, so its covariance is optimistic. Running the estimator without rates and giving the
//!   substitute to the laws directly instead loses the attitude in a Sun spin: the substitute through
//!   the estimator is the better of the two. A saturated sample is not judged: saturated is not failed.
//! * **Rods** ([`crate::actuation::rod_monitor`]): the coil currents sensed under the previous cycle's
//!   drive, combined with the rods reported failed from outside ([`super::FswInput::rods_failed`]).

use super::references::orbital_radius;
use super::{FswInput, FswParams, FswState};
use crate::Real;
use crate::actuation::rod_monitor::{self, RodMonitorInput};
use crate::estimation::gyro_monitor::{self, GyroFault, GyroMonitorInput};
use crate::estimation::mag_monitor::{self, MagFault, MagMonitorInput};
use crate::estimation::mekf;
use crate::math::vector::{all_finite, normalize};
use nalgebra::{UnitQuaternion, Vector3};

/// This cycle's samples after screening (`None`: no usable sample).
#[derive(Debug, Clone, Copy)]
pub(super) struct Samples<T: Real> {
    /// Magnetometer, body, T: finite, and not from a magnetometer declared failed.
    pub mag_b: Option<Vector3<T>>,
    /// The finite gyro sample as read, rad/s (in range or not).
    pub gyro_raw: Option<Vector3<T>>,
    /// The raw sample is at or beyond the gyro's range.
    pub gyro_beyond_range: bool,
    /// The rate the estimator and laws use, rad/s: the gyro in range, or the substitute of a failed one.
    pub gyro_b: Option<Vector3<T>>,
    /// Sun sensor, body, unit.
    pub sun_b: Option<Vector3<T>>,
    /// Position and velocity, inertial, m and m/s.
    pub r_i: Option<Vector3<T>>,
    pub v_i: Option<Vector3<T>>,
}

fn finite_or_none<T: Real>(v: Option<Vector3<T>>) -> Option<Vector3<T>> {
    v.filter(all_finite)
}

/// The usable samples of `input`, before the health monitors.
pub(super) fn screen<T: Real>(p: &FswParams<T>, input: &FswInput<T>) -> Samples<T> {
    // A finite gyro sample at or beyond the range (a saturated gyro) says the rate is large, not what it
    // is: it is not a rate (`gyro_b`), and it must not read as "no information" either. The range is
    // the sensor's, per sensor axis: checked before the alignment.
    let gyro_raw = finite_or_none(input.gyro_b_rad_s);
    let gyro_beyond_range = gyro_raw.is_some_and(|g| !mekf::gyro_in_range(&p.mekf, &g));
    let gyro_raw = align(&p.gyro_align_q_bs, gyro_raw);
    Samples {
        mag_b: align(&p.mag_align_q_bs, finite_or_none(input.mag_b_t)),
        gyro_raw,
        gyro_beyond_range,
        gyro_b: gyro_raw.filter(|_| !gyro_beyond_range),
        sun_b: align(&p.sun_align_q_bs, finite_or_none(input.sun_b))
            .and_then(|s| normalize(&s, T::lit(1e-3))),
        r_i: finite_or_none(input.r_i_m),
        v_i: finite_or_none(input.v_i_m_s),
    }
}

/// A sensor-axes sample in body axes (`q_bs`; `None`: the sensor axes are the body axes, untouched).
fn align<T: Real>(q_bs: &Option<UnitQuaternion<T>>, v_s: Option<Vector3<T>>) -> Option<Vector3<T>> {
    match q_bs {
        Some(q) => v_s.map(|v| q * v),
        None => v_s,
    }
}

/// The magnetometer monitor's step; a failed magnetometer's sample is dropped from `s`.
pub(super) fn magnetometer<T: Real>(
    p: &FswParams<T>,
    st: &mut FswState<T>,
    s: &mut Samples<T>,
    b_ref_i: Option<Vector3<T>>,
) -> MagFault {
    let Some(m) = &p.mag_monitor else {
        return MagFault::None;
    };
    let out = mag_monitor::step(
        m,
        &mut st.mag_monitor,
        &MagMonitorInput {
            mag_b_t: s.mag_b,
            // Only at an orbital radius: a position fault inside the Earth would otherwise blame the
            // magnetometer for the model's field there.
            b_ref_norm_t: b_ref_i
                .filter(|_| s.r_i.is_some_and(|r| orbital_radius(&r)))
                .map(|b| crate::math::vector::norm(&b)),
        },
    );
    if out.failed {
        s.mag_b = None;
    }
    out.fault
}

/// The gyro monitor's step against the (trusted) magnetometer; a failed gyro's rate in `s` becomes the
/// substitute, and the estimator's bias (the failed gyro's) is restarted for it.
pub(super) fn gyro<T: Real>(
    p: &FswParams<T>,
    st: &mut FswState<T>,
    s: &mut Samples<T>,
    declared_failed: bool,
) -> GyroFault {
    let Some(m) = &p.gyro_monitor else {
        // No monitor, no substitute: a gyro declared failed leaves no rate.
        if declared_failed {
            s.gyro_b = None;
        }
        return GyroFault::None;
    };
    let out = gyro_monitor::step(
        m,
        &mut st.gyro_monitor,
        &GyroMonitorInput {
            gyro_b_rad_s: s.gyro_raw,
            mag_b_t: s.mag_b,
            // Without a magnetometer monitor nothing vouches for the field: held as well.
            mag_pending: p.mag_monitor.is_none() || st.mag_monitor.pending(),
            // Saturated is not failed: such a sample is not judged.
            over_range: s.gyro_beyond_range,
        },
    );
    if out.failed || declared_failed {
        s.gyro_b = out.substitute_rate_b_rad_s;
    }
    // The bias the filter estimated belongs to the failed gyro: restart it (and the covariance) for the
    // substitute.
    if out.newly_failed && st.mekf.initialized {
        mekf::reinflate(&p.mekf, &mut st.mekf);
    }
    out.fault
}

/// The rods treated as failed: the rod monitor's latched verdicts (on the currents of the previous
/// cycle's drive) and what the caller reports.
pub(super) fn rods<T: Real>(
    p: &FswParams<T>,
    st: &mut FswState<T>,
    input: &FswInput<T>,
) -> [bool; 3] {
    let mut rods_failed = input.rods_failed;
    if let Some(m) = &p.rod_monitor {
        let out = rod_monitor::step(
            m,
            &mut st.rod_monitor,
            &RodMonitorInput {
                driven_dipole_b_am2: st.last_dipole_b_am2,
                sensed_current_a: input.rod_current_a,
            },
        );
        for (f, m) in rods_failed.iter_mut().zip(out.failed) {
            *f |= m;
        }
    }
    rods_failed
}
