"""The seeds' analysis tools from Python (the Rust implementation is ``adcs_sim::analysis``; the GIL is
released while it computes).

* Seed B (DIGEST B.7): periodic solutions of the frozen-frame system (2') with the boundary conditions (11)
  by shooting, their monodromy matrix, multipliers and degree of stability ``sigma = -ln(rho)/T``, and
  families of them over the ascending-node longitude (``docs/seed-b-periodic.md``).
* Seed A (DIGEST A.5-A.6): relative equilibria, their stability, the aerodynamic / gravity-gradient
  dominance map (``docs/seed-a-analysis.md``).
* Seed A (DIGEST A.7-A.9): resonances, probabilistic design, attitude regime from a TLE history
  (``docs/seed-a-design.md``).
* Seed A (DIGEST A.12): energy-optimal Fourier programs (18) by differential evolution
  (``optimize_fourier``; ``docs/seed-a-fourier-optimal.md``).
* Seed A (DIGEST A.13): the on-board model identified from a simulator log (``identify``;
  ``docs/seed-a-identification.md``), written into a scenario's flight configuration
  (``update_flight_model``) and the Fourier program re-planned with it (``replan_fourier``).

Sources: seed A is Barinova et al., *Features of dynamics and some problems of attitude control of
nanosatellites in low orbits*, Giroskopiya i Navigatsiya 31(3), 2023; seed B is Ignatov &
Sazonov, *Stabilisation of the solar-orientation mode of an Earth satellite by an electromagnetic control
system*, KIAM Preprint 80, 2017 (sections and equations as numbered in the project's DIGEST).
"""

from __future__ import annotations

import importlib
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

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


def _flat(a: ArrayLike) -> List[float]:
    out: List[float] = np.asarray(a, dtype=np.float64).ravel().tolist()
    return out


def _vec3(a: ArrayLike) -> List[float]:
    return [float(x) for x in np.asarray(a, dtype=np.float64).reshape(3)]


def _frame(d: Dict[str, Any], as_frame: bool) -> Any:
    if not as_frame:
        return d
    pd: Any = importlib.import_module("pandas")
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
    f = _vec3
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
    g = _flat
    return _adcs.analysis_find_resonance_passages(
        g(t_s), g(alpha_rad), g(phi_rad), g(spin_rad_s), window_s, jump_ratio, lookback,
        amplitude_floor_rad,
    )


def _rates(rates: Sequence[Tuple[str, float]]) -> List[Tuple[str, float]]:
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
    f = _vec3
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
    f = _vec3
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
    pd: Any = importlib.import_module("pandas")
    scalars = {k: d.pop(k) for k in list(d) if np.ndim(d[k]) == 0}
    df = pd.DataFrame(d)
    df.attrs.update(scalars)
    return df
# --- Seed A: relative equilibria, their stability, aerodynamic/gravity dominance (DIGEST A.5-A.6) -------
# Rust: adcs_sim::analysis::{equilibria, equilibria_model, equilibria_stability, equilibria_solver,
# dominance} (docs/seed-a-analysis.md).

#: Seed A's example satellites (DIGEST A.6): homogeneous boxes, x the long axis.
SEED_A_SATELLITES: Dict[str, Dict[str, Any]] = {
    "3U": {"mass_kg": 3.0, "dims_m": (0.3, 0.1, 0.1)},
    "12U": {"mass_kg": 12.0, "dims_m": (0.3, 0.2, 0.2)},
}


def box_spacecraft(
    name_or_mass: Any = "3U",
    dims_m: Optional[Sequence[float]] = None,
    cp_offset_b_m: Sequence[float] = (-0.01, 0.0, 0.0),
    c0: float = 2.2,
    h_internal_b_nms: Optional[Sequence[float]] = None,
) -> Dict[str, Any]:
    """A homogeneous box spacecraft for :func:`equilibria`: ``"3U"``/``"12U"`` (DIGEST A.6) or a mass (kg)
    with ``dims_m`` (l_x, l_y, l_z in m, x the long axis). ``cp_offset_b_m``: centre of pressure relative
    to the centre of mass, body axes (m; x_d < 0 is behind the CoM, statically stable along the flow).
    ``h_internal_b_nms``: constant internal (gyrostat) momentum, body axes (N m s)."""
    if isinstance(name_or_mass, str):
        if name_or_mass not in SEED_A_SATELLITES:
            raise ValueError(f"unknown satellite {name_or_mass!r}; known: {sorted(SEED_A_SATELLITES)}")
        sat = SEED_A_SATELLITES[name_or_mass]
        mass, dims = float(sat["mass_kg"]), tuple(sat["dims_m"])
    else:
        if dims_m is None:
            raise ValueError("`dims_m` is required with a mass")
        mass, dims = float(name_or_mass), tuple(float(x) for x in dims_m)
    lx, ly, lz = dims
    inertia = np.array([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2]) * mass / 12.0
    return {
        "inertia_kgm2": inertia,
        "dims_m": np.array(dims, dtype=np.float64),
        "cp_offset_b_m": np.asarray(cp_offset_b_m, dtype=np.float64),
        "c0": float(c0),
        "h_internal_b_nms": None if h_internal_b_nms is None else np.asarray(h_internal_b_nms, dtype=np.float64),
        "mass_kg": mass,
    }


