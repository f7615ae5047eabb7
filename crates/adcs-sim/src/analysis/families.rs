//! Families of periodic solutions of (2′), (6), (10), (11) over the ascending-node longitude (DIGEST B.7,
//! Figs. 13–16, claim 28), and the tilt of the field's dipole (claim 29).
//!
//! At a fixed epoch `t₀` the orbit (Keplerian elements in GCRF at the node) and the Sun are fixed in inertial
//! space; the node longitude in the frozen Greenwich frame is changed by turning that frame about `y₃`
//! ([`FrozenRevolution::with_frame_shift`]), i.e. by changing the sidereal time at which the Earth's field
//! is frozen. `ψ` (Sun to orbit normal) is therefore the same for the whole family.
//!
//! The first longitude starts from "`Ox₂` along `s(t₀)`, `Ox₁` in the orbit plane, zero rates"; each next
//! one from the previous solution, carried into the turned frame (same attitude relative to orbit and Sun).
//! A longitude whose shooting fails is reported with its error and the next one restarts from the Sun
//! attitude.
//!
//! Output per longitude: `γ, δ, β` of `Q(t₀)` relative to `CZ₁Z₂Z₃` (B-u3), `ω_i(t₀)`, `ρ`, `σ`.

use super::frozen_system::{FrozenError, FrozenRevolution, SeedBConfig, core_epoch_of};
use super::shooting::{PeriodicOrbit, ShootingConfig, ShootingError, shoot};
use crate::frames::rot3;
use crate::orbit::MU_EARTH_M3_S2;
use crate::orbit::kepler::KeplerElements;
use crate::time::Epoch;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// One member of a family.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyPoint {
    /// Node longitude in the frozen Greenwich frame, deg.
    pub node_longitude_deg: f64,
    /// The periodic solution, or why the shooting failed.
    pub result: Result<FamilyMember, ShootingError>,
}

/// A converged member.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyMember {
    /// `(γ, δ, β)` at `t₀`, deg.
    pub gamma_delta_beta_deg: [f64; 3],
    /// `ω(t₀)`, body, deg/s.
    pub omega_deg_s: [f64; 3],
    /// The solution with its multipliers.
    pub orbit: PeriodicOrbit,
}

/// `(γ, δ, β)` (rad) of body → frozen frame `q_gb` relative to the `CZ` frame of orbit normal `n_g`
/// (B-u3: `a = R_Y(δ+π/2) R_Z(β) R_X(γ)`). `None` for an equatorial orbit.
pub fn gamma_delta_beta(q_gb: &UnitQuaternion<f64>, n_g: &Vector3<f64>) -> Option<[f64; 3]> {
    let z2 = n_g.normalize();
    let z3 = Vector3::z().cross(&z2);
    if z3.norm() < 1e-9 {
        return None;
    }
    let z3 = z3.normalize();
    let z1 = z2.cross(&z3);
    let c = Matrix3::from_columns(&[z1, z2, z3]);
    let a = c.transpose() * q_gb.to_rotation_matrix().matrix();
    let beta = a[(1, 0)].clamp(-1.0, 1.0).asin();
    let gamma = (-a[(1, 2)]).atan2(a[(1, 1)]);
    let delta = (-a[(0, 0)]).atan2(-a[(2, 0)]);
    Some([gamma, delta, beta])
}

/// The family over `longitudes_deg` (in the order given) at `epoch0` with the GCRF elements `elements`
/// (the node state is taken at argument of latitude 0).
///
/// # Errors
/// A frozen system that cannot be built (bad configuration or orbit).
pub fn family(
    cfg: &SeedBConfig,
    epoch0: &Epoch,
    elements: &KeplerElements,
    longitudes_deg: &[f64],
    shooting: &ShootingConfig,
) -> Result<Vec<FamilyPoint>, FrozenError> {
    let mut node = *elements;
    node.nu_rad = -elements.argp_rad;
    let (r, v) = node.to_state(MU_EARTH_M3_S2);
    let base = FrozenRevolution::new(cfg, epoch0, &r, &v)?;
    let lon0 = base.node_longitude_rad();
    let mut out = Vec::with_capacity(longitudes_deg.len());
    let mut prev: Option<(f64, UnitQuaternion<f64>, Vector3<f64>)> = None;
    for &lon in longitudes_deg {
        let shift = lon0 - lon.to_radians();
        let fr = FrozenRevolution::with_frame_shift(cfg, epoch0, &r, &v, shift)?;
        let (q_guess, w_guess) = match prev {
            Some((s_old, q, w)) => {
                let turn = UnitQuaternion::from_matrix(&(rot3(shift) * rot3(s_old).transpose()));
                (turn * q, w)
            }
            None => match fr.sun_attitude() {
                Some(q) => (q, Vector3::zeros()),
                None => {
                    return Err(FrozenError::BadInput {
                        field: "elements",
                        message: "the Sun is along the orbit normal".into(),
                    });
                }
            },
        };
        let res = shoot(&fr, &q_guess, &w_guess, shooting);
        prev = res.as_ref().ok().map(|o| (shift, o.q0_gb, o.omega0_b));
        let result = res.map(|o| {
            let gdb = gamma_delta_beta(&o.q0_gb, &fr.normal_g)
                .map_or([f64::NAN; 3], |a| a.map(f64::to_degrees));
            FamilyMember {
                gamma_delta_beta_deg: gdb,
                omega_deg_s: [
                    o.omega0_b.x.to_degrees(),
                    o.omega0_b.y.to_degrees(),
                    o.omega0_b.z.to_degrees(),
                ],
                orbit: o,
            }
        });
        out.push(FamilyPoint {
            node_longitude_deg: lon,
            result,
        });
    }
    Ok(out)
}

