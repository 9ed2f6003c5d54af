"""The VTK writer and the load cases of a machine's FE solutions, by its DOF count: a planar
machine's plane frame (:mod:`fem.vtk`; unit fy, fz, mx at P, then the wrench) or a spatial
machine's space frame (:mod:`fem.space.vtk`: members with their section orientation; unit fx ..
mz at P, then the wrench).  The one place the files of ``--out`` ask which frame they write."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from compare.casefiles.axes import dof_count


@dataclass(frozen=True)
class FrameVtk:
    """How to write one load case of a machine's FE solution.

    Attributes
    ----------
    n_dof : int
        The platform's DOF (2, 3 or 6): the first ``n_dof`` load cases are the unit wrenches.
    write_vtu : callable
        ``write_vtu(path, solution, case=k, field_data=...) -> Path`` of the frame's writer.
    load_cases : tuple of str
        The solution's load cases in order, the wrench last ("unit_fy", ..., "wrench").
    """

    n_dof: int
    write_vtu: Callable
    load_cases: tuple[str, ...]

    @property
    def wrench(self) -> int:
        """The index of the wrench's load case."""
        return self.load_cases.index("wrench")

    @property
    def unit_cases(self) -> tuple[str, ...]:
        """The unit load cases of the platform's DOF ("unit_fy", "unit_fz" for a point platform)."""
        return self.load_cases[:self.n_dof]


def frame_vtk(n_dof: int) -> FrameVtk:
    """The writer of a machine with ``n_dof`` DOF (``machine_of(case).n_dof``)."""
    if dof_count(n_dof) == 6:
        from fem.space.vtk import write_vtu

        from compare.models.spatial_fem import LOAD_CASES
    else:
        from fem.vtk import write_vtu

        from compare.models.paper_fem import LOAD_CASES
    return FrameVtk(n_dof, write_vtu, tuple(LOAD_CASES))
