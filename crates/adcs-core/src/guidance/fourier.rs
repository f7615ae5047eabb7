//! Implements the Fourier-series control programme of seed A eq. (18) (DIGEST A.12),
//! `M_j(t) = a₀ⱼ/2 + Σₙ₌₁ᵐ aₙⱼ cos(π n t / t_k + ãₙⱼ)` per body axis `j`, on `[0, t_k]`, with the energy
//! of seed A eq. (16), `E = ∫₀^{t_k} |M(t)| dt`, accumulated as the programme runs.
//!
//! * The coefficients (`m` terms, a const generic, in fixed-size arrays) come from an offline optimiser
//!   (seed A: differential evolution); this module only evaluates them onboard.
//! * No trigonometry per term: the config stores `Aₙ = aₙ cos ãₙ`, `Bₙ = aₙ sin ãₙ`, so
//!   `aₙ cos(nθ + ãₙ) = Aₙ cos nθ − Bₙ sin nθ` with `θ = π t/t_k`, and `cos nθ, sin nθ` follow from one
//!   `sin_cos(θ)` by the angle-addition recurrence (error grows about linearly in `n`: ~`n·ε`).
//! * Energy: rectangle rule on the commanded torque, `E += |M(t_i)| dt` per step. NOTE: this is exact for
//!   the zero-order-hold torque the actuator applies over the step (the integral of the held command), not
//!   for the continuous series; the difference is `O(dt²)` per step.
//! * Optional per-axis saturation with the direction kept ([`Status::SATURATED`]); the energy is that of the
//!   saturated command. Outside `[0, t_k]` the command is zero and the status is `finished`.

use crate::Real;
use crate::error::{ConfigError, check};
use crate::math::lin3;
use crate::math::vector::{all_finite, norm};
use crate::sample::Status;
use nalgebra::Vector3;

/// Validated Fourier programme with `M` harmonics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourierConfig<T: Real, const M: usize> {
    half_a0: Vector3<T>,
    cos_coeff: [Vector3<T>; M],
    sin_coeff: [Vector3<T>; M],
    theta_rate: T,
    duration_s: T,
    dt_s: T,
    max_torque_b_nm: Option<Vector3<T>>,
}

/// The named parameters of a [`FourierConfig`] with `M` harmonics (seed A eq. (18) notation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FourierParams<T: nalgebra::Scalar, const M: usize> {
    /// `a₀` per body axis, N·m, finite.
    pub a0_b_nm: Vector3<T>,
    /// `aₙ` per body axis (`amplitude_b_nm[n−1]`), N·m, finite.
    pub amplitude_b_nm: [Vector3<T>; M],
    /// `ãₙ` per body axis (`phase_b_rad[n−1]`), rad, finite.
    pub phase_b_rad: [Vector3<T>; M],
    /// Manoeuvre time `t_k`, s, `> 0`.
    pub duration_s: T,
    /// Step, s, in `(0, duration_s]`.
    pub dt_s: T,
    /// Optional per-axis torque limit, body axes, N·m, each component `> 0`.
    pub max_torque_b_nm: Option<Vector3<T>>,
}

