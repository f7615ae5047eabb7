"""``adcs.attitude``: the 12 Euler sequences and MRPs against an independent construction (products of
elementary rotation matrices written out here; scipy's ``Rotation`` too when it is installed), and the
TRIAD/QUEST series against the single-sample estimators."""

from __future__ import annotations

import numpy as np
import pytest

import adcs
from adcs import attitude as att


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


ROT = {"x": _rx, "y": _ry, "z": _rz}


def _unit(q):
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _angles(seq: str, n: int, rng) -> np.ndarray:
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    if seq[0] == seq[2]:
        a[:, 1] = rng.uniform(0.01, np.pi - 0.01, n)
    else:
        a[:, 1] = rng.uniform(-np.pi / 2 + 0.01, np.pi / 2 - 0.01, n)
    return a


@pytest.mark.parametrize("seq", att.EULER_SEQUENCES)
def test_euler_sequences(seq: str) -> None:
    rng = np.random.default_rng(7)
    a = _angles(seq, 20, rng)
    ref = np.stack([ROT[seq[0]](t[0]) @ ROT[seq[1]](t[1]) @ ROT[seq[2]](t[2]) for t in a])
    assert np.allclose(att.dcm_from_euler(a, seq), ref, atol=1e-14)
    q = att.quat_from_euler(a, seq)
    # The flight DCM of the quaternion (Rust) equals the matrix product: the quaternion path is right.
    assert np.allclose(adcs.dcm.from_quat(q), ref, atol=1e-13)
    assert np.allclose(att.euler_from_dcm(ref, seq), a, atol=1e-10)
    assert np.allclose(att.euler_from_quat(q, seq), a, atol=1e-10)


def test_euler_against_scipy_if_available() -> None:
    tr = pytest.importorskip("scipy.spatial.transform")
    rng = np.random.default_rng(3)
    for seq in att.EULER_SEQUENCES:
        a = _angles(seq, 5, rng)
        want = tr.Rotation.from_euler(seq.upper(), a).as_matrix()
        assert np.allclose(att.dcm_from_euler(a, seq), want, atol=1e-13)


def test_gimbal_lock_keeps_the_rotation() -> None:
    a = np.array([0.3, np.pi / 2, 0.0])
    m = att.dcm_from_euler(a, "zyx")
    back = att.euler_from_dcm(m, "zyx")
    assert back[2] == 0.0 and np.allclose(att.dcm_from_euler(back, "zyx"), m, atol=1e-12)
    m = att.dcm_from_euler([0.4, 0.0, 0.3], "zxz")
    back = att.euler_from_dcm(m, "zxz")
    assert np.allclose(back, [0.7, 0.0, 0.0], atol=1e-12)


def test_mrp() -> None:
    rng = np.random.default_rng(5)
    q = _unit(rng.normal(size=(30, 4)))
    s = att.mrp_from_quat(q)
    assert np.all(np.linalg.norm(s, axis=1) <= 1.0 + 1e-15)
    # σ = ê tan(θ/4) (the definition), with θ ∈ [0, π] from w ≥ 0.
    qq = np.where(q[:, :1] < 0, -q, q)
    theta = 2 * np.arccos(np.clip(qq[:, 0], -1, 1))
    e = qq[:, 1:] / np.linalg.norm(qq[:, 1:], axis=1, keepdims=True)
    assert np.allclose(s, e * np.tan(theta / 4)[:, None], atol=1e-13)
    assert np.allclose(att.quat_from_mrp(s), qq, atol=1e-13)
    assert np.allclose(att.dcm_from_mrp(att.mrp_shadow(s)), adcs.dcm.from_quat(q), atol=1e-12)
    assert np.allclose(att.mrp_from_dcm(adcs.dcm.from_quat(q)), s, atol=1e-12)
    # σ̇ from the kinematics matches the finite difference of σ(q(t)) under a constant body rate.
    w = np.array([0.01, -0.02, 0.03])
    q0 = q[0]
    dt = 1e-4
    q1 = adcs.quat.multiply(q0, np.concatenate([[np.cos(np.linalg.norm(w) * dt / 2)], np.sin(np.linalg.norm(w) * dt / 2) * w / np.linalg.norm(w)]))
    fd = (att.mrp_from_quat(q1) - att.mrp_from_quat(q0)) / dt
    assert np.allclose(att.mrp_rate(att.mrp_from_quat(q0), w), fd, rtol=1e-3, atol=1e-9)


def test_triad_and_quest_series_equal_the_single_calls() -> None:
    rng = np.random.default_rng(11)
    q = _unit(rng.normal(size=(6, 4)))
    r1 = rng.normal(size=(6, 3))
    r1 /= np.linalg.norm(r1, axis=1, keepdims=True)
    r2 = rng.normal(size=(6, 3))
    r2 /= np.linalg.norm(r2, axis=1, keepdims=True)
    b1 = adcs.quat.rotate(adcs.quat.conjugate(q), r1)
    b2 = adcs.quat.rotate(adcs.quat.conjugate(q), r2)
    b2[3] = np.nan  # absent at sample 3
    tr = att.triad_series((b1, r1, 0.01), (b2, r2, 0.02))
    ok = np.arange(6) != 3
    assert np.allclose(np.abs(np.sum(tr["q_ib"][ok] * q[ok], axis=1)), 1.0, atol=1e-12)
    assert np.all(np.isnan(tr["q_ib"][3])) and tr["status"][3] == "missing_vector"
    qs = att.quest_series([(b1, r1, 0.01), (b2, r2, 0.02)])
    single = adcs.estimation.quest([(b1[0], r1[0], 0.01), (b2[0], r2[0], 0.02)])
    assert np.array_equal(qs["q_ib"][0], single["q_ib"])
