//! Seed B's periodic approximation over the six-day run and the families over the node longitude
//! (DIGEST B.7, claims 26–29). The sweeps are `#[ignore]` (scripts/test.sh runs them); with
//! `ADCS_SEED_B_WRITE=1` they analyse every revolution and write `docs/seed_b_periodic_revolutions.csv`
//! and `docs/seed_b_families.csv`, which `scripts/plot_seed_b_periodic.py` plots and
//! `docs/seed-b-periodic.md` quotes. Without it they analyse every 6th revolution and 12 longitudes.
//! The cheap tests check the committed CSV files and the dipole tilt.

use adcs_core::control::sun_pointing_seed_b::SeedBLaw;
use adcs_sim::analysis::families::{
    dipole_tilt_deg, family, seed_b_elements, seed_b_elements_after,
};
use adcs_sim::analysis::frozen_system::{FrozenRevolution, SeedBConfig};
use adcs_sim::analysis::run_nodes::{analyse_revolution, ascending_nodes};
use adcs_sim::analysis::shooting::ShootingConfig;
use adcs_sim::run::{RunOptions, initial_orbit, run};
use adcs_sim::scenario::{Scenario, Source};
use adcs_sim::time::Epoch;
use std::fmt::Write as _;
use std::path::Path;

fn write_mode() -> bool {
    std::env::var("ADCS_SEED_B_WRITE").is_ok_and(|v| v == "1")
}

fn docs(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../docs")
        .join(name)
}

#[test]
#[ignore = "two six-day simulations and a shooting per revolution: scripts/test.sh"]
fn six_day_run_revolutions_are_approximated_by_stable_periodic_solutions() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/sun-pointing-gyrostat.toml");
    let mut sc = Scenario::load(&Source::from_path(&path).unwrap()).unwrap();
    let epoch0 = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    let (r0, v0) = initial_orbit(&sc, &epoch0).unwrap();
    let nodes = ascending_nodes(&epoch0, &r0, &v0, sc.duration_s).unwrap();
    let stride = if write_mode() { 1 } else { 6 };
    let mut csv = String::from(
        "law,k,t0_s,draconic_s,kepler_s,iterations,rho,sigma_per_s,start_angle_deg,max_angle_deg,max_rate_diff_deg_s,max_rate_deg_s,model_max_angle_deg,model_max_rate_diff_deg_s\n",
    );
    let mut mean_sigma = Vec::new();
    let mut worst = Vec::new();
    for (law_name, law) in [("seed_b_9", SeedBLaw::Law9), ("seed_b_10", SeedBLaw::Law10)] {
        sc.fsw.sun_pointing_law = law_name.parse().unwrap();
        let res = run(
            &sc,
            &RunOptions {
                keep_series: true,
                ..RunOptions::default()
            },
        )
        .unwrap();
        let cfg = SeedBConfig::seed_b(law);
        let (mut sum, mut n) = (0.0, 0);
        let (mut worst_a, mut worst_w, mut worst_m) = (0.0f64, 0.0f64, 0.0f64);
        // The revolution from the first node found (5744 s) still holds the transient from
        // ω(0) = 0.01°/s; the paper omits it too.
        for k in (1..nodes.len() - 1).step_by(stride) {
            let rev = analyse_revolution(
                &cfg,
                &epoch0,
                &res.series,
                &nodes,
                k,
                &ShootingConfig::default(),
            )
            .unwrap_or_else(|e| panic!("{law_name} revolution {k}: {e}"));
            let o = &rev.orbit;
            writeln!(
                csv,
                "{law_name},{k},{:.3},{:.4},{:.4},{},{:.9},{:.6e},{:.6},{:.6},{:.6e},{:.6e},{:.6},{:.6e}",
                rev.t0_s,
                rev.draconic_s,
                rev.kepler_s,
                o.iterations,
                o.rho,
                o.sigma_per_s,
                rev.start_angle_rad.to_degrees(),
                rev.max_angle_rad.to_degrees(),
                rev.max_rate_diff_rad_s.to_degrees(),
                rev.max_rate_rad_s.to_degrees(),
                rev.max_angle_model_rad.to_degrees(),
                rev.max_rate_diff_model_rad_s.to_degrees()
            )
            .unwrap();
            // Claim 27: σ > 0 on every revolution.
            assert!(
                o.sigma_per_s > 0.0,
                "{law_name} revolution {k}: sigma {}",
                o.sigma_per_s
            );
            // Claim 26: the Keplerian period is slightly longer than the draconic one (J2 moves the
            // node back by ~3°/day; by 0.1–30 s here).
            assert!(
                rev.kepler_s > rev.draconic_s && rev.kepler_s - rev.draconic_s < 30.0,
                "{law_name} revolution {k}: kepler {} draconic {}",
                rev.kepler_s,
                rev.draconic_s
            );
            worst_a = worst_a.max(rev.max_angle_rad.to_degrees());
            worst_w = worst_w.max(rev.max_rate_diff_rad_s / rev.max_rate_rad_s);
            worst_m = worst_m.max(rev.max_angle_model_rad.to_degrees());
            sum += o.sigma_per_s;
            n += 1;
        }
        eprintln!(
            "{law_name}: {n} revolutions, mean sigma {:e} 1/s, worst attitude distance {worst_a:.3} deg, worst rate distance {:.1} % of max |omega|; (2') from the run's node state: worst {worst_m:.3} deg",
            sum / n as f64,
            100.0 * worst_w
        );
        mean_sigma.push(sum / n as f64);
        worst.push((law_name, worst_a, worst_w, worst_m));
    }
    if write_mode() {
        std::fs::write(docs("seed_b_periodic_revolutions.csv"), &csv).unwrap();
    }
    for (law_name, worst_a, worst_w, worst_m) in worst {
        // Claim 26, "the approximation is accurate": bounded by the spread of the periodic solutions
        // over the node longitudes a revolution sweeps (the family's γ spans ~9°, see the families test),
        // since the run, contracting by ρ ≈ 0.85 per revolution, lags behind a target that moves from one
        // revolution to the next. Bound: 8° of attitude, and the rate difference below the rate itself.
        assert!(worst_a < 8.0, "{law_name}: {worst_a} deg");
        assert!(worst_w < 1.0, "{law_name}: {worst_w}");
        // The frozen model itself, started from the run's own state at the node, must follow the run more
        // closely than the periodic solution does (that distance adds the lag), and within what freezing
        // the Earth allows: over a revolution the Earth turns by 24°, which moves the direction of a field
        // whose dipole is tilted by 10° by up to 2·sin(12°)·10° ≈ 4.2°.
        assert!(
            worst_m < worst_a,
            "{law_name}: model {worst_m} deg vs periodic {worst_a} deg"
        );
        assert!(worst_m < 4.2, "{law_name}: model {worst_m} deg");
    }
    let ratio = mean_sigma[1] / mean_sigma[0];
    eprintln!("mean sigma(10) / mean sigma(9) = {ratio:.3} (paper: almost 2)");
    // Law (10) is the more stable (the paper's direction); the factor is reported, not asserted at 2.
    assert!(ratio > 1.0, "{ratio}");
}

