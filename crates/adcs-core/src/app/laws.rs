//! Law dispatch of the flight cycle: the mode manager's choice, the active law's command, and its
//! allocation to the healthy rods.
//!
//! * **Mode** ([`crate::modes`]): which law runs, from the knowledge's rate (a saturated gyro is a
//!   tumble), the Sun as the sensor sees it, the magnetometer, and the FDIR verdicts (a failed
//!   magnetometer is a sensor fault; three failed rods an actuator fault; one or two are handled by
//!   re-allocation).
//! * **Law** — B-dot for detumbling, the major-axis Sun spin for Sun acquisition and safe mode, seed B's
//!   law (9) or (10) (or the spin again) for Sun pointing, quaternion feedback (or seed A's re-planned
//!   reorientation, on a torque actuator) for target tracking.
//! * **Allocation** — the dipole law of seed B eq. (5) with per-axis limits (inside each law) or, for
//!   quaternion feedback, torque to dipole by [`crate::actuation::dipole::allocate`]; with a rod failed
//!   the torque of the law's dipole is re-allocated to the healthy rods
//!   ([`crate::actuation::dipole::allocate_with_failed`], status `DEGRADED`).

use super::{FswParams, FswState, Knowledge};
use crate::Real;
use crate::actuation::dipole::{self, DipoleConfig};
use crate::actuation::{DipoleCommand, MagSample};
use crate::control::quaternion_feedback::{self, TrackingInput};
use crate::control::safe_sun_spin::{self, SafeSunSpinInput};
use crate::control::sun_pointing_seed_b::{self, SunPointingInput};
use crate::control::{Status, bdot};
use crate::guidance::inverse_dynamics::NoDisturbance;
use crate::guidance::replan::{self, ReplanInput};
use crate::math::vector::{all_finite, normalize};
use crate::modes::{self, ActiveLaw, ModeCommand, ModeInput, ModeStatus};
use nalgebra::{UnitQuaternion, Vector3};

use super::SunPointingLaw;

/// What the laws see this cycle.
#[derive(Debug, Clone, Copy)]
pub(super) struct LawInput<T: Real> {
    /// The knowledge of the cycle.
    pub knowledge: Knowledge<T>,
    /// The magnetometer sample (zero and not valid without one).
    pub mag: MagSample<T>,
    /// Sun in body axes: the sensor, else the model through the estimate (eclipse: seed B §B.6 keeps
    /// the laws running on an ephemeris Sun), and whether it is usable.
    pub sun_b: Vector3<T>,
    pub sun_valid: bool,
    /// Position and velocity, inertial (the orbit normal of seed B, the trajectory frame of seed A).
    pub r_i: Option<Vector3<T>>,
    pub v_i: Option<Vector3<T>>,
    /// Target of the tracking law, held.
    pub target_q_ir: Option<UnitQuaternion<T>>,
    /// Rods treated as failed.
    pub rods_failed: [bool; 3],
}

/// The mode manager's step on this cycle's knowledge and FDIR verdicts.
#[allow(clippy::too_many_arguments)]
pub(super) fn select_mode<T: Real>(
    p: &FswParams<T>,
    st: &mut FswState<T>,
    knowledge: &Knowledge<T>,
    sun_meas_b: Option<Vector3<T>>,
    sun_model_b: Vector3<T>,
    mag_valid: bool,
    sensor_fault: bool,
    rods_failed: [bool; 3],
    command: ModeCommand,
) -> ModeStatus {
    modes::step(
        &p.modes,
        &mut st.modes,
        &ModeInput {
            omega_ib_b: knowledge.omega_ib_b,
            rate_valid: knowledge.rate_valid,
            rate_over_range: knowledge.rate_source == super::RateSource::OverRange,
            // The mode manager judges acquisition by what the sensor sees.
            sun_b: sun_meas_b.unwrap_or(sun_model_b),
            sun_valid: sun_meas_b.is_some(),
            attitude_valid: knowledge.attitude_valid,
            mag_valid,
            sensor_fault,
            // One or two failed rods are handled by re-allocation; none left is an actuator fault.
            actuator_fault: rods_failed == [true; 3],
            command,
        },
    )
}

