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
use crate::actuation::DipoleCommand;
use crate::error::{ConfigError, check};
use crate::math::lin3;
use crate::math::vector::{all_finite, saturate_box};
use crate::sample::MagSample;
use crate::sample::Status;
use nalgebra::Vector3;

/// Validated allocation parameters.
///
/// ```
/// use adcs_core::actuation::dipole::DipoleConfig;
/// use nalgebra::Vector3;
/// use adcs_core::actuation::{dipole::allocate, MagSample};
/// let cfg = DipoleConfig::new(Vector3::repeat(0.2_f64), 1e-7).unwrap();
/// // The minimum-norm dipole m = B × τ / |B|² (τ ⟂ B): B = 20 µT along z, τ = 1 µN·m along x gives
/// // m = (0, 2e-11, 0) / 4e-10 = (0, 0.05, 0) A·m², within the 0.2 A·m² limits.
/// let mag = MagSample { b_field_b_t: Vector3::new(0.0, 0.0, 2e-5), valid: true };
/// let m = allocate(&cfg, &Vector3::new(1e-6, 0.0, 0.0), &mag).dipole_b_am2;
/// assert!((m - Vector3::new(0.0, 0.05, 0.0)).norm() < 1e-15); // a few roundings of 0.05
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
    /// # use adcs_core::actuation::{dipole::allocate, MagSample};
    /// # use nalgebra::Vector3;
    /// let cfg = DipoleConfig::new(Vector3::new(0.1_f64, 0.2, 0.3), 1e-7).unwrap();
    /// // A demand 100 times what the rods make (m = B × τ / |B|² = (0, 5, 0) A·m²) is scaled into the
    /// // box, direction kept: y at its 0.2 A·m² limit.
    /// let mag = MagSample { b_field_b_t: Vector3::new(0.0, 0.0, 2e-5), valid: true };
    /// let m = allocate(&cfg, &Vector3::new(1e-4, 0.0, 0.0), &mag).dipole_b_am2;
    /// assert!((m - Vector3::new(0.0, 0.2, 0.0)).norm() < 1e-15);
    /// ```
    pub fn max_dipole_b_am2(&self) -> Vector3<T> {
        self.max_dipole_b_am2
    }

    /// Field guard, T.
    ///
    /// ```
    /// # use adcs_core::actuation::dipole::DipoleConfig;
    /// # use adcs_core::actuation::{dipole::field_norm2, MagSample};
    /// # use adcs_core::control::Status;
    /// # use nalgebra::Vector3;
    /// let cfg = DipoleConfig::new(Vector3::repeat(0.1_f64), 1e-7).unwrap();
    /// // 50 nT, far below low Earth orbit's ≥ 20 µT: too weak to allocate against.
    /// let weak = MagSample { b_field_b_t: Vector3::new(5e-8, 0.0, 0.0), valid: true };
    /// assert_eq!(field_norm2(&cfg, &weak), Err(Status::FIELD_WEAK));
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
#[inline]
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

