//! Throughput of the dynamics framework (issue 6, performance): simulated seconds per wall-clock second
//! of a 3U CubeSat, 0.1 s RK4, point-mass orbit integrated with the attitude.
//!
//! * `bare_rk4_gg`: a hand-written nalgebra RK4 loop of the same problem (the reference for the
//!   framework's own overhead);
//! * `framework_gg`: [`rk4_step`] with the stock [`GravityGradient`] environment (GG every stage);
//! * `framework_gg_aero_field/*`: plus the box aerodynamic torque (exponential density) and the magnetic
//!   torque of a constant dipole in a degree-13 spherical-harmonic field — a cost-equivalent stand-in for
//!   IGRF-14 degree 13 (Schmidt semi-normalised Legendre recursion, synthetic coefficients), rotated from
//!   Earth-fixed axes — evaluated at every stage, once per step (linear sampler at 0.1 s), or every 10 s
//!   (linear sampler).
//!
//! Run: `cargo bench -p adcs-sim --bench dynamics`. Criterion's "thrpt" is in simulated seconds per second
//! (elements = simulated seconds).

use adcs_sim::dynamics::{
    EARTH_MU_M3_S2, EARTH_RATE_RAD_S, FnEnvironment, GravityGradient, Inputs, Loads, Spacecraft,
    State, environment::point_mass_accel_i, rk4_step,
};
use adcs_sim::torques::aero_box::BoxAero;
use adcs_sim::torques::gravity_gradient;
use adcs_sim::torques::sampling::LinearSampler;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use std::hint::black_box;

const SIM_S: f64 = 1000.0;
const DT: f64 = 0.1;

fn inertia() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(0.0067, 0.0333, 0.0335))
}

fn initial() -> State<0> {
    let r: f64 = 6_378_137.0 + 500e3;
    let v = (EARTH_MU_M3_S2 / r).sqrt();
    State::<0>::at_rest(
        Vector3::new(r, 0.0, 0.0),
        Vector3::new(0.0, v * 0.5f64.cos(), v * 0.5f64.sin()),
    )
    .with_attitude(UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1))
    .with_rate(Vector3::new(0.05, -0.03, 0.02))
}

/// Degree-13 field stand-in: Schmidt semi-normalised associated Legendre functions by the standard
/// recursions and the internal-source gradient; coefficients synthetic (dipole −29 400 nT, higher degrees
/// decaying), so the cost per call equals a real degree-13 evaluation.
struct Sh13 {
    g: [[f64; 14]; 14],
    h: [[f64; 14]; 14],
}

impl Sh13 {
    fn new() -> Self {
        let mut g = [[0.0; 14]; 14];
        let mut h = [[0.0; 14]; 14];
        for n in 1..14 {
            for m in 0..=n {
                let s = 29_400e-9 / (n * n) as f64;
                g[n][m] = s * ((n * 7 + m * 3) as f64).sin();
                h[n][m] = if m == 0 {
                    0.0
                } else {
                    s * ((n * 5 + m * 11) as f64).cos()
                };
            }
        }
        g[1][0] = -29_400e-9;
        Self { g, h }
    }

