//! Seed B's frozen-frame system (2′) on one revolution (DIGEST B.7): the simulator's rotational model of the
//! gyrostat (eq. (2)) with `ω_E = 0`, closed by law (6)+(9) or (6)+(10) of `adcs-core`.
//!
//! What is frozen, at the node epoch `t₀` of the revolution:
//!
//! * **Greenwich frame**: the Earth-fixed frame of `t₀` (IAU-76/80 precession–nutation and GAST, as the
//!   simulator's truth) is treated as inertial; optionally turned about its `y₃` axis by `frame_shift_rad`
//!   so that the ascending node has a chosen longitude in it ([`FrozenRevolution::with_frame_shift`]).
//!   The attitude `Q` is body → this frame.
//! * **Orbit**: the Keplerian ellipse of the true inertial state `(r, v)` at `t₀` (GCRF rotated into the
//!   frozen frame; `μ` = [`crate::orbit::MU_EARTH_M3_S2`]); `T` is its period. The flow velocity of the
//!   aerodynamic torque is the Keplerian velocity (the atmosphere is at rest in the frozen frame).
//! * **Field**: IGRF-14 of the epoch `t₀` to `igrf_degree` along the ellipse, in the frozen frame.
//! * **Density**: NRLMSISE-00 with the scenario's space weather, at epoch `t₀`, along the ellipse.
//! * **Sun**: the unit Earth→Sun vector of `t₀`, fixed; the laws run in eclipse with it (DIGEST B.6).
//! * **Orbit normal** for `s⊥` of law (10): the ellipse's, fixed.
//!
//! Field and density depend on time only through the position on the ellipse, so they are tabulated once
//! at `TABLE_STEP_S` spacing over `[0, T)` and interpolated periodically with cubic Catmull–Rom (the unit
//! test checks it against direct IGRF off the table nodes). Position and velocity are exact Keplerian at
//! every call. With these, (2′) is
//! exactly `T`-periodic in time.
//!
//! The control law is continuous (evaluated at every call), as in the paper; the simulator runs it at 1 Hz
//! with a zero-order hold, which the six-day comparison of `docs/seed-b-six-days.md` shows to be
//! negligible.

use crate::dynamics::{FnEnvironment, Inputs, Loads, Spacecraft, State, derivative};
use crate::environment::atmosphere::Atmosphere;
use crate::environment::atmosphere::msis::{Nrlmsise00, SpaceWeather};
use crate::environment::sun;
use crate::frames::{EarthRotationModel, dcm_ecef_from_gcrf, rot3};
use crate::orbit::MU_EARTH_M3_S2;
use crate::orbit::kepler::KeplerElements;
use crate::time::Epoch;
use crate::torques::aero_cylinder::CylinderPanels;
use crate::torques::{gravity_gradient, magnetic};
use adcs_core::actuation::MagSample;
use adcs_core::actuation::dipole::DipoleConfig;
use adcs_core::control::sun_pointing_seed_b::{
    SeedBLaw, SunPointingConfig, SunPointingInput, SunPointingParams, step, sun_perp_b,
};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Spacing of the field and density tables, s.
pub const TABLE_STEP_S: f64 = 10.0;

/// Errors building the frozen system.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrozenError {
    /// A parameter is out of range.
    #[error("{field}: {message}")]
    BadInput {
        /// The parameter.
        field: &'static str,
        /// Allowed range.
        message: String,
    },
}

/// The gyrostat, its law and the environment settings (seed B: [`SeedBConfig::seed_b`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SeedBConfig {
    /// Principal inertia `(I₁, I₂, I₃)`, kg·m².
    pub inertia_kgm2: Vector3<f64>,
    /// Gyrostatic moment along `Ox₁`, N·m·s.
    pub gyrostat_nms: f64,
    /// Law (9) or (10).
    pub law: SeedBLaw,
    /// `ξ`, s⁻¹.
    pub xi_per_s: f64,
    /// Per-axis dipole limit, A·m².
    pub max_dipole_am2: f64,
    /// IGRF degree (1..=13).
    pub igrf_degree: usize,
    /// NRLMSISE-00 drivers.
    pub weather: SpaceWeather,
}

