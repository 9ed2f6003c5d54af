"""The entry-wise 6x6 kernels of analytic.linalg6 (the inverse, the weighted Gram products, the
largest eigenvalue and the 2-norm condition number) against numpy.linalg (LAPACK) and 40-digit
mpmath references (mpmath.inverse, mpmath.svd_r, mpmath.eigsy) on random, ill-conditioned (cond
up to 1e12), clustered and degenerate matrices, in double and in long double."""
from __future__ import annotations

import numpy as np
import pytest

from analytic import linalg6
from analytic.precision import EXTENDED

mpmath = pytest.importorskip("mpmath")
EPS = {np.float64: float(np.finfo(np.float64).eps), np.longdouble: float(np.finfo(np.longdouble).eps)}
DTYPES = [np.float64] + ([np.longdouble] if EXTENDED else [])


def with_singular_values(rng, n: int, condition: float) -> np.ndarray:
    """(n, 6, 6) U diag(s) V^T, s log-spaced from 1 to 1 / condition, U and V random orthogonal."""
    s = np.logspace(0.0, -np.log10(condition), 6)
    U = np.linalg.qr(rng.normal(size=(n, 6, 6)))[0]
    V = np.linalg.qr(rng.normal(size=(n, 6, 6)))[0]
    return (U * s[None, None, :]) @ np.swapaxes(V, 1, 2)


def mp_values(M, dtype) -> "mpmath.matrix":
    """The matrix as exactly the numbers of ``dtype`` it holds (long double rows through their repr)."""
    if dtype is np.longdouble:
        return mpmath.matrix([[mpmath.mpf(np.format_float_scientific(v, unique=True)) for v in row] for row in M])
    return mpmath.matrix([[mpmath.mpf(float(v)) for v in row] for row in M])


def test_inverse_of_random_matrices_matches_lapack():
    rng = np.random.default_rng(0)
    M = rng.normal(size=(300, 6, 6))
    B = linalg6.inverse(M, chunk=128)
    ref = np.linalg.inv(M)
    cond = np.linalg.cond(M)
    error = np.abs(B - ref).max(axis=(1, 2)) / np.abs(ref).max(axis=(1, 2))
    assert np.all(error <= 50 * EPS[np.float64] * cond)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("condition", [1e3, 1e8, 1e12])
def test_inverse_of_ill_conditioned_matrices_matches_40_digits(dtype, condition):
    """|B - M^-1| <= 20 eps cond(M) |M^-1|, M^-1 of the same (rounded) numbers by mpmath at 40
    digits: the backward stability of elimination with partial pivoting (Higham 2002, 14.3)."""
    rng = np.random.default_rng(int(np.log10(condition)))
    M = with_singular_values(rng, 4, condition).astype(dtype)
    B = linalg6.inverse(M)
    assert B.dtype == dtype
    with mpmath.workdps(40):
        for Mi, Bi in zip(M, B):
            ref = mp_values(Mi, dtype) ** -1
            ref = np.array([[float(ref[i, j]) for j in range(6)] for i in range(6)])
            error = np.abs(Bi.astype(float) - ref).max() / np.abs(ref).max()
            assert error <= 20 * EPS[dtype] * condition


def test_a_singular_matrix_has_no_finite_inverse_and_an_infinite_condition():
    M = np.random.default_rng(1).normal(size=(3, 6, 6))
    M[1, :, 4] = 2.0 * M[1, :, 2]  # two equal columns up to a power of two: exactly singular
    M[1, 5] = 0.0
    B = linalg6.inverse(M)
    assert np.all(np.isfinite(B[[0, 2]])) and not np.all(np.isfinite(B[1]))
    cond = linalg6.condition_2norm(M)
    assert np.isinf(cond[1]) and np.all(np.isfinite(cond[[0, 2]]))


def test_pivoting_takes_the_largest_entry_of_each_column():
    """A zero leading entry (no inverse without a row exchange) and poses that pivot differently
    in one chunk: every inverse is still M^-1 (mixed and uniform exchanges)."""
    rng = np.random.default_rng(2)
    M = rng.normal(size=(64, 6, 6))
    M[::2, 0, 0] = 0.0
    M[::3] = M[::3, ::-1]  # reversed rows: other pivots
    B = linalg6.inverse(M)
    assert np.abs(np.einsum("nij,njk->nik", B, M) - np.eye(6)).max() < 1e-12


