"""analyze_many (analytic.fast): only the requested fields, from closed forms over vectors of
poses -- the numbers and the errors of analytic.analyze.

References: analytic.analyze (per-pose matrices, a separate code path) for the fields, and the
60-digit model of tests/mp_reference.py near a singularity, where the closed forms hand the
poses to analyze's extended-precision pass.
"""
from __future__ import annotations

import numpy as np
import pytest

from analytic import BRANCHES, RobotParameters, SingularPoseError, UnreachablePoseError, analyze
from analytic.compliance import BATCH_FIELDS, analyze_many
from analytic.geometry import LinearLaw
from analytic.precision import EXTENDED
from analytic.statics import pose_conditions
from mp_reference import analytic_reference, to_float_matrix
from test_stiffness_near_singularity import relative_to_largest, singular_y

UNEQUAL = RobotParameters(b1=0.9, b2=0.75, h1=0.12, h2=0.08, d2=0.12, area=LinearLaw(0.003, 0.002),
                          k_tor=(2e4, 3e4, 5e4))


def reachable_poses(params, branch, n, max_condition=1e6, seed=0):
    rng = np.random.default_rng(seed)
    grid = np.column_stack([rng.uniform(-0.45, 0.5, 8 * n), rng.uniform(-0.2, 0.6, 8 * n),
                            rng.uniform(-0.5, 0.5, 8 * n)])
    _, cond = pose_conditions(params, grid, branch)
    return grid[cond <= max_condition][:n]


@pytest.mark.parametrize("branch", BRANCHES)
@pytest.mark.parametrize("params", [RobotParameters(), UNEQUAL], ids=["example1", "unequal chains"])
def test_every_field_equals_analyze(branch, params):
    """All fields, blocks of 333 poses, poses up to cond(A) = 1e6 (some refined in long double):
    agreement to rounding times cond(A)."""
    poses = reachable_poses(params, branch, 2000)
    W = np.array([500.0, -300.0, 20.0])
    ref = analyze(params, poses, W, branch)
    out = analyze_many(params, poses, W, branch, chunk=333)
    cond = ref.condition
    for name in BATCH_FIELDS:
        a, b = out[name], getattr(ref, name)
        scale = np.abs(b).reshape(len(b), -1).max(axis=1)
        error = np.abs(a - b).reshape(len(b), -1).max(axis=1) / scale
        assert np.all(error <= 1e-15 * np.maximum(cond, 10.0)), (name, error.max())


def test_only_the_requested_fields():
    poses = reachable_poses(RobotParameters(), "++", 50)
    out = analyze_many(RobotParameters(), poses, [1.0, 0.0, 0.0], fields=("displacement",))
    assert set(out) == {"displacement"} and out["displacement"].shape == (50, 3)
    with pytest.raises(ValueError, match=r"unknown field\(s\) \['force'\]"):
        analyze_many(RobotParameters(), poses, [1.0, 0.0, 0.0], fields=("force",))


@pytest.mark.skipif(not EXTENDED, reason="numpy.longdouble is plain double on this platform")
def test_near_a_singularity_C_matches_60_digits():
    """cond(A) from 1e3 to 4e5: C (only C asked for) within 1e-12 of the 60-digit model."""
    params = RobotParameters()
    y0 = singular_y(params, 0.30, 0.0, "--", -0.395, -0.385)
    offsets = np.geomspace(1e-2, 1e-5, 7)
    poses = np.array([[y0 + d, 0.30, 0.0] for d in offsets])
    C = analyze_many(params, poses, [0.0, 0.0, 0.0], "--", fields=("compliance",))["compliance"]
    for k, pose in enumerate(poses):
        _, C_ref, _ = analytic_reference(params, pose, "--")
        assert relative_to_largest(C[k], to_float_matrix(C_ref)) < 1e-12, offsets[k]


def test_errors_are_those_of_analyze():
    params = RobotParameters()
    poses = reachable_poses(params, "++", 300)
    far = poses.copy()
    far[250] = [-0.49, 0.3, 0.4]  # the carriage beyond the rail
    with pytest.raises(UnreachablePoseError) as many:
        analyze_many(params, far, [1.0, 0.0, 0.0], chunk=100)
    with pytest.raises(UnreachablePoseError) as single:
        analyze(params, far[200:300], [1.0, 0.0, 0.0])
    assert str(many.value) == f"{single.value} [pose numbers count from #200, the start of this block]"
    y0 = singular_y(params, 0.30, 0.0, "--", -0.395, -0.385)
    with pytest.raises(SingularPoseError, match="singular pose"):
        analyze_many(params, [[y0 + 1e-12, 0.30, 0.0]], [1.0, 0.0, 0.0], "--", fields=("compliance",))
