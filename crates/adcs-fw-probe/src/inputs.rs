//! Representative input sets, one per step, written once in `f64` and narrowed to `f32` at compile time.
//!
//! Every row is the flat list of a step's raw inputs (quaternions scalar first). The rows of a set cover
//! the branches of the step (Taylor vs. trigonometric exponential map, the four Shepperd branches, the
//! angle-set singularities, saturation active or not) and one invalid input where the step has a reject
//! path, so min/median/max over a set brackets what the step costs in flight. Quaternions were generated
//! as products of axis-angle rotations (10 significant digits, unit to ~1e-11).

/// A set of `M` input rows of `K` scalars, in both precisions.
pub struct Inputs<const K: usize, const M: usize> {
    /// The rows as written.
    pub f64s: [[f64; K]; M],
    /// The same rows rounded to `f32`.
    pub f32s: [[f32; K]; M],
}

impl<const K: usize, const M: usize> Inputs<K, M> {
    /// Keeps the `f64` rows and their `f32` rounding (evaluated at compile time).
    pub const fn new(f64s: [[f64; K]; M]) -> Self {
        let mut f32s = [[0.0_f32; K]; M];
        let mut i = 0;
        while i < M {
            let mut k = 0;
            while k < K {
                f32s[i][k] = f64s[i][k] as f32;
                k += 1;
            }
            i += 1;
        }
        Self { f64s, f32s }
    }
}

/// Seed A (10a): ψ = 30°, α_n = 60°, φ = 70°.
const Q_10A: [f64; 4] = [
    0.556670399226,
    0.663413948169,
    0.469846310393,
    -0.171010071663,
];
/// Arbitrary attitudes (axis-angle 2.1 rad about (0.3, −0.5, 0.8), 0.6 rad, 2.9 rad).
const Q_R1: [f64; 4] = [
    0.497571047892,
    0.262868933561,
    -0.438114889269,
    0.70098382283,
];
const Q_R2: [f64; 4] = [
    0.955336489126,
    -0.281506444723,
    0.080430412778,
    0.040215206389,
];
const Q_R3: [f64; 4] = [
    0.120502769367,
    0.100279155391,
    0.902512398516,
    -0.401116621563,
];
/// Half-turns about x, y, z (the three non-trace Shepperd branches).
const Q_PI_X: [f64; 4] = [6.12323399574e-17, 1.0, 0.0, 0.0];
const Q_PI_Y: [f64; 4] = [6.12323399574e-17, 0.0, 1.0, 0.0];
const Q_PI_Z: [f64; 4] = [6.12323399574e-17, 0.0, 0.0, 1.0];
const Q_ID: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

/// `[q (4), ω_b rad/s (3), dt s]` for `propagate`.
pub static PROPAGATE: Inputs<8, 8> = Inputs::new([
    [Q_10A[0], Q_10A[1], Q_10A[2], Q_10A[3], 0.0, 0.0, 0.0, 0.1], // at rest: Taylor branch
    [Q_R1[0], Q_R1[1], Q_R1[2], Q_R1[3], 1e-3, -2e-3, 5e-4, 0.1], // fine pointing: Taylor
    [Q_R2[0], Q_R2[1], Q_R2[2], Q_R2[3], 0.0, 0.0, 0.0011, 1.0],  // orbit rate at 1 Hz: Taylor
    [Q_R3[0], Q_R3[1], Q_R3[2], Q_R3[3], 0.3, -0.2, 0.1, 0.1],    // detumbling: trigonometric
    [Q_R1[0], Q_R1[1], Q_R1[2], Q_R1[3], 2.0, 1.0, -3.0, 0.1],    // fast spin: trigonometric
    [Q_R2[0], Q_R2[1], Q_R2[2], Q_R2[3], 0.1, 0.1, 0.1, 0.25],    // slew: trigonometric
    [Q_10A[0], Q_10A[1], Q_10A[2], Q_10A[3], 0.05, 0.0, 0.0, 0.0], // dt = 0
    [Q_R3[0], Q_R3[1], Q_R3[2], Q_R3[3], f64::NAN, 0.0, 0.0, 0.1], // invalid rate: reject path
]);

