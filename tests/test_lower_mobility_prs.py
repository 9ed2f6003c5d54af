"""The 3-PRS of analytic.spatial.lower: its parasitic motions against the closed form of a
symmetric 3-PRS, its IK, the rigid-link limit against J^T diag(k) J from the IK by finite
differences, the symmetry of its 120 deg turn, the blocks of its K against the legs' own
compliances, and its singularities named."""
from __future__ import annotations

import mpmath
import numpy as np
import pytest

from analytic.parts import Drive
from analytic.spatial.chains import RigidChainError, machine_stiffness
from analytic.spatial.kinematics import rotation_matrices
from analytic.spatial.links import uniform_bar
from analytic.spatial.lower import (MechanismError, PRSLeg, PRSMachine, direction_blocks, prs_chains, prs_wrenches,
                                    reduce_machine, solve_prs)
from analytic.spatial.lower.common import CONSTRAINT

E, AREA, IY, IZ, J = 210e9, 3e-4, 1e-8, 2e-8, 2e-8


def rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def ry(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def symmetric_prs(r=0.15, rb=0.25, l=0.4, stiffness=(5e7, 5e7, 5e7), bar=True, radial=False) -> PRSMachine:
    """Legs at 0, 120, 240 deg: vertical rails at radius rb, revolute axes tangent (radial with
    ``radial``), platform points at radius r."""
    legs = []
    for k in range(3):
        al = 2 * np.pi * k / 3
        u, t = np.array([np.cos(al), np.sin(al), 0.0]), np.array([-np.sin(al), np.cos(al), 0.0])
        legs.append(PRSLeg(tuple(rb * u), (0.0, 0.0, 1.0), tuple(u if radial else t), tuple(r * u), l,
                           Drive("linear", stiffness[k]), uniform_bar(E, AREA, IY, IZ, J) if bar else None))
    return PRSMachine(tuple(legs)).check()


def random_prs(rng, bar=True) -> PRSMachine:
    """A 3-PRS with tilted rails and uneven legs (near the symmetric one)."""
    legs = []
    for k in range(3):
        al = 2 * np.pi * k / 3 + rng.uniform(-0.2, 0.2)
        u, t = np.array([np.cos(al), np.sin(al), 0.0]), np.array([-np.sin(al), np.cos(al), 0.0])
        e = np.array([0.0, 0.0, 1.0]) + rng.uniform(-0.2, 0.2) * u
        e /= np.linalg.norm(e)
        a = t - (t @ e) * e
        a /= np.linalg.norm(a)
        b = rng.uniform(0.12, 0.18) * u + rng.uniform(-0.02, 0.02, size=3)
        legs.append(PRSLeg(tuple(rng.uniform(0.22, 0.28) * u), tuple(e), tuple(a), tuple(b), rng.uniform(0.38, 0.42),
                           Drive("linear", rng.uniform(2e7, 8e7)), uniform_bar(E, AREA, IY, IZ, J) if bar else None))
    return PRSMachine(tuple(legs)).check()


def test_parasitic_motions_of_a_symmetric_3prs_follow_the_zero_torsion_closed_form():
    """Symmetric 3-PRS (tangent revolute axes t_k = (-sin a_k, cos a_k, 0), platform points
    r u_k, a_k = 0, 120, 240 deg).  Its leg constraint (A_k - G_k) . t_k = 0 with G_k . t_k = 0 is
    P . t_k + r t_k . R u_k = 0.  For the zero-torsion orientation R = Rz(phi) Ry(theta)
    Rz(-phi) (tilt theta about the horizontal axis at azimuth phi + 90 deg), by hand:
    t_k . R u_k = (1 - cos theta) sin(2 (a_k - phi)) / 2, and x = -h cos 2 phi, y = h sin 2 phi,
    h = r (1 - cos theta) / 2, meets all three (sin a = -sin 2a and cos a = cos 2a at a = 0, 120,
    240 deg) -- the parasitic motion of Carretero, Podhorodeski, Nahon, Gosselin, J. Mech. Des.
    122 (2000) 17-24, whose rz is then that of R's fixed-axis X-Y-Z angles."""
    r = 0.15
    machine = symmetric_prs(r=r)
    rows, expected = [], []
    for phi in np.radians([0.0, 17.0, 45.0, 100.0, 200.0, 333.0]):
        for theta in np.radians([0.5, 5.0, 12.0]):
            R = rz(phi) @ ry(theta) @ rz(-phi)
            rx_, ry_, rz_ = np.arctan2(R[2, 1], R[2, 2]), -np.arcsin(R[2, 0]), np.arctan2(R[1, 0], R[0, 0])
            h = r * (1 - np.cos(theta)) / 2
            rows.append([-0.3, rx_, ry_])
            expected.append([-h * np.cos(2 * phi), h * np.sin(2 * phi), rz_])
    config = solve_prs(machine, rows, branch="---")
    assert np.all(config.why == 0)
    got = config.poses[:, [0, 1, 5]]
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-15)
    assert np.abs(got[:, :2]).max() > 1e-3  # the parasitic motion is there to see (mm at 12 deg)