    /// Field (T) in Earth-fixed Cartesian axes at Earth-fixed position `r_e` (m).
    fn field_e(&self, r_e: &Vector3<f64>) -> Vector3<f64> {
        let a = 6_371_200.0;
        let r = r_e.norm();
        let rho = (r_e.x * r_e.x + r_e.y * r_e.y).sqrt();
        let (ct, st) = (r_e.z / r, rho / r);
        let (cl, sl) = if rho > 0.0 {
            (r_e.x / rho, r_e.y / rho)
        } else {
            (1.0, 0.0)
        };
        let mut p = [[0.0; 14]; 14];
        let mut dp = [[0.0; 14]; 14];
        p[0][0] = 1.0;
        for n in 1..14 {
            for m in 0..=n {
                if n == m {
                    // P_n^n = √((2n−1)/2n) sin θ P_{n−1}^{n−1} (P_1^1 = sin θ).
                    let k = if n == 1 {
                        1.0
                    } else {
                        ((2 * n - 1) as f64 / (2 * n) as f64).sqrt()
                    };
                    p[n][m] = k * st * p[n - 1][m - 1];
                    dp[n][m] = k * (ct * p[n - 1][m - 1] + st * dp[n - 1][m - 1]);
                } else {
                    let nm2 = (n * n - m * m) as f64;
                    let k1 = (2 * n - 1) as f64 / nm2.sqrt();
                    let k2 = if n >= 2 {
                        (((n - 1) * (n - 1) - m * m) as f64 / nm2).sqrt()
                    } else {
                        0.0
                    };
                    let pm2 = if n >= 2 && m <= n - 2 {
                        p[n - 2][m]
                    } else {
                        0.0
                    };
                    let dpm2 = if n >= 2 && m <= n - 2 {
                        dp[n - 2][m]
                    } else {
                        0.0
                    };
                    p[n][m] = k1 * ct * p[n - 1][m] - k2 * pm2;
                    dp[n][m] = k1 * (ct * dp[n - 1][m] - st * p[n - 1][m]) - k2 * dpm2;
                }
            }
        }
        let (mut br, mut bt, mut bp) = (0.0, 0.0, 0.0);
        let mut ar = (a / r).powi(2);
        let mut cm = [0.0; 14];
        let mut sm = [0.0; 14];
        cm[0] = 1.0;
        for m in 1..14 {
            cm[m] = cm[m - 1] * cl - sm[m - 1] * sl;
            sm[m] = sm[m - 1] * cl + cm[m - 1] * sl;
        }
        for n in 1..14 {
            ar *= a / r;
            for m in 0..=n {
                let gh = self.g[n][m] * cm[m] + self.h[n][m] * sm[m];
                br += ar * (n + 1) as f64 * gh * p[n][m];
                bt -= ar * gh * dp[n][m];
                if st > 1e-12 {
                    bp += ar * m as f64 * (self.g[n][m] * sm[m] - self.h[n][m] * cm[m]) * p[n][m]
                        / st;
                }
            }
        }
        // Spherical (r, θ, λ) → Cartesian.
        Vector3::new(
            (br * st + bt * ct) * cl - bp * sl,
            (br * st + bt * ct) * sl + bp * cl,
            br * ct - bt * st,
        )
    }

    fn field_i(&self, t: f64, r_i: &Vector3<f64>) -> Vector3<f64> {
        let q_ei = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -EARTH_RATE_RAD_S * t);
        q_ei.inverse_transform_vector(&self.field_e(&(q_ei * r_i)))
    }
}

fn density(r: f64) -> f64 {
    // Exponential atmosphere: 6.97e-13 kg/m³ at 500 km, scale height 63.8 km.
    6.97e-13 * (-(r - 6_878_137.0) / 63_800.0).exp()
}

fn bare_loop(n: usize) -> State<0> {
    #[derive(Clone, Copy)]
    struct X {
        q: Quaternion<f64>,
        w: Vector3<f64>,
        r: Vector3<f64>,
        v: Vector3<f64>,
    }
    let j = inertia();
    let jinv = j.try_inverse().unwrap();
    let s = initial();
    let f = |x: &X| {
        let n2 = x.q.norm_squared();
        let u = -x.q.imag();
        let t = u.cross(&x.r) * 2.0;
        let rb = (x.r * n2 + t * x.q.w + u.cross(&t)) / n2;
        let r2 = rb.norm_squared();
        let rn = r2.sqrt();
        let m = rb.cross(&(j * rb)) * (3.0 * EARTH_MU_M3_S2 / (r2 * r2 * rn));
        let wd = jinv * (m - x.w.cross(&(j * x.w)));
        let qd = x.q * Quaternion::from_imag(x.w) * 0.5;
        let a = x.r * (-EARTH_MU_M3_S2 / (r2 * rn));
        X {
            q: qd,
            w: wd,
            r: x.v,
            v: a,
        }
    };
    let add = |x: &X, d: &X, h: f64| X {
        q: x.q + d.q * h,
        w: x.w + d.w * h,
        r: x.r + d.r * h,
        v: x.v + d.v * h,
    };
    let mut x = X {
        q: s.q_ib,
        w: s.omega_ib_b,
        r: s.r_i_m,
        v: s.v_i_m_s,
    };
    for _ in 0..n {
        let k1 = f(&x);
        let k2 = f(&add(&x, &k1, DT / 2.0));
        let k3 = f(&add(&x, &k2, DT / 2.0));
        let k4 = f(&add(&x, &k3, DT));
        let mut y = X {
            q: x.q + (k1.q + (k2.q + k3.q) * 2.0 + k4.q) * (DT / 6.0),
            w: x.w + (k1.w + (k2.w + k3.w) * 2.0 + k4.w) * (DT / 6.0),
            r: x.r + (k1.r + (k2.r + k3.r) * 2.0 + k4.r) * (DT / 6.0),
            v: x.v + (k1.v + (k2.v + k3.v) * 2.0 + k4.v) * (DT / 6.0),
        };
        y.q /= y.q.norm();
        x = y;
    }
    let mut out = s;
    out.q_ib = x.q;
    out.omega_ib_b = x.w;
    out
}

