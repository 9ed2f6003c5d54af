"""A trajectory CSV (case key ``trajectory.csv``) -> poses, in linear time.

The cells are split and converted in bulk (one ``str.split``, one float conversion of the
three used columns); the row and column of a bad cell are located only when the bulk
conversion fails.  1.5 million rows (19 MB) take 2.8 s of CPU where the former cell-by-cell
reader took 30 s; the ``points`` cap is checked from the count of rows, before any cell is
converted (0.8 s, against 15 s).
"""
from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.errors import CaseError
from compare.casefiles.inputs import read_text
from compare.casefiles.limits import Limits

CSV_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|[-+]?(inf|infinity|nan)", re.I | re.A)
"""A number as a CSV cell may hold it: ASCII digits only (float() would take fullwidth or Arabic ones)."""


def read_pose_csv(file: Path, key: str, limits: Limits | None = None, n_dof: int = 3) -> NDArray[np.float64]:
    """A CSV with a header naming y, z and phi_deg (or phi), one pose per row: (n, 3) poses
    (y, z, phi), m, m, rad.  A point platform (``n_dof`` 2) has the columns y and z only (a
    phi column is refused); its poses carry phi = 0.  A spatial machine's (``n_dof`` 6): the
    columns x, y, z and any of rx_deg, ry_deg, rz_deg (or rx, ry, rz in rad; each 0 where its
    column is absent, as in a pose's keys): (n, 6) poses (x, y, z, rx, ry, rz), m and rad.

    A relative path is resolved by the caller against the case file's folder.  Only a regular
    file of at most ``limits.csv_bytes`` is read; a UTF-8 BOM (Excel writes one) is dropped.
    Lines whose cells are all blank are skipped; rows are numbered by file line.  Errors name
    the file, row and column -- never the file's content.
    """
    limits = limits or Limits()
    try:
        text = read_text(file, limits.csv_bytes, "trajectory CSV file", "csv_bytes")
    except CaseError as exc:
        raise CaseError(f"{key}: {exc}", key) from None
    where = f"{key}: {file}"
    numbers, header, counts, rows = _csv_rows(text, where, key) if _ODD.search(text) else _bulk_rows(text)
    header = [cell.strip() for cell in header]
    if not numbers.size:
        needs = "x, y, z and rx_deg, ry_deg, rz_deg (or rx, ry, rz)" if n_dof == 6 else "y, z and phi_deg (or phi)"
        raise CaseError(f"{where} is empty: it needs a header row with {needs}", key)
    columns = _spatial_columns if n_dof == 6 else _columns
    index, names = columns(header, int(numbers[0]), where, key, n_dof)
    data = numbers[1:]
    if not data.size:
        raise CaseError(f"{where} holds a header but no poses", key)
    limits.refuse("points", len(data), "the number of CSV rows", key)
    width = len(header)
    wide = np.flatnonzero(counts > width)
    if wide.size:
        k = int(wide[0])
        raise CaseError(f"{where} row {data[k]}: {counts[k]} cells, but the header names {width} columns", key)
    cells = _flat_cells(rows, counts, width)
    used = [cells[c::width] for c in index]
    poses = np.zeros((len(data), 6 if n_dof == 6 else 3))
    plain = text.isascii() and "_" not in text
    at = [_SPATIAL_AT[name.removesuffix("_deg")] for name in names] if n_dof == 6 else range(len(names))
    for k, column, name, values in zip(at, index, names, used):
        poses[:, k] = _to_float(values, lambda i: f"{where} row {data[i]}, column {column + 1} ({name})", key, plain)
        if name.endswith("_deg"):
            poses[:, k] = np.radians(poses[:, k])
    return poses


def _named_columns(header: list[str], line: int, where: str, key: str) -> dict[str, int]:
    """The 1-based column of each name in the header row; a repeated name refused."""
    seen: dict[str, int] = {}
    for column, name in enumerate(header, start=1):
        if name in seen:
            raise CaseError(f"{where} row {line}: column {column} repeats the column name of column {seen[name]}", key)
        seen[name] = column
    return seen


