//! The channels of a closed-loop run's MCAP log and their typed messages.
//!
//! [`RunLog`] opens the log with one channel per stream (truth attitude, flight estimate, sensors, flight
//! command, environment, mode, and the `/tf` frame transform for Foxglove's 3D view) and writes one
//! [`LogRecord`] per logged tick. Messages serialise straight to JSON, no intermediate
//! `serde_json::Value`. A flight software running on a target processor adds `/fsw/target`: one
//! message per flight cycle with its instruction count and stack mark (the channel exists only then).
//!
//! The command channel logs in `f32`, and a finite value never becomes JSON `null`: the dipole is the
//! command clamped per axis to the rods' limits (what the rods carry; `dipole_clamped` is present and
//! true when a component was beyond them), and a torque demand beyond the `f32` range is logged as
//! `±f32::MAX`.

use super::{Channel, FrameTransform, LogError, McapLog, frame_transform_schema, object_schema};
use crate::fsw::FlightOut;
use crate::summary::mode_name;
use nalgebra::{UnitQuaternion, Vector3};
use std::path::{Path, PathBuf};

/// Wall-clock flush interval of the run's log, s.
const FLUSH_INTERVAL_S: f64 = 1.0;

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn f32x3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// As [`f32x3`], a finite value beyond the `f32` range saturated to `±f32::MAX` (not infinity, which
/// JSON writes as `null`).
fn f32x3_finite(v: &Vector3<f64>) -> [f32; 3] {
    let f = |x: f64| {
        if x.is_finite() {
            x.clamp(-f64::from(f32::MAX), f64::from(f32::MAX)) as f32
        } else {
            x as f32
        }
    };
    [f(v.x), f(v.y), f(v.z)]
}

fn wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// Typed MCAP messages (serialised straight to JSON, no intermediate `serde_json::Value`).
mod msg {
    use serde::Serialize;

    #[derive(Serialize)]
    pub(crate) struct Truth {
        pub(crate) t_s: f64,
        pub(crate) q_ib_wxyz: [f64; 4],
        pub(crate) omega_ib_b_rad_s: [f64; 3],
        pub(crate) rate_deg_s: f64,
        pub(crate) r_i_m: [f64; 3],
        pub(crate) sun_angle_deg: f64,
    }

    #[derive(Serialize)]
    pub(crate) struct Estimate {
        pub(crate) t_s: f64,
        pub(crate) q_ib_wxyz: [f32; 4],
        pub(crate) omega_ib_b_rad_s: [f32; 3],
        pub(crate) bias_b_rad_s: [f32; 3],
        pub(crate) sigma_att_deg: [f32; 3],
        pub(crate) attitude_valid: bool,
        pub(crate) error_deg: f32,
    }

    #[derive(Serialize)]
    pub(crate) struct Sensors {
        pub(crate) t_s: f64,
        pub(crate) mag_b_t: [f32; 3],
        pub(crate) gyro_b_rad_s: [f32; 3],
        pub(crate) sun_b: [f32; 3],
        pub(crate) sun_valid: bool,
    }

    #[derive(Serialize)]
    pub(crate) struct Command {
        pub(crate) t_s: f64,
        pub(crate) dipole_b_am2: [f32; 3],
        pub(crate) torque_b_nm: [f32; 3],
        pub(crate) law_status: u32,
        /// Coil currents sensed over the previous tick's drive (what the rod monitor read), A.
        pub(crate) rod_current_a: [f32; 3],
        /// Rods the flight cycle treated as failed (its rod monitor's verdicts or a report).
        pub(crate) rods_failed: [bool; 3],
        /// Present (and true) only when the commanded dipole was beyond the rods' limits on some axis
        /// and `dipole_b_am2` holds it clamped to them.
        #[serde(skip_serializing_if = "std::ops::Not::not")]
        pub(crate) dipole_clamped: bool,
    }

