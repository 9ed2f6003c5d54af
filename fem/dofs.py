"""Degrees of freedom: 3 per node in the plane y-z (the functions take the names of another
node layout: the space solver's six).

DOF ``3 * node + k`` with k = 0: u_y (m), 1: u_z (m), 2: theta_x (rad, counter-clockwise from
+y towards +z).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

DOFS_PER_NODE = 3
DOF_NAMES: tuple[str, ...] = ("uy", "uz", "rx")


def dof_index(node: int, dof: str | int, names: tuple[str, ...] = DOF_NAMES) -> int:
    """Global index of ``dof`` ("uy", "uz", "rx" or 0-2) at ``node``; ``names`` the DOF names of
    a node (the space solver's six, :data:`fem.space.dofs.DOF_NAMES`).

    >>> dof_index(2, "rx")
    8
    """
    from .errors import ModelError

    per_node = len(names)
    if isinstance(dof, str) and dof in names:
        k = names.index(dof)
    elif isinstance(dof, (int, np.integer)) and not isinstance(dof, bool) and 0 <= dof < per_node:
        k = int(dof)
    else:
        raise ModelError(f"a DOF is one of {', '.join(names)} (or 0-{per_node - 1}), got {str(dof)[:40]!r}")
    return per_node * int(node) + k


def element_dofs(connectivity: NDArray[np.int_], per_node: int = DOFS_PER_NODE) -> NDArray[np.int_]:
    """(m, 2 per_node) global DOFs of two-node elements from their (m, 2) node pairs.

    Examples
    --------
    >>> element_dofs(np.array([[0, 2]])).tolist()
    [[0, 1, 2, 6, 7, 8]]
    """
    connectivity = np.asarray(connectivity, dtype=int)
    local = np.arange(per_node)
    n_nodes = connectivity.shape[1]
    return (per_node * connectivity[:, :, None] + local).reshape(len(connectivity), per_node * n_nodes)


def describe_dof(index: int, names: tuple[str, ...] = DOF_NAMES) -> tuple[int, str]:
    """(node, dof name) of a global DOF index, ``names`` the DOF names of a node."""
    return int(index) // len(names), names[int(index) % len(names)]
