//! Differential evolution (Storn & Price) on a bounded box: the global optimiser of seed A's optimal
//! programs and model identification (DIGEST A.12, A.13).
//!
//! Written here rather than taken from a crate: the crates.io candidates either are unmaintained
//! (`differential-evolution`, on rand 0.3 with no way to seed it), GPL-licensed with heavy dependencies
//! (`math-differential-evolution`: clap, plotly, nlopt), or pull in a second `rand` major version and
//! their own RNG (`metaheuristics-nature` 10.1, rand 0.8, last released May 2024). The algorithm is a few
//! dozen lines; owning it keeps the workspace on one `rand`, and lets the result be bitwise
//! reproducible from a seed regardless of the rayon thread count.
//!
//! Algorithm, one generation:
//! 1. Draw the weight `F` uniformly from [`DeConfig::mutation`] (dithering; equal ends give a constant).
//! 2. For each member `x_i` build a mutant `v` by the [`DeStrategy`] and a trial `u` by binomial crossover
//!    (each component from `v` with probability `CR`, one random component always from `v`).
//!    A trial component outside its bound is replaced by the midpoint of the bound and the member's
//!    component (stays inside, needs no random number).
//! 3. Evaluate all trials (in parallel with rayon when [`DeConfig::parallel`]); a non-finite cost counts
//!    as `+inf`, so an objective that fails for some input cannot stall the search.
//! 4. Greedy selection: `u` replaces `x_i` when its cost is not larger.
//!
//! Determinism: every random number is drawn sequentially from one `ChaCha8Rng` seeded with
//! [`DeConfig::seed`] before the evaluations of a generation start; evaluation order does not feed the
//! RNG, and rayon's ordered `collect` returns costs in member order. The same seed, bounds and objective
//! give bitwise the same result on any number of threads.
//!
//! Initial population: a Latin hypercube over the box (each dimension split into `population` strata, one
//! sample per stratum, strata shuffled per dimension), then the first members replaced by the caller's
//! `initial` points clamped into the box (warm starts, e.g. a lower-order solution).
//!
//! Stopping: after `max_generations`, or when the population's costs have converged,
//! `std(cost) ≤ atol + tol·|mean(cost)|` (the criterion scipy's `differential_evolution` uses), or when
//! the progress callback returns `false`.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// How the mutant vector is built (`x_r0`, `x_r1`, `x_r2` distinct random members other than `x_i`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeStrategy {
    /// `v = x_r0 + F (x_r1 − x_r2)`: the most exploratory, for multimodal costs.
    Rand1Bin,
    /// `v = x_best + F (x_r1 − x_r2)`: fast convergence near a single basin.
    Best1Bin,
    /// `v = x_i + F (x_best − x_i) + F (x_r1 − x_r2)`: a compromise between the two.
    CurrentToBest1Bin,
}

/// Settings of the search.
#[derive(Debug, Clone, PartialEq)]
pub struct DeConfig {
    /// Number of members, at least 5 (four distinct others are drawn per member).
    pub population: usize,
    /// Generation limit.
    pub max_generations: usize,
    /// Range `[F_min, F_max]` of the differential weight, drawn once per generation; in (0, 2].
    pub mutation: (f64, f64),
    /// Crossover probability `CR` in [0, 1].
    pub crossover: f64,
    /// Mutant construction.
    pub strategy: DeStrategy,
    /// RNG seed; the whole run is a function of it.
    pub seed: u64,
    /// Relative convergence tolerance on the spread of the population's costs (0 disables).
    pub tol: f64,
    /// Absolute convergence tolerance on the spread of the population's costs.
    pub atol: f64,
    /// Evaluate each generation's trials on the rayon pool (results do not depend on it).
    pub parallel: bool,
}

