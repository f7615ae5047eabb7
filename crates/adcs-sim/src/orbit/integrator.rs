//! Fixed-step classical Runge–Kutta (RK4) and the adaptive Dormand–Prince 8(5,3) method (DOP853), both
//! generic over a state-derivative closure `f(t, y) -> ẏ` on `SVector<f64, N>` (stack only, no allocation).
//!
//! DOP853: the 12-stage, order-8 explicit method of Dormand & Prince with the 5th- and 3rd-order embedded
//! error estimators combined as in Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed. (1993), §II.10 (err = |h| ‖e₅‖² / √(N (‖e₅‖² + 0.01 ‖e₃‖²))). The coefficients are the published
//! ones of that book. Step-size control: h ← h · clamp(0.9 err^(−1/8), 1/3, 6), FSAL reuse of the last
//! stage. NOTE: the 7th-order dense output of DOP853 is not implemented; [`Dop853::integrate`] stops exactly
//! at the requested end time (the last step is shortened), so outputs at given times are obtained by calling
//! it interval by interval, passing the returned step size on.

// The coefficients are kept with the published 30 digits (rounded by the compiler to f64).
#![allow(clippy::excessive_precision)]

use nalgebra::SVector;

/// One classical RK4 step of size `h` from `(t, y)`.
///
/// ```
/// use adcs_sim::orbit::integrator::rk4_step;
/// use nalgebra::SVector;
/// // ẏ = y, y(0) = 1: one step of 0.1 matches e^0.1 to the RK4 local error (h⁵/120 ≈ 8e-8).
/// let y = rk4_step(&mut |_t, y: &SVector<f64, 1>| *y, 0.0, &SVector::<f64, 1>::new(1.0), 0.1);
/// assert!((y[0] - 0.1_f64.exp()).abs() < 1e-7);
/// ```
pub fn rk4_step<const N: usize, F>(
    f: &mut F,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &(y + k1 * (0.5 * h)));
    let k3 = f(t + 0.5 * h, &(y + k2 * (0.5 * h)));
    let k4 = f(t + h, &(y + k3 * h));
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// Why an adaptive integration stopped early.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The step size fell below the minimum at time `t`.
    #[error("step size underflow at t = {t} s")]
    StepTooSmall {
        /// Time reached (s).
        t: f64,
    },
    /// More than `max_steps` steps were needed.
    #[error("more than the allowed number of steps, stopped at t = {t} s")]
    TooManySteps {
        /// Time reached (s).
        t: f64,
    },
    /// The derivative or the state became non-finite at time `t`.
    #[error("non-finite state or derivative at t = {t} s")]
    NonFinite {
        /// Time reached (s).
        t: f64,
    },
}

/// Statistics of an adaptive run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Derivative evaluations.
    pub evaluations: usize,
    /// Step size proposed for the next step (s), to pass to the next call.
    pub next_h: f64,
}

/// DOP853 configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dop853 {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (in the state's units).
    pub atol: f64,
    /// Largest step (s).
    pub h_max: f64,
    /// Step below which the run fails (s).
    pub h_min: f64,
    /// Maximum number of steps per call.
    pub max_steps: usize,
}

impl Default for Dop853 {
    fn default() -> Self {
        Self {
            rtol: 1e-12,
            atol: 1e-9,
            h_max: f64::INFINITY,
            h_min: 1e-10,
            max_steps: 10_000_000,
        }
    }
}

// Dormand–Prince 8(5,3) coefficients (Hairer, Nørsett & Wanner 1993, published table).
const C: [f64; 12] = [
    0.0,
    0.526_001_519_587_677_318_785_587_544_488e-1,
    0.789_002_279_381_515_978_178_381_316_732e-1,
    0.118_350_341_907_227_396_726_757_197_510,
    0.281_649_658_092_772_603_273_242_802_490,
    0.333_333_333_333_333_333_333_333_333_333,
    0.25,
    0.307_692_307_692_307_692_307_692_307_692,
    0.651_282_051_282_051_282_051_282_051_282,
    0.6,
    0.857_142_857_142_857_142_857_142_857_142,
    1.0,
];

