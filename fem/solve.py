"""Solve a frame model and post-process: displacements, reactions, joint forces, end forces,
energies and stresses.

Constraint forces come from the Lagrange multipliers of the constraint equations G u = g:
K u - f = G^T lambda, solved as (G G^T) lambda = G (K u - f).  The force a joint exerts on its
slave node is the part of G^T lambda from its own equations.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from . import constraints as cons
from .assembly import BeamArrays, SpringArrays, stiffness_matrix
from .dofs import DOFS_PER_NODE, describe_dof
from .elements import section_forces, spring_energies, spring_forces
from .errors import MechanismError, ModelError, SolveError

MECHANISM_TOL = 1e-11
"""Eigenvalues of the diagonally scaled reduced stiffness below this times the largest are zero."""
DENSE_CHECK_MAX = 2000
"""Reduced systems up to this size get a dense eigenvalue check (null space, condition number)."""
RESIDUAL_TOL = 1e-10
"""Largest accepted normwise backward error of the solve."""


@dataclass(frozen=True)
class Solution:
    """Results of all load cases of a solved model.

    Attributes
    ----------
    model : FrameModel
    u : (n_cases, n_nodes, 3) ndarray
        Nodal displacements (u_y, u_z in m; theta_x in rad).
    loads : (n_dof, n_cases) ndarray
    beams : BeamArrays
    springs : SpringArrays
    multipliers : (n_cases, n_equations) ndarray
        Lagrange multiplier of each constraint equation, in model.constraints order.
    condition : float
        Condition number of the diagonally scaled reduced stiffness (an estimate for large models).
    residual : (n_cases,) ndarray
        Normwise backward error ||K_r u_M - f_r|| / (||K_r|| ||u_M|| + ||f_r||) per load case.
    """

    model: object
    u: NDArray[np.float64]
    loads: NDArray[np.float64]
    beams: BeamArrays
    springs: SpringArrays
    G: sp.csr_matrix
    multipliers: NDArray[np.float64]
    condition: float
    residual: NDArray[np.float64]

    @property
    def n_cases(self) -> int:
        return self.u.shape[0]

    def displacement(self, node: int, case: int = 0) -> NDArray[np.float64]:
        """(u_y, u_z, theta_x) of ``node`` in load case ``case``."""
        return self.u[case, node]

    # ------------------------------------------------------------------ constraint forces
    def _equation_slices(self) -> dict[str, slice]:
        out, start = {}, 0
        for c in self.model.constraints:
            out[c.name] = slice(start, start + len(c.equations))
            start += len(c.equations)
        return out

    def constraint_force(self, name: str, case: int = 0) -> NDArray[np.float64]:
        """Force (f_y, f_z in N) and moment (m_x, N m) that constraint ``name`` exerts on its
        slave node (for a support: the reaction on the supported node)."""
        slices = self._equation_slices()
        if name not in slices:
            raise KeyError(f"no constraint named {name!r}; the model has {', '.join(slices)}")
        constraint = next(c for c in self.model.constraints if c.name == name)
        node = constraint.nodes[-1] if constraint.kind in ("rigid_link", "revolute", "prismatic") else constraint.nodes[0]
        part = self.G[slices[name]].T @ self.multipliers[case, slices[name]]
        return np.asarray(part[DOFS_PER_NODE * node: DOFS_PER_NODE * node + 3]).ravel()

    def reactions(self, case: int = 0) -> NDArray[np.float64]:
        """(n_nodes, 3) forces and moments that the supports and rollers exert on the nodes."""
        slices = self._equation_slices()
        total = np.zeros(self.model.n_dof)
        for c in self.model.constraints:
            if c.kind in ("support", "roller"):
                total += self.G[slices[c.name]].T @ self.multipliers[case, slices[c.name]]
        return total.reshape(-1, 3)

    # ------------------------------------------------------------------------ elements
    @property
    def element_displacements(self) -> NDArray[np.float64]:
        """(n_cases, m, 6) global displacements of each beam's two nodes."""
        flat = self.u.reshape(self.n_cases, -1)
        return flat[:, self.beams.dofs]

    @property
    def end_forces(self) -> NDArray[np.float64]:
        """(n_cases, m, 6) forces the nodes exert on each beam, in local axes
        (Fx_i, Fy_i, M_i, Fx_j, Fy_j, M_j); see :mod:`fem.elements` for the convention."""
        u_local = np.einsum("mab,cmb->cma", self.beams.R, self.element_displacements)
        return np.einsum("mab,cmb->cma", self.beams.K_local, u_local)

    def section_forces(self, stations: int = 2) -> tuple[NDArray, NDArray, NDArray]:
        """N, V, M, each (n_cases, m, stations), at ``stations`` equidistant points i -> j."""
        s = self.beams.L[:, None] * np.linspace(0.0, 1.0, stations)[None, :]
        return section_forces(self.end_forces, self.beams.L, s)

    @property
    def beam_energy(self) -> NDArray[np.float64]:
        """(n_cases, m) strain energy of each beam, J."""
        ue = self.element_displacements
        return 0.5 * np.einsum("cma,mab,cmb->cm", ue, self.beams.K, ue)

    @property
    def spring_energy(self) -> NDArray[np.float64]:
        """(n_cases, n_springs) strain energy of each spring, J (model.springs order)."""
        return spring_energies(self.spring_forces, self.model.springs)

    @property
    def spring_forces(self) -> NDArray[np.float64]:
        """(n_cases, n_springs) spring force (N or N m): k times elongation along the direction
        (u_j - u_i, or u_i for a spring to ground); positive when stretched."""
        return spring_forces(self.u, self.model.springs)

    def sigma_max(self, stations: int = 21) -> NDArray[np.float64]:
        """(n_cases, m) max over the element of |N|/A + |M| c / I, Pa; NaN where c is not given."""
        model = self.model
        table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
        t = np.linspace(0.0, 1.0, stations)
        N, _, M = self.section_forces(stations)
        out = np.full(N.shape[:2], np.nan)
        for k, section in enumerate(model.sections):
            rows = np.flatnonzero(table[:, 2].astype(int) == k)
            if rows.size == 0 or section.c is None:
                continue
            xi = table[rows, 3, None] + (table[rows, 4] - table[rows, 3])[:, None] * t
            A, I = section.values("A", xi), section.values("I", xi)
            c = section.values("c", xi)
            out[:, rows] = np.max(np.abs(N[:, rows]) / A + np.abs(M[:, rows]) * c / I, axis=2)
        return out


