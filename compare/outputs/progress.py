"""Progress on stderr: a bar redrawn on a terminal (not with ``--quiet``), or -- for the long
runs a log file records, the design studies -- a line every few seconds."""
from __future__ import annotations

import math
import sys
import time


class Progress:
    """``with Progress(n, "FE poses") as bar: bar.advance()``.

    Parameters
    ----------
    total : int
        The count of things to do.
    label : str
        What they are ("FE poses", "designs").
    enabled : bool or None
        None: only on a terminal.
    stream : file, optional
        stderr by default.
    rate : bool
        Show done/total, the percentage, the rate (``label``/s) and the time left instead of a bar.
    log_every_s : float or None
        On a stream that is not a terminal, one line every this many seconds (None: redrawn in
        place, as on a terminal).
    redraw_s : float
        The least time between two redraws on a terminal.
    """

    def __init__(self, total: int, label: str, enabled: bool | None = None, stream=None, rate: bool = False,
                 log_every_s: float | None = None, redraw_s: float = 0.1):
        self.total, self.label, self.done = max(int(total), 1), label, 0
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = self.tty if enabled is None else enabled
        self.rate, self.redraw_s = rate, redraw_s
        self.lines = log_every_s is not None and not self.tty
        self.every = log_every_s if self.lines else redraw_s
        self.start = time.monotonic()
        self._last = 0.0
        self._inline = False  # something drawn with "\r": a newline ends it

    def __enter__(self) -> "Progress":
        return self

    def text(self, now: float) -> str:
        if not self.rate:
            width = 30
            filled = int(width * self.done / self.total)
            return f"{self.label} [{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total}"
        rate = self.done / max(now - self.start, 1e-9)
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        return (f"{self.label} {self.done}/{self.total} ({100 * self.done / self.total:.0f} %), {rate:.3g} "
                f"{self.label}/s, ETA {eta:.0f} s")

    def advance(self, n: int = 1) -> None:
        self.done += n
        now = time.monotonic()
        if not self.enabled or (now - self._last < self.every and self.done < self.total):
            return
        self._last = now
        try:
            if self.lines:
                self.stream.write(self.text(now) + "\n")
            else:
                self.stream.write("\r" + self.text(now) + (" " * 8 if self.rate else ""))
                self._inline = True
            self.stream.flush()
        except (OSError, ValueError):
            self.enabled = False

    def close(self) -> None:
        if self.enabled and self._inline:
            try:
                self.stream.write("\n")
                self.stream.flush()
            except (OSError, ValueError):
                pass

    def __exit__(self, *exc) -> None:
        self.close()
