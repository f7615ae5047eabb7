//! Line output over semihosting without `core::fmt` (smaller, and free of formatting panic paths).

use cortex_m_semihosting::hio::{self, HostStream};

/// Longest line; longer lines are cut (never overflow).
const LINE: usize = 160;

/// One output line, assembled in a fixed buffer and written to the host's stdout in one call.
pub struct Line {
    buf: [u8; LINE],
    len: usize,
}

impl Line {
    /// Starts a line with a record tag such as `STEP`.
    pub fn new(tag: &str) -> Self {
        let mut line = Self {
            buf: [0; LINE],
            len: 0,
        };
        line.bytes(tag.as_bytes());
        line
    }

    /// Appends a space and a word.
    pub fn word(mut self, s: &str) -> Self {
        self.bytes(b" ");
        self.bytes(s.as_bytes());
        self
    }

    /// Appends a space and a decimal number.
    pub fn num(mut self, mut v: u64) -> Self {
        let mut digits = [0_u8; 20];
        let mut used = 0_usize;
        for slot in digits.iter_mut().rev() {
            // `v % 10 < 10`, so the cast cannot truncate.
            *slot = b'0' + (v % 10) as u8;
            v /= 10;
            used = used.saturating_add(1);
            if v == 0 {
                break;
            }
        }
        self.bytes(b" ");
        if let Some(d) = digits.get(digits.len().saturating_sub(used)..) {
            self.bytes(d);
        }
        self
    }

    fn bytes(&mut self, b: &[u8]) {
        for (slot, &c) in self.buf.iter_mut().skip(self.len).zip(b) {
            *slot = c;
            self.len = self.len.saturating_add(1);
        }
    }

    /// Writes the line and a newline to the host (ignored if semihosting is unavailable).
    pub fn emit(mut self) {
        self.bytes(b"\n");
        if let (Ok(mut stdout), Some(text)) = (hio::hstdout(), self.buf.get(..self.len)) {
            let _ = HostStream::write_all(&mut stdout, text);
        }
    }
}
