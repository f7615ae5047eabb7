//! # adcs-fw: the flight firmware in the loop
//!
//! A `thumbv7em-none-eabihf` (Cortex-M4F) application that flies `adcs-core`'s `f32` flight cycle
//! ([`cycle`]: the same code the simulator's host build runs) for a simulator on the other end of UART0
//! ([`uart`]), frame for frame in lockstep, with the protocol of `adcs-link`:
//!
//! 1. at reset: paint the stack ([`stack`]), send `Hello`;
//! 2. `Boot` (the flight parameter table image): configure, answer `BootAck`;
//! 3. per cycle: `Input` → sun sensors and `app::step` → `Output` with the cycle's instruction count and
//!    the stack high-water mark of the loop (the stack is repainted after the configuration).
//!
//! A frame that fails COBS, CRC, decoding or the sequence check is answered with a `Status` and not
//! acted upon. No semihosting: under QEMU the image runs until QEMU is stopped.
//!
//! Instruction counts: under `qemu-system-arm -icount shift=0` virtual time advances 1 ns per executed
//! instruction and SysTick, clocked at the board's 25 MHz, ticks every 40 instructions (the probe's
//! method, crates/adcs-fw-probe); a cycle's count is its SysTick ticks × 40, ±40. On a board the same
//! field holds core cycles / 40 × 40.
#![no_std]
#![no_main]

mod cycle;
mod stack;
mod uart;

use adcs_link::{Body, MAX_FRAME, MAX_RAW, PROTOCOL_VERSION, Status, StatusCode};
use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::entry;
use cycle::Cycle;

/// Instructions per SysTick tick under `-icount shift=0` with the 25 MHz core clock.
const INSNS_PER_TICK: u32 = 40;
const RELOAD: u32 = 0x00FF_FFFF;

/// The firmware's frame sender: its own sequence numbers from 0.
struct Tx {
    seq: u32,
    buf: &'static mut [u8; MAX_FRAME],
}

impl Tx {
    fn send(&mut self, body: &Body<'_>) {
        if let Ok(n) = adcs_link::encode(self.seq, body, self.buf) {
            uart::write_all(self.buf.get(..n).unwrap_or(&[]));
        }
        self.seq = self.seq.wrapping_add(1);
    }

    fn refuse(&mut self, code: StatusCode, refused_seq: u32, detail: u32) {
        self.send(&Body::Status(Status {
            code,
            refused_seq,
            detail,
        }));
    }
}

/// Reads one frame up to its zero delimiter; `None` when it overran the buffer (the rest is dropped).
fn read_frame(buf: &mut [u8; MAX_FRAME]) -> Option<usize> {
    let mut n = 0usize;
    let mut overrun = false;
    loop {
        let b = uart::read();
        if b == 0 {
            return if overrun { None } else { Some(n) };
        }
        match buf.get_mut(n) {
            Some(slot) => {
                *slot = b;
                n += 1;
            }
            None => overrun = true,
        }
    }
}

fn ticks(syst_now: u32, before: u32) -> u32 {
    // SysTick counts down and wraps at RELOAD + 1; one cycle is far shorter than a period.
    before.wrapping_sub(syst_now) & RELOAD
}

#[entry]
fn main() -> ! {
    // `#[entry]` turns these into `&'static mut` (in .bss), so the buffers and the flight state are
    // static RAM, not stack.
    static mut TX: [u8; MAX_FRAME] = [0; MAX_FRAME];
    static mut RX: [u8; MAX_FRAME] = [0; MAX_FRAME];
    static mut SCRATCH: [u8; MAX_RAW] = [0; MAX_RAW];
    static mut FLIGHT: Option<Cycle> = None;
    stack::paint();
    uart::init();
    if let Some(mut p) = cortex_m::Peripherals::take() {
        p.SYST.set_clock_source(SystClkSource::Core);
        p.SYST.set_reload(RELOAD);
        p.SYST.clear_current();
        p.SYST.enable_counter();
    }
    let mut tx = Tx { seq: 0, buf: TX };
    let rx = RX;
    let scratch = SCRATCH;
    let flight = FLIGHT;
    let mut expected: u32 = 0;
    tx.send(&Body::Hello {
        version: PROTOCOL_VERSION,
    });
    loop {
        let Some(n) = read_frame(rx) else {
            tx.refuse(StatusCode::Framing, u32::MAX, 0);
            continue;
        };
        let (seq, body) = match adcs_link::decode(rx.get(..n).unwrap_or(&[]), scratch) {
            Ok(f) => f,
            Err(e) => {
                tx.refuse(e.status_code(), u32::MAX, 0);
                continue;
            }
        };
        // A boot frame starts a session at its own sequence number (a simulator restarted against a
        // board that was not reset); every other frame must be the next one.
        if seq != expected && !matches!(body, Body::Boot(_)) {
            tx.refuse(StatusCode::OutOfOrder, seq, expected);
            continue;
        }
        expected = expected.wrapping_add(1);
        match body {
            Body::Boot(boot) => match configure(flight, &boot) {
                Ok(table_crc) => {
                    // Repainted after the configuration (whose temporaries are the deepest use of
                    // all): the reported mark is the flight loop's.
                    stack::paint();
                    tx.send(&Body::BootAck { table_crc });
                }
                Err((code, detail)) => tx.refuse(code, seq, detail),
            },
            Body::Input(input) => match flight.as_mut() {
                Some(c) => {
                    let t0 = SYST::get_current();
                    let mut out = c.step(&input);
                    let t1 = SYST::get_current();
                    out.instructions = ticks(t1, t0).saturating_mul(INSNS_PER_TICK);
                    out.stack_hwm_bytes = stack::high_water_bytes();
                    tx.send(&Body::Output(out));
                }
                None => tx.refuse(StatusCode::NotBooted, seq, 0),
            },
            _ => tx.refuse(StatusCode::Unexpected, seq, 0),
        }
    }
}

/// Configures the flight cycle in place (its own frame, so the configuration's temporaries are not
/// part of `main`'s frame for the rest of the run).
#[inline(never)]
fn configure(
    flight: &mut Option<Cycle>,
    boot: &adcs_link::Boot<'_>,
) -> Result<u32, (StatusCode, u32)> {
    let (c, table_crc) = Cycle::new(boot)?;
    *flight = Some(c);
    Ok(table_crc)
}

/// Panic handler of the `panic-never` build: a call to a symbol that exists nowhere, so the image links
/// only if no call to it survives optimisation.
#[cfg(feature = "panic-never")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    unsafe extern "C" {
        fn __adcs_panic_path_linked() -> !;
    }
    // SAFETY: never executed; the symbol is deliberately undefined (see above).
    unsafe { __adcs_panic_path_linked() }
}

/// Panic handler of the default build: stop answering (the simulator's timeout reports it). The same
/// image links with `panic-never` (scripts/embedded-report.sh checks it), so this handler is never
/// reached.
#[cfg(not(feature = "panic-never"))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        cortex_m::asm::wfi();
    }
}
