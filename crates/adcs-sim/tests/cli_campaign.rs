//! `adcs-sim mc --resume` after a killed campaign gives the table of an uninterrupted one;
//! `adcs-sim run --mc-run SEED:I` replays run I of a campaign (its summary is the CSV row);
//! `--format parquet` is refused before anything runs, naming where Parquet comes from.

use crate::common;

use adcs_sim::mc::McRow;
use common::*;

fn rows(path: &std::path::Path) -> Vec<McRow> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(adcs_sim::mc::CSV_HEADER));
    lines.map(|l| McRow::parse(l).unwrap()).collect()
}

fn ok(out: &std::process::Output) {
    assert_eq!(
        code(out),
        Some(0),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_killed_campaign_resumed_gives_the_uninterrupted_table() {
    let d = scratch("mc-resume");
    let sc = scenario();
    let sc = sc.to_str().unwrap();
    let (full, cut) = (d.join("full.csv"), d.join("cut.csv"));
    let args = |csv: &std::path::Path| -> Vec<String> {
        [
            "mc",
            sc,
            "--runs",
            "6",
            "--duration",
            "300",
            "--seed",
            "77",
            "--csv",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([csv.display().to_string()])
        .collect()
    };
    let a = args(&full);
    ok(&run(&a.iter().map(String::as_str).collect::<Vec<_>>()));
    // Killed after its first completed runs (SIGKILL: no clean-up, whole lines only).
    let mut b = args(&cut);
    b[3] = "1000".into();
    b[5] = "3000".into();
    let child = spawn(&b.iter().map(String::as_str).collect::<Vec<_>>());
    wait_for("a completed run", || {
        std::fs::read_to_string(&cut).is_ok_and(|t| t.lines().count() >= 2)
    });
    signal(&child, "KILL");
    child.wait_with_output().unwrap();
    // That file is a 3000 s campaign's: resuming it as the 300 s one is refused, the file untouched.
    let before = std::fs::read_to_string(&cut).unwrap();
    let mut r = args(&cut);
    r.push("--resume".into());
    let out = run(&r.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        code(&out),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot resume"));
    assert_eq!(std::fs::read_to_string(&cut).unwrap(), before);
    // A cut copy of the 300 s campaign: two runs and half a line.
    let text = std::fs::read_to_string(&full).unwrap();
    let l: Vec<&str> = text.lines().collect();
    std::fs::write(
        &cut,
        format!("{}\n{}\n{}\n{}", l[0], l[3], l[1], &l[5][..30]),
    )
    .unwrap();
    let out = run(&r.iter().map(String::as_str).collect::<Vec<_>>());
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("2 runs kept"));
    assert_eq!(std::fs::read_to_string(&cut).unwrap(), text);
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn run_mc_run_replays_the_campaigns_row() {
    let d = scratch("mc-replay");
    let sc = scenario();
    let sc = sc.to_str().unwrap();
    let csv = d.join("mc.csv");
    ok(&run(&[
        "mc",
        sc,
        "--runs",
        "3",
        "--duration",
        "300",
        "--seed",
        "8",
        "--csv",
        csv.to_str().unwrap(),
    ]));
    let row = rows(&csv).remove(2);
    let out = run(&[
        "run",
        sc,
        "--mc-run",
        "8:2",
        "--duration",
        "300",
        "--no-log",
        "--json",
    ]);
    ok(&out);
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        s["initial_rate_deg_s"].as_f64(),
        Some(row.initial_rate_deg_s)
    );
    assert_eq!(s["final_rate_deg_s"].as_f64(), Some(row.final_rate_deg_s));
    assert_eq!(s["rod_energy_j"].as_f64(), Some(row.rod_energy_j));
    assert_eq!(s["final_mode"].as_str(), Some(row.final_mode.as_str()));
    let out = run(&["run", sc, "--mc-run", "8:2", "--seed", "3", "--no-log"]);
    assert_eq!(code(&out), Some(2));
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn parquet_from_the_cli_is_refused_before_anything_runs() {
    let d = scratch("mc-parquet");
    let sc = scenario();
    let csv = d.join("mc.csv");
    let out = run(&[
        "mc",
        sc.to_str().unwrap(),
        "--runs",
        "2",
        "--format",
        "parquet",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code(&out), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("Python package") && err.contains("--format"),
        "{err}"
    );
    assert!(!csv.exists());
    std::fs::remove_dir_all(d).ok();
}
