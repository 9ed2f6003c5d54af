"""The largest regular workspace of a spatial machine, analytic model: of a slice of two position
coordinates (the largest circle and square, :mod:`compare.studies.regular_workspace`) and of a
3D grid of positions at one orientation (the largest sphere and cube,
:mod:`compare.studies.regular_workspace3d`).  Valid is what a pose of the planar study is
(:data:`compare.studies.indices.LIMITS`): reachable, away from serial singularities by the
spec's margin, cond(A) within the tool's limit and the spec's, the certified worst-case
deflection and rotation within the spec's limits; a singular surface (det(A) = 0) is found by
the side of every sample."""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import POSE_NAMES, ROTATIONS, TRANSLATIONS
from compare.casefiles.case import Case
from compare.studies.indices import LIMITS, pose_verdict


def _poses(base: NDArray, axes: tuple[int, ...], points: NDArray) -> NDArray:
    """(m, 6) poses: ``base`` with the coordinates ``axes`` set to the columns of ``points``."""
    poses = np.tile(np.asarray(base, dtype=float), (len(points), 1))
    poses[:, list(axes)] = points
    return poses


def _predicate(case: Case, base: NDArray, axes: tuple[int, ...]):
    def verdict(points: NDArray):
        return pose_verdict(case, _poses(base, axes, np.asarray(points, dtype=float)), "analytic")
    return verdict


def _grid_points(values: tuple[NDArray, ...]) -> NDArray:
    return np.stack(np.meshgrid(*values, indexing="ij"), axis=-1).reshape(-1, len(values))


def slice_regular_workspace(case: Case, axes: tuple[int, int], values: tuple[NDArray, NDArray],
                            base: NDArray, tolerance: float | None = None) -> dict[str, Any]:
    """JSON ``regular_workspace`` of a slice over two of x, y, z (``axes``: their indices in the
    pose (x, y, z, rx, ry, rz), ``values`` their grid axes, m) with the other coordinates of
    ``base`` (6,) fixed: the largest circle and square (centre, size, grid estimate, the limit
    just beyond) and the resolution (``tolerance``: of the sizes, m; default the grid step / 64).
    A slice over a rotation is refused (a circle would mix m and rad)."""
    from compare.studies.regular_workspace import largest_regions

    rotations = [POSE_NAMES[6][a] for a in axes if a in ROTATIONS[6]]
    if rotations or len(set(axes)) != 2:
        raise ValueError(f"the regular workspace of a slice needs two of x, y, z, got "
                         f"{', '.join(POSE_NAMES[6][a] for a in axes)}: a circle over a rotation mixes m and rad")
    predicate = _predicate(case, base, axes)
    grid = predicate(_grid_points(values))
    shape = tuple(len(v) for v in values)
    found = largest_regions(*values, (grid.reason == 0).reshape(shape), predicate, tolerance=tolerance,
                            side=grid.side.reshape(shape), names=LIMITS)
    return _entry(case, axes, base, found, (("circle", "radius"), ("square", "side")))


def grid_regular_workspace(case: Case, values: tuple[NDArray, NDArray, NDArray], orientation: NDArray,
                           tolerance: float | None = None) -> dict[str, Any]:
    """JSON ``regular_workspace`` of a 3D grid of positions (``values``: the x, y, z axes, m) at
    one ``orientation`` (rx, ry, rz) rad: the largest sphere and cube (``tolerance`` as for a
    slice)."""
    from compare.studies.regular_workspace3d import SHAPES, largest_regions3

    base = np.concatenate([np.zeros(3), np.asarray(orientation, dtype=float)])
    axes = TRANSLATIONS[6]
    predicate = _predicate(case, base, axes)
    grid = predicate(_grid_points(values))
    shape = tuple(len(v) for v in values)
    found = largest_regions3(values, (grid.reason == 0).reshape(shape), predicate, tolerance=tolerance,
                             side=grid.side.reshape(shape), names=LIMITS)
    return _entry(case, axes, base, found, SHAPES)


FEM_NOTE = "not computed for a spatial machine: the search runs the analytic model's predicate only"
"""JSON ``regular_workspace.fem_note``: why each shape's ``fem`` size is None (never a 0)."""


def _entry(case: Case, axes: tuple[int, ...], base: NDArray, found: dict, shapes) -> dict[str, Any]:
    names = POSE_NAMES[6]
    out: dict[str, Any] = {"model": "analytic", "axes": [names[a] for a in axes],
                           "fixed": {names[k]: float(base[k]) for k in range(6) if k not in axes}}
    for name, key in shapes:
        region = found[name]
        out[name] = {"centre": [float(c) for c in region.centre] if region.size > 0 else None, key: region.size,
                     "fem": None, "grid_estimate": found["grid"][name], "bounded_by": region.bounded_by}
    out["fem_note"] = FEM_NOTE
    out["resolution"] = found["resolution"]
    return out


def why_none(result) -> str | None:
    """Why :func:`regular_workspace_of_map` gives None for this map (a slice over a rotation, no
    valid point), or None where it gives a regular workspace."""
    names = tuple(getattr(result.case.study, "grid_names", ()))
    turned = [n for n in names if POSE_NAMES[6].index(n) in ROTATIONS[6]]
    if turned:
        return (f"no regular workspace: the slice is over {' and '.join(names)}, a circle or square over a rotation "
                f"({', '.join(turned)}) would mix m and rad")
    if not result.valid.any():
        return "no regular workspace: no valid point"
    return None


def regular_workspace_of_map(result) -> dict[str, Any] | None:
    """JSON ``regular_workspace`` of a spatial map (a sweep whose ``case.study`` has ``grid`` and
    ``grid_names``): a 3D grid of x, y, z -- the sphere and cube at its orientation; a slice over
    two of x, y, z -- the circle and square, the other coordinates at the map's; None for a
    slice over a rotation (no circle mixes m and rad) or a map with no valid point."""
    study = result.case.study
    names = tuple(getattr(study, "grid_names", ()))
    if not result.valid.any() or any(POSE_NAMES[6].index(n) in ROTATIONS[6] for n in names):
        return None
    axes = tuple(POSE_NAMES[6].index(n) for n in names)
    base = np.asarray(result.poses[0], dtype=float)
    if len(axes) == 3:
        return grid_regular_workspace(result.case, tuple(study.grid), base[3:])
    return slice_regular_workspace(result.case, axes, tuple(study.grid), base)
