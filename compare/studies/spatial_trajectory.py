"""A spatial machine's trajectory study: the summary (JSON and text), the per-point CSV and the
figures (the path in 3D, desired and deformed; the six deflections, cond(A) and the serial margin
along it), on a :class:`~compare.studies.sweep.SweepResult` of poses (n, 6)."""
from __future__ import annotations

import csv
import io
import math
from typing import Any

import numpy as np

from compare.outputs.figures import auto_scale, pyplot, save, scale_text
from compare.outputs.table import csv_number, num, render_blocks_markdown, render_blocks_text, shown
from compare.studies import indices as stiffness_indices
from compare.studies import small_displacement
from compare.studies.difference import verdict
from compare.studies.dynamics import mode_lines
from compare.studies.loaded_maps import loaded_blocks
from compare.studies.spatial_points import (CONVENTIONS, QS, SI_UNITS, deflections, model_summary,
                                            point_fields, pose_columns, pose_row, with_index_columns)
from compare.studies.sweep import SweepResult

SHOWN_UNITS = {q: "deg" if u == "rad" else u for q, u in SI_UNITS.items()}
"""The text report's units: rotations in deg."""


def summary(result: SweepResult) -> dict[str, Any]:
    """The JSON summary of a spatial trajectory (:func:`compare.studies.spatial_points.model_summary`)."""
    return model_summary(result)


def _pose_text(pose: dict[str, float]) -> str:
    return (f"x = {pose['x']:.4g}, y = {pose['y']:.4g}, z = {pose['z']:.4g} m, rx = {pose['rx_deg']:.4g}, "
            f"ry = {pose['ry_deg']:.4g}, rz = {pose['rz_deg']:.4g} deg")


def head_lines(s: dict[str, Any], where: str) -> list[str]:
    """The answer first: the verdict FE = analytic ``where`` (along the path, over the map), counts."""
    head = [s["case"] + (f"  ({s['file']})" if s.get("file") else "")]
    head.append(verdict(f"{s['valid']} of {s['points']} points valid ({s['reachable']} reachable)",
                        s.get("max_difference"), where, QS, "leg forces"))
    if s.get("small_displacement") and not s["small_displacement"]["ok"]:
        head.append(small_displacement.line(s["small_displacement"], s["valid"]))
    return head


def detail_lines(s: dict[str, Any]) -> list[str]:
    """The study, the wrench, the conventions, cond(A) and the serial margin, the invalid points."""
    w = s["wrench"]
    lines = [f"{s['study']}: {s['description']}",
             f"wrench: fx = {w['fx']:g}, fy = {w['fy']:g}, fz = {w['fz']:g} N, mx = {w['mx']:g}, my = {w['my']:g}, "
             f"mz = {w['mz']:g} N m at P; bars: {s['bar_model']}",
             f"conventions: {CONVENTIONS}"]
    for key, label, spec in (("largest_condition", "largest cond(A)", ".4g"),
                             ("smallest_serial_margin_deg", "smallest angle of a leg from its serial singularity",
                              ".4g")):
        item = s.get(key)
        if item:
            unit = " deg" if key.endswith("_deg") else ""
            lines.append(f"{label}: {num(item['value'], spec)}{unit} at point {item['index']} "
                         f"({_pose_text(item['pose'])})")
    for bad in s["invalid"][:10]:
        lines.append(f"  point {bad['index']} ({_pose_text(bad['pose'])}): {bad['reason']}")
    if len(s["invalid"]) > 10:
        lines.append(f"  ... and {len(s['invalid']) - 10} more invalid points")
    return lines


def maxima_table(s: dict[str, Any]) -> tuple:
    """The table of the largest |deflection| per component and model (rotations in deg)."""
    header = ["largest |deflection|", *s["maxima"]]
    if "max_difference" in s:
        header.append("largest |FE - analytic|")
    rows = []
    for q in QS:
        row = [f"{q} ({SHOWN_UNITS[q]})"] + [num(shown(q, m[q]), ".4e") for m in s["maxima"].values()]
        if "max_difference" in s:
            row.append(num(shown(q, s["max_difference"]["absolute"][q]), ".3e"))
        rows.append(row)
    return ("table", "", header, rows)


