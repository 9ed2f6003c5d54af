"""Closed-form inverse kinematics of one actuated joint that carries a rod's proximal end onto a
sphere about the rod's distal end, vectorized over poses (the PRS, P-Pa and R-Pa legs).

- A slider on a rail (unit e through G): the proximal end at G + q e, the distal one at
  G + w, |w - q e| = l gives q = e.w + sign sqrt(l^2 - |w - (e.w) e|^2); out of reach where the
  distance of the rail's line from G + w exceeds l (shortfall = that distance - l, m), a serial
  singularity where it equals l (the rod normal to the rail).
- A crank about the unit axis a through B, its end at B + r (cos q c0 + sin q (a x c0)), the
  distal end at B + w: alpha cos q + beta sin q = gamma, alpha = r w.c0, beta = r w.(a x c0),
  gamma = (|w|^2 + r^2 - l^2) / 2, so q = atan2(beta, alpha) + sign arccos(gamma / rho),
  rho = hypot(alpha, beta); out of reach where |gamma| > rho (shortfall (|gamma| - rho) / r, m),
  a serial singularity at equality (the rod in the plane of the crank and its axis).

(The same closed forms as the PUS and RUS legs of :mod:`analytic.spatial.kinematics`.)
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

REACH, SERIAL = 1, 2
"""Why codes: out of reach, a serial singularity (0: reached)."""
SERIAL_RTOL = 1e-9
"""|shortfall| below this times the rod length counts as a serial singularity."""


def slider_travel(w: NDArray, rail: NDArray, rod: float, sign: float) -> tuple[NDArray, NDArray]:
    """(q (n,) m, shortfall (n,) m) of a slider on the unit ``rail`` (3,) for distal points
    ``w`` (n, 3) relative to the rail's origin; NaN q where out of reach."""
    along = w @ rail
    across = np.sqrt(np.maximum(np.einsum("ij,ij->i", w, w) - along * along, 0.0))
    with np.errstate(invalid="ignore"):
        q = along + sign * np.sqrt(rod * rod - across * across)
    return q, across - rod


def crank_angle(w: NDArray, axis: NDArray, zero: NDArray, crank: float, rod: float,
                sign: float) -> tuple[NDArray, NDArray, NDArray]:
    """(q (n,) rad, shortfall (n,) m, the crank's end relative to B (n, 3) m) of a crank about
    the unit ``axis`` (3,), zero direction ``zero`` (3,), for distal points ``w`` (n, 3)
    relative to B."""
    c1 = np.cross(axis, zero)
    alpha, beta = crank * (w @ zero), crank * (w @ c1)
    gamma = (np.einsum("ij,ij->i", w, w) + crank * crank - rod * rod) / 2
    rho = np.hypot(alpha, beta)
    with np.errstate(invalid="ignore", divide="ignore"):
        q = np.arctan2(beta, alpha) + sign * np.arccos(gamma / rho)
    end = crank * (np.cos(q)[:, None] * zero + np.sin(q)[:, None] * c1)
    return q, (np.abs(gamma) - rho) / crank, end


def why_codes(shortfall: NDArray, rod: float) -> NDArray:
    """(n,) 0 reached, REACH out of reach, SERIAL a serial singularity."""
    return np.where(shortfall > SERIAL_RTOL * rod, REACH, np.where(shortfall >= -SERIAL_RTOL * rod, SERIAL, 0))


def unit(v: NDArray) -> NDArray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def line_wrench(direction: NDArray, through: NDArray, at: NDArray) -> NDArray:
    """(n, 6) the unit force along ``direction`` (n, 3) through ``through`` (n, 3), at ``at``
    (n, 3): (f, (through - at) x f)."""
    return np.concatenate([direction, np.cross(through - at, direction)], axis=-1)


def smallest_singular_ratio(W: NDArray, length: float) -> NDArray:
    """(n,) s_min / s_max of the wrenches ``W`` (n, 6, k), forces times ``length``: 0 where they
    are dependent."""
    scale = np.array([length] * 3 + [1.0] * 3)
    s = np.linalg.svd(scale[:, None] * np.nan_to_num(W), compute_uv=False)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(s[:, 0] > 0, s[:, -1] / np.where(s[:, 0] > 0, s[:, 0], 1.0), 0.0)
