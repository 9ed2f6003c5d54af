"""Figures and VTK of the stiffness indices (docs/reading-results.md): index maps with
compliance-ellipse glyphs and the largest regular workspace drawn on them; along a trajectory,
the ellipses along the path and the indices against the path parameter."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from analytic.indices import compliance_ellipse

from compare.outputs.figures import pyplot, save

GLYPHS = 9
"""Ellipse glyphs per map side (a sub-grid of the map) or along a path."""


def _ellipse(centre, major, minor, angle, scale, n=60):
    t = np.linspace(0, 2 * np.pi, n)
    x, y = scale * major * np.cos(t), scale * minor * np.sin(t)
    c, s = np.cos(angle), np.sin(angle)
    return np.column_stack([centre[0] + c * x - s * y, centre[1] + s * x + c * y])


def _glyph_scale(majors: np.ndarray, spacing: float) -> float:
    """m drawn per m/N: the 80th percentile of the glyphs' major semi-axes at 0.4 of the glyph
    spacing (the few most compliant points, near a singularity, draw larger than their cell)."""
    finite = majors[np.isfinite(majors)]
    peak = float(np.percentile(finite, 80)) if finite.size else 0.0
    return 0.4 * spacing / peak if peak > 0 else 1.0


def _scale_text(scale: float) -> str:
    return f"glyphs: the compliance ellipse, semi-axes = eigenvalues of C_tt (m/N) x {scale:.3g} m per (m/N)"


def figure_map(result, summary: dict):
    """2 x 2 panels: k_trans_min with ellipse glyphs, worst-case deflection with the spec and the
    regular workspace, kh_condition, k_rot -- analytic model; invalid points blank."""
    import matplotlib.colors as mcolors
    from matplotlib.patches import Circle, Rectangle

    from compare.studies.indices import sweep_local

    plt = pyplot()
    case, study = result.case, result.case.study
    y, z = study.grid
    shape = (len(y), len(z))
    local = sweep_local(result)["analytic"]
    panels = [("k_trans_min", "smaller translational stiffness, rotation free (N/m)", 1.0),
              ("worst_deflection", "worst-case |dP| under the spec (um)", 1e6),
              ("kh_condition", "condition number of the homogenized K", 1.0),
              ("k_rot", "rotational stiffness 1 / C_phiphi (N m/rad)", 1.0)]
    if "k_rot" not in local:  # a point platform: no rotation; its larger stiffness instead
        panels[0] = ("k_trans_min", "smaller translational stiffness, eig. of K (N/m)", 1.0)
        panels[-1] = ("k_trans_max", "larger translational stiffness, eig. of K (N/m)", 1.0)
    aspect = float(np.ptp(z)) / max(float(np.ptp(y)), 1e-300)
    fig, axes = plt.subplots(2, 2, figsize=(12, min(max(2 * 5.0 * aspect + 2.5, 6.0), 15.0)), dpi=110)
    fig.subplots_adjust(left=0.07, right=0.92, top=0.86, bottom=0.12, wspace=0.45, hspace=0.35)
    rw = summary.get("regular_workspace")
    spec = summary["spec"]
    C = result.full(result.analytic.compliance) if len(result.analytic.compliance) else None
    for ax, (key, title, factor) in zip(axes.ravel(), panels):
        values = factor * local[key].reshape(shape)
        positive = values[np.isfinite(values) & (values > 0)]
        norm = None
        if positive.size and positive.max() > 10 * positive.min():
            norm = mcolors.LogNorm(vmin=float(positive.min()), vmax=float(positive.max()))
            values = np.where(values > 0, values, np.nan)
        mesh = ax.pcolormesh(y, z, values.T, shading="nearest", cmap="viridis", norm=norm)
        fig.colorbar(mesh, cax=ax.inset_axes([1.03, 0.0, 0.045, 1.0]))
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("y (m)")
        ax.set_ylabel("z (m)")
        ax.set_aspect("equal")
        half_y = 0.5 * (y[1] - y[0]) if len(y) > 1 else 0.5
        half_z = 0.5 * (z[1] - z[0]) if len(z) > 1 else 0.5
        ax.set_xlim(y[0] - half_y, y[-1] + half_y)
        ax.set_ylim(z[0] - half_z, z[-1] + half_z)
        if key == "worst_deflection" and spec.get("max_deflection"):
            ax.contour(y, z, (local[key].reshape(shape)).T, levels=[spec["max_deflection"]], colors="w",
                       linewidths=1.2, linestyles="--")
            ax.plot([], [], "w--", label=f"the spec's limit {spec['max_deflection'] * 1e6:g} um")
            ax.legend(loc="upper right", fontsize=7, facecolor="0.5", labelcolor="w", framealpha=0.6)
        if rw and key in ("k_trans_min", "worst_deflection"):
            if rw["circle"]["centre"]:
                ax.add_patch(Circle(rw["circle"]["centre"], rw["circle"]["radius"], fill=False, ec="tab:red", lw=1.8))
            if rw["square"]["centre"]:
                side = rw["square"]["side"]
                c = np.array(rw["square"]["centre"])
                ax.add_patch(Rectangle(c - side / 2, side, side, fill=False, ec="tab:orange", lw=1.8))
    if C is not None:  # ellipse glyphs on a sub-grid of the first panel
        ax = axes.ravel()[0]
        iy = np.unique(np.linspace(0, len(y) - 1, min(GLYPHS, len(y))).round().astype(int))
        iz = np.unique(np.linspace(0, len(z) - 1, min(GLYPHS, len(z))).round().astype(int))
        picks = [(i, j) for i in iy for j in iz if result.valid.reshape(shape)[i, j]]
        if picks:
            flat = [i * len(z) + j for i, j in picks]
            e = compliance_ellipse(C[flat])
            spacing = min(np.ptp(y) / max(len(iy) - 1, 1), np.ptp(z) / max(len(iz) - 1, 1)) if len(iy) > 1 else 1.0
            scale = _glyph_scale(e["major"], spacing)
            off = 0
            for k, (i, j) in enumerate(picks):
                if not scale * e["major"][k] <= 1.5 * spacing:  # off scale (near a singularity): a cross
                    ax.plot(y[i], z[j], "x", color="w", ms=6)
                    off += 1
                    continue
                ax.plot(*_ellipse((y[i], z[j]), e["major"][k], e["minor"][k], e["angle"][k], scale).T, color="w", lw=0.9)
            note = _scale_text(scale) + (f"; x: {off} glyphs off that scale" if off else "")
            ax.text(0.0, -0.2, note, transform=ax.transAxes, fontsize=8)
    W = case.wrench
    lines = [f"{case.name}", f"{study.description}; stiffness indices, analytic model (FE agrees to "
             f"{_largest_rel(summary):.1e})", _spec_text(spec)]
    if rw:
        lines.append(f"largest regular workspace: circle r = {rw['circle']['radius']:.4g} m (red), square side "
                     f"{rw['square']['side']:.4g} m (orange)")
    del W
    fig.suptitle("\n".join(lines), fontsize=10)
    return fig


def _largest_rel(summary: dict) -> float:
    rel = [e["relative_difference"] for e in summary.get("indices", {}).values() if e.get("relative_difference") is not None]
    return max(rel) if rel else math.nan


def _spec_text(spec: dict) -> str:
    from compare.studies.indices import spec_line

    return spec_line(spec).replace("\n", " ")


def figure_path(result, summary: dict):
    """The path with the compliance ellipses along it, and the indices against the path parameter."""
    from compare.studies.indices import sweep_local

    plt = pyplot()
    case, study = result.case, result.case.study
    local = sweep_local(result)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 6), dpi=110, layout="constrained")
    poses = result.poses
    loop = np.vstack([poses[:, :2], poses[:1, :2]]) if study.parameter_label.startswith("angle") else poses[:, :2]
    ax.plot(loop[:, 0], loop[:, 1], "k-", lw=1)
    valid = np.flatnonzero(result.valid)
    if valid.size:
        picks = valid[np.unique(np.linspace(0, valid.size - 1, min(2 * GLYPHS, valid.size)).round().astype(int))]
        C = result.full(result.analytic.compliance)[picks]
        e = compliance_ellipse(C)
        span = float(np.ptp(poses[:, :2], axis=0).max()) or 1.0
        scale = _glyph_scale(e["major"], span / max(len(picks), 1) * 1.5)
        for k, i in enumerate(picks):
            ax.plot(*_ellipse(poses[i, :2], e["major"][k], e["minor"][k], e["angle"][k], scale).T, color="tab:blue", lw=1)
        ax.set_title(f"compliance ellipses along the path (analytic)\n{_scale_text(scale)}", fontsize=8)
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    x = study.parameter
    for model, style in (("analytic", "-"), ("fem", "o")):
        if model not in local:
            continue
        for name, color in (("k_trans_min", "tab:blue"), ("k_trans_max", "tab:green"), ("kh_min", "tab:purple")):
            bx.plot(x, local[model][name], style, color=color, ms=3, mfc="none",
                    label=f"{name} ({model})" if model == "analytic" or name == "k_trans_min" else None)
    bx.set_xlabel(study.parameter_label)
    bx.set_ylabel("stiffness (N/m)")
    bx.set_yscale("log")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=8)
    bx.set_title("translational stiffness (rotation free) and the homogenized K's smallest eigenvalue", fontsize=8)
    fig.suptitle(f"{case.name}\n{study.description}; {_spec_text(summary['spec'])}", fontsize=9)
    return fig


def plot_indices(path, result, summary: dict, fmt: str):
    """The indices' figure of a study: a spatial machine's by
    :func:`compare.studies.spatial_indices_figures.figure_indices` (never a planar figure of a
    6 x 6 compliance)."""
    if result.case.spatial:
        from compare.studies.spatial_indices_figures import figure_indices

        return save(figure_indices(result, summary), path, fmt)
    fig = figure_map(result, summary) if result.case.study.kind == "workspace" else figure_path(result, summary)
    return save(fig, path, fmt)


def write_indices_vtu(path: str | Path, result, field_data: dict | None = None) -> Path:
    """The valid points of a study as VTK vertices (a polyline along a trajectory) with every
    local index of both models as point data (NaN where an index is not defined there) and the
    compliance ellipse C_tt as a 3 x 3 tensor (x row and column zero) for ParaView's Tensor
    Glyph; ``field_data`` as :func:`fem.vtk.write_mesh`."""
    import meshio

    from fem.vtk import write_mesh

    from compare.studies.indices import sweep_local

    if result.case.spatial:  # P's positions in space, the 3 x 3 ellipsoid tensors
        from compare.studies.spatial_indices_figures import write_indices_vtu as spatial_vtu

        return spatial_vtu(path, result, field_data)
    path = Path(path)
    index = np.flatnonzero(result.valid)
    points = np.column_stack([np.zeros(len(index)), result.poses[index, :2]])
    cells = [("vertex", index.reshape(-1, 1) * 0 + np.arange(len(index)).reshape(-1, 1))]
    if result.case.study.kind == "trajectory" and len(index) > 1:
        cells.append(("line", np.column_stack([np.arange(len(index) - 1), np.arange(1, len(index))])))
    data = {"phi_rad": result.poses[index, 2], "point_index": index.astype(float)}
    if result.analytic.compliance.shape[-1] == 2:  # a point platform has no orientation
        del data["phi_rad"]
    for model, values in sweep_local(result).items():
        for name, v in values.items():
            data[f"{name}_{model}"] = np.where(np.isfinite(v[index]), v[index], np.nan)  # unknown: NaN, never 0
        analysis = result.analytic if model == "analytic" else result.fem
        C_tt = analysis.compliance[:, :2, :2]
        tensor = np.zeros((len(index), 3, 3))
        tensor[:, 1:, 1:] = 0.5 * (C_tt + np.swapaxes(C_tt, 1, 2))
        data[f"compliance_ellipse_{model}"] = tensor.reshape(-1, 9)
    return write_mesh(path, meshio.Mesh(points, cells, point_data=data), field_data)
