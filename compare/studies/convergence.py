"""Mesh convergence of the FE model: the deflection against elements per bar (and per member of
the detailed model), for the exact and the stepped taper, with the observed order of the error."""
from __future__ import annotations

import csv
import io
import math
from typing import Any

import numpy as np

from compare.models.machine import machine_of
from compare.casefiles.case import Case, FemOptions
from compare.studies.difference import displacement_scales
from compare.casefiles.errors import CaseError
from compare.outputs.figures import pyplot, save
from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES, ROTATIONS
from compare.outputs.table import (ANGLES, UNITS_SHOWN, csv_number, num, render_blocks_markdown, render_blocks_text,
                                   shown)

MESHES = (1, 2, 4, 8, 16, 32, 64)

ERROR_METRIC = ("error = the largest of |dy - dy_ref| / s_t, |dz - dz_ref| / s_t, |dphi - dphi_ref| / s_r, "
                "with s_t = |(dy_ref, dz_ref)| (m) and s_r = max(|dphi_ref|, s_t / L) (rad), L the platform size; "
                "largest %: the largest plain |x / x_ref - 1| of dy, dz, dphi (in %, over the non-zero ones)")
"""What the ``error`` and ``largest_percent`` columns (and JSON keys) are."""
SPATIAL_ERROR_METRIC = ("error = the largest of |d_i - d_i,ref| / s_t over dx, dy, dz and |r_i - r_i,ref| / s_r over "
                        "rx, ry, rz, with s_t = |(dx, dy, dz)_ref| (m) and s_r = max(|(rx, ry, rz)_ref|, s_t / L) "
                        "(rad), L the platform size; largest %: the largest plain |x / x_ref - 1| of the six (in %, "
                        "over the non-zero ones)")
"""The same for a spatial machine's six deflection components."""


def mesh_error(reference, d, length: float) -> tuple[float, list[float | None]]:
    """The convergence error of one deflection ``d`` (3,) against ``reference`` (3,) (m, m, rad).

    Returns ``(error, components)``: ``error`` divides each |d - reference| by the reference's
    own scale (:func:`compare.studies.difference.displacement_scales`: s_t = |(dy, dz)| for dy and dz,
    s_r = max(|dphi|, s_t / ``length``) for dphi), so a component that is zero by symmetry does
    not divide rounding by zero; ``components``: the plain |d_i / reference_i - 1|, None where
    reference_i is 0.

    >>> error, plain = mesh_error([3e-6, 4e-6, 2e-6], [3.3e-6, 4e-6, 2.2e-6], 1.0)  # max(0.3/5, 0, 0.2/5)
    >>> f"{error:.3g}", [f"{c:.3g}" for c in plain]
    ('0.06', ['0.1', '0', '0.1'])
    """
    reference, d = np.asarray(reference, dtype=float), np.asarray(d, dtype=float)
    scales = displacement_scales(reference, length)
    delta = np.abs(d - reference)
    with np.errstate(divide="ignore", invalid="ignore"):
        scaled = np.where(scales > 0, delta / np.where(scales > 0, scales, 1.0), np.where(delta == 0, 0.0, np.inf))
    components = [None if r == 0 else float(abs(x / r - 1.0)) for x, r in zip(d, reference)]
    return float(scaled.max()), components