def _columns(header: list[str], line: int, where: str, key: str, n_dof: int = 3) -> tuple[list[int], tuple[str, ...]]:
    """The 0-based columns of y, z and the angle (none for a point platform, ``n_dof`` 2), and
    their names, from the header row."""
    seen = _named_columns(header, line, where, key)
    if "phi" in seen and "phi_deg" in seen:
        raise CaseError(f"{where} row {line}: give phi (rad) or phi_deg, not both (columns {seen['phi']} and "
                        f"{seen['phi_deg']})", key)
    angle = "phi_deg" if "phi_deg" in seen else "phi"
    if n_dof == 2 and angle in seen:
        raise CaseError(f"{where} row {line}: column {seen[angle]} ({angle}): a machine of two legs has a point "
                        "platform (y, z) with no orientation: leave the column out", key)
    names = ("y", "z", angle)[:n_dof]
    missing = [c if c != "phi" else "phi_deg (or phi)" for c in names if c not in seen]
    if missing:
        needs = "y, z and phi_deg or phi" if n_dof == 3 else "y and z"
        raise CaseError(f"{where} row {line}: the header has no column {', '.join(missing)} (it needs {needs}, in any "
                        f"order; {len(header)} columns found)", key)
    return [seen[name] - 1 for name in names], names


_SPATIAL_AT = {"x": 0, "y": 1, "z": 2, "rx": 3, "ry": 4, "rz": 5}
"""The pose coordinate a spatial CSV column fills (an angle in rad or ``_deg``)."""


def _spatial_columns(header: list[str], line: int, where: str, key: str,
                     n_dof: int = 6) -> tuple[list[int], tuple[str, ...]]:
    """The 0-based columns of x, y, z and of the angles the header gives (rx or rx_deg, ...),
    and their names; phi refused (a planar machine's angle)."""
    seen = _named_columns(header, line, where, key)
    for planar in ("phi", "phi_deg"):
        if planar in seen:
            raise CaseError(f"{where} row {line}: column {seen[planar]} ({planar}): a spatial machine's orientation is "
                            "rx, ry, rz (fixed-axis X-Y-Z angles, R = Rz Ry Rx): name the columns rx_deg, ry_deg, "
                            "rz_deg (or rx, ry, rz in rad)", key)
    missing = [c for c in ("x", "y", "z") if c not in seen]
    if missing:
        raise CaseError(f"{where} row {line}: the header has no column {', '.join(missing)} (it needs x, y, z and "
                        f"any of rx_deg, ry_deg, rz_deg or rx, ry, rz, in any order; {len(header)} columns found)", key)
    names = ["x", "y", "z"]
    for angle in ("rx", "ry", "rz"):
        if angle in seen and f"{angle}_deg" in seen:
            raise CaseError(f"{where} row {line}: give {angle} (rad) or {angle}_deg, not both (columns {seen[angle]} "
                            f"and {seen[angle + '_deg']})", key)
        names += [name for name in (angle, f"{angle}_deg") if name in seen]
    return [seen[name] - 1 for name in names], tuple(names)


_FILLED = np.ones(256, dtype=bool)
_FILLED[[9, 10, 32, 44]] = False
"""Bytes that make a line not blank (all but tab, newline, space and comma)."""
_ODD = re.compile('["\r\x0b\x0c\x1c-\x1e\x85\u2028\u2029]')
"""What only the csv module reads as the old reader did: quotes, and the line breaks other
than \\n that ``str.splitlines`` (which numbers the rows) also breaks at."""


