"""Linear (P-Pa: Orthoglide) and rotary (R-Pa) Deltas of analytic.spatial.lower: IK
consistency, the rigid-link limit against J^T diag(k) J from the IK by finite differences, the
120 deg symmetry, the rotational stiffness the parallelograms give (lost, exactly, with single
bars: a mechanism named rx, ry, rz), and the blocks against the parallelogram's closed form."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.parts import Drive
from analytic.spatial.chains import RigidChainError, machine_stiffness
from analytic.spatial.links import uniform_bar
from analytic.spatial.lower import (DeltaLeg, DeltaMachine, MechanismError, delta_chains, delta_wrenches,
                                    direction_blocks, reduce_machine, solve_delta)

E, AREA = 70e9, 1e-4
BAR = uniform_bar(E, AREA, 1e-9, 1e-9, 2e-9)
CRANK = uniform_bar(210e9, 4e-4, 2e-8, 2e-8, 3e-8)


def rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def frame(k: int, offset: float = 0.0):
    al = 2 * np.pi * k / 3 + offset
    return np.array([np.cos(al), np.sin(al), 0.0]), np.array([-np.sin(al), np.cos(al), 0.0])


def linear_delta(stiffness=(4e7, 4e7, 4e7), bars=True) -> DeltaMachine:
    """Vertical rails at radius 0.3 m, platform points at 0.06 m, rods 0.4 m, cross-bars 0.08 m
    (tangent)."""
    legs = []
    for k in range(3):
        u, t = frame(k)
        legs.append(DeltaLeg("P-Pa", tuple(0.06 * u), tuple(0.04 * t), 0.4, tuple(0.3 * u), rail=(0.0, 0.0, 1.0),
                             drive=Drive("linear", stiffness[k]), bars=(BAR, BAR) if bars else None))
    return DeltaMachine(tuple(legs)).check()


def rotary_delta(stiffness=(2e4, 2e4, 2e4), bars=True, crank=False) -> DeltaMachine:
    """Motors at radius 0.2 m with tangent axes, cranks 0.25 m from the radial direction, rods
    0.6 m, cross-bars 0.06 m along the crank axes, platform points at 0.05 m."""
    legs = []
    for k in range(3):
        u, t = frame(k)
        legs.append(DeltaLeg("R-Pa", tuple(0.05 * u), tuple(0.03 * t), 0.6, tuple(0.2 * u), axis=tuple(t),
                             crank_zero=tuple(u), crank_length=0.25, drive=Drive("rotary", stiffness[k]),
                             bars=(BAR, BAR) if bars else None, crank=CRANK if crank else None))
    return DeltaMachine(tuple(legs)).check()


def orthoglide(stiffness=(3e7, 5e7, 7e7), bars=True) -> DeltaMachine:
    """Orthogonal rails along x, y, z (the Orthoglide's layout, Chablat and Wenger, IEEE Trans.
    Robot. Autom. 19 (2003) 403-410; example dimensions), each leg's cross-bar normal to its rail
    and to the next rail."""
    legs = []
    for k in range(3):
        e = np.eye(3)[k]
        legs.append(DeltaLeg("P-Pa", tuple(0.05 * e), tuple(0.04 * np.eye(3)[(k + 1) % 3]), 0.35, tuple(-0.5 * e),
                             rail=tuple(e), drive=Drive("linear", stiffness[k]), bars=(BAR, BAR) if bars else None))
    return DeltaMachine(tuple(legs)).check()


MACHINES = {"linear": (linear_delta, [0.01, -0.02, -0.2], "+++"), "rotary": (rotary_delta, [0.02, 0.03, -0.55], "+++"),
            "orthoglide": (orthoglide, [0.03, -0.02, 0.01], "---")}


@pytest.mark.parametrize("name", MACHINES)
def test_delta_ik_meets_every_joint_constraint(name):
    """IK consistency: each rod of its length; a crank's end on its circle, normal to its axis."""
    make, pose, branch = MACHINES[name]
    machine = make()
    rng = np.random.default_rng(2)
    config = solve_delta(machine, np.asarray(pose) + rng.uniform(-0.02, 0.02, (10, 3)), branch)
    assert np.all(config.why == 0), config.reasons()
    for k, leg in enumerate(machine.legs):
        A, M, B = (config.points[f"leg{k}.{p}"] for p in ("platform", "proximal", "base"))
        assert np.abs(np.linalg.norm(A - M, axis=1) - leg.rod_length).max() < 1e-14
        if leg.kind == "R-Pa":
            assert np.abs(np.linalg.norm(M - B, axis=1) - leg.crank_length).max() < 1e-14
            assert np.abs((M - B) @ np.array(leg.axis)).max() < 1e-15