impl<T: Real, const M: usize> FourierConfig<T, M> {
    /// Validates the programme: the fields of [`FourierParams`], each in its documented range.
    ///
    /// ```
    /// use adcs_core::guidance::fourier::{FourierConfig, FourierParams};
    /// use adcs_core::ConfigError;
    /// use nalgebra::Vector3;
    /// let p = FourierParams { a0_b_nm: Vector3::zeros(), amplitude_b_nm: [Vector3::repeat(1e-5_f32); 2],
    ///     phase_b_rad: [Vector3::zeros(); 2], duration_s: 100.0, dt_s: 0.1, max_torque_b_nm: None };
    /// assert!(FourierConfig::<f32, 2>::new(p).is_ok());
    /// assert_eq!(FourierConfig::new(FourierParams { duration_s: -1.0, ..p }),
    ///     Err(ConfigError::OutOfRange { field: "duration_s", allowed: "(0, inf)" }));
    /// ```
    pub fn new(p: FourierParams<T, M>) -> Result<Self, ConfigError> {
        let FourierParams {
            a0_b_nm,
            amplitude_b_nm,
            phase_b_rad,
            duration_s,
            dt_s,
            max_torque_b_nm,
        } = p;
        if !all_finite(&a0_b_nm) {
            return Err(ConfigError::NonFinite("a0_b_nm"));
        }
        if !amplitude_b_nm.iter().all(all_finite) {
            return Err(ConfigError::NonFinite("amplitude_b_nm"));
        }
        if !phase_b_rad.iter().all(all_finite) {
            return Err(ConfigError::NonFinite("phase_b_rad"));
        }
        check::positive(duration_s, "duration_s")?;
        check::positive(dt_s, "dt_s")?;
        if dt_s > duration_s {
            return Err(ConfigError::Inconsistent("dt_s must not exceed duration_s"));
        }
        if let Some(l) = &max_torque_b_nm {
            check::positive3(l, "max_torque_b_nm")?;
        }
        let mut cos_coeff = [Vector3::zeros(); M];
        let mut sin_coeff = [Vector3::zeros(); M];
        for ((c, s), (a, ph)) in cos_coeff
            .iter_mut()
            .zip(sin_coeff.iter_mut())
            .zip(amplitude_b_nm.iter().zip(phase_b_rad.iter()))
        {
            *c = Vector3::new(
                a.x * ph.x.sin_cos_fast().1,
                a.y * ph.y.sin_cos_fast().1,
                a.z * ph.z.sin_cos_fast().1,
            );
            *s = Vector3::new(
                a.x * ph.x.sin_cos_fast().0,
                a.y * ph.y.sin_cos_fast().0,
                a.z * ph.z.sin_cos_fast().0,
            );
        }
        let theta_rate = check::finite(T::pi() / duration_s, "duration_s")?;
        Ok(Self {
            half_a0: a0_b_nm * T::lit(0.5),
            cos_coeff,
            sin_coeff,
            theta_rate,
            duration_s,
            dt_s,
            max_torque_b_nm,
        })
    }

    /// Manoeuvre time `t_k` (s).
    ///
    /// ```
    /// use adcs_core::guidance::fourier::FourierConfig;
    /// use nalgebra::Vector3;
    /// use adcs_core::guidance::fourier::FourierParams;
    /// use adcs_core::ConfigError;
    /// // A step longer than the manoeuvre is refused, naming both fields.
    /// let p = FourierParams { a0_b_nm: Vector3::zeros(), amplitude_b_nm: [], phase_b_rad: [],
    ///     duration_s: 50.0_f64, dt_s: 60.0, max_torque_b_nm: None };
    /// assert_eq!(FourierConfig::<f64, 0>::new(p),
    ///     Err(ConfigError::Inconsistent("dt_s must not exceed duration_s")));
    /// ```
    pub fn duration_s(&self) -> T {
        self.duration_s
    }

    /// Unsaturated series (18) at `t_s` (no range check; `θ = π t / t_k`). Zero for non-finite `t_s`.
    ///
    /// ```
    /// use adcs_core::guidance::fourier::{FourierConfig, FourierParams};
    /// use nalgebra::Vector3;
    /// // a₀ = 0, a₁ = 1 on x with phase 0: M_x = cos(π t / t_k).
    /// let c = FourierConfig::<f64, 1>::new(FourierParams { a0_b_nm: Vector3::zeros(),
    ///     amplitude_b_nm: [Vector3::x()], phase_b_rad: [Vector3::zeros()], duration_s: 10.0, dt_s: 0.1,
    ///     max_torque_b_nm: None }).unwrap();
    /// assert!((c.series(2.5).x - (0.25 * core::f64::consts::PI).cos()).abs() < 1e-15);
    /// ```
    pub fn series(&self, t_s: T) -> Vector3<T> {
        let theta = self.theta_rate * t_s;
        if !theta.is_finite() {
            return Vector3::zeros();
        }
        let (s1, c1) = theta.sin_cos_fast();
        let mut m = self.half_a0;
        // cos(nθ), sin(nθ) by angle addition from (cos θ, sin θ).
        let (mut cn, mut sn) = (c1, s1);
        for (a, b) in self.cos_coeff.iter().zip(self.sin_coeff.iter()) {
            // m += Aₙ cos nθ − Bₙ sin nθ, straight-line (lin3) instead of nalgebra's element loops.
            m = lin3::add(&m, &lin3::sub(&lin3::scale(a, cn), &lin3::scale(b, sn)));
            let c_next = cn * c1 - sn * s1;
            sn = sn * c1 + cn * s1;
            cn = c_next;
        }
        m
    }
}

/// Programme state: steps taken and energy so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourierState<T: Real> {
    /// Steps since the programme start.
    pub step: u32,
    /// Energy `E = ∫|M| dt` so far (N·m·s), eq. (16).
    pub energy_nms: T,
}

