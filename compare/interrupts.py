"""Ctrl-C and SIGTERM: stop once, clean up undisturbed.

The first SIGINT or SIGTERM raises :class:`KeyboardInterrupt` where the program is; any further
one is recorded and ignored, so the cleanup it triggers (removing temporary files and folders)
runs to the end even under a double Ctrl-C.  :func:`deferred` holds both signals off while a
set of outputs is moved into place, so a run is either committed whole or not at all.  (Not by
``pthread_sigmask``: it blocks one thread only, and the kernel may deliver the signal to another.)
"""
from __future__ import annotations

import contextlib
import signal
import sys
from typing import Iterator

_received: list[int] = []
outputs: dict = {"folder": None, "committed": []}
"""What the run has written so far: the --out folder and the files already moved into it."""


_quiet: list[bool] = []
_deferring: list[bool] = []


def _handler(signum, frame) -> None:
    if _received or _quiet or _deferring:  # stopping, done, or committing: record, do not raise now
        _received.append(signum)
        return
    _received.append(signum)
    raise KeyboardInterrupt


def install() -> dict:
    """Route SIGINT and SIGTERM to :func:`_handler` (early, in the main thread); returns the
    handlers it replaced, for :func:`restore`."""
    _received.clear()
    _quiet.clear()
    _deferring.clear()
    outputs.update(folder=None, committed=[])
    return {sig: signal.signal(sig, _handler) for sig in (signal.SIGINT, signal.SIGTERM)}


def quiet() -> None:
    """From now on a signal is recorded, not raised: the run is over and only exits."""
    _quiet.append(True)


def restore(previous: dict) -> None:
    """Put back the handlers :func:`install` replaced (a caller running main() in-process)."""
    for sig, handler in previous.items():
        signal.signal(sig, handler)


def first_signal() -> int:
    """The signal that stopped the run (SIGINT where none was recorded: a plain KeyboardInterrupt)."""
    return _received[0] if _received else int(signal.SIGINT)


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM off inside the block: a signal that arrives meanwhile is recorded
    by the handler (whichever thread the kernel delivered it to, Python runs the handler in the
    main thread) and raises KeyboardInterrupt only when the block has ended."""
    already = bool(_received)
    _deferring.append(True)
    try:
        yield
    finally:
        _deferring.pop()
    if _received and not already:
        raise KeyboardInterrupt


def report_stop() -> int:
    """One line on stderr saying what the interrupted run left, and the exit code 128 + signal."""
    signum = first_signal()
    name = "SIGTERM" if signum == signal.SIGTERM else "Ctrl-C"
    folder, done = outputs["folder"], outputs["committed"]
    if folder is None:
        what = "no output file was written"
    elif not done:
        what = f"nothing was written to {folder} (it is as it was)"
    else:
        what = f"the outputs in {folder} are complete ({len(done)} files)"
    try:
        print(f"interrupted ({name}): {what}", file=sys.stderr)
    except (OSError, ValueError, AttributeError):
        pass
    return 128 + int(signum)
