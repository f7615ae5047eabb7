"""``adcs.math``: the attitude math of ``adcs_core::math``, one submodule per Rust module.

* :mod:`adcs.math.quat`: quaternions (Hamilton, scalar first), error quaternion, angle, Φ (seed A eq. (12)).
* :mod:`adcs.math.propagate`: exponential map and fixed-step propagation.
* :mod:`adcs.math.dcm`: direction-cosine matrices (seed B (B-u2), seed A's ``b``) and Shepperd's inverse.
* :mod:`adcs.math.angles_seed_a`: ψ, α_n, φ (seed A, reproducing example (10a)).
* :mod:`adcs.math.angles_seed_b`: γ, δ, β (seed B (B-u3)).
* :mod:`adcs.math.vector`: saturation.

Every function accepts array-likes, broadcasts over leading axes (a quaternion is ``(..., 4)``, a vector
``(..., 3)``, a matrix ``(..., 3, 3)``), uses SI units and radians, and raises :class:`adcs.InputError`
(a ``ValueError``) for a wrong shape, NaN/Inf, or a quaternion of zero norm.

Sources: seed A is Barinova et al., *Features of dynamics and some problems of attitude control of
nanosatellites in low orbits*, Giroskopiya i Navigatsiya 31(3), 2023; seed B is Ignatov & Sazonov,
*Stabilisation of the solar-orientation mode of an Earth satellite by an electromagnetic control system*,
KIAM Preprint 80, 2017 (sections and equations as numbered in the project's DIGEST).
"""

from adcs.math import angles_seed_a, angles_seed_b, dcm, propagate, quat, vector

__all__ = ["angles_seed_a", "angles_seed_b", "dcm", "propagate", "quat", "vector"]
