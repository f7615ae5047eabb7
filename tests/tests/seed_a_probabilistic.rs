//! Seed A probabilistic design (DIGEST A.7, Part E claim 17) against closed forms: for a small-amplitude
//! aerodynamic pendulum released on the flow with a transverse rate `ω₀`, the axis swings straight out and
//! back (isotropic linear oscillator), so the maximum deviation is `ω₀/Ω`, `Ω² = c₀ q S_x Δx / J_n` (the
//! projected-area ratio is 1 at small angle). The distribution of `ω₀ = |(ω_y, ω_z)|` is known in closed
//! form for uniform and for Rayleigh components, and the Monte Carlo empirical distribution's DKW band
//! must contain it, while a 15 % wrong `Ω` must fall outside.

use adcs_sim::analysis::probabilistic::{
    DesignParameter, DeviationConfig, Nomogram, RateComponent, Stabilisation, deviation_samples,
    dkw_epsilon, ecdf_band,
};
use adcs_sim::torques::aero_box::{BoxAero, C0_SEED_A};
use nalgebra::Vector3;
use std::f64::consts::PI;

const DX_M: f64 = 0.02;
const RHO: f64 = 1e-8;
const ALT_M: f64 = 300e3;
const J_N: f64 = 0.025;

fn q_pa() -> f64 {
    let v2 = adcs_sim::dynamics::EARTH_MU_M3_S2 / (adcs_sim::orbit::R_EARTH_M + ALT_M);
    0.5 * RHO * v2
}

fn omega(dx_m: f64) -> f64 {
    (C0_SEED_A * 0.01 * q_pa() * dx_m / J_N).sqrt()
}

fn config(rates: [RateComponent; 3]) -> DeviationConfig {
    DeviationConfig {
        stabilisation: Stabilisation::Aerodynamic,
        inertia_kgm2: [0.005, J_N, J_N],
        aero: BoxAero::square(0.01, 3.0, C0_SEED_A, Vector3::new(-DX_M, 0.0, 0.0)).unwrap(),
        density_kg_m3: RHO,
        altitude_m: ALT_M,
        rates,
        // Two and a half periods at Δx = 2 cm, more than half a period down to Δx = 2 mm.
        window_s: 220.0,
        dt_s: 0.5,
    }
}

/// `P(√(X² + Y²) ≤ r)` for X, Y uniform on [−w, w].
fn cdf_uniform_square(r: f64, w: f64) -> f64 {
    if r <= 0.0 {
        0.0
    } else if r <= w {
        PI * r * r / (4.0 * w * w)
    } else if r < w * 2f64.sqrt() {
        let quarter = w * (r * r - w * w).sqrt() + 0.5 * r * r * (PI / 2.0 - 2.0 * (w / r).acos());
        quarter / (w * w)
    } else {
        1.0
    }
}

/// `P(√(X² + Y²) ≤ r)` for |X|, |Y| Rayleigh(σ): X² + Y² is σ² χ²₄.
fn cdf_rayleigh_pair(r: f64, sigma: f64) -> f64 {
    let x = r * r / (2.0 * sigma * sigma);
    1.0 - (-x).exp() * (1.0 + x)
}

/// `sup |F_n − F| − ε` over 60 points up to `d_max`: ≤ 0 when the closed form lies inside the DKW band.
/// With `ADCS_SEED_A_WRITE=1`, write `docs/<name>` for `scripts/plot_seed_a_design.py`.
fn write_csv(name: &str, text: &str) {
    if std::env::var("ADCS_SEED_A_WRITE").as_deref() == Ok("1") {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../docs")
            .join(name);
        std::fs::write(path, text).unwrap();
    }
}

