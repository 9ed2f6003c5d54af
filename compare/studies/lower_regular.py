"""The largest regular workspace of a slice map of a machine of lower mobility (a Delta, an
Orthoglide, a Tricept: a slice over two of its position coordinates x, y, z): the largest circle
and square of the slice (:func:`compare.studies.regular_workspace.largest_regions`, as
:func:`compare.studies.spatial_regular.slice_regular_workspace` for a full-mobility machine)
whose every point the machine reaches away from its singularities and where the spec holds.

A point is valid (:data:`LIMITS`, in the order judged): every leg reaches it (reach), no leg at
its serial singularity, a platform orientation meets the legs' constraints (a 3-PRS), the
constraint wrenches independent (constraint singularity) and the six wrenches independent
(parallel singularity) -- the refusals of the pose report (s_min / s_max below 1e-9) --, then the
certified worst-case deflection and rotation within the spec's limits
(:func:`analytic.spatial.indices.within`), in the analytic model or the FE model ("fem": its
frame solvable).  The side of a sample is the sign of det([W_a W_c]) (the six unit wrenches at
P): a parallel singularity between samples, where that determinant changes sign, bounds a shape
though no sample lands on it.  Each shape's FE size is the FE model's at the analytic shape's
centre (:func:`compare.studies.spatial_regular.fem_slice_size`), computed where the spec limits
the deflection or rotation (without limits the two models' predicates read the same inverse
kinematics, and the FE size is the analytic one unless a frame fails to solve: not run, said in
``fem_note``)."""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from analytic.spatial import indices as spatial

from compare.casefiles.case import Case
from compare.models.lower import LowerMobilityModel
from compare.studies.indices import spec_of
from compare.studies.lower_spec import limited

LIMITS = ("reach", "serial singularity", "no orientation", "constraint singularity", "parallel singularity",
          "spec deflection", "spec rotation", "fem")
"""The limits a point of a lower-mobility machine's regular workspace can fail (module docstring)."""
WORDS = (("serial singularity", "serial singularity"), ("no platform orientation", "no orientation"),
         ("constraint singularity", "constraint singularity"), ("parallel singularity", "parallel singularity"))
"""A refusal line's words and the limit they name (any other refusal: out of reach)."""
FEM_NOT_RUN = ("not computed: the spec limits neither deflection nor rotation, so the FE model's predicate reads the "
               "analytic model's inverse kinematics and refusals (the same shapes, unless a frame fails to solve)")
FEM_DONE = ("the FE model's size at the analytic shape's centre (its own predicate: every sample reachable, the FE "
            "frame solvable, within the spec)")


def _code(name: str) -> int:
    return LIMITS.index(name) + 1


def refusal_codes(reasons: list[str]) -> NDArray[np.int64]:
    """(n,) 0 where a refusal line is "", else the code of the limit it names (:data:`LIMITS`)."""
    out = np.zeros(len(reasons), dtype=np.int64)
    for i, line in enumerate(reasons):
        if line:
            out[i] = next((_code(name) for words, name in WORDS if words in line), _code("reach"))
    return out


def pose_verdict(case: Case, poses: NDArray, model: str = "analytic"):
    """The :class:`~compare.studies.regular_workspace.Verdict` of poses (n, 3) (the machine's
    own coordinates) in ``model`` ("analytic" or "fem") over :data:`LIMITS`."""
    from compare.studies.regular_workspace import Verdict

    machine = LowerMobilityModel(case)
    reason = refusal_codes(machine.reasons(machine.solve(poses)))
    side = np.zeros(len(poses), dtype=np.int64)
    index = np.flatnonzero(reason == 0)
    if not index.size:
        return Verdict(reason, side)
    analysis = machine.analyze(poses[index])
    W = np.concatenate([analysis.actuation, analysis.constraint], axis=2)
    side[index] = np.sign(np.linalg.det(W)).astype(np.int64)
    C = analysis.compliance
    if model == "fem":
        C, failed = _fem_compliance(machine, analysis, poses[index])
        reason[index[failed]] = _code("fem")
    if limited(case):
        s = spec_of(case)
        deflection, rotation = spatial.within(C, s.force, s.moment, s.max_deflection, s.max_rotation)
        sub = reason[index]
        sub[(sub == 0) & ~deflection] = _code("spec deflection")
        sub[(sub == 0) & ~rotation] = _code("spec rotation")
        reason[index] = sub
    return Verdict(reason, side)


