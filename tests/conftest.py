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


HEAVY_FIRST = (
    "test_trajectories_and_workspace.py", "test_design_cluster_failures.py", "test_hostile_inputs.py",
    "test_machine_cases.py", "test_loaded_maps.py", "test_spatial_global_indices.py", "test_wheel_install.py",
    "test_vtk_field_data.py", "test_spatial_outputs.py", "test_spatial_machines.py", "test_two_dof_machines.py",
    "test_machine_dynamics.py", "test_report_width.py", "test_markdown_reports.py", "test_cli.py",
)
"""The files whose tests run for seconds each (--durations on this project's 2-core VM), longest first."""


def pytest_collection_modifyitems(items):
    """The long files first, the rest in their usual order: pytest-xdist hands the tests out in
    collection order, and long tests at its end (test_trajectories_and_workspace.py,
    test_vtk_field_data.py, test_wheel_install.py sort late) left one worker running them alone
    while the other had finished.  A stable sort: each file's tests keep their order (and their
    module fixtures); the same order in every worker, as pytest-xdist requires."""
    rank = {name: k for k, name in enumerate(HEAVY_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))
