"""OpenSeesPy's "Process 0 Terminating" stays out of the benchmark's and the tests' output.

The line comes from the OpenSees library when the process ends, after the interpreter has run
its last line (observed with openseespy 3.8: written to standard error after every atexit
handler, absent after os._exit).  benchmarks.opensees_model.quiet_exit points standard error at
the null device at that moment.  The first test stands for the library by an exit handler that
runs after quiet_exit's (registered before it: atexit runs the last registered first), so it
runs without OpenSees; the second loads OpenSees itself where it is installed.
"""
from __future__ import annotations

import importlib.util
import os
import subprocess
import sys

import pytest

from conftest import ROOT

LATE_WRITER = ("import atexit, os\n"
               "atexit.register(lambda: os.write(2, b'Process 0 Terminating\\n'))  # the library's teardown\n")


def _python(code: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60,
                          env={**os.environ, **env})


def test_what_is_written_after_the_interpreter_is_done_is_dropped_and_nothing_before():
    code = (LATE_WRITER + "import sys\nfrom benchmarks.opensees_model import quiet_exit\nquiet_exit()\nquiet_exit()\n"
            "print('the report', flush=True)\nprint('a warning', file=sys.stderr)\n")
    proc = _python(code)
    assert (proc.returncode, proc.stdout, proc.stderr) == (0, "the report\n", "a warning\n")
    without = _python(LATE_WRITER)
    assert without.stderr == "Process 0 Terminating\n"  # the stand-in does write when not silenced


def test_an_uncaught_exception_still_prints_its_traceback():
    proc = _python(LATE_WRITER + "from benchmarks.opensees_model import quiet_exit\nquiet_exit()\n"
                   "raise ValueError('seen')\n")
    assert proc.returncode == 1
    assert "Traceback" in proc.stderr and proc.stderr.rstrip().endswith("ValueError: seen")
    assert "Terminating" not in proc.stderr


def test_opensees_loaded_by_the_benchmark_leaves_no_exit_line():
    """In a process of its own (loading OpenSees here would make this test process print it)."""
    if importlib.util.find_spec("openseespy") is None:
        pytest.skip("openseespy is not installed (the benchmark extra)")
    proc = _python("from benchmarks.opensees_model import import_opensees\nops = import_opensees()\nops.wipe()\n"
                   "ops.model('basic', '-ndm', 2, '-ndf', 3)\nops.node(1, 0.0, 0.0)\n",
                   _PKM_OPENSEES_RETRY="1")  # a wheel that fails to load: raise, do not re-run as the benchmark
    if "OpenSeesUnavailable" in proc.stderr:
        pytest.skip(proc.stderr.strip().splitlines()[-1][:120])
    assert (proc.returncode, proc.stderr) == (0, "")
