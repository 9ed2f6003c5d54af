"""``python -m compare ARGS`` run in the test's own process: :func:`compare.__main__.main`.

For the tests that judge what a run reports (its JSON, its files, its exit code), not how the
process behaves (a signal, a closed pipe, the imports at start): those stay subprocesses
(tests/test_cli.py, tests/test_hostile_inputs.py, tests/test_signal_during_startup.py).  In
process a run skips the interpreter's start and the imports of numpy, scipy and matplotlib
(about 0.6 s of CPU a run on this project's 2-core VM) and shares the worker's caches.
"""
from __future__ import annotations

import contextlib
import io
import os
import subprocess
from pathlib import Path

from compare.__main__ import main
from conftest import ROOT


def run_main(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """What ``subprocess.run([python, -m, compare, *args], cwd=cwd, capture_output=True,
    text=True)`` returns, from ``main(args)`` in this process: ``returncode`` (argparse's exit
    code where it stops the run), ``stdout`` and ``stderr`` as text."""
    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main([str(a) for a in args])
            except SystemExit as stop:  # argparse: --help, a bad flag
                code = stop.code if isinstance(stop.code, int) else 2
    finally:
        os.chdir(here)
    return subprocess.CompletedProcess(["compare", *map(str, args)], code, out.getvalue(), err.getvalue())
