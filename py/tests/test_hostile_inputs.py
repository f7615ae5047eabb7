"""Inputs a hostile user tries on the simulation and guidance surfaces: wrong types in a callback's
return, scenario settings a callback cannot honour, dict scenarios of the wrong shape, degenerate
quaternions, times that are not numbers, a propagation outside SGP4's near-Earth domain, and Ctrl-C.
Each case is refused with an ``adcs`` error naming the field or argument (or, for Ctrl-C, stops the run
with a finished log)."""

from __future__ import annotations

import datetime as _dt
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import adcs



def detumble(duration_s: float = 1.0) -> dict:
    sc = adcs.scenario("detumble-3u")
    sc["duration_s"] = duration_s
    return sc


# --- the callback's return -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "ret, field, what",
    [
        (["0", "0", "0"], "dipole_b_am2", "strings"),
        (np.array(["0", "0", "0"]), "dipole_b_am2", "strings"),
        (np.array([1e-3 + 1j, 0, 0]), "dipole_b_am2", "complex numbers"),
        ([1e-3 + 1j, 0, 0], "dipole_b_am2", "complex numbers"),
        (np.array([True, False, True]), "dipole_b_am2", "booleans"),
        ([True, False, True], "dipole_b_am2", "booleans"),
        ([np.bool_(True), 0, 0], "dipole_b_am2", "element 0 holds booleans"),
        ([0, np.True_, np.False_], "dipole_b_am2", "element 1 holds booleans"),
        ({"dipole_b_am2": [0, 0, 0], "torque_b_nm": [np.False_, 0, 0]}, "torque_b_nm", "booleans"),
        (np.ma.masked_array([5.0, 0, 0], mask=[1, 0, 0]), "dipole_b_am2", "a masked array"),
        ({"dipole_b_am2": [0, 0, 0], "torque_b_nm": ["0", "0", "0"]}, "torque_b_nm", "strings"),
        ({"dipole_b_am2": [0, 0, 0], "mode": 1}, "mode", "expected a mode name (str)"),
        ({"dipole_b_am2": [0, 0, 0], "mode": True}, "mode", "expected a mode name (str)"),
    ],
)
def test_a_callback_return_of_the_wrong_type_is_refused_naming_the_field(ret, field, what):
    with _no_warning():
        with pytest.raises(adcs.InputError) as ei:
            adcs.simulate(detumble(), fsw=lambda inp: ret)
    msg = str(ei.value)
    assert f"`{field}` = " in msg and what in msg, msg
    if field != "mode":
        assert "allowed: 3 real numbers" in msg, msg


class _no_warning:
    """Fails on any warning (numpy's ComplexWarning when an imaginary part is dropped)."""

    def __enter__(self):
        import warnings

        self._w = warnings.catch_warnings()
        self._w.__enter__()
        warnings.simplefilter("error")

    def __exit__(self, *exc):
        return self._w.__exit__(*exc)


def test_numpy_numbers_in_a_return_are_accepted():
    seen = []

    def fsw(inp):
        seen.append(inp.t_s)
        return {"dipole_b_am2": [np.float32(0.01), np.int64(0), 0], "mode": "detumble"}

    r = adcs.simulate(detumble(2.0), fsw=fsw)
    np.testing.assert_allclose(r.dipole_b_am2[-1], [np.float32(0.01), 0.0, 0.0])
    assert seen


def test_a_torque_command_without_a_torque_actuator_is_refused():
    ret = {"dipole_b_am2": [0, 0, 0], "torque_b_nm": [0, 1e-6, 0]}
    with pytest.raises(adcs.InputError, match=r"no torque actuator \(actuators.torque_limit_nm"):
        adcs.simulate(detumble(), fsw=lambda inp: ret)
    with pytest.raises(adcs.InputError, match="no torque actuator"):
        adcs.simulate(detumble(), law=lambda inp: ret)
    # Zeros are no command: accepted.
    adcs.simulate(detumble(), fsw=lambda inp: {"dipole_b_am2": [0, 0, 0], "torque_b_nm": [0, 0, 0]})


@pytest.mark.parametrize(
    "table, key, value",
    [("fsw", "kind", "none"), ("fsw", "kind", "truth_bdot"), ("fsw", "target", "qemu")],
)
@pytest.mark.parametrize("arg", ["fsw", "law"])
def test_a_callback_with_another_flight_software_in_the_scenario_is_refused(table, key, value, arg):
    sc = detumble()
    sc[table][key] = value
    with pytest.raises(adcs.ScenarioError) as ei:
        adcs.simulate(sc, **{arg: lambda inp: [0.0, 0.0, 0.0]})
    assert ei.value.field == f"{table}.{key}"
    assert f"{table}.{key} = {value!r}".replace("'", '"') in str(ei.value), str(ei.value)
    assert f"`{arg}=`" in str(ei.value)


# --- a log cut at cycle 0 --------------------------------------------------------------------------------


