"""Span loads of beam elements: exact fixed-end forces of prismatic and tapered elements by the
force method, like the element's stiffness (:mod:`fem.elements`).

A distributed load on an element, per unit length, has local components p_x (along x') and
p_y (along y', x' turned +90 deg), each a polynomial of degree <= 2 in u = 1 - s/L (u = 1 at
node i, 0 at node j): p(u) = c0 + c1 u + c2 u^2 (N/m).

The element clamped at i, free at j: the load alone moves j by (force method, unit loads at j)

    u_p = int N_p / (E A) ds,  v_p = int M_p (L - s) / (E I) ds,  theta_p = int M_p / (E I) ds,

    N_p(u) = L (c0 u + c1 u^2 / 2 + c2 u^3 / 3)             (axial force of the load beyond s)
    M_p(u) = L^2 (c0 u^2 / 2 + c1 u^3 / 6 + c2 u^4 / 12)     (its moment at s)

so with A_k = int_0^1 u^k / (E A) dt and I_k = int_0^1 u^k / (E I) dt (closed forms,
:func:`fem.sections.inverse_law_moments`): u_p = L^2 (c0 A1 + c1 A2 / 2 + c2 A3 / 3) for p_x,
v_p = L^4 (c0 I3 / 2 + c1 I4 / 6 + c2 I5 / 12), theta_p = L^3 (c0 I2 / 2 + c1 I3 / 6 + c2 I4 / 12)
for p_y.  Clamping j as well, its end forces q_j = -F^-1 (u_p, v_p, theta_p) (F the element's
cantilever flexibility), and q_i from the element's equilibrium with the load.  These are the
forces the nodes exert on the element (local axes, :mod:`fem.elements`'s convention); the
structure is loaded by their opposite at the nodes.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

DIRECTIONS = ("local_x", "local_z", "global_y", "global_z")
"""Directions of a member load: along the member (local_x), perpendicular to it (local_z: the
member's direction turned +90 deg, the element's y'), or along the global y or z axis (N per
m of member length)."""


def fixed_end_forces(L: NDArray, A_moments: NDArray, I_moments: NDArray, px: NDArray, py: NDArray,
                     S_moments: NDArray | None = None) -> NDArray:
    """(m, 6) forces the nodes exert on clamped-clamped elements under their span loads.

    Parameters
    ----------
    L : (m,) element lengths, m
    A_moments : (4, m) int_0^1 u^k / (E A) dt, k = 0..3
    I_moments : (6, m) int_0^1 u^k / (E I) dt, k = 0..5
    px, py : (3, m) polynomial coefficients (c0, c1, c2) of the local load components, N/m
    S_moments : (4, m) int_0^1 u^k / (G As) dt, k = 0..3, optional
        Shear flexibility (a Timoshenko element, the space solver's): the load's shear force
        V_p = L (c0 u + c1 u^2 / 2 + c2 u^3 / 3) adds L^2 (c0 S1 + c1 S2 / 2 + c2 S3 / 3) to v_p
        and L S0 to the flexibility b2.
    """
    L = np.asarray(L, dtype=float)
    A0, A1, A2, A3 = A_moments
    I0, I1, I2, I3, I4, I5 = I_moments
    c0, c1, c2 = px
    d0, d1, d2 = py
    u_p = L**2 * (c0 * A1 + c1 * A2 / 2 + c2 * A3 / 3)
    v_p = L**4 * (d0 * I3 / 2 + d1 * I4 / 6 + d2 * I5 / 12)
    t_p = L**3 * (d0 * I2 / 2 + d1 * I3 / 6 + d2 * I4 / 12)
    a0, b0, b1, b2 = L * A0, L * I0, L**2 * I1, L**3 * I2
    if S_moments is not None:
        S0, S1, S2, S3 = S_moments
        v_p = v_p + L**2 * (d0 * S1 + d1 * S2 / 2 + d2 * S3 / 3)
        b2 = b2 + L * S0
    det = b0 * b2 - b1**2
    Fx_j = -u_p / a0
    Fy_j = -(b0 * v_p - b1 * t_p) / det
    M_j = -(-b1 * v_p + b2 * t_p) / det
    total_x = L * (c0 + c1 / 2 + c2 / 3)
    total_y = L * (d0 + d1 / 2 + d2 / 3)
    moment_y = L**2 * (d0 / 2 + d1 / 6 + d2 / 12)   # int p_y s ds about node i
    Fx_i = -Fx_j - total_x
    Fy_i = -Fy_j - total_y
    M_i = -M_j - Fy_j * L - moment_y
    return np.stack([Fx_i, Fy_i, M_i, Fx_j, Fy_j, M_j], axis=-1)


def span_section_forces(px: NDArray, py: NDArray, L: NDArray, s: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """The span load's part of N, V, M at stations ``s`` (m from node i), (m, k) each:
    -int_0^s p_x, +int_0^s p_y, +int_0^s p_y(t) (s - t) dt (add to the end-force terms of
    :func:`fem.elements.section_forces`)."""
    L = np.asarray(L, dtype=float)[:, None]
    t = np.asarray(s, dtype=float) / L          # fraction from node i
    # p(u) with u = 1 - t: write in t: p = a0 + a1 t + a2 t^2
    def in_t(c):
        c0, c1, c2 = (np.asarray(v, dtype=float)[:, None] for v in c)
        return c0 + c1 + c2, -(c1 + 2 * c2), c2
    a0, a1, a2 = in_t(px)
    b0, b1, b2 = in_t(py)
    N = -L * (a0 * t + a1 * t**2 / 2 + a2 * t**3 / 3)
    V = L * (b0 * t + b1 * t**2 / 2 + b2 * t**3 / 3)
    M = L**2 * (b0 * t**2 / 2 + b1 * t**3 / 6 + b2 * t**4 / 12)
    return N, V, M


def linear_coefficients(q_i: NDArray, q_j: NDArray) -> NDArray:
    """(3, m) coefficients in u of a load linear from ``q_i`` at node i to ``q_j`` at node j."""
    q_i, q_j = np.asarray(q_i, dtype=float), np.asarray(q_j, dtype=float)
    return np.stack([q_j, q_i - q_j, np.zeros_like(q_i)])


def quadratic_coefficients(q_i: NDArray, q_mid: NDArray, q_j: NDArray) -> NDArray:
    """(3, m) coefficients in u of the quadratic through the values at u = 1, 1/2, 0."""
    q_i, q_mid, q_j = (np.asarray(v, dtype=float) for v in (q_i, q_mid, q_j))
    c0 = q_j
    c2 = 2 * q_i - 4 * q_mid + 2 * q_j
    c1 = q_i - q_j - c2
    return np.stack([c0, c1, c2])
