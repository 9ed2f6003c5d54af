"""Design-study benchmark (docs/design-studies.md): ``python -m benchmarks --design``.

1. The cost of one design against the models' own: a design's row (both models over a 100 x 100
   map, every global index, the mass, the FE - analytic gap) beside the bare batched FE
   compliance (its plan built) plus the analytic model on the same valid poses, in one
   process, interleaved, the best of ``--repeat`` -- CPU seconds of this process (the machine
   may be shared) and wall seconds.  Goal: at most 2x.
2. The scale goal: 1,000 designs (Latin hypercube over bar area, bar length, rail distance of
   the Table 1 machine) x 10,000 poses (a 100 x 100 workspace map), both models, on a local
   cluster of 2 workers -- wall time, designs/s, FE poses/s; then the same with the regular
   workspace on (goal: at most 25 s, and within 1.5x of it off).
3. The regular workspace of a 200 x 200 map against the map itself (the sweep and its global
   indices), CPU seconds, one process.  Goal: at most 20 %.
4. A spatial design study (cases/design_6ups.yaml): seconds per design and per pose, and the
   same ratio as 1 against its machine's batched FE and analytic model.
4b. A design study of a machine of lower mobility (cases/design_delta.yaml, the rotary Delta):
   the same, against its FE (compare.models.lower_frame.analyze_lower_fem: one frame per pose)
   and analytic model on the design's valid poses.
5. The speed-up: a 100-design study of the same kind on 1 and then 2 workers.
6. The scheduler's overhead: 1,000 empty tasks on a 4-worker local cluster (ms per task), set
   against the mean task time of the studies.
The per-design cost and memory come from the study's own calibration (compare.studies.design.execute).
The load average of the machine is printed before and after (``os.getloadavg``).
"""
from __future__ import annotations

import argparse
import copy
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

BASE = {
    "name": "Table 1 machine over a 100 x 100 map",
    "robot": {"a": 0.5, "platform": {"h1": 0.1, "h2": 0.1, "h3": 0.1732}, "offsets": {"d1": 0.15, "d2": 0.15, "d3": 0.1},
              "bars": {"length": 0.8, "count": 2, "E": 200.0e9, "area": {"start": 0.00356, "end": 0.001632},
                       "model": "tapered"},
              "drives": {"lead": 0.01, "gear_ratio": 2, "k_tor": 3.0e4}},
    "workspace": {"y": {"start": -0.6, "stop": 0.6, "points": 100}, "z": {"start": -0.3, "stop": 0.9, "points": 100},
                  "phi_deg": 0.0},
    "wrench": {"fy": 0.0, "fz": 500.0, "mx": 0.0},
    "masses": {"platform": {"m": 20.0, "J": 0.15}, "carriages": 4.0, "bar_density": 7850.0},
}


def study_data(designs: int, points: int, regular: bool = False) -> dict:
    base = copy.deepcopy(BASE)
    base["workspace"]["y"]["points"] = base["workspace"]["z"]["points"] = points
    return {"name": f"benchmark: {designs} designs x {points * points} poses", "study": "design", "base": base,
            "parameters": {"bar_area": {"keys": ["robot.bars.area.start",
                                                 {"key": "robot.bars.area.end", "times": 0.45842696629213485}],
                                        "min": 0.0015, "max": 0.006, "log": True},
                           "bar_length": {"key": "robot.bars.length", "min": 0.7, "max": 1.0},
                           "rail_distance": {"key": "robot.a", "min": 0.4, "max": 0.6}},
            "sampling": {"method": "latin", "samples": designs, "seed": 0}, "regular_workspace": regular}


