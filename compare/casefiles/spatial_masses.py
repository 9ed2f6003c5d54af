"""The ``masses`` block of a spatial machine's case (docs/dynamics.md, "Spatial machines"), SI.

::

    masses:
      platform: {m: 12.0, J: [0.20, 0.20, 0.35], com: [0, 0, -0.02]}   # J: [Jxx, Jyy, Jzz] or 3x3
      spindle: {m: 8.0, J: [0.03, 0.03, 0.01], at: [0, 0, -0.10]}      # at: [x, y, z] or a point name
      carriages: 2.5          # kg on each PUS slider
      bar_density: 7850.0     # kg/m^3 of the bars and rods
      crank_density: 7850.0   # kg/m^3 of the RUS cranks
      gravity: [0, 0, -9.81]  # m/s^2, the default

Each rigid body on the platform (the platform itself and the spindle) has its mass m, its
inertia tensor J about its own centre of mass in platform axes (symmetric, positive definite,
its principal moments obeying the triangle inequality of every real body; a point mass: J left
out) and its centre in the platform frame (``com`` of the platform, default P; ``at`` of the
spindle).  Parts left out are massless; nothing is assumed.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from analytic.spatial.inertia import rigid_body_mass

from compare.casefiles.block_parts import vector
from compare.casefiles.errors import CaseError
from compare.casefiles.masses import read_carriage
from compare.casefiles.schema import Section

SYMMETRY_TOLERANCE = 1e-9
"""Largest |J - J^T| accepted, relative to max |J| (rounding in a tensor copied from a CAD tool)."""


@dataclass(frozen=True)
class RigidBody:
    """A rigid body on the platform: ``m`` kg, ``J`` (3, 3) kg m^2 about its centre of mass in
    platform axes, ``at`` (3,) m its centre in the platform frame (P the origin)."""

    m: float
    J: NDArray[np.float64]
    at: NDArray[np.float64]

    def describe(self, at_key: str = "at") -> dict[str, Any]:
        return {"m": self.m, "J": [[float(v) for v in row] for row in self.J], at_key: [float(v) for v in self.at]}


@dataclass(frozen=True)
class SpatialMasses:
    """The ``masses`` block of a spatial case.  ``platform``, ``spindle``: :class:`RigidBody` or
    None; ``carriage``: kg on each PUS slider; densities kg/m^3; ``gravity`` (3,) m/s^2."""

    platform: RigidBody | None = None
    spindle: RigidBody | None = None
    carriage: float | None = None
    bar_density: float | None = None
    crank_density: float | None = None
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)

    @property
    def bodies(self) -> list[RigidBody]:
        """The rigid bodies on the platform (the platform, the spindle), those given."""
        return [b for b in (self.platform, self.spindle) if b is not None]

    def describe(self) -> dict[str, Any]:
        return {"platform": None if self.platform is None else self.platform.describe("com"),
                "spindle": None if self.spindle is None else self.spindle.describe(),
                "carriages": self.carriage, "bar_density": self.bar_density, "crank_density": self.crank_density,
                "gravity": list(self.gravity)}

    @property
    def rigid_mass(self) -> float:
        """kg of the rigid bodies on the platform."""
        return sum(b.m for b in self.bodies)

    @property
    def legs_massless(self) -> bool:
        return self.carriage is None and self.bar_density is None and self.crank_density is None


def inertia_tensor(value: Any, path: str) -> NDArray[np.float64]:
    """``[Jxx, Jyy, Jzz]`` (principal axes along the platform's) or a 3x3 tensor, kg m^2:
    symmetric to :data:`SYMMETRY_TOLERANCE`, positive definite, and a body's (each principal
    moment at most the sum of the other two); refused by ``path`` otherwise."""
    if isinstance(value, (list, tuple)) and len(value) == 3 and all(isinstance(r, (list, tuple)) for r in value):
        J = np.array([vector(row, f"{path}[{i}]", 3, "a row of three numbers (kg m^2)") for i, row in enumerate(value)])
    elif isinstance(value, (list, tuple)) and len(value) == 3:
        J = np.diag(vector(value, path, 3, "[Jxx, Jyy, Jzz] or a 3x3 tensor (kg m^2)"))
    else:
        raise CaseError(f"{path}: must be [Jxx, Jyy, Jzz] or a 3x3 tensor [[...], [...], [...]] in kg m^2", path)
    scale = float(np.abs(J).max())
    if np.abs(J - J.T).max() > SYMMETRY_TOLERANCE * scale:
        i, j = np.unravel_index(np.argmax(np.abs(J - J.T)), J.shape)
        raise CaseError(f"{path}: an inertia tensor is symmetric: [{i}][{j}] = {J[i, j]:g} but [{j}][{i}] = "
                        f"{J[j, i]:g}", path)
    J = 0.5 * (J + J.T)
    moments = np.linalg.eigvalsh(J)
    if not moments[0] > 1e-12 * scale:
        raise CaseError(f"{path}: an inertia tensor is positive definite; its principal moments are "
                        f"[{', '.join(f'{v:g}' for v in moments)}] kg m^2 (a point mass: leave J out)", path)
    if moments[2] > (moments[0] + moments[1]) * (1 + 1e-9):
        raise CaseError(f"{path}: no body has these principal moments [{', '.join(f'{v:g}' for v in moments)}] "
                        "kg m^2: the largest exceeds the sum of the other two (is J about the centre of mass, in kg "
                        "m^2?)", path)
    return J


def _body(section: Section, at_key: str, points: dict) -> RigidBody:
    m = section.number("m", positive=True)
    J = inertia_tensor(section.raw("J"), section.key_path("J")) if section.has("J") else np.zeros((3, 3))
    at = section.raw(at_key, [0.0, 0.0, 0.0])
    path = section.key_path(at_key)
    if isinstance(at, str):
        if at not in points:
            raise CaseError(f"{path}: unknown platform point {at!r} (the platform has "
                            f"{', '.join(sorted(points))})", path)
        at = list(points[at])
    section.close()
    return RigidBody(m, J, np.array(vector(at, path, 3, "a platform point's name or [x, y, z] in m (platform frame)")))


def parse_spatial_masses(section: Section, machine) -> SpatialMasses:
    """The ``masses`` block of a spatial case (an analytic.spatial.SpatialMachine ``machine``)."""
    values: dict[str, Any] = {}
    points = {"P": (0.0, 0.0, 0.0), **machine.platform}
    for key, at_key in (("platform", "com"), ("spindle", "at")):
        part = section.section(key, required=False)
        if part is not None:
            values[key] = _body(part, at_key, points)
    for key in ("carriages", "carriage"):
        if not section.has(key):
            continue
        if "carriage" in values:
            raise CaseError(f"{section.path}: give carriages or carriage, not both", section.path)
        if not any(leg.type == "PUS" for leg in machine.legs):
            raise CaseError(f"{section.key_path(key)}: the machine has no carriage to weigh (only PUS legs have one, "
                            "the slider on its rail)", section.key_path(key))
        values["carriage"] = read_carriage(section, key)
    for key, part, what in (("bar_density", "bar", "bars or rods (bar:)"),
                            ("crank_density", "crank", "cranks (crank:)")):
        if section.has(key):
            if not any(getattr(leg, part) is not None for leg in machine.legs):
                raise CaseError(f"{section.key_path(key)}: the machine has no {what} to weigh", section.key_path(key))
            values[key] = section.number(key, positive=True)
    if section.has("gravity"):
        path = section.key_path("gravity")
        values["gravity"] = vector(section.raw("gravity"), path, 3, "[g_x, g_y, g_z] in m/s^2")
    section.close()
    masses = SpatialMasses(**values)
    if not masses.bodies:
        raise CaseError(f"{section.path}: the machine's modes need the moving platform's mass: give "
                        f"{section.path}.platform {{m, J}} (and/or spindle)", section.path)
    _check_definite(masses, section.path)
    return masses


def _check_definite(masses: SpatialMasses, path: str) -> None:
    """The platform's 6x6 mass matrix must be positive definite (at one pose is at every pose:
    M(R) = B M(I) B^T, B = diag(R, R)); else some rotation of the platform has no inertia."""
    M = rigid_body_mass(masses.bodies, np.eye(3))
    if not np.linalg.eigvalsh(M)[0] > 1e-12 * np.abs(M).max():
        raise CaseError(f"{path}: the platform's mass matrix is singular: a rotation of it carries no inertia (point "
                        f"masses on one line); give {path}.platform.J", path)


__all__ = ["RigidBody", "SpatialMasses", "inertia_tensor", "parse_spatial_masses"]
