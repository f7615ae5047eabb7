//! Seed A's relative equilibria (DIGEST A.5, Tables 3 and 4, Part E items 3–4) from the library
//! (`adcs_sim::analysis::equilibria*`) against the simulator's dynamics and a numeric root search.
//!
//! * Sweep (216 parameter points, every cell of both tables, both signs of `x_d` and `ϑ`): the closed forms
//!   give the printed count and index set; each closed-form attitude is a fixed point of the simulator's
//!   own [`derivative`] (gravity gradient + box aerodynamics, body at rest in the orbital frame); each
//!   rejected candidate is not; and the numeric roots of the residual along each one-parameter family
//!   (sign changes over α, refined by bisection) are exactly the closed-form angles.
//! * The full 3-D solver finds exactly the closed-form sets (one point per cell in release, two points in
//!   debug), and nothing more with twice the starts.
//! * The DIGEST's literal samples.
//!
//! Frames (DIGEST A.3): trajectory axes `X_k = v̂`, `Z_k = r̂` (up), `Y_k = r̂ × v̂`; seed A angles X–Y′–X″.
//! Circular orbit at 400 km, `c₀ = 2.2`, `S_x = 0.01 m²`, `ρ = 1e-13 kg/m³`, `J_x = 0.1 kg·m²`; the other
//! moments follow from `ϑ` (A-u5, A-u9).

use adcs_core::math::angles_seed_a::SeedAAngles;
use adcs_sim::analysis::equilibria::{
    ClosedFormEquilibrium, TABLE4_COUNTS, Table3Params, Table4Params, table3, table3_candidates,
    table3_printed, table4, theta_m,
};
use adcs_sim::analysis::equilibria_model::RelativeModel;
use adcs_sim::analysis::equilibria_solver::{Equilibrium, SolverConfig, find_equilibria};
use adcs_sim::dynamics::{
    EARTH_MU_M3_S2, FnEnvironment, Inputs, Loads, Spacecraft, State, derivative,
};
use adcs_sim::torques::aero_box::{BoxAero, C0_SEED_A};
use adcs_sim::torques::gravity_gradient;
use core::f64::consts::{FRAC_PI_2, PI};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ALT_M: f64 = 400e3;
const RHO: f64 = 1e-13;
const S_X: f64 = 0.01;
const J_X: f64 = 0.1;

/// Model with `J = diag(J_x, J_x + ϑ₁/k, J_x + ϑ₂/k)` where `k` converts ϑ (m) to kg·m².
fn model(r_d: Vector3<f64>, k_s: f64, th1: f64, th2: f64) -> RelativeModel {
    let aero = BoxAero::square(S_X, k_s, C0_SEED_A, r_d).unwrap();
    // ϑ per kg·m² of moment difference, at this orbit and density.
    let probe =
        RelativeModel::earth(Matrix3::identity(), Vector3::zeros(), aero, RHO, ALT_M).unwrap();
    let per = theta_m(1.0, probe.w_orb_rad_s(), C0_SEED_A, probe.q_pa(), S_X);
    let j = Vector3::new(J_X, J_X + th1 / per, J_X + th2 / per);
    RelativeModel::earth(
        Matrix3::from_diagonal(&j),
        Vector3::zeros(),
        aero,
        RHO,
        ALT_M,
    )
    .unwrap()
}

/// `|J ω̇| / scale` of the simulator's own dynamics at attitude `a`, body at rest in the orbital frame.
fn sim_residual(m: &RelativeModel, a: SeedAAngles<f64>) -> f64 {
    let j = *m.inertia_b();
    let sc = Spacecraft::<0>::rigid(j, true).unwrap();
    let aero = *m.aero();
    let (r, v) = (m.radius_m(), m.speed_m_s());
    // Inertial placement: r along x_i, v along y_i, so X_k = y_i, Y_k = z_i, Z_k = x_i.
    let q_io = UnitQuaternion::from_matrix(&Matrix3::from_columns(&[
        Vector3::y(),
        Vector3::z(),
        Vector3::x(),
    ]));
    let q_ob = a.to_quat();
    let omega_b = q_ob.inverse_transform_vector(&Vector3::y()) * m.w_orb_rad_s();
    let x = State::<0>::at_rest(Vector3::new(r, 0.0, 0.0), Vector3::new(0.0, v, 0.0))
        .with_attitude(q_io * q_ob)
        .with_rate(omega_b);
    let rho = m.rho_kg_m3();
    let mut env = FnEnvironment(|_t: f64, x: &State<0>, _u: &Inputs<0>| Loads {
        torque_b_nm: gravity_gradient::torque_b(EARTH_MU_M3_S2, &x.to_body(&x.r_i_m), &j)
            + aero.torque_b(rho, &x.to_body(&x.v_i_m_s)),
        accel_i_m_s2: Vector3::zeros(),
    });
    let d = derivative(&sc, &mut env, &x, &Inputs::default(), 0.0);
    (j * d.omega_ib_b).norm() / m.torque_scale_nm()
}

