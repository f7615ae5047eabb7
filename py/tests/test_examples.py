"""The examples run: sun_pointing.py --synthetic writes seed B's four PNGs; without a simulator in the
build it exits 2 with a message instead of a traceback."""

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("matplotlib")
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_sun_pointing_synthetic(tmp_path):
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "sun_pointing.py"), "--synthetic", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == [
        "seed_b_fig1_gamma_delta_beta.png",
        "seed_b_fig2_alpha1_alpha2_phi.png",
        "seed_b_fig3_omega.png",
        "seed_b_fig4_dipole.png",
    ]


def test_sun_pointing_without_simulator(tmp_path):
    import adcs

    if hasattr(adcs, "simulate"):
        pytest.skip("simulator present")
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "sun_pointing.py"), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "adcs.simulate" in r.stderr and "Traceback" not in r.stderr


def test_sun_pointing_runs_with_its_defaults(tmp_path):
    # The default scenario is the shipped `sun-pointing-gyrostat`, found by name (no file needed).
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "sun_pointing.py"), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert len(list(tmp_path.glob("*.png"))) == 4


def test_analysis_session_runs(tmp_path):
    pytest.importorskip("pandas")
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / "analysis_session.py"), "--out", str(tmp_path), "--duration-s", "300"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.glob("*.png")) == ["session_body_rates.png", "session_summary.png"]
    assert "max_dipole_am2" in r.stdout
