"""The flight parameter table from Python: defaults, ranged patches, the CRC-protected image, validation."""

import pytest

import adcs
from adcs.params import ParamTable, info


def test_defaults_and_metadata():
    t = ParamTable()
    df = info()
    assert len(df) == len(t) == len(t.values)
    assert list(df.index) == list(range(len(t)))
    # The default table is the documented defaults, and its cycle period is seed A's 10 Hz.
    assert (df["default"].to_numpy() == t.values).all()
    assert t["cycle_dt_s"] == 0.1
    assert df.loc[0, "unit"] == "s"
    t.validate("f32")
    t.validate("f64")


def test_refused_patch_names_id_value_and_range():
    t = ParamTable()
    with pytest.raises(adcs.InputError, match=r"parameter 1 `igrf_degree` = 14 is not in \[1, 13\]"):
        t.set("igrf_degree", 14)
    assert t == ParamTable()
    with pytest.raises(adcs.InputError, match="no parameter is named"):
        t.set("igrf", 8)
    t.set("detumble_enter_rad_s", 0.01)  # in range, but below the exit rate
    with pytest.raises(adcs.ConfigError):
        t.validate()


def test_image_round_trip_and_crc():
    t = ParamTable()
    t.set(1, 8)
    data = t.to_bytes()
    assert data[:4] == b"ADPT"
    assert ParamTable.from_bytes(data) == t
    bad = bytearray(data)
    bad[20] ^= 1
    with pytest.raises(adcs.InputError, match="CRC"):
        ParamTable.from_bytes(bytes(bad))
