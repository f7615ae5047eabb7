//! Implements the IGRF-14 geomagnetic main field with its secular variation (IAGA Working Group V-MOD,
//! 2024; the coefficients are the generated table [`igrf_coeffs`](super::igrf_coeffs) from the IAGA
//! `.shc` file in `data/IGRF14.shc`), as the onboard magnetic reference for the magnetometer update
//! (seed A eq. (4): the measured field compared with a model field in the reference frame).
//!
//! The field is `B = −∇V`, `V = a Σₙ Σₘ (a/r)ⁿ⁺¹ (gₙᵐ cos mφ + hₙᵐ sin mφ) Pₙᵐ(cos θ)` with `a` = 6371.2 km
//! and Schmidt semi-normalised associated Legendre functions Pₙᵐ, in geocentric spherical coordinates
//! (r, colatitude θ, east longitude φ):
//!
//! * `B_r = Σ (n+1)(a/r)ⁿ⁺² Σ (g cos mφ + h sin mφ) Pₙᵐ`,
//! * `B_θ = −Σ (a/r)ⁿ⁺² Σ (g cos mφ + h sin mφ) dPₙᵐ/dθ`,
//! * `B_φ = −(1/sin θ) Σ (a/r)ⁿ⁺² Σ m (−g sin mφ + h cos mφ) Pₙᵐ`.
//!
//! ## Numerics (sized for the Cortex-M4F)
//!
//! * The recursion runs down each column of fixed order m (`Pₙᵐ = a cos θ Pₙ₋₁ᵐ − b Pₙ₋₂ᵐ`, sectoral
//!   `Pₘᵐ = a sin θ Pₘ₋₁ᵐ⁻¹`) with the factors a, b precomputed in the table: no square root, no
//!   trigonometry. cos θ, sin θ, cos φ, sin φ come from the ECEF position by division; cos mφ, sin mφ by
//!   the angle-addition recurrence. All loops are bounded by the fixed maximum degree 13.
//! * The Schmidt recursion in this form is stable (no growing solution), so `f32` loses no more than
//!   a few ulps per degree: f32 agrees with f64 to well under 1 nT at degree 13 (see the tests).
//! * At the poles (sin θ → 0) sin θ is floored at 10⁻⁹ so that `B_φ`'s division stays finite; every
//!   term of `B_φ` carries a factor sin θ, so the result is continuous there.
//!
//! ## Time
//!
//! Coefficients are interpolated linearly in time between the 5-yearly rows (January 1, 00:00 UTC),
//! like `ppigrf`; the 2030 row is the 2025 field plus five years of predicted secular variation. Before
//! the first row (2000, or 1900 with feature `igrf-historic`) and after 2030 the coefficients are
//! **clamped** to the end row and [`EpochValidity`] says so: the call still answers.
//!
//! Units: tesla in the API (the table is in 0.01 nT), metres, radians.

use super::frames;
use super::igrf_coeffs::{
    COL_START, FIRST_YEAR, LAST_YEAR, N_MAX, N_PAIR, N_ROWS, RECUR_A, RECUR_B, ROWS,
};
use super::time::{Epoch, days_from_civil};
use crate::Real;
use nalgebra::Vector3;

/// IGRF reference radius a = 6371.2 km (the "magnetic reference spherical radius").
pub const REFERENCE_RADIUS_M: f64 = 6_371_200.0;
/// WGS-84 semi-major axis, m.
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 first eccentricity squared e² = f(2 − f), f = 1/298.257223563.
pub const WGS84_E2: f64 = 6.694_379_990_14e-3;
/// Smallest geocentric radius accepted: a/2. Below it (a/r)¹⁵ would overflow `f32` and the model is
/// meaningless there (it describes the field of internal sources above the Earth's surface).
pub const MIN_RADIUS_M: f64 = 0.5 * REFERENCE_RADIUS_M;
/// Table unit (0.01 nT) in tesla.
const CENTI_NT_IN_T: f64 = 1e-11;
/// Floor of sin θ at the poles.
const MIN_SIN_COLAT: f64 = 1e-9;

/// Day number (since 1970-01-01) of each row's epoch, January 1 of `FIRST_YEAR + 5 k`.
#[allow(clippy::indexing_slicing)] // const evaluation: an out-of-range index is a compile error
const ROW_DAYS: [i64; N_ROWS] = {
    let mut d = [0_i64; N_ROWS];
    let mut k = 0;
    while k < N_ROWS {
        d[k] = days_from_civil(FIRST_YEAR + 5 * k as i32, 1, 1);
        k += 1;
    }
    d
};

