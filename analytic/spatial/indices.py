"""Local stiffness indices of a spatial machine at many poses, from its compliance C (n, 6, 6) and
stiffness K (n, 6, 6) at the tool point P, ordered (x, y, z, rx, ry, rz) -- any model's.

Blocks: C_tt (3, 3) m/N, C_tr (3, 3) m/(N m) = rad/N, C_rr (3, 3) rad/(N m); K_tt N/m, K_rr
N m/rad.  "Free" means the other three coordinates move under the load (C's block inverted),
"held" that they are held (K's block).

========================  ========  ===========================================================
index                     unit      definition
========================  ========  ===========================================================
k_trans_min, _max         N/m       eigenvalues of inv(C_tt): the stiffness of P with the
                                    platform free to rotate (zero at a parallel singularity)
k_rot_min, _max           N m/rad   eigenvalues of inv(C_rr): the rotational stiffness with P
                                    free to translate
k_trans_held_min, _max    N/m       eigenvalues of K_tt: rotations held
k_rot_held_min, _max      N m/rad   eigenvalues of K_rr: P held
ellipsoid_major, _middle, m/N       semi-axes of the compliance ellipsoid {C_tt f : |f| = 1 N}
  _minor                            (C_tt's eigenvalues; directions: :func:`ellipsoids`)
rot_ellipsoid_major, ...  rad/(N m) semi-axes of {C_rr m : |m| = 1 N m}
coupled_compliance        m/N       largest eigenvalue of C_tr inv(C_rr) C_rt = C_tt - inv(K_tt):
                                    the part of C_tt due to the platform's rotation
worst_deflection          m         max |dP| over every wrench with |f| <= F, |m| <= M
worst_rotation            rad       max |(rx, ry, rz)| over the same wrenches
kh_min, kh_max            N/m       eigenvalues of the homogenized K_h = S K S,
                                    S = diag(1, 1, 1, 1/L_c, 1/L_c, 1/L_c)
kh_condition              -         kh_max / kh_min
========================  ========  ===========================================================

The worst cases (:mod:`analytic.spatial.worst_case`): in closed form where the moment or the
force of the specification is zero (F sigma_max(C_tt), M sigma_max(C_tr) for the deflection;
F sigma_max(C_rt), M sigma_max(C_rr) for the rotation), else a maximum certified to 1e-9
relative (an attained value and a proven upper bound); a pose whose bounds do not meet gets NaN.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .worst_case import RTOL, max_affine_norm, worst_deflection_rotation

LOCAL = ("k_trans_min", "k_trans_max", "k_rot_min", "k_rot_max", "k_trans_held_min", "k_trans_held_max",
         "k_rot_held_min", "k_rot_held_max", "ellipsoid_major", "ellipsoid_middle", "ellipsoid_minor",
         "rot_ellipsoid_major", "rot_ellipsoid_middle", "rot_ellipsoid_minor", "coupled_compliance",
         "worst_deflection", "worst_rotation", "kh_min", "kh_max", "kh_condition")
"""Every local index of a spatial machine, in report order."""

UNITS = {"k_trans_min": "N/m", "k_trans_max": "N/m", "k_rot_min": "N m/rad", "k_rot_max": "N m/rad",
         "k_trans_held_min": "N/m", "k_trans_held_max": "N/m", "k_rot_held_min": "N m/rad",
         "k_rot_held_max": "N m/rad", "ellipsoid_major": "m/N", "ellipsoid_middle": "m/N", "ellipsoid_minor": "m/N",
         "rot_ellipsoid_major": "rad/(N m)", "rot_ellipsoid_middle": "rad/(N m)", "rot_ellipsoid_minor": "rad/(N m)",
         "coupled_compliance": "m/N", "worst_deflection": "m", "worst_rotation": "rad", "kh_min": "N/m",
         "kh_max": "N/m", "kh_condition": "-"}

TRANS, ROT = slice(0, 3), slice(3, 6)


def _checked(M: ArrayLike, name: str) -> NDArray:
    M = np.asarray(M, dtype=float)
    if M.ndim != 3 or M.shape[1:] != (6, 6):
        raise ValueError(f"{name} must be (n, 6, 6) (x, y, z, rx, ry, rz), got {M.shape}")
    return 0.5 * (M + np.swapaxes(M, 1, 2))


def _eig_desc(S: NDArray) -> tuple[NDArray, NDArray]:
    """Eigenvalues (n, 3), largest first, and unit eigenvectors (n, 3, 3) as columns in that
    order, each turned so that its largest component is positive (one answer per axis)."""
    w, V = np.linalg.eigh(S) if len(S) else (np.zeros((0, 3)), np.zeros((0, 3, 3)))
    w, V = w[:, ::-1], V[:, :, ::-1]
    big = np.take_along_axis(V, np.argmax(np.abs(V), axis=1)[:, None, :], axis=1)
    return w, V * np.where(big < 0, -1.0, 1.0)


def ellipsoids(C: ArrayLike) -> dict[str, tuple[NDArray, NDArray]]:
    """{"translational": (semi-axes (n, 3) m/N, directions (n, 3, 3)), "rotational": (rad/(N m),
    directions)} of the compliance ellipsoids {C_tt f : |f| = 1 N} and {C_rr m : |m| = 1 N m}:
    the eigenvalues of C_tt and C_rr, largest first, and their unit eigenvectors as columns in
    ground axes."""
    C = _checked(C, "C")
    return {"translational": _eig_desc(C[:, TRANS, TRANS]), "rotational": _eig_desc(C[:, ROT, ROT])}


def homogenized_stiffness(K: ArrayLike, length: float) -> tuple[NDArray, NDArray, NDArray]:
    """(min, max eigenvalue (N/m), condition number) of K_h = S K S, S = diag(1, 1, 1, 1/L, 1/L,
    1/L), L = ``length`` (m): each rotation measured as the displacement it gives at L from P."""
    K = _checked(K, "K")
    if not length > 0:
        raise ValueError(f"the characteristic length must be > 0 m, got {length}")
    s = np.array([1.0, 1.0, 1.0, 1.0 / length, 1.0 / length, 1.0 / length])
    w = np.linalg.eigvalsh(K * s[None, :, None] * s[None, None, :]) if len(K) else np.zeros((0, 6))
    with np.errstate(divide="ignore", invalid="ignore"):
        return w[:, 0], w[:, -1], w[:, -1] / w[:, 0]


def _coupled(C: NDArray) -> NDArray:
    """Largest eigenvalue of C_tr inv(C_rr) C_rt (m/N), C_rr by its Cholesky factor (NaN where
    C_rr is not positive definite)."""
    ok = (np.linalg.eigvalsh(C[:, ROT, ROT])[:, 0] > 0) if len(C) else np.zeros(0, dtype=bool)
    out = np.full(len(C), np.nan)
    if ok.any():
        L = np.linalg.cholesky(C[ok][:, ROT, ROT])
        X = np.linalg.solve(L, np.swapaxes(C[ok][:, TRANS, ROT], 1, 2))  # L^-1 C_rt: (n, 3, 3)
        out[ok] = np.linalg.eigvalsh(np.einsum("nki,nkj->nij", X, X))[:, -1]
    return out


def local_indices(C: ArrayLike, K: ArrayLike, force: float, moment: float, length: float,
                  rtol: float = RTOL) -> dict[str, NDArray]:
    """Every index of :data:`LOCAL`, each (n,), from C and K (n, 6, 6) under the specification
    (|f| <= force N, |m| <= moment N m) and the characteristic length (m) of the homogenized K;
    NaN at a pose whose C or K is not finite."""
    C, K = _checked(C, "C"), _checked(K, "K")
    if len(C) != len(K):
        raise ValueError(f"C and K hold different numbers of poses ({len(C)} vs {len(K)})")
    finite = np.all(np.isfinite(C), axis=(1, 2)) & np.all(np.isfinite(K), axis=(1, 2))
    values = _finite_indices(C[finite], K[finite], force, moment, length, rtol)
    out = {}
    for name in LOCAL:
        out[name] = np.full(len(C), np.nan)
        out[name][finite] = values[name]
    return out


def _finite_indices(C: NDArray, K: NDArray, force: float, moment: float, length: float,
                    rtol: float) -> dict[str, NDArray]:
    e = ellipsoids(C)
    (ct, _), (cr, _) = e["translational"], e["rotational"]
    kt = np.linalg.eigvalsh(K[:, TRANS, TRANS]) if len(K) else np.zeros((0, 3))
    kr = np.linalg.eigvalsh(K[:, ROT, ROT]) if len(K) else np.zeros((0, 3))
    deflection, rotation = worst_deflection_rotation(C, force, moment, rtol)
    kh_min, kh_max, kh_cond = homogenized_stiffness(K, length)
    with np.errstate(divide="ignore"):
        return {"k_trans_min": 1.0 / ct[:, 0], "k_trans_max": 1.0 / ct[:, 2],
                "k_rot_min": 1.0 / cr[:, 0], "k_rot_max": 1.0 / cr[:, 2],
                "k_trans_held_min": kt[:, 0], "k_trans_held_max": kt[:, 2],
                "k_rot_held_min": kr[:, 0], "k_rot_held_max": kr[:, 2],
                "ellipsoid_major": ct[:, 0], "ellipsoid_middle": ct[:, 1], "ellipsoid_minor": ct[:, 2],
                "rot_ellipsoid_major": cr[:, 0], "rot_ellipsoid_middle": cr[:, 1], "rot_ellipsoid_minor": cr[:, 2],
                "coupled_compliance": _coupled(C),
                "worst_deflection": np.where(deflection.certified, deflection.value, np.nan),
                "worst_rotation": np.where(rotation.certified, rotation.value, np.nan),
                "kh_min": kh_min, "kh_max": kh_max, "kh_condition": kh_cond}


def within(C: ArrayLike, force: float, moment: float, max_deflection: float | None,
           max_rotation: float | None) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """(deflection ok (n,), rotation ok (n,)): whether the worst-case deflection (m) and rotation
    (rad) of C (n, 6, 6) under the specification stay within the limits (None: no limit, all
    ok); a pose whose worst case is not certified, or whose C is not finite, is not within.

    Most poses are decided by bounds: max(F s_A, M s_B) <= h* <= F s_A + M s_B (s the largest
    singular value of a block: h* is at least either part alone, and at most their sum); the
    certified maximum where they do not decide."""
    C = _checked(C, "C")
    finite = np.all(np.isfinite(C), axis=(1, 2))
    F, M = float(force), float(moment)
    out = []
    for limit, rows in ((max_deflection, TRANS), (max_rotation, ROT)):
        ok = np.ones(len(C), dtype=bool) if limit is None else finite.copy()
        if limit is not None and finite.any():
            A, B = C[finite][:, rows, TRANS], C[finite][:, rows, ROT]
            s_a, s_b = (np.sqrt(np.maximum(np.linalg.eigvalsh(np.einsum("nij,nkj->nik", X, X))[:, -1], 0.0))
                        for X in (A, B))
            low, high = np.maximum(F * s_a, M * s_b), F * s_a + M * s_b
            sub = high <= limit
            open_ = ~sub & ~(low > limit)
            if open_.any():
                found = max_affine_norm(A[open_], B[open_], F, M)
                sub[open_] = found.certified & (found.value <= limit)
            ok[finite] = sub
        out.append(ok)
    return out[0], out[1]
