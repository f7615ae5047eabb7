//! Magnetorquer rods (three orthogonal rods along body x, y, z).
//!
//! A flight-software tick of length `T` is split into a measurement window `[0, t_w)` with the rods off —
//! the magnetometer samples there, free of rod interference (time-sharing) — and a drive window
//! `[t_w, T)`. The commanded dipole is saturated per axis to `±max_dipole`, then
//!
//! * **linear** drive: the current is quantised to `steps` levels per polarity (`max/steps` per step) and
//!   held over the drive window;
//! * **PWM** drive: each rod runs at full `±max` for `d_k (T − t_w)` from the start of the drive window, with
//!   duty `d_k = |m_k|/max_k` quantised to `1/steps`, so its mean over the drive window is the command.
//!
//! The result is a [`Schedule`] of at most five constant-dipole segments for the integrator.
//!
//! NOTE: the mean dipole over the whole tick is the command times `(T − t_w)/T`; a flight allocation that
//! wants the command on average must scale it by `T/(T − t_w)` (the rods then saturate earlier). The rods'
//! L/R rise time (milliseconds) is neglected.

use adcs_core::ConfigError;
use adcs_core::error::check;
use nalgebra::Vector3;

/// Drive electronics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drive {
    /// Current-controlled, quantised current over the drive window.
    Linear,
    /// Full-scale pulses, quantised duty cycle.
    Pwm,
}

/// Rod parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagnetorquerConfig {
    /// Maximum dipole per rod (A·m²), each > 0.
    pub max_dipole_am2: Vector3<f64>,
    /// Quantisation levels per polarity (current DAC or duty resolution); 0 = continuous.
    pub steps: u32,
    /// Drive mode.
    pub drive: Drive,
    /// Flight-software tick `T` (s).
    pub tick_s: f64,
    /// Rods-off measurement window at the start of each tick `t_w` (s), in [0, T).
    pub measurement_window_s: f64,
}

/// A constant-dipole interval.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Segment {
    /// Length (s).
    pub duration_s: f64,
    /// Dipole (A·m², body axes).
    pub dipole_b_am2: Vector3<f64>,
}

/// Up to five segments covering one tick, in time order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Schedule {
    segments: [Segment; 5],
    len: usize,
}

impl Schedule {
    fn push(&mut self, s: Segment) {
        if s.duration_s > 0.0
            && let Some(slot) = self.segments.get_mut(self.len)
        {
            *slot = s;
            self.len += 1;
        }
    }

    /// The segments in time order.
    ///
    /// ```
    /// use adcs_sim::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
    /// use nalgebra::Vector3;
    /// let c = MagnetorquerConfig { max_dipole_am2: Vector3::repeat(0.2), steps: 0, drive: Drive::Linear, tick_s: 1.0, measurement_window_s: 0.1 };
    /// let s = Magnetorquers::new(c).unwrap().schedule(&Vector3::new(0.1, 0.0, 0.0));
    /// assert_eq!(s.segments().len(), 2);
    /// ```
    pub fn segments(&self) -> &[Segment] {
        self.segments.get(..self.len).unwrap_or(&[])
    }

    /// Mean dipole over the tick.
    ///
    /// ```
    /// use adcs_sim::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
    /// use nalgebra::Vector3;
    /// let c = MagnetorquerConfig { max_dipole_am2: Vector3::repeat(0.2), steps: 0, drive: Drive::Pwm, tick_s: 1.0, measurement_window_s: 0.2 };
    /// let s = Magnetorquers::new(c).unwrap().schedule(&Vector3::new(0.1, -0.05, 0.0));
    /// assert!((s.mean_dipole_b_am2() - Vector3::new(0.08, -0.04, 0.0)).norm() < 1e-15);
    /// ```
    pub fn mean_dipole_b_am2(&self) -> Vector3<f64> {
        let mut sum = Vector3::zeros();
        let mut t = 0.0;
        for s in self.segments() {
            sum += s.dipole_b_am2 * s.duration_s;
            t += s.duration_s;
        }
        if t > 0.0 { sum / t } else { sum }
    }

