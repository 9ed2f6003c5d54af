"""Geometric stiffness of the space frame's elements from their axial forces, and its assembly.

The plane kernels of :mod:`fem.geometric` in both bending planes (the consistent K_G of the
cubic interpolation, Przemieniecki 1968 ch. 15 / McGuire, Gallagher & Ziemian 2000 ch. 9;
with shear areas the shear-deformable one of Przemieniecki ch. 15, phi per plane): the x-y
plane in (v, rz) with phi_y = 12 sy / (L^2 bz0), the x-z plane in (w, -ry) with
phi_z = 12 sz / (L^2 by0) (12 E Iz / (G Asy L^2) and 12 E Iy / (G Asz L^2) on a prismatic
element).  The axial and the torsion rows are zero: the axial force's work on the twist (the
Wagner term N I_p / (A L) of a thin-walled bar, in Frame3DD as N J / (A L)) is left out, so
torsional and flexural-torsional buckling are not modelled -- only flexural buckling in both
planes.  Tapered members, end releases (T^T K_G T of the release's static shape), and
translational springs between distinct nodes (the chord's N / L (I - e e^T)) as in the plane;
rotational springs, bushings, springs to the ground and the joints between coincident nodes
carry no geometric stiffness.  The rigid links' term, (f r^T + r f^T) / 2 - (f . r) I on the
master's rotations from the link forces, is :func:`fem.geometric.rigid_link_geometric` (plane
and space alike), added by :func:`fem.buckling.geometric_stiffness`.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..geometric import bending_geometric, chord_group, chord_tension, released_geometric
from ..lazy import sp

XY_PLANE = np.array([1, 5, 7, 11])
"""Local (v_i, rz_i, v_j, rz_j): bending in the x-y plane, theta = rz."""
XZ_PLANE = np.array([2, 4, 8, 10])
"""Local (w_i, ry_i, w_j, ry_j): bending in the x-z plane, theta = -ry."""
_XZ_SIGN = np.array([1.0, -1.0, 1.0, -1.0])


def beam_geometric_local(L: NDArray, N: NDArray, phi_y: NDArray | float = 0.0,
                         phi_z: NDArray | float = 0.0) -> NDArray[np.float64]:
    """(..., 12, 12) local geometric stiffness of space beam elements under axial forces N (...,)
    (tension positive), both bending planes (the module docstring).

    >>> K = beam_geometric_local(np.array([1.0]), np.array([-1.0]))[0]
    >>> float(K[1, 1]), float(K[2, 2]), float(K[2, 4]), float(K[1, 5])   # -6/5, -6/5, +1/10, -1/10
    (-1.2, -1.2, 0.1, -0.1)
    """
    L = np.asarray(L, dtype=float)
    K = np.zeros(L.shape + (12, 12))
    K[..., XY_PLANE[:, None], XY_PLANE[None, :]] = bending_geometric(L, N, phi_y)
    K[..., XZ_PLANE[:, None], XZ_PLANE[None, :]] = bending_geometric(L, N, phi_z) * np.outer(_XZ_SIGN, _XZ_SIGN)
    return K


def axial_forces(solution, case: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The axial forces of load case ``case`` of a space solution: per beam the mean of its end
    values (N, tension positive; elastic end forces, span loads included) (m,), and per link its
    spring force (NaN for bushings; rotational springs get no K_G) (n_links,), a chord spring's
    tension positive whichever way its direction points (:func:`fem.geometric.chord_tension`)."""
    u_local = solution.element_local_displacements[case]
    q = np.einsum("mab,mb->ma", solution.beams.K_local, u_local)
    if solution.fixed_end is not None:
        q = q + solution.fixed_end[case]
    model = solution.model
    found = chords(model)
    return 0.5 * (q[:, 6] - q[:, 0]), chord_tension(model, found, [model.link_kinds[k][2] for k, _, _ in found],
                                                    solution.spring_forces[case])


def chords(model) -> list[tuple[int, int, int]]:
    """(link, i, j) of the translational springs between distinct nodes: those with a chord."""
    out = []
    for k, ((i, j, _), (kind, _, _)) in enumerate(zip(model.links, model.link_kinds)):
        if kind == "spring" and j >= 0 and model._gap(i, j) > 1e-12 * model._size():
            out.append((k, i, j))
    return out


def geometric_matrix(model, beams, N: NDArray, N_links: NDArray) -> tuple[sp.csr_matrix, NDArray]:
    """The global geometric stiffness (n_dof, n_dof) of a space model under beam axial forces
    ``N`` (m,) and link forces ``N_links`` (n_links,), with the beams' local K_G (m, 12, 12)."""
    from ..assembly import assemble
    from ..elements import static_shape
    from .dofs import DOFS_PER_NODE
    from .element import to_global
    from .releases import released_dofs

    f = beams.flexibility
    with np.errstate(divide="ignore", invalid="ignore"):
        phi_y = np.nan_to_num(12.0 * f[8] / (beams.L**2 * f[2]))
        phi_z = np.nan_to_num(12.0 * f[9] / (beams.L**2 * f[5]))
    K_local = beam_geometric_local(beams.L, N, phi_y, phi_z)
    if beams.released is not None:
        rows, T, _ = static_shape(beams.K_full, *released_dofs(beams.released))
        K_local = released_geometric(K_local, T, rows)
    groups = [(to_global(beams.R, K_local), beams.dofs)]
    found = chords(model)
    if found:
        groups.append(chord_group(model.nodes, found, N_links, DOFS_PER_NODE))
    return assemble(model.n_dof, *groups), K_local
