"""``adcs.monte_carlo``: the campaign table, censored statistics checked by hand, exact replay of a run,
identical rows on any thread count or executor, retries, resume and interruption (docs/monte-carlo.md)."""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import pathlib
import signal
import subprocess
import sys
import time
import tomllib

import numpy as np
import pytest

import adcs

pd = pytest.importorskip("pandas")

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "detumble-3u.toml"


def mixed() -> dict:
    """detumble-3u with initial rates around 1°/s: in 200 s some runs detumble, some never do."""
    d = tomllib.loads(SCENARIO.read_text())
    d["initial"]["omega_ib_b_deg_s"] = [0.6, 0.0, 0.0]
    d["dispersions"]["initial_rate_sigma_deg_s"] = 0.5
    return d


def failures() -> dict:
    d = tomllib.loads(SCENARIO.read_text())
    d["dispersions"]["rod_failure_probability"] = 0.3
    d["dispersions"]["sensor_failure_probability"] = 0.3
    return d


def test_censored_statistics_match_a_hand_computation() -> None:
    c = adcs.monte_carlo(mixed(), 20, seed=3, duration_s=200.0)
    t = c.table["time_to_1deg_s"].to_numpy()
    n, k = len(t), int(np.isfinite(t).sum())
    assert n == 20 and 0 < k < n, f"the campaign mixes detumbled and censored runs: {k} of {n}"
    # By hand: all runs last 200 s, so a censored run took at least 200 s: sort with those as +inf; the
    # median is the ceil(0.5 n)-th = 10th value, p95 the ceil(0.95 n)-th = 19th; "at least 200 s" when that
    # value is a censored run.
    s = np.sort(np.where(np.isfinite(t), t, np.inf))

    def want(i: int) -> dict:
        v = s[i - 1]
        return {"kind": "at", "s": v} if np.isfinite(v) else {"kind": "at_least", "s": 200.0}

    st = c.stats
    assert st["median_time_to_1deg_s"] == want(10)
    assert st["p95_time_to_1deg_s"] == want(19)
    assert st["detumbled"] == k and st["fraction_detumbled"] == k / n
    # Wilson 95 % by its closed form.
    z, p = 1.959963984540054, k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    lo, hi = st["detumbled_ci95"]  # type: ignore[misc]
    assert abs(lo - (centre - half)) < 1e-12 and abs(hi - (centre + half)) < 1e-12
    assert st["median_final_rate_deg_s"] == float(np.median(c.table["final_rate_deg_s"]))


def test_the_statistics_of_no_run_are_none_never_nan() -> None:
    empty = adcs.monte_carlo(mixed(), 1, duration_s=1.0).table.iloc[:0]
    st = adcs.campaign.campaign_stats(empty, requested=4)
    assert st["runs"] == 0 and st["requested"] == 4
    for key in ("median_time_to_1deg_s", "p95_time_to_1deg_s", "median_final_rate_deg_s", "detumbled_ci95"):
        assert st[key] is None, key  # type: ignore[literal-required]


