"""The Tricept of analytic.spatial.lower: its IK against the universal joint's own constraints,
the rigid-link limit against J^T diag(k) J from the IK by finite differences, the blocks against
the legs' own compliances (a cantilever tube), and its 120 deg symmetry."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.parts import Drive
from analytic.spatial import SpatialLeg, Universal
from analytic.spatial.chains import RigidChainError, machine_stiffness
from analytic.spatial.description import default_universal_axis
from analytic.spatial.kinematics import rotation_matrices
from analytic.spatial.links import uniform_bar
from analytic.spatial.lower import (TriceptMachine, direction_blocks, reduce_machine, solve_tricept, tricept_chains,
                                    tricept_wrenches)

E, G = 210e9, 81e9
BAR = uniform_bar(E, 3e-4, 1e-8, 1e-8, 2e-8, G=G)
TUBE = uniform_bar(E, 2e-3, 3e-6, 3e-6, 6e-6, G=G)
TUBE_END = 0.1


def tricept(stiffness=(4e7, 5e7, 6e7), rigid=False, twist=0.0) -> TriceptMachine:
    """UPS legs from radius 0.4 m on the ground (z = 0) to radius 0.15 m on the platform (turned
    by ``twist``), the central joint at the origin, a steel tube (I 3e-6 m^4 both ways)."""
    legs, platform = [], {"P": (0.0, 0.0, 0.0)}
    for k in range(3):
        al = 2 * np.pi * k / 3
        base = (0.4 * np.cos(al), 0.4 * np.sin(al), 0.0)
        platform[f"A{k}"] = (0.15 * np.cos(al + twist), 0.15 * np.sin(al + twist), 0.0)
        legs.append(SpatialLeg("UPS", f"A{k}", base, Universal(default_universal_axis("UPS", base)),
                               drive=Drive("linear", stiffness[k]), bar=None if rigid else BAR))
    return TriceptMachine(tuple(legs), platform, (0.0, 0.0, 0.0), None if rigid else TUBE, TUBE_END).check()


def test_tricept_ik_meets_its_universal_joint_and_places_the_legs():
    """The central universal joint (ground axis x, platform axis y) keeps R e_y normal to x; the
    tube (the platform's z axis through P) passes through O; each UPS leg's q = |A - U|."""
    machine = tricept()
    rng = np.random.default_rng(4)
    P = np.column_stack([rng.uniform(-0.15, 0.15, 12), rng.uniform(-0.15, 0.15, 12), rng.uniform(-0.9, -0.7, 12)])
    config = solve_tricept(machine, P)
    assert np.all(config.legs.shortfall < 0)
    R = rotation_matrices(config.poses[:, 3:])
    assert np.abs(R[:, 0, 1]).max() < 1e-15  # (R e_y) . x = 0
    np.testing.assert_allclose(P + config.tube[:, None] * R[:, :, 2], 0.0, atol=1e-15)
    assert np.abs(config.poses[:, 5]).max() > 1e-3  # the parasitic torsion rz is there
    for k, leg in enumerate(machine.legs):
        A = P + R @ np.array(machine.platform[leg.platform_point])
        np.testing.assert_allclose(config.legs.q[:, k], np.linalg.norm(A - np.array(leg.base), axis=1), rtol=1e-15)


def _ik_derivatives(machine, P0, h=1e-6):
    """Central differences at P0: J = dq/dP (3, 3), G = d(twist at P)/dP (6, 3)."""
    Jq, Gt = np.zeros((3, 3)), np.zeros((6, 3))
    R0 = rotation_matrices(solve_tricept(machine, P0).poses[:, 3:])[0]
    for j in range(3):
        d = np.zeros(3)
        d[j] = h
        plus, minus = solve_tricept(machine, P0 + d), solve_tricept(machine, P0 - d)
        Jq[:, j] = (plus.legs.q[0] - minus.legs.q[0]) / (2 * h)
        Gt[j, j] = 1.0
        W = (rotation_matrices(plus.poses[:, 3:])[0] - rotation_matrices(minus.poses[:, 3:])[0]) / (2 * h) @ R0.T
        Gt[3:, j] = [W[2, 1], W[0, 2], W[1, 0]]
    return Jq, Gt


def test_rigid_legs_and_tube_give_jt_k_j_and_a_rigid_central_leg():
    """Rigid-link limit (Pashkevich, Chablat, Wenger 2009, sec. 4): rigid bars and tube, drives k:
    on the twists G dP the central leg allows, the stiffness is J^T diag(k) J, J = dq/dP by
    central differences of the IK; the central leg's three wrenches are rigid (compliance 0)."""
    machine = tricept(rigid=True)
    P0 = np.array([0.08, -0.05, -0.8])
    config = solve_tricept(machine, P0)
    reduced = reduce_machine(tricept_chains(config), config.legs.points["P"], machine.size)
    assert reduced.rigid.shape == (1, 6, 3)
    Jq, Gt = _ik_derivatives(machine, P0)
    T = reduced.motion[0]
    B = np.linalg.lstsq(T, Gt, rcond=None)[0]
    assert np.abs(T @ B - Gt).max() < 1e-8
    expected = Jq.T @ np.diag([leg.drive.stiffness for leg in machine.legs]) @ Jq
    np.testing.assert_allclose(B.T @ reduced.stiffness[0] @ B, expected, rtol=1e-7, atol=1e-7 * np.abs(expected).max())
    blocks = direction_blocks(reduced.compliance, *tricept_wrenches(config))
    assert np.abs(blocks["C_constrained"]).max() < 1e-12 * np.abs(blocks["C_actuated"]).max()
    with pytest.raises(RigidChainError, match="central leg"):
        machine_stiffness(tricept_chains(config)[3:], config.legs.points["P"], machine.size)


def test_tricept_blocks_are_its_legs_and_its_tubes_cantilever():
    """Hand calculation at poses with x = 0 (t2 = 0: the joint's cross axis along the tube):
    W^T C W = blockdiag of the legs' own compliances -- a UPS leg's line force 1/k + q / (E A), the
    tube (a cantilever of length L = |C - O| clamped at O) under a force through its clamp
    L^3 / (3 E I) (tip force F with tip moment -F L: F L^3 / 3 - F L^3 / 2 + F L^3 / 2, Gere &
    Timoshenko) in both directions, under the couple about its axis L / (G J)."""
    machine = tricept()
    config = solve_tricept(machine, [[0.0, 0.1, -0.8], [0.0, -0.05, -0.75]])
    reduced = reduce_machine(tricept_chains(config), config.legs.points["P"], machine.size)
    C = direction_blocks(reduced.compliance, *tricept_wrenches(config))["C_s"]
    for p in range(2):
        L = config.tube[p] - TUBE_END
        expected = [1 / leg.drive.stiffness + config.legs.q[p, k] / (E * 3e-4) for k, leg in enumerate(machine.legs)]
        expected += [L**3 / (3 * E * 3e-6)] * 2 + [L / (G * 6e-6)]
        np.testing.assert_allclose(C[p], np.diag(expected), rtol=0, atol=1e-9 * max(expected))


def test_a_symmetric_tricept_on_its_axis_keeps_its_120_degree_symmetry():
    """On the axis (P = (0, 0, z)) the machine (a round tube, legs at 120 deg, the platform turned
    20 deg) maps onto itself by a turn about z: K = Q K Q^T."""
    machine = tricept(stiffness=(5e7,) * 3, twist=np.radians(20.0))
    config = solve_tricept(machine, [0.0, 0.0, -0.8])
    K = machine_stiffness(tricept_chains(config), config.legs.points["P"], machine.size)[0]
    c, s = np.cos(2 * np.pi / 3), np.sin(2 * np.pi / 3)
    Q = np.zeros((6, 6))
    Q[:3, :3] = Q[3:, 3:] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    np.testing.assert_allclose(Q @ K @ Q.T, K, rtol=0, atol=1e-10 * np.abs(K).max())
