"""Control laws (``adcs_core::control``), each a class holding its validated config and state with a
``step(...)`` that calls the flight code once, so a notebook can drive it sample by sample.

* :class:`Bdot`: B-dot detumbling (filtered finite difference, dipole ``−k·Ḃ⊥/|B|²``, per-axis limits).
* :func:`avanzini_giulietti_gain`: the B-dot gain ``2 ω_orb (1 + sin ξ_m) J_min``.
* :class:`Status`: the status bits every output carries (``Status(cmd.status)`` names them).
"""

from enum import IntFlag

from adcs._adcs import Bdot, DipoleCommand, control_status_bits
from adcs._adcs import control_avanzini_giulietti_gain as avanzini_giulietti_gain

__all__ = ["Bdot", "DipoleCommand", "Status", "avanzini_giulietti_gain"]

# Built from the Rust constants, so the bits cannot drift from the flight code.
Status = IntFlag("Status", control_status_bits())  # type: ignore[misc]
Status.__doc__ = "Status bits of adcs_core::control::Status (0 = OK)."
Status.__module__ = __name__