def test_bad_arguments_fail_before_the_first_run(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "mc.csv"
    for runs in (0, -3, adcs.campaign.MAX_RUNS + 1):
        with pytest.raises(adcs.InputError, match=r"runs = .*allowed 1 to 100000"):
            adcs.monte_carlo(SCENARIO, runs, csv=out)
    with pytest.raises(TypeError, match="runs must be an integer"):
        adcs.monte_carlo(SCENARIO, 2.5, csv=out)  # type: ignore[arg-type]
    for d in (float("nan"), float("inf"), -5.0, 0.0):
        with pytest.raises(adcs.InputError, match="duration_s"):
            adcs.monte_carlo(SCENARIO, 2, duration_s=d, csv=out)
    with pytest.raises(adcs.InputError, match="csv = .*cannot be written"):
        adcs.monte_carlo(SCENARIO, 2, csv="/proc/no/such.csv")
    with pytest.raises(adcs.InputError, match="is a directory"):
        adcs.monte_carlo(SCENARIO, 2, csv=tmp_path)
    with pytest.raises(adcs.InputError, match="seed = -1"):
        adcs.monte_carlo(SCENARIO, 2, seed=-1, csv=out)
    assert not out.exists()


def test_one_row_per_run_with_every_draw_and_outcome() -> None:
    c = adcs.monte_carlo(failures(), 6, seed=21, duration_s=600.0)
    df = c.table
    assert list(df["run"]) == list(range(6)) and list(df["seed"]) == list(range(21, 27))
    names = [n for n, _ in adcs._adcs.campaign_columns()]
    assert list(df.columns) == names
    # Draws: the initial rate's norm is the run's initial rate; the drawn attitude is a unit quaternion.
    w0 = df[["omega0_x_deg_s", "omega0_y_deg_s", "omega0_z_deg_s"]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(w0, axis=1), df["initial_rate_deg_s"], rtol=1e-12)
    q0 = df[["q0_ib_w", "q0_ib_x", "q0_ib_y", "q0_ib_z"]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(q0, axis=1), 1.0, rtol=1e-14)
    # Mode times add up to the simulated time.
    modes = df[[f"time_{m}_s" for m in ("safe", "detumble", "sun_acquisition", "sun_pointing", "target_tracking")]]
    np.testing.assert_allclose(modes.sum(axis=1), df["simulated_s"], rtol=1e-12)
    # A failure time exists exactly when something failed.
    assert ((df["failed_rods"] != "") == df["rod_failure_time_s"].notna()).all()
    assert ((df["mag_failure"] != "") == df["mag_failure_time_s"].notna()).all()


def test_simulate_mc_run_replays_the_campaigns_row_with_its_series() -> None:
    sc = failures()
    c = adcs.monte_carlo(sc, 4, seed=8, duration_s=300.0)
    for i in (1, 3):
        r = adcs.simulate(sc, mc_run=(8, i), duration_s=300.0)
        row = c.table.iloc[i]
        s = r.summary
        assert s["initial_rate_deg_s"] == row["initial_rate_deg_s"]
        assert s["final_rate_deg_s"] == row["final_rate_deg_s"]
        assert s["rod_energy_j"] == row["rod_energy_j"]
        assert s["knowledge_error_rms_deg"] == row["knowledge_error_rms_deg"]
        assert (s["time_to_1deg_s"] is None) == math.isnan(row["time_to_1deg_s"])
        assert s["final_mode"] == row["final_mode"]
        # The time series starts at the drawn rate.
        w0 = np.degrees(r.omega_ib_b[0])
        drawn = row[["omega0_x_deg_s", "omega0_y_deg_s", "omega0_z_deg_s"]].to_numpy(dtype=np.float64)
        np.testing.assert_allclose(w0, drawn, rtol=1e-12)
    # The scenario's own seed is not the campaign's run (the bug a replay argument fixes).
    plain = adcs.simulate(sc, seed=9, duration_s=300.0)
    assert plain.summary["initial_rate_deg_s"] != c.table.iloc[1]["initial_rate_deg_s"]
    with pytest.raises(adcs.InputError, match="seed and mc_run"):
        adcs.simulate(sc, seed=8, mc_run=(8, 1), duration_s=10.0)


def test_rows_are_identical_on_one_thread_n_threads_and_an_executor() -> None:
    sc, kw = failures(), dict(seed=5, duration_s=400.0)
    one = adcs.monte_carlo(sc, 7, threads=1, **kw).table  # type: ignore[arg-type]
    two = adcs.monte_carlo(sc, 7, threads=2, **kw).table  # type: ignore[arg-type]
    with cf.ThreadPoolExecutor(3) as ex:
        pool = adcs.monte_carlo(sc, 7, executor=ex, batch_size=2, **kw).table  # type: ignore[arg-type]
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    pd.testing.assert_frame_equal(one, pool, check_exact=True)


class FlakyExecutor(cf.ThreadPoolExecutor):
    """Fails the first task submitted (a worker that died), then behaves."""

    def __init__(self) -> None:
        super().__init__(2)
        self.failed = False

    def submit(self, fn, /, *args, **kwargs):  # type: ignore[no-untyped-def,override]
        if not self.failed:
            self.failed = True

            def boom(*a: object, **k: object) -> None:
                raise RuntimeError("worker lost")

            return super().submit(boom, *args, **kwargs)
        return super().submit(fn, *args, **kwargs)


def test_a_failed_task_costs_a_retry_not_a_result() -> None:
    sc, kw = mixed(), dict(seed=2, duration_s=100.0)
    ref = adcs.monte_carlo(sc, 5, **kw).table  # type: ignore[arg-type]
    with FlakyExecutor() as ex:
        c = adcs.monte_carlo(sc, 5, executor=ex, batch_size=2, **kw)  # type: ignore[arg-type]
    assert c.retries == 1
    pd.testing.assert_frame_equal(ref, c.table, check_exact=True)
    with FlakyExecutor() as ex, pytest.raises(RuntimeError, match="worker lost"):
        adcs.monte_carlo(sc, 5, executor=ex, batch_size=2, retries=0, **kw)  # type: ignore[arg-type]


def test_resume_runs_only_the_missing_runs_and_gives_the_uninterrupted_table(tmp_path: pathlib.Path) -> None:
    sc, kw = mixed(), dict(seed=4, duration_s=120.0)
    full_csv, full_pq = tmp_path / "full.csv", tmp_path / "full.parquet"
    full = adcs.monte_carlo(sc, 6, csv=full_csv, parquet=full_pq, **kw)  # type: ignore[arg-type]
    lines = full_csv.read_text().splitlines()
    assert len(lines) == 7
    # An interrupted CSV: header, runs 4 and 1 in completion order, half a line.
    cut = tmp_path / "cut.csv"
    cut.write_text(lines[0] + "\n" + lines[5] + "\n" + lines[2] + "\n" + lines[3][:25])
    c = adcs.monte_carlo(sc, 6, csv=cut, resume=True, **kw)  # type: ignore[arg-type]
    assert c.resumed == 2
    assert cut.read_text() == full_csv.read_text()
    pd.testing.assert_frame_equal(c.table, full.table, check_exact=True)
    # The same from a Parquet file holding some runs.
    pq_cut = tmp_path / "cut.parquet"
    full.table.iloc[[0, 3]].to_parquet(pq_cut)
    c = adcs.monte_carlo(sc, 6, parquet=pq_cut, resume=True, **kw)  # type: ignore[arg-type]
    assert c.resumed == 2
    pd.testing.assert_frame_equal(pd.read_parquet(pq_cut), full.table, check_exact=True)
    pd.testing.assert_frame_equal(pd.read_parquet(full_pq), full.table, check_exact=True)
    # Another campaign's table is refused before any run, naming what differs.
    with pytest.raises(adcs.InputError, match="not this campaign's"):
        adcs.monte_carlo(sc, 6, csv=cut, resume=True, seed=5, duration_s=120.0)
    assert cut.read_text() == full_csv.read_text()


SCRIPT = """
import signal, sys, adcs, tomllib, pathlib
# A shell starting the suite in the background may have set SIGINT to "ignore"; Ctrl-C is Python's default.
signal.signal(signal.SIGINT, signal.default_int_handler)
d = tomllib.loads(pathlib.Path(sys.argv[1]).read_text())
adcs.monte_carlo(d, 400, seed=1, duration_s=3000.0, csv=sys.argv[2], parquet=sys.argv[3], batch_size=1, threads=2)
"""


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupted_campaign_leaves_readable_files_with_every_completed_run(
    tmp_path: pathlib.Path, sig: signal.Signals
) -> None:
    csv, pq = tmp_path / "mc.csv", tmp_path / "mc.parquet"
    p = subprocess.Popen([sys.executable, "-c", SCRIPT, str(SCENARIO), str(csv), str(pq)], stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while not (csv.exists() and len(csv.read_text().splitlines()) >= 3):
            assert p.poll() is None, p.stderr.read() if p.stderr else ""
            assert time.monotonic() < deadline, "no run completed in 120 s"
            time.sleep(0.05)
        p.send_signal(sig)
        _, err = p.communicate(timeout=120)
    finally:
        p.kill()
    assert p.returncode != 0 and b"KeyboardInterrupt" in err
    table = adcs.read_campaign(csv)
    assert 2 <= len(table) < 400 and list(table["run"]) == sorted(table["run"])
    pd.testing.assert_frame_equal(pd.read_parquet(pq), table, check_exact=True)
    # Its rows are those of an uninterrupted campaign (runs are dispatched in index order, so the first
    # ones are among the completed).
    head = table[table["run"] < 2].reset_index(drop=True)
    assert len(head) >= 1
    ref = adcs.monte_carlo(tomllib.loads(SCENARIO.read_text()), 2, seed=1, duration_s=3000.0).table
    pd.testing.assert_frame_equal(head, ref[ref["run"].isin(head["run"])].reset_index(drop=True), check_exact=True)


def test_campaign_plots(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("matplotlib")
    from adcs import plot

    c = adcs.monte_carlo(mixed(), 10, seed=3, duration_s=200.0)
    plot.detumble_cdf(c.table, tmp_path / "cdf.png")
    plot.campaign_scatter(c.table, "initial_rate_deg_s", path=tmp_path / "scatter.png")
    ft, _ = plot.failure_table(adcs.monte_carlo(failures(), 6, seed=1, duration_s=300.0).table, tmp_path / "f.png")
    assert ft["runs"].sum() == 6
    for name in ("cdf.png", "scatter.png", "f.png"):
        assert (tmp_path / name).stat().st_size > 5000
    with pytest.raises(ValueError, match="not a column"):
        plot.campaign_scatter(c.table, "no_such_input")


def test_probability_of_detumbling_within_n_orbits_by_hand() -> None:
    c = adcs.monte_carlo(mixed(), 20, seed=3, duration_s=200.0)
    t = c.table
    period = float((t["time_to_1deg_s"] / t["orbits_to_1deg"]).dropna().iloc[0])
    # detumble-3u's orbit (about 94 min): orbits_to_1deg is time over the period.
    assert 5000.0 < period < 6000.0
    limit_orbits = 150.0 / period
    got = adcs.campaign.detumble_probability(t, limit_orbits)
    # By hand: the runs whose time to 1°/s is at most 150 s; Wilson 95 % in closed form.
    k = int((t["time_to_1deg_s"] <= 150.0 + 1e-9).sum())
    n = len(t)
    assert got["n"] == n and got["k"] == k and got["p"] == k / n and 0 < k < n
    z, p = 1.959963984540054, k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    assert abs(got["ci95"][0] - (centre - half)) < 1e-12 and abs(got["ci95"][1] - (centre + half)) < 1e-12
    # Within the whole run: the campaign's own fraction detumbled.
    whole = adcs.campaign.detumble_probability(t, 200.0 / period)
    assert whole["k"] == c.stats["detumbled"]
    # Beyond the simulated time a censored run cannot tell: refused, naming the argument.
    with pytest.raises(adcs.InputError, match=r"orbits = .*simulated for less than"):
        adcs.campaign.detumble_probability(t, 1.0)
    with pytest.raises(adcs.InputError, match="orbits"):
        adcs.campaign.detumble_probability(t, -1.0)


def test_mcap_logs_for_the_runs_a_predicate_selects(tmp_path: pathlib.Path) -> None:
    mcap = pytest.importorskip("mcap.reader")
    sc = failures()
    c = adcs.monte_carlo(sc, 6, seed=5, duration_s=100.0, mcap_dir=tmp_path / "logs",
                         mcap_where=lambda r: r["failed_rods"] != "" or r["mag_failure"] != "")
    want = [int(r.run) for r in c.table.itertuples() if r.failed_rods != "" or r.mag_failure != ""]
    assert 0 < len(want) < 6, c.table[["failed_rods", "mag_failure"]]
    assert sorted(c.logs) == want
    for k, path in c.logs.items():
        assert path == tmp_path / "logs" / f"run_{k}.mcap"
        with open(path, "rb") as f:
            summary = mcap.make_reader(f).get_summary()
        assert summary is not None and summary.statistics.message_count > 0
    with pytest.raises(adcs.InputError, match="mcap_dir"):
        adcs.monte_carlo(sc, 2, duration_s=10.0, mcap_where=lambda r: True)
