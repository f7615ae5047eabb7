"""Closed-loop simulation from Python: the same ``adcs-sim`` code the CLI runs, GIL released while it runs.

``simulate(scenario)`` takes a path (``str`` ending in ``.toml`` or :class:`pathlib.Path`), a TOML string,
the name of a shipped scenario (``"detumble-3u"``; :func:`scenario_names`) or a dict with the scenario's
keys (:func:`scenario` returns a shipped one as a dict to modify), and returns a :class:`SimulationResult`
with numpy arrays per channel, the summary and the MCAP path when ``out`` was given. :func:`read_mcap`
reads a run's MCAP log back as one ``pandas.DataFrame`` per channel.

``simulate(scenario, fsw=f)`` flies your own flight software in the loop: ``f`` (a callable, or an object
with a ``step`` method) is called once per flight cycle with a :class:`FlightInput` (the cycle's sensor
samples as numpy arrays) and returns the command; ``law=f`` keeps the built-in estimator, mode manager and
FDIR and replaces only the law (``f`` also gets the built-in estimate and mode). See :func:`simulate`.

A dict's values may be numpy scalars and arrays; ``epoch_utc`` may be a ``datetime`` (naive = UTC), a
``date`` or an ``np.datetime64``. A non-finite number or a value of another type raises
:class:`adcs.ScenarioError` naming its dotted field path (``err.field``).
"""

from __future__ import annotations

import datetime as _dt
import importlib
import json
import math
import numbers
import os
import pathlib
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np
from numpy.typing import NDArray

from adcs import _adcs
from adcs._signals import SigtermAsInterrupt

FlightInput = _adcs.FlightInput

__all__ = [
    "FlightInput",
    "FlightSoftwareLike",
    "MODE_NAMES",
    "ScenarioLike",
    "SimulationResult",
    "read_mcap",
    "scenario",
    "scenario_names",
    "simulate",
]

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]

#: A flight software or law for :func:`simulate`: a callable taking one :class:`FlightInput`, or an object
#: whose ``step`` method is one. It returns a ``(3,)`` dipole (A·m², body frame) or a dict
#: ``{"dipole_b_am2": (3,), "torque_b_nm": (3,) optional, "mode": name optional}``; as a ``law``
#: it may return ``None`` to fly the built-in law's command that cycle (and no ``mode``).
FlightSoftwareLike = Union[Callable[[Any], Any], Any]

#: Flight mode code (``SimulationResult.mode``) → name (``"detumble"``, ``"sun_pointing"``, ...).
MODE_NAMES: Dict[int, str] = dict(_adcs.sim_mode_names())


def _scenario_error(msg: str, field: Optional[str]) -> Exception:
    e = _adcs.ScenarioError(msg)
    e.field = field
    return e


def _plain(value: Any, path: str) -> Any:
    """``value`` as JSON-ready Python (numpy → Python numbers/lists, epochs → ISO strings); raises
    ``ScenarioError`` naming ``path`` for a non-finite number or a type a scenario cannot hold."""
    where = path or "(scenario)"
    if isinstance(value, Mapping):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise _scenario_error(f"scenario dict: {where}: key {k!r} is not a string", where)
            out[k] = _plain(v, f"{path}.{k}" if path else k)
        return out
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    is_epoch = path.endswith("epoch_utc")
    epoch_allowed = "allowed: one epoch (a datetime, a date, a np.datetime64 or an ISO string)"
    if isinstance(value, (_dt.datetime, _dt.date, np.datetime64)):
        if not is_epoch:
            raise _scenario_error(
                f"scenario dict: {where}: a date ({value!r}) where no epoch is expected", where
            )
        from adcs.time import epoch_utc_s, to_iso

        if isinstance(value, np.datetime64) and np.isnat(value):
            raise _scenario_error(f"scenario dict: {where}: {value!r} is not a time (NaT); {epoch_allowed}", where)
        try:
            return to_iso(epoch_utc_s(value, name=where))
        except _adcs.InputError as e:
            raise _scenario_error(f"scenario dict: {where}: {e}", where) from None
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        x = float(value)
        if not math.isfinite(x):
            raise _scenario_error(
                f"scenario dict: {where}: {x} is non-finite; allowed: a finite number", where
            )
        return x
    if isinstance(value, str):
        return value
    if isinstance(value, np.ndarray):
        if is_epoch:
            raise _scenario_error(
                f"scenario dict: {where}: an array of {value.size} value(s) of dtype {value.dtype}; "
                f"{epoch_allowed}",
                where,
            )
        if value.dtype.kind not in "biufU":
            holds = {"M": "dates", "m": "time spans", "c": "complex numbers", "O": "Python objects"}
            raise _scenario_error(
                f"scenario dict: {where}: an array of dtype {value.dtype} holds "
                f"{holds.get(value.dtype.kind, 'values of another kind')}; allowed: numbers, strings or "
                "booleans (an array of them, or a table)",
                where,
            )
        # A 0-d array is its one value; numpy numbers and strings become Python ones.
        return _plain(value.tolist(), path)
    if isinstance(value, (list, tuple)):
        return [_plain(v, f"{path}[{i}]") for i, v in enumerate(value)]
    raise _scenario_error(
        f"scenario dict: {where}: {type(value).__name__} value {value!r} is not a scenario value; "
        "allowed: number, string, bool, array or table",
        where,
    )


