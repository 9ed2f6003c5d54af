"""The legs of a full-mobility spatial machine (UPS, PUS, RUS) with their two-force-member
assumption relaxed, as serial chains (:mod:`analytic.spatial.chains`): joint bushings and an
offset spherical joint, so that the virtual-joint model carries what the FE model of the same
detail carries (:mod:`compare.models.spatial_frame`).

A ``detail`` is any object with the attributes (every one optional, None: the ideal part)

- ``universal`` (6, 6): the stiffness of a bushing in series with every universal joint, on the
  leg's twist relative to the joint body (dx, dy, dz, rx, ry, rz) at the joint's centre, ground
  axes, N/m, N/rad, N m/rad (symmetric positive definite);
- ``spherical`` (6, 6): the same at every spherical joint's centre;
- ``offset`` (3,): the spherical joint's centre S = A + R e, m, e in the platform frame, A the
  leg's platform point (where its bar or rod ends on the leg's axis): a lever from A to S, so
  the leg's force runs along U -> S, off the bar's axis, and the bar bends;
- ``universal_offset`` (3,): the universal joint's centre U' = U + e_u, m, ground frame (UPS,
  PUS legs), U the leg's start on its axis (where its inverse kinematics puts the joint): a
  lever from U' to U on the leg's lower body;
- ``lever`` (:class:`~analytic.spatial.SpaceBar`): those levers as beams clamped in the body
  before them (local z from ``vecxz`` = the bar's direction), their laws from the bar's end (A,
  U) to the joint (S, U'); None: rigid.

Per leg the chain of :func:`analytic.spatial.leg_chains.leg_chain` gains a :class:`Bushing` at
the universal joint's centre (U or U') and one at S, the levers as :class:`Link` from U' to U
and from A to S, its joints moved to U' and S (the chain's end).  With an offset the bar bends, so its local axes
enter: its ``vecxz`` is then the universal joint's first axis (the FE model's).  Every beam is
Euler-Bernoulli here (shear areas left out, as in the FE frame), the parts in series in any
order (every part carries the end wrench).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from ..geometry import LinearLaw
from .chains import Bushing, Chain, Joint, Link, machine_stiffness
from .kinematics import SpatialConfiguration
from .leg_chains import leg_chain
from .model import platform_size


def spherical_centres(config: SpatialConfiguration, offset) -> NDArray[np.float64]:
    """(n, legs, 3) the spherical joints' centres: each leg's platform point A, plus R e where
    an ``offset`` e (3,) m in the platform frame is given (None: A)."""
    A = np.stack([config.points[leg.platform_point].astype(float) for leg in config.machine.legs], axis=1)
    if offset is None:
        return A
    return A + np.einsum("nij,j->ni", config.rotation.astype(float), np.asarray(offset, dtype=float))[:, None, :]


def _euler_bernoulli(part):
    """A link without its shear areas (the FE frame's beams are Euler-Bernoulli)."""
    if isinstance(part, Link) and part.bar.shear_areas is not None:
        return replace(part, bar=replace(part.bar, shear_areas=None))
    return part


def _reversed(bar):
    """The bar with its laws run from its other end."""
    Iy, Iz, J = bar.inertias()

    def flip(law: LinearLaw) -> LinearLaw:
        return LinearLaw(law.end, law.start)

    return replace(bar, area=flip(bar.area), Iy=flip(Iy), Iz=flip(Iz), J=flip(J))


def detailed_leg_chain(config: SpatialConfiguration, k: int, detail) -> Chain:
    """Leg ``k`` of ``config``'s machine as a chain with the bushings, offset and lever of
    ``detail`` (see the module docstring), its end the spherical joint's centre."""
    chain, leg = leg_chain(config, k), config.machine.legs[k]
    U = config.points[f"leg{k}.joint"].astype(float)
    A = config.points[leg.platform_point].astype(float)
    universal = chain.joints[0]
    parts = list(chain.parts)
    S, centre = A, U
    u = (A - U) / np.linalg.norm(A - U, axis=1, keepdims=True)
    if detail.offset is not None or detail.universal_offset is not None:   # the bar bends: its axes enter
        first = np.asarray(universal.axes)[:, 0]
        parts = [replace(p, vecxz=first) if isinstance(p, Link) and leg.bar is not None and p.bar is leg.bar else p
                 for p in parts]
    if detail.offset is not None:
        S = spherical_centres(config, detail.offset)[:, k]
        if detail.lever is not None:
            parts.append(Link(detail.lever, A, S, u))
    if detail.universal_offset is not None:
        centre = U + np.asarray(detail.universal_offset, dtype=float)
        universal = replace(universal, point=centre)
        if detail.lever is not None:   # clamped at U' (the joint's side), its laws from the bar's end U
            parts.append(Link(_reversed(detail.lever), centre, U, u))
    for K, at in ((detail.universal, centre), (detail.spherical, S)):
        if K is not None:
            parts.append(Bushing(np.linalg.inv(np.asarray(K, dtype=float)), at))
    parts = tuple(_euler_bernoulli(p) for p in parts)
    return Chain(parts, (universal, Joint("S", S)), end=S, name=chain.name)


def detailed_stiffness(config: SpatialConfiguration, detail) -> NDArray[np.float64]:
    """(n, 6, 6) the machine's K at P by the virtual-joint model of its detailed legs
    (:func:`detailed_leg_chain`; moment arms scaled by the platform's size), N/m, N, N m/rad."""
    chains = [detailed_leg_chain(config, k, detail) for k in range(config.machine.n_legs)]
    return machine_stiffness(chains, config.points["P"].astype(float), length=platform_size(config.machine))
