"""The assumption report of a spatial machine (6-UPS, 6-PUS, 6-RUS): what the two-force-leg
assumption of the analytic model leaves out when the legs bend -- the FE model with the case's
``detail`` (joint bushings, offset spherical joints: :mod:`compare.casefiles.spatial_detail`)
relaxed one at a time and cumulatively, against the machine as described.

Each variant gives the six components of P's deflection (dx, dy, dz in m; rx, ry, rz small
rotations about the ground axes, rad, shown in deg) at the pose, or their largest magnitudes
along a trajectory, from both models: the baseline's analytic side is the two-force model
(:func:`analytic.spatial.analyze_spatial_machine`), every relaxed variant's the leg-chain model
with the same parts (:mod:`analytic.spatial.leg_detail`), so each variant says whether the
analytic side carries it and how far the FE model is from it.  The planar report is
:mod:`compare.studies.assumptions`; this module serves its entry points for a spatial case.
"""
from __future__ import annotations

import csv
import io
import math
from typing import Any

import numpy as np

from compare.casefiles.axes import DEFLECTION_NAMES
from compare.casefiles.case import Case
from compare.models.machine import machine_of
from compare.outputs.table import csv_number, num, render_blocks_markdown, render_blocks_text, shown
from compare.studies.difference import relative_displacement_difference
from compare.studies.variants import variants

NAMES = DEFLECTION_NAMES[6]
UNITS = {"dx": "m", "dy": "m", "dz": "m", "rx": "rad", "ry": "rad", "rz": "rad"}
SHOWN_UNITS = {"dx": "(m)", "dy": "(m)", "dz": "(m)", "rx": "(deg)", "ry": "(deg)", "rz": "(deg)"}
TWO_FORCE = "two-force legs (analytic.spatial.model)"
CHAINS = "leg chains with the detail (analytic.spatial.leg_detail)"
PART_KINDS = {"bar": "bars/rods", "drive": "drives", "crank": "cranks", "joint_U": "U bushings",
              "joint_S": "S bushings", "lever_U": "U levers", "lever_S": "S levers"}
"""Energy-share columns of the text report: each kind of part summed over the legs."""


def is_spatial(report: dict[str, Any]) -> bool:
    """True for a report of :func:`run_spatial_assumptions`."""
    return report.get("dimension") == 3


def _analytic(case: Case, config, detail) -> tuple[np.ndarray, str]:
    """(n, 6) the analytic deflection of one variant, and which model gave it."""
    from analytic.spatial.leg_detail import detailed_stiffness

    if not detail.relaxed:
        return np.asarray(machine_of(case).analyze(config.poses).displacement, dtype=float), TWO_FORCE
    K = detailed_stiffness(config, detail)
    W = np.broadcast_to(np.asarray(case.wrench, dtype=float), (len(K), 6))
    return np.linalg.solve(K, W[:, :, None])[:, :, 0], CHAINS


def _measure(case: Case, config, detail) -> dict[str, Any]:
    """Both models' deflection of one variant: at the pose, or the largest |.| along a trajectory."""
    machine = machine_of(case)
    fem = machine.fem_batch(config, detail=detail if detail.relaxed else None)  # the baseline: the plain FE
    ana, model = _analytic(case, config, detail)
    summary = (lambda d: d[0]) if len(config.poses) == 1 else (lambda d: np.abs(d).max(axis=0))
    return {"fem": dict(zip(NAMES, map(float, summary(fem.displacement)))),
            "analytic": dict(zip(NAMES, map(float, summary(ana)))),
            "analytic_model": model, "analytic_carries": True,
            "fem_solved": "pose by pose" if "offsets" in detail.relaxed else "batched",
            "fem_vs_analytic": float(relative_displacement_difference(ana, fem.displacement,
                                                                      machine.length_scale).max()),
            "energy_shares": dict(zip(fem.components, map(float, fem.energy_shares.mean(axis=0)))),
            "components": list(fem.components)}


