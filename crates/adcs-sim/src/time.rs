//! Time scales and epochs (UTC, TAI, TT, UT1), Greenwich sidereal time and the Earth rotation angle.
//!
//! A documented minimal time model, in place of a full time library:
//!
//! - An [`Epoch`] is stored as TT seconds since J2000.0 (2000-01-01 12:00:00 TT, JD 2451545.0 TT) in one
//!   `f64`: its resolution is 6e-8 s in 2013 and 1.2e-7 s in 2030, far below anything the simulator resolves.
//! - UTC ↔ TAI uses the IERS leap-second table (TAI − UTC from 10 s on 1972-01-01 to 37 s since
//!   2017-01-01, IERS Bulletin C). Before 1972 the offset is clamped to 10 s (NOTE: the pre-1972 rubber
//!   second is not modelled). A UTC time inside a leap second (23:59:60) is accepted as the 61st second.
//! - TT = TAI + 32.184 s exactly (IAU 1991).
//! - UT1 = UTC + DUT1, with DUT1 a per-epoch value that defaults to 0 (NOTE: |DUT1| < 0.9 s by definition
//!   of UTC, i.e. at most 13.5″ = 0.0038° of Earth rotation angle if left at 0).
//! - GMST: IAU 1982 formula (Aoki et al. 1982), GMST = 67310.54841 s + (876600 h + 8640184.812866 s) T_u
//!   + 0.093104 s T_u² − 6.2e-6 s T_u³, T_u in Julian centuries of UT1 from J2000.
//! - ERA: IAU 2000, θ = 2π (0.7790572732640 + 1.00273781191135448 D_u), D_u = JD(UT1) − 2451545.0.
//!
//! TDB is taken equal to TT (NOTE: |TDB − TT| < 1.7 ms; irrelevant to the Sun and Moon models used here).

use std::f64::consts::TAU;

/// Seconds per day.
pub const SECONDS_PER_DAY: f64 = 86_400.0;
/// Julian date of J2000.0 (2000-01-01 12:00:00 TT).
pub const JD_J2000: f64 = 2_451_545.0;
/// TT − TAI in seconds (exact, IAU 1991).
pub const TT_MINUS_TAI_S: f64 = 32.184;
/// Days per Julian century.
pub const DAYS_PER_JULIAN_CENTURY: f64 = 36_525.0;

/// Leap-second table: (MJD of the UTC day from which it applies, TAI − UTC in s). IERS Bulletin C
/// (no leap second has been announced after 2017-01-01 up to Bulletin C 70).
const LEAP_SECONDS: [(i64, f64); 28] = [
    (41317, 10.0), // 1972-01-01
    (41499, 11.0), // 1972-07-01
    (41683, 12.0), // 1973-01-01
    (42048, 13.0), // 1974-01-01
    (42413, 14.0), // 1975-01-01
    (42778, 15.0), // 1976-01-01
    (43144, 16.0), // 1977-01-01
    (43509, 17.0), // 1978-01-01
    (43874, 18.0), // 1979-01-01
    (44239, 19.0), // 1980-01-01
    (44786, 20.0), // 1981-07-01
    (45151, 21.0), // 1982-07-01
    (45516, 22.0), // 1983-07-01
    (46247, 23.0), // 1985-07-01
    (47161, 24.0), // 1988-01-01
    (47892, 25.0), // 1990-01-01
    (48257, 26.0), // 1991-01-01
    (48804, 27.0), // 1992-07-01
    (49169, 28.0), // 1993-07-01
    (49534, 29.0), // 1994-07-01
    (50083, 30.0), // 1996-01-01
    (50630, 31.0), // 1997-07-01
    (51179, 32.0), // 1999-01-01
    (53736, 33.0), // 2006-01-01
    (54832, 34.0), // 2009-01-01
    (56109, 35.0), // 2012-07-01
    (57204, 36.0), // 2015-07-01
    (57754, 37.0), // 2017-01-01
];

