"""Batched space frames (fem.space.batch) against the plane batch (fem.batch) and OpenSeesPy 3D.

The frame: a tripod -- three legs clamped at their feet (members of ``elements`` elements), a
cross member, a bent bar of two beams, a platform node rigidly linked to the first leg's top,
joined by two beams (arms) to the second through a ball joint and to the third through a
universal joint, springs and a
bushing -- at ``models`` random geometries of one topology (every node moved).  Its plane
counterpart (:func:`plane_frame`) has the same retained nodes (10) with revolute joints; the
plane and the space rows are timed in one run, interleaved, best of ``repeat``:
``us_per_model`` the batched solve (assembly, constraint reduction, factorization, verdict, two
load cases), ``us_per_dof`` that over the retained DOFs (3 or 6 per node).  OpenSeesPy 3D (the
same frame, ``elasticBeamColumn`` with vecxz, ``rigidLink beam``, ``equalDOF``, ``zeroLength``)
is built once and per model only moved (``setNodeCoord``; the rigid links and the beam elements
made again: a 3D elasticBeamColumn keeps the axes and length it was made with), one
factorization for the two load cases; ``max_rel_diff`` its largest difference from ours.
"""
from __future__ import annotations

import numpy as np

from fem import FrameModel, Section, SpaceFrameModel, SpaceSection
from fem.batch import plan_batch as plane_plan, solve_batch as plane_solve
from fem.space.batch import plan_batch, solve_batch

from .timing import best_time

STEEL = dict(E=210e9, G=81e9)
LEG = dict(A=4e-4, Iy=2e-8, Iz=3e-8, J=4e-8)
K_SPRING = 3e5


def random_points(n: int, seed: int = 0) -> list[dict]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        jitter = lambda s: rng.uniform(-s, s, 3)  # noqa: E731
        base = [np.array([np.cos(a), np.sin(a), 0.0]) + jitter(0.1) for a in (0.0, 2.1, 4.2)]
        p = {f"b{k}": base[k] for k in range(3)}
        p.update({f"t{k}": 0.4 * base[k] + np.array([0, 0, 1.0]) + jitter(0.1) for k in range(3)})
        p["c"] = np.array([0.0, 0.0, 1.2]) + jitter(0.1)
        p["bend"] = 0.5 * (p["t1"] + p["t2"]) + np.array([0.0, 0.0, 0.3]) + jitter(0.05)
        out.append(p)
    return out


