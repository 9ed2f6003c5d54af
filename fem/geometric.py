"""Geometric stiffness of the plane frame's elements from their axial forces, and its assembly.

A member under an axial force N (tension positive) resists a transverse motion with an extra
stiffness K_G(N), linear in N: the work N int (w')^2 ds / 2 of the shortening of its chord.  The
buckling load factors are the lambda of (K + lambda K_G) u = 0 (:mod:`fem.buckling`), and the
second-order ("P-Delta with P-delta") static solve is (K + K_G(N)) u = f with N the converged axial
forces of u (:mod:`fem.second_order`).

Beams: the consistent K_G of the element's transverse interpolation, in its bending DOFs
(v_i, theta_i, v_j, theta_j) (:func:`bending_geometric`):

- Euler-Bernoulli (no shear area): the cubic Hermite functions, the textbook matrix
  N / L [[6/5, L/10, -6/5, L/10], [., 2L^2/15, -L/10, -L^2/30], [., ., 6/5, -L/10], [., ., ., 2L^2/15]]
  (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, ch. 15; McGuire, Gallagher &
  Ziemian, *Matrix Structural Analysis*, 2nd ed., 2000, ch. 9);
- Timoshenko (a shear area): the consistent K_G of the shear-deformable beam's interdependent
  cubic shapes, with phi = 12 E I / (G A_s L^2): the 6/5 becomes (6/5 + 2 phi + phi^2) / (1 + phi)^2,
  L/10 -> L / (10 (1 + phi)^2), 2L^2/15 -> L^2 (2/15 + phi/6 + phi^2/12) / (1 + phi)^2 and
  -L^2/30 -> -L^2 (1/30 + phi/6 + phi^2/12) / (1 + phi)^2 (Przemieniecki 1968, ch. 15; the
  matrix Frame3DD uses with shear on);
- tapered members: the same cubic interpolation (the elastic K stays the exact force-method
  one): an approximation that converges as h^2 with the elements per member (shown in
  ``tests/test_fem_buckling_taper.py``); with a shear area, phi = 12 s / (L^2 b0) from the
  element's own flexibility integrals (its harmonic means of G A_s and E I).

The axial rows are zero (N does not change the axial stiffness at first order; Frame3DD and
McGuire et al. do the same).  N of an element is the mean of its end values (equal without span
loads along it).  A beam with released ends gets T^T K_G T, T the static shape of its release
(:func:`fem.elements.release_shape`): released at both ends it is a bar, and its K_G is the
string stiffness N / L (I - e e^T) of its chord.

Springs: a translational spring between two distinct nodes, along the line that joins them,
carrying N (k times its elongation, tension positive whichever way the spring's direction
points: :func:`chord_tension`), has the string stiffness N / L (I - e e^T) of its chord on
the nodes' translations (:func:`chord_geometric`).  A rotational spring, a spring to the ground
or one between coincident nodes has no chord: no K_G.

Rigid links (:func:`rigid_link_geometric`): the slave s of a link from master m follows
u_s = u_m + (R(theta_m) - I) r, r = x_s - x_m, whose second-order part turns the force f the link
exerts on s into a stiffness on the master's rotations, the Hessian of -f . (R(theta) - I) r:
-(f . r) in the plane (d^2 (R r) / dtheta^2 = -r), (f r^T + r f^T) / 2 - (f . r) I in space (the
rotation vector's second-order part theta x (theta x r) / 2, symmetrized).  It is the term the
co-rotational solve's exact constraint map carries (:mod:`fem.corotational_constraints`) at its
first step: a compressed rigid lever (f . r > 0) softens the master's rotation by f . r, so a
column with a rigid extension buckles at tan(k L) = 1 / (k a), not at the bare column's load.
Revolutes, sphericals, prismatic and cylindrical joints join coincident nodes (no arm): no K_G
(a prismatic joint's direction keeps its initial global one, as in the co-rotational solve).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .lazy import sp

BENDING_DOF = (1, 2, 4, 5)
"""The plane element's local bending DOFs (v_i, theta_i, v_j, theta_j)."""


