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

from dataclasses import dataclass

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
    """

    model: FrameModel
    nodes: dict[str, int]
    bar_elements: dict[str, NDArray[np.int_]]
    springs: dict[str, int]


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
    for name in ("P", "A", "B", "C"):
        nodes[name] = m.add_node(*pts[name], name=f"platform {name}")
    for name in ("A", "B", "C"):
        m.rigid_link(nodes["P"], nodes[name], name=f"platform P-{name}")
    k_m = params.motor_stiffness
    section = bar_section(params)
    springs: dict[str, int] = {}
    bar_elements: dict[str, NDArray[np.int_]] = {}
    for chain, corner in ((1, "A"), (2, "B")):
        N, R = f"N{chain}", f"R{chain}"
        nodes[N] = m.add_node(*pts[N], name=f"nut {chain}")
        nodes[R] = m.add_node(*pts[R], name=f"revolute R{chain} (nut side)")
        m.roller(nodes[N], (0.0, 1.0), name=f"rail {chain}")
        m.fix(nodes[N], ("rx",), name=f"rail {chain} rotation")
        springs[f"motor_{chain}"] = m.add_ground_spring(nodes[N], k_m[chain - 1], (0.0, 1.0), name=f"motor {chain}")
        m.rigid_link(nodes[N], nodes[R], name=f"offset {chain}")
        start = m.add_node(*pts[R], name=f"bar {chain} at R{chain}")
        end = m.add_node(*pts[corner], name=f"bar {chain} at {corner}")
        first = len(m.beams)
        m.add_member(start, end, section, options.elements_per_bar, name=f"bar {chain}")
        bar_elements[f"bar_{chain}"] = np.arange(first, len(m.beams))
        m.revolute(nodes[R], start, name=f"revolute R{chain}")
        m.revolute(nodes[corner], end, name=f"revolute {corner}")
        nodes[f"bar{chain}_R"], nodes[f"bar{chain}_{corner}"] = start, end
    nodes["N3"] = m.add_node(*pts["N3"], name="carriage 3")
    m.revolute(nodes["C"], nodes["N3"], name="revolute C")
    m.fix(nodes["N3"], ("rx",), name="guide rod rotation")
    springs["motor_3"] = m.add_ground_spring(nodes["N3"], k_m[2], (1.0, 0.0), name="motor 3")
    return RobotFrame(model=m, nodes=nodes, bar_elements=bar_elements, springs=springs)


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
    frames, solutions : lists   the models and their solutions, for VTK and plots.
    """

    displacement: NDArray[np.float64]
    compliance: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    joint_forces: NDArray[np.float64]
    nut_forces: NDArray[np.float64]
    energies: NDArray[np.float64]
    frames: list[RobotFrame]
    solutions: list[Solution]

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
