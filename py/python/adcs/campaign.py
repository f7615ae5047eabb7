"""Monte Carlo campaigns from Python: :func:`monte_carlo` runs the scenario's ``[dispersions]`` locally or on
any executor (Dask supported), returns one row per run as a ``pandas.DataFrame`` and writes it as it goes.

Run ``i`` of a campaign with base seed ``s`` uses the seed ``s + i`` for its draws and its noise; its row
depends on ``(s, i)`` only, never on the worker, thread count or completion order, and
``adcs.simulate(scenario, mc_run=(s, i))`` replays it with its full time series. Columns: the draws
(``omega0_*_deg_s``, ``q0_ib_*``, ``inertia_scale_*``, ``failed_rods``, ``rod_failure_time_s``,
``mag_failure``/``gyro_failure`` and their times) and the outcomes (``time_to_1deg_s``, ``final_rate_deg_s``,
``time_<mode>_s``, ``mode_timeline``, Sun-angle statistics, ``knowledge_error_rms_deg``, ``rod_energy_j``,
the FDIR declarations ``*_declared_s``/``*_why``); docs/monte-carlo.md lists them with units.

Statistics (:func:`campaign_stats`): a run that never reached 1°/s is *censored* at its simulated time (it
took at least that long), not dropped; the median and p95 of the time to 1°/s are Kaplan–Meier quantiles,
``{"kind": "at_least", "s": duration}`` when fewer than that fraction of the runs detumbled, and the fraction
detumbled carries its 95 % Wilson interval. :func:`detumble_probability` is the probability of detumbling
within N orbits, with its Wilson interval.

Needs ``pandas`` (``pip install "adcs[pandas]"``); Parquet output ``pyarrow`` (``adcs[parquet]``); Dask
``dask[distributed]`` (``adcs[dask]``).
"""

from __future__ import annotations

import concurrent.futures as cf
import importlib
import io
import json
import math
import os
import pathlib
import signal
import threading
import time
import warnings
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union

from adcs import _adcs
from adcs._signals import SigtermAsInterrupt
from adcs.sim import ScenarioLike, _kind
from adcs.types import CampaignStats, DetumbleProbability

__all__ = ["Campaign", "campaign_stats", "detumble_probability", "monte_carlo", "read_campaign"]

PathLike = Union[str, "os.PathLike[str]"]

#: Largest campaign, runs.
MAX_RUNS: int = _adcs.CAMPAIGN_MAX_RUNS


def _pandas() -> Any:
    try:
        return importlib.import_module("pandas")
    except ImportError:
        raise ImportError('adcs.monte_carlo returns a pandas.DataFrame: pip install "adcs[pandas]"') from None


def _columns() -> List[Tuple[str, str]]:
    return [(n, k) for n, k in _adcs.campaign_columns()]


def _dtype(name: str, kind: str) -> str:
    if name == "seed":
        return "uint64"
    return {"int": "int64", "float": "float64"}.get(kind, "str")


def _frame(lines: Sequence[str]) -> Any:
    """The table of CSV data lines (sorted by run), typed per column; floats read back bit for bit."""
    pd = _pandas()
    cols = _columns()
    text = _adcs.campaign_header() + "\n" + "".join(line + "\n" for line in lines)
    floats = [n for n, k in cols if k == "float"]
    with warnings.catch_warnings():
        # Round-trip parsing is what makes the table bit-exact; pandas 3 warns that the option will go.
        warnings.simplefilter("ignore")
        df = _read_csv(pd, text, cols, floats)
    return df.sort_values("run", kind="stable").reset_index(drop=True)


def _read_csv(pd: Any, text: str, cols: List[Tuple[str, str]], floats: List[str]) -> Any:
    return pd.read_csv(
        io.StringIO(text),
        # Seeds are u64 (a base seed near 2**64 wraps): uint64 keeps every value.
        dtype={n: _dtype(n, k) for n, k in cols},
        keep_default_na=False,
        na_values={n: [""] for n in floats},
        float_precision="round_trip",
    )