/// Fixed-point tolerance: rounding of O(1e-16) per torque amplified by the root's conditioning (the
/// sweep stays a tenth of a column's width away from the cell boundaries, where roots merge); a rejected
/// root sits at 1e-4 or more.
const FIXED_POINT_TOL: f64 = 1e-9;
/// Angle agreement of a bisected root with the closed form (bisection to 1e-13 rad; conditioning).
const ROOT_TOL_RAD: f64 = 1e-8;

/// Numeric roots in (0, π) of the residual along the family `(ψ, ·, φ)`, projected on the α rotation
/// axis in body axes, `(0, cos φ, −sin φ)`.
fn family_roots(m: &RelativeModel, psi: f64, phi: f64) -> Vec<f64> {
    let axis = Vector3::new(0.0, phi.cos(), -phi.sin());
    let f = |alpha: f64| {
        m.residual_b(
            &SeedAAngles {
                psi,
                alpha_n: alpha,
                phi,
            }
            .to_quat(),
            None,
        )
        .dot(&axis)
    };
    let n = 720;
    let grid: Vec<f64> = (0..=n)
        .map(|k| 1e-9 + (PI - 2e-9) * k as f64 / n as f64)
        .collect();
    let mut roots = Vec::new();
    let mut prev = f(grid[0]);
    for w in grid.windows(2) {
        let cur = f(w[1]);
        if cur == 0.0 {
            roots.push(w[1]);
        } else if prev.signum() * cur.signum() < 0.0 {
            let (mut a, mut b, mut fa) = (w[0], w[1], prev);
            for _ in 0..60 {
                let c = 0.5 * (a + b);
                let fc = f(c);
                if fc.signum() == fa.signum() {
                    a = c;
                    fa = fc;
                } else {
                    b = c;
                }
            }
            roots.push(0.5 * (a + b));
        }
        prev = cur;
    }
    roots
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v
}

fn assert_same_angles(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(
        got.len(),
        want.len(),
        "{what}: numeric {got:?} closed {want:?}"
    );
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < ROOT_TOL_RAD, "{what}: {g} vs {w}");
    }
}

/// A Table 3 point in column `col`, signs `xd_neg`, `th_pos`, drawn away from the boundaries.
fn table3_point(rng: &mut ChaCha8Rng, xd_neg: bool, th_pos: bool, col: usize) -> Table3Params {
    let x_d: f64 = rng.random_range(0.005..0.04) * if xd_neg { -1.0 } else { 1.0 };
    let y_d = rng.random_range(0.0005..0.006) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let z_d = rng.random_range(0.0005..0.006) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let k_s = rng.random_range(1.0..4.0);
    let mut p = Table3Params {
        x_d_m: x_d,
        y_d_m: y_d,
        z_d_m: z_d,
        k_s,
        theta_m: 0.0,
    };
    let u = p.u_m();
    let mag = match col {
        0 => rng.random_range(0.05..0.9) * u / 3.0,
        1 => u / 3.0 + rng.random_range(0.1..0.9) * (2.0 * u / 3.0),
        _ => u * rng.random_range(1.1..3.0),
    };
    p.theta_m = if th_pos { mag } else { -mag };
    p
}

fn check_table3_point(p: &Table3Params, col: usize) {
    let m = model(
        Vector3::new(p.x_d_m, p.y_d_m, p.z_d_m),
        p.k_s,
        p.theta_m,
        p.theta_m,
    );
    let cands = table3_candidates(p);
    let mut valid: Vec<usize> = cands.iter().filter(|c| c.valid).map(|c| c.index).collect();
    valid.sort_unstable();
    assert_eq!(
        valid,
        table3_printed(p.x_d_m < 0.0, p.theta_m > 0.0, col),
        "{p:?}"
    );
    assert_eq!(table3(p).len(), [8, 12, 16][col]);
    for c in &cands {
        for dpsi in [0.0, PI] {
            let a = SeedAAngles {
                psi: c.angles.psi + dpsi,
                ..c.angles
            };
            let r = sim_residual(&m, a);
            if c.valid {
                assert!(r < FIXED_POINT_TOL, "α{} of {p:?}: {r:e}", c.index);
            } else {
                assert!(
                    r > 1e-6,
                    "rejected α{} of {p:?} is a fixed point ({r:e})",
                    c.index
                );
            }
        }
    }
    let phi1 = p.y_d_m.atan2(p.z_d_m);
    for psi in [0.0, FRAC_PI_2] {
        for phi in [phi1, phi1 + PI] {
            let want: Vec<f64> = cands
                .iter()
                .filter(|c| c.valid && c.angles.psi == psi && (c.angles.phi - phi).abs() < 1e-15)
                .map(|c| c.angles.alpha_n)
                .collect();
            assert_same_angles(
                &family_roots(&m, psi, phi),
                &sorted(want),
                &format!("{p:?} ψ {psi} φ {phi}"),
            );
        }
    }
}

