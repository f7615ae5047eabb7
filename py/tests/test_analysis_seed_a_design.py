"""``adcs.analysis`` seed A design functions (Rust ``adcs_sim::analysis::{resonance, resonance_detect,
probabilistic, tle_history}``); the physics is validated in ``tests/tests/seed_a_*.rs``, these check the
wrappers against closed forms and the paper's counts."""

from __future__ import annotations

import numpy as np
import pytest

import adcs
from adcs import analysis


def test_table_5_counts() -> None:
    # DIGEST A.8: 19 / 7; shape only 7 / 3 (6U) and 5 / 1 (1U-3U).
    def counts(asym, cls):
        d = analysis.resonance_relations(asym, cls)
        p = np.array(d["precession"])
        return int((p == "direct").sum()), int((p == "reverse").sum())

    every = ["shape", "jxy", "jxz", "jyz", "delta_i", "yd", "zd"]
    assert counts(every, "square") == (19, 7)
    assert counts(["shape"], "three_different") == (7, 3)
    assert counts(["shape"], "square") == (5, 1)
    with pytest.raises(adcs.InputError, match="asymmetries"):
        analysis.resonance_relations(["jzz"])
    with pytest.raises(adcs.InputError, match="sat_class"):
        analysis.resonance_relations(["shape"], "6u")


def test_resonance_relations_frame() -> None:
    pd = pytest.importorskip("pandas")
    df = analysis.resonance_relations(["shape"], as_frame=True)
    assert isinstance(df, pd.DataFrame) and len(df) == 6
    assert sorted(df["k_res"][df["precession"] == "direct"]) == [-0.25, 0.0, 0.25, 0.5, 0.75]


def test_critical_spin_closed_form() -> None:
    # d = 1 (k = 0, direct): the roll resonance omega_a / sqrt(1 - Jx/Jn), omega_a^2 = c0 S q dx m / Jn.
    q = 0.03
    wa = np.sqrt(2.2 * 0.01 * q * 0.02 * analysis.M_NK / 0.025)
    p = analysis.critical_spin(0.0, "direct", 0.005, 0.025, 0.01, 0.02, q_pa=q)
    assert p == pytest.approx(wa / np.sqrt(0.8), rel=1e-14)
    assert analysis.M_NK == pytest.approx(2.856122, abs=1e-6)
    # Jx/Jn = 1.9, d = 3: negative radicand.
    assert analysis.critical_spin(1.0, "direct", 0.019, 0.01, 0.01, 0.02, q_pa=q) is None
    # From the altitude (US-1976): positive and finite at 300 km.
    p300 = analysis.critical_spin(0.0, "direct", 0.005, 0.025, 0.01, 0.02, altitude_m=300e3)
    assert p300 is not None and 0.0 < p300 < 1.0
    with pytest.raises(adcs.InputError, match="exactly one"):
        analysis.critical_spin(0.0, "direct", 0.005, 0.025, 0.01, 0.02)
    with pytest.raises(adcs.ConfigError, match="dx_m"):
        analysis.critical_spin(0.0, "direct", 0.005, 0.025, 0.01, -0.02, q_pa=q)


def test_passage_detector_on_a_step() -> None:
    # alpha oscillates at 0.5 rad/s with amplitude 0.01 rad, then 0.05 rad from t = 1000 s.
    t = np.arange(0.0, 2000.0, 0.5)
    amp = np.where(t < 1000.0, 0.01, 0.05)
    alpha = 0.02 + amp * (1 + np.sin(0.5 * t))
    d = analysis.find_resonance_passages(t, alpha, 0.1 * t, np.full_like(t, 0.3), 100.0)
    assert d["passage_t_s"].shape == (1,)
    assert 1000.0 <= d["passage_t_s"][0] <= 1100.0
    assert d["window_amplitude_rad"].shape == d["window_t_s"].shape


