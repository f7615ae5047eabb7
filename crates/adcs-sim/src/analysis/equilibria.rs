//! Closed-form relative equilibria of seed A's CubeSat under gravity-gradient and aerodynamic torques on a
//! circular orbit: DIGEST A.5, Tables 3 and 4, (A-u5)–(A-u9), with the validity filter of A.5.1.
//!
//! * Case 1 ([`table3`]): dynamically symmetric body (`J_y = J_z = J_n`), centre of pressure offset along
//!   all three axes. (A-u5) defines `w = k_s(|y_d| + |z_d|)`, `u = (√w + √|x_d|)²` and
//!   `ϑ = ω²(J_n − J_x)/(c₀ q S_x)`; (A-u6) the two proper rotations `φ₁ = atan2(y_d, z_d)`, `φ₂ = φ₁ + π`;
//!   (A-u7) the sixteen candidate angles of attack `α₁ … α₁₆` at `ψ ∈ {0, π/2}`. A candidate is an
//!   equilibrium only if it is real and its cotangent has the sign its branch assumes (first formula
//!   `cos α > 0`, second `cos α < 0`): exactly this filter reproduces every cell of Table 3. Each accepted
//!   angle gives two equilibria, at `ψ` and `ψ + π` (gravity and gyroscopic terms are quadratic), so the
//!   cells count 8 / 12 / 16 for `|ϑ| < u/3`, `u/3 < |ϑ| < u`, `u < |ϑ|`.
//! * Case 2 ([`table4`]): three different moments, offset along `x` only. (A-u9) defines
//!   `ϑ₁ = ω²(J_y − J_x)/(c₀ q S_x)`, `ϑ₂ = ω²(J_z − J_x)/(c₀ q S_x)`; [A-u8] lists the six angle
//!   combinations, the conditional ones (3)–(6) existing for `|x_d|/3 < |ϑ₂|`, `|x_d| < |ϑ₂|`,
//!   `|x_d|/3 < |ϑ₁|`, `|x_d| < |ϑ₁|`; 8 to 24 equilibria.
//!
//! Angles are seed A's X–Y′–X″ set (DIGEST A.3.1, [`SeedAAngles`]) of the body relative to the trajectory
//! frame `X_k = v̂`, `Z_k = r̂`, `Y_k = r̂ × v̂`; `arcctg` takes values in `(0, π)`. The lengths `x_d, y_d,
//! z_d, ϑ, w, u` are in metres. The numeric search of the full model ([`super::equilibria_solver`]) and
//! the fixed-point tests in `tests/tests/seed_a_equilibria.rs` check these sets.

use adcs_core::math::angles_seed_a::SeedAAngles;
use core::f64::consts::{FRAC_PI_2, PI};

/// `arcctg` with values in `(0, π)`.
fn arcctg(c: f64) -> f64 {
    1f64.atan2(c)
}

/// Seed A's inertia parameter `ϑ = ω_orb² ΔJ / (c₀ q S_x)` (m) of (A-u5)/(A-u9), for a moment difference
/// `delta_j_kgm2` (`J_n − J_x`, `J_y − J_x` or `J_z − J_x`), orbital rate `w_orb_rad_s`, drag coefficient
/// `c0`, dynamic pressure `q_pa` and characteristic area `s_x_m2`.
///
/// ```
/// use adcs_sim::analysis::equilibria::theta_m;
/// // ω² ΔJ = 1e-8 N·m against c₀ q S_x = 1e-6 N: ϑ = 1 cm.
/// assert!((theta_m(0.01, 1e-3, 2.0, 5e-5, 0.01) - 0.01).abs() < 1e-15);
/// ```
pub fn theta_m(delta_j_kgm2: f64, w_orb_rad_s: f64, c0: f64, q_pa: f64, s_x_m2: f64) -> f64 {
    w_orb_rad_s * w_orb_rad_s * delta_j_kgm2 / (c0 * q_pa * s_x_m2)
}

/// Parameters of Table 3 (case 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table3Params {
    /// Centre of pressure relative to the centre of mass, body axes (m); `y_d, z_d` not both zero.
    pub x_d_m: f64,
    /// See [`Self::x_d_m`].
    pub y_d_m: f64,
    /// See [`Self::x_d_m`].
    pub z_d_m: f64,
    /// `k_s = l_x / l_y = l_x / l_z`.
    pub k_s: f64,
    /// `ϑ` of (A-u5) (m), either sign.
    pub theta_m: f64,
}

impl Table3Params {
    /// `w = k_s(|y_d| + |z_d|)` (A-u5).
    pub fn w_m(&self) -> f64 {
        self.k_s * (self.y_d_m.abs() + self.z_d_m.abs())
    }

