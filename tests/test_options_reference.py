"""The options table of docs/cli.md ("Command line and outputs") is the parser's own rendering
(options_doc), so a flag added to the parser without regenerating the page fails here; ``--help`` describes the tool
as it is (any planar machine, the paper's 2PRR-PPR, design studies), not "a 2PRR-PPR case"."""
from __future__ import annotations

import argparse

import pytest

from compare.cli import options_doc
from compare.cli.main import build_parser
from conftest import ROOT

CLI_PAGE = ROOT / "docs" / "cli.md"  # the page the options table lives on (it left README.md in issue 21)


def test_docs_options_table_is_the_parsers_rendering():
    page = CLI_PAGE.read_text(encoding="utf-8")
    assert options_doc.section(page) == options_doc.options_table(build_parser()), \
        f"the options table of docs/cli.md is stale: run python -m {options_doc.__name__} docs/cli.md"


def test_every_flag_of_the_parser_has_a_row():
    """The flags the old hand-written table lacked are there, and so is every other one."""
    table = options_doc.options_table(build_parser())
    for action in build_parser()._actions:
        if isinstance(action, argparse._HelpAction):
            assert "--help" not in table
            continue
        assert f"| `{action.option_strings[-1] if action.option_strings else action.dest}" in table
    for flag in ("--modes N", "--scheduler ADDRESS", "--workers N", "--format text\\|json\\|csv\\|markdown"):
        assert f"| `{flag}` |" in table


def test_a_new_flag_makes_the_docs_table_stale(tmp_path):
    """The check can fail: a parser with one more flag no longer matches docs/cli.md."""
    parser = build_parser()
    parser.add_argument("--frobnicate", metavar="X", help="a flag nobody documented (default: %(default)s)",
                        default=3)
    table = options_doc.options_table(parser)
    assert "| `--frobnicate X` | a flag nobody documented (default: 3) |" in table
    page = CLI_PAGE.read_text(encoding="utf-8")
    assert options_doc.section(page) != table
    copy = tmp_path / "cli.md"
    copy.write_text(page, encoding="utf-8")
    assert options_doc.main([str(copy), "--check"]) == 0
    copy.write_text(options_doc.replace_section(page, table), encoding="utf-8")
    assert options_doc.main([str(copy), "--check"]) == 1  # the real parser lacks --frobnicate
    assert options_doc.main([str(copy)]) == 0 and copy.read_text(encoding="utf-8") == page


def test_cells_escape_pipes_and_angle_brackets():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", metavar="DIR", help="writes <case>.png | <case>.vtu")
    assert "| `--out DIR` | writes &lt;case&gt;.png \\| &lt;case&gt;.vtu |" in options_doc.options_table(parser)


def test_missing_markers_is_a_one_line_error(tmp_path, capsys):
    bad = tmp_path / "README.md"
    bad.write_text("# no markers\n", encoding="utf-8")
    assert options_doc.main([str(bad)]) == 2
    assert "needs exactly one" in capsys.readouterr().err


def test_help_describes_the_tool_generically(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "a 2PRR-PPR case" not in text
    for words in ("planar parallel machine", "the paper's 2PRR-PPR (robot:)", "described leg by leg (machine:)",
                  "design study (study: design)"):
        assert words in text
