"""Actuator allocation (``adcs_core::actuation``): dipole allocation of seed B eqs. (5)–(7)."""

from adcs._adcs import DipoleCommand
from adcs._adcs import actuation_allocate as allocate

__all__ = ["DipoleCommand", "allocate"]
