"""Estimators (`adcs.estimation`): TRIAD and QUEST recover an exactly known rotation built here in numpy
(independent of the flight code); QUEST with inconsistent vectors equals Davenport's q-method solved with
numpy's eigh; the MEKF converges on synthetic noise-free data (constant rate, constant gyro bias, truth
propagated with the closed-form exponential); bad input and bad configuration are reported."""

import math

import numpy as np
import pytest

import adcs
from adcs.control import Status
from adcs.estimation import GyroMonitor, MagMonitor, Mekf, quest, triad


# --- numpy quaternion helpers (scalar first, Hamilton), independent of adcs --------------------------
def q_axis_angle(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * a])


def q_mul(p, q):
    pw, pv = p[0], p[1:]
    qw, qv = q[0], q[1:]
    return np.concatenate([[pw * qw - pv @ qv], pw * qv + qw * pv + np.cross(pv, qv)])


def q_dcm(q):
    """Body → inertial matrix of q_ib (v_i = R v_b)."""
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def q_angle(p, q):
    """Rotation angle between two attitudes (rad), sign-invariant, accurate near 0."""
    p = np.asarray(p, float) / np.linalg.norm(p)
    q = np.asarray(q, float) / np.linalg.norm(q)
    e = q_mul(np.concatenate([[p[0]], -p[1:]]), q)
    return 2 * math.atan2(np.linalg.norm(e[1:]), abs(e[0]))


Q_TRUE = q_axis_angle([0.3, -0.5, 0.8], 2.1)
R_TRUE = q_dcm(Q_TRUE)
REFS = [np.array([1.0, 0.2, -0.1]), np.array([-0.2, 1.0, 0.4]), np.array([0.1, -0.3, 1.0])]


def obs(r, sigma, q=Q_TRUE):
    return (q_dcm(q).T @ r, r, sigma)


# --- TRIAD -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("precision, tol", [("f64", 1e-12), ("f32", 2e-6)])
def test_triad_recovers_exact_rotation(precision, tol):
    # Exact (noise-free) pairs: the only error is rounding. f64: 1e-12 rad (≈ 1e4 ulp over ~50 flops);
    # f32: 2e-6 rad (≈ 16 ulp of f32 at 1).
    out = triad(obs(REFS[0], 0.01), obs(REFS[1], 0.02), precision=precision)
    assert out["status"] == "ok"
    assert out["first_is_primary"]
    assert q_angle(out["q_ib"], Q_TRUE) < tol
    cov = out["cov_att_b"]
    assert cov.shape == (3, 3) and np.allclose(cov, cov.T, atol=1e-18)
    assert np.all(np.linalg.eigvalsh(cov) > 0)


def test_triad_primary_is_the_more_accurate_vector():
    # Slightly inconsistent second vector: TRIAD matches the primary exactly, so the primary's body
    # direction is reproduced to rounding (1e-12) and the other one is not.
    bad = q_axis_angle([0, 0, 1], 0.01)
    first = obs(REFS[0], 0.05, q=q_mul(Q_TRUE, bad))
    second = obs(REFS[1], 0.001)
    out = triad(first, second)
    assert not out["first_is_primary"]
    r = q_dcm(out["q_ib"])
    b2 = second[0] / np.linalg.norm(second[0])
    assert np.linalg.norm(r @ b2 - REFS[1] / np.linalg.norm(REFS[1])) < 1e-12


def test_triad_parallel_and_invalid_vectors():
    r = REFS[0]
    out = triad(obs(r, 0.01), obs(2 * r, 0.01))
    assert out["status"] == "near_parallel" and out["q_ib"] is None and out["cov_att_b"] is None
    out = triad(obs(r, 0.01), ([np.nan, 0, 0], REFS[1], 0.01))
    assert out["status"] == "invalid_vector" and out["q_ib"] is None
    out = triad(obs(r, 0.01), ([0, 0, 0], REFS[1], 0.01))
    assert out["status"] == "invalid_vector"


