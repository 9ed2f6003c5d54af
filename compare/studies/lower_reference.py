"""Reference values beside the pose report of a machine of lower mobility (3-PRS, Delta,
Orthoglide, Tricept): the case's ``reference:`` columns {dx, dy, dz, rx|rx_deg, ry|ry_deg,
rz|rz_deg} set against both models as a spatial machine's are (:mod:`compare.studies.report`:
the same summary line, table and CSV rows, "the reference" and its ``source``), "shown, not
compared" where the reference gives a pose or wrench other than the case's
(:func:`compare.casefiles.case.reference_mismatch`, the pose in the machine's own coordinates)."""
from __future__ import annotations

import math
from typing import Any

from compare.casefiles.axes import DEFLECTION_NAMES
from compare.casefiles.case import reference_columns
from compare.studies.report import _paper_name, _relative, _side, paper_rows

UNITS = {q: ("m" if q.startswith("d") else "rad") for q in DEFLECTION_NAMES[6]}


def has_reference(report: dict[str, Any]) -> bool:
    """Whether the report holds reference columns."""
    return bool(reference_columns(report.get("reference") or {}))


def summary_lines(report: dict[str, Any]) -> list[str]:
    """How both models stand against each reference column ("12-14 % below the reference's
    column a"), or that the columns belong to another pose or wrench; the reference's note."""
    ref = report.get("reference") or {}
    lines: list[str] = []
    if not has_reference(report):
        return [ref["note"].strip()] if ref.get("note") else []
    if report["reference_mismatch"]:
        lines.append(f"The reference columns belong to another {report['reference_mismatch']}: shown, not compared.")
    else:
        parts = []
        for column, values in reference_columns(ref).items():
            rel = [100 * _relative(m["displacement"][i], values[q]) for i, q in enumerate(DEFLECTION_NAMES[6])
                   if q in values for m in report["models"].values()]
            rel = [r for r in rel if math.isfinite(r)]
            if rel:
                parts.append(f"{_side(min(rel), max(rel))} {'the reference' + chr(39) + 's' if not parts else 'its'} "
                             f"{column} column")
        if parts:
            who = "Both are" if len(report["models"]) > 1 else "The analytic model is"
            lines.append(f"{who} {' and '.join(parts)} ({_paper_name(report)}).")
    if ref.get("note"):
        lines.append(ref["note"].strip())
    return lines


def reference_block(report: dict[str, Any]):
    """The table block "Against the reference (source)" (each column and the analytic model's
    difference, as a spatial machine's report pairs them), or None without reference columns."""
    if not has_reference(report):
        return None
    title = f"Against the reference ({_paper_name(report)})"
    if report["reference_mismatch"]:
        title += f"\nat another {report['reference_mismatch']}: not compared"
    header, rows = paper_rows(report)
    return ("table", title, header, rows)


def csv_rows(report: dict[str, Any]) -> list[list[str]]:
    """(case, ``reference_<column>``, quantity, value, unit) rows, SI (rotations in rad)."""
    from compare.outputs.table import csv_number

    return [[report["case"], f"reference_{column}", q, csv_number(v), UNITS[q]]
            for column, values in reference_columns(report.get("reference") or {}).items() for q, v in values.items()]
