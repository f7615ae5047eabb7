//! Campaign statistics that account for runs that never detumbled (README "Monte Carlo").
//!
//! The time to 1°/s of a run that ended above the threshold is not missing: it is right-censored, at
//! least the time the run lasted. Quantiles of the time to 1°/s are therefore read off the
//! Kaplan–Meier estimate of the survival function S(t) (the probability of still being above 1°/s at
//! t): the q-quantile is the smallest event time at which S(t) ≤ 1 − q. When S never falls that low
//! (fewer than a fraction q of the runs detumbled in their time) the quantile is only bounded below:
//! "at least" the longest time a run was observed. When every run lasts the same duration (a campaign),
//! this is the empirical quantile of all runs with the censored ones counted as +∞: the ⌈q·n⌉-th
//! smallest time if that many runs detumbled, else "≥ duration".
//!
//! The fraction detumbled comes with its Wilson score interval (Wilson 1927), which keeps its coverage
//! for small campaigns and fractions near 0 or 1, where the normal approximation does not.

/// The two-sided 95 % normal quantile.
pub const Z95: f64 = 1.959_963_984_540_054;

/// A quantile of a right-censored sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", content = "s", rename_all = "snake_case")]
pub enum Quantile {
    /// Reached at this time, s.
    At(f64),
    /// Not reached by the censored sample: at least this time, s (the longest observation).
    AtLeast(f64),
}

impl std::fmt::Display for Quantile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::At(t) => write!(f, "{t:.0} s"),
            Self::AtLeast(t) => write!(f, ">= {t:.0} s"),
        }
    }
}

/// One observation: the time observed, s, and whether the event happened then (`false`: censored,
/// the event had not happened by that time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Time, s.
    pub t_s: f64,
    /// The event (detumbling) happened at `t_s`.
    pub event: bool,
}

/// The Kaplan–Meier q-quantile (q in (0, 1)) of `obs` (any order); `None` for no observation. A NaN
/// time counts as censored at 0 s (observed for no time).
pub fn km_quantile(obs: &[Observation], q: f64) -> Option<Quantile> {
    if obs.is_empty() {
        return None;
    }
    let mut v: Vec<Observation> = obs
        .iter()
        .map(|o| {
            if o.t_s.is_nan() {
                Observation {
                    t_s: 0.0,
                    event: false,
                }
            } else {
                *o
            }
        })
        .collect();
    // Events before censorings at the same time (the usual convention: a run censored at t was at risk
    // at t).
    v.sort_by(|a, b| a.t_s.total_cmp(&b.t_s).then(b.event.cmp(&a.event)));
    let target = 1.0 - q;
    let mut at_risk = v.len();
    let mut survival = 1.0_f64;
    let mut i = 0;
    while i < v.len() {
        let t = v[i].t_s;
        let (mut d, mut n_here) = (0usize, 0usize);
        while i + n_here < v.len() && v[i + n_here].t_s == t {
            d += usize::from(v[i + n_here].event);
            n_here += 1;
        }
        if d > 0 {
            survival *= 1.0 - d as f64 / at_risk as f64;
            // Relative slack for the rounding of the product (S = 0.5 exactly after n/2 of n events).
            if survival <= target + 1e-12 {
                return Some(Quantile::At(t));
            }
        }
        at_risk -= n_here;
        i += n_here;
    }
    let longest = v.iter().map(|o| o.t_s).fold(0.0, f64::max);
    Some(Quantile::AtLeast(longest))
}

/// Wilson score interval of `k` successes in `n` trials at normal quantile `z`; `None` for `n = 0`.
pub fn wilson(k: usize, n: usize, z: f64) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // The closed form gives exactly 0 for k = 0 and exactly 1 for k = n; rounding would leave ~1e-17.
    let lo = if k == 0.0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    Some((lo, hi))
}