def _bulk_rows(text: str):
    """Lines of a quote-free CSV broken at \\n only, in bulk (numpy over the UTF-8 bytes).

    Returns the 1-based numbers of the non-blank lines (header first), the header's cells, the
    number of cells of each data row, and the data rows as one text (\\n between rows).  A line
    of spaces, tabs and commas only is blank.
    """
    codes = np.frombuffer(text.encode("utf-8"), dtype=np.uint8)
    if not codes.size:
        return np.array([], dtype=np.int64), [], np.array([], dtype=np.int64), ""
    starts = np.concatenate([[0], np.flatnonzero(codes == 10) + 1])
    starts = starts[starts < codes.size]  # a final \\n ends the last line
    filled = np.logical_or.reduceat(_FILLED[codes], starts)
    commas = np.add.reduceat((codes == 44).view(np.uint8), starts, dtype=np.int64)
    numbers = np.flatnonzero(filled) + 1
    if not numbers.size:
        return numbers, [], commas[:0], ""
    bounds = np.append(starts, codes.size)
    head = numbers[0] - 1
    header = next(csv.reader([codes[bounds[head]:bounds[head + 1]].tobytes().decode("utf-8").rstrip("\n")]))
    after = slice(head + 1, None)
    if filled[after].all():  # no blank line among the rows: the text after the header
        body = codes[bounds[head + 1]:]
    else:
        body = codes[bounds[head + 1]:][np.repeat(filled[after], np.diff(bounds[head + 1:]))]
    return numbers, header, commas[filled][1:] + 1, body.tobytes().decode("utf-8").rstrip("\n")


def _csv_rows(text: str, where: str, key: str):
    """The same as :func:`_bulk_rows` by the csv module's rules (a quoted cell may hold commas),
    lines broken as ``str.splitlines`` does; the data rows as lists of cells."""
    try:
        parsed = [(n, r) for n, r in enumerate(csv.reader(text.splitlines()), start=1) if any(c.strip() for c in r)]
    except csv.Error as exc:
        raise CaseError(f"{where}: not a CSV file ({exc})", key) from None
    numbers = np.array([n for n, _ in parsed], dtype=np.int64)
    rows = [r for _, r in parsed[1:]]
    return numbers, parsed[0][1] if parsed else [], np.array([len(r) for r in rows], dtype=np.int64), rows


def _flat_cells(rows, counts: NDArray[np.int64], width: int) -> list[str]:
    """The cells of the data ``rows`` (one text of quote-free lines, or lists of cells) as one
    flat list, row after row, each row padded with empty cells to ``width`` (none is wider)."""
    short = np.flatnonzero(counts < width)
    if isinstance(rows, str):
        if short.size:
            lines = rows.split("\n")
            for k in short:
                lines[k] += "," * int(width - counts[k])
            rows = "\n".join(lines)
        return rows.replace("\n", ",").split(",")
    for k in short:
        rows[k] = rows[k] + [""] * int(width - counts[k])
    return [cell for row in rows for cell in row]


def _to_float(values: list[str], where, key: str, plain: bool = False) -> NDArray[np.float64]:
    """The cells ``values`` as finite floats; a bad cell raises :class:`CaseError` naming
    ``where(i)`` (its row and column).  Bulk conversion first; ``float()`` would accept
    underscores and non-ASCII digits, so a column holding either is checked cell by cell
    (``plain``: the whole file is ASCII without underscores)."""
    try:
        if not plain:
            joined = "".join(values)
            if not joined.isascii() or "_" in joined:
                raise ValueError
        out = np.array(values, dtype=float)
    except ValueError:
        for i, cell in enumerate(values):  # locate the bad cell (only on failure)
            if not CSV_NUMBER.fullmatch(cell.strip()):
                raise CaseError(f"{where(i)}: not a number" + (" (empty)" if not cell.strip() else ""), key)
        out = np.array([float(v) for v in values])
    bad = np.flatnonzero(~np.isfinite(out))
    if bad.size:
        raise CaseError(f"{where(int(bad[0]))}: must be finite", key)
    return out