def scenario_names() -> List[str]:
    """Names of the scenarios shipped with the package (the repository's ``scenarios/*.toml``)."""
    return list(_adcs.sim_scenario_names())


def scenario(name: str) -> Dict[str, Any]:
    """The shipped scenario ``name`` (see :func:`scenario_names`) as a dict of its keys, a fresh copy to
    modify and pass to :func:`simulate`; raises :class:`adcs.ScenarioError` naming the known ones.

    >>> scenario("detumble-3u")["actuators"]["max_dipole_am2"]
    [0.2, 0.2, 0.2]
    """
    if not isinstance(name, str):
        raise TypeError(f"name must be a str, not {type(name).__name__}")
    _, text = _adcs.sim_scenario_text(name)
    d: Dict[str, Any] = json.loads(text)
    return d


def _kind(scenario: ScenarioLike) -> Tuple[str, str]:
    if isinstance(scenario, Mapping):
        return "json", json.dumps(_plain(scenario, ""), allow_nan=False)
    if isinstance(scenario, os.PathLike):
        return "path", os.fspath(scenario)
    if isinstance(scenario, str):
        s = scenario.strip()
        if "\n" not in s and s.endswith(".toml"):
            return "path", scenario
        if "\n" not in s and "=" not in s:
            # A bare word: a shipped scenario's name (the error lists the known names).
            return "name", s
        return "toml", scenario
    raise TypeError(f"scenario must be a path, a TOML string or a dict, not {type(scenario).__name__}")


_VEC3 = {
    "omega_ib_b": "omega_ib_b",
    "dipole_b_am2": "dipole_b_am2",
    "sun_g": "sun_g",
    "r_i_m": "r_i_m",
    "v_i_m_s": "v_i_m_s",
    "b_i_t": "b_i_t",
    "b_b_t": "b_b_t",
    "sun_i": "sun_i",
    "mag_b_t": "mag_b_t",
    "gyro_b_rad_s": "gyro_b_rad_s",
    "sun_meas_b": "sun_meas_b",
    "rod_current_a": "rod_current_a",
    "torque_cmd_b_nm": "torque_cmd_b_nm",
    "torque_applied_b_nm": "torque_applied_b_nm",
    "dipole_applied_b_am2": "dipole_applied_b_am2",
    "torque_mag_b_nm": "torque_mag_b_nm",
    "omega_est_b_rad_s": "omega_est_b_rad_s",
    "bias_est_b_rad_s": "bias_est_b_rad_s",
    "sigma_att_deg": "sigma_att_deg",
}
_QUAT = ("q_ib", "q_est_ib", "q_zb", "q_gb")
_SCALAR = ("sun_angle_deg", "sunlit", "knowledge_error_deg")


