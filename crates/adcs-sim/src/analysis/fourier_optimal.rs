//! Energy-optimal reorientation programs: the coefficient matrix `A` of seed A eq. (18) found by
//! differential evolution minimising the objective (17), with the energy (16) (DIGEST A.12, Table 6).
//!
//! Model the optimiser drives (DIGEST A.4, A.11): seed A eq. (2) with the absolute body rate,
//! `J ω̇ + ω × Jω = M_upr + M_gr + M_a`, and the kinematics eq. (5) relative to the orbital frame,
//! `2 q̇_ob = q_ob ∘ ω_rel`, `ω_rel = ω − A(q_ob)(0, ω₀, 0)` on a circular orbit; `M_gr + M_a` is
//! `adcs_core`'s (A-u2) + (A-u3) model ([`GgAeroModel`]). The torque is the flight evaluator
//! [`adcs_core::guidance::fourier::step`] itself, held over each step of `dt_s` (the zero-order hold of
//! the flight cycle) and saturated per axis by it; RK4 with the held torque.
//!
//! Decisions where seed A is silent (DIGEST A.12 ambiguities):
//! * **Parameters.** The DE searches `x = [a₀, A₁, B₁, …, A_m, B_m]` per axis (N·m) with
//!   `aₙ cos(nθ + ãₙ) = Aₙ cos nθ − Bₙ sin nθ`; the amplitude/phase form of (18) is
//!   `aₙ = hypot(Aₙ, Bₙ)`, `ãₙ = atan2(Bₙ, Aₙ)`. The Cartesian form is linear in the torque, so a box
//!   in it is a box of torque shapes, and it has no 2π-periodic phase for the DE to wander in.
//! * **Torque limit.** `|M_j| ≤ M_lim` per body axis (a wheel per axis), enforced by construction: every
//!   candidate is evaluated through the flight evaluator's saturation, so every candidate is feasible and
//!   the cost of saturating shows in the terminal terms of (17). The `|M_lim|` of (17) is this per-axis
//!   limit.
//! * **Terminal terms.** `ω(t_k)` in (17) is the rate relative to the orbital frame (the required final
//!   rate is zero relative to it); `ω̇(t_k)` is its derivative under the series' value at `t_k`
//!   (saturated), the torque the program ends with; Φ is eq. (12) against the target.
//! * **Localisation procedure.** The quintic program of (7) between the same boundary states, through the
//!   inverse dynamics (A-d3) with the same disturbance model, gives a reference torque history; its
//!   least-squares projection on the `1 + 2m` basis functions of (18), per axis, is the centre of the DE
//!   box and a member of the initial population. The box half-width is `h = width_factor · max|M_ref|`
//!   (at most `M_lim`) for `a₀` and `h / n^width_decay` for harmonic `n`, widened to hold the warm
//!   starts. The default `width_decay = 0` gives every harmonic the same box: the energy-optimal
//!   programs are short pulses (bang–coast–bang), whose coefficients stay flat in `n` up to
//!   `n ≈ t_k/τ` for a pulse of width `τ`, so a `1/n` box pins exactly the harmonics that lower (16).
//! * **Refinement.** After the DE, a bounded Nelder–Mead polish ([`super::fourier_optimal_polish`])
//!   from the DE best, in the same box. The DE alone does not improve on a warm start in 27–51
//!   dimensions (its greedy selection compares a trial with its own member only); the polish is what
//!   lets a larger `m` lower the objective.
//! * **m increment and δ_E.** `m = m_start, m_start + 2, …, m_max` (Table 6's steps). Each `m > m_start`
//!   is also warm-started with the previous best, padded with zero harmonics (its program is inside the
//!   larger box when the box allows). The ladder stops at the first `m` whose program is solved and whose
//!   energy differs by less than `δ_E` (relative) from the previous solved `m`'s.
//! * **Solved.** Φ ≤ `phi_tol_deg` and `|ω_rel(t_k)| ≤ omega_tol_deg_s` (defaults 1° and 0.01 °/s, the
//!   rate-knowledge error of seed A's error model, DIGEST A.11).
//! * **DE settings.** [`DeConfig`] (default here: current-to-best/1/bin, `F ∈ [0.5, 1]`, `CR = 0.9`,
//!   population `max(40, 3·dim)`, 400 generations, `tol = 1e-6`), seeded by
//!   `seed + m`, so each rung is reproducible on its own; the polish is deterministic (60 000
//!   evaluations at most, restarts with a 5 % simplex).

