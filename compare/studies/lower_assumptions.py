"""The assumption report of a machine of lower mobility (3-PRS, Delta / Orthoglide, Tricept): what
the analytic model's ideal joints and a Delta's rigid cross-bars leave out -- the case's
``detail`` (:mod:`compare.casefiles.lower_detail`) relaxed one at a time and cumulatively, against
the machine as described, in both models.

Each variant gives the six components of P's deflection (dx, dy, dz in m; rx, ry, rz small
rotations about the ground axes, rad, shown in deg) at the pose, or their largest magnitudes over
a trajectory or a map (its reachable points), from the FE model with the detail
(:func:`compare.models.lower_frame.analyze_lower_fem`: bushings, beam cross-bars) and from the
virtual-joint model of the same detailed legs (:mod:`analytic.spatial.lower.detail`; the
baseline's: :func:`analytic.spatial.lower.reduce_machine` of the ideal legs), their gap in the
deflection and in all 36 entries of the compliance.  Its entries and keys are those of
:mod:`compare.studies.spatial_assumptions` (a full-mobility machine's), less the energy shares
(the lower-mobility FE model does not split its energy by part).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from analytic.spatial.lower import reduce_machine
from analytic.spatial.lower.detail import DETAILED

from compare.casefiles.case import Case
from compare.models.machine import machine_of
from compare.outputs.table import num, render_blocks_markdown, render_blocks_text
from compare.studies.difference import relative_displacement_difference
from compare.studies.spatial_assumptions import (NAMES, UNITS, _bushing_text, _label, _matrix, deflection_block,
                                                 report_head)
from compare.studies.spatial_assumptions import render_csv  # the same rows: one per variant and model
from compare.studies.variants import variants

IDEAL = "ideal legs (analytic.spatial.lower.reduce_machine)"
DETAILED_MODEL = "legs with the detail (analytic.spatial.lower.detail)"
DOC = "docs/lower-mobility.md"
"""The page the figure's notes name for the detail block."""


def is_lower(report: dict[str, Any]) -> bool:
    """True for a report of :func:`run_lower_assumptions`."""
    return report.get("study") == "assumptions" and report.get("mobility") == 3


def _analytic(model, config, detail) -> tuple[np.ndarray, str]:
    """(n, 6, 6) the analytic compliance of one variant at P, and which model gave it."""
    from compare.models.lower import SOLVERS

    kind = model.description()["kind"]
    chains = SOLVERS[kind][1](config) if not detail.relaxed else DETAILED[kind](config, detail)
    C = reduce_machine(chains, np.asarray(config.poses, dtype=float)[:, :3], model.length_scale).compliance
    return C, IDEAL if not detail.relaxed else DETAILED_MODEL


def fem_of(model, config, detail, keep: bool = False):
    """The FE model of ``model`` (a LowerMobilityModel) at ``config`` with ``detail`` (its
    bushings; its cross-bars and platform spokes as beams where given)."""
    from compare.models.lower_frame import analyze_lower_fem

    beam = detail.cross_bars is not None
    return analyze_lower_fem(model.model, config, model.case.wrench, elements=model.case.fem.elements_per_bar,
                             cross_bars="beam" if beam else "rigid", cross_section=detail.cross_bars,
                             bushings=detail.bushings or None, platform=detail.platform, keep=keep)


def _measure(model, config, detail) -> dict[str, Any]:
    """Both models' deflection of one variant: at the pose, or the largest |.| over the points."""
    fem = fem_of(model, config, detail)
    C, which = _analytic(model, config, detail)
    ana = C @ np.asarray(model.case.wrench, dtype=float)
    summary = (lambda d: d[0]) if len(config.poses) == 1 else (lambda d: np.abs(d).max(axis=0))
    top = np.abs(C).max(axis=(1, 2))
    return {"fem": dict(zip(NAMES, map(float, summary(fem.displacement)))),
            "analytic": dict(zip(NAMES, map(float, summary(ana)))),
            "analytic_model": which, "analytic_carries": True, "fem_solved": "pose by pose",
            "fem_vs_analytic": float(relative_displacement_difference(ana, fem.displacement,
                                                                      model.length_scale).max()),
            "compliance_fem_vs_analytic": float((np.abs(fem.compliance - C).max(axis=(1, 2)) / top).max())}


def _section(bar) -> dict[str, Any] | None:
    if bar is None:
        return None
    Iy, Iz, J = bar.inertias()
    return {"E": bar.E, "G": bar.G, "area": bar.area.start, "Iy": Iy.start, "Iz": Iz.start, "J": J.start}


