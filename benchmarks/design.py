"""Design-study benchmark (docs/design-studies.md): ``python -m benchmarks --design``.

1. The scale goal: 1,000 designs (Latin hypercube over bar area, bar length, rail distance of
   the Table 1 machine) x 10,000 poses (a 100 x 100 workspace map), both models, on a local
   cluster of 2 workers -- wall time, designs/s, FE poses/s.
2. The speed-up: a 100-design study of the same kind on 1 and then 2 workers.
3. The scheduler's overhead: 1,000 empty tasks on a 4-worker local cluster (ms per task), set
   against the mean task time of the studies.
The per-design cost and memory come from the study's own calibration (compare.studies.design.execute).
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


def study_data(designs: int, points: int) -> dict:
    base = copy.deepcopy(BASE)
    base["workspace"]["y"]["points"] = base["workspace"]["z"]["points"] = points
    return {"name": f"benchmark: {designs} designs x {points * points} poses", "study": "design", "base": base,
            "parameters": {"bar_area": {"keys": ["robot.bars.area.start",
                                                 {"key": "robot.bars.area.end", "times": 0.45842696629213485}],
                                        "min": 0.0015, "max": 0.006, "log": True},
                           "bar_length": {"key": "robot.bars.length", "min": 0.7, "max": 1.0},
                           "rail_distance": {"key": "robot.a", "min": 0.4, "max": 0.6}},
            "sampling": {"method": "latin", "samples": designs, "seed": 0}, "regular_workspace": False}


def run(designs: int, points: int, workers: int) -> dict:
    from compare.studies.design.spec import parse_design
    from compare.studies.design.study import run_study

    study = parse_design(study_data(designs, points), None)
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


def summary(rows: dict) -> str:
    """The plain (not ``--json``) result: speed-up, scale and the scheduler's overhead in three lines."""
    scale, overhead = rows["scale"], rows["overhead"]
    one, two = rows["speedup"]
    return (f"speed-up 1 -> 2 workers ({one['designs']} designs): {one['wall_s']:.2f} s -> {two['wall_s']:.2f} s = "
            f"{rows['speedup_ratio']:.2f}x\n"
            f"scale: {scale['designs']} designs x {scale['poses_per_design']} poses on {scale['workers']} workers: "
            f"{scale['wall_s']:.2f} s ({scale['designs_per_s']:.2f} designs/s, {scale['fe_poses_per_s']} FE poses/s)\n"
            f"scheduler overhead ({overhead['workers']}-worker local cluster, {overhead['empty_tasks']} empty tasks): "
            f"{overhead['ms_per_task']:.3f} ms per task = {100 * overhead['fraction_of_mean_task']:.2f} % of the mean "
            f"task\n")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks --design", description=__doc__.split("\n\n")[0])
    parser.add_argument("--designs", type=int, default=1000)
    parser.add_argument("--points", type=int, default=100, help="grid points per axis of each design's map")
    parser.add_argument("--speedup-designs", type=int, default=100)
    parser.add_argument("--json", action="store_true", help="print the results as one JSON object")
    args = parser.parse_args(argv)
    rows = {"cpu_count": os.cpu_count()}
    print(HEADER, file=sys.stderr)
    rows["speedup"] = []
    for workers in (1, 2):
        rows["speedup"].append(run(args.speedup_designs, args.points, workers))
        print(table_line("speed-up", rows["speedup"][-1]), file=sys.stderr)
    rows["speedup_ratio"] = round(rows["speedup"][0]["wall_s"] / rows["speedup"][1]["wall_s"], 2)
    rows["scale"] = run(args.designs, args.points, 2)
    print(table_line("scale", rows["scale"]), file=sys.stderr)
    rows["overhead"] = scheduler_overhead()
    rows["overhead"]["fraction_of_mean_task"] = round(rows["overhead"]["ms_per_task"] / 1000 /
                                                      rows["scale"]["task_s_mean"], 5)
    sys.stdout.write(json.dumps(rows, indent=1) + "\n" if args.json else summary(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
