"""Local stiffness indices of a planar machine at many poses, from its compliance C (n, 3, 3)
and stiffness K (n, 3, 3) at the tool point P, ordered (y, z, phi) -- any model's.

Blocks: C_tt (2, 2) m/N, c = C_tp (2,) 1/N (the translation of P per unit moment, equal by
symmetry to the rotation per unit force, rad/N), C_pp rad/(N m).

===================  =========  =============================================================
index                unit       definition
===================  =========  =============================================================
k_trans_min, _max    N/m        eigenvalues of inv(C_tt): the stiffness of P in y-z with the
                                platform free to rotate (zero at a parallel singularity)
k_rot                N m/rad    1 / C_pp: the rotational stiffness with the translations free
ellipse_major, _minor m/N       semi-axes of the compliance ellipse {C_tt f : |f| = 1 N}: the
                                displacement of P under every unit force, rotation free
ellipse_angle        rad        direction of the major semi-axis, in (-pi/2, pi/2]
coupled_compliance   m/N        |c|^2 / C_pp: the part of C_tt due to the platform's rotation
                                (C_tt minus the rotation-held inv(K_tt) = c c^T / C_pp, rank one,
                                along c)
worst_deflection     m          max |dP| over all wrenches with |f| <= F, |m_x| <= M
worst_rotation       rad        max |dphi| over the same wrenches: F |c| + M C_pp
kh_min, kh_max       N/m        eigenvalues of the homogenized K_h = S K S, S = diag(1, 1, 1/L_c)
kh_condition         -          kh_max / kh_min
===================  =========  =============================================================

The worst-case deflection, derived: dP = C_tt f + c m is affine in (f, m), so |dP| is convex
and its maximum over the convex set |f| <= F, |m| <= M lies at an extreme point: |f| = F and
m = s M, s = +/-1.  With f = F (cos t, sin t), Q = C_tt^2, w = C_tt c,

    g(t) = |dP|^2 = alpha + beta cos 2t + gamma sin 2t + delta cos t + epsilon sin t,
    alpha = F^2 (Q11 + Q22) / 2 + M^2 |c|^2,  beta = F^2 (Q11 - Q22) / 2,  gamma = F^2 Q12,
    delta = 2 s F M w1,  epsilon = 2 s F M w2,

and g'(t) = 0 becomes, with x = tan(t / 2), the quartic

    (2 gamma - epsilon) x^4 + (8 beta - 2 delta) x^3 - 12 gamma x^2 - (8 beta + 2 delta) x
    + (2 gamma + epsilon) = 0

(t = pi, x infinite, is the fifth candidate).  The maximum of g over its stationary points,
both signs s, is the worst-case |dP|^2: roots of a quartic, in closed form.  (The frame is
turned first where the quartic's leading coefficient vanishes; g does not depend on the frame.)
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from analytic.eig_closed import eigvalsh2, eigvalsh3, eigvalsh3_entries

LOCAL = ("k_trans_min", "k_trans_max", "k_rot", "ellipse_major", "ellipse_minor",
         "ellipse_angle", "coupled_compliance", "worst_deflection", "worst_rotation", "kh_min", "kh_max",
         "kh_condition")
"""Every local index, in report order."""

UNITS = {"k_trans_min": "N/m", "k_trans_max": "N/m", "k_rot": "N m/rad",
         "ellipse_major": "m/N", "ellipse_minor": "m/N", "ellipse_angle": "rad", "coupled_compliance": "m/N",
         "worst_deflection": "m", "worst_rotation": "rad", "kh_min": "N/m", "kh_max": "N/m", "kh_condition": "-"}

POINT_PLATFORM = ("k_trans_min", "k_trans_max", "ellipse_major", "ellipse_minor", "ellipse_angle",
                  "worst_deflection", "kh_min", "kh_max", "kh_condition")
"""The indices of a point platform (C and K of 2 x 2, no rotation): k_rot, coupled_compliance
and worst_rotation do not apply and are left out (never 0); with no rotation to hold, the
ellipse is C itself, worst_deflection = F * ellipse_major and K_h = K."""

DIRECTIONS = ("ellipse_angle",)
"""Indices that are directions: mapped and listed per point, not averaged (the weakest
translation's direction is the ellipse's major axis, ellipse_angle)."""


def _sym2(M: NDArray) -> NDArray:
    return 0.5 * (M + np.swapaxes(M, -1, -2))


def _eig2(S: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """Eigenvalues (larger, smaller) and the larger's direction angle in (-pi/2, pi/2] of
    symmetric 2 x 2 matrices (n, 2, 2), in closed form."""
    a, b, d = S[:, 0, 0], S[:, 0, 1], S[:, 1, 1]
    w = eigvalsh2(S)
    angle = 0.5 * np.arctan2(2.0 * b, a - d)
    angle = np.where(angle <= -0.5 * np.pi, angle + np.pi, angle)
    return w[:, 1], w[:, 0], angle


def compliance_ellipse(C: ArrayLike) -> dict[str, NDArray[np.float64]]:
    """Semi-axes (m/N) and major-axis angle (rad) of {C_tt f : |f| = 1}, the same of the
    rotation-held ellipse inv(K_tt) = C_tt - c c^T / C_pp, and the coupled part |c|^2 / C_pp
    with its direction.  For a point platform, C (n, 2, 2): its ellipse only (major, minor,
    angle) -- there is no rotation to hold or to couple."""
    C = np.asarray(C, dtype=float)
    if C.shape[-1] == 2:
        major, minor, angle = _eig2(_sym2(C))
        return {"major": major, "minor": minor, "angle": angle}
    C_tt, c, C_pp = _sym2(C[:, :2, :2]), 0.5 * (C[:, :2, 2] + C[:, 2, :2]), C[:, 2, 2]
    major, minor, angle = _eig2(C_tt)
    held = C_tt - c[:, :, None] * c[:, None, :] / C_pp[:, None, None]
    h_major, h_minor, h_angle = _eig2(held)
    return {"major": major, "minor": minor, "angle": angle, "held_major": h_major, "held_minor": h_minor,
            "held_angle": h_angle, "coupled": np.sum(c * c, axis=1) / C_pp, "coupled_angle": np.arctan2(c[:, 1], c[:, 0])}


def worst_case(C: ArrayLike, force: float, moment: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(max |dP| (m), max |dphi| (rad)) over every wrench with |f| <= force (N) and |m_x| <=
    moment (N m), per pose (see the module docstring for the derivation)."""
    C = np.asarray(C, dtype=float)
    F, M = float(force), float(moment)
    if F < 0 or M < 0:
        raise ValueError("the specification's force and moment are magnitudes (>= 0)")
    A, c, C_pp = _sym2(C[:, :2, :2]), 0.5 * (C[:, :2, 2] + C[:, 2, :2]), C[:, 2, 2]
    rotation = F * np.hypot(c[:, 0], c[:, 1]) + M * np.abs(C_pp)
    n = len(C)
    if F == 0.0:
        return M * np.hypot(c[:, 0], c[:, 1]), rotation
    if M == 0.0:  # the largest singular value of C_tt, which is symmetric positive definite
        return F * np.abs(_eig2(A)[0]), rotation
    best = np.zeros(n)
    ratio = M / F  # |A f + c m| = F |A u + c (m / F)|, |u| = 1: no F^2 to overflow
    for s in ((1.0, -1.0) if M > 0 else (1.0,)):
        best = np.maximum(best, _max_on_circle(A, s * ratio * c, 1.0))
    with np.errstate(over="ignore"):
        return F * np.sqrt(best), rotation