# --- QUEST -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("n", [2, 3, 4])
def test_quest_recovers_exact_rotation(n):
    refs = REFS + [np.array([0.7, 0.7, 0.1])]
    out = quest([obs(r, 0.01 * (k + 1)) for k, r in enumerate(refs[:n])])
    assert out["status"] == "ok" and out["used"] == n and out["invalid"] == 0
    # Noise-free: rounding only (1e-10 rad allows for the Newton iteration's stopping tolerance).
    assert q_angle(out["q_ib"], Q_TRUE) < 1e-10
    assert abs(out["loss"]) < 1e-12


def test_quest_equals_davenport_q_method_on_inconsistent_vectors():
    # Each body vector is perturbed by a different small rotation, so no attitude fits all of them; the
    # optimum of Wahba's problem is the eigenvector of Davenport's K for its largest eigenvalue, computed
    # here with numpy (a_i ∝ 1/σ_i²). Tolerance 1e-9 rad: both are exact up to rounding/Newton stopping.
    rng = np.random.default_rng(7)
    sigmas = [0.01, 0.02, 0.005]
    obsl = []
    for r, s in zip(REFS, sigmas):
        dq = q_axis_angle(rng.normal(size=3), 0.02)
        obsl.append(obs(r, s, q=q_mul(Q_TRUE, dq)))
    a = np.array([1 / s**2 for s in sigmas])
    a /= a.sum()
    B = sum(ai * np.outer(b / np.linalg.norm(b), r / np.linalg.norm(r)) for ai, (b, r, _) in zip(a, obsl))
    # B above is Σ a b rᵀ with b = Rᵀ r: the attitude matrix maps inertial → body, i.e. A = R_ibᵀ.
    S = B + B.T
    sig = np.trace(B)
    z = np.array([B[1, 2] - B[2, 1], B[2, 0] - B[0, 2], B[0, 1] - B[1, 0]])
    K = np.zeros((4, 4))
    K[0, 0] = sig
    K[0, 1:] = z
    K[1:, 0] = z
    K[1:, 1:] = S - sig * np.eye(3)
    w, v = np.linalg.eigh(K)
    q_opt = v[:, np.argmax(w)]  # (w, x, y, z) of A = body ← inertial, in the K convention
    # Convert the numpy optimum to a body→inertial matrix via the residual: pick the sign convention
    # (q or its conjugate) that fits the measurements better.
    cands = [q_opt, np.concatenate([[q_opt[0]], -q_opt[1:]])]

    def loss(q):
        r = q_dcm(q)
        return sum(ai * np.linalg.norm(r @ (b / np.linalg.norm(b)) - rr / np.linalg.norm(rr)) ** 2 for ai, (b, rr, _) in zip(a, obsl))

    q_ref = min(cands, key=loss)
    out = quest(obsl, max_iterations=20)
    assert out["status"] == "ok"
    assert q_angle(out["q_ib"], q_ref) < 1e-9
    # Wahba loss 1 − λ_max (normalised weights) equals numpy's.
    assert out["loss"] == pytest.approx(1 - w.max(), rel=1e-6, abs=1e-12)


def test_quest_too_few_and_none_entries():
    out = quest([obs(REFS[0], 0.01), None, None])
    assert out["status"] == "too_few_vectors" and out["q_ib"] is None and out["used"] == 1
    out = quest([obs(REFS[0], 0.01), None, obs(REFS[1], 0.01)])
    assert out["status"] == "ok" and out["used"] == 2
    out = quest([obs(REFS[0], 0.01), obs(REFS[1], float("nan")), obs(REFS[2], 0.01)])
    assert out["status"] == "ok" and out["used"] == 2 and out["invalid"] == 1


# --- MEKF ------------------------------------------------------------------------------------------
PARAMS = dict(
    dt_s=0.1,
    arw_rad_sqrt_s=4.4e-5,
    rrw_rad_s_sqrt_s=3e-6,
    p0_att_rad=0.5,
    p0_bias_rad_s=0.01,
    gate_nis=13.8,
    max_cov_trace=10.0,
    max_bias_rad_s=0.05,
    gyro_range_rad_s=5.0,
    max_consecutive_rejections=5,
)