def _line_of(row: Any, cols: List[Tuple[str, str]]) -> str:
    """The CSV line of a table row (a resumed Parquet file): the same cells the simulator writes."""
    cells = []
    for n, k in cols:
        v = row[n]
        if k == "int":
            cells.append(str(int(v)))
        elif k == "float":
            cells.append("" if v is None or (isinstance(v, float) and math.isnan(v)) else repr(float(v)))
        else:
            cells.append("" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v))
    return ",".join(cells)


def read_campaign(path: PathLike) -> Any:
    """The campaign table in ``path`` (a ``.csv`` written by ``adcs-sim mc`` or :func:`monte_carlo`, or a
    ``.parquet``) as a ``pandas.DataFrame`` sorted by ``run``; a partial last CSV line (a killed writer) is
    ignored."""
    p = pathlib.Path(os.fspath(path))
    if p.suffix == ".parquet":
        return _pandas().read_parquet(p).sort_values("run", kind="stable").reset_index(drop=True)
    return _frame(_csv_lines(p))


def _csv_lines(p: pathlib.Path) -> List[str]:
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise _adcs.InputError(f"{p}: not a UTF-8 text file, so not a campaign table") from None
    whole = text[: text.rfind("\n") + 1]
    lines = whole.splitlines()
    if not lines:
        return []
    if lines[0] != _adcs.campaign_header():
        raise _adcs.InputError(f"{p}: its header is not that of adcs's campaign table")
    return lines[1:]


def campaign_stats(table: Any, requested: Optional[int] = None) -> CampaignStats:
    """The statistics of a campaign table (one row per completed run, see the module doc): ``runs``,
    ``requested`` (default ``runs``), ``detumbled`` (runs that reached |ω| < 1°/s and stayed below for the
    hold time) with ``fraction_detumbled`` and its 95 % Wilson interval ``detumbled_ci95``, the Kaplan–Meier
    ``median_time_to_1deg_s`` and ``p95_time_to_1deg_s`` with the runs that never got there censored at
    their ``simulated_s`` (each ``{"kind": "at", "s": t}`` or ``{"kind": "at_least", "s": t}`` — "at least
    t s": not reached by the campaign —, ``None`` for no run), and ``median_final_rate_deg_s`` (``None``
    for no run). Never NaN."""
    n = len(table)
    if requested is None:
        req = n
    else:
        req = _check_int("requested", requested, n, MAX_RUNS)
    raw = json.loads(
        _adcs.campaign_stats(
            [float(x) for x in table["time_to_1deg_s"]] if n else [],
            [float(x) for x in table["simulated_s"]] if n else [],
            [float(x) for x in table["final_rate_deg_s"]] if n else [],
            req,
        )
    )
    ci = raw["detumbled_ci95"]
    return {
        "runs": raw["runs"],
        "requested": raw["requested"],
        "detumbled": raw["detumbled"],
        "fraction_detumbled": raw["detumbled"] / raw["runs"] if raw["runs"] else None,
        "detumbled_ci95": (ci[0], ci[1]) if ci is not None else None,
        "median_time_to_1deg_s": raw["median_time_to_1deg_s"],
        "p95_time_to_1deg_s": raw["p95_time_to_1deg_s"],
        "median_final_rate_deg_s": raw["median_final_rate_deg_s"],
    }


