//! The six-day run revolution by revolution (DIGEST B.7, claims 26 and 27): the run's state at each
//! ascending node, the periodic solution of (2′), (11) started from it, and its distance from the run
//! over the revolution.
//!
//! The run is [`crate::run::run`] of a scenario (perfect knowledge, law (9) or (10)) with its time series
//! kept (attitude and rate at the log rate). The series has no orbit, so the node passages are found on
//! an independent propagation of the scenario's initial orbit with the same point-mass + J2 model
//! ([`crate::orbit::propagator::OrbitPropagator`], DOP853): the ascending node is the upward crossing of
//! the true-of-date equator (the Greenwich `y₃ = 0` plane), located to 1e-6 s by the secant method.
//! Attitude and rate at the node are interpolated in the series (spherical linear / linear; the series is
//! at 10 s and the rates are ~1e-4 rad/s, so the interpolation error is ~1e-7 rad, far below the shooting's
//! correction).
//!
//! Draconic period: the time between successive nodes of that propagation; Keplerian period: `T` of the
//! ellipse of the state at the node.

use super::frozen_system::{FrozenError, FrozenRevolution, SeedBConfig};
use super::monodromy::propagate;
use super::shooting::{PeriodicOrbit, ShootingConfig, ShootingError, shoot};
use crate::frames::{EarthRotationModel, dcm_ecef_from_gcrf};
use crate::orbit::integrator::{Dop853, IntegrationError};
use crate::orbit::propagator::{ForceModel, OrbitPropagator};
use crate::run::Series;
use crate::time::Epoch;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// An ascending node of the propagated orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Seconds after the run's epoch.
    pub t_s: f64,
    /// GCRF position, m.
    pub r_i_m: Vector3<f64>,
    /// GCRF velocity, m/s.
    pub v_i_m_s: Vector3<f64>,
}

/// Errors of the revolution analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunNodesError {
    /// The orbit propagation failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// The frozen system could not be built.
    #[error(transparent)]
    Frozen(#[from] FrozenError),
    /// The shooting failed.
    #[error("revolution at t = {t_s} s: {source}")]
    Shooting {
        /// Node time, s.
        t_s: f64,
        /// The failure.
        source: ShootingError,
    },
    /// The series does not cover the time asked.
    #[error("series does not cover t = {t_s} s")]
    OutsideSeries {
        /// Time, s.
        t_s: f64,
    },
}

fn z_tod(epoch0: &Epoch, t: f64, r: &Vector3<f64>) -> f64 {
    (dcm_ecef_from_gcrf(
        &epoch0.add_seconds(t),
        EarthRotationModel::PrecessionNutation,
    ) * r)
        .z
}

/// Ascending nodes in `(0, duration]` of the orbit starting at `(r0, v0)` at `epoch0`, plus `t = 0` if the
/// orbit starts at a node (|z| < 1 m, moving north).
///
/// # Errors
/// The propagation's failure.
pub fn ascending_nodes(
    epoch0: &Epoch,
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    duration_s: f64,
) -> Result<Vec<Node>, IntegrationError> {
    let cfg = Dop853 {
        rtol: 1e-12,
        atol: 1e-6,
        ..Dop853::default()
    };
    let mut p = OrbitPropagator::new(ForceModel::j2(), *epoch0, *r0, *v0);
    let mut out = Vec::new();
    if z_tod(epoch0, 0.0, r0).abs() < 1.0 && v0.z > 0.0 {
        out.push(Node {
            t_s: 0.0,
            r_i_m: *r0,
            v_i_m_s: *v0,
        });
    }
    let dt = 60.0;
    let mut z_prev = z_tod(epoch0, 0.0, r0);
    while p.t_s() + dt <= duration_s + 1e-9 {
        let before = p.clone();
        p.propagate_dop853(p.t_s() + dt, &cfg)?;
        let z = z_tod(epoch0, p.t_s(), &p.r_i_m());
        if z_prev < 0.0 && z >= 0.0 {
            // Secant on z(t) within the step.
            let (mut ta, mut za, mut tb, mut zb) = (before.t_s(), z_prev, p.t_s(), z);
            let mut q = before.clone();
            for _ in 0..30 {
                let tc = tb - zb * (tb - ta) / (zb - za);
                q = before.clone();
                q.propagate_dop853(tc, &cfg)?;
                let zc = z_tod(epoch0, tc, &q.r_i_m());
                (ta, za, tb, zb) = (tb, zb, tc, zc);
                if (tb - ta).abs() < 1e-6 {
                    break;
                }
            }
            out.push(Node {
                t_s: q.t_s(),
                r_i_m: q.r_i_m(),
                v_i_m_s: q.v_i_m_s(),
            });
        }
        z_prev = z;
    }
    Ok(out)
}