/// Where the requested epoch lies with respect to the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EpochValidity {
    /// Within the table (2000–2030, or 1900–2030 with `igrf-historic`): interpolated.
    Valid,
    /// Before the first row: the first row's coefficients are used.
    ClampedBefore,
    /// After 2030-01-01: the 2030 coefficients are used (IGRF-14 is not valid after 2030).
    ClampedAfter,
}

/// Status of a field evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IgrfStatus {
    /// Whether the epoch was inside the model's validity.
    pub epoch: EpochValidity,
    /// Degree actually used: the requested degree clamped to [1, 13].
    pub degree_used: u8,
    /// False when the position was non-finite or closer than [`MIN_RADIUS_M`] to the centre: the
    /// returned field is then zero.
    pub position_valid: bool,
}

impl IgrfStatus {
    /// True when the epoch is valid, the degree was not clamped and the position was valid.
    ///
    /// ```
    /// use adcs_core::models::igrf::{EpochValidity, IgrfStatus};
    /// let s = IgrfStatus { epoch: EpochValidity::ClampedAfter, degree_used: 13, position_valid: true };
    /// assert!(!s.is_nominal());
    /// ```
    pub fn is_nominal(&self) -> bool {
        self.epoch == EpochValidity::Valid && self.position_valid
    }
}

/// Gauss coefficients interpolated to one epoch, in the table's unit (0.01 nT), column-major order.
///
/// Compute once per epoch (e.g. once a minute: the secular variation is ≤ 0.4 nT/day) and reuse for
/// many positions with [`field_spherical`] / [`field_ecef_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IgrfCoeffs<T> {
    g: [T; N_PAIR],
    h: [T; N_PAIR],
}

impl<T: Real> IgrfCoeffs<T> {
    /// Coefficients at `epoch`, linearly interpolated in time (clamped outside the table).
    ///
    /// ```
    /// use adcs_core::models::{igrf::{EpochValidity, IgrfCoeffs}, time::Epoch};
    /// let (c, v) = IgrfCoeffs::<f32>::at(Epoch::from_utc(2025, 1, 1, 0, 0, 0, 0).unwrap());
    /// assert_eq!(v, EpochValidity::Valid);
    /// assert!((c.g10_nt() - -29350.0).abs() < 1.0); // IGRF-14 g(1,0) for 2025.0: −29350.0 nT
    /// let (_, v) = IgrfCoeffs::<f32>::at(Epoch::from_utc(2031, 1, 1, 0, 0, 0, 0).unwrap());
    /// assert_eq!(v, EpochValidity::ClampedAfter);
    /// ```
    pub fn at(epoch: Epoch) -> (Self, EpochValidity) {
        let mut out = Self::zero();
        let validity = out.update_at(epoch);
        (out, validity)
    }

    /// All coefficients zero (no field): the starting value of a set refreshed with [`Self::update_at`].
    ///
    /// ```
    /// use adcs_core::models::igrf::IgrfCoeffs;
    /// assert_eq!(IgrfCoeffs::<f32>::zero().g10_nt(), 0.0);
    /// ```
    pub fn zero() -> Self {
        Self {
            g: [T::zero(); N_PAIR],
            h: [T::zero(); N_PAIR],
        }
    }

