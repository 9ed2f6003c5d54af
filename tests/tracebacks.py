"""Whose code a traceback went through: the project's frames, told by its packages.

A frame is the project's when its file lies inside one of the project's package folders (fem,
analytic, compare, benchmarks), as the imported packages report them -- not when its path merely
starts with the checkout's: a virtual environment inside the checkout (the README's Quick start
makes ``.venv`` there) holds the editable install's import finder, the interpreter's ``site``
hooks and every dependency, and a traceback through them is not the project's.
"""
from __future__ import annotations

import re
import signal
import time
from pathlib import Path

import analytic
import benchmarks
import compare
import fem

PACKAGE_FOLDERS = tuple(Path(package.__file__).resolve().parent for package in (fem, analytic, compare, benchmarks))
"""The folders the project's packages are imported from (the checkout's, or an installed wheel's)."""

_FRAME = re.compile(r'^\s*File "(?P<file>[^"\n]+)", line \d+', re.MULTILINE)


def project_frames(text: str, cwd: Path | None = None) -> list[str]:
    """The files of the frames of tracebacks in ``text`` that are the project's, in order.

    ``cwd``: the folder a relative frame path is relative to (the traced process's working
    folder); frames such as ``<frozen runpy>`` name no file and are never the project's.
    """
    found = []
    for name in _FRAME.findall(text):
        if name.startswith("<"):
            continue
        path = Path(name)
        path = (cwd / path if cwd is not None and not path.is_absolute() else path).resolve()
        if any(path.is_relative_to(folder) for folder in PACKAGE_FOLDERS):
            found.append(name)
    return found


_FRAME_LINE = re.compile(r'^\s*File "(?P<file>[^"\n]+)", line (?P<line>\d+)', re.MULTILINE)
_FIRST_HANDLER = "_signal.signal(_sig, _early_handler)"


def stopped_before_the_program(text: str, cwd: Path | None = None) -> bool:
    """Whether ``text`` is CPython's own report of a KeyboardInterrupt that came before the
    program's first signal handler (``python -m compare``): every frame of the project in it lies
    in ``compare/__init__.py`` (runpy imports the package before its ``__main__``) or in
    ``compare/__main__.py`` above the line that installs the early handler.

    Until that line runs, SIGINT is CPython's default handler: a KeyboardInterrupt where the
    program is -- in ``site``, the editable install's finder, runpy, or the few lines of ours
    that run first (a loaded machine can stop a process for milliseconds anywhere there).  Past
    it, the program's ``__main__`` frame stands at or below that line in every traceback, so
    a traceback from the program's own run is never taken for one of these.
    """
    if "KeyboardInterrupt" not in text:
        return False
    package = PACKAGE_FOLDERS[2]  # compare
    source = (package / "__main__.py").read_text(encoding="utf-8").splitlines()
    first = next((n for n, line in enumerate(source, 1) if _FIRST_HANDLER in line), 0)
    for match in _FRAME_LINE.finditer(text):
        name, line = match.group("file"), int(match.group("line"))
        if name.startswith("<"):
            continue
        path = Path(name)
        path = (cwd / path if cwd is not None and not path.is_absolute() else path).resolve()
        if not any(path.is_relative_to(folder) for folder in PACKAGE_FOLDERS):
            continue
        if path == package / "__init__.py" or (path == package / "__main__.py" and line < first):
            continue
        return False
    return True


def wait_for_sigint_handler(pid: int, timeout: float = 30.0) -> None:
    """Return once process ``pid`` catches SIGINT: CPython installs its handler early in its start,
    before ``site`` and any import; a SIGINT sent before that ends the process by the signal's
    default action (returncode -2, nothing written) before a line of Python ran -- a start that
    a loaded machine can stretch past any fixed delay.  Linux (``/proc/PID/status``, SigCgt);
    where there is no /proc, or the process has ended, it returns at once.
    """
    status, deadline = Path(f"/proc/{pid}/status"), time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            caught = re.search(r"^SigCgt:\s*([0-9a-fA-F]+)", status.read_text(), re.MULTILINE)
        except OSError:
            return
        if caught is None or int(caught.group(1), 16) >> (signal.SIGINT - 1) & 1:
            return
        time.sleep(0.002)
