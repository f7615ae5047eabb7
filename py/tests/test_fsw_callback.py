"""A Python flight software in the closed loop (``adcs.simulate(fsw=...)``, ``law=...``): a Python B-dot
detumbles ``detumble-3u`` and reproduces the built-in B-dot's run, an exception in the callback ends the run
with the original exception and a finished log, and a bad return is an ``InputError`` naming what was
expected."""

import math

import numpy as np
import pytest

import adcs

# The gain both laws use (N·m·s, set in the scenario so the built-in cycle uses it too).
GAIN_NMS = 2.0e-5


class PyBdot:
    """The B-dot of ``adcs_core::control::bdot`` (Avanzini & Giulietti 2012, DIGEST A.5) written in Python
    floats, operation for operation: backward difference times 1/dt, first-order filter started from the
    first difference (tau = 3 cycles, ``fsw_spec``), ``m = -k (Bdot - B (B.Bdot)/|B|^2)/|B|^2`` with no
    command below the table's 1e-6 T field guard, per-axis limits with the direction kept."""

    def __init__(self, rate_hz=10.0, max_dipole_am2=0.2, gain_nms=GAIN_NMS):
        dt = 1.0 / rate_hz
        self.inv_dt = 1.0 / dt
        self.alpha = 1.0 - math.exp(-dt / (3.0 * dt))
        self.k = gain_nms
        self.lim = max_dipole_am2
        self.prev = None
        self.f = None
        self.calls = 0

    def dipole(self, b):
        self.calls += 1
        bx, by, bz = float(b[0]), float(b[1]), float(b[2])
        prev, self.prev = self.prev, (bx, by, bz)
        if prev is None:
            return [0.0, 0.0, 0.0]
        raw = ((bx - prev[0]) * self.inv_dt, (by - prev[1]) * self.inv_dt, (bz - prev[2]) * self.inv_dt)
        if self.f is None:
            d = raw
        else:
            f = self.f
            d = (f[0] + (raw[0] - f[0]) * self.alpha, f[1] + (raw[1] - f[1]) * self.alpha, f[2] + (raw[2] - f[2]) * self.alpha)
        self.f = d
        b2 = bx * bx + by * by + bz * bz
        if b2 < 1e-12:
            return [0.0, 0.0, 0.0]
        inv_b2 = 1.0 / b2
        s = -((bx * d[0] + by * d[1] + bz * d[2]) * inv_b2)
        k = -self.k * inv_b2
        m = [(d[0] + s * bx) * k, (d[1] + s * by) * k, (d[2] + s * bz) * k]
        scale = 1.0
        for x in m:
            if abs(x) * scale > self.lim:
                scale = self.lim / abs(x)
        return [min(max(x * scale, -self.lim), self.lim) for x in m]

    def step(self, inp):
        return self.dipole(inp.mag_b_t)


def detumble(scalar="f32", duration_s=None):
    sc = adcs.scenario("detumble-3u")
    sc["fsw"]["bdot_gain_nms"] = GAIN_NMS
    sc["fsw"]["scalar"] = scalar
    if duration_s is not None:
        sc["duration_s"] = duration_s
    return sc


def test_a_python_bdot_in_the_loop_detumbles_detumble_3u():
    # Two orbits (11 400 s, 114 000 callbacks): the built-in B-dot takes about 1.6 orbits from 50 deg/s.
    law = PyBdot()
    r = adcs.simulate(detumble(duration_s=11400.0), fsw=law, series=False)
    s = r.summary
    assert law.calls == 114000
    assert s["initial_rate_deg_s"] > 45.0
    assert s["time_to_1deg_s"] is not None, s
    assert s["final_rate_deg_s"] < 1.0, s