def _describe(model, dofs) -> list[tuple[int, str]]:
    return [describe_dof(d) for d in dofs]


def _free_text(model, free: list[tuple[int, str]], limit: int = 12) -> str:
    text = ", ".join(f"{model.node_label(n)} {d}" for n, d in free[:limit])
    return text + (f" and {len(free) - limit} more" if len(free) > limit else "")


def check_mechanism(model, Kr: sp.csr_matrix, masters: NDArray) -> float:
    """Raise :class:`MechanismError` naming the free nodes/DOFs if K_r is singular; return cond."""
    n = Kr.shape[0]
    d = Kr.diagonal()
    zero = np.flatnonzero(~(d > 0))
    if zero.size:
        free = _describe(model, masters[zero])
        raise MechanismError(
            f"the model is a mechanism: {len(free)} DOF(s) have no stiffness at all: {_free_text(model, free)}",
            free, np.inf)
    if n == 0:
        return 1.0
    scale = 1.0 / np.sqrt(d)
    S = sp.diags(scale) @ Kr @ sp.diags(scale)
    if n > DENSE_CHECK_MAX:
        return np.nan
    w, v = la.eigh(S.toarray())
    w_max = max(w[-1], 0.0)
    null = np.flatnonzero(w < MECHANISM_TOL * w_max)
    if null.size:
        weight = np.max(np.abs(v[:, null]), axis=1)
        involved = np.flatnonzero(weight > 1e-3 * weight.max())
        free = _describe(model, masters[involved[np.argsort(-weight[involved])]])
        raise MechanismError(
            f"the model is a mechanism: {null.size} zero-energy mode(s) (scaled cond = "
            f"{w_max / max(w[0], 1e-300):.3g}); free: {_free_text(model, sorted(free))}",
            sorted(free), np.inf)
    return float(w_max / w[0])