fn table4_point(rng: &mut ChaCha8Rng, xd_neg: bool, row: usize, col: usize) -> Table4Params {
    let x_d: f64 = rng.random_range(0.005..0.04) * if xd_neg { -1.0 } else { 1.0 };
    let ax = x_d.abs();
    let mut draw = |k: usize| match k {
        0 => rng.random_range(0.05..0.9) * ax / 3.0,
        1 => ax / 3.0 + rng.random_range(0.1..0.9) * (2.0 * ax / 3.0),
        _ => ax * rng.random_range(1.1..3.0),
    };
    let (t1, t2) = (draw(row), draw(col));
    Table4Params {
        x_d_m: x_d,
        k_s: rng.random_range(1.0..4.0),
        theta1_m: t1,
        theta2_m: t2,
    }
}

fn check_table4_point(p: &Table4Params, row: usize, col: usize) {
    let m = model(
        Vector3::new(p.x_d_m, 0.0, 0.0),
        p.k_s,
        p.theta1_m,
        p.theta2_m,
    );
    let (eq, rejected) = table4(p);
    assert_eq!(p.cell(), (row, col));
    assert_eq!(eq.len(), TABLE4_COUNTS[row][col], "{p:?}");
    for e in &eq {
        let r = sim_residual(&m, e.angles);
        assert!(
            r < FIXED_POINT_TOL,
            "combination {} of {p:?}: {r:e}",
            e.label
        );
    }
    for e in &rejected {
        assert!(
            sim_residual(&m, e.angles) > 1e-6,
            "rejected combination {} of {p:?}",
            e.label
        );
    }
    for psi in [0.0, FRAC_PI_2] {
        for phi in [0.0, FRAC_PI_2] {
            let want: Vec<f64> = eq
                .iter()
                .filter(|e| e.label >= 3 && e.angles.psi == psi && e.angles.phi == phi)
                .map(|e| e.angles.alpha_n)
                .collect();
            assert_same_angles(
                &family_roots(&m, psi, phi),
                &sorted(want),
                &format!("{p:?} ψ {psi} φ {phi}"),
            );
        }
    }
}

#[test]
fn closed_forms_equal_numeric_roots_on_216_points_in_every_cell() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut points = 0;
    for xd_neg in [true, false] {
        for th_pos in [true, false] {
            for col in 0..3 {
                for _ in 0..12 {
                    check_table3_point(&table3_point(&mut rng, xd_neg, th_pos, col), col);
                    points += 1;
                }
            }
        }
    }
    for xd_neg in [true, false] {
        for row in 0..3 {
            for col in 0..3 {
                for _ in 0..4 {
                    check_table4_point(&table4_point(&mut rng, xd_neg, row, col), row, col);
                    points += 1;
                }
            }
        }
    }
    assert_eq!(points, 216);
}

/// The solver's set equals the closed-form set: same count, and each closed-form attitude within 1e-6
/// rad of one solver root (the solver's tolerance on the torque, conditioned by the Jacobian).
fn assert_solver_matches(
    m: &RelativeModel,
    closed: &[ClosedFormEquilibrium],
    starts: usize,
) -> Vec<Equilibrium> {
    let cfg = SolverConfig {
        starts,
        ..Default::default()
    };
    let found = find_equilibria(m, &cfg).unwrap();
    assert_eq!(
        found.len(),
        closed.len(),
        "solver {} vs closed {}",
        found.len(),
        closed.len()
    );
    for c in closed {
        let q = c.angles.to_quat();
        let d = found
            .iter()
            .map(|e| 2.0 * e.q_ob.coords.dot(&q.coords).abs().min(1.0).acos())
            .fold(f64::INFINITY, f64::min);
        assert!(
            d < 1e-6,
            "closed form {} at {:?} not found ({d})",
            c.label,
            c.angles
        );
    }
    for e in &found {
        assert!(e.residual_rel < 1e-10);
    }
    found
}

type Cells = (Vec<Table3Params>, Vec<Table4Params>);

