//! `adcs-validation`: the papers' testable claims (DIGEST Part E) and validation against external truth.
//! The tests live in `tests/tests/`; this library holds helpers they share.

/// Degrees to radians.
pub fn deg(x: f64) -> f64 {
    x.to_radians()
}
