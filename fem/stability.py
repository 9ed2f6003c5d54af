"""Is a reduced stiffness matrix a mechanism, stable but beyond double precision, or fine?

The test is scale-free.  Eliminating the DOFs one after the other (LDL^T, diagonal pivots, no
row exchanges: stable for a symmetric positive semi-definite matrix), the pivot d_k is the
stiffness DOF k keeps once the DOFs eliminated before it are free; its own diagonal K_kk is its
stiffness with every other DOF held.  The ratio d_k / K_kk lies in [0, 1] and does not change
when the DOFs are scaled (units, sizes, moduli).  Rounding makes it ~eps where the model really
is singular, so

- every ratio >= :data:`PIVOT_TOL`: the model is solved; 1 / min ratio is reported as its
  *stiffness ratio* (a solve loses about log10 of it in digits);
- a ratio < :data:`PIVOT_TOL`: the same test runs on the *balanced* model -- the same geometry,
  joints and supports, every beam given EA / L = 12 EI / L^3 = 1 and every spring a unit
  stiffness.  A mechanism does not depend on the stiffness values, so if the balanced model is
  singular too, the model is a mechanism (its free DOFs are named from the balanced model's
  zero-energy modes); otherwise it is stable but *ill-conditioned*: its stiffnesses span more than
  double precision resolves, and the error says so with the stiffness ratio.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .lazy import sp, spla

PIVOT_TOL = 1.0e-13
"""A pivot below this fraction of its own diagonal is numerically zero (~500 eps)."""
MODE_WEIGHT = 1.0e-3
"""A DOF takes part in a zero-energy mode where the scaled mode moves it by more than this."""


EXTENDED = float(np.finfo(np.longdouble).eps) < 1e-18
"""True where numpy.longdouble carries more digits than double (x86-64 Linux: 64-bit mantissa)."""


def _real(values) -> type:
    """long double stays long double, anything else is float64."""
    return np.longdouble if np.asarray(values).dtype == np.longdouble else np.float64


# ---------------------------------------------------------------- dense, batched over models
def ldl(K: NDArray) -> tuple[NDArray, NDArray]:
    """LDL^T of symmetric matrices (n, m, m) without pivoting: unit lower L (n, m, m), D (n, m).

    Vectorized over the models; a loop over the m columns only.  A pivot that is numerically
    zero (below PIVOT_TOL of its own diagonal) is kept as it is, and its column is not
    eliminated: for a positive semi-definite matrix the rest of that column vanishes with it,
    so the other pivots stay meaningful (a rank-revealing elimination of a mechanism).

    Examples
    --------
    >>> K = np.array([[[4.0, 2.0], [2.0, 3.0]]])
    >>> L, D = ldl(K)
    >>> D.tolist(), float(L[0, 1, 0])
    ([[4.0, 2.0]], 0.5)
    """
    A = np.array(K, dtype=_real(K))
    n, m, _ = A.shape
    diag = np.einsum("nii->ni", A).copy()
    D = np.empty((n, m), dtype=A.dtype)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(m):
            D[:, k] = A[:, k, k]
            if k + 1 < m:
                live = D[:, k] > PIVOT_TOL * np.abs(diag[:, k])
                col = np.where(live[:, None], A[:, k + 1:, k] / np.where(live, D[:, k], 1.0)[:, None], 0.0)
                A[:, k + 1:, k + 1:] -= col[:, :, None] * A[:, None, k, k + 1:]
                A[:, k + 1:, k] = col
    L = np.tril(A, -1)
    L[:, np.arange(m), np.arange(m)] = 1.0
    return L, D


def ldl_solve(L: NDArray, D: NDArray, b: NDArray) -> NDArray:
    """Solve (L D L^T) x = b for (n, m, c) right-hand sides."""
    x = np.array(b, dtype=np.result_type(_real(b), L.dtype))
    m = L.shape[1]
    for k in range(m):  # L y = b
        x[:, k + 1:] -= L[:, k + 1:, k, None] * x[:, k, None]
    x /= D[:, :, None]
    for k in range(m - 1, -1, -1):  # L^T x = y / D
        x[:, :k] -= L[:, k, :k, None] * x[:, k, None]
    return x


def pivot_ratios_dense(K: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """(L, D, ratio) for (n, m, m) matrices: ratio = D / diag(K) per DOF, (n, m); NaN-free (a
    non-positive or non-finite pivot gives ratio 0)."""
    L, D = ldl(K)
    diag = np.einsum("nii->ni", K)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = D / diag
    ratio = np.where(np.isfinite(ratio) & (diag > 0), ratio, 0.0)
    return L, D, ratio


# ---------------------------------------------------------------------- sparse, one model
def sparse_factor(K: sp.spmatrix):
    """SuperLU factor of a symmetric positive semi-definite matrix with a symmetric fill-reducing
    order and diagonal pivots, and the pivot ratio of every DOF (in the matrix's own order), (n,).

    Returns (lu, ratio).  Where a pivot is exactly zero, the matrix is factored again with its
    diagonal raised by REGULARIZATION of itself: the dependent DOFs then show ratios ~1e-15
    and the rest keep theirs; ``lu`` is None in that case (it does not solve K).
    """
    K = sp.csc_matrix(K)
    diag = K.diagonal()
    if K.shape[0] == 0:
        return None, np.ones(0)
    if not np.all(diag > 0):
        return None, np.where(diag > 0, 1.0, 0.0)
    try:
        return _factor(K, diag)
    except RuntimeError:  # "Factor is exactly singular"
        shifted = sp.csc_matrix(K + sp.diags(REGULARIZATION * diag))
        try:
            return None, _factor(shifted, diag)[1]
        except RuntimeError:
            return None, np.zeros(K.shape[0])


REGULARIZATION = 1.0e-15
"""Relative raise of the diagonal that lets an exactly singular matrix be factored for its pivots."""


def _factor(K: sp.csc_matrix, diag: NDArray):
    lu = spla.splu(K, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    if not np.array_equal(lu.perm_r, lu.perm_c):  # SuperLU exchanged rows after all: judge densely
        _, _, ratio = pivot_ratios_dense(K.toarray()[None])
        return lu, ratio[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = lu.U.diagonal()[lu.perm_c] / diag
    return lu, np.where(np.isfinite(ratio), ratio, 0.0)


SUSPECT_PRODUCT = 1.0e-10
"""An elimination whose two smallest pivot ratios multiply to less than this is confirmed by the
eigenvalues of the balanced model (:func:`balanced_null_modes`): a small pivot taken early
multiplies the rounding of the later ones by its inverse, so a mechanism whose free direction
lies close to, but not along, an axis (a bar pinned at one end, 1e-6 rad off the horizontal)
left its last pivot at ~1e-16 / (the small one) instead of ~1e-16 -- and was read as stable."""
EIGEN_LIMIT = 2000
"""Reduced DOFs up to which that confirmation is made (a dense symmetric eigen solve)."""


def balanced_null_modes(Kb: sp.spmatrix) -> NDArray | None:
    """Zero-energy modes of a balanced stiffness (every beam EA / L = 12 EI / L^3 = 1, so the
    eigenvalues differ only by the geometry): the eigenvectors (n, k) of the diagonally scaled
    Kb whose eigenvalue is below PIVOT_TOL of the largest, in scaled coordinates -- a rank test
    that no elimination order can fool and that rotations leave alone.  None beyond
    :data:`EIGEN_LIMIT` DOFs."""
    n = Kb.shape[0]
    if n == 0 or n > EIGEN_LIMIT:
        return None
    d = Kb.diagonal()
    live = d > 0
    s = np.where(live, 1.0 / np.sqrt(np.where(live, d, 1.0)), 0.0)
    S = sp.csr_matrix(Kb).toarray() * s[:, None] * s[None, :]
    lam, vec = np.linalg.eigh(0.5 * (S + S.T))
    zero = lam < PIVOT_TOL * max(float(lam[-1]), 0.0)
    return vec[:, zero]


def zero_energy_modes(K: NDArray | sp.spmatrix, ratio: NDArray) -> NDArray:
    """Weights (n,) in [0, 1] of the DOFs in the zero-energy modes of a singular K.

    The DOFs with a vanishing pivot (ratio < PIVOT_TOL) are the dependent ones; holding them
    leaves a regular matrix, and each mode moves one of them by 1 and the others by
    x = -K_oo^-1 K_oj (on the diagonally scaled K, so translations and rotations compare).
    """
    K = sp.csc_matrix(K)
    d = K.diagonal()
    scale = 1.0 / np.sqrt(np.where(d > 0, d, 1.0))
    S = sp.csc_matrix(sp.diags(scale) @ K @ sp.diags(scale))
    dependent = np.flatnonzero(ratio < PIVOT_TOL)
    other = np.setdiff1d(np.arange(K.shape[0]), dependent)
    weight = np.zeros(K.shape[0])
    weight[dependent] = 1.0
    if other.size and dependent.size:
        S_oo = S[other][:, other]
        rhs = -S[other][:, dependent].toarray()
        try:
            x = spla.splu(sp.csc_matrix(S_oo)).solve(rhs)
        except RuntimeError:
            x = np.linalg.lstsq(S_oo.toarray(), rhs, rcond=None)[0]
        weight[other] = np.abs(x).max(axis=1)
    return weight / max(weight.max(), 1e-300)


# ------------------------------------------------------------ structure of arrays: (m, m, n)
def ldl_soa(K: NDArray, stop: int | None = None) -> tuple[NDArray, NDArray, NDArray | None]:
    """LDL^T of n symmetric m x m matrices stored as (m, m, n) -- one contiguous vector of models
    per entry, so every step is one vector operation over all models.

    Entry by entry on the lower triangle (m^3 / 6 multiply-subtracts of n-vectors, each in
    cache), not block by block.  Returns (A, D, schur): A holds L below its diagonal (unit
    diagonal implied; its upper triangle is not meaningful), D (m, n) the pivots, and ``schur``
    the trailing (m - stop) x (m - stop) block left after eliminating the first ``stop`` DOFs --
    the static condensation onto the last DOFs -- or None.  Numerically zero pivots (below
    PIVOT_TOL of their own diagonal) are kept and not eliminated, as in :func:`ldl`.
    """
    A = np.array(K, dtype=_real(K), copy=True)
    m = A.shape[0]
    D = np.empty((m,) + A.shape[2:], dtype=A.dtype)
    schur = None
    scale = [PIVOT_TOL * np.abs(A[k, k]) for k in range(m)]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(m):
            if stop is not None and k == stop:
                schur = np.empty((m - k, m - k) + A.shape[2:], dtype=A.dtype)
                for i in range(k, m):
                    for j in range(k, i + 1):
                        schur[i - k, j - k] = schur[j - k, i - k] = A[i, j]
            d = A[k, k]
            D[k] = d
            inv = np.where(d > scale[k], 1.0 / d, 0.0)
            col = [A[i, k] * inv for i in range(k + 1, m)]      # L[i, k]
            for i in range(k + 1, m):
                l_ik = col[i - k - 1]
                for j in range(k + 1, i + 1):
                    A[i, j] -= l_ik * A[j, k]
            for i in range(k + 1, m):
                A[i, k] = col[i - k - 1]
    return A, D, schur


def ldl_solve_soa(A: NDArray, D: NDArray, b: NDArray) -> NDArray:
    """Solve with the factors of :func:`ldl_soa`: b (m, c, n) -> x (m, c, n); pivots that were
    not eliminated (zero) give inf / NaN, as they should."""
    x = np.array(b, dtype=np.result_type(_real(b), A.dtype), copy=True)
    m = A.shape[0]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for i in range(1, m):  # L y = b
            for j in range(i):
                x[i] -= A[i, j] * x[j]
        x /= D[:, None]
        for i in range(m - 2, -1, -1):  # L^T x = y / D
            for j in range(i + 1, m):
                x[i] -= A[j, i] * x[j]
    return x


def matvec_soa(K: NDArray, x: NDArray) -> NDArray:
    """K x for K (m, m, n) and x (m, c, n), entry by entry."""
    m = K.shape[0]
    out = np.zeros(np.broadcast_shapes(x.shape[1:], K.shape[2:]), dtype=np.result_type(K, x))
    out = np.stack([sum((K[i, j] * x[j] for j in range(m)), out) for i in range(m)])
    return out


def pivot_ratios_soa(K: NDArray, D: NDArray) -> NDArray:
    """D / diag(K) per DOF and model, (m, n); 0 where a pivot is not positive or not finite."""
    return pivot_ratios_of(np.array([K[k, k] for k in range(K.shape[0])]), D)


def pivot_ratios_of(diag: NDArray, D: NDArray) -> NDArray:
    """D / diag, both (m, n) (pivots and the diagonal entries they came from); 0 where a pivot
    is not positive or not finite."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = D / diag
    return np.where(np.isfinite(ratio) & (diag > 0), ratio, 0.0)
