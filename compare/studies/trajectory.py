"""Trajectory studies (the paper's Examples 2-4): per-point table, summary, plots, VTK series."""
from __future__ import annotations

import csv
import io
import math
from typing import Any

import numpy as np

from compare.casefiles.case import reference_mismatch
from compare.studies import indices as stiffness_indices
from compare.models.machine import machine_of
from compare.studies.dynamics import mode_lines
from compare.studies.loaded_maps import loaded_blocks
from compare.studies.difference import study_differences, study_max_difference, verdict
from compare.outputs.figures import pyplot, save
from compare.studies.sweep import SweepResult
from compare.studies import small_displacement, spatial_trajectory
from compare.outputs.table import (QUANTITIES, UNITS_SHOWN, csv_number, num, render_blocks_markdown, render_blocks_text, shown,
                    wrench_text)

def _largest(values: np.ndarray) -> float:
    """max |value| (NaN for none)."""
    values = values[np.isfinite(values)]
    return float(np.abs(values).max()) if values.size else math.nan


def _range(values: np.ndarray) -> list[float]:
    values = values[np.isfinite(values)]
    return [float(values.min()), float(values.max())] if values.size else [math.nan, math.nan]


def summary(result: SweepResult) -> dict[str, Any]:
    """The JSON summary of a trajectory (docs/reading-results.md)."""
    if result.case.spatial:  # a spatial machine's study: its own module
        return spatial_trajectory.summary(result)
    case, study = result.case, result.case.study
    series = {"analytic": result.analytic.displacement}
    if result.fem is not None:
        series["fem"] = result.fem.displacement
    qs = QUANTITIES[:machine_of(case).n_dof]  # dy, dz for a point platform
    maxima = {name: {q: _largest(d[:, k]) for k, q in enumerate(qs)} for name, d in series.items()}
    ranges = {name: {q: _range(d[:, k]) for k, q in enumerate(qs)} for name, d in series.items()}
    out: dict[str, Any] = {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "study": study.kind,
        "description": study.description,
        "wrench": dict(zip(("fy", "fz", "mx"), map(float, case.wrench))),
        "bar_model": machine_of(case).bar_model,
        "points": int(len(result.poses)),
        "valid": int(result.valid.sum()),
        "invalid": [
            {"index": int(i), "pose": dict(zip(("y", "z", "phi")[:len(qs)], map(float, result.poses[i]))),
             "reason": result.reasons[i]}
            for i in np.flatnonzero(~result.valid)
        ],
        "maxima": maxima,
        "ranges": ranges,
    }
    if result.fem is not None and result.valid.any():
        out["max_difference"] = study_max_difference(result, qs)
    out["small_displacement"] = small_displacement.study_entry(result)
    out["spec"] = stiffness_indices.spec_dict(case)
    out["indices"] = stiffness_indices.global_indices(result)
    out["reference"] = case.reference
    out["reference_mismatch"] = reference_mismatch(case)
    return out


