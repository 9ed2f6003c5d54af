"""Linearized buckling and the second-order solve of a space frame: the plane solver's
algorithms (:mod:`fem.buckling`, :mod:`fem.second_order`) with the space element's geometric
stiffness (:mod:`fem.space.geometric`)."""
from __future__ import annotations

from numpy.typing import NDArray

from ..buckling import BucklingSolution, buckle, check_case, check_compression
from ..checks import space_frame_model, whole
from ..constraints import model_equations
from ..second_order import MAX_ITERATIONS, check_tol, second_order
from .assembly import balanced_stiffness_matrix, stiffness_matrix
from .dofs import DOF_NAMES
from .geometric import axial_forces, chords, geometric_matrix


def buckling(model, n_modes: int = 6, load_case: int = 0) -> BucklingSolution:
    """The lowest ``n_modes`` buckling load factors and mode shapes of a space model under load
    case ``load_case`` (as :func:`fem.buckling.plane_buckling`; shapes (k, n_nodes, 6)).

    Raises
    ------
    MechanismError
        The model is a mechanism.
    ModelError
        The load case does not exist, or compresses nothing that can buckle.
    """
    from .solution import solve

    space_frame_model(model)
    n_modes = whole(n_modes, "n_modes", minimum=1)
    case = check_case(load_case, model.n_cases())
    linear = solve(model)
    N, N_links = axial_forces(linear, case)
    check_compression(N, N_links[[k for k, *_ in chords(model)]], case)
    K_G, _ = geometric_matrix(model, linear.beams, N, N_links)
    K, _, _ = stiffness_matrix(model)
    equations, owners = model_equations(model)
    factors, U, note = buckle(model, K, K_G, equations, owners, n_modes, DOF_NAMES, case)
    return BucklingSolution(model=model, load_case=case, load_factors=factors,
                            shapes=U.T.reshape(len(factors), model.n_nodes, 6), axial_forces=N, linear=linear,
                            requested=n_modes, note=note)


def second_order_solve(model, loads: NDArray | None = None, tol: float | None = None,
                       max_iter: int = MAX_ITERATIONS):
    """The second-order solve of a space model (:mod:`fem.second_order`): a
    :class:`fem.space.SpaceSolution` whose end forces include K_G u."""
    from .solution import solve

    linear = solve(model, loads)
    K, _, _ = stiffness_matrix(model)
    equations, owners = model_equations(model)
    return second_order(model, linear, K, equations, owners, axial_forces,
                        lambda N, N_links: geometric_matrix(model, linear.beams, N, N_links), DOF_NAMES,
                        balanced_stiffness_matrix, check_tol(tol), max_iter)