impl Default for DeConfig {
    /// scipy's defaults where they apply: `mutation = (0.5, 1)`, `CR = 0.7`, `tol = 0.01`, `atol = 0`,
    /// best/1/bin; a population of 40 and 1000 generations.
    fn default() -> Self {
        Self {
            population: 40,
            max_generations: 1000,
            mutation: (0.5, 1.0),
            crossover: 0.7,
            strategy: DeStrategy::Best1Bin,
            seed: 0,
            tol: 0.01,
            atol: 0.0,
            parallel: true,
        }
    }
}

/// State reported to the progress callback after each generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeProgress {
    /// Generations completed (1 after the first).
    pub generation: usize,
    /// Objective evaluations so far, the initial population included.
    pub evaluations: usize,
    /// Lowest cost in the population.
    pub best_cost: f64,
    /// Standard deviation of the population's costs (`inf` while any is infinite).
    pub cost_std: f64,
}

/// Why the search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeStop {
    /// The cost spread fell below `atol + tol·|mean|`.
    Converged,
    /// `max_generations` were run.
    MaxGenerations,
    /// The progress callback asked to stop.
    Cancelled,
}

/// Outcome of a search.
#[derive(Debug, Clone, PartialEq)]
pub struct DeResult {
    /// Best member found.
    pub x: Vec<f64>,
    /// Its cost.
    pub cost: f64,
    /// Generations run.
    pub generations: usize,
    /// Objective evaluations, the initial population included.
    pub evaluations: usize,
    /// Why the search stopped.
    pub stop: DeStop,
}

/// Invalid arguments of [`minimize`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeError {
    /// No dimension to search.
    #[error("bounds: at least one (lower, upper) pair is required")]
    EmptyBounds,
    /// A bound is NaN or infinite, or lower > upper.
    #[error("bounds[{index}] = ({lower}, {upper}): both must be finite with lower <= upper")]
    InvalidBound {
        /// Dimension index.
        index: usize,
        /// Lower bound given.
        lower: f64,
        /// Upper bound given.
        upper: f64,
    },
    /// A setting is out of range.
    #[error("DeConfig.{field} = {value}: allowed {allowed}")]
    InvalidSetting {
        /// Field name.
        field: &'static str,
        /// Value given (as text).
        value: String,
        /// Allowed range.
        allowed: &'static str,
    },
    /// An initial point has the wrong length or a non-finite component.
    #[error("initial[{index}]: must have {dim} finite components")]
    InvalidInitial {
        /// Index among the initial points.
        index: usize,
        /// Expected length.
        dim: usize,
    },
}

fn check(bounds: &[(f64, f64)], config: &DeConfig, initial: &[Vec<f64>]) -> Result<(), DeError> {
    if bounds.is_empty() {
        return Err(DeError::EmptyBounds);
    }
    for (index, &(lower, upper)) in bounds.iter().enumerate() {
        if !(lower.is_finite() && upper.is_finite() && lower <= upper) {
            return Err(DeError::InvalidBound {
                index,
                lower,
                upper,
            });
        }
    }
    let bad = |field, value: String, allowed| {
        Err(DeError::InvalidSetting {
            field,
            value,
            allowed,
        })
    };
    if config.population < 5 {
        return bad("population", config.population.to_string(), ">= 5");
    }
    let (f_lo, f_hi) = config.mutation;
    if !(f_lo > 0.0 && f_lo <= f_hi && f_hi <= 2.0) {
        return bad(
            "mutation",
            format!("({f_lo}, {f_hi})"),
            "0 < F_min <= F_max <= 2",
        );
    }
    if !(0.0..=1.0).contains(&config.crossover) {
        return bad("crossover", config.crossover.to_string(), "[0, 1]");
    }
    if !(config.tol >= 0.0 && config.tol.is_finite()) {
        return bad("tol", config.tol.to_string(), "finite, >= 0");
    }
    if !(config.atol >= 0.0 && config.atol.is_finite()) {
        return bad("atol", config.atol.to_string(), "finite, >= 0");
    }
    for (index, p) in initial.iter().enumerate() {
        if p.len() != bounds.len() || p.iter().any(|v| !v.is_finite()) {
            return Err(DeError::InvalidInitial {
                index,
                dim: bounds.len(),
            });
        }
    }
    Ok(())
}