def synthetic_run(precision, steps=3000):
    dt = PARAMS["dt_s"]
    omega = np.array([0.01, -0.02, 0.015])  # rad/s, constant
    bias = np.array([1e-3, -2e-3, 5e-4])  # rad/s, constant
    q0 = Q_TRUE
    f = Mekf(**PARAMS, precision=precision)
    # Initialise 0.2 rad away from the truth.
    out = f.step(omega + bias, [], fallback_q_ib=q_mul(q0, q_axis_angle([1, 1, 0], 0.2)))
    assert out["status"]["initialized_now"] and f.initialized
    sigma0 = out["sigma_att_rad"].copy()
    wn = np.linalg.norm(omega)
    for k in range(1, steps + 1):
        q_true = q_mul(q0, q_axis_angle(omega, wn * dt * k))  # closed form for constant body rate
        vecs = [obs(REFS[0], 0.005, q=q_true), obs(REFS[1], 0.01, q=q_true)]
        out = f.step(omega + bias, vecs)
    return out, q_true, omega, bias, sigma0


@pytest.mark.parametrize("precision, att_tol, bias_tol", [("f64", 1e-6, 1e-7), ("f32", 1e-4, 1e-5)])
def test_mekf_converges_on_noise_free_data(precision, att_tol, bias_tol):
    # 300 s of noise-free gyro (with a constant bias) and two exact vectors, starting 0.2 rad off with
    # zero bias. The filter's own 1σ settles near 5e-4 rad; with noise-free inputs the error must go far
    # below it. Observed (f64): 3.7e-8 rad, bias 2e-9 rad/s; bounds 1e-6 rad / 1e-7 rad/s leave ~25x
    # margin. f32 (observed 4e-6 rad, 1.2e-7 rad/s): bounds 1e-4 / 1e-5, f32 rounding of 3000 updates.
    out, q_true, omega, bias, sigma0 = synthetic_run(precision)
    st = out["status"]
    assert st["initialized"] and st["used"] == 2 and st["rejected"] == 0 and not st["reset"]
    assert q_angle(out["q_ib"], q_true) < att_tol
    assert np.max(np.abs(out["bias_b"] - bias)) < bias_tol
    assert np.max(np.abs(out["omega_ib_b"] - omega)) < bias_tol
    assert np.all(out["sigma_att_rad"] < 0.05 * sigma0)
    assert f"{precision}" == Mekf(**PARAMS, precision=precision).precision


def test_mekf_needs_fallback_and_survives_nan():
    f = Mekf(**PARAMS)
    out = f.step([0.0, 0.0, 0.0], [obs(REFS[0], 0.01)])
    assert not out["status"]["initialized"] and not f.initialized
    out = f.step(None, fallback_q_ib=[1.0, 0.0, 0.0, 0.0])
    assert out["status"]["initialized_now"]
    out = f.step([np.nan, 0.0, 0.0], [obs(REFS[0], 0.01), ([np.nan, 1, 0], REFS[1], 0.01)])
    assert out["status"]["gyro_invalid"] and out["status"]["invalid"] == 1
    for k in ("q_ib", "omega_ib_b", "bias_b", "sigma_att_rad"):
        assert np.all(np.isfinite(out[k]))
    assert f.covariance.shape == (6, 6)
    f.reset()
    assert not f.initialized


# --- bad input / bad configuration -----------------------------------------------------------------
@pytest.mark.parametrize(
    "field, value",
    [("dt_s", float("nan")), ("dt_s", 0.0), ("gate_nis", -1.0), ("max_bias_rad_s", float("inf"))],
)
def test_mekf_config_error_names_field(field, value):
    with pytest.raises(adcs.ConfigError) as e:
        Mekf(**{**PARAMS, field: value})
    assert e.value.field == field
    assert field in str(e.value)


def test_mekf_inconsistent_config():
    with pytest.raises(adcs.ConfigError, match="max_cov_trace"):
        Mekf(**{**PARAMS, "max_cov_trace": 0.1})


