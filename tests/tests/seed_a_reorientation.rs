//! Seed A reorientation reproductions (DIGEST A.11, Part E items 6–8) on a self-contained rigid-body model.
//!
//! Truth model (f64, written here independently of the flight code): seed A eq. (2) with the absolute rate,
//! `J ω̇ + ω × Jω = M_c + M_gr + M_a (+ M_vozm)`; kinematics eq. (5) of the attitude relative to the orbital
//! frame, `2 q̇_ob = q_ob ∘ ω_rel`, `ω_rel = ω − A(q_ob)(0, ω₀, 0)`, on a circular orbit (orbital frame X along
//! the velocity, Z radial up, Y along the orbit normal, DIGEST A.3); gravity gradient (A-u2) and aerodynamics
//! (A-u3) in their component forms with `b` from `dcm::seed_a_b` and `S̃` of eq. (1). Fixed-step RK4.
//!
//! Scenario (seed A gives none; DIGEST A.11 "Not given"):
//! * satellite: the 3U of seed A Fig. 2, homogeneous 3 kg, 0.1 × 0.1 × 0.3 m: J = diag(0.005, 0.025, 0.025)
//!   kg·m² (DIGEST A.6 table), S_x = 0.01 m², l_x/l_y = l_x/l_z = 3; centre of pressure at
//!   r_d = (−0.01, 0.002, 0.003) m from the centre of mass;
//! * orbit: 400 km circular, μ = 3.986004418e14 m³/s², R_E = 6378.137 km, ω₀ = 1.1315e-3 rad/s;
//!   ρ = 3e-12 kg/m³ (mid solar activity), c₀ = 2.2, V = √(μ/r): c₀ q S_x = 1.94e-6 N;
//! * manoeuvre: (10a) → (10b) (printed quaternions, normalised; 119.2°), at rest relative to the orbital
//!   frame at both ends, T = 300 s;
//! * actuator: three reaction wheels of 0.2 mN·m each (2e-4 N·m per axis, the class of the smallest
//!   commercial CubeSat wheels), ideal torque held over each 0.1 s flight-software step.

use adcs_core::Real;
use adcs_core::control::quaternion_feedback::{PdGains, TrackingConfig};
use adcs_core::guidance::inverse_dynamics::{
    GgAeroModel, GgAeroParams, InverseDynamicsConfig, torque,
};
use adcs_core::guidance::quintic::{BoundaryState, Quintic};
use adcs_core::guidance::replan::{
    self, Phase, ReplanConfig, ReplanInput, ReplanParams, ReplanState, ReplanVariant,
    StartAcceleration,
};
use adcs_core::math::{dcm, propagate::exp_rotation, quat};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, UnitSphere};

// ---------------------------------------------------------------- scenario constants

const MU: f64 = 3.986004418e14;
const R_E: f64 = 6_378_137.0;
const H: f64 = 400e3;
const RHO: f64 = 3e-12;
const C0: f64 = 2.2;
const S_X: f64 = 0.01;
const K_S: f64 = 3.0;
const T_MAN: f64 = 300.0;
const DT: f64 = 0.1;
const MAX_TORQUE: f64 = 2e-4;

fn r_orbit() -> f64 {
    R_E + H
}
fn orbit_rate() -> f64 {
    (MU / r_orbit().powi(3)).sqrt()
}
fn drag_force() -> f64 {
    let v2 = MU / r_orbit();
    C0 * 0.5 * RHO * v2 * S_X
}
fn j_nominal() -> Vector3<f64> {
    Vector3::new(0.005, 0.025, 0.025)
}
fn cop() -> Vector3<f64> {
    Vector3::new(-0.01, 0.002, 0.003)
}
fn q10a() -> UnitQuaternion<f64> {
    quat::from_wxyz(0.557, 0.663, 0.470, -0.171).unwrap()
}
fn q10b() -> UnitQuaternion<f64> {
    quat::from_wxyz(0.008, 0.003, 0.927, -0.375).unwrap()
}

// ---------------------------------------------------------------- truth model

