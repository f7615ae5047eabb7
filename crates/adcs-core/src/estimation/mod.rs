//! Attitude determination: TRIAD, QUEST, MEKF and sensor processing.
//!
//! * [`observation`]: the vector observation (body measurement, reference direction, 1σ) and the attitude
//!   error convention shared by every estimator.
//! * [`triad`]: TRIAD with the Shuster–Oh covariance.
//! * [`quest`]: QUEST (Shuster) for up to `N` vectors with its measurement-model covariance.
//! * [`mekf`]: multiplicative extended Kalman filter with gyro bias (6-state error).
//! * [`gyroless_rate`]: rate perpendicular to B from successive magnetometer samples (detumbling, no gyro).
//! * [`css`]: coarse sun sensor processing (least-squares Sun vector, eclipse, glint/albedo rejection).
//! * [`mag_calibration`]: magnetometer bias, scale and misalignment correction from parameters.
//! * [`fdir`]: the frozen-output test and persistence counter shared by the sensor monitors.
//! * [`gyro_monitor`]: gyro FDIR (consistency with the magnetometer-derived rate, frozen output) and the
//!   substitute rate while failed.
//! * [`mag_monitor`]: magnetometer FDIR (magnitude against the field model, frozen output).
//!
//! Error convention (all estimators): the attitude is `q_ib` (body → inertial) and its error is the
//! body-frame rotation vector `δθ_b` with `q_true = q_est ⊗ exp(δθ_b)`; every covariance is of `δθ_b`.

pub mod css;
pub mod fdir;
pub mod gyro_monitor;
pub mod gyroless_rate;
pub mod mag_calibration;
pub mod mag_monitor;
pub mod mekf;
pub mod observation;
pub mod quest;
pub mod triad;
