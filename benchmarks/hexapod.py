"""Batched FE of a Gough-Stewart platform (cases/machines/6ups-gough.yaml) against a tuned
OpenSeesPy 3D model of the same frame, per pose.

Ours: :class:`compare.models.spatial_fem.SpatialFemTemplate` (what ``SpatialMachineModel.fem_batch``
runs) -- the FE model generated from the description (compare/models/spatial_frame.py) planned
once, solved for every pose by fem.space.batch: the six unit wrenches and the case's wrench, C,
K, the leg forces, drive forces, energies and reactions.  OpenSees: the same frame
(``elasticBeamColumn`` legs of ``elements`` elements whose first element also carries the drive (its
compliance l_d / (E A_d) = 1/k + l_d / (E A)),
``equalDOF`` 1-3 at the base, the leg's last element released in bending at the platform
(``-releasey 2 -releasez 2``) and ``rigidLink beam`` for the platform -- the leg's spin held by
its torsion to the platform instead of by the universal joint, which moves nothing of the
platform: the leg is a two-force member, and OpenSees' Transformation handler takes no chain of
constraints) built once; per pose every node moved, the elements and
rigid links made again (a 3D element keeps the axes and length it was made with), one
factorization for the seven load cases.  ``max_rel_diff``: the largest difference of its C
from ours over the largest entry.
"""
from __future__ import annotations

import numpy as np

from .opensees_model import linear_static_analysis
from .timing import best_time

CASE = "cases/machines/6ups-gough.yaml"


def gough_case(elements: int):
    """The shipped Gough-Stewart case with ``elements`` FE elements per bar."""
    import dataclasses

    from compare.casefiles.bundled import resolve
    from compare import load_case

    case = load_case(resolve(CASE) if not CASE.startswith("/") else CASE)
    return dataclasses.replace(case, fem=dataclasses.replace(case.fem, elements_per_bar=elements))


