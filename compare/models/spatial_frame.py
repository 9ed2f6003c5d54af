"""The frame of a described spatial machine (analytic.spatial) at one pose, on :mod:`fem.space`.

Generated from the same description as the generic analytic model
(:mod:`analytic.spatial.model`), with the same assumptions, so both agree to rounding:

- the platform: its tool point P (6 DOF, loaded) and every platform point a leg uses, joined by
  rigid links;
- every leg from a fixed ground node (``leg{k}.ground``) to a node at its platform point
  (``leg{k}.bar_end``), joined to the platform by a spherical joint;
- UPS: a universal joint at the base (first axis ``universal.axis``, fixed to the ground; second
  axis the normalized cross product of it and the leg) to the leg's lower body; the drive, a
  spring k along the leg, is a beam of fixed length l_d behind the joint whose EA / l_d = k, its
  far end turning with the joint (the prismatic joint's rotational half, exact MPCs), joined to
  the bar by a rigid link (a prismatic joint along the leg would keep the first pose's direction
  in the batch, which does not turn with the leg; the beam does, and the leg carries only its
  axial force, so its shear and bending do not enter); the bar as a beam member
  (``elements_per_bar`` elements) from the joint to the platform point;
- PUS: the slider held on its rail by a prismatic joint along the rail, the drive a spring
  along the rail between the slider and its ground node; the rigid offset a rigid link to the
  universal joint's node (when nonzero); the universal joint; the rod as a beam member;
- RUS: the crank's root on its axis joined to the ground by a revolute about the axis with the
  rotary drive a rotational spring about it; the crank as a beam member (``elements_per_member``
  elements, local z = the crank axis, ``vecxz = axis``) to the crank's end; the universal joint
  (first axis turned with the crank); the rod as a beam member.

A part without compliance: no drive -- the joint locked (a rigid link); no bar, rod or crank -- a
rigid link.  Joints are exact constraints (no penalty numbers); each leg's constraints point away
from its beams, so a leg needs at least one beam in series: a PUS leg needs its rod's section, an
RUS leg its crank's or its rod's (a chain of rigid joints from the ground to the platform closes
a loop the solver cannot eliminate; refused by key path).  Rods and bars carry no torsion or
bending here (the universal joint transmits no moment off its singularity), so their G, Iy, Iz,
J do not enter the results; G missing is E / (2 (1 + 0.3)).

``two_force_bars=True`` (the batched static solves of :mod:`compare.models.spatial_fem`) adds
what that implies as exact constraints: each bar's or rod's end at the spherical joint turns with its
start (three MPCs per leg) -- a two-force member under loads at its joints stays straight and
untwisted, so the constraint holds in the unconstrained solution and changes no result, while
the reduced system loses three DOFs per leg (a 6-UPS: 54 -> 36).  Not for what loads a bar
between its joints (its own inertia in a modal analysis, gravity): the default frame has none.

``detail`` (a :class:`compare.casefiles.spatial_detail.SpatialDetail`, the assumption study)
relaxes the two-force legs as :mod:`analytic.spatial.leg_detail` does: a bushing
(``model.add_bushing``, spring group ``joint_U_k`` / ``joint_S_k``) between each universal or
spherical joint and a joint body of its own; an offset spherical joint on a lever (a rigid link,
or a beam member ``lever_S_k`` of ``elements_per_member`` elements, vecxz the bar's direction)
from the bar's end at A to the joint's centre S = A + R e, the platform reaching S by a rigid
link; an offset universal joint (UPS, PUS) at U' = U + e_u, its ground node (UPS) or the
slider's arm (PUS) there, and a lever (``lever_U_k``) from U' to the bar's start U on its axis.
An offset bends the bars, so with one the UPS drive is an exact prismatic joint along the leg
with the drive a spring in it (the drive beam's bending would enter), and the bars keep their
bending (no ``two_force_bars`` constraints): such a frame is exact at the pose it is built at
only (the batch keeps joint directions), so :mod:`compare.models.spatial_fem` solves it pose by
pose.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from analytic.spatial import SpatialConfiguration, SpatialMachine
from analytic.spatial.kinematics import _turned
from analytic.spatial.model import components as part_components
from analytic.spatial.model import platform_size
from fem import SpaceFrameModel, SpaceSection
from fem.errors import ModelError

from compare.casefiles.case import FemOptions

POISSON = 0.3
"""Poisson's ratio for G where a bar gives none (G does not enter the results: see the module)."""
DRIVE_LENGTH = 0.1
"""The UPS drive beam's length, a fraction of the machine's size (platform_size)."""


