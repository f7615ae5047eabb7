//! Failure injection of a run: the rod, magnetometer and gyro failures a scenario asks for, decided once
//! as typed events and applied each tick.
//!
//! A failed sensor keeps drawing its noise (so the other sensors' random streams and its own stay as in a
//! healthy run): a dead one measures a zero truth (it reads only bias and noise), a frozen one repeats
//! its first sample after the failure. A failed rod is open: no current and no dipole, whatever the
//! command; the flight code is told about it only if the scenario reports it.

use crate::scenario::{Scenario, SensorFailure as SensorFailureSpec};
use nalgebra::Vector3;

/// How a sensor fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorFailureKind {
    /// The sensing element reads a zero truth (bias and noise remain).
    Dead,
    /// The output repeats the first sample after the failure.
    Frozen,
}

/// A sensor failure: its kind and onset, s after the start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorFailure {
    /// How it fails.
    pub kind: SensorFailureKind,
    /// When, s after the start.
    pub at_s: f64,
}

impl SensorFailure {
    /// The failure a scenario's `sensors.*_failure` key names, at `at_s`; `None` for `"none"`.
    pub fn from_spec(spec: SensorFailureSpec, at_s: f64) -> Option<Self> {
        let kind = match spec {
            SensorFailureSpec::Dead => SensorFailureKind::Dead,
            SensorFailureSpec::Frozen => SensorFailureKind::Frozen,
            SensorFailureSpec::None => return None,
        };
        Some(Self { kind, at_s })
    }
}

/// A sensor with its (optional) failure, and the frozen sample once taken.
#[derive(Debug, Clone, Default)]
pub struct FailingSensor {
    failure: Option<SensorFailure>,
    frozen: Option<Vector3<f64>>,
}

impl FailingSensor {
    /// A sensor that fails as `failure` says (`None`: never).
    pub fn new(failure: Option<SensorFailure>) -> Self {
        Self {
            failure,
            frozen: None,
        }
    }

    /// The sample at `t_s` of the sensor whose healthy measurement of a truth is `measure` (called
    /// exactly once, so the noise stream advances as in a healthy run).
    pub fn sample(
        &mut self,
        t_s: f64,
        truth: &Vector3<f64>,
        measure: impl FnOnce(&Vector3<f64>) -> Vector3<f64>,
    ) -> Vector3<f64> {
        match self.failure {
            Some(f) if t_s >= f.at_s => match f.kind {
                SensorFailureKind::Dead => measure(&Vector3::zeros()),
                SensorFailureKind::Frozen => {
                    let m = measure(truth);
                    *self.frozen.get_or_insert(m)
                }
            },
            _ => measure(truth),
        }
    }
}

/// Rods that fail open at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodFailure {
    /// Which rods (x, y, z) fail.
    pub failed: [bool; 3],
    /// When, s after the start.
    pub at_s: f64,
    /// The flight code is told (a report) instead of having to find out.
    pub reported: bool,
}

impl RodFailure {
    /// The rods failed at `t_s` (all false before the onset).
    pub fn failed_at(&self, t_s: f64) -> [bool; 3] {
        if t_s >= self.at_s {
            self.failed
        } else {
            [false; 3]
        }
    }

    /// What the flight code is told at `t_s`.
    pub fn reported_at(&self, t_s: f64) -> [bool; 3] {
        if self.reported {
            self.failed_at(t_s)
        } else {
            [false; 3]
        }
    }

    /// The dipole the rods produce at `t_s` for `command_b_am2`: zero on a failed (open) rod.
    pub fn apply(&self, t_s: f64, command_b_am2: &mut Vector3<f64>) {
        for (m, dead) in command_b_am2.iter_mut().zip(self.failed_at(t_s)) {
            if dead {
                *m = 0.0;
            }
        }
    }
}

/// The failures of a run.
#[derive(Debug, Clone, Default)]
pub struct Failures {
    /// Magnetometer.
    pub mag: FailingSensor,
    /// Gyro.
    pub gyro: FailingSensor,
    /// Magnetorquer rods (`None`: none fail).
    pub rods: Option<RodFailure>,
}