def test_a_log_cut_at_cycle_0_reads_as_empty_channels(tmp_path):
    pytest.importorskip("mcap")
    pytest.importorskip("pandas")
    full, cut = tmp_path / "full.mcap", tmp_path / "cut.mcap"
    adcs.simulate(detumble(2.0), fsw=lambda inp: [0.0, 0.0, 0.0], out=full)

    def boom(inp):
        raise RuntimeError("at cycle 0")

    with pytest.raises(RuntimeError, match="at cycle 0"):
        adcs.simulate(detumble(2.0), fsw=boom, out=cut)
    ref, log = adcs.read_mcap(full), adcs.read_mcap(cut)
    assert set(log) == set(ref) and ref
    for topic, df in ref.items():
        assert len(log[topic]) == 0, topic
        # The schema's columns: every field a message of the channel can carry (optional ones too, such as
        # /fsw/command's dipole_clamped), so the columns of any message are among them.
        assert set(df.columns) <= set(log[topic].columns), topic
        assert log[topic].index.name == "t_s"


# --- dict scenarios ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "key, value",
    [("orbit", [500e3, 0, 0]), ("sensors", []), ("actuators", [0.2, 0.2, 0.2]), ("orbit", 5.0), ("fsw", "x")],
)
def test_a_table_given_as_something_else_is_refused(key, value):
    sc = detumble()
    sc[key] = value
    with pytest.raises(adcs.ScenarioError) as ei:
        adcs.simulate(sc)
    assert ei.value.field == key
    assert f"scenario dict: {key}: expected a table (dict)" in str(ei.value), str(ei.value)


def test_a_nested_table_given_as_an_array_is_refused():
    sc = detumble()
    assert isinstance(sc["spacecraft"], dict)
    sc["initial"] = [1, 0, 0, 0]
    with pytest.raises(adcs.ScenarioError, match=r"initial: expected a table \(dict\)"):
        adcs.simulate(sc)


@pytest.mark.parametrize(
    "value, expected",
    [
        (np.datetime64("NaT"), "not a time (NaT)"),
        (np.array(["2024-03-20"], dtype="datetime64[D]"), "one epoch"),
    ],
)
def test_a_bad_epoch_names_the_users_field(value, expected):
    sc = detumble()
    sc["epoch_utc"] = value
    with pytest.raises(adcs.ScenarioError) as ei:
        adcs.simulate(sc)
    assert ei.value.field == "epoch_utc"
    assert str(ei.value).startswith("scenario dict: epoch_utc: ") and expected in str(ei.value), str(ei.value)


@pytest.mark.parametrize("year", [1690, 1700, 2300, 3000])
def test_a_datetime64_far_from_j2000_is_read_as_its_date(year):
    # ns ticks relative to J2000 overflow int64 beyond +-292 years: the date must not wrap.
    d = _dt.datetime(year, 3, 20, 6, 30, 15, 250000)
    for unit in ("D", "s", "us", "ns"):
        x = np.datetime64(d.isoformat()).astype(f"datetime64[{unit}]")
        if unit == "ns" and not 1678 < year < 2262:
            continue
        # The date at the unit's resolution, read exactly through Python's datetime.
        cut = {"D": _dt.datetime(year, 3, 20), "s": d.replace(microsecond=0)}.get(unit, d)
        assert adcs.time.epoch_utc_s(x) == adcs.time.epoch_utc_s(cut), (unit, x)
    sc = detumble()
    sc["epoch_utc"] = np.datetime64(f"{year}-03-20")
    with pytest.raises(adcs.ScenarioError, match=f"{year}-03-20T00:00:00Z.*out of range"):
        adcs.simulate(sc)


def test_an_array_of_strings_says_what_is_allowed_there():
    sc = detumble()
    sc["actuators"]["failed_rods"] = np.array(["x"])
    # An array of axis names is what failed_rods holds: numpy strings are read as strings.
    sc["actuators"]["rod_failure_time_s"] = 1.0
    adcs.simulate(sc)
    sc["actuators"]["failed_rods"] = np.array(["w"])
    with pytest.raises(adcs.ScenarioError) as ei:
        adcs.simulate(sc)
    assert ei.value.field == "actuators.failed_rods" and "numbers" not in str(ei.value), str(ei.value)
    sc["actuators"]["failed_rods"] = ["x"]
    sc["actuators"]["max_dipole_am2"] = np.array([1 + 1j, 0, 0])
    with pytest.raises(adcs.ScenarioError) as ei:
        adcs.simulate(sc)
    assert ei.value.field == "actuators.max_dipole_am2"
    assert "complex numbers; allowed: numbers, strings or booleans" in str(ei.value), str(ei.value)


def test_a_0d_array_where_3_numbers_are_expected_reads_as_a_number():
    sc = detumble()
    sc["actuators"]["max_dipole_am2"] = np.array(0.2)
    with pytest.raises(adcs.ScenarioError) as ei:
        adcs.simulate(sc)
    msg = str(ei.value)
    assert ei.value.field == "actuators.max_dipole_am2"
    assert "expected an array of exactly 3 numbers, got 0.2" in msg and "elements" not in msg, msg