@dataclass
class SpatialFrame:
    """The frame model of a spatial machine at one pose.

    Attributes
    ----------
    model : SpaceFrameModel
    nodes : dict of str to int
        "P"; every platform point used by a leg (by name); per leg k: "leg{k}.ground" (the fixed
        node where the ground's reaction on the leg acts: the base, the slider's place on its
        rail, the crank's centre), "leg{k}.base" (UPS: the lower body at the universal joint;
        RUS: the crank's root), "leg{k}.slider" (PUS), "leg{k}.joint" (the universal joint's
        proximal node), "leg{k}.drive" (UPS: the drive beam's far end), "leg{k}.bar_start" and
        "leg{k}.bar_end" (the bar or rod; bar_end at the platform point, the spherical joint's
        slave).
    recipes : list of tuples
        How to place each node at any pose: ("at", point), ("behind", base, tip, l) (l metres
        behind ``base`` on the line from ``tip``), ("between", node i, node j, t) or
        ("offset", point, e, turned) (a point plus R e, e (3,) in the platform frame, where
        ``turned``, else plus e).
    groups : dict of str to list of int
        Beam elements of each compliant part (bar_k, crank_k, drive_k of a UPS; k from 1).
    spring_groups : dict of str to list of int
        Springs (model.links) of each compliant part (drive_k of a PUS or RUS).
    carriers : list of (str, int)
        Per leg, the beam group and its node at the platform's side whose end force is the
        leg's force (a group ending at bar_end, else the UPS drive or the RUS crank).
    components : tuple of str
        The analytic model's compliant parts, its order.
    """

    model: SpaceFrameModel
    nodes: dict[str, int]
    recipes: list[tuple] = field(default_factory=list)
    groups: dict[str, list[int]] = field(default_factory=dict)
    spring_groups: dict[str, list[int]] = field(default_factory=dict)
    carriers: list[tuple[str, int]] = field(default_factory=list)
    components: tuple[str, ...] = ()

    def coordinates(self, config: SpatialConfiguration, nodes=None) -> NDArray[np.float64]:
        """(n_poses, k, 3) coordinates of the nodes (all, or ``nodes``) at every pose of ``config``;
        only the recipes those nodes need are evaluated (the batch asks for the retained nodes,
        whose number does not grow with the elements per member)."""
        wanted = range(len(self.recipes)) if nodes is None else [int(k) for k in np.asarray(nodes).ravel()]
        value: dict[int, NDArray] = {}
        for k in self._needed(wanted):
            recipe = self.recipes[k]
            if recipe[0] == "at":
                value[k] = np.asarray(config.points[recipe[1]], dtype=float)
            elif recipe[0] == "offset":
                _, point, e, turned = recipe
                value[k] = np.asarray(config.points[point], dtype=float) + (np.einsum(
                    "nij,j->ni", np.asarray(config.rotation, dtype=float), e) if turned else e)
            elif recipe[0] == "behind":
                _, base, tip, length = recipe
                B = np.asarray(config.points[base], dtype=float)
                d = np.asarray(config.points[tip], dtype=float) - B
                value[k] = B - length * d / np.linalg.norm(d, axis=1, keepdims=True)
            else:
                _, i, j, t = recipe
                value[k] = value[i] + t * (value[j] - value[i])
        out = np.empty((len(config.poses), len(wanted), 3))
        for slot, k in enumerate(wanted):
            out[:, slot] = value[k]
        return out

    def _needed(self, wanted) -> list[int]:
        """The nodes whose recipes ``wanted`` reads, with them, in recipe order."""
        need, stack = set(), list(wanted)
        while stack:
            k = stack.pop()
            if k not in need:
                need.add(k)
                if self.recipes[k][0] == "between":
                    stack.extend(self.recipes[k][1:3])
        return sorted(need)


