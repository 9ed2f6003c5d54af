"""The field data every VTK file of a case carries (the case, its file, the wrench, the units)."""
from __future__ import annotations

from compare.casefiles.axes import POSE_NAMES, WRENCH_NAMES

UNITS = "SI: displacement m, rotation rad, N and V in N, M in N m, spring_force N (N m rotational), sigma_max Pa, energy J"
SPACE_UNITS = ("SI: displacement m, rotation rad (rx, ry, rz: small rotations about the ground axes), N, Vy, Vz in N, "
               "T, My, Mz in N m (member axes local_y, local_z), spring_force N (N m rotational), sigma_max Pa, "
               "energy J")
"""The units of a space frame's files (:mod:`fem.space.vtk`: torsion T and two bending planes)."""


def units(n_dof: int) -> str:
    """The units line of a machine of ``n_dof`` DOF (2, 3: the plane writer's; 6: the space one's)."""
    return SPACE_UNITS if n_dof == 6 else UNITS


def pose_key(n_dof: int) -> str:
    """The field-data key of the pose: pose_y_z, pose_y_z_phi, pose_x_y_z_rx_ry_rz (m, rad)."""
    return "pose_" + "_".join(POSE_NAMES[n_dof])


def case_fields(case, extra: dict | None = None) -> dict:
    """The field data every VTK file of a case carries (fem.vtk.write_mesh): the case's name and
    file, the wrench and the units, then ``extra`` (the file's own: its load case, pose, mode)."""
    W = case.wrench
    fields = {"case": case.name, "case_file": case.path.name if case.path else "", "wrench": [float(v) for v in W],
              "units": units(len(W))}
    return {key: value for key, value in {**fields, **(extra or {})}.items() if value != ""}


def wrench_text(W) -> str:
    """'fy = 0 N, fz = -100 N, mx = 0 N m' -- the wrench's components by the axes table.

    >>> wrench_text([0.0, -100.0])
    'fy = 0 N, fz = -100 N'
    """
    names = WRENCH_NAMES[len(W)]
    return ", ".join(f"{name} = {w:g} {'N' if name[0] == 'f' else 'N m'}" for name, w in zip(names, W))


def wrench_fields(case, extra: dict | None = None) -> dict:
    """Field data of a .vtu under the case's wrench: :func:`case_fields` with the load case."""
    return case_fields(case, {"load_case": f"wrench {wrench_text(case.wrench)} at P", **(extra or {})})


def unit_load_text(name: str) -> str:
    """The load case ``unit_fy`` ... ``unit_mz`` in words.

    >>> unit_load_text("unit_fy"), unit_load_text("unit_mz")
    ('unit force f_y = 1 N at P', 'unit moment m_z = 1 N m at P')
    """
    component = name.removeprefix("unit_")
    force = component[0] == "f"
    return f"unit {'force' if force else 'moment'} {component[0]}_{component[1:]} = 1 {'N' if force else 'N m'} at P"
