//! # adcs-fw-probe: does `adcs-core` fit the on-board computer?
//!
//! A `thumbv7em-none-eabihf` (Cortex-M4F) firmware image that links `adcs-core` with no default features,
//! calls each public step on a set of representative inputs in `f32` and `f64`, and prints instructions
//! per call. Three things are proved or measured with it by `scripts/embedded-report.sh`:
//!
//! * **No panic path.** With `--features panic-never` the panic handler calls an undefined symbol, so the
//!   image links only if the optimiser removed every panic; `--features panic-never,deliberate-panic`
//!   must fail to link (the self-test of the mechanism).
//! * **Size.** Flash and static RAM of the release image (`opt-level = "s"`, LTO, one codegen unit).
//! * **Time.** Instructions per call under QEMU (see below).
//!
//! ## Timing method
//!
//! Run under `qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -icount shift=0`: with `icount`, QEMU's
//! virtual clock advances exactly 1 ns per executed guest instruction, and SysTick, clocked from the
//! board's 25 MHz core clock, ticks every 40 ns, i.e. every 40 instructions (checked at start-up against
//! an assembly loop of known length, printed as `CALIB`). QEMU's DWT cycle counter reads 0, so it is not
//! used. QEMU counts instructions, not cycles: a `vsqrt.f32` (14 cycles on silicon) or a taken branch
//! counts 1, flash wait states do not exist. Cycle counts on hardware will be higher by a step-dependent
//! factor, typically 1.2–2×.
//!
//! For each step and input, a batch of `CALLS` (1000) calls through a `&dyn Fn` (so nothing is inlined into
//! the loop) is timed, then the same batch of an empty closure that only fetches the input; the difference
//! times 40 divided by the number of calls is the cost of one call (steps above 10 000 instructions run
//! fewer calls, down to 10, so that a batch stays near 10 million instructions; see `timing::time`): the step, its prologue/epilogue and the stores of
//! its result. Inputs live in statics and pass through `core::hint::black_box` on every call, so nothing
//! is constant-folded. The SysTick granularity of one tick (40 instructions) at each end of the two
//! batches bounds the error at ±80 instructions per batch pair, ±0.08 instructions per call; execution
//! under `icount` is deterministic, so repeated runs print the same numbers.
//!
//! ## Output (one record per line on the host's stdout, via semihosting)
//!
//! ```text
//! PROBE adcs-fw-probe <calls per batch> <instructions per tick>
//! CALIB <instructions in the loop> <ticks measured>
//! BASE <instructions per empty call, subtracted>
//! STEP <name> <budget key> <f32|f64> <inputs> <min> <median> <max>
//! INPUT <name> <f32|f64> <index in the input set> <instructions>     (one per input, after its STEP)
//! DONE
//! ```
//!
//! ## Adding a step
//!
//! Write `pub fn my_law<T: Scalar>() -> Stats` in `steps.rs` (an input set in `inputs.rs`, a closure that
//! calls the step; see the example there), then add one line to [`STEPS`] naming it and its key in
//! `budgets.toml`.
#![no_std]
// The flight image drops the per-step table, so its input sets and helpers go unused.
#![cfg_attr(
    feature = "flight-image",
    allow(dead_code, unused_macros, unused_imports)
)]
#![no_main]

mod inputs;
mod law_inputs;
mod laws;
mod out;
mod steps;
mod timing;

use cortex_m_rt::entry;
use cortex_m_semihosting::debug;
use out::Line;
use timing::Stats;

/// One timed entry: report name, key in `budgets.toml`, scalar, and the function that times it.
struct Step {
    name: &'static str,
    budget: &'static str,
    scalar: &'static str,
    run: fn() -> Stats,
    /// Repetitions of the step inside one timed call (the counts are divided by it).
    per_call: u32,
}

/// Builds the [`Step`] table, one line per step: `"name" => "budget key", function, [scalars];` (the function
/// lives in `steps`).
macro_rules! steps {
    ($($name:literal => $budget:literal, $run:ident, [$($t:ident),+];)*) => {
        [$($(
            Step {
                name: $name,
                budget: $budget,
                scalar: <$t as steps::Scalar>::NAME,
                run: run_fn!($run, $t),
                per_call: 1,
            },
        )+)*]
    };
}

/// The function of one [`STEPS`] entry. With the `f32-only` feature (the flight image: what an f32 flight
/// build links) the f64 entries point at [`steps::skipped`], so no f64 instantiation is linked; the table is
/// const-evaluated, so the unused branch is never instantiated.
macro_rules! run_fn {
    ($run:ident, f32) => {
        steps::$run::<f32> as fn() -> Stats
    };
    ($run:ident, f64) => {
        if cfg!(feature = "f32-only") {
            steps::skipped as fn() -> Stats
        } else {
            steps::$run::<f64> as fn() -> Stats
        }
    };
}

