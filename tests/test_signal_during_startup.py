"""A Ctrl-C or SIGTERM at any moment of the program's start, made deterministic: the signal is
sent while main() installs the run's handler again (before its own handling starts) -- the
window in which a loaded machine once gave a traceback and exit -2 (killed by SIGINT) instead of
one line and 130.  The program's contract (docs/cli.md, exit codes): 128 + the signal, one
line, no traceback."""
from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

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


def test_a_traceback_from_before_the_first_handler_is_told_from_one_of_the_run():
    """tests/tracebacks.py's stopped_before_the_program, on tracebacks written as CPython writes
    them: CPython's KeyboardInterrupt while runpy imports compare/__init__.py, or in the lines of
    compare/__main__.py above its first handler, is the start's; any frame of the run (below
    that line, or in another module of the project) or another exception is the program's."""
    import compare
    from tracebacks import stopped_before_the_program

    package = Path(compare.__file__).resolve().parent
    source = (package / "__main__.py").read_text(encoding="utf-8").splitlines()
    first = next(n for n, line in enumerate(source, 1) if "_signal.signal(_sig, _early_handler)" in line)

    def traceback(*frames, error="KeyboardInterrupt"):
        lines = ["Traceback (most recent call last):", '  File "<frozen runpy>", line 189, in _run_module_as_main']
        lines += [f'  File "{path}", line {line}, in <module>' for path, line in frames]
        return "\n".join(lines + [error]) + "\n"

    site = "/usr/lib/python3/contextlib.py"
    assert stopped_before_the_program(traceback((site, 6)))
    assert stopped_before_the_program(traceback((package / "__init__.py", 20)))
    assert stopped_before_the_program(traceback((package / "__main__.py", first - 2)))
    assert stopped_before_the_program(traceback((Path("compare") / "__main__.py", first - 2)), ROOT)  # relative
    assert not stopped_before_the_program(traceback((package / "__main__.py", first + 5)))
    assert not stopped_before_the_program(traceback((package / "__main__.py", first + 5), (package / "__main__.py", 19)))
    assert not stopped_before_the_program(traceback((package / "cli" / "main.py", 12)))
    assert not stopped_before_the_program(traceback((package / "__init__.py", 20), error="ImportError: no numpy"))
