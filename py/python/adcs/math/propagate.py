"""Propagation (``adcs_core::math::propagate``): exponential map and fixed-step attitude propagation.

The Rust ``propagate`` updates a quaternion in place and returns ``false`` on non-finite input; here it
returns the new quaternion and raises :class:`adcs.InputError` instead. :func:`integrate` runs a whole
rate history in one call. :class:`AttitudePropagator` propagates sample by sample (also as
``adcs.AttitudePropagator``).
"""

from adcs._adcs import AttitudePropagator
from adcs._adcs import propagate_exp_rotation as exp_rotation
from adcs._adcs import propagate_integrate as integrate
from adcs._adcs import propagate_propagate as propagate
from adcs._adcs import propagate_propagate_rotating_frame as propagate_rotating_frame

__all__ = ["AttitudePropagator", "exp_rotation", "integrate", "propagate", "propagate_rotating_frame"]
