"""End releases of space beams (hinges about a local axis), exact by static condensation.

The local stiffness of a straight beam falls apart into four independent blocks: axial, torsion
and one bending block per plane.  A released bending rotation (ry or rz at end i or j) is
condensed within its plane by the plane solver's own condensation
(:func:`fem.elements.condense_released`, which builds the condensed block of its exact rank:
one bending mode with one end released, none with both), the x-y plane being the plane solver's
(u, v, rz) and the x-z plane the same in (u, w, -ry); a released twist (rx at either end) leaves
the element without torsional stiffness (its torsion block is zero, exactly).  The fixed-end
forces of span loads are condensed alike (r_c = T^T r).  The mass follows the same static
shape (:func:`released_dofs` for :func:`fem.elements.static_shape`, M_c = T^T M T): a released
bending rotation moves with the element's bending shape, a twist released at one end turns
with the other end, and one released at both ends is the element's own free spin (dropped).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..elements import condense_released

RELEASE_DOFS = ("rx", "ry", "rz")
"""The local rotations an end can release: the twist and the two bending rotations."""
_PLANES = {"rz": (np.array([0, 1, 5, 6, 7, 11]), np.ones(6)),
           "ry": (np.array([0, 2, 4, 6, 8, 10]), np.array([1.0, 1.0, -1.0, 1.0, 1.0, -1.0]))}
_TWIST = np.array([3, 9])
_END_DOF = {"rx": (3, 9), "ry": (4, 10), "rz": (5, 11)}   # local DOF at end i and at end j


def release_flags(model) -> NDArray[np.int_] | None:
    """(m, 3) flags per beam for (rx, ry, rz): 0 none, 1 end i, 2 end j, 3 both; None without."""
    if not model.releases:
        return None
    flags = np.zeros((len(model.beams), 3), dtype=int)
    for beam, by_dof in model.releases.items():
        for dof, flag in by_dof.items():
            flags[beam, RELEASE_DOFS.index(dof)] = flag
    return flags


def condense(K_local: NDArray, flags: NDArray, fixed_end: NDArray | None = None):
    """(K_c (m, 12, 12), r_c (c, m, 12) or None): the local stiffness and fixed-end forces of
    beams with the released rotations ``flags`` (m, 3) condensed out."""
    K = np.array(K_local, dtype=float, copy=True)
    r = None if fixed_end is None else np.array(fixed_end, dtype=float, copy=True)
    for dof, (idx, sign) in _PLANES.items():
        f = flags[:, RELEASE_DOFS.index(dof)]
        rows = np.flatnonzero(f)
        if rows.size == 0:
            continue
        block = K_local[rows][:, idx][:, :, idx] * sign[:, None] * sign[None, :]
        part = None if r is None else r[:, rows][:, :, idx] * sign
        Kc, rc = condense_released(block, f[rows], part)
        K[rows[:, None, None], idx[None, :, None], idx[None, None, :]] = Kc * sign[:, None] * sign[None, :]
        if r is not None:
            r[:, rows[:, None], idx[None, :]] = rc * sign
    twist = np.flatnonzero(flags[:, 0])
    K[twist[:, None, None], _TWIST[None, :, None], _TWIST[None, None, :]] = 0.0
    if r is not None:
        r[:, twist[:, None], _TWIST[None, :]] = 0.0
    return K, r


def released_dofs(flags: NDArray) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """The local DOFs (of 12) the release ``flags`` (m, 3) free, as ``(released, dropped)``
    (m, 12) masks for :func:`fem.elements.static_shape`: the released rotations, and the twist
    of a beam released in twist at both ends (no stiffness holds it: dropped)."""
    flags = np.asarray(flags, dtype=int)
    released = np.zeros((len(flags), 12), dtype=bool)
    for k, dof in enumerate(RELEASE_DOFS):
        i, j = _END_DOF[dof]
        released[:, i] = (flags[:, k] & 1) > 0
        released[:, j] = (flags[:, k] & 2) > 0
    dropped = np.zeros_like(released)
    dropped[:, _TWIST] = (flags[:, 0] == 3)[:, None]
    return released, dropped