def bar_section(bar, name: str | None = None, xi: float | None = None) -> SpaceSection:
    """The ``count`` parallel bars of a :class:`~analytic.spatial.SpaceBar` as one space section
    (count x A, Iy, Iz, J; laws from its proximal end), or at ``xi`` only (a stepped element)."""
    laws = (bar.area, *bar.inertias())
    if xi is None:
        A, Iy, Iz, J = ((bar.count * law.start, bar.count * law.end) for law in laws)
    else:
        A, Iy, Iz, J = (bar.count * float(law(xi)) for law in laws)
    G = bar.G if bar.G is not None else bar.E / (2.0 * (1.0 + POISSON))
    return SpaceSection(E=bar.E, G=G, A=A, Iy=Iy, Iz=Iz, J=J, name=name)


def drive_section(k: float, length: float, E: float, name: str | None = None) -> SpaceSection:
    """A beam of ``length`` whose axial stiffness E A / length is the drive's ``k`` (N/m); its
    bending (12 E I / l^3 = k) and torsion do not enter (the leg carries only its axial force)."""
    A = k * length / E
    I = A * length**2 / 12.0
    return SpaceSection(E=E, G=E / (2.0 * (1.0 + POISSON)), A=A, Iy=I, Iz=I, J=2.0 * I, name=name)


def _unit(v: NDArray) -> NDArray:
    return v / np.linalg.norm(v)


class _Builder:
    def __init__(self, machine: SpatialMachine, config: SpatialConfiguration, options: FemOptions, index: int,
                 two_force_bars: bool = False, detail=None):
        self.machine, self.options, self.two_force_bars = machine, options, two_force_bars
        self.detail = detail
        self.R = np.asarray(config.rotation[index], dtype=float)
        self.pts = {name: np.asarray(x[index], dtype=float) for name, x in config.points.items()}
        self.q = np.asarray(config.q[index], dtype=float)
        self.m = SpaceFrameModel()
        self.frame = SpatialFrame(self.m, {})

    def node(self, point: str, name: str, key: str | None = None) -> int:
        self.frame.recipes.append(("at", point))
        index = self.m.add_node(*self.pts[point], name=name)
        if key is not None:
            self.frame.nodes[key] = index
        return index

    @property
    def bends(self) -> bool:
        """True where the detail offsets a joint, so that the bars bend."""
        return self.detail is not None and (self.detail.offset is not None or self.detail.universal_offset is not None)

    def offset(self, point: str, e: NDArray, name: str, turned: bool = True, key: str | None = None) -> int:
        """A node at ``point`` plus R e (``turned``: e in the platform frame) or plus e (ground)."""
        e = np.asarray(e, dtype=float)
        self.frame.recipes.append(("offset", point, e, turned))
        index = self.m.add_node(*(self.pts[point] + (self.R @ e if turned else e)), name=name)
        if key is not None:
            self.frame.nodes[key] = index
        return index

    def lever(self, k: int, leg, joint_side: int, axis_node: int, which: str) -> None:
        """Leg k's lever from the offset joint's node to the bar's end on its axis: a rigid link
        (the joint's side its master), or the detail's lever as a beam member (vecxz the bar's
        direction; refused where it lies along the bar)."""
        label = f"leg {k + 1}"
        if self.detail.lever is None:
            self.m.rigid_link(joint_side, axis_node, name=f"{label} {which} lever (rigid)")
            return
        u = _unit(self.pts[leg.platform_point] - self.pts[f"leg{k}.joint"])
        d = _unit(np.subtract(self.m.nodes[axis_node], self.m.nodes[joint_side]))
        if np.linalg.norm(np.cross(u, d)) < 1e-6:
            raise ModelError(f"detail.offsets.lever: leg {k + 1}'s {which} lever lies along its bar (the offset runs "
                             "along the leg's axis at this pose), so its section's axes are undefined: give an offset "
                             "across the leg, or a rigid lever")
        self.bar(self.detail.lever, axis_node, joint_side, self.options.elements_per_member, u,
                 f"{label} {which} lever", f"lever_{which[0].upper()}_{k + 1}", "detail.offsets.lever")

    def bushed(self, leg_node: int, joint: str, k: int) -> int:
        """The node an ideal ``joint`` ("universal", "spherical") of leg k holds on the leg's side:
        ``leg_node`` itself, or -- where the detail gives that joint a bushing -- a joint body
        where ``leg_node`` is, joined to it by the bushing (its 6x6 on u_leg - u_body)."""
        K = None if self.detail is None else getattr(self.detail, joint)
        if K is None:
            return leg_node
        letter = joint[0].upper()
        body = self.m.add_node(*self.m.nodes[leg_node], name=f"leg {k + 1} {joint} joint body")
        self.frame.recipes.append(self.frame.recipes[leg_node])
        self.frame.spring_groups[f"joint_{letter}_{k + 1}"] = [
            self.m.add_bushing(body, leg_node, K, name=f"leg {k + 1} {joint} joint bushing")]
        return body

    def behind(self, base: str, tip: str, length: float, name: str, key: str) -> int:
        self.frame.recipes.append(("behind", base, tip, length))
        x = self.pts[base] - length * _unit(self.pts[tip] - self.pts[base])
        self.frame.nodes[key] = self.m.add_node(*x, name=name)
        return self.frame.nodes[key]

    def member(self, i: int, j: int, section, n: int, vecxz, name: str, group: str) -> None:
        """A straight member i -> j of n elements: the exact tapered elements, or with
        ``taper: stepped`` uniform elements with the section at mid-element (``section`` then a
        function of xi)."""
        first = len(self.m.beams)
        if self.options.taper == "exact":
            chain = self.m.add_member(i, j, section, n, vecxz, name=name)
        else:
            p0, p1 = np.array(self.m.nodes[i]), np.array(self.m.nodes[j])
            chain = [i] + [self.m.add_node(*(p0 + (p1 - p0) * s / n), name=f"{name} node {s}") for s in range(1, n)]
            chain.append(j)
            member = self.m.n_members
            for s in range(n):
                part = section if isinstance(section, SpaceSection) else section((s + 0.5) / n)
                self.m.add_beam(chain[s], chain[s + 1], part, vecxz, name=f"{name} element {s}", member=member)
        self.frame.recipes.extend(("between", i, j, s / n) for s in range(1, n))
        self.frame.groups.setdefault(group, []).extend(range(first, len(self.m.beams)))

    def bar(self, bar, i: int, j: int, n: int, vecxz, name: str, group: str, path: str) -> None:
        section = bar_section(bar, path) if self.options.taper == "exact" else (
            lambda xi: bar_section(bar, path, xi))
        self.member(i, j, section, n, vecxz, name, group)


