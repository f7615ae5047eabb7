//! Implements the magnetorquer dipole allocation of seed B eqs. (5)–(7): for a demanded torque `u`, the
//! dipole `L = B×u/|B|²` (eq. (5), the "cross-product law", also Markley & Crassidis 2014 ch. 7), whose
//! realized torque `L×B` (eq. (1)) is `u − (u·B)B/|B|²` (eq. (6)): the projection of `u` onto the plane ⟂ B.
//! Eq. (7), `M_c = u`, is the idealisation that ignores the lost component.
//!
//! Per-axis dipole limits are enforced by scaling the whole dipole (direction kept, [`saturate_box`]), so
//! the realized torque keeps its direction too. A minimum-|B| guard (`min_field_t`) refuses to divide by a
//! tiny `|B|²`: below it the command is zero with `FIELD_WEAK`.
//!
//! Cost: one cross product, one `|B|²`, one division, the box saturation (no square root).

use crate::Real;
use crate::actuation::{DipoleCommand, MagSample};
use crate::control::Status;
use crate::error::{ConfigError, check};
use crate::math::lin3;
use crate::math::vector::{all_finite, saturate_box};
use nalgebra::Vector3;

/// Validated allocation parameters.
///
/// ```
/// use adcs_core::actuation::dipole::DipoleConfig;
/// use nalgebra::Vector3;
/// let cfg = DipoleConfig::new(Vector3::repeat(0.2_f32), 1e-7).unwrap();
/// assert_eq!(cfg.max_dipole_b_am2().x, 0.2);
/// assert!(DipoleConfig::new(Vector3::repeat(0.2_f32), 0.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DipoleConfig<T: nalgebra::Scalar> {
    max_dipole_b_am2: Vector3<T>,
    min_field_t: T,
    min_field2_t2: T,
}

impl<T: Real> DipoleConfig<T> {
    /// Per-axis dipole limit (each `> 0`, A·m²) and field guard `min_field_t` (`> 0`, T; e.g. 1e-7 T, well
    /// below the ≥ 2e-5 T of low Earth orbit but above magnetometer noise).
    ///
    /// ```
    /// use adcs_core::actuation::dipole::DipoleConfig;
    /// use adcs_core::ConfigError;
    /// let e = DipoleConfig::new(nalgebra::Vector3::new(0.2_f64, -1.0, 0.2), 1e-7).unwrap_err();
    /// assert_eq!(e, ConfigError::OutOfRange { field: "max_dipole_b_am2", allowed: "(0, inf)" });
    /// ```
    pub fn new(max_dipole_b_am2: Vector3<T>, min_field_t: T) -> Result<Self, ConfigError> {
        check::positive3(&max_dipole_b_am2, "max_dipole_b_am2")?;
        check::positive(min_field_t, "min_field_t")?;
        Ok(Self {
            max_dipole_b_am2,
            min_field_t,
            min_field2_t2: min_field_t * min_field_t,
        })
    }

    /// Per-axis dipole limit, A·m².
    ///
    /// ```
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// let cfg = DipoleConfig::new(nalgebra::Vector3::new(0.1_f64, 0.2, 0.3), 1e-7).unwrap();
    /// assert_eq!(cfg.max_dipole_b_am2().z, 0.3);
    /// ```
    pub fn max_dipole_b_am2(&self) -> Vector3<T> {
        self.max_dipole_b_am2
    }

    /// Field guard, T.
    ///
    /// ```
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// let cfg = DipoleConfig::new(nalgebra::Vector3::repeat(0.1_f64), 1e-7).unwrap();
    /// assert_eq!(cfg.min_field_t(), 1e-7);
    /// ```
    pub fn min_field_t(&self) -> T {
        self.min_field_t
    }

    /// `min_field_t²`, T², precomputed for the guards of the laws that share this config.
    ///
    /// ```
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// let cfg = DipoleConfig::new(nalgebra::Vector3::repeat(0.1_f64), 1e-3).unwrap();
    /// assert!((cfg.min_field2_t2() - 1e-6).abs() < 1e-20);
    /// ```
    pub fn min_field2_t2(&self) -> T {
        self.min_field2_t2
    }
}

