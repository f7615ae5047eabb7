//! MCAP logging.
