//! Property test of the scenario parser and validation over mutations of the shipped scenarios: a value
//! replaced by a wrong type, a wrong-length array, an out-of-range, huge, zero, negative or non-finite
//! number; a key deleted or duplicated; a table header deleted; random bytes inserted.
//!
//! For every mutant: loading never panics; a refusal names the file, a line of the file and a non-empty
//! field; and a mutant that loads also starts a run (one flight step, no log) without a configuration
//! error, i.e. `check` accepts nothing that `run` refuses.
//!
//! `CASES` mutants per run keep it to a few seconds in CI; `PROPTEST_CASES=20000` runs a longer campaign
//! (proptest reads it when the config does not set `cases`, so the test honours it explicitly).

use adcs_sim::run::{RunError, RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use proptest::prelude::*;
use std::path::Path;

/// Mutants per CI run.
const CASES: u32 = 256;

const SHIPPED: [&str; 4] = [
    "detumble-3u",
    "passive-aero-3u",
    "reorientation-3u",
    "sun-pointing-gyrostat",
];

fn shipped(i: usize) -> String {
    let p =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{}.toml", SHIPPED[i]));
    std::fs::read_to_string(p).unwrap()
}

/// A mutation of one scenario text.
#[derive(Debug, Clone)]
enum Mutation {
    /// The value of the `n`-th `key = value` line replaced.
    Value(usize, String),
    /// The `n`-th `key = value` line scaled (numbers and arrays of numbers): `x * factor`.
    Scale(usize, f64),
    /// The `n`-th `key = value` line deleted.
    Delete(usize),
    /// The `n`-th `key = value` line written twice.
    Duplicate(usize),
    /// The `n`-th table header deleted (its keys join the table above).
    DeleteHeader(usize),
    /// Random bytes (lossily UTF-8) inserted at a fraction of the text.
    Bytes(f64, Vec<u8>),
}

fn wrong_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("\"abc\"".to_owned()),
        Just("\"\"".to_owned()),
        Just("true".to_owned()),
        Just("[]".to_owned()),
        Just("[1.0]".to_owned()),
        Just("[1.0, 2.0, 3.0, 4.0, 5.0]".to_owned()),
        Just("[0.005, 0.025, 0.025, -1.0, \"garbage\", true]".to_owned()),
        Just("[nan, 1.0, 1.0]".to_owned()),
        Just("[0.0, 0.0, 0.0, 0.0]".to_owned()),
        Just("{ a = 1 }".to_owned()),
        Just("nan".to_owned()),
        Just("inf".to_owned()),
        Just("-inf".to_owned()),
        Just("0".to_owned()),
        Just("0.0".to_owned()),
        Just("-1".to_owned()),
        Just("1e308".to_owned()),
        Just("-1e308".to_owned()),
        Just("18446744073709551616".to_owned()),
        Just("1979-05-27T07:32:00Z".to_owned()),
        Just("\"x\"".to_owned()),
        Just("\"2024-13-01T00:00:00Z\"".to_owned()),
        Just("\"1899-12-31T23:59:59Z\"".to_owned()),
        Just("\"../../escaped\"".to_owned()),
        (-1e6f64..1e6).prop_map(|x| format!("{x:e}")),
        (-100i64..100_000).prop_map(|n| n.to_string()),
        prop::array::uniform3(-1e4f64..1e4).prop_map(|a| format!("[{}, {}, {}]", a[0], a[1], a[2])),
        prop::array::uniform4(-2f64..2.0)
            .prop_map(|a| format!("[{}, {}, {}, {}]", a[0], a[1], a[2], a[3])),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let n = 0usize..200;
    prop_oneof![
        4 => (n.clone(), wrong_value()).prop_map(|(i, v)| Mutation::Value(i, v)),
        3 => (n.clone(), prop_oneof![
            Just(0.0), Just(-1.0), Just(1e-9), Just(1e9), Just(f64::NAN), 0.0f64..10.0
        ])
        .prop_map(|(i, f)| Mutation::Scale(i, f)),
        2 => n.clone().prop_map(Mutation::Delete),
        1 => n.clone().prop_map(Mutation::Duplicate),
        1 => n.prop_map(Mutation::DeleteHeader),
        1 => (0.0f64..1.0, prop::collection::vec(any::<u8>(), 1..12))
            .prop_map(|(at, b)| Mutation::Bytes(at, b)),
    ]
}

