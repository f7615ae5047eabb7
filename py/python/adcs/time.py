"""Epochs: calendar dates, ``datetime`` and ``numpy.datetime64`` to and from the package's epoch.

The package's epoch (every ``epoch_utc_s`` argument) is **UTC seconds since J2000**, 2000-01-01 12:00:00
UTC, in the POSIX convention of ``adcs_core::models::time``: every day has 86 400 s, so a leap second is
not representable and the count is the calendar difference (the same rule as Python's ``datetime`` and
numpy's ``datetime64``, which the conversions below are therefore exact for, to the microsecond or the
nanosecond). TT, which the Sun and precession models use, is UTC + 32.184 s + (TAI − UTC) with the IERS
leap-second table (:func:`tai_minus_utc_s`: 37 s since 2017-01-01).

* :func:`epoch_utc_s`: ``datetime`` (naive ones are taken as UTC), ``date``, ``np.datetime64`` (scalar
  or array), an ISO string ``"2024-03-20T12:00:00Z"`` or a number (already seconds) → seconds since J2000.
* :func:`from_calendar`: year, month, day, hour, minute, second (arrays broadcast) → seconds since J2000.
* :func:`to_datetime` (one epoch → aware ``datetime`` in UTC), :func:`to_datetime64` (array → ``datetime64[ns]``),
  :func:`to_iso` (→ the scenario's ``epoch_utc`` string).
"""

from __future__ import annotations

import datetime as _dt
import numbers
from typing import Any, Union

import numpy as np
from numpy.typing import NDArray

from adcs import _adcs

__all__ = [
    "J2000_UTC",
    "epoch_utc_s",
    "from_calendar",
    "tai_minus_utc_s",
    "to_datetime",
    "to_datetime64",
    "to_iso",
]

#: The package's epoch origin, 2000-01-01 12:00:00 UTC.
J2000_UTC = _dt.datetime(2000, 1, 1, 12, 0, 0, tzinfo=_dt.timezone.utc)
_J2000_NS = np.datetime64("2000-01-01T12:00:00", "ns")

# IERS leap-second table: (first day in force, TAI - UTC in s), the same table as adcs_core's.
_LEAP = [
    ("1972-01-01", 10), ("1972-07-01", 11), ("1973-01-01", 12), ("1974-01-01", 13),
    ("1975-01-01", 14), ("1976-01-01", 15), ("1977-01-01", 16), ("1978-01-01", 17),
    ("1979-01-01", 18), ("1980-01-01", 19), ("1981-07-01", 20), ("1982-07-01", 21),
    ("1983-07-01", 22), ("1985-07-01", 23), ("1988-01-01", 24), ("1990-01-01", 25),
    ("1991-01-01", 26), ("1992-07-01", 27), ("1993-07-01", 28), ("1994-07-01", 29),
    ("1996-01-01", 30), ("1997-07-01", 31), ("1999-01-01", 32), ("2006-01-01", 33),
    ("2009-01-01", 34), ("2012-07-01", 35), ("2015-07-01", 36), ("2017-01-01", 37),
]  # fmt: skip

EpochLike = Union[float, str, _dt.datetime, _dt.date, np.datetime64, NDArray[Any]]


def _bad(name: str, value: Any) -> Exception:
    return _adcs.InputError(
        f"`{name}`: cannot read {value!r} ({type(value).__name__}) as an epoch; allowed: a datetime, "
        "a date, a numpy datetime64, an ISO string 'YYYY-MM-DDTHH:MM:SS[.fff][Z]' or UTC seconds since "
        "J2000 (float)"
    )


def _from_datetime(d: _dt.datetime) -> float:
    if d.tzinfo is None:
        d = d.replace(tzinfo=_dt.timezone.utc)
    delta = d - J2000_UTC
    # Integer arithmetic to the microsecond, then one rounding to float.
    us = (delta.days * 86_400 + delta.seconds) * 1_000_000 + delta.microseconds
    return us / 1e6


#: J2000 (2000-01-01T12:00:00 UTC) in POSIX seconds.
_J2000_POSIX_S = 946_728_000