def _check_leg_chain(machine: SpatialMachine) -> None:
    for k, leg in enumerate(machine.legs):
        if leg.type == "PUS" and leg.bar is None or leg.type == "RUS" and leg.bar is None and leg.crank is None:
            what = "rod's" if leg.type == "PUS" else "rod's or the crank's"
            raise ModelError(f"legs[{k}].bar: the FE model needs the {what} section: a {leg.type} leg without a "
                             "beam is a chain of rigid joints from the ground to the platform, a closed loop the "
                             "solver's constraint elimination cannot take")


def build_spatial_frame(machine: SpatialMachine, config: SpatialConfiguration, options: FemOptions,
                        index: int = 0, two_force_bars: bool = False, detail=None) -> SpatialFrame:
    """The frame model of pose ``index`` of ``config`` (see the module docstring; ``two_force_bars``:
    the bars' ends turn with their starts, for static loads at the joints; ``detail``: the
    relaxed assumptions, None: the analytic model's)."""
    if options.taper not in ("exact", "stepped"):
        raise ModelError(f"fem.taper: unknown {options.taper!r}: use exact or stepped")
    _check_leg_chain(machine)
    b = _Builder(machine, config, options, index, two_force_bars, detail)
    b.two_force_bars = two_force_bars and not b.bends
    m, nodes = b.m, b.frame.nodes
    P = b.node("P", "platform P", "P")
    for leg in machine.legs:
        name = leg.platform_point
        if name not in nodes:
            if np.any(machine.platform[name]):
                m.rigid_link(P, b.node(name, f"platform {name}", name), name=f"platform P-{name}")
            else:
                nodes[name] = P
    length = DRIVE_LENGTH * platform_size(machine)
    for k, leg in enumerate(machine.legs):
        _leg(b, k, leg, length)
    b.frame.components = tuple(name for name, _ in part_components(machine)) + tuple(
        name for name in (*b.frame.spring_groups, *b.frame.groups) if name.startswith(("joint_", "lever_")))
    return b.frame



