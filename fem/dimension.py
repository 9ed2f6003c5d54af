"""What the shared algorithms of geometric stiffness -- linearized buckling
(:mod:`fem.buckling`) and the second-order solve (:mod:`fem.second_order`) -- need of one
solver: its DOF names, its linear solve, its element matrices and its axial forces.  The plane
solver's is :func:`plane`; the space solver's :func:`fem.space.buckling.space`."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class Dimension:
    """The pieces of one solver (plane or space) the shared algorithms call.

    Attributes
    ----------
    names : tuple of str          the DOF names of a node
    check : callable(model)       the model's type check (a ModelError otherwise)
    solve : callable(model, loads, check) -> solution      the linear solve
    stiffness : callable(model) -> (K, beams, links)       the elastic stiffness
    balanced : callable(model) -> sparse                   the balanced stiffness of the verdicts
    equations : callable(model, linear) -> (equations, owners)   the constraint equations the
        linear solve eliminated
    axial_forces : callable(solution, case) -> (N (m,), N_links (n,))
    geometric_matrix : callable(model, beams, N, N_links) -> (K_G, K_G local)
    chords : callable(model) -> list of (link, i, j)       the links with a geometric stiffness
    """

    names: tuple[str, ...]
    check: Callable
    solve: Callable
    stiffness: Callable
    balanced: Callable
    equations: Callable
    axial_forces: Callable
    geometric_matrix: Callable
    chords: Callable


def plane() -> Dimension:
    """The plane solver's :class:`Dimension` (imported on first use)."""
    from .assembly import balanced_stiffness_matrix, stiffness_matrix
    from .checks import frame_model
    from .constraints import model_equations
    from .dofs import DOF_NAMES
    from .geometric import axial_forces, chords, geometric_matrix
    from .solve import hinge_nodes, solve

    return Dimension(names=DOF_NAMES, check=frame_model, solve=solve, stiffness=stiffness_matrix,
                     balanced=balanced_stiffness_matrix,
                     equations=lambda model, linear: model_equations(model, hinge_nodes(model, linear.loads)),
                     axial_forces=axial_forces, geometric_matrix=geometric_matrix, chords=chords)
