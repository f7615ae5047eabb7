//! docs/scenario-format.md (written by scripts/gen_scenario_doc.py from the schema's doc comments) lists
//! every key that a shipped scenario uses, under its table, so a newcomer reading the doc sees every knob
//! the examples turn.

use std::collections::BTreeSet;
use std::path::Path;

/// `(table, key)` of every `key = value` line of a TOML file (tables `[name]`; top level `""`).
fn keys(text: &str) -> BTreeSet<(String, String)> {
    let mut table = String::new();
    let mut out = BTreeSet::new();
    for line in text.lines().map(str::trim) {
        if line.starts_with('#') || line.is_empty() {
            continue;
        }
        if let Some(t) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            table = t.to_owned();
        } else if let Some((k, _)) = line.split_once('=') {
            out.insert((table.clone(), k.trim().to_owned()));
        }
    }
    out
}

/// `(table, key)` of the doc's tables (`## [name]` sections, `` | `key` `` rows; the top level is the first).
fn documented(doc: &str) -> BTreeSet<(String, String)> {
    let mut table = String::new();
    let mut out = BTreeSet::new();
    for line in doc.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            table = h
                .strip_prefix('[')
                .and_then(|h| h.strip_suffix(']'))
                .unwrap_or("")
                .to_owned();
        } else if let Some((k, _)) = line.strip_prefix("| `").and_then(|r| r.split_once('`')) {
            out.insert((table.clone(), k.to_owned()));
        }
    }
    out
}

#[test]
fn every_shipped_scenario_key_is_documented() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let doc = documented(&std::fs::read_to_string(root.join("docs/scenario-format.md")).unwrap());
    // The doc covers the schema's ten tables (a truncated doc would list far fewer keys).
    assert!(doc.len() > 60, "{} keys documented", doc.len());
    let mut seen = 0;
    for entry in std::fs::read_dir(root.join("scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            for k in keys(&std::fs::read_to_string(&path).unwrap()) {
                assert!(
                    doc.contains(&k),
                    "{}: [{}] {} is not in docs/scenario-format.md (run scripts/gen_scenario_doc.py)",
                    path.display(),
                    k.0,
                    k.1
                );
                seen += 1;
            }
        }
    }
    assert!(seen > 100, "{seen} keys read from the shipped scenarios");
}

/// The doc's row of `key` in `table` (`""`: the top level).
fn row<'a>(doc: &'a str, table: &str, key: &str) -> &'a str {
    let mut current = "";
    for line in doc.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            current = h
                .strip_prefix('[')
                .and_then(|h| h.strip_suffix(']'))
                .unwrap_or("");
        } else if current == table && line.starts_with(&format!("| `{key}`")) {
            return line;
        }
    }
    panic!("[{table}] {key} is not in docs/scenario-format.md")
}

#[test]
fn every_string_key_lists_its_allowed_values() {
    use adcs_sim::scenario::{
        AeroModel, AtmosphereModel, BodyAxis, FlightScalar, GravityModel, InitialAttitude,
        InitialMode, Knowledge, SensorFailure, SunPointingLawSpec,
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let doc = std::fs::read_to_string(root.join("docs/scenario-format.md")).unwrap();
    fn vals<E: Copy>(all: &[E], name: fn(E) -> &'static str) -> Vec<&'static str> {
        all.iter().map(|v| name(*v)).collect()
    }
    let keys = [
        (
            "orbit",
            "gravity",
            vals(GravityModel::ALL, GravityModel::as_str),
        ),
        (
            "spacecraft",
            "aero",
            vals(AeroModel::ALL, AeroModel::as_str),
        ),
        (
            "initial",
            "attitude",
            vals(InitialAttitude::ALL, InitialAttitude::as_str),
        ),
        (
            "environment",
            "atmosphere",
            vals(AtmosphereModel::ALL, AtmosphereModel::as_str),
        ),
        (
            "sensors",
            "mag_failure",
            vals(SensorFailure::ALL, SensorFailure::as_str),
        ),
        (
            "sensors",
            "gyro_failure",
            vals(SensorFailure::ALL, SensorFailure::as_str),
        ),
        (
            "actuators",
            "failed_rods",
            vals(BodyAxis::ALL, BodyAxis::as_str),
        ),
        (
            "fsw",
            "scalar",
            vals(FlightScalar::ALL, FlightScalar::as_str),
        ),
        ("fsw", "knowledge", vals(Knowledge::ALL, Knowledge::as_str)),
        (
            "fsw",
            "initial_mode",
            vals(InitialMode::ALL, InitialMode::as_str),
        ),
        (
            "fsw",
            "sun_pointing_law",
            vals(SunPointingLawSpec::ALL, SunPointingLawSpec::as_str),
        ),
        ("fsw", "spin_axis", vals(BodyAxis::ALL, BodyAxis::as_str)),
    ];
    for (table, key, values) in keys {
        let r = row(&doc, table, key);
        for v in values {
            assert!(
                r.contains(&format!("`{v}`")),
                "[{table}] {key}: `{v}` not listed in docs/scenario-format.md: {r}"
            );
        }
    }
}
