"""adcs.dcm and the seeds' angle sets: paper numbers (seed A (10a), printed to 3 decimals, so 5e-4),
closed forms against the quaternion path (1e-12), round trips and the singular cases."""

import numpy as np
import pytest

from adcs import angles_seed_a, angles_seed_b, dcm, quat
from adcs.math.angles_seed_a import SeedASingularity
from conftest import random_quats, ref_dcm, same_rotation

TOL = 1e-12


def test_dcm_from_quat_is_b_u2(rng):
    q = random_quats(rng, 25)
    b = dcm.from_quat(q)
    assert b.shape == (25, 3, 3)
    np.testing.assert_allclose(b, ref_dcm(q), atol=TOL)
    # v_a = b @ v_b agrees with the quaternion rotation.
    v = rng.normal(size=(25, 3))
    np.testing.assert_allclose(np.einsum("nij,nj->ni", b, v), quat.rotate(q, v), atol=TOL)


def test_dcm_round_trip_and_seed_a_b(rng):
    q = random_quats(rng, 25)
    back = dcm.to_quat(dcm.from_quat(q))
    assert np.all(back[:, 0] >= 0)
    assert same_rotation(back, q, 1e-12)
    np.testing.assert_allclose(dcm.seed_a_b(q), np.swapaxes(dcm.from_quat(q), -1, -2), atol=TOL)


def test_seed_a_example_10a():
    d = np.radians
    q = angles_seed_a.to_quat(d(30.0), d(60.0), d(70.0))
    np.testing.assert_allclose(q, [0.557, 0.663, 0.470, -0.171], atol=5e-4)


def test_seed_a_10b_printed_value_is_alpha_179():
    # DIGEST C.1: the printed (10b) (0.008, 0.003, 0.927, -0.375) is ψ = 0°, α = 179°, φ = 44°.
    q = angles_seed_a.to_quat(0.0, np.radians(179.0), np.radians(44.0))
    np.testing.assert_allclose(q, [0.008, 0.003, 0.927, -0.375], atol=5e-4)


def test_seed_a_round_trip_vectorised(rng):
    n = 40
    psi = rng.uniform(-3, 3, n)
    alpha = rng.uniform(0.1, 3.0, n)
    phi = rng.uniform(-3, 3, n)
    angles, sing = angles_seed_a.from_quat(angles_seed_a.to_quat(psi, alpha, phi))
    assert angles.shape == (n, 3) and sing.shape == (n,)
    assert np.all(sing == SeedASingularity.NONE)
    np.testing.assert_allclose(angles, np.stack([psi, alpha, phi], 1), atol=1e-10)
    # Closed-form b (A-u0b) equals seed A's b of the quaternion.
    np.testing.assert_allclose(
        angles_seed_a.b_matrix(psi, alpha, phi), dcm.seed_a_b(angles_seed_a.to_quat(psi, alpha, phi)), atol=TOL
    )


def test_seed_a_singularities():
    a, s = angles_seed_a.from_quat(angles_seed_a.to_quat(0.4, 0.0, 0.3))
    assert s == SeedASingularity.ALPHA_ZERO and isinstance(s, int)
    assert a[0] == pytest.approx(0.7, abs=1e-12) and a[2] == 0.0
    a, s = angles_seed_a.from_quat(angles_seed_a.to_quat(0.4, np.pi, 0.3))
    assert s == SeedASingularity.ALPHA_PI
    assert a[0] == pytest.approx(0.1, abs=1e-9)


def test_wrap_pi():
    assert angles_seed_a.wrap_pi(3 * np.pi) == pytest.approx(np.pi, abs=1e-12)
    np.testing.assert_allclose(angles_seed_a.wrap_pi([0.5, -4.0]), [0.5, 2 * np.pi - 4.0], atol=1e-12)


def test_seed_b_angles(rng):
    # β = δ = 0: x1 = (0, 0, -1) in CZ axes (DIGEST B.1).
    q = angles_seed_b.to_quat(0.0, 0.0, 0.0)
    np.testing.assert_allclose(quat.rotate(q, [1, 0, 0]), [0, 0, -1], atol=TOL)
    n = 30
    g, d, b = rng.uniform(-3, 3, n), rng.uniform(-3, 3, n), rng.uniform(-1.5, 1.5, n)
    qs = angles_seed_b.to_quat(g, d, b)
    angles, singular = angles_seed_b.from_quat(qs)
    assert not singular.any()
    np.testing.assert_allclose(angles, np.stack([g, d, b], 1), atol=1e-9)
    np.testing.assert_allclose(angles_seed_b.a_matrix(g, d, b), dcm.from_quat(qs), atol=TOL)


def test_seed_b_singular():
    _, singular = angles_seed_b.from_quat(angles_seed_b.to_quat(0.3, 0.2, np.pi / 2))
    assert singular is True


def test_vector_saturation():
    from adcs import vector

    np.testing.assert_allclose(vector.saturate_box([2.0, 1.0, 0.0], [1.0, 1.0, 1.0]), [1.0, 0.5, 0.0])
    np.testing.assert_allclose(vector.saturate_norm([[3.0, 4.0, 0.0]], 1.0), [[0.6, 0.8, 0.0]], atol=TOL)
    np.testing.assert_allclose(vector.saturate_norm([0.3, 0.4, 0.0], 1.0), [0.3, 0.4, 0.0])