class SimulationResult:
    """Result of :func:`simulate`: ``summary`` (dict), ``mcap`` path, and numpy arrays per channel at the
    log rate (``n`` samples, time ``t_s``; ``_b`` body, ``_i`` inertial GCRF ≈ J2000):

    * truth: ``q_ib`` (n, 4) wxyz, ``omega_ib_b`` (n, 3) rad/s (also ``omega_b``), ``r_i_m``, ``v_i_m_s``,
      ``b_i_t`` / ``b_b_t`` (true field, T), ``sun_i`` (unit), ``sunlit`` (sunlit fraction 0–1) and
      ``eclipse`` (bool, ``sunlit < 1``: the Sun at least partly hidden);
    * sensors as the flight software read them: ``mag_b_t`` (T), ``gyro_b_rad_s``, ``sun_meas_b`` (coarse
      sun sensors' unit vector, NaN when none), ``rod_current_a`` (A, NaN without rods);
    * flight software: ``mode`` (uint8 codes) and ``mode_name`` (str per sample; :data:`MODE_NAMES`),
      ``q_est_ib``, ``omega_est_b_rad_s``, ``bias_est_b_rad_s`` (estimated gyro bias), ``sigma_att_deg``
      (one-sigma attitude uncertainty per axis, the square root of the covariance diagonal),
      ``attitude_valid``, ``knowledge_error_deg`` (Φ(q_est, q_ib), NaN without a valid estimate or with
      perfect knowledge), ``rods_failed`` (n, 3) bool;
    * commands and actuators: ``dipole_b_am2`` (commanded dipole, A·m²), ``dipole_applied_b_am2`` (what the
      coils carried after enable, failures and saturation), ``torque_mag_b_nm`` (its ``m × B``),
      ``torque_cmd_b_nm`` (commanded torque) and ``torque_applied_b_nm`` (saturated to the torque
      actuator's limit; zero without one), N·m;
    * ``sun_angle_deg``: angle between ``pointing_axis_b`` (3,) and the Sun;
    * seed B's (Ignatov & Sazonov, *Stabilisation of the solar-orientation mode of an Earth satellite by
      an electromagnetic control system*, KIAM Preprint 80, 2017; DIGEST B.1) figure frames:
      ``q_zb`` (body → its quasi-inertial ``CZ`` frame), ``q_gb`` (body → Greenwich), ``sun_g``.
    """

    summary: Dict[str, Any]
    mcap: Optional[pathlib.Path]
    t_s: NDArray[np.float64]
    q_ib: NDArray[np.float64]
    omega_ib_b: NDArray[np.float64]
    q_est_ib: NDArray[np.float64]
    dipole_b_am2: NDArray[np.float64]
    mode: NDArray[np.uint8]
    mode_name: NDArray[Any]
    sun_angle_deg: NDArray[np.float64]
    sunlit: NDArray[np.float64]
    eclipse: NDArray[np.bool_]
    q_zb: NDArray[np.float64]
    q_gb: NDArray[np.float64]
    sun_g: NDArray[np.float64]
    omega_b: NDArray[np.float64]
    pointing_axis_b: NDArray[np.float64]
    r_i_m: NDArray[np.float64]
    v_i_m_s: NDArray[np.float64]
    b_i_t: NDArray[np.float64]
    b_b_t: NDArray[np.float64]
    sun_i: NDArray[np.float64]
    mag_b_t: NDArray[np.float64]
    gyro_b_rad_s: NDArray[np.float64]
    sun_meas_b: NDArray[np.float64]
    rod_current_a: NDArray[np.float64]
    torque_cmd_b_nm: NDArray[np.float64]
    torque_applied_b_nm: NDArray[np.float64]
    dipole_applied_b_am2: NDArray[np.float64]
    torque_mag_b_nm: NDArray[np.float64]
    omega_est_b_rad_s: NDArray[np.float64]
    bias_est_b_rad_s: NDArray[np.float64]
    sigma_att_deg: NDArray[np.float64]
    attitude_valid: NDArray[np.bool_]
    knowledge_error_deg: NDArray[np.float64]
    rods_failed: NDArray[np.bool_]

    def __init__(self, summary: Dict[str, Any], series: Mapping[str, Any], mcap: Optional[str]) -> None:
        # `series` holds numpy arrays built in Rust over the simulator's own buffers (``np.asarray`` and
        # ``reshape`` below are then views, no copy); a channel missing from a hand-made series is NaN.
        self.summary = summary
        self.mcap = pathlib.Path(mcap) if mcap else None
        self.t_s = np.asarray(series["t_s"], dtype=np.float64)
        n = self.t_s.shape[0]

        def get(name: str, width: int, dtype: Any = np.float64) -> Any:
            if name not in series:
                fill = False if dtype is np.bool_ else np.nan
                return np.full((n, width) if width else (n,), fill, dtype=dtype)
            a = np.asarray(series[name], dtype=dtype)
            return a.reshape(n, width) if width else a.reshape(n)

        for name in _QUAT:
            setattr(self, name, get(name, 4))
        for name in _VEC3:
            setattr(self, name, get(name, 3))
        for name in _SCALAR:
            setattr(self, name, get(name, 0))
        self.mode = np.asarray(series["mode"], dtype=np.uint8)
        names = np.array([MODE_NAMES.get(k, f"mode_{k}") for k in range(256)], dtype=object)
        self.mode_name = names[self.mode]
        self.attitude_valid = get("attitude_valid", 0, np.bool_)
        self.rods_failed = get("rods_failed", 3, np.bool_)
        self.eclipse = self.sunlit < 1.0
        self.pointing_axis_b = np.asarray(series.get("pointing_axis_b", [np.nan] * 3), dtype=np.float64)
        self.omega_b = self.omega_ib_b

    def __len__(self) -> int:
        return int(self.t_s.shape[0])

    def to_pandas(self) -> Any:
        """Every channel as one ``pandas.DataFrame`` indexed by ``t_s``: a vector's components as
        ``<name>_x, _y, _z`` (``q_ib_w, q_ib_x, q_ib_y, q_ib_z`` for a quaternion, scalar first), the rods'
        flags as ``rods_failed_x ...``, ``mode`` (code) and ``mode_name`` (str). Needs pandas."""
        pd: Any = importlib.import_module("pandas")

        cols: Dict[str, Any] = {}
        for name in _QUAT:
            arr = getattr(self, name)
            for k, c in enumerate("wxyz"):
                cols[f"{name}_{c}"] = arr[:, k]
        for name in ("omega_ib_b", *_VEC3.keys(), "rods_failed"):
            if name in cols or f"{name}_x" in cols:
                continue
            arr = getattr(self, name)
            for k, c in enumerate("xyz"):
                cols[f"{name}_{c}"] = arr[:, k]
        for name in _SCALAR:
            cols[name] = getattr(self, name)
        cols["eclipse"] = self.eclipse
        cols["attitude_valid"] = self.attitude_valid
        cols["mode"] = self.mode
        cols["mode_name"] = self.mode_name
        return pd.DataFrame(cols, index=pd.Index(self.t_s, name="t_s"))


