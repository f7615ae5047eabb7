//! The truth environment of the closed loop and the loads it puts on the spacecraft.
//!
//! [`TruthEnvironment`] holds the slowly varying truth, refreshed at its own rates and extrapolated in
//! between (the rest is exact per RK4 stage, in [`TruthLoads`]):
//!
//! * IGRF-14 (degree `environment.igrf_degree`) in the inertial frame through the IAU-76/80 Earth
//!   rotation: evaluated every [`FIELD_PERIOD_S`] at the tick start, linearly extrapolated in time in
//!   between and at every RK4 stage (the second-order term over 1 s is about 1e-5 of |B|; the
//!   env-sampling test of `sim_dyn` bounds the attitude effect over an orbit);
//! * Sun position and atmospheric density: every [`FIELD_PERIOD_S`], held (the Sun moves 1°/day; the
//!   density scale height is at least 50 km against at most 10 m/s of radial speed);
//! * the Earth rotation matrix: only where an Earth-fixed quantity is needed (field and density refresh,
//!   series), from an [`EarthFrame`] rebuilt every [`orbit::propagator::EARTH_FRAME_REFRESH_S`];
//! * the IGRF coefficients: once a day.
//!
//! [`TruthLoads`] is one RK4 stage's environment: `L × B` of rods and residual dipole on the extrapolated
//! field, gravity gradient, aerodynamic torque, and the point-mass (+ J2) orbit acceleration with the
//! aerodynamic force as drag (`orbit.drag`, the same force whose moment is the aerodynamic torque).
//! Everything is f64.

use crate::dynamics::{self, Inputs, Loads, State};
use crate::environment::atmosphere::{self, Atmosphere};
use crate::environment::{eclipse, sun as truth_sun};
use crate::frames::{EarthFrame, EarthRotationModel};
use crate::orbit;
use crate::run::{RunError, cfg_err};
use crate::scenario::{AeroModel, AtmosphereModel, FieldModel, GravityModel, Scenario, SunModel};
use crate::time::Epoch as SimEpoch;
use crate::torques::{aero_box::BoxAero, aero_cylinder::CylinderPanels, gravity_gradient};
use adcs_core::models::igrf::{self, IgrfCoeffs};
use adcs_core::models::time::Epoch as CoreEpoch;
use nalgebra::{Matrix3, Vector3};

/// Period of the truth IGRF evaluation, s (extrapolated linearly in between).
pub const FIELD_PERIOD_S: f64 = 1.0;

/// Period of the truth IGRF coefficients, s (the secular variation is a few nT a day).
const COEFFS_PERIOD_S: f64 = 86_400.0;

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// The truth environment at a tick start.
#[derive(Debug, Clone, Copy)]
pub struct TruthSample {
    /// Geomagnetic field, inertial, T (extrapolated from the last refresh).
    pub b_i_t: Vector3<f64>,
    /// Sun direction, inertial, unit (zero with `environment.sun = "none"`).
    pub sun_i: Vector3<f64>,
    /// Sunlit fraction of the Sun's disc (conical eclipse; 0 with `environment.sun = "none"`).
    pub sunlit: f64,
    /// Atmospheric density, kg/m³ (held since the last refresh).
    pub rho_kg_m3: f64,
    /// Earth-fixed from inertial rotation; the identity unless it was asked for or the field refreshed.
    pub rot_ei: Matrix3<f64>,
    /// Whether this sample refreshed the field, Sun and density (once per [`FIELD_PERIOD_S`]): the run
    /// checks for re-entry then.
    pub refreshed: bool,
    /// Earth-fixed position, m, when this sample refreshed and a model needed the Earth-fixed frame
    /// (field, atmosphere, or `want_rot_ei`); otherwise [`TruthEnvironment::ecef_m`] gives it.
    pub refreshed_r_e_m: Option<Vector3<f64>>,
}