def test_a_python_bdot_reproduces_the_builtin_bdot_run():
    # Same gains and the same inputs: the built-in cycle in f64 gets the f64 samples the callback gets, and
    # both evaluate the same IEEE-754 double operations in the same order, so the tolerance is zero: the
    # whole loop is bit-identical. (The filter gain comes from Python's math.exp; a platform whose exp
    # differed from the flight code's by an ulp would fail here and say so. With the built-in cycle in f32
    # the body rates differ by about 7e-9 relative after these 300 s.)
    sc = detumble("f64", 300.0)
    builtin = adcs.simulate(sc)
    user = adcs.simulate(sc, fsw=PyBdot())
    assert set(builtin.mode_name) == {"detumble"}
    np.testing.assert_array_equal(user.omega_ib_b, builtin.omega_ib_b)
    np.testing.assert_array_equal(user.dipole_applied_b_am2, builtin.dipole_applied_b_am2)
    assert builtin.summary["final_rate_deg_s"] < 0.99 * builtin.summary["initial_rate_deg_s"]


def test_a_python_law_inside_the_builtin_cycle_gets_the_estimate_and_reproduces_the_builtin_run():
    sc = detumble("f64", 60.0)
    builtin = adcs.simulate(sc)
    bdot = PyBdot()
    seen = []

    def law(inp):
        seen.append((inp.mode, inp.attitude_valid, inp.q_est_ib.shape, inp.omega_est_b_rad_s.shape))
        m = bdot.dipole(inp.mag_b_t)
        return {"dipole_b_am2": np.array(m)} if inp.mode == "detumble" else None

    user = adcs.simulate(sc, law=law)
    assert len(seen) == 600
    assert {m for m, *_ in seen} == {"detumble"}
    assert all(q == (4,) and w == (3,) for _, _, q, w in seen)
    # Bit-identical (see above), the estimate included: it is the built-in cycle's.
    np.testing.assert_array_equal(user.omega_ib_b, builtin.omega_ib_b)
    np.testing.assert_array_equal(user.q_est_ib, builtin.q_est_ib)


def test_the_inputs_are_the_cycles_samples():
    got = []

    def fsw(inp):
        got.append((inp.t_s, inp.mag_b_t, inp.gyro_b_rad_s, inp.css_currents, inp.r_i_m, inp.v_i_m_s, inp.mode))
        return np.zeros(3)

    r = adcs.simulate(detumble(duration_s=2.0), fsw=fsw)
    assert [g[0] for g in got] == pytest.approx([0.1 * k for k in range(20)], abs=1e-12)
    # The log (1 Hz) records the samples the flight software read.
    np.testing.assert_array_equal(np.array([g[1] for g in got[::10]]), r.mag_b_t)
    np.testing.assert_array_equal(np.array([g[2] for g in got[::10]]), r.gyro_b_rad_s)
    assert got[0][3].shape == (6,) and got[0][4].shape == (3,) and got[0][5].shape == (3,)
    assert np.linalg.norm(got[0][4]) > 6.8e6
    assert got[0][6] is None  # no built-in mode without law=
    assert set(r.mode_name) == {"detumble"}
    np.testing.assert_array_equal(r.dipole_b_am2, 0.0)


def test_the_returned_mode_and_torque_are_flown_and_logged():
    def fsw(inp):
        return {"dipole_b_am2": [0.1, 0.0, 0.0], "torque_b_nm": [0.0, 1e-6, 0.0], "mode": "sun_acquisition"}

    sc = detumble(duration_s=3.0)
    sc["actuators"]["torque_limit_nm"] = [1e-3, 1e-3, 1e-3]
    r = adcs.simulate(sc, fsw=fsw)
    assert set(r.mode_name) == {"sun_acquisition"}
    np.testing.assert_array_equal(r.dipole_b_am2, [[0.1, 0.0, 0.0]] * 3)
    np.testing.assert_array_equal(r.torque_cmd_b_nm, [[0.0, 1e-6, 0.0]] * 3)


class Boom(Exception):
    pass


