//! Processor in the loop (issue 16): the flight firmware (`crates/adcs-fw`) under QEMU flies
//! `detumble-3u` for 30 s (300 cycles) and every flight output equals the host's `f32` cycle bit for bit
//! (same code, same IEEE arithmetic, same libm: no tolerance); the long windows (3000 s, one orbit)
//! are scripts/pil-equivalence.sh's, output in docs/pil-equivalence.md. Needs `qemu-system-arm`
//! (scripts/test.sh installs it) and builds the firmware if it is missing.

use adcs_sim::pil::qemu::Qemu;
use adcs_sim::pil::{FswChoice, PilFsw, compare};
use adcs_sim::run::RunError;
use adcs_sim::scenario::{Scenario, Source};
use std::path::Path;
use std::time::Duration;

fn scenario(name: &str) -> Scenario {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(name);
    Scenario::load(&Source::from_path(&p).unwrap()).unwrap()
}

/// `stack_bytes` of the firmware probe's `[memory]` gates (crates/adcs-fw-probe/budgets.toml): the
/// bound of the flight image's worst-case stack that the probe's static analysis is held to.
fn probe_stack_bound_bytes() -> u32 {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/adcs-fw-probe/budgets.toml");
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .find_map(|l| l.strip_prefix("stack_bytes = ")?.trim().parse().ok())
        .expect("budgets.toml has [memory] stack_bytes")
}

#[test]
fn firmware_in_the_loop_equals_the_host_build_bit_for_bit() {
    let sc = scenario("detumble-3u.toml");
    let log = std::env::temp_dir().join(format!("adcs-pil-target-{}.mcap", std::process::id()));
    let e = compare::equivalence_logged(&sc, 30.0, &FswChoice::Qemu, Some(log.clone())).unwrap();
    assert_eq!(e.cycles, (300, 300));
    assert_eq!(e.divergence, None, "first divergent cycle and field");
    assert_eq!(
        e.sil.final_rate_deg_s.to_bits(),
        e.pil.final_rate_deg_s.to_bits()
    );
    // The firmware measured itself: a cycle is thousands of instructions, and the painted stack of
    // the loop is non-zero and within the 64 KiB of RAM.
    let (median, max) = e.instructions_median_max;
    assert!(
        median >= 1000 && max >= median,
        "instructions {median} / {max}"
    );
    assert!(e.stack_hwm_bytes > 0 && e.stack_hwm_bytes < 64 * 1024);

    // The log's /fsw/target: one message per flight cycle (10 Hz over 30 s), each with a cost that
    // is non-zero and whose stack mark is within the probe's bound; the summary's figures are the
    // same cycles' median and maximum.
    let bytes = std::fs::read(&log).unwrap();
    let mut costs = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/fsw/target" {
            let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            let i = v["instructions"].as_u64().unwrap() as u32;
            let s = v["stack_hwm_bytes"].as_u64().unwrap() as u32;
            costs.push((v["t_s"].as_f64().unwrap(), i, s));
        }
    }
    std::fs::remove_file(&log).ok();
    assert_eq!(costs.len(), 300, "one /fsw/target message per cycle");
    let off = costs
        .iter()
        .enumerate()
        .find(|(k, c)| (c.0 - *k as f64 * 0.1).abs() > 1e-9);
    assert_eq!(off, None, "cycle times 0, 0.1, 0.2 ... s");
    let bound = probe_stack_bound_bytes();
    for (t, i, s) in &costs {
        assert!(
            *i > 0 && *s > 0 && *s <= bound,
            "t = {t}: {i} instructions, {s} B (bound {bound})"
        );
    }
    let t = e
        .pil
        .target
        .expect("the PIL summary has the target's figures");
    assert_eq!(t.cycles, 300);
    assert_eq!((t.instructions_median, t.instructions_max), (median, max));
    assert_eq!(t.stack_hwm_max_bytes, e.stack_hwm_bytes);
    assert!(
        e.sil.target.is_none(),
        "the host run reports no target cost"
    );
}

#[test]
fn a_missing_qemu_is_a_clear_error_naming_it() {
    let elf = Path::new("unused.elf");
    let Err(m) = Qemu::start_with("/nonexistent/qemu-system-arm", elf) else {
        panic!("started a QEMU that does not exist");
    };
    assert!(
        m.contains("not found") && m.contains("apt-get install qemu-system-arm"),
        "{m}"
    );
}

#[test]
fn a_firmware_that_never_answers_ends_the_run_with_the_last_frames() {
    // QEMU boots an image that is no firmware (a scenario file: no vector table), which never
    // answers: the boot times out and the error names the timeout, the frames and QEMU's state.
    let sc = scenario("detumble-3u.toml");
    let bogus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/detumble-3u.toml");
    let q = Qemu::start(&bogus).unwrap();
    let n_orb = adcs_sim::initial::Initial::from_scenario(&sc)
        .unwrap()
        .n_orb;
    let r = PilFsw::connect(
        "test".into(),
        Box::new(q),
        &sc,
        n_orb,
        Duration::from_secs(2),
    );
    match r {
        Err(RunError::Fsw { source, .. }) => {
            let m = &source.message;
            assert!(
                m.contains("did not answer") || m.contains("link closed"),
                "{m}"
            );
            assert!(m.contains("last frame sent: ") && m.contains("QEMU"), "{m}");
        }
        Err(other) => panic!("wrong error: {other}"),
        Ok(_) => panic!("a bogus image booted"),
    }
}

/// QEMU started by the test, killed when dropped.
struct Killed(std::process::Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn the_hardware_in_the_loop_path_flies_the_firmware_on_qemus_pty() {
    // `--fsw serial:PATH` against QEMU's pty: the path a board on a serial port takes.
    use std::io::BufRead;
    let elf = adcs_sim::pil::qemu::firmware_elf().unwrap();
    let mut child = std::process::Command::new(adcs_sim::pil::qemu::qemu_binary())
        .args(adcs_sim::pil::qemu::BOARD_ARGS)
        .args([
            "-display", "none", "-monitor", "none", "-serial", "pty", "-kernel",
        ])
        .arg(&elf)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let out = child.stdout.take().unwrap();
    let _guard = Killed(child);
    let mut line = String::new();
    std::io::BufReader::new(out).read_line(&mut line).unwrap();
    let pty = line
        .split_whitespace()
        .find(|w| w.starts_with("/dev/pts/"))
        .unwrap_or_else(|| panic!("no pty in QEMU's output: {line}"));
    let sc = scenario("detumble-3u.toml");
    let e = compare::equivalence(&sc, 10.0, &FswChoice::Serial(pty.into())).unwrap();
    assert_eq!(e.cycles, (100, 100));
    assert_eq!(e.divergence, None);
}
