"""FE-analytic differences of two report model dicts (absolute and relative, per quantity).

A relative difference is |FE - analytic| / |analytic|, with the denominator floored at
``FLOOR`` times the largest analytic value of the same unit (so a quantity that is zero by
symmetry does not divide by zero).  Matrices use the largest entry difference over the largest
entry.  Energy shares are fractions already: only their absolute difference is given.
"""
from __future__ import annotations

from typing import Any

import numpy as np

FLOOR = 1e-9
FORCES = ("F_A", "F_B", "F_Cy")


def _relative(delta: np.ndarray, ref: np.ndarray, scale: float) -> np.ndarray:
    return np.abs(delta) / np.maximum(np.abs(ref), FLOOR * max(scale, 1e-300))


def difference(analytic: dict[str, Any], fem: dict[str, Any]) -> dict[str, Any]:
    """``{"absolute": {...}, "relative": {...}, "max_relative": float}`` of FE against analytic."""
    d_an, d_fe = np.array(analytic["displacement"]), np.array(fem["displacement"])
    dd = d_fe - d_an
    translation_scale = float(np.max(np.abs(d_an[:2])))
    rotation_scale = float(abs(d_an[2])) or translation_scale  # rad vs m: 1 m lever if dphi = 0
    rel_d = np.concatenate([_relative(dd[:2], d_an[:2], translation_scale),
                            _relative(dd[2:], d_an[2:], rotation_scale)])
    f_an = np.array([analytic["joint_forces"][k] for k in FORCES])
    f_fe = np.array([fem["joint_forces"][k] for k in FORCES])
    rel_f = _relative(f_fe - f_an, f_an, float(np.max(np.abs(f_an))))
    out_abs: dict[str, Any] = {"displacement": np.abs(dd).tolist()}
    out_rel: dict[str, Any] = {"displacement": rel_d.tolist()}
    for key in ("compliance", "stiffness"):
        a, f = np.array(analytic[key]), np.array(fem[key])
        out_abs[key] = float(np.max(np.abs(f - a)))
        out_rel[key] = float(np.max(np.abs(f - a)) / np.max(np.abs(a)))
    out_abs["joint_forces"] = dict(zip(FORCES, np.abs(f_fe - f_an).tolist()))
    out_rel["joint_forces"] = dict(zip(FORCES, rel_f.tolist()))
    out_abs["energy_shares"] = {k: abs(fem["energy_shares"][k] - v) for k, v in analytic["energy_shares"].items()}
    worst = max(rel_d.max(), rel_f.max(), out_rel["compliance"], out_rel["stiffness"])
    return {"absolute": out_abs, "relative": out_rel, "max_relative": float(worst)}