def gough_poses(n: int, seed: int = 0) -> np.ndarray:
    """(n, 6) random poses around the case's: +-5 cm in x, y, z, +-5 deg about each axis."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-0.05, 0.05, (n, 2)), 0.6 + rng.uniform(-0.05, 0.05, n),
                            np.radians(rng.uniform(-5.0, 5.0, (n, 3)))])


class TunedOpenSeesHexapod:
    """A 6-UPS of a description (drives, uniform bars) in OpenSees, built once, moved per pose."""

    DRIVE = 0.05
    """The drive element's length (m): the first l_d of the leg, whose area gives it the drive's
    and that piece of bar's compliance in series."""

    def __init__(self, ops, machine, elements: int):
        self.ops, self.machine, self.elements = ops, machine, elements
        self.legs = []
        for leg in machine.legs:
            bar = leg.bar
            Iy, Iz, J = (law.start for law in bar.inertias())
            G = bar.G if bar.G is not None else bar.E / 2.6
            count = bar.count
            self.legs.append({"k": leg.drive.stiffness, "E": bar.E, "G": G, "A": count * bar.area.start,
                              "Iy": count * Iy, "Iz": count * Iz, "J": count * J})

    def _nodes(self, config, index: int) -> np.ndarray:
        """Node coordinates: per leg ground, base, drive end, the bar's nodes to the platform
        point (the last on the platform); then P."""
        pts = config.points
        out = []
        for k, leg in enumerate(self.machine.legs):
            B, A = pts[f"leg{k}.joint"][index].astype(float), pts[leg.platform_point][index].astype(float)
            u = (A - B) / np.linalg.norm(A - B)
            D = B + self.DRIVE * u
            out += [B, B, *(D + (A - D) * t for t in np.linspace(0.0, 1.0, self.elements + 1))]
        out.append(pts["P"][index].astype(float))
        return np.array(out)

    def build(self, config) -> None:
        ops = self.ops
        ops.wipe()
        ops.model("basic", "-ndm", 3, "-ndf", 6)
        X = self._nodes(config, 0)
        for n, xyz in enumerate(X):
            ops.node(n + 1, *xyz.tolist())
        per_leg = self.elements + 3
        self.P = len(X)
        self.elements_made, self.links, self.transforms = [], [], []
        tag = 1
        for k, s in enumerate(self.legs):
            first = k * per_leg + 1                         # ground, base, drive end, bar nodes..., platform node
            ground, base, plat = first, first + 1, first + per_leg - 1
            ops.fix(ground, 1, 1, 1, 1, 1, 1)
            ops.equalDOF(ground, base, 1, 2, 3)             # the base joint
            self.links.append((self.P, plat))
            chain = list(range(base, plat + 1))
            for e, (i, j) in enumerate(zip(chain[:-1], chain[1:])):
                # the drive element carries the drive and the bar's first l_d: l_d / (E A_d) = 1/k + l_d / (E A)
                A = self.DRIVE / (s["E"] * (1.0 / s["k"] + self.DRIVE / (s["E"] * s["A"]))) if e == 0 else s["A"]
                release = ("-releasey", 2, "-releasez", 2) if j == plat else ()   # the spherical joint's bending
                self.elements_made.append((tag, i, j, A, s["E"], s["G"], s["J"], s["Iy"], s["Iz"], k, release))
                tag += 1
        for k in range(6):  # a vecxz per leg, off its axis at every pose the benchmark draws
            B, A = X[k * per_leg + 1], X[k * per_leg + per_leg - 1]
            u = (A - B) / np.linalg.norm(A - B)
            v = np.array([0.0, 0.0, 1.0]) if abs(u[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
            ops.geomTransf("Linear", k + 1, *v.tolist())
        self._make(X)
        linear_static_analysis(ops)

    def _make(self, X) -> None:
        ops = self.ops
        for tag, i, j, A, E, G, J, Iy, Iz, k, release in self.elements_made:
            ops.element("elasticBeamColumn", tag, i, j, A, E, G, J, Iy, Iz, k + 1, *release)
        for master, slave in self.links:
            ops.rigidLink("beam", master, slave)

    def compliance(self, config, index: int) -> np.ndarray:
        """(6, 6) C at pose ``index`` of ``config``: the seven load cases, one factorization."""
        ops = self.ops
        X = self._nodes(config, index)
        ops.reset()
        for n, xyz in enumerate(X):
            for d in range(3):
                ops.setNodeCoord(n + 1, d + 1, float(xyz[d]))
        for tag, *_ in self.elements_made:
            ops.remove("element", tag)
        for _, slave in self.links:
            ops.remove("mp", slave)
        self._make(X)
        ops.updateElementDomain()
        ops.algorithm("Linear", "-factorOnce")
        ops.analysis("Static")
        C = np.empty((6, 6))
        loads = list(np.eye(6)) + [np.ones(6)]
        for case, load in enumerate(loads):
            ops.pattern("Plain", case + 1, 1)
            ops.load(self.P, *load.tolist())
            ops.reset()
            if ops.analyze(1) != 0:
                raise RuntimeError("OpenSees analysis failed")
            if case < 6:
                C[:, case] = ops.nodeDisp(self.P)
            ops.remove("loadPattern", case + 1)
        return C


OPENSEES_VARIANT = ("tuned 3D: built once; per pose setNodeCoord of every node, the elements and rigid links made "
                    "again, updateElementDomain, algorithm Linear -factorOnce for the seven load cases")


def hexapod_rows(sizes, elements, repeat: int, sample: int, ops=None) -> list[dict]:
    """One row per (elements per bar, poses): our batched FE per pose, OpenSees per pose.

    Both models are built once outside the timing (``setup_s``: our
    :class:`~compare.models.spatial_fem.SpatialFemTemplate` -- the frame, its plan and generated
    code; ``opensees_setup_s``: its domain) and then timed on the same poses, interleaved, best
    of ``repeat`` each: ours the whole analysis of every pose (C, K, the wrench's deflection, leg
    forces, drive forces, energies, reactions), OpenSees the seven load cases of the first
    ``sample`` poses (``opensees_poses``)."""
    import time

    from analytic.spatial import solve_spatial_legs
    from compare import machine_of
    from compare.models.spatial_fem import SpatialFemTemplate

    rows = []
    for n_el in elements:
        case = gough_case(n_el)
        machine = machine_of(case).machine
        for n in sizes:
            config = solve_spatial_legs(machine, gough_poses(n), case.branch)
            setup, template = best_time(lambda: SpatialFemTemplate.build(machine, config, case.fem), 1)
            row = {"model": "hexapod fem", "poses": n, "elements_per_bar": n_el, "seconds": np.inf, "us_per_pose": None,
                   "opensees_us_per_pose": None, "ratio": None, "peak_mb": None, "max_rel_diff": None,
                   "opensees_variant": None, "setup_s": setup, "opensees_setup_s": None, "opensees_poses": None}
            tuned, m, opensees_best, C_os = None, min(n, sample), np.inf, None
            if ops is not None and m > 0:
                start = time.perf_counter()
                tuned = TunedOpenSeesHexapod(ops, machine, n_el)
                tuned.build(config)
                row.update(opensees_setup_s=time.perf_counter() - start, opensees_poses=m,
                           opensees_variant=OPENSEES_VARIANT)
            for _ in range(repeat):  # interleaved: ours, then OpenSees, best of each
                seconds, fem = best_time(lambda: template.analyze(config, case.wrench), 1)
                row["seconds"] = min(row["seconds"], seconds)
                if tuned is not None:
                    seconds, C_os = best_time(lambda: np.array([tuned.compliance(config, k) for k in range(m)]), 1)
                    opensees_best = min(opensees_best, seconds)
            row["us_per_pose"] = 1e6 * row["seconds"] / n
            if tuned is not None:
                row["opensees_us_per_pose"] = 1e6 * opensees_best / m
                row["ratio"] = row["opensees_us_per_pose"] / row["us_per_pose"]
                ours = fem.compliance[:m]
                scale = np.abs(ours).max(axis=(1, 2))
                row["max_rel_diff"] = float(np.max(np.abs(C_os - ours).max(axis=(1, 2)) / scale))
            rows.append(row)
    return rows


HEADER = (f"{'':>11} {'poses':>8} {'el/bar':>6} {'seconds':>9} {'us/pose':>9} {'OpenSees us':>11} {'ratio':>7} "
          f"{'max diff':>9} {'setup s':>7}")


def line(row: dict) -> str:
    fmt = lambda v, s: "-" if v is None else format(v, s)  # noqa: E731
    return (f"{row['model']:>11} {row['poses']:>8} {row['elements_per_bar']:>6} {row['seconds']:>9.4f} "
            f"{row['us_per_pose']:>9.2f} {fmt(row['opensees_us_per_pose'], '.1f'):>11} {fmt(row['ratio'], '.0f'):>7} "
            f"{fmt(row['max_rel_diff'], '.1e'):>9} {row['setup_s']:>7.3f}")
