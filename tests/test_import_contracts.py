"""The layout's import contracts (pyproject.toml ``[tool.importlinter]``): the command line ->
the studies -> the outputs -> the models -> the case files, one way; fem and analytic know
nothing of compare; no import circle between the modules of any package.  Checked with
import-linter (``lint-imports``), on the tree as it is and on copies of it with one import added
against each contract, so the contracts are shown to catch what they forbid."""
from __future__ import annotations

import shutil
import subprocess
import sys

import pytest

from conftest import ROOT

pytest.importorskip("importlinter")

PACKAGES = ("compare", "fem", "analytic", "benchmarks")


def lint(root) -> subprocess.CompletedProcess:
    """``lint-imports`` in ``root`` (its pyproject.toml), importing the packages found there."""
    code = "import sys; from importlinter.cli import lint_imports_command; sys.exit(lint_imports_command())"
    return subprocess.run([sys.executable, "-c", code, "--no-cache"], cwd=root, capture_output=True, text=True,
                          timeout=120, env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"})


def test_the_tree_keeps_every_contract():
    proc = lint(ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Contracts: 4 kept, 0 broken." in proc.stdout


def _copy(tmp_path):
    for name in PACKAGES:
        shutil.copytree(ROOT / name, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__", "bundled_cases"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    return tmp_path


@pytest.mark.parametrize("module, line, broken", [
    ("compare/casefiles/limits.py", "from compare.studies import sweep", "layers"),
    ("compare/outputs/table.py", "from compare.cli import main", "layers"),
    ("fem/solve.py", "import compare.casefiles.errors", "fem and analytic know nothing of compare"),
    ("analytic/statics.py", "from compare.models import machine", "fem and analytic know nothing of compare"),
    ("fem/dofs.py", "from . import model", "no import circle"),
    ("compare/studies/difference.py", "from compare.studies import report", "no import circle"),
])
def test_an_import_against_a_contract_breaks_the_build(tmp_path, module, line, broken):
    """One import added to a copy of the tree, inside a function as the lazy imports are: the
    contract it goes against is reported broken and lint-imports exits non-zero."""
    root = _copy(tmp_path)
    path = root / module
    path.write_text(path.read_text() + f"\n\ndef _added():\n    {line}\n")
    proc = lint(root)
    assert proc.returncode != 0
    names = {"layers": "compare: cli -> studies -> outputs -> models -> casefiles, one way BROKEN",
             "fem and analytic know nothing of compare": "fem and analytic know nothing of compare (or of the benchmarks) BROKEN",
             "no import circle": "no import circle between the modules of any package BROKEN"}
    assert names[broken] in proc.stdout, proc.stdout