def space_frame(p: dict, elements: int) -> SpaceFrameModel:
    """The tripod; nodes 0-2 feet, 3-5 leg tops, 6 platform, 7 ball, 8 cross, 9 bend."""
    s = SpaceSection(**LEG, **STEEL)
    m = SpaceFrameModel()
    base = [m.add_node(*p[f"b{k}"]) for k in range(3)]
    top = [m.add_node(*p[f"t{k}"]) for k in range(3)]
    c, ball, cross, bend = m.add_node(*p["c"]), m.add_node(*p["t1"]), m.add_node(*p["t2"]), m.add_node(*p["bend"])
    for k in range(3):
        m.fix(base[k])
        m.add_member(base[k], top[k], s, n_elements=elements, vecxz=(1.0, 0.3, 0.0))
    m.add_member(top[0], top[1], s, n_elements=elements, vecxz=(0.0, 0.0, 1.0))
    m.add_beam(top[1], bend, s, vecxz=(0.0, 0.0, 1.0))
    m.add_beam(top[2], bend, s, vecxz=(0.0, 0.0, 1.0))
    m.rigid_link(c, top[0])
    m.add_beam(c, ball, s, vecxz=(0.0, 0.0, 1.0))   # platform arms (OpenSees' Transformation handler
    m.add_beam(c, cross, s, vecxz=(0.0, 0.0, 1.0))  # takes no chain of constraints: no rigid link here)
    m.spherical(ball, top[1])
    m.universal(cross, top[2], (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    m.add_spring(c, None, K_SPRING, direction=(0.0, 0.0, 1.0))
    m.add_bushing(top[2], None, np.diag([1e5, 2e5, 3e5, 1e2, 2e2, 3e2]))
    return m


def plane_frame(p: dict, elements: int) -> FrameModel:
    """The tripod's plane counterpart (its y-z projection), the same 10 retained nodes."""
    s = Section(E=STEEL["E"], A=LEG["A"], I=LEG["Iz"])
    yz = plane_frame_yz(p)
    m = FrameModel()
    base = [m.add_node(*yz[f"b{k}"]) for k in range(3)]
    top = [m.add_node(*yz[f"t{k}"]) for k in range(3)]
    c, ball, cross, bend = m.add_node(*yz["c"]), m.add_node(*yz["t1"]), m.add_node(*yz["t2"]), m.add_node(*yz["bend"])
    for k in range(3):
        m.fix(base[k])
        m.add_member(base[k], top[k], s, n_elements=elements)
    m.add_member(top[0], top[1], s, n_elements=elements)
    m.add_beam(top[1], bend, s)
    m.add_beam(top[2], bend, s)
    m.rigid_link(c, top[0])
    m.add_beam(c, ball, s)
    m.add_beam(c, cross, s)
    m.revolute(ball, top[1])
    m.revolute(cross, top[2])
    m.add_ground_spring(c, K_SPRING, direction=(0.0, 1.0))
    m.add_ground_spring(top[2], 1e5, direction=(1.0, 0.0))
    return m


def _loads(n_nodes: int, per_node: int) -> np.ndarray:
    F = np.zeros((2, n_nodes, per_node))
    F[0, 6, 0], F[1, 6, 1] = 1e3, 1e3
    return F


def space_rows(models_list, elements, repeat: int, sample: int, ops=None) -> list[dict]:
    """One row per (elements per member, number of models): space, plane and OpenSees per model."""
    rows = []
    for n_el in elements:
        for n in models_list:
            points = random_points(n)
            template = space_frame(points[0], n_el)
            plan = plan_batch(template, loaded_nodes=[6])
            X = np.array([[q[k] for k in ("b0", "b1", "b2", "t0", "t1", "t2", "c", "t1", "t2", "bend")]
                          for q in points])                                   # the retained nodes
            F = _loads(len(plan.retained), 6)
            p_template = plane_frame(points[0], n_el)
            p_plan = plane_plan(p_template, loaded_nodes=[6, 9])   # node 9 (bend) retained, as in space
            p_X = np.array([[plane_frame_yz(q)[k] for k in ("b0", "b1", "b2", "t0", "t1", "t2", "c", "t1", "t2", "bend")]
                            for q in points])
            p_F = _loads(len(p_plan.retained), 3)
            plane_solve(p_plan, p_X[:1], p_F)                                 # compile its kernels
            best = {"space": np.inf, "plane": np.inf}
            out = None
            for _ in range(repeat):   # interleaved
                t, out = best_time(lambda: solve_batch(plan, X, F, forces=False), 1)
                best["space"] = min(best["space"], t)
                t, _ = best_time(lambda: plane_solve(p_plan, p_X, p_F, forces=False), 1)
                best["plane"] = min(best["plane"], t)
            dof_s, dof_p = len(plan.masters), len(p_plan.masters)
            row = {"model": "space batch", "models": n, "elements_per_member": n_el,
                   "us_per_model": 1e6 * best["space"] / n, "plane_us_per_model": 1e6 * best["plane"] / n,
                   "independent_dofs": dof_s, "plane_independent_dofs": dof_p,
                   "us_per_dof": 1e6 * best["space"] / n / dof_s, "plane_us_per_dof": 1e6 * best["plane"] / n / dof_p,
                   "opensees_us_per_model": None, "opensees_ratio": None, "max_rel_diff": None}
            row["space_over_plane_per_dof"] = row["us_per_dof"] / row["plane_us_per_dof"]
            if ops is not None:
                from .opensees_space import TunedOpenSees3D

                m = min(n, sample)
                models = [space_frame(q, n_el) for q in points[:m]]
                tuned = TunedOpenSees3D(ops, models[0])
                coords = np.array([mm.nodes for mm in models])
                t_os, U = best_time(lambda: np.array([tuned.solve(coords[k], F) for k in range(m)]), repeat)
                ours = out.u[:m][:, :, :7]                                    # feet, tops, platform
                row["opensees_us_per_model"] = 1e6 * t_os / m
                row["opensees_ratio"] = row["opensees_us_per_model"] / row["us_per_model"]
                row["max_rel_diff"] = float(np.abs(U[:, :, :7] - ours).max() / np.abs(ours).max())
            rows.append(row)
    return rows


def plane_frame_yz(p: dict) -> dict:
    return {k: (float(v[1]) + 0.05 * i, float(v[2])) for i, (k, v) in enumerate(p.items())}


def line(row: dict) -> str:
    fmt = lambda v, s: "-" if v is None else format(v, s)  # noqa: E731
    return (f"{'space':>9} {row['models']:>8} {row['elements_per_member']:>6} {row['us_per_model']:>9.1f} "
            f"{row['plane_us_per_model']:>9.1f} {row['us_per_dof']:>8.2f} {row['plane_us_per_dof']:>8.2f} "
            f"{row['space_over_plane_per_dof']:>7.2f} {fmt(row['opensees_us_per_model'], '.1f'):>11} "
            f"{fmt(row['opensees_ratio'], '.0f'):>7} {fmt(row['max_rel_diff'], '.1e'):>9}")


HEADER = (f"{'':>9} {'models':>8} {'el/mb':>6} {'us/model':>9} {'plane us':>9} {'us/dof':>8} {'plane':>8} "
          f"{'sp/pl':>7} {'OpenSees us':>11} {'ratio':>7} {'max diff':>9}")
