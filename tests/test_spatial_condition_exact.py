"""cond(A) of the spatial analytic model is exact to ~1e-12 wherever it is returned -- near a
parallel singularity too, where it decides the long-double pass and the refusal -- against the
singular values of the same force matrix by mpmath.svd_r at 30 digits (A built in mpmath from the
description and the pose: -[u_k; (A_k - P) x u_k], its moment rows divided by the platform size)."""
from __future__ import annotations

import numpy as np
import pytest

from analytic.errors import SingularPoseError
from analytic.precision import EXTENDED
from analytic.spatial import SpatialLeg, SpatialMachine, analyze_spatial_machine, platform_size
from benchmarks.spatial import WRENCH, gough_stewart, random_poses
from test_spatial_analytic import mp_force_matrix

mpmath = pytest.importorskip("mpmath")


def nearly_singular(offset: float) -> SpatialMachine:
    """The benchmark's Gough-Stewart platform with leg 2 moved onto leg 1's platform point, its base
    ``offset`` m above leg 1's: two legs almost on one line, A nearly singular."""
    machine = gough_stewart()
    legs = list(machine.legs)
    legs[1] = SpatialLeg("UPS", legs[0].platform_point, tuple(np.array(legs[0].base) + [0.0, 0.0, offset]),
                         legs[0].universal, drive=legs[1].drive, bar=legs[1].bar)
    return SpatialMachine(tuple(legs), machine.platform).check()


def mp_condition(machine: SpatialMachine, pose) -> float:
    with mpmath.workdps(30):
        A = mp_force_matrix(mpmath, machine, pose)
        length = mpmath.mpf(platform_size(machine))
        for k in range(6):
            for i in range(3, 6):
                A[i, k] = A[i, k] / length
        s = mpmath.svd_r(A, compute_uv=False)
        return float(max(s) / min(s))


def test_condition_in_the_workspace_is_exact():
    machine = gough_stewart()
    poses = random_poses(5, seed=3)
    got = analyze_spatial_machine(machine, poses, WRENCH).condition
    for pose, value in zip(poses, got):
        assert value == pytest.approx(mp_condition(machine, pose), rel=1e-13)


@pytest.mark.skipif(not EXTENDED, reason="numpy.longdouble is double here")
def test_condition_near_a_singularity_is_exact_and_decides_the_refusal():
    """cond(A) ~ 4e7: evaluated again in long double with the rest of the pose (double alone gets
    it to about eps cond = 1e-8 -- as a singular value decomposition in double did); a refusal
    limit 1e-11 below or above the exact value refuses or accepts the pose."""
    machine = nearly_singular(1e-6)
    pose = np.array([0.01, -0.02, 0.6, 0.05, -0.03, 0.02])
    exact = mp_condition(machine, pose)
    assert exact > 1e7
    got = analyze_spatial_machine(machine, pose, WRENCH, max_condition=1e9).condition[0]
    assert got == pytest.approx(exact, rel=1e-12)
    assert analyze_spatial_machine(machine, pose, WRENCH, max_condition=exact * (1 + 1e-11)).condition[0] <= exact * (
        1 + 1e-11)
    with pytest.raises(SingularPoseError, match="parallel singularity"):
        analyze_spatial_machine(machine, pose, WRENCH, max_condition=exact * (1 - 1e-11))


def test_condition_is_reported_in_double_for_poses_in_long_double():
    """The condition number is a number of the report: float64 whatever the poses' precision (as
    the singular value decomposition in double gave it), the fields in the poses' precision."""
    poses = random_poses(3, seed=4).astype(np.longdouble)
    r = analyze_spatial_machine(gough_stewart(), poses, WRENCH)
    assert r.condition.dtype == np.float64 and r.compliance.dtype == np.longdouble
    assert r.condition == pytest.approx(analyze_spatial_machine(gough_stewart(), poses.astype(float), WRENCH).condition,
                                        rel=1e-13)
