"""Figures and VTK of a spatial machine's stiffness indices (the analytic model;
:mod:`analytic.spatial.indices`): over a slice map's two axes, with sections of the translational
compliance ellipsoid where the slice is a plane in space (two of x, y, z) and the largest regular
workspace drawn on them; over a 3D grid's z-levels; along a trajectory against its parameter.
The planar figures are :mod:`compare.studies.indices_figures`."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import POSE_NAMES, TRANSLATIONS
from compare.outputs.figures import pyplot
from compare.studies.indices import sweep_local
from compare.outputs.figures import axis_shown
from compare.studies.spatial_workspace import _norm, _panel

GLYPHS = 7
"""Ellipse glyphs per map side (a sub-grid of the map)."""

PANELS = (("k_trans_min", "smallest translational stiffness,\nrotations free: min eig. inv(C_xyz) (N/m)", 1.0),
          ("k_rot_min", "smallest rotational stiffness,\nP free: min eig. inv(C_rr) (N m/rad)", 1.0),
          ("kh_condition", "condition number of the homogenized K (-)", 1.0),
          ("worst_deflection", "worst-case |(dx, dy, dz)| under the spec (um)", 1e6),
          ("worst_rotation", "worst-case |(rx, ry, rz)| under the spec (deg)", math.degrees(1.0)),
          ("coupled_compliance", "coupled compliance: the part of C_xyz\ndue to the rotations (m/N)", 1.0))
"""The index panels of a slice: index, title with its unit, factor to that unit."""

LIMITED = {"worst_deflection": ("max_deflection", 1e6, "um"), "worst_rotation": ("max_rotation", math.degrees(1.0),
                                                                                 "deg")}
"""Panels on which the spec's limit is drawn: the spec key, the factor and unit shown."""


def ellipsoid_sections(C: NDArray, axes: tuple[int, int]) -> tuple[NDArray, NDArray, NDArray]:
    """The sections of the translational compliance ellipsoids {C_tt f : |f| = 1 N} (C (n, 6, 6))
    by the plane of the two position coordinates ``axes`` (of x, y, z) through P: the ellipse
    x^T M x = 1 with M the 2 x 2 block of inv(C_tt)^2 on those axes.  Returns the semi-axes
    major (n,), minor (n,) (m/N) and the major axis' angle (n,) (rad, from the first axis)."""
    C_tt = 0.5 * (C[:, :3, :3] + np.swapaxes(C[:, :3, :3], 1, 2))
    inverse = np.linalg.inv(C_tt)
    M = np.einsum("nij,njk->nik", inverse, inverse)[:, list(axes)][:, :, list(axes)]
    w, V = np.linalg.eigh(M)  # ascending: the smallest eigenvalue of M is the major semi-axis
    return 1.0 / np.sqrt(w[:, 0]), 1.0 / np.sqrt(w[:, 1]), np.arctan2(V[:, 1, 0], V[:, 0, 0])


def _ellipse(centre, major, minor, angle, scale, n=60) -> NDArray:
    t = np.linspace(0, 2 * np.pi, n)
    x, y = scale * major * np.cos(t), scale * minor * np.sin(t)
    c, s = np.cos(angle), np.sin(angle)
    return np.column_stack([centre[0] + c * x - s * y, centre[1] + s * x + c * y])


def _draw_sections(ax, result, axes: tuple[int, int], a: NDArray, b: NDArray, valid: NDArray,
                   level: int | None = None) -> str:
    """Ellipsoid sections on a sub-grid of the valid points (of the z-level ``level`` of a 3D
    grid); returns the legend's text (the drawing scale)."""
    ia = np.unique(np.linspace(0, len(a) - 1, min(GLYPHS, len(a))).round().astype(int))
    ib = np.unique(np.linspace(0, len(b) - 1, min(GLYPHS, len(b))).round().astype(int))
    picks = [(i, j) for i in ia for j in ib if (valid[i, j] if level is None else valid[i, j, level])]
    if not picks:
        return ""
    shape = valid.shape
    flat = [np.ravel_multi_index((i, j) if level is None else (i, j, level), shape) for i, j in picks]
    major, minor, angle = ellipsoid_sections(result.full(result.analytic.compliance)[flat], axes)
    spacing = min(np.ptp(a) / max(len(ia) - 1, 1), np.ptp(b) / max(len(ib) - 1, 1)) or 1.0
    peak = float(np.percentile(major, 80))
    scale = 0.4 * spacing / peak if peak > 0 else 1.0
    off = 0
    for k, (i, j) in enumerate(picks):
        if not scale * major[k] <= 1.5 * spacing:  # off scale (near a singularity): a cross
            ax.plot(a[i], b[j], "x", color="w", ms=6)
            off += 1
            continue
        ax.plot(*_ellipse((a[i], b[j]), major[k], minor[k], angle[k], scale).T, color="w", lw=0.9)
    return (f"white: sections of the compliance ellipsoid {{C_xyz f : |f| = 1 N}} by the map's plane, "
            f"{scale:.3g} m drawn per m/N" + (f"; x: {off} off that scale" if off else ""))


