//! The simulator's integration tests (the CLI and the scenario loader from outside the crate) as one
//! test binary, one module per file of this directory; `common` holds the shared helpers.
//! Run one file's tests with `cargo test -p adcs-sim --test integration cli_args::`.

mod cli_args;
mod cli_campaign;
mod cli_pil;
mod cli_recover;
mod cli_signals;
mod common;
mod example_custom_bdot;
mod foxglove_layout;
mod run_user_fsw;
mod scenario_fuzz;
mod scenario_input;

/// Every test file of this directory is a module of this binary: a file left out of the list above
/// would silently never run (`autotests = false`).
#[test]
fn every_test_file_is_a_module() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let me = include_str!("integration.rs");
    let mut missing = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
        if p.extension().is_some_and(|x| x == "rs")
            && stem != "integration"
            && !me.contains(&format!("\nmod {stem};"))
        {
            missing.push(stem);
        }
    }
    assert!(
        missing.is_empty(),
        "test files not declared in integration.rs: {missing:?}"
    );
}
