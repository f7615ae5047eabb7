//! Seed A's identification study on a simulated run (DIGEST A.13, SamSat-QB50, Part E claim 11): the
//! identification set-up of a box scenario, the truth of its log, and one identification scored against
//! truth. The Monte Carlo over noise realisations (`scripts/seed_a_identification.sh`) and the
//! validation test call these.

use super::identification::{
    self, IdentConfig, IdentError, IdentResult, N_PARAMS, Observables, group_errors, truth_params,
};
use crate::log::Telemetry;
use crate::scenario::{AeroModel, Scenario};

/// The identification set-up of a box scenario: its design geometry, drag coefficient and `J_x` (the
/// on-board design values), the sensors' standard deviations (the gyro's per logged sample), and the
/// admissible box of `b`: rates within ±0.5°/s, every angle, `P` within a factor 2 of the design,
/// `K_x` from 0 to 3 times the design and lateral `K` within ±20 % of the design `|K_x|`.
pub fn config_for(sc: &Scenario, observables: Observables) -> Result<IdentConfig, IdentError> {
    let dims = match (sc.spacecraft.aero, sc.spacecraft.box_dims_m) {
        (AeroModel::Box, Some(d)) => d,
        _ => {
            return Err(IdentError::Config {
                field: "spacecraft.aero",
                value: f64::NAN,
                allowed: "\"box\" with box_dims_m (the identified model is seed A's box)",
            });
        }
    };
    let j = sc.spacecraft.inertia_kgm2;
    let c0 = sc.spacecraft.drag_coefficient;
    let mut cfg = IdentConfig::new(
        dims,
        c0,
        j[0],
        sc.sensors.mag_noise_t,
        0.5f64.to_radians(),
        1.0,
    );
    cfg.observables = observables;
    let dt = 1.0 / sc.fsw.rate_hz;
    cfg.sigma_gyro_rad_s = sc.sensors.gyro_arw_rad_sqrt_s / dt.sqrt();
    let (p1, p2) = (j[1] / j[0], j[2] / j[0]);
    cfg.bounds[6] = (0.5 * p1, 2.0 * p1);
    cfg.bounds[7] = (0.5 * p2, 2.0 * p2);
    let kx = c0 * dims[1] * dims[2] * sc.spacecraft.cop_offset_b_m[0] / j[0];
    let (lo, hi) = if kx < 0.0 {
        (3.0 * kx, 0.0)
    } else {
        (0.0, 3.0 * kx.max(1e-6))
    };
    cfg.bounds[8] = (lo, hi);
    let lat = 0.2 * kx.abs().max(1e-6);
    cfg.bounds[9] = (-lat, lat);
    cfg.bounds[10] = (-lat, lat);
    Ok(cfg)
}

/// The truth `b` of a scenario's log (the truth inertia when it differs from the design).
pub fn truth_for(sc: &Scenario, tel: &Telemetry) -> Result<[f64; N_PARAMS], IdentError> {
    let dims = sc.spacecraft.box_dims_m.unwrap_or([1.0; 3]);
    truth_params(
        tel,
        sc.spacecraft
            .truth_inertia_kgm2
            .unwrap_or(sc.spacecraft.inertia_kgm2),
        sc.spacecraft.drag_coefficient,
        dims[1] * dims[2],
        sc.spacecraft.cop_offset_b_m,
    )
}

/// One identification scored against truth.
#[derive(Debug, Clone, PartialEq)]
pub struct Scored {
    /// The identification.
    pub result: IdentResult,
    /// The truth `b`.
    pub truth: [f64; N_PARAMS],
    /// Relative errors of `W, U, P, K` (`‖Δ‖/‖truth‖`).
    pub group_errors: [f64; 4],
    /// True static margin, m.
    pub static_margin_truth_m: f64,
    /// Relative error of the static margin.
    pub static_margin_error: f64,
    /// Relative 1σ of the static margin from the covariance.
    pub static_margin_rel_sigma: f64,
    /// Wall time of the identification, s.
    pub wall_s: f64,
}

/// Identifies `b` from `tel` with `cfg` and scores it against `truth`.
pub fn identify_scored(
    tel: &Telemetry,
    cfg: &IdentConfig,
    truth: &[f64; N_PARAMS],
) -> Result<Scored, IdentError> {
    let t0 = std::time::Instant::now();
    let result = identification::identify(tel, cfg)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let l_true = cfg.static_margin_m(truth);
    Ok(Scored {
        group_errors: group_errors(&result.estimate, truth),
        static_margin_truth_m: l_true,
        static_margin_error: (result.static_margin_m - l_true).abs() / l_true.abs(),
        static_margin_rel_sigma: result.static_margin_sigma_m / l_true.abs(),
        truth: *truth,
        result,
        wall_s,
    })
}
