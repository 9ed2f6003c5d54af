"""Eigenvalues of many small symmetric matrices in closed form, vectorized over the matrices.

numpy's ``eigvalsh`` runs LAPACK once per matrix; for (n, 2, 2) and (n, 3, 3) stacks the closed
forms below are a few dozen array operations in all, with the same accuracy: every eigenvalue
to a few units of rounding of the matrix's norm, repeated and nearly repeated ones included.

- 2 x 2: ``mean -/+ hypot((a - d) / 2, b)`` (no cancellation under the square root).
- 3 x 3: the trigonometric solution of the characteristic cubic (Smith, "Eigenvalues of a
  symmetric 3 x 3 matrix", Comm. ACM 4 (1961) 168) for the *isolated* eigenvalue only -- the
  largest where the cubic's ``r >= 0``, else the smallest, at least 1.7 p from the other two
  (p the matrices' spread, see :func:`eigvalsh3`) -- and the other two from the 2 x 2 matrix
  of A on the plane normal to its eigenvector.  The trigonometric form alone loses accuracy
  near a double root (``arccos`` near +-1: an error of ~sqrt(eps) p in the pair); the
  deflation keeps it at ~eps |A|.

Examples
--------
>>> import numpy as np
>>> [float(x) for x in eigvalsh3(np.array([[[2.0, 1, 0], [1, 2, 0], [0, 0, 5]]]))[0]]
[1.0, 3.0, 5.0]
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def eigvalsh2(S: ArrayLike) -> NDArray[np.float64]:
    """Eigenvalues, ascending, of symmetric 2 x 2 matrices.

    Parameters
    ----------
    S : (n, 2, 2) array_like     symmetric (the lower triangle is not read)

    Returns
    -------
    (n, 2) ndarray
    """
    S = np.asarray(S, dtype=float)
    a, b, d = S[:, 0, 0], S[:, 0, 1], S[:, 1, 1]
    mean, half = 0.5 * (a + d), np.hypot(0.5 * (a - d), b)
    return np.stack([mean - half, mean + half], axis=1)


def eigvalsh3(S: ArrayLike) -> NDArray[np.float64]:
    """Eigenvalues, ascending, of symmetric 3 x 3 matrices (see the module docstring).

    Parameters
    ----------
    S : (n, 3, 3) array_like     symmetric (the lower triangle is not read)

    Returns
    -------
    (n, 3) ndarray
        Each to ~1e-15 of the largest |eigenvalue| of its matrix; NaN where the matrix is not
        finite.
    """
    S = np.asarray(S, dtype=float)
    if S.ndim != 3 or S.shape[1:] != (3, 3):
        raise ValueError(f"eigvalsh3 takes (n, 3, 3) matrices, got {S.shape}")
    return np.stack(eigvalsh3_entries(S[:, 0, 0], S[:, 1, 1], S[:, 2, 2], S[:, 0, 1], S[:, 0, 2], S[:, 1, 2]), axis=1)


def eigvalsh3_entries(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike, e: ArrayLike,
                      f: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """:func:`eigvalsh3` of the matrices [[a, d, e], [d, b, f], [e, f, c]] given entry by entry
    (each (n,)): their eigenvalues (smallest, middle, largest), each (n,) -- without a (n, 3, 3)
    array in or out.

    Examples
    --------
    >>> [float(w[0]) for w in eigvalsh3_entries(*np.array([[2.0], [2], [5], [1], [0], [0]]))]
    [1.0, 3.0, 5.0]
    """
    a, b, c, d, e, f = (np.asarray(x, dtype=float) for x in (a, b, c, d, e, f))
    entries = (a, b, c, d, e, f)
    q = (a + b + c) / 3.0
    a0, b0, c0 = a - q, b - q, c - q
    p = np.sqrt((a0 * a0 + b0 * b0 + c0 * c0 + 2.0 * (d * d + e * e + f * f)) / 6.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = 1.0 / np.where(p > 0, p, 1.0)
        A, B, C, D, E, F = a0 * s, b0 * s, c0 * s, d * s, e * s, f * s
        r = np.clip(0.5 * (A * (B * C - F * F) - D * (D * C - F * E) + E * (D * F - B * E)), -1.0, 1.0)
        phi = np.arccos(np.abs(r)) / 3.0                     # in [0, pi/6]: cos(phi) >= 0.866
        sign = np.where(r >= 0, 1.0, -1.0)
        iso = q + sign * 2.0 * p * np.cos(phi)               # the isolated eigenvalue
        v = _null_vector(a - iso, b - iso, c - iso, d, e, f)
        u, w = _complement(v)
        m00, m01, m11 = _quadratic(entries, u, u), _quadratic(entries, u, w), _quadratic(entries, w, w)
        mean, half = 0.5 * (m00 + m11), np.hypot(0.5 * (m00 - m11), m01)
    low, high = mean - half, mean + half
    up = sign > 0
    out = (np.where(up, low, iso), np.where(up, high, low), np.where(up, iso, high))
    flat = ~(p > 0)                                          # a multiple of the identity (or zero)
    if flat.any():
        for column in out:
            column[flat] = q[flat]
    return out


def _cross(x, y):
    """Cross products of vectors given as (x0, x1, x2) component arrays."""
    return (x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0])


def _null_vector(a, b, c, d, e, f):
    """Unit vectors, as (v0, v1, v2) component arrays (n,), spanning the null space of the (near)
    rank-2 symmetric matrices [[a, d, e], [d, b, f], [e, f, c]]: the largest of the three cross
    products of their rows."""
    r0, r1, r2 = (a, d, e), (d, b, f), (e, f, c)
    best = _cross(r0, r1)
    size = best[0] ** 2 + best[1] ** 2 + best[2] ** 2
    for x in (_cross(r0, r2), _cross(r1, r2)):
        s = x[0] ** 2 + x[1] ** 2 + x[2] ** 2
        take = s > size
        best = tuple(np.where(take, xi, bi) for xi, bi in zip(x, best))
        size = np.where(take, s, size)
    norm = 1.0 / np.sqrt(size)
    return tuple(bi * norm for bi in best)


def _complement(v):
    """Two unit vectors (component arrays) completing the unit vectors ``v`` to an orthonormal
    basis: u normal to v and to the coordinate axis least along v, and v x u."""
    v0, v1, v2 = v
    m0, m1, m2 = np.abs(v0), np.abs(v1), np.abs(v2)
    e0 = (m0 <= m1) & (m0 <= m2)
    e1 = ~e0 & (m1 <= m2)
    e2 = ~e0 & ~e1
    axis = (e0.astype(float), e1.astype(float), e2.astype(float))
    u = _cross(v, axis)
    norm = 1.0 / np.sqrt(u[0] ** 2 + u[1] ** 2 + u[2] ** 2)
    u = tuple(ui * norm for ui in u)
    return u, _cross(v, u)


def _quadratic(entries, x, y) -> NDArray[np.float64]:
    """x^T S y for each matrix S given by its entries (a, b, c, d, e, f) (:func:`eigvalsh3_entries`),
    x and y as component arrays."""
    a, b, c, d, e, f = entries
    return (a * x[0] * y[0] + b * x[1] * y[1] + c * x[2] * y[2] + d * (x[0] * y[1] + x[1] * y[0])
            + e * (x[0] * y[2] + x[2] * y[0]) + f * (x[1] * y[2] + x[2] * y[1]))