def detumble_probability(
    table: Any, orbits: float, *, orbit_period_s: Optional[float] = None
) -> DetumbleProbability:
    """The probability of detumbling within ``orbits`` orbits, estimated from a campaign table: ``k`` of
    the ``n`` runs reached |ω| < 1°/s (held for the hold time) at most ``orbits`` orbits after the start;
    ``p = k / n`` with its 95 % Wilson score interval ``ci95``.

    A run that had not detumbled by then counts as a failure only if it was simulated for at least
    ``orbits`` orbits; a shorter run cannot tell, and raises :class:`adcs.InputError` (run the campaign
    with a longer ``duration_s``). The orbital period is the table's own (``time_to_1deg_s /
    orbits_to_1deg`` of a detumbled run) unless ``orbit_period_s`` is given; with no detumbled run it must
    be given."""
    try:
        ok = not isinstance(orbits, bool) and isinstance(orbits, (int, float)) and math.isfinite(orbits)
    except OverflowError:  # an int beyond the float range
        ok = False
    if not ok or orbits <= 0:
        shown = f"{orbits!r}" if len(repr(orbits)) <= 24 else f"{repr(orbits)[:20]}..."
        raise _adcs.InputError(f"orbits = {shown}: allowed a finite number of orbits > 0")
    orbits = float(orbits)
    n = len(table)
    if n == 0:
        raise _adcs.InputError("table: no completed run, no probability to estimate")
    t = [float(x) for x in table["time_to_1deg_s"]]
    o = [float(x) for x in table["orbits_to_1deg"]]
    sim = [float(x) for x in table["simulated_s"]]
    period = orbit_period_s
    if period is None:
        period = next((a / b for a, b in zip(t, o) if math.isfinite(a) and math.isfinite(b) and b > 0), None)
        if period is None:
            raise _adcs.InputError("orbit_period_s: needed when no run of the table detumbled")
    if not (math.isfinite(period) and period > 0):
        raise _adcs.InputError(f"orbit_period_s = {period!r}: allowed a finite period > 0 s")
    limit_s = orbits * period
    within = [math.isfinite(x) and x <= limit_s for x in t]
    short = [i for i, (w, d) in enumerate(zip(within, sim)) if not w and d < limit_s]
    if short:
        run = int(table["run"].iloc[short[0]])
        shortest = min(sim[i] for i in short)
        raise _adcs.InputError(
            f"orbits = {orbits:.6g}: {len(short)} run(s) (first: run {run}, {sim[short[0]]:.0f} s) were "
            f"simulated for less than {orbits:.6g} orbits ({limit_s:.6g} s) without detumbling; allowed: "
            f"at most {shortest / period:.6g} orbits (the shortest such run, {shortest:.0f} s)"
        )
    k = sum(within)
    # The Wilson interval of the campaign statistics, over "detumbled within the limit".
    raw = json.loads(
        _adcs.campaign_stats([x if w else math.nan for x, w in zip(t, within)], sim, [0.0] * n, n)
    )
    ci = raw["detumbled_ci95"]
    return {
        "orbits": float(orbits),
        "limit_s": limit_s,
        "n": n,
        "k": int(k),
        "p": k / n,
        "ci95": (float(ci[0]), float(ci[1])),
    }


class Campaign:
    """Result of :func:`monte_carlo`: ``table`` (``pandas.DataFrame``, one row per completed run, sorted by
    ``run``), ``stats`` (:func:`campaign_stats` of it), ``seed`` (the base seed used), ``csv``/``parquet``
    (the files written, or ``None``), ``wall_s``, ``resumed`` (rows kept from the files), ``retries``
    (executor tasks resubmitted after a failure) and ``logs`` (run index → MCAP file, see ``mcap_dir``)."""

    def __init__(
        self,
        table: Any,
        stats: CampaignStats,
        seed: int,
        csv: Optional[pathlib.Path],
        parquet: Optional[pathlib.Path],
        wall_s: float,
        resumed: int,
        retries: int,
    ) -> None:
        self.table = table
        self.stats = stats
        self.seed = seed
        self.csv = csv
        self.parquet = parquet
        self.wall_s = wall_s
        self.resumed = resumed
        self.retries = retries
        self.logs: Dict[int, pathlib.Path] = {}

    def __repr__(self) -> str:
        s = self.stats
        return (
            f"Campaign(runs={s['runs']}/{s['requested']}, detumbled={s['detumbled']}, "
            f"median_time_to_1deg_s={s['median_time_to_1deg_s']}, wall_s={self.wall_s:.1f})"
        )


