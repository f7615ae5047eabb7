"""Guidance (``adcs_core::guidance``): seed A's program trajectories and their torques.

* :class:`Quintic`: quintic quaternion program of seed A eqs. (7)–(8): ``Quintic.plan(...)`` (closed form from
  the boundary ``q, ω, ω̇``), ``evaluate(t_s)`` vectorised over times, ``to_absolute_time()`` (variant 1).
* :class:`InverseDynamics`: control torque of seed A eq. (9) ((A-d3)) along program points or a program,
  compensating a :class:`GgAeroModel` (gravity gradient (A-u2) + box aerodynamics (A-u3)) or nothing;
  :func:`orbit_rate_b` the orbital-frame rate in body axes.
* :class:`Replan`: duty-cycle re-planning (seed A eqs. (13)–(15), variants 1 and 2) with the terminal
  quaternion-feedback hold.
* :class:`FourierProgram`: Fourier torque programme of seed A eq. (18) with the energy of eq. (16).

Attitudes are ``q_ob`` (body → orbital, scalar first), rates relative to the orbital frame ``omega_rel_b``.

Sources: seed A is Barinova et al., *Features of dynamics and some problems of attitude control of
nanosatellites in low orbits*, Giroskopiya i Navigatsiya 31(3), 2023 (sections and equations as numbered in
the project's DIGEST).
"""

from adcs._adcs import FourierProgram, GgAeroModel, InverseDynamics, Quintic, Replan
from adcs._adcs import guidance_orbit_rate_b as orbit_rate_b

__all__ = ["FourierProgram", "GgAeroModel", "InverseDynamics", "Quintic", "Replan", "orbit_rate_b"]
