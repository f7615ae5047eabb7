//! Seed B's simplified gyrostat (DIGEST B.4, claims 20, 21, 30): eqs. (3) against the reduced subsystem (4)
//! with the corrected `H = λ(h + ω₁)` and the printed `H = λh + ω₁`; the periodic solution of (4) of period
//! `π/ω₀` with the `O(1/H)` amplitudes of the fast-gyrostat approximation (B-u9)/(B-u10); and the zero
//! eigenvalue of law (9) with the gyrostat (free rotation about the Sun line), absent for law (10).

use adcs_core::actuation::MagSample;
use adcs_core::actuation::dipole::DipoleConfig;
use adcs_core::control::sun_pointing_seed_b::{
    SeedBLaw, SunPointingConfig, SunPointingInput, SunPointingParams, law_m,
};
use adcs_sim::analysis::gyrostat_reduced::*;
use nalgebra::{Matrix3, Matrix6, SVector, UnitQuaternion, Vector3, Vector6};

#[test]
fn eq3_and_eq4_agree_with_corrected_h_only() {
    let p = ReducedParams::seed_b();
    // ω₁ ≠ 0 so that the two forms of H differ (DIGEST B.4 uses ω₁ = 0.004 s⁻¹).
    let w1 = 0.004;
    let x3 = SVector::<f64, 6>::from([w1, 2e-4, -1.5e-4, 0.3, 0.5, 0.1]);
    let x4 = reduced_from_full(&x3);
    let (t0, t1) = (0.0, 3000.0);
    let e3 = integrate_eq3(&p, &x3, t0, t1).unwrap();
    let good = integrate_eq4(p.lambda, p.omega0_rad_s, big_h(&p, w1), &x4, t0, t1).unwrap();
    let bad = integrate_eq4(p.lambda, p.omega0_rad_s, big_h_printed(&p, w1), &x4, t0, t1).unwrap();
    let r3 = reduced_from_full(&e3);
    let d_good = (r3 - good).abs().max();
    let d_bad = (r3 - bad).abs().max();
    eprintln!("(3) vs (4): corrected H {d_good:e}, printed H {d_bad:e}");
    // Tolerance: both integrations at rtol 1e-13 over ~5 nutation periods; 1e-10 is the bound.
    assert!(d_good < 1e-10, "{d_good}");
    // The printed H changes the nutation frequency by 0.003 s⁻¹: the states separate at O(1) of the
    // rates and by ~1e-2 rad in the angles.
    assert!(d_bad > 1e-4, "{d_bad}");
}

#[test]
fn periodic_solution_of_eq4_has_period_pi_over_omega0_and_o_1_over_h_amplitudes() {
    let p = ReducedParams::seed_b();
    let w0 = p.omega0_rad_s;
    let mut rel_err = Vec::new();
    for factor in [1.0, 4.0] {
        let hh = big_h(&p, 0.0) * factor;
        let sol = periodic_eq4(p.lambda, w0, hh, 0.7).unwrap();
        assert!((sol.period_s - core::f64::consts::PI / w0).abs() < 1e-9);
        // Tolerance: the Newton stopping rule.
        assert!(sol.residual < 1e-13);
        // It is not periodic over half that period (the forcing has period π/ω₀ exactly).
        let half = integrate_eq4(p.lambda, w0, hh, &sol.x0, 0.0, 0.5 * sol.period_s).unwrap();
        assert!((half - sol.x0).norm() > 1e-3 * sol.x0[1].abs().max(1e-9));
        let [o2, o3, b_amp, d_amp] = amplitudes_eq4(p.lambda, w0, hh, &sol, 400).unwrap();
        // (B-u9)/(B-u10) at β ≈ 0: Ω₃ = −(K/2) sin 2(δ−u), β = −(K/4ω₀) cos 2(δ−u) + const, with
        // K = 3ω₀²(1−λ)/H; Ω₂ and δ − δ₀ are of higher order in 1/H.
        let k = 3.0 * w0 * w0 * (1.0 - p.lambda) / hh;
        let e3 = (o3 / (0.5 * k) - 1.0).abs();
        let eb = (b_amp / (k / (4.0 * w0)) - 1.0).abs();
        eprintln!(
            "H = {factor} x seed B: |O2| {o2:e} |O3| {o3:e} (K/2 {:e}) beta amp {b_amp:e} (K/4w0 {:e}) delta amp {d_amp:e}; rel err {e3:.3} {eb:.3}",
            0.5 * k,
            k / (4.0 * w0)
        );
        assert!(
            o2 < 0.5 * o3 && d_amp < b_amp,
            "higher-order terms must be smaller"
        );
        rel_err.push(e3.max(eb));
    }
    // At H/ω₀ = 8.8 the first-order formulas hold to corrections of relative order (ω₀/H)² (a few %);
    // at 4H they must be at least 8 times better (the correction falls as 1/H², 16 times). A wrong
    // amplitude or a wrong period breaks both.
    assert!(rel_err[0] < 0.1, "{rel_err:?}");
    assert!(rel_err[1] < rel_err[0] / 8.0, "{rel_err:?}");
}

