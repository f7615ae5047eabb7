//! The firmware under QEMU: finds `qemu-system-arm` and the `crates/adcs-fw` image (building it when
//! it is missing and the source tree is there), starts QEMU's MPS2 AN386 (Cortex-M4F) with UART0 on
//! QEMU's stdio pipes and `-icount shift=0` (1 ns of virtual time per instruction: the firmware's
//! instruction counts), and stops it on every exit path: [`Drop`] kills and reaps it, so an error, a
//! panic unwinding through the run, or a stop by SIGINT/SIGTERM/SIGHUP (the CLI's handler ends the run
//! normally) never leaves QEMU behind. A SIGKILL of the simulator cannot run any of that: on Linux
//! QEMU is started with `PR_SET_PDEATHSIG = SIGKILL`, so the kernel kills it when the thread that
//! started it ends (the simulator's death included; a run should therefore start QEMU on a thread that
//! lives as long as the run, as the CLI and `run` do).

use super::transport::{RecvError, StreamTransport, Transport};
use std::io::{self, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The QEMU binary (`ADCS_QEMU` overrides it).
pub fn qemu_binary() -> String {
    std::env::var("ADCS_QEMU").unwrap_or_else(|_| "qemu-system-arm".to_owned())
}

/// Source directory of the firmware crate.
pub fn firmware_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../adcs-fw")
}

/// The firmware image: `ADCS_FW_ELF` if set, else the release build of `crates/adcs-fw`.
pub fn default_firmware_elf() -> PathBuf {
    std::env::var_os("ADCS_FW_ELF").map_or_else(
        || firmware_dir().join("target/thumbv7em-none-eabihf/release/adcs-fw"),
        PathBuf::from,
    )
}

/// The firmware image, built (`cargo build --release` in `crates/adcs-fw`) when it is missing.
pub fn firmware_elf() -> Result<PathBuf, String> {
    let elf = default_firmware_elf();
    if elf.is_file() {
        return Ok(elf);
    }
    let dir = firmware_dir();
    if std::env::var_os("ADCS_FW_ELF").is_some() {
        return Err(format!(
            "ADCS_FW_ELF = {} is not a file; allowed: the path of a firmware image (unset: the \
             release build of crates/adcs-fw)",
            elf.display()
        ));
    }
    if !dir.join("Cargo.toml").is_file() {
        return Err(format!(
            "firmware image {} not found; build it with `cargo build --release` in crates/adcs-fw \
             (or set ADCS_FW_ELF)",
            elf.display()
        ));
    }
    eprintln!(
        "building the flight firmware (cargo build --release in {})",
        dir.display()
    );
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()))
        .args(["build", "--release"])
        .current_dir(&dir)
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("RUSTFLAGS")
        .status()
        .map_err(|e| format!("cannot run cargo to build the firmware: {e}"))?;
    if !status.success() || !elf.is_file() {
        return Err(format!(
            "building the firmware failed ({status}); run `cargo build --release` in {} (it needs \
             `rustup target add thumbv7em-none-eabihf`)",
            dir.display()
        ));
    }
    Ok(elf)
}

/// QEMU running the firmware, its UART0 as the transport.
pub struct Qemu {
    child: Child,
    link: StreamTransport,
    stderr: Arc<Mutex<String>>,
    pid: u32,
}

/// QEMU's board for the firmware: the MPS2 AN386 (Cortex-M4 with FPU), one instruction per virtual
/// nanosecond so SysTick counts instructions.
pub const BOARD_ARGS: [&str; 6] = [
    "-machine",
    "mps2-an386",
    "-cpu",
    "cortex-m4",
    "-icount",
    "shift=0",
];

impl Qemu {
    /// Starts [`qemu_binary`] on `elf`.
    pub fn start(elf: &Path) -> Result<Self, String> {
        Self::start_with(&qemu_binary(), elf)
    }

