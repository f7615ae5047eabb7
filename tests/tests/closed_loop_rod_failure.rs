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
use adcs_validation::{McRow, read_mc_csv, read_mcap, shipped_scenario};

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

/// The 200-run campaign the README quotes: `adcs_sim::mc` on `detumble-3u` (its own seed as the base) with
/// `rod_failure_probability = 0.2`, 17 000 s each, every failure unreported (the rod monitor must find it).
/// Grouped by the number of failed rods: (runs, below 1°/s, median time to 1°/s over those, runs ending in
/// SAFE).
#[test]
#[ignore = "200 runs of 17 000 s: run in release by scripts/test.sh"]
fn rod_failure_campaign_of_the_readme() {
    let mut sc = shipped_scenario("detumble-3u");
    sc.dispersions.rod_failure_probability = 0.2;
    let csv = std::env::temp_dir().join(format!("adcs-rod-campaign-{}.csv", std::process::id()));
    let stats = adcs_sim::mc::monte_carlo(&sc, 200, sc.seed, Some(17_000.0), &csv).unwrap();
    let rows = read_mc_csv(&csv);
    std::fs::remove_file(&csv).ok();
    println!("{stats}");
    assert_eq!(rows.len(), 200);
    let group = |n: usize| -> (usize, usize, Option<f64>, usize) {
        let g: Vec<&McRow> = rows.iter().filter(|r| r.failed_rods.len() == n).collect();
        let mut t: Vec<f64> = g.iter().filter_map(|r| r.time_to_1deg_s).collect();
        t.sort_by(f64::total_cmp);
        let median = (!t.is_empty()).then(|| t[t.len() / 2]);
        let safe = g.iter().filter(|r| r.final_mode == "safe").count();
        (g.len(), t.len(), median, safe)
    };
    let g: Vec<_> = (0..=3).map(group).collect();
    for (n, (runs, below, median, safe)) in g.iter().enumerate() {
        println!(
            "{n} rods failed: {below}/{runs} below 1 deg/s, median {median:?} s, {safe} end in SAFE"
        );
    }
    // The draws are exact (seeded ChaCha8, independent of the simulation): the group sizes are those of
    // the README.
    assert_eq!(g.iter().map(|x| x.0).collect::<Vec<_>>(), [121, 62, 15, 2]);
    // Every run with all rods or one rod lost detumbles (re-allocation to the two healthy rods).
    assert_eq!((g[0].1, g[1].1), (121, 62));
    // Medians (measured 10 727 s and 10 691 s), within 2 %: a median over 60-120 runs whose times spread
    // over thousands of seconds moves by about that much when a few runs change (a change in the draws'
    // use or in floating-point order), while a slower detumbling law moves it by more.
    for (m, want) in [(g[0].2, 10_727.0), (g[1].2, 10_691.0)] {
        let m = m.unwrap();
        assert!((m / want - 1.0).abs() < 0.02, "median {m} s vs {want} s");
    }
    // Two rods: 11 of 15 measured; a single healthy rod makes a torque only normal to itself, so whether a run
    // gets there depends on its geometry: at least 9 of 15 (the measured count less two runs).
    assert!((9..=15).contains(&g[2].1), "two rods: {} of 15", g[2].1);
    // Three rods: no torque at all; the flight software goes to SAFE with the rods off.
    assert_eq!((g[3].1, g[3].3), (0, 2));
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
