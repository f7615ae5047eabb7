//! The draws of one Monte Carlo run: the scenario of run `k` of a campaign depends only on the nominal
//! scenario, the campaign's base seed and `k` (README "Monte Carlo"; DESIGN "Simulator"), never on the
//! worker, the thread or the order in which runs are executed.
//!
//! Run `k` uses the seed `base + k` (wrapping) for both its dispersion draws and its sensor noise. The
//! dispersions are drawn from a ChaCha8 stream seeded with that seed, in a fixed order: initial body rate,
//! attitude (if `random_attitude`), truth inertia, then the rod failures and last the sensor failures, each
//! drawn only when its probability is non-zero so that adding one leaves the earlier draws unchanged.

use crate::scenario::{BodyAxis, InitialAttitude, Scenario, SensorFailure};
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

/// The seed of run `k` of a campaign with base seed `base_seed`.
pub fn run_seed(base_seed: u64, k: usize) -> u64 {
    base_seed.wrapping_add(k as u64)
}

/// The nominal scenario of a campaign: `sc` with its duration overridden. The override applies before
/// the draws, so a dispersed failure time falls inside the run.
pub fn nominal(sc: &Scenario, duration_s: Option<f64>) -> Scenario {
    let mut s = sc.clone();
    if let Some(d) = duration_s {
        s.duration_s = d;
    }
    s
}

/// The identity of a campaign's nominal scenario, written in every row (`scenario_fp`) so that a table
/// is resumed only by the campaign that made it: a 64-bit FNV-1a hash, as 16 hex digits, of the
/// scenario's every value (its `Debug` form, which prints each `f64` in its shortest exact form and
/// holds no map whose order could vary) with the seed left out, since each row's own seed is checked
/// on its own. Any changed setting changes it, and so does a new version of the scenario schema: a
/// table from another version is refused rather than mixed.
pub fn fingerprint(nominal: &Scenario) -> String {
    let mut s = nominal.clone();
    s.seed = 0;
    let text = format!("{s:?}");
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The scenario of run `k` of the campaign (`sc`, `duration_s`, `base_seed`): what the campaign ran, so
/// that a replay with its full time series gives the campaign's row.
pub fn replay(sc: &Scenario, duration_s: Option<f64>, base_seed: u64, k: usize) -> Scenario {
    dispersed(&nominal(sc, duration_s), run_seed(base_seed, k))
}

/// The nominal scenario with its dispersions drawn from seed `seed` (which also seeds the run's noise).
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
        // Four standard normals normalised: uniform on the unit 3-sphere.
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

/// What run `k` had drawn, as the campaign table records it.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawn {
    /// Initial body rate ω_ib_b, deg/s.
    pub omega_ib_b_deg_s: [f64; 3],
    /// Initial attitude q_ib (scalar first, normalised) when the campaign draws it.
    pub q_ib: Option<[f64; 4]>,
    /// Truth inertia over the nominal, per principal axis (x, y, z).
    pub inertia_scale: [f64; 3],
    /// The failed rods, e.g. `"xz"` (empty: none).
    pub failed_rods: String,
    /// When they fail, s (`None` when no rod fails).
    pub rod_failure_time_s: Option<f64>,
    /// The magnetometer's failure (`"dead"`, `"frozen"`; empty: healthy) and its time, s.
    pub mag_failure: (String, Option<f64>),
    /// The same for the gyro.
    pub gyro_failure: (String, Option<f64>),
}

impl Drawn {
    /// The draws of a dispersed scenario against its nominal.
    pub fn of(nominal: &Scenario, s: &Scenario) -> Self {
        let sensor = |mode: SensorFailure, t: f64| {
            if mode == SensorFailure::None {
                (String::new(), None)
            } else {
                (mode.to_string(), Some(t))
            }
        };
        let q_ib = nominal.dispersions.random_attitude.then(|| {
            let q = s.initial.q_ib_wxyz;
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            q.map(|x| x / n)
        });
        let jn = nominal.spacecraft.inertia_kgm2;
        let jt = s.spacecraft.truth_inertia_kgm2.unwrap_or(jn);
        let se = &s.sensors;
        let failed_rods: String = s.actuators.failed_rods.iter().map(|a| a.as_str()).collect();
        Self {
            omega_ib_b_deg_s: s.initial.omega_ib_b_deg_s,
            q_ib,
            inertia_scale: core::array::from_fn(|i| jt[i] / jn[i]),
            rod_failure_time_s: (!failed_rods.is_empty()).then_some(s.actuators.rod_failure_time_s),
            failed_rods,
            mag_failure: sensor(se.mag_failure, se.mag_failure_time_s),
            gyro_failure: sensor(se.gyro_failure, se.gyro_failure_time_s),
        }
    }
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
    fn a_replay_is_the_campaigns_run() {
        let sc = detumble_3u();
        let r = replay(&sc, Some(100.0), 8, 3);
        assert_eq!(r.seed, 11);
        assert_eq!(r.duration_s, 100.0);
        let again = dispersed(&nominal(&sc, Some(100.0)), 11);
        assert_eq!(r.initial.omega_ib_b_deg_s, again.initial.omega_ib_b_deg_s);
        // A different run index draws a different initial rate.
        let other = replay(&sc, Some(100.0), 8, 4);
        assert_ne!(r.initial.omega_ib_b_deg_s, other.initial.omega_ib_b_deg_s);
    }

    #[test]
    fn the_drawn_inertia_scale_and_attitude_are_recorded() {
        let sc = detumble_3u();
        let s = dispersed(&sc, 5);
        let d = Drawn::of(&sc, &s);
        let jt = s.spacecraft.truth_inertia_kgm2.unwrap();
        for ((scale, nominal), truth) in d
            .inertia_scale
            .iter()
            .zip(sc.spacecraft.inertia_kgm2)
            .zip(jt)
        {
            assert_eq!(scale * nominal, truth);
        }
        if let Some(q) = d.q_ib {
            let n: f64 = q.iter().map(|x| x * x).sum();
            assert!((n - 1.0).abs() < 1e-15, "{n}");
        }
        assert!(d.failed_rods.is_empty() && d.rod_failure_time_s.is_none());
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
