//! Mixed use of the flight side: the built-in `adcs-core` cycle (its estimator, mode manager and FDIR,
//! DESIGN "the shape of a law") with only the law replaced by a user's [`ControlLaw`].
//!
//! Each cycle [`WithLaw`] steps the built-in cycle ([`BuiltinFsw`]) on the samples, then hands the
//! user law the same samples ([`FlightIn`]) and the cycle's output ([`FlightOut`]: the estimate, the
//! mode, the monitors' verdicts and the built-in law's command); the law answers a [`LawCommand`]:
//! its own dipole (and torque demand), or [`LawCommand::Builtin`] to fly the built-in law's command this
//! cycle (for the modes it does not handle). The built-in state keeps running either way, so the mode
//! manager sees the same estimate and samples whichever law flies, and the rod monitor is told the
//! dipole actually flown (`adcs_core::app::FswState::record_flown_dipole`).
//!
//! ```
//! use adcs_sim::fsw::{ControlLaw, FlightIn, FlightOut, FswError, LawCommand, Mode, WithLaw};
//! use adcs_sim::nalgebra::Vector3;
//!
//! /// In DETUMBLE, a rate-damping law on the estimated rate: m = −k (ω × B) / |B|².
//! struct RateDamping {
//!     k_nms: f64,
//! }
//!
//! impl ControlLaw for RateDamping {
//!     fn name(&self) -> &str {
//!         "rate damping"
//!     }
//!     fn command(&mut self, i: &FlightIn<'_>, cycle: &FlightOut) -> Result<LawCommand, FswError> {
//!         let b2 = i.mag_b_t.norm_squared();
//!         if cycle.mode != Mode::Detumble || !(b2 > 1e-12) {
//!             return Ok(LawCommand::Builtin);
//!         }
//!         let m = -self.k_nms * cycle.omega_est.cross(&i.mag_b_t) / b2;
//!         Ok(LawCommand::dipole(m))
//!     }
//! }
//!
//! let sc = adcs_sim::scenario::Scenario::load(&adcs_sim::scenario::Source::from_path(
//!     concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/detumble-3u.toml").as_ref(),
//! ).unwrap()).unwrap();
//! let mut fsw = WithLaw::new(&sc, RateDamping { k_nms: 2e-5 }).unwrap();
//! let opts = adcs_sim::run::RunOptions { duration_s: Some(1.0), ..Default::default() };
//! let r = adcs_sim::run::run_with(&sc, &opts, &mut fsw).unwrap();
//! assert_eq!(r.summary.simulated_s, 1.0);
//! assert_eq!(adcs_sim::fsw::FlightSoftware::name(&fsw), "adcs-core f32 + rate damping");
//! ```

use crate::fsw::{BuiltinFsw, FlightIn, FlightOut, FlightSoftware, FswError};
use crate::initial::Initial;
use crate::run::RunError;
use crate::scenario::Scenario;
use adcs_core::actuation::dipole::saturate_box_exact;
use nalgebra::Vector3;

/// What a [`ControlLaw`] commands for one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LawCommand {
    /// Fly the built-in law's command this cycle (the law does not handle the current mode).
    Builtin,
    /// Fly this command.
    Command {
        /// Magnetorquer dipole, body frame, A·m² (the rods clamp it to their limits).
        dipole_b_am2: Vector3<f64>,
        /// Torque demand, body frame, N·m (applied only by a scenario's torque actuator,
        /// `actuators.torque_limit_nm`; logged either way).
        torque_b_nm: Vector3<f64>,
    },
}

impl LawCommand {
    /// A dipole command with no torque demand.
    pub fn dipole(dipole_b_am2: Vector3<f64>) -> Self {
        Self::Command {
            dipole_b_am2,
            torque_b_nm: Vector3::zeros(),
        }
    }
}

/// A user's control law flown inside the built-in cycle by [`WithLaw`]: called once per flight cycle,
/// after the built-in cycle, with the cycle's samples and its output (estimate, mode, verdicts, the
/// built-in law's command).
pub trait ControlLaw {
    /// A short name for the summary and errors.
    fn name(&self) -> &str;
    /// This cycle's command. An error ends the run ([`crate::run::RunError::Fsw`], log finished).
    fn command(&mut self, input: &FlightIn<'_>, cycle: &FlightOut) -> Result<LawCommand, FswError>;
}

/// The built-in `adcs-core` cycle with its law replaced by `L` (module doc).
pub struct WithLaw<L> {
    builtin: BuiltinFsw,
    law: L,
    name: String,
}

impl<L: ControlLaw> WithLaw<L> {
    /// The scenario's built-in cycle (as [`crate::run::run`] flies it) around `law`.
    pub fn new(sc: &Scenario, law: L) -> Result<Self, RunError> {
        let n_orb = Initial::from_scenario(sc)?.n_orb;
        Ok(Self::from_builtin(BuiltinFsw::new(sc, n_orb)?, law))
    }