def test_ik_of_a_random_3prs_meets_every_joint_constraint():
    """IK consistency: the bar normal to its revolute axis, of its length, the slider on its rail."""
    rng = np.random.default_rng(7)
    machine = random_prs(rng)
    s = np.column_stack([rng.uniform(-0.32, -0.28, 20), rng.uniform(-0.1, 0.1, 20), rng.uniform(-0.1, 0.1, 20)])
    config = solve_prs(machine, s, branch="---")
    assert np.all(config.why == 0)
    for k, leg in enumerate(machine.legs):
        A, S = config.points[f"leg{k}.platform"], config.points[f"leg{k}.slider"]
        assert np.abs((A - S) @ np.array(leg.axis)).max() < 1e-14
        assert np.abs(np.linalg.norm(A - S, axis=1) - leg.bar_length).max() < 1e-14
        np.testing.assert_allclose(A, config.points["P"] + config.rotation @ np.array(leg.platform_point), atol=1e-15)


def _ik_derivatives(machine, s0, h=1e-5):
    """Central differences of the IK at s0 = (z, rx, ry): J = dq/ds (3, 3) and G = d(twist)/ds
    (6, 3), the platform's twist at P per unit of each coordinate (dP and the rotation vector
    of dR R^T)."""
    Jq, G = np.zeros((3, 3)), np.zeros((6, 3))
    R0 = solve_prs(machine, s0, "---").rotation[0]
    for j in range(3):
        d = np.zeros(3)
        d[j] = h
        plus, minus = solve_prs(machine, s0 + d, "---"), solve_prs(machine, s0 - d, "---")
        Jq[:, j] = (plus.q[0] - minus.q[0]) / (2 * h)
        G[:3, j] = (plus.poses[0, :3] - minus.poses[0, :3]) / (2 * h)
        W = (plus.rotation[0] - minus.rotation[0]) / (2 * h) @ R0.T
        G[3:, j] = [W[2, 1], W[0, 2], W[1, 0]]
    return Jq, G


