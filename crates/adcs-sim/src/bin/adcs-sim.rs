//! `adcs-sim`: run, check or Monte-Carlo a scenario.
//!
//! ```text
//! adcs-sim run SCENARIO [--out FILE.mcap] [--duration S] [--seed N] [--json]
//! adcs-sim mc SCENARIO --runs N [--csv FILE] [--duration S] [--seed N]
//! adcs-sim check SCENARIO [--strict]
//! ```
//!
//! Exit codes: 0 success; 2 invalid scenario or arguments; 3 run failed (the log written so far is
//! finished and readable); 130 interrupted by Ctrl-C (log finished, summary of what ran printed).

use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source, Strictness};
use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Parser)]
#[command(
    name = "adcs-sim",
    version,
    about = "Closed-loop ADCS simulation with the adcs-core flight code in the loop"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Simulate a scenario end to end and print its summary.
    Run {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// MCAP log to write (default: out/<name>.mcap).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Do not write a log.
        #[arg(long)]
        no_log: bool,
        /// Override the duration, s.
        #[arg(long)]
        duration: Option<f64>,
        /// Override the seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Monte Carlo over the scenario's dispersions (parallel), a CSV line per run.
    Mc {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Number of runs.
        #[arg(long)]
        runs: usize,
        /// CSV output (default: out/<name>-mc.csv).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Override the duration, s.
        #[arg(long)]
        duration: Option<f64>,
        /// Base seed (run k uses seed + k).
        #[arg(long)]
        seed: Option<u64>,
    },
    /// Validate a scenario file only.
    Check {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Refuse what is only warned about (an epoch outside the field model's validity).
        #[arg(long)]
        strict: bool,
    },
}

fn load(path: &std::path::Path, strictness: Strictness) -> Result<Scenario, ExitCode> {
    let src = Source::from_path(path).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })?;
    let (sc, warnings) = Scenario::load_with(&src, strictness).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(sc)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Check { scenario, strict } => match load(
            &scenario,
            if strict {
                Strictness::Strict
            } else {
                Strictness::Lenient
            },
        ) {
            Ok(sc) => {
                println!("{}: ok ({}: {})", scenario.display(), sc.name, sc.purpose);
                ExitCode::SUCCESS
            }
            Err(code) => code,
        },
        Cmd::Run {
            scenario,
            out,
            no_log,
            duration,
            seed,
            json,
        } => {
            let sc = match load(&scenario, Strictness::Lenient) {
                Ok(sc) => sc,
                Err(code) => return code,
            };
            let stop = Arc::new(AtomicBool::new(false));
            let s2 = stop.clone();
            let _ = ctrlc::set_handler(move || s2.store(true, Ordering::Relaxed));
            let out = if no_log {
                None
            } else {
                Some(out.unwrap_or_else(|| PathBuf::from(format!("out/{}.mcap", sc.name))))
            };
            let opts = RunOptions {
                out: out.clone(),
                duration_s: duration,
                seed,
                progress: std::io::stderr().is_terminal(),
                stop: Some(stop.clone()),
                keep_series: false,
            };
            match run(&sc, &opts) {
                Ok(r) => {
                    if json {
                        println!(
                            "{}",
                            serde_json::to_string_pretty(&r.summary).unwrap_or_default()
                        );
                    } else {
                        println!("{}", r.summary);
                        if let Some(p) = &r.mcap {
                            println!(
                                "log                 {} (open it in Foxglove: File > Open local file)",
                                p.display()
                            );
                        }
                    }
                    if stop.load(Ordering::Relaxed) {
                        ExitCode::from(130)
                    } else {
                        ExitCode::SUCCESS
                    }
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    if let Some(p) = out.filter(|p| p.exists()) {
                        eprintln!(
                            "the log of what ran is finished and readable: {}",
                            p.display()
                        );
                    }
                    ExitCode::from(3)
                }
            }
        }
        Cmd::Mc {
            scenario,
            runs,
            csv,
            duration,
            seed,
        } => {
            let sc = match load(&scenario, Strictness::Lenient) {
                Ok(sc) => sc,
                Err(code) => return code,
            };
            let csv = csv.unwrap_or_else(|| PathBuf::from(format!("out/{}-mc.csv", sc.name)));
            match adcs_sim::mc::monte_carlo(&sc, runs, seed.unwrap_or(sc.seed), duration, &csv) {
                Ok(stats) => {
                    println!("{stats}");
                    println!("csv                 {}", csv.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(3)
                }
            }
        }
    }
}