def blocks(summary_: dict[str, Any]) -> list:
    """The trajectory summary as text and table blocks (compare.outputs.table): the answer first."""
    if summary_.get("dof") == 6:  # a spatial machine's study: its own module
        return spatial_trajectory.blocks(summary_)
    head = [summary_["case"] + (f"  ({summary_['file']})" if summary_.get("file") else "")]
    qs = tuple(summary_["maxima"]["analytic"])  # dy, dz, dphi -- dy, dz for a point platform
    head.append(verdict(f"{summary_['valid']} of {summary_['points']} points valid", summary_.get("max_difference"),
                        "along the path", qs, "joint forces"))
    if summary_.get("small_displacement") and not summary_["small_displacement"]["ok"]:
        head.append(small_displacement.line(summary_["small_displacement"], summary_["valid"]))
    paper = summary_["reference"].get("maxima", {})
    ratios = [summary_["maxima"]["analytic"][q] / abs(paper[q]) for q in qs if paper.get(q)]
    ratios = [r for r in ratios if math.isfinite(r)]
    if ratios:
        head.append(f"Largest |deflection| over the paper's printed maximum: {min(ratios):.2f} to {max(ratios):.2f} "
                    f"(analytic; bars: {summary_['bar_model']}).")
    if summary_.get("reference_mismatch"):
        head.append(f"The paper's maxima belong to another {summary_['reference_mismatch']}: shown, not compared.")
    w = summary_["wrench"]
    moment = f", mx = {w['mx']:g} N m" if "mx" in w else ""
    lines = [f"trajectory: {summary_['description']}",
             f"wrench: fy = {w['fy']:g} N, fz = {w['fz']:g} N{moment}; bars: {summary_['bar_model']}"]
    for bad in summary_["invalid"][:10]:
        p = bad["pose"]
        lines.append(f"  point {bad['index']} (y = {p['y']:.4g} m, z = {p['z']:.4g} m): {bad['reason']}")
    if len(summary_["invalid"]) > 10:
        lines.append(f"  ... and {len(summary_['invalid']) - 10} more invalid points")
    header = ["largest |deflection|", *summary_["maxima"]]
    compare = paper and not summary_.get("reference_mismatch")
    if paper:
        header += ["paper"] + (["analytic / |paper|"] if compare else [])
    rows = []
    for q in qs:
        row = [f"{q} ({UNITS_SHOWN[q]})"] + [num(shown(q, m[q]), ".4e") for m in summary_["maxima"].values()]
        if paper:
            ref = paper.get(q)
            row.append(num(None if ref is None else shown(q, ref), ".4e"))
            if compare:
                row.append(num(summary_["maxima"]["analytic"][q] / abs(ref) if ref else math.nan, ".3f"))
        rows.append(row)
    out = [("text", head), ("text", lines), ("table", "", header, rows)]
    if summary_.get("modes"):
        out.append(("text", mode_lines(summary_["modes"])))
    if summary_.get("indices"):
        out.append(("table", f"Global stiffness indices over the {summary_['valid']} valid points, analytic model "
                             f"(FE rel.:\nthe largest |FE - analytic| of mean, min, max over the index's largest "
                             f"value)\n{stiffness_indices.spec_line(summary_['spec'])}",
                    *stiffness_indices.global_rows(summary_["indices"])))
    return out + loaded_blocks(summary_)  # --loaded: none without it


def render_text(summary_: dict[str, Any]) -> str:
    """The human-readable trajectory summary."""
    return render_blocks_text(blocks(summary_))


def render_markdown(summary_: dict[str, Any]) -> str:
    """The trajectory summary as GitHub-flavoured Markdown."""
    return render_blocks_markdown(blocks(summary_), summary_["case"])


def points_csv(result: SweepResult) -> str:
    """One row per trajectory point, SI units (phi and dphi in rad, phi also in deg)."""
    if result.case.spatial:  # a spatial machine's study: its own module
        return spatial_trajectory.points_csv(result)
    study = result.case.study
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    point = machine_of(result.case).n_dof == 2  # a point platform: no phi, no dphi columns
    header = ["index", study.parameter_label, "y_m", "z_m", *([] if point else ["phi_rad", "phi_deg"]), "status",
              "cond_A", "dy_analytic_m", "dz_analytic_m", *([] if point else ["dphi_analytic_rad"]),
              *(f"{f}_N" for f in result.case.force_names)]
    if result.fem is not None:
        header += ["dy_fem_m", "dz_fem_m", *([] if point else ["dphi_fem_rad"]), "fem_vs_analytic_relative"]
    header.append("small_displacement_ok")
    small = small_displacement.sweep_flags(result)
    names, columns = stiffness_indices.csv_columns(stiffness_indices.sweep_local(result))
    writer.writerow(header + names)
    d_an = result.full(result.analytic.displacement)
    forces = result.full(result.analytic.joint_forces)
    d_fe = result.full(result.fem.displacement) if result.fem is not None else None
    if d_fe is not None:
        gap = result.full(study_differences(result.analytic, result.fem, machine_of(result.case).length_scale)
                          ["worst"])
    for i, pose in enumerate(result.poses):
        status = "ok" if result.valid[i] else result.reasons[i]
        angles = [] if point else [*map(csv_number, pose[2:]), csv_number(math.degrees(pose[2]))]
        row = [i, csv_number(study.parameter[i]), *map(csv_number, pose[:2]), *angles, status,
               csv_number(result.condition[i]), *map(csv_number, d_an[i]), *map(csv_number, forces[i])]
        if d_fe is not None:
            row += list(map(csv_number, d_fe[i])) + [csv_number(gap[i])]
        row.append("" if np.isnan(small[i]) else int(small[i]))
        writer.writerow(row + [csv_number(v[i]) for v in columns])
    return buffer.getvalue()


