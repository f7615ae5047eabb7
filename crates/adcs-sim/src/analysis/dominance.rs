//! Which torque dominates, aerodynamic or gravity gradient, over altitude `H` and relative static margin
//! `Δx̄ = |x_d| / l_x`: seed A's Fig. 2 (DIGEST A.6, Part E items 14 and 15) for homogeneous box
//! satellites (the paper's 3U of 3 kg, 0.1 × 0.1 × 0.3 m, and 12U of 12 kg, 0.2 × 0.2 × 0.3 m).
//!
//! The paper does not say how `M_a` and `M_g` are compared. The criterion here is the ratio of the torque
//! **amplitudes over all attitudes** on a circular orbit, the centre of pressure on the long axis:
//! * `M_a(H, Δx̄) = max_att |M_a| = c₀ q(H) S_x m̃ |x_d|`, with `q = ½ρ(H)V²`, `V = √(μ/r)`, and
//!   `m̃ = max_{α,φ} S̃(α, φ) sin α = (K + √(1 + K²)) / 2`, `K = √((l_x/l_y)² + (l_x/l_z)²)`
//!   (from (1) and [A-u3]: `|r_d × v̂| = |x_d| sin α`; the maximum over φ of the side-face term is `K sin α`,
//!   over α at `tan 2α = −1/K`);
//! * `M_g(H) = max_att |M_gr| = (3/2) ω_orb² (J_max − J_min)` (from [A-u2]: `|r̂ × J r̂| ≤ (J_max − J_min)/2`,
//!   reached with `r̂` halfway between the extreme axes);
//! * `R = M_a / M_g`, and with a dominance factor `f` (default 10, a torque counts as a disturbance below
//!   a tenth of the other):
//!   1. `R ≥ f`: one-axis aerodynamic stabilisation along the velocity (gravity is a small disturbance;
//!      nothing holds the rotation about the long axis);
//!   2. `1 ≤ R < f`: three-axis aerodynamic-gravitational (aerodynamics holds the long axis, gravity is
//!      strong enough to act on the rest);
//!   3. `R ≤ 1/f`: gravitational along the local vertical (one- or three-axis by the inertia);
//!   4. `1/f < R < 1`: three-axis gravitational-aerodynamic (both matter).
//!
//! The boundaries are curves `Δx̄_t(H) = t M_g(H) / (c₀ q(H) S_x m̃ l_x)` for `t = f, 1, 1/f`
//! ([`margin_at_ratio`]). In Table 4's notation (`y_d = z_d = 0`, `J_y = J_z = J_n`) `R = (2m̃/3) |x_d|/ϑ`,
//! so its thresholds `ϑ = |x_d|/3` and `ϑ = |x_d|` are `R = 2m̃` and `R = 2m̃/3`.
//!
//! Atmospheres ([`AtmosphereChoice`]): US Standard Atmosphere 1976, and NRLMSISE-00 at low, mean and high
//! solar activity (the paper: region sizes change with activity), averaged over local solar time at the
//! equator at the March equinox. The paper used GOST 4401-81; it is not implemented here (its tables above
//! 120 km are not available to this project), so US-1976 is the documented stand-in (the two standards
//! coincide below 85 km; above, their densities differ by the choice of a mean solar activity).
//!
//! Claim 15 ([`aero_angular_accel_rad_s2`]): for geometrically similar homogeneous boxes of equal volume
//! density at equal `Δx̄`, `M_a ∝ l³` and `J ∝ l⁵`, so the aerodynamic angular acceleration scales as
//! `1/l²`: a body ten times larger turns a hundred times slower.

use crate::environment::atmosphere::msis::{Nrlmsise00, SpaceWeather};
use crate::environment::atmosphere::us1976::Us1976;
use crate::torques::aero_box::C0_SEED_A;
use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::Vector3;

/// A homogeneous box satellite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxSatellite {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Edge lengths along body x (long axis), y, z (m).
    pub dims_m: Vector3<f64>,
    /// Drag coefficient `c₀` ([A-u4]).
    pub c0: f64,
}

impl BoxSatellite {
    /// Seed A's CubeSat 3U: 3 kg, 0.3 × 0.1 × 0.1 m (DIGEST A.6).
    pub const CUBESAT_3U: BoxSatellite = BoxSatellite {
        mass_kg: 3.0,
        dims_m: Vector3::new(0.3, 0.1, 0.1),
        c0: C0_SEED_A,
    };
    /// Seed A's CubeSat 12U: 12 kg, 0.3 × 0.2 × 0.2 m (DIGEST A.6).
    pub const CUBESAT_12U: BoxSatellite = BoxSatellite {
        mass_kg: 12.0,
        dims_m: Vector3::new(0.3, 0.2, 0.2),
        c0: C0_SEED_A,
    };

