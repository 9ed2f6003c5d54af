"""The deformed shape of a spatial machine (6-UPS, 6-PUS, 6-RUS) as a 3D figure (matplotlib):
the ground points, the PUS rails and the RUS crank axes, the legs' beams as deformed Hermite
curves (bars and rods coloured by tension or compression, cranks, UPS drives), the joints and
rigid links, the platform polygon, undeformed (dashed) and deformed magnified by a factor the
title states; equal scaling on the three axes (m).

The factor is the smaller of :func:`compare.outputs.figures.auto_scale`'s for the displacements
(the largest drawn at about 8 % of the machine's size) and for the rotations (the largest drawn
at about 0.08 rad): a small rotation magnified to a finite one would stretch the rigid platform
and the cranks, since the drawing adds the magnified displacements linearly."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fem.space.vtk import to_mesh
from fem.vtk import KIND

from compare.casefiles.axes import DEFLECTION_NAMES
from compare.outputs.figures import auto_scale, pyplot, save, scale_text
from compare.outputs.table import wrench_text

PER_ELEMENT = 12
"""Hermite sub-segments drawn per beam element."""
UNDEFORMED = dict(color="0.5", lw=0.9, ls="--")


def plot_spatial_machine(path: str | Path, result, scale: float | None = None,
                         fmt: str = "png") -> tuple[Path, float]:
    """Draw the undeformed and deformed spatial machine of a
    :class:`compare.studies.pose.CaseResult` to ``path``; returns the path and the magnification."""
    fig, scale = figure_spatial_machine(result, scale)
    return save(fig, path, fmt), scale


def platform_polygon(points: np.ndarray) -> np.ndarray:
    """The order of ``points`` (k, 3) around their centroid in their best-fitting plane (a
    polygon through them, for k >= 3).

    >>> square = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]])
    >>> order = platform_polygon(square)  # every side sqrt(2), no diagonal
    >>> np.linalg.norm(np.diff(square[np.r_[order, order[:1]]], axis=0), axis=1).round(6).tolist()
    [1.414214, 1.414214, 1.414214, 1.414214]
    """
    centred = points - points.mean(axis=0)
    _, _, axes = np.linalg.svd(centred)
    u, v = centred @ axes[0], centred @ axes[1]
    return np.argsort(np.arctan2(v, u))


def equal_box(ax, points: np.ndarray, margin: float = 0.04, flattest: float = 0.3, zoom: float = 1.0) -> None:
    """Limits and box aspect of a 3D axes so that a metre is as long on x, y and z: the box of
    ``points`` (k, 3) with a margin, no side shorter than ``flattest`` times the longest."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    longest = float(max(np.max(hi - lo), 1e-9))
    sides = np.maximum(hi - lo, flattest * longest) + 2 * margin * longest
    centre = (lo + hi) / 2
    ax.set_xlim(centre[0] - sides[0] / 2, centre[0] + sides[0] / 2)
    ax.set_ylim(centre[1] - sides[1] / 2, centre[1] + sides[1] / 2)
    ax.set_zlim(centre[2] - sides[2] / 2, centre[2] + sides[2] / 2)
    ax.set_box_aspect(tuple(sides), zoom=zoom)


def _guides(machine, pts: dict, size: float) -> list[tuple[str, np.ndarray]]:
    """(kind, (2, 3) segment): each PUS leg's rail over the slider's travel to this pose and
    each RUS crank's axis through its centre."""
    out = []
    for k, leg in enumerate(machine.legs):
        base = pts[f"leg{k}.base"]
        if leg.type == "PUS":
            e = np.asarray(leg.rail, dtype=float)
            q = float((pts[f"leg{k}.slider"] - base) @ e)
            out.append(("rail", base + np.outer([min(q, 0.0) - 0.1 * size, max(q, 0.0) + 0.1 * size], e)))
        elif leg.type == "RUS":
            a = np.asarray(leg.axis, dtype=float)
            out.append(("crank axis", base + np.outer([-0.08 * size, 0.08 * size], a)))
    return out