/// The slowly varying truth and the scenario's fixed load models.
pub struct TruthEnvironment {
    earth: EarthFrame,
    earth_t0: f64,
    coeffs: IgrfCoeffs<f64>,
    coeffs_t: f64,
    igrf_degree: usize,
    atmosphere: Option<Box<dyn Atmosphere>>,
    sun_eph: truth_sun::SunEphemeris,
    sun_pos_i_m: Vector3<f64>,
    rho: f64,
    /// 1 / mass, 1/kg, for the aerodynamic force on the orbit (0: no drag on the orbit).
    drag_per_kg: f64,
    /// Inertial field at `field_t`, T, and its rate, T/s (from the last two refreshes).
    field_i: Vector3<f64>,
    field_rate: Vector3<f64>,
    field_t: f64,
    field_next_t: f64,
    residual: Vector3<f64>,
    gg: GgInertia,
    aero_box: Option<BoxAero>,
    aero_cyl: Option<CylinderPanels>,
    j2: bool,
    /// Earth's gravitational parameter, m³/s² (`orbit.mu_m3_s2`).
    mu_m3_s2: f64,
    /// `environment.magnetic_field = "igrf"` (else no field).
    field_on: bool,
    /// `environment.sun = "ephemeris"` (else no Sun, always in shadow).
    sun_on: bool,
}

impl TruthEnvironment {
    /// The truth environment of a scenario starting at `epoch0` (`core_epoch0` the same instant), for a
    /// truth spacecraft of inertia `inertia`.
    pub fn new(
        sc: &Scenario,
        epoch0: &SimEpoch,
        core_epoch0: CoreEpoch,
        inertia: &Matrix3<f64>,
    ) -> Result<Self, RunError> {
        let aero_box = match (sc.spacecraft.aero, sc.spacecraft.box_dims_m) {
            (AeroModel::Box, Some(dm)) => Some(
                BoxAero::new(
                    dm[0],
                    dm[1],
                    dm[2],
                    sc.spacecraft.drag_coefficient,
                    v3(sc.spacecraft.cop_offset_b_m),
                )
                .map_err(cfg_err("spacecraft.box_dims_m / cop_offset_b_m"))?,
            ),
            _ => None,
        };
        let aero_cyl =
            (sc.spacecraft.aero == AeroModel::SeedBCylinder).then(CylinderPanels::seed_b);
        let atmosphere: Option<Box<dyn Atmosphere>> = match sc.environment.atmosphere {
            AtmosphereModel::Exponential => Some(Box::new(atmosphere::exponential::Exponential)),
            AtmosphereModel::Us1976 => Some(Box::new(atmosphere::us1976::Us1976)),
            AtmosphereModel::Nrlmsise00 => Some(Box::new(atmosphere::msis::Nrlmsise00::new(
                atmosphere::msis::SpaceWeather {
                    f107_sfu: sc.environment.f107,
                    f107a_sfu: sc.environment.f107a,
                    ap: sc.environment.ap,
                },
            ))),
            AtmosphereModel::None => None,
        };
        let gg = if !sc.environment.gravity_gradient {
            GgInertia::Off
        } else if *inertia == Matrix3::from_diagonal(&inertia.diagonal()) {
            GgInertia::Diagonal(inertia.diagonal())
        } else {
            GgInertia::Full(*inertia)
        };
        Ok(Self {
            earth: EarthFrame::new(epoch0, EarthRotationModel::PrecessionNutation),
            earth_t0: 0.0,
            coeffs: IgrfCoeffs::<f64>::at(core_epoch0).0,
            coeffs_t: f64::NEG_INFINITY,
            igrf_degree: sc.environment.igrf_degree,
            atmosphere,
            sun_eph: truth_sun::SunEphemeris::default(),
            sun_pos_i_m: Vector3::x(),
            rho: 0.0,
            drag_per_kg: if sc.orbit.drag && sc.spacecraft.mass_kg > 0.0 {
                1.0 / sc.spacecraft.mass_kg
            } else {
                0.0
            },
            field_i: Vector3::zeros(),
            field_rate: Vector3::zeros(),
            field_t: f64::NAN,
            field_next_t: 0.0,
            residual: v3(sc.spacecraft.residual_dipole_b_am2),
            gg,
            aero_box,
            aero_cyl,
            j2: sc.orbit.gravity == GravityModel::J2,
            mu_m3_s2: sc.orbit.mu_m3_s2,
            field_on: sc.environment.magnetic_field == FieldModel::Igrf,
            sun_on: sc.environment.sun == SunModel::Ephemeris,
        })
    }

