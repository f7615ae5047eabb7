//! Time scales and epochs (UTC, TT), GMST/ERA.
