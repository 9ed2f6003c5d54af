"""The 2PRR-PPR of Rezaei & Akbarzadeh (2013), a ``robot:`` case, as a :class:`~compare.models.machine.Machine`:
the paper's own analytic model (:mod:`analytic`, the thing the tool verifies) and its FE model
(:mod:`compare.models.paper_fem`)."""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.case import Case, FemOptions


class PaperMachine:
    """The paper's machine of a case whose ``machine`` is None (its ``params``, ``branch``, ...)."""

    n_dof = 3
    baseline_label = "paper-equivalent"
    joints_at = "R1, A, R2, B"
    has_beams = True
    reports_serial_margin = False  # its reports keep the paper's quantities
    has_serial_singularities = False  # a chain's bar normal to its rail is at its reach limit
    slider_count = 3  # the nuts N1, N2 and the carriage N3
    length_scale_source = "the platform size (the largest distance between two of P, A, B, C)"

    def __init__(self, case: Case):
        self.case = case

    @property
    def length_scale(self) -> float:
        from analytic.geometry import characteristic_length

        return characteristic_length(self.case.params)

    @property
    def bar_model(self) -> str:
        return self.case.params.bar_model

    def description(self) -> dict[str, Any] | None:
        return None

    def joint_units(self) -> list[str]:
        return ["m"] * 3

    def solutions(self, pose: NDArray) -> list:
        from analytic.kinematics import all_solutions

        return all_solutions(self.case.params, pose)

    def conditions(self, poses: NDArray, reasons: bool = True):
        from analytic.kinematics import unreachable_reasons
        from analytic.statics import pose_conditions

        case = self.case
        config, condition = pose_conditions(case.params, poses, case.branch)
        return config, condition, unreachable_reasons(config.shortfall, case.params) if reasons else None

    def fused_conditions(self, poses: NDArray):
        """(configuration, cond(A) (n,), analyze): :meth:`conditions` without the reasons, and
        ``analyze(index)`` -- :meth:`analyze` at the poses ``index`` (ascending; reachable and
        within ``analysis.max_condition``) from the same inverse kinematics and force analysis,
        not solved again (the regular workspace's predicate, a design study's sweep)."""
        from analytic.compliance import analyze_configuration
        from analytic.statics import pose_conditions

        case = self.case
        config, condition, statics = pose_conditions(case.params, poses, case.branch, statics=True)

        def analyze(index: NDArray):
            return analyze_configuration(case.params, config.take(index), statics.take(index), case.wrench)

        return config, condition, analyze

    def analyze(self, poses: NDArray, detail=None):
        from analytic.compliance import analyze

        case = self.case
        return analyze(case.params, poses, case.wrench, case.branch, case.max_condition, detail)

    def closed_form(self, detail) -> bool:
        return detail.closed_form

    lean_fem_batch = True
    """Whether :meth:`fem_batch` takes ``lean=True`` (compare.studies.sweep.run_sweep's lean sweep)."""

    def fem_batch(self, config, options: FemOptions | None = None, **kwargs):
        from compare.models.paper_fem import analyze_fem_batch

        case = self.case
        return analyze_fem_batch(case.params, config, case.wrench, case.fem if options is None else options, **kwargs)

    def fem_single(self, config, detail=None, check: bool = False):
        from compare.models.paper_fem import analyze_fem

        case = self.case
        return analyze_fem(case.params, config, case.wrench, case.fem, detail=detail, check=check)

    def iter_solutions(self, config, check: bool = False):
        from compare.models.paper_fem import iter_fem_solutions

        case = self.case
        for _, solution in iter_fem_solutions(case.params, config, case.wrench, case.fem, check=check):
            yield solution

    def frame(self, config, index: int = 0):
        from compare.models.paper_fem import build_frame

        case = self.case
        return build_frame(case.params, config, case.fem, index, case.detail)

    def carriage_nodes(self, frame) -> list[tuple[int, tuple[float, float], float]]:
        out = [(frame.nodes[n], (0.0, 1.0), 1.0) for n in ("N1", "N2") if n in frame.nodes]
        if "N3" in frame.nodes:
            out.append((frame.nodes["N3"], (1.0, 0.0), 1.0))
        return out

    def force_matrix(self, config) -> NDArray:
        from analytic.statics import force_matrix

        return force_matrix(config)

    def serial_margin(self, config) -> NDArray[np.float64]:
        from analytic.kinematics import serial_margin

        return serial_margin(config)

    def serial_holes(self, phi: float) -> list[tuple[tuple[float, float], float]]:
        return []  # every serial singularity of the 2PRR-PPR lies on its reach limits

    def bar_mass(self, config, bar_density: float | None, crank_density: float | None) -> NDArray[np.float64]:
        from compare.models.mass import mean_area  # numpy.polynomial: only for a study with masses

        p = self.case.params
        mass = 0.0 if bar_density is None else bar_density * p.bar_count * mean_area(p.area) * (p.b1 + p.b2)
        return np.full(len(config.poses), mass)

    def column_base_z(self, detail) -> float | None:
        return detail.column_base_z