def test_mekf_params_are_keyword_only_and_required():
    with pytest.raises(TypeError):
        Mekf(0.1)  # type: ignore[misc]
    p = dict(PARAMS)
    del p["gate_nis"]
    with pytest.raises(TypeError, match="gate_nis"):
        Mekf(**p)


def test_estimator_bad_shapes():
    f = Mekf(**PARAMS)
    with pytest.raises(adcs.InputError, match="gyro_b"):
        f.step([0.0, 0.0])
    with pytest.raises(adcs.InputError, match="vectors"):
        f.step([0.0, 0.0, 0.0], [(REFS[0], REFS[0])])
    with pytest.raises(adcs.InputError, match="reference_i"):
        f.step([0.0, 0.0, 0.0], [(REFS[0], [1.0, 2.0], 0.01)])
    with pytest.raises(adcs.InputError, match="at most 4"):
        f.step([0.0, 0.0, 0.0], [obs(REFS[0], 0.01)] * 5)
    with pytest.raises(adcs.InputError, match="fallback_q_ib"):
        f.step([0.0, 0.0, 0.0], fallback_q_ib=[1.0, 0.0, 0.0])
    with pytest.raises(adcs.InputError, match="at most 4"):
        quest([obs(REFS[0], 0.01)] * 5)
    with pytest.raises(adcs.InputError, match="second"):
        triad(obs(REFS[0], 0.01), (REFS[0],))
    with pytest.raises(adcs.InputError, match="precision"):
        triad(obs(REFS[0], 0.01), obs(REFS[1], 0.01), precision="f16")


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: triad(obs(REFS[0], 0.01), obs(REFS[1], 0.01), min_separation_rad=0.0), "min_separation_rad"),
        (lambda: triad(obs(REFS[0], 0.01), obs(REFS[1], 0.01), min_norm=float("nan")), "min_norm"),
        (lambda: quest([obs(REFS[0], 0.01)], max_iterations=0), "max_iterations"),
        (lambda: quest([obs(REFS[0], 0.01)], min_separation_rad=2.0), "min_separation_rad"),
    ],
)
def test_triad_quest_config_errors(call, field):
    with pytest.raises(adcs.ConfigError) as e:
        call()
    assert e.value.field == field


# --- magnetometer monitor ----------------------------------------------------------------------------
@pytest.mark.parametrize("precision", ["f64", "f32"])
def test_mag_monitor_magnitude_frozen_latch_and_clear(precision):
    mon = MagMonitor(2e-6, 0.1, 5, 8, precision=precision)
    rng = np.random.default_rng(3)
    b_ref = 4.0e-5
    # Healthy: a 40 µT field in a random direction each cycle, 0.1 µT noise: never declared.
    for _ in range(200):
        d = rng.normal(size=3)
        out = mon.step(b_ref * d / np.linalg.norm(d) + rng.normal(0.0, 1e-7, 3), b_ref)
        assert not out["failed"] and out["status"] == 0
    # A lost scale factor (reads 60 %): residual 16 µT > 2 µT + 4 µT, declared on the 5th step.
    for k in range(4):
        d = rng.normal(size=3)
        assert not mon.step(0.6 * b_ref * d / np.linalg.norm(d), b_ref)["failed"], k
    d = rng.normal(size=3)
    out = mon.step(0.6 * b_ref * d / np.linalg.norm(d), b_ref)
    assert out["failed"] and out["newly_failed"] and out["fault"] == "magnitude"
    assert Status(out["status"]) & Status.SENSOR_FAILED
    # Latched through good samples; the ground command clears it.
    assert mon.step([b_ref, 0.0, 0.0], b_ref)["failed"] and mon.fault == "magnitude"
    mon.clear()
    assert not mon.failed and mon.fault == "none"
    # Frozen: 8 bit-identical samples, no field model (the magnitude test cannot run).
    for k in range(7):
        out = mon.step([2e-5, -1e-5, 3e-5], None)
        assert not out["failed"] and Status(out["status"]) & Status.REFERENCE_INVALID, k
    out = mon.step([2e-5, -1e-5, 3e-5], None)
    assert out["failed"] and out["fault"] == "frozen"
    # An unread sample is STALE and changes nothing.
    mon.clear()
    assert Status(mon.step(None, b_ref)["status"]) & Status.STALE and not mon.failed