use super::differential_evolution::{DeConfig, DeError, DeResult, DeStrategy, minimize_with};
use super::fourier_optimal_polish::{PolishConfig, polish};
use adcs_core::guidance::fourier::{self, FourierConfig, FourierParams, FourierState};
use adcs_core::guidance::inverse_dynamics::{
    DisturbanceModel, GgAeroModel, GgAeroParams, InverseDynamicsConfig, orbit_rate_b, torque,
};
use adcs_core::guidance::quintic::{BoundaryState, Quintic};
use adcs_core::math::quat;
use nalgebra::{DMatrix, DVector, Quaternion, UnitQuaternion, Vector3};

/// Most harmonics the evaluator holds (the flight configuration's const generic here).
pub const MAX_TERMS: usize = 12;

/// A rest-to-rest reorientation and the satellite that flies it.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierProblem {
    /// Principal moments of inertia `(J_x, J_y, J_z)`, kg·m².
    pub inertia_kgm2: Vector3<f64>,
    /// Orbit rate ω₀ of the circular orbit, rad/s.
    pub orbit_rate_rad_s: f64,
    /// `c₀ q S_x` of (A-u3), N (0 for no aerodynamics).
    pub drag_force_n: f64,
    /// Side-face to end-face area ratios `(l_x/l_y, l_x/l_z)` of eq. (1).
    pub area_ratios: (f64, f64),
    /// Centre of pressure relative to the centre of mass, body axes, m.
    pub cop_offset_b_m: Vector3<f64>,
    /// Initial attitude body → orbital (seed A's `q`), at rest relative to the orbital frame.
    pub q0_ob: UnitQuaternion<f64>,
    /// Required final attitude, at rest relative to the orbital frame.
    pub qk_ob: UnitQuaternion<f64>,
    /// Reorientation time `t_k`, s.
    pub duration_s: f64,
    /// Per-axis torque limit `M_lim`, N·m.
    pub max_torque_nm: f64,
    /// Hold / integration step, s (the flight cycle's period for a faithful evaluation).
    pub dt_s: f64,
}

/// Invalid input of the optimiser.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FourierOptError {
    /// A field is out of its range.
    #[error("{field} = {value}: allowed {allowed}")]
    Invalid {
        /// Field name.
        field: &'static str,
        /// Value given.
        value: String,
        /// Allowed range.
        allowed: &'static str,
    },
    /// The differential evolution rejected its settings.
    #[error(transparent)]
    De(#[from] DeError),
}

fn invalid(field: &'static str, value: impl ToString, allowed: &'static str) -> FourierOptError {
    FourierOptError::Invalid {
        field,
        value: value.to_string(),
        allowed,
    }
}

impl FourierProblem {
    /// Seed A's 3U (DIGEST A.6; `docs/seed-a-reorientation.md`): J = diag(0.005, 0.025, 0.025) kg·m²,
    /// 400 km circular orbit (ω₀ = 1.1315e-3 rad/s), ρ = 3e-12 kg/m³ and c₀ = 2.2 (`c₀ q S_x` =
    /// 1.94e-6 N), l_x/l_y = l_x/l_z = 3, r_d = (−0.01, 0.002, 0.003) m; (10a) → (10b) as printed,
    /// normalised (119.2°); `t_k`, `M_lim` and `dt_s` given.
    ///
    /// ```
    /// use adcs_sim::analysis::fourier_optimal::FourierProblem;
    /// let p = FourierProblem::seed_a_3u(300.0, 4e-6, 0.5);
    /// // DIGEST A.11: the rotation between the printed (10a) and (10b) is 119.2°.
    /// assert!((adcs_core::math::quat::phi(&p.q0_ob, &p.qk_ob).to_degrees() - 119.2).abs() < 0.05);
    /// ```
    pub fn seed_a_3u(duration_s: f64, max_torque_nm: f64, dt_s: f64) -> Self {
        let mu = 3.986004418e14_f64;
        let r = 6_378_137.0 + 400e3;
        let q = |w, x, y, z| quat::from_wxyz(w, x, y, z).unwrap_or_else(UnitQuaternion::identity);
        Self {
            inertia_kgm2: Vector3::new(0.005, 0.025, 0.025),
            orbit_rate_rad_s: (mu / (r * r * r)).sqrt(),
            drag_force_n: 2.2 * 0.5 * 3e-12 * (mu / r) * 0.01,
            area_ratios: (3.0, 3.0),
            cop_offset_b_m: Vector3::new(-0.01, 0.002, 0.003),
            q0_ob: q(0.557, 0.663, 0.470, -0.171),
            qk_ob: q(0.008, 0.003, 0.927, -0.375),
            duration_s,
            max_torque_nm,
            dt_s,
        }
    }

