//! The flight scalar type of a wrapper, chosen once at construction by `precision="f32"` or `"f64"`.
//!
//! Every wrapped law, estimator or program is written once as a generic `Core<T: Real>` (config + state);
//! the Python object holds a [`Prec`] of its two instances and reaches it through two macros:
//!
//! * `prec_new!(py, precision, |T| build::<T>(..)?)` parses the `precision` argument (or raises
//!   `InputError` naming it) and evaluates the body once with `T` the chosen scalar type;
//! * `prec!(&mut self.inner, |c| expr)` evaluates `expr` with `c` bound to whichever core is held (the
//!   body is type-checked for both, so it must convert outputs to f64 itself).
//!
//! Adding a law is then a generic core, `inner: Prec<Core<f32>, Core<f64>>`, and one `prec!` per method.

use crate::errors::input_error;
use pyo3::prelude::*;

/// The scalar type requested from Python.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// `"f32"`: the flight build's scalar type.
    F32,
    /// `"f64"`: host double precision.
    F64,
}

impl Precision {
    /// `"f32"` or `"f64"`, else `InputError` naming the argument and the allowed values.
    pub fn parse(py: Python<'_>, s: &str) -> PyResult<Self> {
        match s {
            "f32" => Ok(Self::F32),
            "f64" => Ok(Self::F64),
            other => Err(input_error(
                py,
                format!("`precision` must be \"f64\" or \"f32\"; got {other:?}"),
            )),
        }
    }
}

/// One value in either precision: `A` is the f32 instance, `B` the f64 one.
#[derive(Clone, Copy)]
pub enum Prec<A, B> {
    /// Runs in f32.
    F32(A),
    /// Runs in f64.
    F64(B),
}

impl<A, B> Prec<A, B> {
    /// `"f32"` or `"f64"` (the `precision` property of every wrapper).
    pub fn precision(&self) -> &'static str {
        match self {
            Prec::F32(_) => "f32",
            Prec::F64(_) => "f64",
        }
    }

    /// Pairs two values held in the same precision (`None` when they differ), e.g. a law and the model it
    /// is given.
    pub fn zip<C, D>(self, other: Prec<C, D>) -> Option<Prec<(A, C), (B, D)>> {
        match (self, other) {
            (Prec::F32(a), Prec::F32(c)) => Some(Prec::F32((a, c))),
            (Prec::F64(b), Prec::F64(d)) => Some(Prec::F64((b, d))),
            _ => None,
        }
    }
}

/// Builds a [`Prec`] from a `precision` string; the body is written once, generic in the named type.
macro_rules! prec_new {
    ($py:expr, $precision:expr, |$t:ident| $body:expr) => {
        match $crate::precision::Precision::parse($py, $precision)? {
            $crate::precision::Precision::F32 => {
                type $t = f32;
                $crate::precision::Prec::F32($body)
            }
            $crate::precision::Precision::F64 => {
                type $t = f64;
                $crate::precision::Prec::F64($body)
            }
        }
    };
}

/// Evaluates the body on whichever instance a [`Prec`] holds (optionally naming its scalar type).
macro_rules! prec {
    ($inner:expr, |$c:pat_param| $body:expr) => {
        match $inner {
            $crate::precision::Prec::F32($c) => $body,
            $crate::precision::Prec::F64($c) => $body,
        }
    };
    ($inner:expr, |$c:pat_param, $t:ident| $body:expr) => {
        match $inner {
            $crate::precision::Prec::F32($c) => {
                type $t = f32;
                $body
            }
            $crate::precision::Prec::F64($c) => {
                type $t = f64;
                $body
            }
        }
    };
}

/// Maps a [`Prec`] to another, the body written once (optionally naming the scalar type).
macro_rules! prec_map {
    ($inner:expr, |$c:pat_param| $body:expr) => {
        match $inner {
            $crate::precision::Prec::F32($c) => $crate::precision::Prec::F32($body),
            $crate::precision::Prec::F64($c) => $crate::precision::Prec::F64($body),
        }
    };
}

pub(crate) use {prec, prec_map, prec_new};
