"""Figures a reviewer expects, drawn with matplotlib and saved as PNG.

matplotlib is imported here only (``import adcs`` does not need it). Figures are built with the
object-oriented API on the Agg canvas, never through ``pyplot``, so nothing opens a window and nothing is
kept in a global figure list: each function returns its :class:`matplotlib.figure.Figure` and, when
``path`` is given, writes a PNG there (parent folders created).

Arrays are numpy, time first: ``t_s`` has shape ``(N,)``, a 3-vector channel ``(N, 3)``. Angles are
radians in and degrees on the axes; rates rad/s in and deg/s on the axes.

Generic figures: :func:`attitude_angles`, :func:`body_rates`, :func:`dipoles`, :func:`pointing_error`,
:func:`mode_timeline`, :func:`run_summary` (one page of a run: rate and the detumble threshold, knowledge
error, Sun angle, dipole, modes by name) and :func:`overview` (all of those a result has).
Seed B's figure set (Figs. 1–4): :func:`seed_b_figures` writes γ, δ, β; α₁, α₂, φ; ω; L, with optional
reference curves (seed B draws the idealised law (7) in red over law (6) in black);
:func:`sun_deviation_angles` computes α₁, α₂, φ of (B-u12).
Figure sets of a run from one call (``{name: Figure}``, PNGs with ``out_dir``): :func:`seed_b_figure_set`
(a :class:`adcs.SimulationResult` of a seed B run: Figs. 1–4 and the CZ-frame quaternion) and
:func:`detumble_figure_set` (rate against the threshold, dipoles, modes with knowledge error and Sun angle).
Seed A analysis (DIGEST A.5–A.8): :func:`dominance_map` (Fig. 2), :func:`equilibria_sphere`,
:func:`equilibria_on_sphere` (the long axis on the attitude sphere), :func:`resonance_amplitude`,
:func:`deviation_distribution`, :func:`nomogram`. Campaigns: :func:`detumble_cdf`, :func:`campaign_scatter`,
:func:`failure_table`. ``scripts/render_figures.py`` renders the figures of ``docs/figures/``.

Sources: seed A is Barinova et al., *Features of dynamics and some problems of attitude control of
nanosatellites in low orbits*, Giroskopiya i Navigatsiya 31(3), 2023; seed B is Ignatov & Sazonov,
*Stabilisation of the solar-orientation mode of an Earth satellite by an electromagnetic control system*,
KIAM Preprint 80, 2017 (sections and equations as numbered in the
project's DIGEST).
"""

from __future__ import annotations

import importlib
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

PathLike = Union[str, "os.PathLike[str]"]

__all__ = [
    "attitude_angles",
    "body_rates",
    "dipoles",
    "dominance_map",
    "equilibria_sphere",
    "mode_timeline",
    "overview",
    "pointing_error",
    "resonance_amplitude",
    "deviation_distribution",
    "nomogram",
    "run_summary",
    "seed_b_figures",
    "sun_deviation_angles",
]

_DPI = 120


def _figure(nrows: int = 1, *, height: float = 3.0) -> tuple[Figure, list[Axes]]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, height * nrows + 0.6), dpi=_DPI, layout="constrained")
    axes = fig.subplots(nrows, 1, sharex=True, squeeze=False)[:, 0]
    return fig, list(axes)


def _save(fig: Figure, path: Optional[PathLike]) -> Figure:
    if path is not None:
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(p, format="png")
    return fig


def _time(t_s: ArrayLike) -> tuple[NDArray[np.float64], str]:
    """Time in the most readable unit for the span (s, min, h or days)."""
    t = np.asarray(t_s, dtype=np.float64)
    if t.ndim != 1:
        raise ValueError(f"`t_s` must have shape (N,); got {t.shape}")
    span = float(t[-1] - t[0]) if t.size else 0.0
    for scale, unit in ((86400.0, "days"), (3600.0, "h"), (60.0, "min")):
        if span >= 3 * scale:
            return t / scale, unit
    return t, "s"


def _series(name: str, x: ArrayLike, n: int, width: Optional[int]) -> NDArray[np.float64]:
    a = np.asarray(x, dtype=np.float64)
    if width is None:
        ok = a.shape == (n,)
    else:
        ok = a.shape == (n, width)
    if not ok:
        want = f"({n},)" if width is None else f"({n}, {width})"
        raise ValueError(f"`{name}` must have shape {want} to match `t_s`; got {a.shape}")
    return a


def _lines(
    ax: Axes,
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    labels: Sequence[str],
    *,
    style: str = "-",
    color: Optional[str] = None,
    suffix: str = "",
) -> None:
    for k, label in enumerate(labels):
        ax.plot(t, y[:, k], style, color=color, lw=1.0, label=label + suffix)


def attitude_angles(
    t_s: ArrayLike,
    angles_rad: ArrayLike,
    *,
    labels: Sequence[str] = ("ψ", "α_n", "φ"),
    title: str = "Attitude angles",
    path: Optional[PathLike] = None,
) -> Figure:
    """Three attitude angles (rad in, deg on the axis), one panel each; ``labels`` default to seed A's."""
    t, unit = _time(t_s)
    a = np.degrees(_series("angles_rad", angles_rad, t.size, 3))
    fig, axes = _figure(3, height=1.8)
    for k, (ax, label) in enumerate(zip(axes, labels)):
        ax.plot(t, a[:, k], lw=1.0)
        ax.set_ylabel(f"{label} (deg)")
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title)
    axes[-1].set_xlabel(f"t ({unit})")
    return _save(fig, path)


def body_rates(
    t_s: ArrayLike,
    omega_b: ArrayLike,
    *,
    title: str = "Body rates ω (body frame)",
    path: Optional[PathLike] = None,
) -> Figure:
    """Body angular rate components (rad/s in, deg/s on the axis) and their norm."""
    t, unit = _time(t_s)
    w = np.degrees(_series("omega_b", omega_b, t.size, 3))
    fig, (ax,) = _figure(1)
    _lines(ax, t, w, ("ω₁", "ω₂", "ω₃"))
    ax.plot(t, np.linalg.norm(w, axis=1), "k:", lw=1.0, label="|ω|")
    ax.set_ylabel("body rate (deg/s)")
    ax.set_xlabel(f"t ({unit})")
    ax.set_title(title)
    ax.legend(loc="best", fontsize="small")
    ax.grid(True, alpha=0.3)
    return _save(fig, path)


