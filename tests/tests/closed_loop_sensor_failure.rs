//! Failed sensors in the closed loop (`detumble-3u`).
//!
//! * **Magnetometer** (`[sensors] mag_failure`): `"frozen"` holds one sample bit for bit, `"dead"` reads
//!   only its bias and noise. The flight cycle's magnetometer monitor (`estimation::mag_monitor`: the
//!   magnitude against the on-board IGRF for 3 s, or 5 s of identical samples) declares it failed; from
//!   then on neither the estimator nor the laws use it, and the mode manager's sensor fault takes the
//!   spacecraft to SAFE with the rods off (every law here needs the body field to make a torque).
//! * **Gyro** (`[sensors] gyro_failure`, the same two modes). The gyro monitor
//!   (`estimation::gyro_monitor`: the gyro's rate perpendicular to the field against the
//!   magnetometer-derived one for 5 s, or 5 s of identical samples) declares it failed; from then on
//!   the magnetometer-derived rate stands in for it, in the estimator and the laws.
//!
//! The long runs are `#[ignore]` in debug; `scripts/test.sh` runs them in release.

use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use adcs_validation::{read_mc_csv, read_mcap, shipped_scenario};

/// `detumble-3u` for `duration_s` with the magnetometer failing (`mode`) at `t_fail_s`, its monitor on or
/// off.
fn with_failed_mag(mode: &str, t_fail_s: f64, monitor: bool, duration_s: f64) -> Scenario {
    let mut sc = shipped_scenario("detumble-3u");
    sc.duration_s = duration_s;
    sc.sensors.mag_failure = mode.parse().unwrap();
    sc.sensors.mag_failure_time_s = t_fail_s;
    sc.fsw.mag_monitor = monitor;
    sc
}

/// Frozen in Sun pointing (the spin about +z on the Sun, entered at 10 239 s), run for a day: found after
/// 5 s of identical samples, SAFE, rods off, and the passive spin holds. Without the monitor the Sun spin
/// keeps acting on the stale field.
#[test]
#[ignore = "two one-day runs: run in release by scripts/test.sh"]
fn frozen_magnetometer_in_sun_pointing_is_found_and_isolated() {
    let t_fail = 15_000.0;
    let out = std::env::temp_dir().join(format!("adcs-mag-failure-{}.mcap", std::process::id()));
    let r = run(
        &with_failed_mag("frozen", t_fail, true, 86_400.0),
        &RunOptions {
            keep_series: true,
            out: Some(out.clone()),
            ..RunOptions::default()
        },
    )
    .unwrap();
    let s = &r.summary;
    // The sample of 15 000.0 s and 49 more identical ones: declared by the cycle of 15 004.9 s.
    let (t_decl, why) = s.mag_declared_failed.clone().expect("never declared");
    println!("declared {why} at {t_decl:.1} s; {s}");
    assert_eq!(why, "frozen");
    assert!((15_004.85..=15_004.95).contains(&t_decl), "{t_decl}");
    // The gyro is not blamed for the stale field.
    assert_eq!(s.gyro_declared_failed, None);
    assert!(s.to_string().contains("magnetometer failed frozen@"));
    // SAFE (the mode manager's fault persistence, 5 s), and nothing before the failure.
    let safe_at = s
        .mode_timeline
        .iter()
        .find(|(_, m)| m == "safe")
        .map(|(t, _)| *t)
        .expect("no SAFE");
    assert!((t_decl..t_decl + 6.0).contains(&safe_at), "{safe_at}");
    assert_eq!(s.final_mode, "safe");
    // Rods off from the declaration (logged at 1 Hz); the Sun spin used them before.
    let ser = &r.series;
    let (mut used_before, mut used_after) = (0, 0);
    for (t, m) in ser.t_s.iter().zip(&ser.dipole_b_am2) {
        if (10_300.0..t_fail).contains(t) && m.iter().any(|x| *x != 0.0) {
            used_before += 1;
        }
        if *t >= t_decl && m.iter().any(|x| *x != 0.0) {
            used_after += 1;
        }
    }
    assert!(used_before > 4000, "{used_before}");
    assert_eq!(used_after, 0);
    // The log carries the verdict on /fsw/mode (0 healthy, 2 frozen) from the declaration on.
    let mut logged = Vec::new();
    for (_, _, m) in read_mcap(&out).iter().filter(|m| m.0 == "/fsw/mode") {
        logged.push((m["t_s"].as_f64().unwrap(), m["mag_fault"].as_u64().unwrap()));
    }
    std::fs::remove_file(&out).ok();
    assert!(
        logged.iter().all(|&(t, f)| (t < t_decl) == (f == 0)),
        "{logged:?}"
    );
    assert_eq!(logged.last().unwrap().1, 2);

    // Blind (no monitor): the cycle never notices; the Sun spin acts on the stale field.
    let blind = run(
        &with_failed_mag("frozen", t_fail, false, 86_400.0),
        &RunOptions::default(),
    )
    .unwrap()
    .summary;
    println!("blind: {blind}");
    assert_eq!(blind.mag_declared_failed, None);
    assert!(!blind.mode_timeline.iter().any(|(_, m)| m == "safe"));
    // Measured (f32, seed 1): isolated, the passive spin keeps the Sun angle at its pre-failure maximum
    // (17.4° over the whole Sun-pointing time); blind, the spin law torques on the stale field and the
    // Sun drifts to 84° (over the day) and out of Sun pointing (back to Sun acquisition at 15 795 s). Bounds: the 20°
    // of the nominal run's margin, and half-way to the blind run's excursion.
    let (iso, bl) = (
        s.sun_angle_max_deg.unwrap(),
        blind.sun_angle_max_deg.unwrap(),
    );
    assert!(iso < 20.0 && bl > 40.0, "isolated {iso}, blind {bl}");
    assert!(
        blind
            .mode_timeline
            .iter()
            .any(|(t, m)| *t > t_fail && m == "sun_acquisition")
    );
    // Over the rest of the day (measured): isolated, the passive spin holds at 2.05°/s (the Sun spin's
    // 2°/s); blind, the run ends back in DETUMBLE at 5.5°/s. Bounds: within 25 % of the spin rate.
    assert!(
        (s.final_rate_deg_s - 2.0).abs() < 0.5,
        "{}",
        s.final_rate_deg_s
    );
    assert!(blind.final_rate_deg_s > 3.0, "{}", blind.final_rate_deg_s);
}

