"""The excerpt of case1's report in docs/getting-started.md ("A first run") is what the tool prints.

The excerpt is compared line by line with the head of the real report, every number at the
level of rounding (an absolute value below 1e-12, zero included: the FE - analytic differences,
which move with the BLAS and the machine) replaced by a placeholder; every other number -- the
stiffness ratio, cond(A), deflections, paper columns -- must match as printed.
"""
from __future__ import annotations

import re

from compare.__main__ import main
from conftest import ROOT

NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def _masked(line: str) -> str:
    def mask(match: re.Match) -> str:
        return "<rounding>" if abs(float(match.group())) < 1e-12 else match.group()
    return NUMBER.sub(mask, line)


def _docs_excerpt() -> list[str]:
    text = (ROOT / "docs" / "getting-started.md").read_text(encoding="utf-8")
    start = text.index("```text\nExample 1 with the bars as printed") + len("```text\n")
    return text[start:text.index("  ...\n```", start)].splitlines()


def test_the_docs_excerpt_of_case1_is_what_the_tool_prints(monkeypatch, capfd):
    monkeypatch.chdir(ROOT)
    assert main(["cases/case1.yaml"]) == 0
    printed = capfd.readouterr().out.splitlines()
    excerpt = _docs_excerpt()
    assert len(excerpt) > 20
    assert [_masked(line) for line in excerpt] == [_masked(line) for line in printed[:len(excerpt)]]


def test_rounding_is_masked_and_a_real_number_is_not():
    assert _masked("FE = analytic to 7.4e-16 (largest") == _masked("FE = analytic to 2.5e-16 (largest")
    assert _masked("stiffness ratio 2; cond(A) = 7.28") != _masked("stiffness ratio 2.7; cond(A) = 7.28")
    assert _masked("  dphi (deg)  1.243609e-04  0.00e+00") == "  dphi (deg)  1.243609e-04  <rounding>"