    fn validate(&self) -> Result<GgAeroModel<f64>, FourierOptError> {
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(invalid("duration_s (t_k)", self.duration_s, "finite, > 0"));
        }
        if !(self.max_torque_nm.is_finite() && self.max_torque_nm > 0.0) {
            return Err(invalid("max_torque_nm", self.max_torque_nm, "finite, > 0"));
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0 && self.dt_s <= self.duration_s / 10.0) {
            return Err(invalid(
                "dt_s",
                self.dt_s,
                "finite, in (0, duration_s / 10]",
            ));
        }
        if self.duration_s / self.dt_s > 1e7 {
            return Err(invalid(
                "dt_s",
                self.dt_s,
                "at most 1e7 steps per duration_s",
            ));
        }
        let qs = [self.q0_ob, self.qk_ob];
        if qs.iter().any(|q| !q.coords.iter().all(|c| c.is_finite())) {
            return Err(invalid(
                "q0_ob/qk_ob",
                "non-finite",
                "finite unit quaternions",
            ));
        }
        GgAeroModel::new(GgAeroParams {
            inertia_kgm2: self.inertia_kgm2,
            orbit_rate_rad_s: self.orbit_rate_rad_s,
            drag_force_n: self.drag_force_n,
            lx_over_ly: self.area_ratios.0,
            lx_over_lz: self.area_ratios.1,
            cop_offset_b_m: self.cop_offset_b_m,
        })
        .map_err(|e| {
            invalid(
                "inertia/orbit/aero model",
                e,
                "positive inertia, finite model",
            )
        })
    }
}

/// The series (18) of one program in both forms.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierCoefficients {
    /// `a₀` per axis, N·m.
    pub a0_b_nm: Vector3<f64>,
    /// `aₙ` per axis, n = 1..m, N·m.
    pub amplitude_b_nm: Vec<Vector3<f64>>,
    /// `ãₙ` per axis, n = 1..m, rad.
    pub phase_b_rad: Vec<Vector3<f64>>,
}

impl FourierCoefficients {
    /// From the DE vector `[a₀, A₁, B₁, …]` (length `3(1 + 2m)`).
    pub fn from_cartesian(x: &[f64]) -> Self {
        let v = |i: usize| Vector3::new(x[i], x[i + 1], x[i + 2]);
        let m = (x.len() / 3).saturating_sub(1) / 2;
        let mut amplitude_b_nm = Vec::with_capacity(m);
        let mut phase_b_rad = Vec::with_capacity(m);
        for n in 0..m {
            let a = v(3 + 6 * n);
            let b = v(6 + 6 * n);
            amplitude_b_nm.push(a.zip_map(&b, f64::hypot));
            phase_b_rad.push(b.zip_map(&a, f64::atan2));
        }
        Self {
            a0_b_nm: v(0),
            amplitude_b_nm,
            phase_b_rad,
        }
    }

    /// Number of harmonics m.
    pub fn terms(&self) -> usize {
        self.amplitude_b_nm.len()
    }

    /// The flight configuration (zero harmonics above m), or `None` when m > [`MAX_TERMS`] or the
    /// flight code rejects a value.
    pub fn flight_config(
        &self,
        duration_s: f64,
        dt_s: f64,
        max_torque_nm: f64,
    ) -> Option<FourierConfig<f64, MAX_TERMS>> {
        if self.terms() > MAX_TERMS || self.phase_b_rad.len() != self.terms() {
            return None;
        }
        let mut amp = [Vector3::zeros(); MAX_TERMS];
        let mut ph = [Vector3::zeros(); MAX_TERMS];
        amp[..self.terms()].copy_from_slice(&self.amplitude_b_nm);
        ph[..self.terms()].copy_from_slice(&self.phase_b_rad);
        FourierConfig::new(FourierParams {
            a0_b_nm: self.a0_b_nm,
            amplitude_b_nm: amp,
            phase_b_rad: ph,
            duration_s,
            dt_s,
            max_torque_b_nm: Some(Vector3::repeat(max_torque_nm)),
        })
        .ok()
    }
}

/// Terminal state, energy and objective of one program.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourierEvaluation {
    /// Φ of eq. (12) at `t_k`, rad.
    pub phi_rad: f64,
    /// `|ω_rel(t_k)|`, rad/s.
    pub omega_end_rad_s: f64,
    /// `|ω̇_rel(t_k)|` under the final torque, rad/s².
    pub omega_dot_end_rad_s2: f64,
    /// Energy (16) `∫|M| dt` of the held, saturated command, N·m·s.
    pub energy_nms: f64,
    /// Largest `|M_j|` commanded, N·m.
    pub peak_torque_nm: f64,
    /// Fraction of steps saturated.
    pub saturated_fraction: f64,
    /// Objective (17).
    pub cost: f64,
}

/// Time history of one program (for plots like seed A Figs. 10–12).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FourierTrajectory {
    /// Step start times, s (the last entry is `t_k`).
    pub t_s: Vec<f64>,
    /// Held torque of the step starting at `t_s` (zero at `t_k`), body axes, N·m.
    pub torque_b_nm: Vec<Vector3<f64>>,
    /// Rate relative to the orbital frame, body axes, rad/s.
    pub omega_rel_b_rad_s: Vec<Vector3<f64>>,
    /// Attitude body → orbital, wxyz.
    pub q_ob_wxyz: Vec<[f64; 4]>,
}

