//! Seed A attitude regime from an element history (DIGEST A.9, Part E claim 16): a synthetic decaying orbit
//! (drag on the orbit, US-1976, point-mass gravity) flown five days stabilised along the flow (the 3U's
//! smallest face, B = 3 / (2.2 · 0.01) = 136.4 kg/m²) then five days tumbling (a quarter of the surface,
//! B = 3 / (2.2 · 0.035) = 38.96 kg/m²), sampled every 12 h as mean elements. The estimator must recover
//! both phases' coefficients, their ratio 3.5 and the regimes.

use adcs_sim::analysis::tle_history::{
    BoxShape, EstimatorConfig, Regime, ballistic_history, max_min_ratio, regime,
};
use adcs_sim::analysis::tle_history_synth::{Phase, synthetic_history};
use adcs_sim::environment::atmosphere::us1976::Us1976;
use adcs_sim::time::Epoch;
use std::sync::Arc;

#[test]
fn stabilised_then_tumbling_is_recovered() {
    let shape = BoxShape {
        edges_m: [0.3, 0.1, 0.1],
        mass_kg: 3.0,
        c_d: 2.2,
    };
    let b_stab = shape.ballistic_kg_m2(shape.area_stabilised_m2());
    let b_tumb = shape.ballistic_kg_m2(shape.area_tumbling_m2());
    let day = 86_400.0;
    let phases = [
        Phase {
            duration_s: 5.0 * day,
            ballistic_kg_m2: b_stab,
        },
        Phase {
            duration_s: 5.0 * day,
            ballistic_kg_m2: b_tumb,
        },
    ];
    let t0 = Epoch::from_utc(2022, 3, 1, 0, 0, 0.0);
    let sets = synthetic_history(
        t0,
        320e3,
        97.4_f64.to_radians(),
        &phases,
        0.5 * day,
        Arc::new(Us1976),
    )
    .unwrap();
    let pts = ballistic_history(&sets, &Us1976, &EstimatorConfig::default()).unwrap();
    let switch = 5.0 * day;
    let mut worst: f64 = 0.0;
    for p in &pts {
        let (a, b) = (
            p.epoch_start.seconds_since(&t0),
            p.epoch_end.seconds_since(&t0),
        );
        println!(
            "{a:8.0} {b:8.0} h {:.1} km da {:.1} m B {:.2}",
            p.mean_altitude_m / 1e3,
            p.delta_a_m,
            p.ballistic_kg_m2
        );
        if a < switch && b > switch {
            continue; // the interval that straddles the switch mixes both phases
        }
        let truth = if b <= switch { b_stab } else { b_tumb };
        worst = worst.max((p.ballistic_kg_m2 / truth - 1.0).abs());
        let want = if b <= switch {
            Regime::Stabilised
        } else {
            Regime::Tumbling
        };
        assert_eq!(regime(&shape, p.ballistic_kg_m2), want);
    }
    println!("worst {worst} ratio {}", max_min_ratio(&pts));
    // Tolerance 1 %: the estimator's model orbit (Kepler, a linear in time) against the integrated one,
    // and the revolution-averaged semi-major axis of the samples.
    assert!(worst < 0.01, "worst relative error {worst}");
    assert!((max_min_ratio(&pts) / (b_stab / b_tumb) - 1.0).abs() < 0.02);
}