/// Attitude `q_ib` and rate `ω` of the series at `t` (spherical linear / linear interpolation).
///
/// # Errors
/// [`RunNodesError::OutsideSeries`].
pub fn series_state_at(
    s: &Series,
    t_s: f64,
) -> Result<(UnitQuaternion<f64>, Vector3<f64>), RunNodesError> {
    let n = s.t_s.len();
    if n < 2 || t_s < s.t_s[0] || t_s > s.t_s[n - 1] {
        return Err(RunNodesError::OutsideSeries { t_s });
    }
    let k = s.t_s.partition_point(|&x| x <= t_s).clamp(1, n - 1) - 1;
    let f = (t_s - s.t_s[k]) / (s.t_s[k + 1] - s.t_s[k]);
    let q = |i: usize| {
        let a = s.q_ib[i];
        UnitQuaternion::new_normalize(Quaternion::new(a[0], a[1], a[2], a[3]))
    };
    let w = |i: usize| Vector3::from(s.omega_ib_b[i]);
    let qa = q(k);
    let qb = q(k + 1);
    let qi = qa.try_slerp(&qb, f, 1e-12).unwrap_or(qa);
    Ok((qi, w(k) * (1.0 - f) + w(k + 1) * f))
}

/// One revolution: its periodic solution and how it compares with the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Revolution {
    /// Node time, s after the run's epoch.
    pub t0_s: f64,
    /// Draconic period (to the next node), s.
    pub draconic_s: f64,
    /// Keplerian period `T`, s.
    pub kepler_s: f64,
    /// The periodic solution.
    pub orbit: PeriodicOrbit,
    /// Attitude distance between the run's state at the node and the periodic solution's `Q(t₀)`, rad.
    pub start_angle_rad: f64,
    /// Largest attitude angle between run and periodic solution over the revolution, rad.
    pub max_angle_rad: f64,
    /// Largest `|ω_run − ω_periodic|` over the revolution, rad/s.
    pub max_rate_diff_rad_s: f64,
    /// Largest `|ω_run|` over the revolution, rad/s (scale for the rate difference).
    pub max_rate_rad_s: f64,
    /// Largest attitude angle between the run and (2′) integrated from the run's own state at the node,
    /// rad: the error of the frozen model itself over one revolution, without the run's offset from the
    /// periodic solution.
    pub max_angle_model_rad: f64,
    /// ... and the largest rate difference of that comparison, rad/s.
    pub max_rate_diff_model_rad_s: f64,
}

