//! The frame payload's byte layout: `seq` and the body in fixed-width little-endian fields (crate docs,
//! "Wire format"), written and read through cursors that check every index (`get`/`get_mut`), so that no
//! input, however short or long, reaches a panic path (the firmware links with a panic handler that
//! does not exist: `crates/adcs-fw`, feature `panic-never`).
//!
//! Scalars: `u8`, `u16`, `u32`, `i64`, `f32`, `f64` as their little-endian bytes (floats bit for bit);
//! `bool` one byte, 0 or 1; `Option<T>` one byte 0 (absent) or 1 followed by `T`; the boot frame's
//! table a `u16` length and its bytes. Any other flag, tag or code is a decoding error.

use crate::frame::{Body, Boot, Input, Output, Status, StatusCode};
use adcs_core::estimation::css::CSS_MAX_SENSORS;

/// Body tags (the first byte after `seq`).
const HELLO: u8 = 0;
const BOOT: u8 = 1;
const BOOT_ACK: u8 = 2;
const INPUT: u8 = 3;
const OUTPUT: u8 = 4;
const STATUS: u8 = 5;

/// Every status code, in the order of its wire value.
const STATUS_CODES: [StatusCode; 9] = [
    StatusCode::Framing,
    StatusCode::Short,
    StatusCode::Crc,
    StatusCode::Decode,
    StatusCode::OutOfOrder,
    StatusCode::NotBooted,
    StatusCode::BadTable,
    StatusCode::BadConfig,
    StatusCode::Unexpected,
];

/// Bytes of an [`Input`] body (tag excluded), all options present.
pub(crate) const INPUT_LEN: usize =
    8 + 12 + 12 + 4 * CSS_MAX_SENSORS + 1 + 12 + 12 + 29 + 3 + 13 + 13;

/// Bytes of an [`Output`] body (tag excluded), all options present.
pub(crate) const OUTPUT_LEN: usize =
    12 + 12 + 1 + 4 + 4 + 3 + 1 + 1 + 16 + 12 + 12 + 12 + 1 + 13 + 8;

/// A write cursor over `buf`; a write past its end clears `ok` and writes nothing more.
pub(crate) struct Writer<'b> {
    buf: &'b mut [u8],
    n: usize,
    ok: bool,
}

impl<'b> Writer<'b> {
    pub(crate) fn new(buf: &'b mut [u8]) -> Self {
        Self {
            buf,
            n: 0,
            ok: true,
        }
    }

    /// The bytes written, or `None` when the buffer was too short.
    pub(crate) fn finish(self) -> Option<usize> {
        self.ok.then_some(self.n)
    }

    fn bytes(&mut self, b: &[u8]) {
        // Element by element: `copy_from_slice` keeps a length-mismatch panic the optimiser cannot
        // always remove.
        match self
            .n
            .checked_add(b.len())
            .and_then(|end| self.buf.get_mut(self.n..end))
        {
            Some(dst) if self.ok => {
                for (d, s) in dst.iter_mut().zip(b) {
                    *d = *s;
                }
                self.n += b.len();
            }
            _ => self.ok = false,
        }
    }

    fn u8(&mut self, x: u8) {
        self.bytes(&[x]);
    }

    fn u16(&mut self, x: u16) {
        self.bytes(&x.to_le_bytes());
    }

    fn u32(&mut self, x: u32) {
        self.bytes(&x.to_le_bytes());
    }

    fn i64(&mut self, x: i64) {
        self.bytes(&x.to_le_bytes());
    }

    fn f32s(&mut self, xs: &[f32]) {
        for x in xs {
            self.bytes(&x.to_le_bytes());
        }
    }

    fn f64(&mut self, x: f64) {
        self.bytes(&x.to_le_bytes());
    }

    fn bools(&mut self, xs: &[bool]) {
        for &x in xs {
            self.u8(u8::from(x));
        }
    }

    fn opt_f32s<const N: usize>(&mut self, x: &Option<[f32; N]>) {
        match x {
            Some(v) => {
                self.u8(1);
                self.f32s(v);
            }
            None => self.u8(0),
        }
    }
}

