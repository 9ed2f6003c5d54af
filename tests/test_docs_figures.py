"""docs/make_figures.py makes every PNG under docs/ again from the current code: each PNG there
is one of its figures (or a ParaView screenshot it makes with --paraview), each figure's case
exists, and the script runs -- in its quick mode (one single-pose machine figure) into a temporary folder."""
from __future__ import annotations

import importlib.util
import sys

import pytest

from conftest import ROOT

DOCS = ROOT / "docs"


@pytest.fixture(scope="module")
def script():
    spec = importlib.util.spec_from_file_location("make_figures", DOCS / "make_figures.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # a dataclass looks its module up there
    spec.loader.exec_module(module)
    return module


def test_every_png_under_docs_has_a_maker(script):
    pngs = {p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.png")}
    made = {f.target for f in script.FIGURES}
    assert pngs == made | set(script.PARAVIEW)
    assert not made & set(script.PARAVIEW) and len(made) == len(script.FIGURES)
    assert set(script.QUICK) <= made


def test_every_figure_comes_from_a_shipped_case(script):
    for figure in script.FIGURES:
        assert (ROOT / figure.case).is_file(), figure


def test_quick_mode_writes_its_figures(script, tmp_path):
    assert script.main(["--quick", str(tmp_path / "figs")]) == 0
    for name in script.QUICK:
        data = (tmp_path / "figs" / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_unknown_figure_is_refused(script, tmp_path):
    with pytest.raises(ValueError, match="not a figure of docs/make_figures.py: nope.png"):
        script.make(tmp_path, ["nope.png"])