    /// Dipole at time `t_s` after the start of the tick (for magnetometer interference); zero outside.
    ///
    /// ```
    /// use adcs_sim::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
    /// use nalgebra::Vector3;
    /// let c = MagnetorquerConfig { max_dipole_am2: Vector3::repeat(0.2), steps: 0, drive: Drive::Linear, tick_s: 1.0, measurement_window_s: 0.1 };
    /// let s = Magnetorquers::new(c).unwrap().schedule(&Vector3::new(0.1, 0.0, 0.0));
    /// assert_eq!(s.dipole_at(0.05), Vector3::zeros());
    /// assert_eq!(s.dipole_at(0.5).x, 0.1);
    /// ```
    pub fn dipole_at(&self, t_s: f64) -> Vector3<f64> {
        let mut start = 0.0;
        for s in self.segments() {
            if t_s >= start && t_s < start + s.duration_s {
                return s.dipole_b_am2;
            }
            start += s.duration_s;
        }
        Vector3::zeros()
    }
}

/// Validated rods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Magnetorquers {
    cfg: MagnetorquerConfig,
}

impl Magnetorquers {
    /// Validates the configuration.
    ///
    /// ```
    /// use adcs_sim::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
    /// use nalgebra::Vector3;
    /// let c = MagnetorquerConfig { max_dipole_am2: Vector3::repeat(0.2), steps: 127, drive: Drive::Pwm, tick_s: 0.1, measurement_window_s: 0.1 };
    /// assert!(Magnetorquers::new(c).is_err()); // no drive window left
    /// ```
    pub fn new(cfg: MagnetorquerConfig) -> Result<Self, ConfigError> {
        check::positive3(&cfg.max_dipole_am2, "max_dipole_am2")?;
        let t = check::positive(cfg.tick_s, "tick_s")?;
        let w = check::non_negative(cfg.measurement_window_s, "measurement_window_s")?;
        if w >= t {
            return Err(ConfigError::Inconsistent(
                "measurement_window_s must be shorter than tick_s",
            ));
        }
        Ok(Self { cfg })
    }

    /// The configuration.
    ///
    /// ```
    /// use adcs_sim::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
    /// use nalgebra::Vector3;
    /// let c = MagnetorquerConfig { max_dipole_am2: Vector3::repeat(0.2), steps: 0, drive: Drive::Linear, tick_s: 1.0, measurement_window_s: 0.0 };
    /// assert_eq!(Magnetorquers::new(c).unwrap().config().tick_s, 1.0);
    /// ```
    pub fn config(&self) -> &MagnetorquerConfig {
        &self.cfg
    }

    /// Saturated and quantised per-axis fraction of full scale, in [−1, 1]; non-finite → 0.
    fn fraction(&self, cmd: &Vector3<f64>) -> Vector3<f64> {
        let steps = f64::from(self.cfg.steps);
        cmd.zip_map(&self.cfg.max_dipole_am2, |m, max| {
            if !m.is_finite() {
                return 0.0;
            }
            let f = (m / max).clamp(-1.0, 1.0);
            if self.cfg.steps > 0 {
                (f * steps).round() / steps
            } else {
                f
            }
        })
    }