def _hold_extent(ax, a: NDArray, b: NDArray) -> None:
    """The panel's extent: the grid's cells (glyphs and shapes beyond it are clipped)."""
    def edges(v):
        half = 0.5 * (v[1] - v[0]) if len(v) > 1 else 0.5
        return v[0] - half, v[-1] + half

    ax.set_xlim(*edges(np.asarray(a)))
    ax.set_ylim(*edges(np.asarray(b)))


def _colorbar(fig, mesh, ax, norm) -> None:
    """A colour bar; a linear one's ticks with three significant digits (no offset text)."""
    import matplotlib.colors as mcolors
    from matplotlib.ticker import FormatStrFormatter

    linear = not isinstance(norm, mcolors.LogNorm)
    fig.colorbar(mesh, ax=ax, shrink=0.9, format=FormatStrFormatter("%.3g") if linear else None)


def _draw_regular(ax, rw: dict | None, z: float | None = None) -> None:
    """The largest regular workspace on a panel: a slice's circle (red) and square (orange), or
    a 3D grid's sphere and cube cut at height ``z``."""
    from matplotlib.patches import Circle, Rectangle

    if not rw:
        return
    for name, key, colour in (("circle", "radius", "tab:red"), ("square", "side", "tab:orange"),
                              ("sphere", "radius", "tab:red"), ("cube", "side", "tab:orange")):
        r = rw.get(name)
        if not r or not r["centre"]:
            continue
        c, size = np.asarray(r["centre"], dtype=float), float(r[key])
        if z is not None:  # the section of a sphere or cube by the plane at z
            dz = abs(z - c[2])
            if (name == "sphere" and dz >= size) or (name == "cube" and dz > size / 2):
                continue
            size = math.sqrt(size ** 2 - dz ** 2) if name == "sphere" else size
        if key == "radius":
            ax.add_patch(Circle(c[:2], size, fill=False, ec=colour, lw=1.8))
        else:
            ax.add_patch(Rectangle(c[:2] - size / 2, size, size, fill=False, ec=colour, lw=1.8))


def _spec_limit(ax, key: str, a, b, values: NDArray, spec: dict) -> None:
    """The spec's limit of a worst-case panel as a white dashed contour (values in SI)."""
    limit_key, factor, unit = LIMITED[key]
    limit = spec.get(limit_key)
    finite = values[np.isfinite(values)]
    if limit is None or not finite.size or not finite.min() < limit < finite.max():
        return
    ax.contour(a, b, values.T, levels=[limit], colors="w", linewidths=1.2, linestyles="--")
    ax.plot([], [], "w--", label=f"the spec's limit {factor * limit:g} {unit}")
    ax.legend(loc="upper right", fontsize=7, facecolor="0.5", labelcolor="w", framealpha=0.6)


def _context(result, summary: dict) -> tuple[NDArray, NDArray, tuple, dict[str, NDArray]]:
    case = result.case
    shape = tuple(len(g) for g in case.study.grid)
    valid = result.valid.reshape(shape)
    with np.errstate(invalid="ignore"):
        singular = (np.isfinite(result.condition) & ~(result.condition <= case.max_condition)).reshape(shape)
    local = {k: v.reshape(shape) for k, v in sweep_local(result)["analytic"].items()}
    return valid, singular, shape, local


def _label(fig, result, summary: dict, notes: list[str], size: float = 9) -> None:
    """The figure's title (the case, the study, the spec on its own lines) and its notes (what
    the marks mean) as a footer."""
    from compare.studies.indices import spec_line

    case = result.case
    rel = max((e["relative_difference"] for e in summary.get("indices", {}).values()
               if e.get("relative_difference") is not None), default=math.nan)
    agree = f" (FE agrees to {rel:.1e})" if math.isfinite(rel) else ""
    fig.suptitle("\n".join([case.name, f"{case.study.description}; stiffness indices, analytic model{agree}",
                            spec_line(summary["spec"])]), fontsize=size)
    fig.supxlabel("\n".join(n for n in notes if n), fontsize=size - 1)


