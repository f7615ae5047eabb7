"""Control laws (`adcs.control`): QuaternionFeedback, Bcross, SunPointingSeedB, SafeSunSpin, each checked
against its formula written out in numpy from the module documentation (Wie §7.3 PD law; B-cross
`m×B = −k ω⊥`; seed B §B.5 laws (9)/(10) with the dipole of eq. (5); the safe-spin momentum law), plus
saturation, invalid input (status bits, zero output) and configuration errors naming the field."""

import math

import numpy as np
import pytest

import adcs
from adcs.control import (
    Bcross,
    QuaternionFeedback,
    SafeSunSpin,
    Status,
    SunPointingSeedB,
    pd_gains,
    sun_perp_b,
)


def q_axis_angle(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * a])


def q_mul(p, q):
    pw, pv = p[0], p[1:]
    qw, qv = q[0], q[1:]
    return np.concatenate([[pw * qw - pv @ qv], pw * qv + qw * pv + np.cross(pv, qv)])


def q_conj(q):
    return np.concatenate([[q[0]], -q[1:]])


J = np.diag([0.03, 0.04, 0.05])
KP = np.array([0.01, 0.012, 0.014])
KD = np.array([0.05, 0.06, 0.07])
BIG = np.full(3, 1e3)


# --- quaternion feedback ---------------------------------------------------------------------------
@pytest.mark.parametrize("precision, rtol", [("f64", 1e-12), ("f32", 1e-5)])
def test_quaternion_feedback_regulation_matches_pd_formula(precision, rtol):
    # u = −K_p e − K_d ω + ω×Jω with q_e = q_ir* ⊗ q_ib (q_e0 ≥ 0), zero reference rate. rtol: rounding
    # (f64 ~1e-15 per operation; f32 ~1e-7, 1e-5 allows the few dozen operations).
    law = QuaternionFeedback(J, KP, KD, BIG, 0.1, precision=precision)
    q_ib = q_axis_angle([0.2, -0.4, 0.9], 0.7)
    q_ir = q_axis_angle([1.0, 0.3, 0.0], -0.3)
    w = np.array([0.02, -0.01, 0.03])
    out = law.step(q_ib, w, q_ir)
    qe = q_mul(q_conj(q_ir), q_ib)
    qe = qe if qe[0] >= 0 else -qe
    e = qe[1:]
    u = -KP * e - KD * w + np.cross(w, J @ w)
    assert out["status"] == 0
    np.testing.assert_allclose(out["error_vec_b"], e, rtol=rtol, atol=1e-7 * (precision == "f32"))
    np.testing.assert_allclose(out["torque_b_nm"], u, rtol=rtol, atol=1e-9 * (precision == "f32"))
    # Gyroscopic compensation off: the ω×Jω term disappears.
    law2 = QuaternionFeedback(J, KP, KD, BIG, 0.1, gyroscopic=False, precision=precision)
    u2 = law2.step(q_ib, w, q_ir)["torque_b_nm"]
    np.testing.assert_allclose(u2, -KP * e - KD * w, rtol=rtol, atol=1e-9 * (precision == "f32"))


def test_quaternion_feedback_saturation_keeps_direction():
    lim = np.array([1e-4, 2e-4, 3e-4])
    law = QuaternionFeedback(J, KP * 100, KD, lim, 0.1)
    law_free = QuaternionFeedback(J, KP * 100, KD, BIG, 0.1)
    q = q_axis_angle([0.3, 0.5, -0.2], 2.0)
    u = law.step(q, [0, 0, 0])
    u_free = law_free.step(q, [0, 0, 0])["torque_b_nm"]
    assert Status(u["status"]) & Status.SATURATED
    t = u["torque_b_nm"]
    assert np.all(np.abs(t) <= lim * (1 + 1e-12))
    # Scaled as a whole: parallel to the unsaturated demand (cross product ~0 to rounding).
    assert np.linalg.norm(np.cross(t, u_free)) < 1e-12 * np.linalg.norm(t) * np.linalg.norm(u_free)


def test_quaternion_feedback_integral_accumulates_and_clamps():
    limit = np.array([0.05, 0.05, 0.05])
    law = QuaternionFeedback(J, KP, KD, BIG, 0.1, ki=[1e-3] * 3, integral_limit_s=limit)
    q = q_axis_angle([0, 0, 1], 0.2)  # e = (0, 0, sin 0.1)
    law.step(q, [0, 0, 0])
    z = law.integral_s
    # One step of ∫e dt: z = e·dt on the z axis (rounding only, 1e-15).
    assert abs(z[2] - math.sin(0.1) * 0.1) < 1e-15 and abs(z[0]) < 1e-15
    for _ in range(100):
        law.step(q, [0, 0, 0])
    assert np.all(np.abs(law.integral_s) <= limit + 1e-15)
    assert law.integral_s[2] == pytest.approx(0.05, abs=1e-15)
    law.reset()
    assert np.all(law.integral_s == 0)