/// Analyse the revolution starting at node `k` of `nodes` (needs node `k + 1` for its draconic period),
/// comparing at the series samples in `[t₀, t₀ + draconic)`.
///
/// # Errors
/// Any of [`RunNodesError`].
pub fn analyse_revolution(
    cfg: &SeedBConfig,
    epoch0: &Epoch,
    series: &Series,
    nodes: &[Node],
    k: usize,
    shooting: &ShootingConfig,
) -> Result<Revolution, RunNodesError> {
    let nd = nodes[k];
    let draconic_s = nodes[k + 1].t_s - nd.t_s;
    let epoch = epoch0.add_seconds(nd.t_s);
    let fr = FrozenRevolution::new(cfg, &epoch, &nd.r_i_m, &nd.v_i_m_s)?;
    let g = UnitQuaternion::from_matrix(&fr.g_from_i);
    let (q_ib, w) = series_state_at(series, nd.t_s)?;
    let q_gb = g * q_ib;
    let orbit = shoot(&fr, &q_gb, &w, shooting).map_err(|source| RunNodesError::Shooting {
        t_s: nd.t_s,
        source,
    })?;
    let start_angle_rad = q_gb.angle_to(&orbit.q0_gb);
    let (mut max_a, mut max_w, mut max_rate) = (0.0f64, 0.0f64, 0.0f64);
    let (mut max_am, mut max_wm) = (0.0f64, 0.0f64);
    let (mut q, mut wp, mut tau) = (orbit.q0_gb, orbit.omega0_b, 0.0);
    let (mut qm, mut wm) = (q_gb, w);
    let first = series.t_s.partition_point(|&x| x < nd.t_s);
    for i in first..series.t_s.len() {
        let ts = series.t_s[i];
        if ts >= nd.t_s + draconic_s {
            break;
        }
        let tau1 = ts - nd.t_s;
        (q, wp) = propagate(&fr, &q, &wp, tau, tau1)?;
        (qm, wm) = propagate(&fr, &qm, &wm, tau, tau1)?;
        tau = tau1;
        let a = series.q_ib[i];
        let qr = g * UnitQuaternion::new_normalize(Quaternion::new(a[0], a[1], a[2], a[3]));
        let wr = Vector3::from(series.omega_ib_b[i]);
        max_a = max_a.max(qr.angle_to(&q));
        max_w = max_w.max((wr - wp).norm());
        max_rate = max_rate.max(wr.norm());
        max_am = max_am.max(qr.angle_to(&qm));
        max_wm = max_wm.max((wr - wm).norm());
    }
    Ok(Revolution {
        t0_s: nd.t_s,
        draconic_s,
        kepler_s: fr.period_s,
        orbit,
        start_angle_rad,
        max_angle_rad: max_a,
        max_rate_diff_rad_s: max_w,
        max_rate_rad_s: max_rate,
        max_angle_model_rad: max_am,
        max_rate_diff_model_rad_s: max_wm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_interpolation_and_coverage() {
        let q1 = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.2);
        let s = Series {
            t_s: vec![0.0, 10.0],
            q_ib: vec![[1.0, 0.0, 0.0, 0.0], [q1.w, q1.i, q1.j, q1.k]],
            omega_ib_b: vec![[0.0, 0.0, 0.0], [0.0, 0.0, 2e-2]],
            ..Series::default()
        };
        let (q, w) = series_state_at(&s, 2.5).unwrap();
        // A constant rate about z: a quarter of the way is a quarter of the angle.
        assert!((q.angle() - 0.05).abs() < 1e-12 && (w.z - 5e-3).abs() < 1e-15);
        assert!(matches!(
            series_state_at(&s, 10.5),
            Err(RunNodesError::OutsideSeries { .. })
        ));
    }

    #[test]
    fn nodes_of_a_j2_orbit_are_one_draconic_period_apart() {
        let k = crate::analysis::families::seed_b_elements();
        let (r, v) = k.to_state(crate::orbit::MU_EARTH_M3_S2);
        let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
        let nodes = ascending_nodes(&e, &r, &v, 12_000.0).unwrap();
        assert!(nodes.len() >= 2);
        let p = nodes[1].t_s - nodes[0].t_s;
        // The Keplerian period is 5752.7 s; J2 shortens the draconic one by a few seconds.
        assert!(p > 5700.0 && p < 5752.7, "{p}");
        for n in &nodes {
            assert!(z_tod(&e, n.t_s, &n.r_i_m).abs() < 1e-2 && n.v_i_m_s.z > 0.0);
        }
    }
}
