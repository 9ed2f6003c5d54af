"""A trajectory or slice map of a spatial machine of lower mobility (3-PRS, Delta, Tricept): both
models at every pose the machine reaches, every other pose reported with its reason (reach,
serial, constraint, parallel), never dropped; the summary (JSON, text, Markdown), the per-point
CSV and, for a map, the figure of the deflection over the slice.

Poses are the machine's independent coordinates (m, rad); each point also reports the dependent
ones its legs set.  The relative differences are those of the pose report
(:mod:`compare.studies.lower_report`) over the study: the deflection against its largest
translation (and rotation, or translation / L), C by its largest entry at each point.
"""
from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES, WRENCH_NAMES
from compare.casefiles.case import Case
from compare.models.lower import LowerAnalysis, LowerMobilityModel
from compare.outputs.table import csv_number, num, render_blocks_markdown, render_blocks_text, shown
from compare.studies.difference import relative_displacement_difference, relative_matrix_difference
from compare.studies.lower_report import FE_MISSING, LABELS


@dataclass(frozen=True)
class LowerSweep:
    """Both models over a study's poses: ``poses`` (n, 3) independent coordinates, ``valid``
    (n,), ``reasons`` (n,) ("" where valid), ``analytic`` at the valid poses, ``fem`` there (None
    where the FE model is not on this branch)."""

    case: Case
    poses: NDArray
    valid: NDArray
    reasons: list[str]
    analytic: LowerAnalysis | None
    fem: Any


def run_lower_sweep(case: Case) -> LowerSweep:
    machine = LowerMobilityModel(case)
    poses = case.study.poses
    reasons = machine.reasons(machine.solve(poses))
    valid = np.array([not why for why in reasons], dtype=bool)
    analytic = machine.analyze(poses[valid]) if valid.any() else None
    fem = machine.fem(analytic.config) if analytic is not None and machine.fem_available() else None
    return LowerSweep(case, poses, valid, reasons, analytic, fem)


def _pose_dict(names, values) -> dict[str, float]:
    return dict(zip(names, map(float, values)))


NO_VALID = "no valid point: neither model ran (each point's reason is listed)"


def differences(sweep: LowerSweep) -> dict[str, NDArray] | None:
    """Per valid point: displacement (k, 6) and compliance (k,) relative differences, worst (k,)."""
    if sweep.fem is None or sweep.analytic is None:
        return None
    length = LowerMobilityModel(sweep.case).length_scale
    d = relative_displacement_difference(sweep.analytic.displacement, sweep.fem.displacement, length)
    c = relative_matrix_difference(sweep.analytic.compliance, sweep.fem.compliance)
    return {"displacement": d, "compliance": c, "worst": np.maximum(d.max(axis=1), c)}


def summary(sweep: LowerSweep) -> dict[str, Any]:
    """The JSON summary of the study (the module docstring)."""
    case, machine = sweep.case, LowerMobilityModel(sweep.case)
    names = machine.pose_names
    out: dict[str, Any] = {
        "case": case.name, "file": str(case.path) if case.path else None, "study": case.study.kind,
        "description": case.study.description, "machine": machine.description(),
        "wrench": _pose_dict(WRENCH_NAMES[6], case.wrench), "branch": case.branch,
        "points": int(len(sweep.poses)), "valid": int(sweep.valid.sum()),
        "invalid": [{"index": int(i), "pose": _pose_dict(names, sweep.poses[i]), "reason": sweep.reasons[i]}
                    for i in np.flatnonzero(~sweep.valid)],
        "fem_note": None if sweep.fem is not None else FE_MISSING if sweep.analytic is not None else NO_VALID,
    }
    if case.study.kind == "workspace":  # "kind", "fixed" as a full-mobility map's grid (the pose keys' units)
        out["grid"] = {"names": list(case.study.grid_names), "axes": [a.tolist() for a in case.study.grid],
                       "kind": "slice", "fixed": {n: float(sweep.poses[0, k]) for k, n in enumerate(names)
                                                  if n not in case.study.grid_names}}
    models = {"analytic": sweep.analytic, "fem": sweep.fem} if sweep.fem is not None else {"analytic": sweep.analytic}
    if sweep.analytic is not None:
        out["maxima"] = {k: _pose_dict(DEFLECTION_NAMES[6], np.abs(m.displacement).max(axis=0))
                         for k, m in models.items()}
        dep = sweep.analytic.poses[:, [POSE_NAMES[6].index(k) for k in machine.dependent_names]]
        out["largest_parasitic"] = _pose_dict(machine.dependent_names, np.abs(dep).max(axis=0))
    from compare.studies.indices import spec_dict
    from compare.studies.lower_points import global_indices

    out["spec"] = spec_dict(case)
    out["indices"] = global_indices(sweep)
    if case.study.kind == "workspace":
        from compare.studies import lower_regular

        out["regular_workspace"], out["regular_workspace_note"] = None, lower_regular.why_none(sweep)
        if out["regular_workspace_note"] is None and case.spec is None:
            out["regular_workspace_note"] = ("no regular workspace searched: give spec: (the force and moment, "
                                             "max_deflection, max_rotation_deg) to find the largest circle and square "
                                             "of the slice where it holds")
        if out["regular_workspace_note"] is None:
            out["regular_workspace"] = lower_regular.regular_workspace_of_map(sweep)
    diff = differences(sweep)
    if diff is not None:
        k = int(np.argmax(diff["worst"]))
        out["max_difference"] = {
            "relative": float(diff["worst"].max()),
            "absolute": _pose_dict(DEFLECTION_NAMES[6],
                                   np.abs(sweep.fem.displacement - sweep.analytic.displacement).max(axis=0)),
            "relative_by_quantity": {"displacement": float(diff["displacement"].max()),
                                     "compliance": float(diff["compliance"].max())},
            "at": int(np.flatnonzero(sweep.valid)[k])}
    if case.study.kind == "workspace" and sweep.analytic is not None:
        out.update(_extremes(sweep, diff))
    return out