    #[derive(Serialize)]
    pub(crate) struct Target {
        pub(crate) t_s: f64,
        /// Instructions of the cycle on the target.
        pub(crate) instructions: u32,
        /// Stack high-water mark of the flight loop since boot, bytes.
        pub(crate) stack_hwm_bytes: u32,
    }

    #[derive(Serialize)]
    pub(crate) struct Environment {
        pub(crate) t_s: f64,
        pub(crate) b_field_i_t: [f32; 3],
        pub(crate) b_field_b_t: [f32; 3],
        pub(crate) sun_i: [f32; 3],
        pub(crate) sunlit_fraction: f32,
        pub(crate) density_kg_m3: f32,
    }

    #[derive(Serialize)]
    pub(crate) struct ModeMsg {
        pub(crate) t_s: f64,
        pub(crate) mode: u8,
        pub(crate) mode_name: &'static str,
        pub(crate) status_word: u32,
        /// The magnetometer monitor's verdict (`adcs_core::estimation::mag_monitor::MagFault`: 0 healthy,
        /// 1 magnitude, 2 frozen).
        pub(crate) mag_fault: u8,
        /// The gyro monitor's verdict (`adcs_core::estimation::gyro_monitor::GyroFault`: 0 healthy,
        /// 1 inconsistent with the magnetometer-derived rate, 2 frozen, 3 silent).
        pub(crate) gyro_fault: u8,
    }
}

/// The run's channels.
struct Channels {
    /// `/fsw/target`, added at the first cycle that reports a cost on the target.
    target: Option<Channel>,
    truth: Channel,
    est: Channel,
    sens: Channel,
    cmd: Channel,
    env: Channel,
    mode: Channel,
    tf: Channel,
}

fn open(path: &Path, epoch_unix_ns: u64) -> Result<(McapLog, Channels), LogError> {
    let mut log = McapLog::create(path, epoch_unix_ns, FLUSH_INTERVAL_S)?;
    let ch = Channels {
        target: None,
        truth: log.add_channel(
            "/truth/attitude",
            "adcs.TruthAttitude",
            &object_schema(
                "adcs.TruthAttitude",
                &[
                    ("t_s", "number"),
                    ("q_ib_wxyz", "array<4>"),
                    ("omega_ib_b_rad_s", "array<3>"),
                    ("rate_deg_s", "number"),
                    ("r_i_m", "array<3>"),
                    ("sun_angle_deg", "number"),
                ],
            ),
        )?,
        est: log.add_channel(
            "/fsw/estimate",
            "adcs.Estimate",
            &object_schema(
                "adcs.Estimate",
                &[
                    ("t_s", "number"),
                    ("q_ib_wxyz", "array<4>"),
                    ("omega_ib_b_rad_s", "array<3>"),
                    ("bias_b_rad_s", "array<3>"),
                    ("sigma_att_deg", "array<3>"),
                    ("attitude_valid", "boolean"),
                    ("error_deg", "number"),
                ],
            ),
        )?,
        sens: log.add_channel(
            "/sensors",
            "adcs.Sensors",
            &object_schema(
                "adcs.Sensors",
                &[
                    ("t_s", "number"),
                    ("mag_b_t", "array<3>"),
                    ("gyro_b_rad_s", "array<3>"),
                    ("sun_b", "array<3>"),
                    ("sun_valid", "boolean"),
                ],
            ),
        )?,
        cmd: log.add_channel(
            "/fsw/command",
            "adcs.Command",
            &object_schema(
                "adcs.Command",
                &[
                    ("t_s", "number"),
                    ("dipole_b_am2", "array<3>"),
                    ("law_status", "integer"),
                    ("torque_b_nm", "array<3>"),
                    ("rod_current_a", "array<3>"),
                    ("rods_failed", "array<3, boolean>"),
                    ("dipole_clamped", "boolean"),
                ],
            ),
        )?,
        env: log.add_channel(
            "/environment",
            "adcs.Environment",
            &object_schema(
                "adcs.Environment",
                &[
                    ("t_s", "number"),
                    ("b_field_i_t", "array<3>"),
                    ("b_field_b_t", "array<3>"),
                    ("sun_i", "array<3>"),
                    ("sunlit_fraction", "number"),
                    ("density_kg_m3", "number"),
                ],
            ),
        )?,
        mode: log.add_channel(
            "/fsw/mode",
            "adcs.Mode",
            &object_schema(
                "adcs.Mode",
                &[
                    ("t_s", "number"),
                    ("mode", "integer"),
                    ("mode_name", "string"),
                    ("status_word", "integer"),
                    ("mag_fault", "integer"),
                    ("gyro_fault", "integer"),
                ],
            ),
        )?,
        tf: log.add_channel("/tf", "foxglove.FrameTransform", &frame_transform_schema())?,
    };
    Ok((log, ch))
}

