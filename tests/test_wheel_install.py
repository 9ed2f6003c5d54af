"""A plain ``pip install .`` (a wheel, not the editable install the tests run from) is a working tool.

The wheel is built by the project's own build backend (setuptools.build_meta, the hook pip calls)
from a copy of the source tree, so nothing the checkout happens to hold (a ``build/`` folder, the
editable install) can stand in for a file the wheel lacks.  What it must hold is found in the tree,
not in the build configuration: every ``.py`` file of every top-level folder with an
``__init__.py`` (so a new subpackage cannot be forgotten again), every file under ``cases/``
(the bundled cases, inside the package), and the LICENSE.  .ci/run also installs the wheel into a
fresh virtual environment and runs cases by name from outside the checkout.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from conftest import ROOT

CASES_IN_WHEEL = "compare/bundled_cases"
"""Where the wheel carries the checkout's cases/ folder (setup.py)."""


def _not_source(folder: str, names: list[str]) -> list[str]:
    """What the build copy leaves out: hidden entries, build outputs, caches, virtual environments."""
    if (Path(folder) / "pyvenv.cfg").exists():
        return names
    return [n for n in names if n.startswith(".") or n in ("build", "dist", "out", "__pycache__")
            or n.endswith(".egg-info") or (Path(folder) / n / "pyvenv.cfg").exists()]


def _build(hook: str, base: Path) -> Path:
    """``hook`` (build_wheel or build_sdist) of the build backend, on a copy of the source tree."""
    import setuptools

    assert int(setuptools.__version__.split(".")[0]) >= 77, (
        f"setuptools {setuptools.__version__} cannot build this project (PEP 639 license fields): "
        "pip install -e '.[test]' installs setuptools>=77")
    source, dist = base / "source", base / "dist"
    shutil.copytree(ROOT, source, ignore=_not_source)
    code = f"import setuptools.build_meta as backend; print(backend.{hook}({str(dist)!r}))"
    proc = subprocess.run([sys.executable, "-c", code], cwd=source, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return dist / proc.stdout.strip().splitlines()[-1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel of a copy of the source tree, built by the build backend pyproject.toml names."""
    return _build("build_wheel", tmp_path_factory.mktemp("wheel"))


def _code_packages() -> list[str]:
    """The project's top-level packages as the tree has them: folders with an __init__.py."""
    return sorted(p.parent.name for p in ROOT.glob("*/__init__.py"))


def _files(folder: Path, pattern: str = "*") -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob(pattern)
            if p.is_file() and "__pycache__" not in p.parts and not p.name.startswith(".")}


def test_the_wheel_holds_every_module_of_every_package_in_the_tree(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"{top}/{rel}" for top in _code_packages() for rel in _files(ROOT / top, "*.py")}
    assert {"fem", "analytic", "compare", "benchmarks"} <= set(_code_packages())
    assert "compare/studies/design/__init__.py" in expected and "analytic/planar/__init__.py" in expected
    assert sorted(expected - names) == []


def test_the_wheel_holds_every_bundled_case_inside_the_package(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"{CASES_IN_WHEEL}/{rel}" for rel in _files(ROOT / "cases")}
    assert f"{CASES_IN_WHEEL}/case1.yaml" in expected and f"{CASES_IN_WHEEL}/machines/3rpr.yaml" in expected
    assert sorted(expected - names) == []


def test_the_wheel_installs_nothing_but_the_packages_and_carries_the_license(wheel):
    """No stray top-level ``cases``/``tests`` package in site-packages; LICENSE as the metadata's
    license file (PEP 639: License-Expression, License-File)."""
    archive = zipfile.ZipFile(wheel)
    tops = {name.split("/")[0] for name in archive.namelist()}
    info = next(t for t in tops if t.endswith(".dist-info"))
    assert tops - {info} == set(_code_packages())
    assert archive.read(f"{info}/licenses/LICENSE") == (ROOT / "LICENSE").read_bytes()
    metadata = archive.read(f"{info}/METADATA").decode()
    assert "License-Expression: MIT" in metadata and "License-File: LICENSE" in metadata


def test_the_sdist_carries_the_license_and_every_bundled_case(tmp_path):
    """The wheel pip builds from the sdist (``pip install pkm-stiffness-0.1.0.tar.gz``) can only
    hold what the sdist holds."""
    sdist = _build("build_sdist", tmp_path)
    with tarfile.open(sdist) as archive:
        names = {name.split("/", 1)[1] for name in archive.getnames() if "/" in name}
        metadata = archive.extractfile(f"{sdist.name.removesuffix('.tar.gz')}/PKG-INFO").read().decode()
    assert {"LICENSE", "setup.py", "pyproject.toml"} <= names
    assert sorted({f"cases/{rel}" for rel in _files(ROOT / "cases")} - names) == []
    assert "License-Expression: MIT" in metadata and "License-File: LICENSE" in metadata


def test_the_installed_wheel_finds_its_bundled_cases_by_name_from_any_folder(wheel, tmp_path):
    """The wheel unpacked (a pure-Python wheel installs by unpacking) and put first on the path,
    in a folder outside the checkout: --list lists the cases from inside the package and a
    machine case resolves by name to its file there (.ci/run runs cases from an installed wheel)."""
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    work = tmp_path / "elsewhere"
    work.mkdir()
    script = ("import compare; from compare.casefiles.bundled import listing, resolve; print(compare.__file__); "
              "print(resolve('machines/3rpr')); print(listing(), end='')")
    proc = subprocess.run([sys.executable, "-c", script], cwd=work, env=dict(os.environ, PYTHONPATH=str(site)),
                          capture_output=True, text=True, timeout=120)
    assert (proc.returncode, proc.stderr) == (0, "")
    where, case, header, *listing = proc.stdout.splitlines()
    assert Path(where) == site / "compare" / "__init__.py"
    assert Path(case) == site / CASES_IN_WHEEL / "machines" / "3rpr.yaml"
    assert header.startswith(f"bundled cases ({site / CASES_IN_WHEEL})")
    assert {"case1.yaml", "machines/3rpr.yaml"} <= {line.split()[0] for line in listing}
    assert sorted(p.name for p in work.iterdir()) == []
