"""``python -m compare CASE.yaml``: run a case and print its report.

Only the standard library is imported here; everything heavy (numpy, scipy, the models) is
imported inside :func:`main`, after SIGINT and SIGTERM are routed to a clean stop, so Ctrl-C at
any moment -- during the imports too -- ends with exit code 130 (143 for SIGTERM) and one line.
"""
from __future__ import annotations

import sys
from typing import Sequence

from . import interrupts

_PREVIOUS = interrupts.install()  # as early as the package allows: Ctrl-C during the imports is clean too


def main(argv: Sequence[str] | None = None, keep_handlers: bool = False) -> int:
    """Entry point; returns the exit code (0 ok, 1 ``--check`` failed, 2 bad input, 130/143
    interrupted, 141 standard output closed by its reader).

    The SIGINT/SIGTERM handlers are put back on return, unless ``keep_handlers`` (the
    command line keeps them to its exit, so a late second Ctrl-C stays quiet).
    """
    previous = interrupts.install()
    if previous.get(interrupts.signal.SIGINT) is interrupts._handler:  # installed at import already
        previous = _PREVIOUS
    try:
        from .cli import run

        return run(argv)
    except KeyboardInterrupt:
        return interrupts.report_stop()
    finally:
        if keep_handlers:
            interrupts.quiet()
        else:
            interrupts.restore(previous)


def _exit(code: int) -> None:
    """Flush and exit with ``code`` at once, without the interpreter's finalization.

    The run is over (its files closed, its staging folders removed); what finalization would
    add is a window in which CPython has put the default SIGINT handler back, so a Ctrl-C that
    lands there ends the process by the signal instead of with ``code`` -- and, after an
    interrupt, a KeyboardInterrupt that landed inside an extension's import can leave CPython
    believing it went unhandled.
    """
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError, AttributeError):
            pass
    import os

    os._exit(code)


if __name__ == "__main__":
    _exit(main(keep_handlers=True))
