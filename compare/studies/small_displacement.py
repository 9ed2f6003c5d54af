"""Where the linear (small-displacement) models stop meaning anything: a pose whose deflection
under the wrench is large against the machine, or whose platform turns by more than a small angle.

Both models are linear: equilibrium is written in the undeformed configuration and rotations
are taken as small (sin t = t, cos t = 1).  The relative error this makes is of the order of
the displacement over the machine's size and of the rotation in radians, so the defaults hold it
near one per cent:

- translation of P, |(dy, dz)| (in space |(dx, dy, dz)|) <= :data:`LIMIT_FRACTION` (1 %) of the characteristic length L
  (the platform size the differences already use, :func:`compare.models.machine.length_scale`): the
  moment arms of the wrench and of the leg forces change by about that fraction;
- rotation, |dphi| (in space the small rotation's angle |(rx, ry, rz)|) <= :data:`LIMIT_DEG`
  (1 deg = 0.0175 rad): the attachment points move by
  about 1.7 % of their distance from P, and the small-angle error sin t / t - 1 is 5e-5.

A pose beyond either limit is still computed (the linear answer is exact for the linear
model) but flagged: in the report (a line), in the JSON (``small_displacement``), in the
per-point CSV (``small_displacement_ok``: 1, 0, empty where the pose is invalid) and on the
workspace maps (a marked region).  Typically it is a pose near a parallel singularity.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

LIMIT_FRACTION = 0.01
"""Largest |(dy, dz)| of P, as a fraction of the characteristic length L."""
LIMIT_DEG = 1.0
"""Largest |dphi| (deg)."""


def beyond(displacement: NDArray, length: float) -> NDArray[np.bool_]:
    """(n,) True where (dy, dz, dphi) rows of ``displacement`` (n, 3) (m, m, rad) leave
    small-displacement theory: |(dy, dz)| > LIMIT_FRACTION * ``length`` (m) or |dphi| > LIMIT_DEG.
    Rows (dy, dz) of a point platform (n, 2) have no rotation to judge.

    >>> beyond(np.array([[1e-3, 0, 0], [3e-3, 0, 0], [0, 0, 0.02]]), 0.2).tolist()  # 2 mm, 1.15 deg
    [False, True, True]
    """
    d = np.atleast_2d(np.asarray(displacement, dtype=float))
    move, turn = _translation(d), _rotation(d)
    with np.errstate(invalid="ignore"):
        return (move > LIMIT_FRACTION * length) | (turn > math.radians(LIMIT_DEG))


def _translation(d: NDArray) -> NDArray:
    """(n,) |translation of P| of deflection rows (n, 2 | 3 | 6), m."""
    from compare.casefiles.axes import TRANSLATIONS

    return np.sqrt(np.sum(d[:, list(TRANSLATIONS[d.shape[1]])] ** 2, axis=1))


def _rotation(d: NDArray) -> NDArray:
    """(n,) the platform's small rotation angle of deflection rows (|dphi|; |(rx, ry, rz)| in
    space; 0 for a point platform), rad."""
    from compare.casefiles.axes import ROTATIONS

    turns = list(ROTATIONS[d.shape[1]])
    return np.sqrt(np.sum(d[:, turns] ** 2, axis=1)) if turns else np.zeros(len(d))


def limits(length: float, n_dof: int = 3) -> dict[str, Any]:
    """The stated limits: fraction, angle (deg), L and the translation limit (m); for a spatial
    machine (``n_dof`` 6) also what they measure (``measures``: the norms of (dx, dy, dz) and of
    the small rotation (rx, ry, rz))."""
    out: dict[str, Any] = {"limit_fraction": LIMIT_FRACTION, "limit_deg": LIMIT_DEG, "length_m": float(length),
                           "limit_m": LIMIT_FRACTION * float(length)}
    if n_dof == 6:
        out["measures"] = ["|(dx, dy, dz)|", "|(rx, ry, rz)|"]
    return out


def pose_entry(displacements: dict[str, NDArray], length: float) -> dict[str, Any]:
    """The ``small_displacement`` key of a pose report: ``ok`` when every model's (3,)
    displacement is within both limits, the limits, and each model's translation and rotation
    (0 for a point platform's (2,) displacement)."""
    rows = {name: np.asarray(d, dtype=float).reshape(1, -1) for name, d in displacements.items()}
    flags = [bool(beyond(d, length)[0]) for d in rows.values()]
    return {"ok": not any(flags), **limits(length, next(iter(rows.values())).shape[1]),
            "translation_m": {name: float(_translation(d)[0]) for name, d in rows.items()},
            "rotation_deg": {name: float(math.degrees(_rotation(d)[0])) for name, d in rows.items()}}


def sweep_flags(result) -> NDArray[np.float64]:
    """(n,) per point of a :class:`compare.studies.sweep.SweepResult`: 1.0 within both limits (every
    model), 0.0 beyond, NaN where the pose is invalid."""
    from compare.models.machine import machine_of

    length = machine_of(result.case).length_scale
    out = beyond(result.analytic.displacement, length)
    if result.fem is not None:
        out = out | beyond(result.fem.displacement, length)
    return result.full((~out).astype(float))


def study_entry(result, flags: NDArray | None = None) -> dict[str, Any]:
    """The ``small_displacement`` key of a trajectory or workspace summary: ``ok`` when no valid
    point is beyond, the limits, ``beyond`` (count) and ``beyond_points`` (the first 20 indices)."""
    from compare.models.machine import machine_of

    flags = sweep_flags(result) if flags is None else flags
    bad = np.flatnonzero(flags == 0.0)
    machine = machine_of(result.case)
    return {"ok": bad.size == 0, **limits(machine.length_scale, machine.n_dof), "beyond": int(bad.size),
            "beyond_points": bad[:20].tolist()}


def line(entry: dict[str, Any], valid: int | None = None) -> str | None:
    """The report's sentence for an entry beyond the limits (None when it is ok)."""
    if entry["ok"]:
        return None
    move, turn_name = entry.get("measures", ("|(dy, dz)|", "|dphi|"))
    rule = (f"{move} > {100 * entry['limit_fraction']:g} % of L = {entry['length_m']:.4g} m "
            f"({entry['limit_m']:.3g} m) or {turn_name} > {entry['limit_deg']:g} deg")
    if valid is None:  # one pose
        worst = max(entry["translation_m"].values())
        turn = max(entry["rotation_deg"].values())
        return (f"Beyond small-displacement theory: {move} up to {worst:.3g} m, {turn_name} up to {turn:.4g} deg "
                f"({rule}): the linear models do not hold here -- a linear answer only, typically near a "
                "singularity.")
    return (f"{entry['beyond']} of {valid} valid points are beyond small-displacement theory ({rule}): their "
            "numbers are a linear answer only (CSV column small_displacement_ok = 0).")
