//! Implements SGP4 for near-Earth orbits (period below 225 min) as a flight orbit source: the analytic
//! theory of Hoots & Roehrich, Spacetrack Report #3 (1980), in the form of Vallado, Crawford, Hujsak &
//! Kelso, "Revisiting Spacetrack Report #3", AIAA 2006-6753 (WGS-72 constants, the `sgp4init` secular
//! and drag coefficients, the long- and short-period periodics, the bounded Kepler iteration). Written
//! from the equations of those reports for the flight build: no std, no allocation, no panic, at most
//! ten Kepler iterations; every failure is a [`Sgp4Status`], never a crash.
//!
//! Output is TEME (true equator, mean equinox of date), km-free SI: metres and metres per second; rotate
//! with [`super::orbit_source::teme_to_j2000`] or [`super::orbit_source::teme_to_ecef`].
//!
//! NOTE: the deep-space branch (SDP4: lunar-solar perturbations and 12 h / 24 h resonances) is not
//! implemented: a TLE whose Kozai period is 225 min or more is rejected by [`Sgp4::new`] with a
//! `ConfigError` naming the field. Every low-Earth CubeSat orbit is near-Earth (225 min is a 5 900 km
//! altitude circular orbit). The computation is `f64` throughout: SGP4 is a double-precision theory and
//! the Kepler solve would lose metres in `f32`; on the Cortex-M4F this is software `f64`, measured by
//! the firmware probe (`models.sgp4_propagate`).
//!
//! Checked against python-sgp4 (Vallado's C++ code compiled) on three TLEs over a day:
//! `tests/tests/models_val_sgp4.rs`.

use super::frames;
use super::orbit_source::{OrbitState, Tle};
use super::time::Epoch;
use crate::Real;
use crate::error::ConfigError;
use nalgebra::{ComplexField, RealField, Vector3};

/// WGS-72 gravitational parameter, km³/s² (the constants SGP4's mean elements are fitted with).
const MU_KM3_S2: f64 = 398_600.8;
/// WGS-72 equatorial radius, km.
const RE_KM: f64 = 6378.135;
/// J2, J3, J4 of WGS-72.
const J2: f64 = 0.001_082_616;
const J3: f64 = -0.000_002_538_81;
const J4: f64 = -0.000_001_655_97;
const J3OJ2: f64 = J3 / J2;
/// 2π.
const TWO_PI: f64 = core::f64::consts::TAU;
/// Mean motion of a 225 min period, rad/min: the near-Earth theory's lower bound (Vallado et al. 2006,
/// the deep-space branch starts at 225 min).
const NM_MIN_RAD_PER_MIN: f64 = TWO_PI / 225.0;

/// Why a propagation failed (the state is then zero and `valid` false).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sgp4Status {
    /// Propagated.
    Ok,
    /// The time since epoch is not finite.
    TimeInvalid,
    /// The mean eccentricity left [−0.001, 1), the mean semi-major axis fell below 0.95 Earth radii
    /// (Vallado error 1: drag has taken the orbit out of the theory's domain) or the mean period grew
    /// to 225 min (drag propagated backwards far from the epoch: the deep-space domain).
    MeanElementsOutOfRange,
    /// The semi-latus rectum became negative (Vallado error 4).
    SemiLatusRectumNegative,
    /// The position is below the Earth's surface (Vallado error 6: decayed).
    Decayed,
}

/// Precomputed SGP4 coefficients for one TLE (Vallado's `sgp4init`, near-Earth branch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sgp4 {
    epoch: Epoch,
    // Elements.
    bstar: f64,
    ecco: f64,
    argpo: f64,
    inclo: f64,
    /// sin and cos of the inclination (constant: computed once here, not per propagation).
    sinio: f64,
    cosio: f64,
    mo: f64,
    no: f64,
    nodeo: f64,
    /// (xke/n₀)^(2/3): the secular semi-major axis before drag, Earth radii.
    ao: f64,
    // Constants of the theory.
    xke: f64,
    isimp: bool,
    aycof: f64,
    con41: f64,
    cc1: f64,
    cc4: f64,
    cc5: f64,
    d2: f64,
    d3: f64,
    d4: f64,
    delmo: f64,
    eta: f64,
    argpdot: f64,
    omgcof: f64,
    sinmao: f64,
    t2cof: f64,
    t3cof: f64,
    t4cof: f64,
    t5cof: f64,
    x1mth2: f64,
    x7thm1: f64,
    mdot: f64,
    nodedot: f64,
    xlcof: f64,
    xmcof: f64,
    nodecf: f64,
}