#[derive(Clone, Copy)]
struct Truth {
    j: Vector3<f64>,
    /// Signed orbit rate of the truth orbital frame about its Y axis.
    w0: f64,
    /// Unmodelled torque: fraction of |M_gr + M_a| along a body-fixed unit vector.
    vozm: (f64, Vector3<f64>),
}

impl Truth {
    fn nominal() -> Self {
        Self {
            j: j_nominal(),
            w0: orbit_rate(),
            vozm: (0.0, Vector3::x()),
        }
    }

    /// (A-u2) + (A-u3) in component form, seed A's b = trajectory → body.
    fn modelled(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        let b = dcm::seed_a_b(q);
        let k = 3.0 * MU / r_orbit().powi(3);
        let j = self.j;
        let gg = Vector3::new(
            k * (j.z - j.y) * b.m23 * b.m33,
            k * (j.x - j.z) * b.m33 * b.m13,
            k * (j.y - j.x) * b.m13 * b.m23,
        );
        let s_tilde = b.m11.abs() + K_S * b.m21.abs() + K_S * b.m31.abs();
        let c = -drag_force() * s_tilde;
        let rd = cop();
        let aero = Vector3::new(
            c * (rd.y * b.m31 - rd.z * b.m21),
            c * (rd.z * b.m11 - rd.x * b.m31),
            c * (rd.x * b.m21 - rd.y * b.m11),
        );
        gg + aero
    }

    fn external(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        let m = self.modelled(q);
        m + self.vozm.1 * (self.vozm.0 * m.norm())
    }

    fn w_orb_b(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        q.inverse_transform_vector(&Vector3::new(0.0, self.w0, 0.0))
    }

    /// Derivatives of (q_ob, ω_ib_b) under control torque m_c.
    fn deriv(
        &self,
        q: &Quaternion<f64>,
        w: &Vector3<f64>,
        m_c: &Vector3<f64>,
    ) -> (Quaternion<f64>, Vector3<f64>) {
        let qu = UnitQuaternion::new_normalize(*q);
        let w_rel = w - self.w_orb_b(&qu);
        let qd = q * Quaternion::from_imag(w_rel) * 0.5;
        let jw = self.j.component_mul(w);
        let wd = (m_c + self.external(&qu) - w.cross(&jw)).component_div(&self.j);
        (qd, wd)
    }

