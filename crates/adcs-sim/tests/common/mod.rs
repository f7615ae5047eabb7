//! Helpers of the command-line tests: the built binary, scratch directories, the shipped scenario and
//! a log read through its summary (the seeking reader).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The `adcs-sim` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_adcs-sim"))
}

/// Runs the binary with `args` and collects its output.
pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("adcs-sim starts")
}

/// Starts the binary with `args`, stdout and stderr piped.
pub fn spawn(args: &[&str]) -> Child {
    bin()
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("adcs-sim starts")
}

/// The shipped detumble scenario (10 Hz flight software, 1 Hz log).
pub fn scenario() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/detumble-3u.toml")
}

/// A fresh scratch directory for test `tag`.
pub fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Sends `signal` (a `kill` name such as `TERM`) to the child.
pub fn signal(child: &Child, signal: &str) {
    let ok = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill runs")
        .success();
    assert!(ok, "kill -{signal} failed");
}

/// Waits (up to two minutes) until `cond` holds, polling.
pub fn wait_for(what: &str, mut cond: impl FnMut() -> bool) {
    let t0 = Instant::now();
    while !cond() {
        assert!(t0.elapsed() < Duration::from_secs(120), "timed out: {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Exit code of a finished child (`None` if a signal killed it).
pub fn code(out: &Output) -> Option<i32> {
    out.status.code()
}

/// Messages of a complete log read through its summary's chunk indexes (what a seeking reader does),
/// as (topic, log time ns, payload) in log-time order; panics if the file has no valid summary.
pub fn read_indexed(path: &Path) -> Vec<(String, u64, Vec<u8>)> {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("the log has a summary section");
    let mut out = Vec::new();
    for c in &summary.chunk_indexes {
        for m in summary.stream_chunk(&bytes, c).unwrap() {
            let m = m.unwrap();
            out.push((m.channel.topic.clone(), m.log_time, m.data.into_owned()));
        }
    }
    out.sort_by_key(|m| m.1);
    out
}

/// Whether the file is a complete MCAP (its summary parses).
pub fn is_complete(path: &Path) -> bool {
    std::fs::read(path).is_ok_and(|b| matches!(mcap::Summary::read(&b), Ok(Some(_))))
}

/// A full device of the test's own in `dir` (`mknod c 1 7`: every write fails with ENOSPC, as on a full
/// disk; `/dev/full` may be missing in a container), or `None` where device nodes cannot be made
/// (not root).
pub fn full_device(dir: &Path) -> Option<PathBuf> {
    let full = dir.join("full");
    Command::new("mknod")
        .args([full.to_str()?, "c", "1", "7"])
        .status()
        .is_ok_and(|s| s.success())
        .then_some(full)
}