def test_an_exception_in_the_callback_ends_the_run_with_it_and_a_finished_log(tmp_path):
    pytest.importorskip("mcap")
    pytest.importorskip("pandas")
    out = tmp_path / "boom.mcap"

    def fsw(inp):
        if inp.t_s >= 2.5:
            raise Boom("law failed")
        return [0.0, 0.0, 0.0]

    with pytest.raises(Boom, match="law failed") as ei:
        adcs.simulate(detumble(duration_s=60.0), fsw=fsw, out=out)
    # The original exception, its traceback through the callback, and a note with the simulated time.
    assert any(tb.name == "fsw" for tb in ei.traceback)
    notes = getattr(ei.value, "__notes__", [])
    if hasattr(BaseException, "add_note"):
        assert any("t = 2.5 s" in n and str(out) in n for n in notes), notes
    # The log is finished (readable) and holds the cycles before the failure (1 Hz: t = 0, 1, 2 s).
    log = adcs.read_mcap(out)
    t = log["/truth/attitude"].index.to_numpy()
    np.testing.assert_allclose(t, [0.0, 1.0, 2.0])


@pytest.mark.parametrize(
    "ret, expected",
    [
        ([0.1, 0.2], "`dipole_b_am2` = list [0.1, 0.2]: shape (2,); allowed: 3 real numbers"),
        ("abc", "`dipole_b_am2` = str 'abc': a string; allowed: 3 real numbers"),
        ([0.1, float("nan"), 0.0], "is not finite: expected 3 finite numbers, A·m²"),
        (None, "returned None; expected a (3,) dipole_b_am2"),
        ({"dipole": [0, 0, 0]}, "key \"dipole\"; allowed keys: dipole_b_am2, torque_b_nm, mode"),
        ({"torque_b_nm": [0, 0, 0]}, "without `dipole_b_am2`"),
        ({"dipole_b_am2": [0, 0, 0], "torque_b_nm": [0, 0, np.inf]}, "`torque_b_nm` = [0.0, 0.0, inf] is not finite"),
        ({"dipole_b_am2": [0, 0, 0], "mode": "bogus"}, "`mode` = \"bogus\": expected one of \"safe\""),
    ],
)
def test_a_bad_return_names_what_was_expected(ret, expected):
    with pytest.raises(adcs.InputError) as ei:
        adcs.simulate(detumble(duration_s=1.0), fsw=lambda inp: ret)
    assert expected in str(ei.value), str(ei.value)
    assert "flight software callback returned" in str(ei.value)


def test_a_law_may_not_set_the_mode_and_bad_arguments_are_named():
    with pytest.raises(adcs.InputError, match="built-in mode manager sets the mode"):
        adcs.simulate(detumble(duration_s=1.0), law=lambda inp: {"dipole_b_am2": [0, 0, 0], "mode": "safe"})
    with pytest.raises(adcs.InputError, match="`fsw` must be a callable"):
        adcs.simulate(detumble(duration_s=1.0), fsw=42)
    with pytest.raises(adcs.InputError, match="not both"):
        adcs.simulate(detumble(duration_s=1.0), fsw=PyBdot(), law=PyBdot())
    with pytest.raises(adcs.InputError, match="mc_run"):
        adcs.simulate(detumble(duration_s=1.0), fsw=PyBdot(), mc_run=(1, 0))


def test_a_whole_python_flight_software_may_fly_on_ideal_sensors():
    # sensors.enabled = false: the callback gets the truth field (no noise), which only a whole user flight
    # software may use; a law inside the built-in cycle still needs the sensors.
    sc = detumble(duration_s=30.0)
    sc["sensors"]["enabled"] = False
    law = PyBdot()
    r = adcs.simulate(sc, fsw=law.step, series=False)
    assert law.calls == 300
    assert r.summary["simulated_s"] == 30.0
    with pytest.raises(adcs.ScenarioError, match="sensors.enabled"):
        adcs.simulate(sc, law=lambda inp: None, series=False)