    /// One RK4 step with the control torque given at each stage time by `m_at(t)`.
    fn rk4(
        &self,
        q: &mut UnitQuaternion<f64>,
        w: &mut Vector3<f64>,
        t: f64,
        h: f64,
        m_at: &dyn Fn(f64) -> Vector3<f64>,
    ) {
        let q0 = q.into_inner();
        let w0 = *w;
        let (k1q, k1w) = self.deriv(&q0, &w0, &m_at(t));
        let (k2q, k2w) = self.deriv(
            &(q0 + k1q * (h / 2.0)),
            &(w0 + k1w * (h / 2.0)),
            &m_at(t + h / 2.0),
        );
        let (k3q, k3w) = self.deriv(
            &(q0 + k2q * (h / 2.0)),
            &(w0 + k2w * (h / 2.0)),
            &m_at(t + h / 2.0),
        );
        let (k4q, k4w) = self.deriv(&(q0 + k3q * h), &(w0 + k3w * h), &m_at(t + h));
        *q = UnitQuaternion::new_normalize(q0 + (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0));
        *w = w0 + (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (h / 6.0);
    }

    /// Absolute rate of a body at rest relative to the orbital frame.
    fn at_rest_rate(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        self.w_orb_b(q)
    }
}

fn onboard_model<T: Real>(j: &Vector3<f64>) -> GgAeroModel<T> {
    GgAeroModel::new(GgAeroParams {
        inertia_kgm2: j.cast::<T>(),
        orbit_rate_rad_s: T::lit(orbit_rate()),
        drag_force_n: T::lit(drag_force()),
        lx_over_ly: T::lit(K_S),
        lx_over_lz: T::lit(K_S),
        cop_offset_b_m: cop().cast::<T>(),
    })
    .unwrap()
}

// ---------------------------------------------------------------- test 1: perfect knowledge

/// Executes torque (9) open loop, evaluated continuously (at every RK4 stage), on a truth whose orbital
/// frame turns at `truth_w0`; returns the largest program-tracking error Φ (deg) over [0, T].
fn open_loop_continuous(truth_w0: f64) -> f64 {
    let truth = Truth {
        w0: truth_w0,
        ..Truth::nominal()
    };
    let cfg = InverseDynamicsConfig::new(j_nominal(), orbit_rate()).unwrap();
    let model = onboard_model::<f64>(&j_nominal());
    let prog = Quintic::plan(
        &BoundaryState::at_rest(q10a()),
        &BoundaryState::at_rest(q10b()),
        0.0,
        T_MAN,
    )
    .unwrap();
    let m_at = |t: f64| torque(&cfg, &model, &prog.evaluate(t).unwrap(), t).torque_b_nm;
    let mut q = q10a();
    let mut w = truth.at_rest_rate(&q);
    let mut worst = 0.0_f64;
    let n = (T_MAN / DT).round() as usize;
    for k in 0..n {
        let t = k as f64 * DT;
        truth.rk4(&mut q, &mut w, t, DT, &m_at);
        let p = prog.evaluate(t + DT).unwrap();
        worst = worst.max(quat::phi(&p.q_ob, &q).to_degrees());
    }
    worst
}

#[test]
fn perfect_knowledge_open_loop_tracks_program() {
    // DIGEST Part E item 6: torque (9) on the exact model reproduces the program; the digest's own check
    // reached 2e-6°. What is left is f64 rounding (the measured error, printed, is about a hundred ulps of
    // a unit quaternion): RK4 at 0.1 s with the torque evaluated at every stage is exact to far below it.
    // Tolerance 1e-11°, five times the measured figure, for rounding that differs with the order of the
    // operations; a modelling error (a term of (9) wrong by 1e-9 of its size) exceeds it.
    let err = open_loop_continuous(orbit_rate());
    println!("perfect knowledge, continuous torque (9): max tracking error {err:.3e} deg");
    assert!(err < 1e-11, "tracking error {err} deg");
}

#[test]
fn wrong_orbit_rate_sign_misses() {
    // DIGEST A.11: flipping the sign of ω_orb misses badly (55° in the digest's own, unstated, setup).
    // Here the truth frame turns the other way; the miss must exceed 10° (measured value printed).
    let err = open_loop_continuous(-orbit_rate());
    println!("orbit-rate sign flipped: max tracking error {err:.2} deg");
    assert!(err > 10.0, "miss {err} deg");
}

/// Runs the flight guidance step (in `T`) at 10 Hz with the torque held over each step, perfect knowledge;
/// returns the final Φ (deg) at t = T.
fn perfect_knowledge_through_step<T: Real>(variant: ReplanVariant, n_skv: u32) -> f64 {
    let truth = Truth::nominal();
    let cfg = guidance_config::<T>(
        &j_nominal(),
        variant,
        StartAcceleration::PreviousProgram,
        n_skv,
        0.0,
    );
    let model = onboard_model::<T>(&j_nominal());
    let mut st = ReplanState::default();
    let mut q = q10a();
    let mut w = truth.at_rest_rate(&q);
    let n = (T_MAN / DT).round() as usize;
    for k in 0..n {
        let inp = ReplanInput::new(q.cast::<T>(), w.cast::<T>());
        let out = replan::step(&cfg, &mut st, &inp, &model);
        let m = out.torque_b_nm.map(|x| x.to_f64());
        truth.rk4(&mut q, &mut w, k as f64 * DT, DT, &|_| m);
    }
    quat::phi(&q10b(), &q).to_degrees()
}

#[test]
fn perfect_knowledge_through_flight_step() {
    // The same manoeuvre through `replan::step` (zero-order hold at 10 Hz, torque at the step midpoint).
    // f64 open loop: the hold's O(dt²) error per step, deterministic (the measured figure is printed);
    // tolerance 3.5e-5°, a 30 % margin for rounding only. f32 (flight type), variants 2 and 1 with
    // n_skv = 40: each re-plan restarts from the state rounded to f32, so the final error is of the f32
    // quaternion resolution (one ulp, 6e-8, is 6.8e-6° of rotation; measured below one ulp, printed);
    // tolerance 3e-5°, about four ulps, since which ulp the rounding lands on changes with any change of
    // the arithmetic.
    let e64 = perfect_knowledge_through_step::<f64>(ReplanVariant::LocalTime, 1);
    let e32 = perfect_knowledge_through_step::<f32>(ReplanVariant::LocalTime, 40);
    let e32_v1 = perfect_knowledge_through_step::<f32>(ReplanVariant::AbsoluteTime, 40);
    println!(
        "flight step, perfect knowledge: f64 open loop {e64:.2e} deg, f32 variant 2 n=40 {e32:.2e} deg, f32 variant 1 n=40 {e32_v1:.2e} deg"
    );
    assert!(e64 < 3.5e-5, "f64 {e64}");
    assert!(e32 < 3e-5, "f32 variant 2 {e32}");
    assert!(e32_v1 < 3e-5, "f32 variant 1 {e32_v1}");
}

// ---------------------------------------------------------------- guidance configuration

fn guidance_config<T: Real>(
    j_onboard: &Vector3<f64>,
    variant: ReplanVariant,
    acc: StartAcceleration,
    n_skv: u32,
    handover_s: f64,
) -> ReplanConfig<T> {
    let j = j_onboard.cast::<T>();
    // Hold: ω_n = 0.2 rad/s, ζ = 0.9 (settling ≈ 4/(ζω_n) ≈ 22 s), k_p = 2Jω_n².
    let gains = PdGains::design(
        &j,
        &Vector3::repeat(T::lit(0.2)),
        &Vector3::repeat(T::lit(0.9)),
    )
    .unwrap();
    let lim = Vector3::repeat(T::lit(MAX_TORQUE));
    ReplanConfig::new(ReplanParams {
        variant,
        start_acceleration: acc,
        n_skv,
        duration_s: T::lit(T_MAN),
        dt_s: T::lit(DT),
        target: BoundaryState::at_rest(q10b().cast::<T>()),
        handover_remaining_s: T::lit(handover_s),
        dynamics: InverseDynamicsConfig::new(j, T::lit(orbit_rate())).unwrap(),
        hold: TrackingConfig::new(Matrix3::from_diagonal(&j), gains, lim, T::lit(DT)).unwrap(),
        max_torque_b_nm: lim,
    })
    .unwrap()
}

// ---------------------------------------------------------------- test 2: error model and Monte Carlo

/// Seed A's error model, sampled per run (distributions documented in docs/seed-a-reorientation.md):
/// * inertia knowledge: onboard J_i = J_i,true (1 + δ_i), δ_i ~ U(−5%, +5%) independently per axis;
/// * unmodelled torque: 5% of |M_gr + M_a| (truth, current attitude) along a body-fixed direction drawn
///   uniformly on the sphere;
/// * attitude knowledge: q̂ = q ⊗ exp(δθ), δθ of uniform direction and magnitude U(0, 5°);
/// * rate knowledge: ω̂ = ω + δω, δω of uniform direction and magnitude U(0, 0.01°/s);
///   both estimate errors are redrawn independently at every estimator refresh (1 Hz) and held between.
struct Draws {
    j_onboard: Vector3<f64>,
    vozm_dir: Vector3<f64>,
    /// Estimate errors for each 1 s refresh: (rotation vector, rate error).
    est: Vec<(Vector3<f64>, Vector3<f64>)>,
}

const EST_REFRESH_STEPS: usize = 10;

fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let [x, y, z]: [f64; 3] = UnitSphere.sample(rng);
    Vector3::new(x, y, z)
}

