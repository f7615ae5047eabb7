//! A complete, valid parameter set of the flight cycle for a 3U CubeSat, used by doctests, the firmware
//! probe and as a starting point; the default parameter table ([`crate::params::ParamTable::DEFAULT`])
//! builds the same set (tested below). Built directly, it links no table code into a flight image that
//! needs no ground-patchable parameters.

use super::{FswParams, SunPointingLaw};
use crate::Real;
use crate::actuation::dipole::DipoleConfig;
use crate::actuation::rod_monitor::RodMonitorConfig;
use crate::control::bdot;
use crate::control::quaternion_feedback::{self, TrackingConfig};
use crate::control::safe_sun_spin::{self, SafeSunSpinConfig, SafeSunSpinParams};
use crate::error::ConfigError;
use crate::estimation::gyro_monitor::{GyroMonitorConfig, GyroMonitorParams};
use crate::estimation::mag_monitor::MagMonitorConfig;
use crate::estimation::mekf::{self, MekfConfig};
use crate::estimation::triad::TriadConfig;
use crate::modes::{ModeConfig, ModeParams};
use nalgebra::Vector3;

/// A complete, valid parameter set for a 3U CubeSat (3 kg, 0.1×0.1×0.3 m, J = diag(0.005, 0.025,
/// 0.025) kg·m², 0.2 A·m² rods, 10 Hz), used by doctests, the firmware probe and as a starting point.
///
/// ```
/// let p = adcs_core::app::example_params::<f64>().unwrap();
/// assert!(adcs_core::app::FswConfig::new(p).is_ok());
/// ```
pub fn example_params<T: Real>() -> Result<FswParams<T>, ConfigError> {
    let l = T::lit;
    let dt = l(0.1);
    let j = Vector3::new(l(0.005), l(0.025), l(0.025));
    let alloc = DipoleConfig::new(Vector3::new(l(0.2), l(0.2), l(0.2)), l(1e-6))?;
    let mekf = MekfConfig::new(mekf::MekfParams {
        dt_s: dt,
        arw_rad_sqrt_s: l(4.4e-5),
        rrw_rad_s_sqrt_s: l(1e-6),
        p0_att_rad: l(0.5),
        p0_bias_rad_s: l(0.01),
        gate_nis: l(13.8),
        max_cov_trace: l(10.0),
        max_bias_rad_s: l(0.05),
        gyro_range_rad_s: l(5.0),
        max_consecutive_rejections: 5,
    })?;
    let orbit_rate = l(1.1e-3);
    let gain = bdot::avanzini_giulietti_gain(orbit_rate, l(1.0), l(0.005))?;
    let bdot_cfg =
        bdot::BdotConfig::new(gain, alloc, bdot::DifferentiatorConfig::new(dt, l(1.0), 3)?)?;
    let spin = SafeSunSpinConfig::new(SafeSunSpinParams {
        inertia_diag_kgm2: j,
        spin_axis: safe_sun_spin::Axis::Z,
        spin_rate_rad_s: l(0.035),
        k_n_per_s: l(5e-3),
        k_p_per_s: l(2e-3),
        alloc,
    })?;
    let modes = ModeConfig::new(ModeParams {
        dt_s: dt,
        exit_rate_rad_s: l(0.0175),
        enter_rate_rad_s: l(0.05),
        calm_s: l(60.0),
        tumble_s: l(30.0),
        acquire_angle_rad: l(0.35),
        lost_angle_rad: l(0.6),
        acquire_s: l(60.0),
        fault_s: l(5.0),
        recover_s: l(600.0),
    })?
    .with_pointing_axis(Vector3::z())?;
    let inertia = nalgebra::Matrix3::from_diagonal(&j);
    let gains = quaternion_feedback::PdGains::design(
        &j,
        &Vector3::repeat(l(0.05)),
        &Vector3::repeat(l(0.9)),
    )?;
    let tracking =
        TrackingConfig::new(inertia, gains, Vector3::new(l(1e-5), l(1e-5), l(1e-5)), dt)?;
    Ok(FswParams {
        dt_s: dt,
        mekf,
        triad: TriadConfig::new(l(0.1), l(1e-12))?,
        mag_sigma_rad: l(0.01),
        sun_sigma_rad: l(0.02),
        modes,
        bdot: bdot_cfg,
        spin,
        sun_pointing_law: SunPointingLaw::Spin,
        seed_b: None,
        tracking,
        dipole: alloc,
        replan: None,
        igrf_degree: 10,
        igrf_period_steps: 10,
        // 2 A·m² per A rods (0.1 A at the 0.2 A·m² limit): a 5 mA floor, 10 % gain tolerance, 1 s.
        rod_monitor: Some(RodMonitorConfig::new(
            Vector3::new(l(2.0), l(2.0), l(2.0)),
            l(5e-3),
            l(0.1),
            10,
        )?),
        // 2 µT + 10 % of |B| (noise, IGRF degree 10, calibration scale), 3 s; frozen for 5 s.
        mag_monitor: Some(MagMonitorConfig::new(l(2e-6), l(0.1), 30, 50)?),
        // Witness low-passed at 0.05 (2 s), 0.06 rad/s + 25 %, 5 s; frozen for 5 s.
        gyro_monitor: Some(GyroMonitorConfig::new(GyroMonitorParams {
            dt_s: dt,
            min_field_t: l(1e-6),
            smoothing: l(0.05),
            abs_tol_rad_s: l(0.06),
            rel_tol: l(0.25),
            persistence_cycles: 50,
            frozen_cycles: 50,
        })?),
        mag_align_q_bs: None,
        gyro_align_q_bs: None,
        sun_align_q_bs: None,
        rod_scale: Vector3::new(l(1.0), l(1.0), l(1.0)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_parameter_table_builds_these_parameters() {
        // The flight image is configured by this direct construction (no table code at boot); the
        // ground's table must give the same cycle, value for value.
        let direct = example_params::<f64>().unwrap();
        let table = crate::params::ParamTable::DEFAULT
            .fsw_params::<f64>()
            .unwrap();
        assert_eq!(format!("{direct:?}"), format!("{table:?}"));
        // In f32 the B-dot gain is derived in f64 by the table and in f32 here: they may differ in
        // the last bit, nothing else may.
        let direct = example_params::<f32>().unwrap();
        let mut table = crate::params::ParamTable::DEFAULT
            .fsw_params::<f32>()
            .unwrap();
        let (g_direct, g_table) = (direct.bdot.gain_nms(), table.bdot.gain_nms());
        assert!(
            (g_direct - g_table).abs() <= 2.0 * f32::EPSILON * g_direct,
            "{g_direct} {g_table}"
        );
        table.bdot = direct.bdot;
        assert_eq!(format!("{direct:?}"), format!("{table:?}"));
    }
}
