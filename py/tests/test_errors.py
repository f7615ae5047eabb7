"""Bad input gets a clear exception (never a panic): the hierarchy, messages naming the argument and
row, wrong shapes, NaN/Inf, degenerate quaternions and matrices, and ConfigError's attributes."""

import numpy as np
import pytest

import adcs
from adcs import _adcs

Q = [1.0, 0.0, 0.0, 0.0]
V = [0.1, 0.2, 0.3]
M = np.eye(3)

# (function, good arguments, index of the argument to spoil, its name, its inner shape)
CASES = [
    (_adcs.quat_from_wxyz, [Q], 0, "q", 4),
    (_adcs.quat_multiply, [Q, Q], 1, "q_bc", 4),
    (_adcs.quat_conjugate, [Q], 0, "q", 4),
    (_adcs.quat_rotate, [Q, V], 1, "v_b", 3),
    (_adcs.quat_elementary_x, [0.1], 0, "angle", 0),
    (_adcs.quat_elementary_y, [0.1], 0, "angle", 0),
    (_adcs.quat_elementary_z, [0.1], 0, "angle", 0),
    (_adcs.quat_shortest, [Q], 0, "q", 4),
    (_adcs.quat_error_quat, [Q, Q], 0, "q_ref", 4),
    (_adcs.quat_angle, [Q], 0, "q", 4),
    (_adcs.quat_phi, [Q, Q], 1, "q_actual", 4),
    (_adcs.quat_phi_from_dcm, [M], 0, "a_out", 9),
    (_adcs.quat_qdot, [Q, V], 1, "omega_b", 3),
    (_adcs.quat_rate_from_qdot, [Q, Q], 1, "qdot", 4),
    (_adcs.propagate_exp_rotation, [V], 0, "theta", 3),
    (_adcs.propagate_propagate, [Q, V, 0.1], 2, "dt_s", 0),
    (_adcs.propagate_propagate_rotating_frame, [Q, V, V, 0.1], 2, "omega_f_f", 3),
    (_adcs.propagate_integrate, [Q, [V], 0.1], 1, "omega_b", 3),
    (_adcs.dcm_from_quat, [Q], 0, "q", 4),
    (_adcs.dcm_seed_a_b, [Q], 0, "q_ob", 4),
    (_adcs.dcm_to_quat, [M], 0, "m", 9),
    (_adcs.seed_a_to_quat, [0.1, 0.2, 0.3], 1, "alpha_n", 0),
    (_adcs.seed_a_from_quat, [Q], 0, "q_ob", 4),
    (_adcs.seed_a_b_matrix, [0.1, 0.2, 0.3], 2, "phi", 0),
    (_adcs.wrap_pi, [0.1], 0, "x", 0),
    (_adcs.seed_b_to_quat, [0.1, 0.2, 0.3], 0, "gamma", 0),
    (_adcs.seed_b_from_quat, [Q], 0, "q_zb", 4),
    (_adcs.seed_b_a_matrix, [0.1, 0.2, 0.3], 1, "delta", 0),
    (_adcs.vector_saturate_box, [V, V], 0, "v", 3),
    (_adcs.vector_saturate_norm, [V, 1.0], 0, "v", 3),
    (_adcs.models_igrf_field_ecef, [7.5e8, [7e6, 0.0, 0.0]], 1, "r_ecef_m", 3),
    (_adcs.models_igrf_field_ecef, [7.5e8, [7e6, 0.0, 0.0]], 0, "epoch_utc_s", 0),
    (_adcs.models_sun_j2000, [7.5e8], 0, "epoch_utc_s", 0),
    (_adcs.models_sun_distance_m, [7.5e8], 0, "epoch_utc_s", 0),
    (_adcs.models_exponential_density, [4e5], 0, "alt_m", 0),
    (_adcs.models_us1976_density, [4e5], 0, "alt_m", 0),
    (_adcs.models_nrlmsise00_density, [100, 0.0, 0.1, 0.2, 4e5], 4, "alt_m", 0),
    (_adcs.models_atmosphere_density_ecef, ["us1976", 7.5e8, [7e6, 0.0, 0.0]], 2, "r_ecef_m", 3),
    (_adcs.models_gravity_gradient_torque_b, [[7e6, 0.0, 0.0], M], 0, "r_b_m", 3),
    (_adcs.models_gravity_gradient_torque_b, [[7e6, 0.0, 0.0], M], 1, "inertia_b_kgm2", 9),
    (_adcs.models_magnetic_torque_b, [V, V], 1, "b_field_b_t", 3),
    (_adcs.guidance_orbit_rate_b, [Q, 1e-3], 0, "q_ob", 4),
]
IDS = [c[0].__name__ for c in CASES]


def test_hierarchy():
    assert issubclass(adcs.ConfigError, adcs.AdcsError) and issubclass(adcs.ConfigError, ValueError)
    assert issubclass(adcs.InputError, adcs.AdcsError) and issubclass(adcs.InputError, ValueError)
    assert issubclass(adcs.ScenarioError, ValueError)
    assert issubclass(adcs.SimulationError, RuntimeError) and issubclass(adcs.SimulationError, adcs.AdcsError)
    assert adcs.ConfigError.__module__ == "adcs"


