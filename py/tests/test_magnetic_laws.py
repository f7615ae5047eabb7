"""Magnetorquer laws (`adcs.control.BdotBangBang`, `TimeSharing`, `MomentumManagement`,
`adcs.actuation.RodDrive`) against their formulas written out here from the module documentation:
bang-bang `m_k = −m_max,k sign(Ḃ_k)` with a Schmitt trigger; the time-sharing cycle table; momentum
unloading `τ = −k (h − h_ref)`, `L = B × τ / |B|²`, realized `L × B` (the part of τ ⟂ B); the rod model
`i = m / g`, scaled as a whole to `|i_k| ≤ i_max`, duty `i / i_max`. Plus NaN (status, not an exception),
wrong shapes and configuration errors naming the field."""

import numpy as np
import pytest

import adcs
from adcs.actuation import RodDrive, RodMonitor
from adcs.control import (
    Bdot,
    BdotBangBang,
    DipoleCommand,
    MomentumManagement,
    Phase,
    Status,
    TimeSharing,
    time_sharing_gate,
)

LIM = np.array([0.2, 0.1, 0.3])


# --- bang-bang B-dot --------------------------------------------------------------------------------
@pytest.mark.parametrize("precision", ["f64", "f32"])
def test_bang_bang_levels_and_hysteresis(precision):
    # dt = 1 s, no filter: Ḃ_x = the sample difference. Sequence of Ḃ_x (T/s): 3e-8 (> on: s = −1),
    # 1.5e-8 (in the band: held), 5e-9 (< off: 0), 1.5e-8 (band: stays 0), −3e-8 (on, s = +1). The
    # outputs are levels (±m_max or 0), compared exactly (f32: the level is the f32 limit, 1e-7 relative).
    law = BdotBangBang(LIM, 1e-7, 2e-8, 1e-8, 1.0, precision=precision)
    bx = np.cumsum([0.0, 3e-8, 1.5e-8, 5e-9, 1.5e-8, -3e-8])
    out = [law.step([x + 1e-5, 3e-5, -2e-5]) for x in bx]
    assert Status(out[0].status) & Status.NOT_READY  # first sample: no derivative yet
    want_x = [0.0, -0.2, -0.2, 0.0, 0.0, 0.2]
    got_x = [c.dipole_b_am2[0] for c in out]
    np.testing.assert_allclose(got_x, want_x, rtol=1e-7, atol=0)
    # y and z see a constant field: Ḃ = 0 < off, rods off.
    assert all(c.dipole_b_am2[1] == 0.0 and c.dipole_b_am2[2] == 0.0 for c in out)
    assert law.switch == (1, 0, 0)
    np.testing.assert_allclose(law.bdot_b_t_s, [-3e-8, 0.0, 0.0], rtol=1e-3 if precision == "f32" else 1e-9,
                               atol=1e-12)


def test_bang_bang_opposes_bdot_on_every_axis():
    # A tumbling field: each axis at full level against the sign of its own Ḃ_k (thresholds 0).
    law = BdotBangBang(LIM, 1e-7, 0.0, 0.0, 0.5)
    b0 = np.array([2e-5, -1e-5, 3e-5])
    b1 = b0 + np.array([1e-7, -2e-7, 3e-7])
    law.step(b0)
    c = law.step(b1)
    bdot = (b1 - b0) / 0.5
    np.testing.assert_array_equal(c.dipole_b_am2, -LIM * np.sign(bdot))
    assert c.status == 0


def test_bang_bang_nan_and_invalid_give_status():
    law = BdotBangBang(LIM, 1e-7, 2e-8, 1e-8, 1.0)
    law.step([1e-5, 0, 0])
    law.step([1.1e-5, 0, 0])
    assert law.switch[0] == -1
    c = law.step([np.nan, 0.0, 0.0])
    assert np.all(c.dipole_b_am2 == 0.0) and Status(c.status) & Status.ZEROED
    assert Status(c.status) & (Status.FIELD_INVALID | Status.STALE | Status.NOT_READY)
    assert law.switch == (0, 0, 0)  # every switch reset
    c = law.step(None)
    assert np.all(c.dipole_b_am2 == 0.0) and c.status != 0
    law.reset()
    assert Status(law.step([1e-5, 0, 0]).status) & Status.NOT_READY


