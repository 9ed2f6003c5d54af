"""Small twists and wrenches of rigid bodies in space: moving a compliance or a stiffness from one
reference point to another and turning it between axes, vectorized over poses.

Conventions (those of :mod:`analytic.spatial`): a twist t = (dx, dy, dz, rx, ry, rz) of a body
at a point is the small displacement of that point (m) and the body's small rotation about the
ground axes (rad); a wrench w = (fx, fy, fz, mx, my, mz) acts at the same point (N, N m) in the
same axes, so that w . t is work.  A compliance C (t = C w) and a stiffness K (w = K t) are
referred to a point.

The twist of a rigid body at B from its twist at A, and the wrench at A equivalent to one at B:

    t_B = T(r) t_A,   w_A = T(r)^T w_B,   T(r) = [[I, -[r]x], [0, I]],   r = B - A,

([r]x v = r x v), so C_B = T C_A T^T and K_A = T^T K_B T (Featherstone, "Rigid Body Dynamics
Algorithms", 2008, sec. 2.8; the adjoint of a translation).  Axes turned by R (its columns the
new axes in the old ones): t_old = Q t_new, Q = diag(R, R), C_old = Q C_new Q^T.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def cross_matrix(r: ArrayLike) -> NDArray:
    """(..., 3, 3) [r]x of (..., 3) vectors r: [r]x v = r x v.

    >>> [float(v) for v in cross_matrix([1.0, 2.0, 3.0]) @ np.array([0.0, 0.0, 1.0])]
    [2.0, -1.0, 0.0]
    """
    r = np.asarray(r, dtype=float)
    X = np.zeros(r.shape[:-1] + (3, 3))
    X[..., 0, 1], X[..., 0, 2] = -r[..., 2], r[..., 1]
    X[..., 1, 0], X[..., 1, 2] = r[..., 2], -r[..., 0]
    X[..., 2, 0], X[..., 2, 1] = -r[..., 1], r[..., 0]
    return X


def twist_transform(r: ArrayLike) -> NDArray:
    """(..., 6, 6) T(r) of t_B = T t_A for r = B - A, (..., 3) m."""
    r = np.asarray(r, dtype=float)
    T = np.zeros(r.shape[:-1] + (6, 6))
    T[..., [0, 1, 2, 3, 4, 5], [0, 1, 2, 3, 4, 5]] = 1.0
    T[..., :3, 3:] = -cross_matrix(r)
    return T


def move_compliance(C: ArrayLike, r: ArrayLike) -> NDArray:
    """(..., 6, 6) compliance at B = A + r of a body whose compliance at A is ``C`` (..., 6, 6):
    T(r) C T(r)^T."""
    T = twist_transform(r)
    return T @ np.asarray(C, dtype=float) @ np.swapaxes(T, -1, -2)


def move_stiffness(K: ArrayLike, r: ArrayLike) -> NDArray:
    """(..., 6, 6) stiffness at B = A + r of a body whose stiffness at A is ``K`` (..., 6, 6):
    T(-r)^T K T(-r) (the twist at A is T(-r) times the twist at B)."""
    T = twist_transform(-np.asarray(r, dtype=float))
    return np.swapaxes(T, -1, -2) @ np.asarray(K, dtype=float) @ T


def turn(M: ArrayLike, R: ArrayLike) -> NDArray:
    """(..., 6, 6) Q M Q^T, Q = diag(R, R): a compliance or stiffness given in the axes whose
    columns in the ground axes are R (..., 3, 3), in the ground axes."""
    R = np.asarray(R, dtype=float)
    Q = np.zeros(R.shape[:-2] + (6, 6))
    Q[..., :3, :3] = R
    Q[..., 3:, 3:] = R
    return Q @ np.asarray(M, dtype=float) @ np.swapaxes(Q, -1, -2)


def revolute_twist(centre: ArrayLike, axis: ArrayLike, at: ArrayLike) -> NDArray:
    """(..., 6) unit twist at ``at`` of a turn about the unit ``axis`` through ``centre``:
    (axis x (at - centre), axis), m/rad and 1."""
    a = np.asarray(axis, dtype=float)
    arm = np.asarray(at, dtype=float) - np.asarray(centre, dtype=float)
    a, arm = np.broadcast_arrays(a, arm)
    return np.concatenate([np.cross(a, arm), a], axis=-1)


def prismatic_twist(axis: ArrayLike) -> NDArray:
    """(..., 6) unit twist of a slide along the unit ``axis``: (axis, 0)."""
    a = np.asarray(axis, dtype=float)
    return np.concatenate([a, np.zeros_like(a)], axis=-1)