    /// `u = (√w + √|x_d|)²` (A-u5).
    ///
    /// ```
    /// use adcs_sim::analysis::equilibria::Table3Params;
    /// // DIGEST Part E item 3's sample: x_d = ∓0.02, y_d = 0.002, z_d = 0.003, k_s = 3 → u = 0.0696.
    /// let p = Table3Params { x_d_m: -0.02, y_d_m: 0.002, z_d_m: 0.003, k_s: 3.0, theta_m: 0.0 };
    /// assert!((p.u_m() - 0.0696).abs() < 5e-5);
    /// ```
    pub fn u_m(&self) -> f64 {
        (self.w_m().sqrt() + self.x_d_m.abs().sqrt()).powi(2)
    }

    /// Column of Table 3 the parameters fall in: 0 for `|ϑ| < u/3`, 1 for `u/3 < |ϑ| < u`, 2 for
    /// `u < |ϑ|` (a boundary value goes to the upper column).
    pub fn column(&self) -> usize {
        let (t, u) = (self.theta_m.abs(), self.u_m());
        if t < u / 3.0 {
            0
        } else if t < u {
            1
        } else {
            2
        }
    }
}

/// One candidate of (A-u7): its index `i` (1–16), the angles, and whether the sign filter accepts it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table3Candidate {
    /// Index `i` of `α_i`.
    pub index: usize,
    /// Angles `(ψ, α_i, φ)` with `ψ ∈ {0, π/2}` (the mirror `ψ + π` is an equilibrium too).
    pub angles: SeedAAngles<f64>,
    /// Real root whose cotangent has the sign its branch assumes.
    pub valid: bool,
}

/// The real roots of (A-u7) (those with a negative discriminant are omitted) with the filter's verdict.
///
/// ```
/// use adcs_sim::analysis::equilibria::{table3_candidates, Table3Params};
/// let p = Table3Params { x_d_m: -0.02, y_d_m: 0.002, z_d_m: 0.003, k_s: 3.0, theta_m: 0.01 };
/// let valid: Vec<usize> = table3_candidates(&p).iter().filter(|c| c.valid).map(|c| c.index).collect();
/// assert_eq!(valid, vec![3, 6, 11, 14]); // Table 3, x_d < 0, |ϑ| < u/3: α3, α6, α11, α14
/// ```
pub fn table3_candidates(p: &Table3Params) -> Vec<Table3Candidate> {
    let (xd, yd, zd) = (p.x_d_m, p.y_d_m, p.z_d_m);
    let w = p.w_m();
    let rho = (yd * yd + zd * zd).sqrt();
    let phi1 = yd.atan2(zd);
    let mut out = Vec::with_capacity(16);
    if rho <= 0.0 || !rho.is_finite() {
        return out;
    }
    for i in 1..=16usize {
        let pi = if i <= 8 { -3.0 } else { 1.0 };
        let qi = if matches!(i, 1..=4 | 9..=12) {
            1.0
        } else {
            -1.0
        };
        let first_formula = matches!((i - 1) % 4, 0 | 1);
        let sign = if i % 2 == 1 { 1.0 } else { -1.0 };
        let (cot, ok) = if first_formula {
            let r = qi * w + pi * p.theta_m - xd;
            let disc = r * r + 4.0 * xd * qi * w;
            if disc < 0.0 {
                continue;
            }
            let c = (-r + sign * disc.sqrt()) / (2.0 * qi * rho);
            (c, c > 0.0)
        } else {
            let r = qi * w + pi * p.theta_m + xd;
            let disc = r * r - 4.0 * xd * qi * w;
            if disc < 0.0 {
                continue;
            }
            let c = (-r + sign * disc.sqrt()) / (-2.0 * qi * rho);
            (c, c < 0.0)
        };
        out.push(Table3Candidate {
            index: i,
            angles: SeedAAngles {
                psi: if i <= 8 { 0.0 } else { FRAC_PI_2 },
                alpha_n: arcctg(cot),
                phi: if qi > 0.0 { phi1 } else { phi1 + PI },
            },
            valid: ok,
        });
    }
    out
}

/// Table 3 as printed (DIGEST A.5.1): the indices `i` of the equilibria for the sign of `x_d`, the sign of
/// `ϑ` and the column (see [`Table3Params::column`]), sorted. The table's own statement, used to check
/// [`table3_candidates`].
///
/// ```
/// use adcs_sim::analysis::equilibria::table3_printed;
/// assert_eq!(table3_printed(false, true, 2), vec![1, 3, 4, 8, 9, 13, 14, 16]);
/// ```
pub fn table3_printed(x_d_negative: bool, theta_positive: bool, column: usize) -> Vec<usize> {
    let pick = |neg: &[usize], pos: &[usize]| {
        if x_d_negative {
            neg.to_vec()
        } else {
            pos.to_vec()
        }
    };
    let mut v = Vec::new();
    v.extend(match (theta_positive, column) {
        (true, 0) | (false, _) => pick(&[3], &[1]),
        (true, _) => pick(&[1, 2, 3], &[1, 3, 4]),
    });
    v.extend(match (theta_positive, column) {
        (true, _) | (false, 0) => pick(&[6], &[8]),
        (false, _) => pick(&[6, 7, 8], &[5, 6, 8]),
    });
    v.extend(match (theta_positive, column) {
        (false, 2) => pick(&[9, 10, 11], &[9, 11, 12]),
        _ => pick(&[11], &[9]),
    });
    v.extend(match (theta_positive, column) {
        (true, 2) => pick(&[14, 15, 16], &[13, 14, 16]),
        _ => pick(&[14], &[16]),
    });
    v.sort_unstable();
    v
}

