"""The largest regular workspace of a spatial machine, analytic model: of a slice of two position
coordinates (the largest circle and square, :mod:`compare.studies.regular_workspace`) and of a
3D grid of positions at one orientation (the largest sphere and cube,
:mod:`compare.studies.regular_workspace3d`).  Valid is what a pose of the planar study is
(:data:`compare.studies.indices.LIMITS`): reachable, away from serial singularities by the
spec's margin, cond(A) within the tool's limit and the spec's, the certified worst-case
deflection and rotation within the spec's limits; a singular surface (det(A) = 0) is found by
the side of every sample.  Where the map ran the FE model, each shape's FE size at the analytic
shape's centre (the FE model's predicate: solvable, within the spec), as the planar report gives
both (:func:`compare.studies.indices.regular_workspace`)."""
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


def _predicate(case: Case, base: NDArray, axes: tuple[int, ...], model: str = "analytic"):
    def verdict(points: NDArray):
        return pose_verdict(case, _poses(base, axes, np.asarray(points, dtype=float)), model)
    return verdict


def _grid_points(values: tuple[NDArray, ...]) -> NDArray:
    return np.stack(np.meshgrid(*values, indexing="ij"), axis=-1).reshape(-1, len(values))


def slice_regular_workspace(case: Case, axes: tuple[int, int], values: tuple[NDArray, NDArray],
                            base: NDArray, tolerance: float | None = None, fem: bool = False) -> dict[str, Any]:
    """JSON ``regular_workspace`` of a slice over two of x, y, z (``axes``: their indices in the
    pose (x, y, z, rx, ry, rz), ``values`` their grid axes, m) with the other coordinates of
    ``base`` (6,) fixed: the largest circle and square (centre, size, grid estimate, the limit
    just beyond) and the resolution (``tolerance``: of the sizes, m; default the grid step / 64);
    with ``fem``, each shape's FE size at the same centre (:func:`fem_slice_size`).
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
    sizes = None
    if fem:
        bounds = (np.array([v[0] for v in values]), np.array([v[-1] for v in values]))
        sizes = {name: fem_slice_size(_predicate(case, base, axes, "fem"), found[name], bounds, found["resolution"])
                 for name in ("circle", "square")}
    return _entry(case, axes, base, found, (("circle", "radius"), ("square", "side")), sizes)


def fem_slice_size(predicate, region, bounds: tuple[NDArray, NDArray], resolution: dict) -> float:
    """The FE model's size (m) of the circle or square ``region`` at its centre, with the FE
    model's ``predicate`` sampled as the analytic search sampled (``resolution``): the analytic
    size where the FE model holds the shape and not one tolerance beyond, else bisected (0 where
    the analytic model found no shape)."""
    from compare.studies.region_refiner import Refiner

    if region.size <= 0:
        return 0.0
    refiner = Refiner(region.shape, predicate, bounds, resolution["sampling"], resolution["size_tolerance"],
                      names=LIMITS)
    return refiner.size_near(np.array(region.centre), region.size)


def grid_regular_workspace(case: Case, values: tuple[NDArray, NDArray, NDArray], orientation: NDArray,
                           tolerance: float | None = None, fem: bool = False) -> dict[str, Any]:
    """JSON ``regular_workspace`` of a 3D grid of positions (``values``: the x, y, z axes, m) at
    one ``orientation`` (rx, ry, rz) rad: the largest sphere and cube (``tolerance`` as for a
    slice); with ``fem``, each shape's FE size at the same centre (the FE model's predicate,
    bisected up to one grid step beyond the analytic size)."""
    from compare.studies.regular_workspace3d import SHAPES, largest_regions3, size_at

    base = np.concatenate([np.zeros(3), np.asarray(orientation, dtype=float)])
    axes = TRANSLATIONS[6]
    predicate = _predicate(case, base, axes)
    grid = predicate(_grid_points(values))
    shape = tuple(len(v) for v in values)
    found = largest_regions3(values, (grid.reason == 0).reshape(shape), predicate, tolerance=tolerance,
                             side=grid.side.reshape(shape), names=LIMITS)
    sizes = None
    if fem:
        res = found["resolution"]
        step = max(res["grid_step"])
        sizes = {name: size_at(found[name], _predicate(case, base, axes, "fem"), values, res["sampling"],
                               res["size_tolerance"], (1.0 if name == "sphere" else 2.0) * step, LIMITS)
                 for name, _ in SHAPES}
    return _entry(case, axes, base, found, SHAPES, sizes)


FEM_NOTE = "not computed for a spatial machine: the search runs the analytic model's predicate only"
"""JSON ``regular_workspace.fem_note``: why each shape's ``fem`` size is None (never a 0) -- a map
without the FE model."""
FEM_DONE = ("the FE model's size at the analytic shape's centre (its own predicate: every sample reachable, "
            "the FE model solvable, within the spec)")
"""JSON ``regular_workspace.fem_note`` where each shape's ``fem`` is the FE model's size."""


def _entry(case: Case, axes: tuple[int, ...], base: NDArray, found: dict, shapes,
           fem: dict[str, float] | None = None) -> dict[str, Any]:
    names = POSE_NAMES[6]
    out: dict[str, Any] = {"model": "analytic", "axes": [names[a] for a in axes],
                           "fixed": {names[k]: float(base[k]) for k in range(6) if k not in axes}}
    for name, key in shapes:
        region = found[name]
        out[name] = {"centre": [float(c) for c in region.centre] if region.size > 0 else None, key: region.size,
                     "fem": None if fem is None else fem[name], "grid_estimate": found["grid"][name],
                     "bounded_by": region.bounded_by}
    out["fem_note"] = FEM_NOTE if fem is None else FEM_DONE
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
    two of x, y, z -- the circle and square, the other coordinates at the map's; each shape's FE
    size too where the map ran the FE model (``result.fem``); None for a slice over a rotation (no
    circle mixes m and rad) or a map with no valid point."""
    study = result.case.study
    names = tuple(getattr(study, "grid_names", ()))
    if not result.valid.any() or any(POSE_NAMES[6].index(n) in ROTATIONS[6] for n in names):
        return None
    axes = tuple(POSE_NAMES[6].index(n) for n in names)
    base = np.asarray(result.poses[0], dtype=float)
    fem = getattr(result, "fem", None) is not None
    if len(axes) == 3:
        return grid_regular_workspace(result.case, tuple(study.grid), base[3:], fem=fem)
    return slice_regular_workspace(result.case, axes, tuple(study.grid), base, fem=fem)
