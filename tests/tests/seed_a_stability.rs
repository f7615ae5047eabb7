//! Linear stability of relative equilibria (`adcs_sim::analysis::equilibria_stability`) against the
//! classical result for pure gravity gradient on a circular orbit (Hughes, *Spacecraft Attitude
//! Dynamics*, §9.3; DeBra & Delp 1961): with the body's principal axes along velocity (moment `J₁`), orbit
//! normal (`J₂`) and radius (`J₃`), and `σ₁ = (J₂ − J₃)/J₁`, `σ₃ = (J₂ − J₁)/J₃`,
//! * pitch is stable iff `J₁ > J₃`;
//! * roll–yaw (`s⁴ + b s² + c = 0`, `b = 1 + 3σ₁ + σ₁σ₃`, `c = 4σ₁σ₃`) iff `b > 0`, `c > 0`, `b² > 4c`.
//!
//! Linearly stable points with `σ₁, σ₃ > 0` are the Lagrange region (`J₂ > J₁ > J₃`), those with
//! `σ₁, σ₃ < 0` the DeBra–Delp region. The library must call exactly those "marginal" (the system is
//! Hamiltonian: purely imaginary eigenvalues) and every other point "unstable", on a grid of inertia
//! ratios; points within 0.02 of a boundary are skipped (there eigenvalues collide and the verdict depends
//! on the tolerance).

use adcs_sim::analysis::equilibria_model::RelativeModel;
use adcs_sim::analysis::equilibria_solver::{SolverConfig, find_equilibria};
use adcs_sim::analysis::equilibria_stability::{Stability, stability};
use adcs_sim::torques::aero_box::{BoxAero, C0_SEED_A};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

fn gg_model(j: Vector3<f64>) -> RelativeModel {
    let aero = BoxAero::new(0.3, 0.1, 0.1, C0_SEED_A, Vector3::zeros()).unwrap();
    RelativeModel::earth(
        Matrix3::from_diagonal(&j),
        Vector3::zeros(),
        aero,
        0.0,
        500e3,
    )
    .unwrap()
}

/// Classical verdict and the smallest distance of its quantities from their boundaries (relative).
fn classical(j: Vector3<f64>) -> (bool, f64) {
    let (j1, j2, j3) = (j.x, j.y, j.z);
    let (s1, s3) = ((j2 - j3) / j1, (j2 - j1) / j3);
    let b = 1.0 + 3.0 * s1 + s1 * s3;
    let c = 4.0 * s1 * s3;
    let pitch = (j1 - j3) / j2;
    let disc = b * b - 4.0 * c;
    let stable = pitch > 0.0 && b > 0.0 && c > 0.0 && disc > 0.0;
    let margin = [pitch.abs(), b.abs(), c.abs(), disc.abs() / (1.0 + b * b)]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    (stable, margin)
}

#[test]
fn gravity_gradient_stability_matches_lagrange_and_debra_delp_on_a_grid() {
    let (mut lagrange, mut debra_delp, mut unstable, mut checked) = (0, 0, 0, 0);
    let n = 40;
    for a in 0..n {
        for b in 0..n {
            // σ₁, σ₃ on (−1, 1); J₂ = 1, J₃ = (1 − σ₁)/(1 − σ₁σ₃), J₁ = 1 − σ₃ J₃.
            let s1 = -0.975 + 1.95 * a as f64 / (n - 1) as f64;
            let s3 = -0.975 + 1.95 * b as f64 / (n - 1) as f64;
            let j3 = (1.0 - s1) / (1.0 - s1 * s3);
            let j1 = 1.0 - s3 * j3;
            if !(j1 > 0.0 && j3 > 0.0) {
                continue;
            }
            let j = Vector3::new(j1, 1.0, j3);
            let (want, margin) = classical(j);
            if margin < 0.02 {
                continue;
            }
            let rep = stability(&gg_model(j), &UnitQuaternion::identity());
            checked += 1;
            if want {
                assert_eq!(
                    rep.stability,
                    Stability::Marginal,
                    "σ₁ {s1} σ₃ {s3}: {:?}",
                    rep.eigenvalues_rad_s
                );
                if s1 > 0.0 {
                    lagrange += 1;
                } else {
                    debra_delp += 1;
                }
            } else {
                assert_eq!(
                    rep.stability,
                    Stability::Unstable,
                    "σ₁ {s1} σ₃ {s3}: {:?}",
                    rep.eigenvalues_rad_s
                );
                unstable += 1;
            }
        }
    }
    assert!(checked > 1000, "{checked}");
    assert!(
        lagrange > 100 && debra_delp > 5 && unstable > 500,
        "{lagrange} {debra_delp} {unstable}"
    );
}

// With three different moments, pure gravity gradient has the 24 principal-axis equilibria; the solver
// finds them and the classical rule, applied to each axis assignment, picks the linearly stable ones:
// 4 for a Lagrange body (largest moment on the normal, smallest on the radius), 4 more for a body whose
// other assignment lies in the DeBra–Delp region.
#[test]
fn solver_and_stability_on_pure_gravity_gradient() {
    // DeBra–Delp point σ₁ = −0.05, σ₃ = −0.9 with J₂ = 1 (same formulas as the grid).
    let (s1, s3) = (-0.05, -0.9);
    let j3 = (1.0 - s1) / (1.0 - s1 * s3);
    let debra_delp = Vector3::new(1.0 - s3 * j3, 1.0, j3);
    assert!(classical(debra_delp).0 && classical(debra_delp).1 > 0.02);
    for j in [Vector3::new(0.02, 0.03, 0.01), debra_delp] {
        let m = gg_model(j);
        let eq = find_equilibria(
            &m,
            &SolverConfig {
                starts: 1024,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(eq.len(), 24);
        let mut stable_found = 0;
        for e in &eq {
            // The moments along velocity, normal and radius of this attitude.
            let r = e.q_ob.to_rotation_matrix();
            let axes =
                [Vector3::x(), Vector3::y(), Vector3::z()].map(|a| r.inverse_transform_vector(&a));
            let jj = axes.map(|a| a.dot(&(m.inertia_b() * a)));
            let (want, _) = classical(Vector3::new(jj[0], jj[1], jj[2]));
            assert_eq!(
                e.stability.stability.linearly_stable(),
                want,
                "{:?} moments {jj:?}",
                e.angles
            );
            stable_found += usize::from(want);
        }
        let expect = if j.x > j.y { 8 } else { 4 };
        assert_eq!(stable_found, expect, "{j}");
    }
}
