"""Mass matrices of beam elements and point masses.

Consistent: the element's own shape functions -- linear for the axial displacement, cubic
Hermite for the transverse one -- integrated against the mass per length mu(s) = rho(s) A(s)
(and, optionally, the rotary inertia rho(s) I(s) against the slopes), by 8-point Gauss-Legendre
quadrature: exact for polynomial laws (rho and A constant, linear or SquaredLinear: mu of degree
<= 3, integrands of degree <= 9); for general callable laws a quadrature of that order.  For a
prismatic element this is the textbook matrix (mu L / 420 [156, 22 L, 54, -13 L; ...]).

Lumped: the element's mass split between its nodes' translations by the lever rule (int mu
(1 - t) and int mu t), none on the rotations.

A released end (:meth:`fem.FrameModel.release`) moves with the element's static shape: the
mass matrix is transformed by the same condensation as the stiffness (M_c = T^T M T).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .elements import release_shape

GAUSS_POINTS = 8


def _shape_functions(t: NDArray, L: NDArray):
    """Axial (2, q), transverse Hermite (4, m, q) and their slopes d/ds (4, m, q)."""
    L = L[:, None]
    ax = np.stack([1 - t, t])
    h = np.stack([np.broadcast_to(1 - 3 * t**2 + 2 * t**3, (len(L), len(t))), L * (t - 2 * t**2 + t**3),
                  np.broadcast_to(3 * t**2 - 2 * t**3, (len(L), len(t))), L * (-(t**2) + t**3)])
    dh = np.stack([(-6 * t + 6 * t**2) / L, np.broadcast_to(1 - 4 * t + 3 * t**2, (len(L), len(t))),
                   (6 * t - 6 * t**2) / L, np.broadcast_to(-2 * t + 3 * t**2, (len(L), len(t)))])
    return ax, h, dh


def element_mass_local(L: NDArray, mu: NDArray, mu_r: NDArray | None = None, lumped: bool = False) -> NDArray:
    """(m, 6, 6) local mass matrices from the mass per length ``mu`` (m, q) and, optionally,
    the rotary inertia per length ``mu_r`` (m, q) (kg m) at the Gauss points of
    :func:`gauss_points`."""
    t, w = gauss_points()
    L = np.asarray(L, dtype=float)
    m = len(L)
    M = np.zeros((m, 6, 6))
    ax, h, dh = _shape_functions(t, L)
    if lumped:
        M[:, 0, 0] = M[:, 1, 1] = L * np.sum(w * mu * (1 - t), axis=1)
        M[:, 3, 3] = M[:, 4, 4] = L * np.sum(w * mu * t, axis=1)
        return M
    A = L[:, None, None] * np.einsum("q,aq,bq,mq->mab", w, ax, ax, mu)
    for a, i in enumerate((0, 3)):
        for b, j in enumerate((0, 3)):
            M[:, i, j] = A[:, a, b]
    T = L[:, None, None] * np.einsum("q,amq,bmq,mq->mab", w, h, h, mu)
    if mu_r is not None:
        T = T + L[:, None, None] * np.einsum("q,amq,bmq,mq->mab", w, dh, dh, mu_r)
    idx = (1, 2, 4, 5)
    for a, i in enumerate(idx):
        for b, j in enumerate(idx):
            M[:, i, j] = T[:, a, b]
    return M


def gauss_points() -> tuple[NDArray, NDArray]:
    """Gauss-Legendre points and weights on [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    return 0.5 * (x + 1.0), 0.5 * w


def condense_mass(M_local: NDArray, K_full: NDArray, flags: NDArray) -> NDArray:
    """M_c = T^T M T for released ends: the released rotation follows the element's static
    shape (:func:`fem.elements.release_shape`); the released rows and columns zero."""
    return shape_condensed(M_local, release_shape(K_full, flags))


def shape_condensed(M_local: NDArray, shape: tuple[NDArray, NDArray, NDArray]) -> NDArray:
    """(m, n, n) element mass matrices with the released DOFs following the static ``shape``
    ``(rows, T, G)`` of :func:`fem.elements.static_shape`: M_c = T^T M T on those rows (any
    element size n: the plane's 6, the space's 12)."""
    M = np.array(M_local, dtype=float, copy=True)
    rows, T, _ = shape
    if rows.size:
        M[rows] = np.einsum("kai,kab,kbj->kij", T, M[rows], T)
    return M


def beam_masses(model, beams, lumped: bool = False, rotary_inertia: bool = False) -> NDArray:
    """(m, 6, 6) global mass matrices of the beams whose section has a density (zeros elsewhere)."""
    t, _ = gauss_points()
    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    section_index = table[:, 2].astype(int)
    m = len(beams.L)
    M_local = np.zeros((m, 6, 6))
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(section_index == k)
        if rows.size == 0 or section.rho is None:
            continue
        xi = table[rows, 3, None] + (table[rows, 4] - table[rows, 3])[:, None] * t[None, :]
        rho = section.values("rho", xi)
        mu = rho * section.values("A", xi)
        mu_r = rho * section.values("I", xi) if rotary_inertia else None
        M_local[rows] = element_mass_local(beams.L[rows], mu, mu_r, lumped)
    if beams.released is not None and not lumped:
        M_local = condense_mass(M_local, beams.K_full, beams.released)
    return np.einsum("mai,mab,mbj->mij", beams.R, M_local, beams.R)