    /// Checks mass, dimensions and `c₀` (finite, > 0) and that x is the longest edge.
    ///
    /// ```
    /// use adcs_sim::analysis::dominance::BoxSatellite;
    /// assert!(BoxSatellite::CUBESAT_3U.validate().is_ok());
    /// let bad = BoxSatellite { mass_kg: -1.0, ..BoxSatellite::CUBESAT_3U };
    /// assert_eq!(bad.validate().unwrap_err().to_string(), "`mass_kg` is out of range; allowed (0, inf)");
    /// ```
    pub fn validate(&self) -> Result<(), ConfigError> {
        check::positive(self.mass_kg, "mass_kg")?;
        check::positive3(&self.dims_m, "dims_m")?;
        check::positive(self.c0, "c0")?;
        if self.dims_m.x < self.dims_m.y || self.dims_m.x < self.dims_m.z {
            return Err(ConfigError::OutOfRange {
                field: "dims_m",
                allowed: "x the longest edge (l_x >= l_y, l_x >= l_z)",
            });
        }
        Ok(())
    }

    /// Principal moments of the homogeneous box (kg·m²): `J_x = m(l_y² + l_z²)/12`, ….
    ///
    /// ```
    /// use adcs_sim::analysis::dominance::BoxSatellite;
    /// // DIGEST A.6: 3U J_x = 0.005, J_y = J_z = 0.025; 12U 0.08, 0.13.
    /// let j = BoxSatellite::CUBESAT_3U.inertia_kgm2();
    /// assert!((j.x - 0.005).abs() < 1e-15 && (j.y - 0.025).abs() < 1e-15);
    /// let j = BoxSatellite::CUBESAT_12U.inertia_kgm2();
    /// assert!((j.x - 0.08).abs() < 1e-15 && (j.z - 0.13).abs() < 1e-15);
    /// ```
    pub fn inertia_kgm2(&self) -> Vector3<f64> {
        let (a, b, c) = (self.dims_m.x, self.dims_m.y, self.dims_m.z);
        Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (self.mass_kg / 12.0)
    }

    /// Characteristic area `S_x = l_y l_z` (m²).
    pub fn s_x_m2(&self) -> f64 {
        self.dims_m.y * self.dims_m.z
    }

    /// `m̃ = max S̃ sin α` over attitudes (module doc).
    ///
    /// ```
    /// use adcs_sim::analysis::dominance::BoxSatellite;
    /// // 3U: K = 3√2, m̃ = (3√2 + √19)/2 = 4.30077.
    /// assert!((BoxSatellite::CUBESAT_3U.area_moment_factor() - 4.300_77).abs() < 1e-5);
    /// ```
    pub fn area_moment_factor(&self) -> f64 {
        let k = ((self.dims_m.x / self.dims_m.y).powi(2) + (self.dims_m.x / self.dims_m.z).powi(2))
            .sqrt();
        0.5 * (k + (1.0 + k * k).sqrt())
    }
}

/// Solar-activity level of the NRLMSISE-00 runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolarActivity {
    /// F10.7 = F10.7a = 70 sfu, Ap = 4.
    Low,
    /// F10.7 = F10.7a = 140 sfu, Ap = 15.
    Mean,
    /// F10.7 = F10.7a = 250 sfu, Ap = 45.
    High,
}

impl SolarActivity {
    /// The drivers of this level (this module's choice of representative values).
    pub fn weather(&self) -> SpaceWeather {
        let (f, ap) = match self {
            Self::Low => (70.0, 4.0),
            Self::Mean => (140.0, 15.0),
            Self::High => (250.0, 45.0),
        };
        SpaceWeather {
            f107_sfu: f,
            f107a_sfu: f,
            ap,
        }
    }
}

/// The atmosphere of a map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtmosphereChoice {
    /// US Standard Atmosphere 1976 (the stand-in for the paper's GOST 4401-81, module doc).
    Us1976,
    /// NRLMSISE-00 at a solar-activity level, averaged over local solar time at the equator, day 80.
    Nrlmsise00(SolarActivity),
}

