"""Every mix of the four leg types runs both FE paths and the CLI studies.

The audit (issue 20): a machine of three PPR legs -- springs and rigid links, no beams -- crashed
the batched FE with "'float' object has no attribute 'shape'" (exit 1): every entry of its
generated K_r was a constant times a spring stiffness given as a Python float, so the
factorization got scalars instead of one value per model.  The expected values are the analytic
model's (K = J^T diag(k) J where the legs are rigid, Castigliano otherwise: an independent code).
"""
from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from analytic.planar import solve_legs
from compare.__main__ import main
from compare.casefiles.case import FemOptions
from compare.models.described_fem import analyze_machine_fem, analyze_machine_fem_batch
from planar_machines import random_machine, random_poses

MIXES = list(itertools.combinations_with_replacement(("RPR", "PRR", "RRR", "PPR"), 3))


@pytest.mark.parametrize("types", MIXES, ids="-".join)
def test_single_and_batched_fe_agree_for_every_mix(types):
    rng = np.random.default_rng(MIXES.index(types))
    machine, branch = random_machine(types, rng)
    config = solve_legs(machine, random_poses(machine, branch, 1, rng), branch)
    wrench = [150.0, -80.0, 6.0]
    single = analyze_machine_fem(machine, config, wrench, FemOptions(elements_per_bar=1))
    batch = analyze_machine_fem_batch(machine, config, wrench, FemOptions(elements_per_bar=1))
    assert np.all(batch.status == 0)
    tol = max(1e-10, 1e-14 * float(single.stiffness_ratio.max()))  # rounding grows with the ratio
    for a, b in ((batch.compliance, single.compliance), (batch.joint_forces, single.joint_forces)):
        assert np.allclose(a, b, rtol=0, atol=tol * np.abs(b).max())


PPR = """name: 3-PPR, springs and rigid links only
machine:
  platform:
    points: {A1: [0.0, 0.1], A2: [-0.0866025, -0.05], A3: [0.0866025, -0.05]}
  ground:
    points: {G1: [0.0, 0.5], G2: [-0.5, -0.05], G3: [0.5, -0.3]}
  legs:
    - {type: PPR, actuated: 1, rail: {origin: G1, direction: [0.0, 1.0]}, slide: [1.0, 0.0], drive: {k: 2.0e6}, platform: A1}
    - {type: PPR, actuated: 1, rail: {origin: G2, direction: [1.0, 0.0]}, slide: [0.0, 1.0], drive: {k: 2.0e6}, platform: A2}
    - {type: PPR, actuated: 1, rail: {origin: G3, direction: [1.0, 0.0]}, slide: [0.70710678, 0.70710678], drive: {k: 3.0e6}, platform: A3}
"""
RPR = (Path(__file__).resolve().parents[1] / "cases" / "machines" / "3rpr.yaml").read_text().split("pose:")[0]
STUDIES = {
    "pose": "pose: {y: 0.01, z: 0.0, phi_deg: 2.0}\n",
    "trajectory": "trajectory:\n  circle: {centre: [0.0, 0.0], radius: 0.02, points: 6}\n  phi_deg: 0.0\n",
    "map": "workspace:\n  y: {start: -0.03, stop: 0.03, points: 3}\n  z: {start: -0.03, stop: 0.03, points: 3}\n"
           "  phi_deg: 0.0\n",
}


@pytest.mark.parametrize("study", STUDIES)
@pytest.mark.parametrize("machine", [PPR, RPR], ids=["all-PPR", "all-RPR"])
def test_machines_without_beams_run_every_study(tmp_path, capsys, machine, study):
    """Exit 0 with FE = analytic to 1e-9 (--check), for a pose, a trajectory and a map."""
    path = tmp_path / "case.yaml"
    path.write_text(machine + STUDIES[study] + "wrench: {fy: 200.0, fz: -300.0, mx: 10.0}\n")
    assert main([str(path), "--quiet", "--check", "1e-9"]) == 0, capsys.readouterr().err
    assert "Traceback" not in capsys.readouterr().err
