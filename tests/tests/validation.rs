//! The validation suite as one test binary: paper reproductions (DIGEST Part E), validation against
//! external references and cross-crate closed-loop tests, one module per file of this directory.
//!
//! One binary instead of one per file: the simulator and nalgebra are compiled and linked once, not
//! thirty times, which is most of the suite's build time. Run one file's tests with
//! `cargo test -p adcs-validation --test validation closed_loop::`.

mod bench_gg_free;
mod closed_loop;
mod closed_loop_gyro_saturation;
mod closed_loop_rod_failure;
mod closed_loop_sensor_failure;
mod estimation_mc;
mod estimation_mekf;
mod estimation_support;
mod fsw_user_bdot;
mod models_val_igrf;
mod models_val_sgp4;
mod models_val_sun;
mod pil_closed_loop;
mod scenario_format_doc;
mod seed_a_angles;
mod seed_a_dominance;
mod seed_a_equilibria;
mod seed_a_fourier_flight;
mod seed_a_fourier_optimal;
mod seed_a_identification;
mod seed_a_identification_loop;
mod seed_a_probabilistic;
mod seed_a_reorientation;
mod seed_a_resonance;
mod seed_a_stability;
mod seed_a_tle_history;
mod seed_b_periodic;
mod seed_b_periodic_reduced;
mod seed_b_periodic_sweep;
mod seed_b_reference;
mod sim_dyn_env_sampling;
mod sim_dyn_gg_libration;
mod sim_dyn_seed_a_torques;
mod sim_dyn_seed_b_gyrostat;
mod sim_dyn_sensors;
mod sim_dyn_torque_free;
mod sim_env_atmosphere;
mod sim_env_environment;
mod sim_env_orbit;
mod sim_env_seed_b;
mod sim_truth_drag_health;

/// Every test file of this directory is a module of this binary: a file left out of the list above
/// would silently never run (`autotests = false`).
#[test]
fn every_test_file_is_a_module() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let me = include_str!("validation.rs");
    let mut missing = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
        if p.extension().is_some_and(|x| x == "rs")
            && stem != "validation"
            && !me.contains(&format!("\nmod {stem};"))
        {
            missing.push(stem);
        }
    }
    assert!(
        missing.is_empty(),
        "test files not declared in validation.rs: {missing:?}"
    );
}
