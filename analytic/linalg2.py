"""Closed-form 2x2 linear algebra vectorized over a leading axis, and the dispatch of
:func:`inv_and_condition` to it or to its 3x3 twin (:mod:`analytic.linalg3`) by the matrices'
size -- the DOF count of a planar machine (2: a point platform; 3: a rigid platform)."""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .linalg3 import det3, inv3_and_condition
from .precision import real_array


def det2(M: NDArray) -> NDArray[np.float64]:
    """Determinants ad - bc of (n, 2, 2) matrices."""
    m = real_array(M)
    return m[:, 0, 0] * m[:, 1, 1] - m[:, 0, 1] * m[:, 1, 0]


def inv2_and_condition(M: NDArray) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Inverses (adjugate over the determinant) and 2-norm condition numbers of (n, 2, 2) matrices.

    With s = sum of the squared entries and |det|: sigma_max^2 + sigma_min^2 = s and
    sigma_max sigma_min = |det|, so cond = sigma_max / sigma_min = (s + sqrt(s^2 - 4 det^2)) /
    (2 |det|) -- inf where M is singular.

    Examples
    --------
    >>> inv, cond = inv2_and_condition(np.array([[[2.0, 0.0], [0.0, 0.5]]]))
    >>> bool(np.allclose(inv[0], [[0.5, 0.0], [0.0, 2.0]])), float(cond[0])
    (True, 4.0)
    """
    m = real_array(M)
    a, b, c, d = m[:, 0, 0], m[:, 0, 1], m[:, 1, 0], m[:, 1, 1]
    det = det2(m)
    adj = np.stack([np.stack([d, -b], axis=-1), np.stack([-c, a], axis=-1)], axis=-2)
    s = a * a + b * b + c * c + d * d
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        inv = adj / det[:, None, None]
        root = np.sqrt(np.maximum(s * s - 4.0 * det * det, 0.0))
        cond = np.where(det != 0, (s + root) / (2.0 * np.abs(det)), np.inf)
    return inv, np.where(np.isfinite(cond), cond, np.inf).astype(float)


def inv_and_condition(M: NDArray, length: float | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Inverses and 2-norm condition numbers of (n, k, k) matrices, k = 2 or 3.

    ``length`` (m) makes a 3x3 force matrix's moment row dimensionless before its condition
    number (:func:`analytic.linalg3.inv3_and_condition`); a 2x2 force matrix (a point platform)
    has force rows only, so its condition number is scale-free as it is and ``length`` is unused.
    """
    size = np.shape(M)[-1]
    if size == 2:
        return inv2_and_condition(M)
    if size == 3:
        return inv3_and_condition(M, length)
    raise ValueError(f"closed-form inverses of 2x2 or 3x3 matrices only, got {np.shape(M)}")


def det(M: NDArray) -> NDArray[np.float64]:
    """Determinants of (n, k, k) matrices, k = 2 (ad - bc) or 3 (:func:`analytic.linalg3.det3`).

    Examples
    --------
    >>> float(det(np.array([[[2.0, 1.0], [3.0, 4.0]]]))[0])
    5.0
    """
    size = np.shape(M)[-1]
    if size == 2:
        return det2(M)
    if size == 3:
        return det3(M)
    raise ValueError(f"closed-form determinants of 2x2 or 3x3 matrices only, got {np.shape(M)}")
