"""VTK export through meshio, for ParaView.

Points are 3D with x = 0 and the model's (y, z) as VTK (y, z), so the machine lies in the VTK
y-z plane.  Point data: ``displacement`` (3 components, x = 0) for Warp By Vector, and
``rotation`` (theta_x, rad).  Every cell carries ``kind`` (0 beam, 1 spring, 2 spring to ground,
3 constraint, 4 support), ``id`` (index of the beam, spring or constraint in the model), and
``N``, ``V``, ``M`` (N, N, N m; see fem.elements for the signs; springs: N = spring force),
``sigma_max`` (Pa, NaN where unknown) and ``energy`` (J).  Use Threshold on ``kind`` to show one
block.  Beams are drawn with ``points_per_element`` + 1 points from the cubic Hermite functions,
so the warped shape is curved as the element deforms, not a chord.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence
from xml.sax.saxutils import quoteattr

import numpy as np

from .elements import hermite_displacements, section_forces
from .files import atomic_path

KIND = {"beam": 0, "spring": 1, "ground_spring": 2, "constraint": 3, "support": 4}
CELL_FIELDS = ("kind", "id", "N", "V", "M", "sigma_max", "energy")


def to_mesh(solution, case: int = 0, points_per_element: int = 8):
    """A :class:`meshio.Mesh` of one load case of a :class:`fem.Solution`."""
    import meshio

    model = solution.model
    beams = solution.beams
    nodes = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
    u = solution.u[case]
    n_nodes, m = len(nodes), len(beams.L)
    k = max(int(points_per_element), 1)
    t = np.linspace(0.0, 1.0, k + 1)

    # beam sub-points: undeformed positions and Hermite displacements
    u_local = np.einsum("mab,mb->ma", beams.R, solution.element_displacements[case])
    local_disp, theta = hermite_displacements(u_local, beams.L, t)
    c, s = beams.direction[:, 0, None], beams.direction[:, 1, None]
    disp_y = c * local_disp[..., 0] - s * local_disp[..., 1]
    disp_z = s * local_disp[..., 0] + c * local_disp[..., 1]
    start = nodes[beams.connectivity[:, 0]]
    pos = start[:, None, :] + (beams.L[:, None] * t)[..., None] * beams.direction[:, None, :]

    points_yz = np.vstack([nodes, pos.reshape(-1, 2)])
    disp_yz = np.vstack([u[:, :2], np.stack([disp_y, disp_z], axis=-1).reshape(-1, 2)])
    rotation = np.concatenate([u[:, 2], theta.reshape(-1)])
    zeros = np.zeros((len(points_yz), 1))
    points = np.hstack([zeros, points_yz])
    displacement = np.hstack([zeros, disp_yz])

    blocks, data = [], {f: [] for f in CELL_FIELDS}

    def add_block(cell_type, cells, **fields):
        blocks.append((cell_type, np.asarray(cells, dtype=int)))
        n = len(cells)
        for f in CELL_FIELDS:
            data[f].append(np.broadcast_to(np.asarray(fields.get(f, np.nan), dtype=float), (n,)).copy())

    if m:
        base = n_nodes + np.arange(m)[:, None] * (k + 1)
        cells = np.stack([base + np.arange(k), base + np.arange(1, k + 1)], axis=-1).reshape(-1, 2)
        mid = beams.L[:, None] * (t[:-1] + t[1:]) / 2
        N, V, M = section_forces(solution.end_forces[case], beams.L, mid)
        rep = lambda a: np.repeat(a, k)  # noqa: E731 - per element -> per segment
        add_block("line", cells, kind=KIND["beam"], id=rep(np.arange(m)), N=N.ravel(), V=V.ravel(), M=M.ravel(),
                  sigma_max=rep(solution.sigma_max()[case]), energy=rep(solution.beam_energy[case]))
    if model.springs:
        conn = np.array([(i, j) for i, j, _, _ in model.springs])
        force, energy = solution.spring_forces[case], solution.spring_energy[case]
        two = conn[:, 1] >= 0
        if np.any(two):
            add_block("line", conn[two], kind=KIND["spring"], id=np.flatnonzero(two), N=force[two], energy=energy[two])
        if np.any(~two):
            add_block("vertex", conn[~two, :1], kind=KIND["ground_spring"], id=np.flatnonzero(~two),
                      N=force[~two], energy=energy[~two])
    links = [(c.nodes[0], c.nodes[-1], index) for index, c in enumerate(model.constraints) if len(c.nodes) >= 2]
    if links:
        arr = np.array(links)
        add_block("line", arr[:, :2], kind=KIND["constraint"], id=arr[:, 2], energy=0.0)
    supports = [(c.nodes[0], index) for index, c in enumerate(model.constraints) if len(c.nodes) == 1]
    if supports:
        arr = np.array(supports)
        add_block("vertex", arr[:, :1], kind=KIND["support"], id=arr[:, 1], energy=0.0)
    return meshio.Mesh(points, blocks, point_data={"displacement": displacement, "rotation": rotation},
                       cell_data=data)


def write_vtu(path: str | Path, solution, case: int = 0, points_per_element: int = 8) -> Path:
    """Write one load case as a .vtu file (atomically); returns the path."""
    import meshio

    path = Path(path)
    mesh = to_mesh(solution, case, points_per_element)
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu")
    return path


def write_pvd(path: str | Path, steps: Sequence[tuple[float, str | Path]]) -> Path:
    """Write a ParaView collection (.pvd) listing (time, .vtu file) steps, paths relative to it."""
    path = Path(path)
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for time, file in steps:
        rel = Path(os.path.relpath(file, path.parent)) if Path(file).is_absolute() else Path(file)
        lines.append(f'    <DataSet timestep="{float(time)!r}" group="" part="0" file={quoteattr(rel.as_posix())}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines), encoding="utf-8")
    return path


def write_series(path: str | Path, solution, names: Sequence[str] | None = None,
                 points_per_element: int = 8) -> Path:
    """All load cases of ``solution`` as ``<stem>_<k>.vtu`` files plus the ``.pvd`` that plays them."""
    path = Path(path)
    steps = []
    for case in range(solution.n_cases):
        label = names[case] if names else f"{case:03d}"
        file = path.with_name(f"{path.stem}_{label}.vtu")
        write_vtu(file, solution, case, points_per_element)
        steps.append((case, file.name))
    return write_pvd(path, steps)
