"""The local stiffness indices of a machine of lower mobility (3-PRS, Delta, Orthoglide, Tricept)
under the case's ``spec:`` and ``indices:`` -- the spatial machines' indices
(:data:`analytic.spatial.indices.LOCAL`, the same names, units and JSON keys as
:func:`compare.studies.indices.local_at_pose`) -- where the machine may carry some wrenches
rigidly (rigid bars, parallelograms, tube: C singular, K not defined).

Defined on the compliance, so kept where K is not: the compliance ellipsoids (eigenvalues of
C_tt and C_rr; 0 where below :data:`RIGID_RTOL` of C's largest, forces scaled by L), the
worst-case deflection and rotation over the spec, and k_trans_min/max, k_rot_min/max (the
inverses of the ellipsoids' semi-axes): infinite where that semi-axis is 0 (a rigid block),
JSON null and named in ``rigid``.  Not defined, so NaN (null, named in ``undefined``) where a
direction is rigid: the indices of K -- the held stiffnesses k_trans_held_*, k_rot_held_* and
the homogenized K's kh_min, kh_max, kh_condition -- and, where C_rr is singular, the coupled
compliance (it needs C_rr^-1).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from analytic.spatial import indices as spatial

from compare.casefiles.case import Case
from compare.studies.indices import SCALED_BY, UNITS, length_of, spec_of

RIGID_RTOL = 1e-12
"""An eigenvalue of the scaled C below this times its largest: a wrench carried rigidly."""
ON_K = ("k_trans_held_min", "k_trans_held_max", "k_rot_held_min", "k_rot_held_max", "kh_min", "kh_max",
        "kh_condition")
"""The indices of K: not defined where the machine carries a wrench rigidly."""
INVERSES = {"k_trans_min": ("translational", 0), "k_trans_max": ("translational", 2),
            "k_rot_min": ("rotational", 0), "k_rot_max": ("rotational", 2)}
"""The stiffnesses that are 1 / a semi-axis of a compliance ellipsoid (block, index largest first)."""
RIGID_NOTE = ("infinite: the machine carries that direction rigidly (rigid parts); shown null, never a number")
UNDEFINED_NOTE = ("not defined: K does not exist where some wrench is carried rigidly (the coupled compliance needs "
                  "C_rr^-1: not where a rotation is rigid)")


def rigid_directions(C: NDArray, length: float) -> NDArray[np.bool_]:
    """(n,) whether C (n, 6, 6) maps some wrench (forces times ``length`` m against moments) to
    no motion (the report's ``rigid_wrenches`` test)."""
    D = np.array([1.0] * 3 + [length] * 3)
    w = np.linalg.eigvalsh(D[:, None] * C * D[None, :]) if len(C) else np.zeros((0, 6))
    return w[:, 0] <= RIGID_RTOL * np.maximum(np.abs(w[:, -1]), np.finfo(float).tiny)


def local_indices(C: ArrayLike, force: float, moment: float, length: float,
                  K: ArrayLike | None = None) -> dict[str, NDArray]:
    """Every index of :data:`analytic.spatial.indices.LOCAL`, each (n,), from C (n, 6, 6) (m/N,
    rad/(N m); rows dx .. rz, columns fx .. mz) under |f| <= ``force`` N, |m| <= ``moment`` N m,
    with L = ``length`` m for the homogenized K; ``K`` (n, 6, 6) the model's own stiffness (NaN
    where rigid), default C^-1 where no direction is rigid.  Rigid blocks give inf (module
    docstring), the indices of K NaN where K is not defined; a pose whose C is not finite: NaN."""
    C = np.asarray(C, dtype=float)
    C = 0.5 * (C + np.swapaxes(C, 1, 2))
    finite = np.all(np.isfinite(C), axis=(1, 2))
    out = {name: np.full(len(C), np.nan) for name in spatial.LOCAL}
    if not finite.any():
        return out
    Cf = C[finite]
    rigid = rigid_directions(Cf, length)
    Kf = np.full_like(Cf, np.nan)
    if K is not None:
        Kf = np.asarray(K, dtype=float)[finite]
    elif (~rigid).any():
        Kf[~rigid] = np.linalg.inv(Cf[~rigid])
    has_K = np.all(np.isfinite(Kf), axis=(1, 2)) & ~rigid
    scale = _largest_scaled(Cf, length)
    _, cr = _block_eigenvalues(Cf)
    rot_rigid = cr[:, 2] * length**2 <= _rtol() * scale  # C_rr singular: C_rr^-1 (coupled compliance) undefined
    values = {name: np.full(len(Cf), np.nan) for name in spatial.LOCAL}
    safe = ~rot_rigid
    if safe.any():
        for name, v in spatial.local_indices(Cf[safe], np.where(has_K[safe, None, None], Kf[safe], np.eye(6)), force,
                                             moment, length).items():
            values[name][safe] = v
    if rot_rigid.any():
        for name, v in _compliance_indices(Cf[rot_rigid], force, moment).items():
            values[name][rot_rigid] = v
    for prefix, factor in (("", 1.0), ("rot_", length**2)):  # a rigid semi-axis is 0, not its rounding
        for axis in ("major", "middle", "minor"):
            name = f"{prefix}ellipsoid_{axis}"
            values[name] = np.where(np.abs(values[name]) * factor <= _rtol() * scale, 0.0, values[name])
    for name, (block, k) in INVERSES.items():
        semi = values[{"translational": "ellipsoid_", "rotational": "rot_ellipsoid_"}[block]
                      + ("major" if k == 0 else "minor")]
        zero = semi * (1.0 if block == "translational" else length**2) <= _rtol() * scale
        values[name] = np.where(zero, np.inf, values[name])
    for name in ON_K:
        values[name] = np.where(has_K, values[name], np.nan)
    for name in spatial.LOCAL:
        out[name][finite] = values[name]
    return out


def _block_eigenvalues(C: NDArray) -> tuple[NDArray, NDArray]:
    """The eigenvalues (n, 3), largest first, of C_tt and C_rr."""
    e = spatial.ellipsoids(C)
    return e["translational"][0], e["rotational"][0]


def _compliance_indices(C: NDArray, force: float, moment: float) -> dict[str, NDArray]:
    """The indices of C alone (module docstring) where C_rr is singular: the ellipsoids, the
    worst cases, the inverses of the semi-axes (inf where 0)."""
    from analytic.spatial.worst_case import worst_deflection_rotation

    ct, cr = _block_eigenvalues(C)
    deflection, rotation = worst_deflection_rotation(C, force, moment)
    out = {f"{prefix}ellipsoid_{axis}": c[:, k] for prefix, c in (("", ct), ("rot_", cr))
           for k, axis in enumerate(("major", "middle", "minor"))}
    with np.errstate(divide="ignore"):
        out.update({"k_trans_min": 1.0 / ct[:, 0], "k_trans_max": 1.0 / ct[:, 2], "k_rot_min": 1.0 / cr[:, 0],
                    "k_rot_max": 1.0 / cr[:, 2]})
    out["worst_deflection"] = np.where(deflection.certified, deflection.value, np.nan)
    out["worst_rotation"] = np.where(rotation.certified, rotation.value, np.nan)
    return out


def _rtol() -> float:
    return RIGID_RTOL


def _largest_scaled(C: NDArray, length: float) -> NDArray:
    D = np.array([1.0] * 3 + [length] * 3)
    return np.maximum(np.abs(np.linalg.eigvalsh(D[:, None] * C * D[None, :])[:, -1]), np.finfo(float).tiny)


def of_case(case: Case, C: ArrayLike, K: ArrayLike | None = None) -> dict[str, NDArray]:
    """:func:`local_indices` under the case's spec (or its wrench's magnitudes) and L_c."""
    s = spec_of(case)
    return local_indices(C, s.force, s.moment, length_of(case), K)


def within_spec(case: Case, C: ArrayLike) -> NDArray[np.bool_]:
    """(n,) where the certified worst-case deflection and rotation of C stay within the spec's
    limits (a pose whose C is not finite, or whose worst case is not certified, is not within)."""
    s = spec_of(case)
    C = np.asarray(C, dtype=float)
    finite = np.all(np.isfinite(C), axis=(1, 2))
    ok = np.zeros(len(C), dtype=bool)
    if finite.any():
        deflection, rotation = spatial.within(np.nan_to_num(C[finite]), s.force, s.moment, s.max_deflection,
                                              s.max_rotation)
        ok[finite] = deflection & rotation
    return ok


def limited(case: Case) -> bool:
    """Whether the case's spec limits the deflection or the rotation."""
    s = spec_of(case)
    return s.max_deflection is not None or s.max_rotation is not None


def local_at_pose(case: Case, models: dict[str, tuple[NDArray, NDArray | None]]) -> dict[str, Any]:
    """JSON ``indices`` of a pose report, as a spatial machine's
    (:func:`compare.studies.indices.local_at_pose`): per index {analytic, fem,
    relative_difference, unit}; ``within_spec`` where the spec has limits; ``rigid`` and
    ``undefined``: the indices shown null because they are infinite or not defined (module
    docstring).  ``models``: name -> (C (1, 6, 6), K (1, 6, 6) or None)."""
    values = {name: of_case(case, C, K) for name, (C, K) in models.items()}
    out: dict[str, Any] = {}
    rigid, undefined = set(), set()
    for name in spatial.LOCAL:
        entry: dict[str, Any] = {}
        for model, v in values.items():
            x = float(v[name][0])
            if math.isinf(x):
                rigid.add(name)
            elif math.isnan(x) and name in ON_K + ("coupled_compliance",):
                undefined.add(name)
            entry[model] = x if math.isfinite(x) else None
        a, f = entry.get("analytic"), entry.get("fem")
        scale = values["analytic"][SCALED_BY.get(name, name)][0]
        entry["relative_difference"] = (abs(f - a) / abs(scale) if a is not None and f is not None and scale
                                        and math.isfinite(scale) else None)
        entry["unit"] = UNITS[name]
        out[name] = entry
    if limited(case):
        out["within_spec"] = {m: bool(within_spec(case, C)[0]) for m, (C, _) in models.items()} | {"unit": "-"}
    out["rigid"] = {"indices": sorted(rigid), "note": RIGID_NOTE} if rigid else None
    out["undefined"] = {"indices": sorted(undefined), "note": UNDEFINED_NOTE} if undefined else None
    return out


def index_table(indices: dict[str, Any], fmt) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of the report's ``indices`` (``fmt`` formats a number or None): one row per
    index, its value in each model, the relative difference; rigid ones shown "rigid"."""
    models = [m for m in ("analytic", "fem") if m in indices.get("k_trans_min", {})]
    rigid = set((indices.get("rigid") or {}).get("indices", ()))
    rows = []
    for name in spatial.LOCAL:
        e = indices[name]
        cells = ["rigid" if e[m] is None and name in rigid else fmt(e[m]) for m in models]
        rows.append([f"{name} ({e['unit']})", *cells, fmt(e["relative_difference"])])
    if "within_spec" in indices:
        rows.append(["within_spec", *("yes" if indices["within_spec"][m] else "no" for m in models), ""])
    return ["index", *models, "relative"], rows
