//! The loop around a user flight software (`run::run_with`) under hostile commands and scenarios: a
//! finite dipole beyond any range is logged clamped to the rods' limits with a flag (never JSON
//! `null`), a torque command without a torque actuator ends the run naming the key, ideal sensors
//! (`sensors.enabled = false`) give the truth, and a run without flight software says so in its
//! summary while a built-in run's summary keeps its modes and cycle time.

use crate::common;

use adcs_sim::fsw::{FlightIn, FlightOut, FlightSoftware, FswError};
use adcs_sim::run::{RunError, RunOptions, run, run_with};
use adcs_sim::scenario::{Scenario, Source};
use common::*;
use nalgebra::Vector3;
use std::path::Path;

fn shipped(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}.toml"));
    std::fs::read_to_string(p).unwrap()
}

/// A flight software commanding the same dipole and torque every cycle.
struct Constant {
    dipole_b_am2: Vector3<f64>,
    torque_b_nm: Vector3<f64>,
}

impl FlightSoftware for Constant {
    fn name(&self) -> &str {
        "constant"
    }

    fn step(&mut self, _: &FlightIn<'_>) -> Result<FlightOut, FswError> {
        Ok(FlightOut::command(self.dipole_b_am2, self.torque_b_nm))
    }
}

fn opts(duration_s: f64, out: Option<std::path::PathBuf>) -> RunOptions {
    RunOptions {
        duration_s: Some(duration_s),
        out,
        keep_series: true,
        ..RunOptions::default()
    }
}

#[test]
fn a_huge_finite_dipole_is_logged_clamped_to_the_rods_with_a_flag() {
    let d = scratch("huge-dipole");
    let sc = Scenario::load(&Source::from_text(&shipped("detumble-3u"))).unwrap();
    for (k, huge) in [1e39, 1e300, -1e300].into_iter().enumerate() {
        let log = d.join(format!("{k}.mcap"));
        let mut fsw = Constant {
            dipole_b_am2: Vector3::new(huge, 0.1, -0.05),
            torque_b_nm: Vector3::zeros(),
        };
        run_with(&sc, &opts(3.0, Some(log.clone())), &mut fsw).unwrap();
        let cmds: Vec<serde_json::Value> = read_indexed(&log)
            .into_iter()
            .filter(|m| m.0 == "/fsw/command")
            .map(|m| serde_json::from_slice(&m.2).unwrap())
            .collect();
        assert_eq!(cmds.len(), 3, "one per logged second");
        for c in &cmds {
            // The rods' limit is 0.2 A·m² per axis; the other axes are within it and kept.
            let m = &c["dipole_b_am2"];
            assert_eq!(m[0].as_f64(), Some(0.2 * huge.signum()), "{c}");
            assert_eq!(m[1].as_f64(), Some(0.1), "{c}");
            assert_eq!(c["dipole_clamped"], true, "{c}");
        }
    }
    // Within the limits: no flag at all (the field is absent, as in every built-in run's log).
    let log = d.join("ok.mcap");
    let mut fsw = Constant {
        dipole_b_am2: Vector3::new(0.2, -0.2, 0.0),
        torque_b_nm: Vector3::zeros(),
    };
    run_with(&sc, &opts(2.0, Some(log.clone())), &mut fsw).unwrap();
    for m in read_indexed(&log)
        .into_iter()
        .filter(|m| m.0 == "/fsw/command")
    {
        let c: serde_json::Value = serde_json::from_slice(&m.2).unwrap();
        assert!(c.get("dipole_clamped").is_none(), "{c}");
    }
    std::fs::remove_dir_all(d).ok();
}

#[test]
fn a_torque_command_without_a_torque_actuator_ends_the_run_naming_the_key() {
    let sc = Scenario::load(&Source::from_text(&shipped("detumble-3u"))).unwrap();
    assert!(sc.actuators.torque_limit_nm.is_none());
    let mut fsw = Constant {
        dipole_b_am2: Vector3::zeros(),
        torque_b_nm: Vector3::new(0.0, 1e-6, 0.0),
    };
    match run_with(&sc, &opts(2.0, None), &mut fsw) {
        Err(RunError::Fsw { name, t_s, source }) => {
            assert_eq!((name.as_str(), t_s), ("constant", 0.0));
            let m = &source.message;
            assert!(
                m.contains("torque_b_nm") && m.contains("actuators.torque_limit_nm"),
                "{m}"
            );
        }
        other => panic!("not refused: {:?}", other.map(|r| r.summary)),
    }
    // Zero torque flies.
    fsw.torque_b_nm = Vector3::zeros();
    run_with(&sc, &opts(2.0, None), &mut fsw).unwrap();
}

#[test]
fn a_user_flight_software_on_ideal_sensors_reads_the_truth() {
    let text = shipped("detumble-3u").replace("[sensors]\n", "[sensors]\nenabled = false\n");
    let sc = Scenario::load_for_user_fsw(&Source::from_text(&text)).unwrap();
    let mut fsw = Constant {
        dipole_b_am2: Vector3::new(0.01, 0.0, 0.0),
        torque_b_nm: Vector3::zeros(),
    };
    let r = run_with(&sc, &opts(5.0, None), &mut fsw).unwrap();
    let s = &r.series;
    assert_eq!(s.t_s.len(), 5);
    // Ideal magnetometer: the true field in body axes, bit for bit (no noise, no bias).
    assert_eq!(s.mag_b_t, s.b_b_t);
}

#[test]
fn a_run_without_flight_software_says_so_and_a_builtin_run_keeps_its_modes() {
    let gg = Scenario::load(&Source::from_text(&shipped("bench/gg-free"))).unwrap();
    let s = run(&gg, &opts(10.0, None)).unwrap().summary;
    let text = s.to_string();
    assert_eq!(s.flight_software.as_deref(), Some("none"));
    assert!(text.contains("(no flight software)"), "{text}");
    assert!(
        !text.contains("flight code") && !text.contains("modes "),
        "{text}"
    );
    assert!(!text.contains("flight cycle"), "{text}");
    assert!(s.mode_timeline.is_empty() && s.final_mode == "none");

    let d = Scenario::load(&Source::from_text(&shipped("detumble-3u"))).unwrap();
    let s = run(&d, &opts(10.0, None)).unwrap().summary;
    let text = s.to_string();
    assert_eq!(s.flight_software, None);
    assert!(text.contains("(f32 flight code)"), "{text}");
    assert!(text.contains("modes               detumble@0s"), "{text}");
    assert!(text.contains("flight cycle"), "{text}");
    let json = serde_json::to_value(&s).unwrap();
    assert!(json.get("flight_software").is_none() && json.get("target").is_none());
}
