//! Closed-loop reproductions on the shipped scenarios (issue 7): detumbling of seed A's 3U from 50°/s, seed B's
//! six-day sun pointing with laws (6)+(9) and (6)+(10), determinism of the MCAP payload, scenario errors.
//!
//! The long runs are `#[ignore]` in debug; `scripts/test.sh` runs them in release.

use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Knowledge, Scenario, Source, SunPointingLawSpec};
use adcs_validation::read_mcap;
use adcs_validation::shipped_scenario as scenario;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("adcs-closed-loop-{}-{name}", std::process::id()))
}

#[test]
fn short_detumble_run_reduces_rate_and_logs_every_channel() {
    let sc = scenario("detumble-3u");
    let out = tmp("short.mcap");
    let r = run(
        &sc,
        &RunOptions {
            out: Some(out.clone()),
            duration_s: Some(600.0),
            ..RunOptions::default()
        },
    )
    .unwrap();
    // B-dot at 0.2 A·m² on a 0.025 kg·m² body removes a few deg/s per 10 min from 50 deg/s (the
    // full run takes ~1.6 orbits): demand a clear decrease, not a number.
    assert!(
        r.summary.final_rate_deg_s < 0.97 * r.summary.initial_rate_deg_s,
        "{}",
        r.summary
    );
    let msgs = read_mcap(&out);
    let topics = [
        "/truth/attitude",
        "/fsw/estimate",
        "/sensors",
        "/fsw/command",
        "/environment",
        "/fsw/mode",
        "/tf",
    ];
    for t in topics {
        // 1 Hz log over 600 s.
        assert_eq!(msgs.iter().filter(|m| m.0 == t).count(), 600, "{t}");
    }
    assert_eq!(r.summary.log_messages, 7 * 600);
    // Logged dipoles respect the 0.2 A·m² limit (f32 flight code: 0.2_f32 is 0.2 + 3e-9).
    for m in msgs.iter().filter(|m| m.0 == "/fsw/command") {
        for k in 0..3 {
            assert!(m.2["dipole_b_am2"][k].as_f64().unwrap().abs() <= 0.2 * (1.0 + 1e-6));
        }
    }
    std::fs::remove_file(out).ok();
}

#[test]
fn same_seed_gives_bit_identical_payload() {
    let sc = scenario("detumble-3u");
    let payload = |seed: u64, name: &str| {
        let out = tmp(name);
        run(
            &sc,
            &RunOptions {
                out: Some(out.clone()),
                duration_s: Some(120.0),
                seed: Some(seed),
                ..RunOptions::default()
            },
        )
        .unwrap();
        let bytes = std::fs::read(&out).unwrap();
        let msgs: Vec<(u16, u64, Vec<u8>)> = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| {
                let m = m.unwrap();
                (m.channel.id, m.log_time, m.data.to_vec())
            })
            .collect();
        std::fs::remove_file(out).ok();
        msgs
    };
    let a = payload(3, "a.mcap");
    let b = payload(3, "b.mcap");
    let c = payload(4, "c.mcap");
    assert_eq!(a, b);
    assert_ne!(a, c, "a different seed must change the sensor noise");
}

#[test]
fn scenario_errors_name_file_line_field_and_range() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/detumble-3u.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let bad = text.replace(
        "max_dipole_am2 = [0.2, 0.2, 0.2]",
        "max_dipole_am2 = [0.2, -0.2, 0.2]",
    );
    let src = Source::from_text(&bad);
    let e = Scenario::load(&src).unwrap_err();
    assert_eq!(e.field, "actuators.max_dipole_am2");
    assert!(
        e.line > 0 && e.message.contains("allowed [0.000001, 100000]"),
        "{e}"
    );
    let unknown = text.replace("rate_hz = 10.0", "rate_hz = 10.0\nrat_hz = 1.0");
    let e = Scenario::load(&Source::from_text(&unknown)).unwrap_err();
    assert!(e.message.contains("rat_hz") && e.line > 0, "{e}");
}

/// Detumbling reported from the MCAP: first time |ω| < 1°/s held for 60 s of log.
#[test]
#[ignore = "full 8 h scenario: run in release by scripts/test.sh"]
fn detumble_3u_below_1_deg_s_within_two_orbits() {
    let sc = scenario("detumble-3u");
    let out = tmp("full.mcap");
    let r = run(
        &sc,
        &RunOptions {
            out: Some(out.clone()),
            ..RunOptions::default()
        },
    )
    .unwrap();
    let msgs = read_mcap(&out);
    let rates: Vec<(f64, f64)> = msgs
        .iter()
        .filter(|m| m.0 == "/truth/attitude")
        .map(|m| {
            (
                m.2["t_s"].as_f64().unwrap(),
                m.2["rate_deg_s"].as_f64().unwrap(),
            )
        })
        .collect();
    assert!(
        (rates[0].1 - 49.68).abs() < 0.01,
        "initial rate {}",
        rates[0].1
    );
    let mut since = None;
    let mut detumbled = None;
    for (t, w) in &rates {
        if *w < 1.0 {
            let s = *since.get_or_insert(*t);
            if t - s >= 60.0 && detumbled.is_none() {
                detumbled = Some(s);
            }
        } else {
            since = None;
        }
    }
    let orbits = detumbled.expect("never below 1 deg/s") / r.summary.orbit_period_s;
    println!(
        "detumbled below 1 deg/s after {orbits:.3} orbits; {}",
        r.summary
    );
    // Measured 1.58 orbits (f32 flight code, seed 1); two orbits is the claim.
    assert!(orbits < 2.0, "{orbits}");
    // And on to Sun acquisition.
    assert!(
        r.summary
            .mode_timeline
            .iter()
            .any(|(_, m)| m == "sun_acquisition")
    );
    std::fs::remove_file(out).ok();
}

