//! Seed A's identification of the on-board model from telemetry (DIGEST A.13, Part E claim 11,
//! SamSat-QB50): `scenarios/passive-aero-3u-stabiliser.toml` (a 3U with its deployable stabiliser out,
//! static margin 8 cm, magnetometer σ_b = 8 nT, angular-rate sensor σ_ω = 0.025°/s) is run in the closed
//! loop for seed A's 10 000 s, its MCAP is read back, and `b = [W, U, P, K]` with the static margin is
//! identified by differential evolution + Levenberg–Marquardt and scored against the truth of the run.
//!
//! Release only (`cargo test --release -p adcs-validation --test seed_a_identification -- --ignored`):
//! the 10 000 s run and the identification take seconds in release, minutes in debug. The Monte Carlo
//! over noise seeds is `scripts/seed_a_identification.sh` (its table is in docs/seed-a-identification.md).

use adcs_sim::analysis::identification::{Observables, covariance_at};
use adcs_sim::analysis::identification_study::{Scored, config_for, identify_scored, truth_for};
use adcs_sim::log::{Telemetry, read_telemetry};
use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use std::path::Path;

fn scenario() -> Scenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/passive-aero-3u-stabiliser.toml");
    Scenario::load(&Source::from_path(&path).unwrap()).unwrap()
}

/// Runs the scenario with `seed` and reads its log back.
fn telemetry(sc: &Scenario, seed: u64) -> Telemetry {
    let dir = std::env::temp_dir().join(format!("adcs-ident-{}-{seed}", std::process::id()));
    let path = dir.join("run.mcap");
    run(
        sc,
        &RunOptions {
            out: Some(path.clone()),
            seed: Some(seed),
            ..RunOptions::default()
        },
    )
    .unwrap();
    let tel = read_telemetry(&path).unwrap();
    std::fs::remove_dir_all(dir).ok();
    tel
}

fn identify(sc: &Scenario, tel: &Telemetry, obs: Observables) -> Scored {
    let truth = truth_for(sc, tel).unwrap();
    let cfg = config_for(sc, obs).unwrap();
    let s = identify_scored(tel, &cfg, &truth).unwrap();
    eprintln!(
        "{obs:?}: group errors W U P K = {:?}, static margin {:.6} m (truth {:.6} m, relative error \
         {:.2e}, 1-sigma {:.2e}), weighted rms {:.3}, {:.1} s",
        s.group_errors,
        s.result.static_margin_m,
        s.static_margin_truth_m,
        s.static_margin_error,
        s.static_margin_rel_sigma,
        s.result.rms_weighted_residual,
        s.wall_s
    );
    s
}

/// Magnetometer alone over 10 000 s recovers the static margin and every group, and the angular-rate
/// sensor alone is far less informative.
///
/// Tolerances. The model is the truth's own (same torques, logged orbit, field and density), so only the
/// 8 nT noise limits the estimate: the covariance gives a static-margin 1σ of about 1e-5 (relative). The
/// test asks for the static margin within 5σ of the estimate's own covariance and within 0.1 % of
/// truth, each group W, U, P, K within 0.1 %, and a weighted residual RMS within 5 % of 1 (the model fits
/// the log down to the sensor noise; a wrong basin leaves hundreds of σ and errors of order 1).
/// The gyro-alone covariance at the truth must give a static-margin 1σ at least 100 times the
/// magnetometer's (seed A: "ineffective").
#[test]
#[ignore = "release: a 10 000 s closed-loop run and its identification"]
fn magnetometer_identifies_the_static_margin_and_the_gyro_alone_does_not() {
    let sc = scenario();
    let tel = telemetry(&sc, sc.seed);
    assert!(tel.len() >= 9_990, "{} samples", tel.len());
    let s = identify(&sc, &tel, Observables::Magnetometer);
    assert!(
        (s.result.rms_weighted_residual - 1.0).abs() < 0.05,
        "rms {}",
        s.result.rms_weighted_residual
    );
    assert!(s.static_margin_error < 1e-3, "{}", s.static_margin_error);
    assert!(
        s.static_margin_error < 5.0 * s.static_margin_rel_sigma,
        "error {} vs sigma {}",
        s.static_margin_error,
        s.static_margin_rel_sigma
    );
    for (g, e) in ["W", "U", "P", "K"].iter().zip(s.group_errors) {
        assert!(e < 1e-3, "{g}: {e}");
    }
    let gyro_cfg = config_for(&sc, Observables::Gyro).unwrap();
    let (_, sigma_l_gyro) = covariance_at(&tel, &gyro_cfg, &s.truth).unwrap();
    let rel_gyro = sigma_l_gyro / s.static_margin_truth_m;
    eprintln!(
        "static margin 1-sigma: magnetometer {:.3e}, gyro alone {rel_gyro:.3e} (relative)",
        s.static_margin_rel_sigma
    );
    assert!(
        rel_gyro > 100.0 * s.static_margin_rel_sigma,
        "gyro {rel_gyro} vs magnetometer {}",
        s.static_margin_rel_sigma
    );
}