    /// The environment at the tick start `t` s (`epoch`, `core_epoch` the same instant) for the
    /// spacecraft at `r_i_m`, refreshing what is due. `want_rot_ei` asks for the Earth rotation even when
    /// nothing refreshes.
    pub fn sample(
        &mut self,
        t: f64,
        epoch: &SimEpoch,
        core_epoch: CoreEpoch,
        r_i_m: &Vector3<f64>,
        want_rot_ei: bool,
    ) -> TruthSample {
        if t - self.earth_t0 > orbit::propagator::EARTH_FRAME_REFRESH_S {
            self.earth = EarthFrame::new(epoch, EarthRotationModel::PrecessionNutation);
            self.earth_t0 = t;
        }
        if self.field_on && t - self.coeffs_t > COEFFS_PERIOD_S {
            self.coeffs = IgrfCoeffs::<f64>::at(core_epoch).0;
            self.coeffs_t = t;
        }
        let refresh = t >= self.field_next_t;
        // Without a field or an atmosphere nothing at a refresh is Earth-fixed.
        let earth_fixed = refresh && (self.field_on || self.atmosphere.is_some());
        let rot_ei = if earth_fixed || want_rot_ei {
            self.earth.ecef_from_gcrf(t - self.earth_t0)
        } else {
            Matrix3::identity()
        };
        let mut refreshed_r_e_m = None;
        let refreshed = refresh;
        if refresh {
            let r_e = rot_ei * r_i_m;
            if earth_fixed || want_rot_ei {
                refreshed_r_e_m = Some(r_e);
            }
            let b_new = if self.field_on {
                let (b_e, _) = igrf::field_ecef_with(&self.coeffs, &r_e, self.igrf_degree);
                rot_ei.transpose() * b_e
            } else {
                Vector3::zeros()
            };
            self.field_rate = if self.field_t.is_finite() {
                (b_new - self.field_i) / (t - self.field_t)
            } else {
                Vector3::zeros()
            };
            self.field_i = b_new;
            self.field_t = t;
            self.field_next_t = t + FIELD_PERIOD_S - 1e-9;
            if self.sun_on {
                self.sun_pos_i_m = self.sun_eph.position_gcrf_m(epoch);
            }
            self.rho = self
                .atmosphere
                .as_ref()
                .map_or(0.0, |a| a.density_kg_m3(epoch, &r_e));
        }
        TruthSample {
            b_i_t: self.field_i + self.field_rate * (t - self.field_t),
            sun_i: if self.sun_on {
                self.sun_pos_i_m.normalize()
            } else {
                Vector3::zeros()
            },
            sunlit: if self.sun_on {
                eclipse::sunlit_fraction(r_i_m, &self.sun_pos_i_m)
            } else {
                0.0
            },
            rho_kg_m3: self.rho,
            rot_ei,
            refreshed,
            refreshed_r_e_m,
        }
    }

    /// The Earth-fixed position, m, of the inertial `r_i_m` at `t` s (the tick start of the last
    /// [`Self::sample`] or later, within the Earth frame's refresh period).
    pub fn ecef_m(&self, t: f64, r_i_m: &Vector3<f64>) -> Vector3<f64> {
        self.earth.ecef_from_gcrf(t - self.earth_t0) * r_i_m
    }

    /// The loads of the RK4 stages of the current tick (field extrapolated from the last refresh,
    /// density held).
    pub fn loads(&self) -> TruthLoads<'_> {
        TruthLoads {
            field_b: self.field_i,
            field_rate: self.field_rate,
            field_t: self.field_t,
            residual: self.residual,
            gg: self.gg,
            rho: self.rho,
            aero_box: self.aero_box.as_ref(),
            aero_cyl: self.aero_cyl.as_ref(),
            drag_per_kg: self.drag_per_kg,
            j2: self.j2,
            mu_m3_s2: self.mu_m3_s2,
            field_on: self.field_on,
        }
    }
}

/// The inertia of the gravity-gradient torque.
#[derive(Clone, Copy)]
pub enum GgInertia {
    /// No gravity-gradient torque.
    Off,
    /// Principal axes (every off-diagonal entry exactly zero): the diagonal.
    Diagonal(Vector3<f64>),
    /// A general inertia.
    Full(Matrix3<f64>),
}