/// The model (2)+(5) a program is integrated with: here by the optimiser, and on board by the flown
/// program's reference (`crate::fsw_program`), so that both see the same trajectory.
#[derive(Debug, Clone)]
pub(crate) struct OnboardModel {
    /// Principal inertia, kg·m².
    pub(crate) j: Vector3<f64>,
    /// Orbital rate, rad/s.
    pub(crate) w0: f64,
    /// Gravity-gradient and aerodynamic torque model.
    pub(crate) dist: GgAeroModel<f64>,
}

impl OnboardModel {
    fn deriv(
        &self,
        q: &Quaternion<f64>,
        w: &Vector3<f64>,
        m: &Vector3<f64>,
    ) -> (Quaternion<f64>, Vector3<f64>) {
        let qu = UnitQuaternion::new_normalize(*q);
        let w_rel = w - orbit_rate_b(&qu, self.w0);
        let qd = q * Quaternion::from_imag(w_rel) * 0.5;
        let ext = self.dist.torque_b(&qu, &w_rel, 0.0);
        let wd = (m + ext - w.cross(&self.j.component_mul(w))).component_div(&self.j);
        (qd, wd)
    }

    /// One RK4 step of length `h` s under the held torque `m` (N·m), the quaternion renormalised.
    pub(crate) fn rk4(
        &self,
        q: &mut UnitQuaternion<f64>,
        w: &mut Vector3<f64>,
        m: &Vector3<f64>,
        h: f64,
    ) {
        let q0 = q.into_inner();
        let w0 = *w;
        let (k1q, k1w) = self.deriv(&q0, &w0, m);
        let (k2q, k2w) = self.deriv(&(q0 + k1q * (h / 2.0)), &(w0 + k1w * (h / 2.0)), m);
        let (k3q, k3w) = self.deriv(&(q0 + k2q * (h / 2.0)), &(w0 + k2w * (h / 2.0)), m);
        let (k4q, k4w) = self.deriv(&(q0 + k3q * h), &(w0 + k3w * h), m);
        *q = UnitQuaternion::new_normalize(q0 + (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0));
        *w = w0 + (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (h / 6.0);
    }
}

/// A prepared problem: validated model, reference torque and basis, ready to evaluate programs.
pub struct FourierEvaluator {
    problem: FourierProblem,
    model: OnboardModel,
    /// Quintic + inverse-dynamics reference torque at the step starts.
    reference_b_nm: Vec<Vector3<f64>>,
}

impl FourierEvaluator {
    /// Validates `problem` and computes the localisation reference.
    pub fn new(problem: &FourierProblem) -> Result<Self, FourierOptError> {
        let dist = problem.validate()?;
        let model = OnboardModel {
            j: problem.inertia_kgm2,
            w0: problem.orbit_rate_rad_s,
            dist,
        };
        let cfg = InverseDynamicsConfig::new(problem.inertia_kgm2, problem.orbit_rate_rad_s)
            .map_err(|e| invalid("inertia_kgm2", e, "each > 0"))?;
        let prog = Quintic::plan(
            &BoundaryState::at_rest(problem.q0_ob),
            &BoundaryState::at_rest(problem.qk_ob),
            0.0,
            problem.duration_s,
        )
        .ok_or_else(|| invalid("q0_ob/qk_ob", "no quintic program", "a plannable manoeuvre"))?;
        let n = steps(problem);
        let reference_b_nm = (0..n)
            .map(|k| {
                let t = (k as f64 + 0.5) * problem.dt_s;
                prog.evaluate(t)
                    .map(|p| torque(&cfg, &model.dist, &p, t).torque_b_nm)
                    .unwrap_or_else(Vector3::zeros)
            })
            .collect();
        Ok(Self {
            problem: problem.clone(),
            model,
            reference_b_nm,
        })
    }

    /// The problem.
    pub fn problem(&self) -> &FourierProblem {
        &self.problem
    }

    /// The quintic program's torque held at each step (its energy: [`Self::reference_energy_nms`]).
    pub fn reference_torque_b_nm(&self) -> &[Vector3<f64>] {
        &self.reference_b_nm
    }

    /// Energy (16) of the quintic reference, unsaturated, N·m·s.
    pub fn reference_energy_nms(&self) -> f64 {
        self.reference_b_nm.iter().map(|m| m.norm()).sum::<f64>() * self.problem.dt_s
    }

