"""Small dense linear algebra vectorized over poses, in any float precision: the 6x6 force matrix
of a spatial machine, inverted in double or -- near a singularity -- in long double (numpy's
LAPACK-backed ``linalg`` takes no long double), and its 2-norm condition number.

The kernels work on *entries*: a (k, k, n) array whose entry [i, j] is one contiguous vector
over the n poses (the layout analytic/linalg3.py uses for 3x3), so that every step is a few wide
numpy operations on vectors that stay in cache (call them on chunks of a few thousand poses):

- :func:`gauss_jordan`: the inverse by Gauss-Jordan elimination with threshold pivoting (the
  pivot of each column the row that most matrices of the chunk would take by partial pivoting,
  for every matrix where it is at least half the largest entry on or below the diagonal; the
  others their largest), in place, n^3 multiplications, row by row;
- :func:`largest_eigenvalue`: the largest eigenvalue of a symmetric positive semi-definite
  matrix -- Householder tridiagonalization, then Laguerre's iteration on the characteristic
  polynomial of the tridiagonal matrix from an upper bound (Gershgorin's or the Frobenius norm)
  down to the largest root (monotone for a polynomial with real roots, cubic for a simple
  root), to the rounding of the matrix's largest eigenvalue;
- :func:`condition_numbers`: ||M||_2 ||M^-1||_2 = sqrt(lambda_max(M^T M) lambda_max(B B^T)),
  B = M^-1: both largest eigenvalues are well determined (an eigenvalue moves by at most the
  size of a perturbation of the matrix), so the condition number is exact to the rounding of
  M and of B (about eps cond(M) relative, as a singular value decomposition's sigma_min is).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .precision import real_array

CHUNK = 8192
"""Poses per chunk of the entry-wise kernels (their working set stays in the cache)."""


def entries(M: NDArray) -> NDArray:
    """(k, k, n) contiguous copy of (n, k, k) matrices (float64, or long double where ``M`` is)."""
    return np.ascontiguousarray(np.moveaxis(real_array(M), 0, -1))


PIVOT_THRESHOLD = 0.5
"""A row pivots a column for every matrix of a chunk where its entry is at least this fraction of
the column's largest (below the diagonal) in each: multipliers at most 2 (partial pivoting's
bound is 1), and no matrix's rows are exchanged one by one."""


def gauss_jordan(m: NDArray) -> NDArray:
    """Inverses of the matrices whose entries are ``m`` (k, k, n), as entries (k, k, n), by
    Gauss-Jordan elimination with threshold pivoting, in the dtype of ``m``; inf/NaN where a
    matrix is singular.  ``m`` is not changed.

    The pivot of column j: the row that most of the matrices would take by partial pivoting
    (the entry of largest magnitude on or below the diagonal), for every matrix whose entry in
    that row is at least :data:`PIVOT_THRESHOLD` times its largest; the others take their
    largest.  Multipliers stay below 2 (Higham 2002, 9.1: threshold pivoting), and the rows of
    the whole chunk are exchanged together, not matrix by matrix.

    Examples
    --------
    >>> a = entries(np.array([[[0.0, 2.0], [4.0, 1.0]]]))
    >>> np.round(gauss_jordan(a)[:, :, 0], 12).tolist()
    [[-0.125, 0.25], [0.5, 0.0]]
    """
    k = m.shape[0]
    x = m.copy()
    pivots = []
    scratch = np.empty_like(x[0])
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for j in range(k):
            common, p = _pivot_rows(x[:, j], j)
            pivots.append((common, p))
            _exchange_all(x[j], x[common])
            _exchange(x, j, p)
            row = x[j]
            pivot = 1.0 / row[j]
            row[j] = 1.0
            row *= pivot  # row j of the eliminated matrix; its entry j: 1 / pivot
            for i in range(k):  # row by row: the temporaries are (k, n), not (k, k, n)
                if i != j:
                    factor = x[i, j].copy()
                    x[i, j] = 0.0
                    np.multiply(row, factor, out=scratch)
                    x[i] -= scratch
    for j in reversed(range(k)):  # the row exchanges of A are column exchanges of A^-1
        common, p = pivots[j]
        _exchange(x, j, p, axis=1)
        _exchange_all(x[:, j], x[:, common])
    return x


