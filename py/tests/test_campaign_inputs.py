"""``adcs.monte_carlo`` and the campaign helpers against hostile inputs: output paths that are links or
devices, two outputs on one file, a resume from a changed scenario, junk files to resume, arguments past
their limits, plots of odd tables, and a second signal while the outputs are closed."""

from __future__ import annotations

import os
import pathlib
import signal
import tomllib

import pytest

import adcs
from adcs import campaign

pd = pytest.importorskip("pandas")

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "detumble-3u.toml"
KW = dict(seed=3, duration_s=60.0, threads=1)


def test_a_linked_csv_is_written_through_the_link(tmp_path: pathlib.Path) -> None:
    (tmp_path / "real").mkdir()
    link = tmp_path / "link.csv"
    link.symlink_to("real/t.csv")
    adcs.monte_carlo(SCENARIO, 2, csv=link, **KW)  # type: ignore[arg-type]
    assert link.is_symlink()
    assert len(adcs.read_campaign(tmp_path / "real" / "t.csv")) == 2


def test_a_pipe_as_output_is_refused_and_left_a_pipe(tmp_path: pathlib.Path) -> None:
    fifo = tmp_path / "p.csv"
    os.mkfifo(fifo)
    with pytest.raises(adcs.InputError, match="csv = .*not a regular file"):
        adcs.monte_carlo(SCENARIO, 2, csv=fifo, **KW)  # type: ignore[arg-type]
    assert fifo.is_fifo()


def test_csv_and_parquet_on_one_file_are_refused(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("pyarrow")
    with pytest.raises(adcs.InputError, match="parquet = .*the same file as csv"):
        adcs.monte_carlo(SCENARIO, 2, csv=tmp_path / "x", parquet=tmp_path / "x", **KW)  # type: ignore[arg-type]
    assert not (tmp_path / "x").exists()


def test_resume_refuses_a_table_of_a_changed_setting_nothing_draws(tmp_path: pathlib.Path) -> None:
    csv = tmp_path / "c.csv"
    adcs.monte_carlo(SCENARIO, 2, csv=csv, **KW)  # type: ignore[arg-type]
    before = csv.read_bytes()
    weak = tomllib.loads(SCENARIO.read_text())
    weak["actuators"]["max_dipole_am2"] = [0.01, 0.01, 0.01]
    with pytest.raises(adcs.InputError, match="scenario_fp = "):
        adcs.monte_carlo(weak, 4, csv=csv, resume=True, **KW)  # type: ignore[arg-type]
    assert csv.read_bytes() == before


def test_junk_files_to_resume_name_their_argument(tmp_path: pathlib.Path) -> None:
    junk = tmp_path / "j.csv"
    junk.write_bytes(b"\xff\xfe\x00garbage\n")
    with pytest.raises(adcs.InputError, match="not a UTF-8 text file"):
        adcs.monte_carlo(SCENARIO, 2, csv=junk, resume=True, **KW)  # type: ignore[arg-type]
    pytest.importorskip("pyarrow")
    pq = tmp_path / "j.parquet"
    pq.write_bytes(b"not parquet at all")
    with pytest.raises(adcs.InputError, match="parquet = .*not a readable Parquet file"):
        adcs.monte_carlo(SCENARIO, 2, parquet=pq, resume=True, **KW)  # type: ignore[arg-type]


def test_arguments_past_their_limits() -> None:
    with pytest.raises(adcs.InputError, match=r"duration_s = 1000000000: allowed \(0, 1e8\] s"):
        adcs.monte_carlo(SCENARIO, 2, duration_s=1e9)
    with pytest.raises(adcs.InputError, match="duration_s"):
        adcs.simulate(SCENARIO, duration_s=1.5e8, series=False)
    with pytest.raises(TypeError, match="executor must be"):
        adcs.monte_carlo(SCENARIO, 2, executor=object(), duration_s=60.0)


def censored(n: int) -> "pd.DataFrame":
    nan = float("nan")
    return pd.DataFrame(
        {
            "run": range(n),
            "time_to_1deg_s": [nan] * n,
            "orbits_to_1deg": [nan] * n,
            "simulated_s": [100.0] * n,
            "final_rate_deg_s": [5.0] * n,
        }
    )


def test_statistics_arguments_and_exact_wilson_bounds() -> None:
    t = censored(7)
    # 0 of 7 detumbled: the closed-form lower bound is exactly 0 (rounding had left 2.8e-17).
    assert campaign.campaign_stats(t)["detumbled_ci95"][0] == 0.0  # type: ignore[index]
    for bad in (-1, 3):
        with pytest.raises(adcs.InputError, match=f"requested = {bad}: allowed 7 to"):
            campaign.campaign_stats(t, requested=bad)
    with pytest.raises(adcs.InputError, match="orbits = .*allowed a finite number of orbits > 0"):
        campaign.detumble_probability(t, 2**1100, orbit_period_s=5668.0)
    with pytest.raises(adcs.InputError, match=r"allowed: at most 0.01764\d* orbits") as e:
        campaign.detumble_probability(t, 1e300, orbit_period_s=5668.0)
    assert len(str(e.value)) < 300


def test_plots_refuse_what_they_cannot_draw(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("matplotlib")
    from adcs import plot

    t = censored(3)
    for p in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="orbit_period_s"):
            plot.detumble_cdf(t, orbit_period_s=p)
    t["mag_failure"] = ["frozen", "", "dead"]
    with pytest.raises(ValueError, match="`mag_failure` is not a numeric column"):
        plot.campaign_scatter(t, "mag_failure")
    with pytest.raises(ValueError, match="`failed_rods` is not a column"):
        plot.failure_table(t)
    real = adcs.monte_carlo(SCENARIO, 1, **KW).table  # type: ignore[arg-type]
    empty, _ = plot.failure_table(real.iloc[0:0])
    assert list(empty.columns)[:4] == ["failed_rods", "mag_failure", "gyro_failure", "runs"]
    assert len(empty) == 0


def test_a_signal_while_the_outputs_close_is_held_until_they_are_whole() -> None:
    # The second Ctrl-C of an impatient user: held while the files close, raised after.
    # Python's own handler, whatever the shell that started the tests left (a background job ignores it).
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        closed = []
        with pytest.raises(KeyboardInterrupt):
            with campaign._SignalsDeferred():
                os.kill(os.getpid(), signal.SIGINT)
                closed.append(True)  # reached: the signal did not interrupt the block
        assert closed == [True]
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, old)
