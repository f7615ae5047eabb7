//! Monte Carlo of seed A's identification study (DIGEST A.13, SamSat-QB50; Part E claim 11): runs
//! `scenarios/passive-aero-3u-stabiliser.toml` (or the scenario given) with `N` noise seeds, identifies
//! `b = [W, U, P, K]` and the static margin from each log with the magnetometer alone and with the
//! angular-rate sensor alone, and writes one CSV row per run and sensor.
//!
//! `cargo run --release -p adcs-validation --example seed_a_identification_mc -- SCENARIO N OUT.csv [FIRST]`
//! (seeds `seed + FIRST ..`)
//! (`scripts/seed_a_identification.sh` runs it and writes `docs/seed_a_identification_mc.csv`).

use adcs_sim::analysis::identification::Observables;
use adcs_sim::analysis::identification_study::{config_for, identify_scored, truth_for};
use adcs_sim::log::read_telemetry;
use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use std::io::Write;
use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let scen = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "scenarios/passive-aero-3u-stabiliser.toml".into());
    let n: u64 = args.get(2).map_or(Ok(10), |s| s.parse())?;
    let out = PathBuf::from(
        args.get(3)
            .cloned()
            .unwrap_or_else(|| "docs/seed_a_identification_mc.csv".into()),
    );
    let first: u64 = args.get(4).map_or(Ok(0), |s| s.parse())?;
    let sc = Scenario::load(&Source::from_path(Path::new(&scen))?)?;
    let dir = std::env::temp_dir().join(format!("adcs-ident-mc-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let mut csv = std::fs::File::create(&out)?;
    writeln!(
        csv,
        "seed,observables,err_w,err_u,err_p,err_k,static_margin_m,static_margin_truth_m,\
         static_margin_err,static_margin_rel_sigma,rms_weighted_residual,de_cost,de_evaluations,lm_iterations,wall_s"
    )?;
    for k in first..first + n {
        let seed = sc.seed + k;
        let log = dir.join(format!("run-{seed}.mcap"));
        run(
            &sc,
            &RunOptions {
                out: Some(log.clone()),
                seed: Some(seed),
                ..RunOptions::default()
            },
        )?;
        let tel = read_telemetry(&log)?;
        let truth = truth_for(&sc, &tel)?;
        let sensors = std::env::var("ADCS_IDENT_SENSORS").unwrap_or_else(|_| "mag,gyro".into());
        let all = [
            ("mag", Observables::Magnetometer),
            ("gyro", Observables::Gyro),
            ("both", Observables::Both),
        ];
        for (name, obs) in all
            .into_iter()
            .filter(|(n, _)| sensors.split(',').any(|s| s == *n))
        {
            let mut cfg = config_for(&sc, obs)?;
            cfg.seed = seed;
            // Search settings for a study of the method (defaults: `config_for`).
            let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
            if let Some(w) = env("ADCS_IDENT_DE_WINDOW_S") {
                cfg.de_window_s = w;
            }
            if let Some(g) = env("ADCS_IDENT_DE_GENERATIONS") {
                cfg.de_generations = g as usize;
            }
            if let Some(p) = env("ADCS_IDENT_DE_POPULATION") {
                cfg.de_population = p as usize;
            }
            let s = identify_scored(&tel, &cfg, &truth)?;
            let g = s.group_errors;
            let line = format!(
                "{seed},{name},{:.4e},{:.4e},{:.4e},{:.4e},{:.6},{:.6},{:.4e},{:.4e},{:.4},{:.4e},{},{},{:.2}",
                g[0],
                g[1],
                g[2],
                g[3],
                s.result.static_margin_m,
                s.static_margin_truth_m,
                s.static_margin_error,
                s.static_margin_rel_sigma,
                s.result.rms_weighted_residual,
                s.result.de_cost,
                s.result.de_evaluations,
                s.result.lm_iterations,
                s.wall_s
            );
            println!("{line}");
            writeln!(csv, "{line}")?;
        }
        std::fs::remove_file(&log).ok();
    }
    std::fs::remove_dir_all(&dir).ok();
    Ok(())
}
