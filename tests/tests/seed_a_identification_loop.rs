//! Seed A's adaptive loop closed (DIGEST A.13 with A.12): the seed A 3U of
//! `scenarios/reorientation-3u-fourier.toml` starts with a wrong on-board model, its passive telemetry
//! is identified, the identified model goes into the flight configuration, the Fourier program is
//! re-planned with it, and the reorientation flown in the closed loop improves on the one planned and
//! flown with the wrong model (`adcs_sim::analysis::flight_model`).
//!
//! The wrong model (stated): `J = (0.005, 0.020, 0.017)` kg·m² against the truth's (0.005, 0.025, 0.025)
//! (J_y −20 %, J_z −32 %; `J_x` right: the attitude motion does not observe the scale) and the centre of
//! pressure (−0.03, 0, 0) m against the truth's (−0.01, 0.002, 0.003) m. The passive phase: 3000 s of
//! the same satellite with no flight software from 0.3, 0.1, −0.15 °/s, the scenario's magnetometer
//! (100 nT per axis), 2 Hz log. Release only (about 25 s, most of it the identification):
//! `scripts/seed_a_identification.sh --loop` prints the same.

use adcs_sim::analysis::flight_model::{
    FlightModel, ReplanSettings, identified_flight_model, passive_phase, replan_fourier,
    update_flight_model,
};
use adcs_sim::analysis::identification::{Observables, identify};
use adcs_sim::analysis::identification_study::config_for;
use adcs_sim::fsw_program::{ReorientationFlight, fly_reorientation};
use adcs_sim::log::read_telemetry;
use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Knowledge, Scenario, Source};

fn scenario() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/reorientation-3u-fourier.toml"
    );
    Scenario::load(&Source::from_path(path.as_ref()).unwrap()).unwrap()
}

fn show(label: &str, f: &ReorientationFlight) {
    println!(
        "{label:34} E(0..t_k) {:.4e} N·m·s  Φ(t_k) {:.4}°  |ω_rel(t_k)| {:.2e}°/s  Φ(end) {:.4}°  \
         max tracking error {:.4}°",
        f.energy_nms,
        f.phi_tk_deg,
        f.omega_rel_tk_deg_s,
        f.phi_end_deg,
        f.tracking_error_max_deg.unwrap_or(f64::NAN)
    );
}

#[test]
#[ignore = "release: a 3000 s passive run, its identification and two re-plans"]
fn identified_model_improves_the_replanned_reorientation() {
    let truth = scenario();
    let wrong = update_flight_model(
        &truth,
        &FlightModel {
            inertia_kgm2: [0.005, 0.020, 0.017],
            cop_offset_b_m: [-0.03, 0.0, 0.0],
        },
    );
    let t0 = std::time::Instant::now();
    let (planned_wrong, e_wrong) = replan_fourier(&wrong, &ReplanSettings::default()).unwrap();
    println!(
        "re-planned on the wrong model: Φ {:.3e}° E {:.4e} ({:.1} s)",
        e_wrong.phi_rad.to_degrees(),
        e_wrong.energy_nms,
        t0.elapsed().as_secs_f64()
    );

    // Passive phase of the wrong-model satellite (the truth flies), identified with the flight
    // configuration's design values.
    let passive = passive_phase(&wrong, 3000.0, [0.3, 0.1, -0.15]);
    let dir = std::env::temp_dir().join(format!("adcs-ident-loop-{}", std::process::id()));
    let path = dir.join("passive.mcap");
    run(
        &passive,
        &RunOptions {
            out: Some(path.clone()),
            ..RunOptions::default()
        },
    )
    .unwrap();
    let tel = read_telemetry(&path).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let cfg = config_for(&passive, Observables::Magnetometer).unwrap();
    let t1 = std::time::Instant::now();
    let id = identify(&tel, &cfg).unwrap();
    let model = identified_flight_model(&id.estimate, &cfg);
    println!(
        "identified in {:.1} s: J {:?} kg·m², r_d {:?} m, weighted rms {:.3}",
        t1.elapsed().as_secs_f64(),
        model.inertia_kgm2,
        model.cop_offset_b_m,
        id.rms_weighted_residual
    );
    let updated = update_flight_model(&planned_wrong, &model);
    let (planned_id, e_id) = replan_fourier(&updated, &ReplanSettings::default()).unwrap();
    println!(
        "re-planned on the identified model: Φ {:.3e}° E {:.4e}",
        e_id.phi_rad.to_degrees(),
        e_id.energy_nms
    );
    let mut flown = Vec::new();
    for knowledge in [Knowledge::Perfect, Knowledge::Estimated] {
        let mut a = planned_wrong.clone();
        a.fsw.knowledge = knowledge;
        let mut b = planned_id.clone();
        b.fsw.knowledge = knowledge;
        let x = fly_reorientation(&a, &RunOptions::default()).unwrap();
        let y = fly_reorientation(&b, &RunOptions::default()).unwrap();
        show(&format!("{knowledge:?}, wrong model"), &x);
        show(&format!("{knowledge:?}, identified model"), &y);
        flown.push((x, y));
    }

    // Identification: the ratios and the static margin of the truth (J = 0.005, 0.025, 0.025 kg·m²,
    // x_d = −0.01 m) within 3 % and 10 % (measured 0.3 %, 1.3 %; 4.9 %): the 100 nT magnetometer over
    // 3000 s; the truth's NRLMSISE-00 density against the fit's, the residual RMS is above 1 (6.8).
    let j_true = [0.005, 0.025, 0.025];
    for (a, b) in model.inertia_kgm2.iter().zip(j_true) {
        assert!((a / b - 1.0).abs() < 0.03, "{:?}", model.inertia_kgm2);
    }
    assert!(
        (model.cop_offset_b_m[0] / -0.01 - 1.0).abs() < 0.1,
        "{:?}",
        model.cop_offset_b_m
    );
    // Both re-plans meet the terminal conditions in their own model (Newton tolerances).
    assert!(e_wrong.phi_rad.to_degrees() < 1e-3 && e_id.phi_rad.to_degrees() < 1e-3);
    // Perfect knowledge isolates the model's error. X: the program planned on the wrong model, flown,
    // misses (10b) at t_k by 0.284° with 42 % more energy than its plan (the feedback makes up the
    // model's error along the way, max tracking error 0.46°). Y: re-planned on the identified model,
    // 0.0069° with its plan's energy +0.8 %. Asserted: Y < X / 5 and Y < 0.05°; Y's energy within 5 % of
    // its plan, X's more than 20 % above its plan.
    let (x, y) = &flown[0];
    assert!(
        y.phi_tk_deg < 0.2 * x.phi_tk_deg && y.phi_tk_deg < 0.05,
        "{} vs {}",
        y.phi_tk_deg,
        x.phi_tk_deg
    );
    assert!(
        (y.energy_nms / e_id.energy_nms - 1.0).abs() < 0.05,
        "{}",
        y.energy_nms
    );
    assert!(x.energy_nms > 1.2 * e_wrong.energy_nms, "{}", x.energy_nms);
    assert!(y.tracking_error_max_deg.unwrap() < x.tracking_error_max_deg.unwrap());
    // MEKF knowledge (0.4° RMS): the knowledge error dominates Φ (X 0.283°, Y 0.203° at t_k); the
    // identified model still flies with less energy (measured 4.6 % less) and both end within 1.5°.
    let (x, y) = &flown[1];
    assert!(
        y.energy_nms < x.energy_nms,
        "{} vs {}",
        y.energy_nms,
        x.energy_nms
    );
    assert!(x.phi_tk_deg < 1.5 && y.phi_tk_deg < 1.5);
}