/// `x^(2/3)` for `x > 0` through a cube root by Newton's method (libm's `cbrt` and the `fma` it calls cost
/// 3 KiB of flash on the flight image; `pow` more): the start `2^round(e/3)` is within a factor 2^(2/3)
/// of the root, and eight steps of the quadratically converging `y ← (2y + x/y²)/3` reach full
/// precision (the test checks 4 ulp against std's `cbrt` over 1e-6..1e6). Non-positive or non-finite
/// `x` gives NaN.
#[inline(never)]
fn pow_2_3(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return f64::NAN;
    }
    let e = ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023; // unbiased exponent (subnormals: -1023)
    let e3 = if e >= 0 { (e + 1) / 3 } else { (e - 1) / 3 };
    let mut y = f64::from_bits(((e3 + 1023) as u64) << 52);
    for _ in 0..8 {
        y = (2.0 * y + x / (y * y)) / 3.0;
    }
    y * y
}

/// `x mod 2π` with the sign of `x` (C `fmod`), via truncation: exact enough for the few revolutions of
/// angle SGP4 accumulates (relative error 1e-16 of |x|); non-finite stays non-finite.
#[inline]
fn fmod_2pi(x: f64) -> f64 {
    if !x.is_finite() {
        return x;
    }
    let k = (x / TWO_PI) as i64; // truncates toward zero; saturation cannot matter at |x| < 1e18
    x - (k as f64) * TWO_PI
}

fn out_of_range(field: &'static str, allowed: &'static str) -> ConfigError {
    ConfigError::OutOfRange { field, allowed }
}

