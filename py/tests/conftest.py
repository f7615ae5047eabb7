"""Shared helpers: independent numpy reference implementations the wrappers are checked against.

These are written from the formulas (Hamilton product, seed B (B-u2) matrix), not from the Rust code, so a
wrapper that passes the wrong component order or the wrong convention fails.
"""

import os

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


def ref_mul(a, b):
    """Hamilton product of scalar-first quaternions, broadcast."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def ref_conj(q):
    q = np.asarray(q, float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def ref_rotate(q, v):
    """v_a = q ⊗ (0, v) ⊗ q*."""
    q = np.asarray(q, float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    v = np.asarray(v, float)
    pv = np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)
    return ref_mul(ref_mul(q, pv), ref_conj(q))[..., 1:]


def ref_dcm(q):
    """Seed B (B-u2), written out."""
    q0, q1, q2, q3 = np.moveaxis(np.asarray(q, float), -1, 0)
    return np.stack(
        [
            np.stack([q0**2 + q1**2 - q2**2 - q3**2, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)], -1),
            np.stack([2 * (q2 * q1 + q0 * q3), q0**2 + q2**2 - q1**2 - q3**2, 2 * (q2 * q3 - q0 * q1)], -1),
            np.stack([2 * (q3 * q1 - q0 * q2), 2 * (q3 * q2 + q0 * q1), q0**2 + q3**2 - q1**2 - q2**2], -1),
        ],
        axis=-2,
    )


def same_rotation(a, b, tol):
    """q and -q are the same rotation."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    d = np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1))
    return bool(np.all(d < tol))


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


def random_quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)