    /// Least-squares projection of the reference torque on the `m`-term basis of (18), as the DE vector.
    pub fn localise(&self, m: usize) -> Vec<f64> {
        let p = &self.problem;
        let cols = 1 + 2 * m;
        let rows = self.reference_b_nm.len();
        let basis = DMatrix::from_fn(rows, cols, |k, c| {
            let theta = std::f64::consts::PI * (k as f64 + 0.5) * p.dt_s / p.duration_s;
            match c {
                0 => 0.5,
                c if c % 2 == 1 => (theta * c.div_ceil(2) as f64).cos(),
                c => -(theta * (c / 2) as f64).sin(),
            }
        });
        let svd = basis.svd(true, true);
        let mut x = vec![0.0; 3 * cols];
        for axis in 0..3 {
            let rhs = DVector::from_iterator(rows, self.reference_b_nm.iter().map(|v| v[axis]));
            let sol = svd
                .solve(&rhs, 1e-12)
                .unwrap_or_else(|_| DVector::zeros(cols));
            x[axis] = sol[0];
            for n in 0..m {
                x[3 + 6 * n + axis] = sol[1 + 2 * n];
                x[6 + 6 * n + axis] = sol[2 + 2 * n];
            }
        }
        x
    }

    /// Evaluate the DE vector `x` (length `3(1 + 2m)`); `None` when its length is not of that form or
    /// m > [`MAX_TERMS`]. Non-finite coefficients evaluate to an infinite cost.
    pub fn evaluate(&self, x: &[f64]) -> Option<FourierEvaluation> {
        self.run(x, None)
    }

    /// [`Self::evaluate`] recording the time history.
    pub fn trajectory(&self, x: &[f64]) -> Option<(FourierEvaluation, FourierTrajectory)> {
        let mut tr = FourierTrajectory::default();
        let e = self.run(x, Some(&mut tr))?;
        Some((e, tr))
    }

    fn run(&self, x: &[f64], mut rec: Option<&mut FourierTrajectory>) -> Option<FourierEvaluation> {
        if x.len() < 3 || x.len() % 6 != 3 {
            return None;
        }
        let coeffs = FourierCoefficients::from_cartesian(x);
        if coeffs.terms() > MAX_TERMS {
            return None;
        }
        let p = &self.problem;
        let failed = FourierEvaluation {
            phi_rad: std::f64::consts::PI,
            omega_end_rad_s: f64::INFINITY,
            omega_dot_end_rad_s2: f64::INFINITY,
            energy_nms: f64::INFINITY,
            peak_torque_nm: f64::INFINITY,
            saturated_fraction: 1.0,
            cost: f64::INFINITY,
        };
        let Some(cfg) = coeffs.flight_config(p.duration_s, p.dt_s, p.max_torque_nm) else {
            return Some(failed);
        };
        let mut st = FourierState::default();
        let mut q = p.q0_ob;
        let mut w = orbit_rate_b(&q, p.orbit_rate_rad_s);
        let n = steps(p);
        let (mut peak, mut saturated) = (0.0_f64, 0usize);
        let mut energy = 0.0;
        for k in 0..n {
            let out = fourier::step(&cfg, &mut st);
            peak = peak.max(out.torque_b_nm.amax());
            saturated += usize::from(out.status.contains(adcs_core::sample::Status::SATURATED));
            energy = out.energy_nms;
            if let Some(r) = rec.as_deref_mut() {
                record(
                    r,
                    k as f64 * p.dt_s,
                    &out.torque_b_nm,
                    &q,
                    &w,
                    p.orbit_rate_rad_s,
                );
            }
            self.model.rk4(&mut q, &mut w, &out.torque_b_nm, p.dt_s);
        }
        let w_orb = orbit_rate_b(&q, p.orbit_rate_rad_s);
        let w_rel = w - w_orb;
        let lim = Vector3::repeat(p.max_torque_nm);
        let m_end =
            adcs_core::actuation::dipole::saturate_box_exact(&cfg.series(p.duration_s), &lim);
        let ext = self.model.dist.torque_b(&q, &w_rel, 0.0);
        let w_dot =
            (m_end + ext - w.cross(&self.model.j.component_mul(&w))).component_div(&self.model.j);
        let w_rel_dot = w_dot - w_orb.cross(&w_rel);
        if let Some(r) = rec {
            record(
                r,
                n as f64 * p.dt_s,
                &Vector3::zeros(),
                &q,
                &w,
                p.orbit_rate_rad_s,
            );
        }
        let phi = quat::phi(&p.qk_ob, &q);
        let tk = p.duration_s;
        let cost = tk * w_rel.norm()
            + tk * tk * w_rel_dot.norm()
            + phi / std::f64::consts::PI
            + energy / (tk * p.max_torque_nm);
        if !cost.is_finite() {
            return Some(failed);
        }
        Some(FourierEvaluation {
            phi_rad: phi,
            omega_end_rad_s: w_rel.norm(),
            omega_dot_end_rad_s2: w_rel_dot.norm(),
            energy_nms: energy,
            peak_torque_nm: peak,
            saturated_fraction: saturated as f64 / n as f64,
            cost,
        })
    }
}

fn steps(p: &FourierProblem) -> usize {
    (p.duration_s / p.dt_s).round() as usize
}

fn record(
    r: &mut FourierTrajectory,
    t: f64,
    m: &Vector3<f64>,
    q: &UnitQuaternion<f64>,
    w: &Vector3<f64>,
    w0: f64,
) {
    r.t_s.push(t);
    r.torque_b_nm.push(*m);
    r.omega_rel_b_rad_s.push(w - orbit_rate_b(q, w0));
    r.q_ob_wxyz.push(quat::to_wxyz(q));
}

/// Settings of the optimisation ladder.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierOptConfig {
    /// First number of terms m (≥ 1).
    pub m_start: usize,
    /// Increment of m (≥ 1).
    pub m_step: usize,
    /// Last m tried (≤ [`MAX_TERMS`]).
    pub m_max: usize,
    /// δ_E: stop when the relative energy change between successive solved m is below it.
    pub delta_e: f64,
    /// Solved when Φ ≤ this, deg.
    pub phi_tol_deg: f64,
    /// ... and `|ω_rel(t_k)|` ≤ this, deg/s.
    pub omega_tol_deg_s: f64,
    /// DE box half-width in units of the reference's peak `|M|` (capped at `M_lim`).
    pub width_factor: f64,
    /// DE generations per m.
    pub generations: usize,
    /// DE population per m: `max(population_min, population_per_dim · dim)`.
    pub population_per_dim: usize,
    /// Lower bound of the population.
    pub population_min: usize,
    /// DE seed (rung m uses `seed + m`).
    pub seed: u64,
    /// Box half-width of harmonic `n` is `h / n^width_decay` (0: the same box for every harmonic).
    pub width_decay: f64,
    /// Nelder–Mead polish after the DE ([`super::fourier_optimal_polish`]); `None` skips it.
    pub polish: Option<PolishConfig>,
    /// Evaluate populations in parallel (results do not depend on it).
    pub parallel: bool,
}

