"""Inverse kinematics of a spatial machine, leg by leg in closed form, vectorized over poses.

A platform point r is at A = P + R r, R = Rz(rz) Ry(ry) Rx(rx).  Per leg:

- UPS: q = |A - B|; the leg's unit vector u = (A - B) / q.
- PUS: the universal joint at U = G + q e + o on a sphere |A - U| = l about A:
  q = e.w +/- sqrt(l^2 - |w - (e.w) e|^2), w = A - G - o; out of reach where the distance of A
  from the rail's line exceeds l, a serial singularity where it equals l (the rod normal to the
  rail: the slider then moves A along the rod's normal only, to first order).
- RUS: the crank's end at E = B + r (cos q c0 + sin q (a x c0)); |A - E| = l gives
  alpha cos q + beta sin q = gamma with w = A - B, alpha = r w.c0, beta = r w.(a x c0),
  gamma = (|w|^2 + r^2 - l^2) / 2: q = atan2(beta, alpha) +/- arccos(gamma / rho),
  rho = hypot(alpha, beta); out of reach where |gamma| > rho, serial singular at equality (the
  rod in the plane of the crank's axis and the crank: the drive has no moment arm).

The branch string has one character per leg with two modes ("+" the + sign above), in leg
order.  Every leg's universal joint is also a serial singularity where its first axis lies
along the leg (the leg then spins freely about its line), and where the description gives a
limit, a pose that bends the joint beyond it is out of reach.  Arrays keep the dtype of the
poses (long double near a singularity).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import UnreachablePoseError
from ..linalg6 import CHUNK
from ..precision import real_array
from .description import POSE_NAMES, SpatialMachine

UNIVERSAL_ALIGNED = 1e-6
"""sin of the angle between a leg and its universal joint's first axis below which the pose is
refused as a serial singularity (the leg's spin is then held by a stiffness that ~ sin^2 of it)."""


@dataclass(frozen=True)
class SpatialConfiguration:
    """One inverse-kinematics solution (one branch) of a spatial machine at n poses.

    Attributes
    ----------
    machine : SpatialMachine
    branch : str
    poses : (n, 6)            (x, y, z, rx, ry, rz), m and rad
    rotation : (n, 3, 3)      R = Rz Ry Rx of each pose
    q : (n, 6)                the actuated joints: m (P) or rad (R); NaN where out of reach
    points : dict             (n, 3) arrays: "P", every platform point by name, and per leg k
                              "leg{k}.base" (UPS: the universal joint; PUS: the rail origin;
                              RUS: the crank's centre on its axis), "leg{k}.slider" (PUS),
                              "leg{k}.joint" (the universal joint's centre)
    shortfall : (n, 6)        > 0: out of reach by that much (m, or rad beyond a joint limit);
                              0: a serial singularity; < 0: reached
    """

    machine: SpatialMachine
    branch: str
    poses: NDArray[np.float64]
    rotation: NDArray[np.float64]
    q: NDArray[np.float64]
    points: dict[str, NDArray[np.float64]]
    shortfall: NDArray[np.float64]
    why: NDArray[np.int_] | None = None

    @property
    def reachable(self) -> NDArray[np.bool_]:
        return np.all(self.shortfall < 0.0, axis=1)

    def take(self, index) -> "SpatialConfiguration":
        return SpatialConfiguration(self.machine, self.branch, self.poses[index], self.rotation[index], self.q[index],
                                    {k: v[index] for k, v in self.points.items()}, self.shortfall[index],
                                    None if self.why is None else self.why[index])

    def leg_vectors(self) -> NDArray[np.float64]:
        """(n, 6, 3): each leg's two-force member from its universal joint to its platform point."""
        m = self.machine
        return np.stack([self.points[leg.platform_point] - self.points[f"leg{k}.joint"]
                         for k, leg in enumerate(m.legs)], axis=1)


REACH, SINGULAR_LENGTH, SINGULAR_MODE, UNIVERSAL, LIMIT = range(5)
"""Why a leg is refused (``SpatialConfiguration.why``): out of reach, zero length (UPS), its
two modes meet (PUS rod normal to the rail, RUS rod in the crank's plane), universal joint along
the leg, universal joint beyond its limit."""


def rotation_matrices(angles: NDArray) -> NDArray:
    """(n, 3, 3) R = Rz(rz) Ry(ry) Rx(rx) of (n, 3) fixed-axis X-Y-Z angles (rad).

    >>> R = rotation_matrices(np.array([[0.0, 0.0, np.pi / 2]]))[0]
    >>> [round(float(v), 12) for v in R @ np.array([1.0, 0.0, 0.0])]
    [0.0, 1.0, 0.0]
    """
    return _rotation_entries(np.asarray(angles).T).transpose(2, 0, 1)


def _rotation_entries(angles: NDArray) -> NDArray:
    """(3, 3, n) entries of R = Rz Ry Rx from the angles (3, n): each entry a contiguous vector."""
    rx, ry, rz = angles
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    R = np.empty((3, 3, angles.shape[1]), dtype=angles.dtype)
    R[0, 0], R[0, 1], R[0, 2] = cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx
    R[1, 0], R[1, 1], R[1, 2] = sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx
    R[2, 0], R[2, 1], R[2, 2] = -sy, cy * sx, cy * cx
    return R


def as_spatial_poses(pose) -> NDArray:
    """Poses as an (n, 6) float array (long double kept); a ValueError for any other shape."""
    poses = np.atleast_2d(real_array(pose))
    if poses.ndim != 2 or poses.shape[1] != 6:
        raise ValueError(f"a pose array of a spatial machine must have shape (n, 6) of ({', '.join(POSE_NAMES)}), "
                         f"got {np.shape(pose)}")
    return poses


def platform_world_points(machine: SpatialMachine, poses: NDArray, R: NDArray) -> dict[str, NDArray]:
    """(n, 3) world position of every platform point (views of :func:`_platform_entries`)."""
    names, world = _platform_entries(machine, np.asarray(poses)[:, :3].T, np.moveaxis(R, 0, -1))
    return {name: world[:, p].T for p, name in enumerate(names)}


def _platform_entries(machine: SpatialMachine, P: NDArray, R: NDArray) -> tuple[list[str], NDArray]:
    """(names, (3, m, n)): component i of each platform point's world position P + R r, from
    P (3, n) and the entries of R (3, 3, n)."""
    names = list(machine.platform)
    r = np.array([machine.platform[name] for name in names], dtype=R.dtype)  # (m, 3)
    world = np.einsum("pj,ijn->ipn", r, R)
    world += P[:, None, :]
    return names, world


def _dot(a: NDArray, b: NDArray) -> NDArray:
    return np.einsum("...i,...i->...", a, b)


def _ups_legs(machine: SpatialMachine, world: NDArray, index: dict, legs: list[int], q: NDArray,
              shortfall: NDArray, why: NDArray) -> None:
    """The UPS legs ``legs`` together, on entries (in place; world (3, m, c) the platform points,
    q, shortfall, why (6, c)): q = |A - B|, a zero length refused; the universal joints' checks."""
    dtype = q.dtype
    member = world[:, [index[machine.legs[k].platform_point] for k in legs]]        # (3, j, c)
    member -= np.array([machine.legs[k].base for k in legs], dtype=dtype).T[:, :, None]
    length = np.sqrt(member[0] * member[0] + member[1] * member[1] + member[2] * member[2])
    q[legs] = length
    shortfall[legs] = np.where(length > 0, -length, 0.0)
    why[legs] = SINGULAR_LENGTH
    member /= length
    first = np.array([machine.legs[k].universal.axis for k in legs], dtype=dtype).T[:, :, None]
    cos = member[0] * first[0] + member[1] * first[1] + member[2] * first[2]
    sin = np.sqrt(np.maximum(1.0 - cos * cos, 0.0))
    for j, k in enumerate(legs):
        _refuse_universal(machine.legs[k], member[:, j].T, sin[j], shortfall[k], why[k])


def solve_spatial_legs(machine: SpatialMachine, pose, branch: str = "", strict: bool = True) -> SpatialConfiguration:
    """Inverse kinematics of ``machine`` at poses (6,) or (n, 6) on ``branch``.

    Raises UnreachablePoseError (naming the leg and why) for the first pose out of reach or at
    a serial singularity, unless ``strict`` is False (then NaN in ``q``).
    """
    if branch not in machine.branches:
        raise ValueError(f"unknown branch {branch!r} for this machine: use one of "
                         f"{', '.join(repr(b) for b in machine.branches)}")
    poses = as_spatial_poses(pose)
    dtype, real = poses.dtype, poses.dtype.type
    # entries: every array below is (or views) one with a contiguous vector over the poses per
    # component -- (n, 3) points, R (n, 3, 3), q, shortfall, why (n, 6) are transposed views
    columns = np.ascontiguousarray(poses.T)
    n, names = len(poses), list(machine.platform)
    R = np.empty((3, 3, n), dtype=dtype)
    world = np.empty((3, len(names), n), dtype=dtype)
    q_entries = np.empty((machine.n_legs, n), dtype=dtype)
    shortfall_entries = np.empty_like(q_entries)
    why_entries = np.full((machine.n_legs, n), REACH)
    ups = [k for k, leg in enumerate(machine.legs) if leg.type == "UPS"]
    index = {name: p for p, name in enumerate(names)}
    with np.errstate(invalid="ignore", divide="ignore"):
        for start in range(0, n, CHUNK):  # chunks: the temporaries stay in the cache
            part = slice(start, start + CHUNK)
            R[..., part] = _rotation_entries(columns[3:, part])
            world[..., part] = _platform_entries(machine, columns[:3, part], R[..., part])[1]
            if ups:
                _ups_legs(machine, world[..., part], index, ups, q_entries[:, part], shortfall_entries[:, part],
                          why_entries[:, part])
    points = {"P": columns[:3].T, **{name: world[:, p].T for p, name in enumerate(names)}}
    for k in ups:
        points[f"leg{k}.base"] = points[f"leg{k}.joint"] = np.broadcast_to(np.array(machine.legs[k].base,
                                                                                    dtype=dtype), (n, 3))
    q, shortfall, why = q_entries.T, shortfall_entries.T, why_entries.T
    signs = dict(zip(machine.mode_legs, branch))
    with np.errstate(invalid="ignore", divide="ignore"):
        for k, leg in enumerate(machine.legs):
            if leg.type == "UPS":
                continue
            A = points[leg.platform_point]
            B = np.array(leg.base, dtype=dtype)
            points[f"leg{k}.base"] = np.broadcast_to(B, (n, 3))
            sign = real(1.0 if signs.get(k, "+") == "+" else -1.0)
            if leg.type == "PUS":
                e, o = np.array(leg.rail, dtype=dtype), np.array(leg.offset, dtype=dtype)
                w = A - B - o
                along = w @ e
                across2 = np.maximum(_dot(w, w) - along * along, 0.0)
                l = real(leg.rod_length)
                q[:, k] = along + sign * np.sqrt(l * l - across2)
                shortfall[:, k] = np.sqrt(across2) - l
                why[:, k] = np.where(shortfall[:, k] > 0, REACH, SINGULAR_MODE)
                points[f"leg{k}.slider"] = B + q[:, k, None] * e
                joint = points[f"leg{k}.slider"] + o
                first = np.broadcast_to(np.array(leg.universal.axis, dtype=dtype), (n, 3))
            else:  # RUS
                a, c0 = np.array(leg.axis, dtype=dtype), np.array(leg.crank_zero, dtype=dtype)
                c1 = np.cross(a, c0)
                r, l = real(leg.crank_length), real(leg.rod_length)
                w = A - B
                alpha, beta = r * (w @ c0), r * (w @ c1)
                gamma = (_dot(w, w) + r * r - l * l) / 2
                rho = np.hypot(alpha, beta)
                q[:, k] = np.arctan2(beta, alpha) + sign * np.arccos(gamma / rho)
                shortfall[:, k] = (np.abs(gamma) - rho) / r
                why[:, k] = np.where(shortfall[:, k] > 0, REACH, SINGULAR_MODE)
                cq, sq = np.cos(q[:, k]), np.sin(q[:, k])
                crank = cq[:, None] * c0 + sq[:, None] * c1
                joint = B + r * crank
                first = _turned(np.array(leg.universal.axis, dtype=dtype), a, q[:, k])  # given at q = 0
            points[f"leg{k}.joint"] = joint
            _universal_checks(leg, A - joint, first, shortfall[:, k], why[:, k])
    q[~np.all(shortfall < 0, axis=1)] = np.nan
    config = SpatialConfiguration(machine, branch, poses, R.transpose(2, 0, 1), q, points, shortfall, why)
    if strict:
        raise_spatial_unreachable(config)
    return config


def _universal_checks(leg, member: NDArray, first: NDArray, shortfall: NDArray, why: NDArray) -> None:
    """Refuse (in place) the poses where the leg lies along its universal joint's first axis, or
    bends the joint beyond its limit."""
    length = np.sqrt(_dot(member, member))
    u = member / length[:, None]
    sin = np.sqrt(np.maximum(1.0 - _dot(u, first) ** 2, 0.0))
    _refuse_universal(leg, u, sin, shortfall, why)


def _refuse_universal(leg, u: NDArray, sin: NDArray, shortfall: NDArray, why: NDArray) -> None:
    """The refusals of _universal_checks from the leg's unit vector u (n, 3) and the sine of its
    angle from the joint's first axis (n,)."""
    aligned = (shortfall < 0) & (sin < UNIVERSAL_ALIGNED)
    if aligned.any():
        shortfall[aligned], why[aligned] = 0.0, UNIVERSAL
    if leg.universal.limit is not None:
        bend = np.arccos(np.clip(u @ np.asarray(leg.universal.normal, dtype=u.dtype), -1.0, 1.0))
        beyond = (shortfall < 0) & (bend > leg.universal.limit)
        shortfall[beyond], why[beyond] = (bend - leg.universal.limit)[beyond], LIMIT


def leg_label(machine: SpatialMachine, k: int) -> str:
    leg = machine.legs[k]
    return f"leg {k + 1} ({leg.name or leg.type})"


def spatial_reasons(config: SpatialConfiguration, rows=None) -> list[str]:
    """One line per pose naming the first leg out of reach or singular ("" where every leg reaches)."""
    shortfall = config.shortfall if rows is None else config.shortfall[rows]
    why = config.why if rows is None else config.why[rows]
    out = []
    for row, causes in zip(np.asarray(shortfall, dtype=float), why):
        bad = np.flatnonzero(row >= 0.0)
        if bad.size == 0:
            out.append("")
            continue
        k = int(bad[0])
        label, leg = leg_label(config.machine, k), config.machine.legs[k]
        cause = int(causes[k])
        if cause == REACH:
            unit = "" if leg.type == "PUS" else " (relative to the crank length)"
            out.append(f"unreachable: {label} is out of reach by {row[k]:.6g}{' m' if leg.type == 'PUS' else ''}{unit}")
        elif cause == LIMIT:
            out.append(f"unreachable: {label} bends its universal joint {np.degrees(row[k]):.6g} deg beyond its limit")
        else:
            what = {SINGULAR_LENGTH: "its length is zero",
                    UNIVERSAL: "its universal joint's first axis lies along the leg, which then spins freely",
                    SINGULAR_MODE: ("its rod is normal to its rail" if leg.type == "PUS"
                                    else "its rod lies in the plane of its crank and the crank's axis")}[cause]
            out.append(f"serial singularity: {label} ({what}), refused")
    return out


def spatial_pose_text(pose) -> str:
    """"pose x = .. m, y = .. m, z = .. m, rx = .. deg, ry = .. deg, rz = .. deg".

    >>> spatial_pose_text([0.1, 0.0, 0.5, 0.0, 0.0, np.radians(30.0)])
    'pose x = 0.1 m, y = 0 m, z = 0.5 m, rx = 0 deg, ry = 0 deg, rz = 30 deg'
    """
    x = [float(v) for v in pose]
    return ("pose " + ", ".join(f"{name} = {v:.6g} m" for name, v in zip("xyz", x[:3])) + ", "
            + ", ".join(f"{name} = {np.degrees(v):.6g} deg" for name, v in zip(("rx", "ry", "rz"), x[3:])))


def raise_spatial_unreachable(config: SpatialConfiguration) -> None:
    """Raise :class:`~analytic.errors.UnreachablePoseError` for the first pose with a leg out of
    reach or singular; nothing if every pose is reachable."""
    bad = np.argwhere(config.shortfall >= 0.0)
    if bad.size == 0:
        return
    index, leg = (int(v) for v in bad[0])
    where = spatial_pose_text(config.poses[index])
    if len(config.poses) > 1:
        where = f"pose #{index} ({where})"
    reason = spatial_reasons(config, slice(index, index + 1))[0]
    if reason.startswith("unreachable: "):
        message = f"unreachable {where}: {reason.removeprefix('unreachable: ')}"
    else:
        message = f"singular {where}: {reason}"
    raise UnreachablePoseError(message, chain=leg + 1, shortfall=float(config.shortfall[index, leg]))


def serial_margin(config: SpatialConfiguration) -> NDArray[np.float64]:
    """(n, 6) angle (rad, 0 to pi/2) of each leg from its nearest serial singularity: the
    smaller of its angle from its universal joint's first axis and, for PUS, the rod's angle
    from the rail's normal plane, for RUS the rod's angle from the plane of crank and axis."""
    machine, pts = config.machine, config.points
    out = np.empty((len(config.poses), machine.n_legs))
    members = config.leg_vectors().astype(float)
    u = members / np.linalg.norm(members, axis=2, keepdims=True)
    for k, leg in enumerate(machine.legs):
        if leg.type == "RUS":
            crank = (pts[f"leg{k}.joint"] - pts[f"leg{k}.base"]).astype(float)
            tangent = np.cross(np.asarray(leg.axis, dtype=float), crank / np.linalg.norm(crank, axis=1, keepdims=True))
            mode = np.arcsin(np.clip(np.abs(_dot(u[:, k], tangent)), 0.0, 1.0))
            first = _turned(np.asarray(leg.universal.axis, dtype=float), np.asarray(leg.axis, dtype=float),
                            config.q[:, k].astype(float))
        else:
            first = np.broadcast_to(np.asarray(leg.universal.axis, dtype=float), u[:, k].shape)
            mode = (np.arcsin(np.clip(np.abs(u[:, k] @ np.asarray(leg.rail, dtype=float)), 0.0, 1.0))
                    if leg.type == "PUS" else np.full(len(u), np.pi / 2))
        universal = np.arccos(np.clip(np.abs(_dot(u[:, k], first)), 0.0, 1.0))
        out[:, k] = np.minimum(mode, universal)
    return out


def _turned(v: NDArray, a: NDArray, q: NDArray) -> NDArray:
    """(n, 3): ``v`` turned by q (n,) about the unit axis ``a`` (Rodrigues)."""
    c, s = np.cos(q)[:, None], np.sin(q)[:, None]
    return c * (v - (v @ a) * a) + s * np.cross(a, v) + (v @ a) * a


__all__ = ["SpatialConfiguration", "UnreachablePoseError", "rotation_matrices", "serial_margin", "solve_spatial_legs",
           "spatial_pose_text", "spatial_reasons"]
