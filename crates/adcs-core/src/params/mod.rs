//! The flight cycle's parameter table: one validated, `const`-constructible table of plain numbers that
//! configures the whole cycle (issue 23 "Parameters"; the conventions of DIGEST Part C for frames and
//! quaternions).
//!
//! * [`ParamTable::DEFAULT`] is a `const`: a flight image keeps its table as a `static` in flash.
//! * Each parameter has a stable id, a unit, a kind and an allowed range ([`INFO`], documented field by
//!   field in `crates/adcs-core/README.md`, section "Parameters"). [`ParamTable::set`] patches one
//!   parameter from the ground and refuses a value outside its range with a [`Refusal`] naming the id,
//!   the value and the range; [`ParamTable::patch`] also checks the whole cycle's consistency and keeps
//!   the table unchanged if it fails.
//! * [`ParamTable::to_bytes`] / [`ParamTable::from_bytes`] store it in non-volatile memory with a
//!   version and a CRC-32 ([`image`]); a wrong CRC, length or version is refused with its reason.
//! * [`ParamTable::fsw_config`] is the validated [`FswConfig`]: one cycle period for every law, persistence
//!   times in seconds converted to cycles once (rounded up), sensor alignments and rod scale factors.
//!
//! [`crate::fsw_spec`] turns a spacecraft's specification into a table. The values are `f64` in every
//! flight scalar (converted once by [`ParamTable::fsw_params`]): one table configures an `f32` and an
//! `f64` cycle alike.
//!
//! ```
//! use adcs_core::params::{ParamTable, P};
//! let mut t = ParamTable::DEFAULT;
//! assert_eq!(t.get_p(P::CycleDtS), 0.1);
//! // The mode manager's calm time from the ground: 90 s.
//! assert!(t.set(P::DetumbleCalmS as u16, 90.0).is_ok());
//! // A negative time is refused with its range.
//! let r = t.set(P::DetumbleCalmS as u16, -1.0).unwrap_err();
//! assert_eq!((r.min, r.max), (0.0, 1e6));
//! assert!(t.fsw_config::<f32>().is_ok());
//! ```

mod build;
mod crc;
pub mod image;
mod table;

pub use build::TableError;
pub use crc::crc32;
pub use image::{IMAGE_LEN, IMAGE_VERSION, ImageError};
pub use table::{COUNT, INFO, Kind, P, ParamInfo};

use crate::Real;
use crate::app::FswConfig;

/// The flight cycle's parameters, one `f64` per id of [`INFO`] (plain old data: `Copy`, no pointers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamTable {
    values: [f64; COUNT],
}

/// Why a parameter value was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefusalReason {
    /// No parameter has this id.
    UnknownId,
    /// NaN or infinite.
    NonFinite,
    /// Outside `[min, max]`.
    OutOfRange,
    /// A count, flag or choice that is not a whole number.
    NotWhole,
}

/// A refused parameter value: which, what, the allowed range and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refusal {
    /// Parameter id.
    pub id: u16,
    /// The value refused.
    pub value: f64,
    /// Smallest allowed value (0 for an unknown id).
    pub min: f64,
    /// Largest allowed value (0 for an unknown id).
    pub max: f64,
    /// Why.
    pub reason: RefusalReason,
}

impl core::fmt::Display for Refusal {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let name = INFO.get(usize::from(self.id)).map_or("?", |i| i.name);
        match self.reason {
            RefusalReason::UnknownId => write!(f, "no parameter has id {}", self.id),
            RefusalReason::NotWhole => write!(
                f,
                "parameter {} `{name}` = {} must be a whole number in [{}, {}]",
                self.id, self.value, self.min, self.max
            ),
            _ => write!(
                f,
                "parameter {} `{name}` = {} is not in [{}, {}]",
                self.id, self.value, self.min, self.max
            ),
        }
    }
}

/// `value` checked against parameter `id`'s kind and range.
fn check(id: u16, value: f64) -> Result<f64, Refusal> {
    let refuse = |min, max, reason| Refusal {
        id,
        value,
        min,
        max,
        reason,
    };
    let i = usize::from(id);
    let (Some(&min), Some(&max), Some(&whole)) =
        (table::MINS.get(i), table::MAXS.get(i), table::WHOLE.get(i))
    else {
        return Err(refuse(0.0, 0.0, RefusalReason::UnknownId));
    };
    if !value.is_finite() {
        return Err(refuse(min, max, RefusalReason::NonFinite));
    }
    if !(value >= min && value <= max) {
        return Err(refuse(min, max, RefusalReason::OutOfRange));
    }
    // Within [min, max] (at most 1e6 for a whole kind), so the cast is exact where the value is whole.
    if whole && f64::from(value as i32) != value {
        return Err(refuse(min, max, RefusalReason::NotWhole));
    }
    Ok(value)
}

impl Default for ParamTable {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl ParamTable {
    /// Every parameter at its default ([`ParamInfo::default`]: seed A's 3U CubeSat at 10 Hz).
    pub const DEFAULT: Self = Self {
        values: table::DEFAULTS,
    };

    /// The table of `values` in id order, every one checked (the first refused is returned).
    pub fn from_values(values: [f64; COUNT]) -> Result<Self, Refusal> {
        let t = Self { values };
        t.validate()?;
        Ok(t)
    }

    /// The values in id order.
    pub fn values(&self) -> &[f64; COUNT] {
        &self.values
    }

    /// The value of parameter `id` (`None`: no such id).
    pub fn get(&self, id: u16) -> Option<f64> {
        self.values.get(usize::from(id)).copied()
    }

    /// The value of parameter `p`.
    pub fn get_p(&self, p: P) -> f64 {
        self.get(p as u16).unwrap_or(0.0)
    }

    /// Sets parameter `id` to `value` if it is within its kind and range; else leaves the table unchanged
    /// and reports the refusal. Consistency across parameters is checked by [`ParamTable::fsw_config`]
    /// (or at once by [`ParamTable::patch`]).
    pub fn set(&mut self, id: u16, value: f64) -> Result<(), Refusal> {
        let v = check(id, value)?;
        if let Some(slot) = self.values.get_mut(usize::from(id)) {
            *slot = v;
        }
        Ok(())
    }

    /// A ground patch: sets parameter `id` to `value` and returns the new validated configuration; if the
    /// value is refused, or the patched table does not configure the cycle (an inconsistency with another
    /// parameter), the table is left unchanged and the error says why.
    ///
    /// ```
    /// use adcs_core::params::{ParamTable, P, TableError};
    /// let mut t = ParamTable::DEFAULT;
    /// // In range, but below the exit rate of 0.0175 rad/s: no hysteresis, refused as a whole.
    /// let e = t.patch::<f32>(P::DetumbleEnterRadS as u16, 0.01).unwrap_err();
    /// assert!(matches!(e, TableError::Config { .. }));
    /// assert_eq!(t, ParamTable::DEFAULT);
    /// ```
    pub fn patch<T: Real>(&mut self, id: u16, value: f64) -> Result<FswConfig<T>, TableError> {
        let mut next = *self;
        next.set(id, value).map_err(TableError::Param)?;
        let cfg = next.fsw_config()?;
        *self = next;
        Ok(cfg)
    }

    /// Every parameter within its kind and range (the first refused is returned).
    pub fn validate(&self) -> Result<(), Refusal> {
        for (i, v) in self.values.iter().enumerate() {
            check(u16::try_from(i).unwrap_or(u16::MAX), *v)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
