"""Geometrically exact static solve of a space frame: co-rotational beams, finite rotations,
Newton with load steps.

``SpaceFrameModel.solve_nonlinear(case, steps, tol)`` is the plane solver's
(:mod:`fem.nonlinear`: the same load stepping, halving, verdicts, result and errors) on the
space kernels of :mod:`fem.space.corotational`.  The state is each node's displacement and
rotation matrix R; Newton's corrections are (du, dw), dw the spatial spin, applied as
R <- exp(skew(dw)) R (Rodrigues: rotations compose, they are never added).  On the independent
DOFs,

    R_M = T^T (f_int - lambda f),   K_T = T^T K_t T + H,

T the constraint reduction of :mod:`fem.constraints` at the current state and H the rigid links'
term below.  K_T is the exact derivative of R_M (complex step, :mod:`fem.space.corotational`), not
symmetric where nodes carry moments: Newton solves with it (LU); the stability verdict is
:func:`verdict`'s (the LDL^T pivots of :mod:`fem.stability` where K_T is symmetric, the sign of
det K_T where it is not).

Constraints: supports (prescribed values grow with lambda; a prescribed rotation is a turn
about its fixed global axis, exact when the node's other rotations are held), spherical joints
(translations shared: exact, the slave's set from the master's after each correction, so a
joint on a rigid link's slave stays closed); revolute, prismatic and cylindrical joints whose master's
rotations a support holds (their axes stay fixed in space, so their linear equations are exact:
a revolute's spins stay along its axis and compose to exp(phi a)); universal joints and
revolute, prismatic and cylindrical joints on a master that turns, exact by
:mod:`fem.space.nonlinear_joints` (equations at the iterate, their coefficients' derivative in
the tangent, the slave put back on the joint after each correction); general MPCs among
translations only (linear in the displacements: exact), and MPCs copying all three rotations
of a node (R_s = R_m: exact); rigid links, exact: the slave keeps
x_s = x_m + R_m r_0 and R_s = R_m (set after each correction), linearized with the turned offset r' = R_m r_0 for the
correction, whose derivative adds H = sum over links of J_w^T (r' w^T - (w . r') I) J_w (J_w the
rows of T of the master's spins, w the force at the slave: the residual there with what the
equations reading the slave pass on, e.g. a spherical joint's).  Other MPCs on rotations
and a rigid link whose master is a slave are refused by name.

What it models: nodal forces are dead loads; a nodal moment keeps its global axis (an "axial"
moment: not conservative in space, Argyris et al., CMAME 14 (1978) 401-451, so the tangent is
not symmetric); beams of every kind keep their linear local stiffness (small strains, large
rotations), with the shallow-arch shortening of :mod:`fem.corotational` in both planes
(``local="arch"``, Euler-Bernoulli shapes) or without (``"linear"``, OpenSees' ``Corotational``
transformation); springs and bushings as in :mod:`fem.space.corotational`.  Member loads and
gravity are refused by name (as in the plane).  ``u`` of the result holds the translations and
the rotation vectors log R (|theta| <= pi) of the nodes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .. import constraints as cons
from ..errors import ModelError
from ..lazy import sp
from ..nonlinear import DIVERGENCE, JUMP, MAX_HALVINGS, MAX_ITERATIONS, STEPS, TOL
from . import corotational as cr
from .constraints import rigid_link_equations
from .dofs import DOF_NAMES
from .nonlinear_joints import TURNING, TurningJoint, pulled_back
from .nonlinear_result import SpaceNonlinearSolution, solve_tangent, verdict

__all__ = ["SpaceInternal", "SpaceNewton", "SpaceNonlinearSolution", "solve_nonlinear", "verdict"]

SUPPORTED = ("support", "spherical", "rigid_link")
"""Constraint kinds the space co-rotational solve models exactly."""


class SpaceInternal:
    """f_int and K_t of a space model at a state (u (n, 3), R (n, 3, 3)) (:mod:`fem.space.corotational`)."""

    def __init__(self, model, local: str = "arch"):
        from ..corotational import bowing_matrix
        from ..dofs import element_dofs
        from .assembly import beam_arrays

        b = beam_arrays(model)
        self.n_dof, self.n_nodes = model.n_dof, model.n_nodes
        X = np.asarray(model.nodes, dtype=float).reshape(-1, 3)
        self.conn, self.dofs = b.connectivity, b.dofs
        G = bowing_matrix(b.L) * (0.0 if local == "linear" else 1.0)
        Gz, Gy = G.copy(), G.copy()
        if b.released is not None:
            Gz[b.released[:, 2] > 0] = 0.0
            Gy[b.released[:, 1] > 0] = 0.0
        self.beam_data = (X[self.conn[:, 1]] - X[self.conn[:, 0]], np.swapaxes(b.axes, 1, 2),
                          cr.natural_stiffness(b.K_local), Gz, Gy)
        chord, pair, ground = [], [], []
        for k, ((i, j, K6), kind) in enumerate(zip(model.links, model.link_kinds)):
            if j < 0:
                ground.append(k)
            elif kind[0] == "spring" and np.linalg.norm(X[j] - X[i]) > 1e-12 * max(1.0, float(np.ptp(X))):
                chord.append(k)
            else:
                pair.append(k)
        pairs = lambda ks: np.array([model.links[k][:2] for k in ks], dtype=int).reshape(-1, 2)  # noqa: E731
        K6 = lambda ks: np.array([model.links[k][2] for k in ks], dtype=float).reshape(-1, 6, 6)  # noqa: E731
        self.groups = []
        if chord:
            c = pairs(chord)
            self.groups.append((cr.chord_forces, (X[c[:, 1]] - X[c[:, 0]], np.array([model.link_kinds[k][1] for k in chord])),
                                c))
        if pair:
            self.groups.append((cr.link_forces, (K6(pair),), pairs(pair)))
        if ground:
            self.groups.append((cr.ground_forces, (K6(ground),), pairs(ground)[:, :1]))
        self._element_dofs = element_dofs

    def __call__(self, u: NDArray, A: NDArray):
        """(f_int (n_dof,), K_t (n_dof, n_dof) sparse, natural forces (m, 7)) at displacements u
        (n, 3) and rotations A = R - I (n, 3, 3)."""
        from ..assembly import assemble

        f = np.zeros(self.n_dof)
        groups = []
        f_b, K_b, (q,) = cr.with_tangent(cr.beam_forces, self.beam_data, u[self.conn], A[self.conn])
        groups.append((K_b, self.dofs))
        np.add.at(f, self.dofs.ravel(), f_b.ravel())
        for kernel, data, nodes in self.groups:
            dofs = self._element_dofs(nodes, 6)
            fe, Ke, _ = cr.with_tangent(kernel, data, u[nodes], A[nodes])
            np.add.at(f, dofs.ravel(), fe.ravel())
            groups.append((Ke, dofs))
        return f, assemble(self.n_dof, *groups), q      # sparse at every size: dense LAPACK calls on
                                                        # matrices of a few hundred rows wait on BLAS threads


GROUNDED = ("revolute", "prismatic", "cylindrical")
"""Joint kinds modelled exactly where their master does not turn (its rotations held at zero by
a support): their axes are then fixed in space, so their linear equations hold at any motion."""


def held_nodes(model) -> set[int]:
    """Nodes whose three rotations a support holds at zero."""
    held: dict[int, set[int]] = {}
    for c in model.constraints:
        if c.kind == "support":
            for e in c.equations:
                node, k = divmod(e.slave, 6)
                if k >= 3 and not e.masters and e.g == 0.0:
                    held.setdefault(node, set()).add(k)
    return {node for node, ks in held.items() if len(ks) == 3}


def rotation_copies(model) -> dict[int, int]:
    """slave node -> master node of the MPCs that copy all three rotations of one node to another
    (u[s, k] = u[m, k], k = rx, ry, rz, each its own MPC): R_s = R_m, exact at any rotation (the
    same spins compose the same rotations).  Two DOFs of three are not (rotations do not add)."""
    seen: dict[tuple[int, int], set[int]] = {}
    for c in model.constraints:
        if c.kind == "mpc":
            for e in c.equations:
                if e.slave % 6 >= 3 and len(e.masters) == 1 and e.masters[0][1] == 1.0 and e.g == 0.0 \
                        and e.masters[0][0] % 6 == e.slave % 6:
                    seen.setdefault((e.slave // 6, e.masters[0][0] // 6), set()).add(e.slave % 6)
    return {s: m for (s, m), ks in seen.items() if len(ks) == 3}


def check_constraints(model) -> None:
    """Refuse, by name, the joints the space co-rotational solve does not model exactly."""
    slaves = {c.nodes[1] for c in model.constraints if c.kind == "rigid_link"}
    copies = rotation_copies(model)
    for c in model.constraints:
        if c.kind == "mpc" and all(e.slave % 6 < 3 or copies.get(e.slave // 6) == e.masters[0][0] // 6
                                   for e in c.equations):
            continue                    # translations, or one of a node's three rotations copied: exact
        if c.kind in TURNING and c.name in getattr(model, "joint_axes", {}):
            continue                    # exact at any rotation (fem.space.nonlinear_joints)
        if c.kind == "mpc" and all(e.slave % 6 < 3 and all(d % 6 < 3 for d, _ in e.masters) for e in c.equations):
            continue                    # among translations: linear in the displacements, exact
        if c.kind not in SUPPORTED:
            raise ModelError(f"solve_nonlinear: {c.name} is a {c.kind} joint, which the space co-rotational solve "
                             f"does not model at large rotations (supported: {', '.join(SUPPORTED + TURNING)} "
                             "built by the SpaceFrameModel methods; MPCs among translations)")
        if c.kind == "rigid_link" and c.nodes[0] in slaves:
            raise ModelError(f"solve_nonlinear: {c.name}: its master {model.node_label(c.nodes[0])} is the slave of "
                             "another rigid link (chains of rigid links are not supported: join both to one master)")


@dataclass
class _State:
    lam: float
    u: NDArray            # (n, 3) translations
    A: NDArray            # (n, 3, 3) rotations, R - I
    internal: NDArray
    forces: NDArray
    tangent: object
    pivots: NDArray | None = None

    def vector(self) -> NDArray:
        """(n_dof,) translations and rotation vectors."""
        return np.concatenate([self.u, cr.log_turn(self.A)], axis=1).ravel()


class SpaceNewton:
    """The Newton iteration of one load increment (the module docstring)."""

    def __init__(self, model, f: NDArray, internal: SpaceInternal, tol: float, max_iter: int):
        self.f, self.internal, self.tol, self.max_iter = f, internal, tol, max_iter
        self.n_dof = model.n_dof
        self.equations, self.owners, self.links, self.joints = [], [], [], []
        X = np.asarray(model.nodes, dtype=float).reshape(-1, 3)
        held = held_nodes(model)
        self.copies = rotation_copies(model)
        self.shared = [(e.slave // 6, e.slave % 6, e.masters[0][0] // 6, e.masters[0][0] % 6)
                       for c in model.constraints if c.kind == "spherical" for e in c.equations
                       if len(e.masters) == 1 and e.masters[0][1] == 1.0 and e.g == 0.0 and e.slave % 6 < 3]
        for c in model.constraints:
            if c.kind == "rigid_link":
                m, s = c.nodes
                self.links.append((len(self.equations), m, s, X[s] - X[m]))
            if c.kind == "universal" or (c.kind in GROUNDED and c.nodes[0] not in held):
                self.joints.append((len(self.equations), TurningJoint(c, *model.joint_axes[c.name])))
            self.equations += list(c.equations)
            self.owners += [c.name] * len(c.equations)
        self.T, self.g, self.masters = cons.reduction(self.n_dof, self.equations, self.owners, DOF_NAMES)

    def linearized(self, u: NDArray, A: NDArray, scale: float) -> list:
        """The constraint equations linearized at the state (u, A = R - I), prescribed values scaled."""
        eqs = [cons.Equation(e.slave, e.masters, scale * e.g) for e in self.equations]
        for at, m, s, r0 in self.links:
            eqs[at: at + 6] = rigid_link_equations(m, s, r0 + A[m] @ r0)
        for at, joint in self.joints:
            eqs[at: at + joint.n_eq] = joint.equations(u, A)
        return eqs

    def reduce(self, A: NDArray, scale: float, u: NDArray | None = None):
        """(T, g) of the constraint equations linearized at the state (u, A = R - I), prescribed
        values scaled; ``u`` (n, 3) may be left out where no prismatic or cylindrical joint's master turns."""
        if not self.links and not self.joints:
            return self.T, scale * self.g
        if u is None:
            if any(j.kind in ("prismatic", "cylindrical") for _, j in self.joints):
                raise ModelError("SpaceNewton.reduce: the translations u are needed (a slider's gap moves "
                                 "with its master)")
            u = np.zeros((self.n_dof // 6, 3))
        T, g, masters = cons.reduction(self.n_dof, self.linearized(u, A, scale), self.owners, DOF_NAMES)
        return T, g

    def update(self, u: NDArray, A: NDArray, delta: NDArray) -> tuple[NDArray, NDArray]:
        """The state moved by the correction ``delta`` (n_dof,): u + du, R -> exp(dw) R (in A = R - I:
        A + E + E A, E = exp(dw) - I); rigid-link slaves set exactly (u_s = u_m + A_m r_0, A_s = A_m)."""
        d = delta.reshape(-1, 6)
        E = cr.turn(d[:, 3:])
        u, A = u + d[:, :3], A + E + E @ A
        self.place(u, A)
        if self.joints:
            for _ in range(2 if len(self.joints) > 1 else 1):     # a joint on another's slave: in any order
                for _, joint in self.joints:
                    joint.project(u, A)
            self.place(u, A)
        return u, A

    def place(self, u: NDArray, A: NDArray) -> None:
        """Set the rigid-link slaves from their masters, the copied rotations and the spherical
        joints' shared translations, in place (a spherical joint on a rigid link's slave, placed
        exactly, would otherwise open by the link's second-order motion: 5e-8 to 8e-8 m on the
        Gough frame at 1000 times its wrench, a moment of 1e-2 N m its reactions missed)."""
        for s, m in self.copies.items():
            A[s] = A[m]
        for _ in range(2 if self.links and self.shared else 1):     # a link on a joint's slave: in any order
            for _, m, s, r0 in self.links:
                u[s] = u[m] + A[m] @ r0
                A[s] = A[m]
            for s, c, m, k in self.shared:
                u[s, c] = u[m, k]

    def evaluate(self, u, A, lam):
        """(f_int, natural forces, residual r, reduced residual R_M, K_T, T) at a state (u, A = R - I)."""
        f_int, K_t, q = self.internal(u, A)
        r = f_int - lam * self.f
        T, _ = self.reduce(A, 0.0, u)
        K_T = sp.csc_matrix(T.T @ K_t @ T)
        rho = pulled_back(self.n_dof, self.linearized(u, A, 0.0), r) if self.links or self.joints else r
        if self.links:
            K_T = sp.csc_matrix(K_T + self.link_term(T, A, rho))
        if self.joints:
            K_T = sp.csc_matrix(K_T + self.joint_term(T, u, A, rho))
        return f_int, q, r, T.T @ r, K_T, T

    def joint_term(self, T, u, A, rho):
        """H = sum J^T M J of the joints whose axes turn (:mod:`fem.space.nonlinear_joints`), rho
        the residual pulled back through the constraint equations."""
        H = sp.csr_matrix((T.shape[1], T.shape[1]))
        for _, joint in self.joints:
            dofs = np.r_[6 * joint.m + np.arange(6), 6 * joint.s + np.arange(6)]
            J = T[dofs]
            H = H + J.T @ sp.csr_matrix(joint.sensitivity(u, A, rho)) @ J
        return H

    def link_term(self, T, A, rho):
        """H = sum J_w^T (r' w^T - (w . r') I) J_w of the rigid links (the module docstring), w the
        force at the slave with what the equations reading it pass on (rho, the residual pulled
        back: a spherical joint's on the slave, placed with it)."""
        H = sp.csr_matrix((T.shape[1], T.shape[1]))
        for _, m, s, r0 in self.links:
            turned = r0 + A[m] @ r0
            w = rho[6 * s: 6 * s + 3]
            block = np.outer(turned, w) - float(w @ turned) * np.eye(3)
            J_w = T[6 * m + 3: 6 * m + 6]
            H = H + J_w.T @ sp.csr_matrix(block) @ J_w
        return H

    def __call__(self, start: _State, lam: float):
        """Newton from the converged ``start`` to load factor ``lam``: (state or None, residuals, why)."""
        T0, g0 = self.reduce(start.A, lam - start.lam, start.u)
        u, A = self.update(start.u, start.A, np.asarray(g0, dtype=float))   # the prescribed values' increment
        first, residuals, energy = None, [], np.inf
        moved = np.zeros(self.n_dof)      # the corrections summed (spins, not rotation vectors: these jump at pi)
        for _ in range(self.max_iter + 1):
            f_int, q, r, R_M, K_T, T = self.evaluate(u, A, lam)
            ref = float(np.linalg.norm(lam * self.f) + np.linalg.norm(f_int))
            residuals.append(float(np.linalg.norm(R_M)) / ref if ref > 0 else 0.0)
            if not np.isfinite(residuals[-1]) or residuals[-1] > DIVERGENCE * max(residuals[0], self.tol):
                return None, residuals, "the iteration diverged"
            x = np.concatenate([u, cr.log_turn(A)], axis=1).ravel()
            work = abs(float(lam * self.f @ x)) + abs(float(f_int @ x))
            if residuals[-1] <= self.tol or energy <= self.tol**2 * work:
                stable, d = verdict(K_T)
                if not stable:
                    return None, residuals, "indefinite"
                if first is not None and np.linalg.norm(moved) > JUMP * np.linalg.norm(first):
                    return None, residuals, "jumped"
                return _State(lam, u, A, f_int, q, sp.csc_matrix(K_T), d), residuals, ""
            if K_T.shape[0] == 0:
                break
            du = solve_tangent(K_T, -np.asarray(R_M, dtype=float))
            if du is None:
                return None, residuals, "singular"
            step = T @ du
            first = step if first is None else first
            moved += step
            energy = abs(float(du @ R_M))
            u, A = self.update(u, A, step)
        return None, residuals, f"no convergence in {self.max_iter} iterations (residual {residuals[-1]:.3g})"


def solve_nonlinear(model, case: int = 0, steps: int = STEPS, tol: float = TOL, max_iter: int = MAX_ITERATIONS,
                    max_halvings: int = MAX_HALVINGS, on_failure: str = "raise", local: str = "arch"
                    ) -> SpaceNonlinearSolution:
    """The geometrically exact static solution of load case ``case`` of a space ``model`` (the
    module docstring; options and errors as :func:`fem.nonlinear.solve_nonlinear`)."""
    from ..errors import NonlinearSolveError
    from ..nonlinear import check_request, load_steps
    from .solution import solve

    steps, tol, case, f = check_request(model, case, steps, tol, on_failure, local)
    check_constraints(model)
    solve(model, f[:, None])      # the linear verdicts: a mechanism or an ill-conditioned model is refused here
    internal = SpaceInternal(model, local)
    newton = SpaceNewton(model, f, internal, tol, max_iter)
    n = model.n_nodes
    u0, A0 = np.zeros((n, 3)), np.zeros((n, 3, 3))
    f0, q0, _, _, K0, _ = newton.evaluate(u0, A0, 0.0)
    state = _State(0.0, u0, A0, f0, q0, sp.csc_matrix(K0), verdict(K0)[1])
    state, reports, status, message = load_steps(newton, state, steps, max_halvings, max_iter, case)
    result = SpaceNonlinearSolution(model=model, case=case, u=state.vector().reshape(-1, 6),
                                    load_factor=float(state.lam), converged=status == "converged", status=status,
                                    message=message, steps=tuple(reports), reduced=state.tangent,
                                    masters=newton.masters, forces=state.forces, internal=state.internal, loads=f,
                                    rotations=state.A + np.eye(3))
    if status != "converged" and on_failure == "raise":
        raise NonlinearSolveError(message, result)
    return result