def _extremes(sweep: LowerSweep, diff) -> dict[str, Any]:
    """The full-mobility map's keys for the same quantities (compare.studies.spatial_workspace):
    ``largest_translation_m``, ``largest_rotation_rad`` (the analytic model's |(dx, dy, dz)|,
    |(rx, ry, rz)|) and ``max_difference_relative``, each ``{value, index, pose}`` (the point's
    index in the study, its full solved pose x, y, z m, rx_deg .. rz_deg)."""
    from compare.studies.spatial_points import pose_dict

    at, poses, d = np.flatnonzero(sweep.valid), sweep.analytic.poses, sweep.analytic.displacement

    def extreme(values):
        i = int(np.argmax(values))
        return {"value": float(values[i]), "index": int(at[i]), "pose": pose_dict(poses[i])}

    out = {"largest_translation_m": extreme(np.linalg.norm(d[:, :3], axis=1)),
           "largest_rotation_rad": extreme(np.linalg.norm(d[:, 3:], axis=1))}
    if diff is not None:
        out["max_difference_relative"] = extreme(diff["worst"])
    return out


def _head(s: dict[str, Any]) -> list[str]:
    where = "along the path" if s["study"] == "trajectory" else "over the map"
    counts = f"{s['valid']} of {s['points']} points valid"
    head = [s["case"] + (f"  ({s['file']})" if s.get("file") else "")]
    if "max_difference" in s:
        head.append(f"FE = analytic to {num(s['max_difference']['relative'], '.1e')} {where} (largest relative "
                    f"difference over dx, dy, dz, rx, ry, rz and C, every direction); {counts}.")
    else:
        note = s["fem_note"] if s["fem_note"] in (None, NO_VALID) else f"Analytic model only: {s['fem_note']}"
        head.append(f"{counts}." + (f" {note[0].upper()}{note[1:]}." if note else ""))
    return head


def _blocks(s: dict[str, Any]) -> list:
    m = s["machine"]
    w = s["wrench"]
    lines = [f"{s['study']}: {s['description']}",
             f"a {m['kind']} of {m['dof']} DOF: the poses set {', '.join(m['pose_keys'])}; its legs set "
             f"{', '.join(m['dependent'])}",
             "wrench: " + ", ".join(f"{k} = {v:g} {'N' if k[0] == 'f' else 'N m'}" for k, v in w.items()) + " at P"]
    if "largest_parasitic" in s:
        lines.append("largest |dependent coordinate|: " + ", ".join(
            f"{k} = {math.degrees(v):.4g} deg" if k.startswith("r") else f"{k} = {v:.4g} m"
            for k, v in s["largest_parasitic"].items()))
    for bad in s["invalid"][:10]:
        pose = ", ".join(f"{k} = {math.degrees(v):.4g} deg" if k.startswith("r") else f"{k} = {v:.4g} m"
                         for k, v in bad["pose"].items())
        lines.append(f"  point {bad['index']} ({pose}): {bad['reason']}")
    if len(s["invalid"]) > 10:
        lines.append(f"  ... and {len(s['invalid']) - 10} more invalid points")
    blocks: list = [("text", _head(s)), ("text", lines)]
    if "maxima" in s:
        header = ["largest |deflection|", *s["maxima"]] + (["largest |FE - analytic|"] if "max_difference" in s else [])
        rows = []
        for q in DEFLECTION_NAMES[6]:
            row = [LABELS[q]] + [num(shown(q, mx[q]), ".4e") for mx in s["maxima"].values()]
            if "max_difference" in s:
                row.append(num(shown(q, s["max_difference"]["absolute"][q]), ".3e"))
            rows.append(row)
        blocks.append(("table", "", header, rows))
    blocks += _index_blocks(s)
    return blocks