def test_bang_bang_config_errors():
    with pytest.raises(adcs.ConfigError) as e:
        BdotBangBang(LIM, 1e-7, 1e-8, 2e-8, 1.0)  # off above on
    assert e.value.kind == "inconsistent" and "off_threshold_t_s" in str(e.value)
    with pytest.raises(adcs.ConfigError) as e:
        BdotBangBang(LIM, 1e-7, -1.0, -2.0, 1.0)
    assert e.value.field == "on_threshold_t_s"
    with pytest.raises(adcs.ConfigError) as e:
        BdotBangBang([0.2, -0.1, 0.3], 1e-7, 2e-8, 1e-8, 1.0)
    assert e.value.field == "max_dipole_b_am2"
    with pytest.raises(adcs.ConfigError) as e:
        BdotBangBang(LIM, 1e-7, 2e-8, 1e-8, 0.0)
    assert e.value.field == "dt_s"
    with pytest.raises(adcs.InputError, match="max_dipole_b_am2"):
        BdotBangBang([0.2, 0.1], 1e-7, 2e-8, 1e-8, 1.0)
    with pytest.raises(adcs.InputError, match="precision"):
        BdotBangBang(LIM, 1e-7, 2e-8, 1e-8, 1.0, precision="f16")
    law = BdotBangBang(LIM, 1e-7, 2e-8, 1e-8, 1.0)
    with pytest.raises(adcs.InputError, match="b_field_b_t"):
        law.step(np.zeros((2, 3)))


# --- time sharing -----------------------------------------------------------------------------------
@pytest.mark.parametrize("precision", ["f64", "f32"])
def test_time_sharing_cycle_table(precision):
    # period 5, 2 off: steps 0, 1 rods off, step 1 (= off − 1) the clean sample, steps 2..4 actuation.
    ts = TimeSharing(5, 2, 0.1, precision=precision)
    assert ts.sample_interval_s == pytest.approx(0.5, rel=1e-7)
    on, clean = ts.steps(12)
    np.testing.assert_array_equal(on, [0, 0, 1, 1, 1] * 2 + [0, 0])
    np.testing.assert_array_equal(clean, [0, 1, 0, 0, 0] * 2 + [0, 1])
    assert ts.step_in_cycle == 2
    p = ts.step()
    assert isinstance(p, Phase) and p.torquers_enabled and not p.sample_clean
    ts.reset()
    assert ts.step_in_cycle == 0 and not ts.step().torquers_enabled


def test_time_sharing_gate_and_bdot_on_clean_samples():
    cmd = DipoleCommand([0.1, -0.05, 0.0], Status.SATURATED)
    off = time_sharing_gate(Phase(False, True), cmd)
    assert np.all(off.dipole_b_am2 == 0.0)
    assert Status(off.status) == Status.SATURATED | Status.MEASURING | Status.ZEROED
    on = time_sharing_gate(Phase(True, False), cmd)
    np.testing.assert_array_equal(on.dipole_b_am2, [0.1, -0.05, 0.0])
    assert on.status == Status.SATURATED
    # The usage of the module doc: B-dot stepped on clean samples only, with dt = sample_interval_s; the
    # derivative it sees is the clean field's (the rods' own field, 1e-4 T per A·m², never enters).
    ts = TimeSharing(10, 2, 0.1)
    law = Bdot(1e-4, LIM, 1e-7, ts.sample_interval_s)
    m = np.zeros(3)
    for k in range(40):
        t = 0.1 * k
        b_clean = np.array([2e-5 + 1e-7 * t, -1e-5, 3e-5])
        p = ts.step()
        b_meas = b_clean + (1e-4 * m if p.torquers_enabled else 0.0)
        if p.sample_clean:
            c = law.step(b_meas)
            m = c.dipole_b_am2
    np.testing.assert_allclose(law.bdot_b_t_s, [1e-7, 0.0, 0.0], rtol=1e-9, atol=1e-15)


