"""Values of a study's keys, checked: coordinates within reach of the machine, angles within ten
turns (``*_deg`` keys in degrees, the others in rad), grid axes from their written ends.  Shared by
the planar keys (:mod:`compare.casefiles.case`) and the spatial ones
(:mod:`compare.casefiles.spatial_study`)."""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.errors import CaseError
from compare.casefiles.schema import REQUIRED, Section

FAR = 1.0e4
"""Poses beyond this many machine sizes from the origin are refused (docs/case-files.md, "What the tool refuses")."""


ANGLE_MAX_DEG = 3600.0
"""Largest |angle| a case key gives (ten turns): beyond it an angle is a unit mistake or garbage,
and the angles sampled from it (start_deg + 360 k / n) lose their digits."""


def within(value: float, bound: float, path: str, unit: str, why: str) -> float:
    """``value`` if |value| <= ``bound``, else a :class:`CaseError` naming ``path`` and the bound."""
    if not abs(value) <= bound:
        raise CaseError(f"{path}: {value:g} {unit} is beyond +-{bound:g} {unit} ({why})", path)
    return value


def angle(section: Section, key: str, default: Any = REQUIRED) -> float:
    """An angle key, rad (``*_deg`` keys in degrees), within +-:data:`ANGLE_MAX_DEG`."""
    deg = key.endswith("_deg")
    bound = ANGLE_MAX_DEG if deg else float(np.radians(ANGLE_MAX_DEG))
    value = within(section.number(key, default), bound, section.key_path(key), "deg" if deg else "rad",
                    "ten turns: an angle beyond is a unit mistake")
    return float(np.radians(value)) if deg else value


def length(value: float, reach: float, path: str) -> float:
    """A coordinate or length of a study, m, within ``reach`` (:data:`FAR` machine sizes)."""
    return within(value, reach, path, "m", f"{FAR:.0e} machine sizes: double precision loses the geometry's digits "
                   "there; move the origin nearer the machine")


def either_angle(section: Section, name: str, default: Any = REQUIRED) -> float:
    """The angle ``name`` (rad) or ``name_deg`` (deg) of a section, in rad; ``default`` where
    neither is given (REQUIRED: ``name_deg`` is missing)."""
    if section.has(name) and section.has(f"{name}_deg"):
        raise CaseError(f"{section.path}: give {name} (rad) or {name}_deg, not both", section.key_path(name))
    if default is not REQUIRED and not section.has(name) and not section.has(f"{name}_deg"):
        return default
    return angle(section, name if section.has(name) else f"{name}_deg")


def grid_axis(start: float, stop: float, n: int) -> NDArray[np.float64]:
    """n points from start to stop, each the double nearest the exact decimal value
    start + k (stop - start) / (n - 1) of the ends as written (decimal arithmetic: -0.55, not
    -0.5499999999999999).

    >>> grid_axis(-0.6, 0.6, 49)[1:3].tolist()
    [-0.575, -0.55]
    """
    from decimal import Decimal

    a, b = Decimal(repr(float(start))), Decimal(repr(float(stop)))
    step = (b - a) / (n - 1)
    return np.array([float(a + step * k) for k in range(n - 1)] + [float(b)])


def listed_poses(traj: Section, limits, each: str, read) -> tuple[NDArray[np.float64], NDArray[np.float64], str, str]:
    """(poses (n, k), parameter (n,) the point index, its label, a line saying what they are) of
    a trajectory's ``poses`` list, each read by ``read(section)`` (k values) and closed; ``each``
    says what an item holds, in the message refusing an empty or non-list value."""
    items, key = traj.raw("poses"), traj.key_path("poses")
    if not isinstance(items, list) or not items:
        raise CaseError(f"{key}: must be a non-empty list of {each}", key)
    limits.refuse("points", len(items), "the number of poses", key)
    rows = []
    for i, item in enumerate(items):
        pose = Section(item, f"{key}[{i}]")
        rows.append(read(pose))
        pose.close()
    return np.array(rows), np.arange(len(rows), dtype=float), "point", f"{len(rows)} poses listed in the case"
