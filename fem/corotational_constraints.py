"""The plane model's constraints at large displacements: u = Phi(u_M), exact.

Every constraint of the linear solve keeps its equation, u[s] = sum c_k u[m_k] + lambda g
(supports, rollers, revolutes, prismatic joints, general MPCs; prescribed values g grow with
the load factor lambda), except the rigid link: its slave follows the master's finite rotation,

    x_s = x_m + R(theta_m) r,   theta_s = theta_m      (r the initial offset x_s - x_m),

so u_s = u_m + (R(theta_m) - I) r.  The rotations stay linear in u_M (theta_s = theta_m), so for
given u_M every theta is known first, and the rigid link is again a linear equation with a known
g: one :func:`fem.constraints.reduction` gives u.  Its Jacobian J = dPhi/du_M is the reduction of
the linear rigid-link equations with the offset turned, r' = R(theta_m) r.  The second
derivative adds to the reduced tangent J^T K_t J the term sum over the links of
-(w_s . r') t t^T, t the row of J of theta_m and w_s the residual forces at the slave's
translations gathered back through the equations that depend on them, (I - C_SS)^T w_S = r_S.

A roller's and a prismatic joint's direction stay their initial global ones (exact where the
prismatic's master does not turn, as on the ground).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import constraints as cons
from .dofs import DOFS_PER_NODE
from .lazy import sp, spla


@dataclass(frozen=True)
class RigidLinks:
    """The rigid links of a plane model: master and slave nodes (k,), offsets r (k, 2), m, and the
    index of each link's first equation in the model's equation list (k,)."""

    master: NDArray[np.int_]
    slave: NDArray[np.int_]
    offset: NDArray[np.float64]
    first: NDArray[np.int_]


class ConstraintMap:
    """u = Phi(u_M, lambda) of a plane model's constraint equations (the module docstring).

    Parameters
    ----------
    model : FrameModel
    equations, owners : the model's equations and their owners (:func:`fem.constraints.model_equations`)
    """

    def __init__(self, model, equations: list, owners: list[str]):
        self.n_dof = model.n_dof
        self.equations, self.owners = list(equations), list(owners)
        self.T, self.g, self.masters = cons.reduction(self.n_dof, self.equations, owners)
        first, start, links = [], 0, []
        for c in model.constraints:
            if c.kind == "rigid_link":
                links.append((c.nodes[0], c.nodes[1]))
                first.append(start)
            start += len(c.equations)
        nodes = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
        master = np.array([m for m, _ in links], dtype=int)
        slave = np.array([s for _, s in links], dtype=int)
        self.links = RigidLinks(master, slave, nodes[slave] - nodes[master], np.array(first, dtype=int))
        self.theta_rows = DOFS_PER_NODE * master + 2

    @property
    def n_master(self) -> int:
        return len(self.masters)

    def _with_links(self, theta: NDArray, scale: float, jacobian: bool) -> list:
        """The equations with g scaled by ``scale`` and each rigid link made linear at the
        master rotations ``theta``: its values (jacobian False) or its derivative (True)."""
        out = [cons.Equation(e.slave, e.masters, scale * e.g) for e in self.equations]
        ry, rz = self.links.offset[:, 0], self.links.offset[:, 1]
        s, cm1 = np.sin(theta), -2.0 * np.sin(0.5 * theta) ** 2          # sin, cos - 1 (no cancellation)
        change = np.stack([cm1 * ry - s * rz, s * ry + cm1 * rz], axis=1)   # (R(theta) - I) r
        turned = self.links.offset + change
        for k, at in enumerate(self.links.first):
            m, sl = int(self.links.master[k]), int(self.links.slave[k])
            if jacobian:
                out[at: at + 3] = cons.rigid_link_equations(m, sl, turned[k])
            else:
                dy, dz = change[k]
                um, wm, tm = (DOFS_PER_NODE * m + q for q in range(3))
                out[at: at + 3] = [cons.Equation(DOFS_PER_NODE * sl, ((um, 1.0),), float(dy)),
                                   cons.Equation(DOFS_PER_NODE * sl + 1, ((wm, 1.0),), float(dz)),
                                   cons.Equation(DOFS_PER_NODE * sl + 2, ((tm, 1.0),), 0.0)]
        return out, turned

    def evaluate(self, u_M: NDArray, scale: float) -> tuple[NDArray, sp.csr_matrix, object]:
        """u (n_dof,) and J (n_dof, n_master) at independent DOFs ``u_M`` and load factor
        ``scale``, and the data :meth:`hessian` needs (None without rigid links)."""
        if len(self.links.master) == 0:
            return self.T @ u_M + scale * self.g, self.T, None
        theta = self.T[self.theta_rows] @ u_M + scale * self.g[self.theta_rows]
        values, turned = self._with_links(theta, scale, False)
        T1, g1, _ = cons.reduction(self.n_dof, values, self.owners)
        slopes, _ = self._with_links(theta, scale, True)
        J, _, _ = cons.reduction(self.n_dof, slopes, self.owners)
        return T1 @ u_M + g1, J, (slopes, turned)

    def hessian(self, data, residual: NDArray) -> sp.csr_matrix | None:
        """(n_master, n_master) sum_d r_d d^2 u_d / du_M^2 for the residual forces ``residual``
        (n_dof,) (f_int - f_ext); None without rigid links."""
        if data is None:
            return None
        slopes, turned = data
        slaves = np.array([e.slave for e in slopes], dtype=int)
        pos = np.full(self.n_dof, -1)
        pos[slaves] = np.arange(len(slaves))
        rows, cols, vals = [], [], []
        for index, e in enumerate(slopes):
            for dof, coeff in e.masters:
                if pos[dof] >= 0:
                    rows.append(index)
                    cols.append(pos[dof])
                    vals.append(coeff)
        n = len(slaves)
        C = sp.csc_matrix((vals, (rows, cols)), shape=(n, n))
        w = spla.spsolve((sp.identity(n, format="csc") - C).T.tocsc(), residual[slaves]) if C.nnz else residual[slaves]
        w = np.atleast_1d(w)
        H = sp.csr_matrix((self.n_master, self.n_master))
        J_theta = self.T[self.theta_rows]
        for k, at in enumerate(self.links.first):
            weight = -(w[at] * turned[k, 0] + w[at + 1] * turned[k, 1])
            t = J_theta[k]
            H = H + weight * (t.T @ t)
        return H
