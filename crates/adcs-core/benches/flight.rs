//! Host-side speed of the flight code (issue 3: "criterion benches on the host"), f32 and f64: the whole
//! 10 Hz cycle of `app::example_params` and the steps it is made of. These are the numbers the simulator's
//! throughput depends on (it runs `app::step` every 0.1 s of simulated time); the flight target is
//! measured separately by the firmware probe (`scripts/embedded-report.sh`, instructions per call).
//!
//! Run: `cargo bench -p adcs-core --bench flight` (criterion prints the median time per call).

// A benchmark fails loudly on a broken setup, like a test.
#![allow(clippy::unwrap_used)]

use adcs_core::Real;
use adcs_core::app::{self, FswConfig, FswInput, FswState};
use adcs_core::control::quaternion_feedback::{
    self as qf, PdGains, TrackingConfig, TrackingInput, TrackingState,
};
use adcs_core::estimation::mekf::{self, MekfInput};
use adcs_core::estimation::observation::VectorObservation;
use adcs_core::estimation::triad::{self, TriadConfig};
use adcs_core::math::quat::from_wxyz;
use adcs_core::models::orbit_source::Tle;
use adcs_core::models::sgp4_near_earth::Sgp4;
use adcs_core::models::time::Epoch;
use adcs_core::models::{frames, igrf, sun};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::hint::black_box;

fn lit3<T: Real>(x: f64, y: f64, z: f64) -> Vector3<T> {
    Vector3::new(T::lit(x), T::lit(y), T::lit(z))
}

/// Attitude, epoch and position of every bench: a 500 km orbit in 2023.
fn scene<T: Real>() -> (UnitQuaternion<T>, Epoch, Vector3<T>) {
    let q = from_wxyz(T::lit(0.9), T::lit(0.1), T::lit(-0.3), T::lit(0.2)).unwrap();
    let epoch = Epoch::from_seconds_since_j2000_utc(7.5e8).unwrap();
    (q, epoch, lit3(6.878e6, 0.0, 0.0))
}

/// Magnetometer and Sun sensor readings consistent with the onboard models (so the MEKF accepts them).
fn observations<T: Real>() -> (Vector3<T>, Vector3<T>, Vector3<T>, Vector3<T>) {
    let (q, epoch, r_i) = scene::<T>();
    let (coeffs, _) = igrf::IgrfCoeffs::<T>::at(epoch);
    let rot_ie = frames::rot_i_e::<T>(epoch);
    let (b_e, _) = igrf::field_ecef_with(&coeffs, &(rot_ie.transpose() * r_i), 10);
    let b_i = rot_ie * b_e;
    let s_i = sun::sun_j2000::<T>(epoch).u;
    (q.inverse() * b_i, b_i, q.inverse() * s_i, s_i)
}

/// The whole cycle from an MEKF initialised by 20 cycles; every timed call restarts from that state.
fn app_cycle<T: Real>(c: &mut Criterion, name: &str) {
    let cfg = FswConfig::new(app::example_params::<T>().unwrap()).unwrap();
    let (_, epoch, r_i) = scene::<T>();
    let (mag_b, _, sun_b, _) = observations::<T>();
    let input = FswInput {
        mag_b_t: Some(mag_b),
        gyro_b_rad_s: Some(lit3(1e-4, -2e-4, 5e-5)),
        sun_b: Some(sun_b),
        r_i_m: Some(r_i),
        v_i_m_s: Some(lit3(0.0, 7.6e3, 0.0)),
        ..FswInput::empty(epoch)
    };
    let mut st = FswState::default();
    for _ in 0..20 {
        app::step(&cfg, &mut st, &input);
    }
    assert!(st.mekf.initialized);
    // Ten cycles per iteration: one IGRF/Sun evaluation (1 Hz) amortised over nine extrapolated ones.
    c.bench_function(&format!("app_step_x10/{name}"), |b| {
        b.iter(|| {
            let mut s = st;
            let mut inp = input;
            for k in 0..10 {
                inp.epoch = epoch.add_ns(k * 100_000_000);
                black_box(app::step(&cfg, &mut s, black_box(&inp)));
            }
        })
    });
}

