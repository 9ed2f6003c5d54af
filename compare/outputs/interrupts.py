"""Ctrl-C and SIGTERM: stop once, clean up undisturbed.

The first SIGINT or SIGTERM raises :class:`KeyboardInterrupt` where the program is; any further
one is recorded and ignored, so the cleanup it triggers (removing temporary files and folders)
runs to the end even under a double Ctrl-C.  :func:`deferred` holds both signals off while a
set of outputs is moved into place, so a run is either committed whole or not at all.  (Not by
``pthread_sigmask``: it blocks one thread only, and the kernel may deliver the signal to another.)
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys
from typing import Iterator

_received: list[int] = []
outputs: dict = {"folder": None, "committed": []}
"""What the run has written so far: the --out folder and the files already moved into it."""


_quiet: list[bool] = []
_deferring: list[bool] = []
_wakeup: dict = {"read": None, "write": None, "previous": -1}
"""The wakeup pipe: CPython's C-level handler writes each signal's number there the moment the
signal arrives, so the order of arrival is known even when two signals land before the
interpreter runs any Python handler (it then runs them by signal number, SIGINT first)."""


def _arrived() -> list[int]:
    """The SIGINT/SIGTERM numbers the wakeup pipe holds, in their order of arrival (emptied)."""
    fd, got = _wakeup["read"], b""
    while fd is not None:
        try:
            chunk = os.read(fd, 512)
        except OSError:  # empty (BlockingIOError) or gone
            break
        if not chunk:
            break
        got += chunk
    return [n for n in got if n in (signal.SIGINT, signal.SIGTERM)]


def _handler(signum, frame) -> None:
    first = not _received
    if first:
        arrived = _arrived()  # the first to arrive, not the first CPython happens to run
        _received.extend(arrived if signum in arrived else [*arrived, signum])
    else:
        _received.append(signum)
    if not first or _quiet or _deferring:  # stopping, done, or committing: record, do not raise
        return
    raise KeyboardInterrupt


def _close_wakeup() -> None:
    for key in ("read", "write"):
        if _wakeup[key] is not None:
            try:
                os.close(_wakeup[key])
            except OSError:
                pass
            _wakeup[key] = None


def _open_wakeup() -> None:
    """A non-blocking pipe as CPython's signal wakeup fd (the main thread only; else none).

    The new pipe is set before an earlier one of ours is closed, so that no signal is ever
    written to a closed wakeup fd."""
    try:
        read, write = os.pipe()
        os.set_blocking(read, False)
        os.set_blocking(write, False)
    except OSError:
        return
    try:
        previous = signal.set_wakeup_fd(write, warn_on_full_buffer=False)
    except (ValueError, OSError):  # not the main thread: order by handler alone
        os.close(read)
        os.close(write)
        return
    if previous not in (-1, _wakeup["write"]):
        _wakeup["previous"] = previous
    _close_wakeup()
    _wakeup.update(read=read, write=write)


def install() -> dict:
    """Route SIGINT and SIGTERM to :func:`_handler` (early, in the main thread); returns the
    handlers it replaced, for :func:`restore`."""
    _received.clear()
    _quiet.clear()
    _deferring.clear()
    outputs.update(folder=None, committed=[])
    _open_wakeup()
    return {sig: signal.signal(sig, _handler) for sig in (signal.SIGINT, signal.SIGTERM)}


def quiet() -> None:
    """From now on a signal is recorded, not raised: the run is over and only exits."""
    _quiet.append(True)


def restore(previous: dict) -> None:
    """Put back the handlers :func:`install` replaced (a caller running main() in-process)."""
    for sig, handler in previous.items():
        signal.signal(sig, handler)
    if _wakeup["write"] is not None:
        try:
            signal.set_wakeup_fd(_wakeup["previous"])
        except (ValueError, OSError):
            pass
        _wakeup["previous"] = -1
        _close_wakeup()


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
