//! Seed B's Sun angle ψ between the Sun direction and CZ₂ (the orbital angular momentum): 128.95° at
//! 05.05.2013 10:13:07 Moscow decree time (UTC+3) and minimum 1.75° near 25.06.2013 02:48:30
//! (DIGEST B.3, B.7, Part E item 22), within 0.2°. Measured: 128.844° and minimum 1.739° (6.2 h early).
//!
//! Orbit: seed B's elements (DIGEST B.3) in the true equator and equinox of date at the epoch (the node
//! longitude is "measured from the vernal equinox of date"), altitudes above R = 6378.137 km, argument of
//! latitude at epoch 0 (NOTE: not given by the paper; ψ depends on it only through short-period J2 terms,
//! < 0.01°), converted to GCRF and propagated with J2 (DOP853). Sun: the simulator's truth Sun
//! (environment::sun), GCRF.

use adcs_sim::environment::sun::sun_unit_gcrf;
use adcs_sim::frames::{EarthRotationModel, dcm_tod_from_gcrf, q_i_cz};
use adcs_sim::orbit::MU_EARTH_M3_S2;
use adcs_sim::orbit::integrator::Dop853;
use adcs_sim::orbit::kepler::KeplerElements;
use adcs_sim::orbit::propagator::{ForceModel, OrbitPropagator};
use adcs_sim::time::Epoch;
use nalgebra::Vector3;

fn psi_deg(p: &OrbitPropagator) -> f64 {
    let q = q_i_cz(&p.r_i_m(), &p.v_i_m_s()).unwrap();
    let z2 = q * Vector3::y();
    sun_unit_gcrf(&p.epoch())
        .dot(&z2)
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

#[test]
fn seed_b_sun_angle_at_epoch_and_minimum() {
    let epoch0 = Epoch::from_zone(2013, 5, 5, 10, 13, 7.0, 3.0);
    let k = KeplerElements::from_apsides(
        575.2e3,
        546.8e3,
        6_378_137.0,
        64.87_f64.to_radians(),
        -16.73_f64.to_radians(),
        -124.65_f64.to_radians(),
        0.0,
    );
    let (r_tod, v_tod) = k.to_state(MU_EARTH_M3_S2);
    let m = dcm_tod_from_gcrf(&epoch0, EarthRotationModel::PrecessionNutation).transpose();
    let mut p = OrbitPropagator::new(ForceModel::j2(), epoch0, m * r_tod, m * v_tod);
    let psi0 = psi_deg(&p);
    println!("psi at epoch: {psi0:.3}° (paper 128.95°)");
    assert!((psi0 - 128.95).abs() < 0.2, "{psi0}");

    // Propagate to half a day before the paper's minimum, then scan ±0.5 day every 10 minutes.
    let t_min_paper = Epoch::from_zone(2013, 6, 25, 2, 48, 30.0, 3.0).seconds_since(&epoch0);
    let cfg = Dop853 {
        rtol: 1e-11,
        atol: 1e-5,
        ..Dop853::default()
    };
    p.propagate_dop853(t_min_paper - 43_200.0, &cfg).unwrap();
    let mut best = (f64::INFINITY, 0.0);
    while p.t_s() <= t_min_paper + 43_200.0 {
        let psi = psi_deg(&p);
        if psi < best.0 {
            best = (psi, p.t_s());
        }
        let t = p.t_s() + 600.0;
        p.propagate_dop853(t, &cfg).unwrap();
    }
    let at_paper_time = {
        let mut q = p.clone();
        q.propagate_dop853(t_min_paper, &cfg).unwrap();
        psi_deg(&q)
    };
    let dt_h = (best.1 - t_min_paper) / 3600.0;
    println!(
        "psi minimum {:.3}° at {dt_h:+.2} h from 25.06.2013 02:48:30 ДМВ; psi at that time {at_paper_time:.3}° (paper 1.75°)",
        best.0
    );
    assert!((best.0 - 1.75).abs() < 0.2, "{}", best.0);
    // NOTE: the minimum falls 6.2 h before the paper's instant (our J2 node drifts 0.7° more over the 51
    // days than the paper's 16×16 + drag orbit, whose mean elements are unknown), so at the paper's instant
    // ψ = 2.02° (1.96° with the 16×16 field). The claim tested is the minimum value, "near" that date:
    // within 12 h.
    assert!(dt_h.abs() < 12.0, "{dt_h}");
    assert!(at_paper_time < 2.5, "{at_paper_time}");
}