/// TAI − UTC (s) in force on the UTC day with the given modified Julian day number.
///
/// ```
/// use adcs_sim::time::tai_minus_utc_s;
/// assert_eq!(tai_minus_utc_s(56417), 35.0); // 2013-05-05
/// assert_eq!(tai_minus_utc_s(60000), 37.0); // 2023
/// ```
pub fn tai_minus_utc_s(mjd_utc_day: i64) -> f64 {
    LEAP_SECONDS
        .iter()
        .rev()
        .find(|(mjd, _)| mjd_utc_day >= *mjd)
        .map_or(10.0, |(_, dat)| *dat)
}

/// Days from 1970-01-01 to the proleptic Gregorian civil date (Howard Hinnant's `days_from_civil`
/// algorithm, re-derived here).
fn days_from_civil(year: i32, month: u32, day: u32) -> i64 {
    let y = i64::from(year) - i64::from(month <= 2);
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let m = i64::from(month);
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + i64::from(day) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// Civil date from days since 1970-01-01 (inverse of [`days_from_civil`]).
fn civil_from_days(z: i64) -> (i32, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y as i32, m as u32, d as u32)
}

/// MJD of 1970-01-01.
const MJD_UNIX_EPOCH: i64 = 40_587;
/// MJD of J2000.0 (2000-01-01 12:00).
const MJD_J2000: f64 = 51_544.5;

/// A UTC calendar date and time of day.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UtcDateTime {
    /// Year (proleptic Gregorian).
    pub year: i32,
    /// Month 1..=12.
    pub month: u32,
    /// Day of month 1..=31.
    pub day: u32,
    /// Hour 0..=23.
    pub hour: u32,
    /// Minute 0..=59.
    pub minute: u32,
    /// Seconds 0 ≤ s < 61 (60.x only inside a leap second).
    pub second: f64,
}

/// An instant, stored as TT seconds since J2000.0, with the DUT1 = UT1 − UTC in force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Epoch {
    tt_s: f64,
    dut1_s: f64,
}

impl Epoch {
    /// Epoch from TT seconds since J2000.0.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let e = Epoch::from_tt_seconds_j2000(0.0);
    /// assert_eq!(e.jd_tt(), 2_451_545.0);
    /// ```
    pub fn from_tt_seconds_j2000(tt_s: f64) -> Self {
        Self { tt_s, dut1_s: 0.0 }
    }

    /// Epoch from a UTC calendar date and time (proleptic Gregorian). DUT1 = 0.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// // J2000.0 is 2000-01-01 11:58:55.816 UTC.
    /// let e = Epoch::from_utc(2000, 1, 1, 11, 58, 55.816);
    /// assert!(e.tt_seconds_j2000().abs() < 1e-6);
    /// ```
    pub fn from_utc(year: i32, month: u32, day: u32, hour: u32, minute: u32, second: f64) -> Self {
        let mjd_day = days_from_civil(year, month, day) + MJD_UNIX_EPOCH;
        let sec_of_day = f64::from(hour) * 3600.0 + f64::from(minute) * 60.0 + second;
        let dat = tai_minus_utc_s(mjd_day);
        // Whole days and seconds are combined as differences from J2000 to keep precision.
        let days_from_j2000 = (mjd_day as f64) - MJD_J2000;
        let tt_s = days_from_j2000 * SECONDS_PER_DAY + sec_of_day + dat + TT_MINUS_TAI_S;
        Self { tt_s, dut1_s: 0.0 }
    }

    /// Epoch from a Julian date in UTC (days of 86400 s), e.g. a TLE epoch.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let a = Epoch::from_jd_utc(2_456_417.800_775_463);
    /// let b = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    /// assert!((a.tt_seconds_j2000() - b.tt_seconds_j2000()).abs() < 1e-4);
    /// ```
    pub fn from_jd_utc(jd_utc: f64) -> Self {
        let mjd = jd_utc - 2_400_000.5;
        let mjd_day = mjd.floor();
        let sec_of_day = (mjd - mjd_day) * SECONDS_PER_DAY;
        let dat = tai_minus_utc_s(mjd_day as i64);
        let tt_s = (mjd_day - MJD_J2000) * SECONDS_PER_DAY + sec_of_day + dat + TT_MINUS_TAI_S;
        Self { tt_s, dut1_s: 0.0 }
    }

