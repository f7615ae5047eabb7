"""Seed A's angles ψ (precession), α_n (spatial angle of attack), φ (proper rotation)
(``adcs_core::math::angles_seed_a``).

``to_quat(psi, alpha_n, phi)`` is ``q_ob = q_X(ψ) ⊗ q_Y(α_n) ⊗ q_X(φ)`` (body → trajectory frame), which
reproduces example (10a). ``from_quat(q_ob)`` returns ``(angles, singularity)``: ``angles[..., :]`` is
``(ψ, α_n, φ)`` and ``singularity`` a :class:`SeedASingularity` code.

Sources: seed A is Barinova et al., *Features of dynamics and some problems of attitude control of
nanosatellites in low orbits*, Giroskopiya i Navigatsiya 31(3), 2023 (sections and equations as numbered in
the project's DIGEST).
"""

from enum import IntEnum

from adcs._adcs import seed_a_b_matrix as b_matrix
from adcs._adcs import seed_a_from_quat as from_quat
from adcs._adcs import seed_a_to_quat as to_quat
from adcs._adcs import wrap_pi

__all__ = ["SeedASingularity", "b_matrix", "from_quat", "to_quat", "wrap_pi"]


class SeedASingularity(IntEnum):
    """Which degenerate case the inverse met (Rust ``SeedASingularity``)."""

    NONE = 0
    """Regular: all three angles determined."""
    ALPHA_ZERO = 1
    """α_n ≈ 0: only ψ + φ defined; φ set to 0."""
    ALPHA_PI = 2
    """α_n ≈ π: only ψ − φ defined; φ set to 0."""
