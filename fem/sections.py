"""Beam sections and the flexibility integrals of the exact (force-method) tapered element.

A section property (area A, m^2; second moment I, m^4; extreme-fibre distance c, m) is a *law*
along a member, in the member coordinate xi in [0, 1] from its first node to its last:

- a number: constant;
- a pair ``(start, end)``: linear in xi;
- a callable ``law(xi) -> values``, vectorized over an array of xi.

An element covers ``[xi0, xi1]`` of its member (a member meshed into n elements has
xi0 = k / n).  Its flexibility as a cantilever clamped at node i and loaded at node j needs

    a0 = int_0^L ds / (E A(s)),   b_k = int_0^L (L - s)^k ds / (E I(s)),  k = 0, 1, 2,

taken in closed form where the law allows (constant or linear A and I), by Gauss-Legendre
quadrature otherwise (points doubled until two results agree to 1e-13, then adaptive bisection
where a law nearly vanishes).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Literal, Union

import numpy as np
from numpy.typing import NDArray

from .checks import real
from .errors import ModelError

@dataclass(frozen=True)
class SquaredLinear:
    """A law that is the square of a linear one: ``(sqrt(start) + (sqrt(end) - sqrt(start)) xi)^2``.

    The second moment of a section whose every dimension tapers linearly in one direction (a
    solid square bar of linearly varying area A has I = A^2 / 12); its flexibility integrals
    are taken in closed form, whatever the taper.

    >>> SquaredLinear(1.0, 4.0)(np.array([0.0, 0.5, 1.0])).tolist()
    [1.0, 2.25, 4.0]
    """

    start: float
    end: float

    def __call__(self, xi):
        a, b = np.sqrt(self.start), np.sqrt(self.end)
        xi = np.asarray(xi, dtype=float)
        return ((1.0 - xi) * a + xi * b) ** 2


Law = Union[float, tuple[float, float], SquaredLinear, Callable[[NDArray[np.float64]], NDArray[np.float64]]]
Taper = Literal["exact", "stepped"]
QUADRATURE_RTOL = 1e-13


@dataclass(frozen=True)
class Section:
    """Material and cross-section of a beam member.

    Parameters
    ----------
    E : float
        Young's modulus, Pa.
    A : Law
        Cross-section area, m^2.
    I : Law
        Second moment of area about the bending axis (x), m^4.
    c : Law or None
        Distance from the neutral axis to the extreme fibre, m, for max |sigma|; None: not
        reported.
    rho : Law or None
        Density, kg/m^3 (a law like A): the mass per length is rho A; None: massless (no
        self-weight, no mass in :meth:`fem.FrameModel.modal`).
    name : str or None
        Where the section comes from (e.g. the case key path ``machine.legs[0].bar``), named
        by the errors about it (:class:`fem.errors.StiffnessScaleError`).
    As : Law or None
        Shear area (k A, e.g. ``fem.shapes.tube(d, t).Asz``), m^2: given, the element is a
        Timoshenko beam (shear flexibility int ds / (G As), exact like the bending one, as the
        space section's ``Asy``/``Asz``); None: Euler-Bernoulli.
    G : float or None
        Shear modulus, Pa; required when ``As`` is given.
    """

    E: float
    A: Law
    I: Law
    c: Law | None = None
    rho: Law | None = None
    name: str | None = None
    As: Law | None = None
    G: float | None = None

    def __post_init__(self) -> None:
        real(self.E, "Section.E", positive=True)
        for name in ("A", "I", "c", "rho", "As"):
            check_law(getattr(self, name), f"Section.{name}", optional=name in ("c", "rho", "As"),
                      end_may_vanish=name in ("A", "I"))
        if self.G is not None:
            real(self.G, "Section.G", positive=True)
        elif self.As is not None:
            raise ModelError("Section.G (the shear modulus, Pa) is required when Section.As is given: the shear "
                             "flexibility is int ds / (G As)")

    def values(self, name: str, xi: NDArray[np.float64]) -> NDArray[np.float64]:
        """Evaluate law ``name`` ("A", "I", "c", "rho" or "As") at member coordinates ``xi`` (any shape)."""
        return law_values(getattr(self, name), f"Section.{name}", xi)

    def kind(self, name: str) -> str:
        """"constant", "linear", "squared" (:class:`SquaredLinear`) or "general" for law ``name``."""
        return law_kind(getattr(self, name))


def check_law(law, what: str, optional: bool = False, end_may_vanish: bool = False) -> None:
    """A ModelError naming ``what`` unless ``law`` is a number > 0, a pair ``(start, end)`` of
    them or a callable (None too where ``optional``).  With ``end_may_vanish`` a linear law may
    reach zero at one end (a plate tapering to a point): the beam that would integrate 1 / law up
    to that end is refused when it is added, by name."""
    if (law is None and optional) or callable(law):
        return
    try:
        values = np.atleast_1d(np.asarray(law, dtype=float))
    except (TypeError, ValueError):
        values = None
    if law is None or isinstance(law, (str, bool)) or values is None or values.size not in (1, 2):
        raise ModelError(f"{what} must be a number, (start, end) or a callable law, got {str(law)[:60]!r}")
    ends_ok = values.size == 2 and end_may_vanish and np.all(values >= 0) and np.any(values > 0)
    if np.any(~np.isfinite(values)) or (np.any(values <= 0) and not ends_ok):
        raise ModelError(f"{what} must be > 0, got {str(law)[:60]!r}")


def law_values(law: Law, what: str, xi: NDArray[np.float64]) -> NDArray[np.float64]:
    """A law evaluated at member coordinates ``xi`` (any shape), > 0 and finite or a ModelError
    naming ``what`` (e.g. "Section.A")."""
    xi = np.asarray(xi, dtype=float)
    if callable(law):
        try:
            out = np.asarray(law(xi), dtype=float)
            if out.shape != xi.shape:
                out = np.broadcast_to(out, xi.shape).astype(float)
        except (TypeError, ValueError) as exc:
            raise ModelError(f"{what}: the law must return numbers of the shape of xi "
                             f"({str(exc)[:80]})") from None
    else:
        v = np.atleast_1d(np.asarray(law, dtype=float))
        out = (1.0 - xi) * v[0] + xi * v[-1]  # exact at both ends, whatever their ratio
    bad = ~(np.isfinite(out) & (out > 0))
    if np.any(bad):
        raise ModelError(
            f"{what} law must stay > 0 along the member; it is {float(out[bad].flat[0])!r} "
            f"at xi = {float(xi[bad].flat[0]):.6g}"
        )
    return out


def law_kind(law: Law) -> str:
    """"constant", "linear", "squared" (:class:`SquaredLinear`) or "general"."""
    if isinstance(law, SquaredLinear):
        return "constant" if law.start == law.end else "squared"
    if callable(law):
        return "general"
    v = np.atleast_1d(np.asarray(law, dtype=float))
    return "constant" if v.size == 1 or v[0] == v[-1] else "linear"


def _gauss_integrals(section: Section, xi0, xi1, name: str, powers: tuple[int, ...], modulus=None) -> NDArray:
    """int_0^1 (1 - t)^k / (E law(t)) dt over each element for each k in ``powers``: (len(powers), m);
    ``modulus`` replaces E (G for the torsion and shear laws of a space section).

    Gauss-Legendre with the points doubled from 8 to 256 until two results agree to
    QUADRATURE_RTOL; an element where that is not enough (a law that nearly vanishes somewhere)
    is integrated by adaptive bisection instead.
    """
    previous = None
    n = 8
    while n <= 256:
        value = _gauss(section, xi0, xi1, name, powers, 0.0, 1.0, n, modulus)
        if previous is not None:
            done = np.all(np.abs(value - previous) <= QUADRATURE_RTOL * np.abs(value), axis=0)
            if done.all():
                return value
        previous, n = value, 2 * n
    for e in np.flatnonzero(~done):
        scale = np.abs(value[:, e:e + 1])
        budget = [ADAPTIVE_PANELS]
        value[:, e] = _adaptive(section, xi0[e:e + 1], xi1[e:e + 1], name, powers, 0.0, 1.0, 0, scale, budget,
                                modulus)[:, 0]
    return value


def _gauss(section, xi0, xi1, name, powers, lo: float, hi: float, n: int, modulus=None) -> NDArray:
    """The integrals over t in [lo, hi] with n Gauss points, (len(powers), m)."""
    t, w = np.polynomial.legendre.leggauss(n)
    t, w = lo + (hi - lo) * 0.5 * (t + 1.0), (hi - lo) * 0.5 * w
    xi = xi0[:, None] + (xi1 - xi0)[:, None] * t[None, :]
    inv = 1.0 / ((section.E if modulus is None else modulus) * section.values(name, xi))
    return np.stack([np.sum(w * (1.0 - t) ** k * inv, axis=1) for k in powers])


ADAPTIVE_DEPTH = 50
"""Bisections of one element at most (panels down to 2^-50 of it)."""
ADAPTIVE_PANELS = 4000
"""Panels of one element at most (bounds the time a pathological law can take)."""


def _adaptive(section, xi0, xi1, name, powers, lo: float, hi: float, depth: int, scale: NDArray,
              budget: list[int], modulus=None) -> NDArray:
    """Adaptive bisection of [lo, hi]: 20 Gauss points per half against 20 on the whole, to
    QUADRATURE_RTOL of ``scale`` (the element's integrals: a panel that adds nothing is done).

    At the depth limit a panel within 1e-8 of ``scale`` is accepted (the law's own rounding
    near a vanishing end limits it); otherwise the integral diverges: the law reaches zero.
    """
    budget[0] -= 1
    if budget[0] < 0:
        raise ModelError(f"the {name} law of a section cannot be integrated to {QUADRATURE_RTOL:g} within "
                         f"{ADAPTIVE_PANELS} panels on xi = {float(xi0[0]):.6g}..{float(xi1[0]):.6g}: give it as a "
                         "number, (start, end) or SquaredLinear for a closed form")
    whole = _gauss(section, xi0, xi1, name, powers, lo, hi, 20, modulus)
    mid = 0.5 * (lo + hi)
    halves = (_gauss(section, xi0, xi1, name, powers, lo, mid, 20, modulus)
              + _gauss(section, xi0, xi1, name, powers, mid, hi, 20, modulus))
    scale = np.maximum(scale, np.abs(halves))
    gap = np.abs(halves - whole)
    if np.all(gap <= QUADRATURE_RTOL * scale):
        return halves
    if depth >= ADAPTIVE_DEPTH:
        if np.all(gap <= 1e-8 * scale):
            return halves
        raise ModelError(f"the {name} law of a section (nearly) vanishes near xi = "
                         f"{float(xi0[0] + (xi1[0] - xi0[0]) * mid):.6g}: its flexibility integral diverges")
    return (_adaptive(section, xi0, xi1, name, powers, lo, mid, depth + 1, scale, budget, modulus)
            + _adaptive(section, xi0, xi1, name, powers, mid, hi, depth + 1, scale, budget, modulus))


def squared_law_integrals(start: NDArray, end: NDArray, powers: tuple[int, ...] = (0, 1, 2)) -> NDArray:
    """int_0^1 (1 - t)^k / v(t)^2 dt for v linear from ``start`` to ``end`` (both > 0), closed form.

    With u = 1 - t, r = (end - start) / end and w = 1 - r u: (1 / end^2) G_k(r),
    G_0 = 1 / (1 - r), G_1 = (r / (1 - r) + ln(1 - r)) / r^2,
    G_2 = (1 / (1 - r) + 2 ln(1 - r) - 1 + r) / r^3; for |r| < 1/2 the series
    G_k = sum_n (n + 1) r^n / (n + k + 1).

    >>> v = squared_law_integrals(np.array([1.0]), np.array([2.0]))[0, 0]   # int dt / (1 + t)^2
    >>> bool(abs(v - 0.5) < 1e-15)
    True
    """
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    r = (end - start) / end
    small = np.abs(r) < 0.5
    rs, rb = np.where(small, r, 0.0), np.where(small, -1.0, r)
    ratio = np.where(small, 2.0, start / end)  # 1 - r, exactly
    log = np.log(ratio)
    big = {0: 1.0 / ratio, 1: (rb / ratio + log) / rb**2, 2: (1.0 / ratio + 2.0 * log - 1.0 + rb) / rb**3}
    n = np.arange(64)
    out = [np.where(small, np.sum((n + 1.0) * rs[..., None] ** n / (n + k + 1.0), axis=-1), big[k]) / end**2
           for k in powers]
    return np.stack(out)


def linear_law_integrals(start: NDArray, end: NDArray, powers: tuple[int, ...] = (0, 1, 2)) -> NDArray:
    """int_0^1 (1 - t)^k / v(t) dt for a law linear from ``start`` (t = 0) to ``end`` (t = 1),
    both > 0, in closed form, (len(powers), m).

    With u = 1 - t and r = (end - start) / end: (1 / end) F_k(r), F_k(r) = int_0^1 u^k / (1 - r u) du,
    F_0 = ln(end / start) / r, F_1 = (F_0 - 1) / r, F_2 = (F_1 - 1/2) / r; for |r| < 1/2 the series
    F_k = sum_n r^n / (n + k + 1) (no cancellation).  Exact to rounding for any ratio of the ends
    (a section tapering to 1e-6 of its root, ANSYS VM34).

    Examples
    --------
    >>> v = linear_law_integrals(np.array([1.0]), np.array([2.0]))[:, 0]
    >>> bool(abs(v[0] - np.log(2.0)) < 1e-15)
    True
    """
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    r = (end - start) / end
    small = np.abs(r) < 0.5
    rs = np.where(small, r, 0.0)
    rb = np.where(small, -1.0, r)  # a harmless stand-in where the series is used
    ratio = np.where(small, 2.0, end / start)  # 1 - r, exactly: no rounding of r near 1
    out = []
    big = {0: np.log(ratio) / rb}
    for k in (1, 2):
        big[k] = (big[k - 1] - 1.0 / k) / rb
    for k in powers:
        n = np.arange(64)
        series = np.sum(rs[..., None] ** n / (n + k + 1.0), axis=-1)
        out.append(np.where(small, series, big[k]) / end)
    return np.stack(out)


def unit_flexibility(section: Section, xi0: NDArray, xi1: NDArray, taper: Taper = "exact") -> NDArray[np.float64]:
    """Flexibility integrals of elements per unit length, (4, m): with s = L t,

        a0 = L int_0^1 dt / (E A),  b_k = L^(k+1) int_0^1 (1 - t)^k dt / (E I),

    so this returns the four integrals over t; they do not depend on L, and elements that keep
    their section range but change length (a machine at another pose) reuse them.  Values out
    of range come out as 0 or inf, without a warning: :mod:`fem.scale` refuses them by name.
    """
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        return _unit_flexibility(section, xi0, xi1, taper)


def _unit_flexibility(section: Section, xi0: NDArray, xi1: NDArray, taper: Taper) -> NDArray[np.float64]:
    xi0, xi1 = np.asarray(xi0, dtype=float), np.asarray(xi1, dtype=float)
    E = section.E
    if taper == "stepped":
        mid = 0.5 * (xi0 + xi1)
        EA, EI = E * section.values("A", mid), E * section.values("I", mid)
        return np.stack([1.0 / EA, 1.0 / EI, 1.0 / (2 * EI), 1.0 / (3 * EI)])
    if taper != "exact":
        raise ModelError(f"taper must be 'exact' or 'stepped', got {taper!r}")
    if section.kind("A") == "general":
        a0 = _gauss_integrals(section, xi0, xi1, "A", (0,))[0]
    else:
        A0, A1 = section.values("A", xi0), section.values("A", xi1)
        same = np.isclose(A0, A1, rtol=1e-12, atol=0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            a0 = np.where(same, 1.0 / (E * A0), np.log(A1 / A0) / (E * (A1 - A0)))
    if section.kind("I") == "constant":
        EI = E * section.values("I", xi0)
        b = np.stack([1.0 / EI, 1.0 / (2 * EI), 1.0 / (3 * EI)])
    elif section.kind("I") == "linear":
        b = linear_law_integrals(section.values("I", xi0), section.values("I", xi1)) / E
    elif section.kind("I") == "squared":
        b = squared_law_integrals(np.sqrt(section.values("I", xi0)), np.sqrt(section.values("I", xi1))) / E
    else:
        b = _gauss_integrals(section, xi0, xi1, "I", (0, 1, 2))
    return np.vstack([a0[None, :], b])


def scale_flexibility(unit: NDArray, L: NDArray) -> NDArray[np.float64]:
    """(a0, b0, b1, b2) from :func:`unit_flexibility` and lengths L (broadcast), m/N, 1/(N m), 1/N, m/N.

    ``unit`` (5, m) from :func:`unit_flexibility_with_shear`: b2 gains the shear flexibility
    L int_0^1 dt / (G As) of its fifth row (Timoshenko; a row of zeros adds nothing)."""
    L = np.asarray(L, dtype=float)
    with np.errstate(over="ignore", under="ignore"):  # out of range: refused by fem.scale
        out = np.stack([unit[0] * L, unit[1] * L, unit[2] * L**2, unit[3] * L**3])
        if len(unit) > 4 and np.any(unit[4]):
            out[3] = out[3] + unit[4] * L
    return out


def unit_flexibility_with_shear(section: Section, xi0: NDArray, xi1: NDArray,
                                taper: Taper = "exact") -> NDArray[np.float64]:
    """(5, m): :func:`unit_flexibility` and the shear row int_0^1 dt / (G As) (zeros without a
    shear area ``As``), which :func:`scale_flexibility` adds to b2 times L."""
    xi0, xi1 = np.asarray(xi0, dtype=float), np.asarray(xi1, dtype=float)
    unit = unit_flexibility(section, xi0, xi1, taper)
    if getattr(section, "As", None) is None:
        return np.vstack([unit, np.zeros((1, unit.shape[1]))])
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        return np.vstack([unit, shear_moments(section, xi0, xi1, (0,), taper)])


def flexibility_integrals(
    section: Section, xi0: NDArray, xi1: NDArray, L: NDArray, taper: Taper = "exact"
) -> NDArray[np.float64]:
    """(a0, b0, b1, b2) for elements of one section, shape (4, m); units m/N, 1/(N m), 1/N, m/N.

    ``taper="stepped"`` replaces the law by its value at mid-element (a uniform element).  With a
    shear area ``As`` the tip's transverse flexibility b2 gains int_0^L ds / (G As)
    (:func:`shear_moments`; a tip force V moves the tip by b2 V + b1 M, Timoshenko's beam).
    """
    if getattr(section, "As", None) is None:
        return scale_flexibility(unit_flexibility(section, xi0, xi1, taper), L)
    return scale_flexibility(unit_flexibility_with_shear(section, xi0, xi1, taper), L)


def shear_moments(section: Section, xi0: NDArray, xi1: NDArray, powers: tuple[int, ...],
                  taper: Taper = "exact") -> NDArray[np.float64]:
    """int_0^1 u^k / (G As) dt (:func:`inverse_law_moments` of the shear area with the shear
    modulus, closed forms as for the other laws), (len(powers), m); the plane section's only."""
    return inverse_law_moments(section, "As", xi0, xi1, powers, taper, modulus=section.G)


def inverse_law_moments(section: Section, name: str, xi0: NDArray, xi1: NDArray, powers: tuple[int, ...],
                        taper: Taper = "exact", modulus: float | None = None) -> NDArray[np.float64]:
    """int_0^1 u^k / (E law(t)) dt, u = 1 - t, over elements covering [xi0, xi1] of their member,
    for each k in ``powers``: (len(powers), m).  Closed forms for constant, linear and squared
    laws (the recursions F_k = (F_(k-1) - 1/k) / r and G_k = (G_(k-1) - F_(k-1)) / r beside the
    series for |r| < 1/2), adaptive Gauss quadrature for general ones; ``taper="stepped"`` takes
    the mid-element value.  The span-load terms of :mod:`fem.loads` need k up to 5.  ``modulus``
    replaces E (the space section's G for its torsion constant and shear areas); ``section`` is
    anything with ``E``, ``values(name, xi)``, ``kind(name)`` and the laws as attributes."""
    xi0, xi1 = np.asarray(xi0, dtype=float), np.asarray(xi1, dtype=float)
    E = section.E if modulus is None else modulus
    kind = section.kind(name)
    if taper == "stepped" or kind == "constant":
        v = section.values(name, 0.5 * (xi0 + xi1) if taper == "stepped" else xi0)
        return np.stack([1.0 / ((k + 1.0) * E * v) for k in powers])
    if kind == "general":
        return _gauss_integrals(section, xi0, xi1, name, tuple(powers), modulus)
    if kind == "linear":
        start, end = section.values(name, xi0), section.values(name, xi1)
        return _linear_moments(start, end, powers) / E
    law = getattr(section, name)  # squared: v(xi) linear, the law v^2
    a, b = np.sqrt(law.start), np.sqrt(law.end)
    start, end = a + (b - a) * xi0, a + (b - a) * xi1
    return _squared_moments(start, end, powers) / E


def _moments_r(start: NDArray, end: NDArray):
    r = (end - start) / end
    small = np.abs(r) < 0.5
    return r, small, np.where(small, r, 0.0), np.where(small, -1.0, r)


def _linear_moments(start: NDArray, end: NDArray, powers) -> NDArray:
    """int_0^1 u^k / v dt, v linear from ``start`` (t = 0) to ``end`` (t = 1): F_k(r) / end."""
    r, small, rs, rb = _moments_r(start, end)
    ratio = np.where(small, 2.0, end / start)
    F = [np.log(ratio) / rb]
    for k in range(1, max(powers) + 1):
        F.append((F[k - 1] - 1.0 / k) / rb)
    n = np.arange(80)
    out = [np.where(small, np.sum(rs[..., None] ** n / (n + k + 1.0), axis=-1), F[k]) / end for k in powers]
    return np.stack(out)


def _squared_moments(start: NDArray, end: NDArray, powers) -> NDArray:
    """int_0^1 u^k / v^2 dt, v linear: G_k(r) / end^2."""
    r, small, rs, rb = _moments_r(start, end)
    ratio = np.where(small, 2.0, start / end)  # 1 - r
    F = [np.log(1.0 / ratio) / rb]
    G = [1.0 / ratio]
    for k in range(1, max(powers) + 1):
        F.append((F[k - 1] - 1.0 / k) / rb)
        G.append((G[k - 1] - F[k - 1]) / rb)
    n = np.arange(80)
    out = [np.where(small, np.sum((n + 1.0) * rs[..., None] ** n / (n + k + 1.0), axis=-1), G[k]) / end**2
           for k in powers]
    return np.stack(out)
