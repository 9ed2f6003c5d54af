"""The FE model of the machines of lower mobility (compare.models.lower_frame.analyze_lower_fem:
one frame built and solved per pose) on the shipped maps, cases/machines/{3prs, delta,
orthoglide, tricept}_workspace.yaml, at their valid poses: the present path (the members'
sections made once per machine and shared by every pose's frame) against the path that made
them per pose (``_REUSE_SECTIONS`` False), interleaved in one run, best of ``repeat`` each.
``max_rel_diff``: the largest |C_new - C_old| / max |C_old| over the poses (0: bit for bit).
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

MACHINES = ("3prs", "delta", "orthoglide", "tricept")
HEADER = f"{'machine':>11} {'poses':>6} {'before ms/pose':>14} {'after ms/pose':>13} {'speed-up':>8} {'max diff':>9}"
CASES = Path(__file__).resolve().parent.parent / "cases" / "machines"


def _setup(name: str):
    from compare.casefiles.case import load_case
    from compare.models.lower import LowerMobilityModel

    case = load_case(CASES / f"{name}_workspace.yaml")
    machine = LowerMobilityModel(case)
    poses = case.study.poses
    valid = np.array([not why for why in machine.reasons(machine.solve(poses))], dtype=bool)
    config = machine.analyze(poses[valid]).config
    return case, machine, config


def lower_rows(repeat: int = 3, machines=MACHINES) -> list[dict]:
    """One row per machine (module docstring)."""
    from compare.models import lower_frame

    rows = []
    for name in machines:
        case, machine, config = _setup(name)
        run = lambda: lower_frame.analyze_lower_fem(machine.model, config, case.wrench,  # noqa: E731
                                                    elements=case.fem.elements_per_bar)
        times = {False: np.inf, True: np.inf}
        results = {}
        run()  # warm: imports, caches of the solver
        try:
            for _ in range(repeat):
                for reuse in (False, True):
                    lower_frame._REUSE_SECTIONS = reuse
                    start = time.perf_counter()
                    results[reuse] = run()
                    times[reuse] = min(times[reuse], time.perf_counter() - start)
        finally:
            lower_frame._REUSE_SECTIONS = True
        n = len(config.poses)
        old, new = results[False].compliance, results[True].compliance
        diff = float(np.max(np.abs(new - old) / np.abs(old).max(axis=(1, 2), keepdims=True)))
        rows.append({"model": f"lower fem {name}", "poses": n, "elements_per_bar": case.fem.elements_per_bar,
                     "seconds": times[True], "us_per_pose": 1e6 * times[True] / n,
                     "before_us_per_pose": 1e6 * times[False] / n, "speed_up": times[False] / times[True],
                     "max_rel_diff": diff, "opensees_us_per_pose": None, "ratio": None, "peak_mb": None,
                     "opensees_variant": None,
                     "fields": "analyze_lower_fem: C (six unit wrenches) and the case's wrench, reactions, one "
                               "frame per pose"})
    return rows


def line(row: dict) -> str:
    return (f"{row['model'].removeprefix('lower fem '):>11} {row['poses']:>6} {row['before_us_per_pose'] / 1e3:>14.2f} "
            f"{row['us_per_pose'] / 1e3:>13.2f} {row['speed_up']:>8.2f} {row['max_rel_diff']:>9.1e}")