/// The dipole allocation of [`allocate`] with rods marked failed (`failed[k]`: the rod along body axis
/// `k` = x, y, z cannot be driven): the least-squares re-allocation over the healthy rods, then the per-axis
/// limits with direction-preserving scaling. Status always contains `DEGRADED` when a rod is failed; with
/// no rod failed this is exactly [`allocate`].
///
/// * **One rod failed** (axis `k`): realizable dipoles lie in the plane of the two healthy rods. The `m`
///   in that plane minimizing `|m×B − u|` solves the 2-unknown normal equations, Gram matrix
///   `|B|²I − b bᵀ` (`b` = the two healthy components of `B`) with determinant `|B|²B_k²`; the solution
///   is `m* = L − (L_k/B_k)·B` with `L = B×u/|B|²` (eq. (5)): the failed component is removed by adding a
///   multiple of `B`, which makes no torque, so the realized torque is still eq. (6)'s `u − (u·B)B/|B|²`,
///   the optimum of three rods. See `one_failed_solution_solves_the_normal_equations`.
/// * **Limits**: unsaturated, `m*` is returned (it is the optimum). Saturated, scaling `m*` shrinks the
///   whole torque, which is poor when `B` lies near the healthy plane: `m*` then spends `|L_k/B_k|·|b|` of
///   dipole along `b` (the healthy-plane part of `B`) for a torque that shrinks with `B_k`. NOTE: so the
///   zeroing allocation `m₀` (eq. (5) with `L_k` dropped) is also limited, and the
///   candidate with the smaller realized torque error `|m×B − u|` is returned (compared in closed form).
///   The result is never worse than zeroing the failed rod (property test
///   `reallocation_never_worse_than_zeroing`), and strictly better whenever `m*` fits. It is not the
///   exact box-constrained optimum (a small quadratic program; e.g. the farthest point inside the box on
///   the segment from `m₀` to `m*`, along which the error falls, can do better): the probe's budget for
///   the allocation (200 instructions) does not leave room for it.
/// * **Degenerate geometry**: `B_k = 0` (`B` in the healthy plane; only torque along `e_k` is possible):
///   `m₀` is then the exact optimum, the minimum-norm `u_k (B×e_k)/|B|²`. `B` along the failed rod: the
///   healthy plane is ⟂ `B` and `m* = L`, nothing is lost.
/// * **Two rods failed** (healthy axis `i`): `m = μ e_i` with `μ = (B×u)_i/(|B|² − B_i²)`, clamped to the
///   limit; the error is a convex parabola in `μ`, so the clamp is the constrained optimum. `B` along the
///   healthy rod: no torque is possible, zero with `GEOMETRY_DEGENERATE`.
/// * **Three rods failed**: zero, `DEGRADED | ZEROED`.
///
/// ```
/// use adcs_core::actuation::{dipole::{allocate_with_failed, realized_torque, DipoleConfig}, MagSample};
/// use adcs_core::control::Status;
/// use nalgebra::Vector3;
/// let cfg = DipoleConfig::new(Vector3::repeat(10.0_f64), 1e-7).unwrap();
/// let mag = MagSample { b_field_b_t: Vector3::new(1e-5, -2e-5, 3e-5), valid: true };
/// let u = Vector3::new(2e-6, 1e-6, 0.0);                       // u ⟂ B: all of it can be made
/// let cmd = allocate_with_failed(&cfg, &u, &mag, [false, false, true]);
/// assert_eq!(cmd.dipole_b_am2.z, 0.0);                         // the z rod is not used
/// assert!((realized_torque(&cmd.dipole_b_am2, &mag.b_field_b_t) - u).norm() < 1e-18);
/// assert!(cmd.status.contains(Status::DEGRADED));
/// ```
#[inline]
pub fn allocate_with_failed<T: Real>(
    cfg: &DipoleConfig<T>,
    torque_b_nm: &Vector3<T>,
    mag: &MagSample<T>,
    failed: [bool; 3],
) -> DipoleCommand<T> {
    let [fx, fy, fz] = failed;
    if !(fx || fy || fz) {
        return allocate(cfg, torque_b_nm, mag);
    }
    reallocate(cfg, torque_b_nm, mag, failed)
}

/// `v` with component `k` (0, 1, 2 = x, y, z) set to zero.
#[inline(always)]
fn drop_axis<T: Real>(v: &Vector3<T>, k: u8) -> Vector3<T> {
    let z = T::zero();
    match k {
        0 => Vector3::new(z, v.y, v.z),
        1 => Vector3::new(v.x, z, v.z),
        _ => Vector3::new(v.x, v.y, z),
    }
}

/// Component `k` of `v`.
#[inline(always)]
fn axis<T: Real>(v: &Vector3<T>, k: u8) -> T {
    match k {
        0 => v.x,
        1 => v.y,
        _ => v.z,
    }
}

