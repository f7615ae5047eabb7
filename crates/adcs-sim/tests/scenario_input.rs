//! Scenario input: every refusal names the file, the line and the dotted field with what is allowed;
//! `check` (`Scenario::load`) refuses what a run would refuse; files that are not scenario files are
//! refused clearly; a `name` stays a plain file name; epochs outside the field model's table warn.

use adcs_sim::scenario::{
    FILE_FIELD, MAX_SCENARIO_BYTES, Scenario, ScenarioError, Source, Strictness,
};
use std::path::{Path, PathBuf};

fn shipped(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}.toml"));
    std::fs::read_to_string(p).unwrap()
}

/// `text` with `key = value` in `table` (`""`: the top level), replacing the key's line or adding it
/// at the table's start.
fn set(text: &str, table: &str, key: &str, value: &str) -> String {
    let mut out = Vec::new();
    let mut current = String::new();
    let mut done = false;
    let new_line = format!("{key} = {value}");
    if table.is_empty()
        && !text
            .lines()
            .any(|l| l.trim_start().starts_with(&format!("{key} =")))
    {
        out.push(new_line.clone());
        done = true;
    }
    for line in text.lines() {
        let t = line.trim();
        if let Some(h) = t.strip_prefix('[').and_then(|h| h.strip_suffix(']')) {
            current = h.to_owned();
            out.push(line.to_owned());
            if current == table && !done && !text_has(text, table, key) {
                out.push(new_line.clone());
                done = true;
            }
            continue;
        }
        if current == table && t.split('=').next().is_some_and(|k| k.trim() == key) {
            out.push(new_line.clone());
            done = true;
            continue;
        }
        out.push(line.to_owned());
    }
    if !done {
        out.push(format!("[{table}]"));
        out.push(new_line);
    }
    out.join("\n") + "\n"
}

fn text_has(text: &str, table: &str, key: &str) -> bool {
    let mut current = String::new();
    text.lines().any(|line| {
        let t = line.trim();
        if let Some(h) = t.strip_prefix('[').and_then(|h| h.strip_suffix(']')) {
            current = h.to_owned();
            return false;
        }
        current == table && t.split('=').next().is_some_and(|k| k.trim() == key)
    })
}

fn load(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::load(&Source::from_text(text))
}

/// The 1-based line of `key = ` in `text`, inside the table of the dotted `field` (first match).
fn line_in(text: &str, field: &str) -> usize {
    let (table, key) = field.rsplit_once('.').unwrap_or(("", field));
    let mut current = "";
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(h) = t.strip_prefix('[').and_then(|h| h.strip_suffix(']')) {
            current = h;
        } else if current == table && t.split('=').next().is_some_and(|k| k.trim() == key) {
            return i + 1;
        }
    }
    panic!("{field} not in the text")
}

/// The 1-based line of `key = ` in `text` (first match).
fn line_of(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(&format!("{key} =")))
        .unwrap()
        + 1
}

/// Refused at `field`, on its line.
fn assert_refused(text: &str, field: &str) -> ScenarioError {
    let e = load(text).expect_err(field);
    assert_eq!(e.field, field, "{e}");
    assert_eq!(e.line, line_in(text, field), "{e}");
    e
}

/// Refused at `field`, on its line, with a message saying what is allowed.
fn assert_refused_allowed(text: &str, field: &str) -> ScenarioError {
    let e = assert_refused(text, field);
    assert!(e.message.contains("allowed"), "{e}");
    e
}

#[test]
fn shipped_scenarios_load() {
    for n in [
        "detumble-3u",
        "passive-aero-3u",
        "reorientation-3u",
        "sun-pointing-gyrostat",
    ] {
        let (sc, warnings) =
            Scenario::load_with(&Source::from_text(&shipped(n)), Strictness::Strict)
                .unwrap_or_else(|e| panic!("{n}: {e}"));
        assert_eq!(sc.name, n);
        assert!(warnings.is_empty(), "{n}: {warnings:?}");
    }
}

