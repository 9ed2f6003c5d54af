"""A Ctrl-C or SIGTERM at any moment of the program's start, made deterministic: the signal is
sent while main() installs the run's handler again (before its own handling starts) -- the
window in which a loaded machine once gave a traceback and exit -2 (killed by SIGINT) instead of
one line and 130.  The program's contract (docs/cli.md, exit codes): 128 + the signal, one
line, no traceback."""
from __future__ import annotations

import signal
import subprocess
import sys

import pytest

from conftest import ROOT

SCRIPT = """
import os, runpy, signal, sys
from compare.outputs import interrupts
real, calls = interrupts.install, []
def install():
    calls.append(1)
    previous = real()
    if len(calls) == {call}:
        os.kill(os.getpid(), signal.{name})
    return previous
interrupts.install = install
sys.argv = ["compare", "cases/case1.yaml"]
runpy.run_module("compare", run_name="__main__", alter_sys=True)
"""


@pytest.mark.parametrize("call", [1, 2], ids=["at-import", "in-main"])
@pytest.mark.parametrize("name, code", [("SIGINT", 130), ("SIGTERM", 143)])
def test_a_signal_while_the_handler_is_installed(call, name, code):
    proc = subprocess.run([sys.executable, "-c", SCRIPT.format(call=call, name=name)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    label = "Ctrl-C" if name == "SIGINT" else "SIGTERM"
    assert proc.returncode == code, proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines()[-1] == f"interrupted ({label}): no output file was written"
    assert proc.stdout == ""
