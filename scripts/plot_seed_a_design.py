#!/usr/bin/env python3
"""Figures of seed A's design analyses (docs/seed-a-design.md) from the CSV files written by

    ADCS_SEED_A_WRITE=1 cargo test -p adcs-validation --test seed_a_resonance --test seed_a_probabilistic

* docs/seed_a_resonance.png: the largest angle of attack per 600 s window of the 3U whose spin decays
  through the roll resonance of (A-u10) (k_res = 0 direct, d = 1), against spin / p_cr and against
  lambda / omega_tilde, the detected passage marked;
* docs/seed_a_deviation_cdf.png: Monte Carlo distribution of the maximum deviation from the flow (400 runs,
  uniform transverse rates) with its 99 % DKW band and the pendulum closed form;
* docs/seed_a_nomogram.png: deviation quantiles (P = 0.5, 0.9, 0.99) against the static margin, with the
  admissible 0.4 deg of the inverse-use test.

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
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def resonance():
    d = read("seed_a_resonance.csv")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), layout="constrained")
    a1.plot(d["spin_over_p_cr"], d["amplitude_deg"], ".-", lw=0.8, label="largest angle of attack")
    hit = d["passage"] > 0
    a1.plot(d["spin_over_p_cr"][hit], d["amplitude_deg"][hit], "o", color="C3", label="detected passage")
    a1.axvline(1.0, color="k", ls="--", lw=0.8, label="p_cr of (A-u10)")
    a1.invert_xaxis()
    a1.set_xlabel("spin / p_cr (spin decays left to right)")
    a1.set_ylabel("deg")
    a1.legend()
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(d["omega_tilde_rad_s"] > 0, d["lambda_rad_s"] / d["omega_tilde_rad_s"], np.nan)
    a2.plot(ratio, d["amplitude_deg"], ".", ms=5)
    a2.plot(ratio[hit], d["amplitude_deg"][hit], "o", color="C3")
    a2.set_xlabel("lambda / omega_tilde")
    a2.set_ylabel("largest angle of attack (deg)")
    fig.savefig(DOCS / "seed_a_resonance.png", dpi=110)


def deviation():
    d = read("seed_a_deviation_cdf.csv")
    fig, ax = plt.subplots(figsize=(7, 3.8), layout="constrained")
    ax.fill_between(d["x_deg"], d["lower_99"], d["upper_99"], step="post", alpha=0.3, label="99 % DKW band")
    ax.step(d["x_deg"], d["ecdf"], where="post", label="Monte Carlo, 400 runs")
    ax.plot(d["x_deg"], d["closed_form"], "k--", lw=1, label="closed form |omega_perp| / Omega")
    ax.set_xlabel("max deviation from the flow (deg)")
    ax.set_ylabel("probability")
    ax.legend(loc="lower right")
    fig.savefig(DOCS / "seed_a_deviation_cdf.png", dpi=110)


def nomogram():
    d = read("seed_a_nomogram.csv")
    fig, ax = plt.subplots(figsize=(7, 3.8), layout="constrained")
    for k, lab in (("q50_deg", "P = 0.5"), ("q90_deg", "P = 0.9"), ("q99_deg", "P = 0.99")):
        ax.plot(d["margin_m"] * 1e3, d[k], "o-", label=lab)
    ax.axhline(0.4, color="k", ls=":", lw=0.8, label="admissible 0.4 deg")
    ax.set_xlabel("static margin (mm)")
    ax.set_ylabel("deviation not exceeded (deg)")
    ax.legend()
    fig.savefig(DOCS / "seed_a_nomogram.png", dpi=110)


if __name__ == "__main__":
    resonance()
    deviation()
    nomogram()