fn quaternion_feedback<T: Real>(c: &mut Criterion, name: &str) {
    let j = lit3::<T>(0.005, 0.025, 0.025);
    let g = PdGains::design(
        &j,
        &Vector3::repeat(T::lit(0.1)),
        &Vector3::repeat(T::lit(0.9)),
    )
    .unwrap();
    let cfg = TrackingConfig::new(
        Matrix3::from_diagonal(&j),
        g,
        Vector3::repeat(T::lit(2e-4)),
        T::lit(0.1),
    )
    .unwrap();
    let (q, _, _) = scene::<T>();
    let input = TrackingInput::regulate(q, lit3(0.01, -0.02, 0.005), UnitQuaternion::identity());
    c.bench_function(&format!("quaternion_feedback/{name}"), |b| {
        let mut s = TrackingState::default();
        b.iter(|| qf::step(&cfg, &mut s, black_box(&input)))
    });
}

fn estimators<T: Real>(c: &mut Criterion, name: &str) {
    let (mag_b, mag_i, sun_b, sun_i) = observations::<T>();
    let obs = |b, r, s: f64| {
        Some(VectorObservation {
            body_b: b,
            reference_i: r,
            sigma_rad: T::lit(s),
        })
    };
    let (o1, o2) = (obs(mag_b, mag_i, 0.01), obs(sun_b, sun_i, 0.02));
    let tcfg = TriadConfig::new(T::lit(0.1), T::lit(1e-12)).unwrap();
    c.bench_function(&format!("triad/{name}"), |b| {
        b.iter(|| triad::step(&tcfg, black_box(&o1), black_box(&o2)))
    });
    let mcfg = app::example_params::<T>().unwrap().mekf;
    let (q, _, _) = scene::<T>();
    let mut st = mekf::MekfState::default();
    mekf::initialize(&mcfg, &mut st, &q);
    let input = MekfInput {
        gyro_b: Some(lit3(1e-4, -2e-4, 5e-5)),
        vectors: [o1, o2, None, None],
        fallback_q_ib: None,
    };
    c.bench_function(&format!("mekf_step_two_vectors/{name}"), |b| {
        b.iter(|| {
            let mut s = st;
            mekf::step(&mcfg, &mut s, black_box(&input))
        })
    });
}

fn models<T: Real>(c: &mut Criterion, name: &str) {
    let (_, epoch, r_i) = scene::<T>();
    let (coeffs, _) = igrf::IgrfCoeffs::<T>::at(epoch);
    let r_e = frames::rot_i_e::<T>(epoch).transpose() * r_i;
    c.bench_function(&format!("igrf_field_deg10/{name}"), |b| {
        b.iter(|| igrf::field_ecef_with(&coeffs, black_box(&r_e), 10))
    });
    c.bench_function(&format!("sun_j2000/{name}"), |b| {
        b.iter(|| sun::sun_j2000::<T>(black_box(epoch)))
    });
}

fn sgp4(c: &mut Criterion) {
    let tle = Tle::parse(
        b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999",
        b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607",
    )
    .unwrap();
    let s = Sgp4::new(&tle).unwrap();
    c.bench_function("sgp4_propagate/f64", |b| {
        b.iter(|| s.propagate_minutes(black_box(123.4)))
    });
}

fn benches(c: &mut Criterion) {
    app_cycle::<f32>(c, "f32");
    app_cycle::<f64>(c, "f64");
    quaternion_feedback::<f32>(c, "f32");
    quaternion_feedback::<f64>(c, "f64");
    estimators::<f32>(c, "f32");
    estimators::<f64>(c, "f64");
    models::<f32>(c, "f32");
    models::<f64>(c, "f64");
    sgp4(c);
}

criterion_group!(flight, benches);
criterion_main!(flight);
