//! IGRF-14 against the reference evaluator `ppigrf` 2.1.0 (tests/data/igrf_ppigrf.csv, written by
//! scripts/gen_igrf_reference.py): 60 points, latitudes ±89.5°, heights 0–1000 km, dates 2000–2030.
//!
//! Tolerances, per component, at degree 13, on all three paths (geodetic NED, geocentric NED, ECEF):
//! * f64 within 1e-3 nT. IGRF-14 prints its coefficients to 0.01 nT (0.01 nT/yr for the secular
//!   variation), so a wrong digit in any one of them moves the field by more than this bound, and the CSV's
//!   1e-6 nT rounding is far below it. The measured residual (printed, about two thirds of the bound) is
//!   the two evaluators' own difference, deterministic: adcs-core's arithmetic is pure Rust, so it does
//!   not vary by platform; the margin is for a reordering of the sums.
//! * f32 within 0.04 nT: the single-precision rounding of a ~60 000 nT field (one f32 ulp is 0.004 nT)
//!   accumulated over the 195 terms of the degree-13 sum. The measured maximum (printed) is about two
//!   thirds of the bound; the margin again allows a reordering of the sums, each of which moves the
//!   result by a few ulps.

use adcs_core::Real;
use adcs_core::models::igrf::{self, EpochValidity, IgrfCoeffs};
use adcs_core::models::time::Epoch;
use nalgebra::Vector3;

struct Point {
    epoch: Epoch,
    lat_gd: f64,
    lon: f64,
    h_m: f64,
    ned_gd_nt: Vector3<f64>,
    r_m: f64,
    colat: f64,
    /// Geocentric NED: (−B_θ, B_φ, −B_r).
    ned_gc_nt: Vector3<f64>,
}

fn load() -> Vec<Point> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/igrf_ppigrf.csv");
    let text = std::fs::read_to_string(path).expect("reference file");
    let mut out = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f.len(), 17);
        let epoch = Epoch::from_utc(
            f[0] as i32,
            f[1] as u32,
            f[2] as u32,
            f[3] as u32,
            f[4] as u32,
            f[5] as u32,
            0,
        )
        .unwrap();
        out.push(Point {
            epoch,
            lat_gd: f[6].to_radians(),
            lon: f[7].to_radians(),
            h_m: f[8] * 1e3,
            ned_gd_nt: Vector3::new(f[9], f[10], f[11]),
            r_m: f[12] * 1e3,
            colat: f[13].to_radians(),
            ned_gc_nt: Vector3::new(-f[15], f[16], -f[14]),
        });
    }
    assert!(
        out.len() >= 50,
        "need ≥ 50 reference points, got {}",
        out.len()
    );
    out
}

/// Max component error (nT) of the three paths: geodetic NED, geocentric NED, ECEF projected on NED.
fn max_errors<T: Real>(pts: &[Point]) -> [f64; 3] {
    let t = |x: f64| T::lit(x);
    let mut worst = [0.0_f64; 3];
    for p in pts {
        let (c, v) = IgrfCoeffs::<T>::at(p.epoch);
        assert_eq!(v, EpochValidity::Valid);
        let (gd, s) = igrf::field_geodetic_ned(&c, t(p.lat_gd), t(p.lon), t(p.h_m), 13);
        assert!(s.is_nominal());
        let (gc, _) = igrf::field_spherical(&c, t(p.r_m), t(p.colat), t(p.lon), 13);
        let (st, ct, sp, cp) = (p.colat.sin(), p.colat.cos(), p.lon.sin(), p.lon.cos());
        let pos = Vector3::new(p.r_m * st * cp, p.r_m * st * sp, p.r_m * ct);
        let (be, s) = igrf::field_ecef(p.epoch, &pos.map(t), 13);
        assert!(s.is_nominal());
        let be = be.map(|x| x.to_f64());
        let north = Vector3::new(-ct * cp, -ct * sp, st);
        let east = Vector3::new(-sp, cp, 0.0);
        let down = -pos / p.r_m;
        let ecef_ned = Vector3::new(be.dot(&north), be.dot(&east), be.dot(&down));
        let nt = |v: Vector3<T>| v.map(|x| x.to_f64() * 1e9);
        let errs = [
            (nt(gd) - p.ned_gd_nt).abs().max(),
            (nt(gc) - p.ned_gc_nt).abs().max(),
            (ecef_ned * 1e9 - p.ned_gc_nt).abs().max(),
        ];
        for (w, e) in worst.iter_mut().zip(errs) {
            *w = w.max(e);
        }
    }
    worst
}

#[test]
fn igrf_f64_within_1e_3_nt_of_ppigrf() {
    let pts = load();
    let e = max_errors::<f64>(&pts);
    println!("IGRF f64 vs ppigrf, max component error nT [geodetic, geocentric, ecef]: {e:?}");
    for x in e {
        assert!(x < 1e-3, "{e:?}");
    }
}

#[test]
fn igrf_f32_within_0_04_nt_of_ppigrf() {
    let pts = load();
    let e = max_errors::<f32>(&pts);
    println!("IGRF f32 vs ppigrf, max component error nT [geodetic, geocentric, ecef]: {e:?}");
    for x in e {
        assert!(x < 0.04, "{e:?}");
    }
}

#[test]
fn reference_file_spans_the_required_ranges() {
    // Guards the data itself: latitudes beyond ±80°, heights 0 and 1000 km, dates 2000 and 2030.
    let pts = load();
    let lat_max = pts
        .iter()
        .map(|p| p.lat_gd.to_degrees())
        .fold(f64::MIN, f64::max);
    let lat_min = pts
        .iter()
        .map(|p| p.lat_gd.to_degrees())
        .fold(f64::MAX, f64::min);
    let h_max = pts.iter().map(|p| p.h_m).fold(f64::MIN, f64::max);
    let h_min = pts.iter().map(|p| p.h_m).fold(f64::MAX, f64::min);
    assert!(lat_max > 80.0 && lat_min < -80.0 && h_min == 0.0 && h_max == 1.0e6);
    let t_min = pts.iter().map(|p| p.epoch).min().unwrap();
    let t_max = pts.iter().map(|p| p.epoch).max().unwrap();
    assert_eq!(t_min, Epoch::from_utc(2000, 1, 1, 0, 0, 0, 0).unwrap());
    assert_eq!(t_max, Epoch::from_utc(2030, 1, 1, 0, 0, 0, 0).unwrap());
}
