"""analytic.eig_closed: closed-form eigenvalues of symmetric 2 x 2 and 3 x 3 stacks against
LAPACK (numpy.linalg.eigvalsh, an independent code) and against matrices built from known
eigenvalues (Q diag(w) Q^T, Q orthogonal: the eigenvalues are w by construction)."""
import numpy as np
import pytest

from analytic.eig_closed import eigvalsh2, eigvalsh3

RTOL = 1e-12


def _relative(w, ref):
    return np.max(np.abs(w - ref), axis=1) / np.maximum(np.max(np.abs(ref), axis=1), 1e-300)


def _built(w, n=2000, seed=1):
    """Matrices with eigenvalues ``w`` (3,) in random orthonormal frames."""
    Q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(n, 3, 3)))
    return Q @ np.diag(np.asarray(w, dtype=float)) @ np.swapaxes(Q, 1, 2)


def test_eigvalsh3_equals_lapack_on_random_symmetric_matrices():
    """Random symmetric matrices, entries N(0, 1) and scaled by 1e-9..1e9: LAPACK's eigenvalues."""
    rng = np.random.default_rng(0)
    X = rng.normal(size=(20000, 3, 3)) * 10.0 ** rng.uniform(-9, 9, size=(20000, 1, 1))
    S = X + np.swapaxes(X, 1, 2)
    assert _relative(eigvalsh3(S), np.linalg.eigvalsh(S)).max() < RTOL


@pytest.mark.parametrize("w", [(1, 1, 2), (1, 2, 2), (3, 3, 3), (0, 0, 0), (0, 0, 1), (-1, -1, 2),
                               (1, 1, 1 + 1e-9), (1, 1 + 1e-7, 1 + 2e-7), (1e9, 1e3, 1e3), (1e9, 1e9, 1.0),
                               (-5, 1e-12, 5), (2e9, 1.5e9, 3e7)])
def test_eigvalsh3_at_repeated_and_nearly_repeated_roots(w):
    """Where the trigonometric form alone loses ~sqrt(eps) (a double root: arccos near +-1), the
    deflation keeps every eigenvalue to 1e-12 of the norm: the eigenvalues built in, and LAPACK's."""
    S = _built(w)
    expected = np.broadcast_to(np.sort(np.asarray(w, dtype=float)), (len(S), 3))
    got = eigvalsh3(S)
    assert _relative(got, np.linalg.eigvalsh(S)).max() < RTOL
    assert _relative(got, expected).max() < RTOL


def test_eigvalsh3_of_diagonal_and_exact_cases():
    """Hand cases: a diagonal matrix, [[2, 1, 0], [1, 2, 0], [0, 0, 5]] (eigenvalues 1, 3, 5)."""
    S = np.array([np.diag([3.0, -1.0, 2.0]), [[2.0, 1, 0], [1, 2, 0], [0, 0, 5]]])
    assert np.allclose(eigvalsh3(S), [[-1.0, 2.0, 3.0], [1.0, 3.0, 5.0]], rtol=1e-15, atol=1e-15)


def test_eigvalsh3_refuses_other_shapes():
    with pytest.raises(ValueError, match="eigvalsh3 takes"):
        eigvalsh3(np.zeros((4, 2, 2)))


def test_eigvalsh2_equals_lapack():
    """Random and repeated 2 x 2 cases against numpy.linalg.eigvalsh."""
    X = np.random.default_rng(2).normal(size=(5000, 2, 2))
    S = np.concatenate([X + np.swapaxes(X, 1, 2), np.broadcast_to(np.eye(2), (3, 2, 2))])
    assert _relative(eigvalsh2(S), np.linalg.eigvalsh(S)).max() < RTOL