/// Seed B's orbit (DIGEST B.3) in GCRF at 05.05.2013 07:13:07 UTC: perigee/apogee altitudes 546.8/575.2 km
/// above 6378.137 km, `i = 64.87°`, node −16.73°, argument of latitude of the perigee −124.65°, at the node.
pub fn seed_b_elements() -> KeplerElements {
    let re = 6_378_137.0;
    let (rp, ra) = (re + 546.8e3, re + 575.2e3);
    KeplerElements {
        a_m: 0.5 * (rp + ra),
        e: (ra - rp) / (ra + rp),
        i_rad: 64.87f64.to_radians(),
        raan_rad: (-16.73f64).to_radians(),
        argp_rad: (-124.65f64).to_radians(),
        nu_rad: 124.65f64.to_radians(),
    }
}

/// Seed B's elements carried `dt_s` seconds on by the secular J2 rates of the node and the perigee
/// (`J₂ = 1.08263e-3`, `R = 6378.137 km`); `a, e, i` unchanged. Used for the 25.06.2013 family, where the
/// paper keeps "the other elements of the adopted orbit".
pub fn seed_b_elements_after(dt_s: f64) -> KeplerElements {
    let mut k = seed_b_elements();
    let (j2, re) = (1.082_63e-3, 6_378_137.0);
    let n = k.mean_motion_rad_s(MU_EARTH_M3_S2);
    let p = k.a_m * (1.0 - k.e * k.e);
    let f = 1.5 * n * j2 * (re / p).powi(2);
    let ci = k.i_rad.cos();
    k.raan_rad += -f * ci * dt_s;
    k.argp_rad += 0.5 * f * (5.0 * ci * ci - 1.0) * dt_s;
    k.nu_rad = -k.argp_rad;
    k
}

/// Angle between the dipole axis of the degree-1 part of the IGRF used (at `epoch`) and `Sy₃`, deg
/// (claim 29; the paper: about 12°).
pub fn dipole_tilt_deg(epoch: &Epoch) -> f64 {
    let c = adcs_core::models::igrf::IgrfCoeffs::<f64>::at(core_epoch_of(epoch)).0;
    let r = 7.0e6;
    let (bn, _) = adcs_core::models::igrf::field_ecef_with(&c, &Vector3::new(0.0, 0.0, r), 1);
    let (bx, _) = adcs_core::models::igrf::field_ecef_with(&c, &Vector3::new(r, 0.0, 0.0), 1);
    let (by, _) = adcs_core::models::igrf::field_ecef_with(&c, &Vector3::new(0.0, r, 0.0), 1);
    // For a dipole m: B(r) = (μ0/4π r³)(3 (m·r̂) r̂ − m). On the axis k: B·k = 2 m_k c, so m ∝ (B_x·x,
    // B_y·y, B_z·z).
    let m = Vector3::new(bx.x, by.y, bn.z);
    (m.z.abs() / m.norm()).acos().to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;
    use nalgebra::{Rotation3, Vector3};

    #[test]
    fn gamma_delta_beta_inverts_b_u3() {
        // a = R_Y(δ+π/2) R_Z(β) R_X(γ) (DIGEST B.1) in the CZ frame of an inclined orbit.
        let n = Vector3::new(0.3, -0.5, 0.8).normalize();
        let z3 = Vector3::z().cross(&n).normalize();
        let c = Matrix3::from_columns(&[n.cross(&z3), n, z3]);
        let (g, d, b) = (0.4, -1.1, 0.2);
        let a = Rotation3::from_axis_angle(&Vector3::y_axis(), d + FRAC_PI_2)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), b)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), g);
        let q = UnitQuaternion::from_matrix(&(c * a.matrix()));
        let out = gamma_delta_beta(&q, &n).unwrap();
        // Tolerance: rounding of the matrix products.
        for (x, y) in out.iter().zip([g, d, b]) {
            assert!((x - y).abs() < 1e-12, "{out:?}");
        }
        assert!(gamma_delta_beta(&q, &Vector3::z()).is_none());
    }

    #[test]
    fn j2_node_regression_of_the_seed_b_orbit() {
        // DIGEST B.1 check: −3.15°/day for this orbit.
        let k0 = seed_b_elements();
        let k1 = seed_b_elements_after(86_400.0);
        let rate = (k1.raan_rad - k0.raan_rad).to_degrees();
        assert!((rate + 3.15).abs() < 0.01, "{rate}");
    }
}
