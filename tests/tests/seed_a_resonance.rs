//! Seed A resonances (DIGEST A.8, Part E claims 12 and 13): Table 5's counts, and a passive run whose
//! longitudinal spin decays through the critical value of (A-u10) for the relation `λ = 0` excited by a
//! lateral centre-of-mass offset (direct, `d = 1`: the classical roll resonance `p = ω_a/√(1 − J_x/J_n)`),
//! found by the passage detector.

use adcs_sim::analysis::resonance::{
    Cause, Precession, SatClass, active_relations, critical_spin_rad_s, omega_a_rad_s,
};
use adcs_sim::analysis::resonance_detect::{
    DetectorConfig, SpinDecayRun, find_passages, window_stats,
};
use adcs_sim::torques::aero_box::{BoxAero, C0_SEED_A};
use nalgebra::Vector3;

fn counts(present: &[Cause], class: SatClass) -> (usize, usize) {
    let a = active_relations(present, class);
    let d = a
        .iter()
        .filter(|r| r.precession == Precession::Direct)
        .count();
    (d, a.len() - d)
}

#[test]
fn table_5_counts_of_the_paper() {
    // DIGEST A.8: 19 / 7 relations; shape only 7 / 3 for 6U, 5 / 1 for 1U–3U (with 3/5 → 3/4).
    assert_eq!(counts(&Cause::ALL, SatClass::Square), (19, 7));
    assert_eq!(counts(&[Cause::Shape], SatClass::ThreeDifferent), (7, 3));
    assert_eq!(counts(&[Cause::Shape], SatClass::Square), (5, 1));
    // A lateral CoM offset alone on a 3U: λ = 0, ±1/5, ±1/3, ±2/5 direct, and 3/5, 2/3, 1, 2, 3 both.
    assert_eq!(counts(&[Cause::Yd], SatClass::Square), (12, 5));
}

/// The 3U of seed A (J = diag(0.005, 0.025, 0.025) kg·m², 0.1 × 0.1 × 0.3 m) with its centre of pressure
/// 2 cm behind the centre of mass and 0.5 mm to the side (the asymmetry `y_d`).
pub fn passage_run() -> (SpinDecayRun, f64) {
    let dx_m = 0.02;
    let aero = BoxAero::square(0.01, 3.0, C0_SEED_A, Vector3::new(-dx_m, 5e-4, 0.0)).unwrap();
    let (altitude_m, density) = (300e3, 1e-9);
    let v = (adcs_sim::dynamics::EARTH_MU_M3_S2 / (adcs_sim::orbit::R_EARTH_M + altitude_m)).sqrt();
    let q_pa = 0.5 * density * v * v;
    // Small angle of attack: S̃ → 1, so the linear stiffness factor is 1, not the paper's m_nk.
    let omega_a = omega_a_rad_s(C0_SEED_A, 0.01, q_pa, dx_m, 0.025, 1.0).unwrap();
    let p_cr = critical_spin_rad_s(0.0, Precession::Direct, 0.2, omega_a)
        .unwrap()
        .unwrap();
    let run = SpinDecayRun {
        inertia_kgm2: [0.005, 0.025, 0.025],
        aero,
        density_kg_m3: density,
        altitude_m,
        spin0_rad_s: 2.0 * p_cr,
        spin_decay_s: 20_000.0,
        alpha0_rad: 0.0,
        duration_s: 28_000.0,
        dt_s: 1.0,
        sample_s: 2.0,
    };
    (run, p_cr)
}

/// Passages found in a run, with the detector settings of these tests: windows of 600 s (about four
/// angle-of-attack periods), a jump is twice the smallest maximum angle of the three windows before.
/// With `ADCS_SEED_A_WRITE=1`, the windows are also written to `docs/<csv>` for
/// `scripts/plot_seed_a_design.py`.
fn passages(
    run: &SpinDecayRun,
    csv: Option<(&str, f64)>,
) -> Vec<adcs_sim::analysis::resonance_detect::Passage> {
    let s = run.run().unwrap();
    let w = window_stats(&s.t_s, &s.alpha_rad, &s.phi_rad, &s.spin_rad_s, 600.0).unwrap();
    let cfg = DetectorConfig::new(600.0, 2.0, 3, 0.1_f64.to_radians()).unwrap();
    let p = find_passages(&w, &cfg);
    if let (Some((name, p_cr)), Ok("1")) = (csv, std::env::var("ADCS_SEED_A_WRITE").as_deref()) {
        let mut out = String::from(
            "t_s,spin_over_p_cr,amplitude_deg,swing_deg,omega_tilde_rad_s,lambda_rad_s,passage\n",
        );
        for x in &w {
            let hit = p.iter().any(|q| q.t_s == x.t_mid_s);
            out += &format!(
                "{:.1},{:.6},{:.6},{:.6},{:.6},{:.6},{}\n",
                x.t_mid_s,
                x.spin_rad_s / p_cr,
                x.amplitude_rad.to_degrees(),
                x.swing_rad.to_degrees(),
                x.omega_tilde_rad_s,
                x.lambda_rad_s,
                u8::from(hit)
            );
        }
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../docs")
            .join(name);
        std::fs::write(path, out).unwrap();
    }
    p
}

#[test]
fn spin_decay_through_the_roll_resonance_is_detected_at_the_predicted_spin() {
    // The spin decays from 2 p_cr to 0.43 p_cr (τ = 20 000 s); the angle of attack jumps from about 4° to
    // about 15° once, in the window where the spin crosses p_cr. Tolerance 10 %: the window-mean spin over
    // 600 s, and the spin itself is pulled by the offset torque during the passage (it moves by up to 20 %
    // from one window to the next there).
    let (run, p_cr) = passage_run();
    let p = passages(&run, Some(("seed_a_resonance.csv", p_cr)));
    println!("{p:?}, p_cr {p_cr} rad/s");
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(
        (p[0].spin_rad_s / p_cr - 1.0).abs() < 0.1,
        "passage at {} p_cr",
        p[0].spin_rad_s / p_cr
    );
    assert!(p[0].amplitude_after_rad > 2.5 * p[0].amplitude_before_rad);
}

#[test]
fn no_passage_without_the_lateral_offset() {
    // The same spin history, centre of pressure on the axis, released at 1.5° angle of attack: the free
    // oscillation stays bounded and nothing is detected.
    let (mut run, _) = passage_run();
    run.aero.r_cp_b_m.y = 0.0;
    run.alpha0_rad = 1.5_f64.to_radians();
    let p = passages(&run, None);
    assert!(p.is_empty(), "{p:?}");
}
