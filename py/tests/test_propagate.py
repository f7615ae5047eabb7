"""adcs.propagate and AttitudePropagator: constant-rate propagation about a fixed axis has the exact
closed form q_z(ω t) (1e-12 f64 after 10 steps; f32 within 1e-5, ~100 ulps of accumulated rounding)."""

import numpy as np
import pytest

import adcs
from adcs import propagate, quat
from conftest import same_rotation


def test_exp_rotation():
    q = propagate.exp_rotation([0.0, 0.0, np.pi])
    np.testing.assert_allclose(q, [0, 0, 0, 1], atol=1e-15)
    th = np.array([[1e-9, 0, 0], [0.3, -0.2, 0.1]])
    q = propagate.exp_rotation(th)
    ang = np.linalg.norm(th, axis=1)
    expect = np.concatenate([np.cos(ang / 2)[:, None], np.sin(ang / 2)[:, None] * th / ang[:, None]], 1)
    np.testing.assert_allclose(q, expect, atol=1e-15)


def test_propagate_single_and_batch():
    q = quat.identity()
    for _ in range(10):
        q = propagate.propagate(q, [0.0, 0.0, 0.1], 1.0)
    assert same_rotation(q, quat.elementary_z(1.0), 1e-12)
    qs = propagate.propagate(quat.identity(5), [0.0, 0.2, 0.0], np.arange(5.0))
    assert same_rotation(qs, quat.elementary_y(0.2 * np.arange(5.0)), 1e-12)


def test_integrate_equals_loop(rng):
    w = rng.normal(scale=0.1, size=(200, 3))
    traj = propagate.integrate(quat.identity(), w, 0.1)
    assert traj.shape == (201, 4)
    q = quat.identity()
    for k in range(200):
        q = propagate.propagate(q, w[k], 0.1)
        np.testing.assert_allclose(traj[k + 1], q, atol=1e-14)


def test_rotating_frame():
    # A body inertially fixed, seen from a frame spinning at 0.1 rad/s about z, turns at -0.1 rad/s.
    q = propagate.propagate_rotating_frame(quat.identity(), [0, 0, 0], [0, 0, 0.1], 2.0)
    assert same_rotation(q, quat.elementary_z(-0.2), 1e-14)


def test_propagator_f64_and_f32():
    p64 = adcs.AttitudePropagator(0.1)
    p32 = adcs.AttitudePropagator(0.1, precision="f32")
    for _ in range(10):
        assert p64.step(np.array([0.0, 0.0, 0.5]))
        assert p32.step([0.0, 0.0, 0.5])
    assert p64.steps == 10 and p64.precision == "f64" and p32.precision == "f32"
    assert same_rotation(p64.q, quat.elementary_z(0.5), 1e-12)
    assert same_rotation(p32.q, quat.elementary_z(0.5), 1e-5)
    assert p32.dt_s == pytest.approx(0.1, rel=1e-7)
    assert "steps=10" in repr(p64)
    p64.reset()
    np.testing.assert_array_equal(p64.q, [1, 0, 0, 0])
    assert p64.steps == 0


def test_propagator_nan_rate_reports_false_and_keeps_state():
    p = adcs.AttitudePropagator(0.1, [0.0, 1.0, 0.0, 0.0])
    assert p.step((np.nan, 0.0, 0.0)) is False
    np.testing.assert_array_equal(p.q, [0, 1, 0, 0])
    assert p.steps == 0
