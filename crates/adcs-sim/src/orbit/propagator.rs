//! Orbit propagator in GCRF with a configurable force model: point mass, J2, zonals to J6, or the
//! spherical-harmonic field (GGM03S to 20×20; seed B used 16×16), plus drag in an atmosphere co-rotating
//! with the Earth.
//!
//! The Earth orientation is an [`EarthFrame`]: precession–nutation frozen and refreshed every
//! [`EARTH_FRAME_REFRESH_S`] of simulated time, sidereal rotation evaluated at every derivative call (error
//! of the freeze ≤ 0.006″ over an hour). Zonal terms are evaluated in true-of-date axes (z = the true pole),
//! tesseral terms in Earth-fixed axes. RK4 steps ([`OrbitPropagator::step_rk4`]) for the closed loop;
//! DOP853 ([`OrbitPropagator::propagate_dop853`]) for reference runs.

use super::drag::{accel_drag, velocity_rel_atmosphere};
use super::gravity::{SphericalHarmonicField, accel_point_mass_j2, accel_zonal, ggm03s_zonals};
use super::integrator::{Dop853, IntegrationError, IntegrationStats, rk4_step};
use super::{J2, MU_EARTH_M3_S2, R_EARTH_M};
use crate::environment::atmosphere::Atmosphere;
use crate::frames::{EarthFrame, EarthRotationModel};
use crate::time::Epoch;
use nalgebra::{SVector, Vector3};
use std::sync::Arc;

/// Simulated time after which the frozen precession–nutation is recomputed (s).
pub const EARTH_FRAME_REFRESH_S: f64 = 3600.0;

/// Gravity model.
#[derive(Debug, Clone)]
pub enum Gravity {
    /// Central term only.
    PointMass,
    /// Central term + J2 (GGM03S value), the cheap closed-loop default.
    J2,
    /// Central term + zonals J2..=Jn (n ≤ 6) from GGM03S.
    Zonal(usize),
    /// Full spherical-harmonic field (includes the central term).
    Harmonics(Box<SphericalHarmonicField>),
}

/// Drag configuration.
#[derive(Clone)]
pub struct Drag {
    /// Ballistic coefficient m / (C_D A) (kg/m²).
    pub ballistic_kg_m2: f64,
    /// Density model.
    pub atmosphere: Arc<dyn Atmosphere>,
}

impl std::fmt::Debug for Drag {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Drag")
            .field("ballistic_kg_m2", &self.ballistic_kg_m2)
            .finish_non_exhaustive()
    }
}

/// Forces on the centre of mass.
#[derive(Debug, Clone)]
pub struct ForceModel {
    /// Gravity.
    pub gravity: Gravity,
    /// Drag, if any.
    pub drag: Option<Drag>,
    /// Inertial ↔ Earth-fixed model.
    pub earth_rotation: EarthRotationModel,
}

impl ForceModel {
    /// Point mass + J2, no drag.
    ///
    /// ```
    /// use adcs_sim::orbit::propagator::{ForceModel, Gravity};
    /// assert!(matches!(ForceModel::j2().gravity, Gravity::J2));
    /// ```
    pub fn j2() -> Self {
        Self {
            gravity: Gravity::J2,
            drag: None,
            earth_rotation: EarthRotationModel::PrecessionNutation,
        }
    }
}

/// An orbit state `(r, v)` in GCRF, advanced in time.
#[derive(Debug, Clone)]
pub struct OrbitPropagator {
    force: ForceModel,
    zonals: [f64; 7],
    epoch0: Epoch,
    earth: EarthFrame,
    earth_t_s: f64,
    t_s: f64,
    y: SVector<f64, 6>,
    h_next: Option<f64>,
}

fn pack(r: &Vector3<f64>, v: &Vector3<f64>) -> SVector<f64, 6> {
    SVector::<f64, 6>::new(r.x, r.y, r.z, v.x, v.y, v.z)
}

impl OrbitPropagator {
    /// Start at `epoch0` with GCRF position `r_i_m` and velocity `v_i_m_s`.
    ///
    /// ```
    /// use adcs_sim::orbit::propagator::{ForceModel, OrbitPropagator};
    /// use adcs_sim::time::Epoch;
    /// use nalgebra::Vector3;
    /// let mut p = OrbitPropagator::new(ForceModel::j2(), Epoch::from_utc(2013, 5, 5, 7, 13, 7.0),
    ///     Vector3::new(6.93e6, 0.0, 0.0), Vector3::new(0.0, 3.2e3, 6.8e3));
    /// for _ in 0..10 { p.step_rk4(1.0); }
    /// assert_eq!(p.t_s(), 10.0);
    /// ```
    pub fn new(
        force: ForceModel,
        epoch0: Epoch,
        r_i_m: Vector3<f64>,
        v_i_m_s: Vector3<f64>,
    ) -> Self {
        let earth = EarthFrame::new(&epoch0, force.earth_rotation);
        Self {
            force,
            zonals: ggm03s_zonals(),
            epoch0,
            earth,
            earth_t_s: 0.0,
            t_s: 0.0,
            y: pack(&r_i_m, &v_i_m_s),
            h_next: None,
        }
    }

    /// Seconds since the initial epoch.
    pub fn t_s(&self) -> f64 {
        self.t_s
    }

    /// Current epoch.
    pub fn epoch(&self) -> Epoch {
        self.epoch0.add_seconds(self.t_s)
    }

    /// GCRF position (m).
    pub fn r_i_m(&self) -> Vector3<f64> {
        Vector3::new(self.y[0], self.y[1], self.y[2])
    }

    /// GCRF velocity (m/s).
    pub fn v_i_m_s(&self) -> Vector3<f64> {
        Vector3::new(self.y[3], self.y[4], self.y[5])
    }

