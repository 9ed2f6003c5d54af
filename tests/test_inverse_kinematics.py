"""Inverse kinematics against Table 2 of Rezaei & Akbarzadeh (2013) and closure identities."""
from __future__ import annotations

import numpy as np
import pytest

from analytic import BRANCHES, RobotParameters, UnreachablePoseError, all_solutions, inverse_kinematics
from conftest import random_reachable_poses

TABLE2 = {  # Rezaei & Akbarzadeh 2013, Table 2: y = 0.15 m, z = 0.30 m, phi = 20 deg
    "++": (1.1271, 0.9551, 0.3092),
    "--": (-0.4587, -0.4235, 0.3092),
    "+-": (1.1271, -0.4235, 0.3092),
    "-+": (-0.4587, 0.9551, 0.3092),
}
POSE_TABLE2 = (0.15, 0.30, np.radians(20.0))


@pytest.mark.parametrize("branch", BRANCHES)
def test_table2_four_solutions(table1, branch):
    """Each of the four solutions of Table 2 to the 4 decimals the paper prints."""
    q = inverse_kinematics(table1, POSE_TABLE2, branch).q[0]
    assert q == pytest.approx(TABLE2[branch], abs=0.6e-4)


def test_all_solutions_in_table2_order(table1):
    assert [s.branch for s in all_solutions(table1, POSE_TABLE2)] == ["++", "--", "+-", "-+"]


def test_platform_corners_hand_calculation(table1):
    """Eq. 3 at phi = 0: A = (y + h1, z), B = (y - h2, z), C = (y, z + h3)."""
    pts = inverse_kinematics(table1, (0.05, 0.2, 0.0)).points
    assert pts["A"][0] == pytest.approx([0.15, 0.2])
    assert pts["B"][0] == pytest.approx([-0.05, 0.2])
    assert pts["C"][0] == pytest.approx([0.05, 0.2 + 0.1732])


@pytest.mark.parametrize("branch", BRANCHES)
def test_bar_lengths_hold_at_random_poses(branch):
    """|R1 - A| = b1, |R2 - B| = b2, the platform is rigid and q3 = a - d3 - y_C, for 500 poses."""
    params = RobotParameters(b1=0.8, b2=0.7, d1=0.15, d2=0.12, h1=0.1, h2=0.08)
    poses = random_reachable_poses(params, 500, seed=1)
    conf = inverse_kinematics(params, poses, branch)
    pts = conf.points
    assert np.linalg.norm(pts["R1"] - pts["A"], axis=1) == pytest.approx(np.full(500, 0.8), rel=1e-12)
    assert np.linalg.norm(pts["R2"] - pts["B"], axis=1) == pytest.approx(np.full(500, 0.7), rel=1e-12)
    assert np.linalg.norm(pts["A"] - pts["B"], axis=1) == pytest.approx(np.full(500, 0.18), rel=1e-12)
    assert conf.q[:, 2] == pytest.approx(params.a - params.d3 - pts["C"][:, 0])
    assert np.all(pts["R1"][:, 0] == params.a - params.d1)
    assert np.all(pts["R2"][:, 0] == -(params.a - params.d2))


def test_vectorized_equals_pose_by_pose(table1):
    poses = random_reachable_poses(table1, 20, seed=2)
    batch = inverse_kinematics(table1, poses, "+-").q
    single = np.vstack([inverse_kinematics(table1, p, "+-").q for p in poses])
    np.testing.assert_array_equal(batch, single)


@pytest.mark.parametrize(
    "params, pose, chain, shortfall",
    [
        # y = -0.6, phi = 0: y_A = -0.5, |y_R1 - y_A| = 0.35 + 0.5 = 0.85 > b1 = 0.8
        (RobotParameters(), (-0.6, 0.3, 0.0), 1, 0.05),
        # y = +0.6: y_B = 0.5, |y_B - y_R2| = 0.5 + 0.35 = 0.85 > b2 = 0.8
        (RobotParameters(), (0.6, 0.3, 0.0), 2, 0.05),
        # h3 = 0.3, y = 0.3, phi = -90 deg: y_C = 0.3 + 0.3 = 0.6, beyond the rail at a = 0.5
        (RobotParameters(h3=0.3), (0.3, 0.3, np.radians(-90.0)), 3, 0.1),
    ],
)
def test_unreachable_pose_names_the_chain(params, pose, chain, shortfall):
    """Hand-calculated reach of each chain: the error names the chain and the shortfall in m."""
    with pytest.raises(UnreachablePoseError, match=f"chain {chain}") as info:
        inverse_kinematics(params, pose)
    assert info.value.chain == chain
    assert info.value.shortfall == pytest.approx(shortfall)
    assert f"{shortfall:.6g} m" in str(info.value)


def test_unreachable_pose_in_a_batch_is_marked_not_dropped(table1):
    """strict=False: the out-of-reach pose gets NaN q and a positive shortfall, the others solve."""
    conf = inverse_kinematics(table1, [(0.15, 0.3, 0.0), (-0.6, 0.3, 0.0)], strict=False)
    assert conf.reachable.tolist() == [True, False]
    assert conf.shortfall[1, 0] == pytest.approx(0.05)
    assert np.all(np.isnan(conf.q[1])) and np.all(np.isfinite(conf.q[0]))


def test_unknown_branch_is_refused(table1):
    with pytest.raises(ValueError, match="unknown branch"):
        inverse_kinematics(table1, POSE_TABLE2, "+0")
