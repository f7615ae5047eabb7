//! From the parameter table to the flight cycle's validated sub-configurations ([`FswParams`]).
//!
//! * One cycle period: `cycle_dt_s` is the step period of every law that has one.
//! * Times in seconds become whole cycles once, here: `⌈t/dt − 1e-6⌉` (a time that is a whole number of
//!   cycles up to rounding gives that number; anything longer is rounded up, so a persistence is never
//!   shorter than stated), then limited to what each monitor accepts. The mode manager converts its own
//!   times with the same rounding up.
//! * Quaternions (alignments, target) are unit to 1e-3 and renormalised; an identity alignment is no
//!   rotation at all (the samples pass bit for bit).
//! * Each value is converted to the flight scalar once, in one place, before the sub-configurations
//!   are built (their range checks then run in `T`, on the FPU for `f32`).
//! * The derived numbers (seed B's `λ = I1/I3`, `μ = (I2 − I3)/I1`, the rod limits times their scale
//!   factors) are formed in `f64` from the table and converted once to the flight scalar.

use super::{COUNT, P, ParamTable, Refusal};
use crate::Real;
use crate::actuation::dipole::DipoleConfig;
use crate::actuation::rod_monitor::RodMonitorConfig;
use crate::app::{FswConfig, FswParams, SunPointingLaw};
use crate::control::{bdot, quaternion_feedback, safe_sun_spin, sun_pointing_seed_b};
use crate::error::ConfigError;
use crate::estimation::gyro_monitor::{GyroMonitorConfig, GyroMonitorParams};
use crate::estimation::mag_monitor::MagMonitorConfig;
use crate::estimation::{mekf, triad::TriadConfig};
use crate::guidance::{inverse_dynamics::InverseDynamicsConfig, quintic::BoundaryState, replan};
use crate::modes::{ModeConfig, ModeParams};
use nalgebra::{ComplexField, Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Why a table does not configure the flight cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TableError {
    /// A parameter outside its kind or range.
    Param(Refusal),
    /// Individually valid parameters that a sub-configuration refuses (an inconsistency between them):
    /// the first parameter of that sub-configuration in the table, and its constructor's error.
    Config {
        /// First parameter id of the refusing part (e.g. `mekf_arw_rad_sqrt_s` for the estimator).
        part: P,
        /// The constructor's error (naming its field and range).
        source: ConfigError,
    },
}

impl core::fmt::Display for TableError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Param(r) => r.fmt(f),
            Self::Config { part, source } => {
                let name = super::INFO.get(*part as usize).map_or("?", |i| i.name);
                write!(
                    f,
                    "parameters from `{name}` (id {}): {source}",
                    *part as u16
                )
            }
        }
    }
}

fn at(part: P) -> impl Fn(ConfigError) -> TableError {
    move |source| TableError::Config { part, source }
}

/// Whole cycles of `t_s` at `dt_s` (`⌈t/dt − 1e-6⌉`), limited to `[min, 10000]`.
pub(super) fn cycles(t_s: f64, dt_s: f64, min: u16) -> u16 {
    let n = ComplexField::ceil(t_s / dt_s - 1e-6);
    if n >= 10_000.0 {
        10_000
    } else if n >= f64::from(min) {
        // Whole and within [min, 10000]: the cast is exact.
        n as u16
    } else {
        min
    }
}

impl ParamTable {
    fn v(&self, p: P) -> f64 {
        self.get_p(p)
    }

    fn v3(&self, x: P) -> [f64; 3] {
        let i = x as u16;
        let g = |k: u16| self.get(i.saturating_add(k)).unwrap_or(0.0);
        [g(0), g(1), g(2)]
    }

    /// Every value in the flight scalar, converted once (one rounding each, as `T::lit` of the value).
    #[inline(never)]
    fn in_scalar<T: Real>(&self) -> [T; COUNT] {
        let mut out = [T::zero(); COUNT];
        for (o, v) in out.iter_mut().zip(self.values().iter()) {
            *o = T::lit(*v);
        }
        out
    }

