"""The deformed shape of any described machine (``machine:`` cases) as a figure: the FE model's
beams as deformed Hermite curves (bars coloured by tension or compression, cranks), its rigid
links, drives and supports, the platform, the rails, magnified by a stated factor."""
from __future__ import annotations

import math

import numpy as np

from fem.vtk import KIND, to_mesh

from compare.outputs.figures import auto_scale, pyplot, scale_text
from compare.outputs.table import wrench_text


def _hull_order(points: np.ndarray) -> np.ndarray:
    """Indices of ``points`` (k, 2) by angle around their centroid (a polygon through them)."""
    centre = points.mean(axis=0)
    return np.argsort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))


def platform_outline(machine, node_of: dict[str, int], nodes: np.ndarray) -> np.ndarray:
    """The node indices of the platform's outline: its legs' attachment points (each once), in
    angular order about their centroid; empty where there are fewer than three (the tool point
    P is not a corner unless a leg is attached there: it is drawn as a marked point).

    ``node_of``: the FE frame's node index of each named point; ``nodes``: (n, 2) positions (m).
    """
    names = list(dict.fromkeys(leg.platform_point for leg in machine.legs))
    index = np.array([node_of[name] for name in names if name in node_of], dtype=int)
    if len(index) < 3:
        return np.zeros(0, dtype=int)
    return index[_hull_order(nodes[index])]