impl Sgp4 {
    /// Initialises SGP4 from a parsed TLE.
    ///
    /// Errors (naming the TLE field): eccentricity outside [0, 1), mean motion not positive or giving a
    /// period of 225 min or more (deep space: SDP4 is not implemented), non-finite elements, or a
    /// perigee below the Earth's surface.
    ///
    /// ```
    /// use adcs_core::models::{orbit_source::Tle, sgp4_near_earth::Sgp4};
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let sgp4 = Sgp4::new(&Tle::parse(l1, l2).unwrap()).unwrap();
    /// let s = sgp4.state_teme_minutes(0.0);
    /// assert!(s.valid && (s.r_m.norm() - 6.78e6).abs() < 3e4);
    /// ```
    pub fn new(tle: &Tle) -> Result<Self, ConfigError> {
        let fields = [
            tle.bstar,
            tle.inclination_rad,
            tle.raan_rad,
            tle.eccentricity,
            tle.arg_perigee_rad,
            tle.mean_anomaly_rad,
            tle.mean_motion_rev_per_day,
        ];
        if fields.iter().any(|x| !x.is_finite()) {
            return Err(ConfigError::NonFinite("tle"));
        }
        let ecco = tle.eccentricity;
        if !(0.0..1.0).contains(&ecco) {
            return Err(out_of_range("tle.eccentricity", "[0, 1)"));
        }
        let no_kozai = tle.mean_motion_rev_per_day * TWO_PI / 1440.0; // rad/min
        if no_kozai <= 0.0 {
            return Err(out_of_range("tle.mean_motion_rev_per_day", "> 0"));
        }
        if TWO_PI / no_kozai >= 225.0 {
            return Err(out_of_range(
                "tle.mean_motion_rev_per_day",
                "> 6.4 rev/day (period below 225 min; deep-space SDP4 is not implemented)",
            ));
        }
        let inclo = tle.inclination_rad;
        let (argpo, mo, nodeo, bstar) = (
            tle.arg_perigee_rad,
            tle.mean_anomaly_rad,
            tle.raan_rad,
            tle.bstar,
        );

        // xke = 60 / sqrt(Re³/μ), in Earth radii^1.5 per minute.
        let xke = 60.0 / ComplexField::sqrt(RE_KM * RE_KM * RE_KM / MU_KM3_S2);
        let x2o3 = 2.0 / 3.0;

        // ---- initl: recover the original (un-Kozai) mean motion and semi-major axis ----
        let eccsq = ecco * ecco;
        let omeosq = 1.0 - eccsq;
        let rteosq = ComplexField::sqrt(omeosq);
        let (sinio, cosio) = ComplexField::sin_cos(inclo);
        let cosio2 = cosio * cosio;
        let ak = pow_2_3(xke / no_kozai);
        let d1 = 0.75 * J2 * (3.0 * cosio2 - 1.0) / (rteosq * omeosq);
        let del1 = d1 / (ak * ak);
        let adel = ak * (1.0 - del1 * del1 - del1 * (1.0 / 3.0 + 134.0 * del1 * del1 / 81.0));
        let del0 = d1 / (adel * adel);
        let no = no_kozai / (1.0 + del0);
        let ao = pow_2_3(xke / no);
        let po = ao * omeosq;
        let con42 = 1.0 - 5.0 * cosio2;
        let con41 = -con42 - cosio2 - cosio2;
        let posq = po * po;
        let rp = ao * (1.0 - ecco);
        if rp < 1.0 {
            return Err(out_of_range(
                "tle (perigee)",
                "perigee above the Earth's surface (mean elements give a perigee inside the Earth)",
            ));
        }

        // ---- sgp4init ----
        let ss = 78.0 / RE_KM + 1.0;
        let qzms2t = {
            let q = (120.0 - 78.0) / RE_KM;
            q * q * q * q
        };
        // Perigee below 220 km: the simplified (isimp) drag model.
        let isimp = rp < 220.0 / RE_KM + 1.0;
        let mut sfour = ss;
        let mut qzms24 = qzms2t;
        let perige = (rp - 1.0) * RE_KM;
        if perige < 156.0 {
            sfour = if perige < 98.0 { 20.0 } else { perige - 78.0 };
            let q = (120.0 - sfour) / RE_KM;
            qzms24 = q * q * q * q;
            sfour = sfour / RE_KM + 1.0;
        }
        let pinvsq = 1.0 / posq;
        let tsi = 1.0 / (ao - sfour);
        let eta = ao * ecco * tsi;
        let etasq = eta * eta;
        let eeta = ecco * eta;
        let psisq = (1.0 - etasq).abs();
        let coef = qzms24 * tsi * tsi * tsi * tsi;
        let coef1 = coef / (psisq * psisq * psisq * ComplexField::sqrt(psisq));
        let cc2 = coef1
            * no
            * (ao * (1.0 + 1.5 * etasq + eeta * (4.0 + etasq))
                + 0.375 * J2 * tsi / psisq * con41 * (8.0 + 3.0 * etasq * (8.0 + etasq)));
        let cc1 = bstar * cc2;
        let cc3 = if ecco > 1.0e-4 {
            -2.0 * coef * tsi * J3OJ2 * no * sinio / ecco
        } else {
            0.0
        };
        let x1mth2 = 1.0 - cosio2;
        let cc4 = 2.0
            * no
            * coef1
            * ao
            * omeosq
            * (eta * (2.0 + 0.5 * etasq) + ecco * (0.5 + 2.0 * etasq)
                - J2 * tsi / (ao * psisq)
                    * (-3.0 * con41 * (1.0 - 2.0 * eeta + etasq * (1.5 - 0.5 * eeta))
                        + 0.75
                            * x1mth2
                            * (2.0 * etasq - eeta * (1.0 + etasq))
                            * ComplexField::cos(2.0 * argpo)));
        let cc5 = 2.0 * coef1 * ao * omeosq * (1.0 + 2.75 * (etasq + eeta) + eeta * etasq);
        let cosio4 = cosio2 * cosio2;
        let temp1 = 1.5 * J2 * pinvsq * no;
        let temp2 = 0.5 * temp1 * J2 * pinvsq;
        let temp3 = -0.468_75 * J4 * pinvsq * pinvsq * no;
        let mdot = no
            + 0.5 * temp1 * rteosq * con41
            + 0.0625 * temp2 * rteosq * (13.0 - 78.0 * cosio2 + 137.0 * cosio4);
        let argpdot = -0.5 * temp1 * con42
            + 0.0625 * temp2 * (7.0 - 114.0 * cosio2 + 395.0 * cosio4)
            + temp3 * (3.0 - 36.0 * cosio2 + 49.0 * cosio4);
        let xhdot1 = -temp1 * cosio;
        let nodedot = xhdot1
            + (0.5 * temp2 * (4.0 - 19.0 * cosio2) + 2.0 * temp3 * (3.0 - 7.0 * cosio2)) * cosio;
        let omgcof = bstar * cc3 * ComplexField::cos(argpo);
        let xmcof = if ecco > 1.0e-4 {
            -x2o3 * coef * bstar / eeta
        } else {
            0.0
        };
        let nodecf = 3.5 * omeosq * xhdot1 * cc1;
        let t2cof = 1.5 * cc1;
        // Guard of the original against division by zero at i = 180°.
        let den = if (cosio + 1.0).abs() > 1.5e-12 {
            1.0 + cosio
        } else {
            1.5e-12
        };
        let xlcof = -0.25 * J3OJ2 * sinio * (3.0 + 5.0 * cosio) / den;
        let aycof = -0.5 * J3OJ2 * sinio;
        let delmo = {
            let d = 1.0 + eta * ComplexField::cos(mo);
            d * d * d
        };
        let sinmao = ComplexField::sin(mo);
        let x7thm1 = 7.0 * cosio2 - 1.0;

        let (mut d2, mut d3, mut d4, mut t3cof, mut t4cof, mut t5cof) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        if !isimp {
            let cc1sq = cc1 * cc1;
            d2 = 4.0 * ao * tsi * cc1sq;
            let temp = d2 * tsi * cc1 / 3.0;
            d3 = (17.0 * ao + sfour) * temp;
            d4 = 0.5 * temp * ao * tsi * (221.0 * ao + 31.0 * sfour) * cc1;
            t3cof = d2 + 2.0 * cc1sq;
            t4cof = 0.25 * (3.0 * d3 + cc1 * (12.0 * d2 + 10.0 * cc1sq));
            t5cof = 0.2
                * (3.0 * d4 + 12.0 * cc1 * d3 + 6.0 * d2 * d2 + 15.0 * cc1sq * (2.0 * d2 + cc1sq));
        }

        let s = Self {
            epoch: tle.epoch,
            bstar,
            ecco,
            argpo,
            inclo,
            sinio,
            cosio,
            mo,
            no,
            nodeo,
            ao,
            xke,
            isimp,
            aycof,
            con41,
            cc1,
            cc4,
            cc5,
            d2,
            d3,
            d4,
            delmo,
            eta,
            argpdot,
            omgcof,
            sinmao,
            t2cof,
            t3cof,
            t4cof,
            t5cof,
            x1mth2,
            x7thm1,
            mdot,
            nodedot,
            xlcof,
            xmcof,
            nodecf,
        };
        let all = [
            s.cc1, s.cc4, s.cc5, s.d2, s.d3, s.d4, s.mdot, s.nodedot, s.argpdot, s.xlcof, s.xmcof,
            s.t3cof, s.t4cof, s.t5cof, s.delmo, s.omgcof, s.nodecf,
        ];
        if all.iter().any(|x| !x.is_finite()) {
            return Err(out_of_range(
                "tle",
                "elements for which the SGP4 coefficients are finite",
            ));
        }
        Ok(s)
    }

