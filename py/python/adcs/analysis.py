"""Seed B's analysis method (DIGEST B.7) from Python: periodic solutions of the frozen-frame system (2')
with the boundary conditions (11) by shooting, their monodromy matrix, multipliers and degree of stability
``sigma = -ln(rho)/T``, and families of them over the ascending-node longitude.

The Rust implementation is ``adcs_sim::analysis`` (see ``docs/seed-b-periodic.md``); the GIL is released
while it shoots.

Sources: seed B is Ignatov & Sazonov, *Stabilisation of the solar-orientation mode of an Earth satellite by
an electromagnetic control system*, KIAM Preprint 80, 2017 (sections and equations as numbered in the
project's DIGEST).
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from adcs import _adcs

#: 05.05.2013 10:13:07 Moscow decree time (UTC+3), seed B's epoch (DIGEST B.3).
SEED_B_EPOCH_UTC: Tuple[int, int, int, int, int, float] = (2013, 5, 5, 7, 13, 7.0)
#: 25.06.2013 02:48:30 Moscow decree time, where psi is minimal (DIGEST B.7).
SEED_B_PSI_MIN_EPOCH_UTC: Tuple[int, int, int, int, int, float] = (2013, 6, 24, 23, 48, 30.0)


def _multipliers(d: Dict[str, Any]) -> "NDArray[np.complex128]":
    re = np.asarray(d.pop("multipliers_re"), dtype=np.float64)
    im = np.asarray(d.pop("multipliers_im"), dtype=np.float64)
    out: NDArray[np.complex128] = re + 1j * im
    return out


def periodic_orbit(
    law: str = "seed_b_10",
    epoch_utc: Tuple[int, int, int, int, int, float] = SEED_B_EPOCH_UTC,
    r_i_m: Optional[ArrayLike] = None,
    v_i_m_s: Optional[ArrayLike] = None,
    q_guess_wxyz: Optional[Sequence[float]] = None,
    omega_guess_b: Optional[ArrayLike] = None,
    xi_per_s: float = 1e-3,
    node_longitude_deg: Optional[float] = None,
) -> Dict[str, Any]:
    """The periodic solution of (2') frozen at ``epoch_utc`` with law ``"seed_b_9"`` or ``"seed_b_10"``.

    ``r_i_m``/``v_i_m_s``: GCRF state at the ascending node (default: seed B's orbit at that epoch).
    ``q_guess_wxyz``/``omega_guess_b``: the starting guess (default: Ox2 along the Sun, Ox1 in the orbit
    plane, zero rates). ``node_longitude_deg``: turn the frozen Greenwich frame so that the node has this
    longitude.

    Returns a dict with ``q0_gb_wxyz`` (body -> frozen Greenwich), ``omega0_b`` (rad/s), ``period_s``,
    ``monodromy`` (6x6 in (theta, d omega)), ``multipliers`` (complex, by decreasing modulus), ``rho``,
    ``sigma_per_s``, ``iterations``, ``psi_deg``, ``node_longitude_deg``. Raises ``adcs.InputError`` for bad
    input and ``adcs.SimulationError`` when the shooting does not converge.
    """
    d = _adcs.analysis_periodic_orbit(
        law, epoch_utc, r_i_m, v_i_m_s, q_guess_wxyz, omega_guess_b, xi_per_s, node_longitude_deg
    )
    d["multipliers"] = _multipliers(d)
    return d


def families(
    law: str = "seed_b_10",
    epoch_utc: Tuple[int, int, int, int, int, float] = SEED_B_EPOCH_UTC,
    longitudes_deg: Optional[Sequence[float]] = None,
    xi_per_s: float = 1e-3,
) -> Dict[str, Any]:
    """The family over the node longitude (default 0, 10, ..., 350 deg), continued from one longitude to
    the next from seed B's starting attitude (DIGEST B.7, Figs. 13-16).

    Returns numpy arrays: ``node_longitude_deg`` (n,), ``gamma_delta_beta_deg`` (n, 3), ``omega_deg_s``
    (n, 3), ``rho`` (n,), ``sigma_per_s`` (n,), ``converged`` (n,) bool, ``multipliers`` (n, 6) complex
    (NaN where the shooting failed).
    """
    lons = list(np.arange(0.0, 360.0, 10.0)) if longitudes_deg is None else [float(x) for x in longitudes_deg]
    d = _adcs.analysis_families(law, epoch_utc, lons, xi_per_s)
    d["multipliers"] = _multipliers(d)
    return d
