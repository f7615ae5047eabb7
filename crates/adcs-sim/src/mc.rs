//! Monte Carlo runs over a scenario's declared dispersions, in parallel (rayon), deterministic per seed:
//! run `k` uses seed `base + k` for both its dispersion draws and its sensor noise, so a run can be
//! reproduced alone with `adcs-sim run --seed base+k` on the dispersed scenario.

use crate::run::{RunError, RunOptions, Summary, run};
use crate::scenario::Scenario;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

/// Errors of a Monte Carlo campaign.
#[derive(Debug, thiserror::Error)]
pub enum McError {
    /// A run failed.
    #[error("run {run}: {source}")]
    Run {
        /// Run index.
        run: usize,
        /// Its error.
        source: RunError,
    },
    /// The CSV could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// Path.
        path: String,
        /// Error.
        source: std::io::Error,
    },
}

/// Campaign statistics.
#[derive(Debug, Clone)]
pub struct McStats {
    /// Runs.
    pub runs: usize,
    /// Runs that reached |ω| < 1°/s.
    pub detumbled: usize,
    /// Median time to 1°/s over the detumbled runs, s.
    pub median_time_to_1deg_s: Option<f64>,
    /// 95th percentile of the same.
    pub p95_time_to_1deg_s: Option<f64>,
    /// Median final rate, deg/s.
    pub median_final_rate_deg_s: f64,
    /// Wall time, s.
    pub wall_s: f64,
}

impl std::fmt::Display for McStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let o = |x: Option<f64>| x.map_or("—".into(), |v| format!("{v:.0} s"));
        write!(
            f,
            "runs {}  below 1 deg/s {}  median time {}  p95 {}  median final rate {:.4} deg/s  wall {:.1} s",
            self.runs,
            self.detumbled,
            o(self.median_time_to_1deg_s),
            o(self.p95_time_to_1deg_s),
            self.median_final_rate_deg_s,
            self.wall_s
        )
    }
}

/// The scenario of run `k`: the nominal with its dispersions drawn from seed `seed`.
pub fn dispersed(sc: &Scenario, seed: u64) -> Scenario {
    let mut s = sc.clone();
    s.seed = seed;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_d15b_u64);
    let d = &sc.dispersions;
    for w in s.initial.omega_ib_b_deg_s.iter_mut() {
        let n: f64 = StandardNormal.sample(&mut rng);
        *w += d.initial_rate_sigma_deg_s * n;
    }
    if d.random_attitude {
        let q: [f64; 4] = core::array::from_fn(|_| StandardNormal.sample(&mut rng));
        s.initial.attitude = "quaternion".into();
        s.initial.q_ib_wxyz = q;
    }
    // The truth inertia is dispersed; the flight software keeps the nominal (its knowledge).
    let mut jt = sc.spacecraft.inertia_kgm2;
    for j in jt.iter_mut() {
        let n: f64 = StandardNormal.sample(&mut rng);
        *j *= (1.0 + d.inertia_sigma_rel * n).max(0.5);
    }
    s.spacecraft.truth_inertia_kgm2 = Some(jt);
    let _ = rng.random::<u64>();
    s
}

fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted.get(i).copied()
}

/// Runs `runs` dispersed copies of `sc` in parallel and writes one CSV line per run.
pub fn monte_carlo(
    sc: &Scenario,
    runs: usize,
    base_seed: u64,
    duration_s: Option<f64>,
    csv: &Path,
) -> Result<McStats, McError> {
    let t0 = std::time::Instant::now();
    let results: Vec<Result<Summary, McError>> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let s = dispersed(sc, base_seed + k as u64);
            run(
                &s,
                &RunOptions {
                    duration_s,
                    ..RunOptions::default()
                },
            )
            .map(|r| r.summary)
            .map_err(|source| McError::Run { run: k, source })
        })
        .collect();
    let summaries: Vec<Summary> = results.into_iter().collect::<Result<_, _>>()?;
    let io = |source| McError::Io {
        path: csv.display().to_string(),
        source,
    };
    if let Some(dir) = csv.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let mut f = std::io::BufWriter::new(std::fs::File::create(csv).map_err(io)?);
    writeln!(f, "run,seed,initial_rate_deg_s,final_rate_deg_s,time_to_1deg_s,final_mode,rod_energy_j,knowledge_error_rms_deg")
        .map_err(io)?;
    for (k, s) in summaries.iter().enumerate() {
        writeln!(
            f,
            "{k},{},{:.6},{:.6},{},{},{:.6},{}",
            base_seed + k as u64,
            s.initial_rate_deg_s,
            s.final_rate_deg_s,
            s.time_to_1deg_s
                .map_or(String::new(), |t| format!("{t:.1}")),
            s.final_mode,
            s.rod_energy_j,
            s.knowledge_error_rms_deg
                .map_or(String::new(), |e| format!("{e:.4}")),
        )
        .map_err(io)?;
    }
    f.flush().map_err(io)?;
    let mut times: Vec<f64> = summaries.iter().filter_map(|s| s.time_to_1deg_s).collect();
    times.sort_by(f64::total_cmp);
    let mut finals: Vec<f64> = summaries.iter().map(|s| s.final_rate_deg_s).collect();
    finals.sort_by(f64::total_cmp);
    Ok(McStats {
        runs,
        detumbled: times.len(),
        median_time_to_1deg_s: percentile(&times, 0.5),
        p95_time_to_1deg_s: percentile(&times, 0.95),
        median_final_rate_deg_s: percentile(&finals, 0.5).unwrap_or(f64::NAN),
        wall_s: t0.elapsed().as_secs_f64(),
    })
}
