"""Workspace maps: a (y, z) grid at a fixed phi -- reachability, conditioning, deflection,
stiffness eigenvalues and FE-analytic discrepancy, as a table, a summary and heatmaps."""
from __future__ import annotations

import csv
import io
from typing import Any

import numpy as np

from compare.studies import indices as stiffness_indices
from compare.models.machine import machine_of
from compare.studies.dynamics import mode_lines
from compare.studies.loaded_maps import loaded_blocks
from compare.studies.difference import study_differences
from compare.outputs.figures import pyplot, save
from compare.studies.sweep import SweepResult
from compare.studies import small_displacement, spatial_workspace
from compare.outputs.table import csv_number, num, render_blocks_markdown, render_blocks_text, wrench_text


def translational_stiffness(C: np.ndarray) -> np.ndarray:
    """(n, 2) eigenvalues, ascending, of inv(C_yz) (N/m): the stiffness of P in y-z with the
    platform free to rotate -- zero at a parallel singularity.  (K's y-z block, by contrast, is
    the stiffness with the rotation held, and stays finite there.)"""
    C_yz = 0.5 * (C[:, :2, :2] + np.swapaxes(C[:, :2, :2], 1, 2))
    w = np.linalg.eigvalsh(C_yz) if len(C) else np.zeros((0, 2))
    with np.errstate(divide="ignore"):
        return 1.0 / w[:, ::-1]


def grid_fields(result: SweepResult) -> dict[str, np.ndarray]:
    """Per-point fields, each (n,) with NaN where the pose is invalid."""
    d = result.full(result.analytic.displacement)
    K = result.analytic.stiffness
    held = result.full(np.linalg.eigvalsh(0.5 * (K[:, :2, :2] + np.swapaxes(K[:, :2, :2], 1, 2)))
                       if len(K) else np.zeros((0, 2)))
    free = result.full(translational_stiffness(result.analytic.compliance))
    fields = {
        "reachable": np.isfinite(result.condition).astype(int),
        "cond_A": result.condition,
        "deflection_m": np.hypot(d[:, 0], d[:, 1]),
        "dphi_rad": d[:, 2] if d.shape[1] > 2 else None,  # a point platform has no rotation
        "k_min_N_per_m": held[:, 0],
        "k_max_N_per_m": held[:, 1],
        "k_free_min_N_per_m": free[:, 0],
        "k_free_max_N_per_m": free[:, 1],
    }
    fields = {key: value for key, value in fields.items() if value is not None}
    machine = machine_of(result.case)
    if machine.reports_serial_margin and machine.has_serial_singularities:
        with np.errstate(invalid="ignore"):
            fields["serial_margin_deg"] = result.full(np.degrees(np.nanmin(machine.serial_margin(result.analytic.config), axis=1))
                                                      if len(result.analytic.config.poses) else np.zeros(0))
    if result.fem is not None:
        rel = study_differences(result.analytic, result.fem, machine_of(result.case).length_scale)
        fields["fem_vs_analytic"] = result.full(rel["worst"])
    return fields


def near_singular(result: SweepResult) -> np.ndarray:
    """(n,) bool: valid points whose cond(A) exceeds the case's near-singular threshold."""
    with np.errstate(invalid="ignore"):
        return result.valid & (result.condition > result.case.study.near_singular_condition)


def status(result: SweepResult) -> list[str]:
    """Per point: "ok", "near_singular" (valid, cond(A) above the threshold) or the reason it is invalid."""
    near = near_singular(result)
    return ["near_singular" if near[i] else "ok" if result.valid[i] else result.reasons[i]
            for i in range(len(result.poses))]


