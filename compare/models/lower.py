"""A spatial machine of lower mobility (a ``machine:`` case with PRS, P-Pa, R-Pa or UPS + UP legs:
a 3-PRS, a Delta or Orthoglide, a Tricept) as a :class:`~compare.models.machine.Machine`: the
leg-chain model of :mod:`analytic.spatial.lower` (its 6x6 C at P by the virtual-joint reduction,
rigid directions kept) and the FE model generated from the same description
(:mod:`compare.models.lower_frame`).  Poses are (n, 3) of the machine's independent coordinates
(:attr:`~compare.casefiles.lower_block.LowerMachine.pose_names`, m and rad); the wrench
(fx, fy, fz, mx, my, mz) at P in ground axes, the deflection (dx, dy, dz, rx, ry, rz)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from analytic.errors import PoseError
from analytic.spatial.lower import (delta_chains, delta_wrenches, direction_blocks, prs_chains, prs_wrenches,
                                    reduce_machine, solve_delta, solve_prs, solve_tricept, tricept_chains,
                                    tricept_wrenches)
from analytic.spatial.lower.common import SINGULAR_RTOL, WHY_TEXT, CONSTRAINT, PARALLEL

from compare.casefiles.axes import POSE_NAMES
from compare.casefiles.case import Case, FemOptions
from compare.casefiles.errors import CaseError

SOLVERS = {"3-PRS": (solve_prs, prs_chains, prs_wrenches), "Delta": (solve_delta, delta_chains, delta_wrenches),
           "Tricept": (lambda m, s, branch: solve_tricept(m, s), tricept_chains, tricept_wrenches)}
"""Per machine kind: (inverse kinematics (machine, (n, 3), branch), the legs' chains, (W_a, W_c))."""


@dataclass(frozen=True)
class LowerAnalysis:
    """The analytic model at n poses.

    Attributes
    ----------
    config : the machine's configuration (PRSConfiguration, DeltaConfiguration, TriceptConfiguration)
    poses : (n, 6)        x, y, z, rx, ry, rz (m, rad), the dependent coordinates solved
    compliance : (n, 6, 6) C at P, ground axes; 0 along a rigid wrench
    stiffness : (n, 6, 6)  K = C^-1 where no direction is rigid; NaN where some is (``rigid``)
    rigid : (n, 6, k)     the wrenches the machine carries rigidly (k = 0: none)
    displacement : (n, 6) C w, m and rad
    actuation, constraint : (n, 6, 3) the unit wrenches of the drives and of the legs' constraints
    """

    config: Any
    poses: NDArray
    compliance: NDArray
    stiffness: NDArray
    rigid: NDArray
    displacement: NDArray
    actuation: NDArray
    constraint: NDArray

    def blocks(self, compliance: NDArray | None = None) -> dict[str, NDArray]:
        """:func:`analytic.spatial.lower.direction_blocks` of ``compliance`` (default this model's)."""
        C = self.compliance if compliance is None else compliance
        return direction_blocks(C, self.actuation, self.constraint)


class LowerMobilityModel:
    """The machine of a case whose ``machine`` is a :class:`~compare.casefiles.lower_block.LowerMachine`."""

    n_dof = 6
    baseline_label = "as described"
    bar_model = "per leg (machine)"
    reports_serial_margin = False
    length_scale_source = "the machine's size (the largest distance of a platform point from P)"

    def __init__(self, case: Case):
        self.case = case
        self.machine = case.machine
        self.model = case.machine.model

    @property
    def length_scale(self) -> float:
        return float(self.model.size)

    @property
    def mobility(self) -> int:
        """The platform's DOF (3); its wrench and deflection keep six components (n_dof)."""
        return self.machine.mobility

    @property
    def pose_names(self) -> tuple[str, ...]:
        """The independent coordinates a pose sets (m, rad)."""
        return self.machine.pose_names

    @property
    def dependent_names(self) -> tuple[str, ...]:
        """The pose coordinates the legs set (solved, reported)."""
        return self.machine.dependent_names

    def description(self) -> dict[str, Any]:
        machine = self.machine
        return {"name": machine.name or machine.kind, "kind": machine.kind, "legs": list(machine.leg_types),
                "dof": machine.mobility, "pose_keys": list(machine.pose_names),
                "dependent": list(machine.dependent_names),
                "actuator_units": ["N m" if machine.leg_types[k] == "R-Pa" else "N" for k in machine.actuated_legs]}

    def joint_units(self) -> list[str]:
        return ["rad" if self.machine.leg_types[k] == "R-Pa" else "m" for k in self.machine.actuated_legs]

    def joint_values(self, config) -> NDArray:
        """(n, 3) the actuated joints' coordinates q (m or rad; NaN where refused)."""
        return np.asarray(config.legs.q if self.machine.kind == "Tricept" else config.q, dtype=float)

    def solve(self, poses: NDArray, branch: str | None = None):
        """The configuration at ``poses`` (n, 3), refused poses marked, not raised."""
        solve = SOLVERS[self.machine.kind][0]
        return solve(self.model, np.atleast_2d(np.asarray(poses, dtype=float)),
                     self.case.branch if branch is None else branch)

    def reasons(self, config) -> list[str]:
        """One line per pose: "" where the model can evaluate it, else why not (reach, serial,
        constraint, parallel)."""
        out = config.reasons()
        for i, line in enumerate(out):
            if line:
                continue
            if config.constraint_margin[i] < SINGULAR_RTOL:
                out[i] = WHY_TEXT[CONSTRAINT]
            elif config.parallel_margin[i] < SINGULAR_RTOL:
                out[i] = WHY_TEXT[PARALLEL]
        return out

    def pose_text(self, coordinates: NDArray) -> str:
        """"z = 0.5 m, rx = 3 deg, ry = 0 deg" of one pose's independent coordinates."""
        return ", ".join(f"{k} = {np.degrees(v):g} deg" if k.startswith("r") else f"{k} = {v:g} m"
                         for k, v in zip(self.machine.pose_names, coordinates))

    def analyze(self, poses: NDArray, detail=None) -> LowerAnalysis:
        """The analytic model at ``poses`` (n, 3) on the case's branch.  Raises
        :class:`~analytic.errors.PoseError` naming the first pose the model cannot evaluate and
        why; :class:`~analytic.spatial.lower.MechanismError` where the platform moves freely."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        _, chains_of, wrenches_of = SOLVERS[self.machine.kind]
        config = self.solve(poses)
        for i, why in enumerate(self.reasons(config)):
            if why:
                raise PoseError(f"pose #{i} ({self.pose_text(poses[i])}): {why}")
        full = np.asarray(config.poses, dtype=float)
        reduced = reduce_machine(chains_of(config), full[:, :3], self.length_scale)
        C = reduced.compliance
        K = np.full_like(C, np.nan)
        if not reduced.is_rigid:  # t = T s: K = T^-T (T^T K_f T) T^-1 (T = I where no leg has a rigid direction)
            T_inv = np.linalg.inv(reduced.motion)
            K = np.swapaxes(T_inv, 1, 2) @ reduced.stiffness @ T_inv
        Wa, Wc = wrenches_of(config)
        return LowerAnalysis(config, full, C, K, reduced.rigid, C @ self.case.wrench, Wa, Wc)

    @staticmethod
    def fem_available() -> bool:
        """Whether the FE model (compare.models.lower_frame) is on this branch."""
        import importlib.util

        return importlib.util.find_spec("compare.models.lower_frame") is not None

    def fem(self, config, options: FemOptions | None = None, keep: bool = False):
        """The FE model (compare.models.lower_frame.analyze_lower_fem) at the poses of ``config``
        (``keep``: with its frames and solutions, for the VTK files and the figure); refused,
        naming the missing module, where it is not on this branch."""
        try:
            from compare.models.lower_frame import analyze_lower_fem
        except ImportError:
            raise CaseError("the FE model of a machine of lower mobility (compare/models/lower_frame.py) is not on "
                            "this branch yet: the analytic model alone cannot be checked (--check)") from None
        options = self.case.fem if options is None else options
        return analyze_lower_fem(self.model, config, self.case.wrench, elements=options.elements_per_bar, keep=keep)

    def frame(self, config, index: int = 0):
        """The FE frame at pose ``index`` (for the VTK file)."""
        from compare.models.lower_frame import build_lower_frame

        return build_lower_frame(self.model, config, index, elements=self.case.fem.elements_per_bar)


def full_pose(analysis: LowerAnalysis, index: int = 0) -> dict[str, float]:
    """The solved pose (x .. rz, m and rad) at ``index``."""
    return dict(zip(POSE_NAMES[6], map(float, analysis.poses[index])))