/// Every step the probe times, in report order. The `flight-image` build keeps none of them: it links only
/// [`EXTRA`] (the whole flight cycle `app::step::<f32>` and the TLE parse), as a flight application would.
#[cfg(feature = "flight-image")]
static STEPS: &[Step] = &[];

/// Every step the probe times, in report order.
#[cfg(not(feature = "flight-image"))]
static STEPS: &[Step] = &steps! {
    "math.quat_mul" => "math.quat_mul", quat_mul, [f32, f64];
    "math.propagate" => "math.propagate", propagate, [f32, f64];
    "math.error_quat+phi" => "math.error_quat_phi", error_quat_phi, [f32, f64];
    "math.dcm_round_trip" => "math.dcm_round_trip", dcm_round_trip, [f32, f64];
    "math.seed_a_from_quat" => "math.angles_from_quat", seed_a_from_quat, [f32, f64];
    "math.seed_b_from_quat" => "math.angles_from_quat", seed_b_from_quat, [f32, f64];
    "math.saturate_box" => "math.saturate_box", saturate_box, [f32, f64];
    "scalar.sqrt_hw" => "scalar.sqrt_hw", sqrt_hw, [f32, f64];
    "control.quaternion_feedback" => "control.quat_pd_tracking", quat_pd, [f32, f64];
    "control.bdot" => "control.bdot_bcross", bdot, [f32, f64];
    "control.bcross" => "control.bdot_bcross", bcross, [f32, f64];
    "control.bdot_bang_bang" => "control.bdot_bcross", bdot_bang_bang, [f32, f64];
    "control.time_sharing+gate" => "control.time_sharing", time_sharing, [f32, f64];
    "control.sun_pointing_seed_b" => "guidance.sun_pointing", sun_pointing, [f32, f64];
    "control.safe_sun_spin" => "control.safe_sun_spin", safe_sun_spin, [f32, f64];
    "control.momentum_management" => "control.momentum_management", momentum, [f32, f64];
    "actuation.dipole_allocate" => "actuation.dipole_allocation", dipole_allocate, [f32, f64];
    "actuation.dipole_allocate_failed" => "actuation.dipole_allocation_failed", dipole_allocate_failed, [f32, f64];
    "actuation.rod_drive" => "actuation.rod_drive", rod_drive, [f32, f64];
    "actuation.rod_monitor" => "actuation.rod_monitor", rod_monitor, [f32, f64];
    "estimation.mag_monitor" => "estimation.mag_monitor", mag_monitor, [f32, f64];
    "estimation.gyro_monitor" => "estimation.gyro_monitor", gyro_monitor, [f32, f64];
    "modes.step" => "modes.step", modes, [f32, f64];
    "guidance.quintic_plan" => "guidance.quintic_replan", quintic_plan, [f32, f64];
    "guidance.quintic_evaluate" => "guidance.quintic_eval", quintic_eval, [f32, f64];
    "guidance.inverse_dynamics" => "guidance.inverse_dynamics", inverse_dynamics, [f32, f64];
    "guidance.replan(re-plan)" => "guidance.replan_replanning", replan_replanning, [f32, f64];
    "guidance.replan(ordinary)" => "guidance.replan_ordinary", replan_ordinary, [f32, f64];
    "guidance.fourier_m6" => "guidance.fourier_m6", fourier, [f32, f64];
    "estimation.triad" => "estimation.triad", triad, [f32, f64];
    "estimation.quest3" => "estimation.quest", quest, [f32, f64];
    "estimation.mekf_propagate" => "estimation.mekf_propagate", mekf_propagate, [f32, f64];
    "estimation.mekf_update_vector" => "estimation.mekf_update_one_vector", mekf_update, [f32, f64];
    "estimation.css" => "estimation.css", css, [f32, f64];
    "estimation.gyroless_rate" => "estimation.gyroless_rate", gyroless_rate, [f32, f64];
    "estimation.mag_calibration" => "estimation.mag_calibration", mag_calibration, [f32, f64];
    "models.igrf_coeffs_at" => "models.igrf_coeffs_at", igrf_coeffs_at, [f32, f64];
    "models.igrf_field_deg10" => "models.igrf14_deg10", igrf_deg10, [f32, f64];
    "models.igrf_field_deg13" => "models.igrf14_deg13", igrf_deg13, [f32, f64];
    "models.sun_j2000" => "models.sun_j2000", sun_j2000, [f32, f64];
    "models.eclipse_conical" => "models.eclipse_conical", eclipse_conical, [f32, f64];
    "models.rot_i_e" => "models.rot_i_e", rot_i_e, [f32, f64];
};

