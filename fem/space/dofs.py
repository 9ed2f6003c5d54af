"""Degrees of freedom in space: 6 per node.

DOF ``6 * node + k`` with k = 0, 1, 2: translations u_x, u_y, u_z (m) and 3, 4, 5: small
rotations r_x, r_y, r_z (rad, right-handed about the global axes).  The plane solver's y-z plane
is the plane x = 0: its (uy, uz, rx) are these DOFs 1, 2, 3.
"""
from __future__ import annotations

DOF_NAMES: tuple[str, ...] = ("ux", "uy", "uz", "rx", "ry", "rz")
DOFS_PER_NODE = 6
