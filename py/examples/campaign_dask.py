"""A failure campaign on Dask: ``detumble-3u`` with rod and sensor failures drawn per run, on a Dask cluster,
its table written as it goes (CSV and Parquet) and the campaign plots a reviewer expects.

    python py/examples/campaign_dask.py [--runs 200] [--duration 17000] [--workers 2] [--out out/campaign]
    python py/examples/campaign_dask.py --scheduler tcp://host:8786   # an existing cluster instead

Writes ``<out>/campaign.csv``, ``campaign.parquet`` (if pyarrow is installed), ``detumble_cdf.png``,
``rate_scatter.png``, ``failure_table.png`` / ``.csv``, and prints the statistics, also into ``report.txt``
(the median and p95 of the time to 1°/s count the runs that never got there as censored: "at least the
duration"). Needs
``pip install "adcs[dask,parquet,plot]"``. Interrupt it and run it again with ``--resume``: only the
missing runs are run.
"""

from __future__ import annotations

import argparse
import importlib.util
import time
import tomllib
from pathlib import Path

import adcs
from adcs import plot

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=200, help="number of runs (default 200)")
    ap.add_argument("--duration", type=float, default=17_000.0, help="duration of each run, s (default 17000)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    ap.add_argument("--out", type=Path, default=Path("out/campaign"), help="output folder")
    ap.add_argument("--seed", type=int, default=None, help="base seed (default the scenario's)")
    ap.add_argument("--resume", action="store_true", help="keep the runs already in <out>/campaign.csv")
    args = ap.parse_args()

    from dask.distributed import Client, LocalCluster

    sc = tomllib.loads((ROOT / "scenarios" / "detumble-3u.toml").read_text())
    sc["dispersions"]["rod_failure_probability"] = 0.2
    sc["dispersions"]["sensor_failure_probability"] = 0.1
    args.out.mkdir(parents=True, exist_ok=True)
    parquet = args.out / "campaign.parquet" if importlib.util.find_spec("pyarrow") else None

    t0 = time.perf_counter()
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    try:
        t1 = time.perf_counter()
        c = adcs.monte_carlo(
            sc,
            args.runs,
            seed=args.seed,
            duration_s=args.duration,
            csv=args.out / "campaign.csv",
            parquet=parquet,
            resume=args.resume,
            executor=client,
        )
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    t2 = time.perf_counter()

    table = c.table
    # The orbital period from the table itself (time over orbits of any detumbled run).
    period = (table["time_to_1deg_s"] / table["orbits_to_1deg"]).dropna()
    plot.detumble_cdf(
        table, args.out / "detumble_cdf.png", orbit_period_s=float(period.iloc[0]) if len(period) else None
    )
    plot.campaign_scatter(table, "initial_rate_deg_s", path=args.out / "rate_scatter.png")
    ft, _ = plot.failure_table(table, args.out / "failure_table.png")
    ft.to_csv(args.out / "failure_table.csv", index=False)

    s = c.stats
    report = [f"runs {s['runs']} of {s['requested']} (resumed {c.resumed}, retried tasks {c.retries})"]
    ci = s["detumbled_ci95"]
    ci_txt = f" (95 % Wilson {100 * ci[0]:.1f}-{100 * ci[1]:.1f} %)" if ci else ""
    report.append(f"detumbled below 1 deg/s: {s['detumbled']}{ci_txt}")
    for key in ("median_time_to_1deg_s", "p95_time_to_1deg_s"):
        q = s[key]  # type: ignore[literal-required]
        txt = "-" if q is None else (f"{q['s']:.0f} s" if q["kind"] == "at" else f">= {q['s']:.0f} s (censored)")
        report.append(f"{key}: {txt}")
    report.append(ft.to_string(index=False))
    text = "\n".join(report) + "\n"
    print(text, end="")
    # The statistics without the wall times, so the file is the same on every machine for the same campaign.
    (args.out / "report.txt").write_text(text, encoding="utf-8")
    print(f"cluster start {t1 - t0:.1f} s, campaign {t2 - t1:.1f} s, total {time.perf_counter() - t0:.1f} s")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
