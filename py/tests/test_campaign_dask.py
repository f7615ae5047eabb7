"""``adcs.monte_carlo`` on a Dask ``LocalCluster`` of 2 worker processes (started here, shut down after): the
same rows as a local run, and a worker killed mid-campaign costs a retry, not a result."""

from __future__ import annotations

import os
import pathlib
import signal
import threading
import time
import tomllib
from typing import Any, Iterator

import pytest

import adcs

pd = pytest.importorskip("pandas")
# scripts/py-test.sh installs the `dask` extra; a bare `pytest` without it skips this module.
distributed = pytest.importorskip("distributed")

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "detumble-3u.toml"


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    # One cluster for the module: its start is the cost of these tests.
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
    )
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def failures() -> dict:
    d = tomllib.loads(SCENARIO.read_text())
    d["dispersions"]["rod_failure_probability"] = 0.3
    d["dispersions"]["sensor_failure_probability"] = 0.3
    return d


def test_dask_rows_equal_the_local_rows(client: Any) -> None:
    sc, kw = failures(), dict(seed=11, duration_s=400.0)
    local = adcs.monte_carlo(sc, 8, threads=1, **kw).table  # type: ignore[arg-type]
    dask = adcs.monte_carlo(sc, 8, executor=client, batch_size=3, **kw).table  # type: ignore[arg-type]
    pd.testing.assert_frame_equal(local, dask, check_exact=True)


def test_the_failure_campaign_example_runs_on_the_cluster(client: Any, tmp_path: pathlib.Path) -> None:
    # py/examples/campaign_dask.py, shortened, on this module's cluster: it writes the table, the report and
    # the three plots, and the report counts every run.
    pytest.importorskip("matplotlib")
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, str(ROOT / "py" / "examples" / "campaign_dask.py"), "--runs", "6", "--duration", "300",
         "--scheduler", client.scheduler.address, "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=300,
    )
    assert r.returncode == 0, r.stderr
    report = (tmp_path / "report.txt").read_text()
    assert report.splitlines()[0] == "runs 6 of 6 (resumed 0, retried tasks 0)", report
    assert report in r.stdout
    for name in ("campaign.csv", "detumble_cdf.png", "rate_scatter.png", "failure_table.png", "failure_table.csv"):
        assert (tmp_path / name).stat().st_size > 0, name
    assert len(pd.read_csv(tmp_path / "campaign.csv")) == 6


def test_a_killed_worker_costs_a_retry_not_a_result(client: Any, tmp_path: pathlib.Path) -> None:
    sc, kw = failures(), dict(seed=12, duration_s=2000.0)
    csv = tmp_path / "mc.csv"
    out: dict = {}

    def campaign() -> None:
        try:
            out["c"] = adcs.monte_carlo(sc, 10, executor=client, batch_size=1, csv=csv, **kw)  # type: ignore[arg-type]
        except BaseException as e:  # reported below
            out["e"] = e

    th = threading.Thread(target=campaign)
    th.start()
    # Once a run has completed, kill one worker process outright (SIGKILL: no clean-up).
    deadline = time.monotonic() + 120
    while not (csv.exists() and len(csv.read_text().splitlines()) >= 2):
        assert th.is_alive() and time.monotonic() < deadline, out
        time.sleep(0.05)
    pids = client.run(os.getpid)
    os.kill(next(iter(pids.values())), signal.SIGKILL)
    th.join(300)
    assert not th.is_alive() and "e" not in out, out
    c = out["c"]
    assert list(c.table["run"]) == list(range(10))
    ref = adcs.monte_carlo(sc, 10, threads=1, **kw).table  # type: ignore[arg-type]
    pd.testing.assert_frame_equal(c.table, ref, check_exact=True)
