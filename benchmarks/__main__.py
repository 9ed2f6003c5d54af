"""``python -m benchmarks [--json] [--quick]``: how fast the batched models are, against OpenSeesPy.

FE rows: the paper-equivalent machine (compare.robot_model) with ``elements_per_bar`` uniform
(mid-element, ``taper: stepped``) bar elements -- the model OpenSees' elastic beam columns can
express exactly -- at ``poses`` reachable poses of a workspace grid, three unit-wrench load cases
per pose (the full 3x3 compliance).  ``seconds`` is the best of ``--repeat`` runs of the whole
batched path (template, coordinates, solve); ``opensees_us_per_pose`` is OpenSeesPy building and
solving the same model pose by pose on a sample of poses (``--sample``), ``max_rel_diff`` the
largest |C_ours - C_opensees| / max |C_opensees| on that sample, ``peak_mb`` the peak of traced
allocations (tracemalloc, a separate run).  Analytic rows: IK, force analysis, C, K and the
deflection for ``poses`` poses (analytic.compliance.analyze_many).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
import tracemalloc

import numpy as np

from analytic import RobotParameters, inverse_kinematics
from analytic.compliance import analyze_many
from analytic.statics import pose_conditions
from compare.cases import FemOptions
from compare.robot_model import build_frame, compliance_fem_batch

WRENCH = (500.0, 500.0, 0.0)
KEYS = ("model", "poses", "elements_per_bar", "seconds", "us_per_pose", "opensees_us_per_pose", "ratio",
        "peak_mb", "max_rel_diff")


def workspace_poses(params: RobotParameters, n: int) -> np.ndarray:
    """The first n reachable, well-conditioned poses of a (y, z, phi) grid over the workspace."""
    side = int(np.ceil((3 * n) ** (1 / 3))) + 2
    y, z = np.linspace(-0.45, 0.5, side), np.linspace(-0.2, 0.6, side)
    phi = np.radians(np.linspace(-25.0, 25.0, side))
    grid = np.stack(np.meshgrid(y, z, phi, indexing="ij"), axis=-1).reshape(-1, 3)
    _, cond = pose_conditions(params, grid)
    grid = grid[cond < 1e3]  # reachable (not NaN) and well conditioned
    if len(grid) < n:
        raise RuntimeError(f"the grid holds only {len(grid)} valid poses, {n} wanted")
    return grid[np.linspace(0, len(grid) - 1, n).astype(int)]


def best_time(job, repeat: int) -> tuple[float, object]:
    best, out = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        out = job()
        best = min(best, time.perf_counter() - start)
    return best, out


def peak_mb(job) -> float:
    tracemalloc.start()
    job()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def opensees_sample(params, config, options, sample: int, ours: np.ndarray):
    """(microseconds per pose, max relative difference) of OpenSeesPy on the first poses."""
    from .opensees_model import compliance_opensees, import_opensees

    ops = import_opensees()
    frame = build_frame(params, config, options, 0)
    section = frame.model.sections[0]
    table = np.asarray(frame.model.beams, dtype=float)
    mid = 0.5 * (table[:, 3] + table[:, 4])
    values = list(zip(section.values("A", mid).tolist(), section.values("I", mid).tolist()))
    sub = config.take(slice(0, sample))
    coords = frame.coordinates(sub)
    start = time.perf_counter()
    C = np.array([compliance_opensees(ops, frame, coords[k], values) for k in range(len(coords))])
    elapsed = time.perf_counter() - start
    diff = np.max(np.abs(C - ours[:sample]) / np.abs(C).max(axis=(1, 2), keepdims=True))
    return 1e6 * elapsed / len(coords), float(diff)


def fem_rows(params, poses_list, elements, repeat, sample, with_opensees):
    rows = []
    all_poses = workspace_poses(params, max(poses_list))
    for n_el in elements:
        options = FemOptions(n_el, "stepped")
        reference = None
        for n in poses_list:
            config = inverse_kinematics(params, all_poses[:n])
            seconds, C = best_time(lambda: compliance_fem_batch(params, config, options), repeat if n < 10**5 else 1)
            row = {"model": "fem", "poses": n, "elements_per_bar": n_el, "seconds": seconds,
                   "us_per_pose": 1e6 * seconds / n, "opensees_us_per_pose": None, "ratio": None,
                   "peak_mb": peak_mb(lambda: compliance_fem_batch(params, config, options)), "max_rel_diff": None}
            if with_opensees:
                if reference is None:
                    reference = opensees_sample(params, config, options, min(sample, n), C)
                row["opensees_us_per_pose"], row["max_rel_diff"] = reference
                row["ratio"] = reference[0] / row["us_per_pose"]
            rows.append(row)
            print(_line(row), file=sys.stderr)
    return rows


def analytic_rows(params, poses_list, repeat):
    rows = []
    rng = np.random.default_rng(0)
    for n in poses_list:
        poses = workspace_poses(params, min(n, 10**5))
        poses = poses[rng.integers(0, len(poses), n)] if n > len(poses) else poses
        job = lambda: analyze_many(params, poses, WRENCH, fields=("compliance", "stiffness", "displacement"))  # noqa: E731
        seconds, _ = best_time(job, repeat)
        rows.append({"model": "analytic", "poses": n, "elements_per_bar": None, "seconds": seconds,
                     "us_per_pose": 1e6 * seconds / n, "opensees_us_per_pose": None, "ratio": None,
                     "peak_mb": peak_mb(job), "max_rel_diff": None})
        print(_line(rows[-1]), file=sys.stderr)
    return rows


def cli_seconds(repeat: int) -> float:
    """Wall time of ``python -m compare cases/case1.yaml`` (interpreter start included)."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "compare", "cases/case1.yaml"], cwd=root, check=True,
                       stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - start)
    return best


