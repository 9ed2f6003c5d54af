"""Stiffness indices of a study, both models side by side (docs/reading-results.md): the
local indices at every valid point -- of :mod:`analytic.indices` for a planar machine, of
:mod:`analytic.spatial.indices` for a spatial one (chosen by the machine's DOF count: a 2 x 2
or 3 x 3 formula never meets a 6 x 6 matrix) --, their global values (mean, min, max over the
valid points, where the extremes are, the fraction within the specification) and, for a
planar workspace map, the largest regular workspace (:mod:`compare.studies.regular_workspace`)."""
from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from analytic import indices as planar
from analytic.exact_sum import exact_sum
from analytic.indices import DIRECTIONS, LOCAL
from analytic.spatial import indices as spatial

from compare.models.machine import machine_of
from compare.casefiles.case import Case, Spec

STATS = ("mean", "min", "max")
GLOBAL = tuple(name for name in LOCAL if name not in DIRECTIONS)
"""The local indices of a planar machine that get global values (directions are mapped, not
averaged)."""
SPATIAL_GLOBAL = spatial.LOCAL
"""A spatial machine's: every local index (its ellipsoids' directions are reported apart)."""
UNITS = {**planar.UNITS, **spatial.UNITS}
"""The unit of every index, planar and spatial (a name means the same in both)."""

LABELS = {"k_trans_min": "k_trans_min: smaller eig. inv(C_yz), rotation free",
          "k_trans_max": "k_trans_max: larger eig. inv(C_yz)",
          "k_rot": "k_rot: 1 / C_phiphi, translations free",
          "ellipse_major": "ellipse_major: compliance ellipse",
          "ellipse_minor": "ellipse_minor: compliance ellipse",
          "coupled_compliance": "coupled_compliance: |c|^2 / C_phiphi",
          "worst_deflection": "worst_deflection: max |dP| under the spec",
          "worst_rotation": "worst_rotation: max |dphi| under the spec",
          "kh_min": "kh_min: min eig. of homogenized K", "kh_max": "kh_max: max eig. of homogenized K",
          "kh_condition": "kh_condition: cond(homogenized K)",
          "k_rot_min": "k_rot_min: smallest eig. inv(C_rr), translations free",
          "k_rot_max": "k_rot_max: largest eig. inv(C_rr)",
          "k_trans_held_min": "k_trans_held_min: smallest eig. K_xyz, rotations held",
          "k_trans_held_max": "k_trans_held_max: largest eig. K_xyz",
          "k_rot_held_min": "k_rot_held_min: smallest eig. K_rr, P held",
          "k_rot_held_max": "k_rot_held_max: largest eig. K_rr",
          "ellipsoid_major": "ellipsoid_major: compliance ellipsoid of C_xyz",
          "ellipsoid_middle": "ellipsoid_middle: compliance ellipsoid of C_xyz",
          "ellipsoid_minor": "ellipsoid_minor: compliance ellipsoid of C_xyz",
          "rot_ellipsoid_major": "rot_ellipsoid_major: compliance ellipsoid of C_rr",
          "rot_ellipsoid_middle": "rot_ellipsoid_middle: compliance ellipsoid of C_rr",
          "rot_ellipsoid_minor": "rot_ellipsoid_minor: compliance ellipsoid of C_rr"}
"""Labels of the indices (figures); a spatial machine's coupled_compliance is the largest
eigenvalue of C_tr inv(C_rr) C_rt, its worst_rotation max |(rx, ry, rz)|."""


def is_spatial(case: Case) -> bool:
    """Whether the case's machine is spatial (6 DOF): its indices are :mod:`analytic.spatial.indices`'
    (the test of :func:`compare.models.machine.machine_of`)."""
    return getattr(getattr(case, "machine", None), "n_dof", None) == 6


def index_names(case: Case) -> tuple[str, ...]:
    """The local indices of the case's machine, in report order."""
    return spatial.LOCAL if is_spatial(case) else LOCAL


def global_names(case: Case) -> tuple[str, ...]:
    """The local indices of the case's machine that get global values."""
    return SPATIAL_GLOBAL if is_spatial(case) else GLOBAL


def spec_of(case: Case) -> Spec:
    """The case's specification, or its wrench's magnitudes without limits."""
    return case.spec if case.spec is not None else Spec.from_wrench(case.wrench)


def length_of(case: Case) -> float:
    """L_c of the homogenized K: ``indices.length_scale``, else the machine's size."""
    return case.length_scale if case.length_scale is not None else machine_of(case).length_scale


