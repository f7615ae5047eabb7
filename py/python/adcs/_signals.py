"""SIGTERM handled like Ctrl-C while a run or a campaign is in progress, so that a terminated process
still finishes its log and closes its tables whole (the CLI does the same, docs/reliability.md)."""

from __future__ import annotations

import signal
import threading
from typing import Any


class SigtermAsInterrupt:
    """While the block runs in the main thread, SIGTERM raises ``KeyboardInterrupt`` (as Ctrl-C does);
    the previous handler is restored after. Outside the main thread Python cannot install handlers, and
    nothing changes."""

    def __enter__(self) -> None:
        self._old: Any = None
        if threading.current_thread() is threading.main_thread():

            def raise_interrupt(signum: int, frame: Any) -> None:
                raise KeyboardInterrupt(f"signal {signum}")

            self._old = signal.signal(signal.SIGTERM, raise_interrupt)

    def __exit__(self, *exc: Any) -> None:
        if self._old is not None:
            signal.signal(signal.SIGTERM, self._old)
