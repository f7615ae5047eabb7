"""Models (`adcs.models`) against the committed reference files of the validation package:
tests/data/igrf_ppigrf.csv (IGRF-14 from ppigrf 2.1.0, scripts/gen_igrf_reference.py) and
tests/data/sun_astropy.csv (astropy get_sun, GCRS unit vectors), with the vectorised call over all rows at
once, plus broadcasting and bad input."""

import csv
from datetime import datetime
from pathlib import Path

import numpy as np
import pytest

import adcs
from adcs.models import igrf_field_ecef, sun_distance_m, sun_j2000

DATA = Path(__file__).resolve().parents[2] / "tests" / "data"
J2000_UTC = datetime(2000, 1, 1, 12, 0, 0)


def rows(name):
    with open(DATA / name) as f:
        lines = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(lines))


def epoch_s(r):
    d = datetime(*(int(r[k]) for k in ("year", "month", "day", "hour", "minute", "second")))
    # UTC seconds since J2000 without leap seconds (the Epoch's civil-time count). A leap-second
    # difference (≤ 5 s between 2000 and 2030) would move the field by < 1e-5 nT and the Sun by < 1e-4°,
    # far below both tolerances.
    return (d - J2000_UTC).total_seconds()


def test_igrf_matches_ppigrf_reference():
    ref = rows("igrf_ppigrf.csv")
    assert len(ref) >= 50
    t = np.array([epoch_s(r) for r in ref])
    rr = np.array([float(r["r_km"]) * 1e3 for r in ref])
    th = np.radians([float(r["colat_deg"]) for r in ref])
    ph = np.radians([float(r["lon_deg"]) for r in ref])
    st, ct, sp, cp = np.sin(th), np.cos(th), np.sin(ph), np.cos(ph)
    pos = np.stack([rr * st * cp, rr * st * sp, rr * ct], axis=1)
    b = igrf_field_ecef(t, pos)  # (N, 3) tesla, one vectorised call
    assert b.shape == (len(ref), 3)
    # Project on the geocentric unit vectors r̂, θ̂ (south), φ̂ (east) and compare with ppigrf's
    # (B_r, B_θ, B_φ). Tolerance 5e-3 nT per component, 20x tighter than the issue-4 tolerance (0.1 nT) of
    # the Rust validation test for the same file (tests/tests/models_val_igrf.rs): observed 6.6e-4 nT
    # (source of the residual not investigated); the CSV prints 1e-6 nT.
    r_hat = np.stack([st * cp, st * sp, ct], axis=1)
    t_hat = np.stack([ct * cp, ct * sp, -st], axis=1)
    p_hat = np.stack([-sp, cp, np.zeros_like(sp)], axis=1)
    got = np.stack([(b * u).sum(axis=1) for u in (r_hat, t_hat, p_hat)], axis=1) * 1e9
    want = np.array([[float(r[k]) for k in ("b_r_nt", "b_theta_nt", "b_phi_nt")] for r in ref])
    err = np.abs(got - want).max()
    assert err < 5e-3, f"max IGRF error {err} nT"


def test_igrf_broadcasts_and_lower_degree():
    t = 7.5e8
    p = np.array([[6.9e6, 0.0, 0.0], [0.0, 6.9e6, 0.0], [0.0, 0.0, 6.9e6]])
    b = igrf_field_ecef(t, p)
    assert b.shape == (3, 3)
    assert np.array_equal(b[1], igrf_field_ecef(t, p[1]))
    assert igrf_field_ecef(np.full(3, t), p).shape == (3, 3)
    # Degree 1 is the centred dipole: at the pole |B| = 2 g10 (a/r)³ with |g10| ≈ 29.4e-6 T at 2024,
    # and the higher degrees change the field by several µT, so degree 1 and 13 must differ.
    b1 = igrf_field_ecef(t, p[2], degree=1)
    assert abs(np.linalg.norm(b1) - 2 * 29.4e-6 * (6371.2e3 / 6.9e6) ** 3) < 0.5e-6
    assert np.linalg.norm(b1 - b[2]) > 1e-6


def test_sun_matches_astropy_reference():
    ref = rows("sun_astropy.csv")
    t = np.array([epoch_s(r) for r in ref])
    u = sun_j2000(t)
    assert u.shape == (len(ref), 3)
    want = np.array([[float(r[k]) for k in ("gcrs_x", "gcrs_y", "gcrs_z")] for r in ref])
    # 0.01° per issue 4 (the Rust test models_val_sun.rs for the same file; observed 0.0094°, the
    # truncated Meeus series); J2000 and GCRS differ by the 23 mas frame bias, negligible here.
    ang = np.degrees(np.arccos(np.clip((u * want).sum(axis=1), -1, 1)))
    assert ang.max() < 0.01, ang.max()
    assert np.allclose(np.linalg.norm(u, axis=1), 1.0, atol=1e-12)
    d = sun_distance_m(t)
    want_d = np.array([float(r["distance_m"]) for r in ref])
    # Distance within 1e-4 relative (Meeus' R is good to ~1e-5 AU), as in the Rust test.
    assert np.abs(d / want_d - 1).max() < 1e-4
    assert isinstance(sun_distance_m(float(t[0])), float)
    assert sun_j2000(float(t[0])).shape == (3,)


def test_models_bad_input():
    with pytest.raises(adcs.InputError, match="r_ecef_m"):
        igrf_field_ecef(0.0, [1.0, 2.0])
    with pytest.raises(adcs.InputError, match="epoch_utc_s"):
        igrf_field_ecef(np.nan, [7e6, 0, 0])
    with pytest.raises(adcs.InputError, match="degree"):
        igrf_field_ecef(0.0, [7e6, 0, 0], degree=14)
    with pytest.raises(adcs.InputError, match="minimum radius"):
        igrf_field_ecef(0.0, [1.0, 0, 0])
    with pytest.raises(adcs.InputError, match="IGRF table"):
        igrf_field_ecef(40 * 365.25 * 86400.0, [7e6, 0, 0])
    with pytest.raises(adcs.InputError, match="broadcast"):
        igrf_field_ecef(np.zeros(2), np.full((3, 3), 7e6))
    with pytest.raises(adcs.InputError, match="epoch_utc_s"):
        sun_j2000([0.0, np.inf])
    with pytest.raises(adcs.InputError, match="epoch"):
        sun_j2000(1e12)