def spec_dict(case: Case) -> dict[str, Any]:
    s = spec_of(case)
    return {"force": s.force, "moment": None if machine_of(case).n_dof == 2 else s.moment, "max_deflection": s.max_deflection,
            "max_rotation": s.max_rotation, "min_serial_margin": s.min_serial_margin, "max_condition": s.max_condition,
            "source": s.source, "length_scale": length_of(case),
            "length_scale_source": "indices.length_scale" if case.length_scale is not None else
            machine_of(case).length_scale_source, **_worst_case_method(case, s)}


def _worst_case_method(case: Case, s: Spec) -> dict[str, str]:
    """A spatial machine's ``worst_case_method``: how its worst cases are found (the planar ones
    are closed forms, docs/reading-results.md)."""
    if not is_spatial(case):
        return {}
    if s.force == 0.0 or s.moment == 0.0:
        return {"worst_case_method": "closed form (F or M is zero: the largest singular value of one compliance block)"}
    return {"worst_case_method": f"certified maximum (attained, within {spatial.RTOL:g} relative of a proven upper "
                                 "bound; analytic/spatial/worst_case.py)"}


def of_analysis(case: Case, analysis) -> dict[str, NDArray]:
    """The local indices of one model's analysis (its compliance and stiffness), each (n,)."""
    s = spec_of(case)
    compute = spatial.local_indices if is_spatial(case) else planar.local_indices
    return compute(analysis.compliance, analysis.stiffness, s.force, s.moment, length_of(case))


def _limited(case: Case) -> bool:
    s = spec_of(case)
    return s.max_deflection is not None or s.max_rotation is not None


def within_spec(case: Case, values: dict[str, NDArray]) -> NDArray[np.bool_]:
    """(n,) where the worst-case deflection and rotation stay within the specification's limits."""
    s = spec_of(case)
    ok = np.isfinite(values["worst_deflection"]) & np.isfinite(values.get("worst_rotation", 0.0))
    if s.max_deflection is not None:
        ok &= values["worst_deflection"] <= s.max_deflection
    if s.max_rotation is not None:
        ok &= values["worst_rotation"] <= s.max_rotation
    return ok


def sweep_local(result) -> dict[str, Mapping[str, NDArray]]:
    """{"analytic": {index: (n_points,)}, "fem": {...}} over every point of a sweep (NaN where
    the point is invalid); "fem" only where the sweep ran the FE model.  Each model's indices
    are computed at the valid points only and spread to every point where they are read
    (:class:`SpreadIndices`): :func:`global_indices` reads the valid points' as they are."""
    out = {"analytic": SpreadIndices(of_analysis(result.case, result.analytic), result.valid)}
    if result.fem is not None:
        out["fem"] = SpreadIndices(of_analysis(result.case, result.fem), result.valid)
    return out


class SpreadIndices(Mapping):
    """One model's local indices, index -> (n_points,) (NaN where the point is invalid), held as
    their values at the valid points, ``compact`` (index -> (n_valid,), in point order): each
    index is spread to every point the first time it is read, so a caller that needs only the
    valid points (:func:`global_indices`) copies nothing."""

    def __init__(self, compact: dict[str, NDArray], valid: NDArray[np.bool_]):
        self.compact, self.valid = compact, valid
        self._spread: dict[str, NDArray] = {}

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        if name not in self._spread:
            values = np.asarray(self.compact[name], dtype=float)
            out = np.full((len(self.valid),) + values.shape[1:], np.nan)
            out[self.valid] = values
            self._spread[name] = out
        return self._spread[name]

    def __contains__(self, name: object) -> bool:
        return name in self.compact

    def __iter__(self):
        return iter(self.compact)

    def __len__(self) -> int:
        return len(self.compact)


def _clean(value: float) -> float:
    """A coordinate without its last-bit noise (12 significant digits; no -0)."""
    return float(f"{float(value):.12g}") + 0.0


def _first(values: NDArray, poses: NDArray, pick: str, ordered: bool = False) -> int:
    """The position of the min or max of finite ``values`` (n,), the first in the order of its
    ``poses`` (n, k) -- lexicographic, by the first column first -- among equal values
    (``ordered``: the poses are in that order already, so the first is numpy's)."""
    i = int(values.argmin() if pick == "min" else values.argmax())
    if ordered:
        return i
    ties = values == values[i]
    if np.count_nonzero(ties) > 1:  # equal values (a symmetric map): the order of the points decides
        ties = np.flatnonzero(ties)
        i = int(ties[np.lexsort(poses[ties].T[::-1])[0]])
    return i


