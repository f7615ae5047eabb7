//! Closed-loop throughput (issue 7, performance): simulated seconds per wall second of the shipped
//! `detumble-3u` scenario (10 Hz f32 flight code in the loop, IGRF degree 13 truth, 0.1 s truth step) with
//! and without the MCAP log, and the host time of one flight cycle alone (sampled inside the same runs,
//! see `Summary::flight_cycle_us`).
//!
//! Run: `cargo bench -p adcs-sim --bench closed_loop [-- RUNS [DURATION_S]]` (default 5 runs of the
//! scenario's 8 h). Prints every run and the median; the machine's other load shows up as spread, so
//! compare medians of the same session.
//!
//! Where the time of a tick goes (flight cycle, truth integration, environment, sensors, harness, log),
//! measured by instruction counts, and the build settings that would speed it up: `docs/sim-speed.md`.

use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use std::path::Path;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let runs: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(5);
    let duration: Option<f64> = args.get(1).and_then(|a| a.parse().ok());
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/detumble-3u.toml");
    let sc = Scenario::load(&Source::from_path(&path).expect("scenario")).expect("scenario");
    let out = std::env::temp_dir().join(format!("adcs-bench-{}.mcap", std::process::id()));
    for (label, log) in [("no log", false), ("MCAP log", true)] {
        let (mut speeds, mut cpu, mut fsw) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..runs {
            let r = run(
                &sc,
                &RunOptions {
                    out: log.then(|| out.clone()),
                    duration_s: duration,
                    ..RunOptions::default()
                },
            )
            .expect("run");
            let s = &r.summary;
            println!(
                "detumble-3u {label:8} run {k}: {:8.0} sim-s/wall-s, {:8.0} sim-s/CPU-s ({:.3} s wall, {:.3} s CPU, {:.0} s simulated), flight cycle {:.3} µs/tick",
                s.speed,
                s.speed_cpu.unwrap_or(f64::NAN),
                s.wall_s,
                s.cpu_s.unwrap_or(f64::NAN),
                s.simulated_s,
                s.flight_cycle_us
            );
            speeds.push(s.speed);
            cpu.push(s.speed_cpu.unwrap_or(f64::NAN));
            fsw.push(s.flight_cycle_us);
        }
        let f = median(fsw);
        println!(
            "detumble-3u {label:8} median: {:8.0} sim-s/wall-s, {:8.0} sim-s/CPU-s; flight cycle {f:.3} µs per 0.1 s tick (alone it would allow {:.0} sim-s/s)",
            median(speeds),
            median(cpu),
            0.1 / (f * 1e-6)
        );
    }
    std::fs::remove_file(out).ok();
}
