//! MEKF verification on a built-in truth propagator (issue 4, Verification): convergence from a 30°
//! initial error, gyro-bias estimation, NEES consistency (f64 and f32), outlier gating, divergence reset,
//! and the steady-state attitude error of a stated sensor set.
//!
//! **Truth.** Body rate `ω(t) = (0.3 sin(2πt/300), 0.2, −0.25 cos(2πt/450))` °/s, held constant over each
//! 0.1 s step and integrated exactly; gyro `ω_meas = ω + β + σ_v/√dt · n`, bias `β_{k+1} = β_k + σ_u √dt · m`.
//! References: fixed Sun direction, dipole field direction along a 5400 s polar orbit (it turns 720° per
//! orbit), both from `estimation_support`.
//!
//! **Sensor set** (the figure for the README): magnetometer 100 nT on a 30 µT field → direction σ = 0.19°,
//! coarse sun sensor σ = 1°, both at 1 Hz; gyro at 10 Hz with ARW σ_v = 0.15 °/√h = 4.36e-5 rad/√s and
//! RRW σ_u = 1e-6 rad/s/√s (= 12.4 °/h/√h, a MEMS-class gyro). The filter is tuned with the true
//! values.
//!
//! **Measured** (`steady_state_error_figure`, 200 runs × 3000 s, steady state from 600 s): 1σ attitude
//! error per body axis 0.063°, 0.062°, 0.063° (f64) and 0.064°, 0.065°, 0.064° (f32), matching the
//! filter's own σ within 2.5 %.
//!
//! **NEES test.** For each of N runs the initial attitude and bias errors are drawn from P₀
//! (σ = 17.3°/axis, so 30° RMS in total; 0.1 °/s/axis). At evaluation times t_j (every 10 s from 250 s
//! to 600 s, N = 30 runs; 200 runs to 3000 s from 600 s in the ignored long test) the run-averaged NEES
//! ε̄_j = (1/N) Σ_i e_iᵀ P_i⁻¹ e_i of a consistent filter satisfies N ε̄_j ~ χ²(N·dof). Test: at least 90 %
//! of the t_j inside the two-sided 95 % interval (nominal 95 %; the t_j are correlated, so the fraction
//! fluctuates more than a binomial), and the mean over all t_j within ±10 % of dof. f32 uses the same
//! interval with a looser fraction (80 %) and ±15 %. Done for the 6-dof state and the 3-dof attitude.
//!
//! NOTE (measured, `NEES_TRACE=1`): after a 30°-RMS start the 6-dof NEES is inconsistent for the first
//! few minutes (mean NEES/dof ≈ 1.5 at 100 s, 1.2 at 160 s, ≈ 1.0 from about 220 s): the first, strongly
//! nonlinear updates leave attitude errors larger than P says, and the filter puts part of them into the
//! bias, which is then forgotten only at the bias-observability time scale. Hence the evaluation starts
//! at 250 s. The 3-dof attitude NEES is within ~20 % throughout.

use crate::estimation_support;

use adcs_core::Real;
use adcs_core::estimation::mekf::{self, MEKF_MAX_VECTORS, MekfConfig, MekfInput, MekfParams};
use adcs_core::estimation::observation::{VectorObservation, error_vector_b};
use adcs_core::estimation::triad;
use adcs_core::math::propagate::exp_rotation;
use estimation_support as sup;
use nalgebra::{Matrix6, UnitQuaternion, Vector3, Vector6};

const DT: f64 = 0.1;
const UPDATE_EVERY: usize = 10; // 1 Hz vector updates
const SIGMA_MAG: f64 = 100.0 / 30_000.0;
const SIGMA_SUN: f64 = 0.017_453_292_519_943_295;
const ARW: f64 = 0.15 * 0.017_453_292_519_943_295 / 60.0;
const RRW: f64 = 1e-6;
const ORBIT_S: f64 = 5400.0;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn omega_true(t: f64) -> Vector3<f64> {
    let tau = std::f64::consts::TAU;
    Vector3::new(
        0.3 * (tau * t / 300.0).sin(),
        0.2,
        -0.25 * (tau * t / 450.0).cos(),
    ) * deg(1.0)
}