class _Sink:
    """The outputs of a campaign, appended as runs complete: CSV lines written and flushed one by one,
    Parquet row groups of ``group`` rows; :meth:`close` writes the sorted CSV (temporary file renamed over
    it) and the Parquet footer, so either file is whole and readable after an exception (Ctrl-C, SIGTERM,
    a failed task)."""

    def __init__(
        self,
        csv: Optional[pathlib.Path],
        parquet: Optional[pathlib.Path],
        kept: Dict[int, str],
        group: int,
    ) -> None:
        self.lines: Dict[int, str] = dict(kept)
        self.csv = csv
        self.parquet = parquet
        self.group = max(1, group)
        self._pending: List[str] = []
        self._csv_file: Any = None
        self._pq_writer: Any = None
        self._pq_tmp: Optional[pathlib.Path] = None
        header = _adcs.campaign_header()
        if csv is not None:
            csv.parent.mkdir(parents=True, exist_ok=True)
            # The header and the kept rows written beside it and renamed over it (a resumed file is never
            # truncated in place), then appended to.
            tmp = csv.with_name(csv.name + f".{os.getpid()}.tmp")
            with open(tmp, "w") as f:
                f.write(header + "\n" + "".join(self.lines[k] + "\n" for k in sorted(self.lines)))
            os.replace(tmp, csv)
            self._csv_file = open(csv, "a")
        if parquet is not None:
            pq = importlib.import_module("pyarrow.parquet")
            parquet.parent.mkdir(parents=True, exist_ok=True)
            # A fresh file beside the target, renamed over it when closed: the target stays readable
            # (the previous table) until the new one is whole.
            self._pq_tmp = parquet.with_name(parquet.name + f".{os.getpid()}.tmp")
            self._pq_writer = pq.ParquetWriter(str(self._pq_tmp), self._schema())
            if self.lines:
                self._write_group([self.lines[k] for k in sorted(self.lines)])

    @staticmethod
    def _schema() -> Any:
        pa = importlib.import_module("pyarrow")
        kinds = {"int": pa.int64(), "float": pa.float64(), "str": pa.string()}
        fields = [pa.field(n, pa.uint64() if n == "seed" else kinds[k]) for n, k in _columns()]
        return pa.schema(fields)

    def _write_group(self, lines: List[str]) -> None:
        pa = importlib.import_module("pyarrow")
        table = pa.Table.from_pandas(_frame(lines), schema=self._schema(), preserve_index=False)
        self._pq_writer.write_table(table)

    def add(self, k: int, line: str) -> None:
        if k in self.lines:
            return  # a retried task that had completed after all: the row is the same
        self.lines[k] = line
        if self._csv_file is not None:
            self._csv_file.write(line + "\n")
            self._csv_file.flush()
        if self._pq_writer is not None:
            self._pending.append(line)
            if len(self._pending) >= self.group:
                self._write_group(self._pending)
                self._pending = []

    def close(self) -> None:
        if self._pq_writer is not None:
            if self._pending:
                self._write_group(self._pending)
                self._pending = []
            self._pq_writer.close()
            self._pq_writer = None
            if self.parquet is not None and self._pq_tmp is not None:
                # The streamed row groups are in completion order; the file kept is sorted by run.
                pa = importlib.import_module("pyarrow")
                pq = importlib.import_module("pyarrow.parquet")
                rows = _frame([self.lines[k] for k in sorted(self.lines)])
                pq.write_table(pa.Table.from_pandas(rows, schema=self._schema(), preserve_index=False), str(self._pq_tmp))
                os.replace(self._pq_tmp, self.parquet)
        if self._csv_file is not None:
            self._csv_file.close()
            self._csv_file = None
            assert self.csv is not None
            tmp = self.csv.with_name(self.csv.name + f".{os.getpid()}.tmp")
            with open(tmp, "w") as f:
                f.write(_adcs.campaign_header() + "\n")
                f.write("".join(self.lines[k] + "\n" for k in sorted(self.lines)))
            os.replace(tmp, self.csv)


def _run_batch(
    kind: str, text: str, indices: List[int], seed: int, duration_s: Optional[float]
) -> List[Tuple[int, str]]:
    """The task an executor runs: the rows of runs ``indices`` (module-level, so it pickles by name and a
    worker imports ``adcs`` to run it)."""
    return [(int(k), str(line)) for k, line in _adcs.campaign_rows(kind, text, list(indices), seed, duration_s)]


def _is_dask(executor: Any) -> bool:
    return type(executor).__module__.split(".")[0] == "distributed"