SHOWN_SI = {"dy": (1e6, "um"), "dz": (1e6, "um"), "dphi": (1e6, "urad")}
"""Deflections on the figures: micrometres and microradians."""


def _title(result: SweepResult) -> str:
    W = result.case.wrench
    return f"{result.case.name}\nW = {wrench_text(W)} at P; bars: {machine_of(result.case).bar_model}"


def figure_path(result: SweepResult, scale: float | None = None):
    """Desired vs deformed path, the difference magnified (the paper's Figures 12, 14, 16):
    (figure, magnification).  By default the largest deflection is drawn at ~8 % of the path."""
    if result.case.spatial:  # a spatial machine's study: its own module
        return spatial_trajectory.figure_path(result, scale)
    from compare.outputs.machine_figure import auto_scale, scale_text

    plt = pyplot()
    poses = result.poses
    d_an = result.full(result.analytic.displacement)
    span = float(np.ptp(poses[:, :2], axis=0).max()) or 1.0
    if scale is None:
        scale = auto_scale(np.hypot(d_an[:, 0], d_an[:, 1]), span)
    fig, ax = plt.subplots(figsize=(7, 7), dpi=120, layout="constrained")
    closed = result.case.study.parameter_label.startswith("angle")
    loop = (lambda a: np.vstack([a, a[:1]])) if closed else (lambda a: a)
    ax.plot(*loop(poses[:, :2]).T, "k-", lw=1.2, label="desired (rigid machine)")
    ax.plot(*loop(poses[:, :2] + scale * d_an[:, :2]).T, "-", color="tab:blue", lw=2,
            label="deformed, analytic (Castigliano)")
    if result.fem is not None:
        d_fe = result.full(result.fem.displacement)
        ax.plot(*(poses[:, :2] + scale * d_fe[:, :2]).T, "o", mfc="none", color="tab:orange", ms=5,
                label="deformed, FE")
    else:
        ax.plot([], [], "o", mfc="none", color="tab:orange", label="deformed, FE: not computed")
    bad = ~result.valid
    if np.any(bad):
        ax.plot(*poses[bad, :2].T, "rx", ms=8, label=f"invalid ({bad.sum()}: unreachable or singular), not drawn")
    large = small_displacement.sweep_flags(result) == 0.0
    if np.any(large):
        ax.plot(*poses[large, :2].T, "D", mfc="none", color="tab:red", ms=9,
                label=f"beyond small displacements ({large.sum()})")
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    fig.legend(loc="outside lower center", ncol=3, fontsize=8, frameon=False)
    peak = float(np.nanmax(np.hypot(d_an[:, 0], d_an[:, 1]))) if np.any(result.valid) else math.nan
    ax.set_title(f"{_title(result)}\ndeformed - desired {scale_text(scale)} (largest deflection "
                 f"{peak * 1e6:.3g} um drawn as {100 * peak * scale / span:.0f} % of the path)", fontsize=9)
    return fig, scale