def _check_duration(duration_s: Any) -> Optional[float]:
    if duration_s is None:
        return None
    if isinstance(duration_s, bool) or not isinstance(duration_s, numbers.Real):
        raise _adcs.InputError(f"`duration_s` must be a number of seconds; got {duration_s!r}")
    d = float(duration_s)
    if not (math.isfinite(d) and 0.0 < d <= _adcs.MAX_DURATION_S):
        raise _adcs.InputError(
            f"`duration_s` must be finite and > 0 s (at most {_adcs.MAX_DURATION_S:g} s); got {duration_s!r}"
        )
    return d


def _check_seed(seed: Any, name: str = "seed") -> Optional[int]:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise _adcs.InputError(f"`{name}` must be an integer in [0, 2**64 - 1]; got {seed!r}")
    if not 0 <= int(seed) < 2**64:
        raise _adcs.InputError(f"`{name}` must be in [0, 2**64 - 1]; got {seed!r}")
    return int(seed)


def _out_path(out: Any) -> Optional[str]:
    if out is None:
        return None
    if not isinstance(out, (str, os.PathLike)):
        raise TypeError(f"out must be a file or folder path, not {type(out).__name__}")
    return os.fspath(out)


def simulate(
    scenario: ScenarioLike,
    *,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    duration_s: Optional[float] = None,
    seed: Optional[int] = None,
    series: bool = True,
    mc_run: Optional[Tuple[int, int]] = None,
    fsw: Optional[FlightSoftwareLike] = None,
    law: Optional[FlightSoftwareLike] = None,
) -> SimulationResult:
    """Runs ``scenario`` end to end (see the module doc); raises :class:`adcs.ScenarioError` for a bad scenario
    (the message names the field and the allowed range; ``err.field`` holds the field) and
    :class:`adcs.SimulationError` if the run fails.

    ``out``: the MCAP file to write (a path; an existing folder gets ``<folder>/<scenario name>.mcap``);
    ``None`` writes no log. ``duration_s`` (> 0, s) and ``seed`` (integer in [0, 2**64)) override the
    scenario's; bad values raise :class:`adcs.InputError` naming the argument.

    ``series=False`` skips recording the per-sample channels (the arrays are then empty; the summary and the
    MCAP are unchanged): the run then costs what the CLI's does.

    ``mc_run=(seed, i)`` replays run ``i`` of the campaign ``adcs.monte_carlo(scenario, runs, seed=seed,
    duration_s=duration_s)`` exactly (its draws and its noise; give the campaign's ``duration_s``, which applies
    before the draws) with its full time series; not together with ``seed``.

    ``fsw``: your own flight software in place of the built-in ``adcs-core`` cycle (the rest of the loop,
    truth, sensors, rods, log, stays in Rust). A callable, or an object with a ``step`` method, called once
    per flight cycle (``fsw.rate_hz``, simulated time) with a :class:`FlightInput` (``t_s``, ``mag_b_t``,
    ``gyro_b_rad_s``, ``css_currents``, ``r_i_m``, ``v_i_m_s``, ...: numpy arrays, SI units) and returning
    the command: a ``(3,)`` magnetorquer dipole ``dipole_b_am2`` (A·m², body frame; the rods clamp it to
    their limits), or a dict ``{"dipole_b_am2": ..., "torque_b_nm": (3,) N·m (a non-zero torque needs a
    torque actuator, ``actuators.torque_limit_nm``, else it is refused), "mode": a mode name, "detumble" |
    ... (default "detumble"; logged and summarised)}``. Numbers are floats or ints (numpy's too); strings,
    bools and complex numbers are refused. The scenario must fly the built-in cycle on the host
    (``fsw.kind = "builtin"``, ``fsw.target = "host"``, the defaults): the callback replaces it.

    ``law``: mixed use, the built-in cycle (estimator, mode manager, FDIR) with only its law replaced. The
    callable gets the same :class:`FlightInput` plus the built-in ``mode``, ``q_est_ib``,
    ``omega_est_b_rad_s``, ``bias_est_b_rad_s``, ``attitude_valid`` and the built-in law's
    ``builtin_dipole_b_am2``, and returns a dipole or ``{"dipole_b_am2", "torque_b_nm"}``, or ``None`` to fly
    the built-in law's command that cycle. Not together with ``fsw`` or ``mc_run``.

    An exception raised in the callback ends the run: the MCAP log (``out``) is finished with the cycles
    that ran, and the exception itself propagates with a note giving the simulated time. A return of the
    wrong type or shape, or with a non-finite value, raises :class:`adcs.InputError` saying what was
    expected. The callback holds the GIL every cycle: its own cost per cycle is the run's cost.

    Ctrl-C (``KeyboardInterrupt``, or any exception a signal handler raises) stops a run within a fraction
    of a second: the MCAP log is finished up to there and the exception propagates with a note giving the
    simulated time reached. SIGTERM does the same (raised as ``KeyboardInterrupt``) when the run is in the
    main thread."""
    duration = _check_duration(duration_s)
    seed_ = _check_seed(seed)
    kind, text = _kind(scenario)
    if fsw is not None or law is not None:
        if fsw is not None and law is not None:
            raise _adcs.InputError("give `fsw` (the whole flight software) or `law` (only the law), not both")
        if mc_run is not None:
            raise _adcs.InputError("`fsw`/`law` fly the scenario itself: not together with `mc_run`")
        user = fsw if fsw is not None else law
        name = "fsw" if fsw is not None else "law"
        step = getattr(user, "step", None)
        call = step if callable(step) else user
        if not callable(call):
            raise _adcs.InputError(
                f"`{name}` must be a callable taking one FlightInput, or an object with a `step` method; "
                f"got {type(user).__name__}"
            )
        with SigtermAsInterrupt():
            summary, arrays, mcap = _adcs.sim_run_fsw(
                kind, text, call, law is not None, _out_path(out), duration, seed_, series
            )
        return SimulationResult(json.loads(summary), arrays, mcap)
    with SigtermAsInterrupt():
        summary, arrays, mcap = _adcs.sim_run(kind, text, _out_path(out), duration, seed_, series, mc_run)
    return SimulationResult(json.loads(summary), arrays, mcap)


