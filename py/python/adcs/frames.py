"""Reference frames, vectorised over leading axes: geodetic ↔ ECEF (WGS-84), inertial ↔ ECEF at an epoch,
LVLH, NED, seed B's ``CZ`` frame. The simulator's own conventions (``adcs_sim::frames``):

* inertial ``_i`` is the GCRF, taken equal to J2000 (17 mas frame bias neglected); ECEF ``_e`` is
  ``r_e = R3(GAST) N P r_i`` with IAU-76 precession, IAU-80 nutation (13 largest terms), polar motion
  neglected (within 15 m of ITRF at the surface): the truth chain of every run.
* LVLH: ``x`` along-track (``ĥ × r̂``), ``y = −ĥ`` (negative orbit normal), ``z = −r̂`` (nadir).
* NED at a geodetic point: ``x`` north, ``y`` east, ``z`` down along the ellipsoid normal.
* seed B (Ignatov & Sazonov, *Stabilisation of the solar-orientation mode of an Earth satellite by an
  electromagnetic control system*, KIAM Preprint 80, 2017; DIGEST B.1) ``CZ``:
  ``Z2 = ĥ``, ``Z3`` toward the ascending node, ``Z1 = Z2 × Z3``.

Angles in degrees (``_deg``) at the geodetic interface, positions in metres; epochs in UTC seconds since
J2000 or anything :func:`adcs.time.epoch_utc_s` reads (``datetime``, ``np.datetime64``, ISO string).
A rotation ``dcm_a_from_b`` maps b-components to a (``v_a = dcm @ v_b``); ``q_a_b`` likewise, wxyz.
"""

from __future__ import annotations

from typing import Any, Tuple

import numpy as np
from numpy.typing import NDArray

from adcs import _adcs
from adcs.time import epoch_utc_s as _epoch

__all__ = [
    "dcm_ecef_from_eci",
    "dcm_ecef_from_ned",
    "dcm_eci_from_lvlh",
    "ecef_from_geodetic",
    "ecef_to_eci",
    "eci_to_ecef",
    "geodetic_from_ecef",
    "q_i_cz",
    "q_i_lvlh",
]

_F = NDArray[np.float64]


def ecef_from_geodetic(lat_deg: Any, lon_deg: Any, alt_m: Any) -> _F:
    """ECEF position, m, shape (..., 3), of geodetic latitude and longitude (deg) and height above the
    WGS-84 ellipsoid (m), broadcast together.

    >>> ecef_from_geodetic(0.0, 0.0, 0.0)
    array([6378137.,       0.,       0.])
    """
    return _adcs.frames_ecef_from_geodetic(
        np.radians(np.asarray(lat_deg, dtype=np.float64)),
        np.radians(np.asarray(lon_deg, dtype=np.float64)),
        alt_m,
    )


def geodetic_from_ecef(r_ecef_m: Any) -> Tuple[_F, _F, _F]:
    """``(lat_deg, lon_deg, alt_m)`` (WGS-84; each of the batch shape) of ECEF positions (m, (..., 3))."""
    g = np.asarray(_adcs.frames_geodetic_from_ecef(r_ecef_m))
    return np.degrees(g[..., 0]), np.degrees(g[..., 1]), g[..., 2]


def dcm_ecef_from_eci(epoch: Any, *, gmst_only: bool = False) -> _F:
    """Rotation inertial (GCRF ≈ J2000) → ECEF at ``epoch`` (scalar → (3, 3), (N,) → (N, 3, 3)); the
    simulator's truth chain, or ``R3(GMST)`` alone with ``gmst_only``."""
    return _adcs.frames_dcm_ecef_from_eci(_epoch(epoch, name="epoch"), gmst_only)


def eci_to_ecef(r_i: Any, epoch: Any) -> _F:
    """Inertial vectors (..., 3) in ECEF components at ``epoch`` (broadcast with the vectors' batch)."""
    m = dcm_ecef_from_eci(epoch)
    out: _F = np.einsum("...ij,...j->...i", m, np.asarray(r_i, dtype=np.float64))
    return out


def ecef_to_eci(r_e: Any, epoch: Any) -> _F:
    """ECEF vectors (..., 3) in inertial components at ``epoch`` (positions; a velocity also needs the
    ``ω⊕ × r`` term)."""
    m = dcm_ecef_from_eci(epoch)
    out: _F = np.einsum("...ji,...j->...i", m, np.asarray(r_e, dtype=np.float64))
    return out


def q_i_lvlh(r_i_m: Any, v_i_m_s: Any) -> _F:
    """``q_i_lvlh`` (LVLH → inertial, wxyz, (..., 4)) of inertial states (see the module doc)."""
    return _adcs.frames_q_i_lvlh(r_i_m, v_i_m_s)


def q_i_cz(r_i_m: Any, v_i_m_s: Any) -> _F:
    """``q_i_cz`` (seed B's ``CZ`` → inertial, wxyz, (..., 4)) of inertial states."""
    return _adcs.frames_q_i_cz(r_i_m, v_i_m_s)


def dcm_eci_from_lvlh(r_i_m: Any, v_i_m_s: Any) -> _F:
    """Rotation LVLH → inertial, (..., 3, 3): its columns are the LVLH axes in inertial components."""
    r = np.asarray(r_i_m, dtype=np.float64)
    v = np.asarray(v_i_m_s, dtype=np.float64)
    h = np.cross(r, v)
    hn = np.linalg.norm(h, axis=-1, keepdims=True)
    rn = np.linalg.norm(r, axis=-1, keepdims=True)
    if np.any(hn <= 1e-12 * rn * np.linalg.norm(v, axis=-1, keepdims=True)):
        raise _adcs.InputError("`r_i_m`, `v_i_m_s`: r x v is zero (no orbit plane)")
    h = h / hn
    rh = r / rn
    return np.stack([np.cross(h, rh), -h, -rh], axis=-1)


def dcm_ecef_from_ned(lat_deg: Any, lon_deg: Any) -> _F:
    """Rotation NED → ECEF at geodetic latitude/longitude (deg), (..., 3, 3): columns north, east, down.

    >>> np.round(dcm_ecef_from_ned(0.0, 0.0), 12)
    array([[ 0.,  0., -1.],
           [ 0.,  1.,  0.],
           [ 1.,  0.,  0.]])
    """
    la = np.radians(np.asarray(lat_deg, dtype=np.float64))
    lo = np.radians(np.asarray(lon_deg, dtype=np.float64))
    la, lo = np.broadcast_arrays(la, lo)
    sl, cl, so, co = np.sin(la), np.cos(la), np.sin(lo), np.cos(lo)
    n = np.stack([-sl * co, -sl * so, cl], axis=-1)
    e = np.stack([-so, co, np.zeros_like(lo)], axis=-1)
    d = np.stack([-cl * co, -cl * so, -sl], axis=-1)
    out: _F = np.stack([n, e, d], axis=-1) + 0.0
    return out
