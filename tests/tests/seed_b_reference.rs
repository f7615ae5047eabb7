//! Seed B's six-day Sun-pointing run (DIGEST B.6, Part E item 24) against an independent integration of the
//! paper's printed equations (2) with laws (6)+(9) and (6)+(10): tests/data/seed_b_eq2_reference.csv,
//! written by scripts/gen_seed_b_reference.py (numpy/scipy DOP853 or RK4, ppigrf IGRF-14, pymsis
//! NRLMSISE-00, Astronomical Almanac Sun, J2 orbit; see docs/seed-b-six-days.md).
//!
//! adcs-sim with perfect knowledge gives its law the exact Sun direction in body axes (the truth attitude
//! and ephemeris, as the paper's law uses s), the node in GCRF and the law at 1 Hz with a zero-order hold:
//! the reference rows `gcrfzoh9`/`gcrfzoh10` have the same inputs, so they check the simulator's dynamics,
//! environment and law closure. Rows `csszoh9`/`csszoh10` feed the reference law the coarse-sun-sensor
//! vector instead (six cosine diodes with 85° fields of view: |s_i| < cos 85° reads 0, a ±5° dead zone on
//! s₁ and s₃, the very error signals of laws (9) and (10)), which is what the simulator did before this
//! reference found it; they are printed, and they lie outside the tolerances, so the comparison can fail.
//!
//! Tolerances (sim against `gcrfzoh*`), from the reference's own sensitivity to inputs that legitimately
//! differ between the two implementations (figures from the reference file):
//! * phi mean (sunlit): 0.05°. Node of date vs GCRF (ψ differs by 0.06°) moves it by ≤ 0.009°; the whole
//!   aerodynamic torque by 0.19°, so a 10 % density difference by ~0.02°; the 1 Hz hold by ≤ 0.004°;
//!   J2 vs J2..J4 by 0.001°.
//! * phi max (sunlit): 0.2°. The node frame moves it by ≤ 0.08°, the hold by ≤ 0.03° (a one-orbit peak is
//!   more sensitive than a mean).
//! * max axis rate after the first orbit: 1 % relative. The hold moves it by 0.1 %, the node frame by
//!   0.2 %, the whole aerodynamic torque by 1.5 % (10 % density: 0.15 %).
//!
//! Measured: see the test output (`--nocapture`) and docs/seed-b-six-days.md.

use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use std::collections::HashMap;
use std::path::Path;

/// `(case, window)` → [max ω1, ω2, ω3, max axis (°/s), φ mean lit, φ max lit, φ mean all, φ max all (°)].
fn reference() -> HashMap<(String, String), Vec<f64>> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/seed_b_eq2_reference.csv"
    ))
    .unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = f[4..].iter().map(|x| x.parse().unwrap()).collect();
            ((f[0].to_owned(), f[3].to_owned()), v)
        })
        .collect()
}

fn row<'a>(r: &'a HashMap<(String, String), Vec<f64>>, case: &str, window: &str) -> &'a [f64] {
    r.get(&(case.to_owned(), window.to_owned()))
        .unwrap_or_else(|| panic!("reference row {case}/{window} missing"))
}

const PHI_MEAN_TOL_DEG: f64 = 0.05;
const PHI_MAX_TOL_DEG: f64 = 0.2;
const RATE_REL_TOL: f64 = 0.01;

/// The reference file holds every row the comparison and docs/seed-b-six-days.md use, and the tolerance
/// argument holds in it: the 1 Hz hold moves the continuous-law figures by well under the tolerances.
#[test]
fn reference_table_complete_and_hold_negligible() {
    let r = reference();
    for (cont, held) in [
        ("base9", "zoh9"),
        ("base10", "zoh10"),
        ("css9", "csszoh9"),
        ("css10", "csszoh10"),
        ("gcrf9", "gcrfzoh9"),
        ("gcrf10", "gcrfzoh10"),
    ] {
        let (a, b) = (
            row(&r, cont, "after_orbit_1"),
            row(&r, held, "after_orbit_1"),
        );
        let (ar, br) = (row(&r, cont, "run"), row(&r, held, "run"));
        assert!(
            (a[3] / b[3] - 1.0).abs() < RATE_REL_TOL / 2.0,
            "{cont}: {a:?} {b:?}"
        );
        assert!(
            (ar[4] - br[4]).abs() < PHI_MEAN_TOL_DEG / 2.0,
            "{cont}: {ar:?} {br:?}"
        );
        assert!(
            (ar[5] - br[5]).abs() < PHI_MAX_TOL_DEG / 2.0,
            "{cont}: {ar:?} {br:?}"
        );
    }
    for case in [
        "xi5e-4_9",
        "xi5e-4_10",
        "ideal7_9",
        "x1neg9",
        "relgw9",
        "nogg9",
    ] {
        for d in 1..=6 {
            row(&r, case, &format!("day{d}"));
        }
    }
}

/// adcs-sim's six-day seed B runs (laws 9 and 10) against the independent reference with the same inputs.
#[test]
#[ignore = "two six-day simulations: run in release by scripts/test.sh"]
fn seed_b_six_days_match_independent_reference() {
    let r = reference();
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/sun-pointing-gyrostat.toml");
    let mut sc = Scenario::load(&Source::from_path(&path).unwrap()).unwrap();
    for (law, case, css) in [
        ("seed_b_9", "gcrfzoh9", "csszoh9"),
        ("seed_b_10", "gcrfzoh10", "csszoh10"),
    ] {
        sc.fsw.sun_pointing_law = law.parse().unwrap();
        let s = run(&sc, &RunOptions::default()).unwrap().summary;
        let (rate, mean, max) = (
            s.sun_pointing_max_axis_rate_deg_s.unwrap(),
            s.sun_angle_mean_deg.unwrap(),
            s.sun_angle_max_deg.unwrap(),
        );
        let (ref_rate, ref_run) = (row(&r, case, "after_orbit_1")[3], row(&r, case, "run"));
        let (css_rate, css_run) = (row(&r, css, "after_orbit_1")[3], row(&r, css, "run"));
        println!(
            "{law}: sim rate {rate:.5} deg/s, phi mean {mean:.3}, max {max:.3} deg | reference {case}: \
             {ref_rate:.5}, {:.3}, {:.3} | the same law fed the CSS vector ({css}): {css_rate:.5}, {:.3}, {:.3}",
            ref_run[4], ref_run[5], css_run[4], css_run[5]
        );
        // The comparison discriminates: the dead-zoned Sun input moves the reference beyond the tolerances.
        assert!((css_run[4] - ref_run[4]).abs() > PHI_MEAN_TOL_DEG, "{css}");
        assert!((css_rate / ref_rate - 1.0).abs() > RATE_REL_TOL, "{css}");
        assert!((rate / ref_rate - 1.0).abs() < RATE_REL_TOL, "{law}: {s}");
        assert!((mean - ref_run[4]).abs() < PHI_MEAN_TOL_DEG, "{law}: {s}");
        assert!((max - ref_run[5]).abs() < PHI_MAX_TOL_DEG, "{law}: {s}");
    }
}