    /// Epoch of the elements.
    ///
    /// ```
    /// use adcs_core::models::{orbit_source::Tle, sgp4_near_earth::Sgp4};
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let tle = Tle::parse(l1, l2).unwrap();
    /// assert_eq!(Sgp4::new(&tle).unwrap().epoch(), tle.epoch);
    /// ```
    pub fn epoch(&self) -> Epoch {
        self.epoch
    }

    /// TEME state `tsince_min` minutes after the element epoch, with the reason of a failure.
    ///
    /// ```
    /// use adcs_core::models::{orbit_source::Tle, sgp4_near_earth::{Sgp4, Sgp4Status}};
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let sgp4 = Sgp4::new(&Tle::parse(l1, l2).unwrap()).unwrap();
    /// assert_eq!(sgp4.propagate_minutes(f64::NAN).1, Sgp4Status::TimeInvalid);
    /// ```
    pub fn propagate_minutes(&self, tsince_min: f64) -> (OrbitState, Sgp4Status) {
        let invalid = |status| {
            (
                OrbitState {
                    r_m: Vector3::zeros(),
                    v_mps: Vector3::zeros(),
                    valid: false,
                },
                status,
            )
        };
        let t = tsince_min;
        if !t.is_finite() {
            return invalid(Sgp4Status::TimeInvalid);
        }
        let xke = self.xke;

        // ---- secular gravity and atmospheric drag ----
        let xmdf = self.mo + self.mdot * t;
        let argpdf = self.argpo + self.argpdot * t;
        let nodedf = self.nodeo + self.nodedot * t;
        let mut argpm = argpdf;
        let mut mm = xmdf;
        let t2 = t * t;
        let mut nodem = nodedf + self.nodecf * t2;
        let mut tempa = 1.0 - self.cc1 * t;
        let mut tempe = self.bstar * self.cc4 * t;
        let mut templ = self.t2cof * t2;
        if !self.isimp {
            let delomg = self.omgcof * t;
            let delmtemp = 1.0 + self.eta * ComplexField::cos(xmdf);
            let delm = self.xmcof * (delmtemp * delmtemp * delmtemp - self.delmo);
            let temp = delomg + delm;
            mm = xmdf + temp;
            argpm = argpdf - temp;
            let t3 = t2 * t;
            let t4 = t3 * t;
            tempa = tempa - self.d2 * t2 - self.d3 * t3 - self.d4 * t4;
            tempe += self.bstar * self.cc5 * (ComplexField::sin(mm) - self.sinmao);
            templ += self.t3cof * t3 + t4 * (self.t4cof + t * self.t5cof);
        }
        let am = self.ao * tempa * tempa;
        let em0 = self.ecco - tempe;
        // Written so that NaN fails the test too.
        if !((-0.001..1.0).contains(&em0) && am >= 0.95) {
            return invalid(Sgp4Status::MeanElementsOutOfRange);
        }
        let nm = xke / (am * ComplexField::sqrt(am));
        // Drag run backwards grows the mean orbit without bound: past a 225 min period it is a deep-space
        // orbit, outside this near-Earth theory (the same bound `new` applies to the elements).
        if nm < NM_MIN_RAD_PER_MIN {
            return invalid(Sgp4Status::MeanElementsOutOfRange);
        }
        let em = if em0 < 1.0e-6 { 1.0e-6 } else { em0 };
        mm += self.no * templ;
        let xlm = mm + argpm + nodem;
        nodem = fmod_2pi(nodem);
        argpm = fmod_2pi(argpm);
        let xlm = fmod_2pi(xlm);
        mm = fmod_2pi(xlm - argpm - nodem);
        let (sinip, cosip) = (self.sinio, self.cosio);

        // ---- long-period periodics ----
        let (sinargp, cosargp) = ComplexField::sin_cos(argpm);
        let axnl = em * cosargp;
        let temp = 1.0 / (am * (1.0 - em * em));
        let aynl = em * sinargp + temp * self.aycof;
        let xl = mm + argpm + nodem + temp * self.xlcof * axnl;

        // ---- Kepler's equation for the modified eccentric anomaly (at most 10 iterations) ----
        let u = fmod_2pi(xl - nodem);
        let mut eo1 = u;
        let (mut sineo1, mut coseo1) = (0.0, 1.0);
        for _ in 0..10 {
            (sineo1, coseo1) = ComplexField::sin_cos(eo1);
            let den = 1.0 - coseo1 * axnl - sineo1 * aynl;
            let mut tem5 = (u - aynl * coseo1 + axnl * sineo1 - eo1) / den;
            if !tem5.is_finite() {
                return invalid(Sgp4Status::MeanElementsOutOfRange);
            }
            if tem5.abs() >= 0.95 {
                tem5 = if tem5 > 0.0 { 0.95 } else { -0.95 };
            }
            eo1 += tem5;
            if tem5.abs() < 1.0e-12 {
                break;
            }
        }
        // NOTE: the original evaluates sin/cos of the last iterate before the final increment; so do we
        // (sineo1/coseo1 are from the last loop pass), which keeps the results identical.

        // ---- short-period preliminary quantities ----
        let ecose = axnl * coseo1 + aynl * sineo1;
        let esine = axnl * sineo1 - aynl * coseo1;
        let el2 = axnl * axnl + aynl * aynl;
        let pl = am * (1.0 - el2);
        if pl.is_nan() || pl < 0.0 {
            return invalid(Sgp4Status::SemiLatusRectumNegative);
        }
        let rl = am * (1.0 - ecose);
        let rdotl = ComplexField::sqrt(am) * esine / rl;
        let rvdotl = ComplexField::sqrt(pl) / rl;
        let betal = ComplexField::sqrt(1.0 - el2);
        let temp = esine / (1.0 + betal);
        let sinu = am / rl * (sineo1 - aynl - axnl * temp);
        let cosu = am / rl * (coseo1 - axnl + aynl * temp);
        let mut su = RealField::atan2(sinu, cosu);
        let sin2u = (cosu + cosu) * sinu;
        let cos2u = 1.0 - 2.0 * sinu * sinu;
        let temp = 1.0 / pl;
        let temp1 = 0.5 * J2 * temp;
        let temp2 = temp1 * temp;

        // ---- short-period periodics ----
        let mrt = rl * (1.0 - 1.5 * temp2 * betal * self.con41) + 0.5 * temp1 * self.x1mth2 * cos2u;
        su -= 0.25 * temp2 * self.x7thm1 * sin2u;
        let xnode = nodem + 1.5 * temp2 * cosip * sin2u;
        let xinc = self.inclo + 1.5 * temp2 * cosip * sinip * cos2u;
        let mvt = rdotl - nm * temp1 * self.x1mth2 * sin2u / xke;
        let rvdot = rvdotl + nm * temp1 * (self.x1mth2 * cos2u + 1.5 * self.con41) / xke;

        // ---- orientation vectors ----
        let (sinsu, cossu) = ComplexField::sin_cos(su);
        let (snod, cnod) = ComplexField::sin_cos(xnode);
        let (sini, cosi) = ComplexField::sin_cos(xinc);
        let xmx = -snod * cosi;
        let xmy = cnod * cosi;
        let uv = Vector3::new(
            xmx * sinsu + cnod * cossu,
            xmy * sinsu + snod * cossu,
            sini * sinsu,
        );
        let vv = Vector3::new(
            xmx * cossu - cnod * sinsu,
            xmy * cossu - snod * sinsu,
            sini * cossu,
        );
        let re_m = RE_KM * 1.0e3;
        let v_scale = re_m * xke / 60.0; // Earth radii per minute -> m/s
        let r_m = Vector3::new(uv.x * mrt * re_m, uv.y * mrt * re_m, uv.z * mrt * re_m);
        let v_mps = Vector3::new(
            (mvt * uv.x + rvdot * vv.x) * v_scale,
            (mvt * uv.y + rvdot * vv.y) * v_scale,
            (mvt * uv.z + rvdot * vv.z) * v_scale,
        );
        let finite = [r_m.x, r_m.y, r_m.z, v_mps.x, v_mps.y, v_mps.z]
            .iter()
            .all(|x| x.is_finite());
        if !finite {
            return invalid(Sgp4Status::MeanElementsOutOfRange);
        }
        if mrt < 1.0 {
            return invalid(Sgp4Status::Decayed);
        }
        (
            OrbitState {
                r_m,
                v_mps,
                valid: true,
            },
            Sgp4Status::Ok,
        )
    }

