//! A gyro beyond its range in the closed loop (`detumble-3u` released tumbling faster than the flight
//! software's 5 rad/s (286.5 deg/s) gyro range).
//!
//! A sample beyond the range says only that the rate is large: the flight cycle must read it as "rate
//! unknown, large", stay in DETUMBLE on the magnetometer (B-dot needs no gyro) and leave it only on a
//! trustworthy low rate. Read as "no information", it left the estimator's rate at zero, which the mode
//! manager took for a satellite at rest and left DETUMBLE after its 60 s calm time.
//!
//! The simulated gyro has no range of its own (it reports the true rate plus noise and bias), so every
//! run here has at least one axis beyond the flight range from the start; the scenario's `check` allows
//! up to 720 deg/s per axis, the top case.

use adcs_sim::run::{RunOptions, run};
use adcs_validation::shipped_scenario;

/// The shipped rate direction (30, 28, 28) deg/s scaled so that its largest axis is `x_deg_s`.
fn fast_tumble(x_deg_s: f64, duration_s: f64) -> adcs_sim::scenario::Scenario {
    let mut sc = shipped_scenario("detumble-3u");
    let w = sc.initial.omega_ib_b_deg_s;
    let s = x_deg_s / w[0];
    sc.initial.omega_ib_b_deg_s = [w[0] * s, w[1] * s, w[2] * s];
    sc.duration_s = duration_s;
    sc
}

/// `E = ½ ωᵀJω` of the truth (J diagonal, the scenario's), J.
fn energy_j(j: &[f64; 3], w: &[f64; 3]) -> f64 {
    0.5 * (j[0] * w[0] * w[0] + j[1] * w[1] * w[1] + j[2] * w[2] * w[2])
}

/// 300, 500 and 720 deg/s on the x axis: over 90 s (1.5 times the 60 s calm time after which the unfixed
/// cycle left DETUMBLE) the flight software stays in DETUMBLE and never declares the gyro failed (a
/// saturated gyro is not a failed one), and B-dot acts: the rods are driven every logged second, and the
/// rotational energy at the end is below that of the same run with the rods off.
///
/// NOTE: the energy is compared with a rods-off run, not with the start: at these rates (a turn of up
/// to 2 rad per tick) the truth integrator (RK4 over the 0.02 s / 0.08 s segments of a 10 Hz tick) is
/// itself dissipative, rods off, by far more than the rods remove, so only the difference between the
/// two runs, which share that error to first order, is the rods' doing.
#[test]
fn saturated_gyro_keeps_detumble_and_bdot_acts() {
    for x_deg_s in [300.0, 500.0, 720.0] {
        let sc = fast_tumble(x_deg_s, 90.0);
        let j = sc.spacecraft.inertia_kgm2;
        let opts = RunOptions {
            keep_series: true,
            ..RunOptions::default()
        };
        let r = run(&sc, &opts).unwrap();
        let s = &r.summary;
        println!("{x_deg_s} deg/s: {s}");
        // The true rate stays two orders of magnitude above the 1 deg/s exit threshold over the run:
        // every second is one the flight software must spend in DETUMBLE.
        let ser = &r.series;
        let min_rate_deg_s = ser
            .omega_ib_b
            .iter()
            .map(|w| {
                (w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
                    .sqrt()
                    .to_degrees()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(min_rate_deg_s > 100.0, "{x_deg_s}: {min_rate_deg_s}");
        assert_eq!(
            s.mode_timeline
                .iter()
                .map(|(_, m)| m.as_str())
                .collect::<Vec<_>>(),
            ["detumble"],
            "{x_deg_s} deg/s"
        );
        assert_eq!(s.final_mode, "detumble", "{x_deg_s} deg/s");
        assert!(ser.mode.iter().all(|&m| m == 1), "{x_deg_s} deg/s");
        assert_eq!(s.gyro_declared_failed, None, "{x_deg_s} deg/s");
        // B-dot drives the rods in every logged sample after its first (derivative-less) cycle.
        let driven = ser
            .dipole_b_am2
            .iter()
            .skip(1)
            .filter(|m| m.iter().any(|x| *x != 0.0))
            .count();
        assert_eq!(driven, ser.dipole_b_am2.len() - 1, "{x_deg_s} deg/s");
        // And it dissipates, against the same run with the rods off.
        let mut off = sc.clone();
        off.actuators.magnetorquers_enabled = false;
        let passive = run(&off, &opts).unwrap().series;
        let e_on = energy_j(&j, ser.omega_ib_b.last().unwrap());
        let e_off = energy_j(&j, passive.omega_ib_b.last().unwrap());
        println!("{x_deg_s} deg/s: E at the end {e_on:.6} J with B-dot, {e_off:.6} J rods off");
        assert!(e_on < e_off, "{x_deg_s} deg/s: {e_on} J vs {e_off} J");
    }
}

/// The truth integrator keeps a fast tumble: with every torque off (rods, gravity gradient,
/// aerodynamics, residual dipole) the rigid body's kinetic energy and angular momentum are constants of
/// the motion, and 120 s at the fastest rate a scenario accepts (720°/s per axis) must keep them. The
/// truth steps shorten with the rate (`run::truth_step_s`, at most 0.1 rad of turn per step); at a
/// fixed 0.1 s step this tumble turns about 2 rad per step and the integration, not the physics,
/// changes its energy. Tolerance 1e-5 relative: RK4 is not conservative, its global drift over a tumble
/// grows as (|ω| h)⁴ per radian turned, and 120 s at 21.8 rad/s turn the body 2 600 rad at 0.1 rad per
/// step (measured drift 2.5e-6 in energy, 1.3e-6 in |H|).
#[test]
fn fast_tumble_keeps_its_energy_and_momentum_in_the_truth() {
    let mut sc = shipped_scenario("detumble-3u");
    sc.initial.omega_ib_b_deg_s = [720.0, 720.0, 720.0];
    sc.duration_s = 120.0;
    sc.actuators.magnetorquers_enabled = false;
    sc.environment.gravity_gradient = false;
    sc.spacecraft.aero = "none".parse().unwrap();
    sc.spacecraft.residual_dipole_b_am2 = [0.0; 3];
    let j = sc.spacecraft.inertia_kgm2;
    let r = run(
        &sc,
        &RunOptions {
            keep_series: true,
            ..RunOptions::default()
        },
    )
    .unwrap();
    let w = &r.series.omega_ib_b;
    let (first, last) = (w.first().unwrap(), w.last().unwrap());
    let h = |w: &[f64; 3]| {
        ((j[0] * w[0]).powi(2) + (j[1] * w[1]).powi(2) + (j[2] * w[2]).powi(2)).sqrt()
    };
    let de = (energy_j(&j, last) / energy_j(&j, first) - 1.0).abs();
    let dh = (h(last) / h(first) - 1.0).abs();
    println!("fast tumble, 120 s torque-free: energy {de:.3e}, |H| {dh:.3e} relative");
    assert!(de < 1e-5 && dh < 1e-5, "energy {de:e}, momentum {dh:e}");
}