fn draw(run: u64) -> Draws {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_a000 + run);
    let jn = j_nominal();
    let j_onboard = Vector3::new(
        jn.x * (1.0 + rng.random_range(-0.05..0.05)),
        jn.y * (1.0 + rng.random_range(-0.05..0.05)),
        jn.z * (1.0 + rng.random_range(-0.05..0.05)),
    );
    let vozm_dir = unit(&mut rng);
    let n_ref = (T_MAN / DT).round() as usize / EST_REFRESH_STEPS + 2;
    let est = (0..n_ref)
        .map(|_| {
            let a = unit(&mut rng) * rng.random_range(0.0..5f64.to_radians());
            let r = unit(&mut rng) * rng.random_range(0.0..0.01f64.to_radians());
            (a, r)
        })
        .collect();
    Draws {
        j_onboard,
        vozm_dir,
        est,
    }
}

#[derive(Clone, Copy, Debug)]
struct Scheme {
    name: &'static str,
    variant: ReplanVariant,
    acc: StartAcceleration,
    n_skv: u32,
    handover_s: f64,
    f32_flight: bool,
}

const OPEN_LOOP: Scheme = Scheme {
    name: "open loop",
    variant: ReplanVariant::LocalTime,
    acc: StartAcceleration::Zero,
    n_skv: 1,
    handover_s: 0.0,
    f32_flight: true,
};
const V1: Scheme = Scheme {
    name: "variant 1",
    variant: ReplanVariant::AbsoluteTime,
    acc: StartAcceleration::Zero,
    n_skv: 40,
    handover_s: 0.0,
    f32_flight: true,
};
const V2: Scheme = Scheme {
    name: "variant 2",
    variant: ReplanVariant::LocalTime,
    acc: StartAcceleration::PreviousProgram,
    n_skv: 40,
    handover_s: 0.0,
    f32_flight: true,
};

