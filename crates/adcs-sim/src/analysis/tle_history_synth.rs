//! A synthetic element history for the TLE-history estimator (DIGEST A.9): a decaying orbit with drag
//! applied to the orbit ([`crate::orbit::propagator`], DOP853), flown in phases of different ballistic
//! coefficient (e.g. stabilised, then tumbling), sampled as mean elements.
//!
//! Gravity is the point mass, so the mean elements are the osculating ones averaged over one revolution
//! (drag is the only perturbation; its periodic part averages out); the sample epoch is the middle of the
//! averaging revolution. The atmosphere co-rotates with the Earth (GCRF taken as inertial).

use super::tle_history::{ElementSample, MU_WGS72_M3_S2};
use crate::environment::atmosphere::Atmosphere;
use crate::orbit::integrator::Dop853;
use crate::orbit::kepler::KeplerElements;
use crate::orbit::propagator::{Drag, ForceModel, Gravity, OrbitPropagator};
use crate::time::Epoch;
use adcs_core::ConfigError;
use adcs_core::error::check;
use std::sync::Arc;

/// A flight phase: its duration and ballistic coefficient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase {
    /// Duration (s).
    pub duration_s: f64,
    /// Ballistic coefficient `m/(C_D A)` (kg/m²).
    pub ballistic_kg_m2: f64,
}

/// Mean elements every `sample_s` over the phases, from a circular orbit at `altitude_m` (above the
/// 6 378 136.3 m sphere) and inclination `inclination_rad`, starting at `epoch0`.
///
/// # Errors
/// A non-positive duration, ballistic coefficient, altitude or sample interval (named), or a failed
/// integration (`"phases"`).
pub fn synthetic_history(
    epoch0: Epoch,
    altitude_m: f64,
    inclination_rad: f64,
    phases: &[Phase],
    sample_s: f64,
    atmosphere: Arc<dyn Atmosphere>,
) -> Result<Vec<ElementSample>, ConfigError> {
    check::positive(altitude_m, "altitude_m")?;
    check::finite(inclination_rad, "inclination_rad")?;
    check::positive(sample_s, "sample_s")?;
    if phases.is_empty() {
        return Err(ConfigError::OutOfRange {
            field: "phases",
            allowed: "at least one phase",
        });
    }
    for p in phases {
        check::positive(p.duration_s, "phases.duration_s")?;
        check::positive(p.ballistic_kg_m2, "phases.ballistic_kg_m2")?;
    }
    let mu = crate::orbit::MU_EARTH_M3_S2;
    let el = KeplerElements {
        a_m: crate::orbit::R_EARTH_M + altitude_m,
        e: 0.0,
        i_rad: inclination_rad,
        raan_rad: 0.3,
        argp_rad: 0.0,
        nu_rad: 0.0,
    };
    let (mut r, mut v) = el.to_state(mu);
    let cfg = Dop853 {
        rtol: 1e-11,
        atol: 1e-6,
        ..Dop853::default()
    };
    let force = |b: f64| ForceModel {
        gravity: Gravity::PointMass,
        drag: Some(Drag {
            ballistic_kg_m2: b,
            atmosphere: atmosphere.clone(),
        }),
        ..ForceModel::j2()
    };
    let mut out = Vec::new();
    let mut t_phase0 = 0.0;
    let fail = |_| ConfigError::Inconsistent("phases: the orbit integration failed (re-entry?)");
    for ph in phases {
        let epoch = epoch0.add_seconds(t_phase0);
        let mut prop = OrbitPropagator::new(force(ph.ballistic_kg_m2), epoch, r, v);
        let mut t = 0.0;
        while t + sample_s <= ph.duration_s + 1e-6 {
            // Average the osculating elements over one revolution starting here.
            let period = core::f64::consts::TAU * ((prop.r_i_m().norm()).powi(3) / mu).sqrt();
            let mut avg = prop.clone();
            let m = 64;
            let mut a_sum = 0.0;
            let mut mid = None;
            for k in 0..m {
                let tk = t + (k as f64 + 0.5) * period / m as f64;
                avg.propagate_dop853(tk, &cfg).map_err(fail)?;
                let (ri, vi) = (avg.r_i_m(), avg.v_i_m_s());
                let energy = 0.5 * vi.norm_squared() - mu / ri.norm();
                a_sum += -mu / (2.0 * energy);
                if k == m / 2 {
                    mid = Some((tk, ri, vi));
                }
            }
            let a = a_sum / m as f64;
            let (tm, rm, vm) = mid.ok_or(ConfigError::Inconsistent("phases"))?;
            let kel = KeplerElements::from_state(&rm, &vm, mu)
                .ok_or(ConfigError::Inconsistent("phases: degenerate orbit"))?;
            // Circular orbit: argument of perigee 0, mean anomaly = argument of latitude. Mean motion with
            // the estimator's μ so that its semi-major axis is this average.
            out.push(ElementSample {
                epoch: epoch.add_seconds(tm),
                mean_motion_rad_s: (MU_WGS72_M3_S2 / a.powi(3)).sqrt(),
                eccentricity: kel.e,
                inclination_rad: kel.i_rad,
                raan_rad: kel.raan_rad,
                argp_rad: 0.0,
                mean_anomaly_rad: kel.argp_rad + kel.nu_rad,
                bstar_per_er: None,
            });
            t += sample_s;
            prop.propagate_dop853(t.min(ph.duration_s), &cfg)
                .map_err(fail)?;
        }
        prop.propagate_dop853(ph.duration_s, &cfg).map_err(fail)?;
        r = prop.r_i_m();
        v = prop.v_i_m_s();
        t_phase0 += ph.duration_s;
    }
    Ok(out)
}