def test_rigid_bars_give_jt_k_j_in_the_actuated_directions_and_rigid_constraints():
    """Rigid-link limit (Pashkevich, Chablat, Wenger 2009, sec. 4; Gosselin 1990): with rigid
    bars the energy of a motion ds of the independent coordinates is ds^T J^T diag(k) J ds / 2,
    J = dq/ds here by central differences of the IK (independent of the chains); the model's
    stiffness on the twists G ds the rigid legs allow must equal it.  The constrained
    directions: compliance 0 there, and the plain reduction refuses them (RigidChainError)."""
    rng = np.random.default_rng(3)
    machine = random_prs(rng, bar=False)
    s0 = np.array([-0.3, 0.06, -0.04])
    config = solve_prs(machine, s0, "---")
    k = np.array([leg.drive.stiffness for leg in machine.legs])
    Jq, G = _ik_derivatives(machine, s0)
    reduced = reduce_machine(prs_chains(config), config.points["P"], machine.size)
    T, KT = reduced.motion[0], reduced.stiffness[0]
    assert T.shape == (6, 3) and reduced.rigid.shape == (1, 6, 3)
    B, residual, *_ = np.linalg.lstsq(T, G, rcond=None)
    assert np.abs(T @ B - G).max() < 1e-8 * np.abs(G).max()  # the IK's twists are those the rigid legs allow
    expected = Jq.T @ np.diag(k) @ Jq
    np.testing.assert_allclose(B.T @ KT @ B, expected, rtol=1e-7, atol=1e-7 * np.abs(expected).max())
    blocks = direction_blocks(reduced.compliance, *prs_wrenches(config))
    assert np.abs(blocks["C_constrained"]).max() < 1e-12 * np.abs(blocks["C_actuated"]).max()
    # the rigid wrenches are the legs' constraint wrenches (forces along the revolute axes)
    Wc = prs_wrenches(config)[1][0]
    assert np.linalg.matrix_rank(np.concatenate([reduced.rigid[0], Wc], axis=1),
                                 tol=1e-9) == 3
    with pytest.raises(RigidChainError, match="leg 1.*infinite"):
        machine_stiffness(prs_chains(config), config.points["P"], machine.size)


def test_the_blocks_are_each_legs_own_compliances_under_its_two_wrenches():
    """Hand calculation: K = sum_k N_k M_k^-1 N_k^T with N_k = (w_a, w_c) of leg k, so
    W^T C W = blockdiag(M_k): leg k's bar force (along its bar u_k) sees its drive
    (u_k . e_k)^2 / k_d and its bar L / (E A); its constraint force (along a_k, normal to the
    bar at its tip) the cantilever L^3 / (3 E Iy) (Gere & Timoshenko); no coupling (a_k . e_k = 0,
    a tip force along the bar does not bend it)."""
    machine = symmetric_prs(stiffness=(3e7, 5e7, 7e7))
    config = solve_prs(machine, [[-0.31, 0.04, -0.07], [-0.29, -0.1, 0.02]], "---")
    reduced = reduce_machine(prs_chains(config), config.points["P"], machine.size)
    assert not reduced.is_rigid
    C = direction_blocks(reduced.compliance, *prs_wrenches(config))["C_s"]
    L = 0.4
    for p in range(2):
        expected = np.zeros(6)
        for k, leg in enumerate(machine.legs):
            u = config.points[f"leg{k}.platform"][p] - config.points[f"leg{k}.slider"][p]
            u /= np.linalg.norm(u)
            expected[k] = (u[2] ** 2) / leg.drive.stiffness + L / (E * AREA)
            expected[3 + k] = L**3 / (3 * E * IY)
        np.testing.assert_allclose(C[p], np.diag(expected), rtol=0, atol=1e-9 * expected.max())


def test_a_symmetric_3prs_at_its_symmetric_pose_keeps_its_120_degree_symmetry():
    """A turn Q = diag(Rz(120), Rz(120)) about the z axis through P maps the machine onto itself
    at (x, y, z, 0, 0, 0), so K = Q K Q^T (and the parasitic x, y, rz are 0)."""
    machine = symmetric_prs()
    config = solve_prs(machine, [-0.3, 0.0, 0.0], "---")
    np.testing.assert_allclose(config.poses[0, [0, 1, 5]], 0.0, atol=1e-16)
    K = machine_stiffness(prs_chains(config), config.points["P"], machine.size)[0]
    Q = np.zeros((6, 6))
    Q[:3, :3] = Q[3:, 3:] = rz(2 * np.pi / 3)
    np.testing.assert_allclose(Q @ K @ Q.T, K, rtol=0, atol=1e-10 * np.abs(K).max())
    assert K[0, 0] == pytest.approx(K[1, 1], rel=1e-10) and K[3, 3] == pytest.approx(K[4, 4], rel=1e-10)