const A: [[f64; 12]; 12] = {
    let mut a = [[0.0; 12]; 12];
    a[1][0] = 5.260_015_195_876_773_187_855_875_444_88e-2;
    a[2][0] = 1.972_505_698_453_789_945_445_953_291_83e-2;
    a[2][1] = 5.917_517_095_361_369_836_337_859_875_49e-2;
    a[3][0] = 2.958_758_547_680_684_918_168_929_937_75e-2;
    a[3][2] = 8.876_275_643_042_054_754_506_789_813_24e-2;
    a[4][0] = 2.413_651_341_592_666_855_023_697_986_65e-1;
    a[4][2] = -8.845_494_793_282_860_853_448_649_627_17e-1;
    a[4][3] = 9.248_340_032_617_920_031_157_379_665_43e-1;
    a[5][0] = 3.703_703_703_703_703_703_703_703_703_7e-2;
    a[5][3] = 1.708_286_087_294_738_712_796_044_821_73e-1;
    a[5][4] = 1.254_676_875_668_224_250_166_918_141_23e-1;
    a[6][0] = 3.710_937_5e-2;
    a[6][3] = 1.702_522_110_195_440_393_149_780_602_72e-1;
    a[6][4] = 6.021_653_898_045_596_068_502_193_972_83e-2;
    a[6][5] = -1.757_812_5e-2;
    a[7][0] = 3.709_200_011_850_479_271_087_793_198_36e-2;
    a[7][3] = 1.703_839_257_122_399_938_102_140_547_05e-1;
    a[7][4] = 1.072_620_304_463_732_846_518_091_991_68e-1;
    a[7][5] = -1.531_943_774_862_440_175_279_361_582_36e-2;
    a[7][6] = 8.273_789_163_814_022_887_584_737_660_02e-3;
    a[8][0] = 6.241_109_587_160_757_171_144_295_778_12e-1;
    a[8][3] = -3.360_892_629_446_941_294_068_571_098_25;
    a[8][4] = -8.682_193_468_417_260_068_181_898_914_53e-1;
    a[8][5] = 2.759_209_969_944_670_830_494_156_007_97e1;
    a[8][6] = 2.015_406_755_047_789_340_861_867_889_79e1;
    a[8][7] = -4.348_988_418_106_995_884_773_662_551_44e1;
    a[9][0] = 4.776_625_364_382_643_658_904_339_085_27e-1;
    a[9][3] = -2.488_114_619_971_667_641_926_425_864_68;
    a[9][4] = -5.902_908_268_368_429_963_714_464_757_43e-1;
    a[9][5] = 2.123_005_144_818_119_423_472_889_498_97e1;
    a[9][6] = 1.527_923_363_288_242_358_325_969_229_38e1;
    a[9][7] = -3.328_821_096_898_486_291_944_532_655_87e1;
    a[9][8] = -2.033_120_170_850_862_613_582_229_285_93e-2;
    a[10][0] = -9.371_424_300_859_873_257_170_402_165_8e-1;
    a[10][3] = 5.186_372_428_844_063_708_300_238_532_09;
    a[10][4] = 1.091_437_348_996_729_578_185_002_546_54;
    a[10][5] = -8.149_787_010_746_926_125_139_972_673_57;
    a[10][6] = -1.852_006_565_999_695_986_415_661_807_01e1;
    a[10][7] = 2.273_948_709_935_050_428_189_700_567_34e1;
    a[10][8] = 2.493_605_552_679_652_389_870_893_967_62;
    a[10][9] = -3.046_764_471_898_219_500_382_366_902_2;
    a[11][0] = 2.273_310_147_516_538_207_923_597_684_49;
    a[11][3] = -1.053_449_546_673_725_019_840_666_898_79e1;
    a[11][4] = -2.000_872_058_224_862_499_096_757_184_44;
    a[11][5] = -1.795_893_186_311_879_891_727_659_505_34e1;
    a[11][6] = 2.794_888_452_941_996_005_084_998_088_37e1;
    a[11][7] = -2.858_998_277_135_023_694_740_655_086_74;
    a[11][8] = -8.872_856_933_530_629_544_335_492_892_58;
    a[11][9] = 1.236_056_717_579_430_306_472_662_015_28e1;
    a[11][10] = 6.433_927_460_157_635_303_559_704_840_46e-1;
    a
};

