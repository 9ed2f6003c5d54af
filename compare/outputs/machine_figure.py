"""The deformed machine as a PNG (matplotlib), magnified by a stated factor."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fem.vtk import KIND, to_mesh

from compare.outputs.figures import DRAWN_FRACTION, auto_scale, pyplot, save, scale_text  # noqa: F401 (re-exported)

def plot_machine(path: str | Path, result, scale: float | None = None, fmt: str = "png") -> tuple[Path, float]:
    """Draw the undeformed and deformed machine of a :class:`compare.studies.pose.CaseResult` to ``path``.

    Returns the path written and the magnification used.
    """
    fig, scale = figure_machine(result, scale)
    return save(fig, path, fmt), scale


def figure_machine(result, scale: float | None = None):
    """The undeformed and deformed machine: (figure, magnification)."""
    if result.case.machine is not None:  # any described machine
        from compare.outputs.described_figure import figure_machine as figure_described

        return figure_described(result, scale)
    plt = pyplot()

    case, fem = result.case, result.fem
    frame, solution = fem.frames[0], fem.solutions[0]
    per = 12  # Hermite sub-segments drawn per beam element
    mesh = to_mesh(solution, case=3, points_per_element=per)
    yz = mesh.points[:, 1:]
    uv = mesh.point_data["displacement"][:, 1:]
    a = case.params.a
    scale = scale or auto_scale(uv, 2 * a)
    deformed = yz + scale * uv
    pts = result.analytic.config.points
    q = result.analytic.config.q[0]
    n = frame.nodes
    nodes = np.asarray(frame.model.nodes)

    z_lo = min(q[0], q[1], pts["P"][0, 1], pts["B"][0, 1], pts["A"][0, 1]) - 0.12
    z_hi = max(q[0], q[1], pts["C"][0, 1]) + 0.12
    width = 2 * a + 0.3
    height = z_hi - z_lo
    fig_w = 7.0
    fig, ax = plt.subplots(figsize=(fig_w, min(max(fig_w * height / width, 4.0), 9.0) + 1.6), dpi=120,
                           layout="constrained")
    for y in (-a, a):
        ax.plot([y, y], [z_lo, z_hi], color="0.55", lw=6, solid_capstyle="butt", zorder=0)
    zc = deformed[n["N3"], 1]
    ax.plot([-a, a], [zc, zc], color="0.78", lw=3, zorder=0, label="guide rod (rigid, slides on the rails)")

    # undeformed: each beam element and link as one straight dashed segment
    for i, j, *_ in frame.model.beams:
        ax.plot(*nodes[[i, j]].T, color="0.45", lw=1, ls=(0, (4, 3)), zorder=1)
    ax.fill(*nodes[[n["A"], n["C"], n["B"]]].T, fc="none", ec="0.45", ls=(0, (4, 3)), lw=1, zorder=1)
    for m in ("N1", "N2"):
        ax.plot(*nodes[[n[m], n["R" + m[1]]]].T, color="0.45", lw=1, ls=(0, (4, 3)), zorder=1)

    forces = result.fem.joint_forces[0]
    axial = {1: forces[0], 2: forces[1]}
    for block, kinds in zip(mesh.cells, mesh.cell_data["kind"]):
        kind = int(kinds[0])
        if block.type != "line":
            continue
        for cell in block.data:
            if kind == KIND["constraint"]:
                ax.plot(*deformed[cell].T, color="k", lw=2, zorder=2)
    for chain, corner in ((1, "A"), (2, "B")):
        color = "tab:red" if axial[chain] > 0 else "tab:blue"
        elements = frame.bar_elements[f"bar_{chain}"]
        for e in elements:  # to_mesh puts the per + 1 points of beam e after the nodes
            rows = len(nodes) + e * (per + 1) + np.arange(per + 1)
            ax.plot(*deformed[rows].T, color=color, lw=3, zorder=3, solid_capstyle="round")
        kind = "tension" if axial[chain] > 0 else "compression"
        ax.plot([], [], color=color, lw=3, label=f"bar {chain}: {axial[chain]:+.1f} N ({kind}), deformed")
    tri = deformed[[n["A"], n["C"], n["B"]]]
    ax.fill(*tri.T, color="0.88", ec="k", lw=1.5, zorder=2, label="platform (rigid), deformed")
    for name in ("N1", "N2", "N3"):
        ax.plot(*deformed[n[name]], "s", color="tab:green", ms=9, zorder=4)

    W = case.wrench
    P = deformed[n["P"]]
    arrow = np.array(W[:2]) / np.hypot(W[0], W[1]) if np.hypot(W[0], W[1]) > 0 else np.zeros(2)
    centre = tri.mean(axis=0)
    for name in ("A", "B", "C", "R1", "R2", "N1", "N2"):
        away = deformed[n[name]] - centre
        away = away / (np.hypot(*away) or 1.0)
        ax.annotate(name, deformed[n[name]], xytext=tuple(10 * away + np.array([-3, -4])), textcoords="offset points",
                    fontsize=10, zorder=5)
    p_dir = -arrow if np.any(arrow) else np.array([0.0, -1.0])
    ax.annotate("P", P, xytext=tuple(12 * p_dir + np.array([-3, -5])), textcoords="offset points", fontsize=10,
                zorder=5)
    if np.any(arrow):
        length = 0.12
        ax.annotate("", P + length * arrow, P, arrowprops=dict(arrowstyle="-|>", color="tab:purple", lw=2), zorder=6)
        ax.annotate("W", P + length * arrow, xytext=tuple(8 * arrow + np.array([-3, -4])), textcoords="offset points",
                    color="tab:purple", fontsize=10, zorder=6)
    ax.plot([], [], color="k", lw=2, label="nut offsets and joints (rigid), deformed")
    ax.plot([], [], color="0.45", lw=1, ls=(0, (4, 3)), label="undeformed")
    ax.plot([], [], "s", color="tab:green", label="nuts / carriage on the motor springs")
    d = result.fem.displacement[0]
    ax.set_title(f"{case.name}\nFE deformed shape, displacements {scale_text(scale)}; bars: {case.params.bar_model}\n"
                 f"W = ({W[0]:g} N, {W[1]:g} N, {W[2]:g} N m) at P: dy = {d[0]:.4e} m, dz = {d[1]:.4e} m, "
                 f"dphi = {math.degrees(d[2]):.4e} deg", fontsize=9)
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_xlim(-a - 0.15, a + 0.15)
    ax.set_ylim(z_lo, z_hi)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    fig.legend(loc="outside lower center", fontsize=8, ncol=2, frameon=False)
    return fig, scale