def _from_datetime64(a: NDArray[Any]) -> NDArray[np.float64]:
    # Ticks since 1970 in the input's resolution (ns and finer as ns, coarser as µs), split into whole
    # seconds before J2000 is subtracted: ns ticks relative to J2000 would overflow int64 beyond
    # ±292 years (1707-2292) and wrap to a wrong date.
    unit = np.datetime_data(a.dtype)[0]
    per_s = 1_000_000_000 if unit in ("ns", "ps", "fs", "as") else 1_000_000
    ticks = a.astype("datetime64[ns]" if per_s == 1_000_000_000 else "datetime64[us]").astype(np.int64)
    bad = np.isnat(a)
    whole = (ticks // per_s - _J2000_POSIX_S).astype(np.float64)
    out = whole + (ticks % per_s).astype(np.float64) / per_s
    return np.where(bad, np.nan, out)


def epoch_utc_s(value: Any, *, name: str = "epoch") -> Any:
    """UTC seconds since J2000 (POSIX days of 86 400 s, see the module doc) of ``value``: a ``datetime``
    (naive = UTC), a ``date`` (its midnight UTC), ``np.datetime64`` scalar or array (any unit), an ISO
    string, or a number / float array (returned as float). A float for a scalar, an array for an array.

    >>> epoch_utc_s("2000-01-01T12:00:00Z")
    0.0
    >>> epoch_utc_s(np.datetime64("2024-03-20"))
    764164800.0
    """
    if isinstance(value, _dt.datetime):
        return _from_datetime(value)
    if isinstance(value, _dt.date):
        return _from_datetime(_dt.datetime(value.year, value.month, value.day))
    if isinstance(value, str):
        s = value.strip()
        if s.endswith("Z"):
            s = s[:-1]
        try:
            d = np.datetime64(s, "ns")
        except ValueError:
            raise _bad(name, value) from None
        return float(_from_datetime64(np.asarray(d)))
    if isinstance(value, np.datetime64):
        return float(_from_datetime64(np.asarray(value)))
    if isinstance(value, bool):
        raise _bad(name, value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, (np.ndarray, list, tuple)):
        a = np.asarray(value)
        if a.dtype.kind == "M":
            return _from_datetime64(a)
        if a.dtype.kind == "O" and a.size and all(isinstance(v, (_dt.date, str)) for v in a.flat):
            return np.vectorize(lambda v: epoch_utc_s(v, name=name), otypes=[np.float64])(a)
        if a.dtype.kind in "fiu":
            return a.astype(np.float64)
    raise _bad(name, value)


def from_calendar(
    year: Any, month: Any, day: Any, hour: Any = 0, minute: Any = 0, second: Any = 0.0
) -> Any:
    """UTC seconds since J2000 of a proleptic Gregorian calendar date and time of day (arrays broadcast;
    ``second`` may be fractional, in [0, 60)).

    >>> from_calendar(2000, 1, 1, 12)
    0.0
    """
    y, mo, d = (np.asarray(v, dtype=np.int64) for v in (year, month, day))
    if np.any((mo < 1) | (mo > 12)):
        raise _adcs.InputError(f"`month` must be in [1, 12]; got {month!r}")
    h, mi = np.asarray(hour, dtype=np.int64), np.asarray(minute, dtype=np.int64)
    s = np.asarray(second, dtype=np.float64)
    if np.any((h < 0) | (h > 23)) or np.any((mi < 0) | (mi > 59)):
        raise _adcs.InputError("`hour` must be in [0, 23] and `minute` in [0, 59]")
    if np.any(~np.isfinite(s)) or np.any((s < 0) | (s >= 60)):
        raise _adcs.InputError(f"`second` must be finite, in [0, 60); got {second!r}")
    # Days from civil (H. Hinnant's algorithm), vectorised: days since 1970-01-01.
    yy = y - (mo <= 2)
    era = np.floor_divide(yy, 400)
    yoe = yy - era * 400
    mp = (mo + 9) % 12
    doy = (153 * mp + 2) // 5 + d - 1
    dim = np.array([31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31])[mo - 1]
    leap = ((y % 4 == 0) & (y % 100 != 0)) | (y % 400 == 0)
    if np.any((d < 1) | (d > dim) | ((mo == 2) & (d == 29) & ~leap)):
        raise _adcs.InputError(f"`day` {day!r} is not a day of month {month!r} of year {year!r}")
    doe = yoe * 365 + yoe // 4 - yoe // 100 + doy
    days = era * 146_097 + doe - 719_468 - 10_957  # since 2000-01-01
    out = (days * 86_400 + h * 3600 + mi * 60 - 43_200).astype(np.float64) + s
    return float(out) if out.ndim == 0 else out


def to_datetime64(epoch_utc_s: Any) -> NDArray[Any]:
    """``datetime64[ns]`` of UTC seconds since J2000 (scalar or array; NaN → NaT)."""
    s = np.asarray(epoch_utc_s, dtype=np.float64)
    whole = np.floor(np.where(np.isfinite(s), s, 0.0))
    ns = whole.astype(np.int64) * 1_000_000_000 + np.round((np.where(np.isfinite(s), s, 0.0) - whole) * 1e9).astype(np.int64)
    out = _J2000_NS + ns.astype("timedelta64[ns]")
    return np.where(np.isfinite(s), out, np.datetime64("NaT"))


def to_datetime(epoch_utc_s: float) -> _dt.datetime:
    """Aware ``datetime`` (UTC, microsecond resolution) of one epoch in UTC seconds since J2000.

    >>> to_datetime(0.0).isoformat()
    '2000-01-01T12:00:00+00:00'
    """
    s = float(epoch_utc_s)
    if not np.isfinite(s):
        raise _adcs.InputError(f"`epoch_utc_s` must be finite; got {epoch_utc_s!r}")
    return J2000_UTC + _dt.timedelta(microseconds=round(s * 1e6))


def to_iso(epoch_utc_s: float) -> str:
    """The scenario's ``epoch_utc`` form, ``YYYY-MM-DDTHH:MM:SS[.ffffff]Z``, of one epoch.

    >>> to_iso(764164800.0)
    '2024-03-20T00:00:00Z'
    """
    d = to_datetime(epoch_utc_s)
    base = d.strftime("%Y-%m-%dT%H:%M:%S")
    return (base + (f".{d.microsecond:06d}" if d.microsecond else "")) + "Z"


def tai_minus_utc_s(epoch: Any) -> Any:
    """TAI − UTC, s, at ``epoch`` (anything :func:`epoch_utc_s` reads), from the IERS leap-second table:
    10 s before 1972 too (the core's rule), 37 s since 2017-01-01.

    >>> tai_minus_utc_s("2024-03-20T00:00:00Z")
    37
    """
    s = np.asarray(epoch_utc_s(epoch, name="epoch"), dtype=np.float64)
    starts = np.array([epoch_utc_s(d + "T00:00:00Z") for d, _ in _LEAP])
    values = np.array([v for _, v in _LEAP])
    idx = np.searchsorted(starts, s, side="right") - 1
    out = values[np.clip(idx, 0, len(values) - 1)]
    return int(out) if out.ndim == 0 else out