def _fem_compliance(machine: LowerMobilityModel, analysis, poses: NDArray) -> tuple[NDArray, NDArray[np.bool_]]:
    """(C (k, 6, 6), failed (k,)) of the FE model at the analysed poses: a frame that is a
    mechanism or ill-conditioned fails its pose (solved one by one once a batch meets one), its C
    set to 0 (never read: the pose is refused)."""
    from fem.errors import IllConditionedError, MechanismError

    try:
        fem = machine.fem(analysis.config)
        C = np.asarray(fem.compliance, dtype=float)
        failed = ~np.asarray(fem.ok, dtype=bool) | ~np.all(np.isfinite(C), axis=(1, 2))
    except (MechanismError, IllConditionedError):
        C, failed = np.zeros((len(poses), 6, 6)), np.zeros(len(poses), dtype=bool)
        for k, pose in enumerate(poses):
            try:
                C[k] = machine.fem(machine.analyze(pose[None]).config).compliance[0]
            except (MechanismError, IllConditionedError):
                failed[k] = True
        failed |= ~np.all(np.isfinite(C), axis=(1, 2))
    return np.where(failed[:, None, None], 0.0, C), failed


def _predicate(case: Case, base: NDArray, axes: tuple[int, int], model: str = "analytic"):
    def verdict(points: NDArray):
        poses = np.tile(np.asarray(base, dtype=float), (len(points), 1))
        poses[:, list(axes)] = np.asarray(points, dtype=float)
        return pose_verdict(case, poses, model)
    return verdict


def why_none(sweep) -> str | None:
    """Why a lower-mobility map has no regular workspace (a slice over a rotation, no valid
    point), or None where it has one."""
    names = tuple(sweep.case.study.grid_names)
    turned = [n for n in names if n.startswith("r")]
    if turned:
        return (f"no regular workspace: the slice is over {' and '.join(names)}, a circle or square over a rotation "
                f"({', '.join(turned)}) would mix m and rad")
    if not sweep.valid.any():
        return "no regular workspace: no valid point"
    return None


def regular_workspace_of_map(sweep, tolerance: float | None = None) -> dict[str, Any] | None:
    """JSON ``regular_workspace`` of a lower-mobility slice map (a
    :class:`~compare.studies.lower_sweep.LowerSweep` of a workspace) as a spatial slice's
    (:func:`compare.studies.spatial_regular.slice_regular_workspace`: model, axes, fixed, circle
    and square {centre, radius|side, fem, grid_estimate, bounded_by}, fem_note, resolution);
    None where :func:`why_none` says why."""
    from compare.studies.regular_workspace import largest_regions
    from compare.studies.spatial_regular import fem_slice_size

    if why_none(sweep) is not None:
        return None
    case, study = sweep.case, sweep.case.study
    names = LowerMobilityModel(case).pose_names
    axes = tuple(names.index(n) for n in study.grid_names)
    base = np.asarray(sweep.poses[0], dtype=float)
    values = tuple(np.asarray(v, dtype=float) for v in study.grid)
    predicate = _predicate(case, base, axes)
    shape = tuple(len(v) for v in values)
    grid = predicate(np.stack(np.meshgrid(*values, indexing="ij"), axis=-1).reshape(-1, 2))
    found = largest_regions(*values, (grid.reason == 0).reshape(shape), predicate, tolerance=tolerance,
                            side=grid.side.reshape(shape), names=LIMITS)
    fem = sweep.fem is not None and limited(case)
    sizes = None
    if fem:
        bounds = (np.array([v[0] for v in values]), np.array([v[-1] for v in values]))
        sizes = {name: fem_slice_size(_predicate(case, base, axes, "fem"), found[name], bounds, found["resolution"])
                 for name in ("circle", "square")}
    out: dict[str, Any] = {"model": "analytic", "axes": list(study.grid_names),
                           "fixed": {names[k]: float(base[k]) for k in range(len(names)) if k not in axes}}
    for name, key in (("circle", "radius"), ("square", "side")):
        region = found[name]
        out[name] = {"centre": [float(c) for c in region.centre] if region.size > 0 else None, key: region.size,
                     "fem": None if sizes is None else sizes[name], "grid_estimate": found["grid"][name],
                     "bounded_by": region.bounded_by}
    out["fem_note"] = FEM_DONE if fem else (FEM_NOT_RUN if sweep.fem is not None else
                                            "not computed: the map ran the analytic model only")
    out["resolution"] = found["resolution"]
    return out