def _pivot_rows(column: NDArray, j: int) -> tuple[int, NDArray]:
    """The pivot rows of column j, whose entries are ``column`` (k, n): (the row ``common`` >= j
    taken by the whole chunk, (n,) the row each matrix takes after ``common`` and j are
    exchanged, j where ``common`` is good enough for it) -- see :func:`gauss_jordan`."""
    best = np.abs(column[j])
    p = np.full(column.shape[1], j)
    for i in range(j + 1, len(column)):
        size = np.abs(column[i])
        larger = size > best
        if larger.any():
            p[larger] = i
            np.maximum(best, size, out=best)
    common = int(np.argmax(np.bincount(p, minlength=len(column))))
    good = ~(np.abs(column[common]) < PIVOT_THRESHOLD * best)  # NaN rows: as partial pivoting
    p[good] = common
    # the rows as they stand once ``common`` and j are exchanged for the whole chunk
    p = np.where(p == common, j, np.where(p == j, common, p))
    return common, p


def _exchange_all(a: NDArray, b: NDArray) -> None:
    """Exchange the entries ``a`` and ``b`` (rows or columns of the chunk) for every matrix."""
    if a is not b and not np.shares_memory(a, b):
        kept = a.copy()
        a[...] = b
        b[...] = kept


def _exchange(x: NDArray, j: int, p: NDArray, axis: int = 0) -> None:
    """Exchange, matrix by matrix, row (``axis`` 0) or column (1) j of the entries x (k, k, n)
    with p (n,) >= j: one exchange per row that some matrices take (the few that threshold
    pivoting leaves, see :func:`gauss_jordan`)."""
    for other in range(j + 1, x.shape[0]):
        take = p == other
        if not take.any():
            continue
        a, b = (x[j], x[other]) if axis == 0 else (x[:, j], x[:, other])
        if take.all():
            _exchange_all(a, b)
        else:
            new_a, new_b = np.where(take, b, a), np.where(take, a, b)
            a[...] = new_a
            b[...] = new_b


def gram(m: NDArray, rows: bool = False, weights: NDArray | None = None, out: NDArray | None = None) -> NDArray:
    """(k, k, n) entries of m^T W m (``rows`` False: products of columns) or m W m^T (True),
    W = diag(``weights`` (k, n), default 1); each entry computed once and mirrored (exactly
    symmetric); into ``out`` (k, k, n) where given."""
    v = m.transpose(1, 0, 2) if rows else m  # v[r, i]: entry r of the i-th column (or row)
    w = v if weights is None else v * weights[:, None]
    k = m.shape[0]
    out = np.empty(m.shape, dtype=np.result_type(m, w)) if out is None else out
    for i in range(k):
        np.einsum("rn,rjn->jn", w[:, i], v[:, i:], out=out[i, i:])
        out[i + 1:, i] = out[i, i + 1:]
    return out


def matvec(m: NDArray, x: NDArray) -> NDArray:
    """(k, n) products m x of matrices with entries ``m`` (k, k, n) and vectors ``x`` (k, n)."""
    return np.einsum("ijn,jn->in", m, x)


def largest_eigenvalue(S: NDArray) -> NDArray:
    """Largest eigenvalues (n,) of symmetric positive semi-definite matrices with entries ``S``
    (k, k, n), to the rounding of their largest entry (see the module docstring); NaN where an
    entry is not finite.  ``S`` is not changed."""
    diagonal, off = _tridiagonal(S.copy())
    return _laguerre_top(diagonal, off)