fn evaluate<F>(objective: &F, points: &[Vec<f64>], parallel: bool) -> Vec<f64>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let finite = |c: f64| if c.is_nan() { f64::INFINITY } else { c };
    if parallel {
        points.par_iter().map(|p| finite(objective(p))).collect()
    } else {
        points.iter().map(|p| finite(objective(p))).collect()
    }
}

fn spread(costs: &[f64]) -> (f64, f64) {
    let n = costs.len() as f64;
    let mean = costs.iter().sum::<f64>() / n;
    if !mean.is_finite() {
        return (mean, f64::INFINITY);
    }
    let var = costs.iter().map(|c| (c - mean) * (c - mean)).sum::<f64>() / n;
    (mean, var.sqrt())
}

fn best_index(costs: &[f64]) -> usize {
    let mut best = 0;
    for (i, &c) in costs.iter().enumerate() {
        if c < costs[best] {
            best = i;
        }
    }
    best
}

/// Minimise `objective` over the box `bounds` (one `(lower, upper)` per dimension).
///
/// ```
/// use adcs_sim::analysis::differential_evolution::{minimize, DeConfig};
/// // Sphere centred at (1, -2): minimum 0 there.
/// let f = |x: &[f64]| (x[0] - 1.0).powi(2) + (x[1] + 2.0).powi(2);
/// let r = minimize(f, &[(-5.0, 5.0), (-5.0, 5.0)], &DeConfig { tol: 0.0, max_generations: 200, ..DeConfig::default() }).unwrap();
/// assert!((r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] + 2.0).abs() < 1e-6);
/// ```
pub fn minimize<F>(
    objective: F,
    bounds: &[(f64, f64)],
    config: &DeConfig,
) -> Result<DeResult, DeError>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    minimize_with(objective, bounds, config, &[], |_| true)
}

