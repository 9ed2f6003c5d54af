"""Beam sections and the flexibility integrals of the exact (force-method) tapered element.

A section property (area A, m^2; second moment I, m^4; extreme-fibre distance c, m) is a *law*
along a member, in the member coordinate xi in [0, 1] from its first node to its last:

- a number: constant;
- a pair ``(start, end)``: linear in xi;
- a callable ``law(xi) -> values``, vectorized over an array of xi.

An element covers ``[xi0, xi1]`` of its member (a member meshed into n elements has
xi0 = k / n).  Its flexibility as a cantilever clamped at node i and loaded at node j needs

    a0 = int_0^L ds / (E A(s)),   b_k = int_0^L (L - s)^k ds / (E I(s)),  k = 0, 1, 2,

taken in closed form where the law allows (constant A or I; linear A in a0), by Gauss-Legendre
quadrature otherwise (points doubled until two results agree to 1e-13).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Literal, Union

import numpy as np
from numpy.typing import NDArray

from .checks import real
from .errors import ModelError

Law = Union[float, tuple[float, float], Callable[[NDArray[np.float64]], NDArray[np.float64]]]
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
    """

    E: float
    A: Law
    I: Law
    c: Law | None = None

    def __post_init__(self) -> None:
        real(self.E, "Section.E", positive=True)
        for name in ("A", "I", "c"):
            law = getattr(self, name)
            if (law is None and name == "c") or callable(law):
                continue
            try:
                values = np.atleast_1d(np.asarray(law, dtype=float))
            except (TypeError, ValueError):
                values = None
            if law is None or isinstance(law, (str, bool)) or values is None or values.size not in (1, 2) \
                    or np.any(~np.isfinite(values)) or np.any(values <= 0):
                raise ModelError(f"Section.{name} must be > 0 (a number, (start, end) or a callable law), "
                                 f"got {str(law)[:60]!r}")

    def values(self, name: str, xi: NDArray[np.float64]) -> NDArray[np.float64]:
        """Evaluate law ``name`` ("A", "I" or "c") at member coordinates ``xi`` (any shape)."""
        law = getattr(self, name)
        xi = np.asarray(xi, dtype=float)
        if callable(law):
            out = np.asarray(law(xi), dtype=float)
            if out.shape != xi.shape:
                out = np.broadcast_to(out, xi.shape).astype(float)
        else:
            v = np.atleast_1d(np.asarray(law, dtype=float))
            out = v[0] + (v[-1] - v[0]) * xi
        bad = ~(np.isfinite(out) & (out > 0))
        if np.any(bad):
            raise ModelError(
                f"Section.{name} law must stay > 0 along the member; it is {out[bad].flat[0]!r} "
                f"at xi = {xi[bad].flat[0]:.6g}"
            )
        return out

    def kind(self, name: str) -> str:
        """"constant", "linear" or "general" for law ``name``."""
        law = getattr(self, name)
        if callable(law):
            return "general"
        v = np.atleast_1d(np.asarray(law, dtype=float))
        return "constant" if v.size == 1 or v[0] == v[-1] else "linear"


def _gauss_integrals(section: Section, xi0, xi1, name: str, powers: tuple[int, ...]) -> NDArray:
    """int_0^1 (1 - t)^k / (E law(t)) dt over each element for each k in ``powers``: (len(powers), m)."""
    previous = None
    n = 8
    while True:
        t, w = np.polynomial.legendre.leggauss(n)
        t, w = 0.5 * (t + 1.0), 0.5 * w  # on [0, 1]
        xi = xi0[:, None] + (xi1 - xi0)[:, None] * t[None, :]
        inv = 1.0 / (section.E * section.values(name, xi))
        value = np.stack([np.sum(w * (1.0 - t) ** k * inv, axis=1) for k in powers])
        if previous is not None and np.all(np.abs(value - previous) <= QUADRATURE_RTOL * np.abs(value)):
            return value
        if n >= 1024:
            raise ModelError(f"the {name} law of a section did not converge with {n} Gauss points")
        previous, n = value, 2 * n


def unit_flexibility(section: Section, xi0: NDArray, xi1: NDArray, taper: Taper = "exact") -> NDArray[np.float64]:
    """Flexibility integrals of elements per unit length, (4, m): with s = L t,

        a0 = L int_0^1 dt / (E A),  b_k = L^(k+1) int_0^1 (1 - t)^k dt / (E I),

    so this returns the four integrals over t; they do not depend on L, and elements that keep
    their section range but change length (a machine at another pose) reuse them.
    """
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
    else:
        b = _gauss_integrals(section, xi0, xi1, "I", (0, 1, 2))
    return np.vstack([a0[None, :], b])


def scale_flexibility(unit: NDArray, L: NDArray) -> NDArray[np.float64]:
    """(a0, b0, b1, b2) from :func:`unit_flexibility` and lengths L (broadcast), m/N, 1/(N m), 1/N, m/N."""
    L = np.asarray(L, dtype=float)
    return np.stack([unit[0] * L, unit[1] * L, unit[2] * L**2, unit[3] * L**3])


def flexibility_integrals(
    section: Section, xi0: NDArray, xi1: NDArray, L: NDArray, taper: Taper = "exact"
) -> NDArray[np.float64]:
    """(a0, b0, b1, b2) for elements of one section, shape (4, m); units m/N, 1/(N m), 1/N, m/N.

    ``taper="stepped"`` replaces the law by its value at mid-element (a uniform element).
    """
    return scale_flexibility(unit_flexibility(section, xi0, xi1, taper), L)
