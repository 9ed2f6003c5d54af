"""The names of a machine's coordinates by its DOF count: the pose, the wrench at P and the
deflection of P -- 2 (a point platform: y, z), 3 (a planar platform: y, z, phi) or 6 (a spatial
platform: x, y, z, rx, ry, rz) -- and which of them are translations and which rotations.  One
table, so that a report, a figure or a CSV never trims six names to three.  A spatial machine of
lower mobility (3-PRS, Delta, Tricept) sets three pose coordinates, by its kind, and keeps the six
wrench and deflection components.

>>> POSE_NAMES[6], WRENCH_NAMES[3], DEFLECTION_NAMES[2]
(('x', 'y', 'z', 'rx', 'ry', 'rz'), ('fy', 'fz', 'mx'), ('dy', 'dz'))
>>> TRANSLATIONS[6], ROTATIONS[3]
((0, 1, 2), (2,))
>>> MOBILITY_POSE_NAMES["3-PRS"], MOBILITY_DEPENDENT_NAMES["3-PRS"]
(('z', 'rx', 'ry'), ('x', 'y', 'rz'))
"""
from __future__ import annotations

POSE_NAMES = {2: ("y", "z"), 3: ("y", "z", "phi"), 6: ("x", "y", "z", "rx", "ry", "rz")}
"""Pose coordinates (m, rad) of P and the platform's orientation."""
WRENCH_NAMES = {2: ("fy", "fz"), 3: ("fy", "fz", "mx"), 6: ("fx", "fy", "fz", "mx", "my", "mz")}
"""The wrench at P (N, N m), in ground axes."""
DEFLECTION_NAMES = {2: ("dy", "dz"), 3: ("dy", "dz", "dphi"), 6: ("dx", "dy", "dz", "rx", "ry", "rz")}
"""The deflection of P (m) and the platform's small rotation (rad) about the ground axes."""
TRANSLATIONS = {2: (0, 1), 3: (0, 1), 6: (0, 1, 2)}
MOBILITY_POSE_NAMES = {"3-PRS": ("z", "rx", "ry"), "Delta": ("x", "y", "z"), "Tricept": ("x", "y", "z")}
"""A spatial machine of lower mobility's pose coordinates: the independent ones its case sets (m,
rad), by machine kind.  Its wrench and deflection keep the six components of WRENCH_NAMES[6] and
DEFLECTION_NAMES[6] (the constrained directions are loaded and deflect too)."""
MOBILITY_DEPENDENT_NAMES = {"3-PRS": ("x", "y", "rz"), "Delta": ("rx", "ry", "rz"), "Tricept": ("rx", "ry", "rz")}
"""The pose coordinates its legs set (solved, reported): POSE_NAMES[6] less the independent ones."""
ROTATIONS = {2: (), 3: (2,), 6: (3, 4, 5)}


def dof_count(n: int) -> int:
    """``n`` checked to be a DOF count the tool knows (2, 3, 6)."""
    if n not in POSE_NAMES:
        raise ValueError(f"a machine has 2, 3 or 6 DOF, got {n}")
    return n