def _tridiagonal(S: NDArray) -> tuple[NDArray, NDArray]:
    """(diagonal (k, n), off-diagonal (k - 1, n)) of a tridiagonal matrix orthogonally similar to
    each symmetric S (Householder reflections; S is overwritten)."""
    k, _, n = S.shape
    off = np.zeros((k - 1, n), dtype=S.dtype)
    with np.errstate(divide="ignore", invalid="ignore"):
        for c in range(k - 2):
            v = S[c + 1:, c].copy()                          # (m, n)
            norm = np.sqrt(np.einsum("in,in->n", v, v))
            alpha = np.where(v[0] >= 0, -norm, norm)          # the reflection maps v to alpha e_1
            off[c] = alpha
            v[0] -= alpha
            beta = 2.0 / np.einsum("in,in->n", v, v)
            beta[~np.isfinite(beta)] = 0.0                     # v = 0: nothing to reflect
            sub = S[c + 1:, c + 1:]
            p = beta * np.einsum("ijn,jn->in", sub, v)
            w = p - (0.5 * beta * np.einsum("in,in->n", v, p)) * v
            outer = v[:, None] * w[None]
            sub -= outer
            sub -= outer.swapaxes(0, 1)                      # S - v w^T - w v^T
        if k > 1:
            off[k - 2] = S[k - 1, k - 2]
    return np.einsum("iin->in", S).copy(), off


def _laguerre_top(a: NDArray, b: NDArray) -> NDArray:
    """Largest eigenvalue of the symmetric tridiagonal matrices of diagonal a (k, n) and
    off-diagonal b (k - 1, n): Laguerre's iteration on det(sigma I - T) from the least of
    Gershgorin's bound and the Frobenius norm,
    with p_i / p_(i-1) = (sigma - a_i) - b_(i-1)^2 / (p_(i-1) / p_(i-2)) and its derivatives."""
    k, n = a.shape
    dtype = a.dtype
    eps = np.finfo(dtype).eps
    radius = np.zeros_like(a)
    radius[:-1] += np.abs(b)
    radius[1:] += np.abs(b)
    top = np.minimum(np.max(a + radius, axis=0),                       # Gershgorin's bound, and
                     np.sqrt(np.sum(a * a, axis=0) + 2.0 * np.sum(b * b, axis=0)))  # ||T||_F >= |lambda|
    size = np.max(np.abs(a) + radius, axis=0)
    sigma = top + 4 * eps * size + np.finfo(dtype).tiny     # strictly above every eigenvalue
    b2 = b * b
    active = np.flatnonzero(np.isfinite(sigma) & (size > 0))
    sigma[~np.isfinite(sigma)] = np.nan
    sigma[size == 0] = 0.0
    # the problems still iterating, compacted whenever some of them are done
    s, aa, bb, tolerance = sigma[active], a[:, active], b2[:, active], 2 * eps * size[active]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(80):
            if active.size == 0:
                break
            r, rp, rpp, q, g1, g2, t, tq, u, lowest = _pivot_derivatives(s, aa, bb)
            # Laguerre: sigma - k / (G1 + sqrt((k - 1) (k G2 - G1^2))), G1, G2 of log det
            np.multiply(g1, g1, out=u)
            np.multiply(g2, k, out=g2)
            np.subtract(g2, u, out=g2)
            np.maximum(g2, 0.0, out=g2)
            np.multiply(g2, k - 1, out=g2)
            np.sqrt(g2, out=g2)
            np.add(g1, g2, out=g1)
            step = np.divide(k, g1, out=g1)
            # below the root (rounding, at convergence) or on it: sigma stays, within rounding of it
            above = (lowest > 0) & np.isfinite(step)
            np.subtract(s, step, out=s, where=above)
            going = above & (step > tolerance)
            if not going.all():
                sigma[active] = s
                if not going.any():  # all done: nothing to compact
                    active, s = active[:0], s[:0]
                    break
                active, s, aa, bb, tolerance = active[going], s[going], aa[:, going], bb[:, going], tolerance[going]
        sigma[active] = s
    return sigma


