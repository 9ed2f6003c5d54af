"""FE-analytic differences (absolute and relative, per quantity).

A relative difference is |FE - analytic| / |analytic|, with the denominator floored so that a
quantity that is zero by symmetry does not divide rounding noise by zero: translations are
floored at ``FLOOR`` times the translation magnitude hypot(dy, dz) of the same pose, the rotation
at ``FLOOR`` times that magnitude per metre of lever (rad), joint forces at ``FLOOR`` times the
largest joint force of the pose.  Matrices use the largest entry difference over the largest
entry.  Energy shares are fractions already: only their absolute difference is given.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

FLOOR = 1e-6
FORCES = ("F_A", "F_B", "F_Cy")


def relative_displacement_difference(analytic: NDArray, fem: NDArray) -> NDArray[np.float64]:
    """(n, 3) relative differences of (dy, dz, dphi) arrays of shape (n, 3)."""
    a, f = np.atleast_2d(analytic), np.atleast_2d(fem)
    floor = FLOOR * np.hypot(a[:, 0], a[:, 1])[:, None]  # m, and rad per metre of lever
    return np.abs(f - a) / np.maximum(np.maximum(np.abs(a), floor), 1e-300)


def relative_force_difference(analytic: NDArray, fem: NDArray) -> NDArray[np.float64]:
    """(n, 3) relative differences of (F_A, F_B, F_Cy) arrays of shape (n, 3)."""
    a, f = np.atleast_2d(analytic), np.atleast_2d(fem)
    floor = FLOOR * np.abs(a).max(axis=1, keepdims=True)
    return np.abs(f - a) / np.maximum(np.maximum(np.abs(a), floor), 1e-300)


def difference(analytic: dict[str, Any], fem: dict[str, Any]) -> dict[str, Any]:
    """``{"absolute": {...}, "relative": {...}, "max_relative": float}`` of two report model dicts."""
    d_an, d_fe = np.array(analytic["displacement"]), np.array(fem["displacement"])
    f_an = np.array([analytic["joint_forces"][k] for k in FORCES])
    f_fe = np.array([fem["joint_forces"][k] for k in FORCES])
    rel_d = relative_displacement_difference(d_an, d_fe)[0]
    rel_f = relative_force_difference(f_an, f_fe)[0]
    out_abs: dict[str, Any] = {"displacement": np.abs(d_fe - d_an).tolist()}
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