/// The failed-rod part of [`allocate_with_failed`], out of line (the healthy path stays [`allocate`]).
#[inline]
fn reallocate<T: Real>(
    cfg: &DipoleConfig<T>,
    torque_b_nm: &Vector3<T>,
    mag: &MagSample<T>,
    failed: [bool; 3],
) -> DipoleCommand<T> {
    let st = Status::DEGRADED;
    let b2 = match field_norm2(cfg, mag) {
        Ok(b2) => b2,
        Err(s) => return DipoleCommand::zero(st | s),
    };
    if !all_finite(torque_b_nm) {
        return DipoleCommand::zero(st | Status::DEMAND_INVALID);
    }
    let b = &mag.b_field_b_t;
    let lim = &cfg.max_dipole_b_am2;
    let c = lin3::cross(b, torque_b_nm); // B×u
    // (one failed rod?, the failed axis or the healthy one)
    let (plane, k) = match failed {
        [true, true, true] => return DipoleCommand::zero(st),
        [true, false, false] => (true, 0),
        [false, true, false] => (true, 1),
        [false, false, true] => (true, 2),
        [false, true, true] => (false, 0),
        [true, false, true] => (false, 1),
        _ => (false, 2),
    };
    let boxed = if plane {
        fit_plane(b, &c, lim, b2, k)
    } else {
        fit_axis(b, &c, lim, k)
    };
    match boxed {
        Some(Boxed::Inside(m)) => DipoleCommand {
            dipole_b_am2: m,
            status: st,
        },
        Some(Boxed::Scaled(m)) => DipoleCommand {
            dipole_b_am2: m,
            status: st | Status::SATURATED,
        },
        Some(Boxed::NonFinite) => DipoleCommand::zero(st | Status::OVERFLOW),
        // B along the only healthy rod: no torque possible.
        None => DipoleCommand::zero(st | Status::GEOMETRY_DEGENERATE),
    }
}

/// Direction-preserving scale `s ∈ (0, 1]` into the box (the sequence of [`saturate_box`]); `None` for a
/// non-finite input. Limits validated `> 0`.
#[inline]
fn box_scale<T: Real>(v: &Vector3<T>, lim: &Vector3<T>) -> Option<T> {
    let (ax, ay, az) = (v.x.abs(), v.y.abs(), v.z.abs());
    let one = T::one();
    if ax <= lim.x && ay <= lim.y && az <= lim.z {
        return Some(one);
    }
    if !all_finite(v) {
        return None;
    }
    let mut s = one;
    if ax > lim.x {
        s = lim.x / ax;
    }
    if ay * s > lim.y {
        s = lim.y / ay;
    }
    if az * s > lim.z {
        s = lim.z / az;
    }
    Some(s)
}

/// `v·s` clamped to the limits: with `s` from [`box_scale`], [`saturate_box_exact`]'s result.
#[inline]
fn scaled<T: Real>(v: &Vector3<T>, s: T, lim: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        clamp_sym(v.x * s, lim.x),
        clamp_sym(v.y * s, lim.y),
        clamp_sym(v.z * s, lim.z),
    )
}

