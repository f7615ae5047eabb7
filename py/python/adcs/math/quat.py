"""Quaternions (``adcs_core::math::quat``): Hamilton product, scalar first ``(w, x, y, z)``.

``q_ab`` maps b-components to a: ``v_a = q_ab ⊗ v_b ⊗ q_ab*``. Attitudes are ``q_ib`` (body → inertial).
Inputs are normalized (like the Rust ``from_wxyz``); a zero-norm or non-finite quaternion raises
:class:`adcs.InputError`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from adcs._adcs import quat_angle as angle
from adcs._adcs import quat_conjugate as conjugate
from adcs._adcs import quat_elementary_x as elementary_x
from adcs._adcs import quat_elementary_y as elementary_y
from adcs._adcs import quat_elementary_z as elementary_z
from adcs._adcs import quat_error_quat as error_quat
from adcs._adcs import quat_from_wxyz as from_wxyz
from adcs._adcs import quat_is_valid as is_valid
from adcs._adcs import quat_multiply as multiply
from adcs._adcs import quat_phi as phi
from adcs._adcs import quat_phi_from_dcm as phi_from_dcm
from adcs._adcs import quat_qdot as qdot
from adcs._adcs import quat_rate_from_qdot as rate_from_qdot
from adcs._adcs import quat_rotate as rotate
from adcs._adcs import quat_shortest as shortest

__all__ = [
    "angle",
    "conjugate",
    "elementary_x",
    "elementary_y",
    "elementary_z",
    "error_quat",
    "from_wxyz",
    "from_xyzw",
    "identity",
    "is_valid",
    "multiply",
    "phi",
    "phi_from_dcm",
    "qdot",
    "rate_from_qdot",
    "rotate",
    "shortest",
    "to_xyzw",
]


def identity(n: int | None = None) -> NDArray[np.float64]:
    """The identity ``(1, 0, 0, 0)``, or ``n`` of them as ``(n, 4)``."""
    q = np.array([1.0, 0.0, 0.0, 0.0])
    return q if n is None else np.tile(q, (n, 1))


def from_xyzw(q_xyzw: ArrayLike) -> NDArray[np.float64]:
    """Scalar-last ``(x, y, z, w)`` (scipy's ``Rotation.as_quat()``) to normalized scalar-first."""
    q = np.asarray(q_xyzw, dtype=np.float64)
    return from_wxyz(np.roll(q, 1, axis=-1))


def to_xyzw(q: ArrayLike) -> NDArray[np.float64]:
    """Scalar-first to scalar-last ``(x, y, z, w)`` (scipy's ``Rotation.from_quat``), normalized."""
    return np.roll(from_wxyz(q), -1, axis=-1)