def _ups(b: _Builder, k: int, leg, G: int, first: NDArray, second: NDArray, drive_length: float):
    """A UPS leg's universal joint and drive: (the bar's proximal node, a node the rigid bar
    ends on (None: the bar is a beam), the force carrier where the bar is rigid)."""
    m, key, label = b.m, f"leg{k}", f"leg {k + 1}"
    e_u = None if b.detail is None else b.detail.universal_offset
    if e_u is None:
        U = b.node(f"{key}.base", f"{label} lower body at the universal joint", f"{key}.base")
        m.universal(G, b.bushed(U, "universal", k), first, second, name=f"{label} universal joint")
    else:   # the joint at U' = U + e_u, a lever from it to the bar's axis at U
        body = b.offset(f"{key}.base", e_u, f"{label} lower body at the universal joint", False, f"{key}.base")
        m.universal(G, b.bushed(body, "universal", k), first, second, name=f"{label} universal joint")
        U = b.node(f"{key}.base", f"{label} lower body on the leg's axis")
        b.lever(k, leg, body, U, "universal")
    if leg.drive is None:
        return U, None, None
    if b.bends:   # the bar bends: an exact prismatic drive
        piston = b.node(f"{key}.base", f"{label} bar start (piston)", f"{key}.bar_start")
        u = _unit(b.pts[leg.platform_point] - b.pts[f"{key}.base"])
        m.prismatic(U, piston, u, name=f"{label} actuated joint")
        b.frame.spring_groups[f"drive_{k + 1}"] = [m.add_spring(U, piston, leg.drive.stiffness, u,
                                                                name=f"{label} drive")]
        return piston, None, None
    D = b.behind(f"{key}.base", leg.platform_point, drive_length, f"{label} drive end", f"{key}.drive")
    E = leg.bar.E if leg.bar is not None else 2.0e11
    section = drive_section(leg.drive.stiffness, drive_length, E, f"machine.legs[{k}].drive")
    b.member(U, D, section, 1, first, f"{label} drive", f"drive_{k + 1}")
    if leg.bar is None:   # D follows the rigid bar from the platform's side
        return None, D, (f"drive_{k + 1}", D)
    for dof in ("rx", "ry", "rz"):   # the prismatic joint's rotational half: the piston turns with the cylinder
        m.mpc((D, dof), [((U, dof), 1.0)], name=f"{label} drive {dof}")
    start = b.node(f"{key}.base", f"{label} bar start", f"{key}.bar_start")
    m.rigid_link(D, start, name=f"{label} drive to bar")
    return start, None, None


def _actuated(b: _Builder, k: int, leg, G: int, point: str, name: str, joint, spring, direction) -> int:
    """The body at ``point`` on leg k's actuated joint: held to the ground node G by ``joint``
    (the model's prismatic or revolute along ``direction``) with the drive as ``spring`` (its
    add_spring or add_rotational_spring) between the body and G; locked (a rigid link) where the
    leg has no drive."""
    label = f"leg {k + 1}"
    body = b.node(point, f"{label} {name}", point)
    if leg.drive is None:
        b.m.rigid_link(G, body, name=f"{label} {name} (rigid drive)")
        return body
    joint(G, body, direction, name=f"{label} actuated joint")
    b.frame.spring_groups[f"drive_{k + 1}"] = [spring(body, G, leg.drive.stiffness, direction, name=f"{label} drive")]
    return body


def _slider(b: _Builder, k: int, leg, G: int) -> int:
    """A PUS leg's slider on its rail (its drive a spring along the rail) and rigid offset: the
    universal joint's proximal node (at U + e_u where the detail offsets the joint)."""
    slider = _actuated(b, k, leg, G, f"leg{k}.slider", "slider", b.m.prismatic, b.m.add_spring, leg.rail)
    e_u = None if b.detail is None else b.detail.universal_offset
    if e_u is not None:
        joint = b.offset(f"leg{k}.joint", e_u, f"leg {k + 1} universal joint (slider side)", False)
    elif not np.any(leg.offset):
        return slider
    else:
        joint = b.node(f"leg{k}.joint", f"leg {k + 1} universal joint (slider side)")
    b.m.rigid_link(slider, joint, name=f"leg {k + 1} offset")
    return joint