    /// TEME state `minutes` after the element epoch (`valid == false` on any failure).
    ///
    /// ```
    /// use adcs_core::models::{orbit_source::Tle, sgp4_near_earth::Sgp4};
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let sgp4 = Sgp4::new(&Tle::parse(l1, l2).unwrap()).unwrap();
    /// // One orbit later the satellite is back near its start (92.9 min period, J2 drifts it ~100 km).
    /// let (a, b) = (sgp4.state_teme_minutes(0.0), sgp4.state_teme_minutes(92.9));
    /// assert!((a.r_m - b.r_m).norm() < 3e5);
    /// ```
    pub fn state_teme_minutes(&self, minutes: f64) -> OrbitState {
        self.propagate_minutes(minutes).0
    }

    /// TEME state at `epoch`.
    ///
    /// ```
    /// use adcs_core::models::{orbit_source::Tle, sgp4_near_earth::Sgp4};
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let sgp4 = Sgp4::new(&Tle::parse(l1, l2).unwrap()).unwrap();
    /// assert_eq!(sgp4.state_teme(sgp4.epoch().add_seconds(60.0)), sgp4.state_teme_minutes(1.0));
    /// ```
    pub fn state_teme(&self, epoch: Epoch) -> OrbitState {
        self.state_teme_minutes(epoch.seconds_since(self.epoch) / 60.0)
    }