fn one_point_per_cell() -> Cells {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut t3 = Vec::new();
    for xd_neg in [true, false] {
        for th_pos in [true, false] {
            for col in 0..3 {
                t3.push(table3_point(&mut rng, xd_neg, th_pos, col));
            }
        }
    }
    let mut t4 = Vec::new();
    for row in 0..3 {
        for col in 0..3 {
            t4.push(table4_point(&mut rng, row % 2 == 0, row, col));
        }
    }
    (t3, t4)
}

// Debug: two points (Table 3's 16-equilibria cell and Table 4's 24), 2048 starts.
#[test]
fn solver_finds_the_closed_form_sets() {
    let p3 = Table3Params {
        x_d_m: -0.02,
        y_d_m: 0.002,
        z_d_m: 0.003,
        k_s: 3.0,
        theta_m: 0.14,
    };
    let m = model(
        Vector3::new(p3.x_d_m, p3.y_d_m, p3.z_d_m),
        p3.k_s,
        p3.theta_m,
        p3.theta_m,
    );
    assert_solver_matches(&m, &table3(&p3), 2048);
    let p4 = Table4Params {
        x_d_m: -0.03,
        k_s: 3.0,
        theta1_m: 0.05,
        theta2_m: 0.06,
    };
    let m = model(
        Vector3::new(p4.x_d_m, 0.0, 0.0),
        p4.k_s,
        p4.theta1_m,
        p4.theta2_m,
    );
    assert_solver_matches(&m, &table4(&p4).0, 2048);
}

#[test]
#[ignore = "release: the full 3-D search in all 21 cells, then with twice the starts"]
fn solver_finds_the_closed_form_sets_in_every_cell() {
    let (t3, t4) = one_point_per_cell();
    for p in &t3 {
        let m = model(
            Vector3::new(p.x_d_m, p.y_d_m, p.z_d_m),
            p.k_s,
            p.theta_m,
            p.theta_m,
        );
        assert_solver_matches(&m, &table3(p), 4096);
        assert_solver_matches(&m, &table3(p), 8192);
    }
    for p in &t4 {
        let m = model(
            Vector3::new(p.x_d_m, 0.0, 0.0),
            p.k_s,
            p.theta1_m,
            p.theta2_m,
        );
        assert_solver_matches(&m, &table4(p).0, 4096);
        assert_solver_matches(&m, &table4(p).0, 8192);
    }
}

// DIGEST Part E item 3's sample (x_d = ∓0.02, y_d = 0.002, z_d = 0.003, k_s = 3, u = 0.0696): the counts
// 8 / 12 / 16 at |ϑ| = u/6, 2u/3, 2u for both signs of x_d and ϑ.
#[test]
fn table3_digest_sample_counts() {
    for x_d in [-0.02, 0.02] {
        let mut p = Table3Params {
            x_d_m: x_d,
            y_d_m: 0.002,
            z_d_m: 0.003,
            k_s: 3.0,
            theta_m: 0.0,
        };
        let u = p.u_m();
        assert!((u - 0.0696).abs() < 5e-5, "u = {u}");
        for (mag, count) in [(u / 6.0, 8), (2.0 * u / 3.0, 12), (2.0 * u, 16)] {
            for s in [1.0, -1.0] {
                p.theta_m = s * mag;
                assert_eq!(table3(&p).len(), count);
            }
        }
    }
}

// DIGEST Part E item 4: x_d = −0.03, k_s = 3, ϑ1 = 0.05, ϑ2 = 0.06 → α3..α6 = 59.036°, 161.565°,
// 53.130°, 167.471° (printed to 3 decimals: tolerance 5e-4°) and 24 equilibria, at the stated (ψ, φ).
#[test]
fn table4_digest_sample() {
    let p = Table4Params {
        x_d_m: -0.03,
        k_s: 3.0,
        theta1_m: 0.05,
        theta2_m: 0.06,
    };
    let (eq, rejected) = table4(&p);
    assert_eq!((eq.len(), rejected.len()), (24, 0));
    let expect = [
        (3, 0.0, 0.0, 59.036),
        (4, FRAC_PI_2, 0.0, 161.565),
        (5, 0.0, FRAC_PI_2, 53.130),
        (6, FRAC_PI_2, FRAC_PI_2, 167.471),
    ];
    for (c, psi, phi, deg) in expect {
        let e = eq
            .iter()
            .find(|e| e.label == c && e.angles.psi == psi && e.angles.phi == phi)
            .unwrap();
        assert!((e.angles.alpha_n.to_degrees() - deg).abs() < 5e-4, "α{c}");
    }
}
