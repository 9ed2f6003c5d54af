"""What a run says: standard output that records its failures, one-line messages on stderr, the
exit code of ``--check``, a report rendered in the format asked for."""
from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass
from typing import Callable

BROKEN_PIPE = 141
"""Exit code when the reader of standard output went away (128 + SIGPIPE, as a tool stopped by it)."""


def say(text: str) -> None:
    """One line on stderr; nothing if stderr itself is closed."""
    try:
        print(text, file=sys.stderr, flush=True)
    except (OSError, ValueError, AttributeError):
        pass


class Stdout:
    """Standard output that records its failures instead of raising: ``broken`` when the reader
    left (a pipe), ``error`` when a write failed otherwise."""

    def __init__(self):
        self.broken, self.error = False, None

    def write(self, text: str) -> None:
        """Write all of ``text``.  To a real file descriptor it goes by ``os.write`` in a loop:
        Python's buffered writer reports a short write into a pipe whose reader left as a
        success, and the broken pipe would go unseen."""
        stream = sys.stdout
        if stream is None:
            self.error = "it is closed"
            return
        try:
            fd = stream.fileno()
        except (AttributeError, OSError, ValueError):
            fd = None
        try:
            if fd is None:
                stream.write(text)
                stream.flush()
            else:
                stream.flush()
                data = memoryview(text.encode(getattr(stream, "encoding", None) or "utf-8", errors="replace"))
                while data:
                    data = data[os.write(fd, data):]
        except BrokenPipeError:
            self.broken = True
            self._silence()
        except (OSError, ValueError) as exc:
            self.error = getattr(exc, "strerror", None) or str(exc)
            self._silence()

    @staticmethod
    def _silence() -> None:
        """Point fd 1 at /dev/null so the interpreter's final flush cannot fail loudly."""
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.close(devnull)
        except OSError:
            pass
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            sys.stdout = None


@dataclass
class Job:
    """What a run produced: the text for stdout, the writer of its --out files (into a folder,
    returning the paths), and the FE - analytic difference ``--check`` judges (None: nothing to
    compare, with ``why``)."""

    text: str
    write: Callable | None
    worst: float | None
    why: str = ""


def _render(fmt: str, summary: dict, render_text, render_csv, render_markdown) -> str:
    """A report or summary as JSON, CSV (``render_csv()``), Markdown or text."""
    from compare.outputs.jsonout import dumps

    if fmt == "json":
        return dumps(summary)
    if fmt == "csv":
        return render_csv()
    if fmt == "markdown":
        return render_markdown(summary)
    return render_text(summary)


def _check(args, job: Job) -> int:
    if args.check is None:
        return 0
    if job.worst is None or not math.isfinite(job.worst):
        say(f"check failed: {job.why or 'nothing to compare'}")
        return 1
    if not job.worst <= args.check:
        say(f"check failed: FE and analytic differ by {job.worst:.3e} (relative) > {args.check:g}")
        return 1
    return 0