/// The linearisation of the gyrostat (DIGEST B.3) with law (9) or (10) under the ideal torque (7), about the
/// target attitude `e₂ = s`, `e₁` in the orbit plane (normal `e₃`), at rest; state `(θ, ω)`.
fn linearised(law: SeedBLaw) -> Matrix6<f64> {
    let (lam, mu, i1) = (0.25, 0.1, 2600.0);
    let j = Matrix3::from_diagonal(&Vector3::new(i1, i1 / lam + mu * i1, i1 / lam));
    let hvec = Vector3::new(100.0, 0.0, 0.0);
    let cfg = SunPointingConfig::new(SunPointingParams {
        lambda: lam,
        mu,
        xi_per_s: 1e-3,
        i1_kgm2: i1,
        law,
        alloc: DipoleConfig::new(Vector3::repeat(1e9), 1e-9).unwrap(),
    })
    .unwrap();
    let (s_i, n_i) = (Vector3::y(), Vector3::z());
    let f = |x: &Vector6<f64>| {
        let th = Vector3::new(x[0], x[1], x[2]);
        let w = Vector3::new(x[3], x[4], x[5]);
        let q = UnitQuaternion::from_scaled_axis(th);
        let s_b = q.inverse() * s_i;
        let n_b = q.inverse() * n_i;
        let c = n_b.cross(&s_b).normalize();
        let sp = if c.x > 0.0 { -c } else { c };
        let (m, _) = law_m(
            &cfg,
            &SunPointingInput {
                sun_b: s_b,
                sun_valid: true,
                sun_perp_b: sp,
                sun_perp_valid: true,
                omega_ib_b: w,
                rate_valid: true,
                mag: MagSample {
                    b_field_b_t: Vector3::z() * 3e-5,
                    valid: true,
                },
            },
        )
        .unwrap();
        let wd = j.try_inverse().unwrap() * (m * i1 - w.cross(&(j * w + hvec)));
        Vector6::new(w.x, w.y, w.z, wd.x, wd.y, wd.z)
    };
    let mut a = Matrix6::zeros();
    for c in 0..6 {
        let eps = if c < 3 { 1e-6 } else { 1e-9 };
        let mut d = Vector6::zeros();
        d[c] = eps;
        a.set_column(c, &((f(&d) - f(&-d)) / (2.0 * eps)));
    }
    a
}

#[test]
fn law9_has_a_zero_eigenvalue_about_the_sun_line_law10_does_not() {
    let a9 = linearised(SeedBLaw::Law9);
    let a10 = linearised(SeedBLaw::Law10);
    let ev = |a: &Matrix6<f64>| a.complex_eigenvalues();
    let min9 = ev(&a9)
        .iter()
        .map(|c| c.norm())
        .fold(f64::INFINITY, f64::min);
    let min10 = ev(&a10)
        .iter()
        .map(|c| c.norm())
        .fold(f64::INFINITY, f64::min);
    let max_re9 = ev(&a9)
        .iter()
        .map(|c| c.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let max_re10 = ev(&a10)
        .iter()
        .map(|c| c.re)
        .fold(f64::NEG_INFINITY, f64::max);
    eprintln!(
        "law 9: min |eig| {min9:e}, max Re {max_re9:e}; law 10: min |eig| {min10:e}, max Re {max_re10:e}"
    );
    // Tolerance: central differences of a linear-in-θ₂-free map: the θ₂ column is zero to rounding.
    assert!(min9 < 1e-12, "{min9}");
    // The zero mode is the rotation about the Sun line e₂ = s: the θ₂ column of A vanishes.
    assert!(a9.column(1).norm() < 1e-15);
    // Law (10) removes it (DIGEST E item 30: slowest pair −3.1e-5 ± 1.4e-4 i).
    assert!(min10 > 1e-5, "{min10}");
    assert!((max_re10 + 3.1e-5).abs() < 0.1e-5, "{max_re10}");
}