def _in_order(poses: NDArray) -> bool:
    """Whether the rows of ``poses`` (n, k) are in lexicographic order (first column first; a
    grid's points are): each row not before the one above it."""
    if len(poses) < 2:
        return True
    after = np.zeros(len(poses) - 1, dtype=bool)         # decided: strictly after the row above
    tied = np.ones(len(poses) - 1, dtype=bool)           # equal so far
    for k in range(poses.shape[1]):
        column = poses[:, k]
        with np.errstate(invalid="ignore"):  # a NaN coordinate: neither after nor tied, so not in order
            step = column[1:] - column[:-1]
        after |= tied & (step > 0)
        tied &= step == 0
    return bool(np.all(after | tied))


def _at(pose: NDArray, spatial_: bool) -> list[float]:
    """JSON ``at``: [y, z] of a planar point, the whole pose [x, y, z, rx, ry, rz] (m, rad) of a
    spatial one (its orientation may change along a path)."""
    return [_clean(v) for v in (pose[:6] if spatial_ else pose[:2])]


def _valid_values(values: Mapping[str, NDArray], valid: NDArray[np.bool_]) -> Mapping[str, NDArray]:
    """A model's local indices at the valid points: a :class:`SpreadIndices`' own of the same
    points as they are, else each index read at ``valid``."""
    if isinstance(values, SpreadIndices) and (values.valid is valid or np.array_equal(values.valid, valid)):
        return values.compact
    return _Masked(values, valid)


class _Masked(Mapping):
    """``values[name][valid]`` read on demand."""

    def __init__(self, values: Mapping[str, NDArray], valid: NDArray[np.bool_]):
        self.values, self.valid = values, valid

    def __getitem__(self, name: str) -> NDArray:
        return np.asarray(self.values[name])[self.valid]

    def __iter__(self):
        return iter(self.values)

    def __len__(self) -> int:
        return len(self.values)


def _statistics(v: NDArray, poses: NDArray, ordered: bool) -> dict[str, tuple[float, int | None]] | None:
    """{"mean": (value, None), "min": (value, point), "max": (value, point)} of the finite
    values of ``v`` (n_valid,) at ``poses`` (n_valid, k) -- their positions in ``v`` --, or None
    where none is finite (``ordered``: :func:`_first`)."""
    finite = np.isfinite(v)
    if finite.all():
        where, w = None, v
    else:
        where = np.flatnonzero(finite)
        if not where.size:
            return None
        w = v[where]
    p = poses if where is None else poses[where]
    out: dict[str, tuple[float, int | None]] = {}
    for pick in ("min", "max"):
        i = _first(w, p, pick, ordered)
        out[pick] = (float(w[i]), i if where is None else int(where[i]))
    # correctly rounded (math.fsum's value): the same float in any point order
    out["mean"] = (exact_sum(w, bounds=(out["min"][0], out["max"][0])) / len(w), None)
    return out


