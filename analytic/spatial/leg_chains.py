"""The legs of a full-mobility spatial machine (UPS, PUS, RUS; :mod:`analytic.spatial.description`)
as serial chains (:mod:`analytic.spatial.chains`) at the poses of an inverse-kinematics solution,
so that the generic virtual-joint model runs on them -- and gives the two-force-member model's
K (:func:`analytic.spatial.analyze_spatial_machine`) where the legs only stretch.

Per leg, from the ground (points from :class:`~analytic.spatial.SpatialConfiguration`):

- UPS: a universal joint at its ground point U, the drive along the leg (u from U to the
  platform point A), the bar a beam from U to A, a spherical joint at A;
- PUS: the drive along the rail e, a rigid offset, a universal joint at U = slider + offset, the
  rod a beam from U to A, a spherical joint at A;
- RUS: the rotary drive about the crank axis a through B, the crank a beam from B (clamped in
  the drive, local z = a) to its end U, a universal joint at U, the rod a beam to A, a spherical
  joint at A.

The universal joint's axes: its first (turned with the crank for RUS), its second normal to the
first and to the leg.  A missing drive, bar or crank is a rigid one.  The beams' local z is the
universal joint's second axis (a crank's: a).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .chains import Chain, DriveSpring, Joint, Link, machine_stiffness
from .kinematics import SpatialConfiguration, _turned
from .model import platform_size


def _unit(v: NDArray) -> NDArray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def leg_chain(config: SpatialConfiguration, k: int) -> Chain:
    """Leg ``k`` of ``config``'s machine as a :class:`~analytic.spatial.chains.Chain` at its n
    poses, its end the leg's platform point."""
    leg, pts = config.machine.legs[k], config.points
    U, A = pts[f"leg{k}.joint"].astype(float), pts[leg.platform_point].astype(float)
    u = _unit(A - U)
    first = np.asarray(leg.universal.axis, dtype=float)
    if leg.type == "RUS":
        first = _turned(first, np.asarray(leg.axis, dtype=float), config.q[:, k].astype(float))
    first = np.broadcast_to(first, u.shape)
    second = _unit(np.cross(first, u))
    parts = []
    if leg.drive is not None:
        if leg.type == "UPS":
            parts.append(DriveSpring(leg.drive, u))
        elif leg.type == "PUS":
            parts.append(DriveSpring(leg.drive, leg.rail))
        else:
            parts.append(DriveSpring(leg.drive, leg.axis, pts[f"leg{k}.base"].astype(float)))
    if leg.crank is not None:
        parts.append(Link(leg.crank, pts[f"leg{k}.base"].astype(float), U, leg.axis))
    if leg.bar is not None:
        parts.append(Link(leg.bar, U, A, second))
    joints = (Joint("U", U, np.stack([first, second], axis=1)), Joint("S", A))
    return Chain(tuple(parts), joints, end=A, name=leg.name or f"leg {k + 1}")


def spatial_chains(config: SpatialConfiguration) -> list[Chain]:
    """Every leg of ``config``'s machine as a chain (:func:`leg_chain`), leg order."""
    return [leg_chain(config, k) for k in range(config.machine.n_legs)]


def chain_model_stiffness(config: SpatialConfiguration) -> NDArray:
    """(n, 6, 6) the machine's K at P by the virtual-joint model of its legs' chains (moment arms
    scaled by the platform's size), N/m, N, N m/rad."""
    return machine_stiffness(spatial_chains(config), config.points["P"].astype(float),
                             length=platform_size(config.machine))
