//! Sun direction (core `models::sun`, Meeus ch. 25 + nutation + aberration) against astropy's apparent
//! geocentric Sun (`get_sun`, offline, IERS auto-download off), tests/data/sun_astropy.csv written by
//! scripts/gen_sun_reference.py: 120 instants over 2000–2050.
//!
//! * `sun_tod` (true equator and equinox of date) against astropy `TETE`;
//! * `sun_j2000` (J2000 mean equator and equinox) against astropy `GCRS` (differs by the 23 mas bias).
//!
//! Tolerance: 0.01° (issue 4), both frames, f64 and f32. Distance within 1e-4 relative (Meeus' R is
//! good to ~1e-5 AU).

use adcs_core::Real;
use adcs_core::models::sun;
use adcs_core::models::time::Epoch;
use nalgebra::Vector3;

struct Ref {
    epoch: Epoch,
    gcrs: Vector3<f64>,
    tete: Vector3<f64>,
    distance_m: f64,
}

fn load() -> Vec<Ref> {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/sun_astropy.csv"))
            .unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            let i = |k: usize| f[k] as u32;
            Ref {
                epoch: Epoch::from_utc(f[0] as i32, i(1), i(2), i(3), i(4), i(5), 0).unwrap(),
                gcrs: Vector3::new(f[6], f[7], f[8]),
                tete: Vector3::new(f[9], f[10], f[11]),
                distance_m: f[12],
            }
        })
        .collect()
}

fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b)).to_degrees()
}

/// Max angular error (deg) of [of date vs TETE, J2000 vs GCRS] and max relative distance error.
fn errors<T: Real>(refs: &[Ref]) -> (f64, f64, f64) {
    let (mut tod, mut j2k, mut dist) = (0.0_f64, 0.0_f64, 0.0_f64);
    for r in refs {
        let a = sun::sun_tod::<T>(r.epoch);
        let b = sun::sun_j2000::<T>(r.epoch);
        tod = tod.max(angle_deg(&a.u.map(|x| x.to_f64()), &r.tete));
        j2k = j2k.max(angle_deg(&b.u.map(|x| x.to_f64()), &r.gcrs));
        dist = dist.max((a.distance_m.to_f64() / r.distance_m - 1.0).abs());
    }
    (tod, j2k, dist)
}

#[test]
fn sun_within_0_01_deg_of_astropy_f64() {
    let refs = load();
    assert_eq!(refs.len(), 120);
    let (tod, j2k, dist) = errors::<f64>(&refs);
    println!(
        "Sun f64 vs astropy: max {tod:.5} deg (of date vs TETE), {j2k:.5} deg (J2000 vs GCRS), distance {dist:.2e} rel"
    );
    assert!(tod < 0.01 && j2k < 0.01 && dist < 1e-4);
}

#[test]
fn sun_within_0_01_deg_of_astropy_f32() {
    let (tod, j2k, dist) = errors::<f32>(&load());
    println!(
        "Sun f32 vs astropy: max {tod:.5} deg (of date vs TETE), {j2k:.5} deg (J2000 vs GCRS), distance {dist:.2e} rel"
    );
    assert!(tod < 0.01 && j2k < 0.01 && dist < 1e-4);
}

#[test]
fn of_date_and_j2000_really_differ() {
    // Guards against comparing the wrong frames: in 2050 the two references differ by ≈ 0.7°
    // (precession 50.3″/yr × 50 yr), far above the 0.01° tolerance.
    let refs = load();
    let last = refs.last().unwrap();
    let d = angle_deg(&last.gcrs, &last.tete);
    assert!(d > 0.6 && d < 0.8, "{d}");
}