/// One logged tick: truth, sensor samples and flight output at the tick start.
pub(crate) struct LogRecord<'a> {
    pub(crate) t_s: f64,
    pub(crate) q_ib: &'a UnitQuaternion<f64>,
    pub(crate) omega_ib_b: &'a Vector3<f64>,
    pub(crate) r_i_m: &'a Vector3<f64>,
    /// Angle between the pointing axis and the Sun, deg.
    pub(crate) sun_angle_deg: f64,
    pub(crate) flight: &'a FlightOut,
    /// Knowledge error, deg (NaN when not measured: logged as -1).
    pub(crate) knowledge_error_deg: f64,
    pub(crate) mag_b_t: &'a Vector3<f64>,
    pub(crate) gyro_b_rad_s: &'a Vector3<f64>,
    /// Coil currents sensed over the previous tick's drive, A (`None`: no rods).
    pub(crate) rod_current_a: Option<Vector3<f64>>,
    pub(crate) b_i_t: &'a Vector3<f64>,
    pub(crate) b_b_t: &'a Vector3<f64>,
    pub(crate) sun_i: &'a Vector3<f64>,
    pub(crate) sunlit: f64,
    pub(crate) rho_kg_m3: f64,
}

/// The MCAP log of a run.
pub(crate) struct RunLog {
    log: McapLog,
    ch: Channels,
    epoch_unix_ns: u64,
    /// The rods' limits the logged dipole is clamped to, body frame, A·m².
    max_dipole_b_am2: Vector3<f64>,
}

impl RunLog {
    /// Creates the log at `path` for a run starting at `epoch_unix_ns` with rods of limits
    /// `max_dipole_b_am2` (A·m², body frame).
    pub(crate) fn create(
        path: &Path,
        epoch_unix_ns: u64,
        max_dipole_b_am2: Vector3<f64>,
    ) -> Result<Self, LogError> {
        let (log, ch) = open(path, epoch_unix_ns)?;
        Ok(Self {
            log,
            ch,
            epoch_unix_ns,
            max_dipole_b_am2,
        })
    }

    /// Writes one flight cycle's cost on the target on `/fsw/target` (the channel is added at the
    /// first call).
    pub(crate) fn write_target(
        &mut self,
        t_s: f64,
        cost: &crate::fsw::TargetCost,
    ) -> Result<(), LogError> {
        let ch = match self.ch.target {
            Some(c) => c,
            None => {
                let c = self.log.add_channel(
                    "/fsw/target",
                    "adcs.TargetCost",
                    &object_schema(
                        "adcs.TargetCost",
                        &[
                            ("t_s", "number"),
                            ("instructions", "integer"),
                            ("stack_hwm_bytes", "integer"),
                        ],
                    ),
                )?;
                self.ch.target = Some(c);
                c
            }
        };
        self.log.write(
            ch,
            t_s,
            &msg::Target {
                t_s,
                instructions: cost.instructions,
                stack_hwm_bytes: cost.stack_hwm_bytes,
            },
        )
    }

