"""Mass matrices of space beams and point masses.

The plane solver's element mass (:func:`fem.mass.element_mass_local`: linear axial and cubic
Hermite transverse shape functions against the mass per length, 8-point Gauss: exact for
polynomial laws) once per bending plane -- the x-y plane in (v, rz), the x-z plane in (w, -ry)
-- and, for the twist, the axial block with the torsional inertia per length rho Ip,
Ip = Iy + Iz (the polar moment of the area about the member's axis).  Lumped: the lever rule
on the translations and on the twist.  ``rotary_inertia`` adds rho Iz and rho Iy against the
slopes of each plane.  A released end follows the element's static shape: the mass is
condensed as the stiffness (M_c = T^T M T, :func:`fem.mass.shape_condensed`, the plane's
code over 12 DOFs); for the lumped matrix this moves nothing but the twist inertia of an end
released in twist, which turns with the other end.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..elements import static_shape
from ..mass import element_mass_local, gauss_points, shape_condensed
from .releases import released_dofs

_XY = [0, 1, 5, 6, 7, 11]        # (u, v, rz) at i and j within the 12 local DOFs
_XZ = [0, 2, 4, 6, 8, 10]        # (u, w, ry)
_FLIP = np.array([1.0, 1.0, -1.0, 1.0, 1.0, -1.0])   # the x-z plane's rotation is -ry


def beam_mass_local(L: NDArray, mu: NDArray, mu_t: NDArray, mu_y: NDArray | None, mu_z: NDArray | None,
                    lumped: bool = False) -> NDArray[np.float64]:
    """(m, 12, 12) local mass matrices from the mass per length ``mu``, the torsional inertia
    per length ``mu_t`` and (rotary inertia, optional) ``mu_y`` = rho Iy, ``mu_z`` = rho Iz,
    each (m, q) at the Gauss points of :func:`fem.mass.gauss_points`."""
    xy = element_mass_local(L, mu, mu_z, lumped)
    xz = element_mass_local(L, mu, mu_y, lumped) * _FLIP[:, None] * _FLIP[None, :]
    twist = element_mass_local(L, mu_t, None, lumped)[:, [0, 3]][:, :, [0, 3]]
    M = np.zeros((len(L), 12, 12))
    M[:, np.ix_(_XY, _XY)[0], np.ix_(_XY, _XY)[1]] = xy
    bending = [1, 2, 4, 5]   # the x-z block without its axial rows (already in from the x-y plane)
    rows = np.array(_XZ)[bending]
    M[:, rows[:, None], rows[None, :]] = xz[:, bending][:, :, bending]
    M[:, np.array([3, 9])[:, None], np.array([3, 9])[None, :]] = twist
    return M


def beam_masses(model, beams, lumped: bool = False, rotary_inertia: bool = False) -> NDArray[np.float64]:
    """(m, 12, 12) global mass matrices of the beams whose section has a density (zeros elsewhere)."""
    t, _ = gauss_points()
    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    index = table[:, 2].astype(int)
    M = np.zeros((len(beams.L), 12, 12))
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(index == k)
        if rows.size == 0 or section.rho is None:
            continue
        xi = table[rows, 3, None] + (table[rows, 4] - table[rows, 3])[:, None] * t[None, :]
        rho = section.values("rho", xi)
        Iy, Iz = section.values("Iy", xi), section.values("Iz", xi)
        M[rows] = beam_mass_local(beams.L[rows], rho * section.values("A", xi), rho * (Iy + Iz),
                                  rho * Iy if rotary_inertia else None, rho * Iz if rotary_inertia else None, lumped)
    if beams.released is not None:
        M = shape_condensed(M, static_shape(beams.K_full, *released_dofs(beams.released)))
    return np.einsum("mai,mab,mbj->mij", beams.R, M, beams.R)


def point_mass(masses) -> NDArray[np.float64]:
    """(6, 6) mass matrix of a node's point masses [(m, J (3, 3)), ...]: m on the translations,
    the inertia tensor J (kg m^2, global axes) on the rotations."""
    M = np.zeros((6, 6))
    for m, J in masses:
        M[:3, :3] += m * np.eye(3)
        M[3:, 3:] += J
    return M