def deflection_within(C: ArrayLike, force: float, moment: float, limit: float) -> NDArray[np.bool_]:
    """(n,) whether :func:`worst_case`'s |dP| stays <= ``limit`` (m), deciding most poses by
    bounds: |dP| <= F a1 + M |c| (a1 the largest eigenvalue of C_tt) and |dP| >= |dP| at the
    forces along C_tt's major axis with the worse moment sign; the closed form where they do not
    decide."""
    C = np.asarray(C, dtype=float)
    A, c = _sym2(C[:, :2, :2]), 0.5 * (C[:, :2, 2] + C[:, 2, :2])
    F, M = float(force), float(moment)
    a1, _, angle = _eig2(A)
    upper = F * np.abs(a1) + M * np.hypot(c[:, 0], c[:, 1])
    e = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    Ae = np.einsum("nij,nj->ni", A, e) * F
    lower = np.zeros(len(C))
    for sf in (1.0, -1.0):
        for sm in ((1.0, -1.0) if M > 0 else (1.0,)):
            lower = np.maximum(lower, np.hypot(*(sf * Ae + sm * M * c).T))
    out = upper <= limit
    open_ = ~out & ~(lower > limit)
    if np.any(open_):
        out[open_] = worst_case(C[open_], F, M)[0] <= limit
    return out


TURNS = (0.0, 0.5, 1.1)
"""Frames tried for the quartic (rad): the one with the largest leading coefficient is used."""


