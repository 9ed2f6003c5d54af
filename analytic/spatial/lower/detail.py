"""The legs of the lower-mobility machines (:mod:`analytic.spatial.lower`) with two of the
analytic model's assumptions relaxed, as the chains of :mod:`analytic.spatial.chains`, so that
the virtual-joint model carries what the FE model of the same detail carries
(:mod:`compare.models.lower_frame_build`): joint bushings in series with the ideal joints, and a
Delta's cross-bars as beams instead of rigid.

A ``detail`` is any object with the attributes (each optional, None: the ideal part)

- ``revolute``, ``universal``, ``spherical`` (6, 6): the stiffness of a bushing in series with
  every joint of that kind (N/m, N/rad, N m/rad on the twist of the joint's leg side relative to
  its other body, at the joint's centre, ground axes; symmetric positive definite): a 3-PRS's
  revolute (at the slider S_k) and spherical (at A_k) joints; a Delta's rods' universal
  (proximal) and spherical (distal) joints; a Tricept's UPS legs' universal and spherical joints
  and its central universal joint (at O);
- ``platform`` (:class:`~analytic.spatial.SpaceBar`; 3-PRS, Delta): the platform as spokes of
  that section, one from P (clamped in the platform's hub) to each leg's platform point, local z
  the platform's normal (its z axis) -- a star, so each spoke is one more link in series at the
  end of its own leg's chain;
- ``cross_bars`` (:class:`~analytic.spatial.SpaceBar`): a Delta's cross-bars as beams of that
  section, each half a cantilever clamped in its cross-bar's midpoint (M_k on the actuated body,
  A_k on the platform) with its joint at the end (M_k -/+ h_k, A_k -/+ h_k), local z in the
  parallelogram's plane (``vecxz`` = the rods' direction u_k), as the FE frame builds them.

A Delta's parallelogram with either: each rod runs from its universal joint to its spherical
joint, which move it freely in every direction but its axial force along u_k through both joint
centres (the null space of the five joints' twists), so every part between the two bodies in
series with that rod -- the proximal half cross-bar, the universal joint's bushing, the rod, the
spherical joint's bushing, the distal half cross-bar -- yields to that one force only, with the
compliance zeta^T C_part zeta, zeta = (u_k, 0) at a point of the rod's line:

    1 / k_i' = int dx / (n E A) + sum over those parts of u^T C_part,tt(on the line) u.

The parallelogram stays two parallel line springs (:class:`~analytic.spatial.parallelograms.
Parallelogram`), its bars' stiffnesses k_i' in place of k_i: its centre, its pull k_u and its
couple k_n follow from them, its four free twists are unchanged.  (Exact for the FE frame of the
same detail: the cross-bars' other deflections carry no load.)
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from types import SimpleNamespace

import numpy as np
from numpy.typing import NDArray

from ..chains import Bushing, Chain, Link
from ..leg_detail import detailed_leg_chain
from ..links import link_compliance
from ..parallelograms import Parallelogram
from .delta import DeltaConfiguration, RigidParallelogram, delta_chains
from .prs import PRSConfiguration, prs_chains
from .tricept import TriceptConfiguration, central_chain

JOINTS = {"3-PRS": ("revolute", "spherical"), "Delta": ("universal", "spherical"),
          "Tricept": ("universal", "spherical")}
"""The joints each machine's bushings may sit in series with (its passive joints)."""


def _compliance(K) -> NDArray | None:
    return None if K is None else np.linalg.inv(np.asarray(K, dtype=float))


@dataclass(frozen=True)
class DetailedParallelogram(Parallelogram):
    """A :class:`~analytic.spatial.parallelograms.Parallelogram` whose bars yield also by
    ``extra`` ((n,) or scalar, m/N, per bar: the parts in series with it, the module docstring);
    ``bars`` None: rigid rods (only ``extra`` yields)."""

    extra: tuple = (0.0, 0.0)

    def bar_compliances(self, length: NDArray) -> tuple[NDArray, NDArray]:
        """The two bars' axial compliances (n,) m/N with the parts in series with each (``extra``);
        a rigid rod (``bars`` None) yields by ``extra`` only."""
        n = len(length)
        bars = (None, None) if self.bars is None else self.bars
        return tuple((0.0 if bar is None else bar.axial_compliance(length)) + np.broadcast_to(c, (n,))
                     for bar, c in zip(bars, self.extra))


def _spoke(config, k: int, detail, normal) -> tuple:
    """() or (the spoke of leg k as a Link from P to its platform point,)."""
    bar = getattr(detail, "platform", None)
    if bar is None:
        return ()
    return (Link(bar, config.points["P"], config.points[f"leg{k}.platform"], normal),)


