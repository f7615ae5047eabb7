//! `adcs-sim`: run, check or Monte-Carlo a scenario, or recover a cut log.
//!
//! ```text
//! adcs-sim run SCENARIO [--out FILE.mcap | --no-log] [--duration S] [--seed N | --mc-run SEED:I] [--json]
//! adcs-sim mc SCENARIO --runs N [--csv FILE] [--format csv] [--resume] [--duration S] [--seed N]
//! adcs-sim check SCENARIO [--strict]
//! adcs-sim recover FILE.mcap [--out FILE.mcap]
//! ```
//!
//! Exit status (docs/reliability.md states what each path promises):
//! - 0: done.
//! - 2: invalid scenario, argument or output path; nothing was run and no file was written.
//! - 3: the run, campaign or recovery failed; stderr says what the log or CSV then holds.
//! - 130: stopped by SIGINT, SIGTERM or SIGHUP; the log is finished, the summary covers what ran, the
//!   Monte Carlo CSV holds every completed run.
//! - 141: standard output was closed (`adcs-sim … | head`); nothing more is printed.

mod args;
mod paths;

use adcs_sim::log::{FileState, file_state};
use adcs_sim::run::{RunError, RunOptions, run};
use adcs_sim::scenario::{Scenario, Source, Strictness};
use clap::{Parser, Subcommand};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Invalid input: nothing was run.
const EXIT_INVALID: u8 = 2;
/// The work failed part way.
const EXIT_FAILED: u8 = 3;
/// Stopped by a signal.
const EXIT_STOPPED: u8 = 130;
/// Standard output closed (128 + SIGPIPE, what a process killed by the signal reports).
const EXIT_STDOUT_CLOSED: u8 = 141;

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
        #[arg(long, conflicts_with = "no_log")]
        out: Option<PathBuf>,
        /// Do not write a log.
        #[arg(long)]
        no_log: bool,
        /// Override the duration, s: (0, 1e8], at least one flight-software cycle.
        #[arg(long, value_parser = args::duration_s, allow_hyphen_values = true)]
        duration: Option<f64>,
        /// Override the seed.
        #[arg(long, value_parser = args::seed, allow_hyphen_values = true, conflicts_with = "mc_run")]
        seed: Option<u64>,
        /// Replay run I of the campaign `mc --seed SEED` (its draws and noise; give the campaign's
        /// `--duration` too, which applies before the draws).
        #[arg(long, value_name = "SEED:I", value_parser = args::mc_run)]
        mc_run: Option<(u64, usize)>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
        /// Where the flight software runs: host, qemu (the firmware under QEMU, processor in the
        /// loop) or serial:PATH (the firmware on a board or pty); default: the scenario's fsw.target.
        #[arg(long, value_name = "host|qemu|serial:PATH")]
        fsw: Option<adcs_sim::pil::FswChoice>,
    },
    /// Monte Carlo over the scenario's dispersions (parallel), a CSV line per run.
    Mc {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Number of runs, 1 to 100000.
        #[arg(long, value_parser = args::runs, allow_hyphen_values = true)]
        runs: usize,
        /// Table output, one line per run (default: out/<name>-mc.csv).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Table format: `csv` (Parquet is written by the Python package, see docs/monte-carlo.md).
        #[arg(long, default_value = "csv", value_parser = args::format)]
        format: String,
        /// Keep the runs already in the CSV (an interrupted campaign) and run only the missing ones.
        #[arg(long)]
        resume: bool,
        /// Override the duration, s: (0, 1e8], at least one flight-software cycle.
        #[arg(long, value_parser = args::duration_s, allow_hyphen_values = true)]
        duration: Option<f64>,
        /// Base seed (run k uses seed + k, wrapping).
        #[arg(long, value_parser = args::seed, allow_hyphen_values = true)]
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
    /// Rebuild a complete log from a cut one (a killed run, a full disk): every complete chunk.
    Recover {
        /// The cut MCAP log.
        input: PathBuf,
        /// The rebuilt log (default: the input's name with `.recovered.mcap`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Prints to stderr; a closed stderr is ignored (there is nobody to tell).
fn warn(text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// An invalid-input exit with its message.
fn invalid(text: &str) -> ExitCode {
    warn(&format!("error: {text}"));
    ExitCode::from(EXIT_INVALID)
}

/// Prints a line to stdout. A closed stdout (`| head`) ends the program quietly with
/// [`EXIT_STDOUT_CLOSED`]; another write failure with a message and [`EXIT_FAILED`].
fn say(text: &str) -> Result<(), ExitCode> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            Err(ExitCode::from(EXIT_STDOUT_CLOSED))
        }
        Err(e) => {
            warn(&format!("error: cannot write to standard output: {e}"));
            Err(ExitCode::from(EXIT_FAILED))
        }
    }
}