def equilibria(
    spacecraft: Dict[str, Any],
    altitude_m: float,
    density_kg_m3: Optional[float] = None,
    starts: int = 4096,
) -> Any:
    """Every relative equilibrium of ``spacecraft`` on a circular orbit at ``altitude_m`` under gravity
    gradient and box aerodynamics (plus its internal momentum), with its linear stability (DIGEST A.5).

    ``spacecraft``: a mapping with ``inertia_kgm2`` (3 principal moments or 3x3, kg m^2, body axes),
    ``dims_m`` (l_x, l_y, l_z, m), ``cp_offset_b_m`` (m), optional ``c0`` (default 2.2) and
    ``h_internal_b_nms``; :func:`box_spacecraft` makes one. ``density_kg_m3``: default US-1976 at the
    altitude. ``starts``: Newton starts on the rotation group.

    Returns a ``pandas.DataFrame`` (needs pandas), one row per equilibrium: seed A's angles ``psi_deg``,
    ``alpha_deg``, ``phi_deg`` (X-Y'-X'' of the body relative to the orbital frame X = velocity,
    Z = radial up), the quaternion ``q_w, q_x, q_y, q_z`` (body -> orbital), ``eigenvalues`` (6 complex,
    rad/s, of the 6x6 linearisation in (rotation, relative rate)), ``max_real_rad_s``, ``stability``
    (``"stable"``, ``"marginal"`` = all eigenvalues on the imaginary axis, ``"unstable"``), ``stable``
    (linearly stable: not unstable), ``isolated`` and ``residual_rel``. Attributes ``df.attrs`` carry
    ``w_orb_rad_s`` and ``density_kg_m3``.
    """
    pd: Any = importlib.import_module("pandas")  # optional dependency
    d = _adcs.analysis_equilibria(
        spacecraft["inertia_kgm2"],
        spacecraft["dims_m"],
        spacecraft["cp_offset_b_m"],
        float(altitude_m),
        density_kg_m3,
        float(spacecraft.get("c0", 2.2)),
        spacecraft.get("h_internal_b_nms"),
        int(starts),
    )
    q = np.asarray(d["q_ob_wxyz"])
    ev = np.asarray(d["eigenvalues_re"]) + 1j * np.asarray(d["eigenvalues_im"])
    stability = list(d["stability"])
    df = pd.DataFrame(
        {
            "psi_deg": d["psi_deg"],
            "alpha_deg": d["alpha_deg"],
            "phi_deg": d["phi_deg"],
            "q_w": q[:, 0],
            "q_x": q[:, 1],
            "q_y": q[:, 2],
            "q_z": q[:, 3],
            "eigenvalues": list(ev),
            "max_real_rad_s": ev.real.max(axis=1) if len(ev) else np.zeros(0),
            "stability": stability,
            "stable": [s != "unstable" for s in stability],
            "isolated": list(d["isolated"]),
            "residual_rel": d["residual_rel"],
        }
    )
    df.attrs["w_orb_rad_s"] = d["w_orb_rad_s"]
    df.attrs["density_kg_m3"] = d["density_kg_m3"]
    return df