def _beam_rows(n_nodes: int, element: int) -> np.ndarray:
    """The rows of :func:`fem.space.vtk.to_mesh`'s points along beam ``element``."""
    return n_nodes + element * (PER_ELEMENT + 1) + np.arange(PER_ELEMENT + 1)


def _lines(ax, polylines: list, label: str | None = None, color="k", lw: float = 1.0, ls="-",
           alpha: float = 1.0, zorder: float = 1) -> None:
    """``polylines`` (each (k, 3), m) as one collection, drawn at ``zorder`` (the figure layers
    its parts instead of sorting them by depth), with a legend entry ``label``."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    if not polylines:
        return
    ax.add_collection3d(Line3DCollection(polylines, colors=color, linewidths=lw, linestyles=ls, alpha=alpha,
                                         capstyle="round", zorder=zorder))
    if label:
        ax.plot([], [], color=color, lw=lw, ls=ls, alpha=alpha, label=label)


def _draw_legs(ax, frame, fem, deformed: np.ndarray, n_nodes: int) -> None:
    """The beams of every leg, deformed: bars and rods by the sign of the leg's force, cranks,
    UPS drives."""
    forces = fem.joint_forces[0]
    drawn: dict[tuple[str, str], list] = {}
    for group, elements in frame.groups.items():
        part, k = group.rsplit("_", 1)
        if part == "bar":
            key = ("bar / rod in tension, deformed", "tab:red") if forces[int(k) - 1] > 0 else (
                "bar / rod in compression, deformed", "tab:blue")
        else:
            key = ("crank (bends and twists), deformed", "tab:orange") if part == "crank" else (
                "UPS drive (axial spring), deformed", "tab:green")
        drawn.setdefault(key, []).extend(deformed[_beam_rows(n_nodes, e)] for e in elements)
    for (label, color), polylines in sorted(drawn.items()):
        _lines(ax, polylines, label, color, lw=2.4, zorder=3)


def _title(case, fem, scale: float) -> str:
    d = fem.displacement[0]
    names = DEFLECTION_NAMES[6]
    moves = ", ".join(f"{n} = {v:.3e} m" for n, v in zip(names[:3], d[:3]))
    turns = ", ".join(f"{n} = {math.degrees(v):.3e} deg" for n, v in zip(names[3:], d[3:]))
    return (f"{case.name}\nFE deformed shape, displacements {scale_text(scale)} (undeformed dashed)\n"
            f"W = {wrench_text(case.wrench)} at P\n{moves}\n{turns}")


def _draw_platform(ax, machine, frame, nodes: np.ndarray, deformed: np.ndarray) -> None:
    """The platform polygon through the legs' platform points: undeformed dashed, deformed filled."""
    index = np.array([frame.nodes[name] for name in dict.fromkeys(leg.platform_point for leg in machine.legs)])
    draw_platform_nodes(ax, index, nodes, deformed)


def draw_platform_nodes(ax, index: np.ndarray, nodes: np.ndarray, deformed: np.ndarray) -> None:
    """The rigid platform polygon through the nodes ``index`` (k,) (nothing for k < 3) of
    ``nodes`` and ``deformed`` (n, 3): undeformed dashed, deformed filled."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    if len(index) < 3:
        return
    index = index[platform_polygon(nodes[index])]
    ax.plot(*np.vstack([nodes[index], nodes[index[:1]]]).T, **UNDEFORMED, zorder=1)
    ax.add_collection3d(Poly3DCollection([deformed[index]], facecolor="0.75", edgecolor="k", lw=1.2, alpha=0.45,
                                         zorder=2))
    ax.plot([], [], color="0.75", lw=6, alpha=0.6, label="platform (rigid), deformed")


def _draw_markers(ax, case, frame, nodes: np.ndarray, deformed: np.ndarray, size: float) -> np.ndarray:
    """The legs' ground nodes numbered 1 .. 6, the PUS sliders, P and the force's direction;
    returns the ground nodes' positions (n_legs, 3)."""
    machine = case.machine
    ground = nodes[[frame.nodes[f"leg{k}.ground"] for k in range(machine.n_legs)]]
    ax.scatter(*ground.T, marker="^", s=55, color="k", depthshade=False,
               label=f"legs' ground nodes (fixed), leg 1-{machine.n_legs}", zorder=4)
    for k, x in enumerate(ground):
        ax.text(*(x + np.array([0.0, 0.0, -0.045 * size])), str(k + 1), fontsize=9, ha="center", va="top")
    sliders = [frame.nodes[f"leg{k}.slider"] for k, leg in enumerate(machine.legs) if leg.type == "PUS"]
    if sliders:
        ax.scatter(*deformed[sliders].T, marker="s", s=40, color="tab:green", depthshade=False, zorder=4,
                   label="sliders on their drive springs, deformed")
    draw_tool_point(ax, deformed[frame.nodes["P"]], case.wrench, size)
    return ground