/// Loads and validates a scenario for a run of `duration_s` (the `--duration` override) when given, else
/// of the file's `duration_s`; warnings (e.g. a run starting or ending outside the field model's table)
/// go to stderr, and are errors under [`Strictness::Strict`].
fn load_with(
    path: &Path,
    strictness: Strictness,
    duration_s: Option<f64>,
) -> Result<Scenario, ExitCode> {
    let src = Source::from_path(path).map_err(|e| invalid(&e.to_string()))?;
    let (sc, warnings) = Scenario::load_for_duration(&src, strictness, duration_s)
        .map_err(|e| invalid(&e.to_string()))?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(sc)
}

/// The stop flag, set by SIGINT, SIGTERM or SIGHUP.
fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let s2 = stop.clone();
    if let Err(e) = ctrlc::set_handler(move || s2.store(true, Ordering::Relaxed)) {
        warn(&format!(
            "warning: signals not handled ({e}); a signal will end the run without finishing its output"
        ));
    }
    stop
}

/// Refuses a duration shorter than one flight-software cycle (the run would be empty).
fn check_duration(duration_s: Option<f64>, sc: &Scenario) -> Result<(), ExitCode> {
    match duration_s {
        Some(d) if d * sc.fsw.rate_hz < 1.0 => Err(invalid(&format!(
            "invalid value '{d}' for '--duration': shorter than one flight-software cycle ({} s at \
             fsw.rate_hz = {})",
            1.0 / sc.fsw.rate_hz,
            sc.fsw.rate_hz
        ))),
        _ => Ok(()),
    }
}

/// Refuses `--fsw qemu|serial:PATH` with a scenario the firmware cannot fly, with the message the same
/// scenario gets from `check` with `fsw.target = "qemu"` in the file, or with an invalid
/// `ADCS_PIL_TIMEOUT_S` (exit 2, nothing run).
fn check_firmware_choice(
    path: &Path,
    sc: &Scenario,
    choice: Option<&adcs_sim::pil::FswChoice>,
) -> Result<(), ExitCode> {
    let flag = match choice {
        // The file's own `fsw.target = "qemu"` passed `check`; only the environment is left.
        None if sc.fsw.target == adcs_sim::scenario::FswTarget::Qemu => {
            return adcs_sim::pil::link::timeout_from_env()
                .map(|_| ())
                .map_err(|m| invalid(&m));
        }
        None | Some(adcs_sim::pil::FswChoice::Host) => return Ok(()),
        Some(adcs_sim::pil::FswChoice::Qemu) => "--fsw qemu".to_owned(),
        Some(adcs_sim::pil::FswChoice::Serial(p)) => {
            // A port that is not there is a wrong argument, found before anything runs.
            use std::os::unix::fs::FileTypeExt;
            match std::fs::metadata(p) {
                Err(e) => {
                    return Err(invalid(&format!(
                        "--fsw serial:{}: {e}; give the serial device of the board (or a pty)",
                        p.display()
                    )));
                }
                Ok(m) if !m.file_type().is_char_device() => {
                    return Err(invalid(&format!(
                        "--fsw serial:{}: not a character device; give the serial device of the \
                         board (or a pty)",
                        p.display()
                    )));
                }
                Ok(_) => {}
            }
            format!("--fsw serial:{}", p.display())
        }
    };
    adcs_sim::pil::link::timeout_from_env().map_err(|m| invalid(&m))?;
    let mut on_target = sc.clone();
    on_target.fsw.target = adcs_sim::scenario::FswTarget::Qemu;
    let src = Source::from_path(path).map_err(|e| invalid(&e.to_string()))?;
    on_target.validate_fields(&src).map_err(|e| {
        invalid(&format!(
            "{flag} (the firmware, as fsw.target = \"qemu\"): {e}"
        ))
    })
}

/// Size and modification time of a file, to tell whether a run touched it.
fn stamp(p: &Path) -> Option<(u64, Option<std::time::SystemTime>)> {
    std::fs::metadata(p)
        .ok()
        .map(|m| (m.len(), m.modified().ok()))
}