#[test]
fn parse_errors_name_file_line_and_field() {
    let base = shipped("detumble-3u");
    for (table, key, value, field, syntax) in [
        (
            "spacecraft",
            "inertia_kgm2",
            "\"abc\"",
            "spacecraft.inertia_kgm2",
            false,
        ),
        (
            "spacecraft",
            "mass_kg",
            "\"3\"",
            "spacecraft.mass_kg",
            false,
        ),
        ("fsw", "n_skv", "-3", "fsw.n_skv", false),
        ("fsw", "igrf_degree", "1.5", "fsw.igrf_degree", false),
        ("", "seed", "\"one\"", "seed", false),
        (
            "environment",
            "gravity_gradient",
            "1",
            "environment.gravity_gradient",
            false,
        ),
        ("orbit", "gravity", "\"newton\"", "orbit.gravity", false),
        ("fsw", "scalar", "\"f16\"", "fsw.scalar", false),
        (
            "actuators",
            "failed_rods",
            "[\"w\"]",
            "actuators.failed_rods",
            false,
        ),
        // Syntax errors: a malformed number, an unterminated string.
        ("orbit", "raan_deg", "30.0.0", "orbit.raan_deg", true),
        ("sensors", "css_noise", "\"0.005", "sensors.css_noise", true),
    ] {
        let text = set(&base, table, key, value);
        assert_eq!(field.rsplit('.').next(), Some(key));
        let e = assert_refused(&text, field);
        assert!(syntax || e.message.contains("allowed"), "{e}");
        assert_eq!(e.file, "<string>");
        assert_eq!(
            e.to_string(),
            format!("<string>:{}: {field}: {}", e.line, e.message)
        );
    }
    // A duplicated key.
    let text = base.replace("raan_deg = 30.0", "raan_deg = 30.0\nraan_deg = 31.0");
    let e = load(&text).unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.line),
        ("orbit.raan_deg", line_of(&text, "raan_deg") + 1),
        "{e}"
    );
    // A missing key: its table's line.
    let text = base.replace("inertia_kgm2 = [0.005, 0.025, 0.025]\n", "");
    let e = load(&text).unwrap_err();
    assert_eq!(e.field, "spacecraft.inertia_kgm2", "{e}");
    assert_eq!(
        e.line,
        text.lines().position(|l| l == "[spacecraft]").unwrap() + 1,
        "{e}"
    );
    // An unknown key.
    let text = set(&base, "fsw", "rate_hz_typo", "10.0");
    let e = load(&text).unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.line),
        ("fsw.rate_hz_typo", line_of(&text, "rate_hz_typo")),
        "{e}"
    );
    // Enum values list what is allowed.
    let e = load(&set(&base, "environment", "atmosphere", "\"msis\"")).unwrap_err();
    assert!(
        e.message.contains("`nrlmsise00`") && e.message.contains("`us1976`"),
        "{e}"
    );
}

#[test]
fn arrays_of_another_length_are_refused() {
    let base = shipped("detumble-3u");
    for v in [
        "[0.005, 0.025, 0.025, -1.0, \"garbage\", true]",
        "[0.005, 0.025, 0.025, 0.025]",
        "[0.005, 0.025]",
        "[]",
    ] {
        let text = set(&base, "spacecraft", "inertia_kgm2", v);
        assert_refused_allowed(&text, "spacecraft.inertia_kgm2");
    }
    let text = set(&base, "initial", "q_ib_wxyz", "[1.0, 0.0, 0.0, 0.0, 0.0]");
    let e = assert_refused_allowed(&text, "initial.q_ib_wxyz");
    assert!(e.message.contains("exactly 4"), "{e}");
    let text = set(
        &shipped("reorientation-3u"),
        "actuators",
        "torque_limit_nm",
        "[1e-4, 1e-4, 1e-4, 1e-4]",
    );
    assert_refused_allowed(&text, "actuators.torque_limit_nm");
}