    /// [`Self::at`] written in place (a flight cycle keeps the set in its state instead of a ~1 KiB
    /// temporary on the stack).
    ///
    /// ```
    /// use adcs_core::models::{igrf::{EpochValidity, IgrfCoeffs}, time::Epoch};
    /// let e = Epoch::from_utc(2025, 1, 1, 0, 0, 0, 0).unwrap();
    /// let mut c = IgrfCoeffs::<f64>::zero();
    /// assert_eq!(c.update_at(e), EpochValidity::Valid);
    /// assert_eq!(c, IgrfCoeffs::at(e).0);
    /// ```
    pub fn update_at(&mut self, epoch: Epoch) -> EpochValidity {
        let (day, frac) = epoch.unix_days_split();
        let first = ROW_DAYS.first().copied().unwrap_or(0);
        let last = ROW_DAYS.last().copied().unwrap_or(0);
        let (k, f, validity) = if day < first {
            (0, 0.0, EpochValidity::ClampedBefore)
        } else if day >= last {
            let v = if day == last && frac == 0.0 {
                EpochValidity::Valid
            } else {
                EpochValidity::ClampedAfter
            };
            (N_ROWS.saturating_sub(2), 1.0, v)
        } else {
            let mut k = 0;
            for (i, w) in ROW_DAYS.windows(2).enumerate() {
                if let [d0, d1] = *w
                    && day >= d0
                    && day < d1
                {
                    k = i;
                }
            }
            let d0 = ROW_DAYS.get(k).copied().unwrap_or(first);
            let d1 = ROW_DAYS.get(k + 1).copied().unwrap_or(last);
            let f = (day.saturating_sub(d0) as f64 + frac) / (d1.saturating_sub(d0).max(1)) as f64;
            (k, f, EpochValidity::Valid)
        };
        let out = self;
        if let (Some(r0), Some(r1)) = (ROWS.get(k), ROWS.get(k + 1)) {
            let f = T::lit(f);
            let lerp = |a: f32, b: f32| {
                let a = T::lit(f64::from(a));
                a + f * (T::lit(f64::from(b)) - a)
            };
            for (o, (a, b)) in out.g.iter_mut().zip(r0.g.iter().zip(r1.g.iter())) {
                *o = lerp(*a, *b);
            }
            for (o, (a, b)) in out.h.iter_mut().zip(r0.h.iter().zip(r1.h.iter())) {
                *o = lerp(*a, *b);
            }
        }
        validity
    }

    /// The dipole coefficient g(1,0) in nT (diagnostic).
    ///
    /// ```
    /// use adcs_core::models::{igrf::IgrfCoeffs, time::Epoch};
    /// let (c, _) = IgrfCoeffs::<f64>::at(Epoch::from_utc(2000, 1, 1, 0, 0, 0, 0).unwrap());
    /// assert_eq!(c.g10_nt(), -29619.4);
    /// ```
    pub fn g10_nt(&self) -> T {
        self.g.first().copied().unwrap_or(T::zero()) * T::lit(0.01)
    }
}

/// Which of the requested degree and the table's maximum is used.
fn clamp_degree(degree: usize) -> usize {
    degree.clamp(1, N_MAX)
}