#[test]
#[ignore = "two families of shootings: scripts/test.sh"]
fn families_over_node_longitude_converge_and_are_stable() {
    let cfg = SeedBConfig::seed_b(SeedBLaw::Law10);
    let step = if write_mode() { 10.0 } else { 30.0 };
    let lons: Vec<f64> = (0..(360.0 / step) as usize)
        .map(|k| k as f64 * step)
        .collect();
    let e1 = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    // 25.06.2013 02:48:30 Moscow decree time = 24.06.2013 23:48:30 UTC.
    let e2 = Epoch::from_utc(2013, 6, 24, 23, 48, 30.0);
    let mut csv = String::from(
        "case,psi_deg,node_longitude_deg,converged,gamma_deg,delta_deg,beta_deg,omega1_deg_s,omega2_deg_s,omega3_deg_s,rho,sigma_per_s,iterations\n",
    );
    for (case, epoch, el) in [
        ("2013-05-05", e1, seed_b_elements()),
        (
            "2013-06-25",
            e2,
            seed_b_elements_after(e2.seconds_since(&e1)),
        ),
    ] {
        let mut node = el;
        node.nu_rad = -el.argp_rad;
        let (r, v) = node.to_state(adcs_sim::orbit::MU_EARTH_M3_S2);
        let psi = FrozenRevolution::new(&cfg, &epoch, &r, &v)
            .unwrap()
            .psi_rad()
            .to_degrees();
        let fam = family(&cfg, &epoch, &el, &lons, &ShootingConfig::default()).unwrap();
        let mut n_ok = 0;
        for p in &fam {
            match &p.result {
                Ok(m) => {
                    n_ok += 1;
                    let [g, d, b] = m.gamma_delta_beta_deg;
                    let w = m.omega_deg_s;
                    writeln!(
                        csv,
                        "{case},{psi:.3},{:.1},1,{g:.5},{d:.5},{b:.5},{:.6e},{:.6e},{:.6e},{:.9},{:.6e},{}",
                        p.node_longitude_deg, w[0], w[1], w[2], m.orbit.rho, m.orbit.sigma_per_s, m.orbit.iterations
                    )
                    .unwrap();
                    assert!(
                        m.orbit.sigma_per_s > 0.0,
                        "{case} {}: {}",
                        p.node_longitude_deg,
                        m.orbit.sigma_per_s
                    );
                }
                Err(e) => {
                    eprintln!("{case} {}: {e}", p.node_longitude_deg);
                    writeln!(
                        csv,
                        "{case},{psi:.3},{:.1},0,,,,,,,,,",
                        p.node_longitude_deg
                    )
                    .unwrap();
                }
            }
        }
        eprintln!(
            "{case}: psi {psi:.2} deg, {n_ok}/{} longitudes converged",
            fam.len()
        );
        assert_eq!(n_ok, fam.len(), "{case}: every longitude must converge");
    }
    if write_mode() {
        std::fs::write(docs("seed_b_families.csv"), csv).unwrap();
    }
}