/// 8th-order weights.
const B: [f64; 12] = [
    5.429_373_411_656_876_223_805_357_663_63e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450_312_892_752_408_881_441_139_505_66,
    1.891_517_899_314_500_383_042_815_990_44,
    -5.801_203_960_010_584_781_467_211_422_7,
    3.111_643_669_578_198_944_089_160_623_7e-1,
    -1.521_609_496_625_160_785_561_788_068_05e-1,
    2.013_654_008_040_303_483_747_765_375_01e-1,
    4.471_061_572_777_259_051_768_855_690_43e-2,
];

/// Differences b − b̂₃ of the 3rd-order estimator (nonzero entries 0, 8, 11 differ from B).
const BHH: [f64; 3] = [
    0.244_094_488_188_976_377_952_755_905_512,
    0.733_846_688_281_611_857_341_361_741_547,
    0.220_588_235_294_117_647_058_823_529_412e-1,
];

/// 5th-order error estimator weights.
const E5: [f64; 12] = [
    0.131_200_449_941_948_807_325_010_299_6e-1,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.122_515_644_637_620_444_072_056_975_3e1,
    -0.495_758_949_657_250_191_521_407_995_2,
    0.166_437_718_245_498_653_696_153_041_5e1,
    -0.350_328_848_749_973_681_688_648_729_0,
    0.334_179_118_713_017_479_029_731_884_1,
    0.819_232_064_851_157_124_657_074_261_3e-1,
    -0.223_553_078_638_862_952_588_442_784_5e-1,
];

