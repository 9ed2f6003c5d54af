"""A spatial machine's map: a 2D slice of the pose space (two of x, y, z, rx, ry, rz on a grid,
the others fixed) or a 3D grid of positions at one orientation.  The grid fields, the summary,
the per-point CSV, the figures (the slice's maps; a 3D grid's z-slices) and, for a 3D grid, a VTK
image of its fields, on a :class:`~compare.studies.sweep.SweepResult` of poses (n, 6)."""
from __future__ import annotations

import csv
import io
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import ROTATIONS, TRANSLATIONS
from compare.outputs.figures import axis_shown, pyplot, save
from compare.outputs.table import csv_number, num, render_blocks_markdown, render_blocks_text
from compare.studies import indices as stiffness_indices
from compare.studies import spatial_regular
from compare.studies.loaded_maps import loaded_blocks
from compare.studies.spatial_points import (QS, SI_UNITS, deflections, extreme, model_summary, point_fields,
                                            pose_columns, pose_row, with_index_columns)
from compare.studies.spatial_trajectory import detail_lines, head_lines, index_blocks, maxima_table, mode_blocks
from compare.studies.sweep import SweepResult


def grid_fields(result: SweepResult) -> dict[str, NDArray[np.float64]]:
    """Name -> (n,) per grid point: :func:`~compare.studies.spatial_points.point_fields` and the
    norms of the analytic model's translation |(dx, dy, dz)| (m) and small rotation
    |(rx, ry, rz)| (rad)."""
    fields = point_fields(result)
    d = deflections(result)
    fields["translation_m"] = np.linalg.norm(d[:, list(TRANSLATIONS[6])], axis=1)
    fields["rotation_rad"] = np.linalg.norm(d[:, list(ROTATIONS[6])], axis=1)
    return fields


def near_singular(result: SweepResult) -> NDArray[np.bool_]:
    """(n,) valid points whose cond(A) exceeds the map's near-singular threshold."""
    with np.errstate(invalid="ignore"):
        return result.valid & (result.condition > result.case.study.near_singular_condition)


def summary(result: SweepResult) -> dict[str, Any]:
    """The JSON summary of a spatial map: :func:`~compare.studies.spatial_points.model_summary`
    (with ``spec`` and the global ``indices``), the grid (axes and fixed coordinates, m and rad),
    the counts, where the extremes lie and the largest ``regular_workspace``
    (:func:`compare.studies.spatial_regular.regular_workspace_of_map`: circle and square of a
    slice over two of x, y, z, sphere and cube of a 3D grid; None with ``regular_workspace_note``
    saying why where there is none)."""
    case, study = result.case, result.case.study
    fields = grid_fields(result)
    out = model_summary(result)
    fixed = [k for k, name in enumerate(("x", "y", "z", "rx", "ry", "rz")) if name not in study.grid_names]
    out["grid"] = {"kind": "3d" if len(study.grid_names) == 3 else "slice",
                   "axes": {name: axis.tolist() for name, axis in zip(study.grid_names, study.grid)},
                   "fixed": {("x", "y", "z", "rx", "ry", "rz")[k]: float(result.poses[0, k]) for k in fixed}}
    reachable = np.isfinite(result.condition)
    with np.errstate(invalid="ignore"):
        singular = reachable & ~(result.condition <= case.max_condition)
    out.update({"singular": int(singular.sum()), "fem_failed": int((reachable & ~singular & ~result.valid).sum()),
                "near_singular": int(near_singular(result).sum()),
                "near_singular_condition": study.near_singular_condition,
                "largest_translation_m": extreme(fields["translation_m"], result.poses, np.nanargmax),
                "largest_rotation_rad": extreme(fields["rotation_rad"], result.poses, np.nanargmax)})
    if "fem_vs_analytic_relative" in fields:
        out["max_difference_relative"] = extreme(fields["fem_vs_analytic_relative"], result.poses, np.nanargmax)
    out["regular_workspace"] = spatial_regular.regular_workspace_of_map(result)
    if out["regular_workspace"] is None:
        out["regular_workspace_note"] = spatial_regular.why_none(result)
    return out