fn params<T: Real>() -> MekfParams<T> {
    MekfParams {
        dt_s: T::lit(DT),
        arw_rad_sqrt_s: T::lit(ARW),
        rrw_rad_s_sqrt_s: T::lit(RRW),
        p0_att_rad: T::lit(deg(30.0) / 3f64.sqrt()),
        p0_bias_rad_s: T::lit(deg(0.1)),
        gate_nis: T::lit(-2.0 * (1e-4f64).ln()), // p = 0.9999 for 2 dof: 18.42
        max_cov_trace: T::lit(2.0),
        max_bias_rad_s: T::lit(deg(1.0)),
        gyro_range_rad_s: T::lit(5.0),
        max_consecutive_rejections: 5,
    }
}

/// One sample of a run: time, attitude error, bias error, covariance (all f64).
struct Sample {
    t: f64,
    e: Vector6<f64>,
    p: Matrix6<f64>,
}

struct RunOptions {
    duration_s: f64,
    initial_att_err_b: Vector3<f64>,
    initial_bias_b: Vector3<f64>,
    /// Fraction of magnetometer samples replaced by a 30°-off outlier.
    outlier_fraction: f64,
    /// Time at which the covariance is corrupted (divergence test).
    corrupt_at_s: Option<f64>,
}

#[derive(Default)]
struct RunStats {
    injected_outliers: u32,
    rejected: u32,
    resets: u32,
    reinflations: u32,
}

/// Runs truth and filter together; `on_sample` sees every 1 Hz post-update sample.
fn run<T: Real>(seed: u64, opt: &RunOptions, mut on_sample: impl FnMut(&Sample)) -> RunStats {
    let mut rng = sup::rng(seed);
    let cfg = MekfConfig::new(params::<T>()).unwrap();
    let mut q_true = sup::random_quat(&mut rng);
    let mut beta = opt.initial_bias_b;
    let mut state = mekf::MekfState::<T>::default();
    let q0 = q_true * exp_rotation(&(-opt.initial_att_err_b));
    mekf::initialize(&cfg, &mut state, &q0.cast::<T>());
    let tcfg = triad::TriadConfig::new(T::lit(deg(5.0)), T::lit(1e-9)).unwrap();
    let steps = (opt.duration_s / DT).round() as usize;
    let mut stats = RunStats::default();
    let sun = sup::sun_i();
    for k in 0..steps {
        let t0 = k as f64 * DT;
        let w = omega_true(t0);
        let gyro = w + beta + sup::gauss3(&mut rng) * (ARW / DT.sqrt());
        q_true *= exp_rotation(&(w * DT));
        beta += sup::gauss3(&mut rng) * (RRW * DT.sqrt());
        let t1 = t0 + DT;
        let mut input = MekfInput::<T> {
            gyro_b: Some(gyro.cast()),
            vectors: [None; MEKF_MAX_VECTORS],
            fallback_q_ib: None,
        };
        let update = (k + 1) % UPDATE_EVERY == 0;
        if update {
            let mag = sup::field_dir_i(t1, ORBIT_S);
            let mut om = sup::observe(&q_true, &mag, SIGMA_MAG, &mut rng);
            if sup::uniform(&mut rng, 0.0, 1.0) < opt.outlier_fraction {
                let axis = sup::random_unit(&mut rng).cross(&om.body_b).normalize();
                om.body_b = exp_rotation(&(axis * deg(30.0))) * om.body_b;
                stats.injected_outliers += 1;
            }
            let os = sup::observe(&q_true, &sun, SIGMA_SUN, &mut rng);
            let (om, os) = (cast_obs::<T>(&om), cast_obs::<T>(&os));
            input.vectors[0] = Some(om);
            input.vectors[1] = Some(os);
            // The caller's fallback for a reset: TRIAD of the same vectors.
            input.fallback_q_ib = triad::step(&tcfg, &Some(om), &Some(os))
                .solution
                .map(|s| s.q_ib);
        }
        if let Some(tc) = opt.corrupt_at_s
            && (t1 - tc).abs() < DT / 2.0
        {
            state.p *= T::lit(1e12);
        }
        let out = mekf::step(&cfg, &mut state, &input);
        stats.rejected += u32::from(out.status.rejected);
        stats.resets += u32::from(out.status.reset);
        stats.reinflations += u32::from(out.status.reinflated);
        if update {
            let [w, x, y, z] = adcs_core::math::quat::to_wxyz(&state.q_ib).map(|c| c.to_f64());
            let q_est = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
            let de = error_vector_b(&q_est, &q_true);
            let db = beta - state.bias_b.map(|x| x.to_f64());
            let mut e = Vector6::zeros();
            e.fixed_rows_mut::<3>(0).copy_from(&de);
            e.fixed_rows_mut::<3>(3).copy_from(&db);
            on_sample(&Sample {
                t: t1,
                e,
                p: state.p.map(|x| x.to_f64()),
            });
        }
    }
    stats
}

