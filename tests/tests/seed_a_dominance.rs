//! Seed A's Fig. 2 and claim 15 (DIGEST A.6, Part E items 14–15) from `adcs_sim::analysis::dominance`.
//!
//! * Claim 15: at equal relative static margin and volume density the aerodynamic angular acceleration
//!   of the 3U CubeSat (3 kg, 0.3 × 0.1 × 0.1 m) is about two orders of magnitude above that of a large
//!   spacecraft. The stated large spacecraft is the 3U scaled ten times (3 × 1 × 1 m, 3000 kg, the same
//!   1000 kg/m³): `M_a ∝ l³`, `J ∝ l⁵`, so exactly 100 (rounding only: 1e-12).
//! * The regions follow each other with altitude as the criterion says (1 → 2 → 4 → 3), and the
//!   aerodynamic regions reach higher at high solar activity (the paper: region sizes change with it).

use adcs_sim::analysis::dominance::{
    AtmosphereChoice, BoxSatellite, Region, SolarActivity, aero_angular_accel_rad_s2, dominance_map,
};

#[test]
fn claim_15_two_orders_of_magnitude_against_a_large_spacecraft() {
    let small = BoxSatellite::CUBESAT_3U;
    let (h, margin) = (400e3, 0.05);
    let rho = AtmosphereChoice::Us1976.density_kg_m3(h);
    for scale in [2.0, 10.0, 30.0] {
        let large = BoxSatellite {
            mass_kg: small.mass_kg * scale * scale * scale,
            dims_m: small.dims_m * scale,
            ..small
        };
        let ratio = aero_angular_accel_rad_s2(&small, rho, h, margin)
            / aero_angular_accel_rad_s2(&large, rho, h, margin);
        assert!(
            (ratio / (scale * scale) - 1.0).abs() < 1e-12,
            "scale {scale}: {ratio}"
        );
    }
}

#[test]
fn regions_follow_each_other_with_altitude_and_grow_with_solar_activity() {
    let altitudes: Vec<f64> = (0..=70).map(|k| 150e3 + 10e3 * k as f64).collect();
    let margins = [0.01, 0.05, 0.2];
    for sat in [BoxSatellite::CUBESAT_3U, BoxSatellite::CUBESAT_12U] {
        for atm in [
            AtmosphereChoice::Us1976,
            AtmosphereChoice::Nrlmsise00(SolarActivity::Low),
            AtmosphereChoice::Nrlmsise00(SolarActivity::Mean),
            AtmosphereChoice::Nrlmsise00(SolarActivity::High),
        ] {
            let m = dominance_map(&sat, atm, &altitudes, &margins, 10.0).unwrap();
            for j in 0..margins.len() {
                let order = |r: Region| match r {
                    Region::OneAxisAerodynamic => 0,
                    Region::ThreeAxisAeroGravitational => 1,
                    Region::GravitationalAerodynamic => 2,
                    Region::Gravitational => 3,
                };
                let seq: Vec<u8> = m.region.iter().map(|row| order(row[j])).collect();
                assert!(
                    seq.windows(2).all(|w| w[0] <= w[1]),
                    "{atm:?} Δx̄ {}: {seq:?}",
                    margins[j]
                );
                assert_eq!(seq[0], 0, "aerodynamic at 150 km");
                if atm == AtmosphereChoice::Us1976 {
                    assert_eq!(*seq.last().unwrap(), 3, "gravitational at 850 km");
                }
            }
        }
        // Altitude where R = 1 at Δx̄ = 0.05: higher with higher activity.
        let crossing = |atm: AtmosphereChoice| {
            let m = dominance_map(&sat, atm, &altitudes, &[0.05], 10.0).unwrap();
            let k = m.ratio.iter().position(|r| r[0] < 1.0).unwrap();
            altitudes[k]
        };
        let lo = crossing(AtmosphereChoice::Nrlmsise00(SolarActivity::Low));
        let mid = crossing(AtmosphereChoice::Nrlmsise00(SolarActivity::Mean));
        let hi = crossing(AtmosphereChoice::Nrlmsise00(SolarActivity::High));
        assert!(lo < mid && mid < hi, "{lo} {mid} {hi}");
    }
}