def summary(result: SweepResult) -> dict[str, Any]:
    if result.case.spatial:  # a spatial machine's map: its own module
        return spatial_workspace.summary(result)
    case, study = result.case, result.case.study
    fields = grid_fields(result)

    def where(name: str, pick) -> dict[str, Any] | None:
        values = fields[name]
        if not np.any(np.isfinite(values)):
            return None
        i = int(pick(np.where(np.isfinite(values), values, np.nan)))
        return {"value": float(values[i]), "y": float(result.poses[i, 0]), "z": float(result.poses[i, 1])}

    reachable = np.isfinite(result.condition)
    with np.errstate(invalid="ignore"):
        singular = reachable & ~(result.condition <= case.max_condition)
    out = {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "study": "workspace",
        "description": study.description,
        "wrench": dict(zip(("fy", "fz", "mx"), map(float, case.wrench))),
        "grid": {"y": study.grid[0].tolist(), "z": study.grid[1].tolist(), "phi": float(result.poses[0, 2])},
        "dof": machine_of(case).n_dof,
        "points": int(len(result.poses)),
        "reachable": int(reachable.sum()),
        "singular": int(singular.sum()),
        "fem_failed": int((reachable & ~singular & ~result.valid).sum()),
        "near_singular": int(near_singular(result).sum()),
        "near_singular_condition": study.near_singular_condition,
        "valid": int(result.valid.sum()),
        "largest_deflection": where("deflection_m", np.nanargmax),
        "smallest_translational_stiffness": where("k_free_min_N_per_m", np.nanargmin),
        "smallest_stiffness_eigenvalue": where("k_min_N_per_m", np.nanargmin),
        "largest_condition": where("cond_A", np.nanargmax),
    }
    if "serial_margin_deg" in fields:  # a described machine with PRR or RRR legs
        out["smallest_serial_margin_deg"] = where("serial_margin_deg", np.nanargmin)
    if "fem_vs_analytic" in fields:
        out["max_difference_relative"] = where("fem_vs_analytic", np.nanargmax)
    out["small_displacement"] = small_displacement.study_entry(result)
    local = stiffness_indices.sweep_local(result)
    out["spec"] = stiffness_indices.spec_dict(case)
    out["indices"] = stiffness_indices.global_indices(result, local)
    out["regular_workspace"] = stiffness_indices.regular_workspace(result, local) if result.valid.any() else None
    if out["dof"] == 2:  # a point platform: no orientation to fix the map at
        del out["grid"]["phi"]
    return out


def blocks(s: dict[str, Any]) -> list:
    """The workspace summary as text and table blocks (compare.outputs.table): the answer first."""
    if s.get("dof") == 6:  # a spatial machine's map: its own module
        return spatial_workspace.blocks(s)
    head = [s["case"] + (f"  ({s['file']})" if s.get("file") else "")]
    diff = s.get("max_difference_relative")
    counts = (f"{s['valid']} of {s['points']} points valid ({s['reachable']} reachable, {s['singular']} singular, "
              f"{s['near_singular']} near-singular with cond(A) > {s['near_singular_condition']:g})")
    if diff:
        over = "dy, dz" if s.get("dof") == 2 else "dy, dz, dphi"
        head.append(f"FE = analytic to {num(diff['value'], '.1e')} over the map (largest relative difference over "
                    f"{over}, the joint forces, C and K); {counts}.")
    else:
        head.append(counts + ".")
    if s.get("small_displacement") and not s["small_displacement"]["ok"]:
        head.append(small_displacement.line(s["small_displacement"], s["valid"]))
    rows = []
    labels = {"largest_deflection": "largest |(dy, dz)| (m)",
              "smallest_translational_stiffness": "smallest eig. of inv(C_yz), rotation free (N/m)",
              "smallest_stiffness_eigenvalue": "smallest eig. of K_yz, rotation held (N/m)",
              "largest_condition": "largest cond(A)",
              "smallest_serial_margin_deg": "smallest angle of a leg from its serial singularity (deg)",
              "max_difference_relative": "largest FE - analytic (relative)"}
    if s.get("dof") == 2:  # a point platform: K = inv(C), nothing to hold or free
        labels["smallest_translational_stiffness"] = "smallest eig. of K = inv(C) (N/m)"
        del labels["smallest_stiffness_eigenvalue"]
    for key, label in labels.items():
        item = s.get(key)
        if item:
            rows.append([label, num(item["value"], ".4e"), num(item["y"], ".4g"), num(item["z"], ".4g")])
    out = [("text", head), ("text", [f"workspace: {s['description']}"]),
           ("table", "", ["quantity", "value", "at y (m)", "at z (m)"], rows)]
    if s.get("indices"):
        out.append(("table", f"Global stiffness indices over the {s['valid']} valid points, analytic model (FE rel.:\n"
                             f"the largest |FE - analytic| of mean, min, max over the index's largest value)\n"
                             f"{stiffness_indices.spec_line(s['spec'])}",
                    *stiffness_indices.global_rows(s["indices"])))
    if s.get("modes"):
        out.append(("text", mode_lines(s["modes"])))
    rw = s.get("regular_workspace")
    if rw:
        res = rw["resolution"]
        at = f" at phi = {np.degrees(rw['phi']):g} deg" if "phi" in rw else ""
        out.append(("table", f"Largest regular workspace{at}: every point reachable, "
                             f"non-singular and within the spec\ngrid step {res['grid_step'][0]:.3g} x "
                             f"{res['grid_step'][1]:.3g} m; refined: size to {res['size_tolerance']:.2g} m, shapes "
                             f"sampled every {res['sampling']:.2g} m", *stiffness_indices.regular_rows(rw)))
    return out + loaded_blocks(s)  # --loaded: none without it


