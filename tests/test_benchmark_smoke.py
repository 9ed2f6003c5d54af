"""The benchmark script runs and reports the documented row keys (no timing is asserted here:
timings live in docs/speed.md, measured by ``python -m benchmarks``)."""
from __future__ import annotations

import numpy as np

from analytic import RobotParameters, inverse_kinematics
from benchmarks.__main__ import KEYS, analytic_rows, fem_rows, workspace_poses


def test_workspace_poses_are_reachable_and_distinct():
    params = RobotParameters()
    poses = workspace_poses(params, 500)
    assert poses.shape == (500, 3)
    assert inverse_kinematics(params, poses, strict=False).reachable.all()
    assert len(np.unique(poses, axis=0)) == 500


def test_rows_have_the_documented_keys():
    params = RobotParameters()
    rows = fem_rows(params, [20], [2], repeat=1, sample=0, with_opensees=False)
    rows += analytic_rows(params, [50], repeat=1)
    for row in rows:
        assert set(KEYS) <= set(row)
        assert row["seconds"] > 0 and row["peak_mb"] > 0
