"""Robot parameters (Table 1 of Rezaei & Akbarzadeh 2013) and the platform geometry.

All lengths in m, forces in N, angles in rad, moduli in Pa.  The plane is y-z; phi is the
platform rotation about x, counter-clockwise from +y towards +z.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .precision import real_array

BarModel = Literal["tapered", "mean"]
BAR_MODELS: tuple[str, ...] = ("tapered", "mean")


class AreaLaw(Protocol):
    """Cross-section area of one bar along its length.

    Called with ``xi = x / b`` in [0, 1] (0 at the rail-side revolute R, 1 at the platform
    corner A or B), it returns the area in m^2.
    """

    def __call__(self, xi: NDArray[np.float64]) -> NDArray[np.float64]: ...


@dataclass(frozen=True)
class LinearLaw:
    """A section property (area, m^2, or inertia, m^4) linear from ``start`` at R (xi = 0) to ``end`` at A/B (xi = 1).

    Eq. 16-17 of the paper: start = 0.00356 m^2, end = 0.001632 m^2 for b = 0.8 m.

    Parameters
    ----------
    start, end : float
        Value at the two ends (for an area law: of ONE bar), m^2 or m^4.
    """

    start: float
    end: float

    def __call__(self, xi: NDArray[np.float64]) -> NDArray[np.float64]:
        xi = np.asarray(xi, dtype=float)
        return (1.0 - xi) * self.start + xi * self.end  # exact at both ends, whatever their ratio

    def mean_inverse(self) -> float:
        """Exact mean of 1/A over the bar, 1/m^2: ln(end/start) / (end - start)."""
        if np.isclose(self.start, self.end, rtol=1e-12, atol=0.0):
            return 1.0 / self.start
        return float(np.log(self.end / self.start) / (self.end - self.start))


@dataclass(frozen=True)
class RobotParameters:
    """Geometry, sections and drives of the 2PRR-PPR machine.

    Attributes
    ----------
    a : float
        Half distance between the two vertical rails (OW in Figure 3), m.
    h1, h2 : float
        Distance from the tool point P to the platform corners A and B, m.
    h3 : float
        Distance from P to the apex C, perpendicular to AB, m.
    d1, d2 : float
        Horizontal offset from nut N_i on the rail to the revolute R_i, m.
    d3 : float
        Offset of the chain-3 carriage, m (enters only q3 = a - d3 - y_C).
    b1, b2 : float
        Lengths of the double bars R1-A and R2-B, m.
    E : float
        Young's modulus of the bars, Pa.
    area : AreaLaw
        Area of ONE bar of a double bar along its length, m^2 (see :class:`AreaLaw`).
    bar_count : int
        Number of parallel bars in each double bar (2 in the paper).
    bar_model : {"tapered", "mean"}
        ``tapered``: ``bar_count`` bars each of area A(x), Eq. 15-17 as printed.
        ``mean``: each double bar as ONE uniform bar of area (A(0) + A(b)) / 2 -- the model
        the paper's Table 3 theoretical column follows from (``bar_count`` is not applied).
    bar_inertia : callable or None
        Second moment of area of one bar, m^4, as a function of xi.  None: a solid square
        section of the local area, I = A^2 / 12.  Only the finite-element model uses it.
    lead : float
        Ball-screw lead l_b, m per screw revolution.
    gear_ratio : float
        Gearbox ratio N (motor revolutions per screw revolution).
    k_tor : tuple of 3 floats
        Equivalent torsional stiffness of motors 1, 2, 3, N m/rad.
    """

    a: float = 0.5
    h1: float = 0.1
    h2: float = 0.1
    h3: float = 0.1732
    d1: float = 0.15
    d2: float = 0.15
    d3: float = 0.1
    b1: float = 0.8
    b2: float = 0.8
    E: float = 200.0e9
    area: AreaLaw = field(default_factory=lambda: LinearLaw(0.00356, 0.001632))
    bar_count: int = 2
    bar_model: BarModel = "tapered"
    bar_inertia: Callable[[NDArray[np.float64]], NDArray[np.float64]] | None = None
    lead: float = 0.01
    gear_ratio: float = 2.0
    k_tor: tuple[float, float, float] = (3.0e4, 3.0e4, 3.0e4)

    def __post_init__(self) -> None:
        for name in ("a", "h1", "h2", "h3", "d1", "d2", "b1", "b2", "E", "lead", "gear_ratio"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"robot parameter {name} must be a positive number, got {value!r}")
        if self.bar_model not in BAR_MODELS:
            raise ValueError(f"bar_model must be one of {BAR_MODELS}, got {self.bar_model!r}")
        if int(self.bar_count) != self.bar_count or self.bar_count < 1:
            raise ValueError(f"bar_count must be a positive integer, got {self.bar_count!r}")
        k_tor = tuple(float(k) for k in np.broadcast_to(np.asarray(self.k_tor, float), (3,)))
        if any(not np.isfinite(k) or k <= 0 for k in k_tor):
            raise ValueError(f"k_tor must be positive, got {k_tor}")
        object.__setattr__(self, "k_tor", k_tor)
        self._check_scales()

    LENGTHS = ("a", "h1", "h2", "h3", "d1", "d2", "b1", "b2")
    MAX_LENGTH_RATIO = 1.0e6
    """The machine's lengths may span at most this ratio: beyond it double precision cannot
    resolve the geometry (the platform would be a point on the scale of the bars)."""

    def _check_scales(self) -> None:
        """Refuse parameters whose derived quantities leave double precision (named in the message)."""
        lengths = {k: getattr(self, k) for k in self.LENGTHS}
        longest, shortest = max(lengths, key=lengths.get), min(lengths, key=lengths.get)
        if lengths[longest] > self.MAX_LENGTH_RATIO * lengths[shortest]:
            raise ValueError(f"the lengths span more than {self.MAX_LENGTH_RATIO:.0e}: {longest} = "
                             f"{lengths[longest]:.3g} m against {shortest} = {lengths[shortest]:.3g} m; double "
                             "precision cannot resolve such a machine")
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            k_m = self.motor_stiffness
            areas = [float(self.area(np.array(x))) for x in (0.0, 0.5, 1.0)]
            inverse = np.array([1.0 / (self.E * a) if a > 0 else np.inf for a in areas])
        if not np.all(np.isfinite(k_m) & (k_m > 0)):
            raise ValueError(f"drives: the motor stiffness (2 pi / (N l_b))^2 k_tor = {k_m.tolist()} N/m leaves "
                             "double precision (lead, gear_ratio or k_tor too large or too small)")
        if not all(np.isfinite(a) and a > 0 for a in areas) or not np.all(np.isfinite(inverse) & (inverse > 0)):
            raise ValueError(f"bars: E A = {self.E:.3g} Pa x {areas[0]:.3g} m^2 leaves double precision "
                             "(E or the area too large or too small)")
        if max(areas) > self.MAX_AREA_RATIO * min(areas):
            raise ValueError(f"bars: the area changes by more than {self.MAX_AREA_RATIO:.0e} along the bar "
                             f"({areas[0]:.3g} to {areas[-1]:.3g} m^2): not a bar double precision can integrate")

    MAX_AREA_RATIO = 1.0e9

    @property
    def bar_lengths(self) -> tuple[float, float]:
        """(b1, b2), m."""
        return (self.b1, self.b2)

    @property
    def motor_stiffness(self) -> NDArray[np.float64]:
        """Linear spring of each motor seen at its nut, K_m = (2 pi / (N l_b))^2 k_tor (Eq. 27), N/m."""
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            return (2.0 * np.pi / (np.float64(self.gear_ratio) * self.lead)) ** 2 * np.asarray(self.k_tor)

    def bar_model_bars(self) -> tuple[int, Callable[[NDArray[np.float64]], NDArray[np.float64]]]:
        """The double bar as the bar model sees it: (number of bars, area of one bar at xi)."""
        if self.bar_model == "mean":
            mean = 0.5 * (float(self.area(np.array(0.0))) + float(self.area(np.array(1.0))))
            return 1, lambda xi: np.full_like(np.asarray(xi, dtype=float), mean)
        return self.bar_count, self.area

    def bar_section_area(self, xi: ArrayLike) -> NDArray[np.float64]:
        """Area of the whole double bar as the bar model sees it, m^2, at xi = x / b."""
        count, one_bar = self.bar_model_bars()
        return count * np.asarray(one_bar(np.asarray(xi, dtype=float)), dtype=float)

    def bar_section_inertia(self, xi: ArrayLike) -> NDArray[np.float64]:
        """Second moment of area of the whole double bar, m^4, at xi = x / b.

        Each bar bends about its own centroid, so the inertias of the bars add.
        """
        xi = np.asarray(xi, dtype=float)
        count, one_bar = self.bar_model_bars()
        if self.bar_inertia is not None:
            return count * np.asarray(self.bar_inertia(xi), dtype=float)
        return count * np.asarray(one_bar(xi), dtype=float) ** 2 / 12.0


def platform_points(
    params: RobotParameters, y: ArrayLike, z: ArrayLike, phi: ArrayLike
) -> dict[str, NDArray[np.float64]]:
    """Positions of the platform points P, A, B, C for poses (y, z, phi).

    A = P + h1 (cos phi, sin phi), B = P - h2 (cos phi, sin phi) (Eq. 3a-b, with h2 in 3b),
    C = P + h3 (-sin phi, cos phi) (Eq. 3c).

    Returns
    -------
    dict of str to (n, 2) arrays, m (in extended precision where the inputs are, see
    :mod:`analytic.precision`).

    Examples
    --------
    >>> pts = platform_points(RobotParameters(), 0.15, 0.30, 0.0)
    >>> pts["A"].round(3).tolist()
    [[0.25, 0.3]]
    """
    y, z, phi = (np.atleast_1d(real_array(v)) for v in (y, z, phi))
    y, z, phi = np.broadcast_arrays(y, z, phi)
    c, s = np.cos(phi), np.sin(phi)
    out = np.empty((4,) + y.shape + (2,), dtype=np.result_type(y, z, phi))
    out[0, ..., 0], out[0, ..., 1] = y, z
    out[1, ..., 0], out[1, ..., 1] = y + params.h1 * c, z + params.h1 * s
    out[2, ..., 0], out[2, ..., 1] = y - params.h2 * c, z - params.h2 * s
    out[3, ..., 0], out[3, ..., 1] = y - params.h3 * s, z + params.h3 * c
    return {"P": out[0], "A": out[1], "B": out[2], "C": out[3]}


def characteristic_length(params) -> float:
    """The characteristic length L (m) of a machine, the platform size: the largest distance
    between two of its platform points -- of a described machine (analytic.planar.PlanarMachine),
    or of P, A, B, C of the 2PRR-PPR (RobotParameters: max(h1 + h2, sqrt(max(h1, h2)^2 + h3^2)),
    0.2 m for the paper's platform), so that a 2PRR-PPR and its description as a machine have one.
    It turns a translation scale into a rotation one in the differences, and the moment row of
    the force matrix into a force row in cond(A).  A point platform (two legs meeting at P, no
    rotation to scale) has no platform size: its longest leg, the sum of its link lengths."""
    if hasattr(params, "legs") and getattr(params, "n_dof", 3) == 2:
        return float(max(max((leg.crank_length or 0.0) + (leg.bar_length or 0.0) for leg in params.legs), 1e-300))
    if hasattr(params, "legs"):
        pts = np.array(list(params.platform.values()), dtype=float)
    else:
        pts = np.array([(0.0, 0.0), (params.h1, 0.0), (-params.h2, 0.0), (0.0, params.h3)], dtype=float)
    return float(max(np.max(np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1))), 1e-300))