def global_indices(result, local: dict[str, dict[str, NDArray]] | None = None) -> dict[str, Any]:
    """JSON ``indices``: ``{"<stat>_<index>": {"analytic", "fem", "relative_difference", "unit",
    "at": [y, z], "fem_at": [y, z]}}`` over the valid points, and ``fraction_within_spec``
    (``at``: [x, y, z, rx, ry, rz] for a spatial machine).
    ``relative_difference``: |FE - analytic| over the largest |analytic value| of the index in
    the study; ``at``: the point of the extreme (None for a mean), the first in (y, z, phi) order
    among equal values.  Each index of each model in one pass over its valid points: the mean's
    sum correctly rounded (the same in any point order), the extremes by argmin/argmax with the
    poses' order deciding among equal values."""
    local = sweep_local(result) if local is None else local
    out: dict[str, Any] = {}
    valid = np.asarray(result.valid, dtype=bool)
    if not valid.any():
        return out
    points = np.flatnonzero(valid)
    poses = np.asarray(result.poses)[points]
    spatial_ = is_spatial(result.case)
    at_valid = {model: _valid_values(values, valid) for model, values in local.items()}
    ordered = _in_order(poses)  # a grid's points: numpy's first extreme is the first in (y, z, phi) order
    for name in (name for name in global_names(result.case) if name in local["analytic"]):
        found = {model: _statistics(np.asarray(values[name], dtype=float), poses, ordered)
                 for model, values in at_valid.items()}
        # the scale of the index over the study: a difference relative to it (as for the
        # deflections, docs/cli.md, "JSON output"), so that an index zero by symmetry somewhere does
        # not divide rounding by almost nothing
        a_found = found["analytic"]
        scale = max(a_found["max"][0], -a_found["min"][0]) if a_found else math.nan
        for stat in STATS:
            entry: dict[str, Any] = {"unit": UNITS[name]}
            for model, stats in found.items():
                if stats is None:
                    entry[model] = None
                    continue
                value, i = stats[stat]
                entry[model] = value
                entry["at" if model == "analytic" else "fem_at"] = None if i is None else _at(poses[i], spatial_)
            a, f = entry.get("analytic"), entry.get("fem")
            entry["relative_difference"] = (abs(f - a) / scale if a is not None and f is not None and scale > 0
                                            and math.isfinite(a) and math.isfinite(f) else None)
            out[f"{stat}_{name}"] = entry
    entry = {"unit": "-"}
    n_valid = len(points)
    for model, values in at_valid.items():
        meets = int(np.count_nonzero(within_spec(result.case, values)))
        entry[model] = meets / n_valid
        entry[f"{model}_of_all_points"] = meets / len(valid)
    entry["at"] = None
    entry["relative_difference"] = (abs(entry["fem"] - entry["analytic"]) / entry["analytic"]
                                    if "fem" in entry and entry["analytic"] else None)
    out["fraction_within_spec"] = entry
    return out


LIMITS = ("reach", "serial singularity", "parallel singularity", "condition", "spec deflection", "spec rotation",
          "fem")
"""The limits a pose of a regular workspace can fail, in the order they are judged (a pose gets
the first it fails): the tool's own refusals (out of reach; a leg at, or with
``spec.min_serial_margin_deg`` near, its serial singularity; cond(A) above
``analysis.max_condition``), the margin ``spec.max_condition``, the specification's limits, the
FE model not solvable; with "map edge", the values of JSON ``regular_workspace.*.bounded_by``."""


def _code(name: str) -> int:
    return LIMITS.index(name) + 1


def _mark(reason: NDArray, failed: NDArray, name: str) -> None:
    reason[(reason == 0) & failed] = _code(name)


def _spec_reasons(case: Case, analysis, reason: NDArray, index: NDArray) -> None:
    """Mark the poses ``index`` that the analysis (of those poses) puts beyond the spec."""
    from analytic.indices import deflection_within

    s = spec_of(case)
    C = np.asarray(analysis.compliance, dtype=float)
    finite = np.all(np.isfinite(C), axis=(1, 2))
    sub = reason[index]
    if C.shape[-1] == 6:  # a spatial machine: its certified worst cases (analytic.spatial.indices)
        deflection, rotation = spatial.within(C, s.force, s.moment, s.max_deflection, s.max_rotation)
        _mark(sub, ~deflection, "spec deflection")
        _mark(sub, ~rotation, "spec rotation")
        reason[index] = sub
        return
    if s.max_deflection is not None and C.shape[-1] == 2:  # a point platform: |dP| <= F |C|_2
        from analytic.indices import point_platform_indices

        worst = point_platform_indices(np.nan_to_num(C), np.nan_to_num(C), s.force)["worst_deflection"]
        _mark(sub, ~(finite & (worst <= s.max_deflection)), "spec deflection")
    elif s.max_deflection is not None:
        _mark(sub, ~(finite & deflection_within(np.nan_to_num(C), s.force, s.moment, s.max_deflection)),
              "spec deflection")
    if s.max_rotation is not None:
        c = 0.5 * (C[:, :2, 2] + C[:, 2, :2])
        _mark(sub, ~(finite & (s.force * np.hypot(c[:, 0], c[:, 1]) + s.moment * np.abs(C[:, 2, 2]) <= s.max_rotation)),
              "spec rotation")
    reason[index] = sub


def refusals(case: Case, poses: NDArray) -> tuple[object, NDArray, NDArray]:
    """(configuration, reason (n,) -- 0 or 1 + the index in :data:`LIMITS` of the first refusal
    or margin the pose fails, before the spec --, side (n,) -- the sign of det(A), 0 out of reach)."""
    return _refusals(case, poses)[:3]


