"""``adcs.simulate`` / ``adcs.monte_carlo``: the simulator's own run, from a path, a TOML string or a dict."""

from __future__ import annotations

import json
import pathlib
import subprocess
import tomllib

import numpy as np
import pytest

import adcs

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "detumble-3u.toml"
INITIAL_RATE = (30**2 + 28**2 + 28**2) ** 0.5


# Timing fields of the summary differ from run to run; everything else must be identical.
TIMING = ("wall_s", "speed", "cpu_s", "speed_cpu", "flight_cycle_us")


def _core(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in TIMING}


def test_path_toml_and_dict_give_the_same_run() -> None:
    a = adcs.simulate(SCENARIO, duration_s=30.0)
    b = adcs.simulate(SCENARIO.read_text(), duration_s=30.0)
    with SCENARIO.open("rb") as f:
        c = adcs.simulate(tomllib.load(f), duration_s=30.0)
    assert _core(a.summary) == _core(b.summary) == _core(c.summary)
    assert abs(a.summary["initial_rate_deg_s"] - INITIAL_RATE) < 1e-9
    # 1 Hz log rate over 30 s.
    assert a.t_s.shape == (30,) and a.q_ib.shape == (30, 4) and a.omega_ib_b.shape == (30, 3)
    assert np.allclose(np.linalg.norm(a.q_ib, axis=1), 1.0, atol=1e-12)
    assert np.all(np.abs(a.dipole_b_am2) <= 0.2 * (1 + 1e-6))
    assert a.mcap is None


def test_series_are_numpy_and_can_be_skipped() -> None:
    a = adcs.simulate(SCENARIO, duration_s=30.0, seed=3)
    b = adcs.simulate(SCENARIO, duration_s=30.0, seed=3, series=False)
    # Recording the series does not change the run.
    assert _core(a.summary) == _core(b.summary)
    assert b.t_s.shape == (0,) and b.q_ib.shape == (0, 4) and b.sun_g.shape == (0, 3)
    # Arrays handed over from Rust: float64 (mode uint8), C-contiguous, one per channel, owning distinct
    # memory (a shared buffer would alias channels).
    assert a.q_ib.dtype == np.float64 and a.q_ib.flags["C_CONTIGUOUS"] and a.mode.dtype == np.uint8
    assert not np.shares_memory(a.q_ib, a.q_est_ib)
    # The log-rate clock: 1 Hz samples at t = 1, 2, ... s (the sample at the end of each second).
    np.testing.assert_array_equal(np.diff(a.t_s), 1.0)
    # |ω| at the first sample is the initial rate (30, 28, 28) deg/s to within the B-dot's action in 1 s
    # (a 0.2 A·m² dipole in ~50 µT gives ≤ 1e-5 N·m on J ≥ 0.005: ≤ 0.12 deg/s in 1 s).
    assert abs(np.degrees(np.linalg.norm(a.omega_ib_b[0])) - INITIAL_RATE) < 0.2


def test_matches_the_cli(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "run.mcap"
    r = adcs.simulate(str(SCENARIO), duration_s=20.0, seed=5, out=out)
    assert r.mcap == out and out.exists()
    cli = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "adcs-sim", "--bin", "adcs-sim", "--",
         "run", str(SCENARIO), "--duration", "20", "--seed", "5", "--no-log", "--json"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    s = json.loads(cli.stdout)
    # Same code, same seed: the same trajectory to the last bit.
    assert s["final_rate_deg_s"] == r.summary["final_rate_deg_s"]
    assert s["rod_energy_j"] == r.summary["rod_energy_j"]


def test_bad_scenarios_name_the_field() -> None:
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    d["fsw"]["rate_hzz"] = 10.0
    with pytest.raises(adcs.ScenarioError, match="rate_hzz"):
        adcs.simulate(d)
    with SCENARIO.open("rb") as f:
        d = tomllib.load(f)
    d["actuators"]["max_dipole_am2"] = [0.2, -0.2, 0.2]
    with pytest.raises(adcs.ScenarioError, match=r"actuators\.max_dipole_am2.*allowed"):
        adcs.simulate(d)
    d["actuators"]["max_dipole_am2"] = [0.2, float("nan"), 0.2]
    with pytest.raises(adcs.ScenarioError, match="non-finite"):
        adcs.simulate(d)
    with pytest.raises(adcs.ScenarioError, match="cannot read"):
        adcs.simulate("no/such/file.toml")
    with pytest.raises(TypeError):
        adcs.simulate(42)  # type: ignore[arg-type]
    assert issubclass(adcs.ScenarioError, ValueError)


def test_monte_carlo(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("pandas")
    csv = tmp_path / "mc.csv"
    s = adcs.monte_carlo(SCENARIO, 4, csv=csv, duration_s=20.0, seed=10)
    assert s.stats["runs"] == 4 and len(s.table) == 4
    lines = csv.read_text().splitlines()
    assert len(lines) == 5 and lines[0].startswith("run,seed,")
    # Deterministic per seed.
    s2 = adcs.monte_carlo(SCENARIO, 4, csv=tmp_path / "mc2.csv", duration_s=20.0, seed=10)
    assert (tmp_path / "mc2.csv").read_text() == csv.read_text()
    assert s2.stats["median_final_rate_deg_s"] == s.stats["median_final_rate_deg_s"]


def test_to_pandas_if_available() -> None:
    pd = pytest.importorskip("pandas")
    r = adcs.simulate(SCENARIO, duration_s=5.0)
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 5 and "omega_ib_b_x" in df.columns


def test_seed_b_example_writes_its_figures(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("matplotlib")
    import importlib.util

    spec = importlib.util.spec_from_file_location("sun_pointing", ROOT / "py" / "examples" / "sun_pointing.py")
    assert spec is not None and spec.loader is not None
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    r = adcs.simulate(ROOT / "scenarios" / "sun-pointing-gyrostat.toml", duration_s=12000.0)
    # CZ attitude is a unit quaternion everywhere (the frame is defined on this orbit).
    assert np.allclose(np.linalg.norm(r.q_zb, axis=1), 1.0, atol=1e-9)
    # Seed B's initial attitude: Ox2 on the Sun, so φ starts near 0.
    _, _, phi = adcs.plot.sun_deviation_angles(r.q_gb, r.sun_g)
    assert np.degrees(phi[0]) < 1.0
    paths = ex.figures_from_result(r, tmp_path)
    assert len(paths) == 4 and all(p.exists() and p.stat().st_size > 1000 for p in paths)
