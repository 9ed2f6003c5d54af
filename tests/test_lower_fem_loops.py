"""Loops of rigid parts closed exactly (compare.models.lower_frame_loops.close_loops) on small
frames with a hand answer: a node on three springs and rigid struts."""
from __future__ import annotations

import numpy as np
import pytest

from fem import SpaceFrameModel
from fem.errors import MechanismError, ModelError

from compare.models.lower_frame_loops import LOOP_NAME, close_loops

K = np.array([2e6, 5e6, 9e6])


def strut_frame(directions, spin_held: bool = True) -> tuple[SpaceFrameModel, int]:
    """P at the origin, rotations fixed, on springs k_x, k_y, k_z to the ground, and one rigid
    strut per direction d: a universal joint at its ground end (axes normal to d: it holds the
    strut's spin; two spherical joints with ``spin_held`` False), a rigid link to P's place, a
    spherical joint to P -- a loop of rigid parts whose last joint finds its slave taken."""
    m = SpaceFrameModel()
    P = m.add_node(0.0, 0.0, 0.0, "P")
    m.fix(P, ["rx", "ry", "rz"])
    for axis, k in zip(np.eye(3), K):
        m.add_spring(P, None, k, axis)
    for n, d in enumerate(directions):
        d = np.asarray(d, dtype=float) / np.linalg.norm(directions[n])
        g = m.add_node(*(0.7 * d), f"strut {n} ground")
        m.fix(g)
        root = m.add_node(*(0.7 * d), f"strut {n} root")
        a1 = np.cross(d, [0.3, 0.5, 0.8])
        a1 /= np.linalg.norm(a1)
        if spin_held:
            m.universal(g, root, a1, np.cross(d, a1))
        else:
            m.spherical(g, root)
        tip = m.add_node(0.0, 0.0, 0.0, f"strut {n} tip")
        m.rigid_link(root, tip)
        m.spherical(P, tip)
    return m, P


def hand_compliance(directions) -> np.ndarray:
    """(3, 3) C = T (T^T K T)^-1 T^T, T an orthonormal basis of the motions normal to every strut
    (a rigid strut between joints holds its own direction only)."""
    D = np.atleast_2d(np.asarray(directions, dtype=float))
    T = np.linalg.svd(D)[2][np.linalg.matrix_rank(D):].T
    return T @ np.linalg.solve(T.T @ np.diag(K) @ T, T.T)


def _solve(m: SpaceFrameModel, P: int) -> np.ndarray:
    F = np.zeros((m.n_dof, 3))
    F[6 * P:6 * P + 3] = np.eye(3)
    return m.solve(F).u[:, P, :3].T


@pytest.mark.parametrize("directions, rows", [([(1.0, 0.2, -0.3)], 3), ([(1.0, 0.2, -0.3), (-0.2, 1.0, 0.4)], 6),
                                              ([(1.0, 0.2, -0.3), (1.0, 0.2, -0.3)], 5)],
                         ids=["one strut", "two struts", "a redundant strut"])
def test_a_node_on_springs_and_rigid_struts_has_the_hand_compliance_and_strut_forces(directions, rows):
    """The loop closed -- one MPC per independent loop row: each strut's three fix its two
    rotations and P's motion along it, a redundant strut's only its own rotations -- the
    compliance is the springs' restricted to the motions the struts allow, to 1e-12; 0 along
    each strut."""
    m, P = strut_frame(directions)
    with pytest.raises(ModelError, match="constrained twice"):
        strut_frame(directions)[0].solve(np.zeros((m.n_dof, 1)))   # the loop as it stands
    closure = close_loops(m)
    assert closure.added == rows and m.constraints[-1].name == LOOP_NAME
    C, expected = _solve(m, P), hand_compliance(directions)
    np.testing.assert_allclose(C, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    for d in directions:
        assert abs(np.asarray(d) @ C @ np.asarray(d)) < 1e-14 * np.abs(expected).max()
    # the struts' forces at their ground ends balance the load with the springs' (-k u); a
    # redundant strut's share is statically indeterminate: None
    F = np.zeros((m.n_dof, 1))
    F[6 * P:6 * P + 3, 0] = (40.0, -70.0, 25.0)
    sol = m.solve(F)
    forces = closure.forces(m, sol.G, sol.multipliers)
    if rows == 5:
        assert forces is None
        return
    struts = forces[0].reshape(-1, 6)[[m.node_names.index(f"strut {n} ground") for n in range(len(directions))], :3]
    balance = F[6 * P:6 * P + 3, 0] - K * sol.u[0, P, :3] + struts.sum(axis=0)
    assert np.abs(balance).max() < 1e-9 * 70.0
    for f, d in zip(struts, directions):   # each along its strut
        assert np.linalg.norm(np.cross(f, d)) < 1e-9 * 70.0 * np.linalg.norm(d)


def test_a_strut_whose_spin_is_free_stays_a_mechanism():
    """Two spherical joints leave the strut's spin free: closing the loop must not hide it --
    the solver names the free rotations of the strut."""
    m, P = strut_frame([(1.0, 0.2, -0.3)], spin_held=False)
    close_loops(m)
    with pytest.raises(MechanismError, match="mechanism.*strut 0 root"):
        _solve(m, P)


def test_a_frame_without_loops_is_left_as_it_was():
    m = SpaceFrameModel()
    a, b = m.add_node(0.0, 0.0, 0.0), m.add_node(1.0, 0.0, 0.0)
    m.fix(a)
    m.rigid_link(a, b)
    before = list(m.constraints)
    assert close_loops(m).added == 0 and m.constraints == before