    /// A count, flag or choice as an integer (checked whole and within `[0, 1e5]` by `validate`, so
    /// the cast is exact).
    #[inline(never)]
    fn count(&self, p: P) -> u32 {
        self.v(p) as u32
    }

    /// The unit quaternion at `w` (w, x, y, z following), unit to 1e-3 and renormalised.
    fn quat<T: Real>(&self, w: P) -> Result<UnitQuaternion<T>, TableError> {
        let i = w as u16;
        let g = |k: u16| self.get(i.saturating_add(k)).unwrap_or(0.0);
        let q = Quaternion::new(g(0), g(1), g(2), g(3));
        if (q.norm_squared() - 1.0).abs() > 2e-3 {
            return Err(TableError::Config {
                part: w,
                source: ConfigError::OutOfRange {
                    field: "quaternion",
                    allowed: "unit to 1e-3",
                },
            });
        }
        let l = T::lit;
        crate::math::quat::from_wxyz(l(q.w), l(q.i), l(q.j), l(q.k)).ok_or(TableError::Config {
            part: w,
            source: ConfigError::NonFinite("quaternion"),
        })
    }

    /// An alignment: `None` for the identity (the samples pass untouched).
    fn alignment<T: Real>(&self, w: P) -> Result<Option<UnitQuaternion<T>>, TableError> {
        let i = w as u16;
        let g = |k: u16| self.get(i.saturating_add(k)).unwrap_or(0.0);
        if (g(0), g(1), g(2), g(3)) == (1.0, 0.0, 0.0, 0.0) {
            return Ok(None);
        }
        self.quat(w).map(Some)
    }

    fn flag(&self, p: P) -> bool {
        self.count(p) != 0
    }

