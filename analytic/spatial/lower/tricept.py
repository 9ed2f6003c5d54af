"""The Tricept: a platform on three actuated UPS legs and a passive central leg -- a universal
joint at the ground point O, a passive prismatic (a telescoping tube), the tube rigidly fixed to
the platform -- that leaves the platform three DOF.

Convention (this module's): the platform frame's origin is the tool point P, on the tube's
axis, which is the platform's z axis (the tube runs from P up to O).  The universal joint's
first axis is the ground x axis, its second the platform's y axis, so the platform turns by
R = Rx(t1) Ry(t2) and the tube points from O to P along w = -R e_z.  The independent
coordinates are P's position (x, y, z) (m); with d = P - O, L = |d|, w = d / L:

    t2 = asin(-w_x),   t1 = atan2(w_y, -w_z)   (w = (-sin t2, sin t1 cos t2, -cos t1 cos t2)),

in closed form, and the pose (x, y, z, rx, ry, rz) follows from R (fixed-axis X-Y-Z angles,
R = Rz Ry Rx: rz is the parasitic torsion of the universal joint).  The UPS legs then by the
inverse kinematics of :mod:`analytic.spatial.kinematics` (q_k = |A_k - U_k|, their universal
joints checked), their chains by :func:`analytic.spatial.leg_chains.leg_chain`.

The central leg as a chain: the universal joint at O (axes x and R e_y), the passive prismatic
along w, the tube a beam link from O (clamped in the joint's second body, local z along x) to
its attachment C = P - ``tube_end`` w on the platform.  Its constraint wrenches -- what it
carries, all its joints free -- are the forces through O normal to w and the couple about the
normal x x R e_y to both joint axes (the tube's axis where t2 = 0: its torsion); the UPS legs'
actuation wrenches are their line forces.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...parts import DescriptionError
from ..chains import Chain, Joint, Link
from ..description import SpaceBar, SpatialLeg, SpatialMachine
from ..kinematics import SpatialConfiguration, solve_spatial_legs, spatial_reasons
from ..leg_chains import leg_chain
from .legs import line_wrench, smallest_singular_ratio, unit

POSE_KEYS = ("x", "y", "z")
FIRST_AXIS = np.array([1.0, 0.0, 0.0])


@dataclass(frozen=True)
class TriceptMachine:
    """Three UPS legs (:class:`~analytic.spatial.SpatialLeg`, type "UPS"), the named
    ``platform`` points (P = (0, 0, 0), platform frame), the central joint ``centre`` O (ground,
    m), the ``tube`` (SpaceBar from O, xi = 0, to C; None: rigid) and ``tube_end`` (m: C's
    distance above P on the axis)."""

    legs: tuple[SpatialLeg, ...]
    platform: dict = field(default_factory=dict)
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tube: SpaceBar | None = None
    tube_end: float = 0.0
    name: str = ""

    @property
    def legs_machine(self) -> SpatialMachine:
        """The three UPS legs as a :class:`~analytic.spatial.SpatialMachine` (not checked: it has
        three legs), for their inverse kinematics and chains."""
        return SpatialMachine(tuple(self.legs), dict(self.platform), name=self.name)

    @property
    def size(self) -> float:
        pts = np.array(list(self.platform.values()), dtype=float)
        return float(np.max(np.linalg.norm(pts, axis=1))) or 1.0

    def check(self) -> "TriceptMachine":
        if len(self.legs) != 3 or any(leg.type != "UPS" for leg in self.legs):
            raise DescriptionError("legs", "a Tricept has three UPS legs (and its central passive leg)")
        if "P" not in self.platform or any(self.platform["P"]):
            raise DescriptionError("platform.points.P", "the tool point P must be the platform frame's origin "
                                   "[0, 0, 0]")
        if not self.tube_end >= 0:
            raise DescriptionError("central.tube_end", "must be >= 0 (C above P on the tube's axis)")
        return self


@dataclass(frozen=True)
class TriceptConfiguration:
    """The Tricept at n poses: ``legs`` the UPS legs' :class:`~analytic.spatial.SpatialConfiguration`
    (its ``poses`` (n, 6) the full poses, ``q`` (n, 3) m); ``angles`` (n, 2) t1, t2 (rad) and
    ``tube`` (n,) L = |P - O| (m); ``constraint_margin``, ``parallel_margin`` (n,) as the 3-PRS's."""

    machine: TriceptMachine
    legs: SpatialConfiguration
    angles: NDArray
    tube: NDArray
    constraint_margin: NDArray
    parallel_margin: NDArray

    @property
    def poses(self) -> NDArray:
        return self.legs.poses

    def reasons(self) -> list[str]:
        return spatial_reasons(self.legs)


