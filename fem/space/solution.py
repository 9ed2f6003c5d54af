"""Solve a space frame model: displacements, reactions, end forces, stress resultants, energies.

The solve path is the plane solver's (:func:`fem.solve.constrained_solve`: exact elimination of
the constraints, one verdict -- a mechanism named by its free DOFs, ill-conditioning by its
stiffness ratio -- one factorization for all load cases, the backward error checked, the
constraint forces from the Lagrange multipliers), with the space element matrices, the space
DOF names and the space model's balanced stiffness.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..checks import node_index, space_frame_model, whole
from ..constraints import model_equations
from ..errors import ModelError
from ..lazy import sp
from ..solve import _load_array, constrained_solve
from .assembly import LinkArrays, SpaceBeamArrays, balanced_stiffness_matrix, stiffness_matrix
from .dofs import DOF_NAMES, DOFS_PER_NODE
from .element import resultants


@dataclass(frozen=True)
class SpaceSolution:
    """Results of all load cases of a solved :class:`fem.SpaceFrameModel`.

    Attributes
    ----------
    model : SpaceFrameModel
    u : (n_cases, n_nodes, 6) ndarray
        Nodal displacements (ux, uy, uz in m; rx, ry, rz in rad).
    loads : (n_dof, n_cases) ndarray
    beams : SpaceBeamArrays
    links : LinkArrays
    G : (n_equations, n_dof) csr_matrix
        The constraint equations G u = g, in model.constraints order.
    multipliers : (n_cases, n_equations) ndarray
        Their Lagrange multipliers.
    condition : float
        Stiffness ratio of the reduced stiffness (:mod:`fem.stability`); NaN with check=False.
    residual : (n_cases,) ndarray
        Normwise backward error of the solve per load case.
    reduced : (n_master, n_master) csc_matrix
    masters : (n_master,) int ndarray
    """

    model: object
    u: NDArray[np.float64]
    loads: NDArray[np.float64]
    beams: SpaceBeamArrays
    links: LinkArrays
    G: sp.csr_matrix
    multipliers: NDArray[np.float64]
    condition: float
    residual: NDArray[np.float64]
    reduced: sp.csc_matrix | None = None
    masters: NDArray[np.int_] | None = None
    fixed_end: NDArray[np.float64] | None = None
    """(n_cases, m, 12) local forces the nodes exert on each beam under its span loads alone (both
    ends clamped); None without span loads."""
    span: NDArray[np.float64] | None = None
    """(n_cases, 3, 3, m) the span loads' local coefficients (:func:`fem.space.loads.span_coefficients`)."""
    geometric: NDArray[np.float64] | None = None
    """(n_cases, m, 12, 12) each beam's local geometric stiffness of a second-order solve
    (``SpaceFrameModel.solve(geometric=True)``, :mod:`fem.second_order`), in its end forces; None
    for a linear one."""
    iterations: NDArray[np.int_] | None = None
    """(n_cases,) the solves each case's second-order iteration took; None for a linear solve."""

    @property
    def n_cases(self) -> int:
        return self.u.shape[0]

    def _case(self, case) -> int:
        case = whole(case, "load case")
        if case >= self.n_cases:
            raise ModelError(f"load case {case} does not exist (the solution has {self.n_cases}, numbered from 0)")
        return case

    def displacement(self, node: int, case: int = 0) -> NDArray[np.float64]:
        """(ux, uy, uz, rx, ry, rz) of ``node`` in load case ``case``."""
        return self.u[self._case(case), node_index(node, self.u.shape[1])]

    # ------------------------------------------------------------------ constraint forces
    def _slices(self) -> dict[str, slice]:
        out, start = {}, 0
        for c in self.model.constraints:
            out[c.name] = slice(start, start + len(c.equations))
            start += len(c.equations)
        return out

    def constraint_force(self, name: str, case: int = 0) -> NDArray[np.float64]:
        """(fx, fy, fz, mx, my, mz) constraint ``name`` exerts on its slave node (a support: the
        reaction on the supported node), N and N m."""
        slices = self._slices()
        if name not in slices:
            raise ModelError(f"no constraint named {name!r}; the model has {', '.join(slices) or 'none'}")
        c = next(c for c in self.model.constraints if c.name == name)
        node = c.nodes[0] if c.kind in ("support", "mpc") else c.nodes[-1]
        part = self.G[slices[name]].T @ self.multipliers[self._case(case), slices[name]]
        return np.asarray(part[DOFS_PER_NODE * node: DOFS_PER_NODE * node + 6]).ravel()

    def joint_forces(self, name: str, case: int = 0) -> dict[str, tuple[int, NDArray[np.float64]]]:
        """Both sides of constraint ``name``: ``{"slave": (node, f), "master": (node, f)}``, f =
        (fx, fy, fz, mx, my, mz) the joint exerts on that node.  Newton's third law about the
        slave: the master gets the opposite force and the moment -(m + r x f), r = x_slave -
        x_master.  A support has only a slave (its reaction); a general MPC is reported at its
        slave alone."""
        f = self.constraint_force(name, case)
        c = next(c for c in self.model.constraints if c.name == name)
        if c.kind in ("support", "mpc"):
            return {"slave": (c.nodes[0], f)}
        slave, master = c.nodes[-1], c.nodes[0]
        r = np.subtract(self.model.nodes[slave], self.model.nodes[master])
        return {"slave": (slave, f), "master": (master, np.r_[-f[:3], -(f[3:] + np.cross(r, f[:3]))])}

    def reactions(self, case: int = 0) -> NDArray[np.float64]:
        """(n_nodes, 6) forces and moments the ground exerts on the nodes: the supports and the
        springs and bushings to the ground (-K6 u of their node), so that the applied loads and
        these sum to zero (forces, and moments about any point)."""
        case = self._case(case)
        slices = self._slices()
        total = np.zeros(self.model.n_dof)
        for c in self.model.constraints:
            if c.kind == "support":
                total += self.G[slices[c.name]].T @ self.multipliers[case, slices[c.name]]
        out = total.reshape(-1, 6)
        for index, (i, j, K6) in enumerate(self.model.links):
            if j < 0:
                out[i] -= K6 @ self.u[case, i]
        return out

    # ------------------------------------------------------------------------ elements
    @property
    def element_displacements(self) -> NDArray[np.float64]:
        """(n_cases, m, 12) global displacements of each beam's two nodes."""
        return self.u.reshape(self.n_cases, -1)[:, self.beams.dofs]

    @property
    def element_local_displacements(self) -> NDArray[np.float64]:
        """(n_cases, m, 12) the same in each beam's local axes."""
        return np.einsum("mab,cmb->cma", self.beams.R, self.element_displacements)

    @property
    def end_forces(self) -> NDArray[np.float64]:
        """(n_cases, m, 12) forces and moments the nodes exert on each beam, local axes
        (Fx, Fy, Fz, Mx, My, Mz at i, then at j), span loads included; :mod:`fem.space.element`
        for the convention."""
        u_local = self.element_local_displacements
        q = np.einsum("mab,cmb->cma", self.beams.K_local, u_local)
        if self.geometric is not None:   # a second-order solve: K_G u too
            q = q + np.einsum("cmab,cmb->cma", self.geometric, u_local)
        return q if self.fixed_end is None else q + self.fixed_end

    @property
    def end_forces_global(self) -> NDArray[np.float64]:
        """(n_cases, m, 12) the same in global axes."""
        return np.einsum("mba,cmb->cma", self.beams.R, self.end_forces)

    @property
    def section_end_forces(self) -> NDArray[np.float64]:
        """(n_cases, m, 2, 6) stress resultants (N, Vy, Vz, T, My, Mz) at each beam's ends i and j,
        local axes, N and N m: N > 0 in tension, on the face with outward normal +x
        (:func:`fem.space.element.resultants`)."""
        return self.resultants_at(self.beams.L[:, None] * np.array([0.0, 1.0]))

    def resultants_at(self, s: NDArray) -> NDArray[np.float64]:
        """(n_cases, m, k, 6) stress resultants (N, Vy, Vz, T, My, Mz) at stations ``s`` (m, k),
        m from each beam's node i, span loads included."""
        s = np.asarray(s, dtype=float)
        out = resultants(self.end_forces, s[None])
        if self.span is not None:
            from .loads import span_resultants

            out = out + span_resultants(self.span, self.beams.L, s)
        return out

    def sigma_max(self, stations: int = 21) -> NDArray[np.float64]:
        """(n_cases, m) largest normal stress |N| / A + |My| cz / Iy + |Mz| cy / Iz over
        ``stations`` points of each beam, Pa (the corner of a section whose extreme fibres lie
        at cy and cz, a rectangle's; shear and torsion stresses are not in it); NaN where the
        section has no cy or no cz -- never a 0 that reads as unstressed."""
        table = np.asarray(self.model.beams, dtype=float).reshape(-1, 6)
        t = np.linspace(0.0, 1.0, stations)
        R = self.resultants_at(self.beams.L[:, None] * t[None, :])
        out = np.full(R.shape[:2], np.nan)
        for k, section in enumerate(self.model.sections):
            rows = np.flatnonzero(table[:, 2].astype(int) == k)
            if rows.size == 0 or section.cy is None or section.cz is None:
                continue
            xi = table[rows, 3, None] + (table[rows, 4] - table[rows, 3])[:, None] * t
            v = {name: section.values(name, xi) for name in ("A", "Iy", "Iz", "cy", "cz")}
            r = R[:, rows]
            sigma = (np.abs(r[..., 0]) / v["A"] + np.abs(r[..., 4]) * v["cz"] / v["Iy"]
                     + np.abs(r[..., 5]) * v["cy"] / v["Iz"])
            out[:, rows] = sigma.max(axis=2)
        return out

    @property
    def beam_energy(self) -> NDArray[np.float64]:
        """(n_cases, m) strain energy of each beam, J."""
        ue = self.element_displacements
        return 0.5 * np.einsum("cma,mab,cmb->cm", ue, self.beams.K, ue)

    def _link_motion(self) -> NDArray[np.float64]:
        """(n_cases, n_links, 6) u_j - u_i of each link (u_i for one to the ground)."""
        out = np.zeros((self.n_cases, len(self.model.links), 6))
        for index, (i, j, _) in enumerate(self.model.links):
            out[:, index] = self.u[:, i] if j < 0 else self.u[:, j] - self.u[:, i]
        return out

    @property
    def link_forces(self) -> NDArray[np.float64]:
        """(n_cases, n_links, 6) K6 (u_j - u_i) of each spring and bushing (global axes): the force
        and moment the link exerts on node i (node j gets the opposite), N and N m."""
        K6 = np.array([k for _, _, k in self.model.links], dtype=float).reshape(-1, 6, 6)
        return np.einsum("lab,clb->cla", K6, self._link_motion())

    @property
    def spring_forces(self) -> NDArray[np.float64]:
        """(n_cases, n_links) k times the elongation (or twist) along the spring's direction (axis),
        positive when stretched; NaN for a bushing (see :attr:`link_forces`)."""
        motion = self._link_motion()
        out = np.full(motion.shape[:2], np.nan)
        for index, (kind, k, d) in enumerate(self.model.link_kinds):
            if kind != "bushing":
                part = motion[:, index, :3] if kind == "spring" else motion[:, index, 3:]
                out[:, index] = k * (part @ np.asarray(d))
        return out

    @property
    def link_energy(self) -> NDArray[np.float64]:
        """(n_cases, n_links) strain energy of each spring and bushing, J."""
        return 0.5 * np.einsum("cla,cla->cl", self._link_motion(), self.link_forces)


    def write_vtu(self, path, case: int = 0, points_per_element: int = 8, field_data: dict | None = None):
        """One load case as a .vtu file for ParaView; see :mod:`fem.space.vtk`."""
        from .vtk import write_vtu

        return write_vtu(path, self, self._case(case), points_per_element, field_data)