/// Dead from the start (only the 0.1 µT noise left where IGRF says ~40 µT): the magnitude test declares
/// it after its 3 s, and the spacecraft waits in SAFE with the rods off.
#[test]
fn dead_magnetometer_from_the_start_goes_safe_with_rods_off() {
    let r = run(
        &with_failed_mag("dead", 0.0, true, 60.0),
        &RunOptions {
            keep_series: true,
            ..RunOptions::default()
        },
    )
    .unwrap();
    let s = &r.summary;
    let (t_decl, why) = s.mag_declared_failed.clone().expect("never declared");
    // 30 inconsistent cycles: the 30th at 2.9 s.
    assert_eq!(why, "magnitude");
    assert!((2.85..=2.95).contains(&t_decl), "{t_decl}");
    assert_eq!(s.gyro_declared_failed, None);
    assert_eq!(s.final_mode, "safe");
    // Before the declaration B-dot differentiates the noise of a field-free sensor (saturated dipoles
    // for 3 s, the price of the persistence); from it on the rods are off.
    let ser = &r.series;
    for (t, m) in ser.t_s.iter().zip(&ser.dipole_b_am2) {
        if *t >= t_decl {
            assert_eq!(*m, [0.0; 3], "{t}");
        }
    }
}

#[test]
fn sensor_failure_fields_are_validated() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/detumble-3u.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let with = |extra: &str| {
        let t = text.replace("[sensors]", &format!("[sensors]\n{extra}"));
        Scenario::load(&Source::from_text(&t))
    };
    assert!(with("mag_failure = \"frozen\"\nmag_failure_time_s = 100.0").is_ok());
    for (bad, field) in [
        ("gyro_failure = \"noisy\"", "sensors.gyro_failure"),
        ("gyro_failure_time_s = -5.0", "sensors.gyro_failure_time_s"),
        ("mag_failure = \"stuck\"", "sensors.mag_failure"),
        ("mag_failure_time_s = -1.0", "sensors.mag_failure_time_s"),
        ("mag_failure_time_s = 1e12", "sensors.mag_failure_time_s"),
    ] {
        let e = with(bad).unwrap_err();
        assert_eq!(e.field, field, "{bad}: {e}");
        assert!(e.message.contains("allowed") && e.line > 0, "{e}");
    }
}

