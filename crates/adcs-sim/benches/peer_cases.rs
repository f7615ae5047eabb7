//! The peers' benchmark cases (issue 21, `/work/shared/data/peer-benchmarks.md`) against the plainest
//! hand-written loop, measured in one interleaved series: each round runs every case once, in turn, and
//! the figure is the median over the rounds of simulated seconds per CPU second of the running thread.
//!
//! * `bare_rk4_gg`: the `gg_free` problem as a user would write it with nalgebra, without anything of
//!   the framework: state (q, ω, r, v), the stage attitude normalised with `UnitQuaternion`, the full
//!   inertia products, RK4, the quaternion renormalised after each step, the state copied out at 1 Hz;
//! * `framework_gg`: [`rk4_step`] with the stock [`GravityGradient`] environment, same problem;
//! * `truth_gg`: the closed loop's truth integration of `gg-free` alone (its truth loads through
//!   [`dynamics::integrate`], one tick at a time), to separate the integration from the loop's other work;
//! * `gg-free api`, `gg-free api+log`: `scenarios/bench/gg-free.toml` through [`run`] without a log and
//!   with its 1 Hz MCAP log (the CLI's `adcs-sim run FILE --no-log` / `--out` do exactly this);
//! * `bdot-truth`: `scenarios/bench/bdot-truth.toml` (truth-field B-dot at 10 Hz, IGRF degree 13 truth);
//! * `detumble-3u`: `scenarios/bench/detumble-3u.toml`, the whole f32 flight cycle.
//!
//! Run: `cargo bench -p adcs-sim --bench peer_cases [-- ROUNDS [DURATION_S [CASE]]]` (default 5 rounds
//! of 20 000 simulated s each; `CASE` runs only the case of that name, e.g. under callgrind).
//! The figures and how they compare with the peers': `docs/sim-speed.md`.

use adcs_sim::dynamics::{self, GravityGradient, Inputs, Spacecraft, State, rk4_step};
use adcs_sim::initial::Initial;
use adcs_sim::run::{RunOptions, run};
use adcs_sim::scenario::{Scenario, Source};
use adcs_sim::summary::thread_cpu_s;
use adcs_sim::truth::TruthEnvironment;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use std::hint::black_box;
use std::path::Path;

const DT: f64 = 0.1;
const MU: f64 = 3.986_004_36e14;
const A_M: f64 = 6_378_136.6 + 400e3;

fn inertia() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(0.0335, 0.0335, 0.0067))
}

fn r0_v0() -> (Vector3<f64>, Vector3<f64>) {
    let i = 51.6f64.to_radians();
    let v = (MU / A_M).sqrt();
    (
        Vector3::new(A_M, 0.0, 0.0),
        Vector3::new(0.0, v * i.cos(), v * i.sin()),
    )
}

fn w0() -> Vector3<f64> {
    Vector3::new(0.5, -0.3, 0.2).map(f64::to_radians)
}

/// The plainest loop: nalgebra types, no shared numerics; records (q, ω) at 1 Hz like the runs do.
fn bare_loop(n: usize, record: &mut Vec<[f64; 7]>) -> Vector3<f64> {
    #[derive(Clone, Copy)]
    struct X {
        q: Quaternion<f64>,
        w: Vector3<f64>,
        r: Vector3<f64>,
        v: Vector3<f64>,
    }
    let j = inertia();
    let jinv = j.try_inverse().unwrap();
    let f = |x: &X| {
        let q = UnitQuaternion::from_quaternion(x.q);
        let rb = q.inverse_transform_vector(&x.r);
        let rn = rb.norm();
        let m = rb.cross(&(j * rb)) * (3.0 * MU / rn.powi(5));
        let rin = x.r.norm();
        X {
            q: x.q * Quaternion::from_imag(x.w) * 0.5,
            w: jinv * (m - x.w.cross(&(j * x.w))),
            r: x.v,
            v: x.r * (-MU / rin.powi(3)),
        }
    };
    let add = |x: &X, d: &X, h: f64| X {
        q: x.q + d.q * h,
        w: x.w + d.w * h,
        r: x.r + d.r * h,
        v: x.v + d.v * h,
    };
    let (r, v) = r0_v0();
    let mut x = X {
        q: Quaternion::identity(),
        w: w0(),
        r,
        v,
    };
    for k in 0..n {
        if k % 10 == 0 {
            record.push([x.q.w, x.q.i, x.q.j, x.q.k, x.w.x, x.w.y, x.w.z]);
        }
        let k1 = f(&x);
        let k2 = f(&add(&x, &k1, DT / 2.0));
        let k3 = f(&add(&x, &k2, DT / 2.0));
        let k4 = f(&add(&x, &k3, DT));
        x = X {
            q: (x.q + (k1.q + (k2.q + k3.q) * 2.0 + k4.q) * (DT / 6.0)).normalize(),
            w: x.w + (k1.w + (k2.w + k3.w) * 2.0 + k4.w) * (DT / 6.0),
            r: x.r + (k1.r + (k2.r + k3.r) * 2.0 + k4.r) * (DT / 6.0),
            v: x.v + (k1.v + (k2.v + k3.v) * 2.0 + k4.v) * (DT / 6.0),
        };
    }
    x.w
}