impl Default for FourierOptConfig {
    fn default() -> Self {
        Self {
            m_start: 2,
            m_step: 2,
            m_max: 8,
            delta_e: 0.03,
            phi_tol_deg: 1.0,
            omega_tol_deg_s: 0.01,
            width_factor: 1.5,
            generations: 400,
            population_per_dim: 3,
            population_min: 40,
            seed: 14,
            width_decay: 0.0,
            polish: Some(PolishConfig {
                max_evaluations: 60_000,
                ..PolishConfig::default()
            }),
            parallel: true,
        }
    }
}

/// Progress of a long optimisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourierProgress {
    /// Number of terms of the current rung.
    pub m: usize,
    /// Generation within the rung.
    pub generation: usize,
    /// Best objective (17) of the rung so far.
    pub best_cost: f64,
    /// Evaluations in the rung so far.
    pub evaluations: usize,
}

/// One rung of the ladder.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierProgram {
    /// Number of terms.
    pub m: usize,
    /// Best DE vector `[a₀, A₁, B₁, …]`, N·m.
    pub x: Vec<f64>,
    /// The same in the form of (18).
    pub coefficients: FourierCoefficients,
    /// Its evaluation.
    pub evaluation: FourierEvaluation,
    /// Whether the terminal conditions are met.
    pub solved: bool,
    /// Relative energy change against the previous solved rung, if any.
    pub relative_energy_change: Option<f64>,
    /// DE statistics (generations, evaluations, stop).
    pub de: DeResult,
    /// Objective evaluations of the polish after the DE (0 without one).
    pub polish_evaluations: usize,
}

/// Result of [`optimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct FourierOptResult {
    /// Every rung tried, in order of m.
    pub programs: Vec<FourierProgram>,
    /// Index in `programs` of the accepted program (the δ_E rule met), else of the last solved one.
    pub accepted: Option<usize>,
    /// Whether the δ_E rule was met.
    pub converged: bool,
    /// Energy (16) of the quintic reference, N·m·s.
    pub reference_energy_nms: f64,
}

