//! SGP4 against python-sgp4 (tests/data/sgp4_python.csv, written by scripts/gen_sgp4_reference.py):
//! the core propagator (`sgp4_near_earth`, the one flight and the Python `adcs.models.Sgp4` use) on three
//! TLEs (ISS-like, seed-B-like 546.8 × 575.2 km at 64.87°, 700 km sun-synchronous), TEME states every
//! 10 min over one day.
//!
//! Tolerance: position within 1 m, velocity within 1 mm/s of the reference in TEME (the orbit-source
//! requirement is ≤ 1 m). Both implement the same Vallado (2006) SGP4 with WGS-72; the CSV prints
//! 1e-9 km, so its rounding is negligible.

use adcs_core::models::orbit_source::Tle;
use adcs_core::models::sgp4_near_earth::{Sgp4, Sgp4Status};
use nalgebra::Vector3;

fn data(name: &str) -> String {
    std::fs::read_to_string(format!("{}/data/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// The three reference TLEs, parsed.
fn tles() -> Vec<Tle> {
    let lines: Vec<String> = data("sgp4_tles.txt").lines().map(str::to_owned).collect();
    lines
        .chunks(2)
        .map(|l| Tle::parse(l[0].as_bytes(), l[1].as_bytes()).unwrap())
        .collect()
}

/// Reference rows: (TLE index, minutes since epoch, r m, v m/s) in TEME.
fn reference() -> Vec<(usize, f64, Vector3<f64>, Vector3<f64>)> {
    data("sgp4_python.csv")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|line| {
            let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let r = Vector3::new(f[2], f[3], f[4]) * 1e3;
            let v = Vector3::new(f[5], f[6], f[7]) * 1e3;
            (f[0] as usize, f[1], r, v)
        })
        .collect()
}

#[test]
fn sgp4_matches_python_sgp4_within_1_m() {
    let sources: Vec<Sgp4> = tles().iter().map(|t| Sgp4::new(t).unwrap()).collect();
    assert_eq!(sources.len(), 3);
    let mut worst_r = [0.0_f64; 3];
    let mut worst_v = [0.0_f64; 3];
    let mut n = 0;
    for (k, minutes, r_ref, v_ref) in reference() {
        let (s, status) = sources[k].propagate_minutes(minutes);
        assert_eq!(status, Sgp4Status::Ok);
        assert!(s.valid);
        worst_r[k] = worst_r[k].max((s.r_m - r_ref).norm());
        worst_v[k] = worst_v[k].max((s.v_mps - v_ref).norm());
        // Through the Epoch API as well: same instant, same state to 1 µm (time rounding only).
        let e = sources[k].epoch().add_seconds(minutes * 60.0);
        assert!((sources[k].state_teme(e).r_m - s.r_m).norm() < 1e-6);
        n += 1;
    }
    assert_eq!(n, 3 * 145);
    println!("SGP4 vs python-sgp4, max |dr| m per TLE: {worst_r:?}, max |dv| m/s: {worst_v:?}");
    for (r, v) in worst_r.iter().zip(worst_v) {
        assert!(*r < 1.0 && v < 1e-3, "{worst_r:?} {worst_v:?}");
    }
}

#[test]
fn seed_b_like_tle_has_the_stated_orbit() {
    // The constructed TLE: perigee/apogee heights within 5 km of 546.8 / 575.2 km over a day (SGP4's
    // mean elements differ from osculating ones by J2 short-period terms of a few km).
    let tle = tles()[1];
    assert!((tle.inclination_rad.to_degrees() - 64.87).abs() < 1e-9);
    let src = Sgp4::new(&tle).unwrap();
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for i in 0..1440 {
        let r = src.state_teme_minutes(i as f64).r_m.norm() / 1e3 - 6378.135;
        lo = lo.min(r);
        hi = hi.max(r);
    }
    println!("seed-B-like TLE: radius − 6378.135 km over a day in [{lo:.1}, {hi:.1}] km");
    assert!(
        lo > 530.0 && lo < 560.0 && hi > 560.0 && hi < 590.0,
        "{lo} {hi}"
    );
}