def _pivot_derivatives(s: NDArray, a: NDArray, b2: NDArray):
    """At sigma = s (n,): the pivots r_i = (s - a_i) - b2_(i-1) / r_(i-1) of s I - T and the first
    and second derivatives G1 = sum r_i' / r_i, G2 = sum (r_i'/r_i)^2 - r_i'' / r_i of log det
    (s I - T); returns the buffers (r, r', r'', 1/r, G1, G2, three scratch, the least pivot)."""
    r = s - a[0]
    lowest = r.copy()
    rp, rpp = np.ones_like(s), np.zeros_like(s)
    q = 1.0 / r
    g1, g2 = q.copy(), q * q
    t, tq, u = np.empty_like(s), np.empty_like(s), np.empty_like(s)
    for i in range(1, len(a)):
        np.multiply(b2[i - 1], q, out=t)
        np.multiply(t, q, out=tq)
        np.subtract(s, a[i], out=r)
        np.subtract(r, t, out=r)
        np.minimum(lowest, r, out=lowest)
        np.multiply(rp, rp, out=u)                     # r'' = t q (r''_prev - 2 r'_prev^2 q)
        np.multiply(u, q, out=u)
        np.multiply(u, 2.0, out=u)
        np.subtract(rpp, u, out=rpp)
        np.multiply(rpp, tq, out=rpp)
        np.multiply(rp, tq, out=rp)                     # r' = 1 + t q r'_prev
        np.add(rp, 1.0, out=rp)
        np.divide(1.0, r, out=q)
        np.multiply(rp, q, out=u)
        np.add(g1, u, out=g1)
        np.multiply(u, u, out=u)
        np.add(g2, u, out=g2)
        np.multiply(rpp, q, out=u)
        np.subtract(g2, u, out=g2)
    return r, rp, rpp, q, g1, g2, t, tq, u, lowest


def condition_numbers(m: NDArray, inverse_m: NDArray, row_scale: NDArray | None = None) -> NDArray:
    """2-norm condition numbers (n,) of the matrices M = diag(``row_scale`` (k,)) m with entries
    ``m`` (k, k, n), from theirs and their inverses' entries (in the working precision; M^-1 =
    ``inverse_m`` diag(1 / row_scale)); inf where the inverse is not finite."""
    n = m.shape[-1]
    both = np.empty(m.shape[:2] + (2 * n,), dtype=np.result_type(m, inverse_m))  # M^T M, then M^-1 M^-T
    if row_scale is None:
        gram(m, out=both[..., :n])
        gram(inverse_m, rows=True, out=both[..., n:])
    else:
        squares = np.asarray(row_scale, dtype=both.dtype) ** 2
        gram(m, weights=np.broadcast_to(squares[:, None], (len(squares), n)), out=both[..., :n])
        gram(inverse_m, rows=True, weights=np.broadcast_to(1.0 / squares[:, None], (len(squares), n)),
             out=both[..., n:])
    with np.errstate(invalid="ignore", over="ignore"):
        diagonal, off = _tridiagonal(both)
        # each Gram matrix its own iteration: the poses' M^T M converge together, their B B^T too
        # (one step later), so that neither waits for the other nor is compacted
        top = [_laguerre_top(diagonal[:, part], off[:, part]) for part in (slice(0, n), slice(n, 2 * n))]
        out = np.sqrt(top[0] * top[1])  # NaN where an entry is not finite
    out[~np.isfinite(out)] = np.inf
    return out


def inverse(M: NDArray, chunk: int = CHUNK) -> NDArray:
    """Inverses of (n, k, k) matrices by Gauss-Jordan elimination with threshold pivoting, in the
    dtype of ``M`` (float64 or long double); inf/NaN rows where a matrix is singular.

    Examples
    --------
    >>> A = np.array([[[0.0, 2.0], [4.0, 1.0]]])
    >>> bool(np.allclose(inverse(A)[0] @ A[0], np.eye(2)))
    True
    """
    M = real_array(M)
    out = np.empty_like(M)
    for start in range(0, len(M), chunk):
        out[start:start + chunk] = np.moveaxis(gauss_jordan(entries(M[start:start + chunk])), -1, 0)
    return out


def condition_2norm(M: NDArray, chunk: int = CHUNK) -> NDArray[np.float64]:
    """2-norm condition numbers sigma_max / sigma_min of (n, k, k) matrices (in double; inf where
    singular or not finite), chunk by chunk of ``chunk`` matrices (see the module docstring)."""
    M = np.asarray(M, dtype=float)
    out = np.empty(len(M))
    for start in range(0, len(M), chunk):
        m = entries(M[start:start + chunk])
        out[start:start + chunk] = condition_numbers(m, gauss_jordan(m))
    return out
