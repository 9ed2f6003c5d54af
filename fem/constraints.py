"""Exact multi-point constraints in one algebraic form, and their elimination.

Every constraint is a set of equations, one per *slave* DOF:

    u[s] = sum_k c_k u[m_k] + g

(supports: no masters; rigid link, revolute, prismatic and rollers: rows built below from the
geometry).  A slave may depend on other slaves (chains of joints); the system is resolved to
u = T u_M + g over the independent (master) DOFs and applied by master-slave elimination,
K_r = T^T K T, f_r = T^T (f - K g) -- no penalty numbers.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .lazy import sp, spla

from .dofs import DOF_NAMES, describe_dof, dof_index
from .errors import ModelError


@dataclass(frozen=True)
class Equation:
    """u[slave] = sum(coeff * u[master]) + g, with global DOF indices."""

    slave: int
    masters: tuple[tuple[int, float], ...] = ()
    g: float = 0.0


def rigid_link_equations(master: int, slave: int, offset: NDArray) -> list[Equation]:
    """The slave node follows the master's rigid-body motion; ``offset`` = x_slave - x_master (m).

    u_s = u_m - r_z theta_m,  w_s = w_m + r_y theta_m,  theta_s = theta_m.
    """
    ry, rz = float(offset[0]), float(offset[1])
    um, wm, tm = (dof_index(master, k) for k in range(3))
    return [
        Equation(dof_index(slave, 0), ((um, 1.0), (tm, -rz))),
        Equation(dof_index(slave, 1), ((wm, 1.0), (tm, ry))),
        Equation(dof_index(slave, 2), ((tm, 1.0),)),
    ]


def revolute_equations(master: int, slave: int) -> list[Equation]:
    """Coincident nodes share both translations; their rotations stay independent."""
    return [Equation(dof_index(slave, k), ((dof_index(master, k), 1.0),)) for k in (0, 1)]


def _normal_equation(node: int, normal: NDArray, other_node: int | None) -> Equation:
    """n . (u_node - u_other) = 0 solved for the translation of ``node`` with the larger |n_k|."""
    n = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
    k = int(np.argmax(np.abs(n)))
    o = 1 - k
    masters: list[tuple[int, float]] = []
    if abs(n[o]) > 1e-15:
        masters.append((dof_index(node, o), -n[o] / n[k]))
    if other_node is not None:
        masters.append((dof_index(other_node, k), 1.0))
        if abs(n[o]) > 1e-15:
            masters.append((dof_index(other_node, o), n[o] / n[k]))
    return Equation(dof_index(node, k), tuple(masters))


def prismatic_equations(master: int, slave: int, direction: NDArray) -> list[Equation]:
    """Relative translation free along ``direction``; transverse translation and rotation shared."""
    d = np.asarray(direction, dtype=float)
    normal = np.array([-d[1], d[0]])
    return [
        _normal_equation(slave, normal, master),
        Equation(dof_index(slave, 2), ((dof_index(master, 2), 1.0),)),
    ]


def roller_equations(node: int, direction: NDArray) -> list[Equation]:
    """A roller/slider support: free along ``direction``, held along its normal; rotation free."""
    d = np.asarray(direction, dtype=float)
    return [_normal_equation(node, np.array([-d[1], d[0]]), None)]


def reduction(n_dof: int, equations: list[Equation], owners: list[str],
              names: tuple[str, ...] = DOF_NAMES) -> tuple[sp.csr_matrix, NDArray, NDArray]:
    """Resolve constraint equations to u = T u_M + g.

    Parameters
    ----------
    n_dof : int
    equations : list of Equation
    owners : list of str
        Name of the constraint each equation belongs to (for error messages).
    names : tuple of str
        The DOF names of a node (the plane's three by default; the space solver's six).

    Returns
    -------
    T : (n_dof, n_master) csr_matrix
    g : (n_dof,) ndarray
    masters : (n_master,) int ndarray
        Global indices of the independent DOFs, in the column order of T.
    """
    slaves = np.array([e.slave for e in equations], dtype=int)
    seen: dict[int, int] = {}
    for index, s in enumerate(slaves):
        if s in seen:
            node, dof = describe_dof(s, names)
            raise ModelError(
                f"node {node} DOF {dof} is constrained twice (by {owners[seen[s]]} and {owners[index]}); "
                "make one of them act on another node or DOF"
            )
        seen[s] = index
    is_slave = np.zeros(n_dof, dtype=bool)
    is_slave[slaves] = True
    masters = np.flatnonzero(~is_slave)
    n_s, n_m = len(slaves), len(masters)
    if n_s == 0:
        return sp.identity(n_dof, format="csr"), np.zeros(n_dof), masters
    slave_pos = np.full(n_dof, -1)
    slave_pos[slaves] = np.arange(n_s)
    master_pos = np.full(n_dof, -1)
    master_pos[masters] = np.arange(n_m)
    rows, cols, vals = [], [], []
    for e_index, e in enumerate(equations):
        for dof, coeff in e.masters:
            if not 0 <= dof < n_dof:
                raise ModelError(f"{owners[e_index]}: DOF {dof} does not exist")
            rows.append(e_index)
            cols.append(dof)
            vals.append(coeff)
    C = sp.csr_matrix((vals, (rows, cols)), shape=(n_s, n_dof))
    C_SS = C[:, slaves]
    C_SM = C[:, masters]
    g_S = np.array([e.g for e in equations])
    if C_SS.nnz == 0:
        X_M, X_g = C_SM.tocoo(), g_S
    else:
        lhs = (sp.identity(n_s, format="csc") - C_SS).tocsc()
        try:
            lu = spla.splu(lhs)
        except RuntimeError:
            raise ModelError("the constraints are circular: some slave DOFs depend on each other") from None
        X_M = sp.coo_matrix(lu.solve(C_SM.toarray())) if n_m else sp.coo_matrix((n_s, 0))
        X_g = lu.solve(g_S)
    rows = np.concatenate([masters, slaves[X_M.row]])
    cols = np.concatenate([np.arange(n_m), X_M.col])
    vals = np.concatenate([np.ones(n_m), X_M.data])
    T = sp.csr_matrix((vals, (rows, cols)), shape=(n_dof, n_m))
    T.eliminate_zeros()
    g = np.zeros(n_dof)
    g[slaves] = X_g
    return T, g, masters


def constraint_matrix(n_dof: int, equations: list[Equation]) -> sp.csr_matrix:
    """G with G u = g for all equations: G[e, slave] = 1, G[e, master] = -coeff; (n_eq, n_dof)."""
    rows, cols, vals = [], [], []
    for e_index, e in enumerate(equations):
        rows.append(e_index)
        cols.append(e.slave)
        vals.append(1.0)
        for dof, coeff in e.masters:
            rows.append(e_index)
            cols.append(dof)
            vals.append(-coeff)
    return sp.csr_matrix((vals, (rows, cols)), shape=(len(equations), n_dof))


def model_equations(model, hinges=(), dofs_per_node: int = 3) -> tuple[list[Equation], list[str]]:
    """The constraint equations of a model (plane or space) and their owners' names, in
    ``model.constraints`` order, then the rotation of each node of ``hinges`` held at 0
    (:func:`fem.solve.hinge_nodes`; plane only)."""
    equations, owners = [], []
    for c in model.constraints:
        equations += c.equations
        owners += [c.name] * len(c.equations)
    for node in hinges:
        equations.append(Equation(dofs_per_node * node + 2, (), 0.0))
        owners.append(f"hinge at {model.node_label(node)}")
    return equations, owners
