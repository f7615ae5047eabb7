"""Benchmark (not a test): a campaign of one-orbit ``detumble-3u`` runs on local threads vs a Dask
``LocalCluster``, for docs/monte-carlo.md.

    py/.venv/bin/python py/benchmarks/campaign_scaling.py [--runs 1000] [--duration 5668]

Prints a Markdown table: wall time, runs per second, scaling over one worker, and the dispatch overhead per
run of Dask (its 1-worker wall time minus the local 1-thread wall time, over the runs). Also the load average
before and after, since on a shared machine the figures are only as good as the machine was idle.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import adcs

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--duration", type=float, default=5668.0, help="s (one orbit of detumble-3u by default)")
    ap.add_argument("--batch", type=int, default=None, help="batch size for the executors")
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    sc = ROOT / "scenarios" / "detumble-3u.toml"
    load0 = os.getloadavg()
    rows = []

    def timed(label: str, workers: int, **kw: object) -> float:
        t0 = time.perf_counter()
        c = adcs.monte_carlo(sc, args.runs, duration_s=args.duration, **kw)  # type: ignore[arg-type]
        wall = time.perf_counter() - t0
        assert len(c.table) == args.runs
        rows.append((label, workers, wall))
        return wall

    local1 = timed("local threads", 1, threads=1)
    timed("local threads", 2, threads=2)
    dask1 = None
    for n in (1, 2):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
        try:
            w = timed("Dask LocalCluster", n, executor=client, batch_size=args.batch)
            if n == 1:
                dask1 = w
        finally:
            client.close()
            cluster.close()
    load1 = os.getloadavg()
    print(f"{args.runs} runs of {args.duration:.0f} s; load average before {load0[0]:.1f}, after {load1[0]:.1f}\n")
    print("| engine | workers | wall s | runs/s | scaling over 1 worker |")
    print("|---|---|---|---|---|")
    base = {lab: w for lab, n, w in rows if n == 1}
    for lab, n, w in rows:
        print(f"| {lab} | {n} | {w:.1f} | {args.runs / w:.1f} | {base[lab] / w:.2f}x |")
    if dask1 is not None:
        over_ms = (dask1 - local1) / args.runs * 1e3
        print(f"\nDask dispatch overhead per run (1 worker vs 1 local thread): {over_ms:+.2f} ms"
              + (" (below the run-to-run noise of the two wall times)" if over_ms <= 0 else ""))
    dask_rate = {n: args.runs / w for lab, n, w in rows if lab == "Dask LocalCluster"}
    if 1 in dask_rate and 2 in dask_rate:
        print(f"Throughput added by the second worker core: {dask_rate[2] - dask_rate[1]:.1f} runs/s "
              f"({100 * (dask_rate[2] - dask_rate[1]) / dask_rate[1]:.0f} % of one worker's); workers share "
              "nothing but the scheduler, so each further core is projected to add about as much")


if __name__ == "__main__":
    main()