/// The truth loads at an RK4 stage: `L × B` of rods and residual dipole on the extrapolated field, gravity
/// gradient, aerodynamic torque, and the point-mass (+ J2) orbit acceleration. The values constant over a
/// tick are fields, so that the integrator inlines the whole stage (see `docs/sim-speed.md`). Built by [`TruthEnvironment::loads`].
pub struct TruthLoads<'a> {
    /// Inertial field at `field_t`, T, and its rate, T/s (linear extrapolation).
    field_b: Vector3<f64>,
    field_rate: Vector3<f64>,
    field_t: f64,
    /// Residual dipole, A·m².
    residual: Vector3<f64>,
    /// Inertia for the gravity-gradient torque.
    gg: GgInertia,
    /// Atmospheric density, kg/m³ (no aerodynamic torque unless > 0).
    rho: f64,
    aero_box: Option<&'a BoxAero>,
    aero_cyl: Option<&'a CylinderPanels>,
    /// 1 / mass, 1/kg, for the aerodynamic force on the orbit (0: no drag on the orbit).
    drag_per_kg: f64,
    /// Point mass + J2 (else point mass).
    j2: bool,
    /// Earth's gravitational parameter, m³/s².
    mu_m3_s2: f64,
    /// A geomagnetic field (else `L × B` is zero: not evaluated).
    field_on: bool,
}

impl dynamics::Environment<0> for TruthLoads<'_> {
    #[inline(always)]
    fn loads(&mut self, t_stage: f64, s: &State<0>, u: &Inputs<0>) -> Loads {
        // The stage attitude, once as a matrix for the three vectors below.
        let rot_bi = s.body_from_inertial();
        // Without a field the field and its rate are exact zeros, so `L × B` is a zero vector (up to the
        // sign of its zeros, which adding the other torques erases): skipped.
        let mut torque = if self.field_on {
            let b_stage_b = rot_bi * (self.field_b + self.field_rate * (t_stage - self.field_t));
            (u.dipole_b_am2 + self.residual).cross(&b_stage_b) + u.torque_b_nm
        } else {
            u.torque_b_nm
        };
        let mut drag_b = Vector3::zeros();
        match &self.gg {
            GgInertia::Off => {}
            GgInertia::Diagonal(d) => {
                let r_b = rot_bi * s.r_i_m;
                torque += gravity_gradient::torque_b_diag(self.mu_m3_s2, &r_b, d);
            }
            GgInertia::Full(inertia) => {
                let r_b = rot_bi * s.r_i_m;
                torque += gravity_gradient::torque_b(self.mu_m3_s2, &r_b, inertia);
            }
        }
        if self.rho > 0.0 {
            let v_rel_i =
                s.v_i_m_s - Vector3::new(0.0, 0.0, dynamics::EARTH_RATE_RAD_S).cross(&s.r_i_m);
            let v_rel_b = rot_bi * v_rel_i;
            if let Some(a) = self.aero_box {
                // `BoxAero::torque_b` is `r_cp × force_b`: the force is computed once for both.
                let f_b = a.force_b(self.rho, &v_rel_b);
                torque += a.r_cp_b_m.cross(&f_b);
                drag_b += f_b;
            }
            if let Some(c) = self.aero_cyl {
                torque += c.torque_b(self.rho, &v_rel_b);
                if self.drag_per_kg > 0.0 {
                    drag_b += c.force_b(self.rho, &v_rel_b);
                }
            }
        }
        let mut accel = if self.j2 {
            orbit::gravity::accel_point_mass_j2(
                &s.r_i_m,
                self.mu_m3_s2,
                orbit::R_EARTH_M,
                orbit::J2,
            )
        } else {
            dynamics::environment::point_mass_accel_i(self.mu_m3_s2, &s.r_i_m)
        };
        if self.drag_per_kg > 0.0 {
            accel += orbit::drag::accel_from_body_force_i(&rot_bi, &drag_b, self.drag_per_kg);
        }
        Loads {
            torque_b_nm: torque,
            accel_i_m_s2: accel,
        }
    }
}