def backward_error(K: sp.spmatrix, u: NDArray, f: NDArray) -> NDArray[np.float64]:
    """Normwise backward error per load case, ||K u - f|| / (||K|| ||u|| + ||f||) (infinity norms).

    A backward-stable solve gives ~1e-16 however ill-conditioned K is.
    """
    r = np.abs(K @ u - f).max(axis=0)
    scale = spla.norm(K, np.inf) * np.abs(u).max(axis=0) + np.abs(f).max(axis=0)
    return np.where(scale > 0, r / np.where(scale > 0, scale, 1.0), 0.0)


def solve(model, loads: NDArray | None = None, check: bool = True) -> Solution:
    """Assemble, eliminate the constraints, solve every load case on one factorization.

    Parameters
    ----------
    model : FrameModel
    loads : (n_dof, n_cases) ndarray, optional
        Nodal loads; default: the model's own load cases (:meth:`FrameModel.load_matrix`).
    check : bool
        Run the mechanism check before the solve (a dense eigenvalue check up to
        ``DENSE_CHECK_MAX`` independent DOFs, LU pivots beyond).

    Raises
    ------
    MechanismError
        The model can move without deforming; the message names the free nodes and DOFs.
    SolveError
        The backward error of the solve exceeds ``RESIDUAL_TOL``.
    """
    if model.n_nodes == 0:
        raise ModelError("the model has no nodes")
    K, beams, springs = stiffness_matrix(model)
    F = model.load_matrix() if loads is None else np.asarray(loads, dtype=float).reshape(model.n_dof, -1)
    equations, owners = [], []
    for c in model.constraints:
        equations += c.equations
        owners += [c.name] * len(c.equations)
    T, g, masters = cons.reduction(model.n_dof, equations, owners)
    Kr = (T.T @ K @ T).tocsc()
    fr = T.T @ (F - (K @ g)[:, None])
    condition = check_mechanism(model, Kr, masters) if check else np.nan
    lu = spla.splu(Kr)
    if model.n_dof and np.isnan(condition):
        pivots = np.abs(lu.U.diagonal())
        if pivots.min() < MECHANISM_TOL * pivots.max():
            bad = lu.perm_c[np.flatnonzero(pivots < MECHANISM_TOL * pivots.max())]
            free = sorted(_describe(model, masters[bad]))
            raise MechanismError(f"the model is a mechanism (LU pivot ratio {pivots.min() / pivots.max():.3g}); "
                                 f"free: {_free_text(model, free)}", free, np.inf)
        condition = float(pivots.max() / pivots.min())
    fr = np.ascontiguousarray(fr)
    uM = lu.solve(fr)
    uM += lu.solve(np.ascontiguousarray(fr - Kr @ uM))  # one step of iterative refinement
    residual = backward_error(Kr, uM, fr)
    if np.any(residual > RESIDUAL_TOL):
        raise SolveError(f"the solve is inaccurate: backward error {residual.max():.3g} > {RESIDUAL_TOL:g} "
                         f"(scaled condition number {condition:.3g})")
    U = T @ uM + g[:, None]
    G = cons.constraint_matrix(model.n_dof, equations)
    if G.shape[0]:
        r = K @ U - F
        GGt = (G @ G.T).tocsc()
        lam = spla.splu(GGt).solve(np.ascontiguousarray(G @ r))
    else:
        lam = np.zeros((0, F.shape[1]))
    return Solution(model=model, u=U.T.reshape(F.shape[1], model.n_nodes, 3), loads=F, beams=beams,
                    springs=springs, G=G, multipliers=lam.T, condition=condition, residual=residual)
