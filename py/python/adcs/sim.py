"""Closed-loop simulation from Python: the same ``adcs-sim`` code the CLI runs, GIL released while it runs.

``simulate(scenario)`` takes a path (``str`` ending in ``.toml`` or :class:`pathlib.Path`), a TOML string or a
dict with the scenario's keys, and returns a :class:`SimulationResult` with numpy arrays per channel, the
summary and the MCAP path when ``out`` was given.
"""

from __future__ import annotations

import importlib
import json
import os
import pathlib
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np
from numpy.typing import NDArray

from adcs import _adcs

__all__ = ["ScenarioLike", "SimulationResult", "simulate"]

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _kind(scenario: ScenarioLike) -> Tuple[str, str]:
    if isinstance(scenario, Mapping):
        try:
            return "json", json.dumps(scenario, allow_nan=False)
        except ValueError as e:  # NaN/Inf cannot be a scenario value
            raise _adcs.ScenarioError(f"scenario dict: non-finite number ({e})") from None
    if isinstance(scenario, os.PathLike):
        return "path", os.fspath(scenario)
    if isinstance(scenario, str):
        if "\n" not in scenario and scenario.strip().endswith(".toml"):
            return "path", scenario
        return "toml", scenario
    raise TypeError(f"scenario must be a path, a TOML string or a dict, not {type(scenario).__name__}")


class SimulationResult:
    """Result of :func:`simulate`: ``summary`` (dict), numpy arrays per channel at the log rate (``t_s``,
    ``q_ib``, ``omega_ib_b`` (= ``omega_b``), ``q_est_ib``, ``dipole_b_am2``, ``mode``, ``sun_angle_deg``,
    ``sunlit``, and for seed B's figures ``q_zb`` (body → CZ), ``q_gb`` (body → Greenwich), ``sun_g``), ``mcap``
    path."""

    summary: Dict[str, Any]
    mcap: Optional[pathlib.Path]
    t_s: NDArray[np.float64]
    q_ib: NDArray[np.float64]
    omega_ib_b: NDArray[np.float64]
    q_est_ib: NDArray[np.float64]
    dipole_b_am2: NDArray[np.float64]
    mode: NDArray[np.uint8]
    sun_angle_deg: NDArray[np.float64]
    sunlit: NDArray[np.float64]
    q_zb: NDArray[np.float64]
    q_gb: NDArray[np.float64]
    sun_g: NDArray[np.float64]
    omega_b: NDArray[np.float64]

    def __init__(self, summary: Dict[str, Any], series: Mapping[str, Any], mcap: Optional[str]) -> None:
        # `series` holds numpy arrays built in Rust over the simulator's own buffers (``np.asarray`` and
        # ``reshape`` below are then views, no copy); lists (an older or hand-made series) work too.
        self.summary = summary
        self.mcap = pathlib.Path(mcap) if mcap else None
        self.t_s = np.asarray(series["t_s"], dtype=np.float64)
        n = self.t_s.shape[0]
        self.q_ib = np.asarray(series["q_ib"], dtype=np.float64).reshape(n, 4)
        self.omega_ib_b = np.asarray(series["omega_ib_b"], dtype=np.float64).reshape(n, 3)
        self.q_est_ib = np.asarray(series["q_est_ib"], dtype=np.float64).reshape(n, 4)
        self.dipole_b_am2 = np.asarray(series["dipole_b_am2"], dtype=np.float64).reshape(n, 3)
        self.mode = np.asarray(series["mode"], dtype=np.uint8)
        self.sun_angle_deg = np.asarray(series["sun_angle_deg"], dtype=np.float64)
        self.sunlit = np.asarray(series["sunlit"], dtype=np.float64)
        self.q_zb = np.asarray(series["q_zb"], dtype=np.float64).reshape(n, 4)
        self.q_gb = np.asarray(series["q_gb"], dtype=np.float64).reshape(n, 4)
        self.sun_g = np.asarray(series["sun_g"], dtype=np.float64).reshape(n, 3)
        self.omega_b = self.omega_ib_b

    def to_pandas(self) -> Any:
        """The series as a ``pandas.DataFrame`` indexed by time (needs pandas)."""
        pd: Any = importlib.import_module("pandas")  # optional dependency

        cols: Dict[str, Any] = {}
        for name, width in (("q_ib", 4), ("omega_ib_b", 3), ("q_est_ib", 4), ("dipole_b_am2", 3)):
            arr = getattr(self, name)
            for k in range(width):
                cols[f"{name}_{k}"] = arr[:, k]
        cols["mode"] = self.mode
        cols["sun_angle_deg"] = self.sun_angle_deg
        cols["sunlit"] = self.sunlit
        return pd.DataFrame(cols, index=pd.Index(self.t_s, name="t_s"))


def simulate(
    scenario: ScenarioLike,
    *,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    duration_s: Optional[float] = None,
    seed: Optional[int] = None,
    series: bool = True,
    mc_run: Optional[Tuple[int, int]] = None,
) -> SimulationResult:
    """Runs ``scenario`` end to end (see the module doc); raises :class:`adcs.ScenarioError` for a bad scenario
    (the message names the field and the allowed range) and :class:`adcs.SimulationError` if the run fails.

    ``series=False`` skips recording the per-sample channels (the arrays are then empty; the summary and the
    MCAP are unchanged): the run then costs what the CLI's does. Recording them costs about 10 % of an 8 h
    detumbling run (28 800 samples), spent in the simulator deriving ``q_zb``, ``q_gb`` and ``sun_g``, not in
    the hand-over to numpy, which takes over the simulator's buffers without copying.

    ``mc_run=(seed, i)`` replays run ``i`` of the campaign ``adcs.monte_carlo(scenario, runs, seed=seed,
    duration_s=duration_s)`` exactly (its draws and its noise; give the campaign's ``duration_s``, which applies
    before the draws) with its full time series; not together with ``seed``."""
    kind, text = _kind(scenario)
    summary, arrays, mcap = _adcs.sim_run(
        kind, text, os.fspath(out) if out is not None else None, duration_s, seed, series, mc_run
    )
    return SimulationResult(json.loads(summary), arrays, mcap)

