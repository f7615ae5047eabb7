//! Value parsers of the command-line arguments: each refuses what it cannot use (non-finite, out of
//! range, not a number) with the allowed range, and clap turns the refusal into exit status 2 with a
//! message naming the argument.

/// Longest `--duration`, s: the scenario file's own bound on `duration_s`.
pub use adcs_sim::scenario::MAX_DURATION_S;

/// `--duration`: a finite number of seconds in (0, [`MAX_DURATION_S`]].
pub fn duration_s(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("not a number of seconds; allowed (0, {MAX_DURATION_S:e}] s"))?;
    if !x.is_finite() || x <= 0.0 || x > MAX_DURATION_S {
        return Err(format!("out of range; allowed (0, {MAX_DURATION_S:e}] s"));
    }
    Ok(x)
}

/// `--seed`: an integer in 0 to 2^64 - 1.
pub fn seed(text: &str) -> Result<u64, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("not an integer in range; allowed 0 to {}", u64::MAX))
}

/// `--runs`: an integer in 1 to [`adcs_sim::mc::MAX_RUNS`].
pub fn runs(text: &str) -> Result<usize, String> {
    let max = adcs_sim::mc::MAX_RUNS;
    let allowed = format!("allowed 1 to {max}");
    let n: u64 = text
        .trim()
        .parse()
        .map_err(|_| format!("not a whole number; {allowed}"))?;
    match usize::try_from(n) {
        Ok(n) if (1..=max).contains(&n) => Ok(n),
        _ => Err(format!("out of range; {allowed}")),
    }
}

/// `--format` of `mc`: `csv`. Parquet is refused with where to get it: a Rust Parquet writer would
/// add about a minute of CPU to a clean build of the simulator (docs/monte-carlo.md), so the Python
/// package writes it.
pub fn format(text: &str) -> Result<String, String> {
    match text.trim() {
        "csv" => Ok("csv".into()),
        "parquet" => Err("parquet is written by the Python package, not the CLI: \
             adcs.monte_carlo(scenario, runs, parquet=\"x.parquet\") (pip install \"adcs[parquet]\"), or \
             convert the CSV with adcs.read_campaign(\"x.csv\").to_parquet(...); allowed: csv"
            .into()),
        _ => Err("allowed: csv (parquet from the Python package)".into()),
    }
}

/// `--mc-run SEED:I`: a campaign's base seed and a run index in 0 to [`adcs_sim::mc::MAX_RUNS`) .
pub fn mc_run(text: &str) -> Result<(u64, usize), String> {
    let max = adcs_sim::mc::MAX_RUNS;
    let allowed = format!(
        "expected SEED:I, SEED a whole number, I from 0 to {}",
        max - 1
    );
    let (seed, k) = text.trim().split_once(':').ok_or_else(|| allowed.clone())?;
    let seed: u64 = seed
        .trim()
        .parse()
        .map_err(|_| format!("SEED: {allowed}"))?;
    let k: usize = k.trim().parse().map_err(|_| format!("I: {allowed}"))?;
    if k >= max {
        return Err(format!("I out of range; {allowed}"));
    }
    Ok((seed, k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_name_their_range() {
        assert_eq!(seed(" 18446744073709551615 "), Ok(u64::MAX));
        for bad in ["-1", "18446744073709551616", "1.5", "x", ""] {
            let e = seed(bad).unwrap_err();
            assert!(
                e.contains("allowed 0 to 18446744073709551615"),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn the_parquet_refusal_names_the_python_argument() {
        let e = format("parquet").unwrap_err();
        assert!(e.contains("parquet=\"x.parquet\""), "{e}");
    }

    #[test]
    fn durations_must_be_finite_positive_and_bounded() {
        for ok in ["1", "0.1", " 600 ", "1e8", "86400.5"] {
            assert!(duration_s(ok).is_ok(), "{ok}");
        }
        for bad in [
            "0",
            "-0",
            "-1",
            "nan",
            "NaN",
            "inf",
            "-inf",
            "1e300",
            "1e12",
            "1.0000001e8",
            "",
            "ten",
            "1s",
            "0x10",
        ] {
            let e = duration_s(bad).unwrap_err();
            assert!(e.contains("(0, 1e8] s"), "{bad}: {e}");
        }
    }

    #[test]
    fn runs_must_be_a_bounded_positive_integer() {
        assert_eq!(runs("1"), Ok(1));
        assert_eq!(runs("100000"), Ok(100_000));
        for bad in [
            "0",
            "-1",
            "100001",
            "18446744073709551615",
            "18446744073709551616",
            "1e3",
            "2.5",
            "",
            "many",
        ] {
            let e = runs(bad).unwrap_err();
            assert!(e.contains("allowed 1 to 100000"), "{bad}: {e}");
        }
    }

    #[test]
    fn mc_run_is_a_seed_and_an_index() {
        assert_eq!(mc_run("8:1"), Ok((8, 1)));
        assert_eq!(mc_run(" 18446744073709551615 : 0 "), Ok((u64::MAX, 0)));
        for bad in ["8", "8:", ":1", "-1:2", "8:-1", "8:100000", "a:b", "8:1:2"] {
            let e = mc_run(bad).unwrap_err();
            assert!(e.contains("SEED:I"), "{bad}: {e}");
        }
    }

    #[test]
    fn the_cli_table_format_is_csv_and_parquet_says_where_it_is() {
        assert_eq!(format("csv").as_deref(), Ok("csv"));
        assert!(format("parquet").unwrap_err().contains("Python package"));
        assert!(format("xlsx").unwrap_err().contains("allowed: csv"));
    }
}
