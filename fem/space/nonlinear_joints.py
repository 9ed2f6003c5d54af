"""Joints whose axes turn, for the space co-rotational solve (:mod:`fem.space.nonlinear`).

A universal joint (translations shared; the cross axes a_1 = R_m a_1^0 of the master and
a_2 = R_s a_2^0 of the slave stay orthogonal, a_1 . a_2 = 0) and a revolute, prismatic or
cylindrical joint whose master turns (its axis a = R_m a^0 turns with the master) are
constraints on the state (u, R) that are not linear.  Each Newton iteration takes their
equations linearized at the current state, in the form of :mod:`fem.constraints`
(u_s = sum c_k(state) u_k):

- revolute (and the rotational half of a cylindrical joint): w_s - w_m along a, w the spins;
- prismatic (and the translational half of a cylindrical joint): u_s - u_m - w_m x g along a,
  g = x_s - x_m the current gap (the master's rigid motion at the slave, then the slide);
- universal: n . (w_s - w_m) = 0, n = a_1 x a_2 (d(a_1 . a_2) = (w_m - w_s) . n);

each solved for the same slave components as the joint's linear equations.  The coefficients
depend on the state, so the tangent of the reduced residual T^T r gains
H = sum J^T M J, M[l, p] = sum over the joint's equations of rho_e d c_(e, l) / d x_p (complex
step), J the rows of T of the joint's twelve DOFs and rho = (I - B)^-T r the residual pulled back
through the equations (B their coefficients), which is r at a slave that no equation reads.
After each correction the state is put back on the constraint exactly (second order, so
Newton's rate is kept): the slave's relative rotation projected onto a rotation about a^0
(revolute), the gap onto a (prismatic), the slave turned about a_2 x a_1 / |a_2 x a_1| until
a_1 . a_2 is its value as built (universal; the builder allows |cos| <= 1e-9), the change
summed without cancellation so that tiny motions keep their relative accuracy.  The
eliminated slave components stay those chosen at the
undeformed state: an axis that turns until that component vanishes makes the tangent singular.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .. import constraints as cons
from . import corotational as cr

TURNING = ("universal", "revolute", "prismatic", "cylindrical")
"""Joint kinds modelled here (the last three where their master may turn)."""


def _skew(v):
    return np.array([[0 * v[0], -v[2], v[1]], [v[2], 0 * v[0], -v[0]], [-v[1], v[0], 0 * v[0]]])


class TurningJoint:
    """One joint of :data:`TURNING` between coincident nodes ``m`` (master) and ``s`` (slave)."""

    def __init__(self, constraint, first_axis: NDArray, second_axis: NDArray | None = None):
        self.kind, self.name = constraint.kind, constraint.name
        self.m, self.s = constraint.nodes
        self.a0 = np.asarray(first_axis, dtype=float) / np.linalg.norm(first_axis)
        self.b0 = None if second_axis is None else np.asarray(second_axis, dtype=float) / np.linalg.norm(second_axis)
        if self.kind == "universal":
            self.k_rot = int(np.argmax(np.abs(np.cross(self.a0, self.b0))))
        else:
            self.k_rot = self.k_tr = int(np.argmax(np.abs(self.a0)))
        self.n_eq = len(constraint.equations)

    def rows(self, u: NDArray, A: NDArray) -> list[tuple[int, NDArray]]:
        """[(slave local DOF, coefficients (12,) on the local DOFs 0-5 master, 6-11 slave)] at the
        end states u (2, 3), A = R - I (2, 3, 3) (complex-step safe), in the order of the joint's
        linear equations."""
        dtype = np.result_type(u.dtype, A.dtype)
        out = []

        def along(axis, offset, tilt=None):
            k = self.k_rot if offset == 3 else self.k_tr
            for c in range(3):
                if c == k:
                    continue
                row = np.zeros(12, dtype=dtype)
                row[offset + c] += 1.0
                ratio = axis[c] / axis[k]
                row[6 + offset + k] += ratio
                row[offset + k] -= ratio
                if tilt is not None:        # the master's rigid motion at the slave, w_m x g = tilt @ w_m
                    row[3:6] += tilt[c] - ratio * tilt[k]
                out.append((6 + offset + c, row))

        def shared(offset):
            for c in range(3):
                row = np.zeros(12, dtype=dtype)
                row[offset + c] = 1.0
                out.append((6 + offset + c, row))

        a = self.a0 + A[0] @ self.a0
        if self.kind == "universal":
            shared(0)
            n = np.cross(a, self.b0 + A[1] @ self.b0)
            k = self.k_rot
            row = np.zeros(12, dtype=dtype)
            row[3 + k] = 1.0
            for c in range(3):
                if c != k:
                    ratio = n[c] / n[k]
                    row[9 + c] -= ratio
                    row[3 + c] += ratio
            out.append((9 + k, row))
            return out
        tilt = -_skew(u[1] - u[0])       # (3, 3): w_m x g = tilt @ w_m
        if self.kind == "revolute":
            shared(0)
            along(a, 3)
        elif self.kind == "prismatic":
            along(a, 0, tilt)
            shared(3)
        else:
            along(a, 0, tilt)
            along(a, 3)
        return out

    def equations(self, u: NDArray, A: NDArray) -> list[cons.Equation]:
        """The joint's equations linearized at the state (u (n, 3), A (n, 3, 3)), global DOFs."""
        dofs = np.r_[6 * self.m + np.arange(6), 6 * self.s + np.arange(6)]
        rows = self.rows(u[[self.m, self.s]], A[[self.m, self.s]])
        return [cons.Equation(int(dofs[slave]), tuple((int(dofs[j]), float(c)) for j, c in enumerate(row)
                                                      if c != 0.0 and j != slave)) for slave, row in rows]

    def sensitivity(self, u: NDArray, A: NDArray, rho: NDArray) -> NDArray:
        """(12, 12) M[l, p] = sum_e rho_e d c_(e, l) / d x_p (complex step; x_p a translation or a spin
        of the two nodes), rho (n_dof,) the pulled-back residual."""
        u2, A2 = u[[self.m, self.s]].astype(complex), A[[self.m, self.s]].astype(complex)
        dofs = np.r_[6 * self.m + np.arange(6), 6 * self.s + np.arange(6)]
        M = np.zeros((12, 12))
        for p in range(12):
            node, c = divmod(p, 6)
            up, Ap = u2.copy(), A2.copy()
            if c < 3:
                up[node, c] += 1j * cr.STEP
            else:
                Ap[node] = Ap[node] + 1j * cr.STEP * cr._SPINS[c - 3] @ (np.eye(3) + Ap[node])
            for slave, row in self.rows(up, Ap):
                M[:, p] += rho[dofs[slave]] * row.imag / cr.STEP
        return M

    def project(self, u: NDArray, A: NDArray) -> None:
        """Put the slave back on the joint's constraint (the module docstring), in place."""
        m, s = self.m, self.s
        if self.kind == "universal":
            u[s] = u[m]
            Am, As = A[m] @ self.a0, A[s] @ self.b0
            a1, a2 = self.a0 + Am, self.b0 + As
            c0 = float(self.a0 @ self.b0)                 # the axes' cosine as built (|c0| <= 1e-9)
            delta = float(self.a0 @ As + Am @ self.b0 + Am @ As)     # c - c0, without cancellation
            if delta != 0.0:
                c = c0 + delta
                root0, root = np.sqrt(1.0 - c0 * c0), np.sqrt(1.0 - c * c)
                turn = delta * root0 + c0 * delta * (2.0 * c0 + delta) / (root + root0)   # sin(asin c - asin c0)
                k = np.cross(a2, a1)
                E = cr.turn(-np.arcsin(turn) * k / np.linalg.norm(k))
                A[s] = E + A[s] + E @ A[s]
            return
        a = self.a0 + A[m] @ self.a0
        if self.kind in ("prismatic", "cylindrical"):
            gap = u[s] - u[m]
            u[s] = u[m] + a * float(a @ gap)
        else:
            u[s] = u[m]
        if self.kind == "prismatic":
            A[s] = A[m]
            return
        relative = A[m].T + A[s] + A[m].T @ A[s]           # R_m^T R_s - I
        phi = float(cr.log_turn(relative) @ self.a0)
        E = cr.turn(phi * self.a0)
        A[s] = A[m] + E + A[m] @ E


def pulled_back(n_dof: int, equations: list[cons.Equation], r: NDArray) -> NDArray:
    """(n_dof,) rho with (I - B)^T rho = r, B[slave, master] the equations' coefficients: the
    residual at each DOF with every equation that reads it followed."""
    from ..lazy import sp, spla

    rows = [e.slave for e in equations for _ in e.masters]
    cols = [d for e in equations for d, _ in e.masters]
    vals = [c for e in equations for _, c in e.masters]
    B = sp.csr_matrix((vals, (rows, cols)), shape=(n_dof, n_dof))
    if B.nnz == 0:
        return np.asarray(r, dtype=float)
    return spla.spsolve((sp.identity(n_dof, format="csc") - B).T.tocsc(), np.asarray(r, dtype=float))