def _fmt(value, spec: str) -> str:
    return "-" if value is None else format(value, spec)


def _line(row) -> str:
    return (f"{row['model']:>8} {row['poses']:>8} {_fmt(row['elements_per_bar'], 'd'):>6} {row['seconds']:>9.4f} "
            f"{row['us_per_pose']:>9.2f} {_fmt(row['opensees_us_per_pose'], '.1f'):>11} {_fmt(row['ratio'], '.0f'):>7} "
            f"{row['peak_mb']:>8.1f} {_fmt(row['max_rel_diff'], '.1e'):>9}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", action="store_true", help="print the rows as a JSON list")
    parser.add_argument("--quick", action="store_true", help="small sizes only (a smoke test)")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per row; the best counts (default 3)")
    parser.add_argument("--sample", type=int, default=50, help="poses solved by OpenSeesPy per row (default 50)")
    parser.add_argument("--no-opensees", action="store_true", help="skip the OpenSeesPy comparison")
    args = parser.parse_args(argv)
    params = RobotParameters()
    if args.quick:
        fem_sizes, elements, analytic_sizes = [100, 1000], [1, 10], [10**4]
    else:
        fem_sizes, elements, analytic_sizes = [10**2, 10**3, 10**4, 10**5], [1, 10, 100], [10**4, 10**5, 10**6]
    with_opensees, skipped = not args.no_opensees, "--no-opensees"
    if with_opensees:
        from .opensees_model import OpenSeesUnavailable, import_opensees

        try:
            import_opensees()
        except OpenSeesUnavailable as exc:
            with_opensees, skipped = False, str(exc)
    if not with_opensees:
        print(f"OpenSees column skipped: {skipped}", file=sys.stderr)
    print(f"{'model':>8} {'poses':>8} {'el/bar':>6} {'seconds':>9} {'us/pose':>9} {'OpenSees us':>11} "
          f"{'ratio':>7} {'peak MB':>8} {'max diff':>9}", file=sys.stderr)
    rows = fem_rows(params, fem_sizes, elements, args.repeat, args.sample, with_opensees)
    rows += analytic_rows(params, analytic_sizes, args.repeat)
    cli = cli_seconds(args.repeat)
    machine = {"python": platform.python_version(), "numpy": np.__version__, "machine": platform.machine(),
               "processor": _cpu(), "cores": os.cpu_count()}
    if args.json:
        print(json.dumps([{k: r[k] for k in KEYS} for r in rows], indent=1))
    else:
        print(f"\nmachine: {machine}")
        print(f"python -m compare cases/case1.yaml, end to end: {cli:.2f} s (best of {args.repeat})")
    return 0


def _cpu() -> str:
    try:
        with open("/proc/cpuinfo") as handle:
            for line in handle:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


if __name__ == "__main__":
    sys.exit(main())