@pytest.mark.parametrize("fn, good, k, name, inner", CASES, ids=IDS)
def test_good_call_works(fn, good, k, name, inner):
    fn(*good)


@pytest.mark.parametrize("fn, good, k, name, inner", CASES, ids=IDS)
def test_nan_is_rejected_by_name(fn, good, k, name, inner):
    args = list(good)
    bad = np.array(args[k], dtype=float)
    bad.flat[-1] = np.nan
    args[k] = bad
    with pytest.raises(adcs.InputError, match=f"`{name}`.*NaN or Inf"):
        fn(*args)


@pytest.mark.parametrize("fn, good, k, name, inner", CASES, ids=IDS)
def test_wrong_shape_is_rejected_by_name(fn, good, k, name, inner):
    if inner == 0:
        pytest.skip("scalar arguments accept any shape (they broadcast)")
    args = list(good)
    args[k] = np.ones((2, 5))
    with pytest.raises(ValueError, match=f"`{name}`"):
        fn(*args)


@pytest.mark.parametrize("fn, good, k, name, inner", CASES, ids=IDS)
def test_non_numeric_is_rejected(fn, good, k, name, inner):
    args = list(good)
    args[k] = "not a number"
    with pytest.raises(adcs.InputError, match=f"`{name}`"):
        fn(*args)


def test_shape_message_is_readable():
    with pytest.raises(adcs.InputError) as e:
        adcs.quat.multiply([1, 0, 0], Q)
    assert str(e.value) == "`q_ab` must have shape (4,) or (..., 4); got shape (3,)"


def test_row_of_a_batch_is_named():
    q = np.tile(Q, (3, 1))
    q[2] = 0.0
    with pytest.raises(adcs.InputError, match=r"`q`\[2\]: not a rotation"):
        adcs.quat.from_wxyz(q)
    w = np.zeros((2, 4, 3))
    w[1, 3, 0] = np.inf
    with pytest.raises(adcs.InputError, match=r"`omega_b`\[1, 3\] contains NaN or Inf"):
        adcs.quat.qdot(Q, w)


def test_batch_shapes_must_broadcast():
    with pytest.raises(adcs.InputError, match="does not broadcast"):
        adcs.quat.multiply(np.tile(Q, (3, 1)), np.tile(Q, (4, 1)))


def test_inexact_matrix_gives_nearest_quaternion():
    # Rust semantics kept: no orthonormality check; a rotation scaled by 1 + 1e-3 gives a unit
    # quaternion within the perturbation (1e-3) of the rotation's.
    q = adcs.quat.from_wxyz([0.557, 0.663, 0.470, -0.171])
    back = adcs.dcm.to_quat(1.001 * adcs.dcm.from_quat(q))
    assert np.linalg.norm(back) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(back, q, atol=1e-3)


def test_negative_limit():
    with pytest.raises(adcs.InputError, match="limit"):
        adcs.vector.saturate_norm(V, -1.0)
    with pytest.raises(adcs.InputError, match="limit"):
        adcs.vector.saturate_box(V, [1.0, -1.0, 1.0])


def test_integrate_needs_one_q0_and_n_by_3():
    with pytest.raises(adcs.InputError, match="q0"):
        adcs.propagate.integrate(np.tile(Q, (2, 1)), [V], 0.1)
    with pytest.raises(adcs.InputError, match="omega_b"):
        adcs.propagate.integrate(Q, V, 0.1)
    with pytest.raises(adcs.InputError, match="dt_s"):
        adcs.propagate.integrate(Q, [V], float("nan"))


@pytest.mark.parametrize(
    "dt, kind, allowed",
    [(-1.0, "out_of_range", "(0, inf)"), (0.0, "out_of_range", "(0, inf)"), (float("nan"), "non_finite", None)],
)
def test_config_error_names_field(dt, kind, allowed):
    with pytest.raises(adcs.ConfigError) as e:
        adcs.AttitudePropagator(dt)
    assert e.value.field == "dt_s"
    assert e.value.kind == kind
    assert e.value.allowed == allowed
    assert "`dt_s`" in str(e.value) and str(e.value).startswith("AttitudePropagator: ")


def test_propagator_bad_arguments():
    with pytest.raises(adcs.InputError, match="precision"):
        adcs.AttitudePropagator(0.1, precision="f16")
    with pytest.raises(adcs.InputError, match="q0"):
        adcs.AttitudePropagator(0.1, [0.0, 0.0, 0.0, 0.0])
    with pytest.raises(adcs.InputError, match="q0"):
        adcs.AttitudePropagator(0.1, [1.0, 0.0, 0.0])
    p = adcs.AttitudePropagator(0.1)
    with pytest.raises(adcs.InputError, match="omega_b"):
        p.step([1.0, 2.0])
    with pytest.raises(adcs.InputError, match="omega_b"):
        p.step(np.zeros((2, 3)))
    with pytest.raises(TypeError):
        adcs.AttitudePropagator("fast")  # type: ignore[arg-type]