def run(designs: int, points: int, workers: int, regular: bool = False) -> dict:
    from compare.studies.design.spec import parse_design
    from compare.studies.design.study import run_study

    study = parse_design(study_data(designs, points, regular), None)
    folder = Path(tempfile.mkdtemp(prefix="pkm-design-bench-"))
    try:
        start = time.perf_counter()
        result = run_study(study, folder, "bench", workers=workers, progress=False)
        wall = time.perf_counter() - start
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    e = result.execution.describe()
    poses = designs * points * points
    return {"designs": designs, "poses_per_design": points * points, "workers": workers, "wall_s": round(wall, 2),
            "designs_per_s": round(designs / wall, 2), "fe_poses_per_s": round(poses / wall),
            "tasks": e["tasks"], "designs_per_task": e["designs_per_task"], "task_s_mean": e["task_s"]["mean"],
            "calibration": e["calibration"]}


def _interleaved(jobs: dict, repeat: int) -> tuple[dict, dict]:
    """(best CPU seconds, best wall seconds) of each job, the jobs run in turn ``repeat`` times."""
    cpu, wall = {k: float("inf") for k in jobs}, {k: float("inf") for k in jobs}
    for _ in range(repeat):
        for name, job in jobs.items():
            c, w = time.process_time(), time.perf_counter()
            job()
            cpu[name] = min(cpu[name], time.process_time() - c)
            wall[name] = min(wall[name], time.perf_counter() - w)
    return cpu, wall


def _bare_jobs(case, poses) -> tuple[dict, int]:
    """The bare cost of a case's models at ``poses``: the batched FE compliance (its plan built
    before the clock starts; the three unit loads, no element results) and the analytic model,
    at the valid poses; and their number."""
    from compare.models.machine import machine_of

    machine = machine_of(case)
    config, condition, _ = machine.conditions(poses, reasons=False)
    valid = poses[config.reachable & (condition <= case.max_condition)]
    analysis = machine.analyze(valid)
    if case.machine is None:
        from compare.models.paper_fem import FemBatchTemplate

        template = FemBatchTemplate.build(case.params, analysis.config, case.fem)
        fe = lambda: template.compliance(analysis.config)  # noqa: E731
    else:  # a described or spatial machine: its batched FE as the studies call it
        fe = lambda: machine.fem_batch(analysis.config, on_failure="mask")  # noqa: E731
    return {"fe": fe, "analytic": lambda: machine.analyze(valid)}, len(valid)


def per_design(points: int = 100, repeat: int = 7) -> dict:
    """One design's row beside the bare FE + analytic model on the same poses (module docstring, 1)."""
    import numpy as np

    from compare.studies.design.evaluate import Evaluator
    from compare.studies.design.spec import parse_design

    evaluator = Evaluator.of(parse_design(study_data(1, points), None))
    values = np.array([[0.003, 0.8, 0.5]])
    case = evaluator.case(values[0])
    jobs, valid = _bare_jobs(case, case.study.poses)
    jobs["row"] = lambda: evaluator.rows(np.array([0]), values)
    evaluator.rows(np.array([0]), values)  # warm: imports, the generated code of the topology
    cpu, wall = _interleaved(jobs, repeat)
    return {"poses": points * points, "valid_poses": valid, "repeat": repeat,
            "cpu_ms": {k: round(1e3 * v, 2) for k, v in cpu.items()},
            "wall_ms": {k: round(1e3 * v, 2) for k, v in wall.items()},
            "ratio_cpu": round(cpu["row"] / (cpu["fe"] + cpu["analytic"]), 2),
            "ratio_wall": round(wall["row"] / (wall["fe"] + wall["analytic"]), 2)}


def regular_map(points: int = 200) -> dict:
    """The regular workspace of a ``points`` x ``points`` map against the map (module docstring, 3)."""
    import numpy as np

    from compare.studies import indices
    from compare.studies.design.evaluate import Evaluator
    from compare.studies.design.spec import parse_design
    from compare.studies.sweep import run_sweep

    case = Evaluator.of(parse_design(study_data(1, points, True), None)).case(np.array([0.003, 0.8, 0.5]))
    c, w = time.process_time(), time.perf_counter()
    sweep = run_sweep(case, progress=False)
    local = indices.sweep_local(sweep)
    indices.global_indices(sweep, local)
    map_cpu, map_wall = time.process_time() - c, time.perf_counter() - w
    c, w = time.process_time(), time.perf_counter()
    found = indices.regular_workspace(sweep, local)
    rw_cpu, rw_wall = time.process_time() - c, time.perf_counter() - w
    return {"points": points * points, "map_cpu_s": round(map_cpu, 3), "map_wall_s": round(map_wall, 3),
            "regular_cpu_s": round(rw_cpu, 3), "regular_wall_s": round(rw_wall, 3),
            "evaluations": found["resolution"].get("evaluations"), "fraction_cpu": round(rw_cpu / map_cpu, 3)}


