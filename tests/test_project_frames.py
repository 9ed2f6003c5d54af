"""tests/tracebacks.project_frames: a frame is the project's by its package, not by the checkout's path.

The tracebacks below are written by hand in the form CPython prints (``File "...", line N, in f``),
with the paths a virtual environment inside the checkout gives (the README's Quick start); the
first is the one test_ctrl_c_at_any_moment_of_a_run met: SIGINT while ``site`` ran the editable
install's ``.pth`` hook, before a line of the project ran.
"""
from __future__ import annotations

from pathlib import Path

import compare.cli.main
from conftest import ROOT
from tracebacks import project_frames

VENV_SITE = ROOT / ".venv" / "lib" / "python3.11" / "site-packages"


def _traceback(*files: str) -> str:
    frames = "".join(f'  File "{name}", line {k + 1}, in f\n    x = 1\n' for k, name in enumerate(files))
    return f"Traceback (most recent call last):\n{frames}KeyboardInterrupt\n"


def test_the_editable_finder_in_a_venv_inside_the_checkout_is_not_the_projects():
    err = _traceback("<frozen site>", "<frozen site>", str(VENV_SITE / "__editable___pkm_stiffness_0_1_0_finder.py"))
    assert str(ROOT) in err  # what the old test went by
    assert project_frames(err, ROOT) == []


def test_dependencies_and_the_interpreter_are_not_the_projects():
    err = _traceback("<frozen runpy>", str(VENV_SITE / "numpy" / "__init__.py"), str(ROOT / "tests" / "conftest.py"),
                     str(ROOT / "compare_old" / "cli.py"), str(ROOT / "docs" / "paraview" / "screenshots.py"))
    assert project_frames(err, ROOT) == []


def test_a_frame_in_a_package_of_the_project_is_its_own():
    ours = str(Path(compare.cli.main.__file__))
    err = _traceback("<frozen runpy>", str(VENV_SITE / "__editable___pkm_stiffness_0_1_0_finder.py"), ours)
    assert project_frames(err, ROOT) == [ours]


def test_a_relative_frame_path_is_read_from_the_working_folder():
    relative = Path(compare.cli.main.__file__).resolve().relative_to(ROOT).as_posix()
    assert project_frames(_traceback(relative), ROOT) == [relative]
    assert project_frames(_traceback(relative), ROOT / "tests") == []

