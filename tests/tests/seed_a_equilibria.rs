//! Seed A's relative equilibria under gravity-gradient and aerodynamic torques (DIGEST A.5, Tables 3 and 4,
//! Part E items 3–4) are fixed points of the simulator's dynamics.
//!
//! For sampled parameters in every cell of both tables, the closed forms (A-u5)–(A-u9) with the validity
//! filter of DIGEST A.5.1 give the angles `(ψ, φ, α)`; the test checks the count and the index set of each
//! cell against the table, then puts the body at rest in the orbital frame at each attitude (absolute rate
//! `ω_orb` about the orbit normal) and asks the simulator's own [`derivative`] — with its gravity-gradient
//! and box-aerodynamics models — for `ω̇`. A relative equilibrium has
//! `M_gr + M_a − ω_orb × J ω_orb = 0`, i.e. `ω̇ = 0`. Roots the filter rejects must not be equilibria, and a
//! scan of the residual along each one-parameter family finds no root the closed forms missed.
//!
//! Frames (DIGEST A.3): trajectory axes `X_k = v̂`, `Z_k = r̂` (up), `Y_k = r̂ × v̂`; seed A angles X–Y′–X″
//! (`adcs_core::math::angles_seed_a`). Circular orbit at 400 km, `c₀ = 2.2`, `S_x = 0.01 m²`,
//! `ρ = 1e-13 kg/m³`, `J_x = 0.01 kg·m²`; the other moments follow from the sampled `ϑ` (A-u5, A-u9).

use adcs_core::math::angles_seed_a::SeedAAngles;
use adcs_core::math::dcm;
use adcs_sim::dynamics::{
    EARTH_MU_M3_S2, FnEnvironment, Inputs, Loads, Spacecraft, State, derivative,
};
use adcs_sim::torques::aero_box::{BoxAero, C0_SEED_A};
use adcs_sim::torques::gravity_gradient;
use core::f64::consts::{FRAC_PI_2, PI};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Orbit and flow of the samples.
struct Setup {
    r_m: f64,
    v_m_s: f64,
    w_orb: f64,
    rho: f64,
    s_x: f64,
    /// `c₀ q S_x / ω²`: converts ϑ (m) into a moment-of-inertia difference (kg·m²).
    k: f64,
}

fn setup() -> Setup {
    let r_m: f64 = 6_378_137.0 + 400e3;
    let v_m_s = (EARTH_MU_M3_S2 / r_m).sqrt();
    let w_orb = (EARTH_MU_M3_S2 / r_m.powi(3)).sqrt();
    let rho = 1e-13;
    let s_x = 0.01;
    let q = 0.5 * rho * v_m_s * v_m_s;
    Setup {
        r_m,
        v_m_s,
        w_orb,
        rho,
        s_x,
        k: C0_SEED_A * q * s_x / (w_orb * w_orb),
    }
}

/// Residual `J ω̇` of the simulator's dynamics (N·m) at attitude `a` with the body at rest in the orbital
/// frame, and a scale (sum of the magnitudes of the three torques, at least `ω²J_x`) to make it relative.
fn residual(
    s: &Setup,
    j_diag: Vector3<f64>,
    r_d: Vector3<f64>,
    k_s: f64,
    a: SeedAAngles<f64>,
) -> (Vector3<f64>, f64) {
    let j = Matrix3::from_diagonal(&j_diag);
    let sc = Spacecraft::<0>::rigid(j, true).unwrap();
    let aero = BoxAero::square(s.s_x, k_s, C0_SEED_A, r_d).unwrap();
    // Inertial placement: r along inertial x, v along y, so X_k = y, Y_k = z, Z_k = x.
    let r_i = Vector3::new(s.r_m, 0.0, 0.0);
    let v_i = Vector3::new(0.0, s.v_m_s, 0.0);
    let q_io = dcm::to_quat(&Matrix3::from_columns(&[
        Vector3::y(),
        Vector3::z(),
        Vector3::x(),
    ]))
    .unwrap();
    let q_ib: UnitQuaternion<f64> = q_io * a.to_quat();
    let omega_b = q_ib.inverse_transform_vector(&(Vector3::z() * s.w_orb));
    let x = State::<0>::at_rest(r_i, v_i)
        .with_attitude(q_ib)
        .with_rate(omega_b);
    let rho = s.rho;
    let mut scale = 0.0;
    let mut env = FnEnvironment(|_t: f64, x: &State<0>, _u: &Inputs<0>| {
        let gg = gravity_gradient::torque_b(EARTH_MU_M3_S2, &x.to_body(&x.r_i_m), &j);
        let ma = aero.torque_b(rho, &x.to_body(&x.v_i_m_s));
        scale = gg.norm() + ma.norm() + x.omega_ib_b.cross(&(j * x.omega_ib_b)).norm();
        Loads {
            torque_b_nm: gg + ma,
            accel_i_m_s2: Vector3::zeros(),
        }
    });
    let d = derivative(&sc, &mut env, &x, &Inputs::default(), 0.0);
    // Where every torque vanishes (α = 0 along principal axes), measure against the gyroscopic scale
    // ω²·J_x instead of zero.
    (j * d.omega_ib_b, scale.max(s.w_orb * s.w_orb * j_diag.x))
}