def test_quaternion_feedback_invalid_inputs_zero_the_torque():
    law = QuaternionFeedback(J, KP, KD, BIG, 0.1)
    cases = [
        (dict(q_ib=[np.nan, 0, 0, 0], omega_ib_b=[0, 0, 0]), Status.ATTITUDE_INVALID),
        (dict(q_ib=[0, 0, 0, 0], omega_ib_b=[0, 0, 0]), Status.ATTITUDE_INVALID),
        (dict(q_ib=[1, 0, 0, 0], omega_ib_b=[np.inf, 0, 0]), Status.RATE_INVALID),
        (dict(q_ib=[1, 0, 0, 0], omega_ib_b=None), Status.RATE_INVALID),
        (dict(q_ib=None, omega_ib_b=[0, 0, 0]), Status.ATTITUDE_INVALID),
        (dict(q_ib=[1, 0, 0, 0], omega_ib_b=[0, 0, 0], q_ir=[np.nan] * 4), Status.REFERENCE_INVALID),
    ]
    for kw, bit in cases:
        out = law.step(**kw)
        assert Status(out["status"]) & bit, kw
        assert np.all(out["torque_b_nm"] == 0)


def test_pd_gains_design_formula():
    kp, kd = pd_gains([0.1, 0.2, 0.3], [0.2, 0.1, 0.05], [0.7, 1.0, 0.5])
    j, wn, z = np.array([0.1, 0.2, 0.3]), np.array([0.2, 0.1, 0.05]), np.array([0.7, 1.0, 0.5])
    np.testing.assert_allclose(kp, 2 * j * wn**2, rtol=1e-15)
    np.testing.assert_allclose(kd, 2 * z * j * wn, rtol=1e-15)
    with pytest.raises(adcs.ConfigError) as e:
        pd_gains([0.1, -0.2, 0.3], [0.2] * 3, [0.7] * 3)
    assert e.value.field == "inertia_diag_kgm2"


@pytest.mark.parametrize(
    "kw, field",
    [
        (dict(dt_s=float("nan")), "dt_s"),
        (dict(dt_s=0.0), "dt_s"),
        (dict(max_torque_b_nm=[1e-3, 0, 1e-3]), "max_torque_b_nm"),
        (dict(kp=[-1.0, 0, 0]), "kp"),
        (dict(ki=[-1.0, 0, 0], integral_limit_s=[1, 1, 1]), "ki"),
    ],
)
def test_quaternion_feedback_config_errors(kw, field):
    a = dict(inertia_b_kgm2=J, kp=KP, kd=KD, max_torque_b_nm=BIG, dt_s=0.1)
    a.update(kw)
    with pytest.raises(adcs.ConfigError) as e:
        QuaternionFeedback(**a)
    assert e.value.field == field


def test_quaternion_feedback_bad_shapes():
    with pytest.raises(adcs.InputError, match="inertia_b_kgm2"):
        QuaternionFeedback(np.eye(2), KP, KD, BIG, 0.1)
    with pytest.raises(adcs.InputError, match="integral_limit_s"):
        QuaternionFeedback(J, KP, KD, BIG, 0.1, ki=[1, 1, 1])
    law = QuaternionFeedback(J, KP, KD, BIG, 0.1)
    with pytest.raises(adcs.InputError, match="q_ib"):
        law.step([1, 0, 0], [0, 0, 0])
    with pytest.raises(adcs.InputError, match="omega_ib_b"):
        law.step([1, 0, 0, 0], [0, 0])


# --- B-cross ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("precision, tol", [("f64", 1e-15), ("f32", 1e-6)])
def test_bcross_torque_is_minus_k_omega_perp(precision, tol):
    k = 2e-4
    law = Bcross(k, BIG, 1e-7, precision=precision)
    w = np.array([0.1, -0.05, 0.02])
    b = np.array([2e-5, -1e-5, 3e-5])
    c = law.step(w, b)
    assert c.status == 0
    tau = np.cross(c.dipole_b_am2, b)
    bh = b / np.linalg.norm(b)
    want = -k * (w - (w @ bh) * bh)
    # Relative to |τ|: rounding (f64) / f32 rounding (1e-6).
    assert np.linalg.norm(tau - want) < tol * np.linalg.norm(want) * 10
    assert w @ tau <= 0  # dissipative


