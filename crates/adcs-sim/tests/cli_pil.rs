//! The CLI with the firmware in the loop (`--fsw qemu`): a `SIGKILL`ed simulator takes QEMU with it,
//! and a scenario the firmware cannot fly is an invalid input (exit 2) whether `fsw.target` or the
//! command line chose the firmware. Needs `qemu-system-arm` and builds the firmware if it is missing
//! (as `tests/tests/pil_closed_loop.rs`).

use crate::common;

use common::*;
use std::path::Path;
use std::time::{Duration, Instant};

/// The children of process `pid` (Linux `/proc`), by their process ids.
fn children_of(pid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").into_iter().flatten().flatten() {
        let Ok(child) = e.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(e.path().join("stat")) else {
            continue;
        };
        // pid (comm) state ppid ...: comm may hold spaces, so read after its closing parenthesis.
        let ppid = stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().nth(1))
            .and_then(|p| p.parse::<u32>().ok());
        if ppid == Some(pid) {
            out.push(child);
        }
    }
    out
}

/// Whether process `pid` is still running (a zombie awaiting its reaper is not).
fn running(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat")).is_ok_and(|s| {
        s.rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().next())
            .is_some_and(|state| state != "Z" && state != "X")
    })
}

#[test]
fn a_sigkilled_simulator_leaves_no_qemu_behind() {
    // The image must exist before the CLI starts, or the CLI would spend the test building it.
    adcs_sim::pil::qemu::firmware_elf().expect("the firmware image builds");
    let d = scratch("pil-kill");
    let log = d.join("k.mcap");
    let sc = scenario();
    let child = spawn(&[
        "run",
        sc.to_str().unwrap(),
        "--fsw",
        "qemu",
        "--duration",
        "100000",
        "--out",
        log.to_str().unwrap(),
    ]);
    let cli = child.id();
    let mut qemu = Vec::new();
    wait_for("QEMU started by the CLI", || {
        qemu = children_of(cli);
        !qemu.is_empty()
    });
    // Under way: the firmware answered and the log has its first chunk.
    wait_for("the first flushed chunk", || {
        std::fs::metadata(&log).is_ok_and(|m| m.len() > 0)
    });
    signal(&child, "KILL");
    let out = child.wait_with_output().unwrap();
    assert_eq!(code(&out), None, "killed by the signal");
    // The kernel's parent-death signal reaches QEMU at once; two seconds leave room for a loaded
    // machine to schedule its exit.
    let t0 = Instant::now();
    while qemu.iter().any(|p| running(*p)) && t0.elapsed() < Duration::from_secs(2) {
        std::thread::sleep(Duration::from_millis(20));
    }
    let left: Vec<u32> = qemu.iter().copied().filter(|p| running(*p)).collect();
    for p in &left {
        let _ = std::process::Command::new("kill")
            .args(["-KILL", &p.to_string()])
            .status();
    }
    assert!(left.is_empty(), "QEMU still running after 2 s: {left:?}");
    std::fs::remove_dir_all(d).ok();
}

/// Writes `detumble-3u` with the `[fsw]` keys `set` (`key = value` lines, replacing the file's) into
/// `dir`.
fn detumble_with_fsw(dir: &Path, tag: &str, set: &[&str]) -> std::path::PathBuf {
    let text = std::fs::read_to_string(scenario()).unwrap();
    let (head, fsw) = text
        .split_once("\n[fsw]\n")
        .expect("detumble-3u has an [fsw] table");
    let keys: Vec<&str> = set
        .iter()
        .map(|l| l.split('=').next().unwrap().trim())
        .collect();
    let kept: Vec<&str> = fsw
        .lines()
        .filter(|l| !keys.contains(&l.split('=').next().unwrap_or("").trim()))
        .collect();
    let text = format!("{head}\n[fsw]\n{}\n{}\n", set.join("\n"), kept.join("\n"));
    let p = dir.join(format!("{tag}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_scenario_the_firmware_cannot_fly_is_invalid_from_the_file_and_the_command_line() {
    let d = scratch("pil-invalid");
    for (tag, extra, field) in [
        ("none", "kind = \"none\"", "fsw.kind = \"none\""),
        ("bdot", "kind = \"truth_bdot\"", "fsw.kind = \"truth_bdot\""),
        ("f64", "scalar = \"f64\"", "fsw.scalar = \"f64\""),
    ] {
        let on_cli = detumble_with_fsw(&d, tag, &[extra]);
        let in_file = detumble_with_fsw(&d, &format!("{tag}-file"), &[extra, "target = \"qemu\""]);
        let a = run(&["run", on_cli.to_str().unwrap(), "--fsw", "qemu", "--no-log"]);
        let b = run(&["check", in_file.to_str().unwrap()]);
        let c = run(&["run", in_file.to_str().unwrap(), "--no-log"]);
        let ea = String::from_utf8_lossy(&a.stderr).into_owned();
        let eb = String::from_utf8_lossy(&b.stderr).into_owned();
        let ec = String::from_utf8_lossy(&c.stderr).into_owned();
        assert_eq!(code(&a), Some(2), "{tag} --fsw qemu: {ea}");
        assert_eq!(code(&b), Some(2), "{tag} check: {eb}");
        assert_eq!(code(&c), Some(2), "{tag} run: {ec}");
        for e in [&ea, &eb, &ec] {
            assert!(e.contains("fsw.target") && e.contains(field), "{tag}: {e}");
        }
        // The same refusal: the command line's message is the file's, after the flag.
        let reason = |e: &str| {
            e.rsplit_once("fsw.target")
                .map(|(_, r)| r.trim().to_owned())
        };
        assert_eq!(reason(&ea), reason(&eb), "{tag}");
    }
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn a_bad_pil_timeout_is_an_invalid_input_naming_the_variable() {
    // 1e30 s overflowed `Duration` (a panic); 0, negative and text fell back to the default silently.
    for bad in ["1e30", "0", "-5", "abc"] {
        let out = bin()
            .env("ADCS_PIL_TIMEOUT_S", bad)
            .args([
                "run",
                scenario().to_str().unwrap(),
                "--fsw",
                "qemu",
                "--no-log",
            ])
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(code(&out), Some(2), "{bad}: {e}");
        assert!(
            e.contains("ADCS_PIL_TIMEOUT_S") && e.contains("allowed"),
            "{bad}: {e}"
        );
        assert!(!e.contains("panicked"), "{bad}: {e}");
    }
}

#[test]
fn a_serial_port_that_is_not_a_device_is_an_invalid_argument() {
    let d = scratch("pil-serial");
    let file = d.join("not-a-port");
    std::fs::write(&file, "").unwrap();
    for (port, why) in [
        ("/nonexistent/adcs-port".to_owned(), "No such file"),
        (file.display().to_string(), "not a character device"),
    ] {
        let out = run(&[
            "run",
            scenario().to_str().unwrap(),
            "--fsw",
            &format!("serial:{port}"),
            "--no-log",
        ]);
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(code(&out), Some(2), "{port}: {e}");
        assert!(
            e.contains("--fsw serial:") && e.contains(why),
            "{port}: {e}"
        );
    }
    std::fs::remove_dir_all(d).ok();
}
