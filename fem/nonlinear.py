"""Geometrically exact static solve of a plane frame: co-rotational beams, Newton with load steps.

``FrameModel.solve_nonlinear(case, steps, tol)`` applies load case ``case`` (its nodal loads
and prescribed displacements) times a load factor lambda that grows from 0 to 1 in ``steps``
equal increments.  Each increment is solved by Newton-Raphson on the independent DOFs u_M:

    R(u_M) = J^T (f_int(u) - lambda f),   K_T = J^T K_t J + H,   u = Phi(u_M, lambda),

f_int and K_t the co-rotational internal forces and consistent tangent of the beams and chord
springs (:mod:`fem.corotational`), Phi the exact constraint map and J, H its first and second
derivatives (:mod:`fem.corotational_constraints`).  An increment has converged when
||R|| <= tol (||lambda f|| + ||f_int||) (2-norms over all DOFs: the reactions are in f_int), or
when the energy of the last Newton correction, |du . R|, has fallen below tol^2 of the work
|lambda f . u| + |f_int . u| (an energy criterion, Bathe, *Finite Element Procedures*, 1996,
sec. 8.4.4: the correction, the error estimate of Newton's iterate, is then below ~tol of u in
the energy norm) -- the residual itself sits at a rounding floor above tol where a member is
very stiff axially (EA L^2 / EI ~ 1e9 leaves ~1e-8 of the load there).

Robustness and verdicts:

- an increment whose Newton iteration does not converge in ``max_iter`` iterations, grows
  without bound, converges to a state whose tangent K_T is not positive definite, or jumps (its
  displacement more than :data:`JUMP` times its first Newton correction: a snap to another
  branch) is retried from the last converged state with half the increment, down to
  2^-max_halvings / steps (the iterates in between may meet indefinite tangents: a very stiff
  axial member does, transiently); after an easy success -- no halving, at most max_iter / 4
  iterations -- the increment doubles back towards 1 / steps;
- K_T is judged by the pivots of its LDL^T (:mod:`fem.stability`): a pivot below
  :data:`fem.stability.PIVOT_TOL` of its diagonal, or negative, means the loaded frame has lost
  its stability -- a limit point or a bifurcation (buckling) lies between the last stable load
  factor and the next.  Load control cannot pass it: that try fails (or jumps), and after the
  halvings the solve stops and says so, with the bracket of the load factor (2^-max_halvings /
  steps wide);
- an increment that fails at the smallest size ends the solve: with status ``"limit point"``
  where a try since the path last ran freely (an increment that needed no halving) ended on
  a tangent that is not positive definite or jumped, or -- Newton stalling near a limit point
  without meeting an indefinite tangent -- where the converged states' stiffness brackets a
  limit: rho = min_k d_k / d_k(0) (d the LDL^T pivots of K_T, d(0) those at lambda = 0) of the
  last two converged states, extrapolated linearly in lambda, reaches zero within twice the
  larger of the failed increment and the last converged one (:func:`limit_ahead`: near a
  limit rho falls as sqrt(lambda_c - lambda), and the rule brackets a limit up to 0.8 of that
  increment ahead); ``"not converged"`` otherwise.

A solve that does not reach lambda = 1 raises :class:`fem.errors.NonlinearSolveError` (its
``result`` the :class:`NonlinearSolution` up to the last converged step) unless
``on_failure="return"``; it never returns a last iterate as an answer.

What it models: nodal loads are dead loads (they keep their global direction; a moment load is
conservative in the plane); beams of every kind (tapered, shear-deformable, released ends)
keep their linear local stiffness (small strains, large rotations); two-node translational
springs between distinct nodes act along their current chord; rotational springs, springs to
the ground and springs between coincident nodes stay linear (a ground spring keeps its global
direction); constraints as in :mod:`fem.corotational_constraints` (rigid links exact).  Member
loads and gravity (span loads, whose direction at large rotations is a modelling choice) in the
case solved are refused by name.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .errors import ModelError, NonlinearSolveError
from .lazy import sp

STEPS = 10
"""Default number of equal load increments."""
TOL = 1.0e-10
"""Default relative residual at which an increment has converged."""
MAX_ITERATIONS = 30
"""Newton iterations after which an increment is retried with half its size."""
MAX_HALVINGS = 12
"""Halvings in a row after which the solve stops (the increment is then 2^-12 of 1 / steps)."""
DENSE_LIMIT = 600
"""Models of up to this many DOFs are iterated on dense matrices (Cholesky), larger ones sparse."""
JUMP = 2.0
"""An increment whose converged displacement exceeds this many times its first Newton correction
(the tangent's prediction; 2-norms over the independent DOFs) has jumped to another branch: a
snap-through past a limit point (tried again with half the increment)."""
DIVERGENCE = 1.0e8
"""A residual grown by this factor over the increment's first is a diverging iteration."""


@dataclass(frozen=True)
class StepReport:
    """One converged load increment: its load factor, the residual norm ||R|| / reference of
    every Newton iteration (the last one converged), and the halvings it took to get there."""

    load_factor: float
    residuals: tuple[float, ...]
    halvings: int = 0

    @property
    def iterations(self) -> int:
        """The Newton solves the increment took."""
        return len(self.residuals) - 1


@dataclass(frozen=True)
class NonlinearSolution:
    """The state of a plane frame at the last converged load factor of ``solve_nonlinear``.

    Attributes
    ----------
    model : FrameModel
    case : int                        the load case applied
    u : (n_nodes, 3) ndarray          displacements (u_y, u_z, m) and total rotations (theta_x, rad;
                                      beyond 2 pi where a node has turned more than once)
    load_factor : float               lambda reached (1 when converged)
    converged : bool                  lambda = 1 reached
    status : str                      "converged", "limit point" or "not converged"
    message : str                     what happened, in words
    steps : tuple of StepReport       every converged increment, in order
    reduced : (n_master, n_master) csc_matrix   the tangent stiffness K_T at the state, on the
                                      independent DOFs ``masters`` (for :meth:`condensed_stiffness`)
    masters : (n_master,) int ndarray
    forces : (m, 3) ndarray           each beam's natural forces (N, M_i, M_j): axial force (N,
                                      tension positive) and the end moments the nodes exert on it (N m)
    internal : (n_dof,) ndarray       internal forces f_int at the state (N, N m)
    loads : (n_dof,) ndarray          the load case's nodal loads (lambda = 1)
    """

    model: object
    case: int
    u: NDArray[np.float64]
    load_factor: float
    converged: bool
    status: str
    message: str
    steps: tuple[StepReport, ...]
    reduced: sp.csc_matrix
    masters: NDArray[np.int_]
    forces: NDArray[np.float64]
    internal: NDArray[np.float64] = field(repr=False)
    loads: NDArray[np.float64] = field(repr=False)

    def displacement(self, node: int) -> NDArray[np.float64]:
        """(u_y, u_z, theta_x) of ``node``."""
        from .checks import node_index

        return self.u[node_index(node, self.u.shape[0])]

    def condensed_stiffness(self, node: int) -> NDArray[np.float64]:
        """(3, 3) tangent stiffness at ``node`` at the loaded state, every other DOF free (static
        condensation of K_T, as :meth:`fem.Solution.condensed_stiffness` of the linear K_r)."""
        from .solve import Solution

        return Solution.condensed_stiffness(self, node)

    @property
    def constraint_forces(self) -> NDArray[np.float64]:
        """(n_nodes, 3) forces and moments the constraints (supports, joints) exert on each node
        at the state, f_int - lambda f (zero, to the tolerance, where nothing holds a node)."""
        return (self.internal - self.load_factor * self.loads).reshape(-1, 3)


def check_supported(model, case: int) -> None:
    """Refuse, by name, what the co-rotational solve does not model in load case ``case``: member
    loads and gravity (other cases may have them)."""
    if any(c == case for *_, c in getattr(model, "member_loads", [])):
        raise ModelError(f"solve_nonlinear: load case {case} has member loads, which are not supported (nodal "
                         "loads only): their direction at large rotations is a modelling choice; lump them to the nodes")
    if any(c == case for _, c in getattr(model, "gravity", [])):
        raise ModelError(f"solve_nonlinear: load case {case} has gravity, which is not supported (nodal loads "
                         "only); add the weights as nodal loads")


def check_options(steps, tol, on_failure) -> tuple[int, float]:
    """``steps`` and ``tol`` checked (a ModelError naming the option otherwise), and ``on_failure``."""
    from .checks import whole
    from .second_order import check_tol

    steps = whole(steps, "solve_nonlinear: steps", minimum=1)
    tol = check_tol(tol, "solve_nonlinear", TOL)
    if on_failure not in ("raise", "return"):
        raise ModelError(f"solve_nonlinear: on_failure must be 'raise' or 'return', got {str(on_failure)[:40]!r}")
    return steps, tol


def check_request(model, case, steps, tol, on_failure, local) -> tuple[int, float, int, NDArray[np.float64]]:
    """The options of a ``solve_nonlinear`` call checked (:func:`check_options`, ``local``), load
    case ``case`` checked to exist and to hold nodal loads only (:func:`check_supported`):
    (steps, tol, case, f) with f (n_dof,) that case's load vector.  Plane and space alike."""
    from .checks import whole

    steps, tol = check_options(steps, tol, on_failure)
    if local not in ("arch", "linear"):
        raise ModelError(f"solve_nonlinear: local must be 'arch' or 'linear', got {str(local)[:40]!r}")
    F_all = model.load_matrix()
    case = whole(case, "solve_nonlinear: case")
    if case >= F_all.shape[1]:
        raise ModelError(f"solve_nonlinear: load case {case} does not exist (the model has {F_all.shape[1]}, numbered from 0)")
    check_supported(model, case)
    return steps, tol, case, np.asarray(F_all[:, case], dtype=float)


class PlaneInternal:
    """f_int(u) and K_t(u) of a plane model: co-rotational beams and chord springs, the other
    springs linear (:mod:`fem.corotational`)."""

    def __init__(self, model, local: str = "arch"):
        from .assembly import assemble, stiffness_matrix
        from .corotational import bowing_matrix, natural_stiffness
        from .dofs import element_dofs
        from .elements import spring_stiffness
        from .geometric import chords, shear_ratio

        K, self.beams, _ = stiffness_matrix(model)
        self.K_linear = K
        self.n_dof = model.n_dof
        self.X = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
        self.k_n = natural_stiffness(self.beams.K_local)
        self.G = bowing_matrix(self.beams.L, shear_ratio(model, self.beams))
        if local == "linear":
            self.G[:] = 0.0
        if self.beams.released is not None:
            self.G[self.beams.released > 0] = 0.0     # a released end's rotation is not its node's
        found = chords(model)
        self.chord = np.array([k for k, _, _ in found], dtype=int)
        pairs = np.array([(i, j) for _, i, j in found], dtype=int).reshape(-1, 2)
        self.chord_nodes = pairs
        self.chord_k = np.array([model.springs[k][2] for k in self.chord], dtype=float)
        self.chord_dofs = element_dofs(pairs)[:, [0, 1, 3, 4]]
        rest = [k for k in range(len(model.springs)) if k not in set(self.chord.tolist())]
        groups = []
        for k in rest:
            i, j, stiffness, d = model.springs[k]
            Ke = spring_stiffness(np.array([stiffness]), None if d is None else np.array([d]))[0]
            if j < 0:
                groups.append((Ke[None, :3, :3], element_dofs(np.array([[i]]))))
            else:
                groups.append((Ke[None], element_dofs(np.array([[i, j]]))))
        self.K_springs = assemble(self.n_dof, *groups)
        self._assemble = assemble

    def __call__(self, u: NDArray) -> tuple[NDArray, sp.csr_matrix, NDArray]:
        """(f_int (n_dof,), K_t (n_dof, n_dof), natural forces (m, 3)) at displacements u (n_dof,)."""
        from .corotational import corotational_beam, corotational_chord

        b = self.beams
        f_b, K_b, q = corotational_beam(self.X[b.connectivity[:, 0]], self.X[b.connectivity[:, 1]], u[b.dofs], self.k_n, self.G)
        f = np.zeros(self.n_dof)
        np.add.at(f, b.dofs.ravel(), f_b.ravel())
        groups = [(K_b, b.dofs)]
        if len(self.chord):
            i, j = self.chord_nodes[:, 0], self.chord_nodes[:, 1]
            ud = u[self.chord_dofs]
            f_c, K_c, _ = corotational_chord(self.X[i], self.X[j], ud[:, :2], ud[:, 2:], self.chord_k)
            np.add.at(f, self.chord_dofs.ravel(), f_c.ravel())
            groups.append((K_c, self.chord_dofs))
        f += self.K_springs @ u
        if self.n_dof <= DENSE_LIMIT:       # small models: dense, no sparse bookkeeping per iteration
            K = self.K_springs.toarray() if self.K_springs.nnz else np.zeros((self.n_dof, self.n_dof))
            for Ke, dofs in groups:
                np.add.at(K, (dofs[:, :, None], dofs[:, None, :]), Ke)
            return f, K, q
        return f, self._assemble(self.n_dof, *groups) + self.K_springs, q


def solve_nonlinear(model, case: int = 0, steps: int = STEPS, tol: float = TOL, max_iter: int = MAX_ITERATIONS,
                    max_halvings: int = MAX_HALVINGS, on_failure: str = "raise", local: str = "arch"
                    ) -> NonlinearSolution:
    """The geometrically exact static solution of load case ``case`` of a plane ``model`` (the
    module docstring); a :class:`NonlinearSolution`.

    ``local`` is the element in the co-rotated frame: ``"arch"`` (default) the linear element
    plus the shortening of its chord by its own bending (the shallow arch, errors falling as
    h^4), ``"linear"`` the linear element alone (h^2; what OpenSees' ``Corotational``
    transformation of an ``elasticBeamColumn`` is).

    Raises
    ------
    ModelError
        Bad options, a load case that does not exist, member loads or gravity.
    MechanismError, IllConditionedError
        The model's linear stiffness (judged by its linear solve first).
    NonlinearSolveError
        A limit point or a failure to converge before lambda = 1 (``on_failure="raise"``).
    """
    from .checks import frame_model
    from .constraints import model_equations
    from .corotational_constraints import ConstraintMap
    from .solve import hinge_nodes, solve

    frame_model(model)
    steps, tol, case, f = check_request(model, case, steps, tol, on_failure, local)
    solve(model, f[:, None])      # the linear verdicts: a mechanism or an ill-conditioned model is refused here
    cmap = ConstraintMap(model, *model_equations(model, hinge_nodes(model, f[:, None])))
    internal = PlaneInternal(model, local)
    return newton_steps(model, case, f, cmap, internal, steps, tol, max_iter, max_halvings, on_failure)


@dataclass
class _State:
    u_M: NDArray
    lam: float
    internal: NDArray
    forces: NDArray
    tangent: object
    u: NDArray
    pivots: NDArray | None = None
    """(n_master,) the LDL^T pivots of the state's tangent, in its DOFs' order (:func:`pivots`)."""


def tangent(J, K_t, H) -> NDArray | sp.csc_matrix:
    """K_T = J^T K_t J + H on the independent DOFs: dense where K_t is, else sparse."""
    if isinstance(K_t, np.ndarray):
        Jt = sp.csr_matrix(J.T)
        K_T = np.asarray(Jt @ np.asarray(Jt @ K_t).T).T     # sparse-dense products: no BLAS threads on tiny matrices
        return K_T if H is None else K_T + H.toarray()
    K_T = J.T @ K_t @ J
    return sp.csc_matrix(K_T if H is None else K_T + H)


def factor(K_T) -> tuple[object, NDArray]:
    """(solve callable or None, pivot ratios) of a tangent: its LDL^T pivots over their diagonals
    (:mod:`fem.stability`; dense: the squared Cholesky diagonal, 0 where it fails -- indefinite --
    and then an LU solves)."""
    from scipy import linalg

    from .stability import sparse_factor

    if sp.issparse(K_T):
        lu, ratio = sparse_factor(K_T)
        return (None if lu is None else lu.solve), ratio
    if K_T.shape[0] == 0:
        return None, np.ones(0)
    diag = np.diag(K_T)
    try:
        c = linalg.cho_factor(K_T, lower=True, check_finite=False)
    except linalg.LinAlgError:
        try:
            lu = linalg.lu_factor(K_T, check_finite=False)
        except (linalg.LinAlgError, ValueError):
            return None, np.zeros(len(diag))
        return (lambda b: linalg.lu_solve(lu, b, check_finite=False)), np.zeros(len(diag))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(diag > 0, np.diag(c[0]) ** 2 / diag, 0.0)
    return (lambda b: linalg.cho_solve(c, b, check_finite=False)), ratio


def _newton(cmap, internal, f: NDArray, start: _State, lam: float, tol: float, max_iter: int):
    """Newton iterations at load factor ``lam`` from the converged ``start``: (state or None,
    residuals, why)."""
    from .stability import PIVOT_TOL

    u_M = start.u_M.copy()
    first = None        # the first Newton correction: the tangent's prediction of the increment
    residuals: list[float] = []
    energy = np.inf
    for _ in range(max_iter + 1):
        u, J, data = cmap.evaluate(u_M, lam)
        f_int, K_t, q = internal(u)
        r = f_int - lam * f
        R = J.T @ r
        ref = float(np.linalg.norm(lam * f) + np.linalg.norm(f_int))
        residuals.append(float(np.linalg.norm(R)) / ref if ref > 0 else 0.0)
        if not np.isfinite(residuals[-1]) or residuals[-1] > DIVERGENCE * max(residuals[0], tol):
            return None, residuals, "the iteration diverged"
        K_T = tangent(J, K_t, cmap.hessian(data, r))
        solver, ratio = factor(K_T)
        work = abs(float(lam * f @ u)) + abs(float(f_int @ u))
        if residuals[-1] <= tol or energy <= tol**2 * work:
            if not (K_T.shape[0] == 0 or float(ratio.min()) >= PIVOT_TOL):
                return None, residuals, "indefinite"
            step = u_M - start.u_M
            if first is not None and np.linalg.norm(step) > JUMP * np.linalg.norm(first):
                return None, residuals, "jumped"
            return _State(u_M, lam, f_int, q, sp.csc_matrix(K_T), u, pivots(K_T, ratio)), residuals, ""
        if K_T.shape[0] == 0:
            break
        if solver is None:
            return None, residuals, "singular"
        du = solver(-np.asarray(R, dtype=float))
        first = du if first is None else first
        energy = abs(float(du @ R))
        u_M = u_M + du
    return None, residuals, f"no convergence in {max_iter} iterations (residual {residuals[-1]:.3g})"


def newton_steps(model, case: int, f: NDArray, cmap, internal, steps: int, tol: float, max_iter: int,
                 max_halvings: int, on_failure: str) -> NonlinearSolution:
    """The load-stepping loop of :func:`solve_nonlinear` on a prepared constraint map and
    internal-force function."""
    u0, _, _ = cmap.evaluate(np.zeros(cmap.n_master), 0.0)
    f0, K0, q0 = internal(u0)
    K_T0 = tangent(cmap.T, K0, None)
    state = _State(np.zeros(cmap.n_master), 0.0, f0, q0, sp.csc_matrix(K_T0), u0, pivots(K_T0, factor(K_T0)[1]))
    state, reports, status, message = load_steps(
        lambda start, target: _newton(cmap, internal, f, start, target, tol, max_iter),
        state, steps, max_halvings, max_iter, case)
    result = NonlinearSolution(model=model, case=case, u=state.u.reshape(-1, 3), load_factor=float(state.lam),
                               converged=status == "converged", status=status, message=message,
                               steps=tuple(reports), reduced=state.tangent, masters=cmap.masters,
                               forces=state.forces, internal=state.internal, loads=f)
    if status != "converged" and on_failure == "raise":
        raise NonlinearSolveError(message, result)
    return result


def pivots(K_T, ratio: NDArray) -> NDArray[np.float64]:
    """(n,) the LDL^T pivots of a tangent from its pivot ratios (:func:`factor`): ratio times the diagonal."""
    diag = K_T.diagonal() if sp.issparse(K_T) else np.diag(K_T)
    return np.asarray(ratio, dtype=float) * np.asarray(diag, dtype=float)


def stiffness_trend(state, first) -> float:
    """min_k d_k / d_k(0) of a converged state's LDL^T pivots d over those of the unloaded state
    (1 where there is no independent DOF): it falls to 0 where the tangent turns singular."""
    d, d0 = state.pivots, first.pivots
    if d is None or d0 is None or d.size == 0:
        return 1.0
    live = d0 > 0
    return float(np.min(d[live] / d0[live])) if np.any(live) else 1.0


def limit_ahead(history: list[tuple[float, float]], increment: float) -> float | None:
    """The load factor at which the tangent's stiffness extrapolates to zero, where that lies
    within twice ``increment`` beyond the last converged state; None otherwise.

    ``history`` holds (lambda, rho) of the converged states in order, rho the tangent's
    :func:`stiffness_trend`: it falls to zero at a limit point (the tangent turns singular there).
    The last two states' rho are extrapolated linearly (their secant) in lambda; the zero counts
    when it lies within 2 Delta beyond the last state, Delta the larger of ``increment`` (the
    increment first tried from the last state) and the last converged increment.  Near a limit
    lambda_c rho falls as sqrt(lambda_c - lambda): with delta = lambda_c - lambda_n the secant
    over the last step Delta reaches zero at lambda_n + delta + sqrt(delta (delta + Delta)),
    so a limit up to 0.8 Delta ahead is bracketed, one further ahead is not claimed.

    >>> limit_ahead([(0.0, 1.0), (0.8, 0.4), (0.9, 0.25)], 0.1)      # zero at 1.067
    1.0666666666666667
    >>> limit_ahead([(0.0, 1.0), (0.8, 0.4), (0.9, 0.38)], 0.1) is None   # far beyond
    True
    """
    if len(history) < 2:
        return None
    (lam_a, rho_a), (lam_b, rho_b) = history[-2], history[-1]
    if not (rho_b < rho_a and lam_b > lam_a):
        return None
    zero = lam_b + rho_b * (lam_b - lam_a) / (rho_a - rho_b)
    return zero if zero <= lam_b + 2.0 * max(increment, lam_b - lam_a) * (1.0 + 1e-12) else None


def load_steps(attempt, state, steps: int, max_halvings: int, max_iter: int, case: int) -> tuple:
    """The load-stepping loop shared by the plane and the space solver: (last converged state,
    step reports, status, message).

    ``attempt(state, target)`` -> (new state or None, residuals, why) runs Newton from a
    converged state (``.lam``, ``.pivots``) to the load factor ``target``; ``why`` is
    "indefinite", "jumped" or "singular" for a try that ended on a tangent that is not
    positive definite or on another branch.  The status is "limit point" where such a try
    happened since the path last ran freely, or where the converged states' stiffness trend
    brackets a limit inside the failed increment (:func:`limit_ahead`); "not converged" otherwise.
    """
    full = 1.0 / steps
    smallest = full / 2**max_halvings * (1.0 + 1e-9)
    increment, halvings, reports, indefinite = full, 0, [], False
    first = state
    history = [(float(state.lam), 1.0)]
    first_try = increment
    status, message = "converged", ""
    while state.lam < 1.0:
        target = 1.0 if state.lam + increment > 1.0 - 1e-12 else state.lam + increment
        if halvings == 0:
            first_try = target - state.lam
        new, residuals, why = attempt(state, target)
        if new is not None:
            reports.append(StepReport(target, tuple(residuals), halvings))
            if halvings == 0:
                indefinite = False       # a verdict holds until the path runs freely again
                if len(residuals) - 1 <= max_iter // 4:
                    increment = min(full, 2.0 * increment)
            state, halvings = new, 0
            history.append((float(state.lam), stiffness_trend(state, first)))
            continue
        halvings += 1
        indefinite = indefinite or why in ("indefinite", "jumped", "singular")
        if increment <= smallest:
            ahead = None if indefinite else limit_ahead(history, first_try)
            if indefinite:
                status = "limit point"
                message = (f"solve_nonlinear: load case {case}: the tangent stiffness loses positive definiteness "
                           f"between load factors {state.lam:.6g} and {target:.6g} (a limit point or a bifurcation: "
                           "the frame buckles or snaps there; load control cannot pass it)")
            elif ahead is not None:
                status = "limit point"
                (lam_a, rho_a), (lam_b, rho_b) = history[-2], history[-1]
                message = (f"solve_nonlinear: load case {case}: Newton stalls beyond load factor {state.lam:.6g}, "
                           f"and the tangent's smallest LDL^T pivot (over its unloaded value), falling from {rho_a:.3g} at {lam_a:.6g} to "
                           f"{rho_b:.3g} at {lam_b:.6g}, extrapolates to zero at {ahead:.6g}, within an "
                           f"increment of it (the one that failed went to {state.lam + first_try:.6g}): a limit point lies there (load control "
                           f"cannot pass it; last failure: {why})")
            else:
                status = "not converged"
                message = (f"solve_nonlinear: load case {case}: the increment to load factor {target:.6g} failed "
                           f"at 2^-{max_halvings} of its size from {state.lam:.6g}: {why}")
            break
        increment *= 0.5
    if status == "converged":
        message = f"converged in {len(reports)} increments, {sum(r.iterations for r in reports)} Newton solves"
    return state, reports, status, message
