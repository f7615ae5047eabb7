//! Monte Carlo of TRIAD and QUEST against their predicted covariances (issue 4, Verification).
//!
//! Truth: a fixed or uniformly random attitude, reference directions from the built-in model of
//! `estimation_support` (fixed Sun, dipole field direction along a polar orbit, nadir), measurements under
//! the QUEST noise model. Sensor set: magnetometer 100 nT on a 30 µT field → σ = 100/30000 rad = 0.19°;
//! coarse sun sensor σ = 1°; (QUEST only) horizon sensor σ = 0.5°.
//!
//! Tests (stated before running; N draws, error `δθ_b` with `q_true = q_est ⊗ exp(δθ_b)`):
//! * per-axis: for each body axis, `mean(δθ_k²) / mean(P_kk)` within ±15 % (the sample variance of N = 2000
//!   Gaussian draws has a relative 1σ of √(2/N) = 3.2 %, so ±15 % is a 4.7σ band that a correct covariance
//!   passes and a 20 % error fails);
//! * NEES: `Σ δθᵀ P⁻¹ δθ` over N draws is χ² with 3N degrees of freedom if P is right; it must lie in the
//!   two-sided 95 % interval (Wilson–Hilferty quantiles). For N = 2000: mean NEES in [2.893, 3.108];
//! * negative control: the same NEES test with P scaled by 0.8 must fail.
//!
//! The whole file runs in about a second in the debug test profile.

use crate::estimation_support;

use adcs_core::estimation::observation::{VectorObservation, error_vector_b};
use adcs_core::estimation::{quest, triad};
use estimation_support as sup;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

const SIGMA_MAG: f64 = 100.0 / 30_000.0;
const SIGMA_SUN: f64 = 0.017_453_292_519_943_295; // 1°
const SIGMA_HORIZON: f64 = 0.008_726_646_259_971_648; // 0.5°
const N: usize = 2000;

/// Accumulated errors and predictions.
#[derive(Default)]
struct Acc {
    sq: Vector3<f64>,
    pred: Vector3<f64>,
    nees: f64,
    nees_scaled: f64,
    n: usize,
}

impl Acc {
    fn add(&mut self, e: &Vector3<f64>, p: &Matrix3<f64>) {
        let pinv = p.try_inverse().expect("covariance invertible");
        self.sq += e.component_mul(e);
        self.pred += p.diagonal();
        self.nees += (e.transpose() * pinv * e).x;
        self.nees_scaled += (e.transpose() * (pinv / 0.8) * e).x;
        self.n += 1;
    }

    fn check(&self, what: &str, per_axis: bool) {
        let n = self.n as f64;
        let (lo, hi) = sup::chi2_interval_95(3.0 * n);
        let mean_nees = self.nees / n;
        println!(
            "{what}: mean NEES {mean_nees:.4} (95 % band [{:.4}, {:.4}]), scaled-P control {:.4}",
            lo / n,
            hi / n,
            self.nees_scaled / n
        );
        assert!(
            self.nees >= lo && self.nees <= hi,
            "{what}: NEES {mean_nees} outside [{}, {}]",
            lo / n,
            hi / n
        );
        assert!(
            self.nees_scaled > hi,
            "{what}: negative control passed, the test has no power"
        );
        if per_axis {
            for k in 0..3 {
                let ratio = self.sq[k] / self.pred[k];
                println!(
                    "  axis {k}: sample var {:.3e} rad², predicted {:.3e}, ratio {ratio:.3}",
                    self.sq[k] / n,
                    self.pred[k] / n
                );
                assert!((ratio - 1.0).abs() < 0.15, "{what}: axis {k} ratio {ratio}");
            }
        }
    }
}

fn triad_cfg<T: adcs_core::Real>() -> triad::TriadConfig<T> {
    triad::TriadConfig::new(T::lit(5f64.to_radians()), T::lit(1e-9)).unwrap()
}

fn quest_cfg<T: adcs_core::Real>() -> quest::QuestConfig<T> {
    quest::QuestConfig::new(5, T::lit(5f64.to_radians()), T::lit(1e-9)).unwrap()
}

/// TRIAD in f64 and f32 on one pair of observations; returns (error, P) for each.
fn run_triad(
    q: &UnitQuaternion<f64>,
    a: &VectorObservation<f64>,
    b: &VectorObservation<f64>,
) -> [(Vector3<f64>, Matrix3<f64>); 2] {
    let out = triad::step(&triad_cfg(), &Some(*a), &Some(*b));
    let s = out.solution.expect("TRIAD solution");
    let out32 = triad::step(
        &triad_cfg::<f32>(),
        &Some(sup::obs32(a)),
        &Some(sup::obs32(b)),
    );
    let s32 = out32.solution.expect("TRIAD f32 solution");
    [
        (error_vector_b(&s.q_ib, q), s.cov_att_b),
        (
            error_vector_b(&s32.q_ib.cast::<f64>(), q),
            s32.cov_att_b.cast::<f64>(),
        ),
    ]
}

fn run_quest<const M: usize>(
    q: &UnitQuaternion<f64>,
    obs: &[Option<VectorObservation<f64>>; M],
) -> [(Vector3<f64>, Matrix3<f64>); 2] {
    let out = quest::step(&quest_cfg(), obs);
    let s = out.solution.expect("QUEST solution");
    let obs32 = obs.map(|o| o.map(|o| sup::obs32(&o)));
    let out32 = quest::step(&quest_cfg::<f32>(), &obs32);
    let s32 = out32.solution.expect("QUEST f32 solution");
    [
        (error_vector_b(&s.q_ib, q), s.cov_att_b),
        (
            error_vector_b(&s32.q_ib.cast::<f64>(), q),
            s32.cov_att_b.cast::<f64>(),
        ),
    ]
}

