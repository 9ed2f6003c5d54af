"""The stiffness indices of a lower-mobility machine's trajectory or slice map
(:class:`~compare.studies.lower_sweep.LowerSweep`) in the spatial machines' vocabulary: per
point, every local index of both models (:func:`compare.studies.lower_spec.of_case`; the CSV
columns ``<index>_<unit>_<model>`` of :func:`compare.studies.indices.csv_columns`, NaN where the
point is invalid, where an index is infinite -- a rigid direction -- or not defined); over the
valid points their global values (``indices``: ``<stat>_<index>`` with ``at`` the full pose
x .. rz, and ``fraction_within_spec``, :func:`compare.studies.indices.global_indices`); the
figure of the indices over a slice (the spatial machines' panels, the spec's limit and the
largest regular workspace drawn)."""
from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.studies import indices as stiffness_indices
from compare.studies.lower_spec import of_case


def sweep_local(sweep) -> dict[str, dict[str, NDArray]]:
    """{"analytic": {index: (n_points,)}, "fem": {...}} over every point of the sweep, NaN where
    the point is invalid or the index infinite or undefined; "fem" only where the FE model ran."""
    out = {}
    n = len(sweep.poses)
    models = {"analytic": sweep.analytic, "fem": sweep.fem}
    for model, analysis in models.items():
        if analysis is None:
            continue
        K = getattr(analysis, "stiffness", None)
        values = of_case(sweep.case, np.asarray(analysis.compliance, dtype=float), K)
        out[model] = {}
        for name, v in values.items():
            full = np.full(n, np.nan)
            full[sweep.valid] = np.where(np.isfinite(v), v, np.nan)
            out[model][name] = full
    return out


def full_poses(sweep) -> NDArray:
    """(n, 6) x .. rz at every point (the dependent coordinates solved; NaN where invalid)."""
    poses = np.full((len(sweep.poses), 6), np.nan)
    if sweep.analytic is not None:
        poses[sweep.valid] = sweep.analytic.poses
    return poses


def global_indices(sweep, local: dict[str, dict[str, NDArray]] | None = None) -> dict[str, Any]:
    """JSON ``indices`` of the study (module docstring); {} where no point is valid."""
    local = sweep_local(sweep) if local is None else local
    if not local:
        return {}
    view = SimpleNamespace(case=sweep.case, poses=full_poses(sweep), valid=sweep.valid)
    return stiffness_indices.global_indices(view, local)


def csv_columns(local: dict[str, dict[str, NDArray]]) -> tuple[list[str], list[NDArray]]:
    """The per-point index columns (:func:`compare.studies.indices.csv_columns`)."""
    return stiffness_indices.csv_columns(local)


def index_rows(indices: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of the global indices: ``<stat>_<index>`` per model and the relative
    difference; the fraction within the spec last."""
    from compare.outputs.table import num

    models = [m for m in ("analytic", "fem") if any(m in e for e in indices.values())]
    rows = []
    for key, e in indices.items():
        unit = "" if e["unit"] == "-" else f" ({e['unit']})"
        rows.append([f"{key}{unit}", *(num(e.get(m), ".4e") for m in models), num(e.get("relative_difference"), ".2e")])
    return ["index", *models, "relative"], rows


PANELS = (("k_trans_min", "smallest translational stiffness,\nrotations free: min eig. inv(C_xyz) (N/m)", 1.0),
          ("worst_deflection", "worst-case |(dx, dy, dz)| under the spec (um)", 1e6),
          ("worst_rotation", "worst-case |(rx, ry, rz)| under the spec (deg)", math.degrees(1.0)))
"""The index panels of a lower-mobility slice: index, title with its unit, factor to that unit
(the spatial machines' first and worst-case panels; the other indices are in the CSV)."""


def figure_indices(sweep, summary: dict[str, Any]):
    """1 x 3 panels of :data:`PANELS` over the slice's two axes (m or deg), the analytic model;
    on the worst cases the spec's limit (white dashed) and the largest regular workspace (red
    circle, orange square); blank: invalid points or an infinite (rigid) index."""
    from compare.outputs.figures import axis_shown, pyplot
    from compare.studies.indices import spec_line
    from compare.studies.spatial_indices_figures import LIMITED, _colorbar, _draw_regular, _spec_limit
    from compare.studies.spatial_workspace import _norm, _panel

    plt = pyplot()
    study = sweep.case.study
    shape = tuple(len(g) for g in study.grid)
    local = {k: v.reshape(shape) for k, v in sweep_local(sweep)["analytic"].items()}
    valid = sweep.valid.reshape(shape)
    (a, la), (b, lb) = (axis_shown(n, g) for n, g in zip(study.grid_names, study.grid))
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.4), dpi=100)
    fig.subplots_adjust(left=0.06, right=0.97, top=0.8, bottom=0.2, wspace=0.35)
    for ax, (key, title, factor) in zip(axes.ravel(), PANELS):
        values = factor * local[key]
        shown = valid & np.isfinite(values)
        norm = _norm(np.where(shown, values, np.nan), True)
        _colorbar(fig, _panel(ax, a, b, values, title, (la, lb), shown, norm, np.zeros(shape, dtype=bool)), ax, norm)
        if key in LIMITED:
            _spec_limit(ax, key, a, b, np.where(valid, local[key], np.nan), summary["spec"])
            _draw_regular(ax, summary.get("regular_workspace"))
    rw = summary.get("regular_workspace")
    note = summary.get("regular_workspace_note") or ""
    if rw:
        note = ("largest regular workspace (analytic): " + ", ".join(
            f"{name} {key} {rw[name][key]:.4g} m" for name, key in (("circle", "radius"), ("square", "side"))
            if rw[name]["centre"]))
    fig.suptitle("\n".join([sweep.case.name, f"{study.description}; stiffness indices, analytic model",
                            spec_line(summary["spec"])]), fontsize=9)
    fig.supxlabel("\n".join(n for n in (note, "blank: out of reach or singular, or a rigid (infinite) stiffness") if n),
                  fontsize=8)
    return fig


def plot_indices(path, sweep, summary: dict[str, Any], fmt: str = "png"):
    """Write :func:`figure_indices` to ``path``; returns the path (compare.outputs.figures.save)."""
    from compare.outputs.figures import save

    return save(figure_indices(sweep, summary), path, fmt)