def render_text(s: dict[str, Any]) -> str:
    return render_blocks_text(blocks(s))


def render_markdown(s: dict[str, Any]) -> str:
    return render_blocks_markdown(blocks(s), s["case"])


def points_csv(result: SweepResult) -> str:
    if result.case.spatial:  # a spatial machine's map: its own module
        return spatial_workspace.points_csv(result)
    fields = grid_fields(result)
    names, columns = stiffness_indices.csv_columns(stiffness_indices.sweep_local(result))
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    n_dof = machine_of(result.case).n_dof  # 2: a point platform, no phi column
    writer.writerow(["index", "y_m", "z_m", "phi_rad"][:1 + n_dof] + ["status", *fields, *names, "small_displacement_ok"])
    states = status(result)
    small = small_displacement.sweep_flags(result)
    for i, pose in enumerate(result.poses):
        writer.writerow([i, *map(csv_number, pose[:n_dof]), states[i], *(csv_number(v[i]) for v in fields.values()),
                         *(csv_number(v[i]) for v in columns), "" if np.isnan(small[i]) else int(small[i])])
    return buffer.getvalue()


def cell_edges(mask: np.ndarray, y: np.ndarray, z: np.ndarray) -> list[np.ndarray]:
    """Segments ((y0, z0), (y1, z1)) along the cell edges between cells in ``mask`` (ny, nz)
    and cells outside it (or outside the grid): the region's boundary on the cell edges."""
    ye = _edges(y)
    ze = _edges(z)
    padded = np.pad(mask, 1, constant_values=False)
    segments = []
    di = padded[1:, 1:-1] != padded[:-1, 1:-1]      # (ny + 1, nz): edges at constant y
    for i, j in zip(*np.nonzero(di)):
        segments.append(np.array([[ye[i], ze[j]], [ye[i], ze[j + 1]]]))
    dj = padded[1:-1, 1:] != padded[1:-1, :-1]      # (ny, nz + 1): edges at constant z
    for i, j in zip(*np.nonzero(dj)):
        segments.append(np.array([[ye[i], ze[j]], [ye[i + 1], ze[j]]]))
    return segments


def _edges(v: np.ndarray) -> np.ndarray:
    """Cell edges of centres ``v``: midpoints, and half a step beyond the ends."""
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _cells(mask: np.ndarray, y: np.ndarray, z: np.ndarray) -> list[np.ndarray]:
    """The rectangles of the cells in ``mask``."""
    ye, ze = _edges(y), _edges(z)
    return [np.array([[ye[i], ze[j]], [ye[i + 1], ze[j]], [ye[i + 1], ze[j + 1]], [ye[i], ze[j + 1]]])
            for i, j in zip(*np.nonzero(mask))]


PANELS = [
    ("cond_A", "cond(A)", 1.0, "log"),
    ("deflection_m", "|(dy, dz)| under W (um)", 1e6, "log"),
    ("dphi_rad", "|dphi| under W (urad)", 1e6, "abs-log"),
    ("k_free_min_N_per_m", "smaller translational stiffness,\nrotation free: eig. of inv(C_yz) (N/m)", 1.0, "log"),
    ("k_free_max_N_per_m", "larger translational stiffness,\nrotation free: eig. of inv(C_yz) (N/m)", 1.0, "log"),
    ("fem_vs_analytic", "|FE - analytic|, relative to the map's scale", 1.0, "log"),
]
"""The panels of the map: field, title, factor to the unit shown, colour scale."""

POINT_TITLES = {"k_free_min_N_per_m": "smaller translational stiffness,\neig. of K (N/m)",
                "k_free_max_N_per_m": "larger translational stiffness,\neig. of K (N/m)"}
"""The stiffness panels' titles for a point platform (two legs), where K = inv(C) is 2x2."""