#[test]
fn triad_fixed_geometry_matches_shuster_oh_covariance() {
    // f32 uses the same bands: its rounding (~1e-7 rad) is 4 orders below the 0.19° noise.
    let mut rng = sup::rng(0x7121);
    let q = sup::random_quat(&mut rng);
    let (sun, mag) = (sup::sun_i(), sup::field_dir_i(700.0, 5400.0));
    println!("angle sun–field {:.1}°", sun.angle(&mag).to_degrees());
    let (mut acc, mut acc32) = (Acc::default(), Acc::default());
    for _ in 0..N {
        let a = sup::observe(&q, &sun, SIGMA_SUN, &mut rng);
        let b = sup::observe(&q, &mag, SIGMA_MAG, &mut rng);
        let [r64, r32] = run_triad(&q, &a, &b);
        acc.add(&r64.0, &r64.1);
        acc32.add(&r32.0, &r32.1);
    }
    acc.check("TRIAD fixed f64", true);
    acc32.check("TRIAD fixed f32", true);
}

#[test]
fn triad_random_geometry_nees() {
    let mut rng = sup::rng(0x7122);
    let (mut acc, mut acc32) = (Acc::default(), Acc::default());
    let mut k = 0;
    while k < N {
        let q = sup::random_quat(&mut rng);
        let (r1, r2) = (sup::random_unit(&mut rng), sup::random_unit(&mut rng));
        let sep = r1.angle(&r2);
        if !(20f64.to_radians()..160f64.to_radians()).contains(&sep) {
            continue;
        }
        let s1 = sup::uniform(&mut rng, 0.1, 2.0).to_radians();
        let s2 = sup::uniform(&mut rng, 0.1, 2.0).to_radians();
        let a = sup::observe(&q, &r1, s1, &mut rng);
        let b = sup::observe(&q, &r2, s2, &mut rng);
        let [r64, r32] = run_triad(&q, &a, &b);
        acc.add(&r64.0, &r64.1);
        acc32.add(&r32.0, &r32.1);
        k += 1;
    }
    acc.check("TRIAD random f64", false);
    acc32.check("TRIAD random f32", false);
}

#[test]
fn quest_fixed_geometry_matches_measurement_model_covariance() {
    let mut rng = sup::rng(0x9e57);
    let q = sup::random_quat(&mut rng);
    let u = std::f64::consts::TAU * 700.0 / 5400.0;
    let nadir = -Vector3::new(u.cos(), 0.0, u.sin());
    let refs = [
        (sup::sun_i(), SIGMA_SUN),
        (sup::field_dir_i(700.0, 5400.0), SIGMA_MAG),
        (nadir, SIGMA_HORIZON),
    ];
    let (mut acc, mut acc32) = (Acc::default(), Acc::default());
    let (mut acc2, mut acc2_32) = (Acc::default(), Acc::default());
    let mut trace_quest_2 = 0.0;
    let mut trace_triad = 0.0;
    for _ in 0..N {
        let obs = refs.map(|(r, s)| Some(sup::observe(&q, &r, s, &mut rng)));
        let [r64, r32] = run_quest(&q, &obs);
        acc.add(&r64.0, &r64.1);
        acc32.add(&r32.0, &r32.1);
        // Two vectors only (sun + magnetometer), as TRIAD.
        let two = [obs[0], obs[1]];
        let [t64, t32] = run_quest(&q, &two);
        acc2.add(&t64.0, &t64.1);
        acc2_32.add(&t32.0, &t32.1);
        trace_quest_2 += t64.1.trace();
        let [tr, _] = run_triad(&q, obs[0].as_ref().unwrap(), obs[1].as_ref().unwrap());
        trace_triad += tr.1.trace();
    }
    acc.check("QUEST 3 vectors f64", true);
    acc32.check("QUEST 3 vectors f32", true);
    acc2.check("QUEST 2 vectors f64", true);
    acc2_32.check("QUEST 2 vectors f32", true);
    // QUEST is the optimal (minimum-variance) estimator; TRIAD discards part of the secondary.
    assert!(trace_quest_2 < trace_triad);
}

#[test]
fn quest_random_geometry_nees() {
    let mut rng = sup::rng(0x9e58);
    let (mut acc, mut acc32) = (Acc::default(), Acc::default());
    let mut k = 0;
    while k < N {
        let q = sup::random_quat(&mut rng);
        let r = [
            sup::random_unit(&mut rng),
            sup::random_unit(&mut rng),
            sup::random_unit(&mut rng),
        ];
        let sep = r[0].angle(&r[1]);
        if !(20f64.to_radians()..160f64.to_radians()).contains(&sep) {
            continue;
        }
        let obs = r.map(|ri| {
            let s = sup::uniform(&mut rng, 0.1, 2.0).to_radians();
            Some(sup::observe(&q, &ri, s, &mut rng))
        });
        let with_gap = [obs[0], None, obs[1], obs[2]];
        let [r64, r32] = run_quest(&q, &with_gap);
        acc.add(&r64.0, &r64.1);
        acc32.add(&r32.0, &r32.1);
        k += 1;
    }
    acc.check("QUEST random f64", false);
    acc32.check("QUEST random f32", false);
}
