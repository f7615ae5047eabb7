//! A failed magnetorquer rod in the closed loop (`detumble-3u`). The simulator's dead rod makes no dipole
//! and carries no current whatever it is commanded (`[actuators] failed_rods`); the flight cycle learns of
//! it either from its rod monitor (`actuation::rod_monitor`: the sensed coil current against the previous
//! cycle's drive, 1 s persistence) or from outside (`FswInput::rods_failed`, e.g. a ground command), and
//! then re-allocates every law's torque to the two healthy rods (`actuation::dipole::allocate_with_failed`),
//! never commanding the dead one.
//!
//! The long runs are `#[ignore]` in debug; `scripts/test.sh` runs them in release.

use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use adcs_validation::{read_mcap, shipped_scenario};

/// How the flight software learns of the failure.
#[derive(Clone, Copy, Debug)]
enum Knows {
    /// Reported from outside at the failure (`rod_failure_reported`), rod monitor on.
    Reported,
    /// Not reported: the rod monitor must find it.
    Detected,
    /// Not reported and no rod monitor: it keeps commanding the dead rod.
    Blind,
}

/// `detumble-3u` over four orbits with rod `axis` failed from `t_fail_s`.
fn with_failed_rod(axis: &str, t_fail_s: f64, knows: Knows) -> Scenario {
    let mut sc = shipped_scenario("detumble-3u");
    sc.duration_s = 4.0 * 5677.0;
    sc.actuators.failed_rods = vec![axis.parse().unwrap()];
    sc.actuators.rod_failure_time_s = t_fail_s;
    sc.actuators.rod_failure_reported = matches!(knows, Knows::Reported);
    sc.fsw.rod_monitor = !matches!(knows, Knows::Blind);
    sc
}

/// Detumbling with one rod dead from the start, for each rod: re-allocated (failure reported, or found by
/// the rod monitor) it stays within two orbits (nominal, all rods: 1.57); blind, detumbling is slower for
/// every axis.
#[test]
#[ignore = "nine four-orbit runs: run in release by scripts/test.sh"]
fn detumble_3u_with_one_rod_failed() {
    for axis in ["x", "y", "z"] {
        let orbits = |k: Knows| {
            let s = run(&with_failed_rod(axis, 0.0, k), &RunOptions::default())
                .unwrap()
                .summary;
            assert!(
                s.mode_timeline.iter().any(|(_, m)| m == "sun_acquisition"),
                "rod {axis} {k:?}: {s}"
            );
            s.orbits_to_1deg.unwrap()
        };
        let (told, found, blind) = (
            orbits(Knows::Reported),
            orbits(Knows::Detected),
            orbits(Knows::Blind),
        );
        println!(
            "rod {axis} failed: reported {told:.3}, found by the monitor {found:.3}, blind {blind:.3} orbits"
        );
        // Measured (f32 flight code, seed 1), orbits to 1°/s reported / found / blind: x 1.859 / 1.858 /
        // 3.178, y 1.765 / 1.765 / 2.006, z 1.779 / 1.774 / 2.327. Bound: the nominal claim of detumbling
        // within two orbits, kept with a rod missing once the flight software knows.
        assert!(told < 2.0 && found < 2.0, "rod {axis}: {told} {found}");
        assert!(
            found < blind && told < blind,
            "rod {axis}: {found} vs {blind}"
        );
    }
}

/// The x rod (the long axis: its loss costs most, see above) fails at 3 000 s, mid-detumble, unreported:
/// the rod monitor declares it within its 1 s persistence (plus the cycle that drove it), after which the
/// commanded x dipole is exactly zero; before, the law used it; detumbling still ends within two orbits.
#[test]
#[ignore = "a four-orbit run: run in release by scripts/test.sh"]
fn rod_failing_mid_detumble_is_found_and_dropped() {
    let out = std::env::temp_dir().join(format!("adcs-rod-failure-{}.mcap", std::process::id()));
    let r = run(
        &with_failed_rod("x", 3000.0, Knows::Detected),
        &RunOptions {
            keep_series: true,
            out: Some(out.clone()),
            ..RunOptions::default()
        },
    )
    .unwrap();
    // The log shows it: /fsw/command carries the sensed coil currents and the cycle's failed-rod set.
    let mut declared_at = None;
    for (_, _, m) in read_mcap(&out).iter().filter(|m| m.0 == "/fsw/command") {
        let t = m["t_s"].as_f64().unwrap();
        let failed_x = m["rods_failed"][0].as_bool().unwrap();
        if failed_x && declared_at.is_none() {
            declared_at = Some(t);
        }
        if t > 3001.5 {
            // An open coil reads the 1 mA sense noise only (6σ bound).
            assert!(m["rod_current_a"][0].as_f64().unwrap().abs() < 6e-3, "{m}");
        }
    }
    std::fs::remove_file(&out).ok();
    let declared_at = declared_at.expect("x rod never declared failed in the log");
    // The summary has the cycle-exact time: the 10th inconsistent cycle after the failure at 3000 s
    // (the currents of the drive at 3000.0 reach the monitor at 3000.1).
    let [dx, dy, dz] = r.summary.rods_declared_failed_s;
    assert_eq!((dy, dz), (None, None));
    let dx = dx.unwrap();
    println!("declared at {dx:.1} s");
    assert!((3000.9..=3001.15).contains(&dx), "{dx}");
    assert!(r.summary.to_string().contains("rods failed (FSW)   x@"));
    // Failure at 3000 s, 10 inconsistent cycles (1 s), logged at 1 Hz: first logged at 3001 or 3002 s.
    assert!((3001.0..=3002.0).contains(&declared_at), "{declared_at}");
    let ser = &r.series;
    let (mut used_before, mut used_after) = (0, 0);
    for (t, m) in ser.t_s.iter().zip(&ser.dipole_b_am2) {
        if *t < 3000.0 && m[0] != 0.0 {
            used_before += 1;
        }
        // 1 s persistence at 10 Hz, one cycle for the currents to come back, one log period (1 s).
        if *t >= 3002.0 && m[0] != 0.0 {
            used_after += 1;
        }
    }
    // The 1 Hz log holds 3 000 samples before the failure: B-dot uses x in nearly all of them.
    assert!(used_before > 2500, "{used_before}");
    assert_eq!(used_after, 0);
    let orbits = r.summary.orbits_to_1deg.unwrap();
    println!(
        "x rod failed at 3000 s, found by the monitor: below 1 deg/s after {orbits:.3} orbits"
    );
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
