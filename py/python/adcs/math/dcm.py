"""Direction-cosine matrices (``adcs_core::math::dcm``).

``from_quat(q_ab)`` is seed B's ``b`` (B-u2), body → reference: ``v_a = b @ v_b``; ``seed_a_b(q_ob)`` is
seed A's ``b = Rᵀ`` (trajectory → body); ``to_quat(m)`` is Shepperd's method with ``w ≥ 0``. Matrices are
numpy row-major ``(..., 3, 3)``.

Sources: seed A is Barinova et al., *Features of dynamics and some problems of attitude control of
nanosatellites in low orbits*, Giroskopiya i Navigatsiya 31(3), 2023; seed B is Ignatov & Sazonov,
*Stabilisation of the solar-orientation mode of an Earth satellite by an electromagnetic control system*,
KIAM Preprint 80, 2017 (sections and equations as numbered in the project's DIGEST).
"""

from adcs._adcs import dcm_from_quat as from_quat
from adcs._adcs import dcm_seed_a_b as seed_a_b
from adcs._adcs import dcm_to_quat as to_quat

__all__ = ["from_quat", "seed_a_b", "to_quat"]