def mode_blocks(s: dict[str, Any]) -> list:
    """The lowest natural frequencies (``--modes``), where the study has them."""
    return [("text", mode_lines(s["modes"]))] if s.get("modes") else []


def index_blocks(s: dict[str, Any]) -> list:
    """The global stiffness indices' table (none where no point is valid), each extreme's point by
    the map's axes, or along a path by x, y, z and the rotations that differ between the extremes."""
    if not s.get("indices"):
        return []
    if "grid" in s:
        shown = tuple(s["grid"]["axes"])
    else:
        ats = np.array([e["at"] for e in s["indices"].values() if isinstance(e, dict) and e.get("at")])
        shown = ("x", "y", "z", *(n for k, n in enumerate(("rx", "ry", "rz"), 3) if len(ats) and np.ptp(ats[:, k]) > 0))
    return [("table", f"Global stiffness indices over the {s['valid']} valid points, analytic model, rotations in "
                      f"deg\n(FE rel.: the largest |FE - analytic| of mean, min, max over the index's largest "
                      f"value)\n{stiffness_indices.spec_line(s['spec'])}",
             *stiffness_indices.spatial_global_rows(s["indices"])),
            ("table", "Where the extremes lie (analytic model; the whole pose of each in the JSON)",
             *stiffness_indices.spatial_extreme_rows(s["indices"], shown))]


def blocks(s: dict[str, Any]) -> list:
    """The summary as text and table blocks (compare.outputs.table)."""
    return [("text", head_lines(s, "along the path")), ("text", detail_lines(s)), maxima_table(s), *mode_blocks(s),
            *index_blocks(s), *loaded_blocks(s)]


def render_text(s: dict[str, Any]) -> str:
    return render_blocks_text(blocks(s))


def render_markdown(s: dict[str, Any]) -> str:
    return render_blocks_markdown(blocks(s), s["case"])


def points_csv(result: SweepResult) -> str:
    """One row per point, SI units (angles also in deg): index, the path parameter, the pose,
    status, then :func:`compare.studies.spatial_points.point_fields`."""
    study = result.case.study
    fields = with_index_columns(result, point_fields(result))
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["index", study.parameter_label, *pose_columns(), "status", *fields])
    table = np.column_stack(list(fields.values()))
    for i, pose in enumerate(result.poses):
        status = "ok" if result.valid[i] else result.reasons[i]
        writer.writerow([i, csv_number(study.parameter[i]), *map(csv_number, pose_row(pose)), status,
                         *map(csv_number, table[i])])
    return buffer.getvalue()


def _title(result: SweepResult) -> str:
    w = result.case.wrench
    return (f"{result.case.name}\nW = ({', '.join(f'{v:g}' for v in w[:3])}) N, ({', '.join(f'{v:g}' for v in w[3:])})"
            f" N m at P")


def figure_path(result: SweepResult, scale: float | None = None):
    """The path of P in 3D: desired, deformed by the analytic model (line) and the FE (circles),
    the deflection magnified; invalid points marked: (figure, magnification)."""
    plt = pyplot()
    xyz = result.poses[:, :3]
    d_an = deflections(result)[:, :3]
    span = float(np.ptp(xyz, axis=0).max()) or 1.0
    if scale is None:
        scale = auto_scale(np.linalg.norm(d_an, axis=1), span)
    fig = plt.figure(figsize=(7.5, 7), dpi=120, layout="constrained")
    ax = fig.add_subplot(projection="3d")
    closed = result.case.study.parameter_label.startswith("angle on the circle")
    loop = (lambda a: np.vstack([a, a[:1]])) if closed else (lambda a: a)
    ax.plot(*loop(xyz).T, "k-", lw=1.2, label="desired (rigid machine)")
    ax.plot(*loop(xyz + scale * d_an).T, "-", color="tab:blue", lw=2, label="deformed, analytic")
    if result.fem is not None:
        ax.plot(*(xyz + scale * deflections(result, "fem")[:, :3]).T, "o", mfc="none", color="tab:orange", ms=5,
                label="deformed, FE")
    bad = ~result.valid
    if bad.any():
        ax.plot(*xyz[bad].T, "rx", ms=8, label=f"invalid ({bad.sum()}: unreachable or singular), not drawn")
    ax.plot(*xyz[:1].T, "k^", ms=7, label="start")
    for axis, name in zip("xyz", "xyz"):
        getattr(ax, f"set_{axis}label")(f"{name} (m)")
    ax.set_box_aspect(np.maximum(np.ptp(xyz, axis=0), 0.05 * span))
    ax.legend(loc="upper left", fontsize=8, frameon=False)
    peak = float(np.nanmax(np.linalg.norm(d_an, axis=1))) if result.valid.any() else math.nan
    ax.set_title(f"{_title(result)}\ndeformed - desired {scale_text(scale)} (largest |(dx, dy, dz)| "
                 f"{peak * 1e6:.3g} um)",
                 fontsize=9)
    return fig, scale


