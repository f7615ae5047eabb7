#!/usr/bin/env python3
"""Seed A's Fig. 2 (DIGEST A.6) from adcs.analysis.dominance_map, written into docs/:

* docs/seed_a_dominance_us1976.png: regions of the 3U (shaded, solid boundaries) and the 12U (dashed
  boundaries) in US-1976 (the documented stand-in for the paper's GOST 4401-81);
* docs/seed_a_dominance_3u_activity.png: the 3U's boundaries in NRLMSISE-00 at low / mean / high solar
  activity (shaded: mean);
* docs/seed_a_dominance.csv: per satellite and atmosphere, the altitude (km) where R = M_a/M_g crosses
  f = 10, 1 and 1/f at margins 0.01, 0.05 and 0.2 (linear interpolation in log R on a 1 km grid).

Needs the installed `adcs` wheel (scripts/py-test.sh builds it into py/.venv), numpy and matplotlib:

    py/.venv/bin/python scripts/plot_seed_a_dominance.py
"""

import csv
import pathlib

import numpy as np

from adcs import analysis, plot

DOCS = pathlib.Path(__file__).resolve().parent.parent / "docs"
H = np.linspace(150e3, 850e3, 141)
DX = np.geomspace(1e-3, 0.5, 120)


def crossing_km(sat, atm, margin, target):
    h = np.arange(150e3, 1000e3 + 1.0, 1e3)
    m = analysis.dominance_map(sat, altitudes_m=h, margins=[margin], atmosphere=atm)
    lr = np.log(m["ratio"][:, 0])
    k = np.nonzero(lr < np.log(target))[0]
    if len(k) == 0 or k[0] == 0:
        return float("nan")
    i = k[0]
    t = (np.log(target) - lr[i - 1]) / (lr[i] - lr[i - 1])
    return (h[i - 1] + t * (h[i] - h[i - 1])) / 1e3


def main():
    maps = {s: analysis.dominance_map(s, H, DX, "us1976") for s in ("3U", "12U")}
    plot.dominance_map(maps, DOCS / "seed_a_dominance_us1976.png", title="Seed A Fig. 2: 3U (solid) and 12U (dashed), US-1976, f = 10")
    act = {lvl: analysis.dominance_map("3U", H, DX, f"msis-{lvl}") for lvl in ("mean", "low", "high")}
    plot.dominance_map(
        {f"3U {k}": v for k, v in act.items()},
        DOCS / "seed_a_dominance_3u_activity.png",
        title="3U in NRLMSISE-00: mean (solid, shaded), low (dashed), high (dotted) solar activity",
    )
    rows = []
    for sat in ("3U", "12U"):
        for atm in ("us1976", "msis-low", "msis-mean", "msis-high"):
            for margin in (0.01, 0.05, 0.2):
                r = {"satellite": sat, "atmosphere": atm, "margin": margin}
                for name, t in (("h_R10_km", 10.0), ("h_R1_km", 1.0), ("h_R0.1_km", 0.1)):
                    r[name] = f"{crossing_km(sat, atm, margin, t):.1f}"
                rows.append(r)
    with open(DOCS / "seed_a_dominance.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(r)


if __name__ == "__main__":
    main()