def dominance_map(
    spacecraft: Any = "3U",
    altitudes_m: Optional[ArrayLike] = None,
    margins: Optional[ArrayLike] = None,
    atmosphere: str = "us1976",
    factor: float = 10.0,
    c0: float = 2.2,
) -> Dict[str, Any]:
    """Aerodynamic against gravity-gradient torque amplitude over altitude and relative static margin
    ``dx = |x_d| / l_x`` (seed A Fig. 2, DIGEST A.6; criterion in ``docs/seed-a-analysis.md``).

    ``spacecraft``: ``"3U"``, ``"12U"`` or a mapping with ``mass_kg`` and ``dims_m``. ``altitudes_m``
    (default 150-850 km), ``margins`` (default 0.001-0.5, log-spaced). ``atmosphere``: ``"us1976"``,
    ``"gost4401"`` (the US-1976 stand-in), ``"msis-low"``, ``"msis-mean"``, ``"msis-high"``. ``factor``:
    dominance factor f (> 1).

    Returns numpy arrays ``altitudes_m`` (n,), ``margins`` (m,), ``density_kg_m3`` (n,), ``ratio``
    (n, m) = M_a/M_g, ``region`` (n, m) in 1-4 (1 one-axis aerodynamic R >= f, 2 three-axis
    aerodynamic-gravitational 1 <= R < f, 3 gravitational R <= 1/f, 4 gravitational-aerodynamic),
    ``boundary_margins`` (n, 3): the margins where R = f, 1, 1/f; and ``factor``, ``inertia_kgm2``,
    ``area_moment_factor``.
    """
    sat = SEED_A_SATELLITES[spacecraft] if isinstance(spacecraft, str) else spacecraft
    h = np.linspace(150e3, 850e3, 141) if altitudes_m is None else np.asarray(altitudes_m, dtype=np.float64)
    m = np.geomspace(1e-3, 0.5, 120) if margins is None else np.asarray(margins, dtype=np.float64)
    d = _adcs.analysis_dominance_map(
        float(sat["mass_kg"]),
        sat["dims_m"],
        [float(x) for x in h.ravel()],
        [float(x) for x in m.ravel()],
        atmosphere,
        float(factor),
        float(c0),
    )
    d["region"] = np.asarray(d["region"]).astype(np.int64)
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
    polish_evaluations: int = 60000,
) -> Dict[str, Any]:
    """Seed A's energy-optimal Fourier programs (18) by differential evolution on the objective (17), over
    the ladder m = m_start, m_start + m_step, ... up to m_max until the relative energy change between
    successive solved rungs is below ``delta_e`` (DIGEST A.12; ``docs/seed-a-fourier-optimal.md``).

    The manoeuvre is seed A's 3U from (10a) to (10b) (orbit frame -> body, 119.2 deg) in ``duration_s``
    (t_k, s) with ``|M_j| <= max_torque_nm`` (N m, per body axis), integrated with step ``dt_s`` (s) through
    the flight Fourier evaluator. A rung is solved when Phi(t_k) <= ``phi_tol_deg`` and
    ``|omega_rel(t_k)| <= omega_tol_deg_s`` (deg/s). The DE is seeded (rung m uses ``seed + m``): the
    result does not depend on ``parallel``. After the DE each rung is refined by a bounded Nelder-Mead
    polish of at most ``polish_evaluations`` objective evaluations (0 skips it; deterministic).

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
        "polish_evaluations": polish_evaluations,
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
        int(polish_evaluations),
    )


def identify(
    mcap_path: Union[str, "os.PathLike[str]"],
    scenario: Any,
    observables: str = "magnetometer",
    t_max_s: Optional[float] = None,
    de_window_s: Optional[float] = None,
    seed: Optional[int] = None,
) -> Dict[str, Any]:
    """Seed A's on-board model ``b = [W, U, P, K]`` and the static margin (DIGEST A.13, eq. (19))
    identified from the simulator log at ``mcap_path`` (Rust ``adcs_sim::analysis::identification``;
    ``docs/seed-a-identification.md``): a differential-evolution start on the first ``de_window_s``
    (s, default 300) then Levenberg-Marquardt over doubling arcs, with the covariance ``s^2 (J^T J)^-1``.

    ``scenario`` is the scenario that wrote the log (a shipped name, a path, TOML text or a mapping, as for
    :func:`adcs.simulate`): its design geometry, drag coefficient, ``J_x`` and sensor noise set up the
    fit, and its truth scores it. ``observables``: ``"magnetometer"``, ``"gyro"`` or ``"both"``;
    ``t_max_s`` (s from the first sample) fits only the samples up to it; ``seed`` seeds the DE.

    Returns a dict: ``table`` (a pandas DataFrame, one row per parameter of ``b``: ``name``,
    ``estimate``, ``sigma`` (1-sigma), ``truth``, ``error`` = estimate - truth; units in the names:
    rad/s (W, body axes at t0), rad (U: psi, alpha_n, phi at t0), dimensionless (P = J_y/J_x, J_z/J_x),
    m/kg (K = c0 S_x r_d / J_x, body axes)), the numpy arrays ``estimate``, ``sigma``, ``truth`` (11,)
    and ``covariance`` (11, 11), ``group_errors`` (4,: relative errors of W, U, P, K), the static margin
    ``static_margin_m`` with ``static_margin_sigma_m``, ``static_margin_truth_m`` and
    ``static_margin_error`` (relative), ``rms_weighted_residual`` (about 1 when the model fits to the
    sensor noise), ``samples``, ``arc_s``, ``de_evaluations``, ``lm_iterations``, ``wall_s``.
    Raises ``adcs.InputError`` for a missing or unreadable log, a missing channel, a scenario that is not a
    box satellite, or an argument out of range (the message names it)."""
    from adcs import sim as _sim  # the scenario-kind rules of adcs.simulate

    if observables not in ("magnetometer", "gyro", "both"):
        raise _adcs.InputError(
            f'`observables` must be "magnetometer", "gyro" or "both", not {observables!r}'
        )
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
        raise _adcs.InputError(f"`seed` must be an integer >= 0, not {seed!r}")
    kind, text = _sim._kind(scenario)
    d: Dict[str, Any] = _adcs.analysis_identify(
        os.fspath(mcap_path),
        kind,
        text,
        observables,
        None if t_max_s is None else float(t_max_s),
        None if de_window_s is None else float(de_window_s),
        None if seed is None else int(seed),
    )
    pd: Any = importlib.import_module("pandas")
    d["table"] = pd.DataFrame(
        {
            "name": list(d["names"]),
            "estimate": d["estimate"],
            "sigma": d["sigma"],
            "truth": d["truth"],
            "error": d["estimate"] - d["truth"],
        }
    )
    return d


def _scenario_dict(scenario: Any) -> Dict[str, Any]:
    """A shipped scenario's name or a scenario mapping as a new nested dict."""
    import copy
    from collections.abc import Mapping

    from adcs import sim as _sim

    if isinstance(scenario, Mapping):
        return copy.deepcopy(dict(scenario))
    if isinstance(scenario, str) and scenario.strip() in _sim.scenario_names():
        return _sim.scenario(scenario.strip())
    raise _adcs.InputError(
        "`scenario` must be a shipped scenario's name or a scenario dict (e.g. adcs.scenario(name)), "
        f"not {type(scenario).__name__}"
    )


