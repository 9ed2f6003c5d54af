"""Mesh convergence of a lower-mobility machine's FE model (3-PRS, Delta, Orthoglide, Tricept):
the deflection of P and its 6x6 compliance against elements per member, in the layout of
:mod:`compare.studies.convergence` (its text, CSV, Markdown and figure are reused).

The frame's beam elements are exact for the members these machines have (uniform and tapered:
the force-method element, :mod:`compare.models.lower_frame_build`), so one element per member
already gives the analytic model's C (:func:`analytic.spatial.lower.reduce_machine`, the same
assumptions).  The reference is therefore the analytic model itself, not the finest mesh: every
mesh sits at the rounding floor (below :data:`ROUNDING_FLOOR`; it grows slowly with the mesh as
the stiffness matrix's conditioning does), no order of convergence is there to observe, and the
study says so.  An error above the floor would be a fault of the FE model and is shown with its
observed order as for the other machines.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES
from compare.casefiles.case import Case
from compare.casefiles.errors import CaseError
from compare.studies.convergence import MESHES, SPATIAL_ERROR_METRIC, mesh_error
from compare.studies.difference import displacement_scales, relative_matrix_difference

ROUNDING_FLOOR = 1e-9
"""A relative error below this is rounding (the --check tolerance the shipped cases meet)."""
PLATEAU = ("the elements are exact (one per member gives the analytic model's C): every mesh is at the rounding "
           "floor (largest error {worst:.1e} < {floor:g}), so there is no order of convergence to observe; the floor "
           "grows slowly with the mesh, as the stiffness matrix's conditioning does")
NOT_PLATEAU = ("an error above the rounding floor ({floor:g}): the FE model and the analytic one differ beyond "
               "rounding (largest error {worst:.1e})")


def _pose_index(case: Case, machine) -> int:
    """The case's pose, or the first valid point of its trajectory or map (CaseError where none is)."""
    if case.study.kind == "pose":
        return 0
    reasons = machine.reasons(machine.solve(case.study.poses))
    valid = [i for i, why in enumerate(reasons) if not why]
    if not valid:
        raise CaseError(f"{case.study.kind}: no point is reachable and non-singular, so there is no pose to study the "
                        "mesh convergence at", case.study.kind)
    return valid[0]


def run_lower_convergence(case: Case, meshes=MESHES) -> dict[str, Any]:
    """The study (module docstring) at the case's pose or its study's first valid point: one
    series (the exact element) of rows ``elements``, dx .. rz (m, rad), ``error`` (the spatial
    machines' metric against the analytic deflection), ``compliance_error`` (largest |C_fe - C|
    over the largest |C|), ``relative_components``, ``largest_percent``, ``order`` (NaN at the
    floor); ``plateau`` True where every error is below :data:`ROUNDING_FLOOR`."""
    from compare.models.lower import LowerMobilityModel
    from compare.models.lower_frame import analyze_lower_fem

    if not np.any(case.wrench):
        raise CaseError("wrench: the convergence study compares deflections, so it needs a non-zero wrench")
    machine = LowerMobilityModel(case)
    first = _pose_index(case, machine)
    poses = case.pose if case.study.kind == "pose" else case.study.poses[first:first + 1]
    analysis = machine.analyze(poses)
    reference, length = analysis.displacement[0], machine.length_scale
    rows = []
    for n in meshes:
        fe = analyze_lower_fem(machine.model, analysis.config, case.wrench, elements=int(n))
        d = fe.displacement[0]
        error, components = mesh_error(reference, d, length)
        plain = [c for c in components if c is not None]
        rows.append({"elements": int(n), **dict(zip(DEFLECTION_NAMES[6], map(float, d))), "error": error,
                     "compliance_error": float(relative_matrix_difference(analysis.compliance, fe.compliance)[0]),
                     "relative_components": components, "largest_percent": 100.0 * max(plain) if plain else None})
    for prev, row in zip(rows, rows[1:]):
        resolved = row["error"] > ROUNDING_FLOOR and prev["error"] > ROUNDING_FLOOR
        row["order"] = math.log2(prev["error"] / row["error"]) if resolved else math.nan
    worst = max(max(r["error"], r["compliance_error"]) for r in rows)
    plateau = bool(worst < ROUNDING_FLOOR)
    orders = [r["order"] for r in rows[-3:] if np.isfinite(r.get("order", math.nan))]
    scales = displacement_scales(reference, length)
    series = {"model": machine.baseline_label, "taper": "exact", "rows": rows,
              "scales": {"translation_m": float(scales[0]), "rotation_rad": float(scales[3]), "length_m": length},
              "observed_order": None if plateau or not orders else float(np.mean(orders))}
    return {"case": case.name, "pose": dict(zip(POSE_NAMES[6], map(float, analysis.poses[0]))),
            "point": None if case.study.kind == "pose" else first,
            "reference": "analytic model (leg-chain reduction, the same assumptions)",
            "error_metric": SPATIAL_ERROR_METRIC + "; C error = max |C_fe - C| / max |C| (every direction)",
            "series": [series], "plateau": plateau, "rounding_floor": ROUNDING_FLOOR,
            "worst_error": worst, "verdict": (PLATEAU if plateau else NOT_PLATEAU).format(worst=worst,
                                                                                        floor=ROUNDING_FLOOR)}


def blocks(study: dict[str, Any]) -> list:
    """:func:`compare.studies.convergence.blocks`, then the C errors per mesh and the verdict."""
    from compare.outputs.table import num
    from compare.studies import convergence

    rows = [[str(r["elements"]), num(r["error"], ".2e"), num(r["compliance_error"], ".2e")]
            for r in study["series"][0]["rows"]]
    return convergence.blocks(study) + [("table", "FE against the analytic model, per mesh",
                                         ["mesh", "deflection error", "C error"], rows),
                                        ("text", [study["verdict"]])]


def render_text(study: dict[str, Any]) -> str:
    from compare.outputs.table import render_blocks_text

    return render_blocks_text(blocks(study))


def render_markdown(study: dict[str, Any]) -> str:
    from compare.outputs.table import render_blocks_markdown

    return render_blocks_markdown(blocks(study), f"{study['case']}: mesh convergence")


def render_csv(study: dict[str, Any]) -> str:
    """:func:`compare.studies.convergence.render_csv` with a ``compliance_error`` column."""
    from compare.outputs.table import csv_number
    from compare.studies import convergence

    lines = convergence.render_csv(study).rstrip("\n").split("\n")
    out = [lines[0] + ",compliance_error"]
    out += [f"{line},{csv_number(r['compliance_error'])}" for line, r in zip(lines[1:], study["series"][0]["rows"])]
    return "\n".join(out) + "\n"


__all__ = ["ROUNDING_FLOOR", "blocks", "render_csv", "render_markdown", "render_text", "run_lower_convergence"]