fn framework_gg(n: usize, record: &mut Vec<[f64; 7]>) -> Vector3<f64> {
    let sc = Spacecraft::<0>::rigid(inertia(), true).unwrap();
    let mut env = GravityGradient {
        mu_m3_s2: MU,
        inertia_b_kgm2: inertia(),
    };
    let (r, v) = r0_v0();
    let mut x = State::<0>::at_rest(r, v).with_rate(w0());
    let u = Inputs::default();
    for k in 0..n {
        if k % 10 == 0 {
            let (q, w) = (x.q_ib, x.omega_ib_b);
            record.push([q.w, q.i, q.j, q.k, w.x, w.y, w.z]);
        }
        rk4_step(&sc, &mut env, &mut x, &u, k as f64 * DT, DT);
    }
    x.omega_ib_b
}

/// The run's truth integration alone: [`dynamics::integrate`] with the truth loads of `gg-free`
/// ([`TruthEnvironment::loads`]), one 0.1 s tick at a time, without the rest of the closed loop.
fn truth_gg(sc: &Scenario, n: usize, record: &mut Vec<[f64; 7]>) -> Vector3<f64> {
    let init = Initial::from_scenario(sc).expect("initial");
    let mut truth =
        TruthEnvironment::new(sc, &init.epoch0, init.core_epoch0, &init.inertia).expect("truth");
    let mut x = init.state;
    // The field and the density are constant (none) in `gg-free`: one sample sets them for the run.
    truth.sample(0.0, &init.epoch0, init.core_epoch0, &x.r_i_m, false);
    let u = Inputs::default();
    for k in 0..n {
        if k % 10 == 0 {
            let (q, w) = (x.q_ib, x.omega_ib_b);
            record.push([q.w, q.i, q.j, q.k, w.x, w.y, w.z]);
        }
        let mut env = truth.loads();
        dynamics::integrate(&init.body, &mut env, &mut x, &u, k as f64 * DT, DT, DT)
            .expect("finite");
    }
    x.omega_ib_b
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn scenario(name: &str) -> Scenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/bench/{name}.toml"));
    Scenario::load(&Source::from_path(&path).expect("scenario")).expect("scenario")
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let rounds: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(5);
    let sim_s: f64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(20_000.0);
    // A third argument runs only the case of that name (for instruction counts).
    let only = args.get(2).cloned().unwrap_or_default();
    let n = (sim_s / DT).round() as usize;
    let out = std::env::temp_dir().join(format!("adcs-peer-bench-{}.mcap", std::process::id()));
    let (gg, bdot, full) = (
        scenario("gg-free"),
        scenario("bdot-truth"),
        scenario("detumble-3u"),
    );
    let names = [
        "bare_rk4_gg",
        "framework_gg",
        "truth_gg",
        "gg-free api",
        "gg-free api+log",
        "bdot-truth",
        "detumble-3u",
    ];
    let mut speeds: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for round in 0..rounds {
        for (i, name) in names.iter().enumerate() {
            if !only.is_empty() && *name != only {
                continue;
            }
            let c0 = thread_cpu_s().expect("thread CPU clock");
            let simulated = match i {
                0..=2 => {
                    let mut rec = Vec::with_capacity(n / 10 + 1);
                    let w = match i {
                        0 => bare_loop(black_box(n), &mut rec),
                        1 => framework_gg(black_box(n), &mut rec),
                        _ => truth_gg(&gg, black_box(n), &mut rec),
                    };
                    black_box((w, rec));
                    sim_s
                }
                _ => {
                    let sc = [&gg, &gg, &bdot, &full][i - 3];
                    let r = run(
                        sc,
                        &RunOptions {
                            out: (i == 4).then(|| out.clone()),
                            duration_s: Some(sim_s),
                            ..RunOptions::default()
                        },
                    )
                    .expect("run");
                    r.summary.simulated_s
                }
            };
            let cpu = thread_cpu_s().expect("thread CPU clock") - c0;
            speeds[i].push(simulated / cpu);
            println!(
                "round {round} {name:16} {:10.0} sim-s/CPU-s",
                simulated / cpu
            );
        }
    }
    let bare = median(speeds[0].clone());
    println!("median of {rounds} interleaved rounds, {sim_s} simulated s each:");
    for (name, s) in names.iter().zip(speeds) {
        if s.is_empty() {
            continue;
        }
        let m = median(s);
        println!(
            "{name:16} {m:10.0} sim-s/CPU-s  cost {:5.2}x bare",
            bare / m
        );
    }
    std::fs::remove_file(out).ok();
}