fn framework_gg(n: usize) -> State<0> {
    let sc = Spacecraft::<0>::rigid(inertia(), true).unwrap();
    let mut env = GravityGradient {
        mu_m3_s2: EARTH_MU_M3_S2,
        inertia_b_kgm2: inertia(),
    };
    let mut x = initial();
    let u = Inputs::default();
    for k in 0..n {
        rk4_step(&sc, &mut env, &mut x, &u, k as f64 * DT, DT);
    }
    x
}

/// Field policy: `None` = every stage, `Some(Δ)` = linear sampler of spacing Δ.
fn framework_full(n: usize, field_dt: Option<f64>, sh: &Sh13) -> State<0> {
    let j = inertia();
    let sc = Spacecraft::<0>::rigid(j, true).unwrap();
    let aero = BoxAero::new(0.3, 0.1, 0.1, 2.2, Vector3::new(-0.01, 0.001, 0.0)).unwrap();
    let mut sampler = field_dt.map(LinearSampler::new);
    let u = Inputs {
        dipole_b_am2: Vector3::new(0.05, -0.02, 0.03),
        ..Inputs::default()
    };
    let mut env = FnEnvironment(|t: f64, x: &State<0>, u: &Inputs<0>| {
        let r_b = x.to_body(&x.r_i_m);
        let b_i = match sampler.as_mut() {
            None => sh.field_i(t, &x.r_i_m),
            // The grid sample at time ts uses the position extrapolated linearly from the asking stage
            // (error ½|a|Δ² ≈ 0.4 km over 10 s; see tests/tests/sim_dyn_env_sampling.rs for the cost).
            Some(s) => s.get(t, |ts| sh.field_i(ts, &(x.r_i_m + x.v_i_m_s * (ts - t)))),
        };
        // Atmosphere co-rotating with the Earth: v_rel = v − ω_E × r.
        let v_rel = x.v_i_m_s - Vector3::new(0.0, 0.0, EARTH_RATE_RAD_S).cross(&x.r_i_m);
        let rho = density(x.r_i_m.norm());
        Loads {
            torque_b_nm: gravity_gradient::torque_b(EARTH_MU_M3_S2, &r_b, &j)
                + aero.torque_b(rho, &x.to_body(&v_rel))
                + u.dipole_b_am2.cross(&x.to_body(&b_i)),
            accel_i_m_s2: point_mass_accel_i(EARTH_MU_M3_S2, &x.r_i_m),
        }
    });
    let mut x = initial();
    for k in 0..n {
        rk4_step(&sc, &mut env, &mut x, &u, k as f64 * DT, DT);
    }
    x
}

fn bench(c: &mut Criterion) {
    let n = (SIM_S / DT) as usize;
    let mut g = c.benchmark_group("3U_0.1s_rk4");
    g.throughput(Throughput::Elements(SIM_S as u64));
    g.sample_size(20);
    g.bench_function("bare_rk4_gg", |b| {
        b.iter(|| black_box(bare_loop(black_box(n))))
    });
    g.bench_function("framework_gg", |b| {
        b.iter(|| black_box(framework_gg(black_box(n))))
    });
    let sh = Sh13::new();
    g.bench_function("framework_gg_aero_field/field_every_stage", |b| {
        b.iter(|| black_box(framework_full(black_box(n), None, &sh)))
    });
    g.bench_function("framework_gg_aero_field/field_every_step", |b| {
        b.iter(|| black_box(framework_full(black_box(n), Some(DT), &sh)))
    });
    g.bench_function("framework_gg_aero_field/field_every_10s", |b| {
        b.iter(|| black_box(framework_full(black_box(n), Some(10.0), &sh)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
