//! Exit paths under signals: SIGINT, SIGTERM and SIGHUP stop a run with a finished log and a summary
//! (status 130); they stop a Monte Carlo campaign with a CSV of every completed run; a `SIGKILL`ed
//! campaign leaves whole CSV lines; an unwritable CSV is refused before the first run.

use crate::common;

use common::*;
use std::path::Path;

/// Data lines of a Monte Carlo CSV, each split into its fields (the header checked and dropped).
fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let mut lines = text.lines();
    if let Some(h) = lines.next() {
        assert_eq!(h, adcs_sim::mc::CSV_HEADER);
    }
    lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

#[test]
fn sigint_sigterm_and_sighup_stop_a_run_with_a_finished_log() {
    let d = scratch("signals");
    let sc = scenario();
    for sig in ["INT", "TERM", "HUP"] {
        let log = d.join(format!("{sig}.mcap"));
        let child = spawn(&[
            "run",
            sc.to_str().unwrap(),
            "--duration",
            "100000",
            "--out",
            log.to_str().unwrap(),
        ]);
        // Data in the file: the run is under way (the handler is installed before the run starts).
        wait_for("the first flushed chunk", || {
            std::fs::metadata(&log).is_ok_and(|m| m.len() > 0)
        });
        signal(&child, sig);
        let out = child.wait_with_output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(code(&out), Some(130), "SIG{sig}: {text}");
        assert!(
            text.contains("interrupted before the end of the scenario"),
            "SIG{sig}: {text}"
        );
        let msgs = read_indexed(&log);
        assert!(
            !msgs.is_empty(),
            "SIG{sig}: the log is finished and readable"
        );
    }
    std::fs::remove_dir_all(d).ok();
}

