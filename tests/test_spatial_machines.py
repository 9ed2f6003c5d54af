"""The spatial machines shipped in cases/machines/ (6-UPS cubic and Gough-Stewart, 6-PUS hexaglide,
6-RUS): both models through the command line, and the cubic hexapod's closed form from its file."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from compare import load_case, machine_of
from conftest import ROOT
from inprocess import run_main

SPATIAL = ["6ups-cubic.yaml", "6ups-gough.yaml", "6pus-hexaglide.yaml", "6rus.yaml"]


@pytest.mark.parametrize("name", SPATIAL)
def test_each_spatial_machine_runs_with_both_models_to_1e_9(name):
    """`python -m compare cases/machines/<name> --check 1e-9 --format json`: exit 0, the FE model
    (fem.space, generated from the description) equal to the analytic one (analytic.spatial) to
    1e-9 over the six deflections, the six leg forces, C and K; the JSON keys of six.  The 6-RUS
    in a subprocess (a spatial machine from a fresh interpreter), the others in process
    (tests/inprocess.py: the same main(), without the interpreter's start)."""
    args = [str(ROOT / "cases" / "machines" / name), "--check", "1e-9", "--format", "json"]
    if name == "6rus.yaml":
        run = subprocess.run([sys.executable, "-m", "compare", *args], capture_output=True, text=True, timeout=120,
                             cwd=ROOT)
    else:
        run = run_main(*args)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert list(report["pose"]) == ["x", "y", "z", "rx", "ry", "rz"]
    assert list(report["wrench"]) == ["fx", "fy", "fz", "mx", "my", "mz"]
    for model in report["models"].values():
        assert len(model["displacement"]) == 6 and np.shape(model["stiffness"]) == (6, 6)
        assert len(model["joint_forces"]) == 6
        assert len(model["rotational_stiffness_eigenvalues"]) == 3
    assert report["difference"]["max_relative"] <= 1e-9


def test_the_cubic_hexapod_file_has_the_closed_form_stiffness_at_the_cube_centre():
    """cases/machines/6ups-cubic.yaml: K = k diag(2, 2, 2, L^2/2, L^2/2, 2 L^2) with L = 0.5 m the
    cube's edge and k the leg's drive and tube in series, 1/k = 1/k_d + l/(E A),
    A = pi/4 (d^2 - (d - 2t)^2) of the 40 x 4 mm tube, l = 0.675 m (Geng & Haynes 1994; the
    file's comment) -- both models."""
    case = load_case(ROOT / "cases" / "machines" / "6ups-cubic.yaml")
    machine = machine_of(case)
    config = machine.analyze(case.pose[None]).config
    d, t, E, k_drive, edge, length = 0.04, 0.004, 210e9, 2e7, 0.5, 0.675
    area = math.pi / 4 * (d**2 - (d - 2 * t) ** 2)
    k = 1.0 / (1.0 / k_drive + length / (E * area))
    expected = k * np.diag([2.0, 2.0, 2.0, edge**2 / 2, edge**2 / 2, 2 * edge**2])
    for K in (machine.analyze(case.pose[None]).stiffness[0], machine.fem_batch(config).stiffness[0]):
        assert np.abs(K - expected).max() <= 1e-9 * np.abs(expected).max()