# --- guidance --------------------------------------------------------------------------------------------


def test_quintic_times_must_be_numbers_and_quaternions_rotations():
    g = adcs.guidance
    q0, q1 = np.array([1.0, 0, 0, 0]), np.array([np.cos(0.5), np.sin(0.5), 0, 0])
    p = g.Quintic.plan(q0, q1, 0.0, 100.0)
    for t in (np.datetime64("NaT"), np.datetime64("2024-01-01"), "10", np.array(["10"]), [1 + 2j]):
        with pytest.raises(adcs.InputError, match="`t_s`"):
            p.evaluate(t)
    for bad in ("q_start_ob", "q_end_ob"):
        args = {"q_start_ob": q0, "q_end_ob": q1}
        args[bad] = np.zeros(4)
        with pytest.raises(adcs.InputError, match=f"`{bad}`.*not a rotation"):
            g.Quintic.plan(args["q_start_ob"], args["q_end_ob"], 0.0, 100.0)
    # NaN stays "no program" (None), as documented.
    assert g.Quintic.plan(np.full(4, np.nan), q1, 0.0, 100.0) is None
    law = g.InverseDynamics([0.01, 0.02, 0.03], 1.1e-3)
    with pytest.raises(adcs.InputError, match=r"`q_ob`: not a rotation"):
        law.torque(np.zeros(4), np.zeros(3), np.zeros(3))
    with pytest.raises(adcs.InputError, match=r"`q_ob`\[1\]: not a rotation"):
        law.torque(np.stack([q0, np.zeros(4)]), np.zeros(3), np.zeros(3))
    assert law.torque(np.full(4, np.nan), np.zeros(3), np.zeros(3)) is None


# --- SGP4 outside the near-Earth domain ------------------------------------------------------------------

# B* > 0: drag lowers the orbit forwards and raises it backwards.
ISS = (
    "1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999",
    "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607",
)


def test_sgp4_far_from_epoch_is_no_state_both_ways():
    s = adcs.models.Sgp4(*ISS)
    century_min = 100 * 365.25 * 1440.0
    # Forwards the orbit decays (below 0.95 Earth radii); backwards the mean orbit grows past the 225 min
    # period of the near-Earth theory: neither is a state.
    for m in (century_min, -century_min):
        assert s.state_teme_minutes(m) is None, m
    # Within days of the epoch the states stay near-Earth (|r| within 6 600-6 900 km).
    for m in (-3 * 1440.0, 3 * 1440.0):
        r = np.linalg.norm(s.state_teme_minutes(m)["r_m"])
        assert 6.6e6 < r < 6.9e6, (m, r)


# --- Ctrl-C ----------------------------------------------------------------------------------------------

INTERRUPTED = """
import signal, sys, adcs
# A shell starting this in the background may have set SIGINT to "ignore"; Ctrl-C is Python's default.
signal.signal(signal.SIGINT, signal.default_int_handler)
print("start", flush=True)
try:
    adcs.simulate("detumble-3u", duration_s=864000.0, out=sys.argv[1], series=False)
except KeyboardInterrupt as e:
    print("interrupted", " | ".join(getattr(e, "__notes__", [])), flush=True)
    raise
"""


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_ctrl_c_stops_a_long_simulation_with_its_log_finished(tmp_path, sig):
    pytest.importorskip("mcap")
    out = tmp_path / "long.mcap"
    p = subprocess.Popen(
        [sys.executable, "-c", INTERRUPTED, str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    try:
        assert p.stdout is not None and p.stdout.readline().strip() == b"start"
        time.sleep(1.0)
        t0 = time.monotonic()
        p.send_signal(sig)
        stdout, stderr = p.communicate(timeout=60)
        stopped_s = time.monotonic() - t0
    finally:
        p.kill()
    assert p.returncode != 0 and b"KeyboardInterrupt" in stderr, stderr.decode()[-2000:]
    assert b"PanicException" not in stderr, stderr.decode()[-2000:]
    assert b"interrupted adcs.simulate stopped at simulated t = " in stdout, stdout
    # Stopped long before the 10 simulated days (about 4 wall minutes): within seconds of the signal
    # (the stop is checked every 50 ms; the rest is closing the log on a loaded machine).
    assert stopped_s < 10.0, stopped_s
    log = adcs.read_mcap(out)
    t = log["/truth/attitude"].index.to_numpy()
    assert 0 < t[-1] < 864000.0


def test_a_cut_log_names_the_recover_command(tmp_path):
    # A log whose writer was killed (SIGKILL) has no summary section.
    pytest.importorskip("mcap")
    pytest.importorskip("pandas")
    full = tmp_path / "full.mcap"
    adcs.simulate(detumble(2.0), out=full, series=False)
    data = full.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(adcs.InputError, match="adcs-sim recover"):
        adcs.read_mcap(cut)
