//! Seed A's energy-optimal Fourier program (18) (DIGEST A.12, claim 9) flown in the closed loop: the
//! m = 6 program of `docs/seed_a_fourier_programs.csv` in `scenarios/reorientation-3u-fourier.toml`
//! (`fsw.program = "fourier"`, `adcs_sim::fsw_program`: program feed-forward, the on-board model's
//! trajectory as reference, quaternion PD feedback), against the quintic program (the built-in
//! re-planned inverse dynamics, `fsw.program = "quintic"`) on the same manoeuvre (10a) → (10b), the same
//! satellite, orbit, sensors, MEKF and truth disturbances (gravity gradient, NRLMSISE-00 drag torque),
//! and against the optimiser's own open-loop evaluation of the program.
//!
//! With `ADCS_SEED_A_FOURIER_WRITE=1` the test also writes `docs/seed_a_fourier_flown.csv` (Φ to the
//! target and |M| against time: planned, flown with the MEKF and with perfect knowledge, the quintic
//! with the MEKF), plotted by `scripts/plot_seed_a_fourier.py`.

use adcs_sim::analysis::fourier_optimal::FourierEvaluator;
use adcs_sim::fsw_program::{ReorientationFlight, fly_reorientation, onboard_problem};
use adcs_sim::run::RunOptions;
use adcs_sim::scenario::{FswProgram, Knowledge, Scenario, Source};
use std::fmt::Write as _;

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

/// Φ to the target (deg) and |commanded torque| (N·m) of a flight at each logged sample.
fn phi_and_torque(sc: &Scenario, f: &ReorientationFlight) -> Vec<(f64, f64, f64)> {
    let t = sc.fsw.target_q_ob_wxyz.unwrap();
    let target = adcs_core::math::quat::from_wxyz(t[0], t[1], t[2], t[3]).unwrap();
    let s = &f.run.series;
    (0..s.t_s.len())
        .map(|k| {
            let q_io =
                adcs_core::app::trajectory_frame(&s.r_i_m[k].into(), &s.v_i_m_s[k].into()).unwrap();
            let q = s.q_ib[k];
            let q_ib = adcs_core::math::quat::from_wxyz(q[0], q[1], q[2], q[3]).unwrap();
            let phi = adcs_core::math::quat::phi(&target, &(q_io.inverse() * q_ib));
            let m = adcs_sim::nalgebra::Vector3::from(s.torque_cmd_b_nm[k]).norm();
            (s.t_s[k], phi.to_degrees(), m)
        })
        .collect()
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

    if std::env::var("ADCS_SEED_A_FOURIER_WRITE").is_ok_and(|v| v == "1") {
        let ev = FourierEvaluator::new(&onboard_problem(&sc).unwrap()).unwrap();
        let (_, tr) = ev.trajectory(&sc.fsw.fourier_coefficients_nm).unwrap();
        let target = ev.problem().qk_ob;
        let mut csv = String::from(
            "t_s,phi_planned_deg,m_planned_nm,phi_fourier_mekf_deg,m_fourier_mekf_nm,\
             phi_fourier_perfect_deg,m_fourier_perfect_nm,phi_quintic_mekf_deg,m_quintic_mekf_nm\n",
        );
        let (a, b, c) = (
            phi_and_torque(&sc, &fourier),
            phi_and_torque(&sc, &fourier_p),
            phi_and_torque(&sc, &quintic),
        );
        for ((x, y), z) in a.iter().zip(&b).zip(&c) {
            // The plan at the same time (its steps are 0.5 s, the log's 2 Hz samples fall on them).
            let k = ((x.0 / ev.problem().dt_s).round() as usize).min(tr.t_s.len() - 1);
            let q = tr.q_ob_wxyz[k];
            let q = adcs_core::math::quat::from_wxyz(q[0], q[1], q[2], q[3]).unwrap();
            let (phi_p, m_p) = if x.0 <= ev.problem().duration_s {
                (
                    adcs_core::math::quat::phi(&target, &q).to_degrees(),
                    tr.torque_b_nm[k].norm(),
                )
            } else {
                (0.0, 0.0)
            };
            writeln!(
                csv,
                "{},{phi_p:e},{m_p:e},{:e},{:e},{:e},{:e},{:e},{:e}",
                x.0, x.1, x.2, y.1, y.2, z.1, z.2
            )
            .unwrap();
        }
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../docs/seed_a_fourier_flown.csv");
        std::fs::write(path, csv).unwrap();
    }
}
