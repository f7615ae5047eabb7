"""Seed B's analysis method (DIGEST B.7) from Python: periodic solutions of the frozen-frame system (2')
with the boundary conditions (11) by shooting, their monodromy matrix, multipliers and degree of stability
``sigma = -ln(rho)/T``, and families of them over the ascending-node longitude.

The Rust implementation is ``adcs_sim::analysis`` (see ``docs/seed-b-periodic.md``); the GIL is released
while it shoots.

Also seed A's energy-optimal Fourier programs (18) by differential evolution (DIGEST A.12,
``optimize_fourier``; ``docs/seed-a-fourier-optimal.md``).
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


def optimize_fourier(
    duration_s: float = 300.0,
    max_torque_nm: float = 1e-5,
    dt_s: float = 0.5,
    m_start: int = 2,
    m_step: int = 2,
    m_max: int = 8,
    delta_e: float = 0.03,
    phi_tol_deg: float = 1.0,
    omega_tol_deg_s: float = 0.01,
    width_factor: float = 1.5,
    generations: int = 400,
    population_per_dim: int = 3,
    population_min: int = 40,
    seed: int = 14,
    parallel: bool = True,
) -> Dict[str, Any]:
    """Seed A's energy-optimal Fourier programs (18) by differential evolution on the objective (17), over
    the ladder m = m_start, m_start + m_step, ... up to m_max until the relative energy change between
    successive solved rungs is below ``delta_e`` (DIGEST A.12; ``docs/seed-a-fourier-optimal.md``).

    The manoeuvre is seed A's 3U from (10a) to (10b) (orbit frame -> body, 119.2 deg) in ``duration_s``
    (t_k, s) with ``|M_j| <= max_torque_nm`` (N m, per body axis), integrated with step ``dt_s`` (s) through
    the flight Fourier evaluator. A rung is solved when Phi(t_k) <= ``phi_tol_deg`` and
    ``|omega_rel(t_k)| <= omega_tol_deg_s`` (deg/s). The DE is seeded (rung m uses ``seed + m``): the
    result does not depend on ``parallel``.

    Returns a dict. Per rung (numpy arrays of length n_rungs): ``rung_m``, ``rung_solved`` (bool),
    ``rung_energy_nms`` (energy (16), N m s), ``rung_phi_deg``, ``rung_omega_end_deg_s``,
    ``rung_peak_torque_nm``, ``rung_cost`` (17), ``rung_relative_energy_change`` (NaN for the first solved
    rung and unsolved ones), ``rung_evaluations``, ``rung_x`` (list of coefficient vectors
    ``[a0, A1, B1, ...]``, N m, length 3(1 + 2m)). The accepted program (the delta_E rule met, else the last
    solved rung, else the last rung): ``m``, ``solved``, ``x``, ``a0_b_nm`` (3,), ``amplitude_b_nm`` (m, 3),
    ``phase_b_rad`` (m, 3) in the form of (18), ``energy_nms``, ``phi_deg``, ``omega_end_deg_s``; and
    ``accepted`` (rung index or None), ``converged`` (bool), ``reference_energy_nms`` (the quintic
    program's energy (16), N m s). Raises ``adcs.InputError`` naming the argument and its range.
    """
    ints = {
        "m_start": m_start,
        "m_step": m_step,
        "m_max": m_max,
        "generations": generations,
        "population_per_dim": population_per_dim,
        "population_min": population_min,
        "seed": seed,
    }
    for name, v in ints.items():
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
            raise _adcs.InputError(f"`{name}` must be an integer >= 0, not {v!r}")
    return _adcs.analysis_optimize_fourier(
        float(duration_s),
        float(max_torque_nm),
        float(dt_s),
        int(m_start),
        int(m_step),
        int(m_max),
        float(delta_e),
        float(phi_tol_deg),
        float(omega_tol_deg_s),
        float(width_factor),
        int(generations),
        int(population_per_dim),
        int(population_min),
        int(seed),
        bool(parallel),
    )