/// A read cursor over `buf`; every read returns `None` past its end.
pub(crate) struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub(crate) fn new(buf: &'a [u8]) -> Self {
        Self { buf, pos: 0 }
    }

    /// Whether every byte was read.
    pub(crate) fn at_end(&self) -> bool {
        self.pos == self.buf.len()
    }

    fn take(&mut self, k: usize) -> Option<&'a [u8]> {
        let end = self.pos.checked_add(k)?;
        let s = self.buf.get(self.pos..end)?;
        self.pos = end;
        Some(s)
    }

    fn array<const N: usize>(&mut self) -> Option<[u8; N]> {
        let mut a = [0u8; N];
        for (d, s) in a.iter_mut().zip(self.take(N)?) {
            *d = *s;
        }
        Some(a)
    }

    fn u8(&mut self) -> Option<u8> {
        Some(self.array::<1>()?[0])
    }

    fn u16(&mut self) -> Option<u16> {
        Some(u16::from_le_bytes(self.array()?))
    }

    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.array()?))
    }

    fn i64(&mut self) -> Option<i64> {
        Some(i64::from_le_bytes(self.array()?))
    }

    fn f32(&mut self) -> Option<f32> {
        Some(f32::from_le_bytes(self.array()?))
    }

    fn f64(&mut self) -> Option<f64> {
        Some(f64::from_le_bytes(self.array()?))
    }

    fn f32s<const N: usize>(&mut self) -> Option<[f32; N]> {
        let mut a = [0f32; N];
        for x in &mut a {
            *x = self.f32()?;
        }
        Some(a)
    }

    fn bool(&mut self) -> Option<bool> {
        match self.u8()? {
            0 => Some(false),
            1 => Some(true),
            _ => None,
        }
    }

    fn bools<const N: usize>(&mut self) -> Option<[bool; N]> {
        let mut a = [false; N];
        for x in &mut a {
            *x = self.bool()?;
        }
        Some(a)
    }

    fn opt_f32s<const N: usize>(&mut self) -> Option<Option<[f32; N]>> {
        Some(if self.bool()? {
            Some(self.f32s()?)
        } else {
            None
        })
    }
}

/// Writes `seq` and `body`.
pub(crate) fn write(w: &mut Writer<'_>, seq: u32, body: &Body<'_>) {
    w.u32(seq);
    match body {
        Body::Hello { version } => {
            w.u8(HELLO);
            w.u16(*version);
        }
        Body::Boot(b) => {
            w.u8(BOOT);
            match u16::try_from(b.table.len()) {
                Ok(len) => {
                    w.u16(len);
                    w.bytes(b.table);
                }
                // A table no frame can carry: the encoding fails (`Overflow`).
                Err(_) => w.ok = false,
            }
            w.f64(b.css_noise);
            w.u8(b.initial_mode);
        }
        Body::BootAck { table_crc } => {
            w.u8(BOOT_ACK);
            w.u32(*table_crc);
        }
        Body::Input(i) => {
            w.u8(INPUT);
            w.i64(i.epoch_ns);
            w.f32s(&i.mag_b_t);
            w.f32s(&i.gyro_b_rad_s);
            w.f32s(&i.css_currents);
            w.u8(i.css_count);
            w.f32s(&i.r_i_m);
            w.f32s(&i.v_i_m_s);
            match &i.truth {
                Some((q, omega)) => {
                    w.u8(1);
                    w.f32s(q);
                    w.f32s(omega);
                }
                None => w.u8(0),
            }
            w.bools(&i.rods_failed);
            w.opt_f32s(&i.rod_current_a);
            w.opt_f32s(&i.sun_true_b);
        }
        Body::Output(o) => {
            w.u8(OUTPUT);
            w.f32s(&o.dipole_b_am2);
            w.f32s(&o.torque_b_nm);
            w.u8(o.mode);
            w.u32(o.mode_word);
            w.u32(o.law_status);
            w.bools(&o.rods_failed);
            w.u8(o.mag_fault);
            w.u8(o.gyro_fault);
            w.f32s(&o.q_ib);
            w.f32s(&o.omega_b_rad_s);
            w.f32s(&o.bias_b_rad_s);
            w.f32s(&o.sigma_att_rad);
            w.bools(&[o.attitude_valid]);
            w.opt_f32s(&o.sun_b);
            w.u32(o.instructions);
            w.u32(o.stack_hwm_bytes);
        }
        Body::Status(s) => {
            w.u8(STATUS);
            let code = STATUS_CODES
                .iter()
                .position(|c| *c == s.code)
                .unwrap_or(STATUS_CODES.len());
            w.u8(u8::try_from(code).unwrap_or(u8::MAX));
            w.u32(s.refused_seq);
            w.u32(s.detail);
        }
    }
}

