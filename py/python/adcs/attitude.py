"""Attitude sets beyond the two seeds' own: the 12 Euler-angle sequences and modified Rodrigues parameters
(MRPs), to and from quaternions and DCMs, vectorised over leading axes; TRIAD and QUEST over a time series
of vector observations in one call.

Conventions (the package's: quaternions scalar first, Hamilton, ``q_ab`` maps b-components to a):

* ``seq`` is three axis letters, Tait–Bryan (``"xyz" "xzy" "yxz" "yzx" "zxy" "zyx"``) or proper Euler
  (``"xyx" "xzx" "yxy" "yzy" "zxz" "zyz"``), **intrinsic**: the body frame is the reference frame turned
  by ``θ1`` about its axis ``seq[0]``, then by ``θ2`` about the new ``seq[1]``, then ``θ3`` about the
  newest ``seq[2]``. The rotation ``body → reference`` is then ``R = R_a1(θ1) R_a2(θ2) R_a3(θ3)``
  (``v_ref = R @ v_b``; the matrix :func:`adcs.dcm.from_quat` gives for ``q_rb``) and the quaternion is
  ``q_a1(θ1) ⊗ q_a2(θ2) ⊗ q_a3(θ3)``. Basilisk's ``euler321`` (yaw, pitch, roll) is ``seq="zyx"``; its
  ``[BN]`` is ``R.T``. scipy's ``Rotation.from_euler("ZYX", θ)`` (upper case = intrinsic) is the same ``R``.
* Angles are returned with ``θ1, θ3 ∈ (−π, π]`` and ``θ2 ∈ [−π/2, π/2]`` (Tait–Bryan) or ``[0, π]``
  (proper). At gimbal lock (``cos θ2 = 0``, resp. ``sin θ2 = 0``) ``θ3 = 0`` and ``θ1`` carries the turn.
* MRPs ``σ = q_v / (1 + q_w)`` for ``q = q_rb``; :func:`mrp_from_quat` returns the set with ``|σ| ≤ 1``
  (the shadow set ``−σ/|σ|²`` of the other); both describe the same rotation.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
from numpy.typing import NDArray

from adcs import _adcs

__all__ = [
    "EULER_SEQUENCES",
    "dcm_from_euler",
    "dcm_from_mrp",
    "euler_from_dcm",
    "euler_from_quat",
    "mrp_from_dcm",
    "mrp_from_quat",
    "mrp_rate",
    "mrp_shadow",
    "quat_from_euler",
    "quat_from_mrp",
    "quest_series",
    "triad_series",
]

_F = NDArray[np.float64]

#: The 12 sequences, Tait–Bryan first.
EULER_SEQUENCES = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz")
_AX = {"x": 0, "y": 1, "z": 2}


def _seq(seq: str) -> Tuple[int, int, int]:
    if not isinstance(seq, str) or seq.lower() not in EULER_SEQUENCES:
        raise _adcs.InputError(
            f"`seq` must be one of {', '.join(EULER_SEQUENCES)} (intrinsic, lower case); got {seq!r}"
        )
    c = seq.lower()
    return _AX[c[0]], _AX[c[1]], _AX[c[2]]


def _angles(angles_rad: Any) -> _F:
    a = np.asarray(angles_rad, dtype=np.float64)
    if a.shape[-1:] != (3,):
        raise _adcs.InputError(f"`angles_rad` must have shape (..., 3); got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise _adcs.InputError("`angles_rad` contains NaN or Inf")
    return a


def _rot(axis: int, t: _F) -> _F:
    """Active rotation matrices by ``t`` about ``axis``, (..., 3, 3)."""
    c, s = np.cos(t), np.sin(t)
    o, z = np.ones_like(t), np.zeros_like(t)
    if axis == 0:
        rows = [[o, z, z], [z, c, -s], [z, s, c]]
    elif axis == 1:
        rows = [[c, z, s], [z, o, z], [-s, z, c]]
    else:
        rows = [[c, -s, z], [s, c, z], [z, z, o]]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def dcm_from_euler(angles_rad: Any, seq: str) -> _F:
    """``R`` (body → reference, (..., 3, 3)) of intrinsic Euler angles ``(θ1, θ2, θ3)`` (rad, (..., 3)).

    >>> np.round(dcm_from_euler([np.pi / 2, 0, 0], "zyx") @ [1.0, 0, 0], 12)
    array([0., 1., 0.])
    """
    i, j, k = _seq(seq)
    a = _angles(angles_rad)
    return _rot(i, a[..., 0]) @ _rot(j, a[..., 1]) @ _rot(k, a[..., 2])


def _qaxis(axis: int, t: _F) -> _F:
    q = np.zeros(t.shape + (4,))
    q[..., 0] = np.cos(t / 2)
    q[..., 1 + axis] = np.sin(t / 2)
    return q


def _qmul(p: _F, q: _F) -> _F:
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def quat_from_euler(angles_rad: Any, seq: str) -> _F:
    """``q_rb`` (wxyz, ``w ≥ 0``, (..., 4)) of intrinsic Euler angles (rad, (..., 3))."""
    i, j, k = _seq(seq)
    a = _angles(angles_rad)
    q = _qmul(_qmul(_qaxis(i, a[..., 0]), _qaxis(j, a[..., 1])), _qaxis(k, a[..., 2]))
    return np.where(q[..., :1] < 0, -q, q)


def euler_from_dcm(m: Any, seq: str) -> _F:
    """Intrinsic Euler angles ``(θ1, θ2, θ3)`` (rad, (..., 3)) of rotation matrices ``R`` (body →
    reference, (..., 3, 3)); ranges and gimbal lock as in the module doc."""
    i, j, k = _seq(seq)
    r = np.asarray(m, dtype=np.float64)
    if r.shape[-2:] != (3, 3):
        raise _adcs.InputError(f"`m` must have shape (..., 3, 3); got {r.shape}")
    if not np.all(np.isfinite(r)):
        raise _adcs.InputError("`m` contains NaN or Inf")
    proper = i == k
    if proper:
        k = 3 - i - j
    s = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0

    def R(a: int, b: int) -> _F:
        return r[..., a, b]

    if proper:
        t2 = np.arccos(np.clip(R(i, i), -1.0, 1.0))
        t1 = np.arctan2(R(j, i), -s * R(k, i))
        t3 = np.arctan2(R(i, j), s * R(i, k))
        lock = np.hypot(R(j, i), R(k, i)) < 1e-12
    else:
        t2 = np.arcsin(np.clip(s * R(i, k), -1.0, 1.0))
        t1 = np.arctan2(-s * R(j, k), R(k, k))
        t3 = np.arctan2(-s * R(i, j), R(i, i))
        lock = np.hypot(R(j, k), R(k, k)) < 1e-12
    t1_lock = np.arctan2(s * R(k, j), R(j, j))
    t1 = np.where(lock, t1_lock, t1)
    t3 = np.where(lock, 0.0, t3)
    return np.stack([t1, t2, t3], axis=-1)


def euler_from_quat(q: Any, seq: str) -> _F:
    """Intrinsic Euler angles (rad, (..., 3)) of quaternions ``q_rb`` (wxyz, (..., 4))."""
    return euler_from_dcm(_adcs.dcm_from_quat(q), seq)


def mrp_shadow(sigma: Any) -> _F:
    """The shadow set ``−σ/|σ|²`` of MRPs (..., 3) (the same rotation; ``σ = 0`` has none: NaN)."""
    s = np.asarray(sigma, dtype=np.float64)
    n2 = np.sum(s * s, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        out: _F = np.where(n2 > 0, -s / n2, np.nan)
    return out


def mrp_from_quat(q: Any) -> _F:
    """MRPs ``σ`` (..., 3) with ``|σ| ≤ 1`` of quaternions ``q_rb`` (wxyz, (..., 4); normalised here).

    >>> mrp_from_quat([np.cos(0.5), np.sin(0.5), 0, 0])  # 1 rad about x: tan(1/4) x
    array([0.25534192, 0.        , 0.        ])
    """
    a = np.asarray(q, dtype=np.float64)
    if a.shape[-1:] != (4,) or not np.all(np.isfinite(a)):
        raise _adcs.InputError(f"`q` must be finite with shape (..., 4); got shape {a.shape}")
    n = np.linalg.norm(a, axis=-1, keepdims=True)
    if np.any(n < 1e-12):
        raise _adcs.InputError("`q` has a row of zero norm")
    a = a / n
    a = np.where(a[..., :1] < 0, -a, a)  # w ≥ 0 gives |σ| ≤ 1
    out: _F = a[..., 1:] / (1.0 + a[..., :1])
    return out


def quat_from_mrp(sigma: Any) -> _F:
    """``q_rb`` (wxyz, ``w ≥ 0``, (..., 4)) of MRPs (..., 3), either set."""
    s = np.asarray(sigma, dtype=np.float64)
    if s.shape[-1:] != (3,) or not np.all(np.isfinite(s)):
        raise _adcs.InputError(f"`sigma` must be finite with shape (..., 3); got shape {s.shape}")
    n2 = np.sum(s * s, axis=-1, keepdims=True)
    q = np.concatenate([(1.0 - n2) / (1.0 + n2), 2.0 * s / (1.0 + n2)], axis=-1)
    return np.where(q[..., :1] < 0, -q, q)


def dcm_from_mrp(sigma: Any) -> _F:
    """``R`` (body → reference, (..., 3, 3)) of MRPs (..., 3)."""
    return np.asarray(_adcs.dcm_from_quat(quat_from_mrp(sigma)))


def mrp_from_dcm(m: Any) -> _F:
    """MRPs (``|σ| ≤ 1``, (..., 3)) of rotation matrices ``R`` (body → reference, (..., 3, 3))."""
    return mrp_from_quat(_adcs.dcm_to_quat(m))


def mrp_rate(sigma: Any, omega_rad_s: Any) -> _F:
    """``σ̇ = ¼ [(1 − |σ|²) I + 2 [σ×] + 2 σ σᵀ] ω`` (1/s, (..., 3)) for MRPs of ``q_rb`` and the body rate
    ``ω`` relative to the reference frame in body components (rad/s)."""
    s = np.asarray(sigma, dtype=np.float64)
    w = np.asarray(omega_rad_s, dtype=np.float64)
    n2 = np.sum(s * s, axis=-1, keepdims=True)
    sw = np.sum(s * w, axis=-1, keepdims=True)
    out: _F = 0.25 * ((1.0 - n2) * w + 2.0 * np.cross(s, w) + 2.0 * s * sw)
    return out


def _obs_rows(body_b: Any, ref_i: Any, name: str, n: Optional[int]) -> Tuple[_F, _F]:
    b = np.asarray(body_b, dtype=np.float64)
    r = np.asarray(ref_i, dtype=np.float64)
    if b.ndim != 2 or b.shape[1] != 3 or r.shape != b.shape:
        raise _adcs.InputError(
            f"`{name}`: body and reference must both have shape (N, 3); got {b.shape} and {r.shape}"
        )
    if n is not None and b.shape[0] != n:
        raise _adcs.InputError(f"`{name}` has {b.shape[0]} rows; the first observation has {n}")
    return b, r


def _sigmas(sigma_rad: Any, n: int, name: str) -> _F:
    s = np.broadcast_to(np.asarray(sigma_rad, dtype=np.float64), (n,))
    if not np.all(np.isfinite(s) & (s > 0)):
        raise _adcs.InputError(f"`{name}` must be finite and > 0 rad")
    return s


def _collect(results: Sequence[Dict[str, Any]]) -> Dict[str, Any]:
    n = len(results)
    q = np.full((n, 4), np.nan)
    cov = np.full((n, 3, 3), np.nan)
    for t, res in enumerate(results):
        if res["q_ib"] is not None:
            q[t] = res["q_ib"]
            cov[t] = res["cov_att_b"]
    return {"q_ib": q, "cov_att_b": cov, "status": np.array([r["status"] for r in results], dtype=object)}


def triad_series(
    first: Sequence[Any], second: Sequence[Any], *, min_separation_rad: float = 0.01
) -> Dict[str, Any]:
    """TRIAD (the flight ``estimation.triad``) at every sample of a time series: ``first`` and ``second`` are
    ``(body_b (N, 3), reference_i (N, 3), sigma_rad)`` (sigma a number or (N,)); NaN rows of a measurement
    mean it is absent. Returns ``{"q_ib": (N, 4), "cov_att_b": (N, 3, 3), "status": (N,) str}``, NaN rows
    where there is no solution (``status`` says why)."""
    from adcs.estimation import triad

    b1, r1 = _obs_rows(first[0], first[1], "first", None)
    n = b1.shape[0]
    b2, r2 = _obs_rows(second[0], second[1], "second", n)
    s1, s2 = _sigmas(first[2], n, "first sigma_rad"), _sigmas(second[2], n, "second sigma_rad")
    out: List[Dict[str, Any]] = []
    for t in range(n):
        o1 = (b1[t], r1[t], float(s1[t])) if np.all(np.isfinite(b1[t])) else None
        o2 = (b2[t], r2[t], float(s2[t])) if np.all(np.isfinite(b2[t])) else None
        if o1 is None or o2 is None:
            out.append({"q_ib": None, "cov_att_b": None, "status": "missing_vector"})
            continue
        out.append(dict(triad(o1, o2, min_separation_rad)))
    return _collect(out)


def quest_series(observations: Sequence[Sequence[Any]], *, max_iterations: int = 5) -> Dict[str, Any]:
    """QUEST (the flight ``estimation.quest``) at every sample over up to 4 observation series, each
    ``(body_b (N, 3), reference_i (N, 3), sigma_rad)``; a NaN row is an absent measurement at that sample.
    Returns as :func:`triad_series`."""
    from adcs.estimation import quest

    if not 1 <= len(observations) <= 4:
        raise _adcs.InputError(f"`observations`: 1 to 4 series; got {len(observations)}")
    n: Optional[int] = None
    series = []
    for k, obs in enumerate(observations):
        b, r = _obs_rows(obs[0], obs[1], f"observations[{k}]", n)
        n = b.shape[0]
        series.append((b, r, _sigmas(obs[2], n, f"observations[{k}] sigma_rad")))
    assert n is not None
    out: List[Dict[str, Any]] = []
    for t in range(n):
        vs = [(b[t], r[t], float(s[t])) if np.all(np.isfinite(b[t])) else None for b, r, s in series]
        out.append(dict(quest(vs, max_iterations)))
    return _collect(out)
