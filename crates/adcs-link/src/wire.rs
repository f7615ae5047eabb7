//! Frame encoding and checking: sequence number and body in the fixed little-endian layout of
//! [`crate::layout`], CRC-32, COBS (crate docs).

use crate::cobs;
use crate::frame::{Body, StatusCode};
use crate::layout::{self, INPUT_LEN, OUTPUT_LEN, Reader, Writer};
use adcs_core::params::{IMAGE_LEN, crc32};

/// Largest payload (`seq`, tag and body): the boot frame (a parameter table image with its length, the
/// noise and the mode) or a flight input, whichever is longer.
const MAX_PAYLOAD: usize = 5 + max(2 + IMAGE_LEN + 9, max(INPUT_LEN, OUTPUT_LEN));

const fn max(a: usize, b: usize) -> usize {
    if a > b { a } else { b }
}

/// Largest decoded frame: payload and CRC.
pub const MAX_RAW: usize = MAX_PAYLOAD + 4;

/// Largest frame on the wire, delimiter included.
pub const MAX_FRAME: usize = cobs::max_encoded_len(MAX_RAW) + 1;

/// Why a frame could not be encoded or was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkError {
    /// COBS decoding failed, or the frame exceeds [`MAX_FRAME`].
    Framing,
    /// Fewer bytes than a CRC and a sequence number.
    Short,
    /// CRC-32 mismatch: `(stored, computed)`.
    Crc(u32, u32),
    /// The CRC matched but the body did not decode, or bytes were left after it.
    Decode,
    /// The output buffer is too short for the frame.
    Overflow,
}

impl LinkError {
    /// The status code a receiver reports for this refusal.
    pub fn status_code(self) -> StatusCode {
        match self {
            LinkError::Framing | LinkError::Overflow => StatusCode::Framing,
            LinkError::Short => StatusCode::Short,
            LinkError::Crc(..) => StatusCode::Crc,
            LinkError::Decode => StatusCode::Decode,
        }
    }
}

impl core::fmt::Display for LinkError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LinkError::Framing => f.write_str("bad COBS framing or frame too long"),
            LinkError::Short => f.write_str("frame shorter than a sequence number and CRC"),
            LinkError::Crc(s, c) => {
                write!(f, "CRC mismatch (stored {s:#010x}, computed {c:#010x})")
            }
            LinkError::Decode => f.write_str("CRC matched but the body does not decode"),
            LinkError::Overflow => f.write_str("frame does not fit the output buffer"),
        }
    }
}

/// Encodes frame `seq` carrying `body` into `out`, zero delimiter included; the bytes written.
pub fn encode(seq: u32, body: &Body<'_>, out: &mut [u8]) -> Result<usize, LinkError> {
    let mut raw = [0u8; MAX_RAW];
    let mut w = Writer::new(raw.get_mut(..MAX_PAYLOAD).ok_or(LinkError::Overflow)?);
    layout::write(&mut w, seq, body);
    let n = w.finish().ok_or(LinkError::Overflow)?;
    let crc = crc32(raw.get(..n).ok_or(LinkError::Overflow)?);
    let end = n.checked_add(4).ok_or(LinkError::Overflow)?;
    let slot = raw.get_mut(n..end).ok_or(LinkError::Overflow)?;
    for (d, s) in slot.iter_mut().zip(crc.to_le_bytes()) {
        *d = s;
    }
    let m =
        cobs::encode(raw.get(..end).ok_or(LinkError::Overflow)?, out).ok_or(LinkError::Overflow)?;
    *out.get_mut(m).ok_or(LinkError::Overflow)? = 0;
    Ok(m + 1)
}