fn cast_obs<T: Real>(o: &VectorObservation<f64>) -> VectorObservation<T> {
    VectorObservation {
        body_b: o.body_b.cast(),
        reference_i: o.reference_i.cast(),
        sigma_rad: T::lit(o.sigma_rad),
    }
}

fn nees(e: &Vector6<f64>, p: &Matrix6<f64>, dof: usize) -> f64 {
    if dof == 6 {
        (e.transpose() * p.try_inverse().expect("P invertible") * e).x
    } else {
        let a = p.fixed_view::<3, 3>(0, 0).into_owned();
        let ea = e.fixed_rows::<3>(0).into_owned();
        (ea.transpose() * a.try_inverse().expect("P_att invertible") * ea).x
    }
}

fn convergence<T: Real>(label: &str) {
    // Exactly 30° about a fixed oblique axis, bias 0.1 °/s on every axis, estimate starting at zero bias.
    let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
    let opt = RunOptions {
        duration_s: 600.0,
        initial_att_err_b: axis * deg(30.0),
        initial_bias_b: Vector3::repeat(deg(0.1)),
        outlier_fraction: 0.0,
        corrupt_at_s: None,
    };
    let mut worst_after_60 = 0.0_f64;
    let mut last = None;
    let mut below_1deg_at = None;
    let stats = run::<T>(11, &opt, |s| {
        let att = s.e.fixed_rows::<3>(0).norm();
        if att < deg(1.0) && below_1deg_at.is_none() {
            below_1deg_at = Some(s.t);
        }
        if s.t >= 60.0 {
            worst_after_60 = worst_after_60.max(att);
        }
        last = Some((s.e, s.p));
    });
    let (e, p) = last.unwrap();
    let db = e.fixed_rows::<3>(3);
    let sb = Vector3::new(p.m44.sqrt(), p.m55.sqrt(), p.m66.sqrt());
    println!(
        "{label}: first below 1° at {below_1deg_at:?} s, re-inflations {}, rejections {}",
        stats.reinflations, stats.rejected
    );
    println!(
        "{label}: worst attitude error after 60 s {:.3}°, final bias error {:?} °/s, predicted σ {:?} °/s",
        worst_after_60.to_degrees(),
        db.map(f64::to_degrees).as_slice(),
        sb.map(f64::to_degrees).as_slice()
    );
    // Converged: within 1° from 60 s on (the steady state is ~0.05°, see the steady-state figure).
    assert!(
        worst_after_60 < deg(1.0),
        "{label}: {}",
        worst_after_60.to_degrees()
    );
    // Bias of 0.1 °/s estimated to 5 % (0.005 °/s) per axis after 600 s, and within 4σ of the filter's own
    // prediction.
    for k in 0..3 {
        assert!(
            db[k].abs() < deg(0.005),
            "{label}: bias axis {k} {}",
            db[k].to_degrees()
        );
        assert!(
            db[k].abs() < 4.0 * sb[k],
            "{label}: bias axis {k} beyond 4σ"
        );
    }
}

#[test]
fn converges_from_30_degrees_and_estimates_bias_f64() {
    convergence::<f64>("f64");
}

#[test]
fn converges_from_30_degrees_and_estimates_bias_f32() {
    convergence::<f32>("f32");
}

struct NeesResult {
    frac_inside: [f64; 2],
    mean_over_time: [f64; 2],
    rms_att_deg: Vector3<f64>,
    pred_att_deg: Vector3<f64>,
    rejected: u32,
    reinflations: u32,
}

