"""FE-analytic differences (absolute and relative, per quantity).

A relative difference divides |FE - analytic| by the *scale of the quantity over the study*
(one pose, a trajectory or a workspace map), so a value that is zero by symmetry at some point
does not divide rounding noise by (almost) zero:

- dy, dz: by the largest translation of P over the study, max sqrt(dy^2 + dz^2) (m);
- dphi: by the largest of max |dphi| and that translation scale over the platform size L
  (:func:`analytic.geometry.characteristic_length`, the largest distance between two platform
  points) (rad) -- a rotation that is zero everywhere is judged in the units the translations
  give it;
- joint forces F_A, F_B, F_Cy: by the largest |F| over the study (N);
- C and K: at each pose, the largest entry difference over the largest entry.

Where a scale is zero (no load at all) a zero difference is 0 and any other is inf (shown as
"-", and ``--check`` fails).  Energy shares are fractions already: only their absolute
difference is given.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

FORCES = ("F_A", "F_B", "F_Cy")


def _divide(delta: NDArray, scale) -> NDArray[np.float64]:
    scale = np.asarray(scale, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = delta / np.where(scale > 0, scale, 1.0)
    return np.where(scale > 0, out, np.where(delta == 0, 0.0, np.inf))


def displacement_scales(analytic: NDArray, length: float) -> NDArray[np.float64]:
    """(3,) scales of (dy, dz, dphi) over the rows of ``analytic`` (n, 3): m, m, rad; (2,) of
    (dy, dz) for a point platform's rows (n, 2); (6,) of (dx, dy, dz, rx, ry, rz) for a spatial
    machine's (n, 6): the largest |(dx, dy, dz)| for the translations, the largest of the largest
    |(rx, ry, rz)| and that translation over L for the rotations."""
    from compare.casefiles.axes import ROTATIONS, TRANSLATIONS

    a = np.atleast_2d(np.asarray(analytic, dtype=float))
    n = a.shape[1]
    moves, turns = list(TRANSLATIONS[n]), list(ROTATIONS[n])
    translation = float(np.max(np.sqrt(np.sum(a[:, moves] ** 2, axis=1)), initial=0.0))
    out = np.empty(n)
    out[moves] = translation
    if turns:
        rotation = float(np.max(np.sqrt(np.sum(a[:, turns] ** 2, axis=1)), initial=0.0)) if n == 6 else \
            float(np.max(np.abs(a[:, turns[0]]), initial=0.0))
        out[turns] = max(rotation, translation / length)
    return out


def relative_displacement_difference(analytic: NDArray, fem: NDArray, length: float) -> NDArray[np.float64]:
    """(n, 3) relative differences of (dy, dz, dphi) arrays of shape (n, 3), against the study's
    scales (:func:`displacement_scales`)."""
    a, f = np.atleast_2d(analytic), np.atleast_2d(fem)
    return _divide(np.abs(f - a), displacement_scales(a, length))


def relative_force_difference(analytic: NDArray, fem: NDArray) -> NDArray[np.float64]:
    """(n, 3) relative differences of (F_A, F_B, F_Cy) arrays of shape (n, 3), against the
    largest |F| over the study."""
    a, f = np.atleast_2d(analytic), np.atleast_2d(fem)
    return _divide(np.abs(f - a), np.max(np.abs(a), initial=0.0))


def relative_matrix_difference(analytic: NDArray, fem: NDArray) -> NDArray[np.float64]:
    """(n,) largest entry difference over the largest entry, per pose, of (n, 3, 3) matrices."""
    a, f = np.asarray(analytic, dtype=float), np.asarray(fem, dtype=float)
    if a.ndim == 2:
        a, f = a[None], f[None]
    return _divide(np.abs(f - a).max(axis=(1, 2)), np.abs(a).max(axis=(1, 2)))


def study_differences(analytic, fem, length: float) -> dict[str, NDArray[np.float64]]:
    """Every relative difference at every pose of two analyses (StiffnessAnalysis and
    FemAnalysis of the same poses): displacement (n, 3), joint_forces (n, 3), compliance (n,),
    stiffness (n,), and their largest per pose, worst (n,) -- the values of
    :func:`relative_displacement_difference`, :func:`relative_force_difference` and
    :func:`relative_matrix_difference`, computed a column (an entry) at a time on (n,) vectors."""
    a, f = np.atleast_2d(analytic.displacement), np.atleast_2d(fem.displacement)
    out = {"displacement": _by_column(a, f, displacement_scales(a, length))}
    a, f = np.atleast_2d(analytic.joint_forces), np.atleast_2d(fem.joint_forces)
    largest = np.maximum(np.max(a), -np.min(a)) if a.size else 0.0   # max |F| (NaN where one is)
    out["joint_forces"] = _by_column(a, f, np.full(a.shape[1], largest))
    out["compliance"] = _matrix_difference(analytic.compliance, fem.compliance)
    out["stiffness"] = _matrix_difference(analytic.stiffness, fem.stiffness)
    if not len(out["compliance"]):
        out["worst"] = np.zeros(0)
        return out
    worst = out["compliance"].copy()
    for column in (*out["displacement"].T, *out["joint_forces"].T, out["stiffness"]):
        np.maximum(worst, column, out=worst)             # NaN where any is: as np.max
    out["worst"] = worst
    return out


def _by_column(analytic: NDArray, fem: NDArray, scales: NDArray) -> NDArray[np.float64]:
    """(n, m) |FE - analytic| of each column over its scale (:func:`_divide`'s rule)."""
    out = np.empty(np.broadcast_shapes(np.shape(analytic), np.shape(fem)))
    for j, scale in enumerate(np.asarray(scales, dtype=float).tolist()):
        delta = np.abs(fem[:, j] - analytic[:, j])
        out[:, j] = delta / scale if scale > 0 else np.where(delta == 0, 0.0, np.inf)
    return out


def _matrix_difference(analytic: NDArray, fem: NDArray) -> NDArray[np.float64]:
    """:func:`relative_matrix_difference` of (n, k, k) matrices, k <= 3 entry by entry."""
    a, f = np.asarray(analytic, dtype=float), np.asarray(fem, dtype=float)
    if a.ndim != 3 or a.shape != f.shape or a.shape[-1] > 3 or not len(a):
        return relative_matrix_difference(a, f)
    delta, scale = None, None
    for i in range(a.shape[1]):
        for j in range(a.shape[2]):
            d, s = np.abs(f[:, i, j] - a[:, i, j]), np.abs(a[:, i, j])
            if delta is None:
                delta, scale = d, s
            else:
                np.maximum(delta, d, out=delta)
                np.maximum(scale, s, out=scale)
    return _divide(delta, scale)


def difference(analytic: dict[str, Any], fem: dict[str, Any], length: float) -> dict[str, Any]:
    """``{"absolute": {...}, "relative": {...}, "max_relative": float}`` of two report model dicts
    at one pose (the study is that pose)."""
    d_an, d_fe = np.array(analytic["displacement"]), np.array(fem["displacement"])
    forces = tuple(analytic["joint_forces"])  # F_A, F_B, F_Cy (the 2PRR-PPR) or F_1.. (a described machine)
    f_an = np.array([analytic["joint_forces"][k] for k in forces])
    f_fe = np.array([fem["joint_forces"][k] for k in forces])
    rel_d = relative_displacement_difference(d_an, d_fe, length)[0]
    rel_f = relative_force_difference(f_an, f_fe)[0]
    out_abs: dict[str, Any] = {"displacement": np.abs(d_fe - d_an).tolist()}
    out_rel: dict[str, Any] = {"displacement": rel_d.tolist()}
    for key in ("compliance", "stiffness"):
        a, f = np.array(analytic[key]), np.array(fem[key])
        out_abs[key] = float(np.max(np.abs(f - a)))
        out_rel[key] = float(relative_matrix_difference(a, f)[0])
    out_abs["joint_forces"] = dict(zip(forces, np.abs(f_fe - f_an).tolist()))
    out_rel["joint_forces"] = dict(zip(forces, rel_f.tolist()))
    out_abs["energy_shares"] = {k: abs(fem["energy_shares"][k] - v) for k, v in analytic["energy_shares"].items()}
    worst = max(rel_d.max(), rel_f.max(), out_rel["compliance"], out_rel["stiffness"])
    return {"absolute": out_abs, "relative": out_rel, "max_relative": float(worst)}


def study_max_difference(result, names) -> dict[str, Any]:
    """The ``max_difference`` entry of a trajectory or map summary (a
    :class:`compare.studies.sweep.SweepResult` with an FE model and a valid point): the largest
    |FE - analytic| of each deflection component ``names`` (m, rad), the largest relative
    difference and that of each quantity."""
    from compare.models.machine import machine_of

    delta = np.abs(result.fem.displacement - result.analytic.displacement)
    rel = study_differences(result.analytic, result.fem, machine_of(result.case).length_scale)
    return {"absolute": dict(zip(names, delta.max(axis=0).tolist())), "relative": float(rel["worst"].max()),
            "relative_by_quantity": {k: float(np.max(v)) for k, v in rel.items() if k != "worst"}}


def verdict(counts: str, max_difference: dict[str, Any] | None, where: str, names, forces: str) -> str:
    """The answer first: "FE = analytic to 1e-13 ``where`` (largest relative difference over
    ``names``, the ``forces``, C and K); ``counts``." -- or ``counts`` alone without an FE model."""
    from compare.outputs.table import num

    if max_difference is None:
        return counts + "."
    return (f"FE = analytic to {num(max_difference['relative'], '.1e')} {where} (largest relative difference over "
            f"{', '.join(names)}, the {forces}, C and K); {counts}.")