/// Median of finite values; `None` when there are none. The mean of the two middle values for an even
/// count.
pub fn median(values: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(t_s: f64) -> Observation {
        Observation { t_s, event: true }
    }
    fn cens(t_s: f64) -> Observation {
        Observation { t_s, event: false }
    }

    #[test]
    fn kaplan_meier_against_a_hand_computation_with_censoring_in_between() {
        // S(100) = 4/5 = 0.8; censored at 150; S(200) = 0.8·(1 − 1/3) = 0.5333; S(300) = 0.5333·(1 − 1/2)
        // = 0.2667; censored at 400. Median: first S ≤ 0.5, at 300 s. p25: first S ≤ 0.75, at 200 s
        // (S(100) = 0.8 is above it); p20: S ≤ 0.8, at 100 s.
        // p95 (S ≤ 0.05) never: at least 400 s.
        let obs = [ev(300.0), cens(150.0), ev(100.0), cens(400.0), ev(200.0)];
        assert_eq!(km_quantile(&obs, 0.5), Some(Quantile::At(300.0)));
        assert_eq!(km_quantile(&obs, 0.25), Some(Quantile::At(200.0)));
        assert_eq!(km_quantile(&obs, 0.2), Some(Quantile::At(100.0)));
        assert_eq!(km_quantile(&obs, 0.95), Some(Quantile::AtLeast(400.0)));
    }

    #[test]
    fn with_a_common_censoring_time_quantiles_are_order_statistics_of_all_runs() {
        // 16 of 20 detumbled at 100, 200, ..., 1600 s; 4 censored at the 11 400 s duration. Median: the
        // 10th smallest = 1000 s. p80 = the 16th = 1600 s. p95 would be the 19th: a censored run, so
        // at least 11 400 s (the statistic the issue found reported as the p95 of the detumbled only).
        let mut obs: Vec<Observation> = (1..=16).map(|i| ev(100.0 * i as f64)).collect();
        obs.extend((0..4).map(|_| cens(11_400.0)));
        assert_eq!(km_quantile(&obs, 0.5), Some(Quantile::At(1000.0)));
        assert_eq!(km_quantile(&obs, 0.8), Some(Quantile::At(1600.0)));
        assert_eq!(km_quantile(&obs, 0.95), Some(Quantile::AtLeast(11_400.0)));
        assert_eq!(km_quantile(&[], 0.5), None);
        // Ties: three events at one time drop S by 3/n at once.
        let tied = [ev(5.0), ev(5.0), ev(5.0), cens(9.0)];
        assert_eq!(km_quantile(&tied, 0.75), Some(Quantile::At(5.0)));
        assert_eq!(km_quantile(&tied, 0.8), Some(Quantile::AtLeast(9.0)));
    }

    #[test]
    fn wilson_interval_matches_the_closed_form() {
        // 16/20: p = 0.8, z² = 3.8415; centre = (0.8 + 0.09604)/1.19207 = 0.75167; half-width =
        // 1.95996/1.19207·√(0.008 + 0.0024010) = 0.16768: [0.58399, 0.91935].
        let (lo, hi) = wilson(16, 20, Z95).unwrap();
        assert!(
            (lo - 0.58399).abs() < 5e-5 && (hi - 0.91935).abs() < 5e-5,
            "{lo} {hi}"
        );
        // 0 of 10: [0, z²/(n + z²)] = [0, 0.27753].
        let (lo, hi) = wilson(0, 10, Z95).unwrap();
        assert_eq!(lo, 0.0);
        assert!((hi - 0.27753).abs() < 5e-5, "{hi}");
        assert_eq!(wilson(0, 0, Z95), None);
        // The bounds at k = 0 and k = n are exactly 0 and 1 for every n (n = 7 and 12 left 2.8e-17).
        for n in 1..=60 {
            assert_eq!(wilson(0, n, Z95).unwrap().0, 0.0, "n = {n}");
            assert_eq!(wilson(n, n, Z95).unwrap().1, 1.0, "n = {n}");
        }
    }

    #[test]
    fn median_of_finite_values() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&[f64::NAN]), None);
        assert_eq!(median(&[]), None);
    }
}