def reachable(model, poses: np.ndarray, study_kind: str):
    """The configuration at the points the models can evaluate (a pose: it must be one, else the
    analytic model's PoseError names why)."""
    if study_kind == "pose":
        model.analyze(poses)
    config = model.solve(poses)
    keep = np.array([not why for why in model.reasons(config)])
    if not keep.any():
        raise ValueError("no reachable, non-singular pose to study")
    return model.solve(poses[keep])


def run_lower_assumptions(case: Case) -> dict[str, Any]:
    """The assumption report of a lower-mobility case with a ``detail`` block (docs/lower-mobility.md)."""
    detail, model = case.detail, machine_of(case)
    config = reachable(model, np.asarray(case.study.poses, dtype=float), case.study.kind)
    rows, baseline = [], None
    for v in variants(detail, model.baseline_label):
        m = _measure(model, config, v.detail)
        baseline = baseline or m["fem"]
        m["change_percent"] = {q: 100 * (m["fem"][q] / baseline[q] - 1) if baseline[q] else math.nan for q in NAMES}
        rows.append({"label": v.label, "kind": v.kind, "relaxed": list(v.detail.relaxed), **m})
    return {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "study": "assumptions",
        "dimension": 3,
        "mobility": 3,
        "machine": model.description()["kind"],
        "over": "pose" if case.study.kind == "pose" else f"{case.study.kind}: {case.study.description}",
        "points": int(len(config.poses)),
        "measure": "deflection at the pose" if case.study.kind == "pose"
        else f"largest |deflection| over the {case.study.kind} (reachable points)",
        "conventions": "deflection (dx, dy, dz, rx, ry, rz) of P: m and small rotations about the ground axes "
                       "(rad; deg in the text); wrench (fx, fy, fz, mx, my, mz) at P, ground axes",
        "bar_model": model.bar_model,
        "order": list(detail.relaxed),
        "deflection": list(NAMES),
        "joints": {name: _matrix(getattr(detail, name)) for name in ("revolute", "universal", "spherical")},
        "cross_bars": _section(detail.cross_bars),
        "platform": _section(detail.platform),
        "offsets": None,
        "machine_case": True,
        "variants": rows,
    }


def parts_text(report: dict[str, Any]) -> list[str]:
    """The relaxed parts, one line each (the text report and the figure's notes)."""
    lines = [f"  {joint} joints: a bushing in series, {_bushing_text(K)}"
             for joint, K in report["joints"].items() if K is not None]
    s = report.get("platform")
    if s is not None:
        lines.append(f"  platform: spokes from P, E {s['E']:.3g} Pa, A {s['area']:.3g} m^2, Iy {s['Iy']:.3g}, "
                     f"Iz {s['Iz']:.3g}, J {s['J']:.3g} m^4 (local z the platform's normal)")
    s = report["cross_bars"]
    if s is not None:
        lines.append(f"  cross-bars: beams E {s['E']:.3g} Pa, A {s['area']:.3g} m^2, Iy {s['Iy']:.3g}, "
                     f"Iz {s['Iz']:.3g}, J {s['J']:.3g} m^4 (each half a cantilever from its midpoint)")
    return lines


def blocks(report: dict[str, Any]) -> list:
    """The report as text and table blocks (compare.outputs.table)."""
    head = report_head(report, f"assumption report of a {report['machine']} over the {report['over']}",
                       "ideal joints, rigid cross-bars and platform")
    rows = report["variants"]
    change = [[_label(v), *(num(v["change_percent"][q], "+.1f") for q in NAMES),
               "detailed" if v["analytic_model"] == DETAILED_MODEL else "ideal", num(v["fem_vs_analytic"], ".1e"),
               num(v["compliance_fem_vs_analytic"], ".1e")] for v in rows]
    notes = ["Relaxed parts (the same at every leg):", *parts_text(report),
             "analytic: the virtual-joint model the FE is compared with (ideal: the legs as described; detailed: "
             "with the relaxed parts, analytic.spatial.lower.detail); FE-an.: largest relative difference of the "
             "deflection; C FE-an.: of the 6x6 compliance's 36 entries (per point, over its largest entry)"]
    return [("text", head), deflection_block(rows),
            ("table", "Change against the machine as described (%), and the analytic counterpart",
             ["variant", *(f"{q} %" for q in NAMES), "analytic", "FE-an.", "C FE-an."], change),
            ("text", notes)]


def render_text(report: dict[str, Any]) -> str:
    return render_blocks_text(blocks(report))


def render_markdown(report: dict[str, Any]) -> str:
    return render_blocks_markdown(blocks(report), report["case"])


__all__ = ["fem_of", "is_lower", "parts_text", "reachable", "render_csv", "render_markdown", "render_text",
           "run_lower_assumptions"]