def figure_slice(result, summary: dict):
    """2 x 3 panels of :data:`PANELS` over a slice's two axes (m or deg, from
    ``case.study.grid_names``); on the first, sections of the compliance ellipsoid (a slice over
    two of x, y, z); on the worst cases, the spec's limit and the largest regular workspace."""
    plt = pyplot()
    study = result.case.study
    valid, singular, shape, local = _context(result, summary)
    (a, la), (b, lb) = (axis_shown(n, g) for n, g in zip(study.grid_names, study.grid))
    names = tuple(study.grid_names)
    planar = all(POSE_NAMES[6].index(n) in TRANSLATIONS[6] for n in names)
    fig, axes = plt.subplots(2, 3, figsize=(15, 9), dpi=110, layout="constrained")
    notes = []
    for ax, (key, title, factor) in zip(axes.ravel(), PANELS):
        values = factor * local[key]
        norm = _norm(np.where(valid, values, np.nan), True)
        _colorbar(fig, _panel(ax, a, b, values, title, (la, lb), valid, norm, singular), ax, norm)
        if key in LIMITED:
            _spec_limit(ax, key, a, b, np.where(valid, local[key], np.nan), summary["spec"])
            _draw_regular(ax, summary.get("regular_workspace"))
        if key == "k_trans_min" and planar:
            notes.append(_draw_sections(ax, result, tuple(POSE_NAMES[6].index(n) for n in names), a, b, valid))
        _hold_extent(ax, a, b)
    if not planar:
        notes.append(f"no ellipsoid sections: the slice over {', '.join(names)} is not a plane in space")
    notes.append(_regular_note(summary))
    notes.append(f"grey: singular (cond(A) > {result.case.max_condition:.0e}, refused); blank: out of reach; "
                 "black line: the valid points' boundary")
    _label(fig, result, summary, notes)
    return fig


def _regular_note(summary: dict) -> str:
    rw = summary.get("regular_workspace")
    if not rw:
        return summary.get("regular_workspace_note") or ""
    parts = [f"{name} {key} {rw[name][key]:.4g} m ({colour})" for name, key, colour in
             (("circle", "radius", "red"), ("square", "side", "orange"), ("sphere", "radius", "red"),
              ("cube", "side", "orange")) if name in rw and rw[name]["centre"]]
    return "largest regular workspace (analytic): " + (", ".join(parts) if parts else "none (no valid centre)")


def _levels(z: NDArray, rw: dict | None, most: int = 4) -> NDArray:
    """The z-levels drawn (indices into ``z``): up to ``most`` evenly picked, the one nearest to
    the regular workspace's centre among them (its widest section)."""
    levels = np.unique(np.linspace(0, len(z) - 1, min(most, len(z))).round().astype(int))
    centre = next((rw[n]["centre"] for n in ("sphere", "cube") if rw and rw.get(n) and rw[n]["centre"]), None)
    if centre is not None:
        k = int(np.argmin(np.abs(z - centre[2])))
        if k not in levels:
            levels[np.argmin(np.abs(levels - k))] = k
    return np.unique(levels)


def figure_grid(result, summary: dict):
    """A 3D grid: k_trans_min (with ellipsoid sections by the z-planes), the worst-case
    deflection (with the spec's limit and the sections of the regular workspace's sphere and
    cube) and the homogenized K's condition number at up to four z-levels (:func:`_levels`)."""
    plt = pyplot()
    study = result.case.study
    valid, singular, shape, local = _context(result, summary)
    (a, la), (b, lb) = (axis_shown(n, g) for n, g in zip(study.grid_names[:2], study.grid[:2]))
    z = study.grid[2]
    levels = _levels(z, summary.get("regular_workspace"))
    rows = [PANELS[0], PANELS[3], PANELS[2]]
    fig, axes = plt.subplots(len(rows), len(levels), figsize=(3.6 * len(levels) + 1.8, 11), dpi=110,
                             layout="constrained", squeeze=False)
    notes = []
    for r, (key, title, factor) in enumerate(rows):
        values = factor * local[key]
        norm = _norm(np.where(valid, values, np.nan)[:, :, levels], True)
        for c, k in enumerate(levels):
            ax = axes[r, c]
            mesh = _panel(ax, a, b, values[:, :, k], f"{title}\nat z = {z[k]:g} m", (la, lb), valid[:, :, k], norm,
                          singular[:, :, k])
            if key in LIMITED:
                _spec_limit(ax, key, a, b, np.where(valid, local[key], np.nan)[:, :, k], summary["spec"])
                _draw_regular(ax, summary.get("regular_workspace"), float(z[k]))
            if key == "k_trans_min":
                text = _draw_sections(ax, result, (0, 1), a, b, valid, k)
                notes.append(text if c == 0 else "")
            _hold_extent(ax, a, b)
        _colorbar(fig, mesh, axes[r, :], norm)
    notes.append(_regular_note(summary) + " (their sections by each z-plane)")
    notes.append(f"grey: singular (cond(A) > {result.case.max_condition:.0e}, refused); blank: out of reach")
    _label(fig, result, summary, notes)
    return fig