    /// J2000 state at `epoch` (TEME rotated by [`super::orbit_source::teme_to_j2000`]).
    ///
    /// ```
    /// use adcs_core::models::{orbit_source::Tle, sgp4_near_earth::Sgp4};
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let sgp4 = Sgp4::new(&Tle::parse(l1, l2).unwrap()).unwrap();
    /// let (t, j) = (sgp4.state_teme(sgp4.epoch()), sgp4.state_j2000(sgp4.epoch()));
    /// assert!((t.r_m.norm() - j.r_m.norm()).abs() < 1e-6 && (t.r_m - j.r_m).norm() > 1e3);
    /// ```
    pub fn state_j2000(&self, epoch: Epoch) -> OrbitState {
        super::orbit_source::teme_to_j2000(&self.state_teme(epoch), epoch)
    }

    /// Position (m) and velocity (m/s) in J2000 at `epoch` in the flight scalar `T`, or `None` when the
    /// propagation failed: SGP4 in `f64`, then the TEME → J2000 rotation evaluated in `T` (in `f32` its
    /// ~1e-7 rad resolution is 0.7 m at 7 000 km, far below SGP4's own km-level accuracy, and it avoids
    /// the `f64` nutation series on the flight computer).
    ///
    /// ```
    /// use adcs_core::models::{orbit_source::Tle, sgp4_near_earth::Sgp4};
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let sgp4 = Sgp4::new(&Tle::parse(l1, l2).unwrap()).unwrap();
    /// let (r, _v) = sgp4.position_velocity_i::<f32>(sgp4.epoch()).unwrap();
    /// assert!((r - sgp4.state_j2000(sgp4.epoch()).r_m.map(|x| x as f32)).norm() < 2.0);
    /// ```
    pub fn position_velocity_i<T: Real>(&self, epoch: Epoch) -> Option<(Vector3<T>, Vector3<T>)> {
        let s = self.state_teme(epoch);
        if !s.valid {
            return None;
        }
        let m = frames::rot_i_teme::<T>(epoch);
        let r = s.r_m.map(T::lit);
        let v = s.v_mps.map(T::lit);
        Some((
            crate::math::lin3::mat_vec(&m, &r),
            crate::math::lin3::mat_vec(&m, &v),
        ))
    }