SPATIAL = Path(__file__).resolve().parent.parent / "cases" / "design_6ups.yaml"


def spatial_design(designs: int = 3, repeat: int = 3) -> dict:
    """A few designs of cases/design_6ups.yaml, one process (module docstring, 4)."""
    import numpy as np

    from compare.casefiles import yaml12
    from compare.studies.design.evaluate import Evaluator
    from compare.studies.design.spec import parse_design

    study = parse_design(yaml12.load(SPATIAL.read_text()).data, SPATIAL)
    evaluator = Evaluator.of(study)
    values = np.asarray(study.values)[:designs]
    case = evaluator.case(values[0])
    jobs, valid = _bare_jobs(case, case.study.poses)
    jobs["row"] = lambda: evaluator.rows(np.arange(1), values[:1])
    cpu, wall = _interleaved(jobs, repeat)
    c = time.process_time()
    rows = evaluator.rows(np.arange(len(values)), values)
    each = (time.process_time() - c) / len(values)
    return {"case": "cases/design_6ups.yaml", "designs": len(values), "poses": int(rows[0]["poses"]),
            "valid_poses": valid, "cpu_s_per_design": round(each, 3),
            "cpu_us_per_pose": round(1e6 * each / max(int(rows[0]["poses"]), 1), 1),
            "cpu_ms": {k: round(1e3 * v, 2) for k, v in cpu.items()},
            "ratio_cpu": round(cpu["row"] / (cpu["fe"] + cpu["analytic"]), 2)}


LOWER = Path(__file__).resolve().parent.parent / "cases" / "design_delta.yaml"


def lower_design(repeat: int = 3) -> dict:
    """The designs of cases/design_delta.yaml, one process (module docstring, 4b)."""
    import numpy as np

    from compare.casefiles import yaml12
    from compare.models.lower import LowerMobilityModel
    from compare.studies.design.evaluate import Evaluator
    from compare.studies.design.spec import parse_design

    study = parse_design(yaml12.load(LOWER.read_text()).data, LOWER)
    evaluator = Evaluator.of(study)
    values = np.asarray(study.values)
    case = evaluator.case(values[0])
    machine = LowerMobilityModel(case)
    poses = case.study.poses
    valid = poses[[not why for why in machine.reasons(machine.solve(poses))]]
    config = machine.analyze(valid).config
    jobs = {"fe": lambda: machine.fem(config), "analytic": lambda: machine.analyze(valid),
            "row": lambda: evaluator.rows(np.arange(1), values[:1])}
    jobs["row"]()  # warm: imports
    cpu, wall = _interleaved(jobs, repeat)
    c = time.process_time()
    rows = evaluator.rows(np.arange(len(values)), values)
    each = (time.process_time() - c) / len(values)
    return {"case": "cases/design_delta.yaml", "designs": len(values), "poses": int(rows[0]["poses"]),
            "valid_poses": len(valid), "cpu_s_per_design": round(each, 3),
            "cpu_us_per_pose": round(1e6 * each / max(int(rows[0]["poses"]), 1), 1),
            "cpu_ms": {k: round(1e3 * v, 2) for k, v in cpu.items()},
            "ratio_cpu": round(cpu["row"] / (cpu["fe"] + cpu["analytic"]), 2)}


