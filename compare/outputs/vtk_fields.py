"""The field data every VTK file of a case carries (the case, its file, the wrench, the units)."""
from __future__ import annotations

UNITS = "SI: displacement m, rotation rad, N and V in N, M in N m, spring_force N (N m rotational), sigma_max Pa, energy J"


def case_fields(case, extra: dict | None = None) -> dict:
    """The field data every VTK file of a case carries (fem.vtk.write_mesh): the case's name and
    file, the wrench and the units, then ``extra`` (the file's own: its load case, pose, mode)."""
    W = case.wrench
    fields = {"case": case.name, "case_file": case.path.name if case.path else "", "wrench": [float(v) for v in W],
              "units": UNITS}
    return {key: value for key, value in {**fields, **(extra or {})}.items() if value != ""}


def wrench_fields(case, extra: dict | None = None) -> dict:
    """Field data of a .vtu under the case's wrench: :func:`case_fields` with the load case."""
    W = case.wrench
    moment = f", mx = {W[2]:g} N m" if len(W) > 2 else ""  # a point platform's wrench has none
    return case_fields(case, {"load_case": f"wrench fy = {W[0]:g} N, fz = {W[1]:g} N{moment} at P",
                              **(extra or {})})
