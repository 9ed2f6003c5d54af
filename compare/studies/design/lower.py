"""A design study over a machine of lower mobility (3-PRS, Delta, Orthoglide, Tricept;
:mod:`compare.models.lower`): one design's sweep through both models
(:func:`compare.studies.lower_sweep.run_lower_sweep`), its local indices from each model's 6x6
compliance C at P, and the row's global values.

The indices (each per pose, then ``mean``, ``min``, ``max`` over the valid poses, per model):

==========================  =========  ======================================================
index                       unit       definition
==========================  =========  ======================================================
k_trans_min, _max           N/m        1 / eigenvalues of C_tt (the spatial machines' index:
                                       P's stiffness with the platform free to rotate)
k_rot_min, _max             N m/rad    1 / eigenvalues of C_rr (rotations: constrained
                                       directions of a Delta, partly of a 3-PRS)
ellipsoid_*, rot_ellipsoid_*  m/N, rad/(N m)  eigenvalues of C_tt, C_rr (largest first)
worst_deflection            m          max |dP| over |f| <= F, |m| <= M (F, M the case's
                                       wrench's: :func:`compare.studies.lower_indices.spec_of`)
worst_rotation              rad        max |(rx, ry, rz)| over the same wrenches
k_actuated_min, _max        N/m        eigenvalues of K_a = (W_a^T C W_a)^-1: the drives' unit
                                       line forces (:func:`analytic.spatial.lower.direction_blocks`)
k_constrained_min, _max     N/m        1 / eigenvalues of W_f^T C W_f over the constraint
                                       wrenches that are forces (3-PRS: along the revolute axes;
                                       Tricept: the central leg's two)
k_constrained_rot_min, _max N m/rad    the same over the constraint couples (Delta: about each
                                       parallelogram's normal; Tricept: the central leg's one)
==========================  =========  ======================================================

Both models use the analytic model's unit wrenches (the geometry at the pose is the same).  A
block that is rigid (C = 0 along it) gives an infinite stiffness, as the spatial machines' ``k``
indices do.  The columns of a machine that has no constraint force (a Delta) or couple (a 3-PRS)
are not in its study.  ``largest_parasitic_<name>`` (m or rad): the largest |dependent
coordinate| over the valid poses (the legs set it: 3-PRS x, y, rz; Delta and Tricept rx, ry, rz).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import MOBILITY_DEPENDENT_NAMES
from compare.studies.indices import STATS

CONSTRAINTS = {"3-PRS": ("force",), "Delta": ("couple",), "Tricept": ("force", "couple")}
"""The kinds of constraint wrench each machine kind's legs exert (their W_c columns)."""
DEPENDENT = MOBILITY_DEPENDENT_NAMES
"""The coordinates the legs set, per machine kind (3-PRS: x, y, rz; Delta, Tricept: rx, ry, rz)."""
BASE_INDICES = ("k_trans_min", "k_trans_max", "k_rot_min", "k_rot_max", "ellipsoid_major", "ellipsoid_middle",
                "ellipsoid_minor", "rot_ellipsoid_major", "rot_ellipsoid_middle", "rot_ellipsoid_minor",
                "worst_deflection", "worst_rotation", "k_actuated_min", "k_actuated_max")
BY_KIND = {"force": ("k_constrained_min", "k_constrained_max"),
           "couple": ("k_constrained_rot_min", "k_constrained_rot_max")}
UNITS = {"k_actuated_min": "N/m", "k_actuated_max": "N/m", "k_constrained_min": "N/m", "k_constrained_max": "N/m",
         "k_constrained_rot_min": "N m/rad", "k_constrained_rot_max": "N m/rad"}
"""The units of the indices only machines of lower mobility have (the others: compare.studies.indices.UNITS)."""


def kind_of(case) -> str:
    """The kind ("3-PRS", "Delta", "Tricept") of a case's machine of lower mobility, through the
    machine interface (compare.models.machine.machine_of)."""
    from compare.models.machine import machine_of

    return machine_of(case).description()["kind"]


def index_names(kind: str) -> tuple[str, ...]:
    """The local indices of a machine ``kind`` ("3-PRS", "Delta", "Tricept"), in column order."""
    return BASE_INDICES + tuple(n for k in CONSTRAINTS[kind] for n in BY_KIND[k])


def lower_columns(kind: str, models) -> list[str]:
    """The result columns of a study over a machine ``kind`` after its parameters and status
    columns (:func:`compare.studies.design.columns.columns`)."""
    out = ["fem_vs_analytic_max"] if len(models) == 2 else []
    out += [f"{stat}_{name}_{model}" for model in models for name in index_names(kind) for stat in STATS]
    return out + [f"largest_parasitic_{name}" for name in DEPENDENT[kind]]


def every_column() -> list[str]:
    """Every column a lower-mobility study can compute (the names no parameter may take)."""
    seen: list[str] = []
    for kind in CONSTRAINTS:
        seen += [c for c in lower_columns(kind, ("analytic", "fem")) if c not in seen]
    return seen


def _inverse_eigenvalues(S: NDArray) -> NDArray:
    """(n, m) 1 / eigenvalues of the symmetric blocks S (n, m, m), smallest stiffness first."""
    with np.errstate(divide="ignore"):
        return 1.0 / np.linalg.eigvalsh(S)[:, ::-1]