impl FourierOptConfig {
    fn validate(&self) -> Result<(), FourierOptError> {
        if self.m_start < 1 {
            return Err(invalid("m_start", self.m_start, ">= 1"));
        }
        if self.m_step < 1 {
            return Err(invalid("m_step", self.m_step, ">= 1"));
        }
        if !(self.m_start..=MAX_TERMS).contains(&self.m_max) {
            return Err(invalid("m_max", self.m_max, "m_start..=12"));
        }
        let pos = |f: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(f, v, "finite, > 0"))
            }
        };
        pos("delta_e", self.delta_e)?;
        pos("phi_tol_deg", self.phi_tol_deg)?;
        pos("omega_tol_deg_s", self.omega_tol_deg_s)?;
        pos("width_factor", self.width_factor)?;
        if !(self.width_decay.is_finite() && (0.0..=2.0).contains(&self.width_decay)) {
            return Err(invalid(
                "width_decay",
                self.width_decay,
                "finite, in [0, 2]",
            ));
        }
        if let Some(pc) = &self.polish
            && !(pc.step.is_finite()
                && pc.step > 0.0
                && pc.step <= 1.0
                && pc.ftol.is_finite()
                && pc.ftol >= 0.0)
        {
            return Err(invalid(
                "polish",
                format!("{pc:?}"),
                "step in (0, 1], ftol finite >= 0",
            ));
        }
        if self.generations < 1 {
            return Err(invalid("generations", self.generations, ">= 1"));
        }
        Ok(())
    }

    /// Whether an evaluation meets the terminal conditions.
    pub fn solved(&self, e: &FourierEvaluation) -> bool {
        e.phi_rad.to_degrees() <= self.phi_tol_deg
            && e.omega_end_rad_s.to_degrees() <= self.omega_tol_deg_s
    }
}

/// One rung: DE over the m-term coefficients, box from the localisation, warm starts `initial`.
pub fn optimize_terms<P>(
    ev: &FourierEvaluator,
    m: usize,
    cfg: &FourierOptConfig,
    initial: &[Vec<f64>],
    mut progress: P,
) -> Result<FourierProgram, FourierOptError>
where
    P: FnMut(&FourierProgress) -> bool,
{
    cfg.validate()?;
    if !(1..=MAX_TERMS).contains(&m) {
        return Err(invalid("m", m, "1..=12"));
    }
    let p = ev.problem();
    let centre = ev.localise(m);
    let peak = ev
        .reference_torque_b_nm()
        .iter()
        .map(|v| v.amax())
        .fold(0.0, f64::max);
    let half = (cfg.width_factor * peak).min(p.max_torque_nm).max(1e-12);
    let dim = centre.len();
    // Harmonic n gets half / n: a square-wave torque of amplitude `half` has coefficients ~ 1/n, so the
    // box holds every shape up to bang-bang while the high harmonics stay small.
    let mut bounds: Vec<(f64, f64)> = (0..dim)
        .map(|i| {
            let n = if i < 3 { 1 } else { (i - 3) / 6 + 1 };
            let h = half / (n as f64).powf(cfg.width_decay);
            (centre[i] - h, centre[i] + h)
        })
        .collect();
    // The box always holds the warm starts, so a rung never ends above its warm start's cost (the DE's
    // selection is greedy).
    for w in initial.iter().filter(|x| x.len() == dim) {
        for (b, v) in bounds.iter_mut().zip(w) {
            b.0 = b.0.min(*v);
            b.1 = b.1.max(*v);
        }
    }
    let de_cfg = DeConfig {
        population: (cfg.population_per_dim * dim).max(cfg.population_min),
        max_generations: cfg.generations,
        mutation: (0.5, 1.0),
        crossover: 0.9,
        strategy: DeStrategy::CurrentToBest1Bin,
        seed: cfg.seed.wrapping_add(m as u64),
        tol: 1e-6,
        atol: 0.0,
        parallel: cfg.parallel,
    };
    let mut starts = vec![centre];
    starts.extend(initial.iter().filter(|x| x.len() == dim).cloned());
    let objective = |x: &[f64]| ev.evaluate(x).map_or(f64::INFINITY, |e| e.cost);
    let de = minimize_with(objective, &bounds, &de_cfg, &starts, |d| {
        progress(&FourierProgress {
            m,
            generation: d.generation,
            best_cost: d.best_cost,
            evaluations: d.evaluations,
        })
    })?;
    let (x, polish_evaluations) = match &cfg.polish {
        Some(pc) => {
            let r = polish(objective, &de.x, &bounds, pc);
            (r.x, r.evaluations)
        }
        None => (de.x.clone(), 0),
    };
    let evaluation = ev.evaluate(&x).ok_or_else(|| invalid("m", m, "1..=12"))?;
    Ok(FourierProgram {
        m,
        coefficients: FourierCoefficients::from_cartesian(&x),
        x,
        polish_evaluations,
        solved: cfg.solved(&evaluation),
        evaluation,
        relative_energy_change: None,
        de,
    })
}

/// Pad an m-term DE vector with zero harmonics to `m_new` terms.
pub fn pad_terms(x: &[f64], m_new: usize) -> Vec<f64> {
    let mut v = x.to_vec();
    v.resize(3 * (1 + 2 * m_new), 0.0);
    v
}