def _crank(b: _Builder, k: int, leg, G: int) -> int:
    """An RUS leg's actuated revolute (its drive a rotational spring about the axis) and crank:
    the crank's end, the universal joint's proximal node."""
    label = f"leg {k + 1}"
    root = _actuated(b, k, leg, G, f"leg{k}.base", "crank root", b.m.revolute, b.m.add_rotational_spring, leg.axis)
    end = b.node(f"leg{k}.joint", f"{label} crank end")
    if leg.crank is not None:
        b.bar(leg.crank, root, end, b.options.elements_per_member, leg.axis, f"{label} crank", f"crank_{k + 1}",
              f"machine.legs[{k}].crank")
    else:
        b.m.rigid_link(root, end, name=f"{label} crank (rigid)")
    return end


def _spherical_sides(b: _Builder, k: int, leg, end: int) -> tuple[int, int]:
    """(the platform's node, the leg's node) of leg k's spherical joint: the platform point and
    the bar's end ``end``, or -- with an offset -- the platform reaching S = A + R e by a rigid
    link and the lever (rigid, or a beam) from ``end`` to S; the leg's node behind a bushing
    where the detail gives one (:meth:`_Builder.bushed`)."""
    top, detail = leg.platform_point, b.detail
    if detail is None or detail.offset is None:
        return b.frame.nodes[top], b.bushed(end, "spherical", k)
    label, e = f"leg {k + 1}", np.asarray(detail.offset, dtype=float)
    platform = b.offset(top, e, f"{label} platform at the spherical joint")
    b.m.rigid_link(b.frame.nodes["P"], platform, name=f"platform P-{label} spherical joint")
    tip = b.offset(top, e, f"{label} lever end")
    b.lever(k, leg, tip, end, "spherical")
    return platform, b.bushed(tip, "spherical", k)


def _leg(b: _Builder, k: int, leg, drive_length: float) -> None:
    """Leg k from its ground node to the spherical joint at its platform point.  Constraints
    point away from the leg's beams (each node the slave of one joint), so that a rigid bar's or
    rod's link runs from the platform's side."""
    m, nodes, pts = b.m, b.frame.nodes, b.pts
    label, key, top = f"leg {k + 1}", f"leg{k}", leg.platform_point
    first = np.asarray(leg.universal.axis, dtype=float)
    if leg.type == "RUS":
        first = _turned(first, np.asarray(leg.axis, dtype=float), b.q[None, k])[0]
    second = _unit(np.cross(first, pts[top] - pts[f"{key}.joint"]))
    if leg.type == "UPS" and b.detail is not None and b.detail.universal_offset is not None:
        G = b.offset(f"{key}.base", b.detail.universal_offset, f"{label} ground", False, f"{key}.ground")
    else:
        G = b.node(f"{key}.slider" if leg.type == "PUS" else f"{key}.base", f"{label} ground", f"{key}.ground")
    m.fix(G, name=f"{label} ground")
    if leg.type == "UPS":
        start, rigid, carrier = _ups(b, k, leg, G, first, second, drive_length)
    else:
        joint = _slider(b, k, leg, G) if leg.type == "PUS" else _crank(b, k, leg, G)
        nodes[f"{key}.joint"] = joint
        start = b.node(f"{key}.joint", f"{label} rod start", f"{key}.bar_start")
        rigid, carrier = (start, (f"crank_{k + 1}", joint)) if leg.bar is None else (None, None)
        master, slave = (start, joint) if leg.bar is None else (joint, start)
        if b.detail is not None and b.detail.universal_offset is not None:   # PUS: the rod's side at U'
            slave = b.offset(f"{key}.joint", b.detail.universal_offset, f"{label} rod side of the universal joint",
                             False)
            b.lever(k, leg, slave, start, "universal")
        m.universal(master, b.bushed(slave, "universal", k), first, second,
                    name=f"{label} universal joint")
    end = b.node(top, f"{label} bar end", f"{key}.bar_end")
    m.spherical(*_spherical_sides(b, k, leg, end), name=f"{label} spherical joint")
    what = "bar" if leg.type == "UPS" else "rod"
    if rigid is not None:
        m.rigid_link(end, rigid, name=f"{label} {what} (rigid)")
    else:
        b.bar(leg.bar, start, end, b.options.elements_per_bar, first, f"{label} {what}", f"bar_{k + 1}",
              f"machine.legs[{k}].bar")
        for dof in ("rx", "ry", "rz") if b.two_force_bars else ():   # straight and untwisted: see the module
            m.mpc((end, dof), [((start, dof), 1.0)], name=f"{label} {what} end {dof}")
        carrier = (f"bar_{k + 1}", end)
    b.frame.carriers.append(carrier)
