//! Monte Carlo runs over a scenario's declared dispersions, in parallel (rayon), deterministic per seed:
//! run `k` uses seed `base + k` for both its dispersion draws and its sensor noise, so a run can be
//! reproduced alone with `adcs-sim run --seed base+k` on the dispersed scenario.

use crate::run::{RunError, RunOptions, Summary, run};
use crate::scenario::{BodyAxis, InitialAttitude, Scenario, SensorFailure};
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
        s.initial.attitude = InitialAttitude::Quaternion;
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
    // Drawn last and only when asked for, so that the draws above stay those of a scenario without it.
    if d.rod_failure_probability > 0.0 {
        let mut failed = Vec::new();
        for axis in [BodyAxis::X, BodyAxis::Y, BodyAxis::Z] {
            if rng.random::<f64>() < d.rod_failure_probability {
                failed.push(axis);
            }
        }
        s.actuators.rod_failure_time_s = rng.random::<f64>() * sc.duration_s;
        s.actuators.rod_failure_reported = false;
        s.actuators.failed_rods = failed;
    }
    // After the rods, for the same reason.
    if d.sensor_failure_probability > 0.0 {
        let se = &mut s.sensors;
        for (mode, time) in [
            (&mut se.mag_failure, &mut se.mag_failure_time_s),
            (&mut se.gyro_failure, &mut se.gyro_failure_time_s),
        ] {
            if rng.random::<f64>() < d.sensor_failure_probability {
                *mode = if rng.random::<bool>() {
                    SensorFailure::Dead
                } else {
                    SensorFailure::Frozen
                };
                *time = rng.random::<f64>() * sc.duration_s;
            }
        }
    }
    s
}

/// What a run had drawn: the failed rods (e.g. `"xz"`) and their failure time, the magnetometer's and
/// the gyro's failure (`"dead@1234.5"`, or empty).
struct Drawn {
    rods: String,
    rod_time_s: f64,
    mag: String,
    gyro: String,
}

impl Drawn {
    fn of(s: &Scenario) -> Self {
        let sensor = |mode: SensorFailure, t: f64| {
            if mode == SensorFailure::None {
                String::new()
            } else {
                format!("{mode}@{t:.1}")
            }
        };
        let se = &s.sensors;
        Self {
            rods: s.actuators.failed_rods.iter().map(|a| a.as_str()).collect(),
            rod_time_s: s.actuators.rod_failure_time_s,
            mag: sensor(se.mag_failure, se.mag_failure_time_s),
            gyro: sensor(se.gyro_failure, se.gyro_failure_time_s),
        }
    }
}

