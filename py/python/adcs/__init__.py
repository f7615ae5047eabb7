"""``adcs``: the flight code of the adcs attitude determination and control library, from Python.

The functions and classes here call the Rust code that flies (``adcs-core``) through a pyo3 extension
(``adcs._adcs``); numpy arrays in and out, SI units, radians, quaternions scalar first ``(w, x, y, z)``
(Hamilton, ``q_ab`` maps b-components to a).

* :mod:`adcs.math` (also as ``adcs.quat``, ``adcs.dcm``, ...): quaternions, Φ, propagation, DCMs, the
  seeds' angle sets, vectorised over leading axes.
* :class:`~adcs.math.propagate.AttitudePropagator`: fixed-step propagation sample by sample (the shape
  every law wrapper has: validated config + state + ``step``).
* :mod:`adcs.control` (:class:`Bdot`, ``Status``), :mod:`adcs.actuation` (dipole allocation): the flight
  laws, each a class with ``step``.
* :mod:`adcs.guidance`: seed A's quintic programs, inverse dynamics, re-planning, Fourier programmes.
* :mod:`adcs.estimation` (:func:`~adcs.estimation.triad`, :func:`~adcs.estimation.quest`,
  :class:`Mekf`): the attitude estimators; :mod:`adcs.models`: IGRF field and Sun, vectorised.
* :mod:`adcs.sim` (:func:`simulate`, :func:`scenario`, :func:`read_mcap`): closed-loop runs of the
  simulator; :mod:`adcs.time` (calendar, ``datetime`` ↔ epoch), :mod:`adcs.frames` (geodetic, ECI ↔ ECEF,
  LVLH, NED), :mod:`adcs.attitude` (the 12 Euler sequences, MRPs, TRIAD/QUEST over a time series).
* :mod:`adcs.plot`: matplotlib figures (imported on use; needs ``matplotlib``); :mod:`adcs.types`: the
  ``precision`` literal and the ``TypedDict`` of every dict returned.

Every class reports as ``__module__`` the module it is documented in (``adcs.control.Bdot``); the
top-level names are re-exports. A measurement passed as ``None`` to a ``step`` is absent or untrusted:
the flight code sees it as invalid and says so in the output's status.

Errors: :class:`AdcsError` is the base; :class:`ConfigError` and :class:`InputError` are ``ValueError``
subclasses whose message names the field, :class:`SimulationError` a ``RuntimeError``.

Sources: seed A is Barinova et al., *Features of dynamics and some problems of attitude control of
nanosatellites in low orbits*, Giroskopiya i Navigatsiya 31(3), 2023 (sections and equations as numbered in
the project's DIGEST).
"""

from adcs._adcs import (
    AdcsError,
    AttitudePropagator,
    ConfigError,
    InputError,
    ScenarioError,
    SimulationError,
    __version__,
)
from adcs import actuation, control, estimation, guidance, models, types
from adcs import params
from adcs._adcs import Bdot, DipoleCommand, Mekf
from adcs.math import angles_seed_a, angles_seed_b, dcm, propagate, quat, vector
from adcs.sim import SimulationResult, simulate
from adcs.campaign import Campaign, monte_carlo, read_campaign
from adcs import attitude, frames, time
from adcs.sim import read_mcap, scenario, scenario_names

__all__ = [
    "Campaign",
    "read_campaign",
    "SimulationResult",
    "monte_carlo",
    "simulate",
    "attitude",
    "frames",
    "read_mcap",
    "scenario",
    "scenario_names",
    "time",
    "AdcsError",
    "AttitudePropagator",
    "Bdot",
    "ConfigError",
    "DipoleCommand",
    "Mekf",
    "InputError",
    "ScenarioError",
    "SimulationError",
    "__version__",
    "actuation",
    "params",
    "angles_seed_a",
    "angles_seed_b",
    "control",
    "dcm",
    "estimation",
    "guidance",
    "models",
    "plot",
    "propagate",
    "quat",
    "types",
    "vector",
]


def __getattr__(name: str) -> object:
    # `adcs.plot` is imported on first use so that `import adcs` does not need matplotlib.
    if name == "plot":
        import importlib

        return importlib.import_module("adcs.plot")
    raise AttributeError(f"module 'adcs' has no attribute {name!r}")