/// Tells on stderr what the log at `p` holds after a failed run; `write_failed` when the error was the
/// log's own.
fn report_log(p: &Path, before: Option<(u64, Option<std::time::SystemTime>)>, write_failed: bool) {
    let shown = p.display();
    let recover_hint = || {
        warn(&format!(
            "the log {shown} is incomplete (no summary section); `adcs-sim recover {shown}` \
             rebuilds its complete chunks"
        ));
    };
    match file_state(p) {
        FileState::NotAFile => warn(&format!("the log went to {shown}, not a regular file")),
        FileState::Missing => warn("no log was written"),
        _ if !write_failed && before.is_some() && stamp(p) == before => warn(&format!(
            "no log was written (the run failed before opening it); {shown} is as it was"
        )),
        FileState::Complete { messages } if !write_failed => warn(&format!(
            "the log of what ran is finished and readable: {shown} ({messages} messages)"
        )),
        _ => recover_hint(),
    }
}

// One parameter per `run` option of the command line.
#[allow(clippy::too_many_arguments)]
fn cmd_run(
    scenario: &Path,
    out: Option<PathBuf>,
    no_log: bool,
    duration: Option<f64>,
    seed: Option<u64>,
    mc_run: Option<(u64, usize)>,
    json: bool,
    fsw: Option<adcs_sim::pil::FswChoice>,
) -> Result<ExitCode, ExitCode> {
    let mut sc = load_with(scenario, Strictness::Lenient, duration)?;
    check_duration(duration, &sc)?;
    check_firmware_choice(scenario, &sc, fsw.as_ref())?;
    if let Some((base, k)) = mc_run {
        // The campaign's scenario of run k: duration override and draws applied here.
        sc = adcs_sim::mc::replay(&sc, duration, base, k);
    }
    let out = if no_log {
        None
    } else {
        Some(out.unwrap_or_else(|| PathBuf::from(format!("out/{}.mcap", sc.name))))
    };
    if let Some(p) = &out {
        paths::check_output("--out", p, &[scenario]).map_err(|e| invalid(&e))?;
    }
    let before = out.as_deref().and_then(stamp);
    let stop = stop_flag();
    let opts = RunOptions {
        out: out.clone(),
        duration_s: duration,
        seed,
        progress: std::io::stderr().is_terminal(),
        stop: Some(stop.clone()),
        keep_series: false,
    };
    let result = match &fsw {
        None => run(&sc, &opts),
        // `--fsw host` overrides `fsw.target`: the scenario's own flight software (`fsw.kind`) on the host.
        Some(adcs_sim::pil::FswChoice::Host) => {
            let mut host = sc.clone();
            host.fsw.target = adcs_sim::scenario::FswTarget::Host;
            run(&host, &opts)
        }
        Some(choice) => adcs_sim::pil::run_on(&sc, &opts, choice),
    };
    match result {
        Ok(r) => {
            if json {
                say(&serde_json::to_string_pretty(&r.summary).unwrap_or_default())?;
            } else {
                say(&r.summary.to_string())?;
                if let Some(p) = &r.mcap {
                    say(&format!(
                        "log                 {} (open it in Foxglove: File > Open local file)",
                        p.display()
                    ))?;
                }
            }
            if stop.load(Ordering::Relaxed) && r.summary.stopped_early {
                warn("stopped by a signal: the summary covers what ran; the log is finished");
                Ok(ExitCode::from(EXIT_STOPPED))
            } else {
                Ok(ExitCode::SUCCESS)
            }
        }
        Err(e) => {
            warn(&format!("error: {e}"));
            // What the file holds is read back from it, not assumed from the kind of error.
            if let Some(p) = &out {
                report_log(p, before, matches!(e, RunError::Log(_)));
            }
            Ok(ExitCode::from(EXIT_FAILED))
        }
    }
}