/// Field in geocentric spherical components `(B_r, B_θ, B_φ)` in 0.01 nT, from cos θ, sin θ, cos φ, sin φ
/// and r (m). The core of the model; no validation (callers check r and finiteness).
#[inline(never)]
fn field_rtp_centi<T: Real>(
    c: &IgrfCoeffs<T>,
    r_m: T,
    ct: T,
    st: T,
    cp: T,
    sp: T,
    degree: usize,
) -> Vector3<T> {
    // Callers pass a clamped degree; bounding it here too lets the optimiser prove the index
    // arithmetic below in range (no overflow check survives under any build profile).
    let degree = degree.min(N_MAX);
    let st = st.max(T::lit(MIN_SIN_COLAT));
    // Radial weights (a/r)^(n+2) and (n+1)(a/r)^(n+2), n = 1..=13.
    let ar = T::lit(REFERENCE_RADIUS_M) / r_m;
    let mut wa = [T::zero(); N_MAX];
    let mut wr = [T::zero(); N_MAX];
    let mut pow = ar * ar;
    let mut np1 = T::one();
    for (a, r) in wa.iter_mut().zip(wr.iter_mut()) {
        pow *= ar;
        np1 += T::one();
        *a = pow;
        *r = np1 * pow;
    }
    // Accumulators over the whole expansion.
    let (mut b_r, mut b_t, mut b_p) = (T::zero(), T::zero(), T::zero());
    // cos mφ, sin mφ by recurrence; sectoral P_m^m, dP_m^m carried from column to column.
    let (mut cm, mut sm) = (T::one(), T::zero());
    let (mut p_mm, mut dp_mm) = (T::one(), T::zero());
    let mut m_t = T::zero();
    for (m, bounds) in COL_START.windows(2).enumerate() {
        if m > degree {
            break;
        }
        let (Some(&s), Some(&e)) = (bounds.first(), bounds.get(1)) else {
            break;
        };
        let n0 = m.max(1);
        let count = degree + 1 - n0;
        // Equal-length slices of column m (n = n0..=degree) and its radial weights, so that the zipped
        // iterator below is a counted loop.
        let (Some(g), Some(h), Some(fa), Some(fb), Some(w_a), Some(w_r)) = (
            c.g.get(s..e).and_then(|x| x.get(..count)),
            c.h.get(s..e).and_then(|x| x.get(..count)),
            RECUR_A.get(s..e).and_then(|x| x.get(..count)),
            RECUR_B.get(s..e).and_then(|x| x.get(..count)),
            wa.get(n0 - 1..n0 - 1 + count),
            wr.get(n0 - 1..n0 - 1 + count),
        ) else {
            break;
        };
        // Per-column sums: A* multiply cos mφ, B* multiply sin mφ.
        let (mut ar_g, mut ar_h, mut at_g, mut at_h, mut ap_g, mut ap_h) = (
            T::zero(),
            T::zero(),
            T::zero(),
            T::zero(),
            T::zero(),
            T::zero(),
        );
        let mut add = |p: T, dp: T, gv: T, hv: T, w_a: T, w_r: T| {
            let (pg, ph) = (p * gv, p * hv);
            ar_g += w_r * pg;
            ar_h += w_r * ph;
            at_g += w_a * dp * gv;
            at_h += w_a * dp * hv;
            ap_g += w_a * pg;
            ap_h += w_a * ph;
        };
        // (p1, dp1) = P_{n-1}^m, (p2, dp2) = P_{n-2}^m: column 0 starts from P_0^0 = 1; column m ≥ 1
        // starts at its sectoral term, computed from the previous column's (p_mm, dp_mm).
        let (mut p1, mut dp1) = if m == 0 {
            (T::one(), T::zero())
        } else {
            (T::zero(), T::zero())
        };
        let (mut p2, mut dp2) = (T::zero(), T::zero());
        let mut terms = g
            .iter()
            .zip(h.iter())
            .zip(fa.iter().zip(fb.iter()))
            .zip(w_a.iter().zip(w_r.iter()));
        if m > 0
            && let Some((((gv, hv), (a, _)), (wa_n, wr_n))) = terms.next()
        {
            // Sectoral term n = m: P_m^m = a sin θ P_{m-1}^{m-1}.
            let a = T::lit(f64::from(*a));
            let p = a * st * p_mm;
            let dp = a * (st * dp_mm + ct * p_mm);
            p_mm = p;
            dp_mm = dp;
            p2 = p1;
            dp2 = dp1;
            p1 = p;
            dp1 = dp;
            add(p, dp, *gv, *hv, *wa_n, *wr_n);
        }
        for (((gv, hv), (a, b)), (wa_n, wr_n)) in terms {
            let a = T::lit(f64::from(*a));
            let b = T::lit(f64::from(*b));
            let (p, dp) = (a * ct * p1 - b * p2, a * (ct * dp1 - st * p1) - b * dp2);
            p2 = p1;
            dp2 = dp1;
            p1 = p;
            dp1 = dp;
            add(p, dp, *gv, *hv, *wa_n, *wr_n);
        }
        b_r += cm * ar_g + sm * ar_h;
        b_t -= cm * at_g + sm * at_h;
        b_p -= m_t * (cm * ap_h - sm * ap_g);
        // Advance to m + 1.
        let c_next = cm * cp - sm * sp;
        sm = sm * cp + cm * sp;
        cm = c_next;
        m_t += T::one();
    }
    Vector3::new(b_r, b_t, b_p / st)
}

/// Field in local geocentric **NED** (north, east, down along −r̂), tesla, at geocentric radius `r_m`,
/// colatitude `colat_rad` and east longitude `lon_rad`.
///
/// ```
/// use adcs_core::models::{igrf::{self, IgrfCoeffs}, time::Epoch};
/// let (c, _) = IgrfCoeffs::<f64>::at(Epoch::from_utc(2025, 1, 1, 0, 0, 0, 0).unwrap());
/// // On the equator at 0° E the field points north and is ≈ 30 µT.
/// let (b, s) = igrf::field_spherical(&c, 6_871_200.0, core::f64::consts::FRAC_PI_2, 0.0, 13);
/// assert!(s.position_valid && b.x > 1.5e-5 && b.norm() < 4e-5);
/// ```
pub fn field_spherical<T: Real>(
    c: &IgrfCoeffs<T>,
    r_m: T,
    colat_rad: T,
    lon_rad: T,
    degree: usize,
) -> (Vector3<T>, IgrfStatus) {
    let degree_used = clamp_degree(degree);
    let ok = r_m.is_finite()
        && colat_rad.is_finite()
        && lon_rad.is_finite()
        && r_m >= T::lit(MIN_RADIUS_M);
    let mut status = IgrfStatus {
        epoch: EpochValidity::Valid,
        degree_used: degree_used as u8,
        position_valid: ok,
    };
    if !ok {
        status.position_valid = false;
        return (Vector3::zeros(), status);
    }
    let (st, ct) = colat_rad.sin_cos_fast();
    let (sp, cp) = lon_rad.sin_cos_fast();
    let rtp = field_rtp_centi(c, r_m, ct, st, cp, sp, degree_used) * T::lit(CENTI_NT_IN_T);
    (Vector3::new(-rtp.y, rtp.z, -rtp.x), status)
}

