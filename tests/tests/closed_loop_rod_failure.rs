//! A failed magnetorquer rod in the closed loop (`detumble-3u`): the flight cycle, told of the failure by
//! its FDIR (`FswInput::rods_failed`), re-allocates every law's torque to the two healthy rods
//! (`actuation::dipole::allocate_with_failed`) and never commands the dead one; the simulator's dead rod
//! makes no dipole whatever it is commanded (`[actuators] failed_rods`).
//!
//! The long runs are `#[ignore]` in debug; `scripts/test.sh` runs them in release.

use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use adcs_validation::shipped_scenario;

/// `detumble-3u` over four orbits with rod `axis` failed from `t_fail_s`, reported or not.
fn with_failed_rod(axis: &str, t_fail_s: f64, reported: bool) -> Scenario {
    let mut sc = shipped_scenario("detumble-3u");
    sc.duration_s = 4.0 * 5677.0;
    sc.actuators.failed_rods = vec![axis.to_owned()];
    sc.actuators.rod_failure_time_s = t_fail_s;
    sc.actuators.rod_failure_reported = reported;
    sc
}

/// Detumbling with one rod dead from the start, for each of the three rods: with the failure reported the
/// re-allocation keeps detumbling within two orbits (nominal, all rods: 1.57); unreported, the flight
/// software keeps commanding the dead rod and detumbling is slower for every axis.
#[test]
#[ignore = "six four-orbit runs: run in release by scripts/test.sh"]
fn detumble_3u_with_one_rod_failed() {
    for axis in ["x", "y", "z"] {
        let told = run(&with_failed_rod(axis, 0.0, true), &RunOptions::default())
            .unwrap()
            .summary;
        let blind = run(&with_failed_rod(axis, 0.0, false), &RunOptions::default())
            .unwrap()
            .summary;
        let (o_told, o_blind) = (told.orbits_to_1deg.unwrap(), blind.orbits_to_1deg.unwrap());
        println!(
            "rod {axis} failed: re-allocated {o_told:.3} orbits, unreported {o_blind:.3} orbits"
        );
        // Measured (f32 flight code, seed 1): x 1.859 / 3.178, y 1.765 / 2.006, z 1.779 / 2.327 orbits.
        // Bound: the "within two orbits" claim for the nominal case, kept with a rod missing.
        assert!(o_told < 2.0, "rod {axis}: {told}");
        assert!(o_told < o_blind, "rod {axis}: {o_told} vs {o_blind}");
        assert!(
            told.mode_timeline
                .iter()
                .any(|(_, m)| m == "sun_acquisition"),
            "rod {axis}: {told}"
        );
    }
}

/// The x rod (the long axis: the one whose loss costs most, see above) fails at 3 000 s, mid-detumble:
/// from the next flight cycle on its commanded dipole is exactly zero, before it the law used it, and the
/// detumbling still ends within two orbits.
#[test]
#[ignore = "a four-orbit run: run in release by scripts/test.sh"]
fn rod_failing_mid_detumble_is_dropped_from_the_next_cycle() {
    let r = run(
        &with_failed_rod("x", 3000.0, true),
        &RunOptions {
            keep_series: true,
            ..RunOptions::default()
        },
    )
    .unwrap();
    let ser = &r.series;
    let (mut used_before, mut used_after) = (0, 0);
    for (t, m) in ser.t_s.iter().zip(&ser.dipole_b_am2) {
        if *t < 3000.0 && m[0] != 0.0 {
            used_before += 1;
        }
        if *t >= 3000.0 && m[0] != 0.0 {
            used_after += 1;
        }
    }
    // The 1 Hz log holds 3 000 samples before the failure: B-dot uses x in nearly all of them.
    assert!(used_before > 2500, "{used_before}");
    assert_eq!(used_after, 0);
    let orbits = r.summary.orbits_to_1deg.unwrap();
    println!("x rod failed at 3000 s: below 1 deg/s after {orbits:.3} orbits");
    assert!(orbits < 2.0, "{}", r.summary);
}

#[test]
fn failed_rod_names_and_time_are_validated() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/detumble-3u.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let with = |extra: &str| {
        let t = text.replace(
            "rod_resistance_ohm = 30.0",
            &format!("rod_resistance_ohm = 30.0\n{extra}"),
        );
        Scenario::load(&Source::from_text(&t))
    };
    assert!(with("failed_rods = [\"x\", \"z\"]").is_ok());
    for bad in ["failed_rods = [\"w\"]", "failed_rods = [\"y\", \"y\"]"] {
        let e = with(bad).unwrap_err();
        assert_eq!(e.field, "actuators.failed_rods", "{bad}: {e}");
        assert!(e.message.contains("allowed") && e.line > 0, "{e}");
    }
    let e = with("failed_rods = [\"x\"]\nrod_failure_time_s = -1.0").unwrap_err();
    assert_eq!(e.field, "actuators.rod_failure_time_s", "{e}");
    assert!(e.message.contains("allowed [0, 28800]"), "{e}");
}