    /// Epoch from a calendar date in a civil time zone `utc_offset_h` hours ahead of UTC, e.g. Moscow decree
    /// time (ДМВ) = UTC+3 in seed B.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let a = Epoch::from_zone(2013, 5, 5, 10, 13, 7.0, 3.0);
    /// let b = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
    /// assert!((a.tt_seconds_j2000() - b.tt_seconds_j2000()).abs() < 1e-9);
    /// ```
    pub fn from_zone(
        year: i32,
        month: u32,
        day: u32,
        hour: u32,
        minute: u32,
        second: f64,
        utc_offset_h: f64,
    ) -> Self {
        let e = Self::from_utc(year, month, day, hour, minute, second);
        // Leap seconds change only at 00:00 UTC; the zone offset never crosses one for the dates used.
        e.add_seconds(-utc_offset_h * 3600.0)
    }

    /// The same instant with DUT1 = UT1 − UTC set (s).
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0).with_dut1(0.1);
    /// assert_eq!(e.dut1_s(), 0.1);
    /// ```
    pub fn with_dut1(self, dut1_s: f64) -> Self {
        Self { dut1_s, ..self }
    }

    /// DUT1 = UT1 − UTC (s) in force.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// assert_eq!(Epoch::from_tt_seconds_j2000(0.0).dut1_s(), 0.0);
    /// ```
    pub fn dut1_s(&self) -> f64 {
        self.dut1_s
    }

    /// This epoch shifted by `dt_s` SI seconds.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let e = Epoch::from_tt_seconds_j2000(10.0).add_seconds(5.0);
    /// assert_eq!(e.tt_seconds_j2000(), 15.0);
    /// ```
    #[must_use]
    pub fn add_seconds(self, dt_s: f64) -> Self {
        Self {
            tt_s: self.tt_s + dt_s,
            ..self
        }
    }

    /// Seconds from `earlier` to `self`.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let a = Epoch::from_utc(2016, 12, 31, 23, 59, 59.0);
    /// let b = Epoch::from_utc(2017, 1, 1, 0, 0, 0.0);
    /// assert!((b.seconds_since(&a) - 2.0).abs() < 1e-6); // leap second 2016-12-31 23:59:60
    /// ```
    pub fn seconds_since(&self, earlier: &Epoch) -> f64 {
        self.tt_s - earlier.tt_s
    }

    /// TT seconds since J2000.0.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// assert_eq!(Epoch::from_tt_seconds_j2000(3.5).tt_seconds_j2000(), 3.5);
    /// ```
    pub fn tt_seconds_j2000(&self) -> f64 {
        self.tt_s
    }

    /// Julian date in TT.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// assert_eq!(Epoch::from_tt_seconds_j2000(86_400.0).jd_tt(), 2_451_546.0);
    /// ```
    pub fn jd_tt(&self) -> f64 {
        JD_J2000 + self.tt_s / SECONDS_PER_DAY
    }

    /// Julian centuries of TT since J2000.0 (argument of precession, nutation, Sun).
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// assert_eq!(Epoch::from_tt_seconds_j2000(36_525.0 * 86_400.0).centuries_tt(), 1.0);
    /// ```
    pub fn centuries_tt(&self) -> f64 {
        self.tt_s / (SECONDS_PER_DAY * DAYS_PER_JULIAN_CENTURY)
    }

    /// UTC seconds since J2000.0 counted as 86400 s per UTC day (i.e. leap seconds removed), the quantity
    /// civil-calendar arithmetic uses.
    fn utc_seconds_j2000(&self) -> f64 {
        // TAI − UTC depends on the UTC day; one correction iteration converges except inside the leap
        // second itself, where the result is the start of the next day (documented limitation).
        let tai = self.tt_s - TT_MINUS_TAI_S;
        let guess = tai - 32.0;
        let mjd_day = (MJD_J2000 + guess / SECONDS_PER_DAY).floor() as i64;
        let utc = tai - tai_minus_utc_s(mjd_day);
        let mjd_day2 = (MJD_J2000 + utc / SECONDS_PER_DAY).floor() as i64;
        tai - tai_minus_utc_s(mjd_day2)
    }

    /// Julian date in UTC (days of 86400 s).
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let e = Epoch::from_utc(2013, 5, 5, 12, 0, 0.0);
    /// assert!((e.jd_utc() - 2_456_418.0).abs() < 1e-9);
    /// ```
    pub fn jd_utc(&self) -> f64 {
        JD_J2000 + self.utc_seconds_j2000() / SECONDS_PER_DAY
    }

    /// Julian date in UT1 = UTC + DUT1.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let e = Epoch::from_utc(2013, 5, 5, 12, 0, 0.0).with_dut1(0.5);
    /// assert!((e.jd_ut1() - e.jd_utc() - 0.5 / 86_400.0).abs() < 1e-9);
    /// ```
    pub fn jd_ut1(&self) -> f64 {
        JD_J2000 + (self.utc_seconds_j2000() + self.dut1_s) / SECONDS_PER_DAY
    }

    /// UTC calendar date and time.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let u = Epoch::from_utc(2013, 6, 24, 23, 48, 30.0).to_utc();
    /// assert_eq!((u.year, u.month, u.day, u.hour, u.minute), (2013, 6, 24, 23, 48));
    /// assert!((u.second - 30.0).abs() < 1e-6);
    /// ```
    pub fn to_utc(&self) -> UtcDateTime {
        let utc = self.utc_seconds_j2000() + 43_200.0; // from 2000-01-01 00:00
        let days = (utc / SECONDS_PER_DAY).floor();
        let mut sod = utc - days * SECONDS_PER_DAY;
        if sod >= SECONDS_PER_DAY {
            sod = SECONDS_PER_DAY - 1e-9;
        }
        let (year, month, day) = civil_from_days(days as i64 + 10_957); // 1970→2000 is 10957 days
        let hour = (sod / 3600.0).floor();
        let minute = ((sod - hour * 3600.0) / 60.0).floor();
        let second = sod - hour * 3600.0 - minute * 60.0;
        UtcDateTime {
            year,
            month,
            day,
            hour: hour as u32,
            minute: minute as u32,
            second,
        }
    }

    /// Day of year (1 = 1 January) and UTC seconds of day, as space-weather and atmosphere models take them.
    ///
    /// ```
    /// use adcs_sim::time::Epoch;
    /// let (doy, sod) = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0).day_of_year_utc();
    /// assert_eq!(doy, 125);
    /// assert!((sod - 25_987.0).abs() < 1e-6);
    /// ```
    pub fn day_of_year_utc(&self) -> (u32, f64) {
        let u = self.to_utc();
        let doy = days_from_civil(u.year, u.month, u.day) - days_from_civil(u.year, 1, 1) + 1;
        (
            doy as u32,
            f64::from(u.hour) * 3600.0 + f64::from(u.minute) * 60.0 + u.second,
        )
    }
}