impl SeedBConfig {
    /// Seed B (DIGEST B.3, B.6) as in `scenarios/sun-pointing-gyrostat.toml`: `I = (2600, 10660, 10400)`,
    /// `I₁h = 100 N·m·s`, `ξ = 1e-3 s⁻¹`, 2000 A·m² limits, IGRF degree 13, F10.7 = 137, F10.7a = 117.09,
    /// Ap = 9.
    pub fn seed_b(law: SeedBLaw) -> Self {
        Self {
            inertia_kgm2: Vector3::new(2600.0, 10660.0, 10400.0),
            gyrostat_nms: 100.0,
            law,
            xi_per_s: 1e-3,
            max_dipole_am2: 2000.0,
            igrf_degree: 13,
            weather: SpaceWeather::SEED_B,
        }
    }
}

/// (2′) on one revolution.
#[derive(Debug, Clone)]
pub struct FrozenRevolution {
    /// Epoch of the node passage `t₀`.
    pub epoch0: Epoch,
    /// Frozen frame from GCRF: `x_g = g_from_i · x_i`.
    pub g_from_i: Matrix3<f64>,
    /// Keplerian elements at `t₀` in the frozen frame.
    pub kepler: KeplerElements,
    /// Keplerian period `T`, s.
    pub period_s: f64,
    /// Sun unit vector, frozen frame.
    pub sun_g: Vector3<f64>,
    /// Orbit normal, frozen frame.
    pub normal_g: Vector3<f64>,
    law: SunPointingConfig<f64>,
    sc: Spacecraft<0>,
    inertia: Matrix3<f64>,
    aero: CylinderPanels,
    field_tab: Vec<Vector3<f64>>,
    rho_tab: Vec<f64>,
    tab_dt: f64,
}

/// Environment of (2′) at one time, frozen-frame components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrozenEnv {
    /// Position, m.
    pub r_g_m: Vector3<f64>,
    /// Velocity, m/s.
    pub v_g_m_s: Vector3<f64>,
    /// Geomagnetic field, T.
    pub b_g_t: Vector3<f64>,
    /// Density, kg/m³.
    pub rho_kg_m3: f64,
}

fn bad(field: &'static str, message: &str) -> FrozenError {
    FrozenError::BadInput {
        field,
        message: message.into(),
    }
}

impl FrozenRevolution {
    /// Freeze at `epoch0` with the true GCRF state `(r_i, v_i)` there.
    ///
    /// # Errors
    /// A non-elliptic state or out-of-range configuration, naming the field.
    pub fn new(
        cfg: &SeedBConfig,
        epoch0: &Epoch,
        r_i_m: &Vector3<f64>,
        v_i_m_s: &Vector3<f64>,
    ) -> Result<Self, FrozenError> {
        Self::with_frame_shift(cfg, epoch0, r_i_m, v_i_m_s, 0.0)
    }

