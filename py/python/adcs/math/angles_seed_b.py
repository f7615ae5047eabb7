"""Seed B's angles γ (roll), δ (in-plane), β (out-of-plane) of the body relative to the quasi-inertial
frame CZ (``adcs_core::math::angles_seed_b``).

``to_quat(gamma, delta, beta)`` is ``q_zb = q_Y(δ + π/2) ⊗ q_Z(β) ⊗ q_X(γ)`` (body → CZ, (B-u3));
``from_quat(q_zb)`` returns ``(angles, singular)`` with ``angles[..., :] = (γ, δ, β)`` and ``singular``
true at β = ±π/2 (γ set to 0); ``a_matrix`` is (B-u3) in closed form.

Sources: seed B is Ignatov & Sazonov, *Stabilisation of the solar-orientation mode of an Earth satellite by
an electromagnetic control system*, KIAM Preprint 80, 2017 (sections and equations as numbered in the
project's DIGEST).
"""

from adcs._adcs import seed_b_a_matrix as a_matrix
from adcs._adcs import seed_b_from_quat as from_quat
from adcs._adcs import seed_b_to_quat as to_quat

__all__ = ["a_matrix", "from_quat", "to_quat"]
