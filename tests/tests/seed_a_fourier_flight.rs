//! Seed A's energy-optimal Fourier program (18) (DIGEST A.12, claim 9) flown in the closed loop: the
//! m = 6 program of `docs/seed_a_fourier_programs.csv` in `scenarios/reorientation-3u-fourier.toml`
//! (`fsw.program = "fourier"`, `adcs_sim::fsw_program`: program feed-forward, the on-board model's
//! trajectory as reference, quaternion PD feedback), against the quintic program (the built-in
//! re-planned inverse dynamics, `fsw.program = "quintic"`) on the same manoeuvre (10a) → (10b), the same
//! satellite, orbit, sensors, MEKF and truth disturbances (gravity gradient, NRLMSISE-00 drag torque),
//! and against the optimiser's own open-loop evaluation of the program.

use adcs_sim::analysis::fourier_optimal::FourierEvaluator;
use adcs_sim::fsw_program::{ReorientationFlight, fly_reorientation, onboard_problem};
use adcs_sim::run::RunOptions;
use adcs_sim::scenario::{FswProgram, Knowledge, Scenario, Source};

fn scenario() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/reorientation-3u-fourier.toml"
    );
    Scenario::load(&Source::from_path(path.as_ref()).unwrap()).unwrap()
}

fn show(label: &str, f: &ReorientationFlight) {
    println!(
        "{label:28} E(0..t_k) {:.4e} N·m·s (run {:.4e})  Φ(t_k) {:.4}°  |ω_rel(t_k)| {:.2e}°/s  Φ(end) {:.4}°  \
         max tracking error {:?}°  wall {:.2} s",
        f.energy_nms,
        f.energy_total_nms,
        f.phi_tk_deg,
        f.omega_rel_tk_deg_s,
        f.phi_end_deg,
        f.tracking_error_max_deg,
        f.run.summary.wall_s
    );
}

#[test]
fn fourier_program_flies_the_reorientation() {
    let sc = scenario();
    let opts = RunOptions::default();
    let planned = FourierEvaluator::new(&onboard_problem(&sc).unwrap())
        .unwrap()
        .evaluate(&sc.fsw.fourier_coefficients_nm)
        .unwrap();
    println!(
        "{:28} E {:.4e} N·m·s  Φ(t_k) {:.2e}°  |ω_rel(t_k)| {:.2e}°/s",
        "open loop (optimiser)",
        planned.energy_nms,
        planned.phi_rad.to_degrees(),
        planned.omega_end_rad_s.to_degrees()
    );
    let fourier = fly_reorientation(&sc, &opts).unwrap();
    show("fourier, MEKF", &fourier);
    let mut quintic_sc = sc.clone();
    quintic_sc.fsw.program = FswProgram::Quintic;
    let quintic = fly_reorientation(&quintic_sc, &opts).unwrap();
    show("quintic, MEKF", &quintic);
    let mut perfect = sc.clone();
    perfect.fsw.knowledge = Knowledge::Perfect;
    let fourier_p = fly_reorientation(&perfect, &opts).unwrap();
    show("fourier, perfect knowledge", &fourier_p);
    let mut quintic_p = perfect.clone();
    quintic_p.fsw.program = FswProgram::Quintic;
    let quintic_p = fly_reorientation(&quintic_p, &opts).unwrap();
    show("quintic, perfect knowledge", &quintic_p);

    // Perfect knowledge: the loop sees only the model's error (NRLMSISE-00 density against the
    // on-board ρ = 3e-12 kg/m³, the J2 orbit against the circular one). The flown program must keep the
    // optimiser's result: Φ(t_k) below 0.05° (measured 0.0015°; the optimiser's 1° tolerance is 20× this),
    // energy within 5 % of the open-loop 5.257e-4 N·m·s (measured +2.3 %), and at least 10 % below the
    // quintic program's in the same loop (measured 18.5 %).
    assert!(fourier_p.phi_tk_deg < 0.05, "{}", fourier_p.phi_tk_deg);
    assert!(
        (fourier_p.energy_nms / planned.energy_nms - 1.0).abs() < 0.05,
        "{} vs {}",
        fourier_p.energy_nms,
        planned.energy_nms
    );
    assert!(fourier_p.energy_nms < 0.9 * quintic_p.energy_nms);
    // MEKF knowledge (0.4° RMS here): the final Φ is bounded by the knowledge error, as the quintic's
    // (tests/tests/closed_loop.rs: < 3°): Φ(t_k) < 1.5° (measured 0.25°), Φ(end) < 3° (0.82°). The
    // feedback on the estimate's noise costs energy: within 35 % of the open-loop figure (measured
    // +27.9 %) and no more than 5 % above the quintic's in the same loop (measured −0.2 %).
    assert!(fourier.phi_tk_deg < 1.5, "{}", fourier.phi_tk_deg);
    assert!(fourier.phi_end_deg < 3.0, "{}", fourier.phi_end_deg);
    assert!(
        (fourier.energy_nms / planned.energy_nms - 1.0).abs() < 0.35,
        "{}",
        fourier.energy_nms
    );
    assert!(fourier.energy_nms < 1.05 * quintic.energy_nms);
    // Without the program the feedback alone cannot turn 119° in t_k within the tracking of a still
    // reference: a zero program fails (so the assertions above are about the program).
    let mut zero = perfect.clone();
    zero.fsw
        .fourier_coefficients_nm
        .iter_mut()
        .for_each(|x| *x = 0.0);
    let zero = fly_reorientation(&zero, &opts).unwrap();
    show("zero program, perfect", &zero);
    assert!(zero.phi_tk_deg > 100.0, "{}", zero.phi_tk_deg);
}