    /// Writes one tick on every channel.
    pub(crate) fn write(&mut self, r: &LogRecord<'_>) -> Result<(), LogError> {
        let (log, ch, t, fo) = (&mut self.log, &self.ch, r.t_s, r.flight);
        log.write(
            ch.truth,
            t,
            &msg::Truth {
                t_s: t,
                q_ib_wxyz: wxyz(r.q_ib),
                omega_ib_b_rad_s: arr3(r.omega_ib_b),
                rate_deg_s: r.omega_ib_b.norm().to_degrees(),
                r_i_m: arr3(r.r_i_m),
                sun_angle_deg: r.sun_angle_deg,
            },
        )?;
        let err = r.knowledge_error_deg;
        log.write(
            ch.est,
            t,
            &msg::Estimate {
                t_s: t,
                q_ib_wxyz: wxyz(&fo.q_est).map(|x| x as f32),
                omega_ib_b_rad_s: f32x3(&fo.omega_est),
                bias_b_rad_s: f32x3(&fo.bias_est),
                sigma_att_deg: f32x3(&fo.sigma_att.map(f64::to_degrees)),
                attitude_valid: fo.attitude_valid,
                error_deg: if err.is_finite() { err as f32 } else { -1.0 },
            },
        )?;
        let sun_meas = fo.sun_b_meas.unwrap_or_else(Vector3::zeros);
        log.write(
            ch.sens,
            t,
            &msg::Sensors {
                t_s: t,
                mag_b_t: f32x3(r.mag_b_t),
                gyro_b_rad_s: f32x3(r.gyro_b_rad_s),
                sun_b: f32x3(&sun_meas),
                sun_valid: fo.sun_b_meas.is_some(),
            },
        )?;
        // What the rods carry: the command clamped to their limits (within them, the command itself).
        // Judged in the logged f32, so an f32 flight cycle saturated at the f32 rounding of a limit
        // is within it.
        let max = &self.max_dipole_b_am2;
        let clamped = fo.dipole_b_am2.zip_map(max, |m, l| m.clamp(-l, l));
        let dipole_clamped = fo
            .dipole_b_am2
            .iter()
            .zip(max.iter())
            .any(|(m, l)| (*m as f32).abs() > *l as f32);
        log.write(
            ch.cmd,
            t,
            &msg::Command {
                t_s: t,
                dipole_b_am2: f32x3(if dipole_clamped {
                    &clamped
                } else {
                    &fo.dipole_b_am2
                }),
                dipole_clamped,
                torque_b_nm: f32x3_finite(&fo.torque_b_nm),
                law_status: fo.law_status,
                rod_current_a: f32x3(&r.rod_current_a.unwrap_or_else(Vector3::zeros)),
                rods_failed: fo.rods_failed,
            },
        )?;
        log.write(
            ch.env,
            t,
            &msg::Environment {
                t_s: t,
                b_field_i_t: f32x3(r.b_i_t),
                b_field_b_t: f32x3(r.b_b_t),
                sun_i: f32x3(r.sun_i),
                sunlit_fraction: r.sunlit as f32,
                density_kg_m3: r.rho_kg_m3 as f32,
            },
        )?;
        log.write(
            ch.mode,
            t,
            &msg::ModeMsg {
                t_s: t,
                mode: fo.mode as u8,
                mode_name: mode_name(fo.mode),
                status_word: fo.mode_word,
                mag_fault: fo.mag_fault as u8,
                gyro_fault: fo.gyro_fault as u8,
            },
        )?;
        log.write(
            ch.tf,
            t,
            &FrameTransform::new(self.epoch_unix_ns, t, "eci", "body", [0.0; 3], wxyz(r.q_ib)),
        )
    }

    /// Finishes the log: its path and message count.
    pub(crate) fn finish(mut self) -> Result<(PathBuf, u64), LogError> {
        let path = self.log.path().to_path_buf();
        Ok((path, self.log.finish()?.messages))
    }
}
