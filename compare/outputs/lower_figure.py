"""The deformed FE frame of a machine of lower mobility (3-PRS, Delta, Tricept) as a 3D figure:
its beams by part (bars, rods, cranks, the tube, drives) as deformed Hermite curves over the
undeformed frame (dashed), its rigid links and joints, the rigid platform, the legs' ground nodes
numbered, the sliders, the tool point P and the direction of the wrench's force, magnified by the
factor the title states (:func:`compare.outputs.spatial_figure`'s rule: the smaller of the
displacements' and the rotations' factors)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fem.space.vtk import to_mesh
from fem.vtk import KIND

from compare.casefiles.axes import DEFLECTION_NAMES
from compare.outputs.figures import auto_scale, pyplot, save, scale_text
from compare.outputs.spatial_figure import (PER_ELEMENT, UNDEFORMED, _beam_rows, _lines, draw_platform_nodes,
                                            draw_tool_point, equal_box)
from compare.outputs.table import wrench_text

PARTS = {"bar": ("bar", "tab:red"), "rod": ("parallelogram rod", "tab:blue"), "crank": ("crank", "tab:orange"),
         "cross": ("cross-bar", "tab:cyan"), "tube": ("central tube", "tab:brown"), "drive": ("drive", "tab:green")}
"""The colour and legend of each beam group's part (lower_frame_build's group names: bar_1, rod_1a ...)."""


def plot_lower_frame(path: str | Path, case, frame, solution, displacement, scale: float | None = None,
                     fmt: str = "png") -> tuple[Path, float]:
    """Draw the frame ``frame`` (compare.models.lower_frame.LowerFrame) with ``solution`` (its
    load cases unit fx .. mz, then the wrench) to ``path``; ``displacement`` (6,) P's deflection
    for the title.  Returns the path and the magnification."""
    plt = pyplot()
    mesh = to_mesh(solution, case=6, points_per_element=PER_ELEMENT)
    nodes = np.asarray(frame.model.nodes, dtype=float).reshape(-1, 3)
    size = float(max(np.ptp(nodes, axis=0).max(), 1e-9))
    U = mesh.point_data["displacement"]
    scale = scale or min(auto_scale(U, size), auto_scale(mesh.point_data["rotation"], 1.0))
    deformed = mesh.points + scale * U
    fig = plt.figure(figsize=(8.0, 7.2), dpi=120, layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.view_init(elev=24, azim=-58)
    ax.computed_zorder = False
    _lines(ax, [nodes[[i, j]] for i, j in solution.beams.connectivity], **UNDEFORMED)
    drawn: dict[tuple[str, str], list] = {}
    for group, elements in frame.groups.items():
        label, color = PARTS.get(group.split("_", 1)[0].rstrip("0123456789"), (group, "k"))
        drawn.setdefault((f"{label}, deformed", color), []).extend(
            deformed[_beam_rows(len(nodes), e)] for e in elements)
    for (label, color), polylines in sorted(drawn.items()):
        _lines(ax, polylines, label, color, lw=2.4, zorder=3)
    links = [deformed[cell] for block, kinds in zip(mesh.cells, mesh.cell_data["kind"])
             if block.type == "line" and int(kinds[0]) == KIND["constraint"] for cell in block.data]
    _lines(ax, links, "rigid links and joints, deformed", "k", lw=1.0, zorder=2)
    _draw_platform(ax, frame, nodes, deformed[: len(nodes)])
    _draw_markers(ax, case, frame, nodes, deformed[: len(nodes)], size)
    ax.plot([], [], **UNDEFORMED, label="undeformed")
    equal_box(ax, np.vstack([nodes, deformed]))
    for axis, name in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz"):
        axis.set_major_locator(plt.MaxNLocator(5))
        axis.set_label_text(f"{name} (m)")
    ax.tick_params(labelsize=7)
    names = DEFLECTION_NAMES[6]
    moves = ", ".join(f"{n} = {v:.3e} m" for n, v in zip(names[:3], displacement[:3]))
    turns = ", ".join(f"{n} = {math.degrees(v):.3e} deg" for n, v in zip(names[3:], displacement[3:]))
    ax.set_title(f"{case.name}\nFE deformed shape, displacements {scale_text(scale)} (undeformed dashed)\n"
                 f"W = {wrench_text(case.wrench)} at P\n{moves}\n{turns}", fontsize=9)
    fig.legend(loc="outside lower center", fontsize=8, ncol=2, frameon=False)
    return save(fig, path, fmt), scale


def _draw_platform(ax, frame, nodes: np.ndarray, deformed: np.ndarray) -> None:
    """The rigid platform through the legs' platform nodes (leg{k}.platform, the Tricept's A1 ..
    A3): undeformed dashed, deformed filled."""
    names = [n for n in frame.nodes if n.endswith(".platform") and n.startswith("leg")] or \
        [n for n in frame.nodes if n[:1] == "A" and n[1:].isdigit()]
    draw_platform_nodes(ax, np.array(list(dict.fromkeys(frame.nodes[n] for n in names)), dtype=int), nodes, deformed)


def _draw_markers(ax, case, frame, nodes: np.ndarray, deformed: np.ndarray, size: float) -> None:
    """The legs' ground nodes numbered 1 .. n (the Tricept's central leg's marked C), the sliders
    (deformed), P (deformed) and the direction of the wrench's force at P."""
    legs = sorted(n for n in frame.nodes if n.startswith("leg") and n.endswith(".ground"))
    named = [(str(int(n[3:].split(".")[0]) + 1), frame.nodes[n]) for n in legs]
    if "central.ground" in frame.nodes:
        named.append(("C", frame.nodes["central.ground"]))
    ground = nodes[[i for _, i in named]]
    ax.scatter(*ground.T, marker="^", s=55, color="k", depthshade=False, zorder=4,
               label=f"legs' ground nodes (fixed), leg 1-{len(legs)}" + (", C central" if len(named) > len(legs) else ""))
    for (text, _), x in zip(named, ground):
        ax.text(*(x + np.array([0.0, 0.0, -0.045 * size])), text, fontsize=9, ha="center", va="top")
    sliders = [i for n, i in frame.nodes.items() if n.endswith(".slider")]
    if sliders:
        ax.scatter(*deformed[sliders].T, marker="s", s=40, color="tab:green", depthshade=False, zorder=4,
                   label="sliders on their drive springs, deformed")
    draw_tool_point(ax, deformed[frame.nodes["P"]], case.wrench, size)
