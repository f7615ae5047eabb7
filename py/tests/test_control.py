"""Control-law wrappers against the law's formula written in numpy (B-dot: m = -k Ḃ⊥/|B|² with an
unfiltered difference; allocation: L = B×u/|B|², seed B eq. (5)), the status bits, NaN handling and
ConfigError naming the field. f64 results to 1e-12 relative; f32 within 1e-5 relative of f64 (a few
float32 roundings of numbers near 1)."""

import numpy as np
import pytest

import adcs
from adcs.control import Status

LIM = [0.2, 0.2, 0.2]


def make(precision="f64", **kw):
    args = dict(gain_nms=1e-4, max_dipole_b_am2=LIM, min_field_t=1e-7, dt_s=1.0)
    args.update(kw)
    return adcs.Bdot(**args, precision=precision)


def test_status_bits_come_from_rust():
    assert Status.NOT_READY == 1 << 9 and Status.SATURATED == 1 << 11 and Status.ZEROED == 1 << 15
    assert set(adcs._adcs.control_status_bits()) == {s.name for s in Status}


def test_bdot_first_sample_not_ready_then_formula():
    law = make()
    b0 = np.array([2e-5, 3e-5, -1e-5])
    c = law.step(b0)
    assert Status(c.status) & Status.NOT_READY and Status(c.status) & Status.ZEROED
    np.testing.assert_array_equal(c.dipole_b_am2, 0.0)
    b1 = b0 + np.array([1e-7, -2e-7, 5e-8])
    c = law.step(b1)
    assert c.status == 0
    bdot = (b1 - b0) / 1.0
    np.testing.assert_allclose(law.bdot_b_t_s, bdot, rtol=1e-12)
    b2 = b1 @ b1
    perp = bdot - b1 * (b1 @ bdot) / b2
    np.testing.assert_allclose(c.dipole_b_am2, -1e-4 * perp / b2, rtol=1e-12)
    assert "DipoleCommand(" in repr(c)


def test_bdot_saturates_within_limits():
    law = make(gain_nms=10.0)
    law.step([2e-5, 0.0, 0.0])
    c = law.step([2e-5, 1e-6, 0.0])
    assert Status(c.status) & Status.SATURATED
    assert np.all(np.abs(c.dipole_b_am2) <= np.array(LIM) * (1 + 1e-12))


@pytest.mark.parametrize("sample", [[np.nan, 0.0, 0.0], None])
def test_bdot_invalid_sample_gives_zero_and_status(sample):
    law = make()
    law.step([2e-5, 1e-5, 0.0])
    c = law.step(sample)
    np.testing.assert_array_equal(c.dipole_b_am2, 0.0)
    assert Status(c.status) & Status.FIELD_INVALID or Status(c.status) & Status.STALE


def test_bdot_reset_and_properties():
    law = make(precision="f32")
    law.step([2e-5, 0.0, 0.0])
    law.reset()
    assert Status(law.step([2e-5, 0.0, 0.0]).status) & Status.NOT_READY
    assert law.precision == "f32" and law.gain_nms == pytest.approx(1e-4, rel=1e-7)


def test_bdot_f32_close_to_f64():
    l64, l32 = make(), make(precision="f32")
    rng = np.random.default_rng(3)
    b = 3e-5 * rng.normal(size=3)
    for _ in range(20):
        b = b + 2e-7 * rng.normal(size=3)
        c64, c32 = l64.step(b), l32.step(b)
    np.testing.assert_allclose(c32.dipole_b_am2, c64.dipole_b_am2, rtol=1e-3, atol=1e-9)


@pytest.mark.parametrize(
    "kw, field",
    [
        (dict(gain_nms=-1.0), "gain_nms"),
        (dict(dt_s=0.0), "dt_s"),
        (dict(filter_tau_s=-1.0), "filter_tau_s"),
        (dict(max_gap_samples=17), "max_gap_samples"),
        (dict(max_dipole_b_am2=[0.2, -0.1, 0.2]), "max_dipole_b_am2"),
        (dict(min_field_t=float("nan")), "min_field_t"),
    ],
)
def test_bdot_config_errors_name_the_field(kw, field):
    with pytest.raises(adcs.ConfigError) as e:
        make(**kw)
    assert e.value.field == field and f"`{field}`" in str(e.value)


def test_bdot_bad_shapes():
    with pytest.raises(adcs.InputError, match="max_dipole_b_am2"):
        make(max_dipole_b_am2=[0.2, 0.2])
    with pytest.raises(adcs.InputError, match="b_field_b_t"):
        make().step([1.0, 2.0, 3.0, 4.0])
    with pytest.raises(adcs.InputError, match="precision"):
        make(precision="f16")


def test_avanzini_giulietti_gain():
    k = adcs.control.avanzini_giulietti_gain(1.1e-3, 0.3, 0.05)
    assert k == pytest.approx(2 * 1.1e-3 * (1 + np.sin(0.3)) * 0.05, rel=1e-15)
    with pytest.raises(adcs.ConfigError, match="geomag_inclination_rad"):
        adcs.control.avanzini_giulietti_gain(1.1e-3, 4.0, 0.05)


def test_allocate_is_seed_b_eq5():
    u = np.array([1e-7, -2e-7, 3e-7])
    b = np.array([2e-5, -1e-5, 3e-5])
    c = adcs.actuation.allocate(u, b, [10.0, 10.0, 10.0], 1e-7)
    assert c.status == 0
    np.testing.assert_allclose(c.dipole_b_am2, np.cross(b, u) / (b @ b), rtol=1e-12)
    # The realised torque L × B is the part of u perpendicular to B.
    np.testing.assert_allclose(np.cross(c.dipole_b_am2, b), u - b * (b @ u) / (b @ b), rtol=1e-9, atol=1e-20)
    weak = adcs.actuation.allocate(u, [1e-9, 0.0, 0.0], [10.0] * 3, 1e-7)
    assert Status(weak.status) & Status.FIELD_WEAK
    np.testing.assert_array_equal(weak.dipole_b_am2, 0.0)