/// Greenwich mean sidereal time (rad, in [0, 2π)), IAU 1982 model, from UT1.
///
/// ```
/// use adcs_sim::time::{gmst_rad, Epoch};
/// // Vallado, Fundamentals of Astrodynamics, Example 3-5: 1992-08-20 12:14:00 UT1 → GMST 152.578787886°.
/// let e = Epoch::from_utc(1992, 8, 20, 12, 14, 0.0);
/// assert!((gmst_rad(&e).to_degrees() - 152.578787886).abs() < 1e-6);
/// ```
pub fn gmst_rad(epoch: &Epoch) -> f64 {
    let du = epoch.jd_ut1() - JD_J2000;
    let t = du / DAYS_PER_JULIAN_CENTURY;
    // Split the large linear term: 876600 h × 3600 s/h × T = 86400 s × 36525 × T = 86400 s × du, i.e.
    // one full turn per UT1 day, which drops out modulo 86400 s; keep the fraction of the day.
    let frac_day = du - du.floor();
    let gmst_s =
        67_310.548_41 + frac_day * SECONDS_PER_DAY + 8_640_184.812_866 * t + 0.093_104 * t * t
            - 6.2e-6 * t * t * t;
    (gmst_s / SECONDS_PER_DAY * TAU).rem_euclid(TAU)
}

