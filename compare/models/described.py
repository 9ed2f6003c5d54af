"""A described planar machine, a ``machine:`` case, as a :class:`~compare.models.machine.Machine`:
the generic closed-form model of :mod:`analytic.planar` and the FE model generated from the same
description (:mod:`compare.models.described_fem`)."""
from __future__ import annotations


import numpy as np
from numpy.typing import NDArray

from compare.casefiles.case import Case, FemOptions
from compare.models.legged import LeggedMachine


class DescribedMachine(LeggedMachine):
    """The machine of a case whose ``machine`` is an :class:`analytic.planar.PlanarMachine`."""

    baseline_label = "as described"
    joints_at = "both ends of every bar"
    reports_serial_margin = True
    length_scale_source = "the machine's size (the largest distance between two platform points)"
    ROTARY = ("RRR",)

    def __init__(self, case: Case):
        self.case = case
        self.machine = case.machine

    @property
    def n_dof(self) -> int:
        return self.machine.n_dof

    @property
    def length_scale(self) -> float:
        from analytic.geometry import characteristic_length

        return characteristic_length(self.machine)

    @property
    def bar_model(self) -> str:
        return "per leg (machine)"

    @property
    def has_serial_singularities(self) -> bool:
        return any(leg.type in ("PRR", "RRR") for leg in self.machine.legs)

    @property
    def slider_count(self) -> int:
        return sum(leg.type in ("PRR", "PPR") for leg in self.machine.legs)

    def _solve(self, pose: NDArray, branch: str):
        from analytic.planar import solve_legs

        return solve_legs(self.machine, pose, branch, strict=False)

    def conditions(self, poses: NDArray, reasons: bool = True):
        from analytic.linalg2 import inv_and_condition
        from analytic.planar import solve_legs
        from analytic.planar.kinematics import unreachable_reasons
        from analytic.planar.model import force_matrix

        config = solve_legs(self.machine, poses, self.case.branch, strict=False)
        condition = np.full(len(poses), np.nan)
        ok = config.reachable
        if ok.any():
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                _, cond = inv_and_condition(force_matrix(config.take(ok)), self.length_scale)
            condition[ok] = cond
        return config, condition, unreachable_reasons(self.machine, config.shortfall) if reasons else None

    def analyze(self, poses: NDArray, detail=None):
        """The generic model as described (``detail``'s relaxed parts have no closed form here:
        :meth:`closed_form` is False for them)."""
        from analytic.planar import analyze_machine

        case = self.case
        return analyze_machine(self.machine, poses, case.wrench, case.branch, case.max_condition)

    lean_fem_batch = True
    """Whether :meth:`fem_batch` takes ``lean=True`` (compare.studies.sweep.run_sweep's lean sweep)."""

    def fem_batch(self, config, options: FemOptions | None = None, **kwargs):
        from compare.models.described_fem import analyze_machine_fem_batch

        case = self.case
        return analyze_machine_fem_batch(self.machine, config, case.wrench, case.fem if options is None else options,
                                         **kwargs)

    def fem_single(self, config, detail=None, check: bool = False):
        from compare.models.described_fem import analyze_machine_fem

        case = self.case
        return analyze_machine_fem(self.machine, config, case.wrench, case.fem, check=check, detail=detail)

    def iter_solutions(self, config, check: bool = False):
        from compare.models.described_fem import _loads, build_machine_frame, wrench_at_p

        W = wrench_at_p(self.machine, self.case.wrench, len(config.poses))
        for index in range(len(config.poses)):
            frame = build_machine_frame(self.machine, config, self.case.fem, index)
            yield frame.model.solve(_loads(frame, W[index]), check=check)

    def frame(self, config, index: int = 0):
        from compare.models.described_fem import build_machine_frame

        return build_machine_frame(self.machine, config, self.case.fem, index)

    def carriage_nodes(self, frame) -> list[tuple[int, tuple[float, float], float]]:
        """A slider node on its rail carries m along the rail d; a PPR carriage is represented by
        the slide body at the platform point, which moves with the platform, so its kinetic
        energy m q'^2 / 2 (q' = (v . n) / (n . d1), n the slide's normal) is a mass
        m / (n . d1)^2 along n."""
        out = []
        for k, leg in enumerate(self.machine.legs):
            key = f"leg{k}.slider"
            if key not in frame.nodes:
                continue
            if leg.type == "PRR":
                out.append((frame.nodes[key], leg.rail, 1.0))
            elif leg.type == "PPR":
                out.append((frame.nodes[key], leg.normal, 1.0 / float(np.dot(leg.normal, leg.rail)) ** 2))
        return out

    def force_matrix(self, config) -> NDArray:
        from analytic.planar.model import force_matrix

        return force_matrix(config)

    def serial_margin(self, config) -> NDArray[np.float64]:
        from analytic.planar.kinematics import serial_margin

        return serial_margin(config)

    def serial_holes(self, phi: float) -> list[tuple[tuple[float, float], float]]:
        """An RPR leg's platform point on its base (zero length, radius 0) and an RRR leg's
        within |l1 - l2| of its base (out of reach, folded at the edge)."""
        c, s = np.cos(phi), np.sin(phi)
        out = []
        for leg in self.machine.legs:
            if leg.type not in ("RPR", "RRR"):
                continue
            ry, rz = self.machine.platform[leg.platform_point]
            centre = (float(leg.base[0] - (c * ry - s * rz)), float(leg.base[1] - (s * ry + c * rz)))
            out.append((centre, 0.0 if leg.type == "RPR" else abs(float(leg.crank_length) - float(leg.bar_length))))
        return out

    def bar_mass(self, config, bar_density: float | None, crank_density: float | None) -> NDArray[np.float64]:
        from compare.models.mass import mean_area  # numpy.polynomial: only for a study with masses

        bars = np.zeros(len(config.poses))
        for k, leg in enumerate(self.machine.legs):
            if leg.bar is not None and bar_density is not None:
                if leg.type == "RPR":  # the bar is as long as the leg: its mass is per pose
                    d = config.points[leg.platform_point] - config.points[f"leg{k}.base"]
                    length = np.hypot(d[:, 0], d[:, 1])
                else:
                    length = leg.bar_length
                bars += bar_density * leg.bar.count * mean_area(leg.bar.area) * length
            if leg.crank is not None and crank_density is not None:
                bars += crank_density * mean_area(leg.crank.area) * leg.crank_length
        return bars

    def column_base_z(self, detail) -> float | None:
        return None
