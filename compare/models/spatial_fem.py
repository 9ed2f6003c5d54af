"""The finite-element model of a described spatial machine (analytic.spatial), on :mod:`fem.space`.

Generated from the same description as the generic analytic model
(:mod:`analytic.spatial.model`), with the same assumptions, so both agree to rounding:

- the platform: its tool point P (6 DOF, loaded) and every platform point a leg uses, joined by
  rigid links;
- every leg from a fixed ground node (``leg{k}.ground``) to a node at its platform point
  (``leg{k}.bar_end``), joined to the platform by a spherical joint;
- UPS: a universal joint at the base (first axis ``universal.axis``, fixed to the ground; second
  axis the normalized cross product of it and the leg) to the leg's lower body; the drive, a
  spring k along the leg, is a beam of fixed length l_d behind the joint whose EA / l_d = k (a
  prismatic joint with a spring would keep its template direction in the batch, which does not
  turn with the leg); the bar as a beam member (``elements_per_bar`` elements) from the joint
  to the platform point;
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

Load cases: unit fx, fy, fz, mx, my, mz at P (the columns of the 6x6 compliance, one
factorization), then the wrench.  Conventions: wrench (fx, fy, fz, mx, my, mz) at P in ground
axes; deflection (dx, dy, dz, rx, ry, rz) of P, small rotations about the ground axes.

The batched path (:func:`analyze_spatial_fem_batch`) plans the frame of the first pose once
(:func:`fem.space.batch.plan_batch`) and solves every pose from its nodes' coordinates.  The
batch keeps the template's joint axes: its universal joints' second axes stay those of the
first pose -- the same results, since a universal joint off its singularity transmits no moment
whatever the direction it locks (only that the leg's spin is held).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from analytic.spatial import SpatialConfiguration, SpatialMachine
from analytic.spatial.kinematics import _turned, spatial_pose_text
from analytic.spatial.model import components as part_components
from analytic.spatial.model import platform_size
from fem import SpaceFrameModel, SpaceSection
from fem.errors import ModelError

from compare.casefiles.case import FemOptions
from compare.models.paper_fem import FemAnalysis

N_UNIT = 6
"""Unit wrench load cases (fx .. mz at P); the wrench is case N_UNIT."""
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
        behind ``base`` on the line from ``tip``) or ("between", node i, node j, t).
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
        """(n_poses, k, 3) coordinates of the nodes (all, or ``nodes``) at every pose of ``config``."""
        pts = {name: np.asarray(x, dtype=float) for name, x in config.points.items()}
        out = np.empty((len(config.poses), len(self.recipes), 3))
        for k, recipe in enumerate(self.recipes):
            if recipe[0] == "at":
                out[:, k] = pts[recipe[1]]
            elif recipe[0] == "behind":
                _, base, tip, length = recipe
                d = pts[tip] - pts[base]
                out[:, k] = pts[base] - length * d / np.linalg.norm(d, axis=1, keepdims=True)
            else:
                _, i, j, t = recipe
                out[:, k] = out[:, i] + t * (out[:, j] - out[:, i])
        return out if nodes is None else out[:, np.asarray(nodes, dtype=int)]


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


def drive_section(k: float, length: float, E: float) -> SpaceSection:
    """A beam of ``length`` whose axial stiffness E A / length is the drive's ``k`` (N/m); its
    bending (12 E I / l^3 = k) and torsion do not enter (the leg carries only its axial force)."""
    A = k * length / E
    I = A * length**2 / 12.0
    return SpaceSection(E=E, G=E / (2.0 * (1.0 + POISSON)), A=A, Iy=I, Iz=I, J=2.0 * I, name="drive")


def _unit(v: NDArray) -> NDArray:
    return v / np.linalg.norm(v)


class _Builder:
    def __init__(self, machine: SpatialMachine, config: SpatialConfiguration, options: FemOptions, index: int):
        self.machine, self.options = machine, options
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
                        index: int = 0) -> SpatialFrame:
    """The frame model of pose ``index`` of ``config`` (see the module docstring)."""
    if options.taper not in ("exact", "stepped"):
        raise ModelError(f"fem.taper: unknown {options.taper!r}: use exact or stepped")
    _check_leg_chain(machine)
    b = _Builder(machine, config, options, index)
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
    b.frame.components = tuple(name for name, _ in part_components(machine))
    return b.frame


def _leg(b: _Builder, k: int, leg, drive_length: float) -> None:
    m, nodes, pts = b.m, b.frame.nodes, b.pts
    label, key = f"leg {k + 1}", f"leg{k}"
    top, joint_point = leg.platform_point, f"{key}.joint"
    first = np.asarray(leg.universal.axis, dtype=float)
    if leg.type == "RUS":
        first = _turned(first, np.asarray(leg.axis, dtype=float), b.q[None, k])[0]
    second = _unit(np.cross(first, pts[top] - pts[joint_point]))
    ground_point = f"{key}.slider" if leg.type == "PUS" else f"{key}.base"
    G = b.node(ground_point, f"{label} ground", f"{key}.ground")
    m.fix(G, name=f"{label} ground")
    drive, rigid = f"drive_{k + 1}", None
    if leg.type == "UPS":
        U = b.node(f"{key}.base", f"{label} lower body at the universal joint", f"{key}.base")
        m.universal(G, U, first, second, name=f"{label} universal joint")
        proximal, carrier = U, None
        if leg.drive is not None:
            D = b.behind(f"{key}.base", top, drive_length, f"{label} drive end", f"{key}.drive")
            E = leg.bar.E if leg.bar is not None else 2.0e11
            b.member(U, D, drive_section(leg.drive.stiffness, drive_length, E), 1, first, f"{label} drive", drive)
            if leg.bar is None:
                rigid, carrier = D, (drive, D)
            else:
                proximal = b.node(f"{key}.base", f"{label} bar start", f"{key}.bar_start")
                m.rigid_link(D, proximal, name=f"{label} drive to bar")
    else:
        if leg.type == "PUS":
            joint = b.node(f"{key}.slider", f"{label} slider", f"{key}.slider")
            if leg.drive is not None:
                m.prismatic(G, joint, leg.rail, name=f"{label} slider on its rail")
                b.frame.spring_groups[drive] = [m.add_spring(joint, G, leg.drive.stiffness, leg.rail,
                                                             name=f"{label} drive")]
            else:
                m.rigid_link(G, joint, name=f"{label} slider (rigid drive)")
            if np.any(leg.offset):
                slider, joint = joint, b.node(joint_point, f"{label} universal joint (slider side)")
                m.rigid_link(slider, joint, name=f"{label} offset")
        else:  # RUS
            root = b.node(f"{key}.base", f"{label} crank root", f"{key}.base")
            if leg.drive is not None:
                m.revolute(G, root, leg.axis, name=f"{label} actuated revolute")
                b.frame.spring_groups[drive] = [m.add_rotational_spring(root, G, leg.drive.stiffness, leg.axis,
                                                                        name=f"{label} drive")]
            else:
                m.rigid_link(G, root, name=f"{label} revolute (rigid drive)")
            joint = b.node(joint_point, f"{label} crank end")
            if leg.crank is not None:
                b.bar(leg.crank, root, joint, b.options.elements_per_member, leg.axis, f"{label} crank",
                      f"crank_{k + 1}", f"machine.legs[{k}].crank")
            else:
                m.rigid_link(root, joint, name=f"{label} crank (rigid)")
        nodes[joint_point] = joint
        proximal = b.node(joint_point, f"{label} rod start", f"{key}.bar_start")
        carrier = (f"crank_{k + 1}", joint) if leg.bar is None else None
        if leg.bar is None:   # the constraints point away from the crank: from the platform to its end
            rigid = proximal
            m.universal(proximal, joint, first, second, name=f"{label} universal joint")
        else:
            m.universal(joint, proximal, first, second, name=f"{label} universal joint")
    end = b.node(top, f"{label} bar end", f"{key}.bar_end")
    m.spherical(nodes[top], end, name=f"{label} spherical joint")
    if rigid is not None:
        m.rigid_link(end, rigid, name=f"{label} {'bar' if leg.type == 'UPS' else 'rod'} (rigid)")
    else:
        b.bar(leg.bar, proximal, end, b.options.elements_per_bar, first, f"{label} {'bar' if leg.type == 'UPS' else 'rod'}",
              f"bar_{k + 1}", f"machine.legs[{k}].bar")
        carrier = (f"bar_{k + 1}", end)
    b.frame.carriers.append(carrier)


# ------------------------------------------------------------------------------ analysis
@dataclass(frozen=True)
class SpatialFemAnalysis(FemAnalysis):
    """FE results at n poses of a spatial machine: the fields of
    :class:`~compare.models.paper_fem.FemAnalysis` in six dimensions --

    displacement (n, 6)       (dx, dy, dz, rx, ry, rz) of P under the wrench, m and rad;
    compliance (n, 6, 6)      column j: P's deflection under the unit wrench j (fx .. mz);
    stiffness (n, 6, 6)       its inverse;
    joint_forces (n, 6)       F_k: the spherical joint's force on leg k projected on the leg
                              (from its universal joint to its platform point), tension positive
                              -- the analytic model's convention;
    nut_forces (n, 6)         each drive's force (N) or torque (N m, RUS), the analytic model's
                              c_drive F_k: UPS the leg's force (the drive beam behind the
                              universal joint is compressed by the leg's tension: -N), PUS the
                              rail spring's and RUS the rotational spring's (stretched or
                              wound positive); NaN for a leg without a drive;
    energies (n, k)           per part of ``components`` (bar_k, crank_k, drive_k), J --

    and ``reactions`` (n, 6, 6): the wrench (fx, fy, fz, mx, my, mz; N, N m, ground axes, the
    moment about the leg's ground node) the ground exerts on each leg under the wrench.
    """

    reactions: NDArray[np.float64] | None = None

    def take(self, keep: NDArray[np.bool_]) -> "SpatialFemAnalysis":
        from dataclasses import fields

        base = FemAnalysis.take(self, keep)
        index = np.flatnonzero(keep)
        return SpatialFemAnalysis(**{f.name: getattr(base, f.name) for f in fields(FemAnalysis)},
                                  reactions=None if self.reactions is None else self.reactions[index])


def wrench_at_p(wrench, n: int) -> NDArray[np.float64]:
    """(n, 6) wrenches (fx, fy, fz, mx, my, mz) at P from one (6,) or one per pose."""
    W = np.asarray(wrench, dtype=float)
    if W.shape[-1:] != (N_UNIT,):
        raise ValueError(f"a wrench of a spatial machine has 6 components (fx, fy, fz, mx, my, mz), got shape {W.shape}")
    return np.broadcast_to(W, (n, N_UNIT))


def _loads(frame: SpatialFrame, W: NDArray) -> NDArray[np.float64]:
    """(n_dof, 7): the unit wrenches at P, then ``W``."""
    F = np.zeros((frame.model.n_dof, N_UNIT + 1))
    P = 6 * frame.nodes["P"]
    F[P:P + 6, :N_UNIT] = np.eye(N_UNIT)
    F[P:P + 6, N_UNIT] = W
    return F


def _leg_directions(machine: SpatialMachine, config: SpatialConfiguration) -> NDArray[np.float64]:
    """(n, 6, 3) unit vectors from each leg's universal joint to its platform point."""
    v = config.leg_vectors().astype(float)
    return v / np.linalg.norm(v, axis=2, keepdims=True)


def _check_detail(detail) -> None:
    if detail is not None and detail.relaxed:
        raise ModelError(f"detail: {', '.join(detail.relaxed)} not available for spatial machines yet (the FE model "
                         "is built with the analytic model's assumptions)")


def iter_spatial_solutions(machine: SpatialMachine, config: SpatialConfiguration, wrench, options: FemOptions,
                           check: bool = True):
    """Yield each pose's :class:`fem.space.solution.SpaceSolution` (its ``model`` the frame), for
    the seven load cases (unit fx .. mz at P, then the wrench); one model in memory at a time."""
    W = wrench_at_p(wrench, len(config.poses))
    for index in range(len(config.poses)):
        frame = build_spatial_frame(machine, config, options, index)
        yield frame.model.solve(_loads(frame, W[index]), check=check)


def _empty(machine: SpatialMachine) -> SpatialFemAnalysis:
    names = tuple(name for name, _ in part_components(machine))
    six, legs = np.zeros((0, N_UNIT)), np.zeros((0, machine.n_legs))
    return SpatialFemAnalysis(six, np.zeros((0, 6, 6)), np.zeros((0, 6, 6)), legs, legs, np.zeros((0, len(names))),
                              names, stiffness_ratio=np.zeros(0), status=np.zeros(0, dtype=int),
                              reactions=np.zeros((0, machine.n_legs, 6)))


def _inverse(C: NDArray) -> NDArray[np.float64]:
    """K = C^-1 where C is finite (NaN elsewhere: a pose the batch could not solve)."""
    K = np.full_like(C, np.nan)
    ok = np.all(np.isfinite(C), axis=(1, 2))
    K[ok] = np.linalg.inv(C[ok])
    return K


def analyze_spatial_fem(machine: SpatialMachine, config: SpatialConfiguration, wrench, options: FemOptions,
                        check: bool = True, detail=None) -> SpatialFemAnalysis:
    """The FE model of ``machine`` built and solved at every pose of ``config``, one model at a
    time (the frames and solutions are kept, for VTK files and figures)."""
    _check_detail(detail)
    n = len(config.poses)
    if n == 0:
        return _empty(machine)
    W, w = wrench_at_p(wrench, n), _leg_directions(machine, config)
    out = {key: [] for key in ("d", "C", "F", "fN", "U", "R", "ratio")}
    frames, solutions = [], []
    for index in range(n):
        frame = build_spatial_frame(machine, config, options, index)
        sol = frame.model.solve(_loads(frame, W[index]), check=check)
        uP = sol.u[:, frame.nodes["P"]]
        out["C"].append(uP[:N_UNIT].T)
        out["d"].append(uP[N_UNIT])
        out["F"].append([sol.constraint_force(f"leg {k + 1} spherical joint", N_UNIT)[:3] @ w[index, k]
                         for k in range(machine.n_legs)])
        nut = np.full(machine.n_legs, np.nan)
        for k, leg in enumerate(machine.legs):
            if leg.drive is not None and leg.type == "UPS":
                nut[k] = -sol.section_end_forces[N_UNIT, frame.groups[f"drive_{k + 1}"][0], 1, 0]  # -N: see nut_forces
            elif leg.drive is not None:
                nut[k] = sol.spring_forces[N_UNIT, frame.spring_groups[f"drive_{k + 1}"][0]]
        out["fN"].append(nut)
        out["U"].append([sol.beam_energy[N_UNIT, frame.groups[c]].sum() if c in frame.groups
                         else sol.link_energy[N_UNIT, frame.spring_groups[c]].sum() for c in frame.components])
        reactions = sol.reactions(N_UNIT)
        out["R"].append([reactions[frame.nodes[f"leg{k}.ground"]] for k in range(machine.n_legs)])
        out["ratio"].append(sol.condition)
        frames.append(frame)
        solutions.append(sol)
    C = np.array(out["C"])
    return SpatialFemAnalysis(displacement=np.array(out["d"]), compliance=C, stiffness=_inverse(C),
                              joint_forces=np.array(out["F"]), nut_forces=np.array(out["fN"]),
                              energies=np.array(out["U"]), components=frames[0].components, frames=frames,
                              solutions=solutions, stiffness_ratio=np.array(out["ratio"]),
                              status=np.zeros(n, dtype=int), reactions=np.array(out["R"]))


@dataclass(frozen=True)
class _BatchHandles:
    """Where the batch finds each result: segment indices of the parts and leg carriers."""

    part_segments: dict[str, list[int]]
    carriers: list[tuple[int, int]]         # (segment, 0: its first node, 1: its last) per leg
    drive_segments: dict[int, int]          # UPS leg -> its drive's segment
    springs: dict[int, int]                 # PUS, RUS leg -> its drive's link


def _batch_handles(frame: SpatialFrame, plan) -> _BatchHandles:
    of_beam = {beam: c for c, seg in enumerate(plan.segments) for beam in seg.beams}
    parts = {name: sorted({of_beam[beam] for beam in beams}) for name, beams in frame.groups.items()}
    carriers = []
    for group, node in frame.carriers:
        for c in parts[group]:
            seg = plan.segments[c]
            if node in (seg.nodes[0], seg.nodes[-1]):
                carriers.append((c, int(node == seg.nodes[-1])))
                break
    drives = {k: parts[f"drive_{k + 1}"][0] for k in range(len(frame.carriers)) if f"drive_{k + 1}" in parts}
    springs = {k: frame.spring_groups[f"drive_{k + 1}"][0] for k in range(len(frame.carriers))
               if f"drive_{k + 1}" in frame.spring_groups}
    return _BatchHandles(parts, carriers, drives, springs)


def _raise_at_pose(sol, poses: NDArray) -> None:
    from fem.batch import MECHANISM, OK
    from fem.errors import IllConditionedError, MechanismError

    i = int(np.flatnonzero(sol.status != OK)[0])
    text = f"the FE model of the machine at {spatial_pose_text(poses[i])} is {sol.messages[i]}"
    if sol.status[i] == MECHANISM:
        raise MechanismError(text, [], np.inf)
    raise IllConditionedError(text, float(sol.stiffness_ratio[i]))


def _batch_block(frame: SpatialFrame, plan, handles: _BatchHandles, sol, W: NDArray, X: NDArray,
                 w: NDArray) -> dict[str, NDArray]:
    """The results of one chunk: the wrench case by superposition of the six unit cases."""
    pos = plan.node_position
    p = pos[frame.nodes["P"]]
    U = np.einsum("nj,njra->nra", W, sol.u)                     # (n, n_r, 6) under the wrench
    Q = np.einsum("nj,njsa->nsa", W, sol.segment_end_forces)    # (n, n_seg, 12)
    n, n_legs = len(W), len(handles.carriers)
    F, R = np.empty((n, n_legs)), np.empty((n, n_legs, 6))
    for k, (c, last) in enumerate(handles.carriers):
        seg = plan.segments[c]
        f = Q[:, c, 6 * last:6 * last + 6]
        F[:, k] = np.sum(f[:, :3] * w[:, k], axis=1)
        lever = X[:, pos[seg.nodes[-1 if last else 0]]] - X[:, pos[frame.nodes[f"leg{k}.ground"]]]
        R[:, k] = -np.concatenate([f[:, :3], f[:, 3:] + np.cross(lever, f[:, :3])], axis=1)
    nut = np.full((n, n_legs), np.nan)
    for k, c in handles.drive_segments.items():
        seg = plan.segments[c]
        x = X[:, pos[seg.nodes[-1]]] - X[:, pos[seg.nodes[0]]]
        nut[:, k] = -np.sum(Q[:, c, 6:9] * x, axis=1) / np.linalg.norm(x, axis=1)   # see nut_forces
    links = frame.model.links
    for k, s in handles.springs.items():
        i, j, _ = links[s]
        kind, stiffness, d = frame.model.link_kinds[s]
        part = slice(0, 3) if kind == "spring" else slice(3, 6)
        nut[:, k] = stiffness * ((U[:, pos[j], part] - U[:, pos[i], part]) @ np.asarray(d))
    energy = []
    for name in frame.components:
        if name in handles.part_segments:
            total = np.zeros(n)
            for c in handles.part_segments[name]:
                seg = plan.segments[c]
                ends = np.concatenate([U[:, pos[seg.nodes[0]]], U[:, pos[seg.nodes[-1]]]], axis=1)
                total += 0.5 * np.sum(Q[:, c] * ends, axis=1)
        else:
            i, j, K6 = links[frame.spring_groups[name][0]]
            du = U[:, pos[j]] - U[:, pos[i]]
            total = 0.5 * np.einsum("na,ab,nb->n", du, K6, du)
        energy.append(total)
    C = np.swapaxes(sol.u[:, :N_UNIT, p], 1, 2)
    return {"C": C, "K": _inverse(C), "d": U[:, p], "F": F, "fN": nut, "U": np.stack(energy, axis=1), "R": R,
            "ratio": sol.stiffness_ratio, "status": sol.status}


def analyze_spatial_fem_batch(machine: SpatialMachine, config: SpatialConfiguration, wrench, options: FemOptions,
                              chunk: int | None = None, progress=None, on_failure: str = "raise",
                              detail=None) -> SpatialFemAnalysis:
    """The results of :func:`analyze_spatial_fem` from the batched solver (:mod:`fem.space.batch`):
    the frame of the first pose planned once, the retained nodes' coordinates at every pose.
    ``on_failure``: "raise" (a MechanismError or IllConditionedError naming the first pose the
    solver refuses) or "mask" (NaN there, the verdict in ``status`` and ``messages``)."""
    from fem.batch import OK, default_chunk
    from fem.space.batch import plan_batch, solve_batch

    _check_detail(detail)
    n = len(config.poses)
    if n == 0:
        return _empty(machine)
    W = wrench_at_p(wrench, n)
    frame = build_spatial_frame(machine, config, options, 0)
    P = frame.nodes["P"]
    plan = plan_batch(frame.model, loaded_nodes=[P])
    handles = _batch_handles(frame, plan)
    loads = np.zeros((N_UNIT, len(plan.retained), 6))
    loads[:, plan.node_position[P]] = np.eye(N_UNIT)
    step = default_chunk(plan) if chunk is None else chunk
    parts: dict[str, NDArray] = {}
    messages: dict[int, str] = {}
    for start in range(0, n, step):
        stop = min(start + step, n)
        sub = config.take(slice(start, stop))
        X = frame.coordinates(sub, plan.retained)
        sol = solve_batch(plan, X, loads, on_failure="mask", chunk=step)
        if on_failure == "raise" and np.any(sol.status != OK):
            _raise_at_pose(sol, sub.poses)
        block = _batch_block(frame, plan, handles, sol, W[start:stop], X, _leg_directions(machine, sub))
        messages.update({start + i: text for i, text in sol.messages.items()})
        for key, value in block.items():
            if key not in parts:
                parts[key] = np.empty((n,) + value.shape[1:], dtype=value.dtype)
            parts[key][start:stop] = value
        if progress is not None:
            progress(stop - start)
    return SpatialFemAnalysis(displacement=parts["d"], compliance=parts["C"], stiffness=parts["K"],
                              joint_forces=parts["F"], nut_forces=parts["fN"], energies=parts["U"],
                              components=frame.components, stiffness_ratio=parts["ratio"],
                              status=parts["status"].astype(int), messages=messages, reactions=parts["R"])