def run_convergence(case: Case, meshes=MESHES) -> dict[str, Any]:
    """Errors against the exact-taper result on the finest mesh (the exact element does not need
    one: for it the table shows rounding), at the case's pose, or at the first valid point of its
    trajectory or grid (the report says which)."""
    if not np.any(case.wrench):
        raise CaseError("wrench: the convergence study compares deflections, so it needs a non-zero wrench")
    machine = machine_of(case)
    if not machine.has_beams and case.detail is None:
        raise CaseError("--convergence: this machine's FE model has no beams (its legs are springs and rigid links), "
                        "so there is no mesh to converge")
    _, condition, _ = machine_of(case).conditions(case.study.poses)
    valid = np.flatnonzero(condition <= case.max_condition)
    if case.study.kind != "pose" and valid.size == 0:
        raise CaseError(f"{case.study.kind}: no point is reachable and non-singular, so there is no pose to "
                        "study the mesh convergence at", case.study.kind)
    first = int(valid[0]) if valid.size else 0
    # the analytic model's configuration (it raises, naming the leg or cond(A), for a pose case
    # out of reach or singular)
    config = machine_of(case).analyze(case.study.poses[first:first + 1]).config
    variants = [(machine.baseline_label, None)]
    if case.detail is not None:
        variants.append((case.detail.describe(), case.detail))
    series = []
    for label, detail in variants:
        reference = machine_of(case).fem_batch(config, FemOptions(meshes[-1], "exact", meshes[-1]),
                                     detail=detail).displacement[0]
        length = machine_of(case).length_scale
        scales = displacement_scales(reference, length).tolist()  # s_t per translation, s_r per rotation
        turns = ROTATIONS[len(scales)]
        s_t, s_r = scales[0], (scales[turns[0]] if turns else None)
        for taper in ("stepped", "exact"):
            rows = []
            for n in meshes:
                d = machine_of(case).fem_batch(config, FemOptions(n, taper, n), detail=detail).displacement[0]
                error, components = mesh_error(reference, d, length)
                plain = [c for c in components if c is not None]
                rows.append({"elements": n, **dict(zip(DEFLECTION_NAMES[len(d)], map(float, d))), "error": error,
                             "relative_components": components,
                             "largest_percent": 100.0 * max(plain) if plain else None})
            for prev, row in zip(rows, rows[1:]):
                resolved = row["error"] > 1e-12 and prev["error"] > 1e-12  # above rounding
                row["order"] = math.log2(prev["error"] / row["error"]) if resolved else math.nan
            orders = [r["order"] for r in rows[-3:] if np.isfinite(r.get("order", math.nan))]
            series.append({"model": label, "taper": taper, "rows": rows,
                           "scales": {"translation_m": s_t, "rotation_rad": s_r, "length_m": length},
                           "observed_order": float(np.mean(orders)) if orders and rows[-1]["error"] > 1e-12 else None})
    n_dof = machine_of(case).n_dof
    return {"case": case.name, "pose": dict(zip(POSE_NAMES[n_dof], map(float, config.poses[0]))),
            "point": None if case.study.kind == "pose" else first,
            "reference": f"exact taper, {meshes[-1]} elements per bar and per member",
            "error_metric": SPATIAL_ERROR_METRIC if n_dof == 6 else ERROR_METRIC, "series": series}


def _quantities(study: dict[str, Any]) -> tuple[str, ...]:
    """The deflection components of a convergence study: dy, dz, dphi (a point platform: dy, dz;
    a spatial machine: dx, dy, dz, rx, ry, rz)."""
    return DEFLECTION_NAMES[len(study["pose"])]


def blocks(study: dict[str, Any]) -> list:
    """The convergence study as text and table blocks (compare.outputs.table)."""
    from compare.studies.report import pose_text

    p = study["pose"]
    qs = _quantities(study)
    at = f"at {pose_text(p)}" + (
        f" (point {study['point']} of the study, its first valid one)" if study.get("point") is not None else "")
    out = [("text", [f"{study['case']}: mesh convergence of the FE deflection against the {study['reference']} "
                     "(the ref)", at, study.get("error_metric", ERROR_METRIC)])]
    for s in study["series"]:
        order = "mesh-independent (rounding)" if s["observed_order"] is None else f"observed order {s['observed_order']:.2f}"
        digits = ".4e" if len(qs) == 6 else ".6e"  # six components in 100 columns
        rows = [[str(r["elements"]), *(num(shown(q, r[q]), digits) for q in qs),
                 num(r["error"], ".2e"), num(r.get("largest_percent"), ".3g"), num(r.get("order"), ".2f")]
                for r in s["rows"]]
        sc = s.get("scales")
        rotation = "" if not sc or sc.get("rotation_rad") is None else f", s_r = {sc['rotation_rad']:.4e} rad"
        scales = "" if not sc else (f"\n  s_t = {sc['translation_m']:.4e} m{rotation} "
                                    f"(L = {sc['length_m']:g} m)")
        out.append(("table", f"{s['model']}, {s['taper']} taper: {order}{scales}",
                    ["mesh" if len(qs) == 6 else "elements", *(f"{q} ({UNITS_SHOWN[q]})" for q in qs)]
                    + ["error", "largest %", "order"],
                    rows))
    return out


