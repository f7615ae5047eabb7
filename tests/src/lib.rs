//! `adcs-validation`: the papers' testable claims (DIGEST Part E) and validation against external truth.
//! The tests live in `tests/tests/`; this library holds helpers they share.

/// Degrees to radians.
pub fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// A shipped scenario, `scenarios/<name>.toml`, loaded and validated (panics with the error otherwise: a
/// shipped scenario that does not load is a test failure).
///
/// ```
/// let sc = adcs_validation::shipped_scenario("detumble-3u");
/// assert_eq!(sc.name, "detumble-3u");
/// ```
pub fn shipped_scenario(name: &str) -> adcs_sim::scenario::Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(format!("{name}.toml"));
    let src = adcs_sim::scenario::Source::from_path(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    adcs_sim::scenario::Scenario::load(&src).unwrap_or_else(|e| panic!("{e}"))
}

/// `(topic, log_time ns, JSON payload)` of every message of an MCAP log written by `adcs-sim` (panics on an
/// unreadable file: a test failure).
pub fn read_mcap(path: &std::path::Path) -> Vec<(String, u64, serde_json::Value)> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    mcap::MessageStream::new(&bytes)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .map(|m| {
            let m = m.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let json = serde_json::from_slice(&m.data)
                .unwrap_or_else(|e| panic!("{}: {} payload: {e}", path.display(), m.channel.topic));
            (m.channel.topic.clone(), m.log_time, json)
        })
        .collect()
}
