//! A run killed with `SIGKILL` at a known simulated time, then `adcs-sim recover`: the rebuilt log
//! opens with the summary-using reader, holds a bit-identical prefix of an uninterrupted run's messages,
//! and ends within the promised flush interval of the time the run had reached.

use crate::common;

use adcs_sim::log::{FLUSH_SIM_S, HALT_ENV};
use common::*;

/// Simulated time at which the run is halted and killed, s: a multiple of the flush interval, the
/// worst case (the chunk that would have been flushed at this very tick is lost whole).
const KILL_AT_S: f64 = 100.0;

/// The scenario's log period, s (`log.rate_hz = 1`).
const LOG_PERIOD_S: f64 = 1.0;

#[test]
fn a_killed_run_is_recovered_to_within_the_flush_interval() {
    let d = scratch("recover");
    let sc = scenario();
    let sc = sc.to_str().unwrap();
    let (cut, fixed, reference) = (d.join("cut.mcap"), d.join("fixed.mcap"), d.join("ref.mcap"));

    let mut child = bin()
        .args([
            "run",
            sc,
            "--duration",
            "150",
            "--out",
            cut.to_str().unwrap(),
        ])
        .env(HALT_ENV, KILL_AT_S.to_string())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The writer announces the halt on stderr once it has reached KILL_AT_S.
    let mut stderr = child.stderr.take().unwrap();
    let mut seen = String::new();
    wait_for("the halt message", || {
        use std::io::Read;
        let mut buf = [0u8; 256];
        let n = stderr.read(&mut buf).unwrap_or(0);
        seen.push_str(&String::from_utf8_lossy(&buf[..n]));
        seen.contains("log halted at t = 100 s")
    });
    signal(&child, "KILL");
    let status = child.wait().unwrap();
    assert_eq!(status.code(), None, "killed by the signal");
    assert!(!is_complete(&cut), "a killed run leaves no summary section");

    let out = run(&[
        "recover",
        cut.to_str().unwrap(),
        "--out",
        fixed.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        code(&out),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("recovered "), "{text}");
    assert!(!text.contains("was complete"), "the input was cut: {text}");

    // The same run, uninterrupted.
    let out = run(&[
        "run",
        sc,
        "--duration",
        "150",
        "--out",
        reference.to_str().unwrap(),
    ]);
    assert_eq!(code(&out), Some(0));

    let got = read_indexed(&fixed);
    let full = read_indexed(&reference);
    assert!(!got.is_empty());
    assert_eq!(&full[..got.len()], &got[..], "a bit-identical prefix");
    let t0 = full[0].1;
    let last_s = (got[got.len() - 1].1 - t0) as f64 * 1e-9;
    // Chunks are flushed every FLUSH_SIM_S of message time, ending between ticks: the messages of
    // less than FLUSH_SIM_S before the kill, and the tick in progress, are all that is lost.
    assert!(last_s < KILL_AT_S, "{last_s}");
    assert!(
        last_s >= KILL_AT_S - FLUSH_SIM_S - LOG_PERIOD_S,
        "recovered up to {last_s} s of {KILL_AT_S} s"
    );
    // Whole ticks: every channel ends at the same time.
    let topics: std::collections::BTreeSet<&str> = full.iter().map(|m| m.0.as_str()).collect();
    for topic in topics {
        let last = got.iter().rev().find(|m| m.0 == topic).unwrap().1;
        assert_eq!(last, got[got.len() - 1].1, "{topic}");
    }
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn recover_refuses_what_it_cannot_use_by_name() {
    let d = scratch("recover-bad");
    let sc = scenario();
    let junk = d.join("junk.mcap");
    std::fs::write(&junk, b"not an mcap file").unwrap();
    let cases: [(Vec<String>, &str); 4] = [
        (
            vec!["recover".into(), d.join("none.mcap").display().to_string()],
            "none.mcap",
        ),
        (
            vec!["recover".into(), junk.display().to_string()],
            "junk.mcap",
        ),
        (
            vec!["recover".into(), sc.display().to_string()],
            "detumble-3u.toml",
        ),
        (
            vec![
                "recover".into(),
                junk.display().to_string(),
                "--out".into(),
                junk.display().to_string(),
            ],
            "--out",
        ),
    ];
    for (args, name) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(code(&out), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(name),
            "{args:?}: {err}"
        );
    }
    assert_eq!(std::fs::read(&junk).unwrap(), b"not an mcap file");
    std::fs::remove_dir_all(d).ok();
}

/// A failed recovery removes its partial output only when that is a regular file: a device named as
/// the output (here a full device of the test's own, `mknod c 1 7`) fails the write (status 3) and is
/// left in place. Skipped when device nodes cannot be made (not root).
#[test]
fn a_failed_recovery_never_removes_a_device_named_as_its_output() {
    let d = scratch("recover-device");
    // Skipped where device nodes cannot be made (not root).
    let Some(full) = full_device(&d) else {
        eprintln!("skipped: cannot make a full device (mknod c 1 7)");
        std::fs::remove_dir_all(d).ok();
        return;
    };
    let log = d.join("run.mcap");
    let sc = scenario();
    let out = run(&[
        "run",
        sc.to_str().unwrap(),
        "--duration",
        "20",
        "--out",
        log.to_str().unwrap(),
    ]);
    assert_eq!(code(&out), Some(0));
    let out = run(&[
        "recover",
        log.to_str().unwrap(),
        "--out",
        full.to_str().unwrap(),
    ]);
    assert_eq!(
        code(&out),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    use std::os::unix::fs::FileTypeExt;
    let kept = std::fs::symlink_metadata(&full).map(|m| m.file_type().is_char_device());
    assert!(
        kept.unwrap_or(false),
        "the device named as output was removed"
    );
    std::fs::remove_dir_all(d).ok();
}