def dipoles(
    t_s: ArrayLike,
    dipole_b_am2: ArrayLike,
    *,
    max_dipole_am2: Optional[ArrayLike] = None,
    title: str = "Magnetic dipole L (body frame)",
    path: Optional[PathLike] = None,
) -> Figure:
    """Commanded dipole components (A·m²), with the actuator limits dashed when given."""
    t, unit = _time(t_s)
    m = _series("dipole_b_am2", dipole_b_am2, t.size, 3)
    fig, axes = _figure(3, height=1.6)
    lim = None if max_dipole_am2 is None else np.broadcast_to(np.asarray(max_dipole_am2, float), (3,))
    for k, ax in enumerate(axes):
        ax.plot(t, m[:, k], lw=0.8)
        if lim is not None:
            ax.axhline(lim[k], color="r", ls="--", lw=0.8)
            ax.axhline(-lim[k], color="r", ls="--", lw=0.8)
        ax.set_ylabel(f"L{k + 1} (A·m²)")
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title)
    axes[-1].set_xlabel(f"t ({unit})")
    return _save(fig, path)


def pointing_error(
    t_s: ArrayLike,
    error_rad: ArrayLike,
    *,
    label: str = "Φ",
    log: bool = False,
    title: str = "Pointing error",
    path: Optional[PathLike] = None,
) -> Figure:
    """A pointing/reorientation error angle (rad in, deg on the axis), optionally on a log axis."""
    t, unit = _time(t_s)
    e = np.degrees(_series("error_rad", error_rad, t.size, None))
    fig, (ax,) = _figure(1)
    ax.plot(t, e, lw=1.0)
    if log:
        ax.set_yscale("log")
    ax.set_ylabel(f"{label} (deg)")
    ax.set_xlabel(f"t ({unit})")
    ax.set_title(title)
    ax.grid(True, alpha=0.3, which="both")
    return _save(fig, path)


def mode_timeline(
    t_s: ArrayLike,
    mode: ArrayLike,
    *,
    names: Optional[Union[Sequence[str], Mapping[int, str]]] = None,
    title: str = "Mode timeline",
    path: Optional[PathLike] = None,
) -> Figure:
    """Mode (integer code per sample) as coloured bands; ``names`` maps codes to labels."""
    t, unit = _time(t_s)
    m = np.asarray(mode)
    if m.shape != t.shape:
        raise ValueError(f"`mode` must have shape {t.shape} to match `t_s`; got {m.shape}")
    codes = sorted({int(c) for c in np.unique(m)}) if m.size else []

    def name(c: int) -> str:
        if names is None:
            return str(c)
        if isinstance(names, Mapping):
            return str(names.get(c, c))
        return str(names[c]) if 0 <= c < len(names) else str(c)

    fig, (ax,) = _figure(1, height=1.6)
    if m.size:
        change = np.flatnonzero(np.diff(m.astype(np.int64))) + 1
        starts = np.concatenate(([0], change))
        ends = np.concatenate((change, [m.size]))
        colors = {c: f"C{i % 10}" for i, c in enumerate(codes)}
        for s, e in zip(starts, ends):
            c = int(m[s])
            t1 = t[e] if e < t.size else t[-1]
            ax.axvspan(t[s], t1, ymin=0.1, ymax=0.9, color=colors[c], lw=0)
        for c in codes:
            ax.plot([], [], color=colors[c], lw=6, label=name(c))
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize="small", frameon=False)
    ax.set_yticks([])
    ax.set_xlabel(f"t ({unit})")
    ax.set_title(title)
    return _save(fig, path)