/// The algorithm of DIGEST A.12: rungs `m = m_start, m_start + m_step, …` until the δ_E rule holds or
/// `m_max`; `progress` is called after every DE generation (return `false` to stop the current rung
/// early; the ladder continues with its best so far).
pub fn optimize<P>(
    problem: &FourierProblem,
    cfg: &FourierOptConfig,
    mut progress: P,
) -> Result<FourierOptResult, FourierOptError>
where
    P: FnMut(&FourierProgress) -> bool,
{
    cfg.validate()?;
    let ev = FourierEvaluator::new(problem)?;
    let mut programs: Vec<FourierProgram> = Vec::new();
    let mut last_solved: Option<usize> = None;
    let mut converged = false;
    let mut m = cfg.m_start;
    while m <= cfg.m_max {
        let warm: Vec<Vec<f64>> = programs
            .last()
            .map(|p| vec![pad_terms(&p.x, m)])
            .unwrap_or_default();
        let mut prog = optimize_terms(&ev, m, cfg, &warm, &mut progress)?;
        if prog.solved {
            if let Some(i) = last_solved {
                let e_prev = programs[i].evaluation.energy_nms;
                let change = (e_prev - prog.evaluation.energy_nms).abs() / e_prev;
                prog.relative_energy_change = Some(change);
                converged = change < cfg.delta_e;
            }
            last_solved = Some(programs.len());
        }
        programs.push(prog);
        if converged {
            break;
        }
        m += cfg.m_step;
    }
    Ok(FourierOptResult {
        programs,
        accepted: last_solved,
        converged,
        reference_energy_nms: ev.reference_energy_nms(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem() -> FourierProblem {
        FourierProblem::seed_a_3u(300.0, 2e-4, 1.0)
    }

    #[test]
    fn cartesian_and_phase_forms_agree_with_the_flight_series() {
        // x = [a0; A1; B1] on all axes; series(t) must equal a0/2 + A cos θ − B sin θ, θ = πt/t_k.
        let x = [2e-6, -1e-6, 0.0, 1e-6, 0.5e-6, -2e-6, -0.3e-6, 1e-6, 0.7e-6];
        let c = FourierCoefficients::from_cartesian(&x);
        let cfg = c.flight_config(100.0, 0.1, 1.0).unwrap();
        for t in [0.0, 13.0, 77.7] {
            let th = std::f64::consts::PI * t / 100.0;
            for j in 0..3 {
                let want = 0.5 * x[j] + x[3 + j] * th.cos() - x[6 + j] * th.sin();
                assert!((cfg.series(t)[j] - want).abs() < 1e-18, "t {t} axis {j}");
            }
        }
    }

    #[test]
    fn localisation_reproduces_the_quintic_manoeuvre() {
        // The quintic program's IPD torque, projected on 8 terms, flies (10a) -> (10b) within 0.5°:
        // the inverse-dynamics torque is a smooth, nearly polynomial curve on [0, t_k] that 17 basis
        // functions fit to a few percent of its peak (a wrong basis sign or frame misses by tens of degrees).
        let ev = FourierEvaluator::new(&problem()).unwrap();
        let e = ev.evaluate(&ev.localise(8)).unwrap();
        assert!(e.phi_rad.to_degrees() < 0.5, "{e:?}");
        assert!(
            (e.energy_nms / ev.reference_energy_nms() - 1.0).abs() < 0.05,
            "{e:?}"
        );
        // Zero torque leaves the satellite near (10a), 119.2° from the target (gravity gradient turns it
        // by a few degrees in 300 s: 3ω₀²ΔJ/J ≈ 3e-6 rad/s² for ~t²/2), with no energy spent.
        let z = ev.evaluate(&[0.0; 9]).unwrap();
        assert!(
            z.phi_rad.to_degrees() > 110.0 && z.energy_nms == 0.0,
            "{z:?}"
        );
    }

    #[test]
    fn invalid_inputs_named() {
        let mut p = problem();
        p.duration_s = 0.0;
        let e = FourierEvaluator::new(&p).err().unwrap();
        assert!(e.to_string().contains("duration_s"), "{e}");
        let mut p = problem();
        p.max_torque_nm = f64::NAN;
        assert!(
            FourierEvaluator::new(&p)
                .err()
                .unwrap()
                .to_string()
                .contains("max_torque_nm")
        );
        let cfg = FourierOptConfig {
            m_start: 0,
            ..FourierOptConfig::default()
        };
        let e = optimize(&problem(), &cfg, |_| true).unwrap_err();
        assert!(e.to_string().contains("m_start"), "{e}");
        let ev = FourierEvaluator::new(&problem()).unwrap();
        assert!(ev.evaluate(&[0.0; 4]).is_none());
        let nan = ev.evaluate(&[f64::NAN; 9]).unwrap();
        assert!(nan.cost.is_infinite());
    }
}
