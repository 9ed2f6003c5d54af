"""The space solver's :class:`fem.dimension.Dimension`: linearized buckling and the second-order
solve are the plane solver's algorithms (:mod:`fem.buckling`, :mod:`fem.second_order`) with the
space element's geometric stiffness (:mod:`fem.space.geometric`)."""
from __future__ import annotations

from ..dimension import Dimension


def space() -> Dimension:
    """The space solver's :class:`fem.dimension.Dimension` (imported on first use)."""
    from ..checks import space_frame_model
    from ..constraints import model_equations
    from .assembly import balanced_stiffness_matrix, stiffness_matrix
    from .dofs import DOF_NAMES
    from .geometric import axial_forces, chords, geometric_matrix
    from .solution import solve

    return Dimension(names=DOF_NAMES, check=space_frame_model, solve=solve, stiffness=stiffness_matrix,
                     balanced=balanced_stiffness_matrix, equations=lambda model, linear: model_equations(model),
                     axial_forces=axial_forces, geometric_matrix=geometric_matrix, chords=chords)