    /// As [`Self::new`], with the frozen Greenwich frame turned about `y₃` by `frame_shift_rad` (a
    /// longitude of `λ` in the unshifted frame becomes `λ − frame_shift_rad`).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn with_frame_shift(
        cfg: &SeedBConfig,
        epoch0: &Epoch,
        r_i_m: &Vector3<f64>,
        v_i_m_s: &Vector3<f64>,
        frame_shift_rad: f64,
    ) -> Result<Self, FrozenError> {
        if !(1..=13).contains(&cfg.igrf_degree) {
            return Err(bad("igrf_degree", "must be in 1..=13"));
        }
        if !(cfg.max_dipole_am2 > 0.0 && cfg.max_dipole_am2.is_finite()) {
            return Err(bad("max_dipole_am2", "must be finite and > 0 A m^2"));
        }
        let j = cfg.inertia_kgm2;
        if !(j.x > 0.0 && j.y > 0.0 && j.z > 0.0) {
            return Err(bad("inertia_kgm2", "all three moments must be > 0 kg m^2"));
        }
        if !cfg.gyrostat_nms.is_finite() {
            return Err(bad("gyrostat_nms", "must be finite"));
        }
        let lambda = j.x / j.z;
        let mu = (j.y - j.z) / j.x;
        let alloc = DipoleConfig::new(Vector3::repeat(cfg.max_dipole_am2), 1e-9)
            .map_err(|e| bad("max_dipole_am2", &e.to_string()))?;
        let law = SunPointingConfig::new(SunPointingParams {
            lambda,
            mu,
            xi_per_s: cfg.xi_per_s,
            i1_kgm2: j.x,
            law: cfg.law,
            alloc,
        })
        .map_err(|e| bad("xi_per_s", &e.to_string()))?;
        let inertia = Matrix3::from_diagonal(&j);
        let sc = Spacecraft::<0>::new(inertia, Vector3::new(cfg.gyrostat_nms, 0.0, 0.0), [], false)
            .map_err(|e| bad("inertia_kgm2", &e.to_string()))?;

        let g_from_i = rot3(frame_shift_rad)
            * dcm_ecef_from_gcrf(epoch0, EarthRotationModel::PrecessionNutation);
        let (r_g, v_g) = (g_from_i * r_i_m, g_from_i * v_i_m_s);
        let kepler = KeplerElements::from_state(&r_g, &v_g, MU_EARTH_M3_S2)
            .filter(|k| k.e < 1.0 && k.a_m > 0.0)
            .ok_or_else(|| bad("r_i_m/v_i_m_s", "must give an elliptic orbit"))?;
        let period_s = kepler.period_s(MU_EARTH_M3_S2);
        let sun_g = g_from_i * sun::sun_unit_gcrf(epoch0);
        let normal_g = r_g.cross(&v_g).normalize();

        let core_epoch = core_epoch_of(epoch0);
        let coeffs = adcs_core::models::igrf::IgrfCoeffs::<f64>::at(core_epoch).0;
        let msis = Nrlmsise00::new(cfg.weather);
        let n_tab = (period_s / TABLE_STEP_S).ceil() as usize;
        let tab_dt = period_s / n_tab as f64;
        let mut field_tab = Vec::with_capacity(n_tab);
        let mut rho_tab = Vec::with_capacity(n_tab);
        for k in 0..n_tab {
            let (r, _) = kepler
                .propagate(k as f64 * tab_dt, MU_EARTH_M3_S2)
                .to_state(MU_EARTH_M3_S2);
            let (b, _) = adcs_core::models::igrf::field_ecef_with(&coeffs, &r, cfg.igrf_degree);
            field_tab.push(b);
            rho_tab.push(msis.density_kg_m3(epoch0, &r));
        }
        Ok(Self {
            epoch0: *epoch0,
            g_from_i,
            kepler,
            period_s,
            sun_g,
            normal_g,
            law,
            sc,
            inertia,
            aero: CylinderPanels::seed_b(),
            field_tab,
            rho_tab,
            tab_dt,
        })
    }

    /// Longitude of the ascending node in the frozen frame, rad in `[0, 2π)`.
    pub fn node_longitude_rad(&self) -> f64 {
        self.kepler.raan_rad.rem_euclid(core::f64::consts::TAU)
    }

    /// `ψ`: the angle between the Sun and `CZ₂` (the orbit normal), rad.
    pub fn psi_rad(&self) -> f64 {
        self.sun_g.dot(&self.normal_g).clamp(-1.0, 1.0).acos()
    }

    /// The environment `τ` seconds after the node.
    pub fn env(&self, tau_s: f64) -> FrozenEnv {
        let (r, v) = self
            .kepler
            .propagate(tau_s, MU_EARTH_M3_S2)
            .to_state(MU_EARTH_M3_S2);
        let n = self.field_tab.len();
        let x = tau_s.rem_euclid(self.period_s) / self.tab_dt;
        let i = (x.floor() as usize).min(n - 1);
        let f = x - i as f64;
        let idx = |k: isize| (i as isize + k).rem_euclid(n as isize) as usize;
        // Catmull–Rom weights.
        let w = [
            0.5 * (-f * f * f + 2.0 * f * f - f),
            0.5 * (3.0 * f * f * f - 5.0 * f * f + 2.0),
            0.5 * (-3.0 * f * f * f + 4.0 * f * f + f),
            0.5 * (f * f * f - f * f),
        ];
        let mut b = Vector3::zeros();
        let mut rho = 0.0;
        for (k, wk) in w.iter().enumerate() {
            let j = idx(k as isize - 1);
            b += self.field_tab[j] * *wk;
            rho += self.rho_tab[j] * *wk;
        }
        FrozenEnv {
            r_g_m: r,
            v_g_m_s: v,
            b_g_t: b,
            rho_kg_m3: rho.max(0.0),
        }
    }

    /// The magnetorquer dipole of the law at attitude `q_gb` (body → frozen frame) and rate `ω`, A·m².
    pub fn dipole_b_am2(
        &self,
        env: &FrozenEnv,
        q_gb: &UnitQuaternion<f64>,
        omega_b: &Vector3<f64>,
    ) -> Vector3<f64> {
        let inv = q_gb.inverse();
        let s_b = inv * self.sun_g;
        let b_b = inv * env.b_g_t;
        let n_b = inv * self.normal_g;
        let perp = sun_perp_b(&n_b, &s_b, 1e-4);
        step(
            &self.law,
            &SunPointingInput {
                sun_b: s_b,
                sun_valid: true,
                sun_perp_b: perp.unwrap_or_else(Vector3::zeros),
                sun_perp_valid: perp.is_some(),
                omega_ib_b: *omega_b,
                rate_valid: true,
                mag: MagSample {
                    b_field_b_t: b_b,
                    valid: true,
                },
            },
        )
        .command
        .dipole_b_am2
    }

    /// `ω̇` of (2′) at `(q_gb, ω)` in the environment `env`, rad/s² (the simulator's gyrostat dynamics
    /// [`crate::dynamics::derivative`] with gravity gradient, the cylinder-and-panels aerodynamic torque and
    /// `L × B` of the law's dipole).
    pub fn omega_dot(
        &self,
        env: &FrozenEnv,
        q_gb: &UnitQuaternion<f64>,
        omega_b: &Vector3<f64>,
    ) -> Vector3<f64> {
        let dipole = self.dipole_b_am2(env, q_gb, omega_b);
        let x = State::<0>::at_rest(env.r_g_m, env.v_g_m_s)
            .with_attitude(*q_gb)
            .with_rate(*omega_b);
        let u = Inputs {
            dipole_b_am2: dipole,
            ..Inputs::default()
        };
        let (inertia, aero, b_g, rho) = (&self.inertia, &self.aero, env.b_g_t, env.rho_kg_m3);
        let mut e = FnEnvironment(|_t: f64, x: &State<0>, u: &Inputs<0>| Loads {
            torque_b_nm: gravity_gradient::torque_b(MU_EARTH_M3_S2, &x.to_body(&x.r_i_m), inertia)
                + aero.torque_b(rho, &x.to_body(&x.v_i_m_s))
                + magnetic::torque_b(&u.dipole_b_am2, &x.to_body(&b_g)),
            accel_i_m_s2: Vector3::zeros(),
        });
        derivative(&self.sc, &mut e, &x, &u, 0.0).omega_ib_b
    }

    /// The initial attitude of the families (DIGEST B.7): `Ox₂` along `s`, `Ox₁` in the orbit plane along
    /// `n × s`, zero rates. `None` when the Sun is along the orbit normal.
    pub fn sun_attitude(&self) -> Option<UnitQuaternion<f64>> {
        let y = self.sun_g;
        let x = self.normal_g.cross(&y);
        if x.norm() < 1e-6 {
            return None;
        }
        let x = x.normalize();
        let z = x.cross(&y);
        Some(UnitQuaternion::from_matrix(&Matrix3::from_columns(&[
            x, y, z,
        ])))
    }
}

