//! Gravitational acceleration: point mass, J2 (cheap, allocation-free), zonal harmonics J2–J6, and the
//! full spherical-harmonic geopotential to degree and order 20.
//!
//! - [`accel_point_mass_j2`]: `a = −μ r/r³ − (3/2) J2 μ R²/r⁵ [x(1 − 5z²/r²), y(1 − 5z²/r²), z(3 − 5z²/r²)]`
//!   (Vallado 4th ed. eq. 8-30), r in a frame whose z axis is the Earth's rotation pole.
//! - [`accel_zonal`]: `V = −(μ/r) Σₙ Jₙ (R/r)ⁿ Pₙ(u)`, u = z/r; its gradient
//!   `aₙ = −μ Jₙ Rⁿ / r^(n+2) [ −(n+1) Pₙ(u) r̂ + Pₙ′(u) (ẑ − u r̂) ]` with the Legendre recursions
//!   `n Pₙ = (2n−1) u Pₙ₋₁ − (n−1) Pₙ₋₂` and `Pₙ′ = Pₙ₋₂′ + (2n−1) Pₙ₋₁` (no polar singularity).
//! - [`SphericalHarmonicField`]: the Cunningham (1970) V/W recursion in Cartesian Earth-fixed coordinates,
//!   as presented in Montenbruck & Gill, *Satellite Orbits* (2000), §3.2.4–3.2.5, eqs. (3.29)–(3.33), on
//!   un-normalized coefficients converted once from the fully normalized GGM03S ones with
//!   `N_nm = √((2 − δ_m0)(2n+1)(n−m)!/(n+m)!)`. Un-normalized recursion is well conditioned to degree 20
//!   (the largest factorial ratio, 40!/0! ≈ 8e47, is far inside f64 range; M&G use it to degree 70).
//!   No allocation: the V/W tables live on the stack, sized for degree 21.

use super::ggm03s::{GGM03S_MAX_DEGREE, NormalizedCoefficients, ggm03s};
use nalgebra::Vector3;

/// Point mass + J2 acceleration (m/s²); `r_m` in a frame with z along the rotation pole.
///
/// ```
/// use adcs_sim::orbit::{gravity::accel_point_mass_j2, J2, MU_EARTH_M3_S2, R_EARTH_M};
/// use nalgebra::Vector3;
/// let a = accel_point_mass_j2(&Vector3::new(7e6, 0.0, 0.0), MU_EARTH_M3_S2, R_EARTH_M, J2);
/// // On the equator J2 adds (3/2) J2 (R/r)² of the central term, inward.
/// let central = MU_EARTH_M3_S2 / 49e12;
/// assert!((a.x + central * (1.0 + 1.5 * J2 * (R_EARTH_M / 7e6_f64).powi(2))).abs() < 1e-12);
/// ```
#[inline]
pub fn accel_point_mass_j2(
    r_m: &Vector3<f64>,
    mu_m3_s2: f64,
    r_ref_m: f64,
    j2: f64,
) -> Vector3<f64> {
    let r2 = r_m.norm_squared();
    let r = r2.sqrt();
    let inv_r3 = 1.0 / (r2 * r);
    let z2_r2 = r_m.z * r_m.z / r2;
    let k = 1.5 * j2 * r_ref_m * r_ref_m / r2;
    let c_xy = 1.0 + k * (1.0 - 5.0 * z2_r2);
    let c_z = 1.0 + k * (3.0 - 5.0 * z2_r2);
    -mu_m3_s2 * inv_r3 * Vector3::new(r_m.x * c_xy, r_m.y * c_xy, r_m.z * c_z)
}

/// Zonal coefficients Jₙ = −√(2n+1) C̄ₙ₀ of GGM03S, n = 0..=6 (J0 = J1 = 0 here; the central term is added
/// separately).
///
/// ```
/// use adcs_sim::orbit::gravity::ggm03s_zonals;
/// let j = ggm03s_zonals();
/// assert!((j[2] - 1.0826e-3).abs() < 1e-7 && (j[3] + 2.532e-6).abs() < 1e-9);
/// ```
pub fn ggm03s_zonals() -> [f64; 7] {
    let g = ggm03s();
    let mut j = [0.0; 7];
    for (n, jn) in j.iter_mut().enumerate().skip(2) {
        *jn = -((2 * n + 1) as f64).sqrt() * g.c[n][0];
    }
    j
}

