"""A 2D Euler-Bernoulli frame finite-element solver (plane y-z, 3 DOF per node), and its 3D
counterpart :mod:`fem.space` (:class:`SpaceFrameModel`, :class:`SpaceSection`, 6 DOF per node).

Exact tapered beam elements (force method), linear springs, supports and exact multi-point
constraints (rigid link, revolute, prismatic, general MPC) by master-slave elimination, sparse
assembly and solve, reactions, joint forces, end forces, energies, stresses and VTK export; the
geometric stiffness of the axial forces (:mod:`fem.geometric`), linearized buckling
(:mod:`fem.buckling`, ``FrameModel.buckling``) and the second-order solve
(:mod:`fem.second_order`, ``FrameModel.solve(geometric=True)``), plane and space; the plane
frame's co-rotational large-displacement solve (:mod:`fem.nonlinear`,
``FrameModel.solve_nonlinear``).
"""
from .dofs import DOF_NAMES, dof_index
from .errors import IllConditionedError, MechanismError, ModelError, SolveError
from .model import FrameModel
from .sections import Section
from .solve import Solution, solve

__all__ = ["DOF_NAMES", "FrameModel", "IllConditionedError", "MechanismError", "ModelError", "Section", "Solution", "SolveError",
           "SpaceFrameModel", "SpaceSection",
           "dof_index", "solve"]


def __getattr__(name: str):
    """``fem.SpaceFrameModel`` and ``fem.SpaceSection`` import :mod:`fem.space` on first use, so
    the plane solver's users do not pay for it."""
    if name in ("SpaceFrameModel", "SpaceSection"):
        from . import space

        return getattr(space, name)
    raise AttributeError(f"module 'fem' has no attribute {name!r}")
