"""Joints whose axes turn in the space co-rotational solve (:mod:`fem.space.nonlinear_joints`):
universal joints and revolute / prismatic joints on a master that turns.

Sources: a rigid bar on a universal joint with a rotational spring under a dead tip load
P across it, k theta = P L cos(theta) (moment balance about the joint's fixed axis, solved by
brentq); two-angle equilibria of rigid bodies on joint chains from the stationarity of their
potential energy, written here independently of the code under test (scipy's Rotation for the
rotation vectors the springs see, scipy.optimize.root for the stationary point); a tiny load
against the linear solve; the tangent against central differences of the solver's own residual.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq, root
from scipy.spatial.transform import Rotation

from fem import SpaceFrameModel, SpaceSection

STEEL = SpaceSection(E=210e9, G=80e9, A=4e-4, Iy=3e-7, Iz=2e-7, J=4e-7)


def _anchor(m: SpaceFrameModel) -> None:
    """A clamped beam away from the mechanism (the solver wants at least one beam)."""
    a, b = m.add_node(5.0, 0.0, 0.0), m.add_node(6.0, 0.0, 0.0)
    m.add_beam(a, b, STEEL, vecxz=(0.0, 0.0, 1.0))
    m.fix(a)
    m.fix(b)


def universal_bar(k1: float, k2: float, load: tuple) -> tuple[SpaceFrameModel, int, int]:
    """A rigid bar (length 1 m along z) on a universal joint at the origin: first axis x fixed
    to the ground, second axis y on the bar; rotational springs k1 about x, k2 about y to the
    ground; the dead force ``load`` at the bar's tip."""
    m = SpaceFrameModel()
    G, U, tip = m.add_node(0.0, 0.0, 0.0), m.add_node(0.0, 0.0, 0.0), m.add_node(0.0, 0.0, 1.0)
    _anchor(m)
    m.fix(G)
    m.universal(G, U, (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    m.add_rotational_spring(U, None, k1, (1.0, 0.0, 0.0))
    m.add_rotational_spring(U, None, k2, (0.0, 1.0, 0.0))
    m.rigid_link(U, tip)
    m.add_load(tip, *load)
    return m, U, tip


def test_universal_bar_swings_to_its_closed_form_angle():
    """k theta = P L cos(theta): the bar turns 0.915 rad about the joint's fixed axis."""
    k, P, L = 1000.0, 1500.0, 1.0
    m, U, tip = universal_bar(k, 700.0, (0.0, -P, 0.0))
    r = m.solve_nonlinear(steps=4)
    theta = brentq(lambda t: k * t - P * L * np.cos(t), 0.0, 2.0)
    assert r.converged
    assert r.displacement(U)[3] == pytest.approx(theta, abs=1e-8)
    assert r.displacement(tip)[1:3] == pytest.approx([-L * np.sin(theta), L * (np.cos(theta) - 1.0)], abs=1e-8)


def _stationary(energy, x0):
    """The stationary point of ``energy`` (central-difference gradient, h = 1e-6)."""
    h = 1e-6

    def grad(x):
        return np.array([(energy(x + h * e) - energy(x - h * e)) / (2 * h) for e in np.eye(len(x))])

    sol = root(grad, x0, tol=1e-13)
    assert np.abs(grad(sol.x)).max() < 1e-5       # the difference quotient's rounding: ~1e-7 N m
    return sol.x


@pytest.mark.slow
def test_universal_bar_turns_about_both_cross_axes():
    """R = exp(alpha x) exp(beta y) (the second axis turned by the first): the potential
    1/2 k1 v_x^2 + 1/2 k2 v_y^2 - F . R (0, 0, L), v = rotvec(R), is stationary there."""
    k1, k2, F = 1000.0, 700.0, np.array([500.0, -900.0, 200.0])
    m, U, tip = universal_bar(k1, k2, tuple(F))

    def R(x):
        return Rotation.from_rotvec([x[0], 0, 0]) * Rotation.from_rotvec([0, x[1], 0])

    def energy(x):
        v = R(x).as_rotvec()
        return 0.5 * k1 * v[0] ** 2 + 0.5 * k2 * v[1] ** 2 - F @ R(x).apply([0.0, 0.0, 1.0])

    x = _stationary(energy, [0.0, 0.0])
    r = m.solve_nonlinear(steps=4)
    assert r.converged and abs(x[0]) > 0.3 and abs(x[1]) > 0.3
    assert np.abs(r.rotations[U] - R(x).as_matrix()).max() < 1e-8
    assert r.displacement(tip)[:3] == pytest.approx(R(x).apply([0.0, 0.0, 1.0]) - [0.0, 0.0, 1.0], abs=1e-8)


def turning_rail(kz: float, kx: float, ks: float, load: tuple) -> tuple[SpaceFrameModel, int, int, int]:
    """A body B turning about z (revolute to the ground, spring kz), a body C on a revolute
    about x on B (spring kx between them, global x), a slider S on a prismatic joint along x on
    B (spring ks between B and S along global x); rigid links to tip points; dead loads ``load``
    = (F on C's tip, F on S)."""
    m = SpaceFrameModel()
    G, B, C, S = (m.add_node(0.0, 0.0, 0.0) for _ in range(4))
    c_tip = m.add_node(0.0, 0.0, 1.0)
    _anchor(m)
    m.fix(G)
    m.revolute(G, B, (0.0, 0.0, 1.0))
    m.revolute(B, C, (1.0, 0.0, 0.0))
    m.prismatic(B, S, (1.0, 0.0, 0.0))
    m.add_rotational_spring(B, None, kz, (0.0, 0.0, 1.0))
    m.add_rotational_spring(B, C, kx, (1.0, 0.0, 0.0))
    m.add_spring(B, S, ks, (1.0, 0.0, 0.0))
    m.rigid_link(C, c_tip)
    m.add_load(c_tip, *load[0])
    m.add_load(S, *load[1])
    return m, B, C, S


def test_revolute_and_slider_on_a_turning_master():
    """(psi, phi, s): R_B = exp(psi z), R_C = R_B exp(phi x), x_S = s R_B x; the potential
    1/2 kz psi^2 + 1/2 kx (rotvec(R_C R_B^T) . x)^2 + 1/2 ks (x_S . x)^2 - F_C . R_C (0, 0, L) - F_S . x_S
    is stationary there."""
    kz, kx, ks = 400.0, 600.0, 2e3
    FC, FS = np.array([300.0, 400.0, 0.0]), np.array([900.0, 300.0, 0.0])
    m, B, C, S = turning_rail(kz, kx, ks, ((*FC,), (*FS,)))

    def state(x):
        RB = Rotation.from_rotvec([0, 0, x[0]])
        return RB, RB * Rotation.from_rotvec([x[1], 0, 0]), x[2] * RB.apply([1.0, 0.0, 0.0])

    def energy(x):
        RB, RC, xS = state(x)
        v = (RC * RB.inv()).as_rotvec()
        return (0.5 * kz * x[0] ** 2 + 0.5 * kx * v[0] ** 2 + 0.5 * ks * xS[0] ** 2
                - FC @ RC.apply([0.0, 0.0, 1.0]) - FS @ xS)

    x = _stationary(energy, [-0.1, -0.6, 0.4])
    RB, RC, xS = state(x)
    r = m.solve_nonlinear(steps=4)
    assert r.converged and abs(x[0]) > 0.05 and abs(x[1]) > 0.3 and abs(x[2]) > 0.3
    assert np.abs(r.rotations[B] - RB.as_matrix()).max() < 1e-8
    assert np.abs(r.rotations[C] - RC.as_matrix()).max() < 1e-8
    assert r.displacement(S)[:3] == pytest.approx(xS, abs=1e-8)


def joint_frame(scale: float) -> SpaceFrameModel:
    """Beams joined by a revolute on a turning column, a universal joint and a prismatic
    joint on turning members, each joint with a bushing; forces and moments times ``scale``.
    The universal joint's axes are 5e-10 off orthogonal (the builder allows 1e-9): the solve
    keeps their cosine as built, so a tiny load does not turn them square."""
    m = SpaceFrameModel()
    n = [m.add_node(*p) for p in [(0, 0, 0), (0, 0, 1), (0, 0, 1), (0.8, 0.1, 1), (0.8, 0.1, 1), (0.8, 0.9, 1.2),
                                  (0.8, 0.9, 1.2), (0.2, 1.2, 1.4)]]
    m.fix(n[0])
    m.add_beam(n[0], n[1], STEEL, vecxz=(1.0, 0.0, 0.0))
    m.add_beam(n[2], n[3], STEEL, vecxz=(0.0, 0.0, 1.0))
    m.add_beam(n[4], n[5], STEEL, vecxz=(0.0, 0.0, 1.0))
    m.add_beam(n[6], n[7], STEEL, vecxz=(0.0, 0.0, 1.0))
    m.revolute(n[1], n[2], (0.3, 0.0, 1.0))
    m.universal(n[3], n[4], (1.0, 0.0, 0.0), (5e-10, 0.6, 0.8))     # cos 5e-10: within the builder's 1e-9
    m.prismatic(n[5], n[6], (0.0, 0.8, 0.6))
    for k, (i, j) in enumerate([(1, 2), (3, 4), (5, 6)]):
        m.add_bushing(n[i], n[j], np.diag([2e6, 3e6, 4e6, 3e3, 4e3, 5e3]) * (1 + k))
    m.add_load(n[7], fx=40.0 * scale, fy=-30.0 * scale, fz=-50.0 * scale, mx=5.0 * scale)
    m.add_load(n[5], fy=20.0 * scale, mz=-4.0 * scale)
    return m


def test_tiny_load_is_the_linear_solve():
    """1e-8 of the load (displacements ~2e-10 m): the co-rotational displacements are the linear
    ones to 1e-9 of them."""
    m = joint_frame(1e-8)
    lin = m.solve().u.reshape(-1, 6)
    r = m.solve_nonlinear(steps=1)
    assert np.abs(r.u - lin).max() < 1e-9 * np.abs(lin).max()


@pytest.mark.slow
def test_tangent_is_the_derivative_of_the_residual():
    """K_T against central differences (h = 1e-6) of the reduced residual at a loaded state
    moved off equilibrium, corrections applied as the solver applies them (T du)."""
    from fem.space.nonlinear import SpaceInternal, SpaceNewton

    m = joint_frame(400.0)
    r = m.solve_nonlinear(steps=4)
    assert np.abs(r.u[:, 3:]).max() > 0.1
    newton = SpaceNewton(m, m.load_matrix()[:, 0], SpaceInternal(m), 1e-10, 20)
    u, A = r.u[:, :3].copy(), r.rotations - np.eye(3)
    _, _, _, _, _, T = newton.evaluate(u, A, 1.0)
    u, A = newton.update(u, A, T @ (0.02 * np.random.default_rng(1).standard_normal(T.shape[1])))
    _, _, _, R0, K, T = newton.evaluate(u, A, 1.0)
    K = K.toarray()
    h = 1e-6
    joints = np.flatnonzero(np.isin(newton.masters // 6, [1, 2, 3, 4, 5, 6]))   # both sides of the three joints
    columns = joints[:: max(1, len(joints) // 8)]
    for j in columns:
        plus = newton.evaluate(*newton.update(u, A, T @ (h * np.eye(T.shape[1])[j])), 1.0)[3]
        minus = newton.evaluate(*newton.update(u, A, T @ (-h * np.eye(T.shape[1])[j])), 1.0)[3]
        assert np.abs(K[:, j] - (plus - minus) / (2 * h)).max() < 1e-6 * np.abs(K).max()