/// Checks and decodes one frame (`frame`: the bytes up to its zero delimiter, which may be included);
/// `scratch` holds the decoded bytes the body borrows from.
pub fn decode<'a>(
    frame: &[u8],
    scratch: &'a mut [u8; MAX_RAW],
) -> Result<(u32, Body<'a>), LinkError> {
    let frame = match frame.split_last() {
        Some((0, rest)) => rest,
        _ => frame,
    };
    if frame.len() > MAX_FRAME {
        return Err(LinkError::Framing);
    }
    let n = cobs::decode(frame, scratch).ok_or(LinkError::Framing)?;
    if n < 5 {
        return Err(LinkError::Short);
    }
    let (payload, tail) = scratch.get(..n).ok_or(LinkError::Framing)?.split_at(n - 4);
    let mut stored = [0u8; 4];
    for (d, s) in stored.iter_mut().zip(tail) {
        *d = *s;
    }
    let stored = u32::from_le_bytes(stored);
    let computed = crc32(payload);
    if stored != computed {
        return Err(LinkError::Crc(stored, computed));
    }
    let mut r = Reader::new(payload);
    match layout::read(&mut r) {
        Some(value) if r.at_end() => Ok(value),
        _ => Err(LinkError::Decode),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{Boot, Input, Output, Status};
    use adcs_core::params::ParamTable;

    fn input() -> Input {
        Input {
            epoch_ns: 851_000_000_123_456_789,
            mag_b_t: [2.1e-5, -3.4e-5, 1.0e-6],
            gyro_b_rad_s: [0.1, -0.05, 0.2],
            css_currents: [0.5, 0.0, 0.25, 0.0, 0.75, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            css_count: 6,
            r_i_m: [6.9e6, 1.0, -2.0],
            v_i_m_s: [0.0, 7.6e3, 0.0],
            truth: Some(([1.0, 0.0, 0.0, 0.0], [0.1, 0.2, 0.3])),
            rods_failed: [false, true, false],
            rod_current_a: None,
            sun_true_b: Some([0.0, 1.0, 0.0]),
        }
    }

    fn output() -> Output {
        Output {
            dipole_b_am2: [0.2, -0.1, f32::MIN_POSITIVE],
            torque_b_nm: [1e-6, 0.0, -0.0],
            mode: 3,
            mode_word: 0x1234,
            law_status: 5,
            rods_failed: [true, false, false],
            mag_fault: 0,
            gyro_fault: 2,
            q_ib: [0.5, 0.5, -0.5, 0.5],
            omega_b_rad_s: [0.01, 0.02, 0.03],
            bias_b_rad_s: [1e-5, 0.0, 0.0],
            sigma_att_rad: [0.01; 3],
            attitude_valid: true,
            sun_b: None,
            instructions: 123_456,
            stack_hwm_bytes: 2_048,
        }
    }

    fn bodies(table: &[u8]) -> [Body<'_>; 6] {
        [
            Body::Hello {
                version: crate::PROTOCOL_VERSION,
            },
            Body::Boot(Boot {
                table,
                css_noise: 0.01,
                initial_mode: 1,
            }),
            Body::BootAck {
                table_crc: 0xDEAD_BEEF,
            },
            Body::Input(input()),
            Body::Output(output()),
            Body::Status(Status {
                code: StatusCode::OutOfOrder,
                refused_seq: 9,
                detail: 8,
            }),
        ]
    }

    #[test]
    fn every_body_round_trips_bit_for_bit() {
        let table = ParamTable::DEFAULT.to_bytes();
        for (seq, body) in (0u32..).zip(bodies(&table)) {
            let mut wire = [0u8; MAX_FRAME];
            let n = encode(seq * 1000, &body, &mut wire).unwrap();
            assert_eq!(wire[n - 1], 0, "ends in the delimiter");
            assert!(!wire[..n - 1].contains(&0), "one zero per frame");
            let mut scratch = [0u8; MAX_RAW];
            let (s, back) = decode(&wire[..n], &mut scratch).unwrap();
            assert_eq!((s, back), (seq * 1000, body));
        }
    }

    #[test]
    fn every_single_bit_flip_is_refused() {
        // CRC-32 detects every single-bit error; COBS damage is caught before or by it.
        let table = ParamTable::DEFAULT.to_bytes();
        for body in bodies(&table) {
            let mut wire = [0u8; MAX_FRAME];
            let n = encode(7, &body, &mut wire).unwrap();
            for byte in 0..n - 1 {
                for bit in 0..8 {
                    let mut bad = wire;
                    bad[byte] ^= 1 << bit;
                    let mut scratch = [0u8; MAX_RAW];
                    assert!(
                        decode(&bad[..n - 1], &mut scratch).is_err(),
                        "flip of bit {bit} in byte {byte} of {body:?} accepted"
                    );
                }
            }
        }
    }

    #[test]
    fn short_truncated_and_garbage_frames_are_refused() {
        let mut scratch = [0u8; MAX_RAW];
        assert_eq!(decode(&[], &mut scratch), Err(LinkError::Short));
        assert_eq!(decode(&[0], &mut scratch), Err(LinkError::Short));
        assert_eq!(decode(&[3, 1, 2], &mut scratch), Err(LinkError::Short));
        let mut wire = [0u8; MAX_FRAME];
        let n = encode(1, &Body::Input(input()), &mut wire).unwrap();
        for cut in 1..n - 1 {
            assert!(
                decode(&wire[..cut], &mut scratch).is_err(),
                "cut at {cut} accepted"
            );
        }
        let too_long = [1u8; MAX_FRAME + 1];
        assert_eq!(decode(&too_long, &mut scratch), Err(LinkError::Framing));
        // A valid CRC over bytes that are not a body: refused by the decoder, not acted upon.
        let junk = [0xFFu8, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F, 0x99];
        let mut raw = [0u8; 11];
        raw[..7].copy_from_slice(&junk);
        raw[7..].copy_from_slice(&crc32(&junk).to_le_bytes());
        let m = cobs::encode(&raw, &mut wire).unwrap();
        assert_eq!(decode(&wire[..m], &mut scratch), Err(LinkError::Decode));
    }

    #[test]
    fn trailing_bytes_after_the_body_are_refused() {
        let mut raw = [0u8; MAX_RAW];
        let mut w = Writer::new(&mut raw);
        layout::write(&mut w, 3, &Body::BootAck { table_crc: 1 });
        let n = w.finish().unwrap();
        raw[n] = 0x42;
        let crc = crc32(&raw[..n + 1]);
        raw[n + 1..n + 5].copy_from_slice(&crc.to_le_bytes());
        let mut wire = [0u8; MAX_FRAME];
        let m = cobs::encode(&raw[..n + 5], &mut wire).unwrap();
        let mut scratch = [0u8; MAX_RAW];
        assert_eq!(decode(&wire[..m], &mut scratch), Err(LinkError::Decode));
    }

    #[test]
    fn output_buffer_too_short_is_an_error() {
        let mut wire = [0u8; 8];
        assert_eq!(
            encode(0, &Body::Input(input()), &mut wire),
            Err(LinkError::Overflow)
        );
    }
}