/// `[q_ref (4), q (4)]` for `error_quat` followed by `phi` (and the bare product).
pub static ERROR_PHI: Inputs<8, 8> = Inputs::new([
    [
        Q_R1[0], Q_R1[1], Q_R1[2], Q_R1[3], Q_R1[0], Q_R1[1], Q_R1[2], Q_R1[3],
    ], // Φ = 0
    [
        Q_R1[0],
        Q_R1[1],
        Q_R1[2],
        Q_R1[3],
        0.497551141778,
        0.262839284055,
        -0.438102761487,
        0.701016649196,
    ], // 1e-4 rad
    [
        Q_R1[0],
        Q_R1[1],
        Q_R1[2],
        Q_R1[3],
        0.661629871227,
        -0.309794009141,
        0.0420418529456,
        0.68154682011,
    ], // 90°
    [
        Q_R2[0],
        Q_R2[1],
        Q_R2[2],
        Q_R2[3],
        0.143015859838,
        0.646842557553,
        0.704031275639,
        -0.255892814467,
    ], // 179.9°
    [
        Q_ID[0], Q_ID[1], Q_ID[2], Q_ID[3], Q_PI_X[0], Q_PI_X[1], Q_PI_X[2], Q_PI_X[3],
    ], // 180°
    [
        Q_R2[0], Q_R2[1], Q_R2[2], Q_R2[3], Q_R3[0], Q_R3[1], Q_R3[2], Q_R3[3],
    ],
    [
        Q_10A[0], Q_10A[1], Q_10A[2], Q_10A[3], Q_R1[0], Q_R1[1], Q_R1[2], Q_R1[3],
    ],
    [
        Q_R3[0], Q_R3[1], Q_R3[2], Q_R3[3], -Q_R3[0], -Q_R3[1], -Q_R3[2], -Q_R3[3],
    ], // q vs −q: Φ = 0
]);

/// `[q (4)]` for `dcm::to_quat(dcm::from_quat(q))`: all four Shepperd branches.
pub static DCM_ROUND_TRIP: Inputs<4, 7> =
    Inputs::new([Q_ID, Q_PI_X, Q_PI_Y, Q_PI_Z, Q_10A, Q_R1, Q_R3]);

/// `[q_ob (4)]` for `SeedAAngles::from_quat`: regular, α_n = 0, α_n = π, and just off α_n = 0.
pub static SEED_A: Inputs<4, 7> = Inputs::new([
    Q_10A,
    Q_R1,
    Q_R3,
    [0.955336489126, 0.295520206661, 0.0, 0.0], // α_n = 0 (rotation about x only)
    [
        5.84974886758e-17,
        1.80953937586e-17,
        0.995004165278,
        0.0998334166468,
    ], // α_n = π
    [
        0.955336489126,
        0.295520206661,
        9.95004165278e-08,
        9.98334166468e-09,
    ], // α_n = 2e-7 rad
    Q_ID,
]);

/// `[q_zb (4)]` for `SeedBAngles::from_quat`: regular and β = ±π/2.
pub static SEED_B: Inputs<4, 6> = Inputs::new([
    [
        0.939834733718,
        0.136581995377,
        0.291302858018,
        0.114885494066,
    ], // (γ, δ, β) = (0.2, −1, 0.3)
    [
        0.130346570757,
        0.694989044152,
        0.694989044152,
        0.130346570757,
    ], // β = +π/2
    [
        -0.252138249688,
        -0.660625690572,
        0.660625690572,
        0.252138249688,
    ], // β = −π/2
    [
        -0.302821466998,
        -0.581158137764,
        0.51298036839,
        0.554441628742,
    ], // (−2.5, 0.4, −1.2)
    [
        0.697975465106,
        0.363738113258,
        -0.531642534462,
        0.312859474244,
    ], // (1.0, −2.9, 0.05)
    Q_R2,
]);

/// `[v (3), limit (3)]` for `saturate_box`.
pub static SATURATE_BOX: Inputs<6, 7> = Inputs::new([
    [0.1, -0.2, 0.05, 0.2, 0.2, 0.2],    // inside
    [0.5, -0.1, 0.0, 0.2, 0.2, 0.2],     // one axis over
    [3.0, -4.0, 5.0, 0.2, 0.2, 0.2],     // all axes over
    [1e30, 1.0, -1.0, 0.2, 0.2, 0.2],    // huge
    [0.1, 0.1, 0.1, 0.0, 0.2, 0.2],      // a zero limit
    [0.1, 0.1, 0.1, -1.0, 0.2, 0.2],     // a negative limit (treated as zero)
    [f64::NAN, 0.0, 0.0, 0.2, 0.2, 0.2], // invalid: zero output
]);

/// `[x]` for the square roots: around 1, tiny, large, zero.
pub static SQRT: Inputs<1, 8> = Inputs::new([
    [2.0],
    [0.5],
    [1.0],
    [3.0],
    [12345.678],
    [1e-20],
    [1e20],
    [0.0],
]);