/// `detumble-3u` (8 h) with the gyro failing (`mode`) at 1 000 s, mid-detumble (still ~40°/s), its
/// monitor on or off.
fn with_failed_gyro(mode: &str, monitor: bool) -> Scenario {
    let mut sc = shipped_scenario("detumble-3u");
    sc.sensors.gyro_failure = mode.parse().unwrap();
    sc.sensors.gyro_failure_time_s = 1000.0;
    sc.fsw.gyro_monitor = monitor;
    sc
}

/// The gyro dies or freezes mid-detumble. Found within its 5 s (plus the residual filter's two cycles),
/// the cycle runs on the magnetometer-derived rate: detumbling is unaffected (B-dot needs no gyro) and
/// the mode manager still sees the end of it, then the Sun spin reaches Sun pointing on that rate.
/// Blind, a dead gyro makes the mode manager leave DETUMBLE while the spacecraft still tumbles (947 s
/// after the failure, measured), and a frozen one keeps it in DETUMBLE for ever.
#[test]
#[ignore = "four 8 h runs: run in release by scripts/test.sh"]
fn failed_gyro_mid_detumble_is_found_and_replaced() {
    let nominal_orbits = 1.573; // shipped detumble-3u, all sensors healthy
    for (mode, why, window) in [
        ("dead", "inconsistent", 1005.0..=1006.0),
        ("frozen", "frozen", 1004.85..=1004.95),
    ] {
        let s = run(&with_failed_gyro(mode, true), &RunOptions::default())
            .unwrap()
            .summary;
        println!("{mode}, monitored: {s}");
        let (t_decl, w) = s.gyro_declared_failed.clone().expect("never declared");
        assert_eq!(w, why);
        assert!(window.contains(&t_decl), "{mode}: {t_decl}");
        // The magnetometer, the witness, stays trusted.
        assert_eq!(s.mag_declared_failed, None, "{mode}");
        assert!(
            s.to_string()
                .contains(&format!("gyro failed         {why}@"))
        );
        // Measured (f32, seed 1): both 1.695 orbits to 1°/s (nominal 1.573): on the substitute rate
        // the mode manager leaves DETUMBLE at 8 038 s and the Sun spin takes the rate below 1°/s; Sun
        // pointing from 12 360 s (nominal 10 239 s), Sun angle mean 13.6°, max 29.6° (nominal 5.2°,
        // 17.4°). The time to 1°/s depends on the whole trajectory (a 30″ change of the truth Sun
        // moved it by 0.15 orbits), so the bound is 0.2 orbits around the nominal figure.
        let orbits = s.orbits_to_1deg.expect("never below 1 deg/s");
        assert!((orbits - nominal_orbits).abs() < 0.2, "{mode}: {orbits}");
        assert_eq!(s.final_mode, "sun_pointing", "{mode}");
        assert!(s.sun_angle_max_deg.unwrap() < 45.0, "{mode}");

        let r = run(
            &with_failed_gyro(mode, false),
            &RunOptions {
                keep_series: true,
                ..RunOptions::default()
            },
        )
        .unwrap();
        let b = &r.summary;
        println!("{mode}, blind: {b}");
        assert_eq!(b.gyro_declared_failed, None);
        let left = b.mode_timeline.iter().find(|(_, m)| m != "detumble");
        match mode {
            "dead" => {
                // Measured: out of DETUMBLE at 1 947 s, the true rate then 16.6°/s.
                let &(t_left, _) = left.expect("never left DETUMBLE");
                let ser = &r.series;
                let k = ser.t_s.iter().position(|t| *t >= t_left).unwrap();
                let w = ser.omega_ib_b[k];
                let rate = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
                    .sqrt()
                    .to_degrees();
                println!("blind: left DETUMBLE at {t_left:.0} s at {rate:.1} deg/s");
                assert!(t_left < 3000.0 && rate > 5.0, "{t_left} {rate}");
            }
            _ => {
                // The frozen tumble rate never looks calm: DETUMBLE for the whole 8 h.
                assert!(left.is_none(), "{:?}", b.mode_timeline);
            }
        }
    }
}

