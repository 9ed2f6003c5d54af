"""Co-rotational kernels of the plane frame: beams and chord springs at large displacements.

A beam element keeps its own linear (small-strain) stiffness in a frame that turns with its
chord (Crisfield, *Non-linear Finite Element Analysis of Solids and Structures*, vol. 1, 1991,
sec. 7.3; Battini, *Co-rotational beam elements in instability problems*, KTH 2002, ch. 2).
Of the element's six global DOFs (u_i, w_i, theta_i, u_j, w_j, theta_j) only three natural
deformations strain it:

    u_bar = L_n - L_0 = (2 X_0 . d + d . d) / (L_n + L_0),   theta_1 = theta_i - alpha,   theta_2 = theta_j - alpha,

with L_0, L_n the initial and current chord lengths (d the change of the chord vector X_0: the
form keeps the stretch free of cancellation) and alpha the rotation of the chord (both
local rotations taken to (-pi, pi], so a node may turn any number of times).  Their forces are
q = (N, M_1, M_2) come from k_n, the element's linear local stiffness on those three DOFs
(:func:`natural_stiffness`: tapered, shear-deformable and released elements keep theirs), and
from the shortening of the chord by the element's own bending, (1/2) theta^T G theta
(:func:`bowing_matrix`, the local shallow arch of Crisfield sec. 7.4; the local K_G of
:mod:`fem.geometric`): with k_a the axial and k_b the bending block of k_n,

    N = k_a (u_bar + theta^T G theta / 2),   (M_1, M_2) = k_b theta + N G theta,

and the local tangent k_l = d q / d(u_bar, theta).  Without the bowing term (G = 0: released
elements) the discretization error falls as h^2; with it as h^4 (the elastica,
``tests/test_nonlinear_elastica.py``).  With c = (cos beta, sin beta) the current chord direction,
r = (-c, 0, c, 0) and z = (s, -c, 0, -s, c, 0) (global order), the internal forces and the
consistent (symmetric) tangent are

    f = B^T q,     B = [r; e_3 - z / L_n; e_6 - z / L_n],
    K_t = B^T k_l B + N z z^T / L_n + (M_1 + M_2) (r z^T + z r^T) / L_n^2.

At zero displacement k_l = k_n, B^T k_n B is the linear element stiffness and the geometric
terms vanish.

A translational spring between two distinct nodes, along the line joining them, acts along the
current chord: N = k (L_n - L_0), f = N (-e, e), K_t = k [e e^T] + N / L_n (I - e e^T) in the
blocks [[P, -P], [-P, P]] (the linear spring plus :func:`fem.geometric.chord_geometric`).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

NATURAL_DOF = (3, 2, 5)
"""The local DOFs (u_j, theta_i, theta_j) the natural deformations (u_bar, theta_1, theta_2) are."""


def natural_stiffness(K_local: NDArray) -> NDArray[np.float64]:
    """(..., 3, 3) stiffness of the natural deformations (u_bar, theta_1, theta_2) from local
    element stiffnesses (..., 6, 6) (DOFs u, v, theta per node): K_local annihilates the rigid
    motions, so its rows and columns (u_j, theta_i, theta_j) are exactly k_n.

    >>> K = np.zeros((6, 6)); K[3, 3], K[2, 2], K[5, 5], K[2, 5] = 7.0, 4.0, 4.0, 2.0
    >>> natural_stiffness(K).tolist()
    [[7.0, 0.0, 0.0], [0.0, 4.0, 2.0], [0.0, 0.0, 4.0]]
    """
    idx = np.array(NATURAL_DOF)
    return np.asarray(K_local, dtype=float)[..., idx[:, None], idx[None, :]]


def wrap(angle: NDArray) -> NDArray[np.float64]:
    """Angles (rad) taken to (-pi, pi]."""
    angle = np.asarray(angle, dtype=float)
    return np.arctan2(np.sin(angle), np.cos(angle))


def bowing_matrix(L: NDArray, phi: NDArray | float = 0.0) -> NDArray[np.float64]:
    """(..., 2, 2) G with (1/2) theta^T G theta = (1/2) int (w')^2 ds, the shortening of the chord
    by the bending of the element (its cubic shapes; theta = (theta_1, theta_2)): the rotation
    block of :func:`fem.geometric.bending_geometric` per unit N, L [[2/15, -1/30], [-1/30, 2/15]]
    without a shear area (``phi`` = 12 E I / (G A_s L^2)).

    >>> (bowing_matrix(np.array([30.0]))[0]).tolist()
    [[4.0, -1.0], [-1.0, 4.0]]
    """
    from .geometric import bending_geometric

    K = bending_geometric(np.asarray(L, dtype=float), np.ones_like(np.asarray(L, dtype=float)), phi)
    return K[..., [1, 3]][..., [1, 3], :]


def corotational_beam(X_i: NDArray, X_j: NDArray, u: NDArray, k_n: NDArray, G: NDArray | None = None
                      ) -> tuple[NDArray, NDArray, NDArray]:
    """Internal forces, tangents and natural forces of plane co-rotational beams.

    Parameters
    ----------
    X_i, X_j : (m, 2) arrays     initial end coordinates, m
    u : (m, 6) array             global end displacements (u_i, w_i, theta_i, u_j, w_j, theta_j), m, rad
    k_n : (m, 3, 3) array        natural stiffness (:func:`natural_stiffness`), its axial row
                                 uncoupled from the rotations (every element of fem's is)
    G : (m, 2, 2) array or None  bowing matrices (:func:`bowing_matrix`; zero for a released
                                 element): the local element is then the shallow arch

    Returns
    -------
    f : (m, 6)       forces the element exerts back on its nodes' DOFs, negated: the internal
                     force vector B^T q (N, N m), in global axes
    K_t : (m, 6, 6)  consistent tangent stiffness
    q : (m, 3)       natural forces (N, M_1, M_2): axial force (tension positive) and end moments

    Examples
    --------
    A rigid turn of a quarter circle strains nothing:

    >>> X_i, X_j = np.zeros((1, 2)), np.array([[1.0, 0.0]])
    >>> u = np.array([[0.0, 0.0, np.pi / 2, -1.0, 1.0, np.pi / 2]])
    >>> f, K_t, q = corotational_beam(X_i, X_j, u, np.eye(3)[None])
    >>> bool(np.allclose(q, 0.0, atol=1e-15) and np.allclose(f, 0.0, atol=1e-15))
    True
    """
    u = np.asarray(u, dtype=float)
    X0 = np.asarray(X_j, dtype=float) - np.asarray(X_i, dtype=float)
    L0 = np.linalg.norm(X0, axis=1)
    gap = u[:, 3:5] - u[:, 0:2]
    x = X0 + gap
    Ln = np.linalg.norm(x, axis=1)
    stretch = (2.0 * np.einsum("ma,ma->m", X0, gap) + np.einsum("ma,ma->m", gap, gap)) / (Ln + L0)  # L_n - L_0, no cancellation
    c, s = x[:, 0] / Ln, x[:, 1] / Ln
    cross = X0[:, 0] * gap[:, 1] - X0[:, 1] * gap[:, 0]           # X_0 x x, free of cancellation
    alpha = np.arctan2(cross, L0**2 + np.einsum("ma,ma->m", X0, gap))   # the chord's rotation, (-pi, pi]
    d = np.stack([stretch, wrap(u[:, 2] - alpha), wrap(u[:, 5] - alpha)], axis=1)
    if G is None:
        G = np.zeros((len(L0), 2, 2))
    Gt = np.einsum("mab,mb->ma", G, d[:, 1:])                     # G theta
    q = np.einsum("mab,mb->ma", k_n, d)
    q[:, 0] += k_n[:, 0, 0] * 0.5 * np.einsum("ma,ma->m", d[:, 1:], Gt)   # N of the bowed chord
    q[:, 1:] += q[:, 0, None] * Gt
    k_l = np.array(k_n, dtype=float, copy=True)
    ka = k_n[:, 0, 0]
    k_l[:, 0, 1:] += ka[:, None] * Gt
    k_l[:, 1:, 0] += ka[:, None] * Gt
    k_l[:, 1:, 1:] += ka[:, None, None] * Gt[:, :, None] * Gt[:, None, :] + q[:, 0, None, None] * G
    zero = np.zeros_like(c)
    r = np.stack([-c, -s, zero, c, s, zero], axis=1)
    z = np.stack([s, -c, zero, -s, c, zero], axis=1)
    B = np.empty((len(c), 3, 6))
    B[:, 0] = r
    B[:, 1] = -z / Ln[:, None]
    B[:, 2] = -z / Ln[:, None]
    B[:, 1, 2] += 1.0
    B[:, 2, 5] += 1.0
    f = np.einsum("mai,ma->mi", B, q)
    K_t = np.einsum("mai,mab,mbj->mij", B, k_l, B)
    K_t += (q[:, 0] / Ln)[:, None, None] * z[:, :, None] * z[:, None, :]
    rz = r[:, :, None] * z[:, None, :]
    K_t += ((q[:, 1] + q[:, 2]) / Ln**2)[:, None, None] * (rz + np.swapaxes(rz, 1, 2))
    return f, K_t, q


def corotational_chord(X_i: NDArray, X_j: NDArray, u_i: NDArray, u_j: NDArray, k: NDArray
                       ) -> tuple[NDArray, NDArray, NDArray]:
    """Internal forces (m, 4), tangents (m, 4, 4) and forces N (m,) (tension positive, N) of
    translational springs of stiffness ``k`` (m,) N/m along the chord between initial points
    X_i, X_j (m, 2) displaced by u_i, u_j (m, 2); DOFs (u_i, w_i, u_j, w_j).

    >>> f, K_t, N = corotational_chord(np.zeros((1, 2)), np.array([[2.0, 0.0]]), np.zeros((1, 2)),
    ...                                np.array([[-2.0, 2.0]]), np.array([5.0]))
    >>> float(N[0]), f[0].tolist()                  # turned 90 deg, not stretched
    (0.0, [-0.0, -0.0, 0.0, 0.0])
    """
    X0 = np.asarray(X_j, dtype=float) - np.asarray(X_i, dtype=float)
    L0 = np.linalg.norm(X0, axis=1)
    gap = np.asarray(u_j, dtype=float) - np.asarray(u_i, dtype=float)
    x = X0 + gap
    Ln = np.linalg.norm(x, axis=1)
    e = x / Ln[:, None]
    N = np.asarray(k, dtype=float) * (2.0 * np.einsum("ma,ma->m", X0, gap) + np.einsum("ma,ma->m", gap, gap)) / (Ln + L0)
    f = np.concatenate([-N[:, None] * e, N[:, None] * e], axis=1)
    ee = e[:, :, None] * e[:, None, :]
    P = np.asarray(k, dtype=float)[:, None, None] * ee + (N / Ln)[:, None, None] * (np.eye(2) - ee)
    K_t = np.concatenate([np.concatenate([P, -P], axis=2), np.concatenate([-P, P], axis=2)], axis=1)
    return f, K_t, N
