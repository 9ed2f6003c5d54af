"""Closed-form 3x3 linear algebra vectorized over a leading axis.

numpy's batched ``inv`` and ``svd`` call LAPACK once per 3x3 matrix; for a million poses the
closed forms below, computed entry by entry on contiguous arrays, are several times faster and
as accurate for the well-conditioned matrices the model accepts (cond(A) <= 1e6).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .precision import real_array


def _entries(M: NDArray) -> NDArray[np.float64]:
    """(3, 3, n) contiguous copy of (n, 3, 3) matrices: each entry a contiguous vector (float64, or
    long double where ``M`` is)."""
    return np.ascontiguousarray(np.moveaxis(real_array(M), 0, -1))


def _inv(m: NDArray) -> NDArray[np.float64]:
    a, b, c = m[0]
    d, e, f = m[1]
    g, h, i = m[2]
    out = np.empty_like(m)
    out[0, 0] = e * i - f * h
    out[0, 1] = c * h - b * i
    out[0, 2] = b * f - c * e
    out[1, 0] = f * g - d * i
    out[1, 1] = a * i - c * g
    out[1, 2] = c * d - a * f
    out[2, 0] = d * h - e * g
    out[2, 1] = b * g - a * h
    out[2, 2] = a * e - b * d
    det = a * out[0, 0] + b * out[1, 0] + c * out[2, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        out /= det
    return out


def inv3(M: NDArray) -> NDArray[np.float64]:
    """Inverses of (n, 3, 3) matrices by the adjugate (inf/nan where singular).

    Examples
    --------
    >>> A = np.array([[[2.0, 0, 0], [0, 4, 0], [1, 0, 1]]])
    >>> bool(np.allclose(inv3(A) @ A, np.eye(3)))
    True
    """
    return np.moveaxis(_inv(_entries(M)), -1, 0)


def det3(M: NDArray) -> NDArray[np.float64]:
    """Determinants of (n, 3, 3) matrices (the rule of Sarrus, entry by entry).

    Examples
    --------
    >>> float(det3(np.array([[[2.0, 0, 0], [0, 4, 0], [1, 0, 1]]]))[0])
    8.0
    """
    (a, b, c), (d, e, f), (g, h, i) = _entries(M)
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


def _largest_eigenvalue_gram(m: NDArray) -> NDArray[np.float64]:
    """Largest eigenvalue of m^T m for (3, 3, n) entries (trigonometric closed form, Smith 1961)."""
    c0, c1, c2 = m[:, 0], m[:, 1], m[:, 2]  # columns, each (3, n)

    def dot(a, b):  # the three terms added in sum(0)'s order, without its reduction's overhead
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

    s00, s11, s22 = dot(c0, c0), dot(c1, c1), dot(c2, c2)
    s01, s02, s12 = dot(c0, c1), dot(c0, c2), dot(c1, c2)
    q = (s00 + s11 + s22) / 3.0
    d0, d1, d2 = s00 - q, s11 - q, s22 - q
    off = s01 * s01 + s02 * s02 + s12 * s12
    p = np.sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * off) / 6.0)
    det = d0 * (d1 * d2 - s12 * s12) - s01 * (s01 * d2 - s12 * s02) + s02 * (s01 * s12 - d1 * s02)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.clip(det / (2.0 * p**3), -1.0, 1.0)
    return np.where(p > 0, q + 2.0 * p * np.cos(np.arccos(r) / 3.0), q)


def inv3_and_condition(M: NDArray, length: float | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Inverses and 2-norm condition numbers ||M|| ||M^-1|| of (n, 3, 3) matrices.

    The norms come from the largest eigenvalues of M^T M and M^-T M^-1, both well determined;
    the condition number is inf where M is singular.  With ``length`` (m) the condition number
    is that of S M, S = diag(1, 1, 1 / length): a force matrix whose third row is a moment (N m
    per N) made dimensionless, so that the number does not change with the unit of length or
    the machine's scale (the inverse returned is still M^-1; (S M)^-1 = M^-1 S^-1).

    Examples
    --------
    >>> A = np.array([[[1.0, 0, 0], [0, 1, 0], [0, 0, 0.001]]])  # a moment arm of 1 mm
    >>> [f"{inv3_and_condition(A, L)[1][0]:.6g}" for L in (None, 0.001)]
    ['1000', '1']
    """
    m = _entries(M)
    m_inv = _inv(m)
    scaled, scaled_inv = m, m_inv
    if length is not None:
        scaled, scaled_inv = m.copy(), m_inv.copy()
        scaled[2] /= length
        scaled_inv[:, 2] *= length
    cond = np.full(m.shape[-1], np.inf)
    finite = np.all(np.isfinite(m_inv), axis=(0, 1))
    if np.any(finite):
        sub, sub_inv = (scaled, scaled_inv) if finite.all() else (scaled[..., finite], scaled_inv[..., finite])
        cond[finite] = np.sqrt(_largest_eigenvalue_gram(sub) * _largest_eigenvalue_gram(sub_inv))
    return np.moveaxis(m_inv, -1, 0), cond