def plot_path(path, result: SweepResult, scale: float | None, fmt: str):
    fig, scale = figure_path(result, scale)
    return save(fig, path, fmt), scale


def figure_deflections(result: SweepResult):
    """dy, dz (um) and dphi (urad) along the path, both models overlaid, the paper's printed
    maximum as printed (the paper's Figures 13, 15, 17)."""
    if result.case.spatial:  # a spatial machine's study: its own module
        return spatial_trajectory.figure_deflections(result)
    plt = pyplot()
    study = result.case.study
    x = study.parameter
    d_an = result.full(result.analytic.displacement)
    d_fe = result.full(result.fem.displacement) if result.fem is not None else None
    paper = result.case.reference.get("maxima", {})
    qs = QUANTITIES[:machine_of(result.case).n_dof]  # dy, dz for a point platform
    fig, axes = plt.subplots(len(qs), 1, figsize=(7, 2.8 * len(qs) - 0.2), dpi=120, sharex=True, layout="constrained")
    large = small_displacement.sweep_flags(result) == 0.0
    notes = []
    for k, (ax, q) in enumerate(zip(axes, qs)):
        factor, unit = SHOWN_SI[q]
        ax.plot(x, factor * d_an[:, k], "-", color="tab:blue", lw=2, label="analytic (Castigliano)" if k == 0 else None)
        if d_fe is not None:
            ax.plot(x, factor * d_fe[:, k], "o", mfc="none", color="tab:orange", ms=4, label="FE" if k == 0 else None)
        elif k == 0:
            ax.plot([], [], "o", mfc="none", color="tab:orange", label="FE: not computed")
        _shade(ax, x, ~result.valid, dict(color="0.5", alpha=0.3, lw=0),
               f"invalid ({(~result.valid).sum()}: unreachable or singular), no value" if k == 0 else None)
        _shade(ax, x, large,
               dict(facecolor="none", edgecolor="tab:red", hatch="xx", lw=0),
               "beyond small displacements" if k == 0 else None)
        if q in paper:
            ax.axhline(factor * paper[q], color="k", ls="--", lw=1,
                       label="the paper's printed maximum" if not notes else None)
            notes.append(q)
            if _opposite_sign(paper[q], d_an[:, k]):
                ax.set_title("the paper prints this maximum with the opposite sign (its moment arms, Eq. 6b/7c-e; "
                             "docs/verification.md)", fontsize=7, loc="right")
        ax.set_ylabel(f"{q} ({unit})")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(study.parameter_label)
    axes[0].set_title(_title(result), fontsize=10)
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=8, frameon=False)
    return fig


def _shade(ax, x: np.ndarray, mask: np.ndarray, style: dict, label: str | None) -> None:
    """Shade the stretches of the curve parameter ``x`` (n,) where ``mask`` (n,) holds: each
    point's cell reaches half-way to its neighbours, so a lone point is a visible band."""
    if not np.any(mask):
        return
    x = np.asarray(x, dtype=float)
    mid = 0.5 * (x[1:] + x[:-1])
    step = np.diff(x)
    lo = np.concatenate([[x[0] - 0.5 * step[0]], mid]) if len(x) > 1 else x - 0.5
    hi = np.concatenate([mid, [x[-1] + 0.5 * step[-1]]]) if len(x) > 1 else x + 0.5
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    for n, (first, last) in enumerate(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1)):
        ax.axvspan(lo[first], hi[last], zorder=0, label=label if n == 0 else None, **style)


def _opposite_sign(printed: float, values) -> bool:
    """True where our extreme on the printed value's side is small against the other side's:
    the paper's sign convention differs from ours."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if not values.size or printed == 0:
        return False
    same, other = (values.max(), -values.min()) if printed > 0 else (-values.min(), values.max())
    return bool(same < 0.5 * other)


def plot_deflections(path, result: SweepResult, fmt: str):
    return save(figure_deflections(result), path, fmt)
