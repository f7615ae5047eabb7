"""Actuator allocation (``adcs_core::actuation``).

* :func:`allocate`: dipole allocation of seed B eqs. (5)–(7).
* :class:`RodDrive`: dipole → per-rod current and PWM duty (linear rod model, failed-rod mask), vectorised.
* :class:`RodMonitor`: rod health from the sensed coil currents against the drive (latched verdicts).

Sources: seed B is Ignatov & Sazonov, *Stabilisation of the solar-orientation mode of an Earth satellite by
an electromagnetic control system*, KIAM Preprint 80, 2017 (sections and equations as numbered in the
project's DIGEST).
"""

from adcs._adcs import DipoleCommand, RodDrive, RodMonitor
from adcs._adcs import actuation_allocate as allocate

__all__ = ["DipoleCommand", "RodDrive", "RodMonitor", "allocate"]