def read_mcap(path: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """A run's MCAP log (``simulate(..., out=path)`` or the CLI's) as ``{topic: DataFrame}``, one per channel
    (``/truth/attitude``, ``/fsw/estimate``, ``/sensors``, ``/fsw/command``, ``/environment``, ``/fsw/mode``,
    ...), each indexed by ``t_s``; an array field of 3 values becomes columns ``<field>_x, _y, _z``, of other
    lengths ``<field>_0, _1, ...``, and ``q_ib_wxyz`` becomes ``q_ib_w, q_ib_x, q_ib_y, q_ib_z``. Needs the ``mcap`` and ``pandas`` packages; JSON-encoded channels
    only (the Foxglove ``/tf`` transform too). A channel without a message (a run stopped at its first
    cycle) is an empty DataFrame with the columns of its schema."""
    pd: Any = importlib.import_module("pandas")
    try:
        reader_mod: Any = importlib.import_module("mcap.reader")
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("adcs.read_mcap needs the `mcap` package (pip install mcap)") from e
    try:
        return _read_mcap(pd, reader_mod, path)
    except (OSError, ImportError):
        raise
    except Exception as e:  # the mcap package's record errors have no common base class
        raise _adcs.InputError(
            f"{os.fspath(path)}: not a readable MCAP log ({type(e).__name__}: {str(e)[:120]}); a log cut "
            "short by a killed process is rebuilt by `adcs-sim recover PATH`"
        ) from e


def _read_mcap(pd: Any, reader_mod: Any, path: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    rows: Dict[str, List[Dict[str, Any]]] = {}
    empty: Dict[str, List[str]] = {}
    with open(os.fspath(path), "rb") as f:
        reader = reader_mod.make_reader(f)
        summary = reader.get_summary()
        if summary is not None:
            # Every JSON channel's columns from its schema, for the channels without a message (a run
            # stopped at its first cycle).
            for channel in summary.channels.values():
                schema = summary.schemas.get(channel.schema_id)
                if channel.message_encoding == "json" and schema is not None:
                    empty[channel.topic] = _schema_columns(schema.data)
        for _schema, channel, message in reader.iter_messages():
            if channel.message_encoding != "json":
                continue
            rec = json.loads(message.data)
            flat: Dict[str, Any] = {}
            _flatten(rec, "", flat)
            if "t_s" not in flat:
                flat["t_s"] = message.log_time * 1e-9
            rows.setdefault(channel.topic, []).append(flat)
    out: Dict[str, Any] = {}
    for topic, recs in rows.items():
        df = pd.DataFrame.from_records(recs)
        out[topic] = df.set_index("t_s")
    for topic, cols in empty.items():
        if topic not in out:
            out[topic] = pd.DataFrame(
                {c: pd.Series([], dtype=float) for c in cols if c != "t_s"},
                index=pd.Index([], dtype=float, name="t_s"),
            )
    return out


def _schema_columns(data: bytes) -> List[str]:
    """The DataFrame columns :func:`read_mcap` makes of a JSON-schema channel's records: a template record
    (arrays of ``minItems`` values, nested objects) flattened as a message would be."""
    try:
        schema = json.loads(data)
    except ValueError:
        return []

    def template(node: Any) -> Any:
        if not isinstance(node, dict):
            return None
        if node.get("type") == "object" or "properties" in node:
            return {k: template(v) for k, v in node.get("properties", {}).items()}
        if node.get("type") == "array":
            return [None] * int(node.get("minItems", 0))
        return None

    flat: Dict[str, Any] = {}
    _flatten(template(schema), "", flat)
    return list(flat)


def _flatten(rec: Any, prefix: str, out: Dict[str, Any]) -> None:
    if isinstance(rec, dict):
        for k, v in rec.items():
            _flatten(v, f"{prefix}_{k}" if prefix else k, out)
    elif isinstance(rec, list) and all(not isinstance(v, (dict, list)) for v in rec):
        if prefix.endswith("_wxyz") and len(rec) == 4:
            base = prefix[: -len("_wxyz")]
            for c, v in zip("wxyz", rec):
                out[f"{base}_{c}"] = v
        else:
            names = "xyz" if len(rec) == 3 else [str(i) for i in range(len(rec))]
            for c, v in zip(names, rec):
                out[f"{prefix}_{c}"] = v
    else:
        out[prefix] = rec
