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

from analytic.geometry import LinearLaw, RobotParameters
from analytic.kinematics import Configuration
from fem import FrameModel, Section
from fem.solve import Solution

from .cases import FemOptions

LOAD_CASES = ("unit_fy", "unit_fz", "unit_mx", "wrench")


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
    recipes : list of (str, str, float)
        How to place each node at any pose: between the configuration points named by the
        first two entries, at the fraction given by the third.
    """

    model: FrameModel
    nodes: dict[str, int]
    bar_elements: dict[str, NDArray[np.int_]]
    springs: dict[str, int]
    recipes: list[tuple[str, str, float]]

    def coordinates(self, config: Configuration) -> NDArray[np.float64]:
        """(n_poses, n_nodes, 2) node coordinates of this frame at every pose of ``config``."""
        names = sorted({name for a, b, _ in self.recipes for name in (a, b)})
        points = {name: config.points[name] for name in names}
        a = np.stack([points[r[0]] for r in self.recipes], axis=1)
        b = np.stack([points[r[1]] for r in self.recipes], axis=1)
        t = np.array([r[2] for r in self.recipes])[None, :, None]
        return a + t * (b - a)


def bar_section(params: RobotParameters) -> Section:
    """The double bar as one beam section under the bar model (exact laws where linear)."""
    count, one_bar = params.bar_model_bars()
    if params.bar_model == "mean":
        A = float(one_bar(np.array(0.0)))
    elif isinstance(params.area, LinearLaw):
        A = (count * params.area.start, count * params.area.end)
    else:
        A = lambda xi: count * np.asarray(one_bar(xi), dtype=float)  # noqa: E731
    return Section(E=params.E, A=A, I=params.bar_section_inertia)


def build_frame(params: RobotParameters, config: Configuration, options: FemOptions, index: int = 0) -> RobotFrame:
    """The frame model of pose ``index`` of an inverse-kinematics ``config``."""
    pts = {name: xy[index] for name, xy in config.points.items()}
    m = FrameModel(taper=options.taper)
    nodes: dict[str, int] = {}
    recipes: list[tuple[str, str, float]] = []

    def add_node(point: str, name: str) -> int:
        recipes.append((point, point, 0.0))
        return m.add_node(*pts[point], name=name)

    for name in ("P", "A", "B", "C"):
        nodes[name] = add_node(name, f"platform {name}")
    for name in ("A", "B", "C"):
        m.rigid_link(nodes["P"], nodes[name], name=f"platform P-{name}")
    k_m = params.motor_stiffness
    section = bar_section(params)
    springs: dict[str, int] = {}
    bar_elements: dict[str, NDArray[np.int_]] = {}
    for chain, corner in ((1, "A"), (2, "B")):
        N, R = f"N{chain}", f"R{chain}"
        nodes[N] = add_node(N, f"nut {chain}")
        nodes[R] = add_node(R, f"revolute R{chain} (nut side)")
        m.roller(nodes[N], (0.0, 1.0), name=f"rail {chain}")
        m.fix(nodes[N], ("rx",), name=f"rail {chain} rotation")
        springs[f"motor_{chain}"] = m.add_ground_spring(nodes[N], k_m[chain - 1], (0.0, 1.0), name=f"motor {chain}")
        m.rigid_link(nodes[N], nodes[R], name=f"offset {chain}")
        start = add_node(R, f"bar {chain} at R{chain}")
        end = add_node(corner, f"bar {chain} at {corner}")
        first = len(m.beams)
        n = options.elements_per_bar
        m.add_member(start, end, section, n, name=f"bar {chain}")
        recipes += [(R, corner, k / n) for k in range(1, n)]
        bar_elements[f"bar_{chain}"] = np.arange(first, len(m.beams))
        m.revolute(nodes[R], start, name=f"revolute R{chain}")
        m.revolute(nodes[corner], end, name=f"revolute {corner}")
        nodes[f"bar{chain}_R"], nodes[f"bar{chain}_{corner}"] = start, end
    nodes["N3"] = add_node("N3", "carriage 3")
    m.revolute(nodes["C"], nodes["N3"], name="revolute C")
    m.fix(nodes["N3"], ("rx",), name="guide rod rotation")
    springs["motor_3"] = m.add_ground_spring(nodes["N3"], k_m[2], (1.0, 0.0), name="motor 3")
    return RobotFrame(model=m, nodes=nodes, bar_elements=bar_elements, springs=springs, recipes=recipes)


@dataclass(frozen=True)
class FemAnalysis:
    """Finite-element results at n poses, with the keys of :class:`analytic.StiffnessAnalysis`.

    Attributes
    ----------
    displacement : (n, 3)       (dy, dz, dphi) at P under the wrench, m, m, rad.
    compliance : (n, 3, 3)      columns: P's displacement under unit f_y, f_z, m_x.
    stiffness : (n, 3, 3)       K = C^-1.
    joint_forces : (n, 3)       F_A, F_B (bar axial force at the platform end, tension +), F_Cy.
    nut_forces : (n, 3)         force of each motor spring on its nut, along +z (1, 2) or +y (3).
    energies : (n, 5)           strain energy of bar 1, bar 2, motor 1..3, J.
    frames, solutions : lists   the models and their solutions, for VTK and plots (empty
                                from the batched path, which keeps only the numbers).
    """

    displacement: NDArray[np.float64]
    compliance: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    joint_forces: NDArray[np.float64]
    nut_forces: NDArray[np.float64]
    energies: NDArray[np.float64]
    frames: list[RobotFrame] = field(default_factory=list)
    solutions: list[Solution] = field(default_factory=list)

    @property
    def energy_shares(self) -> NDArray[np.float64]:
        return self.energies / self.energies.sum(axis=1, keepdims=True)


def _loads(frame: RobotFrame, wrench: NDArray) -> NDArray[np.float64]:
    F = np.zeros((frame.model.n_dof, len(LOAD_CASES)))
    P = 3 * frame.nodes["P"]
    F[P:P + 3, :3] = np.eye(3)
    F[P:P + 3, 3] = wrench
    return F


def analyze_fem(params: RobotParameters, config: Configuration, wrench, options: FemOptions,
                progress=None) -> FemAnalysis:
    """Build and solve the frame model at every pose of ``config``.

    ``progress``, if given, is called once per pose solved (for a progress bar).
    """
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (len(config.poses), 3))
    out = {k: [] for k in ("d", "C", "F", "fN", "U")}
    frames, solutions = [], []
    for index in range(len(config.poses)):
        frame = build_frame(params, config, options, index)
        sol = frame.model.solve(_loads(frame, W[index]))
        P = frame.nodes["P"]
        out["C"].append(sol.u[:3, P, :].T)
        out["d"].append(sol.u[3, P, :])
        N = sol.section_forces(stations=2)[0][3]
        F_A = N[frame.bar_elements["bar_1"][-1], 1]
        F_B = N[frame.bar_elements["bar_2"][-1], 1]
        F_Cy = -sol.constraint_force("revolute C", case=3)[0]
        out["F"].append([F_A, F_B, F_Cy])
        spring_index = [frame.springs[f"motor_{k}"] for k in (1, 2, 3)]
        out["fN"].append(-sol.spring_forces[3, spring_index])
        U_beam = sol.beam_energy[3]
        out["U"].append([U_beam[frame.bar_elements["bar_1"]].sum(), U_beam[frame.bar_elements["bar_2"]].sum(),
                         *sol.spring_energy[3, spring_index]])
        frames.append(frame)
        solutions.append(sol)
        if progress is not None:
            progress()
    C = np.array(out["C"])
    return FemAnalysis(displacement=np.array(out["d"]), compliance=C, stiffness=np.linalg.inv(C),
                       joint_forces=np.array(out["F"]), nut_forces=np.array(out["fN"]),
                       energies=np.array(out["U"]), frames=frames, solutions=solutions)


def analyze_fem_batch(params: RobotParameters, config: Configuration, wrench, options: FemOptions,
                      chunk: int = 1024, progress=None) -> FemAnalysis:
    """The same results as :func:`analyze_fem` from the batched solver (:mod:`fem.batch`): one
    template frame, node coordinates for every pose, array operations over poses.

    ``progress``, if given, is called with the number of poses solved after every chunk.
    """
    from fem.batch import plan_batch, solve_batch

    n = len(config.poses)
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (n, 3))
    if n == 0:
        empty = np.zeros((0, 3))
        return FemAnalysis(empty, np.zeros((0, 3, 3)), np.zeros((0, 3, 3)), empty, empty, np.zeros((0, 5)))
    frame = build_frame(params, config, options, 0)
    P, N3 = frame.nodes["P"], frame.nodes["N3"]
    plan = plan_batch(frame.model, loaded_nodes=[P])
    chain_of = {}
    for c, chain in enumerate(plan.chains):
        for name in ("bar_1", "bar_2"):
            if set(chain.beams) == set(frame.bar_elements[name].tolist()):
                chain_of[name] = (c, chain.nodes[-1] in (frame.nodes["bar1_A"], frame.nodes["bar2_B"]))
    springs = [frame.springs[f"motor_{k}"] for k in (1, 2, 3)]
    out = {k: [] for k in ("d", "C", "F", "fN", "U")}
    for start in range(0, n, chunk):
        stop = min(start + chunk, n)
        loads = np.zeros((stop - start, len(LOAD_CASES), frame.model.n_nodes, 3))
        loads[:, :3, P] = np.eye(3)
        loads[:, 3, P] = W[start:stop]
        sol = solve_batch(plan, frame.coordinates(config.take(slice(start, stop))), loads, chunk=chunk)
        uP = sol.displacement(P)
        out["C"].append(np.swapaxes(uP[:, :3], 1, 2))
        out["d"].append(uP[:, 3])
        axial = []
        for name in ("bar_1", "bar_2"):
            c, platform_last = chain_of[name]
            axial.append(sol.chain_axial_force(c, -1 if platform_last else 0)[:, 3])
        out["F"].append(np.stack(axial + [-sol.reaction(N3)[:, 3, 0]], axis=1))  # N3 holds only rx otherwise
        out["fN"].append(-sol.spring_forces[:, 3, springs])
        U_bars = np.stack([sol.chain_energy[:, 3, chain_of[name][0]] for name in ("bar_1", "bar_2")], axis=1)
        out["U"].append(np.hstack([U_bars, sol.spring_energy[:, 3, springs]]))
        if progress is not None:
            progress(stop - start)
    C = np.concatenate(out["C"])
    return FemAnalysis(displacement=np.concatenate(out["d"]), compliance=C, stiffness=np.linalg.inv(C),
                       joint_forces=np.concatenate(out["F"]), nut_forces=np.concatenate(out["fN"]),
                       energies=np.concatenate(out["U"]))


def compliance_fem_batch(params: RobotParameters, config: Configuration, options: FemOptions,
                         chunk: int = 1024) -> NDArray[np.float64]:
    """The FE compliance matrix at every pose, (n, 3, 3): three unit-wrench load cases per pose
    on the batched solver, chunk by chunk (memory bounded by ``chunk``, not by the poses)."""
    from fem.batch import plan_batch, solve_batch

    frame = build_frame(params, config, options, 0)
    P = frame.nodes["P"]
    plan = plan_batch(frame.model, loaded_nodes=[P])
    loads = np.zeros((3, frame.model.n_nodes, 3))
    loads[:, P] = np.eye(3)
    C = np.empty((len(config.poses), 3, 3))
    for start in range(0, len(config.poses), chunk):
        sub = config.take(slice(start, start + chunk))
        sol = solve_batch(plan, frame.coordinates(sub), loads, chunk=chunk, forces=False)
        C[start:start + chunk] = np.swapaxes(sol.displacement(P), 1, 2)
    return C