/// One run's summary with what it had drawn.
type RunRow = (Summary, Drawn);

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
    // The duration override applies before the draws (a dispersed failure time falls inside the run).
    let mut nominal = sc.clone();
    if let Some(d) = duration_s {
        nominal.duration_s = d;
    }
    let sc = &nominal;
    let results: Vec<Result<RunRow, McError>> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let s = dispersed(sc, base_seed + k as u64);
            let failure = Drawn::of(&s);
            run(&s, &RunOptions::default())
                .map(|r| (r.summary, failure))
                .map_err(|source| McError::Run { run: k, source })
        })
        .collect();
    let rows: Vec<RunRow> = results.into_iter().collect::<Result<_, _>>()?;
    let io = |source| McError::Io {
        path: csv.display().to_string(),
        source,
    };
    if let Some(dir) = csv.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let mut f = std::io::BufWriter::new(std::fs::File::create(csv).map_err(io)?);
    writeln!(f, "run,seed,initial_rate_deg_s,final_rate_deg_s,time_to_1deg_s,final_mode,rod_energy_j,knowledge_error_rms_deg,failed_rods,rod_failure_time_s,mag_failure,mag_declared_s,gyro_failure,gyro_declared_s")
        .map_err(io)?;
    let declared =
        |d: &Option<(f64, String)>| d.as_ref().map_or(String::new(), |(t, _)| format!("{t:.1}"));
    for (k, (s, drawn)) in rows.iter().enumerate() {
        let failed = &drawn.rods;
        writeln!(
            f,
            "{k},{},{:.6},{:.6},{},{},{:.6},{},{failed},{},{},{},{},{}",
            base_seed + k as u64,
            s.initial_rate_deg_s,
            s.final_rate_deg_s,
            s.time_to_1deg_s
                .map_or(String::new(), |t| format!("{t:.1}")),
            s.final_mode,
            s.rod_energy_j,
            s.knowledge_error_rms_deg
                .map_or(String::new(), |e| format!("{e:.4}")),
            if failed.is_empty() {
                String::new()
            } else {
                format!("{:.1}", drawn.rod_time_s)
            },
            drawn.mag,
            declared(&s.mag_declared_failed),
            drawn.gyro,
            declared(&s.gyro_declared_failed),
        )
        .map_err(io)?;
    }
    let summaries: Vec<&Summary> = rows.iter().map(|(s, _)| s).collect();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Source;

    fn detumble_3u() -> Scenario {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios/detumble-3u.toml");
        Scenario::load(&Source::from_path(&path).unwrap()).unwrap()
    }

    #[test]
    fn rod_failures_are_drawn_last_at_the_declared_rate_inside_the_run() {
        let nominal = detumble_3u();
        let mut with = nominal.clone();
        with.dispersions.rod_failure_probability = 0.25;
        let (mut failed, n) = (0usize, 2000u64);
        for seed in 0..n {
            let a = dispersed(&nominal, seed);
            let b = dispersed(&with, seed);
            // The other dispersions are the same draws with or without rod failures.
            assert_eq!(a.initial.omega_ib_b_deg_s, b.initial.omega_ib_b_deg_s);
            assert_eq!(a.initial.q_ib_wxyz, b.initial.q_ib_wxyz);
            assert_eq!(
                a.spacecraft.truth_inertia_kgm2,
                b.spacecraft.truth_inertia_kgm2
            );
            assert!(a.actuators.failed_rods.is_empty());
            assert!(!b.actuators.rod_failure_reported);
            let t = b.actuators.rod_failure_time_s;
            assert!((0.0..nominal.duration_s).contains(&t), "{t}");
            failed += b.actuators.failed_rods.len();
        }
        // 6000 Bernoulli(0.25) draws: mean 1500, σ = √(6000·0.25·0.75) = 33.5; bound 4σ.
        assert!((failed as f64 - 1500.0).abs() < 134.0, "{failed}");
    }

    #[test]
    fn sensor_failures_are_drawn_after_the_rods_at_the_declared_rate() {
        let mut rods = detumble_3u();
        rods.dispersions.rod_failure_probability = 0.25;
        let mut both = rods.clone();
        both.dispersions.sensor_failure_probability = 0.3;
        let (mut n_fail, mut n_dead, n) = (0usize, 0usize, 2000u64);
        for seed in 0..n {
            let a = dispersed(&rods, seed);
            let b = dispersed(&both, seed);
            // Everything drawn before is unchanged, the rod failures included.
            assert_eq!(a.initial.omega_ib_b_deg_s, b.initial.omega_ib_b_deg_s);
            assert_eq!(a.actuators.failed_rods, b.actuators.failed_rods);
            assert_eq!(
                a.actuators.rod_failure_time_s,
                b.actuators.rod_failure_time_s
            );
            assert_eq!(a.sensors.mag_failure, SensorFailure::None);
            for (mode, t) in [
                (b.sensors.mag_failure, b.sensors.mag_failure_time_s),
                (b.sensors.gyro_failure, b.sensors.gyro_failure_time_s),
            ] {
                if mode != SensorFailure::None {
                    n_fail += 1;
                    n_dead += usize::from(mode == SensorFailure::Dead);
                    assert!((0.0..rods.duration_s).contains(&t), "{t}");
                }
            }
        }
        // 4000 Bernoulli(0.3) draws: mean 1200, σ = √(4000·0.3·0.7) = 29; bound 4σ. Dead among them
        // Bernoulli(0.5): σ ≈ √(1200·0.25) = 17.3; bound 4σ around half.
        assert!((n_fail as f64 - 1200.0).abs() < 116.0, "{n_fail}");
        assert!(
            (n_dead as f64 - n_fail as f64 / 2.0).abs() < 70.0,
            "{n_dead} of {n_fail}"
        );
    }
}