/// Checks a field sample against its flag, finiteness and the guard; returns `|B|²` or the reason.
///
/// ```
/// use adcs_core::actuation::{dipole::{field_norm2, DipoleConfig}, MagSample};
/// use adcs_core::control::Status;
/// use nalgebra::Vector3;
/// let cfg = DipoleConfig::new(Vector3::repeat(0.1_f64), 1e-7).unwrap();
/// let weak = MagSample { b_field_b_t: Vector3::new(1e-9, 0.0, 0.0), valid: true };
/// assert_eq!(field_norm2(&cfg, &weak), Err(Status::FIELD_WEAK));
/// ```
#[inline]
pub fn field_norm2<T: Real>(cfg: &DipoleConfig<T>, mag: &MagSample<T>) -> Result<T, Status> {
    if !mag.valid || !all_finite(&mag.b_field_b_t) {
        return Err(Status::FIELD_INVALID);
    }
    let b2 = lin3::norm_sq(&mag.b_field_b_t);
    if !b2.is_finite() {
        return Err(Status::FIELD_INVALID | Status::OVERFLOW);
    }
    if b2 < cfg.min_field2_t2 {
        return Err(Status::FIELD_WEAK);
    }
    Ok(b2)
}

/// Scales a dipole into the per-axis limits (direction kept); zero with `OVERFLOW` if non-finite.
///
/// ```
/// use adcs_core::actuation::dipole::{limit, DipoleConfig};
/// use adcs_core::control::Status;
/// use nalgebra::Vector3;
/// let cfg = DipoleConfig::new(Vector3::repeat(0.1_f64), 1e-7).unwrap();
/// let c = limit(&cfg, &Vector3::new(0.2, 0.1, 0.0), Status::OK);
/// assert_eq!(c.dipole_b_am2, Vector3::new(0.1, 0.05, 0.0));
/// assert!(c.status.contains(Status::SATURATED));
/// ```
#[inline]
pub fn limit<T: Real>(
    cfg: &DipoleConfig<T>,
    dipole_b_am2: &Vector3<T>,
    status: Status,
) -> DipoleCommand<T> {
    match fit_box(dipole_b_am2, &cfg.max_dipole_b_am2) {
        Boxed::Inside(m) => DipoleCommand {
            dipole_b_am2: m,
            status,
        },
        Boxed::Scaled(m) => DipoleCommand {
            dipole_b_am2: m,
            status: status | Status::SATURATED,
        },
        Boxed::NonFinite => DipoleCommand::zero(status | Status::OVERFLOW),
    }
}

/// Result of [`fit_box`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Boxed<T: nalgebra::Scalar> {
    /// Every component within its limit: the input, unchanged.
    Inside(Vector3<T>),
    /// Scaled down into the box ([`saturate_box_exact`]'s result, bit for bit).
    Scaled(Vector3<T>),
    /// A component is NaN or infinite.
    NonFinite,
}

/// The test "within the box?", the finiteness check and [`saturate_box_exact`] in one pass, for a
/// **validated** limit (every component finite and `> 0`, as the configs' `positive3` guarantees).
///
/// The inside test `|v_k| <= l_k` is false for NaN and for ±∞, so a vector that passes it is finite and
/// the nominal path needs no separate finiteness check. The scaled path computes the same sequence as
/// [`saturate_box`] (`s = 1`, then `s = l_k/|v_k|` whenever `|v_k|·s > l_k`, axis x, y, z) and the same
/// clamp as [`saturate_box_exact`], so the result is bit-for-bit theirs.
///
/// NOTE: written out because the probe measured the separate test, `all_finite`, the out-of-line
/// `saturate_box_exact` and its own finiteness test at about 110 instructions on the saturated path.
#[inline(always)]
pub(crate) fn fit_box<T: Real>(v: &Vector3<T>, lim: &Vector3<T>) -> Boxed<T> {
    let (ax, ay, az) = (v.x.abs(), v.y.abs(), v.z.abs());
    if ax <= lim.x && ay <= lim.y && az <= lim.z {
        return Boxed::Inside(*v);
    }
    if !all_finite(v) {
        return Boxed::NonFinite;
    }
    let mut s = T::one();
    if ax > lim.x {
        // ax > l > 0: the division is safe and the ratio lies in (0, 1).
        s = lim.x / ax;
    }
    if ay * s > lim.y {
        s = lim.y / ay;
    }
    if az * s > lim.z {
        s = lim.z / az;
    }
    Boxed::Scaled(Vector3::new(
        clamp_sym(v.x * s, lim.x),
        clamp_sym(v.y * s, lim.y),
        clamp_sym(v.z * s, lim.z),
    ))
}

