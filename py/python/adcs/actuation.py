"""Actuator allocation (``adcs_core::actuation``).

* :func:`allocate`: dipole allocation of seed B eqs. (5)–(7).
* :class:`RodDrive`: dipole → per-rod current and PWM duty (linear rod model, failed-rod mask), vectorised.
"""

from adcs._adcs import DipoleCommand, RodDrive
from adcs._adcs import actuation_allocate as allocate

__all__ = ["DipoleCommand", "RodDrive", "allocate"]