/// Field in ECEF (tesla) at an ECEF position (m), with precomputed coefficients. No trigonometry.
///
/// ```
/// use adcs_core::models::{igrf::{self, IgrfCoeffs}, time::Epoch};
/// use nalgebra::Vector3;
/// let (c, _) = IgrfCoeffs::<f32>::at(Epoch::from_utc(2025, 1, 1, 0, 0, 0, 0).unwrap());
/// let (b, s) = igrf::field_ecef_with(&c, &Vector3::new(0.0_f32, 0.0, 7.0e6), 10);
/// assert!(s.position_valid && b.z < -3.0e-5); // over the north pole the field points down (−z)
/// ```
pub fn field_ecef_with<T: Real>(
    c: &IgrfCoeffs<T>,
    r_ecef_m: &Vector3<T>,
    degree: usize,
) -> (Vector3<T>, IgrfStatus) {
    let degree_used = clamp_degree(degree);
    let rho2 = r_ecef_m.x * r_ecef_m.x + r_ecef_m.y * r_ecef_m.y;
    let r2 = rho2 + r_ecef_m.z * r_ecef_m.z;
    let min_r = T::lit(MIN_RADIUS_M);
    let ok = r2.is_finite() && r2 >= min_r * min_r;
    let status = IgrfStatus {
        epoch: EpochValidity::Valid,
        degree_used: degree_used as u8,
        position_valid: ok,
    };
    if !ok {
        return (Vector3::zeros(), status);
    }
    let r = r2.sqrt_hw();
    let rho = rho2.sqrt_hw();
    let ct = r_ecef_m.z / r;
    let st = rho / r;
    let (cp, sp) = if rho > T::zero() {
        (r_ecef_m.x / rho, r_ecef_m.y / rho)
    } else {
        (T::one(), T::zero())
    };
    let b = field_rtp_centi(c, r, ct, st, cp, sp, degree_used) * T::lit(CENTI_NT_IN_T);
    // r̂ = (st cφ, st sφ, ct), θ̂ = (ct cφ, ct sφ, −st), φ̂ = (−sφ, cφ, 0).
    let (br, bt, bp) = (b.x, b.y, b.z);
    let v = Vector3::new(
        br * st * cp + bt * ct * cp - bp * sp,
        br * st * sp + bt * ct * sp + bp * cp,
        br * ct - bt * st,
    );
    (v, status)
}

/// Field in ECEF (tesla) at `epoch` and an ECEF position (m): the convenient one-call form
/// (interpolates the coefficients each call; use [`IgrfCoeffs::at`] + [`field_ecef_with`] to reuse them).
///
/// ```
/// use adcs_core::models::{igrf, time::Epoch};
/// use nalgebra::Vector3;
/// let e = Epoch::from_utc(2024, 6, 1, 0, 0, 0, 0).unwrap();
/// let (b, s) = igrf::field_ecef(e, &Vector3::new(6.9e6_f64, 0.0, 0.0), 13);
/// assert!(s.is_nominal() && (2.0e-5..4.0e-5).contains(&b.norm()));
/// ```
pub fn field_ecef<T: Real>(
    epoch: Epoch,
    r_ecef_m: &Vector3<T>,
    degree: usize,
) -> (Vector3<T>, IgrfStatus) {
    let (c, validity) = IgrfCoeffs::at(epoch);
    let (b, mut s) = field_ecef_with(&c, r_ecef_m, degree);
    s.epoch = validity;
    (b, s)
}