fn arcctg(c: f64) -> f64 {
    1f64.atan2(c)
}

/// One root of (A-u7): index i, angles, and whether the validity filter accepts it.
#[derive(Debug, Clone, Copy)]
struct Root {
    i: usize,
    psi: f64,
    phi: f64,
    alpha: f64,
    valid: bool,
}

/// All 16 candidate roots of (A-u7) for CoP offset `r_d`, `k_s` and `ϑ` (Table 3 case). Roots with a
/// negative discriminant are omitted; real roots carry the sign filter's verdict.
fn table3_roots(r_d: Vector3<f64>, k_s: f64, theta: f64) -> Vec<Root> {
    let (xd, yd, zd) = (r_d.x, r_d.y, r_d.z);
    let w = k_s * (yd.abs() + zd.abs());
    let rho = (yd * yd + zd * zd).sqrt();
    let phi1 = yd.atan2(zd);
    let mut out = Vec::new();
    for i in 1..=16usize {
        let p = if i <= 8 { -3.0 } else { 1.0 };
        let q = if matches!(i, 1..=4 | 9..=12) {
            1.0
        } else {
            -1.0
        };
        let first = matches!((i - 1) % 4, 0 | 1);
        let sign = if i % 2 == 1 { 1.0 } else { -1.0 };
        let (cot, ok_sign) = if first {
            let r = q * w + p * theta - xd;
            let disc = r * r + 4.0 * xd * q * w;
            if disc < 0.0 {
                continue;
            }
            let c = (-r + sign * disc.sqrt()) / (2.0 * q * rho);
            (c, c > 0.0)
        } else {
            let r = q * w + p * theta + xd;
            let disc = r * r - 4.0 * xd * q * w;
            if disc < 0.0 {
                continue;
            }
            let c = (-r + sign * disc.sqrt()) / (-2.0 * q * rho);
            (c, c < 0.0)
        };
        out.push(Root {
            i,
            psi: if i <= 8 { 0.0 } else { FRAC_PI_2 },
            phi: if q > 0.0 { phi1 } else { phi1 + PI },
            alpha: arcctg(cot),
            valid: ok_sign,
        });
    }
    out
}

/// Table 3 as printed (DIGEST A.5.1): α indices for (ψ row, φ, sign ϑ, |ϑ| range), x_d < 0 and x_d > 0.
fn table3_expected(xd_negative: bool, theta_positive: bool, range: usize) -> Vec<usize> {
    let pick = |neg: Vec<usize>, pos: Vec<usize>| if xd_negative { neg } else { pos };
    let mut v = Vec::new();
    // ψ = 0, φ1
    v.extend(match (theta_positive, range) {
        (true, 0) | (false, _) => pick(vec![3], vec![1]),
        (true, _) => pick(vec![1, 2, 3], vec![1, 3, 4]),
    });
    // ψ = 0, φ2
    v.extend(match (theta_positive, range) {
        (true, _) | (false, 0) => pick(vec![6], vec![8]),
        (false, _) => pick(vec![6, 7, 8], vec![5, 6, 8]),
    });
    // ψ = π/2, φ1
    v.extend(match (theta_positive, range) {
        (false, 2) => pick(vec![9, 10, 11], vec![9, 11, 12]),
        _ => pick(vec![11], vec![9]),
    });
    // ψ = π/2, φ2
    v.extend(match (theta_positive, range) {
        (true, 2) => pick(vec![14, 15, 16], vec![13, 14, 16]),
        _ => pick(vec![14], vec![16]),
    });
    v.sort_unstable();
    v
}