def figure_machine(result, scale: float | None = None):
    """The undeformed and deformed machine of a ``machine:`` case: (figure, magnification)."""
    plt = pyplot()
    case, fem = result.case, result.fem
    machine = case.machine
    frame, solution = fem.frames[0], fem.solutions[0]
    per = 12
    mesh = to_mesh(solution, case=3, points_per_element=per)
    yz, uv = mesh.points[:, 1:], mesh.point_data["displacement"][:, 1:]
    nodes = np.asarray(frame.model.nodes, dtype=float).reshape(-1, 2)
    # the extent: every node, and the carriages of PPR legs on their rails
    pts = result.analytic.config.points
    extra = [pts[f"leg{k}.slider"][0] for k, leg in enumerate(machine.legs) if leg.type == "PPR"]
    everything = np.vstack([nodes] + ([np.array(extra)] if extra else []))
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    size = float(max(np.max(hi - lo), 1e-9))
    scale = scale or auto_scale(uv, size)
    deformed = yz + scale * uv
    margin = 0.12 * size
    lo, hi = lo - margin, hi + margin
    fig, ax = plt.subplots(figsize=(7.5, 7.5 * min(max((hi[1] - lo[1]) / (hi[0] - lo[0]), 0.5), 1.3) + 1.4),
                           dpi=120, layout="constrained")
    # rails of the prismatic ground joints
    for k, leg in enumerate(machine.legs):
        if leg.type in ("PRR", "PPR"):
            G, d = np.array(leg.base), np.array(leg.rail)
            span = 2.0 * np.hypot(*(hi - lo))
            ax.plot(*np.stack([G - span * d, G + span * d]).T, color="0.75", lw=5, solid_capstyle="butt", zorder=0,
                    label="rails (ground)" if k == min(i for i, l in enumerate(machine.legs)
                                                       if l.type in ("PRR", "PPR")) else None)
    # the passive slides of PPR legs: a line through the platform point along the slide
    for k, leg in enumerate(machine.legs):
        if leg.type == "PPR":
            A, d = nodes[frame.nodes[leg.platform_point]], np.array(leg.slide)
            span = 2.0 * np.hypot(*(hi - lo))
            ax.plot(*np.stack([A - span * d, A + span * d]).T, color="0.6", lw=2, ls=(0, (6, 2)), zorder=0,
                    label="passive slides (PPR)" if k == min(i for i, l in enumerate(machine.legs)
                                                             if l.type == "PPR") else None)
    # undeformed: beams and links as straight dashed segments
    for i, j, *_ in frame.model.beams:
        ax.plot(*nodes[[i, j]].T, color="0.45", lw=1, ls=(0, (4, 3)), zorder=1)
    outline = platform_outline(machine, frame.nodes, nodes)
    if len(outline):
        ax.fill(*nodes[outline].T, fc="none", ec="0.45", ls=(0, (4, 3)), lw=1, zorder=1)
    # deformed
    forces = fem.joint_forces[0]
    beam_group = {}
    for group, beams in frame.groups.items():
        for e in beams:
            beam_group[e] = group
    labelled = set()
    for e in range(len(frame.model.beams)):
        group = beam_group.get(e, "")
        rows = len(nodes) + e * (per + 1) + np.arange(per + 1)
        if group.startswith("bar_"):
            k = int(group.split("_")[1]) - 1
            color = "tab:red" if forces[k] > 0 else "tab:blue"
            label = f"bar {k + 1}: {forces[k]:+.4g} N ({'tension' if forces[k] > 0 else 'compression'})"
        elif group.startswith("crank_"):
            color, label = "tab:orange", "cranks (bending), deformed"
        else:  # platform or offset beams of a detailed model
            color, label = "tab:brown", f"{group.split('_')[0]} beams, deformed"
        ax.plot(*deformed[rows].T, color=color, lw=3, zorder=3, solid_capstyle="round",
                label=None if label in labelled else label)
        labelled.add(label)
    for block, kinds in zip(mesh.cells, mesh.cell_data["kind"]):
        kind = int(kinds[0])
        if block.type == "line" and kind == KIND["constraint"]:
            for cell in block.data:
                ax.plot(*deformed[cell].T, color="k", lw=2, zorder=2)
        elif block.type == "line" and kind == KIND["spring"]:
            for cell in block.data:
                ax.plot(*deformed[cell].T, color="tab:green", lw=2.5, ls=(0, (1, 1)), zorder=2)
    if len(outline):
        ax.fill(*deformed[outline].T, color="0.88", ec="k", lw=1.5, zorder=2,
                label="platform (rigid): its attachment points, deformed")
    drive_nodes = [frame.model.springs[s][0] for group, springs in frame.spring_groups.items() for s in springs]
    for i in drive_nodes:
        ax.plot(*deformed[i], "s", color="tab:green", ms=8, zorder=4)
    for k, leg in enumerate(machine.legs):  # the PPR carriages: on the rail, driven
        if leg.type == "PPR":
            ax.plot(*pts[f"leg{k}.slider"][0], "s", color="tab:green", ms=8, zorder=4)
            ax.plot(*np.stack([pts[f"leg{k}.slider"][0], nodes[frame.nodes[leg.platform_point]]]).T, color="0.6",
                    lw=1, ls=":", zorder=1)
    fixed = sorted({c.nodes[0] for c in frame.model.constraints if len(c.nodes) == 1})
    if fixed:
        ax.plot(*nodes[fixed].T, "^", color="0.3", ms=9, zorder=4, label="supports: ground revolutes, sliders on rails")
    P = deformed[frame.nodes["P"]]
    ax.plot(*P, "o", color="k", ms=6, zorder=5, label="tool point P, deformed")
    ax.annotate("P", P, xytext=(6, 6), textcoords="offset points", fontsize=10, zorder=5)
    for k, leg in enumerate(machine.legs):
        if leg.platform_point == "P":  # a point platform: its legs meet at P, named above
            continue
        A = deformed[frame.nodes[leg.platform_point]]
        ax.annotate(leg.platform_point, A, xytext=(6, -12), textcoords="offset points", fontsize=9, zorder=5)
    W = case.wrench
    if np.hypot(W[0], W[1]) > 0:
        arrow = np.array(W[:2]) / np.hypot(W[0], W[1])
        length = 0.15 * size
        ax.annotate("", P + length * arrow, P, arrowprops=dict(arrowstyle="-|>", color="tab:purple", lw=2), zorder=6)
        ax.annotate("W", P + length * arrow, xytext=(4, 4), textcoords="offset points", color="tab:purple",
                    fontsize=10, zorder=6)
    ax.plot([], [], color="k", lw=2, label="rigid links and offsets, deformed")
    ax.plot([], [], "s", color="tab:green", label="drives (springs)")
    ax.plot([], [], color="0.45", lw=1, ls=(0, (4, 3)), label="undeformed")
    d = fem.displacement[0]
    legs = "-".join(leg.type for leg in machine.legs)
    loads = f"W = {wrench_text(W)} at P: dy = {d[0]:.4e} m, dz = {d[1]:.4e} m"
    loads += f", dphi = {math.degrees(d[2]):.4e} deg" if len(d) > 2 else " (a point platform)"
    ax.set_title(f"{case.name}\n{legs}: FE deformed shape, displacements {scale_text(scale)}\n{loads}", fontsize=9)
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    fig.legend(loc="outside lower center", fontsize=8, ncol=2, frameon=False)
    return fig, scale
