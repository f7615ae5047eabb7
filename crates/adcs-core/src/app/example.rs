//! A complete, valid configuration of the flight cycle for a 3U CubeSat: the default parameter table
//! ([`crate::params::ParamTable::DEFAULT`]), used by doctests, the firmware probe and as a starting point.

use super::FswParams;
use crate::Real;
use crate::error::ConfigError;
use crate::params::{ParamTable, TableError};

/// The sub-configurations of [`ParamTable::DEFAULT`]: seed A's 3U CubeSat (3 kg, 0.1×0.1×0.3 m,
/// J = diag(0.005, 0.025, 0.025) kg·m², 0.2 A·m² rods of 2 A·m²/A) at 10 Hz.
///
/// ```
/// let p = adcs_core::app::example_params::<f64>().unwrap();
/// assert!(adcs_core::app::FswConfig::new(p).is_ok());
/// // IGRF every 1 s at 10 Hz: every 10 cycles.
/// assert_eq!(p.igrf_period_steps, 10);
/// ```
pub fn example_params<T: Real>() -> Result<FswParams<T>, ConfigError> {
    ParamTable::DEFAULT.fsw_params().map_err(|e| match e {
        TableError::Config { source, .. } => source,
        TableError::Param(_) => ConfigError::Inconsistent("the default parameter table"),
    })
}
