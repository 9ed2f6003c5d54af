"""The frames of the lower-mobility machines (:mod:`analytic.spatial.lower`: 3-PRS, Deltas,
Tricept) at one pose, on :mod:`fem.space`, generated from the same dataclasses as the analytic
leg chains and with the same assumptions, so that both agree to rounding.

Common to all: the tool point P (6 DOF, loaded) and the platform points the legs use, joined by
rigid links (the platform is rigid); every leg from a fixed ground node to a node at its
platform point; compliant parts as beam members of their sections (:func:`lower_section`: the
``count`` bars as one, shear areas where given), drives as springs; a part that is None is rigid
(a rigid link; a drive None locks its joint).  Joints are exact constraints; a loop of rigid
parts is closed by :func:`~compare.models.lower_frame_loops.close_loops`.

- 3-PRS leg k: the slider at S_k on a prismatic joint along the rail e_k to its ground node,
  the drive a spring along e_k between them; a revolute of axis a_k at S_k; the bar a member
  from S_k (clamped in the revolute's body, local z = a_k: ``vecxz = a_k``) to the spherical
  joint at A_k.
- Delta leg k: the actuated body -- a P-Pa slider (the prismatic joint and its spring along the
  rail, at the proximal cross-bar's midpoint M_k: a translation's place does not matter; the
  rigid offset o_k is the slider's own body) or an R-Pa crank (a revolute about the axis at its
  centre B_k with the rotary drive a rotational spring, the crank a member B_k -> M_k, local
  z = the axis) -- carries the proximal cross-bar M_k -/+ h_k; the platform the distal one
  A_k -/+ h_k; each of the two rods a member between them, a universal joint at its proximal
  end (axes n_k, the parallelogram's normal, and u_k x n_k: it holds only the rod's own spin,
  which a rod between two spherical joints leaves free) and a spherical joint at its distal
  end.  ``cross_bars="rigid"`` (the analytic assumption): rigid links from M_k and A_k to the
  cross-bars' ends; ``"beam"``: members of ``cross_section`` (a SpaceBar, local z in the
  parallelogram's plane: ``vecxz = u_k``).  ``single_bars``: one rod of both rods' section from
  M_k to A_k in place of the parallelogram.
- Tricept: the three UPS legs as the full-mobility builder makes them
  (:func:`compare.models.spatial_frame.build_spatial_frame`), then the central leg: a universal
  joint at O (axes the ground x and the joint's second axis R e_y), the tube a member from O
  (local z along x, as the analytic link) to its attachment C = P - tube_end w, and the passive
  prismatic along w between the tube's end and the platform's point C.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import SimpleNamespace

import numpy as np
from numpy.typing import NDArray

from analytic.spatial.lower import DeltaMachine, PRSMachine, TriceptMachine
from fem import SpaceFrameModel, SpaceSection
from fem.errors import ModelError

from compare.casefiles.case import FemOptions
from compare.models.lower_frame_loops import LoopClosure, close_loops
from compare.models.spatial_frame import bar_section, build_spatial_frame

CROSS_BARS = ("rigid", "beam")
FIRST_AXIS = np.array([1.0, 0.0, 0.0])
"""The Tricept's central universal joint's first axis (ground x, :mod:`analytic.spatial.lower.tricept`)."""


@dataclass
class LowerFrame:
    """The frame model of a lower-mobility machine at one pose.

    Attributes
    ----------
    model : SpaceFrameModel       its nodes (``model.nodes`` (x, y, z) m), beams (``model.beams``
                                  (i, j, ...)) with their section orientation ``model.beam_vecxz``
    platform : int                the node of the tool point P (loaded; its deflection is read)
    nodes : dict of str to int    named nodes: "P", "leg{k}.platform", "leg{k}.ground", ...
    groups : dict of str to list  beam elements of each compliant part ("bar_1", "crank_1",
                                  "rod_1a", "cross_1", "tube", "drive_1" of a Tricept UPS leg)
    spring_groups : dict          springs (``model.links``) of each drive ("drive_1", ...)
    closure : LoopClosure         how the loops of rigid parts were closed (``closure.added``
                                  MPCs; ``closure.forces`` the supports' reactions)
    """

    model: SpaceFrameModel
    platform: int
    nodes: dict[str, int] = field(default_factory=dict)
    groups: dict[str, list[int]] = field(default_factory=dict)
    spring_groups: dict[str, list[int]] = field(default_factory=dict)
    closure: LoopClosure = field(default_factory=LoopClosure)

    @property
    def loops(self) -> int:
        """The loop-closure MPCs added (rigid parts in closed loops)."""
        return self.closure.added

    @property
    def coordinates(self) -> NDArray[np.float64]:
        """(n_nodes, 3) node coordinates, m."""
        return np.asarray(self.model.nodes, dtype=float)


def lower_section(bar, name: str | None = None) -> SpaceSection:
    """:func:`~compare.models.spatial_frame.bar_section` of a SpaceBar with its shear areas
    (count x (Asy, Asz): a Timoshenko beam, as the analytic link) where it has them."""
    section = bar_section(bar, name)
    if bar.shear_areas is None:
        return section
    return replace(section, Asy=bar.count * bar.shear_areas[0], Asz=bar.count * bar.shear_areas[1])


def _unit(v: NDArray) -> NDArray:
    return v / np.linalg.norm(v)


class _Builder:
    """Nodes, parts and joints of a frame under construction (on ``model``, new or given)."""

    def __init__(self, model: SpaceFrameModel | None = None, nodes: dict | None = None, elements: int = 1,
                 bushings: dict | None = None, platform=None, sections: dict | None = None):
        self.m = SpaceFrameModel() if model is None else model
        self.frame = LowerFrame(self.m, -1, {} if nodes is None else nodes)
        self.elements = elements
        self.bushings = bushings or {}
        self.platform = platform
        self.sections = {} if sections is None else sections

    def section(self, bar, path: str) -> SpaceSection:
        """:func:`lower_section` of ``bar``, made once per bar and path for every frame that shares
        this builder's ``sections`` (the poses of one machine: a section does not depend on the
        pose).  The entry holds the bar itself, so its id is not reused while the cache lives."""
        key = (id(bar), path)
        entry = self.sections.get(key)
        if entry is None or entry[0] is not bar:
            entry = self.sections[key] = (bar, lower_section(bar, path))
        return entry[1]

    def on_platform(self, P: int, x, normal, k: int) -> int:
        """Leg k's platform point at ``x`` on the platform's node P: rigidly (``attached``), or --
        with a ``platform`` section -- at the end of a spoke, a member of that section from P
        (local z the platform's ``normal``, group ``platform_<k+1>``)."""
        label = f"leg {k + 1} platform point"
        if self.platform is None:
            return self.attached(P, x, label, f"leg{k}.platform")
        node = self.node(x, label, f"leg{k}.platform")
        self.part(self.platform, P, node, normal, f"platform_{k + 1}", "detail.platform", f"leg {k + 1} platform spoke")
        return node

    def bushed(self, node: int, joint: str, label: str) -> int:
        """The node an ideal ``joint`` ("revolute", "universal", "spherical") holds on ``node``'s
        side: ``node`` itself, or -- where ``bushings`` gives that joint a 6x6 -- a joint body at
        ``node`` joined to it by the bushing (spring group ``joint_<R|U|S>_<label>``)."""
        K = self.bushings.get(joint)
        if K is None:
            return node
        body = self.m.add_node(*self.m.nodes[node], name=f"{label} {joint} joint body")
        self.frame.spring_groups.setdefault(f"joint_{joint[0].upper()}_{label.replace('leg ', '').replace(' rod ', '')}", []).append(
            self.m.add_bushing(node, body, K, name=f"{label} {joint} joint bushing"))
        return body

    def node(self, x, name: str, key: str | None = None) -> int:
        index = self.m.add_node(*np.asarray(x, dtype=float), name=name)
        if key is not None:
            self.frame.nodes[key] = index
        return index

    def attached(self, body: int, x, name: str, key: str) -> int:
        """A node at ``x`` rigidly on ``body`` (``body`` itself where x is at it)."""
        if np.linalg.norm(np.subtract(x, self.m.nodes[body])) == 0.0:
            self.frame.nodes[key] = body
            return body
        node = self.node(x, name, key)
        self.m.rigid_link(body, node, name=f"{name} (rigid)")
        return node

    def part(self, bar, i: int, j: int, vecxz, group: str, path: str, name: str) -> None:
        """The member i -> j of ``bar`` (a SpaceBar, ``elements`` elements), or a rigid link (None)."""
        if bar is None:
            self.m.rigid_link(i, j, name=f"{name} (rigid)")
            return
        first = len(self.m.beams)
        self.m.add_member(i, j, self.section(bar, path), self.elements, vecxz, name=name)
        self.frame.groups.setdefault(group, []).extend(range(first, len(self.m.beams)))

    def actuated(self, k: int, drive, x, kind: str, direction, name: str) -> int:
        """The body at ``x`` on leg k's actuated joint (``kind`` "prismatic" along or "revolute"
        about ``direction``) to its fixed ground node, held by the drive's spring; locked (a
        rigid link) where the drive is None."""
        label = f"leg {k + 1}"
        ground = self.node(x, f"{label} ground", f"leg{k}.ground")
        self.m.fix(ground, name=f"{label} ground")
        body = self.node(x, f"{label} {name}", f"leg{k}.{name.replace(' ', '_')}")
        if drive is None:
            self.m.rigid_link(ground, body, name=f"{label} {name} (rigid drive)")
            return body
        getattr(self.m, kind)(ground, body, direction, name=f"{label} actuated joint")
        spring = self.m.add_spring if kind == "prismatic" else self.m.add_rotational_spring
        self.frame.spring_groups[f"drive_{k + 1}"] = [spring(body, ground, drive.stiffness, direction,
                                                            name=f"{label} drive")]
        return body

    def done(self, size: float) -> LowerFrame:
        self.frame.platform = self.frame.nodes["P"]
        self.frame.closure = close_loops(self.m, size)
        return self.frame


def _points(config, index: int) -> dict[str, NDArray]:
    return {name: np.asarray(x[index], dtype=float) for name, x in config.points.items()}


def prs_frame(machine: PRSMachine, config, index: int, elements: int, bushings: dict | None = None,
              platform=None, sections: dict | None = None) -> LowerFrame:
    """The 3-PRS at pose ``index`` of ``config`` (module docstring); ``bushings`` {"revolute",
    "spherical": (6, 6)} in series with those joints; ``platform`` (a SpaceBar): spokes from P;
    ``sections`` a cache of the members' sections shared by the poses of one machine
    (:meth:`_Builder.section`)."""
    b, pts = _Builder(elements=elements, bushings=bushings, platform=platform, sections=sections), _points(config, index)
    P = b.node(pts["P"], "platform P", "P")
    normal = np.asarray(config.rotation[index], dtype=float)[:, 2]
    for k, leg in enumerate(machine.legs):
        label, a = f"leg {k + 1}", np.asarray(leg.axis, dtype=float)
        A = b.on_platform(P, pts[f"leg{k}.platform"], normal, k)
        slider = b.actuated(k, leg.drive, pts[f"leg{k}.slider"], "prismatic", leg.rail, "slider")
        start = b.node(pts[f"leg{k}.slider"], f"{label} bar start", f"leg{k}.bar_start")
        b.m.revolute(b.bushed(slider, "revolute", label), start, a, name=f"{label} revolute")
        end = b.node(pts[f"leg{k}.platform"], f"{label} bar end", f"leg{k}.bar_end")
        b.part(leg.bar, start, end, a, f"bar_{k + 1}", f"machine.legs[{k}].bar", f"{label} bar")
        b.m.spherical(b.bushed(A, "spherical", label), end, name=f"{label} spherical joint")
    return b.done(machine.size)


def _cross_bar(b: _Builder, body: int, x, u, cross_bars: str, cross_section, k: int, name: str) -> int:
    node = b.node(x, name)
    if cross_bars == "rigid":
        b.m.rigid_link(body, node, name=f"{name} (rigid)")
    else:
        b.part(cross_section, body, node, u, f"cross_{k + 1}", f"machine.legs[{k}].cross_bars", name)
    return node


def delta_frame(machine: DeltaMachine, config, index: int, elements: int, cross_bars: str = "rigid",
                cross_section=None, single_bars: bool = False, bushings: dict | None = None,
                platform=None, sections: dict | None = None) -> LowerFrame:
    """The Delta at pose ``index`` of ``config`` (module docstring); ``bushings`` {"universal",
    "spherical": (6, 6)} in series with every rod's joints of that kind; ``sections`` as
    :func:`prs_frame`'s."""
    if cross_bars not in CROSS_BARS:
        raise ModelError(f"cross_bars: unknown {cross_bars!r}: use one of {', '.join(CROSS_BARS)}")
    if cross_bars == "beam" and cross_section is None:
        raise ModelError("cross_bars: 'beam' needs the cross-bars' section (cross_section, a SpaceBar)")
    b, pts = _Builder(elements=elements, bushings=bushings, platform=platform, sections=sections), _points(config, index)
    P = b.node(pts["P"], "platform P", "P")
    for k, leg in enumerate(machine.legs):
        label = f"leg {k + 1}"
        Ax, M = pts[f"leg{k}.platform"], pts[f"leg{k}.proximal"]
        A = b.on_platform(P, Ax, np.array([0.0, 0.0, 1.0]), k)
        if leg.kind == "P-Pa":
            body = b.actuated(k, leg.drive, M, "prismatic", leg.rail, "slider")
        else:
            root = b.actuated(k, leg.drive, pts[f"leg{k}.base"], "revolute", leg.axis, "crank root")
            body = b.node(M, f"{label} crank end", f"leg{k}.crank_end")
            b.part(leg.crank, root, body, leg.axis, f"crank_{k + 1}", f"machine.legs[{k}].crank", f"{label} crank")
        h, u = np.asarray(leg.half_bar, dtype=float), _unit(Ax - M)
        normal = _unit(np.cross(h, u))
        if single_bars:
            bars = (None if leg.bars is None else replace(leg.bars[0], count=2 * leg.bars[0].count),)
            ends = [(body, A, M, Ax)]
        else:
            bars = (None, None) if leg.bars is None else leg.bars
            ends = [(_cross_bar(b, body, M + s * h, u, cross_bars, cross_section, k, f"{label} proximal cross-bar {c}"),
                     _cross_bar(b, A, Ax + s * h, u, cross_bars, cross_section, k, f"{label} distal cross-bar {c}"),
                     M + s * h, Ax + s * h) for s, c in ((-1.0, "a"), (1.0, "b"))]
        for (Q, D, x0, x1), bar, c in zip(ends, bars, "ab"):
            start = b.node(x0, f"{label} rod {c} start", f"leg{k}.rod_{c}.start")
            b.m.universal(b.bushed(Q, "universal", f"{label} rod {c}"), start, normal, np.cross(u, normal),
                          name=f"{label} rod {c} universal joint")
            end = b.node(x1, f"{label} rod {c} end", f"leg{k}.rod_{c}.end")
            b.part(bar, start, end, normal, f"rod_{k + 1}{c}", f"machine.legs[{k}].bars", f"{label} rod {c}")
            b.m.spherical(b.bushed(D, "spherical", f"{label} rod {c}"), end, name=f"{label} rod {c} spherical joint")
    return b.done(machine.size)


def tricept_frame(machine: TriceptMachine, config, index: int, elements: int, bushings: dict | None = None,
                  sections: dict | None = None) -> LowerFrame:
    """The Tricept at pose ``index`` of ``config`` (module docstring); ``bushings`` {"universal",
    "spherical": (6, 6)} in series with every joint of that kind (the central one's included);
    ``sections`` as :func:`prs_frame`'s (the tube's: the UPS legs are the full-mobility builder's)."""
    for k, leg in enumerate(machine.legs):
        if leg.drive is None and leg.bar is None:
            raise ModelError(f"legs[{k}]: the FE model needs the drive's or the bar's stiffness (a UPS leg with "
                             "neither is a rigid strut the full-mobility builder cannot make)")
    options = FemOptions(elements_per_bar=elements, elements_per_member=elements)
    bushings = bushings or {}
    legs = None if not bushings else SimpleNamespace(universal=bushings.get("universal"), offset=None, lever=None,
                                                     spherical=bushings.get("spherical"), universal_offset=None)
    spatial = build_spatial_frame(machine.legs_machine, config.legs, options, index, detail=legs)
    b = _Builder(spatial.model, spatial.nodes, elements, bushings, sections=sections)
    b.frame.groups.update(spatial.groups)
    b.frame.spring_groups.update(spatial.spring_groups)
    P = b.frame.nodes["P"]
    Px, O = np.asarray(config.legs.points["P"][index], dtype=float), np.asarray(machine.centre, dtype=float)
    t1 = float(config.angles[index, 0])
    second, w = np.array([0.0, np.cos(t1), np.sin(t1)]), _unit(Px - O)
    ground = b.node(O, "central ground", "central.ground")
    b.m.fix(ground, name="central ground")
    joint = b.node(O, "central universal joint (tube side)", "central.joint")
    b.m.universal(b.bushed(ground, "universal", "central"), joint, FIRST_AXIS, second, name="central universal joint")
    C = Px - machine.tube_end * w
    attach = b.attached(P, C, "platform tube attachment", "central.platform")
    end = b.node(C, "tube end", "central.tube_end")
    b.part(machine.tube, joint, end, FIRST_AXIS, "tube", "machine.central.tube", "tube")
    b.m.prismatic(attach, end, w, name="central prismatic")
    return b.done(machine.size)