fn cmd_mc(
    scenario: &Path,
    runs: usize,
    csv: Option<PathBuf>,
    resume: bool,
    duration: Option<f64>,
    seed: Option<u64>,
) -> Result<ExitCode, ExitCode> {
    let sc = load_with(scenario, Strictness::Lenient, duration)?;
    check_duration(duration, &sc)?;
    let csv = csv.unwrap_or_else(|| PathBuf::from(format!("out/{}-mc.csv", sc.name)));
    paths::check_output("--csv", &csv, &[scenario]).map_err(|e| invalid(&e))?;
    let stop = stop_flag();
    let base = seed.unwrap_or(sc.seed);
    let o = adcs_sim::mc::McOptions {
        runs,
        base_seed: base,
        duration_s: duration,
        csv: &csv,
        resume,
        stop: Some(&stop),
    };
    match adcs_sim::mc::campaign(&sc, &o) {
        Ok(stats) => {
            if stats.resumed > 0 {
                say(&format!(
                    "resumed             {} runs kept from {}, {} run now",
                    stats.resumed,
                    csv.display(),
                    stats.runs - stats.resumed
                ))?;
            }
            if let Some(why) = &stats.csv_unsorted {
                warn(&format!("warning: {why}"));
            }
            say(&stats.to_string())?;
            say(&format!("csv                 {}", csv.display()))?;
            if stats.interrupted {
                warn(&format!(
                    "stopped by a signal: {} of {} runs completed, all of them in {}",
                    stats.runs,
                    stats.requested,
                    csv.display()
                ));
                Ok(ExitCode::from(EXIT_STOPPED))
            } else {
                Ok(ExitCode::SUCCESS)
            }
        }
        Err(e) => {
            warn(&format!("error: {e}"));
            if matches!(e, adcs_sim::mc::McError::Run { .. }) {
                let lines = std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count());
                warn(&format!(
                    "{} holds the {} runs completed before the failure",
                    csv.display(),
                    lines.saturating_sub(1)
                ));
            }
            if let adcs_sim::mc::McError::Io { runs_written, .. } = e {
                warn(&match runs_written {
                    None => format!(
                        "{} holds no complete header: no run was written",
                        csv.display()
                    ),
                    Some(n) => format!(
                        "{} holds the header and the {n} runs written before the failure, \
                         in completion order, possibly followed by part of a line",
                        csv.display()
                    ),
                });
            }
            if matches!(e, adcs_sim::mc::McError::Resume { .. }) {
                return Err(ExitCode::from(EXIT_INVALID));
            }
            Ok(ExitCode::from(EXIT_FAILED))
        }
    }
}

fn cmd_recover(input: &Path, out: Option<PathBuf>) -> Result<ExitCode, ExitCode> {
    if !input.is_file() {
        return Err(invalid(&format!(
            "{}: no such file (give the cut .mcap log)",
            input.display()
        )));
    }
    let out = out.unwrap_or_else(|| {
        let stem = input.file_stem().unwrap_or_default().to_string_lossy();
        input.with_file_name(format!("{stem}.recovered.mcap"))
    });
    paths::check_output("--out", &out, &[input]).map_err(|e| invalid(&e))?;
    match adcs_sim::log::recover(input, &out) {
        Ok(r) => {
            say(&r.to_string())?;
            say(&format!("wrote {}", out.display()))?;
            Ok(ExitCode::SUCCESS)
        }
        Err(e @ adcs_sim::log::RecoverError::Write { .. }) => {
            warn(&format!("error: {e}"));
            remove_partial_output(&out);
            Ok(ExitCode::from(EXIT_FAILED))
        }
        Err(e) => {
            remove_partial_output(&out);
            Err(invalid(&e.to_string()))
        }
    }
}

/// Removes a partial output after a failed write, only if it is a regular file: a device, pipe or
/// socket named as the output (`/dev/full`, `/dev/null`) is never removed, whoever runs the command.
fn remove_partial_output(out: &Path) {
    if std::fs::symlink_metadata(out).is_ok_and(|m| m.file_type().is_file()) {
        let _ = std::fs::remove_file(out);
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let res = match cli.cmd {
        Cmd::Check { scenario, strict } => load_with(
            &scenario,
            if strict {
                Strictness::Strict
            } else {
                Strictness::Lenient
            },
            None,
        )
        .and_then(|sc| {
            say(&format!(
                "{}: ok ({}: {})",
                scenario.display(),
                sc.name,
                sc.purpose
            ))
            .map(|()| ExitCode::SUCCESS)
        }),
        Cmd::Run {
            scenario,
            out,
            no_log,
            duration,
            seed,
            mc_run,
            json,
            fsw,
        } => cmd_run(&scenario, out, no_log, duration, seed, mc_run, json, fsw),
        Cmd::Mc {
            scenario,
            runs,
            csv,
            format: _,
            resume,
            duration,
            seed,
        } => cmd_mc(&scenario, runs, csv, resume, duration, seed),
        Cmd::Recover { input, out } => cmd_recover(&input, out),
    };
    res.unwrap_or_else(|code| code)
}
