//! Cost of one truth-Sun evaluation (`environment::sun::sun_position_gcrf_m`: two full VSOP87A Earth
//! evaluations and the aberration), which the closed loop calls once per simulated second; the on-board
//! Meeus model (`adcs_core::models::sun::sun_j2000`, f64) for scale.
//!
//! Run: `cargo bench -p adcs-sim --bench truth_sun`.

use adcs_sim::environment::sun::sun_position_gcrf_m;
use adcs_sim::time::Epoch;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let e = Epoch::from_utc(2024, 3, 20, 12, 0, 0.0);
    c.bench_function("truth_sun_vsop87_apparent", |b| {
        b.iter(|| sun_position_gcrf_m(black_box(&e)))
    });
    let ce = adcs_core::models::time::Epoch::from_utc(2024, 3, 20, 12, 0, 0, 0).unwrap();
    c.bench_function("onboard_sun_meeus_f64", |b| {
        b.iter(|| adcs_core::models::sun::sun_j2000::<f64>(black_box(ce)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
