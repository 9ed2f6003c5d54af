"""Space beam sections and the flexibility integrals of the exact (force-method) element.

Every property is a *law* along the member, as the plane :class:`fem.Section`'s (a number, a
pair ``(start, end)`` linear in the member coordinate xi, a :class:`fem.sections.SquaredLinear`
or a callable).  An element covering ``[xi0, xi1]`` of its member, as a cantilever clamped at
node i, needs (t in [0, 1] along the element, u = 1 - t, s = L t)

    a0 = L int dt / (E A),          t0 = L int dt / (G J),
    bz_k = L^(k+1) int u^k dt / (E Iz),   by_k = L^(k+1) int u^k dt / (E Iy),   k = 0, 1, 2,
    sy = L int dt / (G Asy),         sz = L int dt / (G Asz)   (0 without shear areas),

in closed form for constant, linear and squared-linear laws, by Gauss quadrature otherwise
(:func:`fem.sections.inverse_law_moments`, the plane solver's, with G in place of E for J and the
shear areas).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..checks import real
from ..errors import ModelError
from ..sections import Law, check_law, inverse_law_moments, law_kind, law_values

FLEXIBILITY_ROWS = ("a0", "t0", "bz0", "bz1", "bz2", "by0", "by1", "by2", "sy", "sz")
"""The rows of a space element's flexibility array (10, m), in this order."""
_POWER = (1, 1, 1, 2, 3, 1, 2, 3, 1, 1)   # each row is its unit integral times L^power


@dataclass(frozen=True)
class SpaceSection:
    """Material and cross-section of a space beam member (local axes: x along the member, y and
    z the section's principal axes, fixed by the beam's ``vecxz``).

    Parameters
    ----------
    E, G : float
        Young's and shear moduli, Pa.
    A : Law
        Area, m^2.
    Iy, Iz : Law
        Second moments of area about local y (bending in the x-z plane) and local z (bending in
        the x-y plane), m^4.
    J : Law
        Torsion constant (the polar moment for a circle or a tube), m^4.
    rho : Law or None
        Density, kg/m^3 (for later use by gravity and mass); None: massless.
    Asy, Asz : Law or None
        Shear areas for shear along local y and z (k A), m^2: given, that plane's bending is
        Timoshenko's (shear flexibility int ds / (G As)); None: Euler-Bernoulli.
    cy, cz : Law or None
        Extreme-fibre distances along local y and z, m (for stresses; None: not reported).
    name : str or None
        Where the section comes from (a case key path), for messages.
    """

    E: float
    G: float
    A: Law
    Iy: Law
    Iz: Law
    J: Law
    rho: Law | None = None
    Asy: Law | None = None
    Asz: Law | None = None
    cy: Law | None = None
    cz: Law | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        real(self.E, "SpaceSection.E", positive=True)
        real(self.G, "SpaceSection.G", positive=True)
        for law in ("A", "Iy", "Iz", "J", "rho", "Asy", "Asz", "cy", "cz"):
            check_law(getattr(self, law), f"SpaceSection.{law}", optional=law not in ("A", "Iy", "Iz", "J"),
                      end_may_vanish=law in ("A", "Iy", "Iz", "J"))

    @classmethod
    def from_shape(cls, E: float, G: float, shape, rho=None, shear: bool = True, name: str | None = None):
        """The section of a shape's constants (a :class:`fem.shapes.ShapeProperties`, e.g.
        ``fem.shapes.tube(d, t)``: the same local axes, b along y and h along z): A, Iy, Iz, J,
        cy, cz and -- with ``shear`` -- the shear areas Asy, Asz (Timoshenko), else Euler-Bernoulli."""
        try:
            values = {k: getattr(shape, k) for k in ("A", "Iy", "Iz", "J", "Asy", "Asz", "cy", "cz")}
        except AttributeError:
            raise ModelError(f"SpaceSection.from_shape: shape must be a fem.shapes.ShapeProperties (from "
                             f"fem.shapes.tube, rectangle, ...), got {str(shape)[:60]!r}") from None
        if not shear:
            values.update(Asy=None, Asz=None)
        return cls(E=E, G=G, rho=rho, name=name, **values)

    def values(self, name: str, xi: NDArray[np.float64]) -> NDArray[np.float64]:
        """Law ``name`` ("A", "Iy", "Iz", "J", "rho", "Asy", "Asz", "cy", "cz") at member
        coordinates ``xi`` (any shape)."""
        return law_values(getattr(self, name), f"SpaceSection.{name}", xi)

    def kind(self, name: str) -> str:
        """"constant", "linear", "squared" or "general" for law ``name``."""
        return law_kind(getattr(self, name))

    def modulus(self, name: str) -> float:
        """E for the area and the bending laws, G for the torsion constant and the shear areas."""
        return self.G if name in ("J", "Asy", "Asz") else self.E

    @property
    def symmetric(self) -> bool:
        """True where Iy and Iz are the same law (a circle, a tube, a square): the bending
        stiffness does not depend on the orientation of the local axes."""
        a, b = self.Iy, self.Iz
        if callable(a) or callable(b):
            return a is b
        return bool(np.array_equal(np.atleast_1d(np.asarray(a, float)), np.atleast_1d(np.asarray(b, float))))


def unit_flexibility(section: SpaceSection, xi0: NDArray, xi1: NDArray) -> NDArray[np.float64]:
    """The flexibility integrals over t of elements of one section, (10, m), rows as
    :data:`FLEXIBILITY_ROWS`; times L^(1, 1, 1, 2, 3, 1, 2, 3, 1, 1) they are the flexibilities
    (:func:`scale_flexibility`)."""
    xi0, xi1 = np.asarray(xi0, dtype=float), np.asarray(xi1, dtype=float)
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        def moments(name, powers):
            return inverse_law_moments(section, name, xi0, xi1, powers, modulus=section.modulus(name))

        rows = [moments("A", (0,)), moments("J", (0,)), moments("Iz", (0, 1, 2)), moments("Iy", (0, 1, 2))]
        for shear in ("Asy", "Asz"):
            rows.append(np.zeros((1, xi0.size)) if getattr(section, shear) is None else moments(shear, (0,)))
    return np.vstack(rows)


def scale_flexibility(unit: NDArray, L: NDArray) -> NDArray[np.float64]:
    """The flexibilities (10, m) of elements of lengths ``L`` from :func:`unit_flexibility`."""
    L = np.asarray(L, dtype=float)
    with np.errstate(over="ignore", under="ignore"):
        return np.stack([unit[k] * L ** p for k, p in enumerate(_POWER)])


def flexibility(section: SpaceSection, xi0: NDArray, xi1: NDArray, L: NDArray) -> NDArray[np.float64]:
    """(10, m) flexibility integrals (:data:`FLEXIBILITY_ROWS`) of elements of one section."""
    if not isinstance(section, SpaceSection):
        raise ModelError(f"section must be a fem.SpaceSection, got {str(section)[:40]!r}")
    return scale_flexibility(unit_flexibility(section, xi0, xi1), L)
