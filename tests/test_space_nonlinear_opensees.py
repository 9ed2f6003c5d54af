"""The space co-rotational solve against OpenSeesPy 3D's, an independent code, on random space
frames at large displacements (skipped where openseespy is absent or cannot load: it is the
``crosscheck`` extra, its wheel needs the system's libblas3 and liblapack3).

OpenSees builds each frame from ``elasticBeamColumn`` elements on a ``geomTransf Corotational``
transformation (its CorotCrdTransf3d, after de Souza 2000: the linear basic element in a frame
that follows the chord and the mean of the end triads) and solves it by Newton with
``LoadControl`` steps -- the model of ``solve_nonlinear(local="linear")`` up to the choice of
the co-rotated frame's twist (Battini & Pacoste's mean of the end y axes here, a mean rotation
there), which differs at second order in the elements' own deformation: the two agree as the
mesh is refined.
"""
from __future__ import annotations

import numpy as np
import pytest

try:
    import openseespy.opensees as ops
except (ImportError, OSError, RuntimeError) as exc:  # absent, or its wheel without the system BLAS/LAPACK
    pytest.skip(f"openseespy unavailable ({str(exc)[:60]})", allow_module_level=True)

from fem import SpaceFrameModel, SpaceSection  # noqa: E402

PROPS = dict(E=70e9, G=27e9, A=6e-4, Iy=8e-7, Iz=5e-7, J=9e-7)


def random_frame(seed: int, n: int):
    """A space portal of random size: four columns (fixed bases) and a closed ring of four top
    beams, each member ``n`` elements with a random vecxz, loaded at the top corners by random
    forces and moments that sway it by 5-15 % of its height: (nodes, elements, vecxz, loads, supports)."""
    rng = np.random.default_rng(seed)
    a, b, h = rng.uniform(0.8, 1.5), rng.uniform(0.8, 1.5), rng.uniform(0.8, 1.4)
    corners = [np.array(p) for p in ((0, 0), (a, 0), (a, b), (0, b))]
    nodes, elements, vecxz, supports, tops = [], [], [], [], []
    for c in corners:
        supports.append(len(nodes))
        nodes.append(np.r_[c, 0.0])
    for c in corners:
        tops.append(len(nodes))
        nodes.append(np.r_[c, h])

    def member(i, j):
        v = rng.normal(size=3)
        chain = [i] + [len(nodes) + k for k in range(n - 1)] + [j]
        for k in range(1, n):
            nodes.append(nodes[i] + (nodes[j] - nodes[i]) * k / n)
        for p, q in zip(chain[:-1], chain[1:]):
            elements.append((p, q))
            vecxz.append(v)

    for s, t in zip(supports, tops):
        member(s, t)
    for k in range(4):
        member(tops[k], tops[(k + 1) % 4])
    stiffness = 4 * 3 * PROPS["E"] * PROPS["Iz"] / h**3
    loads = {t: np.r_[rng.uniform(0.2, 0.5, 2) * 0.1 * stiffness * h, -rng.uniform(0, 0.02) * stiffness * h,
                      rng.uniform(-1, 1, 3) * 0.01 * stiffness * h**2] for t in tops}
    return np.array(nodes), elements, vecxz, loads, supports


def solve_ours(nodes, elements, vecxz, loads, supports):
    m = SpaceFrameModel()
    for p in nodes:
        m.add_node(*map(float, p))
    s = SpaceSection(**PROPS)
    for (i, j), v in zip(elements, vecxz):
        m.add_beam(int(i), int(j), s, vecxz=v)
    for k in supports:
        m.fix(k)
    for node, f in loads.items():
        m.add_load(node, *map(float, f))
    return m.solve_nonlinear(steps=4, tol=1e-12, local="linear"), m


def solve_opensees(nodes, elements, vecxz, loads, supports, steps=20):
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for k, p in enumerate(nodes):
        ops.node(k + 1, *map(float, p))
    for k in supports:
        ops.fix(k + 1, 1, 1, 1, 1, 1, 1)
    for e, ((i, j), v) in enumerate(zip(elements, vecxz)):
        ops.geomTransf("Corotational", e + 1, *map(float, v))
        ops.element("elasticBeamColumn", e + 1, int(i) + 1, int(j) + 1, PROPS["A"], PROPS["E"], PROPS["G"],
                    PROPS["J"], PROPS["Iy"], PROPS["Iz"], e + 1)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    for node, f in loads.items():
        ops.load(node + 1, *map(float, f))
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", 1e-12, 100, 0)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 1.0 / steps)
    ops.analysis("Static")
    assert ops.analyze(steps) == 0
    u = np.array([ops.nodeDisp(k + 1) for k in range(len(nodes))])
    ops.wipe()
    return u


@pytest.mark.parametrize("seed", [1, 2])
def test_random_space_portals_equal_opensees_corotational(seed):
    """Sway of 5-15 % of the height: our translations equal OpenSees' Corotational ones to 5e-4
    of the largest at 4 elements per member (measured 1.2e-4, 2.5e-4), and the gap shrinks as
    h^2 with the mesh (8 elements: by 3.7x; asserted > 3x -- the two co-rotated frames differ at
    second order in the element's deformation); the linear solve is off by > 1 %, so the check
    has teeth."""
    gaps = []
    for n in (4, 8):
        nodes, elements, vecxz, loads, supports = random_frame(seed, n)
        ours, m = solve_ours(nodes, elements, vecxz, loads, supports)
        theirs = solve_opensees(nodes, elements, vecxz, loads, supports)
        scale = np.abs(ours.u[:, :3]).max()
        gaps.append(np.abs(ours.u[:, :3] - theirs[:, :3]).max() / scale)
        if n == 4:
            assert np.abs(m.solve().u[0][:, :3] - ours.u[:, :3]).max() > 1e-2 * scale
    assert gaps[0] <= 5e-4 and gaps[1] < gaps[0] / 3.0
