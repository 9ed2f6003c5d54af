"""The space joints as constraint equations u[s] = sum c_k u[m_k] + g (:mod:`fem.constraints`,
whose reduction -- exact master-slave elimination -- serves the plane and the space alike).

Offsets r = x_slave - x_master in m, rotations small (vectors).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..constraints import Equation
from ..dofs import dof_index
from .dofs import DOF_NAMES


def _dof(node: int, k: int) -> int:
    return dof_index(node, k, DOF_NAMES)


def rigid_link_equations(master: int, slave: int, offset: NDArray) -> list[Equation]:
    """The slave follows the master's rigid-body motion: u_s = u_m + r_m x r, r_s = r_m
    (r the rotation vector), i.e. u_s = u_m + (ry rz' - rz ry', rz rx' - rx rz', rx ry' - ry rx')
    with (rx', ry', rz') the offset."""
    r = np.asarray(offset, dtype=float)
    t = [_dof(master, k) for k in range(6)]
    cross = {0: ((4, r[2]), (5, -r[1])), 1: ((5, r[0]), (3, -r[2])), 2: ((3, r[1]), (4, -r[0]))}
    eqs = []
    for k in range(3):
        terms = ((t[k], 1.0),) + tuple((t[a], float(c)) for a, c in cross[k] if c != 0.0)
        eqs.append(Equation(_dof(slave, k), terms))
    eqs += [Equation(_dof(slave, k), ((t[k], 1.0),)) for k in range(3, 6)]
    return eqs


def shared_equations(master: int, slave: int, dofs) -> list[Equation]:
    """The slave's DOFs ``dofs`` (indices 0-5) equal the master's."""
    return [Equation(_dof(slave, k), ((_dof(master, k), 1.0),)) for k in dofs]


def along_axis_equations(master: int, slave: int, axis: NDArray, offset: int) -> list[Equation]:
    """The relative motion of the slave along the unit ``axis`` a only -- its translations
    (``offset`` 0) or rotations (``offset`` 3): the components across the axis vanish.  Solved
    for the two slave components other than the one of largest |a_k|:
    x_s[c] = x_m[c] + (a_c / a_k) (x_s[k] - x_m[k])."""
    a = np.asarray(axis, dtype=float)
    k = int(np.argmax(np.abs(a)))
    eqs = []
    for c in range(3):
        if c == k:
            continue
        terms = [(_dof(master, offset + c), 1.0)]
        ratio = float(a[c] / a[k])
        if ratio != 0.0:
            terms += [(_dof(slave, offset + k), ratio), (_dof(master, offset + k), -ratio)]
        eqs.append(Equation(_dof(slave, offset + c), tuple(terms)))
    return eqs


def across_normal_equations(master: int, slave: int, normal: NDArray, offset: int) -> list[Equation]:
    """No relative motion along the unit ``normal`` n (translations with ``offset`` 0, rotations
    with 3): n . (x_s - x_m) = 0, solved for the slave component of largest |n_k|:
    x_s[k] = x_m[k] - sum_(c != k) (n_c / n_k) (x_s[c] - x_m[c])."""
    n = np.asarray(normal, dtype=float)
    k = int(np.argmax(np.abs(n)))
    terms = [(_dof(master, offset + k), 1.0)]
    for c in range(3):
        ratio = float(n[c] / n[k])
        if c != k and ratio != 0.0:
            terms += [(_dof(slave, offset + c), -ratio), (_dof(master, offset + c), ratio)]
    return [Equation(_dof(slave, offset + k), tuple(terms))]