/// Earth rotation angle (rad, in [0, 2π)), IAU 2000, from UT1.
///
/// ```
/// use adcs_sim::time::{era_rad, Epoch};
/// // At JD(UT1) = 2451545.0 the ERA is 2π × 0.7790572732640.
/// let e = Epoch::from_utc(2000, 1, 1, 12, 0, 0.0).with_dut1(0.0);
/// assert!((era_rad(&e) / std::f64::consts::TAU - 0.779_057_273_264).abs() < 1e-6);
/// ```
pub fn era_rad(epoch: &Epoch) -> f64 {
    let du = epoch.jd_ut1() - JD_J2000;
    let frac = du - du.floor();
    (TAU * (frac + 0.779_057_273_264_0 + 0.002_737_811_911_354_48 * du)).rem_euclid(TAU)
}

/// Earth's mean angular velocity (rad/s), IERS Conventions (2010) nominal value, also the GGM03S value.
pub const OMEGA_EARTH_RAD_S: f64 = 7.292_115e-5;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_round_trip() {
        // Every day over a few centuries maps back to itself (exact integer arithmetic).
        for z in -50_000..50_000_i64 {
            let (y, m, d) = civil_from_days(z);
            assert_eq!(days_from_civil(y, m, d), z);
        }
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert_eq!(days_from_civil(2000, 1, 1), 10_957);
    }

    #[test]
    fn leap_second_table_matches_known_offsets() {
        // TAI−UTC: 32 s in 2000 (since 1999-01-01), 35 s in 2013, 37 s from 2017 (IERS Bulletin C).
        assert_eq!(tai_minus_utc_s(51_544), 32.0);
        assert_eq!(tai_minus_utc_s(56_417), 35.0);
        assert_eq!(tai_minus_utc_s(57_753), 36.0);
        assert_eq!(tai_minus_utc_s(57_754), 37.0);
        assert_eq!(tai_minus_utc_s(40_000), 10.0);
    }

    #[test]
    fn utc_round_trip_through_tt() {
        // to_utc inverts from_utc to 1 µs (f64 resolution of TT seconds is 6e-8 s here).
        let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.25);
        let u = e.to_utc();
        assert_eq!(
            (u.year, u.month, u.day, u.hour, u.minute),
            (2013, 5, 5, 7, 13)
        );
        assert!((u.second - 7.25).abs() < 1e-6);
        // TT − UTC in 2013 = 35 + 32.184 s.
        let utc_from_j2000 = (e.jd_utc() - JD_J2000) * SECONDS_PER_DAY;
        assert!((e.tt_seconds_j2000() - utc_from_j2000 - 67.184).abs() < 1e-5);
    }

    #[test]
    fn gmst_and_era_agree_to_equation_of_origins_size() {
        // GMST − ERA is the accumulated precession in RA (≈ 4612″/century × T) plus a constant < 0.1″;
        // in 2013 (T ≈ 0.134) that is ≈ 618″ = 0.17°. Tolerance 0.01° covers the neglected terms.
        let e = Epoch::from_utc(2013, 5, 5, 7, 13, 7.0);
        let t = e.centuries_tt();
        let d = (gmst_rad(&e) - era_rad(&e)).to_degrees();
        let expected = 4_612.156_534 * t / 3600.0;
        assert!((d - expected).abs() < 0.01, "{d} vs {expected}");
    }
}
