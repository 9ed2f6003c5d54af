"""Closed loops of rigid parts in a space frame, made exact constraints the solver can eliminate.

The frame solver (:mod:`fem.space`) eliminates joints master by slave, u[S] = T u[M] + g, and a
DOF may be the slave of one equation only.  A leg whose parts between the ground and the
platform are all rigid but one spring (a 3-PRS leg with a rigid bar: the drive alone yields)
closes a loop of joints whose last equations find their slave already taken: the loop's
closure is a set of equations among masters,

    G_l u = g_l,   u = T u_M + g   =>   (G_l T) u_M = g_l - G_l g.

:func:`close_loops` moves each equation whose slave is already a slave out of the model, reduces
the rest (:func:`fem.constraints.reduction`), and solves the moved ones for as many masters as
they have independent rows (a QR with column pivoting of A = G_l T, rotations scaled by the
model's size; rows beyond its rank are dependent -- a redundant loop, as a rigid
parallelogram's -- and dropped): u_s = -R11^-1 R12 u_o, one general MPC per new slave
(:meth:`fem.space.model.SpaceFrameModel.mpc`).  Exact: the elimination then sees the same
constraint manifold, and its verdicts (a mechanism named by its free DOFs) are unchanged.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from fem.builder import Constraint
from fem.constraints import Equation, constraint_matrix, reduction
from fem.space.dofs import DOF_NAMES

RANK_RTOL = 1e-10
"""|R_ii| of the loop rows' pivoted QR (scaled) below this times |R_00|: a dependent row."""
DROP_RTOL = 1e-15
"""Coefficients of a loop MPC below this times its largest (scaled) are rounding noise, dropped."""
LOOP_NAME = "loop closure"


def split_loops(constraints) -> tuple[list[Constraint], list[Equation], list[str]]:
    """(the constraints with every equation whose slave is already a slave removed, the removed
    equations, their owners' names), in model order."""
    kept, moved, owners, seen = [], [], [], set()
    for c in constraints:
        mine = []
        for e in c.equations:
            if e.slave in seen:
                moved.append(e)
                owners.append(c.name)
            else:
                seen.add(e.slave)
                mine.append(e)
        if mine:
            kept.append(Constraint(c.name, c.kind, c.nodes, tuple(mine)))
    return kept, moved, owners


def _scale(masters: NDArray, length: float) -> NDArray:
    """(n_masters,) 1 on translations, ``length`` on rotations: columns in metres."""
    return np.where(masters % len(DOF_NAMES) >= 3, length, 1.0)


def close_loops(model, length: float | None = None) -> int:
    """Replace (in place) the equations of ``model`` (a SpaceFrameModel) whose slave DOF is
    already a slave by exact MPCs on masters (module docstring); ``length`` m the scale of the
    rotations (default: the model's size).  Returns the number of loop MPCs added."""
    kept, moved, _ = split_loops(model.constraints)
    if not moved:
        return 0
    length = model._size() if length is None else float(length)
    equations, owners = [], []
    for c in kept:
        equations += c.equations
        owners += [c.name] * len(c.equations)
    T, g, masters = reduction(model.n_dof, equations, owners, DOF_NAMES)
    G = constraint_matrix(model.n_dof, moved)
    A = np.asarray((G @ T).todense()) if hasattr(G @ T, "todense") else np.asarray(G @ T)
    b = np.array([e.g for e in moved]) - G @ g
    s = _scale(masters, length)
    Q, R, piv = scipy.linalg.qr(A / s, pivoting=True, mode="economic")
    d = np.abs(np.diag(R))
    r = int(np.sum(d > RANK_RTOL * max(d[0] if d.size else 0.0, np.finfo(float).tiny)))
    X = scipy.linalg.solve_triangular(R[:r, :r], R[:r, r:])         # scaled u_s = -X u_o + h
    h = scipy.linalg.solve_triangular(R[:r, :r], (Q.T @ b)[:r])
    slaves, others = piv[:r], piv[r:]
    loop = []
    for i in range(r):
        row = X[i]
        big = np.abs(row).max() if row.size else 0.0
        terms = tuple((int(masters[others[j]]), float(-row[j] * s[others[j]] / s[slaves[i]]))
                      for j in np.flatnonzero(np.abs(row) > DROP_RTOL * big))
        loop.append(Equation(int(masters[slaves[i]]), terms, float(h[i] / s[slaves[i]])))
    nodes = tuple(sorted({e.slave // len(DOF_NAMES) for e in loop}))
    model.constraints[:] = kept + [Constraint(LOOP_NAME, "mpc", nodes, tuple(loop))]
    return r
