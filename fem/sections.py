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
        if not np.isfinite(self.E) or self.E <= 0:
            raise ModelError(f"Section.E must be > 0, got {self.E!r}")
        for name in ("A", "I", "c"):
            law = getattr(self, name)
            if law is None or callable(law):
                continue
            values = np.atleast_1d(np.asarray(law, dtype=float))
            if values.size not in (1, 2) or np.any(~np.isfinite(values)) or np.any(values <= 0):
                raise ModelError(f"Section.{name} must be > 0 (a number or (start, end)), got {law!r}")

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


def _gauss_integrals(section: Section, xi0, xi1, L, name: str, powers: tuple[int, ...]) -> NDArray:
    """int_0^L (L - s)^k / (E law(s)) ds for each k in ``powers``, shape (len(powers), m)."""
    previous = None
    n = 8
    while True:
        t, w = np.polynomial.legendre.leggauss(n)
        t, w = 0.5 * (t + 1.0), 0.5 * w  # on [0, 1]
        xi = xi0[:, None] + (xi1 - xi0)[:, None] * t[None, :]
        inv = 1.0 / (section.E * section.values(name, xi))
        lever = (L[:, None] * (1.0 - t[None, :]))
        value = np.stack([L * np.sum(w * lever**k * inv, axis=1) for k in powers])
        if previous is not None and np.all(np.abs(value - previous) <= QUADRATURE_RTOL * np.abs(value)):
            return value
        if n >= 1024:
            raise ModelError(f"the {name} law of a section did not converge with {n} Gauss points")
        previous, n = value, 2 * n


def flexibility_integrals(
    section: Section, xi0: NDArray, xi1: NDArray, L: NDArray, taper: Taper = "exact"
) -> NDArray[np.float64]:
    """(a0, b0, b1, b2) for elements of one section, shape (4, m); units m/N, 1/(N m), 1/N, m/N.

    ``taper="stepped"`` replaces the law by its value at mid-element (a uniform element).
    """
    xi0, xi1, L = (np.asarray(v, dtype=float) for v in (xi0, xi1, L))
    E = section.E
    if taper == "stepped":
        mid = 0.5 * (xi0 + xi1)
        EA, EI = E * section.values("A", mid), E * section.values("I", mid)
        return np.stack([L / EA, L / EI, L**2 / (2 * EI), L**3 / (3 * EI)])
    if taper != "exact":
        raise ModelError(f"taper must be 'exact' or 'stepped', got {taper!r}")
    kind_A, kind_I = section.kind("A"), section.kind("I")
    if kind_A == "general":
        a0 = _gauss_integrals(section, xi0, xi1, L, "A", (0,))[0]
    else:
        A0, A1 = section.values("A", xi0), section.values("A", xi1)
        same = np.isclose(A0, A1, rtol=1e-12, atol=0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            a0 = np.where(same, L / (E * A0), L * np.log(A1 / A0) / (E * (A1 - A0)))
    if kind_I == "constant":
        EI = E * section.values("I", xi0)
        b = np.stack([L / EI, L**2 / (2 * EI), L**3 / (3 * EI)])
    else:
        b = _gauss_integrals(section, xi0, xi1, L, "I", (0, 1, 2))
    return np.vstack([a0[None, :], b])