def _gather(
    executor: Any,
    args: Tuple[str, str, int, Optional[float]],
    batches: List[List[int]],
    on_rows: Callable[[List[Tuple[int, str]]], None],
    retries: int,
) -> int:
    """Submits every batch to ``executor`` and hands each batch's rows to ``on_rows`` as it completes.
    A failed task is resubmitted up to ``retries`` times (Dask also reschedules the tasks of a worker
    that died, on its own); returns the number of resubmissions."""
    kind, text, seed, duration_s = args
    resubmitted = 0
    if _is_dask(executor):
        distributed = importlib.import_module("distributed")
        futs = [
            executor.submit(_run_batch, kind, text, b, seed, duration_s, pure=False, retries=retries)
            for b in batches
        ]
        try:
            for fut in distributed.as_completed(futs):
                on_rows(fut.result())
        finally:
            for fut in futs:
                fut.cancel()
        return resubmitted
    tries: Dict[Any, Tuple[List[int], int]] = {}
    for b in batches:
        tries[executor.submit(_run_batch, kind, text, b, seed, duration_s)] = (b, 0)
    try:
        while tries:
            done, _ = cf.wait(list(tries), timeout=0.5, return_when=cf.FIRST_COMPLETED)
            for fut in done:
                b, n = tries.pop(fut)
                try:
                    rows = fut.result()
                except Exception:
                    if n >= retries:
                        raise
                    resubmitted += 1
                    tries[executor.submit(_run_batch, kind, text, b, seed, duration_s)] = (b, n + 1)
                    continue
                on_rows(rows)
    finally:
        for fut in tries:
            fut.cancel()
    return resubmitted


class _SignalsDeferred:
    """While the outputs are closed, Ctrl-C and SIGTERM are held back (in the main thread) and raised as
    ``KeyboardInterrupt`` after, so a second signal cannot leave a file half written; when an exception
    is already on its way out (the first Ctrl-C), that one propagates."""

    def __enter__(self) -> None:
        self._old: Dict[int, Any] = {}
        self.caught: Optional[int] = None
        if threading.current_thread() is threading.main_thread():

            def hold(signum: int, frame: Any) -> None:
                self.caught = signum

            for s in (signal.SIGINT, signal.SIGTERM):
                self._old[s] = signal.signal(s, hold)

    def __exit__(self, exc_type: Any, *exc: Any) -> None:
        for s, old in self._old.items():
            signal.signal(s, old)
        if self.caught is not None and exc_type is None:
            raise KeyboardInterrupt(f"signal {self.caught}")


def _check_int(name: str, v: Any, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) and not hasattr(v, "__index__"):
        raise TypeError(f"{name} must be an integer, not {type(v).__name__}")
    i = int(v.__index__())
    if not lo <= i <= hi:
        raise _adcs.InputError(f"{name} = {i}: allowed {lo} to {hi}")
    return i


def _out_path(name: str, p: Optional[PathLike], suffix: str) -> Optional[pathlib.Path]:
    """The file ``p`` names, symbolic links followed (the table is written beside the file a link points
    to and renamed over that file, never over the link); refused unless it is a regular file or absent."""
    if p is None:
        return None
    given = pathlib.Path(os.fspath(p))
    path = pathlib.Path(os.path.realpath(given))
    if path.is_dir():
        raise _adcs.InputError(f"{name} = {str(given)!r}: is a directory; give a {suffix} file path")
    if path.exists() and not path.is_file():
        raise _adcs.InputError(
            f"{name} = {str(given)!r}: is not a regular file (a device, pipe or socket); the table is "
            f"written to a temporary file renamed over it, so give a {suffix} file path"
        )
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        existed = path.exists()
        with open(path, "a"):
            pass
        if not existed:
            path.unlink()
    except OSError as e:
        raise _adcs.InputError(f"{name} = {str(given)!r}: cannot be written ({e.strerror})") from None
    return path


