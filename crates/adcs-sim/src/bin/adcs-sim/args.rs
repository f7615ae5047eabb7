//! Value parsers of the command-line arguments: each refuses what it cannot use (non-finite, out of
//! range, not a number) with the allowed range, and clap turns the refusal into exit status 2 with a
//! message naming the argument.

/// Longest `--duration`, s: the scenario file's own bound on `duration_s`.
pub const MAX_DURATION_S: f64 = 1e8;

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