@pytest.mark.parametrize("dtype", DTYPES)
def test_weighted_gram_products_are_symmetric_and_equal_the_matrix_products(dtype):
    rng = np.random.default_rng(3)
    M = rng.normal(size=(50, 6, 6)).astype(dtype)
    w = rng.uniform(0.5, 2.0, (50, 6)).astype(dtype)
    m = linalg6.entries(M)
    columns = np.moveaxis(linalg6.gram(m, weights=w.T.copy()), -1, 0)
    rows = np.moveaxis(linalg6.gram(m, rows=True, weights=w.T.copy()), -1, 0)
    assert columns.dtype == dtype and np.all(columns == np.swapaxes(columns, 1, 2))
    expected_columns = np.einsum("nki,nk,nkj->nij", M, w, M)
    expected_rows = np.einsum("nik,nk,njk->nij", M, w, M)
    assert np.abs(columns - expected_columns).max() <= 64 * EPS[dtype] * np.abs(expected_columns).max()
    assert np.abs(rows - expected_rows).max() <= 64 * EPS[dtype] * np.abs(expected_rows).max()


def symmetric_with_eigenvalues(rng, values) -> np.ndarray:
    Q = np.linalg.qr(rng.normal(size=(len(values), 6, 6)))[0]
    return np.einsum("nij,nj,nkj->nik", Q, np.asarray(values, dtype=float), Q)


def test_largest_eigenvalue_of_clustered_and_repeated_spectra():
    """Top eigenvalues single, double, triple, six-fold and clustered 1e-9 and 1e-4 apart, a
    rank-one and a zero matrix: the largest eigenvalue to a few eps of numpy.linalg.eigvalsh
    (LAPACK) -- Laguerre's iteration does not stall on a cluster."""
    rng = np.random.default_rng(4)
    spectra = [[5, 1, 0.5, 0.2, 0.1, 0.01], [3, 3, 1, 1, 0.5, 0.1], [2, 2, 2, 0.5, 0.5, 1.0],
               [1, 1, 1, 1, 1, 1], [1, 1 - 1e-9, 0.3, 0.2, 0.1, 0], [1, 1 - 1e-4, 1 - 2e-4, 0.2, 0.1, 0],
               [7, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [1e6, 1e3, 1, 1e-3, 1e-6, 1e-12]]
    S = symmetric_with_eigenvalues(rng, spectra)
    S = 0.5 * (S + np.swapaxes(S, 1, 2))
    got = linalg6.largest_eigenvalue(linalg6.entries(S))
    ref = np.linalg.eigvalsh(S)[:, -1]
    assert np.all(np.abs(got - ref) <= 8 * EPS[np.float64] * np.maximum(np.abs(ref), 1e-300) + 1e-300)
    assert got[-2] == 0.0


def test_condition_of_random_matrices_matches_lapacks_singular_values():
    rng = np.random.default_rng(5)
    M = rng.normal(size=(400, 6, 6))
    s = np.linalg.svd(M, compute_uv=False)
    ref = s[:, 0] / s[:, -1]
    got = linalg6.condition_2norm(M, chunk=100)
    assert np.all(np.abs(got - ref) <= 20 * EPS[np.float64] * ref * ref)
    assert np.median(np.abs(got - ref) / ref) < 1e-14


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("condition", [10.0, 1e6, 1e12])
def test_condition_of_ill_conditioned_matrices_matches_40_digit_singular_values(dtype, condition):
    """cond_2 = sigma_max / sigma_min of the same numbers by mpmath.svd_r at 40 digits: exact to
    about eps cond(M) relative (the rounding of M^-1), in double and in long double."""
    rng = np.random.default_rng(7 + int(np.log10(condition)))
    M = with_singular_values(rng, 3, condition).astype(dtype)
    m = linalg6.entries(M)
    got = linalg6.condition_numbers(m, linalg6.gauss_jordan(m))
    assert got.dtype == dtype
    with mpmath.workdps(40):
        for Mi, c in zip(M, got):
            s = mpmath.svd_r(mp_values(Mi, dtype), compute_uv=False)
            ref = float(max(s) / min(s))
            assert abs(float(c) - ref) <= max(20 * EPS[dtype] * condition, 8 * EPS[dtype]) * ref


@pytest.mark.parametrize("k", [1, 2, 3, 5])
def test_inverse_and_condition_of_other_sizes_match_lapack(k):
    rng = np.random.default_rng(10 + k)
    M = rng.normal(size=(40, k, k))
    ref = np.linalg.cond(M)
    assert np.allclose(linalg6.inverse(M), np.linalg.inv(M), rtol=1e-9, atol=1e-9 * np.abs(np.linalg.inv(M)).max())
    assert np.all(np.abs(linalg6.condition_2norm(M) - ref) <= 20 * EPS[np.float64] * ref * ref)