fn max_band_excess(samples: &[f64], cdf: &dyn Fn(f64) -> f64, d_max: f64, conf: f64) -> f64 {
    let x: Vec<f64> = (1..=60).map(|k| d_max * k as f64 / 60.0).collect();
    let band = ecdf_band(samples, &x, conf).unwrap();
    let eps = dkw_epsilon(samples.len(), conf);
    x.iter()
        .zip(&band)
        .map(|(xi, (f_n, _, _))| (f_n - cdf(*xi)).abs() - eps)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn uniform_rates_match_the_pendulum_closed_form() {
    // Largest deviation 0.5° (w √2 / Ω): the k_s nonlinearity of S̃ changes the stiffness by < 3 % there.
    let om = omega(DX_M);
    let w = 0.5_f64.to_radians() * om / 2f64.sqrt();
    let u = RateComponent::Uniform { max_rad_s: w };
    let s = deviation_samples(&config([RateComponent::Zero, u, u]), 400, 11).unwrap();
    assert!(s.iter().all(|v| v.is_finite()));
    let d_max = 0.55_f64.to_radians();
    // 99 % DKW band of 400 samples: ε = 0.081.
    assert!((dkw_epsilon(400, 0.99) - 0.0814).abs() < 1e-3);
    let ok = max_band_excess(&s, &|d| cdf_uniform_square(d * om, w), d_max, 0.99);
    let wrong = max_band_excess(&s, &|d| cdf_uniform_square(d * om * 1.15, w), d_max, 0.99);
    println!("uniform: band excess {ok:.4} (closed form), {wrong:.4} (Ω 15 % high)");
    let x: Vec<f64> = (0..=55).map(|k| d_max * k as f64 / 55.0).collect();
    let band = ecdf_band(&s, &x, 0.99).unwrap();
    let mut csv = String::from("x_deg,ecdf,lower_99,upper_99,closed_form\n");
    for (xi, (f, lo, hi)) in x.iter().zip(&band) {
        let cf = cdf_uniform_square(xi * om, w);
        csv += &format!("{:.6},{f:.6},{lo:.6},{hi:.6},{cf:.6}\n", xi.to_degrees());
    }
    write_csv("seed_a_deviation_cdf.csv", &csv);
    assert!(ok <= 0.0, "closed form outside the band by {ok}");
    assert!(wrong > 0.0, "a 15 % error in Ω stays inside the band");
}

#[test]
fn rayleigh_rates_match_the_pendulum_closed_form() {
    let om = omega(DX_M);
    let sigma = 0.15_f64.to_radians() * om;
    let r = RateComponent::Rayleigh { sigma_rad_s: sigma };
    let s = deviation_samples(&config([RateComponent::Zero, r, r]), 400, 12).unwrap();
    let d_max = 0.8_f64.to_radians();
    let ok = max_band_excess(&s, &|d| cdf_rayleigh_pair(d * om, sigma), d_max, 0.99);
    let wrong = max_band_excess(
        &s,
        &|d| cdf_rayleigh_pair(d * om * 1.15, sigma),
        d_max,
        0.99,
    );
    println!("rayleigh: band excess {ok:.4} (closed form), {wrong:.4} (Ω 15 % high)");
    assert!(ok <= 0.0, "closed form outside the band by {ok}");
    assert!(wrong > 0.0);
}

#[test]
fn required_margin_matches_the_closed_form() {
    // With probability 0.9 the deviation must stay within 0.4°, for uniform components of half-width
    // w: the 0.9-quantile of ω₀ is r₉₀ (closed form, by bisection), so Ω ≥ r₉₀ / 0.4° and
    // Δx ≥ Ω² J_n / (c₀ q S_x). The nomogram (200 runs per margin, common rates) interpolates between
    // margins 4 mm apart; tolerance 12 % (the grid spacing near the answer is about 25 % of it, and the
    // empirical 0.9 probability of 200 runs has σ = 0.021).
    let w = 0.3_f64.to_radians() * omega(DX_M) / 2f64.sqrt();
    let u = RateComponent::Uniform { max_rad_s: w };
    let base = config([RateComponent::Zero, u, u]);
    let values: Vec<f64> = (1..=7).map(|k| 0.004 * k as f64).collect();
    let nomo = Nomogram::compute(&base, DesignParameter::StaticMarginM, &values, 200, 5).unwrap();
    let adm = 0.4_f64.to_radians();
    let (mut lo, mut hi) = (0.0, w * 2f64.sqrt());
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if cdf_uniform_square(mid, w) < 0.9 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let om_req = hi / adm;
    let dx_req = om_req * om_req * J_N / (C0_SEED_A * q_pa() * 0.01);
    let got = nomo.required(0.9, adm).unwrap();
    println!("required margin {got:.5} m, closed form {dx_req:.5} m");
    assert!(
        (got / dx_req - 1.0).abs() < 0.12,
        "required {got} m, closed form {dx_req} m"
    );
    let pr = nomo.probability(adm);
    let (q50, q90, q99) = (nomo.curve(0.5), nomo.curve(0.9), nomo.curve(0.99));
    let mut csv = String::from("margin_m,q50_deg,q90_deg,q99_deg,p_within_0_4_deg\n");
    for ((v, (a, b)), (c, p)) in values
        .iter()
        .zip(q50.iter().zip(&q90))
        .zip(q99.iter().zip(&pr))
    {
        csv += &format!(
            "{v:.4},{:.6},{:.6},{:.6},{p:.4}\n",
            a.to_degrees(),
            b.to_degrees(),
            c.to_degrees()
        );
    }
    write_csv("seed_a_nomogram.csv", &csv);
    // Curves decrease with the margin.
    let c = nomo.curve(0.9);
    assert!(c.windows(2).all(|p| p[1] < p[0]), "{c:?}");
}
