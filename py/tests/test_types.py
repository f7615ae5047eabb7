"""The TypedDicts of `adcs.types` name exactly the keys the extension returns (a key added or dropped in
Rust without the type fails here), and `precision` is the literal of `adcs.types.Precision`."""

import typing

import numpy as np
import pytest

import adcs
from adcs import types

J = np.diag([0.1, 0.2, 0.3])
Q0 = [1.0, 0.0, 0.0, 0.0]
TLE = (
    "1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999",
    "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607",
)


def keys(td):
    return set(typing.get_type_hints(td))


def test_precision_literal():
    assert set(typing.get_args(types.Precision)) == {"f32", "f64"}
    for p in ("f32", "f64"):
        assert adcs.control.Bdot(1.0, [1.0] * 3, 1e-7, 1.0, precision=p).precision == p
    with pytest.raises(adcs.InputError, match="precision"):
        adcs.control.Bdot(1.0, [1.0] * 3, 1e-7, 1.0, precision="f16")  # type: ignore[arg-type]


def returned():
    qf = adcs.control.QuaternionFeedback(J, [1.0] * 3, [1.0] * 3, [1.0] * 3, 0.1)
    yield types.TrackingOutput, qf.step(Q0, [0.0, 0.0, 0.0])
    obs1 = ([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.01)
    obs2 = ([0.0, 1.0, 0.0], [0.0, 1.0, 0.0], 0.02)
    yield types.TriadResult, adcs.estimation.triad(obs1, obs2)
    yield types.QuestResult, adcs.estimation.quest([obs1, obs2])
    mekf = adcs.estimation.Mekf(
        dt_s=0.1, arw_rad_sqrt_s=1e-4, rrw_rad_s_sqrt_s=1e-6, p0_att_rad=0.1, p0_bias_rad_s=1e-3,
        gate_nis=16.0, max_cov_trace=10.0, max_bias_rad_s=0.1, gyro_range_rad_s=5.0,
        max_consecutive_rejections=10,
    )
    out = mekf.step([0.0, 0.0, 0.0], [obs1, obs2], Q0)
    yield types.MekfOutput, out
    yield types.MekfStatus, out["status"]
    yield types.MagMonitorOutput, adcs.estimation.MagMonitor(1e-6, 0.1, 5, 10).step([2e-5, 0, 0], 2e-5)
    gm = adcs.estimation.GyroMonitor(0.1, 1e-7, 0.5, 0.01, 0.1, 5, 10)
    yield types.GyroMonitorOutput, gm.step([0.0, 0.0, 0.0], [2e-5, 0.0, 0.0])
    yield types.RodDriveOutput, adcs.actuation.RodDrive([1.0] * 3, [0.1] * 3).step([0.01, 0.0, 0.0])
    yield types.RodMonitorOutput, adcs.actuation.RodMonitor([1.0] * 3, 0.01, 0.1, 3).step([0.0] * 3, [0.0] * 3)
    prog = adcs.guidance.Quintic.plan(Q0, [0.0, 1.0, 0.0, 0.0], 0.0, 100.0)
    assert prog is not None
    yield types.ProgramPoints, prog.evaluate([0.0, 50.0])
    inv = adcs.guidance.InverseDynamics([0.1, 0.2, 0.3], 1e-3)
    yield types.InverseDynamicsOutput, inv.torque_along(prog, 10.0)
    rp = adcs.guidance.Replan(2, 4, 100.0, 1.0, [0.0, 1.0, 0.0, 0.0], [0.1, 0.2, 0.3], 1e-3,
                              [1e-3] * 3, [1e-2] * 3, [1e-3] * 3)
    yield types.ReplanOutput, rp.step(Q0, [0.0, 0.0, 0.0])
    fp = adcs.guidance.FourierProgram([0.0] * 3, [[1e-4, 0.0, 0.0]], [[0.0] * 3], 10.0, 1.0)
    yield types.FourierStep, fp.step()
    yield types.FourierRun, fp.run()
    sgp4 = adcs.models.Sgp4(*TLE)
    yield types.OrbitStates, sgp4.state_teme_minutes(0.0)
    yield types.TleElements, sgp4.elements


@pytest.mark.parametrize("td, value", list(returned()), ids=lambda x: getattr(x, "__name__", ""))
def test_typed_dict_keys_match_the_extension(td, value):
    assert isinstance(value, dict)
    assert set(value) == keys(td)
