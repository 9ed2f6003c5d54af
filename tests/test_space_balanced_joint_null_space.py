"""The balanced joint of the space mechanism check keeps the null space of every link.

Source: the null space of k d d^T is the plane normal to d (linear algebra); a node held by three
non-coplanar springs (its rotations fixed) is stable (the three directions span space), so the
single-model solver must solve it, not call it a mechanism.
"""
import numpy as np

from fem import SpaceFrameModel, SpaceSection
from fem.space.assembly import balanced_joint


def test_balanced_spring_along_a_global_plane_keeps_its_stiffness():
    """A spring along (1, 0, -0.5) (its K6 has zero rows for uy and the rotations): the balanced
    joint is d d^T / |d|^2 on the translations, rank 1, zero on the rotations."""
    d = np.array([1.0, 0.0, -0.5])
    K6 = np.zeros((6, 6))
    K6[:3, :3] = 1e6 * np.outer(d, d) / (d @ d)
    B = balanced_joint(K6, 0.7)
    assert np.allclose(B[:3, :3], np.outer(d, d) / (d @ d), atol=1e-14)
    assert np.allclose(B[3:], 0.0, atol=1e-14) and np.allclose(B[:, 3:], 0.0, atol=1e-14)


def test_node_on_three_springs_is_stable():
    """P held by three springs to fixed anchors (two of them along a global plane), P's
    rotations fixed, and apart a beam on soft bushings (its pivots ask for the mechanism check):
    solve() gives P the displacement u = K^-1 f, K = sum k d d^T."""
    m = SpaceFrameModel()
    P = m.add_node(0.0, 0.0, 0.5)
    K = np.zeros((3, 3))
    for a in (0.0, 2.1, 4.2):
        q = m.add_node(np.cos(a), np.sin(a), 0.0)
        m.fix(q)
        d = np.subtract(m.nodes[q], m.nodes[P])
        m.add_spring(P, q, 1e6, direction=d)
        K += 1e6 * np.outer(d, d) / (d @ d)
    m.fix(P, ["rx", "ry", "rz"])
    a, b = m.add_node(3.0, 0.0, 0.0), m.add_node(4.0, 0.0, 0.0)
    m.add_beam(a, b, SpaceSection(E=210e9, G=81e9, A=1e-3, Iy=1e-6, Iz=1e-6, J=2e-6))
    for node in (a, b):
        m.add_bushing(node, None, np.eye(6) * 1e-1)
    m.add_load(P, fx=1.0, fy=2.0, fz=3.0)
    u = m.solve().displacement(P)[:3]
    assert np.allclose(u, np.linalg.solve(K, [1.0, 2.0, 3.0]), rtol=1e-12, atol=0)