def _max_on_circle(A: NDArray, b: NDArray, F: float) -> NDArray:
    """max over |f| = F of |A f + b|^2, A (n, 2, 2) symmetric, b (n, 2)."""
    n = len(A)
    best_coef, best_turn = None, np.zeros(n)
    for turn in TURNS:  # pick, per pose, the frame that keeps the quartic of degree 4
        coef = _quartic(A, b, F, turn)
        score = np.abs(coef[:, 0]) / np.maximum(np.abs(coef).max(axis=1), 1e-300)
        if best_coef is None:
            best_coef, best_score = coef, score
        else:
            take = score > best_score
            best_coef[take], best_score[take], best_turn[take] = coef[take], score[take], turn
    coef = best_coef
    lead = coef[:, 0]
    flat = ~(np.abs(lead) > 1e-12 * np.maximum(np.abs(coef).max(axis=1), 1e-300))  # g constant or degenerate
    companion = np.zeros((n, 4, 4))
    companion[:, 1:, :3] = np.eye(3)
    safe = np.where(flat, 1.0, lead)
    companion[:, :, 3] = -(coef[:, :0:-1] / safe[:, None])
    companion[flat] = np.diag([1.0, 1.0, 1.0], -1)  # any roots: g is sampled below as well
    roots = np.linalg.eigvals(companion)
    t = 2.0 * np.arctan(roots.real)                  # every root's real part: a lower bound at worst
    t = np.concatenate([t, np.full((n, 1), np.pi), np.zeros((n, 1)), np.full((n, 1), 0.5 * np.pi),
                        np.full((n, 1), -0.5 * np.pi)], axis=1) + best_turn[:, None]
    u = np.stack([np.cos(t), np.sin(t)], axis=-1) * F          # (n, k, 2) forces on the circle
    d = np.einsum("nij,nkj->nki", A, u) + b[:, None, :]
    return np.max(np.sum(d * d, axis=-1), axis=1)


def _quartic(A: NDArray, b: NDArray, F: float, turn: float) -> NDArray:
    """Coefficients (n, 5), highest power first, of g'(t) = 0 in x = tan(t / 2), t measured
    from the direction ``turn`` (rad)."""
    ct, st = np.cos(turn), np.sin(turn)
    R = np.array([[ct, -st], [st, ct]])
    A_r = R.T @ A @ R
    b_r = b @ R
    Q = A_r @ A_r
    w = np.einsum("nij,nj->ni", A_r, b_r)  # (A b) in the turned frame: g = F^2 u'Qu + 2F w'u + |b|^2
    beta = F * F * 0.5 * (Q[:, 0, 0] - Q[:, 1, 1])
    gamma = F * F * Q[:, 0, 1]
    delta, epsilon = 2.0 * F * w[:, 0], 2.0 * F * w[:, 1]
    return np.stack([2 * gamma - epsilon, 8 * beta - 2 * delta, -12 * gamma, -(8 * beta + 2 * delta),
                     2 * gamma + epsilon], axis=1)


def homogenized_stiffness(K: ArrayLike, length: float) -> tuple[NDArray, NDArray, NDArray]:
    """(min, max eigenvalue (N/m), condition number) of K_h = S K S, S = diag(1, 1, 1/length):
    the rotation measured as the displacement it gives at ``length`` (m) from P."""
    K = np.asarray(K, dtype=float)
    if not length > 0:
        raise ValueError(f"the characteristic length must be > 0 m, got {length}")
    s = np.array([1.0, 1.0, 1.0 / length])
    Kh = _sym2(K * s[None, :, None] * s[None, None, :])
    w = eigvalsh3(Kh) if len(K) else np.zeros((0, 3))  # closed form: 3x numpy's LAPACK loop on 10^4 poses
    with np.errstate(divide="ignore", invalid="ignore"):
        return w[:, 0], w[:, -1], w[:, -1] / w[:, 0]