    /// The dipole schedule of one tick for the commanded dipole `cmd_b_am2` (body axes).
    ///
    /// ```
    /// use adcs_sim::actuators::magnetorquer::{Drive, MagnetorquerConfig, Magnetorquers};
    /// use nalgebra::Vector3;
    /// let c = MagnetorquerConfig { max_dipole_am2: Vector3::repeat(0.2), steps: 0, drive: Drive::Linear, tick_s: 1.0, measurement_window_s: 0.1 };
    /// let s = Magnetorquers::new(c).unwrap().schedule(&Vector3::new(1.0, 0.0, f64::NAN));
    /// assert_eq!(s.segments()[1].dipole_b_am2, Vector3::new(0.2, 0.0, 0.0)); // saturated, NaN → 0
    /// ```
    pub fn schedule(&self, cmd_b_am2: &Vector3<f64>) -> Schedule {
        let f = self.fraction(cmd_b_am2);
        let max = self.cfg.max_dipole_am2;
        let window = self.cfg.measurement_window_s;
        let drive_s = self.cfg.tick_s - window;
        let mut s = Schedule::default();
        s.push(Segment {
            duration_s: window,
            dipole_b_am2: Vector3::zeros(),
        });
        match self.cfg.drive {
            Drive::Linear => s.push(Segment {
                duration_s: drive_s,
                dipole_b_am2: f.component_mul(&max),
            }),
            Drive::Pwm => {
                // On-times of the three rods, sorted; between consecutive ones the set of active rods is
                // constant.
                let on = f.map(|x| x.abs() * drive_s);
                let full = f.zip_map(&max, |x, m| m * x.signum() * f64::from(u8::from(x != 0.0)));
                let mut ends = [on.x, on.y, on.z, drive_s];
                ends.sort_by(f64::total_cmp);
                let mut t = 0.0;
                for end in ends {
                    if end > t {
                        let mid = 0.5 * (t + end);
                        let d = Vector3::new(
                            if mid < on.x { full.x } else { 0.0 },
                            if mid < on.y { full.y } else { 0.0 },
                            if mid < on.z { full.z } else { 0.0 },
                        );
                        s.push(Segment {
                            duration_s: end - t,
                            dipole_b_am2: d,
                        });
                        t = end;
                    }
                }
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg(drive: Drive, steps: u32) -> MagnetorquerConfig {
        MagnetorquerConfig {
            max_dipole_am2: Vector3::new(0.2, 0.2, 0.1),
            steps,
            drive,
            tick_s: 1.0,
            measurement_window_s: 0.2,
        }
    }

    #[test]
    fn pwm_segments_and_mean() {
        let m = Magnetorquers::new(cfg(Drive::Pwm, 0)).unwrap();
        let s = m.schedule(&Vector3::new(0.1, -0.15, 0.1));
        // Duties 0.5, 0.75, 1.0 of the 0.8 s drive window: ends at 0.4, 0.6, 0.8 s → 1 + 3 segments.
        let seg = s.segments();
        assert_eq!(seg.len(), 4);
        assert_eq!(seg[0].dipole_b_am2, Vector3::zeros());
        assert_eq!(seg[1].dipole_b_am2, Vector3::new(0.2, -0.2, 0.1));
        assert_eq!(seg[2].dipole_b_am2, Vector3::new(0.0, -0.2, 0.1));
        assert_eq!(seg[3].dipole_b_am2, Vector3::new(0.0, 0.0, 0.1));
        let total: f64 = seg.iter().map(|x| x.duration_s).sum();
        assert!((total - 1.0).abs() < 1e-15);
        // Mean over the drive window equals the command: mean over the tick is 0.8 × command.
        assert!((s.mean_dipole_b_am2() - Vector3::new(0.08, -0.12, 0.08)).norm() < 1e-15);
    }

    #[test]
    fn linear_quantisation() {
        let m = Magnetorquers::new(cfg(Drive::Linear, 10)).unwrap();
        let s = m.schedule(&Vector3::new(0.033, -0.5, 0.0));
        // 0.033/0.2 = 0.165 → 0.2 (2 of 10 steps) → 0.04 A·m²; −0.5 saturates to −0.2.
        let d = s.segments()[1].dipole_b_am2;
        assert!((d.x - 0.04).abs() < 1e-15 && d.y == -0.2 && d.z == 0.0);
    }

    #[test]
    fn zero_command_and_no_window() {
        let mut c = cfg(Drive::Pwm, 0);
        c.measurement_window_s = 0.0;
        let s = Magnetorquers::new(c).unwrap().schedule(&Vector3::zeros());
        assert_eq!(s.segments().len(), 1);
        assert_eq!(s.mean_dipole_b_am2(), Vector3::zeros());
    }
}
