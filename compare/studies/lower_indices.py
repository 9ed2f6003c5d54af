"""The stiffness indices of a machine of lower mobility at its pose, from the 6x6 compliance C at P
(rows dx .. rz, columns fx .. mz) of one model: always defined, also where the machine carries
some wrenches rigidly and K is not (C is then singular, its rigid directions give 0).

- ``C_translational`` C_tt (3, 3) m/N and ``C_rotational`` C_rr (3, 3) rad/(N m): the blocks of C;
- ``principal_compliances``: their eigenvalues, largest first (the semi-axes of the compliance
  ellipsoids {C_tt f : |f| = 1 N} and {C_rr m : |m| = 1 N m}), and their unit directions in the
  ground axes, one row per eigenvalue (:func:`analytic.spatial.indices.ellipsoids`);
- ``spec``: the force F = |(fx, fy, fz)| (N) and moment M = |(mx, my, mz)| (N m) of the case's
  wrench, and how the worst cases are found;
- ``worst_deflection`` (m) = max |dP| and ``worst_rotation`` (rad) = max |(rx, ry, rz)| over every
  wrench with |f| <= F and |m| <= M (:func:`analytic.spatial.worst_case.worst_deflection_rotation`:
  a closed form where F or M is 0, else a certified maximum), with the unit direction of that
  motion; null where the maximum is not certified (never an uncertified number).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from analytic.spatial.indices import ellipsoids
from analytic.spatial.worst_case import RTOL, worst_deflection_rotation

UNITS = {"translational": "m/N", "rotational": "rad/(N m)"}


def spec_of(wrench: ArrayLike) -> tuple[float, float]:
    """(F (N), M (N m)): the magnitudes of the force and the moment of ``wrench`` (6,) fx .. mz."""
    w = np.asarray(wrench, dtype=float).reshape(6)
    return float(np.linalg.norm(w[:3])), float(np.linalg.norm(w[3:]))


def pose_indices(compliance: ArrayLike, wrench: ArrayLike, spec: tuple[float, float] | None = None) -> dict[str, Any]:
    """The JSON-ready indices of the module docstring for C ``compliance`` (6, 6) and the spec of
    ``wrench`` (6,) (:func:`spec_of`) -- or ``spec`` (F N, M N m), the case's ``spec:`` where it
    gives one."""
    C = np.asarray(compliance, dtype=float)
    if C.shape != (6, 6):
        raise ValueError(f"the compliance must be (6, 6), got {C.shape}")
    S = 0.5 * (C + C.T)
    force, moment = spec_of(wrench) if spec is None else (float(spec[0]), float(spec[1]))
    principal = {name: {"values": w[0].tolist(), "directions": V[0].T.tolist(), "unit": UNITS[name]}
                 for name, (w, V) in ellipsoids(S[None]).items()}
    deflection, rotation = worst_deflection_rotation(S[None], force, moment)
    out: dict[str, Any] = {
        "C_translational": S[:3, :3].tolist(), "C_rotational": S[3:, 3:].tolist(),
        "principal_compliances": principal,
        "spec": {"force": force, "moment": moment, "worst_case_method": _method(deflection.method)},
    }
    for key, worst in (("worst_deflection", deflection), ("worst_rotation", rotation)):
        ok = bool(worst.certified[0])
        out[key] = float(worst.value[0]) if ok else None
        out[f"{key}_direction"] = worst.direction[0].tolist() if ok else None
    return out


def _method(method: str) -> str:
    if method == "closed form":
        return "closed form (F or M is zero: the largest singular value of one compliance block)"
    return f"certified maximum (within {RTOL:g} relative of a proven upper bound; analytic/spatial/worst_case.py)"


def index_rows(indices: dict[str, Any], fmt) -> list[list[str]]:
    """Table rows (quantity, value, direction x, y, z) of ``indices`` for the text and Markdown
    reports (the worst rotation in degrees, labelled); ``fmt`` formats a number or None."""
    rows = []
    for name, p in indices["principal_compliances"].items():
        for k, (v, d) in enumerate(zip(p["values"], p["directions"])):
            rows.append([f"{name} compliance {k + 1} ({p['unit']})", fmt(v), *(fmt(x) for x in d)])
    for key, unit, factor in (("worst_deflection", "m", 1.0), ("worst_rotation", "deg", 180 / math.pi)):
        d, v = indices[f"{key}_direction"] or [None] * 3, indices[key]
        rows.append([f"{key.replace('_', ' ')} ({unit})", fmt(None if v is None else factor * v), *(fmt(x) for x in d)])
    return rows


def index_csv_rows(indices: dict[str, Any]) -> list[tuple[str, float | None, str]]:
    """(quantity, value, unit) rows of ``indices`` for the long CSV; a value None is left out."""
    rows: list[tuple[str, float | None, str]] = []
    for name, p in indices["principal_compliances"].items():
        for k, (v, d) in enumerate(zip(p["values"], p["directions"])):
            rows.append((f"compliance_{name}_{k + 1}", v, p["unit"]))
            rows += [(f"compliance_{name}_{k + 1}_direction_{a}", x, "") for a, x in zip("xyz", d)]
    for key, unit in (("worst_deflection", "m"), ("worst_rotation", "rad")):
        if indices[key] is not None:
            rows.append((key, indices[key], unit))
            rows += [(f"{key}_direction_{a}", x, "") for a, x in zip("xyz", indices[f"{key}_direction"])]
    rows += [("spec_force", indices["spec"]["force"], "N"), ("spec_moment", indices["spec"]["moment"], "N m")]
    return rows
