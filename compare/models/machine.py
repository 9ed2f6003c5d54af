"""The two models of a case, whichever machine it describes: the 2PRR-PPR of the paper
(``robot:``, analytic/ and compare.models.paper_fem) or any described planar machine (``machine:``,
analytic.planar and compare.models.described_fem).  The studies (sweeps, convergence, VTK series) call
these and never ask which one it is."""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.case import Case, FemOptions


def is_machine(case: Case) -> bool:
    return case.machine is not None


def dof(case: Case) -> int:
    """The platform's DOF: 3 (y, z, phi), or 2 (y, z) for a point platform on two legs."""
    return 3 if case.machine is None else case.machine.n_dof


def length_scale(case: Case) -> float:
    """The characteristic length (m) that puts rotations beside translations in the differences."""
    from analytic.geometry import characteristic_length

    return characteristic_length(case.params if case.machine is None else case.machine)


def bar_model(case: Case) -> str:
    """How the bars enter the analytic model, as the reports print it."""
    return case.params.bar_model if case.machine is None else "per leg (machine)"


def conditions(case: Case, poses: NDArray, reasons: bool = True) -> tuple[object, NDArray, list[str] | None]:
    """(configuration, cond(A) (n,) -- NaN out of reach, reasons (n,) -- "" where reachable;
    None unless ``reasons``)."""
    if case.machine is None:
        from analytic.kinematics import unreachable_reasons
        from analytic.statics import pose_conditions

        config, condition = pose_conditions(case.params, poses, case.branch)
        return config, condition, unreachable_reasons(config.shortfall, case.params) if reasons else None
    from analytic.linalg2 import inv_and_condition
    from analytic.planar import solve_legs
    from analytic.planar.kinematics import unreachable_reasons
    from analytic.planar.model import force_matrix

    config = solve_legs(case.machine, poses, case.branch, strict=False)
    condition = np.full(len(poses), np.nan)
    ok = config.reachable
    if ok.any():
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            _, cond = inv_and_condition(force_matrix(config.take(ok)), length_scale(case))
        condition[ok] = cond
    return config, condition, unreachable_reasons(case.machine, config.shortfall) if reasons else None


def analyze(case: Case, poses: NDArray):
    """The analytic model at ``poses`` (n, 3) on the case's branch (raises for a pose out of
    reach or singular)."""
    if case.machine is None:
        from analytic.compliance import analyze as analyze_robot

        return analyze_robot(case.params, poses, case.wrench, case.branch, case.max_condition)
    from analytic.planar import analyze_machine

    return analyze_machine(case.machine, poses, case.wrench, case.branch, case.max_condition)


def fem_batch(case: Case, config, options: FemOptions | None = None, **kwargs):
    """The batched FE model at the poses of ``config`` (keywords: progress, on_failure, detail)."""
    options = case.fem if options is None else options
    if case.machine is None:
        from compare.models.paper_fem import analyze_fem_batch

        return analyze_fem_batch(case.params, config, case.wrench, options, **kwargs)
    from compare.models.described_fem import analyze_machine_fem_batch

    return analyze_machine_fem_batch(case.machine, config, case.wrench, options, **kwargs)


def fem_single(case: Case, config, detail=None, check: bool = False):
    """The single-model FE path (frames and solutions kept, for VTK files and figures)."""
    if case.machine is None:
        from compare.models.paper_fem import analyze_fem

        return analyze_fem(case.params, config, case.wrench, case.fem, detail=detail, check=check)
    from compare.models.described_fem import analyze_machine_fem

    return analyze_machine_fem(case.machine, config, case.wrench, case.fem, check=check, detail=detail)


def iter_solutions(case: Case, config, check: bool = False):
    """Yield each pose's :class:`fem.Solution` (one model in memory at a time), for VTK series."""
    if case.machine is None:
        from compare.models.paper_fem import iter_fem_solutions

        for _, solution in iter_fem_solutions(case.params, config, case.wrench, case.fem, check=check):
            yield solution
        return
    from compare.models.described_fem import _loads, build_machine_frame, wrench_at_p

    W = wrench_at_p(case.machine, case.wrench, len(config.poses))
    for index in range(len(config.poses)):
        frame = build_machine_frame(case.machine, config, case.fem, index)
        yield frame.model.solve(_loads(frame, W[index]), check=check)


def force_matrix(case: Case, config) -> NDArray:
    """A of W = A F at the poses of ``config`` (n, 3, 3): rows f_y, f_z, m_x; columns the legs."""
    if case.machine is None:
        from analytic.statics import force_matrix as robot_force_matrix

        return robot_force_matrix(config)
    from analytic.planar.model import force_matrix as machine_force_matrix

    return machine_force_matrix(config)


def serial_margin(case: Case, config) -> NDArray[np.float64]:
    """(n, legs) angle (rad) of each leg or chain from its serial singularity; NaN where it has none."""
    if case.machine is None:
        from analytic.kinematics import serial_margin as robot_margin

        return robot_margin(config)
    from analytic.planar.kinematics import serial_margin as machine_margin

    return machine_margin(config)


def serial_holes(case: Case, phi: float) -> list[tuple[tuple[float, float], float]]:
    """The refused discs ((y, z) centre of P, radius), m, of the plane at ``phi`` that no sampling
    finds: an RPR leg's platform point on its base (zero length, radius 0) and an RRR leg's
    within |l1 - l2| of its base (out of reach, folded at the edge).  None for the 2PRR-PPR."""
    if case.machine is None:
        return []
    c, s = np.cos(phi), np.sin(phi)
    out = []
    for leg in case.machine.legs:
        if leg.type not in ("RPR", "RRR"):
            continue
        ry, rz = case.machine.platform[leg.platform_point]
        centre = (float(leg.base[0] - (c * ry - s * rz)), float(leg.base[1] - (s * ry + c * rz)))
        out.append((centre, 0.0 if leg.type == "RPR" else abs(float(leg.crank_length) - float(leg.bar_length))))
    return out