def bending_geometric(L: NDArray, N: NDArray, phi: NDArray | float = 0.0) -> NDArray[np.float64]:
    """(..., 4, 4) consistent geometric stiffness of one bending plane, DOFs (v_i, theta_i, v_j,
    theta_j), theta = dv/ds (the plane element's; the space element's x-y plane, and its x-z
    plane in (w, -ry)).

    Parameters
    ----------
    L : (...,) array        lengths, m
    N : (...,) array        axial forces, N (tension positive)
    phi : (...,) array      12 E I / (G A_s L^2); 0 for an Euler-Bernoulli beam

    Examples
    --------
    >>> K = bending_geometric(np.array([2.0]), np.array([-10.0]))[0]
    >>> np.round(K[0], 6).tolist()      # -10 / 2 * (6/5, L/10, -6/5, L/10)
    [-6.0, -1.0, 6.0, -1.0]
    """
    L, N = np.asarray(L, dtype=float), np.asarray(N, dtype=float)
    phi = np.broadcast_to(np.asarray(phi, dtype=float), L.shape)
    d = (1.0 + phi) ** 2
    a = N / L * (1.2 + 2.0 * phi + phi**2) / d            # v v
    b = N / 10.0 / d                                       # v theta
    c = N * L * (2.0 / 15.0 + phi / 6.0 + phi**2 / 12.0) / d   # theta theta, same end
    e = -N * L * (1.0 / 30.0 + phi / 6.0 + phi**2 / 12.0) / d  # theta theta, other end
    K = np.empty(L.shape + (4, 4))
    rows = ((a, b, -a, b), (b, c, -b, e), (-a, -b, a, -b), (b, e, -b, c))
    for r, row in enumerate(rows):
        for q, value in enumerate(row):
            K[..., r, q] = value
    return K


def beam_geometric_local(L: NDArray, N: NDArray, phi: NDArray | float = 0.0) -> NDArray[np.float64]:
    """(..., 6, 6) local geometric stiffness of plane beam elements (DOFs u, v, theta per node):
    :func:`bending_geometric` in :data:`BENDING_DOF`, the axial rows zero."""
    L = np.asarray(L, dtype=float)
    K = np.zeros(L.shape + (6, 6))
    b = np.array(BENDING_DOF)
    K[..., b[:, None], b[None, :]] = bending_geometric(L, N, phi)
    return K


def chord_geometric(N: NDArray, gap: NDArray) -> NDArray[np.float64]:
    """(..., 2d, 2d) string stiffness N / L [[P, -P], [-P, P]], P = I - e e^T, of chords from node
    i to node j (``gap`` (..., d) = x_j - x_i, L its length, e = gap / L) under axial forces N
    (...,) on the nodes' d translations: a bar (or spring) under tension resists turning.

    >>> chord_geometric(np.array([2.0]), np.array([[0.0, 1.0]]))[0, 0].tolist() == [2.0, 0.0, -2.0, 0.0]  # N/L across
    True
    """
    gap = np.asarray(gap, dtype=float)
    L = np.linalg.norm(gap, axis=-1)
    e = gap / L[..., None]
    d = gap.shape[-1]
    P = (np.asarray(N, dtype=float) / L)[..., None, None] * (np.eye(d) - e[..., :, None] * e[..., None, :])
    return np.concatenate([np.concatenate([P, -P], axis=-1), np.concatenate([-P, P], axis=-1)], axis=-2)


def released_geometric(K_G: NDArray, T: NDArray | None, rows: NDArray | None) -> NDArray[np.float64]:
    """K_G with the released elements ``rows`` replaced by T^T K_G T (T (k, n, n) their static
    shapes, :func:`fem.elements.static_shape`); unchanged where there are none."""
    if rows is None or len(rows) == 0:
        return K_G
    out = np.array(K_G, copy=True)
    out[rows] = np.einsum("kai,kab,kbj->kij", T, K_G[rows], T)
    return out