def _dq_dx(machine, x0, branch, h=1e-6):
    """(3, 3) dq/d(x, y, z) by central differences of the IK."""
    J = np.zeros((3, 3))
    for j in range(3):
        d = np.zeros(3)
        d[j] = h
        J[:, j] = (solve_delta(machine, x0 + d, branch).q[0] - solve_delta(machine, x0 - d, branch).q[0]) / (2 * h)
    return J


@pytest.mark.parametrize("name", MACHINES)
def test_rigid_parallelograms_give_jt_k_j_in_translation_and_rigid_rotations(name):
    """Rigid-link limit (Pashkevich, Chablat, Wenger 2009, sec. 4): rigid bars (and cranks), drives
    k: the platform only translates, with stiffness J^T diag(k) J, J = dq/dx by central
    differences of the IK; the rotations -- held by the parallelograms' couples -- are rigid
    (compliance 0), and the plain reduction refuses them."""
    make, pose, branch = MACHINES[name]
    machine = make(bars=False)
    stiffness = np.array([leg.drive.stiffness for leg in machine.legs])
    config = solve_delta(machine, pose, branch)
    reduced = reduce_machine(delta_chains(config), config.points["P"], machine.size)
    T = reduced.motion[0]
    assert T.shape == (6, 3) and np.abs(T[3:]).max() < 1e-12 * np.abs(T[:3]).max()  # translations only
    B = np.linalg.lstsq(T, np.vstack([np.eye(3), np.zeros((3, 3))]), rcond=None)[0]
    J = _dq_dx(machine, np.asarray(pose, dtype=float), branch)
    expected = J.T @ np.diag(stiffness) @ J
    np.testing.assert_allclose(B.T @ reduced.stiffness[0] @ B, expected, rtol=1e-7, atol=1e-7 * np.abs(expected).max())
    np.testing.assert_allclose(reduced.compliance[0][:3, :3], np.linalg.inv(expected), rtol=1e-7)
    blocks = direction_blocks(reduced.compliance, *delta_wrenches(config))
    assert np.abs(blocks["C_constrained"]).max() < 1e-12 * np.abs(blocks["C_actuated"]).max()
    with pytest.raises(RigidChainError, match="infinite"):
        machine_stiffness(delta_chains(config), config.points["P"], machine.size)


@pytest.mark.parametrize("name", ["linear", "rotary"])
def test_a_symmetric_delta_at_its_symmetric_pose_keeps_its_120_degree_symmetry(name):
    """A turn Q = diag(Rz(120), Rz(120)) about the z axis through P maps the machine onto itself
    at (0, 0, z), so K = Q K Q^T."""
    make, pose, branch = MACHINES[name]
    machine = make(crank=True) if name == "rotary" else make()
    config = solve_delta(machine, [0.0, 0.0, pose[2]], branch)
    K = machine_stiffness(delta_chains(config), config.points["P"], machine.size)[0]
    Q = np.zeros((6, 6))
    Q[:3, :3] = Q[3:, 3:] = rz(2 * np.pi / 3)
    np.testing.assert_allclose(Q @ K @ Q.T, K, rtol=0, atol=1e-10 * np.abs(K).max())
    assert np.linalg.eigvalsh(K)[0] > 0