def test_deviation_distribution_pendulum() -> None:
    # Small-amplitude aerodynamic pendulum: max deviation = |omega_perp| / Omega; with only omega_y uniform
    # on [-w, w] the deviation is uniform on [0, w / Omega]: its mean is w / (2 Omega) (runs = 64, so the
    # sample mean has sigma = 0.036 of the top; tolerance 12 %).
    v2 = 3.986004418e14 / (6378136.3 + 300e3)
    q = 0.5 * 1e-8 * v2
    om = np.sqrt(2.2 * 0.01 * q * 0.02 / 0.025)
    w = np.radians(0.4) * om
    kw = dict(
        stabilisation="aerodynamic", inertia_kgm2=[0.005, 0.025, 0.025], edges_m=[0.3, 0.1, 0.1],
        cp_offset_b_m=[-0.02, 0.0, 0.0], density_kg_m3=1e-8, altitude_m=300e3,
        rates=[("zero", 0.0), ("uniform", w), ("zero", 0.0)], window_s=120.0, runs=64, seed=3,
    )
    d = analysis.deviation_distribution(**kw)
    s = d["samples_rad"]
    assert s.shape == (64,)
    assert np.mean(s) == pytest.approx(w / (2 * om), rel=0.12)
    assert np.all(np.diff(d["ecdf"]) >= 0) and np.all(d["lower"] <= d["upper"])
    assert np.array_equal(s, analysis.deviation_distribution(**kw)["samples_rad"])
    with pytest.raises(adcs.InputError, match="rates"):
        analysis.deviation_distribution(**{**kw, "rates": [("gauss", 1.0)] * 3})


def test_required_margin_is_on_the_grid() -> None:
    w = 1e-3
    d = analysis.required_margin(
        "aerodynamic", [0.005, 0.025, 0.025], [0.3, 0.1, 0.1], [-0.02, 0.0, 0.0], 1e-8, 300e3,
        [("zero", 0.0), ("uniform", w), ("uniform", w)], 150.0, values=[0.005, 0.01, 0.02, 0.04],
        probability=0.9, admissible_rad=np.radians(1.0), runs=32,
    )
    assert d["curves_rad"].shape == (3, 4)
    # Larger margin, smaller deviation at every level.
    assert np.all(np.diff(d["curves_rad"], axis=1) < 0)
    assert d["required"] is None or 0.005 <= d["required"] <= 0.04


def _checksum(line: str) -> str:
    s = sum(int(c) if c.isdigit() else (1 if c == "-" else 0) for c in line[:68])
    return line[:68] + str(s % 10)


def _tle(day: float, n_rev_day: float, bstar: str) -> list[str]:
    l1 = _checksum(f"1 99999U 22001A   22{day:012.8f}  .00010000  00000-0  {bstar} 0  999")
    l2 = _checksum(f"2 99999  97.4000  10.0000 0001000   0.0000   0.0000 {n_rev_day:11.8f}    1 ")
    return [l1, l2]


def test_ballistic_history_from_lines(tmp_path) -> None:
    lines = ["SAT"] + _tle(60.0, 15.77000000, "10000-3") + _tle(61.0, 15.77200000, "10000-3")
    lines += _tle(62.0, 15.77400000, "10000-3")
    d = analysis.ballistic_history(lines, 3.0, [0.3, 0.1, 0.1])
    assert d["ballistic_kg_m2"].shape == (2,)
    assert np.all(d["ballistic_kg_m2"] > 0) and np.all(d["delta_a_m"] < 0)
    # B* = 1e-4 per Earth radius: B = 1 / (12.741621 B*).
    assert d["ballistic_bstar_kg_m2"][0] == pytest.approx(1.0 / (12.741621e-4), rel=1e-12)
    assert set(d["regime"]) <= {"stabilised", "tumbling"}
    p = tmp_path / "sat.tle"
    p.write_text("\n".join(lines) + "\n")
    d2 = analysis.ballistic_history(str(p), 3.0, [0.3, 0.1, 0.1])
    assert np.array_equal(d2["ballistic_kg_m2"], d["ballistic_kg_m2"])
    bad = list(lines)
    bad[2] = bad[2][:-1] + str((int(bad[2][-1]) + 1) % 10)
    with pytest.raises(adcs.InputError, match="line 3: checksum"):
        analysis.ballistic_history(bad, 3.0, [0.3, 0.1, 0.1])