/// Reads `seq` and a body; `None` when the bytes are not one (the caller also requires
/// [`Reader::at_end`]).
pub(crate) fn read<'a>(r: &mut Reader<'a>) -> Option<(u32, Body<'a>)> {
    let seq = r.u32()?;
    let body = match r.u8()? {
        HELLO => Body::Hello { version: r.u16()? },
        BOOT => {
            let len = usize::from(r.u16()?);
            let table = r.take(len)?;
            Body::Boot(Boot {
                table,
                css_noise: r.f64()?,
                initial_mode: r.u8()?,
            })
        }
        BOOT_ACK => Body::BootAck {
            table_crc: r.u32()?,
        },
        INPUT => Body::Input(Input {
            epoch_ns: r.i64()?,
            mag_b_t: r.f32s()?,
            gyro_b_rad_s: r.f32s()?,
            css_currents: r.f32s()?,
            css_count: r.u8()?,
            r_i_m: r.f32s()?,
            v_i_m_s: r.f32s()?,
            truth: if r.bool()? {
                Some((r.f32s()?, r.f32s()?))
            } else {
                None
            },
            rods_failed: r.bools()?,
            rod_current_a: r.opt_f32s()?,
            sun_true_b: r.opt_f32s()?,
        }),
        OUTPUT => Body::Output(Output {
            dipole_b_am2: r.f32s()?,
            torque_b_nm: r.f32s()?,
            mode: r.u8()?,
            mode_word: r.u32()?,
            law_status: r.u32()?,
            rods_failed: r.bools()?,
            mag_fault: r.u8()?,
            gyro_fault: r.u8()?,
            q_ib: r.f32s()?,
            omega_b_rad_s: r.f32s()?,
            bias_b_rad_s: r.f32s()?,
            sigma_att_rad: r.f32s()?,
            attitude_valid: r.bool()?,
            sun_b: r.opt_f32s()?,
            instructions: r.u32()?,
            stack_hwm_bytes: r.u32()?,
        }),
        STATUS => Body::Status(Status {
            code: *STATUS_CODES.get(usize::from(r.u8()?))?,
            refused_seq: r.u32()?,
            detail: r.u32()?,
        }),
        _ => return None,
    };
    Some((seq, body))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hello_is_seq_tag_and_version_little_endian() {
        let mut buf = [0u8; 16];
        let mut w = Writer::new(&mut buf);
        write(&mut w, 0x0102_0304, &Body::Hello { version: 0x0506 });
        assert_eq!(w.finish(), Some(7));
        assert_eq!(buf[..7], [4, 3, 2, 1, HELLO, 6, 5]);
    }

    #[test]
    fn flags_tags_and_codes_outside_their_values_are_refused() {
        // seq 0, Status with code 9 (one past the last), or tag 6.
        let bad_code = [0, 0, 0, 0, STATUS, 9, 0, 0, 0, 0, 0, 0, 0, 0];
        assert!(read(&mut Reader::new(&bad_code)).is_none());
        let bad_tag = [0, 0, 0, 0, 6];
        assert!(read(&mut Reader::new(&bad_tag)).is_none());
        let mut buf = [0u8; 64];
        let mut w = Writer::new(&mut buf);
        write(
            &mut w,
            0,
            &Body::Output(Output {
                dipole_b_am2: [0.0; 3],
                torque_b_nm: [0.0; 3],
                mode: 0,
                mode_word: 0,
                law_status: 0,
                rods_failed: [false; 3],
                mag_fault: 0,
                gyro_fault: 0,
                q_ib: [1.0, 0.0, 0.0, 0.0],
                omega_b_rad_s: [0.0; 3],
                bias_b_rad_s: [0.0; 3],
                sigma_att_rad: [0.0; 3],
                attitude_valid: false,
                sun_b: None,
                instructions: 0,
                stack_hwm_bytes: 0,
            }),
        );
        // Too short for an Output (64 < 5 + OUTPUT_LEN): nothing is claimed written.
        assert_eq!(w.finish(), None);
        // A bool of 2 in place of `rods_failed[0]` of an Output body is refused.
        let mut out = [0u8; 5 + OUTPUT_LEN];
        out[4] = OUTPUT;
        out[5 + 12 + 12 + 1 + 4 + 4] = 2;
        assert!(read(&mut Reader::new(&out)).is_none());
        out[5 + 12 + 12 + 1 + 4 + 4] = 1;
        assert!(read(&mut Reader::new(&out)).is_some());
    }
}