    /// The flight cycle's sub-configurations in the flight scalar `T`, every parameter checked first.
    pub fn fsw_params<T: Real>(&self) -> Result<FswParams<T>, TableError> {
        self.validate().map_err(TableError::Param)?;
        let l = T::lit;
        // The values in `T`; the arithmetic between parameters (the rod limits times their scale factors,
        // seed B's ratios of inertias, the cycle counts) stays in `f64` with one rounding of its result.
        let vals = self.in_scalar::<T>();
        let x = |p: P| vals.get(p as usize).copied().unwrap_or_else(T::zero);
        let x3 = |p: P| {
            let i = p as usize;
            let g = |k: usize| {
                vals.get(i.saturating_add(k))
                    .copied()
                    .unwrap_or_else(T::zero)
            };
            Vector3::new(g(0), g(1), g(2))
        };
        let dt = self.v(P::CycleDtS);
        let dt_t = x(P::CycleDtS);
        let j = self.v3(P::InertiaXKgm2);
        let jv = x3(P::InertiaXKgm2);
        let inertia = Matrix3::from_diagonal(&jv);
        let scale = self.v3(P::RodScaleX);
        let max_m = self.v3(P::RodMaxDipoleXAm2);
        // The laws allocate the dipole the rods make: each commanded limit times its scale factor.
        let made = Vector3::new(
            l(max_m[0] * scale[0]),
            l(max_m[1] * scale[1]),
            l(max_m[2] * scale[2]),
        );
        let alloc =
            DipoleConfig::new(made, x(P::DipoleMinFieldT)).map_err(at(P::RodMaxDipoleXAm2))?;
        let mekf = mekf::MekfConfig::new(mekf::MekfParams {
            dt_s: dt_t,
            arw_rad_sqrt_s: x(P::MekfArwRadSqrtS),
            rrw_rad_s_sqrt_s: x(P::MekfRrwRadSSqrtS),
            p0_att_rad: x(P::MekfP0AttRad),
            p0_bias_rad_s: x(P::MekfP0BiasRadS),
            gate_nis: x(P::MekfGateNis),
            max_cov_trace: x(P::MekfMaxCovTrace),
            max_bias_rad_s: x(P::MekfMaxBiasRadS),
            gyro_range_rad_s: x(P::GyroRangeRadS),
            // A checked count in [1, 255].
            max_consecutive_rejections: self
                .count(P::MekfMaxConsecutiveRejections)
                .try_into()
                .unwrap_or(u8::MAX),
        })
        .map_err(at(P::MekfArwRadSqrtS))?;
        let diff = bdot::DifferentiatorConfig::new(
            dt_t,
            x(P::BdotFilterTauS),
            self.count(P::BdotMaxGapSamples),
        )
        .map_err(at(P::BdotFilterTauS))?;
        let bdot_cfg =
            bdot::BdotConfig::new(x(P::BdotGainNms), alloc, diff).map_err(at(P::BdotGainNms))?;
        let axis = match self.count(P::SpinAxis) {
            0 => safe_sun_spin::Axis::X,
            1 => safe_sun_spin::Axis::Y,
            _ => safe_sun_spin::Axis::Z,
        };
        let spin = safe_sun_spin::SafeSunSpinConfig::new(safe_sun_spin::SafeSunSpinParams {
            inertia_diag_kgm2: jv,
            spin_axis: axis,
            spin_rate_rad_s: x(P::SpinRateRadS),
            k_n_per_s: x(P::SpinKnPerS),
            k_p_per_s: x(P::SpinKpPerS),
            alloc,
        })
        .map_err(at(P::SpinAxis))?;
        let (law, seed_b) = match self.count(P::SunPointingLaw) {
            0 => (SunPointingLaw::Spin, None),
            k => {
                let which = if k == 1 {
                    sun_pointing_seed_b::SeedBLaw::Law9
                } else {
                    sun_pointing_seed_b::SeedBLaw::Law10
                };
                // Seed B's λ = I1/I3, μ = (I2 − I3)/I1.
                let c = sun_pointing_seed_b::SunPointingConfig::new(
                    sun_pointing_seed_b::SunPointingParams {
                        lambda: l(j[0] / j[2]),
                        mu: l((j[1] - j[2]) / j[0]),
                        xi_per_s: x(P::SeedBXiPerS),
                        i1_kgm2: l(j[0]),
                        law: which,
                        alloc,
                    },
                )
                .map_err(at(P::SunPointingLaw))?;
                (SunPointingLaw::SeedB, Some(c))
            }
        };
        let modes = ModeConfig::new(ModeParams {
            dt_s: dt_t,
            exit_rate_rad_s: x(P::DetumbleExitRadS),
            enter_rate_rad_s: x(P::DetumbleEnterRadS),
            calm_s: x(P::DetumbleCalmS),
            tumble_s: x(P::TumbleS),
            acquire_angle_rad: x(P::SunAcquireAngleRad),
            lost_angle_rad: x(P::SunLostAngleRad),
            acquire_s: x(P::SunAcquireS),
            fault_s: x(P::FaultS),
            recover_s: x(P::SafeRecoverS),
        })
        .and_then(|m| m.with_pointing_axis(x3(P::PointingAxisBX)))
        .map_err(at(P::DetumbleExitRadS))?;
        let gains = quaternion_feedback::PdGains::design(
            &jv,
            &Vector3::repeat(x(P::TrackingOmegaNRadS)),
            &Vector3::repeat(x(P::TrackingZeta)),
        )
        .map_err(at(P::TrackingOmegaNRadS))?;
        let tracking = quaternion_feedback::TrackingConfig::new(
            inertia,
            gains,
            x3(P::TrackingMaxTorqueXNm),
            dt_t,
        )
        .map_err(at(P::TrackingOmegaNRadS))?;
        let replan = if self.flag(P::ReplanEnabled) {
            let lim = x3(P::TorqueLimitXNm);
            let hold_gains = quaternion_feedback::PdGains::design(
                &jv,
                &Vector3::repeat(x(P::HoldOmegaNRadS)),
                &Vector3::repeat(x(P::HoldZeta)),
            )
            .map_err(at(P::HoldOmegaNRadS))?;
            let hold = quaternion_feedback::TrackingConfig::new(inertia, hold_gains, lim, dt_t)
                .map_err(at(P::HoldOmegaNRadS))?;
            let variant = if self.count(P::ReplanVariant) == 1 {
                replan::ReplanVariant::AbsoluteTime
            } else {
                replan::ReplanVariant::LocalTime
            };
            Some(
                replan::ReplanConfig::new(replan::ReplanParams {
                    variant,
                    start_acceleration: replan::StartAcceleration::PreviousProgram,
                    n_skv: self.count(P::ReplanNSkv),
                    duration_s: x(P::ReplanDurationS),
                    dt_s: dt_t,
                    target: BoundaryState::at_rest(self.quat(P::ReplanTargetQobW)?),
                    handover_remaining_s: x(P::ReplanHandoverS),
                    dynamics: InverseDynamicsConfig::new(jv, x(P::OrbitRateRadS))
                        .map_err(at(P::InertiaXKgm2))?,
                    hold,
                    max_torque_b_nm: lim,
                })
                .map_err(at(P::ReplanNSkv))?,
            )
        } else {
            None
        };
        let rod_monitor = if self.flag(P::RodMonitorEnabled) {
            Some(
                RodMonitorConfig::new(
                    x3(P::RodXAm2PerA),
                    x(P::RodMonitorAbsTolA),
                    x(P::RodMonitorRelTol),
                    cycles(self.v(P::RodMonitorPersistenceS), dt, 1),
                )
                .map_err(at(P::RodMonitorEnabled))?,
            )
        } else {
            None
        };
        let mag_monitor = if self.flag(P::MagMonitorEnabled) {
            Some(
                MagMonitorConfig::new(
                    x(P::MagMonitorAbsTolT),
                    x(P::MagMonitorRelTol),
                    cycles(self.v(P::MagMonitorPersistenceS), dt, 1),
                    cycles(self.v(P::MagMonitorFrozenS), dt, 2),
                )
                .map_err(at(P::MagMonitorEnabled))?,
            )
        } else {
            None
        };
        let gyro_monitor = if self.flag(P::GyroMonitorEnabled) {
            Some(
                GyroMonitorConfig::new(GyroMonitorParams {
                    dt_s: dt_t,
                    min_field_t: x(P::GyroMonitorMinFieldT),
                    smoothing: x(P::GyroMonitorSmoothing),
                    abs_tol_rad_s: x(P::GyroMonitorAbsTolRadS),
                    rel_tol: x(P::GyroMonitorRelTol),
                    persistence_cycles: cycles(self.v(P::GyroMonitorPersistenceS), dt, 1),
                    frozen_cycles: cycles(self.v(P::GyroMonitorFrozenS), dt, 2),
                })
                .map_err(at(P::GyroMonitorEnabled))?,
            )
        } else {
            None
        };
        Ok(FswParams {
            dt_s: dt_t,
            mekf,
            triad: TriadConfig::new(x(P::TriadMinSeparationRad), x(P::TriadMinNorm))
                .map_err(at(P::TriadMinSeparationRad))?,
            mag_sigma_rad: x(P::MagSigmaRad),
            sun_sigma_rad: x(P::SunSigmaRad),
            modes,
            bdot: bdot_cfg,
            spin,
            sun_pointing_law: law,
            seed_b,
            tracking,
            dipole: alloc,
            replan,
            igrf_degree: self.count(P::IgrfDegree) as usize,
            igrf_period_steps: u32::from(cycles(self.v(P::IgrfPeriodS), dt, 1)),
            rod_monitor,
            mag_monitor,
            gyro_monitor,
            mag_align_q_bs: self.alignment(P::MagAlignQbsW)?,
            gyro_align_q_bs: self.alignment(P::GyroAlignQbsW)?,
            sun_align_q_bs: self.alignment(P::SunAlignQbsW)?,
            rod_scale: x3(P::RodScaleX),
        })
    }

    /// The validated configuration of the flight cycle ([`ParamTable::fsw_params`], then
    /// [`FswConfig::new`]'s checks across sub-configurations).
    pub fn fsw_config<T: Real>(&self) -> Result<FswConfig<T>, TableError> {
        FswConfig::new(self.fsw_params()?).map_err(at(P::CycleDtS))
    }
}
