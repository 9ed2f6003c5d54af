"""Deltas: a platform that keeps its orientation, on three legs each an actuated joint and a
parallelogram -- a linear Delta / Orthoglide (P-Pa: a slider on a rail) or a rotary Delta
(R-Pa: a crank).  Pose keys x, y, z (m); rx = ry = rz = 0 held by the parallelograms.

Leg k: the parallelogram's proximal cross-bar has its midpoint M_k (P-Pa: M = G + q e + o on
the slider; R-Pa: the crank's end M = B + r (cos q c0 + sin q (a x c0))), its distal one the
platform point A_k = P + b_k; its two bars run from M_k -/+ h_k to A_k -/+ h_k (h_k: half the
cross-bar, ground axes, constant: an R-Pa's along its crank axis), length l_k: |A_k - M_k| = l_k
in closed form (:mod:`analytic.spatial.lower.legs`), branch "+" the larger root.

Wrenches at P: with the drives locked, a leg holds the platform by a pull along its bars u_k
(through the midpoint A_k: the parallelogram's stiffness centre for equal bars) -- its
actuation wrench -- and a couple about the normal n_k = (h_k x u_k) / |h_k x u_k| of its plane,
which does no work on the drive: its constraint wrench.  The three couples dependent (the
normals coplanar): a constraint singularity, the platform then turns.

The chains (:func:`delta_chains`): the drive spring, for an R-Pa the crank a beam link clamped in
the drive (local z = a), the parallelogram of :mod:`analytic.spatial.parallelograms` (bars with
spherical ends, rigid cross-bars) or, with ``bars`` None, a rigid one (its four free twists
only).  ``single_bars=True`` makes each parallelogram one bar of both bars' axial stiffness
between spherical joints at the cross-bars' midpoints: the leg then pulls only, and the
platform's rotations are free.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...parts import DescriptionError, Drive
from ..chains import Chain, DriveSpring, Joint, Link
from ..description import SpaceBar
from ..links import uniform_bar
from ..parallelograms import Parallelogram
from .common import Refusals, ThreeLegged, mark_singular
from .legs import crank_angle, line_wrench, slider_travel, unit, why_codes

POSE_KEYS = ("x", "y", "z")
KINDS = ("P-Pa", "R-Pa")
_UNIT = uniform_bar(1.0, 1.0, 1.0, 1.0, 1.0)


@dataclass(frozen=True)
class DeltaLeg:
    """One leg (module docstring).  ``base``: the rail's origin G (P-Pa) or the crank's centre
    B (R-Pa); ``rail`` e and ``offset`` o (P-Pa); ``axis`` a, ``crank_zero`` c0, ``crank_length``
    r (R-Pa); ``half_bar`` h, ``rod_length`` l; ``drive`` (linear N/m or rotary N m/rad),
    ``bars`` (two SpaceBars, their area laws enter) and ``crank`` (SpaceBar) -- None: rigid."""

    kind: str
    platform_point: tuple[float, float, float]
    half_bar: tuple[float, float, float]
    rod_length: float
    base: tuple[float, float, float]
    rail: tuple[float, float, float] | None = None
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] | None = None
    crank_zero: tuple[float, float, float] | None = None
    crank_length: float | None = None
    drive: Drive | None = None
    bars: tuple[SpaceBar, SpaceBar] | None = None
    crank: SpaceBar | None = None
    name: str = ""


@dataclass(frozen=True)
class DeltaMachine(ThreeLegged):
    """Three Delta legs; P = the platform frame's origin."""

    legs: tuple[DeltaLeg, ...]
    name: str = ""
    what = "Delta"

    def check(self) -> "DeltaMachine":
        """Refuse a machine no model can be built of, naming the key path; returns self."""
        self._check_count()
        for k, leg in enumerate(self.legs):
            where = f"legs[{k}]"
            if leg.kind not in KINDS:
                raise DescriptionError(f"{where}.type", f"unknown Delta leg {leg.kind!r}: use one of "
                                       f"{', '.join(KINDS)}")
            if not leg.rod_length > 0 or not np.linalg.norm(leg.half_bar) > 0:
                raise DescriptionError(f"{where}.parallelogram", "the rods' length and the cross-bar must be > 0")
            if leg.kind == "P-Pa" and not np.isclose(np.linalg.norm(leg.rail), 1.0):
                raise DescriptionError(f"{where}.rail", "must be a unit vector [dx, dy, dz]")
            if leg.kind == "R-Pa":
                a = np.asarray(leg.axis, dtype=float)
                if not (np.isclose(np.linalg.norm(a), 1.0) and abs(float(a @ leg.crank_zero)) < 1e-9):
                    raise DescriptionError(f"{where}.crank", "the axis and zero direction must be normal unit vectors")
                if np.linalg.norm(np.cross(a, leg.half_bar)) > 1e-9 * np.linalg.norm(leg.half_bar):
                    raise DescriptionError(f"{where}.half_bar", "an R-Pa's cross-bar turns with its crank: it must lie "
                                           "along the crank axis to stay parallel to the platform's")
                if not leg.crank_length > 0:
                    raise DescriptionError(f"{where}.crank.length", "must be > 0")
        return self


@dataclass(frozen=True)
class DeltaConfiguration(Refusals):
    """The Delta at n poses: ``poses`` (n, 6) (x, y, z, 0, 0, 0); ``q`` (n, 3) m or rad (NaN
    where refused); ``points`` (n, 3): "P", "leg{k}.platform" (A_k), "leg{k}.proximal" (M_k),
    "leg{k}.base"; ``shortfall``, ``why``, margins as :class:`~.prs.PRSConfiguration`."""

    machine: DeltaMachine
    branch: str
    poses: NDArray
    q: NDArray
    points: dict
    shortfall: NDArray
    why: NDArray
    constraint_margin: NDArray
    parallel_margin: NDArray


