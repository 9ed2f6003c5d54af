"""The worst-case deflection of a spatial machine under a force/moment specification: the largest
|A f + B m| over every wrench with |f| <= F and |m| <= M, per pose -- exact, in closed form
where one exists, else a maximum certified by a bound from above and an attained value from
below that agree to ``rtol``.

For P's deflection A = C_tt, B = C_tr; for the platform's rotation A = C_rt, B = C_rr (blocks of
the 6 x 6 compliance, m/N, m/(N m) = rad/N, rad/(N m)).

The derivation.  |A f + B m| = max over unit d of d . (A f + B m), and the maximum over the two
balls of d . A f is F |A^T d|, so

    h* = max over |d| = 1 of  h(d) = F |A^T d| + M |B^T d|.

Closed forms: M = 0 gives F sigma_max(A), F = 0 gives M sigma_max(B) (the largest singular
value, an eigenvalue problem).  In general, with P = F^2 A A^T and Q = M^2 B B^T and the split
w in (0, 1) of the two norms, Cauchy-Schwarz gives h(d)^2 = min over w of d^T (P / w +
Q / (1 - w)) d, hence for every w

    h*^2 <= phi(w) = lambda_max(P / w + Q / (1 - w))      (an upper bound),

and the bound is tight at its minimum: in three dimensions the set {(d^T P d, d^T Q d) : |d| =
1} is convex (Brickman 1961), so min and max exchange (Sion's minimax theorem) and h*^2 =
min_w phi(w).  phi is convex in w; its minimum is found by bisection on its slope
d^T (Q / (1 - w)^2 - P / w^2) d (d the top eigenvector), in the logit of w.  Every d met
gives a lower bound h(d), improved by the ascent d <- grad h(d) / |grad h(d)| (h is convex, so
each step raises it).  The answer is the largest h(d) found; it is certified where the smallest
sqrt(phi(w)) found exceeds it by at most ``rtol`` relative (else it is returned as not
certified, and callers leave it out).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

RTOL = 1e-9
"""The relative gap of the certificate (upper bound - attained value) / upper bound."""

LOGIT = 60.0
"""Half-width of the bisection interval in logit(w) = log(w / (1 - w)): beyond it one part of
h is below exp(-30) ~ 1e-13 of the other and does not show at ``RTOL``."""

STEPS = 64
"""Bisection steps (the logit resolved to 2 LOGIT / 2^64 ~ 7e-18)."""

AIM = 1e-3
"""The iteration aims at a gap of AIM * rtol, so that the certified value is nearer than ``rtol``
(two models' worst cases then compare to well below it)."""

ASCENT = 200
"""Most ascent steps from the best directions, where the bounds have not met."""


@dataclass(frozen=True)
class WorstCase:
    """The worst case of each pose: ``value`` (n,) the attained maximum (the unit of A times N),
    ``upper`` (n,) a proven upper bound, ``certified`` (n,) upper - value <= rtol upper,
    ``direction`` (n, 3) the unit direction of the worst deflection, ``method`` "closed form"
    or "certified maximum"."""

    value: NDArray[np.float64]
    upper: NDArray[np.float64]
    certified: NDArray[np.bool_]
    direction: NDArray[np.float64]
    method: str


def _norms(M: NDArray, d: NDArray) -> NDArray:
    """|M^T d| per pose, M (n, 3, 3), d (n, 3)."""
    v = np.einsum("nij,ni->nj", M, d)
    return np.sqrt(np.sum(v * v, axis=1))


def _top(S: NDArray) -> tuple[NDArray, NDArray]:
    """Largest eigenvalue (n,) and its unit eigenvector (n, 3) of symmetric S (n, 3, 3)."""
    w, V = np.linalg.eigh(S)
    return w[:, -1], V[:, :, -1]


def _closed(M: NDArray, scale: float) -> WorstCase:
    """scale * sigma_max(M): the top eigenvalue of M M^T, exact up to rounding."""
    lam, d = _top(np.einsum("nij,nkj->nik", M, M)) if len(M) else (np.zeros(0), np.zeros((0, 3)))
    value = scale * np.sqrt(np.maximum(lam, 0.0))
    return WorstCase(value, value.copy(), np.ones(len(M), dtype=bool), d, "closed form")


def max_affine_norm(A: ArrayLike, B: ArrayLike, force: float, moment: float, rtol: float = RTOL) -> WorstCase:
    """max |A f + B m| over |f| <= ``force`` (N), |m| <= ``moment`` (N m); A, B (n, 3, 3).

    Closed form for a zero force or moment (the largest singular value of the other block), else
    the certified maximum of the module docstring."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    F, M = float(force), float(moment)
    if not (F >= 0 and M >= 0):
        raise ValueError(f"the specification's force and moment are magnitudes (>= 0), got {F:g} N, {M:g} N m")
    if A.shape != B.shape or A.shape[1:] != (3, 3):
        raise ValueError(f"A and B must both be (n, 3, 3), got {A.shape} and {B.shape}")
    if M == 0.0:
        return _closed(A, F)
    if F == 0.0:
        return _closed(B, M)
    # h = s (|a^T d| + |b^T d|), a = F A / s, b = M B / s: no square leaves double precision
    s = np.maximum(np.max(np.abs(F * A), axis=(1, 2)), np.max(np.abs(M * B), axis=(1, 2)))
    s = np.where(s > 0, s, 1.0)
    a, b = F * A / s[:, None, None], M * B / s[:, None, None]
    P, Q = np.einsum("nij,nkj->nik", a, a), np.einsum("nij,nkj->nik", b, b)
    n = len(A)
    lo, hi = np.full(n, -LOGIT), np.full(n, LOGIT)
    upper, best, best_d = np.full(n, np.inf), np.full(n, -np.inf), np.zeros((n, 3))

    def visit(i: NDArray, t: NDArray, cross: bool = True) -> NDArray:
        """phi and h at logit(w) = t of the poses i (h also at the crossings); the slope of phi."""
        w, v = 1.0 / (1.0 + np.exp(-t)), 1.0 / (1.0 + np.exp(t))  # w and 1 - w, each to full precision
        Pw, Qv = P[i] / w[:, None, None], Q[i] / v[:, None, None]
        phi, V = np.linalg.eigh(Pw + Qv)
        upper[i] = np.minimum(upper[i], np.sqrt(np.maximum(phi[:, -1], 0.0)))
        G = Qv / v[:, None, None] - Pw / w[:, None, None]  # d/dw of P / w + Q / (1 - w)
        for d in (V[:, :, -1], *(_crossings(V, G) if cross else ())):
            h = _norms(a[i], d) + _norms(b[i], d)
            take = h > best[i]
            best[i[take]], best_d[i[take]] = h[take], d[take]
        d = V[:, :, -1]
        return np.einsum("ni,nij,nj->n", d, G, d)

    i = np.arange(n)
    for step in range(STEPS):  # bisection on the slope, over the poses whose bounds have not met
        mid = 0.5 * (lo[i] + hi[i])
        right = visit(i, mid, cross=step % 8 == 7) < 0.0  # phi still falls: the minimum lies to the right
        lo[i], hi[i] = np.where(right, mid, lo[i]), np.where(right, hi[i], mid)
        i = i[~(upper[i] - best[i] <= AIM * rtol * upper[i])]
        if not len(i):
            break
    if len(i):
        visit(i, lo[i]), visit(i, hi[i])
    best, best_d = _ascend(a, b, best, best_d, upper, AIM * rtol)
    with np.errstate(invalid="ignore"):
        certified = upper - best <= rtol * upper
    return WorstCase(s * best, s * upper, certified, best_d, "certified maximum")


def _crossings(V: NDArray, G: NDArray) -> list[NDArray]:
    """Unit directions (n, 3) in the plane of each pair of eigenvectors V (n, 3, 3) where the
    slope d^T G d is zero (the nearest to zero where it is not): where two eigenvalues of
    P / w + Q / (1 - w) meet at the minimum of phi, its top eigenvector is any in their plane
    and the maximizing d is the one of zero slope (then h(d)^2 = phi(w))."""
    H = np.einsum("nki,nkl,nlj->nij", V, G, V)
    out = []
    for p, q in ((2, 1), (2, 0), (1, 0)):
        g11, g22, g12 = H[:, p, p], H[:, q, q], H[:, p, q]
        mean, half = 0.5 * (g11 + g22), 0.5 * (g11 - g22)
        r = np.hypot(half, g12)  # d^T G d = mean + r cos(2 alpha - theta) at d = cos alpha v_p + sin alpha v_q
        theta = np.arctan2(g12, half)
        turn = np.arccos(np.clip(-mean / np.where(r > 0, r, 1.0), -1.0, 1.0))
        for sign in (1.0, -1.0):
            alpha = 0.5 * (theta + sign * turn)
            out.append(np.cos(alpha)[:, None] * V[:, :, p] + np.sin(alpha)[:, None] * V[:, :, q])
    return out


def _ascend(a: NDArray, b: NDArray, best: NDArray, d: NDArray, upper: NDArray, rtol: float) -> tuple[NDArray, NDArray]:
    """Raise h(d) = |a^T d| + |b^T d| by d <- grad h / |grad h| where the gap is still open."""
    open_ = ~(upper - best <= rtol * upper)
    for _ in range(ASCENT):
        if not open_.any():
            break
        i = np.flatnonzero(open_)
        ai, bi, di = a[i], b[i], d[i]
        ua, ub = np.einsum("nij,ni->nj", ai, di), np.einsum("nij,ni->nj", bi, di)
        na, nb = np.linalg.norm(ua, axis=1), np.linalg.norm(ub, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            g = (np.einsum("nij,nj->ni", ai, ua) / np.where(na > 0, na, 1.0)[:, None]
                 + np.einsum("nij,nj->ni", bi, ub) / np.where(nb > 0, nb, 1.0)[:, None])
        size = np.linalg.norm(g, axis=1)
        step = size > 0
        g = np.where(step[:, None], g / np.where(step, size, 1.0)[:, None], di)
        h = _norms(ai, g) + _norms(bi, g)
        take = h > best[i]
        best[i[take]], d[i[take]] = h[take], g[take]
        open_[i] = ~(upper[i] - best[i] <= rtol * upper[i]) & take
    return best, d


def worst_deflection_rotation(C: ArrayLike, force: float, moment: float,
                              rtol: float = RTOL) -> tuple[WorstCase, WorstCase]:
    """(deflection of P (m), rotation of the platform (rad)): the worst cases of C (n, 6, 6)
    over every wrench with |f| <= ``force`` (N), |m| <= ``moment`` (N m)."""
    C = np.asarray(C, dtype=float)
    if C.ndim != 3 or C.shape[1:] != (6, 6):
        raise ValueError(f"C must be (n, 6, 6), got {C.shape}")
    C = 0.5 * (C + np.swapaxes(C, 1, 2))
    return (max_affine_norm(C[:, :3, :3], C[:, :3, 3:], force, moment, rtol),
            max_affine_norm(C[:, 3:, :3], C[:, 3:, 3:], force, moment, rtol))