def scheduler_overhead(workers: int = 4, tasks: int = 1000) -> dict:
    from dask.distributed import Client, wait

    from compare.studies.design.execute import local_cluster

    cluster = local_cluster(workers)
    client = Client(cluster)
    try:
        client.submit(int, 0).result()  # warm
        start = time.perf_counter()
        futures = [client.submit(int, i, pure=False) for i in range(tasks)]
        wait(futures)
        seconds = time.perf_counter() - start
    finally:
        client.close()
        cluster.close()
    return {"workers": workers, "empty_tasks": tasks, "wall_s": round(seconds, 3),
            "ms_per_task": round(1000 * seconds / tasks, 3)}


HEADER = (f"{'study':>9} {'designs':>8} {'poses':>7} {'workers':>7} {'wall s':>8} {'designs/s':>9} "
          f"{'FE poses/s':>10} {'tasks':>5} {'per task':>8} {'task s':>7}")
"""The table's columns (stderr, like ``python -m benchmarks``): poses per design, designs per task,
mean task seconds."""


def table_line(study: str, row: dict) -> str:
    """One study of :func:`run` as a row of the table."""
    return (f"{study:>9} {row['designs']:>8} {row['poses_per_design']:>7} {row['workers']:>7} {row['wall_s']:>8.2f} "
            f"{row['designs_per_s']:>9.2f} {row['fe_poses_per_s']:>10} {row['tasks']:>5} "
            f"{row['designs_per_task']:>8} {row['task_s_mean']:>7.3f}")


def _goal(value: float, limit: float) -> str:
    return "goal met" if value <= limit else "goal missed"


def goals(rows: dict) -> str:
    """The issue's goals, one line each, with the measured ratios (issue 26, docs/design-studies.md)."""
    d, rm, sp = rows["per_design"], rows["regular_map"], rows["spatial"]
    scale, regular = rows["scale"], rows["scale_regular"]
    ratio = regular["wall_s"] / scale["wall_s"]
    cpu = d["cpu_ms"]
    return (f"per design ({d['poses']} poses, {d['valid_poses']} valid): row {cpu['row']:.1f} ms CPU against the bare "
            f"FE {cpu['fe']:.1f} ms + analytic {cpu['analytic']:.1f} ms = {d['ratio_cpu']:.2f}x (wall "
            f"{d['ratio_wall']:.2f}x; goal <= 2x: {_goal(d['ratio_cpu'], 2.0)})\n"
            f"scale: {scale['designs']} designs in {scale['wall_s']:.2f} s (goal <= 25 s for 1,000 x 10^4 on 2 workers: "
            f"{_scale_goal(scale)}); regular workspace on: "
            f"{regular['wall_s']:.2f} s = {ratio:.2f}x off (goal <= 1.5x: {_regular_goal(scale, ratio)})\n"
            f"regular workspace of a {rm['points']}-point map: {rm['regular_cpu_s']:.3f} s CPU against the map's "
            f"{rm['map_cpu_s']:.3f} s = {100 * rm['fraction_cpu']:.0f} % ({rm['evaluations']} predicate points; goal "
            f"<= 20 %: {_goal(rm['fraction_cpu'], 0.2)})\n"
            f"spatial design ({sp['case']}, {sp['poses']} poses): {sp['cpu_s_per_design']:.3f} s CPU per design, "
            f"{sp['cpu_us_per_pose']:.0f} us per pose; row = {sp['ratio_cpu']:.2f}x its FE + analytic\n"
            + _lower_line(rows.get("lower")) +
            f"load average (1 min) before / after: {rows['load'][0]:.2f} / {rows['load'][1]:.2f} on {rows['cpu_count']} "
            f"cores\n")


def _scale_goal(scale: dict) -> str:
    """The 1,000 x 10^4 goal judged where the run is of designs of 10^4 poses on 2 workers
    (scaled to 1,000 designs); "not judged" for another size (its time says nothing of it)."""
    if scale["poses_per_design"] != 10_000 or scale["workers"] != 2:
        return f"not judged at {scale['poses_per_design']} poses per design on {scale['workers']} workers"
    return f"{_goal(scale['wall_s'] * 1000 / scale['designs'], 25.0)}, scaled to 1,000 designs"