def _along(C: NDArray, u: NDArray) -> NDArray:
    """(n,) u^T C_tt u: a compliance (n, 6, 6) at a point of a force's line, under the unit force u (n, 3)."""
    return np.einsum("ni,nij,nj->n", u, C[:, :3, :3], u)


def _rod_extras(config: DeltaConfiguration, k: int, detail) -> tuple[NDArray, NDArray]:
    """(n,) per rod (a: at -h, b: at +h) of leg k: the compliance its series parts add along its line."""
    A, M = config.points[f"leg{k}.platform"], config.points[f"leg{k}.proximal"]
    h = np.asarray(config.machine.legs[k].half_bar, dtype=float)
    u = (A - M) / np.linalg.norm(A - M, axis=1, keepdims=True)
    out = []
    for s in (-1.0, 1.0):
        start, end = M + s * h, A + s * h
        c = np.zeros(len(A))
        for K in (detail.universal, detail.spherical):
            if K is not None:
                c = c + np.einsum("ni,ij,nj->n", u, _compliance(K)[:3, :3], u)
        if detail.cross_bars is not None:
            c = c + _along(link_compliance(detail.cross_bars, M, start, u, start), u)
            c = c + _along(link_compliance(detail.cross_bars, A, end, u, end), u)
        out.append(c)
    return out[0], out[1]


def detailed_delta_chains(config: DeltaConfiguration, detail) -> list[Chain]:
    """The Delta's legs (:func:`~analytic.spatial.lower.delta_chains`) with each parallelogram a
    :class:`DetailedParallelogram` of the ``detail``'s bushings and cross-bars, and the
    platform's spoke to A_k."""
    out = []
    for k, chain in enumerate(delta_chains(config)):
        leg = config.machine.legs[k]
        extra = _rod_extras(config, k, detail)
        parts = []
        for part in chain.parts:
            if isinstance(part, (Parallelogram, RigidParallelogram)):
                bars = part.bars if isinstance(part, Parallelogram) else None
                if bars is None and leg.bars is None and not (np.any(extra[0]) or np.any(extra[1])):
                    parts.append(part)
                    continue
                part = DetailedParallelogram(bars, part.first, part.second, part.rod, extra)
            parts.append(part)
        out.append(replace(chain, parts=tuple(parts) + _spoke(config, k, detail, (0.0, 0.0, 1.0))))
    return out


def detailed_prs_chains(config: PRSConfiguration, detail) -> list[Chain]:
    """The 3-PRS's legs (:func:`~analytic.spatial.lower.prs_chains`) with a bushing at each
    revolute's centre S_k and each spherical joint's A_k, and the platform's spoke to A_k."""
    out = []
    for k, chain in enumerate(prs_chains(config)):
        extra = [Bushing(C, config.points[at]) for C, at in ((_compliance(detail.revolute), f"leg{k}.slider"),
                                                            (_compliance(detail.spherical), f"leg{k}.platform"))
                 if C is not None]
        spoke = _spoke(config, k, detail, np.asarray(config.rotation, dtype=float)[:, :, 2])
        out.append(replace(chain, parts=tuple(chain.parts) + tuple(extra) + spoke))
    return out


def detailed_tricept_chains(config: TriceptConfiguration, detail) -> list[Chain]:
    """The Tricept's UPS legs as :func:`analytic.spatial.leg_detail.detailed_leg_chain` makes
    them (bushings at their universal and spherical joints), then the central leg with a bushing
    at its universal joint's centre O.  (Its platform stays rigid: ``platform`` is refused.)"""
    if getattr(detail, "platform", None) is not None:
        raise ValueError("platform: a Tricept's platform is rigid in both models (its UPS legs' full-mobility chains)")
    legs = SimpleNamespace(universal=detail.universal, spherical=detail.spherical, offset=None,
                           universal_offset=None, lever=None)
    chains = [detailed_leg_chain(config.legs, k, legs) for k in range(3)]
    central = central_chain(config)
    if detail.universal is not None:
        O = np.broadcast_to(np.asarray(config.machine.centre, dtype=float), (len(config.poses), 3))
        central = replace(central, parts=tuple(central.parts) + (Bushing(_compliance(detail.universal), O),))
    return chains + [central]


DETAILED = {"3-PRS": detailed_prs_chains, "Delta": detailed_delta_chains, "Tricept": detailed_tricept_chains}
"""Per machine kind: (configuration, detail) -> the legs' detailed chains."""

__all__ = ["DETAILED", "DetailedParallelogram", "JOINTS", "detailed_delta_chains", "detailed_prs_chains",
           "detailed_tricept_chains"]