/// [`saturate_box`] followed by a clamp to `±limit`, so that the rounding of `v·(l/v)` (up to one ulp
/// above `l`) can never exceed a limit. The clamp moves a component by at most one ulp: the direction is
/// kept to rounding.
///
/// ```
/// use adcs_core::actuation::dipole::saturate_box_exact;
/// use nalgebra::Vector3;
/// let lim = Vector3::new(0.1_f32, 0.1, 0.1);
/// let v = saturate_box_exact(&Vector3::new(0.3, 0.7, -0.9), &lim);
/// assert!(v.iter().zip(lim.iter()).all(|(x, l)| x.abs() <= *l));
/// ```
#[inline]
pub fn saturate_box_exact<T: Real>(v: &Vector3<T>, limit: &Vector3<T>) -> Vector3<T> {
    let s = saturate_box(v, limit);
    Vector3::new(
        clamp_sym(s.x, limit.x),
        clamp_sym(s.y, limit.y),
        clamp_sym(s.z, limit.z),
    )
}

/// `x.max(-l).min(l)` for `l ≥ 0` with plain comparisons (NaN maps to `-l`, as with `max`/`min`).
///
/// NOTE: `RealField::max`/`min` on `f32` compile to libm's NaN-aware `fmaxf`/`fminf` calls on the
/// Cortex-M4F (about 12 instructions each, measured by the firmware probe); two compares do the same for
/// a non-NaN limit.
#[inline]
pub(crate) fn clamp_sym<T: Real>(x: T, l: T) -> T {
    if x > l {
        l
    } else if x >= -l {
        x
    } else {
        -l
    }
}

/// Seed B eq. (5): the dipole `L = B×u/|B|²` for the demanded body torque `torque_b_nm`, limited per axis.
/// Invalid or weak field, or a non-finite demand, give zero and the reason.
///
/// ```
/// use adcs_core::actuation::{dipole::{allocate, realized_torque, DipoleConfig}, MagSample};
/// use nalgebra::Vector3;
/// let cfg = DipoleConfig::new(Vector3::repeat(10.0_f64), 1e-7).unwrap();
/// let mag = MagSample { b_field_b_t: Vector3::new(0.0, 0.0, 3e-5), valid: true };
/// let u = Vector3::new(1e-5, 0.0, 2e-5);           // the z part is along B and cannot be made
/// let cmd = allocate(&cfg, &u, &mag);
/// let tau = realized_torque(&cmd.dipole_b_am2, &mag.b_field_b_t);
/// assert!((tau - Vector3::new(1e-5, 0.0, 0.0)).norm() < 1e-18);
/// ```
#[inline]
pub fn allocate<T: Real>(
    cfg: &DipoleConfig<T>,
    torque_b_nm: &Vector3<T>,
    mag: &MagSample<T>,
) -> DipoleCommand<T> {
    let b2 = match field_norm2(cfg, mag) {
        Ok(b2) => b2,
        Err(s) => return DipoleCommand::zero(s),
    };
    if !all_finite(torque_b_nm) {
        return DipoleCommand::zero(Status::DEMAND_INVALID);
    }
    let l = lin3::scale(&lin3::cross(&mag.b_field_b_t, torque_b_nm), T::one() / b2);
    limit(cfg, &l, Status::OK)
}

/// Seed B eq. (1): torque `L×B` (N·m) of dipole `L` (A·m²) in field `B` (T), both in body axes.
///
/// ```
/// use adcs_core::actuation::dipole::realized_torque;
/// use nalgebra::Vector3;
/// let t = realized_torque(&Vector3::new(1.0_f32, 0.0, 0.0), &Vector3::new(0.0, 2.0, 0.0));
/// assert_eq!(t, Vector3::new(0.0, 0.0, 2.0));
/// ```
#[inline]
pub fn realized_torque<T: Real>(dipole_b_am2: &Vector3<T>, b_field_b_t: &Vector3<T>) -> Vector3<T> {
    lin3::cross(dipole_b_am2, b_field_b_t)
}

