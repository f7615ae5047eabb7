"""Seed B's analysis method (DIGEST B.7) from Python: periodic solutions of the frozen-frame system (2')
with the boundary conditions (11) by shooting, their monodromy matrix, multipliers and degree of stability
``sigma = -ln(rho)/T``, and families of them over the ascending-node longitude.

The Rust implementation is ``adcs_sim::analysis`` (see ``docs/seed-b-periodic.md``); the GIL is released
while it shoots.
"""

from __future__ import annotations

import importlib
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
