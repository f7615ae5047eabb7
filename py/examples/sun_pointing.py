"""Seed B's solar-orientation run (B.6) and its figures 1–4 (γ, δ, β; α₁, α₂, φ; ω; L).

    python py/examples/sun_pointing.py [scenario] [--duration-s S] [--out DIR]
    python py/examples/sun_pointing.py --synthetic       # figure pipeline only, no simulator

The scenario defaults to the shipped ``sun-pointing-gyrostat`` (a name, a path or a TOML string), run
for ``--duration-s`` (default 6000 s, about one orbit; ``0`` runs the scenario's own duration). It calls
``adcs.simulate`` (the closed-loop simulator, ``adcs_sim::run``) and expects
the result channels ``t_s``, ``q_zb`` (body → CZ), ``q_gb`` (body → Greenwich), ``sun_g``, ``omega_b``,
``dipole_b_am2``. ``--synthetic`` draws the same figures from made-up smooth signals, to check the plotting
path without running the simulator.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import adcs
from adcs import angles_seed_b, plot


def figures_from_result(result: object, out: Path) -> list[Path]:
    def ch(name: str) -> np.ndarray:
        v = getattr(result, name, None)
        if v is None and isinstance(result, dict):
            v = result.get(name)
        if v is None:
            raise SystemExit(f"result has no channel {name!r}")
        return np.asarray(v)

    t = ch("t_s")
    gdb, _ = angles_seed_b.from_quat(ch("q_zb"))
    a1, a2, phi = plot.sun_deviation_angles(ch("q_gb"), ch("sun_g"))
    return plot.seed_b_figures(
        out,
        t,
        gamma_delta_beta_rad=gdb,
        alpha1_alpha2_phi_rad=np.stack([a1, a2, phi], axis=1),
        omega_b=ch("omega_b"),
        dipole_b_am2=ch("dipole_b_am2"),
    )


def synthetic() -> dict[str, np.ndarray]:
    """Six days at 60 s: a body slowly wobbling about Sun-pointing (not a simulation)."""
    t = np.arange(0.0, 6 * 86400.0, 60.0)
    orbit = 2 * np.pi * t / 5700.0
    gamma = np.radians(10.0) + np.radians(3.0) * np.sin(orbit)
    delta = orbit
    beta = np.radians(2.0) * np.cos(orbit)
    q_zb = angles_seed_b.to_quat(gamma, delta, beta)
    # Greenwich frame: CZ rotated by a fixed 30° about y3 (enough for the deviation angles to be drawn).
    q_gz = adcs.quat.elementary_z(np.radians(30.0))
    q_gb = adcs.quat.multiply(q_gz, q_zb)
    sun_g = adcs.quat.rotate(q_gb, np.tile([0.0, 1.0, 0.0], (t.size, 1)))  # x2 on the Sun ...
    sun_g = sun_g + 0.2 * np.stack([np.sin(orbit / 7), np.cos(orbit / 11), 0 * orbit], 1)  # ... roughly
    omega = np.radians(0.005) * np.stack([np.sin(orbit), np.cos(orbit), np.sin(2 * orbit)], 1)
    dipole = 0.2 * np.tanh(omega / np.radians(0.005))
    return dict(t_s=t, q_zb=q_zb, q_gb=q_gb, sun_g=sun_g, omega_b=omega, dipole_b_am2=dipole)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", nargs="?", default="sun-pointing-gyrostat")
    ap.add_argument("--duration-s", type=float, default=6000.0)
    ap.add_argument("--out", default="out/seed_b")
    ap.add_argument("--synthetic", action="store_true")
    args = ap.parse_args(argv)
    out = Path(args.out)
    if args.synthetic:
        result: object = synthetic()
    else:
        simulate = getattr(adcs, "simulate", None)
        if simulate is None:
            print("adcs.simulate is not in this build yet; use --synthetic for the figure path", file=sys.stderr)
            return 2
        result = simulate(args.scenario, duration_s=args.duration_s or None)
    for p in figures_from_result(result, out):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