impl AtmosphereChoice {
    /// Parses `"us1976"`, `"gost4401"` (the US-1976 stand-in), `"msis-low"`, `"msis-mean"`, `"msis-high"`.
    ///
    /// ```
    /// use adcs_sim::analysis::dominance::{AtmosphereChoice, SolarActivity};
    /// assert_eq!(AtmosphereChoice::parse("msis-high"), Some(AtmosphereChoice::Nrlmsise00(SolarActivity::High)));
    /// assert_eq!(AtmosphereChoice::parse("nope"), None);
    /// ```
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "us1976" | "gost4401" => Some(Self::Us1976),
            "msis-low" => Some(Self::Nrlmsise00(SolarActivity::Low)),
            "msis-mean" => Some(Self::Nrlmsise00(SolarActivity::Mean)),
            "msis-high" => Some(Self::Nrlmsise00(SolarActivity::High)),
            _ => None,
        }
    }

    /// Density (kg/m³) at geodetic altitude `altitude_m`.
    ///
    /// ```
    /// use adcs_sim::analysis::dominance::{AtmosphereChoice, SolarActivity};
    /// let lo = AtmosphereChoice::Nrlmsise00(SolarActivity::Low).density_kg_m3(400e3);
    /// let hi = AtmosphereChoice::Nrlmsise00(SolarActivity::High).density_kg_m3(400e3);
    /// assert!(hi > 5.0 * lo);
    /// ```
    pub fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        match self {
            Self::Us1976 => Us1976.density_at_altitude(altitude_m),
            Self::Nrlmsise00(level) => {
                let m = Nrlmsise00::new(level.weather());
                let n = 8;
                (0..n)
                    .map(|k| {
                        m.density_geodetic(80, 86_400.0 * k as f64 / n as f64, 0.0, 0.0, altitude_m)
                    })
                    .sum::<f64>()
                    / n as f64
            }
        }
    }
}

/// Orbital rate² and speed at altitude `altitude_m` (circular orbit, spherical Earth).
fn orbit(altitude_m: f64) -> (f64, f64) {
    let r = crate::orbit::R_EARTH_M + altitude_m;
    let mu = crate::dynamics::EARTH_MU_M3_S2;
    (mu / (r * r * r), (mu / r).sqrt())
}

/// `M_a` amplitude (N·m) at density `rho_kg_m3`, altitude `altitude_m` and margin `margin` (module doc).
pub fn aero_torque_amplitude_nm(
    sat: &BoxSatellite,
    rho_kg_m3: f64,
    altitude_m: f64,
    margin: f64,
) -> f64 {
    let (_, v) = orbit(altitude_m);
    sat.c0
        * 0.5
        * rho_kg_m3
        * v
        * v
        * sat.s_x_m2()
        * sat.area_moment_factor()
        * margin
        * sat.dims_m.x
}

/// `M_g` amplitude (N·m) at altitude `altitude_m`: `1.5 ω² (J_max − J_min)`.
///
/// ```
/// use adcs_sim::analysis::dominance::{gravity_torque_amplitude_nm, BoxSatellite};
/// let m = gravity_torque_amplitude_nm(&BoxSatellite::CUBESAT_3U, 400e3);
/// let w2 = 3.986_004_418e14 / (6_378_136.3_f64 + 400e3).powi(3);
/// assert!((m - 1.5 * w2 * 0.02).abs() < 1e-20);
/// ```
pub fn gravity_torque_amplitude_nm(sat: &BoxSatellite, altitude_m: f64) -> f64 {
    let (w2, _) = orbit(altitude_m);
    let j = sat.inertia_kgm2();
    1.5 * w2 * (j.max() - j.min())
}

/// Aerodynamic angular-acceleration amplitude (rad/s²): `M_a` over the larger transverse moment.
pub fn aero_angular_accel_rad_s2(
    sat: &BoxSatellite,
    rho_kg_m3: f64,
    altitude_m: f64,
    margin: f64,
) -> f64 {
    let j = sat.inertia_kgm2();
    aero_torque_amplitude_nm(sat, rho_kg_m3, altitude_m, margin) / j.y.max(j.z)
}

/// The margin `Δx̄` at which `M_a / M_g = ratio` at `altitude_m` (∞ where the density is 0).
pub fn margin_at_ratio(sat: &BoxSatellite, rho_kg_m3: f64, altitude_m: f64, ratio: f64) -> f64 {
    let per_margin = aero_torque_amplitude_nm(sat, rho_kg_m3, altitude_m, 1.0);
    if per_margin > 0.0 {
        ratio * gravity_torque_amplitude_nm(sat, altitude_m) / per_margin
    } else {
        f64::INFINITY
    }
}

