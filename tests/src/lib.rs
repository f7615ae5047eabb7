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

/// One row of the CSV that `adcs_sim::mc::monte_carlo` writes, with what the run had drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct McRow {
    /// The run's seed.
    pub seed: u64,
    /// Time to |ω| < 1°/s, if reached, s.
    pub time_to_1deg_s: Option<f64>,
    /// Mode at the end of the run (`"safe"`, `"detumble"`, ...).
    pub final_mode: String,
    /// The failed rods, e.g. `"xz"` (empty: none).
    pub failed_rods: String,
    /// The magnetometer's drawn failure: mode (`"dead"`, `"frozen"`) and time, s.
    pub mag_failure: Option<(String, f64)>,
    /// When the flight software declared the magnetometer failed, s.
    pub mag_declared_s: Option<f64>,
    /// The gyro's drawn failure: mode and time, s.
    pub gyro_failure: Option<(String, f64)>,
    /// When the flight software declared the gyro failed, s.
    pub gyro_declared_s: Option<f64>,
}

/// The rows of a Monte Carlo CSV (panics on a malformed file or an unexpected header: a test failure).
pub fn read_mc_csv(path: &std::path::Path) -> Vec<McRow> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{}: no column {name}", path.display()))
    };
    let (seed, t1, mode, rods) = (
        col("seed"),
        col("time_to_1deg_s"),
        col("final_mode"),
        col("failed_rods"),
    );
    let (mag, mag_at, mag_t, gyro, gyro_at, gyro_t) = (
        col("mag_failure"),
        col("mag_failure_time_s"),
        col("mag_declared_s"),
        col("gyro_failure"),
        col("gyro_failure_time_s"),
        col("gyro_declared_s"),
    );
    let time = |s: &str| -> Option<f64> {
        (!s.is_empty()).then(|| s.parse().unwrap_or_else(|e| panic!("{s}: {e}")))
    };
    let failure = |mode: &str, at: &str| -> Option<(String, f64)> {
        (!mode.is_empty()).then(|| (mode.to_owned(), time(at).expect("a failure has its time")))
    };
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), header.len(), "{}: {l}", path.display());
            McRow {
                seed: f[seed].parse().unwrap(),
                time_to_1deg_s: time(f[t1]),
                final_mode: f[mode].to_owned(),
                failed_rods: f[rods].to_owned(),
                mag_failure: failure(f[mag], f[mag_at]),
                mag_declared_s: time(f[mag_t]),
                gyro_failure: failure(f[gyro], f[gyro_at]),
                gyro_declared_s: time(f[gyro_t]),
            }
        })
        .collect()
}