impl Dop853 {
    /// Integrate from `(t0, y0)` to `t1` (forward or backward). `h0`: first step (s), or `None` for an
    /// automatic choice. Returns the state at `t1` and run statistics.
    ///
    /// ```
    /// use adcs_sim::orbit::integrator::Dop853;
    /// use nalgebra::SVector;
    /// // Harmonic oscillator over 10 periods: the error stays at the tolerance level.
    /// let mut f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
    /// let tau = std::f64::consts::TAU;
    /// let (y, _) = Dop853 { rtol: 1e-12, atol: 1e-12, ..Dop853::default() }
    ///     .integrate(&mut f, 0.0, &SVector::<f64, 2>::new(1.0, 0.0), 10.0 * tau, None).unwrap();
    /// assert!((y[0] - 1.0).abs() < 1e-9 && y[1].abs() < 1e-9);
    /// ```
    pub fn integrate<const N: usize, F>(
        &self,
        f: &mut F,
        t0: f64,
        y0: &SVector<f64, N>,
        t1: f64,
        h0: Option<f64>,
    ) -> Result<(SVector<f64, N>, IntegrationStats), IntegrationError>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let mut stats = IntegrationStats::default();
        let dir = if t1 >= t0 { 1.0 } else { -1.0 };
        let mut t = t0;
        let mut y = *y0;
        if t1 == t0 {
            stats.next_h = h0.unwrap_or(0.0);
            return Ok((y, stats));
        }
        let mut k0 = f(t, &y);
        stats.evaluations += 1;
        let scale = |y: &SVector<f64, N>, yn: &SVector<f64, N>, i: usize| {
            self.atol + self.rtol * y[i].abs().max(yn[i].abs())
        };
        let mut h = match h0 {
            Some(h) if h != 0.0 && h.is_finite() => h.abs(),
            _ => {
                let mut d0 = 0.0;
                let mut d1 = 0.0;
                for i in 0..N {
                    let sc = scale(&y, &y, i);
                    d0 += (y[i] / sc).powi(2);
                    d1 += (k0[i] / sc).powi(2);
                }
                if d0 < 1e-10 || d1 < 1e-10 {
                    1e-6
                } else {
                    0.01 * (d0 / d1).sqrt()
                }
            }
        }
        .min(self.h_max)
            * dir;
        let mut k: [SVector<f64, N>; 12] = [SVector::zeros(); 12];
        let mut last_rejected = false;
        loop {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(IntegrationError::TooManySteps { t });
            }
            let remaining = t1 - t;
            let last = (h.abs() >= remaining.abs())
                || (remaining.abs() - h.abs()) < 1e-12 * t.abs().max(1.0);
            if last {
                h = remaining;
            }
            k[0] = k0;
            for s in 1..12 {
                let mut ys = y;
                for (j, kj) in k.iter().enumerate().take(s) {
                    let a = A[s][j];
                    if a != 0.0 {
                        ys += kj * (a * h);
                    }
                }
                k[s] = f(t + C[s] * h, &ys);
            }
            stats.evaluations += 11;
            let mut ynew = y;
            for (b, ks) in B.iter().zip(k.iter()) {
                if *b != 0.0 {
                    ynew += ks * (b * h);
                }
            }
            // Error estimates (without the factor h, applied below).
            let mut err5 = 0.0;
            let mut err3 = 0.0;
            for i in 0..N {
                let sc = scale(&y, &ynew, i);
                let mut e5 = 0.0;
                for (e, ks) in E5.iter().zip(k.iter()) {
                    e5 += e * ks[i];
                }
                let sum_b: f64 = B.iter().zip(k.iter()).map(|(b, ks)| b * ks[i]).sum();
                let e3 = sum_b - BHH[0] * k[0][i] - BHH[1] * k[8][i] - BHH[2] * k[11][i];
                err5 += (e5 / sc).powi(2);
                err3 += (e3 / sc).powi(2);
            }
            let mut deno = err5 + 0.01 * err3;
            if deno <= 0.0 {
                deno = 1.0;
            }
            let err = h.abs() * err5 * (1.0 / (N as f64 * deno)).sqrt();
            if !err.is_finite() || !ynew.iter().all(|v| v.is_finite()) {
                // Treat as a rejection with a strong reduction; fail if it persists down to h_min.
                h *= 0.2;
                stats.rejected += 1;
                if h.abs() < self.h_min {
                    return Err(IntegrationError::NonFinite { t });
                }
                continue;
            }
            let fac = (0.9 * err.powf(-1.0 / 8.0)).clamp(1.0 / 3.0, 6.0);
            if err <= 1.0 {
                let k_new = f(t + h, &ynew);
                stats.evaluations += 1;
                stats.accepted += 1;
                t += h;
                y = ynew;
                k0 = k_new;
                let proposal = if last_rejected {
                    h.abs().min(h.abs() * fac)
                } else {
                    h.abs() * fac
                };
                last_rejected = false;
                if last {
                    stats.next_h = proposal.min(self.h_max) * dir;
                    return Ok((y, stats));
                }
                h = proposal.min(self.h_max) * dir;
            } else {
                stats.rejected += 1;
                last_rejected = true;
                h *= fac.min(1.0);
                if h.abs() < self.h_min {
                    return Err(IntegrationError::StepTooSmall { t });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dop853_coefficients_satisfy_order_conditions() {
        // Row sums of A equal C (to 1e-14: coefficients are given to 30 digits, rounded to f64);
        // quadrature conditions Σ b c^k = 1/(k+1) for k = 0..7 (order 8).
        for s in 0..12 {
            let row: f64 = A[s].iter().sum();
            assert!((row - C[s]).abs() < 1e-13, "row {s}: {row} vs {}", C[s]);
        }
        for kexp in 0..8 {
            let q: f64 = B.iter().zip(C.iter()).map(|(b, c)| b * c.powi(kexp)).sum();
            assert!(
                (q - 1.0 / f64::from(kexp + 1)).abs() < 1e-13,
                "k={kexp}: {q}"
            );
        }
        // The error estimator E5 has zero sum (it is a difference of two consistent weight sets).
        assert!(E5.iter().sum::<f64>().abs() < 1e-13);
    }

    #[test]
    fn dop853_convergence_order_is_eight() {
        // Fixed steps (tolerances huge, h_max forcing the step): error ratio for h and h/2 ≈ 2⁸ = 256 on
        // ẏ = −y + sin t. Accept 180..400 (asymptotic regime, round-off negligible at these errors).
        let mut f = |t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(-y[0] + t.sin());
        let exact = |t: f64| {
            // y(0)=1: y = (sin t − cos t)/2 + 1.5 e^{−t}
            0.5 * (t.sin() - t.cos()) + 1.5 * (-t).exp()
        };
        let run = |h: f64, f: &mut dyn FnMut(f64, &SVector<f64, 1>) -> SVector<f64, 1>| {
            let cfg = Dop853 {
                rtol: 1e3,
                atol: 1e3,
                h_max: h,
                ..Dop853::default()
            };
            let mut g = |t: f64, y: &SVector<f64, 1>| f(t, y);
            let (y, _) = cfg
                .integrate(&mut g, 0.0, &SVector::<f64, 1>::new(1.0), 4.0, Some(h))
                .unwrap();
            (y[0] - exact(4.0)).abs()
        };
        let e1 = run(0.5, &mut f);
        let e2 = run(0.25, &mut f);
        let ratio = e1 / e2;
        assert!(
            (180.0..400.0).contains(&ratio),
            "ratio {ratio} ({e1}, {e2})"
        );
    }

    #[test]
    fn rk4_convergence_order_is_four() {
        // Error ratio for h and h/2 ≈ 16 on ẏ = y over [0, 1]; accept 14..18.
        let mut f = |_t: f64, y: &SVector<f64, 1>| *y;
        let run = |n: usize, f: &mut dyn FnMut(f64, &SVector<f64, 1>) -> SVector<f64, 1>| {
            let h = 1.0 / n as f64;
            let mut y = SVector::<f64, 1>::new(1.0);
            let mut g = |t: f64, y: &SVector<f64, 1>| f(t, y);
            for i in 0..n {
                y = rk4_step(&mut g, i as f64 * h, &y, h);
            }
            (y[0] - 1f64.exp()).abs()
        };
        let r = run(10, &mut f) / run(20, &mut f);
        assert!((14.0..18.0).contains(&r), "{r}");
    }

    #[test]
    fn dop853_backward_and_zero_interval() {
        let mut f = |_t: f64, y: &SVector<f64, 1>| *y;
        let cfg = Dop853::default();
        let (y, _) = cfg
            .integrate(&mut f, 1.0, &SVector::<f64, 1>::new(1f64.exp()), 0.0, None)
            .unwrap();
        assert!((y[0] - 1.0).abs() < 1e-10);
        let (y, s) = cfg
            .integrate(&mut f, 1.0, &SVector::<f64, 1>::new(2.0), 1.0, None)
            .unwrap();
        assert_eq!((y[0], s.accepted), (2.0, 0));
    }

    #[test]
    fn dop853_non_finite_derivative_is_an_error() {
        let mut f = |_t: f64, _y: &SVector<f64, 1>| SVector::<f64, 1>::new(f64::NAN);
        let r =
            Dop853::default().integrate(&mut f, 0.0, &SVector::<f64, 1>::new(1.0), 1.0, Some(0.1));
        assert!(r.is_err());
    }
}
