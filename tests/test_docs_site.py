"""The documentation site builds: ``mkdocs build --strict`` (mkdocs.yml at the repository root) into
a scratch folder, with no warning -- so every page is in the nav, no link between pages or to a
heading is broken, every figure exists and every mkdocstrings ``:::`` reference resolves.
Skipped where the docs extra (``pip install -e ".[docs]"``) is not installed."""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from conftest import ROOT


API_NAMES = ["compare.casefiles.case.FemOptions", "compare.casefiles.case.load_case", "compare.models.machine.machine_of",
             "compare.models.paper_fem.FemBatchTemplate", "compare.models.paper_fem.analyze_fem_batch",
             "compare.models.paper_fem.compliance_fem_batch", "compare.models.described_fem.analyze_machine_fem_batch",
             "analytic.analyze", "analytic.planar.PlanarMachine", "fem.FrameModel"]


@pytest.mark.slow  # 4-5 s on a 2-core VM; CI builds the site itself after the slow tests (.ci/run)
def test_mkdocs_build_strict_passes(tmp_path):
    for module in ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python", "pymdownx"):
        pytest.importorskip(module)
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
                          cwd=ROOT, capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL,
                          env=dict(os.environ, NO_MKDOCS_2_WARNING="1"))
    assert done.returncode == 0, done.stderr[-5000:]
    assert (tmp_path / "site" / "index.html").is_file()
    api = (tmp_path / "site" / "api" / "index.html").read_text(encoding="utf-8")
    # mkdocstrings leaves out a member it cannot find without a warning: each must have its entry
    assert [name for name in API_NAMES if f'id="{name}"' not in api] == []


def test_every_page_of_docs_is_in_the_nav():
    """mkdocs only warns (and --strict fails) for a page left out of the nav; this says which,
    where mkdocs is not installed too."""
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    pages = {p.relative_to(ROOT / "docs").as_posix() for p in (ROOT / "docs").rglob("*.md")}
    assert pages and all(f": {page}\n" in nav for page in pages), sorted(p for p in pages if f": {p}\n" not in nav)


def _hooks():
    import importlib.util

    spec = importlib.util.spec_from_file_location("mkdocs_hooks", ROOT / "docs" / "mkdocs_hooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_links_to_repository_files_become_paths_on_the_site():
    """A page's link to a case file works on the forge; on the site (which holds no cases/) it is
    the path as code.  Pages, figures, addresses, missing files and code blocks are left alone,
    so --strict still reports a broken link."""
    hooks, docs = _hooks(), ROOT / "docs"
    text = ("See [`cases/case1.yaml`](../cases/case1.yaml), [Example 1](../cases/case1.yaml#L3),\n"
            "[the CLI](cli.md), ![a figure](case1.png), [gone](../cases/nope.yaml), [web](https://example.org/x).\n"
            "```text\n[`cases/case1.yaml`](../cases/case1.yaml)\n```\n")
    assert hooks.rewrite(text, docs, docs, ROOT) == (
        "See `cases/case1.yaml`, Example 1 (`cases/case1.yaml`),\n"
        "[the CLI](cli.md), ![a figure](case1.png), [gone](../cases/nope.yaml), [web](https://example.org/x).\n"
        "```text\n[`cases/case1.yaml`](../cases/case1.yaml)\n```\n")
