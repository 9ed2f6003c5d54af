"""Small dense linear algebra vectorized over a leading axis, in any float precision: the 6x6
force matrix of a spatial machine, inverted in double or -- near a singularity -- in long double
(numpy's LAPACK-backed ``linalg`` takes no long double)."""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .precision import real_array


def inverse(M: NDArray) -> NDArray:
    """Inverses of (n, k, k) matrices by Gauss-Jordan elimination with partial pivoting, in the
    dtype of ``M`` (float64 or long double); inf/NaN rows where a matrix is singular.

    Examples
    --------
    >>> A = np.array([[[0.0, 2.0], [4.0, 1.0]]])
    >>> bool(np.allclose(inverse(A)[0] @ A[0], np.eye(2)))
    True
    """
    M = np.array(real_array(M), copy=True)
    n, k, _ = M.shape
    X = np.array(np.broadcast_to(np.eye(k, dtype=M.dtype), M.shape))
    rows = np.arange(n)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for j in range(k):
            p = j + np.argmax(np.abs(M[:, j:, j]), axis=1)
            for Z in (M, X):
                top = Z[rows, j].copy()
                Z[rows, j] = Z[rows, p]
                Z[rows, p] = top
            pivot = M[:, j, j].copy()
            M[:, j] /= pivot[:, None]
            X[:, j] /= pivot[:, None]
            factor = M[:, :, j].copy()
            factor[:, j] = 0.0
            M -= factor[:, :, None] * M[:, None, j, :]
            X -= factor[:, :, None] * X[:, None, j, :]
    return X


def condition_2norm(M: NDArray, chunk: int = 65536) -> NDArray[np.float64]:
    """2-norm condition numbers sigma_max / sigma_min of (n, k, k) matrices (in double; inf where
    singular or not finite), by singular values in chunks of ``chunk``."""
    M = np.asarray(M, dtype=float)
    out = np.full(len(M), np.inf)
    finite = np.all(np.isfinite(M), axis=(1, 2))
    index = np.flatnonzero(finite)
    for start in range(0, index.size, chunk):
        part = index[start:start + chunk]
        s = np.linalg.svd(M[part], compute_uv=False)
        with np.errstate(divide="ignore", invalid="ignore"):
            out[part] = np.where(s[:, -1] > 0, s[:, 0] / s[:, -1], np.inf)
    return out
