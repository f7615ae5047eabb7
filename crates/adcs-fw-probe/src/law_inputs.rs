//! Input sets of the flight-law steps (`laws.rs`), in the format of [`crate::inputs`]: rows of raw scalars
//! written once in `f64` and narrowed to `f32` at compile time, plus, where a step needs integers (mode,
//! counters, epochs, step numbers), a parallel table of `Meta` rows naming the scalar row they go with.
//!
//! Every set covers the step's branches: nominal, saturated, degenerate geometry and an invalid (NaN or
//! flagged) input where the step has a reject path. Unit vectors and quaternions were computed with
//! numpy (axis-angle products, 12 significant digits); CSS currents are `max(n_k · s, 0)` for the
//! probe's twelve normals (cube faces and six diagonals) with `i_max = 1`.

use crate::inputs::Inputs;

const NAN: f64 = f64::NAN;

/// Attitude used by the estimators (axis (0.2, 0.4, −0.9), 1.3 rad).
pub const Q_ATT: [f64; 4] = [
    0.796083798549,
    0.120436596143,
    0.240873192287,
    -0.541964682645,
];
/// Reference attitude of the tracking law (axis (0.3, −0.5, 0.8), 2.1 rad).
const Q_IR: [f64; 4] = [
    0.497571047892,
    0.262868933561,
    -0.438114889269,
    0.70098382283,
];

// ---- control --------------------------------------------------------------------------------------