def test_time_sharing_config_errors():
    with pytest.raises(adcs.ConfigError) as e:
        TimeSharing(10, 10, 0.1)
    assert e.value.field == "off_steps" and e.value.allowed == "[1, period_steps)"
    with pytest.raises(adcs.ConfigError) as e:
        TimeSharing(1, 1, 0.1)
    assert e.value.field == "period_steps"
    with pytest.raises(adcs.ConfigError) as e:
        TimeSharing(10, 2, float("nan"))
    assert e.value.field == "fsw_dt_s" and e.value.kind == "non_finite"
    with pytest.raises(OverflowError):
        TimeSharing(-1, 2, 0.1)
    with pytest.raises(adcs.InputError, match="`n`"):
        TimeSharing(10, 2, 0.1).steps(10**9)  # bounded batch, not an allocation failure


# --- momentum management ----------------------------------------------------------------------------
@pytest.mark.parametrize("precision, rtol", [("f64", 1e-12), ("f32", 1e-5)])
def test_momentum_management_formula(precision, rtol):
    k, h_ref = 2e-2, np.array([0.0, 2e-3, 0.0])
    law = MomentumManagement(k, h_ref, [10.0, 10.0, 10.0], 1e-7, precision=precision)
    h = np.array([8e-3, -5e-3, 6e-3])
    b = np.array([2e-5, -1e-5, 3e-5])
    cmd, realized = law.step(h, b)
    tau = -k * (h - h_ref)
    m = np.cross(b, tau) / (b @ b)
    np.testing.assert_allclose(cmd.dipole_b_am2, m, rtol=rtol)
    # Realized torque L × B = the component of τ perpendicular to B (seed B eq. (6)).
    tau_perp = tau - b * (b @ tau) / (b @ b)
    np.testing.assert_allclose(realized, tau_perp, rtol=rtol * 10, atol=1e-12 * np.abs(tau).max())
    np.testing.assert_allclose(realized, np.cross(cmd.dipole_b_am2, b), rtol=rtol * 10)
    assert cmd.status == 0


def test_momentum_management_saturates_and_flags_bad_input():
    law = MomentumManagement(1.0, [0, 0, 0], LIM, 1e-7)
    cmd, _ = law.step([1e-2, 2e-2, -1e-2], [2e-5, -1e-5, 3e-5])
    assert Status(cmd.status) & Status.SATURATED
    assert np.all(np.abs(cmd.dipole_b_am2) <= LIM * (1 + 1e-12))
    cmd, t = law.step([np.nan, 0, 0], [2e-5, 0, 0])
    assert Status(cmd.status) & Status.MOMENTUM_INVALID and np.all(t == 0) and np.all(cmd.dipole_b_am2 == 0)
    cmd, t = law.step(None, [2e-5, 0, 0])
    assert Status(cmd.status) & Status.MOMENTUM_INVALID
    cmd, t = law.step([1e-3, 0, 0], [np.inf, 0, 0])
    assert Status(cmd.status) & Status.FIELD_INVALID and np.all(t == 0)
    cmd, t = law.step([1e-3, 0, 0], [1e-9, 0, 0])  # |B| below the 1e-7 T guard
    assert Status(cmd.status) & Status.FIELD_WEAK


def test_momentum_management_config_errors():
    with pytest.raises(adcs.ConfigError) as e:
        MomentumManagement(0.0, [0, 0, 0], LIM, 1e-7)
    assert e.value.field == "gain_per_s"
    with pytest.raises(adcs.ConfigError) as e:
        MomentumManagement(1e-3, [np.nan, 0, 0], LIM, 1e-7)
    assert e.value.field == "h_ref_b_nms"
    with pytest.raises(adcs.InputError, match="h_wheels_b_nms"):
        MomentumManagement(1e-3, [0, 0, 0], LIM, 1e-7).step([1, 2], [0, 0, 1e-5])


# --- rod drive --------------------------------------------------------------------------------------
def test_rod_drive_formula_and_batch():
    g, imax = np.array([2.0, 4.0, 1.0]), np.array([0.1, 0.1, 0.2])
    rod = RodDrive(g, imax)
    np.testing.assert_array_equal(rod.max_dipole_b_am2, g * imax)
    rng = np.random.default_rng(7)
    m = rng.uniform(-0.6, 0.6, size=(50, 3))
    out = rod.step(m)
    i = m / g
    scale = np.maximum(1.0, np.max(np.abs(i) / imax, axis=1))
    want_i = i / scale[:, None]
    # Rounding: a division and a scaling per component (1e-15 relative; 1e-17 A absolute near zero).
    np.testing.assert_allclose(out["current_a"], want_i, rtol=1e-14, atol=1e-17)
    np.testing.assert_allclose(out["duty"], want_i / imax, rtol=1e-14, atol=1e-16)
    assert np.all(np.abs(out["duty"]) <= 1.0)
    sat = (scale > 1.0).astype(int) * int(Status.SATURATED)
    np.testing.assert_array_equal(out["status"], sat)
    assert out["status"].shape == (50,) and out["current_a"].shape == (50, 3)