/// The four regions of Fig. 2 (numbered as in the paper).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// 1: one-axis aerodynamic along the velocity.
    OneAxisAerodynamic = 1,
    /// 2: three-axis aerodynamic-gravitational.
    ThreeAxisAeroGravitational = 2,
    /// 3: gravitational along the local vertical.
    Gravitational = 3,
    /// 4: three-axis gravitational-aerodynamic.
    GravitationalAerodynamic = 4,
}

/// Region of a torque ratio `R = M_a/M_g` with dominance factor `factor` (module doc).
///
/// ```
/// use adcs_sim::analysis::dominance::{region, Region};
/// assert_eq!(region(20.0, 10.0), Region::OneAxisAerodynamic);
/// assert_eq!(region(2.0, 10.0), Region::ThreeAxisAeroGravitational);
/// assert_eq!(region(0.5, 10.0), Region::GravitationalAerodynamic);
/// assert_eq!(region(0.05, 10.0), Region::Gravitational);
/// ```
pub fn region(ratio: f64, factor: f64) -> Region {
    if ratio >= factor {
        Region::OneAxisAerodynamic
    } else if ratio >= 1.0 {
        Region::ThreeAxisAeroGravitational
    } else if ratio > 1.0 / factor {
        Region::GravitationalAerodynamic
    } else {
        Region::Gravitational
    }
}

/// A map over altitudes × margins.
#[derive(Debug, Clone, PartialEq)]
pub struct DominanceMap {
    /// Altitudes (m).
    pub altitudes_m: Vec<f64>,
    /// Margins `Δx̄`.
    pub margins: Vec<f64>,
    /// Density per altitude (kg/m³).
    pub density_kg_m3: Vec<f64>,
    /// `M_a/M_g`, `[altitude][margin]`.
    pub ratio: Vec<Vec<f64>>,
    /// Region, `[altitude][margin]`.
    pub region: Vec<Vec<Region>>,
    /// Boundary margins per altitude for `R = factor, 1, 1/factor`: `[altitude][3]`.
    pub boundary_margins: Vec<[f64; 3]>,
    /// The dominance factor.
    pub factor: f64,
}

