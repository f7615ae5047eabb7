"""Attitude estimators (``adcs_core::estimation``).

* :func:`triad`: TRIAD from two vector observations (the more accurate one is the primary).
* :func:`quest`: QUEST over up to 4 vector observations.
* :class:`Mekf`: multiplicative extended Kalman filter (gyro propagation, bias, sequential vector
  updates), a class holding its validated parameters and state with ``step(...)``.
* :class:`MagMonitor`: magnetometer health (magnitude against the field model, frozen output; latched).
* :class:`GyroMonitor`: gyro health (against the magnetometer-derived rate, frozen output; latched) and the
  substitute rate.

A vector observation is a tuple ``(body_b, reference_i, sigma_rad)``: the measured direction in the body
frame, the modelled direction in the inertial frame, and its 1σ angular error (rad). Quaternions are
scalar first, ``q_ib`` maps body components to inertial.
"""

from adcs._adcs import GyroMonitor, MagMonitor, Mekf
from adcs._adcs import estimation_quest as quest
from adcs._adcs import estimation_triad as triad

__all__ = ["GyroMonitor", "MagMonitor", "Mekf", "quest", "triad"]