def plot_path(path, result: SweepResult, scale: float | None, fmt: str):
    fig, scale = figure_path(result, scale)
    return save(fig, path, fmt), scale


def figure_deflections(result: SweepResult):
    """dx, dy, dz (um) and rx, ry, rz (deg) along the path, both models overlaid; cond(A) and the
    smallest serial margin (deg) below."""
    plt = pyplot()
    study = result.case.study
    x = study.parameter
    fields = point_fields(result)
    d_an = deflections(result)
    d_fe = deflections(result, "fem") if result.fem is not None else None
    fig, axes = plt.subplots(4, 2, figsize=(11, 10), dpi=110, sharex=True, layout="constrained")
    for k, (ax, q) in enumerate(zip(_panel_order(axes), QS)):
        factor, unit = (1e6, "um") if SI_UNITS[q] == "m" else (math.degrees(1.0), "deg")
        ax.plot(x, factor * d_an[:, k], "-", color="tab:blue", lw=2, label="analytic" if k == 0 else None)
        if d_fe is not None:
            ax.plot(x, factor * d_fe[:, k], "o", mfc="none", color="tab:orange", ms=4, label="FE" if k == 0 else None)
        _mark_invalid(ax, x, ~result.valid, k == 0)
        ax.set_ylabel(f"{q} ({unit})")
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
        ax.grid(alpha=0.3)
    cond, margin = axes[3]
    cond.plot(x, fields["cond_A"], "-", color="k")
    if np.nanmax(fields["cond_A"], initial=1.0) > 10 * np.nanmin(fields["cond_A"], initial=1.0):
        cond.set_yscale("log")  # a log scale where cond(A) spans a decade
    cond.set_ylabel("cond(A)")
    margin.plot(x, fields["serial_margin_deg"], "-", color="tab:green")
    margin.set_ylabel("smallest serial margin (deg)")
    for ax in axes[3]:
        ax.grid(alpha=0.3, which="both")
        ax.set_xlabel(study.parameter_label)
    axes[0, 0].set_title("translations of P", fontsize=10)
    axes[0, 1].set_title("small rotations about the ground axes", fontsize=10)
    fig.suptitle(_title(result), fontsize=10)
    fig.legend(loc="outside lower center", ncol=3, fontsize=8, frameon=False)
    return fig


def _panel_order(axes):
    """The six deflection panels: translations down the left column, rotations down the right."""
    return [axes[0, 0], axes[1, 0], axes[2, 0], axes[0, 1], axes[1, 1], axes[2, 1]]


def _mark_invalid(ax, x, mask, label: bool) -> None:
    if mask.any():
        for value in np.asarray(x)[mask]:
            ax.axvline(value, color="0.6", lw=3, alpha=0.4, zorder=0)
        if label:
            ax.plot([], [], color="0.6", lw=3, alpha=0.4, label=f"invalid ({mask.sum()}: unreachable or singular)")


def plot_deflections(path, result: SweepResult, fmt: str):
    return save(figure_deflections(result), path, fmt)
