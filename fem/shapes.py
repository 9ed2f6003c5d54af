"""Section constants of the shapes a designer types, in closed form (SI units).

Five shapes, each a function of its dimensions (m) returning a :class:`ShapeProperties`:

============================  ======================  =========================================
shape (case-file name)        dimensions              torsion constant J
============================  ======================  =========================================
``circle``                    d                       exact, pi d^4 / 32
``tube``                      d (outer), t (wall)     exact, pi (d^4 - d_i^4) / 32
``rectangle``                 b, h                    exact, Saint-Venant series (T&G)
``rectangular_tube``          b, h, t (uniform wall)  thin-walled closed section (Bredt)
``I`` (or ``H``)              b, h, tf, tw            thin-walled open section with the
                                                      web-flange junction (AISC DG 9)
============================  ======================  =========================================

Local axes (the OpenSees / Frame3DD convention): the member runs along local x; **b lies along
local y and h along local z** (a circle's or tube's d along both).  ``Iy`` is the second moment
about local y (bending in the local x-z plane, the one ``vecxz`` fixes: for the rectangle
b h^3 / 12), ``Iz`` about local z; ``Asy``, ``Asz`` are the shear areas for shear forces along
local y and z; ``cy``, ``cz`` the largest |y| and |z| of the section (extreme fibres: the
bending stress is N / A + My z / Iy - Mz y / Iz).

Shear areas are k A with the shear coefficient k of Cowper (1966), which depends on Poisson's
ratio ``nu`` (default 0.3): G. R. Cowper, "The shear coefficient in Timoshenko's beam theory",
J. Appl. Mech. 33 (1966) 335-340, Table 1.  The I section's shear areas are the web / flange
area conventions named at :func:`i_section`.  At nu = 0 Cowper's coefficients of the solid
circle and rectangle are those of an energy-based finite-element section analysis
(sectionproperties) to its mesh accuracy; at nu > 0 the two definitions part: at nu = 0.3 the
FE values lie 4 % (circle) to 12 % (rectangle, shear along its short side b = h / 2.5) above
Cowper's, whose rectangle coefficient does not depend on the aspect ratio.

The sections are doubly symmetric: the centroid is the shear centre, the axes y and z are
principal, and there is no coupling between bending and torsion.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Literal, Mapping

from .checks import real
from .errors import ModelError
from .sections import Section

ZETA5 = 1.0369277551433699263313654864570341680570809195019
"""Riemann zeta(5): sum over odd n of 1 / n^5 is (31/32) zeta(5)."""

Axis = Literal["y", "z"]


@dataclass(frozen=True)
class ShapeProperties:
    """Section constants of one shape, SI units (m^2, m^4, m), about the centroidal local axes.

    Attributes
    ----------
    shape : str
        The shape's name (``"circle"``, ``"tube"``, ``"rectangle"``, ``"rectangular_tube"``, ``"I"``).
    dims : tuple of (str, float)
        The dimensions it was made from, m, in the order of its function's arguments.
    nu : float
        Poisson's ratio the shear coefficients were taken at.
    A : float
        Area, m^2.
    Iy, Iz : float
        Second moments about local y (h along z: b h^3 / 12 for the rectangle) and local z, m^4.
    J : float
        Saint-Venant torsion constant, m^4 (``torsion`` says how it was found).
    Asy, Asz : float
        Shear areas for shear along local y and z, m^2.
    cy, cz : float
        Extreme-fibre distances along local y and z, m.
    torsion : str
        How J was found: "exact", "series" (exact to rounding), "thin-walled closed (Bredt)" or
        "thin-walled open (AISC DG 9)".
    """

    shape: str
    dims: tuple[tuple[str, float], ...]
    nu: float
    A: float
    Iy: float
    Iz: float
    J: float
    Asy: float
    Asz: float
    cy: float
    cz: float
    torsion: str

    @property
    def Ip(self) -> float:
        """Polar second moment about the centroid, Iy + Iz, m^4 (rotary inertia rho Ip per length)."""
        return self.Iy + self.Iz

    def space_kwargs(self) -> dict[str, float]:
        """The keyword arguments A, Iy, Iz, J, Asy, Asz, cy, cz of a space section:
        ``SpaceSection(E, G, **props.space_kwargs())``."""
        return {k: getattr(self, k) for k in ("A", "Iy", "Iz", "J", "Asy", "Asz", "cy", "cz")}

    def plane(self, axis: Axis = "y") -> tuple[float, float, float]:
        """(A, I, c) for bending about local ``axis``: ``"y"`` (the default) gives (A, Iy, cz) --
        h in the plane of bending --, ``"z"`` gives (A, Iz, cy) -- b in that plane."""
        if axis == "y":
            return self.A, self.Iy, self.cz
        if axis == "z":
            return self.A, self.Iz, self.cy
        raise ModelError(f"axis must be 'y' or 'z' (the local axis the plane bending is about), got {axis!r}")


def _nu(nu) -> float:
    nu = real(nu, "nu")
    if not -1.0 < nu <= 0.5:
        raise ModelError(f"nu (Poisson's ratio) must lie in (-1, 0.5], got {nu!r}")
    return nu


def _dims(shape: str, **dims) -> tuple[tuple[str, float], ...]:
    return tuple((k, real(v, f"{shape}: {k}", positive=True)) for k, v in dims.items())


def _misfit(shape: str, key: str, detail: str):
    """Raise the ModelError of dimensions that do not fit together, naming ``shape.key``; the
    key and detail ride along so that :func:`shape_from_mapping` can name the case key path."""
    exc = ModelError(f"{shape}.{key}: {detail}")
    exc.key, exc.detail = key, detail
    raise exc


def circle(d: float, *, nu: float = 0.3) -> ShapeProperties:
    """Solid circle of diameter ``d`` (m).

    A = pi d^2 / 4, Iy = Iz = pi d^4 / 64, J = pi d^4 / 32 (exact), k = 6 (1 + nu) / (7 + 6 nu)
    (Cowper 1966), cy = cz = d / 2.

    >>> p = circle(0.02); round(p.J / p.Iy, 12), round(circle(0.02, nu=0.0).Asy / p.A, 12)
    (2.0, 0.857142857143)
    """
    ((_, d),) = dims = _dims("circle", d=d)
    nu = _nu(nu)
    A, I = math.pi * d**2 / 4.0, math.pi * d**4 / 64.0
    k = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)
    return ShapeProperties("circle", dims, nu, A, I, I, 2.0 * I, k * A, k * A, d / 2.0, d / 2.0, "exact")


def tube(d: float, t: float, *, nu: float = 0.3) -> ShapeProperties:
    """Circular tube of outer diameter ``d`` and wall ``t`` < d / 2 (m); inner diameter d_i = d - 2 t.

    A = pi (d^2 - d_i^2) / 4, Iy = Iz = pi (d^4 - d_i^4) / 64, J = pi (d^4 - d_i^4) / 32 (exact),
    k = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2) with m = d_i / d
    (Cowper 1966, hollow circle), cy = cz = d / 2.
    """
    dims = _dims("tube", d=d, t=t)
    (_, d), (_, t) = dims
    if not 2.0 * t < d:
        _misfit("tube", "t", f"the wall t = {t!r} m must be < d / 2 = {d / 2.0!r} m (a solid bar is shape: circle)")
    nu = _nu(nu)
    di = d - 2.0 * t
    A = math.pi * t * (d - t)  # pi (d^2 - d_i^2) / 4 without the cancellation of a thin wall
    I = math.pi * (d**2 + di**2) * t * (d - t) / 16.0  # pi (d^4 - d_i^4) / 64, likewise
    m2 = (di / d) ** 2
    k = 6.0 * (1.0 + nu) * (1.0 + m2) ** 2 / ((7.0 + 6.0 * nu) * (1.0 + m2) ** 2 + (20.0 + 12.0 * nu) * m2)
    return ShapeProperties("tube", dims, nu, A, I, I, 2.0 * I, k * A, k * A, d / 2.0, d / 2.0, "exact")


def rectangle_torsion_constant(b: float, h: float) -> float:
    """Saint-Venant torsion constant of a solid b x h rectangle, m^4, exact to rounding.

    With a >= c the long and short sides (Timoshenko & Goodier, Theory of Elasticity, 3rd ed.,
    sec. 109, eq. 170-171):

        J = (a c^3 / 3) [1 - (192 / pi^5) (c / a) sum_{n odd} tanh(n pi a / (2 c)) / n^5],

    summed as (31/32) zeta(5) - sum_{n odd} 2 / (n^5 (exp(n pi a / c) + 1)): the second series
    falls by exp(-2 pi) per term, so eleven terms reach machine precision for any a / c >= 1.

    >>> round(rectangle_torsion_constant(1.0, 1.0), 6)   # T&G: 0.1406 a^4 for the square
    0.140577
    """
    a, c = max(b, h), min(b, h)
    tail = 0.0
    for n in range(1, 23, 2):
        e = math.exp(-n * math.pi * a / c)
        tail += 2.0 * e / (1.0 + e) / n**5
    series = 31.0 / 32.0 * ZETA5 - tail
    return a * c**3 / 3.0 * (1.0 - 192.0 / math.pi**5 * (c / a) * series)


def rectangle(b: float, h: float, *, nu: float = 0.3) -> ShapeProperties:
    """Solid rectangle, ``b`` along local y and ``h`` along local z (m).

    A = b h, Iy = b h^3 / 12, Iz = h b^3 / 12, J by :func:`rectangle_torsion_constant` (exact),
    k = 10 (1 + nu) / (12 + 11 nu) in both directions (Cowper 1966), cy = b / 2, cz = h / 2.
    """
    dims = _dims("rectangle", b=b, h=h)
    (_, b), (_, h) = dims
    nu = _nu(nu)
    A = b * h
    k = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
    return ShapeProperties("rectangle", dims, nu, A, b * h**3 / 12.0, h * b**3 / 12.0, rectangle_torsion_constant(b, h),
                           k * A, k * A, b / 2.0, h / 2.0, "series")


def _cowper_box(b: float, h: float, nu: float) -> float:
    """Cowper's (1966) shear coefficient of a thin-walled box of uniform wall, shear along ``h``
    (``b``, ``h`` between the wall centre lines): m = n = b / h,
    k = 10 (1 + nu) (1 + 3 m)^2 / ((12 + 72 m + 150 m^2 + 90 m^3) + nu (11 + 66 m + 135 m^2 + 90 m^3)
    + 10 n^2 ((3 + nu) m + 3 m^2))."""
    m = n = b / h
    return (10.0 * (1.0 + nu) * (1.0 + 3.0 * m) ** 2
            / ((12.0 + 72.0 * m + 150.0 * m**2 + 90.0 * m**3) + nu * (11.0 + 66.0 * m + 135.0 * m**2 + 90.0 * m**3)
               + 10.0 * n**2 * ((3.0 + nu) * m + 3.0 * m**2)))


def rectangular_tube(b: float, h: float, t: float, *, nu: float = 0.3) -> ShapeProperties:
    """Rectangular tube (box) of outer width ``b`` (local y), outer height ``h`` (local z) and
    uniform wall ``t`` < min(b, h) / 2 (m), sharp corners.

    A = b h - (b - 2 t)(h - 2 t), Iy = (b h^3 - (b - 2 t)(h - 2 t)^3) / 12, Iz likewise with b, h
    swapped (exact).  J is the **thin-walled** closed-section value (Bredt), with the wall's centre
    line b_m = b - t, h_m = h - t enclosing A_m = b_m h_m: J = 4 A_m^2 t / (2 (b_m + h_m))
    (below the exact value by about 2 % at t = b / 20, 6 % at t = b / 10).  Shear areas: Cowper's
    (1966) thin-walled box coefficient on the centre-line dimensions (shear along h: webs the walls
    of height h), times A.  cy = b / 2, cz = h / 2.
    """
    dims = _dims("rectangular_tube", b=b, h=h, t=t)
    (_, b), (_, h), (_, t) = dims
    if not 2.0 * t < min(b, h):
        _misfit("rectangular_tube", "t", f"the wall t = {t!r} m must be < min(b, h) / 2 = {min(b, h) / 2.0!r} m "
                "(a solid section is shape: rectangle)")
    nu = _nu(nu)
    bi, hi = b - 2.0 * t, h - 2.0 * t
    A = 2.0 * t * (b + h - 2.0 * t)  # b h - bi hi without cancellation
    bm, hm = b - t, h - t
    J = 2.0 * t * bm**2 * hm**2 / (bm + hm)
    return ShapeProperties("rectangular_tube", dims, nu, A, (b * h**3 - bi * hi**3) / 12.0, (h * b**3 - hi * bi**3) / 12.0,
                           J, _cowper_box(hm, bm, nu) * A, _cowper_box(bm, hm, nu) * A, b / 2.0, h / 2.0,
                           "thin-walled closed (Bredt)")


def i_section(b: float, h: float, tf: float, tw: float, *, nu: float = 0.3) -> ShapeProperties:
    """Doubly symmetric I (H) section: flanges ``b`` wide (along local y) and ``tf`` thick, total
    height ``h`` (along local z), web ``tw`` thick (m), sharp corners (no fillets); the strong axis
    is local y.  Needs 2 tf < h and tw < b.

    A = 2 b tf + (h - 2 tf) tw; Iy = (b h^3 - (b - tw)(h - 2 tf)^3) / 12,
    Iz = (2 tf b^3 + (h - 2 tf) tw^3) / 12 (exact).

    J: the open thin-walled sum with the finite-width correction of the flanges and the
    web-flange junction term of El Darwish & Johnston (1965), as AISC Design Guide 9 (Seaburg &
    Carter 1997, eq. 3.4) gives it with the fillet radius 0:
    J = 2 J1 + J2 + 2 alpha D^4, J1 = b tf^3 (1/3 - 0.21 (tf / b)(1 - tf^4 / (12 b^4))),
    J2 = (h - 2 tf) tw^3 / 3, alpha = 0.15 t_min / t_max (of tf, tw), D = (tf^2 + tw^2 / 4) / tf.

    Shear areas (conventions, not an elasticity solution): Asz, along the web, is the web's area
    between the flange centre lines, (h - tf) tw (the thin-walled model, where the web carries the
    whole vertical shear); Asy, along the flanges, is the two flanges as rectangles with the
    rectangle's 5/6, (5/3) b tf (CSI SAP2000's As3).  cy = b / 2, cz = h / 2.
    """
    dims = _dims("I", b=b, h=h, tf=tf, tw=tw)
    (_, b), (_, h), (_, tf), (_, tw) = dims
    if not 2.0 * tf < h:
        _misfit("I", "tf", f"the flanges tf = {tf!r} m must be < h / 2 = {h / 2.0!r} m")
    if not tw < b:
        _misfit("I", "tw", f"the web tw = {tw!r} m must be < the flange width b = {b!r} m")
    nu = _nu(nu)
    hw = h - 2.0 * tf
    A = 2.0 * b * tf + hw * tw
    Iy = (b * h**3 - (b - tw) * hw**3) / 12.0
    Iz = (2.0 * tf * b**3 + hw * tw**3) / 12.0
    J1 = b * tf**3 * (1.0 / 3.0 - 0.21 * (tf / b) * (1.0 - tf**4 / (12.0 * b**4)))
    alpha = 0.15 * min(tf, tw) / max(tf, tw)
    D = (tf**2 + tw**2 / 4.0) / tf
    J = 2.0 * J1 + hw * tw**3 / 3.0 + 2.0 * alpha * D**4
    return ShapeProperties("I", dims, nu, A, Iy, Iz, J, 5.0 / 3.0 * b * tf, (h - tf) * tw, b / 2.0, h / 2.0,
                           "thin-walled open (AISC DG 9)")


SHAPES: dict[str, Callable[..., ShapeProperties]] = {
    "circle": circle, "tube": tube, "rectangle": rectangle, "rectangular_tube": rectangular_tube,
    "I": i_section, "H": i_section,
}
"""The shapes by their case-file name (``H`` is the same doubly symmetric section as ``I``)."""

DIMENSIONS: dict[str, tuple[str, ...]] = {
    "circle": ("d",), "tube": ("d", "t"), "rectangle": ("b", "h"), "rectangular_tube": ("b", "h", "t"),
    "I": ("b", "h", "tf", "tw"), "H": ("b", "h", "tf", "tw"),
}
"""The dimensions each shape needs, m."""


def section_properties(shape: str, *, nu: float = 0.3, **dims: float) -> ShapeProperties:
    """The constants of ``shape`` (a name of :data:`SHAPES`) from its dimensions (m).

    >>> section_properties("tube", d=0.05, t=0.004).shape
    'tube'
    """
    return shape_from_mapping({"shape": shape, **dims}, path=str(shape)[:40], nu=nu)


def shape_from_mapping(mapping: Mapping[str, Any], path: str = "section", *, nu: float = 0.3) -> ShapeProperties:
    """A shape from its case-file form ``{shape: tube, d: 0.05, t: 0.004}`` (m).

    Every error is a :class:`fem.ModelError` naming the key path (``section.t``) and the value:
    a mapping without ``shape``, an unknown shape, a missing or unknown dimension, a value that
    is not a positive finite number, dimensions that do not fit together.
    """
    if not isinstance(mapping, Mapping):
        raise ModelError(f"{path}: a section shape must be a mapping {{shape: ..., dimensions}}, got {str(mapping)[:60]!r}")
    shape = mapping.get("shape")
    if not isinstance(shape, str) or shape not in SHAPES:
        known = ", ".join(SHAPES)
        raise ModelError(f"{path}.shape: must be one of {known}, got {str(shape)[:60]!r}")
    needed = DIMENSIONS[shape]
    given = [k for k in mapping if k != "shape"]
    unknown = [k for k in given if k not in needed]
    if unknown:
        raise ModelError(f"{path}.{unknown[0]}: not a dimension of shape {shape} (it takes {', '.join(needed)})")
    missing = [k for k in needed if k not in mapping]
    if missing:
        raise ModelError(f"{path}.{missing[0]}: shape {shape} needs {', '.join(needed)} (m); {missing[0]} is missing")
    values = [real(mapping[k], f"{path}.{k} (m)", positive=True) for k in needed]
    try:
        return SHAPES[shape](*values, nu=nu)
    except ModelError as exc:
        if not hasattr(exc, "key"):
            raise
        raise ModelError(f"{path}.{exc.key}: {exc.detail}") from None


def plane_section(E: float, shape: str, *, axis: Axis = "y", rho=None, name: str | None = None,
                  **dims: float) -> Section:
    """A plane :class:`fem.Section` (E, A, I, c) of ``shape``, bending about local ``axis``.

    ``axis="y"`` (the default): the plane of bending holds h (I = Iy, c = h / 2; an I section
    about its strong axis); ``axis="z"``: it holds b (I = Iz, c = b / 2).  No shear area: the
    plane section is Euler-Bernoulli.

    >>> s = plane_section(210e9, "rectangle", b=0.01, h=0.03)
    >>> round(s.I / (0.01 * 0.03**3 / 12), 12), s.c
    (1.0, 0.015)
    """
    A, I, c = section_properties(shape, **dims).plane(axis)
    return Section(E=E, A=A, I=I, c=c, rho=rho, name=name)