def local_indices(compliance: NDArray, actuation: NDArray, constraint: NDArray, wrench: NDArray,
                  kind: str) -> dict[str, NDArray]:
    """The indices of the module docstring, each (n,), from C (n, 6, 6) at P, the unit wrenches
    W_a, W_c (n, 6, 3) and the case's ``wrench`` (6,) (its force and moment magnitudes bound
    the worst cases)."""
    from analytic.spatial.indices import ellipsoids
    from analytic.spatial.worst_case import worst_deflection_rotation
    from compare.studies.lower_indices import spec_of

    C = np.asarray(compliance, dtype=float)
    C = 0.5 * (C + np.swapaxes(C, 1, 2))
    e = ellipsoids(C)
    ct, cr = e["translational"][0], e["rotational"][0]
    force, moment = spec_of(wrench)
    deflection, rotation = worst_deflection_rotation(C, force, moment)
    with np.errstate(divide="ignore"):
        out = {"k_trans_min": 1.0 / ct[:, 0], "k_trans_max": 1.0 / ct[:, 2],
               "k_rot_min": 1.0 / cr[:, 0], "k_rot_max": 1.0 / cr[:, 2],
               "ellipsoid_major": ct[:, 0], "ellipsoid_middle": ct[:, 1], "ellipsoid_minor": ct[:, 2],
               "rot_ellipsoid_major": cr[:, 0], "rot_ellipsoid_middle": cr[:, 1], "rot_ellipsoid_minor": cr[:, 2],
               "worst_deflection": np.where(deflection.certified, deflection.value, np.nan),
               "worst_rotation": np.where(rotation.certified, rotation.value, np.nan)}
    Wa, Wc = np.asarray(actuation, dtype=float), np.asarray(constraint, dtype=float)
    ka = _inverse_eigenvalues(np.swapaxes(Wa, 1, 2) @ C @ Wa)
    out["k_actuated_min"], out["k_actuated_max"] = ka[:, 0], ka[:, -1]
    couple = np.linalg.norm(Wc[0, :3, :], axis=0) == 0.0  # a constraint couple has no force part
    for which, pick in (("force", ~couple), ("couple", couple)):
        if which not in CONSTRAINTS[kind]:
            continue
        W = Wc[:, :, pick]
        k = _inverse_eigenvalues(np.swapaxes(W, 1, 2) @ C @ W)
        low, high = BY_KIND[which]
        out[low], out[high] = k[:, 0], k[:, -1]
    return out


def lower_sweep(case, with_fem: bool):
    """:func:`compare.studies.lower_sweep.run_lower_sweep`, without the FE model where
    ``with_fem`` is False (a study of the analytic model alone)."""
    from compare.models.lower import LowerMobilityModel
    from compare.studies.lower_sweep import LowerSweep, run_lower_sweep

    if with_fem:
        return run_lower_sweep(case)
    machine = LowerMobilityModel(case)
    poses = case.study.poses
    reasons = machine.reasons(machine.solve(poses))
    valid = np.array([not why for why in reasons], dtype=bool)
    analytic = machine.analyze(poses[valid]) if valid.any() else None
    return LowerSweep(case, poses, valid, reasons, analytic, None)


def sweep_local(sweep) -> dict[str, dict[str, NDArray]]:
    """{model: {index: (n_valid,)}} of a lower sweep with a valid pose."""
    a, kind = sweep.analytic, kind_of(sweep.case)
    models = {"analytic": a.compliance, **({"fem": sweep.fem.compliance} if sweep.fem is not None else {})}
    return {m: local_indices(C, a.actuation, a.constraint, sweep.case.wrench, kind) for m, C in models.items()}


def _stat(values: NDArray, stat: str) -> float:
    finite = values[~np.isnan(values)]  # an infinite stiffness (a rigid block) counts
    if not finite.size:
        return math.nan
    if stat == "mean":
        return math.fsum(finite.tolist()) / finite.size  # exactly rounded: any point order
    return float(finite.min() if stat == "min" else finite.max())


def measure(sweep, models) -> dict[str, float]:
    """The row's numbers of a lower ``sweep`` with at least one valid pose."""
    from compare.casefiles.axes import POSE_NAMES
    from compare.studies.lower_sweep import differences

    out: dict[str, float] = {}
    for model, values in sweep_local(sweep).items():
        if model not in models:
            continue
        for name, v in values.items():
            for stat in STATS:
                out[f"{stat}_{name}_{model}"] = _stat(v, stat)
    if len(models) == 2:
        diff = differences(sweep)
        out["fem_vs_analytic_max"] = math.nan if diff is None else float(diff["worst"].max())
    for name in DEPENDENT[kind_of(sweep.case)]:
        out[f"largest_parasitic_{name}"] = float(np.abs(sweep.analytic.poses[:, POSE_NAMES[6].index(name)]).max())
    return out


def measured_row(row: dict[str, Any], case, models, ok_text: str, no_pose) -> dict[str, Any]:
    """Fill ``row`` (the design's, its columns NaN) from the design's ``case``; its status
    ``ok_text`` where a pose is valid, else ``no_pose(the first pose's reason)`` (the
    evaluator's texts: compare.studies.design.evaluate)."""
    sweep = lower_sweep(case, "fem" in models)
    ok = bool(sweep.valid.any())
    row.update(status=ok_text if ok else no_pose(sweep.reasons[0]), poses=len(sweep.poses),
               valid_poses=int(sweep.valid.sum()))
    if ok:
        row.update(measure(sweep, models))
    return row