/// Starts a long campaign writing `csv` and waits until at least two runs are in it.
fn campaign_under_way(csv: &Path) -> std::process::Child {
    let sc = scenario();
    let child = spawn(&[
        "mc",
        sc.to_str().unwrap(),
        "--runs",
        "1000",
        "--duration",
        "1500",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    wait_for("two completed runs in the CSV", || csv_rows(csv).len() >= 2);
    child
}

#[test]
fn a_stopped_campaign_leaves_every_completed_run_in_the_csv() {
    let d = scratch("mc-stop");
    for sig in ["INT", "TERM"] {
        let csv = d.join(format!("{sig}.csv"));
        let child = campaign_under_way(&csv);
        signal(&child, sig);
        let out = child.wait_with_output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(code(&out), Some(130), "SIG{sig}: {text}");
        let rows = csv_rows(&csv);
        let n = rows.len();
        assert!((2..1000).contains(&n), "{n}");
        assert!(text.contains(&format!("runs {n} of 1000")), "{text}");
        // Sorted by run index, each index once, each line whole.
        let idx: Vec<usize> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
        assert!(idx.windows(2).all(|w| w[0] < w[1]), "{idx:?}");
        let width = adcs_sim::mc::COLUMNS.len();
        assert!(rows.iter().all(|r| r.len() == width), "{rows:?}");
    }
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn a_killed_campaign_leaves_whole_lines_of_completed_runs() {
    let d = scratch("mc-kill");
    let csv = d.join("k.csv");
    let child = campaign_under_way(&csv);
    signal(&child, "KILL");
    let out = child.wait_with_output().unwrap();
    assert_eq!(code(&out), None);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.ends_with('\n'));
    let rows = csv_rows(&csv);
    assert!(rows.len() >= 2);
    let mut idx: Vec<usize> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    let width = adcs_sim::mc::COLUMNS.len();
    assert!(rows.iter().all(|r| r.len() == width), "{rows:?}");
    idx.sort_unstable();
    idx.dedup();
    assert_eq!(idx.len(), rows.len(), "each run once");
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn a_finished_campaign_is_sorted_by_run_and_an_unwritable_csv_is_refused_at_once() {
    let d = scratch("mc-ok");
    let sc = scenario();
    let sc = sc.to_str().unwrap();
    let csv = d.join("sub/ok.csv");
    let out = run(&[
        "mc",
        sc,
        "--runs",
        "5",
        "--duration",
        "60",
        "--seed",
        "18446744073709551614",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(
        code(&out),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = csv_rows(&csv);
    let idx: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(idx, ["0", "1", "2", "3", "4"]);
    // Seeds wrap past u64::MAX.
    let seeds: Vec<&str> = rows.iter().map(|r| r[1].as_str()).collect();
    assert_eq!(
        seeds,
        [
            "18446744073709551614",
            "18446744073709551615",
            "0",
            "1",
            "2"
        ]
    );

    let t0 = std::time::Instant::now();
    let out = run(&[
        "mc",
        sc,
        "--runs",
        "1000",
        "--duration",
        "86400",
        "--csv",
        "/proc/x/y.csv",
    ]);
    assert_eq!(code(&out), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--csv /proc/x/y.csv"));
    // Refused before the first run: a guard against a hang (the campaign asked for would take hours),
    // not a speed figure.
    assert!(t0.elapsed().as_secs_f64() < 60.0);
    assert!(out.stdout.is_empty());
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn a_campaign_whose_csv_writes_fail_exits_3_saying_what_the_csv_holds() {
    let d = scratch("mc-full");
    let sc = scenario();
    // Skipped where device nodes cannot be made (not root).
    let Some(full) = full_device(&d) else {
        eprintln!("skipped: cannot make a full device (mknod c 1 7)");
        std::fs::remove_dir_all(d).ok();
        return;
    };
    let out = run(&[
        "mc",
        sc.to_str().unwrap(),
        "--runs",
        "2",
        "--duration",
        "10",
        "--csv",
        full.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(code(&out), Some(3), "{err}");
    assert!(err.contains("cannot write"), "{err}");
    assert!(err.contains("holds no complete header"), "{err}");
    assert!(out.stdout.is_empty(), "no statistics");
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn a_csv_in_a_read_only_directory_is_left_in_completion_order_with_a_warning() {
    // Run as user nobody: root writes into a read-only directory regardless.
    let nobody = std::process::Command::new("setpriv")
        .args(["--reuid=65534", "--regid=65534", "--clear-groups", "true"])
        .status()
        .is_ok_and(|s| s.success());
    if !nobody {
        eprintln!("skipped: cannot run as user nobody (setpriv); see the unit test in mc.rs");
        return;
    }
    let d = scratch("mc-rodir");
    let csv = d.join("mc.csv");
    std::fs::write(&csv, "").unwrap();
    use std::os::unix::fs::PermissionsExt;
    // The binary and the scenario are copied beside the CSV: the checkout may sit in a directory user
    // nobody cannot enter (a private temporary directory, a home directory).
    let exe = d.join("adcs-sim");
    std::fs::copy(bin().get_program(), &exe).unwrap();
    let sc = d.join("detumble-3u.toml");
    std::fs::copy(scenario(), &sc).unwrap();
    std::fs::set_permissions(&exe, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::set_permissions(&sc, std::fs::Permissions::from_mode(0o644)).unwrap();
    std::fs::set_permissions(&csv, std::fs::Permissions::from_mode(0o666)).unwrap();
    std::fs::set_permissions(&d, std::fs::Permissions::from_mode(0o555)).unwrap();
    let out = std::process::Command::new("setpriv")
        .args(["--reuid=65534", "--regid=65534", "--clear-groups"])
        .arg(&exe)
        .args([
            "mc",
            sc.to_str().unwrap(),
            "--runs",
            "3",
            "--duration",
            "5",
            "--csv",
            csv.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    std::fs::set_permissions(&d, std::fs::Permissions::from_mode(0o755)).unwrap();
    assert_eq!(code(&out), Some(0), "{err}");
    assert!(err.contains("completion order"), "{err}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("runs 3"));
    let mut idx: Vec<String> = csv_rows(&csv).into_iter().map(|r| r[0].clone()).collect();
    idx.sort();
    assert_eq!(idx, ["0", "1", "2"]);
    std::fs::remove_dir_all(d).ok();
}
