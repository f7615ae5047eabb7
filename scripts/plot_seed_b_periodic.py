#!/usr/bin/env python3
"""Plots of seed B's periodic approximation (docs/seed-b-periodic.md) from the CSV files written by

    ADCS_SEED_B_WRITE=1 cargo test -p adcs-validation --test validation seed_b_periodic_sweep:: -- --ignored

* docs/seed_b_periodic_sigma.png: sigma per revolution of the six-day run, laws (6)+(9) and (6)+(10)
  (the paper's Figs. 17-18), and the distance between each revolution of the run and its periodic solution;
* docs/seed_b_families_2013-05-05.png, docs/seed_b_families_2013-06-25.png: initial conditions
  (gamma, delta, beta, omega_i) and sigma of the periodic solutions of (2'), (6), (10), (11) against the
  node longitude (the paper's Figs. 13-16).

Needs numpy and matplotlib.
"""

import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DOCS = pathlib.Path(__file__).resolve().parent.parent / "docs"


def read(name):
    with open(DOCS / name, newline="") as f:
        return list(csv.DictReader(f))


def col(rows, key):
    return np.array([float(r[key]) if r[key] != "" else np.nan for r in rows])


def revolutions():
    rows = read("seed_b_periodic_revolutions.csv")
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for law, color in [("seed_b_9", "tab:blue"), ("seed_b_10", "tab:red")]:
        r = [x for x in rows if x["law"] == law]
        t0 = col(r, "t0_s") / 86400.0
        dt = col(r, "draconic_s") / 86400.0
        label = "law (6)+(9)" if law == "seed_b_9" else "law (6)+(10)"
        for k in range(len(r)):
            ax[0].plot([t0[k], t0[k] + dt[k]], [col(r, "sigma_per_s")[k]] * 2, color=color,
                       label=label if k == 0 else None)
        ax[1].plot(t0, col(r, "max_angle_deg"), ".", color=color, label=label)
        ax[2].plot(t0, col(r, "max_rate_diff_deg_s") * 1e3, ".", color=color, label=label)
    ax[0].set_ylabel("sigma, 1/s")
    ax[0].set_title("Seed B: degree of stability of the periodic solution of each revolution")
    ax[1].set_ylabel("max attitude distance\nrun - periodic, deg")
    ax[2].set_ylabel("max |omega_run - omega_per|,\n1e-3 deg/s")
    ax[2].set_xlabel("time since 2013-05-05 07:13:07 UTC, days")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(DOCS / "seed_b_periodic_sigma.png", dpi=110)
    plt.close(fig)


def families():
    rows = read("seed_b_families.csv")
    for case in ["2013-05-05", "2013-06-25"]:
        r = [x for x in rows if x["case"] == case]
        lon = col(r, "node_longitude_deg")
        fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
        for key, name in [("gamma_deg", "gamma"), ("delta_deg", "delta"), ("beta_deg", "beta")]:
            v = col(r, key)
            ax[0].plot(lon, v - np.nanmean(v), "o-", ms=3, label=f"{name} - {np.nanmean(v):.2f} deg")
        ax[0].set_ylabel("angle at t0 minus its mean, deg")
        for i in (1, 2, 3):
            ax[1].plot(lon, col(r, f"omega{i}_deg_s") * 1e3, "o-", ms=3, label=f"omega{i}")
        ax[1].set_ylabel("omega_i(t0), 1e-3 deg/s")
        ax[2].plot(lon, col(r, "sigma_per_s") * 1e5, "o-", ms=3, color="k")
        ax[2].set_ylabel("sigma, 1e-5 1/s")
        ax[2].set_xlabel("ascending-node longitude in the frozen Greenwich frame, deg")
        ax[0].set_title(f"Seed B, law (6)+(10): periodic solutions at {case} (psi = {r[0]['psi_deg']} deg)")
        for a in ax:
            a.grid(True, alpha=0.3)
        for a in ax[:2]:
            a.legend(loc="best", fontsize=8)
        fig.tight_layout()
        fig.savefig(DOCS / f"seed_b_families_{case}.png", dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    families()
    if (DOCS / "seed_b_periodic_revolutions.csv").exists():
        revolutions()