/// A closed-form equilibrium: the label it carries in its table and its angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedFormEquilibrium {
    /// Table 3: the index `i` of `α_i`; Table 4: the combination number (1–6) of [A-u8].
    pub label: usize,
    /// Angles of the equilibrium.
    pub angles: SeedAAngles<f64>,
}

/// Every equilibrium of case 1: each valid (A-u7) root at `ψ` and at `ψ + π`.
///
/// ```
/// use adcs_sim::analysis::equilibria::{table3, Table3Params};
/// let p = Table3Params { x_d_m: -0.02, y_d_m: 0.002, z_d_m: 0.003, k_s: 3.0, theta_m: 0.14 };
/// assert_eq!(table3(&p).len(), 16); // u < |ϑ|
/// ```
pub fn table3(p: &Table3Params) -> Vec<ClosedFormEquilibrium> {
    let mut out = Vec::new();
    for c in table3_candidates(p).into_iter().filter(|c| c.valid) {
        for dpsi in [0.0, PI] {
            out.push(ClosedFormEquilibrium {
                label: c.index,
                angles: SeedAAngles {
                    psi: c.angles.psi + dpsi,
                    ..c.angles
                },
            });
        }
    }
    out
}

/// Parameters of Table 4 (case 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table4Params {
    /// Centre-of-pressure offset along `x` (m), non-zero (`y_d = z_d = 0`).
    pub x_d_m: f64,
    /// `k_s = l_x / l_y = l_x / l_z`.
    pub k_s: f64,
    /// `ϑ₁` of (A-u9) (m).
    pub theta1_m: f64,
    /// `ϑ₂` of (A-u9) (m).
    pub theta2_m: f64,
}

impl Table4Params {
    /// Row and column of Table 4: `(row for |ϑ₁|, column for |ϑ₂|)`, each 0 below `|x_d|/3`, 1 between
    /// `|x_d|/3` and `|x_d|`, 2 above.
    pub fn cell(&self) -> (usize, usize) {
        let ax = self.x_d_m.abs();
        let k = |t: f64| {
            if t.abs() < ax / 3.0 {
                0
            } else if t.abs() < ax {
                1
            } else {
                2
            }
        };
        (k(self.theta1_m), k(self.theta2_m))
    }
}

/// Table 4 as printed: the number of equilibria in cell `(row, column)`.
pub const TABLE4_COUNTS: [[usize; 3]; 3] = [[8, 12, 16], [12, 16, 20], [16, 20, 24]];

/// `α` of the conditional combinations (3)–(6) of [A-u8], with `(ψ, φ)` and the existence condition.
fn table4_conditional(p: &Table4Params) -> [(usize, bool, f64, f64, f64); 4] {
    let (xd, ks, t1, t2) = (p.x_d_m, p.k_s, p.theta1_m, p.theta2_m);
    let ax = xd.abs();
    [
        (
            3,
            ax / 3.0 < t2.abs(),
            0.0,
            0.0,
            arcctg(xd * ks / (-3.0 * t2 + t2.signum() * ax)),
        ),
        (
            4,
            ax < t2.abs(),
            FRAC_PI_2,
            0.0,
            arcctg(xd * ks / (t2 - t2.signum() * ax)),
        ),
        (
            5,
            ax / 3.0 < t1.abs(),
            0.0,
            FRAC_PI_2,
            arcctg(xd * ks / (-3.0 * t1 + t1.signum() * ax)),
        ),
        (
            6,
            ax < t1.abs(),
            FRAC_PI_2,
            FRAC_PI_2,
            arcctg(xd * ks / (t1 - t1.signum() * ax)),
        ),
    ]
}