/// `x * factor` for every number of a value (integers stay integers), other values unchanged.
fn scaled(value: &str, factor: f64) -> String {
    let v = value.trim();
    let one = |t: &str| -> String {
        let t = t.trim();
        if let Ok(i) = t.parse::<i64>() {
            return format!("{}", ((i as f64) * factor).round() as i64);
        }
        match t.parse::<f64>() {
            Ok(x) => {
                let y = x * factor;
                if y.is_nan() {
                    "nan".into()
                } else if y.is_infinite() {
                    if y > 0.0 { "inf".into() } else { "-inf".into() }
                } else {
                    format!("{y:e}")
                }
            }
            Err(_) => t.to_owned(),
        }
    };
    match v.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
        Some(inner) => format!(
            "[{}]",
            inner.split(',').map(one).collect::<Vec<_>>().join(", ")
        ),
        None => one(v),
    }
}

fn apply(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let is_key = |l: &str| {
        let t = l.trim_start();
        !t.starts_with('#') && !t.starts_with('[') && t.contains('=')
    };
    let keys: Vec<usize> = (0..lines.len()).filter(|&i| is_key(lines[i])).collect();
    let headers: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i].trim_start().starts_with('['))
        .collect();
    let mut out: Vec<String> = lines.iter().map(|l| (*l).to_owned()).collect();
    match m {
        Mutation::Value(n, v) => {
            let i = keys[n % keys.len()];
            let k = lines[i].split('=').next().unwrap_or("");
            out[i] = format!("{k}= {v}");
        }
        Mutation::Scale(n, f) => {
            let i = keys[n % keys.len()];
            if let Some((k, v)) = lines[i].split_once('=') {
                out[i] = format!("{k}= {}", scaled(v, *f));
            }
        }
        Mutation::Delete(n) => {
            out.remove(keys[n % keys.len()]);
        }
        Mutation::Duplicate(n) => {
            let i = keys[n % keys.len()];
            out.insert(i, lines[i].to_owned());
        }
        Mutation::DeleteHeader(n) => {
            out.remove(headers[n % headers.len()]);
        }
        Mutation::Bytes(at, b) => {
            let mut s = out.join("\n");
            let mut k = ((s.len() as f64) * at) as usize;
            while !s.is_char_boundary(k) {
                k -= 1;
            }
            s.insert_str(k, &String::from_utf8_lossy(b));
            return s;
        }
    }
    out.join("\n") + "\n"
}

/// Loads a mutant and checks the properties; returns whether it loaded.
fn check_mutant(text: &str) -> Result<bool, TestCaseError> {
    let src = Source::from_text(text);
    match Scenario::load(&src) {
        Err(e) => {
            let n_lines = text.lines().count().max(1);
            prop_assert_eq!(&e.file, "<string>");
            prop_assert!(!e.field.is_empty(), "no field: {e}");
            prop_assert!(
                (1..=n_lines + 1).contains(&e.line),
                "line {} of {n_lines}: {e}",
                e.line
            );
            prop_assert!(!e.message.is_empty(), "no message: {e}");
            Ok(false)
        }
        Ok(sc) => {
            // One flight step: the run builds every configuration before it.
            let opts = RunOptions {
                duration_s: Some(1.0 / sc.fsw.rate_hz),
                ..RunOptions::default()
            };
            match run(&sc, &opts) {
                Err(e @ (RunError::Scenario(_) | RunError::Config { .. })) => Err(
                    TestCaseError::fail(format!("check accepted, run refused: {e}")),
                ),
                _ => Ok(true),
            }
        }
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CASES)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenarios_are_refused_with_a_location_or_run(
        which in 0usize..SHIPPED.len(),
        muts in prop::collection::vec(mutation(), 1..4),
    ) {
        let mut text = shipped(which);
        for m in &muts {
            text = apply(&text, m);
        }
        check_mutant(&text)?;
    }
}

/// The generator reaches both outcomes: some mutants load (and run), most are refused.
#[test]
fn the_mutations_produce_both_outcomes() {
    let base = shipped(0);
    let ok = check_mutant(&apply(&base, &Mutation::Scale(usize::MAX, 1.0))).unwrap();
    assert!(ok, "an identity scaling keeps the scenario valid");
    let refused = !check_mutant(&apply(&base, &Mutation::Value(3, "\"abc\"".into()))).unwrap();
    assert!(refused, "a string for a number is refused");
}