impl<T: Real> Default for FourierState<T> {
    fn default() -> Self {
        Self {
            step: 0,
            energy_nms: T::zero(),
        }
    }
}

/// Output of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourierOutput<T: Real> {
    /// Torque command for the step `[t, t + dt]`, body axes (N·m).
    pub torque_b_nm: Vector3<T>,
    /// Energy accumulated including this step (N·m·s).
    pub energy_nms: T,
    /// True once `t ≥ t_k`: the command is zero and the energy no longer grows.
    pub finished: bool,
    /// `SATURATED` when limited, `OVERFLOW | ZEROED` for a non-finite series value.
    pub status: Status,
}

/// One step: evaluates (18) at `t = step·dt`, saturates, accumulates (16).
///
/// ```
/// use adcs_core::guidance::fourier::{step, FourierConfig, FourierParams, FourierState};
/// use nalgebra::Vector3;
/// let cfg = FourierConfig::<f64, 0>::new(FourierParams { a0_b_nm: Vector3::new(2e-6, 0.0, 0.0),
///     amplitude_b_nm: [], phase_b_rad: [], duration_s: 10.0, dt_s: 0.5, max_torque_b_nm: None }).unwrap();
/// let mut st = FourierState::default();
/// let mut e = 0.0;
/// for _ in 0..30 { e = step(&cfg, &mut st).energy_nms; }
/// assert!((e - 1e-6 * 10.0).abs() < 1e-18);   // |a₀/2|·t_k
/// ```
pub fn step<T: Real, const M: usize>(
    cfg: &FourierConfig<T, M>,
    state: &mut FourierState<T>,
) -> FourierOutput<T> {
    let t = T::lit(f64::from(state.step)) * cfg.dt_s;
    // The step [t, t + dt] belongs to the programme while its midpoint is before t_k.
    if t + cfg.dt_s * T::lit(0.5) >= cfg.duration_s {
        return FourierOutput {
            torque_b_nm: Vector3::zeros(),
            energy_nms: state.energy_nms,
            finished: true,
            status: Status::OK,
        };
    }
    state.step = state.step.saturating_add(1);
    let mut status = Status::OK;
    let mut m = cfg.series(t);
    if !all_finite(&m) {
        return FourierOutput {
            torque_b_nm: Vector3::zeros(),
            energy_nms: state.energy_nms,
            finished: false,
            status: Status::OVERFLOW | Status::ZEROED,
        };
    }
    if let Some(l) = &cfg.max_torque_b_nm
        && (m.x.abs() > l.x || m.y.abs() > l.y || m.z.abs() > l.z)
    {
        m = crate::actuation::dipole::saturate_box_exact(&m, l);
        status |= Status::SATURATED;
    }
    let e = state.energy_nms + norm(&m) * cfg.dt_s;
    if e.is_finite() {
        state.energy_nms = e;
    }
    FourierOutput {
        torque_b_nm: m,
        energy_nms: state.energy_nms,
        finished: false,
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;
    use proptest::prelude::*;

    #[test]
    fn constant_torque_energy() {
        // a₀ = (2, −4, 4)·1e-6: |a₀/2| = 3e-6 N·m; t_k = 120 s, dt = 0.1 → E = 3.6e-4 N·m·s.
        // Tolerance 1e-15 relative ×1200 additions ≈ 1e-16 absolute: 1e-15 absolute.
        let cfg = FourierConfig::<f64, 3>::new(FourierParams {
            a0_b_nm: Vector3::new(2e-6, -4e-6, 4e-6),
            amplitude_b_nm: [Vector3::zeros(); 3],
            phase_b_rad: [Vector3::new(0.3, 0.1, 2.0); 3],
            duration_s: 120.0,
            dt_s: 0.1,
            max_torque_b_nm: None,
        })
        .unwrap();
        let mut st = FourierState::default();
        let mut last = None;
        for _ in 0..1300 {
            let o = step(&cfg, &mut st);
            last = Some(o);
        }
        let o = last.unwrap();
        assert!(o.finished && o.torque_b_nm == Vector3::zeros());
        assert_eq!(st.step, 1200);
        assert!((o.energy_nms - 3.6e-4).abs() < 1e-15, "{}", o.energy_nms);
    }

    #[test]
    fn series_matches_direct_sum() {
        // Recurrence vs direct cos(πnt/t_k + ã) for m = 8 terms, literal coefficients; tolerance 1e-14
        // (recurrence error ~ n ε on unit amplitudes).
        let amp: [Vector3<f64>; 8] =
            core::array::from_fn(|n| Vector3::new(1.0 / (n + 1) as f64, -0.5, 0.25 * n as f64));
        let ph: [Vector3<f64>; 8] =
            core::array::from_fn(|n| Vector3::new(0.1 * n as f64, -1.0, 2.5));
        let a0 = Vector3::new(0.2, -0.4, 0.0);
        let tk = 77.0;
        let cfg = FourierConfig::new(FourierParams {
            a0_b_nm: a0,
            amplitude_b_nm: amp,
            phase_b_rad: ph,
            duration_s: tk,
            dt_s: 0.1,
            max_torque_b_nm: None,
        })
        .unwrap();
        for t in [0.0, 1.3, 38.5, 60.0, 77.0] {
            let mut want = a0 * 0.5;
            for (n, (a, p)) in amp.iter().zip(ph.iter()).enumerate() {
                let arg = PI * (n + 1) as f64 * t / tk;
                want += Vector3::new(
                    a.x * (arg + p.x).cos(),
                    a.y * (arg + p.y).cos(),
                    a.z * (arg + p.z).cos(),
                );
            }
            assert!((cfg.series(t) - want).norm() < 1e-14, "t {t}");
        }
    }

    #[test]
    fn f32_recurrence_m6_against_direct_f64() {
        // The flight configuration's size: M = 6 unit-amplitude harmonics, f32 recurrence vs the direct
        // f64 sum of cos(πnt/t_k + ãₙ). Bound 4e-6 per axis: harmonic n carries about (n + 2) ε from
        // the recurrence (sin_cos_fast of θ, n − 1 rotations, the Aₙ, Bₙ products) and n·π ε from the f32
        // rounding of θ = πt/t_k itself, about 100 ε ≈ 6e-6 over n = 1..6 if every error aligned; the
        // errors do not all align (the f32 rounding of t and of the phases is in the reference too).
        let amp: [Vector3<f64>; 6] = [Vector3::repeat(1.0); 6];
        let ph: [Vector3<f64>; 6] =
            core::array::from_fn(|n| Vector3::new(0.1 * n as f64, -1.0, 2.5 - 0.3 * n as f64));
        let tk = 60.0;
        let cfg = FourierConfig::new(FourierParams {
            a0_b_nm: Vector3::zeros(),
            amplitude_b_nm: amp.map(|v| v.cast::<f32>()),
            phase_b_rad: ph.map(|v| v.cast::<f32>()),
            duration_s: 60.0_f32,
            dt_s: 0.1,
            max_torque_b_nm: None,
        })
        .unwrap();
        let mut worst = 0.0_f64;
        for k in 0..600 {
            let t32 = k as f32 * 0.1;
            let t = f64::from(t32);
            let mut want = Vector3::<f64>::zeros();
            for (n, p) in ph.iter().enumerate() {
                let arg = PI * (n + 1) as f64 * t / tk;
                let p32 = p.cast::<f32>().cast::<f64>();
                want += Vector3::new(
                    (arg + p32.x).cos(),
                    (arg + p32.y).cos(),
                    (arg + p32.z).cos(),
                );
            }
            let got = cfg.series(t32).cast::<f64>();
            worst = worst.max((got - want).amax());
        }
        assert!(worst < 4e-6, "worst {worst}");
    }

    #[test]
    fn energy_of_a_single_harmonic() {
        // M = (cos(πt/t_k), 0, 0): E = ∫|cos| = 2 t_k/π. Rectangle rule with 1000 steps: error O(1e-6)
        // relative (the kink of |cos| at t_k/2 costs one step's worth, ~dt/t_k² ). Tolerance 1e-5 relative.
        let tk = 100.0;
        let cfg = FourierConfig::<f64, 1>::new(FourierParams {
            a0_b_nm: Vector3::zeros(),
            amplitude_b_nm: [Vector3::x()],
            phase_b_rad: [Vector3::zeros()],
            duration_s: tk,
            dt_s: 0.1,
            max_torque_b_nm: None,
        })
        .unwrap();
        let mut st = FourierState::default();
        let mut e = 0.0;
        for _ in 0..1001 {
            e = step(&cfg, &mut st).energy_nms;
        }
        let want = 2.0 * tk / PI;
        assert!((e / want - 1.0).abs() < 1e-5, "{e} vs {want}");
    }

    #[test]
    fn saturation_and_f32() {
        // Limit 0.5 on a unit cos: saturated commands within the box, direction kept; f32 series within
        // 1e-6 of f64 (unit amplitudes, 4 terms).
        let amp = [Vector3::new(1.0, 0.5, 0.0), Vector3::new(0.0, 0.3, 0.2)];
        let ph = [Vector3::zeros(), Vector3::new(0.0, 1.0, -1.0)];
        let lim = Vector3::repeat(0.5);
        let c64 = FourierConfig::<f64, 2>::new(FourierParams {
            a0_b_nm: Vector3::zeros(),
            amplitude_b_nm: amp,
            phase_b_rad: ph,
            duration_s: 10.0,
            dt_s: 0.1,
            max_torque_b_nm: Some(lim),
        })
        .unwrap();
        let c32 = FourierConfig::<f32, 2>::new(FourierParams {
            a0_b_nm: Vector3::zeros(),
            amplitude_b_nm: amp.map(|v| v.cast::<f32>()),
            phase_b_rad: ph.map(|v| v.cast::<f32>()),
            duration_s: 10.0,
            dt_s: 0.1,
            max_torque_b_nm: Some(lim.cast::<f32>()),
        })
        .unwrap();
        let o = step(&c64, &mut FourierState::default());
        assert!(o.status.contains(Status::SATURATED));
        let raw = c64.series(0.0);
        assert!(o.torque_b_nm.iter().all(|x| x.abs() <= 0.5));
        assert!((o.torque_b_nm.normalize() - raw.normalize()).norm() < 1e-12);
        for t in [0.0, 3.3, 9.9] {
            assert!((c64.series(t) - c32.series(t as f32).cast::<f64>()).norm() < 1e-6);
        }
    }

    #[test]
    fn config_rejects() {
        let z = Vector3::<f64>::zeros();
        assert_eq!(
            FourierConfig::<f64, 1>::new(FourierParams {
                a0_b_nm: z,
                amplitude_b_nm: [Vector3::new(f64::NAN, 0.0, 0.0)],
                phase_b_rad: [z],
                duration_s: 1.0,
                dt_s: 0.1,
                max_torque_b_nm: None
            }),
            Err(ConfigError::NonFinite("amplitude_b_nm"))
        );
        assert!(
            FourierConfig::<f64, 0>::new(FourierParams {
                a0_b_nm: z,
                amplitude_b_nm: [],
                phase_b_rad: [],
                duration_s: 1.0,
                dt_s: 2.0,
                max_torque_b_nm: None
            })
            .is_err()
        );
        assert!(
            FourierConfig::<f64, 0>::new(FourierParams {
                a0_b_nm: z,
                amplitude_b_nm: [],
                phase_b_rad: [],
                duration_s: 1.0,
                dt_s: 0.1,
                max_torque_b_nm: Some(z)
            })
            .is_err()
        );
        assert!(
            FourierConfig::<f64, 0>::new(FourierParams {
                a0_b_nm: z,
                amplitude_b_nm: [],
                phase_b_rad: [],
                duration_s: 1e-320,
                dt_s: 1e-320,
                max_torque_b_nm: None
            })
            .is_err()
        );
    }

    proptest! {
        #[test]
        fn arbitrary_bits_finite_within_limits(bits in prop::array::uniform8(any::<u32>()), k in any::<u32>()) {
            let f = |i: usize| f32::from_bits(bits.get(i).copied().unwrap_or(0));
            let lim = Vector3::repeat(1e-3_f32);
            if let Ok(cfg) = FourierConfig::<f32, 2>::new(FourierParams {
                a0_b_nm: Vector3::new(f(0), f(1), 0.0),
                amplitude_b_nm: [Vector3::new(f(2), f(3), 1.0), Vector3::repeat(f(4))],
                phase_b_rad: [Vector3::repeat(f(5)), Vector3::zeros()],
                duration_s: f(6),
                dt_s: 0.1f32.min(f(6).abs()),
                max_torque_b_nm: Some(lim),
            }) {
                let mut st = FourierState { step: k, energy_nms: 0.0 };
                for _ in 0..3 {
                    let o = step(&cfg, &mut st);
                    prop_assert!(all_finite(&o.torque_b_nm) && o.energy_nms.is_finite());
                    prop_assert!(o.torque_b_nm.iter().all(|x| x.abs() <= 1e-3));
                }
            }
        }
    }
}