def blocks(s: dict[str, Any]) -> list:
    """The map's summary as text and table blocks (compare.outputs.table)."""
    lines = detail_lines(s)
    lines.insert(1, f"{s['valid']} valid, {s['singular']} singular, {s['near_singular']} near-singular with cond(A) > "
                    f"{s['near_singular_condition']:g}, {s['points'] - s['reachable']} out of reach")
    for key, label, factor, unit in (("largest_translation_m", "largest |(dx, dy, dz)|", 1.0, "m"),
                                     ("largest_rotation_rad", "largest |(rx, ry, rz)|", np.degrees(1.0), "deg")):
        item = s.get(key)
        if item:
            lines.append(f"{label}: {num(factor * item['value'], '.4e')} {unit} at point {item['index']}")
    out = [("text", head_lines(s, "over the map")), ("text", lines), maxima_table(s), *mode_blocks(s), *index_blocks(s)]
    rw = s.get("regular_workspace")
    if rw:
        res = rw["resolution"]
        fixed = ", ".join(f"{k} = {np.degrees(v):g} deg" if k in ("rx", "ry", "rz") else f"{k} = {v:g} m"
                          for k, v in rw["fixed"].items())
        out.append(("table", f"Largest regular workspace over {', '.join(rw['axes'])} at {fixed}: every point "
                             f"reachable, non-singular and within the spec\ngrid step "
                             f"{' x '.join(f'{h:.3g}' for h in res['grid_step'])} m; refined: size to "
                             f"{res['size_tolerance']:.2g} m, shapes sampled every {res['sampling']:.2g} m; FE: "
                             f"{rw['fem_note']}", *stiffness_indices.regular_rows(rw)))
    elif s.get("regular_workspace_note"):
        out.append(("text", [s["regular_workspace_note"]]))
    return out + loaded_blocks(s)  # --loaded: none without it


def render_text(s: dict[str, Any]) -> str:
    return render_blocks_text(blocks(s))


def render_markdown(s: dict[str, Any]) -> str:
    return render_blocks_markdown(blocks(s), s["case"])


def status(result: SweepResult) -> list[str]:
    """Per point: "ok", "near_singular" or why it is invalid."""
    near = near_singular(result)
    return ["near_singular" if near[i] else "ok" if result.valid[i] else result.reasons[i]
            for i in range(len(result.poses))]


def points_csv(result: SweepResult) -> str:
    """One row per grid point (the last grid axis varying fastest), SI units (angles also in deg)."""
    fields = with_index_columns(result, grid_fields(result))
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["index", *pose_columns(), "status", *fields])
    table = np.column_stack(list(fields.values()))
    for i, (pose, state) in enumerate(zip(result.poses, status(result))):
        writer.writerow([i, *map(csv_number, pose_row(pose)), state, *map(csv_number, table[i])])
    return buffer.getvalue()


PANELS = [
    ("cond_A", "cond(A)", 1.0, True),
    ("translation_m", "|(dx, dy, dz)| under W (um)", 1e6, True),
    ("rotation_rad", "|(rx, ry, rz)| under W (deg)", float(np.degrees(1.0)), True),
    ("serial_margin_deg", "smallest angle of a leg from\nits serial singularity (deg)", 1.0, False),
    ("dz_analytic_m", "dz under W (um)", 1e6, False),
    ("fem_vs_analytic_relative", "|FE - analytic|, relative", 1.0, True),
]
"""The panels of a map: field, title with its unit, factor to that unit, log scale where the
values span decades."""


def _norm(values: NDArray, log: bool):
    import matplotlib.colors as mcolors

    positive = values[np.isfinite(values) & (values > 0)]
    if log and positive.size and positive.max() > 30 * positive.min():
        return mcolors.LogNorm(vmin=float(positive.min()), vmax=float(positive.max()))
    finite = values[np.isfinite(values)]
    return mcolors.Normalize(*(float(finite.min()), float(finite.max()))) if finite.size else None


def _panel(ax, a, b, values, title, labels, valid, norm, singular):
    """One map: ``values`` (na, nb) over the axes ``a`` (na,), ``b`` (nb,) on the colour scale
    ``norm``, the ``singular`` cells grey, the other invalid ones blank, the valid points'
    boundary drawn; returns the mesh."""
    from matplotlib.colors import ListedColormap

    mesh = ax.pcolormesh(a, b, _shown(values, valid, norm).T, shading="nearest", cmap="viridis", norm=norm)
    if singular.any():
        ax.pcolormesh(a, b, np.where(singular, 1.0, np.nan).T, shading="nearest", cmap=ListedColormap(["0.35"]))
    if not valid.all() and valid.any():
        ax.contour(a, b, valid.T.astype(float), levels=[0.5], colors="k", linewidths=1.2)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    if labels[0].endswith("(m)") and labels[1].endswith("(m)"):
        ax.set_aspect("equal")
    return mesh


