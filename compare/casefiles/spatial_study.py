"""A spatial machine's trajectory and workspace keys -> poses (n, 6) (x, y, z, rx, ry, rz), m
and rad, R = Rz(rz) Ry(ry) Rx(rx).

Trajectories (``trajectory:``, exactly one shape): ``line {start: [x, y, z], end: [x, y, z],
points}``, ``circle {centre: [x, y, z], radius, normal: [nx, ny, nz] (default [0, 0, 1]),
start_deg, points}``, ``helix {centre, radius, normal, pitch (m per turn, along the normal; < 0
against it), turns, start_deg, points}`` at the orientation of the trajectory's ``rx_deg, ry_deg,
rz_deg`` (or rx, ry, rz in rad; each 0 where absent); ``poses`` and ``csv`` carry their own.
A circle's and a helix's in-plane axes: u, the ground axis least aligned with the normal n (x,
then y, then z on a tie) projected on the plane; v = n x u; the point at angle t is
centre + radius (cos t u + sin t v) (+ pitch t / 360 deg n on a helix).

Maps (``workspace:``): each of x, y, z (m) and rx_deg, ry_deg, rz_deg (deg; rx, ry, rz in rad)
a number or a range ``{start, stop, points}``; the translations are required, the angles 0 where
absent.  Exactly two of the six are ranges (a slice of the pose space), or x, y and z (a 3D grid
of positions at one orientation).  The grid is flattened with its last axis varying fastest.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import POSE_NAMES
from compare.casefiles.block_parts import direction, vector
from compare.casefiles.errors import CaseError
from compare.casefiles.limits import Limits
from compare.casefiles.schema import Section
from compare.casefiles.study_values import ANGLE_MAX_DEG, angle, either_angle, grid_axis, length, within

SHAPES = ("line", "circle", "helix", "poses", "csv")
"""The trajectory shapes of a spatial machine (exactly one per trajectory)."""
ORIENTATION_KEYS = ("rx", "ry", "rz", "rx_deg", "ry_deg", "rz_deg")
PLANAR_KEYS = ("phi", "phi_deg")
PLANAR_WHY = ("a spatial machine's orientation is rx, ry, rz (fixed-axis X-Y-Z angles, R = Rz Ry Rx): give rx_deg, "
              "ry_deg, rz_deg (or rx, ry, rz in rad)")


@dataclass(frozen=True)
class Path3:
    """The poses of a parametric trajectory: poses (n, 6), parameter (n,), its label, a line
    saying what they are."""

    poses: NDArray[np.float64]
    parameter: NDArray[np.float64]
    label: str
    text: str


def refuse_planar(section: Section) -> None:
    """Refuse phi / phi_deg in a spatial section, by key path."""
    for key in PLANAR_KEYS:
        if key in section.data:
            raise CaseError(f"{section.key_path(key)}: {PLANAR_WHY}", section.key_path(key), at_key=True)


def orientation(section: Section) -> NDArray[np.float64]:
    """(3,) rx, ry, rz (rad) of a section's rx_deg ... keys (rx ... in rad), each 0 where absent."""
    return np.array([either_angle(section, name, 0.0) for name in POSE_NAMES[6][3:]])


def _point3(section: Section, key: str, reach: float) -> NDArray[np.float64]:
    path = section.key_path(key)
    xyz = vector(section.raw(key), path, 3)
    return np.array([length(v, reach, f"{path}[{i}]") for i, v in enumerate(xyz)])


