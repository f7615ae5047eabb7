//! Seed B's periodic approximation (DIGEST B.7, claims 26 and 27): the frozen system (2′) on the first
//! revolution, the monodromy matrix of the variational equations against central differences of the flow,
//! the shooting on (11) from the run's initial attitude, the multipliers and `σ > 0` for laws (6)+(9) and
//! (6)+(10). The six-day sweep over every revolution is `#[ignore]` (release, scripts/test.sh).

use adcs_core::control::sun_pointing_seed_b::SeedBLaw;
use adcs_sim::analysis::families::seed_b_elements;
use adcs_sim::analysis::frozen_system::{FrozenRevolution, SeedBConfig};
use adcs_sim::analysis::monodromy::{monodromy_by_differences, multipliers, propagate};
use adcs_sim::analysis::shooting::{ShootingConfig, shoot};
use adcs_sim::orbit::MU_EARTH_M3_S2;
use adcs_sim::time::Epoch;
use nalgebra::Vector3;

fn first_revolution(law: SeedBLaw) -> FrozenRevolution {
    let (r, v) = seed_b_elements().to_state(MU_EARTH_M3_S2);
    let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    FrozenRevolution::new(&SeedBConfig::seed_b(law), &e, &r, &v).unwrap()
}

#[test]
fn shooting_converges_and_monodromy_matches_differences() {
    let mut sig = Vec::new();
    for law in [SeedBLaw::Law9, SeedBLaw::Law10] {
        let fr = first_revolution(law);
        // The run's initial attitude (DIGEST B.6) and zero rates.
        let q0 = fr.sun_attitude().unwrap();
        let o = shoot(&fr, &q0, &Vector3::zeros(), &ShootingConfig::default()).unwrap();
        eprintln!(
            "{law:?}: T {:.2} s, {} iterations, residual {:e} rad {:e} rad/s, rho {:.6}, sigma {:e} 1/s, |m| {:?}",
            o.period_s,
            o.iterations,
            o.residual_theta_rad,
            o.residual_omega_rad_s,
            o.rho,
            o.sigma_per_s,
            o.multipliers.map(|c| c.norm())
        );
        // Tolerance: ten times the stopping rule (1e-8 rad, 1e-11 rad/s): the residual is one more Newton
        // step's size plus one revolution's integration error.
        assert!(o.residual_theta_rad < 1e-7 && o.residual_omega_rad_s < 1e-10);
        // The boundary conditions hold on an independent integration of (2′) alone.
        let (qt, wt) = propagate(&fr, &o.q0_gb, &o.omega0_b, 0.0, fr.period_s).unwrap();
        assert!(qt.angle_to(&o.q0_gb) < 1e-7 && (wt - o.omega0_b).norm() < 1e-10);
        assert!(o.sigma_per_s > 0.0 && o.rho < 1.0);
        // Monodromy from the variational equations against central differences of the flow map. Steps
        // 1e-4 rad and 1e-7 rad/s: the adaptive integration of a revolution is reproducible only to ~1e-9
        // rad / 1e-12 rad/s between neighbouring initial states, so much smaller steps are noise-limited;
        // at these steps noise and the ε² truncation each stay near 1e-3 of a column. Compared in the
        // scaled coordinates (θ, Δω / 1e-4 rad/s), where all blocks are of order one.
        let fd = monodromy_by_differences(&fr, &o.q0_gb, &o.omega0_b, 1e-4, 1e-7).unwrap();
        let mut sc = nalgebra::Matrix6::<f64>::identity();
        for k in 3..6 {
            sc[(k, k)] = 1e4;
        }
        let (a, b) = (
            sc * o.monodromy * sc.try_inverse().unwrap(),
            sc * fd * sc.try_inverse().unwrap(),
        );
        let rel = (a - b).norm() / b.norm();
        let rho_fd = multipliers(&fd)[0].norm();
        eprintln!(
            "{law:?}: monodromy vs differences: relative {rel:e}, rho {} vs {rho_fd}",
            o.rho
        );
        // Tolerances: 3e-4 of the matrix, 1e-5 of ρ (a few times the discrepancy measured at these steps,
        // which shrinks as the steps grow from 1e-6 to 1e-4 rad: noise, not a modelling difference).
        assert!(rel < 3e-4, "{a} vs {b}");
        assert!((o.rho - rho_fd).abs() < 1e-5 * o.rho);
        sig.push(o.sigma_per_s);
    }
    eprintln!("sigma(10)/sigma(9) = {:.3}", sig[1] / sig[0]);
}
