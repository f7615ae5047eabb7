//! CRC-32/ISO-HDLC (the CRC of zlib, PNG and Ethernet): polynomial 0x04C11DB7 reflected (0xEDB88320),
//! initial value and final XOR 0xFFFFFFFF, computed bit by bit (no table: 256 words of flash saved for a
//! check that runs once at start-up and once per patch).
//!
//! ```
//! // The catalogue's check value: the CRC of the nine ASCII bytes "123456789".
//! assert_eq!(adcs_core::params::crc32(b"123456789"), 0xCBF4_3926);
//! ```

/// CRC-32/ISO-HDLC of `bytes` (bounded: eight steps per byte).
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFF_u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            // Shift right; where the bit shifted out is set, XOR the reflected polynomial.
            let mask = (crc & 1).wrapping_neg();
            crc = (crc >> 1) ^ (0xEDB8_8320 & mask);
        }
    }
    !crc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The published check value of CRC-32/ISO-HDLC (Greg Cook's CRC catalogue; zlib's `crc32`), the
    /// empty input, and one byte (0x00 gives 0xD202EF8D in zlib).
    #[test]
    fn check_values() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
        assert_eq!(crc32(&[0]), 0xD202_EF8D);
    }

    /// A single flipped bit anywhere in a 64-byte message changes the CRC (CRC-32 detects every
    /// single-bit error).
    #[test]
    fn every_single_bit_error_is_detected() {
        let msg: [u8; 64] = core::array::from_fn(|i| (i * 37 + 11) as u8);
        let good = crc32(&msg);
        for bit in 0..64 * 8 {
            let mut m = msg;
            m[bit / 8] ^= 1 << (bit % 8);
            assert_ne!(crc32(&m), good, "bit {bit}");
        }
    }
}