def sun_deviation_angles(
    q_gb: ArrayLike, sun_g: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Seed B (B-u12): deviations α₁ (east), α₂ (north) and total φ (rad) of body axis ``x₂`` from the
    Sun direction, from the attitude ``q_gb`` (body → Greenwich) and the Sun direction ``sun_g`` in
    Greenwich axes (need not be unit). Shapes ``(..., 4)`` and ``(..., 3)``.

    Uses the verified forms ``sin α₁ = e₂·east``, ``sin α₂ = e₂·north`` with ``east = (−S₂, S₁, 0)/ρ``,
    ``north = (y₃ − S₃ s)/ρ``, ``ρ = √(S₁² + S₂²)`` (DIGEST B.6); undefined (NaN) when the Sun is at a
    pole (ρ = 0).
    """
    from adcs.math import dcm

    b = dcm.from_quat(q_gb)
    e2 = b[..., :, 1]  # body x2 in Greenwich axes: (b12, b22, b32)
    s = np.asarray(sun_g, dtype=np.float64)
    s = s / np.linalg.norm(s, axis=-1, keepdims=True)
    s1, s2, s3 = s[..., 0], s[..., 1], s[..., 2]
    rho = np.hypot(s1, s2)
    with np.errstate(invalid="ignore", divide="ignore"):
        sin_a1 = (e2[..., 1] * s1 - e2[..., 0] * s2) / rho
        sin_a2 = e2[..., 2] * rho - s3 * (e2[..., 0] * s1 + e2[..., 1] * s2) / rho
    alpha1 = np.arcsin(np.clip(sin_a1, -1.0, 1.0))
    alpha2 = np.arcsin(np.clip(sin_a2, -1.0, 1.0))
    phi = np.arccos(np.clip(np.sum(e2 * s, axis=-1), -1.0, 1.0))
    alpha1 = np.where(rho > 0, alpha1, np.nan)
    alpha2 = np.where(rho > 0, alpha2, np.nan)
    return alpha1, alpha2, phi


def _three_panel(
    t: NDArray[np.float64],
    unit: str,
    main: NDArray[np.float64],
    ref: Optional[NDArray[np.float64]],
    labels: Sequence[str],
    ylabel_unit: str,
    title: str,
    main_label: str,
    ref_label: str,
) -> Figure:
    fig, axes = _figure(3, height=1.7)
    for k, ax in enumerate(axes):
        ax.plot(t, main[:, k], "k-", lw=0.8, label=main_label)
        if ref is not None:
            ax.plot(t, ref[:, k], "r-", lw=0.8, label=ref_label)
        ax.set_ylabel(f"{labels[k]} ({ylabel_unit})")
        ax.grid(True, alpha=0.3)
    if ref is not None:
        axes[0].legend(loc="best", fontsize="small")
    axes[0].set_title(title)
    axes[-1].set_xlabel(f"t ({unit})")
    return fig


def seed_b_figures(
    out_dir: PathLike,
    t_s: ArrayLike,
    *,
    gamma_delta_beta_rad: ArrayLike,
    alpha1_alpha2_phi_rad: ArrayLike,
    omega_b: ArrayLike,
    dipole_b_am2: ArrayLike,
    reference: Optional[Mapping[str, ArrayLike]] = None,
    main_label: str = "law (6)",
    reference_label: str = "law (7)",
    prefix: str = "seed_b",
) -> list[Path]:
    """Seed B's figure set (B.6, Figs. 1–4 / 5–8), written to ``out_dir``:
    ``<prefix>_fig1_gamma_delta_beta.png``, ``_fig2_alpha1_alpha2_phi.png``, ``_fig3_omega.png``,
    ``_fig4_dipole.png``. Each 3-column array has shape ``(N, 3)``; angles in rad (drawn in degrees),
    rates in rad/s (drawn in deg/s), dipoles in A·m². ``reference`` (optional) holds the same keys for the
    red curves of the idealised law (7) on Figs. 1–3. Returns the paths written.
    """
    t, unit = _time(t_s)
    n = t.size
    gdb = np.degrees(_series("gamma_delta_beta_rad", gamma_delta_beta_rad, n, 3))
    aap = np.degrees(_series("alpha1_alpha2_phi_rad", alpha1_alpha2_phi_rad, n, 3))
    w = np.degrees(_series("omega_b", omega_b, n, 3))
    m = _series("dipole_b_am2", dipole_b_am2, n, 3)
    ref = dict(reference or {})
    unknown = set(ref) - {"gamma_delta_beta_rad", "alpha1_alpha2_phi_rad", "omega_b"}
    if unknown:
        raise ValueError(f"`reference` has unknown keys {sorted(unknown)}")

    def r(key: str, scale: float = 1.0) -> Optional[NDArray[np.float64]]:
        if key not in ref:
            return None
        return np.degrees(_series(f"reference[{key!r}]", ref[key], n, 3)) * scale

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    figs = [
        (
            "fig1_gamma_delta_beta",
            _three_panel(t, unit, gdb, r("gamma_delta_beta_rad"), ("γ", "δ", "β"), "deg",
                         "Seed B Fig. 1: angles γ, δ, β", main_label, reference_label),
        ),
        (
            "fig2_alpha1_alpha2_phi",
            _three_panel(t, unit, aap, r("alpha1_alpha2_phi_rad"), ("α₁", "α₂", "φ"), "deg",
                         "Seed B Fig. 2: Sun deviations α₁, α₂, φ", main_label, reference_label),
        ),
        (
            "fig3_omega",
            _three_panel(t, unit, w, r("omega_b"), ("ω₁", "ω₂", "ω₃"), "deg/s",
                         "Seed B Fig. 3: body rates ω", main_label, reference_label),
        ),
        (
            "fig4_dipole",
            _three_panel(t, unit, m, None, ("L₁", "L₂", "L₃"), "A·m²",
                         "Seed B Fig. 4: dipole L", main_label, reference_label),
        ),
    ]
    paths = []
    for name, fig in figs:
        p = out / f"{prefix}_{name}.png"
        _save(fig, p)
        paths.append(p)
    return paths


def _channel(result: Any, *names: str) -> Optional[NDArray[Any]]:
    for n in names:
        if isinstance(result, Mapping) and n in result:
            return np.asarray(result[n])
        v = getattr(result, n, None)
        if v is not None:
            return np.asarray(v)
    return None


def run_summary(
    result: Any,
    *,
    detumble_threshold_deg_s: Optional[float] = None,
    title: str = "Run overview",
    path: Optional[PathLike] = None,
) -> Figure:
    """One page of a closed-loop run (a :class:`adcs.SimulationResult` or a mapping with its channels):
    body-rate magnitude (deg/s, log scale) with the detumble threshold, knowledge error (deg), Sun angle
    (deg) with eclipses shaded, commanded dipole (A·m²), and the flight modes by name.

    ``detumble_threshold_deg_s`` defaults to the summary's ``detumble_exit_deg_s`` when the result has one,
    else 1 deg/s (the shipped scenarios' ``fsw.detumble_exit_deg_s``)."""
    t_raw = _channel(result, "t_s")
    if t_raw is None:
        raise ValueError("`result` has no `t_s` channel")
    t, unit = _time(t_raw)
    n = t.size
    if detumble_threshold_deg_s is None:
        summ = result.get("summary") if isinstance(result, Mapping) else getattr(result, "summary", None)
        thr = summ.get("detumble_exit_deg_s") if isinstance(summ, Mapping) else None
        detumble_threshold_deg_s = float(thr) if thr is not None else 1.0
    fig, axes = _figure(5, height=1.7)
    w = _channel(result, "omega_ib_b", "omega_b")
    ax = axes[0]
    if w is not None:
        rate = np.degrees(np.linalg.norm(_series("omega_ib_b", w, n, 3), axis=1))
        ax.semilogy(t, np.maximum(rate, 1e-4), lw=1.0, color="C0", label="|ω|")
    ax.axhline(detumble_threshold_deg_s, color="C3", ls="--", lw=1.0,
               label=f"detumble threshold {detumble_threshold_deg_s:g} deg/s")
    ax.set_ylabel("|ω| (deg/s)")
    ax.legend(loc="upper right", fontsize="small", frameon=False)
    ax = axes[1]
    ke = _channel(result, "knowledge_error_deg")
    if ke is not None and np.any(np.isfinite(ke)):
        ax.semilogy(t, np.where(np.asarray(ke) > 0, ke, np.nan), lw=1.0, color="C1")
    else:
        ax.text(0.5, 0.5, "no estimate (perfect knowledge or none valid)", transform=ax.transAxes,
                ha="center", va="center", fontsize="small")
    ax.set_ylabel("knowledge\nerror (deg)")
    ax = axes[2]
    sa = _channel(result, "sun_angle_deg")
    if sa is not None:
        ax.plot(t, _series("sun_angle_deg", sa, n, None), lw=1.0, color="C2")
    lit = _channel(result, "sunlit")
    if lit is not None and n:
        dark = np.asarray(lit) < 1.0
        ax.fill_between(t, 0, 180, where=dark, color="0.6", alpha=0.35, lw=0, label="eclipse")
        if dark.any():
            ax.legend(loc="upper right", fontsize="small", frameon=False)
    ax.set_ylim(0, 180)
    ax.set_ylabel("Sun angle (deg)")
    ax = axes[3]
    m = _channel(result, "dipole_b_am2")
    if m is not None:
        _lines(ax, t, _series("dipole_b_am2", m, n, 3), ["m_x", "m_y", "m_z"])
        ax.legend(loc="upper right", fontsize="small", frameon=False, ncol=3)
    ax.set_ylabel("dipole (A·m²)")
    ax = axes[4]
    mode = _channel(result, "mode")
    if mode is not None and n:
        from adcs.sim import MODE_NAMES

        mm = np.asarray(mode).astype(np.int64)
        codes = sorted({int(c) for c in np.unique(mm)})
        colors = {c: f"C{(c + 4) % 10}" for c in codes}
        change = np.flatnonzero(np.diff(mm)) + 1
        for s0, e0 in zip(np.concatenate(([0], change)), np.concatenate((change, [n]))):
            ax.axvspan(t[s0], t[e0] if e0 < n else t[-1], color=colors[int(mm[s0])], lw=0)
        for c in codes:
            ax.plot([], [], color=colors[c], lw=6, label=MODE_NAMES.get(c, str(c)))
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize="small", frameon=False)
    ax.set_yticks([])
    ax.set_ylabel("mode")
    axes[-1].set_xlabel(f"t ({unit})")
    axes[0].set_title(title)
    for a in axes:
        a.grid(True, alpha=0.3, which="both")
    return _save(fig, path)


def overview(result: Any, out_dir: PathLike, *, prefix: str = "run") -> list[Path]:
    """Every generic figure the channels of ``result`` allow, written to ``out_dir``.

    ``result`` is a mapping or an object with attributes (a simulation result). Channels looked up:
    ``t_s`` (required); ``angles_rad`` or ``q_ob`` (seed A angles are computed from ``q_ob``);
    ``omega_b``/``omega_ib_b``; ``dipole_b_am2``; ``pointing_error_rad``/``phi_rad``;
    ``knowledge_error_deg``; ``mode`` (named by ``mode_names`` when given, else by the flight modes'
    names). A result with ``omega_ib_b`` also gets the one-page :func:`run_summary`
    (``<prefix>_summary.png``: rate with the detumble threshold, knowledge error, Sun angle, dipole, modes).
    Returns the paths written.
    """
    t = _channel(result, "t_s")
    if t is None:
        raise ValueError("`result` has no `t_s` channel")
    out = Path(out_dir)
    paths: list[Path] = []

    def emit(name: str, fig: Figure) -> None:
        p = out / f"{prefix}_{name}.png"
        _save(fig, p)
        paths.append(p)

    angles = _channel(result, "angles_rad")
    q_ob = _channel(result, "q_ob")
    if angles is None and q_ob is not None:
        from adcs.math import angles_seed_a

        angles = angles_seed_a.from_quat(q_ob)[0]
    if angles is not None:
        emit("attitude_angles", attitude_angles(t, angles))
    w = _channel(result, "omega_b", "omega_ib_b")
    if w is not None:
        emit("body_rates", body_rates(t, w))
    m = _channel(result, "dipole_b_am2")
    if m is not None:
        emit("dipoles", dipoles(t, m, max_dipole_am2=_channel(result, "max_dipole_am2")))
    e = _channel(result, "pointing_error_rad", "phi_rad")
    if e is not None:
        emit("pointing_error", pointing_error(t, e))
    ke = _channel(result, "knowledge_error_deg")
    if ke is not None and np.any(np.isfinite(ke)):
        emit(
            "knowledge_error",
            pointing_error(t, np.radians(ke), label="knowledge error Φ", title="Knowledge error"),
        )
    mode = _channel(result, "mode")
    if mode is not None:
        names = result.get("mode_names") if isinstance(result, Mapping) else None
        if names is None:
            from adcs.sim import MODE_NAMES

            names = MODE_NAMES
        emit("mode_timeline", mode_timeline(t, mode, names=names))
    if _channel(result, "omega_ib_b", "omega_b") is not None:
        emit("summary", run_summary(result))
    return paths


# --- Seed A design figures (DIGEST A.7, A.8): adcs.analysis.find_resonance_passages,
# deviation_distribution, required_margin -----------------------------------------------------------------


def resonance_amplitude(
    passages: Mapping[str, Any], p_cr_rad_s: Optional[float] = None, path: Optional[PathLike] = None
) -> Figure:
    """Angle-of-attack amplitude per window (deg) against the longitudinal spin (divided by ``p_cr_rad_s``
    when given) and against ``lambda / omega_tilde``, detected passages marked; ``passages`` is the dict of
    :func:`adcs.analysis.find_resonance_passages`."""
    fig, _ = _figure(2)
    fig.clear()
    ax1, ax2 = fig.subplots(2, 1)
    amp = np.degrees(np.asarray(passages["window_amplitude_rad"], dtype=np.float64))
    spin = np.asarray(passages["window_spin_rad_s"], dtype=np.float64)
    ps = np.asarray(passages["passage_spin_rad_s"], dtype=np.float64)
    scale = 1.0 if p_cr_rad_s is None else 1.0 / p_cr_rad_s
    ax1.plot(spin * scale, amp, ".-", lw=0.8)
    for x in ps:
        ax1.axvline(x * scale, color="C3", lw=0.8)
    if p_cr_rad_s is not None:
        ax1.axvline(1.0, color="k", ls="--", lw=0.8)
    ax1.set_xlabel("spin / p_cr (A-u10)" if p_cr_rad_s is not None else "spin (rad/s)")
    ax1.set_ylabel("max angle of attack (deg)")
    wt = np.asarray(passages["window_omega_tilde_rad_s"], dtype=np.float64)
    lam = np.asarray(passages["window_lambda_rad_s"], dtype=np.float64)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(wt > 0, lam / wt, np.nan)
    ax2.plot(ratio, amp, ".", ms=4)
    ax2.set_xlabel("lambda / omega_tilde")
    ax2.set_ylabel("max angle of attack (deg)")
    return _save(fig, path)


def deviation_distribution(
    dist: Mapping[str, Any],
    closed_form: Optional[ArrayLike] = None,
    path: Optional[PathLike] = None,
) -> Figure:
    """Empirical distribution of the maximum deviation (deg) with its DKW band, from the dict of
    :func:`adcs.analysis.deviation_distribution`; ``closed_form``: a reference CDF at ``x_rad``."""
    fig, (ax,) = _figure(1, height=3.5)
    x = np.degrees(np.asarray(dist["x_rad"], dtype=np.float64))
    ax.fill_between(x, dist["lower"], dist["upper"], step="post", alpha=0.3, label="DKW band")
    ax.step(x, dist["ecdf"], where="post", label="Monte Carlo")
    if closed_form is not None:
        ax.plot(x, np.asarray(closed_form, dtype=np.float64), "k--", lw=1, label="closed form")
    ax.set_xlabel("max deviation (deg)")
    ax.set_ylabel("probability")
    ax.legend(loc="lower right")
    return _save(fig, path)


def nomogram(
    d: Mapping[str, Any], xlabel: str = "static margin (m)", path: Optional[PathLike] = None
) -> Figure:
    """Deviation quantile curves (deg) against the design parameter, one per probability level, from the
    dict of :func:`adcs.analysis.required_margin`."""
    fig, (ax,) = _figure(1, height=3.5)
    v = np.asarray(d["values"], dtype=np.float64)
    for lvl, c in zip(d["levels"], np.asarray(d["curves_rad"], dtype=np.float64)):
        ax.plot(v, np.degrees(c), "o-", label=f"P = {lvl:g}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("deviation not exceeded (deg)")
    ax.set_yscale("log")
    ax.legend()
    return _save(fig, path)


# --- Seed A analysis figures (DIGEST A.6) ---------------------------------------------------------------

_REGION_NAMES = {
    1: "1 one-axis aerodynamic",
    2: "2 three-axis aero-gravitational",
    3: "3 gravitational",
    4: "4 gravitational-aerodynamic",
}


def dominance_map(
    maps: Mapping[str, Mapping[str, Any]],
    path: Optional[PathLike] = None,
    *,
    title: str = "",
) -> Figure:
    """Seed A Fig. 2: regions of :func:`adcs.analysis.dominance_map` in the plane of altitude (km) and
    relative static margin (log scale). ``maps`` is ``{label: map}``; the first is shaded by region, every
    map's boundaries (R = f, 1, 1/f) are drawn (solid, dashed, dotted for the 1st, 2nd, 3rd map)."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    fig, (ax,) = _figure(1, height=5.0)
    styles = ["-", "--", ":", "-."]
    cmap = ListedColormap(["#cfe3f7", "#e3f0d3", "#f7e1c8", "#eadcf2"])
    for k, (label, m) in enumerate(maps.items()):
        h_km = np.asarray(m["altitudes_m"], dtype=np.float64) / 1e3
        dx = np.asarray(m["margins"], dtype=np.float64)
        if k == 0:
            reg = np.asarray(m["region"], dtype=np.float64)
            ax.pcolormesh(h_km, dx, reg.T, cmap=cmap, vmin=0.5, vmax=4.5, shading="nearest")
        b = np.asarray(m["boundary_margins"], dtype=np.float64)
        for j, c in enumerate(["#1f4e79", "#333333", "#8b3a0f"]):
            ax.plot(h_km, b[:, j], styles[k % len(styles)], color=c, lw=1.4, label=f"{label}: R = {['f', '1', '1/f'][j]}")
    ax.set_yscale("log")
    first = next(iter(maps.values()))
    ax.set_ylim(float(np.min(first["margins"])), float(np.max(first["margins"])))
    ax.set_xlabel("altitude H (km)")
    ax.set_ylabel("relative static margin |x_d| / l_x")
    handles = [Patch(color=cmap(i - 1), label=_REGION_NAMES[i]) for i in (1, 2, 4, 3)]
    leg1 = ax.legend(handles=handles, loc="upper left", fontsize=8, title="regions (first map)")
    ax.add_artist(leg1)
    ax.legend(loc="lower right", fontsize=7, ncol=len(maps))
    if title:
        ax.set_title(title)
    return _save(fig, path)


def equilibria_sphere(df: Any, path: Optional[PathLike] = None, *, title: str = "") -> Figure:
    """The equilibria of :func:`adcs.analysis.equilibria` in the plane of precession psi and angle of
    attack alpha (deg), marked by stability (filled: linearly stable)."""
    fig, (ax,) = _figure(1, height=4.0)
    psi = np.asarray(df["psi_deg"], dtype=np.float64)
    alpha = np.asarray(df["alpha_deg"], dtype=np.float64)
    stable = np.asarray(df["stable"], dtype=bool)
    ax.scatter(psi[stable], alpha[stable], c="#1f4e79", label="linearly stable (marginal)")
    ax.scatter(psi[~stable], alpha[~stable], facecolors="none", edgecolors="#8b3a0f", label="unstable")
    ax.set_xlabel("psi (deg)")
    ax.set_ylabel("alpha (deg)")
    ax.set_ylim(-5, 185)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return _save(fig, path)
# --- Campaign plots (adcs.monte_carlo tables; docs/monte-carlo.md) ----------------------------------------
# A campaign table is the ``pandas.DataFrame`` of :func:`adcs.monte_carlo` (``Campaign.table``) or of
# :func:`adcs.read_campaign`: one row per run. A run that never reached 1°/s has ``time_to_1deg_s`` NaN and is
# censored at its ``simulated_s``: the CDF below stays under 1 by the censored fraction, and the scatter draws
# those runs at their duration with open markers, never dropping them.

__all__ += ["campaign_scatter", "detumble_cdf", "failure_table"]


def _columns_of(table: Any, *names: str) -> None:
    """Refuses a table without the campaign columns ``names`` (naming the first missing one)."""
    have = getattr(table, "columns", None)
    if have is None:
        raise ValueError(f"`table` must be a campaign table (a pandas.DataFrame), not {type(table).__name__}")
    for c in names:
        if c not in have:
            raise ValueError(f"`{c}` is not a column of the table; a campaign table from adcs.monte_carlo has it")


def _numeric(table: Any, c: str) -> NDArray[np.float64]:
    try:
        return np.asarray(table[c], dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(
            f"`{c}` is not a numeric column (it holds e.g. {table[c].iloc[0]!r}); plot a number against a number"
        ) from None


def _censored(table: Any) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.float64]]:
    _columns_of(table, "time_to_1deg_s", "simulated_s")
    t = np.asarray(table["time_to_1deg_s"], dtype=np.float64)
    sim = np.asarray(table["simulated_s"], dtype=np.float64)
    return t, ~np.isfinite(t), sim


def detumble_cdf(table: Any, path: Optional[PathLike] = None, *, orbit_period_s: Optional[float] = None) -> Figure:
    """Empirical CDF of the time to |ω| < 1°/s over all runs (Kaplan–Meier, so censored runs count in the
    denominator): the curve ends at the fraction detumbled, and the censored runs are marked at their
    duration ("≥ T"). With ``orbit_period_s`` (a finite period > 0 s) the time axis is in orbits."""
    if orbit_period_s is not None and (
        isinstance(orbit_period_s, bool)
        or not isinstance(orbit_period_s, (int, float, np.floating, np.integer))
        or not (math.isfinite(float(orbit_period_s)) and orbit_period_s > 0)
    ):
        raise ValueError(f"orbit_period_s = {orbit_period_s!r}: allowed a finite period > 0 s, or None for seconds")
    t, cens, sim = _censored(table)
    n = t.size
    fig, (ax,) = _figure(1, height=3.6)
    scale, unit = (orbit_period_s, "orbits") if orbit_period_s else (1.0, "s")
    if n:
        obs_t = np.where(cens, sim, t)
        order = np.lexsort((cens, obs_t))
        surv, at_risk = 1.0, n
        xs, ys = [0.0], [0.0]
        for i in order:
            if not cens[i]:
                surv *= 1.0 - 1.0 / at_risk
                xs.append(obs_t[i] / scale)
                ys.append(1.0 - surv)
            at_risk -= 1
        ax.step(xs, ys, where="post", color="C0", lw=1.5, label=f"detumbled ({int(np.sum(~cens))} of {n})")
        if cens.any():
            tc = sim[cens] / scale
            ax.plot(tc, np.full(tc.size, ys[-1]), "x", color="C3", label=f"censored: ≥ duration ({int(cens.sum())})")
    ax.set_ylim(0.0, 1.02)
    ax.set_xlabel(f"time to |ω| < 1°/s [{unit}]")
    ax.set_ylabel("fraction of runs detumbled [-]")
    ax.set_title("Detumbling time, empirical CDF (censored runs counted)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")
    return _save(fig, path)


def campaign_scatter(
    table: Any, x: str, y: str = "time_to_1deg_s", path: Optional[PathLike] = None, *, x_label: Optional[str] = None
) -> Figure:
    """Scatter of outcome column ``y`` against dispersed input ``x`` (e.g. ``"initial_rate_deg_s"``,
    ``"inertia_scale_x"``). For ``y = "time_to_1deg_s"`` the runs that never detumbled are drawn at their
    duration with open markers (censored: at least that long)."""
    for c in (x, y):
        if c not in table.columns:
            raise ValueError(f"`{c}` is not a column of the campaign table; columns: {', '.join(table.columns)}")
    xv, yv = _numeric(table, x), _numeric(table, y)
    fig, (ax,) = _figure(1, height=3.6)
    if y == "time_to_1deg_s":
        _, cens, sim = _censored(table)
        ax.plot(xv[~cens], yv[~cens], "o", ms=4, color="C0", label="detumbled")
        if cens.any():
            ax.plot(xv[cens], sim[cens], "o", ms=5, mfc="none", color="C3", label="censored (≥ duration)")
        ax.legend(loc="best", fontsize="small")
    else:
        ax.plot(xv, yv, "o", ms=4, color="C0")
    ax.set_xlabel(x_label or x)
    ax.set_ylabel(y)
    ax.set_title(f"{y} against {x}")
    ax.grid(True, alpha=0.3)
    return _save(fig, path)


def failure_table(table: Any, path: Optional[PathLike] = None) -> tuple[Any, Figure]:
    """Runs grouped by what failed (``failed_rods``, ``mag_failure``, ``gyro_failure``; ``"-"`` for
    healthy): runs, detumbled (with the fraction), Kaplan–Meier median time to 1°/s (s; ``≥ T`` when fewer
    than half detumbled), runs ending in SAFE and FDIR declarations. Returns ``(DataFrame, Figure)``; the
    figure draws the table."""
    from adcs.campaign import campaign_stats

    pd = importlib.import_module("pandas")
    keys = ["failed_rods", "mag_failure", "gyro_failure"]
    declared_cols = ["rod_x_declared_s", "rod_y_declared_s", "rod_z_declared_s", "mag_declared_s", "gyro_declared_s"]
    _columns_of(table, *keys, "final_mode", "time_to_1deg_s", "simulated_s", "final_rate_deg_s", *declared_cols)
    df = table.copy()
    for k in keys:
        df[k] = df[k].fillna("").replace("", "-")
    rows = []
    for (rods, mag, gyro), g in df.groupby(keys, sort=True):
        st = campaign_stats(g)
        med = st["median_time_to_1deg_s"]
        med_s = "-" if med is None else (f"{med['s']:.0f}" if med["kind"] == "at" else f"≥ {med['s']:.0f}")
        declared = (
            int(g[["rod_x_declared_s", "rod_y_declared_s", "rod_z_declared_s"]].notna().any(axis=1).sum()),
            int(g["mag_declared_s"].notna().sum()),
            int(g["gyro_declared_s"].notna().sum()),
        )
        rows.append(
            {
                "failed_rods": rods,
                "mag_failure": mag,
                "gyro_failure": gyro,
                "runs": len(g),
                "detumbled": st["detumbled"],
                "fraction_detumbled": st["fraction_detumbled"],
                "median_time_to_1deg_s": med_s,
                "end_in_safe": int((g["final_mode"] == "safe").sum()),
                "rod_declared": declared[0],
                "mag_declared": declared[1],
                "gyro_declared": declared[2],
            }
        )
    columns = keys + ["runs", "detumbled", "fraction_detumbled", "median_time_to_1deg_s", "end_in_safe"]
    columns += ["rod_declared", "mag_declared", "gyro_declared"]
    out = pd.DataFrame(rows, columns=columns)
    fig, (ax,) = _figure(1, height=0.35 * (len(out) + 2))
    ax.axis("off")
    if len(out):
        cells = [
            [str(v) if not isinstance(v, float) else f"{v:.2f}" for v in r] for r in out.itertuples(index=False)
        ]
        tab = ax.table(cellText=cells, colLabels=list(out.columns), loc="center", cellLoc="center")
        tab.auto_set_font_size(False)
        tab.set_fontsize(6.5)
    ax.set_title("Campaign by failure (median time to 1°/s in s, censored runs counted)")
    return out, _save(fig, path)


# --- Figure sets of a closed-loop run, one call each (README, docs/figures) ------------------------------

__all__ += ["detumble_figure_set", "seed_b_figure_set", "equilibria_on_sphere"]

#: Seed B's reported bounds (DIGEST B.6, Part E item 24): |ω_i| < 0.01 deg/s, φ < 20 deg.
SEED_B_RATE_BOUND_DEG_S = 0.01
SEED_B_PHI_BOUND_DEG = 20.0


def _need(result: Any, *names: str) -> NDArray[Any]:
    v = _channel(result, *names)
    if v is None:
        raise ValueError(f"`result` has no `{names[0]}` channel (a SimulationResult or a mapping with it)")
    return v


def _write_set(figs: dict[str, Figure], out_dir: Optional[PathLike], prefix: str) -> dict[str, Figure]:
    if out_dir is not None:
        for name, fig in figs.items():
            _save(fig, Path(out_dir) / f"{prefix}_{name}.png")
    return figs


def _shade_eclipse(ax: Axes, t: NDArray[np.float64], result: Any) -> None:
    lit = _channel(result, "sunlit")
    if lit is None or not t.size:
        return
    dark = np.asarray(lit, dtype=np.float64) < 1.0
    if dark.any():
        ax.fill_between(t, 0, 1, where=dark, transform=ax.get_xaxis_transform(), color="0.6", alpha=0.3,
                        lw=0, label="eclipse")


def seed_b_figure_set(
    result: Any,
    *,
    out_dir: Optional[PathLike] = None,
    prefix: str = "seed_b",
    title: str = "",
) -> dict[str, Figure]:
    """Seed B's figure set (DIGEST B.6, Figs. 1–4 of the preprint, and the CZ-frame quaternion) from one
    closed-loop run, e.g. ``adcs.simulate("sun-pointing-gyrostat")`` (six days).

    ``result``: a :class:`adcs.SimulationResult` or a mapping with its channels ``t_s`` (s), ``q_zb`` (body →
    CZ, wxyz), ``q_gb`` (body → Greenwich), ``sun_g`` (Sun direction, Greenwich axes), ``omega_b`` (rad/s,
    body) and ``dipole_b_am2`` (A·m², body); ``sunlit`` (optional) shades the eclipses.

    Returns ``{name: Figure}`` in the paper's order, names
    ``fig1_gamma_delta_beta`` (γ, δ, β of the body in CZ, deg; three panels),
    ``fig2_alpha1_alpha2_phi`` (Sun deviations α₁, α₂, φ of Ox₂ by (B-u12), deg, with the paper's
    φ < 20° bound; three panels), ``fig3_omega`` (ω₁, ω₂, ω₃ in deg/s with the paper's ±0.01 deg/s; three
    panels), ``fig4_dipole`` (L₁, L₂, L₃, A·m²; three panels) and ``q_zb`` (the four components; one panel).
    With ``out_dir`` each is also written as ``<out_dir>/<prefix>_<name>.png``.
    """
    from adcs.math import angles_seed_b

    t_raw = _need(result, "t_s")
    t, unit = _time(t_raw)
    n = t.size
    q_zb = _series("q_zb", _need(result, "q_zb"), n, 4)
    gdb = np.degrees(angles_seed_b.from_quat(q_zb)[0])
    a1, a2, phi = sun_deviation_angles(_series("q_gb", _need(result, "q_gb"), n, 4),
                                       _series("sun_g", _need(result, "sun_g"), n, 3))
    aap = np.degrees(np.stack([a1, a2, phi], axis=1))
    w = np.degrees(_series("omega_b", _need(result, "omega_b", "omega_ib_b"), n, 3))
    m = _series("dipole_b_am2", _need(result, "dipole_b_am2"), n, 3)
    lead = f"{title}: " if title else ""

    def panels(y: NDArray[np.float64], labels: Sequence[str], unit_y: str, fig_title: str,
               bound: Optional[Sequence[Optional[float]]] = None) -> Figure:
        fig, axes = _figure(3, height=1.6)
        for k, ax in enumerate(axes):
            ax.plot(t, y[:, k], "k-", lw=0.6)
            b = None if bound is None else bound[k]
            if b is not None:
                ax.axhline(b, color="r", ls="--", lw=0.8)
                if k < 2 or unit_y == "deg/s":
                    ax.axhline(-b, color="r", ls="--", lw=0.8)
            _shade_eclipse(ax, t, result)
            ax.set_ylabel(f"{labels[k]} ({unit_y})")
            ax.grid(True, alpha=0.3)
        axes[0].set_title(lead + fig_title)
        axes[-1].set_xlabel(f"t ({unit})")
        return fig

    rb = SEED_B_RATE_BOUND_DEG_S
    figs = {
        "fig1_gamma_delta_beta": panels(gdb, ("γ", "δ", "β"), "deg", "Fig. 1: attitude in CZ, angles γ, δ, β"),
        "fig2_alpha1_alpha2_phi": panels(
            aap, ("α₁", "α₂", "φ"), "deg", "Fig. 2: Sun deviations of Ox₂ (red: the paper's φ < 20°)",
            bound=(None, None, SEED_B_PHI_BOUND_DEG),
        ),
        "fig3_omega": panels(w, ("ω₁", "ω₂", "ω₃"), "deg/s", "Fig. 3: body rates (red: the paper's ±0.01°/s)",
                             bound=(rb, rb, rb)),
        "fig4_dipole": panels(m, ("L₁", "L₂", "L₃"), "A·m²", "Fig. 4: commanded dipole"),
    }
    fig, (ax,) = _figure(1, height=2.6)
    for k, c in enumerate("wxyz"):
        ax.plot(t, q_zb[:, k], lw=0.6, label=f"q_{c}")
    ax.set_ylim(-1.05, 1.05)
    ax.set_ylabel("q_zb (body → CZ)")
    ax.set_xlabel(f"t ({unit})")
    ax.set_title(lead + "attitude quaternion in the CZ frame (scalar first)")
    ax.legend(loc="upper right", fontsize="small", ncol=4)
    ax.grid(True, alpha=0.3)
    figs["q_zb"] = fig
    return _write_set(figs, out_dir, prefix)


def detumble_figure_set(
    result: Any,
    *,
    detumble_threshold_deg_s: Optional[float] = None,
    max_dipole_am2: Optional[ArrayLike] = None,
    out_dir: Optional[PathLike] = None,
    prefix: str = "detumble",
    title: str = "",
) -> dict[str, Figure]:
    """A detumble run's figure set from one closed-loop run, e.g. ``adcs.simulate("detumble-3u")``.

    ``result``: a :class:`adcs.SimulationResult` or a mapping with ``t_s`` (s), ``omega_ib_b`` (rad/s,
    body), ``dipole_b_am2`` (A·m², body) and ``mode``; optional ``dipole_applied_b_am2``,
    ``knowledge_error_deg``, ``sun_angle_deg``, ``sunlit`` and ``summary`` (its ``time_to_1deg_s`` is marked).
    ``detumble_threshold_deg_s`` defaults to 1 deg/s (the shipped scenarios' ``fsw.detumble_exit_deg_s``);
    ``max_dipole_am2`` (scalar or 3) draws the actuator limits.

    Returns ``{name: Figure}``: ``rate`` (|ω| on a log axis with the threshold and the time it was reached,
    then ω₁, ω₂, ω₃; two panels), ``dipole`` (commanded, and applied dashed when given, per axis; three
    panels), ``mode`` (flight modes by name, knowledge error (deg, log) and Sun angle (deg) with eclipses
    shaded; three panels). With ``out_dir`` each is also written as ``<out_dir>/<prefix>_<name>.png``.
    """
    from adcs.sim import MODE_NAMES

    t_raw = _need(result, "t_s")
    t, unit = _time(t_raw)
    n = t.size
    scale = {"s": 1.0, "min": 60.0, "h": 3600.0, "days": 86400.0}[unit]
    w = np.degrees(_series("omega_ib_b", _need(result, "omega_ib_b", "omega_b"), n, 3))
    m = _series("dipole_b_am2", _need(result, "dipole_b_am2"), n, 3)
    mode = np.asarray(_need(result, "mode")).astype(np.int64)
    if mode.shape != (n,):
        raise ValueError(f"`mode` must have shape ({n},) to match `t_s`; got {mode.shape}")
    thr = 1.0 if detumble_threshold_deg_s is None else float(detumble_threshold_deg_s)
    summ = result.get("summary") if isinstance(result, Mapping) else getattr(result, "summary", None)
    t_det = summ.get("time_to_1deg_s") if isinstance(summ, Mapping) else None
    lead = f"{title}: " if title else ""

    fig_r, (ax0, ax1) = _figure(2, height=2.2)
    wn = np.linalg.norm(w, axis=1)
    ax0.semilogy(t, np.where(wn > 0, wn, np.nan), "k-", lw=0.8, label="|ω|")
    ax0.axhline(thr, color="r", ls="--", lw=0.8, label=f"{thr:g} deg/s")
    if isinstance(t_det, (int, float)) and np.isfinite(t_det):
        ax0.axvline(t_det / scale, color="C2", lw=0.8, label=f"below 1 deg/s at {t_det:.0f} s")
    ax0.set_ylabel("|ω| (deg/s)")
    ax0.legend(loc="upper right", fontsize="small")
    ax0.set_title(lead + "body rate, truth")
    _lines(ax1, t, w, ("ω₁", "ω₂", "ω₃"))
    ax1.set_ylabel("ω (deg/s, body)")
    ax1.legend(loc="upper right", fontsize="small", ncol=3)
    ax1.set_xlabel(f"t ({unit})")
    for a in (ax0, ax1):
        a.grid(True, alpha=0.3, which="both")

    fig_m, axes = _figure(3, height=1.5)
    applied = _channel(result, "dipole_applied_b_am2")
    ok_applied = applied is not None and np.asarray(applied).shape == (n, 3) and np.isfinite(applied).any()
    lim = None if max_dipole_am2 is None else np.broadcast_to(np.asarray(max_dipole_am2, float), (3,))
    for k, ax in enumerate(axes):
        ax.plot(t, m[:, k], lw=0.6, color="C0", label="commanded")
        if ok_applied:
            ax.plot(t, np.asarray(applied, dtype=np.float64)[:, k], "--", lw=0.6, color="C1", label="applied")
        if lim is not None:
            ax.axhline(lim[k], color="r", ls=":", lw=0.8)
            ax.axhline(-lim[k], color="r", ls=":", lw=0.8)
        ax.set_ylabel(f"m{'xyz'[k]} (A·m²)")
        ax.grid(True, alpha=0.3)
    if ok_applied:
        axes[0].legend(loc="upper right", fontsize="small", ncol=2)
    axes[0].set_title(lead + "magnetorquer dipole (body)")
    axes[-1].set_xlabel(f"t ({unit})")

    fig_s, (axm, axk, axs) = _figure(3, height=1.5)
    codes = sorted({int(c) for c in np.unique(mode)}) if n else []
    colors = {c: f"C{(c + 4) % 10}" for c in codes}
    if n:
        change = np.flatnonzero(np.diff(mode)) + 1
        for s0, e0 in zip(np.concatenate(([0], change)), np.concatenate((change, [n]))):
            axm.axvspan(t[s0], t[e0] if e0 < n else t[-1], color=colors[int(mode[s0])], lw=0)
        for c in codes:
            axm.plot([], [], color=colors[c], lw=6, label=MODE_NAMES.get(c, str(c)))
        axm.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize="small", frameon=False)
    axm.set_yticks([])
    axm.set_ylabel("mode")
    axm.set_title(lead + "flight mode, knowledge and Sun")
    ke = _channel(result, "knowledge_error_deg")
    if ke is not None and np.any(np.isfinite(ke)):
        kv = np.asarray(ke, dtype=np.float64)
        axk.semilogy(t, np.where(kv > 0, kv, np.nan), lw=0.8, color="C1")
    else:
        axk.text(0.5, 0.5, "no estimate (perfect knowledge or none valid)", transform=axk.transAxes,
                 ha="center", va="center", fontsize="small")
    axk.set_ylabel("knowledge\nerror (deg)")
    sa = _channel(result, "sun_angle_deg")
    if sa is not None:
        axs.plot(t, _series("sun_angle_deg", sa, n, None), lw=0.8, color="C2")
    _shade_eclipse(axs, t, result)
    axs.set_ylim(0, 180)
    axs.set_ylabel("Sun angle (deg)")
    axs.set_xlabel(f"t ({unit})")
    for a in (axk, axs):
        a.grid(True, alpha=0.3, which="both")
    return _write_set({"rate": fig_r, "dipole": fig_m, "mode": fig_s}, out_dir, prefix)


def equilibria_on_sphere(df: Any, path: Optional[PathLike] = None, *, title: str = "") -> Figure:
    """The equilibria of :func:`adcs.analysis.equilibria` on the attitude sphere (DIGEST A.5): the body's
    long axis ``x`` in the orbital frame (X velocity, Z radial up) for each equilibrium, as points on the
    unit sphere (filled: linearly stable; open: unstable), next to the same equilibria in the plane of
    precession ψ and angle of attack α (deg). Two panels: a 3D sphere and the ψ–α plane."""
    from matplotlib.figure import Figure

    from adcs.math import quat

    q = np.asarray(df[["q_w", "q_x", "q_y", "q_z"]].to_numpy(), dtype=np.float64)
    stable = np.asarray(df["stable"], dtype=bool)
    x_o = quat.rotate(q, np.tile([1.0, 0.0, 0.0], (q.shape[0], 1))) if q.size else np.zeros((0, 3))
    fig = Figure(figsize=(10.0, 4.6), dpi=_DPI, layout="constrained")
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 37), np.linspace(0, np.pi, 19))
    ax3.plot_wireframe(np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v), color="0.8", lw=0.4)
    for axis, lab in zip(np.eye(3), ("X (velocity)", "Y (normal)", "Z (up)")):
        ax3.plot(*np.stack([-1.25 * axis, 1.25 * axis], 1), color="0.4", lw=0.8)
        ax3.text(*(1.35 * axis), lab, fontsize=7)
    ax3.scatter(*x_o[stable].T, color="#1f4e79", s=30, depthshade=False, label="linearly stable (marginal)")
    ax3.scatter(*x_o[~stable].T, facecolors="none", edgecolors="#8b3a0f", s=30, depthshade=False,
                label="unstable")
    ax3.set_box_aspect((1, 1, 1))
    ax3.set_xlabel("X")
    ax3.set_ylabel("Y")
    ax3.set_zlabel("Z")
    ax3.set_title("body x axis in the orbital frame", fontsize=9)
    ax3.legend(loc="upper left", fontsize=7)
    ax2 = fig.add_subplot(1, 2, 2)
    psi = np.asarray(df["psi_deg"], dtype=np.float64)
    alpha = np.asarray(df["alpha_deg"], dtype=np.float64)
    ax2.scatter(psi[stable], alpha[stable], c="#1f4e79", label="linearly stable (marginal)")
    ax2.scatter(psi[~stable], alpha[~stable], facecolors="none", edgecolors="#8b3a0f", label="unstable")
    ax2.set_xlabel("ψ (deg)")
    ax2.set_ylabel("α (deg)")
    ax2.set_ylim(-5, 185)
    ax2.grid(True, alpha=0.3)
    ax2.set_title(f"{len(psi)} equilibria, {int(stable.sum())} linearly stable", fontsize=9)
    if title:
        fig.suptitle(title)
    return _save(fig, path)
