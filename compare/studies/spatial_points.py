"""The per-point fields of a spatial machine's trajectory or map (a
:class:`~compare.studies.sweep.SweepResult` of poses (n, 6)): reachability, cond(A), the serial
margin, the six deflections (dx, dy, dz in m; rx, ry, rz in rad, small rotations about the ground
axes) of both models and their differences, the leg forces -- one table that the CSV, the JSON
summaries and the figures of :mod:`compare.studies.spatial_trajectory` and
:mod:`compare.studies.spatial_workspace` read.  Every field is (n,), NaN where it is unknown (an
invalid point)."""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES, ROTATIONS
from compare.models.machine import machine_of
from compare.studies import indices as stiffness_indices
from compare.studies import small_displacement
from compare.studies.difference import study_differences, study_max_difference
from compare.studies.sweep import SweepResult

QS = DEFLECTION_NAMES[6]
"""dx, dy, dz, rx, ry, rz."""
SI_UNITS = {q: "rad" if k in ROTATIONS[6] else "m" for k, q in enumerate(QS)}
CONVENTIONS = ("pose (x, y, z, rx, ry, rz): m and fixed-axis X-Y-Z angles, R = Rz(rz) Ry(ry) Rx(rx); wrench (fx, fy, "
               "fz, mx, my, mz) at P in ground axes; deflection (dx, dy, dz, rx, ry, rz): m and small rotations about "
               "the ground axes")
"""The conventions every spatial study states."""


def pose_columns() -> list[str]:
    """The CSV's pose columns: x_m, y_m, z_m, then rx, ry, rz in rad and in deg."""
    turns = POSE_NAMES[6][3:]
    return ["x_m", "y_m", "z_m", *(f"{a}_rad" for a in turns), *(f"{a}_deg" for a in turns)]


def pose_row(pose: NDArray) -> list[float]:
    """(12,) the pose as :func:`pose_columns` orders it."""
    return [*pose[:6], *np.degrees(pose[3:6])]


def pose_dict(pose: NDArray) -> dict[str, float]:
    """{x, y, z (m), rx_deg, ry_deg, rz_deg (deg)} of a pose (6,) (m, rad)."""
    return {**dict(zip(POSE_NAMES[6][:3], map(float, pose[:3]))),
            **{f"{a}_deg": float(math.degrees(v)) for a, v in zip(POSE_NAMES[6][3:], pose[3:6])}}


def point_fields(result: SweepResult) -> dict[str, NDArray[np.float64]]:
    """Name (with its SI unit) -> (n,) per point, in CSV order (module docstring)."""
    machine = machine_of(result.case)
    fields: dict[str, NDArray[np.float64]] = {"reachable": np.isfinite(result.condition).astype(float),
                                              "cond_A": result.condition}
    config = result.analytic.config
    with np.errstate(invalid="ignore"):
        margin = np.degrees(np.nanmin(machine.serial_margin(config), axis=1)) if len(config.poses) else np.zeros(0)
    fields["serial_margin_deg"] = result.full(margin)
    d_an = result.full(result.analytic.displacement)
    for k, q in enumerate(QS):
        fields[f"{q}_analytic_{SI_UNITS[q]}"] = d_an[:, k]
    forces = result.full(result.analytic.joint_forces)
    for k, name in enumerate(result.case.force_names):
        fields[f"{name}_N"] = forces[:, k]
    if result.fem is not None:
        d_fe = result.full(result.fem.displacement)
        for k, q in enumerate(QS):
            fields[f"{q}_fem_{SI_UNITS[q]}"] = d_fe[:, k]
        for k, q in enumerate(QS):
            fields[f"{q}_fem_minus_analytic_{SI_UNITS[q]}"] = d_fe[:, k] - d_an[:, k]
        fields["fem_vs_analytic_relative"] = result.full(
            study_differences(result.analytic, result.fem, machine.length_scale)["worst"])
    fields["small_displacement_ok"] = small_displacement.sweep_flags(result)
    return fields


def with_index_columns(result: SweepResult, fields: dict[str, NDArray]) -> dict[str, NDArray[np.float64]]:
    """``fields`` and, after them, every local stiffness index of both models per point
    (``<index>_<unit>_<model>``, :func:`compare.studies.indices.csv_columns`; NaN where invalid):
    the points CSV's columns."""
    names, columns = stiffness_indices.csv_columns(stiffness_indices.sweep_local(result))
    return {**fields, **dict(zip(names, columns))}


def deflections(result: SweepResult, model: str = "analytic") -> NDArray[np.float64]:
    """(n, 6) the deflections of ``model`` ("analytic" or "fem") at every point, NaN where invalid."""
    analysis = result.analytic if model == "analytic" else result.fem
    return result.full(analysis.displacement)


def extreme(values: NDArray, poses: NDArray, pick) -> dict[str, Any] | None:
    """{value, index, pose} of the point ``pick`` (np.nanargmax or np.nanargmin) picks; None where
    no value is known."""
    if not np.any(np.isfinite(values)):
        return None
    i = int(pick(np.where(np.isfinite(values), values, np.nan)))
    return {"value": float(values[i]), "index": i, "pose": pose_dict(poses[i])}


def model_summary(result: SweepResult, local: dict[str, dict[str, NDArray]] | None = None) -> dict[str, Any]:
    """The entries of a spatial trajectory's or map's JSON summary that both share: counts, the
    conventions, the largest |deflection| of each model per component (m, rad), the largest
    cond(A), the smallest serial margin, the FE - analytic differences, small displacements, the
    specification (``spec``) and the global stiffness indices over the valid points (``indices``:
    :func:`compare.studies.indices.global_indices` of the local indices ``local``, computed here
    when not given)."""
    case = result.case
    fields = point_fields(result)
    maxima = {}
    for model in ("analytic", "fem") if result.fem is not None else ("analytic",):
        d = np.abs(deflections(result, model))
        maxima[model] = {q: float(np.nanmax(d[:, k])) if np.any(np.isfinite(d[:, k])) else math.nan
                         for k, q in enumerate(QS)}
    reachable = np.isfinite(result.condition)
    out: dict[str, Any] = {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "study": case.study.kind,
        "dof": 6,
        "conventions": CONVENTIONS,
        "description": case.study.description,
        "wrench": dict(zip(("fx", "fy", "fz", "mx", "my", "mz"), map(float, case.wrench))),
        "bar_model": machine_of(case).bar_model,
        "points": int(len(result.poses)),
        "reachable": int(reachable.sum()),
        "valid": int(result.valid.sum()),
        "invalid": [{"index": int(i), "pose": pose_dict(result.poses[i]), "reason": result.reasons[i]}
                    for i in np.flatnonzero(~result.valid)],
        "maxima": maxima,
        "largest_condition": extreme(fields["cond_A"], result.poses, np.nanargmax),
        "smallest_serial_margin_deg": extreme(fields["serial_margin_deg"], result.poses, np.nanargmin),
    }
    if result.fem is not None and result.valid.any():
        out["max_difference"] = study_max_difference(result, QS)
    out["small_displacement"] = small_displacement.study_entry(result)
    out["spec"] = stiffness_indices.spec_dict(case)
    out["indices"] = stiffness_indices.global_indices(result, local)
    return out