def test_bcross_invalid_and_config():
    law = Bcross(2e-4, BIG, 1e-7)
    assert Status(law.step([np.nan, 0, 0], [2e-5, 0, 0]).status) & Status.RATE_INVALID
    c = law.step([0.1, 0, 0], None)
    assert Status(c.status) & Status.FIELD_INVALID and np.all(c.dipole_b_am2 == 0)
    c = law.step([0.1, 0, 0], [1e-9, 0, 0])
    assert Status(c.status) & Status.FIELD_WEAK
    with pytest.raises(adcs.ConfigError) as e:
        Bcross(0.0, BIG, 1e-7)
    assert e.value.field == "gain_nms"
    with pytest.raises(adcs.ConfigError) as e:
        Bcross(1e-4, [1, 1, np.nan], 1e-7)
    assert e.value.field == "max_dipole_b_am2"
    with pytest.raises(adcs.InputError, match="b_field_b_t"):
        law.step([0, 0, 0], [1, 2])


# --- seed B sun pointing ---------------------------------------------------------------------------
LAM, MU, XI, I1 = 0.25, 0.1, 1e-3, 2600.0


def seed_b_m(law, s, sp, w):
    c = (1 + LAM * MU) / LAM
    m1 = -2 * XI * w[0] + XI**2 * s[2]
    if law == 9:
        m2 = -(2 * XI * c) * w[1]
        m3 = -(2 * XI * w[2] + XI**2 * s[0]) / LAM
    else:
        m2 = -c * (2 * XI * w[1] - XI**2 * sp[2])
        m3 = -(2 * XI * w[2] + XI**2 * (s[0] + sp[1])) / LAM
    return np.array([m1, m2, m3])


@pytest.mark.parametrize("law", [9, 10])
def test_sun_pointing_matches_seed_b_laws(law):
    ctl = SunPointingSeedB(LAM, MU, XI, I1, law, np.full(3, 1e4), 1e-7)
    assert ctl.law == law
    s = np.array([0.1, 0.98, -0.05])
    s /= np.linalg.norm(s)
    n = np.array([0.05, 0.0, 1.0])
    sp = sun_perp_b(n, s)
    assert sp is not None and sp @ [1, 0, 0] <= 0 and abs(sp @ s) < 1e-15
    w = np.array([1e-3, -2e-3, 5e-4])
    b = np.array([1e-5, 2e-5, -3e-5])
    cmd, u = ctl.step(s, w, b, sun_perp_b=sp)
    u_want = I1 * seed_b_m(law, s, sp, w)
    np.testing.assert_allclose(u, u_want, rtol=1e-12)
    # Seed B eq. (5): L = B × u / |B|² (limits far away).
    np.testing.assert_allclose(cmd.dipole_b_am2, np.cross(b, u_want) / (b @ b), rtol=1e-12)
    assert cmd.status == 0


def test_sun_pointing_law10_without_sun_perp_runs_law9():
    s = np.array([0.0, 1.0, 0.0])
    w = np.array([1e-3, -2e-3, 5e-4])
    b = np.array([1e-5, 2e-5, -3e-5])
    c10, u10 = SunPointingSeedB(LAM, MU, XI, I1, 10, np.full(3, 1e4), 1e-7).step(s, w, b)
    _, u9 = SunPointingSeedB(LAM, MU, XI, I1, 9, np.full(3, 1e4), 1e-7).step(s, w, b)
    assert Status(c10.status) & Status.GEOMETRY_DEGENERATE
    np.testing.assert_allclose(u10, u9, rtol=1e-15)
    assert sun_perp_b([0, 1, 0], s) is None  # Sun along the orbit normal


def test_sun_pointing_invalid_and_config():
    ctl = SunPointingSeedB(LAM, MU, XI, I1, 9, np.full(3, 1e4), 1e-7)
    c, u = ctl.step([np.nan, 1, 0], [0, 0, 0], [1e-5, 0, 0])
    assert Status(c.status) & Status.SUN_INVALID and np.all(u == 0)
    c, u = ctl.step([0, 1, 0], None, [1e-5, 0, 0])
    assert Status(c.status) & Status.RATE_INVALID
    with pytest.raises(adcs.ConfigError) as e:
        SunPointingSeedB(-1.0, MU, XI, I1, 9, np.full(3, 1e4), 1e-7)
    assert e.value.field == "lambda"
    with pytest.raises(adcs.ConfigError) as e:
        SunPointingSeedB(LAM, MU, float("nan"), I1, 9, np.full(3, 1e4), 1e-7)
    assert e.value.field == "xi_per_s"
    with pytest.raises(adcs.InputError, match="law"):
        SunPointingSeedB(LAM, MU, XI, I1, 8, np.full(3, 1e4), 1e-7)