/// Each of these passed `check` and failed only at the start of a run, without a location.
#[test]
fn check_refuses_what_run_refuses() {
    let d = shipped("detumble-3u");
    let r = shipped("reorientation-3u");
    let g = shipped("sun-pointing-gyrostat");
    let tle = set(
        &set(
            &d.replace("perigee_altitude_m = 500e3\n", ""),
            "orbit",
            "tle_line1",
            "\"1 25544U 98067A   24080.50000000  .00016717  00000-0  10270-3 0  9005\"",
        ),
        "orbit",
        "tle_line2",
        "\"2 25544  51.6416 garbage\"",
    );
    for (text, field, key) in [
        (
            set(&d, "", "epoch_utc", "\"2024-13-20T12:00:00Z\""),
            "epoch_utc",
            "epoch_utc",
        ),
        (
            set(&d, "", "epoch_utc", "\"2024-01-32T12:00:00Z\""),
            "epoch_utc",
            "epoch_utc",
        ),
        (
            set(&d, "", "epoch_utc", "\"2023-02-29T12:00:00Z\""),
            "epoch_utc",
            "epoch_utc",
        ),
        (
            set(&d, "", "epoch_utc", "\"2024-01-01T24:00:00Z\""),
            "epoch_utc",
            "epoch_utc",
        ),
        (
            set(&d, "", "epoch_utc", "\"2024-01-01T12:00:60.5Z\""),
            "epoch_utc",
            "epoch_utc",
        ),
        (tle, "orbit.tle_line1", "tle_line1"),
        (
            set(&r, "fsw", "target_q_ob_wxyz", "[nan, 0.0, 0.0, 1.0]"),
            "fsw.target_q_ob_wxyz",
            "target_q_ob_wxyz",
        ),
        (
            set(&r, "fsw", "target_q_ob_wxyz", "[inf, 0.0, 0.0, 1.0]"),
            "fsw.target_q_ob_wxyz",
            "target_q_ob_wxyz",
        ),
        (
            set(&d, "spacecraft", "drag_coefficient", "0.0"),
            "spacecraft.drag_coefficient",
            "drag_coefficient",
        ),
        (
            set(&d, "fsw", "spin_rate_deg_s", "0.0"),
            "fsw.spin_rate_deg_s",
            "spin_rate_deg_s",
        ),
        // The gyrostat's major axis is y: the default spin axis z cannot carry the safe-mode spin.
        (
            set(&g, "fsw", "spin_axis", "\"z\""),
            "fsw.spin_axis",
            "spin_axis",
        ),
        (
            set(
                &d,
                "spacecraft",
                "truth_inertia_kgm2",
                "[0.005, 0.025, 0.5]",
            ),
            "spacecraft.truth_inertia_kgm2",
            "truth_inertia_kgm2",
        ),
        (
            set(&d, "spacecraft", "inertia_kgm2", "[0.005, 0.025, 0.031]"),
            "spacecraft.inertia_kgm2",
            "inertia_kgm2",
        ),
        (
            set(&d, "actuators", "max_dipole_am2", "[1e5, 1e5, 1e5]"),
            "actuators.max_dipole_am2",
            "max_dipole_am2",
        ),
        // 300 s at 10 Hz leaves room for at most 3000 segments.
        (set(&r, "fsw", "n_skv", "5000"), "fsw.n_skv", "n_skv"),
    ] {
        assert_eq!(field.rsplit('.').next(), Some(key));
        assert_refused_allowed(&text, field);
    }
    // The bounds themselves are accepted.
    assert!(load(&set(&r, "fsw", "n_skv", "3000")).is_ok());
    assert!(
        load(&set(
            &d,
            "actuators",
            "max_dipole_am2",
            "[4000.0, 4000.0, 4000.0]"
        ))
        .is_ok()
    );
    assert!(load(&set(&g, "fsw", "spin_axis", "\"y\"")).is_ok());
}

#[test]
fn a_name_that_is_not_a_plain_file_name_is_refused() {
    let d = shipped("detumble-3u");
    for bad in [
        "\"../../escaped\"",
        "\"\"",
        "\"/tmp/x\"",
        "\"..\"",
        "\".hidden\"",
        "\"a b\"",
        "\"a\\\\b\"",
    ] {
        let text = set(&d, "", "name", bad);
        assert_refused_allowed(&text, "name");
    }
    let long = format!("\"{}\"", "a".repeat(101));
    assert_refused(&set(&d, "", "name", &long), "name");
    assert!(load(&set(&d, "", "name", "\"run_2.v3-final\"")).is_ok());
}

#[test]
fn epochs_outside_the_field_table_warn_and_strict_refuses() {
    let d = shipped("detumble-3u");
    for epoch in [
        "\"1950-01-01T00:00:00Z\"",
        "\"2035-06-01T00:00:00Z\"",
        "\"2029-12-31T23:00:00Z\"",
    ] {
        // The last starts inside the table and ends (8 h later) after it.
        let text = set(&d, "", "epoch_utc", epoch);
        let src = Source::from_text(&text);
        let (_, w) = Scenario::load_with(&src, Strictness::Lenient).unwrap();
        assert_eq!(w.len(), 1, "{epoch}: {w:?}");
        assert_eq!(
            (w[0].field.as_str(), w[0].line),
            ("epoch_utc", line_of(&text, "epoch_utc"))
        );
        assert!(w[0].message.contains("coefficients"), "{}", w[0]);
        let e = Scenario::load_with(&src, Strictness::Strict).unwrap_err();
        assert!(e.message.contains("strict"), "{e}");
    }
}

