"""The co-rotational solve against OpenSeesPy's, an independent code, on random plane frames at
large displacements (skipped where the openseespy wheel is not installed or cannot load: it is
the ``crosscheck`` extra, not a test need).

OpenSees builds each frame from ``elasticBeamColumn`` elements on a ``geomTransf Corotational``
transformation (its CorotCrdTransf2d: the linear basic element in the frame of the chord, the
formulation of Crisfield 1991 sec. 7.3) and solves it by Newton with ``LoadControl`` steps --
the same model as ``solve_nonlinear(local="linear")``; the two agree to the solvers' tolerance.
"""
from __future__ import annotations

import numpy as np
import pytest

from fem import FrameModel, Section

try:
    import openseespy.opensees as ops
except (ImportError, OSError) as exc:  # the wheel needs the system BLAS/LAPACK
    pytest.skip(f"openseespy unavailable ({str(exc)[:60]})", allow_module_level=True)
from benchmarks.opensees_model import quiet_exit

quiet_exit()  # OpenSees' exit line

E, A, I = 70e9, 6e-4, 8e-7


def random_frame(seed: int):
    """A portal frame of random span, heights and loads (fixed bases, 4 elements per member),
    loaded to a sway of 6-11 % of its height: nodes (n, 2), elements (m, 2), loads {node: f}."""
    rng = np.random.default_rng(seed)
    span, h1, h2 = rng.uniform(0.8, 1.6), rng.uniform(0.8, 1.4), rng.uniform(0.8, 1.4)
    corners = [(0.0, 0.0), (0.0, h1), (span, h2), (span, 0.0)]
    nodes, elements, chain = [corners[0]], [], [0]
    for p, q in zip(corners[:-1], corners[1:]):
        for k in range(1, 5):
            nodes.append(tuple(np.add(p, np.subtract(q, p) * k / 4)))
            elements.append((len(nodes) - 2, len(nodes) - 1))
    top_left, top_right = 4, 8
    stiffness = 3 * E * I / max(h1, h2) ** 3
    loads = {top_left: (rng.uniform(0.5, 1.0) * 1.2 * stiffness * h1, -rng.uniform(0.0, 0.5) * 0.05 * stiffness * h1, 0.0),
             top_right: (0.0, -rng.uniform(0.0, 0.5) * 0.05 * stiffness * h2, rng.uniform(-1, 1) * 0.02 * stiffness * h2**2)}
    return np.array(nodes), np.array(elements), loads, (0, len(nodes) - 1)


def build_ours(nodes, elements, loads, supports) -> FrameModel:
    m = FrameModel()
    for y, z in nodes:
        m.add_node(float(y), float(z))
    section = Section(E=E, A=A, I=I)
    for i, j in elements:
        m.add_beam(int(i), int(j), section)
    for s in supports:
        m.fix(s)
    for node, f in loads.items():
        m.add_load(node, *f)
    return m


def solve_opensees(nodes, elements, loads, supports, steps):
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for k, (x, y) in enumerate(nodes):
        ops.node(k + 1, float(x), float(y))
    for s in supports:
        ops.fix(s + 1, 1, 1, 1)
    ops.geomTransf("Corotational", 1)
    for e, (i, j) in enumerate(elements):
        ops.element("elasticBeamColumn", e + 1, int(i) + 1, int(j) + 1, A, E, I, 1)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    for node, f in loads.items():
        ops.load(node + 1, *map(float, f))
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", 1e-14, 100, 0)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 1.0 / steps)
    ops.analysis("Static")
    assert ops.analyze(steps) == 0
    u = np.array([ops.nodeDisp(k + 1) for k in range(len(nodes))])
    ops.wipe()
    return u


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_portal_frames_equal_opensees_corotational(seed):
    """Sway of 6-11 % of the height: our co-rotational solution (linear local element) equals
    OpenSees' Corotational one to 1e-8 of the largest displacement, rotations included
    (measured 1e-15); the linear solve is off by 4-8 % (asserted > 1 %), so the check has teeth."""
    nodes, elements, loads, supports = random_frame(seed)
    m = build_ours(nodes, elements, loads, supports)
    ours = m.solve_nonlinear(steps=4, tol=1e-12, local="linear").u
    theirs = solve_opensees(nodes, elements, loads, supports, steps=20)
    scale = np.abs(ours[:, :2]).max()
    assert np.abs(ours[:, :2] - theirs[:, :2]).max() <= 1e-8 * scale
    assert np.abs(ours[:, 2] - theirs[:, 2]).max() <= 1e-8 * np.abs(ours[:, 2]).max()
    assert np.abs(m.solve().u[0][:, :2] - ours[:, :2]).max() > 1e-2 * scale