def test_radial_revolute_axes_are_a_constraint_singularity_and_free_the_platforms_turn():
    """Radial revolute axes: the three constraint forces meet on the z axis (and the bars lie
    in radial planes), so nothing holds rz: a constraint singularity named, and the chains'
    K a mechanism whose free DOF is rz."""
    machine = symmetric_prs(rb=0.15, radial=True)  # the bars in the legs' tangent planes
    config = solve_prs(machine, [-0.3, 0.0, 0.0], "---")
    assert np.all(config.why == CONSTRAINT) and "constraint singularity" in config.reasons()[0]
    assert np.isnan(config.q).all()
    with pytest.raises(MechanismError, match=r"moves freely \(rz\)") as err:
        reduce_machine(prs_chains(config), config.points["P"], machine.size)
    assert err.value.free == ("rz",)


def test_a_pose_out_of_reach_is_named_per_leg():
    """A slider whose bar cannot reach: |w - (e.w) e| > l -- bars of 0.11 m, 0.1 m from the
    rails at rest, the platform tilted 0.6 rad about x (legs 2 and 3 pulled away)."""
    machine = symmetric_prs(l=0.11)
    config = solve_prs(machine, [[-0.3, 0.0, 0.0], [-0.3, 0.6, 0.0]], "---")
    assert config.reachable.tolist() == [True, False]
    assert config.why[1].tolist() == [0, 1, 1] and config.reasons()[1] == "leg 2: out of reach"
    assert config.shortfall[1, 1] > 0 and np.isnan(config.q[1]).all()
    with pytest.raises(ValueError, match=r"\(z, rx, ry\)"):
        solve_prs(machine, [0.0, 0.0])


def test_parasitic_motions_of_a_random_3prs_match_30_digit_root_finding():
    """Independent path: mpmath.findroot at 30 digits on the three leg constraints
    (P + R b_k - G_k) . a_k = 0 in (x, y, rz), R = Rz(rz) Ry(ry) Rx(rx) written out, from (0, 0, 0)."""
    rng = np.random.default_rng(11)
    machine = random_prs(rng)
    s = np.array([[-0.3, 0.08, -0.05], [-0.28, -0.12, 0.1], [-0.32, 0.02, 0.15]])
    got = solve_prs(machine, s, "---").poses[:, [0, 1, 5]]
    for row, (z, ax, ay) in zip(got, s):
        def residuals(x, y, az, z=z, ax=ax, ay=ay):
            cx, sx, cy, sy = mpmath.cos(ax), mpmath.sin(ax), mpmath.cos(ay), mpmath.sin(ay)
            cz, sz = mpmath.cos(az), mpmath.sin(az)
            R = mpmath.matrix([[cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx],
                               [sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx],
                               [-sy, cy * sx, cy * cx]])
            out = []
            for leg in machine.legs:
                A = mpmath.matrix([x, y, z]) + R * mpmath.matrix(list(leg.platform_point))
                out.append(sum((A[i] - leg.rail_origin[i]) * leg.axis[i] for i in range(3)))
            return out
        with mpmath.workdps(30):
            root = mpmath.findroot(residuals, (mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)))
        np.testing.assert_allclose(row, [float(v) for v in root], rtol=0, atol=1e-14)


def test_dependent_leg_constraints_are_refused_not_solved():
    """Two legs of one rail, axis and platform point: the three equations in (x, y, cos rz,
    sin rz) are of rank 2, so no parasitic motion follows -- refused (NO_ORIENTATION), never a
    number."""
    legs = symmetric_prs().legs
    machine = PRSMachine((legs[0], legs[0], legs[2])).check()
    config = solve_prs(machine, [-0.3, 0.01, 0.02], "---")
    assert not config.reachable[0] and np.isnan(config.poses[0, [0, 1, 5]]).all()
    assert config.reasons()[0] == "leg 1: no platform orientation meets the three legs' planes"