/// Relative tolerance of a fixed point: the closed forms are evaluated in f64 away from the cell
/// boundaries (no near-double roots), so the residual is rounding of O(1e-16) on each torque, amplified by
/// the root's conditioning; 1e-9 leaves ample margin while a rejected root sits at O(1e-2 … 1).
const FIXED_POINT_TOL: f64 = 1e-9;

#[test]
fn table3_every_cell_counts_sets_and_fixed_points() {
    let s = setup();
    let (yd, zd, k_s): (f64, f64, f64) = (0.002, 0.003, 3.0);
    let w = k_s * (yd + zd);
    for xd in [-0.02, 0.02] {
        let u = (w.sqrt() + f64::abs(xd).sqrt()).powi(2);
        // Sample |ϑ| inside each range: u/6, 2u/3, 2u.
        for (range, mag) in [(0usize, u / 6.0), (1, 2.0 * u / 3.0), (2, 2.0 * u)] {
            for theta in [mag, -mag] {
                let r_d = Vector3::new(xd, yd, zd);
                let roots = table3_roots(r_d, k_s, theta);
                let mut found: Vec<usize> = roots.iter().filter(|r| r.valid).map(|r| r.i).collect();
                found.sort_unstable();
                let expect = table3_expected(xd < 0.0, theta > 0.0, range);
                assert_eq!(found, expect, "x_d {xd}, ϑ {theta}, range {range}");
                let count = 2 * found.len();
                assert_eq!(count, [8, 12, 16][range]);
                // J_y = J_z = J_n with ϑ = ω²(J_n − J_x)/(c₀ q S_x).
                let jx = 0.01;
                let jn = jx + theta * s.k;
                assert!(jn > 0.0);
                let j = Vector3::new(jx, jn, jn);
                for r in &roots {
                    for dpsi in [0.0, PI] {
                        let a = SeedAAngles {
                            psi: r.psi + dpsi,
                            alpha_n: r.alpha,
                            phi: r.phi,
                        };
                        let (res, scale) = residual(&s, j, r_d, k_s, a);
                        let rel = res.norm() / scale;
                        if r.valid {
                            assert!(
                                rel < FIXED_POINT_TOL,
                                "α{} = {:.3}°: residual {rel:e}",
                                r.i,
                                r.alpha.to_degrees()
                            );
                        } else {
                            assert!(rel > 1e-3, "rejected α{} is an equilibrium ({rel:e})", r.i);
                        }
                    }
                }
                // No equilibrium missed along the four families: sign changes of the residual along the
                // common torque direction n̂ = (0, z_d, −y_d)/ρ over α ∈ (0, π).
                let n_hat = Vector3::new(0.0, zd, -yd).normalize();
                let phi1 = yd.atan2(zd);
                let mut scanned = 0;
                for psi in [0.0, FRAC_PI_2] {
                    for phi in [phi1, phi1 + PI] {
                        let f = |alpha: f64| {
                            residual(
                                &s,
                                j,
                                r_d,
                                k_s,
                                SeedAAngles {
                                    psi,
                                    alpha_n: alpha,
                                    phi,
                                },
                            )
                            .0
                            .dot(&n_hat)
                        };
                        let m = 4000;
                        let mut prev = f(1e-6);
                        for k in 1..=m {
                            let alpha = PI * k as f64 / m as f64 - if k == m { 1e-6 } else { 0.0 };
                            let cur = f(alpha);
                            if cur.signum() != prev.signum() {
                                scanned += 1;
                            }
                            prev = cur;
                        }
                    }
                }
                assert_eq!(scanned, found.len(), "scan x_d {xd}, ϑ {theta}");
            }
        }
    }
}

/// `(combination, ψ, φ, α)` of Table 4.
type Eq4 = (usize, f64, f64, f64);