def _shown(values, valid, norm):
    """The values drawn: NaN where invalid (and where not positive on a log scale)."""
    import matplotlib.colors as mcolors

    out = np.where(valid, values, np.nan)
    return np.where(out > 0, out, np.nan) if isinstance(norm, mcolors.LogNorm) else out


def figure_maps(result: SweepResult):
    """A slice's six maps (:data:`PANELS`) over its two axes; a 3D grid's z-slices (up to four,
    evenly picked) of cond(A), |(dx, dy, dz)| and |(rx, ry, rz)|, one colour scale per row.
    Blank: invalid (out of reach, singular); the black line bounds the valid points."""
    plt = pyplot()
    case, study = result.case, result.case.study
    fields = grid_fields(result)
    shape = tuple(len(a) for a in study.grid)
    valid = result.valid.reshape(shape)
    with np.errstate(invalid="ignore"):
        singular = (np.isfinite(result.condition) & ~(result.condition <= case.max_condition)).reshape(shape)
    (a, la), (b, lb) = (axis_shown(n, g) for n, g in zip(study.grid_names[:2], study.grid[:2]))
    if len(shape) == 2:
        panels = [p for p in PANELS if p[0] in fields]
        fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), dpi=110, layout="constrained")
        for ax, (key, title, factor, log) in zip(axes.ravel(), panels):
            values = factor * fields[key].reshape(shape)
            norm = _norm(np.where(valid, values, np.nan), log)
            fig.colorbar(_panel(ax, a, b, values, title, (la, lb), valid, norm, singular), ax=ax, shrink=0.9)
        for ax in axes.ravel()[len(panels):]:
            ax.axis("off")
    else:
        levels = np.unique(np.linspace(0, shape[2] - 1, min(4, shape[2])).round().astype(int))
        rows = PANELS[:3]
        fig, axes = plt.subplots(len(rows), len(levels), figsize=(3.4 * len(levels) + 1.5, 10), dpi=110,
                                 layout="constrained", squeeze=False)
        for r, (key, title, factor, log) in enumerate(rows):
            values = factor * fields[key].reshape(shape)
            norm = _norm(np.where(valid, values, np.nan)[:, :, levels], log)
            for c, k in enumerate(levels):
                mesh = _panel(axes[r, c], a, b, values[:, :, k], f"{title}\nat z = {study.grid[2][k]:g} m",
                              (la, lb), valid[:, :, k], norm, singular[:, :, k])
            fig.colorbar(mesh, ax=axes[r, :], shrink=0.9)
    w = case.wrench
    fig.suptitle(f"{case.name}\n{study.description}\nW = ({', '.join(f'{v:g}' for v in w[:3])}) N, "
                 f"({', '.join(f'{v:g}' for v in w[3:])}) N m at P; grey: singular (cond(A) > "
                 f"{case.max_condition:.0e}, refused); blank: out of reach; black line: the valid points' boundary",
                 fontsize=10)
    return fig


def plot_maps(path, result: SweepResult, fmt: str):
    return save(figure_maps(result), path, fmt)


def write_grid_vti(path, result: SweepResult):
    """A 3D grid's fields (:func:`grid_fields`) as a VTK image (``.vti``: point data on the
    uniform x, y, z grid, NaN where unknown); returns the path."""
    from compare.outputs.vtk_image import write_image_data

    study = result.case.study
    if tuple(study.grid_names) != ("x", "y", "z"):
        raise ValueError("a VTK image is written for a 3D grid of positions (x, y, z) only")
    shape = tuple(len(a) for a in study.grid)
    fields = {k: v.reshape(shape) for k, v in grid_fields(result).items()}
    fields["valid"] = result.valid.astype(float).reshape(shape)
    return write_image_data(path, study.grid, fields, {"case": result.case.name, "map": study.description,
                                                       "units": ", ".join(f"{q}: {SI_UNITS[q]}" for q in QS)})