/// Point mass + zonal harmonics J2..=J_nmax (nmax ≤ 6) from `j` (indexed by degree); `r_m` in a frame with
/// z along the pole.
///
/// ```
/// use adcs_sim::orbit::{gravity::*, MU_EARTH_M3_S2, R_EARTH_M};
/// use nalgebra::Vector3;
/// let r = Vector3::new(4e6, 3e6, 4.5e6);
/// let j = ggm03s_zonals();
/// let a2 = accel_zonal(&r, MU_EARTH_M3_S2, R_EARTH_M, &j, 2);
/// let aj2 = accel_point_mass_j2(&r, MU_EARTH_M3_S2, R_EARTH_M, j[2]);
/// assert!((a2 - aj2).norm() < 1e-12 * aj2.norm());
/// ```
pub fn accel_zonal(
    r_m: &Vector3<f64>,
    mu_m3_s2: f64,
    r_ref_m: f64,
    j: &[f64; 7],
    n_max: usize,
) -> Vector3<f64> {
    let n_max = n_max.min(6);
    let r = r_m.norm();
    let rhat = r_m / r;
    let u = rhat.z;
    // Legendre polynomials and derivatives up to degree 6.
    let mut p = [0.0; 7];
    let mut dp = [0.0; 7];
    p[0] = 1.0;
    p[1] = u;
    dp[1] = 1.0;
    for n in 2..=6 {
        let nf = n as f64;
        p[n] = ((2.0 * nf - 1.0) * u * p[n - 1] - (nf - 1.0) * p[n - 2]) / nf;
        dp[n] = dp[n - 2] + (2.0 * nf - 1.0) * p[n - 1];
    }
    let mut a = -mu_m3_s2 / (r * r) * rhat;
    let ratio = r_ref_m / r;
    let mut rn = ratio;
    for n in 2..=n_max {
        rn *= ratio;
        let nf = n as f64;
        let k = -mu_m3_s2 / (r * r) * j[n] * rn;
        a += k * (-(nf + 1.0) * p[n] * rhat + dp[n] * (Vector3::z() - u * rhat));
    }
    a
}

/// Array size for V/W (degree 20 field needs degree 21 terms).
const NW: usize = GGM03S_MAX_DEGREE + 2;

/// A spherical-harmonic gravity field truncated at (n_max, m_max), un-normalized coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct SphericalHarmonicField {
    /// GM (m³/s²).
    pub mu_m3_s2: f64,
    /// Reference radius (m).
    pub r_ref_m: f64,
    /// Maximum degree.
    pub n_max: usize,
    /// Maximum order.
    pub m_max: usize,
    c: [[f64; NW]; NW],
    s: [[f64; NW]; NW],
}

/// (n−m)!/(n+m)! computed as a product (no overflow for n ≤ 20).
fn factorial_ratio(n: usize, m: usize) -> f64 {
    let mut r = 1.0;
    for k in (n - m + 1)..=(n + m) {
        r /= k as f64;
    }
    r
}

impl SphericalHarmonicField {
    /// Field from fully normalized coefficients, truncated at degree `n_max` and order `m_max`
    /// (each clamped to 20, and m_max to n_max).
    ///
    /// ```
    /// use adcs_sim::orbit::{ggm03s::ggm03s, gravity::SphericalHarmonicField};
    /// let f = SphericalHarmonicField::from_normalized(ggm03s(), 16, 16);
    /// assert_eq!((f.n_max, f.m_max), (16, 16));
    /// ```
    pub fn from_normalized(coef: &NormalizedCoefficients, n_max: usize, m_max: usize) -> Self {
        let n_max = n_max.min(GGM03S_MAX_DEGREE);
        let m_max = m_max.min(n_max);
        let mut c = [[0.0; NW]; NW];
        let mut s = [[0.0; NW]; NW];
        for n in 0..=n_max {
            for m in 0..=n.min(m_max) {
                let delta = if m == 0 { 1.0 } else { 2.0 };
                let norm = (delta * (2 * n + 1) as f64 * factorial_ratio(n, m)).sqrt();
                c[n][m] = coef.c[n][m] * norm;
                s[n][m] = coef.s[n][m] * norm;
            }
        }
        Self {
            mu_m3_s2: coef.mu_m3_s2,
            r_ref_m: coef.r_ref_m,
            n_max,
            m_max,
            c,
            s,
        }
    }

    /// GGM03S truncated at (n_max, m_max).
    ///
    /// ```
    /// use adcs_sim::orbit::gravity::SphericalHarmonicField;
    /// let f = SphericalHarmonicField::ggm03s(16, 16);
    /// assert!((f.unnormalized(2, 0).0 + 1.0826e-3).abs() < 1e-7);
    /// ```
    pub fn ggm03s(n_max: usize, m_max: usize) -> Self {
        Self::from_normalized(ggm03s(), n_max, m_max)
    }

    /// Un-normalized (C_nm, S_nm) as used by the recursion.
    ///
    /// ```
    /// use adcs_sim::orbit::gravity::SphericalHarmonicField;
    /// assert_eq!(SphericalHarmonicField::ggm03s(4, 4).unnormalized(0, 0), (1.0, 0.0));
    /// ```
    pub fn unnormalized(&self, n: usize, m: usize) -> (f64, f64) {
        (self.c[n][m], self.s[n][m])
    }

