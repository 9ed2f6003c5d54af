"""A spatial parallel machine of full mobility described by its parts: a rigid platform with six
DOF on six legs (the Gough-Stewart platform and its kin).

The platform's tool point P is the origin of its own frame; its pose is (x, y, z, rx, ry, rz):
the position of P in the ground frame (m) and fixed-axis X-Y-Z angles (rad), R = Rz Ry Rx, so a
platform point r is at P + R r.  A wrench (fx, fy, fz, mx, my, mz) acts at P in ground axes, and
a deflection (dx, dy, dz, rx, ry, rz) is the small displacement of P and the small rotation of
the platform about the ground axes.

Each leg runs from the ground to a platform point through three joints, one of them actuated:

- ``UPS``: a universal joint at a ground point, an actuated prismatic along the leg, a spherical
  joint at the platform point (the Gough-Stewart leg).  q = the leg length |A - B|.
- ``PUS``: an actuated slider on a rail (a ground point G and a direction e), a rigid offset o
  from the slider to the universal joint, a rod of fixed length to the platform point (hexaglide,
  linapod).  q = the slider's travel along e from G; two assembly modes.
- ``RUS``: an actuated revolute (a crank) about an axis a through a ground point B, the crank of
  length r in the plane normal to a, a rod of fixed length from the crank's end (a universal
  joint) to the platform point.  q = the crank angle from its zero direction about a; two modes.

Every leg is then a two-force member between its universal and its spherical joint: it pulls the
platform along its rod (or its own line), whatever the universal joint's axes.  Those axes decide
only where the leg's spin about its line is held -- a universal joint whose first axis lies along
the leg is a serial singularity (the leg spins freely) -- and what a description may give as the
joint's limit.  Lengths in m, stiffnesses in N/m or N m/rad, moduli in Pa, angles in rad.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..geometry import LinearLaw
from ..parts import DescriptionError, Drive, branch_strings, second_moment_integral

LEG_TYPES = ("UPS", "PUS", "RUS")
ACTUATED = {"UPS": 2, "PUS": 1, "RUS": 1}
"""The actuated joint (1-based, from the ground) of each leg type."""
TWO_MODES = ("PUS", "RUS")
"""Leg types with two assembly modes: one character of the branch string each."""
N_DOF = 6
POSE_NAMES = ("x", "y", "z", "rx", "ry", "rz")
WRENCH_NAMES = ("fx", "fy", "fz", "mx", "my", "mz")
DEFLECTION_NAMES = ("dx", "dy", "dz", "rx", "ry", "rz")


Vector = tuple[float, float, float]


@dataclass(frozen=True)
class SpaceBar:
    """A straight link with a space section: ``count`` parallel bars, each with the laws ``area``
    (m^2), ``Iy``, ``Iz`` (m^4, about the link's local y and z axes) and ``J`` (m^4, torsion)
    from its proximal end (xi = 0) to its distal end (xi = 1); E, G in Pa.

    A leg's bar or rod is a two-force member: only its area enters the analytic model (its
    bending and torsion laws the FE model's beams).  A crank (RUS) is clamped in its drive and
    bends under the rod's force: its local z axis is the crank axis a, its local x axis the crank.
    ``Iy``, ``Iz``, ``J`` None: those of a solid square of the area law (:meth:`inertias`).
    ``shear_areas``: (Asy, Asz), m^2, of a uniform section given as a shape (for a Timoshenko
    beam in the FE model); None: none given (Euler-Bernoulli).
    """

    E: float
    area: LinearLaw
    G: float | None = None
    Iy: LinearLaw | None = None
    Iz: LinearLaw | None = None
    J: LinearLaw | None = None
    count: int = 1
    shear_areas: tuple[float, float] | None = None

    def axial_compliance(self, length):
        """int_0^l dx / (count E A(x)), exact for the linear law, m/N (length: a number or (n,))."""
        return length * self.area.mean_inverse() / (self.count * self.E)

    def bending_compliance(self, length: float, axis: str) -> float:
        """int_0^l (l - x)^2 / (E I(x)) dx about the local ``axis`` ("y" or "z"): the tip deflection
        per unit tip force of the link clamped at its proximal end, exact for a linear law, m/N."""
        law = self.inertias()[0 if axis == "y" else 1]
        with np.errstate(over="ignore"):
            return float(np.float64(length) ** 3 * second_moment_integral(law.start, law.end) / (self.count * self.E))

    def inertias(self) -> tuple[LinearLaw, LinearLaw, LinearLaw]:
        """(Iy, Iz, J) laws; a missing one from a solid square of the area law (I = A^2 / 12,
        J = 0.1406 a^4 = 0.1406 A^2 -- Roark, square bar torsion constant)."""
        square = LinearLaw(self.area.start ** 2 / 12.0, self.area.end ** 2 / 12.0)
        torsion = LinearLaw(0.1406 * self.area.start ** 2, 0.1406 * self.area.end ** 2)
        return (self.Iy or square, self.Iz or square, self.J or torsion)


@dataclass(frozen=True)
class Universal:
    """A universal joint: its first ``axis`` (unit) fixed to the proximal body (the ground, the
    slider, or the crank -- for a crank given at q = 0 and turning with it), its second axis
    normal to the first and to the leg.  ``normal`` and ``limit`` (rad): the joint bends at most
    ``limit`` from its neutral direction ``normal`` (unit, normal to ``axis``); None: no limit."""

    axis: Vector
    normal: Vector | None = None
    limit: float | None = None


@dataclass(frozen=True)
class SpatialLeg:
    """One leg; which fields apply depends on ``type`` (see the module docstring)."""

    type: str
    platform_point: str
    base: Vector                          # UPS: the universal joint; PUS: the rail's origin G; RUS: B on the crank axis
    universal: Universal
    rail: Vector | None = None            # PUS: the slider's direction e (unit)
    offset: Vector = (0.0, 0.0, 0.0)      # PUS: slider -> universal joint, rigid (ground axes)
    axis: Vector | None = None            # RUS: the crank axis a (unit)
    crank_zero: Vector | None = None      # RUS: the crank's direction at q = 0 (unit, normal to a)
    crank_length: float | None = None     # RUS
    rod_length: float | None = None       # PUS, RUS
    drive: Drive | None = None
    bar: SpaceBar | None = None           # UPS: the leg from U (xi = 0) to S; PUS, RUS: the rod
    crank: SpaceBar | None = None         # RUS
    name: str = ""


@dataclass(frozen=True)
class SpatialMachine:
    """A rigid 6-DOF platform on six legs.  ``platform``: named points in the platform frame
    (P = (0, 0, 0), the tool point); ``ground``: named ground points (kept for the report and
    drawings)."""

    legs: tuple[SpatialLeg, ...]
    platform: dict[str, Vector] = field(default_factory=dict)
    ground: dict[str, Vector] = field(default_factory=dict)
    name: str = ""

    n_dof = N_DOF

    @property
    def n_legs(self) -> int:
        return len(self.legs)

    @property
    def mode_legs(self) -> tuple[int, ...]:
        """Indices of the legs with two assembly modes, in branch-string order."""
        return tuple(k for k, leg in enumerate(self.legs) if leg.type in TWO_MODES)

    @property
    def branches(self) -> tuple[str, ...]:
        """Every branch string ("" when no leg has two modes): 2^(legs with two modes)."""
        return branch_strings(len(self.mode_legs))

    def check(self) -> "SpatialMachine":
        """Refuse what no model can be built of, naming the key path; returns self."""
        if len(self.legs) != N_DOF:
            raise DescriptionError("legs", f"a rigid platform with 6 DOF (x, y, z, rx, ry, rz) needs 6 legs of one "
                                   f"actuated joint each; got {len(self.legs)}")
        if "P" not in self.platform or any(self.platform["P"]):
            raise DescriptionError("platform.points.P", "the tool point P must be the platform frame's origin [0, 0, 0]")
        for k, leg in enumerate(self.legs):
            _check_leg(leg, f"legs[{k}]", self.platform)
        return self


def _unit(value, path: str) -> None:
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.isclose(np.linalg.norm(v), 1.0):
        raise DescriptionError(path, "must be a unit vector [dx, dy, dz] (normalized when read)")


def _check_leg(leg: SpatialLeg, where: str, platform: dict) -> None:
    if leg.type not in LEG_TYPES:
        raise DescriptionError(f"{where}.type", f"unknown leg type {leg.type!r}: use one of {', '.join(LEG_TYPES)}")
    if leg.platform_point not in platform:
        raise DescriptionError(f"{where}.platform", f"unknown platform point {leg.platform_point!r} "
                               f"(the platform has {', '.join(sorted(platform))})")
    _unit(leg.universal.axis, f"{where}.universal.axis")
    if leg.universal.normal is not None:
        _unit(leg.universal.normal, f"{where}.universal.normal")
        if abs(float(np.dot(leg.universal.axis, leg.universal.normal))) > 1e-9:
            raise DescriptionError(f"{where}.universal.normal", "must be normal to the joint's first axis (its "
                                   "neutral direction, about which it bends)")
    if (leg.universal.limit is None) != (leg.universal.normal is None):
        raise DescriptionError(f"{where}.universal", "a limit needs the neutral direction (normal) it is measured "
                               "from, and a normal a limit: give both or neither")
    if leg.universal.limit is not None and not 0.0 < leg.universal.limit < np.pi / 2:
        raise DescriptionError(f"{where}.universal.limit_deg", "must lie between 0 and 90 deg")
    if leg.type == "PUS":
        _unit(leg.rail, f"{where}.rail.direction")
        if not leg.rod_length > 0:
            raise DescriptionError(f"{where}.rod_length", "must be > 0")
    if leg.type == "RUS":
        _unit(leg.axis, f"{where}.crank.axis")
        _unit(leg.crank_zero, f"{where}.crank.zero")
        if abs(float(np.dot(leg.axis, leg.crank_zero))) > 1e-9:
            raise DescriptionError(f"{where}.crank.zero", "must be normal to the crank axis")
        if not (leg.crank_length > 0 and leg.rod_length > 0):
            raise DescriptionError(f"{where}.crank.length", "crank and rod lengths must be > 0")
    if leg.drive is None and leg.bar is None and leg.crank is None:
        raise DescriptionError(where, "the leg has no compliant part: give a drive, a bar (rod) or a crank")
    parts = []
    if leg.bar is not None and leg.rod_length is not None:
        parts.append(("bar", leg.bar.axial_compliance(leg.rod_length)))
    if leg.crank is not None:
        parts += [("crank", leg.crank.axial_compliance(leg.crank_length)),
                  ("crank", leg.crank.bending_compliance(leg.crank_length, "y")),
                  ("crank", leg.crank.bending_compliance(leg.crank_length, "z"))]
    if leg.drive is not None:
        parts.append(("drive", leg.drive.compliance))
    for part, s in parts:
        if not (np.isfinite(s) and s > 0):
            raise DescriptionError(f"{where}.{part}", f"its compliance ({s:.3g}) leaves double precision: scale the "
                                   "lengths, sections or stiffnesses into the range of doubles")


def default_universal_axis(leg_type: str, base, axis=None) -> Vector:
    """The universal joint's first axis when a description gives none: for a UPS or PUS leg the
    horizontal tangent z x b / |z x b| at the leg's ground point b (x where b is on the z axis);
    for an RUS leg the crank axis (the joint's first axis parallel to the motor's)."""
    if leg_type == "RUS":
        return tuple(float(v) for v in axis)
    b = np.asarray(base, dtype=float)
    t = np.array([-b[1], b[0], 0.0])
    norm = float(np.linalg.norm(t))
    if norm <= 1e-12 * max(1.0, float(np.linalg.norm(b))):
        return (1.0, 0.0, 0.0)
    return tuple(float(v) for v in t / norm)


def default_crank_zero(axis) -> Vector:
    """The crank's zero direction when a description gives none: the ground x axis projected on
    the plane normal to the crank axis (the y axis where the crank axis is x)."""
    a = np.asarray(axis, dtype=float)
    for ref in (np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])):
        t = ref - np.dot(ref, a) * a
        if np.linalg.norm(t) > 0.1:
            return tuple(float(v) for v in t / np.linalg.norm(t))
    raise AssertionError("unreachable: x and y cannot both be along one unit axis")