/// Issue 7: after detumbling, the magnetorquer-only Sun spin of `detumble-3u` settles its spin axis (body z)
/// on the Sun within the scenario's 8 h (5.07 orbits): over the last orbit, in sunlight, the angle between
/// the spin axis and the Sun stays below 20° (mean below 10°), the spacecraft stays in Sun pointing after its
/// first entry, and spins at the commanded 2°/s about z.
#[test]
#[ignore = "full 8 h scenario: run in release by scripts/test.sh"]
fn detumble_3u_sun_spin_settles_on_the_sun() {
    let sc = scenario("detumble-3u");
    let r = run(
        &sc,
        &RunOptions {
            keep_series: true,
            ..RunOptions::default()
        },
    )
    .unwrap();
    let s = &r.summary;
    println!("{s}");
    let modes: Vec<&str> = s.mode_timeline.iter().map(|(_, m)| m.as_str()).collect();
    // Detumble, then Sun acquisition, then Sun pointing for good (no fall-back to acquisition).
    assert_eq!(
        modes,
        ["detumble", "sun_acquisition", "sun_pointing"],
        "{s}"
    );
    let period = s.orbit_period_s;
    let t_end = s.simulated_s;
    let ser = &r.series;
    let last: Vec<usize> = (0..ser.t_s.len())
        .filter(|&k| ser.t_s[k] >= t_end - period && ser.sunlit[k] > 0.99)
        .collect();
    assert!(
        last.len() > 1000,
        "{} lit samples in the last orbit",
        last.len()
    );
    let angles: Vec<f64> = last.iter().map(|&k| ser.sun_angle_deg[k]).collect();
    let max = angles.iter().copied().fold(0.0, f64::max);
    let mean = angles.iter().sum::<f64>() / angles.len() as f64;
    println!("last orbit, sunlit: spin axis to Sun mean {mean:.2} deg, max {max:.2} deg");
    // Measured (f32 flight code, seed 1): mean 4.7°, max 9.8° (6.3° / 16.0° before the CSS dead-zone sigma
    // below improved the attitude knowledge). Before the fix of issue 7 (momentum-error
    // spin term, unweighted allocation) the axis wandered 30–170° and the mode never reached Sun pointing.
    assert!(max < 20.0, "max {max}");
    assert!(mean < 10.0, "mean {mean}");
    // Spin about z at the commanded 2°/s (within 10 %), transverse rates small (< 0.6°/s, measured 0.42).
    for &k in &last {
        let w = ser.omega_ib_b[k].map(f64::to_degrees);
        assert!((w[2] - 2.0).abs() < 0.2, "spin {w:?}");
        assert!(w[0].hypot(w[1]) < 0.6, "transverse {w:?}");
    }
    // Attitude knowledge (MEKF vs truth) over the last two orbits, lit or not. Measured with the CSS
    // dead-zone sigma (run.rs `CSS_DEAD_ZONE_SIGMA_RAD`): median 0.49°, max 4.3°. With a fixed 1° Sun
    // sigma the filter claimed 0.03° while 2° off, and gating plus re-inflation let it converge on
    // attitudes up to 176° wrong (max 176.5° over the same window): bounds 2° and 10°.
    let mut err: Vec<f64> = (0..ser.t_s.len())
        .filter(|&k| ser.t_s[k] >= t_end - 2.0 * period)
        .map(|k| {
            let [w, x, y, z] = ser.q_ib[k];
            let [we, xe, ye, ze] = ser.q_est_ib[k];
            let d: f64 = (w * we + x * xe + y * ye + z * ze).abs().min(1.0);
            (2.0 * d.acos()).to_degrees()
        })
        .collect();
    err.sort_by(f64::total_cmp);
    let (median, max) = (err[err.len() / 2], err[err.len() - 1]);
    println!("last two orbits: knowledge error median {median:.2} deg, max {max:.2} deg");
    assert!(median < 2.0 && max < 10.0, "median {median} max {max}");
}

/// Seed B's largest axis rate after the first orbit, laws (6)+(9) and (6)+(10), °/s (measured; see
/// `seed_b_six_days_laws_9_and_10`).
const MEASURED_MAX_RATE_DEG_S: [f64; 2] = [0.0119, 0.0131];