impl Failures {
    /// The failures a scenario injects (`sensors.mag_failure`, `sensors.gyro_failure`,
    /// `actuators.failed_rods` with their times).
    pub fn from_scenario(sc: &Scenario) -> Self {
        let se = &sc.sensors;
        let a = &sc.actuators;
        let mask = a.failed_mask();
        Self {
            mag: FailingSensor::new(SensorFailure::from_spec(
                se.mag_failure,
                se.mag_failure_time_s,
            )),
            gyro: FailingSensor::new(SensorFailure::from_spec(
                se.gyro_failure,
                se.gyro_failure_time_s,
            )),
            rods: mask.contains(&true).then_some(RodFailure {
                failed: mask,
                at_s: a.rod_failure_time_s,
                reported: a.rod_failure_reported,
            }),
        }
    }

    /// Rods the flight code is told have failed at `t_s`.
    pub fn rods_reported_at(&self, t_s: f64) -> [bool; 3] {
        self.rods.map_or([false; 3], |r| r.reported_at(t_s))
    }

    /// The dipole the rods produce at `t_s` for `command_b_am2`.
    pub fn apply_to_rods(&self, t_s: f64, command_b_am2: &mut Vector3<f64>) {
        if let Some(r) = &self.rods {
            r.apply(t_s, command_b_am2);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A noiseless sensor that counts its calls: the truth plus the call number on x.
    fn counting(calls: &mut u32) -> impl FnOnce(&Vector3<f64>) -> Vector3<f64> + '_ {
        move |v| {
            *calls += 1;
            v + Vector3::new(f64::from(*calls), 0.0, 0.0)
        }
    }

    #[test]
    fn names_map_to_kinds() {
        assert_eq!(SensorFailure::from_spec(SensorFailureSpec::None, 5.0), None);
        assert_eq!(
            SensorFailure::from_spec(SensorFailureSpec::Dead, 5.0),
            Some(SensorFailure {
                kind: SensorFailureKind::Dead,
                at_s: 5.0
            })
        );
        assert_eq!(
            SensorFailure::from_spec(SensorFailureSpec::Frozen, 1.0).map(|f| f.kind),
            Some(SensorFailureKind::Frozen)
        );
    }

    #[test]
    fn healthy_sensor_measures_the_truth() {
        let mut s = FailingSensor::new(None);
        let mut n = 0;
        let truth = Vector3::new(0.0, 2.0, 0.0);
        assert_eq!(
            s.sample(1e9, &truth, counting(&mut n)),
            Vector3::new(1.0, 2.0, 0.0)
        );
    }

    #[test]
    fn dead_sensor_measures_zero_after_onset_and_keeps_drawing() {
        let mut s = FailingSensor::new(SensorFailure::from_spec(SensorFailureSpec::Dead, 10.0));
        let mut n = 0;
        let truth = Vector3::new(0.0, 2.0, 0.0);
        assert_eq!(
            s.sample(9.9, &truth, counting(&mut n)),
            Vector3::new(1.0, 2.0, 0.0)
        );
        assert_eq!(
            s.sample(10.0, &truth, counting(&mut n)),
            Vector3::new(2.0, 0.0, 0.0)
        );
        assert_eq!(n, 2);
    }

    #[test]
    fn frozen_sensor_repeats_its_first_failed_sample() {
        let mut s = FailingSensor::new(SensorFailure::from_spec(SensorFailureSpec::Frozen, 10.0));
        let mut n = 0;
        let truth = Vector3::new(0.0, 2.0, 0.0);
        s.sample(5.0, &truth, counting(&mut n));
        let first = s.sample(10.0, &truth, counting(&mut n));
        assert_eq!(first, Vector3::new(2.0, 2.0, 0.0));
        let later = s.sample(11.0, &Vector3::new(0.0, 0.0, 7.0), counting(&mut n));
        assert_eq!(later, first);
        // Every tick still draws once.
        assert_eq!(n, 3);
    }

    #[test]
    fn failed_rods_are_open_after_onset_and_reported_only_if_asked() {
        let r = RodFailure {
            failed: [false, true, false],
            at_s: 100.0,
            reported: false,
        };
        let mut m = Vector3::new(0.1, 0.2, 0.3);
        r.apply(99.0, &mut m);
        assert_eq!(m, Vector3::new(0.1, 0.2, 0.3));
        r.apply(100.0, &mut m);
        assert_eq!(m, Vector3::new(0.1, 0.0, 0.3));
        assert_eq!(r.reported_at(200.0), [false; 3]);
        let reported = RodFailure {
            reported: true,
            ..r
        };
        assert_eq!(reported.reported_at(99.0), [false; 3]);
        assert_eq!(reported.reported_at(100.0), [false, true, false]);
        let none = Failures::default();
        assert_eq!(none.rods_reported_at(1e9), [false; 3]);
    }
}
