"""Solve a frame model and post-process: displacements, reactions, joint forces, end forces,
energies and stresses.

Constraint forces come from the Lagrange multipliers of the constraint equations G u = g:
K u - f = G^T lambda, solved as (G G^T) lambda = G (K u - f).  The force a joint exerts on its
slave node is the part of G^T lambda from its own equations.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .lazy import sp, spla

from . import constraints as cons
from .assembly import BeamArrays, SpringArrays, balanced_stiffness_matrix, stiffness_matrix
from .dofs import DOF_NAMES, DOFS_PER_NODE, describe_dof
from .elements import section_forces, spring_energies, spring_forces
from .checks import frame_model, node_index, whole
from .errors import IllConditionedError, MechanismError, ModelError, SolveError
from .stability import (MODE_WEIGHT, PIVOT_TOL, SUSPECT_PRODUCT, balanced_null_modes, sparse_factor,
                        zero_energy_modes)

MECHANISM_TOL = PIVOT_TOL
"""A pivot below this fraction of its own diagonal is numerically zero (see :mod:`fem.stability`)."""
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
        Stiffness ratio of the reduced stiffness: 1 / (smallest pivot over its own diagonal), see
        :mod:`fem.stability`; a solve loses about log10 of it in digits (NaN with check=False).
    residual : (n_cases,) ndarray
        Normwise backward error ||K_r u_M - f_r|| / (||K_r|| ||u_M|| + ||f_r||) per load case.
    reduced : (n_master, n_master) csc_matrix
        The reduced stiffness K_r = T^T K T over the independent DOFs ``masters``.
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
    reduced: sp.csc_matrix | None = None
    masters: NDArray[np.int_] | None = None
    fixed_end: NDArray[np.float64] | None = None
    """(n_cases, m, 6) local forces the nodes exert on each beam under its span loads alone (the
    beam clamped at both ends); None without span loads."""
    span: tuple[NDArray, NDArray] | None = None
    """(px, py), each (n_cases, 3, m): the span loads' local polynomial coefficients (fem.loads)."""
    geometric: NDArray[np.float64] | None = None
    """(n_cases, m, 6, 6) each beam's local geometric stiffness of a second-order solve
    (``FrameModel.solve(geometric=True)``, :mod:`fem.second_order`), in its end forces; None for a linear one."""
    iterations: NDArray[np.int_] | None = None
    """(n_cases,) the solves each case's second-order iteration took; None for a linear solve."""

    @property
    def n_cases(self) -> int:
        return self.u.shape[0]

    def displacement(self, node: int, case: int = 0) -> NDArray[np.float64]:
        """(u_y, u_z, theta_x) of ``node`` in load case ``case``."""
        node = node_index(node, self.u.shape[1])
        case = whole(case, "load case")
        if case >= self.n_cases:
            raise ModelError(f"load case {case} does not exist (the solution has {self.n_cases}, numbered from 0)")
        return self.u[case, node]

    def condensed_stiffness(self, node: int) -> NDArray[np.float64]:
        """(3, 3) stiffness at ``node`` with every other DOF free (static condensation of K_r).

        K_nn - K_nr K_rr^-1 K_rn: K_rr (the node held) is regular for a stable model and, near a
        singularity of the mechanism it holds, far better conditioned than K_r, so this is exact
        to rounding where the inverse of the node's compliance would not be.  The node's three
        DOFs must be independent (not slaves of a constraint).
        """
        dofs = DOFS_PER_NODE * int(node) + np.arange(DOFS_PER_NODE)
        where = np.searchsorted(self.masters, dofs)
        if np.any(where >= len(self.masters)) or np.any(self.masters[np.minimum(where, len(self.masters) - 1)] != dofs):
            raise ModelError(f"{self.model.node_label(int(node))}: its DOFs are not all independent, "
                             "so there is no condensed stiffness at it")
        Kr = sp.csc_matrix(self.reduced)
        rest = np.setdiff1d(np.arange(Kr.shape[0]), where)
        K_nn = Kr[where][:, where].toarray()
        if rest.size == 0:
            return K_nn
        K_rn = Kr[rest][:, where].toarray()
        X = spla.splu(sp.csc_matrix(Kr[rest][:, rest])).solve(K_rn)
        out = K_nn - K_rn.T @ X
        return 0.5 * (out + out.T)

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
        """(n_nodes, 3) forces and moments the ground exerts on the nodes: the supports and
        rollers, and the springs to the ground (-k times the node's displacement along the
        spring), so that the applied loads, span loads included, and these sum to zero."""
        slices = self._equation_slices()
        total = np.zeros(self.model.n_dof)
        for c in self.model.constraints:
            if c.kind in ("support", "roller"):
                total += self.G[slices[c.name]].T @ self.multipliers[case, slices[c.name]]
        out = total.reshape(-1, 3)
        forces = self.spring_forces[case]
        for index, (i, j, k, d) in enumerate(self.model.springs):
            if j >= 0:
                continue
            if d is None:
                out[i, 2] -= forces[index]
            else:
                out[i, :2] -= forces[index] * np.asarray(d)
        return out

    def joint_forces(self, name: str, case: int = 0) -> dict[str, tuple[int, NDArray[np.float64]]]:
        """Both sides of constraint ``name``: ``{"slave": (node, f), "master": (node, f)}``, f =
        (f_y, f_z, m_x) the joint exerts on that node (N, N m).  Newton's third law about the
        slave: the master gets -f, and, for a rigid link whose slave sits at r from the master,
        the moment -(m_x + r x f).  A support has only a slave (its reaction)."""
        constraint = next((c for c in self.model.constraints if c.name == name), None)
        f = self.constraint_force(name, case)
        if constraint.kind in ("support", "roller"):
            return {"slave": (constraint.nodes[0], f)}
        slave, master = constraint.nodes[-1], constraint.nodes[0]
        r = np.subtract(self.model.nodes[slave], self.model.nodes[master])
        m = -(f[2] + r[0] * f[1] - r[1] * f[0])
        return {"slave": (slave, f), "master": (master, np.array([-f[0], -f[1], m]))}

    # ------------------------------------------------------------------------ elements
    @property
    def element_displacements(self) -> NDArray[np.float64]:
        """(n_cases, m, 6) global displacements of each beam's two nodes."""
        flat = self.u.reshape(self.n_cases, -1)
        return flat[:, self.beams.dofs]

    @property
    def end_forces(self) -> NDArray[np.float64]:
        """(n_cases, m, 6) forces the nodes exert on each beam, in local axes
        (Fx_i, Fy_i, M_i, Fx_j, Fy_j, M_j), span loads included; see :mod:`fem.elements` for the
        convention.  A released end carries no moment."""
        u_local = np.einsum("mab,cmb->cma", self.beams.R, self.element_displacements)
        q = np.einsum("mab,cmb->cma", self.beams.K_local, u_local)
        if self.geometric is not None:   # a second-order solve: K_G u too
            q = q + np.einsum("cmab,cmb->cma", self.geometric, u_local)
        return q if self.fixed_end is None else q + self.fixed_end

    @property
    def end_forces_global(self) -> NDArray[np.float64]:
        """(n_cases, m, 6) the same forces in global axes (f_y, f_z, m_x at i, then at j): what
        the nodes exert on each beam; the beam exerts their opposite on its nodes."""
        return np.einsum("mba,cmb->cma", self.beams.R, self.end_forces)

    @property
    def element_local_displacements(self) -> NDArray[np.float64]:
        """(n_cases, m, 6) local end displacements of each beam, the rotation of a released end
        being the beam's own (not its node's)."""
        from .elements import released_rotations

        u_local = np.einsum("mab,cmb->cma", self.beams.R, self.element_displacements)
        if self.beams.released is None:
            return u_local
        fixed = None
        if self.fixed_end is not None:  # the uncondensed fixed-end forces of the released beams
            from .assembly import fixed_end_forces_of

            fixed = fixed_end_forces_of(self.model, self.beams, *self.span, condense=False)
        return released_rotations(self.beams.K_full, self.beams.released, u_local, fixed)

    def section_forces(self, stations: int = 2) -> tuple[NDArray, NDArray, NDArray]:
        """N, V, M, each (n_cases, m, stations), at ``stations`` equidistant points i -> j, span
        loads included."""
        return self.section_forces_at(self.beams.L[:, None] * np.linspace(0.0, 1.0, stations)[None, :])

    def section_forces_at(self, s: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """N, V, M, each (n_cases, m, k), at stations ``s`` (m, k) (m from each beam's node i)."""
        N, V, M = section_forces(self.end_forces, self.beams.L, s)
        if self.span is not None:
            from .loads import span_section_forces

            px, py = self.span
            for c in range(self.n_cases):
                n, v, mm = span_section_forces(px[c], py[c], self.beams.L, s)
                N[c] += n
                V[c] += v
                M[c] += mm
        return N, V, M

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


def _describe(model, dofs, names: tuple[str, ...] = DOF_NAMES) -> list[tuple[int, str]]:
    return [describe_dof(d, names) for d in dofs]


def _free_text(model, free: list[tuple[int, str]], limit: int = 12) -> str:
    text = ", ".join(f"{model.node_label(n)} {d}" for n, d in free[:limit])
    return text + (f" and {len(free) - limit} more" if len(free) > limit else "")


def check_mechanism(model, Kr: sp.spmatrix, masters: NDArray, T: sp.spmatrix | None = None,
                    names: tuple[str, ...] = DOF_NAMES, balanced=balanced_stiffness_matrix):
    """Factor K_r and judge it (:mod:`fem.stability`); return (factor, stiffness ratio).

    ``names`` are the DOF names of a node and ``balanced(model)`` the model's balanced stiffness
    (the plane solver's by default; the space solver passes its own: one verdict for both).

    Raises
    ------
    MechanismError
        The balanced model is singular too: the message names the DOFs of the zero-energy modes.
    IllConditionedError
        The model is stable but a pivot vanished in double precision.
    """
    lu, ratio = sparse_factor(Kr)
    if Kr.shape[0] == 0:
        return lu, 1.0
    smallest = np.sort(ratio)[:2]
    stable = lu is not None and smallest[0] >= MECHANISM_TOL
    if stable and np.prod(smallest) >= SUSPECT_PRODUCT:
        return lu, float(1.0 / ratio.min())
    d = Kr.diagonal()
    if not np.all(d > 0) and T is None:
        T = sp.identity(Kr.shape[0], format="csr")
    Kb = T.T @ balanced(model) @ T if T is not None else Kr
    _, ratio_b = sparse_factor(Kb)
    modes = balanced_null_modes(Kb)  # the rank test no elimination order fools (SUSPECT_PRODUCT)
    if stable and ratio_b.min() >= MECHANISM_TOL and (modes is None or modes.shape[1] == 0):
        return lu, float(1.0 / ratio.min())
    if ratio_b.min() < MECHANISM_TOL or (modes is not None and modes.shape[1]):
        zero = np.flatnonzero(~(Kb.diagonal() > 0))
        if zero.size:
            free = _describe(model, masters[zero], names)
            raise MechanismError(
                f"the model is a mechanism: {len(free)} DOF(s) have no stiffness at all: {_free_text(model, free)}",
                free, np.inf)
        if modes is not None and modes.shape[1]:
            weight = np.abs(modes).max(axis=1)
            weight, n_modes = weight / weight.max(), modes.shape[1]
        else:
            weight, n_modes = zero_energy_modes(Kb, ratio_b), int(np.sum(ratio_b < MECHANISM_TOL))
        involved = np.flatnonzero(weight > MODE_WEIGHT)
        free = sorted(_describe(model, masters[involved], names))
        raise MechanismError(
            f"the model is a mechanism: {n_modes} zero-energy mode(s) (smallest pivot over its diagonal "
            f"{max(ratio_b.min(), 0.0):.3g}, also with balanced stiffnesses); free: {_free_text(model, free)}",
            free, np.inf)
    worst = int(np.argmin(ratio))
    node, dof = describe_dof(masters[worst], names)
    ratio_text = f"{1.0 / ratio[worst]:.3g}" if ratio[worst] > 0 else "beyond 1e16"
    raise IllConditionedError(
        f"ill-conditioned: stiffness ratio {ratio_text} at {model.node_label(node)} {dof}: the model is stable "
        "(no mechanism), but its stiffnesses span more than double precision resolves; bring the sections, "
        "springs and element lengths closer together", 1.0 / max(ratio[worst], 1e-300), (node, dof))


def backward_error(K: sp.spmatrix, u: NDArray, f: NDArray) -> NDArray[np.float64]:
    """Normwise backward error per load case, ||K u - f|| / (||K|| ||u|| + ||f||) (infinity norms).

    A backward-stable solve gives ~1e-16 however ill-conditioned K is.
    """
    if K.shape[0] == 0:  # no free DOF: nothing solved
        return np.zeros(f.shape[1] if f.ndim == 2 else 1)
    r = np.abs(K @ u - f).max(axis=0)
    scale = spla.norm(K, np.inf) * np.abs(u).max(axis=0) + np.abs(f).max(axis=0)
    return np.where(scale > 0, r / np.where(scale > 0, scale, 1.0), 0.0)


def _plain_factor(Kr: sp.csc_matrix):
    """SuperLU of K_r without a verdict; an exactly singular one gets its diagonal raised by
    1e-15 of itself (check=False: the model was judged stable elsewhere)."""
    if Kr.shape[0] == 0:
        return None
    try:
        return spla.splu(Kr)
    except RuntimeError:
        return spla.splu(sp.csc_matrix(Kr + sp.diags(1e-15 * np.abs(Kr.diagonal()))))


def _load_array(loads, n_dof: int, names: tuple[str, ...] = DOF_NAMES) -> NDArray[np.float64]:
    """``loads`` as (n_dof, n_cases) finite floats, or a ModelError saying what is wrong."""
    try:
        F = np.asarray(loads, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"loads must be an array of numbers, (n_dof, n_cases) = ({n_dof}, ...)") from None
    if F.ndim not in (1, 2) or F.shape[0] != n_dof:
        raise ModelError(f"loads must have shape (n_dof, n_cases) = ({n_dof}, ...), got {F.shape}")
    if not np.all(np.isfinite(F)):
        bad = np.argwhere(~np.isfinite(F.reshape(n_dof, -1)))[0]
        node, dof = describe_dof(bad[0], names)
        raise ModelError(f"loads must be finite: load case {bad[1]} has {F.reshape(n_dof, -1)[tuple(bad)]} "
                         f"at node {node} {dof}")
    return F.reshape(n_dof, -1)


def solve(model, loads: NDArray | None = None, check: bool = True) -> Solution:
    """Assemble, eliminate the constraints, solve every load case on one factorization.

    Parameters
    ----------
    model : FrameModel
    loads : (n_dof, n_cases) ndarray, optional
        Nodal loads; default: the model's own load cases (:meth:`FrameModel.load_matrix`).
    check : bool
        Judge the reduced stiffness (mechanism, ill-conditioned or fine, :mod:`fem.stability`)
        on the factorization that solves it, and check the backward error of the solve.  False:
        trust a verdict made elsewhere (a batched solve of the same model) and only solve.

    Raises
    ------
    MechanismError
        The model can move without deforming; the message names the free nodes and DOFs.
    IllConditionedError
        The model is stable, but its stiffnesses span more than double precision resolves.
    SolveError
        The backward error of the solve exceeds ``RESIDUAL_TOL``.
    """
    frame_model(model)
    if model.n_nodes == 0:
        raise ModelError("the model has no nodes")
    K, beams, springs = stiffness_matrix(model)
    F = model.load_matrix() if loads is None else _load_array(loads, model.n_dof)
    F, fixed_end, span = _add_span_loads(model, beams, F)
    equations, owners = cons.model_equations(model, hinge_nodes(model, F), DOFS_PER_NODE)
    U, G, lam, condition, residual, Kr, masters = constrained_solve(model, K, F, equations, owners, check)
    return Solution(model=model, u=U.T.reshape(F.shape[1], model.n_nodes, 3), loads=F, beams=beams,
                    springs=springs, G=G, multipliers=lam.T, condition=condition, residual=residual,
                    reduced=Kr, masters=masters, fixed_end=fixed_end, span=span)


def constrained_solve(model, K: sp.spmatrix, F: NDArray, equations: list, owners: list[str], check: bool = True,
                      names: tuple[str, ...] = DOF_NAMES, balanced=balanced_stiffness_matrix):
    """K u = F under the constraint equations, for the plane and the space solver alike.

    Eliminates the constraints exactly (u = T u_M + g, :func:`fem.constraints.reduction`),
    judges K_r = T^T K T (:func:`check_mechanism`, with ``names`` the DOF names of a node and
    ``balanced`` the model's balanced stiffness), solves every load case on one factorization
    with one step of iterative refinement, checks the backward error, and takes the Lagrange
    multipliers of the equations from (G G^T) lambda = G (K u - F).

    Returns
    -------
    U : (n_dof, n_cases) ndarray
    G : (n_equations, n_dof) csr_matrix
    lam : (n_equations, n_cases) ndarray
    condition : float
    residual : (n_cases,) ndarray
    Kr : (n_master, n_master) csc_matrix
    masters : (n_master,) int ndarray
    """
    T, g, masters = cons.reduction(model.n_dof, equations, owners, names)
    Kr = (T.T @ K @ T).tocsc()
    fr = T.T @ (F - (K @ g)[:, None])
    if check:
        lu, condition = check_mechanism(model, Kr, masters, T, names, balanced)
    else:  # trust a verdict made elsewhere; a factor that fails here is regularized, not judged
        lu, condition = _plain_factor(Kr), np.nan
    fr = np.ascontiguousarray(fr)
    if lu is None:  # no free DOF
        uM = np.zeros_like(fr)
    else:
        uM = lu.solve(fr)
        uM += lu.solve(np.ascontiguousarray(fr - Kr @ uM))  # one step of iterative refinement
    residual = backward_error(Kr, uM, fr)
    if check and np.any(residual > RESIDUAL_TOL):
        raise SolveError(f"the solve is inaccurate: backward error {residual.max():.3g} > {RESIDUAL_TOL:g} "
                         f"(stiffness ratio {condition:.3g})")
    U = T @ uM + g[:, None]
    G = cons.constraint_matrix(model.n_dof, equations)
    if G.shape[0]:
        r = K @ U - F
        GGt = (G @ G.T).tocsc()
        lam = spla.splu(GGt).solve(np.ascontiguousarray(G @ r))
    else:
        lam = np.zeros((0, F.shape[1]))
    return U, G, lam, condition, residual, Kr, masters


def hinge_nodes(model, F: NDArray | None = None) -> list[int]:
    """Nodes whose rotation nothing holds because every beam end there is released (a hinge
    made of releases): no spring, constraint, mass inertia or moment load acts on it.  Their
    rotation is set to 0 -- it moves nothing, the beams' own end rotations are their own
    (Solution.element_local_displacements) -- instead of being reported as a mechanism."""
    releases = getattr(model, "releases", {})
    if not releases:
        return []
    ends: dict[int, list[bool]] = {}
    for k, (i, j, *_rest) in enumerate(model.beams):
        flag = releases.get(k, 0)
        ends.setdefault(i, []).append(bool(flag & 1))
        ends.setdefault(j, []).append(bool(flag & 2))
    candidates = {n for n, released in ends.items() if all(released)}
    for i, j, _, d in model.springs:
        if d is None:
            candidates -= {i, j}
    held = set()  # rotation DOFs some constraint equation mentions
    for c in model.constraints:
        for e in c.equations:
            held.add(e.slave)
            held.update(m for m, _ in e.masters)
    candidates = {n for n in candidates if DOFS_PER_NODE * n + 2 not in held}
    candidates -= {n for n in getattr(model, "masses", {}) if model.node_mass(n)[2, 2] > 0}
    if F is not None:
        candidates = {n for n in candidates if not np.any(F[DOFS_PER_NODE * n + 2] != 0)}
    return sorted(candidates)


def _add_span_loads(model, beams, F: NDArray) -> tuple[NDArray, NDArray | None, tuple | None]:
    """F with the equivalent nodal loads of the member loads and of gravity (beams and point
    masses) added to their cases (columns added where a case is beyond F's), the fixed-end
    forces and the span coefficients."""
    from .assembly import fixed_end_forces_of, span_loads

    member_loads, gravity = getattr(model, "member_loads", []), getattr(model, "gravity", [])
    if not member_loads and not gravity:
        return F, None, None
    n_cases = max(F.shape[1], model.n_cases())
    if n_cases > F.shape[1]:
        F = np.hstack([F, np.zeros((F.shape[0], n_cases - F.shape[1]))])
    else:
        F = F.copy()
    for g, case in gravity:  # point masses: their weight M g on the translations
        for node in model.masses:
            F[DOFS_PER_NODE * node: DOFS_PER_NODE * node + 2, case] += model.node_mass(node)[:2, :2] @ np.asarray(g)
    span = span_loads(model, beams, n_cases)
    if span is None:
        return F, None, None
    fixed_end = fixed_end_forces_of(model, beams, *span)
    equivalent = -np.einsum("mba,cmb->cma", beams.R, fixed_end)   # (c, m, 6) global, on the nodes
    for c in range(n_cases):
        np.add.at(F[:, c], beams.dofs.ravel(), equivalent[c].ravel())
    return F, fixed_end, span
