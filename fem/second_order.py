"""The second-order static solve: (K + K_G(N)) u = f with N the axial forces of u itself.

K_G is :func:`fem.buckling.geometric_stiffness`'s: the members' and chord springs' from their
axial forces and, by default, the rigid links' from their link forces (the multipliers of the
same solve; ``rigid_links=False`` leaves them out).  The linear solve gives u_0 and its forces
N_0; then u_(k+1) solves (K + K_G(N(u_k))) u = f on the constrained system, until the axial
forces (the links' among them) stop changing (max |N_(k+1) - N_k| at most
``tol`` of the largest |N|, or -- the rounding floor -- when the change, already below
:data:`FLOOR` of the largest |N|, stops falling: a contracting fixed point shrinks its change
every iteration, so a change that no longer shrinks at that level is the solve's own rounding,
and iterating on cannot lower it).  This is the elastic second-order analysis "with P-Delta and
P-delta" of AISC 360 Chapter C (the member's own curvature is in K_G's consistent
interpolation, so a member needs a few elements: the error falls as h^4), and what Frame3DD
computes with "geometric stiffness on" (it iterates the same fixed point, stopping on the
equilibrium error ||f - K(u) u|| / ||f|| instead).  Small displacements: the geometry is not
updated, so it is exact only while the rotations stay small (the co-rotational solve is not this).

Each load case is solved on its own K + K_G (its own axial forces).  A case whose K + K_G is not
positive definite is at or beyond its buckling load: refused by name (:class:`fem.SolveError`),
never solved into the reversed branch.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from .errors import SolveError

TOL = 1.0e-12
"""Default relative change of the axial forces at which the iteration stops."""
FLOOR = 1.0e-9
"""Relative change of the axial forces below which one that no longer falls is the rounding floor
(converged): the floor of a stiff frame (a condition number ~1e7) lies near 1e-11, above the
default ``tol``, where the iteration would otherwise run to :data:`MAX_ITERATIONS` and be refused."""
MAX_ITERATIONS = 100
"""Iterations after which a case that has not converged is refused (:class:`fem.SolveError`)."""


def second_order(model, linear, K, equations: list, owners: list[str], axial_of, geometric_of,
                 names: tuple[str, ...], balanced, tol: float = TOL, max_iter: int = MAX_ITERATIONS):
    """The second-order solution of every load case of ``linear`` (a solution of ``model``), for
    the plane and the space solver alike.

    Parameters
    ----------
    linear : Solution or SpaceSolution     the linear solve (its loads, element arrays, span loads)
    K : (n_dof, n_dof) sparse              the elastic stiffness
    axial_of : callable (solution, case) -> tuple of arrays, the forces whose change stops the
        iteration (N (m,), N_springs (n,), ...)
    geometric_of : callable (solution, case) -> (K_G (n_dof, n_dof) sparse, K_G local (m, p, p)),
        the solution an iterate (its u and multipliers)
    names, balanced : the DOF names and balanced stiffness (:func:`fem.solve.constrained_solve`)

    Returns
    -------
    The solution of ``linear``'s kind with the second-order u, multipliers and residuals, its
    ``geometric`` (n_cases, m, p, p) the local K_G of each case (in its end forces) and
    ``iterations`` (n_cases,) the solves each case took; ``reduced`` is the reduced K + K_G of a
    single load case (its tangent stiffness at the loaded state, for ``condensed_stiffness``),
    None with several.

    Raises
    ------
    SolveError
        A load case at or beyond its buckling load, or one that does not converge.
    """
    from .solve import RESIDUAL_TOL, constrained_solve
    from .stability import PIVOT_TOL, sparse_factor

    F = linear.loads
    n_cases = F.shape[1]
    U = np.zeros((n_cases,) + linear.u.shape[1:])
    lam = np.zeros_like(linear.multipliers)
    residual = np.zeros(n_cases)
    iterations = np.zeros(n_cases, dtype=int)
    local = []
    reduced = None
    for c in range(n_cases):
        state = linear
        N = np.concatenate(axial_of(state, c))
        previous = np.inf
        for k in range(1, max_iter + 1):
            K_G, K_G_local = geometric_of(state, c)
            u, _, lam_c, _, res, Kr, _ = constrained_solve(model, K + K_G, F[:, [c]], equations, owners, False, names,
                                                           balanced)
            _, ratio = sparse_factor(Kr)
            if Kr.shape[0] and not ratio.min() >= PIVOT_TOL:
                raise SolveError(f"second-order solve: load case {c} is at or beyond a buckling load (K + K_G is not "
                                 f"positive definite under the axial forces of iteration {k}): buckling(load_case="
                                 f"{c}) gives the factor of its linear forces (the forces that grow with the "
                                 "deflection can reach the limit below it); reduce the loads")
            if res.max() > RESIDUAL_TOL:
                raise SolveError(f"second-order solve: load case {c}: backward error {res.max():.3g} > {RESIDUAL_TOL:g}")
            u_c = np.broadcast_to(u.T.reshape(1, *linear.u.shape[1:]), linear.u.shape)
            lam_all = np.broadcast_to(lam_c[:, 0], linear.multipliers.shape)
            state = replace(linear, u=np.ascontiguousarray(u_c), multipliers=np.ascontiguousarray(lam_all))
            N_new = np.concatenate(axial_of(state, c))
            change = float(np.max(np.abs(N_new - N))) if N.size else 0.0
            N = N_new
            size = max(float(np.max(np.abs(N))) if N.size else 0.0, np.finfo(float).tiny)
            if change <= tol * size or (change <= FLOOR * size and change >= previous):
                break
            previous = change
        else:
            raise SolveError(f"second-order solve: load case {c} did not converge in {max_iter} iterations (last "
                             f"change of the axial forces {change:.3g} N): it is close to its buckling load")
        U[c], lam[c], residual[c], iterations[c] = u.T.reshape(linear.u.shape[1:]), lam_c[:, 0], res[0], k
        local.append(K_G_local)
        reduced = Kr if c == 0 else reduced
    return replace(linear, u=U, multipliers=lam, residual=residual, reduced=reduced if n_cases == 1 else None,
                   geometric=np.stack(local), iterations=iterations)


def second_order_solve(model, loads: NDArray | None, tol: float | None, dim, max_iter: int = MAX_ITERATIONS,
                       rigid_links: bool = True):
    """The second-order solve of ``model`` (the module docstring), plane or space (``dim``: its
    :class:`fem.dimension.Dimension`): a solution of the model's kind whose end forces include
    K_G u.  ``rigid_links`` (default True): the rigid links' geometric stiffness in K_G (False:
    the members' and springs' alone, the solve before it had them)."""
    from .buckling import geometric_stiffness
    from .geometric import rigid_link_forces

    dim.check(model)
    tol = check_tol(tol)
    linear = dim.solve(model, loads, True)
    K, _, _ = dim.stiffness(model)
    equations, owners = dim.equations(model, linear)

    def forces(state, case):
        out = dim.axial_forces(state, case)
        return out + (rigid_link_forces(model, state, case)[0].ravel(),) if rigid_links else out

    return second_order(model, linear, K, equations, owners, forces,
                        lambda state, case: geometric_stiffness(model, state, case, dim, rigid_links), dim.names,
                        dim.balanced, tol, max_iter)


def check_tol(tol, what: str = "solve", default: float = TOL) -> float:
    """``tol`` (None: ``default``) as a float in (0, 1), or a ModelError naming it (as an option
    of ``what``: the second-order solve's, or ``solve_nonlinear``'s)."""
    from .errors import ModelError

    if tol is None:
        return default
    try:
        value = float(tol)
    except (TypeError, ValueError):
        raise ModelError(f"{what}: tol must be a number in (0, 1), got {str(tol)[:40]!r}") from None
    if not 0.0 < value < 1.0:
        raise ModelError(f"{what}: tol must be a number in (0, 1), got {value!r}")
    return value