/// One failed rod, axis `k` (`c = B×u`): see [`allocate_with_failed`].
///
/// The two candidates' torque errors are compared in closed form (common term `|u_∥|²` dropped; with
/// `u_⊥ = L×B`: `|u_⊥|² = |L|²|B|²`, `u_⊥·(e_k×B) = L_k|B|²`, `|e_k×B|² = |b|²`): `m*` scaled by `σ`:
/// `(1−σ)²|L|²|B|²`; `m₀` scaled by `σ₀`: `(1−σ₀)²|L|²|B|² + 2(1−σ₀)σ₀ L_k²|B|² + σ₀² L_k²|b|²`.
#[inline(never)]
fn fit_plane<T: Real>(
    b: &Vector3<T>,
    c: &Vector3<T>,
    lim: &Vector3<T>,
    b2: T,
    k: u8,
) -> Option<Boxed<T>> {
    let one = T::one();
    // L = B×u/|B|² (eq. (5)); the zeroing candidate m₀ = L without its failed component.
    let l = lin3::scale(c, one / b2);
    let m0 = drop_axis(&l, k);
    let (lk, bk) = (axis(&l, k), axis(b, k));
    // The least-squares optimum m* = L − (L_k/B_k)·B, its failed component exactly 0.
    let full = drop_axis(&lin3::axpy(&l, -(lk / bk), b), k);
    let s0 = box_scale(&m0, lim);
    // (chosen dipole, its scale into the box)
    let (m, s) = match (box_scale(&full, lim), s0) {
        // Unsaturated: the optimum itself, no comparison needed.
        (Some(sf), _) if sf == one => return Some(Boxed::Inside(full)),
        (Some(sf), Some(s0)) => {
            let lk2b2 = lk * lk * b2;
            let perp2 = lin3::norm_sq(&l) * b2; // |u_⊥|²
            let bp2 = b2 - bk * bk; // |b|², B in the healthy plane
            let (qf, q0) = (one - sf, one - s0);
            let e_full = qf * qf * perp2;
            let e_zero = q0 * q0 * perp2 + (q0 + q0) * s0 * lk2b2 + s0 * s0 * lk * lk * bp2;
            // The smaller torque error wins: never worse than zeroing the failed rod.
            if e_zero < e_full {
                (m0, s0)
            } else {
                (full, sf)
            }
        }
        (Some(sf), None) => (full, sf),
        // B_k = 0 (L_k/B_k infinite or 0/0) or so small that m* overflows: only m₀ is available, the
        // exact optimum for B_k = 0.
        (None, Some(s0)) => (m0, s0),
        (None, None) => return Some(Boxed::NonFinite),
    };
    Some(if s == one {
        Boxed::Inside(m)
    } else {
        Boxed::Scaled(scaled(&m, s, lim))
    })
}

