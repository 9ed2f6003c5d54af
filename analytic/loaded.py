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
    (axial compliance s_bar > 0, a number or (n,), m/N; g (n,) = F / L its string stiffness, N/m)."""
    d = u.shape[-1]
    s_bar = np.broadcast_to(np.asarray(s_bar, dtype=float), u.shape[:1])
    return outer(u, u) / s_bar[:, None, None] + np.asarray(g)[:, None, None] * (np.eye(d) - outer(u, u))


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


def perpendiculars(u: NDArray) -> NDArray:
    """(n, d, d - 1) an orthonormal basis Q of the plane (line) normal to each unit u (n, d)."""
    if u.shape[-1] == 2:
        return np.stack([-u[:, 1], u[:, 0]], axis=1)[:, :, None]
    seed = np.where(np.abs(u[:, :1]) < 0.6, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    a = np.cross(u, seed)
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    return np.stack([a, np.cross(u, a)], axis=2)


def rigid_rod(K_proximal: NDArray, u: NDArray, g: NDArray) -> NDArray:
    """(n, d, d) a bar rigid along u (string stiffness g (n,)) in series with the stiffness K_p
    (n, d, d) at its proximal end: the limit s_bar -> 0 of :func:`condense`,
    K_p - K_p Q (Q^T (K_p + g I) Q)^+ Q^T K_p (Q :func:`perpendiculars`; the pseudo-inverse where
    the end is free across the bar at zero load)."""
    Q = perpendiculars(u)
    KQ = K_proximal @ Q
    inner = np.swapaxes(Q, 1, 2) @ KQ + g[:, None, None] * np.eye(Q.shape[-1])
    out = K_proximal - KQ @ np.linalg.pinv(inner, rcond=1e-12, hermitian=True) @ np.swapaxes(KQ, 1, 2)
    return 0.5 * (out + np.swapaxes(out, 1, 2))


def rigid_rod_on_line(u: NDArray, n: NDArray, k_n: NDArray, g: NDArray) -> NDArray:
    """(n, d, d) a bar rigid along u (string stiffness g) whose proximal end moves along n only,
    held there by k_n (n,) (a rigid crank turning on its drive): the end's travel is
    delta = c . dA with c = u / (u . n), so with m = n - (u . n) u,
    H = (k_n + g |m|^2) c c^T + g (I - u u^T - c m^T - m c^T)."""
    un = np.sum(u * n, axis=1)
    c = u / un[:, None]
    m = n - un[:, None] * u
    d = u.shape[-1]
    m2 = np.sum(m * m, axis=1)
    return ((k_n + g * m2)[:, None, None] * outer(c, c)
            + g[:, None, None] * (np.eye(d) - outer(u, u) - outer(c, m) - outer(m, c)))


def crank_leg_hessian(u: NDArray, s_bar: float, g: NDArray, t: NDArray, n_turn: NDArray, s_turn: float,
                      g_crank: NDArray, s_axial: float | None, others: tuple = ()) -> NDArray:
    """(n, d, d) a bar along u (compliance s_bar, 0: rigid; string stiffness g (n,)) whose
    proximal end is the tip of a crank clamped in its drive, that end condensed out.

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
        K_tip = k_turn[:, None, None] * outer(n_turn, n_turn)
        if s_bar > 0:
            H_bar = bar_hessian(u, s_bar, g)
            return H_bar if not np.all(np.isfinite(k_turn)) else condense_direction(H_bar, n_turn, k_turn)
        if not np.all(np.isfinite(k_turn)):
            raise ValueError("a crank rigid in every direction on a rigid rod: the leg is rigid")
        return rigid_rod_on_line(u, n_turn, k_turn, g)
    K_tip = outer(t, t) / s_axial + k_turn[:, None, None] * outer(n_turn, n_turn)
    for direction, s in others:
        K_tip = K_tip + outer(direction, direction) / s
    return condense(bar_hessian(u, s_bar, g), K_tip) if s_bar > 0 else rigid_rod(K_tip, u, g)
