"""Control laws (``adcs_core::control``), each a class holding its validated config and state with a
``step(...)`` that calls the flight code once, so a notebook can drive it sample by sample.

* :class:`Bdot`: B-dot detumbling (filtered finite difference, dipole ``−k·Ḃ⊥/|B|²``, per-axis limits).
* :class:`QuaternionFeedback`: quaternion-feedback tracking (PD, optional integral with anti-windup);
  :func:`pd_gains` designs ``k_p = 2 J ω_n²``, ``k_d = 2 ζ J ω_n``.
* :class:`Bcross`: B-cross rate damping ``m = k (ω × B)/|B|²``.
* :class:`SunPointingSeedB`: the magnetorquer sun-pointing laws (9)/(10) of seed B; :func:`sun_perp_b`.
* :class:`SafeSunSpin`: safe-mode major-axis spin with the momentum at the Sun.
* :class:`BdotBangBang`: bang-bang B-dot (``±m_max`` against ``sign(Ḃ)``) with a Schmitt trigger.
* :class:`TimeSharing`: the magnetometer/torquer duty cycle (:class:`Phase` per step);
  :func:`time_sharing_gate` zeroes a command outside the actuation window.
* :class:`MomentumManagement`: reaction-wheel momentum unloading with magnetorquers.
* :func:`avanzini_giulietti_gain`: the B-dot gain ``2 ω_orb (1 + sin ξ_m) J_min``.
* :class:`Status`: the status bits every output carries (``Status(cmd.status)`` names them).

A measurement passed as ``None`` (not read, or not trusted) reaches the law as invalid: zero command and
the matching status bit. :class:`DipoleCommand` is :class:`adcs.actuation.DipoleCommand`.

Sources: seed B is Ignatov & Sazonov, *Stabilisation of the solar-orientation mode of an Earth satellite by
an electromagnetic control system*, KIAM Preprint 80, 2017 (sections and equations as numbered in the
project's DIGEST).
"""

from enum import IntFlag

from adcs._adcs import (
    Bcross,
    Bdot,
    BdotBangBang,
    DipoleCommand,
    MomentumManagement,
    Phase,
    TimeSharing,
    QuaternionFeedback,
    SafeSunSpin,
    SunPointingSeedB,
    control_status_bits,
)
from adcs._adcs import control_pd_gains as pd_gains
from adcs._adcs import control_sun_perp_b as sun_perp_b
from adcs._adcs import control_avanzini_giulietti_gain as avanzini_giulietti_gain
from adcs._adcs import control_time_sharing_gate as time_sharing_gate

__all__ = [
    "Bcross",
    "Bdot",
    "BdotBangBang",
    "DipoleCommand",
    "MomentumManagement",
    "Phase",
    "TimeSharing",
    "QuaternionFeedback",
    "SafeSunSpin",
    "Status",
    "SunPointingSeedB",
    "avanzini_giulietti_gain",
    "pd_gains",
    "sun_perp_b",
    "time_sharing_gate",
]

# Built from the Rust constants, so the bits cannot drift from the flight code.
Status = IntFlag("Status", control_status_bits())  # type: ignore[misc]
Status.__doc__ = "Status bits of adcs_core::control::Status (0 = OK)."
Status.__module__ = __name__
