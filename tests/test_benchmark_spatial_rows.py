"""The spatial analytic benchmark (benchmarks.spatial) builds a valid Gough-Stewart platform and
reports the documented row keys (no timing asserted: timings come from ``python -m benchmarks``)."""
from __future__ import annotations

import numpy as np

from analytic.spatial import solve_spatial_legs
from benchmarks.__main__ import KEYS, json_rows
from benchmarks.spatial import gough_stewart, random_poses, spatial_rows


def test_the_benchmark_platform_reaches_its_poses_far_from_singularities():
    config = solve_spatial_legs(gough_stewart(), random_poses(200), strict=False)
    assert config.reachable.all()


def test_spatial_rows_have_the_documented_keys():
    rows = spatial_rows([100], repeat=1)
    assert set(KEYS) <= set(rows[0]) and rows[0]["seconds"] > 0
    assert 1.0 < rows[0]["max_condition"] < 100.0  # a well-conditioned workspace (about 5 here)
    assert '"max_condition"' in json_rows(rows)