def plane_axes(normal: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(u, v), unit vectors spanning the plane normal to the unit vector ``normal`` (3,): u the
    ground axis least aligned with it (x, then y, then z on a tie) projected on the plane,
    v = normal x u.

    >>> [a.tolist() for a in plane_axes(np.array([0.0, 0.0, 1.0]))]
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    """
    axis = np.eye(3)[int(np.argmin(np.abs(normal)))]
    u = axis - (axis @ normal) * normal
    u /= np.linalg.norm(u)
    return u, np.cross(normal, u)


def _count(spec: Section, shape: str, limits: Limits) -> int:
    n = spec.number("points", positive=True, integer=True)
    if n < 2:
        raise CaseError(f"{spec.key_path('points')}: a {shape} needs at least 2 points, got {n}",
                        spec.key_path("points"))
    limits.refuse("points", n, f"the number of {shape} points", spec.key_path("points"))
    return int(n)


def helix_positions(centre, radius: float, normal, pitch: float, angles_deg, start_deg: float = 0.0):
    """(n, 3) points at ``angles_deg`` (n,) on the helix about the unit ``normal`` through
    ``centre`` (3,): centre + radius (cos t u + sin t v) + pitch (t - start_deg) / 360 normal,
    m (pitch 0: a circle); u, v from :func:`plane_axes`."""
    u, v = plane_axes(np.asarray(normal, dtype=float))
    t = np.radians(np.asarray(angles_deg, dtype=float))
    rise = pitch * (np.asarray(angles_deg, dtype=float) - start_deg) / 360.0
    return (np.asarray(centre, dtype=float) + radius * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
            + rise[:, None] * np.asarray(normal, dtype=float))


def parametric(traj: Section, shape: str, limits: Limits, reach: float) -> Path3:
    """The poses of a line, circle or helix at the trajectory's orientation."""
    rot = orientation(traj)
    spec = traj.section(shape)
    n = _count(spec, shape, limits)
    if shape == "line":
        a, b = _point3(spec, "start", reach), _point3(spec, "end", reach)
        t = np.arange(n) / (n - 1)
        xyz = a + t[:, None] * (b - a)
        parameter, label = t * np.linalg.norm(b - a), "distance along the line (m)"
        text = f"line from ({', '.join(f'{v:g}' for v in a)}) to ({', '.join(f'{v:g}' for v in b)}) m, {n} points"
    else:
        centre = _point3(spec, "centre", reach)
        radius = length(spec.number("radius", positive=True), reach, spec.key_path("radius"))
        normal = np.array(direction(spec.raw("normal", [0.0, 0.0, 1.0]), spec.key_path("normal"), 3))
        start = float(np.degrees(angle(spec, "start_deg", 0.0)))
        if shape == "circle":
            angles, pitch = start + 360.0 * np.arange(n) / n, 0.0
            label, what = "angle on the circle (deg)", "circle"
        else:
            pitch = spec.number("pitch")
            if pitch == 0:
                raise CaseError(f"{spec.key_path('pitch')}: a helix of pitch 0 is a circle: give the rise per turn "
                                "(m, along the normal; < 0 against it), or a circle", spec.key_path("pitch"))
            turns = spec.number("turns", positive=True)
            angles = start + 360.0 * turns * np.arange(n) / (n - 1)
            length(pitch * turns, reach, spec.key_path("pitch"))
            label, what = "angle along the helix (deg)", f"helix of pitch {pitch:g} m over {turns:g} turns"
        xyz = helix_positions(centre, radius, normal, pitch, angles, start)
        parameter = angles
        text = (f"{what}, centre ({', '.join(f'{v:g}' for v in centre)}) m, radius {radius:g} m, normal "
                f"({', '.join(f'{v:.3g}' for v in normal)}), {n} points")
    spec.close()
    poses = np.column_stack([xyz, np.tile(rot, (n, 1))])
    if not np.all(np.isfinite(poses)):
        raise CaseError(f"{spec.path}: the {shape} leaves the range of double precision", spec.path)
    text += ", " + ", ".join(f"{k} = {np.degrees(v):g} deg" for k, v in zip(POSE_NAMES[6][3:], rot))
    return Path3(poses, parameter, label, text)


def refuse_orientation(traj: Section, shape: str) -> None:
    """Listed or CSV poses carry their own orientation: a trajectory-level angle is refused."""
    for key in ORIENTATION_KEYS:
        if key in traj.data:
            raise CaseError(f"{traj.key_path(key)}: the {shape} carry their own orientation (each pose's rx_deg, "
                            "ry_deg, rz_deg); a trajectory-level angle fixes that of a line, circle or helix",
                            traj.key_path(key), at_key=True)


@dataclass(frozen=True)
class Grid:
    """A map's poses (n, 6), its axes (SI: m, rad) and their names (x, y, z, rx, ry, rz), the
    fixed coordinates (name -> value, SI), and a line saying what it is."""

    poses: NDArray[np.float64]
    axes: tuple[NDArray[np.float64], ...]
    names: tuple[str, ...]
    fixed: dict[str, float]
    text: str


def _range(ws: Section, key: str, reach: float) -> NDArray[np.float64]:
    """The axis of a range ``{start, stop, points}``: m for x, y, z; rad for an angle (its ends
    given in deg for an ``*_deg`` key: the axis is made in deg, then converted)."""
    axis = ws.section(key)
    if key in ORIENTATION_KEYS:  # ten turns at most, as every angle key
        deg = key.endswith("_deg")
        bound = ANGLE_MAX_DEG if deg else float(np.radians(ANGLE_MAX_DEG))
        start, stop = (within(axis.number(k), bound, axis.key_path(k), "deg" if deg else "rad",
                              "ten turns: an angle beyond is a unit mistake") for k in ("start", "stop"))
    else:
        start, stop = (length(axis.number(k), reach, axis.key_path(k)) for k in ("start", "stop"))
    n = axis.number("points", positive=True, integer=True)
    axis.close()
    if n < 2 or not stop > start:
        raise CaseError(f"{axis.path}: needs stop > start and points >= 2, got {start!r}..{stop!r} with {n}", axis.path)
    values = grid_axis(start, stop, int(n))
    return np.radians(values) if key.endswith("_deg") else values


def grid(ws: Section, limits: Limits, reach: float) -> Grid:
    """The spatial ``workspace`` keys -> :class:`Grid` (module docstring)."""
    refuse_planar(ws)
    values: dict[str, float | NDArray[np.float64]] = {}
    keys: dict[str, str] = {}
    for name in POSE_NAMES[6]:
        key = name
        if name in ("rx", "ry", "rz"):
            if ws.has(name) and ws.has(f"{name}_deg"):
                raise CaseError(f"{ws.path}: give {name} (rad) or {name}_deg, not both", ws.key_path(name))
            key = f"{name}_deg" if ws.has(f"{name}_deg") else name
            if not ws.has(key):
                values[name], keys[name] = 0.0, key
                continue
        keys[name] = key
        if isinstance(ws.raw(key), dict):
            values[name] = _range(ws, key, reach)
        elif name in ("rx", "ry", "rz"):
            values[name] = angle(ws, key)
        else:
            values[name] = length(ws.number(key), reach, ws.key_path(key))
    ranges = [name for name in POSE_NAMES[6] if isinstance(values[name], np.ndarray)]
    if len(ranges) == 3 and ranges != ["x", "y", "z"]:
        odd = next(name for name in ranges if name in ("rx", "ry", "rz"))
        raise CaseError(f"{ws.key_path(keys[odd])}: a map of three ranges is a 3D grid of positions x, y, z at one "
                        "orientation; a slice of the pose space has two ranges (the others fixed)",
                        ws.key_path(keys[odd]))
    if len(ranges) not in (2, 3):
        found = ", ".join(keys[n] for n in ranges) or "none"
        raise CaseError(f"{ws.path}: give two of x, y, z, rx_deg, ry_deg, rz_deg as ranges {{start, stop, points}} (a "
                        f"slice of the pose space, the others numbers) or x, y and z (a 3D grid at one orientation); "
                        f"found {len(ranges)} ranges ({found})", ws.path)
    axes = tuple(values[name] for name in ranges)
    count = int(np.prod([len(a) for a in axes]))
    limits.refuse("points", count, f"the grid's {' x '.join(f'{len(a):,}' for a in axes)} points", ws.path)
    mesh = np.meshgrid(*axes, indexing="ij")
    poses = np.empty((count, 6))
    fixed = {}
    for k, name in enumerate(POSE_NAMES[6]):
        if name in ranges:
            poses[:, k] = mesh[ranges.index(name)].ravel()
        else:
            poses[:, k] = fixed[name] = float(values[name])
    return Grid(poses, axes, tuple(ranges), fixed, _grid_text(axes, tuple(ranges), fixed))


def _shown(name: str, value: float) -> str:
    return f"{np.degrees(value):g} deg" if name.startswith("r") else f"{value:g} m"


def _grid_text(axes, names, fixed) -> str:
    kind = "3D grid" if len(names) == 3 else "slice"
    spans = ", ".join(f"{n} {_shown(n, a[0]).split()[0]}..{_shown(n, a[-1])} ({len(a)})" for n, a in zip(names, axes))
    return f"{kind} {spans}; " + ", ".join(f"{n} = {_shown(n, v)}" for n, v in fixed.items())
