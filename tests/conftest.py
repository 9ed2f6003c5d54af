"""Shared fixtures: the paper's Table 1 machine and random reachable poses."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from analytic import RobotParameters

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"


@pytest.fixture
def table1() -> RobotParameters:
    """Table 1 of Rezaei & Akbarzadeh (2013), bars as printed (Eq. 15-17)."""
    return RobotParameters()


def random_reachable_poses(params: RobotParameters, n: int, seed: int = 0) -> np.ndarray:
    """n poses (y, z, phi) drawn uniformly in a box, kept where every chain reaches with margin."""
    from analytic import inverse_kinematics

    rng = np.random.default_rng(seed)
    out = np.empty((0, 3))
    while len(out) < n:
        poses = np.column_stack(
            [rng.uniform(-0.35, 0.35, 4 * n), rng.uniform(-0.5, 0.5, 4 * n), rng.uniform(-0.5, 0.5, 4 * n)]
        )
        conf = inverse_kinematics(params, poses, strict=False)
        keep = np.all(conf.shortfall < -0.02, axis=1)
        out = np.vstack([out, poses[keep]])
    return out[:n]


@pytest.fixture(autouse=True)
def _close_figures():
    """Close every matplotlib figure a test leaves open, so that the figures of one test never
    count towards another's (pyplot warns past 20 open figures, and the suite turns warnings
    into errors: a failure that would depend on the order the tests run in)."""
    yield
    import sys

    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        pyplot.close("all")