def _matrix(K) -> list[list[float]] | None:
    return None if K is None else [[float(v) for v in row] for row in np.asarray(K)]


def _vector(v) -> list[float] | None:
    return None if v is None else [float(x) for x in v]


def _lever(bar) -> dict[str, Any] | str:
    if bar is None:
        return "rigid"
    Iy, Iz, J = bar.inertias()
    return {"E": bar.E, "area": bar.area.start, "Iy": Iy.start, "Iz": Iz.start, "J": J.start}


def run_spatial_assumptions(case: Case) -> dict[str, Any]:
    """The assumption report of a spatial case with a ``detail`` block (docs/spatial-machines.md)."""
    detail, machine = case.detail, machine_of(case)
    poses = case.study.poses
    if case.study.kind == "pose":
        machine.analyze(poses)  # names the leg out of reach or the singularity
    config, condition, _ = machine.conditions(poses)
    config = config.take(condition <= case.max_condition)  # NaN (out of reach) compares False
    if len(config.poses) == 0:
        raise ValueError("no reachable, non-singular pose to study")
    rows, baseline, base_components = [], None, None
    for v in variants(detail, machine.baseline_label):
        m = _measure(case, config, v.detail)
        baseline, base_components = baseline or m["fem"], base_components or m["components"]
        m["change_percent"] = {q: 100 * (m["fem"][q] / baseline[q] - 1) if baseline[q] else math.nan for q in NAMES}
        m.pop("components")
        rows.append({"label": v.label, "kind": v.kind, "relaxed": list(v.detail.relaxed), **m})
    return {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "study": "assumptions",
        "dimension": 3,
        "over": "pose" if case.study.kind == "pose" else f"{case.study.kind}: {case.study.description}",
        "measure": "deflection at the pose" if case.study.kind == "pose"
        else f"largest |deflection| over the {case.study.kind} (reachable points)",
        "conventions": "deflection (dx, dy, dz, rx, ry, rz) of P: m and small rotations about the ground axes "
                       "(rad; deg in the text); wrench (fx, fy, fz, mx, my, mz) at P, ground axes",
        "bar_model": machine.bar_model,
        "order": list(detail.relaxed),
        "deflection": list(NAMES),
        "joints": {"universal": _matrix(detail.universal), "spherical": _matrix(detail.spherical)},
        "offsets": None if "offsets" not in detail.relaxed else {
            "spherical": _vector(detail.offset), "universal": _vector(detail.universal_offset),
            "lever": _lever(detail.lever)},
        "machine_case": True,
        "base_components": base_components,
        "variants": rows,
    }


def _label(variant: dict[str, Any]) -> str:
    return "+ " + variant["label"].split(" + ")[-1] if variant["kind"] == "cumulative" else variant["label"]


def _kind_shares(shares: dict[str, float]) -> dict[str, float]:
    """Energy shares summed over the legs by kind of part (bar_3 -> bars/rods)."""
    out: dict[str, float] = {}
    for name, value in shares.items():
        kind = PART_KINDS.get(name.rsplit("_", 1)[0], name)
        out[kind] = out.get(kind, 0.0) + value
    return out


def _bushing_text(K) -> str:
    K = np.asarray(K)
    d = np.diag(K)
    if not np.count_nonzero(K - np.diag(d)) and np.all(d[:3] == d[0]) and np.all(d[3:] == d[3]):
        return f"k_trans {d[0]:.3g} N/m, k_rot {d[3]:.3g} N m/rad"
    return "a 6x6 in ground axes, diagonal " + ", ".join(f"{v:.3g}" for v in d)


