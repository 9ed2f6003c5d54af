"""A described spatial machine (a ``machine:`` case with 3D points: 6-UPS, 6-PUS, 6-RUS) as a
:class:`~compare.models.machine.Machine`: the generic closed-form model of
:mod:`analytic.spatial` and the FE model generated from the same description on the space
solver (:mod:`compare.models.spatial_fem`).  Poses are (n, 6) (x, y, z, rx, ry, rz), m and rad;
wrenches (fx, fy, fz, mx, my, mz) at P."""
from __future__ import annotations

from collections import OrderedDict

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.case import Case, FemOptions
from compare.models.legged import LeggedMachine


TEMPLATES: OrderedDict = OrderedDict()
"""The FE templates planned so far, (id(machine), options) -> (machine, template), the latest
:data:`TEMPLATE_CACHE_SIZE`: a study calls ``fem_batch`` many times on one machine (trajectories in
chunks, maps, design studies) through a new :class:`SpatialMachineModel` each time."""
TEMPLATE_CACHE_SIZE = 8


def fem_template(machine, config, options: FemOptions):
    """The :class:`~compare.models.spatial_fem.SpatialFemTemplate` of ``machine`` with ``options``:
    planned (at the first pose of ``config``) the first time, then the same -- the batch keeps a
    template's joint axes for every pose (see compare.models.spatial_fem), so it serves any
    poses of its machine."""
    from compare.models.spatial_fem import SpatialFemTemplate

    key = (id(machine), options)
    entry = TEMPLATES.get(key)
    if entry is None or entry[0] is not machine:  # an id reused by another machine is a miss
        entry = TEMPLATES[key] = (machine, SpatialFemTemplate.build(machine, config, options))
        while len(TEMPLATES) > TEMPLATE_CACHE_SIZE:
            TEMPLATES.popitem(last=False)
    TEMPLATES.move_to_end(key)
    return entry[1]


class SpatialMachineModel(LeggedMachine):
    """The machine of a case whose ``machine`` is an :class:`analytic.spatial.SpatialMachine`."""

    n_dof = 6
    point_dim = 3
    baseline_label = "as described"
    joints_at = "the universal and spherical joints of every leg"
    reports_serial_margin = True
    has_serial_singularities = True  # a universal joint along its leg; a PUS rod normal to its rail; an RUS crank
    length_scale_source = "the machine's size (the largest distance between two platform points)"
    bar_model = "per leg (machine)"
    ROTARY = ("RUS",)

    def __init__(self, case: Case):
        self.case = case
        self.machine = case.machine

    @property
    def length_scale(self) -> float:
        from analytic.spatial import platform_size

        return platform_size(self.machine)

    @property
    def slider_count(self) -> int:
        return sum(leg.type == "PUS" for leg in self.machine.legs)

    def _solve(self, pose: NDArray, branch: str):
        from analytic.spatial import solve_spatial_legs

        return solve_spatial_legs(self.machine, pose, branch, strict=False)

    def conditions(self, poses: NDArray, reasons: bool = True):
        from analytic.linalg6 import condition_2norm
        from analytic.spatial import force_matrix, solve_spatial_legs, spatial_reasons

        config = solve_spatial_legs(self.machine, poses, self.case.branch, strict=False)
        condition = np.full(len(config.poses), np.nan)
        ok = config.reachable
        if ok.any():
            A = force_matrix(config.take(ok))
            A[:, 3:] /= self.length_scale
            condition[ok] = condition_2norm(A)
        return config, condition, spatial_reasons(config) if reasons else None

    def analyze(self, poses: NDArray, detail=None):
        from analytic.spatial import analyze_spatial_machine

        case = self.case
        return analyze_spatial_machine(self.machine, poses, case.wrench, case.branch, case.max_condition)

    def fem_batch(self, config, options: FemOptions | None = None, **kwargs):
        from compare.models.spatial_fem import analyze_spatial_fem_batch

        case = self.case
        options = case.fem if options is None else options
        if kwargs.get("detail") is None and len(config.poses):  # the template of machine and options, planned once
            kwargs.pop("detail", None)
            return fem_template(self.machine, config, options).analyze(config, case.wrench, **kwargs)
        return analyze_spatial_fem_batch(self.machine, config, case.wrench, options, **kwargs)

    def fem_single(self, config, detail=None, check: bool = False):
        from compare.models.spatial_fem import analyze_spatial_fem

        case = self.case
        return analyze_spatial_fem(self.machine, config, case.wrench, case.fem, check=check, detail=detail)

    def iter_solutions(self, config, check: bool = False):
        from compare.models.spatial_fem import iter_spatial_solutions

        yield from iter_spatial_solutions(self.machine, config, self.case.wrench, self.case.fem, check=check)

    def frame(self, config, index: int = 0):
        from compare.models.spatial_fem import build_spatial_frame

        return build_spatial_frame(self.machine, config, self.case.fem, index)

    def carriage_nodes(self, frame) -> list[tuple[int, tuple[float, ...], float]]:
        """A PUS slider node carries its mass along its rail."""
        return [(frame.nodes[f"leg{k}.slider"], tuple(leg.rail), 1.0) for k, leg in enumerate(self.machine.legs)
                if leg.type == "PUS" and f"leg{k}.slider" in frame.nodes]

    def force_matrix(self, config) -> NDArray:
        from analytic.spatial import force_matrix

        return force_matrix(config)

    def serial_margin(self, config) -> NDArray[np.float64]:
        from analytic.spatial import serial_margin

        return serial_margin(config)

    def serial_holes(self, phi: float) -> list[tuple[tuple[float, float], float]]:
        return []  # the plane-map holes of a planar machine; a spatial machine's maps sample its poses

    def bar_mass(self, config, bar_density: float | None, crank_density: float | None) -> NDArray[np.float64]:
        from compare.models.mass import mean_area

        bars = np.zeros(len(config.poses))
        for k, leg in enumerate(self.machine.legs):
            if leg.bar is not None and bar_density is not None:
                if leg.type == "UPS":  # the bar is as long as the leg
                    d = config.points[leg.platform_point] - config.points[f"leg{k}.joint"]
                    length = np.linalg.norm(d.astype(float), axis=1)
                else:
                    length = leg.rod_length
                bars += bar_density * leg.bar.count * mean_area(leg.bar.area) * length
            if leg.crank is not None and crank_density is not None:
                bars += crank_density * mean_area(leg.crank.area) * leg.crank_length
        return bars

    def column_base_z(self, detail) -> float | None:
        return None