def solve_delta(machine: DeltaMachine, position: ArrayLike, branch: str = "+++") -> DeltaConfiguration:
    """Inverse kinematics of ``machine`` at (x, y, z) (3,) or (n, 3), m; refused poses marked in
    ``why`` (REACH, SERIAL per leg; CONSTRAINT, PARALLEL for the pose), never raised."""
    P = np.atleast_2d(np.asarray(position, dtype=float))
    if P.ndim != 2 or P.shape[1] != 3:
        raise ValueError(f"a Delta pose is (x, y, z): shape (n, 3), got {np.shape(position)}")
    if len(branch) != 3 or set(branch) - set("+-"):
        raise ValueError(f"a Delta branch is three '+' or '-' characters (one per leg), got {branch!r}")
    n = len(P)
    points, q, shortfall, why = {"P": P}, np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3), dtype=int)
    for k, leg in enumerate(machine.legs):
        B, sign = np.asarray(leg.base, dtype=float), 1.0 if branch[k] == "+" else -1.0
        A = P + np.asarray(leg.platform_point, dtype=float)
        if leg.kind == "P-Pa":
            e, o = np.asarray(leg.rail, dtype=float), np.asarray(leg.offset, dtype=float)
            q[:, k], shortfall[:, k] = slider_travel(A - B - o, e, leg.rod_length, sign)
            M = B + o + q[:, k, None] * e
        else:
            q[:, k], shortfall[:, k], end = crank_angle(A - B, np.asarray(leg.axis, dtype=float),
                                                        np.asarray(leg.crank_zero, dtype=float), leg.crank_length,
                                                        leg.rod_length, sign)
            M = B + end
        why[:, k] = why_codes(shortfall[:, k], leg.rod_length)
        points[f"leg{k}.platform"], points[f"leg{k}.proximal"] = A, M
        points[f"leg{k}.base"] = np.broadcast_to(B, (n, 3))
    poses = np.concatenate([P, np.zeros((n, 3))], axis=1)
    config = DeltaConfiguration(machine, branch, poses, q, points, shortfall, why, np.zeros(n), np.zeros(n))
    cm, pm = mark_singular(why, *delta_wrenches(config), machine.size)
    q[~np.all(why == 0, axis=1)] = np.nan
    return DeltaConfiguration(machine, branch, poses, q, points, shortfall, why, cm, pm)


def delta_wrenches(config: DeltaConfiguration) -> tuple[NDArray, NDArray]:
    """(W_a (n, 6, 3), W_c (n, 6, 3)) at P: each leg's unit pull along its bars through A_k and
    its unit couple about its parallelogram's normal n_k."""
    P, Wa, Wc = config.points["P"], [], []
    for k, leg in enumerate(config.machine.legs):
        A = config.points[f"leg{k}.platform"]
        u = unit(A - config.points[f"leg{k}.proximal"])
        Wa.append(line_wrench(u, A, P))
        normal = unit(np.cross(np.broadcast_to(np.asarray(leg.half_bar, dtype=float), u.shape), u))
        Wc.append(np.concatenate([np.zeros_like(normal), normal], axis=1))
    return np.stack(Wa, axis=2), np.stack(Wc, axis=2)


@dataclass(frozen=True)
class RigidParallelogram:
    """A parallelogram of rigid bars: no compliance, the four free twists of
    :class:`~analytic.spatial.parallelograms.Parallelogram` (which do not depend on the bars)."""

    first: ArrayLike
    second: ArrayLike
    rod: ArrayLike

    def compliance(self, at: NDArray) -> NDArray:
        return np.zeros((len(at), 6, 6))

    def twists(self, at: NDArray) -> NDArray:
        return Parallelogram((_UNIT, _UNIT), self.first, self.second, self.rod).twists(at)


def delta_chains(config: DeltaConfiguration, single_bars: bool = False) -> list[Chain]:
    """Every leg as a :class:`~analytic.spatial.chains.Chain` at the poses, end A_k (module
    docstring); ``single_bars``: each parallelogram one bar of both bars' axial stiffness
    between spherical joints (equal bars only)."""
    out = []
    for k, leg in enumerate(config.machine.legs):
        A, M = config.points[f"leg{k}.platform"], config.points[f"leg{k}.proximal"]
        h = np.asarray(leg.half_bar, dtype=float)
        parts, joints = [], ()
        if leg.drive is not None:
            parts.append(DriveSpring(leg.drive, leg.rail) if leg.kind == "P-Pa"
                         else DriveSpring(leg.drive, leg.axis, config.points[f"leg{k}.base"]))
        if leg.kind == "R-Pa" and leg.crank is not None:
            parts.append(Link(leg.crank, config.points[f"leg{k}.base"], M, leg.axis))
        if single_bars:
            if leg.bars is None or leg.bars[0] != leg.bars[1]:
                raise ValueError(f"leg {k + 1}: single bars replace a parallelogram of two equal bars")
            parts.append(Link(replace(leg.bars[0], count=2 * leg.bars[0].count), M, A, h))
            joints = (Joint("S", M), Joint("S", A))
        elif leg.bars is None:
            parts.append(RigidParallelogram(M - h, M + h, A - M))
        else:
            parts.append(Parallelogram(tuple(leg.bars), M - h, M + h, A - M))
        out.append(Chain(tuple(parts), joints, end=A, name=leg.name or f"leg {k + 1}"))
    return out