def _regular_goal(scale: dict, ratio: float) -> str:
    """The regular workspace's goal (within 1.5x of the study without it) judged on the goal's
    study only, as :func:`_scale_goal`."""
    if scale["poses_per_design"] != 10_000 or scale["workers"] != 2:
        return f"not judged at {scale['poses_per_design']} poses per design"
    return _goal(ratio, 1.5)


def _lower_line(lo: dict | None) -> str:
    if lo is None:
        return ""
    return (f"lower-mobility design ({lo['case']}, {lo['poses']} poses): {lo['cpu_s_per_design']:.3f} s CPU per design, "
            f"{lo['cpu_us_per_pose']:.0f} us per pose; row = {lo['ratio_cpu']:.2f}x its FE + analytic\n")


def summary(rows: dict) -> str:
    """The plain (not ``--json``) result: speed-up, scale and the scheduler's overhead in three
    lines, then the goals (:func:`goals`)."""
    scale, overhead = rows["scale"], rows["overhead"]
    one, two = rows["speedup"]
    return (f"speed-up 1 -> 2 workers ({one['designs']} designs): {one['wall_s']:.2f} s -> {two['wall_s']:.2f} s = "
            f"{rows['speedup_ratio']:.2f}x\n"
            f"scale: {scale['designs']} designs x {scale['poses_per_design']} poses on {scale['workers']} workers: "
            f"{scale['wall_s']:.2f} s ({scale['designs_per_s']:.2f} designs/s, {scale['fe_poses_per_s']} FE poses/s)\n"
            f"scheduler overhead ({overhead['workers']}-worker local cluster, {overhead['empty_tasks']} empty tasks): "
            f"{overhead['ms_per_task']:.3f} ms per task = {100 * overhead['fraction_of_mean_task']:.2f} % of the mean "
            f"task\n" + goals(rows))


def _load() -> float:
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return float("nan")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks --design", description=__doc__.split("\n\n")[0])
    parser.add_argument("--designs", type=int, default=1000)
    parser.add_argument("--points", type=int, default=100, help="grid points per axis of each design's map")
    parser.add_argument("--speedup-designs", type=int, default=100)
    parser.add_argument("--regular-points", type=int, default=200,
                        help="grid points per axis of the map whose regular workspace is timed (default 200)")
    parser.add_argument("--repeat", type=int, default=7, help="interleaved runs of the per-design comparison")
    parser.add_argument("--json", action="store_true", help="print the results as one JSON object")
    args = parser.parse_args(argv)
    rows = {"cpu_count": os.cpu_count()}
    load = [_load()]
    rows["per_design"] = per_design(args.points, args.repeat)
    rows["regular_map"] = regular_map(args.regular_points)
    rows["spatial"] = spatial_design()
    rows["lower"] = lower_design()
    print(HEADER, file=sys.stderr)
    rows["speedup"] = []
    for workers in (1, 2):
        rows["speedup"].append(run(args.speedup_designs, args.points, workers))
        print(table_line("speed-up", rows["speedup"][-1]), file=sys.stderr)
    rows["speedup_ratio"] = round(rows["speedup"][0]["wall_s"] / rows["speedup"][1]["wall_s"], 2)
    rows["scale"] = run(args.designs, args.points, 2)
    print(table_line("scale", rows["scale"]), file=sys.stderr)
    rows["scale_regular"] = run(args.designs, args.points, 2, regular=True)
    print(table_line("regular", rows["scale_regular"]), file=sys.stderr)
    rows["overhead"] = scheduler_overhead()
    rows["overhead"]["fraction_of_mean_task"] = round(rows["overhead"]["ms_per_task"] / 1000 /
                                                      rows["scale"]["task_s_mean"], 5)
    rows["load"] = load + [_load()]
    sys.stdout.write(json.dumps(rows, indent=1) + "\n" if args.json else summary(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
