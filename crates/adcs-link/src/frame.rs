//! The frame bodies: what each end says (see the crate docs for the order of the exchange).
//!
//! Samples travel in the flight scalar `f32`: the simulator rounds each `f64` of its `FlightIn` to the
//! nearest `f32` (`as f32`), the very conversion the host build of the `f32` cycle applies, so the
//! firmware is given the same bits (and the frame half the bytes; QEMU's UART model moves one byte per
//! main-loop turn, so bytes are wall time). Outputs are `f32` exactly as `adcs_core::app::step::<f32>`
//! returned them.

use adcs_core::estimation::css::CSS_MAX_SENSORS;

/// One frame's content.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Body<'a> {
    /// Firmware → simulator at reset: ready for [`Body::Boot`].
    Hello {
        /// [`crate::PROTOCOL_VERSION`] of the firmware.
        version: u16,
    },
    /// Simulator → firmware: the flight configuration.
    Boot(Boot<'a>),
    /// Firmware → simulator: the configuration was accepted.
    BootAck {
        /// CRC-32 of the parameter table image the firmware configured itself from.
        table_crc: u32,
    },
    /// Simulator → firmware: one flight cycle's samples.
    Input(Input),
    /// Firmware → simulator: the cycle's result.
    Output(Output),
    /// Either end: a frame was refused (never acted upon).
    Status(Status),
}

/// The boot configuration: everything the firmware needs to build the flight cycle the host build gets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boot<'a> {
    /// The flight parameter table image (`adcs_core::params::ParamTable::to_bytes`: magic, version,
    /// count, values, CRC-32).
    pub table: &'a [u8],
    /// Coarse-sun-sensor current noise, 1σ of full-Sun current (`sensors.css_noise`).
    pub css_noise: f64,
    /// Mode at start (`adcs_core::modes::Mode` as `u8`).
    pub initial_mode: u8,
}

/// One cycle's samples, SI units, `f32` (the simulator's `FlightIn` rounded).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// Cycle start, ns since 2000-01-01 12:00:00 UTC.
    pub epoch_ns: i64,
    /// Magnetometer sample, body frame, T.
    pub mag_b_t: [f32; 3],
    /// Gyro sample, body frame, rad/s.
    pub gyro_b_rad_s: [f32; 3],
    /// Coarse-sun-sensor currents (normalised), the first `css_count` used.
    pub css_currents: [f32; CSS_MAX_SENSORS],
    /// Number of coarse sun sensors.
    pub css_count: u8,
    /// GNSS position, inertial, m.
    pub r_i_m: [f32; 3],
    /// GNSS velocity, inertial, m/s.
    pub v_i_m_s: [f32; 3],
    /// Perfect knowledge: true `q_ib` (w, x, y, z) and body rate, rad/s.
    pub truth: Option<([f32; 4], [f32; 3])>,
    /// Rods reported failed (x, y, z).
    pub rods_failed: [bool; 3],
    /// Rod currents sensed over the previous cycle, A.
    pub rod_current_a: Option<[f32; 3]>,
    /// Perfect knowledge: true Sun direction, body frame, unit.
    pub sun_true_b: Option<[f32; 3]>,
}

/// One cycle's result, in the flight scalar `f32`, with its cost on the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    /// Magnetorquer dipole command, body frame, A·m².
    pub dipole_b_am2: [f32; 3],
    /// Torque demand, body frame, N·m.
    pub torque_b_nm: [f32; 3],
    /// Flight mode (`adcs_core::modes::Mode` as `u8`).
    pub mode: u8,
    /// Mode manager status word.
    pub mode_word: u32,
    /// Law status bits.
    pub law_status: u32,
    /// Rods declared failed (x, y, z).
    pub rods_failed: [bool; 3],
    /// Magnetometer monitor verdict (`MagFault` as `u8`).
    pub mag_fault: u8,
    /// Gyro monitor verdict (`GyroFault` as `u8`).
    pub gyro_fault: u8,
    /// Estimated `q_ib` (w, x, y, z).
    pub q_ib: [f32; 4],
    /// Estimated body rate, body frame, rad/s.
    pub omega_b_rad_s: [f32; 3],
    /// Estimated gyro bias, body frame, rad/s.
    pub bias_b_rad_s: [f32; 3],
    /// 1σ attitude uncertainty per body axis, rad.
    pub sigma_att_rad: [f32; 3],
    /// Whether `q_ib` is an estimate.
    pub attitude_valid: bool,
    /// Sun direction the cycle used, body frame, unit.
    pub sun_b: Option<[f32; 3]>,
    /// Instructions the cycle took on the target (sun-sensor processing and `app::step`).
    pub instructions: u32,
    /// Stack high-water mark of the flight loop (since the boot configuration), bytes (painted stack).
    pub stack_hwm_bytes: u32,
}

/// Why a frame was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusCode {
    /// COBS decoding failed or the frame was longer than [`crate::MAX_FRAME`].
    Framing,
    /// Shorter than a sequence number and a CRC.
    Short,
    /// CRC-32 mismatch.
    Crc,
    /// The CRC matched but the body did not decode.
    Decode,
    /// The sequence number was not the next one (`detail`: the expected one).
    OutOfOrder,
    /// An input before the boot configuration.
    NotBooted,
    /// The parameter table image was refused (`detail`: the position of the `ImageError` variant).
    BadTable,
    /// The table decoded but the flight configuration was refused.
    BadConfig,
    /// A body the receiver does not accept in this direction.
    Unexpected,
}

/// A refusal report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Status {
    /// What was wrong.
    pub code: StatusCode,
    /// Sequence number of the refused frame when it could be read, else `u32::MAX`.
    pub refused_seq: u32,
    /// Code-specific detail (see [`StatusCode`]).
    pub detail: u32,
}