/// Two failed rods, healthy axis `i` (`c = B×u`): see [`allocate_with_failed`]. `None`: `B` along the
/// healthy rod.
#[inline(never)]
fn fit_axis<T: Real>(b: &Vector3<T>, c: &Vector3<T>, lim: &Vector3<T>, i: u8) -> Option<Boxed<T>> {
    // |e_i × B|² = the two other components squared (not |B|² − B_i²: no cancellation);
    // c_i = (B×u)_i = (e_i×B)·u.
    let a2 = lin3::norm_sq(&drop_axis(b, i));
    if a2 <= T::zero() {
        return None;
    }
    let mu = axis(c, i) / a2;
    let l = axis(lim, i);
    let on_axis = |x: T| {
        let z = T::zero();
        match i {
            0 => Vector3::new(x, z, z),
            1 => Vector3::new(z, x, z),
            _ => Vector3::new(z, z, x),
        }
    };
    // One axis: the clamp is the direction-preserving scaling, and the constrained optimum.
    Some(if mu.abs() <= l {
        Boxed::Inside(on_axis(mu))
    } else if mu.is_finite() {
        Boxed::Scaled(on_axis(clamp_sym(mu, l)))
    } else {
        Boxed::NonFinite
    })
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

    // ---- re-allocation with failed rods --------------------------------------------------------------

    /// The naive allocation, the baseline the re-allocation must never be worse than: three rods, the
    /// failed components zeroed, then limited (`m₀` of the `allocate_with_failed` doc).
    fn zeroing(
        cfg: &DipoleConfig<f64>,
        u: &Vector3<f64>,
        b: &Vector3<f64>,
        failed: [bool; 3],
    ) -> Vector3<f64> {
        let mut l = allocate(
            &DipoleConfig::new(Vector3::repeat(1e30), 1e-7).unwrap(),
            u,
            &mag(*b),
        )
        .dipole_b_am2;
        for (k, f) in failed.iter().enumerate() {
            if *f {
                l[k] = 0.0;
            }
        }
        limit(cfg, &l, Status::OK).dipole_b_am2
    }

    fn err(m: &Vector3<f64>, b: &Vector3<f64>, u: &Vector3<f64>) -> f64 {
        (m.cross(b) - u).norm()
    }

    #[test]
    fn one_failed_solution_solves_the_normal_equations() {
        // Independent check: the 2×2 normal equations AᵀA m = Aᵀu with the columns e_i×B, e_j×B (nalgebra
        // cross products, Matrix2 inverse), for each failed axis, against allocate_with_failed. Tolerance
        // 1e-12 relative on the dipole (a 2×2 solve of condition |B|²/B_k² ≈ 10 in f64), 1e-18 N·m on the
        // torque (rounding of 1e-6-size values), which must also be eq. (6)'s projection u − (u·B)B/|B|².
        let cfg = DipoleConfig::new(Vector3::repeat(100.0), 1e-7).unwrap();
        let b = Vector3::new(2.1e-5, -1.3e-5, 3.7e-5);
        let u = Vector3::new(3e-6, 7e-6, -2e-6);
        let proj = projected_torque(&u, &b).unwrap();
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let ai = Vector3::ith(i, 1.0).cross(&b);
            let aj = Vector3::ith(j, 1.0).cross(&b);
            let g = nalgebra::Matrix2::new(ai.dot(&ai), ai.dot(&aj), aj.dot(&ai), aj.dot(&aj));
            let x = g.try_inverse().unwrap() * nalgebra::Vector2::new(ai.dot(&u), aj.dot(&u));
            let mut failed = [false; 3];
            failed[k] = true;
            let c = allocate_with_failed(&cfg, &u, &mag(b), failed);
            let m = c.dipole_b_am2;
            assert_eq!(m[k], 0.0);
            assert!(
                (m[i] - x[0]).abs() < 1e-12 * x.norm() && (m[j] - x[1]).abs() < 1e-12 * x.norm()
            );
            assert!((realized_torque(&m, &b) - proj).norm() < 1e-18);
            assert_eq!(c.status, Status::DEGRADED);
        }
    }

    #[test]
    fn zeroing_is_strictly_worse_than_reallocation() {
        // z rod failed, B = (1, −2, 3)e-5 T, u = (2, 1, 0)e-6 N·m (⟂ B: three rods make all of it).
        // L = B×u/|B|² = (−3, 6, 5)e-11/1.4e-9 = (−0.02143, 0.04286, 0.03571) A·m². Zeroing L_z leaves the
        // torque error |L_z|·|e_z×B| = 0.03571 × 2.236e-5 = 7.99e-7 N·m (36% of |u| = 2.236e-6).
        // Re-allocation m* = L − (L_z/B_z)B = (−1/30, 1/15, 0) A·m² makes u exactly (error < 1e-18, the
        // rounding of 1e-6-size values). Limits 10 A·m²: nothing saturates.
        let cfg = DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap();
        let b = Vector3::new(1e-5, -2e-5, 3e-5);
        let u = Vector3::new(2e-6, 1e-6, 0.0);
        let failed = [false, false, true];
        let old = zeroing(&cfg, &u, &b, failed);
        let e_old = err(&old, &b, &u);
        assert!((e_old - 7.986e-7).abs() < 1e-10, "{e_old}");
        let c = allocate_with_failed(&cfg, &u, &mag(b), failed);
        assert!((c.dipole_b_am2 - Vector3::new(-1.0 / 30.0, 1.0 / 15.0, 0.0)).norm() < 1e-12);
        let e_new = err(&c.dipole_b_am2, &b, &u);
        assert!(e_new < 1e-18 && e_new < e_old, "{e_new}");
        assert_eq!(c.status, Status::DEGRADED);
        // f32 within 2e-6 relative of f64 (a cross product, two divisions and a multiply-add in f32).
        let c32 = DipoleConfig::new(Vector3::repeat(10.0_f32), 1e-7).unwrap();
        let m32 = MagSample {
            b_field_b_t: b.cast::<f32>(),
            valid: true,
        };
        let f = allocate_with_failed(&c32, &u.cast::<f32>(), &m32, failed).dipole_b_am2;
        assert!((f.cast::<f64>() - c.dipole_b_am2).norm() < 2e-6 * c.dipole_b_am2.norm());
    }

    #[test]
    fn field_in_the_healthy_plane_gives_the_normal_torque() {
        // Degenerate case B_k = 0 (z failed, B in the x–y plane): every in-plane dipole makes torque along
        // e_z only, so the optimum is (0, 0, u_z) = (0, 0, 5e-7) N·m, with the minimum-norm dipole
        // u_z (B×e_z)/|B|² (⟂ B). Tolerance 1e-18 N·m / 1e-12 A·m² (rounding).
        let cfg = DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap();
        let b = Vector3::new(2e-5, -1e-5, 0.0);
        let u = Vector3::new(1e-6, 2e-6, 5e-7);
        let c = allocate_with_failed(&cfg, &u, &mag(b), [false, false, true]);
        let m = c.dipole_b_am2;
        assert!((realized_torque(&m, &b) - Vector3::new(0.0, 0.0, 5e-7)).norm() < 1e-18);
        let min_norm = b.cross(&Vector3::z()) * (5e-7 / b.norm_squared());
        assert!((m - min_norm).norm() < 1e-12, "{m} {min_norm}");
        assert_eq!(c.status, Status::DEGRADED);
    }

    #[test]
    fn field_along_the_failed_rod_loses_nothing() {
        // Degenerate case b = 0 (B along the failed z rod): the healthy plane is ⟂ B, so eq. (5)'s L is
        // already in it and the torque is the full projection (1, −2, 0)e-6 N·m. Tolerance 1e-18 N·m.
        let cfg = DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap();
        let b = Vector3::new(0.0, 0.0, 3e-5);
        let u = Vector3::new(1e-6, -2e-6, 4e-6);
        let c = allocate_with_failed(&cfg, &u, &mag(b), [false, false, true]);
        assert!(
            (realized_torque(&c.dipole_b_am2, &b) - Vector3::new(1e-6, -2e-6, 0.0)).norm() < 1e-18
        );
        assert_eq!(c.dipole_b_am2.z, 0.0);
    }

    #[test]
    fn two_failed_single_axis_best_fit() {
        // Only the x rod: m = μ e_x, torque μ (e_x×B). Best fit: the projection of u on a = e_x×B,
        // μ = (B×u)_x/(B_y² + B_z²). B = (1, −2, 3)e-5, u = (3, 7, −2)e-6: (B×u)_x = B_y u_z − B_z u_y =
        // 4e-11 − 2.1e-10 = −1.7e-10, B_y² + B_z² = 1.3e-9, μ = −0.130769 A·m². Tolerance 1e-12 A·m², and
        // a 1-D scan of μ (±50% in 1% steps) never beats it (the error is a parabola in μ).
        let cfg = DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap();
        let b = Vector3::new(1e-5, -2e-5, 3e-5);
        let u = Vector3::new(3e-6, 7e-6, -2e-6);
        let c = allocate_with_failed(&cfg, &u, &mag(b), [false, true, true]);
        assert!((c.dipole_b_am2 - Vector3::new(-1.7 / 13.0, 0.0, 0.0)).norm() < 1e-12);
        assert_eq!(c.status, Status::DEGRADED);
        let e = err(&c.dipole_b_am2, &b, &u);
        for s in -50..=50 {
            let m = c.dipole_b_am2 * (1.0 + f64::from(s) * 0.01);
            assert!(err(&m, &b, &u) >= e - 1e-21);
        }
        // Saturated (limit 0.05 A·m²): μ clamps to −0.05, the constrained optimum; within the limit no μ
        // does better (scan of [−0.05, 0.05]).
        let small = DipoleConfig::new(Vector3::repeat(0.05), 1e-7).unwrap();
        let c = allocate_with_failed(&small, &u, &mag(b), [false, true, true]);
        assert_eq!(c.dipole_b_am2, Vector3::new(-0.05, 0.0, 0.0));
        assert_eq!(c.status, Status::DEGRADED | Status::SATURATED);
        let e = err(&c.dipole_b_am2, &b, &u);
        for s in -100..=100 {
            let m = Vector3::new(0.05 * f64::from(s) / 100.0, 0.0, 0.0);
            assert!(err(&m, &b, &u) >= e - 1e-21);
        }
        // Only the y rod, then only the z rod: the same formula in permuted axes (a y-rod or z-rod error
        // in the permutation would fail the torque check).
        for (failed, axis) in [([true, false, true], 1), ([true, true, false], 2)] {
            let c = allocate_with_failed(&cfg, &u, &mag(b), failed);
            let a = Vector3::ith(axis, 1.0).cross(&b);
            let best = a * (a.dot(&u) / a.norm_squared());
            assert!((realized_torque(&c.dipole_b_am2, &b) - best).norm() < 1e-18);
            assert!(
                (0..3)
                    .filter(|k| *k != axis)
                    .all(|k| c.dipole_b_am2[k] == 0.0)
            );
        }
    }

    #[test]
    fn two_failed_field_along_the_healthy_rod_and_three_failed() {
        // B along the only healthy rod: e_x×B = 0, no torque possible: zero with GEOMETRY_DEGENERATE.
        let cfg = DipoleConfig::new(Vector3::repeat(10.0), 1e-7).unwrap();
        let u = Vector3::new(3e-6, 7e-6, -2e-6);
        let c = allocate_with_failed(
            &cfg,
            &u,
            &mag(Vector3::new(3e-5, 0.0, 0.0)),
            [false, true, true],
        );
        assert_eq!(c.dipole_b_am2, Vector3::zeros());
        assert_eq!(
            c.status,
            Status::DEGRADED | Status::GEOMETRY_DEGENERATE | Status::ZEROED
        );
        // All three failed: zero, DEGRADED | ZEROED.
        let c = allocate_with_failed(&cfg, &u, &mag(Vector3::new(1e-5, -2e-5, 3e-5)), [true; 3]);
        assert_eq!(c.dipole_b_am2, Vector3::zeros());
        assert_eq!(c.status, Status::DEGRADED | Status::ZEROED);
        // Invalid field with a failed rod: the field's reason and DEGRADED.
        let c = allocate_with_failed(
            &cfg,
            &u,
            &mag(Vector3::new(f64::NAN, 0.0, 0.0)),
            [true, false, false],
        );
        assert_eq!(
            c.status,
            Status::DEGRADED | Status::FIELD_INVALID | Status::ZEROED
        );
    }

    #[test]
    fn saturated_one_failed_picks_the_better_candidate() {
        // z failed, limits 0.2 A·m², B = (1, −2, 3)e-5 T. Each case: within limits, z exactly 0, SATURATED,
        // and the expected candidate (numbers from a numpy evaluation of both candidates, each limited by
        // direction-preserving scaling). Tolerances 1e-12 A·m² / 1e-18 N·m (rounding).
        let cfg = DipoleConfig::new(Vector3::repeat(0.2), 1e-7).unwrap();
        let b = Vector3::new(1e-5, -2e-5, 3e-5);
        let f = [false, false, true];
        let check = |u: Vector3<f64>, dipole: Vector3<f64>, e_expected: f64| {
            let c = allocate_with_failed(&cfg, &u, &mag(b), f);
            assert_eq!(c.status, Status::DEGRADED | Status::SATURATED);
            assert!(
                (c.dipole_b_am2 - dipole).norm() < 1e-12,
                "{} {dipole}",
                c.dipole_b_am2
            );
            let e = err(&c.dipole_b_am2, &b, &u);
            assert!(
                (e - e_expected).abs() < 1e-18 + 1e-9 * e_expected,
                "{e} {e_expected}"
            );
            assert!(e <= err(&zeroing(&cfg, &u, &b, f), &b, &u) + 1e-18);
            e
        };
        // u = (−1, 1, 1)e-5 ⟂ B: m* = (−1/3, −1/3, 0) scaled by 0.6 makes 0.6u, error 0.4|u| = 6.928e-6;
        // zeroing (m₀ = (−0.357, −0.286, 0) scaled) leaves 7.899e-6: strictly worse.
        let u = Vector3::new(-1e-5, 1e-5, 1e-5);
        check(u, Vector3::new(-0.2, -0.2, 0.0), 0.4 * u.norm());
        assert!(err(&zeroing(&cfg, &u, &b, f), &b, &u) > 7.89e-6);
        // u = (2, −0.5, −1)e-5: here the limited m₀ = (0.25, 0.5, 0)·0.4 = (0.1, 0.2, 0) is the better one
        // (1.536e-5 against 1.604e-5 for m* = (1/6, 2/3, 0) scaled): the comparison picks it.
        let u = Vector3::new(2e-5, -5e-6, -1e-5);
        let e = check(u, Vector3::new(0.1, 0.2, 0.0), 1.536_229_149_573_722e-5);
        let l = b.cross(&u) / b.norm_squared();
        let full = limit(&cfg, &(l - b * (l.z / b.z)), Status::OK).dipole_b_am2;
        assert!(err(&full, &b, &u) > e + 6e-7);
        // B nearly in the x–y plane (B_z = 1e-7 T): scaled, m* would leave 1.82e-6 of |u| = 2.01e-6 N·m
        // undone; the zeroing candidate (error 2.24e-7 N·m) is returned.
        let b = Vector3::new(2e-5, -1e-5, 1e-7);
        let u = Vector3::new(1e-7, 2e-7, 2e-6);
        let c = allocate_with_failed(&cfg, &u, &mag(b), f);
        let e = err(&c.dipole_b_am2, &b, &u);
        let l = b.cross(&u) / b.norm_squared();
        let full = limit(&cfg, &(l - b * (l.z / b.z)), Status::OK).dipole_b_am2;
        assert!(
            e < 0.13 * u.norm() && err(&full, &b, &u) > 0.9 * u.norm(),
            "{e}"
        );
        assert!((e - err(&zeroing(&cfg, &u, &b, f), &b, &u)).abs() < 1e-18);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100_000))]
        #[test]
        fn any_bits_with_failed_rods_finite_limited_and_masked(u in v3(), b in v3(), valid in any::<bool>(),
                                                             failed in any::<[bool; 3]>()) {
            let lim = Vector3::new(0.2_f32, 0.1, 0.3);
            let cfg = DipoleConfig::new(lim, 1e-7).unwrap();
            let mag = MagSample { b_field_b_t: b, valid };
            let cmd = allocate_with_failed(&cfg, &u, &mag, failed);
            prop_assert!(within(&cmd.dipole_b_am2, &lim));
            for (k, f) in failed.iter().enumerate() {
                if *f { prop_assert!(cmd.dipole_b_am2[k] == 0.0); }
            }
            if failed.iter().any(|f| *f) {
                prop_assert!(cmd.status.contains(Status::DEGRADED));
            } else {
                prop_assert_eq!(cmd, allocate(&cfg, &u, &mag));
            }
        }

        #[test]
        fn reallocation_never_worse_than_zeroing(u in prop::array::uniform3(-1e-5f64..1e-5),
                                                 b in prop::array::uniform3(-5e-5f64..5e-5),
                                                 k in 0usize..3, lim in 0.01f64..1.0) {
            // Realistic magnitudes, saturated or not: the torque error of the re-allocation is at most the
            // zeroing approach's (both limited to the same box). Tolerance 1e-9 relative to |u| (rounding
            // of the candidates' comparison).
            let (u, b) = (Vector3::from(u), Vector3::from(b));
            prop_assume!(b.norm() > 1e-6);
            let cfg = DipoleConfig::new(Vector3::repeat(lim), 1e-7).unwrap();
            let mut failed = [false; 3];
            failed[k] = true;
            let c = allocate_with_failed(&cfg, &u, &mag(b), failed);
            let e_new = err(&c.dipole_b_am2, &b, &u);
            let e_old = err(&zeroing(&cfg, &u, &b, failed), &b, &u);
            prop_assert!(e_new <= e_old + 1e-9 * u.norm(), "{} > {}", e_new, e_old);
        }
    }
}