/// Table 4 combinations (DIGEST A.5.2, [A-u8]): returns the equilibria `(combination, ψ, φ, α)` and, for
/// the conditional combinations whose condition fails, the formula's angle as a "rejected" candidate.
fn table4(xd: f64, k_s: f64, th1: f64, th2: f64) -> (Vec<Eq4>, Vec<Eq4>) {
    let mut eq = Vec::new();
    let mut rejected = Vec::new();
    for k in 0..4 {
        let s = k as f64 * FRAC_PI_2;
        eq.push((1, 0.0, s, 0.0)); // α = 0, ψ + φ = s
        eq.push((2, 0.0, -s, PI)); // α = π, ψ − φ = s
    }
    let ax = xd.abs();
    let combos = [
        (
            3,
            ax / 3.0 < th2.abs(),
            0.0,
            0.0,
            arcctg(xd * k_s / (-3.0 * th2 + th2.signum() * ax)),
        ),
        (
            4,
            ax < th2.abs(),
            FRAC_PI_2,
            0.0,
            arcctg(xd * k_s / (th2 - th2.signum() * ax)),
        ),
        (
            5,
            ax / 3.0 < th1.abs(),
            0.0,
            FRAC_PI_2,
            arcctg(xd * k_s / (-3.0 * th1 + th1.signum() * ax)),
        ),
        (
            6,
            ax < th1.abs(),
            FRAC_PI_2,
            FRAC_PI_2,
            arcctg(xd * k_s / (th1 - th1.signum() * ax)),
        ),
    ];
    for (c, cond, psi, phi, alpha) in combos {
        let list = if cond { &mut eq } else { &mut rejected };
        for dpsi in [0.0, PI] {
            for dphi in [0.0, PI] {
                list.push((c, psi + dpsi, phi + dphi, alpha));
            }
        }
    }
    (eq, rejected)
}

#[test]
fn table4_every_cell_counts_and_fixed_points() {
    let s = setup();
    let (xd, k_s) = (-0.03, 3.0);
    let ranges = [0.005, 0.02, 0.06]; // inside (0, |x_d|/3), (|x_d|/3, |x_d|), (|x_d|, ∞)
    let expected = [[8, 12, 16], [12, 16, 20], [16, 20, 24]];
    for (i1, th1) in ranges.iter().enumerate() {
        for (i2, th2) in ranges.iter().enumerate() {
            let (eq, rejected) = table4(xd, k_s, *th1, *th2);
            assert_eq!(eq.len(), expected[i1][i2], "ϑ1 {th1}, ϑ2 {th2}");
            let jx = 0.01;
            let j = Vector3::new(jx, jx + th1 * s.k, jx + th2 * s.k);
            let r_d = Vector3::new(xd, 0.0, 0.0);
            for (c, psi, phi, alpha) in &eq {
                let (res, scale) = residual(
                    &s,
                    j,
                    r_d,
                    k_s,
                    SeedAAngles {
                        psi: *psi,
                        alpha_n: *alpha,
                        phi: *phi,
                    },
                );
                assert!(
                    res.norm() / scale < FIXED_POINT_TOL,
                    "combination {c}: {:e}",
                    res.norm() / scale
                );
            }
            for (c, psi, phi, alpha) in &rejected {
                let (res, scale) = residual(
                    &s,
                    j,
                    r_d,
                    k_s,
                    SeedAAngles {
                        psi: *psi,
                        alpha_n: *alpha,
                        phi: *phi,
                    },
                );
                assert!(
                    res.norm() / scale > 1e-3,
                    "combination {c} outside its condition is an equilibrium"
                );
            }
        }
    }
}

#[test]
fn table4_regression_sample() {
    // DIGEST Part E item 4: x_d = −0.03, k_s = 3, ϑ1 = 0.05, ϑ2 = 0.06 → α3..α6 = 59.036°, 161.565°,
    // 53.130°, 167.471° and 24 equilibria. Printed to 3 decimals: tolerance 5e-4°.
    let (eq, _) = table4(-0.03, 3.0, 0.05, 0.06);
    assert_eq!(eq.len(), 24);
    for (c, want) in [(3, 59.036), (4, 161.565), (5, 53.130), (6, 167.471)] {
        let (_, _, _, a) = eq.iter().find(|e| e.0 == c).unwrap();
        assert!(
            (a.to_degrees() - want).abs() < 5e-4,
            "α{c} = {}",
            a.to_degrees()
        );
    }
    // And they are fixed points of the dynamics with the corresponding inertia.
    let s = setup();
    let j = Vector3::new(0.01, 0.01 + 0.05 * s.k, 0.01 + 0.06 * s.k);
    for (c, psi, phi, alpha) in &eq {
        let (res, scale) = residual(
            &s,
            j,
            Vector3::new(-0.03, 0.0, 0.0),
            3.0,
            SeedAAngles {
                psi: *psi,
                alpha_n: *alpha,
                phi: *phi,
            },
        );
        assert!(res.norm() / scale < FIXED_POINT_TOL, "combination {c}");
    }
}
