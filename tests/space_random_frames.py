"""Random space frames shared by the cross-checks against other codes (Frame3DD, PyNite,
CalculiX): plain arrays each code builds its own model from, and our model of them."""
from __future__ import annotations

import numpy as np

from fem import SpaceFrameModel, SpaceSection


def short(x, bits: int = 8):
    """``x`` rounded to a ``bits``-bit mantissa: exact in single precision, and so are the
    products of two such numbers (Frame3DD multiplies its section properties in single precision)."""
    m, e = np.frexp(np.asarray(x, dtype=float))
    return np.ldexp(np.round(m * 2.0**bits) / 2.0**bits, e)


def random_frame(rng, modal: bool = False):
    """(nodes (n, 3), element ends [(i, j)], section properties per element, loads (n, 6)): a
    tree of 3..6 beams in random directions from node 0 (to be clamped), plus one vertical beam;
    every number with an 8-bit mantissa (:func:`short`).  ``modal``: J = Iy + Iz (the codes that
    take the torsional inertia as rho J mean by it our rho (Iy + Iz))."""
    n = int(rng.integers(4, 8))
    X = [np.zeros(3)]
    ends = []
    for k in range(1, n):
        X.append(short(rng.uniform(-1.5, 1.5, 3)))
        ends.append((int(rng.integers(0, k)), k))
    base = int(rng.integers(1, n))
    X.append(X[base] + [0.0, 0.0, short(rng.choice([-1, 1]) * rng.uniform(0.5, 1.5))])
    ends.append((base, n))
    props = []
    for _ in ends:
        p = {key: float(short(rng.uniform(1, 4) * scale)) for key, scale in
             (("E", 1e11), ("G", 4e10), ("A", 1e-3), ("Iy", 1e-6), ("Iz", 1e-6), ("J", 1e-6), ("rho", 2e3))}
        if modal:
            p["J"] = p["Iy"] + p["Iz"]
        p["Asy"], p["Asz"] = (float(v) for v in short(rng.uniform(0.5, 1.0, 2) * p["A"]))
        props.append(p)
    F = short(rng.normal(size=(len(X), 6)) * [1e3, 1e3, 1e3, 1e2, 1e2, 1e2])
    return np.array(X), ends, props, F


def space_model(X, ends, props, F, vecxz, shear: bool) -> SpaceFrameModel:
    """Our model of a :func:`random_frame`: node 0 clamped, beam k with ``vecxz[k]``, shear
    areas only with ``shear``, the loads F on the nodes."""
    m = SpaceFrameModel()
    for p in X:
        m.add_node(*p)
    m.fix(0)
    keys = ("E", "G", "A", "Iy", "Iz", "J", "rho") + (("Asy", "Asz") if shear else ())
    for (i, j), p, v in zip(ends, props, vecxz):
        m.add_beam(i, j, SpaceSection(**{k: p[k] for k in keys}), vecxz=v)
    for k, f in enumerate(F):
        m.add_load(k, *f)
    return m


def scaled_gap(a, b) -> float:
    """max |a - b| relative to max |b|."""
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(b).max())