def _index_blocks(s: dict[str, Any]) -> list:
    """The global indices under the spec and the largest regular workspace (a map's)."""
    from compare.studies.indices import regular_rows, spec_line
    from compare.studies.lower_points import index_rows

    out: list = []
    if s.get("indices"):
        out.append(("table", "Stiffness indices over the valid points (" + spec_line(s["spec"]).replace("\n", " ")
                    + ")", *index_rows(s["indices"])))
    rw = s.get("regular_workspace")
    if rw:
        res = rw["resolution"]
        fixed = ", ".join(f"{k} = {np.degrees(v):g} deg" if k.startswith("r") else f"{k} = {v:g} m"
                          for k, v in rw["fixed"].items())
        out.append(("table", f"Largest regular workspace over {', '.join(rw['axes'])} at {fixed}: every point "
                             f"reachable, non-singular and within the spec\ngrid step "
                             f"{' x '.join(f'{h:.3g}' for h in res['grid_step'])} m; refined: size to "
                             f"{res['size_tolerance']:.2g} m, shapes sampled every {res['sampling']:.2g} m; FE: "
                             f"{rw['fem_note']}", *regular_rows(rw)))
    elif s.get("regular_workspace_note"):
        out.append(("text", [s["regular_workspace_note"]]))
    return out


def render_text(s: dict[str, Any]) -> str:
    return render_blocks_text(_blocks(s))


def render_markdown(s: dict[str, Any]) -> str:
    head = _head(s)
    return render_blocks_markdown([("text", head[1:])] + _blocks(s)[1:], head[0])


def points_csv(sweep: LowerSweep) -> str:
    """One row per point: index, parameter, the pose it sets and the dependent coordinates (SI),
    valid, reason, each model's dx .. rz, the relative difference, then every local stiffness
    index of each model (``<index>_<unit>_<model>``, :mod:`compare.studies.lower_points`; empty
    where invalid, infinite or undefined)."""
    case = sweep.case
    machine = LowerMobilityModel(case)
    names, dependent = machine.pose_names, machine.dependent_names
    models = ["analytic"] + (["fem"] if sweep.fem is not None else [])
    from compare.studies.lower_points import csv_columns, sweep_local

    index_names, index_values = csv_columns(sweep_local(sweep))
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["index", "parameter", *names, *dependent, "valid", "reason"]
                    + [f"{m}_{q}" for m in models for q in DEFLECTION_NAMES[6]] + (["relative_difference"] if
                                                                                   sweep.fem is not None else [])
                    + index_names)
    index = np.cumsum(sweep.valid) - 1
    diff = differences(sweep)
    for i, pose in enumerate(sweep.poses):
        row = [i, csv_number(case.study.parameter[i]), *map(csv_number, pose)]
        if sweep.valid[i]:
            k = int(index[i])
            full = sweep.analytic.poses[k]
            row += [csv_number(full[POSE_NAMES[6].index(d)]) for d in dependent] + [1, ""]
            for m in models:
                row += [csv_number(v) for v in getattr(sweep, m).displacement[k]]
            if diff is not None:
                row.append(csv_number(diff["worst"][k]))
        else:
            row += [""] * len(dependent) + [0, sweep.reasons[i]] + [""] * (6 * len(models) + (diff is not None))
        writer.writerow(row + [csv_number(v[i]) for v in index_values])
    return buffer.getvalue()


def plot_map(path, sweep: LowerSweep, fmt: str = "png"):
    """The slice map: |(dx, dy, dz)| of the analytic model under the wrench over the two ranges
    (mm; rotations on an axis in deg), the invalid points blank."""
    from compare.outputs.figures import pyplot, save

    case = sweep.case
    names, axes = case.study.grid_names, case.study.grid
    value = np.full(len(sweep.poses), np.nan)
    if sweep.analytic is not None:
        value[sweep.valid] = 1e3 * np.linalg.norm(sweep.analytic.displacement[:, :3], axis=1)
    shown_axes = [np.degrees(a) if n.startswith("r") else a for n, a in zip(names, axes)]
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 5.0))
    mesh = ax.pcolormesh(shown_axes[0], shown_axes[1], value.reshape(len(axes[0]), len(axes[1])).T, shading="nearest")
    fig.colorbar(mesh, ax=ax, label="|(dx, dy, dz)| of P, analytic (mm)")
    ax.set_xlabel(f"{names[0]} ({'deg' if names[0].startswith('r') else 'm'})")
    ax.set_ylabel(f"{names[1]} ({'deg' if names[1].startswith('r') else 'm'})")
    ax.set_title(f"{case.name}: {case.study.description}", fontsize=8)
    return save(fig, path, fmt)



def fem_solutions(sweep: LowerSweep):
    """Each valid point's FE solution under the case's wrench, one at a time (the sweep keeps
    numbers only: each pose's frame is rebuilt and solved again for its VTK file)."""
    machine = LowerMobilityModel(sweep.case)
    for pose in sweep.poses[sweep.valid]:
        yield machine.fem(machine.analyze(pose[None]).config, keep=True).solutions[0]

