//! Frame check sequences of the operations interfaces: CRC-16/CCITT-FALSE for telecommand frames
//! (ECSS-E-ST-70-41 / CCSDS TC frames use the same polynomial 0x1021, initial value 0xFFFF) and CRC-32
//! (IEEE 802.3, reflected polynomial 0xEDB88320) for checkpoint images.
//!
//! Bitwise, no table: 8 fixed iterations per byte over a slice of bounded length; the check values are
//! the catalogue's (CRC RevEng) for the ASCII string "123456789".
//!
//! ```
//! use adcs_core::app::crc;
//! assert_eq!(crc::crc16_ccitt_false(b"123456789"), 0x29B1);
//! assert_eq!(crc::crc32(b"123456789"), 0xCBF4_3926);
//! ```

/// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final XOR).
pub fn crc16_ccitt_false(data: &[u8]) -> u16 {
    let mut crc: u16 = 0xFFFF;
    for &b in data {
        crc ^= u16::from(b) << 8;
        for _ in 0..8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ 0x1021
            } else {
                crc << 1
            };
        }
    }
    crc
}

/// CRC-32 (IEEE 802.3: reflected poly 0xEDB88320, init and final XOR 0xFFFFFFFF).
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc: u32 = 0xFFFF_FFFF;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A single flipped bit anywhere changes both checks (CRCs detect every 1-bit error).
    #[test]
    fn single_bit_errors_are_detected() {
        let msg = *b"adcs telecommand";
        for i in 0..msg.len() * 8 {
            let mut m = msg;
            m[i / 8] ^= 1 << (i % 8);
            assert_ne!(crc16_ccitt_false(&m), crc16_ccitt_false(&msg));
            assert_ne!(crc32(&m), crc32(&msg));
        }
    }
}