/// Every equilibrium of case 2 ([A-u8]): combinations (1) and (2) always (4 each), (3)–(6) where their
/// condition holds (4 each: `ψ, ψ + π` × `φ, φ + π`). The second list holds the formula's attitudes of
/// the conditional combinations whose condition fails (not equilibria; the tests check that).
///
/// ```
/// use adcs_sim::analysis::equilibria::{table4, Table4Params};
/// // DIGEST Part E item 4: 24 equilibria, α3..α6 = 59.036°, 161.565°, 53.130°, 167.471°.
/// let p = Table4Params { x_d_m: -0.03, k_s: 3.0, theta1_m: 0.05, theta2_m: 0.06 };
/// let (eq, rejected) = table4(&p);
/// assert_eq!((eq.len(), rejected.len()), (24, 0));
/// let a3 = eq.iter().find(|e| e.label == 3).unwrap().angles.alpha_n.to_degrees();
/// assert!((a3 - 59.036).abs() < 5e-4);
/// ```
pub fn table4(p: &Table4Params) -> (Vec<ClosedFormEquilibrium>, Vec<ClosedFormEquilibrium>) {
    let mut eq = Vec::with_capacity(24);
    let mut rejected = Vec::new();
    for k in 0..4 {
        let s = k as f64 * FRAC_PI_2;
        // α = 0 depends on ψ + φ only, α = π on ψ − φ only (DIGEST A.5.2, ambiguity of combination 2).
        eq.push(ClosedFormEquilibrium {
            label: 1,
            angles: SeedAAngles {
                psi: 0.0,
                alpha_n: 0.0,
                phi: s,
            },
        });
        eq.push(ClosedFormEquilibrium {
            label: 2,
            angles: SeedAAngles {
                psi: 0.0,
                alpha_n: PI,
                phi: -s,
            },
        });
    }
    for (label, exists, psi, phi, alpha) in table4_conditional(p) {
        let list = if exists { &mut eq } else { &mut rejected };
        for dpsi in [0.0, PI] {
            for dphi in [0.0, PI] {
                list.push(ClosedFormEquilibrium {
                    label,
                    angles: SeedAAngles {
                        psi: psi + dpsi,
                        alpha_n: alpha,
                        phi: phi + dphi,
                    },
                });
            }
        }
    }
    (eq, rejected)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Table 3 reproduced by the filter in every cell for both signs of x_d and ϑ (exact set equality).
    #[test]
    fn table3_filter_reproduces_every_cell() {
        for xd in [-0.02, 0.02] {
            let base = Table3Params {
                x_d_m: xd,
                y_d_m: 0.002,
                z_d_m: 0.003,
                k_s: 3.0,
                theta_m: 0.0,
            };
            let u = base.u_m();
            for (col, mag) in [(0, u / 6.0), (1, 2.0 * u / 3.0), (2, 2.0 * u)] {
                for th in [mag, -mag] {
                    let p = Table3Params {
                        theta_m: th,
                        ..base
                    };
                    assert_eq!(p.column(), col);
                    let mut got: Vec<usize> = table3_candidates(&p)
                        .iter()
                        .filter(|c| c.valid)
                        .map(|c| c.index)
                        .collect();
                    got.sort_unstable();
                    assert_eq!(got, table3_printed(xd < 0.0, th > 0.0, col));
                    assert_eq!(table3(&p).len(), [8, 12, 16][col]);
                }
            }
        }
    }

    // Table 4's counts in all nine cells (x_d = −0.03, k_s = 3, DIGEST A.5.2's sample).
    #[test]
    fn table4_counts_every_cell() {
        let t = [0.005, 0.02, 0.06];
        for (i, t1) in t.iter().enumerate() {
            for (j, t2) in t.iter().enumerate() {
                let p = Table4Params {
                    x_d_m: -0.03,
                    k_s: 3.0,
                    theta1_m: *t1,
                    theta2_m: *t2,
                };
                assert_eq!(p.cell(), (i, j));
                let (eq, rej) = table4(&p);
                assert_eq!(eq.len(), TABLE4_COUNTS[i][j]);
                assert_eq!(eq.len() + rej.len(), 24);
            }
        }
    }

    // Part E item 4's four angles, printed to 3 decimals: tolerance 5e-4°.
    #[test]
    fn table4_regression_angles() {
        let p = Table4Params {
            x_d_m: -0.03,
            k_s: 3.0,
            theta1_m: 0.05,
            theta2_m: 0.06,
        };
        let (eq, _) = table4(&p);
        for (c, want) in [(3, 59.036), (4, 161.565), (5, 53.130), (6, 167.471)] {
            let a = eq.iter().find(|e| e.label == c).map(|e| e.angles.alpha_n);
            assert!((a.unwrap().to_degrees() - want).abs() < 5e-4, "α{c}");
        }
    }

    #[test]
    fn no_lateral_offset_gives_no_table3_candidates() {
        let p = Table3Params {
            x_d_m: -0.02,
            y_d_m: 0.0,
            z_d_m: 0.0,
            k_s: 3.0,
            theta_m: 0.01,
        };
        assert!(table3_candidates(&p).is_empty());
    }
}