/// Steps with a single scalar (listed after [`STEPS`]). The whole cycle (`app::step`) is timed in f32
/// only: its f64 instantiation (the whole flight software again in soft-float) does not fit the 256 KiB
/// flash of `memory.x` next to everything else.
static EXTRA: &[Step] = &[
    Step {
        name: "scalar.libm_sqrtf",
        budget: "scalar.libm_sqrtf",
        scalar: "f32",
        run: steps::libm_sqrtf,
        per_call: 1,
    },
    Step {
        name: "models.tle_parse",
        budget: "models.tle_parse",
        scalar: "f64",
        run: steps::tle_parse,
        per_call: 1,
    },
    Step {
        name: "models.sgp4_init",
        budget: "models.sgp4_init",
        scalar: "f64",
        run: steps::sgp4_init,
        per_call: 1,
    },
    Step {
        name: "models.sgp4_propagate",
        budget: "models.sgp4_propagate",
        scalar: "f64",
        run: steps::sgp4_propagate,
        per_call: 1,
    },
    Step {
        name: "cycle.app_step",
        budget: "cycle.10hz",
        scalar: "f32",
        run: steps::cycle::<f32>,
        per_call: steps::CYCLES_PER_CALL,
    },
];

/// Loop length of the start-up calibration (2 instructions per iteration).
const CALIB_ITERATIONS: u32 = 100_000;

/// The flight image: the application alone (see [`laws::flight_main`]), no timing harness.
#[cfg(feature = "flight-image")]
#[entry]
fn main() -> ! {
    let cycles = laws::flight_main();
    Line::new("FLIGHT cycles").num(u64::from(cycles)).emit();
    exit(cycles > 0)
}

#[cfg(not(feature = "flight-image"))]
#[entry]
fn main() -> ! {
    #[cfg(feature = "deliberate-panic")]
    deliberate_panic();

    let Some(peripherals) = cortex_m::Peripherals::take() else {
        Line::new("ERROR peripherals").emit();
        exit(false);
    };
    timing::start(peripherals.SYST);

    Line::new("PROBE adcs-fw-probe")
        .num(u64::from(timing::CALLS))
        .num(timing::INSNS_PER_TICK)
        .emit();
    Line::new("CALIB")
        .num(2 * u64::from(CALIB_ITERATIONS))
        .num(timing::calibrate(CALIB_ITERATIONS))
        .emit();
    Line::new("BASE")
        .num(u64::from(timing::empty_call_cost()))
        .emit();
    // The f32-only image keeps the one f64 routine flight code runs (the TLE parse of `EXTRA`).
    let steps = STEPS
        .iter()
        .filter(|s| !(cfg!(feature = "f32-only") && s.scalar == "f64"));
    for step in steps.chain(EXTRA) {
        let s = (step.run)().divided(step.per_call);
        Line::new("STEP")
            .word(step.name)
            .word(step.budget)
            .word(step.scalar)
            .num(u64::from(s.inputs))
            .num(u64::from(s.min))
            .num(u64::from(s.median))
            .num(u64::from(s.max))
            .emit();
        let each = s.each.iter().take(usize::try_from(s.inputs).unwrap_or(0));
        for (i, &count) in (0_u64..).zip(each) {
            Line::new("INPUT")
                .word(step.name)
                .word(step.scalar)
                .num(i)
                .num(u64::from(count))
                .emit();
        }
    }
    Line::new("DONE").emit();
    exit(true)
}

/// Ends the QEMU run through semihosting with the given status.
fn exit(success: bool) -> ! {
    debug::exit(if success {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    // Not reached under QEMU; on hardware without a debugger, park.
    loop {
        cortex_m::asm::wfi();
    }
}

/// Self-test of `panic-never`: an index the optimiser cannot prove in bounds.
#[cfg(feature = "deliberate-panic")]
fn deliberate_panic() {
    let table: &[u32] = core::hint::black_box(&[1, 2, 3]);
    let index = core::hint::black_box(7_usize);
    core::hint::black_box(table[index]);
}

/// Panic handler of the `panic-never` build: a call to a symbol that exists nowhere, so the image links
/// only if no call to it survives optimisation.
#[cfg(feature = "panic-never")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    unsafe extern "C" {
        fn __adcs_panic_path_linked() -> !;
    }
    // SAFETY: never executed; the symbol is deliberately undefined (see above).
    unsafe { __adcs_panic_path_linked() }
}

/// Panic handler of the default (debugging) build: print the message and exit with failure.
#[cfg(not(feature = "panic-never"))]
#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    cortex_m_semihosting::hprintln!("PANIC {}", info);
    exit(false)
}
