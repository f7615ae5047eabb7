//! Drag on the truth orbit in the closed loop against the analytic circular-orbit decay rate, its
//! attitude dependence, re-entry of a 100 km orbit, and runaway detection on an unstable configuration
//! (a 1 g spacecraft with a 100 m box at 100 km).

use adcs_sim::environment::atmosphere::{Atmosphere, exponential::Exponential};
use adcs_sim::frames::WGS84_A_M;
use adcs_sim::guard::HealthError;
use adcs_sim::orbit::MU_EARTH_M3_S2;
use adcs_sim::run::{RunError, RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use adcs_sim::time::Epoch;
use adcs_validation::read_mcap;
use nalgebra::Vector3;

const EARTH_RATE_RAD_S: f64 = 7.292_115e-5;

/// A passive 0.3 × 0.1 × 0.1 m box of mass 1 kg on an equatorial circular orbit at `alt_km`, point-mass
/// gravity, exponential atmosphere, no gravity gradient, centre of pressure at the centre of mass (no
/// torque at all): started in the trajectory frame (rotated by `q_ob_wxyz`) at the orbital rate, it keeps
/// the same face into the flow.
fn decay_scenario(alt_km: f64, q_ob_wxyz: [f64; 4], drag: bool) -> Scenario {
    let text = format!(
        r#"
name = "drag-decay"
purpose = "orbit decay by drag"
epoch_utc = "2024-03-20T12:00:00Z"
duration_s = 10800.0
seed = 1
[orbit]
perigee_altitude_m = {alt_m}
inclination_deg = 0.0
gravity = "point_mass"
drag = {drag}
[spacecraft]
mass_kg = 1.0
inertia_kgm2 = [0.005, 0.025, 0.025]
aero = "box"
box_dims_m = [0.3, 0.1, 0.1]
cop_offset_b_m = [0.0, 0.0, 0.0]
drag_coefficient = 2.2
residual_dipole_b_am2 = [0.0, 0.0, 0.0]
[initial]
attitude = "trajectory"
q_ib_wxyz = {q:?}
omega_ib_b_deg_s = [0.0, 0.0, 0.0]
[environment]
igrf_degree = 1
atmosphere = "exponential"
gravity_gradient = false
[actuators]
max_dipole_am2 = [0.2, 0.2, 0.2]
magnetorquers_enabled = false
[fsw]
rate_hz = 10.0
scalar = "f32"
[log]
rate_hz = 1.0
"#,
        alt_m = alt_km * 1e3,
        q = q_ob_wxyz,
    );
    Scenario::load(&Source::from_text(&text)).unwrap_or_else(|e| panic!("{e}"))
}

/// Orbit radius (m) against time (s) over a run of `sc`, from `/truth/attitude` (logged at 1 Hz).
fn radius_series(sc: &Scenario, tag: &str) -> Vec<(f64, f64)> {
    let out = std::env::temp_dir().join(format!("adcs-drag-{}-{tag}.mcap", std::process::id()));
    run(
        sc,
        &RunOptions {
            out: Some(out.clone()),
            ..RunOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let msgs = read_mcap(&out);
    std::fs::remove_file(&out).ok();
    msgs.iter()
        .filter(|m| m.0 == "/truth/attitude")
        .map(|m| {
            let p = &m.2["r_i_m"];
            let v = Vector3::new(
                p[0].as_f64().unwrap(),
                p[1].as_f64().unwrap(),
                p[2].as_f64().unwrap(),
            );
            (m.2["t_s"].as_f64().unwrap(), v.norm())
        })
        .collect()
}

/// The circular-orbit decay `da/dt = −ρ(a) √(μ a) C_D A / m · (v_rel / v)²` (Vallado §9.6; the factor is
/// the co-rotating air on an equatorial prograde orbit, `v_rel = v − ω⊕ a`), integrated with RK4 at 1 s;
/// returns `a` at every second from 0 to `t_end_s`.
fn analytic_a(a0: f64, t_end_s: usize, cd_a_over_m: f64) -> Vec<f64> {
    let epoch = Epoch::from_utc(2024, 3, 20, 12, 0, 0.0);
    let dadt = |a: f64| {
        let rho = Exponential.density_kg_m3(&epoch, &Vector3::new(a, 0.0, 0.0));
        let v = (MU_EARTH_M3_S2 / a).sqrt();
        let f = (1.0 - EARTH_RATE_RAD_S * a / v).powi(2);
        -rho * (MU_EARTH_M3_S2 * a).sqrt() * cd_a_over_m * f
    };
    let mut out = vec![a0];
    let (mut a, h) = (a0, 1.0);
    for _ in 0..t_end_s {
        let k1 = dadt(a);
        let k2 = dadt(a + 0.5 * h * k1);
        let k3 = dadt(a + 0.5 * h * k2);
        let k4 = dadt(a + h * k3);
        a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        out.push(a);
    }
    out
}

/// Decay (m) of the mean radius over the last whole orbit, closed loop and analytic.
fn decay_last_orbit(sc: &Scenario, tag: &str, cd_a_over_m: f64) -> (f64, f64) {
    let rs = radius_series(sc, tag);
    let (t0, r0) = rs[0];
    assert_eq!(t0, 0.0);
    assert!((r0 - (WGS84_A_M + 220e3)).abs() < 1.0, "{r0}");
    let t_end = rs[rs.len() - 1].0 as usize;
    let a_ref = analytic_a(r0, t_end, cd_a_over_m);
    let period = 2.0 * std::f64::consts::PI * (r0.powi(3) / MU_EARTH_M3_S2).sqrt();
    let from = t_end - period.round() as usize;
    let window: Vec<&(f64, f64)> = rs.iter().filter(|(t, _)| *t as usize > from).collect();
    let n = window.len() as f64;
    let r_mean = window.iter().map(|(_, r)| r).sum::<f64>() / n;
    let a_mean = window.iter().map(|(t, _)| a_ref[*t as usize]).sum::<f64>() / n;
    (r0 - r_mean, r0 - a_mean)
}

#[test]
fn drag_decays_the_orbit_at_the_analytic_rate() {
    // 220 km, box end-on (A = 0.01 m², C_D = 2.2, m = 1 kg): ≈ 1.8 km of decay in 3 h. The analytic
    // rate is that of the osculating semi-major axis on a circular orbit; the closed loop starts
    // circular, so drag's radial velocity (≈ da/dt) excites an eccentricity of ≈ |da/dt| / v that makes
    // the radius oscillate about the spiral by ≈ a |da/dt| / v ≈ 1e2 m at the orbital period: the mean
    // radius over the last whole orbit is compared, against the analytic a over the same window. What
    // is left — the density held over 1 s, the attitude drifting off the flow as n rises, the averaging —
    // is ≪ 1 %: tolerance 1 % of the decay.
    let sc = decay_scenario(220.0, [1.0, 0.0, 0.0, 0.0], true);
    let (d_sim, d_ref) = decay_last_orbit(&sc, "x", 2.2 * 0.01 / 1.0);
    println!(
        "end-on decay of the last-orbit mean radius: closed loop {d_sim:.1} m, analytic {d_ref:.1} m"
    );
    assert!(d_ref > 1000.0, "{d_ref}");
    assert!((d_sim - d_ref).abs() < 0.01 * d_ref, "{d_sim} vs {d_ref}");

    // Without drag on the orbit the radius stays put (point mass, circular: RK4 drift ≪ 1 m).
    let rs = radius_series(&decay_scenario(220.0, [1.0, 0.0, 0.0, 0.0], false), "off");
    let (q0, q1) = (rs[0].1, rs[rs.len() - 1].1);
    assert!((q1 - q0).abs() < 1.0, "{q0} -> {q1}");
}

#[test]
fn drag_on_the_orbit_follows_the_attitude() {
    // The same box with its 0.3 × 0.1 m side into the flow (body y along the velocity: a rotation of
    // −90° about the trajectory Z) presents A = 0.03 m², three times the end-on area, and decays three
    // times as fast (the analytic reference carries the faster density rise). Tolerance 1 %, as above.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let sc = decay_scenario(220.0, [s, 0.0, 0.0, -s], true);
    let (d_sim, d_ref) = decay_last_orbit(&sc, "y", 2.2 * 0.03 / 1.0);
    println!(
        "side-on decay of the last-orbit mean radius: closed loop {d_sim:.1} m, analytic {d_ref:.1} m"
    );
    assert!((d_sim - d_ref).abs() < 0.01 * d_ref, "{d_sim} vs {d_ref}");
}

fn issue_scenario(mass_kg: f64, box_m: Option<f64>, drag: bool) -> Scenario {
    // detumble-3u at a 100 km perigee with the given mass and, if given, a cubic box of that edge.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/detumble-3u.toml");
    let mut text = std::fs::read_to_string(path)
        .unwrap()
        .replace("perigee_altitude_m = 500e3", "perigee_altitude_m = 100e3")
        .replace("mass_kg = 3.0", &format!("mass_kg = {mass_kg}"))
        .replace(
            "gravity = \"j2\"",
            &format!("gravity = \"j2\"\ndrag = {drag}"),
        );
    if let Some(l) = box_m {
        text = text.replace(
            "box_dims_m = [0.3, 0.1, 0.1]",
            &format!("box_dims_m = [{l}, {l}, {l}]"),
        );
    }
    Scenario::load(&Source::from_text(&text)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_100_km_orbit_reenters() {
    // Seed A's 3U (3 kg, 0.3 × 0.1 × 0.1 m) on a circular 100 km orbit: at ρ ≈ 5e-7 kg/m³ the decay is
    // kilometres per minute, so it falls through the 80 km floor long before a day; the run ends with
    // the re-entry status and the time.
    let sc = issue_scenario(3.0, None, true);
    match run(
        &sc,
        &RunOptions {
            duration_s: Some(86_400.0),
            ..RunOptions::default()
        },
    ) {
        Err(RunError::Health(HealthError::Reentry {
            t_s, altitude_km, ..
        })) => {
            println!("re-entry at t = {t_s} s, {altitude_km:.2} km");
            assert!(t_s > 0.0 && t_s < 86_400.0 && altitude_km < 80.0 && altitude_km > 70.0);
        }
        other => panic!("expected a re-entry, got {:?}", other.map(|r| r.summary)),
    }
}

#[test]
fn unstable_integration_is_flagged_as_runaway() {
    // 1 g with a 100 m box at 100 km: the aerodynamic torque on the 3U's inertia and the drag on 1 g
    // are far too stiff for the 0.1 s RK4 substep. Without drag on the orbit (a run that, unguarded,
    // integrates on to about 3e7 deg/s) the body rate passes the physical bound; with it the drag
    // deceleration (≈ 1e8 m/s²) makes the first substeps non-finite. Both end the run with an error
    // naming the time and the reason (exit 3 from the CLI), not a summary.
    let sc = issue_scenario(0.001, Some(100.0), false);
    match run(
        &sc,
        &RunOptions {
            duration_s: Some(3600.0),
            ..RunOptions::default()
        },
    ) {
        Err(e @ RunError::Health(HealthError::Runaway { .. })) => {
            println!("drag off: {e}");
            assert!(e.to_string().contains("body rate"), "{e}");
        }
        other => panic!(
            "drag off: expected a runaway, got {:?}",
            other.map(|r| r.summary)
        ),
    }
    let sc = issue_scenario(0.001, Some(100.0), true);
    match run(
        &sc,
        &RunOptions {
            duration_s: Some(3600.0),
            ..RunOptions::default()
        },
    ) {
        Err(e @ RunError::Diverged { .. }) => println!("drag on: {e}"),
        other => panic!(
            "drag on: expected non-finite, got {:?}",
            other.map(|r| r.summary)
        ),
    }
}

#[test]
fn drag_on_the_orbit_needs_a_mass() {
    // A spacecraft with an aerodynamic model in an atmosphere needs a mass of at least 1 g for the drag
    // on its orbit; the error names the field and the range. With `orbit.drag = false` a zero mass is
    // accepted.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/detumble-3u.toml");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("mass_kg = 3.0", "mass_kg = 0.0");
    let e = Scenario::load(&Source::from_text(&text)).unwrap_err();
    assert!(
        e.to_string().contains("spacecraft.mass_kg") && e.to_string().contains("[0.001, 1000000]"),
        "{e}"
    );
    let off = text.replace("gravity = \"j2\"", "gravity = \"j2\"\ndrag = false");
    assert!(Scenario::load(&Source::from_text(&off)).is_ok());
}
