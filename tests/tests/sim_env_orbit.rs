//! Orbit models against outside references: python-sgp4, two-body conservation laws and Kepler's
//! solution, the analytic J2 node rate, and an independent evaluation of the 16×16 GGM03S field.

// Index loops mirror the recursion formulas (n, m) of the independent geopotential.
#![allow(clippy::needless_range_loop)]

use adcs_sim::frames::EarthRotationModel;
use adcs_sim::orbit::ggm03s::ggm03s;
use adcs_sim::orbit::gravity::{SphericalHarmonicField, accel_point_mass_j2};
use adcs_sim::orbit::integrator::Dop853;
use adcs_sim::orbit::kepler::KeplerElements;
use adcs_sim::orbit::propagator::{ForceModel, Gravity, OrbitPropagator};
use adcs_sim::orbit::tle::Tle;
use adcs_sim::orbit::{J2, MU_EARTH_M3_S2, R_EARTH_M};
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

#[test]
fn sgp4_matches_python_sgp4() {
    // Same algorithm (Vallado 2006) in two implementations; ≤ 1 m and ≤ 1 mm/s over 3 days.
    let t = Tle::from_lines(
        "1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992",
        "2 25544  51.6461 221.2784 0001413  89.1723 280.4612 15.49507896236008",
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    for r in csv_rows(include_str!("../data/sim_sgp4_python.csv")) {
        let (pos, vel) = t.propagate_teme(r[0]).unwrap();
        let dr = (pos - Vector3::new(r[1], r[2], r[3]) * 1e3).norm();
        let dv = (vel - Vector3::new(r[4], r[5], r[6]) * 1e3).norm();
        worst = worst.max(dr);
        assert!(
            dr <= 1.0 && dv <= 1e-3,
            "t = {} min: dr = {dr} m, dv = {dv} m/s",
            r[0]
        );
    }
    println!("SGP4 worst position difference {worst:.3e} m");
}

fn seed_like_state() -> (Vector3<f64>, Vector3<f64>) {
    let k = KeplerElements {
        a_m: 6_939_140.0,
        e: 0.05,
        i_rad: 64.87_f64.to_radians(),
        raan_rad: -0.3,
        argp_rad: 1.0,
        nu_rad: 0.4,
    };
    k.to_state(MU_EARTH_M3_S2)
}

#[test]
fn dop853_two_body_conserves_energy_and_momentum_over_a_day() {
    // Point-mass orbit (e = 0.05), one day with DOP853 at rtol 1e-13: relative drift of energy and angular
    // momentum below 1e-11, and position within 1 m of Kepler's solution (tolerances from the run's
    // measured 1e-12 / 0.1 m level with a decade of margin).
    let (r0, v0) = seed_like_state();
    let force = ForceModel {
        gravity: Gravity::PointMass,
        drag: None,
        earth_rotation: EarthRotationModel::GmstOnly,
    };
    let e0 = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    let mut p = OrbitPropagator::new(force, e0, r0, v0);
    let cfg = Dop853 {
        rtol: 1e-13,
        atol: 1e-7,
        ..Dop853::default()
    };
    let stats = p.propagate_dop853(86_400.0, &cfg).unwrap();
    let (r1, v1) = (p.r_i_m(), p.v_i_m_s());
    let energy =
        |r: &Vector3<f64>, v: &Vector3<f64>| 0.5 * v.norm_squared() - MU_EARTH_M3_S2 / r.norm();
    let de = (energy(&r1, &v1) / energy(&r0, &v0) - 1.0).abs();
    let dh = (r1.cross(&v1) - r0.cross(&v0)).norm() / r0.cross(&v0).norm();
    let k = KeplerElements::from_state(&r0, &v0, MU_EARTH_M3_S2)
        .unwrap()
        .propagate(86_400.0, MU_EARTH_M3_S2);
    let (rk, _) = k.to_state(MU_EARTH_M3_S2);
    let dr = (r1 - rk).norm();
    println!(
        "DOP853 1 day: dE/E = {de:.2e}, dh/h = {dh:.2e}, |r - r_kepler| = {dr:.3e} m, {} steps, {} evaluations",
        stats.accepted, stats.evaluations
    );
    assert!(de < 1e-11 && dh < 1e-11, "{de} {dh}");
    assert!(dr < 1.0, "{dr}");
}

#[test]
fn rk4_two_body_matches_kepler_at_one_second_steps() {
    // The closed-loop path: RK4 at 1 s over one orbit (5800 s), error ≈ C h⁴ — well under 1 mm here
    // (tolerance 1 cm).
    let (r0, v0) = seed_like_state();
    let force = ForceModel {
        gravity: Gravity::PointMass,
        drag: None,
        earth_rotation: EarthRotationModel::GmstOnly,
    };
    let mut p = OrbitPropagator::new(force, Epoch::from_utc(2013, 5, 5, 7, 13, 7.0), r0, v0);
    for _ in 0..5800 {
        p.step_rk4(1.0);
    }
    let k = KeplerElements::from_state(&r0, &v0, MU_EARTH_M3_S2)
        .unwrap()
        .propagate(5800.0, MU_EARTH_M3_S2);
    let dr = (p.r_i_m() - k.to_state(MU_EARTH_M3_S2).0).norm();
    println!("RK4 1 s, 5800 s: |r - r_kepler| = {dr:.3e} m");
    assert!(dr < 1e-2, "{dr}");
}

#[test]
fn j2_node_rate_matches_secular_theory() {
    // Node longitude at successive ascending-node crossings (short-period terms cancel at equal argument of
    // latitude) over ~1 day, vs dΩ/dt = −(3/2) n J2 (R/p)² cos i with the epoch's osculating a, e, i.
    // Tolerance 1 % (mean vs osculating a and i differ by O(J2) ≈ 1e-3).
    let k0 = KeplerElements::from_apsides(
        575.2e3,
        546.8e3,
        6_378_137.0,
        64.87_f64.to_radians(),
        -16.73_f64.to_radians(),
        -124.65_f64.to_radians(),
        0.0,
    );
    let (r0, v0) = k0.to_state(MU_EARTH_M3_S2);
    let force = ForceModel {
        gravity: Gravity::J2,
        drag: None,
        earth_rotation: EarthRotationModel::GmstOnly,
    };
    let mut p = OrbitPropagator::new(force, Epoch::from_utc(2013, 5, 5, 7, 13, 7.0), r0, v0);
    let cfg = Dop853 {
        rtol: 1e-12,
        atol: 1e-6,
        ..Dop853::default()
    };
    let mut crossings: Vec<(f64, f64)> = Vec::new();
    let mut last_z = p.r_i_m().z;
    let dt = 20.0;
    while p.t_s() < 95_000.0 {
        let t_prev = p.t_s();
        p.propagate_dop853(t_prev + dt, &cfg).unwrap();
        let z = p.r_i_m().z;
        if last_z < 0.0 && z >= 0.0 {
            // Node of the osculating orbit: Ω from h (exact at any point), sampled at the crossing.
            let h = p.r_i_m().cross(&p.v_i_m_s());
            let raan = h.x.atan2(-h.y);
            crossings.push((p.t_s(), raan));
        }
        last_z = z;
    }
    assert!(crossings.len() >= 14);
    let (t0, o0) = crossings[0];
    let (t1, o1) = *crossings.last().unwrap();
    let mut d = o1 - o0;
    while d > std::f64::consts::PI {
        d -= std::f64::consts::TAU;
    }
    let rate_deg_day = d.to_degrees() / ((t1 - t0) / 86_400.0);
    let p_m = k0.a_m * (1.0 - k0.e * k0.e);
    let n = k0.mean_motion_rad_s(MU_EARTH_M3_S2);
    let theory =
        (-1.5 * n * J2 * (R_EARTH_M / p_m).powi(2) * k0.i_rad.cos()).to_degrees() * 86_400.0;
    println!("J2 node rate: simulated {rate_deg_day:.4} °/day, theory {theory:.4} °/day");
    assert!((rate_deg_day / theory - 1.0).abs() < 0.01);
    // Seed B's figure (DIGEST B.1 digest check): −3.15 °/day.
    assert!((rate_deg_day + 3.15).abs() < 0.03);
}

/// Independent geopotential: fully normalized associated Legendre functions by the standard forward
/// column recursion in spherical coordinates, potential summed directly, gradient by central differences.
fn potential_independent(r_e: &Vector3<f64>, n_max: usize) -> f64 {
    let g = ggm03s();
    let r = r_e.norm();
    let sphi = r_e.z / r;
    let cphi = (1.0 - sphi * sphi).sqrt();
    let lam = r_e.y.atan2(r_e.x);
    let mut p = vec![vec![0.0; n_max + 1]; n_max + 1];
    p[0][0] = 1.0;
    for m in 1..=n_max {
        let k = if m == 1 {
            3.0_f64.sqrt()
        } else {
            ((2 * m + 1) as f64 / (2 * m) as f64).sqrt()
        };
        p[m][m] = k * cphi * p[m - 1][m - 1];
    }
    for m in 0..n_max {
        p[m + 1][m] = ((2 * m + 3) as f64).sqrt() * sphi * p[m][m];
        for n in (m + 2)..=n_max {
            let (nf, mf) = (n as f64, m as f64);
            let a = ((2.0 * nf - 1.0) * (2.0 * nf + 1.0) / ((nf - mf) * (nf + mf))).sqrt();
            let b = ((2.0 * nf + 1.0) * (nf + mf - 1.0) * (nf - mf - 1.0)
                / ((nf - mf) * (nf + mf) * (2.0 * nf - 3.0)))
                .sqrt();
            p[n][m] = a * sphi * p[n - 1][m] - b * p[n - 2][m];
        }
    }
    let mut sum = 0.0;
    for n in 0..=n_max {
        let q = (g.r_ref_m / r).powi(n as i32);
        for m in 0..=n {
            let ml = m as f64 * lam;
            sum += q * p[n][m] * (g.c[n][m] * ml.cos() + g.s[n][m] * ml.sin());
        }
    }
    g.mu_m3_s2 / r * sum
}

#[test]
fn geopotential_16x16_matches_independent_evaluation() {
    // V/W (Cunningham) acceleration vs the central-difference gradient (h = 2 m) of an independently coded
    // spherical-coordinate potential: 5e-8 m/s² (round-off of the difference quotient, U ε / h ≈ 1e-8),
    // i.e. ≤ 5e-6 of the non-central acceleration (~1e-2 m/s²). Also checked: the 16×16 minus J2 part
    // is of the expected size (≈ 1e-4 m/s² at 550 km).
    let f = SphericalHarmonicField::ggm03s(16, 16);
    let pts = [
        Vector3::new(6.93e6, 0.0, 0.0),
        Vector3::new(2.1e6, -4.3e6, 5.0e6),
        Vector3::new(-3.5e6, 2.4e6, -5.4e6),
        Vector3::new(-1.0e6, -6.5e6, 2.0e6),
        Vector3::new(5.9e5, 3.0e5, 6.9e6),
    ];
    let mut worst: f64 = 0.0;
    for r in pts {
        let a = f.accel_ecef(&r);
        let h = 2.0;
        let mut g = Vector3::zeros();
        for i in 0..3 {
            let (mut rp, mut rm) = (r, r);
            rp[i] += h;
            rm[i] -= h;
            g[i] = (potential_independent(&rp, 16) - potential_independent(&rm, 16)) / (2.0 * h);
        }
        let err = (a - g).norm();
        worst = worst.max(err);
        assert!(err < 5e-8, "{r}: {err}");
        let aj2 = accel_point_mass_j2(&r, f.mu_m3_s2, f.r_ref_m, -f.unnormalized(2, 0).0);
        let high = (a - aj2).norm();
        assert!((1e-5..1e-3).contains(&high), "non-J2 part {high}");
    }
    println!("16x16 V/W vs independent gradient: worst {worst:.2e} m/s²");
}

#[test]
fn drag_lowers_the_orbit_and_rk4_matches_dop853() {
    // A circular equatorial orbit at 300 km (US-1976, B = 50 kg/m²) loses semi-major axis at the rate of
    // Gauss's equation da/dt = (2a²/μ) v·a_D with a_D = −ρ |v_rel| v_rel /(2B) and the co-rotating air
    // v_rel = v − ω⊕ r (equatorial, prograde): da/dt = −(a²ρ/(μB)) v_rel² v. Tolerance 2 % over a day
    // (ρ changes by ~1 % as a drops 1.6 km; the orbit stays circular). RK4 at 10 s agrees with DOP853 to
    // 1 m after one orbit.
    use adcs_sim::environment::atmosphere::us1976::Us1976;
    use adcs_sim::orbit::propagator::Drag;
    use std::sync::Arc;
    let a0 = R_EARTH_M + 300e3;
    let k = KeplerElements {
        a_m: a0,
        e: 0.0,
        i_rad: 0.0,
        raan_rad: 0.0,
        argp_rad: 0.0,
        nu_rad: 0.0,
    };
    let (r0, v0) = k.to_state(MU_EARTH_M3_S2);
    let force = ForceModel {
        gravity: Gravity::PointMass,
        drag: Some(Drag {
            ballistic_kg_m2: 50.0,
            atmosphere: Arc::new(Us1976),
        }),
        earth_rotation: EarthRotationModel::GmstOnly,
    };
    let e0 = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    let mut p = OrbitPropagator::new(force.clone(), e0, r0, v0);
    let mut q = OrbitPropagator::new(force, e0, r0, v0);
    let cfg = Dop853 {
        rtol: 1e-12,
        atol: 1e-6,
        ..Dop853::default()
    };
    p.propagate_dop853(5400.0, &cfg).unwrap();
    for _ in 0..540 {
        q.step_rk4(10.0);
    }
    let d = (p.r_i_m() - q.r_i_m()).norm();
    assert!(d < 1.0, "RK4 vs DOP853 {d}");
    p.propagate_dop853(86_400.0, &cfg).unwrap();
    let a1 = KeplerElements::from_state(&p.r_i_m(), &p.v_i_m_s(), MU_EARTH_M3_S2)
        .unwrap()
        .a_m;
    let rho = Us1976.density_at_altitude(300e3);
    let v = (MU_EARTH_M3_S2 / a0).sqrt();
    let v_rel = v - adcs_sim::time::OMEGA_EARTH_RAD_S * a0;
    let expected = -(a0 * a0 * rho / (MU_EARTH_M3_S2 * 50.0)) * v_rel * v_rel * v * 86_400.0;
    println!(
        "drag: Δa over a day {:.1} m, analytic {:.1} m; RK4 vs DOP853 after 5400 s {d:.2e} m",
        a1 - a0,
        expected
    );
    assert!(((a1 - a0) / expected - 1.0).abs() < 0.02);
}
