"""Degrees of freedom: 3 per node in the plane y-z.

DOF ``3 * node + k`` with k = 0: u_y (m), 1: u_z (m), 2: theta_x (rad, counter-clockwise from
+y towards +z).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

DOFS_PER_NODE = 3
DOF_NAMES: tuple[str, ...] = ("uy", "uz", "rx")


def dof_index(node: int, dof: str | int) -> int:
    """Global index of ``dof`` ("uy", "uz", "rx" or 0-2) at ``node``.

    >>> dof_index(2, "rx")
    8
    """
    from .errors import ModelError

    if isinstance(dof, str) and dof in DOF_NAMES:
        k = DOF_NAMES.index(dof)
    elif isinstance(dof, (int, np.integer)) and not isinstance(dof, bool) and 0 <= dof < DOFS_PER_NODE:
        k = int(dof)
    else:
        raise ModelError(f"a DOF is one of {', '.join(DOF_NAMES)} (or 0-2), got {str(dof)[:40]!r}")
    return DOFS_PER_NODE * int(node) + k


def element_dofs(connectivity: NDArray[np.int_]) -> NDArray[np.int_]:
    """(m, 6) global DOFs of two-node elements from their (m, 2) node pairs.

    Examples
    --------
    >>> element_dofs(np.array([[0, 2]])).tolist()
    [[0, 1, 2, 6, 7, 8]]
    """
    connectivity = np.asarray(connectivity, dtype=int)
    local = np.arange(DOFS_PER_NODE)
    n_nodes = connectivity.shape[1]
    return (DOFS_PER_NODE * connectivity[:, :, None] + local).reshape(len(connectivity), DOFS_PER_NODE * n_nodes)


def describe_dof(index: int) -> tuple[int, str]:
    """(node, dof name) of a global DOF index."""
    return int(index) // DOFS_PER_NODE, DOF_NAMES[int(index) % DOFS_PER_NODE]