def draw_tool_point(ax, P: np.ndarray, wrench, size: float) -> None:
    """The tool point P (3,) as a star and the direction of the force of ``wrench`` (6,) at it,
    an arrow of 0.18 ``size`` (m)."""
    ax.scatter(*P, marker="*", s=140, color="tab:purple", depthshade=False, label="tool point P, deformed", zorder=5)
    force = np.asarray(wrench[:3], dtype=float)
    if np.linalg.norm(force) > 0:
        arrow = 0.18 * size * force / np.linalg.norm(force)
        ax.quiver(*P, *arrow, color="tab:purple", lw=2, arrow_length_ratio=0.25)
        ax.plot([], [], color="tab:purple", lw=2, label="force of the wrench at P (direction)")


def figure_spatial_machine(result, scale: float | None = None):
    """The undeformed and deformed spatial machine: (figure, magnification)."""
    from compare.models.spatial_fem import LOAD_CASES

    plt = pyplot()
    case, fem = result.case, result.fem
    machine, frame, solution = case.machine, fem.frames[0], fem.solutions[0]
    mesh = to_mesh(solution, case=LOAD_CASES.index("wrench"), points_per_element=PER_ELEMENT)
    nodes = np.asarray(frame.model.nodes, dtype=float).reshape(-1, 3)
    n_nodes = len(nodes)
    pts = {name: np.asarray(x[0], dtype=float) for name, x in result.analytic.config.points.items()}
    size = float(max(np.ptp(nodes, axis=0).max(), 1e-9))
    U = mesh.point_data["displacement"]
    scale = scale or min(auto_scale(U, size), auto_scale(mesh.point_data["rotation"], 1.0))
    deformed = mesh.points + scale * U
    guides = _guides(machine, pts, size)

    fig = plt.figure(figsize=(8.0, 7.2), dpi=120, layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.view_init(elev=24, azim=-58)
    ax.computed_zorder = False  # layers: guides and the undeformed shape, platform, links, legs, markers
    _lines(ax, [seg for kind, seg in guides if kind == "rail"], "rail (PUS slider guide)", "0.35", lw=4, alpha=0.7)
    _lines(ax, [seg for kind, seg in guides if kind == "crank axis"], "crank axis (RUS motor)", "tab:purple", lw=1.6,
           ls="-.", alpha=0.7)
    _lines(ax, [nodes[[i, j]] for i, j in solution.beams.connectivity], **UNDEFORMED)
    _draw_legs(ax, frame, fem, deformed, n_nodes)
    links = [deformed[cell] for block, kinds in zip(mesh.cells, mesh.cell_data["kind"])
             if block.type == "line" and int(kinds[0]) == KIND["constraint"] for cell in block.data]
    _lines(ax, links, "rigid links and joints, deformed", "k", lw=1.0, zorder=2)
    _draw_platform(ax, machine, frame, nodes, deformed)
    ground = _draw_markers(ax, case, frame, nodes, deformed, size)
    ax.plot([], [], **UNDEFORMED, label="undeformed")
    drawn = np.vstack([nodes, deformed, ground, *[seg for _, seg in guides]])
    equal_box(ax, drawn)
    for axis, name in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz"):
        axis.set_major_locator(plt.MaxNLocator(5))
        axis.set_label_text(f"{name} (m)")
    ax.tick_params(labelsize=7)
    ax.set_title(_title(case, fem, scale), fontsize=9)
    fig.legend(loc="outside lower center", fontsize=8, ncol=2, frameon=False)
    return fig, scale
