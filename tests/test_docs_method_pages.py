"""The method pages of docs/ (verification, assumptions, speed, frame solver, design studies) name
only what exists: every row of the verification table names test files that are in tests/, its
rows are numbered 1..n as the page's count says, and every project path a page names in
backticks (a module, a folder, a case file, a test) is a file or folder of the checkout -- so a
moved module or a renamed test cannot leave a page pointing at nothing."""
from __future__ import annotations

import re

import pytest

from conftest import ROOT

DOCS = ROOT / "docs"
PAGES = ["verification.md", "assumptions.md", "speed.md", "frame-solver.md", "design-studies.md"]
PATH = re.compile(r"`((?:compare|fem|analytic|benchmarks|tests|cases|docs)/[A-Za-z0-9_./-]*)`")
ROW = re.compile(r"^\| (\d+) \|(.*)\|\s*$", flags=re.M)


def table_rows() -> list[tuple[int, str]]:
    return [(int(n), rest) for n, rest in ROW.findall((DOCS / "verification.md").read_text())]


def test_the_verification_table_is_numbered_as_its_count_says():
    rows = table_rows()
    assert [n for n, _ in rows] == list(range(1, len(rows) + 1))
    assert f"{len(rows)} rows." in (DOCS / "verification.md").read_text()


def test_every_row_of_the_verification_table_names_existing_test_files():
    for n, row in table_rows():
        last = row.rsplit("|", 1)[-1]
        files = re.findall(r"`(tests/test_[a-z0-9_]+\.py)`", last)
        assert files, f"row {n} names no test file in its last column"
        for name in files:
            assert (ROOT / name).is_file(), f"row {n}: {name} does not exist"


@pytest.mark.parametrize("page", PAGES)
def test_every_project_path_a_page_names_exists(page):
    text = (DOCS / page).read_text()
    for path in PATH.findall(text):
        assert (ROOT / path).exists(), f"docs/{page} names {path}, which is not in the checkout"
