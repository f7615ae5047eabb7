"""Seed B's analysis method (DIGEST B.7) from Python: periodic solutions of the frozen-frame system (2')
with the boundary conditions (11) by shooting, their monodromy matrix, multipliers and degree of stability
``sigma = -ln(rho)/T``, and families of them over the ascending-node longitude.

The Rust implementation is ``adcs_sim::analysis`` (see ``docs/seed-b-periodic.md``); the GIL is released
while it shoots.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Optional, Sequence, Tuple, Union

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


# --- Seed A design: resonances (A.8), probabilistic design (A.7), TLE-history regime (A.9) -----------------
# Rust: adcs_sim::analysis::{resonance, resonance_detect, probabilistic, tle_history}
# (py/src/analysis_seed_a_design.rs); docs/seed-a-design.md.

#: ``m_nk = 4/(3 pi) + 24/pi^2`` of (A-u10).
M_NK: float = 4.0 / (3.0 * np.pi) + 24.0 / np.pi**2


def _frame(d: Dict[str, Any], as_frame: bool) -> Any:
    if not as_frame:
        return d
    import pandas as pd

    return pd.DataFrame(d)


def critical_spin(
    k_res: float,
    precession: str,
    jx_kgm2: float,
    jn_kgm2: float,
    s_x_m2: float,
    dx_m: float,
    altitude_m: Optional[float] = None,
    q_pa: Optional[float] = None,
    c0: float = 2.2,
    m_nk: float = M_NK,
) -> Optional[float]:
    """Critical longitudinal spin (A-u10) in rad/s, or ``None`` where the radicand is negative (or d <= 0).

    ``precession``: ``"direct"`` (d = 2k+1) or ``"reverse"`` (d = 2k-1); ``jx_kgm2``, ``jn_kgm2``: the
    longitudinal and mean transverse moments of inertia; ``s_x_m2`` the smallest face; ``dx_m`` > 0 the
    centre of pressure behind the centre of mass; the dynamic pressure from ``altitude_m`` (US-1976,
    circular speed) or ``q_pa`` (Pa), exactly one of them. ``m_nk = 1`` gives the small-angle stiffness.
    """
    return _adcs.analysis_critical_spin(
        k_res, precession, jx_kgm2, jn_kgm2, s_x_m2, dx_m, altitude_m, q_pa, c0, m_nk
    )


def resonance_relations(
    asymmetries: Sequence[str], sat_class: str = "square", as_frame: bool = False
) -> Any:
    """Table 5 relations ``lambda = k_res * omega_tilde`` active for the given asymmetries
    (``"shape"``, ``"jxy"``, ``"jxz"``, ``"jyz"``, ``"delta_i"``, ``"yd"``, ``"zd"``) and class
    (``"square"``: 1U-3U, 12U; ``"three_different"``: 6U). One row per relation, direct ones first
    (+-k as two): ``k_res`` (numpy), ``precession`` and ``causes`` (comma-separated) as lists; a pandas
    DataFrame with ``as_frame=True``.
    """
    d = _adcs.analysis_resonance_relations(list(asymmetries), sat_class)
    return _frame(d, as_frame)


def spin_decay_run(
    inertia_kgm2: ArrayLike,
    edges_m: ArrayLike,
    cp_offset_b_m: ArrayLike,
    density_kg_m3: float,
    altitude_m: float,
    spin0_rad_s: float,
    spin_decay_s: float,
    duration_s: float,
    alpha0_rad: float = 0.0,
    dt_s: float = 1.0,
    sample_s: float = 2.0,
    c0: float = 2.2,
) -> Dict[str, NDArray[np.float64]]:
    """A passive run (box aerodynamics at constant density, gravity gradient, circular orbit) whose body-x
    spin decays as ``exp(-t / spin_decay_s)``. Returns ``t_s``, ``alpha_rad`` (angle of attack),
    ``phi_rad`` (proper rotation), ``spin_rad_s`` (body x rate)."""
    f = lambda a: [float(x) for x in np.asarray(a, dtype=np.float64).reshape(3)]  # noqa: E731
    return _adcs.analysis_spin_decay_run(
        f(inertia_kgm2), f(edges_m), f(cp_offset_b_m), density_kg_m3, altitude_m, spin0_rad_s,
        spin_decay_s, duration_s, alpha0_rad, dt_s, sample_s, c0,
    )


def find_resonance_passages(
    t_s: ArrayLike,
    alpha_rad: ArrayLike,
    phi_rad: ArrayLike,
    spin_rad_s: ArrayLike,
    window_s: float,
    jump_ratio: float = 2.0,
    lookback: int = 3,
    amplitude_floor_rad: float = float(np.radians(0.1)),
) -> Dict[str, NDArray[np.float64]]:
    """Resonance passages of a sampled motion: per window (``window_*``: centre time, largest angle of
    attack ``amplitude_rad``, half peak-to-peak ``swing_rad``, ``omega_tilde_rad_s``, ``lambda_rad_s``,
    ``spin_rad_s``) and per passage (``passage_*``: time, spin, ``lambda_over_omega``, amplitude before and
    after, ``nearest_k_res`` of Table 5)."""
    g = lambda a: np.asarray(a, dtype=np.float64).ravel().tolist()  # noqa: E731
    return _adcs.analysis_find_resonance_passages(
        g(t_s), g(alpha_rad), g(phi_rad), g(spin_rad_s), window_s, jump_ratio, lookback,
        amplitude_floor_rad,
    )


def _rates(rates: Sequence[Tuple[str, float]]) -> list:
    return [(str(k), float(v)) for k, v in rates]


def deviation_distribution(
    stabilisation: str,
    inertia_kgm2: ArrayLike,
    edges_m: ArrayLike,
    cp_offset_b_m: ArrayLike,
    density_kg_m3: float,
    altitude_m: float,
    rates: Sequence[Tuple[str, float]],
    window_s: float,
    dt_s: float = 0.5,
    runs: int = 400,
    seed: int = 1,
    x_rad: Optional[ArrayLike] = None,
    confidence: float = 0.95,
    c0: float = 2.2,
) -> Dict[str, NDArray[np.float64]]:
    """Monte Carlo distribution of the maximum deviation (rad) of body x from the flow
    (``"aerodynamic"``) or the local vertical (``"gravitational"``) over ``window_s`` after release on that
    direction. ``rates``: three ``(kind, value)`` for body x, y, z relative to the orbital frame, kind
    ``"zero"``, ``"uniform"`` (half-width, rad/s) or ``"rayleigh"`` (scale, rad/s; random sign). Parallel,
    reproducible per ``seed``. Returns ``samples_rad`` (run order) and at ``x_rad`` (default 50 points up to
    the largest sample) the empirical ``ecdf`` with its DKW band ``lower``/``upper`` at ``confidence``."""
    f = lambda a: [float(x) for x in np.asarray(a, dtype=np.float64).reshape(3)]  # noqa: E731
    args = (stabilisation, f(inertia_kgm2), f(edges_m), f(cp_offset_b_m), density_kg_m3, altitude_m,
            _rates(rates), window_s, dt_s, runs, seed)
    x = [] if x_rad is None else np.asarray(x_rad, dtype=np.float64).ravel().tolist()
    return _adcs.analysis_deviation_distribution(*args, x, confidence, c0)


def required_margin(
    stabilisation: str,
    inertia_kgm2: ArrayLike,
    edges_m: ArrayLike,
    cp_offset_b_m: ArrayLike,
    density_kg_m3: float,
    altitude_m: float,
    rates: Sequence[Tuple[str, float]],
    window_s: float,
    values: ArrayLike,
    probability: float,
    admissible_rad: float,
    parameter: str = "static_margin",
    levels: Sequence[float] = (0.5, 0.9, 0.99),
    dt_s: float = 0.5,
    runs: int = 200,
    seed: int = 1,
    c0: float = 2.2,
) -> Dict[str, Any]:
    """The inverse use: the smallest design value (``parameter="static_margin"``, m, centre of pressure
    behind the centre of mass; or ``"inertia_ratio"``, J_y/J_x = J_z/J_x) on the increasing grid
    ``values`` at which the deviation stays within ``admissible_rad`` with ``probability`` (interpolated;
    ``None`` if no grid value reaches it). Also the nomogram: ``probability`` per value and, for each of
    ``levels``, the deviation quantile curve ``curves_rad`` (levels x values)."""
    f = lambda a: [float(x) for x in np.asarray(a, dtype=np.float64).reshape(3)]  # noqa: E731
    d = _adcs.analysis_required_margin(
        stabilisation, f(inertia_kgm2), f(edges_m), f(cp_offset_b_m), density_kg_m3, altitude_m,
        _rates(rates), window_s, dt_s, runs, seed, parameter,
        np.asarray(values, dtype=np.float64).ravel().tolist(), probability, admissible_rad,
        [float(x) for x in levels], c0,
    )
    d["curves_rad"] = np.asarray(d["curves_rad"], dtype=np.float64)
    return d


def ballistic_history(
    tle_path_or_lines: Union[str, "os.PathLike[str]", Sequence[str]],
    mass_kg: float,
    edges_m: ArrayLike,
    c_d: float = 2.2,
    min_interval_s: float = 43200.0,
    points_per_rev: int = 72,
    atmosphere: str = "us1976",
    as_frame: bool = False,
) -> Any:
    """Ballistic-coefficient history (kg/m^2) from a TLE history: a two- or three-line file path, its text,
    or a sequence of lines. One row per interval (consecutive sets at least ``min_interval_s`` apart):
    ``t_start_s``/``t_end_s`` (from the first epoch), ``jd_utc_start``, ``mean_altitude_m``,
    ``delta_a_m``, ``ballistic_kg_m2`` (energy method against ``atmosphere``), ``ballistic_bstar_kg_m2``
    (from B*), ``regime`` (``"stabilised"``/``"tumbling"`` for the box ``edges_m``, ``mass_kg``, ``c_d``).
    With ``as_frame=False`` a dict (plus scalars ``max_min_ratio`` and the box's stabilised, tumbling and
    broadside coefficients); with ``as_frame=True`` a DataFrame of the rows with those scalars in
    ``.attrs``. Malformed lines raise ``adcs.InputError`` naming the line."""
    if isinstance(tle_path_or_lines, (list, tuple)):
        text = "\n".join(tle_path_or_lines)
    elif isinstance(tle_path_or_lines, os.PathLike) or (
        isinstance(tle_path_or_lines, str) and "\n" not in tle_path_or_lines
    ):
        with open(tle_path_or_lines, encoding="ascii", errors="replace") as fh:
            text = fh.read()
    else:
        text = str(tle_path_or_lines)
    edges = [float(x) for x in np.asarray(edges_m, dtype=np.float64).reshape(3)]
    d = _adcs.analysis_ballistic_history(
        text, mass_kg, edges, c_d, min_interval_s, points_per_rev, atmosphere
    )
    if not as_frame:
        return d
    import pandas as pd

    scalars = {k: d.pop(k) for k in list(d) if np.ndim(d[k]) == 0}
    df = pd.DataFrame(d)
    df.attrs.update(scalars)
    return df