def solve(model, loads: NDArray | None = None, check: bool = True) -> SpaceSolution:
    """Assemble, eliminate the constraints exactly, judge and solve every load case at once.

    Parameters
    ----------
    model : SpaceFrameModel
    loads : (n_dof, n_cases) ndarray, optional
        Nodal loads; default: the model's own (:meth:`SpaceFrameModel.load_matrix`).
    check : bool
        Judge the reduced stiffness and check the backward error (as :func:`fem.solve`).

    Raises
    ------
    MechanismError, IllConditionedError, SolveError
        As the plane solver.
    """
    space_frame_model(model)
    if model.n_nodes == 0:
        raise ModelError("the model has no nodes")
    K, beams, links = stiffness_matrix(model)
    F = model.load_matrix() if loads is None else _load_array(loads, model.n_dof, DOF_NAMES)
    equations, owners = model_equations(model)
    F, fixed_end, span = _add_span_loads(model, beams, F)
    U, G, lam, condition, residual, Kr, masters = constrained_solve(
        model, K, F, equations, owners, check, DOF_NAMES, balanced_stiffness_matrix)
    return SpaceSolution(model=model, u=U.T.reshape(F.shape[1], model.n_nodes, 6), loads=F, beams=beams, links=links,
                         G=G, multipliers=lam.T, condition=condition, residual=residual, reduced=Kr, masters=masters,
                         fixed_end=fixed_end, span=span)


def _add_span_loads(model, beams, F: NDArray):
    """F with the equivalent nodal loads of the member loads and gravity added (columns added
    where a case is beyond F's), the fixed-end forces and the span coefficients."""
    if not model.member_loads and not model.gravity:
        return F, None, None
    from .loads import fixed_end, span_coefficients

    n_cases = max(F.shape[1], model.n_cases())
    F = np.hstack([F, np.zeros((F.shape[0], n_cases - F.shape[1]))]) if n_cases > F.shape[1] else F.copy()
    for g, case in model.gravity:   # point masses: their weight m g on the translations
        for node, items in model.masses.items():
            F[DOFS_PER_NODE * node: DOFS_PER_NODE * node + 3, case] += sum(m for m, _ in items) * np.asarray(g)
    span = span_coefficients(model, beams, n_cases)
    if span is None:
        return F, None, None
    r = fixed_end(model, beams, span)
    equivalent = -np.einsum("mba,cmb->cma", beams.R, r)   # (c, m, 12) global, on the nodes
    for c in range(n_cases):
        np.add.at(F[:, c], beams.dofs.ravel(), equivalent[c].ravel())
    return F, r, span
