"""``adcs.time`` and ``adcs.frames`` against values computed by hand or from the definitions."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest

import adcs
from adcs import frames
from adcs import time as at


def test_epoch_conversions_agree() -> None:
    # 2024-03-20T00:00Z: 8845 days after 2000-01-01, minus the 12 h of J2000 (POSIX days, no leap second).
    want = 8845 * 86400.0 - 43200.0
    assert at.epoch_utc_s(np.datetime64("2024-03-20")) == want
    assert at.epoch_utc_s(dt.date(2024, 3, 20)) == want
    assert at.epoch_utc_s(dt.datetime(2024, 3, 20, tzinfo=dt.timezone.utc)) == want
    assert at.epoch_utc_s("2024-03-20T00:00:00Z") == want
    assert at.from_calendar(2024, 3, 20) == want
    arr = at.epoch_utc_s(np.array(["2000-01-01T12:00", "2000-01-02T12:00:00.5"], dtype="datetime64[ms]"))
    assert np.array_equal(arr, [0.0, 86400.5])
    assert at.to_iso(want) == "2024-03-20T00:00:00Z"
    assert at.to_datetime(0.0) == at.J2000_UTC
    assert at.to_datetime64(want) == np.datetime64("2024-03-20T00:00:00", "ns")
    assert at.tai_minus_utc_s("2016-12-31T23:59:59Z") == 36 and at.tai_minus_utc_s("2017-01-01") == 37
    with pytest.raises(adcs.InputError, match="`epoch`"):
        at.epoch_utc_s(object())
    with pytest.raises(adcs.InputError, match="`day`"):
        at.from_calendar(2023, 2, 29)


def test_igrf_accepts_a_datetime64_epoch() -> None:
    r = [6_878_137.0, 0.0, 0.0]
    b_num = adcs.models.igrf_field_ecef(at.epoch_utc_s("2024-03-20"), r)
    b_dt = adcs.models.igrf_field_ecef(np.datetime64("2024-03-20"), r)
    assert np.array_equal(b_num, b_dt)


def test_geodetic_round_trip_and_known_points() -> None:
    # WGS-84: equator a = 6378137 m; pole b = a (1 − f) = 6356752.314245 m.
    assert np.allclose(frames.ecef_from_geodetic(0.0, 90.0, 0.0), [0.0, 6378137.0, 0.0], atol=1e-8)
    assert np.allclose(frames.ecef_from_geodetic(90.0, 0.0, 0.0), [0.0, 0.0, 6356752.314245], atol=1e-5)
    rng = np.random.default_rng(2)
    lat, lon, h = rng.uniform(-89, 89, 50), rng.uniform(-179, 179, 50), rng.uniform(0, 2e6, 50)
    r = frames.ecef_from_geodetic(lat, lon, h)
    la, lo, hh = frames.geodetic_from_ecef(r)
    assert np.allclose(la, lat, atol=1e-9) and np.allclose(lo, lon, atol=1e-9) and np.allclose(hh, h, atol=1e-5)


def test_eci_ecef_is_a_rotation_about_the_pole_at_sidereal_rate() -> None:
    t = at.epoch_utc_s("2024-03-20T12:00:00Z")
    m = frames.dcm_ecef_from_eci(np.array([t, t + 3600.0]))
    assert m.shape == (2, 3, 3) and np.allclose(m @ m.transpose(0, 2, 1), np.eye(3), atol=1e-14)
    d = m[1] @ m[0].T  # one hour of Earth rotation: the frame rotation R3(ω⊕·3600 s), [0, 1] = +sin
    ang = np.arctan2(d[0, 1], d[0, 0])
    # ω⊕ (IERS, sidereal incl. precession); nutation changes the rate by < 1e-7 relative.
    assert ang == pytest.approx(7.2921158553e-5 * 3600.0, rel=1e-6)
    r_i = np.array([7e6, 1e6, 2e6])
    assert np.allclose(frames.ecef_to_eci(frames.eci_to_ecef(r_i, t), t), r_i, atol=1e-8)


def test_lvlh_and_ned_axes() -> None:
    r = np.array([7e6, 0.0, 0.0])
    v = np.array([0.0, 7.5e3, 0.0])
    m = frames.dcm_eci_from_lvlh(r, v)
    assert np.allclose(m, [[0, 0, -1], [1, 0, 0], [0, -1, 0]], atol=1e-15)  # x along-track, z nadir
    q = frames.q_i_lvlh(r, v)
    assert np.allclose(adcs.dcm.from_quat(q), m, atol=1e-12)
    ned = frames.dcm_ecef_from_ned(45.0, 0.0)
    up = frames.ecef_from_geodetic(45.0, 0.0, 1.0) - frames.ecef_from_geodetic(45.0, 0.0, 0.0)
    assert np.allclose(-ned[:, 2], up, atol=1e-6)  # down is minus the ellipsoid normal