/// The active law's dipole command and torque demand.
pub(super) fn command<T: Real>(
    p: &FswParams<T>,
    st: &mut FswState<T>,
    law: ActiveLaw,
    li: &LawInput<T>,
) -> (DipoleCommand<T>, Vector3<T>) {
    let LawInput {
        knowledge,
        mag,
        sun_b,
        sun_valid,
        r_i,
        v_i,
        target_q_ir,
        rods_failed,
    } = *li;
    let spin = |m: &MagSample<T>| {
        safe_sun_spin::step(
            &p.spin,
            &SafeSunSpinInput {
                omega_ib_b: knowledge.omega_ib_b,
                rate_valid: knowledge.rate_valid,
                sun_b,
                sun_valid,
                mag: *m,
            },
        )
    };
    match law {
        ActiveLaw::Off => (DipoleCommand::zero(Status::ZEROED), Vector3::zeros()),
        ActiveLaw::Detumble => (bdot::step(&p.bdot, &mut st.bdot, &mag), Vector3::zeros()),
        ActiveLaw::SafeSunSpin => {
            let c = spin(&mag);
            (
                c,
                dipole::realized_torque(&c.dipole_b_am2, &mag.b_field_b_t),
            )
        }
        ActiveLaw::SunPointing => match (p.sun_pointing_law, &p.seed_b) {
            (SunPointingLaw::SeedB, Some(sb)) => {
                // s⊥: in the orbit plane, ⟂ s, with the sign that makes law (10) stable (DIGEST B.5).
                let n_b = match (r_i, v_i) {
                    (Some(r), Some(v)) => {
                        normalize(&r.cross(&v), T::lit(1.0)).map(|n| knowledge.q_ib.inverse() * n)
                    }
                    _ => None,
                };
                let perp =
                    n_b.and_then(|n| sun_pointing_seed_b::sun_perp_b(&n, &sun_b, T::lit(1e-4)));
                let out = sun_pointing_seed_b::step(
                    sb,
                    &SunPointingInput {
                        sun_b,
                        sun_valid,
                        sun_perp_b: perp.unwrap_or_else(Vector3::zeros),
                        sun_perp_valid: perp.is_some() && knowledge.attitude_valid,
                        omega_ib_b: knowledge.omega_ib_b,
                        rate_valid: knowledge.rate_valid,
                        mag,
                    },
                );
                (out.command, out.torque_demand_b_nm)
            }
            _ => {
                let c = spin(&mag);
                (
                    c,
                    dipole::realized_torque(&c.dipole_b_am2, &mag.b_field_b_t),
                )
            }
        },
        ActiveLaw::QuaternionFeedback if p.replan.is_some() => {
            // Seed A guidance in the trajectory frame (X along v, Z along r, Y along the orbit normal).
            let q_io = match (r_i, v_i) {
                (Some(r), Some(v)) => trajectory_frame(&r, &v),
                _ => None,
            };
            match (&p.replan, q_io) {
                (Some(rc), Some(q_io)) => {
                    let out = replan::step(
                        rc,
                        &mut st.replan,
                        &ReplanInput {
                            q_ob: q_io.inverse() * knowledge.q_ib,
                            omega_ib_b: knowledge.omega_ib_b,
                            attitude_valid: knowledge.attitude_valid,
                            rate_valid: knowledge.rate_valid,
                        },
                        &NoDisturbance,
                    );
                    (DipoleCommand::zero(out.status), out.torque_b_nm)
                }
                _ => (
                    DipoleCommand::zero(Status::REFERENCE_INVALID | Status::ZEROED),
                    Vector3::zeros(),
                ),
            }
        }
        ActiveLaw::QuaternionFeedback => {
            let q_ir = target_q_ir.unwrap_or(knowledge.q_ib);
            let out = quaternion_feedback::step(
                &p.tracking,
                &mut st.tracking,
                &TrackingInput::regulate(knowledge.q_ib, knowledge.omega_ib_b, q_ir),
            );
            // The torque demand itself goes to the healthy rods; `allocate_with_failed` is `allocate`
            // when all are healthy.
            let c = dipole::allocate_with_failed(&p.dipole, &out.torque_b_nm, &mag, rods_failed);
            let status = c.status | out.status;
            (
                DipoleCommand {
                    dipole_b_am2: c.dipole_b_am2,
                    status,
                },
                out.torque_b_nm,
            )
        }
    }
}