    /// Set an un-normalized coefficient (e.g. to build a test field).
    ///
    /// ```
    /// use adcs_sim::orbit::gravity::SphericalHarmonicField;
    /// let mut f = SphericalHarmonicField::ggm03s(2, 2);
    /// f.set_unnormalized(2, 2, 0.0, 0.0);
    /// assert_eq!(f.unnormalized(2, 2), (0.0, 0.0));
    /// ```
    pub fn set_unnormalized(&mut self, n: usize, m: usize, c: f64, s: f64) {
        self.c[n][m] = c;
        self.s[n][m] = s;
    }

    /// Acceleration (m/s²) at Earth-fixed position `r_e` (m), including the central term.
    ///
    /// ```
    /// use adcs_sim::orbit::gravity::SphericalHarmonicField;
    /// use nalgebra::Vector3;
    /// let f = SphericalHarmonicField::ggm03s(0, 0);
    /// let a = f.accel_ecef(&Vector3::new(7e6, 0.0, 0.0));
    /// assert!((a.x + f.mu_m3_s2 / 49e12).abs() < 1e-12);
    /// ```
    pub fn accel_ecef(&self, r_e: &Vector3<f64>) -> Vector3<f64> {
        let (x, y, z) = (r_e.x, r_e.y, r_e.z);
        let r2 = r_e.norm_squared();
        let rr = self.r_ref_m;
        let rho = rr * rr / r2;
        let (x0, y0, z0) = (rr * x / r2, rr * y / r2, rr * z / r2);
        let nn = self.n_max + 1; // V, W needed to degree n_max + 1
        let mut v = [[0.0; NW]; NW];
        let mut w = [[0.0; NW]; NW];
        v[0][0] = rr / r2.sqrt();
        w[0][0] = 0.0;
        // m = 0 column and then each m, via the diagonal.
        for m in 0..=(self.m_max + 1).min(nn) {
            if m > 0 {
                let mf = (2 * m - 1) as f64;
                v[m][m] = mf * (x0 * v[m - 1][m - 1] - y0 * w[m - 1][m - 1]);
                w[m][m] = mf * (x0 * w[m - 1][m - 1] + y0 * v[m - 1][m - 1]);
            }
            if m < nn {
                let f = (2 * m + 1) as f64;
                v[m + 1][m] = f * z0 * v[m][m];
                w[m + 1][m] = f * z0 * w[m][m];
            }
            for n in (m + 2)..=nn {
                let a = (2 * n - 1) as f64 / (n - m) as f64;
                let b = (n + m - 1) as f64 / (n - m) as f64;
                v[n][m] = a * z0 * v[n - 1][m] - b * rho * v[n - 2][m];
                w[n][m] = a * z0 * w[n - 1][m] - b * rho * w[n - 2][m];
            }
        }
        let (mut ax, mut ay, mut az) = (0.0, 0.0, 0.0);
        // Sum from the smallest terms up (high degree first) to limit round-off.
        for m in (0..=self.m_max).rev() {
            for n in (m..=self.n_max).rev() {
                let (c, s) = (self.c[n][m], self.s[n][m]);
                if m == 0 {
                    ax -= c * v[n + 1][1];
                    ay -= c * w[n + 1][1];
                    az += (n + 1) as f64 * (-c * v[n + 1][0]);
                } else {
                    let fac = ((n - m + 2) * (n - m + 1)) as f64;
                    ax += 0.5
                        * ((-c * v[n + 1][m + 1] - s * w[n + 1][m + 1])
                            + fac * (c * v[n + 1][m - 1] + s * w[n + 1][m - 1]));
                    ay += 0.5
                        * ((-c * w[n + 1][m + 1] + s * v[n + 1][m + 1])
                            + fac * (-c * w[n + 1][m - 1] + s * v[n + 1][m - 1]));
                    az += (n - m + 1) as f64 * (-c * v[n + 1][m] - s * w[n + 1][m]);
                }
            }
        }
        let k = self.mu_m3_s2 / (rr * rr);
        Vector3::new(ax, ay, az) * k
    }