def monte_carlo(
    scenario: ScenarioLike,
    runs: int,
    *,
    seed: Optional[int] = None,
    duration_s: Optional[float] = None,
    csv: Optional[PathLike] = None,
    parquet: Optional[PathLike] = None,
    resume: bool = False,
    executor: Any = None,
    batch_size: Optional[int] = None,
    threads: Optional[int] = None,
    retries: int = 2,
    mcap_dir: Optional[PathLike] = None,
    mcap_where: Optional[Callable[[Dict[str, Any]], bool]] = None,
) -> Campaign:
    """Runs ``runs`` dispersed copies of ``scenario`` (path, TOML string or dict; its ``[dispersions]``) and
    returns a :class:`Campaign` (the table, its :func:`campaign_stats`, the files).

    * ``seed``: the base seed (default the scenario's); run ``i`` uses ``seed + i``. ``duration_s`` overrides
      the duration before the draws (a drawn failure time falls inside the run).
    * ``csv`` / ``parquet``: files the table is appended to as runs complete (CSV: a line per run, flushed;
      Parquet: a row group per ``batch_size`` rows, needs ``pyarrow``). On any exception (Ctrl-C, SIGTERM, a
      task that failed ``retries`` times) both are closed whole with every completed run, then the
      exception propagates. ``resume=True`` keeps the rows already in ``csv`` (else ``parquet``), after
      checking they are this campaign's (same seed, draws and duration), and runs only the missing indices;
      the table is then the one an uninterrupted campaign gives.
    * ``executor=None``: the runs in parallel on this machine's cores (``threads`` workers, default one per
      core; the GIL is released). Any ``concurrent.futures.Executor`` or ``dask.distributed.Client``: runs
      are submitted in batches of ``batch_size`` (default: ``runs`` spread over about 4 tasks per worker,
      at most 16 runs per task) as tasks calling the wheel's per-run function, and gathered as they
      complete; a failed task is resubmitted up to ``retries`` times (Dask reschedules the tasks of a dead
      worker itself).
    * ``mcap_dir``: after the campaign, the runs ``mcap_where(row)`` selects (a predicate on the row as a
      dict, e.g. ``lambda r: r["failed_rods"] != ""``; default every run) are replayed locally with
      ``adcs.simulate(..., mc_run=(seed, i))`` and logged to ``<mcap_dir>/run_<i>.mcap`` for Foxglove;
      ``Campaign.logs`` maps each run index to its file.

    Bad arguments (``runs`` outside 1 to ``MAX_RUNS``, a non-finite or non-positive ``duration_s``, an
    unwritable or directory path, a table to resume that is another campaign's) raise
    :class:`adcs.InputError` (scenario problems :class:`adcs.ScenarioError`) before the first run."""
    t0 = time.perf_counter()
    runs = _check_int("runs", runs, 1, MAX_RUNS)
    if seed is not None:
        seed = _check_int("seed", seed, 0, 2**64 - 1)
    if duration_s is not None:
        if isinstance(duration_s, bool) or not isinstance(duration_s, (int, float)) and not hasattr(
            duration_s, "__float__"
        ):
            raise TypeError(f"duration_s must be a number of seconds, not {type(duration_s).__name__}")
        duration_s = float(duration_s)
        if not (math.isfinite(duration_s) and duration_s > 0):
            raise _adcs.InputError(f"duration_s = {duration_s}: allowed a finite number of seconds > 0")
    retries = _check_int("retries", retries, 0, 100)
    if threads is not None:
        threads = _check_int("threads", threads, 1, 4096)
    if batch_size is not None:
        batch_size = _check_int("batch_size", batch_size, 1, MAX_RUNS)
    if executor is not None and not (_is_dask(executor) or callable(getattr(executor, "submit", None))):
        raise TypeError(
            f"executor must be a concurrent.futures.Executor or a dask.distributed.Client (an object with "
            f"submit), not {type(executor).__name__}"
        )
    kind, text = _kind(scenario)
    base = int(_adcs.campaign_check(kind, text, seed, duration_s))
    if mcap_where is not None and not callable(mcap_where):
        raise TypeError(f"mcap_where must be a callable row -> bool, not {type(mcap_where).__name__}")
    if mcap_where is not None and mcap_dir is None:
        raise _adcs.InputError("mcap_where: given without mcap_dir (the folder the logs go to)")
    log_dir = _log_dir(mcap_dir)
    csv_p = _out_path("csv", csv, ".csv")
    pq_p = _out_path("parquet", parquet, ".parquet")
    if csv_p is not None and csv_p == pq_p:
        raise _adcs.InputError(f"parquet = {str(parquet)!r}: the same file as csv; give two different paths")
    if pq_p is not None:
        try:
            importlib.import_module("pyarrow.parquet")
        except ImportError:
            raise ImportError('parquet= needs pyarrow: pip install "adcs[parquet]"') from None
    _pandas()

    kept: Dict[int, str] = {}
    if resume:
        lines: List[str] = []
        if csv_p is not None and csv_p.exists():
            lines = _csv_lines(csv_p)
        elif pq_p is not None and pq_p.exists():
            cols = _columns()
            if pq_p.stat().st_size > 0:
                try:
                    df = _pandas().read_parquet(pq_p)
                except Exception as e:  # pyarrow's errors have no common base class worth naming
                    raise _adcs.InputError(
                        f"parquet = {str(parquet)!r}: cannot resume, not a readable Parquet file ({e})"
                    ) from None
                missing = [n for n, _ in cols if n not in df.columns]
                if missing:
                    raise _adcs.InputError(
                        f"parquet = {str(parquet)!r}: cannot resume, not adcs's campaign table (no column "
                        f"{missing[0]})"
                    )
                lines = [_line_of(r, cols) for r in df.to_dict("records")]
        idx = _adcs.campaign_verify(kind, text, lines, runs, base, duration_s)
        for k, line in zip(idx, lines):
            kept.setdefault(int(k), line)
    todo = [k for k in range(runs) if k not in kept]

    if executor is None:
        group = batch_size or 16
    else:
        workers = _workers(executor)
        group = batch_size or max(1, min(16, math.ceil(len(todo) / (4 * workers)) if todo else 1))
    sink = _Sink(csv_p, pq_p, kept, group)
    resubmitted = 0
    try:
        with SigtermAsInterrupt():
            if executor is None:
                _adcs.campaign_local(kind, text, todo, sink.add, base, duration_s, threads)
            elif todo:
                batches = [todo[i : i + group] for i in range(0, len(todo), group)]

                def on_rows(rows: Iterable[Tuple[int, str]]) -> None:
                    for k, line in rows:
                        sink.add(k, line)

                resubmitted = _gather(executor, (kind, text, base, duration_s), batches, on_rows, retries)
    finally:
        with _SignalsDeferred():
            sink.close()
    table = _frame([sink.lines[k] for k in sorted(sink.lines)])
    logs: Dict[int, pathlib.Path] = {}
    if log_dir is not None:
        from adcs.sim import simulate

        for row in table.to_dict("records"):
            if mcap_where is None or mcap_where(row):
                k = int(row["run"])
                path = log_dir / f"run_{k}.mcap"
                simulate(scenario, out=path, duration_s=duration_s, series=False, mc_run=(base, k))
                logs[k] = path
    c = Campaign(
        table,
        campaign_stats(table, runs),
        base,
        csv_p,
        pq_p,
        time.perf_counter() - t0,
        len(kept),
        resubmitted,
    )
    c.logs = logs
    return c


def _log_dir(p: Optional[PathLike]) -> Optional[pathlib.Path]:
    """``mcap_dir`` created (before the first run, so a bad folder fails at once)."""
    if p is None:
        return None
    d = pathlib.Path(p)
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise _adcs.InputError(f"mcap_dir = {str(d)!r}: cannot create the folder: {e}") from None
    if not os.access(d, os.W_OK):
        raise _adcs.InputError(f"mcap_dir = {str(d)!r}: the folder is not writable")
    return d


def _workers(executor: Any) -> int:
    """How many workers an executor has, for the default batch size (1 when it does not say)."""
    if _is_dask(executor):
        try:
            return max(1, sum(w.get("nthreads", 1) for w in executor.scheduler_info()["workers"].values()))
        except Exception:
            return 1
    n = getattr(executor, "_max_workers", None)
    return int(n) if isinstance(n, int) and n > 0 else 1
