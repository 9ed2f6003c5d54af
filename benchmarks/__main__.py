"""``python -m benchmarks [--json] [--quick]``: how fast the batched models are, against OpenSeesPy.

FE rows: the paper-equivalent machine (compare.models.paper_fem) with ``elements_per_bar`` uniform
(mid-element, ``taper: stepped``) bar elements -- the model OpenSees' elastic beam columns can
express exactly -- at ``poses`` reachable poses of a workspace grid, three unit-wrench load cases
per pose (the full 3x3 compliance).  Both sides are built once per row (``setup_s``,
``opensees_setup_s``, not in the per-pose times) and then timed pose for pose on the same poses,
interleaved, best of ``--repeat``: ``seconds`` / ``us_per_pose`` is the batched solve of all the
poses (coordinates of the retained nodes, assembly, factorization, verdict, solve),
``opensees_us_per_pose`` the tuned OpenSeesPy model (benchmarks.opensees_model.TunedOpenSees:
moved, re-linked and factored once per pose) on the first ``--sample`` poses (at least 200),
``max_rel_diff`` the largest |C_ours - C_opensees| / max |C_opensees| over every one of those
poses, ``peak_mb`` the peak of traced allocations of our solve (tracemalloc, a separate run).
Hexapod rows (benchmarks.hexapod): the batched FE of the Gough-Stewart case per pose, the same
keys, against a tuned OpenSeesPy 3D model of the same frame.
Analytic rows: analytic.compliance.analyze_many for ``poses`` poses and the ``fields`` named; the
spatial analytic rows (benchmarks.spatial) analytic.spatial.analyze_spatial_machine on a 6-6
Gough-Stewart platform (``max_condition``: the largest cond(A) of its poses).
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
from compare.casefiles.case import FemOptions
from compare.models.paper_fem import FemBatchTemplate, build_frame

from .timing import best_time

WRENCH = (500.0, 500.0, 0.0)
KEYS = ("model", "poses", "elements_per_bar", "seconds", "us_per_pose", "opensees_us_per_pose", "ratio",
        "peak_mb", "max_rel_diff", "opensees_variant")
OPENSEES_VARIANT = ("tuned: built once; per pose setNodeCoord of every node, updateElementDomain, rigid links "
                    "made again, reset, algorithm Linear -factorOnce (one ProfileSPD factorization, RCM) for the "
                    "three unit cases")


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


def peak_mb(job) -> float:
    tracemalloc.start()
    job()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 2**20


def section_values(frame) -> list[tuple[float, float]]:
    """(A, I) of every beam at its middle: the uniform elements OpenSees is given."""
    section = frame.model.sections[0]
    table = np.asarray(frame.model.beams, dtype=float)
    mid = 0.5 * (table[:, 3] + table[:, 4])
    return list(zip(section.values("A", mid).tolist(), section.values("I", mid).tolist()))


def relative_difference(C: np.ndarray, reference: np.ndarray) -> float:
    """Largest |C - reference| / max |reference| over every pose."""
    return float(np.max(np.abs(C - reference) / np.abs(reference).max(axis=(1, 2), keepdims=True)))


def fem_rows(params, poses_list, elements, repeat, sample, with_opensees):
    """One row per (elements per bar, number of poses); OpenSees timed on the same poses,
    interleaved with ours, best of ``repeat`` each (rows of 10^5 poses as well)."""
    rows = []
    all_poses = workspace_poses(params, max(poses_list))
    ops = None
    if with_opensees:
        from .opensees_model import TunedOpenSees, import_opensees

        ops = import_opensees()
    for n_el in elements:
        options = FemOptions(n_el, "stepped")
        for n in poses_list:
            config = inverse_kinematics(params, all_poses[:n])
            start = time.perf_counter()
            template = FemBatchTemplate.build(params, config, options)
            template.compliance(config.take(slice(0, 1)))  # compiles the generated kernels
            setup = time.perf_counter() - start
            row = {"model": "fem", "poses": n, "elements_per_bar": n_el, "seconds": np.inf, "us_per_pose": None,
                   "opensees_us_per_pose": None, "ratio": None, "peak_mb": None, "max_rel_diff": None,
                   "opensees_variant": None, "setup_s": setup, "opensees_setup_s": None, "opensees_poses": None}
            tuned, coords, opensees_best = None, None, np.inf
            if ops is not None:
                m = min(n, sample)
                frame = build_frame(params, config, options, 0)
                coords = frame.coordinates(config.take(slice(0, m)))
                start = time.perf_counter()
                tuned = TunedOpenSees(ops, frame, section_values(frame))
                row["opensees_setup_s"] = time.perf_counter() - start
                row["opensees_poses"], row["opensees_variant"] = m, OPENSEES_VARIANT
            C = C_os = None
            for _ in range(repeat):  # interleaved: ours, then OpenSees, best of each
                start = time.perf_counter()
                C = template.compliance(config)
                row["seconds"] = min(row["seconds"], time.perf_counter() - start)
                if tuned is not None:
                    start = time.perf_counter()
                    C_os = np.array([tuned.compliance(coords[k]) for k in range(len(coords))])
                    opensees_best = min(opensees_best, time.perf_counter() - start)
            row["us_per_pose"] = 1e6 * row["seconds"] / n
            row["peak_mb"] = peak_mb(lambda: template.compliance(config))
            if tuned is not None:
                row["opensees_us_per_pose"] = 1e6 * opensees_best / len(coords)
                row["ratio"] = row["opensees_us_per_pose"] / row["us_per_pose"]
                row["max_rel_diff"] = relative_difference(C[:len(coords)], C_os)
            rows.append(row)
            print(_line(row), file=sys.stderr)
    return rows


ANALYTIC_FIELDS = {"C": ("compliance",), "dS": ("displacement",), "C,K,dS": ("compliance", "stiffness", "displacement")}


def analytic_rows(params, poses_list, repeat, variants=("C", "C,K,dS")):
    rows = []
    rng = np.random.default_rng(0)
    for n in poses_list:
        poses = workspace_poses(params, min(n, 10**5))
        poses = poses[rng.integers(0, len(poses), n)] if n > len(poses) else poses
        for name in variants:
            job = lambda: analyze_many(params, poses, WRENCH, fields=ANALYTIC_FIELDS[name])  # noqa: E731
            seconds, _ = best_time(job, repeat)
            rows.append({"model": "analytic", "poses": n, "elements_per_bar": None, "seconds": seconds,
                         "us_per_pose": 1e6 * seconds / n, "opensees_us_per_pose": None, "ratio": None,
                         "peak_mb": peak_mb(job), "max_rel_diff": None, "opensees_variant": None, "fields": name})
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
    what = row["model"] if row["model"] == "fem" else f"an {row.get('fields', '')}"
    return (f"{what:>9} {row['poses']:>8} {_fmt(row['elements_per_bar'], 'd'):>6} {row['seconds']:>9.4f} "
            f"{row['us_per_pose']:>9.2f} {_fmt(row['opensees_us_per_pose'], '.1f'):>11} {_fmt(row['ratio'], '.0f'):>7} "
            f"{row['peak_mb']:>8.1f} {_fmt(row['max_rel_diff'], '.1e'):>9} {_fmt(row.get('setup_s'), '.3f'):>7}")


def machine_description() -> dict:
    """The machine the numbers come from: CPU model, cores, Python, numpy and its BLAS."""
    try:
        blas = np.__config__.CONFIG["Build Dependencies"]["blas"]
        blas = f"{blas.get('name', '?')} {blas.get('version', '')}".strip()
    except (AttributeError, KeyError, TypeError):
        blas = "unknown"
    return {"cpu": _cpu(), "cores": os.cpu_count(), "machine": platform.machine(), "python": platform.python_version(),
            "numpy": np.__version__, "blas": blas}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", action="store_true", help="print the rows as a JSON list")
    parser.add_argument("--design", action="store_true", help="the design-study benchmark instead (benchmarks/design.py: "
                        "1,000 designs x 10,000 poses on Dask, the 1 -> 2 worker speed-up, the scheduler's overhead)")
    parser.add_argument("--quick", action="store_true", help="small sizes only (a smoke test)")
    parser.add_argument("--repeat", type=int, default=5, help="timed runs per row, interleaved; the best counts "
                        "(default 5; rows of 10^5 poses too)")
    parser.add_argument("--sample", type=int, default=200, help="poses solved by OpenSeesPy per row (default 200)")
    parser.add_argument("--no-opensees", action="store_true", help="skip the OpenSeesPy comparison")
    args, rest = parser.parse_known_args(argv)
    if args.design:  # the flags left over are the design benchmark's (benchmarks/design.py: --designs, --points)
        from .design import main as design_main

        print("machine: " + ", ".join(f"{k} {v}" for k, v in machine_description().items()), file=sys.stderr)
        return design_main(rest + ["--json"] * args.json)
    if rest:
        parser.error(f"unrecognized arguments: {' '.join(rest)}")
    params = RobotParameters()
    if args.quick:
        fem_sizes, elements, analytic_sizes = [1000], [1, 10], [10**4]
        args.sample = min(args.sample, 20)
    else:
        fem_sizes, elements, analytic_sizes = [10**3, 10**4, 10**5], [1, 10, 100, 1000], [10**4, 10**5, 10**6]
    with_opensees, skipped = not args.no_opensees, "--no-opensees"
    if with_opensees:
        from .opensees_model import OpenSeesUnavailable, import_opensees

        try:
            import_opensees()
        except OpenSeesUnavailable as exc:
            with_opensees, skipped = False, str(exc)
    machine = machine_description()
    print("machine: " + ", ".join(f"{k} {v}" for k, v in machine.items()), file=sys.stderr)
    if not with_opensees:
        print(f"OpenSees column skipped: {skipped}", file=sys.stderr)
    else:
        print(f"OpenSees: {OPENSEES_VARIANT}", file=sys.stderr)
    print(f"{'model':>9} {'poses':>8} {'el/bar':>6} {'seconds':>9} {'us/pose':>9} {'OpenSees us':>11} "
          f"{'ratio':>7} {'peak MB':>8} {'max diff':>9} {'setup s':>7}", file=sys.stderr)
    rows = fem_rows(params, fem_sizes, elements, args.repeat, args.sample, with_opensees)
    rows += space_benchmark(args.quick, args.repeat, args.sample, with_opensees)
    rows += hexapod_benchmark(args.quick, args.repeat, args.sample, with_opensees)
    rows += analytic_rows(params, analytic_sizes, args.repeat)
    rows += spatial_benchmark(args.quick, args.repeat)
    rows += lower_benchmark(args.quick, args.repeat)
    cli = cli_seconds(args.repeat)
    rows.append({"model": "cli", "poses": 1, "elements_per_bar": None, "seconds": cli, "us_per_pose": 1e6 * cli,
                 "opensees_us_per_pose": None, "ratio": None, "peak_mb": None, "max_rel_diff": None,
                 "opensees_variant": None, "fields": "python -m compare cases/case1.yaml, interpreter start included"})
    for row in rows:
        row["machine"] = machine
    if args.json:
        print(json_rows(rows))
    else:
        print(f"python -m compare cases/case1.yaml, end to end: {cli:.2f} s (best of {args.repeat})")
    return 0


EXTRA_KEYS = ("fields", "setup_s", "opensees_setup_s", "opensees_poses", "machine", "models", "elements_per_member",
              "us_per_model", "plane_us_per_model", "independent_dofs", "plane_independent_dofs", "us_per_dof",
              "plane_us_per_dof", "space_over_plane_per_dof", "opensees_us_per_model", "opensees_ratio",
              "max_condition", "before_us_per_pose", "speed_up")
"""Keys added to the rows since the first version (KEYS stay as they were, plus opensees_variant)."""


def space_benchmark(quick: bool, repeat: int, sample: int, with_opensees: bool) -> list[dict]:
    """The batched space rows (benchmarks.space): the tripod at 10^3 (and 10^4) models, 1, 10
    (and 100) elements per member, against the plane batch and OpenSeesPy 3D in one run."""
    from .space import HEADER, line, space_rows

    ops = None
    if with_opensees:
        from .opensees_model import import_opensees

        ops = import_opensees()
    print("space frames (benchmarks.space: the tripod; plane: its plane counterpart, same retained nodes):",
          file=sys.stderr)
    print(HEADER, file=sys.stderr)
    sizes, elements = ([1000], [1, 10]) if quick else ([10**3, 10**4], [1, 10, 100])
    rows = []
    for n_el in elements:
        for n in sizes:
            row = space_rows([n], [n_el], repeat, sample, ops)[0]
            row.update(poses=n, seconds=row["us_per_model"] * n * 1e-6, elements_per_bar=n_el)
            print(line(row), file=sys.stderr)
            rows.append(row)
    return rows


def spatial_benchmark(quick: bool, repeat: int) -> list[dict]:
    """The spatial analytic rows (benchmarks.spatial): analyze_spatial_machine on a 6-6
    Gough-Stewart platform at 10^4 (--quick) or 10^5 and 10^6 random poses, best of ``repeat``."""
    from .spatial import HEADER, line, spatial_rows

    print("spatial analytic model (benchmarks.spatial: a 6-6 Gough-Stewart platform, random poses):",
          file=sys.stderr)
    print(HEADER, file=sys.stderr)
    rows = []
    for n in ([10**4] if quick else [10**5, 10**6]):
        rows += spatial_rows([n], repeat)
        print(line(rows[-1]), file=sys.stderr)
    return rows


def lower_benchmark(quick: bool, repeat: int) -> list[dict]:
    """The FE of the machines of lower mobility on the shipped maps (benchmarks.lower_fem): the
    members' sections shared by the poses against made per pose, interleaved in one run."""
    from .lower_fem import HEADER, MACHINES, line, lower_rows

    print("lower-mobility FE (benchmarks.lower_fem: the shipped maps, one frame per pose; before: sections made "
          "per pose):", file=sys.stderr)
    print(HEADER, file=sys.stderr)
    rows = lower_rows(min(repeat, 3), MACHINES[:2] if quick else MACHINES)
    for row in rows:
        print(line(row), file=sys.stderr)
    return rows