    /// Gravitational potential (m²/s², positive, `U = μ/r + …`) at Earth-fixed `r_e`, by the same V/W
    /// functions: `U = μ/R Σ (C V + S W)`.
    ///
    /// ```
    /// use adcs_sim::orbit::gravity::SphericalHarmonicField;
    /// use nalgebra::Vector3;
    /// let f = SphericalHarmonicField::ggm03s(0, 0);
    /// assert!((f.potential_ecef(&Vector3::new(7e6, 0.0, 0.0)) - f.mu_m3_s2 / 7e6).abs() < 1e-6);
    /// ```
    pub fn potential_ecef(&self, r_e: &Vector3<f64>) -> f64 {
        let (x, y, z) = (r_e.x, r_e.y, r_e.z);
        let r2 = r_e.norm_squared();
        let rr = self.r_ref_m;
        let rho = rr * rr / r2;
        let (x0, y0, z0) = (rr * x / r2, rr * y / r2, rr * z / r2);
        let nn = self.n_max;
        let mut v = [[0.0; NW]; NW];
        let mut w = [[0.0; NW]; NW];
        v[0][0] = rr / r2.sqrt();
        for m in 0..=self.m_max {
            if m > 0 {
                let mf = (2 * m - 1) as f64;
                v[m][m] = mf * (x0 * v[m - 1][m - 1] - y0 * w[m - 1][m - 1]);
                w[m][m] = mf * (x0 * w[m - 1][m - 1] + y0 * v[m - 1][m - 1]);
            }
            if m < nn {
                let f = (2 * m + 1) as f64;
                v[m + 1][m] = f * z0 * v[m][m];
                w[m + 1][m] = f * z0 * w[m][m];
            }
            for n in (m + 2)..=nn {
                let a = (2 * n - 1) as f64 / (n - m) as f64;
                let b = (n + m - 1) as f64 / (n - m) as f64;
                v[n][m] = a * z0 * v[n - 1][m] - b * rho * v[n - 2][m];
                w[n][m] = a * z0 * w[n - 1][m] - b * rho * w[n - 2][m];
            }
        }
        let mut u = 0.0;
        for m in (0..=self.m_max).rev() {
            for n in (m..=self.n_max).rev() {
                u += self.c[n][m] * v[n][m] + self.s[n][m] * w[n][m];
            }
        }
        u * self.mu_m3_s2 / rr
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit::{MU_EARTH_M3_S2, R_EARTH_M};

    fn points() -> [Vector3<f64>; 4] {
        [
            Vector3::new(6.9e6, 0.0, 0.0),
            Vector3::new(2.0e6, -4.1e6, 5.2e6),
            Vector3::new(-3.3e6, 2.2e6, -5.7e6),
            Vector3::new(1.0, 2.0, 6.95e6), // near the pole
        ]
    }

    #[test]
    fn degree_two_zonal_field_equals_j2_formula() {
        // Degree-2 field with only C20 (C21 = S21 = C22 = S22 = 0) equals the J2 closed form to 1e-12
        // relative (round-off of two different summation orders).
        let mut f = SphericalHarmonicField::ggm03s(2, 2);
        f.set_unnormalized(2, 1, 0.0, 0.0);
        f.set_unnormalized(2, 2, 0.0, 0.0);
        let j2 = -f.unnormalized(2, 0).0;
        for r in points() {
            let a = f.accel_ecef(&r);
            let b = accel_point_mass_j2(&r, f.mu_m3_s2, f.r_ref_m, j2);
            assert!((a - b).norm() <= 1e-12 * b.norm(), "{r}: {a} vs {b}");
        }
    }

    #[test]
    fn zonal_series_equals_spherical_harmonic_zonal_terms() {
        // J2..J6 by Legendre polynomials vs the V/W recursion with all m > 0 terms removed: 1e-12 relative.
        let mut f = SphericalHarmonicField::ggm03s(6, 6);
        for n in 1..=6 {
            for m in 1..=n {
                f.set_unnormalized(n, m, 0.0, 0.0);
            }
        }
        let j = ggm03s_zonals();
        for r in points() {
            let a = f.accel_ecef(&r);
            let b = accel_zonal(&r, MU_EARTH_M3_S2, R_EARTH_M, &j, 6);
            assert!((a - b).norm() <= 1e-12 * b.norm(), "{r}");
        }
    }

    #[test]
    fn acceleration_is_gradient_of_potential() {
        // Central differences of the V/W potential (step 1 m; truncation ≈ a (h/r)² ≈ 2e-13 m/s², round-off
        // ≈ U ε / h ≈ 1e-8 m/s²) against the analytic acceleration: 3e-8 m/s².
        let f = SphericalHarmonicField::ggm03s(16, 16);
        for r in points() {
            let a = f.accel_ecef(&r);
            let h = 1.0;
            let mut g = Vector3::zeros();
            for i in 0..3 {
                let mut dp = r;
                let mut dm = r;
                dp[i] += h;
                dm[i] -= h;
                g[i] = (f.potential_ecef(&dp) - f.potential_ecef(&dm)) / (2.0 * h);
            }
            assert!((a - g).norm() < 3e-8, "{r}: {}", (a - g).norm());
        }
    }
}
