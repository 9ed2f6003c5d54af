"""Inverse kinematics of a planar machine, leg by leg in closed form, vectorized over poses.

For a pose (y, z, phi) every platform point is P + R(phi) r.  Then, per leg (``w`` the platform
point's position relative to the leg's base or rail origin):

- RPR: the leg length rho = |A - B|; q = rho.
- PRR: the slider at G + q d + o with |A - (G + q d + o)| = l: q = d.w' +/- sqrt(l^2 - (d x w')^2),
  w' = A - G - o; out of reach where |d x w'| > l, a serial singularity where it equals l (the
  bar normal to the rail).
- RRR: the elbow on both circles |E - B| = l1, |A - E| = l2: E = B + a e +/- h e_perp with
  D = |A - B|, a = (l1^2 - l2^2 + D^2) / (2 D), h = sqrt(l1^2 - a^2), e = (A - B) / D; q the
  crank angle; out of reach where D > l1 + l2 or D < |l1 - l2|, serial singular at equality.
- PPR: A = G + q d1 + s d2: q = ((A - G) x d2) / (d1 x d2) -- always reachable on endless rails.

The branch string has one character per leg with two modes ("+" the + sign above), in leg
order.  Arrays keep the dtype of the poses (long double near a singularity).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..precision import real_array
from ..reach import pose_text, raise_unreachable  # noqa: F401 (pose_text: the module's name)
from .description import PlanarMachine


@dataclass(frozen=True)
class PlanarConfiguration:
    """One inverse-kinematics solution (one branch) of a machine at n poses.

    Attributes
    ----------
    machine : PlanarMachine
    branch : str
    poses : (n, 3)            (y, z, phi), m, m, rad
    q : (n, n_legs)           the actuated joints: m (P) or rad (R); NaN where out of reach
    points : dict             (n, 2) arrays: "P", every platform point by name, and per leg k
                              "leg{k}.base" (the ground revolute or the rail origin),
                              "leg{k}.slider", "leg{k}.joint" (PRR: the first revolute; RRR: the
                              elbow; PPR: the carriage at the platform point)
    shortfall : (n, n_legs)   > 0: out of reach by that much (m); 0: serial singularity
    """

    machine: PlanarMachine
    branch: str
    poses: NDArray[np.float64]
    q: NDArray[np.float64]
    points: dict[str, NDArray[np.float64]]
    shortfall: NDArray[np.float64]

    @property
    def reachable(self) -> NDArray[np.bool_]:
        return np.all(self.shortfall < 0.0, axis=1)

    def take(self, index) -> "PlanarConfiguration":
        return PlanarConfiguration(self.machine, self.branch, self.poses[index], self.q[index],
                                   {k: v[index] for k, v in self.points.items()}, self.shortfall[index])


def _cross(a: NDArray, b: NDArray) -> NDArray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def platform_world_points(machine: PlanarMachine, poses: NDArray) -> dict[str, NDArray]:
    """(n, 2) world position of every platform point."""
    y, z, phi = poses[:, 0], poses[:, 1], poses[:, 2]
    c, s = np.cos(phi), np.sin(phi)
    out = {}
    for name, (ry, rz) in machine.platform.items():
        real = poses.dtype.type
        ry, rz = real(ry), real(rz)
        out[name] = np.stack([y + c * ry - s * rz, z + s * ry + c * rz], axis=1)
    return out


def solve_legs(machine: PlanarMachine, pose, branch: str = "", strict: bool = True) -> PlanarConfiguration:
    """Inverse kinematics of ``machine`` at poses (3,) or (n, 3) on ``branch``.

    Raises UnreachablePoseError (naming the leg and by how much) for the first pose out of
    reach or at a serial singularity, unless ``strict`` is False (then NaN in ``q``).  A point
    platform (``machine.n_dof == 2``) takes poses (n, 2) of (y, z) too; its configuration keeps
    (n, 3) with phi = 0 (a point has no orientation: phi moves none of its points).
    """
    if branch not in machine.branches:
        raise ValueError(f"unknown branch {branch!r} for this machine: use one of "
                         f"{', '.join(repr(b) for b in machine.branches)}")
    poses = np.atleast_2d(real_array(pose))
    if machine.n_dof == 2 and poses.ndim == 2 and poses.shape[1] == 2:  # a point platform: phi moves nothing
        poses = np.column_stack([poses, np.zeros(len(poses), dtype=poses.dtype)])
    if poses.ndim != 2 or poses.shape[1] != 3:
        raise ValueError(f"a pose array must have shape (n, 3) of (y, z, phi) (a point platform: (n, 2) of (y, z)), "
                         f"got {np.shape(pose)}")
    real = poses.dtype.type
    points = platform_world_points(machine, poses)
    n = len(poses)
    q = np.empty((n, machine.n_legs), dtype=poses.dtype)
    shortfall = np.empty_like(q)
    signs = dict(zip(machine.mode_legs, branch))
    with np.errstate(invalid="ignore", divide="ignore"):
        for k, leg in enumerate(machine.legs):
            A = points[leg.platform_point]
            G = np.array(leg.base, dtype=poses.dtype)
            points[f"leg{k}.base"] = np.broadcast_to(G, (n, 2))
            sign = real(1.0 if signs.get(k, "+") == "+" else -1.0)
            if leg.type == "RPR":
                rho = np.hypot(*(A - G).T)
                q[:, k], shortfall[:, k] = rho, np.where(rho > 0, -rho, 0.0)
                points[f"leg{k}.joint"] = A
            elif leg.type == "PRR":
                d, o = np.array(leg.rail, dtype=poses.dtype), np.array(leg.offset, dtype=poses.dtype)
                w = A - G - o
                across = _cross(d, w)
                l = real(leg.bar_length)
                q[:, k] = w @ d + sign * np.sqrt(l * l - across * across)
                shortfall[:, k] = np.abs(across) - l
                points[f"leg{k}.slider"] = G + q[:, k, None] * d
                points[f"leg{k}.joint"] = points[f"leg{k}.slider"] + o
            elif leg.type == "RRR":
                l1, l2 = real(leg.crank_length), real(leg.bar_length)
                v = A - G
                D = np.hypot(v[:, 0], v[:, 1])
                e = v / D[:, None]
                a = (l1 * l1 - l2 * l2 + D * D) / (2 * D)
                h = np.sqrt(l1 * l1 - a * a)
                E = G + a[:, None] * e + (sign * h)[:, None] * np.stack([-e[:, 1], e[:, 0]], axis=1)
                q[:, k] = np.arctan2(E[:, 1] - G[1], E[:, 0] - G[0])
                shortfall[:, k] = np.maximum(D - (l1 + l2), np.abs(l1 - l2) - D)
                points[f"leg{k}.joint"] = E
            else:  # PPR
                d1, d2 = np.array(leg.rail, dtype=poses.dtype), np.array(leg.slide, dtype=poses.dtype)
                q[:, k] = _cross(A - G, d2) / _cross(d1, d2)
                shortfall[:, k] = -1.0
                points[f"leg{k}.slider"] = G + q[:, k, None] * d1
                points[f"leg{k}.joint"] = A
    q[~np.all(shortfall < 0, axis=1)] = np.nan
    if strict:
        raise_unreachable(poses, shortfall, lambda rows: unreachable_reasons(machine, rows), machine.n_dof)
    return PlanarConfiguration(machine, branch, poses, q, points, shortfall)


def unreachable_reasons(machine: PlanarMachine, shortfall: NDArray) -> list[str]:
    """One line per pose naming the first leg out of reach ("" where every leg reaches)."""
    out = []
    for row in np.asarray(shortfall, dtype=float):
        bad = np.flatnonzero(row >= 0.0)
        if bad.size == 0:
            out.append("")
            continue
        k = int(bad[0])
        leg = machine.legs[k]
        label = f"leg {k + 1} ({leg.name or leg.type})"
        if row[k] == 0.0:
            what = {"RPR": "its length is zero", "PRR": "its bar is normal to its rail",
                    "RRR": "its crank and bar are aligned"}.get(leg.type, "at a limit")
            out.append(f"serial singularity: {label} ({what}), refused")
        else:
            out.append(f"unreachable: {label} is out of reach by {row[k]:.6g} m")
    return out


def serial_margin(config: PlanarConfiguration) -> NDArray[np.float64]:
    """(n, n_legs) angle (rad, 0 to pi/2) of each leg from its serial singularity; NaN for the
    legs that have none within reach (RPR: its length only reaches zero at its base; PPR).

    - PRR: the angle between the bar and the rail's normal (singular with the bar normal to the
      rail: the slider then moves the platform point along the bar's normal only, to first order).
    - RRR: the angle between the crank and the bar's line (singular aligned or folded).
    """
    machine, pts = config.machine, config.points
    out = np.full((len(config.poses), machine.n_legs), np.nan)
    for k, leg in enumerate(machine.legs):
        if leg.type not in ("PRR", "RRR"):
            continue
        bar = pts[leg.platform_point] - pts[f"leg{k}.joint"]
        if leg.type == "PRR":
            other = np.broadcast_to(np.array([-leg.rail[1], leg.rail[0]]), bar.shape)
        else:
            other = pts[f"leg{k}.joint"] - pts[f"leg{k}.base"]
        cos = np.abs(np.sum(bar * other, axis=1)) / (np.hypot(*bar.T) * np.hypot(*other.T))
        out[:, k] = np.arccos(np.clip(cos.astype(float), 0.0, 1.0))
    return out
