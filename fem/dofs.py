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
    """Global index of ``dof`` ("uy", "uz", "rx" or 0-2) at ``node``."""
    k = DOF_NAMES.index(dof) if isinstance(dof, str) else int(dof)
    if not 0 <= k < DOFS_PER_NODE:
        raise ValueError(f"a DOF is one of {DOF_NAMES}, got {dof!r}")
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
