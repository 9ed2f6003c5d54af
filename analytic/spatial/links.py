"""The 6x6 compliance of a straight beam link in closed form: a cantilever clamped at its
proximal end, loaded at its distal end (its tip), with constant or linear laws of area, second
moments and torsion constant along it (a :class:`~analytic.spatial.SpaceBar`).

Local axes: x along the link from its proximal end to its tip, y and z the section's principal
axes (z fixed by a vector ``vecxz`` in the local x-z plane, y = z x x: the OpenSees convention).
At the tip, the twist (dx, dy, dz, rx, ry, rz) per wrench (N, Vy, Vz, T, My, Mz), all in local
axes, is (Przemieniecki, "Theory of Matrix Structural Analysis", 1968, ch. 6: the flexibility of a
cantilever by unit loads; the link compliance of Pashkevich, Klimchik, Chablat, "Enhanced
stiffness modeling of manipulators with passive joints", Mech. Mach. Theory 46 (2011) 662-679)

    dx = a N,   rx = t T,
    dy =  bz2 Vy + bz1 Mz,   rz = bz1 Vy + bz0 Mz     (bending in the x-y plane, E Iz),
    dz =  by2 Vz - by1 My,   ry = -by1 Vz + by0 My    (bending in the x-z plane, E Iy),

    a = int_0^L dx / (n E A),  t = int_0^L dx / (n G J),  b_k = int_0^L (L - x)^k dx / (n E I)

(n the ``count`` of parallel bars; the sign of the x-z coupling because a tip force +Vz bends
the link with a moment -Vz (L - x) about y).  With shear areas (Asy, Asz) the deflections gain
L / (n G Asy) and L / (n G Asz) (Timoshenko).  For a law I(x) linear from I0 at the clamp to I1
at the tip the integrals are L^(k+1) m_k / (n E), m_k = int_0^1 s^k ds / I(s) in closed form
(:func:`inverse_law_moments`); constant: L / EI, L^2 / 2EI, L^3 / 3EI.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..geometry import LinearLaw
from .description import SpaceBar
from .screws import move_compliance, turn

DEFAULT_POISSON = 0.3
"""Poisson's ratio that gives G = E / (2 (1 + nu)) where a bar gives no G (the FE model's)."""

SERIES = 0.5
"""|I0 - I1| / I1 below which :func:`inverse_law_moments` sums its power series (the closed form
cancels there)."""


def inverse_law_moments(start: float, end: float) -> tuple[float, float, float]:
    """(m0, m1, m2), m_k = int_0^1 s^k / I(s) ds for I linear from ``start`` at s = 1 (the clamp)
    to ``end`` at s = 0 (the tip), s the distance from the tip over the length, units 1/[I].

    With a = end, c = start - end, x = c / a, lam = ln(1 + x):
    m0 = lam / c, m1 = 1/c - a lam / c^2, m2 = 1/(2c) - a/c^2 + a^2 lam / c^3;
    where |x| < 1/2, the series m_k = sum_j (-x)^j / (j + k + 1) / a instead.

    >>> [round(v * 6.0, 12) for v in inverse_law_moments(2.0, 2.0)]
    [3.0, 1.5, 1.0]
    """
    a, c = float(end), float(start) - float(end)
    if not (a > 0 and start > 0):
        raise ValueError(f"a section law must be > 0 at both ends, got {start!r} and {end!r}")
    x = c / a
    if abs(x) < SERIES:
        j = np.arange(80.0)
        powers = (-x) ** j
        return tuple(float(np.sum(powers / (j + k + 1)) / a) for k in range(3))
    lam = float(np.log1p(x))
    return lam / c, 1.0 / c - a * lam / c**2, 1.0 / (2.0 * c) - a / c**2 + a**2 * lam / c**3


def shear_modulus(bar: SpaceBar) -> float:
    """G of the bar, Pa: its own, else E / (2 (1 + DEFAULT_POISSON))."""
    return bar.G if bar.G is not None else bar.E / (2.0 * (1.0 + DEFAULT_POISSON))


def beam_tip_compliance(bar: SpaceBar, length: ArrayLike) -> NDArray:
    """(n, 6, 6) compliance at the tip of the link clamped at its proximal end, local axes (see
    the module docstring), for lengths (n,) or a number, m/N, 1/N, rad/(N m)."""
    L = np.atleast_1d(np.asarray(length, dtype=float))
    E, G, n = bar.E, shear_modulus(bar), bar.count
    Iy, Iz, J = bar.inertias()
    area = inverse_law_moments(bar.area.start, bar.area.end)[0]
    torsion = inverse_law_moments(J.start, J.end)[0]
    by, bz = inverse_law_moments(Iy.start, Iy.end), inverse_law_moments(Iz.start, Iz.end)
    sy, sz = (0.0, 0.0) if bar.shear_areas is None else (1.0 / (n * G * bar.shear_areas[0]),
                                                          1.0 / (n * G * bar.shear_areas[1]))
    C = np.zeros((len(L), 6, 6))
    C[:, 0, 0] = L * area / (n * E)
    C[:, 3, 3] = L * torsion / (n * G)
    C[:, 1, 1] = L**3 * bz[2] / (n * E) + L * sy
    C[:, 1, 5] = C[:, 5, 1] = L**2 * bz[1] / (n * E)
    C[:, 5, 5] = L * bz[0] / (n * E)
    C[:, 2, 2] = L**3 * by[2] / (n * E) + L * sz
    C[:, 2, 4] = C[:, 4, 2] = -(L**2) * by[1] / (n * E)
    C[:, 4, 4] = L * by[0] / (n * E)
    return C


def member_axes(start: ArrayLike, end: ArrayLike, vecxz: ArrayLike) -> NDArray:
    """(n, 3, 3) local axes of links from ``start`` to ``end`` ((n, 3) or (3,), m), columns x, y,
    z in ground axes: x = (end - start) / |end - start|, y = vecxz x x / |..|, z = x x y.
    Raises ValueError where ``vecxz`` lies along a link."""
    d = np.atleast_2d(np.asarray(end, dtype=float) - np.asarray(start, dtype=float))
    x = d / np.linalg.norm(d, axis=-1, keepdims=True)
    y = np.cross(np.asarray(vecxz, dtype=float), x)
    norm = np.linalg.norm(y, axis=-1, keepdims=True)
    if np.any(~(norm > 1e-9 * np.linalg.norm(np.asarray(vecxz, dtype=float), axis=-1, keepdims=True))):
        raise ValueError("a link's vecxz lies along the link (or the link has no length): give a vecxz "
                         "that fixes its local z axis")
    y = y / norm
    return np.stack([x, y, np.cross(x, y)], axis=-1)


def link_compliance(bar: SpaceBar, start: ArrayLike, end: ArrayLike, vecxz: ArrayLike, at: ArrayLike) -> NDArray:
    """(n, 6, 6) compliance, at the point ``at`` in ground axes, of the body carried by the tip of
    a link from ``start`` (clamped) to ``end`` ((n, 3) or (3,), m): the tip compliance in local
    axes turned to the ground (:func:`~analytic.spatial.screws.turn`) and moved from the tip to
    ``at`` (:func:`~analytic.spatial.screws.move_compliance`)."""
    start, end, at = (np.asarray(v, dtype=float) for v in (start, end, at))
    length = np.linalg.norm(np.atleast_2d(end - start), axis=-1)
    C = turn(beam_tip_compliance(bar, length), member_axes(start, end, vecxz))
    return move_compliance(C, np.atleast_2d(at - end))


def uniform_bar(E: float, area: float, Iy: float, Iz: float, J: float, G: float | None = None,
                count: int = 1) -> SpaceBar:
    """A :class:`SpaceBar` of constant section (the laws' two ends equal)."""
    return SpaceBar(E=E, area=LinearLaw(area, area), G=G, Iy=LinearLaw(Iy, Iy), Iz=LinearLaw(Iz, Iz),
                    J=LinearLaw(J, J), count=count)