def solve_tricept(machine: TriceptMachine, position: ArrayLike) -> TriceptConfiguration:
    """Inverse kinematics at P = (x, y, z) (3,) or (n, 3), m (module docstring); poses out of
    reach marked (NaN q, shortfall >= 0), not raised.  Raises ValueError where P is at O."""
    P = np.atleast_2d(np.asarray(position, dtype=float))
    if P.ndim != 2 or P.shape[1] != 3:
        raise ValueError(f"a Tricept pose is (x, y, z): shape (n, 3), got {np.shape(position)}")
    d = P - np.asarray(machine.centre, dtype=float)
    L = np.linalg.norm(d, axis=1)
    if np.any(~(L > machine.tube_end)):
        raise ValueError(f"pose #{int(np.flatnonzero(~(L > machine.tube_end))[0])}: the tool point must lie further "
                         "than the tube's attachment from the central joint O")
    w = d / L[:, None]
    t2, t1 = np.arcsin(np.clip(-w[:, 0], -1.0, 1.0)), np.arctan2(w[:, 1], -w[:, 2])
    c1, s1, c2, s2 = np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2)
    R = np.zeros((len(P), 3, 3))  # Rx(t1) Ry(t2)
    R[:, 0, 0], R[:, 0, 2] = c2, s2
    R[:, 1, 0], R[:, 1, 1], R[:, 1, 2] = s1 * s2, c1, -s1 * c2
    R[:, 2, 0], R[:, 2, 1], R[:, 2, 2] = -c1 * s2, s1, c1 * c2
    angles = np.stack([np.arctan2(R[:, 2, 1], R[:, 2, 2]), -np.arcsin(np.clip(R[:, 2, 0], -1.0, 1.0)),
                       np.arctan2(R[:, 1, 0], R[:, 0, 0])], axis=1)
    legs = solve_spatial_legs(machine.legs_machine, np.concatenate([P, angles], axis=1), strict=False)
    config = TriceptConfiguration(machine, legs, np.stack([t1, t2], axis=1), L, np.zeros(len(P)), np.zeros(len(P)))
    Wa, Wc = tricept_wrenches(config)
    return TriceptConfiguration(machine, legs, config.angles, L, smallest_singular_ratio(Wc, machine.size),
                                smallest_singular_ratio(np.concatenate([Wa, Wc], axis=2), machine.size))


def _central_axes(config: TriceptConfiguration) -> tuple[NDArray, NDArray, NDArray]:
    """(O (n, 3), the joint's second axis R e_y (n, 3), w (n, 3))."""
    P = config.legs.points["P"].astype(float)
    O = np.broadcast_to(np.asarray(config.machine.centre, dtype=float), P.shape)
    t1 = config.angles[:, 0]
    second = np.stack([np.zeros_like(t1), np.cos(t1), np.sin(t1)], axis=1)
    return O, second, unit(P - O)


def tricept_wrenches(config: TriceptConfiguration) -> tuple[NDArray, NDArray]:
    """(W_a (n, 6, 3), W_c (n, 6, 3)) at P: the UPS legs' unit line forces; the central leg's
    unit forces through O normal to the tube (along the joint's second axis s and along w x s)
    and its unit couple about x x s (the normal to both joint axes: the tube's axis where t2 = 0)."""
    pts, P = config.legs.points, config.legs.points["P"].astype(float)
    Wa = np.stack([line_wrench(unit(pts[leg.platform_point] - pts[f"leg{k}.joint"]), pts[leg.platform_point], P)
                   for k, leg in enumerate(config.machine.legs)], axis=2)
    O, second, w = _central_axes(config)
    first = np.broadcast_to(FIRST_AXIS, w.shape)
    Wc = np.stack([line_wrench(second, O, P), line_wrench(np.cross(w, second), O, P),
                   np.concatenate([np.zeros_like(w), unit(np.cross(first, second))], axis=1)], axis=2)
    return Wa, Wc


def central_chain(config: TriceptConfiguration) -> Chain:
    """The passive central leg as a chain (module docstring), its end C."""
    O, second, w = _central_axes(config)
    C = config.legs.points["P"].astype(float) - config.machine.tube_end * w
    first = np.broadcast_to(FIRST_AXIS, w.shape)
    parts = () if config.machine.tube is None else (Link(config.machine.tube, O, C, FIRST_AXIS),)
    joints = (Joint("U", O, np.stack([first, second], axis=1)), Joint("P", axes=w[:, None, :]))
    return Chain(parts, joints, end=C, name="central leg")


def tricept_chains(config: TriceptConfiguration) -> list[Chain]:
    """The three UPS legs' chains (leg order), then the central leg's."""
    return [leg_chain(config.legs, k) for k in range(3)] + [central_chain(config)]
