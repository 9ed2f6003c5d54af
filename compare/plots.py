"""The deformed machine as a PNG (matplotlib), magnified by a stated factor."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fem.vtk import KIND, to_mesh

from .figures import pyplot, save


def auto_scale(displacement: np.ndarray, size: float) -> float:
    """A magnification 10^x (x to one decimal) that draws the largest displacement at ~6 % of ``size``."""
    peak = float(np.max(np.abs(displacement)))
    if peak <= 0:
        return 1.0
    return 10 ** (round(math.log10(0.06 * size / peak) * 10) / 10)


def plot_machine(path: str | Path, result, scale: float | None = None, fmt: str = "png") -> tuple[Path, float]:
    """Draw the undeformed and deformed machine of a :class:`compare.run.CaseResult`.

    Returns the path written and the magnification used.
    """
    plt = pyplot()

    case, fem = result.case, result.fem
    frame, solution = fem.frames[0], fem.solutions[0]
    mesh = to_mesh(solution, case=3, points_per_element=12)
    yz = mesh.points[:, 1:]
    uv = mesh.point_data["displacement"][:, 1:]
    a = case.params.a
    scale = scale or auto_scale(uv, 2 * a)
    deformed = yz + scale * uv
    pts = result.analytic.config.points
    q = result.analytic.config.q[0]

    fig, ax = plt.subplots(figsize=(8, 8), dpi=120)
    z_lo = min(q[0], q[1], pts["P"][0, 1]) - 0.25
    z_hi = max(q[0], q[1], pts["C"][0, 1]) + 0.25
    for y in (-a, a):
        ax.plot([y, y], [z_lo, z_hi], color="0.55", lw=6, solid_capstyle="butt", zorder=0)
    n = frame.nodes
    zc = deformed[n["N3"], 1]
    ax.plot([-a, a], [zc, zc], color="0.75", lw=3, zorder=0, label="guide rod (rigid, slides on the rails)")
    ax.fill(*yz[[n["A"], n["C"], n["B"]]].T, fc="none", ec="0.6", ls="--", lw=1, zorder=1)

    F = np.asarray(mesh.cell_data["N"], dtype=object)
    for block, kinds, N in zip(mesh.cells, mesh.cell_data["kind"], F):
        kind = int(kinds[0])
        if block.type != "line":
            continue
        for cell, axial in zip(block.data, N):
            ax.plot(*yz[cell].T, color="0.6", lw=1, ls="--", zorder=1)
            if kind == KIND["beam"]:
                color = "tab:red" if axial > 0 else "tab:blue"
                ax.plot(*deformed[cell].T, color=color, lw=3, zorder=3)
            elif kind == KIND["constraint"]:
                ax.plot(*deformed[cell].T, color="k", lw=2, zorder=2)
    tri = deformed[[n["A"], n["C"], n["B"]]]
    ax.fill(*tri.T, color="0.85", ec="k", lw=1.5, zorder=2, label="platform (rigid)")
    for name in ("N1", "N2", "N3"):
        ax.plot(*deformed[n[name]], "s", color="tab:green", ms=10, zorder=4)
    for name in ("P", "A", "B", "C", "R1", "R2", "N1", "N2"):
        ax.annotate(name, deformed[n[name]], xytext=(6, 6), textcoords="offset points", fontsize=10, zorder=5)
    forces = result.analytic.joint_forces[0]
    for chain, corner, force in ((1, "A", forces[0]), (2, "B", forces[1])):
        mid = 0.5 * (deformed[n[f"R{chain}"]] + deformed[n[corner]])
        kind = "tension" if force > 0 else "compression"
        ax.annotate(f"bar {chain}: {force:+.1f} N ({kind})", mid, xytext=(8, -4), textcoords="offset points",
                    fontsize=9, color="tab:red" if force > 0 else "tab:blue")
    W = case.wrench
    if np.hypot(W[0], W[1]) > 0:
        P = deformed[n["P"]]
        arrow = 0.15 * np.array(W[:2]) / np.hypot(W[0], W[1])
        ax.annotate("", P + arrow, P, arrowprops=dict(arrowstyle="->", color="tab:purple", lw=2), zorder=6)
        ax.annotate(f"W = ({W[0]:g} N, {W[1]:g} N, {W[2]:g} N m)", P + arrow, xytext=(4, 10),
                    textcoords="offset points", color="tab:purple", fontsize=9,
                    bbox=dict(fc="white", ec="none", alpha=0.8))
    ax.plot([], [], color="tab:red", lw=3, label="bar in tension (deformed)")
    ax.plot([], [], color="tab:blue", lw=3, label="bar in compression (deformed)")
    ax.plot([], [], color="0.6", lw=1, ls="--", label="undeformed")
    ax.plot([], [], "s", color="tab:green", label="nuts / carriage on motor springs")
    d = result.fem.displacement[0]
    ax.set_title(f"{case.name}\nFE deformed shape, displacements magnified x {scale:.3g} (10^{math.log10(scale):.1f})\n"
                 f"P moves dy = {d[0]:.4e} m, dz = {d[1]:.4e} m, dphi = {math.degrees(d[2]):.4e} deg", fontsize=10)
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower center", fontsize=8, ncol=2, bbox_to_anchor=(0.5, -0.25))
    fig.tight_layout()
    return save(fig, path, fmt), scale
