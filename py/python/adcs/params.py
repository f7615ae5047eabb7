"""The flight cycle's parameter table (``adcs_core::params``).

* :class:`ParamTable`: one float per stable parameter id; ``set`` by id or name (refused values raise
  :class:`~adcs.InputError` naming the id, value and range), the versioned CRC-32 byte image
  (``to_bytes`` / ``ParamTable.from_bytes``), ``validate(precision)`` into the flight configuration.
* :func:`info`: every parameter's id, name, unit, kind, range, default and meaning as a DataFrame.
"""

import importlib
from typing import Any

from adcs._adcs import ParamTable, params_info

__all__ = ["ParamTable", "info"]


def info() -> Any:
    """Every parameter's metadata in id order: a pandas DataFrame indexed by ``id`` with columns
    ``name``, ``unit`` (SI), ``kind``, ``min``, ``max``, ``default``, ``doc``."""
    pd: Any = importlib.import_module("pandas")
    return pd.DataFrame(params_info()).set_index("id")