    /// `builtin` around `law`.
    pub fn from_builtin(builtin: BuiltinFsw, law: L) -> Self {
        let name = format!("{} + {}", builtin.name(), law.name());
        Self { builtin, law, name }
    }

    /// The user law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The user law, mutable.
    pub fn law_mut(&mut self) -> &mut L {
        &mut self.law
    }

    /// The user law, back.
    pub fn into_law(self) -> L {
        self.law
    }
}

impl<L: ControlLaw> FlightSoftware for WithLaw<L> {
    fn name(&self) -> &str {
        &self.name
    }

    /// The built-in cycle's torque demand, or the law's ([`LawCommand::Command`]: applied only by a
    /// torque actuator, logged either way).
    fn torque_is_demand(&self) -> bool {
        true
    }

    /// The built-in cycle, then the law. A law's dipole is scaled into the rods' limits with its
    /// direction kept (as the built-in laws limit theirs) and recorded in the cycle as what the rods
    /// were driven at, so that its rod monitor judges the coil currents against the dipole flown; and
    /// `law_status` is zero (the built-in law's status bits describe a command that was not flown).
    /// Everything else is the built-in cycle's (the law sees `rods_failed` in the cycle's output and
    /// re-allocates around a failed rod itself).
    fn step(&mut self, input: &FlightIn<'_>) -> Result<FlightOut, FswError> {
        let mut out = self.builtin.step(input)?;
        if let LawCommand::Command {
            dipole_b_am2,
            torque_b_nm,
        } = self.law.command(input, &out)?
        {
            // Into the rods' box with the direction kept, as the built-in laws limit theirs; a
            // non-finite command is left for the loop to reject.
            let flown = if dipole_b_am2.iter().all(|x| x.is_finite()) {
                saturate_box_exact(&dipole_b_am2, &self.builtin.max_dipole_b_am2())
            } else {
                dipole_b_am2
            };
            self.builtin.record_flown_dipole(&flown);
            out.dipole_b_am2 = flown;
            out.torque_b_nm = torque_b_nm;
            out.law_status = 0;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::{RunOptions, run, run_with};
    use crate::scenario::Source;

    fn detumble_3u(duration_s: f64) -> Scenario {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/detumble-3u.toml"
        );
        let mut sc = Scenario::load(&Source::from_path(path.as_ref()).unwrap()).unwrap();
        sc.duration_s = duration_s;
        sc
    }

    /// Always keeps the built-in command; counts its calls.
    struct Keep(u32);

    impl ControlLaw for Keep {
        fn name(&self) -> &str {
            "keep"
        }
        fn command(&mut self, _: &FlightIn<'_>, _: &FlightOut) -> Result<LawCommand, FswError> {
            self.0 += 1;
            Ok(LawCommand::Builtin)
        }
    }

    #[test]
    fn a_law_that_keeps_the_builtin_command_flies_the_builtin_run_bit_for_bit() {
        // 20 s at 10 Hz: the wrapper must add nothing to the built-in cycle (same summary figures, the
        // same series to the last bit) and call the law once per cycle.
        let sc = detumble_3u(20.0);
        let opts = RunOptions {
            keep_series: true,
            ..RunOptions::default()
        };
        let a = run(&sc, &opts).unwrap();
        let mut fsw = WithLaw::new(&sc, Keep(0)).unwrap();
        let b = run_with(&sc, &opts, &mut fsw).unwrap();
        assert_eq!(fsw.law().0, 200);
        assert_eq!(a.series.omega_ib_b, b.series.omega_ib_b);
        assert_eq!(a.series.dipole_b_am2, b.series.dipole_b_am2);
        assert_eq!(a.series.q_est_ib, b.series.q_est_ib);
        assert_eq!(
            a.summary.final_rate_deg_s.to_bits(),
            b.summary.final_rate_deg_s.to_bits()
        );
    }

    /// Zero dipole, and an error at the 5th call.
    struct FailsAt5(u32);

    impl ControlLaw for FailsAt5 {
        fn name(&self) -> &str {
            "fails"
        }
        fn command(&mut self, _: &FlightIn<'_>, _: &FlightOut) -> Result<LawCommand, FswError> {
            self.0 += 1;
            if self.0 == 5 {
                return Err(FswError::new("law gave up"));
            }
            Ok(LawCommand::dipole(Vector3::zeros()))
        }
    }

    #[test]
    fn a_law_error_ends_the_run_naming_the_law_and_the_time() {
        let sc = detumble_3u(20.0);
        let mut fsw = WithLaw::new(&sc, FailsAt5(0)).unwrap();
        let e = run_with(&sc, &RunOptions::default(), &mut fsw)
            .err()
            .unwrap();
        // The 5th cycle starts at 0.4 s.
        let msg = e.to_string();
        assert!(
            matches!(&e, RunError::Fsw { t_s, .. } if (*t_s - 0.4).abs() < 1e-12),
            "{msg}"
        );
        assert!(
            msg.contains("adcs-core f32 + fails") && msg.contains("law gave up"),
            "{msg}"
        );
    }
}
