//! The parameter table as bytes for non-volatile storage: versioned and CRC-protected.
//!
//! Layout (little-endian, [`IMAGE_LEN`] bytes):
//!
//! | offset | size | content |
//! |---|---|---|
//! | 0 | 4 | magic `ADPT` |
//! | 4 | 2 | layout version ([`IMAGE_VERSION`]) |
//! | 6 | 2 | parameter count ([`COUNT`]) |
//! | 8 | 8 × count | the values, `f64`, in id order |
//! | 8 + 8 × count | 4 | CRC-32/ISO-HDLC ([`crc32`]) of every byte before it |
//!
//! A loaded image is refused, with the reason, if its length, magic, version, count or CRC is wrong, or
//! if a value is outside its parameter's range; the caller then keeps the table it has (the `static`
//! default in flash at a cold start).

use super::{COUNT, ParamTable, Refusal, crc32};

/// Layout version: raised whenever a parameter is appended or a meaning changes.
pub const IMAGE_VERSION: u16 = 1;

/// Length of an image, bytes.
pub const IMAGE_LEN: usize = 8 + 8 * COUNT + 4;

const MAGIC: [u8; 4] = *b"ADPT";

/// Why a byte image was refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ImageError {
    /// Not [`IMAGE_LEN`] bytes.
    Length {
        /// Bytes given.
        got: usize,
    },
    /// Not a parameter image (the first four bytes are not `ADPT`).
    Magic,
    /// Another layout version.
    Version {
        /// Version in the image.
        found: u16,
    },
    /// Another parameter count.
    Count {
        /// Count in the image.
        found: u16,
    },
    /// The stored CRC does not match the bytes.
    Crc {
        /// CRC stored in the image.
        stored: u32,
        /// CRC of the bytes.
        computed: u32,
    },
    /// A value outside its parameter's range.
    Param(Refusal),
}

impl core::fmt::Display for ImageError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Length { got } => {
                write!(f, "parameter image of {got} bytes, expected {IMAGE_LEN}")
            }
            Self::Magic => write!(f, "not a parameter image (magic is not ADPT)"),
            Self::Version { found } => {
                write!(
                    f,
                    "parameter image version {found}, expected {IMAGE_VERSION}"
                )
            }
            Self::Count { found } => {
                write!(f, "parameter image of {found} parameters, expected {COUNT}")
            }
            Self::Crc { stored, computed } => write!(
                f,
                "parameter image CRC 0x{stored:08X} does not match its bytes (0x{computed:08X})"
            ),
            Self::Param(r) => write!(f, "parameter image refused: {r}"),
        }
    }
}

/// Copies `src` into the start of `dst` (as much as fits; no length check can fail).
fn put(dst: &mut [u8], src: &[u8]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = *s;
    }
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    let mut a = [0; 2];
    put(&mut a, b.get(at..).unwrap_or(&[]));
    u16::from_le_bytes(a)
}

impl ParamTable {
    /// The table as an image of [`IMAGE_LEN`] bytes.
    pub fn to_bytes(&self) -> [u8; IMAGE_LEN] {
        let mut out = [0u8; IMAGE_LEN];
        let (body, tail) = out.split_at_mut(IMAGE_LEN - 4);
        let (head, values) = body.split_at_mut(8);
        let count = COUNT as u16;
        put(head, &MAGIC);
        put(
            head.get_mut(4..).unwrap_or(&mut []),
            &IMAGE_VERSION.to_le_bytes(),
        );
        put(head.get_mut(6..).unwrap_or(&mut []), &count.to_le_bytes());
        for (chunk, v) in values.chunks_exact_mut(8).zip(self.values.iter()) {
            put(chunk, &v.to_le_bytes());
        }
        put(tail, &crc32(body).to_le_bytes());
        out
    }

    /// The table of an image written by [`ParamTable::to_bytes`], or why it is refused.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, ImageError> {
        if bytes.len() != IMAGE_LEN {
            return Err(ImageError::Length { got: bytes.len() });
        }
        let (body, tail) = bytes.split_at(IMAGE_LEN - 4);
        if body.get(..4) != Some(&MAGIC[..]) {
            return Err(ImageError::Magic);
        }
        let version = u16_at(body, 4);
        if version != IMAGE_VERSION {
            return Err(ImageError::Version { found: version });
        }
        let count = u16_at(body, 6);
        if usize::from(count) != COUNT {
            return Err(ImageError::Count { found: count });
        }
        let mut stored = [0; 4];
        put(&mut stored, tail);
        let stored = u32::from_le_bytes(stored);
        let computed = crc32(body);
        if stored != computed {
            return Err(ImageError::Crc { stored, computed });
        }
        let mut values = [0.0; COUNT];
        for (v, chunk) in values
            .iter_mut()
            .zip(body.get(8..).unwrap_or(&[]).chunks_exact(8))
        {
            let mut a = [0; 8];
            put(&mut a, chunk);
            *v = f64::from_le_bytes(a);
        }
        ParamTable::from_values(values).map_err(ImageError::Param)
    }
}
