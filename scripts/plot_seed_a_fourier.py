#!/usr/bin/env python3
"""Plots of seed A's energy-optimal Fourier programs (docs/seed-a-fourier-optimal.md) from the CSV written by

    ADCS_SEED_A_FOURIER_WRITE=1 cargo test --release -p adcs-validation --test seed_a_fourier_optimal -- --ignored

* docs/seed_a_fourier_torque.png: control torque per body axis against time for m = 2, 4, 6, 8 (the paper's
  Fig. 10);
* docs/seed_a_fourier_rate.png: |omega| relative to the orbital frame against time (Fig. 11);
* docs/seed_a_fourier_quaternion.png: q_ob components against time (Fig. 12);
* docs/seed_a_fourier_flown.png: the m = 6 program flown in the closed loop against its plan (Phi to the
  target and |M| against time; the quintic program in the same loop for comparison), from
  docs/seed_a_fourier_flown.csv written by
  ADCS_SEED_A_FOURIER_WRITE=1 cargo test -p adcs-validation --test validation seed_a_fourier_flight.

Needs numpy and matplotlib.
"""

import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DOCS = pathlib.Path(__file__).resolve().parent.parent / "docs"


def load():
    with open(DOCS / "seed_a_fourier_trajectories.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for r in rows:
        out.setdefault(int(r["m"]), []).append(r)
    return {m: {k: np.array([float(r[k]) for r in rs]) for k in rs[0] if k != "m"} for m, rs in out.items()}


def main():
    data = load()
    ms = sorted(data)

    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for ax, key, name in zip(axes, ["mx_nm", "my_nm", "mz_nm"], ["x", "y", "z"]):
        for m in ms:
            ax.plot(data[m]["t_s"], data[m][key] * 1e6, label=f"m = {m}")
        ax.set_ylabel(f"M_{name} (uN m)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(ncol=4)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Optimal control torque, (10a) -> (10b), seed A 3U (cf. Fig. 10)")
    fig.tight_layout()
    fig.savefig(DOCS / "seed_a_fourier_torque.png", dpi=110)

    fig, ax = plt.subplots(figsize=(8, 4))
    for m in ms:
        ax.plot(data[m]["t_s"], data[m]["omega_rel_deg_s"], label=f"m = {m}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|omega_rel| (deg/s)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Angular rate relative to the orbital frame (cf. Fig. 11)")
    fig.tight_layout()
    fig.savefig(DOCS / "seed_a_fourier_rate.png", dpi=110)

    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    for i, ax in enumerate(axes.flat):
        for m in ms:
            ax.plot(data[m]["t_s"], data[m][f"q{i}"], label=f"m = {m}")
        ax.set_ylabel(f"q{i}")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend()
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle("Quaternion q_ob (cf. Fig. 12)")
    fig.tight_layout()
    fig.savefig(DOCS / "seed_a_fourier_quaternion.png", dpi=110)

    plot_flown()


def plot_flown():
    """Flown against planned: Phi to (10b) and |M| against time (docs/seed_a_fourier_flown.csv)."""
    with open(DOCS / "seed_a_fourier_flown.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    d = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    t = d["t_s"]
    plan = t <= 300.0
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    curves = [("planned", "open loop (optimiser), m = 6", "k--"),
              ("fourier_perfect", "Fourier m = 6, perfect knowledge", "C0"),
              ("fourier_mekf", "Fourier m = 6, MEKF", "C1"),
              ("quintic_mekf", "quintic (re-planned), MEKF", "C2")]
    for key, label, style in curves:
        sel = plan if key == "planned" else slice(None)
        axes[0].semilogy(t[sel], np.maximum(d[f"phi_{key}_deg"][sel], 1e-4), style, label=label)
        axes[1].plot(t[sel], d[f"m_{key}_nm"][sel] * 1e6, style, label=label, lw=1)
    axes[0].set_ylabel("Phi to (10b) (deg)")
    axes[1].set_ylabel("|M| (uN m)")
    axes[1].set_ylim(0, 8)
    axes[1].set_xlabel("t (s)")
    for ax in axes:
        ax.axvline(300.0, color="grey", lw=0.8)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Seed A (10a) -> (10b): the Fourier program flown in the closed loop")
    fig.tight_layout()
    fig.savefig(DOCS / "seed_a_fourier_flown.png", dpi=110)


if __name__ == "__main__":
    main()