/// [`minimize`] with warm-start points (clamped into the box; they replace the first members of the
/// initial population) and a progress callback called after every generation; returning `false` stops
/// the search ([`DeStop::Cancelled`]) with the best member so far.
pub fn minimize_with<F, P>(
    objective: F,
    bounds: &[(f64, f64)],
    config: &DeConfig,
    initial: &[Vec<f64>],
    mut progress: P,
) -> Result<DeResult, DeError>
where
    F: Fn(&[f64]) -> f64 + Sync,
    P: FnMut(&DeProgress) -> bool,
{
    check(bounds, config, initial)?;
    let dim = bounds.len();
    let np = config.population;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);

    // Latin hypercube: member k gets stratum perm_d[k] in dimension d.
    let mut pop = vec![vec![0.0; dim]; np];
    for (d, &(lo, hi)) in bounds.iter().enumerate() {
        let mut strata: Vec<usize> = (0..np).collect();
        strata.shuffle(&mut rng);
        for (k, member) in pop.iter_mut().enumerate() {
            let u = (strata[k] as f64 + rng.random::<f64>()) / np as f64;
            member[d] = lo + u * (hi - lo);
        }
    }
    for (member, p) in pop.iter_mut().zip(initial) {
        for (d, (v, &(lo, hi))) in member.iter_mut().zip(bounds).enumerate() {
            *v = p[d].clamp(lo, hi);
        }
    }
    let mut costs = evaluate(&objective, &pop, config.parallel);
    let mut evaluations = np;

    let mut generation = 0;
    let stop = loop {
        let (mean, std) = spread(&costs);
        if generation > 0 && std.is_finite() && std <= config.atol + config.tol * mean.abs() {
            break DeStop::Converged;
        }
        if generation >= config.max_generations {
            break DeStop::MaxGenerations;
        }
        let (f_lo, f_hi) = config.mutation;
        let weight = if f_hi > f_lo {
            rng.random_range(f_lo..f_hi)
        } else {
            f_lo
        };
        let best = best_index(&costs);
        let trials: Vec<Vec<f64>> = (0..np)
            .map(|i| {
                let mut pick = |exclude: &[usize]| loop {
                    let r = rng.random_range(0..np);
                    if r != i && !exclude.contains(&r) {
                        break r;
                    }
                };
                let r0 = pick(&[]);
                let r1 = pick(&[r0]);
                let r2 = pick(&[r0, r1]);
                let jrand = rng.random_range(0..dim);
                let x = &pop[i];
                (0..dim)
                    .map(|d| {
                        let take_mutant = d == jrand || rng.random::<f64>() < config.crossover;
                        if !take_mutant {
                            return x[d];
                        }
                        let diff = weight * (pop[r1][d] - pop[r2][d]);
                        let v = match config.strategy {
                            DeStrategy::Rand1Bin => pop[r0][d] + diff,
                            DeStrategy::Best1Bin => pop[best][d] + diff,
                            DeStrategy::CurrentToBest1Bin => {
                                x[d] + weight * (pop[best][d] - x[d]) + diff
                            }
                        };
                        let (lo, hi) = bounds[d];
                        if v < lo {
                            0.5 * (lo + x[d])
                        } else if v > hi {
                            0.5 * (hi + x[d])
                        } else {
                            v
                        }
                    })
                    .collect()
            })
            .collect();
        let trial_costs = evaluate(&objective, &trials, config.parallel);
        evaluations += np;
        for (i, (trial, c)) in trials.into_iter().zip(trial_costs).enumerate() {
            if c <= costs[i] {
                pop[i] = trial;
                costs[i] = c;
            }
        }
        generation += 1;
        let report = DeProgress {
            generation,
            evaluations,
            best_cost: costs[best_index(&costs)],
            cost_std: spread(&costs).1,
        };
        if !progress(&report) {
            break DeStop::Cancelled;
        }
    };
    let best = best_index(&costs);
    Ok(DeResult {
        x: pop.swap_remove(best),
        cost: costs[best],
        generations: generation,
        evaluations,
        stop,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(x: &[f64]) -> f64 {
        x.iter()
            .enumerate()
            .map(|(i, v)| (v - i as f64 * 0.5).powi(2))
            .sum()
    }

    fn rosenbrock(x: &[f64]) -> f64 {
        (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
    }

    fn cfg(strategy: DeStrategy) -> DeConfig {
        DeConfig {
            population: 30,
            max_generations: 400,
            strategy,
            tol: 0.0,
            atol: 1e-14,
            ..DeConfig::default()
        }
    }

    #[test]
    fn sphere_minimum_found_by_every_strategy() {
        // Minimum 0 at x_i = i/2; DE converges geometrically on a convex quadratic, so 1e-6 in x
        // after 400 generations is loose by orders of magnitude.
        for s in [
            DeStrategy::Rand1Bin,
            DeStrategy::Best1Bin,
            DeStrategy::CurrentToBest1Bin,
        ] {
            let r = minimize(sphere, &[(-5.0, 5.0); 4], &cfg(s)).unwrap();
            for (i, v) in r.x.iter().enumerate() {
                assert!((v - i as f64 * 0.5).abs() < 1e-6, "{s:?}: {:?}", r.x);
            }
        }
    }

    #[test]
    fn rosenbrock_valley_followed_to_one_one() {
        // Classical minimum (1, 1), cost 0; the curved valley is the usual hard case for DE.
        let r = minimize(rosenbrock, &[(-2.0, 2.0); 2], &cfg(DeStrategy::Rand1Bin)).unwrap();
        assert!(
            (r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] - 1.0).abs() < 1e-4,
            "{r:?}"
        );
        assert!(r.cost < 1e-8);
    }

    #[test]
    fn same_seed_same_result_on_any_thread_count() {
        let c = DeConfig {
            max_generations: 60,
            ..cfg(DeStrategy::CurrentToBest1Bin)
        };
        let run = |threads: usize, parallel: bool| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                minimize(
                    rosenbrock,
                    &[(-2.0, 2.0); 2],
                    &DeConfig {
                        parallel,
                        ..c.clone()
                    },
                )
                .unwrap()
            })
        };
        let a = run(1, false);
        assert_eq!(a, run(1, true));
        assert_eq!(a, run(3, true));
        let other = minimize(
            rosenbrock,
            &[(-2.0, 2.0); 2],
            &DeConfig {
                seed: 1,
                ..c.clone()
            },
        )
        .unwrap();
        assert_ne!(a.x, other.x, "a different seed must take a different path");
    }

    #[test]
    fn non_finite_costs_rejected_and_bounds_respected() {
        // NaN outside the unit disc: the search must stay finite and end inside the box.
        let f = |x: &[f64]| {
            if x[0] * x[0] + x[1] * x[1] > 1.0 {
                f64::NAN
            } else {
                (x[0] - 0.3).powi(2) + (x[1] + 0.2).powi(2)
            }
        };
        let r = minimize(f, &[(-3.0, 3.0); 2], &cfg(DeStrategy::Best1Bin)).unwrap();
        assert!(r.cost.is_finite() && r.cost < 1e-10, "{r:?}");
        // Minimum on a bound: the bound handling must reach it, never cross it.
        let r = minimize(|x: &[f64]| x[0], &[(2.0, 3.0)], &cfg(DeStrategy::Rand1Bin)).unwrap();
        assert!(r.x[0] >= 2.0 && r.x[0] < 2.0 + 1e-9, "{r:?}");
    }

    #[test]
    fn warm_start_and_cancel() {
        let mut calls = 0;
        let r = minimize_with(
            sphere,
            &[(-5.0, 5.0); 3],
            &cfg(DeStrategy::Best1Bin),
            &[vec![0.0, 0.5, 1.0]],
            |p| {
                calls += 1;
                assert!(p.best_cost.is_finite());
                p.generation < 3
            },
        )
        .unwrap();
        assert_eq!((r.stop, r.generations, calls), (DeStop::Cancelled, 3, 3));
        assert_eq!(r.cost, 0.0, "the exact warm start must survive selection");
        assert_eq!(r.evaluations, 30 * 4);
    }

    #[test]
    fn converged_stop_on_flat_cost() {
        let r = minimize(|_: &[f64]| 1.0, &[(0.0, 1.0)], &DeConfig::default()).unwrap();
        assert_eq!((r.stop, r.generations), (DeStop::Converged, 1));
    }

    #[test]
    fn invalid_arguments_named() {
        let f = |x: &[f64]| x[0];
        let c = DeConfig::default();
        assert_eq!(minimize(f, &[], &c), Err(DeError::EmptyBounds));
        let e = minimize(f, &[(0.0, 1.0), (f64::NAN, 1.0)], &c).unwrap_err();
        assert!(e.to_string().contains("bounds[1]"), "{e}");
        let e = minimize(f, &[(1.0, 0.0)], &c).unwrap_err();
        assert!(matches!(e, DeError::InvalidBound { index: 0, .. }));
        let e = minimize(
            f,
            &[(0.0, 1.0)],
            &DeConfig {
                population: 4,
                ..c.clone()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("population"), "{e}");
        let e = minimize(
            f,
            &[(0.0, 1.0)],
            &DeConfig {
                mutation: (0.0, 1.0),
                ..c.clone()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("mutation"), "{e}");
        let e = minimize(
            f,
            &[(0.0, 1.0)],
            &DeConfig {
                crossover: 1.5,
                ..c.clone()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("crossover"), "{e}");
        let e = minimize_with(f, &[(0.0, 1.0)], &c, &[vec![0.0, 1.0]], |_| true).unwrap_err();
        assert_eq!(e, DeError::InvalidInitial { index: 0, dim: 1 });
    }
}