#[test]
fn files_that_are_not_scenario_files_are_refused_clearly() {
    let dir = std::env::temp_dir().join(format!("adcs-scenario-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let check = |p: &Path, what: &str| {
        let e = Source::from_path(p).unwrap_err();
        assert_eq!(e.field, FILE_FIELD, "{e}");
        assert_eq!(e.file, p.display().to_string(), "{e}");
        assert!(e.message.contains(what), "{what}: {e}");
    };
    check(&dir, "directory");
    check(Path::new("/dev/zero"), "not a regular file");
    let fifo: PathBuf = dir.join("fifo.toml");
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        check(&fifo, "not a regular file");
    }
    let big = dir.join("big.toml");
    std::fs::write(&big, vec![b' '; MAX_SCENARIO_BYTES + 1]).unwrap();
    check(&big, "allowed at most");
    check(&dir.join("missing.toml"), "cannot read");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn quaternions_whose_norm_overflows_or_underflows_are_refused_with_the_norm_range() {
    let d = shipped("detumble-3u");
    let r = shipped("reorientation-3u");
    for q in [
        "[1e300, 0.0, 0.0, 0.0]",
        "[-1e300, 0.0, 0.0, 0.0]",
        "[0.0, 0.0, 1e300, 0.0]",
        "[1e155, 1e155, 0.0, 0.0]",
        "[1e-160, 0.0, 0.0, 0.0]",
        "[0.0, 0.0, 0.0, 0.0]",
        "[1e7, 0.0, 0.0, 0.0]",
    ] {
        for (text, field) in [
            (set(&d, "initial", "q_ib_wxyz", q), "initial.q_ib_wxyz"),
            (
                set(&r, "fsw", "target_q_ob_wxyz", q),
                "fsw.target_q_ob_wxyz",
            ),
        ] {
            let e = assert_refused_allowed(&text, field);
            assert!(e.message.contains("norm in [1e-6, 1e6]"), "{q}: {e}");
        }
    }
    for q in ["[1e5, 0.0, 0.0, 0.0]", "[0.0, 1e-6, 0.0, 1e-6]"] {
        load(&set(&d, "initial", "q_ib_wxyz", q)).unwrap_or_else(|e| panic!("{q}: {e}"));
        load(&set(&r, "fsw", "target_q_ob_wxyz", q)).unwrap_or_else(|e| panic!("{q}: {e}"));
    }
}

#[test]
fn a_spacecraft_under_drag_lighter_than_a_gram_is_refused() {
    let d = shipped("detumble-3u");
    let mut messages = Vec::new();
    for m in ["1e-300", "-3.0", "0.0", "9e-4"] {
        let e = assert_refused_allowed(&set(&d, "spacecraft", "mass_kg", m), "spacecraft.mass_kg");
        assert!(e.message.contains("allowed [0.001, 1000000]"), "{m}: {e}");
        messages.push(e.message.split_once(';').unwrap().1.to_owned());
    }
    assert!(messages.iter().all(|m| *m == messages[0]), "{messages:?}");
    // One gram, the lightest accepted (the run-time drag guard's own test flies one).
    load(&set(&d, "spacecraft", "mass_kg", "1e-3")).unwrap();
}

#[test]
fn an_orbit_given_by_both_elements_and_a_tle_is_refused() {
    let d = shipped("detumble-3u");
    let both = set(
        &set(
            &d,
            "orbit",
            "tle_line1",
            "\"1 25544U 98067A   24080.50000000  .00016717  00000-0  10270-3 0  9005\"",
        ),
        "orbit",
        "tle_line2",
        "\"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815308 44441\"",
    );
    let e = assert_refused_allowed(&both, "orbit.tle_line1");
    assert!(e.message.contains("perigee_altitude_m"), "{e}");
}

#[test]
fn the_epoch_warning_judges_the_duration_actually_run() {
    let d = shipped("detumble-3u");
    // Ends in 2030 only with the longer run.
    let text = set(&d, "", "epoch_utc", "\"2029-12-31T23:50:00Z\"");
    let src = Source::from_text(&text);
    let (_, w) = Scenario::load_for_duration(&src, Strictness::Lenient, Some(1200.0)).unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(Scenario::load_for_duration(&src, Strictness::Strict, Some(1200.0)).is_err());
    // Ends inside the table with the shorter run, though the file's duration would leave it.
    let text = set(&d, "", "epoch_utc", "\"2029-12-31T23:59:00Z\"");
    let src = Source::from_text(&text);
    let (_, w) = Scenario::load_for_duration(&src, Strictness::Lenient, Some(30.0)).unwrap();
    assert!(w.is_empty(), "{w:?}");
    let (_, w) = Scenario::load_for_duration(&src, Strictness::Lenient, None).unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
}

#[test]
fn integers_the_type_cannot_hold_are_refused_with_the_key_range() {
    let d = shipped("detumble-3u");
    for v in ["-1", "99999999999999999999", "14"] {
        for (table, key) in [("fsw", "igrf_degree"), ("environment", "igrf_degree")] {
            let field = format!("{table}.{key}");
            let e = assert_refused_allowed(&set(&d, table, key, v), &field);
            assert!(e.message.contains("[1, 13]"), "{v}: {e}");
        }
    }
    let e = assert_refused_allowed(
        &set(&d, "fsw", "replan_variant", "-1"),
        "fsw.replan_variant",
    );
    assert!(e.message.contains("[1, 2]"), "{e}");
}

/// `detumble-3u` on the ISS TLE (elements removed).
fn detumble_on_a_tle() -> String {
    let d = shipped("detumble-3u").replace("perigee_altitude_m = 500e3\n", "");
    set(
        &set(
            &d,
            "orbit",
            "tle_line1",
            "\"1 25544U 98067A   24080.50000000  .00016717  00000-0  10270-3 0  9006\"",
        ),
        "orbit",
        "tle_line2",
        "\"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815308 44449\"",
    )
}

#[test]
fn a_tle_orbit_refuses_a_second_set_of_earth_constants() {
    let tle = detumble_on_a_tle();
    load(&tle).expect("the TLE scenario loads");
    // The defaults written out are the defaults: accepted.
    load(&set(&tle, "orbit", "mu_m3_s2", "3.986004415e14")).unwrap();
    load(&set(&tle, "orbit", "earth_radius_m", "6378137.0")).unwrap();
    let e = assert_refused_allowed(
        &set(&tle, "orbit", "mu_m3_s2", "3.98600436e14"),
        "orbit.mu_m3_s2",
    );
    assert!(
        e.message.contains("TLE") && e.message.contains("WGS-72"),
        "{e}"
    );
    let e = assert_refused_allowed(
        &set(&tle, "orbit", "earth_radius_m", "6378136.6"),
        "orbit.earth_radius_m",
    );
    assert!(
        e.message.contains("TLE") && e.message.contains("WGS-72"),
        "{e}"
    );
}

#[test]
fn a_perigee_under_the_reentry_floor_for_the_chosen_radius_is_refused() {
    let d = shipped("detumble-3u");
    // 6.3e6 + 100 km is 21.9 km above the WGS-84 equator: below the guard's 80 km floor; the
    // perigee must be 100 km above the equatorial radius (at the floor itself, a run re-entered
    // at 7 s).
    let low = set(
        &set(&d, "orbit", "earth_radius_m", "6.3e6"),
        "orbit",
        "perigee_altitude_m",
        "100e3",
    );
    let e = assert_refused_allowed(&low, "orbit.perigee_altitude_m");
    assert!(
        e.message.contains("re-entry") && e.message.contains("6478137"),
        "{e}"
    );
    assert_refused_allowed(
        &set(&low, "orbit", "perigee_altitude_m", "158137.0"),
        "orbit.perigee_altitude_m",
    );
    // 6.3e6 + 200 km = 6.5e6 m, 122 km above the equator: accepted.
    load(&set(&low, "orbit", "perigee_altitude_m", "200e3")).unwrap();
}

#[test]
fn sensor_failure_draws_are_refused_with_ideal_sensors() {
    let gg = shipped("bench/gg-free");
    load(&gg).unwrap();
    let e = assert_refused_allowed(
        &set(&gg, "dispersions", "sensor_failure_probability", "0.2"),
        "dispersions.sensor_failure_probability",
    );
    assert!(e.message.contains("sensors.enabled = false"), "{e}");
}

#[test]
fn the_qemu_target_is_refused_without_the_builtin_flight_cycle() {
    let gg = shipped("bench/gg-free");
    let e = assert_refused_allowed(&set(&gg, "fsw", "target", "\"qemu\""), "fsw.target");
    assert!(e.message.contains("fsw.kind = \"none\""), "{e}");
}

#[test]
fn a_user_flight_software_may_fly_on_ideal_sensors() {
    let off = set(&shipped("detumble-3u"), "sensors", "enabled", "false");
    // The built-in cycle needs the sensors; a user flight software does not.
    assert_refused_allowed(&off, "sensors.enabled");
    let sc = Scenario::load_for_user_fsw(&Source::from_text(&off)).unwrap();
    assert!(!sc.sensors.enabled);
    // Every other check still holds.
    let bad = set(&off, "fsw", "rate_hz", "0.0");
    let e = Scenario::load_for_user_fsw(&Source::from_text(&bad)).unwrap_err();
    assert_eq!(e.field, "fsw.rate_hz", "{e}");
}
