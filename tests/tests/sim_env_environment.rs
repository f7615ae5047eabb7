//! Environment models against outside references: the truth Sun against astropy (ERFA), the IGRF-14
//! tilted dipole against ppigrf's degree-1 field, and the conical shadow over an orbit against the
//! cylindrical-shadow eclipse duration.

use adcs_sim::environment::dipole::DipoleModel;
use adcs_sim::environment::eclipse::sunlit_fraction;
use adcs_sim::environment::sun::{AU_M, sun_position_gcrf_m};
use adcs_sim::orbit::MU_EARTH_M3_S2;
use adcs_sim::time::Epoch;
use nalgebra::Vector3;

fn csv_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            l.split(',')
                .map(|t| t.trim().parse::<f64>().unwrap())
                .collect()
        })
        .collect()
}

fn epoch_of(r: &[f64]) -> Epoch {
    Epoch::from_utc(
        r[0] as i32,
        r[1] as u32,
        r[2] as u32,
        r[3] as u32,
        r[4] as u32,
        r[5],
    )
}

#[test]
fn sun_direction_matches_astropy() {
    // VSOP87A (full series) + aberration vs astropy get_sun (ERFA epv00 + ab, GCRS, apparent) at 200
    // instants over 1950-2050. Budget: VSOP87 ≤ 0.005″, epv00's own fit to DE405 ≈ 0.05″ (its stated
    // accuracy), heliocentric vs barycentric velocity in the aberration ≤ 0.01″, FK5 vs ICRS axes ≤ 0.03″:
    // tolerance 1″ in direction (the requirement on the truth Sun) and 1e-7 au (15 km) in distance.
    let mut worst_arcsec: f64 = 0.0;
    let mut worst_au: f64 = 0.0;
    let rows = csv_rows(include_str!("../data/sim_sun_astropy.csv"));
    assert!(rows.len() >= 200);
    for r in rows {
        let s = sun_position_gcrf_m(&Epoch::from_tt_seconds_j2000(r[0]));
        let u_ref = Vector3::new(r[1], r[2], r[3]);
        let ang = s.normalize().cross(&u_ref).norm().asin().to_degrees() * 3600.0;
        let dd = (s.norm() / AU_M - r[4]).abs();
        worst_arcsec = worst_arcsec.max(ang);
        worst_au = worst_au.max(dd);
        assert!(ang < 1.0 && dd < 1e-7, "{r:?}: {ang}″ {dd} au");
    }
    println!(
        "Sun vs astropy: worst direction error {worst_arcsec:.4}″, distance {worst_au:.2e} au"
    );
}

#[test]
fn tilted_dipole_matches_ppigrf_degree_one() {
    // ppigrf igrf_gc(max_degree = 1) is the same degree-1 IGRF-14 field; differences come only from the
    // decimal-year convention (≤ 1 day × ≤ 30 nT/yr secular variation): tolerance 0.2 nT.
    let mut worst: f64 = 0.0;
    for r in csv_rows(include_str!("../data/sim_dipole_ppigrf.csv")) {
        let e = epoch_of(&r);
        let (rad, th, ph) = (r[6] * 1e3, r[7].to_radians(), r[8].to_radians());
        let (st, ct) = th.sin_cos();
        let (sp, cp) = ph.sin_cos();
        let pos = rad * Vector3::new(st * cp, st * sp, ct);
        let b = DipoleModel::tilted(&e).field_ecef_t(&pos) * 1e9;
        let rhat = Vector3::new(st * cp, st * sp, ct);
        let that = Vector3::new(ct * cp, ct * sp, -st);
        let phat = Vector3::new(-sp, cp, 0.0);
        let d = Vector3::new(
            b.dot(&rhat) - r[9],
            b.dot(&that) - r[10],
            b.dot(&phat) - r[11],
        );
        worst = worst.max(d.norm());
        assert!(d.norm() < 0.2, "{r:?}: {d}");
    }
    println!("tilted dipole vs ppigrf: worst {worst:.4} nT");
}

#[test]
fn eclipse_duration_over_a_circular_orbit() {
    // Circular 550 km orbit with the Sun in the orbit plane: the umbra+half-penumbra time equals the
    // cylindrical-shadow duration T/π · asin(R⊕/r) to within the penumbra asymmetry (a few s); the full
    // penumbra lasts ≈ 2 × (Sun angular diameter / orbital rate) ≈ 8–9 s per crossing (M&G §3.4.2).
    let e = Epoch::from_utc(2013, 3, 20, 11, 2, 0.0);
    let sun = sun_position_gcrf_m(&e);
    let sh = sun.normalize();
    // Orbit plane containing the Sun direction: normal ⟂ sun.
    let n = sh.cross(&Vector3::z()).normalize();
    let a: f64 = 6_378_137.0 + 550e3;
    let x = sh;
    let y = n.cross(&x);
    let w = (MU_EARTH_M3_S2 / a.powi(3)).sqrt();
    let period = std::f64::consts::TAU / w;
    let (mut dark, mut pen) = (0.0, 0.0);
    let dt = 0.1;
    let steps = (period / dt) as usize;
    for k in 0..steps {
        let u = w * k as f64 * dt;
        let r = a * (u.cos() * x + u.sin() * y);
        let f = sunlit_fraction(&r, &sun);
        if f < 0.5 {
            dark += dt;
        }
        if f > 0.0 && f < 1.0 {
            pen += dt;
        }
    }
    let cyl = period / std::f64::consts::PI * (6_378_137.0 / a).asin();
    println!("eclipse: f<0.5 for {dark:.1} s (cylinder {cyl:.1} s), penumbra {pen:.1} s per orbit");
    assert!((dark - cyl).abs() < 5.0, "{dark} vs {cyl}");
    assert!((10.0..30.0).contains(&pen), "{pen}");
}