def figure_path(result, summary: dict):
    """Along a trajectory against its parameter, both models (lines: analytic, circles: FE): the translational
    and the rotational stiffnesses (smallest eigenvalues, free and held), the worst-case
    deflection and rotation with the spec's limits."""
    plt = pyplot()
    study = result.case.study
    x = study.parameter
    local = sweep_local(result)
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), dpi=110, sharex=True, layout="constrained")
    panels = ((axes[0, 0], (("k_trans_min", "tab:blue"), ("k_trans_held_min", "tab:green"), ("kh_min", "tab:purple")),
               "stiffness (N/m)", 1.0),
              (axes[0, 1], (("k_rot_min", "tab:blue"), ("k_rot_held_min", "tab:green")), "stiffness (N m/rad)", 1.0),
              (axes[1, 0], (("worst_deflection", "tab:red"),), "worst-case |(dx, dy, dz)| (um)", 1e6),
              (axes[1, 1], (("worst_rotation", "tab:red"),), "worst-case |(rx, ry, rz)| (deg)", math.degrees(1.0)))
    for ax, names, label, factor in panels:
        for name, colour in names:
            for model, style in (("analytic", "-"), ("fem", "o")):
                if model in local:
                    ax.plot(x, factor * local[model][name], style, color=colour, ms=3, mfc="none",
                            label=name if model == "analytic" else None)
            if name in LIMITED and summary["spec"].get(LIMITED[name][0]) is not None:
                ax.axhline(factor * summary["spec"][LIMITED[name][0]], color="k", ls="--", lw=1,
                           label="the spec's limit")
        shown = np.concatenate([factor * local["analytic"][n] for n, _ in names])
        shown = shown[np.isfinite(shown) & (shown > 0)]
        if shown.size and shown.max() > 10 * shown.min():  # a log scale where the curves span a decade
            ax.set_yscale("log")
        if "fem" in local:
            ax.plot([], [], "o", color="0.4", ms=3, mfc="none", label="circles: FE model")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="best")
    for ax in axes[1]:
        ax.set_xlabel(study.parameter_label)
    axes[0, 0].set_title("translational: min eig. inv(C_xyz) (rotations free), of K_xyz (held), of K_h", fontsize=9)
    axes[0, 1].set_title("rotational: min eig. inv(C_rr) (P free), of K_rr (P held)", fontsize=9)
    _label(fig, result, summary, ["invalid points (out of reach, singular): gaps in the lines"])
    return fig


def figure_indices(result, summary: dict):
    """The figure of a spatial study's indices: a slice, a 3D grid or a path."""
    if result.case.study.kind != "workspace":
        return figure_path(result, summary)
    return figure_grid(result, summary) if len(result.case.study.grid_names) == 3 else figure_slice(result, summary)


def indices_vtu_data(result) -> tuple[NDArray, dict[str, NDArray]]:
    """The valid points (m, 3) of a spatial study (P's positions) and their point data: the
    orientation (rad), the point's index, every local index of both models (NaN where unknown)
    and the compliance ellipsoids' tensors C_xyz (m/N) and C_rr (rad/(N m)), 3 x 3 each."""
    index = np.flatnonzero(result.valid)
    data = {f"{name}_rad": result.poses[index, k] for k, name in enumerate(POSE_NAMES[6][3:], 3)}
    data["point_index"] = index.astype(float)
    for model, values in sweep_local(result).items():
        for name, v in values.items():
            data[f"{name}_{model}"] = v[index]
        C = np.asarray((result.analytic if model == "analytic" else result.fem).compliance, dtype=float)
        for tag, block in (("compliance_ellipsoid", slice(0, 3)), ("rotational_compliance_ellipsoid", slice(3, 6))):
            S = C[:, block, block]
            data[f"{tag}_{model}"] = (0.5 * (S + np.swapaxes(S, 1, 2))).reshape(-1, 9)
    return result.poses[index, :3], data


def write_indices_vtu(path: str | Path, result, field_data: dict | None = None) -> Path:
    """:func:`indices_vtu_data` as VTK vertices (a polyline along a trajectory)."""
    import meshio

    from fem.vtk import write_mesh

    points, data = indices_vtu_data(result)
    cells = [("vertex", np.arange(len(points)).reshape(-1, 1))]
    if result.case.study.kind == "trajectory" and len(points) > 1:
        cells.append(("line", np.column_stack([np.arange(len(points) - 1), np.arange(1, len(points))])))
    return write_mesh(Path(path), meshio.Mesh(points, cells, point_data=data), field_data)