/// N runs of `duration_s`; NEES evaluated every 10 s from 100 s; steady-state statistics from
/// `steady_from_s` on.
fn nees_mc<T: Real>(
    n_runs: usize,
    duration_s: f64,
    eval_from_s: f64,
    steady_from_s: f64,
    seed0: u64,
) -> NeesResult {
    let first = eval_from_s.round() as i64;
    let n_eval = ((duration_s - eval_from_s) / 10.0).floor() as usize + 1;
    let mut sums = vec![[0.0_f64; 2]; n_eval];
    let mut sq = Vector3::zeros();
    let mut pred = Vector3::zeros();
    let mut n_steady = 0usize;
    let mut rng = sup::rng(seed0);
    let (mut rejected, mut reinflations) = (0u32, 0u32);
    for i in 0..n_runs {
        let p = params::<f64>();
        let opt = RunOptions {
            duration_s,
            initial_att_err_b: sup::gauss3(&mut rng) * p.p0_att_rad,
            initial_bias_b: sup::gauss3(&mut rng) * p.p0_bias_rad_s,
            outlier_fraction: 0.0,
            corrupt_at_s: None,
        };
        let stats = run::<T>(seed0 + 1 + i as u64, &opt, |s| {
            let ts = s.t.round() as i64;
            if ts >= first && ts % 10 == 0 {
                let j = ((ts - first) / 10) as usize;
                if let Some(slot) = sums.get_mut(j) {
                    slot[0] += nees(&s.e, &s.p, 6);
                    slot[1] += nees(&s.e, &s.p, 3);
                }
            }
            if s.t >= steady_from_s {
                let a = s.e.fixed_rows::<3>(0);
                sq += a.component_mul(&a);
                pred += Vector3::new(s.p.m11, s.p.m22, s.p.m33);
                n_steady += 1;
            }
        });
        assert_eq!(stats.resets, 0, "run {i} reset");
        rejected += stats.rejected;
        reinflations += stats.reinflations;
        if stats.reinflations > 0 && std::env::var("NEES_TRACE").is_ok() {
            println!(
                "run {i}: {} re-inflations, {} rejections",
                stats.reinflations, stats.rejected
            );
        }
    }
    if std::env::var("NEES_TRACE").is_ok() {
        for (j, s) in sums.iter().enumerate() {
            println!(
                "t={} nees6={:.2} nees3={:.2}",
                first + 10 * j as i64,
                s[0] / n_runs as f64,
                s[1] / n_runs as f64
            );
        }
    }
    let mut frac_inside = [0.0; 2];
    let mut mean_over_time = [0.0; 2];
    for (d, dof) in [6usize, 3].iter().enumerate() {
        let (lo, hi) = sup::chi2_interval_95((n_runs * dof) as f64);
        let inside = sums.iter().filter(|s| s[d] >= lo && s[d] <= hi).count();
        frac_inside[d] = inside as f64 / n_eval as f64;
        mean_over_time[d] =
            sums.iter().map(|s| s[d]).sum::<f64>() / (n_eval * n_runs) as f64 / *dof as f64;
    }
    let ns = n_steady as f64;
    NeesResult {
        frac_inside,
        mean_over_time,
        rms_att_deg: (sq / ns).map(|x| x.sqrt().to_degrees()),
        pred_att_deg: (pred / ns).map(|x| x.sqrt().to_degrees()),
        rejected,
        reinflations,
    }
}

fn report(label: &str, r: &NeesResult) {
    println!(
        "{label}: fraction of times in the 95% band: 6-dof {:.2}, 3-dof {:.2}; mean NEES/dof 6-dof {:.3}, 3-dof {:.3}",
        r.frac_inside[0], r.frac_inside[1], r.mean_over_time[0], r.mean_over_time[1]
    );
    println!(
        "{label}: steady-state attitude error 1σ per body axis {:.4?} deg (filter's own σ {:.4?} deg)",
        r.rms_att_deg.as_slice(),
        r.pred_att_deg.as_slice()
    );
    println!(
        "{label}: gate rejections {}, re-inflations {}",
        r.rejected, r.reinflations
    );
}

#[test]
fn nees_consistent_f64() {
    let r = nees_mc::<f64>(30, 600.0, 250.0, 300.0, 1000);
    report("f64 (30 runs × 600 s)", &r);
    for d in 0..2 {
        assert!(r.frac_inside[d] >= 0.9, "{}", r.frac_inside[d]);
        assert!((r.mean_over_time[d] - 1.0).abs() < 0.10);
    }
}

#[test]
fn nees_consistent_f32() {
    let r = nees_mc::<f32>(30, 600.0, 250.0, 300.0, 2000);
    report("f32 (30 runs × 600 s)", &r);
    for d in 0..2 {
        assert!(r.frac_inside[d] >= 0.8, "{}", r.frac_inside[d]);
        assert!((r.mean_over_time[d] - 1.0).abs() < 0.15);
    }
}