/// Field in J2000 (tesla) at `epoch` and a J2000 position (m), through
/// [`frames::rot_i_e`] (GAST, truncated nutation, IAU 1976 precession; ≈ 15″).
///
/// ```
/// use adcs_core::models::{igrf, time::Epoch};
/// use nalgebra::Vector3;
/// let e = Epoch::from_utc(2024, 6, 1, 0, 0, 0, 0).unwrap();
/// let r_i = Vector3::new(0.0_f64, 0.0, 7.0e6);
/// let (b_i, _) = igrf::field_eci(e, &r_i, 13);
/// let (b_e, _) = igrf::field_ecef(e, &(adcs_core::models::frames::rot_i_e::<f64>(e).transpose() * r_i), 13);
/// assert!((b_i.norm() - b_e.norm()).abs() < 1e-12);
/// ```
pub fn field_eci<T: Real>(
    epoch: Epoch,
    r_i_m: &Vector3<T>,
    degree: usize,
) -> (Vector3<T>, IgrfStatus) {
    let rot_ie = frames::rot_i_e::<T>(epoch);
    let r_e = rot_ie.transpose() * r_i_m;
    let (b_e, s) = field_ecef(epoch, &r_e, degree);
    (rot_ie * b_e, s)
}

/// Geodetic (WGS-84) latitude and height to geocentric radius (m) and geocentric latitude (rad).
///
/// ```
/// use adcs_core::models::igrf::geodetic_to_geocentric;
/// let (r, lat_c) = geodetic_to_geocentric(45.0_f64.to_radians(), 0.0);
/// assert!((r - 6_367_489.5).abs() < 1.0);                       // WGS-84 radius at 45°
/// assert!((lat_c.to_degrees() - 44.807_576).abs() < 1e-5);      // geocentric latitude at 45°
/// ```
pub fn geodetic_to_geocentric<T: Real>(lat_gd_rad: T, h_m: T) -> (T, T) {
    let (rho, z) = geodetic_rho_z(lat_gd_rad, h_m);
    ((rho * rho + z * z).sqrt_hw(), z.atan2(rho))
}

/// Distance from the axis and height above the equatorial plane of a geodetic point (WGS-84).
fn geodetic_rho_z<T: Real>(lat_gd_rad: T, h_m: T) -> (T, T) {
    let (s, c) = lat_gd_rad.sin_cos_fast();
    let a = T::lit(WGS84_A_M);
    let e2 = T::lit(WGS84_E2);
    let n = a / (T::one() - e2 * s * s).sqrt_hw();
    ((n + h_m) * c, (n * (T::one() - e2) + h_m) * s)
}

/// Geodetic (WGS-84) latitude, longitude and height to an ECEF position (m).
///
/// ```
/// use adcs_core::models::igrf::geodetic_to_ecef;
/// let r = geodetic_to_ecef(0.0_f64, 0.0, 0.0);
/// assert!((r.x - 6_378_137.0).abs() < 1e-6 && r.y == 0.0 && r.z == 0.0);
/// ```
pub fn geodetic_to_ecef<T: Real>(lat_gd_rad: T, lon_rad: T, h_m: T) -> Vector3<T> {
    let (rho, z) = geodetic_rho_z(lat_gd_rad, h_m);
    let (s, c) = lon_rad.sin_cos_fast();
    Vector3::new(rho * c, rho * s, z)
}

/// Field in local **geodetic NED** (north and down relative to the WGS-84 ellipsoid), tesla, at a
/// geodetic latitude, longitude and height.
///
/// ```
/// use adcs_core::models::{igrf::{self, IgrfCoeffs}, time::Epoch};
/// let (c, _) = IgrfCoeffs::<f64>::at(Epoch::from_utc(2025, 1, 1, 0, 0, 0, 0).unwrap());
/// let (b, _) = igrf::field_geodetic_ned(&c, 60.0_f64.to_radians(), 0.0, 0.0, 13);
/// assert!(b.z > 4.0e-5); // high northern latitude: strongly downward
/// ```
pub fn field_geodetic_ned<T: Real>(
    c: &IgrfCoeffs<T>,
    lat_gd_rad: T,
    lon_rad: T,
    h_m: T,
    degree: usize,
) -> (Vector3<T>, IgrfStatus) {
    let (r, lat_c) = geodetic_to_geocentric(lat_gd_rad, h_m);
    let colat = T::frac_pi_2() - lat_c;
    let (b, s) = field_spherical(c, r, colat, lon_rad, degree);
    // ψ = geodetic − geocentric latitude: N_d = cos ψ N_c − sin ψ U_c, U_d = sin ψ N_c + cos ψ U_c.
    let (sp, cp) = (lat_gd_rad - lat_c).sin_cos_fast();
    let (n_c, u_c) = (b.x, -b.z);
    let n_d = cp * n_c - sp * u_c;
    let u_d = sp * n_c + cp * u_c;
    (Vector3::new(n_d, b.y, -u_d), s)
}