def local_indices(C: ArrayLike, K: ArrayLike, force: float, moment: float, length: float) -> dict[str, NDArray]:
    """Every index of :data:`LOCAL`, each (n,), from C and K (n, 3, 3) under the specification
    (|f| <= force N, |m_x| <= moment N m) and the characteristic length (m); for a point
    platform, C and K (n, 2, 2), the indices of :data:`POINT_PLATFORM` only (a spatial machine's
    6 x 6 are refused: :mod:`analytic.spatial.indices` has its indices).

    Computed entry by entry on contiguous (n,) vectors -- the same operations, in the same
    order, as :func:`compliance_ellipse`, :func:`worst_case` and :func:`homogenized_stiffness`
    (so the same values, bit for bit), without their (n, 3, 3) temporaries or the
    rotation-held ellipse no index reads."""
    for name, M in (("C", C), ("K", K)):
        if np.ndim(M) < 2 or np.shape(M)[-2:] not in ((2, 2), (3, 3)) or np.shape(M) != np.shape(C):
            raise ValueError(f"{name} must be (n, 3, 3) (y, z, phi) or (n, 2, 2) (y, z) like C, got {np.shape(M)}: "
                             "a spatial machine's indices are analytic.spatial.indices'")
    if np.shape(C)[-1] == 2:
        return point_platform_indices(C, K, force)
    C = np.asarray(C, dtype=float).reshape(-1, 3, 3)
    K = np.asarray(K, dtype=float).reshape(-1, 3, 3)
    F, M = float(force), float(moment)
    if F < 0 or M < 0:
        raise ValueError("the specification's force and moment are magnitudes (>= 0)")
    if not length > 0:
        raise ValueError(f"the characteristic length must be > 0 m, got {length}")
    a, d = _entry(C, 0, 0), _entry(C, 1, 1)
    b = 0.5 * (C[:, 0, 1] + C[:, 1, 0])                  # C_tt, symmetrized as _sym2 does
    c0, c1, C_pp = 0.5 * (C[:, 0, 2] + C[:, 2, 0]), 0.5 * (C[:, 1, 2] + C[:, 2, 1]), _entry(C, 2, 2)
    mean, half = 0.5 * (a + d), np.hypot(0.5 * (a - d), b)
    major, minor = mean + half, mean - half
    angle = 0.5 * np.arctan2(2.0 * b, a - d)
    angle = np.where(angle <= -0.5 * np.pi, angle + np.pi, angle)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        k_min, k_max, k_rot = 1.0 / major, 1.0 / minor, 1.0 / C_pp
        coupled = (c0 * c0 + c1 * c1) / C_pp
        c_norm = np.hypot(c0, c1)
        rotation = F * c_norm + M * np.abs(C_pp)
        if F == 0.0:
            deflection = M * c_norm
        elif M == 0.0:  # the largest singular value of C_tt (symmetric positive definite)
            deflection = F * np.abs(major)
        else:
            deflection = worst_case(C, F, M)[0]
        kh_min, kh_max, kh_cond = _homogenized(K, length)
    return {"k_trans_min": k_min, "k_trans_max": k_max, "k_rot": k_rot,
            "ellipse_major": major, "ellipse_minor": minor, "ellipse_angle": angle,
            "coupled_compliance": coupled, "worst_deflection": deflection, "worst_rotation": rotation,
            "kh_min": kh_min, "kh_max": kh_max, "kh_condition": kh_cond}


def _entry(M: NDArray, i: int, j: int) -> NDArray[np.float64]:
    """Entry (i, j) of (n, k, k) matrices as a contiguous (n,) vector."""
    return np.ascontiguousarray(M[:, i, j])


def _homogenized(K: NDArray, length: float) -> tuple[NDArray, NDArray, NDArray]:
    """:func:`homogenized_stiffness` of (n, 3, 3) K entry by entry: K_h's entries are
    (K_ij s_i) s_j symmetrized, s = (1, 1, 1/length), as the matrix product forms them."""
    s = 1.0 / length
    w = eigvalsh3_entries(_entry(K, 0, 0), _entry(K, 1, 1), (K[:, 2, 2] * s) * s, 0.5 * (K[:, 0, 1] + K[:, 1, 0]),
                          0.5 * (K[:, 0, 2] * s + K[:, 2, 0] * s), 0.5 * (K[:, 1, 2] * s + K[:, 2, 1] * s))
    return w[0], w[2], w[2] / w[0]


def point_platform_indices(C: ArrayLike, K: ArrayLike, force: float) -> dict[str, NDArray]:
    """The indices of :data:`POINT_PLATFORM`, each (n,), from C and K (n, 2, 2) of a point
    platform under the specification |f| <= force (N): the compliance ellipse {C f : |f| = 1}
    (semi-axes the eigenvalues of C, m/N), its inverse the stiffness eigenvalues (N/m), the
    worst |dP| = F ellipse_major (m), and K's eigenvalues (K_h = K: nothing to homogenize)."""
    C = np.asarray(C, dtype=float).reshape(-1, 2, 2)
    K = np.asarray(K, dtype=float).reshape(-1, 2, 2)
    if force < 0:
        raise ValueError("the specification's force is a magnitude (>= 0)")
    major, minor, angle = (compliance_ellipse(C)[k] for k in ("major", "minor", "angle"))
    k_max, k_min, _ = _eig2(_sym2(K))
    with np.errstate(divide="ignore", invalid="ignore"):
        return {"k_trans_min": 1.0 / major, "k_trans_max": 1.0 / minor, "ellipse_major": major, "ellipse_minor": minor,
                "ellipse_angle": angle, "worst_deflection": float(force) * np.abs(major), "kh_min": k_min,
                "kh_max": k_max, "kh_condition": k_max / k_min}
