"""Random planar machines for the tests: three legs of given types, assembled at a home pose
(the platform at the origin, phi = 0), with random geometry, sections and drives."""
from __future__ import annotations

import numpy as np

from analytic.geometry import LinearLaw
from analytic.planar import Bar, Crank, Drive, Leg, PlanarMachine


def _unit(angle: float) -> tuple[float, float]:
    return (float(np.cos(angle)), float(np.sin(angle)))


def random_machine(types: tuple[str, str, str], rng: np.random.Generator, rigid_links: bool = False,
                   cranks: bool = True) -> tuple[PlanarMachine, str]:
    """A machine and the branch it is assembled in at the home pose.

    ``rigid_links``: only the drives are compliant (no bars, no cranks) -- the case where
    K = J^T diag(k) J holds (J = dq/dx of the actuated joints).
    """
    platform = {"P": (0.0, 0.0)}
    legs, branch = [], ""
    for k, kind in enumerate(types):
        angle = 2 * np.pi * k / 3 + rng.uniform(-0.3, 0.3)
        name = f"A{k + 1}"
        r = rng.uniform(0.08, 0.15)
        platform[name] = (r * np.cos(angle + 0.4), r * np.sin(angle + 0.4))
        A = np.array(platform[name])
        out = np.array(_unit(angle))           # away from the platform
        E, area = rng.uniform(1.5e11, 2.2e11), LinearLaw(*rng.uniform(2e-4, 6e-4, 2))
        inertia = LinearLaw(*rng.uniform(1e-9, 6e-9, 2))
        bar = None if rigid_links else Bar(E, area, inertia if rng.random() < 0.5 else None, int(rng.integers(1, 3)))
        if kind == "RPR":
            B = A + rng.uniform(0.4, 0.6) * out
            legs.append(Leg("RPR", name, base=tuple(B), drive=Drive("linear", rng.uniform(1e6, 5e6))))
        elif kind == "PRR":
            d = np.array(_unit(angle + np.pi / 2 + rng.uniform(-0.5, 0.5)))  # a rail across the leg
            offset = rng.uniform(-0.05, 0.05, 2)
            R = A + rng.uniform(0.3, 0.5) * np.array(_unit(angle + rng.uniform(-0.6, 0.6)))
            G = R - offset - rng.uniform(-0.2, 0.2) * d
            length = float(np.hypot(*(A - R)))
            w = A - G - offset
            q0 = float((R - G - offset) @ d)  # the slider at home (R - G - offset is along d)
            sign = "+" if q0 >= w @ d else "-"
            branch += sign
            legs.append(Leg("PRR", name, base=tuple(G), rail=tuple(d), offset=tuple(offset), bar_length=length,
                            drive=Drive("linear", rng.uniform(1e6, 5e6)), bar=bar))
        elif kind == "RRR":
            B = A + rng.uniform(0.45, 0.6) * out
            l1 = rng.uniform(0.2, 0.3)
            theta = angle + np.pi + rng.choice([-1, 1]) * rng.uniform(0.7, 1.3)  # crank back towards the platform
            elbow = B + l1 * np.array(_unit(theta))
            l2 = float(np.hypot(*(A - elbow)))
            e = (A - B) / np.hypot(*(A - B))
            sign = "+" if (elbow - B) @ np.array([-e[1], e[0]]) >= 0 else "-"
            branch += sign
            crank = None if rigid_links or not cranks else Crank(E, LinearLaw(*rng.uniform(4e-4, 8e-4, 2)),
                                                                 LinearLaw(*rng.uniform(2e-9, 8e-9, 2)))
            legs.append(Leg("RRR", name, base=tuple(B), crank_length=l1, bar_length=l2,
                            drive=Drive("rotary", rng.uniform(2e4, 8e4)), bar=bar, crank=crank))
        else:  # PPR
            d1 = np.array(_unit(angle + np.pi / 2 + rng.uniform(-0.4, 0.4)))
            d2 = np.array(_unit(angle + rng.uniform(-0.4, 0.4)))
            G = A + rng.uniform(0.2, 0.4) * out
            legs.append(Leg("PPR", name, base=tuple(G), rail=tuple(d1), slide=tuple(d2),
                            drive=Drive("linear", rng.uniform(1e6, 5e6))))
    return PlanarMachine(tuple(legs), platform, {}, "-".join(types)).check(), branch


def random_poses(machine: PlanarMachine, branch: str, n: int, rng: np.random.Generator, max_condition: float = 1e4):
    """n poses near home that every leg reaches with cond(A) below ``max_condition``."""
    from analytic.planar import solve_legs
    from analytic.planar.model import force_matrix

    from analytic.statics import condition_numbers

    out = []
    while sum(len(o) for o in out) < n:
        poses = np.column_stack([rng.uniform(-0.03, 0.03, 4 * n), rng.uniform(-0.03, 0.03, 4 * n),
                                 rng.uniform(-0.08, 0.08, 4 * n)])
        config = solve_legs(machine, poses, branch, strict=False)
        ok = config.reachable.copy()
        if np.any(ok):
            cond = condition_numbers(force_matrix(config.take(ok)))
            keep = np.flatnonzero(ok)[cond < max_condition]
            out.append(poses[keep])
    return np.concatenate(out)[:n]
