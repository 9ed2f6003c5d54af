"""A planar parallel machine described by its parts: a rigid platform, the ground, and legs.

The platform has three DOF (y, z, phi of its tool point P); its points are given in its own
frame (P at the origin).  A machine of two legs has a *point platform* of two DOF (y, z): both
legs end at the tool point P, where a revolute joins their distal bars (the five-bar 2-RRR, the
biglide 2-PRR); the DOF count is ``n_dof`` and every matrix of the models is n_dof x n_dof.

Each leg is a chain of three one-DOF joints from the ground to a platform point, of one of the
types below, with exactly one actuated joint (the one the literature underlines) and optional
compliant parts.  Lengths in m, stiffnesses in N/m or
N m/rad, moduli in Pa; directions are unit vectors in the ground frame (normalized here).

Leg types (joints from the ground to the platform; the actuated one first in each case):

- ``RPR``: a revolute at a ground point, an actuated prismatic along the leg, a revolute at the
  platform point.  The leg is a two-force member: it transmits a force along itself.
- ``PRR``: an actuated slider on a rail (a ground point and a direction), a rigid offset from the
  slider to the first revolute, a bar of fixed length to the platform point (the 2PRR-PPR's
  chains 1 and 2).  The bar transmits a force along itself; two assembly modes.
- ``RRR``: an actuated revolute at a ground point, a crank (which may bend), a bar of fixed
  length from the elbow to the platform point.  Two assembly modes (elbow sides).
- ``PPR``: an actuated carriage on a rail, a passive prismatic along a fixed direction, a
  revolute at the platform point (the 2PRR-PPR's chain 3).  It resists one force, normal to the
  passive direction.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..geometry import LinearLaw
from ..parts import DescriptionError, Drive, branch_strings, second_moment_integral  # noqa: F401 (re-exported)

LEG_TYPES = ("RPR", "PRR", "RRR", "PPR")
ACTUATED = {"RPR": 2, "PRR": 1, "RRR": 1, "PPR": 1}
"""The actuated joint (1-based, from the ground) the generic model covers for each leg type."""
TWO_MODES = ("PRR", "RRR")
"""Leg types with two assembly modes: one character of the branch string each."""
POINT_PLATFORM_LEGS = ("PRR", "RRR")
"""Leg types a two-leg (point-platform) machine takes: a bar of fixed length ends at P, where the
revolute between the two bars is (an RPR or PPR leg has no distal bar to join there)."""


@dataclass(frozen=True)
class Bar:
    """A bar of fixed length pinned at both ends (two-force member): ``count`` parallel bars, each
    with the area law ``area`` (m^2) and inertia law ``inertia`` (m^4; None: square bars,
    I = A^2 / 12) from its proximal joint (xi = 0) to the platform (xi = 1)."""

    E: float
    area: LinearLaw
    inertia: LinearLaw | None = None
    count: int = 1

    def axial_compliance(self, length: float) -> float:
        """int_0^l dx / (count E A(x)), exact for the linear law, m/N."""
        return length * self.area.mean_inverse() / (self.count * self.E)


@dataclass(frozen=True)
class Crank:
    """The proximal link of an RRR leg, clamped in its actuated joint: E, area and inertia laws
    from the joint (xi = 0) to the elbow (xi = 1)."""

    E: float
    area: LinearLaw
    inertia: LinearLaw

    def axial_compliance(self, length: float) -> float:
        return length * self.area.mean_inverse() / self.E

    def bending_compliance(self, length: float) -> float:
        """int_0^l (l - x)^2 / (E I(x)) dx: the tip deflection per unit tip force, exact for a
        linear I law (:func:`second_moment_integral`), m/N."""
        with np.errstate(over="ignore"):
            return float(np.float64(length) ** 3 * second_moment_integral(self.inertia.start, self.inertia.end) / self.E)


@dataclass(frozen=True)
class Leg:
    """One leg; which fields apply depends on ``type`` (see the module docstring)."""

    type: str
    platform_point: str
    base: tuple[float, float]                 # RPR, RRR: the ground revolute; PRR, PPR: the rail's origin
    rail: tuple[float, float] | None = None   # PRR, PPR: the actuated slider's direction
    slide: tuple[float, float] | None = None  # PPR: the passive prismatic's direction
    offset: tuple[float, float] = (0.0, 0.0)  # PRR: slider -> first revolute, rigid
    crank_length: float | None = None         # RRR
    bar_length: float | None = None           # PRR, RRR
    drive: Drive | None = None
    bar: Bar | None = None
    crank: Crank | None = None
    name: str = ""

    @property
    def normal(self) -> tuple[float, float]:
        """PPR: the direction it resists, the passive direction turned by -90 deg."""
        return (self.slide[1], -self.slide[0])


@dataclass(frozen=True)
class PlanarMachine:
    """A rigid platform on legs.  ``platform``: named points in the platform frame (P = (0, 0)
    is the tool point); ``ground``: named ground points (kept for the report and drawings)."""

    legs: tuple[Leg, ...]
    platform: dict[str, tuple[float, float]] = field(default_factory=dict)
    ground: dict[str, tuple[float, float]] = field(default_factory=dict)
    name: str = ""

    @property
    def n_legs(self) -> int:
        return len(self.legs)

    @property
    def n_dof(self) -> int:
        """The platform's DOF: 2 (y, z) for a point platform on two legs, else 3 (y, z, phi)."""
        return 2 if len(self.legs) == 2 else 3

    @property
    def mode_legs(self) -> tuple[int, ...]:
        """Indices of the legs with two assembly modes, in branch-string order."""
        return tuple(k for k, leg in enumerate(self.legs) if leg.type in TWO_MODES)

    @property
    def branches(self) -> tuple[str, ...]:
        """Every branch string ("" when no leg has two modes)."""
        return branch_strings(len(self.mode_legs))

    def check(self) -> "PlanarMachine":
        """Refuse what no model can be built of, naming the key path; returns self."""
        if len(self.legs) not in (2, 3):
            raise DescriptionError("legs", "a rigid platform with 3 DOF (y, z, phi) needs 3 legs, a point platform "
                                   f"with 2 DOF (y, z) 2 legs; got {len(self.legs)}")
        if "P" not in self.platform or any(self.platform["P"]):
            raise DescriptionError("platform.points.P", "the tool point P must be the platform frame's origin [0, 0]")
        if self.n_dof == 2:
            self._check_point_platform()
        for k, leg in enumerate(self.legs):
            where = f"legs[{k}]"
            if leg.platform_point not in self.platform:
                raise DescriptionError(f"{where}.platform", f"unknown platform point {leg.platform_point!r} "
                                       f"(the platform has {', '.join(sorted(self.platform))})")
            for name, value in (("rail", leg.rail), ("slide", leg.slide)):
                if value is not None and not np.isclose(np.hypot(*value), 1.0):
                    raise DescriptionError(f"{where}.{name}", "must be a unit vector (normalized when read)")
            if leg.type == "PPR" and abs(leg.rail[0] * leg.slide[1] - leg.rail[1] * leg.slide[0]) < 1e-9:
                raise DescriptionError(f"{where}.slide", "is parallel to the rail: the leg would resist nothing")
            if leg.type == "RRR" and not (leg.crank_length > 0 and leg.bar_length > 0):
                raise DescriptionError(f"{where}.crank_length", "crank and bar lengths must be > 0")
            if leg.type in ("RPR", "PPR") and leg.drive is None:
                raise DescriptionError(f"{where}.drive", f"an {leg.type} leg carries its force only through its "
                                       "drive: give its stiffness (a rigid leg would make the machine rigid there)")
            if leg.drive is None and leg.bar is None and leg.crank is None:
                raise DescriptionError(f"{where}", "the leg has no compliant part: give a drive, a bar or a crank")
            parts = []
            if leg.bar is not None:
                parts.append(("bar", leg.bar.axial_compliance(leg.bar_length)))
            if leg.crank is not None:
                parts += [("crank", leg.crank.axial_compliance(leg.crank_length)),
                          ("crank", leg.crank.bending_compliance(leg.crank_length))]
            if leg.drive is not None:
                parts.append(("drive", leg.drive.compliance))
            for part, s in parts:
                if not (np.isfinite(s) and s > 0):
                    raise DescriptionError(f"{where}.{part}", f"its compliance ({s:.3g}) leaves double precision: "
                                           "scale the lengths, sections or stiffnesses into the range of doubles")
        return self

    def _check_point_platform(self) -> None:
        """Two legs: both PRR or RRR, both ending at P (the revolute joining their bars), and no
        platform point but P (a point has no other points)."""
        extra = sorted(name for name in self.platform if name != "P")
        if extra:
            raise DescriptionError(f"platform.points.{extra[0]}", "a machine of two legs has a point platform (the "
                                   "tool point P, where the legs meet): it has no other points")
        for k, leg in enumerate(self.legs):
            if leg.type not in POINT_PLATFORM_LEGS:
                raise DescriptionError(f"legs[{k}].type", f"a machine of two legs (a point platform) takes PRR or RRR "
                                       f"legs, whose bars meet in a revolute at P; got {leg.type}")
            if leg.platform_point != "P":
                raise DescriptionError(f"legs[{k}].platform", "the two legs of a point platform meet at the tool "
                                       f"point P, got {leg.platform_point!r}")