def update_flight_model(scenario: Any, identification: Any) -> Dict[str, Any]:
    """The scenario with its flight configuration's on-board model replaced by an identified one (Rust
    ``adcs_sim::analysis::flight_model``, DIGEST A.13): the identified ``b`` (``identification``: the
    dict of :func:`identify` or its ``estimate`` array, 11 values) gives the inertia
    ``J = J_x (1, P1, P2)`` (kg m^2, principal body axes; ``J_x`` stays the scenario's design value, the
    attitude motion does not observe the scale) into ``spacecraft.inertia_kgm2``, and the centre of
    pressure ``r_d = K J_x / (c0 S_x)`` (m, body axes) into ``fsw.model_cop_offset_b_m``; the truth stays:
    the old inertia moves to ``spacecraft.truth_inertia_kgm2`` when that is not set, and
    ``fsw.spin_axis`` moves to a major axis of the new inertia when it is not one any more. ``scenario``: a shipped scenario's name or a scenario
    dict (a box satellite). Returns a new scenario dict (for
    :func:`adcs.simulate` or :func:`replan_fourier`). Raises ``adcs.InputError`` for an estimate of the
    wrong length, non-finite, or with non-positive inertia ratios."""
    from adcs import sim as _sim

    est = identification["estimate"] if isinstance(identification, dict) else identification
    est = np.asarray(est, dtype=float).reshape(-1)
    out = _scenario_dict(scenario)
    kind, text = _sim._kind(scenario)
    changes: Dict[str, Any] = _adcs.analysis_flight_model(kind, text, [float(v) for v in est])
    for table, keys in changes.items():
        out.setdefault(table, {}).update(keys)
    return out


def replan_fourier(scenario: Any, max_iterations: int = 12) -> Dict[str, Any]:
    """The scenario's Fourier program (``fsw.fourier_coefficients_nm``, seed A eq. (18)) re-planned for its
    on-board model (Rust ``adcs_sim::analysis::flight_model::replan_fourier``): Newton iterations on the
    terminal attitude, rate and torque at ``t_k`` = ``fsw.manoeuvre_s``, each the minimum-norm change of
    the coefficients, at most ``max_iterations`` (1..100). ``scenario``: a shipped scenario's name or a
    scenario dict with ``fsw.program = "fourier"``. Returns a dict: ``scenario`` (a new scenario
    dict with the re-planned coefficients), ``coefficients_nm`` (numpy, N m, ``[a0, A1, B1, ...]`` as x y z
    triples), and the program's evaluation in the on-board model: ``phi_deg`` (Phi at t_k, deg),
    ``omega_end_deg_s`` (deg/s relative to the trajectory frame), ``energy_nms`` (eq. (16), N m s),
    ``peak_torque_nm``, ``cost`` (eq. (17)). Raises ``adcs.InputError`` for a scenario without a Fourier
    program or an argument out of range."""
    from adcs import sim as _sim

    if isinstance(max_iterations, bool) or not isinstance(max_iterations, (int, np.integer)):
        raise _adcs.InputError(f"`max_iterations` must be an integer in 1..100, not {max_iterations!r}")
    out = _scenario_dict(scenario)
    kind, text = _sim._kind(scenario)
    d: Dict[str, Any] = _adcs.analysis_replan_fourier(kind, text, int(max_iterations))
    out.setdefault("fsw", {})["fourier_coefficients_nm"] = [float(v) for v in d["coefficients_nm"]]
    d["scenario"] = out
    return d