/// One Monte Carlo run; returns the final Φ (deg) at t = T.
fn run_scheme(s: &Scheme, d: &Draws) -> f64 {
    if s.f32_flight {
        run_generic::<f32>(s, d)
    } else {
        run_generic::<f64>(s, d)
    }
}

fn run_generic<T: Real>(s: &Scheme, d: &Draws) -> f64 {
    let truth = Truth {
        vozm: (0.05, d.vozm_dir),
        ..Truth::nominal()
    };
    let cfg = guidance_config::<T>(&d.j_onboard, s.variant, s.acc, s.n_skv, s.handover_s);
    let model = onboard_model::<T>(&d.j_onboard);
    let mut st = ReplanState::default();
    let mut q = q10a();
    let mut w = truth.at_rest_rate(&q);
    let n = (T_MAN / DT).round() as usize;
    let mut est = ReplanInput::new(q.cast::<T>(), w.cast::<T>());
    for k in 0..n {
        if k % EST_REFRESH_STEPS == 0 {
            let (da, dw) = d
                .est
                .get(k / EST_REFRESH_STEPS)
                .copied()
                .unwrap_or_default();
            let q_hat = q * exp_rotation(&da);
            est = ReplanInput::new(q_hat.cast::<T>(), (w + dw).cast::<T>());
        }
        let out = replan::step(&cfg, &mut st, &est, &model);
        let m = out.torque_b_nm.map(|x| x.to_f64());
        truth.rk4(&mut q, &mut w, k as f64 * DT, DT, &|_| m);
        debug_assert!(k as f64 * DT < T_MAN - s.handover_s - 1e-9 || out.phase == Phase::Hold);
    }
    quat::phi(&q10b(), &q).to_degrees()
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let x = p * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    let a = sorted[i];
    let b = sorted[(i + 1).min(sorted.len() - 1)];
    a + (b - a) * f
}

#[derive(Debug, Clone, Copy)]
struct Dist {
    median: f64,
    p90: f64,
    max: f64,
}