/// The figure for the README: 200 runs × 3000 s, steady state from 600 s. Ignored in the debug run
/// (about a minute in debug); run it in release:
/// `cargo test --release -p adcs-validation --test validation estimation_mekf:: -- --ignored --nocapture`.
#[test]
#[ignore = "long Monte Carlo (200 runs × 3000 s); run in release, see doc comment"]
fn steady_state_error_figure() {
    for (label, r) in [
        (
            "f64 (200 runs × 3000 s)",
            nees_mc::<f64>(200, 3000.0, 600.0, 600.0, 5000),
        ),
        (
            "f32 (200 runs × 3000 s)",
            nees_mc::<f32>(200, 3000.0, 600.0, 600.0, 6000),
        ),
    ] {
        report(label, &r);
        for d in 0..2 {
            assert!(r.frac_inside[d] >= 0.8, "{}", r.frac_inside[d]);
            assert!((r.mean_over_time[d] - 1.0).abs() < 0.15);
        }
        // The README's figure, 0.063° 1σ per axis, within 8 % on every axis, and the filter's own σ
        // within 5 %. The runs are seeded, so the figures repeat exactly; the margins are the Monte
        // Carlo spread a change in the random draws brings: the f64 and f32 campaigns draw from
        // different seeds, and their errors differ by up to 5.5 % on one axis (their own σ by 2 %),
        // while the error and the filter's own σ of one campaign agree within 2.5 %.
        for axis in 0..3 {
            let (got, own) = (r.rms_att_deg[axis], r.pred_att_deg[axis]);
            assert!(
                (got / STEADY_STATE_SIGMA_DEG - 1.0).abs() < 0.08,
                "{label} axis {axis}: {got} deg vs {STEADY_STATE_SIGMA_DEG}"
            );
            assert!(
                (got / own - 1.0).abs() < 0.05,
                "{label} axis {axis}: {got} deg vs the filter's own {own}"
            );
        }
    }
}

/// The steady-state 1σ attitude error per axis the README quotes for this sensor set, degrees.
const STEADY_STATE_SIGMA_DEG: f64 = 0.063;

fn outliers<T: Real>(label: &str) {
    let opt = RunOptions {
        duration_s: 400.0,
        initial_att_err_b: Vector3::new(0.01, -0.01, 0.02),
        initial_bias_b: Vector3::repeat(deg(0.1)),
        outlier_fraction: 0.05,
        corrupt_at_s: None,
    };
    let mut worst = 0.0_f64;
    let stats = run::<T>(77, &opt, |s| {
        if s.t > 100.0 {
            worst = worst.max(s.e.fixed_rows::<3>(0).norm());
        }
    });
    println!(
        "{label}: injected {} 30° magnetometer outliers, rejected {}, worst error after 100 s {:.3}°",
        stats.injected_outliers,
        stats.rejected,
        worst.to_degrees()
    );
    assert!(stats.injected_outliers >= 10);
    // Every 30° outlier is rejected (NIS ~ 1e5 against a gate of 18.4); at p = 0.9999 about 0.08 good
    // samples of the 800 may be rejected too.
    assert!(
        stats.rejected >= stats.injected_outliers && stats.rejected <= stats.injected_outliers + 3
    );
    assert!(worst < deg(0.5));
}

#[test]
fn outliers_gated_f64() {
    outliers::<f64>("f64");
}

#[test]
fn outliers_gated_f32() {
    outliers::<f32>("f32");
}

#[test]
fn divergence_resets_from_triad_and_reconverges() {
    let opt = RunOptions {
        duration_s: 300.0,
        initial_att_err_b: Vector3::new(0.01, -0.01, 0.02),
        initial_bias_b: Vector3::repeat(deg(0.1)),
        outlier_fraction: 0.0,
        corrupt_at_s: Some(150.0),
    };
    let mut final_err = 0.0;
    let stats = run::<f32>(5, &opt, |s| final_err = s.e.fixed_rows::<3>(0).norm());
    println!(
        "resets {}, final error {:.3}°",
        stats.resets,
        f64::to_degrees(final_err)
    );
    assert_eq!(stats.resets, 1);
    // Re-initialized from TRIAD (≈ 1° error) with P₀ and zero bias; 150 s later back to a fraction of a
    // degree.
    assert!(final_err < deg(0.5));
}