def test_rod_drive_single_failed_and_nan():
    rod = RodDrive([2.0, 2.0, 2.0], [0.1, 0.1, 0.1], precision="f32")
    one = rod.step([0.1, -0.2, 0.0])
    assert isinstance(one["status"], int) and one["status"] == 0
    np.testing.assert_allclose(one["current_a"], [0.05, -0.1, 0.0], rtol=1e-7)
    np.testing.assert_allclose(one["duty"], [0.5, -1.0, 0.0], rtol=1e-7)
    f = rod.step([0.1, -0.2, 0.0], failed=(True, False, False))
    assert f["current_a"][0] == 0.0 and Status(f["status"]) & Status.ROD_FAILED
    n = rod.step([np.nan, 0.0, 0.0])  # NaN reaches the flight code: status, not an exception
    assert Status(n["status"]) & Status.DEMAND_INVALID and np.all(n["current_a"] == 0.0)
    with pytest.raises(adcs.InputError, match="dipole_b_am2"):
        rod.step(np.zeros((4, 2)))
    with pytest.raises(adcs.ConfigError) as e:
        RodDrive([2.0, 0.0, 2.0], [0.1, 0.1, 0.1])
    assert e.value.field == "gain_am2_per_a"
    with pytest.raises(adcs.ConfigError) as e:
        RodDrive([2.0, 2.0, 2.0], [0.1, -0.1, 0.1])
    assert e.value.field == "max_current_a"


# --- rod monitor ------------------------------------------------------------------------------------
@pytest.mark.parametrize("precision", ["f64", "f32"])
def test_rod_monitor_declares_an_open_coil_after_the_persistence(precision):
    # The rule of the module doc, evaluated here: residual |i − m/g| against 5 mA + 10 % of m/g.
    mon = RodMonitor([2.0, 2.0, 2.0], 5e-3, 0.1, 4, precision=precision)
    m = np.array([0.1, -0.05, 0.15])  # driven dipole → expected 0.05, -0.025, 0.075 A
    healthy = m / 2.0 * np.array([1.09, 0.91, 1.0]) + np.array([0.0, 0.0, 0.004])  # inside the bounds
    for _ in range(20):
        out = mon.step(m, healthy)
        assert out["failed"] == (False, False, False) and out["status"] == 0
    dead_y = healthy * np.array([1.0, 0.0, 1.0])  # the y coil carries nothing: residual 0.025 A
    for k in range(3):
        assert mon.step(m, dead_y)["failed"] == (False, False, False), k
    out = mon.step(m, dead_y)
    assert out["failed"] == (False, True, False) and out["newly_failed"] == (False, True, False)
    assert Status(out["status"]) & Status.ROD_FAILED
    # Latched through consistent readings and unread currents; the ground command clears it.
    assert mon.step(m, healthy)["failed"] == (False, True, False)
    stale = mon.step(m, None)
    assert Status(stale["status"]) & Status.STALE and mon.failed == (False, True, False)
    mon.clear()
    assert mon.failed == (False, False, False)


def test_rod_monitor_rejects_bad_config():
    with pytest.raises(adcs.ConfigError) as e:
        RodMonitor([2.0, 2.0, 2.0], 5e-3, 1.0, 10)
    assert e.value.field == "rel_tol"
    with pytest.raises(adcs.ConfigError) as e:
        RodMonitor([2.0, 2.0, 2.0], 5e-3, 0.1, 0)
    assert e.value.field == "persistence_cycles"
    with pytest.raises(adcs.InputError, match="sensed_current_a"):
        RodMonitor([2.0, 2.0, 2.0], 5e-3, 0.1, 10).step([0, 0, 0], [0, 0])