#[test]
fn dipole_of_the_field_is_about_12_deg_from_sy3() {
    // Claim 29: the field's dipole makes ~12° with Sy₃ (the paper). Ours: the degree-1 part of the IGRF-14
    // coefficients the analysis uses, against the simulator's own tilted-dipole model of the same epoch
    // (an independent path from the Gauss coefficients g10, g11, h11).
    let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    let t = dipole_tilt_deg(&e);
    let t_sim = adcs_sim::environment::dipole::DipoleModel::tilted(&e)
        .tilt_rad()
        .to_degrees();
    eprintln!("dipole tilt {t:.3} deg (simulator's dipole model {t_sim:.3} deg)");
    // Tolerance: the two paths differ only by rounding and the coefficients' epoch interpolation.
    assert!((t - t_sim).abs() < 0.01, "{t} vs {t_sim}");
    // The paper's "about 12°" is not reproduced: the 2013 dipole is within 9.5–10.1° of the pole
    // (reported in docs/seed-b-periodic.md).
    assert!((9.5..10.1).contains(&t), "{t}");
}

/// Rows of a committed CSV as `(header → value)` maps.
fn committed(name: &str) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(docs(name)).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(str::to_owned))
                .collect()
        })
        .collect()
}

#[test]
fn committed_tables_hold_the_claims() {
    // The CSV files quoted by docs/seed-b-periodic.md (written by the ignored sweeps above): every
    // revolution of both laws, every longitude of both families, with the properties claimed there.
    let f = |r: &std::collections::HashMap<String, String>, k: &str| r[k].parse::<f64>().unwrap();
    let revs = committed("seed_b_periodic_revolutions.csv");
    let mut mean = [0.0; 2];
    for (i, law) in ["seed_b_9", "seed_b_10"].iter().enumerate() {
        let r: Vec<_> = revs.iter().filter(|r| r["law"] == *law).collect();
        // Revolutions from nodes 1..=88 of the six-day run (90 nodes; node 0 is skipped as the transient,
        // the last one has no successor).
        assert_eq!(r.len(), 88, "{law}");
        for x in &r {
            assert!(f(x, "sigma_per_s") > 0.0 && f(x, "rho") < 1.0);
            assert!(f(x, "kepler_s") > f(x, "draconic_s"));
            assert!(f(x, "iterations") <= 12.0);
            assert!(f(x, "model_max_angle_deg") < 4.2);
        }
        mean[i] = r.iter().map(|x| f(x, "sigma_per_s")).sum::<f64>() / r.len() as f64;
    }
    assert!(mean[1] > mean[0], "law (10) more stable than law (9)");
    let fam = committed("seed_b_families.csv");
    assert_eq!(fam.len(), 72);
    for x in &fam {
        assert_eq!(x["converged"], "1");
        assert!(f(x, "sigma_per_s") > 0.0);
    }
}