/// Seed B eq. (6): the part of `u` a magnetorquer can make, `u − (u·B)B/|B|²`; `None` for a zero or
/// non-finite field.
///
/// ```
/// use adcs_core::actuation::dipole::projected_torque;
/// use nalgebra::Vector3;
/// let p = projected_torque(&Vector3::new(1.0_f64, 2.0, 3.0), &Vector3::new(0.0, 0.0, 5.0)).unwrap();
/// assert_eq!(p, Vector3::new(1.0, 2.0, 0.0));
/// assert!(projected_torque(&Vector3::new(1.0_f64, 0.0, 0.0), &Vector3::zeros()).is_none());
/// ```
#[inline]
pub fn projected_torque<T: Real>(u: &Vector3<T>, b_field_b_t: &Vector3<T>) -> Option<Vector3<T>> {
    let b2 = lin3::norm_sq(b_field_b_t);
    if !(b2.is_finite() && b2 > T::zero() && all_finite(u)) {
        return None;
    }
    Some(lin3::axpy(
        u,
        -(lin3::dot(u, b_field_b_t) / b2),
        b_field_b_t,
    ))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use proptest::prelude::*;

    pub(crate) fn any_f32() -> impl Strategy<Value = f32> {
        any::<u32>().prop_map(f32::from_bits)
    }

    pub(crate) fn v3() -> impl Strategy<Value = Vector3<f32>> {
        (any_f32(), any_f32(), any_f32()).prop_map(|(x, y, z)| Vector3::new(x, y, z))
    }

    pub(crate) fn within(v: &Vector3<f32>, lim: &Vector3<f32>) -> bool {
        all_finite(v) && v.x.abs() <= lim.x && v.y.abs() <= lim.y && v.z.abs() <= lim.z
    }

    fn mag(b: Vector3<f64>) -> MagSample<f64> {
        MagSample {
            b_field_b_t: b,
            valid: true,
        }
    }

    #[test]
    fn realized_torque_is_projection_off_b() {
        // Literal vectors, unsaturated: L×B must equal u − (u·B)B/|B|² to 1e-18 N·m (rounding of 1e-5-size
        // values), and L must be ⟂ B (no wasted dipole along the field).
        let cfg = DipoleConfig::new(Vector3::repeat(100.0), 1e-7).unwrap();
        let b = Vector3::new(2.1e-5, -1.3e-5, 3.7e-5);
        let u = Vector3::new(3e-6, 7e-6, -2e-6);
        let cmd = allocate(&cfg, &u, &mag(b));
        let tau = realized_torque(&cmd.dipole_b_am2, &b);
        let b2 = b.norm_squared();
        let expected = u - b * (u.dot(&b) / b2);
        assert!((tau - expected).norm() < 1e-18, "{tau} {expected}");
        assert!(
            cmd.dipole_b_am2.dot(&b).abs() < 1e-15 * cmd.dipole_b_am2.norm() * b.norm() + 1e-20
        );
        assert_eq!(projected_torque(&u, &b).unwrap(), expected);
        // A torque ⟂ B is reproduced exactly (to 1e-18): the sign of the cross product matters here.
        let u_perp = expected;
        let cmd2 = allocate(&cfg, &u_perp, &mag(b));
        assert!((realized_torque(&cmd2.dipole_b_am2, &b) - u_perp).norm() < 1e-18);
        assert!(cmd.status.is_ok());
    }

    #[test]
    fn saturation_keeps_direction() {
        // Limits 0.1 A·m² per axis, demand needs ~1 A·m²: the dipole is scaled, its direction equal to the
        // unsaturated one to 1e-12 (relative rounding), and the largest component is exactly at its limit.
        let big = DipoleConfig::new(Vector3::repeat(1e3), 1e-7).unwrap();
        let cfg = DipoleConfig::new(Vector3::new(0.1, 0.1, 0.05), 1e-7).unwrap();
        let b = Vector3::new(0.0, 3e-5, 1e-5);
        let u = Vector3::new(3e-5, 0.0, 1e-5);
        let free = allocate(&big, &u, &mag(b)).dipole_b_am2;
        let sat = allocate(&cfg, &u, &mag(b));
        assert!(sat.status.contains(Status::SATURATED));
        let d = sat.dipole_b_am2;
        assert!((d.normalize() - free.normalize()).norm() < 1e-12);
        assert!((d.x.abs() - 0.1).abs() < 1e-15 || (d.z.abs() - 0.05).abs() < 1e-15);
        assert!(d.x.abs() <= 0.1 && d.y.abs() <= 0.1 && d.z.abs() <= 0.05);
    }

    #[test]
    fn degenerate_field_and_demand() {
        let cfg = DipoleConfig::new(Vector3::repeat(0.1), 1e-7).unwrap();
        let u = Vector3::new(1e-6, 0.0, 0.0);
        // Zero field.
        let c = allocate(&cfg, &u, &mag(Vector3::zeros()));
        assert!(c.status.contains(Status::FIELD_WEAK | Status::ZEROED));
        // Tiny field just under the guard.
        let c = allocate(&cfg, &u, &mag(Vector3::new(0.0, 9.9e-8, 0.0)));
        assert!(c.status.contains(Status::FIELD_WEAK) && c.dipole_b_am2 == Vector3::zeros());
        // Flag off.
        let c = allocate(
            &cfg,
            &u,
            &MagSample {
                b_field_b_t: Vector3::new(0.0, 3e-5, 0.0),
                valid: false,
            },
        );
        assert!(c.status.contains(Status::FIELD_INVALID));
        // NaN demand.
        let c = allocate(
            &cfg,
            &Vector3::new(f64::NAN, 0.0, 0.0),
            &mag(Vector3::new(0.0, 3e-5, 0.0)),
        );
        assert!(c.status.contains(Status::DEMAND_INVALID) && c.dipole_b_am2 == Vector3::zeros());
        // Demand along B: nothing can be made; the dipole is zero but the status is nominal.
        let c = allocate(
            &cfg,
            &Vector3::new(0.0, 1e-6, 0.0),
            &mag(Vector3::new(0.0, 3e-5, 0.0)),
        );
        assert!(c.status.is_ok() && c.dipole_b_am2.norm() == 0.0);
    }

    #[test]
    fn f32_matches_f64() {
        // Relative 1e-6: a cross product and one division in f32 (ε = 1.2e-7).
        let b = Vector3::new(2.1e-5, -1.3e-5, 3.7e-5);
        let u = Vector3::new(3e-6, 7e-6, -2e-6);
        let c64 = DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap();
        let c32 = DipoleConfig::new(Vector3::repeat(10.0_f32), 1e-7).unwrap();
        let a = allocate(&c64, &u, &mag(b)).dipole_b_am2;
        let m32 = MagSample {
            b_field_b_t: b.cast::<f32>(),
            valid: true,
        };
        let f = allocate(&c32, &u.cast::<f32>(), &m32).dipole_b_am2;
        assert!((a - f.cast::<f64>()).norm() < 1e-6 * a.norm());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_finite_and_limited(u in v3(), b in v3(), valid in any::<bool>()) {
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = DipoleConfig::new(lim, 1e-7).unwrap();
            let cmd = allocate(&cfg, &u, &MagSample { b_field_b_t: b, valid });
            prop_assert!(within(&cmd.dipole_b_am2, &lim));
            if !valid || !all_finite(&b) || !all_finite(&u) {
                prop_assert!(cmd.dipole_b_am2 == Vector3::zeros() && cmd.status.contains(Status::ZEROED));
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn fit_box_equals_test_then_saturate_box_exact(v in v3(), l in v3(), w in prop::array::uniform3(-1.0f32..1.0)) {
            // fit_box against the sequence it replaces (all_finite, the inside test, saturate_box_exact),
            // for arbitrary-bit vectors and ordinary ones, with any valid limit (finite, > 0). Tolerance:
            // none, the same operations in the same order.
            let lim = l.map(|x| if x.is_finite() && x.abs() > 0.0 { x.abs() } else { 0.5 });
            for x in [v, Vector3::from(w), Vector3::from(w) * 1e30] {
                let expected = if !all_finite(&x) {
                    Boxed::NonFinite
                } else if x.x.abs() > lim.x || x.y.abs() > lim.y || x.z.abs() > lim.z {
                    Boxed::Scaled(saturate_box_exact(&x, &lim))
                } else {
                    Boxed::Inside(x)
                };
                let got = fit_box(&x, &lim);
                match (got, expected) {
                    (Boxed::Inside(a), Boxed::Inside(b)) | (Boxed::Scaled(a), Boxed::Scaled(b)) => {
                        prop_assert!(a.iter().zip(b.iter()).all(|(p, q)| p.to_bits() == q.to_bits()));
                    }
                    (Boxed::NonFinite, Boxed::NonFinite) => {}
                    _ => prop_assert!(false, "{:?} vs {:?}", got, expected),
                }
            }
        }
    }
}
