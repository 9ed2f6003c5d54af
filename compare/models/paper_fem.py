"""The 2PRR-PPR machine as a finite-element frame on :mod:`fem`, at one pose.

The model has the analytic model's assumptions (paper-equivalent), so both must agree:

- chains 1 and 2: nut N_i on its rail (free along z, y and rotation held) on the motor spring
  K_m along z; offset N_i-R_i a rigid link; revolute at R_i; the double bar R_i-A (R_i-B) as
  ``elements_per_bar`` beam elements with the bar model's section (``count`` x the per-bar area
  and inertia for ``tapered``); revolute at A (B);
- chain 3: the carriage at C, joined to the platform by a revolute, free along z (the passive
  prismatic of the guide rod), rotation held, on the motor-3 spring along y;
- the platform P-A-B-C rigid (rigid links from P); the wrench at P.

Four load cases are solved on one factorization: unit f_y, f_z, m_x (the columns of the
compliance matrix) and the case wrench.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from analytic.compliance import COMPONENTS, energy_shares
from analytic.geometry import LinearLaw, RobotParameters
from analytic.kinematics import Configuration
from analytic.structure import Detail, MemberSection
from fem import FrameModel, ModelError, Section
from fem.sections import SquaredLinear
from fem.batch import OK
from fem.solve import Solution

from compare.casefiles.case import FemOptions

LOAD_CASES = ("unit_fy", "unit_fz", "unit_mx", "wrench")
WRENCH_CASE = LOAD_CASES.index("wrench")


def chains_by_group(plan, groups: dict[str, list[int]]) -> dict[str, list[int]]:
    """The batch plan's chains (:attr:`fem.batch.BatchPlan.chains` indices) that lie wholly in each
    group of beam elements (a bar, a crank, a platform member), in chain order."""
    out: dict[str, list[int]] = {}
    for c, chain in enumerate(plan.chains):
        for group, beams in groups.items():
            if set(chain.beams) <= set(beams):
                out.setdefault(group, []).append(c)
    return out


@dataclass(frozen=True)
class RobotFrame:
    """The frame model of the machine and the handles to read its results.

    Attributes
    ----------
    model : FrameModel
    nodes : dict of str to int
        P, A, B, C (platform), N1, R1, N2, R2 (nuts, revolutes), N3 (carriage), and the bar
        end nodes bar1_R, bar1_A, bar2_R, bar2_B.
    bar_elements : dict of str to (n,) int ndarray
        Beam elements of "bar_1" and "bar_2", from R to the platform.
    springs : dict of str to int
        "motor_1".."motor_3": indices into model.springs.
    recipes : list of (str, str, float, (float, float))
        How to place each node at any pose: ``a + t (b - a) + const`` with a, b configuration
        points by name ("O" is the origin).
    groups : dict of str to list of int
        Beam elements of each compliant component (bar_1, bar_2, platform, offset_1, ...).
    spring_groups : dict of str to list of int
        Springs of each component (motor_1..3, joints).
    detail : Detail or None
        The relaxed assumptions the frame was built with.
    """

    model: FrameModel
    nodes: dict[str, int]
    bar_elements: dict[str, NDArray[np.int_]]
    springs: dict[str, int]
    recipes: list[tuple[str, str, float, tuple[float, float]]]
    groups: dict[str, list[int]] = field(default_factory=dict)
    spring_groups: dict[str, list[int]] = field(default_factory=dict)
    detail: Detail | None = None

    @property
    def components(self) -> tuple[str, ...]:
        """Component names in report order: the analytic ones first, then the others."""
        return frame_components(self.detail)

    def coordinates(self, config: Configuration, nodes=None) -> NDArray[np.float64]:
        """(n_poses, n_nodes, 2) node coordinates of this frame at every pose of ``config``; with
        ``nodes`` (k,) only those nodes', (n_poses, k, 2) -- the retained nodes for the batched
        solver, which then computes nothing per interior node of a bar."""
        recipes = self.recipes if nodes is None else [self.recipes[int(k)] for k in nodes]
        n = len(config.poses)
        out = np.empty((n, len(recipes), 2))
        for k, (a, b, t, const) in enumerate(recipes):  # one vector operation per node, no stacking
            x = np.zeros((n, 2)) if a == "O" else config.points[a]
            if t != 0.0:
                x = x + t * ((np.zeros((n, 2)) if b == "O" else config.points[b]) - x)
            out[:, k] = x
            if const[0] or const[1]:
                out[:, k] += const
        return out


COMPONENT_ORDER = COMPONENTS + ("offset_1", "offset_2", "column_1", "column_2", "guide_rod", "platform", "joints")


def frame_components(detail: Detail | None) -> tuple[str, ...]:
    """The compliant components of the frame a ``detail`` builds, in report order."""
    detail = detail or Detail()
    on = {"offset_1": detail.offsets, "offset_2": detail.offsets, "column_1": detail.columns,
          "column_2": detail.columns, "guide_rod": detail.guide_rods, "platform": detail.platform,
          "joints": detail.joints if detail.joints not in (None, "clamped") else None}
    return tuple(c for c in COMPONENT_ORDER if c in COMPONENTS or on.get(c) is not None)


def bar_section(params: RobotParameters) -> Section:
    """The double bar as one beam section under the bar model (exact laws where linear)."""
    count, one_bar = params.bar_model_bars()
    if params.bar_model == "mean":
        A = float(one_bar(np.array(0.0)))
    elif isinstance(params.area, LinearLaw):
        A = (count * params.area.start, count * params.area.end)
    else:
        A = lambda xi: count * np.asarray(one_bar(xi), dtype=float)  # noqa: E731
    inertia = params.bar_inertia
    if isinstance(inertia, LinearLaw):
        I = (count * inertia.start, count * inertia.end)  # closed-form flexibility integrals
    elif inertia is None and params.bar_model == "mean":
        I = float(params.bar_section_inertia(np.array(0.0)))
    elif inertia is None and isinstance(params.area, LinearLaw):  # square bars: I = A^2 / 12, closed form
        I = SquaredLinear(count * params.area.start**2 / 12.0, count * params.area.end**2 / 12.0)
    else:
        I = params.bar_section_inertia
    return Section(E=params.E, A=A, I=I, name="robot.bars")


def _section(member: MemberSection) -> Section:
    return Section(E=member.E, A=member.A, I=member.I)


class _Builder:
    """Adds nodes and members to a FrameModel while recording how to place them at any pose."""

    def __init__(self, pts: dict[str, NDArray], taper: str):
        self.pts, self.m = pts, FrameModel(taper=taper)
        self.recipes: list[tuple[str, str, float, tuple[float, float]]] = []
        self.groups: dict[str, list[int]] = {}

    def node(self, point: str, name: str) -> int:
        self.recipes.append((point, point, 0.0, (0.0, 0.0)))
        return self.m.add_node(*self.pts[point], name=name)

    def fixed_node(self, y: float, z: float, name: str) -> int:
        self.recipes.append(("O", "O", 0.0, (y, z)))
        return self.m.add_node(y, z, name=name)

    def member(self, i: int, j: int, section: Section, n: int, name: str, group: str) -> None:
        first = len(self.m.beams)
        chain = self.m.add_member(i, j, section, n, name=name)
        ri, rj = self.recipes[i], self.recipes[j]
        for k, node in enumerate(chain[1:-1], start=1):  # interior nodes between the two ends
            t = k / n
            if ri[0] == ri[1] and rj[0] == rj[1]:
                const = tuple((1 - t) * np.array(ri[3]) + t * np.array(rj[3]))
                self.recipes.append((ri[0], rj[0], t, const))
            else:
                raise ModelError(f"{name}: members must run between nodes placed at configuration points")
        self.groups.setdefault(group, []).extend(range(first, len(self.m.beams)))


def build_frame(params: RobotParameters, config: Configuration, options: FemOptions, index: int = 0,
                detail: Detail | None = None) -> RobotFrame:
    """The frame model of pose ``index`` of an inverse-kinematics ``config``.

    Without ``detail`` it is the paper-equivalent model of the module docstring; a
    :class:`analytic.structure.Detail` replaces the rigid or ideal parts it names.
    """
    pts = {name: xy[index] for name, xy in config.points.items()}
    pts["O"] = np.zeros(2)
    machine = _Machine(params, pts, options, detail or Detail())
    machine.platform()
    for chain, corner in ((1, "A"), (2, "B")):
        machine.bar_chain(chain, corner)
    machine.chain_3()
    machine.columns()
    return RobotFrame(model=machine.m, nodes=machine.nodes, bar_elements=machine.bar_elements,
                      springs=machine.springs, recipes=machine.recipes, groups=machine.groups,
                      spring_groups=machine.spring_groups, detail=machine.detail)


class _Machine(_Builder):
    """The parts of the machine, each rigid/ideal as in the paper or relaxed by ``detail``."""

    def __init__(self, params: RobotParameters, pts: dict[str, NDArray], options: FemOptions, detail: Detail):
        super().__init__(pts, options.taper)
        self.params, self.options, self.detail = params, options, detail
        self.k_m = params.motor_stiffness
        self.nodes: dict[str, int] = {}
        self.springs: dict[str, int] = {}
        self.spring_groups: dict[str, list[int]] = {}
        self.bar_elements: dict[str, NDArray[np.int_]] = {}
        self.column_loads: dict[int, list[tuple[float, str, int]]] = {1: [], 2: []}  # (height, what, node)

    def _motor(self, chain: int, node: int, direction, carrier: int | None = None) -> None:
        """Motor spring K_m of ``chain`` at ``node``: to the ground, or to the ``carrier`` it rides on."""
        name, k = f"motor {chain}", self.k_m[chain - 1]
        index = (self.m.add_ground_spring(node, k, direction, name=name) if carrier is None
                 else self.m.add_spring(carrier, node, k, direction, name=name))
        self.springs[f"motor_{chain}"] = index
        self.spring_groups[f"motor_{chain}"] = [index]

    def _slide_on_rail(self, chain: int, node: int, point: str, what: str) -> int | None:
        """``node`` slides along z on rail ``chain`` (rigid) or on its column; returns the column node."""
        if self.detail.columns is None:
            self.m.roller(node, (0.0, 1.0), name=f"{what} on rail {chain}")
            self.m.fix(node, ("rx",), name=f"{what} on rail {chain}: rotation")
            return None
        at = self.node(point, f"column {chain} at {what}")
        self.m.prismatic(at, node, (0.0, 1.0), name=f"{what} on column {chain}")
        self.column_loads[chain].append((self.pts[point][1], what, at))
        return at

    def platform(self) -> None:
        for name in ("P", "A", "B", "C"):
            self.nodes[name] = self.node(name, f"platform {name}")
        if self.detail.platform is None:
            for name in ("A", "B", "C"):
                self.m.rigid_link(self.nodes["P"], self.nodes[name], name=f"platform P-{name}")
            return
        plate = _section(self.detail.platform)
        for i, j in (("P", "A"), ("P", "B"), ("B", "C"), ("C", "A")):
            self.member(self.nodes[i], self.nodes[j], plate, self.options.elements_per_member,
                        f"platform {i}-{j}", "platform")

    def bar_chain(self, chain: int, corner: str) -> None:
        """Nut on its rail with the motor spring, the offset, the double bar and its two joints."""
        nodes, detail = self.nodes, self.detail
        N, R = f"N{chain}", f"R{chain}"
        nodes[N] = self.node(N, f"nut {chain}")
        nodes[R] = self.node(R, f"revolute R{chain} (nut side)")
        self._motor(chain, nodes[N], (0.0, 1.0), self._slide_on_rail(chain, nodes[N], N, f"nut {chain}"))
        if detail.offsets is None:
            self.m.rigid_link(nodes[N], nodes[R], name=f"offset {chain}")
        else:
            self.member(nodes[N], nodes[R], _section(detail.offsets), self.options.elements_per_member,
                        f"offset {chain}", f"offset_{chain}")
        start, end = self.node(R, f"bar {chain} at R{chain}"), self.node(corner, f"bar {chain} at {corner}")
        first = len(self.m.beams)
        self.member(start, end, bar_section(self.params), self.options.elements_per_bar, f"bar {chain}",
                    f"bar_{chain}")
        self.bar_elements[f"bar_{chain}"] = np.arange(first, len(self.m.beams))
        for joint, master, slave in ((f"R{chain}", nodes[R], start), (corner, nodes[corner], end)):
            self._joint(joint, master, slave)
        nodes[f"bar{chain}_R"], nodes[f"bar{chain}_{corner}"] = start, end

    def _joint(self, joint: str, master: int, slave: int) -> None:
        """A bar-end revolute: ideal, with a rotational stiffness, or clamped."""
        if self.detail.joints == "clamped":
            self.m.rigid_link(master, slave, name=f"revolute {joint}")
            return
        self.m.revolute(master, slave, name=f"revolute {joint}")
        if self.detail.joints is not None:
            k = self.m.add_spring(master, slave, float(self.detail.joints), None, name=f"joint {joint} stiffness")
            self.spring_groups.setdefault("joints", []).append(k)

    def chain_3(self) -> None:
        """The carriage at C: on a rigid guide, or riding on the guide rod between its blocks."""
        nodes, m = self.nodes, self.m
        nodes["N3"] = self.node("N3", "carriage 3")
        m.revolute(nodes["C"], nodes["N3"], name="revolute C")
        if self.detail.guide_rods is None:
            m.fix(nodes["N3"], ("rx",), name="guide rod rotation")
            self._motor(3, nodes["N3"], (1.0, 0.0))
            return
        rod, n = _section(self.detail.guide_rods), self.options.elements_per_member
        right, left = self.node("N31", "guide rod block 1 (right)"), self.node("N32", "guide rod block 2 (left)")
        on_rod = self.node("N3", "guide rod at the carriage")
        self.member(left, on_rod, rod, n, "guide rod (left part)", "guide_rod")
        self.member(on_rod, right, rod, n, "guide rod (right part)", "guide_rod")
        m.prismatic(nodes["N3"], on_rod, (1.0, 0.0), name="carriage on the guide rod")
        self._motor(3, nodes["N3"], (1.0, 0.0), on_rod)
        for chain, block, point in ((1, right, "N31"), (2, left, "N32")):
            self._slide_on_rail(chain, block, point, f"guide block {chain}")

    def columns(self) -> None:
        """Columns clamped at their base, meshed up through the nodes that load them."""
        detail = self.detail
        if detail.columns is None:
            return
        for chain, loads in self.column_loads.items():
            y = self.params.a if chain == 1 else -self.params.a
            below = self.fixed_node(y, detail.column_base_z, f"column {chain} base")
            self.m.fix(below, name=f"column {chain} clamp")
            for height, what, node in sorted(loads):
                if height <= detail.column_base_z:
                    raise ModelError(f"{what} at z = {height:.6g} m is below the base of column {chain} "
                                     f"(z = {detail.column_base_z:g} m)")
                self.member(below, node, _section(detail.columns), self.options.elements_per_member,
                            f"column {chain} to {what}", f"column_{chain}")
                below = node


@dataclass(frozen=True)
class FemAnalysis:
    """Finite-element results at n poses, with the keys of :class:`analytic.StiffnessAnalysis`.

    Attributes
    ----------
    displacement : (n, 3)       (dy, dz, dphi) at P under the wrench, m, m, rad.
    compliance : (n, 3, 3)      columns: P's displacement under unit f_y, f_z, m_x.
    stiffness : (n, 3, 3)       K = C^-1.
    joint_forces : (n, 3)       F_A, F_B (bar axial force at the platform end, tension +), F_Cy.
    nut_forces : (n, 3)         force of each motor spring on its nut, along +z (1, 2) or +y (3);
                                None where not computed (the batched path's ``lean``).
    energies : (n, k)           strain energy of each of ``components``, J; None where not
                                computed (``lean``).
    components : tuple of str   bar_1, bar_2, motor_1..3, then the detailed model's parts.
    frames, solutions : lists   the models and their solutions, for VTK and plots (empty
                                from the batched path, which keeps only the numbers).
    stiffness_ratio : (n,)      of each pose's reduced stiffness (:mod:`fem.stability`): the FE
                                results carry rounding errors of about 1e-16 times it.
    status : (n,) int           :data:`fem.batch.OK`, ``MECHANISM`` or ``ILL_CONDITIONED`` per
                                pose (the batched path with ``on_failure="mask"``); NaN results
                                where not OK, the reason in ``messages`` (pose index -> text).
    """

    displacement: NDArray[np.float64]
    compliance: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    joint_forces: NDArray[np.float64]
    nut_forces: NDArray[np.float64] | None
    energies: NDArray[np.float64] | None
    components: tuple[str, ...] = COMPONENTS
    frames: list[RobotFrame] = field(default_factory=list)
    solutions: list[Solution] = field(default_factory=list)
    stiffness_ratio: NDArray[np.float64] | None = None
    status: NDArray[np.int_] | None = None
    messages: dict[int, str] = field(default_factory=dict)

    @property
    def energy_shares(self) -> NDArray[np.float64]:
        """(n, k) share of each component in the total strain energy; NaN (undefined) where the
        total is zero (no load)."""
        return energy_shares(self.energies)

    def take(self, keep: NDArray[np.bool_]) -> "FemAnalysis":
        """The results at the poses where ``keep`` (n,) is True (numbers only)."""
        from analytic.rows import take_rows

        index = np.flatnonzero(keep)
        renumber = {int(old): new for new, old in enumerate(index)}
        arrays = {name: None if getattr(self, name) is None else take_rows(getattr(self, name), index) for name in
                  ("displacement", "compliance", "stiffness", "joint_forces", "nut_forces", "energies")}
        return FemAnalysis(**arrays, components=self.components,
                           stiffness_ratio=None if self.stiffness_ratio is None else self.stiffness_ratio[index],
                           status=None if self.status is None else self.status[index],
                           messages={renumber[i]: t for i, t in self.messages.items() if i in renumber})


def _loads(frame, wrench: NDArray) -> NDArray[np.float64]:
    """(n_dof, 4) loads of a frame with a node "P" (the robot's, or a described machine's): the
    unit cases f_y, f_z, m_x at P, then the wrench (LOAD_CASES order)."""
    F = np.zeros((frame.model.n_dof, len(LOAD_CASES)))
    P = 3 * frame.nodes["P"]
    F[P:P + 3, :3] = np.eye(3)
    F[P:P + 3, 3] = wrench
    return F


def batch_loads(position: int, n_retained: int, W: NDArray) -> NDArray[np.float64]:
    """The loads of :data:`LOAD_CASES` for :func:`fem.batch.solve_batch`, P at retained
    position ``position``: (4, n_retained, 3) shared by every model where the wrench rows ``W``
    (n, 3) are all equal (a study's wrench: the batch then reads one load vector, not one per
    model), else (n, 4, n_retained, 3)."""
    shared = len(W) > 0 and bool(np.all(W == W[:1]))
    loads = np.zeros(((len(LOAD_CASES),) if shared else (len(W), len(LOAD_CASES))) + (n_retained, 3))
    loads[..., :3, position, :] = np.eye(3)
    loads[..., 3, position, :] = W[0] if shared else W
    return loads


def _part_energies(frame, sol, components) -> list[float]:
    """Strain energy (J) of each part under the wrench (load case 3): a group of beams or of
    springs of ``frame``."""
    U_beam, U_spring = sol.beam_energy[3], sol.spring_energy[3]
    return [U_beam[frame.groups[c]].sum() if c in frame.groups else U_spring[frame.spring_groups[c]].sum()
            for c in components]


def _bar_force(frame: RobotFrame, N_end: NDArray, name: str) -> NDArray:
    """Axial force of a bar at its platform end from the section forces of its last element."""
    return N_end[..., frame.bar_elements[name][-1], 1]


def iter_fem_solutions(params: RobotParameters, config: Configuration, wrench, options: FemOptions,
                       detail: Detail | None = None, check: bool = True):
    """Yield ``(frame, solution)`` pose by pose: the frame model of each pose of ``config`` solved
    for the four load cases (memory: one model at a time)."""
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (len(config.poses), 3))
    for index in range(len(config.poses)):
        frame = build_frame(params, config, options, index, detail)
        yield frame, frame.model.solve(_loads(frame, W[index]), check=check)


def analyze_fem(params: RobotParameters, config: Configuration, wrench, options: FemOptions,
                progress=None, detail: Detail | None = None, check: bool = True) -> FemAnalysis:
    """Build and solve the frame model at every pose of ``config``, one model per pose.

    ``progress``, if given, is called once per pose solved (for a progress bar).  ``check=False``
    trusts a verdict made elsewhere (the batched solve of the same poses) and only solves; the
    stiffness at P is then still the condensed one.
    """
    out = {k: [] for k in ("d", "C", "K", "F", "fN", "U", "ratio")}
    frames, solutions = [], []
    components = None
    for frame, sol in iter_fem_solutions(params, config, wrench, options, detail, check):
        components = frame.components
        P = frame.nodes["P"]
        out["C"].append(sol.u[:3, P, :].T)
        out["K"].append(sol.condensed_stiffness(P))
        out["ratio"].append(sol.condition)
        out["d"].append(sol.u[3, P, :])
        N = sol.section_forces(stations=2)[0][3]
        F_Cy = -sol.constraint_force("revolute C", case=3)[0]
        out["F"].append([_bar_force(frame, N, "bar_1"), _bar_force(frame, N, "bar_2"), F_Cy])
        spring_index = [frame.springs[f"motor_{k}"] for k in (1, 2, 3)]
        out["fN"].append(-sol.spring_forces[3, spring_index])
        out["U"].append(_part_energies(frame, sol, components))
        frames.append(frame)
        solutions.append(sol)
        if progress is not None:
            progress()
    if components is None:
        return _empty(frame_components(detail))
    return FemAnalysis(displacement=np.array(out["d"]), compliance=np.array(out["C"]), stiffness=np.array(out["K"]),
                       joint_forces=np.array(out["F"]), nut_forces=np.array(out["fN"]),
                       energies=np.array(out["U"]), components=components, frames=frames, solutions=solutions,
                       stiffness_ratio=np.array(out["ratio"]), status=np.zeros(len(config.poses), dtype=int))


def _empty(components: tuple[str, ...], n_dof: int = 3, n_legs: int = 3) -> FemAnalysis:
    """The results at no pose (``n_dof`` 2: a point platform's shapes)."""
    three, legs = np.zeros((0, n_dof)), np.zeros((0, n_legs))
    return FemAnalysis(three, np.zeros((0, n_dof, n_dof)), np.zeros((0, n_dof, n_dof)), legs, legs,
                       np.zeros((0, len(components))), components, stiffness_ratio=np.zeros(0),
                       status=np.zeros(0, dtype=int))


def topology_signature(config: Configuration, detail: Detail | None) -> NDArray[np.int_]:
    """(n,) label of the frame topology at each pose: with columns and guide rods both relaxed,
    the order of a column's loads (nut above or below the guide block) decides the mesh."""
    if detail is None or detail.columns is None or detail.guide_rods is None:
        return np.zeros(len(config.poses), dtype=int)
    zC = config.points["C"][:, 1]
    return (config.q[:, 0] > zC).astype(int) + 2 * (config.q[:, 1] > zC).astype(int)


@dataclass(frozen=True)
class FemBatchTemplate:
    """The frame of one topology prepared once for the batched solver (:mod:`fem.batch`).

    Attributes
    ----------
    frame : RobotFrame          the template frame (built at one pose)
    plan : fem.batch.BatchPlan  its chains, constraints and generated assembly
    nodes : (k,) int ndarray    the nodes whose coordinates a pose must give: the retained
                                ones when every chain is straight (the bars, columns, offsets
                                are), so the cost per pose does not grow with the mesh
    """

    frame: RobotFrame
    plan: object
    nodes: NDArray[np.int_]

    @classmethod
    def build(cls, params: RobotParameters, config: Configuration, options: FemOptions,
              detail: Detail | None = None, pose: int = 0) -> "FemBatchTemplate":
        """The template of the topology of pose ``pose`` of ``config``."""
        from fem.batch import plan_batch

        frame = build_frame(params, config, options, pose, detail)
        plan = plan_batch(frame.model, loaded_nodes=[frame.nodes["P"]])
        nodes = plan.retained if plan.all_straight else np.arange(frame.model.n_nodes)
        return cls(frame, plan, nodes)

    def coordinates(self, config: Configuration) -> NDArray[np.float64]:
        """(n, k, 2) coordinates of :attr:`nodes` at every pose of ``config`` (same topology)."""
        return self.frame.coordinates(config, self.nodes)

    def compliance(self, config: Configuration, chunk: int | None = None) -> NDArray[np.float64]:
        """(n, 3, 3) compliance at P, columns the displacement under unit f_y, f_z, m_x."""
        from fem.batch import chunk_bounds, default_chunk, solve_batch, unit_loads

        P = self.frame.nodes["P"]
        loads = unit_loads(self.plan, P)
        step = default_chunk(self.plan) if chunk is None else chunk
        C = np.empty((len(config.poses), 3, 3))
        for start, stop in chunk_bounds(len(config.poses), step):  # coordinates chunk by chunk: bounded memory
            sub = config.take(slice(start, stop))
            sol = solve_batch(self.plan, self.coordinates(sub), loads, chunk=step, forces=False)
            C[start:stop] = np.swapaxes(sol.displacement(P), 1, 2)
        return C


def analyze_fem_batch(params: RobotParameters, config: Configuration, wrench, options: FemOptions,
                      chunk: int | None = None, progress=None, detail: Detail | None = None,
                      on_failure: str = "raise", lean: bool = False) -> FemAnalysis:
    """The same results as :func:`analyze_fem` from the batched solver (:mod:`fem.batch`): one
    template frame per topology, node coordinates for every pose, array operations over poses.

    ``progress``, if given, is called with the number of poses solved after every chunk.
    ``on_failure``: "raise" for the first pose whose FE model is a mechanism or ill-conditioned,
    or "mask" to give such poses NaN results and their verdict in ``status`` and ``messages``.
    ``lean``: what a design study's rows read and nothing else -- displacement, compliance,
    stiffness and joint forces, the element results of the wrench's load case only, and
    ``nut_forces`` and ``energies`` None (not computed).
    """
    from fem.batch import chunk_bounds, default_chunk, solve_batch

    n = len(config.poses)
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (n, 3))
    if n == 0:
        return _empty(frame_components(detail))
    signature = topology_signature(config, detail)
    parts: dict[str, NDArray] = {}
    messages: dict[int, str] = {}
    components = None
    for label in sorted(set(signature.tolist())):  # (np.unique would import numpy.ma: 10 ms)
        where = np.flatnonzero(signature == label)
        sub = config if len(where) == n else config.take(where)  # one topology (the usual case): no copy
        template = FemBatchTemplate.build(params, sub, options, detail)
        frame, plan = template.frame, template.plan
        components = frame.components
        P, N3 = frame.nodes["P"], frame.nodes["N3"]
        chain_of = chains_by_group(plan, frame.groups)
        bar_chain = {}
        for name in ("bar_1", "bar_2"):
            (c,) = chain_of[name]
            platform_end = frame.nodes["bar1_A"] if name == "bar_1" else frame.nodes["bar2_B"]
            bar_chain[name] = (c, plan.chains[c].nodes[-1] == platform_end)
        springs = [frame.springs[f"motor_{k}"] for k in (1, 2, 3)]
        step = default_chunk(plan) if chunk is None else chunk
        p = plan.node_position[P]
        for start, stop in chunk_bounds(len(where), step):
            if lean and not plan.prescribed:  # the unit cases only; the wrench's by linearity (lean_block):
                # not where a constraint prescribes a value (the response is then affine, not linear)
                block = lean_block(plan, template.coordinates(sub.take(slice(start, stop))), P, W[where[start:stop]],
                                   [(c, -1 if last else 0) for c, last in bar_chain.values()], N3, step)
                sol = block.pop("solution")
            else:
                loads = batch_loads(p, len(plan.retained), W[where[start:stop]])
                sol = solve_batch(plan, template.coordinates(sub.take(slice(start, stop))), loads, chunk=step,
                                  on_failure="mask", condense=[P])
                uP = sol.displacement(P)
                axial = [sol.chain_axial_force(c, -1 if last else 0)[:, WRENCH_CASE] for c, last in bar_chain.values()]
                # K u - f at the carriage: the force of its constraints; in y only the revolute at C acts
                F_Cy = -sol.reaction(N3)[:, WRENCH_CASE, 0]
                block = {"C": np.swapaxes(uP[:, :3], 1, 2), "d": uP[:, WRENCH_CASE], "F": np.stack(axial + [F_Cy], axis=1),
                         "K": sol.condensed, "ratio": sol.stiffness_ratio, "status": sol.status}
            if on_failure == "raise" and np.any(sol.status != OK):
                _raise_at_pose(sol, sub.poses[start:stop])
            if not lean:
                block["fN"] = -sol.spring_forces[:, WRENCH_CASE, springs]
                block["U"] = np.stack([sol.chain_energy[:, WRENCH_CASE, chain_of[comp]].sum(axis=1) if comp in frame.groups
                                       else sol.spring_energy[:, WRENCH_CASE, frame.spring_groups[comp]].sum(axis=1)
                                       for comp in components], axis=1)
            messages.update({int(where[start + i]): text for i, text in sol.messages.items()})
            for key, value in block.items():
                if key not in parts:
                    parts[key] = np.empty((n,) + value.shape[1:])
                parts[key][slice(start, stop) if len(where) == n else where[start:stop]] = value  # one topology: a slice
            if progress is not None:
                progress(stop - start)
    return FemAnalysis(displacement=parts["d"], compliance=parts["C"], stiffness=parts["K"], joint_forces=parts["F"],
                       nut_forces=parts.get("fN"), energies=parts.get("U"), components=components,
                       stiffness_ratio=parts["ratio"], status=parts["status"].astype(int), messages=messages)


def lean_block(plan, coords: NDArray, P: int, W: NDArray, bar_ends: list[tuple[int, int]], carriage: int | None,
               chunk: int) -> dict[str, NDArray]:
    """What a design study's row reads of the FE model at a chunk of poses (``lean``): the three
    unit cases at P solved with P condensed -- the compliance C (n, 3, 3) and the stiffness K --, the
    deflection C W, the axial forces of the bars at ``bar_ends`` ((chain, end) of
    :attr:`fem.batch.BatchPlan.chains`) and the y force of the carriage's revolute (node
    ``carriage``; None: no such column) under W (n, 3), by linearity from the unit cases' element
    results of those elements only (:class:`fem.batch_results.ElementResults`), and the verdicts."""
    from fem.batch_results import solve_unit_cases

    sol, C, results = solve_unit_cases(plan, coords, P, chunk)              # C: columns unit f_y, f_z, m_x
    unit = [results.chain_axial_force(c, end) for c, end in bar_ends]       # (n, 3) each: per unit case
    if carriage is not None:
        unit.append(-results.reaction(carriage)[:, :, 0])
    return {"C": C, "d": np.einsum("nij,nj->ni", C, W), "F": np.einsum("nkj,nj->nk", np.stack(unit, axis=1), W),
            "K": sol.condensed, "ratio": sol.stiffness_ratio, "status": sol.status, "solution": sol}


def _raise_at_pose(sol, poses) -> None:
    """MechanismError or IllConditionedError for the first pose the batch could not solve,
    naming the pose."""
    from fem.batch import MECHANISM
    from fem.errors import IllConditionedError, MechanismError

    i = int(np.flatnonzero(sol.status != OK)[0])
    y, z, phi = poses[i]
    text = (f"the FE model of the machine at pose y = {y:.6g} m, z = {z:.6g} m, phi = {np.degrees(phi):.6g} deg "
            f"is {sol.messages[i]}")
    if sol.status[i] == MECHANISM:
        raise MechanismError(text, [], np.inf)
    raise IllConditionedError(text, float(sol.stiffness_ratio[i]))


def compliance_fem_batch(params: RobotParameters, config: Configuration, options: FemOptions,
                         chunk: int | None = None, detail: Detail | None = None) -> NDArray[np.float64]:
    """The FE compliance matrix at every pose, (n, 3, 3): three unit-wrench load cases per pose
    on the batched solver, chunk by chunk (memory bounded by ``chunk``, not by the poses)."""
    if len(set(topology_signature(config, detail).tolist())) > 1:
        return analyze_fem_batch(params, config, np.zeros(3), options, chunk, detail=detail).compliance
    if len(config.poses) == 0:
        return np.zeros((0, 3, 3))
    return FemBatchTemplate.build(params, config, options, detail).compliance(config, chunk)