def test_mag_monitor_rejects_bad_config():
    with pytest.raises(adcs.ConfigError) as e:
        MagMonitor(2e-6, 1.5, 5, 8)
    assert "rel_tol" in str(e.value)
    with pytest.raises(adcs.ConfigError) as e:
        MagMonitor(2e-6, 0.1, 5, 1)
    assert "frozen_cycles" in str(e.value)


# --- gyro monitor ------------------------------------------------------------------------------------
def _rot(axis_angle):
    """Rotation matrix of a rotation vector (Rodrigues), numpy only."""
    th = np.linalg.norm(axis_angle)
    if th == 0.0:
        return np.eye(3)
    k = axis_angle / th
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(th) * kx + (1 - math.cos(th)) * kx @ kx


@pytest.mark.parametrize("precision", ["f64", "f32"])
def test_gyro_monitor_dead_gyro_found_and_substitute_rate(precision):
    # Tumbling at 0.84 rad/s in a fixed 40 µT field; the gyro dies at cycle 100. The residual low-pass
    # (k = 0.1) crosses 0.06 rad/s at once (0.1 × 0.8 rad/s), then 20 inconsistent cycles declare.
    mon = GyroMonitor(0.1, 1e-6, 0.1, 0.06, 0.25, 20, 50, precision=precision)
    w = np.array([0.5, 0.55, -0.4])
    b_i = np.array([2.4e-5, -1.6e-5, 2.7e-5])
    r_ib = np.eye(3)
    step_rot = _rot(w * 0.1)
    declared = None
    for k in range(200):
        r_ib = r_ib @ step_rot  # body → inertial, body rate w
        b_b = r_ib.T @ b_i
        s = 1.0 if k % 2 == 0 else -1.0
        gyro = (w if k < 100 else np.zeros(3)) + 1e-5 * s
        out = mon.step(gyro, b_b)
        if out["newly_failed"]:
            declared = k
    assert declared == 119
    assert mon.failed and mon.fault == "inconsistent"
    assert Status(out["status"]) & Status.SENSOR_FAILED
    # The substitute is the low-passed ω⊥ = w − b̂(b̂·w): its component along w is |w| sin²θ exactly
    # (the rest turns with the field and is attenuated by the filter).
    b_hat = b_b / np.linalg.norm(b_b)
    w_hat = w / np.linalg.norm(w)
    along = np.linalg.norm(w) * (1.0 - np.dot(b_hat, w_hat) ** 2)
    sub = out["substitute_rate_b_rad_s"]
    assert abs(np.dot(sub, w_hat) - along) < 0.05 * along
    mon.clear()
    assert not mon.failed


def test_gyro_monitor_frozen_and_config_errors():
    mon = GyroMonitor(0.1, 1e-6, 0.1, 0.06, 0.25, 20, 5)
    for k in range(4):
        assert not mon.step([0.01, 0.02, 0.03], None)["failed"], k
    out = mon.step([0.01, 0.02, 0.03], None)
    assert out["failed"] and out["fault"] == "frozen" and out["substitute_rate_b_rad_s"] is None
    # A gyro that stops answering: silent after the persistence (3 cycles here).
    quiet = GyroMonitor(0.1, 1e-6, 0.1, 0.06, 0.25, 3, 5)
    assert [quiet.step(None, None)["failed"] for _ in range(3)] == [False, False, True]
    assert quiet.fault == "silent"
    with pytest.raises(adcs.ConfigError) as e:
        GyroMonitor(0.1, 1e-6, 0.0, 0.06, 0.25, 20, 5)
    assert "smoothing" in str(e.value)
    with pytest.raises(adcs.ConfigError) as e:
        GyroMonitor(0.1, 1e-6, 0.1, 0.0, 0.25, 20, 5)
    assert "abs_tol_rad_s" in str(e.value)
