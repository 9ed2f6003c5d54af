"""VTK export of a solved space frame through meshio, for ParaView (the plane writer's
:func:`fem.vtk.write_mesh`: atomic, with field data).

Points: the nodes, then ``points_per_element`` + 1 points along each beam, displaced by the
cubic Hermite functions in both bending planes (the x-y plane in (v, rz), the x-z plane in
(w, -ry)), so Warp By Vector on ``displacement`` shows the deformed members curved as they
deform; ``rotation`` (rx, ry, rz, rad) beside it (the twist linear along a beam).  Cells: beam
segments, springs and bushings (lines; to the ground: vertices), constraints (lines) and
supports (vertices), each with ``kind`` (0 beam, 1 spring, 2 spring to ground, 3 constraint,
4 support), ``id`` (its index in the model), the stress resultants ``N``, ``Vy``, ``Vz``, ``T``,
``My``, ``Mz`` at the segment's middle (:mod:`fem.space.element`'s convention), ``spring_force``,
``energy`` (J), and the beams' section orientation ``local_y``, ``local_z`` (global unit vectors:
a Glyph on them shows how each section stands).  A quantity a cell does not carry is 0 for the
resultants of non-beams, NaN for a bushing's scalar spring force, and ``sigma_max`` (Pa) is
written only where some section has both ``cy`` and ``cz`` -- NaN elsewhere, never a 0 that reads
as unstressed.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..elements import hermite_displacements
from ..vtk import KIND, write_mesh

CELL_FIELDS = ("kind", "id", "N", "Vy", "Vz", "T", "My", "Mz", "spring_force", "sigma_max", "energy")
_XY = [0, 1, 5, 6, 7, 11]
_XZ = [0, 2, 4, 6, 8, 10]
_FLIP = np.array([1.0, 1.0, -1.0, 1.0, 1.0, -1.0])


def beam_shape(u_local, L, t):
    """Local displacements (m, q, 3) and rotations (m, q, 3) along beams at fractions ``t`` from
    their local end displacements ``u_local`` (m, 12)."""
    (ax, v), rz = (lambda d, r: ((d[..., 0], d[..., 1]), r))(*hermite_displacements(u_local[:, _XY], L, t))
    (_, w), ry_ = (lambda d, r: ((d[..., 0], d[..., 1]), r))(*hermite_displacements(u_local[:, _XZ] * _FLIP, L, t))
    rx = (1 - t) * u_local[:, 3, None] + t * u_local[:, 9, None]
    return np.stack([ax, v, w], axis=-1), np.stack([rx, -ry_, rz], axis=-1)


def to_mesh(solution, case: int = 0, points_per_element: int = 8):
    """A :class:`meshio.Mesh` of one load case of a :class:`fem.space.SpaceSolution`."""
    import meshio

    model, beams = solution.model, solution.beams
    nodes = np.asarray(model.nodes, dtype=float).reshape(-1, 3)
    u = solution.u[case]
    m, k = len(beams.L), max(int(points_per_element), 1)
    t = np.linspace(0.0, 1.0, k + 1)
    local_u, local_r = beam_shape(solution.element_local_displacements[case], beams.L, t)
    R3 = beams.axes                                                     # rows: local x, y, z
    pos = nodes[beams.connectivity[:, 0]][:, None, :] + (beams.L[:, None] * t)[..., None] * R3[:, None, 0, :]
    points = np.vstack([nodes, pos.reshape(-1, 3)])
    displacement = np.vstack([u[:, :3], np.einsum("mba,mqb->mqa", R3, local_u).reshape(-1, 3)])
    rotation = np.vstack([u[:, 3:], np.einsum("mba,mqb->mqa", R3, local_r).reshape(-1, 3)])
    blocks, data = [], {f: [] for f in CELL_FIELDS}
    data.update(local_y=[], local_z=[])

    def add_block(cell_type, cells, **fields):
        cells = np.asarray(cells, dtype=int)
        blocks.append((cell_type, cells))
        for f in CELL_FIELDS:
            default = np.nan if f == "sigma_max" else 0.0
            data[f].append(np.broadcast_to(np.asarray(fields.get(f, default), dtype=float), (len(cells),)).copy())
        for f in ("local_y", "local_z"):
            data[f].append(np.broadcast_to(np.asarray(fields.get(f, 0.0), dtype=float), (len(cells), 3)).copy())

    if m:
        base = len(nodes) + np.arange(m)[:, None] * (k + 1)
        cells = np.stack([base + np.arange(k), base + np.arange(1, k + 1)], axis=-1).reshape(-1, 2)
        res = solution.resultants_at(beams.L[:, None] * (t[:-1] + t[1:]) / 2)[case].reshape(-1, 6)
        rep = lambda a: np.repeat(a, k, axis=0)  # noqa: E731 - per element -> per segment
        add_block("line", cells, kind=KIND["beam"], id=rep(np.arange(m)), N=res[:, 0], Vy=res[:, 1], Vz=res[:, 2],
                  T=res[:, 3], My=res[:, 4], Mz=res[:, 5], sigma_max=rep(solution.sigma_max()[case]),
                  energy=rep(solution.beam_energy[case]), local_y=rep(R3[:, 1]), local_z=rep(R3[:, 2]))
    if model.links:
        conn = np.array([(i, j) for i, j, _ in model.links])
        force, energy = solution.spring_forces[case], solution.link_energy[case]
        for mask, kind, cols in ((conn[:, 1] >= 0, "spring", slice(0, 2)), (conn[:, 1] < 0, "ground_spring", slice(0, 1))):
            if np.any(mask):
                add_block("line" if kind == "spring" else "vertex", conn[mask, cols], kind=KIND[kind],
                          id=np.flatnonzero(mask), spring_force=force[mask], energy=energy[mask])
    joints = [(c.nodes[0], c.nodes[-1], n) for n, c in enumerate(model.constraints) if len(c.nodes) >= 2]
    if joints:
        arr = np.array(joints)
        add_block("line", arr[:, :2], kind=KIND["constraint"], id=arr[:, 2])
    supports = [(c.nodes[0], n) for n, c in enumerate(model.constraints) if len(c.nodes) == 1]
    if supports:
        arr = np.array(supports)
        add_block("vertex", arr[:, :1], kind=KIND["support"], id=arr[:, 1])
    if not any(s.cy is not None and s.cz is not None for s in model.sections):
        del data["sigma_max"]   # no fibre distances anywhere: not known at all
    return meshio.Mesh(points, blocks, point_data={"displacement": displacement, "rotation": rotation}, cell_data=data)


def write_vtu(path: str | Path, solution, case: int = 0, points_per_element: int = 8,
              field_data: dict | None = None) -> Path:
    """Write one load case of a space solution as a .vtu file (atomically); returns the path."""
    return write_mesh(path, to_mesh(solution, case, points_per_element), field_data)