/// The 200-run campaign the README quotes: `adcs_sim::mc` on `detumble-3u` (its own seed as the base) with
/// `sensor_failure_probability = 0.2` (magnetometer and gyro each fail dead or frozen at a random time),
/// 17 000 s each.
#[test]
#[ignore = "200 runs of 17 000 s: run in release by scripts/test.sh"]
fn sensor_failure_campaign_of_the_readme() {
    let mut sc = shipped_scenario("detumble-3u");
    sc.dispersions.sensor_failure_probability = 0.2;
    let csv = std::env::temp_dir().join(format!("adcs-sensor-campaign-{}.csv", std::process::id()));
    let stats = adcs_sim::mc::monte_carlo(&sc, 200, sc.seed, Some(17_000.0), &csv).unwrap();
    let rows = read_mc_csv(&csv);
    std::fs::remove_file(&csv).ok();
    println!("{stats}");
    assert_eq!(rows.len(), 200);
    let of = |f: &Option<(String, f64)>, mode: &str| f.as_ref().is_some_and(|(m, _)| m == mode);
    // The draws are exact (seeded ChaCha8, independent of the simulation): the counts of the README.
    let nominal: Vec<_> = rows
        .iter()
        .filter(|r| r.mag_failure.is_none() && r.gyro_failure.is_none())
        .collect();
    let mags: Vec<_> = rows.iter().filter(|r| r.mag_failure.is_some()).collect();
    let frozen_gyros: Vec<_> = rows
        .iter()
        .filter(|r| of(&r.gyro_failure, "frozen"))
        .collect();
    let dead_gyros: Vec<_> = rows
        .iter()
        .filter(|r| of(&r.gyro_failure, "dead"))
        .collect();
    println!(
        "no failure {} runs, {} below 1 deg/s; magnetometer failures {}; gyros frozen {}, dead {}",
        nominal.len(),
        nominal
            .iter()
            .filter(|r| r.time_to_1deg_s.is_some())
            .count(),
        mags.len(),
        frozen_gyros.len(),
        dead_gyros.len()
    );
    assert_eq!(
        (
            nominal.len(),
            mags.len(),
            frozen_gyros.len(),
            dead_gyros.len()
        ),
        (150, 27, 14, 14)
    );
    assert!(nominal.iter().all(|r| r.time_to_1deg_s.is_some()));
    // Every magnetometer failure declared within the monitor's persistence (3 s for the magnitude test
    // that finds a dead one, 5 s of identical samples for a frozen one), plus 0.1 s: the CSV rounds both
    // times to 0.1 s. Then SAFE, which the run does not leave.
    for r in &mags {
        let (mode, t_fail) = r.mag_failure.clone().unwrap();
        let latency = r.mag_declared_s.map(|t| t - t_fail);
        let bound = if mode == "dead" { 3.1 } else { 5.1 };
        println!(
            "seed {}: magnetometer {mode} at {t_fail:.1} s, declared after {latency:?} s",
            r.seed
        );
        assert!(latency.is_some_and(|l| (0.0..=bound).contains(&l)), "{r:?}");
        assert_eq!(r.final_mode, "safe", "{r:?}");
    }
    // Every frozen gyro declared within the 5 s of identical samples (plus the CSV's rounding).
    for r in &frozen_gyros {
        let t_fail = r.gyro_failure.as_ref().unwrap().1;
        let latency = r.gyro_declared_s.map(|t| t - t_fail);
        assert!(latency.is_some_and(|l| (0.0..=5.1).contains(&l)), "{r:?}");
    }
    // A dead gyro reads only bias and noise; the monitor compares it with the magnetometer-derived rate
    // above its floor, so it is found only while the spacecraft still turns: README 5 of 14 declared,
    // within 9 s of the tick the failure falls in (9.1 s of the failure instant, which lies inside a
    // 0.1 s tick). Every other one died after 8 700 s (the spacecraft slower than the floor), and those
    // runs detumble all the same.
    let mut declared = 0;
    for r in &dead_gyros {
        let t_fail = r.gyro_failure.as_ref().unwrap().1;
        match r.gyro_declared_s {
            Some(t) => {
                declared += 1;
                assert!((0.0..=9.1).contains(&(t - t_fail)), "{r:?}");
            }
            None => {
                assert!(t_fail > 8_700.0, "{r:?}");
                assert!(r.time_to_1deg_s.is_some(), "{r:?}");
            }
        }
    }
    println!("dead gyros declared: {declared} of {}", dead_gyros.len());
    assert!(declared >= 5, "{declared}");
}
