"""Plain-text and Markdown tables from rows of cells."""
from __future__ import annotations

import math
from typing import Sequence

QUANTITIES = ("dy", "dz", "dphi")
"""The deflection of P: dy, dz in m and dphi in rad everywhere but on display."""
UNITS_SHOWN = {"dy": "m", "dz": "m", "dphi": "deg"}


def shown(quantity: str, value: float) -> float:
    """A deflection as reports display it: dphi in degrees, dy and dz in m."""
    return math.degrees(value) if quantity == "dphi" else value


def num(value, spec: str, suffix: str = "") -> str:
    """``value`` formatted with ``spec`` (and ``suffix``); "-" where it is undefined (None, NaN, inf).

    >>> num(0.5, ".2f", " %"), num(float("nan"), ".2f"), num(None, "g")
    ('0.50 %', '-', '-')
    """
    if value is None:
        return "-"
    value = float(value)
    return format(value, spec) + suffix if math.isfinite(value) else "-"


def csv_number(value) -> str:
    """A CSV cell: the shortest exact repr of a float, empty where it is undefined (NaN, inf, None).

    >>> csv_number(0.1), csv_number(float("inf"))
    ('0.1', '')
    """
    if value is None:
        return ""
    value = float(value)
    return repr(value) if math.isfinite(value) else ""


def text_table(header: Sequence[str], rows: Sequence[Sequence[str]], indent: str = "  ") -> str:
    """Columns padded to their widest cell; the first column left-aligned, the rest right."""
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]

    def line(cells: Sequence[str]) -> str:
        parts = [str(c).ljust(w) if i == 0 else str(c).rjust(w) for i, (c, w) in enumerate(zip(cells, widths))]
        return (indent + "  ".join(parts)).rstrip()

    rule = indent + "  ".join("-" * w for w in widths)
    return "\n".join([line(header), rule, *(line(r) for r in rows)])


def md_escape(text: str) -> str:
    """Text safe inside a GFM table cell or paragraph: ``|`` escaped, no line breaks.

    >>> md_escape("max |dC| / max |C|")
    'max \\|dC\\| / max \\|C\\|'
    """
    return str(text).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A GitHub-flavoured Markdown table (cells escaped; numbers right-aligned)."""
    align = ["---"] + ["---:"] * (len(header) - 1)
    out = ["| " + " | ".join(md_escape(h) for h in header) + " |", "|" + "|".join(align) + "|"]
    out += ["| " + " | ".join(md_escape(c) for c in r) + " |" for r in rows]
    return "\n".join(out)
