//! Sensor models: statistics against their specification over long seeded runs, and determinism (the same
//! seed gives bit-identical output, another seed does not).
//!
//! Statistical tolerances: an estimate of a standard deviation from `n` independent samples has relative
//! standard error `1/√(2n)`; every tolerance below is at least five of those.

use adcs_sim::sensors::coarse_sun::CoarseSunSensors;
use adcs_sim::sensors::fine_sun::{FineSunConfig, FineSunSensor};
use adcs_sim::sensors::gnss::Gnss;
use adcs_sim::sensors::gyro::{Gyro, GyroConfig};
use adcs_sim::sensors::magnetometer::{Magnetometer, MagnetometerConfig};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Non-overlapping Allan deviation of rate samples `y` (interval `dt`) at `τ = m·dt`.
fn allan(y: &[f64], m: usize) -> f64 {
    let means: Vec<f64> = y
        .chunks_exact(m)
        .map(|c| c.iter().sum::<f64>() / m as f64)
        .collect();
    let n = means.len() - 1;
    let s: f64 = means.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum();
    (0.5 * s / n as f64).sqrt()
}

fn std(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

#[test]
fn gyro_allan_deviation_matches_arw_and_rrw() {
    // N = 5e-5 rad/√s (0.17°/√h), K = 2e-7 rad/s/√s; dt = 0.1 s; 2e6 samples (55 h).
    let (n, k, dt) = (5e-5, 2e-7, 0.1);
    let mut g = Gyro::new(GyroConfig::random_walks(dt, n, k), 42, 1).unwrap();
    let samples: Vec<f64> = (0..2_000_000)
        .map(|_| g.measure(&Vector3::zeros()).x)
        .collect();
    // τ = 1 s: ARW N/√τ dominates (RRW adds K²τ/3 = 1.3e-14 to 2.5e-9 in variance). 2e5 clusters:
    // standard error 0.2 %; tolerance 10 % (issue 6).
    let a1 = allan(&samples, 10);
    let expect1 = (n * n / 1.0 + k * k * 1.0 / 3.0).sqrt();
    println!("Allan dev at 1 s: {a1:.4e} (theory {expect1:.4e})");
    assert!((a1 / expect1 - 1.0).abs() < 0.10);
    // τ = 2000 s: N²/τ = 1.25e-12, K²τ/3 = 2.7e-11 → RRW dominates. 100 clusters: standard error 7 %;
    // tolerance 35 % (five standard errors).
    let a2 = allan(&samples, 20_000);
    let expect2 = (n * n / 2000.0 + k * k * 2000.0 / 3.0).sqrt();
    println!("Allan dev at 2000 s: {a2:.4e} (theory {expect2:.4e})");
    assert!((a2 / expect2 - 1.0).abs() < 0.35);
}

#[test]
fn gyro_bias_instability_has_its_stationary_std() {
    let mut c = GyroConfig::random_walks(1.0, 0.0, 0.0);
    c.bias_instability_rad_s = 1e-5;
    c.bias_correlation_s = 50.0;
    let mut g = Gyro::new(c, 7, 1).unwrap();
    let b: Vec<f64> = (0..1_000_000)
        .map(|_| g.measure(&Vector3::zeros()).x)
        .collect();
    // Correlated samples: ~1e6/(2·50) = 1e4 effective samples, standard error ≈ 0.7 %; tolerance 5 %.
    let s = std(&b);
    println!("GM bias std {s:.4e} (σ_β 1e-5)");
    assert!((s / 1e-5 - 1.0).abs() < 0.05);
}

#[test]
fn magnetometer_noise_and_bias() {
    let mut cfg = MagnetometerConfig::white(1e-7);
    cfg.bias_t = Vector3::new(2e-7, -1e-7, 0.0);
    let mut m = Magnetometer::new(cfg, 42, 0).unwrap();
    let b = Vector3::new(2e-5, -1e-5, 4e-5);
    let y: Vec<Vector3<f64>> = (0..100_000)
        .map(|_| m.measure(&b, &Vector3::zeros()))
        .collect();
    for axis in 0..3 {
        let c: Vec<f64> = y.iter().map(|v| v[axis]).collect();
        let s = std(&c);
        let mean = c.iter().sum::<f64>() / c.len() as f64;
        // 1e5 samples: std standard error 0.22 %; tolerance 5 % (issue 6). Mean: σ/√n = 3e-10; tolerance 2e-9.
        assert!((s / 1e-7 - 1.0).abs() < 0.05, "axis {axis}: {s:e}");
        assert!((mean - b[axis] - cfg.bias_t[axis]).abs() < 2e-9);
    }
}

#[test]
fn magnetometer_sees_active_rods_only() {
    let mut cfg = MagnetometerConfig::white(0.0);
    cfg.rod_interference_t_per_am2 = Matrix3::identity() * 5e-7;
    let mut m = Magnetometer::new(cfg, 1, 0).unwrap();
    let b = Vector3::new(2e-5, 0.0, 0.0);
    assert_eq!(m.measure(&b, &Vector3::zeros()), b);
    let on = m.measure(&b, &Vector3::new(0.0, 0.2, 0.0));
    assert!((on - (b + Vector3::new(0.0, 1e-7, 0.0))).norm() < 1e-20);
}

#[test]
fn sun_sensor_and_gnss_noise() {
    let mut css = CoarseSunSensors::cube(1.0, 80f64.to_radians(), 0.01, 42, 2).unwrap();
    let s = Vector3::new(0.6, 0.0, 0.8);
    let mut out = Vec::new();
    let mut x0 = Vec::new();
    for _ in 0..50_000 {
        css.measure(&s, 1.0, None, &mut out);
        x0.push(out[0]);
    }
    // Signal 0.6 ≫ σ = 0.01, so the clamp at zero never acts. 5e4 samples: 0.3 % standard error; 5 %.
    assert!((std(&x0) / 0.01 - 1.0).abs() < 0.05);

    let cfg = FineSunConfig {
        q_bs: UnitQuaternion::identity(),
        fov_half_angle_rad: 1.0,
        noise_std_rad: 1e-3,
        min_illumination: 0.5,
    };
    let mut f = FineSunSensor::new(cfg, 42, 3).unwrap();
    let sun = Vector3::new(0.2, -0.1, 1.0).normalize();
    let a: Vec<f64> = (0..50_000)
        .map(|_| f.measure(&sun, 1.0).unwrap().alpha_rad)
        .collect();
    assert!((std(&a) / 1e-3 - 1.0).abs() < 0.05);
    // Mean α is atan2(s_x, s_z) = atan(0.2); σ/√n = 4.5e-6, tolerance 3e-5.
    assert!((a.iter().sum::<f64>() / a.len() as f64 - 0.2f64.atan()).abs() < 3e-5);

    let mut g = Gnss::new(10.0, 0.1, 42, 4).unwrap();
    let r = Vector3::new(7e6, 0.0, 0.0);
    let p: Vec<f64> = (0..50_000)
        .map(|_| g.measure(&r, &Vector3::zeros()).0.y)
        .collect();
    assert!((std(&p) / 10.0 - 1.0).abs() < 0.05);
}

#[test]
fn same_seed_is_bit_identical_and_streams_are_independent() {
    let run = |seed: u64| {
        let mut c = GyroConfig::random_walks(0.1, 5e-5, 2e-7);
        c.bias_instability_rad_s = 1e-5;
        c.bias_correlation_s = 100.0;
        let mut g = Gyro::new(c, seed, 1).unwrap();
        let mut m = Magnetometer::new(MagnetometerConfig::white(1e-7), seed, 0).unwrap();
        let mut css = CoarseSunSensors::cube(1.0, 1.2, 0.01, seed, 2).unwrap();
        let mut out = Vec::new();
        let mut bits = Vec::new();
        for k in 0..1000 {
            let w = Vector3::new(0.01, -0.02, 0.005) * (k as f64).sin();
            bits.extend(g.measure(&w).iter().map(|x| x.to_bits()));
            bits.extend(
                m.measure(&Vector3::new(2e-5, 1e-5, -3e-5), &Vector3::zeros())
                    .iter()
                    .map(|x| x.to_bits()),
            );
            css.measure(&Vector3::new(0.6, 0.0, 0.8), 1.0, None, &mut out);
            bits.extend(out.iter().map(|x| x.to_bits()));
        }
        bits
    };
    assert_eq!(run(11), run(11));
    assert_ne!(run(11), run(12));
    // Removing the gyro does not change the magnetometer's sequence (own stream).
    let mut m1 = Magnetometer::new(MagnetometerConfig::white(1e-7), 11, 0).unwrap();
    let mut m2 = Magnetometer::new(MagnetometerConfig::white(1e-7), 11, 0).unwrap();
    let mut g = Gyro::new(GyroConfig::random_walks(0.1, 5e-5, 0.0), 11, 1).unwrap();
    for _ in 0..100 {
        let _ = g.measure(&Vector3::zeros());
        assert_eq!(
            m1.measure(&Vector3::x(), &Vector3::zeros()),
            m2.measure(&Vector3::x(), &Vector3::zeros())
        );
    }
}