    /// The Earth orientation in use (frozen precession–nutation + sidereal rotation).
    pub fn earth_frame(&self) -> &EarthFrame {
        &self.earth
    }

    /// Earth-fixed ← GCRF matrix at the current time.
    pub fn ecef_from_gcrf(&self) -> nalgebra::Matrix3<f64> {
        self.earth
            .ecef_from_gcrf(self.epoch().seconds_since(&self.earth.epoch0))
    }

    fn refresh_earth(&mut self) {
        if (self.t_s - self.earth_t_s).abs() > EARTH_FRAME_REFRESH_S {
            self.earth = EarthFrame::new(&self.epoch(), self.force.earth_rotation);
            self.earth_t_s = self.t_s;
        }
    }

    /// Acceleration (m/s², GCRF) at time `t_s` after the initial epoch for a GCRF state. No allocation.
    pub fn accel_i(&self, t_s: f64, r_i: &Vector3<f64>, v_i: &Vector3<f64>) -> Vector3<f64> {
        accel_with(
            &self.force,
            &self.zonals,
            &self.earth,
            self.t_s_frame(t_s),
            &self.epoch0,
            t_s,
            r_i,
            v_i,
        )
    }

    fn t_s_frame(&self, t_s: f64) -> f64 {
        t_s - self.earth_t_s
    }

    /// One RK4 step of `dt_s` (the closed loop calls this once per step).
    pub fn step_rk4(&mut self, dt_s: f64) {
        self.refresh_earth();
        let (force, zonals, earth, epoch0, t_frame0) = (
            &self.force,
            &self.zonals,
            &self.earth,
            &self.epoch0,
            self.earth_t_s,
        );
        let mut f =
            |t: f64, y: &SVector<f64, 6>| deriv(force, zonals, earth, t - t_frame0, epoch0, t, y);
        self.y = rk4_step(&mut f, self.t_s, &self.y, dt_s);
        self.t_s += dt_s;
    }

    /// Propagate to `t_end_s` (seconds after the initial epoch) with DOP853, in chunks of at most
    /// [`EARTH_FRAME_REFRESH_S`] so the Earth frame is refreshed. Returns the accumulated statistics.
    pub fn propagate_dop853(
        &mut self,
        t_end_s: f64,
        cfg: &Dop853,
    ) -> Result<IntegrationStats, IntegrationError> {
        let mut total = IntegrationStats::default();
        while (t_end_s - self.t_s).abs() > 0.0 {
            self.refresh_earth();
            let dir = (t_end_s - self.t_s).signum();
            let t1 = if (t_end_s - self.t_s).abs() > EARTH_FRAME_REFRESH_S {
                self.t_s + dir * EARTH_FRAME_REFRESH_S
            } else {
                t_end_s
            };
            let (force, zonals, earth, epoch0, t_frame0) = (
                &self.force,
                &self.zonals,
                &self.earth,
                &self.epoch0,
                self.earth_t_s,
            );
            let mut f = |t: f64, y: &SVector<f64, 6>| {
                deriv(force, zonals, earth, t - t_frame0, epoch0, t, y)
            };
            let (y, s) = cfg.integrate(&mut f, self.t_s, &self.y, t1, self.h_next)?;
            self.y = y;
            self.t_s = t1;
            self.h_next = Some(s.next_h);
            total.accepted += s.accepted;
            total.rejected += s.rejected;
            total.evaluations += s.evaluations;
            total.next_h = s.next_h;
        }
        Ok(total)
    }
}

fn deriv(
    force: &ForceModel,
    zonals: &[f64; 7],
    earth: &EarthFrame,
    t_frame_s: f64,
    epoch0: &Epoch,
    t_s: f64,
    y: &SVector<f64, 6>,
) -> SVector<f64, 6> {
    let r = Vector3::new(y[0], y[1], y[2]);
    let v = Vector3::new(y[3], y[4], y[5]);
    let a = accel_with(force, zonals, earth, t_frame_s, epoch0, t_s, &r, &v);
    SVector::<f64, 6>::new(v.x, v.y, v.z, a.x, a.y, a.z)
}

#[allow(clippy::too_many_arguments)]
#[inline]
fn accel_with(
    force: &ForceModel,
    zonals: &[f64; 7],
    earth: &EarthFrame,
    t_frame_s: f64,
    epoch0: &Epoch,
    t_s: f64,
    r_i: &Vector3<f64>,
    v_i: &Vector3<f64>,
) -> Vector3<f64> {
    let m_tod = &earth.tod_from_gcrf;
    let mut a = match &force.gravity {
        Gravity::PointMass => -MU_EARTH_M3_S2 / r_i.norm().powi(3) * r_i,
        Gravity::J2 => m_tod.tr_mul(&accel_point_mass_j2(
            &(m_tod * r_i),
            MU_EARTH_M3_S2,
            R_EARTH_M,
            J2,
        )),
        Gravity::Zonal(n) => m_tod.tr_mul(&accel_zonal(
            &(m_tod * r_i),
            MU_EARTH_M3_S2,
            R_EARTH_M,
            zonals,
            *n,
        )),
        Gravity::Harmonics(field) => {
            let m = earth.ecef_from_gcrf(t_frame_s);
            m.tr_mul(&field.accel_ecef(&(m * r_i)))
        }
    };
    if let Some(drag) = &force.drag {
        let m = earth.ecef_from_gcrf(t_frame_s);
        let r_e = m * r_i;
        let rho = drag
            .atmosphere
            .density_kg_m3(&epoch0.add_seconds(t_s), &r_e);
        let v_rel = velocity_rel_atmosphere(r_i, v_i, &earth.omega_earth_i());
        a += accel_drag(&v_rel, rho, drag.ballistic_kg_m2);
    }
    a
}