# --- safe Sun spin ---------------------------------------------------------------------------------
@pytest.mark.parametrize("precision, rtol", [("f64", 1e-12), ("f32", 1e-5)])
def test_safe_sun_spin_matches_momentum_law(precision, rtol):
    jd = np.array([0.03, 0.04, 0.05])
    rate, kn, kp = 0.1, 0.02, 0.005
    ctl = SafeSunSpin(jd, "z", rate, kn, kp, BIG, 1e-7, precision=precision)
    a = np.array([0.0, 0.0, 1.0])
    h = jd[2] * rate
    np.testing.assert_allclose(ctl.h_ref_b_nms, h * a, rtol=rtol)
    w = np.array([0.01, -0.02, 0.08])
    s = np.array([0.6, 0.0, 0.8])
    b = np.array([1e-5, 2e-5, -3e-5])
    # The law (control/safe_sun_spin.rs): spin term -k_n J_a (w - w_s a), precession toward the Sun, then
    # the torque perpendicular to B closest to the demand in the J^-1 metric, v = tau - J^2 B (tau.B)/(B'J^2 B)
    # with J normalised to its largest moment, allocated as L = B x v / |B|^2.
    def dipole(tau):
        jn = jd / jd.max()
        bh = b / np.linalg.norm(b)
        j2b = jn**2 * bh
        v = tau - j2b * (tau @ bh) / (j2b @ bh)
        return np.cross(b, v) / (b @ b)

    tau = -kn * jd[2] * (w - rate * a) + kp * h * (s - (s @ a) * a)
    c = ctl.step(w, s, b)
    assert c.status == 0
    np.testing.assert_allclose(c.dipole_b_am2, dipole(tau), rtol=rtol)
    # Eclipse: spin term only, SUN_INVALID reported.
    c = ctl.step(w, None, b)
    assert Status(c.status) & Status.SUN_INVALID
    tau = -kn * jd[2] * (w - rate * a)
    np.testing.assert_allclose(c.dipole_b_am2, dipole(tau), rtol=rtol)


def test_safe_sun_spin_config():
    with pytest.raises(adcs.ConfigError, match="major principal axis"):
        SafeSunSpin([0.03, 0.04, 0.05], "x", 0.1, 0.02, 0.005, BIG, 1e-7)
    with pytest.raises(adcs.ConfigError) as e:
        SafeSunSpin([0.03, 0.04, 0.05], "z", float("nan"), 0.02, 0.005, BIG, 1e-7)
    assert e.value.field == "spin_rate_rad_s"
    with pytest.raises(adcs.InputError, match="spin_axis"):
        SafeSunSpin([0.03, 0.04, 0.05], "w", 0.1, 0.02, 0.005, BIG, 1e-7)
    ctl = SafeSunSpin([0.03, 0.04, 0.05], "z", 0.1, 0.02, 0.005, BIG, 1e-7)
    assert Status(ctl.step([np.nan, 0, 0], [0, 0, 1], [1e-5, 0, 0]).status) & Status.RATE_INVALID


def test_quaternion_feedback_closed_loop_has_designed_damping():
    # Closed loop with a rigid body integrated here (RK4 of Euler's equations and q̇ = ½ q ⊗ (0, ω), torque
    # held over each 0.1 s step). Gains from pd_gains(J, ω_n = 0.1 rad/s, ζ = 0.5): a small step about x
    # must show the second-order overshoot exp(−πζ/√(1−ζ²)) = 16.3 % at t_p = π/(ω_n √(1−ζ²)) = 36.3 s.
    # Tolerances 1.5 points and 1 s: the small-angle approximation (0.02 rad) and the zero-order hold
    # (ω_n dt = 0.01) shift both by well under that.
    jd = np.array([0.03, 0.04, 0.05])
    wn, zeta, dt = 0.1, 0.5, 0.1
    kp, kd = pd_gains(jd, [wn] * 3, [zeta] * 3)
    law = QuaternionFeedback(np.diag(jd), kp, kd, BIG, dt)
    q = q_axis_angle([1, 0, 0], 0.02)
    w = np.zeros(3)

    def f(q, w, tau):
        wdot = (tau - np.cross(w, jd * w)) / jd
        qdot = 0.5 * q_mul(q, np.concatenate([[0.0], w]))
        return qdot, wdot

    angles = []
    for _ in range(int(100 / dt)):
        tau = law.step(q, w)["torque_b_nm"]
        k1 = f(q, w, tau)
        k2 = f(q + dt / 2 * k1[0], w + dt / 2 * k1[1], tau)
        k3 = f(q + dt / 2 * k2[0], w + dt / 2 * k2[1], tau)
        k4 = f(q + dt * k3[0], w + dt * k3[1], tau)
        q = q + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        w = w + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        q /= np.linalg.norm(q)
        angles.append(2 * math.atan2(q[1], q[0]))  # signed rotation about x
    a = np.array(angles) / 0.02
    k = int(np.argmin(a))
    overshoot = -a[k]
    want = math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    assert abs(overshoot - want) < 0.015, (overshoot, want)
    assert abs((k + 1) * dt - math.pi / (wn * math.sqrt(1 - zeta**2))) < 1.0