def _refusals(case: Case, poses: NDArray):
    """:func:`refusals` and ``analyze(index)``: the analytic model at poses of ``poses`` from the
    same inverse kinematics and force analysis where the machine offers it
    (``Machine.fused_conditions``), else :meth:`Machine.analyze` of those poses."""
    s = spec_of(case)
    machine = machine_of(case)
    if hasattr(machine, "fused_conditions"):
        config, condition, analyze = machine.fused_conditions(poses)
    else:
        config, condition, _ = machine.conditions(poses, reasons=False)
        analyze = lambda index: machine.analyze(poses[index])  # noqa: E731
    reachable = config.reachable
    reason = np.zeros(len(poses), dtype=np.int64)
    _mark(reason, ~reachable & ~np.any(config.shortfall > 0.0, axis=1), "serial singularity")  # exactly at one
    _mark(reason, ~reachable, "reach")
    side = np.zeros(len(poses), dtype=np.int64)
    if reachable.any():
        from analytic.linalg2 import det

        # over every pose, NaN out of reach (no copy of the configuration's reachable part: the
        # regular workspace calls this for ~10^5-10^6 points), then read where reachable
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            A = machine_of(case).force_matrix(config)
            if A.shape[-1] == 6:  # LU's determinant, only its sign is used
                sign = np.zeros(len(poses))
                sign[reachable] = np.sign(np.linalg.det(A[reachable]))
            else:
                sign = np.sign(det(A))
            side[reachable] = sign[reachable].astype(np.int64)
            if s.min_serial_margin is not None:
                margin = machine_of(case).serial_margin(config)
                smallest = np.where(np.isnan(margin), np.inf, margin).min(axis=1)
                _mark(reason, reachable & (smallest < s.min_serial_margin), "serial singularity")
    with np.errstate(invalid="ignore"):
        _mark(reason, ~(condition <= case.max_condition), "parallel singularity")
        if s.max_condition is not None:
            _mark(reason, ~(condition <= s.max_condition), "condition")
    return config, reason, side, analyze


def predicate(case: Case, phi: float, model: str):
    """Validity at any points (m, 2) of the map's plane at ``phi``, as a
    :class:`compare.studies.regular_workspace.Verdict` over :data:`LIMITS`: every refusal of the tool
    and margin (:func:`refusals`), the FE model solvable (model "fem"), within the specification."""
    def verdict(points: NDArray):
        return pose_verdict(case, np.column_stack([points, np.full(len(points), phi)]), model)

    return verdict


def pose_verdict(case: Case, poses: NDArray, model: str):
    """The :class:`compare.studies.regular_workspace.Verdict` of poses (n, 3) or (n, 6) over
    :data:`LIMITS` in one model ("analytic" or "fem"): :func:`refusals`, the FE model solvable,
    within the specification."""
    from fem.batch import OK

    from compare.studies.regular_workspace import Verdict

    config, reason, side, analyze = _refusals(case, poses)
    ok = reason == 0
    if not ok.any() or (model == "analytic" and not _limited(case)):
        return Verdict(reason, side)
    index = np.flatnonzero(ok)
    if model == "analytic":  # one inverse kinematics and force analysis for the refusals and the model
        _spec_reasons(case, analyze(index), reason, index)
        return Verdict(reason, side)
    fem = machine_of(case).fem_batch(config.take(index), on_failure="mask")
    failed = np.zeros(len(poses), dtype=bool)
    failed[index] = fem.status != OK
    _mark(reason, failed, "fem")
    _spec_reasons(case, fem, reason, index)
    return Verdict(reason, side)


