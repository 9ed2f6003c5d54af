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


def text_table(header: Sequence[str], rows: Sequence[Sequence[str]], indent: str = "  ") -> str:
    """Columns padded to their widest cell; the first column left-aligned, the rest right."""
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]

    def line(cells: Sequence[str]) -> str:
        parts = [str(c).ljust(w) if i == 0 else str(c).rjust(w) for i, (c, w) in enumerate(zip(cells, widths))]
        return (indent + "  ".join(parts)).rstrip()

    rule = indent + "  ".join("-" * w for w in widths)
    return "\n".join([line(header), rule, *(line(r) for r in rows)])


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A GitHub-flavoured Markdown table."""
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)