/// The map of `sat` in atmosphere `atm` over `altitudes_m` (each in [100 km, 1000 km]) and `margins`
/// (each in (0, 1]), with dominance factor `factor` (> 1).
///
/// ```
/// use adcs_sim::analysis::dominance::{dominance_map, AtmosphereChoice, BoxSatellite, Region};
/// let m = dominance_map(&BoxSatellite::CUBESAT_3U, AtmosphereChoice::Us1976, &[250e3, 700e3], &[0.1], 10.0).unwrap();
/// assert_eq!(m.region[0][0], Region::OneAxisAerodynamic); // low: drag wins
/// assert_eq!(m.region[1][0], Region::Gravitational); // high: gravity wins
/// ```
///
/// # Errors
/// A field out of range, named.
pub fn dominance_map(
    sat: &BoxSatellite,
    atm: AtmosphereChoice,
    altitudes_m: &[f64],
    margins: &[f64],
    factor: f64,
) -> Result<DominanceMap, ConfigError> {
    sat.validate()?;
    for h in altitudes_m {
        check::in_range(*h, 100e3, 1000e3, "altitudes_m", "[100e3, 1000e3] m")?;
    }
    for m in margins {
        check::positive(*m, "margins")?;
        check::in_range(*m, 0.0, 1.0, "margins", "(0, 1]")?;
    }
    check::finite(factor, "factor")?;
    if factor <= 1.0 {
        return Err(ConfigError::OutOfRange {
            field: "factor",
            allowed: "(1, inf)",
        });
    }
    let density: Vec<f64> = altitudes_m.iter().map(|h| atm.density_kg_m3(*h)).collect();
    let mut ratio = Vec::with_capacity(altitudes_m.len());
    let mut reg = Vec::with_capacity(altitudes_m.len());
    let mut bounds = Vec::with_capacity(altitudes_m.len());
    for (h, rho) in altitudes_m.iter().zip(density.iter()) {
        let mg = gravity_torque_amplitude_nm(sat, *h);
        let row: Vec<f64> = margins
            .iter()
            .map(|m| aero_torque_amplitude_nm(sat, *rho, *h, *m) / mg)
            .collect();
        reg.push(row.iter().map(|r| region(*r, factor)).collect());
        ratio.push(row);
        bounds.push([factor, 1.0, 1.0 / factor].map(|t| margin_at_ratio(sat, *rho, *h, t)));
    }
    Ok(DominanceMap {
        altitudes_m: altitudes_m.to_vec(),
        margins: margins.to_vec(),
        density_kg_m3: density,
        ratio,
        region: reg,
        boundary_margins: bounds,
        factor,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::torques::aero_box::BoxAero;
    use crate::torques::gravity_gradient;
    use adcs_core::math::angles_seed_a::SeedAAngles;
    use nalgebra::Matrix3;

    // The amplitudes are the maxima of the simulator's own torques over a dense attitude grid: the grid
    // maximum approaches the closed form from below within the grid's resolution (0.5° steps: relative
    // 1e-4).
    #[test]
    fn amplitudes_are_the_maxima_over_attitude() {
        for sat in [BoxSatellite::CUBESAT_3U, BoxSatellite::CUBESAT_12U] {
            let (h, rho, margin) = (400e3, 3e-12, 0.05);
            let x_d = -margin * sat.dims_m.x;
            let aero = BoxAero::new(
                sat.dims_m.x,
                sat.dims_m.y,
                sat.dims_m.z,
                sat.c0,
                Vector3::new(x_d, 0.0, 0.0),
            )
            .unwrap();
            let j = Matrix3::from_diagonal(&sat.inertia_kgm2());
            let r = crate::orbit::R_EARTH_M + h;
            let (_, v) = orbit(h);
            let (mut ma, mut mg) = (0.0f64, 0.0f64);
            let n = 360;
            for i in 0..=n {
                for k in 0..n {
                    let a = SeedAAngles {
                        psi: 0.0,
                        alpha_n: core::f64::consts::PI * i as f64 / n as f64,
                        phi: core::f64::consts::TAU * k as f64 / n as f64,
                    };
                    let b = a.b_matrix();
                    ma = ma.max(aero.torque_b(rho, &(b.column(0) * v)).norm());
                    mg = mg.max(
                        gravity_gradient::torque_b(
                            crate::dynamics::EARTH_MU_M3_S2,
                            &(b.column(2) * r),
                            &j,
                        )
                        .norm(),
                    );
                }
            }
            let want_a = aero_torque_amplitude_nm(&sat, rho, h, margin);
            let want_g = gravity_torque_amplitude_nm(&sat, h);
            assert!(
                ma <= want_a * (1.0 + 1e-12) && ma > want_a * (1.0 - 1e-4),
                "{ma} {want_a}"
            );
            assert!(
                mg <= want_g * (1.0 + 1e-12) && mg > want_g * (1.0 - 1e-4),
                "{mg} {want_g}"
            );
        }
    }

    #[test]
    fn boundaries_are_where_the_ratio_crosses() {
        let sat = BoxSatellite::CUBESAT_12U;
        let m = dominance_map(
            &sat,
            AtmosphereChoice::Us1976,
            &[300e3, 450e3, 600e3],
            &[0.02],
            10.0,
        )
        .unwrap();
        for (i, h) in m.altitudes_m.iter().enumerate() {
            for (t, b) in [10.0, 1.0, 0.1].iter().zip(m.boundary_margins[i].iter()) {
                let r = aero_torque_amplitude_nm(&sat, m.density_kg_m3[i], *h, *b)
                    / gravity_torque_amplitude_nm(&sat, *h);
                assert!((r - t).abs() < 1e-12 * t);
            }
        }
    }

    #[test]
    fn bad_input_names_the_field() {
        let e = dominance_map(
            &BoxSatellite::CUBESAT_3U,
            AtmosphereChoice::Us1976,
            &[50e3],
            &[0.1],
            10.0,
        );
        assert_eq!(
            e.unwrap_err().to_string(),
            "`altitudes_m` is out of range; allowed [100e3, 1000e3] m"
        );
        let e = dominance_map(
            &BoxSatellite::CUBESAT_3U,
            AtmosphereChoice::Us1976,
            &[400e3],
            &[0.1],
            1.0,
        );
        assert!(e.unwrap_err().to_string().contains("factor"));
        let e = dominance_map(
            &BoxSatellite::CUBESAT_3U,
            AtmosphereChoice::Us1976,
            &[400e3],
            &[0.0],
            10.0,
        );
        assert!(e.unwrap_err().to_string().contains("margins"));
    }
}