def hexapod_benchmark(quick: bool, repeat: int, sample: int, with_opensees: bool) -> list[dict]:
    """The batched FE of the Gough-Stewart platform (benchmarks.hexapod: cases/machines/6ups-gough.yaml,
    random poses around its pose) at 1 and 10 elements per bar, 10^3 (--quick) or 10^3 and 10^4
    poses, against the tuned OpenSeesPy 3D model of the same frame, in one run."""
    from .hexapod import HEADER, hexapod_rows, line

    ops = None
    if with_opensees:
        from .opensees_model import import_opensees

        ops = import_opensees()
    print("hexapod FE (benchmarks.hexapod: the Gough-Stewart case, per pose C, K, deflection, leg and drive "
          "forces, energies, reactions; OpenSees: the seven load cases):", file=sys.stderr)
    print(HEADER, file=sys.stderr)
    rows = []
    for n_el in (1, 10):
        for n in ([1000] if quick else [10**3, 10**4]):
            rows += hexapod_rows([n], [n_el], repeat, sample, ops)
            print(line(rows[-1]), file=sys.stderr)
    return rows


def json_rows(rows) -> str:
    """``--json``: every row with every key of KEYS and EXTRA_KEYS, null where a row has no value
    (every OpenSees field of a run without OpenSeesPy)."""
    return json.dumps([{k: r.get(k) for k in KEYS + EXTRA_KEYS} for r in rows], indent=1)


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
