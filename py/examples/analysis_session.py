"""The analysis session of ``py/README.md``, end to end: one run, a sweep, tables, plots.

    py/.venv/bin/python py/examples/analysis_session.py [--duration-s S] [--out DIR]

Writes ``DIR/session_*.png`` (default ``py/docs/figures``, the README's figures) and prints the tables
(pandas). Defaults: the shipped ``detumble-3u`` scenario (seed A's 3U CubeSat tumbling at 50 deg/s) for
3 h, and a sweep of the magnetorquers' maximum dipole over 0.1, 0.2, 0.4 A·m².
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import adcs

HERE = Path(__file__).resolve().parent


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duration-s", type=float, default=10800.0)
    ap.add_argument("--out", type=Path, default=HERE.parent / "docs" / "figures")
    args = ap.parse_args(argv)
    import pandas as pd

    # 1. One run of a shipped scenario, every channel in the result.
    run = adcs.simulate("detumble-3u", duration_s=args.duration_s)
    df = run.to_pandas()
    print(df[["omega_ib_b_x", "omega_ib_b_y", "omega_ib_b_z", "knowledge_error_deg", "mode_name"]].iloc[::1800])
    rate = np.degrees(np.linalg.norm(run.omega_ib_b, axis=1))
    print(f"rate {rate[0]:.2f} -> {rate[-1]:.3f} deg/s; modes: {sorted(set(run.mode_name))}")

    # 2. A sweep: the same scenario as a dict, one key changed per run; the summaries as a table.
    rows = []
    for m in (0.1, 0.2, 0.4):
        sc = adcs.scenario("detumble-3u")
        sc["actuators"]["max_dipole_am2"] = [m, m, m]
        s = adcs.simulate(sc, duration_s=args.duration_s, series=False).summary
        rows.append({"max_dipole_am2": m, "time_to_1deg_s": s.get("time_to_1deg_s"),
                     "final_rate_deg_s": s.get("final_rate_deg_s")})  # fmt: skip
    table = pd.DataFrame(rows).set_index("max_dipole_am2")
    print(table)

    # 3. Campaign statistics: see adcs.monte_carlo (README, "Campaign").

    # 4. Plots: the one-page summary and the overview set.
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    adcs.plot.run_summary(run, title="detumble-3u: one run", path=out / "session_summary.png")
    fig = adcs.plot.body_rates(run.t_s, run.omega_ib_b, title="detumble-3u: body rates")
    fig.savefig(out / "session_body_rates.png")
    for p in sorted(out.glob("session_*.png")):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
