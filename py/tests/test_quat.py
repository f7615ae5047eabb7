"""adcs.quat against independent numpy formulas and closed forms. Tolerances: 1e-12 for f64 results of a
few operations on unit-magnitude numbers (rounding is ~1e-16 per operation)."""

import numpy as np
import pytest

import adcs
from adcs import quat
from conftest import random_quats, ref_conj, ref_mul, ref_rotate, same_rotation

TOL = 1e-12


def test_from_wxyz_normalizes_and_keeps_order():
    q = quat.from_wxyz([2.0, 0.0, 0.0, 0.0])
    assert q.shape == (4,) and q.dtype == np.float64
    np.testing.assert_allclose(q, [1, 0, 0, 0], atol=TOL)
    q = quat.from_wxyz([0.0, 3.0, 0.0, 4.0])
    np.testing.assert_allclose(q, [0, 0.6, 0, 0.8], atol=TOL)


def test_from_wxyz_batch_shape_and_lists(rng):
    raw = rng.normal(size=(2, 5, 4))
    q = quat.from_wxyz(raw)
    assert q.shape == (2, 5, 4)
    np.testing.assert_allclose(q, raw / np.linalg.norm(raw, axis=-1, keepdims=True), atol=TOL)
    # Integers and tuples convert.
    np.testing.assert_allclose(quat.from_wxyz((1, 0, 0, 0)), [1, 0, 0, 0])


def test_xyzw_round_trip():
    q = quat.from_wxyz([0.557, 0.663, 0.470, -0.171])
    xyzw = quat.to_xyzw(q)
    np.testing.assert_allclose(xyzw, np.roll(q, -1), atol=TOL)
    np.testing.assert_allclose(quat.from_xyzw(xyzw), q, atol=TOL)
    assert quat.identity(3).shape == (3, 4)


def test_multiply_matches_hamilton_product(rng):
    a = random_quats(rng, 50)
    b = random_quats(rng, 50)
    np.testing.assert_allclose(quat.multiply(a, b), ref_mul(a, b), atol=TOL)
    # i ⊗ j = k (Hamilton), not -k.
    np.testing.assert_allclose(quat.multiply([0, 1, 0, 0], [0, 0, 1, 0]), [0, 0, 0, 1], atol=TOL)


def test_multiply_broadcasts(rng):
    a = random_quats(rng, 1)[0]
    b = random_quats(rng, 7)
    out = quat.multiply(a, b)
    assert out.shape == (7, 4)
    np.testing.assert_allclose(out, ref_mul(a[None, :], b), atol=TOL)
    out = quat.multiply(b[:, None, :], b[None, :, :])
    assert out.shape == (7, 7, 4)


def test_conjugate_is_inverse(rng):
    q = random_quats(rng, 20)
    np.testing.assert_allclose(quat.conjugate(q), ref_conj(q), atol=TOL)
    assert same_rotation(quat.multiply(q, quat.conjugate(q)), np.tile([1, 0, 0, 0], (20, 1)), TOL)


def test_rotate_convention_and_batch(rng):
    # +90° about z takes body x to inertial y (v_a = q_ab ⊗ v_b ⊗ q_ab*).
    v = quat.rotate(quat.elementary_z(np.pi / 2), [1.0, 0.0, 0.0])
    np.testing.assert_allclose(v, [0, 1, 0], atol=TOL)
    q = random_quats(rng, 30)
    vs = rng.normal(size=(30, 3))
    np.testing.assert_allclose(quat.rotate(q, vs), ref_rotate(q, vs), atol=TOL)


@pytest.mark.parametrize(
    "fn, axis", [(quat.elementary_x, 0), (quat.elementary_y, 1), (quat.elementary_z, 2)]
)
def test_elementary(fn, axis):
    angles = np.array([0.0, 0.3, -1.2, np.pi])
    q = fn(angles)
    assert q.shape == (4, 4)
    expect = np.zeros((4, 4))
    expect[:, 0] = np.cos(angles / 2)
    expect[:, 1 + axis] = np.sin(angles / 2)
    np.testing.assert_allclose(q, expect, atol=TOL)
    assert fn(0.5).shape == (4,)


def test_shortest():
    np.testing.assert_allclose(quat.shortest([-1.0, 0, 0, 0]), [1, 0, 0, 0])
    np.testing.assert_allclose(quat.shortest([-0.6, 0.8, 0, 0]), [0.6, -0.8, 0, 0], atol=TOL)


def test_error_quat_and_angle():
    e = quat.error_quat(quat.elementary_x(0.1), quat.elementary_x(0.3))
    np.testing.assert_allclose(e, [np.cos(0.1), np.sin(0.1), 0, 0], atol=TOL)
    assert quat.angle(quat.elementary_y(3.0)) == pytest.approx(3.0, abs=TOL)
    a = quat.angle(quat.elementary_y([0.0, 1.0, 3.0]))
    assert isinstance(a, np.ndarray)
    np.testing.assert_allclose(a, [0.0, 1.0, 3.0], atol=TOL)


def test_phi_seed_a_eq12(rng):
    # Φ of two rotations about one axis is the difference of the angles.
    assert quat.phi(quat.elementary_z(0.2), quat.elementary_z(-0.3)) == pytest.approx(0.5, abs=TOL)
    assert isinstance(quat.phi([1, 0, 0, 0], [1, 0, 0, 0]), float)
    # Symmetric; equals the angle of q_req* ⊗ q_act computed with numpy.
    a = random_quats(rng, 40)
    b = random_quats(rng, 40)
    rel = ref_mul(ref_conj(a), b)
    expect = 2 * np.arctan2(np.linalg.norm(rel[:, 1:], axis=1), np.abs(rel[:, 0]))
    np.testing.assert_allclose(quat.phi(a, b), expect, atol=1e-10)
    np.testing.assert_allclose(quat.phi(b, a), expect, atol=1e-10)


def test_phi_from_dcm():
    a = adcs.dcm.from_quat(quat.elementary_x(1.0))
    assert quat.phi_from_dcm(a) == pytest.approx(1.0, abs=TOL)
    stack = adcs.dcm.from_quat(quat.elementary_x([0.5, 2.0]))
    np.testing.assert_allclose(quat.phi_from_dcm(stack), [0.5, 2.0], atol=TOL)


def test_qdot_and_rate_round_trip(rng):
    q = random_quats(rng, 10)
    w = rng.normal(size=(10, 3))
    qd = quat.qdot(q, w)
    pw = np.concatenate([np.zeros((10, 1)), w], axis=1)
    np.testing.assert_allclose(qd, 0.5 * ref_mul(q, pw), atol=TOL)
    np.testing.assert_allclose(quat.rate_from_qdot(q, qd), w, atol=TOL)


def test_is_valid_does_not_raise_on_nan():
    v = quat.is_valid([[1, 0, 0, 0], [np.nan, 0, 0, 0], [2, 0, 0, 0], [1.0005, 0, 0, 0]])
    assert v.tolist() == [True, False, False, True]
    assert quat.is_valid([1.0, 0, 0, 0]) is True
