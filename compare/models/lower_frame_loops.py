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

The closed model's multipliers of the loop MPCs are generalized forces on masters, not a
joint's: :meth:`LoopClosure.forces` recovers the original joints' -- and so the supports'
reactions -- from them where the moved rows are independent (else the rigid loop's forces are
statically indeterminate).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse.linalg
from numpy.typing import NDArray

from fem.builder import Constraint
from fem.constraints import Equation, constraint_matrix, reduction
from fem.space.dofs import DOF_NAMES

RANK_RTOL = 1e-10
"""|R_ii| of the loop rows' pivoted QR (scaled) below this times |R_00|: a dependent row."""
DROP_RTOL = 1e-15
"""Coefficients of a loop MPC below this times its largest (scaled) are rounding noise, dropped."""
LOOP_NAME = "loop closure"


def split_loops(constraints) -> tuple[list[Constraint], list[Equation]]:
    """(the constraints with every equation whose slave is already a slave removed, the removed
    equations), in model order."""
    kept, moved, seen = [], [], set()
    for c in constraints:
        mine = []
        for e in c.equations:
            if e.slave in seen:
                moved.append(e)
            else:
                seen.add(e.slave)
                mine.append(e)
        if mine:
            kept.append(Constraint(c.name, c.kind, c.nodes, tuple(mine)))
    return kept, moved


def _scale(masters: NDArray, length: float) -> NDArray:
    """(n_masters,) 1 on translations, ``length`` on rotations: columns in metres."""
    return np.where(masters % len(DOF_NAMES) >= 3, length, 1.0)


@dataclass(frozen=True)
class LoopClosure:
    """What :func:`close_loops` did: the ``kept`` constraints (model order, their equations
    unchanged), the ``moved`` equations (G_l u = g_l), the ``added`` loop MPCs (the model's last
    constraint, named LOOP_NAME)."""

    kept: tuple[Constraint, ...] = ()
    moved: tuple[Equation, ...] = ()
    added: int = 0

    def forces(self, model, G, multipliers: NDArray) -> NDArray | None:
        """(n_cases, n_dof) the forces the supports exert on the nodes (their reactions) as the
        original joints carry them, from a solution of the closed model (its constraint matrix ``G``,
        ``multipliers`` (n_cases, n_eq)); None where the moved equations are dependent (rigid
        parts overconstrained in a loop: their forces statically indeterminate).

        The closed model's constraint forces G_k^T lam_k + G_n^T lam_n equal the original ones
        G_k^T lam'_k + G_l^T mu: on the masters (times T^T) that is A^T mu = (G_n T)^T lam_n,
        A = G_l T of full row rank (as many loop MPCs as moved rows); the rest, G_k^T (lam'_k - lam_k) = G_n^T lam_n - G_l^T mu,
        on the kept equations' slave columns (a square, regular block: each equation its own
        slave)."""
        n_dof = model.n_dof
        kept = [e for c in self.kept for e in c.equations]
        T, _, _ = reduction(n_dof, kept, [""] * len(kept), DOF_NAMES)
        Gk, Gl = constraint_matrix(n_dof, kept), constraint_matrix(n_dof, list(self.moved))
        lam = np.asarray(multipliers, dtype=float)
        lam_k, lam_n = lam[:, :len(kept)], lam[:, len(kept):]
        Gn = G[len(kept):]
        if self.added < len(self.moved):   # dependent loop rows: mu is not unique
            return None
        A = (Gl @ T).toarray()
        mu = np.linalg.lstsq(A.T, (Gn @ T).toarray().T @ lam_n.T, rcond=None)[0]   # (n_l, cases)
        delta = np.asarray(Gn.T @ lam_n.T) - np.asarray(Gl.T @ mu)                             # (n_dof, cases)
        slaves = np.array([e.slave for e in kept])
        square = Gk[:, slaves].T.tocsc()
        dlam = scipy.sparse.linalg.splu(square).solve(np.ascontiguousarray(delta[slaves]))
        lam_kept = lam_k.T + dlam
        out, start = np.zeros((n_dof, lam.shape[0])), 0
        for c in self.kept:
            stop = start + len(c.equations)
            if c.kind == "support":
                out += np.asarray(constraint_matrix(n_dof, list(c.equations)).T @ lam_kept[start:stop])
            start = stop
        moved_support = [i for i, e in enumerate(self.moved) if not e.masters]
        if moved_support:
            out += np.asarray(Gl[moved_support].T @ mu[moved_support])
        return out.T


def close_loops(model, length: float | None = None) -> LoopClosure:
    """Replace (in place) the equations of ``model`` (a SpaceFrameModel) whose slave DOF is
    already a slave by exact MPCs on masters (module docstring); ``length`` m the scale of the
    rotations (default: the model's size).  Returns the :class:`LoopClosure` (``added``: the
    number of loop MPCs)."""
    kept, moved = split_loops(model.constraints)
    if not moved:
        return LoopClosure(tuple(model.constraints))
    length = model._size() if length is None else float(length)
    equations, owners = [], []
    for c in kept:
        equations += c.equations
        owners += [c.name] * len(c.equations)
    T, g, masters = reduction(model.n_dof, equations, owners, DOF_NAMES)
    G = constraint_matrix(model.n_dof, moved)
    A = (G @ T).toarray()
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
    return LoopClosure(tuple(kept), tuple(moved), r)