def render_text(study: dict[str, Any]) -> str:
    return render_blocks_text(blocks(study))


def render_markdown(study: dict[str, Any]) -> str:
    return render_blocks_markdown(blocks(study), f"{study['case']}: mesh convergence")


def render_csv(study: dict[str, Any]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    qs = _quantities(study)
    writer.writerow(["model", "taper", "elements", *(f"{q}_{'rad' if q in ANGLES else 'm'}" for q in qs), "error",
                     "order", "largest_percent"])
    for s in study["series"]:
        for r in s["rows"]:
            writer.writerow([s["model"], s["taper"], r["elements"], *(csv_number(r[q]) for q in qs),
                             csv_number(r["error"]), csv_number(r.get("order")), csv_number(r.get("largest_percent"))])
    return buffer.getvalue()


def figure_convergence(study: dict[str, Any]):
    """Log-log error against elements per bar; the exact element's curve sits at rounding and
    has no point at the reference mesh (its error there is zero by definition)."""
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(7.5, 6.4), dpi=120, layout="constrained")
    floor = None
    for s in study["series"]:
        rows = [r for r in s["rows"] if r["error"] > 0]  # the reference mesh itself has no error
        n = np.array([r["elements"] for r in rows])
        e = np.array([r["error"] for r in rows])
        label = f"{s['model']}, {s['taper']}"
        if s["observed_order"] is not None:
            label += f" (order {s['observed_order']:.2f})"
        else:
            label += " (exact element: rounding only)"
            floor = e.max() if e.size else floor
        ax.loglog(n, e, "o-" if s["taper"] == "stepped" else "s--", label=label)
    n = np.array(MESHES, dtype=float)
    first = study["series"][0]["rows"][0]["error"]
    ax.loglog(n, first * n**-2.0, "k:", lw=1, label="slope -2")
    ax.set_xlabel("elements per bar and per member")
    if len(study["pose"]) == 6:
        ax.set_ylabel("error: the largest |x - x_ref| / scale of dx ... rz\n(scale: s_t = |(dx, dy, dz)_ref| for the "
                      "translations; s_r = max(|(rx, ry, rz)_ref|, s_t / L) for the rotations)", fontsize=8)
    else:
        ax.set_ylabel("error: the largest |x - x_ref| / scale of dy, dz, dphi\n(scale: s_t = |(dy, dz)_ref| for dy, dz; "
                      "s_r = max(|dphi_ref|, s_t / L) for dphi)", fontsize=8)
    ax.set_title(f"Mesh convergence of the FE deflection: {study['case']}\nagainst the {study['reference']}", fontsize=9)
    if floor is not None:
        ax.annotate("the exact tapered element is mesh-independent: its curve is rounding, and it stops\n"
                    "before the reference mesh, where its error is zero by definition", (0.03, 0.35),
                    xycoords="axes fraction", fontsize=7, color="0.3")
    ax.grid(alpha=0.3, which="both")
    fig.legend(fontsize=7, loc="outside lower center", ncol=1, frameon=False)
    return fig


def plot_convergence(path, study: dict[str, Any], fmt: str = "png"):
    return save(figure_convergence(study), path, fmt)
