"""Kernels of the loaded-mode stiffness shared by the planar and spatial machines (any dimension
d = 2 or 3): the Hessians of a leg's potential at its platform point under its force F.

A pin-ended bar along u (axial compliance s_bar, length L, tension F) has on the relative motion
of its ends the Hessian u u^T / s_bar + (F / L) (I - u u^T): its axial stiffness and the string
stiffness of a bar under tension (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968,
ch. 15: the geometric stiffness of a pin-ended bar; McGuire, Gallagher & Ziemian 2000, ch. 9).
A leg whose proximal end is held by a compliant body is that bar in series with the body's
stiffness at the end: the static condensation of the end's coordinates (:func:`condense`).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def outer(a: NDArray, b: NDArray) -> NDArray:
    """(..., d, d) a b^T of (..., d) vectors."""
    return a[..., :, None] * b[..., None, :]


def bar_hessian(u: NDArray, s_bar, g: NDArray) -> NDArray:
    """(n, d, d) u u^T / s_bar + g (I - u u^T): a pin-ended bar along the unit vectors u (n, d)
    (axial compliance s_bar > 0, m/N; g = F / L its string stiffness, N/m)."""
    d = u.shape[-1]
    return outer(u, u) / s_bar + np.asarray(g)[:, None, None] * (np.eye(d) - outer(u, u))


def slider_hessian(u: NDArray, rail: NDArray, s_bar: float, s_drive: float, g: NDArray) -> NDArray:
    """(n, d, d) a bar along u (compliance s_bar, string stiffness g = F / L) whose proximal end
    rides a rail (unit, ground axes) held by a drive of compliance s_drive, the slider's
    coordinate condensed out.  With a = u . rail, v = rail - a u (b = |v|) and
    D = s_bar + a^2 s_drive + g b^2 s_bar s_drive:

        H = [(1 + g s_drive b^2) u u^T - g a s_drive (u v^T + v u^T) - g^2 s_bar s_drive v v^T] / D
            + g (I - u u^T),

    u u^T / (s_bar + a^2 s_drive) at F = 0 (the linear leg compliance); finite for a rigid bar
    (s_bar = 0) or a rigid drive (s_drive = 0: the bar's own Hessian)."""
    a = u @ rail
    v = rail - a[:, None] * u
    b2 = np.sum(v * v, axis=1)
    D = s_bar + a * a * s_drive + g * b2 * s_bar * s_drive
    d = u.shape[-1]
    return (((1 + g * s_drive * b2) / D)[:, None, None] * outer(u, u)
            - (g * a * s_drive / D)[:, None, None] * (outer(u, v) + outer(v, u))
            - (g * g * s_bar * s_drive / D)[:, None, None] * outer(v, v)
            + g[:, None, None] * (np.eye(d) - outer(u, u)))


def condense(H_bar: NDArray, K_proximal: NDArray) -> NDArray:
    """(n, d, d) H - H (K_p + H)^-1 H: the bar's Hessian H in series with the stiffness K_p
    (n, d, d) that holds its proximal end (that end's coordinates condensed out)."""
    out = H_bar - H_bar @ np.linalg.solve(K_proximal + H_bar, H_bar)
    return 0.5 * (out + np.swapaxes(out, 1, 2))


def condense_direction(H_bar: NDArray, n: NDArray, k_n: NDArray) -> NDArray:
    """(n, d, d) as :func:`condense` for a proximal end that moves along the unit vectors n
    (n, d) only, held there by the stiffness k_n (n,) (a crank rigid along itself)."""
    Hn = H_bar @ n[:, :, None]
    return H_bar - Hn @ np.swapaxes(Hn, 1, 2) / (k_n + (n[:, None, :] @ Hn)[:, 0, 0])[:, None, None]


def crank_leg_hessian(H_bar: NDArray, t: NDArray, n_turn: NDArray, s_turn: float, g_crank: NDArray,
                      s_axial: float | None, others: tuple = ()) -> NDArray:
    """(n, d, d) a bar (Hessian H_bar) whose proximal end is the tip of a crank clamped in its
    drive, that end condensed out.

    Parameters
    ----------
    t, n_turn : (n, d)        the crank's direction and the direction its tip turns in (unit)
    s_turn : float            the tip's compliance along n_turn (bending and drive), m/N
    g_crank : (n,)            N_c / l: the string stiffness of the crank turning under its
                              tension N_c (the lever-arm term of its rigid turning), N/m
    s_axial : float or None   its axial compliance; None: rigid along itself (and in ``others``)
    others : ((direction (n, d), compliance), ...)   the remaining bending directions (space)
    """
    k_turn = (np.inf if s_turn <= 0 else 1.0 / s_turn) + g_crank
    if s_axial is None:
        if not np.all(np.isfinite(k_turn)):
            return H_bar
        return condense_direction(H_bar, n_turn, k_turn)
    K_tip = outer(t, t) / s_axial + k_turn[:, None, None] * outer(n_turn, n_turn)
    for direction, s in others:
        K_tip = K_tip + outer(direction, direction) / s
    return condense(H_bar, K_tip)