# ------------------------------------------------------------------------- the plane model
def shear_ratio(model, beams) -> NDArray[np.float64]:
    """(m,) phi = 12 s / (L^2 b0) of each plane beam (s = int ds / (G A_s), b0 = int ds / (E I):
    12 E I / (G A_s L^2) on a prismatic element), 0 without a shear area."""
    from .sections import shear_moments

    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    index = table[:, 2].astype(int)
    phi = np.zeros(len(beams.L))
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(index == k)
        if rows.size and section.As is not None:
            s = shear_moments(section, table[rows, 3], table[rows, 4], (0,), model.taper)[0] * beams.L[rows]
            phi[rows] = 12.0 * s / (beams.L[rows] ** 2 * beams.flexibility[1, rows])
    return phi


def axial_forces(solution, case: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The axial forces of load case ``case`` of a plane solution: per beam the mean of its end
    values (N, tension positive; the elastic end forces, span loads included) (m,), and per
    spring its force (n_springs,), a chord spring's tension positive whichever way its
    direction points (:func:`chord_tension`)."""
    u_local = np.einsum("mab,mb->ma", solution.beams.R, solution.element_displacements[case])
    q = np.einsum("mab,mb->ma", solution.beams.K_local, u_local)
    if solution.fixed_end is not None:
        q = q + solution.fixed_end[case]
    model = solution.model
    found = chords(model)
    return 0.5 * (q[:, 3] - q[:, 0]), chord_tension(model, found, [model.springs[k][3] for k, _, _ in found],
                                                    solution.spring_forces[case])


def chord_tension(model, found: list[tuple[int, int, int]], directions: list, forces: NDArray) -> NDArray[np.float64]:
    """``forces`` (n_links,) -- k times the elongation along each spring's own direction -- with the
    chords ``found`` ((link, i, j), ``directions`` theirs) made tension positive: negated where the
    direction points from j to i (the force is then positive when the spring is shortened)."""
    out = np.array(forces, dtype=float, copy=True)
    coords = np.asarray(model.nodes, dtype=float)
    for (k, i, j), d in zip(found, directions):
        if float(np.dot(d, coords[j] - coords[i])) < 0.0:
            out[k] = -out[k]
    return out


def chords(model) -> list[tuple[int, int, int]]:
    """(spring, i, j) of the plane model's translational springs between distinct nodes: those
    with a chord (and so a geometric stiffness)."""
    size = model._size()
    return [(k, i, j) for k, (i, j, _, d) in enumerate(model.springs)
            if j >= 0 and d is not None and np.hypot(*np.subtract(model.nodes[j], model.nodes[i])) > 1e-12 * size]


def geometric_matrix(model, beams, N: NDArray, N_springs: NDArray) -> tuple[sp.csr_matrix, NDArray]:
    """The global geometric stiffness (n_dof, n_dof) of a plane model under beam axial forces
    ``N`` (m,) and spring forces ``N_springs`` (n_springs,), with the beams' local K_G (m, 6, 6)."""
    from .assembly import assemble
    from .dofs import DOFS_PER_NODE
    from .elements import beam_stiffness_global, release_shape

    K_local = beam_geometric_local(beams.L, N, shear_ratio(model, beams))
    if beams.released is not None:
        rows, T, _ = release_shape(beams.K_full, beams.released)
        K_local = released_geometric(K_local, T, rows)
    groups = [(beam_stiffness_global(beams.R, K_local), beams.dofs)]
    found = chords(model)
    if found:
        groups.append(chord_group(model.nodes, found, N_springs, DOFS_PER_NODE))
    return assemble(model.n_dof, *groups), K_local


def chord_group(nodes, found: list[tuple[int, int, int]], N_links: NDArray, dofs_per_node: int):
    """(K_G (k, 2d, 2d), DOFs (k, 2d)) of the chords ``found`` ((link, i, j), :func:`chords`) under
    the link forces ``N_links`` (n_links,), on the translations of nodes (n, d) -- plane or space."""
    k, i, j = (np.array(v, dtype=int) for v in zip(*found))
    coords = np.asarray(nodes, dtype=float)
    d = coords.shape[1]
    dofs = np.concatenate([dofs_per_node * i[:, None] + np.arange(d), dofs_per_node * j[:, None] + np.arange(d)], axis=1)
    return chord_geometric(np.asarray(N_links)[k], coords[j] - coords[i]), dofs


# ------------------------------------------------------------------------- rigid links (plane and space)
def rigid_links(model) -> list[tuple[str, int, int]]:
    """(name, master, slave) of the rigid links of a plane or space model."""
    return [(c.name, c.nodes[0], c.nodes[-1]) for c in model.constraints if c.kind == "rigid_link"]


def rigid_link_forces(model, solution, case: int = 0) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The forces f (k, d) the rigid links of ``model`` exert on their slaves in load case ``case``
    of ``solution`` (its multipliers, N) and their offsets r = x_s - x_m (k, d), m; d = 2 in the
    plane, 3 in space (the order of :func:`rigid_links`)."""
    nodes = np.asarray(model.nodes, dtype=float)
    d = nodes.shape[1]
    found = rigid_links(model)
    f = np.array([solution.constraint_force(name, case)[:d] for name, _, _ in found]).reshape(-1, d)
    r = np.array([nodes[s] - nodes[m] for _, m, s in found]).reshape(-1, d)
    return f, r


def rigid_link_axial_forces(model, solution, case: int = 0) -> NDArray[np.float64]:
    """(k,) each rigid link's force along its offset, tension positive (-f . r / |r|, N; 0 for a
    link between coincident nodes): what :func:`fem.buckling.check_compression` counts."""
    f, r = rigid_link_forces(model, solution, case)
    length = np.linalg.norm(r, axis=1)
    return np.where(length > 0, -np.einsum("kd,kd->k", f, r) / np.where(length > 0, length, 1.0), 0.0)


def rigid_link_geometric(model, solution, case: int = 0) -> sp.csr_matrix:
    """(n_dof, n_dof) the rigid links' geometric stiffness under the link forces of load case
    ``case`` of ``solution`` (the module docstring), on each master's rotations: -(f . r) in the
    plane, (f r^T + r f^T) / 2 - (f . r) I in space (f the force on the slave, r = x_s - x_m).

    >>> from fem import FrameModel
    >>> m = FrameModel(); a, b = m.add_node(0.0, 0.0), m.add_node(0.0, 2.0)
    >>> _ = m.fix(a, ("uy", "uz")); _ = m.add_ground_spring(a, 1e3); _ = m.rigid_link(a, b)
    >>> m.add_load(b, 0.0, -5.0)
    >>> float(rigid_link_geometric(m, m.solve())[2, 2])      # -(f . r) = -(5 * 2): the lever pushed down
    -10.0
    """
    n = model.n_dof
    f, r = rigid_link_forces(model, solution, case)
    if len(f) == 0:
        return sp.csr_matrix((n, n))
    d = f.shape[1]
    masters = np.array([m for _, m, _ in rigid_links(model)], dtype=int)
    fr = np.einsum("kd,kd->k", f, r)
    if d == 2:
        blocks, dofs = -fr[:, None, None], (3 * masters + 2)[:, None]
    else:
        blocks = 0.5 * (f[:, :, None] * r[:, None, :] + r[:, :, None] * f[:, None, :]) - fr[:, None, None] * np.eye(3)
        dofs = 6 * masters[:, None] + np.arange(3, 6)
    p = dofs.shape[1]
    rows = np.repeat(dofs, p, axis=1).ravel()
    cols = np.tile(dofs, (1, p)).ravel()
    return sp.csr_matrix((blocks.ravel(), (rows, cols)), shape=(n, n))