def parts_text(report: dict[str, Any]) -> list[str]:
    """The relaxed parts, one line each (the text report and the figure's notes)."""
    lines = []
    for joint, K in report["joints"].items():
        if K is not None:
            lines.append(f"  {joint} joints: a bushing in series, {_bushing_text(K)}")
    offsets = report["offsets"]
    if offsets is not None:
        lever = offsets["lever"]
        lever = "rigid" if lever == "rigid" else (f"a beam E {lever['E']:.3g} Pa, A {lever['area']:.3g} m^2, "
                                                  f"Iy {lever['Iy']:.3g}, Iz {lever['Iz']:.3g}, J {lever['J']:.3g} m^4")
        for joint, frame in (("spherical", "platform"), ("universal", "ground")):
            if offsets[joint] is not None:
                e = ", ".join(f"{v:g}" for v in offsets[joint])
                lines.append(f"  {joint} joints offset by [{e}] m ({frame} frame) on a lever: {lever}")
    return lines


def report_head(report: dict[str, Any], title: str, baseline: str) -> list[str]:
    """The head lines of an assumption report (full or lower mobility): the case, ``title``, the
    measure against the machine as described (``baseline``: what that means for the machine), how
    its rows read, the conventions."""
    return [report["case"] + (f"  ({report['file']})" if report.get("file") else ""), title,
            f"{report['measure']} (rotations in deg); change against the machine as described ({baseline})",
            "a row without + relaxes one part alone; a row '+ part' adds that part to the rows above it, in "
            "this order: " + " + ".join(report["order"]),
            "conventions: " + report["conventions"]]


def deflection_block(rows: list[dict[str, Any]]) -> tuple:
    """The table of the FE deflection of P per variant (full or lower mobility)."""
    return ("table", "FE deflection of P per variant", ["variant", *(f"{q} {SHOWN_UNITS[q]}" for q in NAMES)],
            [[_label(v), *(num(shown(q, v["fem"][q]), ".4e") for q in NAMES)] for v in rows])


def blocks(report: dict[str, Any]) -> list:
    """The spatial assumption report as text and table blocks (compare.outputs.table)."""
    head = report_head(report, f"assumption report over the {report['over']}; bars: {report['bar_model']}",
                       "the two-force legs of the closed form")
    rows = report["variants"]
    change = [[_label(v), *(num(v["change_percent"][q], "+.1f") for q in NAMES),
               "chains" if v["analytic_model"] == CHAINS else "two-force", num(v["fem_vs_analytic"], ".1e"),
               v["fem_solved"]] for v in rows]
    kinds: list[str] = []
    for v in rows:
        kinds += [k for k in _kind_shares(v["energy_shares"]) if k not in kinds]
    shares = [[_label(v)] + [num(100 * s[k], ".1f") if k in (s := _kind_shares(v["energy_shares"])) else "-"
                             for k in kinds] for v in rows]
    notes = ["Relaxed parts (the same at every leg):", *parts_text(report),
             "analytic: the model the FE is compared with (two-force: analytic.spatial.model; chains: the leg-chain "
             "model with the relaxed parts, analytic.spatial.leg_detail); FE-an.: largest relative difference"]
    return [("text", head), deflection_block(rows),
            ("table", "Change against the machine as described (%), and the analytic counterpart",
             ["variant", *(f"{q} %" for q in NAMES), "analytic", "FE-an.", "FE"], change),
            ("table", "Strain-energy shares (%) per variant, summed over the legs", ["variant", *kinds], shares),
            ("text", notes)]


def render_text(report: dict[str, Any]) -> str:
    return render_blocks_text(blocks(report))


def render_markdown(report: dict[str, Any]) -> str:
    return render_blocks_markdown(blocks(report), report["case"])


def render_csv(report: dict[str, Any]) -> str:
    """One row per variant and model: the six components (m, rad) and, for the FE, their change."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["variant", "kind", "relaxed", "model", *(f"{q}_{UNITS[q]}" for q in NAMES),
                     *(f"{q}_change_percent" for q in NAMES)])
    for v in report["variants"]:
        for model in ("fem", "analytic"):
            change = [csv_number(v["change_percent"][q]) if model == "fem" else "" for q in NAMES]
            writer.writerow([v["label"], v["kind"], "+".join(v["relaxed"]), model,
                             *(csv_number(v[model][q]) for q in NAMES), *change])
    return buffer.getvalue()
