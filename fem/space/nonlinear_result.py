"""The result of the space large-displacement solve, and the verdict and solve of its tangent
(:mod:`fem.space.nonlinear`)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import ModelError
from ..lazy import sp
from ..nonlinear import NonlinearSolution


@dataclass(frozen=True)
class SpaceNonlinearSolution(NonlinearSolution):
    """:class:`fem.nonlinear.NonlinearSolution` of a space frame: ``u`` (n_nodes, 6) the
    translations (m) and rotation vectors (rad), ``rotations`` (n_nodes, 3, 3) the nodes'
    rotation matrices, ``forces`` (m, 7) each beam's natural forces (N, M_1, M_2: axial force,
    tension positive, and the end moments in its co-rotated frame, N m)."""

    rotations: NDArray[np.float64] | None = None

    def displacement(self, node: int) -> NDArray[np.float64]:
        """(u_x, u_y, u_z, theta_x, theta_y, theta_z) of ``node``: translation and rotation vector."""
        from ..checks import node_index

        return self.u[node_index(node, self.u.shape[0])]

    def condensed_stiffness(self, node: int) -> NDArray[np.float64]:
        """(6, 6) tangent stiffness at ``node`` at the loaded state (symmetric part), every other
        DOF free: static condensation of K_T, as :meth:`fem.SpaceSolution.condensed_stiffness`."""
        from ..lazy import spla

        dofs = 6 * int(node) + np.arange(6)
        where = np.searchsorted(self.masters, dofs)
        if np.any(where >= len(self.masters)) or np.any(self.masters[np.minimum(where, len(self.masters) - 1)] != dofs):
            raise ModelError(f"{self.model.node_label(int(node))}: its DOFs are not all independent, "
                             "so there is no condensed stiffness at it")
        Kr = sp.csc_matrix(self.reduced)
        Kr = sp.csc_matrix(0.5 * (Kr + Kr.T))
        rest = np.setdiff1d(np.arange(Kr.shape[0]), where)
        K_nn = Kr[where][:, where].toarray()
        if rest.size == 0:
            return K_nn
        K_rn = Kr[rest][:, where].toarray()
        out = K_nn - K_rn.T @ spla.splu(sp.csc_matrix(Kr[rest][:, rest])).solve(K_rn)
        return 0.5 * (out + out.T)

    @property
    def constraint_forces(self) -> NDArray[np.float64]:
        """(n_nodes, 6) forces and moments the constraints exert on each node, f_int - lambda f."""
        return (self.internal - self.load_factor * self.loads).reshape(-1, 6)


SYMMETRY_TOL = 1.0e-9
"""A tangent whose skew part is below this fraction of its largest entry is judged as symmetric."""


def verdict(K_T) -> tuple[bool, NDArray | None]:
    """(stable, pivots) of a tangent.  Symmetric (no moments on the nodes, to
    :data:`SYMMETRY_TOL`): stable where its LDL^T pivots pass :data:`fem.stability.PIVOT_TOL`
    (the plane's verdict), the pivots returned for the stiffness trend.  Not symmetric (nodal
    moments of fixed axis, a non-conservative load): stable where det K_T > 0, i.e. no real
    eigenvalue has crossed zero (divergence; a complex pair -- flutter of a non-conservative
    load -- does not stop a static solve), no pivots (the symmetric part's would be wrong: it
    turns indefinite where the frame is not unstable, the circle of
    tests/test_space_nonlinear_elastica.py at half its moment)."""
    from ..lazy import spla
    from ..nonlinear import factor, pivots
    from ..stability import PIVOT_TOL

    K_T = sp.csc_matrix(K_T)
    if K_T.shape[0] == 0:
        return True, np.ones(0)
    top = float(abs(K_T).max())
    if float(abs(K_T - K_T.T).max()) <= SYMMETRY_TOL * top:
        sym = sp.csc_matrix(0.5 * (K_T + K_T.T))
        ratio = factor(sym)[1]
        return bool(ratio.min() >= PIVOT_TOL), pivots(sym, ratio)
    try:
        lu = spla.splu(K_T)
    except RuntimeError:
        return False, None
    diag = lu.U.diagonal()
    sign = np.prod(np.sign(diag)) * _parity(lu.perm_r) * _parity(lu.perm_c)
    return bool(sign > 0 and np.all(np.abs(diag) > 0)), None


def _parity(perm: NDArray) -> int:
    """+1 or -1: the sign of a permutation (by its cycles)."""
    perm = np.asarray(perm)
    seen = np.zeros(len(perm), dtype=bool)
    sign = 1
    for start in range(len(perm)):
        if seen[start]:
            continue
        length, k = 0, start
        while not seen[k]:
            seen[k] = True
            k = perm[k]
            length += 1
        if length % 2 == 0:
            sign = -sign
    return sign


def solve_tangent(K_T, b: NDArray) -> NDArray | None:
    """K_T^-1 b by sparse LU; None where K_T is singular."""
    from ..lazy import spla

    try:
        x = spla.splu(sp.csc_matrix(K_T)).solve(b)
    except RuntimeError:
        return None
    return x if np.all(np.isfinite(x)) else None