def figure_maps(result: SweepResult):
    """Heatmaps of the workspace fields, the reachable boundary and the near-singular and
    singular cells drawn on the cell edges."""
    if result.case.spatial:  # a spatial machine's map: its own module
        return spatial_workspace.figure_maps(result)
    import matplotlib.colors as mcolors
    from matplotlib.collections import LineCollection, PolyCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    plt = pyplot()
    case, study = result.case, result.case.study
    y, z = study.grid
    shape = (len(y), len(z))
    fields = grid_fields(result)
    reachable = fields["reachable"].reshape(shape) > 0
    near = near_singular(result).reshape(shape)
    with np.errstate(invalid="ignore"):
        singular = (np.isfinite(result.condition) & ~result.valid).reshape(shape)
    large = (small_displacement.sweep_flags(result) == 0.0).reshape(shape)
    panels = [p for p in PANELS if p[0] in fields]
    if machine_of(case).n_dof == 2:  # a point platform: C_yz is C, no rotation to free
        panels = [(key, POINT_TITLES.get(key, title), factor, scale) for key, title, factor, scale in panels]
    ny_over_nz = float(np.ptp(_edges(z))) / max(float(np.ptp(_edges(y))), 1e-300)
    fig, axes = plt.subplots(2, 3, figsize=(15, min(max(2 * 4.2 * ny_over_nz + 2.4, 5.0), 14.0)), dpi=110)
    fig.subplots_adjust(left=0.05, right=0.93, top=0.88, bottom=0.11, wspace=0.5, hspace=0.35)
    for ax, (key, title, factor, scale) in zip(axes.ravel(), panels):
        values = factor * fields[key].reshape(shape)
        if scale == "abs-log":
            values = np.abs(values)
        positive = values[np.isfinite(values) & (values > 0)]
        norm = None
        if scale in ("log", "abs-log") and positive.size and positive.max() > 30 * positive.min():
            values = np.where(values > 0, values, np.nan)  # a log scale where the values span decades
            norm = mcolors.LogNorm(vmin=float(positive.min()), vmax=float(positive.max()))
        mesh = ax.pcolormesh(y, z, values.T, shading="nearest", cmap="viridis", norm=norm)
        fig.colorbar(mesh, cax=ax.inset_axes([1.03, 0.0, 0.045, 1.0]))  # exactly the panel's height
        if singular.any():
            ax.add_collection(PolyCollection(_cells(singular, y, z), facecolor="0.35", edgecolor="none"))
        if near.any():
            ax.add_collection(PolyCollection(_cells(near, y, z), facecolor="none", edgecolor="tab:red", hatch="///",
                                             linewidth=0.0))
            ax.add_collection(LineCollection(cell_edges(near, y, z), colors="tab:red", linewidths=1.0))
        if large.any():
            ax.add_collection(PolyCollection(_cells(large, y, z), facecolor="none", edgecolor="tab:orange",
                                             hatch="xx", linewidth=0.0))
            ax.add_collection(LineCollection(cell_edges(large, y, z), colors="tab:orange", linewidths=1.2))
        if not reachable.all():
            ax.add_collection(LineCollection(cell_edges(reachable, y, z), colors="k", linewidths=1.5))
        ax.set_title(title, fontsize=10, pad=14)
        ax.set_xlabel("y (m)")
        ax.set_ylabel("z (m)")
        ax.set_aspect("equal")
        ax.set_xlim(_edges(y)[[0, -1]])
        ax.set_ylim(_edges(z)[[0, -1]])
    for ax in axes.ravel()[len(panels):]:
        ax.axis("off")
    W = case.wrench
    fig.suptitle(f"{case.name}\n{study.description}; W = {wrench_text(W)} at P; bars: {machine_of(case).bar_model}",
                 fontsize=11)
    handles = [Line2D([], [], color="k", lw=1.5, label="reachable boundary (blank beyond: out of reach)")]
    if near.any():
        handles.append(Patch(facecolor="none", edgecolor="tab:red", hatch="///",
                             label=f"near-singular: cond(A) > {study.near_singular_condition:g}"))
    if singular.any():
        handles.append(Patch(facecolor="0.35", label=f"singular: cond(A) > {case.max_condition:.0e} (refused)"))
    if large.any():
        sd = small_displacement.limits(machine_of(case).length_scale)
        handles.append(Patch(facecolor="none", edgecolor="tab:orange", hatch="xx",
                             label=f"beyond small displacements: |(dy, dz)| > {100 * sd['limit_fraction']:g} % of "
                                   f"L = {sd['length_m']:.3g} m or |dphi| > {sd['limit_deg']:g} deg"))
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=9, frameon=False)
    return fig


def plot_maps(path, result: SweepResult, fmt: str):
    return save(figure_maps(result), path, fmt)