fn monte_carlo(s: &Scheme, runs: u64) -> Dist {
    let mut phis: Vec<f64> = (0..runs).map(|r| run_scheme(s, &draw(r))).collect();
    phis.sort_by(f64::total_cmp);
    Dist {
        median: percentile(&phis, 0.5),
        p90: percentile(&phis, 0.9),
        max: *phis.last().unwrap(),
    }
}

fn row(s: &Scheme, d: &Dist) -> String {
    format!(
        "| {} | {} | {} | {:.0} | {} | {:.2} | {:.2} | {:.2} |",
        s.name,
        s.n_skv,
        match s.variant {
            ReplanVariant::AbsoluteTime => "absolute",
            ReplanVariant::LocalTime => "local",
        },
        s.handover_s,
        if s.f32_flight { "f32" } else { "f64" },
        d.median,
        d.p90,
        d.max
    )
}

const HEADER: &str = "| scheme | n_skv | time | hand-over (s) | guidance | Φ median (°) | Φ 90 % (°) | Φ max (°) |\n|---|---|---|---|---|---|---|---|";

const RUNS: u64 = 200;

#[test]
fn error_model_replanning_monte_carlo() {
    // DIGEST Part E items 7–8 under the error model of `Draws`, 200 runs, flight guidance in f32.
    // Claims: open loop misses badly; re-planning with n_skv = 40 brings Φ down; variant 2 beats variant 1
    // (seed A: ≈ 8° and ≈ 3°). Asserted: the ranking of the medians and of the 90th percentiles, and the
    // medians measured when this test was written (open loop 9.35°, variant 1 3.81°, variant 2 2.43°;
    // docs/seed-a-reorientation.md) within ±10 %. The runs are deterministic (seeded ChaCha8); the margin
    // absorbs platform differences of libm (the f32 absolute-time programme of variant 1 amplifies
    // rounding chaotically) and still fails on any real change of the guidance.
    let ol = monte_carlo(&OPEN_LOOP, RUNS);
    let v1 = monte_carlo(&V1, RUNS);
    let v2 = monte_carlo(&V2, RUNS);
    println!("{HEADER}");
    for (s, d) in [(&OPEN_LOOP, &ol), (&V1, &v1), (&V2, &v2)] {
        println!("{}", row(s, d));
    }
    assert!(ol.median > v1.median && v1.median > v2.median);
    assert!(ol.p90 > v1.p90 && v1.p90 > v2.p90);
    for (got, want) in [
        (ol.median, OL_MEDIAN),
        (v1.median, V1_MEDIAN),
        (v2.median, V2_MEDIAN),
    ] {
        assert!(
            (got / want - 1.0).abs() < 0.10,
            "median {got:.3} vs measured {want:.3}"
        );
    }
}

const OL_MEDIAN: f64 = 9.35;
const V1_MEDIAN: f64 = 3.81;
const V2_MEDIAN: f64 = 2.43;

fn with(s: Scheme, name: &'static str, f: impl FnOnce(&mut Scheme)) -> Scheme {
    let mut s = s;
    s.name = name;
    f(&mut s);
    s
}

/// The rows of every Monte Carlo table of docs/seed-a-reorientation.md (eight columns, an integer n_skv),
/// in the order of the document.
fn documented_rows() -> Vec<Vec<String>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/seed-a-reorientation.md"
    );
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|l| l.starts_with("| "))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_owned())
                .collect::<Vec<_>>()
        })
        .filter(|c| c.len() == 8 && c[1].parse::<u32>().is_ok())
        .collect()
}