def regular_workspace(result, local: dict[str, dict[str, NDArray]] | None = None) -> dict[str, Any]:
    """JSON ``regular_workspace`` of a workspace map: the analytic model's largest circle and
    square (refined with its predicate, certified against every refusal of the tool, the
    margins and the spec; ``bounded_by``: the limit met just beyond), the FE model's sizes at the
    same centres, the grid estimates and the resolution."""
    from compare.studies.regular_workspace import Hole, Refiner, largest_regions, sizes_confirmed, verdict_in_chunks

    case = result.case
    if is_spatial(case):  # the planar search runs on (y, z) at one phi: never on a spatial map
        raise ValueError("the largest regular workspace of a spatial machine is not built yet")
    local = sweep_local(result) if local is None else local
    y, z = case.study.grid
    phi = float(result.poses[0, 2])
    shape = (len(y), len(z))
    holes = tuple(Hole(centre, radius, "serial singularity") for centre, radius in machine_of(case).serial_holes(phi))
    analytic = predicate(case, phi, "analytic")
    grid = verdict_in_chunks(analytic, result.poses[:, :2])
    ok = grid.reason == 0
    found = largest_regions(y, z, ok.reshape(shape), analytic, side=grid.side.reshape(shape), holes=holes,
                            names=LIMITS)
    out: dict[str, Any] = {"phi": phi} if machine_of(case).n_dof == 3 else {}  # a point platform: no phi
    for name, key in (("circle", "radius"), ("square", "side")):
        region = found[name]
        out[name] = {"centre": list(region.centre) if region.size > 0 else None, key: region.size,
                     "grid_estimate": found["grid"][name], "bounded_by": region.bounded_by}
    out["resolution"] = found["resolution"]
    if "fem" in local and result.fem is not None:
        # the margins are the same in both models; the spec is each model's own
        margins = ~np.isin(grid.reason, [_code("serial singularity"), _code("condition")])
        fe_ok = result.valid & margins & within_spec(case, local["fem"])
        out["fem_grid_agrees"] = bool(np.array_equal(fe_ok, ok))
        res = found["resolution"]
        bounds = (np.array([y[0], z[0]]), np.array([y[-1], z[-1]]))
        fem = predicate(case, phi, "fem")
        # the FE model's size at the same centre.  Where its grid verdict is the analytic one's,
        # the interior is settled on the grid: check the band of the last grid step below the
        # analytic size and one tolerance above it -- valid and invalid, the two sizes agree to
        # the tolerance; else bisect with the FE model over the whole shape.  Both shapes' checks
        # in one FE call (sizes_confirmed)
        shapes = [name for name in ("circle", "square") if found[name].size > 0]
        regions = []
        for name in shapes:
            step = (1.0 if name == "circle" else 2.0) * min(res["grid_step"])
            inner = max(found[name].size - step, 0.0) if out["fem_grid_agrees"] else 0.0
            regions.append((found[name], inner))
        confirmed = sizes_confirmed(fem, regions, bounds, res["sampling"], res["size_tolerance"], holes, LIMITS) \
            if regions else []
        for name in ("circle", "square"):
            out[name]["fem"] = 0.0
        for name, size in zip(shapes, confirmed):
            if size is None:
                refiner = Refiner(name, fem, bounds, res["sampling"], res["size_tolerance"], holes, LIMITS)
                size = refiner.size_at(np.array(found[name].centre), found[name].size)
            out[name]["fem"] = float(size)
    return out


SCALED_BY = {"coupled_compliance": "ellipsoid_major"}
"""A spatial index zero by symmetry at symmetric poses, and the index whose value scales its
difference between the models."""


def local_at_pose(case: Case, result) -> dict[str, Any]:
    """JSON ``indices`` of a pose report: every local index of both models, its unit, and
    (``within_spec``) whether the pose meets the specification's limits in each model.

    ``relative_difference``: |FE - analytic| / |analytic|; a spatial machine's
    coupled_compliance, zero by symmetry at a symmetric pose, over the analytic ellipsoid_major
    (the largest compliance of C_tt, of which it is a part), and an index a model leaves unknown
    (a worst case whose bounds did not meet) is None."""
    a = of_analysis(case, result.analytic)
    f = of_analysis(case, result.fem)
    spatial_ = is_spatial(case)
    out: dict[str, Any] = {}
    for name in (name for name in index_names(case) if name in a):
        x, y = float(a[name][0]), float(f[name][0])
        scale = float(a[SCALED_BY.get(name, name)][0]) if spatial_ else x
        rel = abs(y - x) / abs(scale) if scale and math.isfinite(x) and math.isfinite(y) else None
        if spatial_:
            x, y = (v if math.isfinite(v) else None for v in (x, y))
        out[name] = {"analytic": x, "fem": y, "relative_difference": rel, "unit": UNITS[name]}
    if _limited(case):
        out["within_spec"] = {"analytic": bool(within_spec(case, a)[0]), "fem": bool(within_spec(case, f)[0]),
                              "unit": "-"}
    return out


def ellipsoids_at_pose(result) -> dict[str, Any]:
    """JSON ``compliance_ellipsoids`` of a spatial pose report: per model, the translational and
    rotational compliance ellipsoid's ``semi_axes`` (largest first; m/N, rad/(N m)) and
    ``axes`` (the unit direction of each semi-axis, ground axes, its largest component
    positive)."""
    out: dict[str, Any] = {}
    for model, analysis in (("analytic", result.analytic), ("fem", result.fem)):
        found = spatial.ellipsoids(np.asarray(analysis.compliance[:1], dtype=float))
        out[model] = {kind: {"semi_axes": axes[0].tolist(), "axes": np.swapaxes(vectors, 1, 2)[0].tolist(),
                             "unit": "m/N" if kind == "translational" else "rad/(N m)"}
                      for kind, (axes, vectors) in found.items()}
    return out