    /// ECEF state at `epoch` (see [`super::orbit_source::teme_to_ecef`]).
    ///
    /// ```
    /// use adcs_core::models::{orbit_source::Tle, sgp4_near_earth::Sgp4};
    /// let l1 = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    /// let l2 = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";
    /// let sgp4 = Sgp4::new(&Tle::parse(l1, l2).unwrap()).unwrap();
    /// let e = sgp4.state_ecef(sgp4.epoch());
    /// // The Earth turns under the orbit: ECEF speed is below the inertial 7.66 km/s.
    /// assert!(e.valid && e.v_mps.norm() < 7.66e3);
    /// ```
    pub fn state_ecef(&self, epoch: Epoch) -> OrbitState {
        super::orbit_source::teme_to_ecef(&self.state_teme(epoch), epoch)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const L1: &[u8] = b"1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999";
    const L2: &[u8] = b"2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607";

    fn iss() -> Sgp4 {
        Sgp4::new(&Tle::parse(L1, L2).unwrap()).unwrap()
    }

    #[test]
    fn energy_and_angular_momentum_are_nearly_those_of_the_mean_orbit() {
        // Against the two-body problem (outside SGP4): the specific energy −μ/(2a) with a from the
        // Kozai mean motion agrees to the J2 short-period level (|Δa|/a < 2e-3, ~13 km), and the
        // angular momentum direction gives the TLE inclination within 0.1°.
        let s = iss();
        let mu = MU_KM3_S2 * 1e9;
        let n = 15.498_153_61 * TWO_PI / 86_400.0;
        let a_mean = (mu / (n * n)).cbrt();
        for m in [0.0, 17.0, 45.5, 300.0, 1440.0] {
            let st = s.state_teme_minutes(m);
            assert!(st.valid);
            let e = st.v_mps.norm_squared() / 2.0 - mu / st.r_m.norm();
            let a = -mu / (2.0 * e);
            assert!(
                ((a - a_mean) / a_mean).abs() < 2e-3,
                "{m}: a {a} vs {a_mean}"
            );
            let h = st.r_m.cross(&st.v_mps);
            let inc = (h.z / h.norm()).acos().to_degrees();
            assert!((inc - 51.6416).abs() < 0.1, "{m}: {inc}");
        }
    }

    #[test]
    fn rejects_bad_elements_with_the_field_named() {
        let tle = Tle::parse(L1, L2).unwrap();
        let mut t = tle;
        t.eccentricity = 1.2;
        assert_eq!(
            Sgp4::new(&t),
            Err(ConfigError::OutOfRange {
                field: "tle.eccentricity",
                allowed: "[0, 1)"
            })
        );
        let mut t = tle;
        t.mean_motion_rev_per_day = 1.0027; // geostationary: deep space
        assert!(matches!(
            Sgp4::new(&t),
            Err(ConfigError::OutOfRange {
                field: "tle.mean_motion_rev_per_day",
                ..
            })
        ));
        let mut t = tle;
        t.bstar = f64::NAN;
        assert!(matches!(Sgp4::new(&t), Err(ConfigError::NonFinite(_))));
        let mut t = tle;
        t.mean_motion_rev_per_day = -15.0;
        assert!(Sgp4::new(&t).is_err());
    }

    #[test]
    fn heavy_drag_ends_in_a_status_not_a_crash() {
        // B* = 0.5 /Re decays the ISS orbit within days: every later time must return a status.
        let mut t = Tle::parse(L1, L2).unwrap();
        t.bstar = 0.5;
        let s = Sgp4::new(&t).unwrap();
        let (st, status) = s.propagate_minutes(30.0 * 1440.0);
        assert!(!st.valid && status != Sgp4Status::Ok, "{status:?}");
        for m in [f64::INFINITY, -f64::INFINITY, 1e300, -1e300] {
            let (st, status) = s.propagate_minutes(m);
            assert!(!st.valid && status != Sgp4Status::Ok && st.r_m == Vector3::zeros());
        }
    }

    #[test]
    fn far_backwards_the_orbit_leaves_the_near_earth_domain() {
        // Backwards, drag raises the mean orbit (tempa = 1 - cc1 t grows); a century before the epoch
        // the mean period is far beyond 225 min, which the near-Earth theory does not cover.
        let s = iss();
        let century_min = 100.0 * 365.25 * 1440.0;
        for m in [-century_min, century_min] {
            let (st, status) = s.propagate_minutes(m);
            assert!(
                !st.valid && status == Sgp4Status::MeanElementsOutOfRange,
                "{m}: {status:?}"
            );
        }
        let (st, status) = s.propagate_minutes(-3.0 * 1440.0);
        assert!(st.valid && status == Sgp4Status::Ok);
    }

    #[test]
    fn pow_2_3_is_full_precision() {
        // Against std's correctly rounded-ish cbrt: 4 ulp relative (Newton's last step rounds twice).
        let mut x = 1e-6_f64;
        while x < 1e6 {
            let r = x.cbrt() * x.cbrt();
            assert!(((pow_2_3(x) - r) / r).abs() < 4.0 * f64::EPSILON, "{x}");
            x *= 1.37;
        }
        assert!(pow_2_3(0.0).is_nan() && pow_2_3(-1.0).is_nan() && pow_2_3(f64::NAN).is_nan());
        assert!(pow_2_3(f64::INFINITY).is_nan());
    }

    #[test]
    fn low_perigee_uses_the_simplified_drag_model() {
        // Perigee below 220 km switches to isimp (Vallado): still propagates, finite.
        let mut t = Tle::parse(L1, L2).unwrap();
        t.mean_motion_rev_per_day = 16.2;
        let s = Sgp4::new(&t).unwrap();
        assert!(s.isimp);
        assert!(s.state_teme_minutes(60.0).valid);
        assert!(!iss().isimp);
    }
}