/// Whether a computed row reproduces the documented one: the same scheme, and each Φ figure equal to the
/// printed two decimals within 0.01° (a rounding flip) or, for f32 absolute-time rows, within 10 % (the
/// f32 absolute-time programme amplifies rounding chaotically; see `error_model_replanning_monte_carlo`).
fn matches_documented(doc: &[String], got: &str) -> Result<(), String> {
    let got: Vec<&str> = got.trim_matches('|').split('|').map(str::trim).collect();
    if got[..5] != doc[..5].iter().map(String::as_str).collect::<Vec<_>>()[..] {
        return Err(format!(
            "scheme {:?} vs documented {:?}",
            &got[..5],
            &doc[..5]
        ));
    }
    let chaotic = doc[2] == "absolute" && doc[4] == "f32";
    for (g, d) in got[5..].iter().zip(&doc[5..]) {
        let (g, d): (f64, f64) = (g.parse().unwrap(), d.parse().unwrap());
        let ok = if chaotic {
            (g / d - 1.0).abs() < 0.10
        } else {
            (g - d).abs() <= 0.0101
        };
        if !ok {
            return Err(format!("{got:?}: {g} vs documented {d}"));
        }
    }
    Ok(())
}

#[test]
#[ignore = "report: ~5000 runs, ~20 s; cargo test -p adcs-validation --test validation seed_a_reorientation:: -- --ignored --nocapture"]
fn seed_a_reorientation_report() {
    // Prints the tables of docs/seed-a-reorientation.md and checks that the document holds exactly these
    // rows, in this order, with these figures (tolerances in `matches_documented`).
    let schemes = [
        OPEN_LOOP,
        V1,
        V2,
        with(V1, "variant 1", |s| s.f32_flight = false),
        with(V2, "variant 2", |s| s.f32_flight = false),
        with(OPEN_LOOP, "open loop", |s| s.f32_flight = false),
        with(V1, "absolute time, ω̇⁰ from previous program", |s| {
            s.acc = StartAcceleration::PreviousProgram
        }),
        with(V2, "local time, ω̇⁰ = 0", |s| {
            s.acc = StartAcceleration::Zero
        }),
        with(V2, "variant 2 + hold", |s| s.handover_s = 15.0),
        with(V2, "variant 2 + hold", |s| s.handover_s = 30.0),
        with(V1, "variant 1 + hold", |s| s.handover_s = 15.0),
    ];
    let mut rows = Vec::new();
    println!("## Monte Carlo, {RUNS} runs, n_skv = 40\n\n{HEADER}");
    for s in &schemes {
        rows.push(row(s, &monte_carlo(s, RUNS)));
        println!("{}", rows[rows.len() - 1]);
    }
    println!("\n## Sweep of n_skv, {RUNS} runs each\n\n{HEADER}");
    for base in [
        V1,
        V2,
        with(V2, "variant 2", |s| s.f32_flight = false),
        with(V2, "variant 2 + hold", |s| s.handover_s = 15.0),
    ] {
        for n in [5, 10, 20, 40, 80, 160] {
            let s = with(base, base.name, |s| s.n_skv = n);
            rows.push(row(&s, &monte_carlo(&s, RUNS)));
            println!("{}", rows[rows.len() - 1]);
        }
    }
    let doc = documented_rows();
    assert_eq!(
        doc.len(),
        rows.len(),
        "docs/seed-a-reorientation.md has {} table rows, the report {}",
        doc.len(),
        rows.len()
    );
    let wrong: Vec<String> = doc
        .iter()
        .zip(&rows)
        .filter_map(|(d, r)| matches_documented(d, r).err())
        .collect();
    assert!(
        wrong.is_empty(),
        "docs/seed-a-reorientation.md disagrees:\n{}",
        wrong.join("\n")
    );
}

/// The document check can fail: a figure moved by more than its tolerance, or another scheme, is reported.
#[test]
fn documented_row_check_discriminates() {
    let doc = documented_rows();
    assert_eq!(
        doc.len(),
        35,
        "the two tables of docs/seed-a-reorientation.md"
    );
    let first = &doc[0];
    let as_row = |c: &[String]| format!("| {} |", c.join(" | "));
    assert_eq!(matches_documented(first, &as_row(first)), Ok(()));
    let mut moved = first.clone();
    moved[5] = format!("{:.2}", first[5].parse::<f64>().unwrap() + 0.02);
    assert!(matches_documented(first, &as_row(&moved)).is_err());
    let mut other = first.clone();
    other[4] = "f64".into();
    assert!(matches_documented(first, &as_row(&other)).is_err());
}