def ellipsoid_rows(found: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Table rows: model, ellipsoid, semi-axis, its length and direction (x, y, z)."""
    from compare.outputs.table import num

    rows = []
    for model, kinds in found.items():
        for kind, e in kinds.items():
            for name, length, axis in zip(("major", "middle", "minor"), e["semi_axes"], e["axes"]):
                rows.append([model, kind, name, num(length, ".6e"),
                             "(" + ", ".join(f"{v + 0.0:+.4f}" for v in axis) + ")"])
    return ["model", "ellipsoid", "semi-axis", "length", "direction (x, y, z)"], rows


SHOWN = {"ellipse_angle": (180 / math.pi, "deg"),
         "worst_rotation": (180 / math.pi, "deg")}
"""Indices shown in degrees in the text tables (SI in JSON and CSV)."""


def _unit_shown(name: str) -> tuple[float, str]:
    return SHOWN.get(name, (1.0, UNITS[name]))


def global_rows(indices: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Table rows: index (unit) | mean | min | at | max | at | FE vs analytic (largest of the three)."""
    from compare.outputs.table import num

    names = [key[len("mean_"):] for key in indices if key.startswith("mean_")]  # in the study's order
    spatial_ = any(len(e.get("at") or ()) == 6 for e in indices.values() if isinstance(e, dict))
    where = "at (x, y, z) m" if spatial_ else "at (y, z) m"  # a spatial pose's orientation: in the JSON
    header = ["index (unit)", "mean", "min", where, "max", where, "FE rel."]
    rows = []

    def at(entry):
        if not entry.get("at"):
            return "-"
        point = [round(v, 4) + 0.0 for v in entry["at"][:3 if spatial_ else 2]]  # + 0.0: no "-0"
        return "(" + ", ".join(f"{v:.3g}" for v in point) + ")"

    for name in names:
        factor, unit = _unit_shown(name)
        e = {stat: indices[f"{stat}_{name}"] for stat in STATS}
        value = lambda stat: None if e[stat].get("analytic") is None else factor * e[stat]["analytic"]
        rel = [e[s]["relative_difference"] for s in STATS if e[s].get("relative_difference") is not None]
        rows.append([f"{name} ({unit})", num(value("mean"), ".3e"), num(value("min"), ".3e"), at(e["min"]),
                     num(value("max"), ".3e"), at(e["max"]), num(max(rel) if rel else None, ".1e")])
    frac = indices.get("fraction_within_spec")
    if frac:
        rows.append(["within spec (fraction)", num(frac["analytic"], ".3f"), "", "", "", "",
                     num(frac.get("relative_difference"), ".1e")])
    return header, rows


def spatial_global_rows(indices: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Table rows of a spatial study's global indices: index (unit) | mean | min | max | FE vs
    analytic (the largest of the three); where the extremes lie: :func:`spatial_extreme_rows`
    (two tables within 100 columns)."""
    from compare.outputs.table import num

    rows = []
    for name in (key[len("mean_"):] for key in indices if key.startswith("mean_")):
        factor, unit = _unit_shown(name)
        e = {stat: indices[f"{stat}_{name}"] for stat in STATS}
        shown_ = [None if e[stat].get("analytic") is None else factor * e[stat]["analytic"] for stat in STATS]
        rel = [e[s]["relative_difference"] for s in STATS if e[s].get("relative_difference") is not None]
        rows.append([f"{name} ({unit})", *(num(v, ".4e") for v in shown_), num(max(rel) if rel else None, ".1e")])
    frac = indices.get("fraction_within_spec")
    if frac:
        rows.append(["within spec (fraction)", num(frac["analytic"], ".3f"), "", "", num(frac.get("relative_difference"), ".1e")])
    return ["index (unit)", "mean", "min", "max", "FE rel."], rows


def spatial_extreme_rows(indices: dict[str, Any], shown: tuple[str, ...]) -> tuple[list[str], list[list[str]]]:
    """Table rows: index | the point of its min | of its max (analytic model), by the pose
    coordinates ``shown`` (names of x, y, z, rx, ry, rz; m, rotations in deg)."""
    names = ("x", "y", "z", "rx", "ry", "rz")
    picks = [names.index(n) for n in shown]
    where = ", ".join(names[k] + (" deg" if k >= 3 else "") for k in picks)
    where = f"({where})" + ("" if any(k >= 3 for k in picks) else " m")

    def at(entry):
        if not entry.get("at"):
            return "-"
        point = [round(math.degrees(entry["at"][k]) if k >= 3 else entry["at"][k], 6) + 0.0 for k in picks]
        return "(" + ", ".join(f"{v:.4g}" for v in point) + ")"  # + 0.0 above: no "-0"

    rows = [[key[len("mean_"):], at(indices[f"min_{key[len('mean_'):]}"]), at(indices[f"max_{key[len('mean_'):]}"])]
            for key in indices if key.startswith("mean_")]
    return ["index", f"min at {where}", f"max at {where}"], rows


REGIONS = (("circle", "radius"), ("square", "side"), ("sphere", "radius"), ("cube", "side"))
"""The shapes of a regular workspace and the name of their size: a planar map's or a spatial
slice's circle and square, a 3D grid's sphere and cube."""


def regular_rows(rw: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Table rows of JSON ``regular_workspace``: shape (size) | centre | analytic | FE | grid only
    | bounded by; the centre over the map's axes (``axes``: a spatial map's; else y, z), the FE
    size "not computed" where the JSON leaves it None with a ``fem_note``."""
    from compare.outputs.table import num

    axes = rw.get("axes", ("y", "z"))
    header = ["shape (size)", f"centre ({', '.join(axes)}) m", "analytic (m)", "FE", "grid only", "bounded by"]
    rows = []
    for name, key in ((n, k) for n, k in REGIONS if n in rw):
        r = rw[name]
        centre = "-" if not r["centre"] else "(" + ", ".join(f"{c:.4f}" for c in r["centre"]) + ")"
        fem = "not computed" if r.get("fem") is None and "fem_note" in rw else num(r.get("fem"), ".5f")
        rows.append([f"{name} ({key})", centre, num(r[key], ".5f"), fem, num(r["grid_estimate"], ".4f"),
                     r.get("bounded_by") or "-"])
    return header, rows


def spec_line(spec: dict[str, Any]) -> str:
    spatial_ = "worst_case_method" in spec  # a spatial machine's spec: |m| and |(rx, ry, rz)|
    moment, rotation = ("|m|", "|(rx, ry, rz)|") if spatial_ else ("|m_x|", "|dphi|")
    parts = [f"|f| <= {spec['force']:g} N"]
    if spec["moment"] is not None:
        parts.append(f"{moment} <= {spec['moment']:g} N m")
    if spec["max_deflection"] is not None:
        parts.append(f"|dP| <= {spec['max_deflection']:g} m")
    if spec["max_rotation"] is not None:
        parts.append(f"{rotation} <= {math.degrees(spec['max_rotation']):g} deg")
    if spec.get("min_serial_margin") is not None:
        parts.append(f"legs >= {math.degrees(spec['min_serial_margin']):g} deg from serial singularities")
    if spec.get("max_condition") is not None:
        parts.append(f"cond(A) <= {spec['max_condition']:g}")
    source = "" if spec["source"] == "case" else f" ({spec['source']}, no limits)"
    if spec["moment"] is None:  # a point platform: no rotation to homogenize
        return f"spec: {', '.join(parts)}{source};\na point platform: K_h = K (no rotation), no rotational indices"
    if spatial_:
        return (f"spec: {', '.join(parts)}{source};\nhomogenized K with L_c = {spec['length_scale']:g} m; worst cases: "
                f"{spec['worst_case_method']}")
    return (f"spec: {', '.join(parts)}{source};\nhomogenized K with L_c = {spec['length_scale']:g} m")


CSV_TAGS = {"N/m": "N_per_m", "rad": "rad", "N m/rad": "N_m_per_rad", "m/N": "m_per_N", "m": "m", "-": "1",
            "rad/(N m)": "rad_per_N_m"}


def csv_columns(local: dict[str, dict[str, NDArray]]) -> tuple[list[str], list[NDArray]]:
    """One column per local index per model: ``<index>_<unit>_<model>``."""
    names, columns = [], []
    for model, values in local.items():
        for name in values:  # each model's indices in report order (analytic.indices.LOCAL, spatial.LOCAL)
            names.append(f"{name}_{CSV_TAGS[UNITS[name]]}_{model}")
            columns.append(values[name])
    return names, columns