/// `[q_ib (4), ω_ib_b (3), q_ir (4), ω_ir_r (3), ω̇_ir_r (3)]` for `quaternion_feedback::step` (with
/// integral action, gyroscopic and feedforward terms on).
pub static QUAT_PD: Inputs<17, 6> = Inputs::new([
    // 0.02 rad error, fine pointing, regulation: unsaturated, integrator runs.
    [
        0.502911869754,
        0.260952234847,
        -0.430095554005,
        0.702852329308,
        1e-4,
        -2e-4,
        5e-5,
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    // Same error while tracking a moving reference (feedforward active).
    [
        0.502911869754,
        0.260952234847,
        -0.430095554005,
        0.702852329308,
        0.01,
        -0.02,
        0.005,
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.01,
        -0.02,
        0.006,
        1e-4,
        0.0,
        -2e-4,
    ],
    // 1 rad error: saturated, integrator held.
    [
        0.693909333613,
        0.139426364909,
        -0.00105839232149,
        0.70643400633,
        0.05,
        0.02,
        -0.03,
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    // 179° error (sign of the error quaternion), fast spin.
    [
        -0.180493737372,
        -0.802579517707,
        0.161219844893,
        0.545248833231,
        0.3,
        -0.2,
        0.1,
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    // Invalid rate: zero command.
    [
        0.502911869754,
        0.260952234847,
        -0.430095554005,
        0.702852329308,
        NAN,
        0.0,
        0.0,
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    // Non-unit attitude (|q|² = 4): attitude invalid.
    [
        2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, Q_IR[0], Q_IR[1], Q_IR[2], Q_IR[3], 0.0, 0.0, 0.0, 0.0,
        0.0, 0.0,
    ],
]);

/// `[B_prev (3) T (NaN: no previous sample), Ḃ_prev (3) T/s, B (3) T, missed samples]` for the B-dot
/// family (`bdot`, `bdot_bang_bang`; the state is rebuilt from the row on every call).
pub static BDOT: Inputs<10, 7> = Inputs::new([
    // Slow tumble, 0.1 s samples: unsaturated.
    [
        2.0e-5, -1.0e-5, 3.0e-5, 1e-7, 2e-7, -1e-7, 2.001e-5, -0.998e-5, 2.999e-5, 0.0,
    ],
    // Fast tumble: saturated (bang-bang: every axis on).
    [
        2.0e-5, -1.0e-5, 3.0e-5, 2e-5, -3e-5, 1e-5, 2.2e-5, -1.3e-5, 3.1e-5, 0.0,
    ],
    // Hysteresis band of the bang-bang law (|Ḃ| between the thresholds).
    [
        2.0e-5, -1.0e-5, 3.0e-5, 7e-7, -7e-7, 7e-7, 2.007e-5, -1.007e-5, 3.007e-5, 0.0,
    ],
    // Gap of two samples bridged.
    [
        2.0e-5, -1.0e-5, 3.0e-5, 1e-6, 2e-6, -1e-6, 2.03e-5, -0.94e-5, 2.97e-5, 2.0,
    ],
    // First sample: not ready.
    [NAN, NAN, NAN, 0.0, 0.0, 0.0, 2.0e-5, -1.0e-5, 3.0e-5, 0.0],
    // Weak field (below the 1 µT guard).
    [1e-8, 1e-8, 1e-8, 0.0, 0.0, 0.0, 1.1e-8, 1e-8, 1e-8, 0.0],
    // Invalid sample.
    [
        2.0e-5, -1.0e-5, 3.0e-5, 1e-7, 2e-7, -1e-7, NAN, 0.0, 0.0, 0.0,
    ],
]);

/// `[ω_ib_b (3), B (3)]` for `bcross::step`.
pub static BCROSS: Inputs<6, 5> = Inputs::new([
    [0.01, -0.02, 0.005, 2.0e-5, -1.0e-5, 3.0e-5], // nominal
    [0.5, -0.4, 0.3, 2.0e-5, -1.0e-5, 3.0e-5],     // saturated
    [0.01, -0.02, 0.005, 1e-8, 1e-8, 1e-8],        // weak field
    [NAN, 0.0, 0.0, 2.0e-5, -1.0e-5, 3.0e-5],      // invalid rate
    [0.01, -0.02, 0.005, NAN, 0.0, 0.0],           // invalid field
]);

/// `[dipole (3) A·m²]` for `time_sharing::step` + `gate`; the phase counter is in [`TIME_SHARING_META`].
pub static TIME_SHARING: Inputs<3, 1> = Inputs::new([[0.1, -0.05, 0.2]]);

/// Counter values of the time-sharing cycle (period 10, 2 off): measuring, clean sample, enabled,
/// wrap-around, corrupted counter.
pub static TIME_SHARING_META: [u32; 5] = [0, 1, 5, 9, 1000];

/// `[s_b (3), s⊥_b (3), ω_ib_b (3) rad/s, B (3) T]` for `sun_pointing_seed_b::step` (law (10)).
pub static SUN_POINTING: Inputs<12, 6> = Inputs::new([
    // Near the target, nominal.
    [
        0.0501860331229,
        0.993683455833,
        0.100372066246,
        -0.988132474203,
        0.034793396979,
        0.14961160701,
        1e-4,
        -2e-4,
        1e-4,
        2.0e-5,
        -1.0e-5,
        3.0e-5,
    ],
    // Far off and spinning: saturated.
    [
        0.6, 0.0, 0.8, -0.8, 0.0, 0.6, 0.05, -0.05, 0.05, 2.0e-5, -1.0e-5, 3.0e-5,
    ],
    // s⊥ degenerate (Sun along the orbit normal): law (9), flagged.
    [
        0.0501860331229,
        0.993683455833,
        0.100372066246,
        NAN,
        0.0,
        0.0,
        1e-4,
        -2e-4,
        1e-4,
        2.0e-5,
        -1.0e-5,
        3.0e-5,
    ],
    // Weak field.
    [
        0.0501860331229,
        0.993683455833,
        0.100372066246,
        -0.988132474203,
        0.034793396979,
        0.14961160701,
        1e-4,
        -2e-4,
        1e-4,
        1e-9,
        0.0,
        0.0,
    ],
    // Sun invalid (eclipse, zero vector).
    [
        0.0,
        0.0,
        0.0,
        -0.988132474203,
        0.034793396979,
        0.14961160701,
        1e-4,
        -2e-4,
        1e-4,
        2.0e-5,
        -1.0e-5,
        3.0e-5,
    ],
    // Rate invalid.
    [
        0.0501860331229,
        0.993683455833,
        0.100372066246,
        -0.988132474203,
        0.034793396979,
        0.14961160701,
        NAN,
        0.0,
        0.0,
        2.0e-5,
        -1.0e-5,
        3.0e-5,
    ],
]);

/// `[ω_ib_b (3), s_b (3), B (3)]` for `safe_sun_spin::step` (spin about body z at 0.1 rad/s).
pub static SAFE_SUN_SPIN: Inputs<9, 5> = Inputs::new([
    [
        0.001, -0.002, 0.099, 0.1, 0.05, 0.9936, 2.0e-5, -1.0e-5, 3.0e-5,
    ], // spinning, Sun near axis
    [0.3, -0.2, 0.01, 0.8, 0.6, 0.0, 2.0e-5, -1.0e-5, 3.0e-5], // tumbling: saturated
    [0.001, -0.002, 0.099, 0.0, 0.0, 0.0, 2.0e-5, -1.0e-5, 3.0e-5], // eclipse: Sun invalid
    [0.001, -0.002, 0.099, 0.1, 0.05, 0.9936, 1e-9, 0.0, 0.0], // weak field
    [NAN, 0.0, 0.0, 0.1, 0.05, 0.9936, 2.0e-5, -1.0e-5, 3.0e-5], // rate invalid
]);

/// `[h_wheels_b (3) N·m·s, B (3) T]` for `momentum_management::step`.
pub static MOMENTUM: Inputs<6, 4> = Inputs::new([
    [2e-4, -1e-4, 5e-5, 2.0e-5, -1.0e-5, 3.0e-5], // nominal unloading
    [0.5, -0.4, 0.3, 2.0e-5, -1.0e-5, 3.0e-5],    // saturated
    [0.002, -0.001, 0.0005, 1e-9, 0.0, 0.0],      // weak field
    [NAN, 0.0, 0.0, 2.0e-5, -1.0e-5, 3.0e-5],     // momentum invalid
]);

// ---- actuation ------------------------------------------------------------------------------------

/// `[torque_b (3) N·m, B (3) T]` for `dipole::allocate`.
pub static DIPOLE: Inputs<6, 6> = Inputs::new([
    [1e-6, -2e-6, 5e-7, 2.0e-5, -1.0e-5, 3.0e-5], // nominal
    [1e-4, -2e-4, 5e-5, 2.0e-5, -1.0e-5, 3.0e-5], // saturated
    [1e-30, 0.0, 0.0, 2.0e-5, -1.0e-5, 3.0e-5],   // tiny demand
    [1e-6, -2e-6, 5e-7, 1e-9, 0.0, 0.0],          // weak field
    [NAN, 0.0, 0.0, 2.0e-5, -1.0e-5, 3.0e-5],     // invalid demand
    [1e-6, -2e-6, 5e-7, NAN, 0.0, 0.0],           // invalid field
]);

/// `[torque_b (3) N·m, B (3) T]` for `dipole::allocate_with_failed` with failed rods; masks in
/// [`DIPOLE_FAILED_META`].
pub static DIPOLE_FAILED: Inputs<6, 6> = Inputs::new([
    [1e-6, -2e-6, 5e-7, 2.0e-5, -1.0e-5, 3.0e-5], // nominal
    [1e-4, -2e-4, 5e-5, 2.0e-5, -1.0e-5, 3.0e-5], // saturated
    [1e-6, -2e-6, 5e-7, 2.0e-5, -1.0e-5, 0.0],    // B in the x-y plane (z failed: degenerate)
    [1e-7, 2e-7, 2e-6, 2.0e-5, -1.0e-5, 1e-7],    // B near the x-y plane (z failed: zeroing wins)
    [1e-6, -2e-6, 5e-7, 3.0e-5, 0.0, 0.0],        // B along x (only x healthy: degenerate)
    [1e-6, -2e-6, 5e-7, NAN, 0.0, 0.0],           // invalid field
]);

/// `(row of DIPOLE_FAILED, failed mask)`: one failed rod (unsaturated optimum; saturated, both
/// candidates compared; `B` in the healthy plane; `B` near it), two failed rods (nominal, saturated, `B`
/// along the healthy rod), three failed, invalid field.
pub static DIPOLE_FAILED_META: [(usize, [bool; 3]); 10] = [
    (0, [false, false, true]),
    (1, [false, false, true]),
    (2, [false, false, true]),
    (3, [false, false, true]),
    (1, [true, false, false]),
    (0, [false, true, true]),
    (1, [false, true, true]),
    (4, [false, true, true]),
    (0, [true; 3]),
    (5, [true, false, false]),
];

/// `[dipole (3) A·m²]` for `rod_drive::drive`; failed-rod masks in [`ROD_DRIVE_META`].
pub static ROD_DRIVE: Inputs<3, 4> = Inputs::new([
    [0.1, -0.05, 0.15], // nominal
    [0.5, -0.3, 0.1],   // saturated
    [1e38, 1e38, 0.0],  // huge (overflow guard in f32 after the gain)
    [NAN, 0.0, 0.0],    // invalid
]);

/// `(row of ROD_DRIVE, failed mask)`.
pub static ROD_DRIVE_META: [(usize, [bool; 3]); 5] = [
    (0, [false; 3]),
    (1, [false; 3]),
    (0, [false, true, false]),
    (2, [false; 3]),
    (3, [false; 3]),
];

/// `[driven dipole (3) A·m², sensed current (3) A]` for `rod_monitor::step` (2 A·m² per A rods).
pub static ROD_MONITOR: Inputs<6, 4> = Inputs::new([
    [0.1, -0.05, 0.15, 0.05, -0.025, 0.075], // every rod consistent
    [0.1, -0.05, 0.15, 0.0, -0.025, 0.075],  // open x coil
    [0.2, 0.2, 0.2, 0.0, 0.0, 0.0],          // every coil open
    [NAN, 0.0, 0.0, 0.0, 0.0, 0.0],          // unusable (stale)
]);

/// `[sample (3) T, |B_ref| T]` for `mag_monitor::step` (2 µT, 10 %, 30 cycles, frozen 50).
pub static MAG_MONITOR: Inputs<4, 4> = Inputs::new([
    [2e-5, -1e-5, 3e-5, 3.7e-5], // consistent
    [1e-9, 0.0, 0.0, 3.7e-5],    // dead sensor (magnitude)
    [2e-5, -1e-5, 3e-5, NAN],    // no field model: the frozen test only
    [NAN, 0.0, 0.0, 3.7e-5],     // unusable (stale)
]);

/// `(row of MAG_MONITOR, primed)`: primed = from a state one cycle short of both persistences, with the
/// row's sample as the previous one (the step that declares).
pub static MAG_MONITOR_META: [(usize, bool); 6] = [
    (0, false),
    (1, false),
    (2, false),
    (0, true),
    (1, true),
    (3, true),
];

/// `[gyro (3) rad/s, field (3) T]` for `gyro_monitor::step` (0.1 s, k = 0.05, 0.06 rad/s + 25 %, 50
/// cycles, frozen 50).
pub static GYRO_MONITOR: Inputs<6, 4> = Inputs::new([
    [0.5, 0.55, -0.4, 2.4e-5, -1.6e-5, 2.7e-5], // a tumble, the field of the primed sequence
    [0.0, 0.0, 0.0, 2.4e-5, -1.6e-5, 2.7e-5],   // dead gyro
    [0.5, 0.55, -0.4, NAN, 0.0, 0.0],           // no field: the frozen test only
    [NAN, 0.0, 0.0, 2.4e-5, -1.6e-5, 2.7e-5],   // unusable gyro (stale)
]);

/// `(row of GYRO_MONITOR, primed)`: primed = a warm witness (109 cycles of a 0.05 rad/s turn, read by
/// the gyro for 60 of them) and 49 repeats of the row's gyro sample (the step that the frozen test
/// declares, after the full consistency test).
pub static GYRO_MONITOR_META: [(usize, bool); 6] = [
    (0, false),
    (1, false),
    (0, true),
    (1, true),
    (2, true),
    (3, true),
];

/// `(row of ROD_MONITOR, primed)`: primed = from a state one inconsistent cycle short of the persistence
/// on every rod (the step that declares).
pub static ROD_MONITOR_META: [(usize, bool); 6] = [
    (0, false),
    (1, false),
    (2, false),
    (0, true),
    (2, true),
    (3, true),
];

// ---- modes ----------------------------------------------------------------------------------------

/// `[ω_ib_b (3) rad/s, s_b (3)]` for `modes::step`; the mode, counters, flags and command are in
/// [`MODES_META`].
pub static MODES: Inputs<6, 4> = Inputs::new([
    [0.1, -0.05, 0.02, 0.3, 0.9, 0.3], // tumbling
    [
        0.001,
        0.002,
        -0.001,
        0.0501860331229,
        0.993683455833,
        0.100372066246,
    ], // calm, Sun aligned
    [0.001, 0.002, -0.001, 0.9, 0.1, 0.42], // calm, Sun far (lost)
    [NAN, 0.0, 0.0, 0.3, 0.9, 0.3],    // rate invalid
]);

/// One `modes::step` case: scalar row, starting mode (as `Mode as u8`), condition counter, fault flags
/// (bit 0 sensor, 1 actuator, 2 mag invalid), command (index into `laws::MODE_COMMANDS`).
#[derive(Clone, Copy)]
pub struct ModeCase {
    /// Row of [`MODES`].
    pub row: usize,
    /// Mode at entry.
    pub mode: u8,
    /// `condition_steps` at entry.
    pub condition_steps: u32,
    /// Fault bits.
    pub faults: u8,
    /// Command index.
    pub command: u8,
}

/// Cases: detumble staying, detumble → sun acquisition (calm counter at its end), acquisition →
/// pointing, pointing nominal, pointing Sun lost, fault persisting → SAFE, GoSafe command, ClearSafe
/// rejected, target tracking with invalid rate.
pub static MODES_META: [ModeCase; 9] = [
    ModeCase {
        row: 0,
        mode: 1,
        condition_steps: 0,
        faults: 0,
        command: 0,
    },
    ModeCase {
        row: 1,
        mode: 1,
        condition_steps: 49,
        faults: 0,
        command: 0,
    },
    ModeCase {
        row: 1,
        mode: 2,
        condition_steps: 49,
        faults: 0,
        command: 0,
    },
    ModeCase {
        row: 1,
        mode: 3,
        condition_steps: 3,
        faults: 0,
        command: 0,
    },
    ModeCase {
        row: 2,
        mode: 3,
        condition_steps: 49,
        faults: 0,
        command: 0,
    },
    ModeCase {
        row: 1,
        mode: 3,
        condition_steps: 0,
        faults: 4,
        command: 0,
    },
    ModeCase {
        row: 1,
        mode: 3,
        condition_steps: 0,
        faults: 0,
        command: 1,
    },
    ModeCase {
        row: 1,
        mode: 0,
        condition_steps: 0,
        faults: 2,
        command: 2,
    },
    ModeCase {
        row: 3,
        mode: 4,
        condition_steps: 0,
        faults: 0,
        command: 0,
    },
];

// ---- guidance -------------------------------------------------------------------------------------

/// `[q_start (4), ω_start (3), ω̇_start (3), q_end (4), ω_end (3), duration s]` for `Quintic::plan`.
pub static QUINTIC_PLAN: Inputs<18, 5> = Inputs::new([
    // Rest to rest, 1 rad, 300 s.
    [
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.693909333613,
        0.139426364909,
        -0.00105839232149,
        0.70643400633,
        0.0,
        0.0,
        0.0,
        300.0,
    ],
    // Moving start (rate and acceleration), moving end.
    [
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.01,
        -0.02,
        0.005,
        1e-4,
        0.0,
        -1e-4,
        0.693909333613,
        0.139426364909,
        -0.00105839232149,
        0.70643400633,
        0.0,
        0.00113,
        0.0,
        120.0,
    ],
    // End in the opposite hemisphere (q_end negated).
    [
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -0.693909333613,
        -0.139426364909,
        0.00105839232149,
        -0.70643400633,
        0.0,
        0.0,
        0.0,
        300.0,
    ],
    // Zero duration: rejected.
    [
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.693909333613,
        0.139426364909,
        -0.00105839232149,
        0.70643400633,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    // Non-finite start rate: rejected.
    [
        Q_IR[0],
        Q_IR[1],
        Q_IR[2],
        Q_IR[3],
        NAN,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.693909333613,
        0.139426364909,
        -0.00105839232149,
        0.70643400633,
        0.0,
        0.0,
        0.0,
        300.0,
    ],
]);

/// `[t s, program]` for `Quintic::evaluate`: program 0 is planned from row 1 of [`QUINTIC_PLAN`] over
/// 300 s from t = 0; program 1 runs from q to −q at rest, so |μ| passes through zero mid-way (the norm
/// guard rejects it).
pub static QUINTIC_EVAL: Inputs<2, 7> = Inputs::new([
    [0.0, 0.0],
    [37.3, 0.0],
    [150.0, 0.0],
    [299.9, 0.0],
    [-5.0, 0.0],  // before the start: clamped
    [NAN, 0.0],   // rejected
    [150.0, 1.0], // degenerate program: rejected by the norm guard
]);

/// `[q_ob (4), ω_rel_b (3), ω̇_rel_b (3), t s]` for `inverse_dynamics::torque` with `GgAeroModel`.
pub static INVERSE_DYNAMICS: Inputs<11, 4> = Inputs::new([
    [
        Q_IR[0], Q_IR[1], Q_IR[2], Q_IR[3], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 10.0,
    ], // at rest in the orbital frame
    [
        0.693909333613,
        0.139426364909,
        -0.00105839232149,
        0.70643400633,
        0.01,
        -0.02,
        0.005,
        1e-4,
        -2e-4,
        5e-5,
        100.0,
    ], // slewing
    [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], // aligned
    [
        Q_IR[0], Q_IR[1], Q_IR[2], Q_IR[3], NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 10.0,
    ], // invalid: zero output
]);

/// `[q_ob (4), ω_ib_b (3)]` for `replan::step`; step numbers etc. in [`REPLAN_META`].
pub static REPLAN: Inputs<7, 3> = Inputs::new([
    [Q_IR[0], Q_IR[1], Q_IR[2], Q_IR[3], 1e-3, 2e-3, -1e-3], // estimate near the start
    [
        0.693909333613,
        0.139426364909,
        -0.00105839232149,
        0.70643400633,
        5e-4,
        1.1e-3,
        2e-4,
    ], // estimate elsewhere on the slew
    [NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],                     // invalid attitude
]);

/// One `replan::step` case: scalar row, `state.step`, `state.segment`, whether a program exists.
#[derive(Clone, Copy)]
pub struct ReplanCase {
    /// Row of [`REPLAN`].
    pub row: usize,
    /// Step counter at entry (dt 0.1 s).
    pub step: u32,
    /// Next segment to re-plan at entry (segments of 30 s = 300 steps).
    pub segment: u32,
    /// Whether the state holds the program planned at t = 0.
    pub program: bool,
}

/// Re-plan steps: the first plan (no previous program), the segment 1 and 9 boundaries (previous
/// program evaluated for the start acceleration), a boundary with an invalid estimate (no re-plan).
pub static REPLAN_REPLANNING: [ReplanCase; 4] = [
    ReplanCase {
        row: 0,
        step: 0,
        segment: 0,
        program: false,
    },
    ReplanCase {
        row: 1,
        step: 300,
        segment: 1,
        program: true,
    },
    ReplanCase {
        row: 1,
        step: 2700,
        segment: 9,
        program: true,
    },
    ReplanCase {
        row: 2,
        step: 600,
        segment: 2,
        program: true,
    },
];

/// Ordinary steps: along the program (early, middle, late in a segment), invalid estimate, and the
/// terminal hold (t ≥ T).
pub static REPLAN_ORDINARY: [ReplanCase; 5] = [
    ReplanCase {
        row: 0,
        step: 5,
        segment: 1,
        program: true,
    },
    ReplanCase {
        row: 1,
        step: 150,
        segment: 1,
        program: true,
    },
    ReplanCase {
        row: 1,
        step: 299,
        segment: 1,
        program: true,
    },
    ReplanCase {
        row: 2,
        step: 150,
        segment: 1,
        program: true,
    },
    ReplanCase {
        row: 1,
        step: 3000,
        segment: 10,
        program: true,
    },
];

/// `[state.step]` (as steps of 0.1 s) for `fourier::step` with M = 6 over 60 s: start, middle, late
/// (saturating lobe), last, finished.
pub static FOURIER_META: [u32; 5] = [0, 77, 300, 599, 600];

// ---- estimation -----------------------------------------------------------------------------------

/// `[b1 (3), r1 (3), σ1, b2 (3), r2 (3), σ2]` for `triad::step` (σ < 0: observation missing).
pub static TRIAD: Inputs<14, 6> = Inputs::new([
    // Sun (0.01 rad) and field (0.05 rad) at ~80°: nominal.
    [
        0.274203239631,
        -0.131942982828,
        0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.180515707724,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        0.05,
    ],
    // Second more accurate: roles swapped, unnormalised inputs.
    [
        0.548406479262,
        -0.263885965656,
        1.905154726166,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.05,
        0.180515707724,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        0.01,
    ],
    // Near-parallel pair (1e-4 rad apart).
    [
        0.274203239631,
        -0.131942982828,
        0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.274227383684,
        -0.131848243303,
        0.952583530603,
        0.200860326096,
        -0.702661148366,
        0.682585115555,
        0.05,
    ],
    // Zero body vector: invalid.
    [
        0.0,
        0.0,
        0.0,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.180515707724,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        0.05,
    ],
    // NaN: invalid.
    [
        NAN,
        0.0,
        0.0,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.180515707724,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        0.05,
    ],
    // Second observation missing.
    [
        0.274203239631,
        -0.131942982828,
        0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.180515707724,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        -1.0,
    ],
]);

/// `[(b (3), r (3), σ) × 3]` for `quest::step::<_, 3>` (σ < 0: observation missing).
pub static QUEST: Inputs<21, 5> = Inputs::new([
    // Three vectors, distinct accuracies.
    [
        0.274203239631,
        -0.131942982828,
        0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.180515707724,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        0.05,
        -0.692417918999,
        -0.0830169690956,
        0.716704686947,
        -0.100458129113,
        0.200916258226,
        0.974443852398,
        0.02,
    ],
    // Two vectors (third missing).
    [
        0.274203239631,
        -0.131942982828,
        0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.180515707724,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        0.05,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -1.0,
    ],
    // Measurement noise (third body vector off by ~0.01 rad): loss > 0.
    [
        0.274203239631,
        -0.141462000603,
        0.951210326774,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.180515707724,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        0.05,
        -0.692417918999,
        -0.0830169690956,
        0.716704686947,
        -0.100458129113,
        0.200916258226,
        0.974443852398,
        0.02,
    ],
    // All near-parallel: rejected.
    [
        0.274203239631,
        -0.131942982828,
        0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        0.274227383684,
        -0.131848243303,
        0.952583530603,
        0.200860326096,
        -0.702661148366,
        0.682585115555,
        0.05,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -1.0,
    ],
    // One valid, one NaN: too few.
    [
        0.274203239631,
        -0.131942982828,
        0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
        NAN,
        0.969548443276,
        -0.165498928714,
        0.904534033733,
        0.301511344578,
        -0.301511344578,
        0.05,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -1.0,
    ],
]);

/// `[q_ib (4), bias (3), P_att rad², P_bias, P_att-bias, gyro (3) rad/s]` for `mekf::propagate` (state
/// rebuilt per call: P block-diagonal with the same cross term on each axis).
pub static MEKF_PROPAGATE: Inputs<13, 5> = Inputs::new([
    // Converged, fine pointing: series branch of Φ.
    [
        Q_ATT[0], Q_ATT[1], Q_ATT[2], Q_ATT[3], 1e-4, -2e-4, 5e-5, 1e-6, 1e-10, -5e-9, 1e-3, -2e-3,
        5e-4,
    ],
    // Detumbling rate: trigonometric branch.
    [
        Q_ATT[0], Q_ATT[1], Q_ATT[2], Q_ATT[3], 1e-4, -2e-4, 5e-5, 1e-3, 1e-8, -2e-6, 0.5, -0.8,
        1.2,
    ],
    // Initial covariance, moderate rate.
    [
        Q_ATT[0], Q_ATT[1], Q_ATT[2], Q_ATT[3], 0.0, 0.0, 0.0, 0.25, 2.5e-5, 0.0, 0.05, 0.02, -0.03,
    ],
    // Correlation at the clamp (ρ > 0.99999): conditioning branch.
    [
        Q_ATT[0], Q_ATT[1], Q_ATT[2], Q_ATT[3], 1e-4, -2e-4, 5e-5, 1e-6, 1e-10, -1e-8, 1e-3, -2e-3,
        5e-4,
    ],
    // Gyro invalid: propagate on the last rate.
    [
        Q_ATT[0], Q_ATT[1], Q_ATT[2], Q_ATT[3], 1e-4, -2e-4, 5e-5, 1e-6, 1e-10, -5e-9, NAN, 0.0,
        0.0,
    ],
]);

/// `[q_ib (4), P_att, P_bias, P_att-bias, b (3), r (3), σ rad]` for `mekf::update_vector`.
pub static MEKF_UPDATE: Inputs<14, 6> = Inputs::new([
    // Exact prediction (z = 0), converged.
    [
        Q_ATT[0],
        Q_ATT[1],
        Q_ATT[2],
        Q_ATT[3],
        1e-6,
        1e-10,
        -5e-9,
        0.274203239631,
        -0.131942982828,
        0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
    ],
    // 0.01 rad innovation, converged: applied.
    [
        Q_ATT[0],
        Q_ATT[1],
        Q_ATT[2],
        Q_ATT[3],
        1e-4,
        1e-8,
        -5e-7,
        0.274203239631,
        -0.141462000603,
        0.951210326774,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
    ],
    // 0.6 rad innovation, initial covariance: applied, large correction.
    [
        Q_ATT[0],
        Q_ATT[1],
        Q_ATT[2],
        Q_ATT[3],
        0.25,
        2.5e-5,
        0.0,
        0.764175337782,
        -0.131942982828,
        0.631369228271,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
    ],
    // 0.6 rad innovation, converged: gated out.
    [
        Q_ATT[0],
        Q_ATT[1],
        Q_ATT[2],
        Q_ATT[3],
        1e-6,
        1e-10,
        -5e-9,
        0.764175337782,
        -0.131942982828,
        0.631369228271,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
    ],
    // Anti-parallel measurement (angle π), initial covariance.
    [
        Q_ATT[0],
        Q_ATT[1],
        Q_ATT[2],
        Q_ATT[3],
        0.25,
        2.5e-5,
        0.0,
        -0.274203239631,
        0.131942982828,
        -0.952577363083,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.5,
    ],
    // Invalid observation.
    [
        Q_ATT[0],
        Q_ATT[1],
        Q_ATT[2],
        Q_ATT[3],
        1e-6,
        1e-10,
        -5e-9,
        NAN,
        0.0,
        0.0,
        0.20076435962,
        -0.702675258669,
        0.682598822707,
        0.01,
    ],
]);

/// Twelve CSS currents (A, `i_max` = 1) for `css::step`.
pub static CSS: Inputs<12, 6> = Inputs::new([
    // Sun (0.6, 0.5, 0.62): six diodes lit, exact fit.
    [
        0.60168708909,
        0.0,
        0.501405907575,
        0.0,
        0.621743325393,
        0.0,
        0.995834714849,
        0.0,
        0.0,
        0.0,
        0.277907362283,
        0.30106630914,
    ],
    // Same with albedo on one diode: outlier removed, refit.
    [
        0.60168708909,
        0.0,
        0.501405907575,
        0.25,
        0.621743325393,
        0.0,
        0.995834714849,
        0.0,
        0.0,
        0.0,
        0.277907362283,
        0.30106630914,
    ],
    // Sun near +x: three lit diodes, two below the lit threshold.
    [
        0.999750093711,
        0.0,
        0.0199950018742,
        0.0,
        0.00999750093711,
        0.0,
        0.594522165298,
        0.0,
        0.559889806155,
        0.0,
        0.582978045584,
        0.0,
    ],
    // Another Sun direction with a glint (1.5 > glint_max) and a NaN channel.
    [
        0.0,
        0.303045763366,
        0.808122035642,
        0.0,
        0.0,
        0.505076272276,
        1.5,
        0.0,
        0.0,
        0.933138949632,
        0.58321184352,
        NAN,
    ],
    // Eclipse: everything below the eclipse threshold.
    [
        0.01, 0.02, 0.0, 0.01, 0.03, 0.0, 0.0, 0.01, 0.0, 0.0, 0.02, 0.0,
    ],
    // All channels invalid.
    [NAN; 12],
]);

/// `[B_prev (3) (NaN: no previous sample), ω⊥_prev (3), B (3)]` for `gyroless_rate::step`.
pub static GYROLESS: Inputs<9, 5> = Inputs::new([
    [
        2.0e-5, -1.0e-5, 3.0e-5, 0.01, 0.0, -0.01, 2.001e-5, -0.998e-5, 2.999e-5,
    ], // nominal
    [
        2.0e-5, -1.0e-5, 3.0e-5, 0.5, 0.5, 0.5, 3.0e-5, 1.0e-5, -1.0e-5,
    ], // fast: saturated
    [
        2.0e-5, -1.0e-5, 3.0e-5, 0.0, 0.0, 0.0, 2.0e-5, -1.0e-5, 3.0e-5,
    ], // no turn
    [NAN, NAN, NAN, 0.0, 0.0, 0.0, 2.0e-5, -1.0e-5, 3.0e-5], // first sample
    [2.0e-5, -1.0e-5, 3.0e-5, 0.0, 0.0, 0.0, 1e-9, 0.0, 0.0], // weak field
]);

/// `[B_raw (3) T]` for `mag_calibration::apply`.
pub static MAG_CAL: Inputs<3, 4> = Inputs::new([
    [2.1e-5, -0.9e-5, 3.2e-5], // nominal
    [1e-3, 1e-3, 1e-3],        // out of range
    [3e38, 3e38, 3e38],        // overflow of the norm in f32
    [NAN, 0.0, 0.0],           // invalid
]);

// ---- models ---------------------------------------------------------------------------------------

/// Epochs (ns since J2000 UTC) for `IgrfCoeffs::at`, `sun_j2000` and `rot_i_e`: 2025-06-21 12:00,
/// 2000-01-01 00:00 (first table row), 2031-01-01 (after the table: clamped), 2012-02-29 06:30:15.5.
pub static EPOCHS_NS: [i64; 4] = [
    803_779_200_000_000_000,
    -43_200_000_000_000,
    978_264_000_000_000_000,
    383_769_015_500_000_000,
];

/// `[r_ecef (3) m]` for the IGRF field at degree 10 and 13: LEO (500 km) at several latitudes, the pole
/// axis (ρ = 0), inside the Earth (rejected).
pub static IGRF_POS: Inputs<3, 6> = Inputs::new([
    [4784857.96809, 843699.558632, 4858672.11489],
    [-5591766.62809, -2035236.60959, -3435600.0],
    [596585.679193, -1033316.70743, 6766811.0325],
    [0.0, 6871200.0, 0.0],
    [0.0, 0.0, 6871200.0],
    [1000.0, 0.0, 0.0],
]);

/// `[r_sat (3) m, r_sun (3) m]` for `eclipse::conical` (Sun at 1 AU along x, 500 km orbit).
pub static ECLIPSE: Inputs<6, 5> = Inputs::new([
    [0.0, 6878137.0, 0.0, 1.495978707e11, 0.0, 0.0], // sunlit
    [-6878137.0, 0.0, 0.0, 1.495978707e11, 0.0, 0.0], // umbra
    [-2574516.84788, 6378137.0, 0.0, 1.495978707e11, 0.0, 0.0], // penumbra (at the disc edge)
    [-2559679.18925, 6384106.12685, 0.0, 1.495978707e11, 0.0, 0.0], // penumbra (nearly lit)
    [1000.0, 0.0, 0.0, 1.495978707e11, 0.0, 0.0],    // inside the Earth: invalid
]);

/// TLE line pairs for `Tle::parse`: valid (ISS, 2024), bad checksum, short line, bad exponent field.
pub static TLES: [(&[u8], &[u8]); 4] = [
    (
        b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999",
        b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607",
    ),
    (
        b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9998",
        b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607",
    ),
    (
        b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999",
        b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.4981536143260",
    ),
    (
        b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306x3 0  9998",
        b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607",
    ),
];

/// Minutes since the TLE epoch for `Sgp4::propagate_minutes`: epoch, a quarter orbit, a day, ten days
/// before the epoch, and NaN (rejected early).
pub static SGP4_MINUTES: [f64; 5] = [0.0, 23.2, 1440.0, -14_400.0, f64::NAN];
