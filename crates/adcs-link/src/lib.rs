//! # adcs-link: the frames between the simulator and the flight firmware
//!
//! One protocol for processor-in-the-loop (QEMU) and hardware-in-the-loop (a board on a serial port):
//! the simulator sends a boot frame (the flight parameter table image of `adcs_core::params`, which
//! carries its own version and CRC), then one [`Input`] per flight cycle; the firmware answers each with
//! one [`Output`], or with a [`Status`] when it refuses a frame. Both ends use these types and
//! [`encode`]/[`decode`]; `no_std`, no allocation, no panics.
//!
//! ## Wire format
//!
//! ```text
//! COBS( seq: u32 ++ tag: u8 ++ body ++ CRC-32(the bytes before it) ) ++ 0x00
//! ```
//!
//! Every field is fixed-width little-endian (`layout`: floats bit for bit, `bool` and `Option` flags one
//! byte, 0 or 1); tags 0 to 5 are `Hello`, `Boot`, `BootAck`, `Input`, `Output`, `Status`. An explicit
//! layout rather than a serde format: the encoder and decoder check every index, so the firmware links
//! with a panic handler that does not exist (`crates/adcs-fw`, feature `panic-never`).
//!
//! `seq` counts each sender's frames from 0; each end checks that the other's arrive in order (a boot
//! frame starts a session at its own number, so a simulator can reconnect to a board that was not
//! reset). A frame whose COBS, CRC, length or body decoding fails is refused ([`LinkError`]) and
//! never acted upon; the receiver reports it (the firmware with a [`Status`] frame, the simulator with
//! an error naming the frame) and resynchronises at the next zero byte.
#![no_std]

pub mod cobs;
mod frame;
mod layout;
mod wire;

pub use frame::{Body, Boot, Input, Output, Status, StatusCode};
pub use wire::{LinkError, MAX_FRAME, MAX_RAW, decode, encode};

/// Protocol version, sent by the firmware in its [`Body::Hello`] and checked by the simulator.
pub const PROTOCOL_VERSION: u16 = 1;