@pytest.mark.parametrize("name", ["linear", "rotary", "orthoglide"])
def test_single_bars_lose_exactly_the_parallelograms_rotational_stiffness(name):
    """Closed form (analytic.spatial.parallelograms' docstring, by hand): two equal bars of axial
    stiffness k at a distance D hold the cross-bar by a pull 2k along them through its midpoint
    and a couple k D^2 / 2 about the plane's normal n; the couple does no work on the drive
    (n . e = 0, n . a = 0), so each leg's K is the single bar's (2k in series with the drive) plus
    (k D^2 / 2) (0, n)(0, n)^T.  With single bars the rotations are free: rx, ry, rz named."""
    make, pose, branch = MACHINES[name]
    machine = make()
    config = solve_delta(machine, pose, branch)
    P = config.points["P"]
    K_pa = machine_stiffness(delta_chains(config), P, machine.size)[0]
    K_bar = machine_stiffness(delta_chains(config, single_bars=True), P, machine.size)[0]
    expected = np.zeros((6, 6))
    k = 1.0 / BAR.axial_compliance(machine.legs[0].rod_length)
    for j, leg in enumerate(machine.legs):
        u = config.points[f"leg{j}.platform"][0] - config.points[f"leg{j}.proximal"][0]
        u /= np.linalg.norm(u)
        normal = np.cross(2 * np.asarray(leg.half_bar), u)
        D = np.linalg.norm(normal)
        expected[3:, 3:] += 0.5 * k * D**2 * np.outer(normal / D, normal / D)
    np.testing.assert_allclose(K_pa - K_bar, expected, rtol=0, atol=1e-9 * np.abs(K_pa).max())
    assert np.abs(expected).max() > 0.01 * np.abs(K_pa[3:, 3:]).max()  # there is a rotational stiffness to lose
    with pytest.raises(MechanismError, match=r"moves freely \(rx, ry, rz\)") as err:
        reduce_machine(delta_chains(config, single_bars=True), P, machine.size)
    assert err.value.free == ("rx", "ry", "rz")


def test_a_linear_deltas_blocks_are_its_legs_pulls_and_couples():
    """Hand calculation: W^T C W = blockdiag(M_k) (the legs' own compliances under their two
    wrenches): the pull through the midpoint sees the drive (u . e)^2 / k_d and the two bars
    1 / (2k); the couple 2 / (k D^2); no coupling (module docstrings)."""
    machine = linear_delta(stiffness=(3e7, 4e7, 6e7))
    config = solve_delta(machine, [[0.02, -0.01, -0.2], [-0.03, 0.02, -0.25]], "+++")
    reduced = reduce_machine(delta_chains(config), config.points["P"], machine.size)
    C = direction_blocks(reduced.compliance, *delta_wrenches(config))["C_s"]
    k = 1.0 / BAR.axial_compliance(0.4)
    for p in range(2):
        expected = np.zeros(6)
        for j, leg in enumerate(machine.legs):
            u = config.points[f"leg{j}.platform"][p] - config.points[f"leg{j}.proximal"][p]
            u /= np.linalg.norm(u)
            D = np.linalg.norm(np.cross(2 * np.asarray(leg.half_bar), u))
            expected[j] = u[2] ** 2 / leg.drive.stiffness + 1 / (2 * k)
            expected[3 + j] = 2 / (k * D**2)
        np.testing.assert_allclose(C[p], np.diag(expected), rtol=0, atol=1e-9 * expected.max())


def test_a_delta_pose_out_of_reach_is_named_per_leg():
    """A platform 0.5 m off the axis: leg 1's rod (0.4 m) cannot reach its rail."""
    machine = linear_delta()
    config = solve_delta(machine, [[0.0, 0.0, -0.2], [-0.5, 0.0, -0.2]], "+++")
    assert config.reachable.tolist() == [True, False]
    assert config.reasons()[1] == "leg 1: out of reach"
