"""``python -m compare CASE.yaml``: run a case and print its report.

Only the standard library is imported here; everything heavy (numpy, scipy, the models) is
imported inside :func:`main`, after SIGINT and SIGTERM are routed to a clean stop, so Ctrl-C at
any moment -- during the imports too -- ends with exit code 130 (143 for SIGTERM) and one line.
"""
from __future__ import annotations

import _signal  # built in and loaded before any Python code runs: no import window before the handler
import sys

_early: list[int] = []


def _early_handler(signum, frame) -> None:
    """Until :mod:`compare.outputs.interrupts` is imported: the first SIGINT/SIGTERM raises, later ones wait."""
    _early.append(signum)
    if len(_early) == 1:
        raise KeyboardInterrupt


def _stopped_while_starting() -> None:
    """A signal during this module's own imports: one line, exit code 128 + signal, no traceback."""
    installed = sys.modules.get(f"{__package__}.outputs.interrupts")  # it may have taken over already
    received = _early or (getattr(installed, "_received", None) or [])
    signum = received[0] if received else _signal.SIGINT
    name = "SIGTERM" if signum == _signal.SIGTERM else "Ctrl-C"
    try:
        sys.stderr.write(f"interrupted ({name}): no output file was written\n")
        sys.stderr.flush()
    except (OSError, ValueError, AttributeError):
        pass
    import os

    os._exit(128 + int(signum))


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
        from compare.cli.main import run

        return run(argv)
    except KeyboardInterrupt:
        return interrupts.report_stop()
    except Exception:
        if interrupts._received:
            # the signal raised inside a C extension's import (numpy turns it into ImportError,
            # "PyCapsule_Import could not import module"): the stop, not a failure of the run
            return interrupts.report_stop()
        raise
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


_ORIGINAL = {_sig: _signal.getsignal(_sig) for _sig in (_signal.SIGINT, _signal.SIGTERM)}
_PREVIOUS = _ORIGINAL  # what main() puts back for an in-process caller
# Only as the program (python -m compare): imported -- by a test, or re-imported as __mp_main__
# by a Dask worker process spawned from the program -- the module leaves the handlers alone.
_PROGRAM = __name__ == "__main__"
try:  # one block from the first handler to the run's end: no signal lands outside it
    if _PROGRAM:
        for _sig in _ORIGINAL:
            _signal.signal(_sig, _early_handler)
    from typing import Sequence

    from compare.outputs import interrupts

    if _PROGRAM:
        interrupts.install()  # the run's handler from here on (it replaces the early one)
        # main() installs it again before its own handling starts: a signal there lands here
        _code = main(keep_handlers=True)
except KeyboardInterrupt:
    if _PROGRAM:
        _stopped_while_starting()
    raise
if _PROGRAM:
    _exit(_code)  # main() left the handlers quiet: a late signal is recorded, not raised
