//! Processor and hardware in the loop: the flight firmware (`crates/adcs-fw`, the `adcs-core` `f32`
//! cycle on a Cortex-M4F) flies the closed loop through the [`crate::fsw::FlightSoftware`] seam.
//!
//! * [`transport`]: the frame link ([`transport::Transport`]) and its byte-stream implementation;
//! * [`qemu`]: QEMU's MPS2 AN386 running the firmware image (processor in the loop);
//! * [`serial`]: a board on a serial port (hardware in the loop), or QEMU's pty;
//! * [`link`]: [`PilFsw`], the lockstep exchange of `adcs-link` frames;
//! * [`compare`]: the cycle-by-cycle comparison of two runs' flight outputs.
//!
//! The scenario chooses with `fsw.target = "host" | "qemu"`; the CLI overrides it with
//! `--fsw host|qemu|serial:PATH` ([`FswChoice`]).

pub mod compare;
pub mod link;
pub mod qemu;
pub mod serial;
pub mod transport;

pub use link::PilFsw;

use crate::fsw::{BuiltinFsw, FlightSoftware, FswError};
use crate::run::RunError;
use crate::scenario::{FlightScalar, FswTarget, Scenario};
use std::path::PathBuf;

/// Where the flight software runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FswChoice {
    /// `adcs-core` in this process.
    Host,
    /// The firmware under QEMU.
    Qemu,
    /// The firmware on a serial port (a board, or QEMU's pty).
    Serial(PathBuf),
}

impl FswChoice {
    /// The scenario's `fsw.target`.
    pub fn of(sc: &Scenario) -> Self {
        match sc.fsw.target {
            FswTarget::Host => Self::Host,
            FswTarget::Qemu => Self::Qemu,
        }
    }
}

impl std::str::FromStr for FswChoice {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "host" => Ok(Self::Host),
            "qemu" => Ok(Self::Qemu),
            _ => match s.strip_prefix("serial:") {
                Some(p) if !p.is_empty() => Ok(Self::Serial(PathBuf::from(p))),
                _ => Err(format!(
                    "`{s}`; allowed: host, qemu or serial:PATH (a serial port or pty)"
                )),
            },
        }
    }
}

fn startup(name: &str, message: String) -> RunError {
    RunError::Fsw {
        name: name.to_owned(),
        t_s: 0.0,
        source: FswError { message },
    }
}

/// The flight software of `choice` for scenario `sc` (orbit mean motion `orbit_rate_rad_s`), booted and
/// ready: the host build, or the firmware configured over its link from the same parameter table.
pub fn flight_software(
    sc: &Scenario,
    choice: &FswChoice,
    orbit_rate_rad_s: f64,
) -> Result<Box<dyn FlightSoftware>, RunError> {
    if *choice != FswChoice::Host && sc.fsw.scalar != FlightScalar::F32 {
        return Err(startup(
            "adcs-fw",
            "the firmware runs the f32 flight cycle; allowed with --fsw qemu|serial: fsw.scalar = \"f32\""
                .to_owned(),
        ));
    }
    if *choice != FswChoice::Host && sc.fsw.kind != crate::scenario::FswKind::Builtin {
        return Err(startup(
            "adcs-fw",
            "the firmware flies the built-in flight cycle; allowed with --fsw qemu|serial: fsw.kind = \"builtin\""
                .to_owned(),
        ));
    }
    let timeout = if *choice == FswChoice::Host {
        link::DEFAULT_TIMEOUT
    } else {
        link::timeout_from_env().map_err(|m| startup("adcs-fw", m))?
    };
    Ok(match choice {
        FswChoice::Host => Box::new(BuiltinFsw::new(sc, orbit_rate_rad_s)?),
        FswChoice::Qemu => {
            let name = "adcs-fw f32 on QEMU mps2-an386";
            let elf = qemu::firmware_elf().map_err(|m| startup(name, m))?;
            let q = qemu::Qemu::start(&elf).map_err(|m| startup(name, m))?;
            Box::new(PilFsw::connect(
                name.to_owned(),
                Box::new(q),
                sc,
                orbit_rate_rad_s,
                timeout,
            )?)
        }
        FswChoice::Serial(path) => {
            let name = "adcs-fw f32 on a serial port";
            let t = serial::open(path).map_err(|m| startup(name, m))?;
            Box::new(PilFsw::connect(
                name.to_owned(),
                Box::new(t),
                sc,
                orbit_rate_rad_s,
                timeout,
            )?)
        }
    })
}

/// [`crate::run::run`] with the flight software of `choice` (whatever the scenario's `fsw.target`).
pub fn run_on(
    sc: &Scenario,
    opts: &crate::run::RunOptions,
    choice: &FswChoice,
) -> Result<crate::run::RunResult, RunError> {
    let n_orb = crate::initial::Initial::from_scenario(sc)?.n_orb;
    let mut fsw = flight_software(sc, choice, n_orb)?;
    crate::run::run_with(sc, opts, fsw.as_mut())
}
