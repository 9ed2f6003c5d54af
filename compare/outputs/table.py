"""Plain-text and Markdown tables from rows of cells."""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

QUANTITIES = ("dy", "dz", "dphi")
"""The deflection of P: dy, dz in m and dphi in rad everywhere but on display (a spatial
machine's: dx, dy, dz in m, rx, ry, rz in rad, compare.casefiles.axes)."""
UNITS_SHOWN = {"dx": "m", "dy": "m", "dz": "m", "dphi": "deg", "rx": "deg", "ry": "deg", "rz": "deg"}
ANGLES = ("dphi", "rx", "ry", "rz")
"""Deflection components that are rotations: rad inside, deg on display."""


def shown(quantity: str, value: float) -> float:
    """A deflection as reports display it: rotations (dphi; rx, ry, rz) in degrees, translations in m."""
    return math.degrees(value) if quantity in ANGLES else value


def wrench_text(W) -> str:
    """A wrench as figures and titles show it: "(fy N, fz N, mx N m)", or "(fy N, fz N)" for a
    point platform's.

    >>> wrench_text([200.0, -300.0]), wrench_text([1.0, 2.0, 3.0])
    ('(200 N, -300 N)', '(1 N, 2 N, 3 N m)')
    """
    if len(W) == 6:
        return f"({W[0]:g} N, {W[1]:g} N, {W[2]:g} N; {W[3]:g} N m, {W[4]:g} N m, {W[5]:g} N m)"
    moment = f", {W[2]:g} N m" if len(W) > 2 else ""
    return f"({W[0]:g} N, {W[1]:g} N{moment})"


def num(value, spec: str, suffix: str = "") -> str:
    """``value`` formatted with ``spec`` (and ``suffix``); "-" where it is undefined (None, NaN, inf).

    >>> num(0.5, ".2f", " %"), num(float("nan"), ".2f"), num(None, "g")
    ('0.50 %', '-', '-')
    """
    if value is None:
        return "-"
    value = float(value) + 0.0  # -0.0 prints as 0.0
    text = format(value, spec)
    if text.lstrip("-").strip("0.e+ ") == "" and text.startswith("-"):
        text = text[1:]  # a negative number that rounds to zero: no "-0.000000"
    return text + suffix if math.isfinite(value) else "-"


def csv_number(value) -> str:
    """A CSV cell: the shortest exact repr of a float, empty where it is undefined (NaN, inf, None).

    >>> csv_number(0.1), csv_number(float("inf"))
    ('0.1', '')
    """
    if value is None:
        return ""
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        return str(int(value))
    value = float(value) + 0.0
    return repr(value) if math.isfinite(value) else ""


def text_table(header: Sequence[str], rows: Sequence[Sequence[str]], indent: str = "  ", width: int = 100) -> str:
    """Columns padded to their widest cell; the first column left-aligned, the rest right; two
    spaces between columns, one where two would pass ``width`` columns (a table of long cells,
    e.g. positions with signs on both sides)."""
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    gap = "  " if len(indent) + sum(widths) + 2 * (len(widths) - 1) <= width else " "

    def line(cells: Sequence[str]) -> str:
        parts = [str(c).ljust(w) if i == 0 else str(c).rjust(w) for i, (c, w) in enumerate(zip(cells, widths))]
        return (indent + gap.join(parts)).rstrip()

    rule = indent + gap.join("-" * w for w in widths)
    return "\n".join([line(header), rule, *(line(r) for r in rows)])


def md_escape(text: str) -> str:
    """Text safe inside a GFM table cell or paragraph: ``|`` escaped, no line breaks.

    >>> print(md_escape("max |dC| / max |C|"))
    max \\|dC\\| / max \\|C\\|
    """
    return str(text).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A GitHub-flavoured Markdown table (cells escaped; numbers right-aligned)."""
    align = ["---"] + ["---:"] * (len(header) - 1)
    out = ["| " + " | ".join(md_escape(h) for h in header) + " |", "|" + "|".join(align) + "|"]
    out += ["| " + " | ".join(md_escape(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def render_blocks_text(blocks, width: int = 100) -> str:
    """Text of a report made of blocks: ``("text", lines)`` or ``("table", title, header, rows)``
    (title "" for none); a blank line between blocks; text lines wrapped to ``width`` columns."""
    out = []
    for block in blocks:
        if out:
            out.append("")
        if block[0] == "text":
            for line in block[1]:
                out += wrap_line(line, width)
        else:
            _, title, header, rows = block
            out += [part for line in (title.split("\n") if title else []) for part in wrap_line(line, width)]
            out.append(text_table(header, rows, width=width))
    return "\n".join(out) + "\n"


def wrap_line(line: str, width: int) -> list[str]:
    """A line wrapped to ``width`` columns, continuation lines indented two more than its own; a
    word longer than a line (a long file path) is broken."""
    import textwrap

    if len(line) <= width:
        return [line]
    indent = line[:len(line) - len(line.lstrip())]
    return textwrap.wrap(line, width=width, initial_indent="", subsequent_indent=indent + "  ",
                         break_on_hyphens=False, break_long_words=True) or [line]


def render_blocks_markdown(blocks, heading: str) -> str:
    """The same blocks as GitHub-flavoured Markdown: a heading, paragraphs (indented lines become
    a list), and real tables with bold titles."""
    out = [f"## {md_escape(heading)}"]
    for block in blocks:
        out.append("")
        if block[0] == "text":
            for line in block[1]:
                out.append(f"- {md_escape(line.strip())}" if line.startswith("  ") else f"{md_escape(line)}  ")
        else:
            _, title, header, rows = block
            if title:
                out += [f"**{md_escape(title)}**", ""]
            out.append(markdown_table(header, rows))
    return "\n".join(out) + "\n"