/// The `adcs-core` epoch of a simulator epoch (UTC calendar, to the nanosecond).
pub fn core_epoch_of(e: &Epoch) -> adcs_core::models::time::Epoch {
    let u = e.to_utc();
    let s = u.second.floor();
    let ns = ((u.second - s) * 1e9).round().min(999_999_999.0);
    adcs_core::models::time::Epoch::from_utc(
        u.year, u.month, u.day, u.hour, u.minute, s as u32, ns as u32,
    )
    .unwrap_or(adcs_core::models::time::Epoch::J2000_UTC)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit::kepler::KeplerElements;

    fn node_state() -> (Epoch, Vector3<f64>, Vector3<f64>) {
        let re = 6_378_137.0;
        let (rp, ra) = (re + 546.8e3, re + 575.2e3);
        let el = KeplerElements {
            a_m: 0.5 * (rp + ra),
            e: (ra - rp) / (ra + rp),
            i_rad: 64.87f64.to_radians(),
            raan_rad: (-16.73f64).to_radians(),
            argp_rad: (-124.65f64).to_radians(),
            nu_rad: 124.65f64.to_radians(),
        };
        let (r, v) = el.to_state(MU_EARTH_M3_S2);
        (Epoch::from_utc(2013, 5, 5, 7, 13, 7.0), r, v)
    }

    #[test]
    fn environment_is_periodic_and_table_matches_direct_field() {
        let (e, r, v) = node_state();
        let fr = FrozenRevolution::new(&SeedBConfig::seed_b(SeedBLaw::Law9), &e, &r, &v).unwrap();
        let a = fr.env(1234.5);
        let b = fr.env(1234.5 + fr.period_s);
        // Tolerance: the Kepler propagation over one more period rounds at ~1e-9 relative.
        assert!((a.r_g_m - b.r_g_m).norm() < 1e-3);
        assert!((a.b_g_t - b.b_g_t).norm() < 1e-9 * a.b_g_t.norm());
        // The interpolated field against a direct IGRF evaluation off the table nodes.
        let coeffs = adcs_core::models::igrf::IgrfCoeffs::<f64>::at(core_epoch_of(&e)).0;
        let (bd, _) = adcs_core::models::igrf::field_ecef_with(&coeffs, &a.r_g_m, 13);
        // Tolerance: cubic interpolation at 10 s of a field whose variation is dominated by the first few
        // orbital harmonics: 1e-6 relative is 100 times the expected error, 1e-3 of a 1 % mistake.
        assert!((bd - a.b_g_t).norm() < 1e-6 * bd.norm(), "{bd} {}", a.b_g_t);
        // ψ at the seed B epoch (DIGEST B.7: 128.95°; the digest's own check 128.84°).
        let psi = fr.psi_rad().to_degrees();
        assert!((psi - 128.9).abs() < 0.3, "{psi}");
    }

    #[test]
    fn bad_config_names_the_field() {
        let (e, r, v) = node_state();
        let mut c = SeedBConfig::seed_b(SeedBLaw::Law9);
        c.igrf_degree = 0;
        let err = FrozenRevolution::new(&c, &e, &r, &v).unwrap_err();
        assert!(err.to_string().contains("igrf_degree"));
        let c = SeedBConfig::seed_b(SeedBLaw::Law9);
        let err = FrozenRevolution::new(&c, &e, &r, &(v * 3.0)).unwrap_err();
        assert!(err.to_string().contains("elliptic"));
    }
}