/// Seed B, DIGEST Part E item 24: six days, |ω_i| small, φ(Ox2, Sun) below 20°, law (10) at least as good.
#[test]
#[ignore = "six simulated days: run in release by scripts/test.sh"]
fn seed_b_six_days_laws_9_and_10() {
    let mut sc = scenario("sun-pointing-gyrostat");
    let r9 = run(&sc, &RunOptions::default()).unwrap().summary;
    sc.fsw.sun_pointing_law = SunPointingLawSpec::SeedB10;
    let r10 = run(&sc, &RunOptions::default()).unwrap().summary;
    println!("law (6)+(9):  {r9}\nlaw (6)+(10): {r10}");
    // The paper: |ω_i| < 0.01°/s. This simulator gives more, and so do the paper's own printed equations
    // (2) with its printed parameters, integrated independently (tests/tests/seed_b_reference.rs,
    // docs/seed-b-six-days.md): the excess is ω₁ alone, a forced oscillation driven by gravity gradient
    // through the dipole law (6), with ω₂, ω₃ ≤ 0.008°/s; ξ = 5e-4 instead of 1e-3 would meet the
    // paper's bound (and its mean φ ≈ 15°) but peaks φ at 21–25°. So the assertion is the measured level
    // per law, MEASURED_MAX_RATE_DEG_S, within 3 %: ten times the figure's sensitivity to what
    // legitimately differs between implementations (the 1 Hz hold, the node frame, a 10 % density: each
    // ≤ 0.2 %, seed_b_reference.rs), and a fifth of the gap to the paper's 0.01°/s.
    for (r, law, want) in [
        (&r9, "law (9)", MEASURED_MAX_RATE_DEG_S[0]),
        (&r10, "law (10)", MEASURED_MAX_RATE_DEG_S[1]),
    ] {
        assert_eq!(
            r.mode_timeline.len(),
            1,
            "stayed in sun pointing: {:?}",
            r.mode_timeline
        );
        assert!(r.sun_angle_max_deg.unwrap() < 20.0, "{r}");
        let rate = r.sun_pointing_max_axis_rate_deg_s.unwrap();
        assert!(
            (rate / want - 1.0).abs() < 0.03,
            "{law}: {rate} vs {want}: {r}"
        );
    }
    // Measured mean φ: 4.18° (law 9), 3.44° (law 10); max 9.8° and 9.3° (the paper: below 20°, mean ≈ 15°).
    assert!(r10.sun_angle_mean_deg.unwrap() <= r9.sun_angle_mean_deg.unwrap());
}

/// Seed A §A.4–A.6: with the centre of pressure behind the centre of mass (x_d < 0) the 3U at 300 km keeps
/// its long axis near the flow (an undamped oscillation: no damper on board); with it ahead (x_d > 0) the
/// same release turns over.
#[test]
#[ignore = "two 6 h runs: run in release by scripts/test.sh"]
fn passive_aero_3u_stable_only_with_cop_behind() {
    let sc = scenario("passive-aero-3u");
    let stable = run(&sc, &RunOptions::default()).unwrap().summary;
    let mut flipped = sc.clone();
    flipped.spacecraft.cop_offset_b_m[0] = 0.01;
    let unstable = run(&flipped, &RunOptions::default()).unwrap().summary;
    println!("x_d = -1 cm: {stable}\nx_d = +1 cm: {unstable}");
    // Measured 63° (x_d < 0) against a turn-over beyond 90° (x_d > 0).
    assert!(stable.attack_angle_max_late_deg < 80.0, "{stable}");
    assert!(unstable.attack_angle_max_late_deg > 100.0, "{unstable}");
}

/// Seed A (10a) → (10b) in the closed loop (DIGEST A.11): re-planned inverse dynamics, f32 flight code.
/// With perfect knowledge the manoeuvre ends on target (the onboard model omits GG and aero, the
/// re-planning absorbs them); with the MEKF's knowledge (≈ 1.5° RMS here) the final Φ is bounded by it.
#[test]
fn reorientation_3u_reaches_10b() {
    let sc = scenario("reorientation-3u");
    let est = run(&sc, &RunOptions::default()).unwrap().summary;
    let mut perfect = sc.clone();
    perfect.fsw.knowledge = Knowledge::Perfect;
    let ideal = run(&perfect, &RunOptions::default()).unwrap().summary;
    println!("estimated: {est}\nperfect: {ideal}");
    // Measured 0.002° and 1.36°; the manoeuvre itself is 119.2°.
    assert!(ideal.reorientation_error_deg.unwrap() < 0.05, "{ideal}");
    assert!(est.reorientation_error_deg.unwrap() < 3.0, "{est}");
    let mut no_torque = sc.clone();
    no_torque.actuators.torque_limit_nm = Some([1e-9; 3]);
    let stuck = run(&no_torque, &RunOptions::default()).unwrap().summary;
    assert!(stuck.reorientation_error_deg.unwrap() > 100.0, "{stuck}");
}