    /// Starts the QEMU binary `bin` on `elf`.
    pub fn start_with(bin: &str, elf: &Path) -> Result<Self, String> {
        let mut cmd = Command::new(bin);
        die_with_parent(&mut cmd);
        let mut child = cmd
            .args(BOARD_ARGS)
            .args(["-display", "none", "-monitor", "none"])
            .args([
                "-chardev",
                "stdio,id=uart0,signal=off",
                "-serial",
                "chardev:uart0",
            ])
            .arg("-kernel")
            .arg(elf)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| {
                if e.kind() == io::ErrorKind::NotFound {
                    format!(
                        "`{bin}` not found: install QEMU (Debian/Ubuntu: `apt-get install \
                         qemu-system-arm`; scripts/embedded-report.sh installs it) or set ADCS_QEMU"
                    )
                } else {
                    format!("cannot start `{bin}`: {e}")
                }
            })?;
        let pid = child.id();
        let (Some(stdin), Some(stdout), Some(mut err)) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take())
        else {
            let _ = child.kill();
            let _ = child.wait();
            return Err("QEMU started without its stdio pipes".to_owned());
        };
        let stderr = Arc::new(Mutex::new(String::new()));
        let sink = stderr.clone();
        std::thread::spawn(move || {
            let mut s = String::new();
            let _ = err.read_to_string(&mut s);
            if let Ok(mut g) = sink.lock() {
                g.push_str(&s);
            }
        });
        let link = StreamTransport::new(
            format!("QEMU mps2-an386 (pid {pid}, {})", elf.display()),
            Box::new(stdin),
            Box::new(stdout),
        );
        Ok(Self {
            child,
            link,
            stderr,
            pid,
        })
    }

    /// QEMU's process id.
    pub fn pid(&self) -> u32 {
        self.pid
    }
}

/// Has the kernel send SIGKILL to the child when the thread that spawns it ends (Linux
/// `prctl(PR_SET_PDEATHSIG)`), so a simulator killed without a chance to clean up takes QEMU with it.
/// A parent that died between the fork and the `prctl` is caught by the parent-pid check.
#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn die_with_parent(cmd: &mut Command) {
    use std::os::unix::process::CommandExt;
    let parent = std::process::id() as libc::pid_t;
    // SAFETY: the closure runs in the forked child before `exec` and calls only async-signal-safe
    // functions (`prctl`, `getppid`, `_exit`); it allocates nothing and touches no lock.
    unsafe {
        cmd.pre_exec(move || {
            if libc::prctl(
                libc::PR_SET_PDEATHSIG,
                libc::SIGKILL as libc::c_ulong,
                0 as libc::c_ulong,
                0 as libc::c_ulong,
                0 as libc::c_ulong,
            ) != 0
            {
                return Err(io::Error::last_os_error());
            }
            if libc::getppid() != parent {
                libc::_exit(1);
            }
            Ok(())
        });
    }
}

/// Elsewhere QEMU outlives a killed simulator (the orderly exit paths still stop it).
#[cfg(not(target_os = "linux"))]
fn die_with_parent(_cmd: &mut Command) {}

impl Transport for Qemu {
    fn describe(&self) -> String {
        self.link.describe()
    }

    fn send(&mut self, frame: &[u8]) -> io::Result<()> {
        self.link.send(frame)
    }

    fn recv(&mut self, timeout: Duration) -> Result<Vec<u8>, RecvError> {
        self.link.recv(timeout)
    }

    fn diagnostics(&mut self) -> String {
        let status = match self.child.try_wait() {
            Ok(Some(s)) => format!("QEMU exited ({s})"),
            Ok(None) => "QEMU still running".to_owned(),
            Err(e) => format!("QEMU status unknown: {e}"),
        };
        // Give the stderr thread a moment to collect what an exiting QEMU printed.
        std::thread::sleep(Duration::from_millis(50));
        let err = self
            .stderr
            .lock()
            .map(|s| s.trim().to_owned())
            .unwrap_or_default();
        if err.is_empty() {
            status
        } else {
            format!("{status}; QEMU stderr: {err}")
        }
    }
}

impl Drop for Qemu {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
