"""Every report in --format markdown is GitHub-flavoured Markdown with real tables.

The old Markdown broke its own tables with unescaped ``|`` in cells (the ``max |dC|`` rows) and
gave trajectory and assumption reports as a code block.  Parsed here with markdown-it-py (the
CommonMark parser with the GFM table rule): every table row has its header's number of cells.
"""
from __future__ import annotations

import pytest
from markdown_it import MarkdownIt

from compare.__main__ import main
from conftest import CASES
from test_report_width import _thinned, is_map

CASE_FILES = sorted(p.relative_to(CASES).as_posix() for p in CASES.rglob("*.yaml")
                    # the machines' maps print the same tables as 3rrr_workspace's (time: CI)
                    if p.name not in ("3rpr_workspace.yaml", "3prr_workspace.yaml")
                    and not p.name.startswith("design_"))  # a design study: tests/test_design_studies.py
MAP_CASES = [name for name in CASE_FILES if is_map(name)]


def tables(markdown: str) -> list[list[int]]:
    """Cells per row of every table of ``markdown`` (header row first)."""
    tokens = MarkdownIt("commonmark").enable("table").parse(markdown)
    assert not [t for t in tokens if t.type in ("fence", "code_block")], "a code block instead of tables"
    out, row, cells = [], None, 0
    for t in tokens:
        if t.type == "table_open":
            out.append([])
        elif t.type == "tr_open":
            cells = 0
        elif t.type in ("th_open", "td_open"):
            cells += 1
        elif t.type == "tr_close":
            out[-1].append(cells)
    del row
    return out


def check_tables(markdown: str) -> None:
    found = tables(markdown)
    assert found, "no table"
    for rows in found:
        assert len(set(rows)) == 1 and len(rows) >= 2, rows


@pytest.mark.parametrize("name", CASE_FILES)
def test_markdown_report_has_well_formed_tables(name, tmp_path, capsys):
    """A map on its grid thinned to at most 4 points an axis (tests/test_report_width.py): its
    tables have the same rows and columns whatever the grid's size; at the shipped size:
    test_markdown_report_of_a_full_map_has_well_formed_tables (slow)."""
    assert main([_thinned(name, tmp_path), "--format", "markdown", "--quiet"]) == 0
    check_tables(capsys.readouterr().out)


@pytest.mark.slow
@pytest.mark.parametrize("name", MAP_CASES)
def test_markdown_report_of_a_full_map_has_well_formed_tables(name, capsys):
    """test_markdown_report_has_well_formed_tables on the maps at their shipped size."""
    assert main([str(CASES / name), "--format", "markdown", "--quiet"]) == 0
    check_tables(capsys.readouterr().out)


def test_markdown_convergence_and_escaped_bars(capsys):
    assert main([str(CASES / "case1.yaml"), "--convergence", "--format", "markdown"]) == 0
    assert len(tables(capsys.readouterr().out)) == 2  # stepped and exact taper
    assert main([str(CASES / "case1.yaml"), "--format", "markdown"]) == 0
    out = capsys.readouterr().out
    assert "max \\|dC\\| / max \\|C\\|" in out
    assert all(len(set(rows)) == 1 for rows in tables(out))


@pytest.mark.slow
@pytest.mark.parametrize("name", MAP_CASES)
def test_text_report_fits_100_columns_and_answers_first(name, capsys):
    """The answer in the first lines, every line within 100 columns: the maps at their shipped
    size.  In the default run: tests/test_report_width.py::test_every_report_line_of_every_shipped_case_fits
    checks both on every case, the maps on a grid of at most 4 x 4 points (the other cases are
    the same runs there)."""
    assert main([str(CASES / name), "--quiet"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert max(len(line) for line in lines) <= 100, max(lines, key=len)
    if "assumptions" not in name:
        assert any(line.startswith(("FE = analytic to", "FE = analytic")) for line in lines[:4]), lines[:4]
