"""The generic closed-form model of a spatial machine (analytic.spatial.model) at many poses.

The machine: a 6-6 Gough-Stewart platform (:func:`gough_stewart`) -- base points in pairs at
120 k +/- 10 deg on a circle of 0.5 m, platform points in pairs at 120 k + 60 -/+ 15 deg on a
circle of 0.3 m, each leg a tapered steel bar in series with a linear drive of 5e7 N/m.  The
poses: ``poses`` random ones (seed 0) about the home pose z = 0.6 m (x, y within +/- 0.05 m,
z within +/- 0.05 m, each angle within +/- 10 deg), a unit-ish wrench at P.  The row times
:func:`analytic.spatial.analyze_spatial_machine` (inverse kinematics, the force matrix A, its
condition number, the compliance C, the stiffness K, the leg forces, the displacement and the
energies of every part), best of ``repeat`` in wall and in CPU time, with the load average
(the machine is shared).
"""
from __future__ import annotations

import os
import time

import numpy as np

from analytic.geometry import LinearLaw
from analytic.parts import Drive
from analytic.spatial import SpaceBar, SpatialLeg, SpatialMachine, Universal, analyze_spatial_machine
from analytic.spatial.description import default_universal_axis


WRENCH = (120.0, -80.0, 300.0, 15.0, -10.0, 5.0)
"""(fx, fy, fz, mx, my, mz) at P, N and N m."""
HOME_Z = 0.6


def gough_stewart() -> SpatialMachine:
    """The 6-6 Gough-Stewart platform of the benchmark (example values, see the module docstring)."""
    legs, platform = [], {"P": (0.0, 0.0, 0.0)}
    bar = SpaceBar(E=210e9, G=81e9, area=LinearLaw(4e-4, 3e-4))
    for k in range(6):
        pair, side = divmod(k, 2)
        sign = -1.0 if side == 0 else 1.0
        b = np.radians(120.0 * pair + sign * 10.0)
        p = np.radians(120.0 * pair + sign * 45.0)  # 120 k -/+ 60 +/- 15: the neighbouring pair's point
        base = (0.5 * np.cos(b), 0.5 * np.sin(b), 0.0)
        name = f"A{k}"
        platform[name] = (0.3 * np.cos(p), 0.3 * np.sin(p), 0.0)
        legs.append(SpatialLeg("UPS", name, base, Universal(default_universal_axis("UPS", base)),
                               drive=Drive("linear", 5e7), bar=bar))
    return SpatialMachine(tuple(legs), platform, name="benchmark 6-6 Gough-Stewart").check()


def random_poses(n: int, seed: int = 0) -> np.ndarray:
    """(n, 6) poses about the home pose (see the module docstring), m and rad."""
    rng = np.random.default_rng(seed)
    out = np.empty((n, 6))
    out[:, :2] = rng.uniform(-0.05, 0.05, (n, 2))
    out[:, 2] = HOME_Z + rng.uniform(-0.05, 0.05, n)
    out[:, 3:] = np.radians(rng.uniform(-10.0, 10.0, (n, 3)))
    return out


HEADER = f"{'model':>9} {'poses':>8} {'seconds':>9} {'us/pose':>9} {'cpu s':>9} {'load':>5} {'max cond':>9}"


def _best(job, repeat: int) -> tuple[float, float, object]:
    """(the shortest wall time and the shortest CPU time of the process over ``repeat`` calls of
    ``job``, s; the last call's result): on a shared machine the CPU time is the less disturbed."""
    wall = cpu = np.inf
    out = None
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        out = job()
        wall, cpu = min(wall, time.perf_counter() - start), min(cpu, time.process_time() - start_cpu)
    return wall, cpu, out


def spatial_rows(sizes, repeat: int) -> list[dict]:
    """One row per number of poses: the best wall time of analyze_spatial_machine (s), the best
    CPU time (``cpu_seconds``) and the machine's 1-minute load average when it ran."""
    machine = gough_stewart()
    rows = []
    for n in sizes:
        poses = random_poses(n)
        seconds, cpu, result = _best(lambda: analyze_spatial_machine(machine, poses, WRENCH), repeat)
        rows.append({"model": "analytic", "poses": n, "elements_per_bar": None, "seconds": seconds,
                     "us_per_pose": 1e6 * seconds / n, "opensees_us_per_pose": None, "ratio": None,
                     "peak_mb": None, "max_rel_diff": None, "opensees_variant": None,
                     "fields": "6-UPS: A, cond(A), C, K, F, dX, energies",
                     "max_condition": float(np.max(result.condition)), "cpu_seconds": cpu,
                     "load_average": os.getloadavg()[0] if hasattr(os, "getloadavg") else None})
    return rows


def line(row) -> str:
    load = "-" if row.get("load_average") is None else f"{row['load_average']:.1f}"
    return (f"{'an 6-UPS':>9} {row['poses']:>8} {row['seconds']:>9.4f} {row['us_per_pose']:>9.3f} "
            f"{row.get('cpu_seconds', float('nan')):>9.4f} {load:>5} {row['max_condition']:>9.3g}")