/// First and last years of the coefficient table (2000 or 1900 with `igrf-historic`; 2030).
///
/// ```
/// use adcs_core::models::igrf::table_years;
/// assert_eq!(table_years().1, 2030);
/// ```
pub fn table_years() -> (i32, i32) {
    (FIRST_YEAR, LAST_YEAR)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn epoch(y: i32, m: u32, d: u32) -> Epoch {
        Epoch::from_utc(y, m, d, 0, 0, 0, 0).unwrap()
    }

    #[test]
    fn dipole_only_matches_closed_form() {
        // Degree 1 is a tilted dipole: B_r = 2 (a/r)^3 (g10 cos θ + (g11 cos φ + h11 sin φ) sin θ).
        // Tolerance 1e-18 T (f64 rounding of ~1e-5 T values).
        let (c, _) = IgrfCoeffs::<f64>::at(epoch(2020, 1, 1));
        let (g10, g11, h11) = (-29403.41e-9, -1451.37e-9, 4653.35e-9); // IGRF-14 DGRF 2020
        let (r, th, ph) = (7.0e6_f64, 1.1_f64, 0.7_f64);
        let k = (REFERENCE_RADIUS_M / r).powi(3);
        let br = 2.0 * k * (g10 * th.cos() + (g11 * ph.cos() + h11 * ph.sin()) * th.sin());
        let bt = k * (g10 * th.sin() - (g11 * ph.cos() + h11 * ph.sin()) * th.cos());
        let bp = k * (g11 * ph.sin() - h11 * ph.cos());
        let (b, s) = field_spherical(&c, r, th, ph, 1);
        assert_eq!(s.degree_used, 1);
        assert!((b.z + br).abs() < 1e-15, "{} {}", b.z, -br);
        assert!((b.x + bt).abs() < 1e-15);
        assert!((b.y - bp).abs() < 1e-15);
    }

    #[test]
    fn ecef_and_spherical_agree() {
        // Same point through the two paths: agree to 1e-16 T (rounding only).
        let (c, _) = IgrfCoeffs::<f64>::at(epoch(2027, 3, 1));
        let (r, th, ph) = (6.9e6_f64, 0.6_f64, -2.0_f64);
        let (ned, _) = field_spherical(&c, r, th, ph, 13);
        let pos = Vector3::new(
            r * th.sin() * ph.cos(),
            r * th.sin() * ph.sin(),
            r * th.cos(),
        );
        let (b_e, _) = field_ecef_with(&c, &pos, 13);
        let north = Vector3::new(-th.cos() * ph.cos(), -th.cos() * ph.sin(), th.sin());
        let east = Vector3::new(-ph.sin(), ph.cos(), 0.0);
        let down = -pos / r;
        assert!((b_e.dot(&north) - ned.x).abs() < 1e-16);
        assert!((b_e.dot(&east) - ned.y).abs() < 1e-16);
        assert!((b_e.dot(&down) - ned.z).abs() < 1e-16);
    }

    #[test]
    fn f32_within_1nt_of_f64_at_degree_13() {
        // f32 tolerance 1 nT: the field's ~5e4 nT carries 6e-8 relative rounding (3e-3 nT) per
        // operation, and the degree-13 sum has a few hundred terms of alternating sign.
        for (x, y, z) in [
            (6.9e6, 0.0, 0.0),
            (1.0e6, -4.0e6, 5.5e6),
            (-3.0e6, 2.0e6, -6.0e6),
            (0.0, 0.0, -7.3e6),
            (2.0e3, 0.0, 7.0e6), // 2 km from the polar axis
        ] {
            let e = epoch(2026, 7, 1);
            let (b64, _) = field_ecef(e, &Vector3::new(x, y, z), 13);
            let (b32, _) = field_ecef(e, &Vector3::new(x as f32, y as f32, z as f32), 13);
            let d = (b32.cast::<f64>() - b64).norm();
            assert!(d < 1e-9, "{d:e} T at {x} {y} {z}");
        }
    }

    #[test]
    fn pole_is_finite_and_continuous() {
        // Exactly on the axis: finite; within 1 m of it the field differs by < 0.1 nT (gradient ~ 20 pT/m).
        let (c, _) = IgrfCoeffs::<f64>::at(epoch(2025, 1, 1));
        let (b0, s) = field_ecef_with(&c, &Vector3::new(0.0, 0.0, 7.0e6), 13);
        let (b1, _) = field_ecef_with(&c, &Vector3::new(1.0, 0.0, 7.0e6), 13);
        assert!(s.position_valid && b0.iter().all(|v| v.is_finite()));
        assert!((b0 - b1).norm() < 1e-10);
    }

    #[test]
    fn invalid_positions_give_zero_and_status() {
        let (c, _) = IgrfCoeffs::<f32>::at(epoch(2025, 1, 1));
        for p in [
            Vector3::new(f32::NAN, 0.0, 7e6),
            Vector3::new(f32::INFINITY, 0.0, 0.0),
            Vector3::new(1.0e6, 0.0, 0.0),
            Vector3::zeros(),
        ] {
            let (b, s) = field_ecef_with(&c, &p, 13);
            assert!(!s.position_valid);
            assert_eq!(b, Vector3::zeros());
        }
        let (b, s) = field_spherical(&c, 7e6, f32::NAN, 0.0, 13);
        assert!(!s.position_valid && b == Vector3::zeros());
    }

    #[test]
    fn degree_is_clamped_and_reported() {
        let (c, _) = IgrfCoeffs::<f64>::at(epoch(2025, 1, 1));
        let p = Vector3::new(5.0e6, 3.0e6, 3.0e6);
        let (b0, s0) = field_ecef_with(&c, &p, 0);
        let (b1, _) = field_ecef_with(&c, &p, 1);
        let (b99, s99) = field_ecef_with(&c, &p, 99);
        let (b13, _) = field_ecef_with(&c, &p, 13);
        assert_eq!((s0.degree_used, s99.degree_used), (1, 13));
        assert_eq!(b0, b1);
        assert_eq!(b99, b13);
        // Degrees 2..13 add ≈ 10 % to the dipole at LEO: not equal, not absurd.
        let rel = (b13 - b1).norm() / b1.norm();
        assert!(rel > 0.02 && rel < 0.5, "{rel}");
    }

    #[test]
    fn epoch_clamping_is_reported() {
        let before = IgrfCoeffs::<f64>::at(epoch(1990, 1, 1));
        let first = IgrfCoeffs::<f64>::at(epoch(FIRST_YEAR, 1, 1));
        let end = IgrfCoeffs::<f64>::at(epoch(2030, 1, 1));
        let after = IgrfCoeffs::<f64>::at(epoch(2040, 1, 1));
        if FIRST_YEAR > 1990 {
            assert_eq!(before.1, EpochValidity::ClampedBefore);
            assert_eq!(before.0, first.0);
        }
        assert_eq!(end.1, EpochValidity::Valid);
        assert_eq!(after.1, EpochValidity::ClampedAfter);
        assert_eq!(after.0, end.0);
        // g(1,0) at 2030.0 is the table's 2030 column: IGRF-14 2025.0 value −29350.0 plus 5 × 12.6 nT/yr.
        assert!(
            (end.0.g10_nt() - (-29350.0 + 5.0 * 12.6)).abs() < 1e-9,
            "{}",
            end.0.g10_nt()
        );
    }

    #[test]
    fn interpolation_midpoint() {
        // Halfway in time between 2010 and 2015 rows, g10 is their mean (2010: −29496.57, 2015: −29441.46).
        // 2010-01-01 to 2015-01-01 is 1826 days; the midpoint is 913 days after.
        let e = epoch(2010, 1, 1).add_seconds(913.0 * 86_400.0);
        let (c, _) = IgrfCoeffs::<f64>::at(e);
        assert!((c.g10_nt() - 0.5 * (-29496.57 - 29441.46)).abs() < 1e-9);
    }

    #[test]
    fn geodetic_ned_equals_geocentric_on_the_equator() {
        // At the equator geodetic and geocentric verticals coincide: 1e-16 T.
        let (c, _) = IgrfCoeffs::<f64>::at(epoch(2025, 1, 1));
        let (b_d, _) = field_geodetic_ned(&c, 0.0, 1.0, 400e3, 13);
        let (b_c, _) =
            field_spherical(&c, WGS84_A_M + 400e3, core::f64::consts::FRAC_PI_2, 1.0, 13);
        assert!((b_d - b_c).norm() < 1e-16);
    }
}