/// The law's command on the healthy rods, limited to finite values: re-allocated when a rod is failed
/// (unless the law already allocated its torque demand to the healthy rods itself).
pub(super) fn healthy_rods<T: Real>(
    p: &FswParams<T>,
    law: ActiveLaw,
    cmd: DipoleCommand<T>,
    mag: &MagSample<T>,
    rods_failed: [bool; 3],
) -> DipoleCommand<T> {
    // Quaternion feedback through the rods allocated its demand to the healthy rods above; the
    // re-planning guidance commands a torque actuator, not the rods (its zero dipole gets `DEGRADED`).
    let allocated = law == ActiveLaw::QuaternionFeedback && p.replan.is_none();
    let cmd = if rods_failed.contains(&true) && !allocated {
        reallocate(&p.dipole, &cmd, mag, rods_failed)
    } else {
        cmd
    };
    DipoleCommand {
        dipole_b_am2: if all_finite(&cmd.dipole_b_am2) {
            cmd.dipole_b_am2
        } else {
            Vector3::zeros()
        },
        status: cmd.status,
    }
}

/// The law's command `cmd` made with the healthy rods only: the torque its dipole would realize with the
/// measured field, `m × B`, re-allocated by [`dipole::allocate_with_failed`] within the limits of
/// `FswParams::dipole`. The law's status bits are kept and the allocation's (`DEGRADED`, saturation,
/// degenerate geometry) added. Out of line: the nominal cycle does not carry its frame.
///
/// NOTE: B-dot, the Sun spin and seed B's law (5) make a dipole directly, so re-allocating its realized
/// torque serves them all (quaternion feedback, which makes a torque demand, allocates the demand itself
/// with [`dipole::allocate_with_failed`] and does not come here); a law's own per-axis dipole limits give way to
/// the allocation's, which are the rods' (the same in `example_params` and in the simulator).
#[inline(never)]
fn reallocate<T: Real>(
    cfg: &DipoleConfig<T>,
    cmd: &DipoleCommand<T>,
    mag: &MagSample<T>,
    failed: [bool; 3],
) -> DipoleCommand<T> {
    let u = dipole::realized_torque(&cmd.dipole_b_am2, &mag.b_field_b_t);
    let c = dipole::allocate_with_failed(cfg, &u, mag, failed);
    DipoleCommand {
        dipole_b_am2: c.dipole_b_am2,
        status: cmd.status | c.status,
    }
}

/// Seed A's trajectory frame `q_io` (DIGEST A.3): `X` along the velocity, `Y = r̂ × v̂` along the orbit
/// normal, `Z = X × Y` (radial, up, on a circular orbit); `None` for a degenerate `r`, `v`.
///
/// ```
/// use nalgebra::Vector3;
/// let q = adcs_core::app::trajectory_frame(&Vector3::new(7e6_f64, 0.0, 0.0), &Vector3::new(0.0, 7.5e3, 0.0)).unwrap();
/// assert!((q * Vector3::x() - Vector3::y()).norm() < 1e-12);   // X along v
/// assert!((q * Vector3::z() - Vector3::x()).norm() < 1e-12);   // Z along r
/// ```
pub fn trajectory_frame<T: Real>(r_i: &Vector3<T>, v_i: &Vector3<T>) -> Option<UnitQuaternion<T>> {
    let x = normalize(v_i, T::lit(1e-9))?;
    let y = normalize(&r_i.cross(v_i), T::lit(1e-9))?;
    let z = x.cross(&y);
    crate::math::dcm::to_quat(&nalgebra::Matrix3::from_columns(&[x, y, z]))
}
